/* columns.c - result columns (columns.h): numpy arrays keyed by the CLI's
 * JSON names, and the keys of a steady state as src/cli/steady_out.c
 * prints them (a result that is not ok has none: NaN, "" and "unknown"). */
#include "columns.h"

#include <math.h>
#include <string.h>

int cols_add(columns *C, npy_intp n, const char *key, int type, int per)
{
    if (C->n == COLS_MAX) {
        PyErr_SetString(PyExc_RuntimeError, "too many result columns");
        return -1;
    }
    column *c = &C->c[C->n];
    if (type != COL_STR)
        c->width = 0;
    const npy_intp m = n * per;
    c->key = key;
    c->type = type;
    c->per = per;
    if (type == COL_STR && c->width <= 0)
        c->width = COL_STR_WIDTH;
    if (type == COL_F64)
        c->arr = vf_py_new_f64(m, (double **)&c->data);
    else if (type == COL_I64)
        c->arr = vf_py_new_i64(m, (long long **)&c->data);
    else
        c->arr = vf_py_new_bytes(m, c->width, (char **)&c->data);
    if (!c->arr)
        return -1;
    if (type == COL_F64)
        for (npy_intp i = 0; i < m; ++i)
            ((double *)c->data)[i] = NAN;
    else if (type == COL_I64)
        memset(c->data, 0, (size_t)m * sizeof(long long));
    return C->n++;
}

int cols_add_str(columns *C, npy_intp n, const char *key, int width)
{
    if (C->n < COLS_MAX)
        C->c[C->n].width = width;
    return cols_add(C, n, key, COL_STR, 1);
}

void col_s(const columns *C, int j, long i, const char *s)
{
    const size_t w = (size_t)C->c[j].width;
    char *d = (char *)C->c[j].data + (size_t)i * w;
    const size_t l = strlen(s);
    memcpy(d, s, l < w ? l : w);
    if (l < w)
        memset(d + l, 0, w - l);
}

void cols_free(columns *C)
{
    for (int j = 0; j < C->n; ++j)
        Py_CLEAR(C->c[j].arr);
    C->n = 0;
}

PyObject *cols_dict(columns *C)
{
    PyObject *d = PyDict_New();
    for (int j = 0; d && j < C->n; ++j) {
        if (PyDict_SetItemString(d, C->c[j].key, C->c[j].arr) != 0)
            Py_CLEAR(d);
    }
    cols_free(C);
    return d;
}

int steady_cols_add(columns *C, npy_intp n, steady_cols *S, int values, int cycle)
{
    if (values) {
        if ((S->x1 = cols_add(C, n, "x1_m", COL_F64, 1)) < 0 ||
            (S->x2 = cols_add(C, n, "x2_m", COL_F64, 1)) < 0 ||
            (S->x3 = cols_add(C, n, "x3_m", COL_F64, 1)) < 0 ||
            (S->t1 = cols_add(C, n, "theta1_rad", COL_F64, 1)) < 0 ||
            (S->t2 = cols_add(C, n, "theta2_rad", COL_F64, 1)) < 0 ||
            (S->t3 = cols_add(C, n, "theta3_rad", COL_F64, 1)) < 0 ||
            (S->fmean = cols_add(C, n, "force_mean_n", COL_F64, 1)) < 0 ||
            (S->feq30 = cols_add(C, n, "force_mean_eq30_n", COL_F64, 1)) < 0 ||
            (S->fmin = cols_add(C, n, "force_min_n", COL_F64, 1)) < 0 ||
            (S->fmax = cols_add(C, n, "force_max_n", COL_F64, 1)) < 0 ||
            (S->ripple = cols_add(C, n, "ripple", COL_F64, 1)) < 0 ||
            (S->res = cols_add(C, n, "residual_norm", COL_F64, 1)) < 0 ||
            (S->iters = cols_add(C, n, "iterations", COL_I64, 1)) < 0)
            return -1;
    }
    if (cycle) {
        if ((S->shape = cols_add(C, n, "cycle_shape", COL_STR, 1)) < 0 ||
            (S->stab = cols_add_str(C, n, "stability", 8)) < 0 ||
            (S->slope = cols_add(C, n, "return_map_slope", COL_F64, 1)) < 0 ||
            (S->x1err = cols_add(C, n, "x1_rel_error_est", COL_F64, 1)) < 0 ||
            (S->nph = cols_add(C, n, "nphases", COL_I64, 1)) < 0 ||
            (S->ph_mode = cols_add(C, n, "phases_mode", COL_I64, VF_CYCLE_MAX_PHASES)) < 0 ||
            (S->ph_theta = cols_add(C, n, "phases_theta_rad", COL_F64, VF_CYCLE_MAX_PHASES)) < 0 ||
            (S->ph_x = cols_add(C, n, "phases_x_m", COL_F64, VF_CYCLE_MAX_PHASES)) < 0)
            return -1;
    }
    return 0;
}

void steady_cols_fill(const columns *C, const steady_cols *S, long i, const vf_steady *s,
                      int values, int cycle)
{
    const int ok = s->status == VF_OK;
    if (values) {
        if (ok) {
            col_f(C, S->x1, i, s->x1_m);
            col_f(C, S->x2, i, s->x2_m);
            col_f(C, S->x3, i, s->x3_m);
            col_f(C, S->t1, i, s->theta1_rad);
            col_f(C, S->t2, i, s->theta2_rad);
            col_f(C, S->t3, i, s->theta3_rad);
            col_f(C, S->fmean, i, s->force_mean_n);
            col_f(C, S->feq30, i, s->force_mean_eq30_n);
            col_f(C, S->fmin, i, s->force_min_n);
            col_f(C, S->fmax, i, s->force_max_n);
            col_f(C, S->ripple, i, s->ripple);
            col_f(C, S->res, i, s->residual_norm);
        }
        col_i(C, S->iters, i, s->iterations);
    }
    if (cycle) {
        col_s(C, S->stab, i, ok ? vf_stability_str(s->stability) : "unknown");
        if (!ok)
            return;
        col_s(C, S->shape, i, s->cycle_shape);
        col_f(C, S->slope, i, s->return_map_slope);
        col_f(C, S->x1err, i, s->x1_rel_error_est);
        col_i(C, S->nph, i, s->nphases);
        for (int k = 0; k < s->nphases && k < VF_CYCLE_MAX_PHASES; ++k) {
            const long j = i * VF_CYCLE_MAX_PHASES + k;
            col_i(C, S->ph_mode, j, s->phase[k].mode);
            col_f(C, S->ph_theta, j, s->phase[k].theta_rad);
            col_f(C, S->ph_x, j, s->phase[k].x_m);
        }
    }
}
