/* grid.c - study grid axes (grid.h). */
#include "vibroforce/grid.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "decimal.h"
#include "internal.h"

static int parse_num(const char *s, const char *end, double *v)
{
    char buf[64];
    const size_t len = (size_t)(end - s);
    if (len == 0 || len >= sizeof buf)
        return -1;
    memcpy(buf, s, len);
    buf[len] = '\0';
    char *e;
    errno = 0;
    *v = vf_strtod_dec(buf, &e);
    /* a subnormal (ERANGE, nonzero) reads as itself, as in a flag; an
     * overflow or a value that underflows to 0 does not read */
    return (e == buf || *e != '\0' || (errno == ERANGE && *v == 0.0) || !isfinite(*v)) ? -1
                                                                                       : 0;
}

void vf_axis_single(vf_axis *ax, double v)
{
    memset(ax, 0, sizeof *ax);
    ax->kind = VF_AXIS_LIST;
    ax->n = 1;
    ax->list[0] = v;
    snprintf(ax->spec, sizeof ax->spec, "%.17g", v);
}

static vf_status parse(const char *text, vf_axis *ax, char *err, size_t n);

vf_status vf_axis_parse(const char *text, vf_axis *ax, vf_error *err)
{
    vf_error_clear(err);
    return parse(text, ax, vf_error_buf(err), vf_error_size(err));
}

static vf_status parse(const char *text, vf_axis *ax, char *err, size_t n)
{
    memset(ax, 0, sizeof *ax);
    if (!text || !*text) {
        vf_msg(err, n, "an empty grid");
        return VF_ERR_INVALID_INPUT;
    }
    if (strncmp(text, "lin:", 4) == 0 || strncmp(text, "log:", 4) == 0) {
        const int lg = text[1] == 'o';
        const char *f[3];
        int nf = 0;
        for (const char *p = text + 4; *p && nf < 3; ++p)
            if (*p == ':')
                f[nf++] = p;
        const char *a = text + 4;
        if (nf != 2) {
            vf_msg(err, n, "'%s' is not %s:START:STOP:N", text, lg ? "log" : "lin");
            return VF_ERR_INVALID_INPUT;
        }
        double start, stop;
        if (parse_num(a, f[0], &start) || parse_num(f[0] + 1, f[1], &stop)) {
            vf_msg(err, n, "'%s': START and STOP must be finite numbers (plain SI, without a unit)", text);
            return VF_ERR_INVALID_INPUT;
        }
        char *e;
        errno = 0;
        const long cnt = strtol(f[1] + 1, &e, 10);
        if (e == f[1] + 1 || *e != '\0' || errno == ERANGE) {
            vf_msg(err, n, "'%s': N must be an integer", text);
            return VF_ERR_INVALID_INPUT;
        }
        if (cnt < 1 || cnt > VF_GRID_MAX_POINTS) {
            vf_msg(err, n, "'%s': N must be between 1 and %ld, got %ld", text,
                   VF_GRID_MAX_POINTS, cnt);
            return VF_ERR_INVALID_INPUT;
        }
        if (lg && !(start > 0.0 && stop > 0.0)) {
            vf_msg(err, n, "'%s': a log grid needs START > 0 and STOP > 0", text);
            return VF_ERR_INVALID_INPUT;
        }
        ax->kind = lg ? VF_AXIS_LOG : VF_AXIS_LIN;
        ax->n = cnt;
        ax->start = start;
        ax->stop = stop;
        snprintf(ax->spec, sizeof ax->spec, "%s:%.17g:%.17g:%ld", lg ? "log" : "lin", start,
                 stop, cnt);
        return VF_OK;
    }
    /* a value or a comma-separated list */
    ax->kind = VF_AXIS_LIST;
    const char *p = text;
    size_t used = 0;
    for (;;) {
        const char *c = strchr(p, ',');
        const char *end = c ? c : p + strlen(p);
        double v;
        if (parse_num(p, end, &v)) {
            vf_msg(err, n,
                   "'%s': '%.*s' is not a finite number (grid values are plain SI numbers, "
                   "without a unit)",
                   text, (int)(end - p), p);
            return VF_ERR_INVALID_INPUT;
        }
        if (ax->n >= VF_AXIS_MAX_LIST) {
            vf_msg(err, n, "'%s': a list holds at most %d values (use lin: or log:)", text,
                   VF_AXIS_MAX_LIST);
            return VF_ERR_INVALID_INPUT;
        }
        ax->list[ax->n++] = v;
        const int w = snprintf(ax->spec + used, sizeof ax->spec - used, "%s%.17g",
                               used ? "," : "", v);
        if (w > 0 && used + (size_t)w < sizeof ax->spec)
            used += (size_t)w;
        if (!c)
            break;
        p = c + 1;
    }
    return VF_OK;
}

double vf_axis_value(const vf_axis *ax, long i)
{
    if (ax->kind == VF_AXIS_LIST)
        return ax->list[i];
    if (ax->n == 1 || i == 0)
        return ax->start;
    if (i == ax->n - 1)
        return ax->stop;
    const double u = (double)i / (double)(ax->n - 1);
    if (ax->kind == VF_AXIS_LIN)
        return ax->start + (ax->stop - ax->start) * u;
    return exp(log(ax->start) + (log(ax->stop) - log(ax->start)) * u);
}

void vf_axis_range(const vf_axis *ax, double *lo, double *hi)
{
    if (ax->kind != VF_AXIS_LIST) {
        *lo = fmin(ax->start, ax->stop);
        *hi = fmax(ax->start, ax->stop);
        return;
    }
    *lo = *hi = ax->list[0];
    for (long i = 1; i < ax->n; ++i) {
        *lo = fmin(*lo, ax->list[i]);
        *hi = fmax(*hi, ax->list[i]);
    }
}
