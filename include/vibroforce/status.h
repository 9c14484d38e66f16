/* status.h - the one result code of every vibroforce call.
 *
 * Convention (after CVODE, whose CV_SUCCESS is 0 and whose failures are
 * negative; NLopt's successes count from 1): VF_OK is 0, failures are
 * negative. A steady state that fails a physical check (docs/model.md
 * section 5) is a failure code naming that check, never a number that
 * looks like a result.
 */
#ifndef VIBROFORCE_STATUS_H
#define VIBROFORCE_STATUS_H

#include "vibroforce/export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vf_status {
    VF_OK = 0,                    /* computed and, where it applies, certified */

    /* input */
    VF_ERR_INVALID_INPUT = -1,    /* a parameter is non-finite or out of its domain */
    VF_ERR_LIFTOFF = -2,          /* omega >= omega_liftoff: the platform would hop */
    VF_ERR_RESONANCE = -3,        /* b = 0 and k = M omega^2: no periodic particular solution */
    VF_ERR_NO_MEMORY = -4,        /* an allocation failed */
    VF_ERR_IO = -5,               /* a file could not be read or written */
    VF_ERR_PRECISION = -6,        /* the parameters are so extreme that the closed forms lose
                                     the digits a check needs (or overflow): no verdict */
    VF_ERR_BUDGET = -7,           /* a closed-form search ran out of its step budget (thousands
                                     of oscillations per cycle): no verdict */

    /* steady state (docs/model.md section 5): which check failed */
    VF_ERR_NOT_CONVERGED = -10,   /* residuals of (22)-(27) not at solver tolerance */
    VF_ERR_BELOW_ONSET = -11,     /* omega at or below the locomotion onset: no steady push */
    VF_ERR_DETACHES = -12,        /* x1 <= 0 or k x + b v <= 0 somewhere: contact lost */
    VF_ERR_PHASE_ORDER = -13,     /* not theta1 < theta2 < theta3 < theta1 + 2 pi */
    VF_ERR_VELOCITY_SIGN = -14,   /* v changes sign inside the forward or reverse phase */
    VF_ERR_STICK_VIOLATED = -15,  /* static friction cannot hold during the stick interval */
    VF_ERR_NO_REVERSE_SLIP = -16, /* at theta2 the platform would stick, not reverse */
    VF_ERR_FALLING_SIDE = -17,    /* (23) solved on its falling side: friction was broken earlier */
    VF_ERR_NO_STICK = -18,        /* theta3 >= theta1 + 2 pi: the platform never sticks, so the
                                     assumed cycle (Fig. 10) does not exist */
    VF_ERR_STATIC_PUSH = -19,     /* backward friction never breaks: the platform only slips
                                     forward, ratchets the manipulator up to its forward
                                     breakaway limit and then stays stuck (no slipping cycle) */
    VF_ERR_SUBHARMONIC = -29,     /* no one-cycle push found, and the simulator settles into an
                                     attached push that repeats every n = 2..40 cycles
                                     (period_cycles; its forces are the simulator's) */

    /* inverse questions */
    VF_ERR_FORCE_UNREACHABLE = -20, /* no speed below lift-off gives that mean force */
    VF_ERR_FORCE_BELOW_ONSET = -21, /* the force would need a speed below the onset */
    VF_ERR_NO_PERMISSIBLE_K = -22,  /* no stiffness keeps the manipulator attached */
    VF_ERR_INFEASIBLE = -23,        /* a design problem has no point meeting every constraint */
    VF_ERR_NO_LOCOMOTION = -24,     /* net locomotion would need a speed at or above lift-off */
    VF_ERR_UNIDENTIFIABLE = -25,    /* a fit: the data cannot determine a combination of the
                                       fitted parameters (rank-deficient Jacobian) */
    VF_ERR_FIT_START = -26,         /* a fit: a run has no certified steady push (or k_c) at
                                       the starting parameters, so it cannot be started */
    VF_ERR_FIT_NOT_CERTIFIED = -27, /* a fit: at the fitted parameters a run's cycle (or k_c)
                                       is not certified */

    /* simulation */
    VF_ERR_EVENT_LIMIT = -30,     /* too many mode switches in one cycle (chattering) */
    VF_ERR_INTERRUPTED = -31,     /* a caller-supplied callback asked to stop */

    /* the planar platform (docs/model.md section 13) */
    VF_ERR_NOT_PERIODIC = -40     /* the motion did not repeat within the cycle budget, or
                                     the motor speeds have no common period within it */
} vf_status;

/* Short machine token, e.g. "ok", "below_onset": used in CSV and JSON. */
VF_API const char *vf_status_str(vf_status status);

/* One sentence for people. */
VF_API const char *vf_status_message(vf_status status);

/* Which input a check or a parser rejected, and why: the one shape in
 * which every function of the library that validates or parses input
 * reports (params.h, planar.h, design.h, grid.h, study.h, uq.h, fit.h).
 * Such a function takes a vf_error * last, which may be NULL; on VF_OK it
 * leaves it as vf_error_clear does, on a failure it fills it in.
 *   kind, id: what `id` indexes (VF_INPUT_NONE: the input as a whole, or
 *             a text that has no field of its own, such as one grid axis
 *             or one distribution; id is then -1);
 *   name:     that input's flag name, as the command line spells it ("k",
 *             "mu-static-forward", "force-tol", "omega-d"), "" for none;
 *   message:  what is wrong, starting with the problem, not the name
 *             ("must be > 0 kg, got -1").
 * A caller that knows where the input came from (a file and line, a flag)
 * adds that; the library does not know it. */
typedef enum vf_input_kind {
    VF_INPUT_NONE = 0,
    VF_INPUT_PARAM,  /* id: a vf_param_field (params.h) */
    VF_INPUT_PLANAR, /* id: a vf_planar_field (planar.h) */
    VF_INPUT_DESIGN, /* id: -1; name: the design option ("force-tol", "b-range") */
    VF_INPUT_AXIS,   /* id: a study axis (study.h: VF_AX_*) */
    VF_INPUT_FIT     /* id: -1; name: the fitted parameter or option */
} vf_input_kind;

typedef struct vf_error {
    vf_input_kind kind;
    int id;
    char name[64];
    char message[1024];
} vf_error;

/* kind VF_INPUT_NONE, id -1, empty name and message; NULL is ignored */
VF_API void vf_error_clear(vf_error *err);

#ifdef __cplusplus
}
#endif

#endif
