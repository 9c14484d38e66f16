/* cmd_verify.c - `vibroforce verify FILE [--sample N]`: checks a finished
 * sweep file (or a shard) against itself and against the tool. Its header
 * must be the one its own study gives (the study is rebuilt from it and
 * the header regenerated, study id included); its rows must be in order
 * and well formed and match the checksum of its end line (sweep_file.h).
 * Then N rows spread over the file are recomputed, each with the whole
 * continuation chain that holds it (a chain is the unit a sweep computes:
 * vf_study_run_chain), and compared byte for byte; the rows that differ
 * are printed with their index. Streams the file: one chain in memory. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "sweep_file.h"

enum { OPT_SAMPLE = OPT_COMMAND_FIRST };

static const cli_command verify_cmd = {
    .name = "verify",
    .usage = "Usage: vibroforce verify FILE.csv [--sample N]\n"
             "Check a sweep file (vibroforce sweep or merge; a shard too): its header must\n"
             "be the one its own study gives, its rows in order and well formed, and its\n"
             "end line's checksum must match them. Then N rows spread evenly over the file\n"
             "(the first and the last included) are recomputed with the chain that holds\n"
             "each, and compared byte for byte; every row of those chains that differs is\n"
             "printed with its index.\n",
    .flags = (const cli_flag[]){
        {"sample", OPT_SAMPLE, "N", NULL, "rows to recompute (default 20; 0: none; 'all': every row)"},
        {0}},
    .positionals = 1,
    .epilog = "Exit status: 0 verified, 3 the file does not verify (damaged rows, a wrong\n"
              "checksum or recomputed rows that differ), 2 not a sweep file of this version,\n"
              "1 it cannot be read.\n",
};

static int verify_flag(void *user, int code, const char *arg, double v)
{
    long *sample = user;
    (void)v;
    if (code != OPT_SAMPLE)
        return -1;
    if (strcmp(arg, "all") == 0) {
        *sample = -1;
        return 0;
    }
    return cli_flag_long("sample", arg, 0, 1000000000L, sample);
}


typedef struct {
    char *data;
    size_t len, cap;
} buf;

static int buf_add(buf *b, const char *p, size_t n)
{
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->len + n + 1)
            cap *= 2;
        char *d = realloc(b->data, cap);
        if (!d)
            return -1;
        b->data = d;
        b->cap = cap;
    }
    memcpy(b->data + b->len, p, n);
    b->len += n;
    b->data[b->len] = '\0';
    return 0;
}

/* sample k of n over rows first..first + R - 1: evenly spread, the first
 * and the last row included */
static long sample_row(long k, long n, long first, long R)
{
    return n == 1 ? first : first + (long)((double)k * (double)(R - 1) / (double)(n - 1));
}

/* the next line of [*p, z), '\n' included */
static size_t next_row(const char **p, const char *z)
{
    const char *nl = memchr(*p, '\n', (size_t)(z - *p));
    const size_t l = nl ? (size_t)(nl - *p) + 1 : (size_t)(z - *p);
    *p += l;
    return l;
}

/* Compares the rows of chain c as the file has them (mine) with the tool's
 * (theirs); prints those that differ. Returns how many do. */
static long compare_chain(long first_row, const buf *file, const vf_text *tool)
{
    long differ = 0, idx = first_row;
    const char *a = file->data, *az = file->data + file->len;
    const char *b = tool->data, *bz = tool->data + tool->len;
    while (a < az || b < bz) {
        const char *ra = a, *rb = b;
        const size_t la = a < az ? next_row(&a, az) : 0, lb = b < bz ? next_row(&b, bz) : 0;
        if (la != lb || memcmp(ra, rb, la) != 0) {
            ++differ;
            printf("row %ld differs\n  in the file: %.*s%s  recomputed:  %.*s%s", idx, (int)la,
                   ra, la && ra[la - 1] == '\n' ? "" : "(missing)\n", (int)lb, rb,
                   lb && rb[lb - 1] == '\n' ? "" : "(missing)\n");
        }
        ++idx;
    }
    return differ;
}

/* One verification: the file, what is read from it and what recomputes it. */
typedef struct {
    const char *path;
    int fd;
    sweep_reader r;
    sweep_header h;
    int have_header;
    vf_study *s;
    vf_steady_workspace *ws;
    buf chain;   /* the rows of the chain being read, as the file has them */
    vf_text tool; /* the same chain as the tool computes it */
    char why[1200];
} verifier;

/* What the pass over the rows found. */
typedef struct {
    long first, last, R; /* the file's rows: first..last, R of them */
    sweep_sum sum;
    long bad_rows, differ, recomputed, chains;
} verify_tally;

/* Reports a failed read of the file: EXIT_RUNTIME. */
static int verify_read_error(const verifier *v)
{
    cli_error_io("verify: cannot read '%s': %s", v->path, strerror(v->r.err));
    return EXIT_RUNTIME;
}

/* Reports a failed allocation (or chain computation): EXIT_RUNTIME. */
static int verify_nomem(void)
{
    cli_error_io("verify: out of memory");
    return EXIT_RUNTIME;
}

/* Opens the file, sets up its reader, study and workspace: 0, or EXIT_RUNTIME (nothing held). */
static int verify_open(verifier *v, const char *path, struct stat *st)
{
    memset(v, 0, sizeof *v);
    v->path = path;
    v->fd = open(path, O_RDONLY | O_NOCTTY | O_CLOEXEC);
    if (v->fd < 0 || fstat(v->fd, st) != 0) {
        cli_error_io("verify: cannot open '%s': %s", path, strerror(errno));
        if (v->fd >= 0)
            close(v->fd);
        return EXIT_RUNTIME;
    }
    sweep_reader_fd(&v->r, v->fd);
    v->s = calloc(1, sizeof *v->s);
    v->ws = vf_steady_workspace_new();
    return 0;
}

/* Frees what verify_open and the header set up and closes the file. */
static void verify_close(verifier *v)
{
    free(v->chain.data);
    vf_text_free(&v->tool);
    vf_steady_workspace_free(v->ws);
    if (v->have_header)
        sweep_header_free(&v->h);
    sweep_reader_free(&v->r);
    vf_study_free(v->s);
    close(v->fd);
}

/* Reads the header and rebuilds its study: -1 to go on, else the exit code. */
static int verify_header(verifier *v, const struct stat *st)
{
    if (S_ISDIR(st->st_mode)) {
        cli_error("verify: '%s' is a folder, not a sweep file", v->path);
        return EXIT_BAD_INPUT;
    }
    if (sweep_header_read(&v->r, v->path, &v->h, v->why, sizeof v->why) != 0) {
        const int io = v->r.err && v->r.err != EFBIG;
        if (io)
            cli_error_io("verify: %s", v->why);
        else
            cli_error("verify: %s", v->why);
        return io ? EXIT_RUNTIME : EXIT_BAD_INPUT;
    }
    v->have_header = 1;
    const int hs = sweep_header_study(&v->h, v->s, v->why, sizeof v->why);
    if (hs != 0) {
        printf("%s: does not verify: %s\n", v->path, v->why);
        if (hs == -1)
            cli_error("verify: '%s': %s", v->path, v->why);
        return hs == -1 ? EXIT_BAD_INPUT : EXIT_NOT_OK;
    }
    return -1;
}

/* Recomputes chain ci (read whole into v->chain) and compares it row by row: 0 or EXIT_RUNTIME. */
static int verify_chain(verifier *v, long ci, verify_tally *t)
{
    const long L = v->s->chain_length;
    v->tool.len = 0;
    if (vf_study_run_chain(v->s, ci, v->ws, &v->tool) != VF_OK)
        return verify_nomem();
    t->differ += compare_chain(ci * L, &v->chain, &v->tool);
    t->recomputed += L;
    ++t->chains;
    v->chain.len = 0;
    return 0;
}

/* Checks and sums every row, recomputes the sampled chains: -1 to go on, else the exit code. */
static int verify_rows(verifier *v, long sample, verify_tally *t)
{
    const long L = v->s->chain_length, first = t->first, last = t->last, R = t->R;
    const long N = (sample < 0 || sample > R) ? R : sample;
    /* the chain of each sampled row is recomputed */
    long k = 0, next_chain = N > 0 ? first / L : -1;
    const char *line;
    ssize_t l;
    for (long idx = first; idx <= last; ++idx) {
        if ((l = sweep_getline(&v->r, &line)) < 0)
            return verify_read_error(v);
        if (l == 0 || strncmp(line, SWEEP_END_PREFIX, strlen(SWEEP_END_PREFIX)) == 0) {
            printf("%s: does not verify: it ends before its row %ld\n", v->path, idx);
            return EXIT_NOT_OK;
        }
        if (sweep_row_check(line, (size_t)l, idx, v->h.fields, v->why, sizeof v->why) != 0) {
            if (t->bad_rows++ < 20)
                printf("%s\n", v->why);
        }
        sweep_sum_row(&t->sum, line, (size_t)l);
        const long ci = idx / L;
        if (ci != next_chain)
            continue;
        if (buf_add(&v->chain, line, (size_t)l) != 0)
            return verify_nomem();
        if ((idx + 1) % L != 0 && idx != last)
            continue;
        /* the chain is read whole: compute it */
        if (verify_chain(v, ci, t) != 0)
            return EXIT_RUNTIME;
        /* the next sample in a later chain */
        while (k < N && sample_row(k, N, first, R) / L <= ci)
            ++k;
        next_chain = k < N ? sample_row(k, N, first, R) / L : -1;
    }
    return -1;
}

/* Checks the end line and what follows it, then prints the verdict: the exit code. */
static int verify_end(verifier *v, const verify_tally *t)
{
    const char *line;
    ssize_t l;
    if ((l = sweep_getline(&v->r, &line)) < 0)
        return verify_read_error(v);
    long ea, eb;
    unsigned long long he;
    const char *end_problem = NULL;
    if (l == 0 || sweep_end_parse(line, (size_t)l, &ea, &eb, &he) != 0)
        end_problem = "it has no end line after its last row (an unfinished or cut file)";
    else if (ea != t->first || eb != t->last || he != t->sum.file)
        end_problem = "its rows do not match the checksum of its end line (changed after they "
                      "were written)";
    else if ((l = sweep_getline(&v->r, &line)) != 0)
        end_problem = l < 0 ? NULL : "it goes on after its end line";
    if (l < 0)
        return verify_read_error(v);
    const int ok = !end_problem && t->bad_rows == 0 && t->differ == 0;
    printf("%s: %s: %ld rows (%ld..%ld)%s%s; %ld rows recomputed in %ld chains, %ld differ\n",
           v->path, ok ? "verified" : "does not verify", t->R, t->first, t->last,
           end_problem ? ", " : ", checksum ok", end_problem ? end_problem : "", t->recomputed,
           t->chains, t->differ);
    if (t->bad_rows)
        printf("%s: %ld rows are not well formed\n", v->path, t->bad_rows);
    return ok ? 0 : EXIT_NOT_OK;
}

/* Verifies an open file: header, rows, the sampled chains and the end line. The exit code. */
static int verify_file(verifier *v, const struct stat *st, long sample)
{
    if (!v->s || !v->ws)
        return verify_nomem();
    int rc = verify_header(v, st);
    if (rc >= 0)
        return rc;
    verify_tally t;
    memset(&t, 0, sizeof t);
    t.first = v->h.first_row;
    t.last = v->h.last_row;
    t.R = t.last - t.first + 1;
    sweep_sum_init(&t.sum, v->h.study_id, t.first, v->s->chain_length);
    rc = verify_rows(v, sample, &t);
    if (rc >= 0)
        return rc;
    return verify_end(v, &t);
}

int cmd_verify(int argc, char **argv)
{
    long sample = 20;
    cli_params cp;
    cli_params_init(&cp);
    int json = 0;
    const int pr = cli_parse(&verify_cmd, argc, argv, &cp, &json, verify_flag, &sample);
    if (pr != CLI_PARSE_OK)
        return pr == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    if (optind != argc - 1) {
        cli_error("verify: usage: vibroforce verify FILE.csv [--sample N]");
        return EXIT_BAD_INPUT;
    }
    verifier v;
    struct stat st;
    const int orc = verify_open(&v, argv[optind], &st);
    if (orc != 0)
        return orc;
    const int rc = verify_file(&v, &st, sample);
    verify_close(&v);
    return rc;
}
