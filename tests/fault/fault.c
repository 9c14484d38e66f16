/* fault.c - faults on demand for the shell tests, loaded with LD_PRELOAD
 * into the vibroforce command; VF_FAULT says which:
 *   stall:C     chain C never returns (a solve that hangs)
 *   nomem:C     chain C runs out of memory
 *   alter:C     chain C's first row comes out with one digit changed (a
 *               wrong computation, which its checksum cannot see)
 *   nothreads   no worker thread can be started
 * It interposes vf_study_run_chain (called from the command into the
 * shared library) and pthread_create; without VF_FAULT both pass through. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "vibroforce/study.h"

/* 1 if VF_FAULT is "kind" or "kind:N" (N in *arg) */
static int fault(const char *kind, long *arg)
{
    const char *f = getenv("VF_FAULT");
    const size_t l = strlen(kind);
    if (!f || strncmp(f, kind, l) != 0 || (f[l] != '\0' && f[l] != ':'))
        return 0;
    if (arg)
        *arg = f[l] == ':' ? strtol(f + l + 1, NULL, 10) : -1;
    return 1;
}

typedef vf_status (*run_chain_fn)(const vf_study *, long, vf_steady_workspace *, vf_text *);
typedef int (*create_fn)(pthread_t *, const pthread_attr_t *, void *(*)(void *), void *);

vf_status vf_study_run_chain(const vf_study *s, long c, vf_steady_workspace *ws, vf_text *out)
{
    run_chain_fn real;
    *(void **)&real = dlsym(RTLD_NEXT, "vf_study_run_chain");
    long fc;
    if (fault("stall", &fc) && c == fc)
        for (;;)
            pause();
    if (fault("nomem", &fc) && c == fc)
        return VF_ERR_NO_MEMORY;
    const size_t before = out->len;
    const vf_status rc = real(s, c, ws, out);
    if (rc == VF_OK && fault("alter", &fc) && c == fc) {
        /* the first digit of the row's second field */
        char *p = memchr(out->data + before, ',', out->len - before);
        if (p && p[1] >= '0' && p[1] <= '9')
            p[1] = p[1] == '9' ? '1' : (char)(p[1] + 1);
    }
    return rc;
}

int pthread_create(pthread_t *t, const pthread_attr_t *a, void *(*fn)(void *), void *arg)
{
    create_fn real;
    *(void **)&real = dlsym(RTLD_NEXT, "pthread_create");
    if (fault("nothreads", NULL))
        return EAGAIN;
    return real(t, a, fn, arg);
}
