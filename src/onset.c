/* onset.c - critical speeds: eqs 6 and 7 of the paper for each direction,
 * lift-off, and the onset of net locomotion (docs/model.md section 2),
 * which the paper does not have; see onset.h.
 *
 * Single coefficient (the paper's law): everything depends on the drive
 * only through rho = A / W_eff, W_eff = (M + M_O + 2m) g: dividing the slip
 * equation M x'' = A sin(th) - mu (W_eff + A cos(th)) by W_eff shows that
 * the slip angles do not depend on M or omega. The forward slip of the
 * free platform starts where rho (sin th - mu cos th) = mu (rising side)
 * and ends at the first zero th_e of
 *     u(th) = integral_{th_s}^{th} rho (sin t - mu cos t) - mu dt.
 * The platform then sticks unless Phi = rho (sin th_e + mu cos th_e) + mu
 * is negative (reverse static friction broken at th_e). Phi(rho) > 0 just
 * above omega_c_min (tiny slips, separated and mirror images of each
 * other: zero net drift); the onset is the smallest rho with Phi = 0.
 *
 * Any other law: the mirror symmetry is broken and the drift of the free
 * platform is not zero once either direction breaks away. If forward
 * breaks first, forward locomotion begins at its breakaway speed (eq 7
 * with mu_static_forward, closed form). Otherwise the drift per cycle of
 * the free platform's periodic motion (locomotion.c, the event-driven
 * simulator) is scanned upward from the forward breakaway and refined by
 * Brent's method to 1e-10 where it turns positive (onset_forward).
 * vf_onset_above answers "is this speed above the onset" with only as
 * much of either search as that needs.
 */
#include "vibroforce/onset.h"

#include <math.h>
#include <string.h>

#include "internal.h"
#include "root1d.h"
#include "vibroforce/locomotion.h"
#include "vibroforce/signal.h"

const char *vf_onset_method_str(vf_onset_method m)
{
    switch (m) {
    case VF_ONSET_MERGE: return "slips_merge";
    case VF_ONSET_BREAKAWAY: return "breakaway";
    default: return "free_drift";
    }
}

/* mu_s (W + A cos th) + mu_sO M_O g = mu_s g (M + M_O' + 2m) with
 * M_O' = M_O mu_sO / mu_s: written so that with one coefficient it is
 * exactly the paper's mu g (M + M_O + 2m) of eqs 6, 7 */
static double breakaway_load_n(const vf_params *p, double MO, int dir)
{
    const double mu = vf_mu_static(p, dir), muO = p->object_mu_static;
    if (muO == mu)
        return mu * p->g_m_s2 * (p->M_kg + MO + 2.0 * p->m_kg);
    return mu * p->g_m_s2 * (p->M_kg + 2.0 * p->m_kg) + muO * MO * p->g_m_s2;
}

double vf_omega_c_rad_s(const vf_params *p, double MO, double theta)
{
    const double mu = p->mu_static_forward;
    const double den = 2.0 * p->m_kg * p->r_m * (sin(theta) - mu * cos(theta));
    if (!(den > 0.0))
        return NAN;
    return sqrt(breakaway_load_n(p, MO, 1) / den);
}

double vf_omega_c_min_dir_rad_s(const vf_params *p, double MO, int dir)
{
    const double mu = vf_mu_static(p, dir);
    return sqrt(breakaway_load_n(p, MO, dir) / (2.0 * p->m_kg * p->r_m * sqrt(1.0 + mu * mu)));
}

double vf_omega_c_min_rad_s(const vf_params *p, double MO)
{
    return vf_omega_c_min_dir_rad_s(p, MO, 1);
}

/* Start and end angle of the free forward slip at drive ratio rho. */
static int free_slip(double rho, double mu, double *th_s, double *th_e)
{
    const double R = rho * sqrt(1.0 + mu * mu);
    if (!(R > mu))
        return 0;
    const double ths = atan(mu) + asin(mu / R);
    const double cs = cos(ths), ss = sin(ths);
    vf_signal y, v;
    /* y'' = rho (sin(ths + u) - mu cos(ths + u)) - mu, unit "mass" and
     * "frequency": u is the angle since the slip began */
    if (vf_oscillator(1.0, 0.0, 0.0, -mu, rho * (ss - mu * cs),
                      rho * (cs + mu * ss), 1.0, 0.0, 0.0, &y) != VF_OK)
        return 0;
    vf_signal_deriv(&y, &v);
    double u;
    if (vf_signal_first_crossing(&v, 1.0, 4.0 * VF_TWO_PI, &u) != VF_SIGNAL_CROSSING)
        return 0;
    *th_s = ths;
    *th_e = ths + u;
    return 1;
}

typedef struct {
    double mu;
} phi_ctx;

static double reverse_margin(double rho, void *user)
{
    const double mu = ((const phi_ctx *)user)->mu;
    double ths, the;
    if (!free_slip(rho, mu, &ths, &the))
        return NAN;
    return rho * (sin(the) + mu * cos(the)) + mu;
}

/* the single-coefficient onset: where the slips merge. With a finite
 * `query` (a speed), only whether query is above it, as in onset_forward:
 * the scan stops at the first grid ratio that decides, and only the cell
 * that holds query is refined (*side, *out as there). */
static vf_status onset_merge(const vf_params *p, double MO, double query, vf_onset *out,
                             int *side)
{
    const double mu = p->mu_static_forward;
    const double Weff = (p->M_kg + MO + 2.0 * p->m_kg) * p->g_m_s2;
    const double two_mr = 2.0 * p->m_kg * p->r_m;
    const double rho_min = mu / sqrt(1.0 + mu * mu);
    const double rho_lift = vf_weight_n(p) / Weff;
    const double rho_q = two_mr * query * query / Weff; /* NaN without a query */
    if (!(rho_min < rho_lift))
        return VF_ERR_NO_LOCOMOTION;
    /* scan for the first sign change of the reverse margin, then Brent */
    phi_ctx ctx = {mu};
    const int n = 256;
    double r0 = rho_min * (1.0 + 1e-9), f0 = reverse_margin(r0, &ctx);
    for (int i = 1; i <= n; ++i) {
        const double r1 = rho_min + (rho_lift - rho_min) * i / n;
        const double f1 = reverse_margin(r1, &ctx);
        if (!isnan(f0) && !isnan(f1) && (f0 > 0.0) != (f1 > 0.0)) {
            if (r1 < rho_q) {
                *side = 1;
                return VF_OK;
            }
            double rho;
            if (vf_brent(reverse_margin, &ctx, r0, r1, f0, f1, 1e-15, 0.0, 200, &rho) != 0)
                return VF_ERR_NOT_CONVERGED;
            out->drive_ratio_onset = rho;
            out->omega_onset_rad_s = sqrt(rho * Weff / two_mr);
            out->omega_locomotion_rad_s = out->omega_onset_rad_s;
            out->locomotion_direction = 1;
            free_slip(rho, mu, &out->theta_slip_start_rad, &out->theta_slip_end_rad);
            return VF_OK;
        }
        if (r1 >= rho_q) {
            *side = -1;
            return VF_OK;
        }
        r0 = r1;
        f0 = f1;
    }
    return VF_ERR_NO_LOCOMOTION;
}

/* ---- the free platform's periodic drift --------------------------------- */

/* the direction of the free platform's drift at w (locomotion.c): +1, -1,
 * 0 (none, or not periodic) */
static int drift_sign(const vf_params *p, double MO, double w)
{
    vf_params q = *p;
    q.omega_rad_s = w;
    vf_locomotion l;
    if (vf_locomotion_compute(&q, MO, &l) != VF_OK)
        return 0;
    return l.direction;
}

/* the lowest speed in (lo, hi) from which the free platform drifts
 * either way: the first of 128 grid speeds that does, bisected to 1e-10
 * against the one before it */
static vf_status onset_either(const vf_params *p, double MO, double lo, double hi, double *w)
{
    const int n = 128;
    double a = lo;
    for (int i = 1; i < n; ++i) {
        double b = lo + (hi - lo) * i / n;
        if (drift_sign(p, MO, b) != 0) {
            for (int it = 0; it < 200 && b - a > 1e-10 * b; ++it) {
                const double c = 0.5 * (a + b);
                if (drift_sign(p, MO, c) != 0)
                    b = c;
                else
                    a = c;
            }
            *w = b;
            return VF_OK;
        }
        a = b;
    }
    return VF_ERR_NO_LOCOMOTION;
}

typedef struct {
    const vf_params *p;
    double MO;
} drift_ctx;

/* the free platform's drift per cycle at w less locomotion.c's rounding
 * threshold: > 0 exactly where it walks forward (-threshold where its
 * motion is not periodic: no walk) */
static double forward_drift(double w, void *user)
{
    const drift_ctx *c = user;
    vf_params q = *c->p;
    q.omega_rad_s = w;
    vf_locomotion l;
    const double tol = vf_drift_rounding_m(&q);
    if (vf_locomotion_compute(&q, c->MO, &l) != VF_OK)
        return -tol;
    return l.drift_per_cycle_m - tol;
}

/* The lowest speed in (wf, hi) from which the free platform walks
 * forward: the first of n = 32 grid speeds over (wf, hi) with forward
 * drift, and Brent's method on the drift between it and the speed before
 * it, to 1e-10. Forward drift needs a forward slip, and that needs
 * omega >= wf, the forward breakaway of eq 7, so the grid starts there.
 * The drift is a smooth function of the speed that turns positive once
 * (its minimum, then a steady rise, over the laws tried); a window of
 * forward drift narrower than a cell would be missed.
 *
 * `query` (NaN: none) asks only whether query > the onset; the scan then
 * stops as soon as the grid says (*side): -1 when a grid speed >= query
 * does not drift and none before it did (the onset is above it, so query
 * is below), +1 when the first drifting grid speed is below query (the
 * onset is at or below it). Only when query falls in the cell where the
 * drift turns positive is the onset refined: *side 0, *w the onset. */
static vf_status onset_forward(const vf_params *p, double MO, double wf, double hi, double query,
                               double *w, int *side)
{
    const int n = 32;
    drift_ctx ctx = {p, MO};
    double a = wf;
    *side = 0;
    for (int i = 1; i < n; ++i) {
        const double b = wf + (hi - wf) * i / n, fb = forward_drift(b, &ctx);
        if (fb > 0.0) {
            if (b < query) {
                *side = 1;
                *w = b;
                return VF_OK;
            }
            const double fa = forward_drift(a, &ctx);
            if (fa > 0.0) { /* at the breakaway itself */
                *w = a;
                return VF_OK;
            }
            return vf_brent(forward_drift, &ctx, a, b, fa, fb, 1e-10, 0.0, 200, w) == 0
                       ? VF_OK
                       : VF_ERR_NOT_CONVERGED;
        }
        if (b >= query) {
            *side = -1;
            *w = b;
            return VF_OK;
        }
        a = b;
    }
    return VF_ERR_NO_LOCOMOTION;
}

/* vf_onset_compute, or with a finite `query` only as far as it takes to
 * say whether query > omega_onset (onset_drift): *side as there, and
 * omega_onset NaN unless *side is 0 */
static vf_status onset_compute(const vf_params *p, double MO, double query, vf_onset *out,
                               int *side)
{
    *side = 0;
    memset(out, 0, sizeof *out);
    out->omega_c_min_rad_s = out->theta_c_min_rad = NAN;
    out->omega_c_min_backward_rad_s = out->theta_c_min_backward_rad = NAN;
    out->omega_liftoff_rad_s = NAN;
    out->omega_onset_rad_s = NAN;
    out->omega_locomotion_rad_s = NAN;
    out->drive_ratio_onset = NAN;
    out->theta_slip_start_rad = out->theta_slip_end_rad = NAN;
    unsigned mask = VF_PARAM_PLATFORM;
    if (MO > 0.0)
        mask |= VF_PARAM_OBJECT_FRICTION;
    vf_status rc = vf_params_validate(p, mask, NULL);
    if (rc != VF_OK)
        return rc;
    if (!(MO >= 0.0) || !isfinite(MO))
        return VF_ERR_INVALID_INPUT;
    if ((rc = vf_params_check_friction(p, NULL)) != VF_OK)
        return rc;
    out->omega_c_min_rad_s = vf_omega_c_min_dir_rad_s(p, MO, 1);
    out->theta_c_min_rad = 0.5 * VF_PI + atan(p->mu_static_forward);
    out->omega_c_min_backward_rad_s = vf_omega_c_min_dir_rad_s(p, MO, -1);
    out->theta_c_min_backward_rad = 1.5 * VF_PI - atan(p->mu_static_backward);
    out->omega_liftoff_rad_s = vf_omega_liftoff_rad_s(p);
    const double mu = p->mu_static_forward;
    const int single = p->mu_kinetic_forward == mu && p->mu_static_backward == mu &&
                       p->mu_kinetic_backward == mu &&
                       (MO == 0.0 || (p->object_mu_static == mu && p->object_mu_kinetic == mu));
    if (single) {
        out->method = VF_ONSET_MERGE;
        return onset_merge(p, MO, query, out, side);
    }
    const double wf = out->omega_c_min_rad_s, wb = out->omega_c_min_backward_rad_s;
    const double lift = out->omega_liftoff_rad_s;
    const double Weff = (p->M_kg + MO + 2.0 * p->m_kg) * p->g_m_s2;
    const double two_mr = 2.0 * p->m_kg * p->r_m;
    const double wlo = fmin(wf, wb);
    if (!(wlo < lift))
        return VF_ERR_NO_LOCOMOTION;
    int drift_at_break = 0; /* equal breakaways: the drift just above them */
    if (wf != wb) {
        out->omega_locomotion_rad_s = wlo;
        out->locomotion_direction = wf < wb ? 1 : -1;
    } else {
        /* both break together: the direction is that of the first drift,
         * which may begin only well above, where the slips stop mirroring
         * each other (an object whose friction differs from the
         * platform's, with equal platform coefficients) */
        out->omega_locomotion_rad_s = wlo;
        out->locomotion_direction = drift_at_break = drift_sign(p, MO, wlo * (1.0 + 1e-9));
        double w;
        if (out->locomotion_direction == 0) {
            if (onset_either(p, MO, wlo, lift, &w) == VF_OK) {
                out->omega_locomotion_rad_s = w;
                out->locomotion_direction = drift_sign(p, MO, w);
            } else {
                out->omega_locomotion_rad_s = NAN;
            }
        }
    }
    if (wf < wb || (wf == wb && drift_at_break > 0)) {
        out->method = VF_ONSET_BREAKAWAY;
        out->omega_onset_rad_s = wf;
    } else if (wf == wb && out->locomotion_direction > 0) {
        /* the first drift, either way, is forward: that is the onset */
        out->method = VF_ONSET_DRIFT;
        out->omega_onset_rad_s = out->omega_locomotion_rad_s;
    } else {
        out->method = VF_ONSET_DRIFT;
        double w;
        if ((rc = onset_forward(p, MO, wf, lift, query, &w, side)) != VF_OK)
            return rc;
        if (*side != 0)
            return VF_OK;
        out->omega_onset_rad_s = w;
    }
    if (!(out->omega_onset_rad_s < lift)) {
        out->omega_onset_rad_s = NAN;
        return VF_ERR_NO_LOCOMOTION;
    }
    out->drive_ratio_onset = two_mr * out->omega_onset_rad_s * out->omega_onset_rad_s / Weff;
    return VF_OK;
}

vf_status vf_onset_compute(const vf_params *p, double MO, vf_onset *out)
{
    int side;
    return onset_compute(p, MO, NAN, out, &side);
}

vf_status vf_onset_above(const vf_params *p, double MO, double omega_rad_s, int *above,
                         vf_onset *out)
{
    int side;
    const vf_status rc = onset_compute(p, MO, omega_rad_s, out, &side);
    if (rc == VF_OK)
        *above = side != 0 ? side > 0 : omega_rad_s > out->omega_onset_rad_s;
    else
        *above = 0;
    return rc;
}
