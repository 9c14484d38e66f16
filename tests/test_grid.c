/* test_grid.c - study grid axes (grid.c) and the study's point layout
 * (study.c): exact endpoints, round-tripping values, every malformed form
 * refused, and the CSV of one chain independent of what ran before it. */
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "vibroforce/grid.h"
#include "../src/study_def.h"
#include "vibroforce/study.h"

static void test_axis_forms(void **st)
{
    (void)st;
    vf_axis a;
    vf_error err;
    assert_int_equal(vf_axis_parse("1050", &a, &err), VF_OK);
    assert_int_equal(a.n, 1);
    assert_true(vf_axis_value(&a, 0) == 1050.0);
    assert_int_equal(vf_axis_parse("0.1,0.2,3e-2", &a, &err), VF_OK);
    assert_int_equal(a.n, 3);
    assert_true(vf_axis_value(&a, 2) == 3e-2);
    assert_int_equal(vf_axis_parse("lin:980:1250:28", &a, &err), VF_OK);
    assert_true(vf_axis_value(&a, 0) == 980.0 && vf_axis_value(&a, 27) == 1250.0);
    assert_close(vf_axis_value(&a, 1), 990.0, 1e-15, 0);
    assert_int_equal(vf_axis_parse("log:10:20000:40", &a, &err), VF_OK);
    /* the endpoints exactly, and the ratio constant */
    assert_true(vf_axis_value(&a, 0) == 10.0 && vf_axis_value(&a, 39) == 20000.0);
    const double r = pow(2000.0, 1.0 / 39);
    for (int i = 1; i < 39; ++i)
        assert_close(vf_axis_value(&a, i) / vf_axis_value(&a, i - 1), r, 1e-13, 0);
    double lo, hi;
    vf_axis_range(&a, &lo, &hi);
    assert_true(lo == 10.0 && hi == 20000.0);
    /* a descending lin axis is allowed */
    assert_int_equal(vf_axis_parse("lin:5:1:5", &a, &err), VF_OK);
    assert_true(vf_axis_value(&a, 4) == 1.0);
    /* what the spec says round-trips */
    vf_axis b;
    assert_int_equal(vf_axis_parse("log:0.001:1:7", &a, &err), VF_OK);
    assert_int_equal(vf_axis_parse(a.spec, &b, &err), VF_OK);
    for (int i = 0; i < 7; ++i)
        assert_true(vf_axis_value(&a, i) == vf_axis_value(&b, i));
}

static void test_axis_malformed(void **st)
{
    (void)st;
    const char *bad[] = {"", "lin:1:2", "lin:1:2:3:4", "log:-1:10:5", "log:1:0:5", "lin:0:1:0",
                         "lin:0:1:-3", "lin:0:1:2.5", "lin:a:1:3", "1,,2", "abc", "1e999",
                         "nan", "lin:0:1:2000000000", "1,2,x"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        vf_axis a;
        vf_error err;
        if (vf_axis_parse(bad[i], &a, &err) != VF_ERR_INVALID_INPUT) {
            print_error("'%s' was accepted\n", bad[i]);
            fail();
        }
        assert_true(strlen(err.message) > 0);
    }
}

/* a study made through the public API (study.h) alone */
static vf_study *make_study_of(vf_quantity q)
{
    vf_study *s = vf_study_new(q);
    assert_non_null(s);
    vf_params p;
    vf_params_default(&p);
    p.b_n_s_per_m = 0.01;
    vf_study_set_params(s, &p);
    assert_int_equal(vf_study_set_axis(s, VF_AX_K, "log:50:5000:6", NULL), VF_OK);
    assert_int_equal(vf_study_set_axis(s, VF_AX_OMEGA, "lin:1000:1200:3", NULL), VF_OK);
    return s;
}

static vf_study *make_study(void)
{
    return make_study_of(VF_Q_STEADY);
}

static void test_study_layout(void **st)
{
    (void)st;
    vf_study *s = make_study();
    vf_error err;
    assert_int_equal(vf_study_check(s, &err), VF_OK);
    assert_int_equal(vf_study_points(s), 18);
    assert_int_equal(vf_study_chain_length(s), 6);
    assert_int_equal(vf_study_chains(s), 3);
    /* a chain's rows do not depend on what the workspace computed before */
    vf_steady_workspace *ws1 = vf_steady_workspace_new(), *ws2 = vf_steady_workspace_new();
    vf_text a = {0}, b = {0};
    assert_int_equal(vf_study_run_chain(s, 2, ws1, &a), VF_OK);
    vf_text junk = {0};
    vf_study_run_chain(s, 0, ws2, &junk);
    vf_study_run_chain(s, 1, ws2, &junk);
    assert_int_equal(vf_study_run_chain(s, 2, ws2, &b), VF_OK);
    assert_int_equal(a.len, b.len);
    assert_memory_equal(a.data, b.data, a.len);
    /* rows 12..17: k innermost, omega = 1200 for the last chain */
    assert_true(strncmp(a.data, "12,50,0.01,1200,", 16) == 0);
    int lines = 0;
    for (size_t i = 0; i < a.len; ++i)
        lines += a.data[i] == '\n';
    assert_int_equal(lines, 6);
    /* the header names the study and identifies it */
    char h[8192];
    vf_study_header(s, h, sizeof h);
    assert_non_null(strstr(h, "18 points in 3 chains of 6"));
    const unsigned long long id = vf_study_id(s);
    vf_params q;
    vf_params_default(&q);
    q.b_n_s_per_m = 0.01;
    vf_params_set_mu(&q, 0.49);
    vf_study_set_params(s, &q);
    assert_true(vf_study_id(s) != id);
    vf_text_free(&a);
    vf_text_free(&b);
    vf_text_free(&junk);
    vf_steady_workspace_free(ws1);
    vf_steady_workspace_free(ws2);
    vf_study_free(s);
}

static void test_study_rejects(void **st)
{
    (void)st;
    vf_error err;
    vf_study *s = make_study_of(VF_Q_KC); /* k is not an axis of kc */
    assert_int_equal(vf_study_check(s, &err), VF_ERR_INVALID_INPUT);
    assert_int_equal(err.id, VF_AX_K);
    vf_study_free(s);
    /* a grid past lift-off is not refused: those points get rows with
     * status liftoff */
    s = make_study();
    vf_study_set_axis(s, VF_AX_OMEGA, "lin:1000:1300:4", &err);
    assert_int_equal(vf_study_check(s, &err), VF_OK);
    vf_steady_workspace *ws = vf_steady_workspace_new();
    vf_text t = {0};
    assert_int_equal(vf_study_run_chain(s, 3, ws, &t), VF_OK); /* omega = 1300 */
    assert_non_null(strstr(t.data, ",1300,liftoff,nan,"));
    t.len = 0;
    assert_int_equal(vf_study_run_chain(s, 1, ws, &t), VF_OK); /* omega = 1100 */
    assert_null(strstr(t.data, "liftoff"));
    vf_text_free(&t);
    vf_steady_workspace_free(ws);
    vf_study_free(s);
    /* a negative value and a kinetic coefficient above its static one, at
     * any corner of the grid, name the axis */
    s = make_study();
    vf_study_set_axis(s, VF_AX_ALIAS + 4, "lin:0.4:0.6:3", &err); /* mu-kinetic */
    assert_int_equal(vf_study_check(s, &err), VF_ERR_INVALID_INPUT);
    assert_int_equal(err.id, VF_AX_ALIAS + 4);
    assert_non_null(strstr(err.message, "must not exceed"));
    vf_study_free(s);
    s = make_study();
    vf_study_set_axis(s, VF_PARAM_M, "-0.1,0.2", &err);
    assert_int_equal(vf_study_check(s, &err), VF_ERR_INVALID_INPUT);
    assert_int_equal(err.id, VF_PARAM_M);
    vf_study_free(s);
    /* two shorthands of equal specificity naming one coefficient */
    s = make_study();
    vf_study_set_axis(s, VF_AX_ALIAS + 1, "0.3,0.4", &err); /* mu-forward */
    vf_study_set_axis(s, VF_AX_ALIAS + 3, "0.5", &err);     /* mu-static */
    assert_int_equal(vf_study_check(s, &err), VF_ERR_INVALID_INPUT);
    vf_study_free(s);
    /* the more specific axis wins whatever the order: mu-forward sets both
     * forward coefficients, mu-static-forward overrides the static one */
    s = make_study();
    vf_study_set_axis(s, VF_AX_ALIAS + 1, "0.3,0.35", &err);
    vf_study_set_axis(s, VF_PARAM_MU_SF, "0.45", &err);
    assert_int_equal(vf_study_check(s, &err), VF_OK);
    /* internals (study_def.h): the single value stays an axis, applied
     * after mu-forward at every point, so that it wins there (folded into
     * the model, mu-forward's values would replace it) */
    assert_int_equal(s->naxes, 5); /* k, omega, b, mu-static-forward, mu-forward */
    assert_int_equal(vf_study_points(s), 36);
    {
        vf_steady_workspace *ws = vf_steady_workspace_new();
        vf_text t = {0};
        assert_int_equal(vf_study_run_chain(s, 0, ws, &t), VF_OK);
        /* k = 50, omega = 1000, b = 0.01, then mu_static_forward, mu_forward */
        assert_true(strncmp(t.data, "0,50,0.01,1000,0.45000000000000001,0.29999999999999999,", 55) == 0);
        vf_text_free(&t);
        vf_steady_workspace_free(ws);
    }
    /* a single value with no broader axis of several values is the model's */
    vf_study_free(s);
    s = make_study();
    vf_study_set_axis(s, VF_PARAM_MU_SF, "0.55", &err);
    assert_int_equal(vf_study_check(s, &err), VF_OK);
    assert_true(s->params.mu_static_forward == 0.55);
    assert_int_equal(s->naxes, 3);
    vf_study_free(s);
    s = make_study();
    vf_study_set_axis(s, VF_AX_K, "lin:1:2:100000", &err);
    vf_study_set_axis(s, VF_AX_OMEGA, "lin:1000:1100:100000", &err);
    assert_int_equal(vf_study_check(s, &err), VF_ERR_INVALID_INPUT);
    assert_non_null(strstr(err.message, "more than the limit"));
    vf_study_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axis_forms),
        cmocka_unit_test(test_axis_malformed),
        cmocka_unit_test(test_study_layout),
        cmocka_unit_test(test_study_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
