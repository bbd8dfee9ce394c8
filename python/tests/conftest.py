"""Fixtures shared by the package's tests: the repository's models, the command-line binary
(for the tests that the package's arrays are the CLI's, bit for bit) and a small oscillator
whose answers are known in closed form."""

import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]

# m x'' + c (x' - u') + k (x - u) = 0 with u = 2 mm sin(3t): m = 2 kg, k = 50 N/m
# (omega_n = 5 rad/s), zeta = 0.05.
OSCILLATOR = """\
sulky: 1
name: oscillator
parameters:
  m: 2 [kg]
  k: 50 [N/m]
  zeta: 0.05
  c: 2*zeta*sqrt(k*m)
coordinates:
  x: {unit: m, initial: 0.01}
inputs:
  u: 0.002 [m] * sin(3 [rad/s] * t)
components:
  - {type: mass, coordinate: x, value: m}
  - {type: spring, name: spring, between: [x, u], stiffness: k}
  - {type: damper, name: damper, between: [x, u], coefficient: c}
"""


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def sulky_bin():
    """The `sulky` binary: $SULKY_BIN (required to exist when set, as CI sets it), else the
    repository's release or debug build."""
    given = os.environ.get("SULKY_BIN")
    if given:
        assert pathlib.Path(given).is_file(), f"SULKY_BIN={given} does not exist"
        return given
    for profile in ("release", "debug"):
        path = ROOT / "target" / profile / "sulky"
        if path.is_file():
            return str(path)
    found = shutil.which("sulky")
    if found:
        return found
    pytest.skip("no sulky binary: build it with `cargo build --release` or set SULKY_BIN")


@pytest.fixture(scope="session")
def cli(sulky_bin):
    def run(*args, expect=0):
        done = subprocess.run([sulky_bin, *map(str, args)], capture_output=True, text=True)
        assert done.returncode == expect, done.stderr
        return done

    return run


@pytest.fixture()
def oscillator_file(tmp_path):
    path = tmp_path / "oscillator.yaml"
    path.write_text(OSCILLATOR)
    return path
