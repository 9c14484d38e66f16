/* cmd_design.c - `vibroforce design`: the manipulator, flexure and speed
 * for a target mean force under ripple, attachment, stress and deflection
 * constraints (design.h), optimised by NLopt. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "design_opts.h"
#include "steady_out.h"
#include "uq_opts.h"

static const char help[] =
    "Usage: vibroforce design --force F [OPTION]...\n"
    "Choose damping b, an aluminium flexure (thickness t, length l, width B; its\n"
    "stiffness k = E B t^3 / (4 l^3), eq 35) and the motor speed so that the\n"
    "certified steady push has mean force F +- tol, and\n"
    "  ripple <= max-ripple, k <= (1 - margin) k_c at that speed,\n"
    "  6 F_max l / (B t^2) * safety <= yield, tip deflection <= max-deflection * l.\n"
    "NLopt's COBYLA from several starts (ISRES first with --global).\n\n"
    "      --force N              target mean force (required)\n"
    "      --force-tol N          allowed |F_mean - F| (default 1 % of F)\n"
    "      --max-ripple R         (F_max - F_min) / F_mean, dimensionless (0.05)\n"
    "      --margin M             in [0, 1): k <= (1 - M) k_c (0.2)\n"
    "      --omega-range LO:HI    rad/s (default: the onset to 0.99 lift-off)\n"
    "      --b-range LO:HI        N s/m (1e-4:0.1)\n"
    "      --thickness-range LO:HI   m (20e-6:500e-6)\n"
    "      --length-range LO:HI   m (5e-3:30e-3)\n"
    "      --width-range LO:HI    m (2e-3:15e-3)\n"
    "                             a single value V fixes that variable\n"
    "      --E PA                 Young's modulus (70e9, aluminium)\n"
    "      --yield PA             yield strength (240e6)\n"
    "      --safety S             required yield / stress (2)\n"
    "      --max-deflection D     tip deflection over length (0.1)\n"
    "      --minimize OBJ         ripple (default), omega or stress\n"
    "      --global               an ISRES search before the local ones\n"
    "      --starts N             local searches (6)\n"
    "      --threads N            threads for the starts (all cores; same result)\n"
    "      --params FILE, --M, --m, --r, --g, --mu and the friction flags\n"
    "                         the platform, as elsewhere\n"
    "  robust design (chance constraints over uncertain model parameters):\n"
    "      --robust               the push must hold under the distributions given\n"
    "                             on model flags (--mu uniform:0.45:0.55, as for uq)\n"
    "                             or by --covariance FILE; the F_mean band replaces the\n"
    "                             nominal force constraint\n"
    "      --p-attached P         P(certified, attached push) >= P (0.99)\n"
    "      --force-quantiles LO:HI  these quantiles of F_mean within F +- tol (0.05:0.95)\n"
    "      --robust-samples N     common random numbers: the same N samples at every\n"
    "                             evaluation (128)\n"
    "      --check-samples N      the achieved values, re-estimated on N fresh samples\n"
    "                             (4096)\n"
    "      --seed S, --covariance FILE, --sampling sobol|mc   as for uq\n"
    "      --json                 print the result as one JSON object\n"
    "      --help                 show this help\n";

enum {
    OPT_FORCE = OPT_COMMAND_FIRST,
    OPT_SETTING_FIRST,
    OPT_GLOBAL = OPT_SETTING_FIRST + 40,
    OPT_THREADS,
    OPT_ROBUST,
    OPT_P_ATTACHED,
    OPT_FORCE_QUANTILES,
    OPT_ROBUST_SAMPLES,
    OPT_CHECK_SAMPLES,
    OPT_SEED,
    OPT_COVARIANCE,
    OPT_SAMPLING
};

int cmd_design(int argc, char **argv)
{
    static struct option opts[64];
    int no = 0;
    static const struct option shared[] = {
        CLI_PLATFORM_OPTIONS,
        {"k", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_k},
        {"b", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_b},
        {"omega", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_OMEGA},
        {"json", no_argument, 0, OPT_JSON},
        {"help", no_argument, 0, OPT_HELP},
        {"force", required_argument, 0, OPT_FORCE},
        {"global", no_argument, 0, OPT_GLOBAL},
        {"threads", required_argument, 0, OPT_THREADS},
        {"robust", no_argument, 0, OPT_ROBUST},
        {"p-attached", required_argument, 0, OPT_P_ATTACHED},
        {"force-quantiles", required_argument, 0, OPT_FORCE_QUANTILES},
        {"robust-samples", required_argument, 0, OPT_ROBUST_SAMPLES},
        {"check-samples", required_argument, 0, OPT_CHECK_SAMPLES},
        {"seed", required_argument, 0, OPT_SEED},
        {"covariance", required_argument, 0, OPT_COVARIANCE},
        {"sampling", required_argument, 0, OPT_SAMPLING}};
    for (size_t i = 0; i < sizeof shared / sizeof shared[0]; ++i)
        opts[no++] = shared[i];
    for (int i = 0; cli_design_keys[i]; ++i)
        if (strcmp(cli_design_keys[i], "global") != 0)
            opts[no++] = (struct option){cli_design_keys[i], required_argument, 0, OPT_SETTING_FIRST + i};
    opts[no] = (struct option){0, 0, 0, 0};

    cli_params cp;
    cli_params_init(&cp);
    vf_design_problem p;
    vf_design_problem_default(&p);
    const long nc = sysconf(_SC_NPROCESSORS_ONLN);
    p.threads = nc > 0 ? (int)nc : 1;
    int json = 0, c, tol_given = 0, robust = 0, robust_flags = 0;
    double force = NAN, p_att = 0.99, q_lo = 0.05, q_hi = 0.95;
    long v, robust_n = 128, check_n = 4096;
    unsigned long long seed = 1;
    vf_sampling how = VF_SAMPLING_SOBOL;
    static uq_inputs u;
    uq_inputs_init(&u, VF_PARAM_PLATFORM, "design chooses k, b and omega; only the platform's "
                                          "parameters (M, m, r, g, friction) can be uncertain");
    while ((c = cli_getopt(argc, argv, opts, "design")) != -1) {
        const int ax = uq_axis_of_option(c);
        if (ax >= 0 && uq_is_distribution(optarg)) {
            char origin[64];
            snprintf(origin, sizeof origin, "--%s", vf_study_axis_name(ax));
            if (uq_inputs_add(&u, ax, optarg, origin) != 0)
                return EXIT_BAD_INPUT;
            robust_flags = 1;
            continue;
        }
        if (c >= OPT_ROBUST && c <= OPT_SAMPLING) {
            char *e;
            switch (c) {
            case OPT_ROBUST: robust = 1; break;
            case OPT_P_ATTACHED:
                if (cli_flag_double("p-attached", optarg, &p_att) != 0)
                    return EXIT_BAD_INPUT;
                if (!(p_att > 0.0 && p_att < 1.0)) {
                    cli_error("--p-attached: must be in (0, 1), got %s", optarg);
                    return EXIT_BAD_INPUT;
                }
                break;
            case OPT_FORCE_QUANTILES: {
                const char *colon = strchr(optarg, ':');
                char a[64];
                if (!colon || (size_t)(colon - optarg) >= sizeof a) {
                    cli_error("--force-quantiles: '%s' is not LO:HI", optarg);
                    return EXIT_BAD_INPUT;
                }
                memcpy(a, optarg, (size_t)(colon - optarg));
                a[colon - optarg] = '\0';
                if (cli_flag_double("force-quantiles", a, &q_lo) != 0 ||
                    cli_flag_double("force-quantiles", colon + 1, &q_hi) != 0)
                    return EXIT_BAD_INPUT;
                if (!(q_lo >= 0.0 && q_lo < q_hi && q_hi <= 1.0)) {
                    cli_error("--force-quantiles: needs 0 <= LO < HI <= 1, got %s", optarg);
                    return EXIT_BAD_INPUT;
                }
                break;
            }
            case OPT_ROBUST_SAMPLES:
                if (cli_flag_long("robust-samples", optarg, 2, 100000, &robust_n) != 0)
                    return EXIT_BAD_INPUT;
                break;
            case OPT_CHECK_SAMPLES:
                if (cli_flag_long("check-samples", optarg, 1, 10000000, &check_n) != 0)
                    return EXIT_BAD_INPUT;
                break;
            case OPT_SEED:
                seed = strtoull(optarg, &e, 10);
                if (e == optarg || *e || optarg[0] == '-') {
                    cli_error("--seed: '%s' is not an integer in [0, 2^64)", optarg);
                    return EXIT_BAD_INPUT;
                }
                break;
            case OPT_COVARIANCE: u.cov_path = optarg; break;
            default:
                if (strcmp(optarg, "sobol") == 0)
                    how = VF_SAMPLING_SOBOL;
                else if (strcmp(optarg, "mc") == 0)
                    how = VF_SAMPLING_MC;
                else {
                    cli_error("--sampling: '%s' is not sobol or mc", optarg);
                    return EXIT_BAD_INPUT;
                }
            }
            if (c != OPT_ROBUST)
                robust_flags = 1;
            continue;
        }
        if (c == OPT_PARAM_FIRST + VF_PARAM_k || c == OPT_PARAM_FIRST + VF_PARAM_b ||
            c == OPT_PARAM_FIRST + VF_PARAM_OMEGA) {
            cli_error("--%s: design chooses it (give --%s-range instead)",
                      vf_param_name((vf_param_field)(c - OPT_PARAM_FIRST)),
                      c == OPT_PARAM_FIRST + VF_PARAM_k ? "thickness/length/width" :
                      c == OPT_PARAM_FIRST + VF_PARAM_b ? "b" : "omega");
            return EXIT_BAD_INPUT;
        }
        const int h = cli_common_option(&cp, c, optarg, &json, help);
        if (h == CLI_EXIT_HELP)
            return 0;
        if (h == CLI_EXIT_BAD)
            return EXIT_BAD_INPUT;
        if (h == CLI_HANDLED)
            continue;
        if (c == OPT_FORCE) {
            if (cli_flag_double("force", optarg, &force) != 0)
                return EXIT_BAD_INPUT;
            if (!(force > 0.0)) {
                cli_error("--force: must be > 0 N, got %s", optarg);
                return EXIT_BAD_INPUT;
            }
        } else if (c == OPT_GLOBAL) {
            p.global = 1;
        } else if (c == OPT_THREADS) {
            if (cli_flag_long("threads", optarg, 1, 4096, &v) != 0)
                return EXIT_BAD_INPUT;
            p.threads = (int)v;
        } else if (c >= OPT_SETTING_FIRST && c < OPT_GLOBAL) {
            const char *name = cli_design_keys[c - OPT_SETTING_FIRST];
            char err[400];
            if (cli_design_set(&p, name, optarg, err, sizeof err) != 0) {
                cli_error("--%s: %s", name, err);
                return EXIT_BAD_INPUT;
            }
            tol_given |= strcmp(name, "force-tol") == 0;
        } else {
            return EXIT_BAD_INPUT;
        }
    }
    if (cli_no_positionals(argc, argv, "design") != 0)
        return EXIT_BAD_INPUT;
    if (isnan(force)) {
        cli_error("missing required flag --force");
        return EXIT_BAD_INPUT;
    }
    const unsigned mask = VF_PARAM_BIT(VF_PARAM_M) | VF_PARAM_BIT(VF_PARAM_m) |
                          VF_PARAM_BIT(VF_PARAM_r) | VF_PARAM_FRICTION |
                          VF_PARAM_BIT(VF_PARAM_g);
    if (cli_params_finish(&cp, mask) != 0 || cli_require_friction(&cp) != 0)
        return EXIT_BAD_INPUT;
    p.params = cp.p;
    p.force_n = force;
    if (!tol_given)
        p.force_tol_n = 0.01 * force;
    if (robust_flags && !robust) {
        cli_error("design: distributions and robust settings need --robust");
        return EXIT_BAD_INPUT;
    }
    vf_design_robust rb;
    double *rx = NULL;
    if (robust) {
        const int urc = uq_inputs_finish(&u);
        if (urc != 0)
            return urc;
        const int d = vf_uq_dim(&u.set);
        rx = malloc((size_t)robust_n * (size_t)d * sizeof *rx);
        if (!rx) {
            cli_error_io("design: out of memory");
            return EXIT_RUNTIME;
        }
        for (long j = 0; j < robust_n; ++j)
            uq_point(&u, how, seed, (uint64_t)j, rx + j * d);
        rb.n = robust_n;
        rb.d = d;
        for (int i = 0; i < d; ++i)
            rb.id[i] = u.set.id[i];
        rb.x = rx;
        rb.p_attached = p_att;
        rb.q_lo = q_lo;
        rb.q_hi = q_hi;
        p.robust = &rb;
    }
    const char *what;
    char msg[300];
    if (vf_design_check(&p, &what, msg, sizeof msg) != VF_OK) {
        cli_error("--%s: %s", what, msg);
        free(rx);
        return EXIT_BAD_INPUT;
    }
    vf_design_result r;
    const vf_status st = vf_design_solve(&p, &r);
    free(rx);
    if (st != VF_OK && st != VF_ERR_INFEASIBLE) {
        cli_error("design: %s (%s)", vf_status_message(st), vf_status_str(st));
        return cli_exit_for(st);
    }
    /* the achieved probabilities on fresh samples (another seed, more of them) */
    uq_check ck;
    const double lv[5] = {q_lo, 0.05, 0.5, 0.95, q_hi};
    char shown[1400] = "";
    if (robust) {
        vf_params at = p.params;
        at.k_n_per_m = r.k_n_per_m;
        at.b_n_s_per_m = r.b_n_s_per_m;
        at.omega_rad_s = r.omega_rad_s;
        const int crc = uq_check_design(&u, &at, check_n, how, seed ^ 0x9e3779b97f4a7c15ull,
                                        p.threads, lv, 5, &ck);
        if (crc != 0)
            return crc;
        uq_inputs_describe(&u, shown, sizeof shown, 0);
    }
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", vf_status_str(st));
        cli_json_str(&j, "objective", vf_objective_str(p.objective));
        cli_json_num(&j, "k_n_per_m", r.k_n_per_m);
        cli_json_num(&j, "b_n_s_per_m", r.b_n_s_per_m);
        cli_json_num(&j, "omega_rad_s", r.omega_rad_s);
        cli_json_num(&j, "thickness_m", r.thickness_m);
        cli_json_num(&j, "length_m", r.length_m);
        cli_json_num(&j, "width_m", r.width_m);
        cli_json_str(&j, "steady_status", vf_status_str(r.state.status));
        cli_json_steady_fields(&j, &r.state);
        cli_json_num(&j, "k_c_n_per_m", r.k_c_n_per_m);
        cli_json_num(&j, "stress_pa", r.stress_pa);
        cli_json_num(&j, "safety_factor", r.safety_factor);
        cli_json_num(&j, "deflection_m", r.deflection_m);
        cli_json_str(&j, "active_constraints", r.active);
        cli_json_str(&j, "violated_constraint", r.violated);
        cli_json_str(&j, "nlopt_result", r.nlopt_result_str);
        cli_json_int(&j, "evaluations", r.evaluations);
        cli_json_str(&j, "cycle_shape", r.state.cycle_shape);
        if (robust) {
            cli_json_key(&j, "robust");
            cli_json o;
            cli_json_begin(&o, stdout);
            cli_json_str(&o, "uncertain", shown);
            cli_json_num(&o, "p_attached_required", p_att);
            cli_json_key(&o, "force_quantiles_required");
            printf("[%.17g, %.17g]", q_lo, q_hi);
            cli_json_int(&o, "robust_samples", robust_n);
            cli_json_num(&o, "p_attached_constraint", r.constraint[6]);
            cli_json_num(&o, "force_quantiles_constraint", r.constraint[7]);
            cli_json_int(&o, "check_samples", ck.n);
            cli_json_num(&o, "p_attached", ck.p_attached);
            cli_json_key(&o, "p_attached_ci");
            printf("[%.17g, %.17g]", ck.lo, ck.hi);
            cli_json_num(&o, "force_mean_q_lo_n", ck.q[0]);
            cli_json_num(&o, "force_mean_q_hi_n", ck.q[4]);
            cli_json_num(&o, "force_mean_p05_n", ck.q[1]);
            cli_json_num(&o, "force_mean_p50_n", ck.q[2]);
            cli_json_num(&o, "force_mean_p95_n", ck.q[3]);
            fputc('}', stdout);
        }
        cli_json_model(&j, &p.params);
        cli_json_end(&j);
    } else {
        printf("design for %.6g N +- %.3g N (minimize %s): %s%s%s\n", force, p.force_tol_n,
               vf_objective_str(p.objective), vf_status_str(st),
               st == VF_OK ? "" : " - no design meets every constraint; closest found, failing: ",
               st == VF_OK ? "" : r.violated);
        printf("  manipulator     k = %.6g N/m (from the flexure), b = %.6g N s/m\n", r.k_n_per_m,
               r.b_n_s_per_m);
        printf("  motor speed     omega = %.8g rad/s\n", r.omega_rad_s);
        printf("  flexure         t = %.4g um, l = %.4g mm, B = %.4g mm (E = %.3g Pa)\n",
               1e6 * r.thickness_m, 1e3 * r.length_m, 1e3 * r.width_m, p.E_pa);
        printf("  steady push     %s: mean %.6g N, min / max %.6g / %.6g N, ripple %.4g %%, "
               "cycle %s\n",
               vf_status_str(r.state.status), r.state.force_mean_n, r.state.force_min_n,
               r.state.force_max_n, 100.0 * r.state.ripple,
               r.state.cycle_shape[0] ? r.state.cycle_shape : "-");
        printf("  attachment      k_c = %.6g N/m at this speed and damping: k / k_c = %.4g "
               "(required <= %.4g)\n",
               r.k_c_n_per_m, r.k_n_per_m / r.k_c_n_per_m, 1.0 - p.margin);
        printf("  flexure stress  %.4g Pa at F_max, safety factor %.4g (required %.4g)\n",
               r.stress_pa, r.safety_factor, p.safety);
        printf("  tip deflection  %.4g m = %.3g %% of l (limit %.3g %%)\n", r.deflection_m,
               100.0 * r.deflection_m / r.length_m, 100.0 * p.max_deflection);
        printf("  at their limit  %s\n", r.active[0] ? r.active : "(none)");
        printf("  NLopt           %s, %ld evaluations over %d start%s%s\n", r.nlopt_result_str,
               r.evaluations, p.starts, p.starts > 1 ? "s" : "", p.global ? " and ISRES" : "");
        if (robust) {
            printf("  robust          under %s: %ld common samples at every evaluation\n", shown,
                   robust_n);
            printf("                  required P(attached) >= %.4g, F_mean quantiles %.3g..%.3g in "
                   "[%.6g, %.6g] N\n",
                   p_att, q_lo, q_hi, force - p.force_tol_n, force + p.force_tol_n);
            printf("  achieved        on %ld fresh samples: P(attached) = %.6g, 95 %% Wilson "
                   "[%.6g, %.6g]; F_mean %.3g..%.3g quantiles %.6g..%.6g N (median %.6g)\n",
                   ck.n, ck.p_attached, ck.lo, ck.hi, q_lo, q_hi, ck.q[0], ck.q[4], ck.q[2]);
        }
    }
    return st == VF_OK ? 0 : EXIT_NOT_OK;
}
