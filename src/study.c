/* study.c - parameter studies (study.h): axes per quantity, the CSV header
 * and the rows of one continuation chain. Numbers are written with 17
 * significant digits so that they read back to the same double; a value
 * that is not finite is written "nan". */
#include "vibroforce/study.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "vibroforce/inverse.h"
#include "vibroforce/onset.h"

static const char *const quantity_names[] = {"steady", "kc", "omega", "onset", "design"};
static const char *const axis_names[VF_AX_COUNT] = {"k", "omega", "b", "object-mass", "force",
                                                    "margin"};

const char *vf_quantity_str(vf_quantity q)
{
    return (q >= VF_Q_STEADY && q <= VF_Q_DESIGN) ? quantity_names[q] : "?";
}

int vf_quantity_parse(const char *s, vf_quantity *q)
{
    for (int i = 0; i < 5; ++i)
        if (strcmp(s, quantity_names[i]) == 0) {
            *q = (vf_quantity)i;
            return 0;
        }
    return -1;
}

const char *vf_study_axis_name(int a)
{
    return (a >= 0 && a < VF_AX_COUNT) ? axis_names[a] : "?";
}

/* the quantity's axes, innermost first, and the columns of its inputs */
static int quantity_axes(vf_quantity q, int *order)
{
    switch (q) {
    case VF_Q_STEADY:
        order[0] = VF_AX_K, order[1] = VF_AX_OMEGA, order[2] = VF_AX_B;
        return 3;
    case VF_Q_KC:
        order[0] = VF_AX_OMEGA, order[1] = VF_AX_B;
        return 2;
    case VF_Q_OMEGA:
        order[0] = VF_AX_FORCE, order[1] = VF_AX_K, order[2] = VF_AX_B;
        return 3;
    case VF_Q_DESIGN:
        order[0] = VF_AX_MARGIN, order[1] = VF_AX_FORCE;
        return 2;
    default:
        order[0] = VF_AX_OBJECT_MASS;
        return 1;
    }
}

static double param_of(const vf_params *p, int a)
{
    switch (a) {
    case VF_AX_K: return p->k_n_per_m;
    case VF_AX_OMEGA: return p->omega_rad_s;
    case VF_AX_B: return p->b_n_s_per_m;
    case VF_AX_OBJECT_MASS: return p->object_mass_kg;
    default: return NAN; /* force, margin: no model parameter */
    }
}

static vf_param_field axis_field(int a)
{
    switch (a) {
    case VF_AX_K: return VF_PARAM_k;
    case VF_AX_OMEGA: return VF_PARAM_OMEGA;
    case VF_AX_B: return VF_PARAM_b;
    default: return VF_PARAM_OBJECT_MASS;
    }
}

static void set_param(vf_params *p, int a, double v)
{
    switch (a) {
    case VF_AX_K: p->k_n_per_m = v; break;
    case VF_AX_OMEGA: p->omega_rad_s = v; break;
    case VF_AX_B: p->b_n_s_per_m = v; break;
    case VF_AX_OBJECT_MASS: p->object_mass_kg = v; break;
    default: break;
    }
}

vf_status vf_study_check(vf_study *s, int *bad, char *err, size_t n)
{
    *bad = -1;
    s->naxes = quantity_axes(s->quantity, s->order);
    int used[VF_AX_COUNT] = {0};
    for (int i = 0; i < s->naxes; ++i)
        used[s->order[i]] = 1;
    for (int a = 0; a < VF_AX_COUNT; ++a) {
        if (s->axis_set[a] && !used[a]) {
            *bad = a;
            vf_msg(err, n, "is not an axis of quantity '%s' (its axes: %s%s%s%s%s)",
                   vf_quantity_str(s->quantity), axis_names[s->order[0]],
                   s->naxes > 1 ? ", " : "", s->naxes > 1 ? axis_names[s->order[1]] : "",
                   s->naxes > 2 ? ", " : "", s->naxes > 2 ? axis_names[s->order[2]] : "");
            return VF_ERR_INVALID_INPUT;
        }
    }
    if ((s->quantity == VF_Q_OMEGA || s->quantity == VF_Q_DESIGN) && !s->axis_set[VF_AX_FORCE]) {
        *bad = VF_AX_FORCE;
        vf_msg(err, n, "is required for quantity '%s' (the target mean forces, N)",
               vf_quantity_str(s->quantity));
        return VF_ERR_INVALID_INPUT;
    }
    if (s->quantity == VF_Q_DESIGN && !s->axis_set[VF_AX_MARGIN])
        vf_axis_single(&s->axis[VF_AX_MARGIN], s->design.margin);
    double total = 1.0;
    for (int i = 0; i < s->naxes; ++i) {
        const int a = s->order[i];
        if (!s->axis_set[a])
            vf_axis_single(&s->axis[a], param_of(&s->params, a));
        total *= (double)s->axis[a].n;
    }
    if (total > (double)VF_GRID_MAX_POINTS) {
        vf_msg(err, n, "the grid has %.0f points, more than the limit of %ld", total,
               VF_GRID_MAX_POINTS);
        return VF_ERR_INVALID_INPUT;
    }
    /* every value of every axis in its domain: check the extremes against
     * the model's validation (which names the problem, e.g. lift-off) */
    for (int i = 0; i < s->naxes; ++i) {
        const int a = s->order[i];
        double lo, hi;
        vf_axis_range(&s->axis[a], &lo, &hi);
        if (a == VF_AX_FORCE) {
            if (!(lo > 0.0)) {
                *bad = a;
                vf_msg(err, n, "'%s': forces must be > 0 N", s->axis[a].spec);
                return VF_ERR_INVALID_INPUT;
            }
            continue;
        }
        if (a == VF_AX_MARGIN) {
            if (!(lo >= 0.0 && hi < 1.0)) {
                *bad = a;
                vf_msg(err, n, "'%s': margins must be in [0, 1)", s->axis[a].spec);
                return VF_ERR_INVALID_INPUT;
            }
            continue;
        }
        for (int e = 0; e < 2; ++e) {
            vf_params q = s->params;
            set_param(&q, a, e ? hi : lo);
            unsigned mask = VF_PARAM_BIT(axis_field(a));
            if (a == VF_AX_OMEGA)
                mask |= VF_PARAM_BIT(VF_PARAM_M) | VF_PARAM_BIT(VF_PARAM_m) |
                        VF_PARAM_BIT(VF_PARAM_r) | VF_PARAM_BIT(VF_PARAM_g);
            char m2[400];
            const vf_status rc = vf_params_validate(&q, mask, NULL, m2, sizeof m2);
            if (rc != VF_OK) {
                *bad = a;
                vf_msg(err, n, "'%s': %s", s->axis[a].spec, m2);
                return rc;
            }
        }
    }
    /* the rest of the model; a quantity validates what it uses */
    unsigned mask = VF_PARAM_PLATFORM | VF_PARAM_OBJECT_FRICTION;
    vf_param_field f;
    char m2[400];
    vf_status rc = vf_params_validate(&s->params, mask, &f, m2, sizeof m2);
    if (rc == VF_OK && s->quantity != VF_Q_ONSET && !(s->params.mu_static_forward > 0.0) &&
        !(s->params.mu_static_backward > 0.0)) {
        rc = VF_ERR_INVALID_INPUT;
        f = VF_PARAM_MU_SF;
        vf_msg(m2, sizeof m2, "must be > 0 for a stick-slip push");
    }
    if (rc != VF_OK) {
        vf_msg(err, n, "%s: %s", vf_param_name(f), m2);
        return rc;
    }
    if (s->quantity == VF_Q_DESIGN) {
        vf_design_problem d = s->design;
        d.params = s->params;
        d.force_n = 1.0;
        if (d.force_tol_n < 0.0)
            d.force_tol_n = 0.01;
        const char *what;
        char m3[300];
        if (vf_design_check(&d, &what, m3, sizeof m3) != VF_OK) {
            vf_msg(err, n, "design %s: %s", what, m3);
            return VF_ERR_INVALID_INPUT;
        }
    }
    s->chain_length = (s->quantity == VF_Q_STEADY || s->quantity == VF_Q_OMEGA)
                          ? s->axis[s->order[0]].n
                          : 1;
    s->points = (long)total;
    s->chains = s->points / s->chain_length;
    return VF_OK;
}

static const char *columns(vf_quantity q)
{
    switch (q) {
    case VF_Q_STEADY:
        return "index,k_n_per_m,b_n_s_per_m,omega_rad_s,status,x1_m,x2_m,x3_m,theta1_rad,"
               "theta2_rad,theta3_rad,force_mean_n,force_mean_eq30_n,force_min_n,force_max_n,"
               "ripple,residual_norm,iterations";
    case VF_Q_KC:
        return "index,omega_rad_s,b_n_s_per_m,status,k_c_n_per_m,beyond_k_c,x1_at_k_c_m,"
               "force_mean_at_k_c_n";
    case VF_Q_OMEGA:
        return "index,k_n_per_m,b_n_s_per_m,force_target_n,status,omega_rad_s,force_mean_n,"
               "ripple,x1_m,iterations";
    case VF_Q_DESIGN:
        return "index,margin,force_target_n,status,k_n_per_m,b_n_s_per_m,omega_rad_s,"
               "thickness_m,length_m,width_m,force_mean_n,ripple,x1_m,k_c_n_per_m,stress_pa,"
               "safety_factor,deflection_m,violated_constraint,evaluations";
    default:
        return "index,object_mass_kg,status,omega_c_min_rad_s,omega_onset_rad_s,"
               "omega_liftoff_rad_s";
    }
}

/* Where the description goes: into a caller's buffer as snprintf would
 * (at most n bytes, NUL-terminated, the whole length counted) and/or into
 * the FNV-1a hash that is the study id. Nothing is cut on the way, so the
 * id covers every value of every axis, however long the header. */
typedef struct {
    char *buf;
    size_t n, len;
    int hash;
    unsigned long long h;
} sink;

static void emit(sink *k, const char *p, size_t l)
{
    if (k->hash)
        for (size_t i = 0; i < l; ++i) {
            k->h ^= (unsigned char)p[i];
            k->h *= 1099511628211ull;
        }
    if (k->buf && k->n > 0 && k->len < k->n - 1) {
        const size_t room = k->n - 1 - k->len, c = l < room ? l : room;
        memcpy(k->buf + k->len, p, c);
        k->buf[k->len + c] = '\0';
    }
    k->len += l;
}

static void emitf(sink *k, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void emitf(sink *k, const char *fmt, ...)
{
    char tmp[512]; /* one fragment: a number, a name (< 128), a key */
    va_list ap;
    va_start(ap, fmt);
    const int w = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    if (w > 0)
        emit(k, tmp, (size_t)w < sizeof tmp ? (size_t)w : sizeof tmp - 1);
}

static void emits(sink *k, const char *str)
{
    emit(k, str, strlen(str));
}

/* an axis as it was given, from its values (its spec may be cut) */
static void emit_axis(sink *k, const vf_axis *ax)
{
    if (ax->kind != VF_AXIS_LIST) {
        emitf(k, "%s:%.17g:%.17g:%ld", ax->kind == VF_AXIS_LOG ? "log" : "lin", ax->start,
              ax->stop, ax->n);
        return;
    }
    for (long i = 0; i < ax->n; ++i)
        emitf(k, "%s%.17g", i ? "," : "", ax->list[i]);
}

/* the description lines without the id */
static void describe(const vf_study *s, sink *k)
{
    const vf_steady_options *o = &s->opts;
    emitf(k, "# vibroforce %s sweep\n# study: ", VF_VERSION);
    emits(k, s->name);
    emitf(k, ", quantity %s\n# grid: ", vf_quantity_str(s->quantity));
    for (int i = 0; i < s->naxes; ++i) {
        const int a = s->order[i];
        emitf(k, "%s%s = ", i ? ", " : "", axis_names[a]);
        emit_axis(k, &s->axis[a]);
        emitf(k, " (%ld)", s->axis[a].n);
    }
    emitf(k, "; %ld points in %ld chains of %ld (each chain continued along %s)\n# model:",
          s->points, s->chains, s->chain_length, axis_names[s->order[0]]);
    for (int f = 0; f < VF_PARAM_COUNT; ++f)
        emitf(k, " %s=%.17g", vf_param_column((vf_param_field)f),
              vf_param_get(&s->params, (vf_param_field)f));
    emitf(k, " (axes override these)\n# solver: residual_tol=%.17g max_iterations=%d "
             "min_phase_rad=%.17g guesses=%u\n",
          o->residual_tol, o->max_iterations, o->min_phase_rad, o->guesses);
    if (s->quantity == VF_Q_DESIGN) {
        char d[2048]; /* about 20 numbers of at most 24 characters and their keys */
        vf_design_describe(&s->design, d, sizeof d);
        emitf(k, "# design: ");
        emits(k, d);
        emits(k, "\n");
    }
}

unsigned long long vf_study_id(const vf_study *s)
{
    sink k = {NULL, 0, 0, 1, 1469598103934665603ull};
    describe(s, &k);
    return k.h;
}

size_t vf_study_header(const vf_study *s, char *buf, size_t n)
{
    sink k = {buf, n, 0, 0, 0};
    if (buf && n > 0)
        buf[0] = '\0';
    describe(s, &k);
    emitf(&k, "# study_id: %016llx\n", vf_study_id(s));
    emits(&k, columns(s->quantity));
    emits(&k, "\n");
    return k.len;
}

void vf_text_free(vf_text *t)
{
    free(t->data);
    t->data = NULL;
    t->len = t->cap = 0;
}

static int reserve(vf_text *t, size_t more)
{
    if (t->len + more + 1 <= t->cap)
        return 0;
    size_t cap = t->cap ? t->cap : 4096;
    while (cap < t->len + more + 1)
        cap *= 2;
    char *d = realloc(t->data, cap);
    if (!d)
        return -1;
    t->data = d;
    t->cap = cap;
    return 0;
}

/* ",<number>" (or "<number>" at the start of a line) */
static void put_num(vf_text *t, double v, int first)
{
    char *p = t->data + t->len;
    if (!first)
        *p++ = ',';
    int w;
    if (isfinite(v))
        w = snprintf(p, 32, "%.17g", v);
    else
        w = snprintf(p, 32, "nan");
    t->len = (size_t)(p - t->data) + (size_t)w;
}

static void put_str(vf_text *t, const char *s)
{
    const size_t l = strlen(s);
    t->data[t->len++] = ',';
    memcpy(t->data + t->len, s, l);
    t->len += l;
}

static void put_long(vf_text *t, long v, int first)
{
    char *p = t->data + t->len;
    if (!first)
        *p++ = ',';
    t->len = (size_t)(p - t->data) + (size_t)snprintf(p, 24, "%ld", v);
}

static void end_row(vf_text *t)
{
    t->data[t->len++] = '\n';
    t->data[t->len] = '\0';
}

static void point_params(const vf_study *s, long index, vf_params *p, double *force,
                         double *margin)
{
    *p = s->params;
    *force = NAN;
    *margin = NAN;
    long r = index;
    for (int i = 0; i < s->naxes; ++i) {
        const int a = s->order[i];
        const long j = r % s->axis[a].n;
        r /= s->axis[a].n;
        const double v = vf_axis_value(&s->axis[a], j);
        if (a == VF_AX_FORCE)
            *force = v;
        else if (a == VF_AX_MARGIN)
            *margin = v;
        else
            set_param(p, a, v);
    }
}

#define ROW_MAX 1024 /* longest row: 18 fields of at most 26 characters */

vf_status vf_study_run_chain(const vf_study *s, long c, vf_steady_workspace *ws, vf_text *out)
{
    const long first = c * s->chain_length;
    vf_steady prev;
    int have = 0;
    vf_omega_scan *scan = NULL;
    if (s->quantity == VF_Q_OMEGA) {
        scan = malloc(sizeof *scan);
        if (!scan)
            return VF_ERR_NO_MEMORY;
        vf_params p;
        double F, mg;
        point_params(s, first, &p, &F, &mg);
        if (vf_omega_scan_compute(ws, &p, &s->opts, scan) != VF_OK)
            scan->n = 0;
    }
    for (long j = 0; j < s->chain_length; ++j) {
        const long index = first + j;
        vf_params p;
        double F, mg;
        point_params(s, index, &p, &F, &mg);
        if (reserve(out, ROW_MAX) != 0) {
            free(scan);
            return VF_ERR_NO_MEMORY;
        }
        put_long(out, index, 1);
        switch (s->quantity) {
        case VF_Q_STEADY: {
            vf_steady st;
            if (have)
                vf_steady_solve_from(ws, &p, &s->opts, &prev, &st);
            else
                vf_steady_solve(ws, &p, &s->opts, &st);
            if (st.status == VF_OK) {
                prev = st;
                have = 1;
            }
            put_num(out, p.k_n_per_m, 0);
            put_num(out, p.b_n_s_per_m, 0);
            put_num(out, p.omega_rad_s, 0);
            put_str(out, vf_status_str(st.status));
            const double v[] = {st.x1_m, st.x2_m, st.x3_m, st.theta1_rad, st.theta2_rad,
                                st.theta3_rad, st.force_mean_n, st.force_mean_eq30_n,
                                st.force_min_n, st.force_max_n, st.ripple, st.residual_norm};
            for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i)
                put_num(out, v[i], 0);
            put_long(out, st.iterations, 0);
            break;
        }
        case VF_Q_KC: {
            vf_kc kc;
            const vf_status rc = vf_kc_compute(ws, &p, &s->opts, &kc);
            put_num(out, p.omega_rad_s, 0);
            put_num(out, p.b_n_s_per_m, 0);
            put_str(out, vf_status_str(rc));
            put_num(out, kc.k_c_n_per_m, 0);
            put_str(out, rc == VF_OK ? vf_status_str(kc.beyond) : "");
            put_num(out, rc == VF_OK ? kc.at_kc.x1_m : NAN, 0);
            put_num(out, rc == VF_OK ? kc.at_kc.force_mean_n : NAN, 0);
            break;
        }
        case VF_Q_OMEGA: {
            vf_omega_result r;
            const vf_status rc = scan->n ? vf_omega_for_force(ws, scan, &s->opts, F, &r)
                                         : VF_ERR_NO_LOCOMOTION;
            const int ok = rc == VF_OK;
            put_num(out, p.k_n_per_m, 0);
            put_num(out, p.b_n_s_per_m, 0);
            put_num(out, F, 0);
            put_str(out, vf_status_str(rc));
            put_num(out, ok ? r.omega_rad_s : NAN, 0);
            put_num(out, ok ? r.state.force_mean_n : NAN, 0);
            put_num(out, ok ? r.state.ripple : NAN, 0);
            put_num(out, ok ? r.state.x1_m : NAN, 0);
            put_long(out, ok ? r.iterations : 0, 0);
            break;
        }
        case VF_Q_DESIGN: {
            vf_design_problem d = s->design;
            d.params = p;
            d.force_n = F;
            d.margin = mg;
            d.threads = 1; /* the sweep spreads the points over threads */
            if (d.force_tol_n < 0.0)
                d.force_tol_n = 0.01 * F;
            vf_design_result r;
            const vf_status rc = vf_design_solve(&d, &r);
            const int have = rc == VF_OK || rc == VF_ERR_INFEASIBLE;
            put_num(out, mg, 0);
            put_num(out, F, 0);
            put_str(out, vf_status_str(rc));
            const double v[] = {r.k_n_per_m, r.b_n_s_per_m, r.omega_rad_s, r.thickness_m,
                                r.length_m, r.width_m, r.state.force_mean_n, r.state.ripple,
                                r.state.x1_m, r.k_c_n_per_m, r.stress_pa, r.safety_factor,
                                r.deflection_m};
            for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i)
                put_num(out, have ? v[i] : NAN, 0);
            put_str(out, have ? r.violated : "");
            put_long(out, r.evaluations, 0);
            break;
        }
        default: {
            vf_onset on;
            const vf_status rc = vf_onset_compute(&p, p.object_mass_kg, &on);
            const int ok = rc == VF_OK || rc == VF_ERR_NO_LOCOMOTION;
            put_num(out, p.object_mass_kg, 0);
            put_str(out, vf_status_str(rc));
            put_num(out, ok ? on.omega_c_min_rad_s : NAN, 0);
            put_num(out, ok ? on.omega_onset_rad_s : NAN, 0);
            put_num(out, ok ? on.omega_liftoff_rad_s : NAN, 0);
            break;
        }
        }
        end_row(out);
    }
    free(scan);
    return VF_OK;
}
