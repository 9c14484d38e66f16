/* steady_eqs.h - the steady-state conditions (22)-(27) of the paper, the
 * mean force (29), (30) and the mean-force condition (31), with their exact
 * Jacobians. Not installed: steady.h is the public face.
 *
 * Unknowns, nondimensional: z = (x1/L, x2/L, x3/L, theta1, theta2, theta3)
 * and, for (31), z[6] = omega / omega_ref. L = 2 m r / M is the amplitude of
 * the drive's free displacement, so the z are O(1..1000) whatever the units.
 * Angles are absolute motor angles (docs/model.md section 5).
 */
#ifndef VIBROFORCE_STEADY_EQS_H
#define VIBROFORCE_STEADY_EQS_H

#include "vibroforce/params.h"
#include "vibroforce/signal.h"
#include "vibroforce/steady.h"

/* A slip phase that starts at rest at (theta_a, x_a), evaluated at the
 * absolute angle theta_e, with partial derivatives at fixed other inputs. */
typedef struct vf_phase_eval {
    vf_signal sig;        /* x(tau), tau = (theta - theta_a) / omega */
    double tau_e_s;
    double x, v, a, j;    /* at theta_e (j = da/dt) */
    double x_tha, v_tha;  /* d/d theta_a */
    double x_xa, v_xa;    /* d/d x_a */
    double x_w, v_w;      /* d/d omega */
    double x_k, v_k;      /* d/d k (VF_PE_K) */
    double I;             /* integral of F = k x + b v over [theta_a, theta_e], d theta */
    double I_tha, I_xa, I_the, I_w;
} vf_phase_eval;

/* What vf_phase_evaluate computes beyond x, v, a at theta_e. */
enum {
    VF_PE_SENS = 1,     /* d/d theta_a, d/d x_a */
    VF_PE_INTEGRAL = 2, /* I and its partials */
    VF_PE_OMEGA = 4,    /* d/d omega (with VF_PE_SENS | VF_PE_INTEGRAL) */
    VF_PE_K = 8         /* d/d k of x and v (with VF_PE_SENS) */
};

/* dir +1 forward (eq 15), -1 reverse (eq 19); `what` a set of VF_PE_*. */
vf_status vf_phase_evaluate(const vf_params *p, int dir, double theta_a,
                            double x_a, double theta_e, int what,
                            vf_phase_eval *out);

/* Length scale L = 2 m r / M, m. */
double vf_steady_length_scale(const vf_params *p);

/* (22)-(27) at z, residuals nondimensional (see the .c file); J column-major
 * 6 x 6 or NULL. Returns 0 if the closed forms cannot be built. */
int vf_steady_residuals6(const vf_params *p, const double z[6], double r[6],
                         double *J);

/* (22)-(27) and (31): r[6] = F_mean / F_target - 1; z[6] = omega / omega_ref.
 * J column-major 7 x 7 or NULL. */
int vf_steady_residuals7(const vf_params *p, double force_target_n,
                         double omega_ref, const double z[7], double r[7],
                         double *J);

/* The boundary of the permissible range (k_c, docs/model.md section 5) as
 * one square system in z = (x1/L, x2/L, x3/L, theta1, theta2, theta3,
 * k / k_ref, theta_min): (22)-(27) plus the tangency of the contact force
 * F = k x + b v of the reverse phase to zero at its interior minimum,
 *   r6 = F(theta_min) / A = 0,  r7 = dF/dtheta(theta_min) / A = 0,
 * or, without damping (where the minimum is the stick's k x1), r6 = x1/L
 * and r7 = theta_min - theta_pin (theta_min then unused). J column-major
 * 8 x 8 or NULL. Returns 0 if the closed forms cannot be built. */
int vf_kc_residuals8(const vf_params *p, double k_ref, double theta_pin,
                     const double z[8], double r[8], double *J);

/* Exact period mean of the force (stick included) for z, and the paper's
 * (30) read as the mean of the two phase means. */
int vf_steady_mean_force(const vf_params *p, const double z[6], double *mean,
                         double *mean_eq30);

/* The root of g's branch at p and its certification (steady.c): the warm
 * solve of vf_steady_solve_from alone, with no other guess and no onset
 * verdict, so that a rejected root says which check it fails (the k_c
 * boundary's "detaches just above", inverse.c). */
struct vf_steady_workspace;
vf_status vf_steady_solve_branch(struct vf_steady_workspace *ws, const vf_params *p,
                                 const vf_steady_options *o, const vf_steady *g,
                                 vf_steady *out);

/* 1 if the exact one-cycle map of the paper's shape, started from the
 * lightest contact (x1 -> 0+), ends with less deformation than it started
 * with: the platform retreats from the wall (steady.c). */
int vf_steady_lightest_contact_retreats(const vf_params *p);

#endif
