/* atomic_file.h - output files that appear only when complete: written
 * under a temporary name in the same folder, flushed, fsync'ed and renamed
 * over the final name. Not installed. */
#ifndef VIBROFORCE_ATOMIC_FILE_H
#define VIBROFORCE_ATOMIC_FILE_H

#include <stddef.h>
#include <stdio.h>

typedef struct vf_atomic_file {
    FILE *f;
    char final_path[4096];
    char tmp_path[4096];
} vf_atomic_file;

/* 0 on success; -1 with a message naming the path in err. */
int vf_atomic_open(vf_atomic_file *af, const char *path, char *err, size_t n);
/* flush, fsync, close, rename, fsync the folder. 0 or -1 with err. */
int vf_atomic_commit(vf_atomic_file *af, char *err, size_t n);
/* close and remove the temporary file; safe on a closed handle */
void vf_atomic_abort(vf_atomic_file *af);

/* fsync the folder that holds `path` (so a rename is durable). */
int vf_fsync_parent(const char *path);

#endif
