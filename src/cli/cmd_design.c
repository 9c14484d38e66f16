/* cmd_design.c - `vibroforce design`: the manipulator, flexure and speed
 * for a target mean force under ripple, attachment, stress and deflection
 * constraints (design.h), optimised by NLopt. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "design_opts.h"
#include "steady_out.h"

enum {
    OPT_FORCE = OPT_COMMAND_FIRST,
    OPT_GLOBAL,
    OPT_THREADS,
    OPT_SETTING_FIRST /* + index in cli_design_keys */
};

#define NSETTINGS 15

/* The flags: --force, --global, --threads and the design settings of
 * design_opts.h (one name for the flag and the study file's key), each
 * with the default the problem really has (vf_design_problem_default). */
static char help_text[NSETTINGS][160];
static cli_flag design_flags[NSETTINGS + 4];

static const char *setting_unit(const char *name)
{
    if (!strcmp(name, "force-tol"))
        return "N";
    if (!strcmp(name, "E") || !strcmp(name, "yield"))
        return "Pa";
    if (!strcmp(name, "max-ripple") || !strcmp(name, "margin") || !strcmp(name, "safety") ||
        !strcmp(name, "max-deflection"))
        return "";
    return NULL; /* ranges, minimize, starts: text */
}

static void build_flags(const vf_design_problem *d)
{
    int n = 0;
    design_flags[n++] = (cli_flag){"force", OPT_FORCE, "F", "N", "target mean force (required)"};
    for (int i = 0; cli_design_keys[i] && i < NSETTINGS; ++i) {
        const char *k = cli_design_keys[i];
        char *h = help_text[i];
        const size_t hn = sizeof help_text[i];
        const char *arg = "X";
        if (!strcmp(k, "global"))
            continue;
        if (!strcmp(k, "force-tol"))
            snprintf(h, hn, "allowed |F_mean - F| (default 1 %% of F)"), arg = "N";
        else if (!strcmp(k, "max-ripple"))
            snprintf(h, hn, "(F_max - F_min) / F_mean, dimensionless (default %g)", d->max_ripple),
                arg = "R";
        else if (!strcmp(k, "margin"))
            snprintf(h, hn, "in [0, 1): k <= (1 - M) k_c (default %g)", d->margin), arg = "M";
        else if (!strcmp(k, "omega-range"))
            snprintf(h, hn, "rad/s or rpm (default: the onset to 0.99 lift-off)"), arg = "LO:HI";
        else if (!strcmp(k, "b-range"))
            snprintf(h, hn, "N s/m (default %g:%g)", d->b_lo, d->b_hi), arg = "LO:HI";
        else if (!strcmp(k, "thickness-range"))
            snprintf(h, hn, "m or um, mm (default %g:%g)", d->t_lo, d->t_hi), arg = "LO:HI";
        else if (!strcmp(k, "length-range"))
            snprintf(h, hn, "m or mm (default %g:%g)", d->len_lo, d->len_hi), arg = "LO:HI";
        else if (!strcmp(k, "width-range"))
            snprintf(h, hn, "m or mm (default %g:%g); a single value V fixes a variable",
                     d->width_lo, d->width_hi), arg = "LO:HI";
        else if (!strcmp(k, "E"))
            snprintf(h, hn, "Young's modulus (default %g, aluminium)", d->E_pa), arg = "PA";
        else if (!strcmp(k, "yield"))
            snprintf(h, hn, "yield strength (default %g)", d->yield_pa), arg = "PA";
        else if (!strcmp(k, "safety"))
            snprintf(h, hn, "required yield / stress (default %g)", d->safety), arg = "S";
        else if (!strcmp(k, "max-deflection"))
            snprintf(h, hn, "tip deflection over length (default %g)", d->max_deflection),
                arg = "D";
        else if (!strcmp(k, "minimize"))
            snprintf(h, hn, "ripple (default), omega or stress"), arg = "OBJ";
        else if (!strcmp(k, "starts"))
            snprintf(h, hn, "local searches (default %d)", d->starts), arg = "N";
        else
            snprintf(h, hn, "see the README");
        design_flags[n++] = (cli_flag){k, OPT_SETTING_FIRST + i, arg, setting_unit(k), h};
    }
    design_flags[n++] = (cli_flag){"global", OPT_GLOBAL, NULL, NULL,
                                   "an ISRES search before the local ones"};
    design_flags[n++] = (cli_flag){"threads", OPT_THREADS, "N", NULL,
                                   "threads for the starts (default: all cores; same result)"};
    design_flags[n] = (cli_flag){0};
}

static cli_command design_cmd = {
    .name = "design",
    .usage =
        "Usage: vibroforce design --force F [OPTION]...\n"
        "Choose damping b, an aluminium flexure (thickness t, length l, width B; its\n"
        "stiffness k = E B t^3 / (4 l^3), eq 35) and the motor speed so that the\n"
        "certified steady push has mean force F +- tol, and\n"
        "  ripple <= max-ripple, k <= (1 - margin) k_c at that speed,\n"
        "  6 F_max l / (B t^2) * safety <= yield, tip deflection <= max-deflection * l.\n"
        "NLopt's COBYLA from several starts (ISRES first with --global).\n",
    .flags = design_flags,
    .params = VF_PARAM_PLATFORM,
    .refused = (const cli_refusal[]){
        {"k", "design chooses it, from the flexure (give --thickness-range, --length-range, "
              "--width-range instead)"},
        {"b", "design chooses it (give --b-range instead)"},
        {"omega", "design chooses it (give --omega-range instead)"},
        {0, 0}},
    .params_file = 1,
    .json = 1,
};

typedef struct {
    vf_design_problem *p;
    double force;
    int tol_given;
} design_args;

/* a range flag: each end may carry a unit */
static int set_range(vf_design_problem *p, const char *name, const char *arg, char *err, size_t n)
{
    const char *si = !strcmp(name, "omega-range") ? "rad/s" : !strcmp(name, "b-range") ? "N s/m"
                                                                                       : "m";
    char buf[200], lo_s[100];
    const char *colon = strchr(arg, ':');
    double lo, hi;
    if (strlen(arg) >= sizeof lo_s || (colon && strchr(colon + 1, ':')))
        return cli_design_set(p, name, arg, err, n);
    if (!colon) {
        if (cli_parse_double(arg, &lo, err, n) == 0)
            return cli_design_set(p, name, arg, err, n);
        if (cli_parse_quantity(arg, si, &lo, err, n) != 0)
            return -1;
        snprintf(buf, sizeof buf, "%.17g", lo);
        return cli_design_set(p, name, buf, err, n);
    }
    memcpy(lo_s, arg, (size_t)(colon - arg));
    lo_s[colon - arg] = '\0';
    if (!lo_s[0] || !colon[1] ||
        (cli_parse_double(lo_s, &lo, err, n) == 0 && cli_parse_double(colon + 1, &hi, err, n) == 0))
        return cli_design_set(p, name, arg, err, n); /* plain numbers: its own messages */
    if (cli_parse_quantity(lo_s, si, &lo, err, n) != 0 ||
        cli_parse_quantity(colon + 1, si, &hi, err, n) != 0)
        return -1;
    snprintf(buf, sizeof buf, "%.17g:%.17g", lo, hi);
    return cli_design_set(p, name, buf, err, n);
}

static int design_flag(void *user, int code, const char *arg, double v)
{
    design_args *a = user;
    long n;
    if (code == OPT_FORCE) {
        if (!(v > 0.0)) {
            cli_error("--force: must be > 0 N, got %s", arg);
            return -1;
        }
        a->force = v;
        return 0;
    }
    if (code == OPT_GLOBAL) {
        a->p->global = 1;
        return 0;
    }
    if (code == OPT_THREADS) {
        if (cli_flag_long("threads", arg, 1, 4096, &n) != 0)
            return -1;
        a->p->threads = (int)n;
        return 0;
    }
    const char *name = cli_design_keys[code - OPT_SETTING_FIRST];
    char err[400], num[64];
    int rc;
    if (strstr(name, "-range"))
        rc = set_range(a->p, name, arg, err, sizeof err);
    else if (!isnan(v))
        snprintf(num, sizeof num, "%.17g", v), rc = cli_design_set(a->p, name, num, err, sizeof err);
    else
        rc = cli_design_set(a->p, name, arg, err, sizeof err);
    if (rc != 0) {
        cli_error("--%s: %s", name, err);
        return -1;
    }
    a->tol_given |= strcmp(name, "force-tol") == 0;
    return 0;
}

int cmd_design(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    vf_design_problem p;
    vf_design_problem_default(&p);
    build_flags(&p);
    const long nc = sysconf(_SC_NPROCESSORS_ONLN);
    p.threads = nc > 0 ? (int)nc : 1;
    int json = 0;
    design_args a = {&p, NAN, 0};
    const int pr = cli_parse(&design_cmd, argc, argv, &cp, &json, design_flag, &a);
    if (pr != CLI_PARSE_OK)
        return pr == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    const double force = a.force;
    const int tol_given = a.tol_given;
    if (isnan(force)) {
        cli_error("missing required flag --force");
        return EXIT_BAD_INPUT;
    }
    if (cli_params_finish(&cp, VF_PARAM_PLATFORM) != 0 || cli_require_friction(&cp) != 0)
        return EXIT_BAD_INPUT;
    p.params = cp.p;
    p.force_n = force;
    if (!tol_given)
        p.force_tol_n = 0.01 * force;
    const char *what;
    char msg[300];
    if (vf_design_check(&p, &what, msg, sizeof msg) != VF_OK) {
        cli_error("--%s: %s", what, msg);
        return EXIT_BAD_INPUT;
    }
    vf_design_result r;
    const vf_status st = vf_design_solve(&p, &r);
    if (st != VF_OK && st != VF_ERR_INFEASIBLE) {
        cli_error("design: %s (%s)", vf_status_message(st), vf_status_str(st));
        return cli_exit_for(st);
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
        vf_params used = p.params; /* the design's k, b and omega */
        used.k_n_per_m = r.k_n_per_m;
        used.b_n_s_per_m = r.b_n_s_per_m;
        used.omega_rad_s = r.omega_rad_s;
        cli_json_model(&j, &used);
        cli_json_end(&j);
    } else {
        printf("design for %.6g N +- %.3g N (minimize %s): %s%s%s\n", force, p.force_tol_n,
               vf_objective_str(p.objective), vf_status_str(st),
               st == VF_OK ? "" : " - no design meets every constraint; closest found, failing: ",
               st == VF_OK ? "" : r.violated);
        printf("  manipulator     k = %.6g N/m (from the flexure), b = %.6g N s/m\n", r.k_n_per_m,
               r.b_n_s_per_m);
        printf("  motor speed     omega = %.8g rad/s (%.6g rpm)\n", r.omega_rad_s,
               cli_rpm(r.omega_rad_s));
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
    }
    return st == VF_OK ? 0 : EXIT_NOT_OK;
}
