/* sweep_run.c - the study runner (sweep_run.h).
 *
 * Workers take continuation chains in increasing order from a shared
 * counter and compute each into a slot of a ring of WINDOW slots; the main
 * thread writes finished chains strictly in order, so the output is the
 * same for any number of threads and memory is bounded by the ring, not
 * the grid.
 *
 * To a file, rows go to "<out>.partial": created exclusively, never
 * through a link, and locked (flock) for the whole run, so that a second
 * run on the same output is refused with the first one's pid. Each chain
 * is written out (write(2)) as soon as it is next in order, then its
 * checksum record goes to "<out>.partial.sums" (sweep_file.h): a SIGKILL
 * loses at most the chains in flight. --resume keeps the chains whose
 * records match and recomputes from the first that does not, and says so;
 * an empty or torn-header partial file is a fresh start. When every chain
 * is written the end line is appended and the partial file is renamed onto
 * <out>. To a stream (stdout, a device, a pipe) the same bytes are written
 * through, without resume.
 *
 * A chain that runs out of memory stops the run (exit 1) once the chains
 * before it are written. SIGINT / SIGTERM stop the hand-out of chains; the
 * chains in flight get GRACE_S seconds to finish (none after a second
 * signal), then what is complete is written in order and the run exits
 * 130 / 143 with a resumable partial file. A thread still inside its chain
 * then cannot be joined: the process ends with _exit once its files are
 * closed and its message printed.
 */
#include "sweep_run.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "out_file.h"
#include "sweep_file.h"

#define GRACE_S 3.0

static volatile sig_atomic_t got_signal, signal_count;

static void on_signal(int sig)
{
    got_signal = sig;
    signal_count++;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* ---- the workers ---- */

enum { SLOT_FREE = 0, SLOT_BUSY, SLOT_DONE, SLOT_FAILED };

typedef struct {
    vf_text text;
    long chain;
    int state;
    unsigned long long sum; /* the chain's checksum (sweep_file.h) */
} slot;

typedef struct {
    const vf_study *s;
    unsigned long long id;
    long c1, next_take, next_write;
    int stop, failed, running;
    long window;
    slot *slots;
    pthread_mutex_t m;
    pthread_cond_t work, done;
} pool;

static void *worker(void *arg)
{
    pool *P = arg;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    pthread_mutex_lock(&P->m);
    if (!ws)
        P->failed = P->stop = 1;
    for (;;) {
        while (!P->stop && P->next_take < P->c1 && P->next_take >= P->next_write + P->window)
            pthread_cond_wait(&P->work, &P->m);
        if (P->stop || P->next_take >= P->c1)
            break;
        const long c = P->next_take++;
        slot *sl = &P->slots[c % P->window];
        sl->chain = c;
        sl->state = SLOT_BUSY;
        pthread_mutex_unlock(&P->m);
        sl->text.len = 0;
        const vf_status rc = vf_study_run_chain(P->s, c, ws, &sl->text);
        /* hashed here, in parallel, so that the writer only writes */
        if (rc == VF_OK)
            sl->sum = sweep_hash(sweep_chain_seed(P->id, c), sl->text.data, sl->text.len);
        pthread_mutex_lock(&P->m);
        sl->state = rc == VF_OK ? SLOT_DONE : SLOT_FAILED;
        if (rc != VF_OK)
            P->failed = P->stop = 1;
        pthread_cond_broadcast(&P->done);
    }
    P->running--;
    pthread_cond_broadcast(&P->done);
    pthread_mutex_unlock(&P->m);
    vf_steady_workspace_free(ws);
    return NULL;
}

/* ---- where the rows go ---- */

typedef struct {
    int fd, sums_fd;              /* sums_fd -1 for a stream */
    const char *name, *sums_name; /* for messages */
    unsigned long long id, h;     /* h: the file checksum so far */
    int err;                      /* errno of a failed write */
    const char *failed;           /* the file that could not be written */
} sink;

static int sink_chain(sink *k, const slot *sl)
{
    if (cli_write_all(k->fd, sl->text.data, sl->text.len) != 0) {
        k->err = errno;
        k->failed = k->name;
        return -1;
    }
    k->h = sweep_file_add(k->h, sl->sum);
    if (k->sums_fd >= 0) {
        char rec[SWEEP_SUM_RECORD + 1];
        snprintf(rec, sizeof rec, "%016llx\n", sl->sum);
        if (cli_write_all(k->sums_fd, rec, SWEEP_SUM_RECORD) != 0) {
            k->err = errno;
            k->failed = k->sums_name;
            return -1;
        }
    }
    return 0;
}

enum { RUN_DONE, RUN_SIGNAL, RUN_NOMEM, RUN_WRITE, RUN_THREADS, RUN_STOPPED };

typedef struct {
    int outcome;
    long next_write; /* the first chain not written */
    int stuck;       /* a worker could not be joined */
    int thread_err;
    int sig;
} run_result;

static void wait_a_little(pool *P)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    ts.tv_nsec += 100000000;
    if (ts.tv_nsec >= 1000000000) {
        ts.tv_sec += 1;
        ts.tv_nsec -= 1000000000;
    }
    pthread_cond_timedwait(&P->done, &P->m, &ts);
}

/* Computes chains start..c1-1 into k in order; see the top of the file. */
static void run_chains(const vf_study *s, long start, long c1, int threads, int progress,
                       sink *k, run_result *res)
{
    memset(res, 0, sizeof *res);
    res->next_write = start;
    pool *P = calloc(1, sizeof *P);
    pthread_t *th = calloc((size_t)threads, sizeof *th);
    if (P)
        P->window = 4L * threads + 8;
    if (P)
        P->slots = calloc((size_t)P->window, sizeof *P->slots);
    if (!P || !th || !P->slots) {
        if (P)
            free(P->slots);
        free(P);
        free(th);
        res->outcome = RUN_NOMEM;
        return;
    }
    P->s = s;
    P->id = k->id;
    P->c1 = c1;
    P->next_take = P->next_write = start;
    pthread_mutex_init(&P->m, NULL);
    pthread_cond_init(&P->work, NULL);
    pthread_cond_init(&P->done, NULL);

    got_signal = signal_count = 0;
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);

    int started = 0;
    for (int i = 0; i < threads; ++i) {
        pthread_mutex_lock(&P->m);
        P->running++;
        pthread_mutex_unlock(&P->m);
        const int e = pthread_create(&th[i], NULL, worker, P);
        if (e == 0) {
            ++started;
            continue;
        }
        pthread_mutex_lock(&P->m);
        P->running--;
        pthread_mutex_unlock(&P->m);
        res->thread_err = e;
        break;
    }
    if (started > 0 && started < threads && progress)
        cli_warn("sweep: %d of %d worker threads started (%s)", started, threads,
                 strerror(res->thread_err));
    const double t0 = now_s();
    double last = t0, deadline = 0.0;
    int write_failed = 0;
    const long total_rows = (c1 - start) * s->chain_length;

    pthread_mutex_lock(&P->m);
    while (started > 0 && P->next_write < c1) {
        slot *sl = &P->slots[P->next_write % P->window];
        if (sl->state == SLOT_DONE && sl->chain == P->next_write) {
            pthread_mutex_unlock(&P->m);
            /* written out now: a SIGKILL after this loses nothing of it */
            const int w = sink_chain(k, sl);
            pthread_mutex_lock(&P->m);
            sl->state = SLOT_FREE;
            ++P->next_write;
            pthread_cond_broadcast(&P->work);
            if (w != 0) {
                write_failed = 1;
                P->stop = 1;
                break;
            }
            continue;
        }
        if (sl->state == SLOT_FAILED && sl->chain == P->next_write)
            break; /* out of memory in this chain */
        if (got_signal && !P->stop) {
            P->stop = 1;
            pthread_cond_broadcast(&P->work);
        }
        const double t = now_s();
        if (P->stop && deadline == 0.0)
            deadline = t + GRACE_S;
        if (P->stop && P->next_write >= P->next_take)
            break; /* nothing in flight at this position */
        if (P->stop && (signal_count >= 2 || t >= deadline))
            break; /* the chains in flight had their time */
        wait_a_little(P);
        if (progress && t - last > 0.25) {
            last = t;
            const long done_rows = (P->next_write - start) * s->chain_length;
            const double rate = done_rows / (t - t0);
            fprintf(stderr, "\r%ld/%ld points (%.1f%%), %.0f points/s, ETA %.0f s   ", done_rows,
                    total_rows, 100.0 * done_rows / (total_rows ? total_rows : 1), rate,
                    rate > 0 ? (total_rows - done_rows) / rate : 0.0);
        }
    }
    P->stop = 1;
    pthread_cond_broadcast(&P->work);
    /* the workers have nothing left to take; one inside a chain gets until
     * the deadline */
    if (deadline == 0.0)
        deadline = now_s() + GRACE_S;
    while (P->running > 0 && signal_count < 2 && now_s() < deadline)
        wait_a_little(P);
    res->stuck = P->running > 0;
    res->next_write = P->next_write;
    const int failed = P->failed;
    pthread_mutex_unlock(&P->m);
    if (progress)
        fputs("\r\033[K", stderr);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    res->sig = got_signal;
    if (started == 0)
        res->outcome = RUN_THREADS;
    else if (write_failed)
        res->outcome = RUN_WRITE;
    else if (res->next_write == c1)
        res->outcome = RUN_DONE;
    else if (failed)
        res->outcome = RUN_NOMEM;
    else if (got_signal)
        res->outcome = RUN_SIGNAL;
    else
        res->outcome = RUN_STOPPED;
    if (res->stuck)
        return; /* P, th and the study stay in use by the stuck workers */
    for (int i = 0; i < started; ++i)
        pthread_join(th[i], NULL);
    free(th);
    for (long i = 0; i < P->window; ++i)
        vf_text_free(&P->slots[i].text);
    free(P->slots);
    pthread_mutex_destroy(&P->m);
    pthread_cond_destroy(&P->work);
    pthread_cond_destroy(&P->done);
    free(P);
}

/* The one-line message and the exit code of a run that did not complete:
 * what stopped it, then where the rows written are (`file`: the partial
 * file to resume, NULL: the stream `k->name`). */
static int report_stop(const run_result *r, const sink *k, long c0, long c1, long L,
                       const char *file)
{
    char tail[700], rows[80];
    if (r->next_write > c0)
        snprintf(rows, sizeof rows, "rows %ld..%ld", c0 * L, r->next_write * L - 1);
    else
        snprintf(rows, sizeof rows, "no rows");
    if (file)
        snprintf(tail, sizeof tail, "continue with --resume ('%s' holds %s)", file, rows);
    else
        snprintf(tail, sizeof tail, "'%s' holds %s and no end line", k->name, rows);
    switch (r->outcome) {
    case RUN_THREADS:
        cli_error_io("sweep: cannot start worker threads: %s", strerror(r->thread_err));
        return EXIT_RUNTIME;
    case RUN_WRITE:
        cli_error_io("sweep: writing '%s' failed: %s; %s", k->failed, strerror(k->err), tail);
        return EXIT_RUNTIME;
    case RUN_NOMEM:
        cli_error_io("sweep: out of memory at row %ld; %s", r->next_write * L, tail);
        return EXIT_RUNTIME;
    case RUN_SIGNAL:
        fprintf(stderr, "vibroforce: sweep interrupted by %s after %ld of %ld rows; %s\n",
                r->sig == SIGTERM ? "SIGTERM" : "SIGINT", (r->next_write - c0) * L,
                (c1 - c0) * L, tail);
        return r->sig == SIGTERM ? EXIT_SIGTERM : EXIT_SIGINT;
    default:
        cli_error_io("sweep: stopped at row %ld for no reason it knows; %s", r->next_write * L,
                     tail);
        return EXIT_RUNTIME;
    }
}

/* after the files are closed: a stuck worker ends the process */
static int finish(const run_result *r, int rc)
{
    if (r->stuck) {
        fflush(stdout);
        _exit(rc);
    }
    return rc;
}

/* ---- to a stream ---- */

static int run_stream(const vf_study *s, const sweep_run_options *o, const cli_target *t,
                      const char *header, size_t hl, long c0, long c1)
{
    const char *name = t->kind == CLI_TARGET_STDOUT ? "stdout" : t->path;
    const int fd = t->kind == CLI_TARGET_STDOUT ? 1 : open(t->path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        cli_error_io("sweep: cannot open '%s': %s", name, strerror(errno));
        return EXIT_RUNTIME;
    }
    const long L = s->chain_length;
    sink k = {fd, -1, name, NULL, vf_study_id(s), sweep_file_seed(vf_study_id(s)), 0, name};
    run_result r = {RUN_WRITE, c0, 0, 0, 0};
    if (cli_write_all(fd, header, hl) != 0)
        k.err = errno;
    else
        run_chains(s, c0, c1, o->threads, !o->quiet && isatty(2), &k, &r);
    char end[128];
    const size_t el = sweep_end_line(end, sizeof end, c0 * L, c1 * L - 1, k.h);
    if (r.outcome == RUN_DONE && cli_write_all(fd, end, el) != 0) {
        r.outcome = RUN_WRITE;
        k.err = errno;
    }
    if (fd != 1 && close(fd) != 0 && r.outcome == RUN_DONE) {
        r.outcome = RUN_WRITE;
        k.err = errno;
    }
    if (r.outcome == RUN_DONE)
        return finish(&r, 0);
    return finish(&r, report_stop(&r, &k, c0, c1, L, NULL));
}

/* ---- to a file ---- */

/* the pid holding a flock on the file st, from /proc/locks; -1 if unknown */
static long lock_owner(const struct stat *st)
{
    FILE *f = fopen("/proc/locks", "re");
    if (!f)
        return -1;
    char line[256], type[16];
    long pid = -1, p;
    unsigned maj, min;
    unsigned long long ino;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "%*d: %15s %*s %*s %ld %x:%x:%llu", type, &p, &maj, &min, &ino) == 5 &&
            strcmp(type, "FLOCK") == 0 && ino == (unsigned long long)st->st_ino &&
            makedev(maj, min) == st->st_dev) {
            pid = p;
            break;
        }
    fclose(f);
    return pid;
}

/* Opens and locks the partial file; 0 with *fd and *fresh (just created),
 * or the exit code after the message. */
static int open_partial(const char *partial, int *fd, int *fresh)
{
    for (int attempt = 0; attempt < 5; ++attempt) {
        *fresh = 0;
        int f = open(partial, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (f >= 0)
            *fresh = 1;
        else if (errno == EEXIST)
            f = open(partial, O_RDWR | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
        if (f < 0) {
            if (errno == ENOENT && attempt + 1 < 5)
                continue; /* removed between the two opens */
            if (errno == ELOOP) {
                cli_error("sweep: '%s' is a symbolic link: refusing to write through it", partial);
                return EXIT_BAD_INPUT;
            }
            cli_error_io("sweep: cannot create '%s': %s", partial, strerror(errno));
            return EXIT_RUNTIME;
        }
        struct stat st, now;
        if (fstat(f, &st) != 0 || !S_ISREG(st.st_mode)) {
            close(f);
            cli_error("sweep: '%s' is not a regular file: refusing to write into it", partial);
            return EXIT_BAD_INPUT;
        }
        const char *in = cli_input_clash(&st);
        if (in) {
            close(f);
            cli_error("sweep: '%s' is the input '%s': refusing to overwrite an input", partial, in);
            return EXIT_BAD_INPUT;
        }
        if (flock(f, LOCK_EX | LOCK_NB) != 0) {
            const int e = errno;
            const long pid = e == EWOULDBLOCK ? lock_owner(&st) : -1;
            close(f);
            if (e != EWOULDBLOCK) {
                cli_error_io("sweep: cannot lock '%s': %s", partial, strerror(e));
            } else if (pid > 0) {
                cli_error_io("sweep: '%s' is being written by another vibroforce run (pid %ld): "
                             "wait for it to finish or stop it",
                             partial, pid);
            } else {
                cli_error_io("sweep: '%s' is being written by another vibroforce run: wait for "
                             "it to finish or stop it",
                             partial);
            }
            return EXIT_RUNTIME;
        }
        /* still the file of that name (not one another run renamed away)? */
        if (stat(partial, &now) == 0 && now.st_dev == st.st_dev && now.st_ino == st.st_ino) {
            fcntl(f, F_SETFL, fcntl(f, F_GETFL) & ~O_NONBLOCK);
            *fd = f;
            return 0;
        }
        close(f);
    }
    cli_error_io("sweep: '%s' keeps being replaced (another run on the same output?)", partial);
    return EXIT_RUNTIME;
}

/* Opens the records file: created anew for a fresh start (a stale one,
 * whose partial file is gone, is removed), else the existing one or -1 in
 * *fd if there is none. 0 or the exit code after the message. */
static int open_sums(const char *sums, int create, int *fd)
{
    *fd = -1;
    if (create) {
        struct stat ls;
        if (lstat(sums, &ls) == 0) {
            if (!S_ISREG(ls.st_mode)) {
                cli_error("sweep: '%s' is not a regular file: refusing to replace it", sums);
                return EXIT_BAD_INPUT;
            }
            unlink(sums);
        }
        *fd = open(sums, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    } else {
        *fd = open(sums, O_RDWR | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
        if (*fd < 0 && errno == ENOENT)
            return 0;
    }
    struct stat st;
    if (*fd >= 0 && (fstat(*fd, &st) != 0 || !S_ISREG(st.st_mode))) {
        close(*fd);
        *fd = -1;
        errno = EINVAL;
    }
    if (*fd < 0) {
        if (errno == ELOOP || errno == EINVAL) {
            cli_error("sweep: '%s' is not a regular file: refusing to write through it", sums);
            return EXIT_BAD_INPUT;
        }
        cli_error_io("sweep: cannot create '%s': %s", sums, strerror(errno));
        return EXIT_RUNTIME;
    }
    fcntl(*fd, F_SETFL, fcntl(*fd, F_GETFL) & ~O_NONBLOCK);
    return 0;
}

static int run_file(const vf_study *s, const sweep_run_options *o, const char *target,
                    const char *header, size_t hl, long c0, long c1)
{
    const size_t tl = strlen(target) + sizeof ".partial.sums";
    char *partial = malloc(tl), *sums = malloc(tl);
    int fd = -1, sfd = -1, fresh = 0, rc;
    if (!partial || !sums) {
        free(partial);
        free(sums);
        cli_error_io("sweep: out of memory");
        return EXIT_RUNTIME;
    }
    snprintf(partial, tl, "%s.partial", target);
    snprintf(sums, tl, "%s.partial.sums", target);
    const long L = s->chain_length;
    const unsigned long long id = vf_study_id(s);
    sink k = {-1, -1, partial, sums, id, sweep_file_seed(id), 0, partial};
    run_result r = {RUN_DONE, c1, 0, 0, 0};
    long start = c0;
    int complete = 0, start_fresh = 0;
    if ((rc = open_partial(partial, &fd, &fresh)) != 0)
        goto out;
    if ((rc = open_sums(sums, fresh, &sfd)) != 0)
        goto out;
    start_fresh = fresh;
    if (!fresh) {
        sweep_reader rr, sr;
        sweep_reader_fd(&rr, fd);
        sweep_reader_fd(&sr, sfd);
        sweep_scan sc;
        int e = 0;
        const int r = sweep_scan_partial(&rr, sfd >= 0 ? &sr : NULL, header, hl, id, c0, c1, L,
                                         &sc, &e);
        sweep_reader_free(&rr);
        sweep_reader_free(&sr);
        if (r != 0) {
            cli_error_io("sweep: cannot read '%s': %s", partial, strerror(e));
            rc = EXIT_RUNTIME;
            goto out;
        }
        if (!o->resume && (sc.state == SWEEP_SCAN_OTHER || sc.past_header)) {
            cli_error("sweep: '%s' exists (an interrupted run): continue it with --resume or "
                      "delete it and '%s'",
                      partial, sums);
            rc = EXIT_BAD_INPUT;
            goto out;
        }
        if (sc.state == SWEEP_SCAN_OTHER) {
            cli_error("sweep: refusing to resume: '%s' is not a partial run of this study (its "
                      "header differs: another study, grid, model, solver or vibroforce version)",
                      partial);
            rc = EXIT_BAD_INPUT;
            goto out;
        }
        if (sc.state == SWEEP_SCAN_FRESH || !sc.past_header) {
            start_fresh = 1; /* empty, a torn header or the header alone */
        } else {
            if (sc.damage[0])
                cli_warn("sweep: '%s': %s; recomputing from row %ld", partial, sc.damage,
                         (c0 + sc.chains) * L);
            if (ftruncate(fd, (off_t)sc.keep) != 0 || lseek(fd, 0, SEEK_END) < 0) {
                cli_error_io("sweep: cannot truncate '%s': %s", partial, strerror(errno));
                rc = EXIT_RUNTIME;
                goto out;
            }
            if (sfd < 0 && (rc = open_sums(sums, 1, &sfd)) != 0)
                goto out;
            if (ftruncate(sfd, (off_t)sc.chains * SWEEP_SUM_RECORD) != 0 ||
                lseek(sfd, 0, SEEK_END) < 0) {
                cli_error_io("sweep: cannot truncate '%s': %s", sums, strerror(errno));
                rc = EXIT_RUNTIME;
                goto out;
            }
            start = c0 + sc.chains;
            k.h = sc.h;
            complete = sc.complete;
            if (!o->quiet && isatty(2))
                fprintf(stderr, "resuming '%s' at row %ld of %ld\n", partial, start * L, c1 * L);
        }
    }
    if (start_fresh) {
        if (sfd < 0 && (rc = open_sums(sums, 1, &sfd)) != 0)
            goto out;
        if (ftruncate(fd, 0) != 0 || ftruncate(sfd, 0) != 0 || lseek(fd, 0, SEEK_SET) < 0 ||
            lseek(sfd, 0, SEEK_SET) < 0 || cli_write_all(fd, header, hl) != 0) {
            cli_error_io("sweep: writing '%s' failed: %s", partial, strerror(errno));
            rc = EXIT_RUNTIME;
            goto out;
        }
    }
    k.fd = fd;
    k.sums_fd = sfd;
    const double t0 = now_s();
    if (!complete && start < c1) {
        run_chains(s, start, c1, o->threads, !o->quiet && isatty(2), &k, &r);
        if (r.next_write > start)
            fresh = 0; /* rows to keep */
    }
    if (r.outcome == RUN_DONE) {
        char end[128];
        const size_t el = sweep_end_line(end, sizeof end, c0 * L, c1 * L - 1, k.h);
        if (cli_write_all(fd, end, el) != 0 || fsync(fd) != 0) {
            r.outcome = RUN_WRITE;
            k.err = errno;
            k.failed = partial;
        }
    } else if (fsync(fd) != 0 || fsync(sfd) != 0) {
        cli_warn("sweep: cannot sync '%s': %s", partial, strerror(errno));
    }
    if (r.outcome != RUN_DONE) {
        rc = report_stop(&r, &k, c0, c1, L, partial);
        goto out;
    }
    /* complete: the records go first, so that a crash before the rename
     * leaves a partial file that --resume finds complete by its end line */
    close(sfd);
    sfd = -1;
    unlink(sums);
    if (rename(partial, target) != 0) {
        cli_error_io("sweep: cannot rename '%s' to '%s': %s", partial, target, strerror(errno));
        rc = EXIT_RUNTIME;
        goto out;
    }
    cli_fsync_parent(target);
    if (close(fd) != 0) {
        fd = -1;
        cli_error_io("sweep: closing '%s' failed: %s", target, strerror(errno));
        rc = EXIT_RUNTIME;
        goto out;
    }
    fd = -1;
    if (!o->quiet && isatty(2))
        fprintf(stderr, "%ld rows in %.2f s -> %s\n", (c1 - start) * L, now_s() - t0, target);
    rc = 0;
out:
    /* a failure before any row: nothing to resume, nothing left behind */
    if (rc != 0 && fd >= 0 && fresh) {
        unlink(partial);
        if (sfd >= 0)
            unlink(sums);
    }
    if (fd >= 0)
        close(fd);
    if (sfd >= 0)
        close(sfd);
    free(partial);
    free(sums);
    return finish(&r, rc);
}

int sweep_run(const vf_study *s, const sweep_run_options *o)
{
    const long C = s->chains;
    const long c0 = C * (o->shard_i - 1) / o->shard_n, c1 = C * o->shard_i / o->shard_n;
    size_t hl;
    char *header = sweep_header_make(s, o->shard_i, o->shard_n, &hl);
    if (!header) {
        cli_error_io("sweep: out of memory");
        return EXIT_RUNTIME;
    }
    cli_target t;
    char err[PATH_MAX + 200];
    int rc = cli_target_resolve(o->out, &t, err, sizeof err);
    if (rc) {
        if (rc == EXIT_RUNTIME)
            cli_error_io("sweep: --out: %s", err);
        else
            cli_error("sweep: --out: %s", err);
    } else if (t.kind != CLI_TARGET_FILE && o->resume) {
        cli_error("sweep: --resume needs a file to continue, and '%s' is a stream", o->out);
        rc = EXIT_BAD_INPUT;
    } else if (t.kind != CLI_TARGET_FILE) {
        rc = run_stream(s, o, &t, header, hl, c0, c1);
    } else {
        rc = run_file(s, o, t.path, header, hl, c0, c1);
    }
    cli_target_free(&t);
    free(header);
    return rc;
}
