/* kc_curve.h - the boundary of the permissible range, k_c(omega) at fixed
 * damping or k_c(b) at fixed speed (docs/model.md section 5, the paper's
 * Fig. 11), traced as a curve by pseudo-arclength continuation with
 * step-size control, the way MatCont and AUTO trace a fold.
 *
 * The curve lives in normalised coordinates u = (x - lo) / (hi - lo) for
 * x = omega (or log10 b, when lo > 0), v = log10(k) / 6. Each step
 * predicts along the tangent, then corrects on the line normal to it
 * through the prediction: there certification changes (attached on one
 * side; on the other the continued branch has F_min <= 0 or the solver
 * names the failing check) and the crossing is closed by Illinois false
 * position on the margin F_min / F_mean to 1e-14 in (u, v). The step
 * grows where the tangent turns little and shrinks where it turns much or
 * the corrector fails. Every point is a certified steady push on the
 * boundary's attached side. Along omega the curve is traced from hi down,
 * where k_c is large and well conditioned, and handed over in increasing
 * omega; its low end is bisected where k_c falls to 0.
 *
 * Where the boundary turns back (the tip of a band of detaching k that
 * closes), the trace names a fold and jumps to vf_kc's k_c just past it.
 */
#ifndef VIBROFORCE_KC_CURVE_H
#define VIBROFORCE_KC_CURVE_H

#include "vibroforce/steady.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vf_kc_axis {
    VF_KC_ALONG_OMEGA = 0, /* k_c(omega) at p's b */
    VF_KC_ALONG_B          /* k_c(b) at p's omega */
} vf_kc_axis;

typedef enum vf_kc_event {
    VF_KC_EV_NONE = 0,
    VF_KC_EV_ONSET,   /* the first point: the push onset, where k_c falls to 0 (no
                         stiffness stays attached below it); lo was below it */
    VF_KC_EV_START,   /* the first point, at lo */
    VF_KC_EV_SHAPE,   /* the cycle at k_c changed shape since the point before */
    VF_KC_EV_END,     /* the last point, at hi */
    VF_KC_EV_ZERO,    /* the last point, before hi: k_c falls to 0 just past it (along b,
                         the damper's force alone opens the contact) */
    VF_KC_EV_FOLD,    /* the boundary turns back here: it was the lower edge of a band of
                         detaching k whose tip this is, and k_c jumps just past it */
    VF_KC_EV_JUMP,    /* the first point past a fold, found by vf_kc */
    VF_KC_EV_INF,     /* the last point: no finite k_c here (attached up to 1e9 N/m, as
                         vf_kc reports); k_c_n_per_m is inf, at_kc the state at the
                         largest k tried */
    VF_KC_EV_STOPPED  /* the curve could not be continued: status says why */
} vf_kc_event;

VF_API const char *vf_kc_event_str(vf_kc_event e);

typedef struct vf_kc_point {
    double omega_rad_s;
    double b_n_s_per_m;
    double k_c_n_per_m;
    double step;          /* the arclength step that reached it, normalised (u, v) units */
    int solves;           /* steady solves the corrector took */
    vf_kc_event event;
    vf_status status;     /* VF_OK; for VF_KC_EV_STOPPED, why the curve ends; for
                             VF_KC_EV_ONSET (EV_ZERO), VF_OK if no k stays attached
                             just below (above),
                             else the status that left it undecided there */
    vf_steady at_kc;      /* the certified push at the point */
} vf_kc_point;

/* Called for each point in order; a nonzero return stops the trace with
 * VF_ERR_INTERRUPTED. */
typedef int (*vf_kc_curve_fn)(void *user, const vf_kc_point *pt);

/* Traces k_c along `axis` from lo to hi (p's k is ignored, and so is the
 * traced parameter). If k_c does not exist at lo (lo at or below the
 * locomotion onset, or between it and the push onset), the curve starts
 * at the push onset, found by bisection to 1e-8 of the range. Needs
 * lo < hi, finite; along omega 0 < lo, hi < omega_liftoff (else
 * VF_ERR_LIFTOFF) and hi above the locomotion onset (else
 * VF_ERR_BELOW_ONSET); along b 0 <= lo. Returns VF_OK if the curve reached
 * hi, else the status of the point where it stopped (or of the start). */
VF_API vf_status vf_kc_curve(vf_steady_workspace *ws, const vf_params *p, const vf_steady_options *o,
                      vf_kc_axis axis, double lo, double hi, vf_kc_curve_fn cb, void *user);

#ifdef __cplusplus
}
#endif

#endif
