/* lsq.h - the C face of the Ceres least-squares adapter (ceres_lsq.cc).
 *
 * Cost-function contract (after Ceres' tiny_solver.h): f(user, x, r, J)
 * writes the n residuals r[0..n-1] at the n parameters x and, when J is not
 * NULL, the Jacobian in COLUMN-MAJOR order, J[i + n * j] = d r_i / d x_j.
 * It returns 1 on success and 0 if the point cannot be evaluated (Ceres
 * then shrinks the step). Square systems only: n residuals, n unknowns.
 * No C++ type or exception crosses this header.
 */
#ifndef VIBROFORCE_LSQ_H
#define VIBROFORCE_LSQ_H

#ifdef __cplusplus
extern "C" {
#endif

typedef int (*vf_lsq_fn)(void *user, const double *x, double *r, double *J);

typedef struct vf_lsq_options {
    int max_iterations;
    double cost_threshold;      /* stop when ||r||^2 / 2 falls below it */
    double parameter_tolerance; /* relative step size */
    double gradient_tolerance;
    double initial_trust_region_radius; /* large: start as Gauss-Newton */
} vf_lsq_options;

typedef struct vf_lsq_summary {
    int iterations;
    double initial_cost, final_cost; /* ||r||^2 / 2 */
    int converged;                   /* the solver's own stopping test was met */
} vf_lsq_summary;

/* A ceres::TinySolver for 6 residuals in 6 unknowns with all its memory
 * allocated here, once: vf_tiny6_solve() itself allocates nothing. */
typedef struct vf_tiny6 vf_tiny6;
vf_tiny6 *vf_tiny6_new(void);
void vf_tiny6_free(vf_tiny6 *s); /* accepts NULL */
/* Levenberg-Marquardt from x (updated in place). */
void vf_tiny6_solve(vf_tiny6 *s, vf_lsq_fn f, void *user, double x[6],
                    const vf_lsq_options *o, vf_lsq_summary *out);

/* The same for n residuals in n unknowns, n <= VF_TINYN_MAX, sized at
 * run time: memory is allocated on the first solve of a size and reused
 * while the size stays (the periodic orbits of cycle.c: 2 unknowns per
 * phase). */
#define VF_TINYN_MAX 32
typedef struct vf_tinyn vf_tinyn;
vf_tinyn *vf_tinyn_new(void);
void vf_tinyn_free(vf_tinyn *s); /* accepts NULL */
void vf_tinyn_solve(vf_tinyn *s, int n, vf_lsq_fn f, void *user, double *x,
                    const vf_lsq_options *o, vf_lsq_summary *out);

/* The workspace's own solver for the 8-unknown k_c boundary (steady.c,
 * used by inverse.c) */
struct vf_steady_workspace;
vf_tinyn *vf_steady_workspace_kc_solver(struct vf_steady_workspace *ws);

/* The full ceres::Solver (Levenberg-Marquardt, DENSE_QR) for an n x n
 * system, n <= 8: used for the 7-unknown augmented system of eq 31. */
void vf_ceres_solve(int n, vf_lsq_fn f, void *user, double *x,
                    const vf_lsq_options *o, vf_lsq_summary *out);

#ifdef __cplusplus
}
#endif

#endif
