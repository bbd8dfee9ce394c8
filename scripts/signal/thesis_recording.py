#!/usr/bin/env python3
"""A synthetic sulky-arm accelerometer recording like the thesis's, with its known truth.

The thesis logged an ADXL345 on the left arm of a sulky with an Arduino: columns time (s) and
x, y, z in g, sampled at an erratic 90-102 Hz. Its model's excitation came from a gait line of
230.23 ft/s^2 at 3.776 Hz. This script writes a recording with that line in z, on top of
gravity (1 g), a second harmonic, noise, a slowly drifting bias, and the sensor's 3.9 mg
resolution (ADXL345 full-resolution mode), sampled at intervals uniform in [1/102, 1/90] s.
Pure Python (no numpy), seeded, so the file is reproducible anywhere.

    python3 scripts/signal/thesis_recording.py            # writes data/recordings/left-arm.*

Writes `left-arm.csv` (time,x,y,z) and `left-arm.truth.json` (what an analysis must find).
"""

import json
import math
import os
import random

G = 9.80665          # standard gravity, m/s^2 (exact, CGPM 1901)
FT = 0.3048          # metre per foot (exact)
LSB_G = 0.0039       # ADXL345 full-resolution scale factor, g per count (datasheet: 3.9 mg/LSB)

DURATION_S = 60.0
F_GAIT_HZ = 3.776
A_GAIT_FT_S2 = 230.23
PHASE_RAD = 0.7
A_HARMONIC_G = 0.9   # second harmonic of the gait line in z
PHASE_HARMONIC_RAD = -1.1
NOISE_G = 0.05       # white noise, standard deviation
DRIFT_G = 0.03       # bias drift over the recording (linear) ...
WANDER_G = 0.02      # ... plus a slow wander at 0.05 Hz
SEED = 2026


def quantise(g):
    return round(g / LSB_G) * LSB_G


def main():
    rng = random.Random(SEED)
    a_gait_g = A_GAIT_FT_S2 * FT / G
    here = os.path.dirname(os.path.abspath(__file__))
    out = os.path.join(here, "..", "..", "data", "recordings")
    os.makedirs(out, exist_ok=True)
    t = 0.0
    rows = []
    while t <= DURATION_S:
        w = 2 * math.pi * F_GAIT_HZ * t
        bias = DRIFT_G * t / DURATION_S + WANDER_G * math.sin(2 * math.pi * 0.05 * t)
        z = (1.0 + a_gait_g * math.sin(w + PHASE_RAD)
             + A_HARMONIC_G * math.sin(2 * w + PHASE_HARMONIC_RAD)
             + bias + rng.gauss(0.0, NOISE_G))
        x = 0.35 * math.sin(w + 1.9) + 0.5 * bias + rng.gauss(0.0, NOISE_G)
        y = 0.12 * math.sin(0.5 * w) + rng.gauss(0.0, NOISE_G)
        rows.append((t, quantise(x), quantise(y), quantise(z)))
        t += rng.uniform(1 / 102, 1 / 90)
    with open(os.path.join(out, "left-arm.csv"), "w", newline="\n") as f:
        f.write("time,x,y,z\n")
        for t, x, y, z in rows:
            f.write(f"{t:.4f},{x:.4f},{y:.4f},{z:.4f}\n")
    omega = 2 * math.pi * F_GAIT_HZ
    truth = {
        "file": "left-arm.csv",
        "samples": len(rows),
        "column": "z",
        "unit": "g",
        "fundamental": {
            "freq_hz": F_GAIT_HZ,
            "amplitude_g": a_gait_g,
            "amplitude_m_s2": A_GAIT_FT_S2 * FT,
            "amplitude_ft_s2": A_GAIT_FT_S2,
            "phase_rad": PHASE_RAD,
            "convention": "a*sin(2*pi*f*t + phase)",
        },
        "harmonic": {"freq_hz": 2 * F_GAIT_HZ, "amplitude_g": A_HARMONIC_G},
        "offset_g": 1.0,
        "noise_g": NOISE_G,
        "quantum_g": LSB_G,
        "displacement_amplitude_m": A_GAIT_FT_S2 * FT / omega**2,
        "displacement_amplitude_ft": A_GAIT_FT_S2 / omega**2,
        "sampling": "intervals uniform in [1/102, 1/90] s",
        "seed": SEED,
    }
    with open(os.path.join(out, "left-arm.truth.json"), "w") as f:
        json.dump(truth, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
