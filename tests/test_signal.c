/* test_signal.c - the closed forms of signal.c / phase.c (docs/model.md section
 * 4) against CVODE integration of the same ODE at rtol 1e-13, in every
 * damping regime and within 1e-6 of critical damping; the paper's printed
 * formulas (16)-(21) against the general closed form; the first-crossing
 * locator against roots known in closed form and dense sampling; its
 * limits (work budget, lost digits judged by the ODE identity, overflow
 * checked in long double) and its agreement with the range. */
#include <stdlib.h>

#include "reference/hybrid_ref.h"
#include "testutil.h"
#include "vibroforce/phase.h"
#include "vibroforce/signal.h"

#define PI 3.14159265358979323846

static vf_params table1(double k, double b, double w)
{
    vf_params p;
    vf_params_default(&p);
    p.k_n_per_m = k;
    p.b_n_s_per_m = b;
    p.omega_rad_s = w;
    return p;
}

/* A slip phase of vf_phase_slip against CVODE on the ODE written directly
 * from docs/model.md section 4 (forcing in absolute angle), over at least two
 * periods of the slower of drive and manipulator. Max error of x, v, a
 * relative to the largest |x|, |v|, |a| seen. */
static void check_phase(const vf_params *p, int dir, double theta_a, double xa,
                        double va, double tol)
{
    vf_signal x;
    assert_int_equal(vf_phase_slip(p, dir, theta_a, xa, va, &x), VF_OK);
    const double M = p->M_kg, k = p->k_n_per_m, b = p->b_n_s_per_m, w = p->omega_rad_s;
    const double A = 2.0 * p->m_kg * p->r_m * w * w, W = (M + 2.0 * p->m_kg) * p->g_m_s2;
    const double wn = sqrt(k / M);
    const double T = 2.0 * fmax(2.0 * PI / w, wn > 0 ? 2.0 * PI / wn : 0.0);
    enum { N = 401 };
    double t[N], num[3 * N], integ[N];
    for (int i = 0; i < N; ++i)
        t[i] = T * i / (N - 1);
    const double muk = vf_mu_kinetic(p, dir);
    assert_int_equal(ref_oscillator(M, b, k, -dir * muk * W, -dir * muk * A, A, w,
                                    theta_a, xa, va, t, N, 1e-13, num, integ),
                     0);
    double emax[3] = {0}, smax[3] = {0}, eint = 0, sint = 0;
    for (int i = 0; i < N; ++i) {
        double y[3];
        vf_signal_eval(&x, t[i], 2, y);
        for (int j = 0; j < 3; ++j) {
            emax[j] = fmax(emax[j], fabs(y[j] - num[3 * i + j]));
            smax[j] = fmax(smax[j], fabs(num[3 * i + j]));
        }
        eint = fmax(eint, fabs(vf_signal_integral(&x, 0.0, t[i]) - integ[i]));
        sint = fmax(sint, fabs(integ[i]));
    }
    for (int j = 0; j < 3; ++j)
        assert_close(emax[j], 0.0, tol, smax[j]);
    assert_close(eint, 0.0, tol, sint);
}

static void test_underdamped_needle(void **st)
{
    (void)st;
    /* docs/model.md section 10's point: k = 300, b = 0.02, omega = 1120 */
    const vf_params p = table1(300.0, 0.02, 1120.0);
    assert_int_equal(vf_damping_of(&p), VF_UNDERDAMPED);
    check_phase(&p, 1, 1.13053, 1.807468e-4, 0.0, 1e-9);
    check_phase(&p, -1, 3.93018, 1.856802e-4, 0.0, 1e-9);
}

static void test_underdamped_pin(void **st)
{
    (void)st;
    const vf_params p = table1(2.5e6, 200.0, 900.0); /* Table II */
    check_phase(&p, 1, 2.1, 3e-7, 2e-4, 1e-9);
    check_phase(&p, -1, 4.0, 1e-6, -1e-3, 1e-9);
}

static void test_overdamped(void **st)
{
    (void)st;
    const vf_params p = table1(150.0, 200.0, 1100.0);
    assert_int_equal(vf_damping_of(&p), VF_OVERDAMPED);
    check_phase(&p, 1, 1.3, 2e-4, 0.0, 1e-9);
    check_phase(&p, -1, 3.7, 2.1e-4, -5e-4, 1e-9);
}

static void test_near_critical(void **st)
{
    (void)st;
    const double k = 1000.0, M = 0.12, bc = 2.0 * sqrt(k * M);
    const double rel[] = {-1e-6, -1e-9, 0.0, 1e-9, 1e-6};
    for (int i = 0; i < 5; ++i) {
        const vf_params p = table1(k, bc * (1.0 + rel[i]), 1050.0);
        check_phase(&p, 1, 1.25, 5e-5, 0.0, 1e-9);
        check_phase(&p, -1, 3.8, 5.5e-5, 1e-4, 1e-9);
    }
}

/* No jump across b^2 = 4 k M: the solution is Lipschitz in b there. */
static void test_continuous_across_critical(void **st)
{
    (void)st;
    const double k = 1000.0, M = 0.12, bc = 2.0 * sqrt(k * M);
    vf_signal xl, xc, xh;
    vf_params pc = table1(k, bc, 1050.0);
    assert_int_equal(vf_phase_slip(&pc, 1, 1.25, 5e-5, 0.0, &xc), VF_OK);
    /* d = 1e-10: a regime switch would show a jump far above d */
    vf_params pl = table1(k, bc * (1.0 - 1e-10), 1050.0), ph = table1(k, bc * (1.0 + 1e-10), 1050.0);
    assert_int_equal(vf_phase_slip(&pl, 1, 1.25, 5e-5, 0.0, &xl), VF_OK);
    assert_int_equal(vf_phase_slip(&ph, 1, 1.25, 5e-5, 0.0, &xh), VF_OK);
    for (int i = 0; i <= 200; ++i) {
        const double tau = 0.05 * i / 200.0, yc = vf_signal_value(&xc, tau);
        assert_close(vf_signal_value(&xl, tau), yc, 1e-9, 5e-5);
        assert_close(vf_signal_value(&xh, tau), yc, 1e-9, 5e-5);
    }
    /* d = 1e-5: the centred differences of the two sides agree, as they do
     * for a function that is smooth in b through b_c */
    pl = table1(k, bc * (1.0 - 1e-5), 1050.0);
    ph = table1(k, bc * (1.0 + 1e-5), 1050.0);
    assert_int_equal(vf_phase_slip(&pl, 1, 1.25, 5e-5, 0.0, &xl), VF_OK);
    assert_int_equal(vf_phase_slip(&ph, 1, 1.25, 5e-5, 0.0, &xh), VF_OK);
    for (int i = 1; i <= 200; ++i) {
        const double tau = 0.05 * i / 200.0;
        const double yl = vf_signal_value(&xl, tau), yc = vf_signal_value(&xc, tau),
                     yh = vf_signal_value(&xh, tau);
        assert_close(yh - yc, yc - yl, 1e-3, fabs(yh - yl));
    }
}

static void test_free_motion(void **st)
{
    (void)st;
    /* no contact: M x'' = A sin th - dir mu (W + A cos th) */
    vf_params p = table1(150.0, 0.01, 1050.0);
    const double M = p.M_kg, w = p.omega_rad_s;
    const double A = 2.0 * p.m_kg * p.r_m * w * w, W = (M + 2.0 * p.m_kg) * p.g_m_s2;
    vf_signal x;
    const double c0 = cos(1.3), s0 = sin(1.3);
    assert_int_equal(vf_oscillator(M, 0.0, 0.0, -p.mu_static_forward * W, A * (s0 - p.mu_static_forward * c0),
                                   A * (c0 + p.mu_static_forward * s0), w, -1e-3, 0.0, &x),
                     VF_OK);
    enum { N = 101 };
    double t[N], num[3 * N];
    for (int i = 0; i < N; ++i)
        t[i] = 4.0 * PI / w * i / (N - 1);
    ref_oscillator(M, 0.0, 0.0, -p.mu_static_forward * W, -p.mu_static_forward * A, A, w, 1.3, -1e-3, 0.0, t, N, 1e-13, num, NULL);
    double dx = 0.0, vmax = 0.0;
    for (int i = 0; i < N; ++i) {
        dx = fmax(dx, fabs(num[3 * i] + 1e-3));
        vmax = fmax(vmax, fabs(num[3 * i + 1]));
    }
    for (int i = 0; i < N; ++i) {
        double y[3];
        vf_signal_eval(&x, t[i], 2, y);
        assert_close(y[0], num[3 * i], 1e-9, dx);
        assert_close(y[1], num[3 * i + 1], 1e-9, vmax);
    }
}

/* eqs 16-17 and 20-21 as printed (corrected) equal the general solution. */
static void test_paper_form_agrees(void **st)
{
    (void)st;
    const double ks[] = {300.0, 150.0, 2.5e6, 980.0};
    const double bs[] = {0.02, 0.01, 200.0, 5.0};
    const double ws[] = {1120.0, 947.0, 900.0, 1000.0};
    for (int c = 0; c < 4; ++c) {
        const vf_params p = table1(ks[c], bs[c], ws[c]);
        for (int dir = -1; dir <= 1; dir += 2) {
            const double tha = dir > 0 ? 1.13 : 3.93, xa = dir > 0 ? 1.8e-4 : 1.86e-4;
            vf_signal x;
            assert_int_equal(vf_phase_slip(&p, dir, tha, xa, 0.0, &x), VF_OK);
            double xs = 0, vs = 0, ex = 0, ev = 0;
            for (int i = 0; i <= 300; ++i) {
                const double th = tha + 6.0 * i / 300.0;
                double xp, vp;
                assert_int_equal(vf_paper_slip(&p, dir, tha, xa, th, &xp, &vp), VF_OK);
                vf_kinematics kin;
                vf_phase_at(&x, p.omega_rad_s, tha, th, &kin);
                ex = fmax(ex, fabs(xp - kin.x_m));
                ev = fmax(ev, fabs(vp - kin.v_m_s));
                xs = fmax(xs, fabs(kin.x_m));
                vs = fmax(vs, fabs(kin.v_m_s));
            }
            assert_close(ex, 0.0, 1e-10, xs);
            assert_close(ev, 0.0, 1e-9, vs);
        }
    }
    /* the print covers b^2 < 4 k M only */
    const vf_params over = table1(150.0, 200.0, 1000.0);
    double xp, vp;
    assert_int_equal(vf_paper_slip(&over, 1, 1.0, 1e-4, 2.0, &xp, &vp), VF_ERR_INVALID_INPUT);
}

/* 1 - eps + cos(w t) dips below 0 by eps around w t = pi: two roots
 * w t = pi -/+ delta, delta = 2 asin(sqrt(eps / 2)), known in closed form.
 * The tolerance is what the conditioning allows: the rounding level of the
 * terms over the slope at the root. */
static void test_first_crossing_close_pair(void **st)
{
    (void)st;
    const double w = 1000.0;
    const double eps[] = {1e-4, 1e-8, 1e-12};
    for (int i = 0; i < 3; ++i) {
        vf_signal s;
        vf_signal_zero(&s, 0.0, 0.0, w);
        s.p0 = 1.0 - eps[i];
        s.P = 1.0;
        double r;
        assert_int_equal(vf_signal_first_crossing(&s, 1.0, 10.0 / w, &r), 1);
        const double delta = 2.0 * asin(sqrt(0.5 * eps[i]));
        const double slope = w * sin(delta);
        assert_close(r, (PI - delta) / w, 64.0 * 2.2e-16 * 2.0 / slope / ((PI - delta) / w) + 1e-13, 0);
    }
    /* a dip shallower than rounding of the terms is not a crossing */
    vf_signal s;
    vf_signal_zero(&s, 0.0, 0.0, w);
    s.p0 = 1.0 - 1e-17;
    s.P = 1.0;
    double r;
    assert_int_equal(vf_signal_first_crossing(&s, 1.0, 10.0 / w, &r), 0);
}

/* Three roots inside one step of the locator (a fast-decaying mode on a
 * sinusoid and a line, roots ~0.034, 0.385, 0.708 in (0, pi/4)): a sign
 * change across the step does not make the crossing found the first one;
 * only the monotonicity certificate does. */
static void test_first_crossing_three_in_one_step(void **st)
{
    (void)st;
    const double lam = 66.6, A = 1.0;
    vf_signal g;
    vf_signal_zero(&g, 0.5 * lam, 0.0, 1.0); /* mode (1, -lam/2): e^{-lam t} */
    g.C = A;
    g.D = -0.5 * lam * A;
    g.p0 = -0.113;
    g.p1 = -2.0;
    g.Q = 2.356;
    const double span = 3.14159265358979 / 4.0;
    /* the first root by a dense scan and bisection */
    double a = 0.0, b = 0.0, prev = vf_signal_value(&g, 0.0);
    assert_true(prev > 0.0 && vf_signal_value(&g, span) < 0.0);
    int changes = 0;
    for (int i = 1; i <= 100000; ++i) {
        const double t = span * i / 100000, y = vf_signal_value(&g, t);
        if ((y > 0) != (prev > 0)) {
            if (changes++ == 0) {
                a = span * (i - 1) / 100000;
                b = t;
            }
        }
        prev = y;
    }
    assert_int_equal(changes, 3);
    for (int it = 0; it < 200; ++it) {
        const double m = 0.5 * (a + b);
        if (vf_signal_value(&g, m) > 0)
            a = m;
        else
            b = m;
    }
    double r;
    assert_int_equal(vf_signal_first_crossing(&g, 1.0, span, &r), 1);
    assert_close(r, 0.5 * (a + b), 1e-12, 0);
}

/* Every phase signal's first zero of v against a dense scan of the same
 * closed form: the locator never skips a root. */
static void test_first_crossing_matches_scan(void **st)
{
    (void)st;
    const double ks[] = {150.0, 300.0, 2.5e6, 150.0, 1095.445115};
    const double bs[] = {0.01, 0.02, 200.0, 200.0, 0.72};
    for (int c = 0; c < 5; ++c) {
        const vf_params p = table1(ks[c], bs[c], 1050.0);
        vf_signal x, v;
        /* starting deformation on the slip threshold (23) at 1.9 rad, so
         * that the slip really starts forward */
        const double A = 2.0 * p.m_kg * p.r_m * 1050.0 * 1050.0;
        const double W = (p.M_kg + 2.0 * p.m_kg) * p.g_m_s2;
        const double xa = (A * (sin(1.9) - 0.5 * cos(1.9)) - 0.5 * W) / p.k_n_per_m;
        assert_int_equal(vf_phase_slip(&p, 1, 1.9, xa, 0.0, &x), VF_OK);
        vf_signal_deriv(&x, &v);
        const double span = 3.0 * 2.0 * PI / p.omega_rad_s;
        double r;
        const int found = vf_signal_first_crossing(&v, 1.0, span, &r);
        /* scan: 200000 points, the first sign change, then bisection */
        const int n = 200000;
        double prev = vf_signal_value(&v, span / n), troot = -1;
        for (int i = 2; i <= n && troot < 0; ++i) {
            const double ti = span * i / n, vi = vf_signal_value(&v, ti);
            if (prev > 0 && vi < 0) {
                double a = span * (i - 1) / n, bb = ti;
                for (int it = 0; it < 200; ++it) {
                    const double mdl = 0.5 * (a + bb);
                    if (vf_signal_value(&v, mdl) > 0)
                        a = mdl;
                    else
                        bb = mdl;
                }
                troot = 0.5 * (a + bb);
            }
            prev = vi;
        }
        assert_int_equal(found, troot >= 0);
        if (found)
            assert_close(r, troot, 1e-12, 0);
    }
}

static void test_deriv_bound_is_a_bound(void **st)
{
    (void)st;
    srand(12345);
    for (int c = 0; c < 200; ++c) {
        const double k = pow(10.0, 1.0 + 5.0 * rand() / (double)RAND_MAX);
        const double b = pow(10.0, -3.0 + 6.0 * rand() / (double)RAND_MAX);
        vf_params p = table1(k, b, 900.0 + 300.0 * rand() / (double)RAND_MAX);
        vf_signal x;
        const double tha = 6.0 * rand() / (double)RAND_MAX;
        assert_int_equal(vf_phase_slip(&p, (c & 1) ? 1 : -1, tha, 1e-4, 1e-3, &x), VF_OK);
        const double t0 = 0.004 * rand() / (double)RAND_MAX, t1 = t0 + 0.002;
        for (int n = 0; n <= 3; ++n) {
            const double B = vf_signal_deriv_bound(&x, n, t0, t1);
            for (int i = 0; i <= 500; ++i) {
                double y[4];
                vf_signal_eval(&x, t0 + (t1 - t0) * i / 500.0, 3, y);
                if (!(fabs(y[n]) <= B * (1.0 + 1e-12))) {
                    print_error("case %d order %d: |y| = %g > bound %g\n", c, n, fabs(y[n]), B);
                    fail();
                }
            }
        }
    }
}

static void test_range_matches_scan(void **st)
{
    (void)st;
    const vf_params p = table1(2.5e6, 200.0, 900.0);
    vf_signal x;
    assert_int_equal(vf_phase_slip(&p, 1, 2.0, 1e-6, 0.0, &x), VF_OK);
    double mn, mx;
    assert_int_equal(vf_signal_range(&x, 0.0, 0.01, &mn, &mx, NULL, NULL), VF_SIGNAL_OK);
    double smn = INFINITY, smx = -INFINITY;
    for (int i = 0; i <= 400000; ++i) {
        const double y = vf_signal_value(&x, 0.01 * i / 400000.0);
        smn = fmin(smn, y);
        smx = fmax(smx, y);
    }
    /* the scan can only miss the extremum by a little, never exceed it */
    assert_true(mn <= smn && mx >= smx);
    assert_close(mn, smn, 1e-9, fabs(smx - smn));
    assert_close(mx, smx, 1e-9, fabs(smx - smn));
}

/* The contact force k x + b v of a phase, built as steady.c and sim.c do. */
static void force_of(const vf_params *p, const vf_signal *x, vf_signal *F)
{
    vf_signal v;
    vf_signal_deriv(x, &v);
    vf_signal_zero(F, x->alpha_1_s, x->wn2_1_s2, x->omega_rad_s);
    assert_int_equal(vf_signal_axpy(p->k_n_per_m, x, F), VF_OK);
    assert_int_equal(vf_signal_axpy(p->b_n_s_per_m, &v, F), VF_OK);
}

/* A heavily overdamped phase keeps its slow mode as the small difference
 * of numbers of the size of its fast one, so k x + b x' loses digits.
 * How many is told by an exact identity, the ODE itself: for a reverse
 * slip k x + b x' = A sin th + mu (W + A cos th) - M x''. Where the two
 * sides agree to 1e-9 the searches must decide; where they differ by more
 * than 1e-4 (fewer than four digits left) they must say UNDECIDED, never
 * a verdict. Between the two the resolution rule may go either way. */
static void test_undecided_when_digits_are_lost(void **st)
{
    (void)st;
    const double bs[] = {0.01, 1.0, 200.0, 1000.0, 1e8, 1e12, 1e16, 1e30, 1e100};
    int decided = 0, undecided = 0;
    for (int i = 0; i < 9; ++i) {
        const vf_params p = table1(150.0, bs[i], 1050.0);
        const double th = 3.8, w = p.omega_rad_s, mu = vf_mu_kinetic(&p, -1);
        const double A = 2.0 * p.m_kg * p.r_m * w * w, W = (p.M_kg + 2.0 * p.m_kg) * p.g_m_s2;
        vf_signal x, F;
        assert_int_equal(vf_phase_slip(&p, -1, th, 1.3e-4, 0.0, &x), VF_OK);
        force_of(&p, &x, &F);
        const double tau = 0.9 * 2.0 * PI / w;
        double disc = 0.0, size = 0.0;
        for (int j = 1; j <= 100; ++j) {
            const double t = tau * j / 100.0;
            double y[3];
            vf_signal_eval(&x, t, 2, y);
            const double lhs = p.k_n_per_m * y[0] + p.b_n_s_per_m * y[1];
            const double rhs = A * sin(th + w * t) + mu * (W + A * cos(th + w * t)) - p.M_kg * y[2];
            disc = fmax(disc, fabs(lhs - rhs));
            size = fmax(size, fabs(rhs));
        }
        double r, mn, mx;
        const vf_signal_result c = vf_signal_first_crossing(&F, 1.0, tau, &r);
        const vf_signal_result rr = vf_signal_range(&F, 0.0, tau, &mn, &mx, NULL, NULL);
        if (disc <= 1e-9 * size) {
            assert_true(c == VF_SIGNAL_CROSSING || c == VF_SIGNAL_NO_CROSSING);
            assert_int_equal(rr, VF_SIGNAL_OK);
            assert_true(isfinite(mn) && isfinite(mx));
            ++decided;
        } else if (!(disc <= 1e-4 * size)) {
            assert_int_equal(c, VF_SIGNAL_UNDECIDED);
            assert_true(isnan(r));
            assert_int_equal(rr, VF_SIGNAL_UNDECIDED);
            assert_true(isnan(mn) && isnan(mx));
            ++undecided;
        }
    }
    /* both kinds really occur: b up to 1000 keeps its digits, 1e8 and up
     * does not */
    assert_int_equal(decided, 4);
    assert_int_equal(undecided, 5);
}

/* Every search is bounded: 2e5 oscillations of the drive in the interval
 * need some 1.6e6 steps, far past VF_SIGNAL_STEP_BUDGET, and the answer
 * is GAVE_UP, never a verdict; 100 oscillations are decided. */
static void test_search_budget(void **st)
{
    (void)st;
    vf_signal s;
    vf_signal_zero(&s, 0.0, 0.0, 1e6);
    s.p0 = 1.5; /* 1.5 + cos(w tau) > 0: no crossing anywhere */
    s.P = 1.0;
    double r, mn, mx;
    assert_int_equal(vf_signal_first_crossing(&s, 1.0, 2e5 * 2.0 * PI / 1e6, &r), VF_SIGNAL_GAVE_UP);
    assert_true(isnan(r));
    assert_int_equal(vf_signal_range(&s, 0.0, 2e5 * 2.0 * PI / 1e6, &mn, &mx, NULL, NULL),
                     VF_SIGNAL_GAVE_UP);
    assert_true(isnan(mn) && isnan(mx));
    assert_int_equal(vf_signal_first_crossing(&s, 1.0, 2000.0 * 2.0 * PI / 1e6, &r),
                     VF_SIGNAL_NO_CROSSING);
    /* the range over 100 oscillations: min 0.5 at every odd multiple of pi */
    assert_int_equal(vf_signal_range(&s, 0.0, 100.0 * 2.0 * PI / 1e6, &mn, &mx, NULL, NULL),
                     VF_SIGNAL_OK);
    assert_close(mn, 0.5, 1e-14, 1.0);
    assert_close(mx, 2.5, 1e-14, 1.0);
    /* and the wild interval of issue 12 (tau to 3.8e121 s) returns */
    const vf_params p = table1(0.1314147362611757, 4406.2364277735714, 1207.0847457627119);
    vf_signal x, F;
    assert_int_equal(vf_phase_slip(&p, 1, 1.0, 3.3e-3, 0.0, &x), VF_OK);
    force_of(&p, &x, &F);
    const vf_signal_result c = vf_signal_range(&F, 0.0, 3.8e121, &mn, &mx, NULL, NULL);
    assert_true(c == VF_SIGNAL_GAVE_UP || c == VF_SIGNAL_UNDECIDED);
    assert_true(isnan(mn));
}

/* The resolution rule does not fire on a structural zero: the velocity of
 * a slip is 0 at its start, and over an interval far shorter than any of
 * its time scales it stays within rounding of 0; the search must still
 * decide (no crossing: the contract grants sign * y >= 0 just after 0). */
static void test_structural_zero_is_decided(void **st)
{
    (void)st;
    const vf_params p = table1(150.0, 0.01, 1050.0);
    const double A = 2.0 * p.m_kg * p.r_m * 1050.0 * 1050.0, W = (p.M_kg + 2.0 * p.m_kg) * p.g_m_s2;
    const double xa = (A * (sin(1.9) - 0.5 * cos(1.9)) - 0.5 * W) / p.k_n_per_m;
    vf_signal x, v;
    assert_int_equal(vf_phase_slip(&p, 1, 1.9, xa, 0.0, &x), VF_OK);
    vf_signal_deriv(&x, &v);
    const double spans[] = {1e-15, 1e-12, 1e-9, 1e-6};
    for (int i = 0; i < 4; ++i) {
        double r;
        assert_int_equal(vf_signal_first_crossing(&v, 1.0, spans[i], &r), VF_SIGNAL_NO_CROSSING);
        double mn, mx;
        assert_int_equal(vf_signal_range(&v, 0.0, spans[i], &mn, &mx, NULL, NULL), VF_SIGNAL_OK);
    }
}

/* The contact check and the range are two readings of one closed form and
 * cannot disagree: no crossing means min >= -rho (the rounding level), a
 * crossing means min < 0. Over phase forces of random stiffness, damping,
 * start and length, with both outcomes represented. */
static void test_crossing_agrees_with_range(void **st)
{
    (void)st;
    srand(4242);
    int crossings = 0, clear = 0;
    for (int c = 0; c < 400; ++c) {
        const double k = pow(10.0, 1.0 + 5.0 * rand() / (double)RAND_MAX);
        const double b = pow(10.0, -3.0 + 5.0 * rand() / (double)RAND_MAX);
        const vf_params p = table1(k, b, 980.0 + 270.0 * rand() / (double)RAND_MAX);
        const int dir = (c & 1) ? 1 : -1;
        /* a deformation that keeps the force positive for a while */
        const double xa = (0.2 + 0.8 * rand() / (double)RAND_MAX) / k;
        vf_signal x, F;
        assert_int_equal(vf_phase_slip(&p, dir, 6.0 * rand() / (double)RAND_MAX, xa, 0.0, &x),
                         VF_OK);
        force_of(&p, &x, &F);
        const double tau = (0.05 + 2.0 * rand() / (double)RAND_MAX) * 2.0 * PI / p.omega_rad_s;
        double r, mn, mx;
        const vf_signal_result fc = vf_signal_first_crossing(&F, 1.0, tau, &r);
        assert_int_equal(vf_signal_range(&F, 0.0, tau, &mn, &mx, NULL, NULL), VF_SIGNAL_OK);
        if (fc == VF_SIGNAL_CROSSING) {
            assert_true(mn < 0.0);
            assert_true(r > 0.0 && r <= tau);
            assert_close(vf_signal_value(&F, r), 0.0, 1e-9, mx - mn);
            ++crossings;
        } else {
            assert_int_equal(fc, VF_SIGNAL_NO_CROSSING);
            assert_true(mn >= -vf_signal_rounding_level(&F, 0.0, tau));
            ++clear;
        }
    }
    assert_true(crossings > 50 && clear > 50);
}

/* b omega beyond 1e154 squares to infinity in K^2 + (b omega)^2: the
 * particular solution must still come out (it is tiny, not a resonance),
 * equal to the same quotient in long double, whose range does not
 * overflow there; and a mode whose rates overflow is VF_ERR_PRECISION,
 * never a signal with NaN in it. */
static void test_oscillator_extremes(void **st)
{
    (void)st;
    /* b omega = 1e155, 1e156 (overflows), 1e-167 (fine); and an undamped
     * K = 1e-160 that squares to 0 (not a resonance) */
    const double ms[] = {0.12, 0.12, 0.12, 1e-160}, cs[] = {1e152, 1e153, 1e-170, 0.0};
    const double ks[] = {150.0, 150.0, 150.0, 2e-160}, ws[] = {1050.0, 1050.0, 1050.0, 1.0};
    for (int i = 0; i < 4; ++i) {
        const double m = ms[i], c = cs[i], k = ks[i], w = ws[i], Fc = 0.3, Fs = 0.8;
        vf_signal s;
        assert_int_equal(vf_oscillator(m, c, k, -0.59, Fc, Fs, w, 1e-4, 0.0, &s), VF_OK);
        const long double K = (long double)k - (long double)m * w * w, Cw = (long double)c * w;
        const long double det = K * K + Cw * Cw;
        assert_close(s.P, (double)((K * Fc - Cw * Fs) / det), 1e-14, 0);
        assert_close(s.Q, (double)((K * Fs + Cw * Fc) / det), 1e-14, 0);
    }
    /* c / 2m = 4e160: its square overflows; k / m = 1e310 */
    vf_signal s;
    assert_int_equal(vf_oscillator(0.12, 1e160, 150.0, -0.59, 0.3, 0.8, 1050.0, 1e-4, 0.0, &s),
                     VF_ERR_PRECISION);
    assert_int_equal(vf_oscillator(1e-10, 0.0, 1e300, -0.59, 0.3, 0.8, 1050.0, 1e-4, 0.0, &s),
                     VF_ERR_PRECISION);
    assert_int_equal(vf_oscillator(0.12, INFINITY, 150.0, 0, 0, 0, 1.0, 0, 0, &s),
                     VF_ERR_INVALID_INPUT);
}

static void test_resonance_and_bad_input(void **st)
{
    (void)st;
    vf_signal s;
    /* undamped and driven at k = m w^2 */
    assert_int_equal(vf_oscillator(0.12, 0.0, 0.12 * 1000.0 * 1000.0, 0.0, 1.0, 0.0, 1000.0, 0, 0, &s),
                     VF_ERR_RESONANCE);
    assert_int_equal(vf_oscillator(-1.0, 0.0, 1.0, 0, 0, 0, 1.0, 0, 0, &s), VF_ERR_INVALID_INPUT);
    assert_int_equal(vf_oscillator(1.0, 1.0, 0.0, 0, 0, 0, 1.0, 0, 0, &s), VF_ERR_INVALID_INPUT);
    assert_int_equal(vf_oscillator(1.0, 0.0, 1.0, NAN, 0, 0, 1.0, 0, 0, &s), VF_ERR_INVALID_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_underdamped_needle),
        cmocka_unit_test(test_underdamped_pin),
        cmocka_unit_test(test_overdamped),
        cmocka_unit_test(test_near_critical),
        cmocka_unit_test(test_continuous_across_critical),
        cmocka_unit_test(test_free_motion),
        cmocka_unit_test(test_paper_form_agrees),
        cmocka_unit_test(test_first_crossing_close_pair),
        cmocka_unit_test(test_first_crossing_matches_scan),
        cmocka_unit_test(test_first_crossing_three_in_one_step),
        cmocka_unit_test(test_deriv_bound_is_a_bound),
        cmocka_unit_test(test_range_matches_scan),
        cmocka_unit_test(test_resonance_and_bad_input),
        cmocka_unit_test(test_undecided_when_digits_are_lost),
        cmocka_unit_test(test_search_budget),
        cmocka_unit_test(test_structural_zero_is_decided),
        cmocka_unit_test(test_crossing_agrees_with_range),
        cmocka_unit_test(test_oscillator_extremes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
