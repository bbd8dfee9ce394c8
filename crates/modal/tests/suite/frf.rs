//! Frequency responses against closed forms, and the promise that a frequency costs no
//! allocation.

use std::path::Path;

use sulky_modal::{FrfSolver, Grid, System, c64, frequency_response};

fn system(file: &str, set: &[(&str, &str)]) -> System {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(file);
    let set: Vec<(String, String)> = set
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    let model = sulky_model::load_file(&path, &set).unwrap_or_else(|e| panic!("{e}"));
    System::from_model(&model, &[]).unwrap()
}

#[test]
fn the_damped_sdof_transmissibility_matches_its_closed_form() {
    // m x'' + c(x' − y') + k(x − y) = 0, y = Y e^(iωt): x/Y = (k + iωc)/(k − mω² + iωc).
    let s = system("models/examples/sdof.yaml", &[]);
    let m: f64 = 52.5 * 0.453_592_37;
    let k = 4200.0 * 4.448_221_615_260_5 / 0.3048;
    let c = 2.0 * 0.05 * (k * m).sqrt();
    let grid = Grid {
        from_hz: 0.1,
        to_hz: 200.0,
        points: 400,
        logarithmic: true,
    };
    let r = frequency_response(&s, "y", "x", &grid).unwrap();
    let acc = frequency_response(&s, "y", "x''", &grid).unwrap();
    assert_eq!(r.values.len(), 400);
    for ((f, h), a) in r.freq_hz.iter().zip(&r.values).zip(&acc.values) {
        let w = 2.0 * std::f64::consts::PI * f;
        let exact = c64::new(k, w * c) / c64::new(k - m * w * w, w * c);
        assert!(
            (h - exact).norm() <= 1e-12 * exact.norm(),
            "{f} Hz: {h} vs {exact}"
        );
        let exact_acc = exact * c64::new(-w * w, 0.0);
        assert!((a - exact_acc).norm() <= 1e-12 * exact_acc.norm(), "{f} Hz");
    }
    let csv = r.to_csv();
    assert!(csv.starts_with("freq_hz,magnitude,phase_deg,re,im\n"));
    assert_eq!(csv.lines().count(), 401);
}

#[test]
fn the_disk_amplitude_at_the_horse_frequency_matches_thesis_eq_17() {
    // Eq. 17 with c = 0 and F = 0: θ'' = −(kR²/I)·θ + (kR/I)·x1. For x1 = −X sin(ωt) the steady
    // state is θ = −X·kR/(kR² − Iω²)·sin(ωt): amplitude |kR·X/(kR² − Iω²)|.
    let s = system("models/thesis/disk-newton.yaml", &[("k", "55"), ("c", "0")]);
    let (i, r, k, x, w): (f64, f64, f64, f64, f64) = (2.966, 14.0 / 12.0, 55.0, 0.409, 23.72);
    let exact = (k * r * x / (k * r * r - i * w * w)).abs();
    let grid = Grid {
        from_hz: w / (2.0 * std::f64::consts::PI),
        to_hz: w / (2.0 * std::f64::consts::PI),
        points: 1,
        logarithmic: false,
    };
    let resp = frequency_response(&s, "x1", "theta", &grid).unwrap();
    let amplitude = resp.magnitude()[0] * x;
    assert!(
        (amplitude - exact).abs() <= 1e-12 * exact,
        "{amplitude} vs {exact}"
    );
    // About 0.0165 rad; θ and x1 are in antiphase above the disk's natural frequency
    // √(kR²/I) = 5.02 rad/s, so H = kR/(kR² − Iω²) is negative.
    assert!((amplitude - 0.016465).abs() < 1e-5, "{amplitude}");
    assert!(resp.values[0].re < 0.0);
}

#[test]
fn a_force_input_gives_the_receptance() {
    let src = "sulky: 1\nunits: none\nparameters: {m: 2, k: 800, c: 3}\ncoordinates: {x: {}}\ninputs: {F: 0}\ncomponents:\n  - {type: mass, name: body, coordinate: x, value: m}\n  - {type: spring, name: spring, between: [x, 0], stiffness: k}\n  - {type: damper, name: damper, between: [x, 0], coefficient: c}\n  - {type: force, name: push, at: x, value: F}\n";
    let model = sulky_model::load_str(src, "f.yaml", &[]).unwrap();
    let s = System::from_model(&model, &[]).unwrap();
    let mut solver = FrfSolver::new(&s, "F", "x'").unwrap();
    for w in [0.5, 10.0, 20.0, 31.6, 100.0] {
        let exact = c64::new(0.0, w) / c64::new(800.0 - 2.0 * w * w, 3.0 * w);
        let got = solver.response(w).unwrap();
        assert!(
            (got - exact).norm() <= 1e-12 * exact.norm(),
            "{w}: {got} vs {exact}"
        );
    }
}

#[test]
fn a_frequency_costs_no_allocation() {
    let s = system("models/thesis/eight-dof.yaml", &[]);
    let mut solver = FrfSolver::new(&s, "F1", "x2").unwrap();
    solver.response(1.0).unwrap();
    let mut sum = 0.0;
    // allocation-counter counts this thread's allocations while the closure runs.
    let info = allocation_counter::measure(|| {
        for i in 0..200 {
            sum += solver.response(0.5 + i as f64).unwrap().norm();
        }
    });
    assert!(sum.is_finite());
    assert_eq!(info.count_total, 0, "allocations inside the frequency loop");
    // The counter does see allocations on this thread.
    let probe = allocation_counter::measure(|| {
        std::hint::black_box(vec![1u8; 8]);
    });
    assert!(probe.count_total >= 1);
}

#[test]
fn bad_ports_and_grids_are_errors_that_name_the_choices() {
    let s = system("models/examples/sdof.yaml", &[]);
    let e = FrfSolver::new(&s, "z", "x").err().unwrap().to_string();
    assert!(
        e.contains("`z` is not an input") && e.contains("`y`"),
        "{e}"
    );
    let e = FrfSolver::new(&s, "y", "q").err().unwrap().to_string();
    assert!(
        e.contains("`q` is not a coordinate") && e.contains("`x`"),
        "{e}"
    );
    let e = FrfSolver::new(&s, "y", "x'''").err().unwrap().to_string();
    assert!(e.contains("acceleration"), "{e}");
    for grid in [
        Grid {
            from_hz: 10.0,
            to_hz: 1.0,
            points: 10,
            logarithmic: false,
        },
        Grid {
            from_hz: 0.0,
            to_hz: 1.0,
            points: 10,
            logarithmic: true,
        },
        Grid {
            from_hz: 1.0,
            to_hz: f64::NAN,
            points: 10,
            logarithmic: false,
        },
        Grid {
            from_hz: 1.0,
            to_hz: 2.0,
            points: 1,
            logarithmic: false,
        },
    ] {
        assert!(frequency_response(&s, "y", "x", &grid).is_err(), "{grid:?}");
    }
    // A free mass at 0 Hz: K alone is singular; an error, not a NaN.
    let free = system("models/thesis/appendix-b-as-coded.yaml", &[]);
    let grid = Grid {
        from_hz: 0.0,
        to_hz: 1.0,
        points: 3,
        logarithmic: false,
    };
    let e = frequency_response(&free, "F3", "x3", &grid)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("singular at 0 Hz") && e.contains("rigid-body"),
        "{e}"
    );
}

/// A fixed–fixed chain of N beads (mass m, springs k, each bead damped to the ground by c, so
/// C = cI and the modes stay uncoupled), pushed at the first bead: the response of the second
/// is the modal sum H₂₁ = Σ_r φ_r(2) φ_r(1) / (m ω_r² − m ω² + iωc), with
/// φ_r(i) = √(2/(N+1)) sin(i r π/(N+1)) and ω_r = 2√(k/m) sin(r π / (2(N+1))). Both storages:
/// 400 beads dense, 3,000 sparse.
#[test]
fn a_chain_s_response_matches_its_modal_sum_densely_and_sparsely() {
    let text = "sulky: 1\nname: chain-forced\nparameters:\n  N: 400\n  m: 1 [kg]\n  k: 1000 [N/m]\n  c: 0.05 [N*s/m]\n\
        coordinates:\n  x: {count: N, unit: m}\ninputs:\n  F: 0 [N]\ncomponents:\n\
        \x20 - {type: mass, name: bead, for: i in 1..N, coordinate: \"x[i]\", value: m}\n\
        \x20 - {type: spring, name: link, for: i in 1..N-1, between: [\"x[i]\", \"x[i+1]\"], stiffness: k}\n\
        \x20 - {type: damper, name: drag, for: i in 1..N, between: [\"x[i]\", 0], coefficient: c}\n\
        \x20 - {type: spring, name: left, between: [0, \"x[1]\"], stiffness: k}\n\
        \x20 - {type: spring, name: right, between: [\"x[N]\", 0], stiffness: k}\n\
        \x20 - {type: force, name: push, at: \"x[1]\", value: F}\n";
    let (m, k, c) = (1.0f64, 1000.0f64, 0.05f64);
    for n in [400usize, 3000] {
        assert_eq!(n > sulky_modal::SPARSE_ABOVE, n == 3000);
        let set = [("N".to_string(), n.to_string())];
        let model = sulky_model::load_str(text, "chain-forced.yaml", &set).unwrap();
        let s = System::from_model(&model, &[]).unwrap();
        let grid = Grid {
            from_hz: 0.05,
            to_hz: 12.0,
            points: 40,
            logarithmic: true,
        };
        let r = frequency_response(&s, "F", "x[2]", &grid).unwrap();
        let nf = (n + 1) as f64;
        for (f, h) in r.freq_hz.iter().zip(&r.values) {
            let w = 2.0 * std::f64::consts::PI * f;
            let sum: c64 = (1..=n)
                .map(|r| {
                    let a = r as f64 * std::f64::consts::PI / nf;
                    let wr = 2.0 * (k / m).sqrt() * (a / 2.0).sin();
                    let phi = |i: f64| (2.0 / nf).sqrt() * (i * a).sin();
                    c64::new(phi(2.0) * phi(1.0), 0.0) / c64::new(m * wr * wr - m * w * w, w * c)
                })
                .sum();
            assert!(
                (h - sum).norm() <= 1e-9 * sum.norm(),
                "N = {n}, {f} Hz: {h} against {sum}"
            );
        }
    }
}

/// A free chain (no spring to the ground) is singular at 0 Hz in either storage: an error that
/// says why, never a NaN.
#[test]
fn a_rigid_body_mode_at_0_hz_is_an_error_in_either_storage() {
    for n in [100usize, 600] {
        let text = format!(
            "sulky: 1\nname: free-chain\nparameters:\n  m: 1 [kg]\n  k: 1000 [N/m]\n\
             coordinates:\n  x: {{count: {n}, unit: m}}\ninputs:\n  F: 0 [N]\ncomponents:\n\
             \x20 - {{type: mass, name: bead, for: i in 1..{n}, coordinate: \"x[i]\", value: m}}\n\
             \x20 - {{type: spring, name: link, for: i in 1..{n}-1, between: [\"x[i]\", \"x[i+1]\"], stiffness: k}}\n\
             \x20 - {{type: force, name: push, at: \"x[1]\", value: F}}\n"
        );
        let model = sulky_model::load_str(&text, "free-chain.yaml", &[]).unwrap();
        let s = System::from_model(&model, &[]).unwrap();
        let grid = Grid {
            from_hz: 0.0,
            to_hz: 1.0,
            points: 3,
            logarithmic: false,
        };
        let e = frequency_response(&s, "F", "x[2]", &grid).unwrap_err();
        assert!(e.to_string().contains("rigid-body mode"), "N = {n}: {e}");
    }
}

/// A chain of 600 beads with springs to the next and the next but one bead (a band 2 wide on
/// each side: the band solver), and the same closed by a spring from the first bead to the
/// last (no band: the sparse LU). Each storage's response is the dense LU's of the same
/// K − ω²M + iωC, and a frequency allocates nothing in either.
#[test]
fn the_band_and_sparse_storages_solve_as_a_dense_lu_does_and_allocate_nothing() {
    use sulky_system::linalg::complex::{ComplexLu, dynamic_scale};
    for closed in [false, true] {
        let n = 600;
        let ring = if closed {
            "\n  - {type: spring, name: ring, between: [\"x[1]\", \"x[N]\"], stiffness: k}"
        } else {
            ""
        };
        let text = format!(
            "sulky: 1\nname: braced-chain\nparameters:\n  N: {n}\n  m: 1 [kg]\n  k: 1000 [N/m]\n  c: 0.2 [N*s/m]\n\
             coordinates:\n  x: {{count: N, unit: m}}\ninputs:\n  F: 0 [N]\ncomponents:\n\
             \x20 - {{type: mass, name: bead, for: i in 1..N, coordinate: \"x[i]\", value: m}}\n\
             \x20 - {{type: spring, name: link, for: i in 1..N-1, between: [\"x[i]\", \"x[i+1]\"], stiffness: k}}\n\
             \x20 - {{type: spring, name: brace, for: i in 1..N-2, between: [\"x[i]\", \"x[i+2]\"], stiffness: k/3}}\n\
             \x20 - {{type: damper, name: drag, for: i in 1..N, between: [\"x[i]\", 0], coefficient: c*i/N}}\n\
             \x20 - {{type: spring, name: left, between: [0, \"x[1]\"], stiffness: k}}{ring}\n\
             \x20 - {{type: force, name: push, at: \"x[1]\", value: F}}\n"
        );
        let model = sulky_model::load_str(&text, "braced-chain.yaml", &[]).unwrap();
        let s = System::from_model(&model, &[]).unwrap();
        assert!(s.len() > sulky_modal::SPARSE_ABOVE);
        let (m, c, k) = (
            s.matrices.m.dense(),
            s.matrices.c.dense(),
            s.matrices.k.dense(),
        );
        let (mc, cc, kc) = (
            column_major(&m, n),
            column_major(&c, n),
            column_major(&k, n),
        );
        let mut lu = ComplexLu::new(n);
        let mut solver = FrfSolver::new(&s, "F", "x[3]").unwrap();
        for f in [0.05, 0.7, 3.3, 9.9] {
            let w = 2.0 * std::f64::consts::PI * f;
            let mut a: Vec<c64> = (0..n * n)
                .map(|p| c64::new(kc[p] - w * w * mc[p], w * cc[p]))
                .collect();
            let mut b = vec![c64::new(0.0, 0.0); n];
            b[0] = c64::new(1.0, 0.0);
            lu.factor_solve(&mut a, &mut b, dynamic_scale(&mc, &cc, &kc, w))
                .unwrap();
            let h = solver.response(w).unwrap();
            assert!(
                (h - b[2]).norm() <= 1e-10 * b[2].norm(),
                "closed {closed}, {f} Hz: {h} against the dense {}",
                b[2]
            );
        }
        let mut sum = 0.0;
        let info = allocation_counter::measure(|| {
            for i in 0..20 {
                sum += solver.response(0.5 + i as f64).unwrap().norm();
            }
        });
        assert!(sum.is_finite());
        assert_eq!(
            info.count_total, 0,
            "closed {closed}: allocations per frequency"
        );
    }
}

/// A dense matrix's entries column by column.
fn column_major(a: &impl std::ops::Index<(usize, usize), Output = f64>, n: usize) -> Vec<f64> {
    (0..n)
        .flat_map(|j| (0..n).map(move |i| (i, j)))
        .map(|(i, j)| a[(i, j)])
        .collect()
}
