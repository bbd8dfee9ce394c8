//! A road profile tabulated against distance and read at the car's own position (`of: x`):
//! the same car over the same road written as an expression, and the difference shrinking as
//! the spline's error does, O(d⁴) in the sample spacing d.

use crate::common;

use sulky_ode::{Method, Settings, simulate};

/// A quarter-car rolling freely at 10 m/s over a road of height `road`: either the input
/// below (a table) or an expression of x.
fn car(road: &str, inputs: &str) -> String {
    format!(
        "sulky: 1
name: car
units: none
parameters: {{M: 250, mw: 35, ks: 16000, cs: 1000, kt: 160000, h: 0.02, L: 7}}
coordinates:
  x: {{initial: 0, rate: 10}}
  zb: {{initial: 0}}
  zw: {{initial: 0}}
{inputs}
components:
  - {{type: mass, coordinate: x, value: M + mw}}
  - {{type: mass, coordinate: zb, value: M}}
  - {{type: mass, coordinate: zw, value: mw}}
  - {{type: spring, between: [zb, zw], stiffness: ks}}
  - {{type: damper, between: [zb, zw], coefficient: cs}}
  - {{type: spring, between: [zw, \"{road}\"], stiffness: kt}}
"
    )
}

/// The end state [x, zb, zw, x', zb', zw'] after 2 s.
fn end_state(text: &str) -> Vec<f64> {
    let mut eqs = common::equations_text(text);
    let mut mech = sulky_system::Mechanical::new(&mut eqs).unwrap();
    let settings = Settings {
        method: Method::Dopri5,
        t_end: 2.0,
        rtol: Some(1e-12),
        atol: Some(1e-14),
        ..Settings::default()
    };
    let sim = simulate(&mut mech, &settings, &mut |_| {}).unwrap();
    let n = sim.t.len();
    sim.states[(n - 1) * 6..].to_vec()
}

#[test]
fn a_tabulated_profile_converges_to_the_analytic_road_at_the_spline_s_order() {
    let analytic = end_state(&car("h*sin(2*pi*x/L)", ""));
    let dir = std::env::temp_dir().join(format!("sulky-profile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut errors = Vec::new();
    for spacing in [0.5, 0.25, 0.125] {
        let file = dir.join(format!("road-{spacing}.csv"));
        let mut csv = String::from("distance,height\n");
        let samples = (40.0 / spacing) as usize;
        for i in 0..=samples {
            let x = i as f64 * spacing;
            csv += &format!(
                "{x},{}\n",
                0.02 * (2.0 * std::f64::consts::PI * x / 7.0).sin()
            );
        }
        std::fs::write(&file, csv).unwrap();
        let inputs = format!(
            "inputs:\n  road: {{table: \"{}\", of: x, argument: distance, column: height, unit: \"1\"}}",
            file.display()
        );
        let tabulated = end_state(&car("road", &inputs));
        let error = tabulated
            .iter()
            .zip(&analytic)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        errors.push(error);
    }
    std::fs::remove_dir_all(&dir).ok();
    // The car moved over 20 m of road and the wheel follows it: not a trivial agreement.
    assert!(
        analytic[0] > 19.0 && analytic[2].abs() > 1e-3,
        "{analytic:?}"
    );
    assert!(errors[2] < 1e-6, "{errors:?}");
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(order > 3.5, "observed order {order:.2}: {errors:?}");
    }
}
