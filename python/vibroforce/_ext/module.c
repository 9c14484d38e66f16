/* module.c - the extension module vibroforce._vibroforce (numpy C API):
 * its method table and constants (status names, the model's fields and
 * their names), the lock and message capture around the CLI's helpers,
 * new arrays, and the worker threads of every array call (ext.h). The
 * Python package (the vibroforce modules) wraps these functions; the physics is
 * the library's (include/vibroforce). */
#define VF_PY_IMPORT_ARRAY
#include "ext.h"

#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "../../../src/cli/cli.h"

/* ---- the CLI's helpers: lock and messages ---------------------------------- */

static pthread_mutex_t cli_mutex = PTHREAD_MUTEX_INITIALIZER;
static char cli_msg[4096];
static int cli_kind;

static void capture(int kind, const char *line)
{
    if (kind == 0 || cli_kind != 0)
        return; /* warnings, and every error after the first */
    cli_kind = kind;
    snprintf(cli_msg, sizeof cli_msg, "%s", line);
}

void vf_py_cli_lock(void)
{
    Py_BEGIN_ALLOW_THREADS
    pthread_mutex_lock(&cli_mutex);
    Py_END_ALLOW_THREADS
    cli_msg[0] = '\0';
    cli_kind = 0;
    cli_set_report(capture);
}

void vf_py_cli_unlock(void)
{
    cli_set_report(NULL);
    pthread_mutex_unlock(&cli_mutex);
}

const char *vf_py_cli_message(int *kind)
{
    if (kind)
        *kind = cli_kind;
    return cli_msg;
}

PyObject *vf_py_cli_raise(const char *fallback)
{
    PyErr_SetString(cli_kind == 2 ? PyExc_OSError : PyExc_ValueError,
                    cli_msg[0] ? cli_msg : fallback);
    return NULL;
}

/* ---- parameters ------------------------------------------------------------ */

int vf_py_params(PyObject *t, vf_params *p)
{
    if (!PyTuple_Check(t) || PyTuple_GET_SIZE(t) != VF_PARAM_COUNT) {
        PyErr_SetString(PyExc_TypeError, "expected the tuple of a Params' field values");
        return -1;
    }
    vf_params_default(p);
    for (int f = 0; f < VF_PARAM_COUNT; ++f) {
        const double v = PyFloat_AsDouble(PyTuple_GET_ITEM(t, f));
        if (v == -1.0 && PyErr_Occurred())
            return -1;
        vf_param_set(p, (vf_param_field)f, v);
    }
    return 0;
}

PyObject *vf_py_params_tuple(const vf_params *p)
{
    PyObject *t = PyTuple_New(VF_PARAM_COUNT);
    if (!t)
        return NULL;
    for (int f = 0; f < VF_PARAM_COUNT; ++f) {
        PyObject *v = PyFloat_FromDouble(vf_param_get(p, (vf_param_field)f));
        if (!v) {
            Py_DECREF(t);
            return NULL;
        }
        PyTuple_SET_ITEM(t, f, v);
    }
    return t;
}

/* ---- arrays ---------------------------------------------------------------- */

static PyObject *new_array(npy_intp n, int type, void **data)
{
    PyObject *a = PyArray_SimpleNew(1, &n, type);
    if (a)
        *data = PyArray_DATA((PyArrayObject *)a);
    return a;
}

PyObject *vf_py_new_f64(npy_intp n, double **data)
{
    return new_array(n, NPY_FLOAT64, (void **)data);
}

PyObject *vf_py_new_i64(npy_intp n, long long **data)
{
    return new_array(n, NPY_INT64, (void **)data);
}

PyObject *vf_py_new_i32(npy_intp n, int **data)
{
    return new_array(n, NPY_INT32, (void **)data);
}

PyObject *vf_py_new_bytes(npy_intp n, int width, char **data)
{
    PyArray_Descr *d = PyArray_DescrNewFromType(NPY_STRING);
    if (!d)
        return NULL;
    d->elsize = width;
    PyObject *a = PyArray_Zeros(1, &n, d, 0); /* steals d */
    if (a)
        *data = PyArray_DATA((PyArrayObject *)a);
    return a;
}

int vf_py_in_f64(PyObject *o, const double **data, npy_intp *n)
{
    if (!PyArray_Check(o) || PyArray_TYPE((PyArrayObject *)o) != NPY_FLOAT64 ||
        !PyArray_IS_C_CONTIGUOUS((PyArrayObject *)o)) {
        PyErr_SetString(PyExc_TypeError, "expected a contiguous float64 array");
        return -1;
    }
    *data = PyArray_DATA((PyArrayObject *)o);
    *n = PyArray_SIZE((PyArrayObject *)o);
    return 0;
}

int vf_py_set(PyObject *d, const char *key, PyObject *arr)
{
    if (!arr)
        return -1;
    const int r = PyDict_SetItemString(d, key, arr);
    Py_DECREF(arr);
    return r;
}

/* ---- threads --------------------------------------------------------------- */

typedef struct {
    long n, next, block;
    vf_py_kernel fn;
    void *ctx;
    pthread_mutex_t mu;
} pool;

typedef struct {
    pool *P;
    int tid;
} worker_arg;

static void *worker(void *arg)
{
    worker_arg *w = arg;
    pool *P = w->P;
    for (;;) {
        pthread_mutex_lock(&P->mu);
        const long i0 = P->next;
        P->next = i0 + P->block < P->n ? i0 + P->block : P->n;
        const long i1 = P->next;
        pthread_mutex_unlock(&P->mu);
        if (i0 >= i1)
            return NULL;
        for (long i = i0; i < i1; ++i)
            P->fn(P->ctx, w->tid, i);
    }
}

int vf_py_parallel(long n, int threads, vf_py_kernel fn, void *ctx)
{
    if (threads < 1)
        threads = 1;
    if (threads > n)
        threads = n > 0 ? (int)n : 1;
    pool P = {n, 0, 0, fn, ctx, PTHREAD_MUTEX_INITIALIZER};
    /* blocks small enough to balance uneven points, large enough that the
     * lock costs nothing */
    P.block = n / (16L * threads);
    if (P.block < 1)
        P.block = 1;
    if (P.block > 64)
        P.block = 64;
    pthread_t th[256];
    worker_arg wa[256];
    if (threads > 256)
        threads = 256;
    int started = 0, failed = 0;
    Py_BEGIN_ALLOW_THREADS
    for (int t = 1; t < threads; ++t) {
        wa[t] = (worker_arg){&P, t};
        if (pthread_create(&th[t], NULL, worker, &wa[t]) != 0) {
            failed = 1;
            break;
        }
        ++started;
    }
    wa[0] = (worker_arg){&P, 0};
    worker(&wa[0]); /* the calling thread works too, and finishes the rest */
    for (int t = 1; t <= started; ++t)
        pthread_join(th[t], NULL);
    Py_END_ALLOW_THREADS
    (void)failed; /* fewer threads than asked: the calling one did the rest */
    return 0;
}

int vf_py_threads(PyObject *o, int *threads)
{
    if (o == Py_None) {
        const long nc = sysconf(_SC_NPROCESSORS_ONLN);
        *threads = nc > 0 ? (int)(nc < 256 ? nc : 256) : 1;
        return 0;
    }
    const long v = PyLong_AsLong(o);
    if (v == -1 && PyErr_Occurred())
        return -1;
    if (v < 1 || v > 256) {
        PyErr_Format(PyExc_ValueError, "threads: must be in [1, 256] or None, got %ld", v);
        return -1;
    }
    *threads = (int)v;
    return 0;
}

/* ---- constants --------------------------------------------------------------- */

/* {code: name} of every status */
static PyObject *status_names(void)
{
    PyObject *d = PyDict_New();
    for (int c = -40; d && c <= 0; ++c) {
        const char *s = vf_status_str((vf_status)c);
        if (!s || strcmp(s, "unknown_status") == 0)
            continue;
        PyObject *k = PyLong_FromLong(c), *v = PyUnicode_FromString(s);
        if (!k || !v || PyDict_SetItem(d, k, v) != 0) {
            Py_XDECREF(k);
            Py_XDECREF(v);
            Py_DECREF(d);
            return NULL;
        }
        Py_DECREF(k);
        Py_DECREF(v);
    }
    return d;
}

/* ((column, flag name, section, key, unit), ...) of every field, in
 * vf_param_field order, and ((name, section, key, level), ...) of the
 * shorthands */
static PyObject *fields(void)
{
    PyObject *t = PyTuple_New(VF_PARAM_COUNT);
    for (int f = 0; t && f < VF_PARAM_COUNT; ++f) {
        const vf_param_field F = (vf_param_field)f;
        PyObject *e = Py_BuildValue("(sssss)", vf_param_column(F), vf_param_name(F),
                                    vf_param_section(F), vf_param_key(F), vf_param_unit(F));
        if (!e) {
            Py_DECREF(t);
            return NULL;
        }
        PyTuple_SET_ITEM(t, f, e);
    }
    return t;
}

static PyObject *aliases(void)
{
    PyObject *t = PyTuple_New(VF_PARAM_NALIASES);
    for (int i = 0; t && i < VF_PARAM_NALIASES; ++i) {
        const vf_param_alias *a = &vf_param_aliases[i];
        PyObject *e = Py_BuildValue("(sssIi)", a->name, a->section, a->ini_key, a->fields,
                                    a->level);
        if (!e) {
            Py_DECREF(t);
            return NULL;
        }
        PyTuple_SET_ITEM(t, i, e);
    }
    return t;
}

/* the names of the simulator's events (vf_sim_event), by code */
static PyObject *sim_events(void)
{
    PyObject *t = PyTuple_New(VF_EV_START + 1);
    for (int e = 0; t && e <= VF_EV_START; ++e)
        PyTuple_SET_ITEM(t, e, PyUnicode_FromString(vf_sim_event_str((vf_sim_event)e)));
    return t;
}

static PyObject *py_defaults(PyObject *self, PyObject *args)
{
    (void)self;
    (void)args;
    vf_params p;
    vf_params_default(&p);
    return vf_py_params_tuple(&p);
}

static PyObject *py_liftoff(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *t;
    vf_params p;
    if (!PyArg_ParseTuple(args, "O", &t) || vf_py_params(t, &p) != 0)
        return NULL;
    return PyFloat_FromDouble(vf_omega_liftoff_rad_s(&p));
}

static PyMethodDef methods[] = {
    {"params_make", vf_py_params_make, METH_VARARGS, "settings -> field values (validated)"},
    {"params_from_ini", vf_py_params_from_ini, METH_VARARGS, "path -> (values, given)"},
    {"check", vf_py_check, METH_VARARGS, "the CLI's checks of a command's inputs"},
    {"defaults", py_defaults, METH_NOARGS, "the default field values"},
    {"liftoff", py_liftoff, METH_VARARGS, "omega_liftoff of a Params' values"},
    {"steady", vf_py_steady, METH_VARARGS, "steady states over flat arrays"},
    {"kc", vf_py_kc, METH_VARARGS, "k_c over flat arrays"},
    {"omega_for_force", vf_py_omega_for_force, METH_VARARGS, "speeds for forces"},
    {"onset", vf_py_onset, METH_VARARGS, "onset speeds over object masses"},
    {"flexure", vf_py_flexure, METH_VARARGS, "flexure over flat arrays"},
    {"design", vf_py_design, METH_VARARGS, "designs over flat arrays"},
    {"simulate", vf_py_simulate, METH_VARARGS, "one simulation with its trace"},
    {"sweep", vf_py_sweep, METH_VARARGS, "a study, as the CLI's sweep reads it"},
    {"fit", vf_py_fit, METH_VARARGS, "a fit to runs"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef moddef = {PyModuleDef_HEAD_INIT, "_vibroforce",
                                    "The C core of the vibroforce package (libvibroforce).",
                                    -1, methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__vibroforce(void)
{
    import_array();
    PyObject *m = PyModule_Create(&moddef);
    if (!m)
        return NULL;
    if (PyModule_AddStringConstant(m, "version", vf_version()) != 0 ||
        PyModule_AddObject(m, "status_names", status_names()) != 0 ||
        PyModule_AddObject(m, "fields", fields()) != 0 ||
        PyModule_AddObject(m, "aliases", aliases()) != 0 ||
        PyModule_AddIntConstant(m, "cycle_max_phases", VF_CYCLE_MAX_PHASES) != 0 ||
        PyModule_AddObject(m, "sim_events", sim_events()) != 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
