/* steady_eqs.c - residuals of the steady-state conditions (22)-(27) and of
 * the mean-force condition (31), with exact Jacobians, built from the
 * closed-form slip phases (phase.h; docs/model.md sections 4-6). The break
 * of static friction (23) uses mu_static_forward; each slip phase its
 * direction's kinetic coefficient (phase.c).
 *
 * A phase from rest at (theta_a, x_a) in direction s is
 *   x(theta) = x_p(theta) + h(tau; C, D),  tau = (theta - theta_a) / omega,
 *   x_p(theta) = p0 + Pc cos(theta) + Ps sin(theta)   (absolute angle)
 *   C = x_a - x_p(theta_a),  D = -omega x_p'(theta_a) + alpha C
 * where h is the homogeneous mode of signal.h. The mode's rates depend on
 * k, b, M only, not on omega or the start, so every partial derivative is
 * again a mode with other coefficients:
 *   d/d theta_a: (C, D) -> (-x_p'(a), omega P_a - alpha x_p'(a)), minus h'/omega
 *   d/d x_a:     (C, D) -> (1, alpha)
 *   d/d omega:   through A = 2 m r omega^2 in Pc, Ps, and tau = (.) / omega.
 * Residuals (nondimensional, L = 2 m r / M):
 *   r1 = (x3 - x1)/L                                             (22)
 *   r2 = [A (sin th1 - mu_sf cos th1) - k x1 - mu_sf W] / A      (23)
 *   r3 = (x2 - x_fwd(th2; th1, x1))/L,  r4 = v_fwd(th2)/(L omega) (24, 25)
 *   r5 = (x3 - x_rvs(th3; th2, x2))/L,  r6 = v_rvs(th3)/(L omega) (26, 27)
 *   r7 = F_mean / F_target - 1                                   (31)
 */
#include "steady_eqs.h"

#include <math.h>
#include <string.h>

#include "internal.h"
#include "vibroforce/phase.h"

double vf_steady_length_scale(const vf_params *p)
{
    return 2.0 * p->m_kg * p->r_m / p->M_kg;
}

/* The homogeneous mode at one tau: every mode with other coefficients is
 * arithmetic on the same two basis values. */
typedef struct {
    double ec, es, alpha, q, wn2;
} mode_b;

static double mval(const mode_b *m, double C, double D)
{
    return C * m->ec + D * m->es;
}

/* (C, D) of the derivative */
static void mder(const mode_b *m, double *C, double *D)
{
    const double c = *D - m->alpha * *C, d = m->q * *C - m->alpha * *D;
    *C = c;
    *D = d;
}

/* value and first derivative */
static void mval2(const mode_b *m, double C, double D, double *h0, double *h1)
{
    *h0 = mval(m, C, D);
    mder(m, &C, &D);
    *h1 = mval(m, C, D);
}

/* integral over [0, tau]; the antiderivative's coefficients are the
 * preimage of (C, D) under mder (needs wn2 = k / M > 0) */
static double mint(const mode_b *m, double C, double D)
{
    const double Ci = -(D + m->alpha * C) / m->wn2, Di = C + m->alpha * Ci;
    return Ci * (m->ec - 1.0) + Di * m->es;
}

vf_status vf_phase_evaluate(const vf_params *p, int dir, double tha, double xa,
                            double the, int what, vf_phase_eval *o)
{
    const double w = p->omega_rad_s, k = p->k_n_per_m, b = p->b_n_s_per_m;
    vf_status rc = vf_phase_slip(p, dir, tha, xa, 0.0, &o->sig);
    if (rc != VF_OK)
        return rc;
    const vf_signal *sg = &o->sig;
    const double tau = (the - tha) / w;
    o->tau_e_s = tau;
    mode_b m;
    m.alpha = sg->alpha_1_s;
    m.wn2 = sg->wn2_1_s2;
    m.q = m.alpha * m.alpha - m.wn2;
    vf_signal_mode_basis(sg, tau, &m.ec, &m.es);
    /* the particular solution in absolute angle, from the signal's own
     * coefficients at theta_a: P_a = x_p(th_a) - p0, Q_a = dx_p/dth(th_a) */
    const double ca = cos(tha), sa = sin(tha), ce = cos(the), se = sin(the);
    const double Pa = sg->P, Qa = sg->Q, p0 = sg->p0;
    const double Pc = Pa * ca - Qa * sa, Ps = Pa * sa + Qa * ca;
    const double C = sg->C, D = sg->D;
    double h[4];
    {
        double Cn = C, Dn = D;
        for (int i = 0; i < 4; ++i) {
            h[i] = mval(&m, Cn, Dn);
            mder(&m, &Cn, &Dn);
        }
    }
    o->x = p0 + Pc * ce + Ps * se + h[0];
    o->v = w * (-Pc * se + Ps * ce) + h[1];
    o->a = -w * w * (Pc * ce + Ps * se) + h[2];
    o->j = w * w * w * (Pc * se - Ps * ce) + h[3];
    o->x_tha = o->v_tha = o->x_xa = o->v_xa = 0.0;
    o->x_k = o->v_k = 0.0;
    o->I = o->I_tha = o->I_xa = o->I_the = 0.0;
    o->x_w = o->v_w = o->I_w = 0.0;
    if (!(what & (VF_PE_SENS | VF_PE_INTEGRAL | VF_PE_OMEGA | VF_PE_K)))
        return VF_OK;
    const double alpha = m.alpha;
    if (what & VF_PE_K) {
        /* d/dk. The particular part: p0 = F0 / k, and Y = Pc + i Ps solves
         * (K - i Cw) Y = F with dK/dk = 1, so dY/dk = -Y / (K - i Cw). The
         * mode: its coefficients move with the particular part at theta_a
         * (C = x_a - x_p(th_a), D = alpha C - w Q_a), and its two
         * functions with q = alpha^2 - k / M (dq/dk = -1/M) */
        const double K = k - p->M_kg * w * w, Cw = b * w, den = K * K + Cw * Cw;
        const double gr = -K / den, gi = -Cw / den;
        const double dPc = Pc * gr - Ps * gi, dPs = Pc * gi + Ps * gr;
        const double dp0 = -p0 / k;
        const double dPa = dPc * ca + dPs * sa, dQa = -dPc * sa + dPs * ca;
        const double dC = -dp0 - dPa, dD = alpha * dC - w * dQa, dq = -1.0 / p->M_kg;
        double dec, des;
        vf_signal_mode_basis_dq(sg, tau, m.ec, m.es, &dec, &des);
        const double C1 = D - alpha * C, D1 = m.q * C - alpha * D;
        const double dC1 = dD - alpha * dC, dD1 = dq * C + m.q * dC - alpha * dD;
        o->x_k = dp0 + dPc * ce + dPs * se + dC * m.ec + dD * m.es + dq * (C * dec + D * des);
        o->v_k = w * (-dPc * se + dPs * ce) + dC1 * m.ec + dD1 * m.es +
                 dq * (C1 * dec + D1 * des);
    }
    /* d/d theta_a at fixed theta_e: the mode (-Q_a, w P_a - alpha Q_a),
     * minus h' / w for the moved origin of tau */
    const double Ct = -Qa, Dt = w * Pa - alpha * Qa;
    double ht0, ht1;
    mval2(&m, Ct, Dt, &ht0, &ht1);
    o->x_tha = ht0 - h[1] / w;
    o->v_tha = ht1 - h[2] / w;
    /* d/d x_a: the mode (1, alpha) */
    mval2(&m, 1.0, alpha, &o->x_xa, &o->v_xa);
    if (!(what & (VF_PE_INTEGRAL | VF_PE_OMEGA)))
        return VF_OK;
    /* integral of F over [th_a, th_e] in theta:
     * k (int x_p dth + w int h dtau) + b w (x(th_e) - x_a) */
    const double Hint = mint(&m, C, D);
    const double Xp_e = p0 * the + Pc * se - Ps * ce, Xp_a = p0 * tha + Pc * sa - Ps * ca;
    o->I = k * (Xp_e - Xp_a + w * Hint) + b * w * (o->x - xa);
    o->I_the = k * o->x + b * o->v;
    o->I_tha = k * (-(p0 + Pa) + w * mint(&m, Ct, Dt) - h[0]) + b * w * o->x_tha;
    o->I_xa = k * w * mint(&m, 1.0, alpha) + b * w * (o->x_xa - 1.0);
    if (!(what & VF_PE_OMEGA))
        return VF_OK;
    /* d/d omega. The particular amplitude Y = Pc + i Ps solves
     * (K - i Cw) Y = F with K = k - M w^2, Cw = b w and F ~ A ~ w^2, so
     * dY/dw = Y (2/w - (dK - i dCw) / (K - i Cw)). */
    const double K = k - p->M_kg * w * w, Cw = b * w, dK = -2.0 * p->M_kg * w, dCw = b;
    const double den = K * K + Cw * Cw;
    /* (dK - i dCw) / (K - i Cw) = (dK - i dCw)(K + i Cw) / den */
    const double qr = (dK * K + dCw * Cw) / den, qi = (dK * Cw - dCw * K) / den;
    const double fr = 2.0 / w - qr, fi = -qi;
    const double dPc = Pc * fr - Ps * fi, dPs = Pc * fi + Ps * fr;
    const double dPa = dPc * ca + dPs * sa, dQa = -dPc * sa + dPs * ca;
    const double Cw_ = -dPa, Dw_ = -Qa - w * dQa + alpha * Cw_;
    double hw0, hw1;
    mval2(&m, Cw_, Dw_, &hw0, &hw1);
    const double dtau = -tau / w;
    o->x_w = dPc * ce + dPs * se + hw0 + h[1] * dtau;
    o->v_w = (-Pc * se + Ps * ce) + w * (-dPc * se + dPs * ce) + hw1 + h[2] * dtau;
    const double dXp = (dPc * se - dPs * ce) - (dPc * sa - dPs * ca);
    o->I_w = k * (dXp + Hint + w * (mint(&m, Cw_, Dw_) + h[0] * dtau)) +
             b * ((o->x - xa) + w * o->x_w);
    return VF_OK;
}

/* Everything (22)-(27) and (31) need at z. */
typedef struct {
    vf_phase_eval f, r;
    double L, A, W;
} eqs_state;

static int evaluate(const vf_params *p, const double *z, int what, eqs_state *e)
{
    e->L = vf_steady_length_scale(p);
    e->A = vf_drive_amplitude_n(p);
    e->W = vf_weight_n(p);
    const double x1 = e->L * z[0], x2 = e->L * z[1];
    if (vf_phase_evaluate(p, 1, z[3], x1, z[4], what, &e->f) != VF_OK)
        return 0;
    if (vf_phase_evaluate(p, -1, z[4], x2, z[5], what, &e->r) != VF_OK)
        return 0;
    return 1;
}

/* rows 0..5 of the residual and its Jacobian (leading dimension ld) */
static void fill6(const vf_params *p, const double *z, const eqs_state *e,
                  double *r, double *J, int ld)
{
    const double L = e->L, A = e->A, W = e->W, w = p->omega_rad_s;
    const double k = p->k_n_per_m, mu = p->mu_static_forward;
    const double s1 = sin(z[3]), c1 = cos(z[3]);
    r[0] = z[2] - z[0];
    r[1] = (A * (s1 - mu * c1) - k * L * z[0] - mu * W) / A;
    r[2] = z[1] - e->f.x / L;
    r[3] = e->f.v / (L * w);
    r[4] = z[2] - e->r.x / L;
    r[5] = e->r.v / (L * w);
    if (!J)
        return;
#define JJ(i, j) J[(i) + ld * (j)]
    for (int j = 0; j < ld; ++j)
        for (int i = 0; i < 6; ++i)
            JJ(i, j) = 0.0;
    JJ(0, 2) = 1.0;
    JJ(0, 0) = -1.0;
    JJ(1, 3) = c1 + mu * s1;
    JJ(1, 0) = -k * L / A;
    /* forward phase: starts at (th1, x1 = L z0), ends at th2 */
    JJ(2, 1) = 1.0;
    JJ(2, 4) = -e->f.v / (w * L);
    JJ(2, 3) = -e->f.x_tha / L;
    JJ(2, 0) = -e->f.x_xa;
    JJ(3, 4) = e->f.a / (L * w * w);
    JJ(3, 3) = e->f.v_tha / (L * w);
    JJ(3, 0) = e->f.v_xa / w;
    /* reverse phase: starts at (th2, x2 = L z1), ends at th3 */
    JJ(4, 2) = 1.0;
    JJ(4, 5) = -e->r.v / (w * L);
    JJ(4, 4) = -e->r.x_tha / L;
    JJ(4, 1) = -e->r.x_xa;
    JJ(5, 5) = e->r.a / (L * w * w);
    JJ(5, 4) = e->r.v_tha / (L * w);
    JJ(5, 1) = e->r.v_xa / w;
#undef JJ
}

int vf_steady_residuals6(const vf_params *p, const double z[6], double r[6], double *J)
{
    eqs_state e;
    if (!evaluate(p, z, J ? VF_PE_SENS : 0, &e))
        return 0;
    fill6(p, z, &e, r, J, 6);
    for (int i = 0; i < 6; ++i)
        if (!isfinite(r[i]))
            return 0;
    return 1;
}

int vf_kc_residuals8(const vf_params *p0, double kref, double theta_pin, const double z[8],
                     double r[8], double *J)
{
    vf_params p = *p0;
    p.k_n_per_m = z[6] * kref;
    if (!(p.k_n_per_m > 0.0))
        return 0;
    const int what = VF_PE_SENS | VF_PE_K;
    eqs_state e;
    if (!evaluate(&p, z, what, &e))
        return 0;
    fill6(&p, z, &e, r, J, 8);
    const double k = p.k_n_per_m, b = p.b_n_s_per_m, w = p.omega_rad_s, M = p.M_kg;
    const double L = e.L, A = e.A;
    /* the reverse phase at theta_min; its acceleration's partials from the
     * phase's ODE M a = f(theta) - b v - k x, whose forcing does not depend
     * on the start: a_s = -(b v_s + k x_s) / M for s = theta_a, x_a, and
     * a_k = -(x + b v_k + k x_k) / M */
    vf_phase_eval m;
    const int damped = b > 0.0;
    if (damped) {
        if (vf_phase_evaluate(&p, -1, z[4], L * z[1], z[7], what, &m) != VF_OK)
            return 0;
        r[6] = (k * m.x + b * m.v) / A;
        r[7] = (k * m.v + b * m.a) / (w * A);
    } else {
        r[6] = z[0];
        r[7] = z[7] - theta_pin;
    }
    for (int i = 0; i < 8; ++i)
        if (!isfinite(r[i]))
            return 0;
    if (!J)
        return 1;
#define JJ(i, j) J[(i) + 8 * (j)]
    /* column 6: d/d z6 = kref d/dk, rows 0..5 */
    JJ(0, 6) = 0.0;
    JJ(1, 6) = -kref * L * z[0] / A;
    JJ(2, 6) = -kref * e.f.x_k / L;
    JJ(3, 6) = kref * e.f.v_k / (L * w);
    JJ(4, 6) = -kref * e.r.x_k / L;
    JJ(5, 6) = kref * e.r.v_k / (L * w);
    for (int i = 0; i < 6; ++i)
        JJ(i, 7) = 0.0;
    for (int j = 0; j < 8; ++j)
        JJ(6, j) = JJ(7, j) = 0.0;
    if (damped) {
        const double a_tha = -(b * m.v_tha + k * m.x_tha) / M;
        const double a_xa = -(b * m.v_xa + k * m.x_xa) / M;
        const double a_k = -(m.x + b * m.v_k + k * m.x_k) / M;
        /* theta2 = z4 (the phase's start), x2 = L z1, theta_min = z7, k */
        JJ(6, 4) = (k * m.x_tha + b * m.v_tha) / A;
        JJ(6, 1) = L * (k * m.x_xa + b * m.v_xa) / A;
        JJ(6, 7) = (k * m.v + b * m.a) / (w * A);
        JJ(6, 6) = kref * (m.x + k * m.x_k + b * m.v_k) / A;
        JJ(7, 4) = (k * m.v_tha + b * a_tha) / (w * A);
        JJ(7, 1) = L * (k * m.v_xa + b * a_xa) / (w * A);
        JJ(7, 7) = (k * m.a + b * m.j) / (w * w * A);
        JJ(7, 6) = kref * (m.v + k * m.v_k + b * a_k) / (w * A);
    } else {
        JJ(6, 0) = 1.0;
        JJ(7, 7) = 1.0;
    }
#undef JJ
    return 1;
}

int vf_steady_mean_force(const vf_params *p, const double z[6], double *mean,
                         double *mean_eq30)
{
    eqs_state e;
    if (!evaluate(p, z, VF_PE_INTEGRAL, &e))
        return 0;
    const double k = p->k_n_per_m, x1 = e.L * z[0];
    const double stick = VF_TWO_PI + z[3] - z[5];
    *mean = (e.f.I + e.r.I + k * x1 * stick) / VF_TWO_PI;
    if (mean_eq30)
        *mean_eq30 = 0.5 * (e.f.I / (z[4] - z[3]) + e.r.I / (z[5] - z[4]));
    return 1;
}

int vf_steady_residuals7(const vf_params *p0, double Ft, double wref,
                         const double z[7], double r[7], double *J)
{
    vf_params p = *p0;
    p.omega_rad_s = z[6] * wref;
    if (!(p.omega_rad_s > 0.0))
        return 0;
    eqs_state e;
    if (!evaluate(&p, z, VF_PE_SENS | VF_PE_INTEGRAL | VF_PE_OMEGA, &e))
        return 0;
    fill6(&p, z, &e, r, J, 7);
    const double k = p.k_n_per_m, mu = p.mu_static_forward, w = p.omega_rad_s;
    const double L = e.L, A = e.A, W = e.W, x1 = L * z[0];
    const double stick = VF_TWO_PI + z[3] - z[5];
    const double mean = (e.f.I + e.r.I + k * x1 * stick) / VF_TWO_PI;
    r[6] = mean / Ft - 1.0;
    for (int i = 0; i < 7; ++i)
        if (!isfinite(r[i]))
            return 0;
    if (!J)
        return 1;
#define JJ(i, j) J[(i) + 7 * (j)]
    /* column 6: d/d z6 = wref d/d omega, rows 0..5 */
    JJ(0, 6) = 0.0;
    JJ(1, 6) = wref * (k * L * z[0] + mu * W) * (2.0 / w) / A;
    JJ(2, 6) = wref * (-e.f.x_w / L);
    JJ(3, 6) = wref * (e.f.v_w / (L * w) - e.f.v / (L * w * w));
    JJ(4, 6) = wref * (-e.r.x_w / L);
    JJ(5, 6) = wref * (e.r.v_w / (L * w) - e.r.v / (L * w * w));
    /* row 6: F_mean = (I_f + I_r + k x1 (2 pi + th1 - th3)) / 2 pi */
    const double sc = 1.0 / (VF_TWO_PI * Ft);
    JJ(6, 0) = sc * (e.f.I_xa * L + k * L * stick);
    JJ(6, 1) = sc * (e.r.I_xa * L);
    JJ(6, 2) = 0.0;
    JJ(6, 3) = sc * (e.f.I_tha + k * x1);
    JJ(6, 4) = sc * (e.f.I_the + e.r.I_tha);
    JJ(6, 5) = sc * (e.r.I_the - k * x1);
    JJ(6, 6) = sc * wref * (e.f.I_w + e.r.I_w);
#undef JJ
    return 1;
}
