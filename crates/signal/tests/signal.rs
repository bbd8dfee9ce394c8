//! sulky-signal against closed forms, published constants and numpy/scipy golden files
//! (written by scripts/oracle/signal_reference.py into tests/data/).

use std::f64::consts::TAU;
use std::path::PathBuf;

use serde_json::Value;
use sulky_signal::{
    Channel, ColumnRef, FOOT, Integration, Options, ReadOptions, Recording, STANDARD_GRAVITY,
    Scale, SignalError, SpectrumOptions, Warning, Window, amplitude_spectrum,
    displacement_amplitude, fit_sines, integrate, lomb_scargle, mean_square, read, read_csv_str,
    resample, rfft_freqs,
};

/// A tiny deterministic generator (splitmix64).
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    fn normal(&mut self) -> f64 {
        let u = 1.0 - self.uniform();
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}

/// `seconds` of times with intervals uniform in [1/102, 1/90] s, as the thesis' logger.
fn jittered_times(rng: &mut SplitMix, seconds: f64) -> Vec<f64> {
    let mut t = vec![0.0];
    while t[t.len() - 1] < seconds {
        let dt = 1.0 / 102.0 + (1.0 / 90.0 - 1.0 / 102.0) * rng.uniform();
        t.push(t[t.len() - 1] + dt);
    }
    t
}

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn golden() -> Value {
    let text = std::fs::read_to_string(data("golden.json")).expect("golden.json");
    serde_json::from_str(&text).expect("golden.json parses")
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn one(name: &str, t: Vec<f64>, values: Vec<f64>) -> Recording {
    Recording::new(
        "synthetic",
        "t",
        t,
        vec![Channel {
            name: name.into(),
            values,
        }],
    )
    .unwrap()
}

fn rel(x: f64, want: f64) -> f64 {
    ((x - want) / want).abs()
}

#[test]
fn a_pure_sine_between_bins_is_refined_to_1e6_and_parseval_holds() {
    // 40 s at 100 Hz: bins of 0.025 Hz, the line at bin 151.084.
    let (fs, f, a) = (100.0, 3.7771, 2.5);
    let t: Vec<f64> = (0..4000).map(|k| k as f64 / fs).collect();
    let y: Vec<f64> = t.iter().map(|t| a * (TAU * f * t + 0.7).sin()).collect();
    let options = Options {
        harmonics: 0,
        ..Options::default()
    };
    let report = sulky_signal::analyse(&one("y", t.clone(), y.clone()), &options).unwrap();
    assert!(report.uniform);
    assert_eq!(report.method, "fft");
    let fun = &report.columns[0].fundamental;
    assert!(
        rel(fun.freq_hz, f) < 1e-6,
        "frequency error {:e}",
        rel(fun.freq_hz, f)
    );
    assert!(
        rel(fun.amplitude, a) < 1e-6,
        "amplitude error {:e}",
        rel(fun.amplitude, a)
    );
    assert!((fun.phase_rad - 0.7).abs() < 1e-6, "{}", fun.phase_rad);
    eprintln!(
        "pure sine: Δf/f = {:e}, ΔA/A = {:e}, Δφ = {:e}",
        rel(fun.freq_hz, f),
        rel(fun.amplitude, a),
        fun.phase_rad - 0.7
    );
    // Welch averaging and padding change the listed peaks, not the fit.
    let welch = Options {
        welch_segment: Some(1024),
        padded_len: Some(4096),
        ..options.clone()
    };
    let r = sulky_signal::analyse(&one("y", t.clone(), y.clone()), &welch).unwrap();
    assert_eq!(
        r.method,
        "fft (welch, 1024-sample hann segments, 50 % overlap), zero-padded to 4096"
    );
    assert!(rel(r.columns[0].fundamental.freq_hz, f) < 1e-6);
    assert!(rel(r.columns[0].fundamental.amplitude, a) < 1e-6);
    assert!((r.columns[0].peaks[0].freq_hz - f).abs() < 0.1 * 100.0 / 4096.0);
    // Before the fit, the spectrum's sub-bin peak already holds it to a small part of a bin.
    let peak = report.columns[0].peaks[0];
    assert!((peak.freq_hz - f).abs() < 0.01 * 0.025, "{peak:?}");

    // Parseval: the one-sided power of the rectangular-window spectrum is the mean square,
    // for even and odd N.
    let rect = SpectrumOptions {
        window: Window::Rectangular,
        ..SpectrumOptions::default()
    };
    for n in [4000, 3999] {
        let s = amplitude_spectrum(&y[..n], fs, &rect).unwrap();
        let (p, ms) = (s.power(), mean_square(&y[..n]));
        eprintln!("Parseval, N = {n}: relative error {:e}", rel(p, ms));
        assert!(rel(p, ms) < 1e-12, "N = {n}: {p} vs {ms}");
    }
}

#[test]
fn the_frequency_axis_windows_and_welch_match_numpy_and_scipy() {
    let g = golden();
    for case in g["rfftfreq"].as_array().unwrap() {
        let n = case["n"].as_u64().unwrap() as usize;
        let fs = case["sample_rate_hz"].as_f64().unwrap();
        let want = floats(&case["freq_hz"]);
        let got = rfft_freqs(n, fs);
        assert_eq!(got.len(), want.len(), "N = {n}");
        for (x, w) in got.iter().zip(&want) {
            assert!((x - w).abs() <= 1e-13 * fs, "N = {n}: {x} vs {w}");
        }
        // The spectrum of n samples, zero-padded to 2n, is on rfftfreq(2n).
        let zeros = vec![0.0; n];
        let padded = SpectrumOptions {
            padded_len: Some(2 * n),
            ..SpectrumOptions::default()
        };
        let s = amplitude_spectrum(&zeros, fs, &padded).unwrap();
        assert_eq!(s.freq_hz.len(), 2 * n / 2 + 1);
        assert!((s.freq_hz[1] - fs / (2 * n) as f64).abs() < 1e-15 * fs);
    }
    for case in g["hann"].as_array().unwrap() {
        let n = case["n"].as_u64().unwrap() as usize;
        let want = floats(&case["w"]);
        for (x, w) in Window::Hann.coefficients(n).iter().zip(&want) {
            assert!((x - w).abs() < 1e-15, "N = {n}: {x} vs {w}");
        }
    }
    // scipy's "spectrum" scaling is the power A²/2 of a line, doubled off DC and Nyquist: the
    // amplitude is √(2P) between, √P at the ends.
    let w = &g["welch"];
    let fs = w["sample_rate_hz"].as_f64().unwrap();
    let segment = w["segment"].as_u64().unwrap() as usize;
    let opts = SpectrumOptions {
        welch_segment: Some(segment),
        ..SpectrumOptions::default()
    };
    let s = amplitude_spectrum(&floats(&w["y"]), fs, &opts).unwrap();
    let power = floats(&w["power"]);
    let freq = floats(&w["freq_hz"]);
    assert_eq!(s.amplitude.len(), power.len());
    assert_eq!(s.segments, (300 - segment) / (segment / 2) + 1);
    let last = power.len() - 1;
    let mut worst = 0.0f64;
    for k in 0..power.len() {
        let c = if k == 0 || k == last { 1.0 } else { 2.0 };
        let want = (c * power[k]).sqrt();
        worst = worst.max((s.amplitude[k] - want).abs() / (1.0 + want));
        assert!(
            (s.amplitude[k] - want).abs() < 1e-12 * (1.0 + want),
            "bin {k}"
        );
        assert!((s.freq_hz[k] - freq[k]).abs() < 1e-12);
    }
    eprintln!("welch: worst amplitude deviation {worst:e}");
}

#[test]
fn uneven_samples_give_the_fundamental_within_2_mhz_and_half_a_percent() {
    let mut rng = SplitMix(7);
    let t = jittered_times(&mut rng, 120.0);
    let (f, a) = (2.9, 3.0);
    let y: Vec<f64> = t
        .iter()
        .map(|&t| {
            0.2 + 0.001 * t // bias and its drift
                + a * (TAU * f * t + 0.3).sin()
                + 0.6 * (TAU * 2.0 * f * t + 1.1).sin()
                + 0.3 * rng.normal()
        })
        .collect();
    let options = Options {
        band_hz: Some((1.0, 10.0)),
        ..Options::default()
    };
    let report = sulky_signal::analyse(&one("a", t, y), &options).unwrap();
    assert!(!report.uniform);
    assert!(
        report.method.starts_with("cubic resampling at "),
        "{}",
        report.method
    );
    let c = &report.columns[0];
    let fun = &c.fundamental;
    eprintln!(
        "uneven: Δf = {:e} Hz, ΔA/A = {:e}",
        fun.freq_hz - f,
        rel(fun.amplitude, a)
    );
    assert!((fun.freq_hz - f).abs() < 0.002, "{}", fun.freq_hz);
    assert!(rel(fun.amplitude, a) < 0.005, "{}", fun.amplitude);
    // The standard errors are of the size of the actual errors (a few σ at most).
    assert!((fun.freq_hz - f).abs() < 5.0 * fun.freq_hz_stderr + 1e-9);
    assert!((fun.amplitude - a).abs() < 5.0 * fun.amplitude_stderr);
    assert!((c.harmonics[0].freq_hz - 2.0 * f).abs() < 0.004);
    assert!(
        rel(c.harmonics[0].amplitude, 0.6) < 0.02,
        "{:?}",
        c.harmonics[0]
    );
    assert!(c.harmonics[1].amplitude < 0.02, "{:?}", c.harmonics[1]); // no third harmonic
}

#[test]
fn lomb_scargle_and_the_spline_match_scipy() {
    let g = golden();
    let ls = &g["lombscargle"];
    let got = lomb_scargle(
        &floats(&ls["t"]),
        &floats(&ls["y"]),
        &floats(&ls["freq_hz"]),
    );
    let want = floats(&ls["power"]);
    let top = want.iter().copied().fold(0.0, f64::max);
    for (x, w) in got.iter().zip(&want) {
        assert!((x - w).abs() < 1e-10 * top, "{x} vs {w}");
    }
    let worst = got
        .iter()
        .zip(&want)
        .map(|(x, w)| (x - w).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "lomb-scargle: worst deviation {:e} of the peak",
        worst / top
    );

    // scipy's natural CubicSpline on linspace(x0, x_end, 50): the grid x0 + k·span/49.
    let sp = &g["spline"];
    let (x, y, yq) = (floats(&sp["x"]), floats(&sp["y"]), floats(&sp["yq"]));
    let rate = 49.0 / (x[x.len() - 1] - x[0]);
    let r = resample(&x, &[&y], rate).unwrap();
    assert_eq!(r.values[0].len(), yq.len());
    for (v, w) in r.values[0].iter().zip(&yq) {
        assert!((v - w).abs() < 1e-12, "{v} vs {w}");
    }
    let worst = r.values[0]
        .iter()
        .zip(&yq)
        .map(|(v, w)| (v - w).abs())
        .fold(0.0, f64::max);
    eprintln!("spline: worst deviation {worst:e}");
}

#[test]
fn integration_keeps_the_stroke_within_1_percent_and_cumtrapz_drifts() {
    // 60 s of a jittered acceleration with an offset, a trend, a harmonic and noise, m/s².
    let mut rng = SplitMix(42);
    let t = jittered_times(&mut rng, 60.0);
    let (f, a) = (3.776, 70.17);
    let acc: Vec<f64> = t
        .iter()
        .map(|&t| {
            0.15 + 0.004 * t
                + a * (TAU * f * t + 0.4).sin()
                + 0.2 * a * (TAU * 2.0 * f * t).sin()
                + 0.5 * rng.normal()
        })
        .collect();
    let stroke = displacement_amplitude(a, f); // 0.1247 m
    // The fundamental of the displacement, by a sine fit over the whole record and over its
    // central half (away from the end transients).
    let fit = |t: &[f64], x: &[f64]| {
        let k = t.len();
        let whole = fit_sines(t, x, f, 1).unwrap();
        let mid = fit_sines(&t[k / 4..3 * k / 4], &x[k / 4..3 * k / 4], f, 1).unwrap();
        (whole, mid.fundamental().amplitude)
    };

    let band = Integration::FrequencyDomain {
        low_hz: 1.0,
        high_hz: 20.0,
    };
    let out = integrate(&t, &acc, &band).unwrap();
    let (whole, mid) = fit(&out.time_s, &out.displacement);
    let x = whole.fundamental().amplitude;
    eprintln!(
        "frequency domain: stroke error {:e}, central half {:e}",
        x / stroke - 1.0,
        mid / stroke - 1.0
    );
    assert!(rel(x, stroke) < 0.01, "{x} vs {stroke}");
    assert!(rel(mid, stroke) < 0.001, "{mid} vs {stroke}");
    // The harmonic: 0.2 of the acceleration, divided by 2² more: 0.05 of the stroke.
    assert!(rel(whole.lines[1].amplitude, 0.05 * stroke) < 0.02);

    // The time-domain method carries the trapezoid's gain (ωh/2)/tan(ωh/2) per integration.
    let hp = Integration::TimeDomain { high_pass_hz: 1.0 };
    let out = integrate(&t, &acc, &hp).unwrap();
    let (whole, mid) = fit(&out.time_s, &out.displacement);
    let half = TAU * f * (out.time_s[1] - out.time_s[0]) / 2.0;
    let gain = (half / half.tan()).powi(2);
    eprintln!(
        "time domain: stroke error {:e}, central half {:e}, trapezoid gain − 1 = {:e}",
        whole.fundamental().amplitude / stroke - 1.0,
        mid / stroke - 1.0,
        gain - 1.0
    );
    assert!(
        rel(mid, gain * stroke) < 0.001,
        "{mid} vs {}",
        gain * stroke
    );
    assert!(rel(whole.fundamental().amplitude, stroke) < 0.015);

    let naive = integrate(&t, &acc, &Integration::Naive).unwrap();
    let end = naive.displacement[naive.displacement.len() - 1].abs();
    eprintln!(
        "cumtrapz: end displacement {end} m = {:.0} strokes",
        end / stroke
    );
    assert!(end > 1000.0 * stroke, "{end}");
}

#[test]
fn xlsx_and_csv_give_identical_results() {
    let csv = read(data("recording.csv"), &ReadOptions::default()).unwrap();
    let xlsx = read(data("recording.xlsx"), &ReadOptions::default()).unwrap();
    let named = ReadOptions {
        sheet: Some("accel".into()),
        ..ReadOptions::default()
    };
    assert_eq!(
        read(data("recording.xlsx"), &named).unwrap().time_s,
        xlsx.time_s
    );
    assert_eq!(csv.len(), 500);
    assert_eq!(xlsx.time_name, "time");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&csv.time_s), bits(&xlsx.time_s));
    assert_eq!(csv.channels.len(), 3);
    for (a, b) in csv.channels.iter().zip(&xlsx.channels) {
        assert_eq!(a.name, b.name);
        assert_eq!(bits(&a.values), bits(&b.values));
    }
    let options = Options {
        scale: Scale::G,
        band_hz: Some((1.0, 10.0)),
        ..Options::default()
    };
    let (r1, r2) = (
        sulky_signal::analyse(&csv, &options).unwrap(),
        sulky_signal::analyse(&xlsx, &options).unwrap(),
    );
    assert_eq!(r1.to_json().to_string(), r2.to_json().to_string());
    // The golden script's z line: 0.8 g at 3.2 Hz over 5.4 s.
    let z = &r1.columns[2];
    assert!(
        (z.fundamental.freq_hz - 3.2).abs() < 0.01,
        "{:?}",
        z.fundamental
    );
    assert!(
        rel(z.fundamental.amplitude, 0.8) < 0.01,
        "{:?}",
        z.fundamental
    );

    let by_index = ReadOptions {
        time: Some(ColumnRef::Index(0)),
        columns: vec!["3".parse().unwrap(), ColumnRef::Name("x".into())],
        ..ReadOptions::default()
    };
    let picked = read(data("recording.xlsx"), &by_index).unwrap();
    assert_eq!(picked.channels[0].name, "z");
    assert_eq!(picked.channels[1].name, "x");

    let err = |o: &ReadOptions| read(data("recording.xlsx"), o).unwrap_err().to_string();
    let sheet = |s: &str| ReadOptions {
        sheet: Some(s.into()),
        ..ReadOptions::default()
    };
    let e = err(&sheet("Sheet1"));
    assert!(
        e.contains("has no sheet named `Sheet1`") && e.contains("`accel`, `text`, `empty`"),
        "{e}"
    );
    // The defective sheets' table starts at B3: rows and columns are the sheet's.
    let e = err(&sheet("text"));
    assert!(
        e.contains("(sheet `text`): row 7, column `x` (C): `n/a` is not a number"),
        "{e}"
    );
    let e = err(&sheet("empty"));
    assert!(
        e.contains("(sheet `empty`): row 6, column `y` (D) is empty"),
        "{e}"
    );
}

/// A good CSV of 20 samples at 100 Hz, with `edit` applied to its lines (line 0 = row 1).
fn csv_with(edit: impl Fn(&mut Vec<String>)) -> String {
    let mut lines = vec!["time, x, y, z".to_string()];
    for k in 0..20 {
        let t = k as f64 / 100.0;
        lines.push(format!(
            "{t}, {}, {}, {}",
            (3.0 * t).sin(),
            (5.0 * t).cos(),
            1.0 + t
        ));
    }
    edit(&mut lines);
    lines.join("\n") + "\n"
}

fn csv_error(text: &str, options: &ReadOptions) -> String {
    match read_csv_str(text, "bad.csv", options) {
        Ok(_) => panic!("no error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn malformed_files_give_errors_naming_the_row_and_column() {
    let opts = ReadOptions::default();
    let ok = read_csv_str(&csv_with(|_| {}), "good.csv", &opts).unwrap();
    assert_eq!((ok.len(), ok.first_row, ok.channels.len()), (20, 2, 3));

    let e = csv_error(&csv_with(|l| l[4] = "0.03, 0.1, 0.2, abc".into()), &opts);
    assert!(
        e.starts_with("bad.csv: row 5, column `z` (D): `abc` is not a number"),
        "{e}"
    );
    let e = csv_error(&csv_with(|l| l[5] = "0.04, 0.1, , 1.0".into()), &opts);
    assert!(
        e.starts_with("bad.csv: row 6, column `y` (C) is empty"),
        "{e}"
    );
    let e = csv_error(&csv_with(|l| l[3] = "0.02, NaN, 0.2, 1.0".into()), &opts);
    assert!(
        e.starts_with("bad.csv: row 4, column `x` (B) is `NaN`, not a finite number"),
        "{e}"
    );
    let e = csv_error(&csv_with(|l| l[7] = "0.045, 0.1, 0.2, 1.0".into()), &opts);
    assert!(
        e.starts_with("bad.csv: row 8, column `time`: time 0.045 s is before 0.05 s of row 7"),
        "{e}"
    );
    let e = csv_error(&csv_with(|l| l[8] = "0.06, 0.1, 0.2, 1.0".into()), &opts);
    assert!(
        e.starts_with("bad.csv: row 9, column `time`: time 0.06 s repeats row 8"),
        "{e}"
    );
    let unknown = ReadOptions {
        columns: vec!["w".into()],
        ..ReadOptions::default()
    };
    let e = csv_error(&csv_with(|_| {}), &unknown);
    assert!(
        e.starts_with("bad.csv has no column named `w`") && e.contains("`time`, `x`, `y`, `z`"),
        "{e}"
    );
    let e = csv_error(&csv_with(|l| l[10] = "0.09, 0,1, 0.2, 1.0".into()), &opts);
    assert!(
        e.starts_with("bad.csv: row 11 has 5 cells but the header (row 1) has 4"),
        "{e}"
    );
    let e = csv_error(&csv_with(|l| l[12] = "  ".into()), &opts);
    assert!(e.starts_with("bad.csv: row 13 is empty"), "{e}");
    let e = csv_error(&csv_with(|l| l.truncate(6)), &opts);
    assert!(
        e.starts_with("bad.csv has 5 samples, too few: at least 16"),
        "{e}"
    );
    let e = csv_error("time;x;y\n0;1;2\n", &opts);
    assert!(e.contains("separated by semicolons"), "{e}");
    // Every error says what to do.
    for text in [
        csv_with(|l| l[4] = "0.03, 0.1, 0.2, abc".into()),
        csv_with(|l| l[12].clear()),
    ] {
        assert!(csv_error(&text, &opts).contains("= help: "));
    }

    // A gap is kept, and reported with the row after it.
    let gap = csv_with(|l| {
        for (k, line) in l.iter_mut().enumerate().skip(15) {
            *line = format!("{}, 0.1, 0.2, 1.0", (k - 1) as f64 / 100.0 + 0.5);
        }
    });
    let r = read_csv_str(&gap, "gap.csv", &opts).unwrap();
    assert_eq!(r.len(), 20);
    match r.warnings.as_slice() {
        [Warning::Gap { row, .. }] => assert_eq!(*row, 16),
        other => panic!("{other:?}"),
    }
    // And an empty data set is not silently accepted.
    assert!(matches!(
        read_csv_str("time,x\n", "none.csv", &opts),
        Err(SignalError::TooFewSamples { found: 0, .. })
    ));
}

#[test]
fn the_json_report_has_exactly_the_documented_keys() {
    let r = read(data("recording.csv"), &ReadOptions::default()).unwrap();
    let json = sulky_signal::analyse(&r, &Options::default())
        .unwrap()
        .to_json();
    let keys = |v: &Value| {
        let mut k: Vec<String> = v.as_object().expect("object").keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(
        keys(&json),
        [
            "columns",
            "duration_s",
            "method",
            "sample_rate_hz",
            "samples",
            "uniform"
        ]
    );
    assert!(json["samples"].is_u64() && json["uniform"].is_boolean() && json["method"].is_string());
    assert_eq!(keys(&json["sample_rate_hz"]), ["max", "median", "min"]);
    // The columns in the file's order.
    let names: Vec<&String> = json["columns"].as_object().unwrap().keys().collect();
    assert_eq!(names, ["x", "y", "z"]);
    for (_, c) in json["columns"].as_object().unwrap() {
        assert_eq!(
            keys(c),
            [
                "displacement_amplitude_m",
                "fundamental",
                "harmonics",
                "offset",
                "peaks",
                "rms"
            ]
        );
        assert_eq!(
            keys(&c["fundamental"]),
            [
                "amplitude",
                "amplitude_si",
                "amplitude_stderr",
                "freq_hz",
                "freq_hz_stderr",
                "phase_rad"
            ]
        );
        for list in ["harmonics", "peaks"] {
            let items = c[list].as_array().unwrap();
            assert!(!items.is_empty(), "{list}");
            for item in items {
                assert_eq!(keys(item), ["amplitude", "freq_hz"]);
            }
        }
    }
    // The text form keeps the documented key order and the recording's column order.
    let picked = ReadOptions {
        columns: vec!["z".into(), "x".into()],
        ..ReadOptions::default()
    };
    let r = read(data("recording.csv"), &picked).unwrap();
    let text = sulky_signal::analyse(&r, &Options::default())
        .unwrap()
        .to_json_string();
    let at = |key: &str| text.find(key).unwrap_or_else(|| panic!("{key} in {text}"));
    let order = [
        "\"samples\"",
        "\"duration_s\"",
        "\"sample_rate_hz\"",
        "\"uniform\"",
        "\"method\"",
        "\"columns\"",
        "\"z\"",
        "\"x\"",
    ];
    for w in order.windows(2) {
        assert!(at(w[0]) < at(w[1]), "{} before {}", w[0], w[1]);
    }
    let parsed: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(keys(&parsed["columns"]), ["x", "z"]);
}

#[test]
fn thesis_left_arm_stroke_is_0_409_ft() {
    // z in g: gravity, 230.23 ft/s² at 3.776 Hz, a harmonic, noise, a 3.9 mg quantiser, a
    // logger running at 90 to 102 Hz; one minute.
    let mut rng = SplitMix(2012);
    let t = jittered_times(&mut rng, 60.0);
    let amp_g = 230.23 * FOOT / STANDARD_GRAVITY; // 7.156 g
    let z: Vec<f64> = t
        .iter()
        .map(|&t| {
            let g = 1.0
                + amp_g * (TAU * 3.776 * t - 1.2).sin()
                + 0.9 * (TAU * 7.552 * t + 0.5).sin()
                + 0.1 * rng.normal();
            (g / 0.0039).round() * 0.0039
        })
        .collect();
    let options = Options {
        scale: Scale::G,
        band_hz: Some((1.0, 10.0)),
        ..Options::default()
    };
    let report = sulky_signal::analyse(&one("z", t, z), &options).unwrap();
    let c = &report.columns[0];
    let f = &c.fundamental;
    let stroke_ft = 230.23 / (TAU * 3.776f64).powi(2); // 0.409 ft
    eprintln!(
        "thesis: Δf = {:e} Hz, ΔA/A = {:e}, Δx/x = {:e}",
        f.freq_hz - 3.776,
        rel(f.amplitude, amp_g),
        rel(c.displacement_amplitude_m / FOOT, stroke_ft)
    );
    assert!((c.offset - 1.0).abs() < 0.01, "{}", c.offset);
    assert!((f.freq_hz - 3.776).abs() < 0.002, "{}", f.freq_hz);
    assert!(rel(f.amplitude, amp_g) < 0.005, "{} g", f.amplitude);
    assert!(
        rel(f.amplitude_si, 230.23 * FOOT) < 0.005,
        "{} m/s²",
        f.amplitude_si
    );
    assert!((stroke_ft - 0.409).abs() < 0.0005);
    assert!(rel(c.displacement_amplitude_m / FOOT, stroke_ft) < 0.01);
    assert!(
        rel(c.displacement_amplitude_m, 0.1247) < 0.01,
        "{} m",
        c.displacement_amplitude_m
    );
    assert!(c.spectrum.to_csv().starts_with("freq_hz,amplitude_g\n0,"));
    let text = report.to_text();
    assert!(
        text.contains("uneven, ") && text.contains("fundamental  3.77"),
        "{text}"
    );
}
