/* design.h - inverse design: the manipulator (damping b and an aluminium
 * flexure of thickness t, length l, width B, so k = E B t^3 / (4 l^3),
 * eq 35) and the motor speed omega that give a target mean force with
 * limited ripple, a margin below k_c (docs/model.md section 5) and a flexure
 * that neither yields nor bends beyond linear beam theory.
 *
 * Constraints, each <= 0 when met:
 *   force       |F_mean - F| <= tol                          (eq 31 as a band)
 *   ripple      (F_max - F_min) / F_mean <= max_ripple
 *   margin      k <= (1 - margin) k_c(omega, b)
 *   stress      6 F_max l / (B t^2) * safety <= yield          (eq 32's beam)
 *   deflection  F_max / k <= max_deflection * l  (small deflections: eqs 32-35 hold)
 * Every evaluation is a certified steady state; a point without one
 * cannot be feasible. Objectives: ripple, omega or stress.
 *
 * Robust design (problem.robust set): the model parameters are uncertain,
 * given by n samples that are the same at every evaluation (common random
 * numbers, so the objective and constraints are deterministic functions of
 * the design), and two chance constraints replace the force band:
 *   p_attached       P(certified steady push at the design) >= p_attached,
 *                    as the (1 - p_attached) quantile of the samples'
 *                    contact margin F_min / F_mean (-1 for a sample without
 *                    a certified push) being >= 0
 *   force_quantiles  the q_lo and q_hi quantiles of F_mean over the
 *                    certified samples within F +- tol
 * Ripple, margin, stress and deflection stay those of the nominal model.
 */
#ifndef VIBROFORCE_DESIGN_H
#define VIBROFORCE_DESIGN_H

#include "vibroforce/steady.h"
#include "vibroforce/uq.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vf_objective { VF_OBJ_RIPPLE = 0, VF_OBJ_OMEGA, VF_OBJ_STRESS } vf_objective;

VF_API const char *vf_objective_str(vf_objective o);
/* VF_OK, or VF_ERR_INVALID_INPUT for a name that is not ripple, omega or stress */
VF_API vf_status vf_objective_parse(const char *s, vf_objective *o);

#define VF_DESIGN_NCONS 8 /* force above, force below, ripple, margin, stress, deflection,
                             p_attached, force_quantiles (the last two: robust design only) */

/* The samples of a robust design: n points of d uncertain inputs, each a
 * model field or a friction shorthand (ids as study.h's axes: a field, or
 * VF_PARAM_COUNT + the index of a vf_param_alias), values row-major in x
 * (caller-owned, n x d), and the chance constraints. */
typedef struct vf_design_robust {
    long n;
    int d;
    int id[VF_UQ_MAX_DIM];
    const double *x;
    double p_attached;   /* in (0, 1) */
    double q_lo, q_hi;   /* 0 <= q_lo < q_hi <= 1 */
} vf_design_robust;
VF_API const char *vf_design_constraint_name(int i);

typedef struct vf_design_problem {
    vf_params params;          /* platform and friction; k, b, omega are designed */
    double force_n, force_tol_n;
    double max_ripple;         /* dimensionless */
    double margin;             /* in [0, 1) */
    double omega_lo, omega_hi; /* rad/s; 0, 0: from the onset to 0.99 lift-off */
    double b_lo, b_hi;         /* N s/m, > 0 */
    double t_lo, t_hi, len_lo, len_hi, width_lo, width_hi; /* m; lo = hi fixes one */
    double E_pa, yield_pa, safety;
    double max_deflection;     /* tip deflection over length */
    vf_objective objective;
    int global;                /* ISRES before the local search */
    int starts;                /* local searches (COBYLA) from a Halton sequence */
    int threads;               /* the result does not depend on it */
    int maxeval;               /* per local search */
    vf_steady_options steady;
    const vf_design_robust *robust; /* NULL: the nominal design */
} vf_design_problem;

/* 30 mN +- 1 %, ripple <= 5 %, margin 0.2, omega from the onset to
 * 0.99 lift-off, b in [1e-4, 0.1], t in [20, 500] um, l in [5, 30] mm,
 * B in [2, 15] mm, aluminium (E = 70 GPa, yield 240 MPa), safety 2,
 * deflection <= 10 % of l, minimise ripple, 6 starts. */
VF_API void vf_design_problem_default(vf_design_problem *p);

/* Checks the problem: ranges not empty or inverted, margin in [0, 1), ...
 * Returns VF_ERR_INVALID_INPUT with the offending option in *err
 * (VF_INPUT_DESIGN, its name "force-tol", "b-range", ...; status.h). */
VF_API vf_status vf_design_check(const vf_design_problem *p, vf_error *err);

/* One line with every setting (for the headers of study files). */
VF_API void vf_design_describe(const vf_design_problem *p, char *buf, size_t n);

typedef struct vf_design_result {
    vf_status status;          /* VF_OK, VF_ERR_INFEASIBLE, ... */
    double k_n_per_m, b_n_s_per_m, omega_rad_s;
    double thickness_m, length_m, width_m;
    vf_steady state;           /* certified steady state at the design */
    double k_c_n_per_m;        /* at the design's omega and b */
    double stress_pa, safety_factor, deflection_m;
    double constraint[VF_DESIGN_NCONS]; /* values at the design (<= 0 met) */
    char active[256];          /* constraints and bounds at their limit */
    const char *violated;      /* when infeasible: the constraint that could not be met */
    char violated_all[160];    /* when infeasible: every constraint not met, worst first */
    int nlopt_result;
    const char *nlopt_result_str;
    long evaluations;
    int best_start;
} vf_design_result;

/* The best design found; VF_ERR_INFEASIBLE with the closest design found
 * (smallest largest violation) when none meets every constraint. */
VF_API vf_status vf_design_solve(const vf_design_problem *p, vf_design_result *out);

#ifdef __cplusplus
}
#endif

#endif
