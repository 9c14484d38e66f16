/* fit_lsq.h - the C face of the Ceres adapter for block-arrowhead least
 * squares (ceres_fit.cc): many small blocks of unknowns v_b that each enter
 * only their own residuals, and one shared block theta that enters all of
 * them. That is the calibration problem of fit.h (v_b a run's cycle
 * unknowns, theta the fitted model parameters).
 *
 * Cost-function contract: fn(user, b, v, theta, r, J_v, J_theta) writes
 * block b's residuals r[0..m_b-1] at its unknowns v (n_b values) and theta
 * (ntheta values) and, where J_v / J_theta are not NULL, the Jacobians in
 * ROW-MAJOR order (Ceres' layout): J_v[i * n_b + j] = d r_i / d v_j,
 * J_theta[i * ntheta + j] = d r_i / d theta_j. It returns 1 on success and
 * 0 if the point cannot be evaluated (Ceres then shrinks the step). It is
 * called from several threads at once when threads > 1, for different
 * blocks. No C++ type or exception crosses this header.
 */
#ifndef VIBROFORCE_FIT_LSQ_H
#define VIBROFORCE_FIT_LSQ_H

#ifdef __cplusplus
extern "C" {
#endif

typedef int (*vf_arrow_fn)(void *user, long block, const double *v, const double *theta,
                           double *r, double *J_v, double *J_theta);

typedef struct vf_arrow_problem {
    long nblocks;
    const int *block_size;      /* n_b, <= 32 */
    const int *block_residuals; /* m_b */
    double *v;                  /* the blocks one after another, updated in place */
    int ntheta;
    double *theta;              /* updated in place */
    const double *theta_lo, *theta_hi; /* bounds, +-inf for none; may be NULL */
    vf_arrow_fn fn;
    void *user;
} vf_arrow_problem;

enum {
    VF_ARROW_SPARSE_SCHUR = 0,           /* the v blocks eliminated (group 0), SuiteSparse */
    VF_ARROW_SPARSE_NORMAL_CHOLESKY = 1, /* SuiteSparse CHOLMOD on J'J */
    VF_ARROW_DENSE_QR = 2
};

typedef struct vf_arrow_options {
    int max_iterations;
    double function_tolerance, parameter_tolerance, gradient_tolerance;
    int linear_solver; /* VF_ARROW_* */
    int threads;
} vf_arrow_options;

typedef struct vf_arrow_summary {
    int iterations;          /* Levenberg-Marquardt iterations */
    double initial_cost, final_cost; /* sum r^2 / 2 */
    int converged;           /* Ceres' CONVERGENCE */
    int usable;              /* CONVERGENCE or NO_CONVERGENCE: the point is a valid iterate */
    double total_s, linear_solver_s, jacobian_s, residual_s;
    char message[256];       /* Ceres' own words on why it stopped */
} vf_arrow_summary;

typedef struct vf_arrow vf_arrow; /* a ceres::Problem built over the caller's arrays */

/* NULL if out of memory or the problem cannot be built (message in err). */
vf_arrow *vf_arrow_new(const vf_arrow_problem *pb, char *err, int err_size);
void vf_arrow_free(vf_arrow *a); /* accepts NULL */

/* Levenberg-Marquardt from the current v and theta (updated in place). */
void vf_arrow_solve(vf_arrow *a, const vf_arrow_options *o, vf_arrow_summary *out);

/* ceres::Covariance of theta at the current point (SPARSE_QR on
 * SuiteSparse): cov (ntheta x ntheta, row-major) = the theta block of
 * (J'J)^-1, the residuals taken as unit-variance. Returns 1, or 0 when the
 * Jacobian is rank deficient or the computation fails (message in err). */
int vf_arrow_covariance(vf_arrow *a, int threads, double *cov, char *err, int err_size);

#ifdef __cplusplus
}
#endif

#endif
