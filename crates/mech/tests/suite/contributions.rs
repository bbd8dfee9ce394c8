//! Each component's share of M, C, K adds up to the model's matrices, on every component model
//! in `models/`, and a spring's share is the textbook k·[[1, −1], [−1, 1]].

use sulky_mech::{component_matrices, derive};

#[test]
fn component_shares_add_up_to_the_linearised_matrices_on_every_model() {
    let files = crate::model_files();
    let mut checked = 0;
    for file in files {
        let model = sulky_model::load_file(&file, &[]).unwrap_or_else(|e| panic!("{e}"));
        if model.coordinates.len() > 100 {
            continue;
        }
        let mut eq = derive(&model).unwrap();
        let lin = eq.linearise(&[]).unwrap();
        let shares = component_matrices(&model, &[], lin.accelerations.as_deref()).unwrap();
        if !model.equations.is_empty() || model.matrices.is_some() {
            assert!(shares.is_empty(), "{}", file.display());
            continue;
        }
        let n = model.coordinates.len();
        for (which, whole) in [&lin.matrices.m, &lin.matrices.c, &lin.matrices.k]
            .into_iter()
            .enumerate()
        {
            let mut sum = vec![vec![0.0; n]; n];
            for s in &shares {
                for &(i, j, v) in &s.entries[which] {
                    sum[i][j] += v;
                }
            }
            let whole = crate::rows(whole);
            let scale = whole
                .iter()
                .flatten()
                .fold(1e-300f64, |a, v| a.max(v.abs()));
            for i in 0..n {
                for j in 0..n {
                    assert!(
                        (sum[i][j] - whole[i][j]).abs() <= 1e-12 * scale,
                        "{}: matrix {which} [{i}][{j}]: components add to {} but the model has {}",
                        file.display(),
                        sum[i][j],
                        whole[i][j]
                    );
                }
            }
        }
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} models checked");
}

#[test]
fn a_spring_adds_k_on_the_diagonal_and_minus_k_beside_it() {
    let src = "sulky: 1\nunits: none\nparameters: {k: 60, c: 3, m: 2}\ncoordinates: {a: {}, b: {}}\ncomponents:\n  - {type: mass, name: ma, coordinate: a, value: m}\n  - {type: mass, name: mb, coordinate: b, value: m}\n  - {type: spring, name: link, between: [b, a], stiffness: k}\n  - {type: damper, name: shock, between: [a, 0], coefficient: c}\n";
    let model = sulky_model::load_str(src, "two.yaml", &[]).unwrap();
    let shares = component_matrices(&model, &[], None).unwrap();
    let link = shares.iter().find(|s| s.name == "link").unwrap();
    assert_eq!(link.kind, "spring");
    assert!(link.entries[0].is_empty() && link.entries[1].is_empty());
    assert_eq!(
        link.entries[2],
        vec![(0, 0, 60.0), (0, 1, -60.0), (1, 0, -60.0), (1, 1, 60.0)]
    );
    let shock = shares.iter().find(|s| s.name == "shock").unwrap();
    assert_eq!(shock.entries[1], vec![(0, 0, 3.0)]);
    let mb = shares.iter().find(|s| s.name == "mb").unwrap();
    assert_eq!(mb.entries[0], vec![(1, 1, 2.0)]);
    assert!(
        component_matrices(&model, &[("z".into(), 1.0)], None)
            .unwrap_err()
            .to_string()
            .contains("not a coordinate")
    );
}

#[test]
fn a_pendulum_shares_its_gravity_stiffness_at_the_operating_point() {
    // V = −m g l cos θ: about θ = 0.3 the `lagrangian:` section's K is m g l cos 0.3.
    let src = "sulky: 1\nunits: none\nparameters: {m: 2, l: 0.5, g: 9.81}\ncoordinates: {theta: {initial: 0}}\nlagrangian:\n  kinetic: 1/2*m*l^2*theta'^2\n  potential: -m*g*l*cos(theta)\n";
    let model = sulky_model::load_str(src, "p.yaml", &[]).unwrap();
    let shares = component_matrices(&model, &[("theta".into(), 0.3)], None).unwrap();
    assert_eq!(shares.len(), 1);
    assert_eq!(shares[0].kind, "lagrangian");
    let k = shares[0].entries[2][0].2;
    assert!((k - 2.0 * 9.81 * 0.5 * 0.3f64.cos()).abs() < 1e-12);
}

#[test]
fn the_constant_load_is_the_forcing_with_inputs_and_time_at_zero() {
    // m x'' + k x = m g + F0 sin(w t) + F: the constant load is m g.
    let src = "sulky: 1\nunits: none\nparameters: {m: 2, k: 50, g: 9.81, F0: 3, w: 4}\ncoordinates: {x: {}}\ninputs: {F: 1 + t}\nequations:\n  x: m*x'' + k*x = m*g + F0*sin(w*t) + F\n";
    let model = sulky_model::load_str(src, "load.yaml", &[]).unwrap();
    let eq = derive(&model).unwrap();
    let mut eq = eq;
    let a = eq.assemble();
    let load = eq.constant_load(&a).unwrap();
    assert_eq!(load.len(), 1);
    assert!((load[0] - 2.0 * 9.81).abs() < 1e-12, "{load:?}");
}
