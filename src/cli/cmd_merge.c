/* cmd_merge.c - `vibroforce merge OUT PART...`: joins the shard files of
 * one study into the file a single run writes, byte for byte. The parts
 * must share the header (shard line aside: same study, grid, model, solver
 * and version) and together hold every row exactly once; otherwise the
 * error names the gap or the overlap, and OUT is not touched (it is written
 * under a temporary name, out_file.h). Streams the rows: memory does not
 * grow with the study. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "out_file.h"
#include "sweep_run.h"

static const char help[] =
    "Usage: vibroforce merge OUT.csv PART.csv...\n"
    "Join the parts of a sharded study (vibroforce sweep --shard I/N) into OUT,\n"
    "the same bytes a single run writes. Refuses parts of different studies,\n"
    "gaps and overlaps.\n";

typedef struct {
    const char *path;
    FILE *f;
    char *header;   /* without the shard line */
    long first;     /* index of its first row, -1 if none */
    char *line;     /* the first row, already read */
    size_t cap;
} part;

/* Reads the header lines (comments and the column line) of a part. */
static int read_header(part *p, char *err, size_t n)
{
    size_t cap = 0, len = 0;
    char *h = NULL;
    for (;;) {
        const ssize_t r = getline(&p->line, &p->cap, p->f);
        if (r <= 0) {
            snprintf(err, n, "'%s' ends before its column line: not a sweep file", p->path);
            free(h);
            return -1;
        }
        const int comment = p->line[0] == '#';
        if (!(comment && strncmp(p->line, SWEEP_SHARD_PREFIX, strlen(SWEEP_SHARD_PREFIX)) == 0)) {
            if (len + (size_t)r + 1 > cap) {
                cap = 2 * (len + (size_t)r + 1);
                char *nh = realloc(h, cap);
                if (!nh) {
                    free(h);
                    return -1;
                }
                h = nh;
            }
            memcpy(h + len, p->line, (size_t)r + 1);
            len += (size_t)r;
        }
        if (!comment)
            break;
    }
    if (len == 0 || strncmp(h, "# vibroforce ", 13) != 0) {
        snprintf(err, n, "'%s' is not a vibroforce sweep file", p->path);
        free(h);
        return -1;
    }
    p->header = h;
    const ssize_t r = getline(&p->line, &p->cap, p->f);
    p->first = (r > 0) ? strtol(p->line, NULL, 10) : -1;
    if (r <= 0)
        p->line[0] = '\0';
    return 0;
}

/* total rows, from "# grid: ...; N points in ..." */
static long header_points(const char *h)
{
    const char *g = strstr(h, "\n# grid: ");
    const char *pts = g ? strstr(g, "; ") : NULL;
    return pts ? strtol(pts + 2, NULL, 10) : -1;
}

static int by_first(const void *a, const void *b)
{
    const part *x = a, *y = b;
    return (x->first > y->first) - (x->first < y->first);
}

int cmd_merge(int argc, char **argv)
{
    if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        fputs(help, stdout);
        return 0;
    }
    if (argc < 3) {
        cli_error("merge: usage: vibroforce merge OUT.csv PART.csv...");
        return EXIT_BAD_INPUT;
    }
    const char *out = argv[1];
    const int np = argc - 2;
    part *P = calloc((size_t)np, sizeof *P);
    int rc = EXIT_BAD_INPUT;
    char err[PATH_MAX + 200];
    cli_out af;
    memset(&af, 0, sizeof af);
    if (!P) {
        cli_error("merge: out of memory");
        return EXIT_RUNTIME;
    }
    for (int i = 0; i < np; ++i) {
        P[i].path = argv[i + 2];
        P[i].f = fopen(P[i].path, "r");
        if (!P[i].f) {
            cli_error_io("merge: cannot open '%s': %s", P[i].path, strerror(errno));
            goto done;
        }
        struct stat st;
        if (fstat(fileno(P[i].f), &st) == 0)
            cli_input_note(&st, P[i].path);
        if (read_header(&P[i], err, sizeof err) != 0) {
            cli_error("merge: %s", err);
            goto done;
        }
        if (i > 0 && strcmp(P[i].header, P[0].header) != 0) {
            const char *a = strstr(P[0].header, "# study_id: ");
            const char *b = strstr(P[i].header, "# study_id: ");
            cli_error("merge: '%s' and '%s' come from different studies (%.28s vs %.28s)",
                      P[0].path, P[i].path, a ? a + 2 : "no id", b ? b + 2 : "no id");
            goto done;
        }
    }
    const long total = header_points(P[0].header);
    if (total < 0) {
        cli_error("merge: '%s' has no point count in its header", P[0].path);
        goto done;
    }
    qsort(P, (size_t)np, sizeof *P, by_first);
    if ((rc = cli_out_open(&af, out, err, sizeof err)) != 0) {
        if (rc == EXIT_RUNTIME)
            cli_error_io("merge: %s", err);
        else
            cli_error("merge: %s", err);
        goto done;
    }
    rc = EXIT_BAD_INPUT;
    fputs(P[0].header, af.f);
    long expect = 0;
    const char *prev_path = NULL;
    for (int i = 0; i < np; ++i) {
        if (P[i].first < 0)
            continue; /* a part without rows */
        ssize_t r = (ssize_t)strlen(P[i].line);
        while (r > 0) {
            if (P[i].line[r - 1] != '\n') {
                cli_error("merge: '%s' ends with an incomplete row (an interrupted shard? "
                          "finish it with vibroforce sweep --resume)",
                          P[i].path);
                goto done;
            }
            const long idx = strtol(P[i].line, NULL, 10);
            if (idx > expect) {
                cli_error("merge: rows %ld..%ld are missing (%s%s%s'%s')", expect, idx - 1,
                          prev_path ? "between '" : "before ", prev_path ? prev_path : "",
                          prev_path ? "' and " : "", P[i].path);
                goto done;
            }
            if (idx < expect) {
                cli_error("merge: row %ld is in more than one part (again in '%s')", idx,
                          P[i].path);
                goto done;
            }
            fwrite(P[i].line, 1, (size_t)r, af.f);
            ++expect;
            r = getline(&P[i].line, &P[i].cap, P[i].f);
        }
        prev_path = P[i].path;
    }
    if (expect != total) {
        cli_error("merge: rows %ld..%ld are missing (after '%s')", expect, total - 1,
                  prev_path ? prev_path : "the last part");
        goto done;
    }
    if (cli_out_commit(&af, err, sizeof err) != 0) {
        cli_error_io("merge: %s", err);
        rc = EXIT_RUNTIME;
        goto done;
    }
    rc = 0;
done:
    cli_out_abort(&af);
    for (int i = 0; i < np; ++i) {
        if (P[i].f)
            fclose(P[i].f);
        free(P[i].header);
        free(P[i].line);
    }
    free(P);
    return rc;
}
