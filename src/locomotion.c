/* locomotion.c - the free platform's steady cycle and speed (locomotion.h;
 * docs/model.md section 2): the event-driven simulator (sim.c, target
 * none) run until the state at the start of a cycle repeats, and the
 * phases of the cycle that repeated.
 */
#include "vibroforce/locomotion.h"

#include <math.h>
#include <string.h>

#include "cycle.h"
#include "internal.h"
#include "vibroforce/sim.h"

#define MAX_CYCLES 256

typedef struct {
    long cycle;      /* cycles whose start has been seen */
    double v, x;     /* the state at the start of the last one */
    int mode;
    double v_scale;
    int periodic;
    double drift;
    long settled;
    /* the switches of the current cycle */
    int n, overflow;
    int mode_ev[VF_CYCLE_MAX_PHASES];
    double theta_ev[VF_CYCLE_MAX_PHASES], x_ev[VF_CYCLE_MAX_PHASES];
    /* those of the cycle that repeated */
    int nlast;
    int mode_last[VF_CYCLE_MAX_PHASES];
    double theta_last[VF_CYCLE_MAX_PHASES], x_last[VF_CYCLE_MAX_PHASES];
    double x_start_last;
} watch;

/* sees the switches, and the state at theta = 0 of every cycle; stops
 * once that repeats */
static int on_row(void *user, const vf_sim_row *r)
{
    watch *w = user;
    if (r->event == VF_EV_PLATFORM_STOP || r->event == VF_EV_PLATFORM_BREAK) {
        if (w->n < VF_CYCLE_MAX_PHASES) {
            w->mode_ev[w->n] = r->platform_mode;
            w->theta_ev[w->n] = r->theta_rad;
            w->x_ev[w->n] = r->x_platform_m;
            w->n++;
        } else {
            w->overflow = 1;
        }
        return 0;
    }
    if (r->event != VF_EV_SAMPLE)
        return 0;
    if (w->cycle >= 1 && r->platform_mode == w->mode &&
        fabs(r->v_platform_m_s - w->v) <= 1e-12 * w->v_scale) {
        w->periodic = !w->overflow;
        w->drift = r->x_platform_m - w->x;
        w->settled = r->cycle;
        w->nlast = w->n;
        memcpy(w->mode_last, w->mode_ev, sizeof w->mode_ev);
        memcpy(w->theta_last, w->theta_ev, sizeof w->theta_ev);
        memcpy(w->x_last, w->x_ev, sizeof w->x_ev);
        w->x_start_last = w->x;
        return 1;
    }
    w->cycle++;
    w->v = r->v_platform_m_s;
    w->x = r->x_platform_m;
    w->mode = r->platform_mode;
    w->n = 0;
    w->overflow = 0;
    return 0;
}

/* a slip moves the platform by ~ 2 m r / M: 1e-12 of that is rounding */
double vf_drift_rounding_m(const vf_params *p)
{
    return 1e-12 * 2.0 * p->m_kg * p->r_m / p->M_kg;
}

vf_status vf_locomotion_compute(const vf_params *p, double MO, vf_locomotion *out)
{
    memset(out, 0, sizeof *out);
    out->drift_per_cycle_m = out->speed_m_s = NAN;
    unsigned mask = VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_OMEGA);
    if (MO > 0.0)
        mask |= VF_PARAM_OBJECT_FRICTION;
    vf_status rc = vf_params_validate(p, mask, NULL);
    if (rc != VF_OK)
        return out->status = rc;
    if (!(MO >= 0.0) || !isfinite(MO))
        return out->status = VF_ERR_INVALID_INPUT;
    vf_params q = *p;
    q.object_mass_kg = MO;
    vf_sim_options o;
    vf_sim_options_default(&o);
    o.target = VF_TARGET_NONE;
    o.carry_object = MO > 0.0;
    o.cycles = MAX_CYCLES;
    o.tail_cycles = 1;
    o.samples_per_cycle = 1; /* the row at theta = 0 of every cycle */
    watch w;
    memset(&w, 0, sizeof w);
    w.v_scale = vf_drive_amplitude_n(&q) / (q.M_kg * q.omega_rad_s);
    rc = vf_simulate(&q, &o, on_row, &w, NULL);
    if (rc != VF_OK && rc != VF_ERR_INTERRUPTED)
        return out->status = rc;
    out->cycles_to_settle = w.settled;
    if (!w.periodic)
        return out->status = VF_ERR_NOT_CONVERGED;
    out->drift_per_cycle_m = w.drift;
    out->speed_m_s = w.drift * q.omega_rad_s / VF_TWO_PI;
    const double tol = vf_drift_rounding_m(&q);
    out->direction = w.drift > tol ? 1 : (w.drift < -tol ? -1 : 0);
    /* the cycle from its first slip after a stick (else its first slip) */
    const int n = w.nlast;
    if (n > 0) {
        int first = 0;
        for (int i = 0; i < n; ++i)
            if (w.mode_last[i] != 0 && w.mode_last[(i + n - 1) % n] == 0) {
                first = i;
                break;
            }
        vf_cycle c;
        c.n = n;
        for (int k = 0; k < n; ++k) {
            const int i = (first + k) % n;
            const int wrap = first + k >= n;
            c.mode[k] = w.mode_last[i];
            c.theta[k] = w.theta_last[i] + (wrap ? VF_TWO_PI : 0.0);
            c.x[k] = w.x_last[i] + (wrap ? w.drift : 0.0);
        }
        const double shift = VF_TWO_PI * floor(c.theta[0] / VF_TWO_PI);
        out->nphases = n;
        for (int k = 0; k < n; ++k) {
            out->phase[k].mode = c.mode[k];
            out->phase[k].theta_rad = c.theta[k] - shift;
            out->phase[k].x_m = c.x[k] - c.x[0];
        }
        vf_cycle_shape(&c, out->cycle_shape, sizeof out->cycle_shape);
    } else {
        memcpy(out->cycle_shape, "stick", sizeof "stick");
    }
    return out->status = VF_OK;
}
