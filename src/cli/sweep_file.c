/* sweep_file.c - reading and checking sweep CSV files (sweep_file.h): the
 * checksums, a line reader that never trusts a length or a byte, the
 * header and row checks shared by --resume, merge and verify, the scan of
 * a partial file, and the study rebuilt from a header for verify. */
#include "../decimal.h"
#include "sweep_file.h"

#include <errno.h>
#include <limits.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "vibroforce/design.h"

#define FNV_OFFSET 1469598103934665603ull
#define FNV_PRIME 1099511628211ull

unsigned long long sweep_hash(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t i = 0; i < n; ++i) {
        h ^= c[i];
        h *= FNV_PRIME;
    }
    return h;
}

/* a number's 8 bytes, least significant first, so that the seed does not
 * depend on the machine */
static unsigned long long hash_u64(unsigned long long h, unsigned long long v)
{
    unsigned char b[8];
    for (int i = 0; i < 8; ++i)
        b[i] = (unsigned char)(v >> (8 * i));
    return sweep_hash(h, b, sizeof b);
}

unsigned long long sweep_file_seed(unsigned long long study_id)
{
    return hash_u64(FNV_OFFSET, study_id);
}

unsigned long long sweep_chain_seed(unsigned long long study_id, long chain)
{
    return hash_u64(hash_u64(FNV_OFFSET, study_id), (unsigned long long)chain);
}

unsigned long long sweep_file_add(unsigned long long h, unsigned long long chain_sum)
{
    return hash_u64(h, chain_sum);
}

void sweep_sum_init(sweep_sum *k, unsigned long long study_id, long first_row, long chain_length)
{
    k->id = study_id;
    k->file = sweep_file_seed(study_id);
    k->chain_length = chain_length;
    k->row = first_row;
    k->chain = sweep_chain_seed(study_id, first_row / chain_length);
    k->last = 0;
}

int sweep_sum_row(sweep_sum *k, const char *row, size_t len)
{
    k->chain = sweep_hash(k->chain, row, len);
    if (++k->row % k->chain_length != 0)
        return 0;
    k->last = k->chain;
    k->file = sweep_file_add(k->file, k->chain);
    k->chain = sweep_chain_seed(k->id, k->row / k->chain_length);
    return 1;
}

size_t sweep_end_line(char *buf, size_t n, long first, long last, unsigned long long h)
{
    const int w = snprintf(buf, n, SWEEP_END_PREFIX "rows %ld..%ld, checksum %016llx\n", first,
                           last, h);
    return w > 0 ? (size_t)w : 0;
}

/* a decimal long at *p (no sign, no leading zero but "0"); advances p */
static int scan_long(const char **p, const char *z, long *v)
{
    const char *s = *p;
    if (s >= z || *s < '0' || *s > '9' || (*s == '0' && s + 1 < z && s[1] >= '0' && s[1] <= '9'))
        return -1;
    long x = 0;
    for (; s < z && *s >= '0' && *s <= '9'; ++s) {
        if (x > (LONG_MAX - (*s - '0')) / 10)
            return -1;
        x = 10 * x + (*s - '0');
    }
    *p = s;
    *v = x;
    return 0;
}

static int scan_lit(const char **p, const char *z, const char *lit)
{
    const size_t l = strlen(lit);
    if ((size_t)(z - *p) < l || memcmp(*p, lit, l) != 0)
        return -1;
    *p += l;
    return 0;
}

static int scan_hex16(const char **p, const char *z, unsigned long long *v)
{
    if (z - *p < 16)
        return -1;
    unsigned long long x = 0;
    for (int i = 0; i < 16; ++i) {
        const char c = (*p)[i];
        const int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : -1;
        if (d < 0)
            return -1;
        x = (x << 4) | (unsigned)d;
    }
    *p += 16;
    *v = x;
    return 0;
}

int sweep_end_parse(const char *line, size_t len, long *first, long *last,
                    unsigned long long *h)
{
    const char *p = line, *z = line + len;
    if (scan_lit(&p, z, SWEEP_END_PREFIX "rows ") || scan_long(&p, z, first) ||
        scan_lit(&p, z, "..") || scan_long(&p, z, last) || scan_lit(&p, z, ", checksum ") ||
        scan_hex16(&p, z, h) || scan_lit(&p, z, "\n") || p != z)
        return -1;
    return 0;
}

char *sweep_header_make(const vf_study *s, long shard_i, long shard_n, size_t *len)
{
    const size_t hl = vf_study_header(s, NULL, 0);
    char shard[256] = "";
    if (shard_n > 1) {
        const long C = s->chains, c0 = C * (shard_i - 1) / shard_n, c1 = C * shard_i / shard_n;
        snprintf(shard, sizeof shard, SWEEP_SHARD_PREFIX "%ld/%ld, chains %ld..%ld, rows %ld..%ld\n",
                 shard_i, shard_n, c0, c1 - 1, c0 * s->chain_length, c1 * s->chain_length - 1);
    }
    const size_t sl = strlen(shard);
    char *h = malloc(hl + sl + 1);
    if (!h)
        return NULL;
    vf_study_header(s, h, hl + 1);
    /* the shard line goes just before the column line */
    char *cols = h + hl - 1;
    while (cols > h && cols[-1] != '\n')
        --cols;
    memmove(cols + sl, cols, (size_t)(h + hl + 1 - cols));
    memcpy(cols, shard, sl);
    *len = hl + sl;
    return h;
}

void sweep_reader_fd(sweep_reader *r, int fd)
{
    memset(r, 0, sizeof *r);
    r->fd = fd;
}

void sweep_reader_mem(sweep_reader *r, const char *data, size_t len)
{
    memset(r, 0, sizeof *r);
    r->fd = -1;
    r->mem = data;
    r->mem_len = len;
}

void sweep_reader_free(sweep_reader *r)
{
    free(r->buf);
    free(r->line);
    r->buf = r->line = NULL;
}

/* refills the buffer; 0 at the end, -1 on an error */
static int fill(sweep_reader *r)
{
    if (r->eof)
        return 0;
    if (!r->buf) {
        r->cap = 1 << 16;
        if (!(r->buf = malloc(r->cap))) {
            r->err = ENOMEM;
            return -1;
        }
    }
    r->start = r->end = 0;
    if (r->fd < 0) {
        const size_t left = r->mem_len - r->mem_pos, c = left < r->cap ? left : r->cap;
        memcpy(r->buf, r->mem + r->mem_pos, c);
        r->mem_pos += c;
        r->end = c;
    } else {
        ssize_t g;
        do
            g = read(r->fd, r->buf, r->cap);
        while (g < 0 && errno == EINTR);
        if (g < 0) {
            r->err = errno;
            return -1;
        }
        r->end = (size_t)g;
    }
    if (r->end == 0)
        r->eof = 1;
    return r->end > 0;
}

/* 1 if the buffer has bytes to read (refilled if need be), 0 at the end,
 * -1 on an error */
static int more(sweep_reader *r)
{
    return r->start < r->end ? 1 : fill(r);
}

ssize_t sweep_getline(sweep_reader *r, const char **out)
{
    size_t len = 0;
    for (int f; (f = more(r)) != 0;) {
        if (f < 0)
            return -1;
        const char *a = r->buf + r->start;
        const char *nl = memchr(a, '\n', r->end - r->start);
        const size_t take = nl ? (size_t)(nl - a) + 1 : r->end - r->start;
        if (len + take > (size_t)SWEEP_LINE_MAX) {
            r->err = EFBIG;
            return -1;
        }
        if (len + take + 1 > r->line_cap) {
            size_t cap = r->line_cap ? r->line_cap : 256;
            while (cap < len + take + 1)
                cap *= 2;
            char *nlb = realloc(r->line, cap);
            if (!nlb) {
                r->err = ENOMEM;
                return -1;
            }
            r->line = nlb;
            r->line_cap = cap;
        }
        memcpy(r->line + len, a, take);
        len += take;
        r->start += take;
        if (nl)
            break;
    }
    if (len == 0)
        return 0;
    r->line[len] = '\0';
    r->offset += (long long)len;
    r->lineno++;
    *out = r->line;
    return (ssize_t)len;
}

ssize_t sweep_read(sweep_reader *r, char *out, size_t n)
{
    size_t got = 0;
    for (int f; got < n && (f = more(r)) != 0;) {
        if (f < 0)
            return -1;
        const size_t avail = r->end - r->start, c = avail < n - got ? avail : n - got;
        memcpy(out + got, r->buf + r->start, c);
        r->start += c;
        got += c;
    }
    r->offset += (long long)got;
    return (ssize_t)got;
}

/* the first control character of [p, p + n), or -1 */
static long control_at(const char *p, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        const unsigned char c = (unsigned char)p[i];
        if (c < 0x20 || c == 0x7f)
            return (long)i;
    }
    return -1;
}

void sweep_header_free(sweep_header *h)
{
    free(h->text);
    free(h->shard_line);
    memset(h, 0, sizeof *h);
}

#define MAX_HEADER_LINES 64

int sweep_header_read(sweep_reader *r, const char *name, sweep_header *h, char *why, size_t n)
{
    memset(h, 0, sizeof *h);
    size_t cap = 0;
    int have_id = 0, have_grid = 0;
    for (int i = 0;; ++i) {
        const char *line;
        const ssize_t l = sweep_getline(r, &line);
        if (l < 0) {
            snprintf(why, n, "cannot read '%s': %s", name, strerror(r->err));
            goto fail;
        }
        if (l == 0 || line[l - 1] != '\n') {
            snprintf(why, n, "'%s' ends %s: not a finished sweep file", name,
                     i ? "inside its header" : "before its first line");
            goto fail;
        }
        const long c = control_at(line, (size_t)l - 1);
        if (c >= 0) {
            snprintf(why, n, "'%s' line %d: control character 0x%02x in the header", name, i + 1,
                     (unsigned char)line[c]);
            goto fail;
        }
        if (i == 0 && (strncmp(line, "# vibroforce ", 13) != 0 || l < 20 ||
                       memcmp(line + l - 7, " sweep\n", 7) != 0)) {
            snprintf(why, n, "'%s' is not a vibroforce sweep file (its first line is not "
                             "'# vibroforce VERSION sweep')", name);
            goto fail;
        }
        if (i >= MAX_HEADER_LINES) {
            snprintf(why, n, "'%s' has more than %d header lines", name, MAX_HEADER_LINES);
            goto fail;
        }
        const char *z = line + l;
        if (strncmp(line, SWEEP_SHARD_PREFIX, strlen(SWEEP_SHARD_PREFIX)) == 0) {
            const char *p = line + strlen(SWEEP_SHARD_PREFIX);
            long si, sn, ca, cb;
            if (h->shard_line || scan_long(&p, z, &si) || scan_lit(&p, z, "/") ||
                scan_long(&p, z, &sn) || scan_lit(&p, z, ", chains ") || scan_long(&p, z, &ca) ||
                scan_lit(&p, z, "..") || scan_long(&p, z, &cb) || scan_lit(&p, z, ", rows ") ||
                scan_long(&p, z, &h->first_row) || scan_lit(&p, z, "..") ||
                scan_long(&p, z, &h->last_row) || scan_lit(&p, z, "\n") || p != z) {
                snprintf(why, n, "'%s' line %d: not a shard line", name, i + 1);
                goto fail;
            }
            if (!(h->shard_line = strdup(line)))
                goto nomem;
            h->shard_i = si;
            h->shard_n = sn;
            continue;
        }
        if (h->len + (size_t)l + 1 > cap) {
            cap = 2 * (h->len + (size_t)l + 1);
            char *nt = realloc(h->text, cap);
            if (!nt)
                goto nomem;
            h->text = nt;
        }
        memcpy(h->text + h->len, line, (size_t)l + 1);
        h->len += (size_t)l;
        if (line[0] != '#') {
            if (strncmp(line, "index,", 6) != 0) {
                snprintf(why, n, "'%s' line %d: expected a column line starting 'index,'", name,
                         i + 1);
                goto fail;
            }
            h->fields = 1;
            for (const char *p = line; p < z; ++p)
                h->fields += *p == ',';
            break;
        }
        const char *p = line;
        if (scan_lit(&p, z, "# study_id: ") == 0) {
            if (have_id || scan_hex16(&p, z, &h->study_id) || scan_lit(&p, z, "\n") || p != z) {
                snprintf(why, n, "'%s' line %d: not a study_id line", name, i + 1);
                goto fail;
            }
            have_id = 1;
        } else if (scan_lit(&p, z, "# grid: ") == 0) {
            const char *q = memchr(p, ';', (size_t)(z - p));
            if (have_grid || !q || scan_lit(&q, z, "; ") || scan_long(&q, z, &h->points) ||
                scan_lit(&q, z, " points in ") || scan_long(&q, z, &h->chains) ||
                scan_lit(&q, z, " chains of ") || scan_long(&q, z, &h->chain_length) ||
                h->chain_length < 1 || h->points < 1 || h->chains > h->points / h->chain_length ||
                h->chains * h->chain_length != h->points) {
                snprintf(why, n, "'%s' line %d: not a grid line", name, i + 1);
                goto fail;
            }
            have_grid = 1;
        }
    }
    if (!have_id || !have_grid) {
        snprintf(why, n, "'%s' has no %s line in its header", name, have_id ? "grid" : "study_id");
        goto fail;
    }
    if (!h->shard_line) {
        h->first_row = 0;
        h->last_row = h->points - 1;
        h->shard_i = h->shard_n = 1;
    } else if (!(h->first_row <= h->last_row && h->last_row < h->points &&
                 h->first_row % h->chain_length == 0 &&
                 (h->last_row + 1) % h->chain_length == 0)) {
        snprintf(why, n, "'%s': its shard line names rows outside the study's %ld", name,
                 h->points);
        goto fail;
    }
    return 0;
nomem:
    snprintf(why, n, "reading '%s': out of memory", name);
fail:
    sweep_header_free(h);
    return -1;
}

int sweep_row_check(const char *line, size_t len, long index, int fields, char *why, size_t n)
{
    if (len == 0 || line[len - 1] != '\n') {
        snprintf(why, n, "row %ld is incomplete (it has no end of line)", index);
        return -1;
    }
    char idx[32];
    const int il = snprintf(idx, sizeof idx, "%ld,", index);
    if (len < (size_t)il || memcmp(line, idx, (size_t)il) != 0) {
        long i = 0;
        while ((size_t)i < len - 1 && i < 24 && line[i] != ',' && line[i] >= 0x20)
            ++i;
        snprintf(why, n, "row %ld expected, found a line starting '%.*s'", index, (int)i, line);
        return -1;
    }
    const long c = control_at(line, len - 1);
    if (c >= 0) {
        snprintf(why, n, "row %ld: control character 0x%02x at column %ld", index,
                 (unsigned char)line[c], c + 1);
        return -1;
    }
    int commas = 0;
    for (size_t i = 0; i + 1 < len; ++i)
        commas += line[i] == ',';
    if (commas + 1 != fields) {
        snprintf(why, n, "row %ld has %d fields, the column line %d", index, commas + 1, fields);
        return -1;
    }
    return 0;
}

int sweep_scan_partial(sweep_reader *rows, sweep_reader *sums, const char *header, size_t hl,
                       unsigned long long study_id, long c0, long c1, long chain_length,
                       sweep_scan *sc, int *err)
{
    memset(sc, 0, sizeof *sc);
    const char *line;
    ssize_t l;
    /* the header, byte for byte; a part of it (a header torn by a full
     * disk or a kill) is a fresh start */
    size_t got = 0;
    while (got < hl) {
        if ((l = sweep_getline(rows, &line)) < 0)
            goto read_error;
        if (l == 0)
            return 0; /* FRESH */
        if ((size_t)l > hl - got || memcmp(header + got, line, (size_t)l) != 0) {
            sc->state = SWEEP_SCAN_OTHER;
            return 0;
        }
        got += (size_t)l;
    }
    sc->state = SWEEP_SCAN_ROWS;
    sc->keep = (long long)hl;
    sc->h = sweep_file_seed(study_id);
    int fields = 1;
    for (size_t i = hl - 1; i > 0 && header[i - 1] != '\n'; --i)
        fields += header[i - 1] == ',';
    sweep_sum k;
    sweep_sum_init(&k, study_id, c0 * chain_length, chain_length);
    long long off = sc->keep;
    char why[300];
    for (long c = c0; c < c1; ++c) {
        for (long j = 0; j < chain_length; ++j) {
            if ((l = sweep_getline(rows, &line)) < 0)
                goto read_error;
            if (l == 0)
                goto no_records; /* ends here: the rest is to compute */
            sc->past_header = 1;
            if (line[l - 1] != '\n')
                goto no_records; /* a torn last row, after a kill */
            if (sweep_row_check(line, (size_t)l, c * chain_length + j, fields, why, sizeof why)) {
                snprintf(sc->damage, sizeof sc->damage, "%s", why);
                goto no_records;
            }
            sweep_sum_row(&k, line, (size_t)l);
            off += l;
        }
        if (!sums)
            continue; /* no records: only a complete file can be kept */
        char rec[SWEEP_SUM_RECORD + 1], want[SWEEP_SUM_RECORD + 1];
        const ssize_t g = sweep_read(sums, rec, SWEEP_SUM_RECORD);
        if (g < 0) {
            *err = sums->err;
            return -1;
        }
        snprintf(want, sizeof want, "%016llx\n", k.last);
        if (g < SWEEP_SUM_RECORD) {
            /* killed between a chain's rows and its record: only the last
             * chain can be without one */
            if ((l = sweep_getline(rows, &line)) < 0)
                goto read_error;
            if (l > 0)
                snprintf(sc->damage, sizeof sc->damage,
                         "rows %ld and after have no checksum records", c * chain_length);
            return 0;
        }
        if (memcmp(rec, want, SWEEP_SUM_RECORD) != 0) {
            snprintf(sc->damage, sizeof sc->damage,
                     "rows %ld..%ld (chain %ld) do not match their checksum", c * chain_length,
                     (c + 1) * chain_length - 1, c);
            return 0;
        }
        sc->chains++;
        sc->keep = off;
        sc->h = k.file;
    }
    /* every chain is there: the end line, if written, is the last line */
    if ((l = sweep_getline(rows, &line)) < 0)
        goto read_error;
    long a, b;
    unsigned long long he;
    if (l > 0 && sweep_end_parse(line, (size_t)l, &a, &b, &he) == 0 && a == c0 * chain_length &&
        b == c1 * chain_length - 1 && he == k.file) {
        const char *rest;
        const ssize_t l2 = sweep_getline(rows, &rest);
        if (l2 < 0)
            goto read_error;
        if (l2 == 0) {
            sc->complete = 1;
            sc->chains = c1 - c0;
            sc->keep = off;
            sc->h = k.file;
            return 0;
        }
    }
    if (!sums)
        goto no_records;
    if (l > 0)
        snprintf(sc->damage, sizeof sc->damage, "it has more after its last row %ld",
                 c1 * chain_length - 1);
    return 0;
no_records:
    if (!sums && sc->past_header && !sc->damage[0])
        snprintf(sc->damage, sizeof sc->damage, "its checksum records are missing");
    return 0;
read_error:
    *err = rows->err;
    return -1;
}

/* ---- the study of a header, for verify ---- */

/* a whole token [a, z) as a double / a long */
static int tok_double(const char *a, const char *z, double *v)
{
    char buf[64];
    const size_t l = (size_t)(z - a);
    if (l == 0 || l >= sizeof buf)
        return -1;
    memcpy(buf, a, l);
    buf[l] = '\0';
    char *e;
    errno = 0;
    *v = vf_strtod_dec(buf, &e);
    return (*e != '\0' || errno == ERANGE) ? -1 : 0;
}

static int tok_long(const char *a, const char *z, long *v)
{
    const char *p = a;
    int neg = 0;
    if (p < z && *p == '-')
        neg = 1, ++p;
    if (scan_long(&p, z, v) || p != z)
        return -1;
    if (neg)
        *v = -*v;
    return 0;
}

/* the next " key=value" of a line: key [ka, kz), value [va, vz) */
static int next_pair(const char **p, const char *z, const char **ka, const char **kz,
                     const char **va, const char **vz)
{
    const char *s = *p;
    while (s < z && *s == ' ')
        ++s;
    const char *e = s;
    while (e < z && *e != ' ')
        ++e;
    const char *eq = memchr(s, '=', (size_t)(e - s));
    if (s == e || !eq)
        return -1;
    *ka = s, *kz = eq, *va = eq + 1, *vz = e;
    *p = e;
    return 0;
}

static int key_is(const char *ka, const char *kz, const char *k)
{
    return (size_t)(kz - ka) == strlen(k) && memcmp(ka, k, (size_t)(kz - ka)) == 0;
}

static int set_model(vf_params *p, const char *ka, const char *kz, const char *va, const char *vz)
{
    double v;
    for (int f = 0; f < VF_PARAM_COUNT; ++f)
        if (key_is(ka, kz, vf_param_column((vf_param_field)f))) {
            if (tok_double(va, vz, &v))
                return -1;
            vf_param_set(p, (vf_param_field)f, v);
            return 0;
        }
    return -1;
}

static int set_solver(vf_steady_options *o, const char *ka, const char *kz, const char *va,
                      const char *vz)
{
    long l;
    if (key_is(ka, kz, "residual_tol"))
        return tok_double(va, vz, &o->residual_tol);
    if (key_is(ka, kz, "min_phase_rad"))
        return tok_double(va, vz, &o->min_phase_rad);
    if (key_is(ka, kz, "max_iterations") && tok_long(va, vz, &l) == 0 && l >= 0 &&
        l <= 1000000) {
        o->max_iterations = (int)l;
        return 0;
    }
    if (key_is(ka, kz, "guesses") && tok_long(va, vz, &l) == 0 && l >= 0 && l <= 0xffff) {
        o->guesses = (unsigned)l;
        return 0;
    }
    /* eq 31's solver: the regenerated header says which this build has,
     * and a file written by the other does not match it */
    if (key_is(ka, kz, "eq31") && (key_is(va, vz, "ceres") || key_is(va, vz, "brent")))
        return 0;
    return -1;
}

/* a "# planar:" pair (study.c's describe) */
static int set_planar(vf_planar *pl, const char *ka, const char *kz, const char *va,
                      const char *vz)
{
    double *f = key_is(ka, kz, "l_m")             ? &pl->l_m
                : key_is(ka, kz, "h0_m")          ? &pl->h0_m
                : key_is(ka, kz, "motor_x_m")     ? &pl->motor_x_m
                : key_is(ka, kz, "motor_y_m")     ? &pl->motor_y_m
                : key_is(ka, kz, "inertia_kg_m2") ? &pl->inertia_kg_m2
                : key_is(ka, kz, "phase_rad")     ? &pl->phase_rad
                                                  : NULL;
    return f ? tok_double(va, vz, f) : -1;
}

static int set_design(vf_design_problem *d, const char *ka, const char *kz, const char *va,
                      const char *vz)
{
    static const struct {
        const char *key;
        size_t lo, hi; /* offsets of the double(s); hi == lo for one */
    } num[] = {
        {"force_tol_n", offsetof(vf_design_problem, force_tol_n), offsetof(vf_design_problem, force_tol_n)},
        {"max_ripple", offsetof(vf_design_problem, max_ripple), offsetof(vf_design_problem, max_ripple)},
        {"margin", offsetof(vf_design_problem, margin), offsetof(vf_design_problem, margin)},
        {"omega_range", offsetof(vf_design_problem, omega_lo), offsetof(vf_design_problem, omega_hi)},
        {"b_range", offsetof(vf_design_problem, b_lo), offsetof(vf_design_problem, b_hi)},
        {"thickness_range", offsetof(vf_design_problem, t_lo), offsetof(vf_design_problem, t_hi)},
        {"length_range", offsetof(vf_design_problem, len_lo), offsetof(vf_design_problem, len_hi)},
        {"width_range", offsetof(vf_design_problem, width_lo), offsetof(vf_design_problem, width_hi)},
        {"E_pa", offsetof(vf_design_problem, E_pa), offsetof(vf_design_problem, E_pa)},
        {"yield_pa", offsetof(vf_design_problem, yield_pa), offsetof(vf_design_problem, yield_pa)},
        {"safety", offsetof(vf_design_problem, safety), offsetof(vf_design_problem, safety)},
        {"max_deflection", offsetof(vf_design_problem, max_deflection), offsetof(vf_design_problem, max_deflection)},
    };
    char *base = (char *)d;
    for (size_t i = 0; i < sizeof num / sizeof num[0]; ++i) {
        if (!key_is(ka, kz, num[i].key))
            continue;
        if (num[i].lo == num[i].hi)
            return tok_double(va, vz, (double *)(void *)(base + num[i].lo));
        const char *colon = memchr(va, ':', (size_t)(vz - va));
        return (!colon || tok_double(va, colon, (double *)(void *)(base + num[i].lo)) ||
                tok_double(colon + 1, vz, (double *)(void *)(base + num[i].hi)))
                   ? -1
                   : 0;
    }
    long l;
    if (key_is(ka, kz, "minimize")) {
        char obj[32];
        const size_t ol = (size_t)(vz - va);
        if (ol >= sizeof obj)
            return -1;
        memcpy(obj, va, ol);
        obj[ol] = '\0';
        return vf_objective_parse(obj, &d->objective);
    }
    int *ip = key_is(ka, kz, "starts")    ? &d->starts
              : key_is(ka, kz, "global")  ? &d->global
              : key_is(ka, kz, "maxeval") ? &d->maxeval
                                          : NULL;
    if (!ip || tok_long(va, vz, &l) || l < -1000000000L || l > 1000000000L)
        return -1;
    *ip = (int)l;
    return 0;
}

/* the axes of a grid line's first part: "k = SPEC (N), omega = ...";
 * -2 with why on failure */
static int set_grid(vf_study *s, const char *p, const char *z, char *why, size_t n)
{
    while (p < z) {
        const char *end = p;
        while (end < z && !(end[0] == ',' && end + 1 < z && end[1] == ' '))
            ++end;
        const char *eq = NULL, *par = NULL;
        for (const char *q = p; q + 2 < end; ++q)
            if (!eq && memcmp(q, " = ", 3) == 0)
                eq = q;
        for (const char *q = end - 1; q > p; --q)
            if (q[0] == '(' && q[-1] == ' ') {
                par = q - 1;
                break;
            }
        long cnt;
        if (!eq || !par || par < eq + 3 || end[-1] != ')' || tok_long(par + 2, end - 1, &cnt)) {
            snprintf(why, n, "its grid line is not 'AXIS = VALUES (N), ...'");
            return -2;
        }
        int a = 0;
        while (a < VF_AX_COUNT && !key_is(p, eq, vf_study_axis_name(a)))
            ++a;
        const size_t sl = (size_t)(par - (eq + 3));
        char *spec = malloc(sl + 1);
        if (a == VF_AX_COUNT || s->axis_set[a] || !spec) {
            free(spec);
            snprintf(why, n, "its grid line has an unknown or repeated axis '%.*s'",
                     (int)(eq - p) < 40 ? (int)(eq - p) : 40, p);
            return -2;
        }
        memcpy(spec, eq + 3, sl);
        spec[sl] = '\0';
        vf_error err;
        const vf_status st = vf_axis_parse(spec, &s->axis[a], &err);
        free(spec);
        if (st != VF_OK || s->axis[a].n != cnt) {
            snprintf(why, n, "its grid line: axis %s: %s", vf_study_axis_name(a),
                     st != VF_OK ? err.message : "the count does not match the values");
            return -2;
        }
        s->axis_set[a] = 1;
        p = end < z ? end + 2 : z;
    }
    return 0;
}

static int parse_line(vf_study *s, const char *a, const char *z, int *have_q, char *why,
                      size_t n)
{
    const char *p = a, *ka, *kz, *va, *vz;
    if (scan_lit(&p, z, "# vibroforce ") == 0) {
        const char *v = p, *ve = z - 6; /* " sweep" */
        if (ve < v || memcmp(ve, " sweep", 6) != 0)
            return -1;
        if ((size_t)(ve - v) != strlen(VF_VERSION) || memcmp(v, VF_VERSION, (size_t)(ve - v))) {
            snprintf(why, n, "it was written by vibroforce %.*s and this is %s: rows computed by "
                             "another version are not comparable",
                     (int)(ve - v) < 40 ? (int)(ve - v) : 40, v, VF_VERSION);
            return -2;
        }
        return 0;
    }
    if (scan_lit(&p, z, "# study: ") == 0) {
        const char *q = NULL;
        for (const char *c = p; c + 11 <= z; ++c)
            if (memcmp(c, ", quantity ", 11) == 0)
                q = c;
        if (!q || (size_t)(q - p) >= sizeof s->name)
            return -1;
        memcpy(s->name, p, (size_t)(q - p));
        s->name[q - p] = '\0';
        char qt[32];
        const size_t ql = (size_t)(z - (q + 11));
        if (ql >= sizeof qt)
            return -1;
        memcpy(qt, q + 11, ql);
        qt[ql] = '\0';
        if (vf_quantity_parse(qt, &s->quantity))
            return -1;
        *have_q = 1;
        return 0;
    }
    if (scan_lit(&p, z, "# grid: ") == 0) {
        const char *semi = memchr(p, ';', (size_t)(z - p));
        return semi ? set_grid(s, p, semi, why, n) : -1;
    }
    if (scan_lit(&p, z, "# points: ") == 0) {
        /* "AXIS, AXIS (N) from SOURCE" */
        const char *from = NULL;
        for (const char *c = p; c + 7 <= z; ++c)
            if (memcmp(c, ") from ", 7) == 0) {
                from = c;
                break;
            }
        const char *par = from;
        while (par && par > p && par[0] != '(')
            --par;
        long cnt;
        if (s->npts || !from || par <= p + 1 || par[-1] != ' ' || tok_long(par + 1, from, &cnt) ||
            cnt < 1 || cnt > VF_GRID_MAX_POINTS || (size_t)(z - (from + 7)) >= sizeof s->psource)
            return -1;
        for (const char *q = p; q < par - 1;) {
            const char *e = q;
            while (e < par - 1 && *e != ',')
                ++e;
            int a = 0;
            while (a < VF_AX_COUNT && !key_is(q, e, vf_study_axis_name(a)))
                ++a;
            if (a == VF_AX_COUNT || s->npcols >= VF_AX_COUNT)
                return -1;
            s->pcol[s->npcols++] = a;
            q = e < par - 1 ? e + 2 : e;
        }
        memcpy(s->psource, from + 7, (size_t)(z - (from + 7)));
        s->psource[z - (from + 7)] = '\0';
        s->npts = cnt;
        return 0;
    }
    if (scan_lit(&p, z, "# values: ") == 0) {
        if (!s->npts || s->pts || s->npcols < 1)
            return -1;
        const size_t total = (size_t)s->npts * (size_t)s->npcols;
        s->pts = malloc(total * sizeof *s->pts);
        if (!s->pts) {
            snprintf(why, n, "out of memory for its %ld points", s->npts);
            return -2;
        }
        for (size_t i = 0; i < total; ++i) {
            const char sep = (i + 1) % (size_t)s->npcols == 0 ? ';' : ',';
            const char *e = p;
            while (e < z && *e != ',' && *e != ';')
                ++e;
            if (tok_double(p, e, &s->pts[i]) || (i + 1 < total ? (e == z || *e != sep) : e != z))
                return -1;
            p = e + 1;
        }
        return 0;
    }
    if (scan_lit(&p, z, "# model:") == 0) {
        static const char tail[] = " (axes override these)";
        const size_t tl = sizeof tail - 1;
        if ((size_t)(z - p) < tl || memcmp(z - tl, tail, tl) != 0)
            return -1;
        z -= tl;
        while (p < z)
            if (next_pair(&p, z, &ka, &kz, &va, &vz) || set_model(&s->params, ka, kz, va, vz))
                return -1;
        return 0;
    }
    if (scan_lit(&p, z, "# solver:") == 0) {
        while (p < z)
            if (next_pair(&p, z, &ka, &kz, &va, &vz) || set_solver(&s->opts, ka, kz, va, vz))
                return -1;
        return 0;
    }
    if (scan_lit(&p, z, "# planar:") == 0) {
        while (p < z)
            if (next_pair(&p, z, &ka, &kz, &va, &vz) || set_planar(&s->planar, ka, kz, va, vz))
                return -1;
        return 0;
    }
    if (scan_lit(&p, z, "# design:") == 0) {
        while (p < z)
            if (next_pair(&p, z, &ka, &kz, &va, &vz) || set_design(&s->design, ka, kz, va, vz))
                return -1;
        return 0;
    }
    if (scan_lit(&p, z, "# study_id: ") == 0 || *a != '#')
        return 0; /* the id and the columns are checked by the regenerated header */
    return -1;
}

int sweep_study_keep_specific(vf_study *s, const cli_params *cp, const int layer[VF_AX_COUNT],
                              int from[VF_AX_COUNT])
{
    int in_points[VF_AX_COUNT] = {0}, made = 0;
    for (int a = 0; a < VF_AX_COUNT; ++a)
        from[a] = -1;
    for (int c = 0; c < s->npcols && s->npts > 0; ++c)
        if (s->pcol[c] >= 0 && s->pcol[c] < VF_AX_COUNT)
            in_points[s->pcol[c]] = 1;
    for (int f = 0; f < VF_PARAM_COUNT; ++f) {
        if (!cp->set[f])
            continue;
        int L = CLI_NLAYERS - 1; /* the layer whose setting gave f */
        while (L >= 0 && cp->layer[L][f].level < 0)
            --L;
        if (L < 0)
            continue;
        const cli_setting *st = &cp->layer[L][f];
        const int a = vf_study_axis_from_name(st->name);
        if (a < 0 || s->axis_set[a] || in_points[a])
            continue;
        int covered = 0;
        for (int b = 0; b < VF_AX_FORCE && !covered; ++b) {
            const int many = (s->axis_set[b] && s->axis[b].n > 1) || in_points[b];
            int lb;
            const unsigned fb = vf_study_axis_fields(b, &lb);
            covered = many && lb < st->level && (fb & VF_PARAM_BIT(f)) && L >= layer[b];
        }
        if (!covered)
            continue;
        vf_axis_single(&s->axis[a], st->value);
        s->axis_set[a] = 1;
        from[a] = f;
        ++made;
    }
    return made;
}

int sweep_header_study(const sweep_header *h, vf_study *s, char *why, size_t n)
{
    memset(s, 0, sizeof *s);
    vf_params_default(&s->params);
    vf_steady_options_default(&s->opts);
    vf_design_problem_default(&s->design);
    vf_planar_default(&s->planar);
    int have_q = 0, line = 0;
    for (const char *a = h->text; a < h->text + h->len;) {
        const char *z = memchr(a, '\n', (size_t)(h->text + h->len - a));
        if (!z)
            z = h->text + h->len;
        ++line;
        const int r = parse_line(s, a, z, &have_q, why, n);
        if (r == -1)
            snprintf(why, n, "its header line %d is not one this vibroforce writes", line);
        if (r)
            return -1;
        a = z + 1;
    }
    if (!have_q) {
        snprintf(why, n, "its header has no study line");
        return -1;
    }
    if (s->npts && !s->pts) {
        snprintf(why, n, "its header has a points line without its values");
        return -1;
    }
    vf_error err;
    if (vf_study_check(s, &err) != VF_OK) {
        snprintf(why, n, "its header describes a study this vibroforce refuses: %s", err.message);
        return -1;
    }
    if (h->shard_n < 1 || h->shard_i < 1 || h->shard_i > h->shard_n || h->shard_n > s->chains) {
        snprintf(why, n, "its shard line names shard %ld of %ld of a study of %ld chains",
                 h->shard_i, h->shard_n, s->chains);
        return -2;
    }
    size_t L;
    char *mine = sweep_header_make(s, h->shard_i, h->shard_n, &L);
    if (!mine) {
        snprintf(why, n, "out of memory");
        return -1;
    }
    /* the file's header with its shard line back in place */
    const size_t sl = h->shard_line ? strlen(h->shard_line) : 0;
    int r = 0;
    if (L != h->len + sl) {
        r = -2;
    } else {
        size_t cols = h->len - 1;
        while (cols > 0 && h->text[cols - 1] != '\n')
            --cols;
        r = memcmp(mine, h->text, cols) || (sl && memcmp(mine + cols, h->shard_line, sl)) ||
                    memcmp(mine + cols + sl, h->text + cols, h->len - cols)
                ? -2
                : 0;
    }
    if (r) {
        int ln = 1;
        for (size_t i = 0; i < L && i < h->len && mine[i] == h->text[i]; ++i)
            ln += mine[i] == '\n';
        snprintf(why, n, "its header line %d is not what its own study gives (a header changed "
                         "after it was written, or a study id that does not belong to it)", ln);
    }
    free(mine);
    return r;
}
