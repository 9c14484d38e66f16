/* onset.h - the speeds at which things start (docs/model.md section 2):
 *  - omega_c(theta), eq 6, and its minimum omega_c_min, eq 7: the drive first
 *    overcomes static friction (necessary for motion, not sufficient), for
 *    each direction with its own static coefficient;
 *  - the onset of net locomotion (not in the paper) and its direction;
 *  - omega_onset: the speed from which the free platform walks FORWARD,
 *    which a sustained push against an object needs;
 *  - omega_liftoff: A = W, the normal reaction reaches zero.
 *
 * With the paper's single coefficient the slips mirror each other and the
 * net displacement per cycle is exactly zero until the forward slip ends
 * on the threshold of reverse slip, so that the two merge: that speed has
 * no closed form and is found by Brent's method on the free slip. With
 * any asymmetry (forward and backward static limits that differ) net
 * locomotion begins at the lower breakaway speed, eq 7 with that
 * direction's static coefficient. Where the forward onset is not a
 * breakaway speed (the platform first walks backwards, or both directions
 * break together), it is found from the free platform's periodic motion
 * (the event-driven simulator, sim.h): the lowest speed with a positive
 * drift per cycle.
 *
 * An object of mass M_O (>= 0) is carried along as in eq 5, in both
 * directions: its weight adds mu_O M_O g to the friction (its own static
 * or kinetic coefficient); lift-off concerns the platform alone.
 */
#ifndef VIBROFORCE_ONSET_H
#define VIBROFORCE_ONSET_H

#include "vibroforce/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How omega_onset was found. */
typedef enum vf_onset_method {
    VF_ONSET_MERGE = 0,     /* single coefficient: the slips merge (Brent on the free slip) */
    VF_ONSET_BREAKAWAY = 1, /* the forward breakaway speed of eq 7 (closed form) */
    VF_ONSET_DRIFT = 2      /* the lowest speed with forward drift of the free platform's
                               periodic motion (no closed form) */
} vf_onset_method;

VF_API const char *vf_onset_method_str(vf_onset_method m);

typedef struct vf_onset {
    double omega_c_min_rad_s;   /* eq 7, forward (mu_static_forward) */
    double theta_c_min_rad;     /* where eq 6 is smallest: pi/2 + atan(mu_sf) */
    double omega_c_min_backward_rad_s; /* eq 7 with mu_static_backward */
    double theta_c_min_backward_rad;   /* 3 pi/2 - atan(mu_sb) */
    double omega_locomotion_rad_s; /* net locomotion (either way) begins; NaN if none */
    int locomotion_direction;   /* its direction: +1 forward, -1 backward, 0 none */
    double omega_onset_rad_s;   /* forward net locomotion begins; NaN if none below lift-off */
    vf_onset_method method;     /* how omega_onset was found */
    double omega_liftoff_rad_s;
    double drive_ratio_onset;   /* A / (W + M_O g) at omega_onset */
    double theta_slip_start_rad;/* VF_ONSET_MERGE: forward slip start at the onset */
    double theta_slip_end_rad;  /* VF_ONSET_MERGE: its end = the reverse slip's start */
} vf_onset;

/* eq 6, forward breakaway: NaN where sin(theta) - mu_sf cos(theta) <= 0
 * (friction never broken). */
VF_API double vf_omega_c_rad_s(const vf_params *p, double object_mass_kg, double theta_rad);
/* eq 7, forward */
VF_API double vf_omega_c_min_rad_s(const vf_params *p, double object_mass_kg);
/* eq 7 for direction dir (+1 forward, -1 backward) */
VF_API double vf_omega_c_min_dir_rad_s(const vf_params *p, double object_mass_kg, int dir);

/* Uses M, m, r, g and the friction coefficients of p (not k, b, omega).
 * VF_ERR_NO_LOCOMOTION (with the other fields filled in) when there is no
 * forward onset below lift-off; VF_ERR_INVALID_INPUT when every platform
 * coefficient is 0 (no friction, no stick-slip). */
VF_API vf_status vf_onset_compute(const vf_params *p, double object_mass_kg,
                           vf_onset *out);

#ifdef __cplusplus
}
#endif

#endif
