/* planar_ref.h - TEST-ONLY reference for the planar platform (docs/model.md
 * section 13): the same equations integrated in a different form, and with
 * no events at all, by SUNDIALS CVODE (BDF, CVODE's own difference-quotient
 * Jacobian). It shares no code with src/planar*.c:
 *  - the state is the world-frame pose and velocity (X, Y, psi, V_X, V_Y,
 *    Omega), contact points and their velocities rotated into the world;
 *  - the normal reactions come from a 3 x 3 linear solve of the vertical
 *    force and the two tilt moments, each motor's force and reaction
 *    torque written out at its own position;
 *  - Coulomb friction is regularised: each point's sliding unit vector is
 *    u / sqrt(|u|^2 + eps^2), so a stick is a creep at a speed of order
 *    eps and there are no switches to locate. It holds only for friction
 *    with static = kinetic coefficients in each direction.
 * The regularisation is the price of independence: a stick creeps by about
 * eps times its duration, so poses agree to that (plus the tolerances). */
#ifndef VF_TEST_PLANAR_REF_H
#define VF_TEST_PLANAR_REF_H

#include "vibroforce/planar.h"

typedef struct planar_ref_pose {
    double x_m, y_m, yaw_rad; /* of the body frame (centre of mass) in the world frame */
    int ok;                   /* 0 if CVODE failed */
    long steps;
} planar_ref_pose;

/* From rest with the motor angles of vf_planar at t = 0, for `cycles`
 * periods of motor E; eps_m_s the regularising speed. */
void planar_ref_run(const vf_params *p, const vf_planar *pl, long cycles, double eps_m_s,
                    double rtol, planar_ref_pose *out);

#endif
