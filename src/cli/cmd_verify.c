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
    const char *path = argv[optind];
    const int fd = open(path, O_RDONLY | O_NOCTTY | O_CLOEXEC);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0) {
        cli_error_io("verify: cannot open '%s': %s", path, strerror(errno));
        if (fd >= 0)
            close(fd);
        return EXIT_RUNTIME;
    }
    sweep_reader r;
    sweep_reader_fd(&r, fd);
    sweep_header h;
    vf_study *s = calloc(1, sizeof *s);
    vf_steady_workspace *ws = vf_steady_workspace_new();
    buf chain = {NULL, 0, 0};
    vf_text tool = {NULL, 0, 0};
    char why[1200];
    int rc = EXIT_BAD_INPUT, have_header = 0;
    if (!s || !ws) {
        cli_error_io("verify: out of memory");
        rc = EXIT_RUNTIME;
        goto done;
    }
    if (S_ISDIR(st.st_mode)) {
        cli_error("verify: '%s' is a folder, not a sweep file", path);
        goto done;
    }
    if (sweep_header_read(&r, path, &h, why, sizeof why) != 0) {
        const int io = r.err && r.err != EFBIG;
        if (io)
            cli_error_io("verify: %s", why);
        else
            cli_error("verify: %s", why);
        rc = io ? EXIT_RUNTIME : EXIT_BAD_INPUT;
        goto done;
    }
    have_header = 1;
    const int hs = sweep_header_study(&h, s, why, sizeof why);
    if (hs != 0) {
        printf("%s: does not verify: %s\n", path, why);
        if (hs == -1)
            cli_error("verify: '%s': %s", path, why);
        rc = hs == -1 ? EXIT_BAD_INPUT : EXIT_NOT_OK;
        goto done;
    }
    const long L = s->chain_length, first = h.first_row, last = h.last_row;
    const long R = last - first + 1;
    const long N = (sample < 0 || sample > R) ? R : sample;
    /* the chain of each sampled row is recomputed */
    long k = 0, next_chain = N > 0 ? first / L : -1;
    sweep_sum sum;
    sweep_sum_init(&sum, h.study_id, first, L);
    long bad_rows = 0, differ = 0, recomputed = 0, chains = 0;
    const char *line;
    ssize_t l;
    for (long idx = first; idx <= last; ++idx) {
        if ((l = sweep_getline(&r, &line)) < 0)
            goto read_error;
        if (l == 0 || strncmp(line, SWEEP_END_PREFIX, strlen(SWEEP_END_PREFIX)) == 0) {
            printf("%s: does not verify: it ends before its row %ld\n", path, idx);
            rc = EXIT_NOT_OK;
            goto done;
        }
        if (sweep_row_check(line, (size_t)l, idx, h.fields, why, sizeof why) != 0) {
            if (bad_rows++ < 20)
                printf("%s\n", why);
        }
        sweep_sum_row(&sum, line, (size_t)l);
        const long ci = idx / L;
        if (ci != next_chain)
            continue;
        if (buf_add(&chain, line, (size_t)l) != 0)
            goto nomem;
        if ((idx + 1) % L != 0 && idx != last)
            continue;
        /* the chain is read whole: compute it */
        tool.len = 0;
        if (vf_study_run_chain(s, ci, ws, &tool) != VF_OK)
            goto nomem;
        differ += compare_chain(ci * L, &chain, &tool);
        recomputed += L;
        ++chains;
        chain.len = 0;
        /* the next sample in a later chain */
        while (k < N && sample_row(k, N, first, R) / L <= ci)
            ++k;
        next_chain = k < N ? sample_row(k, N, first, R) / L : -1;
    }
    if ((l = sweep_getline(&r, &line)) < 0)
        goto read_error;
    long ea, eb;
    unsigned long long he;
    const char *end_problem = NULL;
    if (l == 0 || sweep_end_parse(line, (size_t)l, &ea, &eb, &he) != 0)
        end_problem = "it has no end line after its last row (an unfinished or cut file)";
    else if (ea != first || eb != last || he != sum.file)
        end_problem = "its rows do not match the checksum of its end line (changed after they "
                      "were written)";
    else if ((l = sweep_getline(&r, &line)) != 0)
        end_problem = l < 0 ? NULL : "it goes on after its end line";
    if (l < 0)
        goto read_error;
    const int ok = !end_problem && bad_rows == 0 && differ == 0;
    printf("%s: %s: %ld rows (%ld..%ld)%s%s; %ld rows recomputed in %ld chains, %ld differ\n", path,
           ok ? "verified" : "does not verify", R, first, last, end_problem ? ", " : ", checksum ok",
           end_problem ? end_problem : "", recomputed, chains, differ);
    if (bad_rows)
        printf("%s: %ld rows are not well formed\n", path, bad_rows);
    rc = ok ? 0 : EXIT_NOT_OK;
    goto done;
read_error:
    cli_error_io("verify: cannot read '%s': %s", path, strerror(r.err));
    rc = EXIT_RUNTIME;
    goto done;
nomem:
    cli_error_io("verify: out of memory");
    rc = EXIT_RUNTIME;
done:
    free(chain.data);
    vf_text_free(&tool);
    vf_steady_workspace_free(ws);
    if (have_header)
        sweep_header_free(&h);
    sweep_reader_free(&r);
    vf_study_free(s);
    close(fd);
    return rc;
}
