#!/usr/bin/env python3
"""Issue 14's measurements: the Python module's overhead per stepped decision, a whole run from Python
against the command line, and a decision with a vectorised numpy basis function (nside 32, the default).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--nights 365] [--cli build/fbsched]

Medians of repeated runs where it is cheap; the machine is shared, so compare ratios measured here.
"""
import argparse
import os
import statistics
import subprocess
import tempfile
import time

import numpy as np

import fbsched

K = np.float32(12.0 / 3.14159265358979323846 / 12.0)


def py_meridian(ctx):
    return np.abs(ctx.ha_rad[ctx.cells]) * K


def per_decision_ms(config, nights, seed, stepped):
    s = fbsched.Survey(config=config, nights=nights, seed=seed)
    times, n = [], 0
    t_all = time.perf_counter()
    if stepped:
        while True:
            t0 = time.perf_counter()
            d = s.next()
            if d is None:
                break
            s.execute()
            times.append(time.perf_counter() - t0)
            n += 1
    else:
        s.run()
    return (time.perf_counter() - t_all), times


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nights", type=int, default=365)
    ap.add_argument("--cli", default=os.path.join(os.path.dirname(__file__), "..", "build", "fbsched"))
    a = ap.parse_args()
    fbsched.register_basis_function("py_meridian", py_meridian)
    bfs = fbsched.Config().flatten()["scheduler.basis_functions"].strip("[]").split(", ")
    py_config = {"scheduler": {"basis_functions": ["py_meridian" if b == "meridian" else b for b in bfs]}}

    # 1. Stepping overhead: 5 nights stepped from Python against the same nights run inside C++.
    rows = []
    for rep in range(3):
        whole, _ = per_decision_ms(None, 5, 2, stepped=False)
        stepped, times = per_decision_ms(None, 5, 2, stepped=True)
        rows.append((whole, stepped, len(times)))
    whole = statistics.median(r[0] for r in rows)
    stepped = statistics.median(r[1] for r in rows)
    n = rows[0][2]
    print(f"stepping, 5 nights ({n} decisions): run() {whole:.2f} s, next()+execute() {stepped:.2f} s; "
          f"Python overhead {1e3 * (stepped - whole) / n:.3f} ms per stepped decision "
          f"(median step {1e3 * statistics.median(times):.3f} ms)")

    # 2. A numpy basis function: decision time in the scheduler (the summary's ms per decision) and wall.
    for name, config in (("built-in meridian", None), ("numpy py_meridian", py_config)):
        walls = []
        for rep in range(3):
            t0 = time.perf_counter()
            fbsched.simulate(config=config, nights=5, seed=2)
            walls.append(time.perf_counter() - t0)
        print(f"5 nights with {name}: {statistics.median(walls):.2f} s wall (median of 3)")

    # 3. A whole run from Python against the command line, same configuration and seed.
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        run = fbsched.simulate(nights=a.nights, seed=1, out=os.path.join(d, "py.db"))
        t_py = time.perf_counter() - t0
        t0 = time.perf_counter()
        subprocess.run([a.cli, "simulate", "--nights", str(a.nights), "--seed", "1", "--quiet", "--out",
                        os.path.join(d, "cli.db")], check=True)
        t_cli = time.perf_counter() - t0
    print(f"{a.nights} nights: fbsched.simulate {t_py:.1f} s ({len(run)} visits), command line {t_cli:.1f} s, "
          f"ratio {t_py / t_cli:.2f}")


if __name__ == "__main__":
    main()
