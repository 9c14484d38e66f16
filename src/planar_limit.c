/* planar_limit.c - the friction limit of three contact points together
 * (planar_limit.h; docs/model.md section 13.4): its gauge, which decides
 * stick, and the breakaway acceleration of maximum dissipation, which
 * decides how a body at rest starts to slip. Both are small convex
 * problems whose only non-smooth points are the pivot twists; those are
 * tested first by their subgradient condition, the smooth minimum then
 * found by Newton's method with a backtracking line search. */
#include "planar_limit.h"

#include <math.h>
#include <string.h>
#ifdef PL_DEBUG
#include <stdio.h>
#endif

#define MAX_IT 100

static void gt(const pl_model *m, int i, const double e[3], double u[2])
{
    u[0] = e[0] - m->yh[i] * e[2];
    u[1] = e[1] + m->xh[i] * e[2];
}

double pl_support(const pl_model *m, const double N[3], const double eta[3])
{
    double h = 0.0;
    for (int i = 0; i < 3; ++i) {
        double u[2];
        gt(m, i, eta, u);
        h += N[i] * hypot(u[0], u[1]);
    }
    return h;
}

/* ---- gauge: min over z in R^2 of f(z) = sum N_i |a_i + C_i z| ------------ */

typedef struct {
    double N[3];
    double a[3][2], C[3][2][2];
} snm;

static double snm_value(const snm *s, const double z[2])
{
    double f = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double ux = s->a[i][0] + s->C[i][0][0] * z[0] + s->C[i][0][1] * z[1];
        const double uy = s->a[i][1] + s->C[i][1][0] * z[0] + s->C[i][1][1] * z[1];
        f += s->N[i] * hypot(ux, uy);
    }
    return f;
}

/* gradient of the terms j != skip, at z */
static void snm_grad(const snm *s, const double z[2], int skip, double g[2], double H[3],
                     double *nmin)
{
    g[0] = g[1] = 0.0;
    H[0] = H[1] = H[2] = 0.0;
    *nmin = INFINITY;
    for (int i = 0; i < 3; ++i) {
        if (i == skip)
            continue;
        const double ux = s->a[i][0] + s->C[i][0][0] * z[0] + s->C[i][0][1] * z[1];
        const double uy = s->a[i][1] + s->C[i][1][0] * z[0] + s->C[i][1][1] * z[1];
        const double n = hypot(ux, uy);
        if (n < *nmin)
            *nmin = n;
        if (!(n > 0.0))
            continue;
        const double ex = ux / n, ey = uy / n;
        /* C^T e */
        g[0] += s->N[i] * (s->C[i][0][0] * ex + s->C[i][1][0] * ey);
        g[1] += s->N[i] * (s->C[i][0][1] * ex + s->C[i][1][1] * ey);
        /* C^T (I - e e^T) C / n: (I - e e^T) = p p^T with p = (-ey, ex) */
        const double p0 = s->C[i][0][0] * -ey + s->C[i][1][0] * ex;
        const double p1 = s->C[i][0][1] * -ey + s->C[i][1][1] * ex;
        const double w = s->N[i] / n;
        H[0] += w * p0 * p0;
        H[1] += w * p0 * p1;
        H[2] += w * p1 * p1;
    }
}

/* e1, e2: an orthonormal basis of the plane normal to q (|q| = qn) */
static void normal_plane(const double q[3], double qn, double e1[3], double e2[3])
{
    const double n0[3] = {q[0] / qn, q[1] / qn, q[2] / qn};
    /* the coordinate axis least aligned with q, made orthogonal */
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (fabs(n0[i]) < fabs(n0[k]))
            k = i;
    double t[3] = {0.0, 0.0, 0.0};
    t[k] = 1.0;
    const double d = t[0] * n0[0] + t[1] * n0[1] + t[2] * n0[2];
    for (int i = 0; i < 3; ++i)
        e1[i] = t[i] - d * n0[i];
    const double l1 = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for (int i = 0; i < 3; ++i)
        e1[i] /= l1;
    e2[0] = n0[1] * e1[2] - n0[2] * e1[1];
    e2[1] = n0[2] * e1[0] - n0[0] * e1[2];
    e2[2] = n0[0] * e1[1] - n0[1] * e1[0];
}

/* the terms of f in z, for eta = eta0 + z1 e1 + z2 e2 */
static void snm_setup(const pl_model *m, const double N[3], const double eta0[3],
                      const double e1[3], const double e2[3], snm *s)
{
    for (int i = 0; i < 3; ++i) {
        s->N[i] = N[i];
        double u[2], c1[2], c2[2];
        gt(m, i, eta0, u);
        gt(m, i, e1, c1);
        gt(m, i, e2, c2);
        s->a[i][0] = u[0];
        s->a[i][1] = u[1];
        s->C[i][0][0] = c1[0];
        s->C[i][1][0] = c1[1];
        s->C[i][0][1] = c2[0];
        s->C[i][1][1] = c2[1];
    }
}

/* out as the pivot twist about contact i, scaled so that q'eta = 1, with h = f */
static void set_pivot(const pl_model *m, const double q[3], int i, double f, pl_gauge *out)
{
    const double k[3] = {m->yh[i], -m->xh[i], 1.0};
    const double qk = q[0] * k[0] + q[1] * k[1] + q[2] * k[2];
    out->gamma = 1.0 / f;
    out->h = f;
    out->pivot = i;
    for (int j = 0; j < 3; ++j)
        out->eta[j] = k[j] / qk;
}

/* the pivot twists in the plane: z of k_i / (q'k_i) where q'k_i is not 0 */
typedef struct {
    double z[3][2];
    int has[3];
} pivots;

/* the pivot twists in pv; 1 (out filled) if one is optimal, the other two
 * terms' gradient within N_i C_i^T B */
static int pivot_minimum(const pl_model *m, const double N[3], const double q[3], double qn,
                         const double e1[3], const double e2[3], const snm *s, pivots *pv,
                         pl_gauge *out)
{
    for (int i = 0; i < 3; ++i) {
        const double k[3] = {m->yh[i], -m->xh[i], 1.0};
        const double qk = q[0] * k[0] + q[1] * k[1] + q[2] * k[2];
        if (!(fabs(qk) > 1e-14 * qn))
            continue;
        const double z[2] = {(k[0] * e1[0] + k[1] * e1[1] + k[2] * e1[2]) / qk,
                             (k[0] * e2[0] + k[1] * e2[1] + k[2] * e2[2]) / qk};
        pv->z[i][0] = z[0];
        pv->z[i][1] = z[1];
        pv->has[i] = 1;
        double g[2], H[3], nmin;
        snm_grad(s, z, i, g, H, &nmin);
        /* C_i^T sigma = -g / N_i */
        const double c00 = s->C[i][0][0], c01 = s->C[i][0][1], c10 = s->C[i][1][0],
                     c11 = s->C[i][1][1];
        const double det = c00 * c11 - c01 * c10;
        if (!(fabs(det) > 0.0))
            continue;
        /* C^T = [[c00, c10], [c01, c11]] */
        const double r0 = -g[0] / N[i], r1 = -g[1] / N[i];
        const double s0 = (c11 * r0 - c10 * r1) / det, s1 = (-c01 * r0 + c00 * r1) / det;
        if (hypot(s0, s1) <= 1.0) {
            set_pivot(m, q, i, snm_value(s, z), out);
            return 1;
        }
    }
    return 0;
}

/* the start of Newton's method: warm_eta in the plane if given and no
 * higher than z = 0, else z = 0 */
static void warm_start(const snm *s, const double q[3], const double *warm_eta,
                       const double e1[3], const double e2[3], double z[2])
{
    z[0] = z[1] = 0.0;
    if (!warm_eta)
        return;
    const double qe = q[0] * warm_eta[0] + q[1] * warm_eta[1] + q[2] * warm_eta[2];
    if (qe > 0.0 && isfinite(qe)) {
        z[0] = (warm_eta[0] * e1[0] + warm_eta[1] * e1[1] + warm_eta[2] * e1[2]) / qe;
        z[1] = (warm_eta[0] * e2[0] + warm_eta[1] * e2[1] + warm_eta[2] * e2[2]) / qe;
        if (snm_value(s, z) > snm_value(s, (double[2]){0.0, 0.0}))
            z[0] = z[1] = 0.0;
    }
}

/* the Newton step d from the gradient g and Hessian H (a scaled gradient
 * step where H is near singular) */
static void snm_direction(const double g[2], const double H[3], double d[2])
{
    const double det = H[0] * H[2] - H[1] * H[1];
    if (det > 1e-14 * (H[0] * H[2])) {
        d[0] = -(H[2] * g[0] - H[1] * g[1]) / det;
        d[1] = -(-H[1] * g[0] + H[0] * g[1]) / det;
    } else {
        const double tr = H[0] + H[2] > 0.0 ? H[0] + H[2] : 1.0;
        d[0] = -g[0] / tr;
        d[1] = -g[1] / tr;
    }
}

/* backtracking (Armijo) along d from z (value f, slope along d): the last
 * point tried in zt, its value returned, *t the step after it */
static double snm_backtrack(const snm *s, const double z[2], const double d[2], double f,
                            double slope, double zt[2], double *t)
{
    double ft = f;
    *t = 1.0;
    for (int ls = 0; ls < 60; ++ls) {
        zt[0] = z[0] + *t * d[0];
        zt[1] = z[1] + *t * d[1];
        ft = snm_value(s, zt);
        if (ft <= f + 1e-4 * *t * slope)
            break;
        *t *= 0.5;
    }
    return ft;
}

/* Newton's method with line search on f from z (*f = f(z)): z, *f the
 * minimum, *iterations the steps; 1 if converged */
static int snm_minimise(const snm *s, double zscale, double z[2], double *f, int *iterations)
{
    int it = 0, done = 0;
    for (; it < MAX_IT && !done; ++it) {
        double g[2], H[3], nmin;
        snm_grad(s, z, -1, g, H, &nmin);
        if (!(nmin > 1e-300)) {
            /* on a pivot twist that is not the minimum: step off it */
            z[0] += 1e-9 * zscale;
            *f = snm_value(s, z);
            continue;
        }
        double d[2];
        snm_direction(g, H, d);
        const double slope = g[0] * d[0] + g[1] * d[1];
        if (!(slope < 0.0)) { /* zero gradient: the minimum */
            done = 1;
            break;
        }
        double t, zt[2];
        const double ft = snm_backtrack(s, z, d, *f, slope, zt, &t);
        if (!(ft <= *f)) { /* no decrease left above the rounding of f */
            done = 1;
            break;
        }
        const double step = t * hypot(d[0], d[1]);
        z[0] = zt[0];
        z[1] = zt[1];
        *f = ft;
        if (step <= 1e-14 * (hypot(z[0], z[1]) + zscale))
            done = 1;
    }
    *iterations = it;
    return done;
}

/* Newton creeping into a pivot twist whose subgradient test failed by
 * rounding (the minimum on the kink itself): the function is convex, so a
 * pivot twist no higher than the iterate (value f) is the minimum to the
 * iterate's accuracy; 1 (out filled) if one is */
static int pivot_at_kink(const pl_model *m, const double q[3], const snm *s, const pivots *pv,
                         double f, pl_gauge *out)
{
    for (int i = 0; i < 3; ++i) {
        if (!pv->has[i])
            continue;
        const double fp = snm_value(s, pv->z[i]);
        if (fp <= f * (1.0 + 1e-12)) {
            set_pivot(m, q, i, fp, out);
            return 1;
        }
    }
    return 0;
}

vf_status pl_gauge_compute(const pl_model *m, const double N[3], const double q[3],
                           const double *warm_eta, pl_gauge *out)
{
    memset(out, 0, sizeof *out);
    out->pivot = -1;
    for (int i = 0; i < 3; ++i)
        if (!(N[i] > 0.0) || !isfinite(N[i]) || !isfinite(q[i]))
            return VF_ERR_INVALID_INPUT;
    const double qq = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    if (qq == 0.0)
        return VF_OK;
    /* eta = eta0 + z1 e1 + z2 e2 with eta0 = q / |q|^2 and e1, e2 an
     * orthonormal basis of the plane normal to q */
    const double qn = sqrt(qq);
    double e1[3], e2[3];
    normal_plane(q, qn, e1, e2);
    const double eta0[3] = {q[0] / qq, q[1] / qq, q[2] / qq};
    snm s;
    snm_setup(m, N, eta0, e1, e2, &s);
    const double zscale = 1.0 / qn; /* |eta0| */
    pivots pv = {.has = {0, 0, 0}};
    if (pivot_minimum(m, N, q, qn, e1, e2, &s, &pv, out))
        return VF_OK;
    double z[2];
    warm_start(&s, q, warm_eta, e1, e2, z);
    double f = snm_value(&s, z);
    int it;
    const int done = snm_minimise(&s, zscale, z, &f, &it);
    out->iterations = it;
    if (!done && pivot_at_kink(m, q, &s, &pv, f, out))
        return VF_OK;
#ifdef PL_DEBUG
    if (!done || !(f > 0.0) || !isfinite(f))
        fprintf(stderr, "gauge fail: it %d done %d f %g q %g %g %g N %g %g %g\n", it, done, f, q[0], q[1], q[2], N[0], N[1], N[2]);
#endif
    if (!done || !(f > 0.0) || !isfinite(f))
        return VF_ERR_NOT_CONVERGED;
    out->h = f;
    out->gamma = 1.0 / f;
    for (int j = 0; j < 3; ++j)
        out->eta[j] = eta0[j] + z[0] * e1[j] + z[1] * e2[j];
    return VF_OK;
}

/* ---- breakaway: min 1/2 a'Ma - b'a + R sum N_i |G_i' a| ------------------ */

static double phi_value(const pl_model *m, const double N[3], const double b[3], double R,
                        const double a[3])
{
    return 0.5 * (m->M * (a[0] * a[0] + a[1] * a[1]) + m->Is * a[2] * a[2]) -
           (b[0] * a[0] + b[1] * a[1] + b[2] * a[2]) + R * pl_support(m, N, a);
}

/* gradient and Hessian of the smooth part plus the terms j != skip */
static void phi_grad(const pl_model *m, const double N[3], const double b[3], double R,
                     const double a[3], int skip, double g[3], double H[3][3], double *nmin)
{
    g[0] = m->M * a[0] - b[0];
    g[1] = m->M * a[1] - b[1];
    g[2] = m->Is * a[2] - b[2];
    memset(H, 0, 9 * sizeof(double));
    H[0][0] = H[1][1] = m->M;
    H[2][2] = m->Is;
    *nmin = INFINITY;
    for (int i = 0; i < 3; ++i) {
        if (i == skip)
            continue;
        double u[2];
        gt(m, i, a, u);
        const double n = hypot(u[0], u[1]);
        if (n < *nmin)
            *nmin = n;
        if (!(n > 0.0))
            continue;
        const double ex = u[0] / n, ey = u[1] / n;
        /* G_i e = (ex, ey, xh ey - yh ex) */
        const double ge[3] = {ex, ey, m->xh[i] * ey - m->yh[i] * ex};
        /* G_i p with p = (-ey, ex) */
        const double gp[3] = {-ey, ex, m->xh[i] * ex + m->yh[i] * ey};
        const double w = R * N[i] / n;
        for (int r = 0; r < 3; ++r) {
            g[r] += R * N[i] * ge[r];
            for (int c = 0; c < 3; ++c)
                H[r][c] += w * gp[r] * gp[c];
        }
    }
}

static int chol3_solve(double H[3][3], const double rhs[3], double x[3])
{
    double L[3][3] = {{0}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = H[i][j];
            for (int k = 0; k < j; ++k)
                s -= L[i][k] * L[j][k];
            if (i == j) {
                if (!(s > 0.0))
                    return -1;
                L[i][i] = sqrt(s);
            } else {
                L[i][j] = s / L[j][j];
            }
        }
    double y[3];
    for (int i = 0; i < 3; ++i) {
        double s = rhs[i];
        for (int k = 0; k < i; ++k)
            s -= L[i][k] * y[k];
        y[i] = s / L[i][i];
    }
    for (int i = 2; i >= 0; --i) {
        double s = y[i];
        for (int k = i + 1; k < 3; ++k)
            s -= L[k][i] * x[k];
        x[i] = s / L[i][i];
    }
    return 0;
}

/* W_i = R_i N_i, *all whether every W_i > 0; VF_ERR_INVALID_INPUT for a
 * normal reaction <= 0, a non-finite b or a negative R */
static vf_status break_weights(const double N[3], const double b[3], const double R[3],
                               double W[3], int *all)
{
    *all = 1;
    for (int i = 0; i < 3; ++i) {
        if (!(N[i] > 0.0) || !isfinite(N[i]) || !isfinite(b[i]) || !(R[i] >= 0.0))
            return VF_ERR_INVALID_INPUT;
        W[i] = R[i] * N[i];
        *all = *all && W[i] > 0.0;
    }
    return VF_OK;
}

/* a rotation about contact i: a = t k_i, the 1-D minimum in t, then the
 * subgradient condition of the term of i; 1 (a, *pivot set) if one holds */
static int break_pivot(const pl_model *m, const double W[3], const double b[3], double a[3],
                       int *pivot)
{
    for (int i = 0; i < 3; ++i) {
        if (!(W[i] > 0.0))
            continue;
        const double k[3] = {m->yh[i], -m->xh[i], 1.0};
        const double kappa = m->M * (k[0] * k[0] + k[1] * k[1]) + m->Is;
        const double beta = b[0] * k[0] + b[1] * k[1] + b[2] * k[2];
        double c = 0.0;
        for (int j = 0; j < 3; ++j)
            if (j != i) {
                double u[2];
                gt(m, j, k, u);
                c += W[j] * hypot(u[0], u[1]);
            }
        const double ex = fabs(beta) - c;
        if (!(ex > 0.0))
            continue;
        const double t = (beta > 0.0 ? ex : -ex) / kappa;
        const double at[3] = {t * k[0], t * k[1], t * k[2]};
        double g[3], H[3][3], nmin;
        phi_grad(m, W, b, 1.0, at, i, g, H, &nmin);
        /* g must equal -W_i G_i s with |s| <= 1; G_i s = (s0, s1, xh s1 - yh s0) */
        const double s0 = -g[0] / W[i], s1 = -g[1] / W[i];
        const double resid = -g[2] / W[i] - (m->xh[i] * s1 - m->yh[i] * s0);
        if (hypot(s0, s1) <= 1.0 && fabs(resid) <= 1e-9 * (1.0 + hypot(s0, s1))) {
            memcpy(a, at, sizeof at);
            *pivot = i;
            return 1;
        }
    }
    return 0;
}

/* the start of the smooth minimum: on the breakaway normal of b at its
 * 1-D minimum (gb, when every contact takes part), else at M^-1 b */
static void break_start(const pl_model *m, const double b[3], const pl_gauge *gb, double a[3])
{
    if (gb) {
        const double *e = gb->eta;
        const double eMe = m->M * (e[0] * e[0] + e[1] * e[1]) + m->Is * e[2] * e[2];
        const double t0 = (1.0 - gb->h) / eMe; /* b'e = 1, h_W(e) = gb.h */
        for (int j = 0; j < 3; ++j)
            a[j] = t0 * e[j];
    } else {
        a[0] = b[0] / m->M;
        a[1] = b[1] / m->M;
        a[2] = b[2] / m->Is;
    }
}

/* the Newton step d = -H^-1 g, or -M^-1 g where H fails its Cholesky
 * factorisation */
static void phi_direction(const pl_model *m, double H[3][3], const double g[3], double d[3])
{
    const double mg[3] = {-g[0], -g[1], -g[2]};
    if (chol3_solve(H, mg, d) != 0) {
        /* H = M + sum W_i p p' / |u_i| is positive definite, but with
         * a point almost at rest its huge rank-one term can cancel M
         * in rounding: then a step along -M^-1 g (a descent direction,
         * the line search below sizes it) */
        d[0] = mg[0] / m->M;
        d[1] = mg[1] / m->M;
        d[2] = mg[2] / m->Is;
    }
}

/* backtracking (Armijo) along d from a (value f, slope along d): the last
 * point tried in at, its value returned, *t the step after it */
static double phi_backtrack(const pl_model *m, const double W[3], const double b[3],
                            const double a[3], const double d[3], double f, double slope,
                            double at[3], double *t)
{
    double ft = f;
    *t = 1.0;
    for (int ls = 0; ls < 60; ++ls) {
        for (int j = 0; j < 3; ++j)
            at[j] = a[j] + *t * d[j];
        ft = phi_value(m, W, b, 1.0, at);
        if (ft <= f + 1e-4 * *t * slope)
            break;
        *t *= 0.5;
    }
    return ft;
}

/* Newton's method with line search on the smooth minimum from a: 1 if
 * converged (a the minimiser) */
static int phi_minimise(const pl_model *m, const double W[3], const double b[3], double a[3])
{
    double f = phi_value(m, W, b, 1.0, a);
    const double ascale = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    /* the size of the terms a is computed from: |M^-1 b| bounds the
     * rounding of any step */
    const double bscale = hypot(hypot(b[0] / m->M, b[1] / m->M), b[2] / m->Is);
    int done = 0;
    for (int it = 0; it < MAX_IT && !done; ++it) {
        double g[3], H[3][3], nmin, d[3];
        phi_grad(m, W, b, 1.0, a, -1, g, H, &nmin);
        if (!(nmin > 0.0)) {
            a[2] += 1e-9 * (ascale + bscale);
            f = phi_value(m, W, b, 1.0, a);
            continue;
        }
        phi_direction(m, H, g, d);
        const double slope = g[0] * d[0] + g[1] * d[1] + g[2] * d[2];
        if (!(slope < 0.0)) {
            done = 1;
            break;
        }
        double t, at[3];
        const double ft = phi_backtrack(m, W, b, a, d, f, slope, at, &t);
        if (!(ft <= f)) {
            done = 1;
            break;
        }
        const double step = t * sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        memcpy(a, at, sizeof at);
        f = ft;
        const double an = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        if (step <= 1e-14 * an + 1e-15 * bscale)
            done = 1;
    }
    return done;
}

vf_status pl_breakaway(const pl_model *m, const double N[3], const double b[3],
                       const double R[3], double a[3], int *pivot)
{
    a[0] = a[1] = a[2] = 0.0;
    *pivot = -1;
    double W[3];
    int all;
    vf_status rc = break_weights(N, b, R, W, &all);
    if (rc != VF_OK)
        return rc;
    /* at rest if b lies in sum W_i G_i B (gauge <= 1) */
    pl_gauge gb;
    int have_gauge = 0;
    if (all) {
        rc = pl_gauge_compute(m, W, b, NULL, &gb);
        if (rc != VF_OK)
            return rc;
        if (gb.gamma <= 1.0)
            return VF_OK;
        have_gauge = 1;
    }
    if (break_pivot(m, W, b, a, pivot))
        return VF_OK;
    break_start(m, b, have_gauge ? &gb : NULL, a);
    if (!phi_minimise(m, W, b, a))
        return VF_ERR_NOT_CONVERGED;
    return VF_OK;
}
