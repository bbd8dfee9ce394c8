"""sulky.Model against closed forms, SciPy as an outside reference, and the command line."""

import csv
import io
import json
import threading
import time
import _thread

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

import sulky
from conftest import OSCILLATOR


def oscillator():
    return sulky.Model.from_yaml(OSCILLATOR, name="oscillator.yaml")


def response(m, c, k, w):
    """X/U for the base motion u: (k + iwc) / (k - w^2 m + iwc)."""
    return (k + 1j * w * c) / (k - w * w * m + 1j * w * c)


def read_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    number = lambda text: float(text) if text else np.nan
    return {name: np.array([number(r[i]) for r in body]) for i, name in enumerate(header)}


# --- the model and its parameters ------------------------------------------------------------


def test_a_model_names_its_parts_and_parameters():
    m = oscillator()
    assert m.name == "oscillator"
    assert m.coordinates == ["x"]
    assert m.inputs == ["u"]
    assert list(m.parameters) == ["m", "k", "zeta", "c"]
    assert m.parameter("c") == pytest.approx(2 * 0.05 * np.sqrt(100.0), rel=1e-15)
    with pytest.raises(KeyError, match="`kk` is not a parameter; the parameters are m, k, zeta, c"):
        m.parameter("kk")
    assert "x" in m.equations()[0]
    assert repr(m) == 'Model(name="oscillator", coordinates=["x"])'


def test_with_parameter_returns_a_new_model_and_derived_parameters_follow():
    m = oscillator()
    stiffer = m.with_parameter("k", 200.0)
    assert m.parameter("k") == 50.0  # unchanged
    assert stiffer.parameter("k") == 200.0
    assert stiffer.parameter("c") == pytest.approx(2 * 0.05 * np.sqrt(400.0), rel=1e-15)
    both = m.with_parameters({"k": 200.0, "m": 8.0})
    assert both.parameter("c") == pytest.approx(2 * 0.05 * 40.0, rel=1e-15)
    with pytest.raises(ValueError, match="kk"):
        m.with_parameter("kk", 1.0)
    with pytest.raises(ValueError):
        m.with_parameter("k", float("nan"))
    with pytest.raises(TypeError, match="must be a number"):
        m.with_parameters({"k": "stiff"})


def test_load_reads_a_file_and_from_yaml_names_its_text(root, oscillator_file):
    a = sulky.Model.load(oscillator_file)
    b = sulky.Model.load(str(root / "models" / "smart-sulky.yaml"))
    assert a.coordinates == ["x"]
    assert b.coordinates == ["theta", "x2"]


# --- errors ----------------------------------------------------------------------------------


def test_a_bad_model_raises_model_error_with_its_location():
    text = OSCILLATOR.replace("value: m}", "value: mass}")
    with pytest.raises(sulky.ModelError) as caught:
        sulky.Model.from_yaml(text, name="bad.yaml")
    e = caught.value
    assert isinstance(e, sulky.SulkyError)
    assert e.file == "bad.yaml"
    line = text.splitlines().index("  - {type: mass, coordinate: x, value: mass}") + 1
    assert e.line == line
    assert e.column == text.splitlines()[line - 1].index("mass}") + 1
    assert "mass" in e.message
    assert e.diagnostics[0]["line"] == line
    assert "bad.yaml:" in str(e)  # the full report, as the command line prints it


def test_a_file_that_is_not_there_is_a_model_error(tmp_path):
    with pytest.raises(sulky.ModelError, match="no-such.yaml"):
        sulky.Model.load(tmp_path / "no-such.yaml")


def test_a_yaml_syntax_error_is_located():
    with pytest.raises(sulky.ModelError) as caught:
        sulky.Model.from_yaml("sulky: 1\nname: [unclosed\n", name="syntax.yaml")
    assert caught.value.line is not None and caught.value.column is not None


def test_bad_arguments_are_value_errors_and_solver_failures_solver_errors():
    m = oscillator()
    with pytest.raises(ValueError, match="unknown method `rk5`"):
        m.simulate(1.0, method="rk5")
    with pytest.raises(ValueError, match="no end time"):
        m.simulate()
    with pytest.raises(ValueError, match="end time"):
        m.simulate(-1.0)
    with pytest.raises(ValueError, match="finite and not negative"):
        m.frf("u", "x", [1.0, -2.0])
    with pytest.raises(sulky.SulkyError):
        m.frf("nope", "x", [1.0])
    with pytest.raises(ValueError):
        m.sweep({"k": [1.0]}, "amplitude(")
    with pytest.raises(TypeError, match="must be SI values"):
        m.sweep({"k": object()}, "amplitude(x)")
    with pytest.raises(sulky.SolverError):
        m.simulate(10.0, method="dopri5", max_steps=3)


# --- matrices and modes ----------------------------------------------------------------------


def test_matrices_are_the_closed_form():
    mck = oscillator().matrices()
    c = 2 * 0.05 * np.sqrt(100.0)
    assert mck.coordinates == ["x"]
    np.testing.assert_array_equal(mck.m, [[2.0]])
    np.testing.assert_array_equal(mck.k, [[50.0]])
    np.testing.assert_allclose(mck.c, [[c]], rtol=1e-15)
    assert mck.linearised_at is None


def test_modes_agree_with_scipy_eig_of_the_matrices(root):
    for model in (oscillator(), sulky.Model.load(root / "models" / "examples" / "quarter-car.yaml")):
        mck = model.matrices()
        n = len(mck.coordinates)
        # The first-order form z' = A z, z = (q, q'), solved by SciPy.
        minv = np.linalg.inv(mck.m)
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ mck.k, -minv @ mck.c]])
        reference = np.sort_complex(scipy.linalg.eigvals(a))
        modes = model.modes()
        ours = np.sort_complex(modes.eigenvalues)
        np.testing.assert_allclose(ours, reference, rtol=1e-9, atol=1e-9)
        assert modes.stable
        # freq_hz and damping_ratio of the oscillating modes are |λ|/2π and −Re λ/|λ|.
        upper = reference[reference.imag > 0]
        upper = upper[np.argsort(np.abs(upper))]
        np.testing.assert_allclose(modes.freq_hz, np.abs(upper) / (2 * np.pi), rtol=1e-9)
        np.testing.assert_allclose(modes.damping_ratio, -upper.real / np.abs(upper), rtol=1e-7, atol=1e-12)
        assert modes.shapes.shape == (n, len(modes.freq_hz))
        # Each shape is an eigenvector: (K − ω²M + iωC)φ = 0 at λ = iω·...: (λ²M + λC + K)φ = 0.
        for j, lam in enumerate(upper):
            phi = modes.shapes[:, j]
            residual = (lam**2 * mck.m + lam * mck.c + mck.k) @ phi
            scale = np.abs(lam**2) * np.abs(mck.m).max() + np.abs(mck.k).max()
            assert np.abs(residual).max() <= 1e-8 * scale


def test_an_undamped_rigid_body_mode_is_diagnosed(root):
    modes = sulky.Model.load(root / "models" / "smart-sulky.yaml").modes()
    assert [m["class"] for m in modes.modes] == ["rigid-body", "undamped"]
    assert modes.diagnosis[0]["severity"] == "warning"
    assert "`x2` has no restoring force" in modes.diagnosis[0]["message"]
    assert "x2" in modes.diagnosis[0]["coordinates"]
    assert "Diagnosis:" in str(modes)


# --- simulation ------------------------------------------------------------------------------


def test_simulate_agrees_with_scipy_solve_ivp_on_the_matrices():
    model = oscillator()
    mck = model.matrices()
    m, c, k = mck.m[0, 0], mck.c[0, 0], mck.k[0, 0]

    def rhs(t, z):
        u, du = 0.002 * np.sin(3 * t), 0.006 * np.cos(3 * t)
        return [z[1], (-c * (z[1] - du) - k * (z[0] - u)) / m]

    sim = model.simulate(5.0, output_step=0.01, method="dopri5", rtol=1e-10, atol=1e-13)
    reference = scipy.integrate.solve_ivp(
        rhs, (0.0, 5.0), [0.01, 0.0], t_eval=sim.time, rtol=1e-12, atol=1e-15, method="DOP853"
    )
    np.testing.assert_allclose(sim["x"], reference.y[0], rtol=0, atol=1e-10)
    np.testing.assert_allclose(sim["x'"], reference.y[1], rtol=0, atol=1e-9)
    assert sim.method == "dopri5"
    assert sim.stats["steps"] > 0
    assert len(sim) == 501
    assert sim.time[-1] == 5.0


def test_simulate_is_the_command_lines_output_to_the_last_bit(root, cli, tmp_path):
    path = root / "models" / "smart-sulky.yaml"
    model = sulky.Model.load(path)
    for method in ("auto", "dopri5", "newmark"):
        extra = ["--dt", "0.001"] if method == "newmark" else []
        out = cli("simulate", path, "--t-end", 2, "--output-step", 0.01, "--method", method, *extra).stdout
        expected = read_csv(out)
        sim = model.simulate(2.0, output_step=0.01, method=method, dt=0.001 if extra else None)
        np.testing.assert_array_equal(sim.time, expected["t"])
        for name in sim.columns:
            np.testing.assert_array_equal(sim[name], expected[name], err_msg=f"{method}: {name}")


def test_a_simulation_follows_a_changed_parameter():
    a = oscillator().simulate(2.0, output_step=0.5, method="exact")
    b = oscillator().with_parameter("k", 200.0).simulate(2.0, output_step=0.5, method="exact")
    assert not np.array_equal(a["x"], b["x"])
    fresh = sulky.Model.from_yaml(OSCILLATOR.replace("k: 50 [N/m]", "k: 200 [N/m]"))
    np.testing.assert_array_equal(b["x"], fresh.simulate(2.0, output_step=0.5, method="exact")["x"])


def test_to_pandas_gives_a_data_frame():
    pandas = pytest.importorskip("pandas")
    frame = oscillator().simulate(1.0, output_step=0.25).to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == ["t", "x", "x'"]
    assert len(frame) == 5


def test_the_interpreter_is_released_while_the_engine_works(root):
    model = sulky.Model.load(root / "models" / "smart-sulky.yaml")
    # A sweep long enough to tell on a fast build and a slow one: grown until it lasts.
    for cases in (1000, 8000, 64000):
        ks = np.linspace(200.0, 2000.0, cases)
        worker = threading.Thread(
            target=lambda: model.sweep({"k": ks}, "peak(abs(theta))", t_end=20.0, method="dopri5", jobs=1)
        )
        counted = 0
        started = time.monotonic()
        worker.start()
        while worker.is_alive():
            counted += 1
            time.sleep(0.001)
        worker.join()
        elapsed = time.monotonic() - started
        if elapsed > 0.3:
            break
    # Held, the main thread would wait for the whole sweep at its first sleep; released, it
    # wakes about every millisecond.
    assert counted > 0.1 * elapsed / 0.001, (counted, elapsed)


# --- frequency response, sweeps, comparison, optimisation ----------------------------------


def test_frf_is_the_closed_form():
    w = np.linspace(0.0, 20.0, 81)
    h = oscillator().frf("u", "x", w)
    c = 2 * 0.05 * np.sqrt(100.0)
    np.testing.assert_allclose(h, response(2.0, c, 50.0, w), rtol=1e-12)
    assert h.dtype == np.complex128


def test_sweeps_take_si_values_or_the_command_lines_ranges():
    model = oscillator()
    ks = np.array([40.0, 50.0, 60.0])
    by_values = model.sweep({"k": ks}, "amplitude(x)")
    by_text = model.sweep({"k": "[40, 50, 60]"}, ["amplitude(x)"])
    np.testing.assert_array_equal(by_values["k"], ks)
    np.testing.assert_array_equal(by_values["amplitude(x)"], by_text["amplitude(x)"])
    assert by_text.notes == ["k: numbers without a unit are read in [N/m], the unit the model writes `k` in"]
    c = 2 * 0.05 * np.sqrt(ks * 2.0)
    np.testing.assert_allclose(by_values["amplitude(x)"], 0.002 * np.abs(response(2.0, c, ks, 3.0)), rtol=1e-9)
    grid = model.sweep({"k": ks, "m": [1.0, 2.0]}, "amplitude(x)")
    assert len(grid) == 6
    np.testing.assert_array_equal(grid["m"], [1.0, 2.0] * 3)
    assert grid.errors == []
    frame = grid.to_pandas()
    assert list(frame.columns) == ["k", "m", "amplitude(x)"]
    with pytest.raises(KeyError, match="the columns are k, m, amplitude"):
        grid["nope"]


def test_a_sweep_is_the_command_lines_output_to_the_last_bit(root, cli):
    path = root / "models" / "smart-sulky.yaml"
    out = cli(
        "sweep", path, "--vary", "k=linspace(200, 2000, 37)", "--metric", "amplitude(theta)",
        "--metric", "peak(abs(theta))", "--t-end", 5,
    ).stdout
    expected = read_csv(out)
    sweep = sulky.Model.load(path).sweep(
        {"k": "linspace(200, 2000, 37)"}, ["amplitude(theta)", "peak(abs(theta))"], t_end=5.0
    )
    for name in ("k", "amplitude(theta)", "peak(abs(theta))"):
        np.testing.assert_array_equal(sweep[name], expected[name], err_msg=name)


def test_ctrl_c_interrupts_a_sweep(root):
    model = sulky.Model.load(root / "models" / "smart-sulky.yaml")
    ks = np.linspace(200.0, 2000.0, 1_000_000)
    timer = threading.Timer(0.5, _thread.interrupt_main)
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        model.sweep({"k": ks}, "peak(abs(theta))", t_end=10.0, method="dopri5")
    elapsed = time.monotonic() - started
    timer.cancel()
    # The whole sweep would take minutes; it stops at the next block (about half a second).
    assert elapsed < 20.0, elapsed


def test_compare_names_what_differs():
    a = oscillator()
    newton = sulky.Model.from_yaml(
        OSCILLATOR.split("components:")[0] + "equations:\n  x: m*x'' = -c*(x' - u') - k*(x - u)\n"
    )
    same = a.compare(newton)
    assert same.equivalent and bool(same)
    assert same.differences == []
    other = a.compare(a.with_parameter("k", 60.0))
    assert not other.equivalent
    variables = {d["variable"] for d in other.differences}
    assert "x" in variables


def test_minimize_finds_the_bound_where_the_amplitude_is_least():
    best = oscillator().minimize({"k": "100..1000"}, "amplitude(x)")
    assert best.best["k"] == pytest.approx(1000.0, rel=1e-6)
    assert best.sides == ["upper"]
    c = 2 * 0.05 * np.sqrt(2000.0)
    assert best.value == pytest.approx(0.002 * abs(response(2.0, c, 1000.0, 3.0)), rel=1e-6)


def test_minimize_takes_si_bounds_where_the_file_writes_another_unit(root):
    # smart-sulky writes k in lbf/ft; (low, high) are N/m, and the best k lies inside them.
    model = sulky.Model.load(root / "models" / "smart-sulky.yaml")
    best = model.minimize({"k": (1000.0, 3000.0)}, "amplitude(theta)")
    assert 1000.0 <= best.best["k"] <= 3000.0
    as_text = model.minimize({"k": "1000 [N/m]..3000 [N/m]"}, "amplitude(theta)")
    assert best.best["k"] == pytest.approx(as_text.best["k"], rel=1e-12)


def test_the_equilibrium_of_a_hanging_mass():
    # m g = k x: a 2 kg mass on a 50 N/m spring hangs 0.392 m below where the spring is free.
    text = """\
sulky: 1
parameters:
  m: 2 [kg]
  k: 50 [N/m]
coordinates:
  x: {unit: m}
components:
  - {type: mass, coordinate: x, value: m}
  - {type: spring, between: [x, 0], stiffness: k}
  - {type: force, at: x, value: "-m*9.80665 [m/s^2]"}
"""
    eq = sulky.Model.from_yaml(text).equilibrium()
    assert eq["positions"]["x"] == pytest.approx(-2 * 9.80665 / 50, rel=1e-12)
    assert eq["stiff"] and eq["free"] == []


def test_a_planar_tree_rests_on_a_tyre_holding_its_weight(root):
    # The linked quarter-car: a chassis on a vertical slider, an arm hinged to it carrying the
    # wheel. The slider pushes only sideways, so at rest the tyre (kt·(hub height − r)) holds
    # the whole weight: kt·(zs + la·sin(phi)) = −(ms + ma + mu)·g, and the arm rests level.
    m = sulky.Model.load(root / "models" / "examples" / "quarter-car-link.yaml")
    assert m.coordinates == ["zs", "phi"]
    q = m.equilibrium()["positions"]
    kt, la, weight = 180000.0, 0.45, 348 * 9.80665
    assert kt * (q["zs"] + la * np.sin(q["phi"])) == pytest.approx(-weight, rel=1e-9)
    assert abs(q["phi"]) < 1e-3
    modes = m.modes()
    assert modes.stable and len(modes.freq_hz) == 2


# --- hostile input: every refusal an exception, never a crash --------------------------------


@pytest.mark.parametrize(
    "call, error, words",
    [
        (lambda m: m.simulate(float("inf")), ValueError, "end time"),
        (lambda m: m.simulate(1.0, output_step=0.0), ValueError, "output"),
        (lambda m: m.simulate(1.0, rtol=-1.0), ValueError, "tolerance"),
        (lambda m: m.simulate(1.0, method="rk4"), ValueError, r"dt: rk4 is a fixed-step method: it needs a step \(give dt=H, in s\)"),
        (lambda m: m.simulate(1.0, method="rk4", dt=float("nan")), ValueError, "step"),
        (lambda m: m.frf("u", "x", [float("nan")]), ValueError, "finite"),
        (lambda m: m.frf("u", "x", np.ones((2, 2))), TypeError, ""),
        (lambda m: m.sweep({}, "amplitude(x)"), ValueError, "vary names no parameter"),
        (lambda m: m.sweep({"kk": [1.0]}, "amplitude(x)"), ValueError, "`kk` is not a parameter"),
        (lambda m: m.sweep({"k": [1.0, float("inf")]}, "amplitude(x)"), ValueError, "finite"),
        (lambda m: m.sweep({"k": np.ones(10_000), "m": np.ones(10_000)}, "amplitude(x)"), ValueError, "more than"),
        (lambda m: m.sweep({"k": "linspace(1, 2"}, "amplitude(x)"), ValueError, "linspace"),
        (lambda m: m.sweep({"k": [1.0]}, "peak(abs(x))"), ValueError, "no end time"),
        (lambda m: m.sweep({"k": [1.0]}, 7), TypeError, "metric"),
        (lambda m: m.minimize({"k": [1, 2, 3]}, "amplitude(x)"), TypeError, "'20..80'"),
        (lambda m: m.minimize({"k": (1.0, 2.0), "m": "1..2"}, "amplitude(x)"), TypeError, "not both"),
        (lambda m: m.minimize({"k": (float("nan"), 2.0)}, "amplitude(x)"), ValueError, "finite"),
        (lambda m: m.with_initial({"nope": 1.0}), ValueError, "not a coordinate"),
        (lambda m: m.with_initial({"x": "high"}), TypeError, "initial state"),
        (lambda m: m.with_initial({"x": float("nan")}), ValueError, "finite"),
    ],
)
def test_bad_requests_raise_and_leave_the_model_usable(call, error, words):
    m = oscillator()
    with pytest.raises(error, match=words or None):
        call(m)
    assert m.simulate(0.1, output_step=0.05)["x"][0] == 0.01


def test_files_that_are_not_models_are_model_errors(tmp_path):
    with pytest.raises(sulky.ModelError):
        sulky.Model.load(tmp_path)  # a folder
    with pytest.raises(sulky.ModelError):
        sulky.Model.from_yaml("")
    with pytest.raises(sulky.ModelError):
        sulky.Model.from_yaml("\x00\xff not yaml: [")
    huge = tmp_path / "huge.yaml"
    with open(huge, "wb") as f:
        f.truncate(200 * 1024 * 1024)  # sparse: 200 MiB of zeros on a full disk costs nothing
    with pytest.raises(sulky.ModelError, match="MiB"):
        sulky.Model.load(huge)


def test_one_model_serves_several_python_threads():
    m = oscillator()
    expected = m.simulate(2.0, output_step=0.01, method="dopri5")["x"]
    results = [None] * 4

    def work(i):
        results[i] = m.with_parameter("k", 50.0).simulate(2.0, output_step=0.01, method="dopri5")["x"]

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, expected)


def test_the_example_reproduces_the_thesis_numbers(root):
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, str(root / "examples" / "python" / "thesis_sweep.py"), "--quick", "--no-plot"],
        capture_output=True, text=True, check=True,
    )
    assert "minimum 0.00288 rad at k = 10 lb/ft, c/c_crit = 0" in done.stdout
    assert "undamped at k = 55 lb/ft: 0.0165 rad" in done.stdout
