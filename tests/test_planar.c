/* test_planar.c - the planar platform (planar.h, docs/model.md section 13)
 * against independent evidence:
 *  - the 1-D reduction: opposite senses and equal speeds drive the body
 *    straight along x, and its drift per cycle is the 1-D free platform's
 *    (vf_locomotion_compute: closed-form phases, src/locomotion.c) to 1e-9
 *    relative, at several friction laws and with or without h0, both with
 *    the straight slips in closed form and with CVODE integrating them;
 *  - the symmetries of the base: same senses and equal speeds turn the body
 *    about its centre with no net translation; swapping the two motor speeds
 *    mirrors the motion in the body x axis;
 *  - the statics written out as balances in the test;
 *  - a regularised, event-free CVODE integration in world coordinates
 *    (tests/reference/planar_ref.c), whose distance to the simulator shrinks
 *    with its regularising speed;
 *  - bad input refused with the field named. */
#include <string.h>

#include "reference/planar_ref.h"
#include "testutil.h"
#include "vibroforce/locomotion.h"
#include "vibroforce/planar.h"

static vf_params friction(double msf, double mkf, double msb, double mkb)
{
    vf_params p;
    vf_params_default(&p);
    p.mu_static_forward = msf;
    p.mu_kinetic_forward = mkf;
    p.mu_static_backward = msb;
    p.mu_kinetic_backward = mkb;
    return p;
}

static vf_planar drive(double wd, double we, vf_sense sense)
{
    vf_planar pl;
    vf_planar_default(&pl);
    pl.omega_d_rad_s = wd;
    pl.omega_e_rad_s = we;
    pl.sense = sense;
    return pl;
}

/* one reduction case: the planar drift against the 1-D one */
static void reduction(vf_params p, double w, double h0, double *rel)
{
    p.omega_rad_s = w;
    vf_locomotion L;
    assert_int_equal(vf_locomotion_compute(&p, 0.0, &L), VF_OK);
    vf_planar pl = drive(w, w, VF_SENSE_OPPOSITE);
    pl.h0_m = h0;
    vf_planar_result R, Rc;
    assert_int_equal(vf_planar_compute(&p, &pl, NULL, NULL, NULL, &R), VF_OK);
    assert_true(fabs(L.drift_per_cycle_m) > 1e-8); /* a case where the platform walks */
    /* the straight slips are in closed form (planar_sim.c); CVODE, on
     * every slip, integrates the same equations at rtol 1e-12 */
    vf_planar_options o;
    vf_planar_options_default(&o);
    o.closed_form_straight = 0;
    assert_int_equal(vf_planar_compute(&p, &pl, &o, NULL, NULL, &Rc), VF_OK);
    assert_close(Rc.drift_x_per_cycle_m, R.drift_x_per_cycle_m, 1e-9, 0);
    assert_true(Rc.drift_y_per_cycle_m == 0.0 && Rc.rotation_per_cycle_rad == 0.0);
    /* straight along x: B and C carry equal loads bit for bit, so no yaw
     * moment and no lateral force arise (exactly 0, not rounding) */
    assert_true(R.drift_y_per_cycle_m == 0.0);
    assert_true(R.rotation_per_cycle_rad == 0.0);
    assert_int_equal(R.period_cycles, 1);
    /* 1e-9 relative: the 1-D phases are closed forms (~1e-13), and so are
     * the planar straight slips (1.5e-14 measured); CVODE's slips measured
     * 2.4e-10 here */
    *rel = fabs(R.drift_x_per_cycle_m - L.drift_per_cycle_m) / fabs(L.drift_per_cycle_m);
    assert_close(R.drift_x_per_cycle_m, L.drift_per_cycle_m, 1e-9, 0);
    assert_close(R.speed_mm_s, 1e3 * fabs(L.speed_m_s), 1e-9, 0);
}

static void test_reduction_to_1d(void **state)
{
    (void)state;
    double rel, worst = 0.0;
    /* direction-dependent friction below the isotropic onset (MODEL
     * section 10: 2.34559e-6 m per cycle at 900 rad/s) */
    vf_params p = friction(0.4, 0.4, 0.6, 0.6);
    reduction(p, 900.0, 0.004, &rel);
    worst = fmax(worst, rel);
    reduction(p, 900.0, 0.0, &rel); /* h0 only moves load between A and B, C */
    worst = fmax(worst, rel);
    reduction(p, 1050.0, 0.004, &rel);
    worst = fmax(worst, rel);
    /* the paper's isotropic law above its onset (973.9 rad/s) */
    reduction(friction(0.5, 0.5, 0.5, 0.5), 1000.0, 0.004, &rel);
    worst = fmax(worst, rel);
    /* static above kinetic, forward and backward different */
    reduction(friction(0.5, 0.4, 0.6, 0.5), 950.0, 0.004, &rel);
    worst = fmax(worst, rel);
    /* near lift-off, over many cycles: the mirrored motors must stay
     * mirrored bit for bit from cycle to cycle (a tester found 5e-9 here
     * when the angles were wrapped into [0, 2 pi)) */
    reduction(friction(0.6, 0.6, 0.4, 0.4), 1230.0, 0.0, &rel);
    worst = fmax(worst, rel);
    print_message("reduction to 1-D: worst relative difference %.3g\n", worst);
}

/* the trace of a straight walk: the closed-form slips' samples against
 * CVODE's dense output at the same instants, to 1e-9 of the motion */
typedef struct {
    int n;
    double t[256], x[256], vx[256];
} trace_rows;

static int keep_row(void *user, const vf_planar_row *r)
{
    trace_rows *T = user;
    if (r->event == VF_PEV_SAMPLE && T->n < 256) {
        T->t[T->n] = r->t_s;
        T->x[T->n] = r->x_m;
        T->vx[T->n] = r->vx_m_s;
        T->n++;
    }
    return 0;
}

static void test_straight_trace_matches_cvode(void **state)
{
    (void)state;
    vf_params p = friction(0.4, 0.4, 0.6, 0.6);
    vf_planar pl = drive(900.0, 900.0, VF_SENSE_OPPOSITE);
    vf_planar_options o;
    vf_planar_options_default(&o);
    static trace_rows a, b;
    vf_planar_result R;
    assert_int_equal(vf_planar_compute(&p, &pl, &o, keep_row, &a, &R), VF_OK);
    o.closed_form_straight = 0;
    assert_int_equal(vf_planar_compute(&p, &pl, &o, keep_row, &b, &R), VF_OK);
    assert_true(a.n == b.n && a.n >= 32);
    double xs = 0.0, vs = 0.0;
    for (int i = 0; i < a.n; ++i) {
        xs = fmax(xs, fabs(b.x[i] - b.x[0]));
        vs = fmax(vs, fabs(b.vx[i]));
    }
    assert_true(xs > 0.0 && vs > 0.0);
    for (int i = 0; i < a.n; ++i) {
        assert_true(a.t[i] == b.t[i]);
        assert_true(fabs(a.x[i] - b.x[i]) <= 1e-9 * xs);
        assert_true(fabs(a.vx[i] - b.vx[i]) <= 1e-9 * vs);
    }
}

static void test_same_sense_turns_in_place(void **state)
{
    (void)state;
    /* low friction, so the moment A y_m sin(theta) can break it */
    vf_params p = friction(0.1, 0.1, 0.1, 0.1);
    vf_planar pl = drive(950.0, 950.0, VF_SENSE_SAME);
    vf_planar_result R;
    assert_int_equal(vf_planar_compute(&p, &pl, NULL, NULL, NULL, &R), VF_OK);
    const double ell = pl.l_m / sqrt(3.0);
    assert_true(fabs(R.rotation_per_cycle_rad) > 1e-5);
    /* the drive has no net force and the base is symmetric: the centre's
     * drift is rounding, < 1e-9 of the arc a contact point travels */
    const double arc = ell * fabs(R.rotation_per_cycle_rad);
    assert_true(hypot(R.drift_x_per_cycle_m, R.drift_y_per_cycle_m) < 1e-9 * arc);
    /* and at the paper's friction the body cannot turn at all: the moment
     * A y_m is below mu W ell for every A < W (section 13.7) */
    vf_params q = friction(0.5, 0.5, 0.5, 0.5);
    assert_int_equal(vf_planar_compute(&q, &pl, NULL, NULL, NULL, &R), VF_OK);
    assert_true(R.rotation_per_cycle_rad == 0.0);
    assert_int_equal(R.slips_per_period, 0);
}

/* Mirroring in the body x axis swaps B and C and carries motor D (at +y,
 * theta_D = -(omega t)) onto E (at -y, theta_E = omega t): with opposite
 * senses, swapping the speeds is that mirror, so the speed is the same and
 * the turn reversed. (With the same senses the mirror would reverse one
 * motor: no such symmetry, and the runs differ.) */
static void test_mirrored_speeds_mirror_the_turn(void **state)
{
    (void)state;
    vf_params p = friction(0.5, 0.5, 0.5, 0.5);
    const double w[2][2] = {{960.0, 900.0}, {1000.0, 850.0}};
    for (int k = 0; k < 2; ++k) {
        vf_planar a = drive(w[k][0], w[k][1], VF_SENSE_OPPOSITE);
        vf_planar b = drive(w[k][1], w[k][0], VF_SENSE_OPPOSITE);
        vf_planar_result Ra, Rb;
        assert_int_equal(vf_planar_compute(&p, &a, NULL, NULL, NULL, &Ra), VF_OK);
        assert_int_equal(vf_planar_compute(&p, &b, NULL, NULL, NULL, &Rb), VF_OK);
        print_message("%g/%g: %.6g mm/s %.6g deg/s; swapped: %.6g mm/s %.6g deg/s\n", w[k][0],
                      w[k][1], Ra.speed_mm_s, Ra.turn_rate_deg_s, Rb.speed_mm_s,
                      Rb.turn_rate_deg_s);
        /* per second (the two runs' periods are counted in different motor-E
         * cycles). The net motion is a small difference of the slips (here
         * 1e-7 of the velocity scale v = 2 m r omega / M), and the mirrored
         * runs meet their stop thresholds (1e-8 v) and tolerances
         * separately: they agree to 1e-8 v in speed and in the turning
         * speed of a contact point, ell times the rate (measured 1.6e-10 v,
         * 3e-6 of the net speed) */
        const double v = 2.0 * p.m_kg * p.r_m * fmax(w[k][0], w[k][1]) / p.M_kg;
        const double ell = a.l_m / sqrt(3.0), deg = 3.14159265358979323846 / 180.0;
        assert_close(1e-3 * Rb.speed_mm_s, 1e-3 * Ra.speed_mm_s, 1e-8, v);
        assert_close(ell * deg * Rb.turn_rate_deg_s, -ell * deg * Ra.turn_rate_deg_s, 1e-8, v);
        /* and the sign and size of the turn: well above that agreement */
        assert_true(ell * deg * fabs(Ra.turn_rate_deg_s) > 1e-6 * v);
    }
}

static void test_statics_balance(void **state)
{
    (void)state;
    vf_params p;
    vf_params_default(&p);
    vf_planar pl = drive(1000.0, 930.0, VF_SENSE_OPPOSITE);
    pl.motor_x_m = 0.003;
    const double ell = pl.l_m / sqrt(3.0);
    const double x[3] = {ell, -ell / 2, -ell / 2}, y[3] = {0.0, pl.l_m / 2, -pl.l_m / 2};
    const double mr = p.m_kg * p.r_m, g = p.g_m_s2;
    for (int k = 0; k < 16; ++k) {
        const double thd = 0.4 * k, the = 1.3 + 0.7 * k;
        double N[3];
        vf_planar_normals(&p, &pl, thd, the, N);
        const double wd2 = pl.omega_d_rad_s * pl.omega_d_rad_s;
        const double we2 = pl.omega_e_rad_s * pl.omega_e_rad_s;
        /* vertical: the weight and the motors' vertical forces */
        const double S = (p.M_kg + 2 * p.m_kg) * g + mr * (wd2 * cos(thd) + we2 * cos(the));
        /* about x: the motors' vertical forces at y = +-y_m */
        const double Rx = pl.motor_y_m * mr * (wd2 * cos(thd) - we2 * cos(the));
        /* about y: horizontal forces at h0, vertical ones at x_m, the
         * stators' torques m g r sin */
        const double fx = -mr * wd2 * sin(thd) + mr * we2 * sin(the);
        const double Py = pl.h0_m * fx + pl.motor_x_m * (2 * p.m_kg * g + mr * (wd2 * cos(thd) + we2 * cos(the))) +
                          mr * g * (sin(the) - sin(thd));
        const double scale = S;
        assert_close(N[0] + N[1] + N[2], S, 1e-13, scale);
        assert_close(y[0] * N[0] + y[1] * N[1] + y[2] * N[2], Rx, 1e-13, scale * pl.l_m);
        assert_close(x[0] * N[0] + x[1] * N[1] + x[2] * N[2], Py, 1e-13, scale * pl.l_m);
    }
    /* with h0 the front point A is unloaded first: lift-off of the planar
     * platform comes below the 1-D one, sqrt((M + 2 m) g / (2 m r)) */
    vf_planar eq = drive(900.0, 900.0, VF_SENSE_OPPOSITE);
    const double w1 = vf_omega_liftoff_rad_s(&p), w2 = vf_planar_liftoff_omega_rad_s(&p, &eq);
    print_message("lift-off: 1-D %.6g rad/s, planar with h0 = %g m: %.6g rad/s\n", w1, eq.h0_m, w2);
    assert_true(w2 < w1);
    eq.omega_d_rad_s = eq.omega_e_rad_s = nextafter(w2, 0.0) * (1.0 - 1e-9);
    assert_int_equal(vf_planar_validate(&p, &eq, NULL), VF_OK);
    eq.omega_d_rad_s = eq.omega_e_rad_s = w2 * (1.0 + 1e-9);
    vf_error e;
    assert_int_equal(vf_planar_validate(&p, &eq, &e), VF_ERR_LIFTOFF);
    assert_string_equal(e.name, "omega-d");
}

static void compare_reference(vf_params p, vf_planar pl, long cycles)
{
    vf_planar_options o;
    vf_planar_options_default(&o);
    o.samples_per_cycle = 0;
    vf_planar_leg leg = {pl.omega_d_rad_s, pl.omega_e_rad_s, pl.sense, cycles};
    vf_planar_row e;
    assert_int_equal(vf_planar_manoeuvre(&p, &pl, &leg, 1, &o, NULL, NULL, &e), VF_OK);
    const double vs = 2.0 * p.m_kg * p.r_m * fmax(pl.omega_d_rad_s, pl.omega_e_rad_s) / p.M_kg;
    const double ell = pl.l_m / sqrt(3.0);
    double dist[2];
    const double eps[2] = {3e-6, 3e-7};
    for (int k = 0; k < 2; ++k) {
        planar_ref_pose q;
        planar_ref_run(&p, &pl, cycles, eps[k] * vs, 1e-10, &q);
        assert_true(q.ok);
        dist[k] = hypot(hypot(q.x_m - e.x_m, q.y_m - e.y_m), ell * (q.yaw_rad - e.yaw_rad));
    }
    const double size = hypot(hypot(e.x_m, e.y_m), ell * e.yaw_rad);
    print_message("reference: pose %.6g m, distance %.3g (eps 3e-6 v) and %.3g (eps 3e-7 v)\n",
                  size, dist[0], dist[1]);
    /* the regularised model creeps while the body sticks, so it differs by
     * about eps times the stick time; tenfold smaller eps must bring it at
     * least 2.5 times closer (measured: 2.6 to 6), and at eps = 3e-7 of the
     * velocity scale within 1e-3 of the motion (measured 2e-5 to 5.5e-4) */
    assert_true(dist[1] * 2.5 < dist[0]);
    assert_true(dist[1] < 1e-3 * size);
}

static void test_regularised_reference(void **state)
{
    (void)state;
    /* straight, with direction-dependent friction */
    compare_reference(friction(0.4, 0.4, 0.6, 0.6), drive(900.0, 900.0, VF_SENSE_OPPOSITE), 10);
    /* translating and turning: different speeds, pivots about a point */
    compare_reference(friction(0.5, 0.5, 0.5, 0.5), drive(1000.0, 900.0, VF_SENSE_OPPOSITE), 20);
    /* turning in place */
    compare_reference(friction(0.1, 0.1, 0.1, 0.1), drive(950.0, 950.0, VF_SENSE_SAME), 30);
}

static void test_bad_input(void **state)
{
    (void)state;
    vf_params p;
    vf_params_default(&p);
    vf_error e;
    vf_planar pl = drive(900, 900, VF_SENSE_OPPOSITE);
    pl.l_m = -0.05;
    assert_int_equal(vf_planar_validate(&p, &pl, &e), VF_ERR_INVALID_INPUT);
    assert_string_equal(e.name, "l");
    pl = drive(900, 900, VF_SENSE_OPPOSITE);
    pl.h0_m = -1e-3;
    assert_int_equal(vf_planar_validate(&p, &pl, &e), VF_ERR_INVALID_INPUT);
    assert_string_equal(e.name, "h0");
    pl = drive(900, 900, VF_SENSE_OPPOSITE);
    pl.phase_rad = 2.0 * 3.14159265358979323846;
    assert_int_equal(vf_planar_validate(&p, &pl, &e), VF_ERR_INVALID_INPUT);
    assert_string_equal(e.name, "phase");
    pl.phase_rad = -0.1;
    assert_int_equal(vf_planar_validate(&p, &pl, &e), VF_ERR_INVALID_INPUT);
    pl = drive(900, 900, (vf_sense)0);
    assert_int_equal(vf_planar_validate(&p, &pl, &e), VF_ERR_INVALID_INPUT);
    assert_string_equal(e.name, "sense");
    vf_sense s;
    assert_int_equal(vf_sense_parse("same", &s), VF_OK);
    assert_int_equal(s, VF_SENSE_SAME);
    assert_int_equal(vf_sense_parse("sideways", &s), VF_ERR_INVALID_INPUT);
    /* a failed run leaves NaN, never a number that looks like a result */
    pl = drive(900, 900, VF_SENSE_OPPOSITE);
    pl.omega_e_rad_s = 2000.0;
    vf_planar_result R;
    assert_int_equal(vf_planar_compute(&p, &pl, NULL, NULL, NULL, &R), VF_ERR_LIFTOFF);
    assert_true(isnan(R.drift_x_per_cycle_m) && isnan(R.speed_mm_s));
    /* incommensurate speeds within the period budget: not_periodic */
    pl = drive(900.0 * sqrt(2.0) / 1.5, 900.0, VF_SENSE_OPPOSITE);
    assert_int_equal(vf_planar_compute(&p, &pl, NULL, NULL, NULL, &R), VF_ERR_NOT_PERIODIC);
    assert_true(isnan(R.rotation_per_cycle_rad));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reduction_to_1d),
        cmocka_unit_test(test_straight_trace_matches_cvode),
        cmocka_unit_test(test_same_sense_turns_in_place),
        cmocka_unit_test(test_mirrored_speeds_mirror_the_turn),
        cmocka_unit_test(test_statics_balance),
        cmocka_unit_test(test_regularised_reference),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
