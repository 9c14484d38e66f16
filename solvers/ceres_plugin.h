/* ceres_plugin.h - the table of functions the Ceres plugin
 * (libvibroforce-ceres.so: ceres_full.cc, ceres_fit.cc) exports and
 * ceres_plugin.c calls through. Not installed.
 *
 * The shared library loads the plugin with dlopen on the first call that
 * needs it (solvers.h, lsq.h's vf_ceres_solve, fit_lsq.h), from the folder
 * of libvibroforce.so itself or its vibroforce/ subfolder (the installed
 * layout); the static library links the same table directly. */
#ifndef VIBROFORCE_CERES_PLUGIN_H
#define VIBROFORCE_CERES_PLUGIN_H

#include "fit_lsq.h"
#include "lsq.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VF_CERES_PLUGIN_ABI 1
#define VF_CERES_PLUGIN_SYMBOL "vf_ceres_plugin_table"
#define VF_CERES_PLUGIN_NAME "libvibroforce-ceres.so"
#define VF_PLUGIN_EXPORT __attribute__((visibility("default")))

typedef struct vf_ceres_plugin {
    int abi;
    void (*ceres_solve)(int n, vf_lsq_fn f, void *user, double *x, const vf_lsq_options *o,
                        vf_lsq_summary *out);
    int (*has_suitesparse)(void);
    vf_arrow *(*arrow_new)(const vf_arrow_problem *pb, char *err, int err_size);
    void (*arrow_free)(vf_arrow *a);
    void (*arrow_solve)(vf_arrow *a, const vf_arrow_options *o, vf_arrow_summary *out);
    int (*arrow_covariance)(vf_arrow *a, int threads, double *cov, char *err, int err_size);
} vf_ceres_plugin;

/* ceres_fit.cc's entry points, gathered by the table */
vf_arrow *vf_ceres_arrow_new(const vf_arrow_problem *pb, char *err, int err_size);
void vf_ceres_arrow_free(vf_arrow *a);
void vf_ceres_arrow_solve(vf_arrow *a, const vf_arrow_options *o, vf_arrow_summary *out);
int vf_ceres_arrow_covariance(vf_arrow *a, int threads, double *cov, char *err, int err_size);

extern const vf_ceres_plugin vf_ceres_plugin_table;

#ifdef __cplusplus
}
#endif

#endif
