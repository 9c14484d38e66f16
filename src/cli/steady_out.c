/* steady_out.c - text and JSON for a steady state (eqs 22-30). */
#include "steady_out.h"

#include <math.h>
#include <string.h>

void cli_json_steady(cli_json *j, const vf_steady *s)
{
    cli_json_str(j, "status", vf_status_str(s->status));
    cli_json_steady_fields(j, s);
}

static void steady_values(cli_json *j, const vf_steady *s);

void cli_json_steady_fields(cli_json *j, const vf_steady *s)
{
    /* a rejected root is not a result: null in every result key, and the
     * root under "rejected" for diagnosis; a push of n cycles has its
     * simulated forces under "subharmonic" */
    cli_json_int(j, "period_cycles", s->period_cycles);
    if (s->status == VF_OK) {
        steady_values(j, s);
        return;
    }
    vf_steady none = *s;
    none.x1_m = none.x2_m = none.x3_m = NAN;
    none.theta1_rad = none.theta2_rad = none.theta3_rad = NAN;
    none.force_mean_n = none.force_mean_eq30_n = none.force_min_n = none.force_max_n = NAN;
    none.ripple = none.residual_norm = NAN;
    steady_values(j, &none);
    if (s->status == VF_ERR_SUBHARMONIC) {
        cli_json_key(j, "subharmonic");
        cli_json r;
        cli_json_begin(&r, j->f);
        cli_json_int(&r, "period_cycles", s->period_cycles);
        cli_json_num(&r, "force_mean_n", s->force_mean_n);
        cli_json_num(&r, "force_min_n", s->force_min_n);
        cli_json_num(&r, "force_max_n", s->force_max_n);
        cli_json_num(&r, "ripple", s->ripple);
        cli_json_str(&r, "source", "simulator");
        fputc('}', j->f);
    } else if (isfinite(s->x1_m) || isfinite(s->force_mean_n)) {
        cli_json_key(j, "rejected");
        cli_json r;
        cli_json_begin(&r, j->f);
        steady_values(&r, s);
        cli_json_str(&r, "cycle_shape", s->cycle_shape);
        fputc('}', j->f);
    }
}

static void steady_values(cli_json *j, const vf_steady *s)
{
    cli_json_num(j, "x1_m", s->x1_m);
    cli_json_num(j, "x2_m", s->x2_m);
    cli_json_num(j, "x3_m", s->x3_m);
    cli_json_num(j, "theta1_rad", s->theta1_rad);
    cli_json_num(j, "theta2_rad", s->theta2_rad);
    cli_json_num(j, "theta3_rad", s->theta3_rad);
    cli_json_num(j, "force_mean_n", s->force_mean_n);
    cli_json_num(j, "force_mean_eq30_n", s->force_mean_eq30_n);
    cli_json_num(j, "force_min_n", s->force_min_n);
    cli_json_num(j, "force_max_n", s->force_max_n);
    cli_json_num(j, "ripple", s->ripple);
    cli_json_num(j, "residual_norm", s->residual_norm);
    cli_json_int(j, "iterations", s->iterations);
}

static const char *mode_name(int m)
{
    return m > 0 ? "fwd" : (m < 0 ? "rev" : "stick");
}

void cli_json_cycle(cli_json *j, const vf_steady *s)
{
    if (s->status != VF_OK) {
        /* no cycle to report (a rejected root's is under "rejected") */
        cli_json_str(j, "cycle_shape", "");
        cli_json_str(j, "stability", "unknown");
        cli_json_num(j, "return_map_slope", NAN);
        cli_json_num(j, "x1_rel_error_est", NAN);
        cli_json_key(j, "phases");
        fputs("[]", j->f);
        return;
    }
    cli_json_str(j, "cycle_shape", s->cycle_shape);
    cli_json_str(j, "stability", vf_stability_str(s->stability));
    cli_json_num(j, "return_map_slope", s->return_map_slope);
    cli_json_num(j, "x1_rel_error_est", s->x1_rel_error_est);
    cli_json_key(j, "phases");
    fputc('[', j->f);
    for (int i = 0; i < s->nphases; ++i) {
        cli_json e;
        if (i)
            fputs(", ", j->f);
        cli_json_begin(&e, j->f);
        cli_json_str(&e, "mode", mode_name(s->phase[i].mode));
        cli_json_num(&e, "theta_rad", s->phase[i].theta_rad);
        cli_json_num(&e, "x_m", s->phase[i].x_m);
        fputc('}', j->f);
    }
    fputc(']', j->f);
}

void cli_print_steady(FILE *f, const vf_steady *s, int in)
{
    const double deg = 180.0 / CLI_PI;
    fprintf(f, "%*sstatus            %s: %s\n", in, "", vf_status_str(s->status),
            vf_status_message(s->status));
    if (s->status == VF_ERR_SUBHARMONIC) {
        fprintf(f, "%*speriod            %d actuation cycles (the simulator's orbit)\n", in, "",
                s->period_cycles);
        fprintf(f, "%*sforce mean        %.9g N (over whole periods)\n", in, "", s->force_mean_n);
        fprintf(f, "%*sforce min / max   %.9g / %.9g N, ripple %.4g %%\n", in, "", s->force_min_n,
                s->force_max_n, 100.0 * s->ripple);
        return;
    }
    if (isnan(s->x1_m))
        return;
    if (s->status != VF_OK)
        fprintf(f, "%*s(the rejected root, for diagnosis:)\n", in, "");
    fprintf(f, "%*sx1, x2, x3        %.9e, %.9e, %.9e m\n", in, "", s->x1_m, s->x2_m, s->x3_m);
    fprintf(f, "%*stheta1, 2, 3      %.9f, %.9f, %.9f rad (%.4f, %.4f, %.4f deg)\n", in, "",
            s->theta1_rad, s->theta2_rad, s->theta3_rad, s->theta1_rad * deg,
            s->theta2_rad * deg, s->theta3_rad * deg);
    if (isnan(s->force_mean_eq30_n))
        fprintf(f, "%*sforce mean        %.9g N (exact period mean)\n", in, "", s->force_mean_n);
    else
        fprintf(f, "%*sforce mean        %.9g N (exact period mean); eq 30 gives %.9g N\n", in,
                "", s->force_mean_n, s->force_mean_eq30_n);
    fprintf(f, "%*sforce min / max   %.9g / %.9g N, ripple %.4g %%\n", in, "", s->force_min_n,
            s->force_max_n, 100.0 * s->ripple);
    fprintf(f, "%*sresidual norm     %.2e after %d iterations\n", in, "", s->residual_norm,
            s->iterations);
    if (s->nphases > 0) {
        fprintf(f, "%*scycle             %s", in, "", s->cycle_shape);
        if (s->stability != VF_STABILITY_UNKNOWN)
            fprintf(f, ", %s (return map slope %.6g)", vf_stability_str(s->stability),
                    s->return_map_slope);
        fputc('\n', f);
        if (s->nphases != 3 || strcmp(s->cycle_shape, "stick-fwd-rev") != 0)
            for (int i = 0; i < s->nphases; ++i)
                fprintf(f, "%*s  %-6s from %.9f rad at x = %.9e m\n", in, "",
                        mode_name(s->phase[i].mode), s->phase[i].theta_rad, s->phase[i].x_m);
    }
    if (s->status == VF_OK && isfinite(s->x1_rel_error_est) &&
        (s->x1_rel_error_est > 1e-9 || fabs(fabs(s->return_map_slope) - 1.0) < 1e-3))
        fprintf(f, "%*sx1 error est.     %.2g relative (the return map slope is %s1: "
                   "the cycle is ill-conditioned)\n",
                in, "", s->x1_rel_error_est,
                fabs(fabs(s->return_map_slope) - 1.0) < 1e-3 ? "within 1e-3 of " : "close to ");
}
