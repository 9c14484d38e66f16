/* test_signal.c - the closed forms of signal.c / phase.c (MODEL.md section
 * 4) against CVODE integration of the same ODE at rtol 1e-13, in every
 * damping regime and within 1e-6 of critical damping; the paper's printed
 * formulas (16)-(21) against the general closed form; the first-crossing
 * locator against roots known in closed form and dense sampling. */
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
 * from MODEL section 4 (forcing in absolute angle), over at least two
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
    /* MODEL section 9's point: k = 300, b = 0.02, omega = 1120 */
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
    vf_phase_slip(&pc, 1, 1.25, 5e-5, 0.0, &xc);
    /* d = 1e-10: a regime switch would show a jump far above d */
    vf_params pl = table1(k, bc * (1.0 - 1e-10), 1050.0), ph = table1(k, bc * (1.0 + 1e-10), 1050.0);
    vf_phase_slip(&pl, 1, 1.25, 5e-5, 0.0, &xl);
    vf_phase_slip(&ph, 1, 1.25, 5e-5, 0.0, &xh);
    for (int i = 0; i <= 200; ++i) {
        const double tau = 0.05 * i / 200.0, yc = vf_signal_value(&xc, tau);
        assert_close(vf_signal_value(&xl, tau), yc, 1e-9, 5e-5);
        assert_close(vf_signal_value(&xh, tau), yc, 1e-9, 5e-5);
    }
    /* d = 1e-5: the centred differences of the two sides agree, as they do
     * for a function that is smooth in b through b_c */
    pl = table1(k, bc * (1.0 - 1e-5), 1050.0);
    ph = table1(k, bc * (1.0 + 1e-5), 1050.0);
    vf_phase_slip(&pl, 1, 1.25, 5e-5, 0.0, &xl);
    vf_phase_slip(&ph, 1, 1.25, 5e-5, 0.0, &xh);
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
            vf_phase_slip(&p, dir, tha, xa, 0.0, &x);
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
        vf_phase_slip(&p, 1, 1.9, xa, 0.0, &x);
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
        vf_phase_slip(&p, (c & 1) ? 1 : -1, 6.0 * rand() / (double)RAND_MAX, 1e-4, 1e-3, &x);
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
    vf_phase_slip(&p, 1, 2.0, 1e-6, 0.0, &x);
    double mn, mx;
    vf_signal_range(&x, 0.0, 0.01, &mn, &mx, NULL, NULL);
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
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
