/* steady.c - steady state against a wall (steady.h; MODEL.md sections 5-6):
 * eqs 22-27 solved by Ceres (solvers/lsq.h) from physics-based guesses,
 * certified by the closed forms, with the force of eqs 29-30.
 *
 * Initial guesses, in the order tried:
 *  1. Soft-spring limit. When the manipulator's natural frequency is far
 *     below the drive's, the spring force hardly changes over a cycle: the
 *     platform slips like a free platform held back by a constant force F0.
 *     F0 is the smallest force at which that platform's forward and reverse
 *     slip episodes (closed forms of the free motion, eqs 15/19 with k = b = 0
 *     plus -F0) cancel. Then x1 = F0/k - (forward slip)/2 and the slip
 *     angles of that free motion start Ceres. Divided by W, the free motion
 *     depends only on rho = A/W, mu and f0 = F0/W (angles exactly,
 *     displacements in units of W/(M omega^2)), so the workspace tabulates
 *     f0, the angles and the forward slip against rho once per mu and a
 *     cold guess is an interpolation.
 *  2. Shooting on the exact dynamics: from stick at x1, the first slip
 *     onset (23), the forward phase to its first v = 0, the reverse phase
 *     to its first v = 0 give x3(x1); Brent's method on x3(x1) - x1 gives
 *     the cycle to ~1e-12 and Ceres polishes it. Slower, used only if 1
 *     does not certify.
 * A warm start from a neighbour (continuation in a sweep) comes first when
 * the caller has one.
 */
#include "vibroforce/steady.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../solvers/lsq.h"
#include "internal.h"
#include "root1d.h"
#include "steady_eqs.h"
#include "vibroforce/onset.h"
#include "vibroforce/phase.h"
#include "vibroforce/signal.h"

void vf_steady_options_default(vf_steady_options *o)
{
    o->residual_tol = 1e-10;
    o->max_iterations = 60;
    o->min_phase_rad = 1e-6;
    o->guesses = VF_GUESS_ALL;
}

/* the soft-spring guess against rho = A/W for one friction law (see the top) */
#define SOFT_N 160
typedef struct {
    int built;
    double mu[4], rho0, rho1; /* the platform's four coefficients */
    double f0[SOFT_N], th[SOFT_N][3], yf[SOFT_N];
    int ok[SOFT_N];
} soft_table;

struct vf_steady_workspace {
    vf_tiny6 *tiny;
    double onset_key[8]; /* M, m, r, g and the friction of the cached onset */
    double onset_rad_s;
    soft_table soft;
};

vf_steady_workspace *vf_steady_workspace_new(void)
{
    vf_steady_workspace *ws = calloc(1, sizeof *ws);
    if (!ws)
        return NULL;
    ws->tiny = vf_tiny6_new();
    if (!ws->tiny) {
        free(ws);
        return NULL;
    }
    ws->onset_rad_s = NAN;
    return ws;
}

void vf_steady_workspace_free(vf_steady_workspace *ws)
{
    if (!ws)
        return;
    vf_tiny6_free(ws->tiny);
    free(ws);
}

double vf_steady_onset_rad_s(vf_steady_workspace *ws, const vf_params *p)
{
    const double key[8] = {p->M_kg, p->m_kg, p->r_m, p->g_m_s2, p->mu_static_forward,
                           p->mu_kinetic_forward, p->mu_static_backward, p->mu_kinetic_backward};
    if (memcmp(key, ws->onset_key, sizeof key) != 0 || isnan(ws->onset_rad_s)) {
        vf_onset on;
        const vf_status s = vf_onset_compute(p, 0.0, &on);
        ws->onset_rad_s = (s == VF_OK) ? on.omega_onset_rad_s : INFINITY;
        memcpy(ws->onset_key, key, sizeof key);
    }
    return ws->onset_rad_s;
}

static void fill_nan(vf_steady *out, double omega)
{
    out->x1_m = out->x2_m = out->x3_m = NAN;
    out->theta1_rad = out->theta2_rad = out->theta3_rad = NAN;
    out->force_mean_n = out->force_mean_eq30_n = NAN;
    out->force_min_n = out->force_max_n = out->ripple = NAN;
    out->residual_norm = NAN;
    out->iterations = 0;
    out->omega_rad_s = omega;
}

/* ---- certification -------------------------------------------------- */

/* F = k x + b x' of a phase signal */
static void force_signal(const vf_params *p, const vf_signal *x, vf_signal *F)
{
    vf_signal v;
    vf_signal_deriv(x, &v);
    vf_signal_zero(F, x->alpha_1_s, x->wn2_1_s2, x->omega_rad_s);
    vf_signal_axpy(p->k_n_per_m, x, F);
    vf_signal_axpy(p->b_n_s_per_m, &v, F);
}

vf_status vf_steady_certify(const vf_params *p, const vf_steady_options *o,
                            const double xs[3], const double ths[3], vf_steady *out)
{
    fill_nan(out, p->omega_rad_s);
    vf_status rc = vf_params_validate(p, VF_PARAM_ALL, NULL, NULL, 0);
    if (rc != VF_OK)
        return out->status = rc;
    /* theta1 into [0, 2 pi), the others shifted with it */
    const double shift = VF_TWO_PI * floor(ths[0] / VF_TWO_PI);
    const double th1 = ths[0] - shift, th2 = ths[1] - shift, th3 = ths[2] - shift;
    const double x1 = xs[0], x2 = xs[1], x3 = xs[2];
    out->x1_m = x1;
    out->x2_m = x2;
    out->x3_m = x3;
    out->theta1_rad = th1;
    out->theta2_rad = th2;
    out->theta3_rad = th3;
    const double L = vf_steady_length_scale(p);
    const double z[6] = {x1 / L, x2 / L, x3 / L, th1, th2, th3};
    double r[6];
    if (!vf_steady_residuals6(p, z, r, NULL))
        return out->status = VF_ERR_NOT_CONVERGED;
    double n2 = 0.0;
    for (int i = 0; i < 6; ++i)
        n2 += r[i] * r[i];
    out->residual_norm = sqrt(n2);

    const double A = vf_drive_amplitude_n(p), W = vf_weight_n(p);
    const double k = p->k_n_per_m, w = p->omega_rad_s;
    const double mu = p->mu_static_forward, mub = p->mu_static_backward;
    vf_signal xf, xr, Ff, Fr, vf, vr;
    if ((rc = vf_phase_slip(p, 1, th1, x1, 0.0, &xf)) != VF_OK ||
        (rc = vf_phase_slip(p, -1, th2, x2, 0.0, &xr)) != VF_OK)
        return out->status = rc; /* resonance, or a phase that overflows */
    force_signal(p, &xf, &Ff);
    force_signal(p, &xr, &Fr);
    vf_signal_deriv(&xf, &vf);
    vf_signal_deriv(&xr, &vr);
    const double tau2 = (th2 - th1) / w, tau3 = (th3 - th2) / w;

    /* the force outputs, also for a rejected root (they say what it was) */
    double mean, mean30;
    if (vf_steady_mean_force(p, z, &mean, &mean30)) {
        out->force_mean_n = mean;
        out->force_mean_eq30_n = mean30;
    }
    /* a range that cannot be decided (signal.h) leaves the force range NaN
     * and, if every check below passes, is the status */
    vf_signal_result range_rc = VF_SIGNAL_OK;
    double frho = NAN; /* the rounding level of the force values */
    if (tau2 > 0.0 && tau3 > 0.0) {
        frho = fmax(vf_signal_rounding_level(&Ff, 0.0, tau2),
                    vf_signal_rounding_level(&Fr, 0.0, tau3));
        double fmin1, fmax1, fmin2, fmax2;
        range_rc = vf_signal_range(&Ff, 0.0, tau2, &fmin1, &fmax1, NULL, NULL);
        if (range_rc == VF_SIGNAL_OK)
            range_rc = vf_signal_range(&Fr, 0.0, tau3, &fmin2, &fmax2, NULL, NULL);
        const double fs = k * x1; /* stick */
        if (range_rc == VF_SIGNAL_OK) {
            out->force_min_n = fmin(fs, fmin(fmin1, fmin2));
            out->force_max_n = fmax(fs, fmax(fmax1, fmax2));
            out->ripple = (out->force_max_n - out->force_min_n) / out->force_mean_n;
        }
    }

    if (!(out->residual_norm <= o->residual_tol))
        return out->status = VF_ERR_NOT_CONVERGED;
    if (!(th2 - th1 > o->min_phase_rad && th3 - th2 > o->min_phase_rad))
        return out->status = VF_ERR_PHASE_ORDER;
    if (!(th3 < th1 + VF_TWO_PI))
        return out->status = VF_ERR_NO_STICK;
    if (!(x1 > 0.0))
        return out->status = VF_ERR_DETACHES;
    if (!(cos(th1) + mu * sin(th1) > 0.0))
        return out->status = VF_ERR_FALLING_SIDE;
    double root;
    vf_signal_result c;
    /* a search that cannot decide (signal.h) is its own status, not a verdict */
#define VF_CHECK(call, fail)                                                  \
    if ((c = (call)) < 0)                                                     \
        return out->status = vf_signal_status(c);                             \
    if (c == VF_SIGNAL_CROSSING)                                              \
        return out->status = (fail)
    /* v > 0 strictly inside the forward phase: its first zero is theta2 */
    VF_CHECK(vf_signal_first_crossing(&vf, 1.0, tau2 * (1.0 - 1e-9), &root), VF_ERR_VELOCITY_SIGN);
    /* at theta2 static friction cannot hold: the net force pulls back */
    if (!(A * sin(th2) - k * x2 + mub * (W + A * cos(th2)) < -1e-12 * A))
        return out->status = VF_ERR_NO_REVERSE_SLIP;
    VF_CHECK(vf_signal_first_crossing(&vr, -1.0, tau3 * (1.0 - 1e-9), &root), VF_ERR_VELOCITY_SIGN);
    /* stick over [theta3, theta1 + 2 pi]: mu_sf N - (A sin - k x1) >= 0 and
     * mu_sb N + (A sin - k x1) >= 0, as functions of the angle since theta3
     * (unit "frequency") */
    const double Lstick = th1 + VF_TWO_PI - th3;
    vf_signal gf, gr;
    vf_signal_zero(&gf, 0.0, 0.0, 1.0);
    vf_signal_add_angle_sinusoid(&gf, mu * A, -A, th3, mu * W + k * x1);
    vf_signal_zero(&gr, 0.0, 0.0, 1.0);
    vf_signal_add_angle_sinusoid(&gr, mub * A, A, th3, mub * W - k * x1);
    VF_CHECK(vf_signal_first_crossing(&gf, 1.0, Lstick * (1.0 - 1e-8), &root), VF_ERR_STICK_VIOLATED);
    VF_CHECK(vf_signal_first_crossing(&gr, 1.0, Lstick, &root), VF_ERR_STICK_VIOLATED);
    /* contact: k x + b v > 0 through the reverse phase (in the forward phase
     * v >= 0 and x >= x1 > 0 already) */
    VF_CHECK(vf_signal_first_crossing(&Fr, 1.0, tau3, &root), VF_ERR_DETACHES);
#undef VF_CHECK
    (void)x3;
    /* the invariants of an ok, checked on the numbers reported: every
     * output finite, 0 < F_min <= F_mean <= F_max, and F_min above the
     * rounding level of the force, so that it is positive beyond doubt. A
     * smaller minimum that the contact check let through is a touch of
     * zero within rounding: the manipulator is at the edge of detaching */
    if (range_rc != VF_SIGNAL_OK)
        return out->status = vf_signal_status(range_rc);
    const double outs[] = {out->x1_m, out->x2_m, out->x3_m, out->theta1_rad,
                           out->theta2_rad, out->theta3_rad, out->force_mean_n,
                           out->force_mean_eq30_n, out->force_min_n, out->force_max_n,
                           out->ripple, out->residual_norm};
    for (size_t i = 0; i < sizeof outs / sizeof outs[0]; ++i)
        if (!isfinite(outs[i]))
            return out->status = VF_ERR_PRECISION;
    if (!(out->force_min_n > frho))
        return out->status = VF_ERR_DETACHES;
    if (!(out->force_min_n <= out->force_mean_n && out->force_mean_n <= out->force_max_n))
        return out->status = VF_ERR_PRECISION;
    return out->status = VF_OK;
}

/* ---- Ceres ----------------------------------------------------------- */

static int residual_cb(void *user, const double *z, double *r, double *J)
{
    return vf_steady_residuals6((const vf_params *)user, z, r, J);
}

static vf_status solve_from_z(vf_steady_workspace *ws, const vf_params *p,
                              const vf_steady_options *o, double z[6], vf_steady *out)
{
    vf_lsq_options lo;
    lo.max_iterations = o->max_iterations;
    lo.cost_threshold = 0.5 * 1e-24; /* |r| < 1e-12: 100 x inside residual_tol */
    lo.parameter_tolerance = 1e-15;
    lo.gradient_tolerance = 0.0;
    /* (22)-(27) are well conditioned (cond(J) ~ 1e3) but J'J has
     * eigenvalues down to ~1e-6: Ceres' default damping (radius 1e4) would
     * smother that direction for several iterations, so start as
     * Gauss-Newton and let rejected steps raise the damping */
    lo.initial_trust_region_radius = 1e12;
    vf_lsq_summary sum;
    vf_tiny6_solve(ws->tiny, residual_cb, (void *)p, z, &lo, &sum);
    const double L = vf_steady_length_scale(p);
    const double xs[3] = {z[0] * L, z[1] * L, z[2] * L}, ths[3] = {z[3], z[4], z[5]};
    vf_steady_certify(p, o, xs, ths, out);
    out->iterations = sum.iterations;
    return out->status;
}

/* ---- guess 1: soft-spring limit ---------------------------------------- */

/* the next angle >= from at which sin(th + phase) = c on its falling side */
static double falling_root(double phase, double c, double from)
{
    double th = VF_PI - asin(c) - phase;
    th += VF_TWO_PI * ceil((from - th) / VF_TWO_PI);
    return th;
}

/* The free platform held back by f0, in units of W and with the angle as
 * time: y'' = rho (sin th - s mu_k cos th) - s mu_k - f0 while slipping in
 * direction s; it breaks forward where rho (sin th - mu_sf cos th) =
 * mu_sf + f0 and back where rho (sin th + mu_sb cos th) = f0 - mu_sb. */
typedef struct {
    double rho, mus_f, muk_f, mus_b, muk_b;
    double f0, th1, th2, th3, yf, yr;
} soft_ctx;

static int soft_slip(const soft_ctx *c, int dir, double f0, double tha, double *the, double *dy)
{
    const double s = dir, ca = cos(tha), sa = sin(tha), mu = dir > 0 ? c->muk_f : c->muk_b;
    vf_signal y, v;
    if (vf_oscillator(1.0, 0.0, 0.0, -s * mu - f0, c->rho * (sa - s * mu * ca),
                      c->rho * (ca + s * mu * sa), 1.0, 0.0, 0.0, &y) != VF_OK)
        return 0;
    vf_signal_deriv(&y, &v);
    double u;
    if (!vf_signal_first_crossing(&v, s, 4.0 * VF_TWO_PI, &u))
        return 0;
    *the = tha + u;
    *dy = vf_signal_value(&y, u);
    return 1;
}

/* net slip over one cycle (forward + reverse), NaN where undefined */
static double soft_drift(double f0, void *user)
{
    soft_ctx *c = user;
    const double mu = c->mus_f, rho = c->rho, R = rho * sqrt(1.0 + mu * mu), phi = atan(mu);
    const double arg = (f0 + mu) / R;
    if (!(arg < 1.0))
        return NAN;
    c->th1 = phi + asin(arg);
    if (!soft_slip(c, 1, f0, c->th1, &c->th2, &c->yf))
        return NAN;
    double thr = c->th2;
    const double mub = c->mus_b;
    if (!(rho * sin(thr) - f0 + mub * (1.0 + rho * cos(thr)) < 0.0)) {
        /* it sticks at theta2 and breaks back later */
        const double cr = (f0 - mub) / (rho * sqrt(1.0 + mub * mub));
        if (!(fabs(cr) < 1.0))
            return NAN;
        thr = falling_root(atan(mub), cr, c->th2);
    }
    if (!soft_slip(c, -1, f0, thr, &c->th3, &c->yr))
        return NAN;
    return c->yf + c->yr;
}

/* the smallest f0 > 0 with zero drift: scan up from 0, then Brent */
static int soft_solve(double rho, const double mu[4], soft_ctx *c)
{
    c->rho = rho;
    c->mus_f = mu[0];
    c->muk_f = mu[1];
    c->mus_b = mu[2];
    c->muk_b = mu[3];
    const double fmax = rho * sqrt(1.0 + mu[0] * mu[0]) - mu[0];
    if (!(fmax > 0.0))
        return 0;
    double a = 0.0, fa = soft_drift(0.0, c);
    if (!(fa > 0.0))
        return 0;
    const int n = 16;
    for (int i = 1; i <= n; ++i) {
        const double b = fmax * i / (n + 1.0), fb = soft_drift(b, c);
        if (isnan(fb))
            return 0;
        if (fb <= 0.0) {
            double f0;
            if (vf_brent(soft_drift, c, a, b, fa, fb, 1e-12, 0.0, 100, &f0) != 0)
                return 0;
            c->f0 = f0;
            return !isnan(soft_drift(f0, c));
        }
        a = b;
        fa = fb;
    }
    return 0;
}

static void platform_mu(const vf_params *p, double mu[4])
{
    mu[0] = p->mu_static_forward;
    mu[1] = p->mu_kinetic_forward;
    mu[2] = p->mu_static_backward;
    mu[3] = p->mu_kinetic_backward;
}

static void soft_table_build(soft_table *t, const double mu[4], double rho_onset)
{
    memcpy(t->mu, mu, sizeof t->mu);
    t->rho0 = rho_onset * (1.0 + 1e-6);
    t->rho1 = 1.0;
    t->built = 1;
    for (int i = 0; i < SOFT_N; ++i) {
        soft_ctx c;
        const double rho = t->rho0 + (t->rho1 - t->rho0) * i / (SOFT_N - 1.0);
        t->ok[i] = (i < SOFT_N - 1) && soft_solve(rho, mu, &c);
        if (t->ok[i]) {
            t->f0[i] = c.f0;
            t->th[i][0] = c.th1;
            t->th[i][1] = c.th2;
            t->th[i][2] = c.th3;
            t->yf[i] = c.yf;
        }
    }
}

static int guess_soft_spring(vf_steady_workspace *ws, const vf_params *p, double z[6])
{
    const double A = vf_drive_amplitude_n(p), W = vf_weight_n(p), rho = A / W;
    soft_table *t = &ws->soft;
    double mu[4];
    platform_mu(p, mu);
    if (!t->built || memcmp(t->mu, mu, sizeof mu) != 0) {
        const double onset = vf_steady_onset_rad_s(ws, p);
        if (!isfinite(onset))
            return 0;
        soft_table_build(t, mu, 2.0 * p->m_kg * p->r_m * onset * onset / W);
    }
    const double u = (rho - t->rho0) / (t->rho1 - t->rho0) * (SOFT_N - 1.0);
    const int i = (int)floor(u);
    double f0, th[3], yf;
    if (i >= 0 && i + 1 < SOFT_N && t->ok[i] && t->ok[i + 1]) {
        const double fr = u - i;
        f0 = t->f0[i] + fr * (t->f0[i + 1] - t->f0[i]);
        yf = t->yf[i] + fr * (t->yf[i + 1] - t->yf[i]);
        for (int j = 0; j < 3; ++j)
            th[j] = t->th[i][j] + fr * (t->th[i + 1][j] - t->th[i][j]);
    } else {
        soft_ctx c;
        if (!soft_solve(rho, mu, &c))
            return 0;
        f0 = c.f0;
        th[0] = c.th1;
        th[1] = c.th2;
        th[2] = c.th3;
        yf = c.yf;
    }
    const double k = p->k_n_per_m, L = vf_steady_length_scale(p);
    const double F0 = f0 * W, dfwd = yf * W / (p->M_kg * p->omega_rad_s * p->omega_rad_s);
    double x1 = F0 / k - 0.5 * dfwd;
    if (!(x1 > 0.0))
        x1 = 0.5 * F0 / k;
    z[0] = x1 / L;
    z[1] = (x1 + dfwd) / L;
    z[2] = x1 / L;
    z[3] = th[0];
    z[4] = th[1];
    z[5] = th[2];
    return 1;
}

/* ---- guess 2: shooting on the exact dynamics ----------------------------- */

typedef struct {
    const vf_params *p;
    double A, W, R, phi;
    double th[3], x2, x3;
    int stuck_at_th2; /* the last shot stuck at theta2 before slipping back */
    double th2_rev;   /* where it broke back */
} shoot_ctx;

static double shoot(double x1, void *user)
{
    shoot_ctx *c = user;
    const vf_params *p = c->p;
    const double k = p->k_n_per_m, mu = p->mu_static_forward, A = c->A, W = c->W,
                 w = p->omega_rad_s;
    const double arg = (k * x1 + mu * c->W) / c->R;
    if (!(arg < 1.0))
        return NAN;
    c->th[0] = c->phi + asin(arg);
    vf_signal x, v;
    double tau;
    if (vf_phase_slip(p, 1, c->th[0], x1, 0.0, &x) != VF_OK)
        return NAN;
    vf_signal_deriv(&x, &v);
    if (!vf_signal_first_crossing(&v, 1.0, 4.0 * VF_TWO_PI / w, &tau))
        return NAN;
    c->th[1] = c->th[0] + w * tau;
    c->x2 = vf_signal_value(&x, tau);
    double thr = c->th[1];
    const double mub = p->mu_static_backward;
    c->stuck_at_th2 = 0;
    if (!(A * sin(thr) - k * c->x2 + mub * (W + A * cos(thr)) < 0.0)) {
        const double cr = (k * c->x2 - mub * W) / (A * sqrt(1.0 + mub * mub));
        if (!(fabs(cr) < 1.0))
            return NAN;
        thr = falling_root(atan(mub), cr, c->th[1]);
        c->stuck_at_th2 = 1;
    }
    c->th2_rev = thr;
    if (vf_phase_slip(p, -1, thr, c->x2, 0.0, &x) != VF_OK)
        return NAN;
    vf_signal_deriv(&x, &v);
    if (!vf_signal_first_crossing(&v, -1.0, 4.0 * VF_TWO_PI / w, &tau))
        return NAN;
    c->th[2] = thr + w * tau;
    c->x3 = vf_signal_value(&x, tau);
    return c->x3 - x1;
}

/* Returns the largest x1 for which (23) has a solution: k x1 + mu_sf W = R. */
static double shoot_init(shoot_ctx *c, const vf_params *p)
{
    const double mu = p->mu_static_forward;
    c->p = p;
    c->A = vf_drive_amplitude_n(p);
    c->W = vf_weight_n(p);
    c->R = c->A * sqrt(1.0 + mu * mu);
    c->phi = atan(mu);
    return (c->R - mu * c->W) / p->k_n_per_m;
}

/* x3 - x1 < 0 at x1 = 0+: the exact one-cycle map with the lightest
 * contact ends with less deformation than it started with. */
static int shoot_retreats(const vf_params *p)
{
    shoot_ctx c;
    const double xmax = shoot_init(&c, p);
    const double f = shoot(1e-9 * xmax, &c);
    return !isnan(f) && f < 0.0;
}

/* Roots of x3(x1) - x1, scanned from small x1 up. The map jumps where the
 * cycle changes branch (at theta2 the platform sticks instead of slipping
 * back), so a sign change is a root only if the map is small there. */
static int guess_shooting(const vf_params *p, double zs[][6], int max)
{
    shoot_ctx c;
    const double xmax = shoot_init(&c, p);
    if (!(xmax > 0.0))
        return 0;
    const double L = vf_steady_length_scale(p);
    const int n = 32;
    int found = 0;
    double xa = 1e-9 * xmax, fa = shoot(xa, &c);
    for (int i = 1; i <= n && found < max; ++i) {
        const double xb = (i == n) ? xmax * (1.0 - 1e-9) : xmax * i / n;
        const double fb = shoot(xb, &c);
        if (!isnan(fa) && !isnan(fb) && (fa > 0.0) != (fb > 0.0)) {
            double x1;
            if (vf_brent(shoot, &c, xa, xb, fa, fb, 1e-13, 0.0, 200, &x1) == 0 &&
                fabs(shoot(x1, &c)) <= 1e-9 * xmax) {
                double *z = zs[found++];
                z[0] = x1 / L;
                z[1] = c.x2 / L;
                z[2] = c.x3 / L;
                z[3] = c.th[0];
                z[4] = c.th[1];
                z[5] = c.th[2];
            }
        }
        xa = xb;
        fa = fb;
    }
    return found;
}

/* ---- driver ------------------------------------------------------------ */

static vf_status precheck(vf_steady_workspace *ws, const vf_params *p, vf_steady *out)
{
    fill_nan(out, p->omega_rad_s);
    vf_status rc = vf_params_validate(p, VF_PARAM_ALL, NULL, NULL, 0);
    if (rc == VF_OK && !(p->mu_static_forward > 0.0) && !(p->mu_static_backward > 0.0))
        rc = VF_ERR_INVALID_INPUT; /* no friction: no stick, no cycle (22)-(27) */
    /* undamped and driven at its natural frequency: no periodic particular
     * solution of (15), (19) */
    if (rc == VF_OK && p->b_n_s_per_m == 0.0 &&
        fabs(p->k_n_per_m - p->M_kg * p->omega_rad_s * p->omega_rad_s) <= 1e-12 * p->k_n_per_m)
        rc = VF_ERR_RESONANCE;
    if (rc == VF_OK && !(p->omega_rad_s > vf_steady_onset_rad_s(ws, p)))
        rc = VF_ERR_BELOW_ONSET;
    return out->status = rc;
}

/* A rejected root is kept only if no attempt did better; "better" is the
 * order of the checks: a converged root that fails a physical check says
 * more than one that did not converge. */
static int rank(vf_status s)
{
    return s == VF_OK ? 3 : (s == VF_ERR_NOT_CONVERGED ? 0 : (s == VF_ERR_PHASE_ORDER ? 1 : 2));
}

/* keep `trial` in *out if it is the first attempt or a better one */
static void consider(vf_steady *out, const vf_steady *trial, int *have)
{
    if (!*have || rank(trial->status) > rank(out->status))
        *out = *trial;
    *have = 1;
}

static vf_status cold(vf_steady_workspace *ws, const vf_params *p,
                      const vf_steady_options *o, vf_steady *out, int have)
{
    double z[6];
    vf_steady trial;
    if ((o->guesses & VF_GUESS_SOFT) && guess_soft_spring(ws, p, z)) {
        solve_from_z(ws, p, o, z, &trial);
        consider(out, &trial, &have);
        if (out->status == VF_OK)
            return VF_OK;
    }
    double zs[3][6];
    const int nz = (o->guesses & VF_GUESS_SHOOT) ? guess_shooting(p, zs, 3) : 0;
    for (int i = 0; i < nz; ++i) {
        solve_from_z(ws, p, o, zs[i], &trial);
        consider(out, &trial, &have);
        if (out->status == VF_OK)
            return VF_OK;
    }
    if (!have) {
        fill_nan(out, p->omega_rad_s);
        out->status = VF_ERR_NOT_CONVERGED;
    }
    /* No certified cycle. If even the lightest contact (x1 -> 0+) ends the
     * cycle with x3 < x1, the platform retreats from the wall however it
     * starts, and no attached cycle exists: that is a physical answer, not
     * a solver failure (the shooting scan above found no root either), and
     * it outranks whatever check a spurious root of (22)-(27) failed. */
    if ((o->guesses & VF_GUESS_SHOOT) && out->status != VF_OK && nz == 0 && shoot_retreats(p))
        out->status = VF_ERR_DETACHES;
    return out->status;
}

vf_status vf_steady_solve(vf_steady_workspace *ws, const vf_params *p,
                          const vf_steady_options *o, vf_steady *out)
{
    if (precheck(ws, p, out) != VF_OK)
        return out->status;
    return cold(ws, p, o, out, 0);
}

vf_status vf_steady_solve_from(vf_steady_workspace *ws, const vf_params *p,
                               const vf_steady_options *o, const vf_steady *g,
                               vf_steady *out)
{
    if (precheck(ws, p, out) != VF_OK)
        return out->status;
    const double L = vf_steady_length_scale(p);
    double z[6] = {g->x1_m / L, g->x2_m / L, g->x3_m / L,
                   g->theta1_rad, g->theta2_rad, g->theta3_rad};
    int have = 0;
    if ((o->guesses & VF_GUESS_WARM) && isfinite(z[0]) && isfinite(z[3]) &&
        isfinite(z[4]) && isfinite(z[5])) {
        solve_from_z(ws, p, o, z, out);
        have = 1;
        if (out->status == VF_OK)
            return VF_OK;
    }
    return cold(ws, p, o, out, have);
}
