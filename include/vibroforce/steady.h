/* steady.h - the periodic push against a wall (docs/model.md sections 5, 6 and 8):
 * the six conditions (22)-(27) solved as nonlinear least squares by Ceres,
 * then certified against every physical check, and the transmitted force
 * of eqs 29-30.
 *
 * The paper's cycle (Fig. 10): stuck at deformation x1 until the drive
 * breaks friction at theta1; forward slip to v = 0 at theta2 (x2); reverse
 * slip at once to v = 0 at theta3 (x3 = x1); stuck until theta1 + 2 pi.
 * Angles are absolute motor angles, theta1 in [0, 2 pi). It is solved
 * first (the fast path). Where it does not certify, a periodic push of any
 * other shape (continuous slip, a stick at reversal, several slip
 * episodes: cycle.c) is found from the event-driven simulator and solved
 * with its mode sequence fixed (docs/model.md section 8).
 *
 * A result is VF_OK only when it is certified: residuals at tolerance,
 * every phase longer than min_phase_rad and the phases filling one period,
 * the velocity of the right sign strictly inside every slip (from the
 * first roots of the closed-form velocity, not sampling), static friction
 * holding over every stick and broken on its rising side where the stick
 * ends, the platform really slipping on where a slip ends in a reversal,
 * and contact kept (x > 0, k x + b v > 0 throughout). Otherwise the status
 * names the first check that failed and the numbers are those of the
 * rejected root.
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
    VF_GUESS_DISCOVER = 8, /* the cycle of any shape the event-driven
                              simulator settles into (cycle.c) */
    VF_GUESS_ALL = 15
};

typedef struct vf_steady_options {
    double residual_tol;   /* max dimensionless residual norm (default 1e-10) */
    int max_iterations;    /* Levenberg-Marquardt iterations (default 60) */
    double min_phase_rad;  /* shortest phase that counts as a slip (1e-6) */
    unsigned guesses;      /* VF_GUESS_* to try, in this order (default all) */
} vf_steady_options;

VF_API void vf_steady_options_default(vf_steady_options *o);

/* One phase of a periodic push: the platform sticks or slips. Every phase
 * boundary has v = 0 (a slip starts from rest and ends at rest), so a phase
 * is fixed by its mode, the angle at which it starts and the deformation
 * there. */
#define VF_CYCLE_MAX_PHASES 12
typedef struct vf_cycle_phase {
    int mode;          /* -1 reverse slip, 0 stick, 1 forward slip (vf_mode) */
    double theta_rad;  /* absolute angle at which it starts */
    double x_m;        /* deformation there */
} vf_cycle_phase;

typedef enum vf_stability {
    VF_STABILITY_UNKNOWN = -1,
    VF_UNSTABLE = 0,   /* the largest Floquet multiplier is outside the unit circle */
    VF_STABLE = 1      /* inside: the simulator settles into this orbit */
} vf_stability;

VF_API const char *vf_stability_str(vf_stability s);

typedef struct vf_steady {
    vf_status status;
    /* The paper's variables (Fig. 10): the first forward slip of the cycle
     * starts at theta1 in [0, 2 pi) with deformation x1 and ends at theta2
     * (x2); the next reverse slip ends at theta3 (x3). For the paper's
     * shape x3 = x1 and the stick lasts to theta1 + 2 pi; for continuous
     * slip theta3 = theta1 + 2 pi. */
    double x1_m, x2_m, x3_m;
    double theta1_rad, theta2_rad, theta3_rad;
    double force_mean_n;       /* exact period mean, stick included */
    double force_mean_eq30_n;  /* eq 30: mean of the two phase means (paper's shape only) */
    double force_min_n, force_max_n;
    double ripple;             /* (max - min) / mean, dimensionless */
    double residual_norm;      /* dimensionless 2-norm of the cycle conditions */
    int iterations;            /* Levenberg-Marquardt iterations used */
    double omega_rad_s;        /* the speed this state is for */
    /* the whole cycle, from the first forward slip on, in time order */
    int nphases;
    vf_cycle_phase phase[VF_CYCLE_MAX_PHASES];
    char cycle_shape[8 * VF_CYCLE_MAX_PHASES]; /* "stick-fwd-rev", "fwd-rev", ... */
    /* the return map of the orbit (a Poincare section at a phase boundary):
     * its largest Floquet multiplier, real with its sign, or the modulus of
     * a complex pair; stable when |slope| < 1 */
    double return_map_slope;
    vf_stability stability;
    /* error estimate of x1 relative to x1 from the Newton correction at the
     * solution and the rounding level of the residuals: large where the
     * slope is close to 1 (near the onset) */
    double x1_rel_error_est;
} vf_steady;

/* Per-thread solver memory (a ceres::TinySolver and cached onset speeds),
 * allocated once; reuse it for every point of a sweep. */
typedef struct vf_steady_workspace vf_steady_workspace;
VF_API vf_steady_workspace *vf_steady_workspace_new(void);
VF_API void vf_steady_workspace_free(vf_steady_workspace *ws); /* accepts NULL */

/* Cold solve: initial guesses from the physics (steady.c explains them). */
VF_API vf_status vf_steady_solve(vf_steady_workspace *ws, const vf_params *p,
                          const vf_steady_options *o, vf_steady *out);

/* Warm solve from a neighbour's solution (continuation); falls back to the
 * cold guesses if that does not give a certified state. */
VF_API vf_status vf_steady_solve_from(vf_steady_workspace *ws, const vf_params *p,
                               const vf_steady_options *o,
                               const vf_steady *guess, vf_steady *out);

/* Certifies a candidate (x1, x2, x3, theta1, theta2, theta3) and fills
 * every output field; the status names the first failed check. */
VF_API vf_status vf_steady_certify(const vf_params *p, const vf_steady_options *o,
                            const double x_m[3], const double theta_rad[3],
                            vf_steady *out);

/* The locomotion onset used to reject speeds below it (cached per
 * platform in the workspace). */
VF_API double vf_steady_onset_rad_s(vf_steady_workspace *ws, const vf_params *p);

#ifdef __cplusplus
}
#endif

#endif
