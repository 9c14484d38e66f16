/* sweep_file.h - the CSV files a sweep writes, read back and checked: by
 * --resume (the partial file), merge (the parts) and verify. One reader
 * for all three, so that they accept exactly the same files.
 *
 * A finished file is the header of vf_study_header (study.h; a shard's
 * has a "# shard: " line before its column line), one row per point in
 * index order, and an end line
 *     # end: rows FIRST..LAST, checksum H
 * A chain's checksum is the 64-bit FNV-1a of its rows' bytes seeded by the
 * study id and the chain's number, and H is the FNV-1a of the checksums of
 * the file's chains in order (8 bytes each, least significant first),
 * seeded by the study id: a changed, added or lost byte anywhere in the
 * rows is seen, and each byte is hashed once (by the worker that computed
 * it). While a sweep runs, "OUT.partial" holds the header and the finished
 * chains, and "OUT.partial.sums" one record "%016llx\n" per chain, its
 * checksum. --resume keeps the chains whose records match and recomputes
 * the rest. */
#ifndef VIBROFORCE_SWEEP_FILE_H
#define VIBROFORCE_SWEEP_FILE_H

#include <stddef.h>
#include <sys/types.h>

#include "../study_def.h" /* the command reads a study's fields */
#include "cli.h"

#define SWEEP_SHARD_PREFIX "# shard: "
#define SWEEP_END_PREFIX "# end: "
#define SWEEP_SUM_RECORD 17 /* "%016llx\n" */
#define SWEEP_LINE_MAX (64L << 20) /* the longest line read (a header) */

unsigned long long sweep_file_seed(unsigned long long study_id);
unsigned long long sweep_chain_seed(unsigned long long study_id, long chain);
unsigned long long sweep_hash(unsigned long long h, const void *p, size_t n);
/* The file checksum h with one more chain's checksum. */
unsigned long long sweep_file_add(unsigned long long h, unsigned long long chain_sum);

/* The checksums of rows read in order, from a chain's first row on. */
typedef struct sweep_sum {
    unsigned long long id, file, chain, last; /* last: of the last chain done */
    long chain_length, row;                   /* row: the next row's index */
} sweep_sum;
void sweep_sum_init(sweep_sum *k, unsigned long long study_id, long first_row, long chain_length);
/* Adds the next row; 1 when it ends a chain (its checksum is then in
 * k->last and in k->file), else 0. */
int sweep_sum_row(sweep_sum *k, const char *row, size_t len);

/* The end line into buf (n >= 96); returns its length. */
size_t sweep_end_line(char *buf, size_t n, long first, long last, unsigned long long h);
/* 0 if line (len bytes) is exactly an end line, with its fields. */
int sweep_end_parse(const char *line, size_t len, long *first, long *last,
                    unsigned long long *h);

/* The header of shard i of n (1/1: the whole study), malloc'ed, with its
 * length in *len; NULL if out of memory. */
char *sweep_header_make(const vf_study *s, long shard_i, long shard_n, size_t *len);

/* Lines from a file descriptor or from memory. */
typedef struct sweep_reader {
    int fd;              /* -1: from memory */
    const char *mem;
    size_t mem_len, mem_pos;
    char *buf;
    size_t cap, start, end;
    char *line;
    size_t line_cap;
    int eof, err;        /* err: errno of a failed read, EFBIG for a line too long */
    long long offset;    /* bytes of the lines returned so far */
    long lineno;         /* lines returned so far */
} sweep_reader;
void sweep_reader_fd(sweep_reader *r, int fd);
void sweep_reader_mem(sweep_reader *r, const char *data, size_t len);
void sweep_reader_free(sweep_reader *r);
/* The next line with its '\n' when it has one (the last line may not);
 * returns its length, 0 at the end, -1 on an error (r->err). The line
 * may hold NUL bytes: trust the length. */
ssize_t sweep_getline(sweep_reader *r, const char **line);
/* Reads up to n bytes (for the sums records); returns the count, -1 on
 * an error. */
ssize_t sweep_read(sweep_reader *r, char *out, size_t n);

/* The header of a sweep file, read and checked. */
typedef struct sweep_header {
    char *text;          /* its lines without the shard line (NUL-terminated) */
    size_t len;
    char *shard_line;    /* NULL if none */
    unsigned long long study_id;
    long points, chains, chain_length; /* from the grid line */
    long first_row, last_row;          /* the rows this file must hold */
    long shard_i, shard_n;             /* of the shard line; 1, 1 if none */
    int fields;          /* of the column line */
} sweep_header;
/* 0, or -1 with why (which names `name` and the line). */
int sweep_header_read(sweep_reader *r, const char *name, sweep_header *h, char *why, size_t n);
void sweep_header_free(sweep_header *h);

/* 0 if line (len bytes) is row `index` with `fields` fields ending in
 * '\n', without control characters; otherwise -1 and why. */
int sweep_row_check(const char *line, size_t len, long index, int fields, char *why,
                    size_t n);

/* What a partial file holds, for --resume. */
enum { SWEEP_SCAN_FRESH = 0, SWEEP_SCAN_OTHER, SWEEP_SCAN_ROWS };
typedef struct sweep_scan {
    int state;             /* FRESH: empty or a part of the header only, OTHER:
                              not this study's partial file, ROWS: the header
                              and (maybe) rows */
    long chains;           /* chains kept: complete and matching their records */
    long long keep;        /* bytes to keep: the header and those chains
                              (never the end line) */
    unsigned long long h;  /* file checksum of the kept rows */
    int complete;          /* every chain and a correct end line */
    int past_header;       /* bytes follow the header */
    char damage[600];      /* why more than a torn tail is dropped, "" if not */
} sweep_scan;
/* Scans a partial file against `header` (hl bytes) and its records (sums
 * NULL when there is no records file) for chains c0..c1-1 of
 * chain_length rows. 0, or -1 on a read error (errno in err). */
int sweep_scan_partial(sweep_reader *rows, sweep_reader *sums, const char *header, size_t hl,
                       unsigned long long study_id, long c0, long c1, long chain_length,
                       sweep_scan *sc, int *err);

/* Rebuilds the study a header describes and checks that it is the one:
 * its header regenerated (shard line included) is the same bytes, study id
 * included. 0; -1 with why if the header cannot be read as one this
 * version writes; -2 with why if it can but is not its study's own. A
 * study of points gets its points malloc'ed: vf_study_free_points(s)
 * after, whatever the result. */
int sweep_header_study(const sweep_header *h, vf_study *s, char *why, size_t n);

/* The most specific setting wins, also between the model (cp: --params,
 * a study file's model sections, flags) and the settings of several
 * values (grid axes and point columns): a model value given more
 * specifically than such a setting that names one of its fields, from the
 * same layer or a later one (cli.h: flags over files), becomes a
 * single-valued axis of its own name, which vf_study_check keeps and
 * applies after that setting at every point. layer[a] is the layer of
 * axis or point column a (CLI_LAYER_*); from[a] gets the field whose
 * setting made axis a, -1 for the others. Returns how many it made. */
int sweep_study_keep_specific(vf_study *s, const cli_params *cp, const int layer[VF_AX_COUNT],
                              int from[VF_AX_COUNT]);

#endif
