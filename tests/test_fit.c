/* test_fit.c - calibration (fit.h, docs/model.md section 11) on data that the
 * steady solver did not make: synthetic runs from the event-driven
 * simulator (sim.c, itself checked against CVODE in test_sim.c) at a known
 * platform with direction-dependent friction and an eccentricity 8 % above
 * the nominal one, with 1 % Gaussian noise from fixed seeds. Checks:
 *   - recovery: every fitted value within 3 reported standard errors of the
 *     truth, chi2 inside its 99.9 % range, every run certified;
 *   - coverage over 50 seeds: the truth inside the reported 2-sigma
 *     interval in 85-99 % of the (seed, parameter) cases, and the reported
 *     standard errors within [0.7, 1.4] of the scatter of the fits;
 *   - m and r together (they enter almost only as m r): unidentifiable;
 *   - the three linear solvers give one answer;
 *   - a k_c observation, whose value is checked by the simulator (attached
 *     just below it, letting go just above);
 *   - a 5 kHz force log with sensor noise reduced to the cycle statistics;
 *   - refused inputs by the status they expect.
 */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vibroforce/fit.h"
#include "vibroforce/inverse.h"
#include "vibroforce/sim.h"

#define NRUNS 12
#define NSEEDS 50

static vf_params truth(void)
{
    vf_params p;
    vf_params_default(&p);
    p.mu_static_forward = p.mu_kinetic_forward = 0.42;
    p.mu_static_backward = p.mu_kinetic_backward = 0.47;
    p.r_m = 0.00177 * 1.08; /* 8 % off the nominal eccentricity */
    return p;
}

static const char *const fitted[3] = {"mu-forward", "mu-backward", "r"};

static double truth_of(const vf_params *t, const char *name)
{
    vf_fit_param q;
    vf_error msg;
    assert_int_equal(vf_fit_param_from_name(name, &q, &msg), VF_OK);
    return vf_param_get(t, (vf_param_field)__builtin_ctz(q.fields));
}

/* the simulator's steady numbers for each run, made once */
static vf_fit_run clean[NRUNS];

static void simulate_run(const vf_params *p, vf_sim_summary *s)
{
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = 3000; /* settled to ~1e-10 by 2000 at these points */
    o.tail_cycles = 10;
    o.samples_per_cycle = 0;
    assert_int_equal(vf_simulate(p, &o, NULL, NULL, s), VF_OK);
    assert_int_equal(s->tail_contacts_made, 0); /* attached throughout the tail */
}

static int setup(void **state)
{
    (void)state;
    const vf_params t = truth();
    const double ks[3] = {150.0, 300.0, 600.0}, ws[4] = {1000.0, 1050.0, 1100.0, 1150.0};
    int n = 0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 4; ++b) {
            vf_params p = t;
            p.k_n_per_m = ks[a];
            p.b_n_s_per_m = 0.01;
            p.omega_rad_s = ws[b];
            vf_sim_summary s;
            simulate_run(&p, &s);
            vf_fit_run *r = &clean[n++];
            vf_fit_run_clear(r);
            r->omega_rad_s = ws[b];
            r->k_n_per_m = ks[a];
            r->b_n_s_per_m = 0.01;
            r->value[VF_FIT_MEAN] = s.force_mean_n;
            r->value[VF_FIT_MIN] = s.force_min_n;
            r->value[VF_FIT_MAX] = s.force_max_n;
        }
    return 0;
}

/* deterministic normal deviates: Box-Muller on test_uniform01 (testutil.h) */

static double normal(uint64_t *s)
{
    const double u = test_uniform01(s), v = test_uniform01(s);
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* the clean runs with 1 % noise of seed `seed`; sd = the 1 % */
static void noisy(uint64_t seed, vf_fit_run *runs)
{
    uint64_t s = 0x9e3779b97f4a7c15ull ^ (seed * 0xbf58476d1ce4e5b9ull);
    for (int i = 0; i < 8; ++i)
        (void)test_uniform01(&s);
    for (int i = 0; i < NRUNS; ++i) {
        runs[i] = clean[i];
        for (int q = 0; q < 3; ++q) {
            runs[i].sd[q] = 0.01 * clean[i].value[q];
            runs[i].value[q] = clean[i].value[q] + runs[i].sd[q] * normal(&s);
        }
    }
}

static int params_of(const char *const *names, int n, vf_fit_param *out)
{
    vf_error msg;
    for (int i = 0; i < n; ++i)
        assert_int_equal(vf_fit_param_from_name(names[i], &out[i], &msg), VF_OK);
    return n;
}

static vf_status fit(const vf_fit_run *runs, int nruns, const char *const *names, int np,
                     const vf_fit_options *o, vf_fit_result *res, vf_fit_run_result *rr)
{
    vf_params start;
    vf_params_default(&start); /* mu 0.5 everywhere, the nominal r */
    vf_fit_param q[VF_FIT_MAX_PARAMS];
    params_of(names, np, q);
    vf_fit_options d;
    vf_fit_options_default(&d);
    return vf_fit_solve(&start, runs, nruns, q, np, o ? o : &d, res, rr);
}

static void test_recovery(void **state)
{
    (void)state;
    vf_fit_run runs[NRUNS];
    noisy(1, runs);
    vf_fit_result res;
    vf_fit_run_result rr[NRUNS];
    const vf_status st = fit(runs, NRUNS, fitted, 3, NULL, &res, rr);
    if (st != VF_OK)
        print_error("%s: %s\n", vf_status_str(st), res.message);
    assert_int_equal(st, VF_OK);
    const vf_params t = truth();
    for (int j = 0; j < 3; ++j) {
        const double tv = truth_of(&t, fitted[j]);
        printf("  %-12s start %.6g fitted %.8g +- %.3g, truth %.6g: %+.2f sigma\n", res.name[j],
               res.start[j], res.value[j], res.standard_error[j], tv,
               (res.value[j] - tv) / res.standard_error[j]);
        assert_true(res.standard_error[j] > 0.0 && isfinite(res.standard_error[j]));
        assert_true(fabs(res.value[j] - tv) <= 3.0 * res.standard_error[j]);
        /* and the fit moved towards the truth */
        assert_true(fabs(res.value[j] - tv) < fabs(res.start[j] - tv));
    }
    /* the eccentricity started 8 %, that is many sigma, away */
    assert_true(fabs(res.start[2] - truth_of(&t, "r")) > 10.0 * res.standard_error[2]);
    /* chi2 with 36 - 3 = 33 degrees of freedom: inside its 99.9 % range */
    printf("  chi2 %.2f for %ld dof, %d iterations, condition index %.3g\n", res.chi2, res.dof,
           res.iterations, res.condition_index);
    assert_int_equal(res.dof, 33);
    assert_true(res.chi2 > 13.0 && res.chi2 < 66.0);
    assert_int_equal(res.runs_not_certified, 0);
    assert_true(res.max_cycle_residual < 1e-10);
    for (int i = 0; i < NRUNS; ++i) {
        assert_int_equal(rr[i].status, VF_OK);
        assert_true(isfinite(rr[i].predicted[VF_FIT_MEAN]));
    }
    /* the correlation matrix: unit diagonal, symmetric, inside [-1, 1] */
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double c = res.correlation[i * VF_FIT_MAX_PARAMS + j];
            assert_true(fabs(c) <= 1.0 + 1e-12);
            assert_close(c, res.correlation[j * VF_FIT_MAX_PARAMS + i], 1e-12, 1.0);
            if (i == j)
                assert_close(c, 1.0, 1e-12, 1.0);
        }
}

static void test_coverage(void **state)
{
    (void)state;
    const vf_params t = truth();
    int inside[3] = {0, 0, 0}, n = 0;
    double sum[3] = {0}, sum2[3] = {0}, se[3] = {0};
    for (uint64_t seed = 100; seed < 100 + NSEEDS; ++seed) {
        vf_fit_run runs[NRUNS];
        noisy(seed, runs);
        vf_fit_result res;
        const vf_status st = fit(runs, NRUNS, fitted, 3, NULL, &res, NULL);
        if (st != VF_OK)
            print_error("seed %lu: %s: %s\n", (unsigned long)seed, vf_status_str(st), res.message);
        assert_int_equal(st, VF_OK);
        ++n;
        for (int j = 0; j < 3; ++j) {
            const double tv = truth_of(&t, fitted[j]);
            inside[j] += fabs(res.value[j] - tv) <= 2.0 * res.standard_error[j];
            sum[j] += res.value[j];
            sum2[j] += res.value[j] * res.value[j];
            se[j] += res.standard_error[j];
        }
    }
    const int pooled = inside[0] + inside[1] + inside[2];
    printf("  2-sigma coverage over %d seeds: %s %d, %s %d, %s %d; pooled %.1f %%\n", n,
           fitted[0], inside[0], fitted[1], inside[1], fitted[2], inside[2],
           100.0 * pooled / (3.0 * n));
    assert_true(pooled >= 0.85 * 3 * n && pooled <= 0.99 * 3 * n);
    for (int j = 0; j < 3; ++j) {
        const double m = sum[j] / n, sd = sqrt((sum2[j] - n * m * m) / (n - 1));
        printf("  %-12s scatter of the fits %.4g, mean reported se %.4g (ratio %.3f)\n",
               fitted[j], sd, se[j] / n, (se[j] / n) / sd);
        /* the sd of the scatter of 50 fits is known to ~10 %: 0.7-1.4 */
        assert_true((se[j] / n) / sd > 0.7 && (se[j] / n) / sd < 1.4);
    }
}

static void test_m_and_r_unidentifiable(void **state)
{
    (void)state;
    vf_fit_run runs[NRUNS];
    noisy(1, runs);
    static const char *const mr[2] = {"m", "r"};
    vf_fit_result res;
    const vf_status st = fit(runs, NRUNS, mr, 2, NULL, &res, NULL);
    printf("  %s: %s\n", vf_status_str(st), res.message);
    assert_int_equal(st, VF_ERR_UNIDENTIFIABLE);
    assert_int_equal(res.unidentifiable, 3u);
    assert_non_null(strstr(res.message, "m and r"));
    assert_true(isnan(res.standard_error[0]) && isnan(res.standard_error[1]));
    /* either alone is identified */
    static const char *const r_only[1] = {"r"};
    assert_int_equal(fit(runs, NRUNS, r_only, 1, NULL, &res, NULL), VF_OK);
}

static void test_linear_solvers_agree(void **state)
{
    (void)state;
    vf_fit_run runs[NRUNS];
    noisy(2, runs);
    vf_fit_options o;
    vf_fit_options_default(&o);
    vf_fit_result ref, res;
    assert_int_equal(fit(runs, NRUNS, fitted, 3, &o, &ref, NULL), VF_OK);
    const vf_fit_linear_solver others[2] = {VF_FIT_SPARSE_NORMAL_CHOLESKY, VF_FIT_DENSE_QR};
    for (int s = 0; s < 2; ++s) {
        o.linear_solver = others[s];
        assert_int_equal(fit(runs, NRUNS, fitted, 3, &o, &res, NULL), VF_OK);
        /* to what the stopping test leaves: 1e-3 standard errors */
        for (int j = 0; j < 3; ++j) {
            assert_close(res.value[j], ref.value[j], 1e-3, ref.standard_error[j]);
            assert_close(res.standard_error[j], ref.standard_error[j], 1e-4, 0);
        }
    }
}

/* A k_c observation among the force runs: the noise-free data give the
 * truth back. The k_c data point comes from the k_c search; the simulator
 * confirms it: attached 1 % below it, letting go 1 % above. */
static void test_kc_observation(void **state)
{
    (void)state;
    const vf_params t = truth();
    vf_params p = t;
    p.omega_rad_s = 1050.0;
    p.b_n_s_per_m = 0.01;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    vf_steady_options so;
    vf_steady_options_default(&so);
    vf_kc kc;
    assert_int_equal(vf_kc_compute(ws, &p, &so, &kc), VF_OK);
    vf_steady_workspace_free(ws);
    vf_sim_summary s;
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = 4000;
    o.samples_per_cycle = 0;
    p.k_n_per_m = 0.99 * kc.k_c_n_per_m;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &s), VF_OK);
    assert_int_equal(s.tail_contacts_made, 0);
    assert_true(s.force_min_n > 0.0);
    p.k_n_per_m = 1.01 * kc.k_c_n_per_m;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &s), VF_OK);
    assert_true(s.contact_losses > 0);

    vf_fit_run runs[NRUNS + 1];
    for (int i = 0; i < NRUNS; ++i) {
        runs[i] = clean[i];
        for (int q = 0; q < 3; ++q)
            runs[i].sd[q] = 0.01 * runs[i].value[q];
    }
    vf_fit_run *r = &runs[NRUNS];
    vf_fit_run_clear(r);
    r->kind = VF_FIT_RUN_KC;
    r->omega_rad_s = 1050.0;
    r->b_n_s_per_m = 0.01;
    r->value[VF_FIT_KC] = kc.k_c_n_per_m;
    r->sd[VF_FIT_KC] = 0.01 * kc.k_c_n_per_m;
    vf_fit_result res;
    vf_fit_run_result rr[NRUNS + 1];
    const vf_status st = fit(runs, NRUNS + 1, fitted, 3, NULL, &res, rr);
    if (st != VF_OK)
        print_error("%s: %s\n", vf_status_str(st), res.message);
    assert_int_equal(st, VF_OK);
    printf("  k_c %.6g N/m among 12 force runs: chi2 %.3g, k_c residual %.3g sd\n",
           kc.k_c_n_per_m, res.chi2, rr[NRUNS].residual[VF_FIT_KC]);
    for (int j = 0; j < 3; ++j) {
        const double tv = truth_of(&t, fitted[j]);
        printf("  %-12s %.8g +- %.3g (truth %.6g)\n", res.name[j], res.value[j],
               res.standard_error[j], tv);
        assert_true(fabs(res.value[j] - tv) <= 0.1 * res.standard_error[j]);
    }
    /* the certified k_c at the fit (the k_c search again) is the observation */
    assert_int_equal(rr[NRUNS].status, VF_OK);
    assert_close(rr[NRUNS].predicted[VF_FIT_KC], kc.k_c_n_per_m, 1e-6, 0);
    assert_non_null(strstr(rr[NRUNS].cycle_shape, "fwd"));
}

/* ---- a 5 kHz force log --------------------------------------------------- */

typedef struct {
    double *t, *f;
    long n, cap;
} trace_buf;

static int keep_samples(void *user, const vf_sim_row *r)
{
    trace_buf *b = user;
    if (r->event != VF_EV_SAMPLE || b->n >= b->cap)
        return 0;
    b->t[b->n] = r->t_s;
    b->f[b->n++] = r->force_n;
    return 0;
}

static void test_trace(void **state)
{
    (void)state;
    vf_params p = truth();
    p.k_n_per_m = 150.0;
    p.b_n_s_per_m = 0.01;
    p.omega_rad_s = 1050.0;
    const long cycles = 3000;
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = cycles;
    o.tail_cycles = 1000; /* the exact steady numbers over the last third */
    o.samples_per_cycle = 512;
    trace_buf fine = {NULL, NULL, 0, cycles * 512 + 16};
    fine.t = malloc(sizeof(double) * (size_t)fine.cap);
    fine.f = malloc(sizeof(double) * (size_t)fine.cap);
    assert_non_null(fine.t);
    assert_non_null(fine.f);
    vf_sim_summary s;
    assert_int_equal(vf_simulate(&p, &o, keep_samples, &fine, &s), VF_OK);
    /* what a sensor read at 5 kHz sees, with 1 mN of Gaussian noise; the
     * simulator's fine samples interpolated (error below 1e-7 N) */
    const double fs = 5000.0, noise = 1e-3, t_end = fine.t[fine.n - 1];
    const long n = (long)(t_end * fs);
    double *t = malloc(sizeof(double) * (size_t)n), *f = malloc(sizeof(double) * (size_t)n);
    assert_non_null(t);
    assert_non_null(f);
    uint64_t seed = 12345;
    long j = 0;
    for (long i = 0; i < n; ++i) {
        t[i] = (double)i / fs;
        while (j + 2 < fine.n && fine.t[j + 1] <= t[i])
            ++j;
        const double a = (t[i] - fine.t[j]) / (fine.t[j + 1] - fine.t[j]);
        f[i] = fine.f[j] + a * (fine.f[j + 1] - fine.f[j]) + noise * normal(&seed);
    }
    vf_trace_options to;
    vf_trace_options_default(&to);
    vf_trace_stats ts;
    vf_error msg;
    assert_int_equal(vf_trace_analyze(t, f, n, p.omega_rad_s, &to, &ts, &msg), VF_OK);
    printf("  %ld samples at %.1f Hz, %ld cycles, %ld used from t = %.3f s, %d bins\n", ts.samples,
           ts.sample_rate_hz, ts.cycles_total, ts.cycles_used, ts.t_steady_s, ts.bins);
    printf("  mean %.7g +- %.2g (true %.7g), waveform min %.7g +- %.2g (true %.7g), max %.7g +- "
           "%.2g (true %.7g), noise %.3g N\n",
           ts.mean_n, ts.mean_se_n, s.force_mean_n, ts.wave_min_n, ts.wave_min_se_n,
           s.force_min_n, ts.wave_max_n, ts.wave_max_se_n, s.force_max_n, ts.noise_sd_n);
    printf("  per cycle: mean %.6g sd %.2g, min %.6g sd %.2g, max %.6g sd %.2g\n", ts.cycle_mean_n,
           ts.cycle_mean_sd_n, ts.cycle_min_n, ts.cycle_min_sd_n, ts.cycle_max_n,
           ts.cycle_max_sd_n);
    assert_close(ts.sample_rate_hz, fs, 1e-6, 0);
    /* the transient from rest is cut, but not more than half */
    assert_true(ts.cycles_used >= ts.cycles_total / 2 && ts.cycles_used < ts.cycles_total);
    /* the noise level is found (10 %) */
    assert_close(ts.noise_sd_n, noise, 0.1, 0);
    /* mean, the waveform's min and max within 4 standard errors (which
     * include the bins' width effect) */
    assert_true(fabs(ts.mean_n - s.force_mean_n) <= 4.0 * ts.mean_se_n);
    assert_true(fabs(ts.wave_min_n - s.force_min_n) <= 4.0 * ts.wave_min_se_n);
    assert_true(fabs(ts.wave_max_n - s.force_max_n) <= 4.0 * ts.wave_max_se_n);
    /* the same log without noise: the sampling's own error remains, and
     * the standard errors say so (a fit weighted by the cycles' spread
     * alone, ~1e-13 N, would call every parameter unidentifiable) */
    vf_trace_stats q;
    {
        double *g = malloc(sizeof(double) * (size_t)n);
        assert_non_null(g);
        j = 0;
        for (long i = 0; i < n; ++i) {
            while (j + 2 < fine.n && fine.t[j + 1] <= t[i])
                ++j;
            const double a = (t[i] - fine.t[j]) / (fine.t[j + 1] - fine.t[j]);
            g[i] = fine.f[j] + a * (fine.f[j + 1] - fine.f[j]);
        }
        assert_int_equal(vf_trace_analyze(t, g, n, p.omega_rad_s, &to, &q, &msg), VF_OK);
        free(g);
    }
    printf("  noise-free: mean %.9g +- %.2g, min %.9g +- %.2g, max %.9g +- %.2g\n", q.mean_n,
           q.mean_se_n, q.wave_min_n, q.wave_min_se_n, q.wave_max_n, q.wave_max_se_n);
    assert_true(q.wave_min_se_n > 0.0 && q.wave_max_se_n > 0.0 && q.mean_se_n > 0.0);
    assert_true(fabs(q.mean_n - s.force_mean_n) <= 4.0 * q.mean_se_n);
    assert_true(fabs(q.wave_min_n - s.force_min_n) <= 4.0 * q.wave_min_se_n);
    assert_true(fabs(q.wave_max_n - s.force_max_n) <= 4.0 * q.wave_max_se_n);
    /* and stay below the noisy log's */
    assert_true(q.wave_min_se_n <= ts.wave_min_se_n && q.wave_max_se_n <= ts.wave_max_se_n);
    /* the per-cycle extremes of noisy samples are biased outward by ~2 sigma:
     * why the fit takes the waveform's */
    assert_true(ts.cycle_min_n < s.force_min_n - noise);
    assert_true(ts.cycle_max_n > s.force_max_n + noise);
    /* a time that goes back is refused, naming the sample */
    t[1000] = t[999];
    assert_int_equal(vf_trace_analyze(t, f, n, p.omega_rad_s, &to, &ts, &msg),
                     VF_ERR_INVALID_INPUT);
    assert_non_null(strstr(msg.message, "sample 1001"));
    free(t);
    free(f);
    free(fine.t);
    free(fine.f);
}

/* A log that has not settled: from rest, the push builds up over
 * hundreds of cycles (k = 150 N/m, 1050 rad/s). After 400 cycles the
 * per-cycle mean still rises by 14 % across the half kept: refused. After
 * 1000 its drift (0.2 %) is in the standard error, and the mean is within
 * 3 of them of the steady push's (vf_steady_solve); without it the error
 * was 36 standard errors. */
static void trace_of(long cycles, trace_buf *b)
{
    vf_params p;
    vf_params_default(&p); /* Table I, mu 0.5 */
    p.k_n_per_m = 150.0;
    p.b_n_s_per_m = 0.01;
    p.omega_rad_s = 1050.0;
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = cycles;
    o.samples_per_cycle = 50;
    b->n = 0;
    b->cap = cycles * 50 + 16;
    b->t = malloc(sizeof(double) * (size_t)b->cap);
    b->f = malloc(sizeof(double) * (size_t)b->cap);
    assert_non_null(b->t);
    assert_non_null(b->f);
    vf_sim_summary s;
    assert_int_equal(vf_simulate(&p, &o, keep_samples, b, &s), VF_OK);
}

static void test_trace_not_settled(void **state)
{
    (void)state;
    vf_trace_options to;
    vf_trace_options_default(&to);
    vf_trace_stats ts;
    vf_error msg;
    trace_buf b;
    trace_of(400, &b);
    assert_int_equal(vf_trace_analyze(b.t, b.f, b.n, 1050.0, &to, &ts, &msg),
                     VF_ERR_INVALID_INPUT);
    assert_non_null(strstr(msg.message, "not settled"));
    free(b.t);
    free(b.f);
    trace_of(1000, &b);
    assert_int_equal(vf_trace_analyze(b.t, b.f, b.n, 1050.0, &to, &ts, &msg), VF_OK);
    free(b.t);
    free(b.f);
    assert_true(ts.drift_n != 0.0);
    vf_params p;
    vf_params_default(&p); /* Table I, mu 0.5 */
    p.k_n_per_m = 150.0;
    p.b_n_s_per_m = 0.01;
    p.omega_rad_s = 1050.0;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    vf_steady_options so;
    vf_steady_options_default(&so);
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, &p, &so, &s), VF_OK);
    vf_steady_workspace_free(ws);
    assert_true(fabs(ts.mean_n - s.force_mean_n) <= 3.0 * ts.mean_se_n);
}

/* ---- refused inputs -------------------------------------------------------- */

static void expect_invalid(const vf_fit_run *runs, int nruns, vf_fit_param *q, int np,
                           const char *fragment)
{
    vf_params start;
    vf_params_default(&start);
    vf_fit_options o;
    vf_fit_options_default(&o);
    vf_fit_result res;
    const vf_status st = vf_fit_solve(&start, runs, nruns, q, np, &o, &res, NULL);
    if (st != VF_ERR_INVALID_INPUT || !strstr(res.message, fragment))
        print_error("%s: '%s' (expected '%s')\n", vf_status_str(st), res.message, fragment);
    assert_int_equal(st, VF_ERR_INVALID_INPUT);
    assert_non_null(strstr(res.message, fragment));
}

static void test_bad_inputs(void **state)
{
    (void)state;
    vf_fit_run runs[NRUNS];
    noisy(1, runs);
    vf_fit_param q[3];
    vf_error msg;
    params_of(fitted, 3, q);
    expect_invalid(runs, 2, q, 3, "at least as many runs as parameters");
    vf_fit_run bad[NRUNS];
    memcpy(bad, runs, sizeof bad);
    bad[3].sd[VF_FIT_MIN] = -1e-4;
    expect_invalid(bad, NRUNS, q, 3, "must be > 0");
    memcpy(bad, runs, sizeof bad);
    bad[3].sd[VF_FIT_MAX] = NAN;
    expect_invalid(bad, NRUNS, q, 3, "for every measured value or for none");
    memcpy(bad, runs, sizeof bad);
    bad[5].value[VF_FIT_MIN] = 1e-5; /* min force near 0: let go */
    expect_invalid(bad, NRUNS, q, 3, "refused");
    q[2].lo = 0.002;
    q[2].hi = 0.001;
    expect_invalid(runs, NRUNS, q, 3, "above upper bound");
    q[2].lo = 0.0018;
    q[2].hi = 0.0019;
    expect_invalid(runs, NRUNS, q, 3, "outside the bounds");
    params_of(fitted, 3, q);
    assert_int_equal(vf_fit_param_from_name("mu", &q[2], &msg), VF_OK);
    expect_invalid(runs, NRUNS, q, 3, "both fit");
    assert_int_equal(vf_fit_param_from_name("stiffness", &q[0], &msg),
                     VF_ERR_INVALID_INPUT);
    assert_non_null(strstr(msg.message, "not a model parameter"));
    assert_int_equal(vf_fit_param_from_name("omega", &q[0], &msg),
                     VF_ERR_INVALID_INPUT);
    assert_int_equal(vf_fit_param_from_name("object-mass", &q[0], &msg),
                     VF_ERR_INVALID_INPUT);
}

/* a run with no push at the start (below the onset of mu = 0.5) */
static void test_start_not_certified(void **state)
{
    (void)state;
    vf_fit_run runs[NRUNS];
    noisy(1, runs);
    runs[4].omega_rad_s = 900.0;
    vf_fit_result res;
    const vf_status st = fit(runs, NRUNS, fitted, 3, NULL, &res, NULL);
    printf("  %s: %s\n", vf_status_str(st), res.message);
    assert_int_equal(st, VF_ERR_FIT_START);
    assert_non_null(strstr(res.message, "run 5 (below_onset)"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_recovery),
        cmocka_unit_test(test_coverage),
        cmocka_unit_test(test_m_and_r_unidentifiable),
        cmocka_unit_test(test_linear_solvers_agree),
        cmocka_unit_test(test_kc_observation),
        cmocka_unit_test(test_trace),
        cmocka_unit_test(test_trace_not_settled),
        cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_start_not_certified),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
