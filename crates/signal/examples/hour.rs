//! Times the analysis of one hour of three-axis data at 100 Hz (360 000 samples × 3):
//! `cargo run --release -p sulky-signal --example hour`.
//!
//! Two recordings: uniform at exactly 100 Hz, and jittered between 90 and 102 Hz (which adds
//! the cubic resampling). Each is analysed (spectrum, peaks, sine fit of every axis) and each
//! axis is integrated to displacement in the frequency domain.

use std::f64::consts::TAU;
use std::time::Instant;

use sulky_signal::{Channel, Integration, Options, Recording, Scale, analyse, integrate};

/// A small deterministic generator (splitmix64), uniform in [0, 1).
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

fn recording(t: Vec<f64>, state: &mut u64) -> Recording {
    let axes = [("x", 0.3, 3.776), ("y", 0.5, 3.776), ("z", 7.156, 3.776)];
    let channels = axes
        .iter()
        .map(|&(name, a, f)| Channel {
            name: name.to_string(),
            values: t
                .iter()
                .map(|&t| {
                    let offset = if name == "z" { 1.0 } else { 0.0 };
                    offset
                        + a * (TAU * f * t).sin()
                        + 0.1 * a * (TAU * 2.0 * f * t + 0.3).sin()
                        + 0.05 * (uniform(state) - 0.5)
                })
                .collect(),
        })
        .collect();
    Recording::new("hour", "t", t, channels).expect("a valid recording")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n = 360_000;
    let mut state = 1;
    let uniform_t: Vec<f64> = (0..n).map(|k| k as f64 / 100.0).collect();
    let mut jittered_t = vec![0.0];
    for k in 1..n {
        let dt = 1.0 / 102.0 + (1.0 / 90.0 - 1.0 / 102.0) * uniform(&mut state);
        jittered_t.push(jittered_t[k - 1] + dt);
    }
    let options = Options {
        scale: Scale::G,
        band_hz: Some((1.0, 10.0)),
        ..Options::default()
    };
    let band = Integration::FrequencyDomain {
        low_hz: 1.0,
        high_hz: 20.0,
    };
    for (label, t) in [
        ("uniform 100 Hz", uniform_t),
        ("jittered 90–102 Hz", jittered_t),
    ] {
        let rec = recording(t, &mut state);
        let start = Instant::now();
        let report = analyse(&rec, &options)?;
        let analysed = start.elapsed();
        for ch in &rec.channels {
            integrate(&rec.time_s, &ch.values, &band)?;
        }
        let total = start.elapsed();
        let z = &report.columns[2];
        println!(
            "{label}: {} samples × 3: analyse {:.3} s, + integration {:.3} s = {:.3} s; z: {:.6} Hz, {:.5} g, {} LM iterations",
            rec.len(),
            analysed.as_secs_f64(),
            (total - analysed).as_secs_f64(),
            total.as_secs_f64(),
            z.fundamental.freq_hz,
            z.fundamental.amplitude,
            z.fit.iterations
        );
    }
    Ok(())
}
