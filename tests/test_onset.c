/* test_onset.c - eqs 6 and 7, lift-off and the locomotion onset
 * (onset.c, docs/model.md section 2) against independent evidence: eq 6
 * minimised numerically, CVODE integration of the free slip, and the exact
 * scaling of every critical speed with sqrt(W_eff / 2 m r); the bounded
 * verdict of vf_onset_above against the full search. */
#include <string.h>

#include "../src/internal.h"
#include "reference/hybrid_ref.h"
#include "testutil.h"
#include "vibroforce/locomotion.h"
#include "vibroforce/onset.h"

#define PI 3.14159265358979323846

static vf_params table1(void)
{
    vf_params p;
    vf_params_default(&p);
    return p;
}

/* eq 7 is the minimum of eq 6, and sits at pi/2 + atan(mu). */
static void test_eq7_is_min_of_eq6(void **st)
{
    (void)st;
    const double mus[] = {0.2, 0.5, 1.3};
    for (int c = 0; c < 3; ++c) {
        vf_params p = table1();
        vf_params_set_mu(&p, mus[c]);
        const double MO = 0.0035;
        double best = INFINITY, thbest = 0;
        for (int i = 1; i < 200000; ++i) {
            const double th = PI * 2.0 * i / 200000.0, w = vf_omega_c_rad_s(&p, MO, th);
            if (!isnan(w) && w < best) {
                best = w;
                thbest = th;
            }
        }
        assert_close(vf_omega_c_min_rad_s(&p, MO), best, 1e-9, 0);
        assert_close(thbest, 0.5 * PI + atan(p.mu_static_forward), 1e-4, 1.0);
        vf_onset on;
        assert_int_equal(vf_onset_compute(&p, MO, &on), VF_OK);
        assert_close(on.theta_c_min_rad, 0.5 * PI + atan(p.mu_static_forward), 1e-15, 1.0);
    }
}

/* The onset as defined (forward slip ends exactly on the reverse-slip
 * threshold) checked with CVODE: the reverse margin at the slip end changes
 * sign across omega_onset (1 -/+ 1e-8) and is ~0 at it. */
static double margin(double rho, double mu)
{
    const double R = rho * sqrt(1.0 + mu * mu);
    const double ths = atan(mu) + asin(mu / R);
    const double the = ref_free_slip_end(rho, mu, ths, 1e-13);
    return rho * (sin(the) + mu * cos(the)) + mu;
}

static void test_onset_vs_cvode(void **st)
{
    (void)st;
    const double mus[] = {0.5, 0.3, 0.8};
    const double MOs[] = {0.0, 0.0, 0.002};
    for (int c = 0; c < 3; ++c) {
        vf_params p = table1();
        vf_params_set_mu(&p, mus[c]);
        vf_onset on;
        assert_int_equal(vf_onset_compute(&p, MOs[c], &on), VF_OK);
        const double rho = on.drive_ratio_onset;
        assert_true(margin(rho * (1.0 - 1e-8), p.mu_static_forward) > 0.0);
        assert_true(margin(rho * (1.0 + 1e-8), p.mu_static_forward) < 0.0);
        assert_close(margin(rho, p.mu_static_forward), 0.0, 1e-9, 1.0);
        /* and omega from rho */
        const double Weff = (p.M_kg + MOs[c] + 2.0 * p.m_kg) * p.g_m_s2;
        assert_close(on.omega_onset_rad_s, sqrt(rho * Weff / (2.0 * p.m_kg * p.r_m)), 1e-15, 0);
        assert_true(on.omega_c_min_rad_s < on.omega_onset_rad_s);
        assert_true(on.omega_onset_rad_s < on.omega_liftoff_rad_s);
    }
}

/* Every critical speed scales exactly as sqrt((M + M_O + 2m) g / (2 m r)):
 * doubling M + M_O + 2m scales omega_onset by sqrt(2) (the slip angles
 * depend on A / W_eff only). */
static void test_onset_scaling(void **st)
{
    (void)st;
    vf_params p = table1();
    vf_onset a, b;
    assert_int_equal(vf_onset_compute(&p, 0.0, &a), VF_OK);
    vf_params q = p;
    q.r_m = p.r_m / 2.0;
    q.M_kg = 2.0 * p.M_kg + 2.0 * p.m_kg; /* W_eff doubles with m fixed */
    q.m_kg = p.m_kg;
    const double scale = sqrt((q.M_kg + 2.0 * q.m_kg) / (p.M_kg + 2.0 * p.m_kg) * 2.0);
    assert_int_equal(vf_onset_compute(&q, 0.0, &b), VF_OK);
    assert_close(b.omega_onset_rad_s, a.omega_onset_rad_s * scale, 1e-10, 0);
    assert_close(b.omega_c_min_rad_s, a.omega_c_min_rad_s * scale, 1e-14, 0);
    assert_close(b.drive_ratio_onset, a.drive_ratio_onset, 1e-10, 0);
}

static void test_liftoff_and_heavy_object(void **st)
{
    (void)st;
    vf_params p = table1();
    vf_onset on;
    assert_int_equal(vf_onset_compute(&p, 0.0, &on), VF_OK);
    assert_close(on.omega_liftoff_rad_s, sqrt((0.12 + 0.00042) * 9.81 / (2 * 0.00021 * 0.00177)), 1e-15, 0);
    /* an object so heavy that locomotion would need the platform to hop */
    assert_int_equal(vf_onset_compute(&p, 0.2, &on), VF_ERR_NO_LOCOMOTION);
    assert_true(isnan(on.omega_onset_rad_s));
    /* omega_c_min (Fig. 5) grows with the object's mass */
    double prev = 0.0;
    for (int i = 0; i <= 10; ++i) {
        const double w = vf_omega_c_min_rad_s(&p, 0.01 * i);
        assert_true(w > prev);
        prev = w;
    }
    vf_params_set_mu(&p, 0.0);
    assert_int_equal(vf_onset_compute(&p, 0.0, &on), VF_ERR_INVALID_INPUT);
}

/* Equal platform coefficients, an object with less friction: both
 * breakaways are at omega_c_min, but the slips mirror each other there and
 * the first drift comes far above. omega_locomotion is that drift's start
 * (checked by the free platform's periodic motion on either side), not the
 * breakaway with "no direction". */
static void test_locomotion_above_breakaway(void **st)
{
    (void)st;
    vf_params p = table1();
    p.object_mu_static = p.object_mu_kinetic = 0.2;
    const double MO = 0.01;
    vf_onset on;
    assert_int_equal(vf_onset_compute(&p, MO, &on), VF_OK);
    assert_true(on.omega_c_min_rad_s == on.omega_c_min_backward_rad_s);
    assert_int_equal(on.locomotion_direction, 1);
    assert_true(on.omega_locomotion_rad_s > 1.1 * on.omega_c_min_rad_s);
    assert_close(on.omega_onset_rad_s, on.omega_locomotion_rad_s, 1e-12, 0);
    vf_locomotion l;
    p.omega_rad_s = on.omega_locomotion_rad_s * 0.999;
    assert_int_equal(vf_locomotion_compute(&p, MO, &l), VF_OK);
    assert_int_equal(l.direction, 0);
    p.omega_rad_s = on.omega_locomotion_rad_s * 1.001;
    assert_int_equal(vf_locomotion_compute(&p, MO, &l), VF_OK);
    assert_int_equal(l.direction, 1);
}

/* vf_onset_above stops its search once the verdict is known: it must give
 * the verdict of the full search, omega > omega_onset, at every speed, on
 * both sides and inside the interval where the drift turns positive, for
 * each way the onset is found, and the full onset where it refines it. */
static void test_onset_above_is_the_full_verdict(void **st)
{
    (void)st;
    const double laws[][4] = {
        {0.55, 0.5, 0.47, 0.42},  /* backward breaks first: the drift search */
        {0.5, 0.45, 0.5, 0.45},   /* equal breakaways, kinetic below static */
        {0.5, 0.5, 0.5, 0.5},     /* the paper's: the slips merge */
        {0.4, 0.4, 0.6, 0.6},     /* forward breaks first: eq 7 */
    };
    const vf_onset_method want[] = {VF_ONSET_DRIFT, VF_ONSET_DRIFT, VF_ONSET_MERGE,
                                    VF_ONSET_BREAKAWAY};
    const double rel[] = {-0.3, -0.1, -0.02, -3e-3, -1e-4, -1e-8, 0.0, 1e-8, 1e-4, 3e-3,
                          0.02, 0.1};
    for (size_t l = 0; l < sizeof laws / sizeof laws[0]; ++l) {
        vf_params p = table1();
        p.mu_static_forward = laws[l][0];
        p.mu_kinetic_forward = laws[l][1];
        p.mu_static_backward = laws[l][2];
        p.mu_kinetic_backward = laws[l][3];
        vf_onset full;
        assert_int_equal(vf_onset_compute(&p, 0.0, &full), VF_OK);
        assert_int_equal(full.method, want[l]);
        const double w0 = full.omega_onset_rad_s;
        int refined = 0;
        for (size_t i = 0; i < sizeof rel / sizeof rel[0]; ++i) {
            const double w = w0 * (1.0 + rel[i]);
            vf_onset on;
            int above = -1;
            assert_int_equal(vf_onset_above(&p, 0.0, w, &above, &on), VF_OK);
            if (above != (w > w0)) {
                print_error("law %zu, omega = onset (1 %+g): above = %d\n", l, rel[i], above);
                fail();
            }
            if (!isnan(on.omega_onset_rad_s)) {
                assert_true(on.omega_onset_rad_s == w0);
                refined++;
            }
        }
        /* the search stops short: the speeds far from the onset are decided
         * without refining it (eq 7 and the paper's law are cheap anyway) */
        if (want[l] == VF_ONSET_DRIFT && l == 0)
            assert_true(refined < (int)(sizeof rel / sizeof rel[0]));
    }
}

static void test_params_validation(void **st)
{
    (void)st;
    vf_params p = table1();
    vf_error msg;
    assert_int_equal(vf_params_validate(&p, VF_PARAM_ALL, &msg), VF_OK);
    struct {
        double *field;
        double value;
        vf_param_field expect;
    } cases[] = {
        {&p.M_kg, -0.1, VF_PARAM_M},          {&p.m_kg, 0.0, VF_PARAM_m},
        {&p.r_m, -1e-3, VF_PARAM_r},          {&p.mu_static_forward, NAN, VF_PARAM_MU_SF},
        {&p.mu_static_forward, -0.1, VF_PARAM_MU_SF}, {&p.g_m_s2, INFINITY, VF_PARAM_g},
        {&p.mu_kinetic_backward, -0.1, VF_PARAM_MU_KB},
        {&p.mu_kinetic_forward, 0.6, VF_PARAM_MU_KF}, /* above mu_static_forward = 0.5 */
        {&p.mu_static_backward, 0.3, VF_PARAM_MU_KB}, /* kinetic 0.5 now above it */
        {&p.object_mu_kinetic, 0.7, VF_PARAM_OBJECT_MU_K},
        {&p.object_mu_static, NAN, VF_PARAM_OBJECT_MU_S},
        {&p.k_n_per_m, 0.0, VF_PARAM_k},      {&p.b_n_s_per_m, -1.0, VF_PARAM_b},
        {&p.object_mass_kg, -1e-3, VF_PARAM_OBJECT_MASS}, {&p.omega_rad_s, 0.0, VF_PARAM_OMEGA},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        vf_params_default(&p);
        *cases[i].field = cases[i].value;
        assert_int_equal(vf_params_validate(&p, VF_PARAM_ALL, &msg),
                         VF_ERR_INVALID_INPUT);
        assert_int_equal(msg.id, cases[i].expect);
        assert_int_equal(msg.kind, VF_INPUT_PARAM);
        assert_string_equal(msg.name, vf_param_name(cases[i].expect));
    }
    /* each field valid, their products not doubles: the lift-off speed
     * overflows, W = (M + 2 m) g overflows, 2 m r underflows; the field
     * named is the one furthest from Table I */
    struct {
        double M, m, r, g;
        vf_param_field expect;
        const char *says;
    } derived[] = {
        {0.4, 0.0115, 5e-4, 1e308, VF_PARAM_g, "lift-off"},
        {1e308, 0.0115, 5e-4, 9.81, VF_PARAM_M, "weight"},
        {0.4, 1e-320, 5e-4, 9.81, VF_PARAM_m, "2 m r"},
        {0.4, 0.0115, 1e-310, 9.81, VF_PARAM_r, "2 m r"},
        {1e300, 0.0115, 1e-300, 9.81, VF_PARAM_M, "lift-off"},
    };
    for (size_t i = 0; i < sizeof derived / sizeof derived[0]; ++i) {
        vf_params_default(&p);
        p.M_kg = derived[i].M;
        p.m_kg = derived[i].m;
        p.r_m = derived[i].r;
        p.g_m_s2 = derived[i].g;
        assert_int_equal(vf_params_validate(&p, VF_PARAM_ALL, &msg),
                         VF_ERR_INVALID_INPUT);
        assert_int_equal(msg.id, derived[i].expect);
        assert_non_null(strstr(msg.message, derived[i].says));
    }
    vf_params_default(&p);
    const double lift = vf_omega_liftoff_rad_s(&p);
    p.omega_rad_s = lift;
    assert_int_equal(vf_params_validate(&p, VF_PARAM_ALL, &msg), VF_ERR_LIFTOFF);
    assert_int_equal(msg.id, VF_PARAM_OMEGA);
    assert_non_null(strstr(msg.message, "lift-off"));
    p.omega_rad_s = lift * (1.0 - 1e-12);
    assert_int_equal(vf_params_validate(&p, VF_PARAM_ALL, &msg), VF_OK);
    /* a field outside the mask is not checked */
    p.k_n_per_m = -1.0;
    assert_int_equal(vf_params_validate(&p, VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_k), &msg),
                     VF_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eq7_is_min_of_eq6),
        cmocka_unit_test(test_onset_vs_cvode),
        cmocka_unit_test(test_onset_scaling),
        cmocka_unit_test(test_liftoff_and_heavy_object),
        cmocka_unit_test(test_locomotion_above_breakaway),
        cmocka_unit_test(test_onset_above_is_the_full_verdict),
        cmocka_unit_test(test_params_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
