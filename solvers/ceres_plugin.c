/* ceres_plugin.c - the calls that need the full Ceres solver (lsq.h's
 * vf_ceres_solve, fit_lsq.h, solvers.h's vf_ceres_has_suitesparse), made
 * through the plugin's table (ceres_plugin.h).
 *
 * Built into the shared library (VF_CERES_PLUGIN), the table comes from
 * libvibroforce-ceres.so, loaded with dlopen on the first such call from
 * the folder of libvibroforce.so or its vibroforce/ subfolder; a program
 * that never fits or solves eq 31 never maps Ceres, SuiteSparse, BLAS or
 * glog, which is most of the start-up of a process (README, Speed). Where
 * the plugin cannot be loaded, vf_ceres_solve reports no convergence (the
 * speed for a force then falls back to Brent's method on the certified
 * force), vf_arrow_new fails with the loader's message and SuiteSparse
 * counts as unavailable. In the static library the table is linked in. */
#define _GNU_SOURCE
#include "ceres_plugin.h"

#include <stdio.h>
#include <string.h>

#include "solvers.h"

#ifdef VF_CERES_PLUGIN
#include <dlfcn.h>
#include <pthread.h>

static const vf_ceres_plugin *table;
static char load_error[512];
static pthread_once_t once = PTHREAD_ONCE_INIT;

static int try_dir(const char *dir, size_t dl, const char *sub)
{
    char path[4096];
    if ((size_t)snprintf(path, sizeof path, "%.*s%s%s", (int)dl, dir, sub, VF_CERES_PLUGIN_NAME) >=
        sizeof path)
        return 0;
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        if (!load_error[0] || strstr(load_error, "No such file"))
            snprintf(load_error, sizeof load_error, "%s", dlerror());
        return 0;
    }
    const vf_ceres_plugin *t = dlsym(h, VF_CERES_PLUGIN_SYMBOL);
    if (!t || t->abi != VF_CERES_PLUGIN_ABI) {
        snprintf(load_error, sizeof load_error, "%.400s: %s", path,
                 t ? "built for another version of libvibroforce" : "not the Ceres plugin");
        dlclose(h);
        return 0;
    }
    table = t;
    return 1;
}

static void load(void)
{
    Dl_info info;
    if (!dladdr((const void *)&table, &info) || !info.dli_fname) {
        snprintf(load_error, sizeof load_error, "cannot tell where libvibroforce is");
        return;
    }
    const char *slash = strrchr(info.dli_fname, '/');
    const char *dir = slash ? info.dli_fname : "./";
    const size_t dl = slash ? (size_t)(slash - info.dli_fname + 1) : 2;
    if (!try_dir(dir, dl, "vibroforce/"))
        try_dir(dir, dl, "");
}

static const vf_ceres_plugin *plugin(void)
{
    pthread_once(&once, load);
    return table;
}

static const char *plugin_error(void)
{
    return load_error[0] ? load_error : "not found";
}
#else
static const vf_ceres_plugin *plugin(void)
{
    return &vf_ceres_plugin_table;
}

static const char *plugin_error(void)
{
    return "";
}
#endif

void vf_ceres_solve(int n, vf_lsq_fn f, void *user, double *x, const vf_lsq_options *o,
                    vf_lsq_summary *out)
{
    const vf_ceres_plugin *t = plugin();
    if (t) {
        t->ceres_solve(n, f, user, x, o, out);
        return;
    }
    out->iterations = 0;
    out->initial_cost = out->final_cost = -1.0;
    out->converged = 0;
}

int vf_ceres_available(void)
{
    return plugin() != NULL;
}

int vf_ceres_has_suitesparse(void)
{
    const vf_ceres_plugin *t = plugin();
    return t ? t->has_suitesparse() : 0;
}

vf_arrow *vf_arrow_new(const vf_arrow_problem *pb, char *err, int err_size)
{
    const vf_ceres_plugin *t = plugin();
    if (t)
        return t->arrow_new(pb, err, err_size);
    if (err && err_size > 0)
        snprintf(err, (size_t)err_size, "the Ceres solver plugin %s cannot be loaded: %s",
                 VF_CERES_PLUGIN_NAME, plugin_error());
    return NULL;
}

void vf_arrow_free(vf_arrow *a)
{
    const vf_ceres_plugin *t = a ? plugin() : NULL;
    if (t)
        t->arrow_free(a);
}

void vf_arrow_solve(vf_arrow *a, const vf_arrow_options *o, vf_arrow_summary *out)
{
    plugin()->arrow_solve(a, o, out); /* a exists: the plugin is loaded */
}

int vf_arrow_covariance(vf_arrow *a, int threads, double *cov, char *err, int err_size)
{
    return plugin()->arrow_covariance(a, threads, cov, err, err_size);
}
