/* sweep_planar.c - `vibroforce sweep --quantity planar`: the planar
 * platform (planar.h; docs/model.md section 13) over a grid of the two
 * motor speeds, for one sense or both, one CSV row per point with its
 * status. A separate path from the study machinery of the other
 * quantities (study.h): no --study file, --resume, --shard or --threads;
 * the grid runs in one thread, in order, and the file appears only when
 * it is complete. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "out_file.h"
#include "vibroforce/grid.h"
#include "vibroforce/planar.h"

enum { OPT_Q = OPT_COMMAND_FIRST, OPT_WD, OPT_WE, OPT_SENSE, OPT_PHASE, OPT_L, OPT_H0, OPT_OUT, OPT_QUIET };

static const cli_command sweep_planar_cmd = {
    .name = "sweep",
    .usage =
        "Usage: vibroforce sweep --quantity planar --omega-d GRID --omega-e GRID --out FILE.csv\n"
        "The planar platform (vibroforce planar) at every point of omega-d x omega-e\n"
        "(omega-d innermost), for each sense: one row per point with its status, drift\n"
        "and rotation per cycle of motor E, speed and turning rate. A point at which a\n"
        "contact point lifts off gets a row with status liftoff.\n",
    .flags = (const cli_flag[]){
        {"quantity", OPT_Q, "planar", NULL, "the planar platform (the other quantities: sweep -h)"},
        {"omega-d", OPT_WD, "GRID", NULL,
         "speeds of motor D: a value, a list a,b,c, lin:START:STOP:N or log:START:STOP:N "
         "(rad/s)"},
        {"omega-e", OPT_WE, "GRID", NULL, "speeds of motor E, the same way"},
        {"sense", OPT_SENSE, "S", NULL, "same, opposite (default) or both (opposite first)"},
        {"phase", OPT_PHASE, "P", "", "as for vibroforce planar"},
        {"l", OPT_L, "L", "m", "as for vibroforce planar"},
        {"h0", OPT_H0, "H", "m", "as for vibroforce planar"},
        {"out", OPT_OUT, "FILE.csv", NULL, "the result (written whole when complete)"},
        {"quiet", OPT_QUIET, NULL, NULL, "no progress on stderr"},
        {0}},
    .params = VF_PARAM_PLATFORM,
    .params_file = 1,
};

typedef struct {
    vf_planar pl;
    vf_axis ax[2];
    int have[2], quiet, nsenses;
    vf_sense senses[2];
    const char *out_path;
} sweep_planar_args;

static int sweep_planar_flag(void *user, int code, const char *arg, double v)
{
    sweep_planar_args *a = user;
    char err[400];
    switch (code) {
    case OPT_Q:
        return 0; /* planar: how we got here */
    case OPT_WD:
    case OPT_WE: {
        const int k = code == OPT_WE;
        if (vf_axis_parse(arg, &a->ax[k], err, sizeof err) != VF_OK) {
            cli_error("sweep: --%s: %s", k ? "omega-e" : "omega-d", err);
            return -1;
        }
        a->have[k] = 1;
        return 0;
    }
    case OPT_SENSE:
        if (strcmp(arg, "both") == 0) {
            a->senses[0] = VF_SENSE_OPPOSITE;
            a->senses[1] = VF_SENSE_SAME;
            a->nsenses = 2;
        } else if (vf_sense_parse(arg, &a->senses[0]) == 0) {
            a->nsenses = 1;
        } else {
            cli_error("sweep: --sense: '%s' is not one of same, opposite, both", arg);
            return -1;
        }
        return 0;
    case OPT_PHASE: a->pl.phase_rad = v; return 0;
    case OPT_L:
        a->pl.l_m = v;
        a->pl.motor_y_m = v / 4.0;
        return 0;
    case OPT_H0: a->pl.h0_m = v; return 0;
    case OPT_OUT: a->out_path = arg; return 0;
    case OPT_QUIET: a->quiet = 1; return 0;
    default:
        return -1;
    }
}

int cmd_sweep_planar(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    static sweep_planar_args A;
    memset(&A, 0, sizeof A);
    vf_planar_default(&A.pl);
    A.senses[0] = A.senses[1] = VF_SENSE_OPPOSITE;
    A.nsenses = 1;
    int json = 0;
    const int pr = cli_parse(&sweep_planar_cmd, argc, argv, &cp, &json, sweep_planar_flag, &A);
    if (pr != CLI_PARSE_OK)
        return pr == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    vf_planar pl = A.pl;
    vf_axis *ax = A.ax;
    const int *have = A.have, quiet = A.quiet, nsenses = A.nsenses;
    const vf_sense *senses = A.senses;
    const char *out_path = A.out_path;
    char err[PATH_MAX + 200];
    if (!have[0] || !have[1]) {
        cli_error("sweep: --quantity planar needs --%s", have[0] ? "omega-e" : "omega-d");
        return EXIT_BAD_INPUT;
    }
    if (!out_path) {
        cli_error("sweep: --out is required");
        return EXIT_BAD_INPUT;
    }
    if (cli_params_finish(&cp, VF_PARAM_PLATFORM) != 0)
        return EXIT_BAD_INPUT;
    /* the geometry, phase and platform at a corner of the grid; lift-off
     * is a row's status, not an error */
    {
        vf_planar q = pl;
        q.omega_d_rad_s = vf_axis_value(&ax[0], 0);
        q.omega_e_rad_s = vf_axis_value(&ax[1], 0);
        vf_planar_field f;
        vf_param_field pf;
        char msg[600];
        const vf_status vs = vf_planar_validate(&cp.p, &q, &f, &pf, msg, sizeof msg);
        if (vs == VF_ERR_INVALID_INPUT) {
            if (f == VF_PLANAR_PLATFORM && pf != VF_PARAM_NONE)
                cli_param_error(&cp, pf, msg);
            else
                cli_error("sweep: --%s: %s", vf_planar_field_name(f), msg);
            return EXIT_BAD_INPUT;
        }
    }
    for (int k = 0; k < 2; ++k) {
        double lo, hi;
        vf_axis_range(&ax[k], &lo, &hi);
        if (!(lo > 0.0)) {
            cli_error("sweep: --%s: the speeds must be > 0 rad/s, got %g", k ? "omega-e" : "omega-d", lo);
            return EXIT_BAD_INPUT;
        }
    }
    cli_out o;
    const int orc = cli_out_open(&o, out_path, err, sizeof err);
    if (orc != 0) {
        if (orc == EXIT_RUNTIME)
            cli_error_io("sweep: --out: %s", err);
        else
            cli_error("sweep: --out: %s", err);
        return orc;
    }
    const vf_params *p = &cp.p;
    fprintf(o.f,
            "# vibroforce %s sweep --quantity planar: omega_d %ld values, omega_e %ld values, "
            "senses %s%s, phase_rad=%.17g l_m=%.17g h0_m=%.17g motor_y_m=%.17g\n"
            "# M_kg=%.17g m_kg=%.17g r_m=%.17g mu_static_forward=%.17g mu_kinetic_forward=%.17g "
            "mu_static_backward=%.17g mu_kinetic_backward=%.17g g_m_s2=%.17g\n"
            "omega_d_rad_s,omega_e_rad_s,sense,status,drift_x_per_cycle_m,drift_y_per_cycle_m,"
            "rotation_per_cycle_rad,speed_mm_s,turn_rate_deg_s,period_cycles,cycles_to_settle\n",
            VF_VERSION, ax[0].n, ax[1].n, vf_sense_str(senses[0]),
            nsenses == 2 ? ",same" : "", pl.phase_rad, pl.l_m, pl.h0_m, pl.motor_y_m, p->M_kg,
            p->m_kg, p->r_m, p->mu_static_forward, p->mu_kinetic_forward, p->mu_static_backward,
            p->mu_kinetic_backward, p->g_m_s2);
    vf_planar_options opt;
    vf_planar_options_default(&opt);
    opt.samples_per_cycle = 0;
    const long total = (long)nsenses * ax[0].n * ax[1].n;
    long done = 0, ok = 0;
    for (int si = 0; si < nsenses; ++si)
        for (long j = 0; j < ax[1].n; ++j)
            for (long i = 0; i < ax[0].n; ++i) {
                vf_planar q = pl;
                q.sense = senses[si];
                q.omega_d_rad_s = vf_axis_value(&ax[0], i);
                q.omega_e_rad_s = vf_axis_value(&ax[1], j);
                vf_planar_result R;
                const vf_status st = vf_planar_compute(p, &q, &opt, NULL, NULL, &R);
                ok += st == VF_OK;
                fprintf(o.f, "%.17g,%.17g,%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%ld,%ld\n",
                        q.omega_d_rad_s, q.omega_e_rad_s, vf_sense_str(q.sense),
                        vf_status_str(st), R.drift_x_per_cycle_m, R.drift_y_per_cycle_m,
                        R.rotation_per_cycle_rad, R.speed_mm_s, R.turn_rate_deg_s,
                        R.period_cycles, R.cycles_to_settle);
                if (++done % 16 == 0 && !quiet)
                    fprintf(stderr, "\rsweep planar: %ld of %ld points", done, total);
            }
    if (!quiet)
        fprintf(stderr, "\rsweep planar: %ld points, %ld ok\n", total, ok);
    if (ferror(o.f)) {
        cli_out_abort(&o);
        cli_error_io("sweep: writing '%s' failed", out_path);
        return EXIT_RUNTIME;
    }
    if (cli_out_commit(&o, err, sizeof err) != 0) {
        cli_error_io("sweep: %s", err);
        return EXIT_RUNTIME;
    }
    return 0;
}
