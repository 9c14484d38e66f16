/* nlopt_opt.c - NLopt behind optim.h: COBYLA (local, constrained) and
 * ISRES (global, constrained). The objective and the constraints of one
 * point come from a single call of the user's function; NLopt asks for
 * them separately, so the last point is cached. */
#include "optim.h"

#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

#define MAXN 8
#define MAXM 16

typedef struct {
    vf_opt_fn f;
    void *user;
    unsigned n, m;
    double x[MAXN], c[MAXM], fx;
    int valid, evaluations;
} cache;

static void evaluate(cache *k, const double *x)
{
    if (k->valid && memcmp(k->x, x, k->n * sizeof x[0]) == 0)
        return;
    memcpy(k->x, x, k->n * sizeof x[0]);
    k->fx = k->f(k->n, x, k->m, k->c, k->user);
    k->valid = 1;
    k->evaluations++;
}

static double objective(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad; /* derivative-free algorithms only */
    cache *k = data;
    evaluate(k, x);
    return k->fx;
}

static void constraints(unsigned m, double *result, unsigned n, const double *x, double *grad,
                        void *data)
{
    (void)n;
    (void)grad;
    cache *k = data;
    evaluate(k, x);
    memcpy(result, k->c, m * sizeof result[0]);
}

int vf_opt_minimize(unsigned n, const double *lb, const double *ub, double *x, unsigned m,
                    vf_opt_fn f, void *user, const vf_opt_options *o, vf_opt_summary *s)
{
    s->result = NLOPT_INVALID_ARGS;
    s->result_str = "INVALID_ARGS";
    s->evaluations = 0;
    s->f = NAN;
    if (n == 0 || n > MAXN || m > MAXM)
        return s->result;
    cache k;
    memset(&k, 0, sizeof k);
    k.f = f;
    k.user = user;
    k.n = n;
    k.m = m;
    nlopt_opt opt = nlopt_create(o->algorithm == VF_OPT_ISRES ? NLOPT_GN_ISRES : NLOPT_LN_COBYLA, n);
    if (!opt)
        return s->result = NLOPT_OUT_OF_MEMORY;
    nlopt_set_lower_bounds(opt, lb);
    nlopt_set_upper_bounds(opt, ub);
    nlopt_set_min_objective(opt, objective, &k);
    double tol[MAXM];
    for (unsigned i = 0; i < m; ++i)
        tol[i] = o->ctol;
    if (m)
        nlopt_add_inequality_mconstraint(opt, m, constraints, &k, tol);
    nlopt_set_xtol_rel(opt, o->xtol_rel);
    nlopt_set_ftol_rel(opt, o->ftol_rel);
    nlopt_set_maxeval(opt, o->maxeval);
    if (o->algorithm == VF_OPT_COBYLA && o->initial_step > 0.0) {
        double dx[MAXN];
        for (unsigned i = 0; i < n; ++i)
            dx[i] = o->initial_step * (ub[i] - lb[i]);
        nlopt_set_initial_step(opt, dx);
    }
    if (o->algorithm == VF_OPT_ISRES)
        nlopt_srand(o->seed); /* NLopt's generator is thread-local: seeded on the
                                  thread that runs ISRES, right before it */
    double fx = NAN;
    const nlopt_result r = nlopt_optimize(opt, x, &fx);
    nlopt_destroy(opt);
    s->result = r;
    s->result_str = nlopt_result_to_string(r);
    s->evaluations = k.evaluations;
    s->f = fx;
    return r;
}
