/* test_steady.c - steady state, k_c, speed for a force and flexure
 * (steady.c, steady_eqs.c, inverse.c, flexure.c; docs/model.md sections 5-7)
 * against independent evidence: the cycle the hybrid simulator settles
 * into from rest, CVODE's integration of the same model, finite
 * differences of the residuals, and roots of (22)-(27) that are not the
 * physical cycle. */
#include <stdlib.h>
#include <string.h>

#include "../solvers/lsq.h"
#include "../src/steady_eqs.h"
#include "reference/hybrid_ref.h"
#include "testutil.h"
#include "vibroforce/flexure.h"
#include "vibroforce/inverse.h"
#include "vibroforce/phase.h"
#include "vibroforce/sim.h"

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

static vf_params pt(double k, double b, double w, double mu)
{
    vf_params p;
    vf_params_default(&p);
    p.k_n_per_m = k;
    p.b_n_s_per_m = b;
    p.omega_rad_s = w;
    vf_params_set_mu(&p, mu);
    return p;
}

/* ---- exact Jacobians against central differences ----------------------- */

/* n = 6: (22)-(27); 7: with (31); 8: the k_c boundary system */
static int residuals_n(const vf_params *p, int n, const double *z, double *r, double *J)
{
    if (n == 6)
        return vf_steady_residuals6(p, z, r, J);
    if (n == 7)
        return vf_steady_residuals7(p, 0.03, p->omega_rad_s, z, r, J);
    return vf_kc_residuals8(p, 0.9 * p->k_n_per_m, 5.0, z, r, J);
}

static void check_jacobian(const vf_params *p, const double *z0, int n)
{
    double J[64], r0[8], rp[8], rm[8], z[8];
    assert_true(residuals_n(p, n, z0, r0, J));
    for (int j = 0; j < n; ++j) {
        /* the boundary's rows subtract x/L ~ 1e3 from z: a wider step keeps
         * its difference quotient above their rounding (the quotients
         * agree to 1e-9 from h = 1e-3 to 1e-5) */
        const double h = (n == 8 ? 1e-4 : 1e-6) * fmax(fabs(z0[j]), 1.0);
        memcpy(z, z0, n * sizeof z[0]);
        z[j] = z0[j] + h;
        assert_true(residuals_n(p, n, z, rp, NULL));
        z[j] = z0[j] - h;
        assert_true(residuals_n(p, n, z, rm, NULL));
        double colnorm = 0.0;
        for (int i = 0; i < n; ++i)
            colnorm = fmax(colnorm, fabs(J[i + n * j]));
        for (int i = 0; i < n; ++i) {
            const double fd = (rp[i] - rm[i]) / (2.0 * h);
            if (!(fabs(fd - J[i + n * j]) <= 1e-6 * colnorm + 1e-9)) {
                print_error("n=%d dr%d/dz%d: exact %.10g, central difference %.10g\n", n, i, j,
                            J[i + n * j], fd);
                fail();
            }
        }
    }
}

static void test_jacobians_exact(void **st)
{
    (void)st;
    /* under-, over- and near-critically damped (b^2 = 4 k M at the last
     * but one: M = 0.0388 kg), and undamped for the boundary's x1 = 0 form */
    const double cases[][4] = {{300, 0.02, 1120, 0.5}, {150, 200, 1100, 0.5},
                               {2000, 0.5, 1000, 0.3}, {49.0, 4.848, 1150, 0.8},
                               {300, 0.0, 1080, 0.45}};
    for (int c = 0; c < 5; ++c) {
        vf_params p = pt(cases[c][0], cases[c][1], cases[c][2], cases[c][3]);
        if (c == 3)
            p.b_n_s_per_m = 2.0 * sqrt(p.k_n_per_m * p.M_kg) * (1.0 + 1e-7);
        const double L = vf_steady_length_scale(&p);
        /* not at a root: the derivatives must hold everywhere; z6 (omega
         * or k ratio) 1.01 and 1.11, theta_min 5.0 */
        const double z7[7] = {1.8e-4 / L, 1.86e-4 / L, 1.79e-4 / L, 1.13, 3.9, 6.2, 1.01};
        const double z8[8] = {1.8e-4 / L, 1.86e-4 / L, 1.79e-4 / L, 1.13, 3.9, 6.2, 1.11, 5.0};
        check_jacobian(&p, z7, 6);
        check_jacobian(&p, z7, 7);
        check_jacobian(&p, z8, 8);
    }
}

/* ---- the simulator settles into the certified cycle ---------------------- */

typedef struct {
    double th[3], x[3], cur_th[2], cur_x[2];
    int stage, n;
} cycle_log;

static int log_cycle(void *user, const vf_sim_row *r)
{
    cycle_log *c = user;
    if (r->event == VF_EV_PLATFORM_BREAK && r->platform_mode == 1) {
        c->cur_th[0] = r->theta_rad;
        c->cur_x[0] = r->deformation_m;
        c->stage = 1;
    } else if (r->event == VF_EV_PLATFORM_STOP && r->platform_mode == -1 && c->stage == 1) {
        c->cur_th[1] = r->theta_rad;
        c->cur_x[1] = r->deformation_m;
        c->stage = 2;
    } else if (r->event == VF_EV_PLATFORM_STOP && r->platform_mode == 0 && c->stage == 2) {
        c->th[0] = c->cur_th[0];
        c->th[1] = c->cur_th[1];
        c->th[2] = r->theta_rad;
        c->x[0] = c->cur_x[0];
        c->x[1] = c->cur_x[1];
        c->x[2] = r->deformation_m;
        c->stage = 0;
        c->n++;
    } else if (r->event != VF_EV_SAMPLE && r->event != VF_EV_START) {
        c->stage = 0;
    }
    return 0;
}

static void check_vs_sim(double k, double b, double w, double mu, long cycles, vf_damping regime)
{
    const vf_params p = pt(k, b, w, mu);
    assert_int_equal(vf_damping_of(&p), regime);
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = cycles;
    o.tail_cycles = 1;
    o.samples_per_cycle = 0;
    cycle_log c;
    memset(&c, 0, sizeof c);
    vf_sim_summary sum;
    assert_int_equal(vf_simulate(&p, &o, log_cycle, &c, &sum), VF_OK);
    assert_true(c.n > 10);
    const double shift = 2.0 * PI * floor(c.th[0] / (2.0 * PI));
    assert_close(c.x[0], s.x1_m, 1e-7, 0);
    assert_close(c.x[1], s.x2_m, 1e-7, 0);
    assert_close(c.x[2], s.x3_m, 1e-7, 0);
    assert_close(c.th[0] - shift, s.theta1_rad, 1e-7, 1.0);
    assert_close(c.th[1] - shift, s.theta2_rad, 1e-7, 1.0);
    assert_close(c.th[2] - shift, s.theta3_rad, 1e-7, 1.0);
    /* the last cycle's exact mean force */
    assert_close(sum.force_mean_n, s.force_mean_n, 1e-7, 0);
    /* and the summary's min and max over that cycle */
    assert_close(sum.force_min_n, s.force_min_n, 1e-7, 0);
    assert_close(sum.force_max_n, s.force_max_n, 1e-7, 0);
}

static void test_vs_sim_section9(void **st)
{
    (void)st;
    check_vs_sim(300.0, 0.02, 1120.0, 0.5, 2000, VF_UNDERDAMPED);
}

static void test_vs_sim_needle(void **st)
{
    (void)st;
    check_vs_sim(150.0, 0.01, 1050.0, 0.5, 4000, VF_UNDERDAMPED);
}

static void test_vs_sim_overdamped(void **st)
{
    (void)st;
    check_vs_sim(200.0, 10.0, 1150.0, 0.5, 4000, VF_OVERDAMPED);
    /* b^2 = 49 against 4 k M = 48: 2 % above critical damping */
    check_vs_sim(100.0, 7.0, 1100.0, 0.5, 8000, VF_OVERDAMPED);
}

static void test_vs_sim_other_mu(void **st)
{
    (void)st;
    check_vs_sim(100.0, 0.01, 1000.0, 0.3, 4000, VF_UNDERDAMPED);
    check_vs_sim(100.0, 0.5, 1200.0, 0.8, 8000, VF_UNDERDAMPED);
}

static void test_vs_sim_near_kc(void **st)
{
    (void)st;
    vf_params p = pt(0.0, 0.01, 1050.0, 0.5);
    vf_kc kc;
    assert_int_equal(vf_kc_compute(ws, &p, &opt, &kc), VF_OK);
    check_vs_sim(0.97 * kc.k_c_n_per_m, 0.01, 1050.0, 0.5, 1000, VF_UNDERDAMPED);
    check_vs_sim(0.995 * kc.k_c_n_per_m, 0.01, 1050.0, 0.5, 1000, VF_UNDERDAMPED);
}

/* CVODE, sharing no code with the closed forms, settles to the same force */
static void test_vs_cvode(void **st)
{
    (void)st;
    const vf_params p = pt(300.0, 0.02, 1120.0, 0.5);
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
    ref_summary r;
    ref_simulate(&p, REF_WALL, 0.0, 2000, 10, 1e-12, NULL, NULL, &r);
    assert_true(r.ok);
    assert_close(r.force_mean_n, s.force_mean_n, 1e-7, 0);
}

/* docs/model.md section 10's point (a sanity check of the reading of the model;
 * the tests above are the independent evidence). */
static void test_section9_sanity(void **st)
{
    (void)st;
    const vf_params p = pt(300.0, 0.02, 1120.0, 0.5);
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
    assert_close(s.x1_m, 1.807468e-4, 1e-6, 0);
    assert_close(s.x2_m, 1.856802e-4, 1e-6, 0);
    assert_close(s.theta1_rad, 1.13053, 5e-6, 1.0);
    assert_close(s.theta2_rad, 3.93018, 5e-6, 1.0);
    assert_close(s.theta3_rad, 6.28177, 5e-6, 1.0);
    assert_close(s.force_mean_n, 54.79001e-3, 1e-7, 0);
    assert_true(s.residual_norm <= opt.residual_tol);
    /* eq 30 (the mean of the phase means) differs from the period mean */
    assert_true(fabs(s.force_mean_eq30_n - s.force_mean_n) > 1e-5);
}

/* ---- roots of (22)-(27) that are not the cycle --------------------------- */

static int residual_cb(void *user, const double *z, double *r, double *J)
{
    return vf_steady_residuals6((const vf_params *)user, z, r, J);
}

/* (22)-(27) have roots that are not the cycle: all three angles equal
 * (every phase of length zero, any x1), or a zero-length forward phase.
 * Ceres converges to them from naive guesses with residuals ~1e-13; the
 * certification must reject them, and the library's own guesses must not
 * land there. */
static void test_degenerate_roots_rejected(void **st)
{
    (void)st;
    const vf_params p = pt(300.0, 0.02, 1120.0, 0.5);
    const double L = vf_steady_length_scale(&p);
    const double naive[][6] = {{1e-4 / L, 1e-4 / L, 1e-4 / L, 1.0, 2.0, 3.0},
                               {1.8e-4 / L, 1.8e-4 / L, 1.8e-4 / L, 1.1, 1.2, 6.0},
                               {0, 0, 0, 0, 0, 0}};
    vf_tiny6 *t = vf_tiny6_new();
    vf_lsq_options lo = {100, 0.5e-26, 1e-15, 0.0, 1e4};
    for (int g = 0; g < 3; ++g) {
        double z[6], r[6], n2 = 0.0;
        memcpy(z, naive[g], sizeof z);
        vf_lsq_summary sum;
        vf_tiny6_solve(t, residual_cb, (void *)&p, z, &lo, &sum);
        vf_steady_residuals6(&p, z, r, NULL);
        for (int i = 0; i < 6; ++i)
            n2 += r[i] * r[i];
        assert_true(sqrt(n2) < 1e-11);                  /* a root ... */
        assert_true(fabs(z[4] - z[3]) < 1e-6);          /* ... with theta2 = theta1 */
        const double xs[3] = {z[0] * L, z[1] * L, z[2] * L}, ths[3] = {z[3], z[4], z[5]};
        vf_steady s;
        assert_int_equal(vf_steady_certify(&p, &opt, xs, ths, &s), VF_ERR_PHASE_ORDER);
    }
    vf_tiny6_free(t);
    /* the trivial family written down directly: any x1, theta1 from (23) */
    const double A = vf_drive_amplitude_n(&p), W = vf_weight_n(&p), mu = p.mu_static_forward;
    const double x1 = 1.234e-4;
    const double th1 = atan(mu) + asin((p.k_n_per_m * x1 + mu * W) / (A * sqrt(1 + mu * mu)));
    const double xs[3] = {x1, x1, x1}, ths[3] = {th1, th1, th1};
    vf_steady s;
    assert_int_equal(vf_steady_certify(&p, &opt, xs, ths, &s), VF_ERR_PHASE_ORDER);
    assert_true(s.residual_norm < 1e-12);
    /* the library's solve finds the physical cycle */
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
    assert_true(s.theta2_rad - s.theta1_rad > 2.0);
}

static void test_failure_statuses(void **st)
{
    (void)st;
    vf_steady s;
    vf_params p = pt(150.0, 0.01, 947.0, 0.5); /* the paper's Fig. 16 speed */
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_ERR_BELOW_ONSET);
    assert_true(isnan(s.force_mean_n));
    p.omega_rad_s = 1300.0;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_ERR_LIFTOFF);
    p.omega_rad_s = 1050.0;
    p.k_n_per_m = -1.0;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_ERR_INVALID_INPUT);
    /* well above k_c: detaches, and the simulator indeed bounces */
    p = pt(20000.0, 0.01, 1050.0, 0.5);
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_ERR_DETACHES);
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = 2000;
    o.tail_cycles = 100;
    o.samples_per_cycle = 0;
    vf_sim_summary sum;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &sum), VF_OK);
    assert_true(sum.tail_contacts_made > 0 && sum.force_min_n == 0.0);
    /* low friction, high speed: the platform never sticks (the simulator
     * shows forward and reverse slips back to back): not the paper's cycle,
     * but a periodic push all the same (test_cycle.c checks it against the
     * simulator) */
    p = pt(10.0, 0.01, 1200.0, 0.3);
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
    assert_string_equal(s.cycle_shape, "fwd-rev");
    /* a perturbed true root is not at tolerance */
    p = pt(300.0, 0.02, 1120.0, 0.5);
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
    const double xs[3] = {s.x1_m, s.x2_m, s.x3_m * (1 + 1e-6)};
    const double ths[3] = {s.theta1_rad, s.theta2_rad, s.theta3_rad};
    vf_steady s2;
    assert_int_equal(vf_steady_certify(&p, &opt, xs, ths, &s2), VF_ERR_NOT_CONVERGED);
    /* the same root shifted by a whole cycle is the same cycle */
    const double ths2[3] = {s.theta1_rad + 2 * PI, s.theta2_rad + 2 * PI, s.theta3_rad + 2 * PI};
    const double xs2[3] = {s.x1_m, s.x2_m, s.x3_m};
    assert_int_equal(vf_steady_certify(&p, &opt, xs2, ths2, &s2), VF_OK);
    assert_close(s2.theta1_rad, s.theta1_rad, 1e-12, 1.0);
}

/* A root the soft-spring guess converges to with heavy damping: at
 * theta2 static friction could hold, so the platform would stick there
 * instead of slipping back. Rejected as no_reverse_slip; with every guess
 * no certified cycle is found either, and the simulator indeed loses
 * contact every cycle. */
static void test_no_reverse_slip(void **st)
{
    (void)st;
    vf_params p = pt(1.0, 20.0, 978.68369851405816, 0.5);
    vf_steady_options o = opt;
    o.guesses = VF_GUESS_SOFT;
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, &p, &o, &s), VF_ERR_NO_REVERSE_SLIP);
    assert_true(s.residual_norm <= opt.residual_tol); /* a root of (22)-(27) */
    assert_true(vf_steady_solve(ws, &p, &opt, &s) != VF_OK);
    vf_sim_options so;
    vf_sim_options_default(&so);
    so.cycles = 3000;
    so.tail_cycles = 100;
    so.samples_per_cycle = 0;
    vf_sim_summary sum;
    assert_int_equal(vf_simulate(&p, &so, NULL, NULL, &sum), VF_OK);
    assert_true(sum.tail_contacts_made >= 90);
}

static void test_warm_equals_cold(void **st)
{
    (void)st;
    vf_params p = pt(150.0, 0.01, 1050.0, 0.5);
    vf_steady cold, warm, prev;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &prev), VF_OK);
    for (int i = 1; i <= 20; ++i) {
        p.k_n_per_m = 150.0 * pow(1.1, i);
        assert_int_equal(vf_steady_solve_from(ws, &p, &opt, &prev, &warm), VF_OK);
        assert_int_equal(vf_steady_solve(ws, &p, &opt, &cold), VF_OK);
        assert_close(warm.x1_m, cold.x1_m, 1e-10, 0);
        assert_close(warm.force_mean_n, cold.force_mean_n, 1e-11, 0);
        assert_true(warm.iterations <= 4); /* continuation: Gauss-Newton from a neighbour */
        prev = warm;
    }
}

/* A Monte Carlo over the friction law: every point's answer is a pure
 * function of the point, whatever the workspace solved before (the
 * canonical soft-spring tables, the onset cached or not), and a point is
 * below_onset exactly where its speed is at or below the onset. Points
 * of random direction-dependent laws, M, m, r, k, b, with speeds within
 * 4 % of their onset (both sides), solved in a fresh workspace each and
 * in one shared workspace that first had the onset of the law cached. */
static void test_random_laws_history_free(void **st)
{
    (void)st;
    uint64_t seed = 0x2545f4914f6cdd1dull;
    vf_steady_workspace *shared = vf_steady_workspace_new();
    assert_non_null(shared);
    int below = 0, ok = 0;
    for (int i = 0; i < 60; ++i) {
        vf_params p;
        vf_params_default(&p);
        p.mu_static_forward = 0.4 + 0.2 * test_uniform01(&seed);
        p.mu_kinetic_forward = p.mu_static_forward * (0.85 + 0.15 * test_uniform01(&seed));
        p.mu_static_backward = 0.4 + 0.2 * test_uniform01(&seed);
        p.mu_kinetic_backward = p.mu_static_backward * (0.85 + 0.15 * test_uniform01(&seed));
        p.M_kg *= 0.95 + 0.1 * test_uniform01(&seed);
        p.m_kg *= 0.95 + 0.1 * test_uniform01(&seed);
        p.k_n_per_m = 10.0 * pow(100.0, test_uniform01(&seed));
        p.b_n_s_per_m = 1e-3 * pow(10.0, test_uniform01(&seed));
        vf_steady_workspace *fresh = vf_steady_workspace_new();
        assert_non_null(fresh);
        const double onset = vf_steady_onset_rad_s(fresh, &p);
        vf_steady_workspace_free(fresh);
        if (!isfinite(onset))
            continue;
        p.omega_rad_s = fmin(onset * (0.96 + 0.08 * test_uniform01(&seed)),
                             0.999 * vf_omega_liftoff_rad_s(&p));
        vf_steady a, b;
        fresh = vf_steady_workspace_new();
        vf_steady_solve(fresh, &p, &opt, &a);
        vf_steady_workspace_free(fresh);
        vf_steady_onset_rad_s(shared, &p); /* this law's onset cached */
        vf_steady_solve(shared, &p, &opt, &b);
        assert_string_equal(vf_status_str(a.status), vf_status_str(b.status));
        assert_memory_equal(&a.force_mean_n, &b.force_mean_n, sizeof a.force_mean_n);
        assert_memory_equal(&a.x1_m, &b.x1_m, sizeof a.x1_m);
        assert_int_equal(a.status == VF_ERR_BELOW_ONSET, !(p.omega_rad_s > onset));
        below += a.status == VF_ERR_BELOW_ONSET;
        ok += a.status == VF_OK;
    }
    vf_steady_workspace_free(shared);
    assert_true(below >= 10 && ok >= 10); /* both sides were met */
}

/* ---- k_c ------------------------------------------------------------------ */

static void test_kc(void **st)
{
    (void)st;
    vf_params p = pt(0.0, 0.01, 1050.0, 0.5);
    vf_kc kc;
    assert_int_equal(vf_kc_compute(ws, &p, &opt, &kc), VF_OK);
    const double kcv = kc.k_c_n_per_m;
    vf_steady s;
    p.k_n_per_m = kcv * (1.0 - 1e-9);
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
    p.k_n_per_m = kcv * (1.0 + 1e-9);
    assert_true(vf_steady_solve_from(ws, &p, &opt, &kc.at_kc, &s) != VF_OK);
    /* at k_c the minimum deformation has fallen to 0 (docs/model.md section 5):
     * with damping it is the force k x + b v that touches 0 first, late in
     * the reverse slip, while x1 is a few 1e-12 m: zero on the scale of the
     * slip x2 - x1 (~4 um) */
    const double slip = kc.at_kc.x2_m - kc.at_kc.x1_m;
    assert_true(slip > 1e-6);
    assert_true(fabs(kc.at_kc.x1_m) < 1e-5 * slip);
    assert_true(fabs(kc.at_kc.force_min_n) < 1e-9 * kc.at_kc.force_mean_n);
    assert_int_equal(kc.beyond, VF_ERR_DETACHES);
    /* independent: the simulator stays attached just below, bounces above */
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = 3000;
    o.tail_cycles = 500;
    o.samples_per_cycle = 0;
    vf_sim_summary sum;
    p.k_n_per_m = 0.95 * kcv;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &sum), VF_OK);
    assert_true(sum.force_min_n > 0.0 && sum.tail_contacts_made == 0);
    assert_true(sum.tail_attached);
    p.k_n_per_m = 1.1 * kcv;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &sum), VF_OK);
    assert_true(sum.tail_contacts_made > 0);
    assert_false(sum.tail_attached); /* simulated (ok), but the push lets go */
    /* k_c grows with the speed (Fig. 11's permissible range widens) */
    p.omega_rad_s = 1150.0;
    vf_kc kc2;
    assert_int_equal(vf_kc_compute(ws, &p, &opt, &kc2), VF_OK);
    assert_true(kc2.k_c_n_per_m > kcv);
    /* none below the onset */
    p.omega_rad_s = 900.0;
    assert_int_equal(vf_kc_compute(ws, &p, &opt, &kc), VF_ERR_BELOW_ONSET);
}

/* k_c as the boundary system solves it (inverse.c), from a neighbour's
 * k_c and from scratch, against an independent definition: bisection in
 * log k, to 1e-12, on whether the full steady solve (every guess, cold)
 * certifies. Undamped (the x1 = 0 form), lightly and strongly damped, and
 * a direction-dependent friction law. At the reported k_c the contact
 * force of the reverse slip is 0 at theta_force_min_rad, to 1e-9 of the
 * mean force. */
static double kc_by_bisection(vf_params p, double lo, double hi)
{
    vf_steady s;
    p.k_n_per_m = lo;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
    p.k_n_per_m = hi;
    assert_true(vf_steady_solve(ws, &p, &opt, &s) != VF_OK);
    while (hi / lo - 1.0 > 1e-12) {
        p.k_n_per_m = sqrt(lo * hi);
        if (vf_steady_solve(ws, &p, &opt, &s) == VF_OK)
            lo = p.k_n_per_m;
        else
            hi = p.k_n_per_m;
    }
    return lo;
}

static void test_kc_boundary(void **st)
{
    (void)st;
    /* omega, b, mu_sf, mu_kf, mu_sb, mu_kb */
    const double cases[][6] = {{1050, 0.01, 0.5, 0.5, 0.5, 0.5},
                               {1150, 0.0, 0.5, 0.5, 0.5, 0.5},
                               {1100, 1.0, 0.4, 0.4, 0.4, 0.4},
                               {1180, 6.0, 0.5, 0.5, 0.5, 0.5},
                               {1150, 0.05, 0.45, 0.4, 0.55, 0.5}};
    for (int c = 0; c < 5; ++c) {
        vf_params p = pt(0.0, cases[c][1], cases[c][0] - 7.0, 0.5);
        p.mu_static_forward = cases[c][2];
        p.mu_kinetic_forward = cases[c][3];
        p.mu_static_backward = cases[c][4];
        p.mu_kinetic_backward = cases[c][5];
        vf_kc near, cold, cont;
        assert_int_equal(vf_kc_compute(ws, &p, &opt, &near), VF_OK);
        p.omega_rad_s = cases[c][0];
        assert_int_equal(vf_kc_compute(ws, &p, &opt, &cold), VF_OK);
        assert_int_equal(vf_kc_compute_from(ws, &p, &opt, &near, &cont), VF_OK);
        const double ref = kc_by_bisection(p, 0.5 * cold.k_c_n_per_m, 2.0 * cold.k_c_n_per_m);
        assert_close(cold.k_c_n_per_m, ref, 1e-9, 0);
        assert_close(cont.k_c_n_per_m, ref, 1e-9, 0);
        assert_int_equal(cont.beyond, VF_ERR_DETACHES);
        assert_string_equal(cont.at_kc.cycle_shape, "stick-fwd-rev");
        /* the tangency: F = k x + b v of the reverse slip is 0 at its
         * minimum (with damping), or x1 = 0 (without) */
        const vf_steady *a = &cont.at_kc;
        if (p.b_n_s_per_m > 0.0) {
            vf_params q = p;
            q.k_n_per_m = cont.k_c_n_per_m;
            vf_signal xr;
            vf_kinematics kin;
            assert_int_equal(vf_phase_slip(&q, -1, a->theta2_rad, a->x2_m, 0.0, &xr), VF_OK);
            const double th = cont.theta_force_min_rad;
            assert_true(th > a->theta2_rad && th < a->theta3_rad);
            vf_phase_at(&xr, q.omega_rad_s, a->theta2_rad, th, &kin);
            const double F = q.k_n_per_m * kin.x_m + q.b_n_s_per_m * kin.v_m_s;
            assert_true(fabs(F) <= 1e-9 * a->force_mean_n);
        } else {
            assert_true(isnan(cont.theta_force_min_rad));
            assert_true(fabs(a->x1_m) <= 1e-9 * (a->x2_m - a->x1_m));
        }
    }
}

/* Strong damping: past b = 11.575 N s/m at 1100 rad/s (Table I) the
 * ripple b v outgrows the mean force at every stiffness. The softest
 * tries (k < 1e-3 N/m) are ill-conditioned and undecided; the verdict of
 * the stiffer ones stands: no permissible k, not "not converged". The
 * simulator, independently, loses contact from 1e-2 to 1e4 N/m. */
static void test_kc_none_with_strong_damping(void **st)
{
    (void)st;
    vf_params p = pt(0.0, 12.0, 1100.0, 0.5);
    vf_kc kc;
    assert_int_equal(vf_kc_compute(ws, &p, &opt, &kc), VF_ERR_NO_PERMISSIBLE_K);
    assert_int_equal(kc.beyond, VF_ERR_DETACHES);
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = 2000;
    o.tail_cycles = 300;
    o.samples_per_cycle = 0;
    vf_sim_summary sum;
    for (double k = 1e-2; k <= 1e4; k *= 100.0) {
        p.k_n_per_m = k;
        assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &sum), VF_OK);
        assert_true(sum.tail_contacts_made > 0);
    }
    /* and just below the damping limit a k_c exists */
    p.b_n_s_per_m = 11.5;
    assert_int_equal(vf_kc_compute(ws, &p, &opt, &kc), VF_OK);
    assert_true(kc.k_c_n_per_m > 1000.0 && kc.k_c_n_per_m < 2000.0);
}

/* Low forward and kinetic friction under a high backward static one
 * (mu_s+ = mu_k+ = mu_k- = 0.3, mu_s- = 0.6) at 850 rad/s, k = 1000 N/m:
 * no one-cycle push; the platform settles into stick, reverse slip, stick
 * over three cycles. Independently of the solver's own simulation (which
 * starts pressed in where its runs ended), a run from rest at the wall
 * for 6000 cycles: its state at the start of each cycle repeats every 3
 * cycles (to 1e-12 of the deformation) and not every cycle, and its mean
 * force over 300 whole periods agrees with the reported one to 1e-9. */
typedef struct {
    long from, n;
    double d[900];
} sections;

static int keep_section(void *user, const vf_sim_row *r)
{
    sections *s = user;
    if (r->event == VF_EV_SAMPLE && r->cycle >= s->from && s->n < 900)
        s->d[s->n++] = r->deformation_m;
    return 0;
}

static void test_subharmonic(void **st)
{
    (void)st;
    vf_params p = pt(1000.0, 0.01, 850.0, 0.3);
    p.mu_static_backward = 0.6;
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_ERR_SUBHARMONIC);
    assert_int_equal(s.period_cycles, 3);
    assert_true(0.0 < s.force_min_n && s.force_min_n <= s.force_mean_n &&
                s.force_mean_n <= s.force_max_n);
    assert_true(isnan(s.x1_m));
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = 6000;
    o.tail_cycles = 900;
    o.samples_per_cycle = 1;
    static sections sec;
    sec.from = 5100;
    sec.n = 0;
    vf_sim_summary sum;
    assert_int_equal(vf_simulate(&p, &o, keep_section, &sec, &sum), VF_OK);
    assert_int_equal(sec.n, 900);
    assert_int_equal(sum.tail_contacts_made, 0);
    double one = 0.0, three = 0.0;
    for (long j = 3; j < sec.n; ++j) {
        one = fmax(one, fabs(sec.d[j] - sec.d[j - 1]));
        three = fmax(three, fabs(sec.d[j] - sec.d[j - 3]));
    }
    assert_true(three <= 1e-12 * fabs(sec.d[0]));
    assert_true(one > 1e-3 * fabs(sec.d[0]));
    assert_close(sum.force_mean_n, s.force_mean_n, 1e-9, 0);
    assert_close(sum.force_min_n, s.force_min_n, 1e-9, 0);
    assert_close(sum.force_max_n, s.force_max_n, 1e-9, 0);
    /* a period that does not divide the 840 cycles watched (13 at
     * 855 rad/s): its forces are over whole periods all the same, checked
     * on 65 periods of a run from rest */
    p.omega_rad_s = 855.0;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_ERR_SUBHARMONIC);
    assert_int_equal(s.period_cycles, 13);
    o.tail_cycles = 845;
    o.samples_per_cycle = 0;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &sum), VF_OK);
    assert_close(sum.force_mean_n, s.force_mean_n, 1e-9, 0);
    assert_close(sum.force_min_n, s.force_min_n, 1e-9, 0);
    assert_close(sum.force_max_n, s.force_max_n, 1e-9, 0);
}

/* A soft spring (k = 0.01 N/m at 1100 rad/s): pressed in 4.4 m, it slips
 * 4.6 um a cycle, so rounding alone puts the residual of (22)-(27) near
 * 1e-9, above residual_tol. The certification holds it to twice its
 * rounding floor instead; the error estimate says how well x1 is known.
 * Independently, the simulator started at rest at (theta1, x1) repeats
 * the cycle: its mean, min and max force agree to 1e-6. And the speed for
 * 30 mN at that stiffness exists (omega said detaches before). */
static void test_soft_spring(void **st)
{
    (void)st;
    vf_params p = pt(0.01, 0.01, 1100.0, 0.5);
    vf_steady s;
    assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
    assert_true(s.residual_norm > opt.residual_tol);
    assert_true(s.x1_rel_error_est < 1e-5);
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.cycles = 200;
    o.tail_cycles = 100;
    o.samples_per_cycle = 0;
    o.start_theta_rad = s.theta1_rad - 1e-9;
    o.start_deformation_m = s.x1_m;
    vf_sim_summary sum;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &sum), VF_OK);
    assert_int_equal(sum.tail_contacts_made, 0);
    assert_close(sum.force_mean_n, s.force_mean_n, 1e-6, 0);
    assert_close(sum.force_min_n, s.force_min_n, 1e-6, 0);
    assert_close(sum.force_max_n, s.force_max_n, 1e-6, 0);
    vf_omega_scan *scan = malloc(sizeof *scan);
    assert_non_null(scan);
    assert_int_equal(vf_omega_scan_compute(ws, &p, &opt, scan), VF_OK);
    vf_omega_result r;
    assert_int_equal(vf_omega_for_force(ws, scan, &opt, 0.03, &r), VF_OK);
    assert_close(r.state.force_mean_n, 0.03, 1e-9, 0);
    free(scan);
}

/* ---- speed for a target force (eq 31) --------------------------------------- */

static void test_omega_for_force(void **st)
{
    (void)st;
    vf_params p = pt(150.0, 0.01, 0.0, 0.5);
    static vf_omega_scan scan;
    assert_int_equal(vf_omega_scan_compute(ws, &p, &opt, &scan), VF_OK);
    const double targets[] = {0.005, 0.03, 0.1};
    for (int i = 0; i < 3; ++i) {
        vf_omega_result r;
        assert_int_equal(vf_omega_for_force(ws, &scan, &opt, targets[i], &r), VF_OK);
        /* an independent cold solve of the six conditions at that speed */
        vf_params q = p;
        q.omega_rad_s = r.omega_rad_s;
        vf_steady s;
        assert_int_equal(vf_steady_solve(ws, &q, &opt, &s), VF_OK);
        assert_close(s.force_mean_n, targets[i], 1e-9, 0);
        /* and the simulator's settled mean force */
        vf_sim_options o;
        vf_sim_options_default(&o);
        o.cycles = 6000;
        o.tail_cycles = 1;
        o.samples_per_cycle = 0;
        vf_sim_summary sum;
        assert_int_equal(vf_simulate(&q, &o, NULL, NULL, &sum), VF_OK);
        assert_close(sum.force_mean_n, targets[i], 1e-7, 0);
    }
    vf_omega_result r;
    assert_int_equal(vf_omega_for_force(ws, &scan, &opt, 0.5, &r), VF_ERR_FORCE_UNREACHABLE);
    assert_int_equal(vf_omega_for_force(ws, &scan, &opt, -1.0, &r), VF_ERR_INVALID_INPUT);
    /* k_c falls to 0 at the onset, so the smallest force a manipulator can
     * push with steadily is where k = k_c(omega): below it, it detaches */
    p.k_n_per_m = 5000.0;
    assert_int_equal(vf_omega_scan_compute(ws, &p, &opt, &scan), VF_OK);
    assert_int_equal(vf_omega_for_force(ws, &scan, &opt, 1e-4, &r), VF_ERR_DETACHES);
}

/* The speed for a force is found right up to k_c: at a speed omega0 the
 * manipulator k = f k_c(omega0) pushes F0, and asked for F0 the tool must
 * return omega0 (the mean force rises with omega), however close to k_c
 * (where the push starts between the scan's speeds). */
static void test_omega_up_to_kc(void **st)
{
    (void)st;
    const double omegas[] = {1050.0, 1150.0};
    const double fractions[] = {0.5, 0.9, 0.99, 0.999};
    for (int i = 0; i < 2; ++i) {
        vf_params p = pt(0.0, 0.01, omegas[i], 0.5);
        vf_kc kc;
        assert_int_equal(vf_kc_compute(ws, &p, &opt, &kc), VF_OK);
        for (int j = 0; j < 4; ++j) {
            p.k_n_per_m = fractions[j] * kc.k_c_n_per_m;
            p.omega_rad_s = omegas[i];
            vf_steady s;
            assert_int_equal(vf_steady_solve(ws, &p, &opt, &s), VF_OK);
            static vf_omega_scan scan;
            assert_int_equal(vf_omega_scan_compute(ws, &p, &opt, &scan), VF_OK);
            vf_omega_result r;
            const vf_status rc = vf_omega_for_force(ws, &scan, &opt, s.force_mean_n, &r);
            if (rc != VF_OK) {
                print_error("omega %g, k = %g k_c: %s\n", omegas[i], fractions[j],
                            vf_status_str(rc));
                fail();
            }
            assert_close(r.omega_rad_s, omegas[i], 1e-7, 0);
            assert_close(r.state.force_mean_n, s.force_mean_n, 1e-9, 0);
        }
    }
}

/* ---- flexure (eqs 32-35) -------------------------------------------------------- */

static void test_flexure(void **st)
{
    (void)st;
    vf_flexure f = {70e9, 0.015, 100e-6, 8e-3, NAN};
    assert_int_equal(vf_flexure_solve(&f, VF_FLEX_NONE), VF_OK);
    /* Table III: 70e9 * 8e-3 * (1e-4)^3 / (4 * 0.015^3) = 5.6e-4 / 1.35e-5 */
    assert_close(f.k_n_per_m, 5.6e-4 / 1.35e-5, 1e-15, 0);
    /* each inversion recovers the value it replaced */
    const vf_flexure ref = f;
    for (int u = VF_FLEX_E; u <= VF_FLEX_WIDTH; ++u) {
        vf_flexure g = ref;
        double *slot = u == VF_FLEX_E ? &g.E_pa : u == VF_FLEX_LENGTH ? &g.length_m
                       : u == VF_FLEX_THICKNESS ? &g.thickness_m : &g.width_m;
        const double want = *slot;
        *slot = NAN;
        assert_int_equal(vf_flexure_solve(&g, (vf_flexure_unknown)u), VF_OK);
        assert_close(*slot, want, 1e-14, 0);
    }
    /* the stress of eq 32's beam: 6 P l / (B t^2) */
    assert_close(vf_flexure_tip_stress_pa(&ref, 0.3), 6 * 0.3 * 0.015 / (8e-3 * 1e-8), 1e-15, 0);
    vf_flexure bad = {70e9, -0.015, 100e-6, 8e-3, NAN};
    assert_int_equal(vf_flexure_solve(&bad, VF_FLEX_NONE), VF_ERR_INVALID_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jacobians_exact),
        cmocka_unit_test_setup_teardown(test_random_laws_history_free, NULL, NULL),
        cmocka_unit_test(test_vs_sim_section9),
        cmocka_unit_test(test_vs_sim_needle),
        cmocka_unit_test(test_vs_sim_overdamped),
        cmocka_unit_test(test_vs_sim_other_mu),
        cmocka_unit_test(test_vs_sim_near_kc),
        cmocka_unit_test(test_vs_cvode),
        cmocka_unit_test(test_section9_sanity),
        cmocka_unit_test(test_degenerate_roots_rejected),
        cmocka_unit_test(test_failure_statuses),
        cmocka_unit_test(test_no_reverse_slip),
        cmocka_unit_test(test_warm_equals_cold),
        cmocka_unit_test(test_kc),
        cmocka_unit_test(test_kc_boundary),
        cmocka_unit_test(test_kc_none_with_strong_damping),
        cmocka_unit_test(test_subharmonic),
        cmocka_unit_test(test_soft_spring),
        cmocka_unit_test(test_omega_for_force),
        cmocka_unit_test(test_omega_up_to_kc),
        cmocka_unit_test(test_flexure),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
