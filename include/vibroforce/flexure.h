/* flexure.h - the cantilever sheet that gives the needle its stiffness
 * (the paper's eqs 32-35, MODEL.md section 7):
 *   P = 3 E I / l^3 dz,  I = B t^3 / 12,  so  k = E B t^3 / (4 l^3),
 * and the tip stress at a force P, sigma = 6 P l / (B t^2).
 * B is the sheet's width (the paper's "b", not the damping).
 */
#ifndef VIBROFORCE_FLEXURE_H
#define VIBROFORCE_FLEXURE_H

#include "vibroforce/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vf_flexure_unknown {
    VF_FLEX_NONE = 0, /* all four given: compute k */
    VF_FLEX_E,
    VF_FLEX_LENGTH,
    VF_FLEX_THICKNESS,
    VF_FLEX_WIDTH
} vf_flexure_unknown;

typedef struct vf_flexure {
    double E_pa, length_m, thickness_m, width_m;
    double k_n_per_m;
} vf_flexure;

/* Fills the one field named by `unknown` (or k when VF_FLEX_NONE) from the
 * others; every given value must be finite and > 0. VF_ERR_INVALID_INPUT,
 * with NaN in that field, if a value is not, or if the result lies beyond
 * the range of normal doubles (above ~1.8e308 or below ~2.2e-308: E = 1e300
 * with l = 1e-300). Intermediate over- and underflow alone does not lose a
 * result. */
VF_API vf_status vf_flexure_solve(vf_flexure *f, vf_flexure_unknown unknown);

/* sigma = 6 P l / (B t^2), Pa; inf or a value below DBL_MIN (the caller
 * must refuse it) only if the stress itself is beyond the range of doubles */
VF_API double vf_flexure_tip_stress_pa(const vf_flexure *f, double force_n);

#ifdef __cplusplus
}
#endif

#endif
