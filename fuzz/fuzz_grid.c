/* fuzz_grid.c - libFuzzer target: the grid specs of study axes
 * (vf_axis_parse, src/grid.c: a value, a list, lin:, log:) and the LO:HI
 * ranges of the design settings (src/cli/design_opts.c). Whatever the
 * text: no crash, no leak; an accepted axis has 1 <= n <= 10^9 values with
 * finite ends; an accepted range has finite LO <= HI, and LO > 0 when
 * it is a range (a single value fixes the variable; vf_design_check
 * judges it). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../src/cli/design_opts.h"
#include "vibroforce/grid.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *t = malloc(size + 1);
    static vf_axis ax;
    if (!t)
        return 0;
    memcpy(t, data, size);
    t[size] = '\0';
    char err[512];
    if (vf_axis_parse(t, &ax, NULL) == VF_OK) {
        if (ax.n < 1 || ax.n > VF_GRID_MAX_POINTS)
            __builtin_trap();
        double lo, hi;
        vf_axis_range(&ax, &lo, &hi);
        if (!(lo <= hi) || !isfinite(lo) || !isfinite(hi) ||
            !isfinite(vf_axis_value(&ax, 0)) || !isfinite(vf_axis_value(&ax, ax.n - 1)))
            __builtin_trap();
        (void)vf_axis_value(&ax, ax.n / 2);
    }
    static const char *const ranges[] = {"b-range", "omega-range", "thickness-range"};
    for (int i = 0; i < 3; ++i) {
        vf_design_problem p;
        vf_design_problem_default(&p);
        if (cli_design_set(&p, ranges[i], t, err, sizeof err) == 0) {
            const double lo = i == 0 ? p.b_lo : i == 1 ? p.omega_lo : p.t_lo;
            const double hi = i == 0 ? p.b_hi : i == 1 ? p.omega_hi : p.t_hi;
            if (!(isfinite(lo) && lo <= hi && isfinite(hi)) || (strchr(t, ':') && !(lo > 0.0)))
                __builtin_trap();
        }
    }
    free(t);
    return 0;
}
