/* cmd_fit.c - `vibroforce fit`: calibration of the model from measured runs
 * (fit.h; docs/model.md section 11). Reads a run table (--data) and raw
 * force logs (--trace), fits the chosen parameters with their uncertainty
 * and certifies every run at the fitted parameters; prints text or JSON,
 * writes the fitted model as a params file (--out) and the
 * measured-versus-predicted figure (--plot). Every output file is written
 * under a temporary name in its folder and renamed into place. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../decimal.h"
#include "cli.h"
#include "out_file.h"
#include "vibroforce/fit.h"
#include "vibroforce/version.h"

enum {
    OPT_FIT = OPT_COMMAND_FIRST,
    OPT_DATA,
    OPT_TRACE,
    OPT_OUT,
    OPT_PLOT,
    OPT_THREADS,
    OPT_MAXIT,
    OPT_MAXCOND,
    OPT_SOLVER
};

/* ---- runs and where they came from ----------------------------------------- */

typedef struct {
    vf_fit_run *run;
    char (*origin)[320];   /* "runs.csv:4", "trace log.csv" */
    vf_trace_stats *trace; /* per run; samples == 0 if not a trace */
    long n, cap;
} run_list;

static vf_fit_run *add_run(run_list *l, const char *origin)
{
    if (l->n == l->cap) {
        const long cap = l->cap ? 2 * l->cap : 64;
        vf_fit_run *r = realloc(l->run, sizeof *r * (size_t)cap);
        if (r)
            l->run = r;
        char(*o)[320] = realloc(l->origin, sizeof *o * (size_t)cap);
        if (o)
            l->origin = o;
        vf_trace_stats *t = realloc(l->trace, sizeof *t * (size_t)cap);
        if (t)
            l->trace = t;
        if (!r || !o || !t)
            return NULL;
        l->cap = cap;
    }
    vf_fit_run *r = &l->run[l->n];
    vf_fit_run_clear(r);
    snprintf(l->origin[l->n], sizeof l->origin[0], "%s", origin);
    memset(&l->trace[l->n], 0, sizeof l->trace[0]);
    ++l->n;
    return r;
}

/* ---- CSV --------------------------------------------------------------------- */

#define MAX_COLS 32

/* splits line into trimmed cells in place; returns the count, -1 if too many */
static int split(char *line, char **cell)
{
    int n = 0;
    char *s = line;
    for (;;) {
        if (n == MAX_COLS)
            return -1;
        char *e = strchr(s, ',');
        if (e)
            *e = '\0';
        while (*s == ' ' || *s == '\t')
            ++s;
        char *z = s + strlen(s);
        while (z > s && (z[-1] == ' ' || z[-1] == '\t' || z[-1] == '\r' || z[-1] == '\n'))
            *--z = '\0';
        cell[n++] = s;
        if (!e)
            return n;
        s = e + 1;
    }
}

/* the next line that is not blank or a comment; 0 at the end */
static int next_line(FILE *f, char *buf, size_t n, long *lineno)
{
    while (fgets(buf, (int)n, f)) {
        ++*lineno;
        const char *s = buf;
        while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n')
            ++s;
        if (*s && *s != '#')
            return 1;
    }
    return 0;
}

enum { C_OMEGA, C_K, C_B, C_MO, C_VAL, C_SD = C_VAL + VF_FIT_NQ, C_NROLES = C_SD + VF_FIT_NQ };

static const char *const data_cols[C_NROLES] = {
    "omega_rad_s",    "k_n_per_m",      "b_n_s_per_m",     "object_mass_kg",
    "force_mean_n",   "force_min_n",    "force_max_n",     "k_c_n_per_m",
    "force_mean_sd_n", "force_min_sd_n", "force_max_sd_n", "k_c_sd_n_per_m"};

static const char known_data_cols[] =
    "omega_rad_s, k_n_per_m, b_n_s_per_m, object_mass_kg, force_mean_n, force_min_n, "
    "force_max_n, force_mean_sd_n, force_min_sd_n, force_max_sd_n, k_c_n_per_m, "
    "k_c_sd_n_per_m; SI units";

/* a column of a simulate --out trace other than t_s and force_n */
static int sim_column(const char *name)
{
    const size_t n = strlen(name);
    const char *s = CLI_SIM_TRACE_COLUMNS;
    while (n && *s) {
        const char *e = strchr(s, ',');
        const size_t len = e ? (size_t)(e - s) : strlen(s);
        if (len == n && strncmp(s, name, n) == 0)
            return strcmp(name, "t_s") != 0 && strcmp(name, "force_n") != 0;
        s += len + (e ? 1 : 0);
    }
    return 0;
}

/* an input file (out_file.h: a regular file, recorded as an input), or
 * NULL after printing why: an I/O failure or bad input (cli.h) */
static FILE *open_input(const char *flag, const char *what, const char *path)
{
    struct stat st;
    int kind;
    char err[PATH_MAX + 200];
    const int fd = cli_input_open(what, path, &st, &kind, err, sizeof err);
    if (fd < 0) {
        if (kind == 1)
            cli_error_io("%s: %s", flag, err);
        else
            cli_error("%s: %s", flag, err);
        return NULL;
    }
    FILE *f = fdopen(fd, "r");
    if (!f) {
        cli_error_io("%s: cannot read %s '%s': %s", flag, what, path, strerror(errno));
        close(fd);
    }
    return f;
}

/* a run table's header line: each column's role and each role's column
 * (-1 if absent), with the columns a table needs; 0, or -1 after printing why */
static int data_header_roles(const char *path, long ln, char **cell, int ncol, int *role,
                             int *col_of)
{
    for (int r = 0; r < C_NROLES; ++r)
        col_of[r] = -1;
    for (int c = 0; c < ncol; ++c) {
        role[c] = -1;
        for (int r = 0; r < C_NROLES; ++r)
            if (strcmp(cell[c], data_cols[r]) == 0)
                role[c] = r;
        if (role[c] < 0) {
            cli_error("%s:%ld: column %d: unknown column '%s' (known: %s)", path, ln, c + 1,
                      cell[c], known_data_cols);
            return -1;
        }
        if (col_of[role[c]] >= 0) {
            cli_error("%s:%ld: column %d: '%s' given twice", path, ln, c + 1, cell[c]);
            return -1;
        }
        col_of[role[c]] = c;
    }
    if (col_of[C_OMEGA] < 0) {
        cli_error("%s:%ld: missing column omega_rad_s", path, ln);
        return -1;
    }
    if (col_of[C_VAL + VF_FIT_MEAN] < 0 && col_of[C_VAL + VF_FIT_KC] < 0) {
        cli_error("%s:%ld: missing column force_mean_n (or k_c_n_per_m for critical stiffness "
                  "observations)",
                  path, ln);
        return -1;
    }
    for (int q = 0; q < VF_FIT_NQ; ++q)
        if (col_of[C_SD + q] >= 0 && col_of[C_VAL + q] < 0) {
            cli_error("%s:%ld: column %s without column %s", path, ln, data_cols[C_SD + q],
                      data_cols[C_VAL + q]);
            return -1;
        }
    return 0;
}

/* a row's cells as values by role (NaN where a cell is empty), each parsed
 * and checked for its sign; 0, or -1 after printing why */
static int data_row_values(const char *path, long ln, char **cell, int ncol, const int *role,
                           double *v)
{
    for (int k = 0; k < C_NROLES; ++k)
        v[k] = NAN;
    for (int c = 0; c < ncol; ++c) {
        if (!cell[c][0]) {
            if (role[c] == C_OMEGA) {
                cli_error("%s:%ld: column %d (omega_rad_s): empty", path, ln, c + 1);
                return -1;
            }
            continue; /* not measured / not given */
        }
        char why[300];
        if (cli_parse_double(cell[c], &v[role[c]], why, sizeof why) != 0) {
            cli_error("%s:%ld: column %d (%s): %s", path, ln, c + 1, data_cols[role[c]], why);
            return -1;
        }
        const double x = v[role[c]];
        const int positive = role[c] == C_OMEGA || role[c] == C_K || role[c] >= C_SD ||
                             role[c] == C_VAL + VF_FIT_KC || role[c] == C_VAL + VF_FIT_MEAN;
        if (positive && !(x > 0.0)) {
            cli_error("%s:%ld: column %d (%s): %s must be > 0, got %s", path, ln, c + 1,
                      data_cols[role[c]], role[c] >= C_SD ? "an sd" : "the value", cell[c]);
            return -1;
        }
        if (!positive && !(x >= 0.0)) {
            cli_error("%s:%ld: column %d (%s): must be >= 0, got %s", path, ln, c + 1,
                      data_cols[role[c]], cell[c]);
            return -1;
        }
    }
    return 0;
}

/* fills the run from a row's values by role, refusing an sd without its
 * value; 0, or -1 after printing why */
static int data_row_fill(const char *path, long ln, const double *v, vf_fit_run *r)
{
    r->omega_rad_s = v[C_OMEGA];
    r->k_n_per_m = v[C_K];
    r->b_n_s_per_m = v[C_B];
    r->object_mass_kg = v[C_MO];
    for (int q = 0; q < VF_FIT_NQ; ++q) {
        r->value[q] = v[C_VAL + q];
        r->sd[q] = v[C_SD + q];
        if (isnan(r->value[q]) && !isnan(r->sd[q])) {
            cli_error("%s:%ld: %s without %s", path, ln, data_cols[C_SD + q],
                      data_cols[C_VAL + q]);
            return -1;
        }
    }
    return 0;
}

/* the run's kind: a push (force_mean_n) or a k_c observation (k_c_n_per_m,
 * without k_n_per_m, force_min_n, force_max_n); 0, or -1 after printing why */
static int data_row_kind(const char *path, long ln, const int *col_of, vf_fit_run *r)
{
    const int has_f = !isnan(r->value[VF_FIT_MEAN]), has_kc = !isnan(r->value[VF_FIT_KC]);
    if (has_f == has_kc) {
        cli_error("%s:%ld: a run gives force_mean_n (a push) or k_c_n_per_m (a critical "
                  "stiffness), %s",
                  path, ln, has_f ? "not both" : "and this one gives neither");
        return -1;
    }
    if (has_kc) {
        r->kind = VF_FIT_RUN_KC;
        if (!isnan(r->k_n_per_m)) {
            cli_error("%s:%ld: column %d (k_n_per_m): a k_c observation measures the "
                      "stiffness: leave k_n_per_m empty",
                      path, ln, col_of[C_K] + 1);
            return -1;
        }
        if (!isnan(r->value[VF_FIT_MIN]) || !isnan(r->value[VF_FIT_MAX])) {
            cli_error("%s:%ld: a k_c observation has no force_min_n / force_max_n", path, ln);
            return -1;
        }
    }
    return 0;
}

/* a push's min <= mean <= max, up to the noise: 3 combined sd, or 1 % of
 * the mean where a value has no sd (independent estimates of a push of
 * small ripple may cross within their noise); 0, or -1 after printing why */
static int data_row_order(const char *path, long ln, const vf_fit_run *r)
{
    static const int lo_q[3] = {VF_FIT_MIN, VF_FIT_MEAN, VF_FIT_MIN};
    static const int hi_q[3] = {VF_FIT_MEAN, VF_FIT_MAX, VF_FIT_MAX};
    const int has_f = !isnan(r->value[VF_FIT_MEAN]);
    for (int pr = 0; has_f && pr < 3; ++pr) {
        const int a = lo_q[pr], b = hi_q[pr];
        if (isnan(r->value[a]) || isnan(r->value[b]))
            continue;
        const double tol = !isnan(r->sd[a]) && !isnan(r->sd[b])
                               ? 3.0 * hypot(r->sd[a], r->sd[b])
                               : 0.01 * r->value[VF_FIT_MEAN];
        if (r->value[a] - r->value[b] > tol) {
            cli_error("%s:%ld: %s %g N is above %s %g N by more than %s: not one push's "
                      "forces",
                      path, ln, data_cols[C_VAL + a], r->value[a], data_cols[C_VAL + b],
                      r->value[b],
                      !isnan(r->sd[a]) && !isnan(r->sd[b]) ? "3 combined sd"
                                                           : "1 % of the mean");
            return -1;
        }
    }
    return 0;
}

/* one row of a run table (line ln, split here) as a new run of l, checked
 * as a run; 0, or -1 after printing why */
static int read_data_row(const char *path, long ln, char *line, int ncol, const int *role,
                         const int *col_of, run_list *l)
{
    char *cell[MAX_COLS];
    const int n = split(line, cell);
    if (n != ncol) {
        cli_error("%s:%ld: %d cells, the header has %d", path, ln, n < 0 ? MAX_COLS : n, ncol);
        return -1;
    }
    char origin[320];
    snprintf(origin, sizeof origin, "%.300s:%ld", path, ln);
    vf_fit_run *r = add_run(l, origin);
    if (!r) {
        cli_error("out of memory reading %s", path);
        return -1;
    }
    double v[C_NROLES];
    if (data_row_values(path, ln, cell, ncol, role, v) != 0 ||
        data_row_fill(path, ln, v, r) != 0 || data_row_kind(path, ln, col_of, r) != 0 ||
        data_row_order(path, ln, r) != 0)
        return -1;
    if (vf_fit_run_detached(r)) {
        cli_error("%s:%ld: the measured minimum force %g N is indistinguishable from 0 (%s): "
                  "the manipulator lets go or pushes in impacts, which no steady push "
                  "describes; the run is refused (remove it)",
                  path, ln, r->value[VF_FIT_MIN],
                  isnan(r->sd[VF_FIT_MIN]) ? "below 1 % of the mean" : "within 3 sd of 0");
        return -1;
    }
    return 0;
}

/* reads a run table; 0, -1 bad input, -2 I/O (after printing the error) */
static int read_data(const char *path, run_list *l)
{
    FILE *f = open_input("--data", "run table", path);
    if (!f)
        return -1;
    char line[4096];
    long ln = 0;
    int role[MAX_COLS], col_of[C_NROLES], ncol, rc = -1;
    char *cell[MAX_COLS];
    if (!next_line(f, line, sizeof line, &ln)) {
        cli_error("%s: empty: a header line and one row per run are needed", path);
        goto done;
    }
    ncol = split(line, cell);
    if (ncol < 0) {
        cli_error("%s:%ld: more than %d columns", path, ln, MAX_COLS);
        goto done;
    }
    if (data_header_roles(path, ln, cell, ncol, role, col_of) != 0)
        goto done;
    long rows = 0;
    while (next_line(f, line, sizeof line, &ln)) {
        if (read_data_row(path, ln, line, ncol, role, col_of, l) != 0)
            goto done;
        ++rows;
    }
    if (ferror(f)) {
        cli_error("%s: read error", path);
        rc = -2;
        goto done;
    }
    if (!rows) {
        cli_error("%s: no runs after the header", path);
        goto done;
    }
    rc = 0;
done:
    fclose(f);
    return rc;
}

typedef struct {
    const char *path;
    double omega, k, b;
} trace_spec;

/* A value a vibroforce trace records in its '#' header lines (simulate
 * writes " omega_rad_s=... k_n_per_m=... b_n_s_per_m=..."; key is " name="),
 * NaN if none; the file is left where it was. */
static double header_value(FILE *f, const char *key)
{
    const long pos = ftell(f);
    double w = NAN;
    char buf[2048];
    while (pos >= 0 && fgets(buf, sizeof buf, f) && buf[0] == '#') {
        const char *p = strstr(buf, key);
        if (p) {
            char *e;
            const double v = vf_strtod_dec(p + strlen(key), &e);
            if (e != p + strlen(key) && isfinite(v))
                w = v;
        }
    }
    if (pos >= 0)
        fseek(f, pos, SEEK_SET);
    return w;
}

/* The trace's manipulator: the header's value where the flag is not given
 * (NaN without either: the model's), refused where both are and differ */
static int trace_manipulator(const trace_spec *ts, FILE *f, const char *key, const char *flag,
                             double given, double *out)
{
    const double h = header_value(f, key);
    *out = given;
    if (!isfinite(h))
        return 0;
    if (isnan(given)) {
        *out = h;
        return 0;
    }
    if (!(fabs(h - given) <= 1e-9 * fabs(h))) {
        cli_error("%s: its header says%s%.17g, not --%s %.17g: the trace was made with another "
                  "manipulator",
                  ts->path, key, h, flag, given);
        return -1;
    }
    return 0;
}

/* checks the trace's header against --omega and takes its manipulator into
 * tk, tb (trace_manipulator); 0, or -1 after printing why */
static int trace_header_checks(const trace_spec *ts, FILE *f, double *tk, double *tb)
{
    /* a trace that says at which speed it was made must be cut at that one:
     * at another the fold smears the waveform and the fit is wrong */
    const double hw = header_value(f, " omega_rad_s=");
    if (isfinite(hw) && !(fabs(hw - ts->omega) <= 1e-9 * hw)) {
        cli_error("%s: its header says omega_rad_s=%.17g, not --omega %.17g: the cycles would "
                  "be cut at the wrong period",
                  ts->path, hw, ts->omega);
        return -1;
    }
    if (trace_manipulator(ts, f, " k_n_per_m=", "k", ts->k, tk) != 0 ||
        trace_manipulator(ts, f, " b_n_s_per_m=", "b", ts->b, tb) != 0)
        return -1;
    return 0;
}

/* the log's header line: the column count and the columns of t_s (ct) and
 * force_n (cf), given as -1; 0, or -1 after printing why */
static int trace_columns(const trace_spec *ts, FILE *f, long *ln, int *ct, int *cf, int *ncol)
{
    char line[1024];
    char *cell[MAX_COLS];
    if (!next_line(f, line, sizeof line, ln)) {
        cli_error("%s: empty: a header t_s,force_n and samples are needed", ts->path);
        return -1;
    }
    *ncol = split(line, cell);
    for (int c = 0; c < *ncol; ++c) {
        if (strcmp(cell[c], "t_s") == 0 && *ct < 0)
            *ct = c;
        else if (strcmp(cell[c], "force_n") == 0 && *cf < 0)
            *cf = c;
        else if (sim_column(cell[c]))
            continue; /* a simulate --out trace: the model's own log */
        else {
            cli_error("%s:%ld: column %d: unknown column '%s' (a trace has t_s and force_n, SI "
                      "units, and may have the other columns of a simulate --out trace)",
                      ts->path, *ln, c + 1, cell[c]);
            return -1;
        }
    }
    if (*ct < 0 || *cf < 0) {
        cli_error("%s:%ld: missing column %s", ts->path, *ln, *ct < 0 ? "t_s" : "force_n");
        return -1;
    }
    return 0;
}

/* a force log's samples: the times, the forces and the line of each */
typedef struct {
    double *t, *F;
    long *lines;
    long n, cap;
} trace_samples;

/* doubles the room for samples; 0, or -2 after printing "out of memory" */
static int grow_samples(const trace_spec *ts, trace_samples *s)
{
    s->cap = s->cap ? 2 * s->cap : 4096;
    double *a = realloc(s->t, sizeof *a * (size_t)s->cap),
           *b = realloc(s->F, sizeof *b * (size_t)s->cap);
    long *c = realloc(s->lines, sizeof *c * (size_t)s->cap);
    if (a)
        s->t = a;
    if (b)
        s->F = b;
    if (c)
        s->lines = c;
    if (!a || !b || !c) {
        cli_error("out of memory reading %s", ts->path);
        return -2;
    }
    return 0;
}

/* one sample line (line ln, split here) appended to s: a time given again
 * is dropped, one going back refused; 0, -1 bad input, -2 I/O */
static int trace_sample_row(const trace_spec *ts, long ln, char *line, int ncol, int ct, int cf,
                            trace_samples *s)
{
    char *cell[MAX_COLS];
    const int nc = split(line, cell);
    if (nc != ncol) {
        cli_error("%s:%ld: %d cells, the header has %d", ts->path, ln, nc < 0 ? MAX_COLS : nc,
                  ncol);
        return -1;
    }
    if (s->n == s->cap && grow_samples(ts, s) != 0)
        return -2;
    double *t = s->t, *F = s->F;
    const long n = s->n;
    char why[300];
    for (int k = 0; k < 2; ++k) {
        const int c = k ? cf : ct;
        double *dst = k ? &F[n] : &t[n];
        if (cli_parse_double(cell[c], dst, why, sizeof why) != 0) {
            cli_error("%s:%ld: column %d (%s): %s", ts->path, ln, c + 1, k ? "force_n" : "t_s",
                      why);
            return -1;
        }
    }
    if (n && t[n] == t[n - 1])
        return 0; /* a time given twice (simulate writes an event row where
                     it falls on a sample): the first row stands */
    if (n && !(t[n] > t[n - 1])) {
        cli_error("%s:%ld: column %d (t_s): %.17g is not after %.17g on line %ld: time must "
                  "increase",
                  ts->path, ln, ct + 1, t[n], t[n - 1], s->lines[n - 1]);
        return -1;
    }
    s->lines[s->n++] = ln;
    return 0;
}

/* the samples after the log's header line; 0, -1 bad input, -2 I/O */
static int read_trace_samples(const trace_spec *ts, FILE *f, long *ln, int ncol, int ct, int cf,
                              trace_samples *s)
{
    char line[1024];
    while (next_line(f, line, sizeof line, ln)) {
        const int e = trace_sample_row(ts, *ln, line, ncol, ct, cf, s);
        if (e != 0)
            return e;
    }
    if (ferror(f)) {
        cli_error("%s: read error", ts->path);
        return -2;
    }
    return 0;
}

/* the samples cut into cycles (vf_trace_analyze) and reduced to a new run
 * of l with the manipulator tk, tb; 0, -1 bad input, -2 I/O */
static int trace_to_run(const trace_spec *ts, const trace_samples *s, double tk, double tb,
                        run_list *l)
{
    vf_trace_options o;
    vf_trace_options_default(&o);
    vf_trace_stats st;
    vf_error e;
    if (vf_trace_analyze(s->t, s->F, s->n, ts->omega, &o, &st, &e) != VF_OK) {
        cli_error("%s: %s", ts->path, e.message);
        return -1;
    }
    char origin[320];
    snprintf(origin, sizeof origin, "trace %.300s", ts->path);
    vf_fit_run *r = add_run(l, origin);
    if (!r) {
        cli_error("out of memory");
        return -2;
    }
    l->trace[l->n - 1] = st;
    r->omega_rad_s = ts->omega;
    r->k_n_per_m = tk;
    r->b_n_s_per_m = tb;
    r->value[VF_FIT_MEAN] = st.mean_n;
    r->sd[VF_FIT_MEAN] = st.mean_se_n;
    r->value[VF_FIT_MIN] = st.wave_min_n;
    r->sd[VF_FIT_MIN] = st.wave_min_se_n;
    r->value[VF_FIT_MAX] = st.wave_max_n;
    r->sd[VF_FIT_MAX] = st.wave_max_se_n;
    if (vf_fit_run_detached(r)) {
        cli_error("%s: the cycle-averaged force falls to %g N, within 3 standard errors of 0: "
                  "the manipulator lets go or pushes in impacts, which no steady push describes; "
                  "the trace is refused",
                  ts->path, st.wave_min_n);
        return -1;
    }
    return 0;
}

/* reads a force log and reduces it to one run; 0, -1 bad input, -2 I/O */
static int read_trace(const trace_spec *ts, run_list *l, int *json)
{
    (void)json;
    FILE *f = open_input("--trace", "force log", ts->path);
    if (!f)
        return -1;
    double tk, tb;
    if (trace_header_checks(ts, f, &tk, &tb) != 0) {
        fclose(f);
        return -1;
    }
    trace_samples s = {0};
    long ln = 0;
    int ct = -1, cf = -1, ncol = 0;
    int rc = trace_columns(ts, f, &ln, &ct, &cf, &ncol);
    if (rc == 0)
        rc = read_trace_samples(ts, f, &ln, ncol, ct, cf, &s);
    if (rc == 0)
        rc = trace_to_run(ts, &s, tk, tb, l);
    fclose(f);
    free(s.t);
    free(s.F);
    free(s.lines);
    return rc;
}

/* ---- --fit ------------------------------------------------------------------ */

static int parse_fit(const char *arg, vf_fit_param *q, int *np)
{
    char buf[1024];
    if (snprintf(buf, sizeof buf, "%s", arg) >= (int)sizeof buf) {
        cli_error("--fit: list too long");
        return -1;
    }
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok;
         tok = strtok_r(NULL, ",", &save)) {
        if (*np >= VF_FIT_MAX_PARAMS) {
            cli_error("--fit: at most %d parameters", VF_FIT_MAX_PARAMS);
            return -1;
        }
        char *lo = strchr(tok, ':'), *hi = NULL;
        if (lo) {
            *lo++ = '\0';
            hi = strchr(lo, ':');
            if (!hi) {
                cli_error("--fit: '%s:%s': bounds are NAME:LO:HI", tok, lo);
                return -1;
            }
            *hi++ = '\0';
        }
        vf_error e;
        vf_fit_param *p = &q[*np];
        if (vf_fit_param_from_name(tok, p, &e) != VF_OK) {
            cli_error("--fit: %s", e.message);
            return -1;
        }
        if (lo) {
            char why[300];
            if (cli_parse_double(lo, &p->lo, why, sizeof why) != 0 ||
                cli_parse_double(hi, &p->hi, why, sizeof why) != 0) {
                cli_error("--fit: %s bounds: %s", tok, why);
                return -1;
            }
            if (!(p->lo <= p->hi)) {
                cli_error("--fit: %s: lower bound %s is above upper bound %s", tok, lo, hi);
                return -1;
            }
        }
        ++*np;
    }
    if (!*np) {
        cli_error("--fit: no parameter named");
        return -1;
    }
    return 0;
}

/* ---- output files ------------------------------------------------------------ */

/* the outputs go through cli_out (out_file.h): complete or not at all,
 * checked against the inputs; these print its message */
static int out_open(cli_out *o, const char *path)
{
    char err[PATH_MAX + 200];
    const int rc = cli_out_open(o, path, err, sizeof err);
    if (rc == EXIT_RUNTIME)
        cli_error_io("fit: %s", err);
    else if (rc != 0)
        cli_error("fit: %s", err);
    return rc ? -1 : 0;
}

static int out_commit(cli_out *o)
{
    char err[PATH_MAX + 200];
    if (cli_out_commit(o, err, sizeof err) != 0) {
        cli_error_io("fit: %s", err);
        return -1;
    }
    return 0;
}

static const char *kind_name(const vf_fit_run *r)
{
    return r->kind == VF_FIT_RUN_KC ? "k_c" : "force";
}

static const char *const qcol[VF_FIT_NQ] = {"force_mean_n", "force_min_n", "force_max_n",
                                            "k_c_n_per_m"};

/* the sd a value was weighed with (scaled by chi2 / dof without sd) */
static double used_sd(const vf_fit_result *res, const vf_fit_run *r, int q)
{
    if (res->sd_given)
        return r->sd[q];
    const double s = isfinite(res->reduced_chi2) ? sqrt(res->reduced_chi2) : 1.0;
    return (q == VF_FIT_KC ? 0.01 * r->value[q] : res->sd_assumed_n) * s;
}

/* the fitted model as a params file for every other command, with the
 * covariance in comment lines that start ";@fit " */
static int write_params(const char *path, const vf_fit_result *res, const cli_params *cp,
                        const vf_fit_param *q, int np, long nruns)
{
    cli_out o;
    memset(&o, 0, sizeof o);
    if (out_open(&o, path) != 0)
        return -1;
    FILE *f = o.f;
    const vf_params *p = &res->fitted;
    fprintf(f, "; vibroforce fit: the model calibrated to %ld runs (chi2 %.6g for %ld dof).\n",
            nruns, res->chi2, res->dof);
    fprintf(f, "; Use it with --params in every command. It holds the fitted parameters and\n"
               "; those given to the fit; the others are the defaults. omega is per run.\n");
    fprintf(f, "; The ';@fit' lines give each fitted parameter (flag name) with its value and\n"
               "; standard error, and the covariance of every pair (SI units), for\n"
               "; uncertainty studies: ';@fit value NAME = X', ';@fit standard_error NAME = X',\n"
               "; ';@fit covariance NAME1 NAME2 = X'.\n");
    fprintf(f, ";@fit parameters =");
    for (int j = 0; j < np; ++j)
        fprintf(f, " %s", q[j].name);
    fprintf(f, "\n");
    for (int j = 0; j < np; ++j)
        fprintf(f, ";@fit value %s = %.17g\n", q[j].name, res->value[j]);
    for (int j = 0; j < np; ++j)
        fprintf(f, ";@fit standard_error %s = %.17g\n", q[j].name, res->standard_error[j]);
    for (int i = 0; i < np; ++i)
        for (int j = i; j < np; ++j)
            fprintf(f, ";@fit covariance %s %s = %.17g\n", q[i].name, q[j].name,
                    res->covariance[i * VF_FIT_MAX_PARAMS + j]);
    fprintf(f, ";@fit chi2 = %.17g\n;@fit dof = %ld\n\n", res->chi2, res->dof);
    /* the fitted fields and those the user set; the rest stay the defaults,
     * as in the command that fitted them (the object's mass, for one, is 0 in
     * onset unless given) */
    unsigned fitted = 0;
    for (int j = 0; j < np; ++j)
        fitted |= q[j].fields;
    static const char *const sections[3] = {"platform", "manipulator", "object"};
    for (int sct = 0; sct < 3; ++sct) {
        int any = 0;
        for (int fi = 0; fi < VF_PARAM_COUNT; ++fi) {
            const vf_param_field fl = (vf_param_field)fi;
            if (fl == VF_PARAM_OMEGA || strcmp(vf_param_section(fl), sections[sct]) != 0 ||
                !((fitted & VF_PARAM_BIT(fl)) || cp->set[fl]))
                continue;
            if (!any++)
                fprintf(f, "%s[%s]\n", sct ? "\n" : "", sections[sct]);
            fprintf(f, "%s = %.17g\n", vf_param_key(fl), vf_param_get(p, fl));
        }
    }
    return out_commit(&o);
}

static const char plot_script[] =
    "set datafile separator comma\n"
    "set datafile columnheaders\n"
    "set datafile missing 'nan'\n"
    "set grid lw 0.6 lc rgb '#d0d0d0'\n"
    "set key opaque box lc rgb '#bbbbbb' left top\n"
    "q(s, n) = (strcol('quantity') eq s) ? n : NaN\n"
    "do for [fmt in 'png svg'] {\n"
    "  if (fmt eq 'png') { set terminal pngcairo size 1200,900 font 'Sans,13' enhanced }\n"
    "  else { set terminal svg size 1200,900 font 'Sans,13' enhanced dynamic background "
    "'#ffffff' }\n"
    "  set output (fmt eq 'png' ? png : svg)\n"
    "  set multiplot layout 2,1 title title_text\n"
    "  if (nforce > 0) {\n"
    "    set xlabel 'predicted force (mN)'\n"
    "    set ylabel 'measured force (mN)'\n"
    "    plot x with lines lc rgb '#555555' dt 2 title 'measured = predicted', \\\n"
    "      data using (q('force_mean_n', 1e3*column('predicted'))):(1e3*column('measured')):"
    "(1e3*column('sd')) with yerrorbars pt 7 ps 0.8 lc rgb '#1f77b4' title 'mean', \\\n"
    "      data using (q('force_min_n', 1e3*column('predicted'))):(1e3*column('measured')):"
    "(1e3*column('sd')) with yerrorbars pt 9 ps 0.8 lc rgb '#2ca02c' title 'min', \\\n"
    "      data using (q('force_max_n', 1e3*column('predicted'))):(1e3*column('measured')):"
    "(1e3*column('sd')) with yerrorbars pt 11 ps 0.8 lc rgb '#d62728' title 'max'\n"
    "  }\n"
    "  set xlabel 'run'\n"
    "  set offsets 0.5, 0.5, 0, 0\n"
    "  set ylabel '(predicted - measured) / sd'\n"
    "  plot 2 with lines lc rgb '#999999' dt 2 notitle, -2 with lines lc rgb '#999999' dt 2 "
    "title '{/Symbol \\261}2 sd', \\\n"
    "    data using (column('run')):(q('force_mean_n', column('residual'))) pt 7 lc rgb "
    "'#1f77b4' title 'mean', \\\n"
    "    data using (column('run')):(q('force_min_n', column('residual'))) pt 9 lc rgb "
    "'#2ca02c' title 'min', \\\n"
    "    data using (column('run')):(q('force_max_n', column('residual'))) pt 11 lc rgb "
    "'#d62728' title 'max', \\\n"
    "    data using (column('run')):(q('k_c_n_per_m', column('residual'))) pt 5 lc rgb "
    "'#9467bd' title 'k_c'\n"
    "  unset multiplot\n"
    "  unset output\n"
    "}\n";

/* DIR/fit_runs.csv and the figure */
static int write_plot(const char *dir, const vf_fit_result *res, const run_list *l,
                      const vf_fit_run_result *rr)
{
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        cli_error("--plot: cannot create '%s': %s", dir, strerror(errno));
        return -1;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/fit_runs.csv", dir);
    cli_out o;
    memset(&o, 0, sizeof o);
    if (out_open(&o, path) != 0)
        return -1;
    fprintf(o.f, "run,source,kind,omega_rad_s,k_n_per_m,b_n_s_per_m,quantity,measured,sd,"
                 "predicted,residual,status\n");
    int nforce = 0;
    for (long i = 0; i < l->n; ++i) {
        const vf_fit_run *r = &l->run[i];
        for (int q = 0; q < VF_FIT_NQ; ++q) {
            if (isnan(r->value[q]))
                continue;
            nforce += q != VF_FIT_KC;
            fprintf(o.f, "%ld,\"%s\",%s,%.17g,%.17g,%.17g,%s,%.17g,%.17g,%.17g,%.17g,%s\n", i + 1,
                    l->origin[i], kind_name(r), r->omega_rad_s, r->k_n_per_m, r->b_n_s_per_m,
                    qcol[q], r->value[q], used_sd(res, r, q), rr[i].predicted[q],
                    rr[i].residual[q], vf_status_str(rr[i].status));
        }
    }
    if (out_commit(&o) != 0)
        return -1;
    char png[4096], svg[4096], tpng[4200], tsvg[4200];
    snprintf(png, sizeof png, "%s/fit_measured_vs_predicted.png", dir);
    snprintf(svg, sizeof svg, "%s/fit_measured_vs_predicted.svg", dir);
    snprintf(tpng, sizeof tpng, "%s.tmp-%ld", png, (long)getpid());
    snprintf(tsvg, sizeof tsvg, "%s.tmp-%ld", svg, (long)getpid());
    /* gnuplot's own warnings (an x range of one point) are not ours to print;
     * its exit status says whether the figure was drawn */
    FILE *g = popen("gnuplot 2>/dev/null", "w");
    if (!g) {
        cli_error("--plot: cannot run gnuplot: %s", strerror(errno));
        return -1;
    }
    fprintf(g, "data = '%s'\npng = '%s'\nsvg = '%s'\nnforce = %d\n", path, tpng, tsvg, nforce);
    fprintf(g, "title_text = 'vibroforce fit: %ld runs, chi2 %.4g for %ld dof (%s)'\n", l->n,
            res->chi2, res->dof, vf_status_str(res->status));
    fputs(plot_script, g);
    const int st = pclose(g);
    if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) != 0 || rename(tpng, png) != 0 ||
        rename(tsvg, svg) != 0) {
        cli_error("--plot: gnuplot could not draw '%s'", png);
        unlink(tpng);
        unlink(tsvg);
        return -1;
    }
    return 0;
}

/* ---- printing ---------------------------------------------------------------- */

/* "parameter_order" and the blocks of values, start values and standard
 * errors by parameter name */
static void json_parameters(cli_json *j, const vf_fit_result *res)
{
    const int P = res->nparams;
    cli_json_key(j, "parameter_order");
    fputc('[', stdout);
    for (int i = 0; i < P; ++i)
        printf("%s\"%s\"", i ? ", " : "", res->name[i]);
    fputc(']', stdout);
    const char *blocks[3] = {"parameters", "start", "standard_errors"};
    const double *vals[3] = {res->value, res->start, res->standard_error};
    for (int b = 0; b < 3; ++b) {
        cli_json_key(j, blocks[b]);
        cli_json m;
        cli_json_begin(&m, stdout);
        for (int i = 0; i < P; ++i)
            cli_json_num(&m, res->name[i], vals[b][i]);
        fputc('}', stdout);
    }
}

/* the correlation and covariance matrices, rows of P, null where not finite */
static void json_matrices(cli_json *j, const vf_fit_result *res)
{
    const int P = res->nparams;
    const char *mats[2] = {"correlation", "covariance"};
    const double *mv[2] = {res->correlation, res->covariance};
    for (int b = 0; b < 2; ++b) {
        cli_json_key(j, mats[b]);
        fputc('[', stdout);
        for (int r = 0; r < P; ++r) {
            fputs(r ? ", [" : "[", stdout);
            for (int c = 0; c < P; ++c) {
                const double x = mv[b][r * VF_FIT_MAX_PARAMS + c];
                if (isfinite(x))
                    printf("%s%.17g", c ? ", " : "", x);
                else
                    printf("%snull", c ? ", " : "");
            }
            fputc(']', stdout);
        }
        fputc(']', stdout);
    }
}

/* "unidentifiable": the names of the parameters the data cannot separate */
static void json_unidentifiable(cli_json *j, const vf_fit_result *res)
{
    cli_json_key(j, "unidentifiable");
    fputc('[', stdout);
    for (int i = 0, k = 0; i < res->nparams; ++i)
        if (res->unidentifiable & (1u << i))
            printf("%s\"%s\"", k++ ? ", " : "", res->name[i]);
    fputc(']', stdout);
}

/* the fit's figures: chi2, dof, weights, condition index, iterations,
 * costs, runs not certified, the linear solver */
static void json_fit_figures(cli_json *j, const vf_fit_result *res, const vf_fit_options *o)
{
    static const char *const solver[] = {"sparse_schur", "sparse_normal_cholesky", "dense_qr"};
    cli_json_num(j, "chi2", res->chi2);
    cli_json_int(j, "dof", res->dof);
    cli_json_int(j, "measurements", res->measurements);
    cli_json_num(j, "reduced_chi2", res->reduced_chi2);
    cli_json_bool(j, "sd_given", res->sd_given);
    cli_json_num(j, "sd_assumed_n", res->sd_assumed_n);
    cli_json_num(j, "sd_estimated_n", res->sd_estimated_n);
    cli_json_num(j, "condition_index", res->condition_index);
    cli_json_int(j, "iterations", res->iterations);
    cli_json_int(j, "shape_restarts", res->shape_restarts);
    cli_json_num(j, "initial_cost", res->initial_cost);
    cli_json_num(j, "final_cost", res->final_cost);
    cli_json_num(j, "max_cycle_residual", res->max_cycle_residual);
    cli_json_int(j, "runs_not_certified", res->runs_not_certified);
    cli_json_str(j, "linear_solver", solver[o->linear_solver]);
}

/* a run's "measured", "sd", "predicted" and "residual", each by quantity */
static void json_run_values(cli_json *e, const vf_fit_result *res, const vf_fit_run *r,
                            const vf_fit_run_result *rri)
{
    const char *sub[4] = {"measured", "sd", "predicted", "residual"};
    for (int s = 0; s < 4; ++s) {
        cli_json_key(e, sub[s]);
        cli_json m;
        cli_json_begin(&m, stdout);
        for (int q = 0; q < VF_FIT_NQ; ++q) {
            if (isnan(r->value[q]))
                continue;
            const double x = s == 0 ? r->value[q]
                             : s == 1 ? used_sd(res, r, q)
                             : s == 2 ? rri->predicted[q]
                                      : rri->residual[q];
            cli_json_num(&m, qcol[q], x);
        }
        fputc('}', stdout);
    }
}

/* what a trace run's log gave: samples, cycles, spread and noise */
static void json_trace_stats(cli_json *e, const vf_trace_stats *t)
{
    cli_json_int(e, "samples", t->samples);
    cli_json_num(e, "sample_rate_hz", t->sample_rate_hz);
    cli_json_int(e, "cycles_total", t->cycles_total);
    cli_json_int(e, "cycles_used", t->cycles_used);
    cli_json_num(e, "t_steady_s", t->t_steady_s);
    cli_json_num(e, "cycle_mean_sd_n", t->cycle_mean_sd_n);
    cli_json_num(e, "cycle_min_n", t->cycle_min_n);
    cli_json_num(e, "cycle_min_sd_n", t->cycle_min_sd_n);
    cli_json_num(e, "cycle_max_n", t->cycle_max_n);
    cli_json_num(e, "cycle_max_sd_n", t->cycle_max_sd_n);
    cli_json_num(e, "noise_sd_n", t->noise_sd_n);
}

/* run i as one object of "runs" */
static void json_run(const vf_fit_result *res, const run_list *l, const vf_fit_run_result *rr,
                     long i)
{
    const vf_fit_run *r = &l->run[i];
    cli_json e;
    if (i)
        fputs(", ", stdout);
    cli_json_begin(&e, stdout);
    cli_json_str(&e, "source", l->origin[i]);
    cli_json_str(&e, "kind", kind_name(r));
    cli_json_num(&e, "omega_rad_s", r->omega_rad_s);
    /* a k_c run's stiffness is what it measured */
    cli_json_num(&e, "k_n_per_m", r->kind == VF_FIT_RUN_KC ? NAN
                                  : isnan(r->k_n_per_m)    ? res->fitted.k_n_per_m
                                                           : r->k_n_per_m);
    cli_json_num(&e, "b_n_s_per_m", isnan(r->b_n_s_per_m) ? res->fitted.b_n_s_per_m
                                                           : r->b_n_s_per_m);
    json_run_values(&e, res, r, &rr[i]);
    cli_json_str(&e, "status", vf_status_str(rr[i].status));
    cli_json_str(&e, "start_status", vf_status_str(rr[i].start_status));
    cli_json_str(&e, "cycle_shape", rr[i].cycle_shape);
    if (l->trace[i].samples)
        json_trace_stats(&e, &l->trace[i]);
    fputc('}', stdout);
}

/* the result as `--json`: the parameters, the matrices, the fit's figures,
 * every run and the fitted model */
static void print_json(const vf_fit_result *res, const run_list *l, const vf_fit_run_result *rr,
                       const vf_fit_options *o)
{
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_str(&j, "status", vf_status_str(res->status));
    cli_json_str(&j, "message", res->message);
    json_parameters(&j, res);
    json_matrices(&j, res);
    json_unidentifiable(&j, res);
    json_fit_figures(&j, res, o);
    cli_json_key(&j, "runs");
    fputc('[', stdout);
    for (long i = 0; i < l->n; ++i)
        json_run(res, l, rr, i);
    fputc(']', stdout);
    cli_json_model(&j, &res->fitted);
    cli_json_end(&j);
}

/* the end of a long source name, where its line number is */
static const char *tail(const char *s, int n)
{
    const size_t len = strlen(s);
    return len > (size_t)n ? s + len - (size_t)n : s;
}

static void print_text(const vf_fit_result *res, const run_list *l, const vf_fit_run_result *rr)
{
    const int P = res->nparams;
    printf("fit of %d parameter%s to %ld run%s (%ld measured values): %s\n", P, P == 1 ? "" : "s",
           l->n, l->n == 1 ? "" : "s", res->measurements, vf_status_str(res->status));
    if (res->message[0])
        printf("  %s\n", res->message);
    for (long i = 0; i < l->n; ++i) {
        const vf_trace_stats *t = &l->trace[i];
        if (!t->samples)
            continue;
        printf("  %s: %ld samples at %.6g Hz, %ld of %ld cycles used (steady from t = %.6g s);\n"
               "    per cycle mean %.6g mN (sd %.3g), min %.6g (sd %.3g), max %.6g (sd %.3g);\n"
               "    cycle-averaged min %.6g, max %.6g mN; sensor noise %.3g mN\n",
               l->origin[i], t->samples, t->sample_rate_hz, t->cycles_used, t->cycles_total,
               t->t_steady_s, 1e3 * t->cycle_mean_n, 1e3 * t->cycle_mean_sd_n, 1e3 * t->cycle_min_n,
               1e3 * t->cycle_min_sd_n, 1e3 * t->cycle_max_n, 1e3 * t->cycle_max_sd_n,
               1e3 * t->wave_min_n, 1e3 * t->wave_max_n, 1e3 * t->noise_sd_n);
    }
    printf("  %-20s %-16s %-16s %s\n", "parameter", "start", "fitted", "standard error");
    for (int j = 0; j < P; ++j) {
        printf("  %-20s %-16.8g %-16.10g", res->name[j], res->start[j], res->value[j]);
        if (isfinite(res->standard_error[j]))
            printf(" %.3g (%.3g %%)\n", res->standard_error[j],
                   100.0 * res->standard_error[j] / fabs(res->value[j]));
        else
            printf(" -\n");
    }
    if (P > 1 && isfinite(res->correlation[0])) {
        printf("  correlation\n");
        for (int r = 0; r < P; ++r) {
            printf("    %-18s", res->name[r]);
            for (int c = 0; c <= r; ++c)
                printf(" %+7.4f", res->correlation[r * VF_FIT_MAX_PARAMS + c]);
            printf("\n");
        }
    }
    printf("  chi2 %.6g for %ld degrees of freedom (reduced %.4g); ", res->chi2, res->dof,
           res->reduced_chi2);
    if (res->sd_given)
        printf("weights from the data's sd\n");
    else
        printf("no sd given: unit weight %.3g N, covariance scaled by chi2/dof, noise %.3g N\n",
               res->sd_assumed_n, res->sd_estimated_n);
    printf("  Ceres: %d iterations, cost %.6g -> %.6g, %d shape restart%s; condition index %.4g; "
           "largest cycle residual %.3g\n",
           res->iterations, res->initial_cost, res->final_cost, res->shape_restarts,
           res->shape_restarts == 1 ? "" : "s", res->condition_index, res->max_cycle_residual);
    printf("  %-4s %-22s %9s %11s %-12s %13s %13s %8s  %-15s %s\n", "run", "source", "omega",
           "k", "quantity", "measured", "predicted", "resid/sd", "status", "cycle");
    const long show = l->n <= 60 ? l->n : 50;
    for (long i = 0; i < show; ++i) {
        const vf_fit_run *r = &l->run[i];
        int first = 1;
        for (int q = 0; q < VF_FIT_NQ; ++q) {
            if (isnan(r->value[q]))
                continue;
            if (first && r->kind == VF_FIT_RUN_KC)
                printf("  %-4ld %-22s %9.6g %11s ", i + 1, tail(l->origin[i], 22), r->omega_rad_s,
                       "-");
            else if (first)
                printf("  %-4ld %-22s %9.6g %11.6g ", i + 1, tail(l->origin[i], 22), r->omega_rad_s,
                       isnan(r->k_n_per_m) ? res->fitted.k_n_per_m : r->k_n_per_m);
            else
                printf("  %-4s %-22s %9s %11s ", "", "", "", "");
            printf("%-12s %13.7g %13.7g %8.3f", qcol[q], r->value[q], rr[i].predicted[q],
                   rr[i].residual[q]);
            if (first)
                printf("  %-15s %s", vf_status_str(rr[i].status), rr[i].cycle_shape);
            printf("\n");
            first = 0;
        }
    }
    if (show < l->n)
        printf("  ... %ld more runs (see --json or --plot DIR/fit_runs.csv)\n", l->n - show);
}

/* ---- the command --------------------------------------------------------------- */

static const cli_command fit_cmd = {
    .name = "fit",
    .usage =
        "Usage: vibroforce fit --fit NAME[:LO:HI],... --data FILE [OPTION]...\n"
        "       vibroforce fit --fit NAME,... --trace LOG --omega W [--k K --b B]... [OPTION]...\n"
        "Calibrate the model to measured forces: the fitted parameters and every run's\n"
        "cycle (eqs 22-27, or the conditions of its cycle shape) as one sparse\n"
        "least-squares problem (Ceres, SPARSE_SCHUR on SuiteSparse), standard errors\n"
        "and correlations from ceres::Covariance, and every run certified again at the\n"
        "fitted parameters. Start values and the parameters not fitted come from\n"
        "--params and the model flags.\n",
    .flags = (const cli_flag[]){
        {"fit", OPT_FIT, "LIST", NULL,
         "parameters to fit, comma-separated, each NAME or NAME:LO:HI: M, m, r, g, k, b, "
         "mu-static-forward, mu-kinetic-forward, mu-static-backward, mu-kinetic-backward, or a "
         "shorthand fitting one value shared by the coefficients it names: mu (all), "
         "mu-forward, mu-backward, mu-static, mu-kinetic. k and b fitted are one manipulator "
         "for all runs"},
        {"data", OPT_DATA, "FILE", NULL,
         "CSV, one row per run (SI units): omega_rad_s, and force_mean_n or k_c_n_per_m; "
         "optional k_n_per_m, b_n_s_per_m, object_mass_kg, force_min_n, force_max_n, "
         "force_mean_sd_n, force_min_sd_n, force_max_sd_n, k_c_sd_n_per_m. An empty cell of an "
         "optional column: not measured. Lines starting with # are comments. Give an sd for "
         "every value or for none (then the covariance is scaled by chi2 / dof)"},
        {"trace", OPT_TRACE, "FILE", NULL,
         "a force log, CSV t_s,force_n: its steady part is cut into cycles and reduced to one "
         "run; the --omega (required), --k and --b after it are that run's (before any "
         "--trace, --k and --b are the shared manipulator)"},
        {"out", OPT_OUT, "FILE", NULL, "write the fitted model as a params file (status ok only)"},
        {"plot", OPT_PLOT, "DIR", NULL,
         "measured against predicted: DIR/fit_runs.csv and DIR/fit_measured_vs_predicted.png, "
         ".svg (gnuplot)"},
        {"threads", OPT_THREADS, "N", NULL, "Ceres threads (default 1)"},
        {"max-iterations", OPT_MAXIT, "N", NULL, "Levenberg-Marquardt iterations (default 100)"},
        {"max-condition", OPT_MAXCOND, "X", "", "identifiability limit on the condition index "
                                                "(default 1000)"},
        {"linear-solver", OPT_SOLVER, "S", NULL,
         "sparse_schur (default), sparse_normal_cholesky, dense_qr"},
        {0}},
    .params = VF_PARAM_ALL,
    .notes = (const cli_param_note[]){
        {VF_PARAM_OMEGA, "a --trace log's speed, given after its --trace; a run table gives "
                         "omega_rad_s per row"},
        {VF_PARAM_NONE, NULL}},
    .params_file = 1,
    .json = 1,
    .hook_params = 1,
};

typedef struct {
    vf_fit_options *fo;
    vf_fit_param *q;
    int np;
    const char *out_path, *plot_dir;
    const char *data[16];
    int ndata;
    trace_spec traces[64];
    int ntr;
} fit_args;

/* a model flag: --omega, --k, --b after a --trace are that log's; fit_flag's
 * 0, -1 after printing why, or 1 (recorded as usual) */
static int fit_param_flag(fit_args *A, vf_param_field f, const char *arg, double v)
{
    const int tr_flag = f == VF_PARAM_OMEGA || f == VF_PARAM_k || f == VF_PARAM_b;
    if (tr_flag && A->ntr > 0) {
        /* a trace group's own speed and manipulator */
        trace_spec *t = &A->traces[A->ntr - 1];
        double *dst = f == VF_PARAM_OMEGA ? &t->omega : f == VF_PARAM_k ? &t->k : &t->b;
        const char *flag = vf_param_name(f);
        if (!isnan(*dst)) {
            cli_error("--%s given twice for --trace %s", flag, t->path);
            return -1;
        }
        if (!(v > 0.0) && !(f == VF_PARAM_b && v == 0.0)) {
            cli_error("--%s: must be %s 0 (for --trace %s), got %s", flag,
                      f == VF_PARAM_b ? ">=" : ">", t->path, arg);
            return -1;
        }
        *dst = v;
        return 0;
    }
    if (f == VF_PARAM_OMEGA) {
        cli_error("fit: --omega gives a trace's motor speed and goes after its --trace; a "
                  "run table gives omega_rad_s per run");
        return -1;
    }
    return 1; /* a model parameter: recorded as usual */
}

static int fit_flag(void *user, int code, const char *arg, double v)
{
    fit_args *A = user;
    long n;
    if (code >= CLI_CODE_PARAM)
        return fit_param_flag(A, (vf_param_field)(code - CLI_CODE_PARAM), arg, v);
    switch (code) {
    case OPT_FIT:
        return parse_fit(arg, A->q, &A->np);
    case OPT_DATA:
    case OPT_TRACE:
    case OPT_PLOT:
        if (!arg[0]) {
            cli_error("--%s: an empty path",
                      code == OPT_DATA ? "data" : code == OPT_TRACE ? "trace" : "plot");
            return -1;
        }
        if (code == OPT_PLOT) {
            A->plot_dir = arg;
            return 0;
        }
        if (code == OPT_TRACE)
            goto trace;
        if (A->ndata == 16) {
            cli_error("--data: at most 16 files");
            return -1;
        }
        A->data[A->ndata++] = arg;
        return 0;
    trace:
        if (A->ntr == 64) {
            cli_error("--trace: at most 64 logs");
            return -1;
        }
        A->traces[A->ntr++] = (trace_spec){arg, NAN, NAN, NAN};
        return 0;
    case OPT_OUT:
        A->out_path = arg;
        return 0;
    case OPT_THREADS:
        if (cli_flag_long("threads", arg, 1, 256, &n) != 0)
            return -1;
        A->fo->threads = (int)n;
        return 0;
    case OPT_MAXIT:
        if (cli_flag_long("max-iterations", arg, 1, 100000, &n) != 0)
            return -1;
        A->fo->max_iterations = (int)n;
        return 0;
    case OPT_MAXCOND:
        if (!(v > 1.0)) {
            cli_error("--max-condition: must be > 1, got %s", arg);
            return -1;
        }
        A->fo->max_condition = v;
        return 0;
    case OPT_SOLVER:
        if (strcmp(arg, "sparse_schur") == 0)
            A->fo->linear_solver = VF_FIT_SPARSE_SCHUR;
        else if (strcmp(arg, "sparse_normal_cholesky") == 0)
            A->fo->linear_solver = VF_FIT_SPARSE_NORMAL_CHOLESKY;
        else if (strcmp(arg, "dense_qr") == 0)
            A->fo->linear_solver = VF_FIT_DENSE_QR;
        else {
            cli_error("--linear-solver: '%s' is not sparse_schur, sparse_normal_cholesky or "
                      "dense_qr",
                      arg);
            return -1;
        }
        return 0;
    default:
        return -1;
    }
}

/* cmd_fit's value for "the options are settled: read the runs" */
enum { FIT_GO = -1 };

/* parses and checks the flags, the runs asked for, the solver and the
 * model; FIT_GO, or the exit code (0 after --help) */
static int fit_options(int argc, char **argv, cli_params *cp, fit_args *A, int *json)
{
    const int pr = cli_parse(&fit_cmd, argc, argv, cp, json, fit_flag, A);
    if (pr != CLI_PARSE_OK)
        return pr == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    if (!A->np) {
        cli_error("fit: --fit NAME,... is required (which parameters to fit)");
        return EXIT_BAD_INPUT;
    }
    if (!A->ndata && !A->ntr) {
        cli_error("fit: no runs: give --data FILE or --trace LOG --omega W");
        return EXIT_BAD_INPUT;
    }
    for (int i = 0; i < A->ntr; ++i)
        if (isnan(A->traces[i].omega)) {
            cli_error("--trace %s: missing --omega (the motor speed of that log, rad/s)",
                      A->traces[i].path);
            return EXIT_BAD_INPUT;
        }
    if (!vf_fit_solver_available()) {
        cli_error("fit: the sparse solver (Ceres with SuiteSparse, the plugin "
                  "libvibroforce-ceres.so beside libvibroforce) is not available");
        return EXIT_RUNTIME;
    }
    if (cli_params_finish(cp, VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_OMEGA)) != 0 ||
        cli_require_friction(cp) != 0)
        return EXIT_BAD_INPUT;
    return FIT_GO;
}

/* reads every --data table, then every --trace log, into l; 0 or the exit code */
static int read_runs(const fit_args *A, run_list *l, int *json)
{
    for (int i = 0; i < A->ndata; ++i) {
        const int e = read_data(A->data[i], l);
        if (e)
            return e == -2 ? EXIT_RUNTIME : EXIT_BAD_INPUT;
    }
    for (int i = 0; i < A->ntr; ++i) {
        const int e = read_trace(&A->traces[i], l, json);
        if (e)
            return e == -2 ? EXIT_RUNTIME : EXIT_BAD_INPUT;
    }
    return 0;
}

/* a bad --out (a folder, an input, nowhere to write) is refused before the
 * fit; 0 or the exit code */
static int check_out_path(const char *out_path)
{
    cli_target t;
    char err[PATH_MAX + 200];
    const int trc = cli_target_resolve(out_path, &t, err, sizeof err);
    if (trc != 0) {
        if (trc == EXIT_RUNTIME)
            cli_error_io("fit: --out: %s", err);
        else
            cli_error("fit: --out: %s", err);
        return trc;
    }
    cli_target_free(&t);
    return 0;
}

/* a run at or above lift-off is bad input when no fitted parameter moves
 * lift-off (M, m, r, g): names its row; 0, or -1 after printing why */
static int check_liftoff(const vf_params *p, const fit_args *A, const run_list *l)
{
    const unsigned moves = VF_PARAM_BIT(VF_PARAM_M) | VF_PARAM_BIT(VF_PARAM_m) |
                           VF_PARAM_BIT(VF_PARAM_r) | VF_PARAM_BIT(VF_PARAM_g);
    unsigned fitted = 0;
    for (int j = 0; j < A->np; ++j)
        fitted |= A->q[j].fields;
    const double lift = vf_omega_liftoff_rad_s(p);
    for (long i = 0; !(fitted & moves) && i < l->n; ++i)
        if (!(l->run[i].omega_rad_s < lift)) {
            cli_error("%s: omega_rad_s %.10g is at or above lift-off (omega_liftoff = %.10g "
                      "rad/s): the platform would hop, and no fitted parameter moves it",
                      l->origin[i], l->run[i].omega_rad_s, lift);
            return -1;
        }
    return 0;
}

/* a fit that could not run: prints why, naming the row of a run the
 * library names; FIT_GO if it ran, else the exit code */
static int solve_failure(vf_status st, const vf_fit_result *res, const run_list *l)
{
    if (st == VF_ERR_INVALID_INPUT) {
        long run = 0;
        if (sscanf(res->message, "run %ld:", &run) == 1 && run >= 1 && run <= l->n)
            cli_error("fit: %s (run %ld is %s)", res->message, run, l->origin[run - 1]);
        else
            cli_error("fit: %s", res->message);
        return EXIT_BAD_INPUT;
    }
    if (st == VF_ERR_NO_MEMORY) {
        cli_error("fit: %s", res->message[0] ? res->message : "out of memory");
        return EXIT_RUNTIME;
    }
    return FIT_GO;
}

/* prints the result, then writes the --plot figure and the --out params
 * file (an ok fit only, and not after a failed figure); the exit code */
static int report_fit(vf_status st, const vf_fit_result *res, const run_list *l,
                      const vf_fit_run_result *rr, const cli_params *cp, const fit_args *A,
                      int json)
{
    if (json)
        print_json(res, l, rr, A->fo);
    else
        print_text(res, l, rr);
    int rc = cli_exit_for(st);
    if (A->plot_dir && st != VF_ERR_FIT_START && write_plot(A->plot_dir, res, l, rr) != 0)
        rc = EXIT_RUNTIME;
    if (A->out_path && rc == EXIT_RUNTIME) {
        cli_error("fit: %s not written: the figure failed", A->out_path); /* no file on failure */
    } else if (A->out_path) {
        if (st == VF_OK) {
            if (write_params(A->out_path, res, cp, A->q, A->np, l->n) != 0)
                rc = EXIT_RUNTIME;
        } else {
            cli_error("fit: %s not written: the fit is %s", A->out_path, vf_status_str(st));
        }
    }
    return rc;
}

int cmd_fit(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    vf_fit_options fo;
    vf_fit_options_default(&fo);
    vf_fit_param q[VF_FIT_MAX_PARAMS];
    int json = 0, rc;
    run_list l = {0};
    vf_fit_run_result *rr = NULL;
    static fit_args A;
    memset(&A, 0, sizeof A);
    A.fo = &fo;
    A.q = q;
    rc = fit_options(argc, argv, &cp, &A, &json);
    if (rc != FIT_GO)
        goto done;
    rc = read_runs(&A, &l, &json);
    if (rc != 0)
        goto done;
    rr = calloc((size_t)l.n, sizeof *rr);
    if (!rr) {
        cli_error("out of memory");
        rc = EXIT_RUNTIME;
        goto done;
    }
    if (A.out_path) {
        rc = check_out_path(A.out_path);
        if (rc != 0)
            goto done;
    }
    if (check_liftoff(&cp.p, &A, &l) != 0) {
        rc = EXIT_BAD_INPUT;
        goto done;
    }
    vf_fit_result res;
    const vf_status st = vf_fit_solve(&cp.p, l.run, l.n, q, A.np, &fo, &res, rr);
    rc = solve_failure(st, &res, &l);
    if (rc != FIT_GO)
        goto done;
    rc = report_fit(st, &res, &l, rr, &cp, &A, json);
done:
    free(l.run);
    free(l.origin);
    free(l.trace);
    free(rr);
    return rc;
}
