/* simulate.c - one run of the event-driven simulator (sim.h) with its
 * trace as arrays: the columns of `vibroforce simulate --out` (every mode
 * switch and the uniform samples) plus the event and the cycle of each
 * row, and the summary under the keys of its JSON. The GIL is released
 * during the run. */
#include "ext.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { T_T, T_THETA, T_XP, T_VP, T_XO, T_VO, T_D, T_F, T_NF };

typedef struct {
    double *f[T_NF];
    signed char *pmode, *omode, *contact, *event;
    long long *cycle;
    long n, cap;
    int oom;
} trace_buf;

static int grow(trace_buf *t)
{
    const long cap = t->cap ? 2 * t->cap : 4096;
    for (int j = 0; j < T_NF; ++j) {
        double *p = realloc(t->f[j], sizeof *p * (size_t)cap);
        if (!p)
            return -1;
        t->f[j] = p;
    }
    signed char **c[] = {&t->pmode, &t->omode, &t->contact, &t->event};
    for (int j = 0; j < 4; ++j) {
        signed char *p = realloc(*c[j], (size_t)cap);
        if (!p)
            return -1;
        *c[j] = p;
    }
    long long *cy = realloc(t->cycle, sizeof *cy * (size_t)cap);
    if (!cy)
        return -1;
    t->cycle = cy;
    t->cap = cap;
    return 0;
}

static int on_row(void *user, const vf_sim_row *r)
{
    trace_buf *t = user;
    if (t->n == t->cap && grow(t) != 0) {
        t->oom = 1;
        return 1; /* stops the run */
    }
    const long i = t->n++;
    t->f[T_T][i] = r->t_s;
    t->f[T_THETA][i] = r->theta_rad;
    t->f[T_XP][i] = r->x_platform_m;
    t->f[T_VP][i] = r->v_platform_m_s;
    t->f[T_XO][i] = r->x_object_m;
    t->f[T_VO][i] = r->v_object_m_s;
    t->f[T_D][i] = r->deformation_m;
    t->f[T_F][i] = r->force_n;
    t->pmode[i] = (signed char)r->platform_mode;
    t->omode[i] = (signed char)r->object_mode;
    t->contact[i] = (signed char)r->contact;
    t->event[i] = (signed char)r->event;
    t->cycle[i] = r->cycle;
    return 0;
}

static void trace_free(trace_buf *t)
{
    for (int j = 0; j < T_NF; ++j)
        free(t->f[j]);
    free(t->pmode);
    free(t->omode);
    free(t->contact);
    free(t->event);
    free(t->cycle);
}

static PyObject *f64_copy(const double *v, long n)
{
    double *d;
    PyObject *a = vf_py_new_f64(n, &d);
    if (a && n)
        memcpy(d, v, sizeof *d * (size_t)n);
    return a;
}

static PyObject *i64_of(const signed char *v, const long long *w, long n)
{
    long long *d;
    PyObject *a = vf_py_new_i64(n, &d);
    for (long i = 0; a && i < n; ++i)
        d[i] = v ? v[i] : w[i];
    return a;
}

static PyObject *trace_dict(const trace_buf *t)
{
    static const char *const names[T_NF] = {"t_s", "theta_rad", "x_platform_m",
                                            "v_platform_m_s", "x_object_m", "v_object_m_s",
                                            "deformation_m", "force_n"};
    PyObject *d = PyDict_New();
    if (!d)
        return NULL;
    for (int j = 0; j < T_NF; ++j)
        if (vf_py_set(d, names[j], f64_copy(t->f[j], t->n)) != 0)
            goto fail;
    if (vf_py_set(d, "platform_mode", i64_of(t->pmode, NULL, t->n)) != 0 ||
        vf_py_set(d, "object_mode", i64_of(t->omode, NULL, t->n)) != 0 ||
        vf_py_set(d, "contact", i64_of(t->contact, NULL, t->n)) != 0 ||
        vf_py_set(d, "event_code", i64_of(t->event, NULL, t->n)) != 0 ||
        vf_py_set(d, "cycle", i64_of(NULL, t->cycle, t->n)) != 0)
        goto fail;
    return d;
fail:
    Py_DECREF(d);
    return NULL;
}

/* the run's options: the defaults with the arguments of simulate() */
static void sim_options(vf_sim_options *o, int target, double gap, long cycles, long tail,
                        int spc)
{
    vf_sim_options_default(o);
    o->target = (vf_target)target;
    o->gap_m = gap;
    o->cycles = cycles;
    o->tail_cycles = tail;
    o->samples_per_cycle = spc;
}

/* sets the summary's numbers in sum (NaN and None where the run failed,
 * ok == 0); -1 with the error */
static int set_summary_values(PyObject *sum, int ok, const vf_sim_summary *s)
{
    const double nan = NAN;
#define NUM(key, v)                                                                      \
    do {                                                                                 \
        PyObject *o_ = PyFloat_FromDouble(ok ? (double)(v) : nan);                       \
        if (!o_ || PyDict_SetItemString(sum, key, o_) != 0) {                            \
            Py_XDECREF(o_);                                                              \
            goto fail;                                                                   \
        }                                                                                \
        Py_DECREF(o_);                                                                   \
    } while (0)
#define INT(key, v)                                                                      \
    do {                                                                                 \
        PyObject *o_ = ok ? PyLong_FromLong((long)(v)) : Py_NewRef(Py_None);             \
        if (!o_ || PyDict_SetItemString(sum, key, o_) != 0) {                            \
            Py_XDECREF(o_);                                                              \
            goto fail;                                                                   \
        }                                                                                \
        Py_DECREF(o_);                                                                   \
    } while (0)
    NUM("force_mean_n", s->force_mean_n);
    NUM("force_min_n", s->force_min_n);
    NUM("force_max_n", s->force_max_n);
    INT("contact_losses", s->contact_losses);
    INT("cycles", s->cycles);
    INT("events", s->events);
    INT("tail_cycles", s->tail_cycles);
    INT("contacts_made", s->contacts_made);
    NUM("impacts_per_s", s->impacts_per_s);
    NUM("drift_per_cycle_m", s->drift_per_cycle_m);
    NUM("speed_m_s", s->speed_m_s);
    INT("separations", s->separations);
    INT("tail_separations", s->tail_separations);
    INT("tail_contacts_made", s->tail_contacts_made);
    INT("tail_attached", s->tail_attached);
    NUM("x_platform_end_m", s->x_platform_end_m);
    NUM("force_peak_n", s->force_peak_n);
    NUM("t_peak_s", s->t_peak_s);
    NUM("t_end_s", s->t_end_s);
#undef NUM
#undef INT
    return 0;
fail:
    return -1;
}

/* sets the run's settings in sum, as the CLI's JSON records them; -1 with the error */
static int set_run_settings(PyObject *sum, const vf_sim_options *o)
{
    const char *tn = o->target == VF_TARGET_WALL ? "wall"
                     : o->target == VF_TARGET_OBJECT ? "object" : "none";
    PyObject *t_ = PyUnicode_FromString(tn), *g_ = PyFloat_FromDouble(o->gap_m),
             *n_ = PyLong_FromLong((long)o->samples_per_cycle);
    const int bad = !t_ || !g_ || !n_ || PyDict_SetItemString(sum, "target", t_) != 0 ||
                    PyDict_SetItemString(sum, "gap_m", g_) != 0 ||
                    PyDict_SetItemString(sum, "samples_per_cycle", n_) != 0;
    Py_XDECREF(t_);
    Py_XDECREF(g_);
    Py_XDECREF(n_);
    return bad ? -1 : 0;
}

/* the summary dict: the status, the summary's numbers and the run's
 * settings; NULL with the error */
static PyObject *summary_dict(vf_status st, const vf_sim_summary *s, const vf_sim_options *o)
{
    PyObject *sum = PyDict_New();
    if (!sum)
        return NULL;
    const int ok = st == VF_OK;
    PyObject *status = PyUnicode_FromString(vf_status_str(st)); /* the dict takes its own */
    const int bad = !status || PyDict_SetItemString(sum, "status", status) != 0;
    Py_XDECREF(status);
    if (bad || set_summary_values(sum, ok, s) != 0 || set_run_settings(sum, o) != 0) {
        Py_DECREF(sum);
        return NULL;
    }
    return sum;
}

/* simulate(values, target, gap, cycles, tail_cycles, samples_per_cycle,
 * trace) -> (summary dict, trace dict or None) */
PyObject *vf_py_simulate(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *vals;
    int target, spc, want_trace;
    double gap;
    long cycles, tail;
    if (!PyArg_ParseTuple(args, "Oidllip", &vals, &target, &gap, &cycles, &tail, &spc,
                          &want_trace))
        return NULL;
    vf_params p;
    if (vf_py_params(vals, &p) != 0)
        return NULL;
    vf_sim_options o;
    sim_options(&o, target, gap, cycles, tail, spc);
    trace_buf t;
    memset(&t, 0, sizeof t);
    vf_sim_summary s;
    vf_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vf_simulate(&p, &o, want_trace ? on_row : NULL, &t, &s);
    Py_END_ALLOW_THREADS
    if (t.oom) {
        trace_free(&t);
        return PyErr_NoMemory();
    }
    PyObject *sum = summary_dict(st, &s, &o), *tr = NULL;
    if (!sum)
        goto fail;
    if (want_trace) {
        tr = trace_dict(&t);
        if (!tr)
            goto fail;
    } else {
        tr = Py_NewRef(Py_None);
    }
    trace_free(&t);
    return Py_BuildValue("(NN)", sum, tr);
fail:
    trace_free(&t);
    Py_XDECREF(sum);
    Py_XDECREF(tr);
    return NULL;
}
