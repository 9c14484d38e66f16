/* solvers.h - the C interface of the adapters in solvers/: everything that
 * needs Ceres (C++) or NLopt is reached through these functions. No C++
 * type or exception crosses this line. Not installed. */
#ifndef VIBROFORCE_SOLVERS_H
#define VIBROFORCE_SOLVERS_H

#ifdef __cplusplus
extern "C" {
#endif

/* "2.1.0" */
const char *vf_ceres_version(void);
/* 1 if this Ceres was built with SuiteSparse (and it is linked) */
int vf_ceres_has_suitesparse(void);
/* 1 if the full ceres::Solver (the plugin, ceres_plugin.c) can be used:
 * eq 31's seven-unknown solve; otherwise that falls back to Brent */
int vf_ceres_available(void);

/* The 32 direction numbers of Sobol' dimension dim (0 <= dim <
 * VF_SOBOL_TABLE_DIM; NULL otherwise), v[k] for bit k of the Gray code
 * from the least significant, as 32-bit fractions (sobol_table.cc). */
#define VF_SOBOL_TABLE_DIM 64
#include <stdint.h>
const uint32_t *vf_sobol_directions(int dim);

#ifdef __cplusplus
}
#endif

#endif
