/* phase.c - closed-form slip phase against a wall: eq 15 (forward) and
 * eq 19 (reverse) as one ODE with dir = +1 / -1, solved by vf_oscillator
 * in every damping regime (docs/model.md section 4), with the kinetic
 * coefficient of the slip's direction (section 2). Eqs 16-17 and 20-21 are
 * this solution for b^2 < 4 k M; see phase_paper.c for the printed form.
 */
#include "vibroforce/phase.h"

#include <math.h>

vf_damping vf_damping_of(const vf_params *p)
{
    const double d = p->b_n_s_per_m * p->b_n_s_per_m - 4.0 * p->k_n_per_m * p->M_kg;
    return d < 0.0 ? VF_UNDERDAMPED : (d > 0.0 ? VF_OVERDAMPED : VF_CRITICAL);
}

const char *vf_damping_str(vf_damping d)
{
    switch (d) {
    case VF_UNDERDAMPED:
        return "underdamped";
    case VF_CRITICAL:
        return "critical";
    default:
        return "overdamped";
    }
}

vf_status vf_phase_slip(const vf_params *p, int dir, double theta_a,
                        double x_a, double v_a, vf_signal *x)
{
    if (dir != 1 && dir != -1)
        return VF_ERR_INVALID_INPUT;
    const double A = vf_drive_amplitude_n(p), W = vf_weight_n(p);
    const double s = (double)dir, mu = vf_mu_kinetic(p, dir);
    /* A sin(theta_a + w tau) - s mu A cos(theta_a + w tau) in cos/sin of w tau */
    const double ca = cos(theta_a), sa = sin(theta_a);
    const double Fc = A * (sa - s * mu * ca);
    const double Fs = A * (ca + s * mu * sa);
    return vf_oscillator(p->M_kg, p->b_n_s_per_m, p->k_n_per_m, -s * mu * W,
                         Fc, Fs, p->omega_rad_s, x_a, v_a, x);
}

void vf_phase_force_signal(const vf_params *p, const vf_signal *x, vf_signal *F)
{
    vf_signal v;
    vf_signal_deriv(x, &v);
    vf_signal_zero(F, x->alpha_1_s, x->wn2_1_s2, x->omega_rad_s);
    vf_signal_axpy(p->k_n_per_m, x, F);
    vf_signal_axpy(p->b_n_s_per_m, &v, F);
}

void vf_phase_at(const vf_signal *x, double omega, double theta_a,
                 double theta, vf_kinematics *out)
{
    double y[3];
    vf_signal_eval(x, (theta - theta_a) / omega, 2, y);
    out->x_m = y[0];
    out->v_m_s = y[1];
    out->a_m_s2 = y[2];
}
