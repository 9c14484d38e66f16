/* test_design.c - inverse design (design.c) against independent evidence:
 * a dense grid of certified steady states, the eq-31 speed solver, and the
 * same problem on another number of threads; the flexure it sizes (eq 35)
 * at the ends of the range of doubles, against long double. */
#include <string.h>

#include "testutil.h"
#include "vibroforce/design.h"
#include "vibroforce/flexure.h"
#include "vibroforce/inverse.h"

/* the flexure of Table III's material giving k = 150 N/m, held fixed */
static void fixed_needle(vf_design_problem *p)
{
    p->t_lo = p->t_hi = 100e-6;
    p->width_lo = p->width_hi = 8e-3;
    /* k = E B t^3 / (4 l^3) = 150  ->  l = (E B t^3 / 600)^(1/3) */
    p->len_lo = p->len_hi = cbrt(70e9 * 8e-3 * 1e-12 / 600.0);
}

/* minimise ripple over (omega, b) at k = 150 N/m for 30 mN +- 1 %: the
 * optimum must match the best point of a dense grid to its resolution */
static void test_matches_dense_grid(void **st)
{
    (void)st;
    vf_design_problem p;
    vf_design_problem_default(&p);
    fixed_needle(&p);
    p.omega_lo = 1060.0;
    p.omega_hi = 1085.0;
    p.b_lo = 1e-3;
    p.b_hi = 0.1;
    p.max_ripple = 0.5;
    p.margin = 0.2;
    p.max_deflection = 1.0;
    vf_design_result r;
    assert_int_equal(vf_design_solve(&p, &r), VF_OK);
    assert_close(r.k_n_per_m, 150.0, 1e-9, 0);
    /* the grid: omega every 0.05 rad/s, b in 41 log steps */
    vf_steady_workspace *ws = vf_steady_workspace_new();
    vf_steady_options o;
    vf_steady_options_default(&o);
    vf_params q = p.params;
    q.k_n_per_m = r.k_n_per_m;
    double best = INFINITY, bw = 0, bb = 0;
    for (int i = 0; i <= 500; ++i) {
        q.omega_rad_s = 1060.0 + 0.05 * i;
        for (int j = 0; j <= 40; ++j) {
            q.b_n_s_per_m = 1e-3 * pow(100.0, j / 40.0);
            vf_steady s;
            if (vf_steady_solve(ws, &q, &o, &s) != VF_OK)
                continue;
            if (fabs(s.force_mean_n - 0.03) <= 3e-4 && s.ripple < best) {
                best = s.ripple;
                bw = q.omega_rad_s;
                bb = q.b_n_s_per_m;
            }
        }
    }
    vf_steady_workspace_free(ws);
    assert_true(isfinite(best));
    /* at least as good as the grid, and not better than one grid step allows */
    assert_true(r.state.ripple <= best * (1.0 + 1e-9));
    assert_true(r.state.ripple >= best * (1.0 - 0.02));
    assert_close(r.omega_rad_s, bw, 0.051, 1.0);
    assert_close(log10(r.b_n_s_per_m), log10(bb), 0.051, 1.0);
    /* the force constraint is met and the result is certified */
    assert_int_equal(r.state.status, VF_OK);
    assert_true(fabs(r.state.force_mean_n - 0.03) <= 3e-4 * (1 + 1e-6));
    assert_true(r.k_n_per_m <= 0.8 * r.k_c_n_per_m);
}

/* minimise omega: the lowest speed giving F - tol, which eq 31 gives
 * independently at the design's k and b */
static void test_min_omega_matches_eq31(void **st)
{
    (void)st;
    vf_design_problem p;
    vf_design_problem_default(&p);
    fixed_needle(&p);
    p.b_lo = p.b_hi = 0.01;
    p.objective = VF_OBJ_OMEGA;
    p.max_deflection = 1.0;
    vf_design_result r;
    assert_int_equal(vf_design_solve(&p, &r), VF_OK);
    vf_steady_workspace *ws = vf_steady_workspace_new();
    vf_steady_options o;
    vf_steady_options_default(&o);
    vf_params q = p.params;
    q.k_n_per_m = r.k_n_per_m;
    q.b_n_s_per_m = 0.01;
    static vf_omega_scan scan;
    vf_omega_scan_compute(ws, &q, &o, &scan);
    vf_omega_result w;
    assert_int_equal(vf_omega_for_force(ws, &scan, &o, p.force_n - p.force_tol_n, &w), VF_OK);
    vf_steady_workspace_free(ws);
    assert_close(r.omega_rad_s, w.omega_rad_s, 1e-6, 0);
}

static void test_unreachable_force(void **st)
{
    (void)st;
    vf_design_problem p;
    vf_design_problem_default(&p);
    p.force_n = 0.5;
    p.force_tol_n = 0.005;
    vf_design_result r;
    assert_int_equal(vf_design_solve(&p, &r), VF_ERR_INFEASIBLE);
    assert_string_equal(r.violated, "force");
    /* the closest design found pushes as hard as it can: near lift-off */
    assert_true(r.state.force_mean_n > 0.1);
}

static void test_threads_do_not_matter(void **st)
{
    (void)st;
    vf_design_problem p;
    vf_design_problem_default(&p);
    vf_design_result a, b;
    p.threads = 1;
    assert_int_equal(vf_design_solve(&p, &a), VF_OK);
    p.threads = 3;
    assert_int_equal(vf_design_solve(&p, &b), VF_OK);
    /* the design itself, field by field and to the bit */
    const double *fa[] = {&a.k_n_per_m, &a.b_n_s_per_m, &a.omega_rad_s,
                          &a.thickness_m, &a.length_m, &a.width_m};
    const double *fb[] = {&b.k_n_per_m, &b.b_n_s_per_m, &b.omega_rad_s,
                          &b.thickness_m, &b.length_m, &b.width_m};
    for (int i = 0; i < 6; ++i)
        assert_memory_equal(fa[i], fb[i], sizeof(double));
    assert_true(a.state.ripple == b.state.ripple && a.evaluations == b.evaluations);
    /* every constraint holds at the default design */
    for (int i = 0; i < VF_DESIGN_NCONS; ++i)
        assert_true(a.constraint[i] <= 1e-9);
    assert_true(a.safety_factor >= p.safety);
    assert_true(a.deflection_m <= p.max_deflection * a.length_m * (1 + 1e-6));
    assert_true(a.state.ripple <= p.max_ripple);
}

/* The flexure the design sizes (eq 35) where doubles run out: where the
 * formula as written over- or underflows on the way but the result is a
 * normal double, the result is still right (against long double, whose
 * exponent range holds every intermediate here); where the result itself
 * is beyond the range of doubles, every solve direction refuses with NaN
 * in the field, never inf or 0 (flexure --E 1e300 --length 1e-300
 * --thickness 1 --width 1 printed inf). */
static void test_flexure_extremes(void **st)
{
    (void)st;
    /* {E, l, t, B}: E B t^3 overflows, or l^3 underflows, k is fine */
    const double cases[][4] = {{1e300, 1e100, 1e100, 1.0}, {1e-10, 1e-110, 1e-110, 1.0},
                               {70e9, 1e-120, 1e-120, 8e-3}, {1e200, 1e90, 1e90, 1e-150}};
    for (int c = 0; c < 4; ++c) {
        const double E = cases[c][0], l = cases[c][1], t = cases[c][2], B = cases[c][3];
        const long double kref = (long double)E * B * t * t * t / (4.0L * l * l * l);
        vf_flexure f = {E, l, t, B, NAN};
        assert_int_equal(vf_flexure_solve(&f, VF_FLEX_NONE), VF_OK);
        assert_close(f.k_n_per_m, (double)kref, 4e-16, 0);
        /* each inversion recovers the value it replaced */
        const vf_flexure ref = f;
        for (int u = VF_FLEX_E; u <= VF_FLEX_WIDTH; ++u) {
            vf_flexure g = ref;
            double *field = u == VF_FLEX_E ? &g.E_pa
                            : u == VF_FLEX_LENGTH ? &g.length_m
                            : u == VF_FLEX_THICKNESS ? &g.thickness_m : &g.width_m;
            const double want = *field;
            *field = NAN;
            assert_int_equal(vf_flexure_solve(&g, (vf_flexure_unknown)u), VF_OK);
            assert_close(*field, want, 1e-15, 0);
        }
    }
    /* results beyond the range of doubles: k = 2.5e599, 2.5e-601 */
    vf_flexure f = {1e300, 1e-300, 1.0, 1.0, NAN};
    assert_int_equal(vf_flexure_solve(&f, VF_FLEX_NONE), VF_ERR_INVALID_INPUT);
    assert_true(isnan(f.k_n_per_m));
    f = (vf_flexure){1e-300, 1e300, 1.0, 1.0, NAN};
    assert_int_equal(vf_flexure_solve(&f, VF_FLEX_NONE), VF_ERR_INVALID_INPUT);
    assert_true(isnan(f.k_n_per_m));
    /* and each inversion: E = 4e600, l = cbrt(2.5e899), t = cbrt(4e-900), B = 4e900 */
    f = (vf_flexure){NAN, 1e300, 1e-100, 1.0, 1.0};
    assert_int_equal(vf_flexure_solve(&f, VF_FLEX_E), VF_ERR_INVALID_INPUT);
    assert_true(isnan(f.E_pa));
    f = (vf_flexure){1e300, NAN, 1e300, 1e300, 1e-1};
    assert_int_equal(vf_flexure_solve(&f, VF_FLEX_LENGTH), VF_ERR_INVALID_INPUT);
    assert_true(isnan(f.length_m));
    f = (vf_flexure){1e300, 1e-300, NAN, 1e300, 1e-1};
    assert_int_equal(vf_flexure_solve(&f, VF_FLEX_THICKNESS), VF_ERR_INVALID_INPUT);
    assert_true(isnan(f.thickness_m));
    f = (vf_flexure){1e-300, 1e300, 1e-1, NAN, 1.0};
    assert_int_equal(vf_flexure_solve(&f, VF_FLEX_WIDTH), VF_ERR_INVALID_INPUT);
    assert_true(isnan(f.width_m));
    /* the tip stress: 6 P l / (B t^2) = 6e600 is refused by its caller
     * (not normal), 6e-300 with B t^2 = 1e-301 underflowing on the way is
     * right */
    f = (vf_flexure){70e9, 1e300, 1.0, 1.0, 1.0};
    assert_false(isfinite(vf_flexure_tip_stress_pa(&f, 1e300)));
    f = (vf_flexure){70e9, 1e-300, 1e-160, 1e19, 1.0};
    const long double sref = 6.0L * (long double)0.1 * (long double)f.length_m /
                             ((long double)f.width_m * f.thickness_m * f.thickness_m);
    assert_close(vf_flexure_tip_stress_pa(&f, 0.1), (double)sref, 4e-16, 0);
}

static void test_bad_problems(void **st)
{
    (void)st;
    vf_design_problem p;
    vf_error e;
    vf_design_problem_default(&p);
    p.margin = 1.0;
    assert_int_equal(vf_design_check(&p, &e), VF_ERR_INVALID_INPUT);
    assert_string_equal(e.name, "margin");
    assert_int_equal(e.kind, VF_INPUT_DESIGN);
    vf_design_problem_default(&p);
    p.b_lo = 0.2;
    assert_int_equal(vf_design_check(&p, &e), VF_ERR_INVALID_INPUT);
    assert_string_equal(e.name, "b-range");
    assert_int_equal(e.kind, VF_INPUT_DESIGN);
    vf_design_problem_default(&p);
    p.force_tol_n = -1e-3;
    assert_int_equal(vf_design_check(&p, &e), VF_ERR_INVALID_INPUT);
    assert_string_equal(e.name, "force-tol");
    assert_int_equal(e.kind, VF_INPUT_DESIGN);
    vf_design_problem_default(&p);
    p.omega_lo = 1000;
    p.omega_hi = 1300;
    assert_int_equal(vf_design_check(&p, &e), VF_ERR_INVALID_INPUT);
    assert_string_equal(e.name, "omega-range");
    assert_int_equal(e.kind, VF_INPUT_DESIGN);
    vf_objective ob;
    assert_int_equal(vf_objective_parse("cost", &ob), VF_ERR_INVALID_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matches_dense_grid),
        cmocka_unit_test(test_min_omega_matches_eq31),
        cmocka_unit_test(test_unreachable_force),
        cmocka_unit_test(test_threads_do_not_matter),
        cmocka_unit_test(test_bad_problems),
        cmocka_unit_test(test_flexure_extremes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
