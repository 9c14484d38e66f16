/* kc_curve.c - k_c(omega) or k_c(b) traced by pseudo-arclength continuation
 * (kc_curve.h; docs/model.md section 5, the paper's Fig. 11).
 *
 * A point of the curve is where the attachment margin F_min / F_mean of
 * the certified steady push (eqs 22-30 and every other cycle shape,
 * steady.h) changes sign: on the attached side it is certified, on the
 * other it is not, and the neighbour's branch continues across with a
 * margin below zero. The predictor steps along the tangent in (u, v);
 * the corrector brackets the sign change on the normal line and closes it
 * by Illinois false position. Every steady solve continues from the last
 * certified state, so the trace follows one branch, across changes of
 * cycle shape.
 */
#include "vibroforce/kc_curve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vibroforce/inverse.h"

const char *vf_kc_event_str(vf_kc_event e)
{
    switch (e) {
    case VF_KC_EV_ONSET: return "onset";
    case VF_KC_EV_START: return "start";
    case VF_KC_EV_SHAPE: return "shape_change";
    case VF_KC_EV_END: return "end";
    case VF_KC_EV_ZERO: return "k_c_zero";
    case VF_KC_EV_FOLD: return "fold";
    case VF_KC_EV_JUMP: return "jump";
    case VF_KC_EV_INF: return "k_c_inf";
    case VF_KC_EV_STOPPED: return "stopped";
    default: return "";
    }
}

#define DECADES 6.0     /* v = log10(k) / DECADES */
#define T_TOL 1e-14     /* corrector tolerance, normalised units */
#define U_TOL 1e-8      /* where the push onset is bisected to */
#define DS_MAX 0.05     /* the longest step */
#define K_INF_DECADES 9.0 /* log10 of the k above which k_c is infinite (as vf_kc) */
#define B_SCALE 1e-3    /* N s/m: a b-range from 0 is traced in u ~ ln(1 + b / B_SCALE) */

typedef struct {
    vf_steady_workspace *ws;
    const vf_steady_options *o;
    vf_params p;
    vf_kc_axis axis;
    int log_x;      /* along b: u is log10(b) scaled (1) when lo > 0, or
                       ln(1 + b / B_SCALE) scaled (2) when lo = 0, so that a
                       range of decades (0:1e5) is stepped evenly in them */
    int rev;        /* traced from hi down (u = 0 at hi): along omega, where k_c
                       falls towards the push onset and is best found from above */
    double lo, hi;
    vf_kc_point *pts; /* the points so far, in the order traced */
    size_t npts, cap;
    vf_steady last; /* the last certified state: every solve continues from it */
    int solves;
    vf_status why;  /* the last uncertified status */
} curve;

static double x_of(const curve *c, double u)
{
    if (c->rev)
        u = 1.0 - u;
    if (u >= 1.0)
        return c->hi;
    if (u <= 0.0)
        return c->lo;
    if (c->log_x == 1)
        return pow(10.0, log10(c->lo) + u * (log10(c->hi) - log10(c->lo)));
    if (c->log_x == 2)
        return B_SCALE * expm1(u * log1p(c->hi / B_SCALE));
    return c->lo + u * (c->hi - c->lo);
}

static double u_of(const curve *c, double x)
{
    const double u = c->log_x == 1   ? (log10(x) - log10(c->lo)) / (log10(c->hi) - log10(c->lo))
                     : c->log_x == 2 ? log1p(x / B_SCALE) / log1p(c->hi / B_SCALE)
                                     : (x - c->lo) / (c->hi - c->lo);
    return c->rev ? 1.0 - u : u;
}

/* keeps a point; 0, or -1 out of memory */
static int emit(curve *c, const vf_kc_point *pt)
{
    if (c->npts == c->cap) {
        const size_t cap = c->cap ? 2 * c->cap : 64;
        vf_kc_point *n = realloc(c->pts, cap * sizeof *n);
        if (!n)
            return -1;
        c->pts = n;
        c->cap = cap;
    }
    c->pts[c->npts++] = *pt;
    return 0;
}

static void set_x(curve *c, vf_params *q, double u)
{
    if (c->axis == VF_KC_ALONG_OMEGA)
        q->omega_rad_s = x_of(c, u);
    else
        q->b_n_s_per_m = x_of(c, u);
}

/* a status that says nothing about whether some k stays attached */
static int undecided(vf_status s)
{
    return s == VF_ERR_NOT_CONVERGED || s == VF_ERR_PRECISION || s == VF_ERR_BUDGET;
}

static double margin_of(const vf_steady *s)
{
    const double m = s->force_min_n / s->force_mean_n;
    return isfinite(m) && s->residual_norm <= 1e-10 ? m : NAN;
}

/* at (u, v): 1 certified (*ok, *m its margin); 0 proven not certified
 * (the neighbour's branch continued there has a margin <= 0, or the
 * solve names the check that fails; *m that margin or NaN); -1 undecided
 * (no solve converged: a tiny k near the push onset, say) */
static int eval(curve *c, double u, double v, double *m, vf_steady *ok)
{
    set_x(c, &c->p, u);
    c->p.k_n_per_m = pow(10.0, DECADES * v);
    vf_steady_options warm = *c->o;
    warm.guesses = VF_GUESS_WARM;
    vf_steady cont, full;
    c->solves++;
    if (vf_steady_solve_from(c->ws, &c->p, &warm, &c->last, &cont) == VF_OK) {
        *m = margin_of(&cont);
        *ok = cont;
        c->last = cont;
        return 1;
    }
    c->solves++;
    if (vf_steady_solve_from(c->ws, &c->p, c->o, &c->last, &full) == VF_OK) {
        *m = margin_of(&full);
        *ok = full;
        c->last = full;
        return 1;
    }
    c->why = full.status;
    *m = margin_of(&cont);
    if ((isfinite(*m) && *m <= 0.0) || !undecided(full.status))
        return 0;
    return -1;
}

/* the crossing on the line (pu, pv) + t (nu, nv), (nu, nv) pointing to the
 * detached side; 0 if it cannot be bracketed */
static int correct(curve *c, double pu, double pv, double nu, double nv, double ds, double *uo,
                   double *vo, vf_steady *st)
{
    const double d = fmax(0.2 * ds, 1e-9);
    double t_ok, t_bad, m_ok, m_bad, m;
    vf_steady s;
    int e = eval(c, pu, pv, &m, &s);
    if (e < 0)
        return 0;
    if (e > 0) {
        t_ok = 0.0;
        m_ok = m;
        *st = s;
        for (int i = 0;; ++i) {
            if (i > 14)
                return 0;
            const double t = d * ldexp(1.0, i);
            e = eval(c, pu + t * nu, pv + t * nv, &m, &s);
            if (e < 0)
                return 0;
            if (e > 0) {
                t_ok = t;
                m_ok = m;
                *st = s;
            } else {
                t_bad = t;
                m_bad = m;
                break;
            }
        }
    } else {
        t_bad = 0.0;
        m_bad = m;
        for (int i = 0;; ++i) {
            if (i > 14)
                return 0;
            const double t = -d * ldexp(1.0, i);
            e = eval(c, pu + t * nu, pv + t * nv, &m, &s);
            if (e < 0)
                return 0;
            if (e > 0) {
                t_ok = t;
                m_ok = m;
                *st = s;
                break;
            }
            t_bad = t;
            m_bad = m;
        }
    }
    /* Illinois false position on the margin, bisection where it is not
     * known on both sides */
    double fa = m_ok, fb = m_bad;
    int last = 0;
    for (int it = 0; it < 200 && fabs(t_bad - t_ok) > T_TOL; ++it) {
        double t = 0.5 * (t_ok + t_bad);
        if (isfinite(fa) && isfinite(fb) && fa > 0.0 && fb <= 0.0) {
            t = t_ok + (t_bad - t_ok) * fa / (fa - fb);
            const double w = t_bad - t_ok;
            const double lo = t_ok + 1e-4 * w, hi = t_bad - 1e-4 * w;
            t = w > 0 ? (t < lo ? lo : (t > hi ? hi : t)) : (t > lo ? lo : (t < hi ? hi : t));
        }
        e = eval(c, pu + t * nu, pv + t * nv, &m, &s);
        if (e < 0)
            return 0;
        if (e > 0) {
            t_ok = t;
            fa = m;
            *st = s;
            if (last > 0)
                fb *= 0.5;
            last = 1;
        } else {
            t_bad = t;
            fb = m;
            if (last < 0)
                fa *= 0.5;
            last = -1;
        }
    }
    c->last = *st;
    *uo = pu + t_ok * nu;
    *vo = pv + t_ok * nv;
    return 1;
}

static void fill_point(curve *c, double u, double v, const vf_steady *st, double ds,
                       vf_kc_event ev, vf_kc_point *pt)
{
    memset(pt, 0, sizeof *pt);
    vf_params q = c->p;
    set_x(c, &q, u);
    pt->omega_rad_s = q.omega_rad_s;
    pt->b_n_s_per_m = q.b_n_s_per_m;
    pt->k_c_n_per_m = pow(10.0, DECADES * v);
    pt->step = ds;
    pt->solves = c->solves;
    pt->event = ev;
    pt->status = VF_OK;
    pt->at_kc = *st;
    c->solves = 0;
}

/* vf_kc at u (the ends of the curve): 1 if k_c was found */
static int kc_point(curve *c, double u, const vf_kc *near, vf_kc *kc)
{
    vf_params q = c->p;
    set_x(c, &q, u);
    c->solves++;
    return vf_kc_compute_from(c->ws, &q, c->o, near, kc) == VF_OK && isfinite(kc->k_c_n_per_m) &&
           kc->k_c_n_per_m > 0.0;
}

/* no stiffness stays attached: the side of the push onset without k_c */
static int none_permissible(vf_status s)
{
    return s == VF_ERR_NO_PERMISSIBLE_K || s == VF_ERR_BELOW_ONSET;
}

/* the first point: k_c at lo, or at the push onset found by bisection
 * between u_none (no k_c) and the first u with one. *why: VF_OK if no
 * stiffness stays attached just below the first point, else the status
 * that left it undecided there (the steady solve at the tiny k_c near the
 * push onset can fail to converge). */
static vf_status first_point(curve *c, double u_none, vf_status none_why, vf_kc *k0, double *u0,
                             vf_kc_event *ev, vf_status *why)
{
    *ev = VF_KC_EV_START;
    *u0 = 0.0;
    *why = VF_OK;
    if (none_why == VF_OK) {
        if (kc_point(c, 0.0, NULL, k0))
            return VF_OK;
        if (!none_permissible(k0->status) && !undecided(k0->status))
            return k0->status != VF_OK ? k0->status : VF_ERR_NOT_CONVERGED;
        none_why = k0->status;
    }
    *ev = VF_KC_EV_ONSET;
    static const double frac[] = {1e-3, 1e-2, 0.1, 0.3, 0.6, 1.0};
    double u_ok = NAN;
    for (size_t i = 0; i < sizeof frac / sizeof frac[0]; ++i) {
        const double u = u_none + frac[i] * (1.0 - u_none);
        if (kc_point(c, u, NULL, k0)) {
            u_ok = u;
            break;
        }
        if (!none_permissible(k0->status) && !undecided(k0->status))
            return k0->status != VF_OK ? k0->status : VF_ERR_NOT_CONVERGED;
        u_none = u;
        none_why = k0->status;
    }
    if (isnan(u_ok))
        return none_permissible(none_why) ? VF_ERR_NO_PERMISSIBLE_K : none_why;
    vf_kc near = *k0, k;
    while (u_ok - u_none > U_TOL) {
        const double u = 0.5 * (u_none + u_ok);
        if (kc_point(c, u, &near, &k)) {
            u_ok = u;
            near = k;
        } else if (none_permissible(k.status) || undecided(k.status)) {
            u_none = u;
            none_why = k.status;
        } else {
            return k.status != VF_OK ? k.status : VF_ERR_NOT_CONVERGED;
        }
    }
    *k0 = near;
    *u0 = u_ok;
    *why = none_permissible(none_why) ? VF_OK : none_why;
    return VF_OK;
}

static vf_status stop_at(curve *c, double u, double v, const vf_steady *st, double ds,
                         vf_status why)
{
    vf_kc_point pt;
    fill_point(c, u, v, st, ds, VF_KC_EV_STOPPED, &pt);
    pt.status = why != VF_OK ? why : VF_ERR_NOT_CONVERGED;
    return emit(c, &pt) ? VF_ERR_NO_MEMORY : pt.status;
}

/* The curve dives towards k = 0 (along b: the damper's force alone pulls
 * the contact open): k_c falls to 0 at some u past the last point.
 * Bracket it between the last point (k_c found) and the first u where no
 * stiffness stays attached, bisect it to U_TOL and end the curve there.
 * 0 if no such u was found before hi (the caller goes on tracing). */
static int dive_to_zero(curve *c, double u, double v, vf_status *rc)
{
    vf_kc near = {VF_OK, pow(10.0, DECADES * v), VF_OK, c->last, NAN}, k;
    double u_ok = u, u_none = NAN;
    vf_status none_why = VF_OK;
    for (double f = 1e-6; f <= 1.0; f *= 10.0) {
        const double uu = u + f * (1.0 - u);
        if (kc_point(c, uu, &near, &k)) {
            u_ok = uu;
            near = k;
            continue;
        }
        if (!none_permissible(k.status) && !undecided(k.status))
            break;
        u_none = uu;
        none_why = k.status;
        break;
    }
    if (isnan(u_none)) {
        c->last = near.at_kc;
        return 0;
    }
    while (u_none - u_ok > U_TOL) {
        const double uu = 0.5 * (u_none + u_ok);
        if (kc_point(c, uu, &near, &k)) {
            u_ok = uu;
            near = k;
        } else if (none_permissible(k.status) || undecided(k.status)) {
            u_none = uu;
            none_why = k.status;
        } else {
            *rc = stop_at(c, u_ok, log10(near.k_c_n_per_m) / DECADES, &near.at_kc, 0.0,
                          k.status);
            return 1;
        }
    }
    const vf_status why = none_permissible(none_why) ? VF_OK : none_why;
    if (u_ok == u && c->npts > 0) {
        /* the last point is the end */
        c->pts[c->npts - 1].event = VF_KC_EV_ZERO;
        c->pts[c->npts - 1].status = why;
        *rc = VF_OK;
        return 1;
    }
    vf_kc_point pt;
    fill_point(c, u_ok, log10(near.k_c_n_per_m) / DECADES, &near.at_kc, u_ok - u, VF_KC_EV_ZERO,
               &pt);
    pt.status = why;
    *rc = emit(c, &pt) ? VF_ERR_NO_MEMORY : VF_OK;
    return 1;
}

static vf_status trace(curve *c0, double onset);

vf_status vf_kc_curve(vf_steady_workspace *ws, const vf_params *p0, const vf_steady_options *o,
                      vf_kc_axis axis, double lo, double hi, vf_kc_curve_fn cb, void *user)
{
    if (!(isfinite(lo) && isfinite(hi) && lo < hi) ||
        (axis != VF_KC_ALONG_OMEGA && axis != VF_KC_ALONG_B))
        return VF_ERR_INVALID_INPUT;
    if (axis == VF_KC_ALONG_OMEGA ? !(lo > 0.0) : !(lo >= 0.0))
        return VF_ERR_INVALID_INPUT;
    vf_params p = *p0;
    p.k_n_per_m = 1.0;
    if (axis == VF_KC_ALONG_OMEGA)
        p.omega_rad_s = hi;
    else
        p.b_n_s_per_m = hi;
    vf_status rc = vf_params_validate(&p, VF_PARAM_ALL, NULL);
    if (rc != VF_OK)
        return rc;
    const double onset = vf_steady_onset_rad_s(ws, &p);
    if (!(p.omega_rad_s > onset))
        return VF_ERR_BELOW_ONSET;
    curve c;
    memset(&c, 0, sizeof c);
    c.ws = ws;
    c.o = o;
    c.p = p;
    c.axis = axis;
    c.log_x = axis != VF_KC_ALONG_B ? 0 : (lo > 0.0 ? 1 : 2);
    c.rev = axis == VF_KC_ALONG_OMEGA;
    c.lo = lo;
    c.hi = hi;
    c.why = VF_OK;
    rc = trace(&c, onset);
    /* traced from hi down, a shape change is flagged on the first point of
     * the new shape in the order traced: in order of x that point holds
     * the old shape, so the flag moves to its neighbour below in x, the
     * first point of the other shape there */
    if (c.rev)
        for (size_t j = 1; j < c.npts; ++j)
            if (c.pts[j].event == VF_KC_EV_SHAPE) {
                c.pts[j].event = VF_KC_EV_NONE;
                if (c.pts[j - 1].event == VF_KC_EV_NONE)
                    c.pts[j - 1].event = VF_KC_EV_SHAPE;
            }
    /* hand the points over in order of x, the events named for it */
    for (size_t i = 0; i < c.npts; ++i) {
        vf_kc_point *pt = &c.pts[c.rev ? c.npts - 1 - i : i];
        if (c.rev)
            pt->event = pt->event == VF_KC_EV_START  ? VF_KC_EV_END
                        : pt->event == VF_KC_EV_END  ? VF_KC_EV_START
                        : pt->event == VF_KC_EV_ZERO ? VF_KC_EV_ONSET
                                                     : pt->event;
        if (cb && cb(user, pt)) {
            rc = VF_ERR_INTERRUPTED;
            break;
        }
    }
    free(c.pts);
    return rc;
}

/* v at k0 and the unit tangent from a second k_c close by (further on if
 * it cannot be decided there) */
static vf_status start_tangent(curve *c, double u, const vf_kc *k0, double *v, double *tu,
                               double *tv)
{
    vf_kc k1;
    double u1 = NAN;
    for (double f = 1e-3; f <= 0.2 && isnan(u1); f *= 4.0) {
        if (kc_point(c, u + f * (1.0 - u), k0, &k1) && isfinite(k1.k_c_n_per_m))
            u1 = u + f * (1.0 - u);
        else if (!undecided(k1.status))
            break;
    }
    if (isnan(u1))
        return k1.status != VF_OK ? k1.status : VF_ERR_NO_PERMISSIBLE_K;
    *v = log10(k0->k_c_n_per_m) / DECADES;
    *tu = u1 - u;
    *tv = log10(k1.k_c_n_per_m / k0->k_c_n_per_m) / DECADES;
    const double tn = hypot(*tu, *tv);
    *tu /= tn;
    *tv /= tn;
    return VF_OK;
}

/* Past a fold: k_c from vf_kc a little further on, where the band that
 * closed no longer bounds it. VF_OK (*u, *k moved there), VF_KC_JUMP_INF
 * (no finite k_c there), or the status of the search. */
#define VF_KC_JUMP_INF ((vf_status)1)
static vf_status jump(curve *c, double *u, vf_kc *k)
{
    for (double f = 1e-6; f <= 1e-2; f *= 10.0) {
        const double uu = *u + f * (1.0 - *u);
        if (kc_point(c, uu, NULL, k)) {
            *u = uu;
            if (!isfinite(k->k_c_n_per_m) || DECADES * log10(k->k_c_n_per_m) > K_INF_DECADES)
                return VF_KC_JUMP_INF;
            return VF_OK;
        }
        if (!undecided(k->status))
            return k->status != VF_OK ? k->status : VF_ERR_NOT_CONVERGED;
    }
    return k->status != VF_OK ? k->status : VF_ERR_NOT_CONVERGED;
}

/* where the trace stands: the last point, its tangent, the next step */
typedef struct {
    double u, v;       /* the last point */
    double tu, tv;     /* the unit tangent there */
    double ds;         /* the next step */
    vf_kc k0;          /* k_c from vf_kc at the start, or past a jump */
    char shape[8 * VF_CYCLE_MAX_PHASES]; /* the last point's cycle_shape */
} walk;

/* the last point: no finite k_c at (u, v) (attached up to 1e9 N/m, as
 * vf_kc), st the state at the largest k tried */
static vf_status end_inf(curve *c, double u, double v, const vf_steady *st, double ds)
{
    vf_kc_point pt;
    fill_point(c, u, v, st, ds, VF_KC_EV_INF, &pt);
    pt.k_c_n_per_m = INFINITY;
    return emit(c, &pt) ? VF_ERR_NO_MEMORY : VF_OK;
}

/* a point from vf_kc (w->k0 at w->u, w->v) that the trace goes on from,
 * event ev, status why: kept, its shape and state the last, the step
 * reset; 0, or -1 out of memory */
static int restart_at(curve *c, walk *w, vf_kc_event ev, vf_status why)
{
    vf_kc_point pt;
    fill_point(c, w->u, w->v, &w->k0.at_kc, 0.0, ev, &pt);
    pt.status = why;
    if (emit(c, &pt))
        return -1;
    memcpy(w->shape, w->k0.at_kc.cycle_shape, sizeof w->shape);
    c->last = w->k0.at_kc;
    w->ds = 0.01;
    return 0;
}

/* the first point (at lo, or at the push onset) and its tangent */
static vf_status trace_start(curve *c, double onset, walk *w)
{
    const int below = !c->rev && c->axis == VF_KC_ALONG_OMEGA && c->lo <= onset;
    vf_kc_event ev;
    vf_status below_why;
    vf_status rc = first_point(c, below ? u_of(c, onset) : 0.0,
                               below ? VF_ERR_BELOW_ONSET : VF_OK, &w->k0, &w->u, &ev,
                               &below_why);
    if (rc != VF_OK)
        return rc;
    rc = start_tangent(c, w->u, &w->k0, &w->v, &w->tu, &w->tv);
    if (rc != VF_OK)
        return rc;
    return restart_at(c, w, ev, below_why) ? VF_ERR_NO_MEMORY : VF_OK;
}

/* the boundary turns back (the tip of a band of detaching k above the
 * permissible range): k_c jumps past it, and the trace goes on from
 * there; 1 if it ends instead (*rc its status) */
static int jump_fold(curve *c, walk *w, const vf_steady *keep, vf_status *rc)
{
    c->pts[c->npts - 1].event = VF_KC_EV_FOLD; /* the last point is the tip */
    vf_status jr = jump(c, &w->u, &w->k0);
    if (jr != VF_OK) {
        if (jr == VF_KC_JUMP_INF)
            *rc = end_inf(c, w->u, K_INF_DECADES / DECADES, &w->k0.at_kc, 0.0);
        else
            *rc = stop_at(c, w->u, w->v, keep, w->ds, jr);
        return 1;
    }
    jr = start_tangent(c, w->u, &w->k0, &w->v, &w->tu, &w->tv);
    if (jr != VF_OK) {
        *rc = stop_at(c, w->u, w->v, keep, w->ds, jr);
        return 1;
    }
    if (restart_at(c, w, VF_KC_EV_JUMP, VF_OK)) {
        *rc = VF_ERR_NO_MEMORY;
        return 1;
    }
    return 0;
}

/* the corrector found no point a step on (c->last back at keep): the
 * dive to k = 0, a shorter step, or the jump past a fold; 1 if the trace
 * ends (*rc its status) */
static int step_failed(curve *c, walk *w, const vf_steady *keep, vf_status *rc)
{
    c->last = *keep;
    /* the corrector fails where the curve dives to k = 0 */
    if ((w->tv < -0.5 || none_permissible(c->why)) && dive_to_zero(c, w->u, w->v, rc))
        return 1;
    c->last = *keep;
    w->ds *= 0.5;
    if (w->ds < 1e-6 && w->tv > 0.5)
        return jump_fold(c, w, keep, rc);
    if (w->ds < 1e-7) {
        *rc = stop_at(c, w->u, w->v, keep, w->ds, c->why);
        return 1;
    }
    return 0;
}

/* the step reached u = 1: the last point, at hi exactly */
static vf_status end_at_hi(curve *c, const walk *w, const vf_steady *keep)
{
    vf_kc near = {VF_OK, pow(10.0, DECADES * w->v), VF_OK, *keep, NAN};
    vf_kc kh;
    if (!kc_point(c, 1.0, &near, &kh)) {
        c->last = *keep;
        vf_status rc = VF_OK;
        if ((none_permissible(kh.status) || undecided(kh.status)) &&
            dive_to_zero(c, w->u, w->v, &rc))
            return rc;
        return stop_at(c, w->u, w->v, keep, w->ds, kh.status);
    }
    vf_kc_point pt;
    fill_point(c, 1.0, log10(kh.k_c_n_per_m) / DECADES, &kh.at_kc, w->ds, VF_KC_EV_END, &pt);
    return emit(c, &pt) ? VF_ERR_NO_MEMORY : VF_OK;
}

/* the corrected point (u1, v1), state st: kept and stepped to, the next
 * step longer where the curve hardly turned, or (c->last back at keep)
 * retried with half the step where it turned too much; 0, or -1 out of
 * memory */
static int advance(curve *c, walk *w, double u1, double v1, const vf_steady *st,
                   const vf_steady *keep)
{
    double t1u = u1 - w->u, t1v = v1 - w->v;
    const double tn = hypot(t1u, t1v);
    t1u /= tn;
    t1v /= tn;
    const double turn = acos(fmin(1.0, w->tu * t1u + w->tv * t1v));
    if (turn > 0.3 && w->ds > 1e-6) {
        /* turned too much for one step: retry from here with less */
        c->last = *keep;
        w->ds *= 0.5;
        return 0;
    }
    const int changed = strcmp(w->shape, st->cycle_shape) != 0;
    memcpy(w->shape, st->cycle_shape, sizeof w->shape);
    vf_kc_point pt;
    fill_point(c, u1, v1, st, w->ds, changed ? VF_KC_EV_SHAPE : VF_KC_EV_NONE, &pt);
    if (emit(c, &pt))
        return -1;
    w->u = u1;
    w->v = v1;
    w->tu = t1u;
    w->tv = t1v;
    if (turn < 0.08)
        w->ds = fmin(1.5 * w->ds, DS_MAX);
    return 0;
}

/* traces from u = 0 to 1 into c->pts */
static vf_status trace(curve *c, double onset)
{
    walk w;
    vf_status rc = trace_start(c, onset, &w);
    if (rc != VF_OK)
        return rc;
    for (long step = 0; step < 100000; ++step) {
        /* as vf_kc: attached up to 1e9 N/m is no finite k_c */
        if (DECADES * w.v > K_INF_DECADES)
            return end_inf(c, w.u, w.v, &c->last, w.ds);
        /* the normal, towards the detached side (larger k) */
        double nu = -w.tv, nv = w.tu;
        if (nv < 0.0) {
            nu = -nu;
            nv = -nv;
        }
        double u1, v1;
        vf_steady st;
        const vf_steady keep = c->last;
        if (!correct(c, w.u + w.ds * w.tu, w.v + w.ds * w.tv, nu, nv, w.ds, &u1, &v1, &st) ||
            !(u1 > w.u)) {
            if (step_failed(c, &w, &keep, &rc))
                return rc;
            continue;
        }
        if (u1 >= 1.0)
            return end_at_hi(c, &w, &keep);
        if (advance(c, &w, u1, v1, &st, &keep))
            return VF_ERR_NO_MEMORY;
    }
    return VF_ERR_NOT_CONVERGED;
}
