/* sim.h - event-driven simulation of the hybrid 1-D pushing model
 * (docs/model.md section 3; the paper's eqs 8-14): Coulomb stick-slip of the
 * platform (and of a free object), a Kelvin-Voigt manipulator that only
 * pushes, contact that opens and closes. Between mode switches every
 * quantity is a closed form (vf_signal); each switch is located as the
 * first crossing of its event function, to a few ulp.
 */
#ifndef VIBROFORCE_SIM_H
#define VIBROFORCE_SIM_H

#include "vibroforce/params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vf_target {
    VF_TARGET_WALL = 0,   /* the object cannot move: x_O = 0 */
    VF_TARGET_OBJECT = 1, /* a free object of mass M_O with its own friction */
    VF_TARGET_NONE = 2    /* no object in reach: the free platform */
} vf_target;

typedef enum vf_mode {
    VF_MODE_REVERSE = -1,
    VF_MODE_STICK = 0,
    VF_MODE_FORWARD = 1
} vf_mode;

typedef enum vf_sim_event {
    VF_EV_SAMPLE = 0,        /* not an event: a uniform trace sample */
    VF_EV_PLATFORM_STOP,     /* a platform slip ended (v = 0) */
    VF_EV_PLATFORM_BREAK,    /* static friction on the platform broke */
    VF_EV_OBJECT_STOP,
    VF_EV_OBJECT_BREAK,
    VF_EV_CONTACT_LOSS,      /* k d + b d' fell to 0: the manipulator lets go
                                (the tip may still touch: see vf_sim_summary) */
    VF_EV_CONTACT_MADE,      /* the force starts again: the tip reached the object
                                (an impact if d' > 0) or, still touching, k d + b d'
                                turned positive */
    VF_EV_START              /* the initial state, t = 0 */
} vf_sim_event;

typedef struct vf_sim_options {
    vf_target target;
    double gap_m;            /* clearance to the object at t = 0 (>= 0) */
    long cycles;             /* actuation cycles to simulate (default 2000) */
    long tail_cycles;        /* the summary covers the last N (default 10) */
    int samples_per_cycle;   /* uniform trace rows per cycle (default 64; 0: events only) */
    long max_events_per_cycle; /* chattering guard (default 10000) */
    double start_theta_rad;  /* motor angle at t = 0 (default 0) */
    double start_deformation_m; /* > 0: start at rest pressed this far into the target,
                                   in contact (then gap_m must be 0; default 0) */
    int carry_object;        /* target none only: the platform carries the object
                                (eq 5): inertia M + M_O, its friction mu_O M_O g
                                added to the platform's (default 0) */
} vf_sim_options;

VF_API void vf_sim_options_default(vf_sim_options *o);

/* One trace row: the state just after an event, or a uniform sample. */
typedef struct vf_sim_row {
    double t_s, theta_rad;
    double x_platform_m, v_platform_m_s;
    double x_object_m, v_object_m_s;
    double deformation_m;    /* x_platform - x_object */
    double force_n;          /* manipulator force on the object, >= 0 */
    int platform_mode, object_mode; /* vf_mode */
    int contact;             /* 1 while the manipulator transmits force */
    vf_sim_event event;
    long cycle;              /* 0-based actuation cycle */
} vf_sim_row;

/* Called for each row in time order; a nonzero return stops the run with
 * VF_ERR_INTERRUPTED. */
typedef int (*vf_sim_callback)(void *user, const vf_sim_row *row);

/* Contact is counted two ways. The force k d + b d' falling to 0 ends the
 * push (contact_losses: the manipulator stops transmitting force), but with
 * damping the tip is then still pressed in (d > 0) and the force may rise
 * again without any impact (a contact made with d > 0). The tip separates
 * only when the deformation d itself falls below 0 (separations); the next
 * contact made is then an impact. Without damping the two coincide. */
typedef struct vf_sim_summary {
    double force_mean_n;     /* exact time mean over the tail */
    double force_min_n, force_max_n; /* over the tail, 0 while not pushing */
    long contact_losses;     /* whole run: times the force fell to 0 (tip may still touch) */
    long contacts_made;      /* whole run: times the force started again, impact or not */
    long tail_contacts_made;
    double impacts_per_s;    /* contacts made per second over the tail */
    long cycles;             /* simulated */
    long tail_cycles;
    long events;             /* mode switches, whole run */
    double drift_per_cycle_m;/* platform displacement per cycle over the tail */
    double x_platform_end_m;
    long separations;        /* whole run: times the tip left the object (d fell below 0) */
    long tail_separations;   /* the same over the tail */
    double force_peak_n;     /* whole run: the largest force, what a flexure's stress
                                check needs (the transient may exceed the tail's max) */
    double t_peak_s;         /* when it was reached */
    double t_end_s;          /* the simulated time, cycles x 2 pi / omega */
    int tail_attached;       /* 1 if the force stayed above 0 over the whole tail: a
                                push that holds on; 0 if it fell to 0 (the contact
                                opens, or the tip only grazes) or with no target */
    double speed_m_s;        /* platform speed over the tail, drift per cycle / period */
} vf_sim_summary;

/* Runs from rest at t = 0 (theta = 0) with the platform gap_m behind the
 * object. `row_cb` may be NULL; it gets event rows and, if
 * samples_per_cycle > 0, uniform samples. Bounded: every phase search
 * is (signal.h), and a cycle holds at most max_events_per_cycle events.
 * Returns VF_OK with *out filled (finite, 0 <= min <= mean <= max up to
 * the rounding of the mean's sum), or a failure with every number of *out
 * NaN and every count 0 (README: errors and outputs):
 * VF_ERR_RESONANCE, VF_ERR_PRECISION (a phase that cannot be represented
 * or whose next event cannot be decided: b or k at extreme values),
 * VF_ERR_BUDGET, VF_ERR_EVENT_LIMIT, VF_ERR_INTERRUPTED or an input error. */
VF_API vf_status vf_simulate(const vf_params *p, const vf_sim_options *o,
                      vf_sim_callback row_cb, void *user,
                      vf_sim_summary *out);

VF_API const char *vf_sim_event_str(vf_sim_event e);

#ifdef __cplusplus
}
#endif

#endif
