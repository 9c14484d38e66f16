/* onset.h - the speeds at which things start (MODEL.md section 2):
 *  - omega_c(theta), eq 6, and its minimum omega_c_min, eq 7: the drive first
 *    overcomes static friction (necessary for motion, not sufficient);
 *  - omega_onset: net locomotion begins (not in the paper). Below it a
 *    reverse slip is the mirror image of the forward one and the net
 *    displacement per cycle is exactly zero. It is defined as the speed at
 *    which the forward slip of the free platform ends exactly on the
 *    threshold of reverse slip, so that the two slips merge;
 *  - omega_liftoff: A = W, the normal reaction reaches zero.
 * An object of mass M_O (>= 0) is carried along as in eq 5: its weight adds
 * mu M_O g to the friction; lift-off concerns the platform alone.
 */
#ifndef VIBROFORCE_ONSET_H
#define VIBROFORCE_ONSET_H

#include "vibroforce/params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vf_onset {
    double omega_c_min_rad_s;   /* eq 7 */
    double theta_c_min_rad;     /* where eq 6 is smallest: pi/2 + atan(mu) */
    double omega_onset_rad_s;   /* net locomotion begins; NaN if none below lift-off */
    double omega_liftoff_rad_s;
    double drive_ratio_onset;   /* A / (W + M_O g) at the onset */
    double theta_slip_start_rad;/* forward slip start at the onset */
    double theta_slip_end_rad;  /* forward slip end = reverse slip start at the onset */
} vf_onset;

/* eq 6: NaN where sin(theta) - mu cos(theta) <= 0 (friction never broken). */
double vf_omega_c_rad_s(const vf_params *p, double object_mass_kg, double theta_rad);
/* eq 7 */
double vf_omega_c_min_rad_s(const vf_params *p, double object_mass_kg);

/* Uses M, m, r, mu, g of p (not k, b, omega). VF_ERR_NO_LOCOMOTION (with
 * the other fields filled in) when there is no onset below lift-off. */
vf_status vf_onset_compute(const vf_params *p, double object_mass_kg,
                           vf_onset *out);

#ifdef __cplusplus
}
#endif

#endif
