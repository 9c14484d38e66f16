/* atomic_file.c - see atomic_file.h. */
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int vf_fsync_parent(const char *path)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", path);
    const char *dir = dirname(buf);
    const int fd = open(dir, O_RDONLY | O_DIRECTORY);
    if (fd < 0)
        return -1;
    const int rc = fsync(fd);
    close(fd);
    return rc;
}

int vf_atomic_open(vf_atomic_file *af, const char *path, char *err, size_t n)
{
    af->f = NULL;
    if (snprintf(af->final_path, sizeof af->final_path, "%s", path) >=
            (int)sizeof af->final_path ||
        snprintf(af->tmp_path, sizeof af->tmp_path, "%s.tmp-XXXXXX", path) >=
            (int)sizeof af->tmp_path) {
        snprintf(err, n, "output path too long: '%s'", path);
        return -1;
    }
    const int fd = mkstemp(af->tmp_path);
    if (fd < 0) {
        snprintf(err, n, "cannot create output file '%s': %s", path, strerror(errno));
        return -1;
    }
    af->f = fdopen(fd, "w");
    if (!af->f) {
        snprintf(err, n, "cannot open output file '%s': %s", path, strerror(errno));
        close(fd);
        unlink(af->tmp_path);
        return -1;
    }
    fchmod(fd, 0644);
    return 0;
}

int vf_atomic_commit(vf_atomic_file *af, char *err, size_t n)
{
    FILE *f = af->f;
    af->f = NULL;
    if (!f)
        return -1;
    if (fflush(f) != 0 || fsync(fileno(f)) != 0 || ferror(f)) {
        snprintf(err, n, "cannot write '%s': %s", af->final_path, strerror(errno));
        fclose(f);
        unlink(af->tmp_path);
        return -1;
    }
    if (fclose(f) != 0) {
        snprintf(err, n, "cannot close '%s': %s", af->final_path, strerror(errno));
        unlink(af->tmp_path);
        return -1;
    }
    if (rename(af->tmp_path, af->final_path) != 0) {
        snprintf(err, n, "cannot rename to '%s': %s", af->final_path, strerror(errno));
        unlink(af->tmp_path);
        return -1;
    }
    vf_fsync_parent(af->final_path);
    return 0;
}

void vf_atomic_abort(vf_atomic_file *af)
{
    if (af->f) {
        fclose(af->f);
        af->f = NULL;
        unlink(af->tmp_path);
    }
}
