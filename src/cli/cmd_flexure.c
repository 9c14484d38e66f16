/* cmd_flexure.c - `vibroforce flexure`: the needle's aluminium base as a
 * cantilever sheet, k = E B t^3 / (4 l^3) (eqs 32-35), solved for k or for
 * the one geometry value left out, with the tip stress 6 P l / (B t^2). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "vibroforce/flexure.h"

static const char help[] =
    "Usage: vibroforce flexure --E PA --length M --thickness M --width M [OPTION]...\n"
    "   or: vibroforce flexure --k N_PER_M and three of --E --length --thickness --width\n"
    "Stiffness of the cantilever sheet that carries the needle, eq 35:\n"
    "k = E B t^3 / (4 l^3). With --k and one of the four left out, solves for it.\n\n"
    "      --E PA             Young's modulus (aluminium: 70e9)\n"
    "      --length M         free length l\n"
    "      --thickness M      thickness t\n"
    "      --width M          width B (the paper's b; not the damping)\n"
    "      --k N_PER_M        target stiffness\n"
    "      --force-max N      largest working force P: adds the tip stress 6 P l / (B t^2)\n"
    "      --yield PA         yield strength: adds the safety factor yield / stress\n"
    "      --json             print the result as one JSON object\n"
    "      --help             show this help\n";

enum { OPT_E = OPT_COMMAND_FIRST, OPT_LEN, OPT_THICK, OPT_WIDTH, OPT_K, OPT_PMAX, OPT_YIELD };

int cmd_flexure(int argc, char **argv)
{
    static const struct option opts[] = {
        {"E", required_argument, 0, OPT_E},
        {"length", required_argument, 0, OPT_LEN},
        {"thickness", required_argument, 0, OPT_THICK},
        {"width", required_argument, 0, OPT_WIDTH},
        {"k", required_argument, 0, OPT_K},
        {"force-max", required_argument, 0, OPT_PMAX},
        {"yield", required_argument, 0, OPT_YIELD},
        {"json", no_argument, 0, OPT_JSON},
        {"help", no_argument, 0, OPT_HELP},
        {0, 0, 0, 0}};
    static const char *const names[] = {"E", "length", "thickness", "width", "k", "force-max", "yield"};
    double v[7];
    int set[7] = {0}, json = 0, c;
    while ((c = cli_getopt(argc, argv, opts, "flexure")) != -1) {
        if (c == OPT_HELP) {
            fputs(help, stdout);
            return 0;
        }
        if (c == OPT_JSON) {
            json = 1;
            continue;
        }
        if (c < OPT_E || c > OPT_YIELD)
            return EXIT_BAD_INPUT;
        const int i = c - OPT_E;
        if (cli_flag_double(names[i], optarg, &v[i]) != 0)
            return EXIT_BAD_INPUT;
        if (!(v[i] > 0.0)) {
            cli_error("--%s: must be > 0, got %s", names[i], optarg);
            return EXIT_BAD_INPUT;
        }
        set[i] = 1;
    }
    if (cli_no_positionals(argc, argv, "flexure") != 0)
        return EXIT_BAD_INPUT;
    int missing = 0, which = -1;
    char list[128] = "";
    for (int i = 0; i < 4; ++i)
        if (!set[i]) {
            ++missing;
            which = i;
            strcat(list, list[0] ? ", --" : "--");
            strcat(list, names[i]);
        }
    vf_flexure f = {set[0] ? v[0] : NAN, set[1] ? v[1] : NAN, set[2] ? v[2] : NAN,
                    set[3] ? v[3] : NAN, set[4] ? v[4] : NAN};
    vf_flexure_unknown u = VF_FLEX_NONE;
    if (set[4]) {
        if (missing == 0) {
            cli_error("--k: with all four of --E --length --thickness --width given there "
                      "is nothing to solve for; leave one out or drop --k");
            return EXIT_BAD_INPUT;
        }
        if (missing > 1) {
            cli_error("flexure: with --k leave out exactly one of --E --length --thickness "
                      "--width (missing: %s)", list);
            return EXIT_BAD_INPUT;
        }
        u = (vf_flexure_unknown)(VF_FLEX_E + which);
    } else if (missing) {
        cli_error("flexure: missing %s (or give --k and leave out exactly one)", list);
        return EXIT_BAD_INPUT;
    }
    if (set[6] && !set[5]) {
        cli_error("--yield: needs --force-max to compute a stress");
        return EXIT_BAD_INPUT;
    }
    static const char *const solved[] = {"k", "E", "length", "thickness", "width"};
    static const char *const formula[] = {"E B t^3 / (4 l^3)", "4 k l^3 / (B t^3)",
                                          "cbrt(E B t^3 / (4 k))", "cbrt(4 k l^3 / (E B))",
                                          "4 k l^3 / (E t^3)"};
    /* the flags given, for messages: "--E 1e300 --length 1e-300 ..." */
    char given[512] = "";
    for (int i = 0; i < 7; ++i)
        if (set[i] && i != 6) {
            const size_t len = strlen(given);
            snprintf(given + len, sizeof given - len, "%s--%s %g", len ? " " : "", names[i], v[i]);
        }
    if (vf_flexure_solve(&f, u) != VF_OK) {
        cli_error("flexure: %s = %s is beyond the range of doubles (not a finite number "
                  "above 2.2e-308) with %s", u == VF_FLEX_NONE ? "k" : solved[u], formula[u],
                  given);
        return EXIT_BAD_INPUT;
    }
    const double stress = set[5] ? vf_flexure_tip_stress_pa(&f, v[5]) : NAN;
    const double deflection = set[5] ? v[5] / f.k_n_per_m : NAN;
    const double safety = set[6] ? v[6] / stress : NAN;
    if (set[5] && !(isfinite(stress) && stress >= DBL_MIN && isfinite(deflection) &&
                    deflection >= DBL_MIN && (!set[6] || (isfinite(safety) && safety >= DBL_MIN)))) {
        cli_error("flexure: the tip stress 6 P l / (B t^2), deflection P / k or safety factor "
                  "is beyond the range of doubles with %s%s%g (l = %g m, t = %g m, B = %g m, "
                  "k = %g N/m)", given, set[6] ? " --yield " : "", set[6] ? v[6] : 0.0,
                  f.length_m, f.thickness_m, f.width_m, f.k_n_per_m);
        return EXIT_BAD_INPUT;
    }
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", "ok");
        cli_json_str(&j, "solved_for", solved[u]);
        cli_json_num(&j, "k_n_per_m", f.k_n_per_m);
        cli_json_num(&j, "E_pa", f.E_pa);
        cli_json_num(&j, "length_m", f.length_m);
        cli_json_num(&j, "thickness_m", f.thickness_m);
        cli_json_num(&j, "width_m", f.width_m);
        if (set[5]) {
            cli_json_num(&j, "force_max_n", v[5]);
            cli_json_num(&j, "deflection_m", deflection);
            cli_json_num(&j, "stress_pa", stress);
        }
        if (set[6])
            cli_json_num(&j, "safety_factor", safety);
        cli_json_end(&j);
    } else {
        printf("k = E B t^3 / (4 l^3) = %.9g N/m   (solved for %s)\n", f.k_n_per_m, solved[u]);
        printf("  E = %.6g Pa, l = %.6g m, t = %.6g m, B = %.6g m\n", f.E_pa, f.length_m,
               f.thickness_m, f.width_m);
        if (set[5])
            printf("  at P = %g N: tip deflection %.4g m, stress 6 P l / (B t^2) = %.6g Pa\n",
                   v[5], deflection, stress);
        if (set[6])
            printf("  safety factor yield / stress = %.4g%s\n", safety,
                   safety < 1.0 ? "  (YIELDS: the sheet would deform plastically)" : "");
    }
    return 0;
}
