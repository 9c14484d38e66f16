/* params.h - the physical parameters of the 1-D pushing model (MODEL.md
 * section 1) with the paper's defaults, their validation, and the derived
 * quantities of section 2: drive amplitude A = 2 m r omega^2 (eqs 1a, 3, 11),
 * weight W = (M + 2m) g (eqs 1b, 2b, 12) and the lift-off speed.
 */
#ifndef VIBROFORCE_PARAMS_H
#define VIBROFORCE_PARAMS_H

#include <stddef.h>

#include "vibroforce/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vf_params {
    double M_kg;            /* platform mass, the inertia of the 1-D model */
    double m_kg;            /* imbalance mass of ONE motor; there are two */
    double r_m;             /* eccentricity of that mass */
    double mu;              /* Coulomb coefficient (stick = slip), dimensionless */
    double g_m_s2;          /* gravity */
    double k_n_per_m;       /* manipulator stiffness */
    double b_n_s_per_m;     /* manipulator damping (not the flexure width) */
    double object_mass_kg;  /* M_O; 0 means "no object" where that is allowed */
    double omega_rad_s;     /* motor speed, both motors in sync */
} vf_params;

/* Which field a validation error is about; vf_param_name() gives its key. */
typedef enum vf_param_field {
    VF_PARAM_NONE = -1,
    VF_PARAM_M = 0,
    VF_PARAM_m,
    VF_PARAM_r,
    VF_PARAM_mu,
    VF_PARAM_g,
    VF_PARAM_k,
    VF_PARAM_b,
    VF_PARAM_OBJECT_MASS,
    VF_PARAM_OMEGA,
    VF_PARAM_COUNT
} vf_param_field;

/* Table I and II of the paper (k, b of the needle are NOT the defaults:
 * Table II's stiff pin is, as printed). */
void vf_params_default(vf_params *p);

/* The flag / INI key of a field ("M", "mu", "omega", "object-mass"...). */
const char *vf_param_name(vf_param_field f);
/* Its unit, for messages ("kg", "rad/s", "" for mu). */
const char *vf_param_unit(vf_param_field f);

/* Bit of a field in a validation mask. */
#define VF_PARAM_BIT(f) (1u << (unsigned)(f))
#define VF_PARAM_ALL ((1u << (unsigned)VF_PARAM_COUNT) - 1u)

/* Checks the fields in `mask`: finite, masses > 0 (object mass >= 0),
 * r > 0, mu >= 0, g > 0, k > 0, b >= 0, omega > 0 and (needing M, m, r, g)
 * omega < omega_liftoff. Checks in field order and stops at the first bad
 * one. On failure returns VF_ERR_INVALID_INPUT or VF_ERR_LIFTOFF, stores
 * the field in *field (if not NULL) and a message that starts with the
 * problem (not the field's name) in msg. */
vf_status vf_params_validate(const vf_params *p, unsigned mask,
                             vf_param_field *field, char *msg,
                             size_t msg_size);

/* A = 2 m r omega^2, the amplitude of the combined horizontal drive, N. */
double vf_drive_amplitude_n(const vf_params *p);
/* W = (M + 2 m) g, the platform's weight with both motors, N. */
double vf_weight_n(const vf_params *p);
/* omega at which A = W: above it the normal reaction W + A cos(theta) < 0. */
double vf_omega_liftoff_rad_s(const vf_params *p);

#ifdef __cplusplus
}
#endif

#endif
