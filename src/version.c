/* version.c - vf_version(): the version this library was built as (the
 * meson project version, also VF_VERSION_STRING of vibroforce/version.h),
 * and the versions of the solvers behind it (solvers/). */
#include "vibroforce/version.h"

#include <nlopt.h>
#include <pthread.h>
#include <stdio.h>

#include "../solvers/solvers.h"

const char *vf_version(void)
{
    return VF_VERSION_STRING;
}

static char solvers_line[160];
static pthread_once_t solvers_once = PTHREAD_ONCE_INIT;

static void make_solvers_line(void)
{
    int major, minor, bugfix;
    nlopt_version(&major, &minor, &bugfix);
    snprintf(solvers_line, sizeof solvers_line, "Ceres %s (SuiteSparse %s), NLopt %d.%d.%d",
             vf_ceres_version(), vf_ceres_has_suitesparse() ? "available" : "NOT available",
             major, minor, bugfix);
}

const char *vf_solvers_version(void)
{
    pthread_once(&solvers_once, make_solvers_line);
    return solvers_line;
}

int vf_fit_solver_available(void)
{
    return vf_ceres_has_suitesparse();
}
