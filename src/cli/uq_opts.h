/* uq_opts.h - the uncertain inputs of `vibroforce uq` and `design --robust`
 * (docs/model.md section 9): a distribution in place of a model flag's
 * number (--mu uniform:0.45:0.55), the same as a key of a study file's
 * [uncertain] section (mu = uniform:0.45:0.55), or --covariance FILE, the
 * jointly normal parameters that `vibroforce fit` writes in its ';@fit'
 * lines; and the samples they give, as the points of a study (study.h). */
#ifndef VIBROFORCE_UQ_OPTS_H
#define VIBROFORCE_UQ_OPTS_H

#include <stddef.h>
#include <stdint.h>

#include "vibroforce/study.h"
#include "vibroforce/uq.h"

typedef struct uq_inputs {
    unsigned allowed;                  /* VF_PARAM_BIT mask of the fields that may be uncertain */
    const char *why_not;               /* why the others may not be, for messages */
    vf_uq_set set;                     /* filled by uq_inputs_finish */
    int n;                             /* independent inputs so far */
    int axis[VF_UQ_MAX_DIM];
    vf_dist dist[VF_UQ_MAX_DIM];
    char origin[VF_UQ_MAX_DIM][300];
    const char *cov_path;
} uq_inputs;

void uq_inputs_init(uq_inputs *u, unsigned allowed, const char *why_not);
/* 1 if arg of a model flag is a distribution (starts with a letter) */
int uq_is_distribution(const char *arg);
/* The study axis of a model flag (its name without "--": "mu-forward"),
 * -1 if it names no model parameter. */
int uq_axis_of_flag(const char *name);
/* A model flag's text in the option loop (cli.h, cli_command.model_text):
 * a distribution is added to u (returns 0, or -1 with the error printed),
 * anything else is left to the loop as a number (returns 1). */
int uq_inputs_flag(uq_inputs *u, const char *name, const char *arg);
/* VF_PARAM_BIT mask of the model fields given a distribution so far */
unsigned uq_inputs_fields(const uq_inputs *u);
/* Adds `spec` for axis (a field or a shorthand); prints the error naming
 * origin and returns -1 on failure. */
int uq_inputs_add(uq_inputs *u, int axis, const char *spec, const char *origin);
/* The INI handler of [uncertain] keys (user: a uq_inputs). */
int uq_inputs_ini_key(void *user, const char *section, const char *key, const char *value,
                      const char *where, char *err, size_t n);
extern const char *const uq_uncertain_keys[];
/* Reads --covariance (if set), checks that no two inputs of the same
 * specificity name one field and that there is at least one, and builds
 * u->set. 0, or the exit code (message printed). */
int uq_inputs_finish(uq_inputs *u);
/* "mu ~ uniform:0.45:0.55, ...": exact (17 digits, for headers) or with
 * 6 digits for people. */
void uq_inputs_describe(const uq_inputs *u, char *buf, size_t n, int exact);

/* The values of point i (dimension d = vf_uq_dim) into x. */
void uq_point(const uq_inputs *u, vf_sampling how, uint64_t seed, uint64_t i, double *x);

/* A design checked on fresh samples (design --robust): the probability of
 * a certified push with its 95 % Wilson interval and the quantiles of
 * F_mean at q[0..nq-1] over the certified samples, from n samples of u at
 * the model p (its k, b, omega the design's). cmd_uq.c; 0 or the exit
 * code (message printed). */
typedef struct uq_check {
    long n, ok;
    double p_attached, lo, hi;
    double q[8];
} uq_check;
int uq_check_design(const uq_inputs *u, const vf_params *p, long n, vf_sampling how,
                    uint64_t seed, int threads, const double *levels, int nq, uq_check *out);

#endif
