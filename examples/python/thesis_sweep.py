"""The thesis's sweep of the rotating-disk model, from the Python package.

The thesis varied the arm's spring k from 10 to 2000 lb/ft (399 values) and, for each k, the
damping c from 0 to critical, 2*sqrt(k*m) (3000 values), and read the smallest steady rotation
amplitude, 0.0025 rad at k = 55 lb/ft, c = 0, as its recommendation. This script runs the same
1,197,000 cases on the thesis's own numbers (models/thesis/disk-newton.yaml) and on consistent
units (models/smart-sulky.yaml), and draws the amplitude over (k, c/c_critical) with the
undamped curve below: the resonance lies inside the grid and the thesis's point is not its
minimum (docs/thesis.md, "What the thesis grid really says").

    pip install ./python matplotlib
    python examples/python/thesis_sweep.py thesis-sweep.png
    python examples/python/thesis_sweep.py --quick --no-plot      # a coarse grid, numbers only
"""

import argparse
import pathlib
import time

import numpy as np

import sulky

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODELS = {
    "thesis units (disk-newton)": (ROOT / "models" / "thesis" / "disk-newton.yaml", ""),
    "consistent units (smart-sulky)": (ROOT / "models" / "smart-sulky.yaml", " [lbf/ft]"),
}


def sweep(path, k_unit, n_k, n_c):
    """The amplitude of theta over the thesis's grid, as arrays shaped (n_k, n_c)."""
    model = sulky.Model.load(path)
    started = time.perf_counter()
    result = model.sweep(
        {
            "k": f"linspace(10{k_unit}, 2000{k_unit}, {n_k})",
            "c": f"linspace(0, 2*sqrt(k*m), {n_c})",
        },
        "amplitude(theta)",
    )
    seconds = time.perf_counter() - started
    shape = (n_k, n_c)
    k = result["k"].reshape(shape)
    c = result["c"].reshape(shape)
    amplitude = result["amplitude(theta)"].reshape(shape)
    m = model.parameter("m")
    return model, k, c / (2 * np.sqrt(k * m)), amplitude, seconds


def summary(name, model, k, zeta, amplitude, seconds):
    lbf_per_ft = 4.4482216152605 / 0.3048
    # disk-newton.yaml has no units: its k is in the thesis's lb/ft as written.
    to_shown = 1.0 if "thesis" in name else 1.0 / lbf_per_ft
    i, j = np.unravel_index(np.nanargmin(amplitude), amplitude.shape)
    undamped = amplitude[:, 0]
    r = int(np.nanargmax(undamped))
    at_55 = np.interp(55.0, k[:, 0] * to_shown, undamped)
    print(f"{name}: {amplitude.size} cases in {seconds:.2f} s")
    print(f"  minimum {amplitude[i, j]:.3g} rad at k = {k[i, j] * to_shown:.4g} lb/ft, c/c_crit = {zeta[i, j]:.3g}")
    print(f"  undamped resonance near k = {k[r, 0] * to_shown:.4g} lb/ft ({undamped[r]:.3g} rad)")
    print(f"  undamped at k = 55 lb/ft: {at_55:.3g} rad (the thesis read 0.0025 rad)")


def plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    fig, axes = plt.subplots(2, len(results), figsize=(6 * len(results), 7.5), height_ratios=[3, 2])
    for col, (name, (model, k, zeta, amplitude, _)) in enumerate(results.items()):
        lbf_per_ft = 4.4482216152605 / 0.3048
        shown = k if "thesis" in name else k / lbf_per_ft
        top, bottom = axes[0, col], axes[1, col]
        mesh = top.pcolormesh(shown[:, 0], zeta[0, :], amplitude.T, norm=LogNorm(), shading="auto", cmap="viridis")
        fig.colorbar(mesh, ax=top, label="steady amplitude of θ [rad]")
        top.set_title(name)
        top.set_ylabel("c / c_critical")
        top.plot([55], [0], "r*", markersize=12, clip_on=False, label="thesis's choice, k = 55, c = 0")
        top.legend(loc="upper right", fontsize=8)
        bottom.semilogy(shown[:, 0], amplitude[:, 0], label="c = 0")
        bottom.semilogy(shown[:, -1], amplitude[:, -1], label="c = critical")
        bottom.axvline(55, color="r", lw=0.8, ls="--")
        bottom.axhline(0.0025, color="gray", lw=0.8, ls=":", label="thesis's 0.0025 rad")
        bottom.set_xlabel("k [lb/ft]" if "thesis" in name else "k [lbf/ft]")
        bottom.set_ylabel("amplitude [rad]")
        bottom.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("output", nargs="?", default="thesis-sweep.png", help="the figure (PNG)")
    parser.add_argument("--quick", action="store_true", help="40 x 30 cases instead of 399 x 3000")
    parser.add_argument("--no-plot", action="store_true", help="print the numbers only")
    args = parser.parse_args()
    n_k, n_c = (40, 30) if args.quick else (399, 3000)
    results = {}
    for name, (path, k_unit) in MODELS.items():
        results[name] = sweep(path, k_unit, n_k, n_c)
        summary(name, *results[name])
    if not args.no_plot:
        plot(results, args.output)


if __name__ == "__main__":
    main()
