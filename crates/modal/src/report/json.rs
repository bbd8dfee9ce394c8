//! The JSON form of a [`Report`], written as it is serialised: no tree of values is built, so a
//! report of thousands of mode shapes costs its bytes, not a map per shape entry.
//!
//! The view structs below are serialised both straight to text ([`Report::write_json`]) and
//! into a `serde_json::Value` ([`Report::to_json`], for reports embedded in other JSON).
//! serde_json writes a struct's fields in declaration order but sorts a `Value`'s keys, so
//! every struct declares its fields in sorted order and a shape lists its coordinates sorted by
//! name: both forms are the same bytes (tested).

use faer::c64;
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use super::Report;
use crate::modes::Mode;
use crate::system::Origin;
use crate::words::dominant;

/// The whole report (see docs/cli.md for the meaning of each field).
#[derive(Serialize)]
pub(super) struct JsonReport<'a> {
    coordinates: &'a [String],
    diagnosis: Vec<JsonDiagnosis<'a>>,
    eigenvalues: Vec<JsonEigenvalue<'a>>,
    eigenvalues_total: usize,
    linearised_at: Option<Vec<JsonPoint<'a>>>,
    method: &'static str,
    model: &'a str,
    modes: Vec<JsonMode<'a>>,
    modes_total: usize,
    no_equilibrium: Option<&'a str>,
    notes: &'a [String],
    operating_point: Option<&'static str>,
    partial: bool,
    stable: bool,
    verdict: &'static str,
}

#[derive(Serialize)]
struct JsonDiagnosis<'a> {
    components: &'a [String],
    coordinates: &'a [String],
    message: &'a str,
    severity: &'static str,
}

#[derive(Serialize)]
struct JsonPoint<'a> {
    acceleration: Option<f64>,
    coordinate: &'a str,
    rate: f64,
    value: f64,
}

#[derive(Serialize)]
struct JsonComplex {
    im: f64,
    re: f64,
}

impl From<c64> for JsonComplex {
    fn from(z: c64) -> Self {
        JsonComplex { im: z.im, re: z.re }
    }
}

#[derive(Serialize)]
struct JsonMode<'a> {
    class: &'static str,
    constant_load: bool,
    coordinates: Vec<String>,
    damping_ratio: Option<f64>,
    doubling_time: Option<f64>,
    eigenvalue: Option<JsonComplex>,
    forced_by: &'a [String],
    freq_hz: Option<f64>,
    growth_rate: Option<f64>,
    jordan: bool,
    mode: usize,
    multiplicity: usize,
    natural_frequency: Option<f64>,
}

#[derive(Serialize)]
struct JsonEigenvalue<'a> {
    class: &'static str,
    damping_ratio: Option<f64>,
    doubling_time: Option<f64>,
    freq_hz: Option<f64>,
    growth_rate: Option<f64>,
    im: Option<f64>,
    jordan: bool,
    mode: usize,
    re: Option<f64>,
    shape: JsonShape<'a>,
}

/// A mode shape as `{coordinate: {"im": ..., "re": ...}}`, conjugated for the eigenvalue of
/// negative imaginary part, its coordinates in `order` (sorted by name).
struct JsonShape<'a> {
    names: &'a [String],
    order: &'a [usize],
    shape: &'a [c64],
    conjugate: bool,
}

impl Serialize for JsonShape<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.order.len()))?;
        for &i in self.order {
            let z = self.shape[i];
            let z = if self.conjugate { z.conj() } else { z };
            map.serialize_entry(&self.names[i], &JsonComplex::from(z))?;
        }
        map.end()
    }
}

impl Report {
    /// The view of the report that both JSON forms serialise, with `order` the coordinates'
    /// indices sorted by name.
    pub(super) fn json_view<'a>(
        &'a self,
        count: Option<usize>,
        order: &'a [usize],
    ) -> JsonReport<'a> {
        let a = &self.analysis;
        let shown = self.shown(count);
        let modes = a
            .modes
            .iter()
            .take(shown)
            .enumerate()
            .map(|(i, m)| JsonMode {
                class: m.class.as_str(),
                constant_load: m.loaded,
                coordinates: dominant(&a.coordinates, &m.shape),
                damping_ratio: m.damping_ratio,
                doubling_time: m.doubling_time,
                eigenvalue: m.eigenvalue.map(JsonComplex::from),
                forced_by: &m.forced_by,
                freq_hz: m.freq_hz(),
                growth_rate: m.growth_rate,
                jordan: m.jordan,
                mode: i + 1,
                multiplicity: m.multiplicity,
                natural_frequency: m.natural_frequency,
            })
            .collect();
        let eigenvalues = a
            .eigenvalues
            .iter()
            .filter(|e| e.mode < shown)
            .map(|e| {
                let m: &Mode = &a.modes[e.mode];
                JsonEigenvalue {
                    class: e.class.as_str(),
                    damping_ratio: m.damping_ratio,
                    doubling_time: m.doubling_time,
                    freq_hz: m.freq_hz(),
                    growth_rate: m.growth_rate,
                    im: e.value.map(|l| l.im),
                    jordan: m.jordan,
                    mode: e.mode + 1,
                    re: e.value.map(|l| l.re),
                    // The shape of a conjugate eigenvalue is the conjugate shape.
                    shape: JsonShape {
                        names: &a.coordinates,
                        order,
                        shape: &m.shape,
                        conjugate: e.value.is_some_and(|l| l.im < 0.0),
                    },
                }
            })
            .collect();
        let diagnosis = self
            .diagnosis
            .iter()
            .map(|d| JsonDiagnosis {
                components: &d.components,
                coordinates: &d.coordinates,
                message: &d.message,
                severity: d.severity.as_str(),
            })
            .collect();
        let (operating_point, no_equilibrium, linearised_at) = match &self.origin {
            Origin::Linearised {
                at,
                accelerations,
                chosen,
                ..
            } => {
                let (point, why) = match chosen {
                    sulky_mech::Chosen::Equilibrium => ("equilibrium", None),
                    sulky_mech::Chosen::Given => ("given", None),
                    sulky_mech::Chosen::NoEquilibrium(why) => ("initial", Some(why.as_str())),
                };
                let at = at
                    .iter()
                    .enumerate()
                    .map(|(i, (c, q, v))| JsonPoint {
                        acceleration: accelerations.as_ref().map(|a| a[i]),
                        coordinate: c,
                        rate: *v,
                        value: *q,
                    })
                    .collect();
                (Some(point), why, Some(at))
            }
            _ => (None, None, None),
        };
        JsonReport {
            coordinates: &a.coordinates,
            diagnosis,
            eigenvalues,
            eigenvalues_total: a.eigenvalues.len(),
            linearised_at,
            method: a.method.describe(),
            model: &self.model,
            modes,
            modes_total: a.modes.len(),
            no_equilibrium,
            notes: &a.notes,
            operating_point,
            partial: a.partial,
            stable: a.stable(),
            verdict: a.verdict().as_str(),
        }
    }

    /// The coordinates' indices sorted by name, the order of a shape's keys.
    pub(super) fn name_order(&self) -> Vec<usize> {
        let names = &self.analysis.coordinates;
        let mut order: Vec<usize> = (0..names.len()).collect();
        order.sort_by(|&i, &j| names[i].cmp(&names[j]));
        order
    }
}
