/* params.c - the model parameters from Python through the CLI's own code
 * (src/cli/cli_common.c, ini_file.c): the settings of a Params (field names
 * and shorthands, the most specific one winning, two of one level naming a
 * field refused), the strict INI reader of --params, and the checks each
 * command makes of its inputs, with the CLI's messages. */
#include "ext.h"

#include <string.h>

#include "../../../src/cli/cli.h"

/* bit mask of the fields set in cp */
static unsigned given_mask(const cli_params *cp)
{
    unsigned m = 0;
    for (int f = 0; f < VF_PARAM_COUNT; ++f)
        if (cp->set[f])
            m |= VF_PARAM_BIT(f);
    return m;
}

/* records [(name, value, origin), ...] into a layer; -1 on a Python error */
static int record(cli_params *cp, int layer, PyObject *settings)
{
    PyObject *seq = PySequence_Fast(settings, "settings must be a sequence");
    if (!seq)
        return -1;
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    for (Py_ssize_t i = 0; i < n; ++i) {
        const char *name, *origin;
        double v;
        if (!PyArg_ParseTuple(PySequence_Fast_GET_ITEM(seq, i), "sds", &name, &v, &origin)) {
            Py_DECREF(seq);
            return -1;
        }
        cli_params_record(cp, layer, name, v, origin);
    }
    Py_DECREF(seq);
    return 0;
}

/* params_make(settings) -> (values, given): a Params from its settings */
PyObject *vf_py_params_make(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *settings;
    if (!PyArg_ParseTuple(args, "O", &settings))
        return NULL;
    cli_params *cp = PyMem_Calloc(1, sizeof *cp);
    if (!cp)
        return PyErr_NoMemory();
    PyObject *res = NULL;
    vf_py_cli_lock();
    cli_params_init(cp);
    if (record(cp, CLI_LAYER_FLAGS, settings) == 0) {
        if (cli_params_load(cp) != 0 || cli_params_check(cp, 0) != 0)
            vf_py_cli_raise("invalid parameters");
        else
            res = Py_BuildValue("(NI)", vf_py_params_tuple(&cp->p), given_mask(cp));
    }
    vf_py_cli_unlock();
    PyMem_Free(cp);
    return res;
}

/* params_from_ini(path) -> (values, given): a --params file, read and
 * checked as every command reads it */
PyObject *vf_py_params_from_ini(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *path_obj;
    if (!PyArg_ParseTuple(args, "O&", PyUnicode_FSConverter, &path_obj))
        return NULL;
    cli_params *cp = PyMem_Calloc(1, sizeof *cp);
    if (!cp) {
        Py_DECREF(path_obj);
        return PyErr_NoMemory();
    }
    PyObject *res = NULL;
    vf_py_cli_lock();
    cli_params_init(cp);
    cp->params_path = PyBytes_AS_STRING(path_obj);
    if (cli_params_load(cp) != 0 || cli_params_check(cp, 0) != 0)
        vf_py_cli_raise("invalid params file");
    else
        res = Py_BuildValue("(NI)", vf_py_params_tuple(&cp->p), given_mask(cp));
    vf_py_cli_unlock();
    PyMem_Free(cp);
    Py_DECREF(path_obj);
    return res;
}

/* check(params_settings, call_settings, mask, friction) -> None: what a
 * command checks before it computes, for a call with scalar inputs: the
 * Params' own settings (the --params layer) and the call's (the flags),
 * the fields in mask and every one given, and (friction != 0) that the
 * platform has friction. Raises ValueError with the CLI's message. */
PyObject *vf_py_check(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *ps, *cs;
    unsigned mask;
    int friction;
    if (!PyArg_ParseTuple(args, "OOIi", &ps, &cs, &mask, &friction))
        return NULL;
    cli_params *cp = PyMem_Calloc(1, sizeof *cp);
    if (!cp)
        return PyErr_NoMemory();
    PyObject *res = NULL;
    vf_py_cli_lock();
    cli_params_init(cp);
    if (record(cp, CLI_LAYER_PARAMS, ps) == 0 && record(cp, CLI_LAYER_FLAGS, cs) == 0) {
        if (cli_params_load(cp) != 0 || cli_params_check(cp, mask) != 0 ||
            (friction && cli_require_friction(cp) != 0))
            vf_py_cli_raise("invalid input");
        else
            res = Py_NewRef(Py_None);
    }
    vf_py_cli_unlock();
    PyMem_Free(cp);
    return res;
}
