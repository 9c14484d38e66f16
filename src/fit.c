/* fit.c - calibration from measured forces (fit.h; docs/model.md section
 * 11): the residual blocks of the joint problem, their Jacobians, the start
 * from certified states, the certification at the fitted parameters, the
 * covariance and the identifiability of the fitted parameters.
 *
 * Per run the unknowns v are a cycle's boundary unknowns u = (x_0/L,
 * theta_0, x_1/L, theta_1, ...) (cycle.h; for the paper's shape, modes
 * fwd-rev-stick, the six of eqs 22-27: x1, theta1, x2, theta2, x3, theta3)
 * and for a k_c run also kappa = k / k_ref. Its constraints c(v) are the
 * cycle conditions of section 8 (eqs 22-27 for the paper's shape) and, for
 * k_c, F_min / F_ref = 0 (the push touches zero force at k_c, section 5).
 * Its data rows are (prediction at v + delta - measured) / sd with the
 * Newton correction delta = -c_v^-1 c, so the constraints hold exactly at
 * the optimum and the data rows' Jacobian is [0 | G] with
 * G = d_theta - d_v c_v^-1 c_theta (implicit differentiation along the
 * cycle). The predictions:
 *   F_mean = (1/2 pi) (sum over slips of the exact phase integral of
 *            k x + b v, eq 29, + sum over sticks of k x_i times their length)
 *   F_min, F_max over the cycle: the boundary forces k x_i and the interior
 *            extrema of k x + b v in each slip (vf_signal_range), differentiated
 *            at the extremum's angle (envelope theorem)
 *   k_c   = k_ref kappa.
 * d/dv is exact (phase sensitivities, steady_eqs.h); d/dtheta is central
 * differences at fixed v (and fixed extremum angles).
 */
#include "vibroforce/fit.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../solvers/fit_lsq.h"
#include "../solvers/lsq.h"
#include "cycle.h"
#include "internal.h"
#include "steady_eqs.h"
#include "vibroforce/inverse.h"
#include "vibroforce/phase.h"
#include "vibroforce/signal.h"

#define NV_MAX (2 * VF_CYCLE_MAX_PHASES + 1)
#define NR_MAX (NV_MAX + VF_FIT_NQ)
#define P_MAX VF_FIT_MAX_PARAMS

/* The weight of the cycle conditions in the cost. The data rows are taken
 * at the cycle solved from v (project), so they do not depend on v and the
 * optimum has c = 0 whatever the weight: a plain Newton step on v in each
 * iteration. The Schur complement on theta is G'G for any weight. */
#define CYCLE_WEIGHT 1.0

void vf_fit_run_clear(vf_fit_run *r)
{
    r->kind = VF_FIT_RUN_FORCE;
    r->omega_rad_s = r->k_n_per_m = r->b_n_s_per_m = r->object_mass_kg = NAN;
    for (int q = 0; q < VF_FIT_NQ; ++q)
        r->value[q] = r->sd[q] = NAN;
}

void vf_fit_options_default(vf_fit_options *o)
{
    o->max_iterations = 100;
    o->function_tolerance = 1e-12;
    o->parameter_tolerance = 1e-10;
    o->gradient_tolerance = 1e-14;
    o->linear_solver = VF_FIT_SPARSE_SCHUR;
    o->threads = 1;
    o->max_condition = 1e3;
    o->covariance = 1;
    o->max_shape_restarts = 2;
    vf_steady_options_default(&o->steady);
}

static vf_status param_from_name(const char *name, vf_fit_param *out, char *msg, size_t n);

vf_status vf_fit_param_from_name(const char *name, vf_fit_param *out, vf_error *err)
{
    vf_error_clear(err);
    const vf_status rc = param_from_name(name, out, vf_error_buf(err), vf_error_size(err));
    if (rc != VF_OK)
        vf_error_input(err, VF_INPUT_FIT, -1, name);
    return rc;
}

static vf_status param_from_name(const char *name, vf_fit_param *out, char *msg, size_t n)
{
    memset(out, 0, sizeof *out);
    out->lo = -INFINITY;
    out->hi = INFINITY;
    unsigned fields = 0;
    const vf_param_alias *a = vf_param_alias_find(name);
    const vf_param_field f = vf_param_from_name(name);
    if (a)
        fields = a->fields;
    else if (f != VF_PARAM_NONE)
        fields = VF_PARAM_BIT(f);
    if (!fields) {
        vf_msg(msg, n,
               "'%s' is not a model parameter (fit M, m, r, g, k, b, mu-static-forward, "
               "mu-kinetic-forward, mu-static-backward, mu-kinetic-backward or a shorthand: "
               "mu, mu-forward, mu-backward, mu-static, mu-kinetic)",
               name);
        return VF_ERR_INVALID_INPUT;
    }
    if (fields & VF_PARAM_BIT(VF_PARAM_OMEGA)) {
        vf_msg(msg, n, "'%s' cannot be fitted: the speed is given per run (omega_rad_s)", name);
        return VF_ERR_INVALID_INPUT;
    }
    if (fields == VF_PARAM_BIT(VF_PARAM_OBJECT_MASS) || fields == VF_PARAM_OBJECT_FRICTION ||
        fields == VF_PARAM_BIT(VF_PARAM_OBJECT_MU_S) ||
        fields == VF_PARAM_BIT(VF_PARAM_OBJECT_MU_K)) {
        vf_msg(msg, n,
               "'%s' cannot be fitted: against a wall the object's mass and friction do not "
               "enter the push",
               name);
        return VF_ERR_INVALID_INPUT;
    }
    if (strlen(name) >= sizeof out->name) {
        vf_msg(msg, n, "'%s': name too long", name);
        return VF_ERR_INVALID_INPUT;
    }
    snprintf(out->name, sizeof out->name, "%s", name);
    out->fields = fields;
    return VF_OK;
}

void vf_fit_apply(const vf_params *start, const vf_fit_param *params, int np,
                  const double *theta, vf_params *out)
{
    *out = *start;
    for (int j = 0; j < np; ++j)
        for (int f = 0; f < VF_PARAM_COUNT; ++f)
            if (params[j].fields & VF_PARAM_BIT(f))
                vf_param_set(out, (vf_param_field)f, theta[j]);
}

int vf_fit_run_detached(const vf_fit_run *r)
{
    if (r->kind != VF_FIT_RUN_FORCE || isnan(r->value[VF_FIT_MIN]))
        return 0;
    const double mn = r->value[VF_FIT_MIN], sd = r->sd[VF_FIT_MIN];
    if (!isnan(sd))
        return !(mn > 3.0 * sd);
    return !(mn > 0.01 * fabs(r->value[VF_FIT_MEAN]));
}

/* ---- small dense algebra ------------------------------------------------- */

/* LU with partial pivoting of the row-major n x n A, in place; 0 if singular */
static int lu_factor(double *A, int n, int *piv)
{
    for (int k = 0; k < n; ++k) {
        int p = k;
        double best = fabs(A[k * n + k]);
        for (int i = k + 1; i < n; ++i)
            if (fabs(A[i * n + k]) > best) {
                best = fabs(A[i * n + k]);
                p = i;
            }
        if (!(best > 0.0) || !isfinite(best))
            return 0;
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < n; ++j) {
                const double t = A[k * n + j];
                A[k * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
        for (int i = k + 1; i < n; ++i) {
            const double l = A[i * n + k] /= A[k * n + k];
            for (int j = k + 1; j < n; ++j)
                A[i * n + j] -= l * A[k * n + j];
        }
    }
    return 1;
}

/* solves A x = b in place for the LU of lu_factor */
static void lu_solve(const double *A, int n, const int *piv, double *b)
{
    /* the rows were swapped whole, so L is in the final order: permute
     * b first, then substitute */
    for (int k = 0; k < n; ++k)
        if (piv[k] != k) {
            const double t = b[k];
            b[k] = b[piv[k]];
            b[piv[k]] = t;
        }
    for (int k = 0; k < n; ++k)
        for (int i = k + 1; i < n; ++i)
            b[i] -= A[i * n + k] * b[k];
    for (int i = n - 1; i >= 0; --i) {
        for (int j = i + 1; j < n; ++j)
            b[i] -= A[i * n + j] * b[j];
        b[i] /= A[i * n + i];
    }
}

/* eigenvalues w and eigenvectors (columns of V, row-major) of the symmetric
 * n x n S by cyclic Jacobi rotations */
static void sym_eigen(const double *S, int n, double *w, double *V)
{
    double A[P_MAX * P_MAX];
    memcpy(A, S, sizeof(double) * (size_t)(n * n));
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            V[i * n + j] = i == j;
    for (int sweep = 0; sweep < 100; ++sweep) {
        double off = 0.0, tot = 0.0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                tot += A[i * n + j] * A[i * n + j];
                if (i != j)
                    off += A[i * n + j] * A[i * n + j];
            }
        if (off <= 1e-30 * tot)
            break;
        for (int p = 0; p < n; ++p)
            for (int q = p + 1; q < n; ++q) {
                const double apq = A[p * n + q];
                if (apq == 0.0)
                    continue;
                const double th = (A[q * n + q] - A[p * n + p]) / (2.0 * apq);
                const double t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));
                const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < n; ++k) {
                    const double akp = A[k * n + p], akq = A[k * n + q];
                    A[k * n + p] = c * akp - s * akq;
                    A[k * n + q] = s * akp + c * akq;
                }
                for (int k = 0; k < n; ++k) {
                    const double apk = A[p * n + k], aqk = A[q * n + k];
                    A[p * n + k] = c * apk - s * aqk;
                    A[q * n + k] = s * apk + c * aqk;
                }
                for (int k = 0; k < n; ++k) {
                    const double vkp = V[k * n + p], vkq = V[k * n + q];
                    V[k * n + p] = c * vkp - s * vkq;
                    V[k * n + q] = s * vkp + c * vkq;
                }
            }
    }
    for (int i = 0; i < n; ++i)
        w[i] = A[i * n + i];
}

/* ---- the force over a cycle ---------------------------------------------- */

/* where an extremum of the force is: at a boundary (k x_b), or inside slip
 * phase `phase` at the absolute angle theta */
typedef struct {
    int boundary; /* -1: interior */
    int phase;
    double theta;
} fwhere;

static double phase_end(const vf_cycle *c, const double *u, int i)
{
    const int j = (i + 1) % c->n;
    return u[2 * j + 1] + (i == c->n - 1 ? VF_TWO_PI : 0.0);
}

/* F_mean of the cycle with modes c->mode at u, and its gradient (2n) */
static int mean_force(const vf_params *p, const vf_cycle *c, const double *u, double *mean,
                      double *g)
{
    const int n = c->n;
    const double L = vf_steady_length_scale(p), k = p->k_n_per_m;
    double sum = 0.0;
    if (g)
        memset(g, 0, sizeof(double) * (size_t)(2 * n));
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        const double tha = u[2 * i + 1], the = phase_end(c, u, i), xa = L * u[2 * i];
        if (c->mode[i] == 0) {
            sum += k * xa * (the - tha);
            if (g) {
                g[2 * i] += k * L * (the - tha);
                g[2 * i + 1] -= k * xa;
                g[2 * j + 1] += k * xa;
            }
            continue;
        }
        vf_phase_eval e;
        if (vf_phase_evaluate(p, c->mode[i], tha, xa, the, VF_PE_INTEGRAL, &e) != VF_OK)
            return 0;
        sum += e.I;
        if (g) {
            g[2 * i] += e.I_xa * L;
            g[2 * i + 1] += e.I_tha;
            g[2 * j + 1] += e.I_the;
        }
    }
    *mean = sum / VF_TWO_PI;
    if (g)
        for (int i = 0; i < 2 * n; ++i)
            g[i] /= VF_TWO_PI;
    return isfinite(*mean);
}

/* the force at a fixed place, with its gradient (2n) */
static int force_at(const vf_params *p, const vf_cycle *c, const double *u, const fwhere *w,
                    double *F, double *g)
{
    const double L = vf_steady_length_scale(p), k = p->k_n_per_m, b = p->b_n_s_per_m;
    if (g)
        memset(g, 0, sizeof(double) * (size_t)(2 * c->n));
    if (w->boundary >= 0) {
        *F = k * L * u[2 * w->boundary];
        if (g)
            g[2 * w->boundary] = k * L;
        return 1;
    }
    const int i = w->phase;
    vf_phase_eval e;
    if (vf_phase_evaluate(p, c->mode[i], u[2 * i + 1], L * u[2 * i], w->theta, VF_PE_SENS, &e) !=
        VF_OK)
        return 0;
    *F = k * e.x + b * e.v;
    if (g) {
        g[2 * i] = (k * e.x_xa + b * e.v_xa) * L;
        g[2 * i + 1] = k * e.x_tha + b * e.v_tha;
    }
    return isfinite(*F);
}

/* the minimum and maximum of the force over the cycle and where they are */
static int force_range(const vf_params *p, const vf_cycle *c, const double *u, double *fmin,
                       fwhere *wmin, double *fmax, fwhere *wmax)
{
    const int n = c->n;
    const double L = vf_steady_length_scale(p), k = p->k_n_per_m, w = p->omega_rad_s;
    *fmin = INFINITY;
    *fmax = -INFINITY;
    for (int i = 0; i < n; ++i) {
        const double Fb = k * L * u[2 * i];
        if (Fb < *fmin) {
            *fmin = Fb;
            *wmin = (fwhere){i, -1, NAN};
        }
        if (Fb > *fmax) {
            *fmax = Fb;
            *wmax = (fwhere){i, -1, NAN};
        }
    }
    for (int i = 0; i < n; ++i) {
        if (c->mode[i] == 0)
            continue;
        const double tha = u[2 * i + 1], tau = (phase_end(c, u, i) - tha) / w;
        if (!(tau > 0.0))
            return 0;
        vf_signal x, F;
        if (vf_phase_slip(p, c->mode[i], tha, L * u[2 * i], 0.0, &x) != VF_OK)
            return 0;
        vf_phase_force_signal(p, &x, &F);
        double mn, mx, tmn, tmx;
        if (vf_signal_range(&F, 0.0, tau, &mn, &mx, &tmn, &tmx) != VF_SIGNAL_OK)
            return 0;
        /* an extremum at an end of the slip is a boundary force, seen above */
        const double edge = 1e-9 * tau;
        if (tmn > edge && tmn < tau - edge && mn < *fmin) {
            *fmin = mn;
            *wmin = (fwhere){-1, i, tha + w * tmn};
        }
        if (tmx > edge && tmx < tau - edge && mx > *fmax) {
            *fmax = mx;
            *wmax = (fwhere){-1, i, tha + w * tmx};
        }
    }
    return isfinite(*fmin) && isfinite(*fmax);
}

/* ---- the problem --------------------------------------------------------- */

typedef struct {
    long index;      /* into the caller's runs */
    int kind;
    vf_cycle cyc;    /* the shape (modes, n); boundaries as at the start */
    int nv, ndata;
    int q[VF_FIT_NQ];            /* data row -> quantity */
    double meas[VF_FIT_NQ], wt[VF_FIT_NQ]; /* measured value, 1 / sd */
    double k_ref, F_ref;         /* k_c runs: k = k_ref kappa; c_last = F_min / F_ref */
    long offset;                 /* of v in the big vector */
    vf_status start_status;
    /* a certified state of another shape found at the fitted parameters:
     * the run's new unknowns for a refit */
    int reshape;
    vf_cycle new_cyc;
    double new_v[NV_MAX];
} fit_run;

typedef struct {
    vf_params start;
    const vf_fit_run *runs;
    const vf_fit_param *params;
    int np;
    double scale[P_MAX];
    double h;        /* central-difference step in scaled theta */
    fit_run *fr;
    long nfr;
    unsigned data_k; /* the run gives k / b (else the shared, possibly fitted, value) */
} fit_ctx;

static void run_params(const fit_ctx *F, const double *theta, const fit_run *R, vf_params *p)
{
    const vf_fit_run *r = &F->runs[R->index];
    *p = F->start;
    p->omega_rad_s = r->omega_rad_s;
    if (!isnan(r->k_n_per_m))
        p->k_n_per_m = r->k_n_per_m;
    if (!isnan(r->b_n_s_per_m))
        p->b_n_s_per_m = r->b_n_s_per_m;
    if (!isnan(r->object_mass_kg))
        p->object_mass_kg = r->object_mass_kg;
    for (int j = 0; j < F->np; ++j)
        for (int f = 0; f < VF_PARAM_COUNT; ++f)
            if (F->params[j].fields & VF_PARAM_BIT(f))
                vf_param_set(p, (vf_param_field)f, theta[j] * F->scale[j]);
}

static int params_ok(const vf_params *p)
{
    return vf_params_validate(p, VF_PARAM_ALL, NULL) == VF_OK;
}

/* The constraints of run R at v: c (nv) and, if cv != NULL, their
 * row-major Jacobian; the minimum's place for a k_c run in *wc (found when
 * find_min, else used as given). */
static int constraints(const fit_ctx *F, const fit_run *R, const vf_params *p0, const double *v,
                       double *c, double *cv, fwhere *wc, int find_min)
{
    const int n2 = 2 * R->cyc.n, nv = R->nv;
    vf_params p = *p0;
    if (R->kind == VF_FIT_RUN_KC) {
        p.k_n_per_m = R->k_ref * v[n2];
        if (!(p.k_n_per_m > 0.0))
            return 0;
    }
    double J[NV_MAX * NV_MAX];
    if (!vf_cycle_residuals(&p, &R->cyc, v, c, cv ? J : NULL))
        return 0;
    if (cv) {
        for (int i = 0; i < n2; ++i)
            for (int j = 0; j < n2; ++j)
                cv[i * nv + j] = J[i + n2 * j];
    }
    if (R->kind != VF_FIT_RUN_KC)
        return 1;
    double fmin, fmax, g[NV_MAX];
    fwhere wmax;
    if (find_min && !force_range(&p, &R->cyc, v, &fmin, wc, &fmax, &wmax))
        return 0;
    if (!force_at(&p, &R->cyc, v, wc, &fmin, cv ? g : NULL))
        return 0;
    c[n2] = fmin / R->F_ref;
    if (!cv)
        return isfinite(c[n2]);
    for (int j = 0; j < n2; ++j)
        cv[n2 * nv + j] = g[j] / R->F_ref;
    /* the kappa column by central differences at fixed v */
    const double h = 1e-6;
    double cp[NV_MAX], cm[NV_MAX], vv[NV_MAX];
    memcpy(vv, v, sizeof(double) * (size_t)nv);
    vv[n2] = v[n2] + h;
    if (!constraints(F, R, p0, vv, cp, NULL, wc, 0))
        return 0;
    vv[n2] = v[n2] - h;
    if (!constraints(F, R, p0, vv, cm, NULL, wc, 0))
        return 0;
    for (int i = 0; i < nv; ++i)
        cv[i * nv + n2] = (cp[i] - cm[i]) / (2.0 * h);
    return 1;
}

/* The data rows of run R at v (after the Newton correction): d (ndata) and,
 * if dv != NULL, their row-major Jacobian in v. The extrema's places in
 * wmin / wmax are found when find, else used as given. */
static int data_rows(const fit_run *R, const vf_params *p, const double *v, double *d,
                     double *dv, fwhere *wmin, fwhere *wmax, int find)
{
    const int nv = R->nv, n2 = 2 * R->cyc.n;
    if (dv)
        memset(dv, 0, sizeof(double) * (size_t)(R->ndata * nv));
    if (R->kind == VF_FIT_RUN_KC) {
        d[0] = (R->k_ref * v[n2] - R->meas[0]) * R->wt[0];
        if (dv)
            dv[n2] = R->k_ref * R->wt[0];
        return isfinite(d[0]);
    }
    double mean = NAN, fmin = NAN, fmax = NAN;
    double gmean[NV_MAX], gmin[NV_MAX], gmax[NV_MAX];
    int need_range = 0;
    for (int k = 0; k < R->ndata; ++k)
        need_range |= R->q[k] != VF_FIT_MEAN;
    for (int k = 0; k < R->ndata; ++k)
        if (R->q[k] == VF_FIT_MEAN && !mean_force(p, &R->cyc, v, &mean, dv ? gmean : NULL))
            return 0;
    if (need_range) {
        double a, b;
        if (find && !force_range(p, &R->cyc, v, &a, wmin, &b, wmax))
            return 0;
        if (!force_at(p, &R->cyc, v, wmin, &fmin, dv ? gmin : NULL) ||
            !force_at(p, &R->cyc, v, wmax, &fmax, dv ? gmax : NULL))
            return 0;
    }
    for (int k = 0; k < R->ndata; ++k) {
        const int q = R->q[k];
        const double pred = q == VF_FIT_MEAN ? mean : (q == VF_FIT_MIN ? fmin : fmax);
        const double *g = q == VF_FIT_MEAN ? gmean : (q == VF_FIT_MIN ? gmin : gmax);
        d[k] = (pred - R->meas[k]) * R->wt[k];
        if (!isfinite(d[k]))
            return 0;
        if (dv)
            for (int j = 0; j < n2; ++j)
                dv[k * nv + j] = g[j] * R->wt[k];
    }
    return 1;
}

/* c and d of run R at theta (fixed v, vp and extremum places) */
static int rows_at(const fit_ctx *F, const fit_run *R, const double *theta, const double *v,
                   const double *vp, fwhere *wc, fwhere *wmin, fwhere *wmax, double *c,
                   double *d)
{
    vf_params p;
    run_params(F, theta, R, &p);
    if (!params_ok(&p))
        return 0;
    return constraints(F, R, &p, v, c, NULL, wc, 0) &&
           data_rows(R, &p, vp, d, NULL, wmin, wmax, 0);
}

/* The cycle of run R at p solved from v by Newton's method on its
 * conditions: u, with c_v's LU at u (lu, piv) and c(u) in cu. 0 if it
 * does not converge in a few steps (the point cannot be evaluated). */
static int project(const fit_ctx *F, const fit_run *R, const vf_params *p, const double *v,
                   const double *c0, const double *cv0, double *u, double *cu, double *lu,
                   int *piv, fwhere *wc)
{
    const int nv = R->nv;
    double c[NV_MAX], cv[NV_MAX * NV_MAX], cmax = 0.0;
    memcpy(u, v, sizeof(double) * (size_t)nv);
    memcpy(c, c0, sizeof(double) * (size_t)nv);
    memcpy(cv, cv0, sizeof(double) * (size_t)(nv * nv));
    for (int i = 0; i < nv; ++i)
        cmax = fmax(cmax, fabs(c[i]));
    /* Newton until the residual is at its rounding level (the step stops
     * shrinking) or 1e-14 */
    double last = INFINITY;
    for (int it = 0; it < 8 && cmax > 1e-14; ++it) {
        memcpy(lu, cv, sizeof(double) * (size_t)(nv * nv));
        if (!lu_factor(lu, nv, piv))
            return 0;
        double d[NV_MAX], dmax = 0.0, umax = 1.0;
        memcpy(d, c, sizeof(double) * (size_t)nv);
        lu_solve(lu, nv, piv, d);
        for (int i = 0; i < nv; ++i) {
            dmax = fmax(dmax, fabs(d[i]));
            umax = fmax(umax, fabs(u[i]));
        }
        if (dmax > 0.5 * last && dmax <= 1e-10 * umax)
            break; /* rounding: no further progress */
        for (int i = 0; i < nv; ++i)
            u[i] -= d[i];
        last = dmax;
        if (!constraints(F, R, p, u, c, cv, wc, 1))
            return 0;
        cmax = 0.0;
        for (int i = 0; i < nv; ++i)
            cmax = fmax(cmax, fabs(c[i]));
        if (dmax <= 1e-14 * umax)
            break;
    }
    memcpy(lu, cv, sizeof(double) * (size_t)(nv * nv));
    if (!lu_factor(lu, nv, piv))
        return 0;
    memcpy(cu, c, sizeof(double) * (size_t)nv);
    /* the certification's tolerance on the conditions */
    return cmax <= 1e-10;
}

/* The block function of fit_lsq.h: residuals [c(v); d(u)] with u the cycle
 * solved from v (project), and Jacobians J_v = [c_v; 0],
 * J_theta = [c_theta; G], G = d_theta - d_v c_v^-1 c_theta at u. The data
 * rows are then the reduced residuals of theta alone (variable projection)
 * and the cycle conditions are Newton steps in v; c_theta of the c rows is
 * taken at u, which differs from v by O(|c|). */
static int block_fn(void *user, long b, const double *v, const double *theta, double *r,
                    double *Jv, double *Jt)
{
    const fit_ctx *F = user;
    const fit_run *R = &F->fr[b];
    const int nv = R->nv, nd = R->ndata, P = F->np;
    vf_params p;
    run_params(F, theta, R, &p);
    if (!params_ok(&p))
        return 0;
    double c[NV_MAX], cv[NV_MAX * NV_MAX], lu[NV_MAX * NV_MAX], u[NV_MAX], cu[NV_MAX];
    int piv[NV_MAX] = {0};
    fwhere wc = {0, -1, NAN}, wmin = {0, -1, NAN}, wmax = {0, -1, NAN};
    if (!constraints(F, R, &p, v, c, cv, &wc, 1))
        return 0;
    if (!project(F, R, &p, v, c, cv, u, cu, lu, piv, &wc))
        return 0;
    double d[VF_FIT_NQ], dv[VF_FIT_NQ * NV_MAX];
    if (!data_rows(R, &p, u, d, Jt ? dv : NULL, &wmin, &wmax, 1))
        return 0;
    for (int i = 0; i < nv; ++i)
        r[i] = CYCLE_WEIGHT * c[i];
    for (int k = 0; k < nd; ++k)
        r[nv + k] = d[k];
    if (Jv) {
        for (int i = 0; i < nv * nv; ++i)
            Jv[i] = CYCLE_WEIGHT * cv[i];
        memset(Jv + nv * nv, 0, sizeof(double) * (size_t)(nd * nv));
    }
    if (!Jt)
        return 1;
    /* c_theta, d_theta at u by central differences (one-sided at a domain edge) */
    double cth[NV_MAX * P_MAX], dth[VF_FIT_NQ * P_MAX];
    for (int j = 0; j < P; ++j) {
        double tp[P_MAX], tm[P_MAX];
        memcpy(tp, theta, sizeof(double) * (size_t)P);
        memcpy(tm, theta, sizeof(double) * (size_t)P);
        const double h = F->h * fmax(1.0, fabs(theta[j]));
        tp[j] += h;
        tm[j] -= h;
        double cp[NV_MAX], cm[NV_MAX], dp[VF_FIT_NQ], dm[VF_FIT_NQ];
        const int okp = rows_at(F, R, tp, u, u, &wc, &wmin, &wmax, cp, dp);
        const int okm = rows_at(F, R, tm, u, u, &wc, &wmin, &wmax, cm, dm);
        if (!okp || !okm) {
            if (!okp && !okm)
                return 0;
            /* one-sided against the centre */
            const double *cs = okp ? cp : cm, *ds = okp ? dp : dm;
            const double sgn = okp ? 1.0 : -1.0;
            for (int i = 0; i < nv; ++i)
                cth[i * P + j] = sgn * (cs[i] - cu[i]) / h;
            for (int k = 0; k < nd; ++k)
                dth[k * P + j] = sgn * (ds[k] - d[k]) / h;
            continue;
        }
        for (int i = 0; i < nv; ++i)
            cth[i * P + j] = (cp[i] - cm[i]) / (2.0 * h);
        for (int k = 0; k < nd; ++k)
            dth[k * P + j] = (dp[k] - dm[k]) / (2.0 * h);
    }
    /* G = d_theta - d_v c_v^-1 c_theta */
    double X[NV_MAX * P_MAX];
    for (int j = 0; j < P; ++j) {
        double col[NV_MAX];
        for (int i = 0; i < nv; ++i)
            col[i] = cth[i * P + j];
        lu_solve(lu, nv, piv, col);
        for (int i = 0; i < nv; ++i)
            X[i * P + j] = col[i];
    }
    for (int i = 0; i < nv * P; ++i)
        Jt[i] = CYCLE_WEIGHT * cth[i];
    for (int k = 0; k < nd; ++k)
        for (int j = 0; j < P; ++j) {
            double s2 = dth[k * P + j];
            for (int i = 0; i < nv; ++i)
                s2 -= dv[k * nv + i] * X[i * P + j];
            Jt[(nv + k) * P + j] = s2;
        }
    return 1;
}

/* ---- input checks --------------------------------------------------------- */

#define FAIL(...)                                                             \
    do {                                                                      \
        vf_msg(out->message, sizeof out->message, __VA_ARGS__);               \
        return out->status = VF_ERR_INVALID_INPUT;                            \
    } while (0)

static const char *qname(int q)
{
    static const char *const names[VF_FIT_NQ] = {"force_mean_n", "force_min_n", "force_max_n",
                                                 "k_c_n_per_m"};
    return names[q];
}

/* The fitted parameters: fields, each coefficient fitted once (their union
 * in *seen), bounds, one start value per shorthand within its bounds. */
static vf_status check_fit_params(const vf_params *start, const vf_fit_param *params, int np,
                                  vf_fit_result *out, unsigned *seen_out)
{
    unsigned seen = 0;
    for (int j = 0; j < np; ++j) {
        const vf_fit_param *q = &params[j];
        if (!q->fields)
            FAIL("parameter %d has no field", j + 1);
        if (q->fields & seen) {
            for (int i = 0; i < j; ++i)
                if (params[i].fields & q->fields)
                    FAIL("%s and %s both fit %s: fit each coefficient once", params[i].name,
                         q->name, vf_param_name((vf_param_field)__builtin_ctz(params[i].fields & q->fields)));
        }
        seen |= q->fields;
        if (!(q->lo <= q->hi))
            FAIL("%s: lower bound %g above upper bound %g", q->name, q->lo, q->hi);
        double v0 = NAN;
        for (int f = 0; f < VF_PARAM_COUNT; ++f) {
            if (!(q->fields & VF_PARAM_BIT(f)))
                continue;
            const double v = vf_param_get(start, (vf_param_field)f);
            if (isnan(v0))
                v0 = v;
            else if (v != v0)
                FAIL("%s fits one value shared by the coefficients it names, but their start "
                     "values differ (%s = %g, %s = %g)",
                     q->name, vf_param_name((vf_param_field)__builtin_ctz(q->fields)), v0,
                     vf_param_name((vf_param_field)f), v);
        }
        if (!(v0 >= q->lo && v0 <= q->hi))
            FAIL("%s: the start value %g is outside the bounds [%g, %g]", q->name, v0, q->lo,
                 q->hi);
    }
    *seen_out = seen;
    return VF_OK;
}

/* Run i's speed, manipulator, mass and measured values for its kind. */
static vf_status check_run_values(const vf_fit_run *r, long i, int fit_k, vf_fit_result *out)
{
    if (!(r->omega_rad_s > 0.0) || !isfinite(r->omega_rad_s))
        FAIL("run %ld: omega_rad_s must be a positive number, got %g", i + 1, r->omega_rad_s);
    if (!isnan(r->k_n_per_m) && !(r->k_n_per_m > 0.0 && isfinite(r->k_n_per_m)))
        FAIL("run %ld: k_n_per_m must be > 0, got %g", i + 1, r->k_n_per_m);
    if (!isnan(r->b_n_s_per_m) && !(r->b_n_s_per_m >= 0.0 && isfinite(r->b_n_s_per_m)))
        FAIL("run %ld: b_n_s_per_m must be >= 0, got %g", i + 1, r->b_n_s_per_m);
    if (!isnan(r->object_mass_kg) && !(r->object_mass_kg >= 0.0))
        FAIL("run %ld: object_mass_kg must be >= 0, got %g", i + 1, r->object_mass_kg);
    if (r->kind == VF_FIT_RUN_KC) {
        if (!(r->value[VF_FIT_KC] > 0.0 && isfinite(r->value[VF_FIT_KC])))
            FAIL("run %ld: a k_c observation needs k_c_n_per_m > 0", i + 1);
        if (fit_k)
            FAIL("run %ld: k cannot be fitted with a k_c observation (there k is what is "
                 "measured)",
                 i + 1);
    } else {
        if (!isfinite(r->value[VF_FIT_MEAN]) || !(r->value[VF_FIT_MEAN] > 0.0))
            FAIL("run %ld: force_mean_n must be a positive number, got %g", i + 1,
                 r->value[VF_FIT_MEAN]);
        if (!isnan(r->value[VF_FIT_KC]))
            FAIL("run %ld: a force run has no k_c", i + 1);
        if (vf_fit_run_detached(r))
            FAIL("run %ld: the measured minimum force %g N is indistinguishable from 0 (%s): "
                 "the manipulator lets go or pushes in impacts, and the model's steady push "
                 "keeps contact; the run is refused",
                 i + 1, r->value[VF_FIT_MIN],
                 isnan(r->sd[VF_FIT_MIN]) ? "below 1 % of the mean" : "within 3 sd of 0");
        /* min <= mean <= max is not checked: with noise independent
         * per value, a small ripple can come out inverted */
    }
    return VF_OK;
}

/* Run i's sds: finite, > 0, only for given values, and given for every
 * value or none (*with_sd: -1 until a value is seen, then whether it had one). */
static vf_status check_run_sds(const vf_fit_run *r, long i, int *with_sd, vf_fit_result *out)
{
    for (int q = 0; q < VF_FIT_NQ; ++q) {
        if (isnan(r->value[q])) {
            if (!isnan(r->sd[q]))
                FAIL("run %ld: an sd for %s, which is not given", i + 1, qname(q));
            continue;
        }
        if (!isfinite(r->value[q]))
            FAIL("run %ld: %s is not finite", i + 1, qname(q));
        const int has = !isnan(r->sd[q]);
        if (has && !(r->sd[q] > 0.0 && isfinite(r->sd[q])))
            FAIL("run %ld: the sd of %s must be > 0, got %g", i + 1, qname(q), r->sd[q]);
        if (*with_sd < 0)
            *with_sd = has;
        else if (*with_sd != has)
            FAIL("run %ld: %s %s an sd while other values %s: give an sd for every "
                 "measured value or for none",
                 i + 1, qname(q), has ? "has" : "has no", has ? "have none" : "have one");
    }
    return VF_OK;
}

/* Run i against a fitted k or b: the data may give it, one value for all
 * force runs (the first seen in *k0, *b0). */
static vf_status check_run_manipulator(const vf_fit_run *r, long i, int fit_k, int fit_b,
                                       double *k0, double *b0, vf_fit_result *out)
{
    /* a fitted k or b is one manipulator: the data may give it, once */
    const int fit_kb[2] = {fit_k, fit_b};
    const double kb[2] = {r->k_n_per_m, r->b_n_s_per_m};
    double *first[2] = {k0, b0};
    for (int m = 0; m < 2; ++m) {
        if (r->kind != VF_FIT_RUN_FORCE || !fit_kb[m] || isnan(kb[m]))
            continue;
        if (isnan(*first[m]))
            *first[m] = kb[m];
        else if (kb[m] != *first[m])
            FAIL("run %ld: %s is fitted as one manipulator shared by all runs, but the data "
                 "gives it per run (%g and %g)",
                 i + 1, m ? "b" : "k", *first[m], kb[m]);
    }
    return VF_OK;
}

/* The start, the fitted parameters and every run checked: the first
 * problem in out->message. */
static vf_status check_inputs(const vf_params *start, const vf_fit_run *runs, long nruns,
                              const vf_fit_param *params, int np, vf_fit_result *out,
                              int *sd_given)
{
    vf_error pe;
    if (vf_params_validate(start, VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_OMEGA), &pe) != VF_OK)
        FAIL("start %s: %s", pe.name, pe.message);
    if (np < 1 || np > VF_FIT_MAX_PARAMS)
        FAIL("fit 1 to %d parameters, not %d", VF_FIT_MAX_PARAMS, np);
    if (nruns < np)
        FAIL("%ld run%s for %d fitted parameters: a fit needs at least as many runs as "
             "parameters",
             nruns, nruns == 1 ? "" : "s", np);
    unsigned seen = 0;
    if (check_fit_params(start, params, np, out, &seen) != VF_OK)
        return out->status;
    const int fit_k = (seen & VF_PARAM_BIT(VF_PARAM_k)) != 0;
    const int fit_b = (seen & VF_PARAM_BIT(VF_PARAM_b)) != 0;
    int with_sd = -1;
    double k0 = NAN, b0 = NAN;
    for (long i = 0; i < nruns; ++i) {
        const vf_fit_run *r = &runs[i];
        if (check_run_values(r, i, fit_k, out) != VF_OK ||
            check_run_sds(r, i, &with_sd, out) != VF_OK ||
            check_run_manipulator(r, i, fit_k, fit_b, &k0, &b0, out) != VF_OK)
            return out->status;
    }
    *sd_given = with_sd > 0;
    return VF_OK;
}

/* ---- the driver ------------------------------------------------------------ */

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The start state of run R at p: its cycle and v; the start status. */
static vf_status start_state(vf_steady_workspace *ws, const vf_fit_options *o, const vf_params *p,
                             fit_run *R, double *v)
{
    vf_steady st;
    if (R->kind == VF_FIT_RUN_KC) {
        vf_kc kc;
        const vf_status s = vf_kc_compute(ws, p, &o->steady, &kc);
        if (s != VF_OK)
            return s;
        if (!isfinite(kc.k_c_n_per_m) || kc.beyond != VF_ERR_DETACHES)
            return VF_ERR_NO_PERMISSIBLE_K;
        st = kc.at_kc;
        R->k_ref = R->meas[0];
        R->F_ref = st.force_mean_n;
        v[2 * st.nphases] = kc.k_c_n_per_m / R->k_ref;
    } else {
        const vf_status s = vf_steady_solve(ws, p, &o->steady, &st);
        if (s != VF_OK)
            return s;
    }
    if (!vf_cycle_from_steady(&st, &R->cyc))
        return VF_ERR_PHASE_ORDER;
    vf_params pk = *p;
    if (R->kind == VF_FIT_RUN_KC)
        pk.k_n_per_m = R->k_ref * v[2 * st.nphases];
    vf_cycle_pack(&pk, &R->cyc, v);
    R->nv = 2 * R->cyc.n + (R->kind == VF_FIT_RUN_KC);
    return VF_OK;
}

/* the largest constraint residual of run R at v into *max_res */
static void constraint_norm(const fit_ctx *F, const fit_run *R, const vf_params *p,
                            const double *v, double *max_res)
{
    double cc[NV_MAX];
    fwhere wc;
    if (!constraints(F, R, p, v, cc, NULL, &wc, 1)) {
        *max_res = INFINITY;
        return;
    }
    for (int i = 0; i < R->nv; ++i)
        *max_res = fmax(*max_res, fabs(cc[i]));
}

/* A certified state of another shape for run R at p: kept in R->new_* for
 * a refit. */
static void offer_shape(fit_run *R, const vf_params *p, const vf_steady *st, double kappa)
{
    vf_cycle nc;
    if (!vf_cycle_from_steady(st, &nc))
        return;
    if (nc.n == R->cyc.n && memcmp(nc.mode, R->cyc.mode, sizeof(int) * (size_t)nc.n) == 0)
        return;
    R->reshape = 1;
    R->new_cyc = nc;
    vf_params pk = *p;
    if (R->kind == VF_FIT_RUN_KC)
        pk.k_n_per_m = R->k_ref * kappa;
    vf_cycle_pack(&pk, &nc, R->new_v);
    if (R->kind == VF_FIT_RUN_KC)
        R->new_v[2 * nc.n] = kappa;
}

/* Certifies run R at the fitted theta by the independent checks of
 * steady.c / cycle.c (and the k_c search of inverse.c for a k_c run),
 * polishing its cycle in v; fills rr with the certified predictions. */
static vf_status certify_run(const fit_ctx *F, vf_steady_workspace *ws, vf_tinyn *tn,
                             const vf_fit_options *o, const double *theta, fit_run *R, double *v,
                             vf_fit_run_result *rr, double *max_res)
{
    vf_params p;
    run_params(F, theta, R, &p);
    R->reshape = 0;
    for (int q = 0; q < VF_FIT_NQ; ++q)
        rr->predicted[q] = rr->residual[q] = NAN;
    rr->cycle_shape[0] = '\0';
    if (!params_ok(&p))
        return rr->status = VF_ERR_INVALID_INPUT;
    const int n2 = 2 * R->cyc.n;
    if (R->kind == VF_FIT_RUN_KC) {
        constraint_norm(F, R, &p, v, max_res);
        vf_kc kc;
        const vf_status s = vf_kc_compute(ws, &p, &o->steady, &kc);
        rr->predicted[VF_FIT_KC] = kc.k_c_n_per_m;
        rr->residual[VF_FIT_KC] = (kc.k_c_n_per_m - R->meas[0]) * R->wt[0];
        if (s != VF_OK)
            return rr->status = s;
        snprintf(rr->cycle_shape, sizeof rr->cycle_shape, "%s", kc.at_kc.cycle_shape);
        const double kfit = R->k_ref * v[n2];
        offer_shape(R, &p, &kc.at_kc, kc.k_c_n_per_m / R->k_ref);
        if (!(fabs(kc.k_c_n_per_m / kfit - 1.0) <= 1e-6) || kc.beyond != VF_ERR_DETACHES ||
            R->reshape)
            return rr->status = VF_ERR_FIT_NOT_CERTIFIED;
        return rr->status = VF_OK;
    }
    vf_steady st;
    vf_cycle c = R->cyc;
    vf_cycle_unpack(&p, v, &c);
    const vf_status s = vf_cycle_solve(tn, &p, &o->steady, &c, &st);
    if (s == VF_OK) {
        /* the polished cycle is the run's state from now on */
        vf_cycle_pack(&p, &c, v);
        constraint_norm(F, R, &p, v, max_res);
    } else {
        constraint_norm(F, R, &p, v, max_res);
        /* what is certified here, whatever the shape */
        vf_steady any;
        if (vf_steady_solve(ws, &p, &o->steady, &any) == VF_OK)
            offer_shape(R, &p, &any, NAN);
    }
    snprintf(rr->cycle_shape, sizeof rr->cycle_shape, "%s", st.cycle_shape);
    rr->predicted[VF_FIT_MEAN] = st.force_mean_n;
    rr->predicted[VF_FIT_MIN] = st.force_min_n;
    rr->predicted[VF_FIT_MAX] = st.force_max_n;
    for (int k = 0; k < R->ndata; ++k)
        rr->residual[R->q[k]] = (rr->predicted[R->q[k]] - R->meas[k]) * R->wt[k];
    return rr->status = s;
}

/* list of runs (1-based) with a failing status, for a message */
static void list_runs(char *buf, size_t n, const vf_fit_run_result *rr, const fit_run *fr,
                      long nfr, int use_start)
{
    size_t len = strlen(buf);
    int shown = 0;
    long more = 0;
    for (long b = 0; b < nfr; ++b) {
        const vf_status s = use_start ? fr[b].start_status : rr[fr[b].index].status;
        if (s == VF_OK)
            continue;
        if (shown < 8) {
            const int w = snprintf(buf + len, n - len, "%s run %ld (%s)", shown ? "," : "",
                                   fr[b].index + 1, vf_status_str(s));
            if (w > 0 && (size_t)w < n - len)
                len += (size_t)w;
            ++shown;
        } else {
            ++more;
        }
    }
    if (more && len < n)
        snprintf(buf + len, n - len, " and %ld more", more);
}

/* the reduced Fisher matrix S = sum G'G (scaled theta) at the current point */
static int fisher(const fit_ctx *F, const double *v, const double *theta, double *S)
{
    const int P = F->np;
    memset(S, 0, sizeof(double) * (size_t)(P * P));
    double r[NR_MAX], Jt[NR_MAX * P_MAX];
    for (long b = 0; b < F->nfr; ++b) {
        const fit_run *R = &F->fr[b];
        if (!block_fn((void *)F, b, v + R->offset, theta, r, NULL, Jt))
            return 0;
        for (int k = R->nv; k < R->nv + R->ndata; ++k)
            for (int i = 0; i < P; ++i)
                for (int j = 0; j < P; ++j)
                    S[i * P + j] += Jt[k * P + i] * Jt[k * P + j];
    }
    return 1;
}

/* Identifiability from S: the condition index of S scaled to unit diagonal
 * and the parameters in every combination above max_condition (components
 * of at least 0.3 in its unit eigenvector). */
static unsigned identifiability(const double *S, int P, double max_condition, double *cond)
{
    double Sh[P_MAX * P_MAX], w[P_MAX], V[P_MAX * P_MAX], dmax = 0.0;
    unsigned bad = 0;
    for (int i = 0; i < P; ++i)
        dmax = fmax(dmax, S[i * P + i]);
    for (int i = 0; i < P; ++i)
        if (!(S[i * P + i] > 1e-28 * dmax))
            bad |= 1u << i; /* no data depends on it */
    if (bad || !(dmax > 0.0)) {
        *cond = INFINITY;
        return bad ? bad : (1u << P) - 1u;
    }
    for (int i = 0; i < P; ++i)
        for (int j = 0; j < P; ++j)
            Sh[i * P + j] = S[i * P + j] / sqrt(S[i * P + i] * S[j * P + j]);
    sym_eigen(Sh, P, w, V);
    double wmax = 0.0;
    for (int i = 0; i < P; ++i)
        wmax = fmax(wmax, w[i]);
    *cond = 1.0;
    for (int e = 0; e < P; ++e) {
        const double ci = w[e] > 0.0 ? sqrt(wmax / w[e]) : INFINITY;
        *cond = fmax(*cond, ci);
        if (!(ci <= max_condition))
            for (int j = 0; j < P; ++j)
                if (fabs(V[j * P + e]) >= 0.3)
                    bad |= 1u << j;
    }
    return bad;
}

static vf_arrow *build(fit_ctx *F, double *v, double *theta, const double *lo, const double *hi,
                       int **sizes, int **nres, char *err, int nerr)
{
    free(*sizes);
    free(*nres);
    *sizes = malloc(sizeof(int) * (size_t)F->nfr);
    *nres = malloc(sizeof(int) * (size_t)F->nfr);
    if (!*sizes || !*nres)
        return NULL;
    for (long b = 0; b < F->nfr; ++b) {
        (*sizes)[b] = F->fr[b].nv;
        (*nres)[b] = F->fr[b].nv + F->fr[b].ndata;
    }
    vf_arrow_problem pb = {F->nfr, *sizes, *nres, v, F->np, theta, lo, hi, block_fn, F};
    return vf_arrow_new(&pb, err, nerr);
}

/* ---- the driver's steps ---------------------------------------------------- */

/* What vf_fit_solve works on: the problem, its unknowns and the solver's
 * state, from the checked inputs to the result. */
typedef struct {
    fit_ctx F;
    double theta[P_MAX], lo[P_MAX], hi[P_MAX]; /* scaled: in units of F.scale */
    int sd_given;
    double sd0;                 /* the unit weight without sd (N) */
    double *v;                  /* the runs' unknowns, block after block */
    vf_steady_workspace *ws;
    vf_tinyn *tn;
    vf_fit_run_result *rr;      /* runs_out, or a private array without one */
    int *sizes, *nres;
    vf_arrow *A;
    char err[256];
    vf_arrow_summary sum;       /* of the last ceres::Solve */
    double initial_cost;        /* of the first */
} fit_work;

/* Clears *out: every statistic NaN until computed, the start as fitted. */
static void result_init(vf_fit_result *out, const vf_params *start, int np)
{
    memset(out, 0, sizeof *out);
    out->nparams = np > 0 && np <= VF_FIT_MAX_PARAMS ? np : 0;
    out->fitted = *start;
    out->condition_index = out->chi2 = out->reduced_chi2 = NAN;
    out->sd_assumed_n = out->sd_estimated_n = NAN;
    out->max_cycle_residual = NAN;
    for (int j = 0; j < VF_FIT_MAX_PARAMS; ++j) {
        out->start[j] = out->value[j] = out->standard_error[j] = NAN;
        for (int k = 0; k < VF_FIT_MAX_PARAMS; ++k)
            out->covariance[j * VF_FIT_MAX_PARAMS + k] =
                out->correlation[j * VF_FIT_MAX_PARAMS + k] = NAN;
    }
}

/* The start in *st0, with a fitted k or b from the data's value where it
 * gives one. */
static void start_from_data(const vf_params *start, const vf_fit_run *runs, long nruns,
                            const vf_fit_param *params, int np, vf_params *st0)
{
    /* a fitted k or b starts from the data's value where it gives one (the
     * same for every run: check_inputs) */
    *st0 = *start;
    for (int j = 0; j < np && j < VF_FIT_MAX_PARAMS; ++j)
        for (long i = nruns - 1; i >= 0; --i) {
            if (runs[i].kind != VF_FIT_RUN_FORCE)
                continue;
            if ((params[j].fields & VF_PARAM_BIT(VF_PARAM_k)) && !isnan(runs[i].k_n_per_m))
                st0->k_n_per_m = runs[i].k_n_per_m;
            if ((params[j].fields & VF_PARAM_BIT(VF_PARAM_b)) && !isnan(runs[i].b_n_s_per_m))
                st0->b_n_s_per_m = runs[i].b_n_s_per_m;
        }
}

/* The problem's context and the scaled start theta with its bounds; the
 * names and start values into out. */
static void init_context(fit_work *W, const vf_params *start, const vf_fit_run *runs,
                         const vf_fit_param *params, int np, vf_fit_result *out)
{
    fit_ctx *F = &W->F;
    memset(F, 0, sizeof *F);
    F->start = *start;
    F->runs = runs;
    F->params = params;
    F->np = np;
    F->h = 1e-6;
    for (int j = 0; j < np; ++j) {
        snprintf(out->name[j], sizeof out->name[j], "%s", params[j].name);
        const double v0 = vf_param_get(start, (vf_param_field)__builtin_ctz(params[j].fields));
        out->start[j] = v0;
        F->scale[j] = v0 != 0.0 ? fabs(v0) : 1.0;
        W->theta[j] = v0 / F->scale[j];
        /* every fittable parameter is >= 0 (> 0 where the evaluation's
         * validation says so) */
        W->lo[j] = fmax(params[j].lo, 0.0) / F->scale[j];
        W->hi[j] = params[j].hi / F->scale[j];
    }
}

/* The unit weight without sd into *sd0_n: 1 % of the median mean force. */
static vf_status assumed_sd(const vf_fit_run *runs, long nruns, double *sd0_n)
{
    /* unit weights without sd: 1 % of the median mean force, 1 % of a k_c */
    *sd0_n = NAN;
    double *m = malloc(sizeof(double) * (size_t)nruns);
    long nm = 0;
    if (!m)
        return VF_ERR_NO_MEMORY;
    for (long i = 0; i < nruns; ++i)
        if (runs[i].kind == VF_FIT_RUN_FORCE)
            m[nm++] = runs[i].value[VF_FIT_MEAN];
    if (nm) {
        qsort(m, (size_t)nm, sizeof *m, cmp_double);
        *sd0_n = 0.01 * m[nm / 2];
    }
    free(m);
    return VF_OK;
}

/* The work arrays for nruns runs; VF_ERR_NO_MEMORY if one is missing. */
static vf_status work_alloc(fit_work *W, long nruns, vf_fit_run_result *runs_out)
{
    W->F.nfr = nruns;
    W->F.fr = calloc((size_t)nruns, sizeof *W->F.fr);
    W->v = malloc(sizeof(double) * (size_t)nruns * NV_MAX);
    W->ws = vf_steady_workspace_new();
    W->tn = vf_tinyn_new();
    W->rr = runs_out ? runs_out : calloc((size_t)nruns, sizeof *W->rr);
    if (!W->F.fr || !W->v || !W->ws || !W->tn || !W->rr)
        return VF_ERR_NO_MEMORY;
    return VF_OK;
}

/* Frees what work_alloc and the solve took (not runs_out). */
static void work_free(fit_work *W, const vf_fit_run_result *runs_out)
{
    vf_arrow_free(W->A);
    free(W->sizes);
    free(W->nres);
    free(W->F.fr);
    free(W->v);
    vf_steady_workspace_free(W->ws);
    vf_tinyn_free(W->tn);
    if (W->rr != runs_out)
        free(W->rr);
}

/* Every run's measured values and weights, its result cleared; the count
 * of values and the dof into out, refused without sd and without a dof. */
static vf_status setup_runs(fit_work *W, vf_fit_result *out)
{
    fit_ctx *F = &W->F;
    const int P = F->np;
    /* the measured values of every run and their weights */
    long nmeas = 0;
    for (long i = 0; i < F->nfr; ++i) {
        fit_run *R = &F->fr[i];
        const vf_fit_run *in = &F->runs[i];
        R->index = i;
        R->kind = in->kind;
        for (int q = 0; q < VF_FIT_NQ; ++q) {
            if (isnan(in->value[q]))
                continue;
            R->q[R->ndata] = q;
            R->meas[R->ndata] = in->value[q];
            const double sd =
                W->sd_given ? in->sd[q] : (q == VF_FIT_KC ? 0.01 * in->value[q] : W->sd0);
            R->wt[R->ndata++] = 1.0 / sd;
        }
        nmeas += R->ndata;
        W->rr[i].status = W->rr[i].start_status = VF_OK;
        for (int q = 0; q < VF_FIT_NQ; ++q)
            W->rr[i].predicted[q] = W->rr[i].residual[q] = NAN; /* until fitted */
    }
    out->measurements = nmeas;
    out->dof = nmeas - P;
    if (!W->sd_given && out->dof < 1) {
        vf_msg(out->message, sizeof out->message,
               "%ld measured values for %d parameters and no sd: nothing is left to estimate the "
               "noise from; give the sd of each value",
               nmeas, P);
        return VF_ERR_INVALID_INPUT;
    }
    return VF_OK;
}

/* Every run's certified state at the start, laid out in W->v; the runs
 * without one named. */
static vf_status start_states(fit_work *W, const vf_fit_options *o, vf_fit_result *out)
{
    fit_ctx *F = &W->F;
    /* the start: a certified state for every run */
    long off = 0, nbad = 0;
    for (long b = 0; b < F->nfr; ++b) {
        fit_run *R = &F->fr[b];
        vf_params p;
        run_params(F, W->theta, R, &p);
        R->offset = off;
        R->start_status = start_state(W->ws, o, &p, R, W->v + off);
        W->rr[R->index].start_status = R->start_status;
        if (R->start_status != VF_OK) {
            ++nbad;
            continue;
        }
        off += R->nv;
    }
    if (nbad) {
        vf_msg(out->message, sizeof out->message,
               "%ld run%s without a certified state at the start parameters:", nbad,
               nbad == 1 ? "" : "s");
        list_runs(out->message, sizeof out->message, W->rr, F->fr, F->nfr, 1);
        /* no fit: each run's status is its start's */
        for (long b = 0; b < F->nfr; ++b)
            W->rr[F->fr[b].index].status = F->fr[b].start_status;
        return VF_ERR_FIT_START;
    }
    return VF_OK;
}

/* Certifies every run at the fitted theta; the count found in another shape. */
static long certify_all(fit_work *W, const vf_fit_options *o, vf_fit_result *out)
{
    fit_ctx *F = &W->F;
    /* certify every run at the fitted parameters */
    long reshaped = 0;
    double maxr = 0.0;
    out->runs_not_certified = 0;
    for (long b = 0; b < F->nfr; ++b) {
        certify_run(F, W->ws, W->tn, o, W->theta, &F->fr[b], W->v + F->fr[b].offset,
                    &W->rr[F->fr[b].index], &maxr);
        reshaped += F->fr[b].reshape;
        out->runs_not_certified += W->rr[F->fr[b].index].status != VF_OK;
    }
    out->max_cycle_residual = maxr;
    return reshaped;
}

/* Lays the blocks in v out again with the reshaped runs' new unknowns. */
static vf_status relayout_blocks(fit_ctx *F, double *v)
{
    /* a run is certified in another shape: lay the blocks out again
     * with its new unknowns and refit from here */
    double *nv = malloc(sizeof(double) * (size_t)F->nfr * NV_MAX);
    if (!nv)
        return VF_ERR_NO_MEMORY;
    long off = 0;
    for (long b = 0; b < F->nfr; ++b) {
        fit_run *R = &F->fr[b];
        if (R->reshape) {
            R->cyc = R->new_cyc;
            R->nv = 2 * R->cyc.n + (R->kind == VF_FIT_RUN_KC);
            memcpy(nv + off, R->new_v, sizeof(double) * (size_t)R->nv);
            R->reshape = 0;
        } else {
            memcpy(nv + off, v + R->offset, sizeof(double) * (size_t)R->nv);
        }
        R->offset = off;
        off += R->nv;
    }
    memcpy(v, nv, sizeof(double) * (size_t)off);
    free(nv);
    return VF_OK;
}

/* Builds the Ceres problem (via the plugin) and solves it, certifying
 * every run; refits while a run changes its cycle shape. */
static vf_status solve_with_restarts(fit_work *W, const vf_fit_options *o, vf_fit_result *out)
{
    vf_arrow_options ao = {o->max_iterations, o->function_tolerance, o->parameter_tolerance,
                           o->gradient_tolerance, (int)o->linear_solver, o->threads};
    for (int attempt = 0;; ++attempt) {
        vf_arrow_free(W->A);
        W->A = build(&W->F, W->v, W->theta, W->lo, W->hi, &W->sizes, &W->nres, W->err,
                     sizeof W->err);
        if (!W->A) {
            vf_msg(out->message, sizeof out->message, "Ceres: %s",
                   W->err[0] ? W->err : "no memory");
            return VF_ERR_NO_MEMORY;
        }
        vf_arrow_solve(W->A, &ao, &W->sum);
        out->iterations += W->sum.iterations;
        out->solver_s += W->sum.total_s;
        if (isnan(W->initial_cost))
            W->initial_cost = W->sum.initial_cost;
        if (!W->sum.usable) {
            vf_msg(out->message, sizeof out->message, "Ceres: %s", W->sum.message);
            return VF_ERR_NOT_CONVERGED;
        }
        const long reshaped = certify_all(W, o, out);
        if (!reshaped || attempt >= o->max_shape_restarts)
            return VF_OK;
        ++out->shape_restarts;
        if (relayout_blocks(&W->F, W->v) != VF_OK)
            return VF_ERR_NO_MEMORY;
    }
}

/* The costs, fitted values and parameters, chi2 and the implied noise. */
static void store_fit(const fit_work *W, const vf_params *start, vf_fit_result *out)
{
    const fit_ctx *F = &W->F;
    const int P = F->np;
    out->initial_cost = W->initial_cost;
    out->final_cost = W->sum.final_cost;
    for (int j = 0; j < P; ++j)
        out->value[j] = W->theta[j] * F->scale[j];
    vf_fit_apply(start, F->params, P, out->value, &out->fitted);
    /* chi2 from the certified predictions */
    out->chi2 = 0.0;
    for (long b = 0; b < F->nfr; ++b)
        for (int k = 0; k < F->fr[b].ndata; ++k) {
            const double r = W->rr[F->fr[b].index].residual[F->fr[b].q[k]];
            out->chi2 += r * r;
        }
    out->reduced_chi2 = out->dof > 0 ? out->chi2 / (double)out->dof : NAN;
    if (!W->sd_given && out->dof > 0)
        out->sd_estimated_n = W->sd0 * sqrt(out->reduced_chi2);
}

/* Marks the parameters in S's weakest combination as unidentifiable. */
static void mark_weakest_combination(const double *S, int P, unsigned *unidentifiable)
{
    /* rank deficient for SuiteSparseQR: the weakest combination */
    double w[P_MAX], V[P_MAX * P_MAX];
    sym_eigen(S, P, w, V);
    int e = 0;
    for (int i = 1; i < P; ++i)
        if (w[i] < w[e])
            e = i;
    for (int j = 0; j < P; ++j)
        if (fabs(V[j * P + e]) >= 0.3)
            *unidentifiable |= 1u << j;
}

/* Identifiability from the reduced Fisher matrix, then Ceres' covariance
 * of scaled theta into cov (*have_cov) where it is identifiable. */
static vf_status identify_and_covariance(fit_work *W, const vf_fit_options *o,
                                         vf_fit_result *out, double *cov, int *have_cov)
{
    const int P = W->F.np;
    /* identifiability from the reduced Fisher matrix */
    double S[P_MAX * P_MAX];
    if (!fisher(&W->F, W->v, W->theta, S)) {
        vf_msg(out->message, sizeof out->message,
               "the Jacobian cannot be evaluated at the fitted parameters");
        return VF_ERR_NOT_CONVERGED;
    }
    out->unidentifiable = identifiability(S, P, o->max_condition, &out->condition_index);
    *have_cov = 0;
    if (!out->unidentifiable && o->covariance) {
        *have_cov = vf_arrow_covariance(W->A, o->threads, cov, W->err, sizeof W->err);
        if (!*have_cov)
            mark_weakest_combination(S, P, &out->unidentifiable);
    }
    return VF_OK;
}

/* The message naming the unidentifiable parameters and what to do. */
static void report_unidentifiable(const fit_work *W, const vf_fit_options *o, int have_cov,
                                  vf_fit_result *out)
{
    const int P = W->F.np;
    const vf_fit_param *params = W->F.params;
    snprintf(out->message, sizeof out->message, "the data cannot determine ");
    size_t len = strlen(out->message);
    int first = 1;
    for (int j = 0; j < P; ++j)
        if (out->unidentifiable & (1u << j)) {
            const int w = snprintf(out->message + len, sizeof out->message - len, "%s%s",
                                   first ? "" : " and ", params[j].name);
            if (w > 0 && (size_t)w < sizeof out->message - len)
                len += (size_t)w;
            first = 0;
        }
    const int several = (out->unidentifiable & (out->unidentifiable - 1u)) != 0;
    snprintf(out->message + len, sizeof out->message - len,
             "%s (condition index %.3g > %g%s): %s", several ? " apart" : "",
             out->condition_index, o->max_condition,
             have_cov || !o->covariance ? "" : "; SuiteSparseQR finds J rank deficient",
             several ? "fix one of them or add data that separates them"
                     : "the data hardly depend on it");
}

/* The covariance (scaled by chi2/dof without sd), standard errors and
 * correlations of the fitted parameters in their units. */
static void store_covariance(const fit_work *W, const double *cov, vf_fit_result *out)
{
    const int P = W->F.np;
    const double *scale = W->F.scale;
    const double f = W->sd_given ? 1.0 : out->reduced_chi2;
    for (int i = 0; i < P; ++i)
        for (int j = 0; j < P; ++j)
            out->covariance[i * VF_FIT_MAX_PARAMS + j] = cov[i * P + j] * f * scale[i] * scale[j];
    for (int i = 0; i < P; ++i)
        out->standard_error[i] = sqrt(out->covariance[i * VF_FIT_MAX_PARAMS + i]);
    for (int i = 0; i < P; ++i)
        for (int j = 0; j < P; ++j)
            out->correlation[i * VF_FIT_MAX_PARAMS + j] =
                out->covariance[i * VF_FIT_MAX_PARAMS + j] /
                (out->standard_error[i] * out->standard_error[j]);
}

/* The status of a fit with its statistics: converged and every run certified. */
static vf_status final_status(const fit_work *W, vf_fit_result *out)
{
    if (!W->sum.converged) {
        vf_msg(out->message, sizeof out->message, "Ceres did not converge: %s", W->sum.message);
        return VF_ERR_NOT_CONVERGED;
    }
    if (out->runs_not_certified) {
        vf_msg(out->message, sizeof out->message,
               "%ld run%s not certified at the fitted parameters:", out->runs_not_certified,
               out->runs_not_certified == 1 ? "" : "s");
        list_runs(out->message, sizeof out->message, W->rr, W->F.fr, W->F.nfr, 0);
        return VF_ERR_FIT_NOT_CERTIFIED;
    }
    return VF_OK;
}

/* The fit with its work allocated: data, start, solve, statistics. */
static vf_status run_fit(fit_work *W, const vf_params *start, const vf_fit_options *o,
                         vf_fit_result *out)
{
    vf_status status = setup_runs(W, out);
    if (status != VF_OK)
        return status;
    status = start_states(W, o, out);
    if (status != VF_OK)
        return status;
    status = solve_with_restarts(W, o, out);
    if (status != VF_OK)
        return status;
    store_fit(W, start, out);
    double cov[P_MAX * P_MAX];
    int have_cov = 0;
    status = identify_and_covariance(W, o, out, cov, &have_cov);
    if (status != VF_OK)
        return status;
    if (out->unidentifiable) {
        report_unidentifiable(W, o, have_cov, out);
        return VF_ERR_UNIDENTIFIABLE;
    }
    if (have_cov)
        store_covariance(W, cov, out);
    return final_status(W, out);
}

vf_status vf_fit_solve(const vf_params *start, const vf_fit_run *runs, long nruns,
                       const vf_fit_param *params, int np, const vf_fit_options *o,
                       vf_fit_result *out, vf_fit_run_result *runs_out)
{
    result_init(out, start, np);
    vf_params st0;
    start_from_data(start, runs, nruns, params, np, &st0);
    start = &st0;
    out->fitted = st0;
    fit_work W;
    memset(&W, 0, sizeof W);
    W.initial_cost = NAN;
    if (check_inputs(start, runs, nruns, params, np, out, &W.sd_given) != VF_OK)
        return out->status;
    out->sd_given = W.sd_given;
    init_context(&W, start, runs, params, np, out);
    if (assumed_sd(runs, nruns, &W.sd0) != VF_OK)
        return out->status = VF_ERR_NO_MEMORY;
    out->sd_assumed_n = W.sd_given ? NAN : W.sd0;
    vf_status status = work_alloc(&W, nruns, runs_out);
    if (status == VF_OK)
        status = run_fit(&W, start, o, out);
    work_free(&W, runs_out);
    return out->status = status;
}
