#!/usr/bin/env python3
"""The cost of a call into the Python package against the command line's process and SciPy's
solve_ivp, on the disk model (models/smart-sulky.yaml), in the same run.

    I θ'' + c R² θ' + k R² θ = c R x1' + k R x1,   x1 = −X sin(w t)

(x2, the free body, has x2'' = 0 and starts at rest.) Measured, each as the median of
repeated calls:

- `m.simulate(10 s, output 0.01 s)` through the package (method auto: exact discretisation;
  and dopri5 at rtol 1e-6, atol 1e-9);
- the same through a `sulky simulate ... -o FILE` process (start, load, derive, solve, CSV);
- scipy.integrate.solve_ivp (RK45 and DOP853 at rtol 1e-6, atol 1e-9, on a hand-written
  right-hand side, t_eval on the same grid);
- the fixed cost of a call: `m.simulate(0.01 s)`, `m.with_parameter`, `m.modes()`.

Each line gives the largest |θ| difference from the exact solution (sulky's exact method,
checked against the closed-form steady state plus free vibration in python/tests).

Usage: pip install ./python -r scripts/bench/requirements.txt &&
       python3 scripts/bench/python_overhead.py [--repeat 50]
(builds the `sulky` binary in release mode first).
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time

import numpy as np
import scipy
import scipy.integrate

import sulky

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODEL = os.path.join(ROOT, "models", "smart-sulky.yaml")


def median_seconds(call, repeat):
    call()  # warm: first-call costs (compilation of the equations) are not per call
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        call()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description="per-call cost of the Python package")
    parser.add_argument("--repeat", type=int, default=50)
    args = parser.parse_args()
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    binary = os.path.join(ROOT, "target", "release", "sulky")

    model = sulky.Model.load(MODEL)
    p = model.parameters
    inertia, radius, k, c, x, w = p["I"], p["R"], p["k"], p["c"], p["X"], p["w"]
    exact = model.simulate(10.0, output_step=0.01)
    grid = exact.time
    theta = exact["theta"]

    def error(values):
        return float(np.max(np.abs(values - theta)))

    def rhs(t, z):
        x1, dx1 = -x * np.sin(w * t), -x * w * np.cos(w * t)
        acc = (c * radius * dx1 + k * radius * x1 - c * radius**2 * z[1] - k * radius**2 * z[0]) / inertia
        return [z[1], acc]

    rows = []
    r = args.repeat
    rows.append(("package: m.simulate(10 s), exact", median_seconds(lambda: model.simulate(10.0, output_step=0.01), r), 0.0))
    dopri = model.simulate(10.0, output_step=0.01, method="dopri5", rtol=1e-6, atol=1e-9)
    rows.append((
        "package: m.simulate(10 s), dopri5",
        median_seconds(lambda: model.simulate(10.0, output_step=0.01, method="dopri5", rtol=1e-6, atol=1e-9), r),
        error(dopri["theta"]),
    ))
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sim.csv")
        for method in ("auto", "dopri5"):
            cmd = [binary, "simulate", MODEL, "--t-end", "10", "--output-step", "0.01", "--method", method,
                   "--rtol", "1e-6", "--atol", "1e-9", "-o", out]
            seconds = median_seconds(lambda: subprocess.run(cmd, check=True, capture_output=True), max(5, r // 5))
            values = np.loadtxt(out, delimiter=",", skiprows=1, usecols=1)
            rows.append((f"CLI process: sulky simulate --method {method}", seconds, error(values)))
    for method in ("RK45", "DOP853"):
        solve = lambda: scipy.integrate.solve_ivp(rhs, (0.0, 10.0), [0.0, 0.0], t_eval=grid, method=method, rtol=1e-6, atol=1e-9)
        seconds = median_seconds(solve, max(5, r // 5))
        rows.append((f"scipy solve_ivp {method}", seconds, error(solve().y[0])))
    rows.append(("package: m.simulate(0.01 s), the fixed cost", median_seconds(lambda: model.simulate(0.01, output_step=0.01), r * 10), None))
    rows.append(("package: m.with_parameter('k', ...)", median_seconds(lambda: model.with_parameter("k", 900.0), r * 10), None))
    rows.append(("package: m.modes()", median_seconds(model.modes, r * 10), None))

    print(f"disk model, 10 s, 1001 output rows; sulky {sulky.__version__}, SciPy {scipy.__version__}, NumPy {np.__version__}")
    base = rows[0][1]
    print(f"{'what':48} {'median':>10} {'vs package exact':>17} {'max |Δθ| [rad]':>15}")
    for name, seconds, err in rows:
        shown = "" if err is None else f"{err:.1e}"
        print(f"{name:48} {seconds * 1e3:8.3f} ms {seconds / base:16.1f}x {shown:>15}")


if __name__ == "__main__":
    main()
