/* test_design.c - inverse design (design.c) against independent evidence:
 * a dense grid of certified steady states, the eq-31 speed solver, and the
 * same problem on another number of threads. */
#include <string.h>

#include "testutil.h"
#include "vibroforce/design.h"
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
    assert_memory_equal(&a.k_n_per_m, &b.k_n_per_m, 6 * sizeof(double));
    assert_true(a.state.ripple == b.state.ripple && a.evaluations == b.evaluations);
    /* every constraint holds at the default design */
    for (int i = 0; i < VF_DESIGN_NCONS; ++i)
        assert_true(a.constraint[i] <= 1e-9);
    assert_true(a.safety_factor >= p.safety);
    assert_true(a.deflection_m <= p.max_deflection * a.length_m * (1 + 1e-6));
    assert_true(a.state.ripple <= p.max_ripple);
}

static void test_bad_problems(void **st)
{
    (void)st;
    vf_design_problem p;
    const char *what;
    char msg[256];
    vf_design_problem_default(&p);
    p.margin = 1.0;
    assert_int_equal(vf_design_check(&p, &what, msg, sizeof msg), VF_ERR_INVALID_INPUT);
    assert_string_equal(what, "margin");
    vf_design_problem_default(&p);
    p.b_lo = 0.2;
    assert_int_equal(vf_design_check(&p, &what, msg, sizeof msg), VF_ERR_INVALID_INPUT);
    assert_string_equal(what, "b-range");
    vf_design_problem_default(&p);
    p.force_tol_n = -1e-3;
    assert_int_equal(vf_design_check(&p, &what, msg, sizeof msg), VF_ERR_INVALID_INPUT);
    assert_string_equal(what, "force-tol");
    vf_design_problem_default(&p);
    p.omega_lo = 1000;
    p.omega_hi = 1300;
    assert_int_equal(vf_design_check(&p, &what, msg, sizeof msg), VF_ERR_INVALID_INPUT);
    assert_string_equal(what, "omega-range");
    vf_objective ob;
    assert_int_equal(vf_objective_parse("cost", &ob), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matches_dense_grid),
        cmocka_unit_test(test_min_omega_matches_eq31),
        cmocka_unit_test(test_unreachable_force),
        cmocka_unit_test(test_threads_do_not_matter),
        cmocka_unit_test(test_bad_problems),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
