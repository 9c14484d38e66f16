/* signal.c - closed-form phase functions (see signal.h), the homogeneous,
 * constant and sinusoidal parts of the solutions of eqs 15 and 19 in every
 * damping regime, with exact derivatives, integrals and derivative bounds,
 * and the certified first-crossing locator that finds every mode switch.
 *
 * Every search is bounded: first_crossing takes at most
 * VF_SIGNAL_STEP_BUDGET bracketing steps (and 200 refinement steps per
 * root), vf_signal_range shares one such budget over all its searches.
 * Where the coefficients have lost the digits a decision needs (heavily
 * overdamped phases: the slow mode is the small difference of numbers of
 * the size of the fast one) the searches say so instead of deciding.
 */
#include "vibroforce/signal.h"

#include <float.h>
#include <math.h>

#include "internal.h"

static double mode_q(double alpha, double wn2) { return alpha * alpha - wn2; }

static int has_mode(const vf_signal *s) { return s->C != 0.0 || s->D != 0.0; }

static int has_sinusoid(const vf_signal *s)
{
    return s->P != 0.0 || s->Q != 0.0;
}

/* 1/(2n)! and 1/(2n+1)!, n = 0..10: the Taylor coefficients of c_q and
 * s_q / tau in z = q tau^2 */
static const double inv_even_fact[11] = {
    1.0, 1.0 / 2, 1.0 / 24, 1.0 / 720, 1.0 / 40320, 1.0 / 3628800,
    1.0 / 479001600, 1.0 / 87178291200.0, 1.0 / 20922789888000.0,
    1.0 / 6402373705728000.0, 1.0 / 2432902008176640000.0};
static const double inv_odd_fact[11] = {
    1.0, 1.0 / 6, 1.0 / 120, 1.0 / 5040, 1.0 / 362880, 1.0 / 39916800,
    1.0 / 6227020800.0, 1.0 / 1307674368000.0, 1.0 / 355687428096000.0,
    1.0 / 121645100408832000.0, 1.0 / 51090942171709440000.0};

/* e^{-alpha tau} c_q(tau) and e^{-alpha tau} s_q(tau). Near q tau^2 = 0 the
 * power series, with as many terms as |z| needs for the tail to stay below
 * 1e-17 (z^N/(2N)! for the last term dropped: N = 4 for |z| < 1e-3, 6 for
 * |z| < 0.05, 10 below 1); away from it trig or, for q > 0, two decaying
 * exponentials so that nothing overflows however large gamma tau is.
 * alpha - gamma = wn2 / (alpha + gamma) avoids the cancellation of a
 * heavily overdamped slow root. */
static void mode_basis(double alpha, double wn2, double tau, double *ec,
                       double *es)
{
    const double q = mode_q(alpha, wn2);
    const double z = q * tau * tau;
    const double az = fabs(z);
    if (az < 1.0) {
        const int nt = az < 1e-3 ? 4 : (az < 0.05 ? 6 : 10);
        double c = inv_even_fact[nt], s = inv_odd_fact[nt];
        for (int n = nt - 1; n >= 0; --n) {
            c = inv_even_fact[n] + z * c;
            s = inv_odd_fact[n] + z * s;
        }
        const double e = (alpha != 0.0) ? exp(-alpha * tau) : 1.0;
        *ec = e * c;
        *es = e * tau * s;
    } else if (q < 0.0) {
        const double beta = sqrt(-q);
        const double e = exp(-alpha * tau);
        *ec = e * cos(beta * tau);
        *es = e * sin(beta * tau) / beta;
    } else {
        const double gamma = sqrt(q);
        const double slow = wn2 / (alpha + gamma);
        const double e1 = exp(-slow * tau);
        const double e2 = exp(-(alpha + gamma) * tau);
        *ec = 0.5 * (e1 + e2);
        *es = 0.5 * (e1 - e2) / gamma;
    }
}

void vf_signal_mode_basis(const vf_signal *s, double tau, double *ec, double *es)
{
    mode_basis(s->alpha_1_s, s->wn2_1_s2, tau, ec, es);
}

/* d/dq of the two mode functions at fixed alpha and tau (q = alpha^2 -
 * wn2): d c_q/dq = tau s_q / 2 and d s_q/dq = (tau c_q - s_q) / (2 q),
 * entire in q like c_q and s_q themselves; near q tau^2 = 0 the second is
 * its power series tau^3 sum_m (m + 1) z^m / (2m + 3)!, z = q tau^2 (the
 * closed form would cancel there). ec, es: the two functions at tau, as
 * vf_signal_mode_basis gives them (the caller has them already). The
 * k-derivative of a slip phase (steady_eqs.c) is made of these, since
 * dq/dk = -1/M. */
void vf_signal_mode_basis_dq(const vf_signal *s, double tau, double ec, double es, double *dec,
                             double *des)
{
    const double alpha = s->alpha_1_s, q = mode_q(alpha, s->wn2_1_s2);
    *dec = 0.5 * tau * es;
    const double z = q * tau * tau;
    if (fabs(z) < 1.0) {
        double sum = 0.0;
        for (int m = 9; m >= 0; --m)
            sum = (m + 1) * inv_odd_fact[m + 1] + z * sum;
        const double e = (alpha != 0.0) ? exp(-alpha * tau) : 1.0;
        *des = e * tau * tau * tau * sum;
    } else {
        *des = (tau * ec - es) / (2.0 * q);
    }
}

void vf_signal_zero(vf_signal *s, double alpha_1_s, double wn2_1_s2,
                    double omega_rad_s)
{
    s->alpha_1_s = alpha_1_s;
    s->wn2_1_s2 = wn2_1_s2;
    s->C = s->D = 0.0;
    s->p0 = s->p1 = s->p2 = 0.0;
    s->P = s->Q = 0.0;
    s->omega_rad_s = omega_rad_s;
    s->mag = s->err = s->err_mode = 0.0;
}

/* A bound on how fast any part of s can change, 1/s: differentiating
 * multiplies the size of the terms (and their rounding) by at most this. */
static double rate_bound(const vf_signal *s)
{
    const double q = mode_q(s->alpha_1_s, s->wn2_1_s2);
    return fabs(s->alpha_1_s) + sqrt(fabs(q)) + sqrt(fabs(s->wn2_1_s2)) +
           fabs(s->omega_rad_s);
}

void vf_signal_eval(const vf_signal *s, double tau, int nder, double *out)
{
    const int mode = has_mode(s);
    const int sinus = has_sinusoid(s);
    double ec = 0.0, es = 0.0, cw = 1.0, sw = 0.0;
    if (mode)
        mode_basis(s->alpha_1_s, s->wn2_1_s2, tau, &ec, &es);
    if (sinus) {
        cw = cos(s->omega_rad_s * tau);
        sw = sin(s->omega_rad_s * tau);
    }
    const double a = s->alpha_1_s, q = mode_q(s->alpha_1_s, s->wn2_1_s2);
    const double w = s->omega_rad_s;
    double C = s->C, D = s->D, p0 = s->p0, p1 = s->p1, p2 = s->p2;
    double P = s->P, Q = s->Q;
    for (int n = 0; n <= nder; ++n) {
        double y = p0 + tau * (p1 + tau * p2);
        if (mode)
            y += C * ec + D * es;
        if (sinus)
            y += P * cw + Q * sw;
        out[n] = y;
        const double Cn = D - a * C, Dn = q * C - a * D;
        C = Cn;
        D = Dn;
        p0 = p1;
        p1 = 2.0 * p2;
        p2 = 0.0;
        const double Pn = w * Q, Qn = -w * P;
        P = Pn;
        Q = Qn;
    }
}

double vf_signal_value(const vf_signal *s, double tau)
{
    double y;
    vf_signal_eval(s, tau, 0, &y);
    return y;
}

void vf_signal_deriv(const vf_signal *in, vf_signal *out)
{
    const double a = in->alpha_1_s, q = mode_q(in->alpha_1_s, in->wn2_1_s2);
    const double w = in->omega_rad_s;
    const double C = in->C, D = in->D, p1 = in->p1, p2 = in->p2;
    const double P = in->P, Q = in->Q;
    out->alpha_1_s = in->alpha_1_s;
    out->wn2_1_s2 = in->wn2_1_s2;
    out->omega_rad_s = in->omega_rad_s;
    out->C = D - a * C;
    out->D = q * C - a * D;
    out->p0 = p1;
    out->p1 = 2.0 * p2;
    out->p2 = 0.0;
    out->P = w * Q;
    out->Q = -w * P;
    /* err: the mode part grows with the mode's own rate; the rest (free
     * motion and sinusoids: p0, p1, P, Q) with the sinusoid's */
    const double rate = rate_bound(in), em = in->err_mode * (fabs(a) + sqrt(fabs(q)));
    const double er = (in->err - in->err_mode) * (w != 0.0 ? fabs(w) : rate);
    out->mag = in->mag * rate;
    out->err_mode = em;
    out->err = em + er;
}

vf_status vf_signal_axpy(double a, const vf_signal *x, vf_signal *y)
{
    if (has_mode(x)) {
        if (has_mode(y) && (y->alpha_1_s != x->alpha_1_s ||
                            y->wn2_1_s2 != x->wn2_1_s2))
            return VF_ERR_INVALID_INPUT;
        y->alpha_1_s = x->alpha_1_s;
        y->wn2_1_s2 = x->wn2_1_s2;
        y->C += a * x->C;
        y->D += a * x->D;
    }
    if (has_sinusoid(x)) {
        if (has_sinusoid(y) && y->omega_rad_s != x->omega_rad_s)
            return VF_ERR_INVALID_INPUT;
        y->omega_rad_s = x->omega_rad_s;
        y->P += a * x->P;
        y->Q += a * x->Q;
    }
    y->p0 += a * x->p0;
    y->p1 += a * x->p1;
    y->p2 += a * x->p2;
    y->mag += fabs(a) * x->mag;
    y->err += fabs(a) * x->err;
    y->err_mode += fabs(a) * x->err_mode;
    return VF_OK;
}

void vf_signal_add_angle_sinusoid(vf_signal *s, double A_cos, double B_sin,
                                  double theta0, double c)
{
    const double c0 = cos(theta0), s0 = sin(theta0);
    s->P += A_cos * c0 + B_sin * s0;
    s->Q += -A_cos * s0 + B_sin * c0;
    s->p0 += c;
    s->mag += fabs(A_cos) + fabs(B_sin) + fabs(c);
    s->err += fabs(A_cos) + fabs(B_sin) + fabs(c);
}

void vf_signal_shift(const vf_signal *in, double t0, vf_signal *out)
{
    vf_signal r = *in;
    if (has_mode(in)) {
        double ec, es;
        mode_basis(in->alpha_1_s, in->wn2_1_s2, t0, &ec, &es);
        const double q = mode_q(in->alpha_1_s, in->wn2_1_s2);
        r.C = in->C * ec + in->D * es;
        r.D = q * in->C * es + in->D * ec;
    }
    r.p0 = in->p0 + t0 * (in->p1 + t0 * in->p2);
    r.p1 = in->p1 + 2.0 * in->p2 * t0;
    r.p2 = in->p2;
    if (has_sinusoid(in)) {
        const double c0 = cos(in->omega_rad_s * t0);
        const double s0 = sin(in->omega_rad_s * t0);
        r.P = in->P * c0 + in->Q * s0;
        r.Q = in->Q * c0 - in->P * s0;
    }
    *out = r;
}

double vf_signal_integral(const vf_signal *s, double t0, double t1)
{
    double sum = 0.0;
    if (has_mode(s)) {
        /* Antiderivative mode (C', D'): the derivative map sends it to (C, D). */
        const double a = s->alpha_1_s;
        const double Ci = -(s->D + a * s->C) / s->wn2_1_s2;
        const double Di = s->C + a * Ci;
        double ec0, es0, ec1, es1;
        mode_basis(s->alpha_1_s, s->wn2_1_s2, t0, &ec0, &es0);
        mode_basis(s->alpha_1_s, s->wn2_1_s2, t1, &ec1, &es1);
        sum += Ci * (ec1 - ec0) + Di * (es1 - es0);
    }
    const double d = t1 - t0;
    /* t1^n - t0^n written with d = t1 - t0 to keep short intervals exact */
    sum += s->p0 * d + s->p1 * 0.5 * d * (t1 + t0) +
           s->p2 * d * (t1 * t1 + t1 * t0 + t0 * t0) / 3.0;
    if (has_sinusoid(s)) {
        const double w = s->omega_rad_s;
        if (w == 0.0) {
            sum += s->P * d;
        } else {
            const double mid = 0.5 * w * (t1 + t0), half = 0.5 * w * d;
            const double dsin = 2.0 * cos(mid) * sin(half);  /* sin wt1 - sin wt0 */
            const double dcos = -2.0 * sin(mid) * sin(half); /* cos wt1 - cos wt0 */
            sum += (s->P * dsin - s->Q * dcos) / w;
        }
    }
    return sum;
}

double vf_signal_deriv_bound(const vf_signal *s, int n, double t0, double t1)
{
    double bound = 0.0;
    if (has_mode(s)) {
        const double a = s->alpha_1_s, q = mode_q(s->alpha_1_s, s->wn2_1_s2);
        double C = s->C, D = s->D;
        for (int i = 0; i < n; ++i) {
            const double Cn = D - a * C, Dn = q * C - a * D;
            C = Cn;
            D = Dn;
        }
        /* |e^{-a t} c_q| and |e^{-a t} s_q| on [t0, t1]: for q <= 0,
         * |c_q| <= 1 and |s_q| <= min(t, 1/beta); for q > 0 the product
         * e^{-a t} cosh(gamma t) decreases (a >= gamma) and
         * sinh(gamma t)/gamma <= cosh(gamma t) min(t, 1/gamma). */
        double bc, bs;
        if (q > 0.0) {
            double ec, es;
            mode_basis(s->alpha_1_s, s->wn2_1_s2, t0, &ec, &es);
            bc = ec;
            bs = ec * fmin(t1, 1.0 / sqrt(q));
        } else {
            bc = exp(-a * t0);
            bs = (q < 0.0) ? bc * fmin(t1, 1.0 / sqrt(-q)) : bc * t1;
        }
        bound += fabs(C) * bc + fabs(D) * bs;
    }
    const double at = fmax(fabs(t0), fabs(t1));
    switch (n) {
    case 0:
        bound += fabs(s->p0) + fabs(s->p1) * at + fabs(s->p2) * at * at;
        break;
    case 1:
        bound += fabs(s->p1) + 2.0 * fabs(s->p2) * at;
        break;
    case 2:
        bound += 2.0 * fabs(s->p2);
        break;
    default:
        break;
    }
    if (has_sinusoid(s)) {
        double wn = 1.0;
        for (int i = 0; i < n; ++i)
            wn *= s->omega_rad_s;
        bound += sqrt(s->P * s->P + s->Q * s->Q) * wn;
    }
    return bound;
}

/* Minimum over t in [0, h] of g0 + g1 t + g2 t^2 / 2 - B3 t^3 / 6: a lower
 * bound of any function with these Taylor terms and |f'''| <= B3. */
static double cubic_lower_min(double g0, double g1, double g2, double B3,
                              double h)
{
    double best = g0;
    const double ph = g0 + h * (g1 + h * (0.5 * g2 - h * B3 / 6.0));
    if (ph < best)
        best = ph;
    double t[2];
    int nt = 0;
    if (B3 > 0.0) {
        /* P'(t) = g1 + g2 t - (B3 / 2) t^2 */
        const double disc = g2 * g2 + 2.0 * B3 * g1;
        if (disc >= 0.0) {
            const double sq = sqrt(disc);
            t[nt++] = (g2 - sq) / B3;
            t[nt++] = (g2 + sq) / B3;
        }
    } else if (g2 != 0.0) {
        t[nt++] = -g1 / g2;
    }
    for (int i = 0; i < nt; ++i) {
        if (t[i] > 0.0 && t[i] < h) {
            const double ti = t[i];
            const double p = g0 + ti * (g1 + ti * (0.5 * g2 - ti * B3 / 6.0));
            if (p < best)
                best = p;
        }
    }
    return best;
}

/* Largest step that can hold no more than an eighth of an oscillation. */
static double max_step(const vf_signal *s, double tau_max)
{
    double h = tau_max;
    if (has_sinusoid(s) && s->omega_rad_s > 0.0)
        h = fmin(h, 2.0 * VF_PI / (8.0 * s->omega_rad_s));
    const double q = mode_q(s->alpha_1_s, s->wn2_1_s2);
    if (has_mode(s) && q < 0.0)
        h = fmin(h, 2.0 * VF_PI / (8.0 * sqrt(-q)));
    return h;
}

/* Zero of sign*y in [a, b] with fa = sign*y(a) > 0 > fb: Newton steps kept
 * inside the bracket, bisection when Newton leaves it. Returns the iterate
 * with the smallest |y|. At most 200 steps: bisection alone halves the
 * bracket to the spacing of doubles in fewer. */
static double refine_root(const vf_signal *s, double sign, double a, double b,
                          double fa, double fb)
{
    double best = (fa < -fb) ? a : b, fbest = fmin(fa, -fb);
    double x = a + (b - a) * fa / (fa - fb);
    for (int it = 0; it < 200; ++it) {
        double y[2];
        vf_signal_eval(s, x, 1, y);
        const double f = sign * y[0], df = sign * y[1];
        if (fabs(f) < fbest) {
            fbest = fabs(f);
            best = x;
        }
        if (f == 0.0)
            return x;
        if (f > 0.0) {
            a = x;
            fa = f;
        } else {
            b = x;
            fb = f;
        }
        if (b - a <= 4.0 * DBL_EPSILON * fabs(b))
            break;
        double xn = (df != 0.0) ? x - f / df : NAN;
        if (!(xn > a && xn < b))
            xn = 0.5 * (a + b);
        if (fabs(xn - x) <= 2.0 * DBL_EPSILON * fabs(x)) {
            /* Newton no longer moves x: converged; no confirming step is
             * taken, the best iterate so far is returned */
            break;
        }
        x = xn;
    }
    return best;
}

/* every coefficient, and the mode's q and rate, finite */
static int finite_signal(const vf_signal *s)
{
    const double q = mode_q(s->alpha_1_s, s->wn2_1_s2);
    return isfinite(s->alpha_1_s) && isfinite(s->wn2_1_s2) && isfinite(q) &&
           isfinite(s->C) && isfinite(s->D) && isfinite(s->p0) && isfinite(s->p1) &&
           isfinite(s->p2) && isfinite(s->P) && isfinite(s->Q) &&
           isfinite(s->omega_rad_s) && isfinite(s->mag) && isfinite(s->err) &&
           isfinite(rate_bound(s));
}

double vf_signal_rounding_level(const vf_signal *s, double t0, double t1)
{
    const double scale = vf_signal_deriv_bound(s, 0, t0, t1);
    return 32.0 * DBL_EPSILON * fmax(scale, s->mag);
}

/* 1 if a rounding level rho of y on [t0, t1] is small enough to decide
 * on (see VF_SIGNAL_RESOLUTION): against `known`, a size already seen, or
 * the sinusoid's amplitude (at least max(|P|, |Q|)), which y reaches once
 * its mode has decayed and which is computed to a few ulp; only if that is
 * not enough against the largest |y| at 17 points of [t0, t0 + T],
 * T = max(t1 - t0, 2 pi / omega), so that a short interval that starts at
 * a structural zero is judged by what the signal does. The points are
 * spread by the golden ratio, not evenly, so that they cannot all fall on
 * zeros of a sinusoid whose period divides T. */
static int resolved(const vf_signal *s, double t0, double t1, double rho, double known)
{
    known = fmax(known, fmax(fabs(s->P), fabs(s->Q)));
    if (rho <= VF_SIGNAL_RESOLUTION * known)
        return 1;
    if (!(rho < INFINITY))
        return 0;
    double T = t1 - t0;
    if (s->omega_rad_s > 0.0)
        T = fmax(T, 2.0 * VF_PI / s->omega_rad_s);
    double size = known, u = 0.0;
    for (int i = 0; i <= 16; ++i, u += 0.6180339887498949) {
        u -= floor(u);
        size = fmax(size, fabs(vf_signal_value(s, t0 + T * u)));
    }
    return rho <= VF_SIGNAL_RESOLUTION * size;
}

/* first_crossing with a shared step budget, decremented per step */
static vf_signal_result crossing(const vf_signal *s, double sign, double tau_max,
                                 double *tau_root, long *budget)
{
    *tau_root = NAN;
    if (!(tau_max > 0.0))
        return VF_SIGNAL_NO_CROSSING;
    if (!finite_signal(s) || !isfinite(tau_max))
        return VF_SIGNAL_UNDECIDED;
    const double scale = vf_signal_deriv_bound(s, 0, 0.0, tau_max);
    if (scale == 0.0)
        return VF_SIGNAL_NO_CROSSING;
    const double noise = 32.0 * DBL_EPSILON * fmax(scale, s->mag);
    const double hmax = max_step(s, tau_max);
    const double hmin = 64.0 * DBL_EPSILON * tau_max;
    double g[4];
    vf_signal_eval(s, 0.0, 2, g);
    double g0 = sign * g[0], g1 = sign * g[1], g2 = sign * g[2];
    if (g0 < -noise) {
        *tau_root = 0.0;
        return VF_SIGNAL_CROSSING;
    }
    if (!resolved(s, 0.0, tau_max, 32.0 * DBL_EPSILON * fmax(scale, s->err), fabs(g0)))
        return VF_SIGNAL_UNDECIDED;
    double tau = 0.0, h = hmax;
    while (tau < tau_max) {
        if (--*budget < 0)
            return VF_SIGNAL_GAVE_UP;
        if (h > tau_max - tau)
            h = tau_max - tau;
        const double t1 = tau + h;
        const double B3 = vf_signal_deriv_bound(s, 3, tau, t1);
        int advance = cubic_lower_min(g0, g1, g2, B3, h) >= -noise;
        if (!advance) {
            double gr[2];
            vf_signal_eval(s, t1, 0, gr);
            const double fr = sign * gr[0];
            if (fr < -noise) {
                const double B2 = vf_signal_deriv_bound(s, 2, tau, t1);
                /* sign*y' < 0 throughout: exactly one crossing, refine it */
                if (g1 + B2 * h < 0.0 || h <= hmin) {
                    *tau_root = (g0 <= 0.0) ? tau
                                            : refine_root(s, sign, tau, t1, g0, fr);
                    return VF_SIGNAL_CROSSING;
                }
            } else if (h <= hmin) {
                advance = 1; /* a tangency below the rounding level */
            }
        }
        if (advance) {
            tau = t1;
            if (tau >= tau_max)
                break;
            vf_signal_eval(s, tau, 2, g);
            g0 = sign * g[0];
            g1 = sign * g[1];
            g2 = sign * g[2];
            h = fmin(2.0 * h, hmax);
        } else {
            h *= 0.5;
        }
    }
    return VF_SIGNAL_NO_CROSSING;
}

vf_signal_result vf_signal_first_crossing(const vf_signal *s, double sign,
                                          double tau_max, double *tau_root)
{
    long budget = VF_SIGNAL_STEP_BUDGET;
    return crossing(s, sign, tau_max, tau_root, &budget);
}

vf_status vf_signal_status(vf_signal_result r)
{
    return r == VF_SIGNAL_GAVE_UP ? VF_ERR_BUDGET
                                  : (r == VF_SIGNAL_UNDECIDED ? VF_ERR_PRECISION : VF_OK);
}

static void set_if(double *p, double v)
{
    if (p)
        *p = v;
}

vf_signal_result vf_signal_range(const vf_signal *s, double t0, double t1, double *min,
                                 double *max, double *tau_min, double *tau_max)
{
    set_if(min, NAN);
    set_if(max, NAN);
    set_if(tau_min, NAN);
    set_if(tau_max, NAN);
    if (!finite_signal(s) || !isfinite(t0) || !isfinite(t1))
        return VF_SIGNAL_UNDECIDED;
    double y0 = vf_signal_value(s, t0), y1 = vf_signal_value(s, t1);
    double mn = y0, mx = y0, amn = t0, amx = t0;
    if (y1 < mn) {
        mn = y1;
        amn = t1;
    }
    if (y1 > mx) {
        mx = y1;
        amx = t1;
    }
    const double len = t1 - t0;
    const double scale = vf_signal_deriv_bound(s, 0, t0, t1);
    if (len > 0.0 && scale > 0.0 &&
        !resolved(s, t0, t1, 32.0 * DBL_EPSILON * fmax(scale, s->err), fmax(fabs(y0), fabs(y1))))
        return VF_SIGNAL_UNDECIDED;
    vf_signal d;
    vf_signal_deriv(s, &d);
    const double dnoise = vf_signal_rounding_level(&d, t0, t1);
    long budget = VF_SIGNAL_STEP_BUDGET;
    double u = 0.0;
    while (u < len) {
        if (--budget < 0)
            return VF_SIGNAL_GAVE_UP;
        vf_signal du;
        vf_signal_shift(&d, t0 + u, &du);
        double dd[3];
        vf_signal_eval(&du, 0.0, 2, dd);
        /* which way y' leaves u: the first derivative above rounding. At
         * a root just located, y' is also off by its slope times the
         * spacing of doubles at t0 + u, where the root had to be rounded
         * to: below that, the sign of y' is the side the rounding fell on
         * and y'' tells the way */
        const double dnoise_u = fmax(dnoise, 8.0 * DBL_EPSILON * fabs(t0 + u) * fabs(dd[1]));
        double sign = 0.0;
        for (int i = 0; i < 3 && sign == 0.0; ++i) {
            if (fabs(dd[i]) > dnoise_u * (i == 0 ? 1.0 : 0.0) && dd[i] != 0.0)
                sign = (dd[i] > 0.0) ? 1.0 : -1.0;
        }
        if (sign == 0.0) {
            /* y' within rounding of 0 and its next two derivatives exactly
             * 0: only a y' that is identically 0 (a constant y) does that;
             * anything else is not resolved */
            if (vf_signal_deriv_bound(&d, 0, t0 + u, t1) == 0.0)
                break;
            return VF_SIGNAL_UNDECIDED;
        }
        double r;
        const vf_signal_result c = crossing(&du, sign, len - u, &r, &budget);
        if (c < 0)
            return c;
        if (c == VF_SIGNAL_NO_CROSSING)
            break;
        if (r <= 0.0 || t0 + (u + r) == t0 + u) /* always move on */
            r = fmax(r, 64.0 * DBL_EPSILON * (len > 0.0 ? len : 1.0));
        u += r;
        if (u >= len)
            break;
        const double yv = vf_signal_value(s, t0 + u);
        if (yv < mn) {
            mn = yv;
            amn = t0 + u;
        }
        if (yv > mx) {
            mx = yv;
            amx = t0 + u;
        }
    }
    set_if(min, mn);
    set_if(max, mx);
    set_if(tau_min, amn);
    set_if(tau_max, amx);
    return VF_SIGNAL_OK;
}

vf_status vf_oscillator(double m, double c, double k, double F0, double Fc,
                        double Fs, double omega, double y0, double v0,
                        vf_signal *out)
{
    if (!(m > 0.0) || !(c >= 0.0) || !(k >= 0.0) || (k == 0.0 && c != 0.0) ||
        !isfinite(m) || !isfinite(c) || !isfinite(k) ||
        !isfinite(F0) || !isfinite(Fc) || !isfinite(Fs) || !isfinite(omega) ||
        !isfinite(y0) || !isfinite(v0))
        return VF_ERR_INVALID_INPUT;
    vf_signal_zero(out, c / (2.0 * m), k / m, omega);
    /* particular: constant (or, without a spring, the uniform acceleration) */
    if (k > 0.0)
        out->p0 = F0 / k;
    else
        out->p2 = F0 / (2.0 * m);
    /* particular sinusoid: (k - m w^2 + i c w) Y = F */
    if (Fc != 0.0 || Fs != 0.0) {
        const double K = k - m * omega * omega, Cw = c * omega;
        const double det = K * K + Cw * Cw;
        if (det >= DBL_MIN && isfinite(det)) {
            out->P = (K * Fc - Cw * Fs) / det;
            out->Q = (K * Fs + Cw * Fc) / det;
        } else {
            /* K^2 + Cw^2 overflows or is subnormal (c or k beyond ~1e150,
             * or tiny): the same quotient with K and Cw scaled by the larger */
            const double sc = fmax(fabs(K), fabs(Cw));
            if (sc == 0.0)
                return VF_ERR_RESONANCE;
            if (!isfinite(sc))
                return VF_ERR_PRECISION;
            const double Kn = K / sc, Cn = Cw / sc, dn = Kn * Kn + Cn * Cn;
            out->P = (Kn * Fc - Cn * Fs) / dn / sc;
            out->Q = (Kn * Fs + Cn * Fc) / dn / sc;
        }
    }
    /* homogeneous part takes up the initial conditions */
    const double h0 = y0 - (out->p0 + out->P);
    const double hd0 = v0 - (out->p1 + omega * out->Q);
    out->mag = fabs(y0) + fabs(out->p0) + fabs(out->P) + fabs(out->Q) +
               (fabs(v0) + fabs(F0) / m) / (rate_bound(out) + 1e-300);
    /* err: the sizes that cancel in C = y0 - p0 - P and in D = v0 - p1 -
     * omega Q + alpha C, in metres (the velocities over the fastest rate;
     * mag above also adds F0 / m over it, an acceleration over a rate, and
     * stays as it is because it sets the rounding level of every decision).
     * With a spring they all sit in the mode; without one in p0 and p1. */
    out->err = fabs(y0) + fabs(out->p0) + fabs(out->P) + fabs(out->Q) +
               (fabs(v0) + fabs(omega * out->Q)) / (rate_bound(out) + 1e-300);
    out->err_mode = (k > 0.0) ? out->err : 0.0;
    if (k > 0.0) {
        out->C = h0;
        out->D = hd0 + out->alpha_1_s * h0;
    } else {
        out->p0 += h0;
        out->p1 += hd0;
    }
    /* c / 2m, k / m, alpha^2 - k / m or a coefficient beyond the range of
     * doubles: the phase has no representation (never a NaN result) */
    if (!finite_signal(out))
        return VF_ERR_PRECISION;
    return VF_OK;
}
