/* phase.h - one slip phase of the platform against a wall (docs/model.md
 * section 4; the paper's eqs 15-21 and Appendix A).
 *
 * During a slip in direction dir (+1 forward, -1 reverse) the deformation x
 * (the wall is at 0) obeys
 *     M x'' + b x' + k x = A sin(theta) - dir mu_k (W + A cos(theta)),
 *     theta = theta_a + omega tau,
 * with mu_k the kinetic coefficient of that direction (mu_kinetic_forward
 * or mu_kinetic_backward), in every damping regime. vf_phase_slip() gives its exact solution as a
 * vf_signal of tau; vf_paper_slip() evaluates the paper's printed
 * underdamped formulas (16), (17), (20), (21) with Appendix A's c1..c4,
 * corrected where the print is scrambled, for comparison.
 */
#ifndef VIBROFORCE_PHASE_H
#define VIBROFORCE_PHASE_H

#include "vibroforce/params.h"
#include "vibroforce/signal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vf_damping {
    VF_UNDERDAMPED = -1, /* b^2 < 4 k M: the paper's case */
    VF_CRITICAL = 0,     /* b^2 = 4 k M exactly */
    VF_OVERDAMPED = 1    /* b^2 > 4 k M */
} vf_damping;

VF_API vf_damping vf_damping_of(const vf_params *p);
VF_API const char *vf_damping_str(vf_damping d);

/* x(tau) of a slip in direction dir starting at theta_a with deformation
 * x_a and velocity v_a (v_a = 0 for a phase that starts from stick). */
VF_API vf_status vf_phase_slip(const vf_params *p, int dir, double theta_a_rad,
                        double x_a_m, double v_a_m_s, vf_signal *x_of_tau);

/* The candidate contact force F = k x + b x' of a phase signal x. */
VF_API void vf_phase_force_signal(const vf_params *p, const vf_signal *x_of_tau, vf_signal *F);

/* Deformation, velocity and acceleration at absolute angle theta. */
typedef struct vf_kinematics {
    double x_m, v_m_s, a_m_s2;
} vf_kinematics;
VF_API void vf_phase_at(const vf_signal *x_of_tau, double omega_rad_s,
                 double theta_a_rad, double theta_rad, vf_kinematics *out);

/* The paper's printed form, underdamped only, for a phase that starts at
 * rest at theta_a with deformation x_a; theta is absolute (the paper's own
 * argument is theta - theta_a, the clock restarted at the phase start).
 * VF_ERR_INVALID_INPUT unless b^2 < 4 k M. */
VF_API vf_status vf_paper_slip(const vf_params *p, int dir, double theta_a_rad,
                        double x_a_m, double theta_rad, double *x_m,
                        double *v_m_s);

#ifdef __cplusplus
}
#endif

#endif
