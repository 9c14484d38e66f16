/* cycle.c - periodic pushes against a wall of any mode sequence (cycle.h;
 * docs/model.md section 8): the periodicity conditions of a fixed
 * sequence of sticks and slips built from the closed-form phases of
 * eqs 15 / 19 (phase.c) with exact Jacobians, solved by Ceres, certified
 * by the closed forms, their stability from the Jacobian, and the
 * discovery of the sequence from the event-driven simulator (sim.c).
 */
#include "cycle.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "steady_eqs.h"
#include "subharmonic.h"
#include "vibroforce/phase.h"
#include "vibroforce/sim.h"

int vf_cycle_sequence_valid(const vf_cycle *c)
{
    if (c->n < 2 || c->n > VF_CYCLE_MAX_PHASES)
        return 0;
    int fwd = 0, rev = 0;
    for (int i = 0; i < c->n; ++i) {
        const int m = c->mode[i], next = c->mode[(i + 1) % c->n];
        if (m < -1 || m > 1 || m == next)
            return 0;
        fwd |= m == 1;
        rev |= m == -1;
    }
    return fwd && rev;
}

/* length of phase i in angle */
static double phase_len(const vf_cycle *c, int i)
{
    const double end = (i == c->n - 1) ? c->theta[0] + VF_TWO_PI : c->theta[i + 1];
    return end - c->theta[i];
}

int vf_cycle_canonical(vf_cycle *c)
{
    if (!vf_cycle_sequence_valid(c))
        return 0;
    const int n = c->n;
    int best = -1;
    double best_len = -1.0;
    for (int i = 0; i < n; ++i) {
        const int prev = (i + n - 1) % n;
        if (c->mode[i] == 1 && c->mode[prev] == 0 && phase_len(c, prev) > best_len) {
            best = i;
            best_len = phase_len(c, prev);
        }
    }
    if (best < 0) {
        double first = INFINITY;
        for (int i = 0; i < n; ++i) {
            const double th = c->theta[i] - VF_TWO_PI * floor(c->theta[i] / VF_TWO_PI);
            if (c->mode[i] == 1 && th < first) {
                first = th;
                best = i;
            }
        }
    }
    vf_cycle r = *c;
    for (int k = 0; k < n; ++k) {
        const int j = (best + k) % n;
        r.mode[k] = c->mode[j];
        r.x[k] = c->x[j];
        r.theta[k] = c->theta[j] + (best + k >= n ? VF_TWO_PI : 0.0);
    }
    const double shift = VF_TWO_PI * floor(r.theta[0] / VF_TWO_PI);
    for (int k = 0; k < n; ++k)
        r.theta[k] -= shift;
    *c = r;
    return 1;
}

void vf_cycle_pack(const vf_params *p, const vf_cycle *c, double *u)
{
    const double L = vf_steady_length_scale(p);
    for (int i = 0; i < c->n; ++i) {
        u[2 * i] = c->x[i] / L;
        u[2 * i + 1] = c->theta[i];
    }
}

void vf_cycle_unpack(const vf_params *p, const double *u, vf_cycle *c)
{
    const double L = vf_steady_length_scale(p);
    for (int i = 0; i < c->n; ++i) {
        c->x[i] = u[2 * i] * L;
        c->theta[i] = u[2 * i + 1];
    }
}

int vf_cycle_residuals(const vf_params *p, const vf_cycle *c, const double *u, double *r,
                       double *J)
{
    const int n = c->n, N = 2 * n;
    const double L = vf_steady_length_scale(p), A = vf_drive_amplitude_n(p), W = vf_weight_n(p);
    const double k = p->k_n_per_m, w = p->omega_rad_s;
    if (J)
        memset(J, 0, (size_t)N * (size_t)N * sizeof *J);
#define JJ(i, j) J[(i) + N * (j)]
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        const double wrap = (i == n - 1) ? VF_TWO_PI : 0.0;
        const double tha = u[2 * i + 1], the = u[2 * j + 1] + wrap;
        const int ra = 2 * i, rb = 2 * i + 1;
        if (c->mode[i] != 0) {
            vf_phase_eval e;
            if (vf_phase_evaluate(p, c->mode[i], tha, L * u[2 * i], the, J ? VF_PE_SENS : 0, &e) !=
                VF_OK)
                return 0;
            r[ra] = u[2 * j] - e.x / L;
            r[rb] = e.v / (L * w);
            if (J) {
                JJ(ra, 2 * j) += 1.0;
                JJ(ra, 2 * j + 1) += -e.v / (w * L);
                JJ(ra, 2 * i + 1) += -e.x_tha / L;
                JJ(ra, 2 * i) += -e.x_xa;
                JJ(rb, 2 * j + 1) += e.a / (L * w * w);
                JJ(rb, 2 * i + 1) += e.v_tha / (L * w);
                JJ(rb, 2 * i) += e.v_xa / w;
            }
        } else {
            /* the stick holds x; static friction breaks towards the next slip */
            const int s = c->mode[j];
            const double mus = vf_mu_static(p, s), sn = sin(the), cn = cos(the);
            r[ra] = u[2 * j] - u[2 * i];
            r[rb] = (A * sn - k * L * u[2 * j] - s * mus * (W + A * cn)) / A;
            if (J) {
                JJ(ra, 2 * j) += 1.0;
                JJ(ra, 2 * i) += -1.0;
                JJ(rb, 2 * j + 1) += cn + s * mus * sn;
                JJ(rb, 2 * j) += -k * L / A;
            }
        }
    }
#undef JJ
    for (int i = 0; i < N; ++i)
        if (!isfinite(r[i]))
            return 0;
    return 1;
}

void vf_cycle_shape(const vf_cycle *c, char *buf, size_t n)
{
    static const char *const names[3] = {"rev", "stick", "fwd"};
    size_t len = 0;
    buf[0] = '\0';
    /* the stick before the first forward slip comes first, as in Fig. 10 */
    const int lead = c->mode[c->n - 1] == 0;
    for (int k = 0; k < c->n; ++k) {
        const int i = lead ? (k + c->n - 1) % c->n : k;
        const int w = snprintf(buf + len, n - len, "%s%s", k ? "-" : "", names[c->mode[i] + 1]);
        if (w < 0 || (size_t)w >= n - len)
            break;
        len += (size_t)w;
    }
}

int vf_cycle_from_steady(const vf_steady *s, vf_cycle *c)
{
    if (s->nphases < 2 || s->nphases > VF_CYCLE_MAX_PHASES)
        return 0;
    c->n = s->nphases;
    for (int i = 0; i < c->n; ++i) {
        c->mode[i] = s->phase[i].mode;
        c->theta[i] = s->phase[i].theta_rad;
        c->x[i] = s->phase[i].x_m;
    }
    return vf_cycle_sequence_valid(c) && isfinite(c->x[0]) && isfinite(c->theta[0]);
}

/* ---- certification ----------------------------------------------------- */

void vf_steady_clear(vf_steady *out, double omega)
{
    out->nphases = 0;
    out->cycle_shape[0] = '\0';
    out->x1_m = out->x2_m = out->x3_m = NAN;
    out->theta1_rad = out->theta2_rad = out->theta3_rad = NAN;
    out->force_mean_n = out->force_mean_eq30_n = NAN;
    out->force_min_n = out->force_max_n = out->ripple = NAN;
    out->residual_norm = NAN;
    out->iterations = 0;
    out->omega_rad_s = omega;
    out->return_map_slope = NAN;
    out->stability = VF_STABILITY_UNKNOWN;
    out->x1_rel_error_est = NAN;
    out->period_cycles = 1;
}

/* the phases, the shape and the paper's variables of a canonical cycle */
static void describe(const vf_cycle *c, vf_steady *out)
{
    out->nphases = c->n;
    for (int i = 0; i < c->n; ++i) {
        out->phase[i].mode = c->mode[i];
        out->phase[i].theta_rad = c->theta[i];
        out->phase[i].x_m = c->x[i];
    }
    vf_cycle_shape(c, out->cycle_shape, sizeof out->cycle_shape);
    out->theta1_rad = c->theta[0];
    out->x1_m = c->x[0];
    out->theta2_rad = c->theta[1];
    out->x2_m = c->x[1];
    for (int j = 1; j < c->n; ++j)
        if (c->mode[j] == -1) {
            const int e = j + 1;
            out->theta3_rad = e < c->n ? c->theta[e] : c->theta[0] + VF_TWO_PI;
            out->x3_m = e < c->n ? c->x[e] : c->x[0];
            break;
        }
}

vf_status vf_cycle_certify(const vf_params *p, const vf_steady_options *o, const vf_cycle *c,
                           vf_steady *out)
{
    vf_steady_clear(out, p->omega_rad_s);
    vf_status rc = vf_params_validate(p, VF_PARAM_ALL, NULL);
    if (rc != VF_OK)
        return out->status = rc;
    if (!vf_cycle_sequence_valid(c))
        return out->status = VF_ERR_PHASE_ORDER;
    describe(c, out);
    const int n = c->n;
    double u[2 * VF_CYCLE_MAX_PHASES], r[2 * VF_CYCLE_MAX_PHASES];
    vf_cycle_pack(p, c, u);
    if (!vf_cycle_residuals(p, c, u, r, NULL))
        return out->status = VF_ERR_NOT_CONVERGED;
    double n2 = 0.0;
    for (int i = 0; i < 2 * n; ++i)
        n2 += r[i] * r[i];
    out->residual_norm = sqrt(n2);

    const double A = vf_drive_amplitude_n(p), W = vf_weight_n(p);
    const double k = p->k_n_per_m, w = p->omega_rad_s;
    const double mus_f = p->mu_static_forward, mus_b = p->mu_static_backward;
    /* the closed form of every slip, and the force over the whole cycle */
    vf_signal xs[VF_CYCLE_MAX_PHASES], Fs[VF_CYCLE_MAX_PHASES];
    double len[VF_CYCLE_MAX_PHASES];
    int ordered = 1;
    double integral = 0.0, fmn = INFINITY, fmx = -INFINITY;
    /* a range that cannot be decided (signal.h) leaves the force range NaN
     * and, if every check below passes, is the status */
    vf_signal_result range_rc = VF_SIGNAL_OK;
    double frho = 0.0; /* the rounding level of the force values */
    double Iphase[VF_CYCLE_MAX_PHASES];
    for (int i = 0; i < n; ++i) {
        len[i] = phase_len(c, i);
        ordered &= len[i] > o->min_phase_rad;
        if (c->mode[i] == 0) {
            Iphase[i] = k * c->x[i] * len[i];
            fmn = fmin(fmn, k * c->x[i]);
            fmx = fmax(fmx, k * c->x[i]);
        } else {
            if ((rc = vf_phase_slip(p, c->mode[i], c->theta[i], c->x[i], 0.0, &xs[i])) != VF_OK)
                return out->status = rc; /* resonance, or a phase that overflows */
            vf_phase_force_signal(p, &xs[i], &Fs[i]);
            const double tau = len[i] / w;
            Iphase[i] = tau > 0.0 ? w * vf_signal_integral(&Fs[i], 0.0, tau) : 0.0;
            if (tau > 0.0) {
                double a, b;
                const vf_signal_result rr = vf_signal_range(&Fs[i], 0.0, tau, &a, &b, NULL, NULL);
                if (rr != VF_SIGNAL_OK && range_rc == VF_SIGNAL_OK)
                    range_rc = rr;
                frho = fmax(frho, vf_signal_rounding_level(&Fs[i], 0.0, tau));
                fmn = fmin(fmn, a);
                fmx = fmax(fmx, b);
            }
        }
        integral += Iphase[i];
    }
    out->force_mean_n = integral / VF_TWO_PI;
    if (range_rc == VF_SIGNAL_OK) {
        out->force_min_n = fmn;
        out->force_max_n = fmx;
        out->ripple = (fmx - fmn) / out->force_mean_n;
    }
    if (n == 3 && c->mode[0] == 1 && c->mode[1] == -1 && c->mode[2] == 0)
        out->force_mean_eq30_n = 0.5 * (Iphase[0] / len[0] + Iphase[1] / len[1]);

    vf_cycle_layout lay;
    vf_cycle_layout_general(n, &lay);
    if (!(out->residual_norm <= vf_cycle_residual_tol(p, c, &lay, o)))
        return out->status = VF_ERR_NOT_CONVERGED;
    if (!ordered)
        return out->status = VF_ERR_PHASE_ORDER;
    for (int i = 0; i < n; ++i)
        if (!(c->x[i] > 0.0))
            return out->status = VF_ERR_DETACHES;
    double root;
    vf_signal_result cr;
    /* a search that cannot decide (signal.h) is its own status, not a verdict */
#define VF_CHECK(call, fail)                                                  \
    if ((cr = (call)) < 0)                                                    \
        return out->status = vf_signal_status(cr);                            \
    if (cr == VF_SIGNAL_CROSSING)                                             \
        return out->status = (fail)
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n, next = c->mode[j];
        const double the = c->theta[i] + len[i];
        if (c->mode[i] == 0) {
            const double xs0 = c->x[i];
            /* static friction broken on its rising side where the stick ends */
            const double side = next > 0 ? cos(the) + mus_f * sin(the)
                                         : -(cos(the) - mus_b * sin(the));
            if (!(side > 0.0))
                return out->status = VF_ERR_FALLING_SIDE;
            /* mu_sf N - (A sin - k x) >= 0 and mu_sb N + (A sin - k x) >= 0
             * over the stick, as functions of the angle since it began */
            vf_signal gf, gr;
            vf_signal_zero(&gf, 0.0, 0.0, 1.0);
            vf_signal_add_angle_sinusoid(&gf, mus_f * A, -A, c->theta[i], mus_f * W + k * xs0);
            vf_signal_zero(&gr, 0.0, 0.0, 1.0);
            vf_signal_add_angle_sinusoid(&gr, mus_b * A, A, c->theta[i], mus_b * W - k * xs0);
            const double lf = next > 0 ? len[i] * (1.0 - 1e-8) : len[i];
            const double lr = next < 0 ? len[i] * (1.0 - 1e-8) : len[i];
            VF_CHECK(vf_signal_first_crossing(&gf, 1.0, lf, &root), VF_ERR_STICK_VIOLATED);
            VF_CHECK(vf_signal_first_crossing(&gr, 1.0, lr, &root), VF_ERR_STICK_VIOLATED);
            continue;
        }
        const int dir = c->mode[i];
        const double tau = len[i] / w;
        vf_signal v;
        vf_signal_deriv(&xs[i], &v);
        /* the velocity keeps its sign strictly inside the slip */
        VF_CHECK(vf_signal_first_crossing(&v, dir, tau * (1.0 - 1e-9), &root),
                 VF_ERR_VELOCITY_SIGN);
        /* a reversal without a stick: the net force must break static
         * friction the other way at once */
        const double xe = c->x[j];
        if (next == -dir) {
            const double net = A * sin(the) - k * xe;
            const double N = W + A * cos(the);
            const int slips = dir > 0 ? net + mus_b * N < -1e-12 * A : net - mus_f * N > 1e-12 * A;
            if (!slips)
                return out->status = VF_ERR_NO_REVERSE_SLIP;
        }
        /* contact: in a forward slip x grows from x_i > 0 and v > 0, so
         * k x + b v > 0; in a reverse slip the force must be checked */
        if (dir < 0) {
            VF_CHECK(vf_signal_first_crossing(&Fs[i], 1.0, tau, &root), VF_ERR_DETACHES);
        }
    }
#undef VF_CHECK
    /* the invariants of an ok, on the numbers reported: every output
     * finite, 0 < F_min <= F_mean <= F_max, and F_min above the rounding
     * level of the force (a smaller minimum that the contact check let
     * through touches zero within rounding: the edge of detaching) */
    if (range_rc != VF_SIGNAL_OK)
        return out->status = vf_signal_status(range_rc);
    if (!(isfinite(out->force_mean_n) && isfinite(fmn) && isfinite(fmx) && isfinite(out->ripple) &&
          isfinite(out->x1_m) && isfinite(out->theta3_rad)))
        return out->status = VF_ERR_PRECISION;
    if (!(fmn > frho))
        return out->status = VF_ERR_DETACHES;
    if (!(fmn <= out->force_mean_n && out->force_mean_n <= fmx))
        return out->status = VF_ERR_PRECISION;
    return out->status = VF_OK;
}

/* ---- stability and error -------------------------------------------------- */

void vf_cycle_layout_general(int n, vf_cycle_layout *l)
{
    l->n = n;
    l->size = 2 * n;
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        l->row[i][0] = 2 * i;
        l->row[i][1] = 2 * i + 1;
        l->start[i][0] = 2 * i + 1;
        l->start[i][1] = 2 * i;
        l->end[i][0] = 2 * j + 1;
        l->end[i][1] = 2 * j;
    }
}

void vf_cycle_layout_paper(vf_cycle_layout *l)
{
    /* z = (x1, x2, x3, th1, th2, th3); rows (22), (23), (24)-(25), (26)-(27)
     * in time order from the forward slip: forward, reverse, stick */
    static const int rows[3][2] = {{2, 3}, {4, 5}, {0, 1}};
    static const int starts[3][2] = {{3, 0}, {4, 1}, {5, 2}};
    static const int ends[3][2] = {{4, 1}, {5, 2}, {3, 0}};
    l->n = 3;
    l->size = 6;
    memcpy(l->row, rows, sizeof rows);
    memcpy(l->start, starts, sizeof starts);
    memcpy(l->end, ends, sizeof ends);
}

void vf_cycle_residual_floor(const vf_params *p, const vf_cycle *c, const vf_cycle_layout *l,
                             double *floor_r)
{
    /* the terms of a slip's closed form (signal.h): its start x_a, the
     * constant -s mu_k W / k, the sinusoid of amplitude
     * A sqrt(1 + mu_k^2) / |k - M w^2 + i b w|, and the mode that takes up
     * the difference (at most their sum); its velocity's terms are larger
     * by the rates of the mode and of the drive */
    const double L = vf_steady_length_scale(p), w = p->omega_rad_s;
    const double A = vf_drive_amplitude_n(p), W = vf_weight_n(p);
    const double k = p->k_n_per_m, b = p->b_n_s_per_m, M = p->M_kg;
    const double K = k - M * w * w, den = sqrt(K * K + b * w * b * w);
    const double alpha = b / (2.0 * M), q = alpha * alpha - k / M;
    const double rate = alpha + sqrt(fabs(q)) + sqrt(k / M) + w;
    for (int i = 0; i < l->n && i < c->n; ++i) {
        double mag = fabs(c->x[i]);
        if (c->mode[i] != 0) {
            const double mu = vf_mu_kinetic(p, c->mode[i]);
            mag = 2.0 * (fabs(c->x[i]) + mu * W / k + A * sqrt(1.0 + mu * mu) / den);
        }
        floor_r[l->row[i][0]] = 4.0 * DBL_EPSILON * (mag / L + 1.0);
        floor_r[l->row[i][1]] = 4.0 * DBL_EPSILON * (mag * rate / (L * w) + 1.0);
    }
}

double vf_cycle_residual_tol(const vf_params *p, const vf_cycle *c, const vf_cycle_layout *l,
                             const vf_steady_options *o)
{
    double fl[VF_TINYN_MAX] = {0}, n2 = 0.0;
    vf_cycle_residual_floor(p, c, l, fl);
    for (int i = 0; i < l->size && i < VF_TINYN_MAX; ++i)
        n2 += fl[i] * fl[i];
    const double t = 2.0 * sqrt(n2), cap = 1e3 * o->residual_tol;
    return !(t > o->residual_tol) ? o->residual_tol : (t < cap ? t : cap);
}

/* 2 x 2 helpers, row-major; C may alias A or B */
static void mul2(double A[2][2], double B[2][2], double C[2][2])
{
    double T[2][2];
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
            T[a][b] = A[a][0] * B[0][b] + A[a][1] * B[1][b];
    memcpy(C, T, sizeof T);
}

static int inv2(double A[2][2], double B[2][2])
{
    const double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    if (!(fabs(det) > 0.0) || !isfinite(det))
        return 0;
    B[0][0] = A[1][1] / det;
    B[0][1] = -A[0][1] / det;
    B[1][0] = -A[1][0] / det;
    B[1][1] = A[0][0] / det;
    return 1;
}

void vf_cycle_stability(const vf_cycle_layout *l, const double *J, const double *r,
                        const double *floor_r, const double *u, int x1_col, vf_steady *out)
{
    /* Each phase's two conditions depend only on the boundary where it
     * starts and the one where it ends, so J is block-cyclic: linearised,
     * S_i d_start + E_i d_end + r_i = 0. Its phase maps Phi_i = -E_i^-1 S_i
     * chained round the cycle are the return map's Jacobian M (the
     * monodromy at the start of phase 0, in (theta, x)), and the Newton
     * step -J^-1 r is the same elimination: d_0 = -(I - M)^-1 c with
     * c = sum_i Phi_{n-1} .. Phi_{i+1} E_i^-1 r_i. */
    const int N = l->size, n = l->n;
#define JJ(i, j) J[(i) + N * (j)]
    double Ei[VF_CYCLE_MAX_PHASES][2][2], Phi[VF_CYCLE_MAX_PHASES][2][2];
    double M[2][2] = {{1.0, 0.0}, {0.0, 1.0}}, c[2] = {0.0, 0.0};
    for (int i = 0; i < n; ++i) {
        double E[2][2], S[2][2];
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b) {
                E[a][b] = JJ(l->row[i][a], l->end[i][b]);
                S[a][b] = JJ(l->row[i][a], l->start[i][b]);
            }
        if (!inv2(E, Ei[i]))
            return;
        mul2(Ei[i], S, Phi[i]);
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
                Phi[i][a][b] = -Phi[i][a][b];
        mul2(Phi[i], M, M);
        const double ri[2] = {r[l->row[i][0]], r[l->row[i][1]]};
        const double c0 = Phi[i][0][0] * c[0] + Phi[i][0][1] * c[1] + Ei[i][0][0] * ri[0] +
                          Ei[i][0][1] * ri[1];
        const double c1 = Phi[i][1][0] * c[0] + Phi[i][1][1] * c[1] + Ei[i][1][0] * ri[0] +
                          Ei[i][1][1] * ri[1];
        c[0] = c0;
        c[1] = c1;
    }
#undef JJ
    const double tr = M[0][0] + M[1][1], det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    const double disc = tr * tr - 4.0 * det;
    double lam;
    if (disc >= 0.0) {
        const double sq = sqrt(disc);
        const double l1 = 0.5 * (tr + sq), l2 = 0.5 * (tr - sq);
        lam = fabs(l1) >= fabs(l2) ? l1 : l2;
    } else {
        lam = sqrt(fabs(det)); /* a complex pair: its modulus */
    }
    if (!isfinite(lam))
        return;
    out->return_map_slope = lam;
    out->stability = fabs(lam) < 1.0 ? VF_STABLE : VF_UNSTABLE;
    /* the Newton correction left at the solution, and the rounding level
     * of the residuals carried through the same elimination */
    double IM[2][2] = {{1.0 - M[0][0], -M[0][1]}, {-M[1][0], 1.0 - M[1][1]}};
    double IMi[2][2];
    if (!inv2(IM, IMi))
        return;
    const double dx = IMi[1][0] * c[0] + IMi[1][1] * c[1]; /* (theta, x): x is row 1 */
    double e = fabs(dx);
    double w[2] = {IMi[1][0], IMi[1][1]}; /* e_x^T (I - M)^-1 Phi_{n-1} .. Phi_{i+1} */
    for (int i = n - 1; i >= 0; --i) {
        for (int a = 0; a < 2; ++a) {
            const double coef = w[0] * Ei[i][0][a] + w[1] * Ei[i][1][a];
            e += fabs(coef) * floor_r[l->row[i][a]];
        }
        const double w0 = w[0] * Phi[i][0][0] + w[1] * Phi[i][1][0];
        const double w1 = w[0] * Phi[i][0][1] + w[1] * Phi[i][1][1];
        w[0] = w0;
        w[1] = w1;
    }
    out->x1_rel_error_est = e / fabs(u[x1_col]);
}

/* ---- solve ------------------------------------------------------------------ */

typedef struct {
    const vf_params *p;
    const vf_cycle *c;
} solve_ctx;

static int cycle_cb(void *user, const double *u, double *r, double *J)
{
    const solve_ctx *s = user;
    return vf_cycle_residuals(s->p, s->c, u, r, J);
}

vf_status vf_cycle_solve(vf_tinyn *solver, const vf_params *p, const vf_steady_options *o,
                         vf_cycle *c, vf_steady *out)
{
    vf_steady_clear(out, p->omega_rad_s);
    if (!vf_cycle_canonical(c))
        return out->status = VF_ERR_PHASE_ORDER;
    const int N = 2 * c->n;
    double u[VF_TINYN_MAX];
    vf_cycle_pack(p, c, u);
    vf_lsq_options lo;
    lo.max_iterations = o->max_iterations;
    lo.cost_threshold = 0.5 * 1e-24;
    lo.parameter_tolerance = 1e-15;
    lo.gradient_tolerance = 0.0;
    lo.initial_trust_region_radius = 1e12; /* start as Gauss-Newton, as steady.c */
    solve_ctx ctx = {p, c};
    vf_lsq_summary sum;
    vf_tinyn_solve(solver, N, cycle_cb, &ctx, u, &lo, &sum);
    vf_cycle_unpack(p, u, c);
    if (!vf_cycle_canonical(c))
        return out->status = VF_ERR_PHASE_ORDER;
    vf_cycle_certify(p, o, c, out);
    out->iterations = sum.iterations;
    if (out->status == VF_OK) {
        double J[VF_TINYN_MAX * VF_TINYN_MAX], r[VF_TINYN_MAX];
        vf_cycle_pack(p, c, u);
        if (vf_cycle_residuals(p, c, u, r, J)) {
            vf_cycle_layout l;
            vf_cycle_layout_general(c->n, &l);
            double fl[VF_TINYN_MAX];
            vf_cycle_residual_floor(p, c, &l, fl);
            vf_cycle_stability(&l, J, r, fl, u, 0, out);
        }
    }
    return out->status;
}

/* ---- discovery by simulation ------------------------------------------------ */

#define DISCOVER_EVENTS (4 * VF_CYCLE_MAX_PHASES)

typedef struct {
    long from_cycle;   /* record events of this cycle and later */
    int n, overflow, contact_events;
    long contact_cycle;
    double theta[DISCOVER_EVENTS], x[DISCOVER_EVENTS];
    int mode[DISCOVER_EVENTS];
    long cycle[DISCOVER_EVENTS];
    vf_section_watch *watch; /* NULL, or the sections of the last cycles */
    long watch_from;
} discover_log;

static int discover_cb(void *user, const vf_sim_row *r)
{
    discover_log *d = user;
    vf_section_watch *w = d->watch;
    if (w && r->cycle >= d->watch_from) {
        if (r->event == VF_EV_CONTACT_LOSS || r->event == VF_EV_CONTACT_MADE)
            w->contact_events++;
        if (r->event == VF_EV_SAMPLE && w->n < VF_WATCH_CYCLES) {
            w->d_m[w->n] = r->deformation_m;
            w->v_m_s[w->n] = r->v_platform_m_s;
            w->mode[w->n] = r->platform_mode;
            w->n++;
        }
    }
    if (r->cycle < d->from_cycle)
        return 0;
    if (r->event == VF_EV_CONTACT_LOSS || r->event == VF_EV_CONTACT_MADE) {
        d->contact_events++;
        return 0;
    }
    if (r->event != VF_EV_PLATFORM_STOP && r->event != VF_EV_PLATFORM_BREAK)
        return 0;
    if (d->n >= DISCOVER_EVENTS) {
        d->overflow = 1;
        return 1; /* too many switches for a cycle of VF_CYCLE_MAX_PHASES */
    }
    d->theta[d->n] = r->theta_rad;
    d->x[d->n] = r->deformation_m;
    d->mode[d->n] = r->platform_mode;
    d->cycle[d->n] = r->cycle;
    d->n++;
    return 0;
}

int vf_cycle_discover(const vf_params *p, double theta0, double x0, long cycles, vf_cycle *c,
                      int *lost, vf_section_watch *watch)
{
    *lost = 0;
    if (!(x0 > 0.0) || !isfinite(x0) || !isfinite(theta0) || cycles < 2)
        return -1;
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.target = VF_TARGET_WALL;
    o.cycles = cycles;
    o.tail_cycles = 1;
    o.samples_per_cycle = 0;
    o.start_theta_rad = theta0 - VF_TWO_PI * floor(theta0 / VF_TWO_PI);
    o.start_deformation_m = x0;
    o.max_events_per_cycle = 4 * VF_CYCLE_MAX_PHASES;
    discover_log d;
    memset(&d, 0, sizeof d);
    d.from_cycle = cycles - 2;
    if (watch && cycles > VF_WATCH_CYCLES) {
        watch->n = 0;
        watch->contact_events = 0;
        watch->have_sum = 0;
        d.watch = watch;
        d.watch_from = cycles - VF_WATCH_CYCLES;
        o.samples_per_cycle = 1; /* a row at the start of each cycle */
        o.tail_cycles = VF_WATCH_CYCLES;
        watch->run = o;
    }
    const vf_status rc = vf_simulate(p, &o, discover_cb, &d, watch ? &watch->sum : NULL);
    if (watch && d.watch && rc == VF_OK)
        watch->have_sum = 1;
    if (d.overflow)
        return 0;
    if (rc != VF_OK)
        return -1;
    if (d.contact_events > 0) {
        *lost = 1;
        return 0;
    }
    /* the switches of the last cycle */
    vf_cycle cy;
    cy.n = 0;
    for (int i = 0; i < d.n; ++i) {
        if (d.cycle[i] != cycles - 1)
            continue;
        if (cy.n >= VF_CYCLE_MAX_PHASES)
            return 0;
        cy.mode[cy.n] = d.mode[i];
        cy.theta[cy.n] = d.theta[i];
        cy.x[cy.n] = d.x[i];
        cy.n++;
    }
    if (!vf_cycle_canonical(&cy))
        return 0;
    *c = cy;
    return 1;
}
