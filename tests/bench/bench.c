/* bench.c - vibroforce-bench: throughput of every hot path, run on demand
 * (never as a timed test). Each benchmark times a fixed amount of real work
 * on one core unless it says otherwise and reports rates; --json prints
 * them all as one object.
 *
 *   sim_cycles_per_s       needle k = 150 N/m, b = 0.01 N s/m, omega = 1050, wall, no trace
 *   sim_pin_cycles_per_s   stiff pin k = 2.5e6 N/m, b = 200 N s/m, omega = 1050, wall
 */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "vibroforce/sim.h"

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

typedef struct {
    const char *name;
    void (*run)(int quick);
} bench;

static const bench benches[] = {
    {"sim", bench_sim},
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
                 "Benchmarks: sim");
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
