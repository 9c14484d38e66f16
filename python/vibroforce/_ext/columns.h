/* columns.h - result columns: one numpy array per key of the CLI's JSON,
 * filled element by element by the worker threads (compute.c). A column
 * is a double, an integer or a fixed-width string. */
#ifndef VF_PY_COLUMNS_H
#define VF_PY_COLUMNS_H

#include "ext.h"

enum { COL_F64 = 0, COL_I64 = 1, COL_STR = 2 };
#define COL_STR_WIDTH 96 /* the longest: a cycle shape of 12 phases */
#define COLS_MAX 64

typedef struct {
    const char *key;
    int type;
    int per; /* values per element (the phases: VF_CYCLE_MAX_PHASES) */
    int width; /* of a string */
    PyObject *arr;
    void *data;
} column;

typedef struct {
    int n;
    column c[COLS_MAX];
} columns;

/* adds a column of n * per values; its index, or -1 (Python error set) */
int cols_add(columns *C, npy_intp n, const char *key, int type, int per);
/* a column of n strings of at most `width` bytes */
int cols_add_str(columns *C, npy_intp n, const char *key, int width);
/* moves the columns into a new dict {key: array}; NULL on failure. The
 * columns are released either way. */
PyObject *cols_dict(columns *C);
void cols_free(columns *C);

static inline void col_f(const columns *C, int j, long i, double v)
{
    ((double *)C->c[j].data)[i] = v;
}
static inline void col_i(const columns *C, int j, long i, long long v)
{
    ((long long *)C->c[j].data)[i] = v;
}
void col_s(const columns *C, int j, long i, const char *s);

/* the keys of a steady state (cli_json_steady_fields and cli_json_cycle of
 * src/cli/steady_out.c), NaN and "" where its status is not ok, plus its
 * phases as three arrays of VF_CYCLE_MAX_PHASES per element (nphases
 * used) */
typedef struct {
    int x1, x2, x3, t1, t2, t3, fmean, feq30, fmin, fmax, ripple, res, iters;
    int shape, stab, slope, x1err, nph, ph_mode, ph_theta, ph_x;
} steady_cols;
int steady_cols_add(columns *C, npy_intp n, steady_cols *S, int values, int cycle);
void steady_cols_fill(const columns *C, const steady_cols *S, long i, const vf_steady *s,
                      int values, int cycle);

#endif
