/* cmd_onset.c - `vibroforce onset`: omega_c_min of eq 7, the onset of net
 * locomotion (MODEL.md section 2) and the lift-off speed. */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "vibroforce/onset.h"

static const char help[] =
    "Usage: vibroforce onset [OPTION]...\n"
    "Speeds at which things start, for the platform carrying an object of mass\n"
    "--object-mass (default 0 here: the platform alone):\n"
    "  omega_c_min    eq 7: the drive first overcomes static friction\n"
    "  omega_onset    net locomotion begins: the free platform's forward slip\n"
    "                 ends on the threshold of reverse slip, so the two merge;\n"
    "                 below it the net displacement per cycle is zero\n"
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
    const unsigned mask = VF_PARAM_BIT(VF_PARAM_M) | VF_PARAM_BIT(VF_PARAM_m) |
                          VF_PARAM_BIT(VF_PARAM_r) | VF_PARAM_BIT(VF_PARAM_mu) |
                          VF_PARAM_BIT(VF_PARAM_g) | VF_PARAM_BIT(VF_PARAM_OBJECT_MASS);
    if (cli_params_finish(&cp, mask) != 0)
        return EXIT_BAD_INPUT;
    if (!(cp.p.mu > 0.0)) {
        cli_param_error(&cp, VF_PARAM_mu, "must be > 0 for a stick-slip onset, got 0");
        return EXIT_BAD_INPUT;
    }
    const double MO = cp.set[VF_PARAM_OBJECT_MASS] ? cp.p.object_mass_kg : 0.0;
    vf_onset on;
    const vf_status s = vf_onset_compute(&cp.p, MO, &on);
    if (s != VF_OK && s != VF_ERR_NO_LOCOMOTION) {
        cli_error("onset: %s", vf_status_message(s));
        return cli_exit_for(s);
    }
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
        cli_json_end(&j);
    } else {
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
    }
    return cli_exit_for(s);
}
