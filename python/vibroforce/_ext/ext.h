/* ext.h - what the files of the Python extension vibroforce._vibroforce
 * share: the lock around the CLI's helpers, the capture of their messages,
 * parameters from Python, new numpy arrays, and the worker threads that
 * run one library call per array element with the GIL released. */
#ifndef VF_PY_EXT_H
#define VF_PY_EXT_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#ifndef VF_PY_IMPORT_ARRAY
#define NO_IMPORT_ARRAY
#endif
#define PY_ARRAY_UNIQUE_SYMBOL vf_py_ARRAY_API
#include <numpy/arrayobject.h>

#include "vibroforce/vibroforce.h"

/* ---- the CLI's helpers (src/cli) ----------------------------------------
 * They keep state in globals (getopt, the first error of a run), so every
 * call into them holds this lock; it is taken with the GIL released, so a
 * thread waiting for it never blocks one that holds it. The messages of
 * cli_error() go to a buffer instead of stderr while it is held. */
void vf_py_cli_lock(void);
void vf_py_cli_unlock(void);
/* the first message since the lock was taken, "" if none; 2 if it was an
 * I/O failure, 1 bad input, 0 none */
const char *vf_py_cli_message(int *kind);
/* raises ValueError (OSError for an I/O failure) with that message, or with
 * `fallback` if there is none; returns NULL */
PyObject *vf_py_cli_raise(const char *fallback);

/* ---- parameters --------------------------------------------------------- */
/* a tuple of the VF_PARAM_COUNT field values (Params._values) */
int vf_py_params(PyObject *tuple, vf_params *p);
PyObject *vf_py_params_tuple(const vf_params *p);

/* ---- arrays --------------------------------------------------------------- */
/* a contiguous float64 array of n elements, NULL (with the error) on failure */
PyObject *vf_py_new_f64(npy_intp n, double **data);
PyObject *vf_py_new_i64(npy_intp n, long long **data);
PyObject *vf_py_new_i32(npy_intp n, int **data);
/* fixed-width byte strings, zero-filled */
PyObject *vf_py_new_bytes(npy_intp n, int width, char **data);
/* the flat float64 data of a contiguous float64 array argument */
int vf_py_in_f64(PyObject *o, const double **data, npy_intp *n);
/* sets d[key] = arr and drops the reference; -1 on failure */
int vf_py_set(PyObject *d, const char *key, PyObject *arr);

/* ---- threads -------------------------------------------------------------- */
/* Runs fn(ctx, tid, i) for i in [0, n) on `threads` worker threads (each
 * takes the next block of indices), with the GIL released; tid in
 * [0, threads) names the thread, for its own workspace. Every element is
 * computed on its own, so the results do not depend on `threads`. Returns
 * 0, or -1 (with a Python error set) if a thread could not be started. */
typedef void (*vf_py_kernel)(void *ctx, int tid, long i);
int vf_py_parallel(long n, int threads, vf_py_kernel fn, void *ctx);
/* a `threads` argument: >= 1, or 0 / None for every core */
int vf_py_threads(PyObject *o, int *threads);

/* ---- the functions of the module ------------------------------------------ */
PyObject *vf_py_params_make(PyObject *self, PyObject *args);
PyObject *vf_py_params_from_ini(PyObject *self, PyObject *args);
PyObject *vf_py_check(PyObject *self, PyObject *args);
PyObject *vf_py_steady(PyObject *self, PyObject *args);
PyObject *vf_py_kc(PyObject *self, PyObject *args);
PyObject *vf_py_omega_for_force(PyObject *self, PyObject *args);
PyObject *vf_py_onset(PyObject *self, PyObject *args);
PyObject *vf_py_flexure(PyObject *self, PyObject *args);
PyObject *vf_py_design(PyObject *self, PyObject *args);
PyObject *vf_py_simulate(PyObject *self, PyObject *args);
PyObject *vf_py_sweep(PyObject *self, PyObject *args);
PyObject *vf_py_fit(PyObject *self, PyObject *args);

#endif
