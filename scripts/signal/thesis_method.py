#!/usr/bin/env python3
"""The thesis's signal processing (Appendices D and E), redone in NumPy on a recording.

Reads a CSV of time and accelerations in g (data/recordings/left-arm.csv by default), then
does what the thesis's MATLAB did, line for line, and prints what its plots would show:

- Appendix E: `Fs = 100`, `L = length(data)`, `NFFT = 2^nextpow2(L)`, four FFTs (with and
  without the offset, with and without zero padding to NFFT), plotted against
  `f = Fs/2*linspace(0,1,L)`: the tallest peak each plot shows, where the plot puts the
  mirror image (the Nyquist bin), and where the peak really is (bin k at k*Fs/N, with the
  recording's real mean rate).
- Appendix D: `cumtrapz` twice on z in m/s^2 (g = 9.81, as the thesis took it): the
  displacement at the end of the record.

    pip install numpy   # (scripts/oracle/requirements.txt pins it)
    python3 scripts/signal/thesis_method.py [RECORDING.csv]
"""

import math
import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
DEFAULT = HERE.parent.parent / "data" / "recordings" / "left-arm.csv"


def main():
    path = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    t, z = data[:, 0], data[:, 3]
    fs_assumed = 100.0
    L = len(z)
    nfft = 1 << math.ceil(math.log2(L))
    f_thesis = fs_assumed / 2 * np.linspace(0, 1, L)
    mean_rate = (L - 1) / (t[-1] - t[0])
    print(f"{path.name}: L = {L} samples, NFFT = {nfft}, mean rate {mean_rate:.3f} Hz "
          f"(the thesis assumed Fs = {fs_assumed:g} Hz)")
    centred = z - z.mean()
    cases = [
        ("offset kept, padded to NFFT", z, nfft),
        ("offset kept, no padding", z, L),
        ("offset removed, padded to NFFT", centred, nfft),
        ("offset removed, no padding", centred, L),
    ]
    print("plot                            | peak on the thesis's axis | mirror on its axis "
          "| the same peak at k*Fs/N (assumed 100 Hz) | at k*Fs/N (real mean rate)")
    for name, y, n in cases:
        Y = np.fft.fft(y, n) / L
        shown = 2 * np.abs(Y[:L])          # plot(f, 2*abs(Y(1:L)))
        lo = np.searchsorted(f_thesis, 0.5)  # past DC and the offset's leakage
        half = min(L, n // 2)               # the first half: the mirror comes after
        k = lo + int(np.argmax(shown[lo:half]))
        mirror = f_thesis[n // 2] if n // 2 < L else float("nan")
        print(f"{name:31s} | {f_thesis[k]:9.3f} Hz, {shown[k]:.3f} g    | {mirror:8.2f} Hz        "
              f"| {k * fs_assumed / n:9.3f} Hz                              "
              f"| {k * mean_rate / n:7.3f} Hz")
    g = 9.81
    v = np.concatenate([[0.0], np.cumsum(np.diff(t) * (z[1:] + z[:-1]) / 2)]) * g
    x = np.concatenate([[0.0], np.cumsum(np.diff(t) * (v[1:] + v[:-1]) / 2)])
    print(f"cumtrapz twice (Appendix D): v(end) = {v[-1]:.1f} m/s, x(end) = {x[-1]:.0f} m "
          f"after {t[-1] - t[0]:.1f} s")


if __name__ == "__main__":
    main()
