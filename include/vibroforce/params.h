/* params.h - the physical parameters of the 1-D pushing model (docs/model.md
 * section 1) with the paper's defaults, their validation, the friction law
 * of section 2 (static and kinetic coefficients, different forward and
 * backward, the object's own) and the derived quantities: drive amplitude
 * A = 2 m r omega^2 (eqs 1a, 3, 11), weight W = (M + 2m) g (eqs 1b, 2b, 12)
 * and the lift-off speed.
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
    /* Coulomb friction of the platform, dimensionless, 0 <= kinetic <= static
     * in each direction. "Forward" is the direction of the push (+x). */
    double mu_static_forward;   /* a stuck platform breaks forward when net > this * N */
    double mu_kinetic_forward;  /* friction while slipping forward, times N */
    double mu_static_backward;  /* a stuck platform breaks back when net < -this * N */
    double mu_kinetic_backward; /* friction while slipping backward, times N */
    double g_m_s2;          /* gravity */
    double k_n_per_m;       /* manipulator stiffness */
    double b_n_s_per_m;     /* manipulator damping (not the flexure width) */
    double object_mass_kg;  /* M_O; 0 means "no object" where that is allowed */
    double omega_rad_s;     /* motor speed, both motors in sync */
    /* the object's own Coulomb friction on its floor, 0 <= kinetic <= static */
    double object_mu_static;
    double object_mu_kinetic;
} vf_params;

/* Which field a validation error is about; vf_param_name() gives its flag
 * name and vf_param_key() its INI key. */
typedef enum vf_param_field {
    VF_PARAM_NONE = -1,
    VF_PARAM_M = 0,
    VF_PARAM_m,
    VF_PARAM_r,
    VF_PARAM_MU_SF,         /* mu_static_forward */
    VF_PARAM_MU_KF,         /* mu_kinetic_forward */
    VF_PARAM_MU_SB,         /* mu_static_backward */
    VF_PARAM_MU_KB,         /* mu_kinetic_backward */
    VF_PARAM_g,
    VF_PARAM_k,
    VF_PARAM_b,
    VF_PARAM_OBJECT_MASS,
    VF_PARAM_OMEGA,
    VF_PARAM_OBJECT_MU_S,   /* object_mu_static */
    VF_PARAM_OBJECT_MU_K,   /* object_mu_kinetic */
    VF_PARAM_COUNT
} vf_param_field;

/* Table I and II of the paper (k, b of the needle are NOT the defaults:
 * Table II's stiff pin is, as printed); every friction coefficient 0.5. */
VF_API void vf_params_default(vf_params *p);

/* Sets all four platform coefficients and both of the object to mu: the
 * paper's single Coulomb coefficient (the CLI's --mu). */
VF_API void vf_params_set_mu(vf_params *p, double mu);

/* 1 if every platform and object coefficient equals mu_static_forward:
 * the paper's friction law, whose slips mirror each other. */
VF_API int vf_params_isotropic(const vf_params *p);

/* The coefficients of a direction: dir +1 forward, -1 backward. */
VF_API double vf_mu_static(const vf_params *p, int dir);
VF_API double vf_mu_kinetic(const vf_params *p, int dir);

/* The flag name of a field ("M", "mu-static-forward", "object-mass"...). */
VF_API const char *vf_param_name(vf_param_field f);
/* Its INI section and key ("platform", "mu_static_forward"). */
VF_API const char *vf_param_section(vf_param_field f);
VF_API const char *vf_param_key(vf_param_field f);
/* Its unit, for messages ("kg", "rad/s", "" for a coefficient). */
VF_API const char *vf_param_unit(vf_param_field f);
/* Its column / JSON name with the unit ("M_kg", "mu_static_forward"). */
VF_API const char *vf_param_column(vf_param_field f);
/* The field of a flag name, VF_PARAM_NONE if none. */
VF_API vf_param_field vf_param_from_name(const char *name);

/* Settings that name several fields at once, and how specific they are:
 * "mu" (every coefficient, the object's included; level 0),
 * "mu-forward", "mu-backward" (static and kinetic of one direction),
 * "mu-static", "mu-kinetic" (one kind, both directions) and "object-mu"
 * (level 1). A field's own name is level 2. Where several settings name
 * a field, the most specific one gives its value, whatever their order;
 * two different settings of the same level that name one field conflict.
 * ini_key is the INI key in `section`. */
typedef struct vf_param_alias {
    const char *name, *section, *ini_key;
    unsigned fields; /* VF_PARAM_BIT mask */
    int level;
} vf_param_alias;
#define VF_PARAM_NALIASES 6
VF_API extern const vf_param_alias vf_param_aliases[VF_PARAM_NALIASES];
/* The alias of a flag name, NULL if none. */
VF_API const vf_param_alias *vf_param_alias_find(const char *name);

VF_API double vf_param_get(const vf_params *p, vf_param_field f);
VF_API void vf_param_set(vf_params *p, vf_param_field f, double v);

/* Bit of a field in a validation mask. */
#define VF_PARAM_BIT(f) (1u << (unsigned)(f))
#define VF_PARAM_ALL ((1u << (unsigned)VF_PARAM_COUNT) - 1u)
/* the four platform coefficients */
#define VF_PARAM_FRICTION                                                   \
    (VF_PARAM_BIT(VF_PARAM_MU_SF) | VF_PARAM_BIT(VF_PARAM_MU_KF) |          \
     VF_PARAM_BIT(VF_PARAM_MU_SB) | VF_PARAM_BIT(VF_PARAM_MU_KB))
#define VF_PARAM_OBJECT_FRICTION                                            \
    (VF_PARAM_BIT(VF_PARAM_OBJECT_MU_S) | VF_PARAM_BIT(VF_PARAM_OBJECT_MU_K))
/* what the drive and the free platform depend on: M, m, r, g, friction */
#define VF_PARAM_PLATFORM                                                   \
    (VF_PARAM_BIT(VF_PARAM_M) | VF_PARAM_BIT(VF_PARAM_m) |                  \
     VF_PARAM_BIT(VF_PARAM_r) | VF_PARAM_BIT(VF_PARAM_g) | VF_PARAM_FRICTION)

/* Checks the fields in `mask`: finite, masses > 0 (object mass >= 0),
 * r > 0, every coefficient >= 0 with kinetic <= static in each direction
 * and for the object, g > 0, k > 0, b >= 0, omega > 0 and (needing M, m,
 * r, g) omega < omega_liftoff. Checks in field order and stops at the first
 * bad one (a kinetic coefficient above its static one is reported on the
 * kinetic field). On failure returns VF_ERR_INVALID_INPUT or
 * VF_ERR_LIFTOFF with the field in *err (VF_INPUT_PARAM; status.h). */
VF_API vf_status vf_params_validate(const vf_params *p, unsigned mask, vf_error *err);

/* The friction rule of every stick-slip model (onset, steady push, k_c,
 * speed, design, fit): at least one static coefficient of the platform is
 * > 0, or nothing ever sticks. VF_OK, or VF_ERR_INVALID_INPUT with the
 * field (mu_static_forward) in *err (may be NULL). The one place this
 * rule is written. */
VF_API vf_status vf_params_check_friction(const vf_params *p, vf_error *err);

/* A = 2 m r omega^2, the amplitude of the combined horizontal drive, N. */
VF_API double vf_drive_amplitude_n(const vf_params *p);
/* W = (M + 2 m) g, the platform's weight with both motors, N. */
VF_API double vf_weight_n(const vf_params *p);
/* omega at which A = W: above it the normal reaction W + A cos(theta) < 0. */
VF_API double vf_omega_liftoff_rad_s(const vf_params *p);

#ifdef __cplusplus
}
#endif

#endif
