/* test_sim.c - the event-driven simulator (sim.c, docs/model.md section 3)
 * against independent evidence: CVODE integration of the same hybrid model
 * (tests/reference), the exact mirror symmetry of the free platform's
 * slips (docs/model.md section 2), and the static-friction identity that holds at
 * every located slip onset. */
#include <string.h>

#include "reference/hybrid_ref.h"
#include "testutil.h"
#include "vibroforce/onset.h"
#include "vibroforce/sim.h"

#define PI 3.14159265358979323846

static vf_params needle(double k, double b, double w)
{
    vf_params p;
    vf_params_default(&p);
    p.k_n_per_m = k;
    p.b_n_s_per_m = b;
    p.omega_rad_s = w;
    return p;
}

/* Events of a run, for checks on phase boundaries. */
typedef struct {
    vf_sim_row ev[4096];
    int n;
    long from_cycle;
} event_log;

static int log_events(void *user, const vf_sim_row *r)
{
    event_log *l = user;
    if (r->event != VF_EV_SAMPLE && r->cycle >= l->from_cycle && l->n < 4096)
        l->ev[l->n++] = *r;
    return 0;
}

static void run(const vf_params *p, vf_target t, long cycles, long tail,
                vf_sim_callback cb, void *user, vf_sim_summary *s)
{
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.target = t;
    o.cycles = cycles;
    o.tail_cycles = tail;
    o.samples_per_cycle = 0;
    assert_int_equal(vf_simulate(p, &o, cb, user, s), VF_OK);
}

/* Below the onset the free platform's forward and reverse slips are
 * separated by sticks and mirror images: reverse = forward shifted by
 * pi - 2 atan(mu), same length. Net drift zero to 1e-12 of a slip. */
static void check_mirror_below_onset(double mu)
{
    vf_params p = needle(150.0, 0.01, 0.0);
    vf_params_set_mu(&p, mu);
    vf_onset on;
    assert_int_equal(vf_onset_compute(&p, 0.0, &on), VF_OK);
    p.omega_rad_s = on.omega_onset_rad_s * (1.0 - 2e-3);
    static event_log l;
    memset(&l, 0, sizeof l);
    l.from_cycle = 5;
    vf_sim_summary s;
    run(&p, VF_TARGET_NONE, 60, 50, log_events, &l, &s);
    const double shift = PI - 2.0 * atan(mu);
    int checked = 0;
    for (int i = 0; i + 3 < l.n; ++i) {
        const vf_sim_row *fb = &l.ev[i], *fs = &l.ev[i + 1], *rb = &l.ev[i + 2], *rs = &l.ev[i + 3];
        if (!(fb->event == VF_EV_PLATFORM_BREAK && fb->platform_mode == 1))
            continue;
        assert_int_equal(fs->event, VF_EV_PLATFORM_STOP);
        assert_int_equal(fs->platform_mode, 0); /* sticks between the slips */
        assert_int_equal(rb->event, VF_EV_PLATFORM_BREAK);
        assert_int_equal(rb->platform_mode, -1);
        assert_int_equal(rs->event, VF_EV_PLATFORM_STOP);
        const double fwd = fs->x_platform_m - fb->x_platform_m;
        const double rvs = rs->x_platform_m - rb->x_platform_m;
        assert_true(fwd > 0.0);
        assert_close(rvs, -fwd, 1e-12, fwd);
        assert_close(rb->theta_rad - fb->theta_rad, shift, 1e-12, PI);
        assert_close(rs->theta_rad - fs->theta_rad, shift, 1e-12, PI);
        assert_close(s.drift_per_cycle_m, 0.0, 1e-12, fwd);
        ++checked;
    }
    assert_true(checked >= 40);
}

static void test_free_platform_mirror_mu05(void **st)
{
    (void)st;
    check_mirror_below_onset(0.5);
}

static void test_free_platform_mirror_mu03(void **st)
{
    (void)st;
    check_mirror_below_onset(0.3);
}

/* Above the onset the drift is positive and equals CVODE's. */
static void test_free_platform_drift_above_onset(void **st)
{
    (void)st;
    vf_params p = needle(150.0, 0.01, 0.0);
    vf_onset on;
    assert_int_equal(vf_onset_compute(&p, 0.0, &on), VF_OK);
    const double ws[] = {on.omega_onset_rad_s * 1.01, 1050.0, 1200.0};
    for (int i = 0; i < 3; ++i) {
        p.omega_rad_s = ws[i];
        vf_sim_summary s;
        run(&p, VF_TARGET_NONE, 40, 20, NULL, NULL, &s);
        ref_summary r;
        ref_simulate(&p, REF_NONE, 0.0, 40, 20, 1e-12, NULL, NULL, &r);
        assert_true(r.ok);
        assert_true(s.drift_per_cycle_m > 0.0);
        assert_close(s.drift_per_cycle_m, r.drift_per_cycle_m, 1e-6, 0);
    }
    /* and CVODE too sees no drift just below the onset */
    p.omega_rad_s = on.omega_onset_rad_s * (1.0 - 1e-3);
    ref_summary r;
    ref_simulate(&p, REF_NONE, 0.0, 40, 20, 1e-12, NULL, NULL, &r);
    vf_sim_summary s;
    run(&p, VF_TARGET_NONE, 40, 20, NULL, NULL, &s);
    assert_close(r.drift_per_cycle_m, 0.0, 1e-9, 1e-6);
    assert_close(s.drift_per_cycle_m, 0.0, 1e-12, 1e-6); /* 1e-12 of a ~1 um slip */
}

/* Against a wall from rest: the cycle the simulator settles into has the
 * mean force that CVODE's integration of the same model gives, to 1e-6. */
static void check_wall_vs_cvode(double k, double b, double w, double mu, long cycles)
{
    vf_params p = needle(k, b, w);
    vf_params_set_mu(&p, mu);
    vf_sim_summary s;
    run(&p, VF_TARGET_WALL, cycles, 10, NULL, NULL, &s);
    ref_summary r;
    ref_simulate(&p, REF_WALL, 0.0, cycles, 10, 1e-12, NULL, NULL, &r);
    assert_true(r.ok);
    assert_true(s.force_mean_n > 0.0);
    assert_close(s.force_mean_n, r.force_mean_n, 1e-6, 0);
    assert_int_equal(s.contact_losses, r.contact_losses);
}

static void test_wall_needle_vs_cvode(void **st)
{
    (void)st;
    check_wall_vs_cvode(150.0, 0.01, 1050.0, 0.5, 1500);
}

static void test_wall_section9_vs_cvode(void **st)
{
    (void)st;
    check_wall_vs_cvode(300.0, 0.02, 1120.0, 0.5, 800);
}

static void test_wall_overdamped_vs_cvode(void **st)
{
    (void)st;
    check_wall_vs_cvode(150.0, 200.0, 1100.0, 0.5, 600);
}

static void test_wall_mu03_vs_cvode(void **st)
{
    (void)st;
    check_wall_vs_cvode(400.0, 0.05, 900.0, 0.3, 800);
}

/* The stiff pin of Table II bounces; the soft needle, once settled, never
 * loses contact and its force stays positive. */
static void test_pin_bounces_needle_stays(void **st)
{
    (void)st;
    vf_params pin = needle(2.5e6, 200.0, 1050.0);
    vf_sim_summary s;
    run(&pin, VF_TARGET_WALL, 400, 100, NULL, NULL, &s);
    assert_true(s.contact_losses > 10);
    assert_true(s.tail_contacts_made > 0);
    assert_true(s.force_min_n == 0.0 && s.force_max_n > 0.1);
    ref_summary r;
    ref_simulate(&pin, REF_WALL, 0.0, 400, 100, 1e-12, NULL, NULL, &r);
    assert_true(r.contact_losses > 10);

    vf_params nd = needle(150.0, 0.01, 1050.0);
    static event_log l;
    memset(&l, 0, sizeof l);
    l.from_cycle = 1000;
    run(&nd, VF_TARGET_WALL, 2000, 1000, log_events, &l, &s);
    for (int i = 0; i < l.n; ++i)
        assert_true(l.ev[i].event != VF_EV_CONTACT_LOSS);
    assert_true(l.n > 2000); /* it does keep slipping */
    assert_true(s.force_min_n > 0.0);
}

/* At every located slip onset static friction is exactly saturated:
 * |A sin th - F| = mu N to rounding. And the event angles equal CVODE's. */
typedef struct {
    double th[256];
    int n;
} ref_log;

static void ref_log_cb(void *user, const ref_event *e)
{
    ref_log *l = user;
    if (l->n < 256)
        l->th[l->n++] = e->theta_rad;
}

static void test_events_located_exactly(void **st)
{
    (void)st;
    vf_params p = needle(300.0, 0.02, 1120.0);
    static event_log l;
    memset(&l, 0, sizeof l);
    vf_sim_summary s;
    run(&p, VF_TARGET_WALL, 60, 10, log_events, &l, &s);
    const double A = 2.0 * p.m_kg * p.r_m * p.omega_rad_s * p.omega_rad_s;
    const double W = (p.M_kg + 2.0 * p.m_kg) * p.g_m_s2;
    int breaks = 0;
    for (int i = 0; i < l.n; ++i) {
        const vf_sim_row *e = &l.ev[i];
        if (e->event != VF_EV_PLATFORM_BREAK)
            continue;
        const double th = e->theta_rad, N = W + A * cos(th);
        const double net = A * sin(th) - e->force_n;
        assert_close(fabs(net), p.mu_static_forward * N, 1e-13, A);
        ++breaks;
    }
    assert_true(breaks > 50);
    static ref_log rl;
    memset(&rl, 0, sizeof rl);
    ref_summary r;
    ref_simulate(&p, REF_WALL, 0.0, 20, 10, 1e-12, ref_log_cb, &rl, &r);
    int j = 1; /* l.ev[0] is the start row */
    for (int i = 0; i < rl.n && j < l.n; ++i, ++j)
        assert_close(l.ev[j].theta_rad, rl.th[i], 1e-9, 1.0);
    assert_true(rl.n > 40);
}

/* A free object pushed by the needle: object and platform positions and
 * the mean force agree with CVODE. */
static void test_free_object_vs_cvode(void **st)
{
    (void)st;
    vf_params p = needle(150.0, 0.01, 1050.0);
    p.object_mass_kg = 0.001;
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.target = VF_TARGET_OBJECT;
    o.cycles = 300;
    o.tail_cycles = 50;
    o.samples_per_cycle = 0;
    o.gap_m = 1e-5;
    vf_sim_summary s;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &s), VF_OK);
    ref_summary r;
    ref_simulate(&p, REF_OBJECT, 1e-5, 300, 50, 1e-12, NULL, NULL, &r);
    assert_true(r.ok);
    assert_close(s.force_mean_n, r.force_mean_n, 1e-6, 0);
    assert_close(s.x_platform_end_m, r.x_platform_end_m, 1e-6, 0);
    assert_true(s.x_platform_end_m > 1e-4); /* it really pushes it along */
}

/* The lowest k d + b d' over the rows with contact, from the rows' state. */
typedef struct {
    double k, b, worst, fmax;
    long contact_rows;
} no_pull_log;

static int check_no_pull(void *user, const vf_sim_row *r)
{
    no_pull_log *l = user;
    if (!r->contact)
        return 0;
    const double F = l->k * r->deformation_m + l->b * (r->v_platform_m_s - r->v_object_m_s);
    if (l->contact_rows++ == 0 || F < l->worst)
        l->worst = F;
    l->fmax = fmax(l->fmax, F);
    return 0;
}

/* The stiff pin against a free object (Fig. 7): impacts, and no pulling. */
static void test_pin_free_object(void **st)
{
    (void)st;
    vf_params p = needle(2.5e6, 200.0, 1050.0);
    p.object_mass_kg = 0.001;
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.target = VF_TARGET_OBJECT;
    o.cycles = 200;
    o.tail_cycles = 100;
    o.samples_per_cycle = 16;
    vf_sim_summary s;
    static no_pull_log np;
    memset(&np, 0, sizeof np);
    np.k = p.k_n_per_m;
    np.b = p.b_n_s_per_m;
    assert_int_equal(vf_simulate(&p, &o, check_no_pull, &np, &s), VF_OK);
    assert_true(s.contact_losses > 5);
    /* no pulling, from the rows' own state: while in contact the force law
     * k d + b d' stays >= 0 (to the rounding of the located loss) */
    assert_true(np.contact_rows > 200);
    assert_true(np.worst >= -1e-9 * np.fmax);
    /* bouncing in the tail: the force is 0 while apart, so the minimum is
     * exactly 0 and the mean lies strictly between */
    assert_true(s.tail_separations > 0);
    assert_true(s.force_min_n == 0.0);
    assert_true(s.force_mean_n > 0.0 && s.force_mean_n < s.force_max_n);
    ref_summary r;
    ref_simulate(&p, REF_OBJECT, 0.0, 40, 10, 1e-12, NULL, NULL, &r);
    vf_sim_summary s40;
    o.cycles = 40;
    o.tail_cycles = 10;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &s40), VF_OK);
    /* early on, before bouncing decorrelates the two, they agree */
    assert_close(s40.x_platform_end_m, r.x_platform_end_m, 1e-4, 0);
}

/* The force falling to 0 and the tip leaving are counted apart: with
 * damping the force lets go while the tip is still pressed in (k = 5000,
 * b = 20: once a cycle, never separating), without damping both happen
 * together, and in between each loss may or may not end in a separation.
 * Both counts against CVODE's integration of the same model. */
static void test_losses_and_separations(void **st)
{
    (void)st;
    const double ks[] = {5000.0, 20000.0, 2.5e6, 2.5e6};
    const double bs[] = {20.0, 5.0, 200.0, 0.0};
    const double ws[] = {1100.0, 1100.0, 1050.0, 1050.0};
    /* the pin's bouncing decorrelates the two integrations after some 40
     * cycles (test_pin_free_object), the others settle into one cycle */
    const long cycles[] = {200, 200, 40, 40};
    long seen_touching = 0, seen_apart = 0;
    for (int i = 0; i < 4; ++i) {
        vf_params p = needle(ks[i], bs[i], ws[i]);
        vf_sim_summary s;
        run(&p, VF_TARGET_WALL, cycles[i], 10, NULL, NULL, &s);
        ref_summary r;
        ref_simulate(&p, REF_WALL, 0.0, cycles[i], 10, 1e-12, NULL, NULL, &r);
        assert_true(r.ok);
        assert_int_equal(s.contact_losses, r.contact_losses);
        assert_int_equal(s.separations, r.separations);
        assert_true(s.separations <= s.contact_losses && s.tail_separations <= s.separations);
        if (bs[i] == 0.0)
            assert_int_equal(s.separations, s.contact_losses);
        seen_touching += s.contact_losses - s.separations;
        seen_apart += s.separations;
    }
    /* both kinds occur */
    assert_true(seen_touching >= 150 && seen_apart >= 150);
}

static void test_invalid_options(void **st)
{
    (void)st;
    vf_params p = needle(150.0, 0.01, 1050.0);
    vf_sim_options o;
    vf_sim_options_default(&o);
    vf_sim_summary s;
    o.gap_m = -1e-3;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &s), VF_ERR_INVALID_INPUT);
    vf_sim_options_default(&o);
    o.tail_cycles = o.cycles + 1;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &s), VF_ERR_INVALID_INPUT);
    vf_sim_options_default(&o);
    p.omega_rad_s = 1300.0;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &s), VF_ERR_LIFTOFF);
    p.omega_rad_s = 1050.0;
    p.object_mass_kg = 0.0;
    o.target = VF_TARGET_OBJECT;
    assert_int_equal(vf_simulate(&p, &o, NULL, NULL, &s), VF_ERR_INVALID_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_platform_mirror_mu05),
        cmocka_unit_test(test_free_platform_mirror_mu03),
        cmocka_unit_test(test_free_platform_drift_above_onset),
        cmocka_unit_test(test_wall_needle_vs_cvode),
        cmocka_unit_test(test_wall_section9_vs_cvode),
        cmocka_unit_test(test_wall_overdamped_vs_cvode),
        cmocka_unit_test(test_wall_mu03_vs_cvode),
        cmocka_unit_test(test_pin_bounces_needle_stays),
        cmocka_unit_test(test_events_located_exactly),
        cmocka_unit_test(test_free_object_vs_cvode),
        cmocka_unit_test(test_pin_free_object),
        cmocka_unit_test(test_losses_and_separations),
        cmocka_unit_test(test_invalid_options),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
