/* planar.h - the planar platform of eqs 3-4 (docs/model.md section 13): the
 * triangular base on its three contact points A, B, C moving in the plane
 * (x, y, yaw), driven by the two motors D and E of eq 3 (phi = +90 and
 * -90 degrees), each with its own speed; their senses the same (the
 * platform turns) or opposite (it walks along its body x axis).
 *
 *  - The vertical and tilt equations are statics: the three normal
 *    reactions follow from force and moment balance of the weight and the
 *    drive, with the drive's forces acting at height h0 (section 13.2).
 *  - Each contact point has the friction law of section 2 with the
 *    direction in the plane (section 13.3); stick and slip are decided for
 *    the rigid body as a whole, from the friction limit of the three points
 *    together, and a breakaway moves the body the way of maximum
 *    dissipation (section 13.4).
 *  - The simulator is event-driven: a stick ends where the drive leaves the
 *    limit of the three points (located by root finding on the gauge of
 *    that limit), a slip is integrated (SUNDIALS CVODE, BDF, error
 *    controlled, dense output) until the body comes to rest (located by
 *    root finding on the dense output) (section 13.5).
 *
 * Angles in radians, SI units throughout; the body frame has its origin on
 * the floor below the centre of mass, x forward (the push direction of the
 * 1-D model), y to the left, z up. The world frame is the body frame at
 * t = 0.
 */
#ifndef VIBROFORCE_PLANAR_H
#define VIBROFORCE_PLANAR_H

#include <stddef.h>

#include "vibroforce/export.h"
#include "vibroforce/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The sense of motor D relative to motor E (eq 3). Motor E turns with
 * theta_E = omega_E t; opposite: theta_D = -(omega_D t + phase), same:
 * theta_D = omega_D t + phase. With equal speeds and phase 0, opposite
 * gives the 1-D model's drive A sin(theta) along x and no moment; same
 * gives the moment A motor_y sin(theta) about z and no net force. */
typedef enum vf_sense { VF_SENSE_OPPOSITE = -1, VF_SENSE_SAME = 1 } vf_sense;

VF_API const char *vf_sense_str(vf_sense s); /* "opposite", "same" */
/* 0 and *s set for "same" or "opposite", -1 otherwise */
VF_API vf_status vf_sense_parse(const char *text, vf_sense *s); /* VF_ERR_INVALID_INPUT if neither */

/* The platform's geometry and drive beyond vf_params (which gives M, m, r,
 * g and the friction law; its omega, k, b and object are not used). */
typedef struct vf_planar {
    double l_m;           /* side of the equilateral triangular base (Table I: 0.05 m) */
    double h0_m;          /* height of the motor axes above the floor (Table I: 0.004 m) */
    double motor_x_m;     /* motors D and E at (motor_x, +motor_y, h0) and */
    double motor_y_m;     /* (motor_x, -motor_y, h0) in the body frame (default 0, l/4) */
    double inertia_kg_m2; /* about the vertical axis through the centre of mass;
                             0: a uniform triangular plate, M l^2 / 12 */
    double omega_d_rad_s; /* motor speeds, > 0 */
    double omega_e_rad_s;
    vf_sense sense;
    double phase_rad;     /* of motor D, in [0, 2 pi) */
} vf_planar;

/* Table I geometry, motors at (0, +-l/4), both at 900 rad/s, opposite, phase 0. */
VF_API void vf_planar_default(vf_planar *pl);

/* What a validation failure is about. */
typedef enum vf_planar_field {
    VF_PLANAR_NONE = -1,
    VF_PLANAR_L = 0,
    VF_PLANAR_H0,
    VF_PLANAR_MOTOR_X,
    VF_PLANAR_MOTOR_Y,
    VF_PLANAR_INERTIA,
    VF_PLANAR_OMEGA_D,
    VF_PLANAR_OMEGA_E,
    VF_PLANAR_SENSE,
    VF_PLANAR_PHASE
} vf_planar_field;

/* Its flag name: "l", "h0", "motor-x", "motor-y", "inertia", "omega-d",
 * "omega-e", "sense", "phase" ("" for NONE). */
VF_API const char *vf_planar_field_name(vf_planar_field f);

/* The inertia used: inertia_kg_m2, or M l^2 / 12 when that is 0. */
VF_API double vf_planar_inertia_kg_m2(const vf_params *p, const vf_planar *pl);

/* Checks M, m, r, g and the friction law (as vf_params_validate, at least
 * one static coefficient > 0), l > 0, h0 >= 0, the motors inside the base
 * (motor_y > 0), inertia >= 0, speeds > 0, phase in [0, 2 pi), the sense;
 * then that every contact point stays loaded: min over the motion of each
 * normal reaction > 0. With equal speeds the minimum is over the one
 * cycle the phase fixes; with different speeds the two motor angles drift
 * through every combination, so it is over all of them. Returns VF_OK,
 * VF_ERR_INVALID_INPUT or VF_ERR_LIFTOFF (a contact point lifts off: the
 * field is the faster motor's speed) with the input in *err (status.h):
 * VF_INPUT_PARAM for a field of the platform, VF_INPUT_PLANAR for the
 * geometry, speeds, sense and phase. */
VF_API vf_status vf_planar_validate(const vf_params *p, const vf_planar *pl, vf_error *err);

/* The three normal reactions (A, B, C) at motor angles theta_D, theta_E:
 * section 13.2 (statics). */
VF_API void vf_planar_normals(const vf_params *p, const vf_planar *pl, double theta_d_rad,
                       double theta_e_rad, double normal_n[3]);

/* The smallest and largest value of each normal reaction over the motion
 * (as in vf_planar_validate), exact. */
VF_API void vf_planar_normal_range(const vf_params *p, const vf_planar *pl, double min_n[3],
                            double max_n[3]);

/* The largest common speed omega (both motors at omega, pl's sense and
 * phase) below which every contact point stays loaded; the 1-D lift-off
 * speed sqrt((M + 2m) g / (2 m r)) is the limit of the total. */
VF_API double vf_planar_liftoff_omega_rad_s(const vf_params *p, const vf_planar *pl);

typedef struct vf_planar_options {
    double rtol;              /* relative tolerance of the slip integration (1e-12) */
    long max_cycles;          /* motor-E cycles allowed before the motion must be
                                 periodic (2000) */
    long max_period_cycles;   /* longest common period of the two motors, in
                                 motor-E cycles (400) */
    int samples_per_cycle;    /* uniform trace rows per motor-E cycle (32; 0: events only) */
    long max_steps_per_cycle; /* integration steps and stick searches per cycle (200000) */
    int closed_form_straight; /* a straight slip (opposite senses, equal speeds, mirrored
                                 motors, no sideways or turning motion) in closed
                                 form, where the 1-D reduction is exact (1; 0: CVODE
                                 for every slip, as a check) */
} vf_planar_options;

VF_API void vf_planar_options_default(vf_planar_options *o);

typedef enum vf_planar_event {
    VF_PEV_SAMPLE = 0, /* not an event: a uniform trace sample */
    VF_PEV_START,      /* the initial state */
    VF_PEV_BREAK,      /* the drive left the friction limit: the body slips */
    VF_PEV_STOP,       /* the body came to rest (it sticks or slips on at once) */
    VF_PEV_PIVOT,      /* a contact point came to rest: the body turns about it */
    VF_PEV_PIVOT_SLIP, /* a contact point at rest started to slide again */
    VF_PEV_SEGMENT     /* a manoeuvre changed the motor commands */
} vf_planar_event;

VF_API const char *vf_planar_event_str(vf_planar_event e);

/* One trace row: the state just after an event, or a sample. */
typedef struct vf_planar_row {
    double t_s;
    double theta_d_rad, theta_e_rad;  /* motor angles, in [0, 2 pi) */
    double x_m, y_m, yaw_rad;         /* pose of the body frame in the world frame */
    double vx_m_s, vy_m_s;            /* velocity of the centre of mass, body axes */
    double yaw_rate_rad_s;
    double normal_n[3];               /* A, B, C */
    int slipping;                     /* the body: 0 stuck, 1 moving */
    int contact_slipping[3];          /* each contact point: 0 at rest, 1 sliding */
    int pivot;                        /* the contact the body turns about, -1 if none */
    vf_planar_event event;
    long cycle;                       /* 0-based motor-E cycle */
} vf_planar_row;

/* Called for each row in time order; nonzero stops with VF_ERR_INTERRUPTED. */
typedef int (*vf_planar_callback)(void *user, const vf_planar_row *row);

typedef struct vf_planar_result {
    vf_status status;
    /* once periodic: the displacement of the centre of mass over one period
     * of the drive, in the body frame at the period's start, and the yaw
     * change, each divided by the motor-E cycles in the period */
    double drift_x_per_cycle_m, drift_y_per_cycle_m;
    double rotation_per_cycle_rad;
    double speed_mm_s;          /* |drift| / motor-E period, mm/s */
    double turn_rate_deg_s;     /* rotation / motor-E period, deg/s */
    long period_cycles;         /* motor-E cycles in one period of the drive (1 for
                                   equal speeds) */
    long cycles_to_settle;      /* motor-E cycles simulated before it repeated */
    long slips_per_period;      /* slip episodes in one period */
    double normal_min_n[3], normal_max_n[3]; /* over the motion (vf_planar_normal_range) */
} vf_planar_result;

/* The free platform from rest until its motion repeats (the body-frame
 * velocities and mode at the start of one drive period equal those of the
 * period before, to 1e-12 of the velocity scale A / (M omega)); row_cb
 * (may be NULL) sees every row. Returns the status, also in out->status:
 * VF_OK; an input error as vf_planar_validate; VF_ERR_NOT_PERIODIC (not
 * periodic within max_cycles, or the speeds have no common period of at
 * most max_period_cycles motor-E cycles);
 * VF_ERR_NOT_CONVERGED (a friction-limit problem was not solved to
 * tolerance); VF_ERR_BUDGET; VF_ERR_INTERRUPTED. On failure the
 * result fields are NaN (status and normal ranges set). */
VF_API vf_status vf_planar_compute(const vf_params *p, const vf_planar *pl,
                            const vf_planar_options *o, vf_planar_callback row_cb, void *user,
                            vf_planar_result *out);

/* One leg of a manoeuvre: the motor commands for a number of motor-E
 * cycles. The motor angles are continuous across legs (a motor changes
 * speed, its angle does not jump); phase_rad applies to the first leg. */
typedef struct vf_planar_leg {
    double omega_d_rad_s, omega_e_rad_s;
    vf_sense sense;
    long cycles;
} vf_planar_leg;

/* The free platform from rest through the legs in turn, pl giving the
 * geometry and the first leg's phase (its speeds and sense are replaced
 * by each leg's). Every leg is validated first (lift-off with any phase
 * relation, as for different speeds). *end_row, if not NULL, gets the
 * final state (on a failure every number NaN). Statuses as
 * vf_planar_compute, without NOT_PERIODIC. */
VF_API vf_status vf_planar_manoeuvre(const vf_params *p, const vf_planar *pl,
                              const vf_planar_leg *legs, int nlegs,
                              const vf_planar_options *o, vf_planar_callback row_cb,
                              void *user, vf_planar_row *end_row);

#ifdef __cplusplus
}
#endif

#endif
