/* study.h - a parameter study: which quantity, over which grid, with which
 * model and solver settings, and how each point becomes one CSV row.
 *
 * Quantities and their own axes, innermost (the continuation chain) first:
 *   steady      k x omega x b       steady state (steady.h); chains along k
 *   kc          omega x b           critical stiffness (inverse.h); chains
 *                                   along omega, each from its neighbour's
 *   omega       force x k x b       speed for a mean force (eq 31); chains
 *                                   along force share one speed scan
 *   onset       object-mass         omega_c_min, onset, lift-off (onset.h)
 *   design      margin x force      the best design (design.h) for each
 *                                   attachment margin and target force
 *   locomotion  omega               the free platform's cycle and speed
 *   uq          k x omega x b       the steady state and k_c (each point's
 *                                   own, its search started from the k_c
 *                                   of the study's model): what vibroforce
 *                                   uq evaluates at every sample
 *   planar      omega-d x omega-e x sense   the planar platform (planar.h)
 *                                   with the study's geometry (s->planar);
 *                                   sense -1 opposite, +1 same
 * Every other model parameter the quantity uses can be an axis too: M, m,
 * r, g, the friction coefficients and their shorthands (params.h,
 * vf_param_alias: where two axes name one field the more specific wins),
 * object-mass and the object's coefficients. Those extra axes are outer to
 * the quantity's own, in the order of their ids, and each adds a CSV
 * column after the quantity's inputs; an extra axis with a single value
 * is simply the model's value. An axis of the quantity's own that the
 * study does not give is the single value of the model parameter. Point i
 * has axis indices i0 + n0 (i1 + n1 (i2 + ...)). A chain is computed from
 * its first point on, each point starting from the last certified one
 * before it, so its rows depend on the grid alone: the same bytes
 * whatever the number of threads or shards.
 *
 * Instead of a grid a study can have a list of points (vibroforce uq's
 * samples, sweep --points): each point gives values to the same set of
 * model axes (the point columns), the quantity's own axes are single
 * values, and every point is a chain of its own (no continuation). A
 * point whose values are outside the model's domain is not an error of the
 * study: its row has status invalid_input.
 */
#ifndef VIBROFORCE_STUDY_H
#define VIBROFORCE_STUDY_H

#include <stddef.h>

#include "vibroforce/grid.h"
#include "vibroforce/design.h"
#include "vibroforce/inverse.h"
#include "vibroforce/planar.h"
#include "vibroforce/steady.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vf_quantity {
    VF_Q_STEADY = 0,
    VF_Q_KC,
    VF_Q_OMEGA,
    VF_Q_ONSET,
    VF_Q_DESIGN,
    VF_Q_LOCOMOTION,
    VF_Q_UQ,
    VF_Q_PLANAR,
    VF_Q_COUNT
} vf_quantity;

/* Axis ids: a model field (vf_param_field), a shorthand (VF_AX_ALIAS +
 * its index in vf_param_aliases), the target force or the margin. */
enum {
    VF_AX_K = VF_PARAM_k,
    VF_AX_OMEGA = VF_PARAM_OMEGA,
    VF_AX_B = VF_PARAM_b,
    VF_AX_OBJECT_MASS = VF_PARAM_OBJECT_MASS,
    VF_AX_ALIAS = VF_PARAM_COUNT,
    VF_AX_FORCE = VF_AX_ALIAS + VF_PARAM_NALIASES,
    VF_AX_MARGIN,
    VF_AX_OMEGA_D, /* planar: the motors' speeds, rad/s, and their senses */
    VF_AX_OMEGA_E,
    VF_AX_SENSE,   /* -1 opposite, +1 same */
    VF_AX_COUNT
};

/* A study is opaque: made by vf_study_new, described by the setters below,
 * completed by vf_study_check, run chain by chain, freed by
 * vf_study_free. (Its definition, src/study_def.h, is not installed: the
 * command, built with the library, reads it directly.) */
typedef struct vf_study vf_study;

/* A study of quantity q with the defaults: Table I's model
 * (vf_params_default), the default solver settings, design problem and
 * planar geometry, no axis given (each is its parameter's single value)
 * and no points. NULL if out of memory. */
VF_API vf_study *vf_study_new(vf_quantity q);
/* Frees it and its points; accepts NULL. */
VF_API void vf_study_free(vf_study *s);

/* The description. The setters copy what they are given; each may be
 * called again before vf_study_check, which must come after the last. */
VF_API void vf_study_set_name(vf_study *s, const char *name);
VF_API void vf_study_set_params(vf_study *s, const vf_params *p);
VF_API void vf_study_set_options(vf_study *s, const vf_steady_options *o);
/* quantity design: everything but margin and force (the axes);
 * force_tol_n < 0 means 1 % of each point's force */
VF_API void vf_study_set_design(vf_study *s, const vf_design_problem *d);
/* quantity planar: the geometry and phase (the speeds and sense are axes) */
VF_API void vf_study_set_planar(vf_study *s, const vf_planar *pl);
/* Axis `axis` (VF_AX_*, vf_study_axis_from_name) from its text (grid.h:
 * a value, a list, lin:, log:); VF_ERR_INVALID_INPUT with *err if the text
 * is not an axis or the id is not one. */
VF_API vf_status vf_study_set_axis(vf_study *s, int axis, const char *spec, vf_error *err);
/* Points instead of a grid: npts rows of ncols values, row-major, the
 * value of axis cols[j] in column j (model fields or shorthands), and a
 * line on where they came from; replaces any earlier points.
 * VF_ERR_NO_MEMORY, or VF_ERR_INVALID_INPUT for npts < 1, ncols outside
 * [1, VF_AX_COUNT] or an axis id that is not one. */
VF_API vf_status vf_study_set_points(vf_study *s, int ncols, const int *cols, long npts,
                                     const double *values, const char *source);

/* What vf_study_check found: the number of points (rows), of chains, and
 * of points per chain (the innermost axis's length, or 1); 0 before it. */
VF_API long vf_study_points(const vf_study *s);
VF_API long vf_study_chains(const vf_study *s);
VF_API long vf_study_chain_length(const vf_study *s);
VF_API vf_quantity vf_study_quantity(const vf_study *s);

VF_API const char *vf_quantity_str(vf_quantity q);
/* 0 on success */
VF_API vf_status vf_quantity_parse(const char *s, vf_quantity *q); /* VF_ERR_INVALID_INPUT: unknown */
/* The flag name of an axis: "k", "mu-forward", "object-mass", "force"... */
VF_API const char *vf_study_axis_name(int axis);
/* The id of an axis name, -1 if none. */
VF_API int vf_study_axis_from_name(const char *name);
/* Its CSV column: "k_n_per_m", "mu_forward", "force_target_n"... */
VF_API const char *vf_study_axis_column(int axis);
/* The model fields an axis sets (a VF_PARAM_BIT mask; 0 for the force,
 * the margin and the planar axes) and its specificity in *level: 2 a
 * field's own name, else its shorthand's (params.h, vf_param_alias), -1
 * for none. Where two settings name one field the more specific wins. */
VF_API unsigned vf_study_axis_fields(int axis, int *level);

/* Completes and validates a study: axes the quantity does not use are an
 * error, missing ones take the parameter's value, every value must be in
 * its domain at every corner of the grid (k > 0, 0 <= kinetic <= static
 * friction, ...), at most 10^9 points. With points: the point columns
 * must be axes the quantity uses, the other axes single values. A speed at or above lift-off is
 * not an error: its points get rows with status liftoff. Two axes of the
 * same specificity naming one field are an error. On failure
 * VF_ERR_INVALID_INPUT with the axis in *err (VF_INPUT_AXIS, its id and
 * name; VF_INPUT_NONE about the study as a whole; status.h). */
VF_API vf_status vf_study_check(vf_study *s, vf_error *err);

/* Quantity planar: its geometry, phase and platform at the grid's first
 * point (the omega-d and omega-e axes set), as vf_study_check checks them:
 * VF_ERR_INVALID_INPUT with the input in *err (vf_planar_validate), else VF_OK
 * (a lift-off is a row's status, not an error). */
VF_API vf_status vf_study_planar_check(const vf_study *s, vf_error *err);

/* The CSV header: '#' comment lines (tool version, study, grid with every
 * value of every axis, model, solver, a study id that identifies them) and
 * the column line. Returns its whole length, as snprintf does, and writes
 * at most n bytes (NUL-terminated): vf_study_header(s, NULL, 0) + 1 is
 * the size it needs. Nothing in it is ever cut short. */
VF_API size_t vf_study_header(const vf_study *s, char *buf, size_t n);

/* The id written in the header (FNV-1a of the whole description). */
VF_API unsigned long long vf_study_id(const vf_study *s);

/* Growable text that chains append their rows to. */
typedef struct vf_text {
    char *data;
    size_t len, cap;
} vf_text;
VF_API void vf_text_free(vf_text *t);

/* Computes chain c (0 <= c < chains) and appends its rows, one line each
 * ending in '\n', to out. Every point gets a row whatever its status;
 * VF_ERR_NO_MEMORY is the only failure. */
VF_API vf_status vf_study_run_chain(const vf_study *s, long c, vf_steady_workspace *ws,
                             vf_text *out);

#ifdef __cplusplus
}
#endif

#endif
