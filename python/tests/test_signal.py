"""sulky.signal.analyse against a recording made here with a known sine, and against the
command line's JSON report."""

import json

import numpy as np
import pytest

import sulky

G = 9.80665


@pytest.fixture()
def recording(tmp_path):
    """z in g: 0.3 g at 3.7 Hz on an offset, sampled at an uneven 90-102 Hz for 20 s."""
    rng = np.random.default_rng(7)
    t = np.cumsum(rng.uniform(1 / 102, 1 / 90, size=1900))
    z = 0.05 + 0.3 * np.sin(2 * np.pi * 3.7 * t + 0.4)
    path = tmp_path / "arm.csv"
    with open(path, "w") as f:
        f.write("time,z_g\n")
        for ti, zi in zip(t, z):
            f.write(f"{float(ti)!r},{float(zi)!r}\n")
    return path


def test_the_fundamental_is_found_and_its_displacement_given(recording):
    report = sulky.signal.analyse(recording, column="z_g", scale="g", band=(1.0, 10.0))
    z = report["columns"]["z_g"]
    assert z["fundamental"]["freq_hz"] == pytest.approx(3.7, rel=1e-6)
    assert z["fundamental"]["amplitude"] == pytest.approx(0.3, rel=1e-6)
    # The offset and rms are the samples' mean and the rms about it.
    samples = np.loadtxt(recording, delimiter=",", skiprows=1)[:, 1]
    assert z["offset"] == pytest.approx(np.mean(samples), rel=1e-12)
    assert z["rms"] == pytest.approx(np.std(samples), rel=1e-12)
    amplitude_si = 0.3 * G
    assert z["displacement_amplitude_m"] == pytest.approx(amplitude_si / (2 * np.pi * 3.7) ** 2, rel=1e-5)
    assert not report["uniform"]


def test_the_report_is_the_command_lines(recording, cli):
    out = cli("signal", recording, "--column", "z_g", "--scale", "g", "--band", "1..10", "--format", "json").stdout
    ours = sulky.signal.analyse(recording, column="z_g", scale="g", band=(1.0, 10.0))
    assert ours == json.loads(out)


def test_faults_name_the_row_and_settings_are_value_errors(tmp_path, recording):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,z\n0,1\n0.01,x\n")
    with pytest.raises(sulky.SignalError, match="row 3|line 3"):
        sulky.signal.analyse(bad)
    with pytest.raises(ValueError, match="scale"):
        sulky.signal.analyse(recording, scale="furlongs")
    with pytest.raises(ValueError, match="band"):
        sulky.signal.analyse(recording, band=(5.0, 1.0))
    with pytest.raises(sulky.SignalError, match="no-such.csv"):
        sulky.signal.analyse(tmp_path / "no-such.csv")
