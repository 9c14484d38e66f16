"""Params: every field, the INI round trip, and files the CLI reads the
same way."""
import numpy as np

import vibroforce as vf
from conftest import SOURCE, run_cli, same


def test_every_field_and_defaults():
    assert len(vf.COLUMNS) == 14
    p = vf.Params()
    assert p.given == frozenset()
    obj, _, _ = run_cli("onset")
    for c in vf.COLUMNS:
        assert same(obj["model"][c], getattr(p, c)), c


def test_ini_round_trip(tmp_path):
    p = vf.Params(M_kg=0.13, m_kg=0.00023, r_m=0.0019116, g_m_s2=9.80665,
                  mu_static_forward=0.47, mu_kinetic_forward=0.42, mu_static_backward=0.55,
                  mu_kinetic_backward=0.5, k_n_per_m=123.456789012345678,
                  b_n_s_per_m=0.0123, object_mass_kg=0.002, omega_rad_s=1001.1,
                  object_mu_static=0.3, object_mu_kinetic=0.25)
    path = tmp_path / "p.ini"
    text = p.to_ini(path)
    assert path.read_text() == text
    q = vf.Params.from_ini(path)
    assert q == p and q.values == p.values
    # the CLI reads the same file to the same model
    obj, rc, _ = run_cli("onset", "--params", path)
    for c in vf.COLUMNS:
        assert same(obj["model"][c], getattr(p, c)), c
    # shorthands in a file, as the CLI reads them
    f = tmp_path / "s.ini"
    f.write_text("[platform]\nmu_forward = 0.4\nmu_backward = 0.6\n[manipulator]\nk = 150\n")
    s = vf.Params.from_ini(f)
    assert (s.mu_static_forward, s.mu_kinetic_backward, s.k_n_per_m) == (0.4, 0.6, 150.0)
    assert "k_n_per_m" in s.given and "b_n_s_per_m" not in s.given


def test_study_files_of_the_repository_read():
    p = vf.Params.from_ini(f"{SOURCE}/studies/paper_calibration.ini")
    assert 0.3 < p.mu_static_forward < 0.4
