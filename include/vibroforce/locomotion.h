/* locomotion.h - the free platform's steady cycle and the robot's speed
 * (docs/model.md section 2; the paper's Fig. 2 and its motion-resolution
 * claim): no manipulator force, the friction law of params.h, the motion
 * that the event-driven simulator (sim.h) settles into. After any stick
 * the free platform's future depends on the angle alone, so a cycle with
 * a stick repeats from the next cycle on; continuous slip settles as the
 * velocities contract. The motion counts as periodic once the state at
 * the start of a cycle (velocity and mode) repeats to 1e-12 of the drive's
 * velocity scale A / (M omega).
 */
#ifndef VIBROFORCE_LOCOMOTION_H
#define VIBROFORCE_LOCOMOTION_H

#include "vibroforce/params.h"
#include "vibroforce/steady.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vf_locomotion {
    vf_status status;          /* VF_OK, or VF_ERR_NOT_CONVERGED (not periodic
                                  within the cycle limit), or an input status */
    double drift_per_cycle_m;  /* platform displacement per actuation cycle */
    double speed_m_s;          /* drift times omega / (2 pi) */
    int direction;             /* +1 forward, -1 backward, 0 none (stuck, or
                                  slips that cancel to 1e-12 of a slip) */
    long cycles_to_settle;     /* cycles simulated before the motion repeated */
    /* the periodic cycle, from its first slip on, in time order; a free
     * platform that never slips has none */
    int nphases;
    vf_cycle_phase phase[VF_CYCLE_MAX_PHASES]; /* x_m: displacement since the
                                                  cycle's first slip began */
    char cycle_shape[8 * VF_CYCLE_MAX_PHASES]; /* "stick-fwd-rev", "stick", ... */
} vf_locomotion;

/* The free platform at p's omega, carrying an object of mass
 * object_mass_kg along as in eq 5 (0: the platform alone). Uses M, m, r,
 * g, omega, the friction coefficients (and the object's if it carries
 * one); not k, b. */
VF_API vf_status vf_locomotion_compute(const vf_params *p, double object_mass_kg,
                                vf_locomotion *out);

#ifdef __cplusplus
}
#endif

#endif
