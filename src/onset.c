/* onset.c - critical speeds: eqs 6 and 7 of the paper, lift-off, and the
 * onset of net locomotion (MODEL.md section 2), which the paper does not
 * have.
 *
 * Everything here depends on the drive only through the ratio
 * rho = A / W_eff, W_eff = (M + M_O + 2m) g: dividing the slip equation
 * M x'' = A sin(th) - mu (W_eff + A cos(th)) by W_eff shows that the slip
 * angles do not depend on M or omega. The forward slip of the free
 * platform starts where rho (sin th - mu cos th) = mu (rising side) and
 * ends at the first zero th_e of
 *     u(th) = integral_{th_s}^{th} rho (sin t - mu cos t) - mu dt.
 * The platform then sticks unless Phi = rho (sin th_e + mu cos th_e) + mu
 * is negative (reverse static friction broken at th_e). Phi(rho) > 0 just
 * above omega_c_min (tiny slips, separated and mirror images of each
 * other: zero net drift); the onset is the smallest rho with Phi = 0.
 */
#include "vibroforce/onset.h"

#include <math.h>

#include "internal.h"
#include "root1d.h"
#include "vibroforce/signal.h"

double vf_omega_c_rad_s(const vf_params *p, double MO, double theta)
{
    const double den = 2.0 * p->m_kg * p->r_m * (sin(theta) - p->mu * cos(theta));
    if (!(den > 0.0))
        return NAN;
    return sqrt(p->mu * p->g_m_s2 * (p->M_kg + MO + 2.0 * p->m_kg) / den);
}

double vf_omega_c_min_rad_s(const vf_params *p, double MO)
{
    return sqrt(p->mu * p->g_m_s2 * (p->M_kg + MO + 2.0 * p->m_kg) /
                (2.0 * p->m_kg * p->r_m * sqrt(1.0 + p->mu * p->mu)));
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
    if (!vf_signal_first_crossing(&v, 1.0, 4.0 * VF_TWO_PI, &u))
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

vf_status vf_onset_compute(const vf_params *p, double MO, vf_onset *out)
{
    const unsigned mask = VF_PARAM_BIT(VF_PARAM_M) | VF_PARAM_BIT(VF_PARAM_m) |
                          VF_PARAM_BIT(VF_PARAM_r) | VF_PARAM_BIT(VF_PARAM_mu) |
                          VF_PARAM_BIT(VF_PARAM_g);
    vf_status rc = vf_params_validate(p, mask, NULL, NULL, 0);
    if (rc != VF_OK)
        return rc;
    if (!(MO >= 0.0) || !isfinite(MO) || !(p->mu > 0.0))
        return VF_ERR_INVALID_INPUT;
    const double mu = p->mu;
    const double Weff = (p->M_kg + MO + 2.0 * p->m_kg) * p->g_m_s2;
    const double two_mr = 2.0 * p->m_kg * p->r_m;
    out->omega_c_min_rad_s = vf_omega_c_min_rad_s(p, MO);
    out->theta_c_min_rad = 0.5 * VF_PI + atan(mu);
    out->omega_liftoff_rad_s = vf_omega_liftoff_rad_s(p);
    out->omega_onset_rad_s = NAN;
    out->drive_ratio_onset = NAN;
    out->theta_slip_start_rad = out->theta_slip_end_rad = NAN;

    const double rho_min = mu / sqrt(1.0 + mu * mu);
    const double rho_lift = vf_weight_n(p) / Weff;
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
            double rho;
            if (vf_brent(reverse_margin, &ctx, r0, r1, f0, f1, 1e-15, 0.0, 200, &rho) != 0)
                return VF_ERR_NOT_CONVERGED;
            out->drive_ratio_onset = rho;
            out->omega_onset_rad_s = sqrt(rho * Weff / two_mr);
            free_slip(rho, mu, &out->theta_slip_start_rad, &out->theta_slip_end_rad);
            return VF_OK;
        }
        r0 = r1;
        f0 = f1;
    }
    return VF_ERR_NO_LOCOMOTION;
}
