/* phase_paper.c - the paper's printed slip-phase formulas, eqs 16, 17
 * (forward), 20, 21 (reverse) with Appendix A's c1..c4 (eqs A1-A4), kept
 * only to show that they agree with the general closed form of phase.c in
 * the underdamped case the paper covers.
 *
 * Corrections to the OCR'd print, each checked by rederiving the
 * particular solution of eqs 15 and 19:
 *  - (16) and (20): the homogeneous terms are e^{-b th/2M w} (c cos(gamma th)
 *    + c' sin(gamma th)), gamma as in (18); the print drops the "th" of
 *    the trig arguments and splits the two sinusoid coefficients across
 *    lines. th is the angle since the phase began.
 *  - (16) is the absolute deformation (x(0) = x_a), consistent with A1; the
 *    "- k x_theta1 / M" of (15) belongs to a version measured from x_a.
 *  - (20): the sin(th) coefficient is (-k mu + w (b + M mu w)) sin(th_a)
 *    (as in (21)), not the printed (-k mu + w (b mu - M w)).
 *  - (17) and (21): the derivative of (16) and (20) term by term;
 *    the print's cos/sin groupings are scrambled the same way.
 *  - A3, A4: x_0 + x_1 is the deformation where the reverse phase starts,
 *    theta''_f + theta''_s its starting angle.
 * Here A = 2 m r w^2, W' = (2m + M) g and Den = (b w)^2 + (k - M w^2)^2.
 */
#include <math.h>

#include "vibroforce/phase.h"

vf_status vf_paper_slip(const vf_params *p, int dir, double theta_a,
                        double x_a, double theta, double *x_out, double *v_out)
{
    const double M = p->M_kg, m = p->m_kg, r = p->r_m, mu = vf_mu_kinetic(p, dir);
    const double g = p->g_m_s2, k = p->k_n_per_m, b = p->b_n_s_per_m;
    const double w = p->omega_rad_s;
    const double root = 4.0 * k * M - b * b;
    if (!(root > 0.0) || (dir != 1 && dir != -1))
        return VF_ERR_INVALID_INPUT;
    const double sq = sqrt(root);
    const double Den = (b * w) * (b * w) + (k - M * w * w) * (k - M * w * w);
    const double Wp = g * (2.0 * m + M);
    const double two_mrw2 = 2.0 * m * r * w * w;
    const double ca = cos(theta_a), sa = sin(theta_a);
    double X0, cP, cQ, c1, c2;
    if (dir > 0) {
        /* (16): particular constant, cos(th) and sin(th) coefficients */
        X0 = -Wp * mu / k;
        cP = -two_mrw2 *
             ((k * mu + w * (b - M * mu * w)) * ca + (-k + w * (b * mu + M * w)) * sa) /
             Den;
        cQ = two_mrw2 *
             ((k - w * (b * mu + M * w)) * ca + (k * mu + w * (b - M * mu * w)) * sa) /
             Den;
        /* (A1), (A2) with x0 = x_a and theta''_s = theta_a */
        c1 = ((k * x_a + g * (2.0 * m + M) * mu) * Den +
              2.0 * k * m * r * w * w *
                  ((k * mu + w * (b - M * mu * w)) * ca +
                   (-k + w * (b * mu + M * w)) * sa)) /
             (k * Den);
        c2 = (b * (k * x_a + g * (2.0 * m + M) * mu) * Den +
              2.0 * k * m * r * w * w *
                  ((b * b * w + 2.0 * M * w * (-k + M * w * w) + b * mu * (k + M * w * w)) * ca +
                   (b * b * mu * w + 2.0 * M * mu * w * (-k + M * w * w) - b * (k + M * w * w)) * sa)) /
             (k * sq * Den);
    } else {
        /* (20), with the sin(th) coefficient corrected (see above) */
        X0 = mu * Wp / k;
        cP = two_mrw2 *
             ((k * mu - w * (b + M * mu * w)) * ca + (k + w * (b * mu - M * w)) * sa) /
             Den;
        cQ = two_mrw2 *
             ((k + w * (b * mu - M * w)) * ca + (-k * mu + w * (b + M * mu * w)) * sa) /
             Den;
        /* (A3), (A4) with x0 + x1 = x_a and theta''_f + theta''_s = theta_a */
        c1 = ((k * x_a - g * (2.0 * m + M) * mu) * Den +
              2.0 * k * m * r * w * w *
                  ((-k * mu + w * (b + M * mu * w)) * ca - (k + w * (b * mu - M * w)) * sa)) /
             (k * Den);
        c2 = (b * (k * x_a - g * (2.0 * m + M) * mu) * Den +
              2.0 * k * m * r * w * w *
                  ((b * b * w + 2.0 * M * w * (-k + M * w * w) - b * mu * (k + M * w * w)) * ca -
                   (b * b * mu * w + 2.0 * M * mu * w * (-k + M * w * w) + b * (k + M * w * w)) * sa)) /
             (k * sq * Den);
    }
    /* th: angle since the phase began; gamma of (18) */
    const double th = theta - theta_a;
    const double gamma = sq / (2.0 * M * w);
    const double e = exp(-b * th / (2.0 * M * w));
    const double cg = cos(gamma * th), sg = sin(gamma * th);
    const double ct = cos(th), st = sin(th);
    *x_out = X0 + e * (c1 * cg + c2 * sg) + cP * ct + cQ * st;
    /* (17), (21): d/dt = w d/dth */
    *v_out = -b * e * (c1 * cg + c2 * sg) / (2.0 * M) +
             e * (c2 * sq * cg / (2.0 * M) - c1 * sq * sg / (2.0 * M)) +
             w * (cQ * ct - cP * st);
    return VF_OK;
}
