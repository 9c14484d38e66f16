/* signal.h - closed-form functions of the time tau since a phase began.
 *
 * Every phase of the 1-D model (MODEL.md sections 3-4, the paper's eqs 15-21)
 * is a linear ODE  m y'' + c y' + k y = F0 + Fc cos(omega tau) + Fs sin(omega tau)
 * whose solution, and every quantity built from it (velocity, contact force
 * k x + b v, friction margins), has the one form
 *
 *   y(tau) = e^{-alpha tau} (C c_q(tau) + D s_q(tau))          homogeneous mode
 *          + p0 + p1 tau + p2 tau^2                             polynomial
 *          + P cos(omega tau) + Q sin(omega tau)                sinusoid
 *
 * with q = alpha^2 - wn2, c_q = cos(beta tau), s_q = sin(beta tau) / beta for
 * q = -beta^2 < 0 (underdamped), c_q = 1, s_q = tau at q = 0 (critical) and
 * c_q = cosh(gamma tau), s_q = sinh(gamma tau) / gamma for q = gamma^2 > 0
 * (overdamped). c_q and s_q are entire functions of q, evaluated by their
 * power series near q tau^2 = 0, so a signal is continuous across critical
 * damping b^2 = 4 k M to rounding: no regime switch, no division by beta.
 *
 * The first-crossing locator brackets with rigorous derivative bounds
 * (a Taylor polynomial plus a bound on the third derivative), so it cannot
 * step over a pair of close roots, and refines by safeguarded Newton.
 */
#ifndef VIBROFORCE_SIGNAL_H
#define VIBROFORCE_SIGNAL_H

#include "vibroforce/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vf_signal {
    double alpha_1_s;   /* decay rate of the mode, c / (2 m) */
    double wn2_1_s2;    /* undamped natural frequency squared, k / m (0: no spring) */
    double C, D;        /* mode coefficients: y_mode(0) = C, y_mode'(0) = D - alpha C */
    double p0, p1, p2;  /* polynomial coefficients */
    double P, Q;        /* sinusoid coefficients */
    double omega_rad_s; /* sinusoid angular frequency */
    double mag;         /* size of the terms the coefficients were computed
                           from: sets the rounding level (see first_crossing);
                           differentiating multiplies it by the fastest rate */
    double err, err_mode; /* the same size followed part by part: err_mode, the
                           part in the mode coefficients, is multiplied by the
                           mode's own rate alpha + sqrt|q| when differentiated,
                           the rest (err - err_mode) by omega. A
                           tighter estimate than mag, used to judge whether a
                           search can decide (VF_SIGNAL_RESOLUTION) */
} vf_signal;

/* A zero signal whose mode has rate alpha and wn2, sinusoid frequency omega. */
VF_API void vf_signal_zero(vf_signal *s, double alpha_1_s, double wn2_1_s2,
                    double omega_rad_s);

/* The two mode functions at tau: e^{-alpha tau} c_q(tau), e^{-alpha tau}
 * s_q(tau). With them, the mode with any coefficients (C, D) is
 * C ec + D es and d/dtau maps (C, D) to (D - alpha C, q C - alpha D). */
VF_API void vf_signal_mode_basis(const vf_signal *s, double tau_s, double *ec,
                          double *es);

/* y and its derivatives up to order nder (<= 4) at tau: out[0..nder]. */
VF_API void vf_signal_eval(const vf_signal *s, double tau_s, int nder, double *out);
VF_API double vf_signal_value(const vf_signal *s, double tau_s);

/* out = d/dtau in (out may alias in). */
VF_API void vf_signal_deriv(const vf_signal *in, vf_signal *out);

/* y += a * x. The modes must match (same alpha, wn2) unless one of them is
 * zero; the sinusoid frequencies likewise. Returns VF_ERR_INVALID_INPUT if
 * they do not. */
VF_API vf_status vf_signal_axpy(double a, const vf_signal *x, vf_signal *y);

/* Adds A cos(theta) + B sin(theta) with theta = theta0 + omega tau, i.e. a
 * sinusoid given in absolute motor angle, and a constant c. */
VF_API void vf_signal_add_angle_sinusoid(vf_signal *s, double A_cos, double B_sin,
                                  double theta0_rad, double c);

/* out(u) = in(tau0 + u): the same function with its origin moved to tau0. */
VF_API void vf_signal_shift(const vf_signal *in, double tau0_s, vf_signal *out);

/* Exact integral of y over [tau0, tau1]. Needs wn2 > 0 if the mode is not
 * zero (every contact phase has k > 0). */
VF_API double vf_signal_integral(const vf_signal *s, double tau0_s, double tau1_s);

/* A rigorous bound on |d^n y / dtau^n| over [tau0, tau1], tau0 >= 0. */
VF_API double vf_signal_deriv_bound(const vf_signal *s, int n, double tau0_s,
                             double tau1_s);

/* Outcome of the searches below. A negative value is not a decision:
 * the caller must treat it as neither "crossing" nor "no crossing" and
 * report it (vibroforce maps it to VF_ERR_PRECISION or VF_ERR_BUDGET). */
typedef enum vf_signal_result {
    VF_SIGNAL_GAVE_UP = -2,   /* the work budget (VF_SIGNAL_STEP_BUDGET steps) ran
                                 out first: too many oscillations in the interval */
    VF_SIGNAL_UNDECIDED = -1, /* precision lost: the rounding level of y is more than
                                 VF_SIGNAL_RESOLUTION of the size y reaches, or a
                                 coefficient or the interval is not finite */
    VF_SIGNAL_NO_CROSSING = 0,/* first_crossing: sign * y >= -rounding level throughout */
    VF_SIGNAL_OK = 0,         /* range: min and max found */
    VF_SIGNAL_CROSSING = 1    /* first_crossing: a crossing, located */
} vf_signal_result;

/* The status of a search result: VF_ERR_BUDGET for VF_SIGNAL_GAVE_UP,
 * VF_ERR_PRECISION for VF_SIGNAL_UNDECIDED, VF_OK for a decision. */
VF_API vf_status vf_signal_status(vf_signal_result r);

/* Steps (bracketing steps of first_crossing, summed over all the searches
 * of one vf_signal_range call) before a search gives up. A step covers at
 * most an eighth of an oscillation, so one first_crossing covers some 2000
 * oscillations of the drive or of the mode, and a range, which locates two
 * extrema per oscillation, some 1300. The model needs far fewer: the
 * largest counts over the paper's studies, the test suite and the
 * simulations are about 450 steps for one search and 320 for one range. */
#define VF_SIGNAL_STEP_BUDGET 20000L

/* Largest rounding level, as a fraction of the size y reaches, at which a
 * search still decides: a decision then rests on values with at least six
 * significant digits. Only parameters far outside the physical range
 * (damping ratios near 1e7 and beyond, where the slow and fast modes of an
 * overdamped phase differ by more than the digits a double holds) reach it. */
#define VF_SIGNAL_RESOLUTION 1e-6

/* The rounding level of y on [tau0, tau1]: 32 eps times the larger of the
 * size of its terms there (vf_signal_deriv_bound of order 0) and `mag`, a
 * bound with a wide margin on the error of any value of y computed there.
 * Values within it of 0 cannot be told from 0. (Whether a search can
 * decide at all is judged on the same expression with `err` in place of
 * `mag`, which does not charge the slow mode of a soft spring with the
 * drive's rate.) */
VF_API double vf_signal_rounding_level(const vf_signal *s, double tau0_s, double tau1_s);

/* First tau in (0, tau_max] at which sign * y(tau) drops below zero, given
 * that sign * y >= 0 just after tau = 0 (up to rounding, see below).
 * Returns VF_SIGNAL_CROSSING with *tau_root (located to a few ulp) if
 * there is one, VF_SIGNAL_NO_CROSSING if sign * y stays >= -rho on the
 * whole interval, where rho = vf_signal_rounding_level(s, 0, tau_max):
 * dips shallower than the rounding level are not crossings. A crossing is
 * reported only where sign * y < -rho, so it is certain.
 * Before deciding it checks that the decision can be trusted: rho (with
 * err for mag) must be at most VF_SIGNAL_RESOLUTION times the size y reaches (the largest |y|
 * over the interval and over one period 2 pi / omega of its sinusoid
 * frequency, so that a signal starting at a structural zero, a velocity at
 * the start of a slip, is judged by what it does after). If it is not,
 * the coefficients have lost the digits the answer depends on and the
 * result is VF_SIGNAL_UNDECIDED; after VF_SIGNAL_STEP_BUDGET steps it is
 * VF_SIGNAL_GAVE_UP. On every result but VF_SIGNAL_CROSSING, *tau_root is
 * NaN. tau_max <= 0 or NaN: VF_SIGNAL_NO_CROSSING (an empty interval). */
VF_API vf_signal_result vf_signal_first_crossing(const vf_signal *s, double sign,
                                          double tau_max_s, double *tau_root_s);

/* Minimum and maximum of y over [tau0, tau1] from its endpoints and the
 * roots of y' (all of them, located in turn by first_crossing, sharing one
 * budget of VF_SIGNAL_STEP_BUDGET steps). Returns VF_SIGNAL_OK, or
 * VF_SIGNAL_UNDECIDED / VF_SIGNAL_GAVE_UP as first_crossing does (y or y'
 * not resolved, budget spent), in which case every output is NaN. Any
 * output may be NULL.
 * Consistency with first_crossing: the values are those of the same
 * closed form, so if first_crossing(s, +1, ...) finds no crossing on the
 * interval, min >= -rho, and if it finds one, min < 0 (the caller that
 * needs y > 0 therefore checks min > 0 as well: a min in [-rho, 0] is a
 * touch of zero within rounding). */
VF_API vf_signal_result vf_signal_range(const vf_signal *s, double tau0_s, double tau1_s,
                                 double *min, double *max, double *tau_min_s,
                                 double *tau_max_s);

/* Solution of m y'' + c y' + k y = F0 + Fc cos(omega tau) + Fs sin(omega tau)
 * with y(0) = y0, y'(0) = v0. Requires m > 0, c >= 0, k >= 0, and c = 0
 * whenever k = 0 (free motion). VF_ERR_RESONANCE if c = 0 and k = m omega^2
 * with a nonzero sinusoid. VF_ERR_PRECISION if the solution cannot be
 * represented: a rate (c / 2m, k / m, their combination q) or a
 * coefficient overflows, as with c or k near 1e150 and beyond. */
VF_API vf_status vf_oscillator(double m, double c, double k, double F0, double Fc,
                        double Fs, double omega_rad_s, double y0, double v0,
                        vf_signal *out);

#ifdef __cplusplus
}
#endif

#endif
