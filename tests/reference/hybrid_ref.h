/* hybrid_ref.h - TEST-ONLY reference for the hybrid model of docs/model.md
 * section 3 (docs/model.md): the equations of motion integrated numerically by SUNDIALS
 * CVODE (Adams, Newton, rtol 1e-12) with CVODE's own root finding for every
 * mode switch. It shares no code with src/sim.c or src/signal.c, so it is
 * an independent check of the closed forms and the event logic. */
#ifndef VF_TEST_HYBRID_REF_H
#define VF_TEST_HYBRID_REF_H

#include "vibroforce/params.h"

/* REF_CARRY: the free platform carrying the object (eq 5): inertia
 * M + M_O, the object's friction mu_O M_O g added to the platform's. */
typedef enum { REF_WALL = 0, REF_OBJECT = 1, REF_NONE = 2, REF_CARRY = 3 } ref_target;

typedef struct ref_event {
    double t_s, theta_rad; /* absolute */
    int kind;              /* 1 platform stop, 2 platform break, 3 object stop,
                              4 object break, 5 contact loss, 6 contact made */
    int platform_mode;     /* after the event */
    double x_platform_m, v_platform_m_s;
} ref_event;

typedef void (*ref_event_cb)(void *user, const ref_event *e);

typedef struct ref_summary {
    double force_mean_n;      /* exact (quadrature) mean over the tail */
    double drift_per_cycle_m; /* platform displacement per cycle over the tail */
    long contact_losses;
    long separations;         /* the tip left the object: d fell below 0 */
    long events;
    double x_platform_end_m, x_object_end_m;
    int ok;                   /* 0 if CVODE failed */
} ref_summary;

/* Integrates `cycles` cycles from rest (platform gap_m behind the object). */
void ref_simulate(const vf_params *p, ref_target target, double gap_m,
                  long cycles, long tail_cycles, double rtol, ref_event_cb cb,
                  void *user, ref_summary *out);

/* One ODE m y'' + c y' + k y = F0 + Fc cos(th0 + w t) + Fs sin(th0 + w t)
 * from y0, v0, sampled at n increasing times t[i]: y, y', y'' into
 * out[3 i + 0..2], and the running integral of y into integral[i] (may be
 * NULL). Returns 0 on success. */
int ref_oscillator(double m, double c, double k, double F0, double Fc,
                   double Fs, double w, double th0, double y0, double v0,
                   const double *t, int n, double rtol, double *out,
                   double *integral);

/* The free platform's first forward slip from rest at angle theta_s in
 * normalised form (docs/model.md section 2): y'' = rho (sin - mu cos) - mu in the
 * angle; returns the angle where its velocity returns to 0. */
double ref_free_slip_end(double rho, double mu, double theta_s, double rtol);

#endif
