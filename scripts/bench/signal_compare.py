#!/usr/bin/env python3
"""One hour of three-axis accelerometer data at 90-102 Hz (about 376,000 rows: time, x, y, z
in g), analysed by `sulky signal` and by the same steps in NumPy and SciPy, in the same run.

The same steps on each side: read the CSV; measure the sampling; resample every axis onto a
uniform grid at the median rate by a natural cubic spline; one-sided Hann amplitude spectrum
of the detrended resampled axis; the largest peak in 1-10 Hz; a nonlinear least-squares fit
on the raw samples of offset + trend + fundamental + 2 locked harmonics (SciPy: curve_fit,
started from the peak); the stroke A/(2 pi f)^2. Prints the wall times (whole process for
sulky, reading and computing separately for the peer), their ratio, and the two fits' largest
disagreement in frequency and amplitude (an independent check of sulky's fit).

Usage: python3 scripts/bench/signal_compare.py [--hours 1] [--repeat 3]
(numpy and scipy from scripts/bench/requirements.txt; builds sulky in release mode first).
"""

import argparse
import json
import os
import subprocess
import tempfile
import time

import numpy as np
import scipy.interpolate
import scipy.optimize

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
F0, A = 3.776, {"x": 0.35, "y": 0.5, "z": 7.156}


def write_recording(path, hours, seed=2026):
    rng = np.random.default_rng(seed)
    n = int(hours * 3600 * 96)
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(1 / 102, 1 / 90, n - 1))])
    cols = []
    for name in "xyz":
        a = A[name]
        y = (a * np.sin(2 * np.pi * F0 * t + 0.7) + 0.1 * a * np.sin(4 * np.pi * F0 * t)
             + 0.05 * rng.standard_normal(n) + (1.0 if name == "z" else 0.0))
        cols.append(np.round(y / 0.0039) * 0.0039)
    data = np.column_stack([np.round(t, 4)] + cols)
    np.savetxt(path, data, delimiter=",", header="time,x,y,z", comments="", fmt="%.4f")
    return n


def lines(t, c, d, f, *ab):
    y = c + d * t
    for m in range(len(ab) // 2):
        y = y + ab[2 * m] * np.sin(2 * np.pi * (m + 1) * f * t) \
            + ab[2 * m + 1] * np.cos(2 * np.pi * (m + 1) * f * t)
    return y


def peer(path):
    t0 = time.perf_counter()
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    t_read = time.perf_counter() - t0
    t0 = time.perf_counter()
    t = data[:, 0]
    dt = np.diff(t)
    fs = 1.0 / np.median(dt)
    grid = t[0] + np.arange(int((t[-1] - t[0]) * fs) + 1) / fs
    out = {}
    for j, name in enumerate("xyz"):
        y = data[:, j + 1]
        u = scipy.interpolate.CubicSpline(t, y, bc_type="natural")(grid)
        u = u - np.polyval(np.polyfit(grid, u, 1), grid)
        w = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(u.size) / u.size)
        amp = 2 * np.abs(np.fft.rfft(u * w)) / w.sum()
        f = np.fft.rfftfreq(u.size, 1 / fs)
        band = (f >= 1) & (f <= 10)
        f_peak = f[band][np.argmax(amp[band])]
        p0 = [y.mean(), 0.0, f_peak, amp[band].max(), 0.0, 0.0, 0.0, 0.0, 0.0]
        p, _ = scipy.optimize.curve_fit(lines, t, y, p0=p0)
        a1 = float(np.hypot(p[3], p[4]))
        out[name] = {"freq_hz": float(p[2]), "amplitude": a1,
                     "stroke_m": a1 * 9.80665 / (2 * np.pi * p[2]) ** 2}
    return out, t_read, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hours", type=float, default=1.0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    exe = os.path.join(ROOT, "target", "release", "sulky")
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "hour.csv")
        n = write_recording(path, args.hours)
        size = os.path.getsize(path) / 2**20
        cmd = [exe, "signal", path, "--scale", "g", "--band", "1..10", "--format", "json"]
        sulky_times, peer_read, peer_compute = [], [], []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            done = subprocess.run(cmd, capture_output=True, text=True, check=True)
            sulky_times.append(time.perf_counter() - t0)
            theirs, r, c = peer(path)
            peer_read.append(r)
            peer_compute.append(c)
        ours = json.loads(done.stdout)["columns"]
    s, pr, pc = min(sulky_times), min(peer_read), min(peer_compute)
    print(f"{n} rows x 3 axes ({size:.1f} MiB of CSV), best of {args.repeat}")
    print(f"sulky signal, whole process:        {s:.3f} s")
    print(f"numpy/scipy, np.loadtxt:            {pr:.3f} s")
    print(f"numpy/scipy, the analysis:          {pc:.3f} s")
    print(f"numpy/scipy, together:              {pr + pc:.3f} s")
    print(f"ratio sulky / (numpy + scipy):      {s / (pr + pc):.3f}")
    for name in "xyz":
        o, p = ours[name]["fundamental"], theirs[name]
        print(f"{name}: f {o['freq_hz']:.6f} vs {p['freq_hz']:.6f} Hz, "
              f"A {o['amplitude']:.6f} vs {p['amplitude']:.6f} g "
              f"(rel. difference {abs(o['amplitude'] - p['amplitude']) / p['amplitude']:.1e})")


if __name__ == "__main__":
    main()
