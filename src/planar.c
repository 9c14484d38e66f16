/* planar.c - the planar platform's inputs (planar.h; docs/model.md section
 * 12.1): defaults, validation, the normal reactions of the statics of
 * section 13.2 with their exact range over the motion (lift-off of a
 * contact point), and the speed at which the first contact point lifts off.
 */
#include "vibroforce/planar.h"

#include <math.h>
#include <string.h>

#include "internal.h"
#include "planar_model.h"

const char *vf_sense_str(vf_sense s)
{
    return s == VF_SENSE_SAME ? "same" : (s == VF_SENSE_OPPOSITE ? "opposite" : "?");
}

vf_status vf_sense_parse(const char *text, vf_sense *s)
{
    if (strcmp(text, "same") == 0) {
        *s = VF_SENSE_SAME;
        return VF_OK;
    }
    if (strcmp(text, "opposite") == 0) {
        *s = VF_SENSE_OPPOSITE;
        return VF_OK;
    }
    return VF_ERR_INVALID_INPUT;
}

void vf_planar_default(vf_planar *pl)
{
    pl->l_m = 0.05;
    pl->h0_m = 0.004;
    pl->motor_x_m = 0.0;
    pl->motor_y_m = 0.05 / 4.0;
    pl->inertia_kg_m2 = 0.0;
    pl->omega_d_rad_s = 900.0;
    pl->omega_e_rad_s = 900.0;
    pl->sense = VF_SENSE_OPPOSITE;
    pl->phase_rad = 0.0;
}

const char *vf_planar_field_name(vf_planar_field f)
{
    static const char *const names[] = {"l",       "h0",      "motor-x", "motor-y", "inertia",
                                        "omega-d", "omega-e", "sense",   "phase"};
    return (f >= VF_PLANAR_L && f <= VF_PLANAR_PHASE) ? names[f] : "";
}

double vf_planar_inertia_kg_m2(const vf_params *p, const vf_planar *pl)
{
    return pl->inertia_kg_m2 > 0.0 ? pl->inertia_kg_m2 : p->M_kg * pl->l_m * pl->l_m / 12.0;
}

static const char *const contact_name[3] = {"A", "B", "C"};

/* the amplitude of N_i over the motion: one cycle at the fixed phase for
 * equal speeds, every combination of the two angles otherwise */
static void normal_extremes(const pl_model *m, const vf_planar *pl, double mn[3], double mx[3])
{
    double n0[3], aD[3], bD[3], aE[3], bE[3];
    pl_normal_coeffs(m, n0, aD, bD, aE, bE);
    const int equal = pl->omega_d_rad_s == pl->omega_e_rad_s;
    /* theta_D = sd (theta + P) at equal speeds */
    const double P = pl->phase_rad, cp = cos(P), sp = sin(P), s = m->sd;
    for (int i = 0; i < 3; ++i) {
        double amp;
        if (equal) {
            /* aD cos(th + P) + bD s sin(th + P) + aE cos th + bE sin th */
            const double C = aD[i] * cp + bD[i] * s * sp + aE[i];
            const double D = -aD[i] * sp + bD[i] * s * cp + bE[i];
            amp = hypot(C, D);
        } else {
            amp = hypot(aD[i], bD[i]) + hypot(aE[i], bE[i]);
        }
        mn[i] = n0[i] - amp;
        mx[i] = n0[i] + amp;
    }
}

void vf_planar_normals(const vf_params *p, const vf_planar *pl, double thd, double the,
                       double N[3])
{
    pl_model m;
    pl_model_init(&m, p, pl);
    pl_drive d;
    pl_drive_at(&m, thd, the, &d);
    memcpy(N, d.N, sizeof d.N);
}

void vf_planar_normal_range(const vf_params *p, const vf_planar *pl, double mn[3], double mx[3])
{
    pl_model m;
    pl_model_init(&m, p, pl);
    normal_extremes(&m, pl, mn, mx);
}

static double min_normal_at(const vf_params *p, const vf_planar *pl, double w)
{
    vf_planar q = *pl;
    q.omega_d_rad_s = q.omega_e_rad_s = w;
    double mn[3], mx[3];
    vf_planar_normal_range(p, &q, mn, mx);
    return fmin(mn[0], fmin(mn[1], mn[2]));
}

double vf_planar_liftoff_omega_rad_s(const vf_params *p, const vf_planar *pl)
{
    /* the smallest normal reaction falls with the speed (the amplitudes grow
     * as omega^2); bisection between 0 and twice the 1-D lift-off speed */
    double lo = 0.0, hi = 2.0 * vf_omega_liftoff_rad_s(p);
    if (min_normal_at(p, pl, hi) > 0.0)
        return INFINITY;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (min_normal_at(p, pl, mid) > 0.0)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

static vf_status bad(vf_planar_field f, vf_planar_field *field, char *msg, size_t n,
                     const char *text, double v)
{
    if (field)
        *field = f;
    vf_msg(msg, n, text, v);
    return VF_ERR_INVALID_INPUT;
}

/* The length of pl that field f names (h0, motor-x, motor-y or l) */
static double *length_of(vf_planar *pl, vf_planar_field f)
{
    return f == VF_PLANAR_H0        ? &pl->h0_m
           : f == VF_PLANAR_MOTOR_X ? &pl->motor_x_m
           : f == VF_PLANAR_MOTOR_Y ? &pl->motor_y_m
                                    : &pl->l_m;
}

/* No speed keeps contact point `point` loaded: the geometry is at fault.
 * Names (in *field and msg) the first length that, at its default, would
 * let the requested speeds stand, or else the first that is not its
 * default; 0 if every length is its default. `falls`: what the reaction
 * does, for the message. */
static int blame_length(const vf_params *p, const vf_planar *pl, const char *point,
                        const char *falls, vf_planar_field *field, char *msg, size_t n)
{
    static const vf_planar_field cand[] = {VF_PLANAR_H0, VF_PLANAR_MOTOR_X, VF_PLANAR_MOTOR_Y,
                                           VF_PLANAR_L};
    const size_t nc = sizeof cand / sizeof cand[0];
    vf_planar def, given = *pl;
    vf_planar_default(&def);
    for (size_t c = 0; c < nc; ++c) {
        vf_planar q = *pl;
        const double v = *length_of(&given, cand[c]), d0 = *length_of(&def, cand[c]);
        *length_of(&q, cand[c]) = d0;
        double qn[3], qx[3];
        vf_planar_normal_range(p, &q, qn, qx);
        if (qn[0] > 0.0 && qn[1] > 0.0 && qn[2] > 0.0 && v != d0) {
            if (field)
                *field = cand[c];
            vf_msg(msg, n,
                   "contact point %s lifts off at every speed: with %s = %.6g m its normal "
                   "reaction %s (at the default %.6g m the speeds given keep every point "
                   "loaded)",
                   point, vf_planar_field_name(cand[c]), v, falls, d0);
            return 1;
        }
    }
    /* more than one length at fault */
    for (size_t c = 0; c < nc; ++c) {
        const double v = *length_of(&given, cand[c]);
        if (v != *length_of(&def, cand[c])) {
            if (field)
                *field = cand[c];
            vf_msg(msg, n,
                   "contact point %s lifts off at every speed: its normal reaction %s with %s = "
                   "%.6g m and the other lengths given",
                   point, falls, vf_planar_field_name(cand[c]), v);
            return 1;
        }
    }
    return 0;
}

static vf_status validate(const vf_params *p, const vf_planar *pl, vf_planar_field *field,
                          char *msg, size_t n);

vf_status vf_planar_validate(const vf_params *p, const vf_planar *pl, vf_error *err)
{
    vf_error_clear(err);
    /* the platform first: the one check of the model's fields, and the
     * one friction rule (params.h) */
    vf_status rc = vf_params_validate(p, VF_PARAM_PLATFORM, err);
    if (rc == VF_OK)
        rc = vf_params_check_friction(p, err);
    if (rc != VF_OK)
        return VF_ERR_INVALID_INPUT;
    vf_planar_field f = VF_PLANAR_NONE;
    rc = validate(p, pl, &f, vf_error_buf(err), vf_error_size(err));
    if (rc != VF_OK)
        vf_error_input(err, VF_INPUT_PLANAR, f, vf_planar_field_name(f));
    return rc;
}

static vf_status validate(const vf_params *p, const vf_planar *pl, vf_planar_field *field,
                          char *msg, size_t n)
{
    if (!(pl->l_m > 0.0) || !isfinite(pl->l_m))
        return bad(VF_PLANAR_L, field, msg, n, "must be > 0 m, got %.17g", pl->l_m);
    if (!(pl->h0_m >= 0.0) || !isfinite(pl->h0_m))
        return bad(VF_PLANAR_H0, field, msg, n, "must be >= 0 m, got %.17g", pl->h0_m);
    if (!isfinite(pl->motor_x_m))
        return bad(VF_PLANAR_MOTOR_X, field, msg, n, "must be finite, got %.17g",
                   pl->motor_x_m);
    if (!(pl->motor_y_m > 0.0) || !isfinite(pl->motor_y_m))
        return bad(VF_PLANAR_MOTOR_Y, field, msg, n,
                   "must be > 0 m (the motors sit at +-motor-y), got %.17g", pl->motor_y_m);
    if (!(pl->inertia_kg_m2 >= 0.0) || !isfinite(pl->inertia_kg_m2))
        return bad(VF_PLANAR_INERTIA, field, msg, n,
                   "must be >= 0 kg m^2 (0: a uniform plate, M l^2 / 12), got %.17g",
                   pl->inertia_kg_m2);
    {
        /* the yaw inertia in units of M ell^2 (ell = l / sqrt 3, where the
         * contact points sit): 1/4 for the default plate; far beyond 1 the
         * body cannot turn in any time the simulation resolves */
        const double ell = pl->l_m / sqrt(3.0), I = vf_planar_inertia_kg_m2(p, pl);
        const double rel = I / (p->M_kg * ell * ell);
        if (!isfinite(I) || !(rel <= 1e6)) {
            if (field)
                *field = pl->inertia_kg_m2 > 0.0 ? VF_PLANAR_INERTIA : VF_PLANAR_L;
            if (pl->inertia_kg_m2 > 0.0)
                vf_msg(msg, n,
                       "must be at most 1e6 M (l / sqrt 3)^2 = %.6g kg m^2 for this platform "
                       "(a body that stiff against turning is not resolved), got %.17g",
                       1e6 * p->M_kg * ell * ell, pl->inertia_kg_m2);
            else
                vf_msg(msg, n, "the platform's inertia M l^2 / 12 overflows at l = %.17g m",
                       pl->l_m);
            return VF_ERR_INVALID_INPUT;
        }
    }
    if (!(pl->omega_d_rad_s > 0.0) || !isfinite(pl->omega_d_rad_s))
        return bad(VF_PLANAR_OMEGA_D, field, msg, n, "must be > 0 rad/s, got %.17g",
                   pl->omega_d_rad_s);
    if (!(pl->omega_e_rad_s > 0.0) || !isfinite(pl->omega_e_rad_s))
        return bad(VF_PLANAR_OMEGA_E, field, msg, n, "must be > 0 rad/s, got %.17g",
                   pl->omega_e_rad_s);
    if (pl->sense != VF_SENSE_SAME && pl->sense != VF_SENSE_OPPOSITE) {
        if (field)
            *field = VF_PLANAR_SENSE;
        vf_msg(msg, n, "must be same or opposite");
        return VF_ERR_INVALID_INPUT;
    }
    if (!(pl->phase_rad >= 0.0 && pl->phase_rad < VF_TWO_PI))
        return bad(VF_PLANAR_PHASE, field, msg, n,
                   "must be in [0, 2 pi) rad (it is not wrapped), got %.17g", pl->phase_rad);
    double mn[3], mx[3];
    vf_planar_normal_range(p, pl, mn, mx);
    /* the least loaded point; a reaction that is not a number (a length
     * so large that its moments overflow) is the worst of all */
    int worst = 0;
    for (int i = 1; i < 3; ++i)
        if (!isnan(mn[worst]) && (isnan(mn[i]) || mn[i] < mn[worst]))
            worst = i;
    if (!(mn[worst] > 0.0)) {
        const vf_planar_field fast =
            pl->omega_d_rad_s >= pl->omega_e_rad_s ? VF_PLANAR_OMEGA_D : VF_PLANAR_OMEGA_E;
        if (field)
            *field = fast;
        const double wl = vf_planar_liftoff_omega_rad_s(p, pl);
        /* no speed keeps every point loaded: the geometry is at fault, and
         * the first of its lengths that, at its default, would let the
         * requested speeds stand is named */
        char falls[64];
        if (isnan(mn[worst]))
            vf_msg(falls, sizeof falls, "overflows (the moments are not finite)");
        else
            vf_msg(falls, sizeof falls, "falls to %.6g N", mn[worst]);
        if ((isnan(mn[worst]) || !(wl > 1e-6 * fmax(pl->omega_d_rad_s, pl->omega_e_rad_s))) &&
            blame_length(p, pl, contact_name[worst], falls, field, msg, n))
            return VF_ERR_INVALID_INPUT; /* no speed at all: the geometry */
        vf_msg(msg, n,
               "contact point %s lifts off: its normal reaction falls to %.6g N (every contact "
               "point must stay loaded; with this sense and phase both motors at one speed "
               "must stay below %.10g rad/s%s)",
               contact_name[worst], mn[worst], wl,
               pl->omega_d_rad_s == pl->omega_e_rad_s
                   ? ""
                   : "; at different speeds the two motors' angles drift through every "
                     "combination, so the bound is the sum of their amplitudes");
        return VF_ERR_LIFTOFF;
    }
    return VF_OK;
}
