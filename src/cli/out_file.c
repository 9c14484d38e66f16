/* out_file.c - outputs that cannot damage what the tool did not create,
 * and the record of inputs they are checked against (out_file.h). */
#define _GNU_SOURCE /* mkostemp, realpath */
#include "out_file.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

/* the inputs of this run; never freed (a run has a few) */
typedef struct {
    dev_t dev;
    ino_t ino;
    char *path;
} input;
static input *inputs;
static size_t ninputs, cap_inputs;

int cli_input_open(const char *what, const char *path, struct stat *st, int *kind, char *err,
                   size_t n)
{
    /* O_NONBLOCK: opening a FIFO must not wait for a writer */
    const int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        snprintf(err, n, "cannot open %s '%s': %s", what, path, strerror(errno));
        *kind = 1;
        return -1;
    }
    if (fstat(fd, st) != 0) {
        snprintf(err, n, "cannot read %s '%s': %s", what, path, strerror(errno));
        close(fd);
        *kind = 1;
        return -1;
    }
    if (!S_ISREG(st->st_mode)) {
        snprintf(err, n, "%s '%s' is %s, not a regular file", what, path,
                 S_ISDIR(st->st_mode)    ? "a folder"
                 : S_ISFIFO(st->st_mode) ? "a pipe"
                 : S_ISCHR(st->st_mode)  ? "a character device"
                 : S_ISBLK(st->st_mode)  ? "a block device"
                                         : "a socket");
        close(fd);
        *kind = 2;
        return -1;
    }
    /* a regular file: reads do not wait, blocking or not */
    const int fl = fcntl(fd, F_GETFL);
    if (fl != -1)
        fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    cli_input_note(st, path);
    return fd;
}

void cli_input_note(const struct stat *st, const char *path)
{
    if (cli_input_clash(st))
        return;
    if (ninputs == cap_inputs) {
        const size_t cap = cap_inputs ? 2 * cap_inputs : 8;
        input *ni = realloc(inputs, cap * sizeof *ni);
        if (!ni)
            return; /* then an output cannot be checked against it: the
                       run is out of memory and will say so soon */
        inputs = ni;
        cap_inputs = cap;
    }
    char *p = strdup(path);
    if (!p)
        return;
    inputs[ninputs++] = (input){st->st_dev, st->st_ino, p};
}

const char *cli_input_clash(const struct stat *st)
{
    for (size_t i = 0; i < ninputs; ++i)
        if (inputs[i].dev == st->st_dev && inputs[i].ino == st->st_ino)
            return inputs[i].path;
    return NULL;
}

/* room for the suffixes the sweep adds (".partial.sums") and a temporary
 * file's (".tmp-XXXXXX") */
#define SUFFIX_ROOM 32

int cli_target_resolve(const char *path, cli_target *t, char *err, size_t n)
{
    memset(t, 0, sizeof *t);
    if (!path || !path[0]) {
        snprintf(err, n, "an empty output path");
        return EXIT_BAD_INPUT;
    }
    if (strcmp(path, "-") == 0) {
        t->kind = CLI_TARGET_STDOUT;
        return 0;
    }
    const size_t len = strlen(path);
    if (len + SUFFIX_ROOM >= PATH_MAX) {
        snprintf(err, n, "output path '%.80s...' is %zu bytes, longer than %d", path, len,
                 PATH_MAX - SUFFIX_ROOM - 1);
        return EXIT_BAD_INPUT;
    }
    if (path[len - 1] == '/') {
        snprintf(err, n, "'%s' ends in '/': it names a folder, not a file", path);
        return EXIT_BAD_INPUT;
    }
    struct stat ls, st;
    if (lstat(path, &ls) != 0) {
        if (errno != ENOENT) {
            snprintf(err, n, "cannot use '%s': %s", path, strerror(errno));
            return EXIT_RUNTIME;
        }
        t->kind = CLI_TARGET_FILE; /* a new file; its folder is checked when
                                      the temporary file is created */
        t->path = strdup(path);
        goto done;
    }
    const int link = S_ISLNK(ls.st_mode);
    st = ls;
    if (link) {
        if (stat(path, &st) != 0) {
            snprintf(err, n, "'%s' is a symbolic link to nothing (%s): refusing to write through it",
                     path, strerror(errno));
            return EXIT_BAD_INPUT;
        }
        struct stat so;
        if (fstat(1, &so) == 0 && so.st_dev == st.st_dev && so.st_ino == st.st_ino) {
            t->kind = CLI_TARGET_STDOUT; /* /dev/stdout, /proc/self/fd/1 */
            return 0;
        }
    }
    if (S_ISDIR(st.st_mode)) {
        snprintf(err, n, "'%s' is a folder, not a file", path);
        return EXIT_BAD_INPUT;
    }
    if (S_ISBLK(st.st_mode)) {
        snprintf(err, n, "'%s' is a block device: refusing to write onto it", path);
        return EXIT_BAD_INPUT;
    }
    const char *in = cli_input_clash(&st);
    if (in) {
        snprintf(err, n, "'%s' is the input '%s': refusing to overwrite an input", path, in);
        return EXIT_BAD_INPUT;
    }
    if (S_ISREG(st.st_mode)) {
        t->kind = CLI_TARGET_FILE;
        t->path = link ? realpath(path, NULL) : strdup(path);
        if (t->path && strlen(t->path) + SUFFIX_ROOM >= PATH_MAX) {
            snprintf(err, n, "'%s' leads to a path longer than %d bytes", path,
                     PATH_MAX - SUFFIX_ROOM - 1);
            cli_target_free(t);
            return EXIT_BAD_INPUT;
        }
    } else {
        t->kind = CLI_TARGET_STREAM; /* character device, pipe, socket */
        t->path = strdup(path);
    }
done:
    if (!t->path) {
        snprintf(err, n, "cannot use '%s': %s", path, strerror(errno));
        return EXIT_RUNTIME;
    }
    return 0;
}

void cli_target_free(cli_target *t)
{
    free(t->path);
    t->path = NULL;
}

/* the temporary file of the run, removed if a signal ends it */
static char pending[PATH_MAX];
static volatile sig_atomic_t have_pending;

static void on_fatal_signal(int sig)
{
    if (have_pending)
        unlink(pending);
    signal(sig, SIG_DFL);
    raise(sig);
}

void cli_out_cleanup_on_signal(const char *tmp)
{
    static int installed;
    have_pending = 0;
    if (!tmp)
        return;
    snprintf(pending, sizeof pending, "%s", tmp);
    have_pending = 1;
    if (!installed) {
        installed = 1;
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_fatal_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, NULL);
        sigaction(SIGTERM, &sa, NULL);
        sigaction(SIGHUP, &sa, NULL);
    }
}

int cli_out_open_trace(cli_out *o, const char *cmd, const char *path)
{
    char err[PATH_MAX + 200];
    const int rc = cli_out_open(o, path, err, sizeof err);
    if (rc != 0) {
        if (rc == EXIT_RUNTIME)
            cli_error_io("%s: --out: %s", cmd, err);
        else
            cli_error("%s: --out: %s", cmd, err);
        return rc;
    }
    if (o->t.kind == CLI_TARGET_STDOUT) {
        fflush(stdout);
        dup2(2, 1); /* the trace has stdout: the summary goes to stderr */
    }
    return 0;
}

int cli_out_open(cli_out *o, const char *path, char *err, size_t n)
{
    memset(o, 0, sizeof *o);
    const int rc = cli_target_resolve(path, &o->t, err, n);
    if (rc)
        return rc;
    int fd = -1;
    if (o->t.kind == CLI_TARGET_STDOUT) {
        fd = fcntl(1, F_DUPFD_CLOEXEC, 3);
    } else if (o->t.kind == CLI_TARGET_STREAM) {
        fd = open(o->t.path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
    } else {
        const size_t l = strlen(o->t.path) + sizeof ".tmp-XXXXXX";
        o->tmp = malloc(l);
        if (o->tmp) {
            snprintf(o->tmp, l, "%s.tmp-XXXXXX", o->t.path);
            /* mkostemp creates with O_CREAT | O_EXCL: a planted name or
             * link is never followed */
            fd = mkostemp(o->tmp, O_CLOEXEC);
        }
        if (fd >= 0) {
            const mode_t mask = umask(0);
            umask(mask);
            fchmod(fd, 0666 & ~mask);
            cli_out_cleanup_on_signal(o->tmp);
        }
    }
    if (fd < 0 || !(o->f = fdopen(fd, "w"))) {
        snprintf(err, n, "cannot %s '%s': %s", o->t.kind == CLI_TARGET_FILE ? "create" : "open",
                 path, strerror(errno));
        if (fd >= 0)
            close(fd);
        if (o->tmp && fd >= 0)
            unlink(o->tmp);
        cli_out_cleanup_on_signal(NULL);
        free(o->tmp);
        o->tmp = NULL;
        cli_target_free(&o->t);
        return EXIT_RUNTIME;
    }
    return 0;
}

int cli_out_commit(cli_out *o, char *err, size_t n)
{
    FILE *f = o->f;
    o->f = NULL;
    int rc = 0;
    if (!f) {
        snprintf(err, n, "output already closed");
        rc = -1;
    } else {
        const int file = o->t.kind == CLI_TARGET_FILE;
        int bad = 0, e = 0;
        errno = 0;
        if (fflush(f) != 0 || ferror(f))
            bad = 1, e = errno;
        if (!bad && file && fsync(fileno(f)) != 0)
            bad = 1, e = errno;
        if (fclose(f) != 0 && !bad)
            bad = 1, e = errno;
        if (bad) {
            snprintf(err, n, "writing '%s' failed: %s", o->t.path ? o->t.path : "stdout",
                     e ? strerror(e) : "write error");
            rc = -1;
        } else if (file && rename(o->tmp, o->t.path) != 0) {
            snprintf(err, n, "cannot rename to '%s': %s", o->t.path, strerror(errno));
            rc = -1;
        } else if (file) {
            cli_fsync_parent(o->t.path);
            free(o->tmp);
            o->tmp = NULL;
        }
    }
    cli_out_abort(o);
    return rc ? EXIT_RUNTIME : 0;
}

void cli_out_abort(cli_out *o)
{
    if (o->f) {
        fclose(o->f);
        o->f = NULL;
    }
    if (o->tmp) {
        unlink(o->tmp);
        cli_out_cleanup_on_signal(NULL);
        free(o->tmp);
        o->tmp = NULL;
    }
    cli_target_free(&o->t);
}

int cli_write_all(int fd, const void *p, size_t n)
{
    const char *c = p;
    while (n > 0) {
        const ssize_t w = write(fd, c, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        c += w;
        n -= (size_t)w;
    }
    return 0;
}

int cli_fsync_parent(const char *path)
{
    char buf[PATH_MAX];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
        return -1;
    const int fd = open(dirname(buf), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return -1;
    const int rc = fsync(fd);
    close(fd);
    return rc;
}

int cli_text_check(const char *s, size_t max, char *why, size_t n)
{
    const size_t len = strlen(s);
    if (len >= max) {
        snprintf(why, n, "%zu characters, more than %zu", len, max - 1);
        return -1;
    }
    for (const unsigned char *p = (const unsigned char *)s; *p; ++p)
        if (*p < 0x20 || *p == 0x7f) {
            snprintf(why, n, "control character 0x%02x at position %zu: not allowed in a name",
                     *p, (size_t)(p - (const unsigned char *)s) + 1);
            return -1;
        }
    return 0;
}
