// version.cc - which Ceres the build used (its headers' version; the
// SuiteSparse check is the plugin's, ceres_plugin.c).
#include <ceres/version.h>

#include "solvers.h"

extern "C" const char *vf_ceres_version(void) { return CERES_VERSION_STRING; }
