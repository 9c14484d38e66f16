/* test_cycle.c - periodic pushes of every shape under the general friction
 * law (cycle.c, steady.c, onset.c; docs/model.md sections 2 and 8)
 * against independent evidence: the cycle the event-driven simulator
 * settles into from rest, CVODE's integration of the same hybrid model
 * with its own friction law (tests/reference), the simulator's return map
 * by finite differences (for the stability), central differences of the
 * residuals (for the exact Jacobian), and the scatter of solves from
 * perturbed starts (for the error estimate). */
#include <string.h>

#include "../src/cycle.h"
#include "reference/hybrid_ref.h"
#include "testutil.h"
#include "vibroforce/locomotion.h"
#include "vibroforce/onset.h"
#include "vibroforce/sim.h"
#include "vibroforce/steady.h"

#define PI 3.14159265358979323846

static vf_steady_workspace *ws;
static vf_steady_options opt;

static int setup(void **st)
{
    (void)st;
    ws = vf_steady_workspace_new();
    vf_steady_options_default(&opt);
    return ws ? 0 : -1;
}

static int teardown(void **st)
{
    (void)st;
    vf_steady_workspace_free(ws);
    return 0;
}

/* the platform of Table I with a manipulator, a speed and a friction law */
static vf_params law(double k, double b, double w, double msf, double mkf, double msb,
                     double mkb)
{
    vf_params p;
    vf_params_default(&p);
    p.k_n_per_m = k;
    p.b_n_s_per_m = b;
    p.omega_rad_s = w;
    p.mu_static_forward = msf;
    p.mu_kinetic_forward = mkf;
    p.mu_static_backward = msb;
    p.mu_kinetic_backward = mkb;
    return p;
}

/* ---- exact Jacobian against central differences ------------------------- */

static void check_jacobian(const vf_params *p, const vf_cycle *c)
{
    const int N = 2 * c->n;
    double u0[2 * VF_CYCLE_MAX_PHASES], u[2 * VF_CYCLE_MAX_PHASES];
    double J[4 * VF_CYCLE_MAX_PHASES * VF_CYCLE_MAX_PHASES], r[2 * VF_CYCLE_MAX_PHASES];
    double rp[2 * VF_CYCLE_MAX_PHASES], rm[2 * VF_CYCLE_MAX_PHASES];
    vf_cycle_pack(p, c, u0);
    assert_true(vf_cycle_residuals(p, c, u0, r, J));
    for (int j = 0; j < N; ++j) {
        const double h = 1e-6 * fmax(fabs(u0[j]), 1.0);
        memcpy(u, u0, sizeof u);
        u[j] = u0[j] + h;
        assert_true(vf_cycle_residuals(p, c, u, rp, NULL));
        u[j] = u0[j] - h;
        assert_true(vf_cycle_residuals(p, c, u, rm, NULL));
        double colnorm = 0.0;
        for (int i = 0; i < N; ++i)
            colnorm = fmax(colnorm, fabs(J[i + N * j]));
        for (int i = 0; i < N; ++i) {
            const double fd = (rp[i] - rm[i]) / (2.0 * h);
            if (!(fabs(fd - J[i + N * j]) <= 1e-6 * colnorm + 1e-9)) {
                print_error("n=%d dr%d/du%d: exact %.10g, central difference %.10g\n", c->n, i, j,
                            J[i + N * j], fd);
                fail();
            }
        }
    }
}

static void test_jacobian_every_shape(void **st)
{
    (void)st;
    const vf_params p = law(300.0, 0.02, 1120.0, 0.45, 0.35, 0.6, 0.5);
    const double L = 2.0 * p.m_kg * p.r_m / p.M_kg;
    /* not at a root: the derivatives must hold everywhere */
    const vf_cycle shapes[] = {
        {3, {1, -1, 0}, {1.13, 3.9, 6.2}, {30 * L, 31 * L, 29.5 * L}},
        {2, {1, -1}, {0.9, 4.3}, {2.5 * L, 4.2 * L}},
        {4, {1, 0, -1, 0}, {1.1, 3.2, 4.4, 5.9}, {30 * L, 31 * L, 31.2 * L, 29 * L}},
        {5, {1, -1, 1, -1, 0}, {0.8, 2.1, 3.0, 4.6, 6.0}, {20 * L, 22 * L, 21 * L, 23 * L, 19 * L}},
    };
    for (size_t i = 0; i < sizeof shapes / sizeof shapes[0]; ++i) {
        assert_true(vf_cycle_sequence_valid(&shapes[i]));
        check_jacobian(&p, &shapes[i]);
    }
    /* sequences that cannot be a push */
    const vf_cycle bad[] = {{2, {1, 0}, {1, 2}, {L, L}}, {3, {1, 1, -1}, {1, 2, 3}, {L, L, L}},
                            {4, {0, 0, 1, -1}, {1, 2, 3, 4}, {L, L, L, L}}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i)
        assert_false(vf_cycle_sequence_valid(&bad[i]));
}

/* ---- the simulator settles into the certified cycle --------------------- */

/* the mean force of the last cycle once the simulator has settled: long
 * enough for |slope|^n to fall below 1e-9 */
static double settled_force(const vf_params *p, double slope)
{
    vf_sim_options o;
    vf_sim_options_default(&o);
    const double need = 25.0 / fmax(1.0 - fabs(slope), 1e-5);
    o.cycles = (long)fmin(fmax(need, 2000.0), 400000.0);
    o.tail_cycles = 1;
    o.samples_per_cycle = 0;
    vf_sim_summary sum;
    assert_int_equal(vf_simulate(p, &o, NULL, NULL, &sum), VF_OK);
    assert_int_equal(sum.tail_contacts_made, 0); /* settled: attached */
    assert_true(sum.force_min_n > 0.0);
    return sum.force_mean_n;
}

typedef struct {
    double k, b, w, msf, mkf, msb, mkb;
    const char *shape;
} point;

static const point points[] = {
    /* direction-dependent coefficients: a stick at reversal */
    {150.0, 0.01, 900.0, 0.4, 0.4, 0.6, 0.6, "stick-fwd-stick-rev"},
    /* the same at a higher speed: the paper's shape */
    {150.0, 0.01, 1000.0, 0.4, 0.4, 0.6, 0.6, "stick-fwd-rev"},
    /* static above kinetic, the same both ways */
    {150.0, 0.01, 1050.0, 0.5, 0.4, 0.5, 0.4, "stick-fwd-rev"},
    {2000.0, 0.02, 1150.0, 0.5, 0.3, 0.5, 0.3, "stick-fwd-rev"},
    /* continuous slip, no stick at all (points found from outside) */
    {7934.14, 0.0213199, 1236.61, 0.3, 0.3, 0.3, 0.3, "fwd-rev"},
    {1690.16, 0.346591, 1138.37, 0.3, 0.3, 0.3, 0.3, "fwd-rev"},
    {5000.0, 0.01, 1200.0, 0.25, 0.25, 0.35, 0.35, "fwd-rev"},
    /* all four coefficients different */
    {50.0, 0.3, 1000.0, 0.45, 0.35, 0.6, 0.5, "stick-fwd-rev"},
    /* the paper's law */
    {300.0, 0.02, 1120.0, 0.5, 0.5, 0.5, 0.5, "stick-fwd-rev"},
};

static void test_vs_simulator(void **st)
{
    (void)st;
    for (size_t i = 0; i < sizeof points / sizeof points[0]; ++i) {
        const point *q = &points[i];
        const vf_params p = law(q->k, q->b, q->w, q->msf, q->mkf, q->msb, q->mkb);
        vf_steady s;
        const vf_status rc = vf_steady_solve(ws, &p, &opt, &s);
        if (rc != VF_OK) {
            print_error("point %zu: %s\n", i, vf_status_str(rc));
            fail();
        }
        assert_string_equal(s.cycle_shape, q->shape);
        assert_int_equal(s.stability, VF_STABLE);
        const double F = settled_force(&p, s.return_map_slope);
        assert_close(F, s.force_mean_n, 1e-7, 0);
        /* the invariants of a certified push */
        assert_true(s.force_min_n > 0.0 && s.force_min_n <= s.force_mean_n &&
                    s.force_mean_n <= s.force_max_n);
    }
}

/* CVODE with its own event location and its own statement of the friction
 * law agrees on the mean force */
static void test_vs_cvode(void **st)
{
    (void)st;
    const size_t which[] = {0, 2, 4, 7};
    for (size_t j = 0; j < sizeof which / sizeof which[0]; ++j) {
        const point *q = &points[which[j]];
        const vf_params p = law(q->k, q->b, q->w, q->msf, q->mkf, q->msb, q->mkb);
        vf_steady s;
        assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
        const long cycles = (long)fmin(fmax(25.0 / (1.0 - fabs(s.return_map_slope)), 600.0), 6000.0);
        ref_summary ref;
        ref_simulate(&p, REF_WALL, 0.0, cycles, 1, 1e-12, NULL, NULL, &ref);
        assert_true(ref.ok);
        assert_close(ref.force_mean_n, s.force_mean_n, 1e-6, 0);
    }
}

/* ---- stability: the simulator's return map by finite differences -------- */

typedef struct {
    int prev_mode, want_after, want_before;
    double theta, x;
    int found;
} next_boundary;

/* the first event after which the platform's mode is want_after, having
 * been want_before (skipping the start) */
static int find_boundary(void *user, const vf_sim_row *r)
{
    next_boundary *b = user;
    if (r->event == VF_EV_START) {
        b->prev_mode = r->platform_mode;
        return 0;
    }
    if (r->event != VF_EV_PLATFORM_STOP && r->event != VF_EV_PLATFORM_BREAK)
        return 0;
    if (r->platform_mode == b->want_after && b->prev_mode == b->want_before) {
        b->theta = r->theta_rad;
        b->x = r->deformation_m;
        b->found = 1;
        return 1;
    }
    b->prev_mode = r->platform_mode;
    return 0;
}

/* from rest at (theta, x), the next boundary entering phase `after` from
 * phase `before`, by the simulator */
static void next_return(const vf_params *p, double theta, double x, int before, int after,
                        double *th_out, double *x_out)
{
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = 3;
    o.tail_cycles = 1;
    o.samples_per_cycle = 0;
    o.start_theta_rad = theta;
    o.start_deformation_m = x;
    next_boundary b = {0, after, before, 0.0, 0.0, 0};
    const vf_status rc = vf_simulate(p, &o, find_boundary, &b, NULL);
    assert_true(rc == VF_OK || rc == VF_ERR_INTERRUPTED);
    assert_true(b.found);
    /* the angle relative to the start's cycle */
    *th_out = b.theta - 2.0 * PI * floor(theta / (2.0 * PI));
    *x_out = b.x;
}

/* a cycle with a stick: the map is one-dimensional in the stuck deformation */
static void check_slope_stick(const vf_params *p)
{
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, p, &opt, &s), VF_OK);
    const vf_cycle_phase *stick = &s.phase[s.nphases - 1];
    assert_int_equal(stick->mode, 0);
    const double th = stick->theta_rad, x = stick->x_m, dx = 1e-5 * x;
    double t1, xp, xm;
    next_return(p, th, x + dx, -1, 0, &t1, &xp);
    next_return(p, th, x - dx, -1, 0, &t1, &xm);
    const double fd = (xp - xm) / (2.0 * dx);
    assert_close(s.return_map_slope, fd, 1e-4, 1.0);
}

/* continuous slip: the map of (theta, x) at the reversal into a forward slip */
static void check_slope_slip(const vf_params *p)
{
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, p, &opt, &s), VF_OK);
    assert_string_equal(s.cycle_shape, "fwd-rev");
    const double th = s.phase[0].theta_rad, x = s.phase[0].x_m;
    const double dth = 1e-6, dx = 1e-6 * x;
    double M[2][2], tp, xp, tm, xm;
    next_return(p, th + dth, x, -1, 1, &tp, &xp);
    next_return(p, th - dth, x, -1, 1, &tm, &xm);
    M[0][0] = (tp - tm) / (2.0 * dth);
    M[1][0] = (xp - xm) / (2.0 * dth);
    next_return(p, th, x + dx, -1, 1, &tp, &xp);
    next_return(p, th, x - dx, -1, 1, &tm, &xm);
    M[0][1] = (tp - tm) / (2.0 * dx);
    M[1][1] = (xp - xm) / (2.0 * dx);
    const double tr = M[0][0] + M[1][1], det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    const double disc = tr * tr - 4.0 * det;
    const double lam = disc >= 0.0 ? fmax(fabs(0.5 * (tr + sqrt(disc))), fabs(0.5 * (tr - sqrt(disc))))
                                   : sqrt(fabs(det));
    assert_close(fabs(s.return_map_slope), lam, 1e-4, 1.0);
}

static void test_stability_vs_return_map(void **st)
{
    (void)st;
    const vf_params a = law(150.0, 0.01, 1050.0, 0.5, 0.4, 0.5, 0.4);
    check_slope_stick(&a);
    const vf_params b = law(2000.0, 0.02, 1150.0, 0.5, 0.3, 0.5, 0.3);
    check_slope_stick(&b);
    const vf_params c = law(150.0, 0.01, 900.0, 0.4, 0.4, 0.6, 0.6);
    check_slope_stick(&c);
    const vf_params d = law(7934.14, 0.0213199, 1236.61, 0.3, 0.3, 0.3, 0.3);
    check_slope_slip(&d);
    const vf_params e = law(5000.0, 0.01, 1200.0, 0.25, 0.25, 0.35, 0.35);
    check_slope_slip(&e);
}

/* ---- the error estimate covers the scatter of the solves ----------------- */

static void test_error_estimate(void **st)
{
    (void)st;
    /* near the onset (mu = 0.8: 1093.0 rad/s) the return map's slope is
     * within 1e-3 of 1 and x1 is ill-conditioned */
    const vf_params p = law(14.5915, 0.00423161, 1094.33, 0.8, 0.8, 0.8, 0.8);
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
    assert_true(fabs(1.0 - s.return_map_slope) < 1e-3);
    assert_true(s.x1_rel_error_est > 1e-9);
    uint64_t seed = 0x2545f4914f6cdd1dull;
    double spread = 0.0;
    for (int i = 0; i < 12; ++i) {
        vf_steady g = s, t;
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        const double e = ((double)(seed >> 11) * 0x1.0p-53 - 0.5) * 2e-3;
        g.x1_m *= 1.0 + e;
        g.x2_m *= 1.0 - 0.5 * e;
        g.x3_m *= 1.0 + 0.7 * e;
        g.theta1_rad += e;
        assert_int_equal(vf_steady_solve_from(ws, &p, &opt, &g, &t), VF_OK);
        spread = fmax(spread, fabs(t.x1_m / s.x1_m - 1.0));
        assert_true(t.x1_rel_error_est > 1e-9);
    }
    /* two solves differ by no more than both their errors */
    assert_true(spread <= 2.0 * s.x1_rel_error_est);
    /* and far from the onset the estimate is small */
    const vf_params q = law(300.0, 0.02, 1120.0, 0.5, 0.5, 0.5, 0.5);
    assert_int_equal(vf_steady_solve(ws, &q, &opt, &s), VF_OK);
    assert_true(s.x1_rel_error_est < 1e-9);
}

/* ---- continuation follows a change of shape --------------------------------- */

static void test_continuation_across_shapes(void **st)
{
    (void)st;
    /* along omega at mu = 0.3, k = 100 N/m: from the paper's shape to
     * continuous slip, each point continued from the last */
    vf_params p = law(100.0, 0.01, 1050.0, 0.3, 0.3, 0.3, 0.3);
    vf_steady prev, s;
    int have = 0, shapes = 0;
    char last[128] = "";
    for (int i = 0; i < 60; ++i) {
        p.omega_rad_s = 1050.0 + 200.0 * i / 59.0;
        const vf_status rc = have ? vf_steady_solve_from(ws, &p, &opt, &prev, &s)
                                  : vf_steady_solve(ws, &p, &opt, &s);
        if (rc != VF_OK) {
            print_error("omega = %g: %s\n", p.omega_rad_s, vf_status_str(rc));
            fail();
        }
        if (strcmp(last, s.cycle_shape) != 0) {
            ++shapes;
            snprintf(last, sizeof last, "%s", s.cycle_shape);
        }
        /* the same answer as a cold solve */
        vf_steady c;
        assert_int_equal(vf_steady_solve(ws, &p, &opt, &c), VF_OK);
        assert_string_equal(c.cycle_shape, s.cycle_shape);
        assert_close(c.force_mean_n, s.force_mean_n, 1e-9, 0);
        prev = s;
        have = 1;
    }
    assert_true(shapes >= 2);
}

/* ---- the ratchet without backward slips ---------------------------------- */

static void test_static_push(void **st)
{
    (void)st;
    /* at 800 rad/s mu_sb = 0.7 never breaks, even at the force where the
     * forward ratchet stops */
    const vf_params p = law(300.0, 0.02, 800.0, 0.3, 0.3, 0.7, 0.7);
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_ERR_STATIC_PUSH);
    assert_true(isnan(s.force_mean_n));
    const double A = vf_drive_amplitude_n(&p), W = vf_weight_n(&p);
    const double Ff = A * sqrt(1.0 + 0.09) - 0.3 * W;
    /* the simulator: the force only grows, towards F_f, with no reverse slip */
    {
        vf_sim_options o;
        vf_sim_options_default(&o);
        o.cycles = 3000;
        o.tail_cycles = 1;
        o.samples_per_cycle = 0;
        next_boundary b = {0, -1, 0, 0.0, 0.0, 0};
        vf_sim_summary sum;
        const vf_status rc = vf_simulate(&p, &o, find_boundary, &b, &sum);
        assert_int_equal(rc, VF_OK); /* never a reverse slip after a stick */
        assert_false(b.found);
        assert_true(sum.force_max_n < Ff && sum.force_max_n > 0.9 * Ff);
    }
}

/* ---- onsets under the general law ------------------------------------------ */

static double ref_drift(const vf_params *p, double w)
{
    vf_params q = *p;
    q.omega_rad_s = w;
    ref_summary r;
    ref_simulate(&q, REF_NONE, 0.0, 12, 4, 1e-12, NULL, NULL, &r);
    assert_true(r.ok);
    return r.drift_per_cycle_m;
}

static void test_onsets(void **st)
{
    (void)st;
    vf_onset on;
    /* forward friction lower: forward locomotion begins at its breakaway */
    const vf_params a = law(150.0, 0.01, 900.0, 0.4, 0.4, 0.6, 0.6);
    assert_int_equal(vf_onset_compute(&a, 0.0, &on), VF_OK);
    assert_int_equal(on.method, VF_ONSET_BREAKAWAY);
    assert_int_equal(on.locomotion_direction, 1);
    assert_close(on.omega_onset_rad_s,
                 sqrt(0.4 * 9.81 * (0.12 + 0.00042) / (2 * 0.00021 * 0.00177 * sqrt(1.16))), 1e-14, 0);
    const double scale = 2.0 * a.m_kg * a.r_m / a.M_kg;
    assert_true(ref_drift(&a, on.omega_onset_rad_s * (1.0 + 1e-2)) > 1e-12 * scale);
    assert_true(fabs(ref_drift(&a, on.omega_onset_rad_s * (1.0 - 1e-4))) <= 1e-14 * scale);
    assert_true(on.omega_c_min_backward_rad_s > on.omega_onset_rad_s);
    /* kinetic below static: it first walks backwards, forwards only higher */
    const vf_params b = law(150.0, 0.01, 900.0, 0.5, 0.4, 0.5, 0.4);
    assert_int_equal(vf_onset_compute(&b, 0.0, &on), VF_OK);
    assert_int_equal(on.locomotion_direction, -1);
    assert_int_equal(on.method, VF_ONSET_DRIFT);
    assert_true(ref_drift(&b, 0.5 * (on.omega_locomotion_rad_s + on.omega_onset_rad_s)) <
                -1e-12 * scale);
    assert_true(ref_drift(&b, on.omega_onset_rad_s * (1.0 - 1e-5)) <= 0.0);
    assert_true(ref_drift(&b, on.omega_onset_rad_s * (1.0 + 1e-5)) > 0.0);
    /* the library's free drift agrees with CVODE's, carried object included */
    const double ws_[] = {870.0, 1000.0, 1180.0};
    for (int i = 0; i < 3; ++i) {
        vf_params q = b;
        q.omega_rad_s = ws_[i];
        vf_locomotion l;
        assert_int_equal(vf_locomotion_compute(&q, 0.0, &l), VF_OK);
        assert_close(l.drift_per_cycle_m, ref_drift(&b, ws_[i]), 1e-8, scale);
        assert_close(l.speed_m_s, l.drift_per_cycle_m * ws_[i] / (2.0 * PI), 1e-15, 0);
        q.object_mass_kg = 0.004;
        q.object_mu_static = 0.35;
        q.object_mu_kinetic = 0.3;
        assert_int_equal(vf_locomotion_compute(&q, 0.004, &l), VF_OK);
        ref_summary r;
        ref_simulate(&q, REF_CARRY, 0.0, 12, 4, 1e-12, NULL, NULL, &r);
        assert_true(r.ok);
        assert_close(l.drift_per_cycle_m, r.drift_per_cycle_m, 1e-8, scale);
    }
    /* the paper's law keeps its merge onset */
    const vf_params c = law(150.0, 0.01, 900.0, 0.5, 0.5, 0.5, 0.5);
    assert_int_equal(vf_onset_compute(&c, 0.0, &on), VF_OK);
    assert_int_equal(on.method, VF_ONSET_MERGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jacobian_every_shape),
        cmocka_unit_test(test_vs_simulator),
        cmocka_unit_test(test_vs_cvode),
        cmocka_unit_test(test_stability_vs_return_map),
        cmocka_unit_test(test_error_estimate),
        cmocka_unit_test(test_continuation_across_shapes),
        cmocka_unit_test(test_static_push),
        cmocka_unit_test(test_onsets),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
