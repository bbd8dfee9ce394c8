//! Writes one sample of each chart into a folder, for looking at:
//! `cargo run -p sulky-plot --example samples -- /tmp/plots`.

use std::f64::consts::PI;
use std::path::PathBuf;

use sulky_plot::{
    Group, Series, bode, heat_map, time_series, time_series_each, time_series_groups,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "plots".into()));
    std::fs::create_dir_all(&dir)?;

    // A damped two-mass response, sampled at 1 kHz for 5 s.
    let t: Vec<f64> = (0..5000).map(|i| f64::from(i) * 1e-3).collect();
    let theta: Vec<f64> = t
        .iter()
        .map(|t| 0.12 * (-0.8 * t).exp() * (2.0 * PI * 1.7 * t).sin())
        .collect();
    let x1: Vec<f64> = t
        .iter()
        .map(|t| 0.004 * (-1.5 * t).exp() * (2.0 * PI * 6.2 * t).cos() + 0.001)
        .collect();
    let mut x2: Vec<f64> = t.iter().map(|t| 0.02 * t).collect();
    for v in &mut x2[2000..2100] {
        *v = f64::NAN;
    }
    let series = [
        Series::new("theta", "rad", &t, &theta),
        Series::new("x1", "m", &t, &x1),
        Series::new("x2", "m", &t, &x2),
    ];
    time_series(
        &dir.join("overview.png"),
        "Smart Sulky: free response",
        "t [s]",
        &series,
    )?;
    time_series_each(&dir, "Smart Sulky", "t [s]", &series)?;

    // Two lengths overlaid on one axis (with a legend above the plot) over an angle.
    let x1_far: Vec<f64> = x1.iter().map(|v| 3.0 * v).collect();
    time_series_groups(
        &dir.join("groups.png"),
        "Smart Sulky: lengths together",
        "t [s]",
        &[
            Group::new(vec![
                Series::new("x1", "m", &t, &x1),
                Series::new("x1 far", "m", &t, &x1_far),
                Series::new("x2", "m", &t, &x2),
            ]),
            Group::new(vec![Series::new("theta", "rad", &t, &theta)]),
        ],
    )?;

    // A million samples of a chirp, reduced per pixel column.
    let n = 1_000_000;
    let tl: Vec<f64> = (0..n).map(|i| f64::from(i) * 1e-5).collect();
    let chirp: Vec<f64> = tl
        .iter()
        .map(|t| (2.0 * PI * (1.0 + 4.0 * t) * t).sin())
        .collect();
    time_series(
        &dir.join("chirp.png"),
        "A million samples",
        "t [s]",
        &[Series::new("a", "m/s²", &tl, &chirp)],
    )?;

    // The SDOF frequency response, wn = 2π·5 Hz, ζ = 0.05.
    let f: Vec<f64> = (0..400)
        .map(|i| 10f64.powf(-1.0 + 3.0 * f64::from(i) / 399.0))
        .collect();
    let (mag, phase): (Vec<f64>, Vec<f64>) = f
        .iter()
        .map(|&f| {
            let r = f / 5.0;
            let re = 1.0 - r * r;
            let im = 2.0 * 0.05 * r;
            (1.0 / re.hypot(im), -im.atan2(re).to_degrees())
        })
        .unzip();
    bode(
        &dir.join("bode.png"),
        "Quarter car: body over road",
        &f,
        &mag,
        &phase,
    )?;

    // A sweep of stiffness and damping with a valley.
    let k: Vec<f64> = (0..40).map(|i| 1e4 + f64::from(i) * 1e3).collect();
    let c: Vec<f64> = (0..30).map(|j| 500.0 + f64::from(j) * 100.0).collect();
    let mut z = Vec::with_capacity(k.len() * c.len());
    for &cj in &c {
        for &ki in &k {
            let a = (ki - 3.1e4) / 1e4;
            let b = (cj - 2000.0) / 800.0;
            z.push(0.02 + 0.01 * (a * a + b * b) + 0.004 * (3.0 * a).sin());
        }
    }
    heat_map(
        &dir.join("sweep.png"),
        "RMS body acceleration over the sweep",
        "k [N/m]",
        &k,
        "c [N·s/m]",
        &c,
        "RMS [m/s²]",
        &z,
    )?;
    // A resonance: amplitude over four decades, coloured by log10.
    let w: Vec<f64> = (0..60).map(|i| 5.0 + f64::from(i) * 0.5).collect();
    let zeta: Vec<f64> = (0..30).map(|j| 0.001 + f64::from(j) * 0.01).collect();
    let mut amplitude = Vec::with_capacity(w.len() * zeta.len());
    for &z in &zeta {
        for &wi in &w {
            let r: f64 = wi / 20.0;
            amplitude.push(0.01 / ((1.0 - r * r).powi(2) + (2.0 * z * r).powi(2)).sqrt());
        }
    }
    heat_map(
        &dir.join("resonance.png"),
        "Steady-state amplitude",
        "w [rad/s]",
        &w,
        "zeta",
        &zeta,
        "amplitude(x) [m]",
        &amplitude,
    )?;
    println!("wrote {}", dir.display());
    Ok(())
}
