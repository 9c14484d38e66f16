"""The model's questions over numpy arrays: steady, kc, omega_for_force,
onset, flexure, design and simulate. Each broadcasts its array inputs like
a ufunc and calls the library once per element on worker threads with the
GIL released (the extension, _ext/compute.c); the physics is the
library's. Results are dicts of arrays under the keys of the CLI's JSON.

Bad input. With every input a scalar a call is one CLI command: what the
CLI refuses (a negative stiffness, NaN, a speed at or above lift-off, a
platform without friction) raises ValueError with the CLI's message. With
arrays, an element whose inputs are out of their domain (NaN, inf, k <= 0,
...) gets the status ``invalid_input`` (``liftoff`` at or above lift-off)
and NaN results, and the others are computed; what concerns the whole call
(the Params, threads, shapes, dtypes, keywords) raises.
"""
import numpy as np

from . import _vibroforce as _ext
from ._params import Params, _real
from ._result import broadcast, shape_result, threads_arg

# vf_param_field bits (params.h) of the masks the CLI checks
_BIT = {c: 1 << i for i, c in enumerate(_ext.fields[j][0] for j in range(len(_ext.fields)))}
_ALL = (1 << len(_ext.fields)) - 1
_PLATFORM = (_BIT["M_kg"] | _BIT["m_kg"] | _BIT["r_m"] | _BIT["g_m_s2"] | _BIT["mu_static_forward"]
             | _BIT["mu_kinetic_forward"] | _BIT["mu_static_backward"]
             | _BIT["mu_kinetic_backward"])
_OBJECT = _BIT["object_mass_kg"] | _BIT["object_mu_static"] | _BIT["object_mu_kinetic"]


def _params(func, params):
    if params is None:
        return Params()
    if not isinstance(params, Params):
        raise TypeError(f"{func}: params must be a vibroforce.Params, got {type(params).__name__}")
    return params


def _inputs(func, params, given, required):
    """The call's inputs: given values, else the Params' fields it sets.
    required: {keyword: (column, CLI flag)}."""
    out = {}
    for kw, (column, _flag) in required.items():
        v = given.get(kw)
        if isinstance(v, (bool, np.bool_)) or (
                isinstance(v, np.ndarray) and v.dtype.kind == "b"):
            raise TypeError(f"{func}: {kw} must be numbers, not booleans")
        if v is None:
            if column not in params.given:
                raise ValueError(f"{func}: missing {kw} (give {kw}= or {column} in the Params)")
            v = getattr(params, column)
        out[kw] = v
    return out


def _check_scalars(params, required, flat, mask, friction=True):
    """The CLI's checks of a command whose inputs are these scalars."""
    settings = [(flag, float(flat[kw][0]), kw) for kw, (_c, flag) in required.items()]
    _ext.check(params._settings(), settings, mask, 1 if friction else 0)


def steady(params=None, k=None, b=None, omega=None, *, threads=None):
    """The certified steady push against a wall (eqs 22-30), over arrays.

    ``k`` stiffness (N/m), ``b`` damping (N s/m), ``omega`` motor speed
    (rad/s): numbers or arrays that broadcast together; each defaults to
    the Params' field when the Params sets it. ``threads``: worker threads
    (default every core; results do not depend on it).

    Returns a dict of arrays of the broadcast shape with the keys of
    ``vibroforce steady --json``: ``status`` (str), ``x1_m x2_m x3_m``
    (m), ``theta1_rad theta2_rad theta3_rad`` (rad), ``force_mean_n``
    ``force_mean_eq30_n`` ``force_min_n`` ``force_max_n`` (N), ``ripple``
    (dimensionless), ``residual_norm``, ``iterations``, ``period_cycles``
    (1, or n for status ``subharmonic``: a push that repeats every n
    cycles, whose forces are ``subharmonic_force_mean_n``,
    ``subharmonic_force_min_n``, ``subharmonic_force_max_n`` and
    ``subharmonic_ripple``, NaN elsewhere; the CLI's JSON nests them under
    ``subharmonic``), ``k_n_per_m``
    ``b_n_s_per_m`` ``omega_rad_s`` (the inputs), ``damping``,
    ``omega_onset_rad_s``, ``cycle_shape``, ``stability``,
    ``return_map_slope``, ``x1_rel_error_est``, ``force_static_limit_n``
    (a static push only), and the cycle's phases as ``nphases`` and
    ``phases_mode``/``phases_theta_rad``/``phases_x_m`` with a last axis of
    12 (NaN past nphases). Wherever the status is not ``ok`` the results
    are NaN (strings "").

    NaN or inf inputs: in arrays the element's status is ``invalid_input``;
    with scalar inputs ValueError (the CLI's message).

    Example::

        >>> import numpy as np, vibroforce as vf
        >>> r = vf.steady(vf.Params(), k=150, b=0.01, omega=[1000, 1050])
        >>> r["status"].tolist()
        ['ok', 'ok']
        >>> float(r["force_mean_n"][1])  # doctest: +ELLIPSIS
        0.0202131698...
    """
    params = _params("steady", params)
    req = {"k": ("k_n_per_m", "k"), "b": ("b_n_s_per_m", "b"), "omega": ("omega_rad_s", "omega")}
    vals = _inputs("steady", params, {"k": k, "b": b, "omega": omega}, req)
    shape, flat, scalar = broadcast("steady", vals)
    threads = threads_arg(threads)
    if scalar:
        _check_scalars(params, req, flat, _ALL)
    else:
        _ext.check(params._settings(), [], 0, 1)
    raw = _ext.steady(params.values, flat["k"], flat["b"], flat["omega"], threads)
    return shape_result(raw, shape, {"k_n_per_m": flat["k"], "b_n_s_per_m": flat["b"],
                                     "omega_rad_s": flat["omega"]})


def kc(params=None, omega=None, b=None, *, threads=None):
    """The critical stiffness k_c (Fig. 11): the permissible range is
    0 < k < k_c, over arrays of ``omega`` (rad/s) and ``b`` (N s/m).

    Keys of ``vibroforce kc --json``: ``status``, ``k_c_n_per_m`` (N/m;
    inf where the push stays attached up to 1e9 N/m, ``k_c_unbounded`` 1
    then), ``beyond_k_c`` (the check that fails just above k_c), ``omega_rad_s``,
    ``b_n_s_per_m``, ``omega_onset_rad_s``, ``x1_at_k_c_m`` (m),
    ``force_mean_at_k_c_n``, ``force_min_at_k_c_n``,
    ``force_max_at_k_c_n`` (N), ``cycle_shape_at_k_c``; NaN where not ok.
    NaN/inf inputs as for ``steady``.

    Example::

        >>> float(vf.kc(vf.Params(), omega=1050, b=0.01)["k_c_n_per_m"])  # doctest: +SKIP
        11662.68387...
    """
    params = _params("kc", params)
    req = {"omega": ("omega_rad_s", "omega"), "b": ("b_n_s_per_m", "b")}
    vals = _inputs("kc", params, {"omega": omega, "b": b}, req)
    shape, flat, scalar = broadcast("kc", vals)
    threads = threads_arg(threads)
    if scalar:
        _check_scalars(params, req, flat, _ALL & ~_BIT["k_n_per_m"])
    else:
        _ext.check(params._settings(), [], 0, 1)
    raw = _ext.kc(params.values, flat["omega"], flat["b"], threads)
    return shape_result(raw, shape, {"omega_rad_s": flat["omega"], "b_n_s_per_m": flat["b"]})


def omega_for_force(params=None, force=None, k=None, b=None, *, threads=None):
    """The lowest motor speed whose certified steady push has mean force
    ``force`` (N), eq 31, at stiffness ``k`` (N/m) and damping ``b``
    (N s/m), over arrays.

    Keys of ``vibroforce omega --json``: ``status``, ``omega_rad_s``
    (rad/s), ``force_target_n``, ``k_n_per_m``, ``b_n_s_per_m``,
    ``force_max_certified_n`` (the largest certified mean force below
    lift-off), ``steady_status``, the steady state at that speed as
    ``steady`` gives it (``x1_m`` ... ``force_mean_n``, ``force_min_n``,
    ``force_max_n``, ``ripple``, ``residual_norm``, ``iterations`` of the
    steady solve), ``omega_solve_iterations`` and the cycle
    (``cycle_shape``, ``stability``, ``return_map_slope``,
    ``x1_rel_error_est``, phases); ``omega_static_push_rad_s`` where the
    push ends static; NaN where not ok. Elements with the same
    (k, b) next to each other share one speed scan. NaN/inf as ``steady``.

    Example::

        >>> float(vf.omega_for_force(vf.Params(), force=0.03, k=150, b=0.01)["omega_rad_s"])  # doctest: +SKIP
        1071.8501949...
    """
    params = _params("omega_for_force", params)
    if force is None:
        raise ValueError("omega_for_force: missing force (N)")
    req = {"k": ("k_n_per_m", "k"), "b": ("b_n_s_per_m", "b")}
    vals = _inputs("omega_for_force", params, {"k": k, "b": b}, req)
    shape, flat, scalar = broadcast("omega_for_force", {"force": force, **vals})
    threads = threads_arg(threads)
    if scalar:
        f = float(flat["force"][0])
        if not f > 0 or not np.isfinite(f):
            raise ValueError(f"--force: must be > 0 N, got {f!r}".replace("--force", "force", 1))
        _check_scalars(params, req, flat, _ALL & ~_BIT["omega_rad_s"])
    else:
        _ext.check(params._settings(), [], 0, 1)
    raw = _ext.omega_for_force(params.values, flat["force"], flat["k"], flat["b"], threads)
    return shape_result(raw, shape, {"force_target_n": flat["force"], "k_n_per_m": flat["k"],
                                     "b_n_s_per_m": flat["b"]})


def onset(params=None, object_mass=None, *, threads=None):
    """The speeds at which things start (eqs 6-7): omega_c_min, the onset
    of net locomotion and of forward locomotion, lift-off, over an array of
    object masses ``object_mass`` (kg, carried along as in eq 5; default
    the Params' object_mass_kg if it sets it, else 0).

    Keys of ``vibroforce onset --json``: ``status``, ``object_mass_kg``,
    ``omega_c_min_rad_s``, ``theta_c_min_rad``, ``omega_onset_rad_s``,
    ``omega_liftoff_rad_s``, ``drive_ratio_onset``,
    ``theta_slip_start_rad``, ``theta_slip_end_rad``,
    ``omega_c_min_forward_rad_s``, ``omega_c_min_backward_rad_s``,
    ``theta_c_min_backward_rad``, ``omega_locomotion_rad_s``,
    ``locomotion_direction``, ``onset_method`` (rad/s, rad). With status
    ``no_locomotion`` the speeds that exist (omega_c_min, lift-off) are
    given, as the CLI gives them, and the onset is NaN; with any other
    status that is not ok, all are NaN.

    Example::

        >>> float(vf.onset(vf.Params())["omega_onset_rad_s"])  # doctest: +ELLIPSIS
        973.905690...
    """
    params = _params("onset", params)
    if object_mass is None:
        object_mass = params.object_mass_kg if "object_mass_kg" in params.given else 0.0
    shape, flat, scalar = broadcast("onset", {"object_mass": object_mass})
    threads = threads_arg(threads)
    if scalar:
        _ext.check(params._settings(), [("object-mass", float(flat["object_mass"][0]),
                                         "object_mass")], _PLATFORM | _OBJECT, 1)
    else:
        _ext.check(params._settings(), [], 0, 1)
    raw = _ext.onset(params.values, flat["object_mass"], threads)
    return shape_result(raw, shape, {"object_mass_kg": flat["object_mass"]})


_FLEX = ("E", "length", "thickness", "width")


def flexure(*, E=None, length=None, thickness=None, width=None, k=None, force_max=None,
            yield_=None):
    """The aluminium base (eqs 32-35): k = E B t^3 / (4 l^3), over arrays.

    ``E`` Young's modulus (Pa), ``length`` l (m), ``thickness`` t (m),
    ``width`` B (m), ``k`` stiffness (N/m): give all four of E, length,
    thickness, width (solves for k) or k and three of them (solves for the
    fourth). ``force_max`` (N) adds the tip deflection and stress
    6 P l / (B t^2) (Pa), ``yield_`` (Pa, needs force_max) the safety
    factor.

    Keys of ``vibroforce flexure --json``: ``status``, ``solved_for``,
    ``k_n_per_m``, ``E_pa``, ``length_m``, ``thickness_m``, ``width_m``,
    ``force_max_n``, ``deflection_m``, ``stress_pa``, ``safety_factor``.
    A value that is not finite and > 0: status ``invalid_input`` per
    element, ValueError for scalars.

    Example::

        >>> float(vf.flexure(E=70e9, length=0.015, thickness=100e-6, width=8e-3)["k_n_per_m"])
        41.48148148148148
    """
    given = {"E": E, "length": length, "thickness": thickness, "width": width}
    missing = [n for n in _FLEX if given[n] is None]
    if k is not None:
        if not missing:
            raise ValueError("k: with all four of E, length, thickness, width given there is "
                             "nothing to solve for; leave one out or drop k")
        if len(missing) > 1:
            raise ValueError("flexure: with k leave out exactly one of E, length, thickness, "
                             f"width (missing: {', '.join(missing)})")
        unknown = 1 + _FLEX.index(missing[0])
    elif missing:
        raise ValueError(f"flexure: missing {', '.join(missing)} (or give k and leave out "
                         "exactly one)")
    else:
        unknown = 0
    if yield_ is not None and force_max is None:
        raise ValueError("yield_: needs force_max to compute a stress")
    names = _FLEX + ("k", "force_max", "yield_")
    vals = dict(zip(names, (E, length, thickness, width, k, force_max, yield_)))
    present = {n: v for n, v in vals.items() if v is not None}
    shape, flat, scalar = broadcast("flexure", present)
    if scalar:
        for n, a in flat.items():
            v = float(a[0])
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"{n}: must be > 0, got {v!r}")
    raw = _ext.flexure(unknown, tuple(flat.get(n) for n in names))
    res = shape_result(raw, shape)
    if scalar and res["status"] != "ok":
        raise ValueError("flexure: the result is beyond the range of doubles (not a finite "
                         "number above 2.2e-308) with " +
                         " ".join(f"{n}={float(a[0])!r}" for n, a in flat.items()))
    solved = ("k", "E", "length", "thickness", "width")[unknown]
    res["solved_for"] = np.full(shape, solved)[()] if shape else solved
    return res


def _design_settings(settings):
    """Keywords -> the CLI's design settings [(name, text)] (cli_design_set)."""
    out = []
    for key, value in settings.items():
        name = {"global_": "global", "yield_": "yield"}.get(key, key).replace("_", "-")
        if name in ("minimize",):
            text = str(value)
        elif name == "global":
            if not isinstance(value, bool):
                raise TypeError(f"design: global_ must be True or False, got {value!r}")
            if not value:
                continue
            text = "1"
        elif isinstance(value, (tuple, list)):
            if len(value) != 2:
                raise ValueError(f"design: {key} must be (LO, HI) or one value, got {value!r}")
            text = f"{_real(key, value[0], 'design')!r}:{_real(key, value[1], 'design')!r}"
        elif name == "starts":
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise TypeError(f"design: starts must be an int, got {value!r}")
            text = str(int(value))
        else:
            text = repr(_real(key, value, "design"))
        out.append((name, text))
    return out


_DESIGN_KEYS = ("force_tol", "max_ripple", "omega_range", "b_range", "thickness_range",
                "length_range", "width_range", "E", "yield_", "safety", "max_deflection",
                "minimize", "starts", "global_")


def design(params=None, force=None, margin=0.2, *, threads=None, **settings):
    """Inverse design (NLopt): the manipulator (damping b and an aluminium
    flexure t, l, B) and the motor speed whose certified steady push gives
    the mean force ``force`` (N) within the constraints, over arrays of
    ``force`` and ``margin`` (k <= (1 - margin) k_c, dimensionless).

    Settings, the CLI's design flags with ``_`` for ``-``: ``force_tol``
    (N, default 1 % of force), ``max_ripple``, ``omega_range`` (rad/s),
    ``b_range`` (N s/m), ``thickness_range``, ``length_range``,
    ``width_range`` (m) as (LO, HI) or one value, ``E`` and ``yield_`` (Pa),
    ``safety``, ``max_deflection`` (of l), ``minimize`` ('ripple', 'omega'
    or 'stress'), ``starts``, ``global_``. An unknown keyword raises
    TypeError, a bad value ValueError with the CLI's message.

    Keys of ``vibroforce design --json``: ``status`` (``infeasible`` when
    nothing meets every constraint; its closest design is not a result, so
    NaN), ``objective``, ``k_n_per_m``, ``b_n_s_per_m``, ``omega_rad_s``,
    ``thickness_m``, ``length_m``, ``width_m``, ``steady_status`` and the
    steady state's keys, ``k_c_n_per_m``, ``stress_pa``, ``safety_factor``,
    ``deflection_m``, ``active_constraints``, ``violated_constraint``,
    ``nlopt_result``, ``evaluations``, ``cycle_shape``; plus
    ``force_target_n``, ``margin`` and ``message`` (why an element is
    ``invalid_input``). One design uses ``threads`` threads; several run
    side by side, one thread each (the result does not depend on it).

    Example::

        >>> r = vf.design(vf.Params(), force=0.03)  # doctest: +SKIP
        >>> float(r["k_n_per_m"])  # doctest: +SKIP
        9.90854...
    """
    params = _params("design", params)
    unknown = [k for k in settings if k not in _DESIGN_KEYS]
    if unknown:
        raise TypeError(f"design: unknown setting {unknown[0]!r} (settings: "
                        f"{', '.join(_DESIGN_KEYS)})")
    if force is None:
        raise ValueError("design: missing force (N)")
    shape, flat, scalar = broadcast("design", {"force": force, "margin": margin})
    threads = threads_arg(threads)
    _ext.check(params._settings(), [], _PLATFORM, 1)
    raw = _ext.design(params.values, flat["force"], flat["margin"], threads,
                      _design_settings(settings))
    res = shape_result(raw, shape, {"force_target_n": flat["force"], "margin": flat["margin"]})
    if scalar and res["status"] == "invalid_input":
        raise ValueError(str(res["message"]))
    return res


_TARGETS = {"wall": 0, "object": 1, "none": 2}


def _int(name, value, lo, hi):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"simulate: {name} must be an int, got {value!r}")
    if not lo <= value <= hi:
        raise ValueError(f"{name}: '{value}' is outside [{lo}, {hi}]")
    return int(value)


def simulate(params=None, k=None, b=None, omega=None, *, target="wall", gap=0.0,
             cycles=2000, tail_cycles=10, samples_per_cycle=64, trace=True):
    """The hybrid model, event by event (eqs 8-14), as
    ``vibroforce simulate``: one run of ``cycles`` actuation cycles from
    rest against ``target`` ('wall', 'object': a free object of the
    Params' object_mass_kg, or 'none': the free platform), ``gap`` m
    behind it; ``k`` (N/m), ``b`` (N s/m), ``omega`` (rad/s) scalars,
    defaulting to the Params' fields.

    Returns the summary under the keys of its JSON (``status``,
    ``force_mean_n``, ``force_min_n``, ``force_max_n`` over the last
    ``tail_cycles`` (N), ``contact_losses``, ``cycles``, ``events``,
    ``tail_cycles``, ``contacts_made``, ``impacts_per_s``,
    ``drift_per_cycle_m``, ``speed_m_s``, ``separations``,
    ``tail_separations``, ``tail_attached`` (1 if the force stayed above 0
    over the tail), ``force_peak_n`` and ``t_peak_s`` (the largest
    force of the whole run and when), ``t_end_s``; NaN and None where not
    ok; and the run's ``target``, ``gap_m``, ``samples_per_cycle``) and, with ``trace``, ``trace``: a dict of arrays,
    one row per mode switch and ``samples_per_cycle`` uniform samples per
    cycle, with the columns of ``--out`` (``t_s``, ``theta_rad``,
    ``x_platform_m``, ``v_platform_m_s``, ``x_object_m``,
    ``v_object_m_s``, ``deformation_m``, ``force_n``, ``platform_mode``,
    ``object_mode``, ``contact``) and ``event``, ``cycle``. Bad input
    (including NaN) raises ValueError with the CLI's message.

    Example::

        >>> r = vf.simulate(vf.Params(), k=150, b=0.01, omega=1050)  # doctest: +SKIP
        >>> r["force_mean_n"]  # doctest: +SKIP
        0.02021316946...
    """
    params = _params("simulate", params)
    if target not in _TARGETS:
        raise ValueError(f"target: '{target}' is not wall, object or none")
    req = {"k": ("k_n_per_m", "k"), "b": ("b_n_s_per_m", "b"), "omega": ("omega_rad_s", "omega")}
    given = {"k": k, "b": b, "omega": omega}
    vals = {}
    for kw, (column, _f) in req.items():
        v = given[kw]
        vals[kw] = getattr(params, column) if v is None else _real(kw, v, "simulate")
    settings = [(flag, vals[kw], kw) for kw, (_c, flag) in req.items() if given[kw] is not None]
    _ext.check(params._settings(), settings, _ALL, 0)
    gap = _real("gap", gap, "simulate")
    if not (np.isfinite(gap) and gap >= 0):
        raise ValueError(f"gap: must be >= 0 m, got {gap!r}")
    cycles = _int("cycles", cycles, 1, 100000000)
    tail_cycles = _int("tail_cycles", tail_cycles, 1, 100000000)
    samples_per_cycle = _int("samples_per_cycle", samples_per_cycle, 0, 1000000)
    if target == "object" and not params.object_mass_kg > 0:
        raise ValueError("object_mass_kg: must be > 0 kg for target='object'")
    if tail_cycles > cycles:
        raise ValueError(f"tail_cycles: {tail_cycles} is more than cycles {cycles}")
    p = params.replace(k_n_per_m=vals["k"], b_n_s_per_m=vals["b"], omega_rad_s=vals["omega"])
    summary, tr = _ext.simulate(p.values, _TARGETS[target], gap, cycles, tail_cycles,
                                samples_per_cycle, bool(trace))
    if tr is not None:
        names = np.array(_ext.sim_events)
        tr["event"] = names[tr.pop("event_code")]
        summary["trace"] = tr
    return summary
