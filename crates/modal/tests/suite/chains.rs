//! Chains of equal masses and springs against their analytic frequencies:
//! fixed–fixed ω_j = 2√(k/m)·sin(jπ/(2(n+1))), fixed–free ω_j = 2√(k/m)·sin((2j−1)π/(2(2n+1))).

use std::f64::consts::PI;

use faer::Mat;
use sulky_modal::{
    Class, Method, Settings, System, analyse, lowest_undamped_modes, undamped_modes,
};

const K: f64 = 1000.0;
const M: f64 = 2.5;

/// K and M of a chain: `free_end` leaves the last mass without its spring to the ground.
fn chain(n: usize, free_end: bool, damping: Option<(f64, f64)>) -> System {
    let names: Vec<String> = (1..=n).map(|i| format!("x[{i}]")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut k = vec![vec![0.0; n]; n];
    for i in 0..n {
        k[i][i] = 2.0 * K;
        if i + 1 < n {
            k[i][i + 1] = -K;
            k[i + 1][i] = -K;
        }
    }
    if free_end {
        k[n - 1][n - 1] = K;
    }
    let m: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { M } else { 0.0 }).collect())
        .collect();
    let c = match damping {
        None => vec![vec![0.0; n]; n],
        Some((a, b)) => (0..n)
            .map(|i| (0..n).map(|j| a * m[i][j] + b * k[i][j]).collect())
            .collect(),
    };
    let dense = |a: &[Vec<f64>]| Mat::from_fn(n, n, |i, j| a[i][j]);
    System::from_dense(
        "chain",
        &refs,
        dense(&m).as_ref(),
        dense(&c).as_ref(),
        dense(&k).as_ref(),
    )
    .unwrap()
}

fn analytic(n: usize, free_end: bool, j: usize) -> f64 {
    let arg = if free_end {
        (2 * j - 1) as f64 * PI / (2.0 * (2 * n + 1) as f64)
    } else {
        j as f64 * PI / (2.0 * (n + 1) as f64)
    };
    2.0 * (K / M).sqrt() * arg.sin()
}

fn check_undamped(n: usize) {
    for free_end in [false, true] {
        let sys = chain(n, free_end, None);
        let modes = undamped_modes(&sys).unwrap();
        let w = modes.natural_frequencies();
        for j in 1..=n {
            let exact = analytic(n, free_end, j);
            let got = w[j - 1].unwrap();
            assert!(
                ((got - exact) / exact).abs() < 1e-10,
                "n = {n}, free end {free_end}, mode {j}: {got} vs {exact}"
            );
        }
        // ΦᵀMΦ = I and ΦᵀKΦ = diag(ω²), relative to the largest ω².
        let phi = &modes.shapes;
        let top = modes.omega_squared[n - 1];
        let kd = Mat::from_fn(n, n, |i, j| {
            if i == j {
                if free_end && i == n - 1 { K } else { 2.0 * K }
            } else if i.abs_diff(j) == 1 {
                -K
            } else {
                0.0
            }
        });
        let md = Mat::from_fn(n, n, |i, j| if i == j { M } else { 0.0 });
        let pm = phi.transpose() * (&md * phi);
        let pk = phi.transpose() * (&kd * phi);
        for a in 0..n {
            for b in 0..n {
                let id = if a == b { 1.0 } else { 0.0 };
                assert!(
                    (pm[(a, b)] - id).abs() < 1e-10,
                    "ΦᵀMΦ[{a}][{b}] = {}",
                    pm[(a, b)]
                );
                let d = if a == b { modes.omega_squared[a] } else { 0.0 };
                assert!(
                    (pk[(a, b)] - d).abs() < 1e-10 * top,
                    "ΦᵀKΦ[{a}][{b}] = {}",
                    pk[(a, b)]
                );
            }
        }
    }
}

#[test]
fn chains_of_2_and_10_match_the_analytic_frequencies() {
    check_undamped(2);
    check_undamped(10);
}

#[test]
fn a_chain_of_100_matches_the_analytic_frequencies() {
    check_undamped(100);
}

#[test]
fn a_chain_of_1000_matches_the_analytic_frequencies() {
    check_undamped(1000);
}

#[test]
fn the_modes_command_classes_an_undamped_chain_as_undamped() {
    let sys = chain(10, false, None);
    let a = analyse(&sys, &Settings::default()).unwrap();
    assert_eq!(a.eigenvalues.len(), 20);
    assert!(a.modes.iter().all(|m| m.class == Class::Undamped));
    for (j, m) in a.modes.iter().enumerate() {
        let exact = analytic(10, false, j + 1);
        assert!((m.natural_frequency.unwrap() - exact).abs() < 1e-10 * exact);
    }
}

#[test]
fn proportional_damping_gives_the_textbook_damping_ratios() {
    // C = aM + bK: ζ_j = a/(2ω_j) + bω_j/2.
    let (a, b) = (0.8, 2e-4);
    for n in [2, 10, 40] {
        let sys = chain(n, true, Some((a, b)));
        let analysis = analyse(&sys, &Settings::default()).unwrap();
        assert_eq!(analysis.method, Method::ClassicallyDamped);
        assert_eq!(analysis.eigenvalues.len(), 2 * n);
        let mut oscillating: Vec<_> = analysis
            .modes
            .iter()
            .filter(|m| m.natural_frequency.is_some())
            .collect();
        oscillating.sort_by(|p, q| {
            p.natural_frequency
                .partial_cmp(&q.natural_frequency)
                .unwrap()
        });
        assert_eq!(oscillating.len(), n, "every mode is underdamped here");
        for (j, m) in oscillating.iter().enumerate() {
            let w = analytic(n, true, j + 1);
            let zeta = a / (2.0 * w) + b * w / 2.0;
            assert_eq!(m.class, Class::Stable);
            assert!(
                (m.natural_frequency.unwrap() - w).abs() < 1e-10 * w,
                "n = {n}, mode {j}: ω {} vs {w}",
                m.natural_frequency.unwrap()
            );
            assert!(
                (m.damping_ratio.unwrap() - zeta).abs() < 1e-10,
                "n = {n}, mode {j}: ζ {} vs {zeta}",
                m.damping_ratio.unwrap()
            );
        }
    }
}

#[test]
fn heavy_stiffness_proportional_damping_overdamps_the_upper_modes() {
    // C = bK with ζ_j = bω_j/2: the modes above ω = 2/b have two real eigenvalues
    // λ = −ω(ζ ± √(ζ² − 1)) each, the ones below oscillate.
    let (n, b) = (400, 0.1);
    let sys = chain(n, false, Some((0.0, b)));
    let analysis = analyse(&sys, &Settings::default()).unwrap();
    assert_eq!(analysis.method, Method::ClassicallyDamped);
    let mut expected_real = Vec::new();
    let mut expected_pairs = Vec::new();
    for j in 1..=n {
        let w = analytic(n, false, j);
        let zeta = b * w / 2.0;
        if zeta < 1.0 {
            expected_pairs.push((w, zeta));
        } else {
            let root = (zeta * zeta - 1.0).sqrt();
            expected_real.extend([-w * (zeta - root), -w * (zeta + root)]);
        }
    }
    assert!(expected_pairs.len() > 5 && expected_real.len() > 10);
    let pairs: Vec<(f64, f64)> = analysis
        .modes
        .iter()
        .filter_map(|m| Some((m.natural_frequency?, m.damping_ratio?)))
        .collect();
    assert_eq!(pairs.len(), expected_pairs.len());
    for ((w, z), (ew, ez)) in pairs.iter().zip(&expected_pairs) {
        assert!((w - ew).abs() < 1e-10 * ew, "ω {w} against {ew}");
        assert!((z - ez).abs() < 1e-10, "ζ {z} against {ez}");
    }
    let mut real: Vec<f64> = analysis
        .modes
        .iter()
        .filter(|m| m.natural_frequency.is_none())
        .map(|m| m.eigenvalue.unwrap().re)
        .collect();
    real.sort_by(f64::total_cmp);
    expected_real.sort_by(f64::total_cmp);
    assert_eq!(real.len(), expected_real.len());
    for (x, e) in real.iter().zip(&expected_real) {
        assert!((x - e).abs() < 1e-9 * e.abs(), "λ {x} against {e}");
        assert!(*x < 0.0);
    }
}

#[test]
fn one_dashpot_beside_proportional_damping_takes_the_state_matrix() {
    // The same chain with one more dashpot to ground at its first mass: C no longer
    // commutes with M⁻¹K, so the shortcut must decline.
    let n = 30;
    let sys = chain(n, false, Some((0.8, 2e-4)));
    let local = with_dashpot(&sys, 0.3);
    let analysis = analyse(&local, &Settings::default()).unwrap();
    assert_eq!(analysis.method, Method::StateMatrix);
    assert_eq!(analysis.eigenvalues.len(), 2 * n);
}

/// `sys` with a dashpot of `c` from its first coordinate to the ground.
fn with_dashpot(sys: &System, c: f64) -> System {
    let mut damping = sys.matrices.c.dense();
    damping[(0, 0)] += c;
    let names: Vec<&str> = sys.coordinates.iter().map(String::as_str).collect();
    let (m, k) = (sys.matrices.m.dense(), sys.matrices.k.dense());
    System::from_dense(&sys.name, &names, m.as_ref(), damping.as_ref(), k.as_ref()).unwrap()
}

/// That one of the analysis's notes says `text`.
fn assert_note(analysis: &sulky_modal::Analysis, text: &str) {
    assert!(
        analysis.notes.iter().any(|t| t.contains(text)),
        "no note says {text:?}: {:?}",
        analysis.notes
    );
}

/// The lowest `count` modes by Lanczos, however small the chain (the dense limit lowered).
fn sparse(sys: &System, count: usize) -> sulky_modal::Analysis {
    let settings = Settings {
        dense_limit: 50,
        count,
        ..Settings::default()
    };
    let analysis = analyse(sys, &settings).unwrap();
    assert_eq!(analysis.method, Method::Lanczos);
    assert!(analysis.partial);
    analysis
}

/// A free–free chain (no spring to the ground) of `n` masses M and links K, with C = aM + bK.
fn free_chain(n: usize, a: f64, b: f64) -> System {
    let names: Vec<String> = (1..=n).map(|i| format!("x[{i}]")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let k = Mat::from_fn(n, n, |i, j| {
        let ends = usize::from(i > 0) + usize::from(i + 1 < n);
        match i.abs_diff(j) {
            0 => ends as f64 * K,
            1 => -K,
            _ => 0.0,
        }
    });
    let m = Mat::from_fn(n, n, |i, j| if i == j { M } else { 0.0 });
    let c = Mat::from_fn(n, n, |i, j| a * m[(i, j)] + b * k[(i, j)]);
    System::from_dense("free", &refs, m.as_ref(), c.as_ref(), k.as_ref()).unwrap()
}

#[test]
fn the_sparse_analysis_gives_a_classically_damped_chain_its_damped_modes() {
    // C = aM + bK on a fixed–fixed chain of 200: ζ_j = a/(2ω_j) + bω_j/2 for the lowest 8,
    // from the Lanczos shapes, each checked to be decoupled by C.
    let (n, a, b) = (200, 0.02, 1e-3);
    let analysis = sparse(&chain(n, false, Some((a, b))), 8);
    assert_note(&analysis, "damping is classical");
    assert_eq!(analysis.modes.len(), 8);
    for (j, m) in analysis.modes.iter().enumerate() {
        let w = analytic(n, false, j + 1);
        let zeta = a / (2.0 * w) + b * w / 2.0;
        assert_eq!(m.class, Class::Stable);
        let (got_w, got_z) = (m.natural_frequency.unwrap(), m.damping_ratio.unwrap());
        assert!((got_w - w).abs() < 1e-9 * w, "mode {j}: ω {got_w} vs {w}");
        assert!(
            (got_z - zeta).abs() < 1e-9 * zeta,
            "mode {j}: ζ {got_z} vs {zeta}"
        );
    }
}

#[test]
fn the_sparse_analysis_projects_a_coupling_c_onto_its_shapes() {
    // One dashpot at the first of 200 masses beside light Rayleigh damping couples the modes.
    // The lowest 8 from C projected onto the lowest 16 shapes, against the dense state
    // matrix: the coupling left out (to the modes above) moves them at second order.
    let (n, a, b) = (200, 0.02, 1e-3);
    let sys = chain(n, false, Some((a, b)));
    let local = with_dashpot(&sys, 0.5);
    let projected = sparse(&local, 16);
    assert_note(&projected, "C couples the modes");
    let exact = analyse(&local, &Settings::default()).unwrap();
    assert_eq!(exact.method, Method::StateMatrix);
    for (p, e) in projected.modes.iter().zip(&exact.modes).take(8) {
        assert_eq!(p.class, Class::Stable);
        let (lp, le) = (p.eigenvalue.unwrap(), e.eigenvalue.unwrap());
        // 1e-10 to 7e-9 here, the highest of the 8 the furthest off.
        assert!((lp - le).norm() < 1e-7 * le.norm(), "{lp} against {le}");
        assert!(
            (lp.re - le.re).abs() < 1e-7 * le.re.abs(),
            "{lp} against {le}"
        );
        let overlap: f64 = p
            .shape
            .iter()
            .zip(&e.shape)
            .map(|(x, y)| (x * y.conj()).re)
            .sum();
        let size = |v: &[sulky_modal::c64]| v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
        assert!(overlap.abs() > (1.0 - 1e-6) * size(&p.shape) * size(&e.shape));
    }
    assert_eq!(
        projected.verdict(),
        sulky_modal::Verdict::AsymptoticallyStable
    );
}

#[test]
fn a_free_chain_s_rigid_mode_drifts_unless_c_grounds_it() {
    // C = bK (dashpots beside the links only) leaves the rigid motion undamped: a Jordan
    // block, as without C. C = aM + bK (a dashpot to the ground at every mass) damps it: a
    // simple zero and a real eigenvalue −a, the motion settling.
    let n = 120;
    let drifting = sparse(&free_chain(n, 0.0, 1e-3), 4);
    let rigid = &drifting.modes[0];
    assert_eq!(rigid.class, Class::RigidBody);
    assert!(rigid.jordan && rigid.multiplicity == 2);
    let settling = sparse(&free_chain(n, 0.3, 1e-3), 4);
    let rigid = &settling.modes[0];
    assert_eq!(rigid.class, Class::RigidBody);
    assert!(!rigid.jordan && rigid.multiplicity == 1);
    let decay = settling
        .modes
        .iter()
        .find(|m| m.natural_frequency.is_none() && m.class == Class::Stable)
        .expect("the real eigenvalue −a");
    let re = decay.eigenvalue.unwrap().re;
    assert!((re + 0.3).abs() < 1e-9, "{re}");
    // A dashpot to the ground at one end only, beside C = bK: not classical. The projection
    // grounds the rigid motion too (a simple zero, by the ranks of the projected system), as
    // the dense analysis of the same chain does.
    let sys = free_chain(n, 0.0, 1e-3);
    let grounded = with_dashpot(&sys, 0.2);
    let projected = sparse(&grounded, 12);
    let exact = analyse(&grounded, &Settings::default()).unwrap();
    for a in [&projected, &exact] {
        let rigid = &a.modes[0];
        assert_eq!(rigid.class, Class::RigidBody);
        assert!(!rigid.jordan && rigid.multiplicity == 1, "{:?}", a.method);
    }
    let slowest = |a: &sulky_modal::Analysis| {
        a.modes
            .iter()
            .filter(|m| m.natural_frequency.is_none() && m.class == Class::Stable)
            .map(|m| m.eigenvalue.unwrap().re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (p, e) = (slowest(&projected), slowest(&exact));
    assert!(
        (p - e).abs() < 1e-6 * e.abs(),
        "the settling rate {p} against {e}"
    );
    // The oscillating modes of the free chain: ω_j = 2√(K/M)·sin(jπ/(2n)).
    for m in settling
        .modes
        .iter()
        .filter(|m| m.natural_frequency.is_some() && m.class != Class::RigidBody)
    {
        let w = m.natural_frequency.unwrap();
        assert!(w > 0.0 && m.damping_ratio.unwrap() > 0.0);
    }
}

#[test]
fn the_10000_mass_chain_gives_its_lowest_modes_by_lanczos() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/examples/chain-10000.yaml"
    );
    let model = sulky_model::load_file(std::path::Path::new(path), &[]).unwrap();
    let sys = System::from_model(&model, &[]).unwrap();
    let modes = lowest_undamped_modes(&sys, 10).unwrap();
    let n = 10_000;
    let w = modes.natural_frequencies();
    for j in 1..=10 {
        let exact = 2.0 * (1000.0f64 / 1.0).sqrt() * (j as f64 * PI / (2.0 * (n + 1) as f64)).sin();
        let got = w[j - 1].unwrap();
        // The shift-invert solves are as accurate as K's conditioning allows
        // (‖K‖/λ₁ ≈ 4·10⁷ here), so the relative error is about 3e-10, not 1e-12.
        assert!(
            ((got - exact) / exact).abs() < 1e-9,
            "mode {j}: {got} vs {exact}"
        );
    }
}

#[test]
fn a_nearly_free_chain_in_the_sparse_analysis_is_not_called_rigid() {
    // 4,000 masses (above the dense limit) on end springs 10⁸ times softer than the links: the
    // lowest mode is the chain bouncing as a whole on them, ω² ≈ 2·k_end/(N·m) = 5e-9 s⁻²,
    // 4e-13 of K's scale. It is an oscillation, not a rigid-body mode: the threshold for zero
    // follows the roundoff of the shift-invert solve (ε·‖K‖/‖M‖), not the rank tolerance.
    // A 100,000-mass fixed chain (ω₁² ≈ 1e-6) was called rigid the same way.
    let text = "sulky: 1\nname: soft-ends\nparameters:\n  N: 4000\n  m: 1 [kg]\n  k: 1000 [N/m]\n  ke: 1e-5 [N/m]\ncoordinates:\n  x: {count: N, unit: m}\ncomponents:\n  - {type: mass, for: i in 1..N, coordinate: \"x[i]\", value: m}\n  - {type: spring, for: i in 1..N-1, between: [\"x[i]\", \"x[i+1]\"], stiffness: k}\n  - {type: spring, between: [0, \"x[1]\"], stiffness: ke}\n  - {type: spring, between: [\"x[N]\", 0], stiffness: ke}\n";
    let model = sulky_model::load_str(text, "soft-ends.yaml", &[]).unwrap();
    let sys = System::from_model(&model, &[]).unwrap();
    let settings = Settings {
        count: 2,
        ..Settings::default()
    };
    let analysis = analyse(&sys, &settings).unwrap();
    let first = &analysis.modes[0];
    assert_eq!(first.class, Class::Undamped, "{:?}", analysis.modes);
    // Perturbation in k_end·N/k = 4e-5: the estimate holds to about that.
    let want = (2.0 * 1e-5 / 4000.0f64).sqrt();
    let got = first.natural_frequency.unwrap();
    assert!(((got - want) / want).abs() < 1e-3, "{got} vs {want}");
}

/// The JSON report of a damped 12-mass chain (coordinates x[1]..x[12], whose names do not sort
/// as their numbers, and complex shapes with conjugates), written straight to text: the bytes
/// of the JSON value, keys sorted, each shape's entry that of its coordinate.
#[test]
fn the_json_report_is_written_as_its_value_prints() {
    let sys = chain(12, false, Some((0.5, 1e-3)));
    let report = sulky_modal::Report::new(&sys, &Settings::default()).unwrap();
    let value = report.to_json(None);
    let mut written = Vec::new();
    report.write_json(None, &mut written).unwrap();
    assert_eq!(String::from_utf8(written).unwrap(), value.to_string());
    let first = &value["eigenvalues"][0];
    let shape = first["shape"].as_object().unwrap();
    let keys: Vec<&str> = shape.keys().map(String::as_str).collect();
    assert_eq!(&keys[..4], ["x[10]", "x[11]", "x[12]", "x[1]"]);
    let mode = &report.analysis.modes[first["mode"].as_u64().unwrap() as usize - 1];
    let im = first["im"].as_f64().unwrap();
    for (i, z) in mode.shape.iter().enumerate() {
        let entry = &shape[&format!("x[{}]", i + 1)];
        let sign = if im < 0.0 { -1.0 } else { 1.0 };
        assert_eq!(entry["re"].as_f64().unwrap().to_bits(), z.re.to_bits());
        assert_eq!(
            entry["im"].as_f64().unwrap().to_bits(),
            (sign * z.im).to_bits()
        );
    }
    assert!(
        report
            .analysis
            .modes
            .iter()
            .all(|m| m.eigenvalue.is_some_and(|l| l.im != 0.0))
    );
}
