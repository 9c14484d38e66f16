/* steady.h - the periodic push against a wall (MODEL.md sections 5-6):
 * the six conditions (22)-(27) solved as nonlinear least squares by Ceres,
 * then certified against every physical check, and the transmitted force
 * of eqs 29-30.
 *
 * The assumed cycle (Fig. 10): stuck at deformation x1 until the drive
 * breaks friction at theta1; forward slip to v = 0 at theta2 (x2); reverse
 * slip at once to v = 0 at theta3 (x3 = x1); stuck until theta1 + 2 pi.
 * Angles are absolute motor angles, theta1 in [0, 2 pi).
 *
 * A result is VF_OK only when it is certified: residuals at tolerance,
 * theta1 < theta2 < theta3 < theta1 + 2 pi, v > 0 inside the forward and
 * v < 0 inside the reverse phase (from the first roots of the closed-form
 * velocity, not sampling), reverse slip really starting at theta2, static
 * friction holding over the whole stick interval, and contact kept
 * (x1 > 0, k x + b v > 0 throughout). Otherwise the status names the first
 * check that failed and the numbers are those of the rejected root.
 */
#ifndef VIBROFORCE_STEADY_H
#define VIBROFORCE_STEADY_H

#include "vibroforce/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Initial guesses the solver may use (steady.c explains them). */
enum {
    VF_GUESS_WARM = 1,  /* the caller's neighbour (vf_steady_solve_from) */
    VF_GUESS_SOFT = 2,  /* the soft-spring limit */
    VF_GUESS_SHOOT = 4, /* shooting on the exact dynamics; also decides
                           "detaches" when no attached cycle exists */
    VF_GUESS_ALL = 7
};

typedef struct vf_steady_options {
    double residual_tol;   /* max dimensionless residual norm (default 1e-10) */
    int max_iterations;    /* Levenberg-Marquardt iterations (default 60) */
    double min_phase_rad;  /* shortest phase that counts as a slip (1e-6) */
    unsigned guesses;      /* VF_GUESS_* to try, in this order (default all) */
} vf_steady_options;

void vf_steady_options_default(vf_steady_options *o);

typedef struct vf_steady {
    vf_status status;
    double x1_m, x2_m, x3_m;
    double theta1_rad, theta2_rad, theta3_rad;
    double force_mean_n;       /* exact period mean, stick included */
    double force_mean_eq30_n;  /* eq 30: mean of the two phase means */
    double force_min_n, force_max_n;
    double ripple;             /* (max - min) / mean, dimensionless */
    double residual_norm;      /* dimensionless 2-norm of (22)-(27) */
    int iterations;            /* Levenberg-Marquardt iterations used */
    double omega_rad_s;        /* the speed this state is for */
} vf_steady;

/* Per-thread solver memory (a ceres::TinySolver and cached onset speeds),
 * allocated once; reuse it for every point of a sweep. */
typedef struct vf_steady_workspace vf_steady_workspace;
vf_steady_workspace *vf_steady_workspace_new(void);
void vf_steady_workspace_free(vf_steady_workspace *ws); /* accepts NULL */

/* Cold solve: initial guesses from the physics (steady.c explains them). */
vf_status vf_steady_solve(vf_steady_workspace *ws, const vf_params *p,
                          const vf_steady_options *o, vf_steady *out);

/* Warm solve from a neighbour's solution (continuation); falls back to the
 * cold guesses if that does not give a certified state. */
vf_status vf_steady_solve_from(vf_steady_workspace *ws, const vf_params *p,
                               const vf_steady_options *o,
                               const vf_steady *guess, vf_steady *out);

/* Certifies a candidate (x1, x2, x3, theta1, theta2, theta3) and fills
 * every output field; the status names the first failed check. */
vf_status vf_steady_certify(const vf_params *p, const vf_steady_options *o,
                            const double x_m[3], const double theta_rad[3],
                            vf_steady *out);

/* The locomotion onset used to reject speeds below it (cached per
 * platform in the workspace). */
double vf_steady_onset_rad_s(vf_steady_workspace *ws, const vf_params *p);

#ifdef __cplusplus
}
#endif

#endif
