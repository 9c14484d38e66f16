/* test_property.c - what an ok promises, over the whole input domain
 * (issue 12): random points of every parameter, extremes included, through
 * the certified steady state (eqs 22-30, docs/model.md sections 5-6) and the
 * event-driven simulator (section 3). Every ok must be finite and satisfy
 * 0 < F_min <= F_mean <= F_max (the simulator: 0 <= min <= mean <= max),
 * with the cycle's own ordering theta1 < theta2 < theta3 < theta1 + 2 pi
 * and x1 > 0; every call must return within a wall-time bound; every
 * other result must be a named status.
 *
 * The domain: k log-uniform in [1e-6, 1e12] N/m; b 0 (one draw in ten) or
 * log-uniform in [1e-8, 1e12] N s/m; the platform mass M in [1e-3, 1e2]
 * kg, the imbalance m in [1e-6, 1e-1] kg and r in [1e-4, 1e-1] m, all
 * log-uniform; friction in [0, 2], one coefficient for everything in most
 * draws, else four platform coefficients with kinetic <= static; omega
 * uniform up to lift-off, most draws between the locomotion onset and
 * lift-off (below the onset the answer is immediate), a few at 1e-12 of
 * either end. VF_PROPERTY_DRAWS and VF_PROPERTY_SEED change the number
 * and the sequence; the defaults are what the suite runs. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "testutil.h"
#include "vibroforce/inverse.h"
#include "vibroforce/locomotion.h"
#include "vibroforce/onset.h"
#include "vibroforce/planar.h"
#include "vibroforce/sim.h"
#include "vibroforce/steady.h"

/* A call may take this long; the searches are bounded (signal.h), so a
 * longer one is a defect. Several times what the slowest call needs on a
 * loaded 2-core machine. */
#define CALL_LIMIT_S 10.0

static unsigned long long rng_state;

/* splitmix64 */
static double uniform01(void)
{
    unsigned long long z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) / 9007199254740992.0;
}

static double log_uniform(double lo, double hi)
{
    return lo * pow(hi / lo, uniform01());
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static long env_long(const char *name, long def)
{
    const char *s = getenv(name);
    return s && *s ? strtol(s, NULL, 10) : def;
}

static void draw_platform(vf_params *p)
{
    vf_params_default(p);
    p->M_kg = log_uniform(1e-3, 1e2);
    p->m_kg = log_uniform(1e-6, 1e-1);
    p->r_m = log_uniform(1e-4, 1e-1);
    p->object_mass_kg = uniform01() < 0.2 ? 0.0 : log_uniform(1e-6, 1.0);
    const double u = uniform01();
    if (u < 0.03) {
        vf_params_set_mu(p, 0.0);
    } else if (u < 0.85) {
        vf_params_set_mu(p, 2.0 * uniform01());
    } else {
        p->mu_static_forward = 2.0 * uniform01();
        p->mu_kinetic_forward = p->mu_static_forward * uniform01();
        p->mu_static_backward = 2.0 * uniform01();
        p->mu_kinetic_backward = p->mu_static_backward * uniform01();
        p->object_mu_static = 2.0 * uniform01();
        p->object_mu_kinetic = p->object_mu_static * uniform01();
    }
    p->k_n_per_m = log_uniform(1e-6, 1e12);
    p->b_n_s_per_m = uniform01() < 0.1 ? 0.0 : log_uniform(1e-8, 1e12);
}

static void describe(const vf_params *p, char *buf, size_t n)
{
    snprintf(buf, n,
             "M=%.17g m=%.17g r=%.17g mu=%.17g/%.17g/%.17g/%.17g k=%.17g b=%.17g omega=%.17g",
             p->M_kg, p->m_kg, p->r_m, p->mu_static_forward, p->mu_kinetic_forward,
             p->mu_static_backward, p->mu_kinetic_backward, p->k_n_per_m, p->b_n_s_per_m,
             p->omega_rad_s);
}

#define CHECK(cond, ...)                                                    \
    do {                                                                    \
        if (!(cond)) {                                                      \
            char d_[512];                                                   \
            describe(p, d_, sizeof d_);                                     \
            print_error("%s: ", d_);                                        \
            print_error(__VA_ARGS__);                                       \
            print_error("\n");                                              \
            fail();                                                         \
        }                                                                   \
    } while (0)

static int finite_all(const double *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* the invariants of an ok steady state, from its own numbers */
static void check_steady_ok(const vf_params *p, const vf_steady_options *o, const vf_steady *s)
{
    const double v[] = {s->x1_m, s->x2_m, s->x3_m, s->theta1_rad, s->theta2_rad,
                        s->theta3_rad, s->force_mean_n, s->force_min_n, s->force_max_n,
                        s->ripple, s->residual_norm, s->return_map_slope};
    CHECK(finite_all(v, 12), "ok with a non-finite output");
    /* eq 30 is the paper's cycle's: defined for that shape only */
    const int paper = strcmp(s->cycle_shape, "stick-fwd-rev") == 0;
    CHECK(paper == isfinite(s->force_mean_eq30_n), "eq 30 %.17g for shape %s",
          s->force_mean_eq30_n, s->cycle_shape);
    CHECK(s->nphases >= 2 && s->nphases <= VF_CYCLE_MAX_PHASES && s->cycle_shape[0],
          "ok with %d phases, shape '%s'", s->nphases, s->cycle_shape);
    CHECK(s->stability != VF_STABILITY_UNKNOWN && s->x1_rel_error_est >= 0.0,
          "ok without stability (%d) or error estimate (%g)", s->stability,
          s->x1_rel_error_est);
    CHECK(s->force_min_n > 0.0, "ok with F_min = %.17g <= 0", s->force_min_n);
    CHECK(s->force_min_n <= s->force_mean_n && s->force_mean_n <= s->force_max_n,
          "ok with F_min %.17g, F_mean %.17g, F_max %.17g out of order", s->force_min_n,
          s->force_mean_n, s->force_max_n);
    CHECK(s->x1_m > 0.0, "ok with x1 = %.17g", s->x1_m);
    /* theta3 = theta1 + 2 pi where the cycle has no stick (continuous slip) */
    const double tp = 2.0 * 3.14159265358979323846;
    CHECK(s->theta1_rad >= 0.0 && s->theta1_rad < tp && s->theta1_rad < s->theta2_rad &&
              s->theta2_rad < s->theta3_rad &&
              (paper ? s->theta3_rad < s->theta1_rad + tp : s->theta3_rad <= s->theta1_rad + tp),
          "ok with angles %.17g %.17g %.17g", s->theta1_rad, s->theta2_rad, s->theta3_rad);
    /* the phases: in time order within one period, every deformation > 0 */
    for (int i = 0; i < s->nphases; ++i) {
        const double end = i + 1 < s->nphases ? s->phase[i + 1].theta_rad : s->phase[0].theta_rad + tp;
        CHECK(end > s->phase[i].theta_rad && s->phase[i].x_m > 0.0,
              "ok with phase %d from %.17g to %.17g at x = %.17g", i, s->phase[i].theta_rad, end,
              s->phase[i].x_m);
    }
    /* residual_tol, or where rounding alone exceeds it twice the rounding
     * floor, at most 1000 residual_tol (docs/model.md section 5) */
    CHECK(s->residual_norm <= 1e3 * o->residual_tol, "ok with residual %.3g", s->residual_norm);
    CHECK(s->ripple >= 0.0, "ok with ripple %.17g", s->ripple);
}

static void check_sim_ok(const vf_params *p, const vf_sim_summary *s)
{
    const double v[] = {s->force_mean_n, s->force_min_n, s->force_max_n, s->impacts_per_s,
                        s->drift_per_cycle_m, s->x_platform_end_m};
    CHECK(finite_all(v, 6), "simulate ok with a non-finite output");
    const double tol = 1e-12 * s->force_max_n;
    CHECK(0.0 <= s->force_min_n && s->force_min_n <= s->force_max_n &&
              s->force_min_n - tol <= s->force_mean_n && s->force_mean_n <= s->force_max_n + tol,
          "simulate ok with min %.17g mean %.17g max %.17g", s->force_min_n, s->force_mean_n,
          s->force_max_n);
    CHECK(s->separations <= s->contact_losses && s->tail_separations <= s->separations &&
              s->tail_contacts_made <= s->contacts_made,
          "simulate ok with inconsistent counts");
}

/* statuses seen, for the summary line */
typedef struct {
    int code;
    long n;
} tally;

static void count(tally *t, int *nt, int code)
{
    for (int i = 0; i < *nt; ++i)
        if (t[i].code == code) {
            t[i].n++;
            return;
        }
    t[*nt].code = code;
    t[(*nt)++].n = 1;
}

static void print_tally(const char *what, const tally *t, int nt, double worst_s)
{
    printf("%s:", what);
    for (int i = 0; i < nt; ++i)
        printf(" %s %ld", vf_status_str((vf_status)t[i].code), t[i].n);
    printf("; slowest call %.3f s\n", worst_s);
}

static void test_every_ok_keeps_its_promises(void **st)
{
    (void)st;
    const long draws = env_long("VF_PROPERTY_DRAWS", 3000);
    rng_state = (unsigned long long)env_long("VF_PROPERTY_SEED", 20260112);
    vf_steady_workspace *ws = vf_steady_workspace_new();
    assert_non_null(ws);
    vf_steady_options o;
    vf_steady_options_default(&o);
    tally ts[64], tsim[64];
    int nts = 0, nsim = 0;
    long oks = 0, sim_oks = 0;
    double worst = 0.0, worst_sim = 0.0;
    for (long i = 0; i < draws; ++i) {
        vf_params pp;
        vf_params *p = &pp;
        draw_platform(p);
        const double lift = vf_omega_liftoff_rad_s(p);
        const double u = uniform01();
        if (u < 0.2) {
            p->omega_rad_s = lift * uniform01();
        } else {
            /* between the onset and lift-off, or at 1e-12 of either end */
            p->omega_rad_s = 0.5 * lift; /* any speed: the onset is a platform property */
            const double on = vf_steady_onset_rad_s(ws, p);
            const double lo = (isfinite(on) && on < lift) ? on : 0.0;
            const double v = uniform01();
            p->omega_rad_s = u < 0.23   ? lo * (1.0 + 1e-12)
                             : u < 0.26 ? lift * (1.0 - 1e-12)
                                        : lo + (lift - lo) * v;
        }
        if (!(p->omega_rad_s > 0.0))
            p->omega_rad_s = 0.5 * lift;
        vf_steady s;
        const double t0 = now_s();
        const vf_status rc = vf_steady_solve(ws, p, &o, &s);
        const double dt = now_s() - t0;
        worst = fmax(worst, dt);
        CHECK(dt <= CALL_LIMIT_S, "vf_steady_solve took %.2f s", dt);
        CHECK(rc == s.status, "returned %d, stored %d", rc, s.status);
        CHECK(strcmp(vf_status_str(rc), "unknown_status") != 0, "unnamed status %d", rc);
        count(ts, &nts, rc);
        if (rc == VF_OK) {
            ++oks;
            check_steady_ok(p, &o, &s);
        }
        /* the simulator on one draw in eight, short runs */
        if (i % 8 == 0) {
            vf_sim_options so;
            vf_sim_options_default(&so);
            so.target = (vf_target)(i / 8 % 3);
            so.cycles = 40;
            so.tail_cycles = 5;
            so.samples_per_cycle = 0;
            so.gap_m = (i / 24 % 2) ? 1e-5 : 0.0;
            if (so.target == VF_TARGET_OBJECT && !(p->object_mass_kg > 0.0))
                p->object_mass_kg = 1e-3;
            vf_sim_summary sum;
            const double t1 = now_s();
            const vf_status sr = vf_simulate(p, &so, NULL, NULL, &sum);
            const double ds = now_s() - t1;
            worst_sim = fmax(worst_sim, ds);
            CHECK(ds <= CALL_LIMIT_S, "vf_simulate took %.2f s", ds);
            CHECK(strcmp(vf_status_str(sr), "unknown_status") != 0, "unnamed status %d", sr);
            count(tsim, &nsim, sr);
            if (sr == VF_OK) {
                ++sim_oks;
                check_sim_ok(p, &sum);
            }
        }
    }
    vf_steady_workspace_free(ws);
    printf("%ld draws, %ld steady ok, %ld simulate ok\n", draws, oks, sim_oks);
    print_tally("steady", ts, nts, worst);
    print_tally("simulate", tsim, nsim, worst_sim);
    /* the draws do reach certified states, or the test would prove nothing */
    assert_true(oks >= draws / 50);
    assert_true(sim_oks >= draws / 80);
}

/* The contract of every output after a failure (README: errors and
 * outputs): *out is written whatever was in it, its status (where it has
 * one) is the returned status, and a number that is not a result is NaN.
 * The structs are filled with a sentinel first, and each call gets an
 * input it must refuse (a negative platform mass) or one it cannot
 * answer (a speed below the onset). */
#define SENTINEL 12345.0
static void test_outputs_after_failure(void **st)
{
    (void)st;
    vf_params bad;
    vf_params_default(&bad);
    bad.k_n_per_m = 150.0;
    bad.b_n_s_per_m = 0.01;
    bad.omega_rad_s = 1050.0;
    bad.M_kg = -1.0;
    vf_params slow = bad;
    slow.M_kg = 0.12;
    slow.omega_rad_s = 500.0; /* below the onset */
    vf_steady_options o;
    vf_steady_options_default(&o);
    vf_steady_workspace *ws = vf_steady_workspace_new();
    assert_non_null(ws);
    vf_error err;
    memset(&err, 0x55, sizeof err);
    assert_int_equal(vf_params_validate(&bad, VF_PARAM_ALL, &err), VF_ERR_INVALID_INPUT);
    assert_int_equal(err.kind, VF_INPUT_PARAM);
    assert_int_equal(err.id, VF_PARAM_M);
    assert_string_equal(err.name, "M");
    assert_non_null(strstr(err.message, "must be > 0"));
    assert_int_equal(vf_params_validate(&slow, VF_PARAM_ALL, &err), VF_OK);
    assert_int_equal(err.kind, VF_INPUT_NONE); /* cleared on success */
    assert_string_equal(err.message, "");

    vf_sim_options so;
    vf_sim_options_default(&so);
    vf_sim_summary sum;
    memset(&sum, 0, sizeof sum);
    sum.force_mean_n = sum.force_peak_n = sum.speed_m_s = SENTINEL;
    sum.cycles = 7;
    assert_int_equal(vf_simulate(&bad, &so, NULL, NULL, &sum), VF_ERR_INVALID_INPUT);
    assert_true(isnan(sum.force_mean_n) && isnan(sum.force_peak_n) && isnan(sum.speed_m_s));
    assert_int_equal(sum.cycles, 0);

    vf_onset on;
    memset(&on, 0, sizeof on);
    on.omega_onset_rad_s = on.omega_c_min_rad_s = on.omega_liftoff_rad_s = SENTINEL;
    assert_int_equal(vf_onset_compute(&bad, 0.0, &on), VF_ERR_INVALID_INPUT);
    assert_true(isnan(on.omega_onset_rad_s) && isnan(on.omega_c_min_rad_s) &&
                isnan(on.omega_liftoff_rad_s));

    vf_locomotion loc;
    memset(&loc, 0, sizeof loc);
    loc.drift_per_cycle_m = SENTINEL;
    const vf_status lrc = vf_locomotion_compute(&bad, 0.0, &loc);
    assert_int_equal(lrc, VF_ERR_INVALID_INPUT);
    assert_int_equal(loc.status, lrc);
    assert_true(isnan(loc.drift_per_cycle_m));

    const vf_params *cases[2] = {&bad, &slow};
    for (int c = 0; c < 2; ++c) {
        vf_steady s;
        memset(&s, 0, sizeof s);
        s.force_mean_n = s.x1_m = SENTINEL;
        const vf_status src = vf_steady_solve(ws, cases[c], &o, &s);
        assert_int_equal(src, c == 0 ? VF_ERR_INVALID_INPUT : VF_ERR_BELOW_ONSET);
        assert_int_equal(s.status, src);
        assert_true(isnan(s.force_mean_n) && isnan(s.x1_m));
        vf_kc kc;
        memset(&kc, 0, sizeof kc);
        kc.k_c_n_per_m = SENTINEL;
        const vf_status krc = vf_kc_compute(ws, cases[c], &o, &kc);
        assert_true(krc != VF_OK);
        assert_int_equal(kc.status, krc);
        assert_true(isnan(kc.k_c_n_per_m));
        /* the nested state says it is not a result, and so does beyond */
        assert_int_equal(kc.at_kc.status, krc);
        assert_true(isnan(kc.at_kc.force_mean_n) && isnan(kc.at_kc.x1_m));
        assert_int_equal(kc.beyond, krc);
    }

    vf_planar pl;
    vf_planar_default(&pl);
    vf_planar_result pr;
    memset(&pr, 0, sizeof pr);
    pr.drift_x_per_cycle_m = pr.speed_mm_s = SENTINEL;
    const vf_status prc = vf_planar_compute(&bad, &pl, NULL, NULL, NULL, &pr);
    assert_int_equal(prc, VF_ERR_INVALID_INPUT);
    assert_true(isnan(pr.drift_x_per_cycle_m) && isnan(pr.speed_mm_s));
    vf_planar_leg leg = {900.0, 900.0, VF_SENSE_OPPOSITE, 3};
    vf_planar_row end;
    end.x_m = end.t_s = SENTINEL;
    assert_int_equal(vf_planar_manoeuvre(&bad, &pl, &leg, 1, NULL, NULL, NULL, &end),
                     VF_ERR_INVALID_INPUT);
    assert_true(isnan(end.x_m) && isnan(end.t_s));
    vf_steady_workspace_free(ws);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_outputs_after_failure),
        cmocka_unit_test(test_every_ok_keeps_its_promises),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
