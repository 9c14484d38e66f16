/* cmd_sweep.c - `vibroforce sweep`: a study (study.h) from an INI study
 * file and/or flags, run to CSV by sweep_run.c. */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "ini_file.h"
#include "design_opts.h"
#include "out_file.h"
#include "sweep_file.h"
#include "sweep_run.h"

enum {
    OPT_STUDY = OPT_COMMAND_FIRST,
    OPT_QUANTITY,
    OPT_AXIS_FIRST, /* + VF_AX_* */
    OPT_AXIS_LAST = OPT_AXIS_FIRST + VF_AX_COUNT - 1,
    OPT_OUT,
    OPT_RESUME,
    OPT_THREADS,
    OPT_SHARD,
    OPT_NAME,
    OPT_QUIET,
    OPT_POINTS,
    OPT_PHASE,
    OPT_L,
    OPT_H0
};

/* Opens the --points file as a stream; 0 with *out, or the exit code after the message. */
static int points_open(const char *path, FILE **out)
{
    struct stat st;
    int kind;
    char err[800];
    const int fd = cli_input_open("points file", path, &st, &kind, err, sizeof err);
    if (fd < 0) {
        if (kind == 1)
            cli_error_io("--points: %s", err);
        else
            cli_error("--points: %s", err);
        return kind == 1 ? EXIT_RUNTIME : EXIT_BAD_INPUT;
    }
    FILE *f = fdopen(fd, "r");
    if (!f) {
        close(fd);
        cli_error_io("--points: %s: %s", path, strerror(errno));
        return EXIT_RUNTIME;
    }
    *out = f;
    return 0;
}

/* The line of column names (line `lineno`) into s->pcol and s->npcols; 0 or the exit code. */
static int points_columns(char *line, const char *path, long lineno, vf_study *s)
{
    int col = 0, rc = 0;
    char *p = line;
    for (;;) {
        char *e = p + strcspn(p, ",");
        const char save = *e;
        *e = '\0';
        while (*p == ' ')
            ++p;
        for (char *t = e; t > p && t[-1] == ' ';)
            *--t = '\0';
        const int a = vf_study_axis_from_name(p);
        if (a < 0 || a >= VF_AX_FORCE || col >= VF_AX_COUNT) {
            cli_error("%s:%ld: column %d: '%.60s' is not a model parameter (columns are "
                      "named like the flags: k, omega, mu, mu-forward, m, ...)",
                      path, lineno, col + 1, p);
            rc = EXIT_BAD_INPUT;
            break;
        }
        for (int k = 0; k < col; ++k)
            if (s->pcol[k] == a) {
                cli_error("%s:%ld: column %d: '%s' is column %d too", path, lineno,
                          col + 1, p, k + 1);
                rc = EXIT_BAD_INPUT;
            }
        if (rc)
            break;
        s->pcol[col++] = a;
        if (save != ',')
            break;
        p = e + 1;
    }
    s->npcols = col;
    return rc;
}

/* Room in s->pts for one more row (up to 2.5e6 values in all); 0 or the exit code. */
static int points_grow(vf_study *s, long *cap, const char *path, long lineno)
{
    if (s->npts < *cap)
        return 0;
    *cap = *cap ? 2 * *cap : 1024;
    if ((double)*cap * s->npcols > 2.5e6)
        *cap = (long)(2.5e6 / s->npcols) + 1;
    double *np = realloc(s->pts, (size_t)*cap * (size_t)s->npcols * sizeof *np);
    if (!np || s->npts >= *cap) {
        cli_error(np ? "%s:%ld: more than 2.5e6 values: a sweep file's header holds them all"
                     : "%s:%ld: out of memory",
                  path, lineno);
        if (np)
            s->pts = np;
        return np ? EXIT_BAD_INPUT : EXIT_RUNTIME;
    }
    s->pts = np;
    return 0;
}

/* One row of numbers (line `lineno`) into point s->npts; 0 or the exit code. */
static int points_row(char *p, const char *path, long lineno, vf_study *s)
{
    for (int col = 0; col < s->npcols; ++col) {
        const size_t w = strcspn(p, ",");
        const char save = p[w];
        p[w] = '\0';
        char why[200];
        double v;
        if (cli_parse_double(p, &v, why, sizeof why) != 0) {
            cli_error("%s:%ld: column %d (%s): '%.40s' %s", path, lineno, col + 1,
                      vf_study_axis_name(s->pcol[col]), p,
                      p[0] ? "is not a finite number" : "is empty");
            return EXIT_BAD_INPUT;
        }
        s->pts[s->npts * s->npcols + col] = v;
        if (col + 1 < s->npcols && save != ',') {
            cli_error("%s:%ld: column %d (%s) is missing: the row has %d of %d columns", path,
                      lineno, col + 2, vf_study_axis_name(s->pcol[col + 1]), col + 1,
                      s->npcols);
            return EXIT_BAD_INPUT;
        }
        if (col + 1 == s->npcols && save == ',') {
            cli_error("%s:%ld: column %d: more cells than the %d columns", path, lineno,
                      col + 2, s->npcols);
            return EXIT_BAD_INPUT;
        }
        p += w + 1;
    }
    return 0;
}

/* Reads the lines (comments, the column line, then the rows) into s; 0 or the exit code. */
static int points_lines(FILE *f, const char *path, vf_study *s)
{
    char line[65536];
    long lineno = 0, cap = 0;
    int rc = 0, have_cols = 0;
    while (!rc && fgets(line, sizeof line, f)) {
        ++lineno;
        const size_t l = strcspn(line, "\r\n");
        if (line[l] == '\0' && !feof(f)) {
            cli_error("%s:%ld: a line longer than %zu bytes", path, lineno, sizeof line - 2);
            rc = EXIT_BAD_INPUT;
            break;
        }
        line[l] = '\0';
        if (line[0] == '#' || line[0] == '\0')
            continue;
        if (!have_cols) {
            rc = points_columns(line, path, lineno, s);
            have_cols = 1;
            continue;
        }
        rc = points_grow(s, &cap, path, lineno);
        if (!rc)
            rc = points_row(line, path, lineno, s);
        if (!rc)
            ++s->npts;
    }
    return rc;
}

/* The points read: at least one, and a path that a header can name; 0 or the exit code. */
static int points_check(const char *path, vf_study *s)
{
    if (!s->npts) {
        cli_error("%s: no points (a line of column names, then one row per point)", path);
        return EXIT_BAD_INPUT;
    }
    char why[200];
    if (cli_text_check(path, 1024, why, sizeof why) != 0) {
        cli_error("--points: %s", why);
        return EXIT_BAD_INPUT;
    }
    snprintf(s->psource, sizeof s->psource, "points file %s", path);
    return 0;
}

/* --points FILE.csv into s: 0, or the exit code (message printed, naming
 * the file, line and column) */
static int read_points(const char *path, vf_study *s)
{
    FILE *f;
    int rc = points_open(path, &f);
    if (rc)
        return rc;
    rc = points_lines(f, path, s);
    if (!rc && ferror(f)) {
        cli_error_io("--points: %s: %s", path, strerror(errno));
        rc = EXIT_RUNTIME;
    }
    fclose(f);
    if (!rc)
        rc = points_check(path, s);
    if (rc) {
        free(s->pts);
        s->pts = NULL;
        s->npts = 0;
    }
    return rc;
}

typedef struct {
    vf_study *s;
    cli_params *cp;
    char axis_origin[VF_AX_COUNT][600];
    char quantity_origin[600];
    int quantity_set;
    char design_where[600]; /* where a [design] key is, "" if none */
    char planar_where[600]; /* where a [planar] key or flag is, "" if none */
    char planar_origin[VF_PLANAR_PHASE + 1][600]; /* each geometry field's, by vf_planar_field */
    int have_motor_y;
} study_load;

static const char *const study_keys[] = {"name", "quantity", "description", NULL};
static const char *const solver_keys[] = {"residual_tol", "max_iterations", NULL};
static const char *const planar_keys[] = {"l", "h0", "phase", "motor_x", "motor_y",
                                          "inertia", NULL};

/* A sense axis in words: same +1, opposite -1, both (opposite first) */
static const char *sense_spec(const char *text)
{
    return strcmp(text, "same") == 0       ? "1"
           : strcmp(text, "opposite") == 0 ? "-1"
           : strcmp(text, "both") == 0     ? "-1,1"
                                           : NULL;
}

/* a [planar] key or geometry flag into s->planar, from `origin` */
static int planar_set(study_load *L, const char *key, double v, const char *origin, char *err,
                      size_t n)
{
    vf_planar *pl = &L->s->planar;
    static const struct {
        const char *key;
        vf_planar_field field;
        size_t offset; /* of its double in vf_planar */
    } keys[] = {{"l", VF_PLANAR_L, offsetof(vf_planar, l_m)},
                {"h0", VF_PLANAR_H0, offsetof(vf_planar, h0_m)},
                {"motor_x", VF_PLANAR_MOTOR_X, offsetof(vf_planar, motor_x_m)},
                {"motor_y", VF_PLANAR_MOTOR_Y, offsetof(vf_planar, motor_y_m)},
                {"inertia", VF_PLANAR_INERTIA, offsetof(vf_planar, inertia_kg_m2)},
                {"phase", VF_PLANAR_PHASE, offsetof(vf_planar, phase_rad)}};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; ++i) {
        if (strcmp(key, keys[i].key) != 0)
            continue;
        snprintf(L->planar_origin[keys[i].field], sizeof L->planar_origin[0], "%s", origin);
        *(double *)(void *)((char *)pl + keys[i].offset) = v;
        /* the motors sit at l / 4 unless placed */
        if (keys[i].field == VF_PLANAR_L && !L->have_motor_y)
            pl->motor_y_m = v / 4.0;
        if (keys[i].field == VF_PLANAR_MOTOR_Y)
            L->have_motor_y = 1;
        return 0;
    }
    snprintf(err, n, "unknown key");
    return -1;
}

static int study_key(void *user, const char *section, const char *key, const char *value,
                     const char *where, char *err, size_t n)
{
    study_load *L = user;
    if (strcmp(section, "study") == 0) {
        if (strcmp(key, "name") == 0) {
            if (cli_text_check(value, sizeof L->s->name, err, n) != 0)
                return -1;
            snprintf(L->s->name, sizeof L->s->name, "%s", value);
        } else if (strcmp(key, "quantity") == 0) {
            if (vf_quantity_parse(value, &L->s->quantity) != 0) {
                snprintf(err, n,
                         "'%s' is not one of steady, kc, omega, onset, design, locomotion, planar",
                         value);
                return -1;
            }
            L->quantity_set = 1;
            snprintf(L->quantity_origin, sizeof L->quantity_origin, "%s: [study] quantity", where);
        }
        return 0; /* description: for people */
    }
    if (strcmp(section, "planar") == 0) {
        double v;
        if (!L->planar_where[0])
            snprintf(L->planar_where, sizeof L->planar_where, "%s: [planar] %s", where, key);
        /* plain SI numbers, as everywhere in a study file */
        if (cli_parse_double(value, &v, err, n) != 0)
            return -1;
        char origin[600];
        snprintf(origin, sizeof origin, "%.500s: [planar] %s", where, key);
        return planar_set(L, key, v, origin, err, n);
    }
    if (strcmp(section, "grid") == 0) {
        const int a = vf_study_axis_from_name(key);
        if (a >= 0) {
            if (a == VF_AX_SENSE && !sense_spec(value)) {
                snprintf(err, n, "'%s' is not one of same, opposite, both", value);
                return -1;
            }
            const char *spec = a == VF_AX_SENSE ? sense_spec(value) : value;
            vf_error ae;
            if (vf_axis_parse(spec, &L->s->axis[a], &ae) != VF_OK) {
                snprintf(err, n, "%s", ae.message);
                return -1;
            }
            L->s->axis_set[a] = 1;
            snprintf(L->axis_origin[a], sizeof L->axis_origin[a], "%s: [grid] %s", where, key);
        }
        return 0;
    }
    if (strcmp(section, "design") == 0) {
        if (!L->design_where[0])
            snprintf(L->design_where, sizeof L->design_where, "%s", where);
        if (cli_design_set(&L->s->design, key, value, err, n) != 0)
            return -1;
        if (strcmp(key, "margin") == 0 && !L->s->axis_set[VF_AX_MARGIN])
            vf_axis_single(&L->s->axis[VF_AX_MARGIN], L->s->design.margin);
        return 0;
    }
    if (strcmp(section, "solver") == 0) {
        double v;
        if (cli_parse_double(value, &v, err, n) != 0)
            return -1;
        if (strcmp(key, "residual_tol") == 0) {
            if (!(v > 0.0 && v < 1.0)) {
                snprintf(err, n, "must be in (0, 1), got %s", value);
                return -1;
            }
            L->s->opts.residual_tol = v;
        } else {
            if (!(v >= 1.0 && v <= 10000.0 && v == floor(v))) {
                snprintf(err, n, "must be an integer in [1, 10000], got %s", value);
                return -1;
            }
            L->s->opts.max_iterations = (int)v;
        }
        return 0;
    }
    return cli_params_ini_key(L->cp, section, key, value, where, err, n);
}

extern const cli_ini_section cli_param_sections[3];

static cli_flag sweep_flags[16 + VF_AX_COUNT];

static const cli_command sweep_cmd = {
    .name = "sweep",
    .usage = "Usage: vibroforce sweep [--study FILE.ini] [OPTION]... --out FILE.csv\n"
             "Run a parameter study to CSV: one row per grid point, each with its status.\n"
             "Grid values are plain SI numbers.\n",
    .flags = sweep_flags,
    .params_file = 1,
    .epilog = "Interrupting (SIGINT, SIGTERM) gives the chains in flight 3 s to finish, writes\n"
              "what is complete and exits 130 / 143; --resume then gives the same bytes as an\n"
              "uninterrupted run (it checks every chain against its checksum and recomputes\n"
              "from the first that does not match).\n",
};

static void build_flags(void)
{
    int n = 0;
    sweep_flags[n++] = (cli_flag){"study", OPT_STUDY, "FILE", NULL,
                                  "INI study: [study] name quantity, [grid] the axes, [solver] "
                                  "residual_tol max_iterations, [design], and the model sections "
                                  "[platform] [manipulator] [object]"};
    sweep_flags[n++] = (cli_flag){"quantity", OPT_QUANTITY, "Q", NULL,
                                  "steady (k x omega x b), kc (omega x b), omega (force x k x b), "
                                  "onset (object-mass), design (margin x force; settings in the "
                                  "file's [design]), locomotion (omega: the free platform's "
                                  "drift and speed) or planar (omega-d x omega-e x sense: the "
                                  "planar platform, its geometry from --l --h0 --phase or the "
                                  "file's [planar] l h0 phase motor_x motor_y inertia)"};
    for (int a = 0; a < VF_AX_COUNT; ++a)
        sweep_flags[n++] = (cli_flag){vf_study_axis_name(a), OPT_AXIS_FIRST + a,
                                      a == VF_AX_SENSE ? "S" : "GRID", NULL,
                                      a == VF_AX_SENSE
                                          ? "planar: same, opposite (default) or both "
                                            "(opposite first)" :
                                      a == 0 ? "an axis: a value, a list a,b,c, lin:START:STOP:N or "
                                               "log:START:STOP:N (flags override the study file). "
                                               "Axes beyond the quantity's own are outer axes with a "
                                               "column each; of two axes naming one coefficient the "
                                               "more specific wins"
                                             : NULL};
    sweep_flags[n++] = (cli_flag){"out", OPT_OUT, "FILE.csv", NULL,
                                  "the result; it appears only when complete, rows are written to "
                                  "FILE.csv.partial meanwhile; - (stdout), a device or a pipe is "
                                  "written through"};
    sweep_flags[n++] = (cli_flag){"resume", OPT_RESUME, NULL, NULL,
                                  "continue FILE.csv.partial after an interruption"};
    sweep_flags[n++] = (cli_flag){"threads", OPT_THREADS, "N", NULL,
                                  "worker threads (default: all cores); the output is "
                                  "byte-identical for every N"};
    sweep_flags[n++] = (cli_flag){"shard", OPT_SHARD, "I/N", NULL,
                                  "compute the I-th of N disjoint parts (join them with vibroforce "
                                  "merge)"};
    sweep_flags[n++] = (cli_flag){"points", OPT_POINTS, "FILE.csv", NULL,
                                  "evaluate these points instead of a grid (a sample file from "
                                  "SALib, say): a first line of column names named like the model "
                                  "flags (mu,m,omega,...), then one row of plain SI numbers per "
                                  "point; '#' lines are comments. The other axes take one value "
                                  "each"};
    sweep_flags[n++] = (cli_flag){"phase", OPT_PHASE, "P", "",
                                  "planar: as for vibroforce planar"};
    sweep_flags[n++] = (cli_flag){"l", OPT_L, "L", "m", "planar: as for vibroforce planar"};
    sweep_flags[n++] = (cli_flag){"h0", OPT_H0, "H", "m", "planar: as for vibroforce planar"};
    sweep_flags[n++] = (cli_flag){"name", OPT_NAME, "NAME", NULL,
                                  "the study's name when there is no --study file"};
    sweep_flags[n++] = (cli_flag){"quiet", OPT_QUIET, NULL, NULL, "no progress on stderr"};
    sweep_flags[n] = (cli_flag){0};
}

typedef struct {
    const char *study_path, *axis_text[VF_AX_COUNT], *quantity_text, *name, *points_path;
    sweep_run_options ro;
    double planar_v[3];  /* --phase, --l, --h0 */
    int planar_set[3];
} sweep_args;

static int sweep_flag(void *user, int code, const char *arg, double v)
{
    sweep_args *a = user;
    long n;
    (void)v;
    if (code >= OPT_AXIS_FIRST && code <= OPT_AXIS_LAST) {
        const int ax = code - OPT_AXIS_FIRST;
        if (ax == VF_AX_SENSE && !sense_spec(arg)) {
            cli_error("sweep: --sense: '%s' is not one of same, opposite, both", arg);
            return -1;
        }
        a->axis_text[ax] = ax == VF_AX_SENSE ? sense_spec(arg) : arg;
        return 0;
    }
    if (code == OPT_PHASE || code == OPT_L || code == OPT_H0) {
        const int k = code - OPT_PHASE;
        a->planar_v[k] = v;
        a->planar_set[k] = 1;
        return 0;
    }
    switch (code) {
    case OPT_STUDY: a->study_path = arg; return 0;
    case OPT_QUANTITY: a->quantity_text = arg; return 0;
    case OPT_OUT: a->ro.out = arg; return 0;
    case OPT_RESUME: a->ro.resume = 1; return 0;
    case OPT_QUIET: a->ro.quiet = 1; return 0;
    case OPT_NAME: a->name = arg; return 0;
    case OPT_POINTS: a->points_path = arg; return 0;
    case OPT_THREADS:
        if (cli_flag_long("threads", arg, 1, 4096, &n) != 0)
            return -1;
        a->ro.threads = (int)n;
        return 0;
    case OPT_SHARD: return cli_flag_shard(arg, &a->ro.shard_i, &a->ro.shard_n);
    default:
        return -1;
    }
}

/* The study's defaults before any file or flag: solver, design, planar geometry and name. */
static void study_defaults(vf_study *s)
{
    vf_steady_options_default(&s->opts);
    vf_design_problem_default(&s->design);
    vf_planar_default(&s->planar);
    s->design.force_tol_n = -1.0; /* 1 % of each force unless set */
    snprintf(s->name, sizeof s->name, "cli");
}

/* Loads the --study file: its sections and its model sections; 0 or -1 after the message. */
static int load_study_file(const char *study_path, study_load *L)
{
    const char *grid_keys[VF_AX_COUNT + 1];
    for (int a = 0; a < VF_AX_COUNT; ++a)
        grid_keys[a] = vf_study_axis_name(a);
    grid_keys[VF_AX_COUNT] = NULL;
    const cli_ini_section secs[] = {
        {"study", study_keys},           {"grid", grid_keys},
        {"solver", solver_keys},         {"design", cli_design_keys},
        {"planar", planar_keys},         cli_param_sections[0],
        cli_param_sections[1],           cli_param_sections[2]};
    char err[1024];
    const int r = cli_ini_load("study file", study_path, secs, 8, study_key, L, err, sizeof err);
    if (r != 0) {
        cli_ini_report(r, err);
        return -1;
    }
    return 0;
}

/* The model and study from --params, then --study, then the flags; 0 or -1 after the message. */
static int load_files(const char *study_path, cli_params *cp, study_load *L)
{
    /* the model: defaults, --params, the study file's model sections, flags */
    if (cp->params_path) {
        const char *pp = cp->params_path;
        cp->params_path = NULL;
        char err[1024];
        cp->ini_layer = CLI_LAYER_PARAMS;
        const int r = cli_ini_load("params file", pp, cli_param_sections, 3, cli_params_ini_key,
                                   cp, err, sizeof err);
        if (r != 0) {
            cli_ini_report(r, err);
            return -1;
        }
    }
    cp->ini_layer = CLI_LAYER_STUDY;
    if (study_path && load_study_file(study_path, L) != 0)
        return -1;
    if (cli_params_load(cp) != 0)
        return -1;
    L->s->params = cp->p;
    return 0;
}

/* --name and --quantity over the study file's (a quantity is required); 0 or -1 */
static int apply_name_quantity(const sweep_args *A, study_load *L)
{
    vf_study *s = L->s;
    if (A->name) {
        char why[200];
        if (cli_text_check(A->name, sizeof s->name, why, sizeof why) != 0) {
            cli_error("--name: %s", why);
            return -1;
        }
        snprintf(s->name, sizeof s->name, "%s", A->name);
    }
    if (A->quantity_text) {
        if (vf_quantity_parse(A->quantity_text, &s->quantity) != 0) {
            cli_error("--quantity: '%s' is not one of steady, kc, omega, onset, design, locomotion, planar",
                      A->quantity_text);
            return -1;
        }
        L->quantity_set = 1;
        snprintf(L->quantity_origin, sizeof L->quantity_origin, "--quantity");
    }
    if (!L->quantity_set) {
        cli_error("sweep: missing --quantity (or [study] quantity in --study)");
        return -1;
    }
    return 0;
}

/* --phase, --l and --h0 into the planar geometry, over the study file's [planar]. */
static void apply_planar_flags(const sweep_args *A, study_load *L)
{
    static const char *const keys[3] = {"phase", "l", "h0"};
    for (int k = 0; k < 3; ++k)
        if (A->planar_set[k]) {
            char err[200];
            char origin[16];
            snprintf(origin, sizeof origin, "--%s", keys[k]);
            if (!L->planar_where[0])
                snprintf(L->planar_where, sizeof L->planar_where, "%s", origin);
            planar_set(L, keys[k], A->planar_v[k], origin, err, sizeof err);
        }
}

/* The planar geometry and [design] only for the quantities that use them; 0 or -1 */
static int check_sections_used(const study_load *L)
{
    const vf_study *s = L->s;
    if (L->planar_where[0] && s->quantity != VF_Q_PLANAR) {
        cli_error("%s: the planar geometry applies to quantity planar only, and this study's is "
                  "%s (%s)",
                  L->planar_where, vf_quantity_str(s->quantity), L->quantity_origin);
        return -1;
    }
    if (L->design_where[0] && s->quantity != VF_Q_DESIGN) {
        cli_error("%s: [design] applies to quantity design only, and this study's is %s (%s)",
                  L->design_where, vf_quantity_str(s->quantity), L->quantity_origin);
        return -1;
    }
    return 0;
}

/* The grid flags over the study file's [grid], noting each origin; 0 or -1 after the message. */
static int apply_axis_flags(const sweep_args *A, study_load *L)
{
    vf_study *s = L->s;
    for (int a = 0; a < VF_AX_COUNT; ++a) {
        if (!A->axis_text[a])
            continue;
        vf_error err;
        if (vf_axis_parse(A->axis_text[a], &s->axis[a], &err) != VF_OK) {
            cli_error("--%s: %s", vf_study_axis_name(a), err.message);
            return -1;
        }
        s->axis_set[a] = 1;
        snprintf(L->axis_origin[a], sizeof L->axis_origin[a], "--%s", vf_study_axis_name(a));
    }
    return 0;
}

/* A bad planar geometry field, blamed where it was given; 0, or -1 after the message. */
static int check_planar_origins(const study_load *L)
{
    /* the planar geometry, each field blamed where it was given (the
     * study's own check would name it as a flag) */
    const vf_study *s = L->s;
    if (s->quantity == VF_Q_PLANAR && s->axis_set[VF_AX_OMEGA_D] && s->axis_set[VF_AX_OMEGA_E]) {
        vf_error pe;
        if (vf_study_planar_check(s, &pe) != VF_OK && pe.kind == VF_INPUT_PLANAR &&
            pe.id >= VF_PLANAR_L && pe.id <= VF_PLANAR_PHASE && L->planar_origin[pe.id][0]) {
            cli_error("%s: %s", L->planar_origin[pe.id], pe.message);
            return -1;
        }
    }
    return 0;
}

/* The study's own check (an axis blamed where it was given), then --shard; 0 or -1 */
static int check_study(study_load *L, const sweep_run_options *ro)
{
    vf_study *s = L->s;
    int layer[VF_AX_COUNT];
    for (int a = 0; a < VF_AX_COUNT; ++a)
        layer[a] = strncmp(L->axis_origin[a], "--", 2) == 0 ? CLI_LAYER_FLAGS : CLI_LAYER_STUDY;
    int from[VF_AX_COUNT];
    sweep_study_keep_specific(s, L->cp, layer, from);
    for (int a = 0; a < VF_AX_COUNT; ++a)
        if (from[a] >= 0) /* an axis made from the model: blamed where that was given */
            snprintf(L->axis_origin[a], sizeof L->axis_origin[a], "%s", L->cp->origin[from[a]]);
    vf_error err;
    if (vf_study_check(s, &err) != VF_OK) {
        const int bad = err.id;
        if (err.kind == VF_INPUT_AXIS && s->axis_set[bad])
            cli_error("%s: %s", L->axis_origin[bad], err.message);
        else if (err.kind == VF_INPUT_AXIS)
            cli_error("--%s: %s", err.name, err.message);
        else
            cli_error("sweep: %s", err.message);
        return -1;
    }
    if (ro->shard_n > s->chains) {
        cli_error("--shard: %ld parts for a study of %ld chains", ro->shard_n, s->chains);
        return -1;
    }
    return 0;
}

/* After the flags are parsed: builds the study, checks it and runs it; the exit code. */
static int sweep_study(const sweep_args *A, cli_params *cp, study_load *L)
{
    vf_study *s = L->s;
    int rc = EXIT_BAD_INPUT;
    sweep_run_options ro = A->ro;
    if (!ro.out) {
        cli_error("sweep: missing required flag --out FILE.csv");
        return rc;
    }
    if (load_files(A->study_path, cp, L) != 0 || apply_name_quantity(A, L) != 0)
        return rc;
    apply_planar_flags(A, L);
    if (check_sections_used(L) != 0 || apply_axis_flags(A, L) != 0)
        return rc;
    if (A->points_path && (rc = read_points(A->points_path, s)) != 0)
        return rc;
    if (check_planar_origins(L) != 0)
        return EXIT_BAD_INPUT; /* (with --points read, rc was 0: it exited 0) */
    if (check_study(L, &ro) != 0)
        return EXIT_BAD_INPUT;
    if (ro.threads == 0) {
        const long nc = sysconf(_SC_NPROCESSORS_ONLN);
        ro.threads = nc > 0 ? (int)nc : 1;
    }
    return sweep_run(s, &ro);
}

int cmd_sweep(int argc, char **argv)
{
    build_flags();
    cli_params cp;
    cli_params_init(&cp);
    vf_study *s = calloc(1, sizeof *s);
    study_load L;
    memset(&L, 0, sizeof L);
    L.s = s;
    L.cp = &cp;
    if (!s) {
        cli_error("sweep: out of memory");
        return EXIT_RUNTIME;
    }
    study_defaults(s);
    sweep_args A = {.ro = {NULL, 0, 0, 0, 1, 1}};
    int rc, json = 0;
    const int pr = cli_parse(&sweep_cmd, argc, argv, &cp, &json, sweep_flag, &A);
    if (pr != CLI_PARSE_OK)
        rc = pr == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    else
        rc = sweep_study(&A, &cp, &L);
    vf_study_free(s);
    return rc;
}
