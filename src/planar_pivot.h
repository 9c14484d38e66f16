/* planar_pivot.h - the body turning about one contact point at rest
 * (docs/model.md section 13.6); not installed.
 *
 * About contact i the twist is xi = rho k_i, k_i = (yh_i, -xh_i, 1); the
 * other two points slide with fixed directions (sign of rho), so the
 * moment equation about the pivot, projected on k_i (the pivot's force does
 * no work there),
 *     kappa d rho / dt = k_i'w + sum_{j != i} N_j (c_k (u_j)_x - sigma R_k |u_j|),
 *     kappa = k_i' M k_i = M + I / ell^2,  u_j = G_j' k_i,
 * has a right side affine in cos and sin of the motor angles: rho and the
 * yaw are closed forms, and the centre of mass turns about the fixed point.
 * The pivot holds while the force it needs lies in its static set:
 *     F_i = M rho' (yh_i, -xh_i) + (M rho^2 / ell) (xh_i, yh_i) - (F_x, 0) - sum_{j != i} F_j,
 *     margin = R_s N_i - |F_i - c_s N_i x| >= 0.
 */
#ifndef VIBROFORCE_PLANAR_PIVOT_H
#define VIBROFORCE_PLANAR_PIVOT_H

#include "planar_model.h"

typedef struct pl_pivot {
    int i;          /* the contact at rest */
    double sigma;   /* +1: turning counter-clockwise (rho > 0), -1 clockwise */
    double kappa;
    /* kappa rho' = c0 + cD cos thD + sD sin thD + cE cos thE + sE sin thE */
    double c0, cD, sD, cE, sE;
    /* the start of the stretch: time, motor angles, rho, yaw, and the pivot
     * point in the world */
    double tau0, thd0, the0, rho0, psi0, px, py;
} pl_pivot;

/* The dynamics about contact i turning with sign sigma. */
void pl_pivot_init(const pl_model *m, int i, double sigma, pl_pivot *pv);

/* Starts the stretch at tau0 (motor angles thd0, the0) with rho0, the yaw
 * psi0 and the centre of mass at (X, Y). */
void pl_pivot_start(const pl_model *m, pl_pivot *pv, double tau0, double thd0, double the0,
                    double rho0, double psi0, double X, double Y);

/* rho and d rho / dt at tau, and the yaw and the centre of mass there. */
void pl_pivot_at(const pl_model *m, const pl_pivot *pv, double tau, double *rho,
                 double *rhodot, double *psi, double *X, double *Y);

/* rho' at the drive d (kappa rho' = ...). */
double pl_pivot_rhodot(const pl_model *m, const pl_pivot *pv, const pl_drive *d);

/* The holding margin R_s N_i - |F_i - c_s N_i x| at drive d, rho, rho'. */
double pl_pivot_margin(const pl_model *m, const pl_pivot *pv, const pl_drive *d, double rho,
                       double rhodot);

#endif
