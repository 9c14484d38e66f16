"""Inputs and results of the array calls: ufunc-like broadcasting of the
inputs, and the results as a dict of arrays keyed by the CLI's JSON names,
shaped like the broadcast inputs (0-d inputs give numpy scalars)."""
import os

import numpy as np

from . import _vibroforce as _ext


def threads_arg(threads):
    """None (every core) or an int >= 1."""
    if threads is None:
        return None
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)):
        raise TypeError(f"threads must be an int >= 1 or None, got {threads!r}")
    return int(threads)


def broadcast(func, inputs):
    """{name: value} -> (shape, {name: flat contiguous float64 array}, scalar).

    Accepts Python and numpy numbers and arrays of bools, integers and
    floats; strings, complex numbers and objects raise TypeError, shapes
    that cannot broadcast ValueError."""
    arrays = {}
    for name, value in inputs.items():
        a = np.asarray(value)
        if a.dtype.kind not in "biuf":
            raise TypeError(f"{func}: {name} must be real numbers (a number or an array of "
                            f"them), got {a.dtype} ({value!r:.60})")
        arrays[name] = a
    try:
        b = np.broadcast(*arrays.values())
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in arrays.items())
        raise ValueError(f"{func}: the shapes of {shapes} cannot be broadcast together") \
            from None
    shape = b.shape
    flat = {n: np.ascontiguousarray(np.broadcast_to(a, shape), dtype=np.float64).ravel()
            for n, a in arrays.items()}
    return shape, flat, all(a.ndim == 0 for a in arrays.values())


def shape_result(raw, shape, inputs=None):
    """The C side's flat columns -> arrays of `shape` (strings as str
    arrays; the phases get a last axis of cycle_max_phases)."""
    out = {}
    if inputs:
        for key, flat in inputs.items():
            out[key] = flat
    out.update(raw)
    res = {}
    for key, a in out.items():
        if a.dtype.kind == "S":
            a = np.char.decode(a, "ascii")
        if a.size == int(np.prod(shape)):
            a = a.reshape(shape)
        else:
            a = a.reshape(shape + (a.size // max(int(np.prod(shape)), 1),))
        res[key] = a[()] if a.ndim == 0 else a
    return res


def cli_path():
    """The vibroforce command next to this package's build, for tests."""
    return os.environ.get("VIBROFORCE_CLI", "vibroforce")
