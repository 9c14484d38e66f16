// version.cc - which Ceres is linked, and whether its SuiteSparse backend is
// there (the link quirk of docs/build.md would drop it silently).
#include <ceres/ceres.h>

#include "solvers.h"

extern "C" const char *vf_ceres_version(void) { return CERES_VERSION_STRING; }

extern "C" int vf_ceres_has_suitesparse(void)
{
    return ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ? 1 : 0;
}
