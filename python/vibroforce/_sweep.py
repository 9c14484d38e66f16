"""sweep(study): a parameter study as ``vibroforce sweep`` reads it (the
CLI's own reader and checks, through the extension), computed in-process on
worker threads, as a table whose values are those of the CLI's CSV."""
import os
import tempfile

import numpy as np

from . import _vibroforce as _ext
from ._params import Params
from ._result import threads_arg

try:  # pandas is optional
    import pandas as _pd
except ImportError:  # pragma: no cover - depends on the machine
    _pd = None

# the axes: the study's own and every model parameter (the CLI's flags)
AXES = ("k", "omega", "b", "object_mass", "force", "margin", "M", "m", "r", "g", "mu",
        "mu_forward", "mu_backward", "mu_static", "mu_kinetic", "mu_static_forward",
        "mu_kinetic_forward", "mu_static_backward", "mu_kinetic_backward", "object_mu",
        "object_mu_static", "object_mu_kinetic")


def _axis_text(name, value):
    """A grid: its text ("log:10:5000:100"), one number, or a list of numbers."""
    if isinstance(value, str):
        return value
    a = np.asarray(value)
    if a.dtype.kind not in "biuf":
        raise TypeError(f"sweep: {name} must be a grid text, a number or numbers, got "
                        f"{a.dtype}")
    return ",".join(repr(float(v)) for v in a.ravel())


def sweep(study=None, *, params=None, quantity=None, name=None, threads=None, table=None,
          **axes):
    """Runs a study: a quantity over a grid, one row per point, as
    ``vibroforce sweep --study STUDY`` with the axes as flags.

    ``study``: a study INI file (``[study]`` name quantity, ``[grid]`` the
    axes, ``[solver]``, ``[design]`` and the model sections), or None.
    ``params``: a Params, the model beneath the study file (as
    ``--params``). ``quantity``: steady, kc, omega, onset, design or
    locomotion. Axes as keywords, the CLI's flags with ``_`` for ``-``
    (``k``, ``omega``, ``b``, ``object_mass``, ``force``, ``margin``,
    ``M``, ``mu_forward``, ...): a grid text (``"log:10:5000:100"``,
    ``"lin:1000:1250:100"``, ``"a,b,c"``), a number or a sequence of
    numbers; they override the file. ``threads``: default every core (the
    rows do not depend on it). ``table``: "pandas", "dict" or None (pandas
    if it is installed).

    Returns a pandas DataFrame (the CSV's header in ``.attrs["header"]``)
    or a dict of arrays, with the CSV's columns (``index``, the inputs with
    their units, ``status``, the results...) and values identical to the
    CSV's (parsed from the same text). Bad input (an unknown axis, a value
    outside its domain at a corner of the grid, a bad file) raises
    ValueError with the CLI's message, an unknown keyword TypeError.

    Example::

        >>> df = vf.sweep(quantity="steady", k="log:10:5000:20", omega=1050, b=0.01)  # doctest: +SKIP
        >>> df[df.status == "ok"].force_mean_n.max()  # doctest: +SKIP
    """
    bad = [k for k in axes if k not in AXES]
    if bad:
        raise TypeError(f"sweep: unknown axis {bad[0]!r} (axes: {', '.join(AXES)})")
    threads = threads_arg(threads)
    if threads is None:
        threads = os.cpu_count() or 1
    argv = ["sweep", "--out", "-", "--quiet", "--threads", str(threads)]
    if study is not None:
        argv += ["--study", os.fspath(study)]
    if quantity is not None:
        argv += ["--quantity", str(quantity)]
    if name is not None:
        argv += ["--name", str(name)]
    for key, value in axes.items():
        argv += ["--" + key.replace("_", "-"), _axis_text(key, value)]
    tmp = None
    try:
        if params is not None:
            if not isinstance(params, Params):
                raise TypeError("sweep: params must be a vibroforce.Params")
            fd, tmp = tempfile.mkstemp(prefix="vibroforce-params-", suffix=".ini")
            with os.fdopen(fd, "w") as fh:
                fh.write(params.to_ini())
            argv += ["--params", tmp]
        header, columns = _ext.sweep(argv)
    finally:
        if tmp:
            os.unlink(tmp)
    cols = {}
    for key, col in columns:
        cols[key] = col if isinstance(col, np.ndarray) else np.array(col, dtype=str)
    if table is None:
        table = "pandas" if _pd is not None else "dict"
    if table == "dict":
        return cols
    if table != "pandas":
        raise ValueError(f"sweep: table must be 'pandas', 'dict' or None, got {table!r}")
    if _pd is None:
        raise ImportError("sweep: table='pandas' needs pandas (python3-pandas)")
    df = _pd.DataFrame(cols)
    df.attrs["header"] = header
    return df
