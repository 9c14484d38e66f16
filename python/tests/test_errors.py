"""Bad input gives a clear Python error or a per-element status, never a
crash: ValueError with the CLI's message for what the CLI refuses, TypeError
for wrong types and keywords."""
import math

import numpy as np
import pytest

import vibroforce as vf
import subprocess

from conftest import CLI, run_cli

P = vf.Params(b_n_s_per_m=0.01)


def cli_message(*args):
    obj, rc, err = run_cli(*args, check=False)
    assert rc == 2, (args, rc)
    return obj["message"]


def test_negative_mass_is_the_clis_message():
    with pytest.raises(ValueError) as e:
        vf.Params(M_kg=-1)
    assert str(e.value) == cli_message("onset", "--M", -1).replace("--M", "M_kg")


def test_kinetic_above_static_and_conflicts():
    with pytest.raises(ValueError) as e:
        vf.Params(mu_static=0.3, mu_kinetic=0.4)
    assert str(e.value) == cli_message("onset", "--mu-static", 0.3, "--mu-kinetic", 0.4) \
        .replace("--mu-kinetic", "mu_kinetic")
    with pytest.raises(ValueError, match="both set"):
        vf.Params(mu_forward=0.4, mu_static=0.5)
    # the more specific wins, whatever the order
    p = vf.Params(mu_static_forward=0.45, mu_forward=0.4)
    assert (p.mu_static_forward, p.mu_kinetic_forward) == (0.45, 0.4)


def test_scalar_inputs_raise_the_clis_message():
    with pytest.raises(ValueError) as e:
        vf.steady(P, k=-5, omega=1050)
    assert str(e.value) == cli_message("steady", "--k", -5, "--b", 0.01, "--omega", 1050) \
        .replace("--k", "k")
    with pytest.raises(ValueError, match="lift-off"):
        vf.steady(P, k=150, omega=1300)
    for bad in (math.nan, math.inf):
        with pytest.raises(ValueError):
            vf.steady(P, k=bad, omega=1050)
        with pytest.raises(ValueError):
            vf.kc(P, omega=bad)
    with pytest.raises(ValueError, match="without friction"):
        vf.steady(vf.Params(mu=0), k=150, b=0.01, omega=1050)
    with pytest.raises(ValueError, match="missing k"):
        vf.steady(P, omega=1050)


def test_wrong_types_and_keywords():
    for bad in ("150", 1 + 2j, ["a", "b"], np.array([1 + 1j]), None.__class__, True,
                np.array([True, False])):
        with pytest.raises(TypeError):
            vf.steady(P, k=bad, omega=1050)
    with pytest.raises(TypeError, match="unknown field"):
        vf.Params(stiffness=3)
    with pytest.raises(TypeError):
        vf.Params(M_kg="0.1")
    with pytest.raises(TypeError):
        vf.steady(P, k=150, omega=1050, kk=3)
    with pytest.raises(TypeError, match="unknown axis"):
        vf.sweep(quantity="steady", stiffness="1,2")
    with pytest.raises(TypeError, match="unknown setting"):
        vf.design(P, force=0.03, max_rippel=0.1)
    with pytest.raises(TypeError):
        vf.steady(P, k=150, omega=1050, threads="2")
    with pytest.raises(ValueError):
        vf.steady(P, k=150, omega=1050, threads=0)


def test_shapes_that_cannot_broadcast():
    with pytest.raises(ValueError, match="cannot be broadcast"):
        vf.steady(P, k=[1, 2, 3], omega=[1000, 1050])


def test_sweep_and_design_errors():
    with pytest.raises(ValueError) as e:
        vf.sweep(quantity="steady", k="lin:-1:10:3", omega=1050, b=0.01)
    p = subprocess.run([CLI, "sweep", "--quantity", "steady", "--k", "lin:-1:10:3", "--omega",
                        "1050", "--b", "0.01", "--out", "-"], capture_output=True, text=True)
    assert p.returncode == 2
    assert "vibroforce: " + str(e.value) == p.stderr.strip()
    with pytest.raises(ValueError, match="quantity"):
        vf.sweep(k="1,2")
    with pytest.raises(ValueError):
        vf.design(P, force=0.03, margin=1.5)
    r = vf.design(P, force=[0.03, -1.0], margin=0.2, starts=1)
    assert r["status"][1] == "invalid_input" and r["message"][1]


def test_from_ini_errors(tmp_path):
    bad = tmp_path / "bad.ini"
    bad.write_text("[platform]\nM = 0.12\nfoo = 1\n")
    with pytest.raises(ValueError) as e:
        vf.Params.from_ini(bad)
    assert str(e.value) == cli_message("onset", "--params", bad)
    with pytest.raises(OSError):
        vf.Params.from_ini(tmp_path / "missing.ini")
    neg = tmp_path / "neg.ini"
    neg.write_text("[platform]\nM = -0.12\n")
    with pytest.raises(ValueError, match="must be > 0"):
        vf.Params.from_ini(neg)


def test_nan_status_per_element_everywhere():
    assert vf.onset(P, object_mass=[0.0, np.nan, -1])["status"].tolist() == \
        ["ok", "invalid_input", "invalid_input"]
    f = vf.flexure(E=[70e9, -1, np.nan], length=0.015, thickness=100e-6, width=8e-3)
    assert f["status"].tolist() == ["ok", "invalid_input", "invalid_input"]
    assert np.isnan(f["k_n_per_m"][1:]).all()
    with pytest.raises(ValueError):
        vf.flexure(E=-1.0, length=0.015, thickness=100e-6, width=8e-3)
    o = vf.omega_for_force(P, force=[0.03, np.nan, -0.1], k=150)
    assert o["status"].tolist() == ["ok", "invalid_input", "invalid_input"]
