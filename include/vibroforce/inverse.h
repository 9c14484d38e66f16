/* inverse.h - the design questions of docs/model.md sections 5-6: the critical
 * stiffness k_c (Fig. 11; the permissible range is 0 < k < k_c) and the
 * motor speed whose certified steady state has a target mean force
 * (eq 31, Fig. 15).
 */
#ifndef VIBROFORCE_INVERSE_H
#define VIBROFORCE_INVERSE_H

#include "vibroforce/steady.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct vf_kc {
    vf_status status;
    double k_c_n_per_m;      /* largest k with a certified steady state */
    vf_status beyond;        /* the check that fails just above k_c */
    vf_steady at_kc;         /* the certified state at k_c */
    double theta_force_min_rad; /* where the contact force touches 0 at k_c: the
                               motor angle of its minimum in the reverse slip
                               (paper's shape with damping; NaN otherwise) */
} vf_kc;

/* k_c at p->omega_rad_s and p->b_n_s_per_m (p->k_n_per_m is ignored), to
 * 1e-10 relative. VF_ERR_BELOW_ONSET at or below the locomotion onset,
 * VF_ERR_NO_PERMISSIBLE_K if not even a very soft manipulator stays
 * attached, VF_ERR_STATIC_PUSH where the push is static for every k.
 * Continuation from a soft manipulator upward, then false position on
 * the attachment margin, with the certification deciding each side. */
VF_API vf_status vf_kc_compute(vf_steady_workspace *ws, const vf_params *p,
                        const vf_steady_options *o, vf_kc *out);

/* The same, marching up from `ok`, a certified state at p's k (the last
 * attached point of a sweep along k). */
VF_API vf_status vf_kc_from_state(vf_steady_workspace *ws, const vf_params *p,
                           const vf_steady_options *o, const vf_steady *ok, vf_kc *out);

/* The same, starting just below `near`, the k_c of a neighbouring speed or
 * damping (NULL or not ok: as vf_kc_compute). */
VF_API vf_status vf_kc_compute_from(vf_steady_workspace *ws, const vf_params *p,
                             const vf_steady_options *o, const vf_kc *near, vf_kc *out);

/* Certified mean force over the speed range (onset, lift-off) at fixed
 * k and b, computed once and reused for any number of target forces. */
#define VF_OMEGA_SCAN_N 64
typedef struct vf_omega_scan {
    vf_params p;
    double onset_rad_s; /* the scan starts just above it */
    int n;
    double omega_rad_s[VF_OMEGA_SCAN_N];
    vf_steady state[VF_OMEGA_SCAN_N];
    /* where state[i] is certified and the speed below it (the onset for
     * i = 0) is not: the lowest certified speed between them and its state
     * (bisection on the certification), else NaN */
    double edge_rad_s[VF_OMEGA_SCAN_N];
    vf_steady edge[VF_OMEGA_SCAN_N];
} vf_omega_scan;

VF_API vf_status vf_omega_scan_compute(vf_steady_workspace *ws, const vf_params *p,
                                const vf_steady_options *o, vf_omega_scan *scan);

typedef struct vf_omega_result {
    vf_status status;
    double omega_rad_s;
    vf_steady state;  /* certified steady state at omega */
    int iterations;   /* of the 7-unknown Ceres solve */
} vf_omega_result;

/* The lowest speed whose certified steady state has mean force F. The
 * scan's certified speeds form branches; where a branch starts between
 * scan points (k_c rises with omega from 0 at the onset), its lower edge
 * is found by bisection on the certification, so no speed is missed for
 * lack of a scan point. In the bracket: eq 31 solved by Ceres with omega as
 * the seventh unknown (the paper's shape), else Brent's method on the
 * certified mean force (every shape). Statuses: VF_ERR_FORCE_UNREACHABLE
 * above every certified force below lift-off, VF_ERR_FORCE_BELOW_ONSET
 * below every certified force when the lowest branch starts at the onset,
 * VF_ERR_DETACHES when F is below the force at the lower edge of every
 * branch (lower speeds: k past k_c), VF_ERR_STATIC_PUSH when the speeds
 * below that edge give a static push (steady.h) instead. This assumes the certified mean force
 * rises with omega along a branch, as it does in the paper's model. */
VF_API vf_status vf_omega_for_force(vf_steady_workspace *ws, const vf_omega_scan *scan,
                             const vf_steady_options *o, double force_n,
                             vf_omega_result *out);

/* The permissible stiffness range for a target mean force (the question
 * "which k can push F?"): at each k of a log grid the speed for F
 * (vf_omega_for_force; certified, so attached: k < k_c at that speed) and
 * k_c at that speed; the edges of the block of k that have such a speed
 * are refined by bisection in log k to 1e-6 relative. With max_ripple > 0
 * also the block whose ripple at its speed is <= max_ripple. */
#define VF_K_FOR_FORCE_N 37 /* 0.1 to 1e8 N/m, 4 per decade */
typedef struct vf_k_for_force_point {
    double k_n_per_m;
    vf_status status;       /* of the speed for F at this k */
    double omega_rad_s;     /* the speed for F (NaN unless ok) */
    double k_c_n_per_m;     /* k_c at that speed and b (NaN if not computed) */
    double ripple;          /* at that speed */
} vf_k_for_force_point;

typedef struct vf_k_for_force {
    vf_status status;        /* VF_OK: a range was found; else the status of every k */
    double force_n, max_ripple;
    double k_lo_n_per_m, k_hi_n_per_m; /* the first block of k with a speed for F */
    int lo_open;             /* the block starts at the grid's softest k: it goes on below */
    int hi_open;             /* it ends at the grid's stiffest k */
    vf_status beyond_hi;     /* the status just above k_hi */
    vf_k_for_force_point at_lo, at_hi; /* the speed, k_c and ripple at the edges */
    double k_ripple_lo_n_per_m, k_ripple_hi_n_per_m; /* ripple <= max_ripple: NaN if none */
    vf_k_for_force_point at_ripple_hi;
    int n;
    vf_k_for_force_point pt[VF_K_FOR_FORCE_N];
} vf_k_for_force;

/* p's k and omega are ignored. On failure *out holds the grid (pt) with
 * each point's status and NaN edges. */
VF_API vf_status vf_k_range_for_force(vf_steady_workspace *ws, const vf_params *p,
                                      const vf_steady_options *o, double force_n,
                                      double max_ripple, vf_k_for_force *out);

#ifdef __cplusplus
}
#endif

#endif
