/* root1d.c - Brent's method (R. P. Brent, Algorithms for Minimization
 * without Derivatives, 1973, ch. 4): inverse quadratic interpolation or
 * secant steps, falling back to bisection, so it never leaves the bracket
 * and converges superlinearly on smooth functions. */
#include "root1d.h"

#include <float.h>
#include <math.h>

int vf_brent(vf_fn1 f, void *user, double a, double b, double fa, double fb,
             double xtol_rel, double xtol_abs, int maxit, double *root)
{
    if (isnan(fa) || isnan(fb))
        return -3;
    if (fa == 0.0) {
        *root = a;
        return 0;
    }
    if (fb == 0.0) {
        *root = b;
        return 0;
    }
    if ((fa > 0.0) == (fb > 0.0))
        return -1;
    double c = a, fc = fa, d = b - a, e = d;
    for (int it = 0; it < maxit; ++it) {
        if ((fb > 0.0) == (fc > 0.0)) {
            c = a;
            fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        const double tol = 2.0 * DBL_EPSILON * fabs(b) + 0.5 * (xtol_abs + xtol_rel * fabs(b));
        const double m = 0.5 * (c - b);
        if (fabs(m) <= tol || fb == 0.0) {
            *root = b;
            return 0;
        }
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            double p, q, r;
            const double s = fb / fa;
            if (a == c) {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                q = fa / fc;
                r = fb / fc;
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0.0)
                q = -q;
            else
                p = -p;
            if (2.0 * p < fmin(3.0 * m * q - fabs(tol * q), fabs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += (fabs(d) > tol) ? d : (m > 0.0 ? tol : -tol);
        fb = f(b, user);
        if (isnan(fb))
            return -3;
    }
    *root = b;
    return -2;
}
