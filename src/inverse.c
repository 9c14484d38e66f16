/* inverse.c - k_c (docs/model.md section 5, Fig. 11) and the speed for a target
 * mean force (eq 31, Fig. 15); see inverse.h.
 *
 * k_c: the permissible range is found by continuation in k from a soft
 * manipulator (k = 1 N/m, where the spring force hardly varies and the
 * steady state is certified in the whole speed range above the onset), or
 * from just below a neighbour's k_c, upward (doubling while the
 * attachment margin F_min / F_mean is wide, then in steps of 25 %), each
 * solve warm-started from the previous one, until the certification first
 * fails; then the bracket between the last certified and the first
 * rejected stiffness is closed to 1e-10 by false position on the margin
 * in log k. The margin is smooth across k_c: past it the paper's branch
 * continues with F_min < 0. Since each solve starts from the certified
 * neighbour, it follows the same branch of solutions to the boundary,
 * where the minimum deformation x1 (or, with damping, the minimum of
 * k x + b v) falls to zero.
 *
 * Where the cycle has the paper's shape, that boundary is solved directly
 * (kc_boundary): (22)-(27) plus the tangency of the contact force to zero
 * at its minimum, one square system in the state, k and the angle of the
 * minimum with exact Jacobians (steady_eqs.c), from a neighbour's k_c (a
 * sweep's last point, or the nominal point of an uncertainty study) or
 * from the march once the margin has narrowed. Its root is accepted only
 * as the search itself would end: certified at k_c (1 - 1e-10), and the
 * same branch, continued, detaching at k_c (1 + 1e-10). Otherwise the
 * search above decides.
 *
 * omega for a force: the certified mean force is computed on a grid of
 * speeds between the onset and lift-off (continuation along the grid); the
 * first bracket of the target starts Ceres on the augmented system
 * (22)-(27) + (31) with omega as the seventh unknown, and the result is
 * certified again at the speed found.
 */
#include "vibroforce/inverse.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../solvers/lsq.h"
#include "cycle.h"
#include "root1d.h"
#include "steady_eqs.h"
#include "vibroforce/phase.h"

/* ---- the boundary as one square system ------------------------------- */

typedef struct {
    const vf_params *p;
    double k_ref, theta_pin;
} boundary_ctx;

static int boundary_cb(void *user, const double *z, double *r, double *J)
{
    const boundary_ctx *c = user;
    return vf_kc_residuals8(c->p, c->k_ref, c->theta_pin, z, r, J);
}

/* 1 if g holds a state of the paper's shape (the only one the boundary
 * system is written for) */
static int paper_shape(const vf_steady *g)
{
    return g->nphases == 3 && strcmp(g->cycle_shape, "stick-fwd-rev") == 0 &&
           isfinite(g->x1_m) && isfinite(g->x2_m) && isfinite(g->theta1_rad) &&
           isfinite(g->theta2_rad) && isfinite(g->theta3_rad);
}

/* a warm start at z (the paper's shape) */
static void seed_of(const vf_steady *g, const double z[8], double L, vf_steady *seed)
{
    *seed = *g;
    seed->x1_m = z[0] * L;
    seed->x2_m = z[1] * L;
    seed->x3_m = z[2] * L;
    seed->theta1_rad = z[3];
    seed->theta2_rad = z[4];
    seed->theta3_rad = z[5];
}

/* The motor angle of the minimum of the contact force k x + b v in the
 * reverse slip of g (the paper's shape) at p: 1 if it lies inside the
 * slip, where the boundary's tangency is written. */
static int reverse_force_argmin(const vf_params *p, const vf_steady *g, double *theta)
{
    vf_signal xr, Fr;
    const double tau3 = (g->theta3_rad - g->theta2_rad) / p->omega_rad_s;
    double fmin, fmax, tmin, tmax;
    if (!(tau3 > 0.0) || vf_phase_slip(p, -1, g->theta2_rad, g->x2_m, 0.0, &xr) != VF_OK)
        return 0;
    vf_phase_force_signal(p, &xr, &Fr);
    if (vf_signal_range(&Fr, 0.0, tau3, &fmin, &fmax, &tmin, &tmax) != VF_SIGNAL_OK)
        return 0;
    /* too close to the end to be told from it: where the slip comes to
     * rest, v ~ a (tau - tau3), dF/dt = k v + b a vanishes at tau3 - b/k */
    if (!(tmin < tau3))
        tmin = tau3 - p->b_n_s_per_m / p->k_n_per_m;
    if (!(tmin > 0.0 && tmin < tau3))
        return 0;
    *theta = g->theta2_rad + p->omega_rad_s * tmin;
    return 1;
}

/* k_c from the boundary system, started from g (a state of the paper's
 * shape near the boundary, at p or at a neighbour's parameters) with k at
 * k_guess. Returns 1 with *out filled (status ok) if the root is accepted:
 * the minimum is interior to the reverse slip and a minimum, the branch is
 * certified at k_c (1 - 1e-10) and detaches at k_c (1 + 1e-10), both by
 * warm solves from the root. 0 leaves *out alone: the search decides. */
static int kc_boundary(vf_steady_workspace *ws, const vf_params *p0,
                       const vf_steady_options *o, const vf_steady *g, double k_guess,
                       double theta_min, vf_kc *out)
{
    if (!paper_shape(g) || !(k_guess > 0.0) || !isfinite(k_guess))
        return 0;
    vf_params p = *p0;
    p.k_n_per_m = k_guess;
    const double L = vf_steady_length_scale(&p);
    double z[8] = {g->x1_m / L, g->x2_m / L, g->x3_m / L, g->theta1_rad,
                   g->theta2_rad, g->theta3_rad, 1.0, 0.0};
    const int damped = p.b_n_s_per_m > 0.0;
    if (damped) {
        /* the minimum of the reverse slip's contact force: the neighbour's
         * angle if it has one, else where g has it at p */
        z[7] = theta_min;
        if (!(z[7] > z[4] && z[7] < z[5]) && !reverse_force_argmin(&p, g, &z[7]))
            return 0;
    }
    boundary_ctx ctx = {&p, k_guess, z[7]};
    vf_lsq_options lo;
    lo.max_iterations = 30;
    lo.cost_threshold = 0.5 * 1e-26;
    lo.parameter_tolerance = 1e-15;
    lo.gradient_tolerance = 0.0;
    lo.initial_trust_region_radius = 1e12; /* Gauss-Newton first, as steady.c */
    vf_lsq_summary sum;
    vf_tinyn_solve(vf_steady_workspace_kc_solver(ws), 8, boundary_cb, &ctx, z, &lo, &sum);
    double r[8];
    if (!vf_kc_residuals8(&p, k_guess, z[7], z, r, NULL))
        return 0;
    double n2 = 0.0;
    for (int i = 0; i < 8; ++i)
        n2 += r[i] * r[i];
    const double kc = z[6] * k_guess;
    if (!(n2 <= 1e-22) || !(kc > 0.0) || !(kc < 1e9))
        return 0;
    if (damped) {
        /* an interior minimum: second derivative of F = k x + b v > 0 */
        p.k_n_per_m = kc;
        vf_phase_eval m;
        if (!(z[7] > z[4] && z[7] < z[5]) ||
            vf_phase_evaluate(&p, -1, z[4], L * z[1], z[7], 0, &m) != VF_OK ||
            !(kc * m.a + p.b_n_s_per_m * m.j > 0.0))
            return 0;
    }
    /* the search's own end: certified just below, the branch detaching
     * just above */
    vf_steady seed, below, above;
    seed_of(g, z, L, &seed);
    p.k_n_per_m = kc * (1.0 - 1e-10);
    if (vf_steady_solve_branch(ws, &p, o, &seed, &below) != VF_OK)
        return 0;
    p.k_n_per_m = kc * (1.0 + 1e-10);
    if (vf_steady_solve_branch(ws, &p, o, &seed, &above) != VF_ERR_DETACHES)
        return 0;
    out->status = VF_OK;
    out->k_c_n_per_m = kc * (1.0 - 1e-10);
    out->beyond = VF_ERR_DETACHES;
    out->at_kc = below;
    out->theta_force_min_rad = damped ? z[7] : NAN;
    return 1;
}

/* One step of the k_c search: solve at k from the certified neighbour and
 * move the bracket [k_ok, k_bad] accordingly. Returns 1 if certified. The
 * bad side keeps the attachment margin F_min / F_mean of the root it
 * converged to (the paper's branch continues past k_c with F_min < 0), NaN
 * if it did not converge. */
typedef struct {
    vf_steady_workspace *ws;
    const vf_steady_options *o;
    vf_params p;
    vf_steady ok;
    double k_ok, k_bad, m_ok, m_bad;
    vf_status bad_status;
    int direct_tries; /* boundary solves tried (kc_boundary), at most 2 */
} kc_search;

/* statuses that say the solver could not decide, not what the physics is */
static int undecided(vf_status s)
{
    return s == VF_ERR_NOT_CONVERGED || s == VF_ERR_PRECISION || s == VF_ERR_BUDGET;
}

static double margin_of(const vf_steady *s)
{
    const double m = s->force_min_n / s->force_mean_n;
    return isfinite(m) && s->residual_norm <= 1e-10 ? m : NAN;
}

static int kc_try(kc_search *s, double k)
{
    /* the neighbour's branch first: where it is not certified, its root
     * (if it converged) gives the margin across k_c; a full solve then
     * decides whether any other root is certified at k */
    vf_steady_options warm = *s->o;
    warm.guesses = VF_GUESS_WARM;
    vf_steady trial, cont;
    s->p.k_n_per_m = k;
    if (vf_steady_solve_from(s->ws, &s->p, &warm, &s->ok, &cont) == VF_OK ||
        vf_steady_solve_from(s->ws, &s->p, s->o, &s->ok, &trial) == VF_OK) {
        s->k_ok = k;
        s->ok = cont.status == VF_OK ? cont : trial;
        s->m_ok = margin_of(&s->ok);
        return 1;
    }
    s->k_bad = k;
    s->bad_status = trial.status;
    s->m_bad = margin_of(&cont);
    return 0;
}

/* Attached up to the search's ceiling of 1e9 N/m (also where the first
 * rejected k lies beyond it: the search does not look there): no finite
 * k_c */
static vf_status no_finite_kc(const kc_search *ks, vf_kc *out)
{
    out->k_c_n_per_m = INFINITY;
    out->at_kc = ks->ok;
    return out->status = VF_OK;
}

/* The largest certified k: march up from the certified start (doubling
 * while the margin F_min / F_mean is wide, 25 % steps once it narrows),
 * then close the bracket to 1e-10 by false position on the margin in log k
 * (Illinois) where the bad side converged to the continued branch, else
 * by bisection. */
static vf_status kc_search_run(kc_search *ks, vf_kc *out)
{
    double k_prev = NAN, m_prev = NAN;
    for (;;) {
        if (!(ks->k_ok < 1e9))
            break;
        /* double while the margin is wide; where it narrows, aim a little
         * past where the last two margins extrapolate to zero (log k) */
        double step = log(ks->m_ok > 0.5 ? 2.0 : 1.25);
        if (isfinite(m_prev) && isfinite(ks->m_ok) && m_prev > ks->m_ok && ks->m_ok > 0.0) {
            const double d = (log(ks->k_ok) - log(k_prev)) * ks->m_ok / (m_prev - ks->m_ok);
            step = fmin(log(2.0), fmax(1.1 * d, 1e-6));
        }
        /* a narrow margin: the boundary is near, solve for it directly
         * from here, aimed where the margins extrapolate to zero */
        if (ks->direct_tries == 0 && isfinite(ks->m_ok) && ks->m_ok < 0.5) {
            ks->direct_tries++;
            double aim = ks->k_ok;
            if (isfinite(m_prev) && m_prev > ks->m_ok && ks->m_ok > 0.0)
                aim *= exp(fmin((log(ks->k_ok) - log(k_prev)) * ks->m_ok / (m_prev - ks->m_ok),
                                log(4.0)));
            if (kc_boundary(ks->ws, &ks->p, ks->o, &ks->ok, aim, NAN, out))
                return VF_OK;
        }
        k_prev = ks->k_ok;
        m_prev = ks->m_ok;
        if (!kc_try(ks, ks->k_ok * exp(step)))
            break;
    }
    if (isnan(ks->k_bad))
        return no_finite_kc(ks, out);
    /* Illinois false position on the margin in log k: the end that stays
     * twice in a row has its value halved; bisection where the margin is
     * not known on both sides */
    double fa = ks->m_ok, fb = ks->m_bad;
    if (ks->direct_tries < 2 && isfinite(fa) && isfinite(fb) && fa > 0.0 && fb <= 0.0) {
        /* the bracket's false-position estimate starts the boundary solve */
        ks->direct_tries++;
        const double a = log(ks->k_ok), b = log(ks->k_bad);
        if (kc_boundary(ks->ws, &ks->p, ks->o, &ks->ok, exp(a + (b - a) * fa / (fa - fb)), NAN,
                        out))
            return VF_OK;
    }
    int last = 0; /* +1: the last step moved the certified end, -1 the other */
    for (int it = 0; it < 200 && ks->k_bad / ks->k_ok - 1.0 > 1e-10; ++it) {
        const double a = log(ks->k_ok), b = log(ks->k_bad);
        double x = 0.5 * (a + b);
        if (isfinite(fa) && isfinite(fb) && fa > 0.0 && fb <= 0.0) {
            x = a + (b - a) * fa / (fa - fb);
            const double lo = a + 1e-4 * (b - a), hi = b - 1e-4 * (b - a);
            x = x < lo ? lo : (x > hi ? hi : x);
        }
        if (kc_try(ks, exp(x))) {
            fa = ks->m_ok;
            if (last > 0)
                fb *= 0.5;
            last = 1;
        } else {
            fb = ks->m_bad;
            if (last < 0)
                fa *= 0.5;
            last = -1;
        }
    }
    if (!(ks->k_ok < 1e9))
        return no_finite_kc(ks, out); /* the bracket closed above the ceiling */
    out->k_c_n_per_m = ks->k_ok;
    out->beyond = ks->bad_status;
    out->at_kc = ks->ok;
    vf_params q = ks->p;
    q.k_n_per_m = ks->k_ok;
    if (!(q.b_n_s_per_m > 0.0) || !paper_shape(&ks->ok) ||
        !reverse_force_argmin(&q, &ks->ok, &out->theta_force_min_rad))
        out->theta_force_min_rad = NAN;
    /* just above the bracket the solver must have said why: a failure to
     * decide there is not a boundary */
    if (undecided(ks->bad_status)) {
        out->k_c_n_per_m = NAN;
        return out->status = ks->bad_status;
    }
    return out->status = VF_OK;
}

/* what a failed k_c leaves (README: errors and outputs): no certified
 * state, and no check beyond a k_c that was not found */
static vf_status kc_done(vf_kc *out, double omega)
{
    if (out->status != VF_OK) {
        vf_steady_clear(&out->at_kc, omega);
        out->at_kc.status = out->status;
        if (out->beyond == VF_OK)
            out->beyond = out->status;
    }
    return out->status;
}

static vf_status kc_compute_from(vf_steady_workspace *ws, const vf_params *p0,
                                 const vf_steady_options *o, const vf_kc *near, vf_kc *out);

vf_status vf_kc_compute_from(vf_steady_workspace *ws, const vf_params *p0,
                             const vf_steady_options *o, const vf_kc *near, vf_kc *out)
{
    out->status = kc_compute_from(ws, p0, o, near, out);
    return kc_done(out, p0->omega_rad_s);
}

static vf_status kc_compute_from(vf_steady_workspace *ws, const vf_params *p0,
                                 const vf_steady_options *o, const vf_kc *near, vf_kc *out)
{
    memset(out, 0, sizeof *out);
    out->k_c_n_per_m = NAN;
    out->theta_force_min_rad = NAN;
    out->beyond = VF_OK;
    vf_params p = *p0;
    p.k_n_per_m = 1.0;
    vf_status rc = vf_params_validate(&p, VF_PARAM_ALL, NULL);
    if (rc != VF_OK)
        return out->status = rc;
    kc_search ks = {ws, o, p, {0}, 1.0, NAN, NAN, NAN, VF_OK, 0};
    const int have_near = near && near->status == VF_OK && isfinite(near->k_c_n_per_m) &&
                          near->at_kc.status == VF_OK;
    /* a neighbour's k_c (the next speed or damping of a sweep, or the
     * nominal point of an uncertainty study): its boundary, continued to
     * here. A certified push at k_c needs no onset test, as in
     * vf_steady_solve: the onset only names why nothing certifies (and
     * costs a root search per friction law, which an uncertainty study
     * changes at every sample) */
    if (have_near && kc_boundary(ws, &ks.p, o, &near->at_kc, near->k_c_n_per_m,
                                 near->theta_force_min_rad, out))
        return VF_OK;
    if (!(p.omega_rad_s > vf_steady_onset_rad_s(ws, &p)))
        return out->status = VF_ERR_BELOW_ONSET;
    if (have_near) {
        /* else its state continued to a softer spring here (the k_c here
         * may lie well below the neighbour's), and the search from there */
        vf_steady_options warm = *o;
        warm.guesses = VF_GUESS_WARM;
        for (double f = 0.8; f > 0.05; f *= 0.5) {
            ks.p.k_n_per_m = f * near->k_c_n_per_m;
            if (vf_steady_solve_from(ws, &ks.p, &warm, &near->at_kc, &ks.ok) == VF_OK) {
                ks.k_ok = ks.p.k_n_per_m;
                ks.m_ok = margin_of(&ks.ok);
                return kc_search_run(&ks, out);
            }
        }
        ks.p.k_n_per_m = 1.0;
    }
    /* a soft start that is certified: k = 1 N/m, then down by decades to
     * 1e-6 N/m. The last physical verdict on the way down (detaches, a
     * static push) stands when the softest tries are undecided: with
     * strong damping the ripple b v outgrows the mean force at every k,
     * and below 1e-3 N/m the equations lose their conditioning before
     * they lose the verdict */
    vf_status verdict = VF_OK;
    rc = vf_steady_solve(ws, &ks.p, o, &ks.ok);
    if (rc != VF_OK && !undecided(rc))
        verdict = rc;
    for (int i = 0; rc != VF_OK && i < 6; ++i) {
        ks.k_ok /= 10.0;
        ks.p.k_n_per_m = ks.k_ok;
        rc = vf_steady_solve(ws, &ks.p, o, &ks.ok);
        if (rc != VF_OK && !undecided(rc))
            verdict = rc;
    }
    if (undecided(rc) && verdict != VF_OK)
        rc = verdict;
    if (rc == VF_ERR_STATIC_PUSH)
        return out->status = rc; /* static for every k: no k_c to find */
    if (undecided(rc))
        return out->status = rc; /* not a proof that nothing stays attached */
    if (rc != VF_OK) {
        out->beyond = rc;
        return out->status = VF_ERR_NO_PERMISSIBLE_K;
    }
    ks.m_ok = margin_of(&ks.ok);
    return kc_search_run(&ks, out);
}

vf_status vf_kc_compute(vf_steady_workspace *ws, const vf_params *p,
                        const vf_steady_options *o, vf_kc *out)
{
    return vf_kc_compute_from(ws, p, o, NULL, out);
}

static vf_status kc_from_state(vf_steady_workspace *ws, const vf_params *p,
                               const vf_steady_options *o, const vf_steady *ok, vf_kc *out);

vf_status vf_kc_from_state(vf_steady_workspace *ws, const vf_params *p,
                           const vf_steady_options *o, const vf_steady *ok, vf_kc *out)
{
    out->status = kc_from_state(ws, p, o, ok, out);
    return kc_done(out, p->omega_rad_s);
}

static vf_status kc_from_state(vf_steady_workspace *ws, const vf_params *p,
                               const vf_steady_options *o, const vf_steady *ok, vf_kc *out)
{
    memset(out, 0, sizeof *out);
    out->k_c_n_per_m = NAN;
    out->theta_force_min_rad = NAN;
    out->beyond = VF_OK;
    if (ok->status != VF_OK)
        return out->status = VF_ERR_INVALID_INPUT;
    kc_search ks = {ws, o, *p, *ok, p->k_n_per_m, NAN, margin_of(ok), NAN, VF_OK, 0};
    return kc_search_run(&ks, out);
}

typedef struct {
    const vf_params *p;
    double F, wref;
} aug_ctx;

static int aug_cb(void *user, const double *z, double *r, double *J)
{
    const aug_ctx *c = user;
    return vf_steady_residuals7(c->p, c->F, c->wref, z, r, J);
}

/* Certified solves along omega, each continued from the last certified one:
 * the "branch" that a speed's neighbour belongs to. */
typedef struct {
    vf_steady_workspace *ws;
    const vf_steady_options *o;
    vf_params p;
    vf_steady last; /* the last certified state */
    double F;       /* the target */
} walk;

static vf_status walk_to(walk *wk, double omega, vf_steady *out)
{
    wk->p.omega_rad_s = omega;
    const vf_status rc = vf_steady_solve_from(wk->ws, &wk->p, wk->o, &wk->last, out);
    if (rc == VF_OK)
        wk->last = *out;
    return rc;
}

/* The lowest certified speed of the branch of `ok` (at w_ok) above the
 * uncertified speed w_bad < w_ok, by bisection to 1e-12 relative with
 * every solve continued from the certified side. */
static void branch_edge(walk *wk, double w_bad, double w_ok, const vf_steady *ok,
                        double *w_edge, vf_steady *edge)
{
    wk->last = *ok;
    *edge = *ok;
    for (int it = 0; it < 60 && w_ok - w_bad > 1e-12 * w_ok; ++it) {
        const double w = 0.5 * (w_bad + w_ok);
        vf_steady t;
        if (walk_to(wk, w, &t) == VF_OK) {
            w_ok = w;
            *edge = t;
        } else {
            w_bad = w;
            wk->last = *edge;
        }
    }
    *w_edge = w_ok;
}

typedef struct {
    walk *wk;
    double F;
    int evals; /* Brent's evaluations: the solve's iteration count */
} force_ctx;

/* F_mean(omega) - F on a certified branch; NaN off it */
static double force_gap(double w, void *user)
{
    force_ctx *c = user;
    c->evals++;
    vf_steady t;
    if (walk_to(c->wk, w, &t) != VF_OK)
        return NAN;
    return t.force_mean_n - c->F;
}

/* The speed in [wa, wb] (a certified branch, F between its ends) with mean
 * force F: eq 31 added to (22)-(27) with omega as the seventh unknown for
 * the paper's shape, else (or if that does not certify) Brent's method on
 * the certified mean force, each solve continued along the branch. */
static vf_status solve_bracket(walk *wk, double wa, const vf_steady *a, double wb,
                               const vf_steady *b, vf_omega_result *out)
{
    const double F = wk->F;
    const double fr = (F - a->force_mean_n) / (b->force_mean_n - a->force_mean_n);
    const vf_steady *g = fr < 0.5 ? a : b;
    vf_params q = wk->p;
    const double L = vf_steady_length_scale(&q), wref = g->omega_rad_s;
    if (g->nphases == 3 && strcmp(g->cycle_shape, "stick-fwd-rev") == 0) {
        double z[7] = {g->x1_m / L, g->x2_m / L, g->x3_m / L, g->theta1_rad,
                       g->theta2_rad, g->theta3_rad, (wa + fr * (wb - wa)) / wref};
        aug_ctx ctx = {&q, F, wref};
        vf_lsq_options lo_;
        lo_.max_iterations = 100;
        lo_.cost_threshold = 0.0;
        lo_.parameter_tolerance = 1e-15;
        lo_.gradient_tolerance = 1e-30;
        lo_.initial_trust_region_radius = 1e8;
        vf_lsq_summary sum;
        vf_ceres_solve(7, aug_cb, &ctx, z, &lo_, &sum);
        out->iterations = sum.iterations;
        q.omega_rad_s = z[6] * wref;
        const double xs[3] = {z[0] * L, z[1] * L, z[2] * L}, ths[3] = {z[3], z[4], z[5]};
        vf_steady_certify(&q, wk->o, xs, ths, &out->state);
        out->state.iterations = sum.iterations;
        if (out->state.status == VF_OK && fabs(out->state.force_mean_n / F - 1.0) <= 1e-9 &&
            q.omega_rad_s >= wa * (1.0 - 1e-12) && q.omega_rad_s <= wb * (1.0 + 1e-12)) {
            /* the stability and error estimate of that state */
            vf_steady t;
            wk->last = out->state;
            if (walk_to(wk, q.omega_rad_s, &t) == VF_OK && t.nphases == 3) {
                out->state.return_map_slope = t.return_map_slope;
                out->state.stability = t.stability;
                out->state.x1_rel_error_est = t.x1_rel_error_est;
            }
            out->omega_rad_s = q.omega_rad_s;
            return out->status = VF_OK;
        }
    }
    force_ctx fc = {wk, F, 0};
    wk->last = *a;
    double w;
    const int rc = vf_brent(force_gap, &fc, wa, wb, a->force_mean_n - F, b->force_mean_n - F,
                            1e-13, 0.0, 100, &w);
    if (rc != 0 && rc != -2)
        return out->status = VF_ERR_NOT_CONVERGED;
    vf_steady t;
    if (walk_to(wk, w, &t) != VF_OK || !(fabs(t.force_mean_n / F - 1.0) <= 1e-9))
        return out->status = VF_ERR_NOT_CONVERGED;
    out->state = t;
    out->omega_rad_s = w;
    out->iterations = fc.evals;
    return out->status = VF_OK;
}

vf_status vf_omega_scan_compute(vf_steady_workspace *ws, const vf_params *p,
                                const vf_steady_options *o, vf_omega_scan *scan)
{
    scan->p = *p;
    scan->n = 0;
    scan->onset_rad_s = NAN;
    vf_params q = *p;
    q.omega_rad_s = 0.5 * vf_omega_liftoff_rad_s(p);
    vf_status rc = vf_params_validate(&q, VF_PARAM_ALL, NULL);
    if (rc != VF_OK)
        return rc;
    const double lo = vf_steady_onset_rad_s(ws, &q), hi = vf_omega_liftoff_rad_s(&q);
    if (!(lo < hi))
        return VF_ERR_NO_LOCOMOTION;
    scan->onset_rad_s = lo;
    const int n = VF_OMEGA_SCAN_N;
    vf_steady prev;
    int have = 0;
    for (int i = 0; i < n; ++i) {
        /* denser near the onset, where the force rises fastest */
        const double u = (i + 0.5) / n;
        q.omega_rad_s = lo + (hi - lo) * u * u * (3.0 - 2.0 * u) * 0.999 + (hi - lo) * 1e-6;
        scan->omega_rad_s[i] = q.omega_rad_s;
        vf_steady *s = &scan->state[i];
        if (have)
            vf_steady_solve_from(ws, &q, o, &prev, s);
        else
            vf_steady_solve(ws, &q, o, s);
        if (s->status == VF_OK) {
            prev = *s;
            have = 1;
        }
    }
    scan->n = n;
    /* the lower edge of every branch that starts between scan points */
    walk wk = {ws, o, q, scan->state[0], 0.0};
    for (int i = 0; i < n; ++i) {
        scan->edge_rad_s[i] = NAN;
        if (scan->state[i].status != VF_OK || (i > 0 && scan->state[i - 1].status == VF_OK))
            continue;
        wk.p = q;
        const double below = i > 0 ? scan->omega_rad_s[i - 1] : lo;
        branch_edge(&wk, below, scan->omega_rad_s[i], &scan->state[i], &scan->edge_rad_s[i],
                    &scan->edge[i]);
    }
    return VF_OK;
}

static vf_status omega_for_force(vf_steady_workspace *ws, const vf_omega_scan *scan,
                                 const vf_steady_options *o, double F, vf_omega_result *out);

vf_status vf_omega_for_force(vf_steady_workspace *ws, const vf_omega_scan *scan,
                             const vf_steady_options *o, double F,
                             vf_omega_result *out)
{
    out->status = omega_for_force(ws, scan, o, F, out);
    if (out->status != VF_OK) { /* no state is a result (README: errors and outputs) */
        vf_steady_clear(&out->state, out->omega_rad_s);
        out->state.status = out->status;
    }
    return out->status;
}

static vf_status omega_for_force(vf_steady_workspace *ws, const vf_omega_scan *scan,
                                 const vf_steady_options *o, double F, vf_omega_result *out)
{
    memset(out, 0, sizeof *out);
    out->omega_rad_s = NAN;
    out->state.status = VF_ERR_NOT_CONVERGED;
    if (!(F > 0.0) || !isfinite(F) || scan->n < 2)
        return out->status = VF_ERR_INVALID_INPUT;
    walk wk = {ws, o, scan->p, scan->state[0], F};
    double fmax = -INFINITY;
    int any_ok = 0;
    for (int i = 0; i < scan->n; ++i)
        if (scan->state[i].status == VF_OK) {
            fmax = fmax > scan->state[i].force_mean_n ? fmax : scan->state[i].force_mean_n;
            any_ok = 1;
        }
    if (!any_ok) {
        /* a verdict only where the scan's own statuses are one: every speed
         * detaches (or gives a static push); else the first status that is
         * not (a failure to decide is not a proof) */
        vf_status why = VF_ERR_DETACHES;
        for (int i = 0; i < scan->n; ++i) {
            const vf_status si = scan->state[i].status;
            if (si == VF_ERR_STATIC_PUSH && why == VF_ERR_DETACHES)
                why = si;
            else if (si != VF_ERR_DETACHES && si != VF_ERR_STATIC_PUSH &&
                     si != VF_ERR_BELOW_ONSET) {
                why = si;
                break;
            }
        }
        return out->status = why;
    }
    /* Walk up the scan. Each run of certified speeds is a branch; its
     * lowest certified speed is the scan's edge (between scan points) or
     * the previous scan point; the target is looked for from there up. */
    double w_low = NAN; /* the lowest certified speed of any branch */
    vf_status below_low = VF_ERR_DETACHES; /* the status just below it */
    for (int i = 0; i < scan->n; ++i) {
        const vf_steady *s = &scan->state[i];
        const double w = scan->omega_rad_s[i];
        if (s->status != VF_OK)
            continue;
        double wa;
        const vf_steady *a;
        if (i > 0 && scan->state[i - 1].status == VF_OK) {
            wa = scan->omega_rad_s[i - 1];
            a = &scan->state[i - 1];
        } else {
            wa = scan->edge_rad_s[i];
            a = &scan->edge[i];
            if (isnan(w_low) || wa < w_low) {
                w_low = wa;
                below_low = i > 0 ? scan->state[i - 1].status : VF_ERR_BELOW_ONSET;
            }
        }
        if ((a->force_mean_n - F) * (s->force_mean_n - F) <= 0.0 && a->status == VF_OK)
            return solve_bracket(&wk, wa, a, w, s, out);
    }
    if (F > fmax)
        return out->status = VF_ERR_FORCE_UNREACHABLE;
    /* F lies below the force at the lower edge of every branch: lower
     * speeds give no certified push. At the onset itself that is the
     * onset's doing; above it, the manipulator is past k_c there. */
    if (!isnan(w_low) && w_low <= scan->onset_rad_s * (1.0 + 1e-9))
        return out->status = VF_ERR_FORCE_BELOW_ONSET;
    /* below the lowest branch the push is static: F is the force a static
     * push ends at, at a lower speed (the caller can say which) */
    if (below_low == VF_ERR_STATIC_PUSH)
        return out->status = VF_ERR_STATIC_PUSH;
    return out->status = VF_ERR_DETACHES;
}

/* ---- the permissible stiffness for a target force ---------------------------- */

/* the speed for F at stiffness k, and k_c there (with_kc) */
static void k_point(vf_steady_workspace *ws, const vf_params *p0, const vf_steady_options *o,
                    double force_n, double k, int with_kc, vf_omega_scan *scan,
                    vf_k_for_force_point *pt)
{
    vf_params p = *p0;
    p.k_n_per_m = k;
    pt->k_n_per_m = k;
    pt->omega_rad_s = pt->k_c_n_per_m = pt->ripple = NAN;
    vf_omega_result r;
    vf_status st = vf_omega_scan_compute(ws, &p, o, scan);
    if (st == VF_OK)
        st = vf_omega_for_force(ws, scan, o, force_n, &r);
    pt->status = st;
    if (st != VF_OK)
        return;
    pt->omega_rad_s = r.omega_rad_s;
    pt->ripple = r.state.ripple;
    if (with_kc) {
        vf_kc kc;
        p.omega_rad_s = r.omega_rad_s;
        if (vf_kc_compute(ws, &p, o, &kc) == VF_OK)
            pt->k_c_n_per_m = kc.k_c_n_per_m;
    }
}

/* bisection in log k between a (inside: pred true) and b (outside) */
static double k_edge(vf_steady_workspace *ws, const vf_params *p, const vf_steady_options *o,
                     double force_n, double max_ripple, vf_omega_scan *scan, double a, double b,
                     vf_k_for_force_point *at_a, vf_status *beyond)
{
    while (fabs(log(b / a)) > 1e-6) {
        const double m = sqrt(a * b);
        vf_k_for_force_point pt;
        k_point(ws, p, o, force_n, m, 0, scan, &pt);
        const int in = pt.status == VF_OK && (!(max_ripple > 0.0) || pt.ripple <= max_ripple);
        if (in) {
            a = m;
        } else {
            b = m;
            if (beyond)
                *beyond = pt.status;
        }
    }
    k_point(ws, p, o, force_n, a, 1, scan, at_a);
    return a;
}

vf_status vf_k_range_for_force(vf_steady_workspace *ws, const vf_params *p,
                               const vf_steady_options *o, double force_n, double max_ripple,
                               vf_k_for_force *out)
{
    memset(out, 0, sizeof *out);
    out->force_n = force_n;
    out->max_ripple = max_ripple;
    out->k_lo_n_per_m = out->k_hi_n_per_m = NAN;
    out->k_ripple_lo_n_per_m = out->k_ripple_hi_n_per_m = NAN;
    out->status = VF_ERR_INVALID_INPUT;
    if (!(force_n > 0.0) || !isfinite(force_n) || !(max_ripple > 0.0 || isnan(max_ripple)))
        return out->status;
    vf_omega_scan *scan = malloc(sizeof *scan);
    if (!scan)
        return out->status = VF_ERR_NO_MEMORY;
    out->n = VF_K_FOR_FORCE_N;
    int first = -1, last = -1, unreachable = 0;
    vf_status seen = VF_ERR_FORCE_UNREACHABLE;
    for (int i = 0; i < out->n; ++i) {
        const double k = pow(10.0, -1.0 + 0.25 * i);
        k_point(ws, p, o, force_n, k, 1, scan, &out->pt[i]);
        const vf_status st = out->pt[i].status;
        if (st == VF_ERR_INVALID_INPUT || st == VF_ERR_LIFTOFF || st == VF_ERR_NO_MEMORY) {
            free(scan);
            return out->status = st;
        }
        if (st == VF_OK && first < 0)
            first = i;
        if (st == VF_OK && first >= 0 && (last == i - 1 || last < 0))
            last = i;
        if (st != VF_OK && first < 0)
            seen = st;
        unreachable |= st == VF_ERR_FORCE_UNREACHABLE;
    }
    if (first < 0) {
        /* no k pushes F: where some k stays attached but falls short the
         * force is out of reach, whatever the stiffer k (which detach) say */
        free(scan);
        return out->status = unreachable ? VF_ERR_FORCE_UNREACHABLE : seen;
    }
    out->lo_open = first == 0;
    out->hi_open = last == out->n - 1;
    out->beyond_hi = VF_OK;
    if (out->lo_open) {
        out->k_lo_n_per_m = out->pt[0].k_n_per_m;
        out->at_lo = out->pt[0];
    } else {
        vf_status below = VF_OK;
        out->k_lo_n_per_m = k_edge(ws, p, o, force_n, NAN, scan, out->pt[first].k_n_per_m,
                                   out->pt[first - 1].k_n_per_m, &out->at_lo, &below);
    }
    if (out->hi_open) {
        out->k_hi_n_per_m = out->pt[last].k_n_per_m;
        out->at_hi = out->pt[last];
    } else {
        out->beyond_hi = out->pt[last + 1].status;
        out->k_hi_n_per_m = k_edge(ws, p, o, force_n, NAN, scan, out->pt[last].k_n_per_m,
                                   out->pt[last + 1].k_n_per_m, &out->at_hi, &out->beyond_hi);
    }
    if (max_ripple > 0.0) {
        /* the points of the block within the ripple limit */
        int rf = -1, rl = -1;
        for (int i = first; i <= last; ++i)
            if (out->pt[i].ripple <= max_ripple) {
                if (rf < 0)
                    rf = i;
                if (rl == i - 1 || rl < 0)
                    rl = i;
            }
        if (rf >= 0) {
            vf_k_for_force_point lo;
            out->k_ripple_lo_n_per_m =
                rf == first ? out->k_lo_n_per_m
                            : k_edge(ws, p, o, force_n, max_ripple, scan, out->pt[rf].k_n_per_m,
                                     out->pt[rf - 1].k_n_per_m, &lo, NULL);
            if (rl == last) {
                out->k_ripple_hi_n_per_m = out->k_hi_n_per_m;
                out->at_ripple_hi = out->at_hi;
            } else {
                out->k_ripple_hi_n_per_m =
                    k_edge(ws, p, o, force_n, max_ripple, scan, out->pt[rl].k_n_per_m,
                           out->pt[rl + 1].k_n_per_m, &out->at_ripple_hi, NULL);
            }
        }
    }
    free(scan);
    return out->status = VF_OK;
}
