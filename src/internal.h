/* internal.h - constants and helpers shared by the library's own files;
 * not installed. */
#ifndef VIBROFORCE_INTERNAL_H
#define VIBROFORCE_INTERNAL_H

#include <stdarg.h>
#include <stddef.h>

#include "vibroforce/status.h"

#define VF_PI 3.14159265358979323846
#define VF_TWO_PI 6.28318530717958647692

/* snprintf into a caller's buffer that may be NULL or of size 0 */
void vf_msg(char *buf, size_t size, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* a vf_error's input (kind, id and name; err may be NULL), and its
 * message buffer for vf_msg (NULL and 0 for a NULL err) */
void vf_error_input(vf_error *err, vf_input_kind kind, int id, const char *name);
char *vf_error_buf(vf_error *err);
size_t vf_error_size(const vf_error *err);

/* d/dq at fixed alpha of the mode functions of vf_signal_mode_basis
 * (signal.c): the stiffness derivative of a slip phase (steady_eqs.c) */
struct vf_signal;
void vf_signal_mode_basis_dq(const struct vf_signal *s, double tau_s, double ec, double es,
                             double *dec, double *des);

struct vf_params;

/* the drift per cycle below which the free platform does not walk
 * (locomotion.c: its direction; onset.c: the onset's search) */
double vf_drift_rounding_m(const struct vf_params *p);

/* whether omega_rad_s > the forward onset (onset.c): the verdict of
 * vf_onset_compute (*above), reached with only as much of its search as
 * it needs; *out as vf_onset_compute's where the onset was found, else
 * with omega_onset NaN. Not an installed call: the steady solve's
 * below-onset check for a friction law it has not seen. */
struct vf_onset;
vf_status vf_onset_above(const struct vf_params *p, double object_mass_kg, double omega_rad_s,
                         int *above, struct vf_onset *out);

#endif
