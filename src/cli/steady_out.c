/* steady_out.c - text and JSON for a steady state (eqs 22-30). */
#include "steady_out.h"

#include <math.h>

void cli_json_steady(cli_json *j, const vf_steady *s)
{
    cli_json_str(j, "status", vf_status_str(s->status));
    cli_json_steady_fields(j, s);
}

void cli_json_steady_fields(cli_json *j, const vf_steady *s)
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

void cli_print_steady(FILE *f, const vf_steady *s, int in)
{
    const double deg = 180.0 / 3.14159265358979323846;
    fprintf(f, "%*sstatus            %s: %s\n", in, "", vf_status_str(s->status),
            vf_status_message(s->status));
    if (isnan(s->x1_m))
        return;
    if (s->status != VF_OK)
        fprintf(f, "%*s(the rejected root, for diagnosis:)\n", in, "");
    fprintf(f, "%*sx1, x2, x3        %.9e, %.9e, %.9e m\n", in, "", s->x1_m, s->x2_m, s->x3_m);
    fprintf(f, "%*stheta1, 2, 3      %.9f, %.9f, %.9f rad (%.4f, %.4f, %.4f deg)\n", in, "",
            s->theta1_rad, s->theta2_rad, s->theta3_rad, s->theta1_rad * deg,
            s->theta2_rad * deg, s->theta3_rad * deg);
    fprintf(f, "%*sforce mean        %.9g N (exact period mean); eq 30 gives %.9g N\n", in, "",
            s->force_mean_n, s->force_mean_eq30_n);
    fprintf(f, "%*sforce min / max   %.9g / %.9g N, ripple %.4g %%\n", in, "", s->force_min_n,
            s->force_max_n, 100.0 * s->ripple);
    fprintf(f, "%*sresidual norm     %.2e after %d iterations\n", in, "", s->residual_norm,
            s->iterations);
}
