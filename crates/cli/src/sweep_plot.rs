//! `sweep --plot`: the heat map of the first metric over two swept parameters, its axes and
//! colour bar labelled with their units.

use std::collections::HashMap;
use std::path::Path;

use sulky_study::{Grid, Metric, Results};

use crate::Failure;
use crate::sweep_cmd::fail;

/// The dimension of a metric where the model's units tell it: of the coordinate an
/// amplitude is taken of, of the expression a peak or rms reduces, 1/s for
/// `max_re_eigenvalue`, none for `min_damping_ratio`, combined as the metric's expression
/// combines them. An expression's dimension is the one `quantity` gives it where it gives one
/// (the equations know `force(NAME)`, `energy(NAME)`, `kinetic` and `potential`, which the
/// model's names alone would take for pure numbers), else the one its names give. `None` under
/// `units: none` or where it cannot be worked out.
pub(crate) fn metric_dim(
    model: &sulky_model::Model,
    metric: &Metric,
    quantity: &dyn Fn(&str) -> Option<sulky_units::Dim>,
) -> Option<sulky_units::Dim> {
    use sulky_study::metric::Part;
    use sulky_units::{Dim, dimension_of};
    if model.units != sulky_model::UnitSystem::Si {
        return None;
    }
    // `x[i]` is asked for as `x`.
    let symbols = |name: &str| -> Option<Dim> {
        let family = |c: &&sulky_model::Coordinate| {
            c.name
                .strip_prefix(name)
                .is_some_and(|r| r.starts_with('['))
        };
        model
            .coordinates
            .iter()
            .find(|c| c.name == name)
            .or_else(|| model.coordinates.iter().find(family))
            .map(|c| c.dim)
            .or_else(|| model.parameter(name).map(|p| p.dim))
            .or_else(|| model.inputs.iter().find(|i| i.name == name).map(|i| i.dim))
    };
    let of_text = |text: &str| {
        quantity(text).or_else(|| {
            let ast = sulky_expr::parse(text).ok()?;
            dimension_of(&ast, &symbols).ok()
        })
    };
    let parts: Vec<Option<Dim>> = metric
        .parts
        .iter()
        .map(|p| match p {
            Part::Amplitude(c) => of_text(c),
            Part::Peak(e) | Part::Rms(e) | Part::WeightedRms(e, _) => of_text(e),
            Part::MaxReEigenvalue => Some(Dim::FREQUENCY),
            Part::MinDampingRatio => Some(Dim::DIMENSIONLESS),
        })
        .collect();
    let placeholders = |name: &str| -> Option<Dim> {
        match (0..parts.len()).find(|&k| sulky_study::metric::placeholder(k) == name) {
            Some(k) => parts[k],
            None => symbols(name),
        }
    };
    dimension_of(&metric.expr, &placeholders).ok()
}

/// The dimension of each expression `metric` reduces, as a `--column` reads it (so
/// `force(NAME)` and the energies are known), where it has one.
pub(crate) fn quantity_dims(
    model: &sulky_model::Model,
    eqs: &mut sulky_mech::Equations,
    metric: &Metric,
) -> HashMap<String, sulky_units::Dim> {
    metric
        .parts
        .iter()
        .filter_map(|p| p.text())
        .filter_map(|t| Some((t.to_string(), eqs.quantity(model, t).ok()?.dim?)))
        .collect()
}

/// `name [unit]`, or the name alone where there is no unit.
fn labelled(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} [{unit}]")
    }
}

/// The labels of the heat map's axes and colour bar, with their units: the two swept
/// parameters (the inner one as a fraction of its own range where that range depends on the
/// outer value) and the metric.
pub(crate) fn heat_map_labels(
    model: &sulky_model::Model,
    names: &[String],
    metric: &Metric,
    quantity: &dyn Fn(&str) -> Option<sulky_units::Dim>,
    rectangular: bool,
) -> (String, String, String) {
    let unit = |name: &str| {
        model.parameter(name).map_or(String::new(), |p| {
            crate::simulate_cmd::unit_text(model, p.dim)
        })
    };
    let x = labelled(&names[0], &unit(&names[0]));
    let y = if rectangular {
        labelled(&names[1], &unit(&names[1]))
    } else {
        format!("{} fraction (of its range at each {})", names[1], names[0])
    };
    let z_unit = metric_dim(model, metric, quantity)
        .map_or(String::new(), |d| crate::simulate_cmd::unit_text(model, d));
    (x, y, labelled(&metric.text, &z_unit))
}

pub(crate) fn heat_map(
    path: &Path,
    model: &sulky_model::Model,
    grid: &Grid,
    metric: &Metric,
    quantity: &dyn Fn(&str) -> Option<sulky_units::Dim>,
    results: &Results,
) -> Result<(), Failure> {
    if grid.names.len() != 2 {
        return Err(fail("--plot draws a heat map of two swept parameters"));
    }
    if results.len() != grid.len() {
        return Err(fail(
            "--plot needs the whole sweep (merge the shards first)",
        ));
    }
    // Outer values in order, each with its run of inner values.
    let mut outer: Vec<f64> = Vec::new();
    let mut inner: Vec<Vec<f64>> = Vec::new();
    for k in 0..grid.len() {
        let c = grid.case(k);
        if outer.last().is_none_or(|&o| o.to_bits() != c[0].to_bits()) {
            outer.push(c[0]);
            inner.push(Vec::new());
        }
        if let Some(v) = inner.last_mut() {
            v.push(c[1]);
        }
    }
    let rows = inner[0].len();
    if inner.iter().any(|v| v.len() != rows) {
        return Err(fail(
            "--plot needs the same number of inner values for every outer value",
        ));
    }
    let rectangular = inner.iter().all(|v| v == &inner[0]);
    let (x_label, y_label, z_label) =
        heat_map_labels(model, &grid.names, metric, quantity, rectangular);
    let y: Vec<f64> = if rectangular {
        inner[0].clone()
    } else {
        (0..rows)
            .map(|j| j as f64 / (rows.max(2) - 1) as f64)
            .collect()
    };
    let cols = outer.len();
    let mut z = vec![f64::NAN; rows * cols];
    for (index, row) in results.iter() {
        let (i, j) = (index / rows, index % rows);
        if let Ok(v) = row {
            z[j * cols + i] = v[0];
        }
    }
    // The colours go by log10 where the values span more than three decades (a resonance
    // would otherwise flatten everything else): the plot decides, and says so on the bar.
    crate::output::write_via(path, |tmp| {
        sulky_plot::heat_map(
            tmp,
            &model.name,
            &x_label,
            &outer,
            &y_label,
            &y,
            &z_label,
            &z,
        )
        .map(|_| ())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(path: &str) -> sulky_model::Model {
        let path = format!("{}/../../models/{path}", env!("CARGO_MANIFEST_DIR"));
        sulky_model::load_file(Path::new(&path), &[]).unwrap_or_else(|e| panic!("{e:?}"))
    }

    fn unit(model: &sulky_model::Model, metric: &str) -> Option<String> {
        let m = Metric::parse(metric).unwrap();
        metric_dim(model, &m, &|_| None).map(|d| crate::simulate_cmd::unit_text(model, d))
    }

    #[test]
    fn metrics_carry_the_units_of_what_they_reduce() {
        let si = model("smart-sulky.yaml");
        assert_eq!(unit(&si, "amplitude(theta)").as_deref(), Some("rad"));
        assert_eq!(unit(&si, "amplitude(x2)").as_deref(), Some("m"));
        assert_eq!(unit(&si, "peak(abs(theta'))").as_deref(), Some("rad/s"));
        assert_eq!(unit(&si, "rms(k*(R*theta - x1))").as_deref(), Some("N"));
        assert_eq!(unit(&si, "peak(abs(theta))*R").as_deref(), Some("m*rad"));
        assert_eq!(unit(&si, "max_re_eigenvalue").as_deref(), Some("1/s"));
        assert_eq!(unit(&si, "min_damping_ratio").as_deref(), Some(""));
        // Adding a length to an angle has no unit to give.
        assert_eq!(unit(&si, "amplitude(theta) + amplitude(x2)"), None);
        // Under `units: none` nothing is known.
        let none = model("thesis/disk-newton.yaml");
        assert_eq!(unit(&none, "amplitude(theta)"), None);
    }

    #[test]
    fn heat_map_axes_and_bar_are_labelled_with_units() {
        let si = model("smart-sulky.yaml");
        let names = ["k".to_string(), "c".to_string()];
        let metric = Metric::parse("amplitude(theta)").unwrap();
        assert_eq!(
            heat_map_labels(&si, &names, &metric, &|_| None, true),
            (
                "k [N/m]".to_string(),
                "c [N*s/m]".to_string(),
                "amplitude(theta) [rad]".to_string()
            )
        );
        let none = model("thesis/disk-newton.yaml");
        let (x, y, z) = heat_map_labels(&none, &names, &metric, &|_| None, false);
        assert_eq!(x, "k");
        assert_eq!(y, "c fraction (of its range at each k)");
        assert_eq!(z, "amplitude(theta)");
    }

    #[test]
    fn a_force_or_energy_metric_s_colour_bar_has_its_unit() {
        // `force(NAME)` and `kinetic` are not names of the model: their dimensions come from
        // the equations, as for `--column`.
        let car = model("examples/quarter-car.yaml");
        let mut eqs = sulky_mech::derive(&car).unwrap();
        let names = ["ks".to_string(), "cs".to_string()];
        for (text, unit) in [
            ("peak(abs(force(suspension)))", "N"),
            ("rms(force(shock))/ms", "m/s^2"),
            ("peak(kinetic)", "N*m"),
        ] {
            let metric = Metric::parse(text).unwrap();
            let dims = quantity_dims(&car, &mut eqs, &metric);
            let known = |t: &str| dims.get(t).copied();
            let (_, _, bar) = heat_map_labels(&car, &names, &metric, &known, true);
            assert_eq!(bar, format!("{text} [{unit}]"));
            // Without them it had none.
            let (_, _, bare) = heat_map_labels(&car, &names, &metric, &|_| None, true);
            assert_eq!(bare, text);
        }
    }
}
