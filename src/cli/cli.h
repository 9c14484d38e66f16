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

/* pi, for the units people read (degrees, rpm); the model's own angles
 * never leave radians */
#define CLI_PI 3.14159265358979323846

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
/* --shard I/N with 1 <= I <= N; on failure prints the error */
int cli_flag_shard(const char *text, long *i, long *n);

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

/* option codes of the shared flags (cli_opts.c) */
enum {
    OPT_PARAMS = 1000,
    OPT_JSON,
    OPT_HELP,
    OPT_COMMAND_FIRST = 1100 /* each command numbers its own from here */
};

void cli_params_init(cli_params *cp);
/* Defaults, then the --params file, then the flags; then validates the
 * fields in `mask` and every field the user set. 0 ok, otherwise prints
 * the error and returns -1. */
int cli_params_finish(cli_params *cp, unsigned mask);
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
/* "version" (of vibroforce) and "model": an object with every model
 * parameter under its column name
 * (M_kg, mu_static_forward...), the inputs the result is for. */
void cli_json_model(cli_json *j, const vf_params *p);
/* the same with only the fields in mask (VF_PARAM_BIT): those the command uses */
void cli_json_model_fields(cli_json *j, const vf_params *p, unsigned mask);

/* ---- the one option table and loop (cli_opts.c) ---- */

/* A flag of a command. `arg` is its metavariable (NULL: a switch); `unit`
 * the SI unit of a number it takes ("m", "rad/s", "N", "Pa", ...), whose
 * value the loop parses with cli_parse_quantity and hands over in SI, ""
 * for a dimensionless number, NULL for text the command parses itself.
 * `help` NULL lists the flag with the entry before it. */
typedef struct cli_flag {
    const char *name;
    int code;
    const char *arg;
    const char *unit;
    const char *help;
} cli_flag;

/* A flag refused with a reason instead of "unknown option" (design's --k:
 * it is designed, not given). Not listed in the help. */
typedef struct cli_refusal {
    const char *name, *why;
} cli_refusal;

/* What the help says of a model field instead of its default. */
typedef struct cli_param_note {
    vf_param_field field;
    const char *text;
} cli_param_note;

typedef struct cli_command {
    const char *name;        /* "steady" */
    const char *usage;       /* the usage lines and what the command does */
    const cli_flag *flags;   /* the command's own, ending with {0} */
    unsigned params;         /* model fields accepted as flags (VF_PARAM_BIT) */
    unsigned required;       /* of them, the ones the help calls required */
    int params_file;         /* --params FILE */
    int json;                /* --json */
    int positionals;         /* 0: none allowed; 1: the command takes them */
    int hook_params;         /* the callback sees a model flag first */
    int model_text;          /* the callback sees a model flag's text before it is
                                read as a number (a distribution, uq_opts.h) */
    const cli_refusal *refused;
    const cli_param_note *notes;
    const char *epilog;      /* after the options */
} cli_command;

/* The callback of cli_parse: a flag's code, its text and, for a flag with a
 * unit, its value in SI (NaN otherwise). Returns 0 when taken, -1 on bad
 * input (reported). With hook_params a model field arrives first as
 * CLI_CODE_PARAM + field; 1 then lets the loop record it as usual. */
enum { CLI_CODE_PARAM = 0x30000, CLI_CODE_TEXT = 0x40000 };
typedef int (*cli_flag_fn)(void *user, int code, const char *arg, double value);
/* With model_text every model flag (a field or a shorthand) arrives first as
 * CLI_CODE_TEXT + i with its text as given and a NaN value, before the loop
 * reads it as a number; cli_model_flag_name(i) is its name ("mu-forward").
 * The callback returns 0 when it took the text, 1 to let the loop go on
 * (read the number, then hook_params, then record it), -1 on bad input. */
const char *cli_model_flag_name(int i);

enum { CLI_PARSE_OK = 0, CLI_PARSE_HELP = 1, CLI_PARSE_BAD = -1 };
/* Parses argv against the command's table: its flags (to fn), the model
 * flags it accepts (recorded into cp), --params, --json, -h / --help
 * (prints the help, returns CLI_PARSE_HELP) and, unless the command takes
 * positionals, refuses them. */
int cli_parse(const cli_command *c, int argc, char **argv, cli_params *cp, int *json,
              cli_flag_fn fn, void *user);
/* The help generated from the table; the defaults are those in cp. */
void cli_print_help(const cli_command *c, const cli_params *cp);

/* A number with an optional unit suffix, converted to SI: `si` is the SI
 * unit ("rad/s": rad/s, rpm; "m": m, mm, um; "kg": kg, g, mg; "N": N, mN,
 * uN; "Pa": Pa, kPa, MPa, GPa; "N/m": N/m, N/mm; "N s/m": Ns/m); "" or
 * NULL: a plain number. No space between number and unit; an unknown unit
 * is refused with the accepted ones. 0 or -1 with the reason in why. */
int cli_parse_quantity(const char *text, const char *si, double *out, char *why, size_t n);
/* The same for flag --flag, reporting the error. */
int cli_flag_quantity(const char *flag, const char *text, const char *si, double *out);
/* 1 if word is a unit suffix accepted for `si` */
int cli_unit_word(const char *si, const char *word);
/* rad/s to rpm, for text output */
double cli_rpm(double omega_rad_s);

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
int cmd_statuses(int argc, char **argv);
int cmd_uq(int argc, char **argv);
int cmd_planar(int argc, char **argv);

/* the columns of a simulate --out trace (cmd_simulate.c writes them, fit
 * --trace reads t_s and force_n from such a file and ignores the others) */
#define CLI_SIM_TRACE_COLUMNS                                                               \
    "t_s,theta_rad,x_platform_m,v_platform_m_s,x_object_m,v_object_m_s,deformation_m,"   \
    "force_n,platform_mode,object_mode,contact"

#endif
