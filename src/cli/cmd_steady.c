/* cmd_steady.c - `vibroforce steady`, `vibroforce kc` and `vibroforce
 * omega`: the certified steady state (eqs 22-30), the critical stiffness
 * (Fig. 11) and the speed for a target mean force (eq 31). */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "steady_out.h"
#include "vibroforce/inverse.h"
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
    "Critical stiffness k_c: the largest k with a certified steady push at this\n"
    "speed and damping (the minimum deformation x1 falls to 0 there). The\n"
    "permissible range is 0 < k < k_c. Below the locomotion onset there is none.\n\n";

static const char omega_help[] =
    "Usage: vibroforce omega --force F --k K --b B [OPTION]...\n"
    "The lowest motor speed whose certified steady state has mean force F (N):\n"
    "eq 31 added to (22)-(27), solved by Ceres with omega as the seventh unknown,\n"
    "started from a certified scan of speeds between the onset and lift-off.\n\n"
    "      --force F          target mean force, N (> 0)\n\n";

enum { OPT_FORCE = OPT_COMMAND_FIRST };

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

int cmd_kc(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    int json = 0;
    const int r = parse(argc, argv, "kc", kc_help, &cp, &json, NULL);
    if (r)
        return r > 0 ? 0 : EXIT_BAD_INPUT;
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
