"""sweep(study) gives the values of the CLI's CSV, and fit recovers the
parameters the example runs were made with."""
import math
import os
import subprocess

import numpy as np
import pytest

import vibroforce as vf
from conftest import CLI, SOURCE


def cli_csv(args, tmp_path):
    out = tmp_path / "s.csv"
    subprocess.run([CLI, "sweep", *args, "--out", str(out), "--quiet"], check=True, timeout=600)
    lines = [l for l in out.read_text().splitlines() if not l.startswith("#")]
    names = lines[0].split(",")
    rows = [l.split(",") for l in lines[1:]]
    return names, rows


@pytest.mark.parametrize("args", [
    ["--quantity", "steady", "--k", "log:10:5000:30", "--omega", "lin:1000:1250:4",
     "--b", "0.01,0.1"],
    ["--quantity", "kc", "--omega", "lin:980:1200:5", "--b", "0.01"],
    ["--quantity", "onset", "--object-mass", "0,0.001,0.01"],
    ["--study", "studies/friction_onset.ini"],
])
def test_sweep_values_are_the_csv(args, tmp_path):
    os.chdir(SOURCE)
    names, rows = cli_csv(args, tmp_path)
    kw = {}
    it = iter(args)
    study = None
    for flag in it:
        value = next(it)
        if flag == "--study":
            study = value
        elif flag == "--quantity":
            kw["quantity"] = value
        else:
            kw[flag[2:].replace("-", "_")] = value
    for table in ("dict", "pandas"):
        t = vf.sweep(study, threads=2, table=table, **kw)
        assert list(t.keys()) == names
        for j, name in enumerate(names):
            col = np.asarray(t[name])
            assert len(col) == len(rows)
            for i, row in enumerate(rows):
                cell = row[j]
                v = col[i]
                if col.dtype.kind in "fi":
                    assert (math.isnan(float(cell)) and math.isnan(v)) or float(cell) == v, \
                        (name, i, cell, v)
                else:
                    assert cell == v, (name, i, cell, v)


def test_sweep_threads_and_params(tmp_path):
    a = vf.sweep(quantity="steady", k=np.geomspace(10, 5000, 25), omega=1100, b=0.01,
                 threads=1, table="dict")
    b = vf.sweep(quantity="steady", k=np.geomspace(10, 5000, 25), omega=1100, b=0.01,
                 threads=2, table="dict")
    for key in a:
        assert np.array_equal(np.asarray(a[key]), np.asarray(b[key])), key
    p = vf.Params(mu_forward=0.4, mu_backward=0.6)
    c = vf.sweep(quantity="steady", params=p, k=150, omega=900, b=0.01, table="dict")
    assert c["status"][0] == "ok" and c["cycle_shape"][0] == "stick-fwd-stick-rev"


def test_fit_recovers_the_example():
    """studies/fit_example_runs.csv was made by the event-driven simulator
    at mu_forward 0.42, mu_backward 0.47, r = 1.9116 mm with 1 % noise."""
    pd = pytest.importorskip("pandas")
    runs = pd.read_csv(f"{SOURCE}/studies/fit_example_runs.csv", comment="#")
    r = vf.fit(runs, "mu-forward,mu-backward,r")
    assert r["status"] == "ok"
    truth = {"mu-forward": 0.42, "mu-backward": 0.47, "r": 0.0019116}
    for name, value in truth.items():
        assert abs(r["parameters"][name] - value) < 3 * r["standard_errors"][name], name
    assert r["fitted"].r_m == r["parameters"]["r"]
    with pytest.raises(ValueError):
        vf.fit(runs, "stiffness")
    with pytest.raises(ValueError, match="unknown column"):
        vf.fit({"omega_rad_s": [1000.0], "forse": [0.1]}, "r")
    # a path is not a table: say how to read one
    with pytest.raises(TypeError, match="pandas.read_csv"):
        vf.fit("studies/fit_example_runs.csv", "r")
