/* cli_common.c - shared CLI plumbing (cli.h): messages, strict numbers,
 * the parameter flags and the [platform] / [manipulator] / [object] INI
 * file of docs/model.md section 1, JSON output and exit codes. */
#include "../decimal.h"
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "ini_file.h"
#include "vibroforce/version.h"

/* the first error of the run: its kind and its message */
enum { ERR_NONE = 0, ERR_INPUT, ERR_IO };
static int first_kind;
static char first_msg[1024];
static int json_on_stdout; /* a JSON object was printed on stdout */
static cli_report_fn report_hook; /* cli_set_report */

void cli_set_report(cli_report_fn fn)
{
    report_hook = fn;
}

/* one line: every control character becomes \xNN */
static void report(int kind, const char *prefix, const char *fmt, va_list ap)
{
    char raw[4096], line[4 * sizeof raw];
    vsnprintf(raw, sizeof raw, fmt, ap);
    size_t o = 0;
    for (const unsigned char *p = (const unsigned char *)raw; *p; ++p) {
        if (*p < 0x20 || *p == 0x7f)
            o += (size_t)snprintf(line + o, sizeof line - o, "\\x%02x", *p);
        else
            line[o++] = (char)*p;
    }
    line[o] = '\0';
    if (report_hook) {
        report_hook(kind, line);
        return;
    }
    fprintf(stderr, "vibroforce: %s%s\n", prefix, line);
    if (kind != ERR_NONE && first_kind == ERR_NONE) {
        first_kind = kind;
        const size_t l = o < sizeof first_msg - 1 ? o : sizeof first_msg - 1;
        memcpy(first_msg, line, l);
        first_msg[l] = '\0';
    }
}

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    report(ERR_INPUT, "", fmt, ap);
    va_end(ap);
}

void cli_error_io(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    report(ERR_IO, "", fmt, ap);
    va_end(ap);
}

void cli_warn(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    report(ERR_NONE, "warning: ", fmt, ap);
    va_end(ap);
}

int cli_finish(int rc, int json)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_error_io("cannot write to stdout: %s", strerror(errno));
        if (rc == 0 || rc == EXIT_NOT_OK)
            rc = EXIT_RUNTIME;
    }
    if (rc == EXIT_BAD_INPUT && first_kind == ERR_IO)
        rc = EXIT_RUNTIME;
    if (json && !json_on_stdout && (rc == EXIT_RUNTIME || rc == EXIT_BAD_INPUT)) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", rc == EXIT_RUNTIME ? "io_error" : "invalid_input");
        cli_json_str(&j, "message", first_msg[0] ? first_msg : "failed");
        cli_json_str(&j, "version", VF_VERSION);
        cli_json_end(&j);
        fflush(stdout);
    }
    return rc;
}

int cli_parse_double(const char *text, double *out, char *why, size_t n)
{
    if (!text || !*text) {
        snprintf(why, n, "an empty value is not a number");
        return -1;
    }
    /* decimal only: strtod would read 0x400 as 1024 */
    if (vf_hex_prefix(text)) {
        snprintf(why, n, "'%s' is not a decimal number", text);
        return -1;
    }
    char *end;
    errno = 0;
    const double v = vf_strtod_dec(text, &end);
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

int cli_flag_shard(const char *text, long *i, long *n)
{
    char *e1, *e2 = NULL;
    const long a = strtol(text, &e1, 10);
    const long b = (*e1 == '/') ? strtol(e1 + 1, &e2, 10) : 0;
    if (*e1 != '/' || e2 == e1 + 1 || *e2 != '\0' || b < 1 || a < 1 || a > b) {
        cli_error("--shard: '%s' is not I/N with 1 <= I <= N", text);
        return -1;
    }
    *i = a;
    *n = b;
    return 0;
}

void cli_params_init(cli_params *cp)
{
    memset(cp, 0, sizeof *cp);
    vf_params_default(&cp->p);
    for (int i = 0; i < VF_PARAM_COUNT; ++i) {
        snprintf(cp->origin[i], sizeof cp->origin[i], "default %s", vf_param_name((vf_param_field)i));
        for (int l = 0; l < CLI_NLAYERS; ++l)
            cp->layer[l][i].level = -1;
    }
}

/* the fields and the level of a setting's name */
static int setting_of(const char *name, unsigned *fields, int *level)
{
    const vf_param_alias *a = vf_param_alias_find(name);
    if (a) {
        *fields = a->fields;
        *level = a->level;
        return 1;
    }
    const vf_param_field f = vf_param_from_name(name);
    if (f == VF_PARAM_NONE)
        return 0;
    *fields = VF_PARAM_BIT(f);
    *level = 2;
    return 1;
}

void cli_params_record(cli_params *cp, int layer, const char *name, double value,
                       const char *origin)
{
    unsigned fields;
    int level;
    if (!setting_of(name, &fields, &level))
        return;
    for (int f = 0; f < VF_PARAM_COUNT; ++f) {
        if (!(fields & VF_PARAM_BIT(f)))
            continue;
        cli_setting *s = &cp->layer[layer][f];
        if (s->level > level)
            continue;
        if (s->level == level && strcmp(s->name, name) != 0 && !cp->conflict[layer][0])
            snprintf(cp->conflict[layer], sizeof cp->conflict[layer],
                     "%s and %s both set %s: set it on its own (--%s) to say which",
                     s->origin, origin, vf_param_name((vf_param_field)f),
                     vf_param_name((vf_param_field)f));
        s->level = level;
        s->value = value;
        snprintf(s->name, sizeof s->name, "%s", name);
        snprintf(s->origin, sizeof s->origin, "%s", origin);
    }
}

/* INI keys of each section: every field and shorthand of that section */
static const char *const platform_keys[] = {
    "M", "m", "r", "g", "omega", "mu", "mu_forward", "mu_backward", "mu_static", "mu_kinetic",
    "mu_static_forward", "mu_kinetic_forward", "mu_static_backward", "mu_kinetic_backward",
    NULL};
static const char *const manipulator_keys[] = {"k", "b", NULL};
static const char *const object_keys[] = {"mass", "mu", "mu_static", "mu_kinetic", NULL};
const cli_ini_section cli_param_sections[3] = {
    {"platform", platform_keys},
    {"manipulator", manipulator_keys},
    {"object", object_keys},
};

/* the setting name ("mu-forward", "object-mass") of an INI key */
static const char *setting_of_key(const char *section, const char *key)
{
    for (int i = 0; i < VF_PARAM_COUNT; ++i)
        if (strcmp(vf_param_section((vf_param_field)i), section) == 0 &&
            strcmp(vf_param_key((vf_param_field)i), key) == 0)
            return vf_param_name((vf_param_field)i);
    for (int i = 0; i < VF_PARAM_NALIASES; ++i)
        if (strcmp(vf_param_aliases[i].section, section) == 0 &&
            strcmp(vf_param_aliases[i].ini_key, key) == 0)
            return vf_param_aliases[i].name;
    return NULL;
}

int cli_params_ini_key(void *user, const char *section, const char *key,
                       const char *value, const char *where, char *err, size_t n)
{
    cli_params *cp = user;
    const char *name = setting_of_key(section, key);
    double v;
    if (!name)
        return -1;
    if (cli_parse_double(value, &v, err, n) != 0)
        return -1;
    char origin[300];
    snprintf(origin, sizeof origin, "%.240s: [%s] %s", where, section, key);
    cli_params_record(cp, cp->ini_layer, name, v, origin);
    return 0;
}

void cli_param_error(const cli_params *cp, vf_param_field f, const char *msg)
{
    const char *o = cp->origin[f];
    const char *via = cp->via[f];
    if (strncmp(o, "default", 7) == 0)
        cli_error("%s: %s (set it with --%s)", o, msg, vf_param_name(f));
    else if (via[0])
        cli_error("%s: %s %s", o, vf_param_name(f), msg);
    else
        cli_error("%s: %s", o, msg);
}

int cli_params_load(cli_params *cp)
{
    if (cp->params_path) {
        char err[1024];
        cp->ini_layer = CLI_LAYER_PARAMS;
        const int r = cli_ini_load("params file", cp->params_path, cli_param_sections, 3,
                                   cli_params_ini_key, cp, err, sizeof err);
        if (r != 0) {
            cli_ini_report(r, err);
            return -1;
        }
        cp->params_path = NULL; /* loaded once */
    }
    for (int l = 0; l < CLI_NLAYERS; ++l)
        if (cp->conflict[l][0]) {
            cli_error("%s", cp->conflict[l]);
            return -1;
        }
    for (int f = 0; f < VF_PARAM_COUNT; ++f) {
        for (int l = CLI_NLAYERS - 1; l >= 0; --l) {
            const cli_setting *s = &cp->layer[l][f];
            if (s->level < 0)
                continue;
            vf_param_set(&cp->p, (vf_param_field)f, s->value);
            cp->set[f] = 1;
            cp->flag_set[f] = l == CLI_LAYER_FLAGS;
            snprintf(cp->origin[f], sizeof cp->origin[f], "%s", s->origin);
            snprintf(cp->via[f], sizeof cp->via[f], "%s",
                     strcmp(s->name, vf_param_name((vf_param_field)f)) ? s->name : "");
            break;
        }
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
    vf_error e;
    if (vf_params_validate(&cp->p, mask, &e) != VF_OK) {
        cli_param_error(cp, (vf_param_field)e.id, e.message);
        return -1;
    }
    return 0;
}

int cli_params_finish(cli_params *cp, unsigned mask)
{
    return cli_params_load(cp) != 0 ? -1 : cli_params_check(cp, mask);
}

int cli_require_friction(const cli_params *cp)
{
    vf_error e;
    if (vf_params_check_friction(&cp->p, &e) == VF_OK)
        return 0;
    cli_param_error(cp, (vf_param_field)e.id, e.message);
    return -1;
}

int cli_params_require(const cli_params *cp, unsigned required)
{
    for (int f = 0; f < VF_PARAM_COUNT; ++f) {
        if ((required & VF_PARAM_BIT(f)) && !cp->set[f]) {
            cli_error("missing required flag --%s (or [%s] %s in --params)",
                      vf_param_name((vf_param_field)f), vf_param_section((vf_param_field)f),
                      vf_param_key((vf_param_field)f));
            return -1;
        }
    }
    return 0;
}

void cli_json_begin(cli_json *j, FILE *f)
{
    if (f == stdout)
        json_on_stdout = 1;
    j->f = f;
    j->n = 0;
    fputc('{', f);
}

void cli_json_key(cli_json *j, const char *k)
{
    fprintf(j->f, "%s\"%s\": ", j->n++ ? ", " : "", k);
}

static void key(cli_json *j, const char *k)
{
    cli_json_key(j, k);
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
    for (const unsigned char *s = (const unsigned char *)v; *s; ++s) {
        if (*s == '"' || *s == '\\')
            fprintf(j->f, "\\%c", *s);
        else if (*s < 0x20 || *s == 0x7f)
            fprintf(j->f, "\\u%04x", *s);
        else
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

void cli_json_model_fields(cli_json *j, const vf_params *p, unsigned mask)
{
    cli_json_str(j, "version", VF_VERSION);
    cli_json_key(j, "model");
    cli_json m;
    cli_json_begin(&m, j->f);
    for (int f = 0; f < VF_PARAM_COUNT; ++f)
        if (mask & VF_PARAM_BIT(f))
            cli_json_num(&m, vf_param_column((vf_param_field)f),
                         vf_param_get(p, (vf_param_field)f));
    fputc('}', j->f);
}

void cli_json_model(cli_json *j, const vf_params *p)
{
    cli_json_model_fields(j, p, VF_PARAM_ALL);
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
    fprintf(f,
            "vibroforce %s\n"
            "%s, inih\n"
            "Model: Vartholomeos and Papadopoulos, IEEE Trans. Robotics 24(3), 2008.\n"
            "This is free software: you are free to change and redistribute it.\n"
            "There is NO WARRANTY, to the extent permitted by law.\n",
            vf_version(), vf_solvers_version());
}
