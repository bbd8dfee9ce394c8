#!/usr/bin/env python3
"""The thesis grid (k from 10 to 2000 lb/ft in 399 steps, c from 0 to critical in 3000 steps:
1,197,000 cases) of the disk model's steady-state rotation amplitude, computed by
`sulky sweep ... --metric 'amplitude(theta)'` and by a vectorised numpy evaluation of the
closed form, in the same run. Prints both timings, their ratio, and the largest difference
between the two results (an independent check of sulky's frequency-response path).

The disk model (models/thesis/disk-newton.yaml, units none) is
    I θ'' + c R² θ' + k R² θ = c R x1' + k R x1,   x1 = −X sin(w t),
so the steady-state amplitude is |θ| = X R √(k² + (c w)²) / √((k R² − I w²)² + (c R² w)²).

Usage: python3 scripts/bench/sweep_compare.py [--cases-k 399 --cases-c 3000] [--repeat 5]
(numpy from scripts/bench/requirements.txt; builds sulky in release mode first).
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
I, m, R, X, w = 2.966, 52.5, 14 / 12, 0.409, 23.72


def numpy_grid(nk, nc):
    k = np.linspace(10.0, 2000.0, nk)
    frac = np.linspace(0.0, 1.0, nc)
    kk = np.repeat(k, nc)
    cc = np.tile(frac, nk) * 2.0 * np.sqrt(kk * m)
    t0 = time.perf_counter()
    amp = X * R * np.sqrt(kk**2 + (cc * w) ** 2) / np.sqrt(
        (kk * R**2 - I * w**2) ** 2 + (cc * R**2 * w) ** 2
    )
    return kk, cc, amp, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases-k", type=int, default=399)
    ap.add_argument("--cases-c", type=int, default=3000)
    ap.add_argument("--repeat", type=int, default=5, help="sulky runs (the best compute_s is reported)")
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    sulky = os.path.join(ROOT, "target", "release", "sulky")
    model = os.path.join(ROOT, "models", "thesis", "disk-newton.yaml")
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sweep.csv")
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            run = subprocess.run(
                [
                    sulky, "sweep", model,
                    "--vary", f"k=linspace(10, 2000, {args.cases_k})",
                    "--vary", f"c=linspace(0, 2*sqrt(k*m), {args.cases_c})",
                    "--metric", "amplitude(theta)",
                    "-o", out, "--format", "json",
                ],
                check=True, capture_output=True, text=True,
            )
            runs.append((json.loads(run.stdout), time.perf_counter() - t0))
        with open(out) as f:
            rows = list(csv.reader(f))[1:]
    summary, wall = min(runs, key=lambda r: r[0]["compute_s"])
    compute = sorted(r[0]["compute_s"] for r in runs)
    got = np.array([float(r[3]) for r in rows])
    # numpy: the first call (which allocates its arrays fresh, as a sulky process must) and
    # the best of five (the allocator's memory warm from the calls before).
    kk, cc, want, numpy_first = numpy_grid(args.cases_k, args.cases_c)
    numpy_s = min([numpy_first] + [numpy_grid(args.cases_k, args.cases_c)[3] for _ in range(4)])
    rel = np.max(np.abs(got - want) / want)
    n = len(got)
    print(f"cases: {n}")
    print(f"sulky compute_s, best of {args.repeat} runs: {compute[0]:.4f} s "
          f"({compute[0] / n * 1e9:.1f} ns/case), median {compute[len(compute) // 2]:.4f} s; "
          f"write_s {summary['write_s']:.4f} s, whole command {wall:.3f} s; path: {summary['path']}")
    print(f"numpy closed form: first call {numpy_first:.4f} s, best of 5 {numpy_s:.4f} s "
          f"({numpy_s / n * 1e9:.1f} ns/case)")
    print(f"ratio sulky best / numpy best: {compute[0] / numpy_s:.2f}; "
          f"sulky best / numpy first call: {compute[0] / numpy_first:.2f}")
    print(f"largest relative difference sulky vs closed form: {rel:.3e}")
    if not rel < 1e-9:
        sys.exit("sulky and the closed form disagree")


if __name__ == "__main__":
    main()
