/* cli_common.c - shared CLI plumbing (cli.h): messages, strict numbers,
 * the parameter flags and the [platform] / [manipulator] / [object] INI
 * file of MODEL.md section 1, JSON output and exit codes. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <nlopt.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "../../solvers/solvers.h"
#include "ini_file.h"

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("vibroforce: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int cli_parse_double(const char *text, double *out, char *why, size_t n)
{
    if (!text || !*text) {
        snprintf(why, n, "an empty value is not a number");
        return -1;
    }
    char *end;
    errno = 0;
    const double v = strtod(text, &end);
    while (*end == ' ' || *end == '\t')
        ++end;
    if (end == text || *end != '\0') {
        snprintf(why, n, "'%s' is not a number", text);
        return -1;
    }
    if (errno == ERANGE && (v == HUGE_VAL || v == -HUGE_VAL)) {
        snprintf(why, n, "'%s' is out of range for a double", text);
        return -1;
    }
    if (!isfinite(v)) {
        snprintf(why, n, "'%s' is not a finite number", text);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_parse_long(const char *text, long lo, long hi, long *out, char *why,
                   size_t n)
{
    if (!text || !*text) {
        snprintf(why, n, "an empty value is not an integer");
        return -1;
    }
    char *end;
    errno = 0;
    const long v = strtol(text, &end, 10);
    if (end == text || *end != '\0') {
        snprintf(why, n, "'%s' is not an integer", text);
        return -1;
    }
    if (errno == ERANGE || v < lo || v > hi) {
        snprintf(why, n, "'%s' is outside [%ld, %ld]", text, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_flag_double(const char *flag, const char *text, double *out)
{
    char why[300];
    if (cli_parse_double(text, out, why, sizeof why) != 0) {
        cli_error("--%s: %s", flag, why);
        return -1;
    }
    return 0;
}

int cli_flag_long(const char *flag, const char *text, long lo, long hi, long *out)
{
    char why[300];
    if (cli_parse_long(text, lo, hi, out, why, sizeof why) != 0) {
        cli_error("--%s: %s", flag, why);
        return -1;
    }
    return 0;
}

const char cli_params_help[] =
    "Model parameters (SI units; defaults are the paper's Tables I and II):\n"
    "      --params FILE      INI file with [platform] M m r mu g omega,\n"
    "                         [manipulator] k b, [object] mass; flags override it\n"
    "      --M KG             platform mass (0.12)\n"
    "      --m KG             imbalance mass of one of the two motors (0.00021)\n"
    "      --r M              eccentricity (0.00177)\n"
    "      --mu MU            Coulomb coefficient (0.5)\n"
    "      --g M_S2           gravity (9.81)\n"
    "      --k N_PER_M        manipulator stiffness (2.5e6)\n"
    "      --b N_S_PER_M      manipulator damping (200)\n"
    "      --omega RAD_S      motor speed (900)\n"
    "      --object-mass KG   object mass M_O (0.001)\n"
    "      --json             print the result as one JSON object\n"
    "      --help             show this help\n";

void cli_params_init(cli_params *cp)
{
    memset(cp, 0, sizeof *cp);
    vf_params_default(&cp->p);
    for (int i = 0; i < VF_PARAM_COUNT; ++i)
        snprintf(cp->origin[i], sizeof cp->origin[i], "default %s", vf_param_name((vf_param_field)i));
}

int cli_params_option(cli_params *cp, int opt, const char *arg)
{
    if (opt == OPT_PARAMS) {
        cp->params_path = arg;
        return 1;
    }
    if (opt >= OPT_PARAM_FIRST && opt <= OPT_PARAM_LAST) {
        const int f = opt - OPT_PARAM_FIRST;
        double v;
        if (cli_flag_double(vf_param_name((vf_param_field)f), arg, &v) != 0)
            return -1;
        cp->flag_set[f] = 1;
        cp->flag_value[f] = v;
        return 1;
    }
    return 0;
}

static double *field_ptr(vf_params *p, vf_param_field f)
{
    switch (f) {
    case VF_PARAM_M: return &p->M_kg;
    case VF_PARAM_m: return &p->m_kg;
    case VF_PARAM_r: return &p->r_m;
    case VF_PARAM_mu: return &p->mu;
    case VF_PARAM_g: return &p->g_m_s2;
    case VF_PARAM_k: return &p->k_n_per_m;
    case VF_PARAM_b: return &p->b_n_s_per_m;
    case VF_PARAM_OBJECT_MASS: return &p->object_mass_kg;
    case VF_PARAM_OMEGA: return &p->omega_rad_s;
    default: return NULL;
    }
}

/* INI key of each field, by section */
static const char *const platform_keys[] = {"M", "m", "r", "mu", "g", "omega", NULL};
static const char *const manipulator_keys[] = {"k", "b", NULL};
static const char *const object_keys[] = {"mass", NULL};
const cli_ini_section cli_param_sections[3] = {
    {"platform", platform_keys},
    {"manipulator", manipulator_keys},
    {"object", object_keys},
};

static vf_param_field field_of(const char *section, const char *key)
{
    if (strcmp(section, "object") == 0 && strcmp(key, "mass") == 0)
        return VF_PARAM_OBJECT_MASS;
    for (int i = 0; i < VF_PARAM_COUNT; ++i)
        if (strcmp(vf_param_name((vf_param_field)i), key) == 0)
            return (vf_param_field)i;
    return VF_PARAM_NONE;
}

int cli_params_ini_key(void *user, const char *section, const char *key,
                       const char *value, const char *where, char *err, size_t n)
{
    cli_params *cp = user;
    const vf_param_field f = field_of(section, key);
    double v;
    if (f == VF_PARAM_NONE)
        return -1;
    if (cli_parse_double(value, &v, err, n) != 0)
        return -1;
    *field_ptr(&cp->p, f) = v;
    cp->set[f] = 1;
    snprintf(cp->origin[f], sizeof cp->origin[f], "%s: [%s] %s", where, section, key);
    return 0;
}

void cli_param_error(const cli_params *cp, vf_param_field f, const char *msg)
{
    const char *o = cp->origin[f];
    if (cp->flag_set[f])
        cli_error("--%s: %s", vf_param_name(f), msg);
    else if (strncmp(o, "default", 7) == 0)
        cli_error("%s: %s (set it with --%s)", o, msg, vf_param_name(f));
    else
        cli_error("%s: %s", o, msg);
}

int cli_params_load(cli_params *cp)
{
    if (cp->params_path) {
        char err[1024];
        if (cli_ini_load("params file", cp->params_path, cli_param_sections, 3, cli_params_ini_key,
                         cp, err, sizeof err) != 0) {
            cli_error("%s", err);
            return -1;
        }
    }
    for (int f = 0; f < VF_PARAM_COUNT; ++f) {
        if (!cp->flag_set[f])
            continue;
        *field_ptr(&cp->p, (vf_param_field)f) = cp->flag_value[f];
        cp->set[f] = 1;
        snprintf(cp->origin[f], sizeof cp->origin[f], "--%s", vf_param_name((vf_param_field)f));
    }
    return 0;
}

int cli_params_check(cli_params *cp, unsigned mask)
{
    /* a value the user gave is checked even where this command ignores it:
     * an omega above lift-off is refused by every command */
    for (int f = 0; f < VF_PARAM_COUNT; ++f)
        if (cp->set[f])
            mask |= VF_PARAM_BIT(f);
    if (mask & VF_PARAM_BIT(VF_PARAM_OMEGA))
        mask |= VF_PARAM_BIT(VF_PARAM_M) | VF_PARAM_BIT(VF_PARAM_m) |
                VF_PARAM_BIT(VF_PARAM_r) | VF_PARAM_BIT(VF_PARAM_g);
    vf_param_field bad;
    char msg[512];
    if (vf_params_validate(&cp->p, mask, &bad, msg, sizeof msg) != VF_OK) {
        cli_param_error(cp, bad, msg);
        return -1;
    }
    return 0;
}

int cli_params_finish(cli_params *cp, unsigned mask)
{
    return cli_params_load(cp) != 0 ? -1 : cli_params_check(cp, mask);
}

int cli_common_option(cli_params *cp, int c, const char *arg, int *json,
                      const char *help)
{
    if (c == '?')
        return CLI_EXIT_BAD;
    if (c == OPT_HELP) {
        fputs(help, stdout);
        fputs(cli_params_help, stdout);
        return CLI_EXIT_HELP;
    }
    if (c == OPT_JSON) {
        *json = 1;
        return CLI_HANDLED;
    }
    const int h = cli_params_option(cp, c, arg);
    return h < 0 ? CLI_EXIT_BAD : (h ? CLI_HANDLED : CLI_UNHANDLED);
}

int cli_no_positionals(int argc, char **argv, const char *cmd)
{
    if (optind < argc) {
        cli_error("%s: unexpected argument '%s'", cmd, argv[optind]);
        return -1;
    }
    return 0;
}

int cli_require_friction(const cli_params *cp)
{
    if (cp->p.mu > 0.0)
        return 0;
    cli_param_error(cp, VF_PARAM_mu, "must be > 0: without friction there is no stick-slip cycle");
    return -1;
}

int cli_params_require(const cli_params *cp, unsigned required)
{
    for (int f = 0; f < VF_PARAM_COUNT; ++f) {
        if ((required & VF_PARAM_BIT(f)) && !cp->set[f]) {
            cli_error("missing required flag --%s (or [%s] %s in --params)",
                      vf_param_name((vf_param_field)f),
                      f == VF_PARAM_k || f == VF_PARAM_b ? "manipulator"
                      : f == VF_PARAM_OBJECT_MASS        ? "object"
                                                         : "platform",
                      f == VF_PARAM_OBJECT_MASS ? "mass" : vf_param_name((vf_param_field)f));
            return -1;
        }
    }
    return 0;
}

int cli_getopt(int argc, char **argv, const struct option *opts, const char *cmd)
{
    opterr = 0;
    const int c = getopt_long(argc, argv, ":", opts, NULL);
    if (c == ':') {
        cli_error("%s: option '%s' needs a value", cmd, argv[optind - 1]);
        return '?';
    }
    if (c == '?') {
        cli_error("%s: unknown option '%s' (see 'vibroforce %s --help')", cmd,
                  argv[optind - 1], cmd);
        return '?';
    }
    return c;
}

void cli_json_begin(cli_json *j, FILE *f)
{
    j->f = f;
    j->n = 0;
    fputc('{', f);
}

static void key(cli_json *j, const char *k)
{
    fprintf(j->f, "%s\"%s\": ", j->n++ ? ", " : "", k);
}

void cli_json_num(cli_json *j, const char *k, double v)
{
    key(j, k);
    if (isfinite(v))
        fprintf(j->f, "%.17g", v);
    else
        fputs("null", j->f);
}

void cli_json_int(cli_json *j, const char *k, long v)
{
    key(j, k);
    fprintf(j->f, "%ld", v);
}

void cli_json_str(cli_json *j, const char *k, const char *v)
{
    key(j, k);
    fputc('"', j->f);
    for (const char *s = v; *s; ++s) {
        if (*s == '"' || *s == '\\')
            fputc('\\', j->f);
        fputc(*s, j->f);
    }
    fputc('"', j->f);
}

void cli_json_bool(cli_json *j, const char *k, int v)
{
    key(j, k);
    fputs(v ? "true" : "false", j->f);
}

void cli_json_end(cli_json *j)
{
    fputs("}\n", j->f);
}

int cli_exit_for(vf_status s)
{
    if (s == VF_OK)
        return EXIT_OK_;
    if (s == VF_ERR_INVALID_INPUT || s == VF_ERR_LIFTOFF)
        return EXIT_BAD_INPUT;
    if (s == VF_ERR_IO || s == VF_ERR_NO_MEMORY)
        return EXIT_RUNTIME;
    return EXIT_NOT_OK;
}

void cli_print_version(FILE *f)
{
    int major, minor, bugfix;
    nlopt_version(&major, &minor, &bugfix);
    fprintf(f,
            "vibroforce %s\n"
            "Ceres %s (SuiteSparse %s), NLopt %d.%d.%d, inih\n"
            "Model: Vartholomeos and Papadopoulos, IEEE Trans. Robotics 24(3), 2008.\n"
            "This is free software: you are free to change and redistribute it.\n"
            "There is NO WARRANTY, to the extent permitted by law.\n",
            VF_VERSION, vf_ceres_version(),
            vf_ceres_has_suitesparse() ? "available" : "NOT available", major,
            minor, bugfix);
}
