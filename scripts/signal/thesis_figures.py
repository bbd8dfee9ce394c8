#!/usr/bin/env python3
"""Two figures for docs/signal.md ("The thesis, redone"): the thesis's plots, redrawn.

docs/signal-thesis-dft.png
    A 2x2 grid, one panel per plot of the thesis's Appendix E (offset kept or removed, zero
    padded to NFFT = 2^nextpow2(L) or not), on data/recordings/left-arm.csv (z, in g). Each
    panel draws the thesis's curve, 2*abs(Y(1:L)) against f = Fs/2*linspace(0,1,L) with
    Fs = 100 (red), and the same magnitudes at the right frequencies, bin k at k*Fs_mean/N for
    k = 0..N/2 (blue; Fs_mean the recording's real mean rate, N the transform length), with
    the amplitude spectrum of `sulky signal --spectrum` over them (black, thin), the true
    stride line (3.776 Hz, dashed) and the point where the thesis's axis puts the Nyquist bin
    (its "mirror").
docs/signal-thesis-cumtrapz.png
    (a) Appendix D: cumtrapz twice on z in m/s^2 (g = 9.81, offset kept), over the 60 s;
    (b) the displacement by integration in the frequency domain between 1 and 10 Hz (offset
    and trend removed, linear resampling at the median rate, division by (i*2*pi*f)^2),
    computed here and read from `sulky signal --integrate`, over the first 10 s, with the true
    stroke (+-0.1247 m, data/recordings/left-arm.truth.json) dashed.

Inputs: data/recordings/left-arm.csv and left-arm.truth.json, and target/debug/sulky (build
it with `cargo build`); without the binary the sulky curves are left out and a note says so.

    pip install -r scripts/signal/requirements-figures.txt   # numpy, matplotlib
    python3 scripts/signal/thesis_figures.py                 # from the repository root

thesis_method.py does its work inside main() and exposes no function to import, so the
thesis's FFTs and cumtrapz are recomputed below the same way (see its comments).
"""

import json
import math
import pathlib
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent.parent
RECORDING = ROOT / "data" / "recordings" / "left-arm.csv"
TRUTH = ROOT / "data" / "recordings" / "left-arm.truth.json"
SULKY = ROOT / "target" / "debug" / "sulky"
DOCS = ROOT / "docs"

G_THESIS = 9.81        # the thesis's g (Appendix D)
G_STANDARD = 9.80665   # the truth file's and sulky's g
BAND = (1.0, 10.0)     # Hz, as `--band 1..10`


def run_sulky(tmp):
    """The spectrum and the integrated motion from `sulky signal`, or None without the binary."""
    if not SULKY.exists():
        print(f"note: {SULKY} not found: the sulky curves are left out", file=sys.stderr)
        return None
    spectrum, motion = tmp / "spectrum.csv", tmp / "motion.csv"
    cmd = [str(SULKY), "signal", str(RECORDING), "--column", "z", "--scale", "g",
           "--band", f"{BAND[0]:g}..{BAND[1]:g}", "--spectrum", str(spectrum),
           "--integrate", str(motion)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        print(f"note: sulky failed ({done.returncode}): the sulky curves are left out\n"
              f"{done.stderr}", file=sys.stderr)
        return None

    def read(path):
        with open(path) as f:
            header = f.readline().strip().split(",")
        return header, np.loadtxt(path, delimiter=",", skiprows=1)

    return read(spectrum), read(motion)


def dft_figure(t, z, sulky_spectrum, true_f):
    # As thesis_method.py (Appendix E): Fs = 100, NFFT = 2^nextpow2(L), Y = fft(y, n)/L,
    # plot(f, 2*abs(Y(1:L))) with f = Fs/2*linspace(0,1,L).
    fs_assumed = 100.0
    L = len(z)
    nfft = 1 << math.ceil(math.log2(L))
    f_thesis = fs_assumed / 2 * np.linspace(0, 1, L)
    mean_rate = (L - 1) / (t[-1] - t[0])
    cases = [
        ("offset kept", "padded to NFFT", z, nfft),
        ("offset kept", "no padding", z, L),
        ("offset removed", "padded to NFFT", z - z.mean(), nfft),
        ("offset removed", "no padding", z - z.mean(), L),
    ]
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), dpi=100, sharex=True, sharey=True)
    rows = []
    for ax, (offset, padding, y, n) in zip(axes.flat, cases):
        Y = np.fft.fft(y, n) / L
        shown = 2 * np.abs(Y[:L])
        half = n // 2
        k = np.arange(half + 1)
        f_right = k * mean_rate / n
        right = 2 * np.abs(Y[:half + 1])
        # The tallest peak past DC and the offset's leakage, in the first half (as thesis_method.py).
        lo = np.searchsorted(f_thesis, 0.5)
        kp = lo + int(np.argmax(shown[lo:min(L, half)]))
        mirror = f_thesis[half] if half < L else float("nan")
        rows.append((offset, padding, n, f_thesis[kp], shown[kp], f_right[kp], mirror))

        ax.plot(f_thesis, shown, color="tab:red", lw=0.9,
                label=r"thesis: $f = F_s/2\cdot\mathrm{linspace}(0,1,L)$, $F_s$ = 100 Hz")
        ax.plot(f_right, right, color="tab:blue", lw=1.8,
                label=rf"same bins at $k\,F_s/N$, $F_s$ = {mean_rate:.2f} Hz (mean rate)")
        if sulky_spectrum is not None:
            header, data = sulky_spectrum
            ax.plot(data[:, 0], data[:, 1], color="black", lw=0.5,
                    label="sulky signal --spectrum (cubic resampling)")
        ax.axvline(true_f, color="0.3", ls="--", lw=0.8, label=f"true line, {true_f:g} Hz")
        ax.axvline(mirror, color="tab:red", ls=":", lw=1.0)
        ax.annotate(f"thesis's mirror\n(Nyquist bin) at {mirror:.2f} Hz",
                    xy=(mirror, 3.0), xytext=(mirror + 1.5, 4.2), fontsize=8.5,
                    color="tab:red", arrowprops=dict(arrowstyle="->", color="tab:red", lw=0.8))
        ax.annotate(f"{f_thesis[kp]:.2f} Hz on the thesis's axis,\n"
                    f"{f_right[kp]:.2f} Hz at the right place",
                    xy=(f_thesis[kp], shown[kp]), xytext=(9.0, 6.4), fontsize=8.5,
                    arrowprops=dict(arrowstyle="->", color="tab:red", lw=0.8))
        ax.set_title(f"{offset}, {padding} (N = {n}, L = {L})", fontsize=10)
        ax.set_xlim(0, 50)
        ax.set_ylim(0, 8)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=9)
    for ax in axes[1]:
        ax.set_xlabel("frequency (Hz)", fontsize=9.5)
    for ax in axes[:, 0]:
        ax.set_ylabel("amplitude of z (g)", fontsize=9.5)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8.5, frameon=False)
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    out = DOCS / "signal-thesis-dft.png"
    fig.savefig(out)
    plt.close(fig)
    print(f"wrote {out.relative_to(ROOT)}")
    print(f"L = {L}, NFFT = {nfft}, mean rate {mean_rate:.3f} Hz")
    for offset, padding, n, fp, ap, fr, mirror in rows:
        print(f"  {offset}, {padding:15s} N = {n:5d}: peak {fp:.3f} Hz ({ap:.3f} g) on the "
              f"thesis's axis, {fr:.3f} Hz at k*Fs_mean/N; mirror at {mirror:.2f} Hz")


def integrate_fd(t, z_g):
    """Displacement (m) by division by (i*2*pi*f)^2 between BAND, on a uniform resampling."""
    a = z_g * G_STANDARD
    a = a - np.polyval(np.polyfit(t, a, 1), t)          # offset and trend
    fs = 1.0 / np.median(np.diff(t))                     # the median rate
    tu = t[0] + np.arange(int(math.floor((t[-1] - t[0]) * fs + 1e-9)) + 1) / fs
    au = np.interp(tu, t, a)                             # linear; sulky uses a cubic spline
    A = np.fft.rfft(au)
    f = np.fft.rfftfreq(len(au), 1.0 / fs)
    X = np.zeros_like(A)
    keep = (f >= BAND[0]) & (f <= BAND[1])
    X[keep] = A[keep] / -(2 * np.pi * f[keep]) ** 2
    return tu, np.fft.irfft(X, len(au)), fs


def cumtrapz_figure(t, z, sulky_motion, stroke):
    # As thesis_method.py (Appendix D): cumtrapz twice on z*9.81, offset kept.
    v = np.concatenate([[0.0], np.cumsum(np.diff(t) * (z[1:] + z[:-1]) / 2)]) * G_THESIS
    x = np.concatenate([[0.0], np.cumsum(np.diff(t) * (v[1:] + v[:-1]) / 2)])
    tu, xu, fs = integrate_fd(t, z)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 6), dpi=100)
    ax1.plot(t, x / 1000, color="tab:red", lw=1.2, label="cumtrapz(cumtrapz(z·9.81))")
    ax1.plot(t, 0.5 * G_THESIS * (t - t[0]) ** 2 / 1000, color="0.4", ls="--", lw=0.9,
             label=r"$\frac{1}{2} g t^2$: 1 g of gravity alone")
    ax1.annotate(f"{x[-1] / 1000:.1f} km after {t[-1] - t[0]:.0f} s", xy=(t[-1], x[-1] / 1000),
                 xytext=(22, 15.5), fontsize=9.5,
                 arrowprops=dict(arrowstyle="->", color="tab:red", lw=0.8))
    ax1.set_title("(a) the thesis's integration (Appendix D)", fontsize=10.5)
    ax1.set_xlabel("time (s)", fontsize=10)
    ax1.set_ylabel("displacement (km)", fontsize=10)
    ax1.set_xlim(0, t[-1])
    ax1.set_ylim(0, None)
    ax1.legend(fontsize=9, loc="upper left")

    m = tu <= 10
    ax2.plot(tu[m], xu[m], color="tab:blue", lw=2.4, alpha=0.8,
             label=f"here: detrended, resampled at {fs:.3f} Hz, ÷(i2πf)², 1–10 Hz")
    if sulky_motion is not None:
        header, data = sulky_motion
        ti, xi = data[:, header.index("t_s")], data[:, header.index("x_m")]
        mi = ti <= 10
        ax2.plot(ti[mi], xi[mi], color="black", lw=0.6, label="sulky signal --integrate")
        core = (ti > ti[0] + 0.25 * (ti[-1] - ti[0])) & (ti < ti[-1] - 0.25 * (ti[-1] - ti[0]))
        print(f"  sulky x_m: largest |x| {np.abs(xi[core]).max():.4f} m in the middle half, "
              f"{np.abs(xi[ti <= 1]).max():.4f} m in the first second; "
              f"largest difference from the curve here {np.abs(np.interp(ti, tu, xu) - xi).max():.4f} m")
    for i, s in enumerate((stroke, -stroke)):
        ax2.axhline(s, color="0.3", ls="--", lw=0.9,
                    label=f"true stroke ±{stroke:.4f} m" if i == 0 else None)
    ax2.annotate("end effect: the record\nis not periodic", xy=(0.2, 0.19), xytext=(1.2, 0.235),
                 fontsize=9, arrowprops=dict(arrowstyle="->", color="0.3", lw=0.8))
    ax2.set_title("(b) frequency-domain integration of the same z", fontsize=10.5)
    ax2.set_xlabel("time (s)", fontsize=10)
    ax2.set_ylabel("displacement (m)", fontsize=10)
    ax2.set_xlim(0, 10)
    ax2.set_ylim(-0.34, 0.28)
    ax2.legend(fontsize=8.5, loc="lower right")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=9)
    fig.tight_layout()
    out = DOCS / "signal-thesis-cumtrapz.png"
    fig.savefig(out)
    plt.close(fig)
    print(f"wrote {out.relative_to(ROOT)}")
    core = (tu > tu[0] + 0.25 * (tu[-1] - tu[0])) & (tu < tu[-1] - 0.25 * (tu[-1] - tu[0]))
    print(f"  cumtrapz twice: x(end) = {x[-1]:.0f} m; frequency domain here: largest |x| "
          f"{np.abs(xu[core]).max():.4f} m in the middle half (true stroke {stroke:.4f} m)")


def main():
    data = np.loadtxt(RECORDING, delimiter=",", skiprows=1)
    t, z = data[:, 0], data[:, 3]
    truth = json.loads(TRUTH.read_text())
    with tempfile.TemporaryDirectory() as tmp:
        sulky = run_sulky(pathlib.Path(tmp))
    spectrum, motion = sulky if sulky is not None else (None, None)
    dft_figure(t, z, spectrum, truth["fundamental"]["freq_hz"])
    cumtrapz_figure(t, z, motion, truth["displacement_amplitude_m"])


if __name__ == "__main__":
    main()
