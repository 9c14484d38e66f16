/* sweep_run.h - running a study to a CSV file: worker threads, rows in
 * index order, progress, interruption and resume, shards. */
#ifndef VIBROFORCE_SWEEP_RUN_H
#define VIBROFORCE_SWEEP_RUN_H

#include "../study_def.h" /* the command reads a study's fields */

typedef struct sweep_run_options {
    const char *out;   /* final file ("<out>.partial" until done), or "-",
                          a device or a pipe: written through */
    int threads;       /* >= 1 */
    int quiet;         /* no progress even on a terminal */
    int resume;        /* continue "<out>.partial" */
    long shard_i, shard_n; /* 1-based shard of n (1/1: the whole study) */
} sweep_run_options;

/* Returns the process exit code: 0 done, 2 bad input (message printed),
 * 1 an I/O failure, out of memory, or another run writing the same output,
 * 130 / 143 interrupted by SIGINT / SIGTERM with a resumable partial file
 * left behind (the files are sweep_file.h's). */
int sweep_run(const vf_study *s, const sweep_run_options *o);

#endif
