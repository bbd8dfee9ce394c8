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
    let mut idx: Vec<usize> = (0..shape.len())
        .filter(|&i| shape[i].norm() >= 0.1)
        .collect();
    // Largest first; entries equal to nine digits stay in coordinate order.
    idx.sort_by_key(|&i| std::cmp::Reverse((shape[i].norm() * 1e9).round() as i64));
    idx.into_iter().map(|i| names[i].clone()).collect()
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
