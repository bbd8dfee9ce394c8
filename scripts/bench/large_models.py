#!/usr/bin/env python3
"""Time and peak memory of `sulky check` on large valid models, which must load in linear time.

Generated models (nothing is read from outside the repository):

- chain-N: N equal masses joined by springs, both ends fixed, written as one family with two
  `for` components (the shape of models/examples/chain-10000.yaml);
- params-N: N parameters, each defined from the one before, on a one-mass model.

`check` loads and validates the file, derives the equations of motion, assembles the sparse
M, C and K and runs the structural checks, so its time is load + derive + assemble. Each model
is checked `--repeat` times (default 1) and the fastest run is reported, with its peak
resident memory from getrusage of the child. Uses the release binary (built first):

    cargo build --release && python3 scripts/bench/large_models.py [--sizes 10000,100000,1000000]
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.path.join(ROOT, "target", "release", "sulky")


def chain(n):
    return (
        "sulky: 1\n"
        f"name: chain-{n}\n"
        f"parameters:\n  N: {n}\n  m: 1 [kg]\n  k: 1000 [N/m]\n"
        "coordinates:\n  x: {count: N, unit: m}\n"
        "components:\n"
        '  - {type: mass, name: bead, for: i in 1..N, coordinate: "x[i]", value: m}\n'
        '  - {type: spring, name: link, for: i in 1..N-1, between: ["x[i]", "x[i+1]"], stiffness: k}\n'
        '  - {type: spring, name: left, between: [0, "x[1]"], stiffness: k}\n'
        '  - {type: spring, name: right, between: ["x[N]", 0], stiffness: k}\n'
    )


def params(n):
    lines = ["sulky: 1", f"name: params-{n}", "parameters:", "  p0: 1 [N/m]"]
    lines += [f"  p{i}: p{i - 1}*1.000001" for i in range(1, n)]
    lines += [
        "coordinates:",
        "  x: {unit: m}",
        "components:",
        '  - {type: mass, coordinate: x, value: "1 [kg]"}',
        f"  - {{type: spring, between: [x, 0], stiffness: p{n - 1}}}",
    ]
    return "\n".join(lines) + "\n"


def check(path):
    """Seconds and peak RSS (MiB) of one `sulky check`, from that child's own rusage."""
    start = time.perf_counter()
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen([BINARY, "check", path], stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(proc.pid, 0)
        seconds = time.perf_counter() - start
        proc.returncode = os.waitstatus_to_exitcode(status)
        if proc.returncode != 0:
            err.seek(0)
            sys.exit(f"sulky check {path} exited {proc.returncode}:\n{err.read().decode()}")
    return seconds, usage.ru_maxrss / 1024  # KiB on Linux


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sizes", default="10000,100000,1000000", help="chain lengths")
    parser.add_argument("--params", default="20000,100000", help="parameter counts")
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args()
    if not os.path.exists(BINARY):
        sys.exit("build the release binary first: cargo build --release")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        jobs = [("params", int(n), params) for n in args.params.split(",") if n]
        jobs += [("chain", int(n), chain) for n in args.sizes.split(",") if n]
        for kind, n, make in sorted(jobs, key=lambda j: j[1]):
            path = os.path.join(tmp, f"{kind}-{n}.yaml")
            with open(path, "w") as f:
                f.write(make(n))
            best = min(check(path) for _ in range(args.repeat))
            rows.append((kind, n, *best))
            print(f"{kind:6} {n:>9,}  check {best[0]:7.2f} s  peak {best[1]:8.0f} MiB", flush=True)
    print()
    print("| model | size | `sulky check` | peak memory |")
    print("|---|---|---|---|")
    for kind, n, seconds, mib in rows:
        what = "coordinates" if kind == "chain" else "parameters"
        print(f"| {kind} | {n:,} {what} | {seconds:.2f} s | {mib:.0f} MiB |")


if __name__ == "__main__":
    main()
