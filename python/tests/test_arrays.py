"""Broadcasting like a ufunc, NaN wherever the status is not ok, and the
same results whatever the number of threads."""
import numpy as np
import pytest

import vibroforce as vf

P = vf.Params(b_n_s_per_m=0.01)


def test_broadcast_shapes():
    k = np.array([10.0, 150.0, 1000.0])
    omega = np.array([[1000.0], [1050.0]])
    r = vf.steady(P, k=k, omega=omega)
    assert r["force_mean_n"].shape == (2, 3)
    assert r["status"].shape == (2, 3)
    assert r["phases_theta_rad"].shape == (2, 3, 12)
    assert r["k_n_per_m"].shape == (2, 3)
    # an element is the scalar call at its inputs
    one = vf.steady(P, k=150.0, omega=1050.0)
    assert r["force_mean_n"][1, 1] == one["force_mean_n"]
    assert np.ndim(one["force_mean_n"]) == 0
    # an empty array gives empty results
    e = vf.steady(P, k=np.zeros((0, 4)) + 1, omega=1050)
    assert e["status"].shape == (0, 4)
    # lists and numpy integers are numbers too
    assert vf.kc(P, omega=[1050, 1100], b=np.int64(0))["status"].shape == (2,)


def test_nan_where_not_ok():
    k = np.array([10, 150, 1e5, 150, -1, np.nan])
    omega = np.array([1050, 947, 1050, 1300, 1050, 1050])
    r = vf.steady(P, k=k, omega=omega)
    assert r["status"].tolist() == ["ok", "below_onset", "detaches", "liftoff",
                                    "invalid_input", "invalid_input"]
    bad = r["status"] != "ok"
    for key in ("x1_m", "theta1_rad", "force_mean_n", "force_min_n", "ripple",
                "return_map_slope", "x1_rel_error_est"):
        assert np.all(np.isnan(r[key][bad])), key
        assert np.all(np.isfinite(r[key][~bad])), key
    assert np.all(r["cycle_shape"][bad] == "")
    assert np.all(np.isnan(r["phases_x_m"][bad]))
    # every ok element keeps the invariants of a certified push
    ok = ~bad
    assert np.all((0 < r["force_min_n"][ok]) & (r["force_min_n"][ok] <= r["force_mean_n"][ok])
                  & (r["force_mean_n"][ok] <= r["force_max_n"][ok]))
    kc = vf.kc(P, omega=[1050, 900, np.inf], b=0.01)
    assert kc["status"].tolist() == ["ok", "below_onset", "invalid_input"]
    assert np.isnan(kc["k_c_n_per_m"][1:]).all() and np.isfinite(kc["k_c_n_per_m"][0])


def test_threads_give_identical_results():
    rng = np.random.default_rng(7)
    k = 10 ** rng.uniform(0, 4.5, 400)
    omega = rng.uniform(960, 1250, 400)
    b = 10 ** rng.uniform(-4, 0, 400)
    one = vf.steady(P, k=k, b=b, omega=omega, threads=1)
    two = vf.steady(P, k=k, b=b, omega=omega, threads=2)
    many = vf.steady(P, k=k, b=b, omega=omega, threads=7)
    assert (one["status"] == "ok").sum() > 50
    for key in one:
        a, c, d = one[key], two[key], many[key]
        if a.dtype.kind == "f":
            assert np.array_equal(a, c, equal_nan=True), key
            assert np.array_equal(a, d, equal_nan=True), key
        else:
            assert np.array_equal(a, c) and np.array_equal(a, d), key
    # and a shuffled array gives each point the same result
    perm = rng.permutation(400)
    sh = vf.steady(P, k=k[perm], b=b[perm], omega=omega[perm], threads=2)
    assert np.array_equal(sh["force_mean_n"], one["force_mean_n"][perm], equal_nan=True)
    f1 = vf.omega_for_force(P, force=[0.02, 0.03, 0.05, 0.5], k=150, threads=1)
    f2 = vf.omega_for_force(P, force=[0.02, 0.03, 0.05, 0.5], k=150, threads=2)
    assert np.array_equal(f1["omega_rad_s"], f2["omega_rad_s"], equal_nan=True)
    assert f1["status"].tolist() == f2["status"].tolist()


def test_steady_against_the_simulator():
    """Independent check: the certified mean force against the cycle the
    event-driven simulator settles into (its own exact tail mean)."""
    r = vf.steady(P, k=[150, 1000], omega=[1050, 1100])
    for i, (k, w) in enumerate([(150, 1050), (1000, 1100)]):
        s = vf.simulate(P, k=k, omega=w, cycles=3000, trace=False)
        assert abs(s["force_mean_n"] - r["force_mean_n"][i]) < 1e-6 * r["force_mean_n"][i]
