/* design.c - inverse design with NLopt (design.h): eq 35 for the flexure,
 * the certified steady state of eqs 22-30 for the force and ripple, and
 * k_c (docs/model.md section 5) for the attachment margin.
 *
 * Variables u = (omega, log10 b, log10 t, log10 l, log10 B); one whose
 * range is a single value is fixed and left out of the search.
 * The margin constraint k <= (1 - margin) k_c is evaluated without
 * computing k_c: the permissible range is the interval 0 < k < k_c, so it
 * holds exactly when the manipulator k / (1 - margin) still stays attached,
 * and the minimum contact force of that stiffer manipulator over its mean,
 * -F_min / F_mean, is a continuous measure that changes sign at k_c (past
 * k_c (22)-(27) still have the continued root, with F_min < 0). The final
 * design gets its k_c from vf_kc_compute.
 *
 * Local searches (COBYLA) start from the centre of the box and a Halton
 * sequence; each keeps its own continuation chain of steady states and its
 * own best feasible point, so the outcome, reduced in start order, does not
 * depend on how the starts are spread over threads.
 */
#include "vibroforce/design.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../solvers/optim.h"
#include "internal.h"
#include "vibroforce/flexure.h"
#include "vibroforce/inverse.h"
#include "vibroforce/study.h" /* vf_study_axis_fields */

#define NV 5
#define PENALTY 10.0 /* constraint value of a point without any steady state */
#define FEAS_TOL 1e-9

static const char *const cons_names[VF_DESIGN_NCONS] = {
    "force", "force", "ripple", "margin", "stress", "deflection", "p_attached", "force_quantiles"};
static const char *const var_names[NV] = {"omega", "b", "thickness", "length", "width"};

const char *vf_design_constraint_name(int i)
{
    return (i >= 0 && i < VF_DESIGN_NCONS) ? cons_names[i] : "?";
}

const char *vf_objective_str(vf_objective o)
{
    return o == VF_OBJ_OMEGA ? "omega" : (o == VF_OBJ_STRESS ? "stress" : "ripple");
}

vf_status vf_objective_parse(const char *s, vf_objective *o)
{
    if (strcmp(s, "ripple") == 0)
        *o = VF_OBJ_RIPPLE;
    else if (strcmp(s, "omega") == 0)
        *o = VF_OBJ_OMEGA;
    else if (strcmp(s, "stress") == 0)
        *o = VF_OBJ_STRESS;
    else
        return VF_ERR_INVALID_INPUT;
    return VF_OK;
}

void vf_design_problem_default(vf_design_problem *p)
{
    memset(p, 0, sizeof *p);
    vf_params_default(&p->params);
    p->force_n = 0.03;
    p->force_tol_n = 3e-4;
    p->max_ripple = 0.05;
    p->margin = 0.2;
    p->omega_lo = p->omega_hi = 0.0; /* onset .. 0.99 lift-off */
    p->b_lo = 1e-4;
    p->b_hi = 0.1;
    p->t_lo = 20e-6;
    p->t_hi = 500e-6;
    p->len_lo = 5e-3;
    p->len_hi = 30e-3;
    p->width_lo = 2e-3;
    p->width_hi = 15e-3;
    p->E_pa = 70e9;
    p->yield_pa = 240e6;
    p->safety = 2.0;
    p->max_deflection = 0.1;
    p->objective = VF_OBJ_RIPPLE;
    p->global = 0;
    p->starts = 6;
    p->threads = 1;
    p->maxeval = 300;
    vf_steady_options_default(&p->steady);
}

void vf_design_describe(const vf_design_problem *p, char *buf, size_t n)
{
    snprintf(buf, n,
             "force_tol_n=%.17g max_ripple=%.17g margin=%.17g omega_range=%.17g:%.17g "
             "b_range=%.17g:%.17g thickness_range=%.17g:%.17g length_range=%.17g:%.17g "
             "width_range=%.17g:%.17g E_pa=%.17g yield_pa=%.17g safety=%.17g "
             "max_deflection=%.17g minimize=%s starts=%d global=%d maxeval=%d",
             p->force_tol_n, p->max_ripple, p->margin, p->omega_lo, p->omega_hi, p->b_lo,
             p->b_hi, p->t_lo, p->t_hi, p->len_lo, p->len_hi, p->width_lo, p->width_hi, p->E_pa,
             p->yield_pa, p->safety, p->max_deflection, vf_objective_str(p->objective),
             p->starts, p->global, p->maxeval);
}

static int finite_pos(double v)
{
    return isfinite(v) && v > 0.0;
}

vf_status vf_design_check(const vf_design_problem *p, vf_error *err)
{
    vf_error_clear(err);
#define BAD(w, ...)                                                                        \
    do {                                                                                   \
        vf_error_input(err, VF_INPUT_DESIGN, -1, (w));                                     \
        vf_msg(vf_error_buf(err), vf_error_size(err), __VA_ARGS__);                        \
        return VF_ERR_INVALID_INPUT;                                                       \
    } while (0)
    if (!finite_pos(p->force_n))
        BAD("force", "must be > 0 N, got %g", p->force_n);
    if (!(p->force_tol_n >= 0.0) || !isfinite(p->force_tol_n))
        BAD("force-tol", "must be >= 0 N, got %g", p->force_tol_n);
    if (!finite_pos(p->max_ripple))
        BAD("max-ripple", "must be > 0, got %g", p->max_ripple);
    if (!(p->margin >= 0.0 && p->margin < 1.0))
        BAD("margin", "must be in [0, 1), got %g", p->margin);
    const double lo[] = {p->omega_lo, p->b_lo, p->t_lo, p->len_lo, p->width_lo};
    const double hi[] = {p->omega_hi, p->b_hi, p->t_hi, p->len_hi, p->width_hi};
    static const char *const flag[] = {"omega-range", "b-range", "thickness-range",
                                       "length-range", "width-range"};
    for (int i = 0; i < NV; ++i) {
        if (i == 0 && lo[0] == 0.0 && hi[0] == 0.0)
            continue; /* automatic */
        if (!finite_pos(lo[i]) || !finite_pos(hi[i]))
            BAD(flag[i], "needs LO:HI with 0 < LO <= HI, got %g:%g", lo[i], hi[i]);
        if (lo[i] > hi[i])
            BAD(flag[i], "is inverted: %g:%g (LO must not exceed HI)", lo[i], hi[i]);
    }
    if (hi[0] > 0.0 && !(hi[0] < vf_omega_liftoff_rad_s(&p->params)))
        BAD("omega-range", "%g rad/s is at or above lift-off (omega_liftoff = %.10g rad/s)",
            hi[0], vf_omega_liftoff_rad_s(&p->params));
    if (!finite_pos(p->E_pa))
        BAD("E", "must be > 0 Pa, got %g", p->E_pa);
    /* the flexure's stiffness k = E B t^3 / (4 l^3) at the corners of the
     * box (its extremes) must be a number: E = 1e-300 would make every k
     * underflow, and the design would be "infeasible" for no physical reason */
    for (int c = 0; c < 8 && p->E_pa > 0.0; ++c) {
        vf_flexure fx = {p->E_pa, c & 1 ? p->len_hi : p->len_lo, c & 2 ? p->t_hi : p->t_lo,
                         c & 4 ? p->width_hi : p->width_lo, NAN};
        if (vf_flexure_solve(&fx, VF_FLEX_NONE) != VF_OK)
            BAD("E", "%g Pa with these thickness, length and width ranges gives a stiffness "
                     "beyond the range of doubles",
                p->E_pa);
    }
    if (!finite_pos(p->yield_pa))
        BAD("yield", "must be > 0 Pa, got %g", p->yield_pa);
    if (!finite_pos(p->safety))
        BAD("safety", "must be > 0, got %g", p->safety);
    if (!finite_pos(p->max_deflection))
        BAD("max-deflection", "must be > 0, got %g", p->max_deflection);
    if (p->starts < 1 || p->starts > 1000)
        BAD("starts", "must be in [1, 1000], got %d", p->starts);
    if (p->threads < 1)
        BAD("threads", "must be >= 1, got %d", p->threads);
    if (p->maxeval < 10)
        BAD("maxeval", "must be >= 10, got %d", p->maxeval);
    if (p->robust) {
        const vf_design_robust *q = p->robust;
        if (q->n < 2 || q->d < 1 || q->d > VF_UQ_MAX_DIM || !q->x)
            BAD("robust-samples", "needs at least 2 samples of 1 to %d inputs", VF_UQ_MAX_DIM);
        if (!(q->p_attached > 0.0 && q->p_attached < 1.0))
            BAD("p-attached", "must be in (0, 1), got %g", q->p_attached);
        if (!(q->q_lo >= 0.0 && q->q_lo < q->q_hi && q->q_hi <= 1.0))
            BAD("force-quantiles", "needs LO:HI with 0 <= LO < HI <= 1, got %g:%g", q->q_lo,
                q->q_hi);
        for (int i = 0; i < q->d; ++i)
            if (q->id[i] < 0 || q->id[i] >= VF_PARAM_COUNT + VF_PARAM_NALIASES ||
                q->id[i] == VF_PARAM_k || q->id[i] == VF_PARAM_b || q->id[i] == VF_PARAM_OMEGA)
                BAD("robust", "input %d is not a model parameter that design leaves to the "
                              "model (k, b and omega are designed)",
                    i + 1);
    }
#undef BAD
    return VF_OK;
}

/* ---- one design point -------------------------------------------------- */

typedef struct {
    double u[NV];
    double k, b, w, t, l, B;
    double f, c[VF_DESIGN_NCONS], vmax;
    vf_steady st;
    int feasible;
} design_eval;

typedef struct {
    const vf_design_problem *p;
    vf_steady *rs;          /* robust: each sample's last certified state */
    unsigned char *rs_have;
    double *rwork;          /* robust: 2 n numbers */
    double lo[NV], hi[NV];  /* in u */
    int free_idx[NV], nfree;
    vf_steady_workspace *ws;
    vf_steady last, last_stiff;
    int have_last, have_stiff;
    design_eval best, closest;
    int have_best, have_closest;
    long evaluations;
} ctx;

static vf_status steady_chain(ctx *C, const vf_params *q, vf_steady *prev, int *have, vf_steady *out)
{
    const vf_status rc = *have ? vf_steady_solve_from(C->ws, q, &C->p->steady, prev, out)
                               : vf_steady_solve(C->ws, q, &C->p->steady, out);
    if (rc == VF_OK) {
        *prev = *out;
        *have = 1;
    }
    return rc;
}

/* the model of robust sample j: its values set field by field, the least
 * specific first so that a coefficient's own value wins over a shorthand */
static void sample_params(const vf_design_robust *R, long j, vf_params *q)
{
    for (int level = 0; level <= 2; ++level)
        for (int i = 0; i < R->d; ++i) {
            const double v = R->x[j * R->d + i];
            int lv;
            const unsigned fields = vf_study_axis_fields(R->id[i], &lv);
            if (lv != level)
                continue;
            for (int f = 0; f < VF_PARAM_COUNT; ++f)
                if (fields & VF_PARAM_BIT(f))
                    vf_param_set(q, (vf_param_field)f, v);
        }
}

static int cmp_dbl(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* the two chance constraints at design (k, b, w), each sample's solve
 * continued from its own last certified state (per start: deterministic) */
static void robust_constraints(ctx *C, const vf_params *nominal, double *c_att, double *c_band)
{
    const vf_design_robust *R = C->p->robust;
    const double Ft = C->p->force_n, tol = C->p->force_tol_n;
    double *margin = C->rwork, *force = C->rwork + R->n;
    long nf = 0;
    for (long j = 0; j < R->n; ++j) {
        vf_params q = *nominal;
        sample_params(R, j, &q);
        vf_steady st;
        vf_status rc;
        if (vf_params_validate(&q, VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_OMEGA), NULL) !=
            VF_OK)
            rc = VF_ERR_INVALID_INPUT;
        else
            rc = C->rs_have[j] ? vf_steady_solve_from(C->ws, &q, &C->p->steady, &C->rs[j], &st)
                               : vf_steady_solve(C->ws, &q, &C->p->steady, &st);
        if (rc == VF_OK) {
            C->rs[j] = st;
            C->rs_have[j] = 1;
            margin[j] = st.force_min_n / st.force_mean_n;
            force[nf++] = st.force_mean_n;
        } else {
            margin[j] = -1.0;
        }
    }
    qsort(margin, (size_t)R->n, sizeof *margin, cmp_dbl);
    *c_att = -vf_quantile_sorted(margin, R->n, 1.0 - R->p_attached);
    if (nf < 2) {
        *c_band = PENALTY;
        return;
    }
    qsort(force, (size_t)nf, sizeof *force, cmp_dbl);
    const double lo = vf_quantile_sorted(force, nf, R->q_lo), hi = vf_quantile_sorted(force, nf, R->q_hi);
    *c_band = fmax((hi - Ft - tol) / Ft, (Ft - tol - lo) / Ft);
}

static void evaluate(ctx *C, const double *u, design_eval *d)
{
    const vf_design_problem *p = C->p;
    memcpy(d->u, u, sizeof d->u);
    d->w = u[0];
    d->b = pow(10.0, u[1]);
    d->t = pow(10.0, u[2]);
    d->l = pow(10.0, u[3]);
    d->B = pow(10.0, u[4]);
    vf_flexure fx = {p->E_pa, d->l, d->t, d->B, NAN};
    vf_flexure_solve(&fx, VF_FLEX_NONE);
    d->k = fx.k_n_per_m;
    vf_params q = p->params;
    q.k_n_per_m = d->k;
    q.b_n_s_per_m = d->b;
    q.omega_rad_s = d->w;
    ++C->evaluations;
    const vf_status rc = steady_chain(C, &q, &C->last, &C->have_last, &d->st);
    const int usable = (rc == VF_OK || rc == VF_ERR_DETACHES) && isfinite(d->st.force_mean_n) &&
                       isfinite(d->st.ripple) && d->st.force_mean_n > 0.0;
    double attach = PENALTY;
    if (usable) {
        vf_steady stiff;
        vf_status rs = rc;
        if (p->margin > 0.0) {
            vf_params qs = q;
            qs.k_n_per_m = d->k / (1.0 - p->margin);
            rs = steady_chain(C, &qs, &C->last_stiff, &C->have_stiff, &stiff);
        } else {
            stiff = d->st;
        }
        if ((rs == VF_OK || rs == VF_ERR_DETACHES) && isfinite(stiff.force_min_n) &&
            stiff.force_mean_n > 0.0)
            attach = -stiff.force_min_n / stiff.force_mean_n;
        else if (rs == VF_OK)
            attach = -1.0;
    }
    if (!usable) {
        /* no steady state: every constraint penalised, the robust ones only
         * where they exist */
        for (int i = 0; i < VF_DESIGN_NCONS; ++i)
            d->c[i] = i >= 6 && !p->robust ? -1.0 : PENALTY;
        d->f = PENALTY;
    } else {
        const double F = d->st.force_mean_n, Fmax = d->st.force_max_n, Ft = p->force_n;
        const vf_flexure fx = {p->E_pa, d->l, d->t, d->B, d->k};
        const double sigma = vf_flexure_tip_stress_pa(&fx, Fmax);
        d->c[0] = (F - Ft - p->force_tol_n) / Ft;
        d->c[1] = (Ft - p->force_tol_n - F) / Ft;
        d->c[2] = d->st.ripple / p->max_ripple - 1.0;
        d->c[3] = attach;
        d->c[4] = sigma * p->safety / p->yield_pa - 1.0;
        d->c[5] = (Fmax / d->k) / (p->max_deflection * d->l) - 1.0;
        d->c[6] = d->c[7] = -1.0;
        if (p->robust) { /* the distribution's band replaces the nominal force band */
            d->c[0] = d->c[1] = -1.0;
            robust_constraints(C, &q, &d->c[6], &d->c[7]);
        }
        d->f = p->objective == VF_OBJ_OMEGA    ? d->w / C->hi[0]
               : p->objective == VF_OBJ_STRESS ? sigma / p->yield_pa
                                               : d->st.ripple;
    }
    d->vmax = 0.0;
    for (int i = 0; i < VF_DESIGN_NCONS; ++i)
        d->vmax = fmax(d->vmax, d->c[i]);
    d->feasible = rc == VF_OK && d->vmax <= FEAS_TOL;
}

/* keep the best feasible point and the point closest to feasibility */
static void track(ctx *C, const design_eval *d)
{
    if (d->feasible && (!C->have_best || d->f < C->best.f)) {
        C->best = *d;
        C->have_best = 1;
    }
    if (!C->have_closest || d->vmax < C->closest.vmax ||
        (d->vmax == C->closest.vmax && d->f < C->closest.f)) {
        C->closest = *d;
        C->have_closest = 1;
    }
}

static void to_u(const ctx *C, const double *x, double *u)
{
    for (int i = 0; i < NV; ++i)
        u[i] = C->lo[i];
    for (int j = 0; j < C->nfree; ++j)
        u[C->free_idx[j]] = x[j];
}

static double nlopt_fn(unsigned n, const double *x, unsigned m, double *c, void *user)
{
    (void)n;
    ctx *C = user;
    double u[NV];
    to_u(C, x, u);
    design_eval d;
    evaluate(C, u, &d);
    track(C, &d);
    memcpy(c, d.c, m * sizeof c[0]);
    return d.f;
}

static double halton(int i, int base)
{
    double f = 1.0, r = 0.0;
    for (int k = i; k > 0; k /= base) {
        f /= base;
        r += f * (k % base);
    }
    return r;
}

static int ctx_init(ctx *C, const vf_design_problem *p, const double *lo, const double *hi)
{
    memset(C, 0, sizeof *C);
    C->p = p;
    if (p->robust) {
        const size_t n = (size_t)p->robust->n;
        C->rs = malloc(n * sizeof *C->rs);
        C->rs_have = calloc(n, 1);
        C->rwork = malloc(2 * n * sizeof *C->rwork);
        if (!C->rs || !C->rs_have || !C->rwork)
            return -1;
    }
    memcpy(C->lo, lo, sizeof C->lo);
    memcpy(C->hi, hi, sizeof C->hi);
    for (int i = 0; i < NV; ++i)
        if (hi[i] > lo[i])
            C->free_idx[C->nfree++] = i;
    return 0;
}

static void ctx_release(ctx *C)
{
    free(C->rs);
    free(C->rs_have);
    free(C->rwork);
    C->rs = NULL;
    C->rs_have = NULL;
    C->rwork = NULL;
}

typedef struct {
    const vf_design_problem *p;
    const double *lo, *hi;
    int first, count;        /* the starts of this worker */
    ctx *results;            /* one per start */
    vf_opt_summary *sums;
} worker_job;

static void local_search(ctx *C, const double *x0, vf_opt_summary *s)
{
    double lb[NV] = {0}, ub[NV] = {0}, x[NV] = {0};
    for (int j = 0; j < C->nfree; ++j) {
        lb[j] = C->lo[C->free_idx[j]];
        ub[j] = C->hi[C->free_idx[j]];
        x[j] = x0[j];
    }
    vf_opt_options o = {VF_OPT_COBYLA, 1e-7, 1e-10, FEAS_TOL, C->p->maxeval, 0, 0.15};
    if (C->nfree == 0) {
        double u[NV];
        design_eval d;
        to_u(C, x, u);
        evaluate(C, u, &d);
        track(C, &d);
        s->result = 0;
        s->result_str = "NO_FREE_VARIABLES";
        s->evaluations = 1;
        return;
    }
    vf_opt_minimize((unsigned)C->nfree, lb, ub, x, VF_DESIGN_NCONS, nlopt_fn, C, &o, s);
}

static void start_point(const ctx *C, int s, double *x)
{
    static const int primes[NV] = {2, 3, 5, 7, 11};
    for (int j = 0; j < C->nfree; ++j) {
        const double h = s == 0 ? 0.5 : halton(s, primes[j]);
        x[j] = C->lo[C->free_idx[j]] + h * (C->hi[C->free_idx[j]] - C->lo[C->free_idx[j]]);
    }
}

static void *worker(void *arg)
{
    worker_job *J = arg;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    for (int s = J->first; s < J->first + J->count; ++s) {
        ctx *C = &J->results[s];
        const int mem = ctx_init(C, J->p, J->lo, J->hi);
        C->ws = ws;
        double x[NV];
        start_point(C, s, x);
        if (ws && mem == 0)
            local_search(C, x, &J->sums[s]);
        C->ws = NULL;
        ctx_release(C);
    }
    vf_steady_workspace_free(ws);
    return NULL;
}

static void fill_result(const vf_design_problem *p, const ctx *C, const design_eval *d,
                        vf_design_result *r)
{
    r->k_n_per_m = d->k;
    r->b_n_s_per_m = d->b;
    r->omega_rad_s = d->w;
    r->thickness_m = d->t;
    r->length_m = d->l;
    r->width_m = d->B;
    r->state = d->st;
    memcpy(r->constraint, d->c, sizeof r->constraint);
    const vf_flexure fx = {p->E_pa, d->l, d->t, d->B, d->k};
    r->stress_pa = vf_flexure_tip_stress_pa(&fx, d->st.force_max_n);
    r->safety_factor = p->yield_pa / r->stress_pa;
    r->deflection_m = d->st.force_max_n / d->k;
    /* active: constraints within 1e-3 of their limit, variables at a bound */
    r->active[0] = '\0';
    for (int i = 0; i < VF_DESIGN_NCONS; ++i)
        if (d->c[i] > -1e-3 && d->c[i] < PENALTY && (i != 1 || d->c[0] <= -1e-3)) {
            strncat(r->active, r->active[0] ? ", " : "", sizeof r->active - strlen(r->active) - 1);
            strncat(r->active, cons_names[i], sizeof r->active - strlen(r->active) - 1);
        }
    for (int j = 0; j < C->nfree; ++j) {
        const int i = C->free_idx[j];
        const double w = C->hi[i] - C->lo[i];
        const char *side = d->u[i] <= C->lo[i] + 1e-6 * w ? "min" : (d->u[i] >= C->hi[i] - 1e-6 * w ? "max" : NULL);
        if (side) {
            char buf[40];
            snprintf(buf, sizeof buf, "%s%s_%s", r->active[0] ? ", " : "", var_names[i], side);
            strncat(r->active, buf, sizeof r->active - strlen(r->active) - 1);
        }
    }
}

/* ---- the search ---------------------------------------------------------- */

/* the checks, then the search box in u into lo and hi */
static vf_status search_box(const vf_design_problem *p, double *lo, double *hi)
{
    vf_status rc = vf_design_check(p, NULL);
    if (rc != VF_OK)
        return rc;
    rc = vf_params_validate(&p->params, VF_PARAM_PLATFORM, NULL);
    if (rc != VF_OK)
        return rc;
    /* the box in u */
    double wlo = p->omega_lo, whi = p->omega_hi;
    if (wlo == 0.0 && whi == 0.0) {
        vf_steady_workspace *ws = vf_steady_workspace_new();
        if (!ws)
            return VF_ERR_NO_MEMORY;
        wlo = vf_steady_onset_rad_s(ws, &p->params) * (1.0 + 1e-4);
        vf_steady_workspace_free(ws);
        whi = 0.99 * vf_omega_liftoff_rad_s(&p->params);
        if (!(wlo < whi))
            return VF_ERR_NO_LOCOMOTION;
    }
    const double box_lo[NV] = {wlo, log10(p->b_lo), log10(p->t_lo), log10(p->len_lo), log10(p->width_lo)};
    const double box_hi[NV] = {whi, log10(p->b_hi), log10(p->t_hi), log10(p->len_hi), log10(p->width_hi)};
    memcpy(lo, box_lo, sizeof box_lo);
    memcpy(hi, box_hi, sizeof box_hi);
    return VF_OK;
}

/* the local starts into res[s] and sums[s]; VF_ERR_NO_MEMORY without the workers' records */
static vf_status run_local_starts(const vf_design_problem *p, const double *lo, const double *hi,
                                  ctx *res, vf_opt_summary *sums)
{
    /* spread over threads (a worker that cannot be started runs on this
     * thread: same starts, same result) */
    const int T = p->threads < p->starts ? p->threads : p->starts;
    worker_job *jobs = calloc((size_t)T, sizeof *jobs);
    pthread_t *th = calloc((size_t)T, sizeof *th);
    int *created = calloc((size_t)T, sizeof *created);
    if (!jobs || !th || !created) {
        free(jobs);
        free(th);
        free(created);
        return VF_ERR_NO_MEMORY;
    }
    for (int t = 0; t < T; ++t) {
        jobs[t] = (worker_job){p, lo, hi, p->starts * t / T, p->starts * (t + 1) / T - p->starts * t / T,
                               res, sums};
        created[t] = T > 1 && pthread_create(&th[t], NULL, worker, &jobs[t]) == 0;
        if (!created[t])
            worker(&jobs[t]);
    }
    for (int t = 0; t < T; ++t)
        if (created[t])
            pthread_join(th[t], NULL);
    free(jobs);
    free(th);
    free(created);
    return VF_OK;
}

/* the global start into C and *sum: ISRES, then COBYLA from the best point it saw */
static void run_global_start(const vf_design_problem *p, const double *lo, const double *hi, ctx *C,
                             vf_opt_summary *sum)
{
    /* on this thread: NLopt's generator is thread-local (Debian's NLopt 2.7
     * keeps it in TLS), so it is seeded here, just before ISRES runs, and
     * the result does not depend on --threads */
    const int mem = ctx_init(C, p, lo, hi);
    C->ws = vf_steady_workspace_new();
    if (C->ws && C->nfree > 0 && mem == 0) {
        double lb[NV], ub[NV], x[NV];
        for (int j = 0; j < C->nfree; ++j) {
            lb[j] = lo[C->free_idx[j]];
            ub[j] = hi[C->free_idx[j]];
            x[j] = 0.5 * (lb[j] + ub[j]);
        }
        vf_opt_options g = {VF_OPT_ISRES, 1e-7, 1e-10, FEAS_TOL, 40 * p->maxeval, 20260101ul, 0};
        vf_opt_summary gs;
        vf_opt_minimize((unsigned)C->nfree, lb, ub, x, VF_DESIGN_NCONS, nlopt_fn, C, &g, &gs);
        /* polish the best point ISRES saw */
        const design_eval *from = C->have_best ? &C->best : &C->closest;
        for (int j = 0; j < C->nfree; ++j)
            x[j] = from->u[C->free_idx[j]];
        local_search(C, x, sum);
    }
    vf_steady_workspace_free(C->ws);
    C->ws = NULL;
    ctx_release(C);
}

/* the start kept (best feasible, else closest; -1: none), reduced in start order */
static int pick_start(const ctx *res, int S, int *best, vf_design_result *r)
{
    int closest = -1;
    *best = -1;
    for (int s = 0; s < S; ++s) {
        r->evaluations += res[s].evaluations;
        if (res[s].have_best && (*best < 0 || res[s].best.f < res[*best].best.f))
            *best = s;
        if (res[s].have_closest &&
            (closest < 0 || res[s].closest.vmax < res[closest].closest.vmax))
            closest = s;
    }
    return *best >= 0 ? *best : closest;
}

/* k_c at the design, exactly (NaN where it cannot be computed) */
static double design_k_c(const vf_design_problem *p, const design_eval *d)
{
    vf_steady_workspace *ws = vf_steady_workspace_new();
    vf_params q = p->params;
    q.k_n_per_m = d->k;
    q.b_n_s_per_m = d->b;
    q.omega_rad_s = d->w;
    vf_kc kc;
    const double k_c = (ws && vf_kc_compute(ws, &q, &p->steady, &kc) == VF_OK) ? kc.k_c_n_per_m : NAN;
    vf_steady_workspace_free(ws);
    return k_c;
}

/* the verdict on an infeasible design: the constraint it could not meet, and every one missed */
static void report_infeasible(const design_eval *d, int best, vf_design_result *r)
{
    r->status = VF_ERR_INFEASIBLE;
    int worst = 0;
    for (int i = 1; i < VF_DESIGN_NCONS; ++i)
        if (d->c[i] > d->c[worst])
            worst = i;
    r->violated = (best >= 0) ? "margin" : cons_names[worst];
    if (best < 0 && d->st.status != VF_OK && d->c[worst] >= PENALTY)
        r->violated = "steady_state";
    /* every constraint the closest design misses, worst first; a
     * design without a steady state misses that, and its constraints
     * were not evaluated */
    snprintf(r->violated_all, sizeof r->violated_all, "%s", r->violated);
    int done[VF_DESIGN_NCONS] = {0};
    done[worst] = 1;
    for (; strcmp(r->violated, "steady_state") != 0;) {
        int next = -1;
        for (int i = 0; i < VF_DESIGN_NCONS; ++i)
            if (!done[i] && d->c[i] > FEAS_TOL && (next < 0 || d->c[i] > d->c[next]))
                next = i;
        if (next < 0)
            break;
        done[next] = 1;
        if (strstr(r->violated_all, cons_names[next]))
            continue; /* the two force bounds share a name */
        const size_t len = strlen(r->violated_all);
        snprintf(r->violated_all + len, sizeof r->violated_all - len, ", %s",
                 cons_names[next]);
    }
}

/* the picked start's design into r, with its exact k_c and the verdict */
static void keep_design(const vf_design_problem *p, const ctx *res, const vf_opt_summary *sums,
                        int S, vf_design_result *r)
{
    int best;
    const int pick = pick_start(res, S, &best, r);
    if (pick < 0) {
        r->status = VF_ERR_NOT_CONVERGED;
        return;
    }
    const design_eval *d = best >= 0 ? &res[pick].best : &res[pick].closest;
    r->best_start = pick;
    r->nlopt_result = sums[pick].result;
    r->nlopt_result_str = sums[pick].result_str ? sums[pick].result_str : "";
    fill_result(p, &res[pick], d, r);
    r->k_c_n_per_m = design_k_c(p, d);
    if (best >= 0 && d->k <= (1.0 - p->margin) * r->k_c_n_per_m * (1.0 + 1e-6))
        r->status = VF_OK;
    else
        report_infeasible(d, best, r);
}

vf_status vf_design_solve(const vf_design_problem *p, vf_design_result *r)
{
    memset(r, 0, sizeof *r);
    r->violated = "";
    r->nlopt_result_str = "";
    r->state.status = VF_ERR_NOT_CONVERGED;
    double lo[NV], hi[NV];
    const vf_status rc = search_box(p, lo, hi);
    if (rc != VF_OK)
        return r->status = rc;
    const int S = p->starts + (p->global ? 1 : 0);
    ctx *res = calloc((size_t)S, sizeof *res);
    vf_opt_summary *sums = calloc((size_t)S, sizeof *sums);
    if (!res || !sums || run_local_starts(p, lo, hi, res, sums) != VF_OK) {
        free(res);
        free(sums);
        return r->status = VF_ERR_NO_MEMORY;
    }
    if (p->global)
        run_global_start(p, lo, hi, &res[S - 1], &sums[S - 1]);
    keep_design(p, res, sums, S, r);
    free(res);
    free(sums);
    return r->status;
}
