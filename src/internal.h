/* internal.h - constants and helpers shared by the library's own files;
 * not installed. */
#ifndef VIBROFORCE_INTERNAL_H
#define VIBROFORCE_INTERNAL_H

#include <stdarg.h>
#include <stddef.h>

#define VF_PI 3.14159265358979323846
#define VF_TWO_PI 6.28318530717958647692

/* snprintf into a caller's buffer that may be NULL or of size 0 */
void vf_msg(char *buf, size_t size, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* d/dq at fixed alpha of the mode functions of vf_signal_mode_basis
 * (signal.c): the stiffness derivative of a slip phase (steady_eqs.c) */
struct vf_signal;
void vf_signal_mode_basis_dq(const struct vf_signal *s, double tau_s, double ec, double es,
                             double *dec, double *des);

#endif
