"""The Python API gives the CLI's numbers: at 20 steady points (ok and
every kind of not ok, several friction laws), and at points of kc, omega,
onset and flexure, every key of the CLI's JSON agrees to the last printed
digit (17 significant digits: the same double)."""
import numpy as np
import pytest

import vibroforce as vf
from conftest import run_cli, same

# (k, b, omega, friction settings): certified pushes of several shapes,
# below the onset, detaching, static push, overdamped
POINTS = [
    (150, 0.01, 1050, {}), (10, 0.01, 1050, {}), (1000, 0.01, 1100, {}),
    (5000, 0.1, 1200, {}), (30000, 0.01, 1100, {}), (150, 0.01, 947, {}),
    (1e5, 0.01, 1050, {}), (150, 2.0, 1150, {}), (7934.14, 0.0213199, 1236.61, {"mu": 0.3}),
    (150, 0.01, 900, {"mu_forward": 0.4, "mu_backward": 0.6}),
    (150, 0.01, 1000, {"mu_forward": 0.4, "mu_backward": 0.6}),
    (500, 0.05, 1100, {"mu_static": 0.5, "mu_kinetic": 0.4}),
    (14.5915, 0.00423161, 1094.33, {"mu": 0.8}), (2000, 0.001, 1180, {}),
    (150, 0.01, 800, {"mu_forward": 0.4, "mu_backward": 0.6}),
    (80, 0.3, 1010, {}), (2500, 1.0, 1250, {}), (20, 0.0001, 990, {}),
    (150, 0.01, 1071.85, {"mu_forward": 0.5, "mu_backward": 0.505}),
    (800, 0.02, 1130, {"mu_static_forward": 0.45, "mu_kinetic_forward": 0.4}),
]


def flags(settings):
    out = []
    for key, value in settings.items():
        out += ["--" + key.replace("_", "-"), value]
    return out


def compare(cli_obj, py, skip=()):
    bad = []
    for key, value in cli_obj.items():
        if key in ("model", "rejected") or key in skip:
            continue
        if key == "phases":
            n = int(py["nphases"]) if len(value) else 0
            assert n == len(value), (key, value, py["nphases"])
            for i, ph in enumerate(value):
                assert {"fwd": 1, "rev": -1, "stick": 0}[ph["mode"]] == py["phases_mode"][i]
                assert same(ph["theta_rad"], py["phases_theta_rad"][i])
                assert same(ph["x_m"], py["phases_x_m"][i])
            continue
        assert key in py, f"key {key} missing from the Python result"
        if not same(value, py[key]):
            bad.append((key, value, py[key]))
    assert not bad, bad


def test_steady_20_points():
    statuses = set()
    for k, b, omega, fr in POINTS:
        obj, _, _ = run_cli("steady", "--k", k, "--b", b, "--omega", omega, *flags(fr))
        r = vf.steady(vf.Params(**fr), k=k, b=b, omega=omega)
        compare(obj, r)
        statuses.add(obj["status"])
    # the points cover certified pushes and failed checks
    assert "ok" in statuses and len(statuses) >= 3, statuses


def test_steady_as_an_array_equals_each_point():
    """The same 20 points in one array call (one Params per law): each
    element equals its own CLI call."""
    by_law = {}
    for k, b, omega, fr in POINTS:
        by_law.setdefault(tuple(sorted(fr.items())), []).append((k, b, omega))
    for law, pts in by_law.items():
        k, b, omega = (np.array(c, dtype=float) for c in zip(*pts))
        r = vf.steady(vf.Params(**dict(law)), k=k, b=b, omega=omega)
        for i, (ki, bi, wi) in enumerate(pts):
            obj, _, _ = run_cli("steady", "--k", ki, "--b", bi, "--omega", wi,
                                *flags(dict(law)))
            compare(obj, {key: v[i] for key, v in r.items()})


@pytest.mark.parametrize("omega,b,fr", [(1050, 0.01, {}), (900, 0.01, {}),
                                        (900, 0.01, {"mu": 0.3617})])
def test_kc(omega, b, fr):
    obj, _, _ = run_cli("kc", "--omega", omega, "--b", b, *flags(fr))
    compare(obj, vf.kc(vf.Params(**fr), omega=omega, b=b), skip=("k_c_n_per_m",)
            if obj["status"] != "ok" else ())


@pytest.mark.parametrize("force,k,b", [(0.03, 150, 0.01), (0.5, 150, 0.01)])
def test_omega_for_force(force, k, b):
    obj, _, _ = run_cli("omega", "--force", force, "--k", k, "--b", b)
    compare(obj, vf.omega_for_force(vf.Params(), force=force, k=k, b=b))


@pytest.mark.parametrize("fr,mass", [({}, 0.0), ({"mu_forward": 0.4, "mu_backward": 0.6}, 0.0),
                                     ({"mu_static": 0.5, "mu_kinetic": 0.4}, 0.0),
                                     ({}, 0.001)])
def test_onset(fr, mass):
    obj, _, _ = run_cli("onset", "--object-mass", mass, *flags(fr))
    compare(obj, vf.onset(vf.Params(**fr), object_mass=mass))


def test_flexure():
    obj, _, _ = run_cli("flexure", "--E", 70e9, "--length", 0.015, "--thickness", 100e-6,
                        "--width", 8e-3, "--force-max", 0.3, "--yield", 2.4e8)
    compare(obj, vf.flexure(E=70e9, length=0.015, thickness=100e-6, width=8e-3,
                            force_max=0.3, yield_=2.4e8))
    obj, _, _ = run_cli("flexure", "--E", 70e9, "--length", 0.015, "--width", 8e-3, "--k", 130)
    compare(obj, vf.flexure(E=70e9, length=0.015, width=8e-3, k=130))


def test_simulate_summary():
    obj, _, _ = run_cli("simulate", "--k", 150, "--b", 0.01, "--omega", 1050, "--cycles", 300)
    r = vf.simulate(vf.Params(), k=150, b=0.01, omega=1050, cycles=300)
    compare(obj, r)
    t = r["trace"]
    # the trace's own mean over the tail agrees with the summary's exact mean
    # only roughly (samples, not the closed form): an independent check
    tail = t["cycle"] >= 290
    assert abs(np.mean(t["force_n"][tail]) - r["force_mean_n"]) < 0.01 * r["force_mean_n"]
    assert np.all(np.diff(t["t_s"]) >= 0)
