/* planar_radau.h - the 3-stage Radau IIA collocation method (order 5,
 * L-stable; Hairer and Wanner, Solving ODEs II, section IV.5 and IV.8)
 * for the slips of the planar platform (docs/model.md section 12.5),
 * whose friction makes them stiff at low sliding speed; not installed.
 *
 * The stage equations are solved by Newton's method with the exact
 * Jacobian at every stage; the error is estimated by the embedded method
 * of order 3 of RADAU5 (weight gamma0 on f(t0, y0)), filtered through
 * (I - h gamma0 J)^-1; the dense output is the collocation polynomial. */
#ifndef VIBROFORCE_PLANAR_RADAU_H
#define VIBROFORCE_PLANAR_RADAU_H

#define PL_RADAU_MAXN 6

/* f(t, y) into dy and, if jac is not NULL, df/dy into jac (row-major n x n) */
typedef void (*pl_ode_fn)(void *ctx, double t, const double *y, double *dy, double *jac);

typedef struct pl_radau {
    int n;
    double t0, h;
    double y0[PL_RADAU_MAXN], y1[PL_RADAU_MAXN];
    double z[3][PL_RADAU_MAXN]; /* stage increments Y_i - y0 */
    int newton_iterations;
} pl_radau;

/* One step of size h from (t0, y0); f0 = f(t0, y0), jac0 its Jacobian.
 * Returns the error norm (<= 1 acceptable; INFINITY when Newton's method
 * does not converge: retry with a smaller h), fills y1. */
double pl_radau_step(pl_radau *r, int n, pl_ode_fn f, void *ctx, double t0, const double *y0,
                     const double *f0, const double *jac0, double h, const double *atol,
                     const double *rtol);

/* y at t0 + theta h, theta in [0, 1]: the collocation polynomial. */
void pl_radau_dense(const pl_radau *r, double theta, double *y);

/* The next step size for an error norm (0.2 to 5 times h; the embedded
 * estimate is of order 3). */
double pl_radau_next_h(double h, double err);

#endif
