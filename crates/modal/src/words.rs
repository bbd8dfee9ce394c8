//! How modes and numbers are written in sentences: shapes, the coordinates that carry a mode
//! and their shares, lists, and numbers to four significant digits.

use faer::c64;

/// The entries of a shape of at least 1e-3 of its largest, largest first: `x2 = 1, x1 = −0.154`
/// (complex entries as magnitude∠phase).
pub fn describe(names: &[String], shape: &[c64]) -> String {
    let mut idx: Vec<usize> = (0..shape.len())
        .filter(|&i| shape[i].norm() >= 1e-3)
        .collect();
    idx.sort_by_key(|&i| std::cmp::Reverse((shape[i].norm() * 1e9).round() as i64));
    let shown = idx.len().min(6);
    let mut parts: Vec<String> = idx[..shown]
        .iter()
        .map(|&i| {
            let z = shape[i];
            if z.im.abs() <= 1e-9 * z.norm() {
                format!("{} = {}", names[i], num(z.re))
            } else {
                format!(
                    "{} = {}∠{}°",
                    names[i],
                    num(z.norm()),
                    num(z.arg().to_degrees())
                )
            }
        })
        .collect();
    if idx.len() > shown {
        parts.push(format!("… ({} more)", idx.len() - shown));
    }
    parts.join(", ")
}

/// The coordinates with at least a tenth of a shape's largest entry, largest first.
pub fn dominant(names: &[String], shape: &[c64]) -> Vec<String> {
    let mut ranked = ranked(shape);
    ranked.sort_unstable();
    ranked.into_iter().map(|(_, i)| names[i].clone()).collect()
}

/// The first `k` of [`dominant`]'s coordinates, and how many it has in all, without naming
/// (or fully sorting) the rest.
pub(crate) fn dominant_first(names: &[String], shape: &[c64], k: usize) -> (Vec<String>, usize) {
    let mut ranked = ranked(shape);
    let total = ranked.len();
    if total > k {
        if k > 0 {
            ranked.select_nth_unstable(k - 1);
        }
        ranked.truncate(k);
    }
    ranked.sort_unstable();
    (
        ranked.into_iter().map(|(_, i)| names[i].clone()).collect(),
        total,
    )
}

/// The entries of at least 0.1, each with its sort key: largest first, entries equal to nine
/// digits in coordinate order (the index breaks the tie).
fn ranked(shape: &[c64]) -> Vec<(std::cmp::Reverse<i64>, usize)> {
    shape
        .iter()
        .enumerate()
        .filter_map(|(i, z)| {
            // |z|, exactly as `norm` gives it (hypot(re, 0) = |re|), without the hypot of a
            // real entry.
            let size = if z.im == 0.0 { z.re.abs() } else { z.norm() };
            (size >= 0.1).then(|| (std::cmp::Reverse((size * 1e9).round() as i64), i))
        })
        .collect()
}

/// The coordinates that carry a mode, largest first, with the others' amplitudes relative to
/// the largest: `x2 and x1 (x1 at 0.5 of x2's amplitude)`.
pub(crate) fn shares(names: &[String], shape: &[c64]) -> String {
    let mut idx: Vec<usize> = (0..shape.len())
        .filter(|&i| shape[i].norm() > 0.0)
        .collect();
    idx.sort_by(|&a, &b| shape[b].norm().total_cmp(&shape[a].norm()));
    let Some(&top) = idx.first() else {
        return "its coordinates".to_string();
    };
    let big = shape[top].norm();
    idx.retain(|&i| shape[i].norm() >= 0.1 * big);
    idx.truncate(3);
    let listed: Vec<String> = idx.iter().map(|&i| names[i].clone()).collect();
    if idx.len() == 1 {
        return listed[0].clone();
    }
    let relative: Vec<String> = idx[1..]
        .iter()
        .map(|&i| format!("{} at {}", names[i], num(shape[i].norm() / big)))
        .collect();
    format!(
        "{} ({} of {}'s amplitude)",
        and_list(&listed),
        relative.join(", "),
        names[top]
    )
}

/// `a`, `a and b`, `a, b and c`.
pub(crate) fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// Four significant digits, plain when reasonable.
pub(crate) fn num(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".to_string()
    } else if (1e-3..1e6).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.3e}")
    }
}

/// A number with its sign: `+216.2`, `−1400`.
pub(crate) fn signed(v: f64) -> String {
    if v > 0.0 {
        format!("+{}", num(v))
    } else {
        num(v)
    }
}

#[cfg(test)]
mod tests {
    use super::{dominant, dominant_first};
    use faer::c64;

    /// The first k are those of the full ranking, in its order (ties to nine digits in
    /// coordinate order), and the count is the full list's length.
    #[test]
    fn dominant_first_is_the_head_of_dominant() {
        let names: Vec<String> = (0..40).map(|i| format!("q{i}")).collect();
        // Sizes with ties (equal to nine digits), entries below 0.1 and complex phases.
        let shape: Vec<c64> = (0..40)
            .map(|i| {
                let size =
                    [1.0, 0.5, 0.5 + 1e-12, 0.09, 0.3, 1.0][i % 6] * (1.0 + (i / 6) as f64 * 0.01);
                c64::from_polar(size, i as f64)
            })
            .collect();
        let all = dominant(&names, &shape);
        assert!(all.len() > 20 && all.len() < 40, "{}", all.len());
        for k in [0, 1, 4, 7, all.len(), all.len() + 3] {
            let (first, total) = dominant_first(&names, &shape, k);
            assert_eq!(total, all.len());
            assert_eq!(first, all[..k.min(all.len())]);
        }
    }
}
