/* cmd_flexure.c - `vibroforce flexure`: the needle's aluminium base as a
 * cantilever sheet, k = E B t^3 / (4 l^3) (eqs 32-35), solved for k or for
 * the one geometry value left out, with the tip stress 6 P l / (B t^2). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "vibroforce/flexure.h"

enum { OPT_E = OPT_COMMAND_FIRST, OPT_LEN, OPT_THICK, OPT_WIDTH, OPT_K, OPT_PMAX, OPT_YIELD };

static const cli_command flexure_cmd = {
    .name = "flexure",
    .usage =
        "Usage: vibroforce flexure --E PA --length M --thickness M --width M [OPTION]...\n"
        "   or: vibroforce flexure --k N_PER_M and three of --E --length --thickness --width\n"
        "Stiffness of the cantilever sheet that carries the needle, eq 35:\n"
        "k = E B t^3 / (4 l^3). With --k and one of the four left out, solves for it.\n"
        "Numbers are SI; a value may carry a unit: 70GPa, 15mm, 130um, 300mN.\n",
    .flags = (const cli_flag[]){
        {"E", OPT_E, "PA", "Pa", "Young's modulus (aluminium: 70e9)"},
        {"length", OPT_LEN, "M", "m", "free length l"},
        {"thickness", OPT_THICK, "M", "m", "thickness t"},
        {"width", OPT_WIDTH, "M", "m", "width B (the paper's b; not the damping)"},
        {"k", OPT_K, "N_PER_M", "N/m", "target stiffness"},
        {"force-max", OPT_PMAX, "N", "N",
         "largest working force P: adds the tip stress 6 P l / (B t^2) and deflection P / k"},
        {"yield", OPT_YIELD, "PA", "Pa", "yield strength: adds the safety factor yield / stress"},
        {0}},
    .json = 1,
};

static const char *const names[] = {"E", "length", "thickness", "width", "k", "force-max", "yield"};

typedef struct {
    double v[7];
    int set[7];
} flex_args;

static int flex_flag(void *user, int code, const char *arg, double v)
{
    flex_args *a = user;
    const int i = code - OPT_E;
    if (i < 0 || i > 6)
        return -1;
    if (!(v > 0.0)) {
        cli_error("--%s: must be > 0, got %s", names[i], arg);
        return -1;
    }
    a->v[i] = v;
    a->set[i] = 1;
    return 0;
}

int cmd_flexure(int argc, char **argv)
{
    cli_params cp;
    cli_params_init(&cp);
    flex_args a = {{0}, {0}};
    int json = 0;
    const int r = cli_parse(&flexure_cmd, argc, argv, &cp, &json, flex_flag, &a);
    if (r != CLI_PARSE_OK)
        return r == CLI_PARSE_HELP ? 0 : EXIT_BAD_INPUT;
    const double *v = a.v;
    const int *set = a.set;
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
    vf_flexure_load load = {NAN, NAN, NAN, NAN};
    if (set[5] && vf_flexure_load_at(&f, v[5], set[6] ? v[6] : NAN, &load) != VF_OK) {
        cli_error("flexure: the tip stress 6 P l / (B t^2), deflection P / k or safety factor "
                  "is beyond the range of doubles with %s%s%g (l = %g m, t = %g m, B = %g m, "
                  "k = %g N/m)", given, set[6] ? " --yield " : "", set[6] ? v[6] : 0.0,
                  f.length_m, f.thickness_m, f.width_m, f.k_n_per_m);
        return EXIT_BAD_INPUT;
    }
    const double stress = load.stress_pa, deflection = load.deflection_m,
                 safety = load.safety_factor;
    if (json) {
        cli_json j;
        cli_json_begin(&j, stdout);
        cli_json_str(&j, "status", "ok");
        cli_json_str(&j, "version", VF_VERSION);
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
        printf("  E = %.6g Pa, l = %.6g m = %.4g mm, t = %.6g m = %.4g um, B = %.6g m = %.4g mm\n",
               f.E_pa, f.length_m, 1e3 * f.length_m, f.thickness_m, 1e6 * f.thickness_m,
               f.width_m, 1e3 * f.width_m);
        if (set[5])
            printf("  at P = %g N: tip deflection %.4g m = %.4g mm, stress 6 P l / (B t^2) = %.6g "
                   "Pa\n",
                   v[5], deflection, 1e3 * deflection, stress);
        if (set[6])
            printf("  safety factor yield / stress = %.4g%s\n", safety,
                   safety < 1.0 ? "  (YIELDS: the sheet would deform plastically)" : "");
    }
    return 0;
}
