/* root1d.h - bracketed scalar root finding (Brent's method), shared by
 * every 1-D solve in the library: the locomotion onset, k_c, bracketing
 * speeds for a target force. Not installed. */
#ifndef VIBROFORCE_ROOT1D_H
#define VIBROFORCE_ROOT1D_H

typedef double (*vf_fn1)(double x, void *user);

/* A root of f in [a, b] with f(a) = fa, f(b) = fb of opposite signs (or one
 * of them zero), to |x - root| <= xtol_abs + xtol_rel |x|. Returns 0 and
 * *root on success, -1 without a sign change, -2 after maxit iterations
 * (with the best estimate in *root), -3 if f returned NaN. */
int vf_brent(vf_fn1 f, void *user, double a, double b, double fa, double fb,
             double xtol_rel, double xtol_abs, int maxit, double *root);

#endif
