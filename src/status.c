/* status.c - names and messages of the vf_status codes (status.h). */
#include "vibroforce/status.h"

#include <stdio.h>

#include "internal.h"

typedef struct {
    vf_status code;
    const char *token;
    const char *message;
} status_row;

static const status_row rows[] = {
    {VF_OK, "ok", "computed and certified"},
    {VF_ERR_INVALID_INPUT, "invalid_input", "a parameter is non-finite or outside its domain"},
    {VF_ERR_LIFTOFF, "liftoff", "the motor speed is at or above lift-off: the platform would hop"},
    {VF_ERR_RESONANCE, "resonance", "undamped manipulator driven exactly at its natural frequency"},
    {VF_ERR_NO_MEMORY, "no_memory", "out of memory"},
    {VF_ERR_IO, "io_error", "a file could not be read or written"},
    {VF_ERR_PRECISION, "precision_lost", "the parameters are so extreme that the closed-form solution loses the digits the check needs: no verdict"},
    {VF_ERR_BUDGET, "work_limit", "a search of the closed-form solution ran out of its step budget (far too many oscillations per cycle): no verdict"},
    {VF_ERR_NOT_CONVERGED, "not_converged", "the steady-state equations (22)-(27) were not solved to tolerance"},
    {VF_ERR_BELOW_ONSET, "below_onset", "the speed is at or below the locomotion onset: the platform cannot sustain a push"},
    {VF_ERR_DETACHES, "detaches", "the manipulator would lose contact (minimum deformation or force <= 0)"},
    {VF_ERR_PHASE_ORDER, "phase_order", "the phase angles are not ordered theta1 < theta2 < theta3 < theta1 + 2 pi"},
    {VF_ERR_VELOCITY_SIGN, "velocity_sign", "the velocity changes sign inside a slip phase: not the assumed cycle"},
    {VF_ERR_STICK_VIOLATED, "stick_violated", "static friction cannot hold the platform during the stick interval"},
    {VF_ERR_NO_REVERSE_SLIP, "no_reverse_slip", "at theta2 the platform sticks instead of slipping back"},
    {VF_ERR_FALLING_SIDE, "falling_side", "slip onset (23) solved on its falling side"},
    {VF_ERR_STATIC_PUSH, "static_push", "backward friction never breaks: the platform ratchets forward until the manipulator force reaches the forward breakaway limit A sqrt(1 + mu_sf^2) - mu_sf W, then stays stuck pushing with at least that force (no slipping cycle)"},
    {VF_ERR_NO_STICK, "no_stick", "the platform never sticks (theta3 >= theta1 + 2 pi): the cycle assumed by eqs 22-27 does not exist"},
    {VF_ERR_FORCE_UNREACHABLE, "force_unreachable", "no speed below lift-off gives that mean force"},
    {VF_ERR_FORCE_BELOW_ONSET, "force_below_onset", "that mean force would need a speed below the locomotion onset"},
    {VF_ERR_NO_PERMISSIBLE_K, "no_permissible_k", "no stiffness keeps the manipulator attached at this speed"},
    {VF_ERR_INFEASIBLE, "infeasible", "no design meets every constraint"},
    {VF_ERR_NO_LOCOMOTION, "no_locomotion", "net locomotion would need a speed at or above lift-off"},
    {VF_ERR_UNIDENTIFIABLE, "unidentifiable", "the data cannot determine a combination of the fitted parameters (rank-deficient Jacobian)"},
    {VF_ERR_FIT_START, "start_not_certified", "a run has no certified steady push at the starting parameters: the fit cannot start from them"},
    {VF_ERR_FIT_NOT_CERTIFIED, "not_certified", "at the fitted parameters a run's cycle is not certified"},
    {VF_ERR_SUBHARMONIC, "subharmonic", "the simulator settles into a push that repeats only every few actuation cycles (period_cycles) and no one-cycle push was found: its forces are the simulator's"},
    {VF_ERR_EVENT_LIMIT, "event_limit", "too many mode switches in one cycle (chattering)"},
    {VF_ERR_INTERRUPTED, "interrupted", "stopped by the caller"},
    {VF_ERR_NOT_PERIODIC, "not_periodic", "the motion did not repeat within the cycle budget (or the two motor speeds have no common period within it)"},
};

static const status_row *find(vf_status s)
{
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i)
        if (rows[i].code == s)
            return &rows[i];
    return NULL;
}

const char *vf_status_str(vf_status s)
{
    const status_row *r = find(s);
    return r ? r->token : "unknown_status";
}

const char *vf_status_message(vf_status s)
{
    const status_row *r = find(s);
    return r ? r->message : "unknown status code";
}

void vf_msg(char *buf, size_t size, const char *fmt, ...)
{
    if (!buf || size == 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, size, fmt, ap);
    va_end(ap);
}

void vf_error_clear(vf_error *err)
{
    if (!err)
        return;
    err->kind = VF_INPUT_NONE;
    err->id = -1;
    err->name[0] = '\0';
    err->message[0] = '\0';
}

void vf_error_input(vf_error *err, vf_input_kind kind, int id, const char *name)
{
    if (!err)
        return;
    err->kind = kind;
    err->id = id;
    snprintf(err->name, sizeof err->name, "%s", name ? name : "");
}

char *vf_error_buf(vf_error *err)
{
    return err ? err->message : NULL;
}

size_t vf_error_size(const vf_error *err)
{
    return err ? sizeof err->message : 0;
}
