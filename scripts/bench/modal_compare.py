#!/usr/bin/env python3
"""sulky's modal analysis against SciPy and NumPy on the same matrices.

Cases (the same as `crates/modal/examples/modal_timing.rs`, which this script builds and runs):

* eigh: every undamped mode of a fixed-fixed chain of n masses (m = 1 kg, k = 1000 N/m):
  `scipy.linalg.eigh(K, M)` (LAPACK dsygvd, eigenvectors included) beside sulky's
  `undamped_modes` (Cholesky reduction and faer's symmetric eigensolver);
* eig_state: the same chain with Rayleigh damping C = 0.5 M + 1e-4 K and a dashpot of
  5 N s/m from the first mass to the ground: `scipy.linalg.eig` of the 2n x 2n state matrix
  [[0, I], [-M^-1 K, -M^-1 C]] (dgeev, right eigenvectors), timed with the construction of
  the matrix, beside sulky's `analyse` (which also decides the rank structure of K, C, M and
  classes every eigenvalue, so it does more);
* classical: the chain with Rayleigh damping alone, the same `scipy.linalg.eig` of its state
  matrix beside sulky's `analyse`, which finds the damping classical (the undamped modes
  decouple C) and solves the n x n symmetric problem instead;
* frf: the response of x2 to F1 of the eight-DOF thesis model (models/thesis/eight-dof.yaml,
  M, C, K written out by hand below) at 10,000 log-spaced frequencies from 0.1 to 100 Hz:
  NumPy solving one 8 x 8 complex system per frequency in a Python loop, and NumPy's batched
  `np.linalg.solve` on a (10000, 8, 8) stack (vectorised), beside sulky's `FrfSolver`.

* the whole `sulky modes` command (`target/release/sulky modes models/examples/chain-10000.yaml
  --set N=n`: load, derive, every mode, the classification, the diagnosis and the text
  report, the process included), timed from outside, beside SciPy's `eigh(K, M)` alone in
  process.

Before timing the results are compared: the lowest natural frequency of each chain, the
number of eigenvalues, and the sum of |H| over the FRF grid agree to 1e-9 (relative), or the
script exits 1.

Best of 3 runs (once at n >= 1000), on both sides. sulky runs first, then Python, in the same
session. sulky is single-threaded (faer without rayon); for a like-for-like comparison run
with OPENBLAS_NUM_THREADS=1, and without it to see what OpenBLAS's threads give.

    pip install -r scripts/bench/requirements.txt
    OPENBLAS_NUM_THREADS=1 python3 scripts/bench/modal_compare.py   # 100, 500, 2000 DOF: ~5 min
    python3 scripts/bench/modal_compare.py --sizes 100 500    # quicker
"""

import argparse
import json
import math
import os
import pathlib
import platform
import subprocess
import sys
import time

import numpy as np
import scipy
import scipy.linalg

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "target" / "release" / "examples" / "modal_timing"
SULKY = ROOT / "target" / "release" / "sulky"
CHAIN = ROOT / "models" / "examples" / "chain-10000.yaml"
MASS, STIFFNESS, RAYLEIGH, DASHPOT = 1.0, 1000.0, (0.5, 1e-4), 5.0


def chain(n, dashpot=False):
    """M, C, K of the fixed-fixed chain with Rayleigh damping, and with the dashpot from the
    first mass to the ground when `dashpot` (crates/modal/benches/common/mod.rs)."""
    k = np.diag(np.full(n, 2.0 * STIFFNESS)) - STIFFNESS * (np.eye(n, k=1) + np.eye(n, k=-1))
    m = MASS * np.eye(n)
    c = RAYLEIGH[0] * m + RAYLEIGH[1] * k
    if dashpot:
        c[0, 0] += DASHPOT
    return m, c, k


def smallest_damping_ratio(lam):
    """min of -Re(lambda)/|lambda| over the oscillating eigenvalues (Im > 0)."""
    pairs = lam[lam.imag > 1e-12 * np.abs(lam)]
    return float(np.min(-pairs.real / np.abs(pairs)))


def eight_dof():
    """M, C, K and the F1 column of models/thesis/eight-dof.yaml (x1..x4, y1..y4)."""
    k1 = k2 = k3 = 4200.0
    c1 = c2 = c3 = 1200.0
    m1, m2, m3, m4 = 17.25, 3.0, 25.25, 3.0
    m = np.diag([m1, m2, m3, m4, m1, m2, 0.0, 0.0])
    k = np.zeros((8, 8))
    c = np.zeros((8, 8))
    for mat, i, j, v in [(k, 1, 0, k1), (c, 1, 0, c1), (k, 4, 6, k2), (c, 4, 6, c2),
                         (k, 7, 5, k3), (c, 7, 5, c3)]:
        mat[i, i] += v
        mat[j, j] += v
        mat[i, j] -= v
        mat[j, i] -= v
    b = np.zeros(8)
    b[1] = 1.0  # the force F1 acts at x2
    return m, c, k, b


def best(repeat, f):
    t, out = math.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        out = f()
        t = min(t, time.perf_counter() - start)
    return t, out


def python_side(sizes):
    rows = {}
    for n in sizes:
        repeat = 1 if n >= 1000 else 3
        m, c, k = chain(n)
        t, (w, _) = best(repeat, lambda: scipy.linalg.eigh(k, m))
        rows[("eigh", n)] = (t, math.sqrt(w[0]))

        for case, dashpot in (("eig_state", True), ("classical", False)):
            m, c, k = chain(n, dashpot)

            def state():
                minv = np.linalg.inv(m)
                a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
                return scipy.linalg.eig(a)

            t, (lam, _) = best(repeat, state)
            rows[(case, n)] = (t, len(lam), smallest_damping_ratio(lam))
    m, c, k, b = eight_dof()
    points = 10_000
    omega = 2 * np.pi * 0.1 * (100.0 / 0.1) ** (np.arange(points) / (points - 1))

    def loop():
        total = 0.0
        for w in omega:
            z = k - w * w * m + 1j * w * c
            total += abs(np.linalg.solve(z, b.astype(complex))[1])
        return total

    def batched():
        z = k[None] - (omega**2)[:, None, None] * m[None] + 1j * omega[:, None, None] * c[None]
        rhs = np.broadcast_to(b.astype(complex), (points, 8))[..., None]
        return float(np.abs(np.linalg.solve(z, rhs)[:, 1, 0]).sum())

    rows[("frf_loop", 8)] = best(5, loop)
    rows[("frf_batched", 8)] = best(5, batched)
    return rows, points


def lanczos_side(n=10_000, count=10):
    """The lowest `count` modes of the fixed-fixed chain of n masses by
    scipy.sparse.linalg.eigsh in shift-invert mode (sigma = 0, ARPACK on a sparse LU)."""
    import scipy.sparse
    import scipy.sparse.linalg

    k = scipy.sparse.diags([-1000.0, 2000.0, -1000.0], [-1, 0, 1], shape=(n, n), format="csc")
    m = scipy.sparse.identity(n, format="csc")
    t, (w2, _) = best(3, lambda: scipy.sparse.linalg.eigsh(k, k=count, M=m, sigma=0.0, which="LM"))
    return t, np.sqrt(np.sort(w2))


def command_side(sizes):
    """The whole `sulky modes` command per size, its text report (the 20 lowest modes above
    100 coordinates): (best wall time of 3, lowest ω in rad/s from a `--count 1 --format json`
    run, not timed)."""
    rows = {}
    for n in sizes:
        command = [str(SULKY), "modes", str(CHAIN), "--set", f"N={n}"]
        times = []
        for _ in range(3):
            t = time.perf_counter()
            subprocess.run(command, cwd=ROOT, check=True, capture_output=True)
            times.append(time.perf_counter() - t)
        out = subprocess.run(command + ["--count", "1", "--format", "json"], cwd=ROOT, check=True,
                             capture_output=True, text=True).stdout
        rows[n] = (min(times), json.loads(out)["modes"][0]["natural_frequency"])
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[100, 500, 2000])
    args = parser.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores; Python {platform.python_version()}, "
          f"SciPy {scipy.__version__}, NumPy {np.__version__}; "
          f"OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')}, "
          f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', '(unset)')}")
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "sulky-modal", "--example",
                    "modal_timing"], cwd=ROOT, check=True)
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    out = subprocess.run([str(EXAMPLE), *map(str, args.sizes)], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    sulky = {}
    for line in out.splitlines():
        r = json.loads(line)
        sulky[(r["case"], r["n"])] = r
    py, points = python_side(args.sizes)
    command = command_side([n for n in args.sizes if n <= 3000])

    ok = True
    for n in args.sizes:
        a, b = sulky[("eigh", n)]["lowest_omega"], py[("eigh", n)][1]
        if abs(a - b) > 1e-9 * b:
            print(f"MISMATCH eigh n={n}: sulky {a}, SciPy {b}")
            ok = False
        for case in ("eig_state", "classical"):
            ours, theirs = sulky[(case, n)], py[(case, n)]
            if ours["eigenvalues"] != theirs[1]:
                print(f"MISMATCH {case} n={n}: eigenvalue counts differ")
                ok = False
            a, b = ours["smallest_damping_ratio"], theirs[2]
            if abs(a - b) > 1e-9 * b:
                print(f"MISMATCH {case} n={n}: smallest damping ratio sulky {a}, SciPy {b}")
                ok = False
    for n, (_, omega) in command.items():
        if abs(omega - py[("eigh", n)][1]) > 1e-9 * omega:
            print(f"MISMATCH sulky modes n={n}: {omega}, SciPy {py[('eigh', n)][1]}")
            ok = False
    frf_sum = sulky[("frf", 8)]["sum_magnitude"]
    for key in ("frf_loop", "frf_batched"):
        if abs(py[(key, 8)][1] - frf_sum) > 1e-9 * frf_sum:
            print(f"MISMATCH {key}: sulky {frf_sum}, NumPy {py[(key, 8)][1]}")
            ok = False
    lanczos_t, lanczos_w = lanczos_side()
    ours = np.array(sulky[("lanczos", 10_000)]["omegas"])
    exact = 2 * math.sqrt(1000.0) * np.sin(np.arange(1, 11) * math.pi / (2 * 10_001))
    for label, w in (("sulky", ours), ("SciPy eigsh", lanczos_w)):
        if np.max(np.abs(w - exact) / exact) > 1e-9:
            print(f"MISMATCH lanczos: {label} {w} against the closed form {exact}")
            ok = False
    if not ok:
        return 1

    print()
    print(f"{'case':<24}{'n':>6}{'sulky [s]':>14}{'SciPy [s]':>14}{'SciPy/sulky':>14}")
    for case, label in [("eigh", "eigh(K, M)"), ("eig_state", "eig(state matrix)"),
                        ("classical", "classical vs eig(state)")]:
        for n in args.sizes:
            s, p = sulky[(case, n)]["seconds"], py[(case, n)][0]
            print(f"{label:<24}{n:>6}{s:>14.4g}{p:>14.4g}{p / s:>14.2f}")
    for n, (s, _) in command.items():
        p = py[("eigh", n)][0]
        print(f"{'sulky modes vs eigh':<24}{n:>6}{s:>14.4g}{p:>14.4g}{p / s:>14.2f}")
    s = sulky[("lanczos", 10_000)]["seconds"]
    print(f"{'lowest 10, eigsh(sigma=0)':<24}{10_000:>6}{s:>14.4g}{lanczos_t:>14.4g}{lanczos_t / s:>14.2f}")
    print()
    rate = sulky[("frf", 8)]["points_per_second"]
    print(f"FRF of the eight-DOF model, {points} frequencies (points per second):")
    print(f"  sulky FrfSolver              {rate:>14,.0f}")
    for key, label in [("frf_loop", "NumPy, loop of solve"), ("frf_batched", "NumPy, batched solve")]:
        p = points / py[(key, 8)][0]
        print(f"  {label:<28} {p:>14,.0f}   (sulky / NumPy = {rate / p:.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
