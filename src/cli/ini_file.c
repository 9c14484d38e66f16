/* ini_file.c - strict INI loading on top of inih (ini_file.h). The file is
 * read whole (it is small, and a device or a pipe is refused before any
 * read, so nothing can hang); a line reader checks every line against the
 * rules and hands inih a canonical form ("[name]", "key=value" or blank),
 * so that inih's own leniencies (':' separators, continuation lines, a
 * BOM seen by one side only, "[ name ]" kept with its blanks) cannot
 * change what a line means. The reader also counts lines (this inih is
 * built without INI_HANDLER_LINENO) and sees section headers, so an
 * unknown section is reported even when it is empty. */
#include "ini_file.h"

#include <errno.h>
#include <fcntl.h>
#include <ini.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "out_file.h"

#define MAX_SEEN 128

typedef struct {
    const char *data;
    size_t len, pos;
    const char *path;
    int line;
    const cli_ini_section *sections;
    int nsections;
    cli_ini_fn fn;
    void *user;
    int err_line; /* first error found by us, 0 if none */
    char err[2048];
    char seen[MAX_SEEN][256];
    int nseen;
} ini_state;

/* keeps the first error only: inih goes on parsing after one */
static void record(ini_state *st, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void record(ini_state *st, const char *fmt, ...)
{
    if (st->err_line)
        return;
    st->err_line = st->line;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(st->err, sizeof st->err, fmt, ap);
    va_end(ap);
}

static const cli_ini_section *find_section(const ini_state *st, const char *name)
{
    for (int i = 0; i < st->nsections; ++i)
        if (strcmp(st->sections[i].name, name) == 0)
            return &st->sections[i];
    return NULL;
}

static void list_names(char *buf, size_t n, const char *const *names, int count)
{
    buf[0] = '\0';
    for (int i = 0; i < count && names[i]; ++i) {
        if (i)
            strncat(buf, ", ", n - strlen(buf) - 1);
        strncat(buf, names[i], n - strlen(buf) - 1);
    }
}

static int blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r';
}

/* [a, z) without leading and trailing blanks */
static void trim(const char **a, const char **z)
{
    while (*a < *z && blank(**a))
        ++*a;
    while (*z > *a && blank((*z)[-1]))
        --*z;
}

/* Checks one line [a, z) (without its newline) and writes its canonical
 * form into out (num bytes); on an error writes a blank line. */
static void canonical(ini_state *st, const char *a, const char *z, char *out, int num)
{
    out[0] = '\n';
    out[1] = '\0';
    if (st->line == 1 && z - a >= 3 && memcmp(a, "\xef\xbb\xbf", 3) == 0)
        a += 3; /* a byte order mark, on the first line only */
    for (const char *p = a; p < z; ++p) {
        const unsigned char c = (unsigned char)*p;
        if (c == '\0') {
            record(st, "a NUL byte at column %d: not a text file", (int)(p - a) + 1);
            return;
        }
        if ((c < 0x20 && c != '\t' && !(c == '\r' && p + 1 == z)) || c == 0x7f) {
            record(st, "control character 0x%02x at column %d", c, (int)(p - a) + 1);
            return;
        }
    }
    trim(&a, &z);
    if (a == z || *a == ';' || *a == '#')
        return; /* blank or comment */
    if (*a == '[') {
        const char *end = memchr(a, ']', (size_t)(z - a));
        if (!end) {
            record(st, "'[' without ']': expected '[section]'");
            return;
        }
        const char *r = end + 1, *rz = z;
        trim(&r, &rz);
        if (r < rz && *r != ';' && *r != '#') {
            record(st, "text after ']': expected '[section]'");
            return;
        }
        const char *na = a + 1, *nz = end;
        trim(&na, &nz);
        char name[96];
        const size_t nl = (size_t)(nz - na);
        if (nl == 0 || nl >= sizeof name) {
            record(st, "a section name of %zu characters", nl);
            return;
        }
        memcpy(name, na, nl);
        name[nl] = '\0';
        if (!find_section(st, name)) {
            const char *names[32];
            int k = 0;
            for (int i = 0; i < st->nsections && k < 31; ++i)
                names[k++] = st->sections[i].name;
            names[k] = NULL;
            char known[400];
            list_names(known, sizeof known, names, k);
            record(st, "unknown section [%s] (known sections: %s)", name, known);
            return;
        }
        snprintf(out, (size_t)num, "[%s]\n", name);
        return;
    }
    const char *eq = memchr(a, '=', (size_t)(z - a));
    const char *colon = memchr(a, ':', (size_t)(z - a));
    if (!eq || (colon && colon < eq)) {
        record(st, "expected 'key = value' or '[section]'%s",
               colon ? " (':' does not separate a key from its value here)" : "");
        return;
    }
    const char *ka = a, *kz = eq, *va = eq + 1, *vz = z;
    trim(&ka, &kz);
    /* an inline comment: ';' after a blank, as inih reads it */
    for (const char *p = va; p < vz; ++p)
        if (*p == ';' && p > va && blank(p[-1])) {
            vz = p;
            break;
        }
    trim(&va, &vz);
    if (ka == kz) {
        record(st, "a value without a key before '='");
        return;
    }
    const int need = (int)(kz - ka) + 1 + (int)(vz - va) + 1;
    if (need >= num) {
        record(st, "line longer than %d characters", num - 2);
        return;
    }
    snprintf(out, (size_t)num, "%.*s=%.*s\n", (int)(kz - ka), ka, (int)(vz - va), va);
}

static char *reader(char *str, int num, void *stream)
{
    ini_state *st = stream;
    if (st->pos >= st->len || num < 4)
        return NULL;
    const char *a = st->data + st->pos;
    const char *nl = memchr(a, '\n', st->len - st->pos);
    const char *z = nl ? nl : st->data + st->len;
    st->pos = (size_t)(z - st->data) + (nl ? 1 : 0);
    st->line++;
    canonical(st, a, z, str, num);
    return str;
}

static int handler(void *user, const char *section, const char *key,
                   const char *value)
{
    ini_state *st = user;
    if (st->err_line)
        return 1;
    const cli_ini_section *sec = find_section(st, section);
    if (!sec) {
        if (!section[0])
            record(st, "key '%s' is outside any section", key);
        else
            record(st, "unknown section [%s]", section);
        return 1;
    }
    int known = 0, nk = 0;
    for (const char *const *k = sec->keys; *k; ++k, ++nk)
        if (strcmp(*k, key) == 0)
            known = 1;
    if (!known) {
        char buf[400];
        list_names(buf, sizeof buf, sec->keys, nk);
        record(st, "unknown key '%s' in section [%s] (known keys: %s)", key, section, buf);
        return 1;
    }
    char full[256];
    snprintf(full, sizeof full, "%s.%s", section, key); /* both known: short */
    for (int i = 0; i < st->nseen; ++i)
        if (strcmp(st->seen[i], full) == 0) {
            record(st, "key '%s' given twice in section [%s]", key, section);
            return 1;
        }
    if (st->nseen < MAX_SEEN)
        snprintf(st->seen[st->nseen++], sizeof st->seen[0], "%s", full);
    char where[600], err[400] = "";
    snprintf(where, sizeof where, "%.500s:%d", st->path, st->line);
    if (st->fn(st->user, section, key, value, where, err, sizeof err) != 0)
        record(st, "[%s] %s: %s", section, key, err);
    return 1;
}

int cli_ini_parse(const char *path, const char *data, size_t len,
                  const cli_ini_section *sections, int nsections, cli_ini_fn fn,
                  void *user, char *err, size_t n)
{
    ini_state *st = calloc(1, sizeof *st);
    if (!st) {
        snprintf(err, n, "%s: out of memory", path);
        return CLI_INI_IO;
    }
    st->data = data;
    st->len = len;
    st->path = path;
    st->sections = sections;
    st->nsections = nsections;
    st->fn = fn;
    st->user = user;
    const int rc = ini_parse_stream(reader, st, handler, st);
    int r = 0;
    /* inih reports its own syntax errors by line; ours carry a message */
    if (rc > 0 && (!st->err_line || rc < st->err_line)) {
        snprintf(err, n, "%s:%d: expected 'key = value' or '[section]'", path, rc);
        r = CLI_INI_BAD;
    } else if (st->err_line) {
        snprintf(err, n, "%s:%d: %s", path, st->err_line, st->err);
        r = CLI_INI_BAD;
    } else if (rc < 0) {
        snprintf(err, n, "%s: could not be parsed (inih error %d)", path, rc);
        r = CLI_INI_IO;
    }
    free(st);
    return r;
}

int cli_ini_load(const char *what, const char *path, const cli_ini_section *sections,
                 int nsections, cli_ini_fn fn, void *user, char *err, size_t n)
{
    struct stat sb;
    int kind;
    const int fd = cli_input_open(what, path, &sb, &kind, err, n);
    if (fd < 0)
        return kind == 1 ? CLI_INI_IO : CLI_INI_BAD;
    if (sb.st_size > CLI_INI_MAX_BYTES) {
        snprintf(err, n, "%s '%s' is %lld bytes, more than the %ld an INI file may have", what,
                 path, (long long)sb.st_size, CLI_INI_MAX_BYTES);
        close(fd);
        return CLI_INI_BAD;
    }
    /* read until the end, at most one byte more than allowed: a file that
     * grows while it is read is caught */
    size_t cap = (size_t)sb.st_size + 1, got = 0;
    char *buf = malloc(cap);
    int e = 0;
    while (buf) {
        if (got == cap) {
            if (cap > (size_t)CLI_INI_MAX_BYTES)
                break;
            cap = 2 * cap < (size_t)CLI_INI_MAX_BYTES + 1 ? 2 * cap : (size_t)CLI_INI_MAX_BYTES + 1;
            char *nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
        }
        const ssize_t r = read(fd, buf + got, cap - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0) {
            e = errno;
            break;
        }
        if (r == 0)
            break;
        got += (size_t)r;
    }
    close(fd);
    if (!buf || e) {
        snprintf(err, n, "cannot read %s '%s': %s", what, path, buf ? strerror(e) : "out of memory");
        free(buf);
        return CLI_INI_IO;
    }
    if (got > (size_t)CLI_INI_MAX_BYTES) {
        snprintf(err, n, "%s '%s' is more than the %ld bytes an INI file may have", what, path,
                 CLI_INI_MAX_BYTES);
        free(buf);
        return CLI_INI_BAD;
    }
    const int r = cli_ini_parse(path, buf, got, sections, nsections, fn, user, err, n);
    free(buf);
    return r;
}

void cli_ini_report(int r, const char *err)
{
    if (r == CLI_INI_IO)
        cli_error_io("%s", err);
    else
        cli_error("%s", err);
}
