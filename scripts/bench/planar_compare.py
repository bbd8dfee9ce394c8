#!/usr/bin/env python3
"""Derive and linearise planar trees: `sulky modes` against SymPy mechanics, in the same run.

Two models, each built on both sides independently:

* an N-link planar pendulum (`--links`, default 5, 10, 20): N uniform rods (1 kg, 0.5 m,
  central inertia m*l^2/12) on hinges, each hinged to the previous rod's tip, relative angles
  q1..qN, gravity; linearised about the hanging equilibrium q = 0;
* models/sulky-planar.yaml: the side view of the sulky (four bodies, a rolling wheel, springs
  and dampers along fixed directions, the horse's harness lift), linearised about the static
  equilibrium that `sulky equilibrium --format json` reports.

sulky: the whole command `sulky modes FILE --format json` (read, validate, derive, find the
equilibrium, linearise, eigenvalues, JSON), best of `--repeat`, minus `sulky --version`.
SymPy: reference frames turned by the angles, points, `RigidBody`/`Particle`, `Lagrangian`,
`LagrangesMethod.form_lagranges_equations()` and `linearize(..., A_and_B=True)` at the same
point (numbers substituted after linearising), timed in a subprocess with `--timeout` (a run
that does not finish is reported as such). SymPy's cache is cleared first.

Before the times are trusted, the two sides' linearisations are compared: the eigenvalues of
SymPy's A against sulky's, to 1e-6 relative.

    python3 scripts/bench/planar_compare.py                      # about 5 minutes (SymPy's time limits)
    python3 scripts/bench/planar_compare.py --links 50 --repeat 1 --timeout 30   # sulky: 3 minutes
"""

import argparse
import json
import multiprocessing as mp
import os
import pathlib
import platform
import queue
import subprocess
import sys
import time

import numpy as np
import sympy as sp
from sympy.core.cache import clear_cache
from sympy.physics.mechanics import (LagrangesMethod, Lagrangian, Particle, Point, ReferenceFrame,
                                     RigidBody, dynamicsymbols, inertia)

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = ROOT / "target" / "release" / "sulky"
MASS, LENGTH, G = 1.0, 0.5, 9.80665


def chain_yaml(n):
    lines = [
        "sulky: 1", f"name: pendulum-{n}", "parameters:", "  m: 1 [kg]", "  l: 0.5 [m]",
        "  g: 9.80665 [m/s^2]", "coordinates:", f"  q: {{count: {n}, unit: rad, initial: 0}}",
        "bodies:",
    ]
    for i in range(1, n + 1):
        parent = "" if i == 1 else f"parent: link{i - 1}, "
        at = "" if i == 1 else ", at: [0, -l]"
        lines.append(f"  link{i}: {{{parent}joint: {{type: hinge, coordinate: \"q[{i}]\"{at}}}, "
                     "mass: m, inertia: m*l^2/12, com: [0, -l/2]}")
    lines += ["components:", "  - {type: gravity, g: g}"]
    return "\n".join(lines) + "\n"


def chain_sympy(n):
    q = dynamicsymbols(f"q1:{n + 1}")
    t = dynamicsymbols._t
    frame_n = ReferenceFrame("N")
    origin = Point("O")
    origin.set_vel(frame_n, 0)
    bodies, parent_frame, pivot = [], frame_n, origin
    angle = 0
    for i in range(n):
        angle = angle + q[i]
        a = frame_n.orientnew(f"A{i}", "Axis", [angle, frame_n.z])
        a.set_ang_vel(frame_n, angle.diff(t) * frame_n.z)
        centre = pivot.locatenew(f"G{i}", -LENGTH / 2 * a.y)
        centre.set_vel(frame_n, centre.pos_from(origin).dt(frame_n))
        body = RigidBody(f"B{i}", centre, a, MASS,
                         (inertia(a, 0, 0, MASS * LENGTH**2 / 12), centre))
        body.potential_energy = MASS * G * centre.pos_from(origin).dot(frame_n.y)
        bodies.append(body)
        pivot = pivot.locatenew(f"P{i}", -LENGTH * a.y)
        pivot.set_vel(frame_n, pivot.pos_from(origin).dt(frame_n))
        parent_frame = a
    lm = LagrangesMethod(Lagrangian(frame_n, *bodies), q, frame=frame_n)
    return lm, q, {}


def sulky_planar_sympy(point):
    """models/sulky-planar.yaml in SymPy, its parameters in SI (as sulky reads them), with the
    harness at rest. scripts/oracle/sympy_planar.py builds the same model with the lift
    -X*sin(w*t); here it is 0, because sulky linearises with the inputs and their rates at 0,
    and no t makes both the lift and its rate vanish."""
    lb, ft, inch, lbf = 0.45359237, 0.3048, 0.0254, 4.4482216152605
    m_frame, i_wheels, r_wheel = 52.5 * lb, 2.966 * lb * ft**2, 14 * inch
    k_h, c_h = 2 * 4200 * lbf / ft, 2 * 1200 * lbf / ft
    m_wheels, kt, ct, i_frame = 6.0, 150000.0, 150.0, 9.6
    fx, fy, ls, beta = 0.6, 0.1, 2.2, 0.21
    sx, sy, m_seat, k_seat, c_seat, m_driver, dh = -0.15, 0.45, 3.0, 20000.0, 800.0, 70.0, 0.35
    x, y, th, zs = dynamicsymbols("x y theta zs")
    lift = 0  # the harness at rest: the linearisation is about t = 0 with the inputs at 0
    t = dynamicsymbols._t
    n = ReferenceFrame("N")
    o = Point("O")
    o.set_vel(n, 0)
    axle = o.locatenew("A", x * n.x + y * n.y)
    axle.set_vel(n, axle.pos_from(o).dt(n))
    f = n.orientnew("F", "Axis", [th, n.z])
    f.set_ang_vel(n, th.diff(t) * n.z)

    def at(base, name, offset):
        p = base.locatenew(name, offset)
        p.set_vel(n, p.pos_from(o).dt(n))
        return p

    centre = at(axle, "G", fx * f.x + fy * f.y)
    harness = at(axle, "H", ls * sp.cos(beta) * f.x + ls * sp.sin(beta) * f.y)
    mount = at(axle, "M", sx * f.x + sy * f.y)
    seat = at(mount, "S", zs * f.y)
    driver = at(seat, "D", dh * f.y)
    hx, hy = ls * sp.cos(beta), ls * sp.sin(beta) + lift
    frame = RigidBody("frame", centre, f, m_frame, (inertia(f, 0, 0, i_frame), centre))
    parts = [Particle("axle", axle, m_wheels), frame, Particle("seat", seat, m_seat),
             Particle("driver", driver, m_driver)]
    height = lambda p: p.pos_from(o).dot(n.y)  # noqa: E731
    hp = harness.pos_from(o)
    parts[0].potential_energy = (m_wheels * G * height(axle) + kt * height(axle) ** 2 / 2
                                 + k_h * (hp.dot(n.x) - hx) ** 2 / 2 + k_h * (hp.dot(n.y) - hy) ** 2 / 2
                                 + k_seat * zs**2 / 2)
    frame.potential_energy = m_frame * G * height(centre)
    parts[2].potential_energy = m_seat * G * height(seat)
    parts[3].potential_energy = m_driver * G * height(driver)
    lag = Lagrangian(n, *parts) + i_wheels * (x.diff(t) / r_wheel) ** 2 / 2
    hv = harness.vel(n)
    forces = [(axle, -ct * y.diff(t) * n.y),
              (harness, -c_h * hv.dot(n.x) * n.x - c_h * hv.dot(n.y) * n.y),
              (seat, -c_seat * zs.diff(t) * f.y), (mount, c_seat * zs.diff(t) * f.y)]
    lm = LagrangesMethod(lag, [x, y, th, zs], forcelist=forces, frame=n)
    op = dict(zip([x, y, th, zs], point))
    return lm, [x, y, th, zs], op


def sympy_eigen(kind, arg, out):
    clear_cache()
    start = time.perf_counter()
    lm, q, op = chain_sympy(arg) if kind == "chain" else sulky_planar_sympy(arg)
    lm.form_lagranges_equations()
    t = dynamicsymbols._t
    qd = [qi.diff(t) for qi in q]
    point = {**{qi: 0 for qi in q}, **{v: 0 for v in qd}, **op}
    point.update({v.diff(t): 0 for v in qd})
    a, _, _ = lm.linearize(q_ind=q, qd_ind=qd, A_and_B=True, op_point=point, simplify=False)
    a = np.array(sp.Matrix(a).evalf(), dtype=float)
    elapsed = time.perf_counter() - start
    eig = sorted(np.linalg.eigvals(a), key=lambda z: (round(z.imag, 6), z.real))
    out.put((elapsed, [(float(z.real), float(z.imag)) for z in eig]))


def sympy_run(kind, arg, timeout):
    """SymPy's time and eigenvalues, or (None, None) after `timeout` seconds."""
    out = mp.Queue()
    p = mp.Process(target=sympy_eigen, args=(kind, arg, out))
    p.start()
    deadline = time.perf_counter() + timeout
    while True:
        try:
            elapsed, eig = out.get(timeout=1)  # before join: a full queue blocks the child
            break
        except queue.Empty:
            if not p.is_alive():
                sys.exit(f"SymPy failed on {kind} (traceback above)")
            if time.perf_counter() > deadline:
                p.terminate()
                p.join()
                return None, None
    p.join()
    return elapsed, [complex(re, im) for re, im in eig]


def sulky_best(path, repeat, args=()):
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        r = subprocess.run([BIN, *args, str(path)], capture_output=True, text=True)
        best = min(best, time.perf_counter() - start)
        if r.returncode != 0:
            sys.exit(r.stderr)
    return best, r.stdout


def eigenvalues(report):
    doc = json.loads(report)
    return sorted((complex(e["re"], e["im"]) for e in doc["eigenvalues"]),
                  key=lambda z: (round(z.imag, 6), z.real))


def agree(a, b):
    a, b = np.array(a), np.array(b)
    finite = np.isfinite(a) & np.isfinite(b)
    scale = max(1.0, np.abs(a[finite]).max())
    return len(a) == len(b) and np.all(np.abs(a[finite] - b[finite]) <= 1e-6 * scale)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--links", type=int, nargs="+", default=[5, 10, 20])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--timeout", type=float, default=120)
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "sulky"], cwd=ROOT, check=True)
    start, _ = sulky_best("--version", args.repeat)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs; "
          f"SymPy {sp.__version__}; sulky process start {start * 1e3:.1f} ms (subtracted)",
          flush=True)
    print(f"{'model':<22}{'sulky modes [s]':>16}{'SymPy [s]':>12}{'ratio':>10}  eigenvalues",
          flush=True)
    tmp = pathlib.Path(os.environ.get("TMPDIR", "/tmp")) / "sulky-planar-bench"
    tmp.mkdir(exist_ok=True)
    cases = [("chain", n, f"pendulum, {n} links") for n in args.links]
    cases.append(("sulky", None, "sulky-planar"))
    for kind, n, label in cases:
        if kind == "chain":
            path = tmp / f"pendulum-{n}.yaml"
            path.write_text(chain_yaml(n))
            arg = n
        else:
            path = ROOT / "models" / "sulky-planar.yaml"
            _, eq = sulky_best(path, 1, ["equilibrium", "--format", "json"])
            arg = [c["value"] for c in json.loads(eq)["coordinates"]]
        t_sulky, report = sulky_best(path, args.repeat, ["modes", "--format", "json"])
        t_sulky -= start
        t_sympy, eig = sympy_run(kind, arg, args.timeout)
        if t_sympy is None:
            print(f"{label:<22}{t_sulky:>16.4f}{'> ' + str(int(args.timeout)):>12}{'-':>10}  "
                  "SymPy did not finish", flush=True)
            continue
        same = "agree" if agree(eigenvalues(report), eig) else "DIFFER"
        print(f"{label:<22}{t_sulky:>16.4f}{t_sympy:>12.3f}{t_sulky / t_sympy:>10.4f}  {same}",
              flush=True)


if __name__ == "__main__":
    main()
