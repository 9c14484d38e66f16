/* subharmonic.c - a steady push that repeats only every n actuation cycles
 * (docs/model.md section 8, "pushes that repeat every n cycles").
 *
 * The cycle conditions (22)-(27), and the general shapes of cycle.c, ask
 * for a push that repeats every cycle. With direction-dependent static
 * friction (a high backward static coefficient over low kinetic ones) the
 * platform can settle instead into an orbit of period n > 1: for example
 * stick, reverse slip, stick over three cycles, the deformation at the
 * start of each cycle taking three values in turn. No one-cycle root
 * exists there, and the solver would say only not_converged.
 *
 * The longest discovery run of the simulator (cycle.c, 2400 cycles, exact
 * between events) logs the state at the start of each of its last 840
 * cycles (deformation, velocity, mode). This file decides from that log:
 * if the section repeats with a period n in 2..40 to 1e-9 of its own
 * scale over all of them, the contact held, and no shorter period fits,
 * the push is subharmonic with period n; its mean, min and max force are
 * the simulator's over a whole number of periods: those 840 cycles where
 * n divides 840 (every n up to 8, and 10, 12, 14, 15, 20, ...), else the
 * same run again (the simulator is deterministic) with its last 840 - r
 * cycles as the tail, r = 840 mod n.
 */
#include "subharmonic.h"

#include <math.h>

#include "cycle.h"

#define SECTION_TOL 1e-9

/* 1 if the sections repeat with period n over the whole log */
static int repeats(const vf_section_watch *w, long n, double dscale, double vscale)
{
    for (long j = n; j < w->n; ++j)
        if (w->mode[j] != w->mode[j - n] ||
            fabs(w->d_m[j] - w->d_m[j - n]) > SECTION_TOL * dscale ||
            fabs(w->v_m_s[j] - w->v_m_s[j - n]) > SECTION_TOL * vscale)
            return 0;
    return 1;
}

int vf_subharmonic_classify(const vf_params *p, const vf_section_watch *w, vf_steady *out)
{
    if (w->n != VF_WATCH_CYCLES || !w->have_sum || w->contact_events != 0 ||
        w->sum.tail_contacts_made != 0 || w->sum.tail_cycles != VF_WATCH_CYCLES ||
        !(w->sum.force_min_n > 0.0) || !isfinite(w->sum.force_max_n))
        return 0;
    double dscale = 0.0, vscale = 0.0;
    for (long j = 0; j < w->n; ++j) {
        dscale = fmax(dscale, fabs(w->d_m[j]));
        vscale = fmax(vscale, fabs(w->v_m_s[j]));
    }
    /* the velocity's scale: at least what the drive gives in a cycle */
    vscale = fmax(vscale, vf_drive_amplitude_n(p) / (p->M_kg * p->omega_rad_s));
    int period = 0;
    for (long n = 1; n <= VF_WATCH_MAX_PERIOD && !period; ++n)
        if (repeats(w, n, dscale, vscale))
            period = (int)n;
    if (period < 2)
        return 0;
    vf_sim_summary sum = w->sum;
    const long r = VF_WATCH_CYCLES % period;
    if (r) {
        vf_sim_options o = w->run;
        o.cycles -= r;
        o.tail_cycles = VF_WATCH_CYCLES - r;
        o.samples_per_cycle = 0;
        if (vf_simulate(p, &o, NULL, NULL, &sum) != VF_OK || sum.tail_contacts_made != 0 ||
            !(sum.force_min_n > 0.0))
            return 0;
    }
    vf_steady_clear(out, p->omega_rad_s);
    out->status = VF_ERR_SUBHARMONIC;
    out->period_cycles = period;
    out->force_mean_n = sum.force_mean_n;
    out->force_min_n = sum.force_min_n;
    out->force_max_n = sum.force_max_n;
    out->ripple = (sum.force_max_n - sum.force_min_n) / sum.force_mean_n;
    return period;
}
