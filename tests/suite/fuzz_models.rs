//! Random *valid* models pushed through check → eom → modes → simulate → frf, on the harness
//! of `fuzz.rs` (its seed, time budget, failure files and exit-code contract).

use std::time::Instant;

use crate::common::scratch;
use crate::fuzz::{
    PROCESS_LIMIT, Rng, budget, command_line, contract, failed, load_cleanly, report, sulky_limited,
};

// ---------------------------------------------------------------------------------------
// Random valid models
// ---------------------------------------------------------------------------------------

/// A random valid model: point masses and inertias on springs and dampers to each other, to
/// the ground and to a moving base, sometimes a family chained by `for`, sometimes a force;
/// values spread over many decades (and now and then zero or subnormal, which `check` must
/// judge). Returns the text, a coordinate and the input that drives it.
fn random_model(rng: &mut Rng) -> (String, String, String) {
    let n = 1 + rng.below(4);
    let rotational = rng.chance(0.3);
    let (unit, mass_kind, mass_unit, k_unit, c_unit) = if rotational {
        ("rad", "inertia", "kg*m^2", "N*m/rad", "N*m*s/rad")
    } else {
        ("m", "mass", "kg", "N/m", "N*s/m")
    };
    let mut params = String::new();
    let mut coords = String::new();
    let mut comps = String::new();
    let value = |rng: &mut Rng, lo: f64, hi: f64| -> String {
        match rng.below(40) {
            0 => "0".into(),
            1 => "1e-310".into(),
            _ => format!("{:e}", rng.log_uniform(lo, hi)),
        }
    };
    let names: Vec<String> = (1..=n).map(|i| format!("q{i}")).collect();
    for (i, q) in names.iter().enumerate() {
        let x0 = if rng.chance(0.5) {
            rng.log_uniform(-4.0, 0.0)
        } else {
            0.0
        };
        coords += &format!("  {q}: {{unit: {unit}, initial: {x0:e}}}\n");
        if !rng.chance(0.1) {
            // Positive (zero is a load error), now and then tiny or subnormal.
            let m = match rng.below(40) {
                0 => "1e-300".to_string(),
                1 => "5e-324".to_string(),
                _ => format!("{:e}", rng.log_uniform(-3.0, 3.0)),
            };
            params += &format!("  m{i}: {m} [{mass_unit}]\n");
            comps += &format!("  - {{type: {mass_kind}, coordinate: {q}, value: m{i}}}\n");
        }
        let other = if i > 0 && rng.chance(0.6) {
            names[rng.below(i)].clone()
        } else if rng.chance(0.5) {
            "u".to_string()
        } else {
            "0".to_string()
        };
        params += &format!("  k{i}: {} [{k_unit}]\n", value(rng, -2.0, 9.0));
        comps += &format!("  - {{type: spring, between: [{q}, {other}], stiffness: k{i}}}\n");
        if rng.chance(0.6) {
            params += &format!("  c{i}: {} [{c_unit}]\n", value(rng, -3.0, 4.0));
            comps += &format!("  - {{type: damper, between: [{q}, {other}], coefficient: c{i}}}\n");
        }
    }
    if !rotational && rng.chance(0.3) {
        let count = 2 + rng.below(5);
        params += &format!(
            "  N: {count}\n  kz: {} [N/m]\n  mz: {:e} [kg]\n",
            value(rng, 0.0, 6.0),
            rng.log_uniform(-2.0, 2.0)
        );
        coords += "  z: {count: N, unit: m}\n";
        comps += "  - {type: mass, for: i in 1..N, coordinate: \"z[i]\", value: mz}\n";
        comps += "  - {type: spring, for: i in 1..N-1, between: [\"z[i]\", \"z[i+1]\"], stiffness: kz}\n";
        comps += "  - {type: spring, between: [\"z[1]\", q1], stiffness: kz}\n";
    }
    if !rotational && rng.chance(0.3) {
        params += &format!("  F0: {} [N]\n", value(rng, -1.0, 3.0));
        comps += &format!(
            "  - {{type: force, at: {}, value: F0*sin(w*t)}}\n",
            rng.pick(&names)
        );
    }
    let text = format!(
        "sulky: 1\nname: random\nparameters:\n  A: {:e} [{unit}]\n  w: {:e} [rad/s]\n{params}coordinates:\n{coords}inputs:\n  u: A*sin(w*t)\ncomponents:\n{comps}",
        rng.log_uniform(-4.0, -1.0),
        rng.log_uniform(-1.0, 3.0),
    );
    (text, rng.pick(&names).clone(), "u".into())
}

#[test]
fn random_valid_models_go_through_the_whole_pipeline() {
    let dir = scratch("fuzz-valid");
    let mut rng = Rng::new(3);
    let started = Instant::now();
    let (mut runs, mut accepted) = (0u64, 0u64);
    while started.elapsed() < budget() {
        let (text, output, input) = random_model(&mut rng);
        if load_cleanly(&text) != Ok(true) {
            failed("valid", runs, &text, "a generated model did not load");
        }
        std::fs::write(dir.join("m.yaml"), &text).unwrap();
        let method = rng
            .pick(&["auto", "exact", "dopri5", "rodas4", "newmark", "hht"])
            .to_string();
        let commands: [Vec<String>; 5] = [
            vec!["check".into(), "m.yaml".into()],
            vec![
                "eom".into(),
                "m.yaml".into(),
                "--format".into(),
                "json".into(),
            ],
            vec!["modes".into(), "m.yaml".into()],
            [
                "simulate",
                "m.yaml",
                "--t-end",
                "0.02",
                "--dt",
                "1e-3",
                "--max-steps",
                "20000",
                "--method",
                &method,
                "-o",
                "out.csv",
            ]
            .map(String::from)
            .to_vec(),
            [
                "frf", "m.yaml", "--input", &input, "--output", &output, "--points", "20",
            ]
            .map(String::from)
            .to_vec(),
        ];
        let mut check_code = 0;
        for args in &commands {
            let o = sulky_limited(args, &dir, PROCESS_LIMIT);
            match contract(o.as_ref(), PROCESS_LIMIT) {
                Ok(code) if args[0] == "check" => {
                    check_code = code;
                    if code == 0 {
                        accepted += 1;
                    }
                }
                Ok(_) => {}
                Err(why) => failed(
                    "valid",
                    runs,
                    &text,
                    &format!("{}: {why}", command_line(args)),
                ),
            }
            if check_code != 0 {
                // A model `check` rejects (no dynamics, say) stops there, as a user's would.
                break;
            }
        }
        runs += 1;
    }
    report("random valid models", runs, accepted, started);
}
