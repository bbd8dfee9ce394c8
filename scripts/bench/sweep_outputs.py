#!/usr/bin/env python3
"""The whole `sulky sweep` command on the thesis amplitude grid, written in each format.

For each run it reads the command's own `compute_s` and `write_s` (`--format json`) and times
the whole process from outside, then reports each format's ranges, medians and the ratio of the
whole process to its computing (the target for the binary formats: under 5).

    cargo build --release && python3 scripts/bench/sweep_outputs.py
    python3 scripts/bench/sweep_outputs.py --formats parquet npy --runs 10 --fresh

`--sulky` may name several binaries (comma-separated); their runs alternate, so that a noisy
machine treats them alike. `--fresh` removes the output before each run, so that no run pays for
the file system freeing a previous one (which `rename` over it does).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SWEEP = [
    "sweep",
    os.path.join(ROOT, "models/thesis/disk-newton.yaml"),
    "--vary",
    "k=linspace(10,2000,399)",
    "--vary",
    "c=linspace(0, 2*sqrt(k*m), 3000)",
    "--metric",
    "amplitude(theta)",
    "--format",
    "json",
]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sulky", default=os.path.join(ROOT, "target/release/sulky"))
    parser.add_argument("--formats", nargs="+", default=["csv", "npy", "npz", "mat", "parquet"])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--fresh", action="store_true")
    args = parser.parse_args()
    binaries = args.sulky.split(",")
    with tempfile.TemporaryDirectory(prefix="sulky-sweep-outputs-") as out:
        for ext in args.formats:
            runs = {b: [] for b in binaries}
            for _ in range(args.runs):
                for i, b in enumerate(binaries):
                    path = os.path.join(out, f"sweep{i}.{ext}")
                    if args.fresh and os.path.exists(path):
                        os.remove(path)
                    start = time.perf_counter()
                    p = subprocess.run([b, *SWEEP, "-o", path], capture_output=True, text=True)
                    whole = time.perf_counter() - start
                    if p.returncode != 0:
                        sys.exit(f"{b} failed:\n{p.stderr}")
                    report = json.loads(p.stdout)
                    runs[b].append((report["compute_s"], report["write_s"], whole))
            for b, v in runs.items():
                compute, write, whole = ([r[i] for r in v] for i in range(3))
                ratio = [r[2] / r[0] for r in v]

                def span(x):
                    return f"{min(x):.3f}-{max(x):.3f} s (median {statistics.median(x):.3f})"

                print(
                    f"{ext}{' (fresh)' if args.fresh else ''} {b}: compute {span(compute)}, "
                    f"write {span(write)}, whole {span(whole)}; whole/compute "
                    f"{min(ratio):.1f}-{max(ratio):.1f}, median {statistics.median(ratio):.1f}"
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())
