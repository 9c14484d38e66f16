/* uq.c - distributions, samples, statistics, Sobol' indices and Morris
 * effects (uq.h; docs/model.md section 9).
 *
 * Sampling rate: the scrambled Sobol' points are a (t, m, d)-net in base 2
 * at every N = 2^m. For an integrand of bounded variation their error falls
 * as O(N^-1 (log N)^d), for a smooth one the root-mean-square error of the
 * Owen-scrambled points as O(N^-3/2 (log N)^((d-1)/2)) (Owen 1997), and for
 * any square-integrable one the variance is o(1/N): never worse in rate than
 * plain Monte Carlo's N^-1/2. An indicator (the probability of attachment)
 * has a discontinuity; there the RMSE is O(N^-1/2 - 1/(2d)) (He and Wang
 * 2015). tests/test_uq.c measures the first and the last on test functions.
 */
#include "decimal.h"
#include "vibroforce/uq.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../solvers/solvers.h"
#include "internal.h"

/* ---- distributions ------------------------------------------------------ */

static const char *const dist_names[VF_DIST_COUNT] = {"normal", "truncnormal", "uniform",
                                                      "lognormal", "triangular"};
static const int dist_nums[VF_DIST_COUNT] = {2, 4, 2, 2, 3};
static const char *const dist_syntax[VF_DIST_COUNT] = {
    "normal:MEAN:SD", "truncnormal:MEAN:SD:LO:HI", "uniform:LO:HI", "lognormal:MEDIAN:GSD",
    "triangular:LO:MODE:HI"};

static vf_status dist_parse(const char *spec, vf_dist *d, char *msg, size_t n);

vf_status vf_dist_parse(const char *spec, vf_dist *d, vf_error *err)
{
    vf_error_clear(err);
    return dist_parse(spec, d, vf_error_buf(err), vf_error_size(err));
}

static vf_status dist_parse(const char *spec, vf_dist *d, char *msg, size_t n)
{
    memset(d, 0, sizeof *d);
    const char *colon = strchr(spec, ':');
    const size_t kl = colon ? (size_t)(colon - spec) : strlen(spec);
    int k = 0;
    while (k < VF_DIST_COUNT && !(strlen(dist_names[k]) == kl && strncmp(spec, dist_names[k], kl) == 0))
        ++k;
    if (k == VF_DIST_COUNT) {
        vf_msg(msg, n,
               "'%.*s' is not a distribution (normal:MEAN:SD, truncnormal:MEAN:SD:LO:HI, "
               "uniform:LO:HI, lognormal:MEDIAN:GSD, triangular:LO:MODE:HI)",
               kl > 60 ? 60 : (int)kl, spec);
        return VF_ERR_INVALID_INPUT;
    }
    d->kind = (vf_dist_kind)k;
    double v[4] = {0};
    const char *p = colon;
    int got = 0;
    while (p && *p == ':') {
        if (got == 4) {
            got = 5;
            break;
        }
        char *end;
        const char *s = p + 1;
        v[got] = vf_strtod_dec(s, &end);
        if (end == s || (*end != ':' && *end != '\0') || !isfinite(v[got])) {
            vf_msg(msg, n, "%s: field %d '%.*s' is not a finite number", dist_syntax[k], got + 1,
                   (int)(strcspn(s, ":") > 40 ? 40 : strcspn(s, ":")), s);
            return VF_ERR_INVALID_INPUT;
        }
        ++got;
        p = end;
    }
    if (got != dist_nums[k]) {
        vf_msg(msg, n, "needs %s: %d numbers, got %s%d", dist_syntax[k], dist_nums[k],
               got > 4 ? "more than " : "", got > 4 ? 4 : got);
        return VF_ERR_INVALID_INPUT;
    }
    d->a = v[0], d->b = v[1], d->c = v[2], d->d = v[3];
    switch (d->kind) {
    case VF_DIST_NORMAL:
        if (!(d->b > 0.0)) {
            vf_msg(msg, n, "%s: SD must be > 0, got %.15g", dist_syntax[k], d->b);
            return VF_ERR_INVALID_INPUT;
        }
        break;
    case VF_DIST_TRUNCNORMAL:
        if (!(d->b > 0.0)) {
            vf_msg(msg, n, "%s: SD must be > 0, got %.15g", dist_syntax[k], d->b);
            return VF_ERR_INVALID_INPUT;
        }
        if (!(d->c < d->d)) {
            vf_msg(msg, n, "%s: LO must be below HI, got %.15g:%.15g", dist_syntax[k], d->c, d->d);
            return VF_ERR_INVALID_INPUT;
        }
        /* a window so far in a tail that it holds no probability in doubles */
        if (!(vf_normal_cdf((d->d - d->a) / d->b) - vf_normal_cdf((d->c - d->a) / d->b) > 0.0) &&
            !(vf_normal_cdf(-(d->c - d->a) / d->b) - vf_normal_cdf(-(d->d - d->a) / d->b) > 0.0)) {
            vf_msg(msg, n, "%s: [LO, HI] lies so far in a tail of the normal that it holds no "
                           "probability (more than 37 SD from the mean)",
                   dist_syntax[k]);
            return VF_ERR_INVALID_INPUT;
        }
        break;
    case VF_DIST_UNIFORM:
        if (!(d->a < d->b)) {
            vf_msg(msg, n, "%s: LO must be below HI, got %.15g:%.15g", dist_syntax[k], d->a, d->b);
            return VF_ERR_INVALID_INPUT;
        }
        break;
    case VF_DIST_LOGNORMAL:
        if (!(d->a > 0.0)) {
            vf_msg(msg, n, "%s: MEDIAN must be > 0, got %.15g", dist_syntax[k], d->a);
            return VF_ERR_INVALID_INPUT;
        }
        if (!(d->b > 1.0)) {
            vf_msg(msg, n, "%s: GSD (the geometric standard deviation, a factor) must be > 1, got %.17g",
                   dist_syntax[k], d->b);
            return VF_ERR_INVALID_INPUT;
        }
        break;
    default:
        if (!(d->a < d->c)) {
            vf_msg(msg, n, "%s: LO must be below HI, got %.15g:%.15g", dist_syntax[k], d->a, d->c);
            return VF_ERR_INVALID_INPUT;
        }
        if (!(d->b >= d->a && d->b <= d->c)) {
            vf_msg(msg, n, "%s: MODE %.15g is outside [LO, HI] = [%.15g, %.15g]", dist_syntax[k],
                   d->b, d->a, d->c);
            return VF_ERR_INVALID_INPUT;
        }
        break;
    }
    return VF_OK;
}

void vf_dist_format(const vf_dist *d, char *buf, size_t n)
{
    const int k = d->kind;
    const double v[4] = {d->a, d->b, d->c, d->d};
    size_t len = (size_t)snprintf(buf, n, "%s", dist_names[k]);
    for (int i = 0; i < dist_nums[k] && len < n; ++i)
        len += (size_t)snprintf(buf + len, n - len, ":%.17g", v[i]);
}

double vf_normal_cdf(double x)
{
    return 0.5 * erfc(-x / sqrt(2.0));
}

/* Acklam's rational approximation (relative error 1.15e-9), then one step
 * of Halley's method on erfc, which brings it to the rounding level. */
double vf_normal_quantile(double u)
{
    if (!(u > 0.0 && u < 1.0))
        return u == 0.0 ? -INFINITY : (u == 1.0 ? INFINITY : NAN);
    static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                               -2.759285104469687e+02, 1.383577518672690e+02,
                               -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                               -1.556989798598866e+02, 6.680131188771972e+01,
                               -1.328068155288572e+01};
    static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                               -2.400758277161838e+00, -2.549732539343734e+00,
                               4.374664141464968e+00, 2.938163982698783e+00};
    static const double dd[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                2.445134137142996e+00, 3.754408661907416e+00};
    const double plow = 0.02425;
    double x;
    if (u < plow) {
        const double q = sqrt(-2.0 * log(u));
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((dd[0] * q + dd[1]) * q + dd[2]) * q + dd[3]) * q + 1.0);
    } else if (u <= 1.0 - plow) {
        const double q = u - 0.5, r = q * q;
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
    } else {
        const double q = sqrt(-2.0 * log1p(-u));
        x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((dd[0] * q + dd[1]) * q + dd[2]) * q + dd[3]) * q + 1.0);
    }
    /* Halley on whichever tail keeps the digits */
    const double e = x < 0.0 ? 0.5 * erfc(-x / sqrt(2.0)) - u : -(0.5 * erfc(x / sqrt(2.0)) - (1.0 - u));
    const double g = e * sqrt(2.0 * VF_PI) * exp(0.5 * x * x);
    return x - g / (1.0 + 0.5 * x * g);
}

/* the quantile of the standard normal truncated to [lo, hi] */
static double truncnorm_std(double lo, double hi, double u)
{
    if (lo > 0.0) { /* upper tail: work with the survival function */
        const double qa = vf_normal_cdf(-lo), qb = vf_normal_cdf(-hi);
        const double x = -vf_normal_quantile(qa - u * (qa - qb));
        return fmin(fmax(x, lo), hi);
    }
    const double pa = vf_normal_cdf(lo), pb = vf_normal_cdf(hi);
    const double x = vf_normal_quantile(pa + u * (pb - pa));
    return fmin(fmax(x, lo), hi);
}

double vf_dist_quantile(const vf_dist *d, double u)
{
    switch (d->kind) {
    case VF_DIST_NORMAL:
        return d->a + d->b * vf_normal_quantile(u);
    case VF_DIST_TRUNCNORMAL:
        return d->a + d->b * truncnorm_std((d->c - d->a) / d->b, (d->d - d->a) / d->b, u);
    case VF_DIST_UNIFORM:
        return d->a + u * (d->b - d->a);
    case VF_DIST_LOGNORMAL:
        return d->a * exp(log(d->b) * vf_normal_quantile(u));
    default: {
        const double lo = d->a, mo = d->b, hi = d->c, fc = (mo - lo) / (hi - lo);
        return u < fc ? lo + sqrt(u * (hi - lo) * (mo - lo))
                      : hi - sqrt((1.0 - u) * (hi - lo) * (hi - mo));
    }
    }
}

/* phi(x) / (Phi(b) - Phi(a)) and friends for the truncated normal's moments */
double vf_dist_mean(const vf_dist *d)
{
    switch (d->kind) {
    case VF_DIST_NORMAL:
        return d->a;
    case VF_DIST_TRUNCNORMAL: {
        const double al = (d->c - d->a) / d->b, be = (d->d - d->a) / d->b;
        const double Z = vf_normal_cdf(be) - vf_normal_cdf(al);
        const double pa = exp(-0.5 * al * al) / sqrt(2.0 * VF_PI),
                     pb = exp(-0.5 * be * be) / sqrt(2.0 * VF_PI);
        return d->a + d->b * (pa - pb) / Z;
    }
    case VF_DIST_UNIFORM:
        return 0.5 * (d->a + d->b);
    case VF_DIST_LOGNORMAL: {
        const double s = log(d->b);
        return d->a * exp(0.5 * s * s);
    }
    default:
        return (d->a + d->b + d->c) / 3.0;
    }
}

double vf_dist_sd(const vf_dist *d)
{
    switch (d->kind) {
    case VF_DIST_NORMAL:
        return d->b;
    case VF_DIST_TRUNCNORMAL: {
        const double al = (d->c - d->a) / d->b, be = (d->d - d->a) / d->b;
        const double Z = vf_normal_cdf(be) - vf_normal_cdf(al);
        const double pa = exp(-0.5 * al * al) / sqrt(2.0 * VF_PI),
                     pb = exp(-0.5 * be * be) / sqrt(2.0 * VF_PI);
        const double t1 = (al * pa - be * pb) / Z, t2 = (pa - pb) / Z;
        return d->b * sqrt(1.0 + t1 - t2 * t2);
    }
    case VF_DIST_UNIFORM:
        return (d->b - d->a) / sqrt(12.0);
    case VF_DIST_LOGNORMAL: {
        const double s2 = log(d->b) * log(d->b);
        return d->a * exp(0.5 * s2) * sqrt(expm1(s2));
    }
    default: {
        const double a = d->a, b = d->c, c = d->b;
        return sqrt((a * a + b * b + c * c - a * b - a * c - b * c) / 18.0);
    }
    }
}

/* ---- a set of uncertain inputs ----------------------------------------- */

static vf_status set_mvn(vf_uq_set *s, int k, const int *ids, const double *mean,
                         const double *cov, char *msg, size_t n);

vf_status vf_uq_set_mvn(vf_uq_set *s, int k, const int *ids, const double *mean,
                        const double *cov, vf_error *err)
{
    vf_error_clear(err);
    return set_mvn(s, k, ids, mean, cov, vf_error_buf(err), vf_error_size(err));
}

static vf_status set_mvn(vf_uq_set *s, int k, const int *ids, const double *mean,
                         const double *cov, char *msg, size_t n)
{
    if (k < 1 || s->nind + k > VF_UQ_MAX_DIM) {
        vf_msg(msg, n, "%d jointly normal parameters and %d others: at most %d in all", k,
               s->nind, VF_UQ_MAX_DIM);
        return VF_ERR_INVALID_INPUT;
    }
    double L[VF_UQ_MAX_DIM * VF_UQ_MAX_DIM] = {0};
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
            const double a = cov[i * k + j], b = cov[j * k + i];
            if (!isfinite(a) || fabs(a - b) > 1e-12 * fmax(fabs(a), fabs(b))) {
                vf_msg(msg, n, "the covariance is not a symmetric matrix of numbers (entry %d, %d)",
                       i + 1, j + 1);
                return VF_ERR_INVALID_INPUT;
            }
        }
    for (int j = 0; j < k; ++j) {
        double s2 = cov[j * k + j];
        for (int q = 0; q < j; ++q)
            s2 -= L[j * k + q] * L[j * k + q];
        /* a pivot at the rounding level of the diagonal is not positive */
        if (!(s2 > 1e-12 * fabs(cov[j * k + j])) || !(cov[j * k + j] > 0.0)) {
            vf_msg(msg, n, "the covariance is not positive definite (Cholesky pivot %d is %.3g)",
                   j + 1, s2);
            return VF_ERR_INVALID_INPUT;
        }
        L[j * k + j] = sqrt(s2);
        for (int i = j + 1; i < k; ++i) {
            double t = cov[i * k + j];
            for (int q = 0; q < j; ++q)
                t -= L[i * k + q] * L[j * k + q];
            L[i * k + j] = t / L[j * k + j];
        }
    }
    s->nmvn = k;
    for (int i = 0; i < k; ++i) {
        s->id[s->nind + i] = ids[i];
        s->mvn_mean[i] = mean[i];
        for (int j = 0; j < k; ++j)
            s->mvn_chol[i * k + j] = L[i * k + j];
    }
    return VF_OK;
}

void vf_uq_transform(const vf_uq_set *s, const double *u, double *x)
{
    for (int i = 0; i < s->nind; ++i)
        x[i] = vf_dist_quantile(&s->dist[i], u[i]);
    const int k = s->nmvn;
    double z[VF_UQ_MAX_DIM];
    for (int i = 0; i < k; ++i)
        z[i] = vf_normal_quantile(u[s->nind + i]);
    for (int i = 0; i < k; ++i) {
        double v = s->mvn_mean[i];
        for (int j = 0; j <= i; ++j)
            v += s->mvn_chol[i * k + j] * z[j];
        x[s->nind + i] = v;
    }
}

/* ---- samples ------------------------------------------------------------- */

void vf_sobol_point_u32(uint32_t index, int dim, uint32_t *x)
{
    const uint32_t g = index ^ (index >> 1); /* Gray code: the point of index i */
    for (int d = 0; d < dim; ++d) {
        const uint32_t *v = vf_sobol_directions(d);
        uint32_t r = 0;
        for (int k = 0; k < 32; ++k)
            if ((g >> k) & 1u)
                r ^= v[k];
        x[d] = r;
    }
}

static uint64_t splitmix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static uint32_t reverse32(uint32_t x)
{
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
}

/* Burley's nested uniform scramble ("Practical hash-based Owen scrambling",
 * JCGT 9(4), 2020): on the bit-reversed value, a hash in which every bit
 * depends only on itself and the bits below it, so in the original order
 * each bit is flipped by a function of the more significant bits alone -
 * Owen's nested scramble. */
static uint32_t owen_scramble(uint32_t x, uint32_t seed)
{
    x = reverse32(x);
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return reverse32(x);
}

void vf_sample_point(vf_sampling how, uint64_t seed, uint64_t index, int dim, double *u)
{
    if (how == VF_SAMPLING_SOBOL) {
        uint32_t x[VF_SOBOL_MAX_DIM];
        vf_sobol_point_u32((uint32_t)index, dim, x);
        for (int d = 0; d < dim; ++d) {
            const uint64_t h = splitmix64(seed ^ splitmix64((uint64_t)d + 1u));
            const uint32_t y = owen_scramble(x[d], (uint32_t)h);
            /* 20 more bits below 2^-32 from the hash of the point, and a
             * half: y + w is exact in a double and u never 0 or 1 */
            const double w = ((double)(splitmix64(h ^ y) >> 44) + 0.5) * 0x1.0p-20;
            u[d] = ((double)y + w) * 0x1.0p-32;
        }
        return;
    }
    for (int d = 0; d < dim; ++d) {
        const uint64_t h = splitmix64(splitmix64(seed ^ 0x243f6a8885a308d3ull) ^
                                      splitmix64(index * 0x100000001b3ull + (uint64_t)d));
        u[d] = ((double)(h >> 11) + 0.5) * 0x1.0p-53;
    }
}

/* ---- statistics ----------------------------------------------------------- */

void vf_wilson_interval(long k, long n, double z, double *lo, double *hi)
{
    if (n <= 0) {
        *lo = 0.0;
        *hi = 1.0;
        return;
    }
    const double p = (double)k / (double)n, z2 = z * z, dn = (double)n;
    const double c = (p + z2 / (2.0 * dn)) / (1.0 + z2 / dn);
    const double h = z * sqrt(p * (1.0 - p) / dn + z2 / (4.0 * dn * dn)) / (1.0 + z2 / dn);
    *lo = k == 0 ? 0.0 : fmax(0.0, c - h);
    *hi = k == n ? 1.0 : fmin(1.0, c + h);
}

double vf_quantile_sorted(const double *x, long n, double p)
{
    if (n <= 0)
        return NAN;
    const double h = (double)(n - 1) * p;
    const long i = (long)floor(h);
    if (i >= n - 1)
        return x[n - 1];
    if (i < 0)
        return x[0];
    return x[i] + (h - (double)i) * (x[i + 1] - x[i]);
}

/* ---- Sobol' indices ---------------------------------------------------- */

/* the estimators over rows r[0..m-1] */
static void sobol_estimate(int d, long N, const double *fA, const double *fB, const double *fAB,
                           const long *r, long m, double *S1, double *ST, double *mean,
                           double *var)
{
    double s = 0.0;
    for (long q = 0; q < m; ++q)
        s += fA[r[q]] + fB[r[q]];
    const double mu = s / (2.0 * (double)m);
    double v = 0.0;
    for (long q = 0; q < m; ++q) {
        const double a = fA[r[q]] - mu, b = fB[r[q]] - mu;
        v += a * a + b * b;
    }
    v /= 2.0 * (double)m - 1.0;
    for (int i = 0; i < d; ++i) {
        double s1 = 0.0, st = 0.0;
        for (long q = 0; q < m; ++q) {
            const long j = r[q];
            const double ab = fAB[(long)i * N + j];
            s1 += fB[j] * (ab - fA[j]);
            st += (fA[j] - ab) * (fA[j] - ab);
        }
        S1[i] = s1 / (double)m / v;
        ST[i] = st / (2.0 * (double)m) / v;
    }
    *mean = mu;
    *var = v;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

vf_status vf_sobol_indices(int d, long N, const double *fA, const double *fB, const double *fAB,
                           int nboot, uint64_t seed, double level, vf_sobol_result *out)
{
    memset(out, 0, sizeof *out);
    out->d = d;
    for (int i = 0; i < VF_UQ_MAX_DIM; ++i)
        out->index[i] = (vf_sobol_index){NAN, NAN, NAN, NAN, NAN, NAN};
    out->mean = out->variance = NAN;
    if (d < 1 || d > VF_UQ_MAX_DIM || N < 2 || nboot < 0 || !(level > 0.0 && level < 1.0))
        return VF_ERR_INVALID_INPUT;
    long *rows = malloc((size_t)N * sizeof *rows), m = 0;
    long *br = malloc((size_t)N * sizeof *br);
    double *bs = nboot > 0 ? malloc((size_t)nboot * 2 * (size_t)d * sizeof *bs) : NULL;
    if (!rows || !br || (nboot > 0 && !bs)) {
        free(rows);
        free(br);
        free(bs);
        return VF_ERR_NO_MEMORY;
    }
    for (long j = 0; j < N; ++j) {
        int ok = isfinite(fA[j]) && isfinite(fB[j]);
        for (int i = 0; i < d && ok; ++i)
            ok = isfinite(fAB[(long)i * N + j]);
        if (ok)
            rows[m++] = j;
    }
    out->rows_used = m;
    vf_status rc = VF_OK;
    double S1[VF_UQ_MAX_DIM], ST[VF_UQ_MAX_DIM];
    if (m < 2) {
        rc = VF_ERR_INVALID_INPUT;
        goto done;
    }
    sobol_estimate(d, N, fA, fB, fAB, rows, m, S1, ST, &out->mean, &out->variance);
    if (!(out->variance > 0.0)) {
        rc = VF_ERR_INVALID_INPUT;
        goto done;
    }
    for (int i = 0; i < d; ++i) {
        out->index[i].first = S1[i];
        out->index[i].total = ST[i];
    }
    if (nboot > 0) {
        uint64_t st = splitmix64(seed ^ 0x5851f42d4c957f2dull);
        for (int b = 0; b < nboot; ++b) {
            for (long q = 0; q < m; ++q) {
                st = splitmix64(st);
                br[q] = rows[(long)((st >> 11) % (uint64_t)m)];
            }
            double mu, v, s1[VF_UQ_MAX_DIM], t1[VF_UQ_MAX_DIM];
            sobol_estimate(d, N, fA, fB, fAB, br, m, s1, t1, &mu, &v);
            for (int i = 0; i < d; ++i) {
                bs[(size_t)i * (size_t)nboot + (size_t)b] = s1[i];
                bs[((size_t)d + (size_t)i) * (size_t)nboot + (size_t)b] = t1[i];
            }
        }
        const double a = 0.5 * (1.0 - level);
        for (int i = 0; i < 2 * d; ++i) {
            double *col = bs + (size_t)i * (size_t)nboot;
            qsort(col, (size_t)nboot, sizeof *col, cmp_double);
            const double lo = vf_quantile_sorted(col, nboot, a),
                         hi = vf_quantile_sorted(col, nboot, 1.0 - a);
            vf_sobol_index *x = &out->index[i % d];
            if (i < d)
                x->first_lo = lo, x->first_hi = hi;
            else
                x->total_lo = lo, x->total_hi = hi;
        }
    }
done:
    free(rows);
    free(br);
    free(bs);
    return rc;
}

/* ---- Morris elementary effects ----------------------------------------- */

void vf_morris_trajectory(int d, uint64_t seed, long t, double *u, int *moved, int *sign)
{
    uint64_t st = splitmix64(seed ^ splitmix64((uint64_t)t + 0x632be59bd9b4e019ull));
    int lev[VF_UQ_MAX_DIM], perm[VF_UQ_MAX_DIM];
    for (int i = 0; i < d; ++i) {
        st = splitmix64(st);
        lev[i] = (int)(st >> 62); /* 0..3 */
        perm[i] = i;
    }
    for (int i = d - 1; i > 0; --i) { /* Fisher-Yates */
        st = splitmix64(st);
        const int j = (int)((st >> 11) % (uint64_t)(i + 1));
        const int tmp = perm[i];
        perm[i] = perm[j];
        perm[j] = tmp;
    }
    for (int i = 0; i < d; ++i)
        u[i] = (2.0 * lev[i] + 1.0) / 8.0;
    for (int k = 0; k < d; ++k) {
        const int i = perm[k];
        memcpy(u + (k + 1) * d, u + k * d, (size_t)d * sizeof *u);
        /* levels 0, 1 step up by two levels (Delta = 1/2), levels 2, 3 down */
        sign[k] = lev[i] < 2 ? 1 : -1;
        u[(k + 1) * d + i] += 0.5 * sign[k];
        moved[k] = i;
    }
}

void vf_morris_effects(int d, long r, uint64_t seed, const double *f, vf_morris_index *out)
{
    double s[VF_UQ_MAX_DIM] = {0}, sa[VF_UQ_MAX_DIM] = {0}, s2[VF_UQ_MAX_DIM] = {0};
    long c[VF_UQ_MAX_DIM] = {0};
    double u[(VF_UQ_MAX_DIM + 1) * VF_UQ_MAX_DIM];
    int moved[VF_UQ_MAX_DIM], sign[VF_UQ_MAX_DIM];
    for (long t = 0; t < r; ++t) {
        vf_morris_trajectory(d, seed, t, u, moved, sign);
        const double *ft = f + t * (d + 1);
        for (int k = 0; k < d; ++k) {
            if (!isfinite(ft[k]) || !isfinite(ft[k + 1]))
                continue;
            const double ee = (ft[k + 1] - ft[k]) / (0.5 * sign[k]);
            const int i = moved[k];
            s[i] += ee;
            sa[i] += fabs(ee);
            s2[i] += ee * ee;
            ++c[i];
        }
    }
    for (int i = 0; i < d; ++i) {
        const double n = (double)c[i];
        out[i].effects = c[i];
        out[i].mu = c[i] ? s[i] / n : NAN;
        out[i].mu_star = c[i] ? sa[i] / n : NAN;
        out[i].sigma = c[i] > 1 ? sqrt(fmax(0.0, (s2[i] - s[i] * s[i] / n) / (n - 1.0))) : NAN;
    }
}
