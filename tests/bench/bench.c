/* bench.c - vibroforce-bench: throughput of every hot path, run on demand
 * (never as a timed test). Each benchmark times a fixed amount of real work
 * on one core unless it says otherwise and reports rates; --json prints
 * them all as one object.
 *
 *   sim_cycles_per_s       needle k = 150 N/m, b = 0.01 N s/m, omega = 1050, wall, no trace
 *   sim_pin_cycles_per_s   stiff pin k = 2.5e6 N/m, b = 200 N s/m, omega = 1050, wall
 *   steady_cold_points_per_s   certified steady states per second, independent
 *                          points (k 10..2000 N/m, b 1e-3..0.1 N s/m, omega
 *                          1000..1250 rad/s, pseudo-random), default guesses
 *   steady_aniso_cold_points_per_s   the same independent points under a
 *                          direction-dependent, static > kinetic friction law
 *                          (mu_static/kinetic forward 0.45/0.4, backward
 *                          0.55/0.5): every cycle shape, the general solver
 *                          where the paper's does not certify
 *   steady_warm_points_per_s   certified points per second of a 1000-point k
 *                          sweep (10..5000 N/m at omega 1100, b 0.01), each
 *                          started from its neighbour
 *   sweep_1e6_wall_s, sweep_1e6_points_per_s, sweep_1e6_peak_rss_mb
 *                          `vibroforce sweep` of 100 k (10..5000 N/m, log) x
 *                          100 omega (1000..1250 rad/s) x 100 b (1e-3..1 N s/m,
 *                          log) on all cores, CSV written to a temporary
 *                          folder; peak RSS of the sweep process (the only child)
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
#include <sys/wait.h>
#include <unistd.h>

#include "vibroforce/sim.h"
#include "vibroforce/steady.h"
#include "vibroforce/design.h"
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

/* the real command, end to end: a child process, timed, with its peak RSS */
static void bench_sweep(int quick)
{
    char dir[] = "/tmp/vibroforce-bench-XXXXXX";
    if (!mkdtemp(dir))
        return;
    char out[256];
    snprintf(out, sizeof out, "%s/sweep.csv", dir);
    const char *nk = quick ? "20" : "100";
    char kax[64], wax[64], bax[64];
    snprintf(kax, sizeof kax, "log:10:5000:%s", nk);
    snprintf(wax, sizeof wax, "lin:1000:1250:%s", nk);
    snprintf(bax, sizeof bax, "log:0.001:1:%s", nk);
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
    report(quick ? "sweep_8e3_wall_s" : "sweep_1e6_wall_s", wall);
    report(quick ? "sweep_8e3_points_per_s" : "sweep_1e6_points_per_s", points / wall);
    report(quick ? "sweep_8e3_peak_rss_mb" : "sweep_1e6_peak_rss_mb", ru.ru_maxrss / 1024.0);
    unlink(out);
    rmdir(dir);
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
    char msg[256];
    for (int j = 0; j < 3; ++j)
        vf_fit_param_from_name(names[j], &q[j], msg, sizeof msg);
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

typedef struct {
    const char *name;
    void (*run)(int quick);
} bench;

static const bench benches[] = {
    {"sim", bench_sim},
    {"steady", bench_steady},
    {"sweep", bench_sweep},
    {"design", bench_design},
    {"fit", bench_fit},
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
                 "Benchmarks: sim steady sweep design fit");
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
