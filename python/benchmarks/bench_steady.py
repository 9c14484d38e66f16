#!/usr/bin/env python3
"""bench_steady.py - the speed of vibroforce.steady over 10^5 numpy points
against the C sweep (`vibroforce sweep --quantity steady`, CSV written) over
the same 10^5 points on the same machine in the same run, both on every
core; prints both rates and their ratio (the target: >= 0.8).

The points are a k x omega grid (1000 x 100) at b = 0.01 N s/m: the C sweep
solves them in continuation chains along k (each from its neighbour),
steady solves each point cold and on its own.

Usage: python3 python/benchmarks/bench_steady.py [path/to/vibroforce] (with the build's
python/ folder on PYTHONPATH, or the package installed)."""
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import vibroforce as vf

CLI = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("VIBROFORCE_CLI", "vibroforce")
NK, NW = 1000, 100


def c_sweep(threads):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "s.csv")
        t0 = time.perf_counter()
        subprocess.run([CLI, "sweep", "--quantity", "steady", "--k", f"log:10:5000:{NK}",
                        "--omega", f"lin:1000:1250:{NW}", "--b", "0.01", "--threads",
                        str(threads), "--quiet", "--out", out], check=True)
        return time.perf_counter() - t0


def py_steady(threads):
    k = np.geomspace(10, 5000, NK)
    w = np.linspace(1000, 1250, NW)
    kk, ww = np.meshgrid(k, w)  # the sweep's order: k innermost
    p = vf.Params(b_n_s_per_m=0.01)
    t0 = time.perf_counter()
    r = vf.steady(p, k=kk, omega=ww, threads=threads)
    dt = time.perf_counter() - t0
    return dt, int((r["status"] == "ok").sum())


def main():
    threads = os.cpu_count() or 1
    n = NK * NW
    c_best, py_best, ok = np.inf, np.inf, 0
    for _ in range(3):  # alternate, keep each one's best
        c_best = min(c_best, c_sweep(threads))
        dt, ok = py_steady(threads)
        py_best = min(py_best, dt)
    c_rate, py_rate = n / c_best, n / py_best
    print(f"points {n}, threads {threads}, certified by steady {ok}")
    print(f"C sweep (CSV written)     {c_rate:12.0f} points/s  ({c_best:.3f} s)")
    print(f"vibroforce.steady (numpy) {py_rate:12.0f} points/s  ({py_best:.3f} s)")
    print(f"ratio {py_rate / c_rate:.3f} (target >= 0.8)")


if __name__ == "__main__":
    main()
