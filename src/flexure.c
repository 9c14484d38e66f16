/* flexure.c - eqs 32-35: k = E B t^3 / (4 l^3) and its inversions for one
 * of E, l, t, B; tip stress sigma = 6 P l / (B t^2) (flexure.h). */
#include "vibroforce/flexure.h"

#include <math.h>

static int pos(double v) { return isfinite(v) && v > 0.0; }

vf_status vf_flexure_solve(vf_flexure *f, vf_flexure_unknown u)
{
    const double E = f->E_pa, l = f->length_m, t = f->thickness_m, B = f->width_m;
    const double k = f->k_n_per_m;
    if ((u != VF_FLEX_E && !pos(E)) || (u != VF_FLEX_LENGTH && !pos(l)) ||
        (u != VF_FLEX_THICKNESS && !pos(t)) || (u != VF_FLEX_WIDTH && !pos(B)) ||
        (u != VF_FLEX_NONE && !pos(k)))
        return VF_ERR_INVALID_INPUT;
    switch (u) {
    case VF_FLEX_NONE:
        f->k_n_per_m = E * B * t * t * t / (4.0 * l * l * l);
        break;
    case VF_FLEX_E:
        f->E_pa = 4.0 * k * l * l * l / (B * t * t * t);
        break;
    case VF_FLEX_LENGTH:
        f->length_m = cbrt(E * B * t * t * t / (4.0 * k));
        break;
    case VF_FLEX_THICKNESS:
        f->thickness_m = cbrt(4.0 * k * l * l * l / (E * B));
        break;
    case VF_FLEX_WIDTH:
        f->width_m = 4.0 * k * l * l * l / (E * t * t * t);
        break;
    default:
        return VF_ERR_INVALID_INPUT;
    }
    return VF_OK;
}

double vf_flexure_tip_stress_pa(const vf_flexure *f, double P)
{
    return 6.0 * P * f->length_m / (f->width_m * f->thickness_m * f->thickness_m);
}
