/* sweep.c - sweep(study): a study read exactly as `vibroforce sweep` reads
 * it (its own cmd_sweep(), src/cli/cmd_sweep.c: the study file, --params,
 * the axes as flags, every check and message), then run here instead of to
 * a file: this sweep_run() computes the continuation chains on worker
 * threads with the GIL released and keeps their rows, the bytes the CLI's
 * CSV holds. The rows become columns: integers, doubles parsed from the
 * very text of the CSV (strtod, correctly rounded), or strings. */
#include "ext.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "../../../src/cli/cli.h"
#include "../../../src/cli/sweep_run.h"

/* what sweep_run leaves for vf_py_sweep (under the CLI lock) */
static struct {
    char *header;   /* the CSV header: '#' lines and the column line */
    vf_text *chain; /* the rows of each chain */
    long chains;
    int failed;     /* out of memory in a chain */
} out;

typedef struct {
    const vf_study *s;
    vf_steady_workspace *ws[256];
} run_ctx;

static void chain_kernel(void *vctx, int tid, long c)
{
    run_ctx *x = vctx;
    if (vf_study_run_chain(x->s, c, x->ws[tid], &out.chain[c]) != VF_OK)
        out.failed = 1;
}

/* called by cmd_sweep() once the study is read and checked */
int sweep_run(const vf_study *s, const sweep_run_options *o)
{
    const size_t hn = vf_study_header(s, NULL, 0) + 1;
    out.header = malloc(hn);
    out.chain = calloc((size_t)(s->chains > 0 ? s->chains : 1), sizeof *out.chain);
    out.chains = s->chains;
    run_ctx x = {s, {0}};
    int threads = o->threads < 1 ? 1 : (o->threads > 256 ? 256 : o->threads);
    if (threads > s->chains)
        threads = s->chains > 0 ? (int)s->chains : 1;
    int ok = out.header && out.chain;
    for (int t = 0; ok && t < threads; ++t)
        ok = (x.ws[t] = vf_steady_workspace_new()) != NULL;
    if (!ok) {
        for (int t = 0; t < threads; ++t)
            vf_steady_workspace_free(x.ws[t]);
        cli_error("sweep: out of memory");
        return EXIT_RUNTIME;
    }
    vf_study_header(s, out.header, hn);
    vf_py_parallel(s->chains, threads, chain_kernel, &x);
    for (int t = 0; t < threads; ++t)
        vf_steady_workspace_free(x.ws[t]);
    if (out.failed) {
        cli_error("sweep: out of memory");
        return EXIT_RUNTIME;
    }
    return 0;
}

static void out_free(void)
{
    for (long c = 0; out.chain && c < out.chains; ++c)
        vf_text_free(&out.chain[c]);
    free(out.chain);
    free(out.header);
    memset(&out, 0, sizeof out);
}

/* ---- rows to columns --------------------------------------------------------- */

static int integer_column(const char *name)
{
    static const char *const ints[] = {"index", "iterations", "evaluations",
                                       "cycles_to_settle", "solves", NULL};
    for (int i = 0; ints[i]; ++i)
        if (strcmp(name, ints[i]) == 0)
            return 1;
    return 0;
}

/* the cells of every row, column by column: cell[r * ncol + c] */
static PyObject *to_columns(char *header, long nrows, char **cell, int ncol, char **names)
{
    (void)header;
    PyObject *cols = PyList_New(0);
    if (!cols)
        return NULL;
    for (int c = 0; c < ncol; ++c) {
        int is_int = integer_column(names[c]), is_num = 1;
        for (long r = 0; r < nrows && (is_int || is_num); ++r) {
            const char *t = cell[r * ncol + c];
            char *end;
            if (is_int) {
                errno = 0;
                (void)strtoll(t, &end, 10);
                if (!*t || *end || errno)
                    is_int = 0;
            }
            if (is_num) {
                (void)strtod(t, &end);
                if (!*t || *end)
                    is_num = 0;
            }
        }
        PyObject *arr;
        if (is_int) {
            long long *d;
            arr = vf_py_new_i64(nrows, &d);
            for (long r = 0; arr && r < nrows; ++r)
                d[r] = strtoll(cell[r * ncol + c], NULL, 10);
        } else if (is_num) {
            double *d;
            arr = vf_py_new_f64(nrows, &d);
            for (long r = 0; arr && r < nrows; ++r)
                d[r] = strtod(cell[r * ncol + c], NULL);
        } else {
            arr = PyList_New(nrows);
            for (long r = 0; arr && r < nrows; ++r) {
                PyObject *s = PyUnicode_FromString(cell[r * ncol + c]);
                if (!s) {
                    Py_CLEAR(arr);
                    break;
                }
                PyList_SET_ITEM(arr, r, s);
            }
        }
        PyObject *pair = arr ? Py_BuildValue("(sN)", names[c], arr) : NULL;
        if (!pair || PyList_Append(cols, pair) != 0) {
            Py_XDECREF(pair);
            Py_DECREF(cols);
            return NULL;
        }
        Py_DECREF(pair);
    }
    return cols;
}

/* splits the rows; (header, [(name, column), ...]) */
static PyObject *result(void)
{
    /* the column line: the header's last line */
    size_t hl = strlen(out.header);
    while (hl && out.header[hl - 1] == '\n')
        out.header[--hl] = '\0';
    char *colline = strrchr(out.header, '\n');
    colline = colline ? colline + 1 : out.header;
    char *cl = strdup(colline);
    int ncol = 1;
    for (char *p = cl; p && *p; ++p)
        ncol += *p == ',';
    char **names = malloc(sizeof *names * (size_t)ncol);
    long nrows = 0;
    for (long c = 0; c < out.chains; ++c)
        for (size_t i = 0; i < out.chain[c].len; ++i)
            nrows += out.chain[c].data[i] == '\n';
    char **cell = malloc(sizeof *cell * (size_t)(nrows * ncol + 1));
    PyObject *res = NULL;
    if (!cl || !names || !cell) {
        PyErr_NoMemory();
        goto done;
    }
    names[0] = cl;
    for (int c = 1, k = 0; cl[k]; ++k)
        if (cl[k] == ',') {
            cl[k] = '\0';
            names[c++] = cl + k + 1;
        }
    long r = 0;
    for (long c = 0; c < out.chains; ++c) {
        char *p = out.chain[c].data, *end = p + out.chain[c].len;
        while (p && p < end) {
            char *nl = memchr(p, '\n', (size_t)(end - p));
            if (!nl)
                break;
            *nl = '\0';
            int k = 0;
            cell[r * ncol + k++] = p;
            for (char *q = p; *q; ++q)
                if (*q == ',') {
                    *q = '\0';
                    if (k < ncol)
                        cell[r * ncol + k++] = q + 1;
                }
            if (k != ncol) {
                PyErr_Format(PyExc_RuntimeError, "sweep: row %ld has %d cells, not %d", r, k,
                             ncol);
                goto done;
            }
            ++r;
            p = nl + 1;
        }
    }
    PyObject *cols = to_columns(out.header, nrows, cell, ncol, names);
    if (cols)
        res = Py_BuildValue("(sN)", out.header, cols);
done:
    free(cell);
    free(names);
    free(cl);
    return res;
}

/* sweep(argv) -> (header, [(name, column), ...]): argv are the arguments
 * of `vibroforce sweep` (the first is "sweep"); bad input raises ValueError
 * with the CLI's message */
PyObject *vf_py_sweep(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *list;
    if (!PyArg_ParseTuple(args, "O!", &PyList_Type, &list))
        return NULL;
    const Py_ssize_t argc = PyList_GET_SIZE(list);
    char **argv = calloc((size_t)argc + 1, sizeof *argv);
    if (!argv)
        return PyErr_NoMemory();
    for (Py_ssize_t i = 0; i < argc; ++i) {
        const char *a = PyUnicode_AsUTF8(PyList_GET_ITEM(list, i));
        if (!a || !(argv[i] = strdup(a))) {
            for (Py_ssize_t j = 0; j < i; ++j)
                free(argv[j]);
            free(argv);
            return a ? PyErr_NoMemory() : NULL;
        }
    }
    PyObject *res = NULL;
    vf_py_cli_lock();
    memset(&out, 0, sizeof out);
    optind = 0; /* a fresh getopt scan */
    const int rc = cmd_sweep((int)argc, argv);
    if (rc != 0)
        vf_py_cli_raise("sweep: failed");
    else if (!out.header)
        PyErr_SetString(PyExc_RuntimeError, "sweep: nothing was run");
    else
        res = result();
    out_free();
    vf_py_cli_unlock();
    for (Py_ssize_t i = 0; i < argc; ++i)
        free(argv[i]);
    free(argv);
    return res;
}
