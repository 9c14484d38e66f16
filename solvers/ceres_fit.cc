// ceres_fit.cc - one ceres::Problem for the calibration of fit.h behind the C
// interface of fit_lsq.h: a residual block per run over that run's cycle
// unknowns and the shared model parameters, solved by ceres::Solver
// (Levenberg-Marquardt) with a sparse linear solver on SuiteSparse, and the
// parameters' covariance by ceres::Covariance (SPARSE_QR, SuiteSparseQR).
//
// The Jacobian is block-arrowhead: each run's block touches only its own
// unknowns and theta. SPARSE_SCHUR eliminates the run blocks (ordering
// group 0) and factorises the small Schur complement on theta with
// CHOLMOD; SPARSE_NORMAL_CHOLESKY factorises the whole J'J with CHOLMOD;
// DENSE_QR is there only to measure what sparsity buys. The residuals and
// Jacobians are written in C (src/fit.c); this file hands them to Ceres.
#include <ceres/ceres.h>
#include <glog/logging.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <memory>
#include <new>
#include <vector>

#include "ceres_plugin.h"

namespace {

class BlockCost : public ceres::CostFunction {
  public:
    BlockCost(const vf_arrow_problem *pb, long block) : pb_(pb), block_(block)
    {
        set_num_residuals(pb->block_residuals[block]);
        mutable_parameter_block_sizes()->push_back(pb->block_size[block]);
        mutable_parameter_block_sizes()->push_back(pb->ntheta);
    }
    bool Evaluate(double const *const *parameters, double *residuals,
                  double **jacobians) const override
    {
        double *Jv = jacobians ? jacobians[0] : nullptr;
        double *Jt = jacobians ? jacobians[1] : nullptr;
        return pb_->fn(pb_->user, block_, parameters[0], parameters[1], residuals, Jv, Jt) != 0;
    }

  private:
    const vf_arrow_problem *pb_;
    long block_;
};

// Ceres reports some terminations through glog's LOG(ERROR), on stderr even
// with logging_type SILENT. Library code never prints: glog's threshold is
// raised to FATAL while Ceres runs here and put back after.
class QuietGlog {
  public:
    QuietGlog() : old_(FLAGS_minloglevel) { FLAGS_minloglevel = google::GLOG_FATAL; }
    ~QuietGlog() { FLAGS_minloglevel = old_; }

  private:
    int old_;
};

void copy_message(const std::string &s, char *buf, int n)
{
    if (!buf || n <= 0)
        return;
    std::snprintf(buf, static_cast<size_t>(n), "%s", s.c_str());
}

} // namespace

struct vf_arrow {
    vf_arrow_problem pb;
    std::unique_ptr<ceres::Problem> problem;
    std::vector<double *> blocks;
};

extern "C" vf_arrow *vf_ceres_arrow_new(const vf_arrow_problem *pb, char *err, int err_size)
{
    try {
        std::unique_ptr<vf_arrow> a(new vf_arrow);
        a->pb = *pb;
        ceres::Problem::Options po;
        po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
        // the blocks are the caller's arrays, laid out one after another
        po.enable_fast_removal = false;
        a->problem.reset(new ceres::Problem(po));
        ceres::Problem &P = *a->problem;
        P.AddParameterBlock(pb->theta, pb->ntheta);
        for (int j = 0; j < pb->ntheta; ++j) {
            if (pb->theta_lo && pb->theta_lo[j] > -HUGE_VAL)
                P.SetParameterLowerBound(pb->theta, j, pb->theta_lo[j]);
            if (pb->theta_hi && pb->theta_hi[j] < HUGE_VAL)
                P.SetParameterUpperBound(pb->theta, j, pb->theta_hi[j]);
        }
        a->blocks.resize(static_cast<size_t>(pb->nblocks));
        double *v = pb->v;
        for (long b = 0; b < pb->nblocks; ++b) {
            a->blocks[static_cast<size_t>(b)] = v;
            P.AddResidualBlock(new BlockCost(&a->pb, b), nullptr, v, pb->theta);
            v += pb->block_size[b];
        }
        return a.release();
    } catch (const std::exception &e) {
        copy_message(e.what(), err, err_size);
    } catch (...) {
        copy_message("the Ceres problem could not be built", err, err_size);
    }
    return nullptr;
}

extern "C" void vf_ceres_arrow_free(vf_arrow *a)
{
    delete a;
}

extern "C" void vf_ceres_arrow_solve(vf_arrow *a, const vf_arrow_options *o, vf_arrow_summary *out)
{
    std::memset(out, 0, sizeof *out);
    out->initial_cost = out->final_cost = -1.0;
    try {
        ceres::Solver::Options so;
        so.minimizer_type = ceres::TRUST_REGION;
        so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
        so.max_num_iterations = o->max_iterations;
        so.function_tolerance = o->function_tolerance;
        so.parameter_tolerance = o->parameter_tolerance;
        so.gradient_tolerance = o->gradient_tolerance;
        so.num_threads = o->threads > 0 ? o->threads : 1;
        so.logging_type = ceres::SILENT;
        so.minimizer_progress_to_stdout = false;
        so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
        switch (o->linear_solver) {
        case VF_ARROW_SPARSE_NORMAL_CHOLESKY:
            so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
            break;
        case VF_ARROW_DENSE_QR:
            so.linear_solver_type = ceres::DENSE_QR;
            break;
        default: {
            so.linear_solver_type = ceres::SPARSE_SCHUR;
            auto ord = std::make_shared<ceres::ParameterBlockOrdering>();
            for (double *b : a->blocks)
                ord->AddElementToGroup(b, 0);
            ord->AddElementToGroup(a->pb.theta, 1);
            so.linear_solver_ordering = ord;
            break;
        }
        }
        std::string why;
        if (!so.IsValid(&why)) {
            copy_message(why, out->message, sizeof out->message);
            return;
        }
        // every block must evaluate at the start: Ceres would only say
        // "evaluation failed"; here the block is named
        for (long b = 0; b < a->pb.nblocks; ++b) {
            double r[64];
            if (a->pb.block_residuals[b] > 64 ||
                !a->pb.fn(a->pb.user, b, a->blocks[static_cast<size_t>(b)], a->pb.theta, r,
                          nullptr, nullptr)) {
                std::snprintf(out->message, sizeof out->message,
                              "block %ld cannot be evaluated at the start", b + 1);
                return;
            }
        }
        ceres::Solver::Summary sum;
        QuietGlog quiet;
        ceres::Solve(so, a->problem.get(), &sum);
        out->iterations = static_cast<int>(sum.iterations.size()) - 1;
        if (out->iterations < 0)
            out->iterations = 0;
        out->initial_cost = sum.initial_cost;
        out->final_cost = sum.final_cost;
        out->converged = sum.termination_type == ceres::CONVERGENCE;
        out->usable = sum.IsSolutionUsable();
        out->total_s = sum.total_time_in_seconds;
        out->linear_solver_s = sum.linear_solver_time_in_seconds;
        out->jacobian_s = sum.jacobian_evaluation_time_in_seconds;
        out->residual_s = sum.residual_evaluation_time_in_seconds;
        copy_message(sum.message, out->message, sizeof out->message);
    } catch (const std::exception &e) {
        copy_message(e.what(), out->message, sizeof out->message);
    } catch (...) {
        copy_message("Ceres failed", out->message, sizeof out->message);
    }
}

extern "C" int vf_ceres_arrow_covariance(vf_arrow *a, int threads, double *cov, char *err, int err_size)
{
    try {
        ceres::Covariance::Options co;
        co.algorithm_type = ceres::SPARSE_QR;
        co.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
        co.num_threads = threads > 0 ? threads : 1;
        QuietGlog quiet;
        ceres::Covariance c(co);
        std::vector<std::pair<const double *, const double *>> want;
        want.emplace_back(a->pb.theta, a->pb.theta);
        if (!c.Compute(want, a->problem.get())) {
            copy_message("the Jacobian is rank deficient (SuiteSparseQR rank < columns)", err,
                         err_size);
            return 0;
        }
        if (!c.GetCovarianceBlock(a->pb.theta, a->pb.theta, cov)) {
            copy_message("ceres::Covariance gave no block for theta", err, err_size);
            return 0;
        }
        return 1;
    } catch (const std::exception &e) {
        copy_message(e.what(), err, err_size);
    } catch (...) {
        copy_message("ceres::Covariance failed", err, err_size);
    }
    return 0;
}
