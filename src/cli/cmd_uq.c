/* cmd_uq.c - `vibroforce uq`: what uncertain model parameters do to the
 * steady push at one design point (docs/model.md section 9). The samples
 * (uq.h) become the points of a study (study.h, quantity uq: the steady
 * state and k_c at each), computed chain by chain like any sweep, so that
 * --out is the sweep's file with its header, resume, shards and merge
 * (sweep_run.c), and the summary is read from the rows: the probability of
 * a certified, attached push with its Wilson interval, quantiles of F_mean,
 * ripple, F_min and k/k_c, and the count of every status. --sobol evaluates
 * Saltelli's design for Sobol' indices, --morris Morris trajectories. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../decimal.h"
#include "cli.h"
#include "ini_file.h"
#include "out_file.h"
#include "sweep_file.h"
#include "sweep_run.h"
#include "uq_opts.h"

enum {
    OPT_STUDY = OPT_COMMAND_FIRST,
    OPT_DESIGN,
    OPT_SAMPLES,
    OPT_SAMPLING,
    OPT_SEED,
    OPT_NO_KC,
    OPT_SOBOL,
    OPT_BOOTSTRAP,
    OPT_MORRIS,
    OPT_OUT,
    OPT_RESUME,
    OPT_SHARD,
    OPT_QUIET,
    OPT_THREADS,
    OPT_COVARIANCE
};

static const cli_command uq_cmd = {
    .name = "uq",
    .usage =
        "Usage: vibroforce uq --k K --b B --omega W [UNCERTAIN]... [OPTION]...\n"
        "The steady push at one design point under uncertain model parameters: the\n"
        "probability that it is certified and stays attached (95 % Wilson interval),\n"
        "quantiles of F_mean, ripple, F_min and k/k_c, and the count of every status.\n"
        "UNCERTAIN: a model flag with a distribution instead of a number (plain SI\n"
        "numbers): --mu uniform:0.45:0.55, --m normal:2.1e-4:1.05e-5,\n"
        "--r truncnormal:MEAN:SD:LO:HI, --M lognormal:MEDIAN:GSD,\n"
        "--mu-kinetic triangular:LO:MODE:HI; any of --M --m --r --g --k --b --omega\n"
        "and the platform's friction flags, or the same in a study file's [uncertain]\n"
        "section (mu = uniform:0.45:0.55), or --covariance FILE.\n",
    .flags = (const cli_flag[]){
        {"covariance", OPT_COVARIANCE, "FILE", NULL,
         "the jointly normal parameters of `vibroforce fit --out FILE` (its ';@fit' value "
         "and covariance lines)"},
        {"design", OPT_DESIGN, "FILE.json", NULL,
         "the design point (k, b, omega) from `vibroforce design --json`"},
        {"study", OPT_STUDY, "FILE.ini", NULL,
         "[study] name, [uq] samples sampling seed, [uncertain], and the model sections; "
         "flags override it"},
        {"samples", OPT_SAMPLES, "N", NULL,
         "samples (default 4096; a power of 2 keeps Sobol' points a net); with --sobol the "
         "base N of Saltelli's design (N (d + 2) solves), with --morris the trajectories"},
        {"sampling", OPT_SAMPLING, "S", NULL,
         "sobol (Owen-scrambled Sobol' points, the default) or mc"},
        {"seed", OPT_SEED, "S", NULL, "the scramble or the random numbers (default 1)"},
        {"no-kc", OPT_NO_KC, NULL, NULL, "skip k_c (and the k/k_c quantiles): about 1.5x faster"},
        {"sobol", OPT_SOBOL, NULL, NULL,
         "first-order and total Sobol' indices of F_mean and ripple"},
        {"bootstrap", OPT_BOOTSTRAP, "N", NULL, "resamples for their intervals (default 500)"},
        {"morris", OPT_MORRIS, NULL, NULL,
         "Morris elementary effects (mu, mu*, sigma) instead"},
        {"out", OPT_OUT, "FILE.csv", NULL,
         "every sample as a row of a sweep file (header, resume, shards and merge as for "
         "`sweep`); the summary is read back from it"},
        {"resume", OPT_RESUME, NULL, NULL, "continue FILE.csv.partial after an interruption"},
        {"shard", OPT_SHARD, "I/N", NULL,
         "compute the I-th of N disjoint parts (join them with vibroforce merge)"},
        {"quiet", OPT_QUIET, NULL, NULL, "no progress on stderr"},
        {"threads", OPT_THREADS, "N", NULL,
         "worker threads (default: all cores); the result is byte-identical for every N"},
        {0}},
    .params = VF_PARAM_ALL,
    .required = VF_PARAM_BIT(VF_PARAM_k) | VF_PARAM_BIT(VF_PARAM_b) | VF_PARAM_BIT(VF_PARAM_OMEGA),
    .notes = (const cli_param_note[]){
        {VF_PARAM_k, "required, unless uncertain or given by --design or --study"},
        {VF_PARAM_b, "required, unless uncertain or given by --design or --study"},
        {VF_PARAM_OMEGA, "required, unless uncertain or given by --design or --study"},
        {VF_PARAM_NONE, NULL}},
    .params_file = 1,
    .json = 1,
    .model_text = 1,
    .epilog = "With --json: one JSON object with status, samples, p_attached, p_attached_ci,\n"
              "quantiles, status_counts, ... (--sobol: sobol; --morris: morris).\n",
};

typedef struct {
    uq_inputs *u;
    const char *study_path, *design_path, *samples_t, *sampling_t, *seed_t;
    long nboot, threads;
    int sobol, morris, kc;
    sweep_run_options ro;
} uq_args;

static int uq_flag(void *user, int code, const char *arg, double v)
{
    uq_args *a = user;
    (void)v;
    if (code >= CLI_CODE_TEXT)
        return uq_inputs_flag(a->u, cli_model_flag_name(code - CLI_CODE_TEXT), arg);
    switch (code) {
    case OPT_STUDY: a->study_path = arg; return 0;
    case OPT_DESIGN: a->design_path = arg; return 0;
    case OPT_SAMPLES: a->samples_t = arg; return 0;
    case OPT_SAMPLING: a->sampling_t = arg; return 0;
    case OPT_SEED: a->seed_t = arg; return 0;
    case OPT_NO_KC: a->kc = 0; return 0;
    case OPT_SOBOL: a->sobol = 1; return 0;
    case OPT_MORRIS: a->morris = 1; return 0;
    case OPT_BOOTSTRAP: return cli_flag_long("bootstrap", arg, 0, 100000, &a->nboot);
    case OPT_OUT: a->ro.out = arg; return 0;
    case OPT_RESUME: a->ro.resume = 1; return 0;
    case OPT_QUIET: a->ro.quiet = 1; return 0;
    case OPT_COVARIANCE: a->u->cov_path = arg; return 0;
    case OPT_THREADS: return cli_flag_long("threads", arg, 1, 4096, &a->threads);
    case OPT_SHARD: return cli_flag_shard(arg, &a->ro.shard_i, &a->ro.shard_n);
    default:
        return -1;
    }
}

enum { MODE_UQ = 0, MODE_SOBOL, MODE_MORRIS };

/* ---- study file ---------------------------------------------------------- */

typedef struct {
    cli_params *cp;
    uq_inputs *u;
    char name[128];
    const char *samples, *sampling, *seed;
    char samples_v[64], sampling_v[64], seed_v[64];
    char samples_where[300], sampling_where[300], seed_where[300];
} uq_load;

static const char *const study_keys[] = {"name", "description", NULL};
static const char *const uq_keys[] = {"samples", "sampling", "seed", NULL};

static int load_key(void *user, const char *section, const char *key, const char *value,
                    const char *where, char *err, size_t n)
{
    uq_load *L = user;
    if (strcmp(section, "study") == 0) {
        if (strcmp(key, "name") == 0) {
            if (cli_text_check(value, sizeof L->name, err, n) != 0)
                return -1;
            snprintf(L->name, sizeof L->name, "%s", value);
        }
        return 0;
    }
    if (strcmp(section, "uncertain") == 0)
        return uq_inputs_ini_key(L->u, section, key, value, where, err, n);
    if (strcmp(section, "uq") == 0) {
        char *v = strcmp(key, "samples") == 0    ? L->samples_v
                  : strcmp(key, "sampling") == 0 ? L->sampling_v
                                                 : L->seed_v;
        char *w = strcmp(key, "samples") == 0    ? L->samples_where
                  : strcmp(key, "sampling") == 0 ? L->sampling_where
                                                 : L->seed_where;
        snprintf(v, 64, "%s", value);
        snprintf(w, 300, "%.240s: [uq] %s", where, key);
        return 0;
    }
    return cli_params_ini_key(L->cp, section, key, value, where, err, n);
}

extern const cli_ini_section cli_param_sections[3];

/* k, b and omega of a `design --json` object */
static int read_design(const char *path, cli_params *cp)
{
    struct stat st;
    int kind;
    char err[800];
    const int fd = cli_input_open("design file", path, &st, &kind, err, sizeof err);
    if (fd < 0) {
        if (kind == 1)
            cli_error_io("--design: %s", err);
        else
            cli_error("--design: %s", err);
        return kind == 1 ? EXIT_RUNTIME : EXIT_BAD_INPUT;
    }
    char buf[65536];
    ssize_t got = 0, r;
    while (got < (ssize_t)sizeof buf - 1 && (r = read(fd, buf + got, sizeof buf - 1 - (size_t)got)) > 0)
        got += r;
    close(fd);
    buf[got] = '\0';
    static const struct {
        const char *key;
        vf_param_field f;
    } keys[] = {{"\"k_n_per_m\": ", VF_PARAM_k},
                {"\"b_n_s_per_m\": ", VF_PARAM_b},
                {"\"omega_rad_s\": ", VF_PARAM_OMEGA}};
    if (!strstr(buf, "\"thickness_m\"")) {
        cli_error("--design: %s is not the JSON object of `vibroforce design --json`", path);
        return EXIT_BAD_INPUT;
    }
    for (size_t i = 0; i < 3; ++i) {
        const char *p = strstr(buf, keys[i].key);
        char *e;
        const double v = p ? vf_strtod_dec(p + strlen(keys[i].key), &e) : NAN;
        if (!p || e == p + strlen(keys[i].key) || !isfinite(v)) {
            cli_error("--design: %s has no number %s", path, keys[i].key);
            return EXIT_BAD_INPUT;
        }
        char origin[300];
        snprintf(origin, sizeof origin, "%.200s: %.*s", path, (int)strlen(keys[i].key) - 4,
                 keys[i].key + 1);
        cli_params_record(cp, CLI_LAYER_PARAMS, vf_param_name(keys[i].f), v, origin);
    }
    return 0;
}

/* ---- the rows, computed here or read back from the output ------------- */

typedef struct {
    const vf_study *s;
    long next, nchains;
    vf_text *text; /* one per chain */
    pthread_mutex_t mu;
    int nomem;
} pool;

static void *worker(void *arg)
{
    pool *P = arg;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    for (;;) {
        pthread_mutex_lock(&P->mu);
        const long c = P->next++;
        pthread_mutex_unlock(&P->mu);
        if (c >= P->nchains)
            break;
        if (!ws || vf_study_run_chain(P->s, c, ws, &P->text[c]) != VF_OK) {
            pthread_mutex_lock(&P->mu);
            P->nomem = 1;
            pthread_mutex_unlock(&P->mu);
        }
    }
    vf_steady_workspace_free(ws);
    return NULL;
}

/* what the summary needs of every row */
typedef struct {
    long n;
    int status_col, nstatus;
    char status_name[48][32];
    long status_count[48], kc_count[48];
    char kc_name[48][32];
    int nkc;
    unsigned char *status; /* index into status_name */
    double *fmean, *fmin, *ripple, *kover;
    long rows;
} rows_t;

static int name_id(char names[][32], int *n, long *count, const char *s, size_t l)
{
    for (int i = 0; i < *n; ++i)
        if (strlen(names[i]) == l && memcmp(names[i], s, l) == 0) {
            ++count[i];
            return i;
        }
    if (*n >= 48)
        return 47;
    snprintf(names[*n], 32, "%.*s", (int)(l < 31 ? l : 31), s);
    count[*n] = 1;
    return (*n)++;
}

static double field_num(const char *a, const char *z)
{
    if (a == z)
        return NAN;
    char buf[64];
    const size_t l = (size_t)(z - a) < sizeof buf - 1 ? (size_t)(z - a) : sizeof buf - 1;
    memcpy(buf, a, l);
    buf[l] = '\0';
    char *e;
    return vf_strtod_dec(buf, &e); /* "nan" reads as NaN, "inf" as inf */
}

/* one row: index,k,b,omega,<point columns>,status,... */
static int take_row(rows_t *R, const char *line, size_t len, int kc)
{
    const char *f[64];
    const char *z = line + len;
    if (len && z[-1] == '\n')
        --z;
    int nf = 0;
    f[nf++] = line;
    for (const char *c = line; c < z && nf < 63; ++c)
        if (*c == ',')
            f[nf++] = c + 1;
    f[nf] = z + 1;
    const int s = R->status_col;
    if (nf < s + 12)
        return -1;
    const long i = strtol(line, NULL, 10);
    if (i < 0 || i >= R->n)
        return -1;
#define END(k) (f[(k) + 1] - 1)
    R->status[i] = (unsigned char)name_id(R->status_name, &R->nstatus, R->status_count, f[s],
                                          (size_t)(END(s) - f[s]));
    R->fmean[i] = field_num(f[s + 7], END(s + 7));
    R->fmin[i] = field_num(f[s + 9], END(s + 9));
    R->ripple[i] = field_num(f[s + 11], END(s + 11));
    R->kover[i] = NAN;
    if (kc && nf >= s + 21) {
        /* a sample outside the model's domain has no k_c status of its
         * own: it counts under its status (invalid_input) */
        const char *ka = f[s + 18], *kz = END(s + 18);
        if (ka == kz) {
            ka = f[s];
            kz = END(s);
        }
        name_id(R->kc_name, &R->nkc, R->kc_count, ka, (size_t)(kz - ka));
        R->kover[i] = field_num(f[s + 20], END(s + 20));
    }
#undef END
    ++R->rows;
    return 0;
}

static int rows_alloc(rows_t *R, long n, int status_col)
{
    memset(R, 0, sizeof *R);
    R->n = n;
    R->status_col = status_col;
    R->status = calloc((size_t)n, 1);
    R->fmean = malloc((size_t)n * sizeof(double));
    R->fmin = malloc((size_t)n * sizeof(double));
    R->ripple = malloc((size_t)n * sizeof(double));
    R->kover = malloc((size_t)n * sizeof(double));
    if (!R->status || !R->fmean || !R->fmin || !R->ripple || !R->kover)
        return -1;
    for (long i = 0; i < n; ++i)
        R->fmean[i] = R->fmin[i] = R->ripple[i] = R->kover[i] = NAN;
    return 0;
}

static void rows_free(rows_t *R)
{
    free(R->status);
    free(R->fmean);
    free(R->fmin);
    free(R->ripple);
    free(R->kover);
}

/* SIGINT / SIGTERM while uq computes without --out: nothing is kept, and
 * the run says so (with --json as its object) before it ends 130 / 143.
 * Only async-signal-safe calls. */
static volatile sig_atomic_t interrupt_json;

static void on_interrupt(int sig)
{
    static const char text[] = "vibroforce: uq: interrupted: nothing is kept without --out "
                               "(--out FILE.csv keeps what is computed, and --resume goes on)\n";
    static const char json[] = "{\"status\": \"interrupted\", \"message\": \"nothing is kept "
                               "without --out\"}\n";
    ssize_t w = write(2, text, sizeof text - 1);
    if (interrupt_json)
        w = write(1, json, sizeof json - 1);
    (void)w;
    _exit(sig == SIGTERM ? 143 : 130);
}

/* json: -1 no interruption message (design's check samples), else whether
 * uq prints JSON */
static int compute_rows(const vf_study *s, int threads, rows_t *R, int kc, int json)
{
    pool P;
    memset(&P, 0, sizeof P);
    P.s = s;
    P.nchains = s->chains;
    P.text = calloc((size_t)s->chains, sizeof *P.text);
    if (!P.text) {
        cli_error_io("uq: out of memory");
        return EXIT_RUNTIME;
    }
    /* while the samples are computed only: the report after them is not
     * "nothing kept" */
    struct sigaction sa, old_int, old_term;
    if (json >= 0) {
        interrupt_json = json;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_interrupt;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, &old_int);
        sigaction(SIGTERM, &sa, &old_term);
    }
    pthread_mutex_init(&P.mu, NULL);
    pthread_t th[256];
    int nt = threads < 256 ? threads : 256, started = 0;
    for (int t = 0; t < nt; ++t)
        if (pthread_create(&th[started], NULL, worker, &P) == 0)
            ++started;
    if (!started)
        worker(&P); /* no thread could start: this one does it all */
    for (int t = 0; t < started; ++t)
        pthread_join(th[t], NULL);
    if (json >= 0) {
        sigaction(SIGINT, &old_int, NULL);
        sigaction(SIGTERM, &old_term, NULL);
    }
    pthread_mutex_destroy(&P.mu);
    int rc = P.nomem ? EXIT_RUNTIME : 0;
    if (rc)
        cli_error_io("uq: out of memory");
    for (long c = 0; c < s->chains; ++c) {
        const char *a = P.text[c].data;
        for (size_t off = 0; !rc && a && off < P.text[c].len;) {
            const char *nl = memchr(a + off, '\n', P.text[c].len - off);
            const size_t l = (size_t)(nl - (a + off)) + 1;
            take_row(R, a + off, l, kc);
            off += l;
        }
        vf_text_free(&P.text[c]);
    }
    free(P.text);
    return rc;
}

static int read_rows(const char *path, rows_t *R, int kc)
{
    const int fd = open(path, O_RDONLY);
    if (fd < 0) {
        cli_error_io("uq: cannot read back %s: %s", path, strerror(errno));
        return EXIT_RUNTIME;
    }
    sweep_reader r;
    sweep_reader_fd(&r, fd);
    const char *line;
    ssize_t l;
    int rc = 0;
    while ((l = sweep_getline(&r, &line)) > 0)
        if (line[0] != '#' && !(line[0] == 'i' && strncmp(line, "index,", 6) == 0))
            take_row(R, line, (size_t)l, kc);
    if (l < 0) {
        cli_error_io("uq: cannot read back %s: %s", path, strerror(r.err));
        rc = EXIT_RUNTIME;
    }
    sweep_reader_free(&r);
    close(fd);
    return rc;
}

/* ---- summaries ------------------------------------------------------------ */

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static const double levels[5] = {0.01, 0.05, 0.5, 0.95, 0.99};
static const char *const level_keys[5] = {"p01", "p05", "p50", "p95", "p99"};

/* quantiles of the finite values of x where the status is ok */
static long quantiles(const rows_t *R, const double *x, int ok_id, double *q)
{
    double *v = malloc((size_t)(R->n > 0 ? R->n : 1) * sizeof *v);
    long m = 0;
    for (long i = 0; v && i < R->n; ++i)
        if (R->status[i] == ok_id && isfinite(x[i]))
            v[m++] = x[i];
    if (v)
        qsort(v, (size_t)m, sizeof *v, cmp_double);
    for (int k = 0; k < 5; ++k)
        q[k] = v ? vf_quantile_sorted(v, m, levels[k]) : NAN;
    free(v);
    return m;
}

int uq_check_design(const uq_inputs *u, const vf_params *p, long n, vf_sampling how,
                    uint64_t seed, int threads, const double *lv, int nq, uq_check *out)
{
    memset(out, 0, sizeof *out);
    const int d = vf_uq_dim(&u->set);
    vf_study *s = calloc(1, sizeof *s);
    rows_t R;
    memset(&R, 0, sizeof R);
    int rc = EXIT_RUNTIME;
    if (!s || !(s->pts = malloc((size_t)n * (size_t)d * sizeof *s->pts))) {
        cli_error_io("design: out of memory for the check samples");
        goto out;
    }
    vf_steady_options_default(&s->opts);
    vf_design_problem_default(&s->design);
    snprintf(s->name, sizeof s->name, "check");
    s->quantity = VF_Q_STEADY;
    s->params = *p;
    s->npts = n;
    s->npcols = d;
    for (int i = 0; i < d; ++i)
        s->pcol[i] = u->set.id[i];
    for (long j = 0; j < n; ++j)
        uq_point(u, how, seed, (uint64_t)j, s->pts + j * d);
    snprintf(s->psource, sizeof s->psource, "design check");
    vf_error err;
    if (vf_study_check(s, &err) != VF_OK) {
        cli_error("design: the check samples: %s", err.message);
        rc = EXIT_BAD_INPUT;
        goto out;
    }
    if (rows_alloc(&R, n, 4 + d) != 0) { /* design: platform parameters only */
        cli_error_io("design: out of memory for the check samples");
        goto out;
    }
    if ((rc = compute_rows(s, threads, &R, 0, -1)) != 0)
        goto out;
    int ok_id = -1;
    for (int i = 0; i < R.nstatus; ++i)
        if (strcmp(R.status_name[i], "ok") == 0)
            ok_id = i;
    out->n = R.rows;
    out->ok = ok_id >= 0 ? R.status_count[ok_id] : 0;
    out->p_attached = R.rows ? (double)out->ok / (double)R.rows : NAN;
    vf_wilson_interval(out->ok, R.rows, 1.959963984540054, &out->lo, &out->hi);
    double *v = malloc((size_t)n * sizeof *v);
    long m = 0;
    for (long i = 0; v && i < n; ++i)
        if (R.status[i] == ok_id && isfinite(R.fmean[i]))
            v[m++] = R.fmean[i];
    if (v)
        qsort(v, (size_t)m, sizeof *v, cmp_double);
    for (int k = 0; k < nq && k < 8; ++k)
        out->q[k] = v ? vf_quantile_sorted(v, m, lv[k]) : NAN;
    free(v);
    rc = 0;
out:
    rows_free(&R);
    vf_study_free(s);
    return rc;
}

static void json_counts(cli_json *j, const char *key, char names[][32], const long *count, int n,
                        int skip_ok)
{
    cli_json_key(j, key);
    cli_json o;
    cli_json_begin(&o, stdout);
    for (int i = 0; i < n; ++i)
        if (!skip_ok || strcmp(names[i], "ok") != 0)
            cli_json_int(&o, names[i], count[i]);
    fputc('}', stdout);
}

static void print_counts(const char *title, char names[][32], const long *count, int n)
{
    printf("  %-16s", title);
    for (int i = 0; i < n; ++i)
        printf("%s%s %ld", i ? ", " : "", names[i], count[i]);
    printf("%s\n", n ? "" : "none");
}

/* ---- the reports ---------------------------------------------------------- */

/* what the reports need of the run */
typedef struct {
    const uq_inputs *u;
    const vf_study *s;
    rows_t *R; /* read only: non-const for the name tables' array type */
    int json, want_kc, d, ok_id;
    long samples, per, npts, nboot, nok;
    unsigned long long seed;
    vf_sampling how;
    const char *desc, *shown; /* the uncertain inputs, for files and for people */
} uq_run;

static const char *sampling_kind(vf_sampling how)
{
    return how == VF_SAMPLING_SOBOL ? "scrambled Sobol'" : "Monte Carlo";
}

/* the end of every report's JSON object: the statuses (and k_c's, where
 * computed), the model, the version */
static void json_end_report(cli_json *j, const uq_run *r)
{
    rows_t *R = r->R;
    json_counts(j, "status_counts", R->status_name, R->status_count, R->nstatus, 1);
    if (r->want_kc)
        json_counts(j, "k_c_status_counts", R->kc_name, R->kc_count, R->nkc, 0);
    cli_json_model(j, &r->s->params);
    cli_json_end(j);
}

/* the distribution of the push: p_attached, quantiles, statuses */
static int report_uq(const uq_run *r)
{
    rows_t *Rp = r->R;
    const uq_inputs *u = r->u;
    const vf_params *p = &r->s->params;
    const unsigned long long seed = r->seed;
    const vf_sampling how = r->how;
    const int ok_id = r->ok_id;
    const int json = r->json, want_kc = r->want_kc;
    const long nok = r->nok;
    const char *desc = r->desc, *shown = r->shown, *kind = sampling_kind(how);
    double plo, phi;
    vf_wilson_interval(nok, Rp->rows, 1.959963984540054, &plo, &phi);
    const double pa = Rp->rows ? (double)nok / (double)Rp->rows : NAN;
    const double *series[4] = {Rp->fmean, Rp->ripple, Rp->fmin, Rp->kover};
    static const char *const names[4] = {"force_mean_n", "ripple", "force_min_n", "k_over_k_c"};
    static const char *const labels[4] = {"F_mean (N)", "ripple", "F_min (N)", "k / k_c"};
    double q[4][5];
    long used[4];
    for (int k = 0; k < 4; ++k)
        used[k] = quantiles(Rp, series[k], ok_id, q[k]);
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", "ok");
        cli_json_int(&j, "samples", Rp->rows);
        cli_json_str(&j, "sampling", how == VF_SAMPLING_SOBOL ? "sobol" : "mc");
        cli_json_int(&j, "seed", (long)seed);
        cli_json_str(&j, "uncertain", desc);
        cli_json_num(&j, "p_attached", pa);
        cli_json_key(&j, "p_attached_ci");
        printf("[%.17g, %.17g]", plo, phi);
        cli_json_str(&j, "p_attached_ci_method", "wilson_95");
        cli_json_key(&j, "quantiles");
        cli_json qo;
        cli_json_begin(&qo, stdout);
        for (int k = 0; k < 4; ++k) {
            if (k == 3 && !want_kc)
                continue;
            cli_json_key(&qo, names[k]);
            cli_json o;
            cli_json_begin(&o, stdout);
            for (int l = 0; l < 5; ++l)
                cli_json_num(&o, level_keys[l], q[k][l]);
            cli_json_int(&o, "n", used[k]);
            fputc('}', stdout);
        }
        fputc('}', stdout);
        json_end_report(&j, r);
    } else {
        /* the nominal k, b, omega, or "uncertain" where they are */
        char kbw[3][40];
        const vf_param_field kf[3] = {VF_PARAM_k, VF_PARAM_b, VF_PARAM_OMEGA};
        const double kv[3] = {p->k_n_per_m, p->b_n_s_per_m, p->omega_rad_s};
        const unsigned unc = uq_inputs_fields(u);
        for (int i = 0; i < 3; ++i) {
            if (unc & VF_PARAM_BIT(kf[i]))
                snprintf(kbw[i], sizeof kbw[i], "uncertain");
            else
                snprintf(kbw[i], sizeof kbw[i], "%.9g %s", kv[i],
                         i == 0 ? "N/m" : (i == 1 ? "N s/m" : "rad/s"));
        }
        printf("uq at k = %s, b = %s, omega = %s: %ld samples (%s, seed %llu)\n", kbw[0],
               kbw[1], kbw[2], Rp->rows, kind, seed);
        printf("  uncertain       %s\n", shown);
        printf("  p_attached      %.6g, 95 %% Wilson interval [%.6g, %.6g]: certified and "
               "attached in %ld of %ld\n",
               pa, plo, phi, nok, Rp->rows);
        printf("  quantiles       %-14s%-14s%-14s%-14s%-14s(of the certified samples)\n",
               "1 %", "5 %", "50 %", "95 %", "99 %");
        for (int k = 0; k < 4; ++k) {
            if (k == 3 && !want_kc)
                continue;
            printf("  %-15s", labels[k]);
            for (int l = 0; l < 5; ++l)
                printf(" %-13.6g", q[k][l]);
            printf("\n");
        }
        print_counts("status", Rp->status_name, Rp->status_count, Rp->nstatus);
        if (want_kc)
            print_counts("k_c status", Rp->kc_name, Rp->kc_count, Rp->nkc);
    }
    return 0;
}

/* Sobol' indices of F_mean and ripple with bootstrap intervals */
static int report_sobol(const uq_run *r)
{
    rows_t *Rp = r->R;
    const uq_inputs *u = r->u;
    const vf_params *p = &r->s->params;
    const unsigned long long seed = r->seed;
    const vf_sampling how = r->how;
    const int ok_id = r->ok_id;
    const int json = r->json, d = r->d;
    const long samples = r->samples, per = r->per, nboot = r->nboot;
    const char *desc = r->desc, *shown = r->shown, *kind = sampling_kind(how);
    int rc = 0;
    const long N = samples;
    double *fA = malloc((size_t)N * sizeof *fA), *fB = malloc((size_t)N * sizeof *fB),
           *fAB = malloc((size_t)N * (size_t)d * sizeof *fAB);
    vf_sobol_result res[2];
    const double *src[2] = {Rp->fmean, Rp->ripple};
    static const char *const names[2] = {"force_mean_n", "ripple"};
    vf_status st[2] = {VF_ERR_NO_MEMORY, VF_ERR_NO_MEMORY};
    for (int o = 0; o < 2 && fA && fB && fAB; ++o) {
        for (long j = 0; j < N; ++j) {
            /* a sample that is not certified drops its row */
            const long b = j * per;
            fA[j] = (long)Rp->status[b] == ok_id ? src[o][b] : NAN;
            fB[j] = (long)Rp->status[b + 1] == ok_id ? src[o][b + 1] : NAN;
            for (int i = 0; i < d; ++i)
                fAB[(long)i * N + j] = (long)Rp->status[b + 2 + i] == ok_id ? src[o][b + 2 + i] : NAN;
        }
        st[o] = vf_sobol_indices(d, N, fA, fB, fAB, (int)nboot, seed, 0.95, &res[o]);
    }
    free(fA);
    free(fB);
    free(fAB);
    if (st[0] == VF_ERR_NO_MEMORY || st[1] == VF_ERR_NO_MEMORY) {
        cli_error_io("uq --sobol: out of memory");
        return EXIT_RUNTIME;
    }
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", st[0] == VF_OK ? "ok" : "invalid_input");
        cli_json_int(&j, "samples", N);
        cli_json_int(&j, "evaluations", Rp->rows);
        cli_json_str(&j, "sampling", how == VF_SAMPLING_SOBOL ? "sobol" : "mc");
        cli_json_int(&j, "seed", (long)seed);
        cli_json_str(&j, "uncertain", desc);
        cli_json_str(&j, "estimators", "saltelli2010_first_jansen_total");
        cli_json_int(&j, "bootstrap", nboot);
        cli_json_key(&j, "sobol");
        cli_json so;
        cli_json_begin(&so, stdout);
        for (int o = 0; o < 2; ++o) {
            cli_json_key(&so, names[o]);
            cli_json oo;
            cli_json_begin(&oo, stdout);
            cli_json_int(&oo, "rows_used", res[o].rows_used);
            cli_json_num(&oo, "mean", res[o].mean);
            cli_json_num(&oo, "variance", res[o].variance);
            for (int i = 0; i < d; ++i) {
                const vf_sobol_index *x = &res[o].index[i];
                cli_json_key(&oo, vf_study_axis_name(u->set.id[i]));
                cli_json e;
                cli_json_begin(&e, stdout);
                cli_json_num(&e, "first", x->first);
                cli_json_key(&e, "first_ci");
                printf("[%.17g, %.17g]", x->first_lo, x->first_hi);
                cli_json_num(&e, "total", x->total);
                cli_json_key(&e, "total_ci");
                printf("[%.17g, %.17g]", x->total_lo, x->total_hi);
                fputc('}', stdout);
            }
            fputc('}', stdout);
        }
        fputc('}', stdout);
        json_end_report(&j, r);
    } else {
        printf("Sobol' indices at k = %.9g N/m, b = %.9g N s/m, omega = %.10g rad/s: N = %ld "
               "(%ld solves, %s, seed %llu)\n",
               p->k_n_per_m, p->b_n_s_per_m, p->omega_rad_s, N, Rp->rows, kind, seed);
        printf("  uncertain       %s\n", shown);
        for (int o = 0; o < 2; ++o) {
            printf("  %s (%ld of %ld rows certified throughout)%s\n", names[o],
                   res[o].rows_used, N, st[o] == VF_OK ? "" : ": no variance, no indices");
            for (int i = 0; i < d && st[o] == VF_OK; ++i) {
                const vf_sobol_index *x = &res[o].index[i];
                printf("    %-20s first %8.4f [%7.4f, %7.4f]   total %8.4f [%7.4f, %7.4f]\n",
                       vf_study_axis_name(u->set.id[i]), x->first, x->first_lo, x->first_hi,
                       x->total, x->total_lo, x->total_hi);
            }
        }
        printf("  (Saltelli 2010 first order, Jansen total; 95 %% percentile bootstrap of "
               "%ld)\n",
               nboot);
        print_counts("status", Rp->status_name, Rp->status_count, Rp->nstatus);
    }
    if (st[0] != VF_OK)
        rc = EXIT_NOT_OK;
    return rc;
}

/* Morris elementary effects */
static int report_morris(const uq_run *r)
{
    rows_t *Rp = r->R;
    const uq_inputs *u = r->u;
    const vf_params *p = &r->s->params;
    const unsigned long long seed = r->seed;
    const int ok_id = r->ok_id;
    const int json = r->json, d = r->d;
    const long samples = r->samples, npts = r->npts;
    const char *desc = r->desc, *shown = r->shown;
    vf_morris_index m[2][VF_UQ_MAX_DIM];
    const double *src[2] = {Rp->fmean, Rp->ripple};
    static const char *const names[2] = {"force_mean_n", "ripple"};
    double *f = malloc((size_t)npts * sizeof *f);
    if (!f) {
        cli_error_io("uq --morris: out of memory");
        return EXIT_RUNTIME;
    }
    for (int o = 0; o < 2; ++o) {
        for (long i = 0; i < npts; ++i)
            f[i] = (long)Rp->status[i] == ok_id ? src[o][i] : NAN;
        vf_morris_effects(d, samples, seed, f, m[o]);
    }
    free(f);
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", "ok");
        cli_json_int(&j, "trajectories", samples);
        cli_json_int(&j, "evaluations", Rp->rows);
        cli_json_int(&j, "seed", (long)seed);
        cli_json_str(&j, "uncertain", desc);
        cli_json_key(&j, "morris");
        cli_json so;
        cli_json_begin(&so, stdout);
        for (int o = 0; o < 2; ++o) {
            cli_json_key(&so, names[o]);
            cli_json oo;
            cli_json_begin(&oo, stdout);
            for (int i = 0; i < d; ++i) {
                cli_json_key(&oo, vf_study_axis_name(u->set.id[i]));
                cli_json e;
                cli_json_begin(&e, stdout);
                cli_json_num(&e, "mu", m[o][i].mu);
                cli_json_num(&e, "mu_star", m[o][i].mu_star);
                cli_json_num(&e, "sigma", m[o][i].sigma);
                cli_json_int(&e, "effects", m[o][i].effects);
                fputc('}', stdout);
            }
            fputc('}', stdout);
        }
        fputc('}', stdout);
        json_end_report(&j, r);
    } else {
        printf("Morris elementary effects at k = %.9g N/m, b = %.9g N s/m, omega = %.10g "
               "rad/s: %ld trajectories (%ld solves, seed %llu)\n",
               p->k_n_per_m, p->b_n_s_per_m, p->omega_rad_s, samples, Rp->rows, seed);
        printf("  uncertain       %s\n", shown);
        printf("  per unit of each input's quantile level (4 levels, step 1/2)\n");
        for (int o = 0; o < 2; ++o) {
            printf("  %s\n", names[o]);
            for (int i = 0; i < d; ++i)
                printf("    %-20s mu %12.5g   mu* %12.5g   sigma %12.5g   (%ld effects)\n",
                       vf_study_axis_name(u->set.id[i]), m[o][i].mu, m[o][i].mu_star,
                       m[o][i].sigma, m[o][i].effects);
        }
        print_counts("status", Rp->status_name, Rp->status_count, Rp->nstatus);
    }
    return 0;
}

/* ---- the driver's steps ---------------------------------------------------- */

/* a step's value for "settled: go on" */
enum { UQ_GO_ON = -1 };

/* what the command line and the study file settle for the run */
typedef struct {
    int json, mode, kc, d, want_kc;
    long samples, per, npts, nboot, threads;
    unsigned long long seed;
    vf_sampling how;
    sweep_run_options ro;
    char desc[1400], shown[1400]; /* the uncertain inputs, for files and for people */
} uq_plan;

/* parses the command line into A, cp and P; UQ_GO_ON, or the exit code (0 after --help) */
static int parse_uq_command(int argc, char **argv, cli_params *cp, uq_inputs *u, uq_load *L,
                            uq_args *A, uq_plan *P)
{
    uq_inputs_init(u, VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_k) | VF_PARAM_BIT(VF_PARAM_b) |
                          VF_PARAM_BIT(VF_PARAM_OMEGA),
                   "the steady push against a wall does not depend on it");
    L->cp = cp;
    L->u = u;
    snprintf(L->name, sizeof L->name, "uq");
    *A = (uq_args){.u = u, .nboot = 500, .threads = 0, .kc = 1, .ro = {NULL, 0, 0, 0, 1, 1}};
    const int pr = cli_parse(&uq_cmd, argc, argv, cp, &P->json, uq_flag, A);
    if (pr != CLI_PARSE_OK)
        return pr == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    P->nboot = A->nboot;
    P->threads = A->threads;
    P->kc = A->kc;
    P->ro = A->ro;
    if (A->sobol && A->morris) {
        cli_error("uq: --sobol and --morris are two different studies: give one");
        return EXIT_BAD_INPUT;
    }
    P->mode = A->sobol ? MODE_SOBOL : A->morris ? MODE_MORRIS : MODE_UQ;
    return UQ_GO_ON;
}

/* reads --design's k, b and omega, then the --study file; 0 or the exit code */
static int load_design_and_study(const uq_args *A, cli_params *cp, uq_load *L)
{
    int rc;
    if (A->design_path && (rc = read_design(A->design_path, cp)) != 0)
        return rc;
    if (A->study_path) {
        const cli_ini_section secs[] = {{"study", study_keys},     {"uq", uq_keys},
                                        {"uncertain", uq_uncertain_keys}, cli_param_sections[0],
                                        cli_param_sections[1],      cli_param_sections[2]};
        char err[1200];
        cp->ini_layer = CLI_LAYER_STUDY;
        const int r = cli_ini_load("study file", A->study_path, secs, 6, load_key, L, err,
                                   sizeof err);
        if (r != 0) {
            cli_ini_report(r, err);
            return r == CLI_INI_IO ? EXIT_RUNTIME : EXIT_BAD_INPUT;
        }
    }
    return 0;
}

/* settles samples, sampling and seed (flags over [uq] over defaults); 0 or EXIT_BAD_INPUT */
static int settle_sampling(const uq_args *A, const uq_load *L, uq_plan *P)
{
    const char *samples_t = A->samples_t, *sampling_t = A->sampling_t, *seed_t = A->seed_t;
    P->samples = 4096;
    P->seed = 1;
    P->how = VF_SAMPLING_SOBOL;
    /* [uq] values, then the flags */
    const char *samples_src = samples_t ? "--samples" : L->samples_where;
    if (!samples_t && L->samples_v[0])
        samples_t = L->samples_v;
    if (samples_t) {
        char why[200];
        if (cli_parse_long(samples_t, 1, 100000000L, &P->samples, why, sizeof why) != 0) {
            cli_error("%s: %s (at least 1 sample)", samples_src, why);
            return EXIT_BAD_INPUT;
        }
    }
    const char *sampling_src = sampling_t ? "--sampling" : L->sampling_where;
    if (!sampling_t && L->sampling_v[0])
        sampling_t = L->sampling_v;
    if (sampling_t) {
        if (strcmp(sampling_t, "sobol") == 0)
            P->how = VF_SAMPLING_SOBOL;
        else if (strcmp(sampling_t, "mc") == 0)
            P->how = VF_SAMPLING_MC;
        else {
            cli_error("%s: '%s' is not sobol or mc", sampling_src, sampling_t);
            return EXIT_BAD_INPUT;
        }
    }
    const char *seed_src = seed_t ? "--seed" : L->seed_where;
    if (!seed_t && L->seed_v[0])
        seed_t = L->seed_v;
    if (seed_t) {
        char *e;
        errno = 0;
        P->seed = strtoull(seed_t, &e, 10);
        if (e == seed_t || *e || errno || seed_t[0] == '-') {
            cli_error("%s: '%s' is not an integer in [0, 2^64)", seed_src, seed_t);
            return EXIT_BAD_INPUT;
        }
    }
    if (P->how == VF_SAMPLING_SOBOL && P->samples > (1L << 31) / 32) {
        cli_error("%s: at most %ld Sobol' samples", samples_src, (1L << 31) / 32);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

/* loads and checks the model and finishes the uncertain inputs; 0 or the exit code */
static int settle_model(cli_params *cp, uq_inputs *u, uq_plan *P)
{
    if (cli_params_load(cp) != 0)
        return EXIT_BAD_INPUT;
    /* k, b and omega are needed, as numbers or as distributions */
    const unsigned need = VF_PARAM_BIT(VF_PARAM_k) | VF_PARAM_BIT(VF_PARAM_b) |
                          VF_PARAM_BIT(VF_PARAM_OMEGA);
    if (cli_params_require(cp, need & ~uq_inputs_fields(u)) != 0)
        return EXIT_BAD_INPUT;
    if (cli_params_check(cp, VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_OMEGA)) != 0)
        return EXIT_BAD_INPUT;
    int rc;
    if ((rc = uq_inputs_finish(u)) != 0)
        return rc;
    if (u->cov_path) {
        char why[200];
        if (cli_text_check(u->cov_path, 1024, why, sizeof why) != 0) {
            cli_error("--covariance: %s", why);
            return EXIT_BAD_INPUT;
        }
    }
    P->d = vf_uq_dim(&u->set);
    if (P->mode == MODE_SOBOL && 2 * P->d > VF_SOBOL_MAX_DIM) {
        cli_error("uq --sobol: %d uncertain parameters, at most %d", P->d, VF_SOBOL_MAX_DIM / 2);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

/* counts the points, within what --out's header and a study hold; 0 or EXIT_BAD_INPUT */
static int settle_points(uq_plan *P)
{
    const int d = P->d;
    P->per = P->mode == MODE_SOBOL ? d + 2 : P->mode == MODE_MORRIS ? d + 1 : 1;
    P->npts = P->samples * P->per;
    if ((double)P->npts * d > 2.5e6 && P->ro.out) {
        cli_error("uq --out: %ld points of %d values do not fit a sweep file's header (at most "
                  "2.5e6 values); use fewer samples, or no --out",
                  P->npts, d);
        return EXIT_BAD_INPUT;
    }
    if (P->npts > VF_GRID_MAX_POINTS) {
        cli_error("uq: %ld points, more than %ld", P->npts, VF_GRID_MAX_POINTS);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

/* fills every sample's points: one, A B AB_1..AB_d (--sobol) or d + 1 (--morris) */
static void fill_points(double *pts, const uq_inputs *u, const uq_plan *P)
{
    const int d = P->d;
    const long per = P->per;
    const unsigned long long seed = P->seed;
    const vf_sampling how = P->how;
    for (long j = 0; j < P->samples; ++j) {
        double *row = pts + j * per * d;
        if (P->mode == MODE_UQ) {
            uq_point(u, how, seed, (uint64_t)j, row);
        } else if (P->mode == MODE_SOBOL) {
            double w[2 * VF_UQ_MAX_DIM], ab[VF_UQ_MAX_DIM];
            vf_sample_point(how, seed, (uint64_t)j, 2 * d, w);
            vf_uq_transform(&u->set, w, row);         /* A */
            vf_uq_transform(&u->set, w + d, row + d); /* B */
            for (int i = 0; i < d; ++i) {
                memcpy(ab, w, (size_t)d * sizeof *ab);
                ab[i] = w[d + i];
                vf_uq_transform(&u->set, ab, row + (2 + i) * d);
            }
        } else {
            double w[(VF_UQ_MAX_DIM + 1) * VF_UQ_MAX_DIM];
            int moved[VF_UQ_MAX_DIM], sign[VF_UQ_MAX_DIM];
            vf_morris_trajectory(d, seed, j, w, moved, sign);
            for (int k = 0; k <= d; ++k)
                vf_uq_transform(&u->set, w + k * d, row + k * d);
        }
    }
}

/* sets up the study (model, columns, points, provenance) and checks it; 0 or the exit code */
static int build_study(vf_study *s, const char *name, const cli_params *cp, const uq_inputs *u,
                       uq_plan *P)
{
    const vf_params *p = &cp->p;
    const int d = P->d;
    vf_steady_options_default(&s->opts);
    vf_design_problem_default(&s->design);
    snprintf(s->name, sizeof s->name, "%s", name);
    s->quantity = (P->mode == MODE_UQ && P->kc) ? VF_Q_UQ : VF_Q_STEADY;
    s->params = *p;
    s->npts = P->npts;
    s->npcols = d;
    for (int i = 0; i < d; ++i)
        s->pcol[i] = u->set.id[i];
    s->pts = malloc((size_t)P->npts * (size_t)d * sizeof *s->pts);
    if (!s->pts) {
        s->npts = 0;
        cli_error_io("uq: out of memory for %ld points", P->npts);
        return EXIT_RUNTIME;
    }
    fill_points(s->pts, u, P);
    uq_inputs_describe(u, P->desc, sizeof P->desc, 1);
    uq_inputs_describe(u, P->shown, sizeof P->shown, 0);
    snprintf(s->psource, sizeof s->psource, "uq%s %s seed=%llu samples=%ld: %s",
             P->mode == MODE_SOBOL ? " --sobol (Saltelli: A, B, AB_1..AB_d per sample)"
             : P->mode == MODE_MORRIS ? " --morris (trajectories of d + 1 points)"
                                      : "",
             P->how == VF_SAMPLING_SOBOL ? "sobol" : "mc", P->seed, P->samples, P->desc);
    /* a model value more specific than a distribution naming its field
     * wins at every sample, as a single-valued axis */
    int layer[VF_AX_COUNT], from[VF_AX_COUNT];
    for (int a = 0; a < VF_AX_COUNT; ++a)
        layer[a] = CLI_LAYER_PARAMS;
    for (int i = 0; i < d; ++i) /* the covariance's block (after the u->n) is a flag's */
        layer[u->set.id[i]] = i >= u->n || strncmp(u->origin[i], "--", 2) == 0
                                  ? CLI_LAYER_FLAGS
                                  : CLI_LAYER_STUDY;
    sweep_study_keep_specific(s, cp, layer, from);
    vf_error err;
    const vf_status sc = vf_study_check(s, &err);
    if (sc != VF_OK) {
        if (sc == VF_ERR_NO_MEMORY) {
            cli_error_io("uq: out of memory");
            return EXIT_RUNTIME;
        }
        cli_error("uq: %s%s%s", err.name, err.name[0] ? ": " : "", err.message);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

/* --out: runs the study into its sweep file and reads the rows back; 0 or the exit code */
static int run_to_file(const vf_study *s, uq_plan *P, rows_t *R)
{
    sweep_run_options *ro = &P->ro;
    if (ro->shard_n > s->chains) {
        cli_error("--shard: %ld parts for %ld points", ro->shard_n, s->chains);
        return EXIT_BAD_INPUT;
    }
    cli_target t;
    char terr[600];
    const int tr = cli_target_resolve(ro->out, &t, terr, sizeof terr);
    if (tr != 0) {
        cli_error("%s", terr);
        return tr;
    }
    const int stream = t.kind != CLI_TARGET_FILE;
    char *final_path = t.path ? strdup(t.path) : NULL;
    cli_target_free(&t);
    if (stream) {
        free(final_path);
        cli_error("uq --out: '%s' is not a regular file: uq reads its summary back from "
                  "the file (use sweep --points for a stream)",
                  ro->out);
        return EXIT_BAD_INPUT;
    }
    ro->threads = (int)P->threads;
    int rc = sweep_run(s, ro);
    if (rc == 0)
        rc = read_rows(final_path ? final_path : ro->out, R, P->want_kc);
    free(final_path);
    return rc;
}

/* computes every row of the study into R, through --out or here; 0 or the exit code */
static int run_study(const vf_study *s, const uq_inputs *u, uq_plan *P, rows_t *R)
{
    const int d = P->d;
    if (P->threads == 0) {
        const long nc = sysconf(_SC_NPROCESSORS_ONLN);
        P->threads = nc > 0 ? nc : 1;
    }
    int ncols = 4;
    for (int i = 0; i < d; ++i)
        ncols += !(u->set.id[i] == VF_AX_K || u->set.id[i] == VF_AX_B || u->set.id[i] == VF_AX_OMEGA);
    if (rows_alloc(R, P->npts, ncols) != 0) {
        cli_error_io("uq: out of memory");
        return EXIT_RUNTIME;
    }
    P->want_kc = s->quantity == VF_Q_UQ;
    if (P->ro.out)
        return run_to_file(s, P, R);
    if (P->ro.resume || P->ro.shard_n > 1) {
        cli_error("uq: --resume and --shard need --out FILE.csv");
        return EXIT_BAD_INPUT;
    }
    return compute_rows(s, (int)P->threads, R, P->want_kc, P->json);
}

/* reports the mode's study from its rows; the exit code */
static int report_study(const uq_inputs *u, const vf_study *s, rows_t *R, const uq_plan *P)
{
    int ok_id = -1;
    for (int i = 0; i < R->nstatus; ++i)
        if (strcmp(R->status_name[i], "ok") == 0)
            ok_id = i;
    const long nok = ok_id >= 0 ? R->status_count[ok_id] : 0;
    const uq_run run = {.u = u, .s = s, .R = R, .json = P->json, .want_kc = P->want_kc,
                        .d = P->d, .ok_id = ok_id, .samples = P->samples, .per = P->per,
                        .npts = P->npts, .nboot = P->nboot, .nok = nok, .seed = P->seed,
                        .how = P->how, .desc = P->desc, .shown = P->shown};
    return P->mode == MODE_UQ ? report_uq(&run) : P->mode == MODE_SOBOL ? report_sobol(&run)
                                                                        : report_morris(&run);
}

int cmd_uq(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    uq_inputs *u = calloc(1, sizeof *u);
    vf_study *s = calloc(1, sizeof *s);
    uq_load *L = calloc(1, sizeof *L);
    rows_t R;
    memset(&R, 0, sizeof R);
    uq_args A;
    uq_plan P = {.json = 0, .mode = MODE_UQ};
    int rc = EXIT_RUNTIME;
    if (!u || !s || !L) {
        cli_error_io("uq: out of memory");
        goto done;
    }
    if ((rc = parse_uq_command(argc, argv, &cp, u, L, &A, &P)) != UQ_GO_ON)
        goto done;
    if ((rc = load_design_and_study(&A, &cp, L)) != 0)
        goto done;
    if ((rc = settle_sampling(&A, L, &P)) != 0)
        goto done;
    if ((rc = settle_model(&cp, u, &P)) != 0)
        goto done;
    if ((rc = settle_points(&P)) != 0)
        goto done;
    if ((rc = build_study(s, L->name, &cp, u, &P)) != 0)
        goto done;
    if ((rc = run_study(s, u, &P, &R)) != 0)
        goto done;
    rc = report_study(u, s, &R, &P);
done:
    rows_free(&R);
    vf_study_free(s);
    free(u);
    free(L);
    return rc;
}
