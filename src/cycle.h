/* cycle.h - periodic pushes against a wall of any mode sequence
 * (docs/model.md section 8): the periodicity conditions of a fixed
 * sequence of stick and slip phases with exact Jacobians, their
 * certification, the stability of the orbit, and the discovery of the
 * sequence from the event-driven simulator. Not installed: steady.h is
 * the public face (vf_steady carries the cycle).
 *
 * Every phase boundary has v = 0, so phase i is fixed by its mode, its
 * start angle theta_i and the deformation x_i there; the unknowns are
 * u = (x_0/L, theta_0, x_1/L, theta_1, ...), two per phase, and so are
 * the conditions. Phase i runs from boundary i to boundary i + 1
 * (boundary n is boundary 0 one period later):
 *   slip (dir s):  x_{i+1} = X_i(theta_{i+1}),  V_i(theta_{i+1}) = 0
 *                  (the closed form of eqs 15 / 19 from rest at
 *                  (theta_i, x_i), kinetic coefficient of direction s)
 *   stick:         x_{i+1} = x_i,  and static friction breaks at
 *                  theta_{i+1} in the direction s' of the next slip:
 *                  A sin th - k x_{i+1} = s' mu_s(s') (W + A cos th)
 * The paper's (22)-(27) are this system for stick, forward, reverse.
 */
#ifndef VIBROFORCE_CYCLE_H
#define VIBROFORCE_CYCLE_H

#include "../solvers/lsq.h"
#include "vibroforce/steady.h"

typedef struct vf_cycle {
    int n;                              /* phases */
    int mode[VF_CYCLE_MAX_PHASES];      /* -1, 0, 1 */
    double theta[VF_CYCLE_MAX_PHASES];  /* start angles, increasing, within one period */
    double x[VF_CYCLE_MAX_PHASES];      /* deformation at each start, m */
} vf_cycle;

/* 1 if the sequence can be a periodic push: 2 <= n <= VF_CYCLE_MAX_PHASES,
 * consecutive phases differ, a stick is followed by a slip, and there is at
 * least one forward and one reverse slip. */
int vf_cycle_sequence_valid(const vf_cycle *c);

/* Rotates the cycle so that phase 0 is its first forward slip (the one
 * after the longest stick; without a stick the one starting earliest in
 * the period), with theta_0 in [0, 2 pi) and the other angles following
 * it. Returns 0 if the sequence is not valid. */
int vf_cycle_canonical(vf_cycle *c);

/* The residuals (2n) and, if J is not NULL, the column-major Jacobian at u
 * for the modes of c. Returns 0 if the closed forms cannot be built. */
int vf_cycle_residuals(const vf_params *p, const vf_cycle *c, const double *u, double *r,
                       double *J);

/* u of a cycle and back */
void vf_cycle_pack(const vf_params *p, const vf_cycle *c, double *u);
void vf_cycle_unpack(const vf_params *p, const double *u, vf_cycle *c);

/* Certifies c (canonical) and fills every output field of *out (the paper's
 * variables, the phases, the shape, the force); the status names the first
 * failed check. Stability is left unknown (vf_cycle_stability). */
vf_status vf_cycle_certify(const vf_params *p, const vf_steady_options *o, const vf_cycle *c,
                           vf_steady *out);

/* Where in a Jacobian each phase's conditions and boundary unknowns are:
 * rows row[i][0..1]; the start boundary's theta and x columns
 * start[i][0..1]; the end boundary's end[i][0..1]. */
typedef struct vf_cycle_layout {
    int n, size;
    int row[VF_CYCLE_MAX_PHASES][2];
    int start[VF_CYCLE_MAX_PHASES][2];
    int end[VF_CYCLE_MAX_PHASES][2];
} vf_cycle_layout;

/* The layout of vf_cycle_residuals for n phases. */
void vf_cycle_layout_general(int n, vf_cycle_layout *l);
/* The layout of (22)-(27) (steady_eqs.h): z = (x1, x2, x3, th1, th2, th3)/L. */
void vf_cycle_layout_paper(vf_cycle_layout *l);

/* The rounding level of each residual of a system with layout l at the
 * cycle c (the same phases in time order from the first forward slip):
 * 4 eps times the size of the terms its closed form is computed from
 * (vf_signal.mag), in the residual's units. */
void vf_cycle_residual_floor(const vf_params *p, const vf_cycle *c, const vf_cycle_layout *l,
                             double *floor_r);

/* The residual norm a root is certified to: o->residual_tol, or twice the
 * norm of the rounding floor above where the terms are so large against
 * the slips (a soft spring pressed in metres, slipping micrometres) that
 * rounding alone exceeds residual_tol, but never more than 1000 times
 * residual_tol (docs/model.md section 5). */
double vf_cycle_residual_tol(const vf_params *p, const vf_cycle *c, const vf_cycle_layout *l,
                             const vf_steady_options *o);

/* From the Jacobian J and residual r of a solved system with layout l:
 * the return map's largest Floquet multiplier (chaining the phases' 2 x 2
 * maps d(theta, x)_end / d(theta, x)_start = -E^-1 S), the stability, and
 * the relative error estimate of the unknown in column x1_col (scaled
 * value u_x1): |(J^-1 r)_x1| plus the rounding level floor_r of the
 * residuals carried through J^-1, over |u_x1|. */
void vf_cycle_stability(const vf_cycle_layout *l, const double *J, const double *r,
                        const double *floor_r, const double *u, int x1_col, vf_steady *out);

/* Solves the conditions of c's sequence from c (updated in place) with
 * Ceres, certifies and fills *out, stability included. */
vf_status vf_cycle_solve(vf_tinyn *solver, const vf_params *p, const vf_steady_options *o,
                         vf_cycle *c, vf_steady *out);

/* What the event-driven simulator settles into from rest at theta0 with
 * the platform pressed x0 into the wall: the mode sequence and boundaries
 * of its last cycle after `cycles` cycles. Returns 1 with *c (canonical),
 * 0 if no attached cycle was seen (*lost set if the tip lost contact in
 * the last cycles), -1 if the simulation could not run. With `watch`
 * (and cycles > VF_WATCH_CYCLES) the state at the start of each of the
 * last VF_WATCH_CYCLES cycles and the run's summary over them are logged
 * there (subharmonic.h). */
struct vf_section_watch;
int vf_cycle_discover(const vf_params *p, double theta0, double x0, long cycles, vf_cycle *c,
                      int *lost, struct vf_section_watch *watch);

/* Every output field of *out NaN / unknown, no phases, for speed omega. */
void vf_steady_clear(vf_steady *out, double omega_rad_s);

/* The shape token of a canonical cycle: "stick-fwd-rev", "fwd-rev", ... */
void vf_cycle_shape(const vf_cycle *c, char *buf, size_t n);

/* The cycle of a steady state (its phases), 0 if it has none. */
int vf_cycle_from_steady(const vf_steady *s, vf_cycle *c);

#endif
