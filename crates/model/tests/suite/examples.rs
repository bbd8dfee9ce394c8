//! The example models load and give the expected contents.
use std::path::Path;

use approx::assert_relative_eq;
use sulky_model::{ComponentKind, load_file};

fn example(name: &str) -> sulky_model::Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models/examples")
        .join(name);
    match load_file(&path, &[]) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn sdof_loads_in_si() {
    let m = example("sdof.yaml");
    assert_eq!(m.name, "sdof");
    assert_relative_eq!(
        m.parameter("m").unwrap().value,
        23.81359943,
        max_relative = 1e-9
    );
    assert_relative_eq!(
        m.parameter("k").unwrap().value,
        61294.392336266734,
        max_relative = 1e-12
    );
    let c = m.parameter("c").unwrap().value;
    assert_relative_eq!(
        c,
        2.0 * 0.05 * (61294.392336266734f64 * 23.81359943).sqrt(),
        max_relative = 1e-8
    );
    assert_eq!(m.coordinates.len(), 1);
    assert_relative_eq!(m.coordinates[0].initial, 0.001);
    assert_eq!(m.components.len(), 3);
    assert!(matches!(m.components[0].kind, ComponentKind::Mass { .. }));
    assert!(m.warnings.is_empty());
}

#[test]
fn chain_of_ten_thousand_loads() {
    let m = example("chain-10000.yaml");
    assert_eq!(m.coordinates.len(), 10_000);
    assert_eq!(m.coordinates[9_999].name, "x[10000]");
    assert_eq!(m.components.len(), 10_000 + 9_999 + 2);
    let link = m.components.iter().find(|c| c.name == "link[3]").unwrap();
    let ComponentKind::Spring { between, .. } = &link.kind else {
        panic!()
    };
    assert_eq!(between[1].ast.identifiers()[0].0, "x");
}
