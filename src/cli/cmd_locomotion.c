/* cmd_locomotion.c - `vibroforce locomotion`: the free platform's steady
 * cycle and the robot's speed under the friction law (locomotion.h;
 * docs/model.md section 2), what the paper's Fig. 2 and its
 * motion-resolution claim are about. */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "vibroforce/locomotion.h"
#include "vibroforce/onset.h"

static const cli_command locomotion_cmd = {
    .name = "locomotion",
    .usage =
    "Usage: vibroforce locomotion --omega W [OPTION]...\n"
    "The free platform (no object in reach) at motor speed W: the periodic motion\n"
    "the event-driven simulator settles into, its drift per cycle and the robot's\n"
    "speed. With the paper's single coefficient it drifts only above the onset;\n"
    "with direction-dependent or static > kinetic friction it can walk at lower\n"
    "speeds, and backwards. --object-mass carries an object along (eq 5).\n",
    .params = VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_OMEGA) |
              VF_PARAM_BIT(VF_PARAM_OBJECT_MASS) | VF_PARAM_OBJECT_FRICTION,
    .required = VF_PARAM_BIT(VF_PARAM_OMEGA),
    .notes = (const cli_param_note[]){{VF_PARAM_OBJECT_MASS, "default 0 kg: carrying nothing"},
                                      {VF_PARAM_NONE, NULL}},
    .params_file = 1,
    .json = 1,
};

static const char *mode_name(int m)
{
    return m > 0 ? "fwd" : (m < 0 ? "rev" : "stick");
}

int cmd_locomotion(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    cp.p.object_mass_kg = 0.0; /* carrying nothing unless told */
    int json = 0;
    const int r = cli_parse(&locomotion_cmd, argc, argv, &cp, &json, NULL, NULL);
    if (r != CLI_PARSE_OK)
        return r == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    if (cli_params_finish(&cp, locomotion_cmd.params) != 0 ||
        cli_params_require(&cp, locomotion_cmd.required) != 0)
        return EXIT_BAD_INPUT;
    const double MO = cp.p.object_mass_kg;
    vf_locomotion l;
    const vf_status st = vf_locomotion_compute(&cp.p, MO, &l);
    const char *dir = st != VF_OK ? "" : l.direction > 0 ? "forward"
                                     : l.direction < 0   ? "backward"
                                                         : "none";
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", vf_status_str(st));
        cli_json_num(&j, "drift_per_cycle_m", l.drift_per_cycle_m);
        cli_json_num(&j, "speed_m_s", l.speed_m_s);
        cli_json_str(&j, "direction", dir);
        cli_json_str(&j, "cycle_shape", st == VF_OK ? l.cycle_shape : "");
        cli_json_int(&j, "cycles_to_settle", l.cycles_to_settle);
        cli_json_key(&j, "phases");
        fputc('[', stdout);
        for (int i = 0; i < l.nphases; ++i) {
            cli_json e;
            if (i)
                fputs(", ", stdout);
            cli_json_begin(&e, stdout);
            cli_json_str(&e, "mode", mode_name(l.phase[i].mode));
            cli_json_num(&e, "theta_rad", l.phase[i].theta_rad);
            cli_json_num(&e, "displacement_m", l.phase[i].x_m);
            fputc('}', stdout);
        }
        fputc(']', stdout);
        cli_json_num(&j, "carried_object_mass_kg", MO);
        cli_json_model_fields(&j, &cp.p, VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_OMEGA));
        cli_json_end(&j);
    } else if (st == VF_OK) {
        char carried[64] = "carrying nothing";
        if (MO > 0.0)
            snprintf(carried, sizeof carried, "carrying %g kg", MO);
        printf("free platform at omega = %g rad/s (%s): periodic after %ld cycle%s\n",
               cp.p.omega_rad_s, carried, l.cycles_to_settle, l.cycles_to_settle == 1 ? "" : "s");
        printf("  drift            %.10g m per cycle, %s\n", l.drift_per_cycle_m, dir);
        printf("  speed            %.10g m/s = %.6g mm/s\n", l.speed_m_s, 1e3 * l.speed_m_s);
        printf("  cycle            %s\n", l.cycle_shape);
        for (int i = 0; i < l.nphases; ++i)
            printf("    %-6s from %.6f rad, displacement %.6e m\n", mode_name(l.phase[i].mode),
                   l.phase[i].theta_rad, l.phase[i].x_m);
    } else {
        printf("no periodic motion of the free platform: %s (%s)\n", vf_status_message(st),
               vf_status_str(st));
    }
    return cli_exit_for(st);
}
