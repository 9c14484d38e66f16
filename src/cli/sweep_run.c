/* sweep_run.c - the study runner (sweep_run.h).
 *
 * Workers take continuation chains in increasing order from a shared
 * counter and compute each into a slot of a ring of WINDOW slots; the main
 * thread writes finished chains strictly in order, so the file is the same
 * for any number of threads and memory is bounded by the ring, not the
 * grid. Rows go to "<out>.partial", written out (write(2)) after every
 * chain: a SIGKILL loses at most the chains in flight. SIGINT / SIGTERM
 * stop the hand-out of chains, the chains in flight are finished and
 * written, and the partial file is fsync'ed and kept. --resume checks that
 * the partial file's header is this study's, cuts it back to the last
 * complete chain (a torn last row after a SIGKILL included) and carries
 * on; the finished file is renamed onto <out> only when complete.
 */
#include "sweep_run.h"

#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "out_file.h"

static volatile sig_atomic_t got_signal;

static void on_signal(int sig)
{
    got_signal = sig;
}

typedef struct {
    vf_text text;
    long chain; /* the chain whose rows are in text, -1 if none */
} slot;

typedef struct {
    const vf_study *s;
    long c0, c1;         /* chains of this shard */
    long next_take, next_write;
    int stop, failed;
    long window;
    slot *slots;
    pthread_mutex_t m;
    pthread_cond_t work, done;
} pool;

static void *worker(void *arg)
{
    pool *P = arg;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    if (!ws) {
        pthread_mutex_lock(&P->m);
        P->failed = P->stop = 1;
        pthread_cond_broadcast(&P->done);
        pthread_mutex_unlock(&P->m);
        return NULL;
    }
    pthread_mutex_lock(&P->m);
    for (;;) {
        while (!P->stop && P->next_take < P->c1 && P->next_take >= P->next_write + P->window)
            pthread_cond_wait(&P->work, &P->m);
        if (P->stop || P->next_take >= P->c1)
            break;
        const long c = P->next_take++;
        slot *sl = &P->slots[c % P->window];
        pthread_mutex_unlock(&P->m);
        sl->text.len = 0;
        const vf_status rc = vf_study_run_chain(P->s, c, ws, &sl->text);
        pthread_mutex_lock(&P->m);
        if (rc != VF_OK)
            P->failed = P->stop = 1;
        else
            sl->chain = c;
        pthread_cond_broadcast(&P->done);
    }
    pthread_mutex_unlock(&P->m);
    vf_steady_workspace_free(ws);
    return NULL;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Reads a partial file: its header must be `header`; returns the number
 * of complete rows and the byte offset where they end, -1 on mismatch. */
static long read_partial(const char *path, const char *header, long first_index,
                         long *end_offset, char *err, size_t n)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, n, "cannot open '%s': %s", path, strerror(errno));
        return -1;
    }
    const size_t hl = strlen(header);
    char *buf = malloc(hl + 1);
    const size_t got = buf ? fread(buf, 1, hl, f) : 0;
    if (!buf || got != hl || memcmp(buf, header, hl) != 0) {
        snprintf(err, n,
                 "refusing to resume: '%s' is not a partial run of this study (its header "
                 "differs: another study, grid, model, solver or vibroforce version)",
                 path);
        free(buf);
        fclose(f);
        return -1;
    }
    free(buf);
    long rows = 0, off = (long)hl, line_start = (long)hl, expect = first_index;
    char line[2048];
    size_t ll = 0;
    int c;
    while ((c = fgetc(f)) != EOF) {
        if (ll < sizeof line - 1)
            line[ll++] = (char)c;
        if (c == '\n') {
            line[ll] = '\0';
            if (strtol(line, NULL, 10) != expect) {
                snprintf(err, n, "refusing to resume: '%s' has row %ld where row %ld should be",
                         path, strtol(line, NULL, 10), expect);
                fclose(f);
                return -1;
            }
            ++expect;
            ++rows;
            off = line_start + (long)ll;
            line_start = off;
            ll = 0;
        }
    }
    fclose(f);
    *end_offset = off; /* a torn last row (no newline) is not counted */
    return rows;
}

int sweep_run(const vf_study *s, const sweep_run_options *o)
{
    const long C = s->chains;
    const long c0 = C * (o->shard_i - 1) / o->shard_n, c1 = C * o->shard_i / o->shard_n;
    char header[8192];
    size_t hl = vf_study_header(s, header, sizeof header);
    if (o->shard_n > 1) {
        /* the shard line goes just before the column line */
        char *cols = header + hl - 1;
        while (cols > header && cols[-1] != '\n')
            --cols;
        char tail[8192];
        memcpy(tail, cols, strlen(cols) + 1);
        snprintf(cols, sizeof header - (size_t)(cols - header),
                 SWEEP_SHARD_PREFIX "%ld/%ld, chains %ld..%ld, rows %ld..%ld\n%s", o->shard_i,
                 o->shard_n, c0, c1 - 1, c0 * s->chain_length, c1 * s->chain_length - 1, tail);
        hl = strlen(header);
    }
    char partial[4200], err[4600];
    snprintf(partial, sizeof partial, "%s.partial", o->out);

    long start = c0; /* first chain still to compute */
    FILE *f = NULL;
    struct stat stt;
    const int have_partial = stat(partial, &stt) == 0;
    if (have_partial && !o->resume) {
        cli_error("sweep: '%s' exists (an interrupted run): continue it with --resume or "
                  "delete it",
                  partial);
        return EXIT_BAD_INPUT;
    }
    if (have_partial) {
        long end_off;
        const long rows = read_partial(partial, header, c0 * s->chain_length, &end_off, err, sizeof err);
        if (rows < 0) {
            cli_error("sweep: %s", err);
            return EXIT_BAD_INPUT;
        }
        /* back to the last complete chain */
        const long chains_done = rows / s->chain_length;
        long keep = (long)hl;
        if (chains_done > 0) {
            /* find the byte offset after chains_done * chain_length rows */
            FILE *r = fopen(partial, "r");
            long seen = 0, pos = 0;
            int ch;
            while (r && (ch = fgetc(r)) != EOF) {
                ++pos;
                if (pos > (long)hl && ch == '\n' && ++seen == chains_done * s->chain_length)
                    break;
            }
            if (r)
                fclose(r);
            keep = pos;
        }
        (void)end_off;
        if (truncate(partial, keep) != 0) {
            cli_error("sweep: cannot truncate '%s': %s", partial, strerror(errno));
            return EXIT_RUNTIME;
        }
        start = c0 + chains_done;
        f = fopen(partial, "a");
        if (!o->quiet && isatty(2))
            fprintf(stderr, "resuming '%s' at row %ld of %ld\n", partial,
                    start * s->chain_length, c1 * s->chain_length);
    } else {
        f = fopen(partial, "w");
        if (f && fputs(header, f) == EOF) {
            fclose(f);
            f = NULL;
        }
    }
    if (!f) {
        cli_error("sweep: cannot create '%s': %s", partial, strerror(errno));
        return have_partial ? EXIT_RUNTIME : EXIT_BAD_INPUT;
    }
    fflush(f);

    pool P;
    memset(&P, 0, sizeof P);
    P.s = s;
    P.c0 = c0;
    P.c1 = c1;
    P.next_take = P.next_write = start;
    P.window = 4L * o->threads + 8;
    P.slots = calloc((size_t)P.window, sizeof *P.slots);
    if (!P.slots) {
        fclose(f);
        cli_error("sweep: out of memory");
        return EXIT_RUNTIME;
    }
    for (long i = 0; i < P.window; ++i)
        P.slots[i].chain = -1;
    pthread_mutex_init(&P.m, NULL);
    pthread_cond_init(&P.work, NULL);
    pthread_cond_init(&P.done, NULL);

    got_signal = 0;
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);

    pthread_t *th = calloc((size_t)o->threads, sizeof *th);
    int started = 0;
    for (int i = 0; th && i < o->threads; ++i)
        if (pthread_create(&th[i], NULL, worker, &P) == 0)
            ++started;
    const int progress = !o->quiet && isatty(2);
    const double t0 = now_s();
    double last = t0;
    int io_error = started == 0;
    const long total_rows = (c1 - start) * s->chain_length;

    pthread_mutex_lock(&P.m);
    while (P.next_write < c1 && !io_error) {
        slot *sl = &P.slots[P.next_write % P.window];
        if (sl->chain == P.next_write) {
            pthread_mutex_unlock(&P.m);
            /* written out now: a SIGKILL after this loses nothing of it */
            if (fwrite(sl->text.data, 1, sl->text.len, f) != sl->text.len || fflush(f) != 0)
                io_error = 1;
            pthread_mutex_lock(&P.m);
            sl->chain = -1;
            ++P.next_write;
            pthread_cond_broadcast(&P.work);
            continue;
        }
        if (got_signal && !P.stop) {
            P.stop = 1;
            pthread_cond_broadcast(&P.work);
        }
        if ((P.stop || P.failed) && P.next_write >= P.next_take)
            break; /* nothing in flight for this position: stop here */
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 100000000;
        if (ts.tv_nsec >= 1000000000) {
            ts.tv_sec += 1;
            ts.tv_nsec -= 1000000000;
        }
        pthread_cond_timedwait(&P.done, &P.m, &ts);
        const double t = now_s();
        if (progress && t - last > 0.25) {
            last = t;
            const long done_rows = (P.next_write - start) * s->chain_length;
            const double rate = done_rows / (t - t0);
            fprintf(stderr, "\r%ld/%ld points (%.1f%%), %.0f points/s, ETA %.0f s   ", done_rows,
                    total_rows, 100.0 * done_rows / (total_rows ? total_rows : 1), rate,
                    rate > 0 ? (total_rows - done_rows) / rate : 0.0);
        }
    }
    P.stop = 1;
    pthread_cond_broadcast(&P.work);
    pthread_mutex_unlock(&P.m);
    for (int i = 0; i < started; ++i)
        pthread_join(th[i], NULL);
    free(th);
    if (progress)
        fputs("\r\033[K", stderr);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);

    const int complete = P.next_write == c1 && !io_error && !P.failed;
    for (long i = 0; i < P.window; ++i)
        vf_text_free(&P.slots[i].text);
    free(P.slots);
    pthread_mutex_destroy(&P.m);
    pthread_cond_destroy(&P.work);
    pthread_cond_destroy(&P.done);

    if (fflush(f) != 0 || fsync(fileno(f)) != 0)
        io_error = 1;
    if (fclose(f) != 0)
        io_error = 1;
    if (io_error) {
        cli_error("sweep: writing '%s' failed: %s", partial, strerror(errno));
        return EXIT_RUNTIME;
    }
    if (P.failed) {
        cli_error("sweep: out of memory; '%s' holds the rows so far (--resume)", partial);
        return EXIT_RUNTIME;
    }
    if (!complete) {
        const int sig = got_signal;
        fprintf(stderr, "vibroforce: sweep interrupted by %s after %ld of %ld rows; "
                        "continue with --resume (rows are in '%s')\n",
                sig == SIGTERM ? "SIGTERM" : "SIGINT", (P.next_write - c0) * s->chain_length,
                (c1 - c0) * s->chain_length, partial);
        return sig == SIGTERM ? EXIT_SIGTERM : EXIT_SIGINT;
    }
    if (rename(partial, o->out) != 0) {
        cli_error("sweep: cannot rename '%s' to '%s': %s", partial, o->out, strerror(errno));
        return EXIT_RUNTIME;
    }
    cli_fsync_parent(o->out);
    if (!o->quiet && isatty(2))
        fprintf(stderr, "%ld rows in %.2f s -> %s\n", total_rows, now_s() - t0, o->out);
    return 0;
}
