"""vibroforce: the manipulator of a vibration-driven microrobot
(Vartholomeos and Papadopoulos, IEEE T-RO 24(3), 2008), from Python.

numpy in, numpy out, over the same C library as the ``vibroforce`` command:
``Params`` (the model, SI units, INI files), ``steady``, ``kc``,
``omega_for_force``, ``onset``, ``flexure``, ``design`` (broadcast like
ufuncs; results are dicts of arrays under the CLI's JSON keys, the status
as strings, NaN where it is not ok), ``simulate`` (the trace as arrays),
``sweep`` (a study as a DataFrame) and ``fit``. Calls release the GIL and
take ``threads=``.

Example::

    >>> import vibroforce as vf
    >>> p = vf.Params(b_n_s_per_m=0.01)
    >>> r = vf.steady(p, k=[10, 150, 1e5], omega=1050)
    >>> r["status"].tolist()
    ['ok', 'ok', 'detaches']
"""
from . import _vibroforce
from ._compute import design, flexure, kc, omega_for_force, onset, simulate, steady
from ._fit import fit
from ._params import COLUMNS, Params, liftoff_rad_s
from ._sweep import sweep

__version__ = _vibroforce.version
STATUSES = tuple(sorted(_vibroforce.status_names.values()))

__all__ = ["Params", "steady", "kc", "omega_for_force", "onset", "flexure", "design",
           "simulate", "sweep", "fit", "liftoff_rad_s", "COLUMNS", "STATUSES", "__version__"]
