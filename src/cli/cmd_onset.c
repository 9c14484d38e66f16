/* cmd_onset.c - `vibroforce onset`: omega_c_min of eq 7 in each direction,
 * the onset of net locomotion and of forward locomotion (docs/model.md
 * section 2) and the lift-off speed. */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "vibroforce/onset.h"

static const char help[] =
    "Usage: vibroforce onset [OPTION]...\n"
    "Speeds at which things start, for the platform carrying an object of mass\n"
    "--object-mass (default 0 here: the platform alone):\n"
    "  omega_c_min    eq 7: the drive first overcomes static friction (forward;\n"
    "                 with direction-dependent friction also backward)\n"
    "  omega_onset    forward net locomotion begins. With one coefficient the free\n"
    "                 platform's forward slip ends on the threshold of reverse slip\n"
    "                 there, so the two merge; below it the net displacement per\n"
    "                 cycle is zero. With any other friction law net locomotion\n"
    "                 begins at the first breakaway, forward or backward; the\n"
    "                 forward onset is then a breakaway speed or, where it has no\n"
    "                 closed form, the lowest speed at which the free platform's\n"
    "                 periodic motion drifts forward\n"
    "  omega_liftoff  A = W: above it the platform hops\n\n";

int cmd_onset(int argc, char **argv)
{
    static const struct option opts[] = {CLI_PARAM_OPTIONS, {0, 0, 0, 0}};
    cli_params cp;
    cli_params_init(&cp);
    int json = 0, c;
    while ((c = cli_getopt(argc, argv, opts, "onset")) != -1) {
        const int h = cli_common_option(&cp, c, optarg, &json, help);
        if (h == CLI_EXIT_HELP)
            return 0;
        if (h != CLI_HANDLED)
            return EXIT_BAD_INPUT;
    }
    if (cli_no_positionals(argc, argv, "onset") != 0)
        return EXIT_BAD_INPUT;
    const unsigned mask = VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_OBJECT_MASS) |
                          VF_PARAM_OBJECT_FRICTION;
    if (cli_params_finish(&cp, mask) != 0)
        return EXIT_BAD_INPUT;
    if (!(cp.p.mu_static_forward > 0.0) && !(cp.p.mu_static_backward > 0.0)) {
        cli_error("%s: must be > 0 for a stick-slip onset, got 0", cp.origin[VF_PARAM_MU_SF]);
        return EXIT_BAD_INPUT;
    }
    const double MO = cp.set[VF_PARAM_OBJECT_MASS] ? cp.p.object_mass_kg : 0.0;
    vf_onset on;
    const vf_status s = vf_onset_compute(&cp.p, MO, &on);
    if (s != VF_OK && s != VF_ERR_NO_LOCOMOTION) {
        cli_error("onset: %s", vf_status_message(s));
        return cli_exit_for(s);
    }
    const int single = on.method == VF_ONSET_MERGE;
    const char *dir = on.locomotion_direction > 0   ? "forward"
                      : on.locomotion_direction < 0 ? "backward"
                                                    : "none";
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", vf_status_str(s));
        cli_json_num(&j, "object_mass_kg", MO);
        cli_json_num(&j, "omega_c_min_rad_s", on.omega_c_min_rad_s);
        cli_json_num(&j, "theta_c_min_rad", on.theta_c_min_rad);
        cli_json_num(&j, "omega_onset_rad_s", on.omega_onset_rad_s);
        cli_json_num(&j, "omega_liftoff_rad_s", on.omega_liftoff_rad_s);
        cli_json_num(&j, "drive_ratio_onset", on.drive_ratio_onset);
        cli_json_num(&j, "theta_slip_start_rad", on.theta_slip_start_rad);
        cli_json_num(&j, "theta_slip_end_rad", on.theta_slip_end_rad);
        cli_json_num(&j, "omega_c_min_forward_rad_s", on.omega_c_min_rad_s);
        cli_json_num(&j, "omega_c_min_backward_rad_s", on.omega_c_min_backward_rad_s);
        cli_json_num(&j, "theta_c_min_backward_rad", on.theta_c_min_backward_rad);
        cli_json_num(&j, "omega_locomotion_rad_s", on.omega_locomotion_rad_s);
        cli_json_str(&j, "locomotion_direction", dir);
        cli_json_str(&j, "onset_method", vf_onset_method_str(on.method));
        cli_json_model(&j, &cp.p);
        cli_json_end(&j);
    } else if (single) {
        printf("object mass      M_O = %.6g kg\n", MO);
        printf("omega_c_min      %.10g rad/s   (eq 7, at theta = %.6f rad)\n",
               on.omega_c_min_rad_s, on.theta_c_min_rad);
        if (s == VF_OK)
            printf("omega_onset      %.10g rad/s   (net locomotion begins; A/W_eff = %.10f,\n"
                   "                 forward slip %.6f -> %.6f rad, reverse slip follows at once)\n",
                   on.omega_onset_rad_s, on.drive_ratio_onset, on.theta_slip_start_rad,
                   on.theta_slip_end_rad);
        else
            printf("omega_onset      none below lift-off: %s\n", vf_status_message(s));
        printf("omega_liftoff    %.10g rad/s   (A = W)\n", on.omega_liftoff_rad_s);
    } else {
        printf("object mass      M_O = %.6g kg\n", MO);
        printf("omega_c_min      %.10g rad/s   (eq 7 forward, mu_static_forward = %g, at theta = "
               "%.6f rad)\n",
               on.omega_c_min_rad_s, cp.p.mu_static_forward, on.theta_c_min_rad);
        printf("omega_c_min back %.10g rad/s   (eq 7 backward, mu_static_backward = %g, at theta "
               "= %.6f rad)\n",
               on.omega_c_min_backward_rad_s, cp.p.mu_static_backward,
               on.theta_c_min_backward_rad);
        if (on.locomotion_direction != 0)
            printf("locomotion       net locomotion begins at %.10g rad/s, %s (%s)\n",
                   on.omega_locomotion_rad_s, dir,
                   on.omega_locomotion_rad_s ==
                           fmin(on.omega_c_min_rad_s, on.omega_c_min_backward_rad_s)
                       ? "the first breakaway"
                       : "above both breakaways: the free platform's first drift");
        if (s == VF_OK && on.method == VF_ONSET_BREAKAWAY)
            printf("omega_onset      %.10g rad/s   (forward locomotion begins: the forward "
                   "breakaway, closed form)\n",
                   on.omega_onset_rad_s);
        else if (s == VF_OK)
            printf("omega_onset      %.10g rad/s   (forward locomotion begins; no closed form: "
                   "found from\n"
                   "                 the free platform's periodic motion, the lowest speed with "
                   "forward drift)\n",
                   on.omega_onset_rad_s);
        else
            printf("omega_onset      none below lift-off: %s\n", vf_status_message(s));
        printf("omega_liftoff    %.10g rad/s   (A = W)\n", on.omega_liftoff_rad_s);
    }
    return cli_exit_for(s);
}
