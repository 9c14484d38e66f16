/* grid.h - one axis of a study grid: a single value, a list "a,b,c",
 * "lin:START:STOP:N" or "log:START:STOP:N" (N >= 1; log needs START, STOP
 * > 0). Values are generated, not stored, except for lists, so a grid of
 * 10^9 points costs nothing to describe. */
#ifndef VIBROFORCE_GRID_H
#define VIBROFORCE_GRID_H

#include <stddef.h>

#include "vibroforce/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VF_AXIS_MAX_LIST 4096
#define VF_GRID_MAX_POINTS 1000000000L

typedef enum vf_axis_kind { VF_AXIS_LIST = 0, VF_AXIS_LIN, VF_AXIS_LOG } vf_axis_kind;

typedef struct vf_axis {
    vf_axis_kind kind;
    long n;                 /* number of values, >= 1 */
    double start, stop;     /* lin / log */
    double list[VF_AXIS_MAX_LIST];
    char spec[256];         /* the text it was parsed from, normalised */
} vf_axis;

/* Parses `text`; on failure VF_ERR_INVALID_INPUT and a message in *err
 * (VF_INPUT_NONE: the text names no axis; status.h). */
VF_API vf_status vf_axis_parse(const char *text, vf_axis *ax, vf_error *err);

/* A single value. */
VF_API void vf_axis_single(vf_axis *ax, double v);

/* The i-th value (0 <= i < n); lin and log hit START and STOP exactly. */
VF_API double vf_axis_value(const vf_axis *ax, long i);

/* Smallest and largest value. */
VF_API void vf_axis_range(const vf_axis *ax, double *lo, double *hi);

#ifdef __cplusplus
}
#endif

#endif
