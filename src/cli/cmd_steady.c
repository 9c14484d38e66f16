/* cmd_steady.c - `vibroforce steady`, `vibroforce kc` and `vibroforce
 * omega`: the certified steady state (eqs 22-30), the critical stiffness
 * (Fig. 11), its curve k_c(omega) or k_c(b) (kc_curve.h) and the speed for
 * a target mean force (eq 31). */
#include <math.h>
#include <stdio.h>
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "out_file.h"
#include "steady_out.h"
#include "vibroforce/inverse.h"
#include "vibroforce/kc_curve.h"
#include "vibroforce/phase.h"

static const cli_command steady_cmd = {
    .name = "steady",
    .usage =
        "Usage: vibroforce steady --k K --b B --omega W [OPTION]...\n"
        "Solve the steady-state conditions (22)-(27) against a wall with Ceres and\n"
        "certify the solution: the platform sticks at x1, slips forward from theta1 to\n"
        "theta2 (x2), back to theta3 (x3 = x1) and sticks until theta1 + 2 pi, with\n"
        "the manipulator in contact throughout; where that cycle does not certify,\n"
        "the cycle the simulator settles into, of any shape. Prints the mean force\n"
        "over the whole period (and eq 30's), its min, max and ripple. The status is\n"
        "\"ok\" only for a certified cycle; otherwise it names the failed check\n"
        "(vibroforce statuses). Angles are absolute motor angles.\n",
    .params = VF_PARAM_ALL,
    .required = VF_PARAM_BIT(VF_PARAM_k) | VF_PARAM_BIT(VF_PARAM_b) | VF_PARAM_BIT(VF_PARAM_OMEGA),
    .params_file = 1,
    .json = 1,
};

enum { OPT_FORCE = OPT_COMMAND_FIRST, OPT_OMEGA_RANGE, OPT_B_RANGE, OPT_OUT, OPT_MAX_RIPPLE };

static const cli_command kc_cmd = {
    .name = "kc",
    .usage =
        "Usage: vibroforce kc --omega W --b B [OPTION]...\n"
        "       vibroforce kc --force F --b B [--max-ripple R] [OPTION]...\n"
        "       vibroforce kc --omega-range LO:HI --b B [--out FILE.csv] [OPTION]...\n"
        "       vibroforce kc --b-range LO:HI --omega W [--out FILE.csv] [OPTION]...\n"
        "Critical stiffness k_c: the largest k with a certified steady push at this\n"
        "speed and damping (the minimum contact force falls to 0 there). The\n"
        "permissible range is 0 < k < k_c. Below the locomotion onset there is none.\n"
        "With --force F: the permissible stiffness range for a target mean force,\n"
        "the k for which a speed gives F with the manipulator attached (k < k_c at\n"
        "that speed), each with its speed; --max-ripple R limits it to ripple <= R.\n"
        "With a range, traces the curve k_c(omega) or k_c(b) by pseudo-arclength\n"
        "continuation with step-size control and writes it as CSV (to stdout without\n"
        "--out): one row per point, with the step it took and the events where the\n"
        "curve starts, ends or changes: onset (k_c falls to 0 there; a LO below it\n"
        "starts the curve there), start, end, liftoff, k_c_zero (k_c falls to 0\n"
        "before HI), shape_change (the cycle at k_c changed shape), fold, jump,\n"
        "k_c_inf, stopped (could not go on).\n",
    .flags = (const cli_flag[]){
        {"force", OPT_FORCE, "F", "N", "target mean force: the permissible k for it"},
        {"max-ripple", OPT_MAX_RIPPLE, "R", "",
         "with --force: also ripple (F_max - F_min) / F_mean <= R"},
        {"omega-range", OPT_OMEGA_RANGE, "LO:HI", NULL,
         "rad/s (or rpm), LO < HI < lift-off; HI may be `liftoff` (just below it), LO "
         "may be `onset`"},
        {"b-range", OPT_B_RANGE, "LO:HI", NULL, "N s/m, 0 <= LO < HI (log-spaced steps if LO > 0)"},
        {"out", OPT_OUT, "FILE.csv", NULL, "the curve; it appears only when complete"},
        {0}},
    .params = VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_k),
    .notes = (const cli_param_note[]){
        {VF_PARAM_OMEGA, "required, except with --omega-range or --force"},
        {VF_PARAM_b, "required, except with --b-range"},
        {VF_PARAM_NONE, NULL}},
    .params_file = 1,
    .json = 1,
};

static const cli_command omega_cmd = {
    .name = "omega",
    .usage =
        "Usage: vibroforce omega --force F --k K --b B [OPTION]...\n"
        "The lowest motor speed whose certified steady state has mean force F:\n"
        "eq 31 added to (22)-(27), solved by Ceres with omega as the seventh unknown,\n"
        "started from a certified scan of speeds between the onset and lift-off.\n",
    .flags = (const cli_flag[]){
        {"force", OPT_FORCE, "F", "N", "target mean force (> 0; required)"}, {0}},
    .params = VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_OMEGA),
    .required = VF_PARAM_BIT(VF_PARAM_k) | VF_PARAM_BIT(VF_PARAM_b),
    .params_file = 1,
    .json = 1,
};

static int positive_force(const char *arg, double v, double *force)
{
    if (!(v > 0.0)) {
        cli_error("--force: must be > 0 N, got %s", arg);
        return -1;
    }
    *force = v;
    return 0;
}

static int omega_flag(void *user, int code, const char *arg, double v)
{
    return code == OPT_FORCE ? positive_force(arg, v, user) : -1;
}

int cmd_steady(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    int json = 0;
    const int r = cli_parse(&steady_cmd, argc, argv, &cp, &json, NULL, NULL);
    if (r != CLI_PARSE_OK)
        return r == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    if (cli_params_finish(&cp, VF_PARAM_ALL) != 0 ||
        cli_params_require(&cp, steady_cmd.required) != 0 ||
        cli_require_friction(&cp) != 0)
        return EXIT_BAD_INPUT;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    if (!ws) {
        cli_error("steady: out of memory");
        return EXIT_RUNTIME;
    }
    vf_steady_options o;
    vf_steady_options_default(&o);
    vf_steady s;
    const vf_status st = vf_steady_solve(ws, &cp.p, &o, &s);
    const double onset = vf_steady_onset_rad_s(ws, &cp.p);
    vf_steady_workspace_free(ws);
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_steady(&j, &s);
        cli_json_num(&j, "k_n_per_m", cp.p.k_n_per_m);
        cli_json_num(&j, "b_n_s_per_m", cp.p.b_n_s_per_m);
        cli_json_num(&j, "omega_rad_s", cp.p.omega_rad_s);
        cli_json_str(&j, "damping", vf_damping_str(vf_damping_of(&cp.p)));
        cli_json_num(&j, "omega_onset_rad_s", onset);
        cli_json_cycle(&j, &s);
        if (st == VF_ERR_STATIC_PUSH)
            cli_json_num(&j, "force_static_limit_n", vf_static_push_force_n(&cp.p));
        cli_json_model(&j, &cp.p);
        cli_json_end(&j);
    } else {
        printf("steady state against a wall: k = %g N/m, b = %g N s/m, omega = %g rad/s = %.6g "
               "rpm (%s)\n",
               cp.p.k_n_per_m, cp.p.b_n_s_per_m, cp.p.omega_rad_s, cli_rpm(cp.p.omega_rad_s),
               vf_damping_str(vf_damping_of(&cp.p)));
        cli_print_steady(stdout, &s, 2);
        if (st == VF_ERR_BELOW_ONSET)
            printf("  net locomotion starts at %.10g rad/s (vibroforce onset)\n", onset);
        if (st == VF_ERR_STATIC_PUSH)
            printf("  the push ends static, with a force of at least %.9g N (approached from\n"
                   "  below by ever smaller forward slips where kinetic = static friction)\n",
                   vf_static_push_force_n(&cp.p));
    }
    return cli_exit_for(st);
}

/* ---- vibroforce kc --omega-range / --b-range: the curve ----------------- */

typedef struct {
    const char *text;    /* as given, for messages */
    const char *flag;    /* "omega-range" or "b-range" */
    double lo, hi;
    int lo_onset, hi_liftoff; /* the keywords */
} kc_range;

static int parse_range(const char *flag, const char *text, kc_range *r)
{
    r->text = text;
    r->flag = flag;
    r->lo_onset = r->hi_liftoff = 0;
    const char *colon = strchr(text, ':');
    char lo_s[64], why[400];
    if (!colon || (size_t)(colon - text) >= sizeof lo_s || strchr(colon + 1, ':')) {
        cli_error("--%s: '%s' is not LO:HI", flag, text);
        return -1;
    }
    memcpy(lo_s, text, (size_t)(colon - text));
    lo_s[colon - text] = 0;
    const char *hi_s = colon + 1;
    const int is_omega = strcmp(flag, "omega-range") == 0;
    if (is_omega && strcmp(lo_s, "onset") == 0) {
        r->lo_onset = 1;
        r->lo = NAN;
    } else if (cli_parse_quantity(lo_s, is_omega ? "rad/s" : "N s/m", &r->lo, why,
                                  sizeof why) != 0) {
        cli_error("--%s: LO: %s", flag, why);
        return -1;
    }
    if (is_omega && strcmp(hi_s, "liftoff") == 0) {
        r->hi_liftoff = 1;
        r->hi = NAN;
    } else if (cli_parse_quantity(hi_s, is_omega ? "rad/s" : "N s/m", &r->hi, why,
                                  sizeof why) != 0) {
        cli_error("--%s: HI: %s", flag, why);
        return -1;
    }
    if (!r->lo_onset && !r->hi_liftoff && !(r->lo < r->hi)) {
        cli_error("--%s: LO must be < HI, got %s", flag, text);
        return -1;
    }
    if (!r->lo_onset && (is_omega ? !(r->lo > 0.0) : !(r->lo >= 0.0))) {
        cli_error("--%s: LO must be %s, got %s", flag, is_omega ? "> 0 rad/s" : ">= 0 N s/m",
                  lo_s);
        return -1;
    }
    return 0;
}

typedef struct {
    FILE *f;
    int hi_liftoff, along_omega;
    long n;
    vf_kc_point first, last;
    long nfold;
    double fold_x[4], fold_k[4]; /* the first folds, for the summary */
    char header[2048];           /* written before the first point: a curve
                                    with no point writes nothing */
} curve_out;

static const char *event_name(const curve_out *co, vf_kc_event e)
{
    return e == VF_KC_EV_END && co->hi_liftoff ? "liftoff" : vf_kc_event_str(e);
}

static int curve_row(void *user, const vf_kc_point *pt)
{
    curve_out *co = user;
    if (co->n == 0) {
        co->first = *pt;
        fputs(co->header, co->f);
    }
    co->last = *pt;
    co->n++;
    if (pt->event == VF_KC_EV_FOLD && co->nfold < 4) {
        co->fold_x[co->nfold] = co->along_omega ? pt->omega_rad_s : pt->b_n_s_per_m;
        co->fold_k[co->nfold++] = pt->k_c_n_per_m;
    }
    char k[32];
    if (isinf(pt->k_c_n_per_m))
        snprintf(k, sizeof k, "inf");
    else
        snprintf(k, sizeof k, "%.17g", pt->k_c_n_per_m);
    fprintf(co->f, "%.17g,%.17g,%s,%s,%s,%.6g,%d,%s,%.17g,%.17g,%.17g\n", pt->omega_rad_s,
            pt->b_n_s_per_m, k, event_name(co, pt->event), vf_status_str(pt->status),
            pt->step, pt->solves, pt->at_kc.cycle_shape, pt->at_kc.x1_m, pt->at_kc.force_mean_n,
            pt->at_kc.force_min_n);
    return ferror(co->f) ? 1 : 0;
}

/* Resolves the range's keywords to the curve's ends and checks them: 0 or EXIT_BAD_INPUT. */
static int kc_curve_ends(const kc_range *r, int along_omega, double onset, double lift,
                         double *lo_out, double *hi_out)
{
    double lo = r->lo, hi = r->hi;
    if (r->lo_onset)
        lo = onset;
    if (r->hi_liftoff)
        hi = lift * (1.0 - 1e-9);
    *lo_out = lo;
    *hi_out = hi;
    if (along_omega && !(lo < hi)) {
        cli_error("--omega-range: LO must be < HI, got %s (%.10g:%.10g rad/s)", r->text, lo, hi);
        return EXIT_BAD_INPUT;
    }
    if (along_omega && !(hi < lift)) {
        cli_error("--omega-range: HI %.10g rad/s is at or above lift-off (omega_liftoff = %.10g "
                  "rad/s): the platform would hop; use HI = liftoff to trace to just below it",
                  hi, lift);
        return EXIT_BAD_INPUT;
    }
    if (along_omega && !(hi > onset)) {
        cli_error("--omega-range: HI %.10g rad/s is at or below the locomotion onset (%.10g "
                  "rad/s): there is no k_c to trace",
                  hi, onset);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

/* Opens --out before the trace, so that a bad one costs nothing: 0 or the exit code. */
static int kc_curve_open(cli_out *af, const char *out_path)
{
    char err[PATH_MAX + 200];
    const int orc = cli_out_open(af, out_path, err, sizeof err);
    if (orc == EXIT_RUNTIME)
        cli_error_io("kc: --out: %s", err);
    else if (orc != 0)
        cli_error("kc: --out: %s", err);
    return orc;
}

/* Fills the CSV header the curve writes before its first point. */
static void kc_curve_header(curve_out *co, const vf_params *p, double lo, double hi,
                            double onset, double lift)
{
    const int along_omega = co->along_omega;
    snprintf(co->header, sizeof co->header,
            "# vibroforce %s kc: k_c(%s) at %s = %.17g, traced by pseudo-arclength "
            "continuation from %.17g to %.17g%s\n"
            "# omega_onset_rad_s=%.17g omega_liftoff_rad_s=%.17g M_kg=%.17g m_kg=%.17g r_m=%.17g "
            "mu_static_forward=%.17g mu_kinetic_forward=%.17g mu_static_backward=%.17g "
            "mu_kinetic_backward=%.17g g_m_s2=%.17g\n"
            "# event: onset (k_c falls to 0 just below: no k stays attached there), start, end, "
            "liftoff (just below lift-off), k_c_zero (k_c falls to 0 just above), shape_change, "
            "fold (the boundary turns back: k_c jumps), jump (the first point past a fold), "
            "k_c_inf (no finite k_c: attached up to 1e9 N/m), stopped; status: ok, or why the point before was left undecided or the curve "
            "stopped; step: the normalised arclength step that reached the point\n"
            "omega_rad_s,b_n_s_per_m,k_c_n_per_m,event,status,step,solves,cycle_shape_at_k_c,"
            "x1_at_k_c_m,force_mean_at_k_c_n,force_min_at_k_c_n\n",
            VF_VERSION, along_omega ? "omega" : "b", along_omega ? "b" : "omega",
            along_omega ? p->b_n_s_per_m : p->omega_rad_s, lo, hi,
            along_omega ? " rad/s" : " N s/m", onset, lift, p->M_kg, p->m_kg, p->r_m,
            p->mu_static_forward, p->mu_kinetic_forward, p->mu_static_backward,
            p->mu_kinetic_backward, p->g_m_s2);
}

/* Ends the curve's output (aborted on failure, else kept): -1 to go on, else the exit code. */
static int kc_curve_finish(cli_out *af, const curve_out *co, vf_status st, const kc_range *r,
                           const char *out_arg)
{
    const int to_file = af->f != NULL;
    char err[PATH_MAX + 200];
    if (st == VF_ERR_INVALID_INPUT || st == VF_ERR_LIFTOFF) {
        cli_out_abort(af);
        cli_error("--%s: %s (%s)", r->flag, vf_status_message(st), vf_status_str(st));
        return EXIT_BAD_INPUT;
    }
    if (st == VF_ERR_INTERRUPTED) {
        /* only curve_row stops the trace: a write failed */
        const int e = errno;
        cli_error_io("kc: writing the curve to '%s' failed: %s", out_arg ? out_arg : "stdout",
                     e ? strerror(e) : "write error");
        cli_out_abort(af);
        return EXIT_RUNTIME;
    }
    if (co->n == 0) {
        /* no curve at all: no file */
        cli_out_abort(af);
        cli_error("kc: no k_c curve over %s: %s (%s)", r->text, vf_status_message(st),
                  vf_status_str(st));
        return cli_exit_for(st);
    }
    if (to_file && cli_out_commit(af, err, sizeof err) != 0) {
        cli_error_io("kc: %s", err);
        return EXIT_RUNTIME;
    } else if (!to_file && (fflush(stdout) != 0 || ferror(stdout))) {
        cli_error_io("kc: writing the curve to stdout failed: %s", strerror(errno));
        return EXIT_RUNTIME;
    }
    return -1;
}

/* Prints the curve's summary (its ends, the model) as one JSON object on stdout. */
static void kc_curve_json(const curve_out *co, vf_status st, double onset, double lift,
                          const char *out_path, const vf_params *p)
{
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_str(&j, "status", vf_status_str(st));
    cli_json_str(&j, "along", co->along_omega ? "omega" : "b");
    cli_json_int(&j, "points", co->n);
    cli_json_str(&j, "first_event", event_name(co, co->first.event));
    cli_json_str(&j, "first_status", vf_status_str(co->first.status));
    cli_json_num(&j, "first_omega_rad_s", co->first.omega_rad_s);
    cli_json_num(&j, "first_b_n_s_per_m", co->first.b_n_s_per_m);
    cli_json_num(&j, "first_k_c_n_per_m", co->first.k_c_n_per_m);
    cli_json_str(&j, "last_event", event_name(co, co->last.event));
    cli_json_str(&j, "last_status", vf_status_str(co->last.status));
    cli_json_num(&j, "last_omega_rad_s", co->last.omega_rad_s);
    cli_json_num(&j, "last_b_n_s_per_m", co->last.b_n_s_per_m);
    cli_json_num(&j, "last_k_c_n_per_m", co->last.k_c_n_per_m);
    cli_json_num(&j, "omega_onset_rad_s", onset);
    cli_json_num(&j, "omega_liftoff_rad_s", lift);
    cli_json_str(&j, "out", out_path);
    cli_json_model(&j, p);
    cli_json_end(&j);
}

/* Prints the curve's summary as text to s: its ends, folds and why it stopped. */
static void kc_curve_print(FILE *s, const curve_out *co, vf_status st, double onset,
                           const char *out_path)
{
    const int along_omega = co->along_omega;
    const char *x = along_omega ? "omega" : "b";
    const double x0 = along_omega ? co->first.omega_rad_s : co->first.b_n_s_per_m;
    const double x1 = along_omega ? co->last.omega_rad_s : co->last.b_n_s_per_m;
    fprintf(s, "k_c(%s): %ld points from %s = %.10g (%s, k_c = %.6g N/m) to %.10g (%s, "
               "k_c = %.6g N/m)%s%s\n",
            x, co->n, x, x0, event_name(co, co->first.event), co->first.k_c_n_per_m, x1,
            event_name(co, co->last.event), co->last.k_c_n_per_m, out_path ? " -> " : "",
            out_path ? out_path : "");
    if (co->first.event == VF_KC_EV_ONSET)
        fprintf(s, "  the curve starts where k_c falls to 0%s%s; the locomotion onset is "
                   "%.10g rad/s\n",
                co->first.status == VF_OK ? "" : ", below it undecided: ",
                co->first.status == VF_OK ? "" : vf_status_message(co->first.status), onset);
    if (co->first.event == VF_KC_EV_INF || co->last.event == VF_KC_EV_INF)
        fprintf(s, "  the curve ends where k_c becomes infinite (attached up to 1e9 N/m)\n");
    for (long i = 0; i < co->nfold; ++i)
        fprintf(s, "  the boundary folds at %s = %.10g (k_c = %.6g N/m): a band of detaching k "
                   "closes there and k_c jumps; k just above the band stays attached\n",
                x, co->fold_x[i], co->fold_k[i]);
    if (co->last.event == VF_KC_EV_ZERO)
        fprintf(s, "  k_c falls to 0 just past the last point: no stiffness stays attached "
                   "beyond it\n");
    if (st != VF_OK)
        fprintf(s, "  the curve stopped: %s (%s)\n", vf_status_message(st), vf_status_str(st));
}

/* Traces k_c over the range to the CSV (stdout or --out), then prints its summary. */
static int kc_curve_run(cli_params *cp, const kc_range *r, int json, const char *out_path)
{
    const int along_omega = strcmp(r->flag, "omega-range") == 0;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    if (!ws) {
        cli_error("kc: out of memory");
        return EXIT_RUNTIME;
    }
    vf_params *p = &cp->p;
    const double onset = vf_steady_onset_rad_s(ws, p), lift = vf_omega_liftoff_rad_s(p);
    double lo, hi;
    int rc = kc_curve_ends(r, along_omega, onset, lift, &lo, &hi);
    const char *out_arg = out_path; /* as given, for messages */
    cli_out af;
    memset(&af, 0, sizeof af);
    if (rc == 0 && out_path) {
        rc = kc_curve_open(&af, out_path);
        if (rc == 0 && af.t.kind == CLI_TARGET_STDOUT)
            out_path = NULL; /* --out -: the summary goes to stderr */
    }
    if (rc != 0) {
        vf_steady_workspace_free(ws);
        return rc;
    }
    curve_out co;
    memset(&co, 0, sizeof co);
    co.f = af.f ? af.f : stdout;
    co.hi_liftoff = r->hi_liftoff;
    co.along_omega = along_omega;
    kc_curve_header(&co, p, lo, hi, onset, lift);
    vf_steady_options o;
    vf_steady_options_default(&o);
    const vf_status st = vf_kc_curve(ws, p, &o, along_omega ? VF_KC_ALONG_OMEGA : VF_KC_ALONG_B,
                                     lo, hi, curve_row, &co);
    vf_steady_workspace_free(ws);
    rc = kc_curve_finish(&af, &co, st, r, out_arg);
    if (rc >= 0)
        return rc;
    if (json && out_path)
        kc_curve_json(&co, st, onset, lift, out_path, p);
    else
        kc_curve_print(out_path ? stdout : stderr, &co, st, onset, out_path);
    return cli_exit_for(st);
}

typedef struct {
    kc_range range;
    int have_range;
    const char *out_path;
    double force, max_ripple;
} kc_args;

static int kc_flag(void *user, int code, const char *arg, double v)
{
    kc_args *k = user;
    if (code == OPT_OMEGA_RANGE || code == OPT_B_RANGE) {
        const char *flag = code == OPT_OMEGA_RANGE ? "omega-range" : "b-range";
        if (k->have_range) {
            cli_error("--%s: only one of --omega-range and --b-range, once", flag);
            return -1;
        }
        if (parse_range(flag, arg, &k->range) != 0)
            return -1;
        k->have_range = 1;
        return 0;
    }
    if (code == OPT_OUT) {
        if (!*arg) {
            cli_error("--out: empty path");
            return -1;
        }
        k->out_path = arg;
        return 0;
    }
    if (code == OPT_FORCE)
        return positive_force(arg, v, &k->force);
    if (code == OPT_MAX_RIPPLE) {
        if (!(v > 0.0)) {
            cli_error("--max-ripple: must be > 0 (a fraction: 0.05 is 5 %%), got %s", arg);
            return -1;
        }
        k->max_ripple = v;
        return 0;
    }
    return -1;
}

static int kc_force_run(cli_params *cp, double force, double max_ripple, int json);

/* kc --force: checks what goes with it, then the permissible k for that force. */
static int kc_force_mode(cli_params *cp, const kc_args *k, int json)
{
    if (k->have_range || k->out_path) {
        cli_error("--force: not with --omega-range, --b-range or --out");
        return EXIT_BAD_INPUT;
    }
    if (cp->layer[CLI_LAYER_FLAGS][VF_PARAM_OMEGA].level >= 0) {
        cli_error("--force: cannot be given together with --omega (the speed is what it "
                  "finds for each k)");
        return EXIT_BAD_INPUT;
    }
    if (cli_params_finish(cp, VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_k) &
                                  ~VF_PARAM_BIT(VF_PARAM_OMEGA)) != 0 ||
        cli_params_require(cp, VF_PARAM_BIT(VF_PARAM_b)) != 0 ||
        cli_require_friction(cp) != 0)
        return EXIT_BAD_INPUT;
    return kc_force_run(cp, k->force, k->max_ripple, json);
}

/* kc --omega-range / --b-range: checks what goes with it, then traces the curve. */
static int kc_range_mode(cli_params *cp, const kc_args *k, int json)
{
    const kc_range *range = &k->range;
    const int along_omega = strcmp(range->flag, "omega-range") == 0;
    const vf_param_field swept = along_omega ? VF_PARAM_OMEGA : VF_PARAM_b;
    if (cp->layer[CLI_LAYER_FLAGS][swept].level >= 0) {
        cli_error("--%s: cannot be given together with --%s", range->flag,
                  along_omega ? "omega" : "b");
        return EXIT_BAD_INPUT;
    }
    const unsigned mask = VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_k) & ~VF_PARAM_BIT(swept);
    if (cli_params_finish(cp, mask) != 0 ||
        cli_params_require(cp, VF_PARAM_BIT(along_omega ? VF_PARAM_b : VF_PARAM_OMEGA)) != 0 ||
        cli_require_friction(cp) != 0)
        return EXIT_BAD_INPUT;
    if (json && !k->out_path) {
        cli_error("--json: with --%s the curve's CSV goes to stdout; give --out FILE.csv "
                  "for the JSON summary on stdout",
                  range->flag);
        return EXIT_BAD_INPUT;
    }
    return kc_curve_run(cp, range, json, k->out_path);
}

/* Prints one k_c, the state at it and the onset as one JSON object. */
static void kc_single_json(const cli_params *cp, vf_status st, const vf_kc *kc, double onset)
{
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_str(&j, "status", vf_status_str(st));
    cli_json_num(&j, "k_c_n_per_m", kc->k_c_n_per_m);
    /* JSON has no infinity: k_c is null then, and this says why */
    cli_json_bool(&j, "k_c_unbounded", st == VF_OK && isinf(kc->k_c_n_per_m));
    cli_json_str(&j, "beyond_k_c", st == VF_OK && isinf(kc->k_c_n_per_m) ? "" : vf_status_str(kc->beyond));
    cli_json_num(&j, "omega_rad_s", cp->p.omega_rad_s);
    cli_json_num(&j, "b_n_s_per_m", cp->p.b_n_s_per_m);
    cli_json_num(&j, "omega_onset_rad_s", onset);
    if (st == VF_OK) {
        cli_json_num(&j, "x1_at_k_c_m", kc->at_kc.x1_m);
        cli_json_num(&j, "force_mean_at_k_c_n", kc->at_kc.force_mean_n);
        cli_json_num(&j, "force_min_at_k_c_n", kc->at_kc.force_min_n);
        cli_json_num(&j, "force_max_at_k_c_n", kc->at_kc.force_max_n);
        cli_json_str(&j, "cycle_shape_at_k_c", kc->at_kc.cycle_shape);
    }
    cli_json_model(&j, &cp->p);
    cli_json_end(&j);
}

/* Prints one k_c (or that it is unbounded, or why there is none) as text. */
static void kc_single_print(const vf_params *p, vf_status st, const vf_kc *kc, double onset)
{
    if (st == VF_OK && isinf(kc->k_c_n_per_m)) {
        printf("no finite k_c at omega = %g rad/s (%.6g rpm), b = %g N s/m: the push stays "
               "attached (certified) from soft springs up to 1e9 N/m, the search's ceiling\n",
               p->omega_rad_s, cli_rpm(p->omega_rad_s), p->b_n_s_per_m);
        printf("  permissible range: every k the search tried; at the stiffest: x1 = %.3e m, mean "
               "force %.6g N, cycle %s\n",
               kc->at_kc.x1_m, kc->at_kc.force_mean_n, kc->at_kc.cycle_shape);
    } else if (st == VF_OK) {
        printf("k_c = %.10g N/m at omega = %g rad/s (%.6g rpm), b = %g N s/m\n", kc->k_c_n_per_m,
               p->omega_rad_s, cli_rpm(p->omega_rad_s), p->b_n_s_per_m);
        printf("  permissible range 0 < k < k_c; just above k_c: %s\n",
               vf_status_message(kc->beyond));
        printf("  at k_c: x1 = %.3e m, mean force %.6g N, cycle %s\n", kc->at_kc.x1_m,
               kc->at_kc.force_mean_n, kc->at_kc.cycle_shape);
    } else {
        printf("no k_c: %s (%s)\n", vf_status_message(st), vf_status_str(st));
        if (st == VF_ERR_BELOW_ONSET)
            printf("  net locomotion starts at %.10g rad/s\n", onset);
    }
}

/* kc at one speed and damping: checks the parameters, computes k_c and prints it. */
static int kc_single_run(cli_params *cp, int json)
{
    const unsigned mask = VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_k);
    if (cli_params_finish(cp, mask) != 0 ||
        cli_params_require(cp, VF_PARAM_BIT(VF_PARAM_b) | VF_PARAM_BIT(VF_PARAM_OMEGA)) != 0 ||
        cli_require_friction(cp) != 0)
        return EXIT_BAD_INPUT;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    if (!ws) {
        cli_error("kc: out of memory");
        return EXIT_RUNTIME;
    }
    vf_steady_options o;
    vf_steady_options_default(&o);
    vf_kc kc;
    const vf_status st = vf_kc_compute(ws, &cp->p, &o, &kc);
    const double onset = vf_steady_onset_rad_s(ws, &cp->p);
    vf_steady_workspace_free(ws);
    cp->p.k_n_per_m = NAN; /* not an input: the model record says so */
    if (json)
        kc_single_json(cp, st, &kc, onset);
    else
        kc_single_print(&cp->p, st, &kc, onset);
    return cli_exit_for(st);
}

int cmd_kc(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    int json = 0;
    kc_args k = {.force = NAN, .max_ripple = NAN};
    const int r = cli_parse(&kc_cmd, argc, argv, &cp, &json, kc_flag, &k);
    if (r != CLI_PARSE_OK)
        return r == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    if (!isnan(k.max_ripple) && isnan(k.force)) {
        cli_error("--max-ripple: only with --force (the ripple at the speed for that force)");
        return EXIT_BAD_INPUT;
    }
    if (!isnan(k.force))
        return kc_force_mode(&cp, &k, json);
    if (k.out_path && !k.have_range) {
        cli_error("--out: only with --omega-range or --b-range (a single k_c prints to stdout)");
        return EXIT_BAD_INPUT;
    }
    if (k.have_range)
        return kc_range_mode(&cp, &k, json);
    return kc_single_run(&cp, json);
}

int cmd_omega(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    int json = 0;
    double force = NAN;
    const int r = cli_parse(&omega_cmd, argc, argv, &cp, &json, omega_flag, &force);
    if (r != CLI_PARSE_OK)
        return r == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    const unsigned mask = VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_OMEGA);
    if (isnan(force)) {
        cli_error("missing required flag --force");
        return EXIT_BAD_INPUT;
    }
    if (cli_params_finish(&cp, mask) != 0 ||
        cli_params_require(&cp, omega_cmd.required) != 0 ||
        cli_require_friction(&cp) != 0)
        return EXIT_BAD_INPUT;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    static vf_omega_scan scan;
    if (!ws) {
        cli_error("omega: out of memory");
        return EXIT_RUNTIME;
    }
    vf_steady_options o;
    vf_steady_options_default(&o);
    vf_omega_result res;
    vf_status st = vf_omega_scan_compute(ws, &cp.p, &o, &scan);
    if (st == VF_OK)
        st = vf_omega_for_force(ws, &scan, &o, force, &res);
    else
        res.omega_rad_s = NAN;
    vf_steady_workspace_free(ws);
    /* the model record: omega is the answer, not an input */
    cp.p.omega_rad_s = st == VF_OK ? res.omega_rad_s : NAN;
    double fmax = 0.0;
    for (int i = 0; i < scan.n; ++i)
        if (scan.state[i].status == VF_OK && scan.state[i].force_mean_n > fmax)
            fmax = scan.state[i].force_mean_n;
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", vf_status_str(st));
        cli_json_num(&j, "omega_rad_s", st == VF_OK ? res.omega_rad_s : NAN);
        cli_json_num(&j, "force_target_n", force);
        cli_json_num(&j, "k_n_per_m", cp.p.k_n_per_m);
        cli_json_num(&j, "b_n_s_per_m", cp.p.b_n_s_per_m);
        cli_json_num(&j, "force_max_certified_n", fmax);
        /* the same facts as the text: the whole steady state at that speed */
        cli_json_str(&j, "steady_status", vf_status_str(st == VF_OK ? res.state.status : st));
        if (st == VF_OK) {
            cli_json_steady_fields(&j, &res.state);
            cli_json_int(&j, "omega_solve_iterations", res.iterations);
            cli_json_cycle(&j, &res.state);
        }
        if (st == VF_ERR_STATIC_PUSH)
            cli_json_num(&j, "omega_static_push_rad_s", vf_static_push_omega_rad_s(&cp.p, force));
        cli_json_model(&j, &cp.p);
        cli_json_end(&j);
    } else if (st == VF_OK) {
        printf("omega = %.10g rad/s (%.6g rpm) gives a mean force of %g N (k = %g N/m, b = %g "
               "N s/m)\n",
               res.omega_rad_s, cli_rpm(res.omega_rad_s), force, cp.p.k_n_per_m,
               cp.p.b_n_s_per_m);
        cli_print_steady(stdout, &res.state, 2);
    } else {
        printf("no speed for %g N: %s (%s)\n", force, vf_status_message(st), vf_status_str(st));
        printf("  largest certified mean force below lift-off: %.6g N\n", fmax);
        if (st == VF_ERR_STATIC_PUSH) {
            const double w = vf_static_push_omega_rad_s(&cp.p, force);
            printf("  a static push ends at %g N or more from omega = %.10g rad/s (%.6g rpm)\n",
                   force, w, cli_rpm(w));
        }
    }
    return cli_exit_for(st);
}

/* ---- vibroforce kc --force: the permissible k for a target force -------------- */

static void json_k_point(cli_json *j, const char *key, const vf_k_for_force_point *pt)
{
    cli_json_key(j, key);
    cli_json e;
    cli_json_begin(&e, j->f);
    cli_json_num(&e, "k_n_per_m", pt->k_n_per_m);
    cli_json_str(&e, "status", vf_status_str(pt->status));
    cli_json_num(&e, "omega_rad_s", pt->omega_rad_s);
    cli_json_num(&e, "k_c_n_per_m", pt->k_c_n_per_m);
    cli_json_num(&e, "ripple", pt->ripple);
    fputc('}', j->f);
}

static int kc_force_run(cli_params *cp, double force, double max_ripple, int json)
{
    vf_steady_workspace *ws = vf_steady_workspace_new();
    vf_k_for_force *kf = malloc(sizeof *kf);
    if (!ws || !kf) {
        vf_steady_workspace_free(ws);
        free(kf);
        cli_error_io("kc: out of memory");
        return EXIT_RUNTIME;
    }
    vf_steady_options o;
    vf_steady_options_default(&o);
    const vf_status st = vf_k_range_for_force(ws, &cp->p, &o, force, max_ripple, kf);
    vf_steady_workspace_free(ws);
    cp->p.k_n_per_m = cp->p.omega_rad_s = NAN; /* what it finds, not inputs */
    const double b = cp->p.b_n_s_per_m;
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", vf_status_str(st));
        cli_json_num(&j, "force_target_n", force);
        cli_json_num(&j, "b_n_s_per_m", b);
        cli_json_num(&j, "k_lo_n_per_m", kf->k_lo_n_per_m);
        cli_json_num(&j, "k_hi_n_per_m", kf->k_hi_n_per_m);
        cli_json_bool(&j, "k_lo_is_grid_end", kf->lo_open);
        cli_json_bool(&j, "k_hi_is_grid_end", kf->hi_open);
        cli_json_str(&j, "beyond_k_hi", st == VF_OK ? vf_status_str(kf->beyond_hi) : "");
        if (st == VF_OK) {
            json_k_point(&j, "at_k_lo", &kf->at_lo);
            json_k_point(&j, "at_k_hi", &kf->at_hi);
        }
        cli_json_num(&j, "max_ripple", max_ripple);
        cli_json_num(&j, "k_ripple_lo_n_per_m", kf->k_ripple_lo_n_per_m);
        cli_json_num(&j, "k_ripple_hi_n_per_m", kf->k_ripple_hi_n_per_m);
        cli_json_key(&j, "points");
        fputc('[', stdout);
        for (int i = 0; i < kf->n; ++i) {
            cli_json e;
            if (i)
                fputs(", ", stdout);
            cli_json_begin(&e, stdout);
            cli_json_num(&e, "k_n_per_m", kf->pt[i].k_n_per_m);
            cli_json_str(&e, "status", vf_status_str(kf->pt[i].status));
            cli_json_num(&e, "omega_rad_s", kf->pt[i].omega_rad_s);
            cli_json_num(&e, "k_c_n_per_m", kf->pt[i].k_c_n_per_m);
            cli_json_num(&e, "ripple", kf->pt[i].ripple);
            fputc('}', stdout);
        }
        fputc(']', stdout);
        cli_json_model(&j, &cp->p);
        cli_json_end(&j);
    } else if (st == VF_OK) {
        printf("permissible stiffness for a mean force of %g N at b = %g N s/m: every k below\n"
               "has a speed that gives %g N with the manipulator attached (k < k_c there)\n",
               force, b, force);
        printf("  k from %.6g N/m%s to %.6g N/m%s\n", kf->k_lo_n_per_m,
               kf->lo_open ? " (the softest tried)" : "", kf->k_hi_n_per_m,
               kf->hi_open ? " (the stiffest tried)" : "");
        if (!kf->hi_open)
            printf("  just above %.6g N/m: %s (%s)\n", kf->k_hi_n_per_m,
                   vf_status_message(kf->beyond_hi), vf_status_str(kf->beyond_hi));
        const vf_k_for_force_point *e[2] = {&kf->at_lo, &kf->at_hi};
        for (int i = 0; i < 2; ++i)
            printf("  at k = %.6g N/m: omega = %.8g rad/s (%.6g rpm), k_c there %.6g N/m, "
                   "ripple %.4g %%\n",
                   e[i]->k_n_per_m, e[i]->omega_rad_s, cli_rpm(e[i]->omega_rad_s),
                   e[i]->k_c_n_per_m, 100.0 * e[i]->ripple);
        if (max_ripple > 0.0) {
            if (isnan(kf->k_ripple_hi_n_per_m))
                printf("  ripple <= %.4g %%: no k in that range\n", 100.0 * max_ripple);
            else
                printf("  ripple <= %.4g %%: k from %.6g to %.6g N/m\n", 100.0 * max_ripple,
                       kf->k_ripple_lo_n_per_m, kf->k_ripple_hi_n_per_m);
        }
        printf("  %-12s %-16s %-10s %-14s %s\n", "k [N/m]", "omega [rad/s]", "[rpm]",
               "k_c [N/m]", "ripple");
        for (int i = 0; i < kf->n; i += 4) {
            const vf_k_for_force_point *q = &kf->pt[i];
            if (q->status == VF_OK)
                printf("  %-12.6g %-16.8g %-10.6g %-14.6g %.4g %%\n", q->k_n_per_m,
                       q->omega_rad_s, cli_rpm(q->omega_rad_s), q->k_c_n_per_m,
                       100.0 * q->ripple);
            else
                printf("  %-12.6g %s\n", q->k_n_per_m, vf_status_str(q->status));
        }
    } else {
        printf("no stiffness pushes %g N at b = %g N s/m: %s (%s)\n", force, b,
               vf_status_message(st), vf_status_str(st));
    }
    free(kf);
    return cli_exit_for(st);
}
