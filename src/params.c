/* params.c - defaults (Tables I and II), validation, the coefficients of
 * the friction law (docs/model.md section 2) and the derived quantities of
 * the drive: A = 2 m r omega^2, W = (M + 2m) g and the lift-off speed
 * omega_liftoff = sqrt((M + 2m) g / (2 m r)) (A = W).
 */
#include "vibroforce/params.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"

void vf_params_default(vf_params *p)
{
    p->M_kg = 0.12;           /* Table I */
    p->m_kg = 0.00021;        /* Table I, one motor */
    p->r_m = 0.00177;         /* Table I */
    p->g_m_s2 = 9.81;
    p->k_n_per_m = 2.5e6;     /* Table II (stiff pin) */
    p->b_n_s_per_m = 200.0;   /* Table II */
    p->object_mass_kg = 0.001;/* Table II */
    p->omega_rad_s = 900.0;   /* Table II */
    vf_params_set_mu(p, 0.5); /* Table I, one coefficient for everything */
}

void vf_params_set_mu(vf_params *p, double mu)
{
    p->mu_static_forward = p->mu_kinetic_forward = mu;
    p->mu_static_backward = p->mu_kinetic_backward = mu;
    p->object_mu_static = p->object_mu_kinetic = mu;
}

int vf_params_isotropic(const vf_params *p)
{
    const double mu = p->mu_static_forward;
    return p->mu_kinetic_forward == mu && p->mu_static_backward == mu &&
           p->mu_kinetic_backward == mu && p->object_mu_static == mu &&
           p->object_mu_kinetic == mu;
}

double vf_mu_static(const vf_params *p, int dir)
{
    return dir > 0 ? p->mu_static_forward : p->mu_static_backward;
}

double vf_mu_kinetic(const vf_params *p, int dir)
{
    return dir > 0 ? p->mu_kinetic_forward : p->mu_kinetic_backward;
}

typedef struct {
    const char *name, *section, *key, *unit, *column;
} field_info;

static const field_info fields[VF_PARAM_COUNT] = {
    {"M", "platform", "M", "kg", "M_kg"},
    {"m", "platform", "m", "kg", "m_kg"},
    {"r", "platform", "r", "m", "r_m"},
    {"mu-static-forward", "platform", "mu_static_forward", "", "mu_static_forward"},
    {"mu-kinetic-forward", "platform", "mu_kinetic_forward", "", "mu_kinetic_forward"},
    {"mu-static-backward", "platform", "mu_static_backward", "", "mu_static_backward"},
    {"mu-kinetic-backward", "platform", "mu_kinetic_backward", "", "mu_kinetic_backward"},
    {"g", "platform", "g", "m/s^2", "g_m_s2"},
    {"k", "manipulator", "k", "N/m", "k_n_per_m"},
    {"b", "manipulator", "b", "N s/m", "b_n_s_per_m"},
    {"object-mass", "object", "mass", "kg", "object_mass_kg"},
    {"omega", "platform", "omega", "rad/s", "omega_rad_s"},
    {"object-mu-static", "object", "mu_static", "", "object_mu_static"},
    {"object-mu-kinetic", "object", "mu_kinetic", "", "object_mu_kinetic"},
};

static const field_info *info(vf_param_field f)
{
    return (f >= 0 && f < VF_PARAM_COUNT) ? &fields[f] : NULL;
}

const char *vf_param_name(vf_param_field f) { return info(f) ? info(f)->name : "?"; }
const char *vf_param_section(vf_param_field f) { return info(f) ? info(f)->section : "?"; }
const char *vf_param_key(vf_param_field f) { return info(f) ? info(f)->key : "?"; }
const char *vf_param_unit(vf_param_field f) { return info(f) ? info(f)->unit : ""; }
const char *vf_param_column(vf_param_field f) { return info(f) ? info(f)->column : "?"; }

vf_param_field vf_param_from_name(const char *name)
{
    for (int i = 0; i < VF_PARAM_COUNT; ++i)
        if (strcmp(fields[i].name, name) == 0)
            return (vf_param_field)i;
    return VF_PARAM_NONE;
}

const vf_param_alias vf_param_aliases[VF_PARAM_NALIASES] = {
    {"mu", "platform", "mu", VF_PARAM_FRICTION | VF_PARAM_OBJECT_FRICTION, 0},
    {"mu-forward", "platform", "mu_forward",
     VF_PARAM_BIT(VF_PARAM_MU_SF) | VF_PARAM_BIT(VF_PARAM_MU_KF), 1},
    {"mu-backward", "platform", "mu_backward",
     VF_PARAM_BIT(VF_PARAM_MU_SB) | VF_PARAM_BIT(VF_PARAM_MU_KB), 1},
    {"mu-static", "platform", "mu_static",
     VF_PARAM_BIT(VF_PARAM_MU_SF) | VF_PARAM_BIT(VF_PARAM_MU_SB), 1},
    {"mu-kinetic", "platform", "mu_kinetic",
     VF_PARAM_BIT(VF_PARAM_MU_KF) | VF_PARAM_BIT(VF_PARAM_MU_KB), 1},
    {"object-mu", "object", "mu", VF_PARAM_OBJECT_FRICTION, 1},
};

const vf_param_alias *vf_param_alias_find(const char *name)
{
    for (int i = 0; i < VF_PARAM_NALIASES; ++i)
        if (strcmp(vf_param_aliases[i].name, name) == 0)
            return &vf_param_aliases[i];
    return NULL;
}

static double *field_ptr(vf_params *p, vf_param_field f)
{
    switch (f) {
    case VF_PARAM_M: return &p->M_kg;
    case VF_PARAM_m: return &p->m_kg;
    case VF_PARAM_r: return &p->r_m;
    case VF_PARAM_MU_SF: return &p->mu_static_forward;
    case VF_PARAM_MU_KF: return &p->mu_kinetic_forward;
    case VF_PARAM_MU_SB: return &p->mu_static_backward;
    case VF_PARAM_MU_KB: return &p->mu_kinetic_backward;
    case VF_PARAM_g: return &p->g_m_s2;
    case VF_PARAM_k: return &p->k_n_per_m;
    case VF_PARAM_b: return &p->b_n_s_per_m;
    case VF_PARAM_OBJECT_MASS: return &p->object_mass_kg;
    case VF_PARAM_OMEGA: return &p->omega_rad_s;
    case VF_PARAM_OBJECT_MU_S: return &p->object_mu_static;
    case VF_PARAM_OBJECT_MU_K: return &p->object_mu_kinetic;
    default: return NULL;
    }
}

double vf_param_get(const vf_params *p, vf_param_field f)
{
    double *v = field_ptr((vf_params *)p, f);
    return v ? *v : NAN;
}

void vf_param_set(vf_params *p, vf_param_field f, double v)
{
    double *d = field_ptr(p, f);
    if (d)
        *d = v;
}

double vf_drive_amplitude_n(const vf_params *p)
{
    return 2.0 * p->m_kg * p->r_m * p->omega_rad_s * p->omega_rad_s;
}

vf_status vf_params_check_friction(const vf_params *p, vf_error *err)
{
    vf_error_clear(err);
    if (p->mu_static_forward > 0.0 || p->mu_static_backward > 0.0)
        return VF_OK;
    vf_error_input(err, VF_INPUT_PARAM, VF_PARAM_MU_SF, vf_param_name(VF_PARAM_MU_SF));
    vf_msg(vf_error_buf(err), vf_error_size(err),
           "must be > 0 (or mu-static-backward > 0): without friction nothing "
           "sticks, so there is no stick-slip cycle");
    return VF_ERR_INVALID_INPUT;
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
    const char *u = fields[f].unit;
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

/* the one of fields fs[0..nf) furthest from its Table I value (in
 * decades): the one to blame when a product of them leaves the doubles */
static vf_param_field most_extreme(const vf_params *p, const vf_param_field *fs, int nf)
{
    vf_params d;
    vf_params_default(&d);
    vf_param_field best = fs[0];
    double worst = -1.0;
    for (int i = 0; i < nf; ++i) {
        const double dev = fabs(log10(vf_param_get(p, fs[i]) / vf_param_get(&d, fs[i])));
        if (dev > worst) {
            worst = dev;
            best = fs[i];
        }
    }
    return best;
}

/* The platform's derived quantities must be normal doubles too: the
 * weight W = (M + 2 m) g, the drive's 2 m r and the lift-off speed
 * sqrt(W / (2 m r)) (eq 7 and every speed scale with them). Valid fields
 * whose product overflows or underflows would otherwise give infinite or
 * zero speeds that look like results. */
static vf_status check_derived(const vf_params *p, unsigned mask, vf_param_field *field,
                               char *msg, size_t n)
{
    const unsigned need = VF_PARAM_BIT(VF_PARAM_M) | VF_PARAM_BIT(VF_PARAM_m) |
                          VF_PARAM_BIT(VF_PARAM_r) | VF_PARAM_BIT(VF_PARAM_g);
    if ((mask & need) != need)
        return VF_OK;
    const double W = (p->M_kg + 2.0 * p->m_kg) * p->g_m_s2, mr2 = 2.0 * p->m_kg * p->r_m;
    const double lift = sqrt(W / mr2);
    static const vf_param_field wf[3] = {VF_PARAM_M, VF_PARAM_m, VF_PARAM_g};
    static const vf_param_field df[2] = {VF_PARAM_m, VF_PARAM_r};
    static const vf_param_field lf[4] = {VF_PARAM_M, VF_PARAM_m, VF_PARAM_r, VF_PARAM_g};
    vf_param_field f;
    if (!(isfinite(W) && W >= DBL_MIN)) {
        f = most_extreme(p, wf, 3);
        vf_msg(msg, n, "makes the weight (M + 2 m) g = %g N, beyond the range of doubles", W);
    } else if (!(isfinite(mr2) && mr2 >= DBL_MIN)) {
        f = most_extreme(p, df, 2);
        vf_msg(msg, n, "makes the motors' 2 m r = %g kg m, beyond the range of doubles", mr2);
    } else if (!(isfinite(lift) && lift >= DBL_MIN)) {
        f = most_extreme(p, lf, 4);
        vf_msg(msg, n,
               "makes the lift-off speed sqrt(W / (2 m r)) = %g rad/s, beyond the range of "
               "doubles",
               lift);
    } else {
        return VF_OK;
    }
    if (field)
        *field = f;
    return VF_ERR_INVALID_INPUT;
}

/* kinetic <= static: reported on the kinetic field */
static vf_status check_pair(const vf_params *p, vf_param_field fs, vf_param_field fk,
                            unsigned mask, vf_param_field *field, char *msg, size_t n)
{
    if (!(mask & (VF_PARAM_BIT(fs) | VF_PARAM_BIT(fk))))
        return VF_OK;
    const double s = vf_param_get(p, fs), k = vf_param_get(p, fk);
    if (k <= s)
        return VF_OK;
    vf_msg(msg, n,
           "must not exceed %s = %.15g (kinetic friction is at most static friction), "
           "got %.15g",
           fields[fs].name, s, k);
    if (field)
        *field = fk;
    return VF_ERR_INVALID_INPUT;
}

static vf_status validate(const vf_params *p, unsigned mask, vf_param_field *field, char *msg,
                          size_t n);

vf_status vf_params_validate(const vf_params *p, unsigned mask, vf_error *err)
{
    vf_error_clear(err);
    vf_param_field f = VF_PARAM_NONE;
    const vf_status s = validate(p, mask, &f, vf_error_buf(err), vf_error_size(err));
    if (s != VF_OK)
        vf_error_input(err, VF_INPUT_PARAM, f, vf_param_name(f));
    return s;
}

static vf_status validate(const vf_params *p, unsigned mask, vf_param_field *field, char *msg,
                          size_t n)
{
    vf_status s;
#define CHECK(e)                                                           \
    if ((s = (e)) != VF_OK)                                                \
    return s
    CHECK(check(p->M_kg, POSITIVE, VF_PARAM_M, mask, field, msg, n));
    CHECK(check(p->m_kg, POSITIVE, VF_PARAM_m, mask, field, msg, n));
    CHECK(check(p->r_m, POSITIVE, VF_PARAM_r, mask, field, msg, n));
    CHECK(check(p->mu_static_forward, NON_NEGATIVE, VF_PARAM_MU_SF, mask, field, msg, n));
    CHECK(check(p->mu_kinetic_forward, NON_NEGATIVE, VF_PARAM_MU_KF, mask, field, msg, n));
    CHECK(check(p->mu_static_backward, NON_NEGATIVE, VF_PARAM_MU_SB, mask, field, msg, n));
    CHECK(check(p->mu_kinetic_backward, NON_NEGATIVE, VF_PARAM_MU_KB, mask, field, msg, n));
    CHECK(check_pair(p, VF_PARAM_MU_SF, VF_PARAM_MU_KF, mask, field, msg, n));
    CHECK(check_pair(p, VF_PARAM_MU_SB, VF_PARAM_MU_KB, mask, field, msg, n));
    CHECK(check(p->g_m_s2, POSITIVE, VF_PARAM_g, mask, field, msg, n));
    CHECK(check(p->k_n_per_m, POSITIVE, VF_PARAM_k, mask, field, msg, n));
    CHECK(check(p->b_n_s_per_m, NON_NEGATIVE, VF_PARAM_b, mask, field, msg, n));
    CHECK(check(p->object_mass_kg, NON_NEGATIVE, VF_PARAM_OBJECT_MASS, mask, field, msg, n));
    CHECK(check(p->omega_rad_s, POSITIVE, VF_PARAM_OMEGA, mask, field, msg, n));
    CHECK(check(p->object_mu_static, NON_NEGATIVE, VF_PARAM_OBJECT_MU_S, mask, field, msg, n));
    CHECK(check(p->object_mu_kinetic, NON_NEGATIVE, VF_PARAM_OBJECT_MU_K, mask, field, msg, n));
    CHECK(check_pair(p, VF_PARAM_OBJECT_MU_S, VF_PARAM_OBJECT_MU_K, mask, field, msg, n));
#undef CHECK
    if ((s = check_derived(p, mask, field, msg, n)) != VF_OK)
        return s;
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
