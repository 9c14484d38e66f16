/* planar_radau.c - 3-stage Radau IIA (planar_radau.h), for the stiff slips
 * of the planar platform (docs/model.md section 12.5). The coefficients are
 * those of the method (c_i the roots of the Radau polynomial, A its
 * collocation matrix, Hairer and Wanner table IV.5.6); the embedded weights
 * e_i = gamma0 DD_i of RADAU5 were derived from the order-3 conditions of
 * the quadrature on the nodes 0, c1, c2, c3 with weight gamma0 = 1 / (the
 * real eigenvalue of A^-1) on the first. */
#include "planar_radau.h"

#include <math.h>
#include <string.h>

#define NS 3
#define MAXM (NS * PL_RADAU_MAXN)

static const double C[NS] = {0.15505102572168219018, 0.64494897427831780982, 1.0};
static const double A[NS][NS] = {
    {0.19681547722366042587, -0.065535425850198388109, 0.02377097434822015242},
    {0.394424314739087277, 0.29207341166522846302, -0.041548752125997930198},
    {0.37640306270046727505, 0.51248582618842161384, 0.11111111111111111111}};
static const double GAMMA0 = 0.27488882959567736775;
static const double E[NS] = {-2.7623054547485993983, 0.37993559825272887787,
                             -0.091629609865225789249};

/* LU with partial pivoting of the m x m matrix a (row-major); 0 or -1 */
static int lu(double *a, int m, int *piv)
{
    for (int k = 0; k < m; ++k) {
        int p = k;
        double best = fabs(a[k * m + k]);
        for (int i = k + 1; i < m; ++i)
            if (fabs(a[i * m + k]) > best) {
                best = fabs(a[i * m + k]);
                p = i;
            }
        if (!(best > 0.0))
            return -1;
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < m; ++j) {
                const double t = a[k * m + j];
                a[k * m + j] = a[p * m + j];
                a[p * m + j] = t;
            }
        const double inv = 1.0 / a[k * m + k];
        for (int i = k + 1; i < m; ++i) {
            const double l = a[i * m + k] * inv;
            a[i * m + k] = l;
            if (l != 0.0)
                for (int j = k + 1; j < m; ++j)
                    a[i * m + j] -= l * a[k * m + j];
        }
    }
    return 0;
}

static void lu_solve(const double *a, int m, const int *piv, double *b)
{
    for (int k = 0; k < m; ++k) {
        if (piv[k] != k) {
            const double t = b[k];
            b[k] = b[piv[k]];
            b[piv[k]] = t;
        }
        for (int i = k + 1; i < m; ++i)
            b[i] -= a[i * m + k] * b[k];
    }
    for (int i = m - 1; i >= 0; --i) {
        double s = b[i];
        for (int j = i + 1; j < m; ++j)
            s -= a[i * m + j] * b[j];
        b[i] = s / a[i * m + i];
    }
}

double pl_radau_step(pl_radau *r, int n, pl_ode_fn f, void *ctx, double t0, const double *y0,
                     const double *f0, const double *jac0, double h, const double *atol,
                     const double *rtol)
{
    const int m = NS * n;
    double sc[PL_RADAU_MAXN];
    r->n = n;
    r->t0 = t0;
    r->h = h;
    memcpy(r->y0, y0, (size_t)n * sizeof(double));
    for (int k = 0; k < n; ++k)
        sc[k] = atol[k] + rtol[k] * fabs(y0[k]);
    /* start: Z_i = c_i h f0 */
    for (int i = 0; i < NS; ++i)
        for (int k = 0; k < n; ++k)
            r->z[i][k] = C[i] * h * f0[k];
    double F[NS][PL_RADAU_MAXN], J[NS][PL_RADAU_MAXN * PL_RADAU_MAXN];
    double mat[MAXM * MAXM], rhs[MAXM];
    int piv[MAXM];
    double prev = INFINITY;
    int converged = 0;
    r->newton_iterations = 0;
    for (int it = 0; it < 10 && !converged; ++it) {
        r->newton_iterations++;
        for (int i = 0; i < NS; ++i) {
            double y[PL_RADAU_MAXN];
            for (int k = 0; k < n; ++k)
                y[k] = y0[k] + r->z[i][k];
            f(ctx, t0 + C[i] * h, y, F[i], J[i]);
        }
        /* G = Z - h A F; DG = I - h a_ij J_j */
        for (int i = 0; i < NS; ++i)
            for (int k = 0; k < n; ++k) {
                double s = r->z[i][k];
                for (int j = 0; j < NS; ++j)
                    s -= h * A[i][j] * F[j][k];
                rhs[i * n + k] = -s;
                if (!isfinite(s))
                    return INFINITY;
            }
        for (int i = 0; i < NS; ++i)
            for (int k = 0; k < n; ++k)
                for (int j = 0; j < NS; ++j)
                    for (int l = 0; l < n; ++l)
                        mat[(i * n + k) * m + j * n + l] =
                            (i == j && k == l ? 1.0 : 0.0) - h * A[i][j] * J[j][k * n + l];
        if (lu(mat, m, piv) != 0)
            return INFINITY;
        lu_solve(mat, m, piv, rhs);
        double dn = 0.0;
        for (int i = 0; i < NS; ++i)
            for (int k = 0; k < n; ++k) {
                r->z[i][k] += rhs[i * n + k];
                const double q = fabs(rhs[i * n + k]) / sc[k];
                if (q > dn)
                    dn = q;
            }
        if (!isfinite(dn) || (it >= 2 && dn > 0.5 * prev))
            return INFINITY; /* not contracting: a smaller step */
        if (dn <= 1e-3)
            converged = 1;
        prev = dn;
    }
    if (!converged)
        return INFINITY;
    for (int k = 0; k < n; ++k)
        r->y1[k] = y0[k] + r->z[NS - 1][k];
    /* error: (I - h gamma0 J0)^-1 (h gamma0 f0 + sum e_j Z_j) */
    double e1[PL_RADAU_MAXN * PL_RADAU_MAXN], err[PL_RADAU_MAXN];
    int p1[PL_RADAU_MAXN];
    for (int k = 0; k < n; ++k)
        for (int l = 0; l < n; ++l)
            e1[k * n + l] = (k == l ? 1.0 : 0.0) - h * GAMMA0 * jac0[k * n + l];
    if (lu(e1, n, p1) != 0)
        return INFINITY;
    for (int k = 0; k < n; ++k)
        err[k] = h * GAMMA0 * f0[k] + E[0] * r->z[0][k] + E[1] * r->z[1][k] + E[2] * r->z[2][k];
    lu_solve(e1, n, p1, err);
    double en = 0.0;
    for (int k = 0; k < n; ++k) {
        const double s = atol[k] + rtol[k] * fmax(fabs(y0[k]), fabs(r->y1[k]));
        const double q = fabs(err[k]) / s;
        if (!(q <= en))
            en = isnan(q) ? INFINITY : q;
    }
    if (en > 1.0 && isfinite(en)) {
        /* the refined estimate of RADAU5 for stiff components: f at y0 + err */
        double y[PL_RADAU_MAXN], fe[PL_RADAU_MAXN];
        for (int k = 0; k < n; ++k)
            y[k] = y0[k] + err[k];
        f(ctx, t0, y, fe, NULL);
        for (int k = 0; k < n; ++k)
            err[k] = h * GAMMA0 * fe[k] + E[0] * r->z[0][k] + E[1] * r->z[1][k] +
                     E[2] * r->z[2][k];
        lu_solve(e1, n, p1, err);
        en = 0.0;
        for (int k = 0; k < n; ++k) {
            const double s = atol[k] + rtol[k] * fmax(fabs(y0[k]), fabs(r->y1[k]));
            const double q = fabs(err[k]) / s;
            if (!(q <= en))
                en = isnan(q) ? INFINITY : q;
        }
    }
    return en;
}

void pl_radau_dense(const pl_radau *r, double th, double *y)
{
    /* Lagrange basis on the nodes 0, c1, c2, c3 that vanishes at 0 */
    double L[NS];
    for (int i = 0; i < NS; ++i) {
        double num = th, den = C[i];
        for (int j = 0; j < NS; ++j)
            if (j != i) {
                num *= th - C[j];
                den *= C[i] - C[j];
            }
        L[i] = num / den;
    }
    for (int k = 0; k < r->n; ++k)
        y[k] = r->y0[k] + L[0] * r->z[0][k] + L[1] * r->z[1][k] + L[2] * r->z[2][k];
}

double pl_radau_next_h(double h, double err)
{
    double fac = err > 0.0 ? 0.9 * pow(err, -0.25) : 5.0;
    if (fac > 5.0)
        fac = 5.0;
    if (fac < 0.2)
        fac = 0.2;
    return h * fac;
}
