/* design_opts.c - design settings by name (design_opts.h). */
#include "design_opts.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

const char *const cli_design_keys[] = {
    "force-tol", "max-ripple", "margin", "omega-range", "b-range", "thickness-range",
    "length-range", "width-range", "E", "yield", "safety", "max-deflection", "minimize",
    "starts", "global", NULL};

/* LO:HI or one value; the text is copied whole, never cut */
static int parse_range(const char *v, double *lo, double *hi, char *err, size_t n)
{
    char *buf = strdup(v);
    if (!buf) {
        snprintf(err, n, "out of memory");
        return -1;
    }
    char *colon = strchr(buf, ':');
    if (!colon) {
        const int r = cli_parse_double(buf, lo, err, n);
        free(buf);
        if (r != 0)
            return -1;
        *hi = *lo;
        return 0;
    }
    *colon = '\0';
    if (!buf[0] || !colon[1]) {
        free(buf);
        snprintf(err, n, "'%s' is an empty range (LO:HI)", v);
        return -1;
    }
    char why[200];
    const int bad = cli_parse_double(buf, lo, why, sizeof why) != 0 ||
                    cli_parse_double(colon + 1, hi, why, sizeof why) != 0;
    free(buf);
    if (bad) {
        snprintf(err, n, "'%s' is not LO:HI (%s)", v, why);
        return -1;
    }
    if (*lo > *hi) {
        snprintf(err, n, "'%s' is inverted (LO must not exceed HI)", v);
        return -1;
    }
    if (!(*lo > 0.0)) {
        snprintf(err, n, "'%s': LO must be > 0", v);
        return -1;
    }
    return 0;
}

int cli_design_set(vf_design_problem *p, const char *name, const char *v, char *err, size_t n)
{
    double x;
    if (strcmp(name, "omega-range") == 0)
        return parse_range(v, &p->omega_lo, &p->omega_hi, err, n);
    if (strcmp(name, "b-range") == 0)
        return parse_range(v, &p->b_lo, &p->b_hi, err, n);
    if (strcmp(name, "thickness-range") == 0)
        return parse_range(v, &p->t_lo, &p->t_hi, err, n);
    if (strcmp(name, "length-range") == 0)
        return parse_range(v, &p->len_lo, &p->len_hi, err, n);
    if (strcmp(name, "width-range") == 0)
        return parse_range(v, &p->width_lo, &p->width_hi, err, n);
    if (strcmp(name, "minimize") == 0) {
        if (vf_objective_parse(v, &p->objective) != 0) {
            snprintf(err, n, "'%s' is not one of ripple, omega, stress", v);
            return -1;
        }
        return 0;
    }
    if (strcmp(name, "global") == 0) {
        if (strcmp(v, "yes") && strcmp(v, "no") && strcmp(v, "1") && strcmp(v, "0")) {
            snprintf(err, n, "'%s' is not yes or no", v);
            return -1;
        }
        p->global = (v[0] == 'y' || v[0] == '1');
        return 0;
    }
    if (cli_parse_double(v, &x, err, n) != 0)
        return -1;
    if (strcmp(name, "force-tol") == 0) {
        if (!(x >= 0.0)) {
            snprintf(err, n, "must be >= 0 N, got %s", v);
            return -1;
        }
        p->force_tol_n = x;
    } else if (strcmp(name, "margin") == 0) {
        if (!(x >= 0.0 && x < 1.0)) {
            snprintf(err, n, "must be in [0, 1), got %s", v);
            return -1;
        }
        p->margin = x;
    } else if (strcmp(name, "starts") == 0) {
        if (!(x >= 1.0 && x <= 1000.0 && x == (int)x)) {
            snprintf(err, n, "must be an integer in [1, 1000], got %s", v);
            return -1;
        }
        p->starts = (int)x;
    } else {
        if (!(x > 0.0)) {
            snprintf(err, n, "must be > 0, got %s", v);
            return -1;
        }
        if (strcmp(name, "max-ripple") == 0)
            p->max_ripple = x;
        else if (strcmp(name, "E") == 0)
            p->E_pa = x;
        else if (strcmp(name, "yield") == 0)
            p->yield_pa = x;
        else if (strcmp(name, "safety") == 0)
            p->safety = x;
        else if (strcmp(name, "max-deflection") == 0)
            p->max_deflection = x;
        else {
            snprintf(err, n, "unknown design setting '%s'", name);
            return -1;
        }
    }
    return 0;
}
