/* fit.c - fit(runs, fit=...): the calibration of fit.h (vf_fit_solve: one
 * sparse Ceres problem, standard errors from its covariance) on runs given
 * as columns with the names of `vibroforce fit --data` (omega_rad_s,
 * k_n_per_m, ..., force_mean_n, force_mean_sd_n, k_c_n_per_m, ...), NaN
 * for not measured. The result has the keys of `vibroforce fit --json`.
 * The GIL is released during the fit. */
#include "ext.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { C_OMEGA, C_K, C_B, C_MO, C_VAL, C_SD = C_VAL + VF_FIT_NQ, C_NROLES = C_SD + VF_FIT_NQ };

static const char *const qname[VF_FIT_NQ] = {"force_mean_n", "force_min_n", "force_max_n",
                                             "k_c_n_per_m"};

/* the runs from 12 float64 arrays of one length (C_* order); -1 with
 * ValueError (the CLI's rules for a row of --data) */
static int make_runs(PyObject *cols, vf_fit_run **runs, long *nruns)
{
    const double *col[C_NROLES];
    npy_intp n = -1;
    for (int c = 0; c < C_NROLES; ++c) {
        npy_intp m;
        if (vf_py_in_f64(PyTuple_GET_ITEM(cols, c), &col[c], &m) != 0)
            return -1;
        n = m;
    }
    vf_fit_run *r = calloc(n > 0 ? (size_t)n : 1, sizeof *r);
    if (!r) {
        PyErr_NoMemory();
        return -1;
    }
    for (npy_intp i = 0; i < n; ++i) {
        vf_fit_run *q = &r[i];
        vf_fit_run_clear(q);
        q->omega_rad_s = col[C_OMEGA][i];
        q->k_n_per_m = col[C_K][i];
        q->b_n_s_per_m = col[C_B][i];
        q->object_mass_kg = col[C_MO][i];
        for (int k = 0; k < VF_FIT_NQ; ++k) {
            q->value[k] = col[C_VAL + k][i];
            q->sd[k] = col[C_SD + k][i];
            if (isnan(q->value[k]) && !isnan(q->sd[k])) {
                PyErr_Format(PyExc_ValueError, "run %ld: an sd of %s without %s", (long)i,
                             qname[k], qname[k]);
                goto bad;
            }
        }
        const int has_f = !isnan(q->value[VF_FIT_MEAN]), has_kc = !isnan(q->value[VF_FIT_KC]);
        if (has_f == has_kc) {
            PyErr_Format(PyExc_ValueError,
                         "run %ld: a run gives force_mean_n (a push) or k_c_n_per_m (a critical "
                         "stiffness), %s",
                         (long)i, has_f ? "not both" : "and this one gives neither");
            goto bad;
        }
        if (has_kc) {
            q->kind = VF_FIT_RUN_KC;
            if (!isnan(q->k_n_per_m)) {
                PyErr_Format(PyExc_ValueError,
                             "run %ld: a k_c observation measures the stiffness: leave "
                             "k_n_per_m NaN", (long)i);
                goto bad;
            }
        }
        if (vf_fit_run_detached(q)) {
            /* PyErr_Format has no %g: the number is formatted here */
            char why[320];
            snprintf(why, sizeof why,
                     "run %ld: the measured minimum force %g N is indistinguishable from 0: "
                     "the manipulator lets go or pushes in impacts, which no steady push "
                     "describes; the run is refused (remove it)",
                     (long)i, q->value[VF_FIT_MIN]);
            PyErr_SetString(PyExc_ValueError, why);
            goto bad;
        }
    }
    *runs = r;
    *nruns = n;
    return 0;
bad:
    free(r);
    return -1;
}

/* a vector of m values (n = 0) or an n x m matrix with row stride `stride` */
static PyObject *f64_of(const double *v, long n, long stride, long m)
{
    double *d;
    npy_intp dims[2] = {n ? n : m, m};
    PyObject *a = PyArray_SimpleNew(n ? 2 : 1, dims, NPY_FLOAT64);
    if (!n)
        n = 1;
    if (!a)
        return NULL;
    d = PyArray_DATA((PyArrayObject *)a);
    for (long i = 0; i < n; ++i)
        for (long j = 0; j < m; ++j)
            d[i * m + j] = v[i * stride + j];
    return a;
}

/* the fitted parameters from [(name, lo, hi), ...] into fp, their count in
 * *np_; -1 with TypeError or ValueError */
static int fit_params(PyObject *plist, vf_fit_param *fp, Py_ssize_t *np_)
{
    PyObject *seq = PySequence_Fast(plist, "fit: parameters must be a sequence");
    if (!seq)
        return -1;
    *np_ = PySequence_Fast_GET_SIZE(seq);
    if (*np_ < 1 || *np_ > VF_FIT_MAX_PARAMS) {
        Py_DECREF(seq);
        PyErr_Format(PyExc_ValueError, "fit: between 1 and %d parameters, got %zd",
                     VF_FIT_MAX_PARAMS, *np_);
        return -1;
    }
    for (Py_ssize_t i = 0; i < *np_; ++i) {
        const char *name;
        double lo, hi;
        vf_error e;
        if (!PyArg_ParseTuple(PySequence_Fast_GET_ITEM(seq, i), "sdd", &name, &lo, &hi)) {
            Py_DECREF(seq);
            return -1;
        }
        if (vf_fit_param_from_name(name, &fp[i], &e) != VF_OK) {
            Py_DECREF(seq);
            PyErr_Format(PyExc_ValueError, "fit: %s", e.message);
            return -1;
        }
        fp[i].lo = lo;
        fp[i].hi = hi;
    }
    Py_DECREF(seq);
    return 0;
}

/* the solver's options: the defaults, and each argument that is given */
static void fit_options(vf_fit_options *o, int maxit, int solver, int threads, double maxcond,
                        int cov)
{
    vf_fit_options_default(o);
    if (maxit > 0)
        o->max_iterations = maxit;
    o->linear_solver = (vf_fit_linear_solver)solver;
    o->threads = threads;
    if (maxcond > 0)
        o->max_condition = maxcond;
    o->covariance = cov;
}

/* "parameter_order": the fitted parameters' names as a tuple */
static PyObject *parameter_names(const vf_fit_result *res)
{
    const int P = res->nparams;
    PyObject *names = PyTuple_New(P);
    for (int i = 0; names && i < P; ++i)
        PyTuple_SET_ITEM(names, i, PyUnicode_FromString(res->name[i]));
    return names;
}

/* "unidentifiable": the names of the parameters the data cannot separate */
static PyObject *unidentifiable_names(const vf_fit_result *res)
{
    const int P = res->nparams;
    PyObject *unid = PyList_New(0);
    for (int i = 0; unid && i < P; ++i)
        if (res->unidentifiable & (1u << i)) {
            PyObject *s = PyUnicode_FromString(res->name[i]);
            PyList_Append(unid, s);
            Py_XDECREF(s);
        }
    return unid;
}

/* sets rd's per-run lists: "status", "start_status", "cycle_shape", "kind" */
static void set_run_labels(PyObject *rd, const vf_fit_run *runs, long nruns,
                           const vf_fit_run_result *rr)
{
    PyObject *status = PyList_New(nruns), *sstatus = PyList_New(nruns),
             *shape = PyList_New(nruns), *kind = PyList_New(nruns);
    for (long i = 0; status && sstatus && shape && kind && i < nruns; ++i) {
        PyList_SET_ITEM(status, i, PyUnicode_FromString(vf_status_str(rr[i].status)));
        PyList_SET_ITEM(sstatus, i, PyUnicode_FromString(vf_status_str(rr[i].start_status)));
        PyList_SET_ITEM(shape, i, PyUnicode_FromString(rr[i].cycle_shape));
        PyList_SET_ITEM(kind, i, PyUnicode_FromString(runs[i].kind == VF_FIT_RUN_KC ? "k_c"
                                                                                  : "force"));
    }
    PyDict_SetItemString(rd, "status", status);
    PyDict_SetItemString(rd, "start_status", sstatus);
    PyDict_SetItemString(rd, "cycle_shape", shape);
    PyDict_SetItemString(rd, "kind", kind);
    Py_XDECREF(status);
    Py_XDECREF(sstatus);
    Py_XDECREF(shape);
    Py_XDECREF(kind);
}

/* sets rd's per-run arrays "predicted_Q" and "residual_Q" for every quantity Q */
static void set_run_predictions(PyObject *rd, long nruns, const vf_fit_run_result *rr)
{
    for (int q = 0; q < VF_FIT_NQ; ++q) {
        char key[64];
        double *pv, *rv;
        PyObject *pa = vf_py_new_f64(nruns, &pv), *ra = vf_py_new_f64(nruns, &rv);
        for (long i = 0; pa && ra && i < nruns; ++i) {
            pv[i] = rr[i].predicted[q];
            rv[i] = rr[i].residual[q];
        }
        snprintf(key, sizeof key, "predicted_%s", qname[q]);
        vf_py_set(rd, key, pa);
        snprintf(key, sizeof key, "residual_%s", qname[q]);
        vf_py_set(rd, key, ra);
    }
}

/* "runs": the per-run lists and arrays, NULL if the dict cannot be made */
static PyObject *run_dict(const vf_fit_run *runs, long nruns, const vf_fit_run_result *rr)
{
    PyObject *rd = PyDict_New();
    if (rd) {
        set_run_labels(rd, runs, nruns, rr);
        set_run_predictions(rd, nruns, rr);
    }
    return rd;
}

/* the result dict under the keys of `vibroforce fit --json`; it takes the
 * references of names, unid and rd */
static PyObject *result_dict(vf_status st, const vf_fit_result *res, PyObject *names,
                             PyObject *unid, PyObject *rd)
{
    const int P = res->nparams;
    return Py_BuildValue(
        "{s:s,s:s,s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:d,s:l,s:l,s:d,s:O,s:d,s:d,s:d,s:i,s:i,s:d,s:d,"
        "s:d,s:l,s:N,s:N}",
        "status", vf_status_str(st), "message", res->message, "parameter_order", names,
        "parameters", f64_of(res->value, 0, 0, P), "start", f64_of(res->start, 0, 0, P),
        "standard_errors", f64_of(res->standard_error, 0, 0, P), "correlation",
        f64_of(res->correlation, P, VF_FIT_MAX_PARAMS, P), "covariance",
        f64_of(res->covariance, P, VF_FIT_MAX_PARAMS, P), "unidentifiable", unid, "chi2",
        res->chi2, "dof", res->dof, "measurements", res->measurements, "reduced_chi2",
        res->reduced_chi2, "sd_given", res->sd_given ? Py_True : Py_False, "sd_assumed_n",
        res->sd_assumed_n, "sd_estimated_n", res->sd_estimated_n, "condition_index",
        res->condition_index, "iterations", res->iterations, "shape_restarts",
        res->shape_restarts, "initial_cost", res->initial_cost, "final_cost", res->final_cost,
        "max_cycle_residual", res->max_cycle_residual, "runs_not_certified",
        res->runs_not_certified, "runs", rd, "fitted", vf_py_params_tuple(&res->fitted));
}

/* fit(values, run_columns, [(name, lo, hi), ...], (max_iterations,
 * linear_solver, threads, max_condition, covariance)) -> dict */
PyObject *vf_py_fit(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *vals, *cols, *plist;
    int maxit, solver, threads, cov;
    double maxcond;
    if (!PyArg_ParseTuple(args, "OO!O(iiidp)", &vals, &PyTuple_Type, &cols, &plist, &maxit,
                          &solver, &threads, &maxcond, &cov))
        return NULL;
    if (PyTuple_GET_SIZE(cols) != C_NROLES) {
        PyErr_SetString(PyExc_TypeError, "fit: expected 12 run columns");
        return NULL;
    }
    vf_params start;
    if (vf_py_params(vals, &start) != 0)
        return NULL;
    vf_fit_param fp[VF_FIT_MAX_PARAMS];
    Py_ssize_t np_;
    if (fit_params(plist, fp, &np_) != 0)
        return NULL;
    vf_fit_run *runs;
    long nruns;
    if (make_runs(cols, &runs, &nruns) != 0)
        return NULL;
    vf_fit_options o;
    fit_options(&o, maxit, solver, threads, maxcond, cov);
    vf_fit_result *res = calloc(1, sizeof *res);
    vf_fit_run_result *rr = calloc(nruns > 0 ? (size_t)nruns : 1, sizeof *rr);
    if (!res || !rr) {
        free(res);
        free(rr);
        free(runs);
        return PyErr_NoMemory();
    }
    vf_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vf_fit_solve(&start, runs, nruns, fp, (int)np_, &o, res, rr);
    Py_END_ALLOW_THREADS
    PyObject *d = NULL;
    if (st == VF_ERR_INVALID_INPUT) {
        PyErr_Format(PyExc_ValueError, "fit: %s", res->message);
        goto done;
    }
    if (st == VF_ERR_NO_MEMORY) {
        PyErr_NoMemory();
        goto done;
    }
    PyObject *names = parameter_names(res);
    PyObject *unid = unidentifiable_names(res);
    PyObject *rd = run_dict(runs, nruns, rr);
    d = result_dict(st, res, names, unid, rd);
done:
    free(res);
    free(rr);
    free(runs);
    return d;
}
