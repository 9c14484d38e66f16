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

enum {
    OPT_FORCE = OPT_COMMAND_FIRST,
    OPT_GLOBAL,
    OPT_THREADS,
    OPT_ROBUST,
    OPT_P_ATTACHED,
    OPT_FORCE_QUANTILES,
    OPT_ROBUST_SAMPLES,
    OPT_CHECK_SAMPLES,
    OPT_SEED,
    OPT_COVARIANCE,
    OPT_SAMPLING,
    OPT_SETTING_FIRST /* + index in cli_design_keys */
};

#define NSETTINGS 15

/* The flags: --force, --global, --threads and the design settings of
 * design_opts.h (one name for the flag and the study file's key), each
 * with the default the problem really has (vf_design_problem_default). */
static char help_text[NSETTINGS][160];
static cli_flag design_flags[NSETTINGS + 12];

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
    /* robust design: chance constraints over uncertain model parameters */
    design_flags[n++] = (cli_flag){"robust", OPT_ROBUST, NULL, NULL,
                                   "robust design: the push must hold under the distributions "
                                   "given on model flags (--mu uniform:0.45:0.55, as for uq) or "
                                   "by --covariance FILE; the F_mean band replaces the nominal "
                                   "force constraint"};
    design_flags[n++] = (cli_flag){"p-attached", OPT_P_ATTACHED, "P", "",
                                   "with --robust: P(certified, attached push) >= P (default "
                                   "0.99)"};
    design_flags[n++] = (cli_flag){"force-quantiles", OPT_FORCE_QUANTILES, "LO:HI", NULL,
                                   "with --robust: these quantiles of F_mean within F +- tol "
                                   "(default 0.05:0.95)"};
    design_flags[n++] = (cli_flag){"robust-samples", OPT_ROBUST_SAMPLES, "N", NULL,
                                   "with --robust: common random numbers, the same N samples at "
                                   "every evaluation (default 128)"};
    design_flags[n++] = (cli_flag){"check-samples", OPT_CHECK_SAMPLES, "N", NULL,
                                   "with --robust: the achieved values, re-estimated on N fresh "
                                   "samples (default 4096)"};
    design_flags[n++] = (cli_flag){"seed", OPT_SEED, "S", NULL,
                                   "with --robust: the scramble or the random numbers (default 1)"};
    design_flags[n++] = (cli_flag){"covariance", OPT_COVARIANCE, "FILE", NULL,
                                   "with --robust: jointly normal platform parameters from "
                                   "`vibroforce fit --out FILE`, as for uq"};
    design_flags[n++] = (cli_flag){"sampling", OPT_SAMPLING, "S", NULL,
                                   "with --robust: sobol (the default) or mc, as for uq"};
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
    .model_text = 1,
};

typedef struct {
    vf_design_problem *p;
    double force;
    int tol_given;
    /* --robust and its settings */
    uq_inputs *u;
    int robust, robust_flags;
    double p_att, q_lo, q_hi;
    long robust_n, check_n;
    unsigned long long seed;
    vf_sampling how;
} design_args;

/* --robust and its settings; 1 if code is none of them */
static int robust_flag(design_args *a, int code, const char *arg, double v)
{
    char *e;
    switch (code) {
    case OPT_ROBUST:
        a->robust = 1;
        return 0;
    case OPT_P_ATTACHED:
        if (!(v > 0.0 && v < 1.0)) {
            cli_error("--p-attached: must be in (0, 1), got %s", arg);
            return -1;
        }
        a->p_att = v;
        break;
    case OPT_FORCE_QUANTILES: {
        const char *colon = strchr(arg, ':');
        char lo[64];
        if (!colon || (size_t)(colon - arg) >= sizeof lo) {
            cli_error("--force-quantiles: '%s' is not LO:HI", arg);
            return -1;
        }
        memcpy(lo, arg, (size_t)(colon - arg));
        lo[colon - arg] = '\0';
        if (cli_flag_double("force-quantiles", lo, &a->q_lo) != 0 ||
            cli_flag_double("force-quantiles", colon + 1, &a->q_hi) != 0)
            return -1;
        if (!(a->q_lo >= 0.0 && a->q_lo < a->q_hi && a->q_hi <= 1.0)) {
            cli_error("--force-quantiles: needs 0 <= LO < HI <= 1, got %s", arg);
            return -1;
        }
        break;
    }
    case OPT_ROBUST_SAMPLES:
        if (cli_flag_long("robust-samples", arg, 2, 100000, &a->robust_n) != 0)
            return -1;
        break;
    case OPT_CHECK_SAMPLES:
        if (cli_flag_long("check-samples", arg, 1, 10000000, &a->check_n) != 0)
            return -1;
        break;
    case OPT_SEED:
        a->seed = strtoull(arg, &e, 10);
        if (e == arg || *e || arg[0] == '-') {
            cli_error("--seed: '%s' is not an integer in [0, 2^64)", arg);
            return -1;
        }
        break;
    case OPT_COVARIANCE:
        a->u->cov_path = arg;
        break;
    case OPT_SAMPLING:
        if (strcmp(arg, "sobol") == 0)
            a->how = VF_SAMPLING_SOBOL;
        else if (strcmp(arg, "mc") == 0)
            a->how = VF_SAMPLING_MC;
        else {
            cli_error("--sampling: '%s' is not sobol or mc", arg);
            return -1;
        }
        break;
    default:
        return 1;
    }
    a->robust_flags = 1;
    return 0;
}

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
    if (code >= CLI_CODE_TEXT) { /* a distribution makes the design robust */
        const int r = uq_inputs_flag(a->u, cli_model_flag_name(code - CLI_CODE_TEXT), arg);
        if (r == 0)
            a->robust_flags = 1;
        return r;
    }
    const int rr = robust_flag(a, code, arg, v);
    if (rr <= 0)
        return rr;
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

/* ---- the command --------------------------------------------------------- */

#define GO_ON (-1) /* a step's return when the command carries on (else: the exit code) */

/* the defaults, the flags and the model into a and its problem; GO_ON or the exit code */
static int parse_design(int argc, char **argv, design_args *a, int *json)
{
    vf_design_problem *p = a->p;
    cli_params cp;
    cli_params_init(&cp);
    vf_design_problem_default(p);
    build_flags(p);
    const long nc = sysconf(_SC_NPROCESSORS_ONLN);
    p->threads = nc > 0 ? (int)nc : 1;
    uq_inputs_init(a->u, VF_PARAM_PLATFORM, "design chooses k, b and omega; only the platform's "
                                            "parameters (M, m, r, g, friction) can be uncertain");
    const int pr = cli_parse(&design_cmd, argc, argv, &cp, json, design_flag, a);
    if (pr != CLI_PARSE_OK)
        return pr == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    if (isnan(a->force)) {
        cli_error("missing required flag --force");
        return EXIT_BAD_INPUT;
    }
    if (cli_params_finish(&cp, VF_PARAM_PLATFORM) != 0 || cli_require_friction(&cp) != 0)
        return EXIT_BAD_INPUT;
    p->params = cp.p;
    p->force_n = a->force;
    if (!a->tol_given)
        p->force_tol_n = 0.01 * a->force;
    if (a->robust_flags && !a->robust) {
        cli_error("design: distributions and robust settings need --robust");
        return EXIT_BAD_INPUT;
    }
    return GO_ON;
}

/* --robust's common random numbers into rb (*rx: their values, the caller frees them) */
static int robust_samples(const design_args *a, vf_design_robust *rb, double **rx)
{
    uq_inputs *u = a->u;
    const int urc = uq_inputs_finish(u);
    if (urc != 0)
        return urc;
    const int d = vf_uq_dim(&u->set);
    double *x = malloc((size_t)a->robust_n * (size_t)d * sizeof *x);
    if (!x) {
        cli_error_io("design: out of memory");
        return EXIT_RUNTIME;
    }
    for (long j = 0; j < a->robust_n; ++j)
        uq_point(u, a->how, a->seed, (uint64_t)j, x + j * d);
    rb->n = a->robust_n;
    rb->d = d;
    for (int i = 0; i < d; ++i)
        rb->id[i] = u->set.id[i];
    rb->x = x;
    rb->p_attached = a->p_att;
    rb->q_lo = a->q_lo;
    rb->q_hi = a->q_hi;
    *rx = x;
    return GO_ON;
}

/* the problem (with --robust, its samples) checked and solved; GO_ON or the exit code */
static int solve_design(const design_args *a, vf_design_result *r, vf_status *st)
{
    vf_design_problem *p = a->p;
    vf_design_robust rb;
    double *rx = NULL;
    if (a->robust) {
        const int rrc = robust_samples(a, &rb, &rx);
        if (rrc != GO_ON)
            return rrc;
        p->robust = &rb;
    }
    vf_error e;
    if (vf_design_check(p, &e) != VF_OK) {
        cli_error("--%s: %s", e.name, e.message);
        free(rx);
        p->robust = NULL;
        return EXIT_BAD_INPUT;
    }
    *st = vf_design_solve(p, r);
    free(rx);
    p->robust = NULL;
    if (*st != VF_OK && *st != VF_ERR_INFEASIBLE) {
        cli_error("design: %s (%s)", vf_status_message(*st), vf_status_str(*st));
        return cli_exit_for(*st);
    }
    return GO_ON;
}

/* --robust: the achieved values into *ck, the uncertain inputs for people into shown */
static int check_robust(const design_args *a, const vf_design_result *r, uq_check *ck,
                        char *shown, size_t n)
{
    /* the achieved probabilities on fresh samples (another seed, more of them) */
    const double lv[5] = {a->q_lo, 0.05, 0.5, 0.95, a->q_hi};
    vf_params at = a->p->params;
    at.k_n_per_m = r->k_n_per_m;
    at.b_n_s_per_m = r->b_n_s_per_m;
    at.omega_rad_s = r->omega_rad_s;
    const int crc = uq_check_design(a->u, &at, a->check_n, a->how, a->seed ^ 0x9e3779b97f4a7c15ull,
                                    a->p->threads, lv, 5, ck);
    if (crc != 0)
        return crc;
    uq_inputs_describe(a->u, shown, n, 0);
    return GO_ON;
}

/* the "robust" member of the JSON object: what was required and achieved */
static void json_robust(const design_args *a, const vf_design_result *r, const uq_check *ck,
                        const char *shown)
{
    cli_json o;
    cli_json_begin(&o, stdout);
    cli_json_str(&o, "uncertain", shown);
    cli_json_num(&o, "p_attached_required", a->p_att);
    cli_json_key(&o, "force_quantiles_required");
    printf("[%.17g, %.17g]", a->q_lo, a->q_hi);
    cli_json_int(&o, "robust_samples", a->robust_n);
    cli_json_num(&o, "p_attached_constraint", r->constraint[6]);
    cli_json_num(&o, "force_quantiles_constraint", r->constraint[7]);
    cli_json_int(&o, "check_samples", ck->n);
    cli_json_num(&o, "p_attached", ck->p_attached);
    cli_json_key(&o, "p_attached_ci");
    printf("[%.17g, %.17g]", ck->lo, ck->hi);
    cli_json_num(&o, "force_mean_q_lo_n", ck->q[0]);
    cli_json_num(&o, "force_mean_q_hi_n", ck->q[4]);
    cli_json_num(&o, "force_mean_p05_n", ck->q[1]);
    cli_json_num(&o, "force_mean_p50_n", ck->q[2]);
    cli_json_num(&o, "force_mean_p95_n", ck->q[3]);
    fputc('}', stdout);
}

/* the design as one JSON object (ck and shown: with --robust) */
static void print_design_json(const design_args *a, const vf_design_result *r, vf_status st,
                              const uq_check *ck, const char *shown)
{
    const vf_design_problem *p = a->p;
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_str(&j, "status", vf_status_str(st));
    cli_json_str(&j, "objective", vf_objective_str(p->objective));
    cli_json_num(&j, "k_n_per_m", r->k_n_per_m);
    cli_json_num(&j, "b_n_s_per_m", r->b_n_s_per_m);
    cli_json_num(&j, "omega_rad_s", r->omega_rad_s);
    cli_json_num(&j, "thickness_m", r->thickness_m);
    cli_json_num(&j, "length_m", r->length_m);
    cli_json_num(&j, "width_m", r->width_m);
    cli_json_str(&j, "steady_status", vf_status_str(r->state.status));
    cli_json_steady_fields(&j, &r->state);
    cli_json_num(&j, "k_c_n_per_m", r->k_c_n_per_m);
    cli_json_num(&j, "stress_pa", r->stress_pa);
    cli_json_num(&j, "safety_factor", r->safety_factor);
    cli_json_num(&j, "deflection_m", r->deflection_m);
    cli_json_str(&j, "active_constraints", r->active);
    cli_json_str(&j, "violated_constraint", r->violated);
    cli_json_str(&j, "violated_constraints", r->violated_all);
    cli_json_str(&j, "nlopt_result", r->nlopt_result_str);
    cli_json_int(&j, "evaluations", r->evaluations);
    cli_json_str(&j, "cycle_shape", r->state.cycle_shape);
    if (a->robust) {
        cli_json_key(&j, "robust");
        json_robust(a, r, ck, shown);
    }
    vf_params used = p->params; /* the design's k, b and omega */
    used.k_n_per_m = r->k_n_per_m;
    used.b_n_s_per_m = r->b_n_s_per_m;
    used.omega_rad_s = r->omega_rad_s;
    cli_json_model(&j, &used);
    cli_json_end(&j);
}

/* the text lines of --robust: what was required and achieved */
static void print_robust_text(const design_args *a, const uq_check *ck, const char *shown)
{
    const vf_design_problem *p = a->p;
    printf("  robust          under %s: %ld common samples at every evaluation\n", shown,
           a->robust_n);
    printf("                  required P(attached) >= %.4g, F_mean quantiles %.3g..%.3g in "
           "[%.6g, %.6g] N\n",
           a->p_att, a->q_lo, a->q_hi, a->force - p->force_tol_n, a->force + p->force_tol_n);
    printf("  achieved        on %ld fresh samples: P(attached) = %.6g, 95 %% Wilson "
           "[%.6g, %.6g]; F_mean %.3g..%.3g quantiles %.6g..%.6g N (median %.6g)\n",
           ck->n, ck->p_attached, ck->lo, ck->hi, a->q_lo, a->q_hi, ck->q[0], ck->q[4], ck->q[2]);
}

/* the design for people (ck and shown: with --robust) */
static void print_design_text(const design_args *a, const vf_design_result *r, vf_status st,
                              const uq_check *ck, const char *shown)
{
    const vf_design_problem *p = a->p;
    printf("design for %.6g N +- %.3g N (minimize %s): %s%s%s\n", a->force, p->force_tol_n,
           vf_objective_str(p->objective), vf_status_str(st),
           st == VF_OK ? "" : " - no design meets every constraint; closest found, failing: ",
           st == VF_OK ? "" : r->violated_all);
    printf("  manipulator     k = %.6g N/m (from the flexure), b = %.6g N s/m\n", r->k_n_per_m,
           r->b_n_s_per_m);
    printf("  motor speed     omega = %.8g rad/s (%.6g rpm)\n", r->omega_rad_s,
           cli_rpm(r->omega_rad_s));
    printf("  flexure         t = %.4g um, l = %.4g mm, B = %.4g mm (E = %.3g Pa)\n",
           1e6 * r->thickness_m, 1e3 * r->length_m, 1e3 * r->width_m, p->E_pa);
    printf("  steady push     %s: mean %.6g N, min / max %.6g / %.6g N, ripple %.4g %%, "
           "cycle %s\n",
           vf_status_str(r->state.status), r->state.force_mean_n, r->state.force_min_n,
           r->state.force_max_n, 100.0 * r->state.ripple,
           r->state.cycle_shape[0] ? r->state.cycle_shape : "-");
    printf("  attachment      k_c = %.6g N/m at this speed and damping: k / k_c = %.4g "
           "(required <= %.4g)\n",
           r->k_c_n_per_m, r->k_n_per_m / r->k_c_n_per_m, 1.0 - p->margin);
    printf("  flexure stress  %.4g Pa at F_max, safety factor %.4g (required %.4g)\n",
           r->stress_pa, r->safety_factor, p->safety);
    printf("  tip deflection  %.4g m = %.3g %% of l (limit %.3g %%)\n", r->deflection_m,
           100.0 * r->deflection_m / r->length_m, 100.0 * p->max_deflection);
    printf("  at their limit  %s\n", r->active[0] ? r->active : "(none)");
    printf("  NLopt           %s, %ld evaluations over %d start%s%s\n", r->nlopt_result_str,
           r->evaluations, p->starts, p->starts > 1 ? "s" : "", p->global ? " and ISRES" : "");
    if (a->robust)
        print_robust_text(a, ck, shown);
}

int cmd_design(int argc, char **argv)
{
    vf_design_problem p;
    static uq_inputs u;
    design_args a = {.p = &p, .force = NAN, .u = &u, .p_att = 0.99, .q_lo = 0.05, .q_hi = 0.95,
                     .robust_n = 128, .check_n = 4096, .seed = 1, .how = VF_SAMPLING_SOBOL};
    int json = 0;
    int rc = parse_design(argc, argv, &a, &json);
    if (rc != GO_ON)
        return rc;
    vf_design_result r;
    vf_status st;
    if ((rc = solve_design(&a, &r, &st)) != GO_ON)
        return rc;
    uq_check ck;
    char shown[1400] = "";
    if (a.robust && (rc = check_robust(&a, &r, &ck, shown, sizeof shown)) != GO_ON)
        return rc;
    if (json)
        print_design_json(&a, &r, st, &ck, shown);
    else
        print_design_text(&a, &r, st, &ck, shown);
    return st == VF_OK ? 0 : EXIT_NOT_OK;
}
