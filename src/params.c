/* params.c - defaults (Tables I and II), validation and the derived
 * quantities of MODEL.md section 2: A = 2 m r omega^2, W = (M + 2m) g and
 * the lift-off speed omega_liftoff = sqrt((M + 2m) g / (2 m r)) (A = W).
 */
#include "vibroforce/params.h"

#include <math.h>

#include "internal.h"

void vf_params_default(vf_params *p)
{
    p->M_kg = 0.12;           /* Table I */
    p->m_kg = 0.00021;        /* Table I, one motor */
    p->r_m = 0.00177;         /* Table I */
    p->mu = 0.5;              /* Table I */
    p->g_m_s2 = 9.81;
    p->k_n_per_m = 2.5e6;     /* Table II (stiff pin) */
    p->b_n_s_per_m = 200.0;   /* Table II */
    p->object_mass_kg = 0.001;/* Table II */
    p->omega_rad_s = 900.0;   /* Table II */
}

static const char *const names[VF_PARAM_COUNT] = {
    "M", "m", "r", "mu", "g", "k", "b", "object-mass", "omega"};
static const char *const units[VF_PARAM_COUNT] = {
    "kg", "kg", "m", "", "m/s^2", "N/m", "N s/m", "kg", "rad/s"};

const char *vf_param_name(vf_param_field f)
{
    return (f >= 0 && f < VF_PARAM_COUNT) ? names[f] : "?";
}

const char *vf_param_unit(vf_param_field f)
{
    return (f >= 0 && f < VF_PARAM_COUNT) ? units[f] : "";
}

double vf_drive_amplitude_n(const vf_params *p)
{
    return 2.0 * p->m_kg * p->r_m * p->omega_rad_s * p->omega_rad_s;
}

double vf_weight_n(const vf_params *p)
{
    return (p->M_kg + 2.0 * p->m_kg) * p->g_m_s2;
}

double vf_omega_liftoff_rad_s(const vf_params *p)
{
    return sqrt((p->M_kg + 2.0 * p->m_kg) * p->g_m_s2 / (2.0 * p->m_kg * p->r_m));
}

typedef enum { POSITIVE, NON_NEGATIVE } domain;

static vf_status check(double v, domain d, vf_param_field f, unsigned mask,
                       vf_param_field *field, char *msg, size_t n)
{
    if (!(mask & VF_PARAM_BIT(f)))
        return VF_OK;
    const char *u = units[f];
    if (!isfinite(v)) {
        vf_msg(msg, n, "must be a finite number, got %g", v);
    } else if (d == POSITIVE && !(v > 0.0)) {
        vf_msg(msg, n, "must be > 0%s%s, got %.17g", *u ? " " : "", u, v);
    } else if (d == NON_NEGATIVE && !(v >= 0.0)) {
        vf_msg(msg, n, "must be >= 0%s%s, got %.17g", *u ? " " : "", u, v);
    } else {
        return VF_OK;
    }
    if (field)
        *field = f;
    return VF_ERR_INVALID_INPUT;
}

vf_status vf_params_validate(const vf_params *p, unsigned mask,
                             vf_param_field *field, char *msg, size_t n)
{
    if (field)
        *field = VF_PARAM_NONE;
    vf_status s;
#define CHECK(v, d, f)                                                     \
    if ((s = check((v), (d), (f), mask, field, msg, n)) != VF_OK)          \
    return s
    CHECK(p->M_kg, POSITIVE, VF_PARAM_M);
    CHECK(p->m_kg, POSITIVE, VF_PARAM_m);
    CHECK(p->r_m, POSITIVE, VF_PARAM_r);
    CHECK(p->mu, NON_NEGATIVE, VF_PARAM_mu);
    CHECK(p->g_m_s2, POSITIVE, VF_PARAM_g);
    CHECK(p->k_n_per_m, POSITIVE, VF_PARAM_k);
    CHECK(p->b_n_s_per_m, NON_NEGATIVE, VF_PARAM_b);
    CHECK(p->object_mass_kg, NON_NEGATIVE, VF_PARAM_OBJECT_MASS);
    CHECK(p->omega_rad_s, POSITIVE, VF_PARAM_OMEGA);
#undef CHECK
    if (mask & VF_PARAM_BIT(VF_PARAM_OMEGA)) {
        const double lift = vf_omega_liftoff_rad_s(p);
        if (!(p->omega_rad_s < lift)) {
            vf_msg(msg, n,
                   "%.17g rad/s is at or above lift-off (omega_liftoff = "
                   "%.10g rad/s): the normal reaction W + A cos(theta) would "
                   "become negative and the platform would hop",
                   p->omega_rad_s, lift);
            if (field)
                *field = VF_PARAM_OMEGA;
            return VF_ERR_LIFTOFF;
        }
    }
    return VF_OK;
}
