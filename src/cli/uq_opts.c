/* uq_opts.c - the uncertain inputs of `uq` and `design --robust` (uq_opts.h):
 * distributions on model flags and [uncertain] keys, and the covariance of
 * a `vibroforce fit` result read from its ';@fit' comment lines (which an
 * INI reader skips as comments, so they are read here line by line). */
#include "uq_opts.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "out_file.h"

const char *const uq_uncertain_keys[] = {
    "M", "m", "r", "g", "k", "b", "omega", "mu", "mu-forward", "mu-backward", "mu-static",
    "mu-kinetic", "mu-static-forward", "mu-kinetic-forward", "mu-static-backward",
    "mu-kinetic-backward", "object-mass", "object-mu", "object-mu-static", "object-mu-kinetic",
    NULL};

void uq_inputs_init(uq_inputs *u, unsigned allowed, const char *why_not)
{
    memset(u, 0, sizeof *u);
    u->allowed = allowed;
    u->why_not = why_not;
}

int uq_is_distribution(const char *arg)
{
    return arg && isalpha((unsigned char)arg[0]) && strchr(arg, ':') != NULL;
}

int uq_axis_of_flag(const char *name)
{
    const int a = name ? vf_study_axis_from_name(name) : -1;
    return a >= 0 && a < VF_AX_FORCE ? a : -1;
}

static int add(uq_inputs *u, int axis, const char *spec, const char *origin, char *err, size_t n)
{
    int lv;
    if (!(vf_study_axis_fields(axis, &lv) & u->allowed)) {
        snprintf(err, n, "%s cannot be uncertain here: %s", vf_study_axis_name(axis), u->why_not);
        return -1;
    }
    for (int i = 0; i < u->n; ++i)
        if (u->axis[i] == axis) {
            snprintf(err, n, "%s has a distribution already (%s)", vf_study_axis_name(axis),
                     u->origin[i]);
            return -1;
        }
    if (u->n >= VF_UQ_MAX_DIM) {
        snprintf(err, n, "more than %d uncertain parameters", VF_UQ_MAX_DIM);
        return -1;
    }
    vf_error e;
    if (vf_dist_parse(spec, &u->dist[u->n], &e) != VF_OK) {
        snprintf(err, n, "%s", e.message);
        return -1;
    }
    u->axis[u->n] = axis;
    snprintf(u->origin[u->n], sizeof u->origin[0], "%s", origin);
    ++u->n;
    return 0;
}

int uq_inputs_add(uq_inputs *u, int axis, const char *spec, const char *origin)
{
    char err[600];
    if (add(u, axis, spec, origin, err, sizeof err) != 0) {
        cli_error("%s: %s", origin, err);
        return -1;
    }
    return 0;
}

unsigned uq_inputs_fields(const uq_inputs *u)
{
    unsigned m = 0;
    for (int i = 0; i < u->n; ++i) {
        const vf_param_field f = vf_param_from_name(vf_study_axis_name(u->axis[i]));
        if (f != VF_PARAM_NONE)
            m |= VF_PARAM_BIT(f);
    }
    return m;
}

int uq_inputs_flag(uq_inputs *u, const char *name, const char *arg)
{
    const int ax = uq_axis_of_flag(name);
    if (ax < 0 || !uq_is_distribution(arg))
        return 1;
    char origin[64];
    snprintf(origin, sizeof origin, "--%s", name);
    return uq_inputs_add(u, ax, arg, origin) == 0 ? 0 : -1;
}

int uq_inputs_ini_key(void *user, const char *section, const char *key, const char *value,
                      const char *where, char *err, size_t n)
{
    (void)section;
    uq_inputs *u = user;
    const int a = vf_study_axis_from_name(key);
    if (a < 0 || a >= VF_AX_FORCE) {
        snprintf(err, n, "'%s' is not a model parameter", key);
        return -1;
    }
    char origin[300];
    snprintf(origin, sizeof origin, "%.240s: [uncertain] %s", where, key);
    return add(u, a, value, origin, err, n);
}

/* ---- --covariance: the ';@fit' lines of a fit's params file ----------- */

typedef struct {
    int np;
    int axis[VF_UQ_MAX_DIM];
    double mean[VF_UQ_MAX_DIM];
    int have_mean[VF_UQ_MAX_DIM];
    double cov[VF_UQ_MAX_DIM * VF_UQ_MAX_DIM];
    int have_cov[VF_UQ_MAX_DIM * VF_UQ_MAX_DIM];
} fit_cov;

static int cov_index(const fit_cov *c, const char *name)
{
    for (int i = 0; i < c->np; ++i)
        if (strcmp(vf_study_axis_name(c->axis[i]), name) == 0)
            return i;
    return -1;
}

/* one ';@fit' line; -1 with err naming the column (1-based) */
static int cov_line(uq_inputs *u, fit_cov *c, char *s, char *err, size_t n)
{
    char *body = s + 6; /* after ";@fit " */
    char *eq = strstr(body, " = ");
    if (!eq) {
        snprintf(err, n, "column %d: not ';@fit KEY = VALUE'", (int)(body - s) + 1);
        return -1;
    }
    *eq = '\0';
    char *val = eq + 3;
    const int vcol = (int)(val - s) + 1;
    char *words[4] = {NULL, NULL, NULL, NULL};
    int nw = 0;
    for (char *t = strtok(body, " "); t && nw < 4; t = strtok(NULL, " "))
        words[nw++] = t;
    if (nw == 0) {
        snprintf(err, n, "column 7: no key");
        return -1;
    }
    if (nw == 1 && strcmp(words[0], "parameters") == 0) {
        if (c->np) {
            snprintf(err, n, "a second 'parameters' line");
            return -1;
        }
        for (char *t = strtok(val, " "); t; t = strtok(NULL, " ")) {
            const int a = vf_study_axis_from_name(t);
            int lv;
            if (a < 0 || a >= VF_AX_FORCE) {
                snprintf(err, n, "column %d: '%s' is not a model parameter", vcol + (int)(t - val),
                         t);
                return -1;
            }
            if (!(vf_study_axis_fields(a, &lv) & u->allowed)) {
                snprintf(err, n, "column %d: %s cannot be uncertain here: %s",
                         vcol + (int)(t - val), t, u->why_not);
                return -1;
            }
            if (c->np >= VF_UQ_MAX_DIM || cov_index(c, t) >= 0) {
                snprintf(err, n, "column %d: '%s' named twice or too many parameters",
                         vcol + (int)(t - val), t);
                return -1;
            }
            c->axis[c->np++] = a;
        }
        return 0;
    }
    if (nw == 1 && (strcmp(words[0], "chi2") == 0 || strcmp(words[0], "dof") == 0))
        return 0;
    double v;
    char why[200];
    const int is_value = nw == 2 && strcmp(words[0], "value") == 0;
    const int is_se = nw == 2 && strcmp(words[0], "standard_error") == 0;
    const int is_cov = nw == 3 && strcmp(words[0], "covariance") == 0;
    if (!is_value && !is_se && !is_cov) {
        snprintf(err, n, "column 7: '%s' is not a key of a fit's ';@fit' lines", words[0]);
        return -1;
    }
    if (!c->np) {
        snprintf(err, n, "a '%s' line before the 'parameters' line", words[0]);
        return -1;
    }
    int idx[2] = {-1, -1};
    for (int w = 1; w < nw; ++w) {
        idx[w - 1] = cov_index(c, words[w]);
        if (idx[w - 1] < 0) {
            snprintf(err, n, "column %d: '%s' is not one of the fitted parameters",
                     (int)(words[w] - s) + 1, words[w]);
            return -1;
        }
    }
    if (cli_parse_double(val, &v, why, sizeof why) != 0) {
        snprintf(err, n, "column %d: %s", vcol, why);
        return -1;
    }
    if (is_value) {
        c->mean[idx[0]] = v;
        c->have_mean[idx[0]] = 1;
    } else if (is_cov) {
        c->cov[idx[0] * VF_UQ_MAX_DIM + idx[1]] = c->cov[idx[1] * VF_UQ_MAX_DIM + idx[0]] = v;
        c->have_cov[idx[0] * VF_UQ_MAX_DIM + idx[1]] = c->have_cov[idx[1] * VF_UQ_MAX_DIM + idx[0]] = 1;
    }
    return 0;
}

static int read_covariance(uq_inputs *u)
{
    struct stat st;
    int kind;
    char err[800];
    const int fd = cli_input_open("covariance file", u->cov_path, &st, &kind, err, sizeof err);
    if (fd < 0) {
        if (kind == 1)
            cli_error_io("--covariance: %s", err);
        else
            cli_error("--covariance: %s", err);
        return kind == 1 ? EXIT_RUNTIME : EXIT_BAD_INPUT;
    }
    FILE *f = fdopen(fd, "r");
    if (!f) {
        close(fd);
        cli_error_io("--covariance: %s: %s", u->cov_path, strerror(errno));
        return EXIT_RUNTIME;
    }
    fit_cov c;
    memset(&c, 0, sizeof c);
    char line[8192];
    int lineno = 0, rc = 0;
    while (fgets(line, sizeof line, f)) {
        ++lineno;
        line[strcspn(line, "\r\n")] = '\0';
        if (strncmp(line, ";@fit ", 6) != 0)
            continue;
        if (cov_line(u, &c, line, err, sizeof err) != 0) {
            cli_error("%s:%d: %s", u->cov_path, lineno, err);
            rc = EXIT_BAD_INPUT;
            break;
        }
    }
    if (!rc && ferror(f)) {
        cli_error_io("--covariance: %s: %s", u->cov_path, strerror(errno));
        rc = EXIT_RUNTIME;
    }
    fclose(f);
    if (rc)
        return rc;
    if (!c.np) {
        cli_error("%s: no ';@fit parameters' line: not a params file written by vibroforce fit",
                  u->cov_path);
        return EXIT_BAD_INPUT;
    }
    double cov[VF_UQ_MAX_DIM * VF_UQ_MAX_DIM];
    for (int i = 0; i < c.np; ++i) {
        if (!c.have_mean[i]) {
            cli_error("%s: no ';@fit value %s' line", u->cov_path, vf_study_axis_name(c.axis[i]));
            return EXIT_BAD_INPUT;
        }
        for (int j = 0; j < c.np; ++j) {
            if (!c.have_cov[i * VF_UQ_MAX_DIM + j]) {
                cli_error("%s: no ';@fit covariance %s %s' line", u->cov_path,
                          vf_study_axis_name(c.axis[i]), vf_study_axis_name(c.axis[j]));
                return EXIT_BAD_INPUT;
            }
            cov[i * c.np + j] = c.cov[i * VF_UQ_MAX_DIM + j];
        }
        for (int k = 0; k < u->n; ++k)
            if (u->axis[k] == c.axis[i]) {
                cli_error("%s: %s has a distribution already (%s)", u->cov_path,
                          vf_study_axis_name(c.axis[i]), u->origin[k]);
                return EXIT_BAD_INPUT;
            }
    }
    vf_error e;
    if (vf_uq_set_mvn(&u->set, c.np, c.axis, c.mean, cov, &e) != VF_OK) {
        cli_error("%s: %s", u->cov_path, e.message);
        return EXIT_BAD_INPUT;
    }
    return 0;
}

int uq_inputs_finish(uq_inputs *u)
{
    memset(&u->set, 0, sizeof u->set);
    u->set.nind = u->n;
    for (int i = 0; i < u->n; ++i) {
        u->set.id[i] = u->axis[i];
        u->set.dist[i] = u->dist[i];
    }
    if (u->cov_path) {
        const int rc = read_covariance(u);
        if (rc)
            return rc;
    }
    const int d = vf_uq_dim(&u->set);
    if (d == 0) {
        cli_error("no uncertain parameter: give a model flag a distribution (--mu "
                  "uniform:0.45:0.55), an [uncertain] section or --covariance FILE");
        return EXIT_BAD_INPUT;
    }
    for (int i = 0; i < d; ++i)
        for (int j = i + 1; j < d; ++j) {
            int li, lj;
            const unsigned fi = vf_study_axis_fields(u->set.id[i], &li), fj = vf_study_axis_fields(u->set.id[j], &lj);
            if (li == lj && (fi & fj)) {
                cli_error("%s: %s and %s name the same coefficient with the same specificity: "
                          "give the coefficient on its own",
                          j < u->n ? u->origin[j] : u->cov_path, vf_study_axis_name(u->set.id[i]),
                          vf_study_axis_name(u->set.id[j]));
                return EXIT_BAD_INPUT;
            }
        }
    return 0;
}

void uq_inputs_describe(const uq_inputs *u, char *buf, size_t n, int exact)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; i < u->set.nind && len < n; ++i) {
        char d[200];
        if (exact) {
            vf_dist_format(&u->set.dist[i], d, sizeof d);
        } else {
            const vf_dist *x = &u->set.dist[i];
            const double v[4] = {x->a, x->b, x->c, x->d};
            const int nv = x->kind == VF_DIST_TRUNCNORMAL ? 4 : x->kind == VF_DIST_TRIANGULAR ? 3 : 2;
            vf_dist_format(x, d, sizeof d);
            d[strcspn(d, ":")] = '\0';
            for (int k = 0; k < nv; ++k)
                snprintf(d + strlen(d), sizeof d - strlen(d), ":%g", v[k]);
        }
        len += (size_t)snprintf(buf + len, n - len, "%s%s ~ %s", i ? ", " : "",
                                vf_study_axis_name(u->set.id[i]), d);
    }
    if (u->set.nmvn && len < n) {
        len += (size_t)snprintf(buf + len, n - len, "%sjointly normal (", len ? ", " : "");
        for (int i = 0; i < u->set.nmvn && len < n; ++i)
            len += (size_t)snprintf(buf + len, n - len, "%s%s", i ? " " : "",
                                    vf_study_axis_name(u->set.id[u->set.nind + i]));
        if (len < n)
            len += (size_t)snprintf(buf + len, n - len, ") from %s", u->cov_path);
    }
}

void uq_point(const uq_inputs *u, vf_sampling how, uint64_t seed, uint64_t i, double *x)
{
    double w[VF_UQ_MAX_DIM];
    vf_sample_point(how, seed, i, vf_uq_dim(&u->set), w);
    vf_uq_transform(&u->set, w, x);
}
