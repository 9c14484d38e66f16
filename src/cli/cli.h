/* cli.h - what every vibroforce subcommand shares: exit codes, error
 * messages, strict number parsing, the parameter flags and --params INI
 * file (docs/model.md section 1) with the origin of every value, and JSON output.
 */
#ifndef VIBROFORCE_CLI_H
#define VIBROFORCE_CLI_H

#include <getopt.h>
#include <stdio.h>

#include "vibroforce/params.h"
#include "vibroforce/status.h"

enum {
    EXIT_OK_ = 0,
    EXIT_RUNTIME = 1,    /* an I/O failure or a computation that could not run */
    EXIT_BAD_INPUT = 2,  /* bad flags, files or values */
    EXIT_NOT_OK = 3,     /* computed, but the status is not "ok" */
    EXIT_SIGINT = 130,
    EXIT_SIGTERM = 143
};

/* "vibroforce: <message>" on stderr, on one line whatever the message
 * holds: control characters (a newline in a file name or a flag's value)
 * are shown as \xNN. The first error of a run decides the JSON error
 * object and, for cli_error_io, the exit code (cli_finish). */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* The same for an I/O failure (a file that cannot be opened, read or
 * written, a full disk): the run exits 1 even where the command returns 2
 * for every failure of its input (a --params file that cannot be read). */
void cli_error_io(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* Where the messages of cli_error, cli_error_io and cli_warn go instead
 * of stderr (the Python extension, python/vibroforce/_ext, turns them into
 * exceptions): fn gets the line without the "vibroforce: " prefix and its
 * kind, 1 bad input, 2 an I/O failure, 0 a warning. NULL: stderr again. */
typedef void (*cli_report_fn)(int kind, const char *line);
void cli_set_report(cli_report_fn fn);
/* "vibroforce: warning: <message>" on stderr; not an error. */
void cli_warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* What main() returns for a command that returned rc: rc, or 1 when rc is
 * 2 and the first error was an I/O failure, or 1 when stdout could not be
 * written. With json set, a failure (1 or 2) that printed no JSON object
 * prints one: {"status": "invalid_input" | "io_error", "message": ...}. */
int cli_finish(int rc, int json);

/* Strict parse of a finite double: the whole string, no overflow, no NaN
 * or infinity. 0 on success; otherwise -1 and a reason in why. */
int cli_parse_double(const char *text, double *out, char *why, size_t n);
/* Strict parse of a long in [lo, hi]. */
int cli_parse_long(const char *text, long lo, long hi, long *out, char *why,
                   size_t n);
/* Parses the argument of flag `flag`; on failure prints the error. */
int cli_flag_double(const char *flag, const char *text, double *out);
int cli_flag_long(const char *flag, const char *text, long lo, long hi, long *out);

/* Where settings come from, lowest precedence first: the --params file,
 * a study file's model sections, the flags. Within one layer the most
 * specific setting of a field wins (params.h, vf_param_alias). */
enum { CLI_LAYER_PARAMS = 0, CLI_LAYER_STUDY = 1, CLI_LAYER_FLAGS = 2, CLI_NLAYERS = 3 };

typedef struct cli_setting {
    int level;         /* -1: not set in this layer */
    double value;
    char name[40];     /* the setting that gave it: "mu-forward", "k" */
    char origin[300];  /* "--mu-forward" or "p.ini:3: [platform] mu_forward" */
} cli_setting;

/* Parameters with the origin of each value: "--k", "p.ini:4: [manipulator]
 * k" or "default k". */
typedef struct cli_params {
    vf_params p;
    char origin[VF_PARAM_COUNT][300];
    char via[VF_PARAM_COUNT][40];     /* a shorthand's name when it gave the value */
    int set[VF_PARAM_COUNT];          /* given by a flag or a file */
    int flag_set[VF_PARAM_COUNT];     /* given by a flag */
    const char *params_path;
    int ini_layer;                    /* the layer cli_params_ini_key records into */
    cli_setting layer[CLI_NLAYERS][VF_PARAM_COUNT];
    char conflict[CLI_NLAYERS][700];  /* the first conflict in a layer */
} cli_params;

/* getopt_long option codes of the shared flags */
enum {
    OPT_PARAMS = 1000,
    OPT_PARAM_FIRST, /* OPT_PARAM_FIRST + vf_param_field */
    OPT_PARAM_LAST = OPT_PARAM_FIRST + VF_PARAM_COUNT - 1,
    OPT_ALIAS_FIRST, /* OPT_ALIAS_FIRST + index in vf_param_aliases */
    OPT_ALIAS_LAST = OPT_ALIAS_FIRST + VF_PARAM_NALIASES - 1,
    OPT_JSON,
    OPT_HELP,
    OPT_COMMAND_FIRST = 1100 /* each command numbers its own from here */
};

/* the friction flags of the platform */
#define CLI_FRICTION_OPTIONS                                               \
    {"mu", required_argument, 0, OPT_ALIAS_FIRST + 0},                     \
    {"mu-forward", required_argument, 0, OPT_ALIAS_FIRST + 1},             \
    {"mu-backward", required_argument, 0, OPT_ALIAS_FIRST + 2},            \
    {"mu-static", required_argument, 0, OPT_ALIAS_FIRST + 3},              \
    {"mu-kinetic", required_argument, 0, OPT_ALIAS_FIRST + 4},             \
    {"mu-static-forward", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_MU_SF}, \
    {"mu-kinetic-forward", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_MU_KF}, \
    {"mu-static-backward", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_MU_SB}, \
    {"mu-kinetic-backward", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_MU_KB}

/* the object's friction flags */
#define CLI_OBJECT_FRICTION_OPTIONS                                        \
    {"object-mu", required_argument, 0, OPT_ALIAS_FIRST + 5},              \
    {"object-mu-static", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_OBJECT_MU_S}, \
    {"object-mu-kinetic", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_OBJECT_MU_K}

/* the platform's flags (commands where k, b, omega are axes or designed) */
#define CLI_PLATFORM_OPTIONS                                               \
    {"params", required_argument, 0, OPT_PARAMS},                          \
    {"M", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_M},             \
    {"m", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_m},             \
    {"r", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_r},             \
    CLI_FRICTION_OPTIONS,                                                  \
    {"g", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_g}

#define CLI_PARAM_OPTIONS                                                  \
    CLI_PLATFORM_OPTIONS,                                                  \
    CLI_OBJECT_FRICTION_OPTIONS,                                           \
    {"k", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_k},             \
    {"b", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_b},             \
    {"object-mass", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_OBJECT_MASS}, \
    {"omega", required_argument, 0, OPT_PARAM_FIRST + VF_PARAM_OMEGA},     \
    {"json", no_argument, 0, OPT_JSON},                                    \
    {"help", no_argument, 0, OPT_HELP}

/* Help text lines for the shared flags. */
extern const char cli_params_help[];

void cli_params_init(cli_params *cp);
/* Handles a shared option: 1 handled, 0 not a shared option, -1 bad value
 * (already reported). */
int cli_params_option(cli_params *cp, int opt, const char *arg);
/* Defaults, then the --params file, then the flags; then validates the
 * fields in `mask` and every field the user set. 0 ok, otherwise prints
 * the error and returns -1. */
int cli_params_finish(cli_params *cp, unsigned mask);
/* Handles --help (prints `help` and the shared flags), --json, the
 * parameter flags and getopt errors. */
enum { CLI_UNHANDLED = 0, CLI_HANDLED = 1, CLI_EXIT_HELP = 2, CLI_EXIT_BAD = -1 };
int cli_common_option(cli_params *cp, int c, const char *arg, int *json,
                      const char *help);
/* Rejects positional arguments left after the options. */
int cli_no_positionals(int argc, char **argv, const char *cmd);

/* The two halves of cli_params_finish. */
int cli_params_load(cli_params *cp);
int cli_params_check(cli_params *cp, unsigned mask);

/* The INI handler of the [platform] / [manipulator] / [object] keys, for
 * files that hold them among other sections (user: a cli_params). */
int cli_params_ini_key(void *user, const char *section, const char *key,
                       const char *value, const char *where, char *err, size_t n);

/* The stick-slip cycle needs friction: reports and returns -1 if every
 * platform coefficient is 0. */
int cli_require_friction(const cli_params *cp);

/* Reports a missing required parameter (flag or file) and returns -1 if
 * any of `required` is unset. */
int cli_params_require(const cli_params *cp, unsigned required);
/* Prints "<origin>: <name>: <msg>" for a field. */
void cli_param_error(const cli_params *cp, vf_param_field f, const char *msg);

/* The getopt loop shared by all commands: unknown options and missing
 * arguments are reported with the command name. Returns the option code,
 * -1 at the end, '?' on error (already reported). */
int cli_getopt(int argc, char **argv, const struct option *opts,
               const char *cmd);

/* Records a setting (a field's own name or a shorthand) into a layer. */
void cli_params_record(cli_params *cp, int layer, const char *name, double value,
                       const char *origin);

/* Minimal JSON writer: one object on one line. */
typedef struct cli_json {
    FILE *f;
    int n;
} cli_json;
void cli_json_begin(cli_json *j, FILE *f);
void cli_json_num(cli_json *j, const char *key, double v); /* NaN/inf -> null */
void cli_json_int(cli_json *j, const char *key, long v);
void cli_json_str(cli_json *j, const char *key, const char *v);
void cli_json_bool(cli_json *j, const char *key, int v);
void cli_json_end(cli_json *j);
/* The key of a value the caller writes itself (an array). */
void cli_json_key(cli_json *j, const char *key);
/* "model": an object with every model parameter under its column name
 * (M_kg, mu_static_forward...), the inputs the result is for. */
void cli_json_model(cli_json *j, const vf_params *p);

/* Exit code for a computed status. */
int cli_exit_for(vf_status s);

/* GNU-style --version text. */
void cli_print_version(FILE *f);

/* Subcommands */
int cmd_simulate(int argc, char **argv);
int cmd_onset(int argc, char **argv);
int cmd_locomotion(int argc, char **argv);
int cmd_steady(int argc, char **argv);
int cmd_kc(int argc, char **argv);
int cmd_omega(int argc, char **argv);
int cmd_flexure(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_design(int argc, char **argv);
int cmd_verify(int argc, char **argv);
int cmd_fit(int argc, char **argv);
int cmd_uq(int argc, char **argv);
int cmd_planar(int argc, char **argv);
/* sweep --quantity planar (sweep_planar.c) */
int cmd_sweep_planar(int argc, char **argv);

/* the columns of a simulate --out trace (cmd_simulate.c writes them, fit
 * --trace reads t_s and force_n from such a file and ignores the others) */
#define CLI_SIM_TRACE_COLUMNS                                                               \
    "t_s,theta_rad,x_platform_m,v_platform_m_s,x_object_m,v_object_m_s,deformation_m,"   \
    "force_n,platform_mode,object_mode,contact"

#endif
