/* cli_opts.c - the one option table and option loop of every command
 * (cli.h, cli_command): the getopt table is built from the command's own
 * flags and the model fields it accepts, values with a unit suffix are
 * converted to SI here (cli_parse_quantity), and --help is generated from
 * the same table, so that it lists exactly the flags the command accepts,
 * with the defaults it really uses. */
#include "../decimal.h"
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- units -------------------------------------------------------------- */

typedef struct {
    const char *si;     /* the SI unit of a quantity, as vf_param_unit gives it */
    const char *suffix; /* a suffix accepted for it */
    double mul, div;    /* value in SI = number x mul / div; powers of ten are
                           exact doubles, so 130um is the double 130e-6 */
} unit_suffix;

#define RPM_RAD_S (2.0 * CLI_PI / 60.0)

static const unit_suffix suffixes[] = {
    {"rad/s", "rad/s", 1.0, 1.0}, {"rad/s", "rpm", RPM_RAD_S, 1.0},
    {"m", "m", 1.0, 1.0},         {"m", "mm", 1.0, 1e3},       {"m", "um", 1.0, 1e6},
    {"kg", "kg", 1.0, 1.0},       {"kg", "g", 1.0, 1e3},       {"kg", "mg", 1.0, 1e6},
    {"N", "N", 1.0, 1.0},         {"N", "mN", 1.0, 1e3},       {"N", "uN", 1.0, 1e6},
    {"Pa", "Pa", 1.0, 1.0},       {"Pa", "kPa", 1e3, 1.0},     {"Pa", "MPa", 1e6, 1.0},
    {"Pa", "GPa", 1e9, 1.0},      {"N/m", "N/m", 1.0, 1.0},    {"N/m", "N/mm", 1e3, 1.0},
    {"N s/m", "Ns/m", 1.0, 1.0},  {"m/s^2", "m/s^2", 1.0, 1.0},
};
#define NSUFFIXES (sizeof suffixes / sizeof suffixes[0])

double cli_rpm(double omega_rad_s)
{
    return omega_rad_s / RPM_RAD_S;
}

/* "rad/s, rpm" */
static void accepted_units(const char *si, char *buf, size_t n)
{
    buf[0] = '\0';
    for (size_t i = 0; i < NSUFFIXES; ++i)
        if (strcmp(suffixes[i].si, si) == 0) {
            const size_t l = strlen(buf);
            snprintf(buf + l, n - l, "%s%s", l ? ", " : "", suffixes[i].suffix);
        }
}

int cli_unit_word(const char *si, const char *word)
{
    for (size_t i = 0; i < NSUFFIXES; ++i)
        if (strcmp(suffixes[i].si, si) == 0 && strcmp(suffixes[i].suffix, word) == 0)
            return 1;
    return 0;
}

int cli_parse_quantity(const char *text, const char *si, double *out, char *why, size_t n)
{
    if (!si || !*si)
        return cli_parse_double(text, out, why, n);
    char units[120];
    accepted_units(si, units, sizeof units);
    if (!text || !*text) {
        snprintf(why, n, "an empty value is not a number");
        return -1;
    }
    if (vf_hex_prefix(text)) {
        snprintf(why, n, "'%s' is not a decimal number", text);
        return -1;
    }
    char *end;
    (void)vf_strtod_dec(text, &end);
    if (end == text) {
        snprintf(why, n, "'%s' is not a number (a number in %s, or with a unit: %s)", text, si,
                 units);
        return -1;
    }
    if (*end == '\0' || strcmp(end, " ") == 0 || strcmp(end, "\t") == 0)
        return cli_parse_double(text, out, why, n); /* plain: SI */
    if (*end == ' ' || *end == '\t') {
        snprintf(why, n, "'%s': write the unit right after the number, without a space "
                         "(accepted units: %s; a plain number is %s)", text, units, si);
        return -1;
    }
    for (size_t i = 0; i < NSUFFIXES; ++i)
        if (strcmp(suffixes[i].si, si) == 0 && strcmp(suffixes[i].suffix, end) == 0) {
            char num[64];
            const size_t l = (size_t)(end - text);
            if (l >= sizeof num) {
                snprintf(why, n, "'%s' is not a number", text);
                return -1;
            }
            memcpy(num, text, l);
            num[l] = '\0';
            double x;
            if (cli_parse_double(num, &x, why, n) != 0)
                return -1;
            const double s = x * suffixes[i].mul / suffixes[i].div;
            if (!isfinite(s)) {
                snprintf(why, n, "'%s' is out of range for a double", text);
                return -1;
            }
            *out = s;
            return 0;
        }
    snprintf(why, n, "'%s' has an unknown unit '%s' (accepted units: %s; a plain number is %s)",
             text, end, units, si);
    return -1;
}

int cli_flag_quantity(const char *flag, const char *text, const char *si, double *out)
{
    char why[400];
    if (cli_parse_quantity(text, si, out, why, sizeof why) != 0) {
        cli_error("--%s: %s", flag, why);
        return -1;
    }
    return 0;
}

/* ---- the model flags ---------------------------------------------------- */

/* Every model setting a command may accept: a field or a shorthand, with its
 * help line. Listed in this order; an entry without help joins the one
 * before it in the listing. */
typedef struct {
    const char *name;
    const char *arg;
    const char *help;
} model_flag;

static const model_flag model_flags[] = {
    {"M", "KG", "platform mass"},
    {"m", "KG", "imbalance mass of one of the two motors"},
    {"r", "M", "eccentricity"},
    {"g", "M_S2", "gravity"},
    {"omega", "RAD_S", "motor speed"},
    {"k", "N_PER_M", "manipulator stiffness"},
    {"b", "N_S_PER_M", "manipulator damping"},
    {"object-mass", "KG", "object mass M_O"},
    {"mu", "MU", "every friction coefficient, the object's included"},
    {"mu-forward", "MU", "static and kinetic coefficient of one direction"},
    {"mu-backward", "MU", NULL},
    {"mu-static", "MU", "one kind of coefficient, both directions"},
    {"mu-kinetic", "MU", NULL},
    {"mu-static-forward", "MU", "one coefficient; 0 <= kinetic <= static in each direction; the "
                                "most specific setting wins"},
    {"mu-kinetic-forward", "MU", NULL},
    {"mu-static-backward", "MU", NULL},
    {"mu-kinetic-backward", "MU", NULL},
    {"object-mu", "MU", "the object's own friction (default: the --mu value)"},
    {"object-mu-static", "MU", NULL},
    {"object-mu-kinetic", "MU", NULL},
};
#define NMODEL (sizeof model_flags / sizeof model_flags[0])

const char *cli_model_flag_name(int i)
{
    return i >= 0 && (size_t)i < NMODEL ? model_flags[i].name : NULL;
}

/* the fields a model setting names */
static unsigned setting_fields(const char *name)
{
    const vf_param_alias *a = vf_param_alias_find(name);
    if (a)
        return a->fields;
    const vf_param_field f = vf_param_from_name(name);
    return f == VF_PARAM_NONE ? 0u : VF_PARAM_BIT(f);
}

/* a setting is accepted when every field it names is: "mu" by a command
 * that takes the platform's friction (the object's is then implied) */
static int setting_accepted(const cli_command *c, const char *name)
{
    unsigned f = setting_fields(name);
    if (strcmp(name, "mu") == 0)
        f = VF_PARAM_FRICTION;
    return f && (c->params & f) == f;
}

/* unknown options and missing arguments are reported with the command name:
 * the option code, -1 at the end, '?' on error (already reported) */
static int cli_getopt(int argc, char **argv, const struct option *opts, const char *cmd)
{
    opterr = 0;
    /* -h, the one short option, is --help for every command */
    const int c = getopt_long(argc, argv, ":h", opts, NULL);
    if (c == 'h')
        return OPT_HELP;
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

/* ---- the getopt table --------------------------------------------------- */

enum { CODE_MODEL = 0x10000, CODE_REFUSED = 0x20000 };

#define MAX_OPTS 160

static int build_table(const cli_command *c, struct option *o)
{
    int n = 0;
    for (const cli_flag *f = c->flags; f && f->name; ++f)
        if (n < MAX_OPTS - 8)
            o[n++] = (struct option){f->name, f->arg ? required_argument : no_argument, 0, f->code};
    for (size_t i = 0; i < NMODEL; ++i)
        if (setting_accepted(c, model_flags[i].name) && n < MAX_OPTS - 8)
            o[n++] = (struct option){model_flags[i].name, required_argument, 0,
                                     CODE_MODEL + (int)i};
    for (const cli_refusal *r = c->refused; r && r->name; ++r)
        if (n < MAX_OPTS - 8)
            o[n++] = (struct option){r->name, required_argument, 0,
                                     CODE_REFUSED + (int)(r - c->refused)};
    if (c->params_file)
        o[n++] = (struct option){"params", required_argument, 0, OPT_PARAMS};
    if (c->json)
        o[n++] = (struct option){"json", no_argument, 0, OPT_JSON};
    o[n++] = (struct option){"help", no_argument, 0, OPT_HELP};
    o[n] = (struct option){0, 0, 0, 0};
    return n;
}

static const cli_flag *flag_of(const cli_command *c, int code)
{
    for (const cli_flag *f = c->flags; f && f->name; ++f)
        if (f->code == code)
            return f;
    return NULL;
}

/* the SI unit of flag `name` of command c, NULL if it takes no quantity */
static const char *unit_of(const cli_command *c, const char *name)
{
    for (const cli_flag *g = c->flags; g && g->name; ++g)
        if (strcmp(g->name, name) == 0)
            return g->arg && g->unit && *g->unit ? g->unit : NULL;
    const vf_param_field pf = vf_param_from_name(name);
    if (pf != VF_PARAM_NONE && setting_accepted(c, name) && *vf_param_unit(pf))
        return vf_param_unit(pf);
    return NULL;
}

/* "--thickness 130 um": a unit written as a word of its own, which getopt
 * would take for a positional argument. Checked on argv as given (getopt
 * permutes it). 1 if found (reported). */
static int unit_as_word(const cli_command *c, int argc, char **argv)
{
    for (int i = 1; i + 2 < argc && strcmp(argv[i], "--") != 0; ++i) {
        if (strncmp(argv[i], "--", 2) != 0 || strchr(argv[i], '='))
            continue;
        const char *si = unit_of(c, argv[i] + 2);
        double x;
        char why[300];
        if (si && cli_parse_double(argv[i + 1], &x, why, sizeof why) == 0 &&
            cli_unit_word(si, argv[i + 2])) {
            char units[120];
            accepted_units(si, units, sizeof units);
            cli_error("%s: '%s %s': write the unit right after the number, without a space "
                      "(%s%s; accepted units: %s; a plain number is %s)",
                      argv[i], argv[i + 1], argv[i + 2], argv[i + 1], argv[i + 2], units, si);
            return 1;
        }
    }
    return 0;
}

int cli_parse(const cli_command *c, int argc, char **argv, cli_params *cp, int *json,
              cli_flag_fn fn, void *user)
{
    struct option o[MAX_OPTS];
    build_table(c, o);
    /* 0, not 1: getopt_long starts a fresh scan (glibc, musl and the BSDs
     * reset their state), which a second parse in one process needs (the
     * Python extension runs cmd_sweep once per call) */
    optind = 0;
    if (unit_as_word(c, argc, argv))
        return CLI_PARSE_BAD;
    int code;
    while ((code = cli_getopt(argc, argv, o, c->name)) != -1) {
        if (code == '?')
            return CLI_PARSE_BAD;
        if (code == OPT_HELP) {
            cli_print_help(c, cp);
            return CLI_PARSE_HELP;
        }
        if (code == OPT_JSON) {
            *json = 1;
            continue;
        }
        if (code == OPT_PARAMS) {
            cp->params_path = optarg;
            continue;
        }
        if (code >= CODE_REFUSED) {
            const cli_refusal *r = &c->refused[code - CODE_REFUSED];
            cli_error("--%s: %s", r->name, r->why);
            return CLI_PARSE_BAD;
        }
        if (code >= CODE_MODEL) {
            const char *name = model_flags[code - CODE_MODEL].name;
            const vf_param_field pf = vf_param_from_name(name);
            if (fn && c->model_text) {
                const int r = fn(user, CLI_CODE_TEXT + (code - CODE_MODEL), optarg, NAN);
                if (r < 0)
                    return CLI_PARSE_BAD;
                if (r == 0)
                    continue; /* the command took the text */
            }
            double v;
            if (cli_flag_quantity(name, optarg, pf == VF_PARAM_NONE ? "" : vf_param_unit(pf),
                                  &v) != 0)
                return CLI_PARSE_BAD;
            if (fn && c->hook_params && pf != VF_PARAM_NONE) {
                const int r = fn(user, CLI_CODE_PARAM + pf, optarg, v);
                if (r < 0)
                    return CLI_PARSE_BAD;
                if (r == 0)
                    continue; /* the command took it */
            }
            char origin[64];
            snprintf(origin, sizeof origin, "--%s", name);
            cli_params_record(cp, CLI_LAYER_FLAGS, name, v, origin);
            continue;
        }
        const cli_flag *f = flag_of(c, code);
        double v = NAN;
        if (f && f->arg && f->unit && cli_flag_quantity(f->name, optarg, f->unit, &v) != 0)
            return CLI_PARSE_BAD;
        if (!fn || fn(user, code, optarg, v) != 0)
            return CLI_PARSE_BAD;
    }
    if (c->positionals == 0 && optind < argc) {
        cli_error("%s: unexpected argument '%s'", c->name, argv[optind]);
        return CLI_PARSE_BAD;
    }
    return CLI_PARSE_OK;
}

/* ---- help ----------------------------------------------------------------- */

/* "  --a, --b ARG" then the help text from column 27, wrapped at 79 */
static void print_entry(FILE *out, const char *names, const char *help)
{
    const int col = 27, width = 79;
    int at = fprintf(out, "  %s", names);
    if (!help || !*help) {
        fputc('\n', out);
        return;
    }
    if (at >= col - 1) {
        fputc('\n', out);
        at = 0;
    }
    fprintf(out, "%*s", col - at, "");
    at = col;
    const char *p = help;
    while (*p) {
        const char *sp = p;
        while (*sp && *sp != ' ')
            ++sp;
        const int w = (int)(sp - p);
        if (at > col && at + 1 + w > width) {
            fprintf(out, "\n%*s", col, "");
            at = col;
        } else if (at > col) {
            fputc(' ', out);
            ++at;
        }
        fwrite(p, 1, (size_t)w, out);
        at += w;
        p = *sp ? sp + 1 : sp;
    }
    fputc('\n', out);
}

/* collects names "--a, --b" of a group into buf; wraps long groups */
static void add_name(char *buf, size_t n, const char *name, const char *arg, int last)
{
    const size_t l = strlen(buf);
    const char *line = strrchr(buf, '\n');
    const size_t linelen = line ? strlen(line + 1) : l;
    const size_t add = strlen(name) + 4 + (arg && last ? strlen(arg) + 1 : 0);
    snprintf(buf + l, n - l, "%s--%s%s%s", l == 0 ? "" : (linelen + add > 72 ? ",\n  " : ", "),
             name, arg && last ? " " : "", arg && last ? arg : "");
}

static const char *param_note(const cli_command *c, vf_param_field f)
{
    for (const cli_param_note *n = c->notes; n && n->text; ++n)
        if (n->field == f)
            return n->text;
    return NULL;
}

void cli_print_help(const cli_command *c, const cli_params *cp)
{
    FILE *out = stdout;
    fputs(c->usage, out);
    char names[600], text[800];
    int any = 0;
    for (const cli_flag *f = c->flags; f && f->name; ++f) {
        if (!f->help)
            continue; /* listed with the entry before it */
        if (!any++)
            fputs("\nOptions:\n", out);
        names[0] = '\0';
        const cli_flag *g = f;
        do {
            const int last = !g[1].name || g[1].help;
            add_name(names, sizeof names, g->name, g->arg, last);
            ++g;
        } while (g->name && !g->help);
        print_entry(out, names, f->help);
    }
    int model = 0;
    for (size_t i = 0; i < NMODEL; ++i) {
        if (!model_flags[i].help || !setting_accepted(c, model_flags[i].name))
            continue;
        if (!model++)
            fputs("\nModel parameters (numbers are SI; a value may carry a unit: 10300rpm,\n"
                  "130um, 30mN, 1.2g, 70GPa):\n",
                  out);
        names[0] = '\0';
        size_t j = i;
        do {
            const int last = j + 1 == NMODEL || model_flags[j + 1].help;
            add_name(names, sizeof names, model_flags[j].name, model_flags[j].arg, last);
            ++j;
        } while (j < NMODEL && !model_flags[j].help);
        const vf_param_field pf = vf_param_from_name(model_flags[i].name);
        const char *note = pf != VF_PARAM_NONE ? param_note(c, pf) : NULL;
        if (note)
            snprintf(text, sizeof text, "%s (%s)", model_flags[i].help, note);
        else if (pf != VF_PARAM_NONE && (c->required & VF_PARAM_BIT(pf)))
            snprintf(text, sizeof text, "%s (required)", model_flags[i].help);
        else if (pf != VF_PARAM_NONE && j == i + 1)
            snprintf(text, sizeof text, "%s (default %.6g%s%s)", model_flags[i].help,
                     vf_param_get(&cp->p, pf), *vf_param_unit(pf) ? " " : "",
                     vf_param_unit(pf));
        else if (strcmp(model_flags[i].name, "mu") == 0)
            snprintf(text, sizeof text, "%s (default %.6g)", model_flags[i].help,
                     cp->p.mu_static_forward);
        else
            snprintf(text, sizeof text, "%s", model_flags[i].help);
        print_entry(out, names, text);
    }
    fputs("\n", out);
    if (c->params_file)
        print_entry(out, "--params FILE",
                    "INI file with [platform] M m r g omega and the friction keys, "
                    "[manipulator] k b, [object] mass mu_static mu_kinetic (plain SI "
                    "numbers); flags override it");
    if (c->json)
        print_entry(out, "--json", "print the result as one JSON object (SI units)");
    print_entry(out, "-h, --help", "show this help");
    if (c->epilog)
        fprintf(out, "\n%s", c->epilog);
}
