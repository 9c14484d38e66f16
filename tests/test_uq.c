/* test_uq.c - the uncertainty machinery (uq.c) against independent methods:
 * quantiles against CDFs inverted by bisection and moments against
 * numerical integration; the scrambled Sobol' points against the net
 * property and their error rate against Monte Carlo's; the Wilson interval
 * against published values; Sobol' indices on the Ishigami function against
 * its analytic indices and on the steady push against a brute-force double
 * loop; Morris effects on a function whose effects are known. */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vibroforce/steady.h"
#include "vibroforce/study.h"
#include "vibroforce/uq.h"

#define PI 3.14159265358979323846

/* CDFs written from their definitions, not from the quantiles */
static double cdf(const vf_dist *d, double x)
{
    switch (d->kind) {
    case VF_DIST_NORMAL:
        return 0.5 * erfc(-(x - d->a) / (d->b * sqrt(2.0)));
    case VF_DIST_TRUNCNORMAL: {
        const double F = 0.5 * erfc(-(x - d->a) / (d->b * sqrt(2.0)));
        const double Fa = 0.5 * erfc(-(d->c - d->a) / (d->b * sqrt(2.0)));
        const double Fb = 0.5 * erfc(-(d->d - d->a) / (d->b * sqrt(2.0)));
        return x <= d->c ? 0.0 : x >= d->d ? 1.0 : (F - Fa) / (Fb - Fa);
    }
    case VF_DIST_UNIFORM:
        return x <= d->a ? 0.0 : x >= d->b ? 1.0 : (x - d->a) / (d->b - d->a);
    case VF_DIST_LOGNORMAL:
        return x <= 0.0 ? 0.0 : 0.5 * erfc(-log(x / d->a) / (log(d->b) * sqrt(2.0)));
    default: {
        const double a = d->a, c = d->b, b = d->c;
        if (x <= a)
            return 0.0;
        if (x >= b)
            return 1.0;
        return x <= c ? (x - a) * (x - a) / ((b - a) * (c - a))
                      : 1.0 - (b - x) * (b - x) / ((b - a) * (b - c));
    }
    }
}

static double bisect_quantile(const vf_dist *d, double u, double lo, double hi)
{
    for (int i = 0; i < 200; ++i) {
        const double m = 0.5 * (lo + hi);
        if (cdf(d, m) < u)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

static void test_distributions(void **st)
{
    (void)st;
    static const char *specs[] = {"normal:0.5:0.02", "truncnormal:0.5:0.1:0.42:0.7",
                                  "truncnormal:0:1:3:5", "uniform:0.45:0.55",
                                  "lognormal:0.001:1.05", "triangular:1:1.7:4"};
    for (size_t s = 0; s < sizeof specs / sizeof specs[0]; ++s) {
        vf_dist d;
        vf_error msg;
        assert_int_equal(vf_dist_parse(specs[s], &d, &msg), VF_OK);
        char back[300];
        vf_dist_format(&d, back, sizeof back);
        vf_dist e;
        assert_int_equal(vf_dist_parse(back, &e, &msg), VF_OK);
        assert_true(memcmp(&d, &e, sizeof d) == 0);
        const double lo = d.kind == VF_DIST_LOGNORMAL ? 0.0 : -100.0, hi = 100.0;
        for (double u = 0.0005; u < 1.0; u += 0.0371) {
            const double q = vf_dist_quantile(&d, u), r = bisect_quantile(&d, u, lo, hi);
            assert_close(q, r, 1e-9, fabs(r) + 1e-3);
        }
        /* mean and SD by the midpoint rule on the quantile function:
         * E[X] = int_0^1 Q(u) du */
        const int n = 2000000;
        double m1 = 0.0, m2 = 0.0;
        for (int i = 0; i < n; ++i) {
            const double x = vf_dist_quantile(&d, (i + 0.5) / n);
            m1 += x;
            m2 += x * x;
        }
        m1 /= n;
        m2 /= n;
        assert_close(vf_dist_mean(&d), m1, 1e-5, fabs(m1) + vf_dist_sd(&d));
        assert_close(vf_dist_sd(&d), sqrt(m2 - m1 * m1), 2e-3, 0);
    }
    /* the standard normal quantile in the far tails, against erfc, to the
     * conditioning of u itself: rounding u (1.1e-16 near 1) moves x by
     * 1.1e-16 / phi(x) */
    for (double x = -8.0; x <= 8.0; x += 0.37) {
        const double u = 0.5 * erfc(-x / sqrt(2.0));
        const double cond = 2.3e-16 * fmax(u, 1e-300) / (exp(-0.5 * x * x) / sqrt(2.0 * PI));
        assert_close(vf_normal_quantile(u), x, 1.0, 1e-14 * fabs(x) + 4.0 * cond);
    }
}

static void test_bad_distributions(void **st)
{
    (void)st;
    static const char *bad[] = {"gauss:1:2",       "normal:1:0",         "normal:1:-1",
                                "normal:1",        "normal:1:2:3",       "uniform:2:1",
                                "uniform:1:1",     "triangular:0:2:1",   "triangular:0:-1:1",
                                "lognormal:-1:2",  "lognormal:1:1",      "truncnormal:0:1:2:1",
                                "normal:x:1",      "normal:1:inf",       "normal:1:1e-2x",
                                "truncnormal:0:1:50:60", ""};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        vf_dist d;
        vf_error msg;
        assert_int_equal(vf_dist_parse(bad[i], &d, &msg), VF_ERR_INVALID_INPUT);
        assert_true(strlen(msg.message) > 10);
    }
}

static void test_mvn(void **st)
{
    (void)st;
    vf_uq_set s;
    memset(&s, 0, sizeof s);
    const int ids[2] = {3, 5};
    const double mean[2] = {0.5, 1e-3};
    const double cov[4] = {4e-4, 3e-7, 3e-7, 1e-9}; /* correlation 0.75 */
    vf_error msg;
    assert_int_equal(vf_uq_set_mvn(&s, 2, ids, mean, cov, &msg), VF_OK);
    /* the sample covariance of many points */
    const long n = 1 << 16;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (long i = 0; i < n; ++i) {
        double u[2], x[2];
        vf_sample_point(VF_SAMPLING_SOBOL, 7, (uint64_t)i, 2, u);
        vf_uq_transform(&s, u, x);
        sx += x[0], sy += x[1], sxx += x[0] * x[0], syy += x[1] * x[1], sxy += x[0] * x[1];
    }
    sx /= n, sy /= n;
    assert_close(sx, 0.5, 1e-4, 0);
    assert_close(sy, 1e-3, 1e-4, 0);
    assert_close(sxx / n - sx * sx, 4e-4, 1e-2, 0);
    assert_close(syy / n - sy * sy, 1e-9, 1e-2, 0);
    assert_close(sxy / n - sx * sy, 3e-7, 1e-2, 0);
    /* not positive definite, not symmetric */
    const double npd[4] = {1.0, 2.0, 2.0, 1.0}, nsym[4] = {1.0, 0.5, 0.1, 1.0};
    memset(&s, 0, sizeof s);
    assert_int_equal(vf_uq_set_mvn(&s, 2, ids, mean, npd, &msg), VF_ERR_INVALID_INPUT);
    assert_non_null(strstr(msg.message, "positive definite"));
    assert_int_equal(vf_uq_set_mvn(&s, 2, ids, mean, nsym, &msg), VF_ERR_INVALID_INPUT);
}

/* every elementary interval of volume 2^-m with t = 0 in dimensions 1, 2
 * (0-based 0, 1) holds exactly one of the first 2^m points, scrambled or not */
static void test_sobol_nets(void **st)
{
    (void)st;
    const int m = 10;
    const long n = 1L << m;
    for (int scr = 0; scr < 2; ++scr)
        for (int a = 0; a <= m; ++a) {
            const int b = m - a; /* intervals 2^-a by 2^-b */
            int *count = calloc((size_t)n, sizeof *count);
            for (long i = 0; i < n; ++i) {
                double u[2];
                if (scr) {
                    vf_sample_point(VF_SAMPLING_SOBOL, 12345, (uint64_t)i, 2, u);
                } else {
                    uint32_t x[2];
                    vf_sobol_point_u32((uint32_t)i, 2, x);
                    u[0] = x[0] * 0x1.0p-32, u[1] = x[1] * 0x1.0p-32;
                }
                assert_true(u[0] >= 0.0 && u[0] < 1.0 && u[1] >= 0.0 && u[1] < 1.0);
                const long cx = (long)(u[0] * (double)(1L << a)), cy = (long)(u[1] * (double)(1L << b));
                ++count[cx * (1L << b) + cy];
            }
            for (long c = 0; c < n; ++c)
                assert_int_equal(count[c], 1);
            free(count);
        }
    /* the one-dimensional projections of 12 dimensions are stratified */
    for (int d = 0; d < 12; ++d) {
        int *count = calloc((size_t)n, sizeof *count);
        for (long i = 0; i < n; ++i) {
            double u[12];
            vf_sample_point(VF_SAMPLING_SOBOL, 99, (uint64_t)i, 12, u);
            ++count[(long)(u[d] * n)];
        }
        for (long c = 0; c < n; ++c)
            assert_int_equal(count[c], 1);
        free(count);
    }
    /* the published start of dimension 2: 1/2, 1/4, 3/4, 3/8, 7/8, 1/8, 5/8 */
    static const double d2[] = {0.0, 0.5, 0.25, 0.75, 0.375, 0.875, 0.125, 0.625};
    for (int i = 0; i < 8; ++i) {
        uint32_t x[2];
        vf_sobol_point_u32((uint32_t)i, 2, x);
        assert_true(x[1] * 0x1.0p-32 == d2[i]);
    }
}

/* the RMSE over 32 seeds of the integral of a smooth function in 4
 * dimensions: MC falls as N^-1/2, scrambled Sobol' about as N^-3/2 */
static double rmse(vf_sampling how, long n)
{
    /* f = prod_i cos(u_i - 1/2), integral (2 sin(1/2))^4 */
    const double exact = pow(2.0 * sin(0.5), 4);
    double s2 = 0.0;
    for (int r = 0; r < 32; ++r) {
        double s = 0.0;
        for (long i = 0; i < n; ++i) {
            double u[4];
            vf_sample_point(how, 1000 + (uint64_t)r, (uint64_t)i, 4, u);
            s += cos(u[0] - 0.5) * cos(u[1] - 0.5) * cos(u[2] - 0.5) * cos(u[3] - 0.5);
        }
        const double e = s / n - exact;
        s2 += e * e;
    }
    return sqrt(s2 / 32.0);
}

static void test_rates(void **st)
{
    (void)st;
    const double mc1 = rmse(VF_SAMPLING_MC, 256), mc2 = rmse(VF_SAMPLING_MC, 4096);
    const double qs1 = rmse(VF_SAMPLING_SOBOL, 256), qs2 = rmse(VF_SAMPLING_SOBOL, 4096);
    const double mc_rate = log(mc1 / mc2) / log(16.0), qs_rate = log(qs1 / qs2) / log(16.0);
    print_message("RMSE rate: MC %.3f (theory 0.5), scrambled Sobol' %.3f (theory 1.5 - log)\n",
                  mc_rate, qs_rate);
    assert_true(mc_rate > 0.3 && mc_rate < 0.7);
    assert_true(qs_rate > 1.2);
    assert_true(qs2 < mc2 / 100.0);
}

static void test_wilson_quantile(void **st)
{
    (void)st;
    double lo, hi;
    /* Newcombe (1998), Table I, method 3: 81/263 -> 0.2553, 0.3662; 15/148
     * -> 0.0624, 0.1605; 0/20 -> 0, 0.1611; 1/29 -> 0.0061, 0.1718 */
    const long k[] = {81, 15, 0, 1}, n[] = {263, 148, 20, 29};
    const double L[] = {0.2553, 0.0624, 0.0, 0.0061}, H[] = {0.3662, 0.1605, 0.1611, 0.1718};
    for (int i = 0; i < 4; ++i) {
        vf_wilson_interval(k[i], n[i], 1.959963984540054, &lo, &hi);
        assert_true(fabs(lo - L[i]) < 6e-5 && fabs(hi - H[i]) < 6e-5);
    }
    /* numpy.quantile([1, 2, 4, 7, 11], p) (type 7) */
    const double x[] = {1, 2, 4, 7, 11};
    assert_close(vf_quantile_sorted(x, 5, 0.5), 4.0, 1e-15, 0);
    assert_close(vf_quantile_sorted(x, 5, 0.1), 1.4, 1e-15, 0);
    assert_close(vf_quantile_sorted(x, 5, 0.95), 10.2, 1e-14, 0);
    assert_true(vf_quantile_sorted(x, 5, 1.0) == 11.0 && vf_quantile_sorted(x, 5, 0.0) == 1.0);
}

/* Ishigami, a = 7, b = 0.1 on (-pi, pi)^3 */
static double ishigami(const double *x)
{
    return sin(x[0]) + 7.0 * sin(x[1]) * sin(x[1]) + 0.1 * pow(x[2], 4) * sin(x[0]);
}

static void test_sobol_ishigami(void **st)
{
    (void)st;
    const double a = 7.0, b = 0.1, pi4 = pow(PI, 4), pi8 = pow(PI, 8);
    const double V = a * a / 8 + b * pi4 / 5 + b * b * pi8 / 18 + 0.5;
    const double V1 = 0.5 * pow(1 + b * pi4 / 5, 2), V2 = a * a / 8, V13 = 8 * b * b * pi8 / 225;
    const double S1[3] = {V1 / V, V2 / V, 0.0}, ST[3] = {(V1 + V13) / V, V2 / V, V13 / V};
    const int d = 3;
    const long N = 1 << 13;
    double *fA = malloc(N * sizeof *fA), *fB = malloc(N * sizeof *fB),
           *fAB = malloc(3 * N * sizeof *fAB);
    for (long j = 0; j < N; ++j) {
        double u[6], A[3], B[3], AB[3];
        vf_sample_point(VF_SAMPLING_SOBOL, 2026, (uint64_t)j, 6, u);
        for (int i = 0; i < 3; ++i) {
            A[i] = -PI + 2 * PI * u[i];
            B[i] = -PI + 2 * PI * u[3 + i];
        }
        fA[j] = ishigami(A);
        fB[j] = ishigami(B);
        for (int i = 0; i < 3; ++i) {
            memcpy(AB, A, sizeof AB);
            AB[i] = B[i];
            fAB[i * N + j] = ishigami(AB);
        }
    }
    /* a NaN drops its row, nothing else */
    fAB[1 * N + 17] = NAN;
    vf_sobol_result r;
    assert_int_equal(vf_sobol_indices(d, N, fA, fB, fAB, 200, 5, 0.95, &r), VF_OK);
    assert_int_equal(r.rows_used, N - 1);
    for (int i = 0; i < 3; ++i) {
        print_message("Ishigami x%d: S1 %.4f [%.4f, %.4f] (exact %.4f), ST %.4f [%.4f, %.4f] "
                      "(exact %.4f)\n",
                      i + 1, r.index[i].first, r.index[i].first_lo, r.index[i].first_hi, S1[i],
                      r.index[i].total, r.index[i].total_lo, r.index[i].total_hi, ST[i]);
        assert_true(fabs(r.index[i].first - S1[i]) < 0.02);
        assert_true(fabs(r.index[i].total - ST[i]) < 0.02);
        /* the intervals hold the exact values and are not absurdly wide */
        assert_true(r.index[i].first_lo <= S1[i] + 0.005 && S1[i] - 0.005 <= r.index[i].first_hi);
        assert_true(r.index[i].total_lo <= ST[i] + 0.005 && ST[i] - 0.005 <= r.index[i].total_hi);
        assert_true(r.index[i].first_hi - r.index[i].first_lo < 0.1);
    }
    assert_close(r.variance, V, 0.02, 0);
    free(fA);
    free(fB);
    free(fAB);
}

/* Morris on f = 3 u0 + u1 u2 + 0 u3: mu of u0 is 3 exactly, sigma 0; u3 none */
static void test_morris(void **st)
{
    (void)st;
    const int d = 4;
    const long r = 50;
    double *f = malloc((size_t)r * (d + 1) * sizeof *f);
    for (long t = 0; t < r; ++t) {
        double u[(4 + 1) * 4];
        int moved[4], sign[4];
        vf_morris_trajectory(d, 42, t, u, moved, sign);
        for (int k = 0; k <= d; ++k) {
            const double *x = u + k * d;
            for (int i = 0; i < d; ++i)
                assert_true(x[i] > 0.0 && x[i] < 1.0);
            f[t * (d + 1) + k] = 3.0 * x[0] + x[1] * x[2];
        }
        /* every coordinate moves once */
        int seen = 0;
        for (int k = 0; k < d; ++k)
            seen |= 1 << moved[k];
        assert_int_equal(seen, 15);
    }
    vf_morris_index m[4];
    vf_morris_effects(d, r, 42, f, m);
    assert_close(m[0].mu, 3.0, 1e-12, 0);
    assert_true(m[0].sigma < 1e-12);
    assert_true(m[3].mu_star == 0.0);
    /* u1's effect is u2, over the levels 1/8..7/8: mu* in (1/8, 7/8), sigma > 0 */
    assert_true(m[1].mu_star > 0.2 && m[1].mu_star < 0.8 && m[1].sigma > 0.05);
    free(f);
}

/* The steady push's mean force under mu ~ U(0.45, 0.55), m ~ N(0.21 g, 2 %) and omega ~ U(1060, 1100) at the needle
 * (k = 150, b = 0.01; the paper's m = 0.21 g): Saltelli's first-order indices against a
 * brute-force double loop, Var(E[f | x_i]) / Var(f) with the inner mean
 * over 32 points of the others and the outer variance over 32 values of
 * x_i, corrected for the inner means' own noise. */
typedef struct {
    vf_steady_workspace *ws;
    vf_steady_options o;
    vf_uq_set set;
} model;

static double fmean(model *M, const double *u)
{
    double x[3];
    vf_uq_transform(&M->set, u, x);
    vf_params p;
    vf_params_default(&p);
    p.k_n_per_m = 150.0;
    p.b_n_s_per_m = 0.01;
    vf_params_set_mu(&p, x[0]);
    p.m_kg = x[1];
    p.omega_rad_s = x[2];
    vf_steady s;
    return vf_steady_solve(M->ws, &p, &M->o, &s) == VF_OK ? s.force_mean_n : NAN;
}

static void test_sobol_model_double_loop(void **st)
{
    (void)st;
    model M;
    M.ws = vf_steady_workspace_new();
    vf_steady_options_default(&M.o);
    memset(&M.set, 0, sizeof M.set);
    vf_error msg;
    M.set.nind = 3;
    assert_int_equal(vf_dist_parse("uniform:0.45:0.55", &M.set.dist[0], &msg), VF_OK);
    assert_int_equal(vf_dist_parse("normal:2.1e-4:4.2e-6", &M.set.dist[1], &msg), VF_OK);
    assert_int_equal(vf_dist_parse("uniform:1060:1100", &M.set.dist[2], &msg), VF_OK);
    const int d = 3;
    const long N = 2048;
    double *fA = malloc(N * sizeof *fA), *fB = malloc(N * sizeof *fB),
           *fAB = malloc(3 * N * sizeof *fAB);
    for (long j = 0; j < N; ++j) {
        double u[6], ab[3];
        vf_sample_point(VF_SAMPLING_SOBOL, 3, (uint64_t)j, 6, u);
        fA[j] = fmean(&M, u);
        fB[j] = fmean(&M, u + 3);
        for (int i = 0; i < 3; ++i) {
            memcpy(ab, u, sizeof ab);
            ab[i] = u[3 + i];
            fAB[i * N + j] = fmean(&M, ab);
        }
    }
    vf_sobol_result r;
    assert_int_equal(vf_sobol_indices(d, N, fA, fB, fAB, 100, 1, 0.95, &r), VF_OK);
    assert_int_equal(r.rows_used, N);
    /* the double loop, on its own Monte Carlo points */
    const int no = 32, ni = 32;
    double total = 0.0, total2 = 0.0;
    long cnt = 0;
    for (int i = 0; i < d; ++i) {
        double m[32], w[32], sum = 0.0, within = 0.0;
        for (int a = 0; a < no; ++a) {
            double uo[3];
            vf_sample_point(VF_SAMPLING_MC, 900 + (uint64_t)i, (uint64_t)a, 3, uo);
            double s = 0.0, s2 = 0.0;
            for (int b = 0; b < ni; ++b) {
                double u[3];
                vf_sample_point(VF_SAMPLING_MC, 77 + (uint64_t)i, (uint64_t)(a * ni + b), 3, u);
                u[i] = uo[i];
                const double f = fmean(&M, u);
                assert_true(isfinite(f));
                s += f, s2 += f * f;
                total += f, total2 += f * f, ++cnt;
            }
            m[a] = s / ni;
            w[a] = (s2 - s * s / ni) / (ni - 1); /* inner variance */
            sum += m[a];
        }
        double vo = 0.0;
        for (int a = 0; a < no; ++a) {
            vo += (m[a] - sum / no) * (m[a] - sum / no);
            within += w[a];
        }
        vo /= no - 1;
        /* E[var of an inner mean] = E[inner variance] / ni */
        const double vmain = vo - within / no / ni;
        const double vt = total2 / cnt - (total / cnt) * (total / cnt);
        const double s1 = vmain / vt;
        print_message("steady F_mean, input %d: Saltelli S1 %.3f [%.3f, %.3f], double loop %.3f\n",
                      i, r.index[i].first, r.index[i].first_lo, r.index[i].first_hi, s1);
        /* the double loop's own standard error with 32 x 32 points is about
         * 0.04 for an index near 0.4, Saltelli's at N = 2048 about as much */
        assert_true(fabs(r.index[i].first - s1) < 0.1);
        assert_true(r.index[i].first_lo < s1 + 0.03 && s1 - 0.03 < r.index[i].first_hi);
    }
    /* mu dominates the force; the two others are smaller but not nothing */
    assert_true(r.index[0].first > r.index[1].first && r.index[0].first > r.index[2].first);
    free(fA);
    free(fB);
    free(fAB);
    vf_steady_workspace_free(M.ws);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_distributions),
        cmocka_unit_test(test_bad_distributions),
        cmocka_unit_test(test_mvn),
        cmocka_unit_test(test_sobol_nets),
        cmocka_unit_test(test_rates),
        cmocka_unit_test(test_wilson_quantile),
        cmocka_unit_test(test_sobol_ishigami),
        cmocka_unit_test(test_morris),
        cmocka_unit_test(test_sobol_model_double_loop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
