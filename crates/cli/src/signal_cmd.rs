//! `sulky signal`: an accelerometer recording analysed by sulky-signal, with its files.
//!
//! The steps: read the settings (every one checked before the file is read: a usage error,
//! exit 2), read the recording (its faults located by row and column, exit 1), [`analyse`] it
//! (a recording without a usable line: exit 4), print the report (text or JSON), then write
//! what was asked, each file through a temporary file renamed into place: the spectra, the
//! spectrogram, the plot, the integrated motion, and the `inputs:` line for a model.

use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::path::Path;

use sulky_signal::{
    ColumnRef, FOOT, Integration, MAX_HARMONICS, Options, ReadOptions, Recording, Report, Scale,
    SignalError, Window, analyse, integrate, resample, sampling, spectrogram,
};

use crate::Failure;
use crate::args::{Format, SignalArgs};
use crate::output::{EXIT_USAGE, write_atomic, write_via};

/// Exit code of an analysis that found nothing to fit (no line in the band, a fit that failed).
const EXIT_ANALYSIS: u8 = 4;

/// The spectrogram's segment (samples) and hop: about 2.6 s and 0.33 s at 100 Hz, a
/// frequency resolution of Fs/256 (0.39 Hz at 100 Hz).
const SEGMENT: usize = 256;
const HOP: usize = 32;

/// How much of the recording `--plot` shows: its first seconds, where the samples and the
/// fitted lines can be told apart.
const PLOT_SECONDS: f64 = 5.0;

/// The recording's file name, for titles.
fn file_name(recording: &Recording) -> String {
    Path::new(&recording.source).file_name().map_or_else(
        || recording.source.clone(),
        |n| n.to_string_lossy().into_owned(),
    )
}

fn usage(message: impl std::fmt::Display) -> Failure {
    Failure {
        code: EXIT_USAGE,
        message: format!("error: {message}"),
    }
}

pub(crate) fn signal(args: &SignalArgs) -> Result<(), Failure> {
    if args.format == Format::Latex {
        return Err(usage(
            "`sulky signal` writes a text report (--format text) or JSON, not LaTeX",
        ));
    }
    crate::output::refuse_overwriting_inputs(
        &[
            ("--spectrum", args.spectrum.as_deref()),
            ("--spectrogram", args.spectrogram.as_deref()),
            ("--plot", args.plot.as_deref()),
            ("--integrate", args.integrate.as_deref()),
        ],
        &[&args.recording],
    )?;
    let options = options(args)?;
    let (metres_per_unit, unit) = match args.unit.as_str() {
        "m" => (1.0, "m"),
        "ft" => (FOOT, "ft"),
        other => return Err(usage(format!("--unit {other}: give m or ft"))),
    };
    if let Some(name) = &args.input
        && !is_name(name)
    {
        return Err(usage(format!(
            "--input {name}: an input's name is a letter or `_` followed by letters, digits or `_`, such as x1"
        )));
    }
    let recording = read(args)?;
    for w in &recording.warnings {
        eprintln!("warning: {w}");
    }
    let single = args.input.is_some() || args.integrate.is_some();
    if single && recording.channels.len() != 1 {
        let names: Vec<&str> = recording.channels.iter().map(|c| c.name.as_str()).collect();
        return Err(usage(format!(
            "--input and --integrate take one column, and {} are analysed: choose one with --column, such as --column {}",
            names.join(", "),
            names.last().copied().unwrap_or("z")
        )));
    }
    let report = analyse(&recording, &options).map_err(|e| match e {
        SignalError::NoPeak { .. } | SignalError::Fit { .. } | SignalError::Flat { .. } => {
            Failure {
                code: EXIT_ANALYSIS,
                message: format!("error: {e}"),
            }
        }
        SignalError::Settings(_) | SignalError::Unit(_) | SignalError::Factor(_) => usage(e),
        e => Failure::error(format!("error: {e}")),
    })?;
    match args.format {
        Format::Json => crate::outln!("{}", report.to_json_string()),
        _ => crate::out!("{}", report.to_text()),
    }
    if let Some(path) = &args.spectrum {
        crate::binary::write_csv_or_binary(path, &spectra_csv(&report))?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &args.spectrogram {
        write_spectrogram(path, &recording, &report)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        write_plot(path, &recording, &report)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &args.integrate {
        write_integrated(path, &recording, &report, &options)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(name) = &args.input {
        let line = input_line(name, &report, metres_per_unit, unit);
        eprintln!(
            "the displacement whose second derivative is the fitted fundamental (a = A·sin(ωt + φ) gives x = −A/ω²·sin(ωt + φ)), for the model's `inputs:`:"
        );
        crate::outln!("{line}");
    }
    Ok(())
}

/// The analysis settings from the flags, each checked (exit 2) before the file is read.
fn options(args: &SignalArgs) -> Result<Options, Failure> {
    let scale: Scale = args
        .scale
        .parse()
        .map_err(|e| usage(format!("--scale {}: {e}", args.scale)))?;
    let window: Window = args
        .window
        .parse()
        .map_err(|e| usage(format!("--window {}: {e}", args.window)))?;
    let band_hz = args.band.as_deref().map(band).transpose()?;
    if args.harmonics > MAX_HARMONICS {
        return Err(usage(format!(
            "--harmonics {}: at most {MAX_HARMONICS}",
            args.harmonics
        )));
    }
    for (flag, n) in [("--pad", args.pad), ("--welch", args.welch)] {
        if n.is_some_and(|n| n < 4) {
            return Err(usage(format!("{flag} takes at least 4 samples")));
        }
    }
    let options = Options {
        scale,
        band_hz,
        harmonics: args.harmonics,
        window,
        padded_len: args.pad,
        welch_segment: args.welch,
        ..Options::default()
    };
    // Every range was checked above with its flag; what the library checks besides (a scale
    // factor that is not positive) is said in its words.
    options.validate().map_err(usage)?;
    Ok(options)
}

/// `LOW..HIGH` in Hz.
fn band(text: &str) -> Result<(f64, f64), Failure> {
    let bad = || {
        usage(format!(
            "--band {text}: write LOW..HIGH in Hz with 0 <= LOW < HIGH, such as --band 1..10"
        ))
    };
    let (low, high) = text.split_once("..").ok_or_else(bad)?;
    let (low, high): (f64, f64) = (
        low.trim().parse().map_err(|_| bad())?,
        high.trim().parse().map_err(|_| bad())?,
    );
    if !(low >= 0.0 && high > low && high.is_finite()) {
        return Err(bad());
    }
    Ok((low, high))
}

fn is_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The recording, within the input size limit (`--max-input`).
fn read(args: &SignalArgs) -> Result<Recording, Failure> {
    let path = &args.recording;
    let limit = crate::model_cmd::max_input();
    if let Ok(meta) = std::fs::metadata(path)
        && meta.is_file()
        && meta.len() > limit
    {
        return Err(Failure::error(format!(
            "error: `{}` is {:.1} MiB, above the limit of {} MiB for an input file\n  = help: is it the right file? `--max-input MIB` raises the limit",
            path.display(),
            meta.len() as f64 / f64::from(1u32 << 20),
            limit >> 20
        )));
    }
    let read = ReadOptions {
        time: args.time.as_deref().map(column),
        columns: args.columns.iter().map(|c| column(c)).collect(),
        sheet: args.sheet.clone(),
        min_samples: None,
    };
    sulky_signal::read(path, &read).map_err(|e| Failure::error(format!("error: {e}")))
}

fn column(text: &str) -> ColumnRef {
    match text.parse() {
        Ok(c) => c,
        Err(never) => match never {},
    }
}

/// `freq_hz` and one amplitude column per analysed column (the spectra share their bins: the
/// same samples, window and padding).
fn spectra_csv(report: &Report) -> String {
    let unit = report.scale.unit();
    let mut out = String::from("freq_hz");
    for c in &report.columns {
        let _ = write!(out, ",{}_{}", c.name, unit_tag(unit));
    }
    out.push('\n');
    let Some(first) = report.columns.first() else {
        return out;
    };
    for (k, f) in first.spectrum.freq_hz.iter().enumerate() {
        let _ = write!(out, "{f}");
        for c in &report.columns {
            let _ = write!(out, ",{}", c.spectrum.amplitude[k]);
        }
        out.push('\n');
    }
    out
}

/// A unit as a header can hold it: `m/s^2` → `m_s2`, `g` → `g`.
fn unit_tag(unit: &str) -> String {
    unit.replace('/', "_").replace('^', "").replace('²', "2")
}

/// The first column on the uniform grid the analysis used: the samples themselves, or their
/// cubic resampling at the median rate.
fn uniform(recording: &Recording, column: usize) -> Result<(Vec<f64>, Vec<f64>, f64), Failure> {
    let t = &recording.time_s;
    let y = &recording.channels[column].values;
    let s = sampling(t).map_err(|e| Failure::error(format!("error: {e}")))?;
    if s.uniform {
        return Ok((t.clone(), y.clone(), s.mean_hz));
    }
    let r = resample(t, &[y.as_slice()], s.median_hz)
        .map_err(|e| Failure::error(format!("error: {e}")))?;
    let times = r.times();
    Ok((
        times,
        r.values.into_iter().next().unwrap_or_default(),
        r.rate_hz,
    ))
}

fn write_spectrogram(path: &Path, recording: &Recording, report: &Report) -> Result<(), Failure> {
    let (t, y, fs) = uniform(recording, 0)?;
    let y = sulky_signal::detrend(&t, &y);
    let segment = SEGMENT.min(y.len());
    let mut s = spectrogram(&y, fs, t[0], segment, HOP.min(segment))
        .map_err(|e| Failure::error(format!("error: --spectrogram: {e}")))?;
    s.unit = unit_tag(report.scale.unit());
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
        || crate::binary::Binary::of(path).is_some()
    {
        return crate::binary::write_csv_or_binary(path, &s.to_csv());
    }
    // The heat map's z runs along x (time) within each y (frequency) row.
    let (nt, nf) = (s.times_s.len(), s.freq_hz.len());
    let mut z = vec![0.0; nt * nf];
    for i in 0..nt {
        for (k, &a) in s.frame(i).iter().enumerate() {
            z[k * nt + i] = a;
        }
    }
    let name = &recording.channels[0].name;
    let title = format!(
        "{}: spectrogram of {name} (Hann, {segment} samples, Fs {:.2} Hz)",
        file_name(recording),
        fs
    );
    write_via(path, |tmp| {
        sulky_plot::heat_map(
            tmp,
            &title,
            "t [s]",
            &s.times_s,
            "f [Hz]",
            &s.freq_hz,
            &format!("|{name}| [{}]", report.scale.unit()),
            &z,
        )
        .map(|_| ())
    })
}

fn write_plot(path: &Path, recording: &Recording, report: &Report) -> Result<(), Failure> {
    let unit = report.scale.unit();
    let end = recording
        .time_s
        .partition_point(|&t| t <= recording.time_s[0] + PLOT_SECONDS);
    let t = &recording.time_s[..end];
    let fitted: Vec<(String, Vec<f64>)> = report
        .columns
        .iter()
        .map(|c| {
            (
                format!("{} fitted", c.name),
                t.iter().map(|&t| c.fit.eval(t)).collect(),
            )
        })
        .collect();
    let groups: Vec<sulky_plot::Group<'_>> = recording
        .channels
        .iter()
        .zip(&fitted)
        .map(|(ch, (name, y))| {
            sulky_plot::Group::new(vec![
                sulky_plot::Series::new(&ch.name, unit, t, &ch.values[..end]),
                sulky_plot::Series::new(name, unit, t, y),
            ])
        })
        .collect();
    let title = format!(
        "{}: recorded and fitted, the first {} s",
        file_name(recording),
        sulky_expr::shortest(t[t.len() - 1] - t[0])
    );
    write_via(path, |tmp| {
        sulky_plot::time_series_groups(tmp, &title, "t [s]", &groups).map(|_| ())
    })
}

/// The frequency-domain double integration of the one column, in SI: the band given, or from
/// half the fundamental to the Nyquist frequency (the drift and the bias below, nothing above
/// to lose).
fn write_integrated(
    path: &Path,
    recording: &Recording,
    report: &Report,
    options: &Options,
) -> Result<(), Failure> {
    let column = &report.columns[0];
    let k = report.scale.factor();
    let a: Vec<f64> = recording.channels[0].values.iter().map(|v| v * k).collect();
    let nyquist = report.sample_rate_hz.median / 2.0;
    let (low_hz, high_hz) = options
        .band_hz
        .unwrap_or((column.fundamental.freq_hz / 2.0, nyquist));
    let done = integrate(
        &recording.time_s,
        &a,
        &Integration::FrequencyDomain {
            low_hz: low_hz.max(f64::MIN_POSITIVE),
            high_hz: high_hz.min(nyquist),
        },
    )
    .map_err(|e| Failure::error(format!("error: --integrate: {e}")))?;
    let mut out = String::with_capacity(64 * done.time_s.len() + 40);
    out.push_str("t_s,a_m_s2,v_m_s,x_m\n");
    for i in 0..done.time_s.len() {
        let _ = writeln!(
            out,
            "{},{},{},{}",
            done.time_s[i], done.acceleration[i], done.velocity[i], done.displacement[i]
        );
    }
    eprintln!(
        "note: integrated in the frequency domain between {} and {} Hz{}",
        sulky_expr::shortest(low_hz),
        sulky_expr::shortest(high_hz.min(nyquist)),
        if report.uniform {
            String::new()
        } else {
            format!(
                ", on the cubic resampling at {} Hz",
                sulky_expr::shortest(report.sample_rate_hz.median)
            )
        }
    );
    write_atomic(path, out.as_bytes())
}

/// `NAME: -X [UNIT]*sin(W [rad/s]*t + PHI)`: the displacement whose second derivative is the
/// fitted fundamental A·sin(ωt + φ) (in SI), X = A/ω².
fn input_line(name: &str, report: &Report, metres_per_unit: f64, unit: &str) -> String {
    let f = &report.columns[0].fundamental;
    let omega = TAU * f.freq_hz;
    let x = f.amplitude_si / (omega * omega) / metres_per_unit;
    let phase = if f.phase_rad.abs() < 5e-5 {
        String::new()
    } else if f.phase_rad < 0.0 {
        format!(" - {}", significant(-f.phase_rad, 4))
    } else {
        format!(" + {}", significant(f.phase_rad, 4))
    };
    format!(
        "{name}: -{} [{unit}]*sin({} [rad/s]*t{phase})",
        significant(x, 4),
        significant(omega, 5)
    )
}

/// `x` to `digits` significant digits, without an exponent for the sizes a model writes.
fn significant(x: f64, digits: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return sulky_expr::shortest(x);
    }
    let decimals = (digits - 1 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_read_and_refuse() {
        assert_eq!(band("1..10").ok(), Some((1.0, 10.0)));
        assert_eq!(band(" 0.5 .. 8").ok(), Some((0.5, 8.0)));
        for bad in ["10..1", "1-10", "..3", "a..b", "-1..3", "1..inf"] {
            let e = band(bad).unwrap_err();
            assert_eq!(e.code, EXIT_USAGE, "{bad}");
            assert!(e.message.contains("--band"), "{}", e.message);
        }
    }

    #[test]
    fn numbers_keep_their_significant_digits() {
        assert_eq!(significant(0.40906, 4), "0.4091");
        assert_eq!(significant(23.7253, 5), "23.725");
        assert_eq!(significant(1234.6, 4), "1235");
        assert_eq!(significant(0.7, 4), "0.7");
        assert!(is_name("x1") && is_name("_a") && !is_name("1x") && !is_name("x-1"));
    }
}
