/* design_opts.h - the settings of a design problem (design.h) by name:
 * the same names serve `vibroforce design` flags (--max-ripple 0.05) and
 * the [design] section of a study file (max-ripple = 0.05). */
#ifndef VIBROFORCE_DESIGN_OPTS_H
#define VIBROFORCE_DESIGN_OPTS_H

#include <stddef.h>

#include "vibroforce/design.h"

/* NULL-terminated list of the names */
extern const char *const cli_design_keys[];

/* Sets one setting from text; 0, or -1 with the reason in err. Ranges are
 * "LO:HI" (a single value "V" fixes the variable). */
int cli_design_set(vf_design_problem *p, const char *name, const char *value, char *err,
                   size_t n);

#endif
