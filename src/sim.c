/* sim.c - event-driven hybrid simulation (sim.h) of eqs 8-14 of the paper
 * as restated in docs/model.md section 3, with the friction law of
 * section 2: a body at rest breaks away against its static coefficient of
 * that direction and slips against its kinetic one.
 *
 * A phase is a stretch with fixed modes (platform and object each stuck,
 * slipping forward or back; contact on or off). In every phase the
 * positions are closed forms:
 *   - free platform:  M x'' = A sin th - s mu_k (W + A cos th)         (8a, 11, 12)
 *   - free object:    M_O x'' = -s_O mu_Ok M_O g                       (8b)
 *   - contact, one body stuck: a damped oscillator in d = x_M - x_O
 *     with the moving body's mass                                      (13a or 13b, 14)
 *   - contact, both slipping: the deformation d with the reduced mass
 *     M M_O / (M + M_O) and the centre of mass as a free body          (13a + 13b)
 * Each possible switch is an event function that is >= 0 while nothing
 * happens; the earliest first crossing ends the phase. Phases are also cut
 * at every cycle boundary, which keeps angles in [0, 2 pi) and makes the
 * per-cycle bookkeeping exact.
 */
#include "vibroforce/sim.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "vibroforce/signal.h"

void vf_sim_options_default(vf_sim_options *o)
{
    o->target = VF_TARGET_WALL;
    o->gap_m = 0.0;
    o->cycles = 2000;
    o->tail_cycles = 10;
    o->samples_per_cycle = 64;
    o->max_events_per_cycle = 10000;
    o->carry_object = 0;
    o->start_theta_rad = 0.0;
    o->start_deformation_m = 0.0;
}

const char *vf_sim_event_str(vf_sim_event e)
{
    switch (e) {
    case VF_EV_SAMPLE: return "sample";
    case VF_EV_PLATFORM_STOP: return "platform_stop";
    case VF_EV_PLATFORM_BREAK: return "platform_break";
    case VF_EV_OBJECT_STOP: return "object_stop";
    case VF_EV_OBJECT_BREAK: return "object_break";
    case VF_EV_CONTACT_LOSS: return "contact_loss";
    case VF_EV_CONTACT_MADE: return "contact_made";
    case VF_EV_START: return "start";
    }
    return "?";
}

typedef struct {
    double M, MO, k, b, g, w, A, W;
    double mus_f, muk_f, mus_b, muk_b; /* the platform's friction law */
    double omuk;                       /* the object's kinetic coefficient */
    double muMOg_s, muMOg_k;           /* the object's static limit, kinetic friction */
    double Mfree;                      /* inertia of the platform out of contact */
    double carry_s, carry_k;           /* the carried object's friction (else 0) */
    double ratio; /* M_O / (M + M_O) */
    double mred;  /* M M_O / (M + M_O) */
    vf_target target;
} model;

typedef struct {
    double xM, vM, xO, vO;
    int mM, mO, contact;
} state;

enum ev_kind {
    EK_HORIZON,
    EK_PSTOP,
    EK_PBREAK_F,
    EK_PBREAK_R,
    EK_OSTOP,
    EK_OBREAK,
    EK_LOSS,
    EK_MAKE,
    EK_REENGAGE,
    EK_GEOM
};

static void constant(vf_signal *s, double value, double w)
{
    vf_signal_zero(s, 0.0, 0.0, w);
    s->p0 = value;
}

/* the kinetic coefficient of a platform slip in direction s */
static double muk(const model *m, double s)
{
    return s > 0.0 ? m->muk_f : m->muk_b;
}

/* Drive terms of a platform slip in direction s, in cos/sin of w tau:
 * A sin(phi0 + w tau) - s mu_k A cos(phi0 + w tau). */
static void drive(const model *m, double s, double phi0, double *Fc, double *Fs)
{
    const double c0 = cos(phi0), s0 = sin(phi0), mu = muk(m, s);
    *Fc = m->A * (s0 - s * mu * c0);
    *Fs = m->A * (c0 + s * mu * s0);
}

static vf_status build_phase(const model *m, const state *st, double phi0,
                             vf_signal *xM, vf_signal *xO)
{
    const double sM = st->mM, sO = st->mO, w = m->w;
    double Fc = 0.0, Fs = 0.0;
    if (st->mM)
        drive(m, sM, phi0, &Fc, &Fs);
    vf_status rc = VF_OK;
    if (m->target == VF_TARGET_NONE || !st->contact) {
        if (st->mM)
            rc = vf_oscillator(m->Mfree, 0.0, 0.0, -sM * muk(m, sM) * m->W - sM * m->carry_k,
                               Fc, Fs, w, st->xM, st->vM, xM);
        else
            constant(xM, st->xM, w);
        if (rc != VF_OK)
            return rc;
        if (m->target == VF_TARGET_OBJECT && st->mO)
            rc = vf_oscillator(m->MO, 0.0, 0.0, -sO * m->muMOg_k, 0.0, 0.0, w,
                               st->xO, st->vO, xO);
        else
            constant(xO, st->xO, w);
        return rc;
    }
    const double d0 = st->xM - st->xO, dd0 = st->vM - st->vO;
    vf_signal d;
    if (m->target == VF_TARGET_WALL || (st->mM && !st->mO)) {
        if (!st->mM) {
            constant(xM, st->xM, w);
            constant(xO, st->xO, w);
            return VF_OK;
        }
        rc = vf_oscillator(m->M, m->b, m->k, -sM * muk(m, sM) * m->W, Fc, Fs, w,
                           d0, dd0, &d);
        *xM = d;
        xM->p0 += st->xO;
        constant(xO, st->xO, w);
        return rc;
    }
    if (!st->mM && !st->mO) {
        constant(xM, st->xM, w);
        constant(xO, st->xO, w);
        return VF_OK;
    }
    if (!st->mM) {
        /* platform fixed, object moving: M_O d'' + b d' + k d = s_O mu_Ok M_O g */
        rc = vf_oscillator(m->MO, m->b, m->k, sO * m->muMOg_k, 0.0, 0.0, w, d0,
                           dd0, &d);
        constant(xM, st->xM, w);
        vf_signal_zero(xO, d.alpha_1_s, d.wn2_1_s2, w);
        xO->p0 = st->xM;
        vf_signal_axpy(-1.0, &d, xO);
        return rc;
    }
    /* both slipping: deformation with the reduced mass, centre of mass free */
    rc = vf_oscillator(m->mred, m->b, m->k,
                       m->ratio * (-sM * muk(m, sM) * m->W) + m->mred * sO * m->omuk * m->g,
                       m->ratio * Fc, m->ratio * Fs, w, d0, dd0, &d);
    if (rc != VF_OK)
        return rc;
    const double Mt = m->M + m->MO;
    vf_signal X;
    rc = vf_oscillator(Mt, 0.0, 0.0, -sM * muk(m, sM) * m->W - sO * m->muMOg_k, Fc, Fs,
                       w, (m->M * st->xM + m->MO * st->xO) / Mt,
                       (m->M * st->vM + m->MO * st->vO) / Mt, &X);
    if (rc != VF_OK)
        return rc;
    *xM = X;
    *xO = X;
    vf_signal_axpy(m->ratio, &d, xM);
    vf_signal_axpy(-(1.0 - m->ratio), &d, xO);
    return VF_OK;
}

static double contact_force(const model *m, const state *st)
{
    if (!st->contact)
        return 0.0;
    const double F = m->k * (st->xM - st->xO) + m->b * (st->vM - st->vO);
    return F > 0.0 ? F : 0.0;
}

/* Mode of a platform at rest: stuck while
 * -mu_static_backward N <= A sin th - F <= mu_static_forward N, else it
 * slips in the direction of the net force. */
static int classify_platform(const model *m, double theta, double F)
{
    const double N = m->W + m->A * cos(theta);
    const double net = m->A * sin(theta) - F;
    if (net > m->mus_f * N + m->carry_s)
        return 1;
    if (net < -m->mus_b * N - m->carry_s)
        return -1;
    return 0;
}

static int classify_object(const model *m, double F)
{
    if (m->target != VF_TARGET_OBJECT)
        return 0;
    return F > m->muMOg_s ? 1 : 0;
}

typedef struct {
    vf_signal g;
    int kind;
} watch;

/* The event functions of the current phase, each >= 0 until it fires. */
static int build_watches(const model *m, const state *st, double phi0,
                         const vf_signal *xM, const vf_signal *xO, watch *wl)
{
    int n = 0;
    vf_signal vM, vO, d, F;
    vf_signal_deriv(xM, &vM);
    vf_signal_deriv(xO, &vO);
    d = *xM;
    vf_signal_axpy(-1.0, xO, &d);
    /* F = k d + b d' (the candidate force, whether or not it acts) */
    vf_signal_deriv(&d, &F);
    {
        vf_signal t = F;
        vf_signal_zero(&F, d.alpha_1_s, d.wn2_1_s2, m->w);
        vf_signal_axpy(m->b, &t, &F);
        vf_signal_axpy(m->k, &d, &F);
    }
    const int has_contact = m->target != VF_TARGET_NONE;
    if (st->mM) {
        wl[n].g = vM;
        if (st->mM < 0) {
            vf_signal_zero(&wl[n].g, vM.alpha_1_s, vM.wn2_1_s2, m->w);
            vf_signal_axpy(-1.0, &vM, &wl[n].g);
        }
        wl[n++].kind = EK_PSTOP;
    }
    if (m->target == VF_TARGET_OBJECT && st->mO) {
        wl[n].g = vO;
        if (st->mO < 0) {
            vf_signal_zero(&wl[n].g, vO.alpha_1_s, vO.wn2_1_s2, m->w);
            vf_signal_axpy(-1.0, &vO, &wl[n].g);
        }
        wl[n++].kind = EK_OSTOP;
    }
    if (has_contact && st->contact) {
        wl[n].g = F;
        wl[n++].kind = EK_LOSS;
    }
    if (!st->mM) {
        /* mu_sf (W + A cos th) - A sin th + F >= 0 and
         * mu_sb (W + A cos th) + A sin th - F >= 0 */
        vf_signal_zero(&wl[n].g, d.alpha_1_s, d.wn2_1_s2, m->w);
        if (st->contact)
            vf_signal_axpy(1.0, &F, &wl[n].g);
        vf_signal_add_angle_sinusoid(&wl[n].g, m->mus_f * m->A, -m->A, phi0,
                                     m->mus_f * m->W + m->carry_s);
        wl[n++].kind = EK_PBREAK_F;
        vf_signal_zero(&wl[n].g, d.alpha_1_s, d.wn2_1_s2, m->w);
        if (st->contact)
            vf_signal_axpy(-1.0, &F, &wl[n].g);
        vf_signal_add_angle_sinusoid(&wl[n].g, m->mus_b * m->A, m->A, phi0,
                                     m->mus_b * m->W + m->carry_s);
        wl[n++].kind = EK_PBREAK_R;
    }
    if (m->target == VF_TARGET_OBJECT && !st->mO && st->contact) {
        vf_signal_zero(&wl[n].g, F.alpha_1_s, F.wn2_1_s2, m->w);
        wl[n].g.p0 = m->muMOg_s;
        vf_signal_axpy(-1.0, &F, &wl[n].g);
        wl[n++].kind = EK_OBREAK;
    }
    if (has_contact && !st->contact) {
        const double d0 = st->xM - st->xO;
        if (d0 > 0.0) {
            /* inside the object but the force law would pull: wait for
             * k d + b d' to turn positive, or for d to fall through 0 */
            vf_signal_zero(&wl[n].g, F.alpha_1_s, F.wn2_1_s2, m->w);
            vf_signal_axpy(-1.0, &F, &wl[n].g);
            wl[n++].kind = EK_REENGAGE;
            wl[n].g = d;
            wl[n++].kind = EK_GEOM;
        } else {
            vf_signal_zero(&wl[n].g, d.alpha_1_s, d.wn2_1_s2, m->w);
            vf_signal_axpy(-1.0, &d, &wl[n].g);
            wl[n++].kind = EK_MAKE;
        }
    }
    return n;
}

static void fill_row(const model *m, const state *st, long cycle, double phi,
                     vf_sim_event ev, vf_sim_row *row)
{
    row->theta_rad = cycle * VF_TWO_PI + phi;
    row->t_s = row->theta_rad / m->w;
    row->x_platform_m = st->xM;
    row->v_platform_m_s = st->vM;
    row->x_object_m = st->xO;
    row->v_object_m_s = st->vO;
    row->deformation_m = (m->target == VF_TARGET_NONE) ? 0.0 : st->xM - st->xO;
    row->force_n = contact_force(m, st);
    row->platform_mode = st->mM;
    row->object_mode = st->mO;
    row->contact = st->contact;
    row->event = ev;
    row->cycle = cycle;
}

/* once per separation: with d at 0 to rounding, d may be seen to fall
 * through 0 again at the start of the next phase */
static void count_separation(vf_sim_summary *sum, int in_tail, int *tip_out)
{
    if (*tip_out)
        return;
    *tip_out = 1;
    ++sum->separations;
    if (in_tail)
        ++sum->tail_separations;
}

static void state_at(const vf_signal *xM, const vf_signal *xO, double tau,
                     state *st)
{
    double y[2];
    vf_signal_eval(xM, tau, 1, y);
    st->xM = y[0];
    st->vM = y[1];
    vf_signal_eval(xO, tau, 1, y);
    st->xO = y[0];
    st->vO = y[1];
}

static vf_status simulate(const vf_params *p, const vf_sim_options *o, vf_sim_callback cb,
                          void *user, vf_sim_summary *out);

/* after a failure: no number is a result (README: errors and outputs) */
static void summary_clear(vf_sim_summary *s)
{
    memset(s, 0, sizeof *s);
    s->force_mean_n = s->force_min_n = s->force_max_n = NAN;
    s->impacts_per_s = s->drift_per_cycle_m = s->x_platform_end_m = NAN;
    s->force_peak_n = s->t_peak_s = s->t_end_s = s->speed_m_s = NAN;
}

vf_status vf_simulate(const vf_params *p, const vf_sim_options *o,
                      vf_sim_callback cb, void *user, vf_sim_summary *out)
{
    const vf_status rc = simulate(p, o, cb, user, out);
    if (rc != VF_OK && out)
        summary_clear(out);
    return rc;
}

/* The options of a run are usable (and the parameters valid): counts in
 * range, a gap and a start that are finite and not negative, a target
 * that exists and, for a free object, has a mass. */
static vf_status check_options(const vf_params *p, const vf_sim_options *o)
{
    const vf_status rc = vf_params_validate(p, VF_PARAM_ALL, NULL);
    if (rc != VF_OK)
        return rc;
    if (!(o->gap_m >= 0.0) || !isfinite(o->gap_m) || o->cycles < 1 ||
        o->tail_cycles < 1 || o->tail_cycles > o->cycles ||
        o->samples_per_cycle < 0 || o->samples_per_cycle > 1000000 ||
        o->max_events_per_cycle < 1 || !(o->start_theta_rad >= 0.0) ||
        !isfinite(o->start_theta_rad) || !(o->start_deformation_m >= 0.0) ||
        !isfinite(o->start_deformation_m) ||
        (o->start_deformation_m > 0.0 && (o->gap_m != 0.0 || o->target == VF_TARGET_NONE)) ||
        (o->target == VF_TARGET_OBJECT && !(p->object_mass_kg > 0.0)) ||
        (o->target != VF_TARGET_WALL && o->target != VF_TARGET_OBJECT &&
         o->target != VF_TARGET_NONE))
        return VF_ERR_INVALID_INPUT;
    return VF_OK;
}

/* the model's constants from the parameters and the target of the run */
static void model_setup(const vf_params *p, const vf_sim_options *o, model *m)
{
    m->M = p->M_kg;
    m->MO = p->object_mass_kg;
    m->k = p->k_n_per_m;
    m->b = p->b_n_s_per_m;
    m->mus_f = p->mu_static_forward;
    m->muk_f = p->mu_kinetic_forward;
    m->mus_b = p->mu_static_backward;
    m->muk_b = p->mu_kinetic_backward;
    m->omuk = p->object_mu_kinetic;
    m->g = p->g_m_s2;
    m->w = p->omega_rad_s;
    m->A = vf_drive_amplitude_n(p);
    m->W = vf_weight_n(p);
    m->muMOg_s = p->object_mu_static * p->object_mass_kg * p->g_m_s2;
    m->muMOg_k = p->object_mu_kinetic * p->object_mass_kg * p->g_m_s2;
    const int carry = o->target == VF_TARGET_NONE && o->carry_object;
    m->Mfree = carry ? m->M + m->MO : m->M;
    m->carry_s = carry ? m->muMOg_s : 0.0;
    m->carry_k = carry ? m->muMOg_k : 0.0;
    m->ratio = m->MO / (m->M + m->MO);
    m->mred = m->M * m->MO / (m->M + m->MO);
    m->target = o->target;
}

/* What the event loop carries from one phase to the next. */
typedef struct {
    model m;
    const vf_sim_options *o;
    vf_sim_callback cb;
    void *user;
    double T;               /* the actuation period, s */
    long tail_start;        /* the first cycle of the tail */
    state st;
    double phi;             /* angle within the current cycle, rad */
    long cycle, events_this_cycle, zero_run;
    int sample_i;           /* the next uniform sample of this cycle */
    int tip_out;            /* apart since the last separation (or the start) */
    double force_integral;  /* of the force over the tail so far, N s */
    double x_tail_start;    /* platform position at the start of the tail, m */
    vf_sim_summary sum;
    vf_sim_row row;
} run;

/* hands one row to the callback: VF_ERR_INTERRUPTED if it asks to stop */
static vf_status report_row(run *r, const state *st, long cycle, double phi,
                            vf_sim_event ev)
{
    fill_row(&r->m, st, cycle, phi, ev, &r->row);
    return r->cb(r->user, &r->row) ? VF_ERR_INTERRUPTED : VF_OK;
}

/* The run at t = 0: the model, the state at rest at the starting angle,
 * the summary's starting values and the start row. */
static vf_status run_start(const vf_params *p, const vf_sim_options *o,
                           vf_sim_callback cb, void *user, run *r)
{
    model_setup(p, o, &r->m);
    const model *m = &r->m;
    r->o = o;
    r->cb = cb;
    r->user = user;
    r->T = VF_TWO_PI / m->w;
    r->st = (state){-o->gap_m, 0.0, 0.0, 0.0, 0, 0, 0};
    r->phi = fmod(o->start_theta_rad, VF_TWO_PI);
    if (o->start_deformation_m > 0.0) {
        r->st.xM = o->start_deformation_m;
        r->st.contact = 1;
    }
    r->st.mM = classify_platform(m, r->phi, contact_force(m, &r->st));
    r->st.mO = classify_object(m, contact_force(m, &r->st));

    r->sum = (vf_sim_summary){0};
    r->sum.force_min_n = INFINITY;
    r->sum.force_max_n = -INFINITY;
    r->sum.cycles = o->cycles;
    r->sum.tail_cycles = o->tail_cycles;
    r->tail_start = o->cycles - o->tail_cycles;
    r->force_integral = 0.0;
    r->x_tail_start = r->st.xM;

    if (cb && report_row(r, &r->st, 0, r->phi, VF_EV_START) != VF_OK)
        return VF_ERR_INTERRUPTED;
    const int spc = o->samples_per_cycle;
    /* the first uniform sample at or after the starting angle */
    r->sample_i = spc > 0 ? (int)ceil(r->phi / (VF_TWO_PI / spc)) : 0;
    r->cycle = 0;
    r->events_this_cycle = 0;
    r->zero_run = 0;
    r->tip_out = o->gap_m > 0.0;
    return VF_OK;
}

/* The closed forms of the current phase and where it ends: the earliest
 * first crossing of its event functions, else the end of the cycle. */
static vf_status next_event(const run *r, vf_signal *xM, vf_signal *xO,
                            double *tau_s, int *kind)
{
    const model *m = &r->m;
    const vf_status rc = build_phase(m, &r->st, r->phi, xM, xO);
    if (rc != VF_OK)
        return rc;
    watch wl[8];
    const int nw = build_watches(m, &r->st, r->phi, xM, xO, wl);
    const double tau_h = (VF_TWO_PI - r->phi) / m->w;
    double tau = tau_h;
    int first = EK_HORIZON;
    for (int i = 0; i < nw; ++i) {
        double root;
        const vf_signal_result c = vf_signal_first_crossing(&wl[i].g, 1.0, tau, &root);
        if (c < 0) /* no decision: the next event cannot be placed */
            return vf_signal_status(c);
        if (c == VF_SIGNAL_CROSSING && root < tau) {
            tau = root;
            first = wl[i].kind;
        }
    }
    *tau_s = tau;
    *kind = first;
    return VF_OK;
}

/* The force over the phase: k d + b d' while in contact, else 0; its
 * largest value over the whole run (the transient can exceed the tail),
 * its range and mean over the tail. */
static vf_status phase_force(run *r, const vf_signal *xM, const vf_signal *xO,
                             double tau, int in_tail)
{
    const model *m = &r->m;
    double fmin = 0.0, fmax = 0.0;
    if (r->st.contact) {
        vf_signal d = *xM, dd, F;
        vf_signal_axpy(-1.0, xO, &d);
        vf_signal_deriv(&d, &dd);
        vf_signal_zero(&F, d.alpha_1_s, d.wn2_1_s2, m->w);
        vf_signal_axpy(m->k, &d, &F);
        vf_signal_axpy(m->b, &dd, &F);
        double tmax = 0.0;
        const vf_signal_result c = vf_signal_range(&F, 0.0, tau, &fmin, &fmax, NULL, &tmax);
        if (c < 0)
            return vf_signal_status(c);
        /* the loss watch ends the phase where k d + b d' falls to 0,
         * so a lower value is a touch of 0 within rounding, which
         * the force law makes 0; anything deeper would mean the
         * watch and the range disagree */
        if (fmin < -vf_signal_rounding_level(&F, 0.0, tau))
            return VF_ERR_PRECISION;
        if (fmin < 0.0)
            fmin = 0.0;
        if (in_tail)
            r->force_integral += vf_signal_integral(&F, 0.0, tau);
        if (fmax > r->sum.force_peak_n) {
            r->sum.force_peak_n = fmax;
            r->sum.t_peak_s = (r->cycle * VF_TWO_PI + r->phi) / m->w + tmax;
        }
    }
    if (in_tail) {
        if (fmin < r->sum.force_min_n)
            r->sum.force_min_n = fmin;
        if (fmax > r->sum.force_max_n)
            r->sum.force_max_n = fmax;
    }
    return VF_OK;
}

/* the uniform samples inside [phi, phi + w tau), to the callback */
static vf_status report_samples(run *r, const vf_signal *xM, const vf_signal *xO,
                                double tau, int kind)
{
    const model *m = &r->m;
    const int spc = r->o->samples_per_cycle;
    if (!r->cb || !(spc > 0))
        return VF_OK;
    const double phi_end = r->phi + m->w * tau;
    while (r->sample_i < spc) {
        const double phis = r->sample_i * (VF_TWO_PI / spc);
        if (!(phis < phi_end) && kind != EK_HORIZON)
            break;
        state ss = r->st;
        state_at(xM, xO, (phis - r->phi) / m->w, &ss);
        if (report_row(r, &ss, r->cycle, phis, VF_EV_SAMPLE) != VF_OK)
            return VF_ERR_INTERRUPTED;
        ++r->sample_i;
    }
    return VF_OK;
}

/* the phase reached the end of its cycle: the next cycle starts */
static void next_cycle(run *r)
{
    ++r->cycle;
    r->phi = 0.0;
    r->sample_i = 0;
    r->events_this_cycle = 0;
    r->zero_run = 0;
    if (r->cycle == r->tail_start)
        r->x_tail_start = r->st.xM;
}

/* The angle moves on to the event; VF_ERR_EVENT_LIMIT if the events
 * chatter (too many in a cycle, or a long run of phases of no length). */
static vf_status advance_to_event(run *r, double tau)
{
    r->phi += r->m.w * tau;
    if (r->phi >= VF_TWO_PI) /* rounding at the very end of a cycle */
        r->phi = nextafter(VF_TWO_PI, 0.0);
    r->zero_run = (tau <= 1e-12 * r->T) ? r->zero_run + 1 : 0;
    if (r->zero_run > 64 || ++r->events_this_cycle > r->o->max_events_per_cycle)
        return VF_ERR_EVENT_LIMIT;
    return VF_OK;
}

/* The switch an event of this kind makes to the modes, the contact and
 * the counts; the event a row reports (VF_EV_SAMPLE: none to report). */
static vf_sim_event take_event(run *r, int kind, int in_tail)
{
    const model *m = &r->m;
    state *st = &r->st;
    const double theta = r->phi;
    vf_sim_event ev = VF_EV_SAMPLE;
    switch (kind) {
    case EK_PSTOP:
        st->vM = 0.0;
        st->mM = classify_platform(m, theta, contact_force(m, st));
        ev = VF_EV_PLATFORM_STOP;
        break;
    case EK_PBREAK_F:
    case EK_PBREAK_R:
        st->vM = 0.0;
        st->mM = (kind == EK_PBREAK_F) ? 1 : -1;
        ev = VF_EV_PLATFORM_BREAK;
        break;
    case EK_OSTOP:
        st->vO = 0.0;
        st->mO = classify_object(m, contact_force(m, st));
        ev = VF_EV_OBJECT_STOP;
        break;
    case EK_OBREAK:
        st->vO = 0.0;
        st->mO = 1;
        ev = VF_EV_OBJECT_BREAK;
        break;
    case EK_LOSS:
        st->contact = 0;
        ++r->sum.contact_losses;
        /* without damping the force falls to 0 with the deformation:
         * the tip leaves at once (with damping, d > 0 here and EK_GEOM
         * marks the separation if d does fall through 0) */
        if (st->xM - st->xO <= 0.0)
            count_separation(&r->sum, in_tail, &r->tip_out);
        ev = VF_EV_CONTACT_LOSS;
        break;
    case EK_MAKE:
    case EK_REENGAGE:
        st->contact = 1;
        r->tip_out = 0;
        ++r->sum.contacts_made;
        if (in_tail)
            ++r->sum.tail_contacts_made;
        ev = VF_EV_CONTACT_MADE;
        break;
    case EK_GEOM: /* d fell through 0 out of contact: the tip leaves */
        count_separation(&r->sum, in_tail, &r->tip_out);
        break;
    default:
        break;
    }
    return ev;
}

/* After an event of this kind: the bodies still stuck that the new force
 * breaks away, and a contact that starts without an impact. */
static void settle_modes(run *r, int kind)
{
    const model *m = &r->m;
    state *st = &r->st;
    const double theta = r->phi;
    /* a change of force can break a body that was stuck */
    if (kind != EK_PBREAK_F && kind != EK_PBREAK_R && kind != EK_PSTOP &&
        st->mM == 0) {
        const int c = classify_platform(m, theta, contact_force(m, st));
        if (c)
            st->mM = c;
    }
    if (kind != EK_OBREAK && kind != EK_OSTOP && st->mO == 0 &&
        classify_object(m, contact_force(m, st)))
        st->mO = 1;
    /* touching at rest relative to the object (d = d' = 0, the --gap 0
     * start) and now moving into it: the force law acts from here on */
    if (m->target != VF_TARGET_NONE && !st->contact && st->xM - st->xO == 0.0 &&
        st->vM - st->vO == 0.0 && (st->mM > 0 || st->mO < 0))
        st->contact = 1;
}

/* One phase: from the current state to its first event or the end of
 * its cycle, with the force statistics, the samples and the event row. */
static vf_status step_phase(run *r)
{
    vf_signal xM, xO;
    double tau = 0.0;
    int kind = EK_HORIZON;
    vf_status rc = next_event(r, &xM, &xO, &tau, &kind);
    if (rc != VF_OK)
        return rc;
    const int in_tail = r->cycle >= r->tail_start;
    if ((rc = phase_force(r, &xM, &xO, tau, in_tail)) != VF_OK)
        return rc;
    if ((rc = report_samples(r, &xM, &xO, tau, kind)) != VF_OK)
        return rc;
    state_at(&xM, &xO, tau, &r->st);
    if (kind == EK_HORIZON) {
        next_cycle(r);
        return VF_OK;
    }
    if ((rc = advance_to_event(r, tau)) != VF_OK)
        return rc;
    const vf_sim_event ev = take_event(r, kind, in_tail);
    settle_modes(r, kind);
    if (ev != VF_EV_SAMPLE) {
        ++r->sum.events;
        if (r->cb)
            return report_row(r, &r->st, r->cycle, r->phi, ev);
    }
    return VF_OK;
}

/* The summary's means and rates over the tail, checked: VF_ERR_PRECISION
 * if rounding made it no result. */
static vf_status finish_summary(run *r)
{
    const vf_sim_options *o = r->o;
    const double T = r->T;
    vf_sim_summary *sum = &r->sum;
    const double tail_time = o->tail_cycles * T;
    sum->force_mean_n = r->force_integral / tail_time;
    sum->impacts_per_s = sum->tail_contacts_made / tail_time;
    sum->drift_per_cycle_m = (r->st.xM - r->x_tail_start) / o->tail_cycles;
    sum->x_platform_end_m = r->st.xM;
    sum->t_end_s = o->cycles * T;
    sum->speed_m_s = sum->drift_per_cycle_m / T;
    /* an ok summary is finite with 0 <= min <= mean <= max: anything else
     * is rounding that swamped the closed forms, never a result. The mean
     * is a sum of phase integrals over the tail: it may pass a bound it
     * equals (a force constant over the tail) by the rounding of that sum */
    const double mean_tol = 1e-12 * sum->force_max_n;
    if (!isfinite(sum->force_mean_n) || !isfinite(sum->force_min_n) ||
        !isfinite(sum->force_max_n) || !isfinite(sum->impacts_per_s) ||
        !isfinite(sum->drift_per_cycle_m) || !isfinite(sum->x_platform_end_m) ||
        !(0.0 <= sum->force_min_n && sum->force_min_n <= sum->force_max_n) ||
        !(sum->force_peak_n >= sum->force_max_n) ||
        !(sum->force_mean_n >= sum->force_min_n - mean_tol &&
          sum->force_mean_n <= sum->force_max_n + mean_tol))
        return VF_ERR_PRECISION;
    sum->tail_attached = o->target != VF_TARGET_NONE && sum->force_min_n > 0.0;
    return VF_OK;
}

static vf_status simulate(const vf_params *p, const vf_sim_options *o, vf_sim_callback cb,
                          void *user, vf_sim_summary *out)
{
    vf_status rc = check_options(p, o);
    if (rc != VF_OK)
        return rc;
    run r;
    if ((rc = run_start(p, o, cb, user, &r)) != VF_OK)
        return rc;
    while (r.cycle < o->cycles)
        if ((rc = step_phase(&r)) != VF_OK)
            return rc;
    if ((rc = finish_summary(&r)) != VF_OK)
        return rc;
    if (out)
        *out = r.sum;
    return VF_OK;
}
