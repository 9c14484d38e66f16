/* planar_sim.c - the event-driven simulator of the planar platform
 * (planar.h; docs/model.md sections 13.4-13.7): the body stuck, slipping
 * on all three points, or turning about one point at rest; every switch
 * located by root finding.
 *
 *  - Stuck: the body holds while the wrench friction must supply lies in
 *    the static limit of the three points, gauge gamma <= R_s (section
 *    12.4). Turning about a pivot: while rho keeps its sign and the force
 *    the pivot needs stays in its static set (section 13.6). These event
 *    functions are sampled (at most 1/32 of the shorter motor period apart,
 *    closer where their slope says they are falling to 0; a sample pair
 *    whose cubic Hermite interpolant dips below 0 is split) and their first
 *    sign change refined by Brent's method.
 *  - Leaving rest (section 13.4): maximum dissipation, a point at rest
 *    keeping its static set: a pivot if one holds, else all three points
 *    slide with the acceleration of maximum dissipation. A point of a
 *    moving body that comes to rest pivots if its static set holds, else
 *    slides on in the direction of maximum dissipation.
 *  - Slipping on all three points: the six states (v_x, v_y, rho, X, Y,
 *    yaw) are integrated by SUNDIALS CVODE (BDF, dense Newton with the
 *    exact Jacobian: the friction's relaxation across the sliding
 *    direction is fast at low speed, so the slip is stiff near a stop).
 *    The body coming to rest, and a point coming to rest, are located by
 *    CVODE's root finding on speed - v_stop (v_stop = 1e-8 of the
 *    velocity scale); the last stretch to rest, where the speed falls
 *    linearly, is the first-order Taylor step from there (its error is of
 *    the order v_stop^2 / acceleration, ~1e-20 m) (section 13.5). A slip
 *    starts from rest along the slow manifold (section 13.5).
 *    A straight slip (motors at equal speeds in opposite senses and
 *    mirrored, theta_D = -theta_E, the body moving along its x axis
 *    without turning) stays straight: the drive has no sideways force or
 *    moment, B and C carry equal loads, and every point slides along x.
 *    Its equation is then the 1-D free platform's, M dv/dt = F_x(t) +
 *    (c_k - R_k sgn v) S(t), solved in closed form (signal.h) with its stop
 *    located by the signal's root finder (section 13.5).
 *  - Cycle boundaries of motor E end a step, so per-cycle bookkeeping is
 *    exact; trace samples come from the dense output or the closed form.
 */
#include "vibroforce/signal.h"
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "internal.h"
#include "planar_limit.h"
#include "planar_model.h"
#include "planar_pivot.h"
#include "root1d.h"
#include "vibroforce/planar.h"

#ifdef PL_DEBUG
#include <stdio.h>
#define DBG(...) fprintf(stderr, __VA_ARGS__)
#else
#define DBG(...) ((void)0)
#endif

void vf_planar_options_default(vf_planar_options *o)
{
    o->rtol = 1e-12;
    o->max_cycles = 2000;
    o->max_period_cycles = 400;
    o->samples_per_cycle = 32;
    o->max_steps_per_cycle = 200000;
    o->closed_form_straight = 1;
}

const char *vf_planar_event_str(vf_planar_event e)
{
    switch (e) {
    case VF_PEV_SAMPLE: return "sample";
    case VF_PEV_START: return "start";
    case VF_PEV_BREAK: return "break";
    case VF_PEV_STOP: return "stop";
    case VF_PEV_PIVOT: return "pivot";
    case VF_PEV_PIVOT_SLIP: return "pivot_slip";
    case VF_PEV_SEGMENT: return "leg";
    }
    return "?";
}

enum { MODE_STICK = 0, MODE_SLIDE = 1, MODE_PIVOT = 2 };
enum { SLIP_END = 0, SLIP_STOP, SLIP_POINT };

#define GRAZE 1e-8      /* after a grazing breakaway, search on from this far on (cycles) */
#define PROBE 1e-6      /* a breakaway is decided this far after it (cycles) */
#define STOP_REL 1e-8   /* a speed below this fraction of the velocity scale is a stop */
#define SLOW_REL 1e-4   /* a point this slow (of v_scale) at a speed minimum, or where CVODE
                           gives up, has come to rest (100 v_stop ran into restarts without end) */
#define POINT_REL 1e-6  /* a point at rest while the body moves faster than this (of v_scale) pivots */

typedef struct sim {
    pl_model m;
    const vf_planar_options *o;
    vf_planar_callback cb;
    void *user;
    double T, Tmin;       /* motor-E period, the shorter motor period */
    long cycle;
    double t_cycle;       /* time at the start of the cycle */
    double thd0, the0;    /* motor angles at the start of the cycle */
    double tau;           /* time since the start of the cycle */
    double X, Y, psi;
    double xi[3];
    int mode;
    pl_pivot pv;          /* MODE_PIVOT: the stretch about the pivot */
    double eta[3];        /* warm start of the gauge */
    int have_eta;
    long work;            /* steps and searches this cycle */
    long slips;           /* motions begun from rest */
    int next_sample;
    double atol[6], rtol[6];
    /* CVODE, made once per simulation and re-initialised at each slip */
    SUNContext sun;
    void *cv;
    N_Vector y, av;
    SUNMatrix J;
    SUNLinearSolver LS;
    double v_stop;        /* STOP_REL of the velocity scale */
} sim;

static void angles(const sim *s, double tau, double *thd, double *the)
{
    pl_angles(&s->m, s->thd0, s->the0, tau, thd, the);
}

static void drive(const sim *s, double tau, pl_drive *d)
{
    double thd, the;
    angles(s, tau, &thd, &the);
    pl_drive_at(&s->m, thd, the, d);
}

static double wrap(double a)
{
    a = fmod(a, VF_TWO_PI);
    return a < 0.0 ? a + VF_TWO_PI : a;
}

static double dotM(const sim *s, const double *a, const double *b)
{
    return s->m.M * (a[0] * b[0] + a[1] * b[1]) + s->m.Is * a[2] * b[2];
}

/* |xi| in the metric of M, as a speed */
static double speed(const sim *s, const double xi[3])
{
    return sqrt(dotM(s, xi, xi) / s->m.M);
}

static void point_velocity(const sim *s, const double *xi, int i, double u[2])
{
    u[0] = xi[0] - s->m.yh[i] * xi[2];
    u[1] = xi[1] + s->m.xh[i] * xi[2];
}

/* the state at tau in pivot mode */
static void pivot_state(const sim *s, double tau, double y[6])
{
    double rho;
    pl_pivot_at(&s->m, &s->pv, tau, &rho, NULL, &y[5], &y[3], &y[4]);
    const int i = s->pv.i;
    y[0] = rho * s->m.yh[i];
    y[1] = -rho * s->m.xh[i];
    y[2] = rho;
}

static int emit(sim *s, vf_planar_event ev, double tau, const double *y)
{
    if (!s->cb)
        return 0;
    vf_planar_row r;
    memset(&r, 0, sizeof r);
    double thd, the;
    angles(s, tau, &thd, &the);
    pl_drive d;
    pl_drive_at(&s->m, thd, the, &d);
    double yy[6] = {s->xi[0], s->xi[1], s->xi[2], s->X, s->Y, s->psi};
    if (y)
        memcpy(yy, y, sizeof yy);
    else if (s->mode == MODE_PIVOT)
        pivot_state(s, tau, yy);
    r.t_s = s->t_cycle + tau;
    r.theta_d_rad = wrap(thd);
    r.theta_e_rad = wrap(the);
    r.x_m = yy[3];
    r.y_m = yy[4];
    r.yaw_rad = yy[5];
    r.vx_m_s = yy[0];
    r.vy_m_s = yy[1];
    r.yaw_rate_rad_s = yy[2] / s->m.ell;
    memcpy(r.normal_n, d.N, sizeof d.N);
    r.slipping = s->mode != MODE_STICK;
    for (int i = 0; i < 3; ++i) {
        double u[2];
        point_velocity(s, yy, i, u);
        r.contact_slipping[i] = s->mode == MODE_SLIDE ||
                                (s->mode == MODE_PIVOT && i != s->pv.i && (u[0] != 0.0 || u[1] != 0.0));
    }
    r.pivot = s->mode == MODE_PIVOT ? s->pv.i : -1;
    r.event = ev;
    r.cycle = s->cycle;
    return s->cb(s->user, &r);
}

static void straight_state(const sim *s, const vf_signal *x, double tp, double y[6]);

/* uniform samples with tau < tau1: from CVODE's interpolant over its last
 * step (slipping), the straight slip's closed form x from s->tau on
 * (straight, else NULL), the pivot's closed form or the state (at rest) */
static vf_status samples(sim *s, double tau1, int from_cvode, const vf_signal *straight)
{
    const int n = s->o->samples_per_cycle;
    if (!s->cb || n <= 0)
        return VF_OK;
    while (s->next_sample < n) {
        const double ts = s->T * s->next_sample / n;
        if (!(ts < tau1))
            break;
        double y[6];
        const double *yp = NULL;
        if (from_cvode) {
            sunrealtype tcur = 0.0, hu = 0.0;
            CVodeGetCurrentTime(s->cv, &tcur);
            CVodeGetLastStep(s->cv, &hu);
            const double tq = fmax(ts, tcur - hu);
            N_Vector yv = N_VMake_Serial(6, y, s->sun);
            const int flag = yv ? CVodeGetDky(s->cv, fmin(tq, tcur), 0, yv) : -1;
            if (yv)
                N_VDestroy(yv);
            if (flag != CV_SUCCESS)
                return VF_ERR_NOT_CONVERGED;
            yp = y;
        } else if (straight) {
            straight_state(s, straight, ts - s->tau, y);
            yp = y;
        }
        if (emit(s, VF_PEV_SAMPLE, ts, yp))
            return VF_ERR_INTERRUPTED;
        s->next_sample++;
    }
    return VF_OK;
}

/* ---- the first sign change of event functions --------------------------- */

/* k event functions g_j(tau) with slopes; >= 0 while nothing happens */
typedef vf_status (*ev_fn)(sim *s, double tau, double *g, double *dg);

typedef struct {
    sim *s;
    ev_fn fn;
    int j;
    vf_status rc;
} ev_ctx;

static double ev_scalar(double tau, void *user)
{
    ev_ctx *c = user;
    double g[2], dg[2];
    const vf_status rc = c->fn(c->s, tau, g, dg);
    if (rc != VF_OK) {
        c->rc = rc;
        return NAN;
    }
    return g[c->j];
}

/* the smallest value of the cubic Hermite interpolant on [0, h] */
static double hermite_min(double f0, double d0, double f1, double d1, double h)
{
    /* p(s) = f0 + d0 s + c2 s^2 + c3 s^3 */
    const double c2 = (3.0 * (f1 - f0) / h - 2.0 * d0 - d1) / h;
    const double c3 = (d0 + d1 - 2.0 * (f1 - f0) / h) / (h * h);
    double best = fmin(f0, f1);
    double r[2];
    int nr = 0;
    if (fabs(c3) > 0.0) {
        const double A = 3.0 * c3, B = 2.0 * c2, C = d0, disc = B * B - 4.0 * A * C;
        if (disc >= 0.0) {
            const double sq = sqrt(disc);
            r[nr++] = (-B - sq) / (2.0 * A);
            r[nr++] = (-B + sq) / (2.0 * A);
        }
    } else if (fabs(c2) > 0.0) {
        r[nr++] = -d0 / (2.0 * c2);
    }
    for (int i = 0; i < nr; ++i)
        if (r[i] > 0.0 && r[i] < h) {
            const double x = r[i];
            const double v = f0 + x * (d0 + x * (c2 + x * c3));
            if (v < best)
                best = v;
        }
    return best;
}

/* The first tau in (a, b] where some g_j < 0, given g_j(a) >= 0: *which
 * its index (-1 if none), *root a point just past the crossing (g_j < 0
 * there), located to 1e-15 of a cycle. */
static vf_status first_crossing(sim *s, ev_fn fn, int k, double a, double b, int *which,
                                double *root)
{
    *which = -1;
    double ga[2], da[2];
    vf_status rc = fn(s, a, ga, da);
    if (rc != VF_OK)
        return rc;
    const double dmax = s->Tmin / 32.0, dmin = 1e-13 * s->T;
    int splits = 0;
    double dtry = -1.0;
    while (a < b) {
        if (++s->work > s->o->max_steps_per_cycle)
            return VF_ERR_BUDGET;
        double dstep = dmax;
        for (int j = 0; j < k; ++j)
            if (da[j] < 0.0 && 1.5 * ga[j] / -da[j] < dstep)
                dstep = 1.5 * ga[j] / -da[j];
        if (dtry > 0.0 && dtry < dstep)
            dstep = dtry;
        if (dstep < dmin)
            dstep = dmin;
        const double c = fmin(a + dstep, b);
        double gc[2], dc[2];
        rc = fn(s, c, gc, dc);
        if (rc != VF_OK)
            return rc;
        int first = -1;
        double rbest = INFINITY;
        for (int j = 0; j < k; ++j) {
            if (!(gc[j] < 0.0))
                continue;
            if (!(ga[j] > 0.0)) { /* 0 at a and falling: the crossing is a itself */
                first = j;
                rbest = a;
                break;
            }
            ev_ctx ctx = {s, fn, j, VF_OK};
            double r;
            const int br = vf_brent(ev_scalar, &ctx, a, c, ga[j], gc[j], 0.0, 1e-15 * s->T, 200, &r);
            if (ctx.rc != VF_OK)
                return ctx.rc;
            if (br != 0 && br != -2)
                return VF_ERR_NOT_CONVERGED;
            if (r < rbest) {
                rbest = r;
                first = j;
            }
        }
        if (first >= 0) {
            /* a point on the crossed side */
            ev_ctx ctx = {s, fn, first, VF_OK};
            double r = rbest, g = ev_scalar(r, &ctx);
            for (int t = 0; t < 60 && g >= 0.0 && r < c; ++t) {
                r = fmin(c, r + 1e-15 * s->T * (double)(1L << (t < 50 ? t : 50)));
                g = ev_scalar(r, &ctx);
            }
            if (ctx.rc != VF_OK)
                return ctx.rc;
            *which = first;
            *root = r;
            return VF_OK;
        }
        int dip = 0;
        for (int j = 0; j < k; ++j)
            dip = dip || hermite_min(ga[j], da[j], gc[j], dc[j], c - a) < 0.0;
        if (dip && splits < 30) {
            ++splits;
            dtry = 0.5 * (c - a);
            continue;
        }
        splits = 0;
        dtry = -1.0;
        a = c;
        memcpy(ga, gc, sizeof ga);
        memcpy(da, dc, sizeof da);
    }
    return VF_OK;
}

/* ---- stick --------------------------------------------------------------- */

/* R_s - gamma at tau and its slope (envelope theorem) */
static vf_status stick_margin(sim *s, double tau, double *g, double *dg)
{
    double thd, the;
    angles(s, tau, &thd, &the);
    pl_drive d;
    pl_drive_at(&s->m, thd, the, &d);
    double q[3];
    pl_hold_wrench(&s->m, &d, q);
    pl_gauge ga;
    const vf_status rc = pl_gauge_compute(&s->m, d.N, q, s->have_eta ? s->eta : NULL, &ga);
    if (rc != VF_OK)
        return rc;
    g[0] = s->m.Rs - ga.gamma;
    if (ga.gamma > 0.0) {
        memcpy(s->eta, ga.eta, sizeof ga.eta);
        s->have_eta = 1;
    }
    if (!dg)
        return VF_OK;
    double dN[3], dFx, dwz;
    pl_drive_rate(&s->m, thd, the, dN, &dFx, &dwz);
    const double dS = dN[0] + dN[1] + dN[2];
    const double dmy = s->m.yh[1] * dN[1] + s->m.yh[2] * dN[2];
    const double dq[3] = {-dFx - s->m.cs * dS, 0.0, -dwz + s->m.cs * dmy};
    if (ga.gamma > 0.0) {
        /* gamma = q'eta / h(eta) at its maximiser, q'eta = 1 */
        double hdot = 0.0;
        for (int i = 0; i < 3; ++i) {
            const double ux = ga.eta[0] - s->m.yh[i] * ga.eta[2];
            const double uy = ga.eta[1] + s->m.xh[i] * ga.eta[2];
            hdot += dN[i] * hypot(ux, uy);
        }
        const double dq_eta = dq[0] * ga.eta[0] + dq[1] * ga.eta[1] + dq[2] * ga.eta[2];
        dg[0] = -(dq_eta / ga.h - hdot / (ga.h * ga.h));
    } else {
        /* q = 0: gamma grows at most at |dq| / min h on the unit sphere */
        const double nmin = fmin(d.N[0], fmin(d.N[1], d.N[2]));
        dg[0] = -sqrt(dq[0] * dq[0] + dq[2] * dq[2]) / (sqrt(3.0) * nmin);
    }
    return VF_OK;
}

/* ---- pivot --------------------------------------------------------------- */

static vf_status pivot_events(sim *s, double tau, double *g, double *dg)
{
    pl_drive d;
    drive(s, tau, &d);
    double rho, rd;
    pl_pivot_at(&s->m, &s->pv, tau, &rho, &rd, NULL, NULL, NULL);
    g[0] = s->pv.sigma * rho;
    dg[0] = s->pv.sigma * rd;
    g[1] = pl_pivot_margin(&s->m, &s->pv, &d, rho, rd);
    /* the margin's slope by a central difference of the closed form */
    const double e = 1e-7 * s->T;
    double gm[2];
    for (int k = 0; k < 2; ++k) {
        const double t = tau + (k ? e : -e);
        pl_drive dk;
        drive(s, t, &dk);
        double rk, rdk;
        pl_pivot_at(&s->m, &s->pv, t, &rk, &rdk, NULL, NULL, NULL);
        gm[k] = pl_pivot_margin(&s->m, &s->pv, &dk, rk, rdk);
    }
    dg[1] = (gm[1] - gm[0]) / (2.0 * e);
    return VF_OK;
}

static void enter_pivot(sim *s, int i, double sigma, double rho0)
{
    double thd, the;
    angles(s, s->tau, &thd, &the);
    pl_pivot_init(&s->m, i, sigma, &s->pv);
    pl_pivot_start(&s->m, &s->pv, s->tau, thd, the, rho0, s->psi, s->X, s->Y);
    s->mode = MODE_PIVOT;
    const double k[3] = {s->m.yh[i], -s->m.xh[i], 1.0};
    for (int j = 0; j < 3; ++j)
        s->xi[j] = rho0 * k[j];
}

/* A pivot about i from rest at tau (others sliding with their kinetic
 * coefficient, the pivot holding with its static one): the one with the
 * largest angular acceleration among those consistent at the drive d. */
static int pivot_from_rest(const sim *s, const pl_drive *d, double *sigma)
{
    int best = -1;
    double rbest = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 2; ++k) {
            pl_pivot pv;
            const double sg = k ? -1.0 : 1.0;
            pl_pivot_init(&s->m, i, sg, &pv);
            const double rd = pl_pivot_rhodot(&s->m, &pv, d);
            if (sg * rd > 0.0 && pl_pivot_margin(&s->m, &pv, d, 0.0, rd) >= 0.0 &&
                fabs(rd) > rbest) {
                rbest = fabs(rd);
                best = i;
                *sigma = sg;
            }
        }
    return best;
}

/* ---- leaving rest, and a point leaving rest ------------------------------ */

/* the acceleration at tau: of the body from rest (point < 0), or of the
 * moving body xi0 whose point `point` is at rest and starts to slide */
static vf_status start_accel(sim *s, int point, const double xi0[3], double tau, double a[3],
                             int *pivot)
{
    pl_drive d;
    drive(s, tau, &d);
    double b[3], R[3];
    if (point < 0) {
        pl_break_wrench(&s->m, &d, b);
        R[0] = R[1] = R[2] = s->m.Rk;
    } else {
        /* b = w + M g(xi0) + the other points' friction + the offset of i */
        double dxi[3];
        pl_drive d2 = d;
        d2.N[point] = 0.0; /* its friction is the unknown */
        pl_slip_accel(&s->m, &d2, xi0, dxi, NULL);
        const double r = xi0[2] / s->m.ell;
        /* back to a wrench: M (dxi - g) */
        b[0] = s->m.M * (dxi[0] - r * xi0[1]) + s->m.M * r * xi0[1];
        b[1] = s->m.M * (dxi[1] + r * xi0[0]) - s->m.M * r * xi0[0];
        b[2] = s->m.Is * dxi[2];
        b[0] += s->m.ck * d.N[point];
        b[2] -= s->m.yh[point] * s->m.ck * d.N[point];
        /* the rotating-frame terms act like a force M g */
        R[0] = R[1] = R[2] = 0.0;
        R[point] = s->m.Rk;
    }
    double N[3];
    memcpy(N, d.N, sizeof N);
    const vf_status rc = pl_breakaway(&s->m, N, b, R, a, pivot);
    DBG("start_accel point %d tau=%.12g -> rc %d a=%g %g %g pivot %d\n", point, tau, rc, a[0],
        a[1], a[2], *pivot);
    return rc;
}

/* From rest (point < 0) or with point `point` at rest: along the slow
 * manifold to a speed (of the body, or of the point) 1e3 times the
 * absolute tolerance. At such speeds the sliding direction is slaved to
 * that of the acceleration of maximum dissipation (the friction relaxes
 * across the slip faster than the drive changes by mu N / (M omega |u|)),
 * so d xi / dt = a(t) is exact to about M omega |u| / (mu N) (~1e-10); it
 * is integrated by Simpson's rule. *mode_out: MODE_SLIDE, or MODE_PIVOT
 * with *pivot, *sigma when the acceleration is a rotation about a point at
 * rest, or MODE_STICK when the body does not move after all. */
static vf_status start_slide(sim *s, int point, double tau_end, int *mode_out, int *pivot,
                             double *sigma)
{
    *mode_out = MODE_SLIDE;
    const double room = tau_end - s->tau, dmax = fmin(1e-3 * s->T, 0.5 * room);
    const double target = 1e2 * s->v_stop;
    const double xi0[3] = {s->xi[0], s->xi[1], s->xi[2]};
    double a0[3], ah[3], a1[3];
    int p0, ph, p1;
    vf_status rc = start_accel(s, point, xi0, s->tau, a0, &p0);
    if (rc == VF_OK)
        rc = start_accel(s, point, xi0, s->tau + dmax, a1, &p1);
    if (rc != VF_OK)
        return rc;
    /* the growing speed: |a| ~ A0 + B t, the speed A0 t + B t^2 / 2 */
    double A0, A1;
    if (point < 0) {
        A0 = speed(s, a0);
        A1 = speed(s, a1);
    } else {
        double u0[2], u1[2];
        point_velocity(s, a0, point, u0);
        point_velocity(s, a1, point, u1);
        A0 = hypot(u0[0], u0[1]);
        A1 = hypot(u1[0], u1[1]);
    }
    const double B = fmax(A1 - A0, 0.0) / dmax;
    double delta = B > 0.0 ? (2.0 * target) / (A0 + sqrt(A0 * A0 + 2.0 * B * target))
                           : (A0 > 0.0 ? target / A0 : dmax);
    if (!(delta <= dmax))
        delta = dmax;
    rc = start_accel(s, point, xi0, s->tau + 0.5 * delta, ah, &ph);
    if (rc == VF_OK && delta != dmax)
        rc = start_accel(s, point, xi0, s->tau + delta, a1, &p1);
    if (rc != VF_OK)
        return rc;
    /* a point that comes to rest or whose pivot gives way is decided at
     * the end of the start (at tau itself the static limit is met with
     * equality, and the two tests of it, pl_pivot_margin and
     * pl_breakaway, can disagree by rounding) */
    const int pv = point >= 0 ? p1 : (p0 >= 0 ? p0 : (ph >= 0 ? ph : p1));
    if (pv >= 0) {
        /* a rotation about a point at rest: its sense from the acceleration */
        const double *aa = point >= 0 ? a1 : (p0 >= 0 ? a0 : (ph >= 0 ? ah : a1));
        *mode_out = MODE_PIVOT;
        *pivot = pv;
        *sigma = aa[2] > 0.0 ? 1.0 : (aa[2] < 0.0 ? -1.0 : (xi0[2] >= 0.0 ? 1.0 : -1.0));
        return VF_OK;
    }
    const int moved = speed(s, a0) > 0.0 || speed(s, ah) > 0.0 || speed(s, a1) > 0.0;
    if (!moved || !(delta > 0.0)) {
        *mode_out = MODE_STICK;
        return VF_OK;
    }
    double dx[3];
    for (int j = 0; j < 3; ++j) {
        dx[j] = xi0[j] * delta + delta * delta / 6.0 * (a0[j] + 2.0 * ah[j]);
        s->xi[j] = xi0[j] + delta / 6.0 * (a0[j] + 4.0 * ah[j] + a1[j]);
    }
    const double c = cos(s->psi), sn = sin(s->psi);
    s->X += c * dx[0] - sn * dx[1];
    s->Y += sn * dx[0] + c * dx[1];
    s->psi += dx[2] / s->m.ell;
    s->tau += delta;
    s->mode = MODE_SLIDE;
    return VF_OK;
}

/* The body at rest at s->tau with the static limit broken: a pivot if one
 * holds, else all three points slide. */
static vf_status leave_rest(sim *s)
{
    s->slips++;
    pl_drive d;
    drive(s, fmin(s->tau + PROBE * s->T, s->T), &d);
    double sigma = 1.0;
    int i = pivot_from_rest(s, &d, &sigma);
    if (i < 0) {
        int mode, pv;
        const vf_status rc = start_slide(s, -1, s->T, &mode, &pv, &sigma);
        if (rc != VF_OK)
            return rc;
        if (mode == MODE_STICK) { /* grazing: held after all */
            s->slips--;
            s->tau = fmin(s->T, s->tau + GRAZE * s->T);
            return VF_OK;
        }
        if (mode == MODE_SLIDE)
            return emit(s, VF_PEV_BREAK, s->tau, NULL) ? VF_ERR_INTERRUPTED : VF_OK;
        i = pv;
    }
    enter_pivot(s, i, sigma, 0.0);
    return emit(s, VF_PEV_BREAK, s->tau, NULL) ? VF_ERR_INTERRUPTED : VF_OK;
}

/* Point i of the moving body has come to rest (slide) or its pivot gives
 * way (pivot): it pivots if its static set holds, else slides on. */
static vf_status point_at_rest(sim *s, int i, int from_pivot)
{
    const double k[3] = {s->m.yh[i], -s->m.xh[i], 1.0};
    const double kappa = s->m.M * (k[0] * k[0] + k[1] * k[1]) + s->m.Is;
    const double rho = dotM(s, s->xi, k) / kappa;
    if (!from_pivot) {
        pl_drive d;
        drive(s, s->tau, &d);
        pl_pivot pv;
        pl_pivot_init(&s->m, i, rho >= 0.0 ? 1.0 : -1.0, &pv);
        const double rd = pl_pivot_rhodot(&s->m, &pv, &d);
        if (pl_pivot_margin(&s->m, &pv, &d, rho, rd) >= 0.0) {
            enter_pivot(s, i, pv.sigma, rho);
            return emit(s, VF_PEV_PIVOT, s->tau, NULL) ? VF_ERR_INTERRUPTED : VF_OK;
        }
    }
    for (int j = 0; j < 3; ++j)
        s->xi[j] = rho * k[j];
    int mode, pv;
    double sigma;
    const vf_status rc = start_slide(s, i, s->T, &mode, &pv, &sigma);
    if (rc != VF_OK)
        return rc;
    if (mode != MODE_SLIDE) {
        /* the point's own problem says it stays at rest: pivot */
        enter_pivot(s, i, rho >= 0.0 ? 1.0 : -1.0, rho);
        return emit(s, VF_PEV_PIVOT, s->tau, NULL) ? VF_ERR_INTERRUPTED : VF_OK;
    }
    return emit(s, VF_PEV_PIVOT_SLIP, s->tau, NULL) ? VF_ERR_INTERRUPTED : VF_OK;
}

/* ---- slide --------------------------------------------------------------- */

/* the slip's right side and Jacobian; y = (v_x, v_y, rho, X, Y, yaw) */
static void rhs6(const sim *s, double tau, const double *y, double *dy, double *jac)
{
    pl_drive d;
    drive(s, tau, &d);
    double j3[9];
    pl_slip_accel(&s->m, &d, y, dy, jac ? j3 : NULL);
    const double c = cos(y[5]), sn = sin(y[5]);
    dy[3] = c * y[0] - sn * y[1];
    dy[4] = sn * y[0] + c * y[1];
    dy[5] = y[2] / s->m.ell;
    if (!jac)
        return;
    memset(jac, 0, 36 * sizeof(double));
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
            jac[6 * r + k] = j3[3 * r + k];
    jac[6 * 3 + 0] = c;
    jac[6 * 3 + 1] = -sn;
    jac[6 * 3 + 5] = -sn * y[0] - c * y[1];
    jac[6 * 4 + 0] = sn;
    jac[6 * 4 + 1] = c;
    jac[6 * 4 + 5] = c * y[0] - sn * y[1];
    jac[6 * 5 + 2] = 1.0 / s->m.ell;
}

static int cv_rhs(sunrealtype t, N_Vector yv, N_Vector dv, void *ud)
{
    rhs6(ud, t, N_VGetArrayPointer(yv), N_VGetArrayPointer(dv), NULL);
    return 0;
}

static int cv_jac(sunrealtype t, N_Vector yv, N_Vector fy, SUNMatrix Jm, void *ud,
                  N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    double dy[6], jac[36];
    rhs6(ud, t, N_VGetArrayPointer(yv), dy, jac);
    for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c)
            SM_ELEMENT_D(Jm, r, c) = jac[6 * r + c];
    return 0;
}

/* g_0: the body's speed, g_1..3: each point's, all minus v_stop (falling);
 * g_4..6: u_i . du_i / dt, rising through 0 where a point's speed has a
 * minimum (a point that passes close to rest without stopping: there its
 * friction turns through up to 180 degrees within |u_i| / |du_i / dt|,
 * so the integration restarts from that minimum) */
#define NROOTS 7
static int cv_roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *ud)
{
    const sim *s = ud;
    const double *y = N_VGetArrayPointer(yv);
    double f[6];
    rhs6(s, t, y, f, NULL);
    g[0] = speed(s, y) - s->v_stop;
    for (int i = 0; i < 3; ++i) {
        double u[2], du[2];
        point_velocity(s, y, i, u);
        point_velocity(s, f, i, du);
        g[1 + i] = hypot(u[0], u[1]) - s->v_stop;
        g[4 + i] = u[0] * du[0] + u[1] * du[1];
    }
    return 0;
}

/* CVODE's failures come back as statuses; nothing is printed */
static void cv_quiet(int code, const char *module, const char *fn, char *msg, void *ud)
{
    (void)code;
    (void)module;
    (void)fn;
    (void)msg;
    (void)ud;
#ifdef PL_DEBUG
    fprintf(stderr, "cvode %d %s: %s\n", code, fn, msg);
#endif
}

static vf_status cv_make(sim *s)
{
    if (SUNContext_Create(NULL, &s->sun) != 0)
        return VF_ERR_NO_MEMORY;
    s->y = N_VNew_Serial(6, s->sun);
    s->av = N_VNew_Serial(6, s->sun);
    s->J = SUNDenseMatrix(6, 6, s->sun);
    s->cv = CVodeCreate(CV_BDF, s->sun);
    if (!s->y || !s->av || !s->J || !s->cv)
        return VF_ERR_NO_MEMORY;
    N_VConst(0.0, s->y);
    s->LS = SUNLinSol_Dense(s->y, s->J, s->sun);
    if (!s->LS || CVodeInit(s->cv, cv_rhs, 0.0, s->y) != CV_SUCCESS ||
        CVodeSetLinearSolver(s->cv, s->LS, s->J) != CV_SUCCESS ||
        CVodeSetJacFn(s->cv, cv_jac) != CV_SUCCESS ||
        CVodeSetUserData(s->cv, s) != CV_SUCCESS ||
        CVodeRootInit(s->cv, NROOTS, cv_roots) != CV_SUCCESS)
        return VF_ERR_NO_MEMORY;
    const int dirs[NROOTS] = {-1, -1, -1, -1, 1, 1, 1};
    CVodeSetRootDirection(s->cv, (int *)dirs);
    CVodeSetNoInactiveRootWarn(s->cv);
    CVodeSetMaxNumSteps(s->cv, 1000000);
    CVodeSetErrHandlerFn(s->cv, cv_quiet, NULL);
    return VF_OK;
}

static void cv_free(sim *s)
{
    if (s->cv)
        CVodeFree(&s->cv);
    if (s->LS)
        SUNLinSolFree(s->LS);
    if (s->J)
        SUNMatDestroy(s->J);
    if (s->y)
        N_VDestroy(s->y);
    if (s->av)
        N_VDestroy(s->av);
    if (s->sun)
        SUNContext_Free(&s->sun);
    s->cv = s->LS = NULL;
    s->J = NULL;
    s->y = s->av = NULL;
}

/* ---- a straight slip in closed form ---------------------------------------- */

/* 1 if the slip from the current state stays on the straight manifold
 * (see the file's head): equal speeds, opposite senses, mirrored motors
 * (theta_D + theta_E = 0 mod 2 pi, to 1e-12 rad), moving along body x */
static int straight(const sim *s)
{
    if (!s->o->closed_form_straight || s->m.sd != -1 || s->m.wd != s->m.we ||
        s->xi[1] != 0.0 || s->xi[2] != 0.0 || !(s->xi[0] != 0.0))
        return 0;
    double thd, the;
    angles(s, s->tau, &thd, &the);
    return fabs(remainder(thd + the, VF_TWO_PI)) <= 1e-12;
}

/* the straight slip from s->tau: x(tau') (from 0) and its velocity; the
 * drive F_x = m r w^2 (sin thE - sin thD) and the load S = W + m r w^2
 * (cos thD + cos thE) written in cos and sin of w tau' from the angles at
 * s->tau, friction (c_k - R_k sgn v) S along x */
static vf_status straight_signal(const sim *s, vf_signal *x, vf_signal *v)
{
    const double w = s->m.we, v0 = s->xi[0], A = s->m.mr * w * w, sd = s->m.sd;
    const double mue = s->m.ck - s->m.Rk * (v0 > 0.0 ? 1.0 : -1.0);
    double thd, the;
    angles(s, s->tau, &thd, &the);
    const double cd = cos(thd), sn_d = sin(thd), ce = cos(the), se = sin(the);
    const double F0 = mue * s->m.W;
    const double Fc = A * (se - sn_d + mue * (cd + ce));
    const double Fs = A * (ce - sd * cd - mue * (sd * sn_d + se));
    const vf_status rc = vf_oscillator(s->m.M, 0.0, 0.0, F0, Fc, Fs, w, 0.0, v0, x);
    if (rc == VF_OK)
        vf_signal_deriv(x, v);
    return rc;
}

/* the state tau' after s->tau on the straight slip */
static void straight_state(const sim *s, const vf_signal *x, double tp, double y[6])
{
    double xv[2];
    vf_signal_eval(x, tp, 1, xv);
    y[0] = xv[1];
    y[1] = y[2] = 0.0;
    y[3] = s->X + cos(s->psi) * xv[0];
    y[4] = s->Y + sin(s->psi) * xv[0];
    y[5] = s->psi;
}

/* The straight slip to tau_end or to its stop (*why SLIP_STOP). Returns 0
 * (nothing done) where the root finder cannot decide: CVODE then slides. */
static int slide_straight(sim *s, double tau_end, int *why, vf_status *rc)
{
    vf_signal x, v;
    if (straight_signal(s, &x, &v) != VF_OK)
        return 0;
    const double sg = s->xi[0] > 0.0 ? 1.0 : -1.0, room = tau_end - s->tau;
    double root;
    const vf_signal_result c = vf_signal_first_crossing(&v, sg, room, &root);
    if (c != VF_SIGNAL_CROSSING && c != VF_SIGNAL_NO_CROSSING)
        return 0;
    const double tp = c == VF_SIGNAL_CROSSING ? root : room;
    s->work++;
    /* trace samples before the end */
    if ((*rc = samples(s, s->tau + tp, 0, &x)) != VF_OK)
        return 1;
    double y[6];
    straight_state(s, &x, tp, y);
    s->X = y[3];
    s->Y = y[4];
    s->tau = c == VF_SIGNAL_CROSSING ? s->tau + tp : tau_end;
    if (c == VF_SIGNAL_CROSSING) {
        s->xi[0] = 0.0;
        *why = SLIP_STOP;
    } else {
        s->xi[0] = y[0];
    }
    *rc = VF_OK;
    return 1;
}

/* CVODE restarted from the current state at s->tau, to stop at tau_end */
static vf_status slide_init(sim *s, double tau_end)
{
    double *y = N_VGetArrayPointer(s->y);
    y[0] = s->xi[0];
    y[1] = s->xi[1];
    y[2] = s->xi[2];
    y[3] = s->X;
    y[4] = s->Y;
    y[5] = s->psi;
    if (CVodeReInit(s->cv, s->tau, s->y) != CV_SUCCESS ||
        CVodeSVtolerances(s->cv, s->o->rtol, s->av) != CV_SUCCESS ||
        CVodeSetStopTime(s->cv, tau_end) != CV_SUCCESS ||
        CVodeSetMaxStep(s->cv, s->Tmin / 8.0) != CV_SUCCESS)
        return VF_ERR_NOT_CONVERGED;
    return VF_OK;
}

/* CVODE failed (flag < 0) at state y: VF_OK with *slow the point that has
 * in effect come to rest and *t the time of CVODE's last step, else the
 * failure's status */
static vf_status slow_point(const sim *s, int flag, const double *y, double v_point, sunrealtype *t,
                            int *slow)
{
    DBG("cvode flag %d at tau %.15g y %g %g %g\n", flag, *t, y[0], y[1], y[2]);
    if (flag != CV_ERR_FAILURE && flag != CV_CONV_FAILURE)
        return flag == CV_TOO_MUCH_WORK ? VF_ERR_BUDGET : VF_ERR_NOT_CONVERGED;
    /* CVODE stops at the last step it took; where a point's
     * velocity is within SLOW_REL of 0 there, its friction's
     * direction turns faster than any step resolves (the point has
     * in effect come to rest): that point's event */
    double umin = INFINITY;
    for (int i = 0; i < 3; ++i) {
        double u[2];
        point_velocity(s, y, i, u);
        const double un = hypot(u[0], u[1]);
        if (un < umin) {
            umin = un;
            *slow = i;
        }
    }
    if (!(umin <= SLOW_REL * s->m.v_scale) || !(speed(s, y) > v_point))
        return VF_ERR_NOT_CONVERGED;
    CVodeGetCurrentTime(s->cv, t);
    return VF_OK;
}

/* CVODE returned roots at state y: *ev the event (3 the body, i point i;
 * left as it is if none) and *slow the point found at rest at a minimum
 * of its speed; 1 if the integration is to restart from here (a point's
 * speed minimum away from rest) */
static int root_event(const sim *s, const double *y, double v_point, int *ev, int *slow)
{
    int found[NROOTS];
    CVodeGetRootInfo(s->cv, found);
    int restart = 0;
    if (found[0])
        *ev = 3;
    else
        for (int i = 0; i < 3 && *ev < 0; ++i) {
            double u[2];
            point_velocity(s, y, i, u);
            const double un = hypot(u[0], u[1]);
            if (found[1 + i] && speed(s, y) > v_point)
                *ev = i;
            else if (found[4 + i] && un <= SLOW_REL * s->m.v_scale && speed(s, y) > v_point)
                *ev = i, *slow = i;
            else if (found[4 + i] && un <= s->v_stop && speed(s, y) > 10.0 * s->v_stop)
                *ev = i, *slow = i; /* a slow turn about a point at rest */
            else if (found[4 + i] && un <= SLOW_REL * s->m.v_scale)
                *ev = 3; /* the whole body within POINT_REL of rest */
            else if (found[4 + i])
                restart = 1;
        }
    /* a restart while another point sits at rest (below v_stop)
     * on a moving body: that point's event, so that its pivot is
     * decided (sliding on with a point at rest, its friction's
     * direction is rounding, and the others' speed minima come
     * back at every step) */
    for (int i = 0; i < 3 && *ev < 0 && restart; ++i) {
        double u[2];
        point_velocity(s, y, i, u);
        if (hypot(u[0], u[1]) <= s->v_stop && speed(s, y) > 10.0 * s->v_stop)
            *ev = i, *slow = i;
    }
    return restart;
}

/* the time from state y (right side f0) to rest in event ev (3 the body, i
 * point i), the speed falling linearly; 0 if it does not fall, or for a
 * point found slow */
static double time_to_rest(const sim *s, const double *y, const double *f0, int ev, int slow)
{
    if (ev == 3) {
        const double sp = speed(s, y), sd = dotM(s, y, f0) / (s->m.M * sp);
        return sd < 0.0 ? sp / -sd : 0.0;
    }
    double u[2], du[2];
    point_velocity(s, y, ev, u);
    point_velocity(s, f0, ev, du);
    const double un = hypot(u[0], u[1]);
    const double ur = (u[0] * du[0] + u[1] * du[1]) / un;
    return ur < 0.0 && slow < 0 ? un / -ur : 0.0;
}

/* from event ev at t (state y) to rest, by the Taylor step of first order
 * in the velocity (second in the position), no later than tau_end; *why
 * SLIP_STOP, or SLIP_POINT with *point */
static void carry_to_rest(sim *s, const double *y, double t, double tau_end, int ev, int slow,
                          int *why, int *point)
{
    double f0[6];
    rhs6(s, t, y, f0, NULL);
    const double dt = fmin(time_to_rest(s, y, f0, ev, slow), tau_end - s->tau);
    const double c = cos(y[5]), sn = sin(y[5]);
    s->X = y[3] + dt * (c * (y[0] + 0.5 * dt * f0[0]) - sn * (y[1] + 0.5 * dt * f0[1]));
    s->Y = y[4] + dt * (sn * (y[0] + 0.5 * dt * f0[0]) + c * (y[1] + 0.5 * dt * f0[1]));
    s->psi = y[5] + dt * (y[2] + 0.5 * dt * f0[2]) / s->m.ell;
    s->tau += dt;
    if (ev == 3) {
        s->xi[0] = s->xi[1] = s->xi[2] = 0.0;
        *why = SLIP_STOP;
    } else {
        for (int j = 0; j < 3; ++j)
            s->xi[j] = y[j] + dt * f0[j];
        *why = SLIP_POINT;
        *point = ev;
    }
}

/* Integrates the slide from s->tau to tau_end or to an event: the body at
 * rest (SLIP_STOP) or point *point at rest while the body still moves at
 * more than POINT_REL of the velocity scale (SLIP_POINT). Both are CVODE
 * roots of speed - v_stop; from there the speed falls linearly to 0 (at
 * d speed / dt of the right side), and the state is carried there by the
 * Taylor step of first order in the velocity (second in the position). */
static vf_status slide(sim *s, double tau_end, int *why, int *point)
{
    *why = SLIP_END;
    vf_status src;
    if (straight(s) && slide_straight(s, tau_end, why, &src))
        return src;
    if (slide_init(s, tau_end) != VF_OK)
        return VF_ERR_NOT_CONVERGED;
    const double v_point = POINT_REL * s->m.v_scale;
    for (;;) {
        if (++s->work > s->o->max_steps_per_cycle)
            return VF_ERR_BUDGET;
        sunrealtype t = s->tau;
        const int flag = CVode(s->cv, tau_end, s->y, &t, CV_ONE_STEP);
        const double *y = N_VGetArrayPointer(s->y);
        int slow = -1; /* a point all but at rest where CVODE gave up */
        if (flag < 0) {
            const vf_status frc = slow_point(s, flag, y, v_point, &t, &slow);
            if (frc != VF_OK)
                return frc;
        }
        vf_status rc = samples(s, t, 1, NULL);
        if (rc != VF_OK)
            return rc;
        s->tau = t;
        int ev = slow; /* 3 the body, i a point */
        if (flag == CV_ROOT_RETURN) {
            const int restart = root_event(s, y, v_point, &ev, &slow);
            /* a point slower than v_stop on a body slower than v_point:
             * the body's own stop is a few 1e-16 s away; go on to it */
            if (ev < 0 && restart && t < tau_end) {
                if (CVodeReInit(s->cv, t, s->y) != CV_SUCCESS)
                    return VF_ERR_NOT_CONVERGED;
                continue;
            }
        }
        if (ev < 0 && !(flag == CV_TSTOP_RETURN || t >= tau_end))
            continue;
        memcpy(s->xi, y, 3 * sizeof(double));
        s->X = y[3];
        s->Y = y[4];
        s->psi = y[5];
        if (ev < 0)
            return VF_OK; /* the cycle's end */
        carry_to_rest(s, y, t, tau_end, ev, slow, why, point);
        return VF_OK;
    }
}

/* ---- one cycle of motor E ------------------------------------------------ */

/* the body at rest at s->tau: stuck, or off again at once */
static vf_status at_rest(sim *s)
{
    s->mode = MODE_STICK;
    double g, dg;
    vf_status rc = stick_margin(s, s->tau, &g, &dg);
    if (rc != VF_OK)
        return rc;
    if (emit(s, VF_PEV_STOP, s->tau, NULL))
        return VF_ERR_INTERRUPTED;
    if (g < 0.0 && s->tau < s->T)
        return leave_rest(s);
    return VF_OK;
}

static vf_status run_cycle(sim *s)
{
    s->tau = 0.0;
    s->work = 0;
    s->next_sample = 0;
    vf_status rc;
    if (s->mode == MODE_PIVOT) /* the stretch goes on from this cycle's start */
        enter_pivot(s, s->pv.i, s->pv.sigma, s->xi[2]);
    while (s->tau < s->T) {
        if (s->mode == MODE_STICK) {
            int which;
            double tb;
            rc = first_crossing(s, stick_margin, 1, s->tau, s->T, &which, &tb);
            if (rc != VF_OK)
                return rc;
            if (which < 0) {
                rc = samples(s, s->T, 0, NULL);
                if (rc != VF_OK)
                    return rc;
                s->tau = s->T;
                break;
            }
            rc = samples(s, tb, 0, NULL);
            if (rc != VF_OK)
                return rc;
            s->tau = tb;
            rc = leave_rest(s);
            if (rc != VF_OK)
                return rc;
        } else if (s->mode == MODE_SLIDE) {
            int why, point;
            rc = slide(s, s->T, &why, &point);
            if (rc != VF_OK)
                return rc;
            if (why == SLIP_END)
                break;
            rc = why == SLIP_STOP ? at_rest(s) : point_at_rest(s, point, 0);
            if (rc != VF_OK)
                return rc;
        } else {
            int which;
            double tr;
            rc = first_crossing(s, pivot_events, 2, s->tau, s->T, &which, &tr);
            if (rc != VF_OK)
                return rc;
            const double t1 = which < 0 ? s->T : tr;
            rc = samples(s, t1, 0, NULL);
            if (rc != VF_OK)
                return rc;
            double y[6];
            pivot_state(s, t1, y);
            s->tau = t1;
            s->X = y[3];
            s->Y = y[4];
            s->psi = y[5];
            memcpy(s->xi, y, 3 * sizeof(double));
            if (which < 0)
                break;
            if (which == 0) { /* the rotation stops: at rest */
                s->xi[0] = s->xi[1] = s->xi[2] = 0.0;
                rc = at_rest(s);
            } else { /* the pivot gives way */
                s->mode = MODE_SLIDE;
                rc = point_at_rest(s, s->pv.i, 1);
            }
            if (rc != VF_OK)
                return rc;
        }
    }
    /* the next cycle starts where this one ends */
    s->t_cycle += s->T;
    double thd, the;
    angles(s, s->T, &thd, &the);
    /* reduced by fmod, which is exact and odd: motors that mirror each
     * other (theta_D = -theta_E) stay mirrored bit for bit from cycle to
     * cycle, so B and C keep equal loads and a straight walk stays
     * straight (wrapping into [0, 2 pi) would round 2 pi - x) */
    s->thd0 = fmod(thd, VF_TWO_PI);
    s->the0 = fmod(the, VF_TWO_PI);
    s->cycle++;
    return VF_OK;
}

static void sim_init(sim *s, const vf_params *p, const vf_planar *pl, const vf_planar_options *o,
                     vf_planar_callback cb, void *user)
{
    memset(s, 0, sizeof *s);
    s->o = o;
    s->cb = cb;
    s->user = user;
    pl_model_init(&s->m, p, pl);
    s->thd0 = wrap(s->m.sd * pl->phase_rad);
    s->the0 = 0.0;
    s->mode = MODE_STICK;
}

/* speeds of a leg: the model and periods; the state carries over */
static void sim_set_speeds(sim *s, const vf_params *p, const vf_planar *pl)
{
    pl_model_init(&s->m, p, pl);
    s->T = VF_TWO_PI / pl->omega_e_rad_s;
    s->Tmin = VF_TWO_PI / fmax(pl->omega_d_rad_s, pl->omega_e_rad_s);
    const double vs = s->m.v_scale, xs = vs / fmax(pl->omega_d_rad_s, pl->omega_e_rad_s);
    const double rt = s->o->rtol;
    for (int i = 0; i < 3; ++i) {
        s->atol[i] = rt * vs;
        s->rtol[i] = rt;
        s->atol[3 + i] = rt * xs;
        s->rtol[3 + i] = 0.0;
    }
    s->atol[5] = rt * xs / s->m.ell;
    /* the velocities to a thousandth of the stop speed, so that the
     * stop's root is resolved */
    s->v_stop = STOP_REL * vs;
    for (int i = 0; i < 3; ++i)
        s->atol[i] = fmin(s->atol[i], 1e-3 * s->v_stop);
    if (s->av)
        for (int i = 0; i < 6; ++i)
            NV_Ith_S(s->av, i) = s->atol[i];
}

static vf_status check_options(const vf_planar_options *o)
{
    if (!(o->rtol >= 1e-14 && o->rtol <= 1e-3) || o->max_cycles < 1 ||
        o->max_period_cycles < 1 || o->samples_per_cycle < 0 || o->max_steps_per_cycle < 100)
        return VF_ERR_INVALID_INPUT;
    return VF_OK;
}

/* The common period of the two motors in motor-E cycles: the smallest q
 * <= qmax with q omega_D / omega_E an integer to rounding; 0 if none. */
static long common_period(double wd, double we, long qmax)
{
    const double ratio = wd / we;
    for (long q = 1; q <= qmax; ++q) {
        const double p = q * ratio, pr = nearbyint(p);
        if (fabs(p - pr) <= 1e-12 * p)
            return q;
    }
    return 0;
}

static void result_nan(vf_planar_result *out)
{
    out->drift_x_per_cycle_m = out->drift_y_per_cycle_m = NAN;
    out->rotation_per_cycle_rad = out->speed_mm_s = out->turn_rate_deg_s = NAN;
}

/* the cycles until the state at the start of a drive period (q motor-E
 * cycles) repeats that of the period before: the result from that period */
static vf_status periodic(sim *s, long q, vf_planar_result *out)
{
    vf_status rc;
    if (emit(s, VF_PEV_START, 0.0, NULL))
        return VF_ERR_INTERRUPTED;
    int have = 0;
    double X0 = 0, Y0 = 0, psi0 = 0, xi0[3] = {0, 0, 0};
    int mode0 = 0;
    long slips0 = 0;
    const double vtol = 1e-12 * s->m.v_scale;
    for (;;) {
        if (s->cycle % q == 0) {
            if (have && s->mode == mode0 && fabs(s->xi[0] - xi0[0]) <= vtol &&
                fabs(s->xi[1] - xi0[1]) <= vtol && fabs(s->xi[2] - xi0[2]) <= vtol) {
                const double dX = s->X - X0, dY = s->Y - Y0;
                const double c = cos(psi0), sn = sin(psi0);
                const double bx = c * dX + sn * dY, by = -sn * dX + c * dY;
                out->drift_x_per_cycle_m = bx / q;
                out->drift_y_per_cycle_m = by / q;
                out->rotation_per_cycle_rad = (s->psi - psi0) / q;
                out->speed_mm_s = 1e3 * hypot(bx, by) / (q * s->T);
                out->turn_rate_deg_s = (s->psi - psi0) / (q * s->T) * (180.0 / VF_PI);
                out->cycles_to_settle = s->cycle;
                out->slips_per_period = s->slips - slips0;
                return VF_OK;
            }
            have = 1;
            X0 = s->X;
            Y0 = s->Y;
            psi0 = s->psi;
            memcpy(xi0, s->xi, sizeof xi0);
            mode0 = s->mode;
            slips0 = s->slips;
        }
        if (s->cycle >= s->o->max_cycles) {
            out->cycles_to_settle = s->cycle;
            return VF_ERR_NOT_PERIODIC;
        }
        rc = run_cycle(s);
        if (rc != VF_OK) {
            out->cycles_to_settle = s->cycle;
            return rc;
        }
    }
}

vf_status vf_planar_compute(const vf_params *p, const vf_planar *pl, const vf_planar_options *o,
                            vf_planar_callback cb, void *user, vf_planar_result *out)
{
    memset(out, 0, sizeof *out);
    result_nan(out);
    vf_planar_options od;
    if (!o) {
        vf_planar_options_default(&od);
        o = &od;
    }
    vf_status rc = vf_planar_validate(p, pl, NULL);
    if (rc == VF_OK)
        rc = check_options(o);
    if (rc != VF_OK)
        return out->status = rc;
    vf_planar_normal_range(p, pl, out->normal_min_n, out->normal_max_n);
    const long q = common_period(pl->omega_d_rad_s, pl->omega_e_rad_s, o->max_period_cycles);
    if (q == 0)
        return out->status = VF_ERR_NOT_PERIODIC;
    out->period_cycles = q;
    sim s;
    sim_init(&s, p, pl, o, cb, user);
    rc = cv_make(&s);
    if (rc == VF_OK) {
        sim_set_speeds(&s, p, pl);
        rc = periodic(&s, q, out);
    }
    cv_free(&s);
    return out->status = rc;
}

static vf_status manoeuvre(const vf_params *p, const vf_planar *pl, const vf_planar_leg *legs,
                           int nlegs, const vf_planar_options *o, vf_planar_callback cb,
                           void *user, vf_planar_row *end_row);

vf_status vf_planar_manoeuvre(const vf_params *p, const vf_planar *pl, const vf_planar_leg *legs,
                              int nlegs, const vf_planar_options *o, vf_planar_callback cb,
                              void *user, vf_planar_row *end_row)
{
    const vf_status rc = manoeuvre(p, pl, legs, nlegs, o, cb, user, end_row);
    if (rc != VF_OK && end_row) {
        /* no number is a result (README: errors and outputs) */
        memset(end_row, 0, sizeof *end_row);
        end_row->t_s = end_row->theta_d_rad = end_row->theta_e_rad = NAN;
        end_row->x_m = end_row->y_m = end_row->yaw_rad = NAN;
        end_row->vx_m_s = end_row->vy_m_s = end_row->yaw_rate_rad_s = NAN;
        for (int c = 0; c < 3; ++c)
            end_row->normal_n[c] = NAN;
        end_row->pivot = -1;
    }
    return rc;
}

static vf_status manoeuvre(const vf_params *p, const vf_planar *pl, const vf_planar_leg *legs,
                              int nlegs, const vf_planar_options *o, vf_planar_callback cb,
                              void *user, vf_planar_row *end_row)
{
    vf_planar_options od;
    if (!o) {
        vf_planar_options_default(&od);
        o = &od;
    }
    if (nlegs < 1 || !legs || check_options(o) != VF_OK)
        return VF_ERR_INVALID_INPUT;
    for (int k = 0; k < nlegs; ++k) {
        vf_planar q = *pl;
        q.omega_d_rad_s = legs[k].omega_d_rad_s;
        q.omega_e_rad_s = legs[k].omega_e_rad_s;
        q.sense = legs[k].sense;
        if (legs[k].cycles < 1 || legs[k].cycles > 100000000L)
            return VF_ERR_INVALID_INPUT;
        /* the angles of the two motors at a leg's start are those the
         * legs before left: every phase relation (different speeds) */
        vf_planar any = q;
        if (any.omega_d_rad_s == any.omega_e_rad_s)
            any.omega_d_rad_s = nextafter(any.omega_d_rad_s, INFINITY);
        const vf_status rc = vf_planar_validate(p, k == 0 ? &q : &any, NULL);
        if (rc != VF_OK)
            return rc;
    }
    sim s;
    vf_planar q0 = *pl;
    q0.omega_d_rad_s = legs[0].omega_d_rad_s;
    q0.omega_e_rad_s = legs[0].omega_e_rad_s;
    q0.sense = legs[0].sense;
    sim_init(&s, p, &q0, o, cb, user);
    vf_status rc = cv_make(&s);
    if (rc == VF_OK && emit(&s, VF_PEV_START, 0.0, NULL))
        rc = VF_ERR_INTERRUPTED;
    for (int k = 0; k < nlegs && rc == VF_OK; ++k) {
        vf_planar q = q0;
        q.omega_d_rad_s = legs[k].omega_d_rad_s;
        q.omega_e_rad_s = legs[k].omega_e_rad_s;
        q.sense = legs[k].sense;
        sim_set_speeds(&s, p, &q);
        if (k > 0 && emit(&s, VF_PEV_SEGMENT, 0.0, NULL))
            rc = VF_ERR_INTERRUPTED;
        for (long c = 0; c < legs[k].cycles && rc == VF_OK; ++c)
            rc = run_cycle(&s);
    }
    cv_free(&s);
    if (rc != VF_OK)
        return rc;
    if (end_row) {
        vf_planar_callback keep = s.cb;
        s.cb = NULL;
        memset(end_row, 0, sizeof *end_row);
        end_row->t_s = s.t_cycle;
        end_row->theta_d_rad = s.thd0;
        end_row->theta_e_rad = s.the0;
        end_row->x_m = s.X;
        end_row->y_m = s.Y;
        end_row->yaw_rad = s.psi;
        end_row->vx_m_s = s.xi[0];
        end_row->vy_m_s = s.xi[1];
        end_row->yaw_rate_rad_s = s.xi[2] / s.m.ell;
        end_row->slipping = s.mode != MODE_STICK;
        end_row->pivot = s.mode == MODE_PIVOT ? s.pv.i : -1;
        end_row->cycle = s.cycle;
        s.cb = keep;
    }
    return VF_OK;
}
