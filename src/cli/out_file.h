/* out_file.h - where the command writes, so that a write never damages a
 * file it did not create:
 *   - "-" is stdout, and a path that is a device, a pipe or a socket (or a
 *     link to one, or to our own stdout: /dev/stdout) is written through,
 *     as a stream;
 *   - a regular file or a new path is written under a temporary name
 *     created exclusively next to it and renamed over it when complete
 *     (for a symbolic link: next to its target, which is replaced, the
 *     link stays); an interrupted command removes its temporary file;
 *   - a folder, a block device, a link to nothing, an empty path and a
 *     file that is one of the run's inputs are refused before any work.
 * Inputs (INI files, merge parts) are recorded as they are opened so that
 * an output can be checked against them. */
#ifndef VIBROFORCE_OUT_FILE_H
#define VIBROFORCE_OUT_FILE_H

#include <stddef.h>
#include <stdio.h>
#include <sys/stat.h>

/* Opens an input file for reading: a regular file only (a folder, a
 * device, a pipe or a socket is refused without waiting on it), recorded
 * as an input. `what` names it in messages ("params file"). Returns the
 * descriptor (*st filled), or -1 with the message in err and *kind 1 for
 * a file that cannot be opened or read (an I/O failure) or 2 for one that
 * is not a regular file (bad input). */
int cli_input_open(const char *what, const char *path, struct stat *st, int *kind, char *err,
                   size_t n);

/* Remembers an input file (by device and inode) and its name. */
void cli_input_note(const struct stat *st, const char *path);
/* The name of the input that is the same file as st, NULL if none. */
const char *cli_input_clash(const struct stat *st);

typedef enum { CLI_TARGET_FILE = 0, CLI_TARGET_STREAM, CLI_TARGET_STDOUT } cli_target_kind;

typedef struct cli_target {
    cli_target_kind kind;
    char *path; /* FILE: the regular file to create or replace (a link
                   resolved); STREAM: the path to open; STDOUT: NULL */
} cli_target;

/* Classifies `path` as above. 0, or the exit code (2 bad input, 1 I/O)
 * with a message naming the path in err. */
int cli_target_resolve(const char *path, cli_target *t, char *err, size_t n);
void cli_target_free(cli_target *t);

/* An output being written: f is where the bytes go. */
typedef struct cli_out {
    FILE *f;
    cli_target t;
    char *tmp; /* FILE: the temporary file, renamed onto t.path at commit */
} cli_out;

/* Resolves and opens `path` (a temporary file for a regular file). 0 or
 * the exit code with a message in err. */
int cli_out_open(cli_out *o, const char *path, char *err, size_t n);
/* cli_out_open for a command's --out FILE written as it runs (a trace):
 * the error reported as "CMD: --out: ..." and the exit code returned, or
 * 0; with --out - the trace has stdout and the command's own output moves
 * to stderr. */
int cli_out_open_trace(cli_out *o, const char *cmd, const char *path);
/* Flushes, syncs and closes; a file is renamed over its target. 0, or 1
 * with the message in err (the temporary file is removed). */
int cli_out_commit(cli_out *o, char *err, size_t n);
/* Closes and removes the temporary file; safe on a closed output. */
void cli_out_abort(cli_out *o);

/* Sets up removal of `tmp` if SIGINT, SIGTERM or SIGHUP ends the run
 * (one path at a time; NULL to forget it). */
void cli_out_cleanup_on_signal(const char *tmp);

/* write(2) of all n bytes; 0 or -1 with errno. */
int cli_write_all(int fd, const void *p, size_t n);
/* fsync the folder that holds `path` (so that a rename is durable). */
int cli_fsync_parent(const char *path);

/* 0 if `s` may go into a line of a file the tool writes: shorter than max
 * bytes and free of control characters. Otherwise -1 and why. */
int cli_text_check(const char *s, size_t max, char *why, size_t n);

#endif
