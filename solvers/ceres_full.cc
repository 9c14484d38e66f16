// ceres_full.cc - what needs the full ceres::Solver (and so SuiteSparse,
// BLAS, LAPACK, glog and gflags at run time), gathered in the plugin
// libvibroforce-ceres.so that ceres_plugin.c loads on first use: the
// seven-unknown system of eq 31 (Levenberg-Marquardt with DENSE_QR, which
// factorises J itself rather than J'J), the block-arrowhead calibration
// problem of ceres_fit.cc, and whether Ceres has its SuiteSparse backend.
// The command's other work (steady states, k_c, sweeps, simulation) needs
// none of it, so it starts without mapping that dependency tree.
#include <ceres/ceres.h>

#include "ceres_plugin.h"

namespace {

// the C residual function of lsq.h as a Ceres cost (Jacobian transposed to
// Ceres' row-major layout)
class CFunctionCost : public ceres::CostFunction {
  public:
    CFunctionCost(int n, vf_lsq_fn f, void *user) : n_(n), f_(f), user_(user)
    {
        set_num_residuals(n);
        mutable_parameter_block_sizes()->push_back(n);
    }
    bool Evaluate(double const *const *parameters, double *residuals,
                  double **jacobians) const override
    {
        if (!jacobians || !jacobians[0])
            return f_(user_, parameters[0], residuals, nullptr) != 0;
        // Ceres wants row-major J[i * n + j]; the C contract is column-major
        double J[64];
        if (!f_(user_, parameters[0], residuals, J))
            return false;
        for (int i = 0; i < n_; ++i)
            for (int j = 0; j < n_; ++j)
                jacobians[0][i * n_ + j] = J[i + n_ * j];
        return true;
    }

  private:
    int n_;
    vf_lsq_fn f_;
    void *user_;
};

} // namespace

static void ceres_solve(int n, vf_lsq_fn f, void *user, double *x, const vf_lsq_options *o,
                        vf_lsq_summary *out)
{
    out->iterations = 0;
    out->initial_cost = out->final_cost = -1.0;
    out->converged = 0;
    if (n < 1 || n > 8)
        return;
    try {
        ceres::Problem::Options po;
        po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
        ceres::Problem problem(po);
        problem.AddResidualBlock(new CFunctionCost(n, f, user), nullptr, x);
        ceres::Solver::Options so;
        so.linear_solver_type = ceres::DENSE_QR;
        so.max_num_iterations = o->max_iterations;
        so.function_tolerance = 1e-18;
        so.gradient_tolerance = o->gradient_tolerance;
        so.parameter_tolerance = o->parameter_tolerance;
        so.initial_trust_region_radius = o->initial_trust_region_radius;
        so.minimizer_progress_to_stdout = false;
        so.logging_type = ceres::SILENT;
        so.num_threads = 1;
        ceres::Solver::Summary sum;
        ceres::Solve(so, &problem, &sum);
        out->iterations = static_cast<int>(sum.iterations.size());
        out->initial_cost = sum.initial_cost;
        out->final_cost = sum.final_cost;
        out->converged = sum.termination_type == ceres::CONVERGENCE;
    } catch (...) {
        out->converged = 0;
    }
}


static int has_suitesparse(void)
{
    return ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ? 1 : 0;
}

extern "C" VF_PLUGIN_EXPORT const vf_ceres_plugin vf_ceres_plugin_table = {
    VF_CERES_PLUGIN_ABI, ceres_solve,           has_suitesparse,     vf_ceres_arrow_new,
    vf_ceres_arrow_free, vf_ceres_arrow_solve, vf_ceres_arrow_covariance};
