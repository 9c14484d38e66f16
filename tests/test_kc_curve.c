/* test_kc_curve.c - the traced boundary k_c(omega), k_c(b) (kc_curve.c;
 * docs/model.md section 5) against independent evidence: vf_kc's own
 * search for the largest certified k at the same speed or damping, and
 * certified or detaching steady solves on either side of the events the
 * trace names (onset, k_c_zero, fold). */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vibroforce/inverse.h"
#include "vibroforce/kc_curve.h"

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

typedef struct {
    vf_kc_point pt[400];
    int n;
} points;

static int keep(void *user, const vf_kc_point *pt)
{
    points *ps = user;
    if (ps->n >= 400)
        return 1;
    ps->pt[ps->n++] = *pt;
    return 0;
}

static double x_of(const vf_kc_point *pt, int along_b)
{
    return along_b ? pt->b_n_s_per_m : pt->omega_rad_s;
}

/* |d ln k_c / d ln x| at point i from its neighbours: how much a
 * rounding-level error in x moves k_c at fixed x */
static double elasticity(const points *ps, int i, int along_b)
{
    const int a = i > 0 ? i - 1 : i, b = i + 1 < ps->n ? i + 1 : i;
    const double xa = x_of(&ps->pt[a], along_b), xb = x_of(&ps->pt[b], along_b);
    if (!(xa > 0.0 && xb > xa))
        return 0.0;
    return fabs(log(ps->pt[b].k_c_n_per_m / ps->pt[a].k_c_n_per_m) / log(xb / xa));
}

/* Every certified point (at speeds of at least w_min) against vf_kc at the
 * same (omega, b), to 1e-8 relative, where k_c(x) is well posed: its
 * elasticity |d ln k_c / d ln x| at most 1e3. Where the curve is steeper
 * (close to where k_c falls to 0, k_c halves within 1e-5 of x) k_c at a
 * fixed x is ill-conditioned: vf_kc's bracket in k sees a margin that
 * hardly changes with k there, and the two certified values agree only
 * to about 1e-12 times the elasticity. Returns how many were compared. */
static int check_against_kc(const vf_params *p0, const points *ps, int along_b, double w_min)
{
    int compared = 0;
    for (int i = 0; i < ps->n; ++i) {
        const vf_kc_point *pt = &ps->pt[i];
        if (pt->status != VF_OK || isinf(pt->k_c_n_per_m) || pt->omega_rad_s < w_min ||
            elasticity(ps, i, along_b) > 1e3)
            continue;
        vf_params p = *p0;
        p.omega_rad_s = pt->omega_rad_s;
        p.b_n_s_per_m = pt->b_n_s_per_m;
        vf_kc kc;
        assert_int_equal(vf_kc_compute(ws, &p, &opt, &kc), VF_OK);
        assert_close(pt->k_c_n_per_m, kc.k_c_n_per_m, 1e-8, 0);
        /* and the point is a certified push with the contact just closing */
        assert_int_equal(pt->at_kc.status, VF_OK);
        assert_true(pt->at_kc.force_min_n >= 0.0);
        assert_true(pt->at_kc.force_min_n < 1e-6 * pt->at_kc.force_mean_n);
        compared++;
    }
    return compared;
}

/* k_c(omega) at b = 0.01 from below the onset: it starts where k_c falls
 * to 0, rises through every decade and ends at HI. */
static void test_along_omega(void **st)
{
    (void)st;
    vf_params p;
    vf_params_default(&p);
    p.b_n_s_per_m = 0.01;
    const double onset = vf_steady_onset_rad_s(ws, &p);
    static points ps;
    ps.n = 0;
    assert_int_equal(vf_kc_curve(ws, &p, &opt, VF_KC_ALONG_OMEGA, 900.0, 1200.0, keep, &ps),
                     VF_OK);
    assert_true(ps.n > 10);
    assert_int_equal(ps.pt[0].event, VF_KC_EV_ONSET);
    assert_int_equal(ps.pt[ps.n - 1].event, VF_KC_EV_END);
    assert_true(ps.pt[ps.n - 1].omega_rad_s == 1200.0);
    /* the push onset lies above the locomotion onset: with b > 0 the
     * damper's force during the slips opens the contact of a soft spring */
    const double w0 = ps.pt[0].omega_rad_s;
    assert_true(w0 > onset && w0 < onset + 5.0);
    assert_true(ps.pt[0].k_c_n_per_m < 1.0);
    for (int i = 1; i < ps.n; ++i) {
        assert_true(ps.pt[i].omega_rad_s > ps.pt[i - 1].omega_rad_s);
        assert_true(ps.pt[i].k_c_n_per_m > ps.pt[i - 1].k_c_n_per_m);
        assert_true(ps.pt[i].step > 0.0 || ps.pt[i].event == VF_KC_EV_END);
    }
    /* a point every 0.05 in normalised arclength or closer: the figure
     * is smooth */
    assert_true(check_against_kc(&p, &ps, 0, 0.0) >= 20);
    /* just below the start no k stays attached (or it cannot be decided,
     * as the first point's status says) */
    vf_params q = p;
    q.omega_rad_s = w0 - 1e-3;
    vf_kc kc;
    assert_int_not_equal(vf_kc_compute(ws, &q, &opt, &kc), VF_OK);
}

/* k_c(b) at 1100 rad/s: it falls with b and reaches 0 where the damper's
 * force alone opens the contact. */
static void test_along_b(void **st)
{
    (void)st;
    vf_params p;
    vf_params_default(&p);
    p.omega_rad_s = 1100.0;
    static points ps;
    ps.n = 0;
    assert_int_equal(vf_kc_curve(ws, &p, &opt, VF_KC_ALONG_B, 0.0, 30.0, keep, &ps), VF_OK);
    assert_true(ps.n > 10);
    assert_int_equal(ps.pt[0].event, VF_KC_EV_START);
    assert_true(ps.pt[0].b_n_s_per_m == 0.0);
    assert_int_equal(ps.pt[ps.n - 1].event, VF_KC_EV_ZERO);
    const double bz = ps.pt[ps.n - 1].b_n_s_per_m;
    assert_true(bz > 1.0 && bz < 30.0);
    for (int i = 1; i < ps.n; ++i) {
        assert_true(ps.pt[i].b_n_s_per_m >= ps.pt[i - 1].b_n_s_per_m);
        assert_true(ps.pt[i].k_c_n_per_m < ps.pt[i - 1].k_c_n_per_m);
        assert_true(ps.pt[i].omega_rad_s == 1100.0);
    }
    assert_true(check_against_kc(&p, &ps, 1, 0.0) >= 15);
    /* a little past the zero, stiff or soft, the contact opens */
    vf_params q = p;
    q.b_n_s_per_m = bz * (1.0 + 1e-4);
    vf_kc kc;
    assert_int_not_equal(vf_kc_compute(ws, &q, &opt, &kc), VF_OK);
    for (double k = 1e-2; k < 1e5; k *= 10.0) {
        q.k_n_per_m = k;
        vf_steady s;
        assert_int_not_equal(vf_steady_solve(ws, &q, &opt, &s), VF_OK);
    }
    /* a range of decades from 0 is stepped evenly in ln(1 + b / 1e-3): it
     * finds the same zero (the linear steps of 5000 N s/m stepped over it) */
    static points wide;
    wide.n = 0;
    assert_int_equal(vf_kc_curve(ws, &p, &opt, VF_KC_ALONG_B, 0.0, 1e5, keep, &wide), VF_OK);
    assert_true(wide.n > 10);
    assert_int_equal(wide.pt[wide.n - 1].event, VF_KC_EV_ZERO);
    assert_true(fabs(wide.pt[wide.n - 1].b_n_s_per_m / bz - 1.0) < 1e-5);
    assert_true(check_against_kc(&p, &wide, 1, 0.0) >= 15);
}

/* With backward friction higher than forward the stick-fwd-stick-rev
 * cycle at k_c has a band of detaching k above it that closes near
 * 850 rad/s: the trace names the fold and the cycle-shape change. */
static void test_fold_and_shape(void **st)
{
    (void)st;
    vf_params p;
    vf_params_default(&p);
    p.b_n_s_per_m = 0.01;
    p.mu_static_forward = p.mu_kinetic_forward = 0.4;
    p.mu_static_backward = p.mu_kinetic_backward = 0.6;
    static points ps;
    ps.n = 0;
    assert_int_equal(vf_kc_curve(ws, &p, &opt, VF_KC_ALONG_OMEGA, 800.0, 1000.0, keep, &ps),
                     VF_OK);
    int fold = -1, shape = -1;
    for (int i = 0; i < ps.n; ++i) {
        if (ps.pt[i].event == VF_KC_EV_FOLD)
            fold = i;
        if (ps.pt[i].event == VF_KC_EV_SHAPE)
            shape = i;
    }
    assert_true(fold >= 0);
    assert_true(shape > fold);
    /* the flag is on the first point of the new shape in order of omega:
     * it differs from the point before it and agrees with the one after */
    assert_true(strcmp(ps.pt[shape].at_kc.cycle_shape, ps.pt[shape - 1].at_kc.cycle_shape) != 0);
    if (shape + 1 < ps.n)
        assert_string_equal(ps.pt[shape].at_kc.cycle_shape, ps.pt[shape + 1].at_kc.cycle_shape);
    /* a step past the fold, the band: certified below the curve, detaching
     * just above it, certified again well above */
    const vf_kc_point *f1 = &ps.pt[fold + 1];
    vf_params q = p;
    q.omega_rad_s = f1->omega_rad_s;
    vf_steady s;
    q.k_n_per_m = f1->k_c_n_per_m * (1.0 - 1e-6);
    assert_int_equal(vf_steady_solve(ws, &q, &opt, &s), VF_OK);
    q.k_n_per_m = f1->k_c_n_per_m * 1.05;
    assert_int_equal(vf_steady_solve(ws, &q, &opt, &s), VF_ERR_DETACHES);
    q.k_n_per_m = 1e7;
    assert_int_equal(vf_steady_solve(ws, &q, &opt, &s), VF_OK);
    /* near the fold vf_kc's march up in k can step over the thin band and
     * report the certified k above it (a k inside the band detaches, as
     * just shown); away from it the two agree */
    assert_true(check_against_kc(&p, &ps, 0, 880.0) >= 5);
}

static void test_bad_input(void **st)
{
    (void)st;
    vf_params p;
    vf_params_default(&p);
    p.b_n_s_per_m = 0.01;
    const double lift = vf_omega_liftoff_rad_s(&p);
    assert_int_equal(vf_kc_curve(ws, &p, &opt, VF_KC_ALONG_OMEGA, 1100.0, 1000.0, NULL, NULL),
                     VF_ERR_INVALID_INPUT);
    assert_int_equal(vf_kc_curve(ws, &p, &opt, VF_KC_ALONG_OMEGA, 1000.0, lift, NULL, NULL),
                     VF_ERR_LIFTOFF);
    assert_int_equal(vf_kc_curve(ws, &p, &opt, VF_KC_ALONG_OMEGA, 900.0, 950.0, NULL, NULL),
                     VF_ERR_BELOW_ONSET);
    assert_int_equal(vf_kc_curve(ws, &p, &opt, VF_KC_ALONG_OMEGA, NAN, 1000.0, NULL, NULL),
                     VF_ERR_INVALID_INPUT);
    assert_int_equal(vf_kc_curve(ws, &p, &opt, VF_KC_ALONG_B, -1.0, 1.0, NULL, NULL),
                     VF_ERR_INVALID_INPUT);
    /* a callback that stops the trace */
    static points ps;
    ps.n = 399;
    assert_int_equal(vf_kc_curve(ws, &p, &opt, VF_KC_ALONG_OMEGA, 1000.0, 1100.0, keep, &ps),
                     VF_ERR_INTERRUPTED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_along_omega),
        cmocka_unit_test(test_along_b),
        cmocka_unit_test(test_fold_and_shape),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
