/* study.c - parameter studies (study.h): axes per quantity, the CSV header
 * and the rows of one continuation chain. Numbers are written with 17
 * significant digits so that they read back to the same double; a value
 * that is not finite is written "nan". */
#include "vibroforce/study.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../solvers/solvers.h"
#include "cycle.h"
#include "internal.h"
#include "steady_eqs.h"
#include "study_def.h"
#include "vibroforce/inverse.h"
#include "vibroforce/locomotion.h"
#include "vibroforce/onset.h"

static const char *const quantity_names[VF_Q_COUNT] = {
    "steady", "kc", "omega", "onset", "design", "locomotion", "uq", "planar"};

/* the axes that are not model fields */
static const char *const extra_names[] = {"force", "margin", "omega-d", "omega-e", "sense"};
static const char *const extra_columns[] = {"force_target_n", "margin", "omega_d_rad_s",
                                            "omega_e_rad_s", "sense"};

const char *vf_quantity_str(vf_quantity q)
{
    return (q >= VF_Q_STEADY && q < VF_Q_COUNT) ? quantity_names[q] : "?";
}

vf_status vf_quantity_parse(const char *s, vf_quantity *q)
{
    for (int i = 0; i < VF_Q_COUNT; ++i)
        if (strcmp(s, quantity_names[i]) == 0) {
            *q = (vf_quantity)i;
            return VF_OK;
        }
    return VF_ERR_INVALID_INPUT;
}

/* ---- axes ----------------------------------------------------------------- */

static const char *const alias_columns[VF_PARAM_NALIASES] = {
    "mu", "mu_forward", "mu_backward", "mu_static", "mu_kinetic", "object_mu"};

const char *vf_study_axis_name(int a)
{
    if (a >= 0 && a < VF_PARAM_COUNT)
        return vf_param_name((vf_param_field)a);
    if (a >= VF_AX_ALIAS && a < VF_AX_FORCE)
        return vf_param_aliases[a - VF_AX_ALIAS].name;
    return a >= VF_AX_FORCE && a < VF_AX_COUNT ? extra_names[a - VF_AX_FORCE] : "?";
}

const char *vf_study_axis_column(int a)
{
    if (a >= 0 && a < VF_PARAM_COUNT)
        return vf_param_column((vf_param_field)a);
    if (a >= VF_AX_ALIAS && a < VF_AX_FORCE)
        return alias_columns[a - VF_AX_ALIAS];
    return a >= VF_AX_FORCE && a < VF_AX_COUNT ? extra_columns[a - VF_AX_FORCE] : "?";
}

int vf_study_axis_from_name(const char *name)
{
    for (int a = 0; a < VF_AX_COUNT; ++a)
        if (strcmp(name, vf_study_axis_name(a)) == 0)
            return a;
    return -1;
}

/* the model fields an axis sets and how specifically (params.h) */
unsigned vf_study_axis_fields(int a, int *level)
{
    if (a >= 0 && a < VF_PARAM_COUNT) {
        *level = 2;
        return VF_PARAM_BIT(a);
    }
    if (a >= VF_AX_ALIAS && a < VF_AX_FORCE) {
        *level = vf_param_aliases[a - VF_AX_ALIAS].level;
        return vf_param_aliases[a - VF_AX_ALIAS].fields;
    }
    *level = -1;
    return 0;
}

/* the quantity's own axes, innermost first, and the model fields it uses */
static int quantity_axes(vf_quantity q, int *order, unsigned *usable)
{
    switch (q) {
    case VF_Q_STEADY:
    case VF_Q_UQ:
        order[0] = VF_AX_K, order[1] = VF_AX_OMEGA, order[2] = VF_AX_B;
        *usable = VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_k) | VF_PARAM_BIT(VF_PARAM_b) |
                  VF_PARAM_BIT(VF_PARAM_OMEGA);
        return 3;
    case VF_Q_KC:
        order[0] = VF_AX_OMEGA, order[1] = VF_AX_B;
        *usable = VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_b) | VF_PARAM_BIT(VF_PARAM_OMEGA);
        return 2;
    case VF_Q_OMEGA:
        order[0] = VF_AX_FORCE, order[1] = VF_AX_K, order[2] = VF_AX_B;
        *usable = VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_k) | VF_PARAM_BIT(VF_PARAM_b);
        return 3;
    case VF_Q_DESIGN:
        order[0] = VF_AX_MARGIN, order[1] = VF_AX_FORCE;
        *usable = VF_PARAM_PLATFORM;
        return 2;
    case VF_Q_LOCOMOTION:
        order[0] = VF_AX_OMEGA;
        *usable = VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_OMEGA);
        return 1;
    case VF_Q_PLANAR:
        order[0] = VF_AX_OMEGA_D, order[1] = VF_AX_OMEGA_E, order[2] = VF_AX_SENSE;
        *usable = VF_PARAM_PLATFORM;
        return 3;
    default:
        order[0] = VF_AX_OBJECT_MASS;
        *usable = VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_OBJECT_MASS) |
                  VF_PARAM_OBJECT_FRICTION;
        return 1;
    }
}

/* Sets the axes' values: value[k] for axis order[k], the most specific
 * axis of a field winning (ties between axes are refused by the check). */
static void apply_axes(vf_params *p, const int *axes, const double *value, int n)
{
    int level[VF_PARAM_COUNT];
    for (int f = 0; f < VF_PARAM_COUNT; ++f)
        level[f] = -1;
    for (int k = 0; k < n; ++k) {
        int lv;
        const unsigned fields = vf_study_axis_fields(axes[k], &lv);
        for (int f = 0; f < VF_PARAM_COUNT; ++f)
            if ((fields & VF_PARAM_BIT(f)) && lv >= level[f]) {
                vf_param_set(p, (vf_param_field)f, value[k]);
                level[f] = lv;
            }
    }
}

/* the axis among `axes` that gives field f at the end, -1 if none */
static int axis_of_field(const int *axes, int n, int f)
{
    int best = -1, best_level = -1;
    for (int k = 0; k < n; ++k) {
        int lv;
        if ((vf_study_axis_fields(axes[k], &lv) & VF_PARAM_BIT(f)) && lv >= best_level) {
            best = axes[k];
            best_level = lv;
        }
    }
    return best;
}

/* ---- vf_study_check, in steps; each names the bad axis in *bad ---------- */

/* the quantity's own axes and the model fields it uses */
typedef struct {
    int own[3], nown, is_own[VF_AX_COUNT], in_points[VF_AX_COUNT];
    unsigned usable;
} check_ctx;

/* every axis given is one the quantity uses */
static vf_status check_axes_used(const vf_study *s, const check_ctx *k, int *bad, char *err,
                                 size_t n)
{
    for (int a = 0; a < VF_AX_COUNT; ++a) {
        if (!s->axis_set[a] || k->is_own[a])
            continue;
        int lv;
        const unsigned fields = vf_study_axis_fields(a, &lv);
        if (!(fields & k->usable)) {
            *bad = a;
            char names[300] = "";
            for (int i = 0; i < k->nown; ++i)
                snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s",
                         i ? ", " : "", vf_study_axis_name(k->own[i]));
            vf_msg(err, n,
                   "is not an axis of quantity '%s' (its axes: %s, and the model parameters "
                   "it uses)",
                   vf_quantity_str(s->quantity), names);
            return VF_ERR_INVALID_INPUT;
        }
    }
    return VF_OK;
}

/* points: their columns are axes the quantity uses, the grid's axes
 * single values, a column at most once */
static vf_status check_points(const vf_study *s, check_ctx *k, int *bad, char *err,
                              size_t n)
{
    if (s->npts > 0) {
        if (!s->pts || s->npcols < 1 || s->npcols > VF_AX_COUNT) {
            vf_msg(err, n, "a list of points without columns");
            return VF_ERR_INVALID_INPUT;
        }
        for (int c = 0; c < s->npcols; ++c) {
            const int a = s->pcol[c];
            int lv;
            if (a < 0 || a >= VF_AX_FORCE || !(vf_study_axis_fields(a, &lv) & k->usable) ||
                k->in_points[a]) {
                *bad = a >= 0 && a < VF_AX_COUNT ? a : -1;
                vf_msg(err, n, "%s is %s", a >= 0 && a < VF_AX_COUNT ? vf_study_axis_name(a) : "?",
                       a >= 0 && a < VF_AX_COUNT && k->in_points[a]
                           ? "a column of the points twice"
                           : "not a model parameter this quantity uses, so it cannot be a column "
                             "of the points");
                return VF_ERR_INVALID_INPUT;
            }
            k->in_points[a] = 1;
        }
        /* an axis may share a field with a column only if it is more
         * specific (it then wins at every point, fold_axes) */
        for (int a = 0; a < VF_AX_COUNT; ++a) {
            int la, lb;
            const unsigned fa = vf_study_axis_fields(a, &la);
            for (int c = 0; c < s->npcols && s->axis_set[a] && fa; ++c)
                if ((vf_study_axis_fields(s->pcol[c], &lb) & fa) && !(la > lb)) {
                    *bad = a;
                    vf_msg(err, n, "names a field that the points' column %s gives too",
                           vf_study_axis_name(s->pcol[c]));
                    return VF_ERR_INVALID_INPUT;
                }
        }
        for (int a = 0; a < VF_AX_COUNT; ++a)
            if (s->axis_set[a] && s->axis[a].n != 1) {
                *bad = a;
                vf_msg(err, n, "has %ld values, and a study of points takes one value on each "
                               "other axis",
                       s->axis[a].n);
                return VF_ERR_INVALID_INPUT;
            }
    }
    return VF_OK;
}

/* two axes of the same specificity naming one field (point columns
 * included) */
static vf_status check_same_field(const vf_study *s, const check_ctx *k, int *bad, char *err,
                                  size_t n)
{
    for (int a = 0; a < VF_AX_COUNT; ++a) {
        int la;
        const unsigned fa = vf_study_axis_fields(a, &la);
        if (!(s->axis_set[a] || k->in_points[a]) || !fa)
            continue;
        for (int b = a + 1; b < VF_AX_COUNT; ++b) {
            int lb;
            const unsigned fb = vf_study_axis_fields(b, &lb);
            if (!(s->axis_set[b] || k->in_points[b]) || lb != la || !(fa & fb))
                continue;
            int f = 0;
            while (!((fa & fb) & VF_PARAM_BIT(f)))
                ++f;
            *bad = b;
            vf_msg(err, n,
                   "sets %s, as --%s does, with the same specificity: give --%s on its own to "
                   "say which",
                   vf_param_name((vf_param_field)f), vf_study_axis_name(a),
                   vf_param_name((vf_param_field)f));
            return VF_ERR_INVALID_INPUT;
        }
    }
    return VF_OK;
}

/* the axes a quantity needs, and the defaults of those it can do without */
static vf_status check_required(vf_study *s, int *bad, char *err, size_t n)
{
    if ((s->quantity == VF_Q_OMEGA || s->quantity == VF_Q_DESIGN) && !s->axis_set[VF_AX_FORCE]) {
        *bad = VF_AX_FORCE;
        vf_msg(err, n, "is required for quantity '%s' (the target mean forces, N)",
               vf_quantity_str(s->quantity));
        return VF_ERR_INVALID_INPUT;
    }
    if (s->quantity == VF_Q_DESIGN && !s->axis_set[VF_AX_MARGIN])
        vf_axis_single(&s->axis[VF_AX_MARGIN], s->design.margin);
    if (s->quantity == VF_Q_PLANAR) {
        for (int a = VF_AX_OMEGA_D; a <= VF_AX_OMEGA_E; ++a)
            if (!s->axis_set[a]) {
                *bad = a;
                vf_msg(err, n, "is required for quantity planar (the speeds of motor %s, rad/s)",
                       a == VF_AX_OMEGA_D ? "D" : "E");
                return VF_ERR_INVALID_INPUT;
            }
        if (!s->axis_set[VF_AX_SENSE])
            vf_axis_single(&s->axis[VF_AX_SENSE], -1.0);
    }
    return VF_OK;
}

/* the quantity's own axes first, then the others in the order of their
 * ids; those with a single value folded into the model; the point count */
static vf_status fold_axes(vf_study *s, const check_ctx *k, double *total, char *err, size_t n)
{
    s->naxes = 0;
    for (int i = 0; i < k->nown; ++i) {
        const int a = k->own[i];
        /* a model field the study does not give: the model's value (force is
         * required; the margin came from [design] above) */
        if (!s->axis_set[a] && a < VF_PARAM_COUNT)
            vf_axis_single(&s->axis[a], vf_param_get(&s->params, (vf_param_field)a));
        s->order[s->naxes++] = a;
    }
    s->nown = k->nown;
    /* a single value is the model's, unless a less specific axis or point
     * column of several values sets one of its fields: then it stays an
     * axis (a column of one value), applied after that one at every point,
     * so that the more specific setting wins there too */
    int kept[VF_AX_COUNT] = {0};
    for (int level = 0; level <= 2; ++level)
        for (int a = 0; a < VF_AX_FORCE; ++a) {
            int lv;
            const unsigned fields = vf_study_axis_fields(a, &lv);
            if (!s->axis_set[a] || k->is_own[a] || s->axis[a].n != 1 || !fields || lv != level)
                continue;
            for (int b = 0; b < VF_AX_FORCE && !kept[a]; ++b) {
                int lb;
                const unsigned fb = vf_study_axis_fields(b, &lb);
                const int many = (s->axis_set[b] && s->axis[b].n > 1) || k->in_points[b];
                kept[a] = many && lb < lv && (fb & fields);
            }
            if (kept[a])
                continue;
            const double v = vf_axis_value(&s->axis[a], 0);
            apply_axes(&s->params, &a, &v, 1);
        }
    for (int a = 0; a < VF_AX_FORCE; ++a)
        if (s->axis_set[a] && !k->is_own[a] && (s->axis[a].n > 1 || kept[a]))
            s->order[s->naxes++] = a;
    *total = 1.0;
    for (int i = 0; i < s->naxes; ++i)
        *total *= (double)s->axis[s->order[i]].n;
    if (s->npts > 0)
        *total = (double)s->npts;
    if (*total > (double)VF_GRID_MAX_POINTS) {
        vf_msg(err, n, "the grid has %.0f points, more than the limit of %ld", *total,
               VF_GRID_MAX_POINTS);
        return VF_ERR_INVALID_INPUT;
    }
    return VF_OK;
}

/* the values of the axes that are not model fields: forces, margins,
 * the planar speeds and senses */
static vf_status check_axis_values(const vf_study *s, int *bad, char *err, size_t n)
{
    for (int i = 0; i < s->naxes; ++i) {
        const int a = s->order[i];
        double lo, hi;
        vf_axis_range(&s->axis[a], &lo, &hi);
        if (a == VF_AX_FORCE && !(lo > 0.0)) {
            *bad = a;
            vf_msg(err, n, "'%s': forces must be > 0 N", s->axis[a].spec);
            return VF_ERR_INVALID_INPUT;
        }
        if (a == VF_AX_MARGIN && !(lo >= 0.0 && hi < 1.0)) {
            *bad = a;
            vf_msg(err, n, "'%s': margins must be in [0, 1)", s->axis[a].spec);
            return VF_ERR_INVALID_INPUT;
        }
        if ((a == VF_AX_OMEGA_D || a == VF_AX_OMEGA_E) && !(lo > 0.0)) {
            *bad = a;
            vf_msg(err, n, "'%s': the speeds must be > 0 rad/s", s->axis[a].spec);
            return VF_ERR_INVALID_INPUT;
        }
        if (a == VF_AX_SENSE)
            for (long j = 0; j < s->axis[a].n; ++j) {
                const double v = vf_axis_value(&s->axis[a], j);
                if (v != -1.0 && v != 1.0) {
                    *bad = a;
                    vf_msg(err, n, "'%s': a sense is same, opposite or both", s->axis[a].spec);
                    return VF_ERR_INVALID_INPUT;
                }
            }
    }
    return VF_OK;
}

/* every model value in its domain at every corner of the grid: the
 * constraints (bounds, kinetic <= static) are linear in each value, so
 * the corners are the worst cases. Lift-off is not checked here: a
 * point at or above it gets a row with status liftoff. */
static vf_status check_corners(const vf_study *s, const check_ctx *k, int *bad, char *err,
                               size_t n)
{
    int maxes[VF_AX_COUNT], nm = 0;
    for (int i = 0; i < s->naxes; ++i)
        if (s->order[i] < VF_AX_FORCE)
            maxes[nm++] = s->order[i];
    unsigned mask = (k->usable | VF_PARAM_PLATFORM | VF_PARAM_OBJECT_FRICTION) &
                    ~VF_PARAM_BIT(VF_PARAM_OMEGA);
    if (s->quantity == VF_Q_ONSET)
        mask &= ~(VF_PARAM_BIT(VF_PARAM_k) | VF_PARAM_BIT(VF_PARAM_b));
    /* points: a point outside the domain gets a row with its status; the
     * single values of the grid are still checked here (with a point
     * column's field left out) */
    if (s->npts > 0)
        for (int c = 0; c < s->npcols; ++c) {
            int lv;
            mask &= ~vf_study_axis_fields(s->pcol[c], &lv);
        }
    const long corners = nm < 20 ? 1L << nm : 1L << 20;
    for (long c = 0; c < corners; ++c) {
        double v[VF_AX_COUNT];
        for (int k = 0; k < nm; ++k) {
            double lo, hi;
            vf_axis_range(&s->axis[maxes[k]], &lo, &hi);
            v[k] = (c >> k) & 1 ? hi : lo;
        }
        vf_params q = s->params;
        apply_axes(&q, maxes, v, nm);
        vf_error pe;
        vf_status rc = vf_params_validate(&q, mask, &pe);
        if (rc == VF_OK && (k->usable & VF_PARAM_BIT(VF_PARAM_OMEGA)) &&
            !(q.omega_rad_s > 0.0 && isfinite(q.omega_rad_s))) {
            rc = VF_ERR_INVALID_INPUT;
            pe.id = VF_PARAM_OMEGA;
            vf_msg(pe.message, sizeof pe.message, "must be > 0 rad/s, got %.17g", q.omega_rad_s);
        }
        if (rc == VF_OK && s->quantity != VF_Q_ONSET)
            rc = vf_params_check_friction(&q, &pe);
        const vf_param_field f = (vf_param_field)pe.id;
        const char *m2 = pe.message;
        if (rc != VF_OK) {
            const int a = axis_of_field(maxes, nm, f);
            if (a >= 0) {
                *bad = a;
                vf_msg(err, n, "'%s': %s%s%s", s->axis[a].spec,
                       a >= VF_AX_ALIAS ? vf_param_name(f) : "", a >= VF_AX_ALIAS ? " " : "",
                       m2);
            } else {
                vf_msg(err, n, "%s: %s", vf_param_name(f), m2);
            }
            return VF_ERR_INVALID_INPUT;
        }
    }
    return VF_OK;
}

vf_status vf_study_planar_check(const vf_study *s, vf_error *err)
{
    vf_planar q = s->planar;
    q.omega_d_rad_s = vf_axis_value(&s->axis[VF_AX_OMEGA_D], 0);
    q.omega_e_rad_s = vf_axis_value(&s->axis[VF_AX_OMEGA_E], 0);
    /* a sense not given is the default, opposite (vf_study_check sets it) */
    const double sense = s->axis_set[VF_AX_SENSE] ? vf_axis_value(&s->axis[VF_AX_SENSE], 0) : -1.0;
    q.sense = sense > 0.0 ? VF_SENSE_SAME : VF_SENSE_OPPOSITE;
    if (vf_planar_validate(&s->params, &q, err) == VF_ERR_INVALID_INPUT)
        return VF_ERR_INVALID_INPUT;
    vf_error_clear(err); /* a lift-off is a row's status */
    return VF_OK;
}

/* what a quantity checks of its own settings: the planar geometry, the
 * design problem */
static vf_status check_quantity(const vf_study *s, char *err, size_t n)
{
    if (s->quantity == VF_Q_PLANAR) {
        vf_error pe;
        if (vf_study_planar_check(s, &pe) != VF_OK) {
            if (pe.kind == VF_INPUT_PLANAR)
                vf_msg(err, n, "--%s: %s", pe.name, pe.message);
            else
                vf_msg(err, n, "%s", pe.message);
            return VF_ERR_INVALID_INPUT;
        }
    }
    if (s->quantity == VF_Q_DESIGN) {
        vf_design_problem d = s->design;
        d.params = s->params;
        d.force_n = 1.0;
        if (d.force_tol_n < 0.0)
            d.force_tol_n = 0.01;
        vf_error de;
        if (vf_design_check(&d, &de) != VF_OK) {
            vf_msg(err, n, "design %s: %s", de.name, de.message);
            return VF_ERR_INVALID_INPUT;
        }
    }
    return VF_OK;
}

/* quantity uq: the nominal point's k_c and steady state, where every
 * sample's start */
static vf_status uq_nominal(vf_study *s)
{
    memset(&s->nominal_kc, 0, sizeof s->nominal_kc);
    s->nominal_kc.status = VF_ERR_NOT_CONVERGED;
    memset(&s->nominal_steady, 0, sizeof s->nominal_steady);
    s->nominal_steady.status = VF_ERR_NOT_CONVERGED;
    if (s->quantity != VF_Q_UQ)
        return VF_OK;
    vf_steady_workspace *ws = vf_steady_workspace_new();
    if (!ws)
        return VF_ERR_NO_MEMORY;
    vf_params q = s->params;
    q.k_n_per_m = vf_axis_value(&s->axis[VF_AX_K], 0);
    q.omega_rad_s = vf_axis_value(&s->axis[VF_AX_OMEGA], 0);
    q.b_n_s_per_m = vf_axis_value(&s->axis[VF_AX_B], 0);
    vf_kc_compute(ws, &q, &s->opts, &s->nominal_kc);
    vf_steady_solve(ws, &q, &s->opts, &s->nominal_steady);
    vf_steady_workspace_free(ws);
    return VF_OK;
}

static vf_status check_study(vf_study *s, int *bad, char *err, size_t n);

vf_status vf_study_check(vf_study *s, vf_error *err)
{
    vf_error_clear(err);
    int bad = -1;
    const vf_status rc = check_study(s, &bad, vf_error_buf(err), vf_error_size(err));
    if (rc != VF_OK)
        vf_error_input(err, bad >= 0 ? VF_INPUT_AXIS : VF_INPUT_NONE, bad,
                       bad >= 0 ? vf_study_axis_name(bad) : "");
    return rc;
}

static vf_status check_study(vf_study *s, int *bad, char *err, size_t n)
{
    *bad = -1;
    check_ctx k;
    memset(&k, 0, sizeof k);
    k.nown = quantity_axes(s->quantity, k.own, &k.usable);
    for (int i = 0; i < k.nown; ++i)
        k.is_own[k.own[i]] = 1;
    double total;
    vf_status rc;
    if ((rc = check_axes_used(s, &k, bad, err, n)) != VF_OK ||
        (rc = check_points(s, &k, bad, err, n)) != VF_OK ||
        (rc = check_same_field(s, &k, bad, err, n)) != VF_OK ||
        (rc = check_required(s, bad, err, n)) != VF_OK ||
        (rc = fold_axes(s, &k, &total, err, n)) != VF_OK ||
        (rc = check_axis_values(s, bad, err, n)) != VF_OK ||
        (rc = check_corners(s, &k, bad, err, n)) != VF_OK ||
        (rc = check_quantity(s, err, n)) != VF_OK)
        return rc;
    s->chain_length = (s->npts == 0 && (s->quantity == VF_Q_STEADY || s->quantity == VF_Q_UQ ||
                                         s->quantity == VF_Q_OMEGA || s->quantity == VF_Q_KC))
                          ? s->axis[s->order[0]].n
                          : 1;
    if ((rc = uq_nominal(s)) != VF_OK)
        return rc;
    s->points = (long)total;
    s->chains = s->points / s->chain_length;
    return VF_OK;
}

/* Each quantity's columns beside its row writers (quantities[], after the
 * writers below): its inputs, then the extra axes, then its outputs. */
struct chain_ctx;
typedef struct {
    const char *inputs, *outputs; /* the column names, comma-separated */
    void (*put_inputs)(struct chain_ctx *c, vf_text *out);
    void (*put_outputs)(struct chain_ctx *c, vf_text *out);
} quantity_def;
static const quantity_def quantities[VF_Q_COUNT];

/* a point column that is one of the quantity's own axes is in its input
 * columns already */
static int own_axis(const vf_study *s, int a)
{
    for (int i = 0; i < s->nown; ++i)
        if (s->order[i] == a)
            return 1;
    return 0;
}

static size_t columns(const vf_study *s, char *buf, size_t n)
{
    size_t len = (size_t)snprintf(buf, n, "%s", quantities[s->quantity].inputs);
    for (int i = s->nown; i < s->naxes && len < n; ++i)
        len += (size_t)snprintf(buf + len, n - len, ",%s", vf_study_axis_column(s->order[i]));
    for (int c = 0; c < s->npcols && s->npts > 0 && len < n; ++c)
        if (!own_axis(s, s->pcol[c]))
            len += (size_t)snprintf(buf + len, n - len, ",%s", vf_study_axis_column(s->pcol[c]));
    if (len < n)
        len += (size_t)snprintf(buf + len, n - len, ",%s", quantities[s->quantity].outputs);
    return len;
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
        emitf(k, "%s%s = ", i ? ", " : "", vf_study_axis_name(a));
        emit_axis(k, &s->axis[a]);
        emitf(k, " (%ld)", s->axis[a].n);
    }
    emitf(k, "; %ld points in %ld chains of %ld (each chain continued along %s)\n",
          s->points, s->chains, s->chain_length, vf_study_axis_name(s->order[0]));
    if (s->npts > 0) {
        emits(k, "# points: ");
        for (int c = 0; c < s->npcols; ++c)
            emitf(k, "%s%s", c ? ", " : "", vf_study_axis_name(s->pcol[c]));
        emitf(k, " (%ld) from ", s->npts);
        emits(k, s->psource);
        emits(k, "\n# values: ");
        for (long i = 0; i < s->npts; ++i)
            for (int c = 0; c < s->npcols; ++c)
                emitf(k, "%s%.17g", c ? "," : (i ? ";" : ""), s->pts[i * s->npcols + c]);
        emits(k, "\n");
    }
    emits(k, "# model:");
    for (int f = 0; f < VF_PARAM_COUNT; ++f)
        emitf(k, " %s=%.17g", vf_param_column((vf_param_field)f),
              vf_param_get(&s->params, (vf_param_field)f));
    emitf(k, " (axes override these)\n# solver: residual_tol=%.17g max_iterations=%d "
             "min_phase_rad=%.17g guesses=%u",
          o->residual_tol, o->max_iterations, o->min_phase_rad, o->guesses);
    /* the speed for a force is eq 31's Ceres solve where the plugin is
     * there, Brent's method where not: rows agree only to ~1e-13, so the
     * header (and the study id) says which, and merge or --resume refuse
     * to mix them */
    if (s->quantity == VF_Q_OMEGA)
        emitf(k, " eq31=%s", vf_ceres_available() ? "ceres" : "brent");
    emits(k, "\n");
    if (s->quantity == VF_Q_PLANAR)
        emitf(k, "# planar: l_m=%.17g h0_m=%.17g motor_x_m=%.17g motor_y_m=%.17g "
                 "inertia_kg_m2=%.17g phase_rad=%.17g\n",
              s->planar.l_m, s->planar.h0_m, s->planar.motor_x_m, s->planar.motor_y_m,
              s->planar.inertia_kg_m2, s->planar.phase_rad);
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
    char cols[4096];
    columns(s, cols, sizeof cols);
    emits(&k, cols);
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
                         double *margin, double *value)
{
    *p = s->params;
    *force = NAN;
    *margin = NAN;
    long r = s->npts > 0 ? 0 : index;
    int axes[2 * VF_AX_COUNT], nm = 0;
    double v[2 * VF_AX_COUNT];
    for (int i = 0; i < s->naxes; ++i) {
        const int a = s->order[i];
        const long j = r % s->axis[a].n;
        r /= s->axis[a].n;
        value[i] = vf_axis_value(&s->axis[a], j);
        if (a == VF_AX_FORCE) {
            *force = value[i];
        } else if (a == VF_AX_MARGIN) {
            *margin = value[i];
        } else if (a < VF_AX_FORCE) {
            axes[nm] = a;
            v[nm++] = value[i];
        }
    }
    if (s->npts > 0) /* the point's values; value[] gets them after the grid's */
        for (int c = 0; c < s->npcols; ++c) {
            axes[nm] = s->pcol[c];
            v[nm++] = value[s->naxes + c] = s->pts[index * s->npcols + c];
        }
    apply_axes(p, axes, v, nm);
}

#define ROW_MAX (1024 + 26 * VF_AX_COUNT) /* longest row: 30 fields of <= 26 characters,
                                             a cycle shape and the axes */

/* ",<shape>" with the shape or an empty field */
static void put_shape(vf_text *t, const vf_steady *s, int ok)
{
    if (s->status == VF_ERR_SUBHARMONIC) {
        char buf[24];
        snprintf(buf, sizeof buf, "period-%d", s->period_cycles);
        put_str(t, buf);
        return;
    }
    put_str(t, ok ? s->cycle_shape : "");
}

/* A steady chain runs along k at fixed everything else, and the
 * permissible range is 0 < k < k_c (docs/model.md section 5). Past the
 * chain's first point that detaches (by the full solve), a point with a
 * larger k therefore lies beyond k_c too and needs only its own check: the
 * detaching root continued to its k and certified as detaching, or, where
 * that branch has ended, the lightest contact retreating from the wall.
 * Anything else (an attached point, a check that does not confirm) gets
 * the full solve. */
typedef struct {
    vf_steady prev;     /* the last certified state */
    int have;
    double k_prev;      /* the k of the last point, to know the chain ascends */
    double k_detach;    /* the first detaching k of the chain, NaN if none yet */
    vf_steady beyond;   /* the detaching branch, at the last point checked */
    int have_beyond;
} steady_chain;

static void steady_point(vf_steady_workspace *ws, const vf_steady_options *o, const vf_params *p,
                         steady_chain *c, vf_steady *st)
{
    const double k = p->k_n_per_m;
    const int ascending = !isnan(c->k_prev) && k > c->k_prev;
    c->k_prev = k;
    if (ascending && k > c->k_detach) {
        if (c->have_beyond) {
            vf_steady_options warm = *o;
            warm.guesses = VF_GUESS_WARM;
            if (vf_steady_solve_from(ws, p, &warm, &c->beyond, st) == VF_ERR_DETACHES) {
                c->beyond = *st;
                return;
            }
        }
        if (vf_steady_lightest_contact_retreats(p)) {
            vf_steady_clear(st, p->omega_rad_s);
            st->status = VF_ERR_DETACHES;
            return;
        }
    }
    const vf_status rc = c->have ? vf_steady_solve_from(ws, p, o, &c->prev, st)
                                 : vf_steady_solve(ws, p, o, st);
    if (rc == VF_OK) {
        c->prev = *st;
        c->have = 1;
        c->k_detach = NAN; /* attached again: the shortcut needs a new anchor */
        c->have_beyond = 0;
        return;
    }
    if (rc == VF_ERR_DETACHES && isnan(c->k_detach)) {
        c->k_detach = k;
        if (st->residual_norm <= o->residual_tol) {
            c->beyond = *st;
            c->have_beyond = 1;
        }
    }
}

/* the steady columns, from status to x1_rel_error_est */
static void put_steady(vf_text *out, const vf_steady *st)
{
    put_str(out, vf_status_str(st->status));
    /* a rejected root is not a result: NaN in every result column; a push
     * of n cycles (cycle_shape period-n) has the simulator's forces */
    const int ok = st->status == VF_OK, sub = st->status == VF_ERR_SUBHARMONIC;
    const double v[] = {st->x1_m, st->x2_m, st->x3_m, st->theta1_rad, st->theta2_rad,
                        st->theta3_rad, st->force_mean_n, st->force_mean_eq30_n,
                        st->force_min_n, st->force_max_n, st->ripple, st->residual_norm};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i)
        put_num(out, ok || (sub && (i == 6 || i == 8 || i == 9 || i == 10)) ? v[i] : NAN, 0);
    put_long(out, st->iterations, 0);
    put_shape(out, st, ok);
    put_str(out, ok ? vf_stability_str(st->stability) : "");
    put_num(out, ok ? st->return_map_slope : NAN, 0);
    put_num(out, ok ? st->x1_rel_error_est : NAN, 0);
}

static int count_fields(const char *cols)
{
    int n = 1;
    for (const char *c = cols; *c; ++c)
        n += *c == ',';
    return n;
}

void vf_study_free_points(vf_study *s)
{
    free(s->pts);
    s->pts = NULL;
    s->npts = 0;
}

/* ---- the opaque study: making and describing one ------------------------ */

vf_study *vf_study_new(vf_quantity q)
{
    vf_study *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->quantity = q;
    vf_params_default(&s->params);
    vf_steady_options_default(&s->opts);
    vf_design_problem_default(&s->design);
    vf_planar_default(&s->planar);
    return s;
}

void vf_study_free(vf_study *s)
{
    if (!s)
        return;
    vf_study_free_points(s);
    free(s);
}

void vf_study_set_name(vf_study *s, const char *name)
{
    snprintf(s->name, sizeof s->name, "%s", name ? name : "");
}

void vf_study_set_params(vf_study *s, const vf_params *p)
{
    s->params = *p;
}

void vf_study_set_options(vf_study *s, const vf_steady_options *o)
{
    s->opts = *o;
}

void vf_study_set_design(vf_study *s, const vf_design_problem *d)
{
    s->design = *d;
}

void vf_study_set_planar(vf_study *s, const vf_planar *pl)
{
    s->planar = *pl;
}

vf_status vf_study_set_axis(vf_study *s, int axis, const char *spec, vf_error *err)
{
    if (axis < 0 || axis >= VF_AX_COUNT) {
        vf_error_clear(err);
        vf_msg(vf_error_buf(err), vf_error_size(err), "axis %d is not a study axis", axis);
        return VF_ERR_INVALID_INPUT;
    }
    const vf_status rc = vf_axis_parse(spec, &s->axis[axis], err);
    if (rc != VF_OK) {
        vf_error_input(err, VF_INPUT_AXIS, axis, vf_study_axis_name(axis));
        return rc;
    }
    s->axis_set[axis] = 1;
    return VF_OK;
}

vf_status vf_study_set_points(vf_study *s, int ncols, const int *cols, long npts,
                              const double *values, const char *source)
{
    if (npts < 1 || ncols < 1 || ncols > VF_AX_COUNT || !cols || !values ||
        (size_t)npts > SIZE_MAX / sizeof(double) / (size_t)ncols)
        return VF_ERR_INVALID_INPUT;
    for (int j = 0; j < ncols; ++j)
        if (cols[j] < 0 || cols[j] >= VF_AX_COUNT)
            return VF_ERR_INVALID_INPUT;
    const size_t n = (size_t)npts * (size_t)ncols;
    double *copy = malloc(n * sizeof *copy);
    if (!copy)
        return VF_ERR_NO_MEMORY;
    memcpy(copy, values, n * sizeof *copy);
    vf_study_free_points(s);
    s->pts = copy;
    s->npts = npts;
    s->npcols = ncols;
    memcpy(s->pcol, cols, (size_t)ncols * sizeof cols[0]);
    snprintf(s->psource, sizeof s->psource, "%s", source ? source : "");
    return VF_OK;
}

long vf_study_points(const vf_study *s)
{
    return s->points;
}

long vf_study_chains(const vf_study *s)
{
    return s->chains;
}

long vf_study_chain_length(const vf_study *s)
{
    return s->chain_length;
}

vf_quantity vf_study_quantity(const vf_study *s)
{
    return s->quantity;
}

/* What a chain carries from point to point, and the point being written */
typedef struct chain_ctx {
    const vf_study *s;
    vf_steady_workspace *ws;
    vf_params p;          /* the point's model */
    double F, mg;         /* its target force and margin (omega, design) */
    const double *value;  /* its axes' values, the quantity's own first */
    long j;               /* its place in the chain */
    steady_chain chain;   /* steady, uq: the continuation along k */
    vf_kc chain_kc;       /* uq: the chain's k_c (it does not depend on k) */
    vf_kc prev_kc;        /* kc: the last finite k_c, where the next starts */
    int have_kc;
    vf_omega_scan *scan;  /* omega: the chain's speed scan */
} chain_ctx;

static void in_k_b_omega(chain_ctx *c, vf_text *out)
{
    put_num(out, c->p.k_n_per_m, 0);
    put_num(out, c->p.b_n_s_per_m, 0);
    put_num(out, c->p.omega_rad_s, 0);
}

static void in_omega_b(chain_ctx *c, vf_text *out)
{
    put_num(out, c->p.omega_rad_s, 0);
    put_num(out, c->p.b_n_s_per_m, 0);
}

static void in_k_b_force(chain_ctx *c, vf_text *out)
{
    put_num(out, c->p.k_n_per_m, 0);
    put_num(out, c->p.b_n_s_per_m, 0);
    put_num(out, c->F, 0);
}

static void in_object_mass(chain_ctx *c, vf_text *out)
{
    put_num(out, c->p.object_mass_kg, 0);
}

static void in_margin_force(chain_ctx *c, vf_text *out)
{
    put_num(out, c->mg, 0);
    put_num(out, c->F, 0);
}

static void in_omega(chain_ctx *c, vf_text *out)
{
    put_num(out, c->p.omega_rad_s, 0);
}

static void in_planar(chain_ctx *c, vf_text *out)
{
    put_num(out, c->value[0], 0);
    put_num(out, c->value[1], 0);
    put_str(out, c->value[2] > 0.0 ? "same" : "opposite");
}

static void out_steady(chain_ctx *c, vf_text *out)
{
    vf_steady st;
    steady_point(c->ws, &c->s->opts, &c->p, &c->chain, &st);
    put_steady(out, &st);
}

static void out_uq(chain_ctx *c, vf_text *out)
{
    out_steady(c, out);
    /* k_c does not depend on k: once per chain, from the nominal k_c */
    if (c->j == 0)
        vf_kc_compute_from(c->ws, &c->p, &c->s->opts, &c->s->nominal_kc, &c->chain_kc);
    const vf_kc *kc = &c->chain_kc;
    const int kok = kc->status == VF_OK;
    put_str(out, vf_status_str(kc->status));
    if (kok && isinf(kc->k_c_n_per_m))
        put_str(out, "inf");
    else
        put_num(out, kok ? kc->k_c_n_per_m : NAN, 0);
    put_num(out, kok ? c->p.k_n_per_m / kc->k_c_n_per_m : NAN, 0);
}

static void out_kc(chain_ctx *c, vf_text *out)
{
    vf_kc kc;
    const vf_status rc =
        vf_kc_compute_from(c->ws, &c->p, &c->s->opts, c->have_kc ? &c->prev_kc : NULL, &kc);
    if (rc == VF_OK && isfinite(kc.k_c_n_per_m)) {
        c->prev_kc = kc;
        c->have_kc = 1;
    }
    put_str(out, vf_status_str(rc));
    if (rc == VF_OK && isinf(kc.k_c_n_per_m))
        put_str(out, "inf"); /* attached up to 1e9 N/m: no finite k_c */
    else
        put_num(out, kc.k_c_n_per_m, 0);
    put_str(out, rc == VF_OK ? vf_status_str(kc.beyond) : "");
    put_num(out, rc == VF_OK ? kc.at_kc.x1_m : NAN, 0);
    put_num(out, rc == VF_OK ? kc.at_kc.force_mean_n : NAN, 0);
    put_shape(out, &kc.at_kc, rc == VF_OK && isfinite(kc.k_c_n_per_m));
}

static void out_omega(chain_ctx *c, vf_text *out)
{
    vf_omega_result r;
    const vf_status rc = c->scan->n ? vf_omega_for_force(c->ws, c->scan, &c->s->opts, c->F, &r)
                                    : VF_ERR_NO_LOCOMOTION;
    const int ok = rc == VF_OK;
    put_str(out, vf_status_str(rc));
    put_num(out, ok ? r.omega_rad_s : NAN, 0);
    put_num(out, ok ? r.state.force_mean_n : NAN, 0);
    put_num(out, ok ? r.state.ripple : NAN, 0);
    put_num(out, ok ? r.state.x1_m : NAN, 0);
    put_long(out, ok ? r.iterations : 0, 0);
    put_shape(out, &r.state, ok);
}

static void out_design(chain_ctx *c, vf_text *out)
{
    vf_design_problem d = c->s->design;
    d.params = c->p;
    d.force_n = c->F;
    d.margin = c->mg;
    d.threads = 1; /* the sweep spreads the points over threads */
    if (d.force_tol_n < 0.0)
        d.force_tol_n = 0.01 * c->F;
    vf_design_result r;
    const vf_status rc = vf_design_solve(&d, &r);
    const int have = rc == VF_OK || rc == VF_ERR_INFEASIBLE;
    put_str(out, vf_status_str(rc));
    const double v[] = {r.k_n_per_m, r.b_n_s_per_m, r.omega_rad_s, r.thickness_m,
                        r.length_m, r.width_m, r.state.force_mean_n, r.state.ripple,
                        r.state.x1_m, r.k_c_n_per_m, r.stress_pa, r.safety_factor,
                        r.deflection_m};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i)
        put_num(out, have ? v[i] : NAN, 0);
    put_str(out, have ? r.violated : "");
    put_long(out, r.evaluations, 0);
    put_shape(out, &r.state, have && r.state.status == VF_OK);
}

static void out_planar(chain_ctx *c, vf_text *out)
{
    vf_planar q = c->s->planar;
    q.omega_d_rad_s = c->value[0];
    q.omega_e_rad_s = c->value[1];
    q.sense = c->value[2] > 0.0 ? VF_SENSE_SAME : VF_SENSE_OPPOSITE;
    vf_planar_options po;
    vf_planar_options_default(&po);
    po.samples_per_cycle = 0;
    vf_planar_result R;
    const vf_status rc = vf_planar_compute(&c->p, &q, &po, NULL, NULL, &R);
    put_str(out, vf_status_str(rc));
    const double v[] = {R.drift_x_per_cycle_m, R.drift_y_per_cycle_m, R.rotation_per_cycle_rad,
                        R.speed_mm_s, R.turn_rate_deg_s};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i)
        put_num(out, v[i], 0);
    put_long(out, R.period_cycles, 0);
    put_long(out, R.cycles_to_settle, 0);
}

static const char *direction_str(int d)
{
    return d > 0 ? "forward" : (d < 0 ? "backward" : "none");
}

static void out_locomotion(chain_ctx *c, vf_text *out)
{
    vf_locomotion l;
    const vf_status rc = vf_locomotion_compute(&c->p, 0.0, &l);
    const int ok = rc == VF_OK;
    put_str(out, vf_status_str(rc));
    put_num(out, ok ? l.drift_per_cycle_m : NAN, 0);
    put_num(out, ok ? l.speed_m_s : NAN, 0);
    put_str(out, ok ? direction_str(l.direction) : "");
    put_str(out, ok ? l.cycle_shape : "");
    put_long(out, l.cycles_to_settle, 0);
}

static void out_onset(chain_ctx *c, vf_text *out)
{
    vf_onset on;
    const vf_status rc = vf_onset_compute(&c->p, c->p.object_mass_kg, &on);
    const int ok = rc == VF_OK || rc == VF_ERR_NO_LOCOMOTION;
    put_str(out, vf_status_str(rc));
    put_num(out, ok ? on.omega_c_min_rad_s : NAN, 0);
    put_num(out, ok ? on.omega_onset_rad_s : NAN, 0);
    put_num(out, ok ? on.omega_liftoff_rad_s : NAN, 0);
    put_num(out, ok ? on.omega_c_min_backward_rad_s : NAN, 0);
    put_num(out, ok ? on.omega_locomotion_rad_s : NAN, 0);
    put_str(out, ok ? direction_str(on.locomotion_direction) : "");
    put_str(out, ok ? vf_onset_method_str(on.method) : "");
}

#define STEADY_OUTPUTS                                                                      \
    "status,x1_m,x2_m,x3_m,theta1_rad,theta2_rad,theta3_rad,force_mean_n,force_mean_eq30_n," \
    "force_min_n,force_max_n,ripple,residual_norm,iterations,cycle_shape,stability,"         \
    "return_map_slope,x1_rel_error_est"

static const quantity_def quantities[VF_Q_COUNT] = {
    [VF_Q_STEADY] = {"index,k_n_per_m,b_n_s_per_m,omega_rad_s", STEADY_OUTPUTS, in_k_b_omega,
                     out_steady},
    [VF_Q_KC] = {"index,omega_rad_s,b_n_s_per_m",
                 "status,k_c_n_per_m,beyond_k_c,x1_at_k_c_m,force_mean_at_k_c_n,"
                 "cycle_shape_at_k_c",
                 in_omega_b, out_kc},
    [VF_Q_OMEGA] = {"index,k_n_per_m,b_n_s_per_m,force_target_n",
                    "status,omega_rad_s,force_mean_n,ripple,x1_m,iterations,cycle_shape",
                    in_k_b_force, out_omega},
    [VF_Q_ONSET] = {"index,object_mass_kg",
                    "status,omega_c_min_rad_s,omega_onset_rad_s,omega_liftoff_rad_s,"
                    "omega_c_min_backward_rad_s,omega_locomotion_rad_s,locomotion_direction,"
                    "onset_method",
                    in_object_mass, out_onset},
    [VF_Q_DESIGN] = {"index,margin,force_target_n",
                     "status,k_n_per_m,b_n_s_per_m,omega_rad_s,thickness_m,length_m,width_m,"
                     "force_mean_n,ripple,x1_m,k_c_n_per_m,stress_pa,safety_factor,"
                     "deflection_m,violated_constraint,evaluations,cycle_shape",
                     in_margin_force, out_design},
    [VF_Q_LOCOMOTION] = {"index,omega_rad_s",
                         "status,drift_per_cycle_m,speed_m_s,direction,cycle_shape,"
                         "cycles_to_settle",
                         in_omega, out_locomotion},
    [VF_Q_UQ] = {"index,k_n_per_m,b_n_s_per_m,omega_rad_s",
                 STEADY_OUTPUTS ",k_c_status,k_c_n_per_m,k_over_k_c", in_k_b_omega, out_uq},
    [VF_Q_PLANAR] = {"index,omega_d_rad_s,omega_e_rad_s,sense",
                     "status,drift_x_per_cycle_m,drift_y_per_cycle_m,rotation_per_cycle_rad,"
                     "speed_mm_s,turn_rate_deg_s,period_cycles,cycles_to_settle",
                     in_planar, out_planar},
};

vf_status vf_study_run_chain(const vf_study *s, long c, vf_steady_workspace *ws, vf_text *out)
{
    const quantity_def *q = &quantities[s->quantity];
    const long first = c * s->chain_length;
    double value[2 * VF_AX_COUNT];
    chain_ctx cx;
    memset(&cx, 0, sizeof cx);
    cx.s = s;
    cx.ws = ws;
    cx.value = value;
    cx.chain.k_prev = cx.chain.k_detach = NAN;
    /* an uncertainty study's samples start from the nominal point */
    if (s->quantity == VF_Q_UQ && s->nominal_steady.status == VF_OK) {
        cx.chain.prev = s->nominal_steady;
        cx.chain.have = 1;
    }
    if (s->quantity == VF_Q_OMEGA) {
        cx.scan = malloc(sizeof *cx.scan);
        if (!cx.scan)
            return VF_ERR_NO_MEMORY;
        point_params(s, first, &cx.p, &cx.F, &cx.mg, value);
        if (vf_omega_scan_compute(ws, &cx.p, &s->opts, cx.scan) != VF_OK)
            cx.scan->n = 0;
    }
    for (long j = 0; j < s->chain_length; ++j) {
        const long index = first + j;
        cx.j = j;
        point_params(s, index, &cx.p, &cx.F, &cx.mg, value);
        if (reserve(out, ROW_MAX) != 0) {
            free(cx.scan);
            return VF_ERR_NO_MEMORY;
        }
        put_long(out, index, 1);
        /* the quantity's inputs, then the extra axes */
        q->put_inputs(&cx, out);
        for (int i = s->nown; i < s->naxes; ++i)
            put_num(out, value[i], 0);
        for (int k = 0; k < s->npcols && s->npts > 0; ++k)
            if (!own_axis(s, s->pcol[k]))
                put_num(out, value[s->naxes + k], 0);
        /* a point of a list outside the model's domain: its status and
         * nothing else (a grid's points were all checked before) */
        if (s->npts > 0 && vf_params_validate(&cx.p, VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_OMEGA),
                                              NULL) != VF_OK) {
            put_str(out, vf_status_str(VF_ERR_INVALID_INPUT));
            for (int k = 1; k < count_fields(q->outputs); ++k)
                put_str(out, "");
        } else {
            q->put_outputs(&cx, out);
        }
        end_row(out);
    }
    free(cx.scan);
    return VF_OK;
}
