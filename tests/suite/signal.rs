//! `sulky signal` end to end: the thesis-like recording (data/recordings/left-arm.csv, written
//! by scripts/signal/thesis_recording.py with its truth beside it) analysed, the model line it
//! prints accepted by a model, the files it writes, and its errors.

use std::path::{Path, PathBuf};

use crate::common;
use common::*;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn recording() -> String {
    repo("data/recordings/left-arm.csv").display().to_string()
}

fn truth() -> serde_json::Value {
    let text = std::fs::read_to_string(repo("data/recordings/left-arm.truth.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// `sulky signal` on the recording's z column in g, the fundamental searched in 1..10 Hz, with
/// `extra` flags.
fn z_in_g(extra: &[&str]) -> std::process::Output {
    let recording = recording();
    let mut args = vec![
        "signal",
        recording.as_str(),
        "--column",
        "z",
        "--scale",
        "g",
        "--band",
        "1..10",
    ];
    args.extend_from_slice(extra);
    sulky(&args)
}

fn close(found: f64, expected: f64, rtol: f64) -> bool {
    (found - expected).abs() <= rtol * expected.abs()
}

#[test]
fn the_thesis_recording_gives_its_stride_line_and_the_stroke_of_0_409_ft() {
    let truth = truth();
    let o = z_in_g(&["--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["samples"], truth["samples"]);
    assert_eq!(v["uniform"], false);
    let rates = &v["sample_rate_hz"];
    let (min, max) = (
        rates["min"].as_f64().unwrap(),
        rates["max"].as_f64().unwrap(),
    );
    assert!(
        min > 89.0 && max < 102.5 && min < 91.0 && max > 101.0,
        "{rates}"
    );
    assert!(
        v["method"]
            .as_str()
            .unwrap()
            .starts_with("cubic resampling")
    );
    let f = &v["columns"]["z"]["fundamental"];
    let t = &truth["fundamental"];
    let f0 = t["freq_hz"].as_f64().unwrap();
    assert!((f["freq_hz"].as_f64().unwrap() - f0).abs() < 0.002, "{f}");
    assert!(
        close(
            f["amplitude"].as_f64().unwrap(),
            t["amplitude_g"].as_f64().unwrap(),
            0.005
        ),
        "{f}"
    );
    assert!(
        close(
            f["amplitude_si"].as_f64().unwrap(),
            t["amplitude_m_s2"].as_f64().unwrap(),
            0.005
        ),
        "{f}"
    );
    let stroke = v["columns"]["z"]["displacement_amplitude_m"]
        .as_f64()
        .unwrap();
    assert!(
        close(
            stroke,
            truth["displacement_amplitude_m"].as_f64().unwrap(),
            0.01
        ),
        "{stroke}"
    );
    // The thesis's own figure: 230.23 ft/s² at 3.776 Hz is a stroke of 0.409 ft.
    assert!(close(stroke / 0.3048, 0.409, 0.01), "{stroke}");
}

#[test]
fn the_printed_input_line_drives_a_model() {
    let o = z_in_g(&["--input", "x1", "--unit", "ft"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let line = out
        .lines()
        .find(|l| l.starts_with("x1: "))
        .unwrap_or_else(|| panic!("no input line in {out}"));
    assert!(
        line.starts_with("x1: -0.409 [ft]*sin(23.72") && line.contains("[rad/s]*t + 0.7"),
        "{line}"
    );
    // Pasted into a model (a mass on a spring moved through the spring by x1), it checks and
    // it drives the mass.
    let model = format!(
        "sulky: 1\nname: driven\nparameters:\n  m: 10 [kg]\n  k: 4000 [N/m]\ncoordinates:\n  y: {{unit: m}}\ninputs:\n  {line}\ncomponents:\n  - {{type: mass, coordinate: y, value: m}}\n  - {{type: spring, between: [y, x1], stiffness: k}}\n"
    );
    let path = model_file("signal-input", "driven.yaml", &model);
    let o = sulky(&["check", &path]);
    assert!(o.status.success(), "{model}\n{}", stderr(&o));
    let o = sulky(&["simulate", &path, "--t-end", "2", "--output-step", "0.01"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let peak = stdout(&o)
        .lines()
        .skip(1)
        .filter_map(|l| l.split(',').nth(1)?.parse::<f64>().ok())
        .fold(0.0f64, |m, y| m.max(y.abs()));
    assert!(peak > 0.05 && peak < 1.0, "peak |y| {peak} m");
}

#[test]
fn the_files_it_writes_and_their_headers() {
    let dir = scratch("signal-files");
    let (spectrum, spectrogram, png, motion) = (
        dir.join("spectrum.csv"),
        dir.join("spectrogram.csv"),
        dir.join("spectrogram.png"),
        dir.join("motion.csv"),
    );
    let o = z_in_g(&[
        "--spectrum",
        spectrum.to_str().unwrap(),
        "--spectrogram",
        spectrogram.to_str().unwrap(),
        "--integrate",
        motion.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&spectrum).unwrap();
    let mut rows = text.lines();
    assert_eq!(rows.next(), Some("freq_hz,z_g"));
    // The axis is k·Fs/N up to the Nyquist frequency (the thesis read it at half that).
    let freqs: Vec<f64> = rows
        .map(|r| r.split(',').next().unwrap().parse().unwrap())
        .collect();
    let step = freqs[1] - freqs[0];
    let nyquist = freqs[freqs.len() - 1];
    assert!((step * 2.0 * (freqs.len() - 1) as f64 - 2.0 * nyquist).abs() < 1e-9 * nyquist);
    assert!(nyquist > 45.0 && nyquist < 50.0, "{nyquist}");
    let text = std::fs::read_to_string(&spectrogram).unwrap();
    assert!(
        text.starts_with("time_s,freq_hz,amplitude_g\n"),
        "{}",
        &text[..40]
    );
    // The integrated motion, in SI: its amplitude in the middle of the record is the stroke.
    let text = std::fs::read_to_string(&motion).unwrap();
    let mut rows = text.lines();
    assert_eq!(rows.next(), Some("t_s,a_m_s2,v_m_s,x_m"));
    let x: Vec<f64> = rows
        .map(|r| r.split(',').nth(3).unwrap().parse().unwrap())
        .collect();
    let middle = &x[x.len() / 4..3 * x.len() / 4];
    let amplitude = middle.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let stroke = truth()["displacement_amplitude_m"].as_f64().unwrap();
    // The fundamental's stroke plus the harmonic's (0.9 g at 2f: 0.0039 m) and the noise's.
    assert!(
        amplitude > stroke && amplitude < stroke * 1.06,
        "{amplitude} against {stroke}"
    );
    let o = z_in_g(&["--spectrogram", png.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, bytes) = png_size(&png);
    assert_eq!((w, h), (1000, 600));
    assert!(bytes > 10_000);
}

#[test]
fn csv_and_xlsx_of_the_same_data_report_the_same() {
    let data = repo("crates/signal/tests/data");
    let run = |file: &str| {
        let path = data.join(file);
        let o = sulky(&[
            "signal",
            path.to_str().unwrap(),
            "--scale",
            "g",
            "--format",
            "json",
        ]);
        assert!(o.status.success(), "{file}: {}", stderr(&o));
        let mut v = json(&o);
        v.as_object_mut().unwrap().remove("source");
        v
    };
    assert_eq!(run("recording.csv"), run("recording.xlsx"));
}

#[test]
fn bad_settings_and_bad_files_are_named() {
    let r = recording();
    for (args, code, needle) in [
        (vec!["--band", "10..1"], 2, "--band 10..1: write LOW..HIGH"),
        (vec!["--scale", "furlongs"], 2, "--scale furlongs"),
        (vec!["--window", "kaiser"], 2, "--window kaiser"),
        (
            vec!["--input", "x1"],
            2,
            "--input and --integrate take one column",
        ),
        (vec!["--column", "z", "--input", "1x"], 2, "--input 1x"),
        (
            vec!["--column", "z", "--input", "x1", "--unit", "in"],
            2,
            "--unit in: give m or ft",
        ),
        (vec!["--column", "w"], 1, "`w`"),
        (vec!["--format", "latex"], 2, "not LaTeX"),
        (vec!["--harmonics", "9"], 2, "--harmonics 9: at most 8"),
        (vec!["--scale=-2"], 2, "--scale -2"),
        (vec!["--pad", "2"], 2, "--pad takes at least 4"),
    ] {
        let mut all = vec!["signal", r.as_str()];
        all.extend(&args);
        let o = sulky(&all);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
    // A malformed file: the row and the column of the bad cell.
    let path = model_file(
        "signal-bad",
        "bad.csv",
        "time,z\n0.00,1.0\n0.01,1.1\n0.02,oops\n0.03,1.0\n",
    );
    let o = sulky(&["signal", &path]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("row 4") && err.contains("`z`") && err.contains("oops"),
        "{err}"
    );
    // Times that go back.
    let mut text = String::from("time,z\n");
    for k in 0..20 {
        let t = if k == 8 { 0.05 } else { 0.01 * f64::from(k) };
        text += &format!("{t},{}\n", f64::from(k % 3));
    }
    let path = model_file("signal-back", "back.csv", &text);
    let o = sulky(&["signal", &path]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    // Row 10 (header = row 1) holds t = 0.05 after 0.07: the time goes back at row 10.
    assert!(stderr(&o).contains("row 10"), "{}", stderr(&o));
    // A column that does not vary: nothing to fit (exit 4), said as such.
    let mut text = String::from("time,z\n");
    for k in 0..50 {
        text += &format!("{},1.0\n", 0.01 * f64::from(k));
    }
    let path = model_file("signal-flat", "flat.csv", &text);
    let o = sulky(&["signal", &path]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(stderr(&o).contains("every sample is 1"), "{}", stderr(&o));
    // A folder and a device are refused before they are read (/dev/zero has no end).
    let dir = scratch("signal-dir");
    for path in [dir.to_str().unwrap(), "/dev/zero"] {
        let o = sulky(&["signal", path]);
        assert_eq!(o.status.code(), Some(1), "{path}: {}", stderr(&o));
        assert!(stderr(&o).contains("not a"), "{path}: {}", stderr(&o));
    }
    // A missing file, and an output that would replace the recording.
    let o = sulky(&["signal", "no/such/recording.csv"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no/such/recording.csv"),
        "{}",
        stderr(&o)
    );
    let o = sulky(&["signal", &r, "--spectrum", &r]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// SplitMix64, to pick mutations reproducibly.
struct Mutations(u64);

impl Mutations {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) % n as u64) as usize
    }
}

#[test]
fn mutated_recordings_are_read_or_refused_and_never_give_a_silent_nan() {
    // Cells and rows of the recording damaged at random (characters inserted, rows emptied,
    // cut, swapped or replaced by hostile ones, the header renamed), then read and analysed in
    // process with assorted settings: each is an error or a report whose numbers are finite.
    use sulky::signal::{Options, ReadOptions, Scale, Window, analyse, read_csv_str};
    let text = std::fs::read_to_string(repo("data/recordings/left-arm.csv")).unwrap();
    let rows: Vec<&str> = text.lines().take(300).collect();
    let hostile = [
        "1e309,1,2,3",
        "nan,1,2,3",
        "-0,0,0,0",
        ",,,",
        "inf,1,1,1",
        "0.0,1e-320,1,1",
        "2.0,1e300,1,1",
    ];
    let headers = ["time,x,y,z", "t,t,t,t", "time,x,x,z", " , , , ", "time"];
    let mut rng = Mutations(2026);
    let (mut read, mut analysed) = (0, 0);
    for case in 0..400 {
        let mut lines: Vec<String> = rows.iter().map(|r| r.to_string()).collect();
        for _ in 0..1 + rng.below(5) {
            let k = 1 + rng.below(lines.len() - 1);
            match rng.below(7) {
                0 => {
                    let l = &mut lines[k];
                    let at = rng.below(l.len() + 1);
                    let c = [',', '.', '-', 'e', '+', ' ', '"', 'x', '0', ';'][rng.below(10)];
                    l.insert(at, c);
                }
                1 => lines[k].clear(),
                2 => lines.insert(k, hostile[rng.below(hostile.len())].to_string()),
                3 => {
                    let cut = rng.below(lines[k].len() + 1);
                    lines[k].truncate(cut);
                }
                4 => {
                    let other = 1 + rng.below(lines.len() - 1);
                    lines.swap(k, other);
                }
                5 => lines.truncate(1 + rng.below(lines.len())),
                _ => lines[0] = headers[rng.below(headers.len())].to_string(),
            }
            if lines.len() < 2 {
                break;
            }
        }
        let text = lines.join("\n");
        let Ok(recording) = read_csv_str(&text, "mutated.csv", &ReadOptions::default()) else {
            continue;
        };
        read += 1;
        let options = Options {
            scale: Scale::G,
            band_hz: [None, Some((1.0, 10.0))][rng.below(2)],
            harmonics: rng.below(9),
            window: [Window::Hann, Window::Rectangular][rng.below(2)],
            ..Options::default()
        };
        let Ok(report) = analyse(&recording, &options) else {
            continue;
        };
        analysed += 1;
        for c in &report.columns {
            let f = &c.fundamental;
            assert!(
                [
                    f.freq_hz,
                    f.amplitude,
                    f.amplitude_si,
                    f.phase_rad,
                    c.offset,
                    c.rms
                ]
                .iter()
                .all(|v| v.is_finite())
                    && c.displacement_amplitude_m.is_finite(),
                "case {case}: {c:?}\n{text}"
            );
        }
    }
    // Most mutations break the file; enough survive to exercise the analysis.
    assert!(
        read > 20 && analysed > 20,
        "{read} read, {analysed} analysed"
    );
}

/// The largest |theta| of `sulky simulate` output (theta is the first column after t) between
/// `from` and `to` seconds.
fn peak_theta(out: &str, from: f64, to: f64) -> f64 {
    out.lines()
        .skip(1)
        .filter_map(|l| {
            let mut cells = l.split(',').map(|c| c.parse::<f64>().ok());
            Some((cells.next()??, cells.next()??))
        })
        .filter(|&(t, _)| (from..=to).contains(&t))
        .fold(0.0f64, |m, (_, theta)| m.max(theta.abs()))
}

#[test]
fn the_recording_itself_drives_the_disk_model_as_a_tabulated_input() {
    // The model reads the arm's acceleration (z in g) and integrates it twice between 1.5 and
    // 20 Hz; the same model driven by the fitted line must swing alike. Not equally: the
    // recording also holds the 0.9 g harmonic (3 % of the stroke) and noise, and the undamped
    // disk keeps every free oscillation they and the record's first samples start.
    let recorded = repo("models/examples/smart-sulky-recorded.yaml");
    let recorded = recorded.to_str().unwrap();
    let run = |model: &str| {
        let o = sulky(&[
            "simulate",
            model,
            "--method",
            "dopri5",
            "--rtol",
            "1e-8",
            "--output-step",
            "0.01",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
    };
    let from_table = run(recorded);
    let text = std::fs::read_to_string(recorded).unwrap();
    let line = "x1: -0.409 [ft]*sin(23.725 [rad/s]*t + 0.7002)";
    let fitted = text
        .lines()
        .map(|l| {
            if l.starts_with("  x1: {table:") {
                format!("  {line}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let fitted = model_file("signal-fitted", "fitted.yaml", &fitted);
    let from_line = run(&fitted);
    let (a, b) = (
        peak_theta(&from_table, 1.0, 9.0),
        peak_theta(&from_line, 1.0, 9.0),
    );
    assert!(
        close(a, b, 0.05),
        "peak theta {a} from the table, {b} from the fitted line"
    );

    // The table ends at the recording's last sample: a longer run is refused before it starts.
    let o = sulky(&["simulate", recorded, "--t-end", "70"]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("the table of input `x1` has values only from 0 to 59.98"),
        "{}",
        stderr(&o)
    );
    // A sweep of its peak response reads the same table.
    let o = sulky(&[
        "sweep",
        recorded,
        "--vary",
        "k=[45,55]",
        "--metric",
        "peak(abs(theta))",
        "--t-end",
        "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), 3, "{}", stdout(&o));
}
