#!/usr/bin/env python3
"""The thesis grid of the disk model (k from 10 to 2000 lb/ft, c from 0 to critical) with the
time-domain metric peak(|theta|) over 10 s on a 1 ms output grid, computed in the same run by

* `sulky sweep ... --metric 'peak(abs(theta))'` (exact discretisation, its `compute_s`),
* a vectorised numpy fixed-step RK4 (h = 1 ms) over the whole grid, split over the cores with
  multiprocessing (one process per core),
* scipy's `solve_ivp` RK45 (rtol 1e-6, atol 1e-9, `t_eval` on the grid) on a sample of cases,
  timed per case and reported as cases per second,
* a hand-written Rust RK4 kernel for this one problem (benches/rk4-kernel: the two states of
  the rotation, eight cases per vector, the forcing tabulated, every thread), built with
  `-C target-cpu=native`,

and the closed-form response of the rotation (steady state plus the free vibration from rest)
on a sample, the independent reference sulky must match to 1e-9. RK4 and RK45 are reported
with their own error against it.

The disk model (models/thesis/disk-newton.yaml, units none) gives for the rotation alone
    I θ'' + c R² θ' + k R² θ = c R x1' + k R x1,   x1 = −X sin(w t),   θ(0) = θ'(0) = 0.

Usage: python3 scripts/bench/sweep_peak_compare.py [--cases-k 399 --cases-c 3000]
       [--scipy-cases 10] [--no-numpy]
(numpy and scipy from scripts/bench/requirements.txt; builds sulky in release mode first).
"""

import argparse
import csv
import json
import multiprocessing
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
I, m, R, X, w = 2.966, 52.5, 14 / 12, 0.409, 23.72
T_END, H = 10.0, 1e-3
STEPS = round(T_END / H)


def grid(nk, nc):
    k = np.linspace(10.0, 2000.0, nk)
    frac = np.linspace(0.0, 1.0, nc)
    kk = np.repeat(k, nc)
    cc = np.tile(frac, nk) * 2.0 * np.sqrt(kk * m)
    return kk, cc


def rk4_peaks(args):
    """Peak |θ| over the grid by fixed-step RK4, vectorised over the cases given: blocks of
    2^15 cases (their arrays stay in cache), every operation in place into preallocated
    arrays (no temporaries), the forcing x1(t) and x1'(t) computed once per stage time."""
    kk, cc = args
    out = np.empty_like(kk)
    block = 1 << 15
    for lo in range(0, len(kk), block):
        k, c = kk[lo:lo + block], cc[lo:lo + block]
        a, b = k * R * R / I, c * R * R / I
        fk, fc = k * R / I, c * R / I
        q, v, peak = np.zeros_like(k), np.zeros_like(k), np.zeros_like(k)
        qs, vs, kq, kv, dq, dv, tmp = (np.empty_like(k) for _ in range(7))

        def accel(t, qq, vv, into):
            x1, v1 = -X * np.sin(w * t), -X * w * np.cos(w * t)
            np.multiply(fc, v1, out=into)
            np.multiply(fk, x1, out=tmp)
            into += tmp
            np.multiply(b, vv, out=tmp)
            into -= tmp
            np.multiply(a, qq, out=tmp)
            into -= tmp

        for n in range(STEPS):
            t = n * H
            # Stage 1: (kq, kv) = (v, a(t, q, v)); dq, dv collect k1 + 2 k2 + 2 k3 + k4.
            np.copyto(kq, v)
            accel(t, q, v, kv)
            np.copyto(dq, kq)
            np.copyto(dv, kv)
            for frac, weight in ((0.5, 2.0), (0.5, 2.0), (1.0, 1.0)):
                # The stage state from the previous stage's slopes.
                np.multiply(kq, frac * H, out=qs)
                qs += q
                np.multiply(kv, frac * H, out=vs)
                vs += v
                np.copyto(kq, vs)
                accel(t + frac * H, qs, vs, kv)
                np.multiply(kq, weight, out=tmp)
                dq += tmp
                np.multiply(kv, weight, out=tmp)
                dv += tmp
            dq *= H / 6
            q += dq
            dv *= H / 6
            v += dv
            np.abs(q, out=tmp)
            np.maximum(peak, tmp, out=peak)
        out[lo:lo + block] = peak
    return out


def exact_peak(k, c):
    """Peak |θ| on the grid from the closed-form response (from rest)."""
    a, b = k * R * R / I, c * R * R / I
    # Steady state: θp = Re[Θ e^{iwt}], Θ = R (k + i w c) X̂ / (k R² − I w² + i w c R²), X̂ = iX.
    theta = R * (k + 1j * w * c) * (1j * X) / (k * R * R - I * w * w + 1j * w * c * R * R)
    t = np.arange(STEPS + 1) * H
    tp = np.real(theta * np.exp(1j * w * t))
    q0 = -np.real(theta)
    v0 = -np.real(1j * w * theta)
    # Free vibration q'' + b q' + a q = 0 with q(0) = q0, q'(0) = v0.
    disc = b * b - 4 * a
    if abs(disc) < 1e-9 * b * b:
        s = -b / 2
        th = (q0 + (v0 - s * q0) * t) * np.exp(s * t)
    else:
        r = np.sqrt(complex(disc))
        s1, s2 = (-b + r) / 2, (-b - r) / 2
        c2 = (v0 - s1 * q0) / (s2 - s1)
        c1 = q0 - c2
        th = np.real(c1 * np.exp(s1 * t) + c2 * np.exp(s2 * t))
    return np.max(np.abs(tp + th))


def scipy_peaks(kk, cc):
    from scipy.integrate import solve_ivp

    t_eval = np.arange(STEPS + 1) * H
    out = []
    t0 = time.perf_counter()
    for k, c in zip(kk, cc):
        a, b = k * R * R / I, c * R * R / I

        def f(t, y):
            x1, v1 = -X * np.sin(w * t), -X * w * np.cos(w * t)
            return [y[1], (c * R * v1 + k * R * x1) / I - b * y[1] - a * y[0]]

        sol = solve_ivp(f, (0, T_END), [0.0, 0.0], method="RK45", rtol=1e-6, atol=1e-9,
                        t_eval=t_eval)
        out.append(np.max(np.abs(sol.y[0])))
    return np.array(out), time.perf_counter() - t0


def kernel_peaks(nk, nc, indices):
    """The hand-written RK4 kernel's peaks at `indices`, and its time, on every core."""
    project = os.path.join(ROOT, "benches", "rk4-kernel")
    env = dict(os.environ, RUSTFLAGS="-C target-cpu=native")
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=project, env=env, check=True)
    binary = os.path.join(project, "target", "release", "rk4-kernel")
    cores = os.cpu_count() or 1
    run = subprocess.run([binary, str(nk), str(nc), str(cores)], input="\n".join(map(str, indices)),
                         check=True, capture_output=True, text=True)
    out = json.loads(run.stdout)
    return np.array(out["peaks"]), out["time_s"], cores


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases-k", type=int, default=399)
    ap.add_argument("--cases-c", type=int, default=3000)
    ap.add_argument("--scipy-cases", type=int, default=10)
    ap.add_argument("--exact-cases", type=int, default=200)
    ap.add_argument("--no-numpy", action="store_true", help="leave out the numpy RK4 (minutes)")
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    sulky = os.path.join(ROOT, "target", "release", "sulky")
    model = os.path.join(ROOT, "models", "thesis", "disk-newton.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sweep.csv")
        run = subprocess.run(
            [
                sulky, "sweep", model,
                "--vary", f"k=linspace(10, 2000, {args.cases_k})",
                "--vary", f"c=linspace(0, 2*sqrt(k*m), {args.cases_c})",
                "--metric", "peak(abs(theta))",
                "--t-end", str(T_END), "--output-step", str(H),
                "-o", out, "--format", "json",
            ],
            check=True, capture_output=True, text=True,
        )
        summary = json.loads(run.stdout)
        with open(out) as f:
            rows = list(csv.reader(f))[1:]
    got = np.array([float(r[3]) for r in rows])
    kk, cc = grid(args.cases_k, args.cases_c)
    n = len(got)

    cores = os.cpu_count() or 1
    rng = np.random.default_rng(7)
    sample = rng.choice(n, size=min(args.exact_cases, n), replace=False)
    exact = np.array([exact_peak(kk[i], cc[i]) for i in sample])
    err_sulky = np.max(np.abs(got[sample] - exact) / exact)
    kernel, kernel_s, kernel_threads = kernel_peaks(args.cases_k, args.cases_c, sample)
    err_kernel = np.max(np.abs(kernel - exact) / exact)
    if not args.no_numpy:
        parts = [(a, b) for a, b in zip(np.array_split(kk, cores), np.array_split(cc, cores))]
        t0 = time.perf_counter()
        with multiprocessing.Pool(cores) as pool:
            rk4 = np.concatenate(pool.map(rk4_peaks, parts))
        numpy_s = time.perf_counter() - t0
        err_rk4 = np.max(np.abs(rk4[sample] - exact) / exact)
    few = sample[: args.scipy_cases]
    sp, scipy_s = scipy_peaks(kk[few], cc[few])
    err_scipy = np.max(np.abs(sp - exact[: len(few)]) / exact[: len(few)])

    rate = lambda count, s: count / s
    print(f"cases: {n} ({STEPS + 1} output points each)")
    print(f"sulky compute_s: {summary['compute_s']:.2f} s, {rate(n, summary['compute_s']):.0f} cases/s; "
          f"path: {summary['path']}")
    print(f"hand-written Rust RK4 kernel (target-cpu=native) on {kernel_threads} threads: "
          f"{kernel_s:.2f} s, {rate(n, kernel_s):.0f} cases/s")
    if not args.no_numpy:
        print(f"numpy RK4 on {cores} processes: {numpy_s:.2f} s, {rate(n, numpy_s):.0f} cases/s")
    print(f"scipy RK45, {len(few)} cases: {scipy_s:.2f} s, {rate(len(few), scipy_s):.2f} cases/s")
    print(f"ratio sulky / hand-written kernel: {summary['compute_s'] / kernel_s:.2f}")
    if not args.no_numpy:
        print(f"ratio numpy RK4 / sulky: {numpy_s / summary['compute_s']:.2f}")
    print(f"ratio scipy RK45 (per case) / sulky: "
          f"{(scipy_s / len(few)) / (summary['compute_s'] / n):.0f}")
    print(f"largest relative error against the closed form on {len(sample)} cases: "
          f"sulky {err_sulky:.2e}, kernel RK4 {err_kernel:.2e}"
          + ("" if args.no_numpy else f", numpy RK4 {err_rk4:.2e}")
          + f", scipy RK45 {err_scipy:.2e}")
    if not err_sulky < 1e-9:
        sys.exit("sulky and the closed form disagree")


if __name__ == "__main__":
    main()
