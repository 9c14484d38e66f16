/* planar_pivot.c - the body turning about one contact point at rest
 * (planar_pivot.h; docs/model.md section 13.6): the moment equation about
 * the pivot in closed form and the force the pivot must hold. */
#include "planar_pivot.h"

#include <math.h>

/* the friction of point j (sliding along sigma G_j' k_i) as a force per
 * unit normal reaction, and its power coefficient along k_i */
static void slider(const pl_model *m, int i, int j, double sigma, double *fx, double *fy,
                   double *lambda)
{
    const double ux = m->yh[i] - m->yh[j], uy = -m->xh[i] + m->xh[j]; /* G_j' k_i */
    const double n = hypot(ux, uy);
    *fx = m->ck - m->Rk * sigma * ux / n;
    *fy = -m->Rk * sigma * uy / n;
    *lambda = m->ck * ux - sigma * m->Rk * n;
}

void pl_pivot_init(const pl_model *m, int i, double sigma, pl_pivot *pv)
{
    pv->i = i;
    pv->sigma = sigma;
    pv->kappa = m->M * (m->xh[i] * m->xh[i] + m->yh[i] * m->yh[i]) + m->Is;
    double n0[3], aD[3], bD[3], aE[3], bE[3];
    pl_normal_coeffs(m, n0, aD, bD, aE, bE);
    /* k_i'w = yh_i F_x + w_z, F_x = -m r wD^2 sin thD + m r wE^2 sin thE,
     * w_z = (y_m / ell) m r (wE^2 sin thE + wD^2 sin thD) */
    const double yl = m->ym / m->ell;
    pv->c0 = 0.0;
    pv->cD = 0.0;
    pv->cE = 0.0;
    pv->sD = m->mr * m->wd2 * (yl - m->yh[i]);
    pv->sE = m->mr * m->we2 * (yl + m->yh[i]);
    for (int j = 0; j < 3; ++j) {
        if (j == i)
            continue;
        double fx, fy, lam;
        slider(m, i, j, sigma, &fx, &fy, &lam);
        pv->c0 += lam * n0[j];
        pv->cD += lam * aD[j];
        pv->sD += lam * bD[j];
        pv->cE += lam * aE[j];
        pv->sE += lam * bE[j];
    }
}

void pl_pivot_start(const pl_model *m, pl_pivot *pv, double tau0, double thd0, double the0,
                    double rho0, double psi0, double X, double Y)
{
    pv->tau0 = tau0;
    pv->thd0 = thd0;
    pv->the0 = the0;
    pv->rho0 = rho0;
    pv->psi0 = psi0;
    const double c = cos(psi0), s = sin(psi0);
    const double bx = m->ell * m->xh[pv->i], by = m->ell * m->yh[pv->i];
    pv->px = X + c * bx - s * by;
    pv->py = Y + s * bx + c * by;
}

double pl_pivot_rhodot(const pl_model *m, const pl_pivot *pv, const pl_drive *d)
{
    /* from the drive directly: k_i'w + sum_j lambda_j N_j */
    double r = m->yh[pv->i] * d->Fx + d->wz;
    for (int j = 0; j < 3; ++j) {
        if (j == pv->i)
            continue;
        double fx, fy, lam;
        slider(m, pv->i, j, pv->sigma, &fx, &fy, &lam);
        r += lam * d->N[j];
    }
    return r / pv->kappa;
}

void pl_pivot_at(const pl_model *m, const pl_pivot *pv, double tau, double *rho,
                 double *rhodot, double *psi, double *X, double *Y)
{
    const double dt = tau - pv->tau0;
    const double OD = m->sd * m->wd, OE = m->we;
    double thd, the;
    pl_angles(m, pv->thd0, pv->the0, dt, &thd, &the);
    const double sd0 = sin(pv->thd0), cd0 = cos(pv->thd0), se0 = sin(pv->the0),
                 ce0 = cos(pv->the0);
    const double sd1 = sin(thd), cd1 = cos(thd), se1 = sin(the), ce1 = cos(the);
    /* integrals of cos and sin of theta over the stretch, and of their
     * changes: I1c = int cos, I1s = int sin; I2c = int (int cos - ...) */
    const double Ic_d = (sd1 - sd0) / OD, Is_d = -(cd1 - cd0) / OD;
    const double Ic_e = (se1 - se0) / OE, Is_e = -(ce1 - ce0) / OE;
    const double k = 1.0 / pv->kappa;
    const double r = pv->rho0 + k * (pv->c0 * dt + pv->cD * Ic_d + pv->sD * Is_d +
                                     pv->cE * Ic_e + pv->sE * Is_e);
    if (rho)
        *rho = r;
    if (rhodot)
        *rhodot = k * (pv->c0 + pv->cD * cd1 + pv->sD * sd1 + pv->cE * ce1 + pv->sE * se1);
    /* int_0^dt (Ic(u) or Is(u)) du: int (sin th(u) - sin th0) / O du etc. */
    const double Jc_d = (Is_d - sd0 * dt) / OD, Js_d = -(Ic_d - cd0 * dt) / OD;
    const double Jc_e = (Is_e - se0 * dt) / OE, Js_e = -(Ic_e - ce0 * dt) / OE;
    const double yaw = pv->psi0 + (pv->rho0 * dt +
                                   k * (0.5 * pv->c0 * dt * dt + pv->cD * Jc_d + pv->sD * Js_d +
                                        pv->cE * Jc_e + pv->sE * Js_e)) /
                                      m->ell;
    if (psi)
        *psi = yaw;
    if (X || Y) {
        const double c = cos(yaw), s = sin(yaw);
        const double bx = m->ell * m->xh[pv->i], by = m->ell * m->yh[pv->i];
        if (X)
            *X = pv->px - (c * bx - s * by);
        if (Y)
            *Y = pv->py - (s * bx + c * by);
    }
}

double pl_pivot_margin(const pl_model *m, const pl_pivot *pv, const pl_drive *d, double rho,
                       double rhodot)
{
    const int i = pv->i;
    double Fx = m->M * rhodot * m->yh[i] + m->M * rho * rho / m->ell * m->xh[i] - d->Fx;
    double Fy = -m->M * rhodot * m->xh[i] + m->M * rho * rho / m->ell * m->yh[i];
    for (int j = 0; j < 3; ++j) {
        if (j == i)
            continue;
        double fx, fy, lam;
        slider(m, i, j, pv->sigma, &fx, &fy, &lam);
        Fx -= d->N[j] * fx;
        Fy -= d->N[j] * fy;
    }
    return m->Rs * d->N[i] - hypot(Fx - m->cs * d->N[i], Fy);
}
