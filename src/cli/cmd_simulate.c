/* cmd_simulate.c - `vibroforce simulate`: the event-driven hybrid model
 * (sim.h; docs/model.md section 3) from rest, an optional trace CSV, and a
 * summary of the last --tail-cycles cycles. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "out_file.h"
#include "vibroforce/sim.h"

enum { OPT_TARGET = OPT_COMMAND_FIRST, OPT_GAP, OPT_CYCLES, OPT_TAIL, OPT_SPC, OPT_OUT, OPT_TRACE_CYCLES };

static const cli_command simulate_cmd = {
    .name = "simulate",
    .usage =
        "Usage: vibroforce simulate [OPTION]...\n"
        "Simulate the platform pushing through the manipulator, event by event:\n"
        "Coulomb stick-slip, contact that opens and closes and never pulls. Starts at\n"
        "rest at theta = 0 with the tip --gap metres from the object. Prints the\n"
        "force over the last --tail-cycles cycles and the peak force of the whole run.\n",
    .flags = (const cli_flag[]){
        {"target", OPT_TARGET, "T", NULL,
         "wall (default), object (free, mass --object-mass) or none (free platform)"},
        {"gap", OPT_GAP, "G", "m", "clearance at t = 0, m (default 0: touching, undeformed)"},
        {"cycles", OPT_CYCLES, "N", NULL, "actuation cycles to simulate (default 2000)"},
        {"tail-cycles", OPT_TAIL, "N", NULL,
         "summary over the last N cycles (default 10, or --cycles if fewer)"},
        {"samples-per-cycle", OPT_SPC, "N", NULL, "uniform trace rows per cycle (default 64; 0: "
                                                  "events only)"},
        {"out", OPT_OUT, "FILE.csv", NULL,
         "write the trace (t_s, theta_rad, x_platform_m, ...); without it no trace is "
         "written; - for stdout (the summary then goes to stderr)"},
        {"trace-cycles", OPT_TRACE_CYCLES, "N", NULL, "write only the rows of the last N cycles"},
        {0}},
    .params = VF_PARAM_ALL,
    .params_file = 1,
    .json = 1,
};

typedef struct {
    vf_sim_options o;
    const char *out_path;
    long trace_cycles;
    int tail_given;
} sim_args;

static const char *target_name(vf_target t)
{
    return t == VF_TARGET_WALL ? "wall" : (t == VF_TARGET_OBJECT ? "object" : "none");
}

static int sim_flag(void *user, int code, const char *arg, double v)
{
    sim_args *a = user;
    long n;
    switch (code) {
    case OPT_TARGET:
        if (strcmp(arg, "wall") == 0)
            a->o.target = VF_TARGET_WALL;
        else if (strcmp(arg, "object") == 0)
            a->o.target = VF_TARGET_OBJECT;
        else if (strcmp(arg, "none") == 0)
            a->o.target = VF_TARGET_NONE;
        else {
            cli_error("--target: '%s' is not one of wall, object, none", arg);
            return -1;
        }
        return 0;
    case OPT_GAP:
        if (v < 0.0) {
            cli_error("--gap: must be >= 0 m, got %s", arg);
            return -1;
        }
        a->o.gap_m = v;
        return 0;
    case OPT_CYCLES:
        if (cli_flag_long("cycles", arg, 1, 100000000, &n) != 0)
            return -1;
        a->o.cycles = n;
        return 0;
    case OPT_TAIL:
        if (cli_flag_long("tail-cycles", arg, 1, 100000000, &n) != 0)
            return -1;
        a->o.tail_cycles = n;
        a->tail_given = 1;
        return 0;
    case OPT_SPC:
        if (cli_flag_long("samples-per-cycle", arg, 0, 1000000, &n) != 0)
            return -1;
        a->o.samples_per_cycle = (int)n;
        return 0;
    case OPT_OUT:
        a->out_path = arg;
        return 0;
    case OPT_TRACE_CYCLES:
        return cli_flag_long("trace-cycles", arg, 1, 100000000, &a->trace_cycles);
    default:
        return -1;
    }
}

typedef struct {
    FILE *f;
    long from_cycle;
    int err; /* errno of a failed write, -1 if unknown */
} trace_out;

static int write_row(void *user, const vf_sim_row *r)
{
    const trace_out *t = user;
    FILE *f = t->f;
    if (r->cycle < t->from_cycle)
        return 0;
    fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d,%d\n", r->t_s,
            r->theta_rad, r->x_platform_m, r->v_platform_m_s, r->x_object_m,
            r->v_object_m_s, r->deformation_m, r->force_n, r->platform_mode,
            r->object_mode, r->contact);
    if (!ferror(f))
        return 0;
    ((trace_out *)user)->err = errno ? errno : -1;
    return 1;
}

/* cmd_simulate's value for "the options are settled: run" */
enum { SIM_RUN = -1 };

/* parses and checks the flags and the model; SIM_RUN, or the exit code (0 after --help) */
static int simulate_options(int argc, char **argv, cli_params *cp, sim_args *a, int *json)
{
    cli_params_init(cp);
    vf_sim_options_default(&a->o);
    const int r = cli_parse(&simulate_cmd, argc, argv, cp, json, sim_flag, a);
    if (r != CLI_PARSE_OK)
        return r == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    vf_sim_options *o = &a->o;
    if (cli_params_finish(cp, VF_PARAM_ALL) != 0)
        return EXIT_BAD_INPUT;
    if (o->target == VF_TARGET_OBJECT && !(cp->p.object_mass_kg > 0.0)) {
        cli_param_error(cp, VF_PARAM_OBJECT_MASS, "must be > 0 kg for --target object");
        return EXIT_BAD_INPUT;
    }
    /* a short run is summarised whole unless a tail was asked for */
    if (!a->tail_given && o->tail_cycles > o->cycles)
        o->tail_cycles = o->cycles;
    if (o->tail_cycles > o->cycles) {
        cli_error("--tail-cycles: %ld is more than --cycles %ld", o->tail_cycles, o->cycles);
        return EXIT_BAD_INPUT;
    }
    return SIM_RUN;
}

/* opens the --out trace and writes its header (the run and the model); 0 or the exit code */
static int open_trace(cli_out *af, const char *out_path, const vf_params *p,
                      const vf_sim_options *o)
{
    const int orc = cli_out_open_trace(af, "simulate", out_path);
    if (orc != 0)
        return orc;
    fprintf(af->f,
            "# vibroforce %s simulate: target=%s gap_m=%.17g cycles=%ld samples_per_cycle=%d\n"
            "# M_kg=%.17g m_kg=%.17g r_m=%.17g mu_static_forward=%.17g "
            "mu_kinetic_forward=%.17g mu_static_backward=%.17g mu_kinetic_backward=%.17g "
            "g_m_s2=%.17g k_n_per_m=%.17g b_n_s_per_m=%.17g object_mass_kg=%.17g "
            "omega_rad_s=%.17g object_mu_static=%.17g object_mu_kinetic=%.17g\n"
            "# platform_mode, object_mode: -1 reverse slip, 0 stick, 1 forward slip; "
            "contact: 1 while the manipulator transmits force. Rows at every mode "
            "switch and at uniform samples.\n"
            CLI_SIM_TRACE_COLUMNS "\n",
            VF_VERSION,
            target_name(o->target),
            o->gap_m, o->cycles, o->samples_per_cycle, p->M_kg, p->m_kg, p->r_m,
            p->mu_static_forward, p->mu_kinetic_forward, p->mu_static_backward,
            p->mu_kinetic_backward, p->g_m_s2, p->k_n_per_m, p->b_n_s_per_m,
            p->object_mass_kg, p->omega_rad_s, p->object_mu_static, p->object_mu_kinetic);
    return 0;
}

/* drops the trace after a failed write or run, else commits it; 0 or the exit code */
static int close_trace(cli_out *af, const char *out_path, const trace_out *to, vf_status st)
{
    char err[PATH_MAX + 200];
    if (to->err) {
        cli_error_io("simulate: writing '%s' failed: %s", out_path,
                     to->err > 0 ? strerror(to->err) : "write error");
        cli_out_abort(af);
        return EXIT_RUNTIME;
    }
    if (st != VF_OK) {
        cli_out_abort(af);
    } else if (cli_out_commit(af, err, sizeof err) != 0) {
        cli_error_io("simulate: %s", err);
        return EXIT_RUNTIME;
    }
    return 0;
}

/* says why the run failed (with --json also as an object); its exit code */
static int report_failure(vf_status st, int json, const vf_params *p)
{
    cli_error("simulate: %s (%s)", vf_status_message(st), vf_status_str(st));
    if (json) { /* a script gets an object whatever the status */
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", vf_status_str(st));
        cli_json_str(&j, "message", vf_status_message(st));
        cli_json_model(&j, p);
        cli_json_end(&j);
    }
    return cli_exit_for(st);
}

/* prints the summary of a run as one JSON object */
static void print_summary_json(const vf_sim_summary *s, const vf_sim_options *o,
                               const vf_params *p, vf_status st)
{
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_str(&j, "status", vf_status_str(st));
    cli_json_num(&j, "force_mean_n", s->force_mean_n);
    cli_json_num(&j, "force_min_n", s->force_min_n);
    cli_json_num(&j, "force_max_n", s->force_max_n);
    cli_json_int(&j, "contact_losses", s->contact_losses);
    cli_json_int(&j, "cycles", s->cycles);
    cli_json_int(&j, "events", s->events);
    cli_json_int(&j, "tail_cycles", s->tail_cycles);
    cli_json_int(&j, "contacts_made", s->contacts_made);
    cli_json_num(&j, "impacts_per_s", s->impacts_per_s);
    cli_json_num(&j, "drift_per_cycle_m", s->drift_per_cycle_m);
    cli_json_num(&j, "speed_m_s", s->speed_m_s);
    /* contact_losses counts the force falling to 0; separations the
     * tip leaving the object (deformation below 0), see sim.h */
    cli_json_int(&j, "separations", s->separations);
    cli_json_int(&j, "tail_separations", s->tail_separations);
    /* ok is "simulated"; whether the push holds on is this */
    cli_json_bool(&j, "tail_attached", s->tail_attached);
    cli_json_num(&j, "force_peak_n", s->force_peak_n);
    cli_json_num(&j, "t_peak_s", s->t_peak_s);
    cli_json_num(&j, "t_end_s", s->t_end_s);
    cli_json_str(&j, "target", target_name(o->target));
    cli_json_num(&j, "gap_m", o->gap_m);
    cli_json_int(&j, "samples_per_cycle", o->samples_per_cycle);
    cli_json_model(&j, p);
    cli_json_end(&j);
}

/* prints the summary of a run for people */
static void print_summary_text(const vf_sim_summary *s, const vf_sim_options *o,
                               const vf_params *p)
{
    printf("simulated %ld cycles (%.6g s) at %g rad/s (%.6g rpm) against %s; summary of the "
           "last %ld cycles:\n",
           s->cycles, s->t_end_s, p->omega_rad_s, cli_rpm(p->omega_rad_s),
           o->target == VF_TARGET_WALL ? "a wall" : (o->target == VF_TARGET_OBJECT ? "a free object" : "nothing (free platform)"),
           s->tail_cycles);
    printf("  force mean       %.10g N\n", s->force_mean_n);
    printf("  force min / max  %.10g / %.10g N\n", s->force_min_n, s->force_max_n);
    if (o->target != VF_TARGET_NONE)
        printf("  contact          %s\n",
               s->tail_attached ? "held over the tail (force > 0 throughout)"
                                : "not held: the force falls to 0 in the tail (the contact "
                                  "opens or only grazes: not an attached push)");
    printf("  impacts          %.6g per second (%ld contacts made in the tail)\n",
           s->impacts_per_s, s->tail_contacts_made);
    printf("  platform drift   %.6g m per cycle = %.6g mm/s\n", s->drift_per_cycle_m,
           1e3 * s->speed_m_s);
    printf("  separations      %ld in the tail (the tip left the object)\n",
           s->tail_separations);
    printf("  peak force       %.10g N at t = %.6g s (whole run, transient included)\n",
           s->force_peak_n, s->t_peak_s);
    printf("whole run: %ld contact losses (the force fell to 0), %ld separations "
           "(the tip left the object), %ld contacts made, %ld mode switches\n",
           s->contact_losses, s->separations, s->contacts_made, s->events);
}

int cmd_simulate(int argc, char **argv)
{
    cli_params cp;
    sim_args a = {.trace_cycles = -1};
    int json = 0;
    const int orc = simulate_options(argc, argv, &cp, &a, &json);
    if (orc != SIM_RUN)
        return orc;
    const vf_sim_options o = a.o;
    const char *out_path = a.out_path;
    const long trace_cycles = a.trace_cycles;
    cli_out af;
    /* checked and opened before the run, so that a bad --out costs nothing */
    if (out_path) {
        const int trc = open_trace(&af, out_path, &cp.p, &o);
        if (trc != 0)
            return trc;
    }
    vf_sim_summary s;
    trace_out to = {out_path ? af.f : NULL, trace_cycles > 0 ? o.cycles - trace_cycles : 0, 0};
    const vf_status st = vf_simulate(&cp.p, &o, out_path ? write_row : NULL, &to, &s);
    if (out_path) {
        const int crc = close_trace(&af, out_path, &to, st);
        if (crc != 0)
            return crc;
    }
    if (st != VF_OK)
        return report_failure(st, json, &cp.p);
    if (json)
        print_summary_json(&s, &o, &cp.p, st);
    else
        print_summary_text(&s, &o, &cp.p);
    return 0;
}
