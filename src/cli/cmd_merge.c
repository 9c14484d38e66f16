/* cmd_merge.c - `vibroforce merge OUT PART...`: joins the shard files of
 * one study into the file a single run writes, byte for byte. Each part is
 * read with the reader that --resume and verify use (sweep_file.h): its
 * header must be the others' (shard line aside: same study, grid, model,
 * solver and version), its rows in order and well formed, and the checksum
 * of its end line must match them, so a part that was changed, cut short
 * or is still being written is refused. Together the parts must hold every
 * row exactly once; otherwise the error names the gap or the overlap. OUT
 * is written under a temporary name (out_file.h) and is not touched by a
 * failure. Streams the rows: memory does not grow with the study. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "out_file.h"
#include "sweep_file.h"

static const cli_command merge_cmd = {
    .name = "merge",
    .usage = "Usage: vibroforce merge OUT.csv PART.csv...\n"
             "Join the parts of a sharded study (vibroforce sweep --shard I/N) into OUT,\n"
             "the same bytes a single run writes. Refuses parts of different studies,\n"
             "gaps, overlaps, and parts whose rows do not match their checksum. OUT may\n"
             "be - (stdout); it must not be one of the parts.\n",
    .positionals = 1,
};

typedef struct {
    const char *path;
    int fd;
    sweep_reader r;
    sweep_header h;
} part;

static int by_first(const void *a, const void *b)
{
    const part *x = a, *y = b;
    return (x->h.first_row > y->h.first_row) - (x->h.first_row < y->h.first_row);
}

/* the "# study_id: ..." line of a header, for messages */
static const char *id_of(const sweep_header *h)
{
    const char *a = strstr(h->text, "# study_id: ");
    return a ? a + 2 : "no id";
}

/* Opens part p and reads its header; 0 or the exit code after the
 * message. */
static int open_part(part *p)
{
    char why[1200];
    p->fd = open(p->path, O_RDONLY | O_NOCTTY | O_CLOEXEC);
    struct stat st;
    if (p->fd < 0 || fstat(p->fd, &st) != 0) {
        cli_error_io("merge: cannot open '%s': %s", p->path, strerror(errno));
        return EXIT_RUNTIME;
    }
    if (S_ISDIR(st.st_mode)) {
        cli_error("merge: '%s' is a folder, not a sweep file", p->path);
        return EXIT_BAD_INPUT;
    }
    cli_input_note(&st, p->path);
    sweep_reader_fd(&p->r, p->fd);
    if (sweep_header_read(&p->r, p->path, &p->h, why, sizeof why) != 0) {
        if (p->r.err && p->r.err != EFBIG)
            cli_error_io("merge: %s", why);
        else
            cli_error("merge: %s", why);
        return p->r.err && p->r.err != EFBIG ? EXIT_RUNTIME : EXIT_BAD_INPUT;
    }
    return 0;
}

/* Copies the rows of p (its header's range) to f and checks its end
 * line; *h is the output's checksum so far. 0 or the exit code. */
static int copy_rows(part *p, FILE *f, unsigned long long *h)
{
    const sweep_header *H = &p->h;
    sweep_sum k;
    sweep_sum_init(&k, H->study_id, H->first_row, H->chain_length);
    const char *line;
    ssize_t l;
    char why[300];
    for (long idx = H->first_row; idx <= H->last_row; ++idx) {
        if ((l = sweep_getline(&p->r, &line)) < 0)
            goto read_error;
        if (l == 0 || strncmp(line, SWEEP_END_PREFIX, strlen(SWEEP_END_PREFIX)) == 0) {
            cli_error("merge: '%s' ends before its row %ld: an unfinished shard (finish it with "
                      "vibroforce sweep --resume)",
                      p->path, idx);
            return EXIT_BAD_INPUT;
        }
        if (sweep_row_check(line, (size_t)l, idx, H->fields, why, sizeof why) != 0) {
            cli_error("merge: '%s': %s", p->path, why);
            return EXIT_BAD_INPUT;
        }
        if (sweep_sum_row(&k, line, (size_t)l))
            *h = sweep_file_add(*h, k.last);
        if (fwrite(line, 1, (size_t)l, f) != (size_t)l)
            return -1;
    }
    if ((l = sweep_getline(&p->r, &line)) < 0)
        goto read_error;
    long a, b;
    unsigned long long he;
    if (l == 0 || sweep_end_parse(line, (size_t)l, &a, &b, &he) != 0) {
        cli_error("merge: '%s' has %s after its row %ld: not a finished sweep file", p->path,
                  l == 0 ? "no end line" : "something else than its end line", H->last_row);
        return EXIT_BAD_INPUT;
    }
    if (a != H->first_row || b != H->last_row || he != k.file) {
        cli_error("merge: '%s': its rows do not match its end line (rows %ld..%ld, checksum "
                  "%016llx): the file was changed after it was written",
                  p->path, a, b, he);
        return EXIT_BAD_INPUT;
    }
    if ((l = sweep_getline(&p->r, &line)) < 0)
        goto read_error;
    if (l > 0) {
        cli_error("merge: '%s' goes on after its end line", p->path);
        return EXIT_BAD_INPUT;
    }
    return 0;
read_error:
    cli_error_io("merge: cannot read '%s': %s", p->path, strerror(p->r.err));
    return EXIT_RUNTIME;
}

int cmd_merge(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    int json = 0;
    const int pr = cli_parse(&merge_cmd, argc, argv, &cp, &json, NULL, NULL);
    if (pr != CLI_PARSE_OK)
        return pr == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    argv += optind - 1;
    argc -= optind - 1;
    if (argc < 3) {
        cli_error("merge: usage: vibroforce merge OUT.csv PART.csv...");
        return EXIT_BAD_INPUT;
    }
    const char *out = argv[1];
    const int np = argc - 2;
    part *P = calloc((size_t)np, sizeof *P);
    int rc = EXIT_BAD_INPUT;
    char err[PATH_MAX + 200];
    cli_out o;
    memset(&o, 0, sizeof o);
    if (!P) {
        cli_error_io("merge: out of memory");
        return EXIT_RUNTIME;
    }
    for (int i = 0; i < np; ++i)
        P[i].fd = -1;
    for (int i = 0; i < np; ++i) {
        P[i].path = argv[i + 2];
        if ((rc = open_part(&P[i])) != 0)
            goto done;
        rc = EXIT_BAD_INPUT;
        if (i > 0 && (P[i].h.len != P[0].h.len || memcmp(P[i].h.text, P[0].h.text, P[0].h.len))) {
            const char *a = id_of(&P[0].h), *b = id_of(&P[i].h);
            cli_error("merge: '%s' and '%s' come from different studies (%.*s vs %.*s)",
                      P[0].path, P[i].path, (int)strcspn(a, "\n"), a, (int)strcspn(b, "\n"), b);
            goto done;
        }
    }
    const long total = P[0].h.points;
    qsort(P, (size_t)np, sizeof *P, by_first);
    /* the output is checked (not an input, a place that can be written)
     * before any row is copied */
    if ((rc = cli_out_open(&o, out, err, sizeof err)) != 0) {
        if (rc == EXIT_RUNTIME)
            cli_error_io("merge: %s", err);
        else
            cli_error("merge: %s", err);
        goto done;
    }
    rc = EXIT_BAD_INPUT;
    unsigned long long h = sweep_file_seed(P[0].h.study_id);
    if (fwrite(P[0].h.text, 1, P[0].h.len, o.f) != P[0].h.len)
        goto write_error;
    long expect = 0;
    const char *prev_path = NULL;
    for (int i = 0; i < np; ++i) {
        const long first = P[i].h.first_row;
        if (first > expect) {
            cli_error("merge: rows %ld..%ld are missing (%s%s%s'%s')", expect, first - 1,
                      prev_path ? "between '" : "before ", prev_path ? prev_path : "",
                      prev_path ? "' and " : "", P[i].path);
            goto done;
        }
        if (first < expect) {
            cli_error("merge: row %ld is in more than one part (again in '%s')", first,
                      P[i].path);
            goto done;
        }
        const int c = copy_rows(&P[i], o.f, &h);
        if (c < 0)
            goto write_error;
        if ((rc = c) != 0)
            goto done;
        rc = EXIT_BAD_INPUT;
        expect = P[i].h.last_row + 1;
        prev_path = P[i].path;
    }
    if (expect != total) {
        cli_error("merge: rows %ld..%ld are missing (after '%s')", expect, total - 1,
                  prev_path ? prev_path : "the last part");
        goto done;
    }
    char end[128];
    const size_t el = sweep_end_line(end, sizeof end, 0, total - 1, h);
    if (fwrite(end, 1, el, o.f) != el)
        goto write_error;
    if ((rc = cli_out_commit(&o, err, sizeof err)) != 0) {
        cli_error_io("merge: %s", err);
        goto done;
    }
    rc = 0;
    goto done;
write_error:
    cli_error_io("merge: writing '%s' failed: %s", out, strerror(errno));
    rc = EXIT_RUNTIME;
done:
    cli_out_abort(&o);
    for (int i = 0; i < np; ++i) {
        if (P[i].fd >= 0)
            close(P[i].fd);
        sweep_reader_free(&P[i].r);
        sweep_header_free(&P[i].h);
    }
    free(P);
    return rc;
}
