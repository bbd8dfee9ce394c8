"""The command line's binary outputs (`-o FILE.npy | .npz | .mat | .parquet`), read back by the
reference readers (NumPy's `np.load`, SciPy's `scipy.io.loadmat`, Apache Arrow's
`pyarrow.parquet` and pandas) and compared with the CSV of the same run: the same doubles, to
the last bit, and the same names."""

import csv
import io
import subprocess

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import scipy.io

BOUNCE = "models/examples/bouncing-mass.yaml"


def read_csv(path):
    rows = list(csv.reader(io.StringIO(path.read_text())))
    return rows[0], rows[1:]


def numbers(rows, i):
    return np.array([float(r[i]) if r[i] else np.nan for r in rows])


def same(a, b):
    """Bit for bit, NaN included."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def test_simulate_writes_npy_npz_and_mat_with_the_csv_s_doubles(root, cli, tmp_path):
    args = ["simulate", root / BOUNCE, "--t-end", "1", "--column", "force(floor)"]
    cli(*args, "-o", tmp_path / "run.csv")
    names, rows = read_csv(tmp_path / "run.csv")
    assert names == ["t", "x", "x'", "force(floor)"]
    for ext in ("npy", "npz", "mat", "parquet"):
        cli(*args, "-o", tmp_path / f"run.{ext}")
    records = np.load(tmp_path / "run.npy")
    table = pq.read_table(tmp_path / "run.parquet")
    assert table.column_names == names
    assert all(not f.nullable for f in table.schema)
    frame = pd.read_parquet(tmp_path / "run.parquet")
    assert records.dtype.names == tuple(names)
    arrays = np.load(tmp_path / "run.npz")
    assert sorted(arrays.keys()) == sorted(names)
    mat = scipy.io.loadmat(tmp_path / "run.mat")
    assert [s.rstrip() for s in mat["columns"]] == names
    matlab = {"t": "t", "x": "x", "x'": "x_d", "force(floor)": "force_floor_"}
    for i, name in enumerate(names):
        expected = numbers(rows, i)
        assert same(records[name], expected), name
        assert same(arrays[name], expected), name
        assert same(mat[matlab[name]][:, 0], expected), name
        assert same(table[name].to_numpy(), expected), name
        assert same(frame[name], expected), name


def test_a_sweep_with_failures_keeps_the_reasons_as_text(root, sulky_bin, tmp_path):
    # k = -50 cannot give the damper its coefficient 2*zeta*sqrt(k*m): that case fails, with a reason.
    args = [
        "sweep", root / "models/examples/sdof.yaml",
        "--vary", "k=[-50,100,200]",
        "--metric", "amplitude(x)",
    ]
    csv_run = run(sulky_bin, *args, "-o", tmp_path / "s.csv")
    names, rows = read_csv(tmp_path / "s.csv")
    assert names == ["index", "k", "amplitude(x)", "error"]
    for ext in ("npy", "npz", "mat", "parquet"):
        assert run(sulky_bin, *args, "-o", tmp_path / f"s.{ext}").returncode == csv_run.returncode
    records = np.load(tmp_path / "s.npy")
    table = pq.read_table(tmp_path / "s.parquet")
    arrays = np.load(tmp_path / "s.npz")
    mat = scipy.io.loadmat(tmp_path / "s.mat")
    errors = [r[3] for r in rows]
    assert errors[0] and not errors[1] and not errors[2], errors
    for i, name in enumerate(names[:3]):
        assert same(records[name], numbers(rows, i)), name
        assert same(arrays[name], numbers(rows, i)), name
        assert same(table[name].to_numpy(), numbers(rows, i)), name
    assert str(table.schema.field("error").type) == "string"
    assert table["error"].to_pylist() == errors
    assert same(mat["amplitude_x_"][:, 0], numbers(rows, 2))
    assert list(records["error"]) == errors
    assert list(arrays["error"]) == errors
    assert [s.rstrip() for s in mat["error"]] == errors


def test_a_grid_s_parquet_columns_are_encoded_as_they_repeat(root, cli, tmp_path):
    # 150 × 120 cases in two row groups: `k` in runs and `zeta` cycling take dictionaries,
    # the case numbers are whole (INT64, differences packed), the metric stays PLAIN; pyarrow
    # and pandas read back the CSV's values to the last bit, the index as integers as pandas
    # reads the CSV's.
    sweep = [
        "sweep", root / "models/examples/sdof.yaml",
        "--vary", "k=linspace(3000,6000,150)",
        "--vary", "zeta=linspace(0.01,0.3,120)",
        "--metric", "amplitude(x)",
    ]
    cli(*sweep, "-o", tmp_path / "grid.csv")
    cli(*sweep, "-o", tmp_path / "grid.parquet")
    names, rows = read_csv(tmp_path / "grid.csv")
    meta = pq.ParquetFile(tmp_path / "grid.parquet").metadata
    encodings = {
        meta.row_group(0).column(c).path_in_schema: meta.row_group(0).column(c).encodings
        for c in range(meta.num_columns)
    }
    assert "DELTA_BINARY_PACKED" in encodings["index"], encodings
    assert "RLE_DICTIONARY" in encodings["k"] and "RLE_DICTIONARY" in encodings["zeta"], encodings
    assert "RLE_DICTIONARY" not in encodings["amplitude(x)"], encodings
    assert meta.num_row_groups == 2
    table = pq.read_table(tmp_path / "grid.parquet")
    assert str(table.schema.field("index").type) == "int64"
    for i, name in enumerate(names[:4]):
        assert same(table[name].to_numpy(), numbers(rows, i)), name
    frame = pd.read_parquet(tmp_path / "grid.parquet")
    expected = pd.read_csv(tmp_path / "grid.csv", keep_default_na=False)
    assert frame["index"].dtype == expected["index"].dtype == np.int64
    assert list(frame["error"]) == list(expected["error"].astype(str))


def run(sulky_bin, *args):
    """Runs the command whatever its exit code."""
    return subprocess.run([sulky_bin, *map(str, args)], capture_output=True, text=True)


def test_merged_shards_and_the_frequency_response_as_npz_and_mat(root, cli, sulky_bin, tmp_path):
    model = root / "models/examples/sdof.yaml"
    sweep = ["sweep", model, "--vary", "k=linspace(50,150,7)", "--metric", "amplitude(x)"]
    cli(*sweep, "-o", tmp_path / "all.csv")
    for i in range(3):
        cli(*sweep, "--shard", f"{i}/3", "-o", tmp_path / f"part{i}.csv")
    parts = [tmp_path / f"part{i}.csv" for i in range(3)]
    cli("merge", *parts, "-o", tmp_path / "merged.npz")
    names, rows = read_csv(tmp_path / "all.csv")
    merged = np.load(tmp_path / "merged.npz")
    for i, name in enumerate(names[:3]):
        assert same(merged[name], numbers(rows, i)), name
    # Parquet shards merge as CSV ones do, into Parquet a row group at a time: pyarrow reads
    # the unsharded sweep's doubles.
    for i in range(3):
        cli(*sweep, "--shard", f"{i}/3", "-o", tmp_path / f"part{i}.parquet")
    parquet_parts = [tmp_path / f"part{i}.parquet" for i in range(3)]
    cli("merge", *parquet_parts, "-o", tmp_path / "merged.parquet")
    cli("merge", parquet_parts[0], *parts[1:], "-o", tmp_path / "mixed.csv")
    assert (tmp_path / "mixed.csv").read_bytes() == (tmp_path / "all.csv").read_bytes()
    merged = pq.read_table(tmp_path / "merged.parquet")
    assert merged.column_names == names
    for i, name in enumerate(names[:3]):
        assert same(merged[name].to_numpy(), numbers(rows, i)), name
    # A NumPy shard cannot be merged: merge checks the shards' rows in CSV or Parquet.
    cli(*sweep, "--shard", "0/3", "-o", tmp_path / "bin0.npz")
    done = run(sulky_bin, "merge", tmp_path / "bin0.npz", *parts[1:], "-o", tmp_path / "m2.csv")
    assert done.returncode != 0 and "is a NumPy or MATLAB file" in done.stderr, done.stderr

    frf = ["frf", model, "--input", "y", "--output", "x", "--points", "50"]
    cli(*frf, "-o", tmp_path / "frf.csv")
    cli(*frf, "-o", tmp_path / "frf.mat")
    names, rows = read_csv(tmp_path / "frf.csv")
    mat = scipy.io.loadmat(tmp_path / "frf.mat")
    assert [s.rstrip() for s in mat["columns"]] == names
    for i in range(len(names)):
        key = [k for k in mat if not k.startswith("__") and k != "columns"][i]
        assert same(mat[key][:, 0], numbers(rows, i)), (names[i], key)


def test_json_and_a_binary_extension_do_not_mix(root, sulky_bin, tmp_path):
    done = run(sulky_bin, "simulate", root / BOUNCE, "--format", "json", "-o", tmp_path / "x.npz")
    assert done.returncode == 2 and "binary format" in done.stderr, done.stderr


def test_a_recording_s_spectrum_as_npz(root, cli, tmp_path):
    recording = root / "data/recordings/left-arm.csv"
    cli("signal", recording, "--spectrum", tmp_path / "spectrum.csv")
    cli("signal", recording, "--spectrum", tmp_path / "spectrum.npz")
    names, rows = read_csv(tmp_path / "spectrum.csv")
    arrays = np.load(tmp_path / "spectrum.npz")
    assert list(arrays.keys()) == names
    for i, name in enumerate(names):
        assert same(arrays[name], numbers(rows, i)), name


def test_a_failed_run_keeps_its_rows_in_the_same_binary_format(sulky_bin, tmp_path):
    # Coulomb friction that would stick: the run stops at pi/5 s with its rows kept.
    model = tmp_path / "friction.yaml"
    model.write_text(
        "sulky: 1\nname: friction\nunits: none\nparameters: {k: 100, F: 5}\n"
        "coordinates:\n  x: {initial: 0.2}\ncomponents:\n"
        "  - {type: mass, coordinate: x, value: 1}\n"
        "  - {type: spring, between: [x, 0], stiffness: k}\n"
        "  - {type: force, at: x, value: \"-F*sign(x')\"}\n"
    )
    done = run(sulky_bin, "simulate", model, "--t-end", "1", "--method", "dopri5", "-o", tmp_path / "f.npz")
    assert done.returncode == 4, done.stderr
    assert not (tmp_path / "f.npz").exists()
    kept = np.load(tmp_path / "f.partial.npz")
    assert abs(kept["t"][-1] - np.pi / 5) < 1e-6  # sticks at pi/5, to the default rtol
