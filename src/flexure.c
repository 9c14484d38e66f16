/* flexure.c - eqs 32-35: k = E B t^3 / (4 l^3) and its inversions for one
 * of E, l, t, B; tip stress sigma = 6 P l / (B t^2) (flexure.h).
 *
 * Each is first evaluated as written. Where that over- or underflows on
 * the way (E = 1e300 with l = 1e-300 gives l^3 = 0 and E t^3 = inf), the
 * same product is formed again from the mantissas and exponents apart, so
 * that only a result that itself lies beyond the range of normal doubles is
 * lost; that one is refused, never returned as inf or 0. */
#include "vibroforce/flexure.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

static int pos(double v) { return isfinite(v) && v > 0.0; }

static int normal_pos(double v) { return isfinite(v) && v >= DBL_MIN; }

/* c * prod v[i]^pw[i] (cube-rooted if root3) with the exponents kept
 * apart from the mantissas: exact to a few roundings, whatever the
 * exponents; ldexp gives inf or a subnormal only if the result is so */
static double scaled(double c, const double *v, const int *pw, int n, int root3)
{
    int e;
    double m = frexp(c, &e);
    for (int i = 0; i < n; ++i) {
        int ei;
        const double mi = frexp(v[i], &ei);
        for (int j = 0; j < abs(pw[i]); ++j) {
            int em;
            m = frexp(pw[i] > 0 ? m * mi : m / mi, &em);
            e += (pw[i] > 0 ? ei : -ei) + em;
        }
    }
    if (root3) {
        const int q = (e >= 0) ? e / 3 : -((-e + 2) / 3); /* floor(e / 3) */
        m = cbrt(ldexp(m, e - 3 * q));
        e = q;
    }
    return ldexp(m, e);
}

vf_status vf_flexure_solve(vf_flexure *f, vf_flexure_unknown u)
{
    const double E = f->E_pa, l = f->length_m, t = f->thickness_m, B = f->width_m;
    const double k = f->k_n_per_m;
    if ((u != VF_FLEX_E && !pos(E)) || (u != VF_FLEX_LENGTH && !pos(l)) ||
        (u != VF_FLEX_THICKNESS && !pos(t)) || (u != VF_FLEX_WIDTH && !pos(B)) ||
        (u != VF_FLEX_NONE && !pos(k)))
        return VF_ERR_INVALID_INPUT;
    double r, *dst;
    switch (u) {
    case VF_FLEX_NONE:
        r = E * B * t * t * t / (4.0 * l * l * l);
        dst = &f->k_n_per_m;
        if (!normal_pos(r))
            r = scaled(0.25, (const double[]){E, B, t, l}, (const int[]){1, 1, 3, -3}, 4, 0);
        break;
    case VF_FLEX_E:
        r = 4.0 * k * l * l * l / (B * t * t * t);
        dst = &f->E_pa;
        if (!normal_pos(r))
            r = scaled(4.0, (const double[]){k, l, B, t}, (const int[]){1, 3, -1, -3}, 4, 0);
        break;
    case VF_FLEX_LENGTH:
        r = cbrt(E * B * t * t * t / (4.0 * k));
        dst = &f->length_m;
        if (!normal_pos(r))
            r = scaled(0.25, (const double[]){E, B, t, k}, (const int[]){1, 1, 3, -1}, 4, 1);
        break;
    case VF_FLEX_THICKNESS:
        r = cbrt(4.0 * k * l * l * l / (E * B));
        dst = &f->thickness_m;
        if (!normal_pos(r))
            r = scaled(4.0, (const double[]){k, l, E, B}, (const int[]){1, 3, -1, -1}, 4, 1);
        break;
    case VF_FLEX_WIDTH:
        r = 4.0 * k * l * l * l / (E * t * t * t);
        dst = &f->width_m;
        if (!normal_pos(r))
            r = scaled(4.0, (const double[]){k, l, E, t}, (const int[]){1, 3, -1, -3}, 4, 0);
        break;
    default:
        return VF_ERR_INVALID_INPUT;
    }
    if (!normal_pos(r)) {
        *dst = NAN;
        return VF_ERR_INVALID_INPUT;
    }
    *dst = r;
    return VF_OK;
}

double vf_flexure_tip_stress_pa(const vf_flexure *f, double P)
{
    const double l = f->length_m, B = f->width_m, t = f->thickness_m;
    double s = 6.0 * P * l / (B * t * t);
    if (pos(P) && pos(l) && pos(B) && pos(t) && !normal_pos(s))
        s = scaled(6.0, (const double[]){P, l, B, t}, (const int[]){1, 1, -1, -2}, 4, 0);
    return s;
}

vf_status vf_flexure_load_at(const vf_flexure *f, double P, double yield_pa, vf_flexure_load *out)
{
    out->force_n = P;
    out->stress_pa = vf_flexure_tip_stress_pa(f, P);
    out->deflection_m = P / f->k_n_per_m;
    out->safety_factor = yield_pa > 0.0 ? yield_pa / out->stress_pa : NAN;
    if (!normal_pos(out->stress_pa) || !normal_pos(out->deflection_m) ||
        (yield_pa > 0.0 && !normal_pos(out->safety_factor)))
        return VF_ERR_INVALID_INPUT;
    return VF_OK;
}
