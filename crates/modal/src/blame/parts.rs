//! The parts of the stiffness and damping that a mode's energies are attributed to: the
//! components' shares of M, C and K, or, for hand-written matrices, the links between pairs of
//! coordinates and the stiffness of each to the ground.

use faer::c64;
use sulky_mech::ComponentMatrices;

use crate::system::{Dense, System};

/// A part of the stiffness (or damping) that energies along a mode are attributed to.
pub(super) struct Part {
    /// The component's name, or a description of a matrix link.
    pub(super) name: String,
    /// The component's kind (`spring`, ...) or `link` / `ground` for matrix parts.
    pub(super) kind: &'static str,
    /// The coordinates it couples.
    pub(super) coordinates: Vec<usize>,
    /// Its share of K and C as (row, column, value).
    pub(super) k: Vec<(usize, usize, f64)>,
    pub(super) c: Vec<(usize, usize, f64)>,
    /// Its share of M.
    pub(super) m: Vec<(usize, usize, f64)>,
}

/// The components' shares, or links and ground stiffnesses of the (row-scaled) matrices.
pub(super) fn parts(
    system: &System,
    components: &[ComponentMatrices],
    d: &Dense,
    scale: Option<&[f64]>,
) -> Vec<Part> {
    if !components.is_empty() {
        return components
            .iter()
            .filter(|c| !c.is_empty())
            .map(|c| {
                let mut coordinates: Vec<usize> = c.entries.iter().flatten().map(|e| e.0).collect();
                coordinates.sort_unstable();
                coordinates.dedup();
                Part {
                    name: c.name.clone(),
                    kind: c.kind,
                    coordinates,
                    m: c.entries[0].clone(),
                    c: c.entries[1].clone(),
                    k: c.entries[2].clone(),
                }
            })
            .collect();
    }
    let n = d.k.nrows();
    let w = |i: usize| scale.map_or(1.0, |s| s[i]);
    let mut out = Vec::new();
    for (which, a) in [(2usize, &d.k), (1, &d.c)] {
        for i in 0..n {
            for j in i + 1..n {
                let (aij, aji) = (w(i) * a[(i, j)], w(j) * a[(j, i)]);
                if aij == 0.0 && aji == 0.0 {
                    continue;
                }
                let share = vec![(i, i, -aij), (i, j, aij), (j, j, -aji), (j, i, aji)];
                out.push(link(system, which, vec![i, j], share));
            }
            let ground: f64 = (0..n).map(|j| w(i) * a[(i, j)]).sum();
            if ground != 0.0 {
                out.push(link(system, which, vec![i], vec![(i, i, ground)]));
            }
        }
    }
    out
}

fn link(
    system: &System,
    which: usize,
    coordinates: Vec<usize>,
    share: Vec<(usize, usize, f64)>,
) -> Part {
    let names: Vec<&str> = coordinates
        .iter()
        .map(|&i| system.coordinates[i].as_str())
        .collect();
    let what = if which == 2 { "stiffness" } else { "damping" };
    let name = match names.as_slice() {
        [a, b] => format!("the {what} between `{a}` and `{b}`"),
        [a] => format!("the {what} from `{a}` to the ground"),
        _ => format!("the {what}"),
    };
    let (k, c) = if which == 2 {
        (share, Vec::new())
    } else {
        (Vec::new(), share)
    };
    Part {
        name,
        kind: if coordinates.len() == 2 {
            "link"
        } else {
            "ground"
        },
        coordinates,
        k,
        c,
        m: Vec::new(),
    }
}

/// ½·Re(φᴴ S φ) for a share S.
pub(super) fn energy(share: &[(usize, usize, f64)], phi: &[c64]) -> f64 {
    0.5 * share
        .iter()
        .map(|&(i, j, v)| (phi[i].conj() * phi[j]).re * v)
        .sum::<f64>()
}
