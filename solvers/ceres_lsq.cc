// ceres_lsq.cc - Ceres behind the C interface of lsq.h.
//
// The residuals of the steady-state conditions (22)-(27) and of eq 31 are
// written once, in C (src/steady_eqs.c), with exact closed-form Jacobians:
// the closed forms are differentiated analytically through the phase
// sensitivities (signal.h), so no C++ template copy of the model is needed
// for automatic differentiation and the Jacobian is exact, not a finite
// difference. These adapters only hand that C function to Ceres.
//
// Per-point solves (sweeps of millions of points) use ceres::TinySolver,
// made for tiny dense problems: fixed-size Eigen storage, allocated once
// with the handle. It is header-only (Eigen): the full ceres::Solver, with
// SuiteSparse, BLAS and glog behind it, is the plugin's (ceres_full.cc).
#include <ceres/tiny_solver.h>


#include <new>

#include "lsq.h"

namespace {

struct Tiny6Function {
    typedef double Scalar;
    enum { NUM_RESIDUALS = 6, NUM_PARAMETERS = 6 };
    vf_lsq_fn f;
    void *user;
    bool operator()(const double *x, double *r, double *J) const
    {
        return f(user, x, r, J) != 0;
    }
};

typedef ceres::TinySolver<Tiny6Function> Tiny6Solver;

struct TinyNFunction {
    typedef double Scalar;
    enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = Eigen::Dynamic };
    int n;
    vf_lsq_fn f;
    void *user;
    int NumResiduals() const { return n; }
    int NumParameters() const { return n; }
    bool operator()(const double *x, double *r, double *J) const
    {
        return f(user, x, r, J) != 0;
    }
};

typedef ceres::TinySolver<TinyNFunction> TinyNSolver;

} // namespace

struct vf_tiny6 {
    Tiny6Solver solver;
};

extern "C" vf_tiny6 *vf_tiny6_new(void)
{
    return new (std::nothrow) vf_tiny6();
}

extern "C" void vf_tiny6_free(vf_tiny6 *s)
{
    delete s;
}

extern "C" void vf_tiny6_solve(vf_tiny6 *s, vf_lsq_fn f, void *user, double x[6],
                               const vf_lsq_options *o, vf_lsq_summary *out)
{
    Tiny6Function fn{f, user};
    Tiny6Solver &solver = s->solver;
    solver.options.max_num_iterations = o->max_iterations;
    solver.options.cost_threshold = o->cost_threshold;
    solver.options.parameter_tolerance = o->parameter_tolerance;
    solver.options.gradient_tolerance = o->gradient_tolerance;
    solver.options.initial_trust_region_radius = o->initial_trust_region_radius;
    // absolute in this Ceres version; a stall is caught by the caller's
    // residual check, so let the other tests stop the iteration
    solver.options.function_tolerance = 0.0;
    Tiny6Solver::Parameters p;
    for (int i = 0; i < 6; ++i)
        p[i] = x[i];
    const Tiny6Solver::Summary &sum = solver.Solve(fn, &p);
    for (int i = 0; i < 6; ++i)
        x[i] = p[i];
    out->iterations = sum.iterations;
    out->initial_cost = sum.initial_cost;
    out->final_cost = sum.final_cost;
    out->converged = sum.status != Tiny6Solver::HIT_MAX_ITERATIONS;
}

struct vf_tinyn {
    TinyNSolver solver;
};

extern "C" vf_tinyn *vf_tinyn_new(void)
{
    return new (std::nothrow) vf_tinyn();
}

extern "C" void vf_tinyn_free(vf_tinyn *s)
{
    delete s;
}

extern "C" void vf_tinyn_solve(vf_tinyn *s, int n, vf_lsq_fn f, void *user, double *x,
                               const vf_lsq_options *o, vf_lsq_summary *out)
{
    out->iterations = 0;
    out->initial_cost = out->final_cost = -1.0;
    out->converged = 0;
    if (n < 1 || n > VF_TINYN_MAX)
        return;
    try {
        TinyNFunction fn{n, f, user};
        TinyNSolver &solver = s->solver;
        solver.options.max_num_iterations = o->max_iterations;
        solver.options.cost_threshold = o->cost_threshold;
        solver.options.parameter_tolerance = o->parameter_tolerance;
        solver.options.gradient_tolerance = o->gradient_tolerance;
        solver.options.initial_trust_region_radius = o->initial_trust_region_radius;
        solver.options.function_tolerance = 0.0;
        TinyNSolver::Parameters p(n);
        for (int i = 0; i < n; ++i)
            p[i] = x[i];
        const TinyNSolver::Summary &sum = solver.Solve(fn, &p);
        for (int i = 0; i < n; ++i)
            x[i] = p[i];
        out->iterations = sum.iterations;
        out->initial_cost = sum.initial_cost;
        out->final_cost = sum.final_cost;
        out->converged = sum.status != TinyNSolver::HIT_MAX_ITERATIONS;
    } catch (...) {
        out->converged = 0;
    }
}

