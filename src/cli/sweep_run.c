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

/* The pool for chains start..c1-1 and the threads' handles in *th_out; NULL if out of memory. */
static pool *pool_new(const vf_study *s, unsigned long long id, long start, long c1,
                      int threads, pthread_t **th_out)
{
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
        return NULL;
    }
    P->s = s;
    P->id = id;
    P->c1 = c1;
    P->next_take = P->next_write = start;
    pthread_mutex_init(&P->m, NULL);
    pthread_cond_init(&P->work, NULL);
    pthread_cond_init(&P->done, NULL);
    *th_out = th;
    return P;
}

/* Joins the workers, then frees the pool, its slots and the threads' handles. */
static void pool_free(pool *P, pthread_t *th, int started)
{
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

/* Clears the signal flags and catches SIGINT and SIGTERM, keeping the old actions. */
static void catch_signals(struct sigaction *old_int, struct sigaction *old_term)
{
    got_signal = signal_count = 0;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, old_int);
    sigaction(SIGTERM, &sa, old_term);
}

/* Starts up to `threads` workers; how many started (the first failure's error in *thread_err). */
static int start_workers(pool *P, pthread_t *th, int threads, int *thread_err)
{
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
        *thread_err = e;
        break;
    }
    return started;
}

/* The progress line on stderr: rows written of total_rows, the rate and the ETA. */
static void show_progress(long done_rows, long total_rows, double t, double t0)
{
    const double rate = done_rows / (t - t0);
    fprintf(stderr, "\r%ld/%ld points (%.1f%%), %.0f points/s, ETA %.0f s   ", done_rows,
            total_rows, 100.0 * done_rows / (total_rows ? total_rows : 1), rate,
            rate > 0 ? (total_rows - done_rows) / rate : 0.0);
}

/* Writes finished chains in order until done or stopped; ends with P->m held; 1: a write failed */
static int write_chains(pool *P, const vf_study *s, sink *k, long start, int started,
                        int progress, double *deadline)
{
    const long c1 = P->c1;
    const double t0 = now_s();
    double last = t0;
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
        if (P->stop && *deadline == 0.0)
            *deadline = t + GRACE_S;
        if (P->stop && P->next_write >= P->next_take)
            break; /* nothing in flight at this position */
        if (P->stop && (signal_count >= 2 || t >= *deadline))
            break; /* the chains in flight had their time */
        wait_a_little(P);
        if (progress && t - last > 0.25) {
            last = t;
            show_progress((P->next_write - start) * s->chain_length, total_rows, t, t0);
        }
    }
    return write_failed;
}

/* Stops the hand-out and waits (P->m held) for the workers until deadline; 1 if one still runs */
static int stop_workers(pool *P, double deadline)
{
    P->stop = 1;
    pthread_cond_broadcast(&P->work);
    /* the workers have nothing left to take; one inside a chain gets until
     * the deadline */
    if (deadline == 0.0)
        deadline = now_s() + GRACE_S;
    while (P->running > 0 && signal_count < 2 && now_s() < deadline)
        wait_a_little(P);
    return P->running > 0;
}

/* How a run ended (RUN_*), from what the writer and the workers saw. */
static int run_outcome(int started, int write_failed, int all_written, int failed)
{
    if (started == 0)
        return RUN_THREADS;
    else if (write_failed)
        return RUN_WRITE;
    else if (all_written)
        return RUN_DONE;
    else if (failed)
        return RUN_NOMEM;
    else if (got_signal)
        return RUN_SIGNAL;
    else
        return RUN_STOPPED;
}

/* Computes chains start..c1-1 into k in order; see the top of the file. */
static void run_chains(const vf_study *s, long start, long c1, int threads, int progress,
                       sink *k, run_result *res)
{
    memset(res, 0, sizeof *res);
    res->next_write = start;
    pthread_t *th = NULL;
    pool *P = pool_new(s, k->id, start, c1, threads, &th);
    if (!P) {
        res->outcome = RUN_NOMEM;
        return;
    }

    struct sigaction old_int, old_term;
    catch_signals(&old_int, &old_term);

    const int started = start_workers(P, th, threads, &res->thread_err);
    if (started > 0 && started < threads && progress)
        cli_warn("sweep: %d of %d worker threads started (%s)", started, threads,
                 strerror(res->thread_err));
    double deadline = 0.0;
    const int write_failed = write_chains(P, s, k, start, started, progress, &deadline);
    res->stuck = stop_workers(P, deadline);
    res->next_write = P->next_write;
    const int failed = P->failed;
    pthread_mutex_unlock(&P->m);
    if (progress)
        fputs("\r\033[K", stderr);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    res->sig = got_signal;
    res->outcome = run_outcome(started, write_failed, res->next_write == c1, failed);
    if (res->stuck)
        return; /* P, th and the study stay in use by the stuck workers */
    pool_free(P, th, started);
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

/* A run to a file, shared by run_file's steps: the study and options, the
 * two file names and descriptors, and where the run stands. */
typedef struct {
    const vf_study *s;
    const sweep_run_options *o;
    const char *target, *header;
    size_t hl;
    long c0, c1, L;
    unsigned long long id;
    char *partial, *sums; /* "<target>.partial", "<target>.partial.sums" */
    int fd, sfd;          /* -1 when not open */
    int fresh;            /* the partial file was created by this run and holds no rows */
    int start_fresh;      /* the partial file is to be started over from its header */
    int complete;         /* the partial file already holds every chain */
    long start;           /* the first chain to compute */
    double t0;            /* when the computing began */
    sink k;
    run_result r;
} file_run;

/* Allocates F's partial and records file names; 0, or the exit code after the message. */
static int file_names(file_run *F)
{
    const size_t tl = strlen(F->target) + sizeof ".partial.sums";
    F->partial = malloc(tl);
    F->sums = malloc(tl);
    if (!F->partial || !F->sums) {
        free(F->partial);
        free(F->sums);
        cli_error_io("sweep: out of memory");
        return EXIT_RUNTIME;
    }
    snprintf(F->partial, tl, "%s.partial", F->target);
    snprintf(F->sums, tl, "%s.partial.sums", F->target);
    return 0;
}

/* Resumes after the chains sc keeps: truncates both files there; 0 or the exit code. */
static int file_keep_chains(file_run *F, const sweep_scan *sc)
{
    int rc;
    if (sc->damage[0])
        cli_warn("sweep: '%s': %s; recomputing from row %ld", F->partial, sc->damage,
                 (F->c0 + sc->chains) * F->L);
    if (ftruncate(F->fd, (off_t)sc->keep) != 0 || lseek(F->fd, 0, SEEK_END) < 0) {
        cli_error_io("sweep: cannot truncate '%s': %s", F->partial, strerror(errno));
        return EXIT_RUNTIME;
    }
    if (F->sfd < 0 && (rc = open_sums(F->sums, 1, &F->sfd)) != 0)
        return rc;
    if (ftruncate(F->sfd, (off_t)sc->chains * SWEEP_SUM_RECORD) != 0 ||
        lseek(F->sfd, 0, SEEK_END) < 0) {
        cli_error_io("sweep: cannot truncate '%s': %s", F->sums, strerror(errno));
        return EXIT_RUNTIME;
    }
    F->start = F->c0 + sc->chains;
    F->k.h = sc->h;
    F->complete = sc->complete;
    if (!F->o->quiet && isatty(2))
        fprintf(stderr, "resuming '%s' at row %ld of %ld\n", F->partial, F->start * F->L,
                F->c1 * F->L);
    return 0;
}

/* Scans the partial file found: refuses it, keeps its chains or starts over; 0 or exit code */
static int file_resume(file_run *F)
{
    sweep_reader rr, sr;
    sweep_reader_fd(&rr, F->fd);
    sweep_reader_fd(&sr, F->sfd);
    sweep_scan sc;
    int e = 0;
    const int r = sweep_scan_partial(&rr, F->sfd >= 0 ? &sr : NULL, F->header, F->hl, F->id,
                                     F->c0, F->c1, F->L, &sc, &e);
    sweep_reader_free(&rr);
    sweep_reader_free(&sr);
    if (r != 0) {
        cli_error_io("sweep: cannot read '%s': %s", F->partial, strerror(e));
        return EXIT_RUNTIME;
    }
    if (!F->o->resume && (sc.state == SWEEP_SCAN_OTHER || sc.past_header)) {
        cli_error("sweep: '%s' exists (an interrupted run): continue it with --resume or "
                  "delete it and '%s'",
                  F->partial, F->sums);
        return EXIT_BAD_INPUT;
    }
    if (sc.state == SWEEP_SCAN_OTHER) {
        cli_error("sweep: refusing to resume: '%s' is not a partial run of this study (its "
                  "header differs: another study, grid, model, solver or vibroforce version)",
                  F->partial);
        return EXIT_BAD_INPUT;
    }
    if (sc.state == SWEEP_SCAN_FRESH || !sc.past_header) {
        F->start_fresh = 1; /* empty, a torn header or the header alone */
        return 0;
    }
    return file_keep_chains(F, &sc);
}

/* Empties both files and writes the header into the partial file; 0 or the exit code. */
static int file_start_over(file_run *F)
{
    int rc;
    if (F->sfd < 0 && (rc = open_sums(F->sums, 1, &F->sfd)) != 0)
        return rc;
    if (ftruncate(F->fd, 0) != 0 || ftruncate(F->sfd, 0) != 0 || lseek(F->fd, 0, SEEK_SET) < 0 ||
        lseek(F->sfd, 0, SEEK_SET) < 0 || cli_write_all(F->fd, F->header, F->hl) != 0) {
        cli_error_io("sweep: writing '%s' failed: %s", F->partial, strerror(errno));
        return EXIT_RUNTIME;
    }
    return 0;
}

/* Opens and locks the partial file and the records, resumes or starts over; 0 or exit code */
static int file_open(file_run *F)
{
    int rc;
    if ((rc = open_partial(F->partial, &F->fd, &F->fresh)) != 0)
        return rc;
    if ((rc = open_sums(F->sums, F->fresh, &F->sfd)) != 0)
        return rc;
    F->start_fresh = F->fresh;
    if (!F->fresh && (rc = file_resume(F)) != 0)
        return rc;
    if (F->start_fresh && (rc = file_start_over(F)) != 0)
        return rc;
    return 0;
}

/* Computes the chains left, then appends the end line and syncs (or, if stopped, syncs both) */
static void file_compute(file_run *F)
{
    F->k.fd = F->fd;
    F->k.sums_fd = F->sfd;
    F->t0 = now_s();
    if (!F->complete && F->start < F->c1) {
        run_chains(F->s, F->start, F->c1, F->o->threads, !F->o->quiet && isatty(2), &F->k,
                   &F->r);
        if (F->r.next_write > F->start)
            F->fresh = 0; /* rows to keep */
    }
    if (F->r.outcome == RUN_DONE) {
        char end[128];
        const size_t el = sweep_end_line(end, sizeof end, F->c0 * F->L, F->c1 * F->L - 1, F->k.h);
        if (cli_write_all(F->fd, end, el) != 0 || fsync(F->fd) != 0) {
            F->r.outcome = RUN_WRITE;
            F->k.err = errno;
            F->k.failed = F->partial;
        }
    } else if (fsync(F->fd) != 0 || fsync(F->sfd) != 0) {
        cli_warn("sweep: cannot sync '%s': %s", F->partial, strerror(errno));
    }
}

/* Commits a complete run: drops the records, renames onto the target, syncs; 0 or exit code */
static int file_commit(file_run *F)
{
    /* complete: the records go first, so that a crash before the rename
     * leaves a partial file that --resume finds complete by its end line */
    close(F->sfd);
    F->sfd = -1;
    unlink(F->sums);
    if (rename(F->partial, F->target) != 0) {
        cli_error_io("sweep: cannot rename '%s' to '%s': %s", F->partial, F->target,
                     strerror(errno));
        return EXIT_RUNTIME;
    }
    cli_fsync_parent(F->target);
    if (close(F->fd) != 0) {
        F->fd = -1;
        cli_error_io("sweep: closing '%s' failed: %s", F->target, strerror(errno));
        return EXIT_RUNTIME;
    }
    F->fd = -1;
    if (!F->o->quiet && isatty(2))
        fprintf(stderr, "%ld rows in %.2f s -> %s\n", (F->c1 - F->start) * F->L, now_s() - F->t0,
                F->target);
    return 0;
}

/* Closes what is open and frees the names; after a failure before any row, removes the files. */
static void file_close(file_run *F, int rc)
{
    /* a failure before any row: nothing to resume, nothing left behind */
    if (rc != 0 && F->fd >= 0 && F->fresh) {
        unlink(F->partial);
        if (F->sfd >= 0)
            unlink(F->sums);
    }
    if (F->fd >= 0)
        close(F->fd);
    if (F->sfd >= 0)
        close(F->sfd);
    free(F->partial);
    free(F->sums);
}

/* Runs chains c0..c1-1 to `target` by way of its partial file; see the top of the file. */
static int run_file(const vf_study *s, const sweep_run_options *o, const char *target,
                    const char *header, size_t hl, long c0, long c1)
{
    file_run F = {.s = s, .o = o, .target = target, .header = header, .hl = hl,
                  .c0 = c0, .c1 = c1, .L = s->chain_length, .id = vf_study_id(s),
                  .fd = -1, .sfd = -1};
    if (file_names(&F) != 0)
        return EXIT_RUNTIME;
    F.k = (sink){-1, -1, F.partial, F.sums, F.id, sweep_file_seed(F.id), 0, F.partial};
    F.r = (run_result){RUN_DONE, c1, 0, 0, 0};
    F.start = c0;
    int rc = file_open(&F);
    if (rc == 0) {
        file_compute(&F);
        if (F.r.outcome != RUN_DONE)
            rc = report_stop(&F.r, &F.k, c0, c1, F.L, F.partial);
        else
            rc = file_commit(&F);
    }
    file_close(&F, rc);
    return finish(&F.r, rc);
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
