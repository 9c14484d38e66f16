/* steady_out.h - how every command shows a steady state (steady.h). */
#ifndef VIBROFORCE_STEADY_OUT_H
#define VIBROFORCE_STEADY_OUT_H

#include <stdio.h>

#include "cli.h"
#include "vibroforce/steady.h"

/* The steady-state keys of the JSON output (status first). */
void cli_json_steady(cli_json *j, const vf_steady *s);
/* The same without the status (for outputs that have their own). */
void cli_json_steady_fields(cli_json *j, const vf_steady *s);
/* The cycle: cycle_shape, stability, return_map_slope, x1_rel_error_est
 * and the phases as an array of {mode, theta_rad, x_m}. */
void cli_json_cycle(cli_json *j, const vf_steady *s);
/* A readable block; `indent` spaces before each line. */
void cli_print_steady(FILE *f, const vf_steady *s, int indent);

#endif
