/* planar_model.c - the planar platform's drive (eq 3), statics of the
 * vertical and tilt equations (eq 4 with no vertical or tilting motion),
 * friction law in the plane and equations of motion of a slip (eq 4a, and
 * 4b about the vertical axis); docs/model.md sections 13.1-13.5. */
#include "planar_model.h"

#include <math.h>

void pl_model_init(pl_model *m, const vf_params *p, const vf_planar *pl)
{
    const double s3 = sqrt(3.0);
    m->M = p->M_kg;
    m->l = pl->l_m;
    m->ell = pl->l_m / s3;
    m->Is = vf_planar_inertia_kg_m2(p, pl) / (m->ell * m->ell);
    /* A in front on the x axis, B behind on the left, C behind on the right */
    m->xh[0] = 1.0;
    m->yh[0] = 0.0;
    m->xh[1] = -0.5;
    m->yh[1] = 0.5 * s3;
    m->xh[2] = -0.5;
    m->yh[2] = -0.5 * s3;
    m->W = (p->M_kg + 2.0 * p->m_kg) * p->g_m_s2;
    m->mr = p->m_kg * p->r_m;
    m->mg = p->m_kg * p->g_m_s2;
    m->mrg = m->mr * p->g_m_s2;
    m->wd = pl->omega_d_rad_s;
    m->we = pl->omega_e_rad_s;
    m->wd2 = m->wd * m->wd;
    m->we2 = m->we * m->we;
    m->sd = pl->sense == VF_SENSE_SAME ? 1 : -1;
    m->h0 = pl->h0_m;
    m->xm = pl->motor_x_m;
    m->ym = pl->motor_y_m;
    m->Rs = 0.5 * (p->mu_static_forward + p->mu_static_backward);
    m->cs = 0.5 * (p->mu_static_backward - p->mu_static_forward);
    m->Rk = 0.5 * (p->mu_kinetic_forward + p->mu_kinetic_backward);
    m->ck = 0.5 * (p->mu_kinetic_backward - p->mu_kinetic_forward);
    const double w = m->wd > m->we ? m->wd : m->we;
    m->v_scale = 2.0 * m->mr * w / m->M;
}

void pl_angles(const pl_model *m, double thd0, double the0, double dt, double *thd,
               double *the)
{
    *thd = thd0 + m->sd * m->wd * dt;
    *the = the0 + m->we * dt;
}

/* Eq 3 with phi_D = +90, phi_E = -90 degrees: f_Dx = -m r w_D^2 sin thD,
 * f_Ex = +m r w_E^2 sin thE, f_iz = -m g - m r w_i^2 cos th_i, each at
 * (x_m, +-y_m, h0); the motor holding its mass against gravity at constant
 * speed puts the moment m g p_x (p the mass's offset from its axis,
 * f_ix = m w^2 p_x) about the axis into the body, so each x force acts as
 * if at height h0 + g / w^2. Sum of forces, moments about the x and y axes
 * through the origin on the floor:
 *   N_A + N_B + N_C = W + m r (w_D^2 cos thD + w_E^2 cos thE) = S
 *   sum y_i N_i = y_m m r (w_D^2 cos thD - w_E^2 cos thE) = Ry
 *   sum x_i N_i = h0 (f_Dx + f_Ex) + m r g (sin thE - sin thD)
 *                 + x_m (2 m g + m r (w_D^2 cos thD + w_E^2 cos thE)) = Px
 * With x_A = ell, x_B = x_C = -ell / 2, y_B = -y_C = l / 2:
 *   N_A = S / 3 + 2 Px / (3 ell), N_{B,C} = S / 3 - Px / (3 ell) +- Ry / l.
 * B and C are computed as one value plus and minus another so that a
 * symmetric drive gives them bit for bit equal (the 1-D reduction is then
 * exact: no yaw moment from friction). */
void pl_drive_at(const pl_model *m, double thd, double the, pl_drive *d)
{
    const double cd = cos(thd), sdn = sin(thd), ce = cos(the), se = sin(the);
    const double zd = m->wd2 * cd, ze = m->we2 * ce;
    const double S = m->W + m->mr * (zd + ze);
    const double fxd = -m->mr * m->wd2 * sdn, fxe = m->mr * m->we2 * se;
    const double Px = m->h0 * (fxd + fxe) + m->mrg * (se - sdn) +
                      m->xm * (2.0 * m->mg + m->mr * (zd + ze));
    const double Ry = m->ym * m->mr * (zd - ze);
    const double base = S / 3.0 - Px / (3.0 * m->ell), roll = Ry / m->l;
    d->S = S;
    d->N[0] = S / 3.0 + 2.0 * Px / (3.0 * m->ell);
    d->N[1] = base + roll;
    d->N[2] = base - roll;
    d->Fx = fxd + fxe;
    /* f_iy = 0: the moment about z is -y_D f_Dx - y_E f_Ex */
    d->Mz = m->ym * (fxe - fxd);
    d->wz = d->Mz / m->ell;
}

void pl_normal_coeffs(const pl_model *m, double n0[3], double aD[3], double bD[3],
                      double aE[3], double bE[3])
{
    /* S, Px, Ry as c0 + cD cos thD + sD sin thD + cE cos thE + sE sin thE */
    const double S[5] = {m->W, m->mr * m->wd2, 0.0, m->mr * m->we2, 0.0};
    const double P[5] = {2.0 * m->mg * m->xm, m->xm * m->mr * m->wd2,
                         -(m->h0 * m->mr * m->wd2 + m->mrg), m->xm * m->mr * m->we2,
                         m->h0 * m->mr * m->we2 + m->mrg};
    const double R[5] = {0.0, m->ym * m->mr * m->wd2, 0.0, -m->ym * m->mr * m->we2, 0.0};
    double c[3][5];
    for (int k = 0; k < 5; ++k) {
        c[0][k] = S[k] / 3.0 + 2.0 * P[k] / (3.0 * m->ell);
        c[1][k] = S[k] / 3.0 - P[k] / (3.0 * m->ell) + R[k] / m->l;
        c[2][k] = S[k] / 3.0 - P[k] / (3.0 * m->ell) - R[k] / m->l;
    }
    for (int i = 0; i < 3; ++i) {
        n0[i] = c[i][0];
        aD[i] = c[i][1];
        bD[i] = c[i][2];
        aE[i] = c[i][3];
        bE[i] = c[i][4];
    }
}

void pl_drive_rate(const pl_model *m, double thd, double the, double dN[3], double *dFx,
                   double *dwz)
{
    double n0[3], aD[3], bD[3], aE[3], bE[3];
    pl_normal_coeffs(m, n0, aD, bD, aE, bE);
    const double cd = cos(thd), sdn = sin(thd), ce = cos(the), se = sin(the);
    const double rd = m->sd * m->wd, re = m->we; /* d theta / dt */
    for (int i = 0; i < 3; ++i)
        dN[i] = rd * (-aD[i] * sdn + bD[i] * cd) + re * (-aE[i] * se + bE[i] * ce);
    const double dfxd = -m->mr * m->wd2 * cd * rd, dfxe = m->mr * m->we2 * ce * re;
    *dFx = dfxd + dfxe;
    *dwz = m->ym * (dfxe - dfxd) / m->ell;
}

void pl_hold_wrench(const pl_model *m, const pl_drive *d, double q[3])
{
    /* the offset of the static sets: sum_i N_i c_s G_i x = c_s (S, 0, -sum yh_i N_i) */
    const double my = m->yh[1] * d->N[1] + m->yh[2] * d->N[2];
    q[0] = -d->Fx - m->cs * d->S;
    q[1] = 0.0;
    q[2] = -d->wz + m->cs * my;
}

void pl_break_wrench(const pl_model *m, const pl_drive *d, double b[3])
{
    const double my = m->yh[1] * d->N[1] + m->yh[2] * d->N[2];
    b[0] = d->Fx + m->ck * d->S;
    b[1] = 0.0;
    b[2] = d->wz - m->ck * my;
}

void pl_slip_accel(const pl_model *m, const pl_drive *d, const double xi[3], double dxi[3],
                   double jac[9])
{
    double f[3] = {d->Fx, 0.0, d->wz};
    /* d f / d xi of friction: -R_k N_i G_i (I - e e') / |u_i| G_i' */
    double df[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < 3; ++i) {
        const double ux = xi[0] - m->yh[i] * xi[2], uy = xi[1] + m->xh[i] * xi[2];
        const double n = sqrt(ux * ux + uy * uy);
        double Fx = m->ck * d->N[i], Fy = 0.0;
        if (n > 0.0) {
            const double k = m->Rk * d->N[i] / n;
            Fx -= k * ux;
            Fy = -k * uy;
            if (jac) {
                /* G_i p with p = (-uy, ux) / n the direction across the slip */
                const double px = -uy / n, py = ux / n;
                const double gp[3] = {px, py, m->xh[i] * py - m->yh[i] * px};
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c)
                        df[3 * r + c] -= k * gp[r] * gp[c];
            }
        }
        f[0] += Fx;
        f[1] += Fy;
        f[2] += m->xh[i] * Fy - m->yh[i] * Fx;
    }
    const double r = xi[2] / m->ell; /* yaw rate */
    dxi[0] = f[0] / m->M + r * xi[1];
    dxi[1] = f[1] / m->M - r * xi[0];
    dxi[2] = f[2] / m->Is;
    if (jac) {
        const double inv[3] = {1.0 / m->M, 1.0 / m->M, 1.0 / m->Is};
        for (int rr = 0; rr < 3; ++rr)
            for (int c = 0; c < 3; ++c)
                jac[3 * rr + c] = df[3 * rr + c] * inv[rr];
        /* the rotating frame: r v_y and -r v_x */
        jac[1] += r;
        jac[2] += xi[1] / m->ell;
        jac[3] -= r;
        jac[5] -= xi[0] / m->ell;
    }
}
