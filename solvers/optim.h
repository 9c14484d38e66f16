/* optim.h - the C face of the NLopt adapter (nlopt_opt.c): minimise f(x)
 * over a box subject to m inequality constraints c_i(x) <= 0, derivative
 * free. Not installed. */
#ifndef VIBROFORCE_OPTIM_H
#define VIBROFORCE_OPTIM_H

#ifdef __cplusplus
extern "C" {
#endif

/* objective and constraints of one x together (they share one model
 * evaluation); c has m entries, each <= 0 where feasible */
typedef double (*vf_opt_fn)(unsigned n, const double *x, unsigned m, double *c, void *user);

typedef enum vf_opt_algorithm {
    VF_OPT_COBYLA = 0, /* local, linear approximations, handles constraints directly */
    VF_OPT_ISRES = 1   /* global, evolution strategy with stochastic ranking */
} vf_opt_algorithm;

typedef struct vf_opt_options {
    vf_opt_algorithm algorithm;
    double xtol_rel;   /* relative step in x at which to stop */
    double ftol_rel;
    double ctol;       /* tolerance on each constraint */
    int maxeval;
    unsigned long seed; /* ISRES: the random sequence (set per run) */
    double initial_step; /* COBYLA: as a fraction of each bound's width */
} vf_opt_options;

typedef struct vf_opt_summary {
    int result;             /* NLopt's nlopt_result */
    const char *result_str; /* its name, e.g. "XTOL_REACHED" */
    int evaluations;
    double f;
} vf_opt_summary;

/* x: the start on entry, the optimum on return. Returns NLopt's code. */
int vf_opt_minimize(unsigned n, const double *lb, const double *ub, double *x, unsigned m,
                    vf_opt_fn f, void *user, const vf_opt_options *o, vf_opt_summary *s);

#ifdef __cplusplus
}
#endif

#endif
