#!/usr/bin/env python3
"""NumPy and SciPy references for sulky-signal's tests (crates/signal/tests/data/).

    pip install -r scripts/oracle/requirements.txt
    python3 scripts/oracle/signal_reference.py            # writes golden.json
    python3 scripts/oracle/signal_reference.py --check    # exit 1 (with a diff) if it is out of date
                                                          # (numbers to 1e-12 relative: NumPy's
                                                          # kernels round differently per CPU)
    python3 scripts/oracle/signal_reference.py --inputs   # also writes the recordings (needs openpyxl)

The outputs are committed. They are:

- golden.json: numpy/scipy results the Rust code is checked against: numpy.fft.rfftfreq for
  even and odd N, scipy.signal.get_window("hann", N), scipy.signal.welch with the "spectrum"
  scaling, scipy.signal.lombscargle with default arguments on uneven samples, and
  scipy.interpolate.CubicSpline(bc_type="natural"); with the numpy and scipy versions used.
- recording.csv and recording.xlsx: the same small uneven three-axis recording in g (as a
  logger writes it: times to 0.1 ms, values to 0.1 mg), once as CSV, once as the first sheet
  "accel" of a workbook. The workbook has two more sheets with a defect each, in a table that
  starts at B3 (so that rows and columns in messages are the sheet's own): "text" has the
  text "n/a" at C7, "empty" an empty cell at D6.
"""

import csv
import json
import pathlib
import sys

import numpy as np
import scipy
import scipy.interpolate
import scipy.signal

import reference_file

OUT = pathlib.Path(__file__).resolve().parents[2] / "crates" / "signal" / "tests" / "data"


def uneven_times(rng, n, lo_hz=90.0, hi_hz=102.0):
    dt = rng.uniform(1.0 / hi_hz, 1.0 / lo_hz, size=n - 1)
    return np.concatenate([[0.0], np.cumsum(dt)])


def golden():
    rng = np.random.default_rng(20120501)
    g = {"numpy_version": np.__version__, "scipy_version": scipy.__version__}

    g["rfftfreq"] = [
        {"n": n, "sample_rate_hz": fs, "freq_hz": np.fft.rfftfreq(n, d=1.0 / fs).tolist()}
        for n, fs in [(16, 100.0), (17, 100.0), (9, 3.0)]
    ]

    g["hann"] = [
        {"n": n, "w": scipy.signal.get_window("hann", n).tolist()} for n in (8, 9)
    ]

    # Welch, "spectrum" scaling: the power of a line (A²/2), doubled off DC and Nyquist.
    fs, nperseg = 50.0, 64
    t = np.arange(300) / fs
    y = 0.8 * np.sin(2 * np.pi * 6.3 * t + 0.4) + 0.3 * rng.standard_normal(t.size) + 0.1
    f, p = scipy.signal.welch(
        y, fs=fs, window="hann", nperseg=nperseg, noverlap=nperseg // 2,
        detrend=False, scaling="spectrum", return_onesided=True,
    )
    g["welch"] = {"sample_rate_hz": fs, "segment": nperseg, "y": y.tolist(),
                  "freq_hz": f.tolist(), "power": p.tolist()}

    # Lomb–Scargle on a small uneven set; scipy takes angular frequencies.
    t = np.sort(rng.uniform(0.0, 10.0, size=60))
    y = 1.3 * np.sin(2 * np.pi * 1.7 * t + 0.2) + 0.2 * rng.standard_normal(t.size)
    freqs_hz = np.linspace(0.05, 4.0, 40)
    pgram = scipy.signal.lombscargle(t, y, 2 * np.pi * freqs_hz)
    g["lombscargle"] = {"t": t.tolist(), "y": y.tolist(), "freq_hz": freqs_hz.tolist(),
                        "power": pgram.tolist()}

    # Natural cubic spline through uneven samples.
    x = uneven_times(rng, 20) * 10.0
    y = np.sin(x) + 0.1 * x
    xq = np.linspace(x[0], x[-1], 50)
    yq = scipy.interpolate.CubicSpline(x, y, bc_type="natural")(xq)
    g["spline"] = {"x": x.tolist(), "y": y.tolist(), "xq": xq.tolist(), "yq": yq.tolist()}

    return json.dumps(g, indent=1) + "\n"


def recording():
    import openpyxl  # only to write the inputs, not for --check

    rng = np.random.default_rng(1988)
    n = 500
    t = np.round(uneven_times(rng, n), 4)
    x = 0.05 * np.sin(2 * np.pi * 3.2 * t) + 0.01 * rng.standard_normal(n)
    y = 0.02 * np.sin(2 * np.pi * 6.4 * t + 1.0) + 0.01 * rng.standard_normal(n)
    z = 1.0 + 0.8 * np.sin(2 * np.pi * 3.2 * t + 0.5) + 0.15 * np.sin(2 * np.pi * 6.4 * t) \
        + 0.02 * rng.standard_normal(n)
    rows = [[float(t[i]), round(float(x[i]), 4), round(float(y[i]), 4), round(float(z[i]), 4)]
            for i in range(n)]
    header = ["time", "x", "y", "z"]

    with open(OUT / "recording.csv", "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(header)
        w.writerows([[repr(v) for v in r] for r in rows])

    book = openpyxl.Workbook()
    sheet = book.active
    sheet.title = "accel"
    sheet.append(header)
    for r in rows:
        sheet.append(r)
    for name, (row, col), value in [("text", (7, 3), "n/a"), ("empty", (6, 4), None)]:
        s = book.create_sheet(name)
        for j, h in enumerate(header[:3]):
            s.cell(row=3, column=2 + j, value=h)
        for i, r in enumerate(rows[:20]):
            for j, v in enumerate(r[:3]):
                s.cell(row=4 + i, column=2 + j, value=v)
        s.cell(row=row, column=col).value = value
    book.save(OUT / "recording.xlsx")


def main():
    if "--inputs" in sys.argv:
        sys.argv.remove("--inputs")
        OUT.mkdir(parents=True, exist_ok=True)
        recording()
    return reference_file.run(__doc__.splitlines()[0], OUT / "golden.json", golden,
                              "spectra, windows, Lomb-Scargle and splines",
                              f"NumPy {np.__version__} and SciPy {scipy.__version__}",
                              tolerance=1e-12)


if __name__ == "__main__":
    raise SystemExit(main())
