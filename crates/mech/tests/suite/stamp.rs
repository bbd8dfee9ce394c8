//! Stamping and symbolic derivation give the same M, C, K on every linear model in `models/`.

use sulky_mech::{derive, stamp};

#[test]
fn stamping_equals_symbolic_derivation_on_every_linear_model() {
    let files = crate::model_files();
    let mut stamped = Vec::new();
    for file in files {
        let model = sulky_model::load_file(&file, &[]).unwrap_or_else(|e| panic!("{e}"));
        let Ok(direct) = stamp(&model) else { continue };
        let mut eq = derive(&model).unwrap();
        let a = eq.assemble();
        let symbolic = eq
            .numeric(&a)
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        for (name, x, y) in [
            ("M", &direct.m, &symbolic.m),
            ("C", &direct.c, &symbolic.c),
            ("K", &direct.k, &symbolic.k),
        ] {
            let (tx, ty) = (x.triplets(), y.triplets());
            assert_eq!(
                tx.len(),
                ty.len(),
                "{}: {name} has different nonzeros",
                file.display()
            );
            for ((i, j, u), (i2, j2, v)) in tx.iter().zip(&ty) {
                assert_eq!((i, j), (i2, j2), "{}: {name}", file.display());
                assert!(
                    (u - v).abs() <= 1e-12 * u.abs().max(v.abs()),
                    "{}: {name}[{i}][{j}] = {u} vs {v}",
                    file.display()
                );
            }
        }
        stamped.push(file.file_name().unwrap().to_string_lossy().to_string());
    }
    for expected in [
        "chain-10000.yaml",
        "quarter-car.yaml",
        "left-arm.yaml",
        "eight-dof-wheels.yaml",
        "smart-sulky.yaml",
    ] {
        assert!(
            stamped.iter().any(|s| s == expected),
            "{expected} was not stamped: {stamped:?}"
        );
    }
}

#[test]
fn nonlinear_parts_are_named() {
    let src = "sulky: 1\nunits: none\nparameters: {m: 1, l: 1}\ncoordinates: {theta: {}}\ncomponents:\n  - {type: mass, name: bob, at: l*sin(theta), value: m}\n";
    let model = sulky_model::load_str(src, "p.yaml", &[]).unwrap();
    let err = stamp(&model).unwrap_err();
    assert!(err.part.contains("bob"), "{err}");
    assert!(err.reason.contains("not linear"), "{err}");
}
