/* fit.h - calibration of the model from measured forces (docs/model.md
 * section 11): the fitted model parameters and every run's cycle unknowns
 * (eqs 22-27, or the conditions of any cycle shape, section 8) solved as one
 * sparse least-squares problem by Ceres on SuiteSparse, the standard errors
 * and correlations of the fitted parameters from ceres::Covariance, and the
 * certification of every run at the fitted parameters. Also the reduction of
 * a raw force log to the per-run numbers the fit takes.
 *
 * The joint problem. Run i (one speed, one manipulator) has the nuisance
 * unknowns v_i: the 2 n_i boundary unknowns of its cycle (cycle.h; for the
 * paper's shape the six of eqs 22-27), and for a k_c observation also its
 * stiffness. Its residuals are
 *   c_i(v_i, theta) = 0   the cycle conditions (and, for k_c, F_min = 0),
 *                         as many as v_i has unknowns, which hold exactly at
 *                         the solution (to solver precision);
 *   d_i = (predicted - measured) / sd   one per measured value,
 * where the predictions are taken at v_i + delta_i, the cycle moved onto the
 * conditions by one Newton step (delta_i = -c_v^-1 c). So the data cannot
 * pull a run off its cycle: on the solution set the data rows' Jacobian
 * with respect to v_i is zero and with respect to theta it is the
 * implicit-function derivative d(prediction)/d(theta) along the cycle. The
 * Jacobian is then block-arrowhead (v_i blocks, theta dense) and the
 * Schur complement on theta is the reduced (profile) Fisher matrix.
 * Derivatives with respect to v_i are exact (closed forms); those with
 * respect to the model parameters are central differences (step 1e-6
 * relative): the closed forms are not differentiated in the parameters.
 */
#ifndef VIBROFORCE_FIT_H
#define VIBROFORCE_FIT_H

#include <stddef.h>

#include "vibroforce/params.h"
#include "vibroforce/steady.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VF_FIT_MAX_PARAMS 12

/* What a run measured. */
typedef enum vf_fit_kind {
    VF_FIT_RUN_FORCE = 0, /* a steady push against a wall: its mean (min, max) force */
    VF_FIT_RUN_KC = 1     /* the critical stiffness k_c at a speed and damping */
} vf_fit_kind;

/* The measured quantities, in this order in value[] and sd[]. */
enum { VF_FIT_MEAN = 0, VF_FIT_MIN = 1, VF_FIT_MAX = 2, VF_FIT_KC = 3, VF_FIT_NQ = 4 };

/* One run. NaN means "not given" throughout. */
typedef struct vf_fit_run {
    vf_fit_kind kind;
    double omega_rad_s;           /* required */
    double k_n_per_m, b_n_s_per_m;/* NaN: the shared manipulator (start or fitted);
                                     a k_c run ignores k_n_per_m */
    double object_mass_kg;        /* NaN: the start's; against a wall it does not
                                     enter the steady push */
    /* force mean, min, max (N) and k_c (N/m), with their standard
     * deviations; a value without an sd gets the unit weight of
     * vf_fit_result.sd_assumed (then every value must lack one) */
    double value[VF_FIT_NQ];
    double sd[VF_FIT_NQ];
} vf_fit_run;

VF_API void vf_fit_run_clear(vf_fit_run *r); /* every field NaN, kind FORCE */

/* A fitted parameter: a field ("r", "mu-static-forward") or a shorthand
 * ("mu-forward": one value shared by mu_static_forward and
 * mu_kinetic_forward; "mu": every platform and object coefficient) with
 * optional bounds. */
typedef struct vf_fit_param {
    char name[32];
    unsigned fields; /* VF_PARAM_BIT mask */
    double lo, hi;   /* -inf / +inf: unbounded (the field's domain still holds) */
} vf_fit_param;

/* Fills *out for a name; lo, hi unbounded. VF_ERR_INVALID_INPUT with the
 * name and why in *err (VF_INPUT_FIT; status.h) if it is not a parameter
 * or cannot be fitted from forces against a wall (omega is per run; the
 * object's mass and friction and g ... see the message). */
VF_API vf_status vf_fit_param_from_name(const char *name, vf_fit_param *out, vf_error *err);

typedef enum vf_fit_linear_solver {
    VF_FIT_SPARSE_SCHUR = 0,           /* per-run blocks eliminated, SuiteSparse (default) */
    VF_FIT_SPARSE_NORMAL_CHOLESKY = 1, /* J'J by CHOLMOD */
    VF_FIT_DENSE_QR = 2                /* the whole Jacobian dense: for comparison only */
} vf_fit_linear_solver;

typedef struct vf_fit_options {
    int max_iterations;         /* Levenberg-Marquardt iterations (default 100) */
    double function_tolerance;  /* relative cost change to stop (1e-12) */
    double parameter_tolerance; /* relative step to stop (1e-10) */
    double gradient_tolerance;  /* (1e-14) */
    vf_fit_linear_solver linear_solver;
    int threads;                /* Ceres evaluation and linear algebra threads (1) */
    /* identifiability: the largest condition index of the reduced Fisher
     * matrix scaled to unit diagonal (the data determine some combination
     * of the fitted parameters this many times worse than each alone);
     * above it the status is VF_ERR_UNIDENTIFIABLE (default 1e3) */
    double max_condition;
    int covariance;             /* compute standard errors (default 1) */
    int max_shape_restarts;     /* refits after a run changed its cycle shape (2) */
    vf_steady_options steady;   /* the certification's tolerances */
} vf_fit_options;

VF_API void vf_fit_options_default(vf_fit_options *o);

/* Per run, after the fit. */
typedef struct vf_fit_run_result {
    vf_status status;        /* certification at the fitted parameters */
    vf_status start_status;  /* the certified state at the start */
    double predicted[VF_FIT_NQ]; /* at the fitted parameters (k_c for a k_c run) */
    double residual[VF_FIT_NQ];  /* (predicted - measured) / sd, NaN where not measured */
    char cycle_shape[8 * VF_CYCLE_MAX_PHASES];
} vf_fit_run_result;

typedef struct vf_fit_result {
    vf_status status;
    char message[1024];      /* what failed and for which runs or parameters */
    int nparams;
    char name[VF_FIT_MAX_PARAMS][32];
    double start[VF_FIT_MAX_PARAMS], value[VF_FIT_MAX_PARAMS];
    double standard_error[VF_FIT_MAX_PARAMS]; /* NaN where not computed */
    /* row-major nparams x nparams */
    double covariance[VF_FIT_MAX_PARAMS * VF_FIT_MAX_PARAMS];
    double correlation[VF_FIT_MAX_PARAMS * VF_FIT_MAX_PARAMS];
    double chi2;             /* sum of squared data residuals */
    long measurements, dof;  /* dof = measurements - nparams */
    double reduced_chi2;     /* chi2 / dof */
    int sd_given;            /* 1: the data's sd; 0: unit weights, covariance scaled by chi2/dof */
    double sd_assumed_n;     /* the unit weight without sd (1 % of the median mean force) */
    double sd_estimated_n;   /* without sd: the noise the scatter implies, sd_assumed sqrt(chi2/dof) */
    double condition_index;  /* of the reduced Fisher matrix scaled to unit diagonal */
    unsigned unidentifiable; /* bit j: parameter j is in an unidentifiable combination */
    int iterations;          /* Levenberg-Marquardt iterations, all restarts */
    double solver_s;         /* time in ceres::Solve, all restarts */
    int shape_restarts;
    double initial_cost, final_cost;
    double max_cycle_residual; /* largest cycle condition residual after certification */
    long runs_not_certified;
    vf_params fitted;        /* the start with the fitted values set */
} vf_fit_result;

/* Fits params[0..nparams-1] to the runs, starting from *start (which also
 * gives every parameter that is not fitted; a fitted k or b starts from the
 * data's value where the runs give one, which must then be the same for
 * all). runs_out (nruns entries, may
 * be NULL) gets each run's result. Statuses: VF_OK; VF_ERR_INVALID_INPUT
 * (bad runs, parameters or bounds; message says which); VF_ERR_FIT_START
 * (a run has no certified state at the start: message names it);
 * VF_ERR_UNIDENTIFIABLE (parameters named in message and the
 * `unidentifiable` mask; standard errors NaN); VF_ERR_NOT_CONVERGED;
 * VF_ERR_FIT_NOT_CERTIFIED (runs named); VF_ERR_NO_MEMORY. On every status
 * but the input errors the fields hold the last iterate. */
VF_API vf_status vf_fit_solve(const vf_params *start, const vf_fit_run *runs, long nruns,
                       const vf_fit_param *params, int nparams, const vf_fit_options *o,
                       vf_fit_result *out, vf_fit_run_result *runs_out);

/* The parameters at theta (values in params order) on top of *start. */
VF_API void vf_fit_apply(const vf_params *start, const vf_fit_param *params, int nparams,
                  const double *theta, vf_params *out);

/* ---- raw force logs ---------------------------------------------------- */

typedef struct vf_trace_options {
    long min_cycles;       /* fewest steady cycles to accept (default 20) */
    double max_truncation; /* the transient cut off is at most this fraction of
                              the cycles (default 0.5) */
} vf_trace_options;

VF_API void vf_trace_options_default(vf_trace_options *o);

/* What a force log at a known motor speed reduces to. Each actuation cycle
 * (2 pi / omega, from the first sample on) gives its mean (trapezoid rule
 * over the cycle, ends interpolated), min and max; the transient is cut
 * where the standard error of the remaining cycles' mean is smallest
 * (White's MSER rule on the per-cycle means). The fit
 * takes mean = average of the per-cycle means with its standard error, and
 * min, max of the cycle-averaged waveform (the samples folded on the motor
 * angle into bins, averaged over the cycles), whose noise falls as
 * 1/sqrt(cycles), with the standard error of the mean in that bin:
 * per-cycle min and max of noisy samples are biased outward by the noise. */
typedef struct vf_trace_stats {
    long samples, cycles_total, cycles_used;
    double t_steady_s;       /* where the steady part starts */
    double sample_rate_hz;   /* median */
    /* per-cycle statistics over the steady part: average and spread (sd) */
    double cycle_mean_n, cycle_mean_sd_n;
    double cycle_min_n, cycle_min_sd_n;
    double cycle_max_n, cycle_max_sd_n;
    /* what the fit takes */
    double mean_n, mean_se_n;
    double wave_min_n, wave_min_se_n, wave_max_n, wave_max_se_n;
    int bins;
    double noise_sd_n;       /* scatter of the samples about the averaged waveform */
    /* the sampling's own error, included in the standard errors above (a
     * noise-free log still has one), the noise's share taken out: for the
     * mean, the trapezoid rule's (|all samples - every other sample|); for
     * min and max, half the larger step from the extreme bin to a
     * neighbour (a bin's offset from a smooth extreme or a slip's kink) */
    double sampling_mean_n, sampling_min_n, sampling_max_n;
    /* the least-squares trend of the per-cycle means across the cycles
     * used (N) where it is significant and beyond 3 standard errors of the
     * mean (else 0): then it is in every standard error above, and beyond
     * 1 % of the mean the trace is refused as not settled */
    double drift_n;
} vf_trace_stats;

/* t strictly increasing and finite, force finite. VF_ERR_INVALID_INPUT with
 * why in *err (the first bad sample's index; status.h) otherwise, or when
 * fewer than min_cycles steady cycles or fewer than 8 samples per cycle
 * remain. */
VF_API vf_status vf_trace_analyze(const double *t_s, const double *force_n, long n,
                                  double omega_rad_s, const vf_trace_options *o,
                                  vf_trace_stats *out, vf_error *err);

/* 1 if a run's measured minimum force says the manipulator let go (or
 * pushes in impulses): min below 3 sd of 0, or below 1 % of the mean when
 * no sd is given. The model's steady push keeps contact, so such a run is
 * refused. */
VF_API int vf_fit_run_detached(const vf_fit_run *r);

#ifdef __cplusplus
}
#endif

#endif
