"""fit(runs, fit=...): calibration of the model from measured forces (the
library's vf_fit_solve: one sparse Ceres problem with the standard errors
from its covariance), on runs given as columns named as in
``vibroforce fit --data``."""
import math

import numpy as np

from . import _vibroforce as _ext
from ._params import COLUMNS, Params

RUN_COLUMNS = ("omega_rad_s", "k_n_per_m", "b_n_s_per_m", "object_mass_kg", "force_mean_n",
               "force_min_n", "force_max_n", "k_c_n_per_m", "force_mean_sd_n",
               "force_min_sd_n", "force_max_sd_n", "k_c_sd_n_per_m")
_SOLVERS = {"sparse_schur": 0, "sparse_normal_cholesky": 1, "dense_qr": 2}


def _parse_fit(spec):
    """'mu-forward,r:0.001:0.003' or [name | (name, lo, hi), ...]."""
    items = spec.split(",") if isinstance(spec, str) else list(spec)
    out = []
    for item in items:
        if isinstance(item, str):
            parts = item.strip().split(":")
            if len(parts) == 1:
                out.append((parts[0], -math.inf, math.inf))
            elif len(parts) == 3:
                try:
                    out.append((parts[0], float(parts[1]), float(parts[2])))
                except ValueError:
                    raise ValueError(f"fit: '{item}' is not NAME or NAME:LO:HI") from None
            else:
                raise ValueError(f"fit: '{item}' is not NAME or NAME:LO:HI")
        else:
            name, lo, hi = item
            out.append((str(name), float(lo), float(hi)))
    return out


def fit(runs, fit, params=None, *, max_iterations=None, linear_solver="sparse_schur",
        threads=1, max_condition=None, covariance=True):
    """Fits model parameters to measured runs, as ``vibroforce fit``.

    ``runs``: a mapping of columns or a pandas DataFrame (e.g.
    ``pandas.read_csv("studies/fit_example_runs.csv", comment="#")``) with
    the columns of ``vibroforce fit --data``: ``omega_rad_s`` (required),
    ``k_n_per_m``, ``b_n_s_per_m``, ``object_mass_kg``, ``force_mean_n``,
    ``force_min_n``, ``force_max_n``, ``k_c_n_per_m`` and their
    ``*_sd_*`` columns (N, N/m); NaN means not measured. ``fit``: the
    parameters, "mu-forward,mu-backward,r" or a list of names or (name,
    lo, hi). ``params``: the start and every parameter not fitted.

    Returns the keys of ``vibroforce fit --json``: ``status`` (ok,
    unidentifiable, not_converged, not_certified, start_not_certified ...),
    ``message``, ``parameter_order``, ``parameters``, ``start``,
    ``standard_errors`` (dicts by name), ``correlation``, ``covariance``
    (arrays), ``unidentifiable``, ``chi2``, ``dof``, ``measurements``,
    ``reduced_chi2``, ``sd_given``, ``condition_index``, ``iterations``,
    ..., ``runs`` (a dict of arrays per run) and ``fitted`` (the Params at
    the fitted values). Bad runs or names raise ValueError.

    Example::

        >>> import pandas as pd  # doctest: +SKIP
        >>> runs = pd.read_csv("studies/fit_example_runs.csv", comment="#")  # doctest: +SKIP
        >>> r = vf.fit(runs, "mu-forward,mu-backward,r")  # doctest: +SKIP
        >>> r["parameters"]["r"]  # doctest: +SKIP
        0.0019041...
    """
    if params is None:
        params = Params()
    if not isinstance(params, Params):
        raise TypeError("fit: params must be a vibroforce.Params")
    if not hasattr(runs, "keys"):
        raise TypeError("fit: runs must be a mapping of columns or a pandas DataFrame (read a "
                        "CSV with pandas.read_csv(path, comment='#'))")
    keys = list(runs.keys())
    unknown = [k for k in keys if k not in RUN_COLUMNS]
    if unknown:
        raise ValueError(f"fit: unknown column '{unknown[0]}' (known: "
                         f"{', '.join(RUN_COLUMNS)}; SI units)")
    if "omega_rad_s" not in keys:
        raise ValueError("fit: the runs need the column omega_rad_s")
    n = len(np.asarray(runs["omega_rad_s"]))
    cols = []
    for c in RUN_COLUMNS:
        if c in keys:
            a = np.asarray(runs[c])
            if a.dtype.kind not in "biuf":
                raise TypeError(f"fit: column {c} must be numbers, got {a.dtype}")
            a = np.ascontiguousarray(a, dtype=np.float64).ravel()
            if a.size != n:
                raise ValueError(f"fit: column {c} has {a.size} values, omega_rad_s {n}")
            if c == "omega_rad_s" and not np.all(np.isfinite(a) & (a > 0)):
                raise ValueError("fit: omega_rad_s must be > 0 in every run")
        else:
            a = np.full(n, np.nan)
        cols.append(a)
    if linear_solver not in _SOLVERS:
        raise ValueError(f"linear_solver: '{linear_solver}' is not sparse_schur, "
                         "sparse_normal_cholesky or dense_qr")
    opts = (int(max_iterations or 0), _SOLVERS[linear_solver], int(threads),
            float(max_condition or 0.0), bool(covariance))
    res = _ext.fit(params.values, tuple(cols), _parse_fit(fit), opts)
    names = res["parameter_order"]
    for key in ("parameters", "start", "standard_errors"):
        res[key] = {nm: float(v) for nm, v in zip(names, res[key])}
    fitted = res.pop("fitted")
    res["fitted"] = Params(**dict(zip(COLUMNS, fitted)))
    return res
