/* planar_limit.h - the friction limit of the three contact points together
 * (docs/model.md section 13.4); not installed.
 *
 * With unit coefficient the friction wrenches the three points can give
 * form K(N) = sum_i N_i G_i B (B the unit disk of each point), a convex set
 * with support function h(eta) = sum_i N_i |G_i' eta|: the power of
 * friction at twist eta. Its gauge gamma(q) = max_eta q'eta / h(eta) is
 * the smallest coefficient that can hold the wrench q; the maximiser eta
 * is the twist in which the body would break away. h is not smooth at the
 * three pivot twists k_i = (yh_i, -xh_i, 1) (rotation about contact i),
 * where K has a flat face.
 */
#ifndef VIBROFORCE_PLANAR_LIMIT_H
#define VIBROFORCE_PLANAR_LIMIT_H

#include "planar_model.h"

typedef struct pl_gauge {
    double gamma;     /* gauge of q in K(N); 0 for q = 0 */
    double eta[3];    /* maximiser, scaled so that q'eta = 1 (0 for q = 0) */
    double h;         /* h(eta) = 1 / gamma */
    int pivot;        /* -1, or i: eta is the pivot twist about contact i */
    int iterations;
} pl_gauge;

/* gamma(q) by Newton's method on min { h(eta) : q'eta = 1 } (a sum of
 * Euclidean norms in two variables), the three pivot twists checked by
 * their subgradient condition first. warm_eta (may be NULL) starts the
 * search. VF_OK, or VF_ERR_NOT_CONVERGED (no convergence in 100 steps)
 * or VF_ERR_INVALID_INPUT (a normal reaction <= 0, a non-finite q). */
vf_status pl_gauge_compute(const pl_model *m, const double N[3], const double q[3],
                           const double *warm_eta, pl_gauge *out);

/* The acceleration a by maximum dissipation of a body whose contact points
 * with R_i > 0 are at rest and may start to slide with coefficient R_i
 * (the others' friction, and every offset, already in b): the minimiser of
 * 1/2 a'Ma - b'a + sum_i R_i N_i |G_i' a| (strictly convex). a = 0 when
 * every R_i > 0 and b lies in sum R_i N_i G_i B (the body stays at rest).
 * *pivot is -1, or i when the minimiser is a rotation about contact i (the
 * contact stays at rest). VF_OK or VF_ERR_NOT_CONVERGED / INVALID_INPUT. */
vf_status pl_breakaway(const pl_model *m, const double N[3], const double b[3],
                       const double R[3], double a[3], int *pivot);

/* h(eta) = sum N_i |G_i' eta| */
double pl_support(const pl_model *m, const double N[3], const double eta[3]);

#endif
