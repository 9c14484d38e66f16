/* steady.c - steady state against a wall (steady.h; docs/model.md sections 5-6):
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
 *     displacements in units of W/(M omega^2)), so the workspace keeps
 *     f0, the angles and the forward slip on a fixed grid of rho for the
 *     last friction law, each node solved the first time a guess needs it,
 *     and a cold guess is the node nearest its rho (spacing 0.0025; linear
 *     interpolation saved 2 % of a sweep's instructions but needs two
 *     nodes). A node is a pure function of (mu, rho): the guess, and so
 *     every result, does not depend on what the workspace was asked
 *     before (a sweep's threads and a resumed run agree to the bit). A
 *     sweep fills the grid once. A direction-dependent law is first
 *     started from the table of the nearest single coefficient on a 0.05
 *     grid (canonical_mu), which Ceres takes to the point's own cycle in
 *     about 93 % of a Monte Carlo whose law changes at every call; only
 *     the rest pay a node solve of their own law (about 0.16 M
 *     instructions).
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
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../solvers/lsq.h"
#include "cycle.h"
#include "internal.h"
#include "root1d.h"
#include "steady_eqs.h"
#include "subharmonic.h"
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

/* the soft-spring guess against rho = A/W for one friction law (see the
 * top): node i at rho = i / (SOFT_N - 1); state 0 not solved yet, 1 solved,
 * 2 no soft-spring cycle there (below the onset, or at lift-off). The
 * workspace keeps the table of the last law it was asked and those of
 * SOFT_CANON canonical laws (canonical_mu), in the slot of their grid
 * index, so that a point whose own law comes next does not take the
 * canonical tables' place. */
#define SOFT_N 401
#define SOFT_CANON 8
typedef struct {
    int have_mu;
    double mu[4]; /* the law the nodes are for */
    unsigned char state[SOFT_N];
    double f0[SOFT_N], th[SOFT_N][3], yf[SOFT_N];
} soft_table;

struct vf_steady_workspace {
    vf_tiny6 *tiny;
    vf_tinyn *tinyn; /* the periodic orbits of other shapes (cycle.c) */
    vf_tinyn *tiny_kc; /* the k_c boundary system (inverse.c) */
    double onset_key[4]; /* the friction law of the cached onset */
    double onset_ratio;  /* its drive ratio A / W (vf_steady_onset_rad_s) */
    double queried_key[4]; /* the law of the last bounded onset query */
    int have_queried;
    soft_table soft_own;                /* the last law asked */
    soft_table soft_canon[SOFT_CANON];  /* canonical laws, slot = grid index mod SOFT_CANON */
};

vf_steady_workspace *vf_steady_workspace_new(void)
{
    vf_steady_workspace *ws = calloc(1, sizeof *ws);
    if (!ws)
        return NULL;
    ws->tiny = vf_tiny6_new();
    ws->tinyn = vf_tinyn_new();
    ws->tiny_kc = vf_tinyn_new();
    if (!ws->tiny || !ws->tinyn || !ws->tiny_kc) {
        vf_tiny6_free(ws->tiny);
        vf_tinyn_free(ws->tinyn);
        vf_tinyn_free(ws->tiny_kc);
        free(ws);
        return NULL;
    }
    ws->onset_ratio = NAN;
    return ws;
}

void vf_steady_workspace_free(vf_steady_workspace *ws)
{
    if (!ws)
        return;
    vf_tiny6_free(ws->tiny);
    vf_tinyn_free(ws->tinyn);
    vf_tinyn_free(ws->tiny_kc);
    free(ws);
}

vf_tinyn *vf_steady_workspace_kc_solver(vf_steady_workspace *ws)
{
    return ws->tiny_kc;
}

/* The onset depends on the platform only through the drive ratio
 * rho = A / W at which it happens, and that is a function of the friction
 * law alone (docs/model.md section 2: in x M omega^2 / W the free
 * platform's equation has rho and the coefficients as its only
 * parameters). So the ratio is computed once per friction law, on one
 * canonical platform (a pure function of the law, whatever was asked
 * before), and scaled: omega_onset = sqrt(rho_onset W / (2 m r)). */
static void friction_key(const vf_params *p, double key[4])
{
    key[0] = p->mu_static_forward;
    key[1] = p->mu_kinetic_forward;
    key[2] = p->mu_static_backward;
    key[3] = p->mu_kinetic_backward;
}

/* the canonical platform of a friction law: the defaults with its
 * coefficients */
static void onset_platform(const double key[4], vf_params *c)
{
    vf_params_default(c);
    c->mu_static_forward = key[0];
    c->mu_kinetic_forward = key[1];
    c->mu_static_backward = key[2];
    c->mu_kinetic_backward = key[3];
}

static void onset_store(vf_steady_workspace *ws, const double key[4], vf_status s,
                        const vf_onset *on)
{
    ws->onset_ratio = (s == VF_OK) ? on->drive_ratio_onset : INFINITY;
    memcpy(ws->onset_key, key, 4 * sizeof key[0]);
}

double vf_steady_onset_rad_s(vf_steady_workspace *ws, const vf_params *p)
{
    double key[4];
    friction_key(p, key);
    if (memcmp(key, ws->onset_key, sizeof key) != 0 || isnan(ws->onset_ratio)) {
        vf_params c;
        onset_platform(key, &c);
        vf_onset on;
        onset_store(ws, key, vf_onset_compute(&c, 0.0, &on), &on);
    }
    if (!isfinite(ws->onset_ratio))
        return INFINITY;
    return sqrt(ws->onset_ratio * vf_weight_n(p) / (2.0 * p->m_kg * p->r_m));
}

/* is the onset of p's friction law cached? */
static int onset_cached(const vf_steady_workspace *ws, const vf_params *p)
{
    double key[4];
    friction_key(p, key);
    return !isnan(ws->onset_ratio) && memcmp(key, ws->onset_key, sizeof key) == 0;
}

/* p's speed at or below its onset: the verdict of !(omega >
 * vf_steady_onset_rad_s). For a law seen for the first time, only as much
 * of the onset's search as the verdict needs (vf_onset_above, at the
 * canonical platform's speed of the same drive ratio), cached if it found
 * the onset itself; a law asked twice in a row (a sweep) gets its onset
 * computed and cached, so that precheck rejects its points below the
 * onset before solving. Both give the same verdict (test_onset), so what
 * the workspace was asked before changes the cost, never the answer. */
static int at_or_below_onset(vf_steady_workspace *ws, const vf_params *p)
{
    double key[4];
    friction_key(p, key);
    const int again = ws->have_queried && memcmp(key, ws->queried_key, sizeof key) == 0;
    if (!onset_cached(ws, p) && !again) {
        memcpy(ws->queried_key, key, sizeof key);
        ws->have_queried = 1;
        vf_params c;
        onset_platform(key, &c);
        const double rho = vf_drive_amplitude_n(p) / vf_weight_n(p);
        const double wq = sqrt(rho * vf_weight_n(&c) / (2.0 * c.m_kg * c.r_m));
        vf_onset on;
        int above;
        const vf_status s = vf_onset_above(&c, 0.0, wq, &above, &on);
        if (s == VF_OK && isnan(on.omega_onset_rad_s))
            return !above; /* decided by a bound: nothing to cache */
        onset_store(ws, key, s, &on);
    }
    return !(p->omega_rad_s > vf_steady_onset_rad_s(ws, p));
}

const char *vf_stability_str(vf_stability s)
{
    return s == VF_STABLE ? "stable" : (s == VF_UNSTABLE ? "unstable" : "unknown");
}

/* ---- certification -------------------------------------------------- */

vf_status vf_steady_certify(const vf_params *p, const vf_steady_options *o,
                            const double xs[3], const double ths[3], vf_steady *out)
{
    vf_steady_clear(out, p->omega_rad_s);
    vf_status rc = vf_params_validate(p, VF_PARAM_ALL, NULL);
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
    /* the cycle: forward slip, reverse slip, stick */
    const vf_cycle paper = {3, {1, -1, 0}, {th1, th2, th3}, {x1, x2, x3}};
    out->nphases = 3;
    for (int i = 0; i < 3; ++i) {
        out->phase[i].mode = paper.mode[i];
        out->phase[i].theta_rad = paper.theta[i];
        out->phase[i].x_m = paper.x[i];
    }
    memcpy(out->cycle_shape, "stick-fwd-rev", sizeof "stick-fwd-rev");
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
    vf_phase_force_signal(p, &xf, &Ff);
    vf_phase_force_signal(p, &xr, &Fr);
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

    vf_cycle_layout lay;
    vf_cycle_layout_paper(&lay);
    if (!(out->residual_norm <= vf_cycle_residual_tol(p, &paper, &lay, o)))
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

/* the residual function, keeping the last Jacobian it computed: at the
 * end of a solve it is the Jacobian at the solution, which gives the
 * orbit's stability and error estimate for free */
typedef struct {
    const vf_params *p;
    double z[6], r[6], J[36];
    int have;
} paper_ctx;

static int residual_cb(void *user, const double *z, double *r, double *J)
{
    paper_ctx *c = user;
    const int ok = vf_steady_residuals6(c->p, z, r, J);
    if (ok && J) {
        memcpy(c->z, z, sizeof c->z);
        memcpy(c->r, r, sizeof c->r);
        memcpy(c->J, J, sizeof c->J);
        c->have = 1;
    }
    return ok;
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
    paper_ctx ctx;
    ctx.p = p;
    ctx.have = 0;
    vf_tiny6_solve(ws->tiny, residual_cb, &ctx, z, &lo, &sum);

    const double L = vf_steady_length_scale(p);
    const double xs[3] = {z[0] * L, z[1] * L, z[2] * L}, ths[3] = {z[3], z[4], z[5]};
    vf_steady_certify(p, o, xs, ths, out);
    out->iterations = sum.iterations;
    if (out->status == VF_OK) {
        if (!ctx.have || memcmp(ctx.z, z, sizeof ctx.z) != 0) {
            memcpy(ctx.z, z, sizeof ctx.z);
            ctx.have = vf_steady_residuals6(p, z, ctx.r, ctx.J);
        }
        vf_cycle c;
        if (ctx.have && vf_cycle_from_steady(out, &c)) {
            vf_cycle_layout l;
            vf_cycle_layout_paper(&l);
            double fl[6];
            vf_cycle_residual_floor(p, &c, &l, fl);
            vf_cycle_stability(&l, ctx.J, ctx.r, fl, ctx.z, 0, out);
        }
    }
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
    if (vf_signal_first_crossing(&v, s, 4.0 * VF_TWO_PI, &u) != VF_SIGNAL_CROSSING)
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

/* table t, emptied for the law mu unless it holds it */
static soft_table *soft_table_for(soft_table *t, const double mu[4])
{
    if (!t->have_mu || memcmp(t->mu, mu, sizeof t->mu) != 0) {
        memcpy(t->mu, mu, sizeof t->mu);
        memset(t->state, 0, sizeof t->state);
        t->have_mu = 1;
    }
    return t;
}

/* node i of table t, solved if it was not: 1 if it has a cycle */
static int soft_node(soft_table *t, int i)
{
    if (t->state[i] == 0) {
        soft_ctx c;
        const double rho = (double)i / (SOFT_N - 1.0);
        const int ok = i > 0 && i < SOFT_N - 1 && soft_solve(rho, t->mu, &c);
        t->state[i] = ok ? 1 : 2;
        if (ok) {
            t->f0[i] = c.f0;
            t->th[i][0] = c.th1;
            t->th[i][1] = c.th2;
            t->th[i][2] = c.th3;
            t->yf[i] = c.yf;
        }
    }
    return t->state[i] == 1;
}

/* The law whose soft-spring table starts a point of a direction-dependent
 * law first: the single coefficient nearest the mean of its four, on a
 * grid of 0.05 (*slot: its grid index). One table serves every law near
 * it, so a Monte Carlo whose law changes at every call does not solve a
 * node of its own per point (13 us of the 21 us of a certified point),
 * and the guess is still a pure function of the point. Ceres converges
 * from it to the point's own cycle; where it does not, the point's own
 * table comes next. 0 for a single-coefficient law (its own table is the
 * canonical one) or a mean below 0.025. */
static int canonical_mu(const double mu[4], double mc[4], unsigned *slot)
{
    if (mu[1] == mu[0] && mu[2] == mu[0] && mu[3] == mu[0])
        return 0;
    const double step = 0.05;
    const double n = round(0.25 * (mu[0] + mu[1] + mu[2] + mu[3]) / step);
    if (!(n >= 1.0 && n < 1e6))
        return 0;
    mc[0] = mc[1] = mc[2] = mc[3] = step * n;
    *slot = (unsigned)n % SOFT_CANON;
    return 1;
}

/* the soft-spring guess of p from table t's law mu: p's own (own = 1),
 * which also solves a rho next to the onset or lift-off directly, or a
 * canonical law's */
static int guess_soft_spring(soft_table *t, const vf_params *p, const double mu[4], int own,
                             double z[6])
{
    const double A = vf_drive_amplitude_n(p), W = vf_weight_n(p), rho = A / W;
    const int i = (int)lround(rho * (SOFT_N - 1.0));
    double f0, th[3], yf;
    if (i >= 0 && i < SOFT_N && soft_node(soft_table_for(t, mu), i)) {
        f0 = t->f0[i];
        yf = t->yf[i];
        for (int j = 0; j < 3; ++j)
            th[j] = t->th[i][j];
    } else {
        /* next to the onset or lift-off: this rho's own soft cycle */
        soft_ctx c;
        if (!own || !soft_solve(rho, mu, &c))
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
    int undecided;    /* a shot's search could not decide (signal.h): stop shooting */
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
    vf_signal_result r = vf_signal_first_crossing(&v, 1.0, 4.0 * VF_TWO_PI / w, &tau);
    c->undecided |= r < 0;
    if (r != VF_SIGNAL_CROSSING)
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
    r = vf_signal_first_crossing(&v, -1.0, 4.0 * VF_TWO_PI / w, &tau);
    c->undecided |= r < 0;
    if (r != VF_SIGNAL_CROSSING)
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
    c->undecided = 0;
    return (c->R - mu * c->W) / p->k_n_per_m;
}

/* x3 - x1 < 0 at x1 = 0+: the exact one-cycle map with the lightest
 * contact ends with less deformation than it started with. */
static int shoot_retreats(const vf_params *p);
int vf_steady_lightest_contact_retreats(const vf_params *p)
{
    return shoot_retreats(p);
}

static int shoot_retreats(const vf_params *p)
{
    shoot_ctx c;
    const double xmax = shoot_init(&c, p);
    const double f = shoot(1e-9 * xmax, &c);
    return !isnan(f) && f < 0.0;
}

/* A root of the shooting map: the start of (22)-(27) and, where the
 * platform stuck at theta2 before slipping back, the four-phase cycle it
 * really is (forward, stick, reverse, stick). */
typedef struct {
    double z[6];
    vf_cycle cyc;
    int paper; /* no stick at theta2: the paper's shape */
} shoot_root;

/* Roots of x3(x1) - x1, scanned from small x1 up. The map jumps where the
 * cycle changes branch (at theta2 the platform sticks instead of slipping
 * back), so a sign change is a root only if the map is small there. */
static int guess_shooting(const vf_params *p, shoot_root *roots, int max)
{
    shoot_ctx c;
    const double xmax = shoot_init(&c, p);
    if (!(xmax > 0.0))
        return 0;
    const double L = vf_steady_length_scale(p);
    const int n = 32;
    int found = 0;
    double xa = 1e-9 * xmax, fa = shoot(xa, &c);
    for (int i = 1; i <= n && found < max && !c.undecided; ++i) {
        const double xb = (i == n) ? xmax * (1.0 - 1e-9) : xmax * i / n;
        const double fb = shoot(xb, &c);
        if (!isnan(fa) && !isnan(fb) && (fa > 0.0) != (fb > 0.0)) {
            double x1;
            if (vf_brent(shoot, &c, xa, xb, fa, fb, 1e-13, 0.0, 200, &x1) == 0 &&
                fabs(shoot(x1, &c)) <= 1e-9 * xmax) {
                shoot_root *rt = &roots[found++];
                double *z = rt->z;
                z[0] = x1 / L;
                z[1] = c.x2 / L;
                z[2] = c.x3 / L;
                z[3] = c.th[0];
                z[4] = c.th[1];
                z[5] = c.th[2];
                rt->paper = !c.stuck_at_th2;
                const vf_cycle four = {4, {1, 0, -1, 0},
                                       {c.th[0], c.th[1], c.th2_rev, c.th[2]},
                                       {x1, c.x2, c.x2, c.x3}};
                rt->cyc = four;
            }
        }
        xa = xb;
        fa = fb;
    }
    return found;
}

/* ---- driver ------------------------------------------------------------ */

/* The checks before any solve. The onset is left *pending when it is not
 * cached and nothing else needs it yet: a certified push exists only above
 * the onset (docs/model.md section 5), so a point that certifies from a
 * soft-spring guess needs no onset, and one that does not is checked then
 * (cold), with only as much of the onset's search as the verdict needs. A
 * sweep, whose friction law stays, always has it cached and rejects points
 * below the onset before solving; a Monte Carlo over mu does not pay for
 * it at the points that certify. */
static vf_status precheck(vf_steady_workspace *ws, const vf_params *p, vf_steady *out,
                          int *pending)
{
    *pending = 0;
    vf_steady_clear(out, p->omega_rad_s);
    vf_status rc = vf_params_validate(p, VF_PARAM_ALL, NULL);
    if (rc == VF_OK)
        rc = vf_params_check_friction(p, NULL); /* no stick, no cycle (22)-(27) */
    /* undamped and driven at its natural frequency: no periodic particular
     * solution of (15), (19) */
    if (rc == VF_OK && p->b_n_s_per_m == 0.0 &&
        fabs(p->k_n_per_m - p->M_kg * p->omega_rad_s * p->omega_rad_s) <= 1e-12 * p->k_n_per_m)
        rc = VF_ERR_RESONANCE;
    /* The spring force at which the drive can just break forward, F_f, and
     * above which it breaks backward somewhere in the cycle, F_b. If
     * F_f <= F_b, no deformation the forward ratchet reaches lets the
     * platform slip back: every slip is forward and adds to x until the
     * force reaches F_f, and the platform then stays stuck. (With a single
     * coefficient F_f > F_b above omega_c_min, so the paper's model never
     * gets here.) */
    if (rc == VF_OK) {
        const double A = vf_drive_amplitude_n(p), W = vf_weight_n(p);
        const double mub = p->mu_static_backward;
        const double Ff = vf_static_push_force_n(p);
        const double Fb = mub * W - A * sqrt(1.0 + mub * mub);
        const int static_push = Ff > 0.0 && Ff <= Fb;
        /* below the onset comes first */
        if (!static_push && !onset_cached(ws, p))
            *pending = 1;
        else if (!(p->omega_rad_s > vf_steady_onset_rad_s(ws, p)))
            rc = VF_ERR_BELOW_ONSET;
        if (rc == VF_OK && static_push)
            rc = VF_ERR_STATIC_PUSH;
    }
    return out->status = rc;
}

double vf_static_push_force_n(const vf_params *p)
{
    const double mu = p->mu_static_forward;
    return vf_drive_amplitude_n(p) * sqrt(1.0 + mu * mu) - mu * vf_weight_n(p);
}

double vf_static_push_omega_rad_s(const vf_params *p, double force_n)
{
    /* A sqrt(1 + mu^2) - mu W = F with A = 2 m r omega^2 */
    const double mu = p->mu_static_forward;
    const double A = (force_n + mu * vf_weight_n(p)) / sqrt(1.0 + mu * mu);
    return sqrt(A / (2.0 * p->m_kg * p->r_m));
}

/* after a solve whose onset check is still pending: a point at or below
 * the onset that did not certify is below_onset, as precheck would have
 * said */
static vf_status onset_verdict(vf_steady_workspace *ws, const vf_params *p, vf_steady *out,
                               int pending)
{
    if (pending && out->status != VF_OK && at_or_below_onset(ws, p)) {
        vf_steady_clear(out, p->omega_rad_s);
        out->status = VF_ERR_BELOW_ONSET;
    }
    return out->status;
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

/* A cycle of any shape from the simulator: from rest at each start
 * (theta, x), simulate a few cycles, solve the sequence of the last one
 * with Ceres and certify. Where that does not certify (the motion has not
 * settled, or the last cycle had no switch at all, as in a slow
 * spring-mass oscillation under low friction), go on from where it
 * stopped for ten and then a hundred times as long. Returns 1 with a
 * certified *out; 0 otherwise, *lost set if the simulated tip lost
 * contact and no run ended in an attached cycle. */
typedef struct {
    double th, x;
    int dead, lost;
    int attached; /* its last run ended in an attached cycle that did not certify */
} sim_start;

static int discover(vf_steady_workspace *ws, const vf_params *p, const vf_steady_options *o,
                    sim_start *st, int ns, vf_steady *out, int *have, int *lost,
                    vf_section_watch *watch, int *watched)
{
    long cycles = 24;
    *watched = 0;
    for (int stage = 0; stage < 3; ++stage, cycles *= 10) {
        for (int i = 0; i < ns; ++i) {
            if (st[i].dead)
                continue;
            vf_cycle c;
            /* the longest run of the first live start logs its last cycles'
             * sections, for a push of several cycles (subharmonic.c) */
            vf_section_watch *w = stage == 2 && !*watched ? watch : NULL;
            const int r = vf_cycle_discover(p, st[i].th, st[i].x, cycles, &c, &st[i].lost, w);
            if (w && r >= 0 && !st[i].lost)
                *watched = 1;
            st[i].attached = 0;
            if (r < 0 || st[i].lost) {
                st[i].dead = 1;
                continue;
            }
            if (r == 0)
                continue; /* no cycle yet: a longer run from the same start */
            st[i].attached = 1;
            const vf_cycle start = c;
            vf_steady trial;
            if (vf_cycle_solve(ws->tinyn, p, o, &c, &trial) == VF_OK) {
                *out = trial;
                *have = 1;
                return 1;
            }
            consider(out, &trial, have);
            /* the next stage goes on from the last boundary seen (v = 0) */
            st[i].th = start.theta[0];
            st[i].x = start.x[0];
        }
    }
    /* where the runs ended: lost from some start, and none ended in an
     * attached cycle (a transient may pass through one) */
    int attached = 0;
    *lost = 0;
    for (int i = 0; i < ns; ++i) {
        *lost |= st[i].lost;
        attached |= st[i].attached;
    }
    *lost &= !attached;
    return 0;
}

/* a start for the simulator if the state is in contact */
static int add_start(sim_start *st, int n, double th, double x)
{
    if (!(x > 0.0) || !isfinite(x) || !isfinite(th))
        return n;
    st[n].th = th;
    st[n].x = x;
    st[n].dead = st[n].lost = st[n].attached = 0;
    return n + 1;
}

/* The paper's shape from the soft-spring guesses (the canonical law's,
 * then the point's own) and the shooting, then every other shape: the
 * four-phase cycles the shooting met, then the simulator from the warm
 * guess `g` (if any) and from the best rejected root. A pending onset
 * check (*pending, see precheck) is settled once the soft-spring guesses
 * have failed: below the onset the rest cannot give an answer that a
 * sweep, which knows the onset beforehand, would give, so it is not
 * tried. */
static vf_status cold(vf_steady_workspace *ws, const vf_params *p,
                      const vf_steady_options *o, const vf_steady *g, vf_steady *out,
                      int have, int *pending)
{
    double z[6], mu[4], mc[4];
    unsigned slot;
    vf_steady trial;
    friction_key(p, mu);
    if ((o->guesses & VF_GUESS_SOFT) && canonical_mu(mu, mc, &slot) &&
        guess_soft_spring(&ws->soft_canon[slot], p, mc, 0, z)) {
        solve_from_z(ws, p, o, z, &trial);
        consider(out, &trial, &have);
        if (out->status == VF_OK)
            return VF_OK;
    }
    const int have_soft = (o->guesses & VF_GUESS_SOFT) && guess_soft_spring(&ws->soft_own, p, mu, 1, z);
    if (have_soft) {
        solve_from_z(ws, p, o, z, &trial);
        consider(out, &trial, &have);
        if (out->status == VF_OK)
            return VF_OK;
    }
    if (pending && *pending) {
        *pending = 0;
        if (at_or_below_onset(ws, p)) {
            vf_steady_clear(out, p->omega_rad_s);
            return out->status = VF_ERR_BELOW_ONSET;
        }
    }
    shoot_root roots[3];
    const int nz = (o->guesses & VF_GUESS_SHOOT) ? guess_shooting(p, roots, 3) : 0;
    for (int i = 0; i < nz; ++i) {
        /* every root, also one that stuck at theta2: the paper's system from
         * it says which check fails, and its four-phase cycle comes later */
        solve_from_z(ws, p, o, roots[i].z, &trial);
        consider(out, &trial, &have);
        if (out->status == VF_OK)
            return VF_OK;
    }
    if (!have) {
        vf_steady_clear(out, p->omega_rad_s);
        out->status = VF_ERR_NOT_CONVERGED;
    }
    /* No certified cycle. If even the lightest contact (x1 -> 0+) ends the
     * cycle with x3 < x1, the platform retreats from the wall however it
     * starts, and no attached cycle exists: that is a physical answer, not
     * a solver failure (the shooting scan above found no root either), and
     * it outranks whatever check a spurious root of (22)-(27) failed. */
    if ((o->guesses & VF_GUESS_SHOOT) && nz == 0 && shoot_retreats(p)) {
        out->status = VF_ERR_DETACHES;
        return out->status;
    }
    /* other shapes */
    for (int i = 0; i < nz; ++i) {
        if (roots[i].paper)
            continue;
        vf_cycle c = roots[i].cyc;
        if (vf_cycle_solve(ws->tinyn, p, o, &c, &trial) == VF_OK) {
            *out = trial;
            return VF_OK;
        }
        consider(out, &trial, &have);
    }
    /* A converged root of the paper's shape whose contact is lost is the
     * physical answer where the cycle has that shape: the push lets go.
     * Every other rejection says the shape is wrong: look for another. */
    if (out->status == VF_ERR_DETACHES)
        return out->status;
    if (o->guesses & VF_GUESS_DISCOVER) {
        /* from the neighbour, the soft-spring guess, the best rejected root
         * and a static preload of half the drive, in that order */
        sim_start st[4];
        int ns = 0, lost = 0;
        const double L = vf_steady_length_scale(p);
        if (g && g->nphases >= 2)
            ns = add_start(st, ns, g->phase[0].theta_rad, g->phase[0].x_m);
        if (have_soft)
            ns = add_start(st, ns, z[3], z[0] * L);
        ns = add_start(st, ns, out->theta1_rad, out->x1_m);
        ns = add_start(st, ns, 0.5 * VF_PI, 0.5 * vf_drive_amplitude_n(p) / p->k_n_per_m);
        vf_section_watch watch;
        int watched;
        if (discover(ws, p, o, st, ns, out, &have, &lost, &watch, &watched))
            return VF_OK;
        /* the simulated push lets go, and no run ended attached */
        if (lost && out->status != VF_OK)
            out->status = VF_ERR_DETACHES;
        /* no contact lost, but no one-cycle push certified: the longest
         * run may have settled into a push of several cycles */
        if (!lost && watched && out->status != VF_OK && out->status != VF_ERR_DETACHES)
            vf_subharmonic_classify(p, &watch, out);
    }
    return out->status;
}

vf_status vf_steady_solve(vf_steady_workspace *ws, const vf_params *p,
                          const vf_steady_options *o, vf_steady *out)
{
    int pending;
    if (precheck(ws, p, out, &pending) != VF_OK)
        return out->status;
    cold(ws, p, o, NULL, out, 0, &pending);
    return onset_verdict(ws, p, out, pending);
}

static vf_status solve_from(vf_steady_workspace *ws, const vf_params *p,
                            const vf_steady_options *o, const vf_steady *g, vf_steady *out,
                            int *pending);

vf_status vf_steady_solve_from(vf_steady_workspace *ws, const vf_params *p,
                               const vf_steady_options *o, const vf_steady *g,
                               vf_steady *out)
{
    int pending;
    if (precheck(ws, p, out, &pending) != VF_OK)
        return out->status;
    solve_from(ws, p, o, g, out, &pending);
    return onset_verdict(ws, p, out, pending);
}

vf_status vf_steady_solve_branch(vf_steady_workspace *ws, const vf_params *p,
                                 const vf_steady_options *o, const vf_steady *g,
                                 vf_steady *out)
{
    int pending;
    if (precheck(ws, p, out, &pending) != VF_OK)
        return out->status;
    vf_steady_options warm = *o;
    warm.guesses = VF_GUESS_WARM;
    return solve_from(ws, p, &warm, g, out, NULL);
}

/* the warm start g, then the cold guesses; *pending (NULL: no onset
 * verdict wanted) as in cold */
static vf_status solve_from(vf_steady_workspace *ws, const vf_params *p,
                            const vf_steady_options *o, const vf_steady *g, vf_steady *out,
                            int *pending)
{
    int have = 0;
    if (o->guesses & VF_GUESS_WARM) {
        vf_cycle c;
        const int paper = g->nphases == 3 && strcmp(g->cycle_shape, "stick-fwd-rev") == 0;
        if (!paper && vf_cycle_from_steady(g, &c)) {
            /* the neighbour's shape, with its sequence fixed */
            vf_cycle_solve(ws->tinyn, p, o, &c, out);
            have = 1;
            if (out->status == VF_OK)
                return VF_OK;
        } else {
            const double L = vf_steady_length_scale(p);
            double z[6] = {g->x1_m / L, g->x2_m / L, g->x3_m / L,
                           g->theta1_rad, g->theta2_rad, g->theta3_rad};
            if (isfinite(z[0]) && isfinite(z[3]) && isfinite(z[4]) && isfinite(z[5])) {
                solve_from_z(ws, p, o, z, out);
                have = 1;
                if (out->status == VF_OK)
                    return VF_OK;
            }
        }
    }
    return cold(ws, p, o, g, out, have, pending);
}
