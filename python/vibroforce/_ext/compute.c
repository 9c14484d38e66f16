/* compute.c - the array calls: steady, kc, omega_for_force, onset, flexure
 * and design over flat float64 arrays (the Python side broadcasts), one
 * library call per element on worker threads with the GIL released, each
 * thread with its own workspace. Every element is computed cold and on its
 * own, as `vibroforce steady` computes one point, so an element's result
 * does not depend on the others, on the array's shape or on the number of
 * threads. Results carry the keys of the CLI's JSON; where the status is
 * not ok the result values are NaN (and strings ""). */
#include "columns.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../../src/cli/design_opts.h"

#define STATUS_WIDTH 24

/* per-thread steady workspaces */
typedef struct {
    int n;
    vf_steady_workspace *ws[256];
} workspaces;

static int ws_new(workspaces *W, int threads)
{
    W->n = 0;
    for (int t = 0; t < threads; ++t) {
        W->ws[t] = vf_steady_workspace_new();
        if (!W->ws[t]) {
            for (int u = 0; u < t; ++u)
                vf_steady_workspace_free(W->ws[u]);
            PyErr_NoMemory();
            return -1;
        }
        W->n = t + 1;
    }
    return 0;
}

static void ws_free(workspaces *W)
{
    for (int t = 0; t < W->n; ++t)
        vf_steady_workspace_free(W->ws[t]);
    W->n = 0;
}

/* arguments shared by the array calls: (values, arrays..., threads) */
static int get_inputs(PyObject *args, int narr, vf_params *p, const double **in, npy_intp *n,
                      int *threads, PyObject **extra)
{
    const Py_ssize_t na = PyTuple_GET_SIZE(args);
    if (na < narr + 2) {
        PyErr_SetString(PyExc_TypeError, "wrong number of arguments");
        return -1;
    }
    if (vf_py_params(PyTuple_GET_ITEM(args, 0), p) != 0)
        return -1;
    *n = -1;
    for (int a = 0; a < narr; ++a) {
        npy_intp m;
        if (vf_py_in_f64(PyTuple_GET_ITEM(args, 1 + a), &in[a], &m) != 0)
            return -1;
        if (*n >= 0 && m != *n) {
            PyErr_SetString(PyExc_ValueError, "input arrays differ in size");
            return -1;
        }
        *n = m;
    }
    if (vf_py_threads(PyTuple_GET_ITEM(args, 1 + narr), threads) != 0)
        return -1;
    if (extra)
        *extra = na > narr + 2 ? PyTuple_GET_ITEM(args, narr + 2) : NULL;
    return 0;
}

/* ---- steady ------------------------------------------------------------------ */

typedef struct {
    vf_params p;
    const double *k, *b, *omega;
    workspaces W;
    vf_steady_options o;
    columns C;
    steady_cols S;
    int status, damping, onset, slimit;
} steady_ctx;

static void steady_kernel(void *vctx, int tid, long i)
{
    steady_ctx *x = vctx;
    vf_params p = x->p;
    p.k_n_per_m = x->k[i];
    p.b_n_s_per_m = x->b[i];
    p.omega_rad_s = x->omega[i];
    vf_steady s;
    vf_status st = vf_params_validate(&p, VF_PARAM_ALL, NULL);
    if (st == VF_OK) {
        st = vf_steady_solve(x->W.ws[tid], &p, &x->o, &s);
        col_s(&x->C, x->damping, i, vf_damping_str(vf_damping_of(&p)));
    } else {
        memset(&s, 0, sizeof s);
        s.status = st;
        if (isfinite(p.k_n_per_m) && p.k_n_per_m > 0 && isfinite(p.b_n_s_per_m) &&
            p.b_n_s_per_m >= 0)
            col_s(&x->C, x->damping, i, vf_damping_str(vf_damping_of(&p)));
    }
    s.status = st;
    col_s(&x->C, x->status, i, vf_status_str(st));
    col_f(&x->C, x->onset, i, vf_steady_onset_rad_s(x->W.ws[tid], &p));
    if (st == VF_ERR_STATIC_PUSH)
        col_f(&x->C, x->slimit, i, vf_static_push_force_n(&p));
    steady_cols_fill(&x->C, &x->S, i, &s, 1, 1);
}

/* steady(values, k, b, omega, threads) -> {key: flat array} */
PyObject *vf_py_steady(PyObject *self, PyObject *args)
{
    (void)self;
    steady_ctx *x = calloc(1, sizeof *x);
    if (!x)
        return PyErr_NoMemory();
    const double *in[3];
    npy_intp n;
    int threads;
    PyObject *res = NULL;
    if (get_inputs(args, 3, &x->p, in, &n, &threads, NULL) != 0)
        goto done;
    x->k = in[0];
    x->b = in[1];
    x->omega = in[2];
    vf_steady_options_default(&x->o);
    if ((x->status = cols_add_str(&x->C, n, "status", STATUS_WIDTH)) < 0 ||
        steady_cols_add(&x->C, n, &x->S, 1, 1) != 0 ||
        (x->damping = cols_add_str(&x->C, n, "damping", 12)) < 0 ||
        (x->onset = cols_add(&x->C, n, "omega_onset_rad_s", COL_F64, 1)) < 0 ||
        (x->slimit = cols_add(&x->C, n, "force_static_limit_n", COL_F64, 1)) < 0)
        goto done;
    if (ws_new(&x->W, threads < n ? threads : (n > 0 ? (int)n : 1)) != 0)
        goto done;
    if (vf_py_parallel(n, x->W.n, steady_kernel, x) == 0)
        res = cols_dict(&x->C);
done:
    ws_free(&x->W);
    cols_free(&x->C);
    free(x);
    return res;
}

/* ---- kc -------------------------------------------------------------------------- */

typedef struct {
    vf_params p;
    const double *omega, *b;
    workspaces W;
    vf_steady_options o;
    columns C;
    int status, kc, unbounded, beyond, onset, x1, fmean, fmin, fmax, shape;
} kc_ctx;

static void kc_kernel(void *vctx, int tid, long i)
{
    kc_ctx *x = vctx;
    vf_params p = x->p;
    p.omega_rad_s = x->omega[i];
    p.b_n_s_per_m = x->b[i];
    vf_kc kc;
    vf_status st = vf_params_validate(&p, VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_k), NULL);
    if (st == VF_OK) {
        st = vf_kc_compute(x->W.ws[tid], &p, &x->o, &kc);
        /* no finite k_c: nothing fails beyond it (as kc --json) */
        const int unb = st == VF_OK && isinf(kc.k_c_n_per_m);
        col_s(&x->C, x->beyond, i, unb ? "" : vf_status_str(kc.beyond));
        col_i(&x->C, x->unbounded, i, unb);
    }
    col_s(&x->C, x->status, i, vf_status_str(st));
    col_f(&x->C, x->onset, i, vf_steady_onset_rad_s(x->W.ws[tid], &p));
    if (st != VF_OK)
        return;
    col_f(&x->C, x->kc, i, kc.k_c_n_per_m);
    col_f(&x->C, x->x1, i, kc.at_kc.x1_m);
    col_f(&x->C, x->fmean, i, kc.at_kc.force_mean_n);
    col_f(&x->C, x->fmin, i, kc.at_kc.force_min_n);
    col_f(&x->C, x->fmax, i, kc.at_kc.force_max_n);
    col_s(&x->C, x->shape, i, kc.at_kc.cycle_shape);
}

/* kc(values, omega, b, threads) */
PyObject *vf_py_kc(PyObject *self, PyObject *args)
{
    (void)self;
    kc_ctx *x = calloc(1, sizeof *x);
    if (!x)
        return PyErr_NoMemory();
    const double *in[2];
    npy_intp n;
    int threads;
    PyObject *res = NULL;
    if (get_inputs(args, 2, &x->p, in, &n, &threads, NULL) != 0)
        goto done;
    x->omega = in[0];
    x->b = in[1];
    vf_steady_options_default(&x->o);
    if ((x->status = cols_add_str(&x->C, n, "status", STATUS_WIDTH)) < 0 ||
        (x->kc = cols_add(&x->C, n, "k_c_n_per_m", COL_F64, 1)) < 0 ||
        (x->unbounded = cols_add(&x->C, n, "k_c_unbounded", COL_I64, 1)) < 0 ||
        (x->beyond = cols_add_str(&x->C, n, "beyond_k_c", STATUS_WIDTH)) < 0 ||
        (x->onset = cols_add(&x->C, n, "omega_onset_rad_s", COL_F64, 1)) < 0 ||
        (x->x1 = cols_add(&x->C, n, "x1_at_k_c_m", COL_F64, 1)) < 0 ||
        (x->fmean = cols_add(&x->C, n, "force_mean_at_k_c_n", COL_F64, 1)) < 0 ||
        (x->fmin = cols_add(&x->C, n, "force_min_at_k_c_n", COL_F64, 1)) < 0 ||
        (x->fmax = cols_add(&x->C, n, "force_max_at_k_c_n", COL_F64, 1)) < 0 ||
        (x->shape = cols_add(&x->C, n, "cycle_shape_at_k_c", COL_STR, 1)) < 0)
        goto done;
    if (ws_new(&x->W, threads < n ? threads : (n > 0 ? (int)n : 1)) != 0)
        goto done;
    if (vf_py_parallel(n, x->W.n, kc_kernel, x) == 0)
        res = cols_dict(&x->C);
done:
    ws_free(&x->W);
    cols_free(&x->C);
    free(x);
    return res;
}

/* ---- omega for a force ---------------------------------------------------------- */

typedef struct {
    vf_params p;
    const double *force, *k, *b;
    workspaces W;
    vf_steady_options o;
    columns C;
    steady_cols S;
    int status, omega, fmax, sstatus, solve_iters, static_omega;
    /* per thread: the last speed scan and the (k, b) it is for; a scan is
     * a function of them alone, so reusing it changes nothing */
    vf_omega_scan *scan[256];
    double scan_k[256], scan_b[256];
    vf_status scan_st[256];
} omega_ctx;

static void omega_kernel(void *vctx, int tid, long i)
{
    omega_ctx *x = vctx;
    vf_params p = x->p;
    p.k_n_per_m = x->k[i];
    p.b_n_s_per_m = x->b[i];
    const double F = x->force[i];
    vf_status st = vf_params_validate(&p, VF_PARAM_ALL & ~VF_PARAM_BIT(VF_PARAM_OMEGA), NULL);
    if (st == VF_OK && !(isfinite(F) && F > 0.0))
        st = VF_ERR_INVALID_INPUT;
    vf_omega_scan *scan = x->scan[tid];
    vf_omega_result r;
    if (st == VF_OK) {
        if (!(x->scan_k[tid] == p.k_n_per_m && x->scan_b[tid] == p.b_n_s_per_m)) {
            x->scan_st[tid] = vf_omega_scan_compute(x->W.ws[tid], &p, &x->o, scan);
            x->scan_k[tid] = p.k_n_per_m;
            x->scan_b[tid] = p.b_n_s_per_m;
        }
        st = x->scan_st[tid];
        if (st == VF_OK)
            st = vf_omega_for_force(x->W.ws[tid], scan, &x->o, F, &r);
        double fmax = 0.0;
        for (int j = 0; j < scan->n; ++j)
            if (scan->state[j].status == VF_OK && scan->state[j].force_mean_n > fmax)
                fmax = scan->state[j].force_mean_n;
        col_f(&x->C, x->fmax, i, fmax);
    }
    col_s(&x->C, x->status, i, vf_status_str(st));
    col_s(&x->C, x->S.stab, i, "unknown");
    /* as the CLI: the steady state's status at the speed found, or the
     * failure; at a static push the speed from which it is static */
    col_s(&x->C, x->sstatus, i, vf_status_str(st == VF_OK ? r.state.status : st));
    if (st == VF_ERR_STATIC_PUSH)
        col_f(&x->C, x->static_omega, i, vf_static_push_omega_rad_s(&p, F));
    if (st != VF_OK)
        return;
    col_f(&x->C, x->omega, i, r.omega_rad_s);
    col_i(&x->C, x->solve_iters, i, r.iterations);
    steady_cols_fill(&x->C, &x->S, i, &r.state, 1, 1);
}

/* omega_for_force(values, force, k, b, threads) */
PyObject *vf_py_omega_for_force(PyObject *self, PyObject *args)
{
    (void)self;
    omega_ctx *x = calloc(1, sizeof *x);
    if (!x)
        return PyErr_NoMemory();
    const double *in[3];
    npy_intp n;
    int threads;
    PyObject *res = NULL;
    if (get_inputs(args, 3, &x->p, in, &n, &threads, NULL) != 0)
        goto done;
    x->force = in[0];
    x->k = in[1];
    x->b = in[2];
    vf_steady_options_default(&x->o);
    if ((x->status = cols_add_str(&x->C, n, "status", STATUS_WIDTH)) < 0 ||
        (x->omega = cols_add(&x->C, n, "omega_rad_s", COL_F64, 1)) < 0 ||
        (x->fmax = cols_add(&x->C, n, "force_max_certified_n", COL_F64, 1)) < 0 ||
        (x->sstatus = cols_add_str(&x->C, n, "steady_status", STATUS_WIDTH)) < 0 ||
        (x->solve_iters = cols_add(&x->C, n, "omega_solve_iterations", COL_I64, 1)) < 0 ||
        (x->static_omega = cols_add(&x->C, n, "omega_static_push_rad_s", COL_F64, 1)) < 0 ||
        steady_cols_add(&x->C, n, &x->S, 1, 1) != 0)
        goto done;
    if (ws_new(&x->W, threads < n ? threads : (n > 0 ? (int)n : 1)) != 0)
        goto done;
    for (int t = 0; t < x->W.n; ++t) {
        x->scan[t] = malloc(sizeof *x->scan[t]);
        x->scan_k[t] = x->scan_b[t] = NAN;
        if (!x->scan[t]) {
            PyErr_NoMemory();
            goto done;
        }
    }
    if (vf_py_parallel(n, x->W.n, omega_kernel, x) == 0)
        res = cols_dict(&x->C);
done:
    for (int t = 0; t < 256; ++t)
        free(x->scan[t]);
    ws_free(&x->W);
    cols_free(&x->C);
    free(x);
    return res;
}

/* ---- onset ------------------------------------------------------------------------ */

typedef struct {
    vf_params p;
    const double *mo;
    columns C;
    int status, mass, cmin, thcmin, onset, lift, ratio, ths, the, cminf, cminb, thcminb, loco,
        dir, method;
} onset_ctx;

static void onset_kernel(void *vctx, int tid, long i)
{
    (void)tid;
    onset_ctx *x = vctx;
    vf_params p = x->p;
    const double MO = x->mo[i];
    p.object_mass_kg = MO;
    vf_status st = vf_params_validate(&p, VF_PARAM_PLATFORM | VF_PARAM_BIT(VF_PARAM_OBJECT_MASS) |
                                              VF_PARAM_OBJECT_FRICTION, NULL);
    vf_onset on;
    if (st == VF_OK)
        st = vf_onset_compute(&p, MO, &on);
    col_s(&x->C, x->status, i, vf_status_str(st));
    if (st != VF_OK && st != VF_ERR_NO_LOCOMOTION)
        return;
    /* no_locomotion: the speeds that exist are given, as the CLI gives them */
    col_f(&x->C, x->cmin, i, on.omega_c_min_rad_s);
    col_f(&x->C, x->thcmin, i, on.theta_c_min_rad);
    col_f(&x->C, x->onset, i, on.omega_onset_rad_s);
    col_f(&x->C, x->lift, i, on.omega_liftoff_rad_s);
    col_f(&x->C, x->ratio, i, on.drive_ratio_onset);
    col_f(&x->C, x->ths, i, on.theta_slip_start_rad);
    col_f(&x->C, x->the, i, on.theta_slip_end_rad);
    col_f(&x->C, x->cminf, i, on.omega_c_min_rad_s);
    col_f(&x->C, x->cminb, i, on.omega_c_min_backward_rad_s);
    col_f(&x->C, x->thcminb, i, on.theta_c_min_backward_rad);
    col_f(&x->C, x->loco, i, on.omega_locomotion_rad_s);
    col_s(&x->C, x->dir, i,
          on.locomotion_direction > 0 ? "forward" : on.locomotion_direction < 0 ? "backward" : "none");
    col_s(&x->C, x->method, i, vf_onset_method_str(on.method));
}

/* onset(values, object_mass, threads) */
PyObject *vf_py_onset(PyObject *self, PyObject *args)
{
    (void)self;
    onset_ctx *x = calloc(1, sizeof *x);
    if (!x)
        return PyErr_NoMemory();
    const double *in[1];
    npy_intp n;
    int threads;
    PyObject *res = NULL;
    columns *C = &x->C;
    if (get_inputs(args, 1, &x->p, in, &n, &threads, NULL) != 0)
        goto done;
    x->mo = in[0];
    if ((x->status = cols_add_str(C, n, "status", STATUS_WIDTH)) < 0 ||
        (x->cmin = cols_add(C, n, "omega_c_min_rad_s", COL_F64, 1)) < 0 ||
        (x->thcmin = cols_add(C, n, "theta_c_min_rad", COL_F64, 1)) < 0 ||
        (x->onset = cols_add(C, n, "omega_onset_rad_s", COL_F64, 1)) < 0 ||
        (x->lift = cols_add(C, n, "omega_liftoff_rad_s", COL_F64, 1)) < 0 ||
        (x->ratio = cols_add(C, n, "drive_ratio_onset", COL_F64, 1)) < 0 ||
        (x->ths = cols_add(C, n, "theta_slip_start_rad", COL_F64, 1)) < 0 ||
        (x->the = cols_add(C, n, "theta_slip_end_rad", COL_F64, 1)) < 0 ||
        (x->cminf = cols_add(C, n, "omega_c_min_forward_rad_s", COL_F64, 1)) < 0 ||
        (x->cminb = cols_add(C, n, "omega_c_min_backward_rad_s", COL_F64, 1)) < 0 ||
        (x->thcminb = cols_add(C, n, "theta_c_min_backward_rad", COL_F64, 1)) < 0 ||
        (x->loco = cols_add(C, n, "omega_locomotion_rad_s", COL_F64, 1)) < 0 ||
        (x->dir = cols_add_str(C, n, "locomotion_direction", 8)) < 0 ||
        (x->method = cols_add_str(C, n, "onset_method", 16)) < 0)
        goto done;
    if (vf_py_parallel(n, threads, onset_kernel, x) == 0)
        res = cols_dict(C);
done:
    cols_free(C);
    free(x);
    return res;
}

/* ---- flexure ------------------------------------------------------------------------ */

typedef struct {
    const double *v[7]; /* E, length, thickness, width, k, force_max, yield; NULL: not given */
    vf_flexure_unknown u;
    columns C;
    int status, k, E, l, t, w, fmax, defl, stress, safety;
} flex_ctx;

static void flex_kernel(void *vctx, int tid, long i)
{
    (void)tid;
    flex_ctx *x = vctx;
    double v[7];
    vf_status st = VF_OK;
    for (int j = 0; j < 7; ++j) {
        v[j] = x->v[j] ? x->v[j][i] : NAN;
        if (x->v[j] && !(isfinite(v[j]) && v[j] > 0.0))
            st = VF_ERR_INVALID_INPUT;
    }
    vf_flexure f = {v[0], v[1], v[2], v[3], v[4]};
    if (st == VF_OK)
        st = vf_flexure_solve(&f, x->u);
    const int fm = x->v[5] != NULL, ys = x->v[6] != NULL;
    const double stress = fm ? vf_flexure_tip_stress_pa(&f, v[5]) : NAN;
    const double defl = fm ? v[5] / f.k_n_per_m : NAN;
    const double safety = ys ? v[6] / stress : NAN;
    if (st == VF_OK && fm &&
        !(isfinite(stress) && stress >= DBL_MIN && isfinite(defl) && defl >= DBL_MIN &&
          (!ys || (isfinite(safety) && safety >= DBL_MIN))))
        st = VF_ERR_INVALID_INPUT; /* beyond the range of doubles, as the CLI refuses it */
    col_s(&x->C, x->status, i, vf_status_str(st));
    if (st != VF_OK)
        return;
    col_f(&x->C, x->k, i, f.k_n_per_m);
    col_f(&x->C, x->E, i, f.E_pa);
    col_f(&x->C, x->l, i, f.length_m);
    col_f(&x->C, x->t, i, f.thickness_m);
    col_f(&x->C, x->w, i, f.width_m);
    if (fm) {
        col_f(&x->C, x->fmax, i, v[5]);
        col_f(&x->C, x->defl, i, defl);
        col_f(&x->C, x->stress, i, stress);
    }
    if (ys)
        col_f(&x->C, x->safety, i, safety);
}

/* flexure(unknown, (E, length, thickness, width, k, force_max, yield)) with
 * None for what is not given; the arrays of one size */
PyObject *vf_py_flexure(PyObject *self, PyObject *args)
{
    (void)self;
    int u;
    PyObject *vals;
    if (!PyArg_ParseTuple(args, "iO!", &u, &PyTuple_Type, &vals) || PyTuple_GET_SIZE(vals) != 7) {
        if (!PyErr_Occurred())
            PyErr_SetString(PyExc_TypeError, "flexure: expected 7 values");
        return NULL;
    }
    flex_ctx *x = calloc(1, sizeof *x);
    if (!x)
        return PyErr_NoMemory();
    PyObject *res = NULL;
    columns *C = &x->C;
    npy_intp n = -1;
    x->u = (vf_flexure_unknown)u;
    for (int j = 0; j < 7; ++j) {
        PyObject *o = PyTuple_GET_ITEM(vals, j);
        if (o == Py_None)
            continue;
        npy_intp m;
        if (vf_py_in_f64(o, &x->v[j], &m) != 0)
            goto done;
        n = m;
    }
    if (n < 0) {
        PyErr_SetString(PyExc_ValueError, "flexure: no values");
        goto done;
    }
    if ((x->status = cols_add_str(C, n, "status", STATUS_WIDTH)) < 0 ||
        (x->k = cols_add(C, n, "k_n_per_m", COL_F64, 1)) < 0 ||
        (x->E = cols_add(C, n, "E_pa", COL_F64, 1)) < 0 ||
        (x->l = cols_add(C, n, "length_m", COL_F64, 1)) < 0 ||
        (x->t = cols_add(C, n, "thickness_m", COL_F64, 1)) < 0 ||
        (x->w = cols_add(C, n, "width_m", COL_F64, 1)) < 0)
        goto done;
    if (x->v[5] && ((x->fmax = cols_add(C, n, "force_max_n", COL_F64, 1)) < 0 ||
                    (x->defl = cols_add(C, n, "deflection_m", COL_F64, 1)) < 0 ||
                    (x->stress = cols_add(C, n, "stress_pa", COL_F64, 1)) < 0))
        goto done;
    if (x->v[6] && (x->safety = cols_add(C, n, "safety_factor", COL_F64, 1)) < 0)
        goto done;
    if (vf_py_parallel(n, 1, flex_kernel, x) == 0)
        res = cols_dict(C);
done:
    cols_free(C);
    free(x);
    return res;
}

/* ---- design ---------------------------------------------------------------------------- */

typedef struct {
    vf_design_problem base;
    int tol_given, inner_threads;
    const double *force, *margin;
    columns C;
    steady_cols S;
    int status, objective, k, b, omega, t, l, w, sstatus, kc, stress, safety, defl, active,
        violated, nlopt, evals, shape, message;
} design_ctx;

static void design_kernel(void *vctx, int tid, long i)
{
    (void)tid;
    design_ctx *x = vctx;
    vf_design_problem p = x->base;
    p.force_n = x->force[i];
    p.margin = x->margin[i];
    p.threads = x->inner_threads;
    if (!x->tol_given)
        p.force_tol_n = 0.01 * p.force_n;
    vf_error why;
    char msg[640] = "";
    vf_status st = VF_OK;
    if (!(isfinite(p.force_n) && p.force_n > 0.0)) {
        st = VF_ERR_INVALID_INPUT;
        snprintf(msg, sizeof msg, "force: must be > 0 N, got %g", p.force_n);
    } else if (vf_design_check(&p, &why) != VF_OK) {
        st = VF_ERR_INVALID_INPUT;
        snprintf(msg, sizeof msg, "--%.60s: %.560s", why.name, why.message);
    }
    col_s(&x->C, x->objective, i, vf_objective_str(p.objective));
    if (st != VF_OK) {
        col_s(&x->C, x->status, i, vf_status_str(st));
        col_s(&x->C, x->message, i, msg);
        col_s(&x->C, x->S.stab, i, "unknown");
        return;
    }
    vf_design_result *r = malloc(sizeof *r);
    if (!r) {
        col_s(&x->C, x->status, i, vf_status_str(VF_ERR_NO_MEMORY));
        return;
    }
    st = vf_design_solve(&p, r);
    col_s(&x->C, x->status, i, vf_status_str(st));
    col_i(&x->C, x->evals, i, r->evaluations);
    if (r->nlopt_result_str)
        col_s(&x->C, x->nlopt, i, r->nlopt_result_str);
    if (r->violated)
        col_s(&x->C, x->violated, i, r->violated);
    if (st == VF_OK) {
        col_f(&x->C, x->k, i, r->k_n_per_m);
        col_f(&x->C, x->b, i, r->b_n_s_per_m);
        col_f(&x->C, x->omega, i, r->omega_rad_s);
        col_f(&x->C, x->t, i, r->thickness_m);
        col_f(&x->C, x->l, i, r->length_m);
        col_f(&x->C, x->w, i, r->width_m);
        col_f(&x->C, x->kc, i, r->k_c_n_per_m);
        col_f(&x->C, x->stress, i, r->stress_pa);
        col_f(&x->C, x->safety, i, r->safety_factor);
        col_f(&x->C, x->defl, i, r->deflection_m);
        col_s(&x->C, x->active, i, r->active);
        col_s(&x->C, x->sstatus, i, vf_status_str(r->state.status));
        steady_cols_fill(&x->C, &x->S, i, &r->state, 1, 1);
    } else {
        col_s(&x->C, x->S.stab, i, "unknown");
    }
    free(r);
}

/* design(values, force, margin, threads, settings) with settings
 * [(name, text), ...] in the CLI's names ("max-ripple", "b-range", ...),
 * set by the CLI's own cli_design_set; a bad setting raises ValueError */
PyObject *vf_py_design(PyObject *self, PyObject *args)
{
    (void)self;
    design_ctx *x = calloc(1, sizeof *x);
    if (!x)
        return PyErr_NoMemory();
    const double *in[2];
    npy_intp n;
    int threads;
    PyObject *settings = NULL, *res = NULL, *seq = NULL;
    columns *C = &x->C;
    vf_params p;
    if (get_inputs(args, 2, &p, in, &n, &threads, &settings) != 0)
        goto done;
    x->force = in[0];
    x->margin = in[1];
    vf_design_problem_default(&x->base);
    x->base.params = p;
    if (settings) {
        seq = PySequence_Fast(settings, "settings must be a sequence");
        if (!seq)
            goto done;
        for (Py_ssize_t j = 0; j < PySequence_Fast_GET_SIZE(seq); ++j) {
            const char *name, *text;
            if (!PyArg_ParseTuple(PySequence_Fast_GET_ITEM(seq, j), "ss", &name, &text))
                goto done;
            char err[400];
            if (cli_design_set(&x->base, name, text, err, sizeof err) != 0) {
                PyErr_Format(PyExc_ValueError, "%s: %s", name, err);
                goto done;
            }
            if (strcmp(name, "force-tol") == 0)
                x->tol_given = 1;
        }
    }
    /* many designs: one thread each; one design: its own threads */
    x->inner_threads = n > 1 ? 1 : threads;
    if ((x->status = cols_add_str(C, n, "status", STATUS_WIDTH)) < 0 ||
        (x->message = cols_add_str(C, n, "message", 320)) < 0 ||
        (x->objective = cols_add_str(C, n, "objective", 8)) < 0 ||
        (x->k = cols_add(C, n, "k_n_per_m", COL_F64, 1)) < 0 ||
        (x->b = cols_add(C, n, "b_n_s_per_m", COL_F64, 1)) < 0 ||
        (x->omega = cols_add(C, n, "omega_rad_s", COL_F64, 1)) < 0 ||
        (x->t = cols_add(C, n, "thickness_m", COL_F64, 1)) < 0 ||
        (x->l = cols_add(C, n, "length_m", COL_F64, 1)) < 0 ||
        (x->w = cols_add(C, n, "width_m", COL_F64, 1)) < 0 ||
        (x->sstatus = cols_add_str(C, n, "steady_status", STATUS_WIDTH)) < 0 ||
        steady_cols_add(C, n, &x->S, 1, 1) != 0 ||
        (x->kc = cols_add(C, n, "k_c_n_per_m", COL_F64, 1)) < 0 ||
        (x->stress = cols_add(C, n, "stress_pa", COL_F64, 1)) < 0 ||
        (x->safety = cols_add(C, n, "safety_factor", COL_F64, 1)) < 0 ||
        (x->defl = cols_add(C, n, "deflection_m", COL_F64, 1)) < 0 ||
        (x->active = cols_add_str(C, n, "active_constraints", 256)) < 0 ||
        (x->violated = cols_add_str(C, n, "violated_constraint", 16)) < 0 ||
        (x->nlopt = cols_add_str(C, n, "nlopt_result", 24)) < 0 ||
        (x->evals = cols_add(C, n, "evaluations", COL_I64, 1)) < 0)
        goto done;
    if (vf_py_parallel(n, n > 1 ? threads : 1, design_kernel, x) == 0)
        res = cols_dict(C);
done:
    Py_XDECREF(seq);
    cols_free(C);
    free(x);
    return res;
}
