/* ini_file.c - strict INI loading on top of inih (ini_file.h). inih does
 * the parsing; a line-counting reader gives the handler its line number
 * (this inih is built without INI_HANDLER_LINENO) and sees section
 * headers, so an unknown section is reported even when it is empty. */
#include "ini_file.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <stdio.h>
#include <string.h>

#define MAX_SEEN 128

typedef struct {
    FILE *f;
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
static void record(ini_state *st, const char *fmt, const char *a, const char *b)
{
    if (st->err_line)
        return;
    st->err_line = st->line;
    snprintf(st->err, sizeof st->err, fmt, a, b);
}

static void record_msg(ini_state *st, const char *msg)
{
    record(st, "%s%s", msg, "");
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

static char *reader(char *str, int num, void *stream)
{
    ini_state *st = stream;
    if (!fgets(str, num, st->f))
        return NULL;
    st->line++;
    const size_t len = strlen(str);
    if (len > 0 && str[len - 1] != '\n' && !feof(st->f)) {
        record(st, "line longer than %s characters%s", "198", "");
        int c;
        while ((c = fgetc(st->f)) != EOF && c != '\n')
            ;
        str[0] = '\0';
        return str;
    }
    /* a section header: check its name here, inih only tells us of sections
     * that contain keys */
    const char *s = str;
    while (isspace((unsigned char)*s))
        ++s;
    if (*s == '[') {
        const char *end = strchr(s, ']');
        if (end) {
            char name[96];
            const char *a = s + 1;
            while (a < end && isspace((unsigned char)*a))
                ++a;
            const char *z = end;
            while (z > a && isspace((unsigned char)z[-1]))
                --z;
            size_t nl = (size_t)(z - a);
            if (nl >= sizeof name)
                nl = sizeof name - 1;
            memcpy(name, a, nl);
            name[nl] = '\0';
            if (!find_section(st, name)) {
                const char *names[32];
                int k = 0;
                for (int i = 0; i < st->nsections && k < 31; ++i)
                    names[k++] = st->sections[i].name;
                names[k] = NULL;
                char known[400], msg[1024];
                list_names(known, sizeof known, names, k);
                snprintf(msg, sizeof msg, "unknown section [%.95s] (known sections: %.400s)", name, known);
                record_msg(st, msg);
            }
        }
    }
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
            record(st, "key '%s' is outside any section%s", key, "");
        /* an unknown section was already reported by the reader */
        return 1;
    }
    int known = 0, nk = 0;
    for (const char *const *k = sec->keys; *k; ++k, ++nk)
        if (strcmp(*k, key) == 0)
            known = 1;
    if (!known) {
        char buf[400], msg[1024];
        list_names(buf, sizeof buf, sec->keys, nk);
        snprintf(msg, sizeof msg, "unknown key '%.200s' in section [%.200s] (known keys: %.400s)",
                 key, section, buf);
        record_msg(st, msg);
        return 1;
    }
    char full[256];
    snprintf(full, sizeof full, "%.120s.%.120s", section, key);
    for (int i = 0; i < st->nseen; ++i)
        if (strcmp(st->seen[i], full) == 0) {
            record(st, "key '%s' given twice in section [%s]", key, section);
            return 1;
        }
    if (st->nseen < MAX_SEEN)
        snprintf(st->seen[st->nseen++], sizeof st->seen[0], "%s", full);
    char where[600], err[400] = "";
    snprintf(where, sizeof where, "%.500s:%d", st->path, st->line);
    if (st->fn(st->user, section, key, value, where, err, sizeof err) != 0) {
        char msg[1024];
        snprintf(msg, sizeof msg, "[%.200s] %.200s: %.400s", section, key, err);
        record_msg(st, msg);
    }
    return 1;
}

int cli_ini_load(const char *what, const char *path, const cli_ini_section *sections,
                 int nsections, cli_ini_fn fn, void *user, char *err, size_t n)
{
    ini_state st;
    memset(&st, 0, sizeof st);
    st.path = path;
    st.sections = sections;
    st.nsections = nsections;
    st.fn = fn;
    st.user = user;
    st.f = fopen(path, "r");
    if (!st.f) {
        snprintf(err, n, "cannot open %s '%s': %s", what, path, strerror(errno));
        return -1;
    }
    const int rc = ini_parse_stream(reader, &st, handler, &st);
    const int read_error = ferror(st.f);
    fclose(st.f);
    if (read_error) {
        snprintf(err, n, "%s: read error", path);
        return -1;
    }
    /* inih reports its own syntax errors by line; ours carry a message */
    if (rc > 0 && (!st.err_line || rc < st.err_line)) {
        snprintf(err, n, "%s:%d: expected 'key = value' or '[section]'", path, rc);
        return -1;
    }
    if (st.err_line) {
        snprintf(err, n, "%s:%d: %s", path, st.err_line, st.err);
        return -1;
    }
    if (rc < 0) {
        snprintf(err, n, "%s: could not be parsed (inih error %d)", path, rc);
        return -1;
    }
    return 0;
}
