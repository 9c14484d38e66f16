/* cmd_planar.c - `vibroforce planar`: the planar platform of eqs 3-4
 * (planar.h; docs/model.md section 13) from rest until its motion is
 * periodic: drift and rotation per cycle, speed and turning rate, and with
 * --out the trace (pose, the three normal reactions, each contact's mode). */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "out_file.h"
#include "vibroforce/planar.h"

enum {
    OPT_WD = OPT_COMMAND_FIRST,
    OPT_WE,
    OPT_SENSE,
    OPT_PHASE,
    OPT_L,
    OPT_H0,
    OPT_MX,
    OPT_MY,
    OPT_INERTIA,
    OPT_MAXC,
    OPT_SPC,
    OPT_OUT,
    OPT_LEG
};

static const cli_command planar_cmd = {
    .name = "planar",
    .usage =
        "Usage: vibroforce planar --omega-d W1 --omega-e W2 [OPTION]...\n"
        "The triangular base on its three contact points A (front), B (left) and C\n"
        "(right), moving in the plane, driven by motors D (left) and E (right) at\n"
        "their own speeds: from rest until the motion repeats, the drift and rotation\n"
        "per cycle of motor E, the speed and the turning rate. Opposite senses walk\n"
        "along the body x axis, the same sense turns the base.\n",
    .flags = (const cli_flag[]){
        {"omega-d", OPT_WD, "W1", "rad/s", "speed of motor D (required)"},
        {"omega-e", OPT_WE, "W2", "rad/s", "speed of motor E (required)"},
        {"sense", OPT_SENSE, "S", NULL, "same or opposite (default opposite)"},
        {"phase", OPT_PHASE, "P", "", "angle of motor D at t = 0, rad, in [0, 2 pi) (default 0)"},
        {"l", OPT_L, "L", "m", "side of the triangular base (default 0.05 m, Table I)"},
        {"h0", OPT_H0, "H", "m", "height of the motor axes (default 0.004 m, Table I)"},
        {"motor-x", OPT_MX, "X", "m", "motors at (X, +-Y) in the body frame (default 0 m)"},
        {"motor-y", OPT_MY, "Y", "m", "(default l / 4)"},
        {"inertia", OPT_INERTIA, "I", "", "about the vertical axis, kg m^2 (default M l^2 / 12)"},
        {"max-cycles", OPT_MAXC, "N", NULL,
         "motor-E cycles allowed to become periodic (default 2000)"},
        {"samples-per-cycle", OPT_SPC, "N", NULL,
         "uniform trace rows per motor-E cycle (default 32)"},
        {"out", OPT_OUT, "FILE.csv", NULL,
         "write the trace; - for stdout (the summary then goes to stderr)"},
        {"leg", OPT_LEG, "W1:W2:S:N", NULL,
         "a manoeuvre instead: motor D at W1, E at W2 rad/s (or rpm), senses S (same or "
         "opposite) for N cycles of motor E; repeat the flag for each leg (up to 64). "
         "The motors' angles carry over; prints the final pose (not with --omega-d, "
         "--omega-e or --sense)"},
        {0}},
    .params = VF_PARAM_PLATFORM,
    .params_file = 1,
    .json = 1,
};

#define MAX_LEGS 64

typedef struct {
    FILE *f;
    int err;
} trace_out;

static int write_row(void *user, const vf_planar_row *r)
{
    trace_out *t = user;
    fprintf(t->f, "%.17g,%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d,%d,%d,%s\n",
            r->t_s, r->cycle, r->theta_d_rad, r->theta_e_rad, r->x_m, r->y_m, r->yaw_rad,
            r->vx_m_s, r->vy_m_s, r->yaw_rate_rad_s, r->normal_n[0], r->normal_n[1],
            r->normal_n[2], r->contact_slipping[0], r->contact_slipping[1],
            r->contact_slipping[2], r->pivot, vf_planar_event_str(r->event));
    if (!ferror(t->f))
        return 0;
    t->err = errno ? errno : -1;
    return 1;
}

/* the status's message; work_limit's and not_converged's own speak of
 * the 1-D model's closed forms and equations */
static const char *planar_message(vf_status st)
{
    if (st == VF_ERR_BUDGET)
        return "a cycle of motor E needed more than its step budget (200000 integration "
               "steps and searches: a contact point coming to rest again and again)";
    if (st == VF_ERR_NOT_CONVERGED)
        return "the integration of a slip (CVODE) or the search for a switch failed before "
               "the motion became periodic";
    return vf_status_message(st);
}

/* W1:W2:SENSE:CYCLES */
static int parse_leg(const char *arg, int k, vf_planar_leg *leg)
{
    char buf[256], *save = NULL;
    if (strlen(arg) >= sizeof buf) {
        cli_error("planar: --leg: '%.40s...' is too long", arg);
        return -1;
    }
    strcpy(buf, arg);
    char *f[4];
    int n = 0;
    for (char *t = strtok_r(buf, ":", &save); t && n < 5; t = strtok_r(NULL, ":", &save))
        f[n < 4 ? n : 3] = t, n++;
    long cycles;
    if (n != 4) {
        cli_error("planar: --leg: '%s' is not W1:W2:SENSE:CYCLES", arg);
        return -1;
    }
    if (cli_flag_quantity("leg", f[0], "rad/s", &leg->omega_d_rad_s) != 0 ||
        cli_flag_quantity("leg", f[1], "rad/s", &leg->omega_e_rad_s) != 0)
        return -1;
    if (vf_sense_parse(f[2], &leg->sense) != 0) {
        cli_error("planar: --leg: sense '%s' is not one of same, opposite", f[2]);
        return -1;
    }
    char why[200];
    if (cli_parse_long(f[3], 1, 10000000, &cycles, why, sizeof why) != 0) {
        cli_error("planar: --leg %d: CYCLES '%s': %s (a whole number of cycles of motor E, "
                  "1 to 10000000)",
                  k, f[3], why);
        return -1;
    }
    leg->cycles = cycles;
    return 0;
}

typedef struct {
    vf_planar pl;
    vf_planar_options o;
    const char *out_path;
    int have_d, have_e, have_my, have_sense, nlegs;
    vf_planar_leg legs[MAX_LEGS];
} planar_args;

static int planar_flag(void *user, int code, const char *arg, double v)
{
    planar_args *a = user;
    long n;
    switch (code) {
    case OPT_WD: a->pl.omega_d_rad_s = v; a->have_d = 1; return 0;
    case OPT_WE: a->pl.omega_e_rad_s = v; a->have_e = 1; return 0;
    case OPT_SENSE:
        if (vf_sense_parse(arg, &a->pl.sense) != 0) {
            cli_error("planar: --sense: '%s' is not one of same, opposite", arg);
            return -1;
        }
        a->have_sense = 1;
        return 0;
    case OPT_PHASE: a->pl.phase_rad = v; return 0;
    case OPT_L: a->pl.l_m = v; return 0;
    case OPT_H0: a->pl.h0_m = v; return 0;
    case OPT_MX: a->pl.motor_x_m = v; return 0;
    case OPT_MY: a->pl.motor_y_m = v; a->have_my = 1; return 0;
    case OPT_INERTIA: a->pl.inertia_kg_m2 = v; return 0;
    case OPT_MAXC:
        if (cli_flag_long("max-cycles", arg, 1, 10000000, &n) != 0)
            return -1;
        a->o.max_cycles = n;
        return 0;
    case OPT_SPC:
        if (cli_flag_long("samples-per-cycle", arg, 0, 100000, &n) != 0)
            return -1;
        a->o.samples_per_cycle = (int)n;
        return 0;
    case OPT_OUT: a->out_path = arg; return 0;
    case OPT_LEG:
        if (a->nlegs == MAX_LEGS) {
            cli_error("planar: --leg: at most %d legs", MAX_LEGS);
            return -1;
        }
        if (parse_leg(arg, a->nlegs + 1, &a->legs[a->nlegs]) != 0)
            return -1;
        a->nlegs++;
        return 0;
    default:
        return -1;
    }
}

/* What a run produced: the status, the trace's sink and the one result
 * its mode fills (R for a single run, end for a manoeuvre). */
typedef struct {
    vf_status st;
    trace_out to;
    vf_planar_result R;
    vf_planar_row end;
} planar_outcome;

/* Reports a platform that does not validate, naming its flag (or the first leg). */
static void planar_invalid(cli_params *cp, const vf_error *e, int nlegs)
{
    /* lift-off included: a speed no contact point can carry is bad input */
    const int f = e->id;
    if (e->kind == VF_INPUT_PARAM)
        cli_param_error(cp, (vf_param_field)e->id, e->message);
    else if (nlegs > 0 && (f == VF_PLANAR_OMEGA_D || f == VF_PLANAR_OMEGA_E ||
                           f == VF_PLANAR_SENSE))
        cli_error("planar: --leg 1: %s", e->message); /* its speeds came from the first leg */
    else
        cli_error("planar: --%s: %s", e->name, e->message);
}

/* Checks the flags together, completes and validates the platform: 0 or EXIT_BAD_INPUT. */
static int planar_check(cli_params *cp, planar_args *a)
{
    vf_planar *pl = &a->pl;
    int have_d = a->have_d, have_e = a->have_e;
    const int nlegs = a->nlegs;
    if (nlegs > 0 && (have_d || have_e || a->have_sense)) {
        cli_error("planar: --%s and --leg: a manoeuvre's legs give the speeds and senses",
                  have_d ? "omega-d" : have_e ? "omega-e" : "sense");
        return EXIT_BAD_INPUT;
    }
    if (nlegs > 0) {
        /* the first leg's speeds and sense for the checks of the geometry */
        pl->omega_d_rad_s = a->legs[0].omega_d_rad_s;
        pl->omega_e_rad_s = a->legs[0].omega_e_rad_s;
        pl->sense = a->legs[0].sense;
        have_d = have_e = 1;
    }
    if (!have_d || !have_e) {
        cli_error("planar: --%s is required", have_d ? "omega-e" : "omega-d");
        return EXIT_BAD_INPUT;
    }
    if (!a->have_my)
        pl->motor_y_m = pl->l_m / 4.0;
    if (cli_params_finish(cp, VF_PARAM_PLATFORM) != 0)
        return EXIT_BAD_INPUT;
    vf_error e;
    if (vf_planar_validate(&cp->p, pl, &e) != VF_OK) {
        planar_invalid(cp, &e, nlegs);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

/* Writes the trace's header: the inputs, the model and the column line. */
static void planar_trace_header(FILE *f, const vf_params *p, const vf_planar *pl)
{
    fprintf(f,
            "# vibroforce %s planar: omega_d_rad_s=%.17g omega_e_rad_s=%.17g sense=%s "
            "phase_rad=%.17g l_m=%.17g h0_m=%.17g motor_x_m=%.17g motor_y_m=%.17g "
            "inertia_kg_m2=%.17g\n"
            "# M_kg=%.17g m_kg=%.17g r_m=%.17g mu_static_forward=%.17g "
            "mu_kinetic_forward=%.17g mu_static_backward=%.17g mu_kinetic_backward=%.17g "
            "g_m_s2=%.17g\n"
            "# pose of the body frame (centre of mass) in the world frame (the body frame "
            "at t = 0); velocities in body axes; normal reactions of A (front), B (left), "
            "C (right); mode_*: 0 at rest, 1 sliding; pivot: the contact the body turns "
            "about (0 A, 1 B, 2 C), -1 none. Rows at every event and at uniform samples.\n"
            "t_s,cycle,theta_d_rad,theta_e_rad,x_m,y_m,yaw_rad,vx_m_s,vy_m_s,"
            "yaw_rate_rad_s,normal_a_n,normal_b_n,normal_c_n,mode_a,mode_b,"
            "mode_c,pivot,event\n",
            VF_VERSION, pl->omega_d_rad_s, pl->omega_e_rad_s, vf_sense_str(pl->sense),
            pl->phase_rad, pl->l_m, pl->h0_m, pl->motor_x_m, pl->motor_y_m,
            vf_planar_inertia_kg_m2(p, pl), p->M_kg, p->m_kg, p->r_m,
            p->mu_static_forward, p->mu_kinetic_forward, p->mu_static_backward,
            p->mu_kinetic_backward, p->g_m_s2);
}

/* Validates every leg as a whole: -1 if all pass, else the first failing leg's index (e set). */
static int planar_bad_leg(const vf_params *p, const planar_args *a, vf_error *e)
{
    /* lift-off with every phase relation */
    for (int k = 0; k < a->nlegs; ++k) {
        vf_planar q = a->pl;
        q.omega_d_rad_s = a->legs[k].omega_d_rad_s;
        q.omega_e_rad_s = a->legs[k].omega_e_rad_s;
        q.sense = a->legs[k].sense;
        if (k > 0 && q.omega_d_rad_s == q.omega_e_rad_s)
            q.omega_d_rad_s = nextafter(q.omega_d_rad_s, INFINITY);
        if (vf_planar_validate(p, &q, e) != VF_OK)
            return k;
    }
    return -1;
}

/* Runs the manoeuvre or the single run, tracing to af: 0, or EXIT_BAD_INPUT for a bad leg. */
static int planar_run(const cli_params *cp, const planar_args *a, cli_out *af, planar_outcome *out)
{
    const int trace = a->out_path != NULL;
    out->to = (trace_out){trace ? af->f : NULL, 0};
    if (a->nlegs > 0) {
        vf_error e;
        const int k = planar_bad_leg(&cp->p, a, &e);
        if (k >= 0) {
            if (trace)
                cli_out_abort(af);
            cli_error("planar: --leg %d: %s", k + 1, e.message);
            return EXIT_BAD_INPUT;
        }
        out->st = vf_planar_manoeuvre(&cp->p, &a->pl, a->legs, a->nlegs, &a->o,
                                      trace ? write_row : NULL, &out->to, &out->end);
    } else {
        out->st = vf_planar_compute(&cp->p, &a->pl, &a->o, trace ? write_row : NULL, &out->to,
                                    &out->R);
    }
    return 0;
}

/* Ends the trace: aborted after a failed write or run, else committed. 0 or EXIT_RUNTIME. */
static int planar_finish_trace(const char *out_path, cli_out *af, const planar_outcome *out)
{
    char err[PATH_MAX + 200];
    if (out->to.err) {
        cli_error_io("planar: writing '%s' failed: %s", out_path,
                     out->to.err > 0 ? strerror(out->to.err) : "write error");
        cli_out_abort(af);
        return EXIT_RUNTIME;
    }
    if (out->st != VF_OK) {
        cli_out_abort(af);
    } else if (cli_out_commit(af, err, sizeof err) != 0) {
        cli_error_io("planar: %s", err);
        return EXIT_RUNTIME;
    }
    return 0;
}

/* The cycles of motor E of every leg together. */
static long manoeuvre_cycles(const planar_args *a)
{
    long total = 0;
    for (int k = 0; k < a->nlegs; ++k)
        total += a->legs[k].cycles;
    return total;
}

/* Prints the manoeuvre's final pose (or why it stopped) as one JSON object. */
static void planar_json_manoeuvre(const cli_params *cp, const planar_args *a,
                                  const planar_outcome *out)
{
    const vf_status st = out->st;
    const vf_planar_row *end = &out->end;
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_str(&j, "status", vf_status_str(st));
    cli_json_int(&j, "legs", a->nlegs);
    cli_json_int(&j, "cycles", manoeuvre_cycles(a));
    cli_json_num(&j, "x_m", st == VF_OK ? end->x_m : NAN);
    cli_json_num(&j, "y_m", st == VF_OK ? end->y_m : NAN);
    cli_json_num(&j, "yaw_rad", st == VF_OK ? end->yaw_rad : NAN);
    cli_json_num(&j, "t_s", st == VF_OK ? end->t_s : NAN);
    if (st != VF_OK)
        cli_json_str(&j, "message", planar_message(st));
    cli_json_model_fields(&j, &cp->p, VF_PARAM_PLATFORM);
    cli_json_end(&j);
}

/* Prints the manoeuvre's final pose (or why it stopped) as text. */
static void planar_print_manoeuvre(const planar_args *a, const planar_outcome *out)
{
    const int nlegs = a->nlegs;
    const vf_planar_row *end = &out->end;
    if (out->st == VF_OK)
        printf("manoeuvre of %d leg%s, %ld cycles of motor E (%.6g s): final pose x %.6g m, "
               "y %.6g m, yaw %.6g rad (%.4g deg)\n",
               nlegs, nlegs == 1 ? "" : "s", manoeuvre_cycles(a), end->t_s, end->x_m, end->y_m,
               end->yaw_rad, end->yaw_rad * 180.0 / CLI_PI);
    else
        printf("the manoeuvre stopped: %s (%s)\n", planar_message(out->st),
               vf_status_str(out->st));
}

/* Prints the periodic motion's drift, rotation, speed and reactions as one JSON object. */
static void planar_json_result(const cli_params *cp, const vf_planar *pl,
                               const planar_outcome *out)
{
    const vf_planar_result *R = &out->R;
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_str(&j, "status", vf_status_str(out->st));
    cli_json_num(&j, "drift_x_per_cycle_m", R->drift_x_per_cycle_m);
    cli_json_num(&j, "drift_y_per_cycle_m", R->drift_y_per_cycle_m);
    cli_json_num(&j, "rotation_per_cycle_rad", R->rotation_per_cycle_rad);
    cli_json_num(&j, "speed_mm_s", R->speed_mm_s);
    cli_json_num(&j, "turn_rate_deg_s", R->turn_rate_deg_s);
    cli_json_int(&j, "period_cycles", R->period_cycles);
    cli_json_int(&j, "cycles_to_settle", R->cycles_to_settle);
    cli_json_int(&j, "slips_per_period", R->slips_per_period);
    cli_json_num(&j, "omega_d_rad_s", pl->omega_d_rad_s);
    cli_json_num(&j, "omega_e_rad_s", pl->omega_e_rad_s);
    cli_json_str(&j, "sense", vf_sense_str(pl->sense));
    cli_json_num(&j, "phase_rad", pl->phase_rad);
    cli_json_num(&j, "l_m", pl->l_m);
    cli_json_num(&j, "h0_m", pl->h0_m);
    static const char *const nmin[3] = {"normal_a_min_n", "normal_b_min_n", "normal_c_min_n"};
    for (int i = 0; i < 3; ++i)
        cli_json_num(&j, nmin[i], R->normal_min_n[i]);
    if (out->st != VF_OK)
        cli_json_str(&j, "message", planar_message(out->st));
    cli_json_model_fields(&j, &cp->p, VF_PARAM_PLATFORM);
    cli_json_end(&j);
}

/* Prints the periodic motion's drift, rotation, speed and reactions (or why none) as text. */
static void planar_print_result(const vf_planar *pl, const planar_outcome *out)
{
    const vf_planar_result *R = &out->R;
    if (out->st != VF_OK) {
        printf("no periodic motion of the planar platform: %s (%s)\n", planar_message(out->st),
               vf_status_str(out->st));
        return;
    }
    printf("planar platform, motor D %g rad/s, motor E %g rad/s, %s senses, phase %g rad:\n"
           "periodic after %ld cycles of motor E (period %ld cycle%s, %ld slip%s in it)\n",
           pl->omega_d_rad_s, pl->omega_e_rad_s, vf_sense_str(pl->sense), pl->phase_rad,
           R->cycles_to_settle, R->period_cycles, R->period_cycles == 1 ? "" : "s",
           R->slips_per_period, R->slips_per_period == 1 ? "" : "s");
    printf("  drift            %.10g m along x, %.10g m along y per cycle (body frame)\n",
           R->drift_x_per_cycle_m, R->drift_y_per_cycle_m);
    printf("  rotation         %.10g rad per cycle\n", R->rotation_per_cycle_rad);
    printf("  speed            %.6g mm/s\n", R->speed_mm_s);
    printf("  turning rate     %.6g deg/s\n", R->turn_rate_deg_s);
    printf("  normal reactions A %.4g..%.4g N, B %.4g..%.4g N, C %.4g..%.4g N\n",
           R->normal_min_n[0], R->normal_max_n[0], R->normal_min_n[1], R->normal_max_n[1],
           R->normal_min_n[2], R->normal_max_n[2]);
}

int cmd_planar(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    static planar_args A;
    memset(&A, 0, sizeof A);
    vf_planar_default(&A.pl);
    vf_planar_options_default(&A.o);
    int json = 0;
    const int pr = cli_parse(&planar_cmd, argc, argv, &cp, &json, planar_flag, &A);
    if (pr != CLI_PARSE_OK)
        return pr == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    int rc = planar_check(&cp, &A);
    if (rc != 0)
        return rc;
    cli_out af;
    if (A.out_path) {
        rc = cli_out_open_trace(&af, "planar", A.out_path);
        if (rc != 0)
            return rc;
        planar_trace_header(af.f, &cp.p, &A.pl);
    }
    planar_outcome out;
    rc = planar_run(&cp, &A, &af, &out);
    if (rc == 0 && A.out_path)
        rc = planar_finish_trace(A.out_path, &af, &out);
    if (rc != 0)
        return rc;
    if (A.nlegs > 0 && json)
        planar_json_manoeuvre(&cp, &A, &out);
    else if (A.nlegs > 0)
        planar_print_manoeuvre(&A, &out);
    else if (json)
        planar_json_result(&cp, &A.pl, &out);
    else
        planar_print_result(&A.pl, &out);
    return cli_exit_for(out.st);
}
