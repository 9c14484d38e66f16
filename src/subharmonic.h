/* subharmonic.h - pushes that repeat only every n > 1 actuation cycles,
 * recognised in the discovery simulation where no one-cycle push exists
 * (subharmonic.c; docs/model.md section 8). Not installed. */
#ifndef VIBROFORCE_SUBHARMONIC_H
#define VIBROFORCE_SUBHARMONIC_H

#include "vibroforce/sim.h"
#include "vibroforce/steady.h"

/* the last cycles of a run, watched at the start of each cycle: lcm(1..8),
 * a multiple of most periods tried; the longest tried repeats 21 times */
#define VF_WATCH_CYCLES 840
#define VF_WATCH_MAX_PERIOD 40

typedef struct vf_section_watch {
    long n;                            /* sections logged (VF_WATCH_CYCLES if complete) */
    double d_m[VF_WATCH_CYCLES];       /* deformation at the start of each cycle */
    double v_m_s[VF_WATCH_CYCLES];     /* platform velocity there */
    int mode[VF_WATCH_CYCLES];         /* platform mode there */
    long contact_events;               /* contact lost or made over the watched cycles */
    vf_sim_summary sum;                /* the run's summary, its tail the watched cycles */
    int have_sum;
    vf_sim_options run;                /* the run's options, to run it again */
} vf_section_watch;

/* If the watched cycles repeat with a period n in 2..40 (and no shorter
 * one) to 1e-9 of their scale, with the contact held throughout: fills
 * *out (status VF_ERR_SUBHARMONIC, period_cycles n, the force mean, min,
 * max and ripple over whole periods, from the run itself or, where n does
 * not divide 840, from the same run again with its tail cut to a multiple
 * of n; the cycle variables NaN) and returns n; else returns 0 and leaves
 * *out alone. */
int vf_subharmonic_classify(const vf_params *p, const vf_section_watch *w, vf_steady *out);

#endif
