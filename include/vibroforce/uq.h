/* uq.h - uncertainty on the model parameters (docs/model.md section 9):
 * distributions, the samples drawn from them (scrambled Sobol' points or
 * plain Monte Carlo, each point computable on its own from the seed and its
 * index, so a run gives the same samples on any number of threads), the
 * statistics of a sample (Wilson interval, quantiles), Sobol' sensitivity
 * indices (Saltelli sampling, Saltelli-2010 first-order and Jansen total
 * estimators, bootstrap intervals) and Morris elementary effects.
 *
 * Everything here is a pure function of its arguments; nothing allocates
 * except vf_sobol_indices (its bootstrap) and nothing prints.
 */
#ifndef VIBROFORCE_UQ_H
#define VIBROFORCE_UQ_H

#include <stddef.h>
#include <stdint.h>

#include "vibroforce/export.h"
#include "vibroforce/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- distributions ------------------------------------------------------ */

typedef enum vf_dist_kind {
    VF_DIST_NORMAL = 0,   /* normal:MEAN:SD, SD > 0 */
    VF_DIST_TRUNCNORMAL,  /* truncnormal:MEAN:SD:LO:HI, SD > 0, LO < HI */
    VF_DIST_UNIFORM,      /* uniform:LO:HI, LO < HI */
    VF_DIST_LOGNORMAL,    /* lognormal:MEDIAN:GSD, MEDIAN > 0, GSD > 1 (geometric SD) */
    VF_DIST_TRIANGULAR,   /* triangular:LO:MODE:HI, LO < HI, LO <= MODE <= HI */
    VF_DIST_COUNT
} vf_dist_kind;

typedef struct vf_dist {
    vf_dist_kind kind;
    double a, b, c, d; /* the numbers of the spec in its order */
} vf_dist;

/* Parses "KIND:A:B..." (the syntax of flags and of [uncertain] keys).
 * VF_ERR_INVALID_INPUT with what is wrong in *err (status.h): an unknown
 * kind, a field that is not a number, SD <= 0, LO >= HI, a mode outside
 * [LO, HI], .... */
VF_API vf_status vf_dist_parse(const char *spec, vf_dist *d, vf_error *err);
/* The spec again, with 17 significant digits (reads back to the same d). */
VF_API void vf_dist_format(const vf_dist *d, char *buf, size_t n);
/* The quantile (inverse CDF) at u in (0, 1). */
VF_API double vf_dist_quantile(const vf_dist *d, double u);
/* Mean and standard deviation, exact. */
VF_API double vf_dist_mean(const vf_dist *d);
VF_API double vf_dist_sd(const vf_dist *d);

/* Standard normal CDF and its inverse (to about 1e-15 relative). */
VF_API double vf_normal_cdf(double x);
VF_API double vf_normal_quantile(double u);

/* ---- a set of uncertain inputs ----------------------------------------- */

#define VF_UQ_MAX_DIM 16

/* d uncertain inputs, each identified by the caller's id (a study axis id
 * in vibroforce: a model field or a friction shorthand). The first nind
 * are independent with their own distribution; the next nmvn are jointly
 * normal with mean mvn_mean and the lower Cholesky factor mvn_chol of
 * their covariance (row-major nmvn x nmvn). A point u in (0, 1)^d becomes
 * values x by each marginal's quantile, and for the normal block
 * x = mean + L z with z_i = Phi^-1(u_i). */
typedef struct vf_uq_set {
    int nind, nmvn;
    int id[VF_UQ_MAX_DIM];
    vf_dist dist[VF_UQ_MAX_DIM];
    double mvn_mean[VF_UQ_MAX_DIM];
    double mvn_chol[VF_UQ_MAX_DIM * VF_UQ_MAX_DIM];
} vf_uq_set;

static inline int vf_uq_dim(const vf_uq_set *s) { return s->nind + s->nmvn; }

/* The normal block from a covariance (row-major k x k, symmetric):
 * VF_ERR_INVALID_INPUT with why in *err if it is not symmetric or not
 * positive definite (Cholesky), or k + nind > VF_UQ_MAX_DIM. */
VF_API vf_status vf_uq_set_mvn(vf_uq_set *s, int k, const int *ids, const double *mean,
                               const double *cov, vf_error *err);
/* Values x[0..d-1] (in the order of s->id) of the point u. */
VF_API void vf_uq_transform(const vf_uq_set *s, const double *u, double *x);

/* ---- samples ------------------------------------------------------------- */

typedef enum vf_sampling {
    VF_SAMPLING_SOBOL = 0, /* Owen-scrambled Sobol' points (Joe-Kuo direction numbers) */
    VF_SAMPLING_MC         /* independent uniform numbers (a counter-based generator) */
} vf_sampling;

#define VF_SOBOL_MAX_DIM 64

/* Point `index` (0-based, < 2^32) of the unscrambled Sobol' sequence in
 * `dim` <= VF_SOBOL_MAX_DIM dimensions, as 32-bit integers (the point is
 * x / 2^32). Dimension 0 is van der Corput's, the others use Joe and
 * Kuo's new-joe-kuo-6.21201 direction numbers. */
VF_API void vf_sobol_point_u32(uint32_t index, int dim, uint32_t *x);

/* Point `index` in (0, 1)^dim: for VF_SAMPLING_SOBOL the Sobol' point
 * with each coordinate scrambled by a nested uniform (Owen) scramble keyed
 * by seed and dimension (hash-based, after Burley 2020), which keeps the
 * net structure: the first 2^m points fill every elementary interval the
 * unscrambled ones do. For VF_SAMPLING_MC independent uniform numbers
 * keyed by seed, index and dimension. Coordinates have 52 bits (Sobol':
 * the 32 of the scrambled point and 20 uniform ones below them), never 0
 * or 1. */
VF_API void vf_sample_point(vf_sampling how, uint64_t seed, uint64_t index, int dim, double *u);

/* ---- statistics ----------------------------------------------------------- */

/* The 95 % (z = 1.959963984540054) Wilson score interval of k successes
 * in n trials. */
VF_API void vf_wilson_interval(long k, long n, double z, double *lo, double *hi);
/* The p-quantile of sorted x[0..n-1], linear between order statistics
 * (Hyndman-Fan type 7, R's and numpy's default); NaN if n == 0. */
VF_API double vf_quantile_sorted(const double *x, long n, double p);

/* ---- Sobol' indices ---------------------------------------------------- */

/* Saltelli's design: for j < N, A_j = the first d coordinates of point j
 * of a 2d-dimensional sequence, B_j the next d, and AB_j^(i) = A_j with
 * coordinate i from B_j. f values: fA[j], fB[j], fAB[i * N + j]; a NaN
 * anywhere in row j drops that row (every estimator uses the same rows).
 *   first order  S_i  = mean(fB (fAB_i - fA)) / V      (Saltelli et al. 2010)
 *   total        ST_i = mean((fA - fAB_i)^2) / (2 V)   (Jansen 1999)
 * with V the variance of fA and fB together. Intervals: percentile
 * bootstrap over rows (nboot resamples, keyed by seed) at `level`. */
typedef struct vf_sobol_index {
    double first, first_lo, first_hi;
    double total, total_lo, total_hi;
} vf_sobol_index;

typedef struct vf_sobol_result {
    int d;
    long rows_used;      /* rows without a NaN */
    double mean, variance;
    vf_sobol_index index[VF_UQ_MAX_DIM];
} vf_sobol_result;

/* VF_ERR_INVALID_INPUT if d or N is out of range or fewer than 2 rows are
 * usable or the variance is 0 (every index then undefined: NaN), VF_ERR_NO_MEMORY. */
VF_API vf_status vf_sobol_indices(int d, long N, const double *fA, const double *fB,
                           const double *fAB, int nboot, uint64_t seed, double level,
                           vf_sobol_result *out);

/* ---- Morris elementary effects ----------------------------------------- */

/* Trajectory t (of r, keyed by seed) of Morris's design on a 4-level grid
 * in (0, 1)^d: levels 1/8, 3/8, 5/8, 7/8 and the step Delta = 1/2. Fills
 * u[(d + 1) * d] (point k at u + k d) and moved[d]: step k (from point k
 * to k + 1) changes coordinate moved[k] by sign[k] * Delta. */
VF_API void vf_morris_trajectory(int d, uint64_t seed, long t, double *u, int *moved, int *sign);

typedef struct vf_morris_index {
    double mu, mu_star, sigma; /* of the elementary effects, per unit of u */
    long effects;              /* trajectories with both ends finite */
} vf_morris_index;

/* From the values f[t * (d + 1) + k] of r trajectories: the elementary
 * effect of step k is (f_{k+1} - f_k) / (sign Delta). A NaN skips that
 * step only. */
VF_API void vf_morris_effects(int d, long r, uint64_t seed, const double *f, vf_morris_index *out);

#ifdef __cplusplus
}
#endif

#endif
