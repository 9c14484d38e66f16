/* fuzz_study.c - libFuzzer target: a study file, through the whole of
 * `vibroforce sweep --study FILE` (src/cli/cmd_sweep.c: INI, grid, solver,
 * design and model sections, vf_study_check) up to the run, which
 * stub_sweep_run.c replaces by a check of the header: every study the
 * command accepts must give a header that verify reads back to the same
 * study. The file is a memfd, rewritten for each input. */
#define _GNU_SOURCE
#include <getopt.h>
#include <stdint.h>
#include <stdio.h>
#include <sys/mman.h>
#include <unistd.h>

#include "../src/cli/cli.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int fd = -1;
    static char path[64];
    if (fd < 0) {
        fd = memfd_create("study.ini", 0);
        if (fd < 0)
            __builtin_trap();
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    }
    if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != (ssize_t)size)
        __builtin_trap();
    char *argv[] = {"sweep", "--study", path, "--out", "/nonexistent/fuzz.csv", "--quiet", NULL};
    optind = 0;
    cmd_sweep(6, argv);
    return 0;
}
