/* bench.c - vibroforce-bench: throughput of every hot path, run on demand
 * (never as a timed test). Each benchmark times a fixed amount of real work
 * on one core unless it says otherwise and reports rates; --json prints
 * them all as one object.
 *
 *   sim_cycles_per_s       needle k = 150 N/m, b = 0.01 N s/m, omega = 1050, wall, no trace
 *   sim_pin_cycles_per_s   stiff pin k = 2.5e6 N/m, b = 200 N s/m, omega = 1050, wall
 *   planar_cycles_per_s    the planar platform (vf_planar_manoeuvre, no trace),
 *                          opposite senses at 900 rad/s, mu forward 0.4 and
 *                          backward 0.6: a stick and a CVODE slip each cycle
 *   planar_steer_cycles_per_s  the same base steered: motor D 1000, E 900
 *                          rad/s, mu 0.5 (slips, pivots about a point, sticks)
 *   steady_cold_points_per_s   certified steady states per second, independent
 *                          points (k 10..2000 N/m, b 1e-3..0.1 N s/m, omega
 *                          1000..1250 rad/s, pseudo-random), default guesses
 *   steady_aniso_cold_points_per_s   the same independent points under a
 *                          direction-dependent, static > kinetic friction law
 *                          (mu_static/kinetic forward 0.45/0.4, backward
 *                          0.55/0.5): every cycle shape, the general solver
 *                          where the paper's does not certify
 *   steady_random_platform_points_per_s   independent points where every model
 *                          parameter changes at every call: the four friction
 *                          coefficients (static 0.45..0.55, kinetic 85..100 %
 *                          of it), M, m, r within 5 %, and k, b, omega as above
 *   uq_1e5_samples_wall_s, uq_1e5_samples_no_kc_wall_s   `vibroforce uq` of 10^5
 *                          samples (10^4 with --quick, scaled by 10) of the needle
 *                          (k = 150, b = 0.01, omega = 1071.85 for 30 mN) under
 *                          mu ~ U(0.45, 0.55), m and r +- 5 % (uniform) on 2
 *                          threads: with each sample's k_c (the default) and
 *                          with --no-kc (steady state only)
 *   sobol_wall_s           `vibroforce uq --sobol`, 5 parameters (mu, M, m, r,
 *                          omega) at N = 4096: 28672 solves on 2 threads
 *   steady_warm_points_per_s   certified points per second of a 1000-point k
 *                          sweep (10..5000 N/m at omega 1100, b 0.01), each
 *                          started from its neighbour
 *   sweep_1e6_wall_s, sweep_1e6_points_per_s, sweep_1e6_peak_rss_mb
 *                          `vibroforce sweep` of 100 k (10..5000 N/m, log) x
 *                          100 omega (1000..1250 rad/s) x 100 b (1e-3..1 N s/m,
 *                          log) on all cores, CSV written to a temporary
 *                          folder; peak RSS of the sweep process (the only child)
 *   steady_detaches_points_per_s, steady_edge_certified_points_per_s
 *                          10^4 points of a steady study in continuation chains
 *                          (vf_study_run_chain, one core): k log:20000:200000:100
 *                          x omega lin:1000:1250:100, b = 0.01 (90 % detach), and
 *                          k log:10:3000:100 on the same speeds (all certified)
 *   sweep_1e6_edge_wall_s  `vibroforce sweep` of k log:100:30000:100 x omega
 *                          lin:980:1250:100 x b log:0.001:1:100 on all cores: a grid
 *                          that leaves the permissible range
 *   startup_ms, startup_steady_ms, startup_true_ms   median wall time of
 *                          `vibroforce steady --help`, of one steady solve, and
 *                          of /bin/true (the floor of a process here)
 *   kc_points_per_s        k_c per second in a kc study (vf_study_run_chain, one
 *                          core): omega lin:1000:1250:100 x b log:0.001:1:10,
 *                          each chain continued along omega from its neighbour
 *   kc_curve_wall_s, kc_curve_points_per_s   vf_kc_curve from below the onset to
 *                          just below lift-off at b = 0.01 (one core), and the
 *                          points it took per second
 *   design_wall_s, design_evals_per_s   the default design problem (30 mN,
 *                          ripple <= 5 %, margin 0.2, ...; vibroforce design
 *                          --force 0.03) on all cores
 *   fit_1k_runs_wall_s, fit_10k_runs_wall_s   vf_fit_solve of 1,000 / 10,000
 *                          runs (mean, min, max force each, 1 % noise) for
 *                          mu-forward, mu-backward, r from mu 0.5 and the
 *                          nominal r, truth 0.42 / 0.47 / 1.08 r; k 20..600 N/m
 *                          x omega 1000..1180 rad/s, b 0.01; start states,
 *                          Ceres (SPARSE_SCHUR, all cores), certification and
 *                          covariance included. The data come from the steady
 *                          solver at the truth (speed, not evidence: the tests
 *                          use the simulator)
 *   fit_1k_peak_rss_mb, fit_10k_peak_rss_mb   peak RSS of the process after
 *                          each (the 10k value must be ~10 x the 1k one above
 *                          the baseline fit_rss_baseline_mb)
 *   fit_sparse_vs_dense_speedup   the 1,000-run problem with DENSE_QR against
 *                          SPARSE_SCHUR: seconds per Levenberg-Marquardt
 *                          iteration in ceres::Solve (DENSE_QR limited to one
 *                          iteration: it takes about a minute)
 */
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

#include "vibroforce/planar.h"
#include "vibroforce/sim.h"
#include "vibroforce/steady.h"
#include "vibroforce/design.h"
#include "vibroforce/study.h"
#include "vibroforce/kc_curve.h"
#include "vibroforce/fit.h"
#include <math.h>
#include <stdint.h>

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

typedef struct {
    const char *key;
    double value;
} metric;

static metric metrics[64];
static int nmetrics;

static void report(const char *key, double value)
{
    metrics[nmetrics].key = key;
    metrics[nmetrics++].value = value;
}

static double sim_rate(double k, double b, double w, long cycles)
{
    vf_params p;
    vf_params_default(&p);
    p.k_n_per_m = k;
    p.b_n_s_per_m = b;
    p.omega_rad_s = w;
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = cycles;
    o.samples_per_cycle = 0;
    vf_sim_summary s;
    const double t0 = now_s();
    if (vf_simulate(&p, &o, NULL, NULL, &s) != VF_OK)
        return -1.0;
    return cycles / (now_s() - t0);
}

static void bench_sim(int quick)
{
    const long n = quick ? 20000 : 400000;
    report("sim_cycles_per_s", sim_rate(150.0, 0.01, 1050.0, n));
    report("sim_pin_cycles_per_s", sim_rate(2.5e6, 200.0, 1050.0, n / 4));
}

/* deterministic uniform numbers in [0, 1) (xorshift64*) */
static double uniform(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ull) >> 11) * 0x1.0p-53;
}

static void bench_steady(int quick)
{
    vf_steady_workspace *ws = vf_steady_workspace_new();
    vf_steady_options o;
    vf_steady_options_default(&o);
    vf_params p;
    vf_params_default(&p);
    vf_steady s, prev;
    p.k_n_per_m = 150.0; /* builds the workspace's guess table, once */
    p.b_n_s_per_m = 0.01;
    p.omega_rad_s = 1100.0;
    vf_steady_solve(ws, &p, &o, &s);

    const int n = quick ? 2000 : 40000;
    uint64_t seed = 0x9e3779b97f4a7c15ull;
    long ok = 0;
    double t0 = now_s();
    for (int i = 0; i < n; ++i) {
        p.k_n_per_m = 10.0 * pow(200.0, uniform(&seed));
        p.b_n_s_per_m = 1e-3 * pow(100.0, uniform(&seed));
        p.omega_rad_s = 1000.0 + 250.0 * uniform(&seed);
        ok += vf_steady_solve(ws, &p, &o, &s) == VF_OK;
    }
    report("steady_cold_points_per_s", ok / (now_s() - t0));
    report("steady_cold_certified_fraction", (double)ok / n);

    vf_params pa = p;
    pa.mu_static_forward = 0.45;
    pa.mu_kinetic_forward = 0.4;
    pa.mu_static_backward = 0.55;
    pa.mu_kinetic_backward = 0.5;
    pa.k_n_per_m = 150.0; /* the guess table of this law, once */
    pa.b_n_s_per_m = 0.01;
    pa.omega_rad_s = 1100.0;
    vf_steady_solve(ws, &pa, &o, &s);
    seed = 0x9e3779b97f4a7c15ull;
    ok = 0;
    t0 = now_s();
    for (int i = 0; i < n; ++i) {
        pa.k_n_per_m = 10.0 * pow(200.0, uniform(&seed));
        pa.b_n_s_per_m = 1e-3 * pow(100.0, uniform(&seed));
        pa.omega_rad_s = 1000.0 + 250.0 * uniform(&seed);
        ok += vf_steady_solve(ws, &pa, &o, &s) == VF_OK;
    }
    report("steady_aniso_cold_points_per_s", ok / (now_s() - t0));
    report("steady_aniso_cold_certified_fraction", (double)ok / n);

    /* every model parameter new at every call, as in a Monte Carlo over
     * tolerances: the four coefficients independently (static 0.45..0.55,
     * kinetic 85..100 % of it), M, m, r within 5 %, and k, b, omega as
     * above */
    vf_params p0;
    vf_params_default(&p0);
    seed = 0x9e3779b97f4a7c15ull;
    ok = 0;
    t0 = now_s();
    for (int i = 0; i < n; ++i) {
        vf_params q = p0;
        q.mu_static_forward = 0.45 + 0.1 * uniform(&seed);
        q.mu_kinetic_forward = q.mu_static_forward * (0.85 + 0.15 * uniform(&seed));
        q.mu_static_backward = 0.45 + 0.1 * uniform(&seed);
        q.mu_kinetic_backward = q.mu_static_backward * (0.85 + 0.15 * uniform(&seed));
        q.M_kg *= 0.95 + 0.1 * uniform(&seed);
        q.m_kg *= 0.95 + 0.1 * uniform(&seed);
        q.r_m *= 0.95 + 0.1 * uniform(&seed);
        q.k_n_per_m = 10.0 * pow(200.0, uniform(&seed));
        q.b_n_s_per_m = 1e-3 * pow(100.0, uniform(&seed));
        q.omega_rad_s = 1000.0 + 250.0 * uniform(&seed);
        ok += vf_steady_solve(ws, &q, &o, &s) == VF_OK;
    }
    report("steady_random_platform_points_per_s", ok / (now_s() - t0));
    report("steady_random_platform_certified_fraction", (double)ok / n);

    const int reps = quick ? 2 : 40;
    ok = 0;
    p.b_n_s_per_m = 0.01;
    p.omega_rad_s = 1100.0;
    t0 = now_s();
    for (int r = 0; r < reps; ++r) {
        int have = 0;
        for (int i = 0; i < 1000; ++i) {
            p.k_n_per_m = 10.0 * pow(500.0, i / 999.0);
            const vf_status st = have ? vf_steady_solve_from(ws, &p, &o, &prev, &s)
                                      : vf_steady_solve(ws, &p, &o, &s);
            if (st == VF_OK) {
                ++ok;
                prev = s;
                have = 1;
            }
        }
    }
    report("steady_warm_points_per_s", ok / (now_s() - t0));
    vf_steady_workspace_free(ws);
}

/* a steady study run chain by chain on this thread: points per second */
static double study_rate(const char *k_axis, long *points)
{
    vf_study *s = vf_study_new(VF_Q_STEADY);
    if (!s)
        return -1.0;
    vf_params p;
    vf_params_default(&p);
    p.b_n_s_per_m = 0.01;
    vf_study_set_params(s, &p);
    vf_study_set_axis(s, VF_AX_K, k_axis, NULL);
    vf_study_set_axis(s, VF_AX_OMEGA, "lin:1000:1250:100", NULL);
    vf_steady_workspace *ws = vf_steady_workspace_new();
    vf_text t = {0};
    double rate = -1.0;
    if (ws && vf_study_check(s, NULL) == VF_OK) {
        const double t0 = now_s();
        for (long c = 0; c < vf_study_chains(s); ++c) {
            t.len = 0;
            vf_study_run_chain(s, c, ws, &t);
        }
        rate = vf_study_points(s) / (now_s() - t0);
        *points = vf_study_points(s);
    }
    vf_text_free(&t);
    vf_steady_workspace_free(ws);
    vf_study_free(s);
    return rate;
}

static void bench_edge(int quick)
{
    (void)quick;
    long n;
    report("steady_detaches_points_per_s", study_rate("log:20000:200000:100", &n));
    report("steady_edge_certified_points_per_s", study_rate("log:10:3000:100", &n));
}

static int count_point(void *user, const vf_kc_point *pt)
{
    (void)pt;
    ++*(long *)user;
    return 0;
}

static void bench_kc(int quick)
{
    vf_study *s = vf_study_new(VF_Q_KC);
    vf_steady_workspace *ws = vf_steady_workspace_new();
    if (!s || !ws) {
        vf_study_free(s);
        vf_steady_workspace_free(ws);
        return;
    }
    vf_study_set_axis(s, VF_AX_OMEGA, quick ? "lin:1000:1250:20" : "lin:1000:1250:100", NULL);
    vf_study_set_axis(s, VF_AX_B, "log:0.001:1:10", NULL);
    vf_text t = {0};
    if (vf_study_check(s, NULL) == VF_OK) {
        const double t0 = now_s();
        for (long c = 0; c < vf_study_chains(s); ++c) {
            t.len = 0;
            vf_study_run_chain(s, c, ws, &t);
        }
        report("kc_points_per_s", vf_study_points(s) / (now_s() - t0));
    }
    vf_text_free(&t);
    vf_study_free(s);
    vf_params p;
    vf_params_default(&p);
    p.b_n_s_per_m = 0.01;
    vf_steady_options o;
    vf_steady_options_default(&o);
    long n = 0;
    const double t0 = now_s();
    if (vf_kc_curve(ws, &p, &o, VF_KC_ALONG_OMEGA, 900.0, 0.999999999 * vf_omega_liftoff_rad_s(&p),
                    count_point, &n) == VF_OK) {
        const double wall = now_s() - t0;
        report("kc_curve_wall_s", wall);
        report("kc_curve_points_per_s", n / wall);
    }
    vf_steady_workspace_free(ws);
}

/* the real command, end to end: a child process, timed, with its peak RSS */
static void run_sweep(int quick, const char *kax, const char *wax, const char *bax,
                      const char *wall_key, const char *rate_key, const char *rss_key);

static void bench_sweep(int quick)
{
    const char *nk = quick ? "20" : "100";
    char kax[64], wax[64], bax[64];
    snprintf(kax, sizeof kax, "log:10:5000:%s", nk);
    snprintf(wax, sizeof wax, "lin:1000:1250:%s", nk);
    snprintf(bax, sizeof bax, "log:0.001:1:%s", nk);
    run_sweep(quick, kax, wax, bax, quick ? "sweep_8e3_wall_s" : "sweep_1e6_wall_s",
              quick ? "sweep_8e3_points_per_s" : "sweep_1e6_points_per_s",
              quick ? "sweep_8e3_peak_rss_mb" : "sweep_1e6_peak_rss_mb");
    snprintf(kax, sizeof kax, "log:100:30000:%s", nk);
    snprintf(wax, sizeof wax, "lin:980:1250:%s", nk);
    run_sweep(quick, kax, wax, bax, quick ? "sweep_8e3_edge_wall_s" : "sweep_1e6_edge_wall_s",
              NULL, quick ? "sweep_8e3_edge_peak_rss_mb" : "sweep_1e6_edge_peak_rss_mb");
}

static void run_sweep(int quick, const char *kax, const char *wax, const char *bax,
                      const char *wall_key, const char *rate_key, const char *rss_key)
{
    char dir[] = "/tmp/vibroforce-bench-XXXXXX";
    if (!mkdtemp(dir))
        return;
    char out[256];
    snprintf(out, sizeof out, "%s/sweep.csv", dir);
    const double t0 = now_s();
    const pid_t pid = fork();
    if (pid == 0) {
        execl(VF_CLI_PATH, "vibroforce", "sweep", "--quantity", "steady", "--k", kax, "--omega",
              wax, "--b", bax, "--out", out, "--quiet", (char *)NULL);
        _exit(127);
    }
    int status = 0;
    struct rusage ru;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0 || getrusage(RUSAGE_CHILDREN, &ru) != 0) {
        fprintf(stderr, "vibroforce-bench: the sweep failed\n");
        return;
    }
    const double wall = now_s() - t0;
    const double points = quick ? 8000.0 : 1e6;
    report(wall_key, wall);
    if (rate_key)
        report(rate_key, points / wall);
    /* the largest child so far: the first sweep's, then the larger of both */
    report(rss_key, ru.ru_maxrss / 1024.0);
    unlink(out);
    rmdir(dir);
}

/* a child `vibroforce uq ...`, timed; -1 if it fails */
static double run_uq(const char *samples, const char *extra1, const char *extra2,
                     const char *extra3)
{
    const double t0 = now_s();
    const pid_t pid = fork();
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout))
            _exit(127);
        execl(VF_CLI_PATH, "vibroforce", "uq", "--k", "150", "--b", "0.01", "--omega",
              "1071.8501949072981", "--mu", "uniform:0.45:0.55", "--m", "uniform:1.995e-4:2.205e-4",
              "--r", "uniform:1.6815e-3:1.8585e-3", "--samples", samples, "--threads", "2", "--json",
              extra1, extra2, extra3, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "vibroforce-bench: vibroforce uq failed\n");
        return -1.0;
    }
    return now_s() - t0;
}

static void bench_uq(int quick)
{
    const char *n = quick ? "10000" : "100000";
    const double scale = quick ? 10.0 : 1.0;
    report("uq_1e5_samples_no_kc_wall_s", scale * run_uq(n, "--no-kc", (char *)NULL, NULL));
    report("uq_1e5_samples_wall_s", scale * run_uq(n, (char *)NULL, NULL, NULL));
    report("sobol_wall_s",
           run_uq("4096", "--sobol", "--M=uniform:0.114:0.126", "--omega=uniform:1061:1082"));
}

static void bench_design(int quick)
{
    (void)quick;
    vf_design_problem p;
    vf_design_problem_default(&p);
    const long nc = sysconf(_SC_NPROCESSORS_ONLN);
    p.threads = nc > 0 ? (int)nc : 1;
    vf_design_result r;
    const double t0 = now_s();
    if (vf_design_solve(&p, &r) != VF_OK)
        fprintf(stderr, "vibroforce-bench: the default design is not ok\n");
    const double t = now_s() - t0;
    report("design_wall_s", t);
    report("design_evals_per_s", r.evaluations / t);
}

static double peak_rss_mb(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss / 1024.0 : -1.0;
}

/* n runs on a k x omega grid at the truth of bench_fit, with 1 % noise */
static long fit_runs(long n, vf_fit_run *runs)
{
    vf_params t;
    vf_params_default(&t);
    t.mu_static_forward = t.mu_kinetic_forward = 0.42;
    t.mu_static_backward = t.mu_kinetic_backward = 0.47;
    t.r_m = 0.00177 * 1.08;
    t.b_n_s_per_m = 0.01;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    vf_steady_options o;
    vf_steady_options_default(&o);
    const long nk = n >= 10000 ? 100 : 25, nw = n / nk;
    uint64_t seed = 0x2545f4914f6cdd1dull;
    long m = 0;
    for (long a = 0; a < nk; ++a)
        for (long b = 0; b < nw; ++b) {
            t.k_n_per_m = 20.0 * pow(30.0, (double)a / (double)(nk - 1));
            t.omega_rad_s = 1000.0 + 180.0 * (double)b / (double)(nw - 1);
            vf_steady st;
            if (vf_steady_solve(ws, &t, &o, &st) != VF_OK)
                continue;
            vf_fit_run *r = &runs[m++];
            vf_fit_run_clear(r);
            r->omega_rad_s = t.omega_rad_s;
            r->k_n_per_m = t.k_n_per_m;
            r->b_n_s_per_m = t.b_n_s_per_m;
            const double v[3] = {st.force_mean_n, st.force_min_n, st.force_max_n};
            for (int q = 0; q < 3; ++q) {
                /* Box-Muller */
                const double u1 = uniform(&seed) + 1e-300, u2 = uniform(&seed);
                r->sd[q] = 0.01 * v[q];
                r->value[q] = v[q] + r->sd[q] * sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
            }
        }
    vf_steady_workspace_free(ws);
    return m;
}

static void bench_fit(int quick)
{
    const long n1 = quick ? 200 : 1000, n10 = quick ? 2000 : 10000;
    vf_fit_run *runs = malloc(sizeof *runs * (size_t)n10);
    if (!runs)
        return;
    vf_params start;
    vf_params_default(&start);
    vf_fit_param q[3];
    const char *names[3] = {"mu-forward", "mu-backward", "r"};
    for (int j = 0; j < 3; ++j)
        vf_fit_param_from_name(names[j], &q[j], NULL);
    vf_fit_options o;
    vf_fit_options_default(&o);
    const long nc = sysconf(_SC_NPROCESSORS_ONLN);
    o.threads = nc > 0 ? (int)nc : 1;
    vf_fit_result res;
    report("fit_rss_baseline_mb", peak_rss_mb());
    long m = fit_runs(n1, runs);
    double t0 = now_s();
    vf_status st = vf_fit_solve(&start, runs, m, q, 3, &o, &res, NULL);
    report(quick ? "fit_200_runs_wall_s" : "fit_1k_runs_wall_s", now_s() - t0);
    report(quick ? "fit_200_peak_rss_mb" : "fit_1k_peak_rss_mb", peak_rss_mb());
    if (st != VF_OK)
        fprintf(stderr, "vibroforce-bench: the %ld-run fit is %s: %s\n", m, vf_status_str(st),
                res.message);
    const double sparse_per_it = res.solver_s / (res.iterations > 0 ? res.iterations : 1);
    report("fit_1k_iterations", res.iterations);
    report("fit_1k_s_per_iteration", sparse_per_it);
    const long m10 = fit_runs(n10, runs);
    t0 = now_s();
    st = vf_fit_solve(&start, runs, m10, q, 3, &o, &res, NULL);
    report(quick ? "fit_2k_runs_wall_s" : "fit_10k_runs_wall_s", now_s() - t0);
    report(quick ? "fit_2k_peak_rss_mb" : "fit_10k_peak_rss_mb", peak_rss_mb());
    if (st != VF_OK)
        fprintf(stderr, "vibroforce-bench: the %ld-run fit is %s: %s\n", m10, vf_status_str(st),
                res.message);
    report("fit_10k_iterations", res.iterations);
    report("fit_10k_ceres_s", res.solver_s);
    /* the same 1k problem, dense: per iteration */
    m = fit_runs(n1, runs);
    o.linear_solver = VF_FIT_DENSE_QR;
    o.max_iterations = 1;
    o.covariance = 0;
    vf_fit_solve(&start, runs, m, q, 3, &o, &res, NULL);
    const double dense_per_it = res.solver_s / (res.iterations > 0 ? res.iterations : 1);
    report("fit_1k_dense_s_per_iteration", dense_per_it);
    report("fit_sparse_vs_dense_speedup", dense_per_it / sparse_per_it);
    free(runs);
}
static double planar_rate(double wd, double we, double mu_f, double mu_b, long cycles)
{
    vf_params p;
    vf_params_default(&p);
    p.mu_static_forward = p.mu_kinetic_forward = mu_f;
    p.mu_static_backward = p.mu_kinetic_backward = mu_b;
    vf_planar pl;
    vf_planar_default(&pl);
    vf_planar_options o;
    vf_planar_options_default(&o);
    o.samples_per_cycle = 0;
    const vf_planar_leg leg = {wd, we, VF_SENSE_OPPOSITE, cycles};
    const double t0 = now_s();
    if (vf_planar_manoeuvre(&p, &pl, &leg, 1, &o, NULL, NULL, NULL) != VF_OK)
        return -1.0;
    return cycles / (now_s() - t0);
}

static void bench_planar(int quick)
{
    const long n = quick ? 500 : 10000;
    report("planar_cycles_per_s", planar_rate(900.0, 900.0, 0.4, 0.6, n));
    report("planar_steer_cycles_per_s", planar_rate(1000.0, 900.0, 0.5, 0.5, n / 2));
}

/* startup_ms: the median wall time of `vibroforce steady --help` (all a
 * call costs before it computes: exec, dynamic linking, initialisers) and
 * startup_steady_ms of one `vibroforce steady` solve, over 51 runs each,
 * against startup_true_ms of /bin/true, the floor of a process on this
 * machine. */
static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* posix_spawn (clone with CLONE_VFORK on glibc): a fork would copy this
 * benchmark's page tables, Ceres and all, and charge that to the child */
static double spawn_median_ms(char *const argv[], int n)
{
    double t[64];
    if (n > 64)
        n = 64;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    for (int i = 0; i < n; ++i) {
        const double t0 = now_s();
        pid_t pid;
        int st;
        if (posix_spawn(&pid, argv[0], &fa, NULL, argv, environ) != 0)
            return NAN;
        waitpid(pid, &st, 0);
        t[i] = 1e3 * (now_s() - t0);
    }
    posix_spawn_file_actions_destroy(&fa);
    qsort(t, (size_t)n, sizeof t[0], cmp_double);
    return t[n / 2];
}

static void bench_startup(int quick)
{
    const int n = quick ? 11 : 51;
    char *help[] = {VF_CLI_PATH, "steady", "--help", NULL};
    char *solve[] = {VF_CLI_PATH, "steady", "--k", "150", "--b", "0.01", "--omega", "1050", NULL};
    char *tru[] = {"/bin/true", NULL};
    report("startup_ms", spawn_median_ms(help, n));
    report("startup_steady_ms", spawn_median_ms(solve, n));
    report("startup_true_ms", spawn_median_ms(tru, n));
}

typedef struct {
    const char *name;
    void (*run)(int quick);
} bench;

static const bench benches[] = {
    {"sim", bench_sim},
    {"planar", bench_planar},
    {"steady", bench_steady},
    {"edge", bench_edge},
    {"kc", bench_kc},
    {"sweep", bench_sweep},
    {"design", bench_design},
    {"uq", bench_uq},
    {"fit", bench_fit},
    {"startup", bench_startup},
};

int main(int argc, char **argv)
{
    int json = 0, quick = 0;
    const char *only = NULL;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--json") == 0)
            json = 1;
        else if (strcmp(argv[i], "--quick") == 0)
            quick = 1;
        else if (strcmp(argv[i], "--only") == 0 && i + 1 < argc)
            only = argv[++i];
        else if (strcmp(argv[i], "--help") == 0) {
            puts("Usage: vibroforce-bench [--json] [--quick] [--only NAME]\n"
                 "Throughput of vibroforce's hot paths on this machine.\n"
                 "Benchmarks: sim steady edge kc sweep design fit uq startup");
            return 0;
        } else {
            fprintf(stderr, "vibroforce-bench: unknown argument '%s'\n", argv[i]);
            return 2;
        }
    }
    for (size_t i = 0; i < sizeof benches / sizeof benches[0]; ++i)
        if (!only || strcmp(only, benches[i].name) == 0)
            benches[i].run(quick);
    if (json) {
        printf("{");
        for (int i = 0; i < nmetrics; ++i)
            printf("%s\"%s\": %.6g", i ? ", " : "", metrics[i].key, metrics[i].value);
        printf("}\n");
    } else {
        for (int i = 0; i < nmetrics; ++i)
            printf("%-32s %.6g\n", metrics[i].key, metrics[i].value);
    }
    return 0;
}
