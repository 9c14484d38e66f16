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

static const char help[] =
    "Usage: vibroforce sweep --quantity planar --omega-d GRID --omega-e GRID --out FILE.csv\n"
    "The planar platform (vibroforce planar) at every point of omega-d x omega-e\n"
    "(omega-d innermost), for each sense: one row per point with its status, drift\n"
    "and rotation per cycle of motor E, speed and turning rate. A point at which a\n"
    "contact point lifts off gets a row with status liftoff.\n\n"
    "      --omega-d, --omega-e GRID  a value, a list a,b,c, lin:START:STOP:N or\n"
    "                            log:START:STOP:N (rad/s)\n"
    "      --sense S             same, opposite (default) or both (opposite first)\n"
    "      --phase P, --l L, --h0 H   as for vibroforce planar\n"
    "      --out FILE.csv        the result (written whole when complete)\n"
    "      --quiet               no progress on stderr\n\n";

enum { OPT_Q = OPT_COMMAND_FIRST, OPT_WD, OPT_WE, OPT_SENSE, OPT_PHASE, OPT_L, OPT_H0, OPT_OUT, OPT_QUIET };

int cmd_sweep_planar(int argc, char **argv)
{
    static const struct option opts[] = {
        CLI_PLATFORM_OPTIONS,
        {"help", no_argument, 0, OPT_HELP},
        {"quantity", required_argument, 0, OPT_Q},
        {"omega-d", required_argument, 0, OPT_WD},
        {"omega-e", required_argument, 0, OPT_WE},
        {"sense", required_argument, 0, OPT_SENSE},
        {"phase", required_argument, 0, OPT_PHASE},
        {"l", required_argument, 0, OPT_L},
        {"h0", required_argument, 0, OPT_H0},
        {"out", required_argument, 0, OPT_OUT},
        {"quiet", no_argument, 0, OPT_QUIET},
        {0, 0, 0, 0}};
    cli_params cp;
    cli_params_init(&cp);
    vf_planar pl;
    vf_planar_default(&pl);
    vf_axis ax[2];
    int have[2] = {0, 0}, json = 0, quiet = 0, c;
    vf_sense senses[2] = {VF_SENSE_OPPOSITE, VF_SENSE_OPPOSITE};
    int nsenses = 1;
    const char *out_path = NULL;
    char err[PATH_MAX + 200];
    while ((c = cli_getopt(argc, argv, opts, "sweep")) != -1) {
        const int h = cli_common_option(&cp, c, optarg, &json, help);
        if (h == CLI_EXIT_HELP)
            return 0;
        if (h == CLI_EXIT_BAD)
            return EXIT_BAD_INPUT;
        if (h == CLI_HANDLED)
            continue;
        int bad = 0;
        switch (c) {
        case OPT_Q:
            break; /* planar: how we got here */
        case OPT_WD:
        case OPT_WE: {
            const int k = c == OPT_WE;
            if (vf_axis_parse(optarg, &ax[k], err, sizeof err) != VF_OK) {
                cli_error("sweep: --%s: %s", k ? "omega-e" : "omega-d", err);
                bad = 1;
            }
            have[k] = 1;
            break;
        }
        case OPT_SENSE:
            if (strcmp(optarg, "both") == 0) {
                senses[1] = VF_SENSE_SAME;
                nsenses = 2;
            } else if (vf_sense_parse(optarg, &senses[0]) == 0) {
                nsenses = 1;
            } else {
                cli_error("sweep: --sense: '%s' is not one of same, opposite, both", optarg);
                bad = 1;
            }
            break;
        case OPT_PHASE:
            bad = cli_flag_double("phase", optarg, &pl.phase_rad) != 0;
            break;
        case OPT_L:
            bad = cli_flag_double("l", optarg, &pl.l_m) != 0;
            pl.motor_y_m = pl.l_m / 4.0;
            break;
        case OPT_H0:
            bad = cli_flag_double("h0", optarg, &pl.h0_m) != 0;
            break;
        case OPT_OUT:
            out_path = optarg;
            break;
        case OPT_QUIET:
            quiet = 1;
            break;
        default:
            bad = 1;
        }
        if (bad)
            return EXIT_BAD_INPUT;
    }
    if (cli_no_positionals(argc, argv, "sweep") != 0)
        return EXIT_BAD_INPUT;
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
