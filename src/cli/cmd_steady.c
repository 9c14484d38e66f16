/* cmd_steady.c - `vibroforce steady`, `vibroforce kc` and `vibroforce
 * omega`: the certified steady state (eqs 22-30), the critical stiffness
 * (Fig. 11), its curve k_c(omega) or k_c(b) (kc_curve.h) and the speed for
 * a target mean force (eq 31). */
#include <math.h>
#include <stdio.h>
#include <errno.h>
#include <limits.h>
#include <string.h>

#include "cli.h"
#include "out_file.h"
#include "steady_out.h"
#include "vibroforce/inverse.h"
#include "vibroforce/kc_curve.h"
#include "vibroforce/phase.h"

static const char steady_help[] =
    "Usage: vibroforce steady --k K --b B --omega W [OPTION]...\n"
    "Solve the steady-state conditions (22)-(27) against a wall with Ceres and\n"
    "certify the solution: the platform sticks at x1, slips forward from theta1 to\n"
    "theta2 (x2), back to theta3 (x3 = x1) and sticks until theta1 + 2 pi, with\n"
    "the manipulator in contact throughout. Prints the mean force over the whole\n"
    "period (and eq 30's), its min, max and ripple. The status is \"ok\" only for a\n"
    "certified cycle; otherwise it names the failed check. Angles are absolute\n"
    "motor angles. --k, --b and --omega are required (flags or --params).\n\n";

static const char kc_help[] =
    "Usage: vibroforce kc --omega W --b B [OPTION]...\n"
    "       vibroforce kc --omega-range LO:HI --b B [--out FILE.csv] [OPTION]...\n"
    "       vibroforce kc --b-range LO:HI --omega W [--out FILE.csv] [OPTION]...\n"
    "Critical stiffness k_c: the largest k with a certified steady push at this\n"
    "speed and damping (the minimum contact force falls to 0 there). The\n"
    "permissible range is 0 < k < k_c. Below the locomotion onset there is none.\n"
    "With a range, traces the curve k_c(omega) or k_c(b) by pseudo-arclength\n"
    "continuation with step-size control and writes it as CSV (to stdout without\n"
    "--out): one row per point, with the step it took and the events where the\n"
    "curve starts, ends or changes: onset (k_c falls to 0 there; a LO below it\n"
    "starts the curve there), start, end, k_c_zero (k_c falls to 0 before HI),\n"
    "shape_change (the cycle at k_c changed shape), stopped (could not go on).\n\n"
    "      --omega-range LO:HI  rad/s, LO < HI < lift-off; HI may be `liftoff`\n"
    "                           (just below it), LO may be `onset`\n"
    "      --b-range LO:HI      N s/m, 0 <= LO < HI (log-spaced steps if LO > 0)\n"
    "      --out FILE.csv       the curve; it appears only when complete\n\n";

static const char omega_help[] =
    "Usage: vibroforce omega --force F --k K --b B [OPTION]...\n"
    "The lowest motor speed whose certified steady state has mean force F (N):\n"
    "eq 31 added to (22)-(27), solved by Ceres with omega as the seventh unknown,\n"
    "started from a certified scan of speeds between the onset and lift-off.\n\n"
    "      --force F          target mean force, N (> 0)\n\n";

enum { OPT_FORCE = OPT_COMMAND_FIRST, OPT_OMEGA_RANGE, OPT_B_RANGE, OPT_OUT };

/* the spring force at which the drive just breaks forward static friction:
 * where a push without backward slips ends (steady.c, static_push) */
static double static_limit_n(const vf_params *p)
{
    const double A = vf_drive_amplitude_n(p), W = vf_weight_n(p), mu = p->mu_static_forward;
    return A * sqrt(1.0 + mu * mu) - mu * W;
}

/* the shared option loop; `force` is NULL for commands without --force */
static int parse(int argc, char **argv, const char *cmd, const char *help,
                 cli_params *cp, int *json, double *force)
{
    static const struct option opts[] = {CLI_PARAM_OPTIONS,
                                         {"force", required_argument, 0, OPT_FORCE},
                                         {0, 0, 0, 0}};
    static const struct option opts_noforce[] = {CLI_PARAM_OPTIONS, {0, 0, 0, 0}};
    int c;
    while ((c = cli_getopt(argc, argv, force ? opts : opts_noforce, cmd)) != -1) {
        const int h = cli_common_option(cp, c, optarg, json, help);
        if (h == CLI_EXIT_HELP)
            return 1;
        if (h == CLI_EXIT_BAD)
            return -1;
        if (h == CLI_HANDLED)
            continue;
        if (c == OPT_FORCE && force) {
            if (cli_flag_double("force", optarg, force) != 0)
                return -1;
            if (!(*force > 0.0)) {
                cli_error("--force: must be > 0 N, got %s", optarg);
                return -1;
            }
            continue;
        }
        return -1;
    }
    if (cli_no_positionals(argc, argv, cmd) != 0)
        return -1;
    return 0;
}

int cmd_steady(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    int json = 0;
    const int r = parse(argc, argv, "steady", steady_help, &cp, &json, NULL);
    if (r)
        return r > 0 ? 0 : EXIT_BAD_INPUT;
    if (cli_params_finish(&cp, VF_PARAM_ALL) != 0 ||
        cli_params_require(&cp, VF_PARAM_BIT(VF_PARAM_k) | VF_PARAM_BIT(VF_PARAM_b) |
                                    VF_PARAM_BIT(VF_PARAM_OMEGA)) != 0 ||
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
            cli_json_num(&j, "force_static_limit_n", static_limit_n(&cp.p));
        cli_json_model(&j, &cp.p);
        cli_json_end(&j);
    } else {
        printf("steady state against a wall: k = %g N/m, b = %g N s/m, omega = %g rad/s (%s)\n",
               cp.p.k_n_per_m, cp.p.b_n_s_per_m, cp.p.omega_rad_s,
               vf_damping_str(vf_damping_of(&cp.p)));
        cli_print_steady(stdout, &s, 2);
        if (st == VF_ERR_BELOW_ONSET)
            printf("  net locomotion starts at %.10g rad/s (vibroforce onset)\n", onset);
        if (st == VF_ERR_STATIC_PUSH)
            printf("  the push ends static, with a force of at least %.9g N (approached from\n"
                   "  below by ever smaller forward slips where kinetic = static friction)\n",
                   static_limit_n(&cp.p));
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
    char lo_s[64], why[120];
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
    } else if (cli_parse_double(lo_s, &r->lo, why, sizeof why) != 0) {
        cli_error("--%s: LO '%s' %s", flag, lo_s, why);
        return -1;
    }
    if (is_omega && strcmp(hi_s, "liftoff") == 0) {
        r->hi_liftoff = 1;
        r->hi = NAN;
    } else if (cli_parse_double(hi_s, &r->hi, why, sizeof why) != 0) {
        cli_error("--%s: HI '%s' %s", flag, hi_s, why);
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
} curve_out;

static const char *event_name(const curve_out *co, vf_kc_event e)
{
    return e == VF_KC_EV_END && co->hi_liftoff ? "liftoff" : vf_kc_event_str(e);
}

static int curve_row(void *user, const vf_kc_point *pt)
{
    curve_out *co = user;
    if (co->n == 0)
        co->first = *pt;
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
    double lo = r->lo, hi = r->hi;
    if (r->lo_onset)
        lo = onset;
    if (r->hi_liftoff)
        hi = lift * (1.0 - 1e-9);
    if (along_omega && !(lo < hi)) {
        cli_error("--omega-range: LO must be < HI, got %s (%.10g:%.10g rad/s)", r->text, lo, hi);
        vf_steady_workspace_free(ws);
        return EXIT_BAD_INPUT;
    }
    if (along_omega && !(hi < lift)) {
        cli_error("--omega-range: HI %.10g rad/s is at or above lift-off (omega_liftoff = %.10g "
                  "rad/s): the platform would hop; use HI = liftoff to trace to just below it",
                  hi, lift);
        vf_steady_workspace_free(ws);
        return EXIT_BAD_INPUT;
    }
    if (along_omega && !(hi > onset)) {
        cli_error("--omega-range: HI %.10g rad/s is at or below the locomotion onset (%.10g "
                  "rad/s): there is no k_c to trace",
                  hi, onset);
        vf_steady_workspace_free(ws);
        return EXIT_BAD_INPUT;
    }
    const char *out_arg = out_path; /* as given, for messages */
    cli_out af;
    memset(&af, 0, sizeof af);
    char err[PATH_MAX + 200];
    FILE *f = stdout;
    if (out_path) {
        /* checked and opened before the trace, so that a bad --out costs nothing */
        const int orc = cli_out_open(&af, out_path, err, sizeof err);
        if (orc != 0) {
            if (orc == EXIT_RUNTIME)
                cli_error_io("kc: --out: %s", err);
            else
                cli_error("kc: --out: %s", err);
            vf_steady_workspace_free(ws);
            return orc;
        }
        f = af.f;
        if (af.t.kind == CLI_TARGET_STDOUT)
            out_path = NULL; /* --out -: the summary goes to stderr */
    }
    const int to_file = af.f != NULL;
    fprintf(f,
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
    vf_steady_options o;
    vf_steady_options_default(&o);
    curve_out co;
    memset(&co, 0, sizeof co);
    co.f = f;
    co.hi_liftoff = r->hi_liftoff;
    co.along_omega = along_omega;
    const vf_status st = vf_kc_curve(ws, p, &o, along_omega ? VF_KC_ALONG_OMEGA : VF_KC_ALONG_B,
                                     lo, hi, curve_row, &co);
    vf_steady_workspace_free(ws);
    if (st == VF_ERR_INVALID_INPUT || st == VF_ERR_LIFTOFF) {
        cli_out_abort(&af);
        cli_error("--%s: %s (%s)", r->flag, vf_status_message(st), vf_status_str(st));
        return EXIT_BAD_INPUT;
    }
    if (st == VF_ERR_INTERRUPTED) {
        /* only curve_row stops the trace: a write failed */
        const int e = errno;
        cli_error_io("kc: writing the curve to '%s' failed: %s", out_arg ? out_arg : "stdout",
                     e ? strerror(e) : "write error");
        cli_out_abort(&af);
        return EXIT_RUNTIME;
    }
    if (co.n == 0) {
        /* no curve at all: no file */
        cli_out_abort(&af);
        cli_error("kc: no k_c curve over %s: %s (%s)", r->text, vf_status_message(st),
                  vf_status_str(st));
        return cli_exit_for(st);
    }
    if (to_file && cli_out_commit(&af, err, sizeof err) != 0) {
        cli_error_io("kc: %s", err);
        return EXIT_RUNTIME;
    } else if (!to_file && (fflush(stdout) != 0 || ferror(stdout))) {
        cli_error_io("kc: writing the curve to stdout failed: %s", strerror(errno));
        return EXIT_RUNTIME;
    }
    FILE *s = out_path ? stdout : stderr;
    if (json && out_path) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", vf_status_str(st));
        cli_json_str(&j, "along", along_omega ? "omega" : "b");
        cli_json_int(&j, "points", co.n);
        cli_json_str(&j, "first_event", event_name(&co, co.first.event));
        cli_json_str(&j, "first_status", vf_status_str(co.first.status));
        cli_json_num(&j, "first_omega_rad_s", co.first.omega_rad_s);
        cli_json_num(&j, "first_b_n_s_per_m", co.first.b_n_s_per_m);
        cli_json_num(&j, "first_k_c_n_per_m", co.first.k_c_n_per_m);
        cli_json_str(&j, "last_event", event_name(&co, co.last.event));
        cli_json_str(&j, "last_status", vf_status_str(co.last.status));
        cli_json_num(&j, "last_omega_rad_s", co.last.omega_rad_s);
        cli_json_num(&j, "last_b_n_s_per_m", co.last.b_n_s_per_m);
        cli_json_num(&j, "last_k_c_n_per_m", co.last.k_c_n_per_m);
        cli_json_num(&j, "omega_onset_rad_s", onset);
        cli_json_num(&j, "omega_liftoff_rad_s", lift);
        cli_json_str(&j, "out", out_path);
        cli_json_model(&j, p);
        cli_json_end(&j);
    } else {
        const char *x = along_omega ? "omega" : "b";
        const double x0 = along_omega ? co.first.omega_rad_s : co.first.b_n_s_per_m;
        const double x1 = along_omega ? co.last.omega_rad_s : co.last.b_n_s_per_m;
        fprintf(s, "k_c(%s): %ld points from %s = %.10g (%s, k_c = %.6g N/m) to %.10g (%s, "
                   "k_c = %.6g N/m)%s%s\n",
                x, co.n, x, x0, event_name(&co, co.first.event), co.first.k_c_n_per_m, x1,
                event_name(&co, co.last.event), co.last.k_c_n_per_m, out_path ? " -> " : "",
                out_path ? out_path : "");
        if (co.first.event == VF_KC_EV_ONSET)
            fprintf(s, "  the curve starts where k_c falls to 0%s%s; the locomotion onset is "
                       "%.10g rad/s\n",
                    co.first.status == VF_OK ? "" : ", below it undecided: ",
                    co.first.status == VF_OK ? "" : vf_status_message(co.first.status), onset);
        if (co.first.event == VF_KC_EV_INF || co.last.event == VF_KC_EV_INF)
            fprintf(s, "  the curve ends where k_c becomes infinite (attached up to 1e9 N/m)\n");
        for (long i = 0; i < co.nfold; ++i)
            fprintf(s, "  the boundary folds at %s = %.10g (k_c = %.6g N/m): a band of detaching k "
                       "closes there and k_c jumps; k just above the band stays attached\n",
                    x, co.fold_x[i], co.fold_k[i]);
        if (co.last.event == VF_KC_EV_ZERO)
            fprintf(s, "  k_c falls to 0 just past the last point: no stiffness stays attached "
                       "beyond it\n");
        if (st != VF_OK)
            fprintf(s, "  the curve stopped: %s (%s)\n", vf_status_message(st), vf_status_str(st));
    }
    return cli_exit_for(st);
}

int cmd_kc(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    int json = 0;
    static const struct option opts[] = {CLI_PARAM_OPTIONS,
                                         {"omega-range", required_argument, 0, OPT_OMEGA_RANGE},
                                         {"b-range", required_argument, 0, OPT_B_RANGE},
                                         {"out", required_argument, 0, OPT_OUT},
                                         {0, 0, 0, 0}};
    kc_range range;
    int have_range = 0;
    const char *out_path = NULL;
    int c;
    while ((c = cli_getopt(argc, argv, opts, "kc")) != -1) {
        const int h = cli_common_option(&cp, c, optarg, &json, kc_help);
        if (h == CLI_EXIT_HELP)
            return 0;
        if (h == CLI_EXIT_BAD)
            return EXIT_BAD_INPUT;
        if (h == CLI_HANDLED)
            continue;
        if (c == OPT_OMEGA_RANGE || c == OPT_B_RANGE) {
            const char *flag = c == OPT_OMEGA_RANGE ? "omega-range" : "b-range";
            if (have_range) {
                cli_error("--%s: only one of --omega-range and --b-range, once", flag);
                return EXIT_BAD_INPUT;
            }
            if (parse_range(flag, optarg, &range) != 0)
                return EXIT_BAD_INPUT;
            have_range = 1;
            continue;
        }
        if (c == OPT_OUT) {
            if (!*optarg) {
                cli_error("--out: empty path");
                return EXIT_BAD_INPUT;
            }
            out_path = optarg;
            continue;
        }
        return EXIT_BAD_INPUT;
    }
    if (cli_no_positionals(argc, argv, "kc") != 0)
        return EXIT_BAD_INPUT;
    if (out_path && !have_range) {
        cli_error("--out: only with --omega-range or --b-range (a single k_c prints to stdout)");
        return EXIT_BAD_INPUT;
    }
    if (have_range) {
        const int along_omega = strcmp(range.flag, "omega-range") == 0;
        const vf_param_field swept = along_omega ? VF_PARAM_OMEGA : VF_PARAM_b;
        if (cp.layer[CLI_LAYER_FLAGS][swept].level >= 0) {
            cli_error("--%s: cannot be given together with --%s", range.flag,
                      along_omega ? "omega" : "b");
            return EXIT_BAD_INPUT;
        }
        const unsigned mask = VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_k) & ~VF_PARAM_BIT(swept);
        if (cli_params_finish(&cp, mask) != 0 ||
            cli_params_require(&cp, VF_PARAM_BIT(along_omega ? VF_PARAM_b : VF_PARAM_OMEGA)) != 0 ||
            cli_require_friction(&cp) != 0)
            return EXIT_BAD_INPUT;
        return kc_curve_run(&cp, &range, json, out_path);
    }
    const unsigned mask = VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_k);
    if (cli_params_finish(&cp, mask) != 0 ||
        cli_params_require(&cp, VF_PARAM_BIT(VF_PARAM_b) | VF_PARAM_BIT(VF_PARAM_OMEGA)) != 0 ||
        cli_require_friction(&cp) != 0)
        return EXIT_BAD_INPUT;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    if (!ws) {
        cli_error("kc: out of memory");
        return EXIT_RUNTIME;
    }
    vf_steady_options o;
    vf_steady_options_default(&o);
    vf_kc kc;
    const vf_status st = vf_kc_compute(ws, &cp.p, &o, &kc);
    const double onset = vf_steady_onset_rad_s(ws, &cp.p);
    vf_steady_workspace_free(ws);
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", vf_status_str(st));
        cli_json_num(&j, "k_c_n_per_m", kc.k_c_n_per_m);
        cli_json_str(&j, "beyond_k_c", vf_status_str(kc.beyond));
        cli_json_num(&j, "omega_rad_s", cp.p.omega_rad_s);
        cli_json_num(&j, "b_n_s_per_m", cp.p.b_n_s_per_m);
        cli_json_num(&j, "omega_onset_rad_s", onset);
        if (st == VF_OK) {
            cli_json_num(&j, "x1_at_k_c_m", kc.at_kc.x1_m);
            cli_json_num(&j, "force_mean_at_k_c_n", kc.at_kc.force_mean_n);
            cli_json_str(&j, "cycle_shape_at_k_c", kc.at_kc.cycle_shape);
        }
        cli_json_model(&j, &cp.p);
        cli_json_end(&j);
    } else if (st == VF_OK) {
        printf("k_c = %.10g N/m at omega = %g rad/s, b = %g N s/m\n", kc.k_c_n_per_m,
               cp.p.omega_rad_s, cp.p.b_n_s_per_m);
        printf("  permissible range 0 < k < k_c; just above k_c: %s\n",
               vf_status_message(kc.beyond));
        printf("  at k_c: x1 = %.3e m, mean force %.6g N, cycle %s\n", kc.at_kc.x1_m,
               kc.at_kc.force_mean_n, kc.at_kc.cycle_shape);
    } else {
        printf("no k_c: %s (%s)\n", vf_status_message(st), vf_status_str(st));
        if (st == VF_ERR_BELOW_ONSET)
            printf("  net locomotion starts at %.10g rad/s\n", onset);
    }
    return cli_exit_for(st);
}

int cmd_omega(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    int json = 0;
    double force = NAN;
    const int r = parse(argc, argv, "omega", omega_help, &cp, &json, &force);
    if (r)
        return r > 0 ? 0 : EXIT_BAD_INPUT;
    const unsigned mask = VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_OMEGA);
    if (isnan(force)) {
        cli_error("missing required flag --force");
        return EXIT_BAD_INPUT;
    }
    if (cli_params_finish(&cp, mask) != 0 ||
        cli_params_require(&cp, VF_PARAM_BIT(VF_PARAM_k) | VF_PARAM_BIT(VF_PARAM_b)) != 0 ||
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
        if (st == VF_OK) {
            cli_json_num(&j, "force_mean_n", res.state.force_mean_n);
            cli_json_num(&j, "ripple", res.state.ripple);
            cli_json_num(&j, "x1_m", res.state.x1_m);
            cli_json_int(&j, "iterations", res.iterations);
            cli_json_cycle(&j, &res.state);
        }
        cli_json_model(&j, &cp.p);
        cli_json_end(&j);
    } else if (st == VF_OK) {
        printf("omega = %.10g rad/s gives a mean force of %g N (k = %g N/m, b = %g N s/m)\n",
               res.omega_rad_s, force, cp.p.k_n_per_m, cp.p.b_n_s_per_m);
        cli_print_steady(stdout, &res.state, 2);
    } else {
        printf("no speed for %g N: %s (%s)\n", force, vf_status_message(st), vf_status_str(st));
        printf("  largest certified mean force below lift-off: %.6g N\n", fmax);
        if (st == VF_ERR_STATIC_PUSH) {
            /* F_f(omega) = A sqrt(1 + mu_sf^2) - mu_sf W = force */
            const double mu = cp.p.mu_static_forward, W = vf_weight_n(&cp.p);
            const double A = (force + mu * W) / sqrt(1.0 + mu * mu);
            printf("  a static push ends at %g N or more from omega = %.10g rad/s\n", force,
                   sqrt(A / (2.0 * cp.p.m_kg * cp.p.r_m)));
        }
    }
    return cli_exit_for(st);
}
