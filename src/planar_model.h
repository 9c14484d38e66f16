/* planar_model.h - the planar platform's equations in the form the solver
 * uses (docs/model.md section 13); not installed.
 *
 * Lengths in the plane are scaled by ell = l / sqrt(3), the distance of
 * each contact point from the centre of mass, so that the contact points
 * lie on the unit circle: a twist is xi = (v_x, v_y, rho) with rho = ell r
 * (r the yaw rate), a wrench w = (F_x, F_y, M_z / ell), and the mass matrix
 * diag(M, M, I / ell^2). A contact point i at (xh_i, yh_i) moves with
 * u_i = G_i^T xi = (v_x - yh_i rho, v_y + xh_i rho), and a force F on it
 * is the wrench G_i F = (F_x, F_y, xh_i F_y - yh_i F_x).
 */
#ifndef VIBROFORCE_PLANAR_MODEL_H
#define VIBROFORCE_PLANAR_MODEL_H

#include "vibroforce/planar.h"

typedef struct pl_model {
    double M;          /* mass, kg */
    double Is;         /* I / ell^2, kg */
    double ell;        /* l / sqrt 3, m */
    double xh[3], yh[3]; /* contact points A, B, C over ell */
    double W;          /* (M + 2 m) g */
    double mr, mg, mrg; /* m r, m g, m r g of one motor */
    double wd, we;     /* motor speeds */
    double wd2, we2;
    int sd;            /* d theta_D / dt = sd omega_D: -1 opposite, +1 same */
    double h0, xm, ym, l;
    /* the friction law as a disk in the plane of each point (section 13.3):
     * static set N (c_s x + R_s B), kinetic N (c_k x + R_k B) */
    double Rs, cs, Rk, ck;
    double v_scale;    /* A / (M omega) of the faster motor: the velocity scale */
} pl_model;

/* Everything at one instant: the motor angles' sines and cosines and
 * what follows from them. */
typedef struct pl_drive {
    double N[3];       /* normal reactions */
    double S;          /* their sum */
    double Fx, Mz;     /* drive force along x and moment about z (N m) */
    double wz;         /* Mz / ell */
} pl_drive;

void pl_model_init(pl_model *m, const vf_params *p, const vf_planar *pl);

/* The motor angles at time t from the angles (thd0, the0) at t0. */
void pl_angles(const pl_model *m, double thd0, double the0, double dt, double *thd,
               double *the);

/* Statics and drive at the motor angles (section 13.2). */
void pl_drive_at(const pl_model *m, double thd, double the, pl_drive *d);

/* Time derivatives of N and of the drive wrench (Fx, 0, wz). */
void pl_drive_rate(const pl_model *m, double thd, double the, double dN[3], double *dFx,
                   double *dwz);

/* Coefficients of N_i = n0 + aD cos thD + bD sin thD + aE cos thE + bE sin thE. */
void pl_normal_coeffs(const pl_model *m, double n0[3], double aD[3], double bD[3],
                      double aE[3], double bE[3]);

/* The wrench friction must supply for the body to stay stuck, minus the
 * static offset: q = -w - o_s; stuck while q is in R_s K(N) (section 13.4). */
void pl_hold_wrench(const pl_model *m, const pl_drive *d, double q[3]);
/* The drive plus the kinetic offset, b = w + o_k: the breakaway acceleration
 * minimises 1/2 a'Ma - b'a + R_k sum N_i |G_i' a|. */
void pl_break_wrench(const pl_model *m, const pl_drive *d, double b[3]);

/* d xi / dt of a slipping body (section 13.5): the drive, kinetic friction
 * against each point's sliding direction and the rotating-frame terms;
 * jac (may be NULL) gets d(dxi)/d(xi), row-major 3 x 3. A point exactly at
 * rest contributes its offset force only (the caller stops at a pivot). */
void pl_slip_accel(const pl_model *m, const pl_drive *d, const double xi[3], double dxi[3],
                   double jac[9]);

#endif
