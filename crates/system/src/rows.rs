//! Sparse matrices by rows, for the products inside a right-hand side: K q + C q' of the affine
//! form ([`crate::affine`]) and A y + B F of the reduced form.
//!
//! Every product sums a row in a register in the order its entries were given, so its value is
//! the same to the bit as the entry-by-entry updates `out_i += a_ij x_j` would give.
//!
//! Mechanical models are banded more often than not: in a chain, row i of K has its entries at
//! columns i − 1, i, i + 1. Consecutive rows whose entries sit at the same offsets from the row
//! index, in the same order, form a *band*; its values are stored offset by offset, and its
//! product runs over whole slices (for offsets o_k: out[r] += v_k[r]·x[r + o_k]) with one
//! bounds check per slice instead of one per entry, which the compiler also vectorises. The
//! other entries are kept in row order as (row, column, value), summed in one pass.

/// A sparse matrix by rows. See the module documentation.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Rows {
    /// The entries not in a band, (row, column, value) in row order and each row's in the
    /// order given.
    scattered: Vec<(usize, usize, f64)>,
    /// The rows in order, cut into bands and runs of scattered entries.
    runs: Vec<Run>,
}

#[derive(Clone, Debug, PartialEq)]
enum Run {
    /// `scattered[from..to]`.
    Scattered { from: usize, to: usize },
    /// Rows `first..first + rows` with entries at columns i + offsets[k], k in order; the
    /// value of row first + r at offset k is `values[k * rows + r]`.
    Band {
        first: usize,
        rows: usize,
        offsets: Vec<isize>,
        values: Vec<f64>,
    },
}

/// Bands shorter than this are left with the scattered entries.
const MIN_BAND: usize = 4;

impl Rows {
    /// The n-row matrix with `entries` (row, column, value), each row's in the given order.
    pub(crate) fn new(
        n: usize,
        entries: impl Iterator<Item = (usize, usize, f64)> + Clone,
    ) -> Rows {
        let mut start = vec![0; n + 1];
        for (i, _, _) in entries.clone() {
            start[i + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut next = start.clone();
        let mut by_row = vec![(0, 0.0); start[n]];
        for (i, j, v) in entries {
            by_row[next[i]] = (j, v);
            next[i] += 1;
        }
        let row = |i: usize| &by_row[start[i]..start[i + 1]];
        // Rows i and k have their entries at the same offsets from their row, in one order.
        let same_pattern = |i: usize, k: usize| {
            let (a, b) = (row(i), row(k));
            a.len() == b.len()
                && a.iter()
                    .zip(b)
                    .all(|(&(ja, _), &(jb, _))| ja.wrapping_sub(i) == jb.wrapping_sub(k))
        };
        let mut out = Rows::default();
        let mut i = 0;
        while i < n {
            let mut end = i + 1;
            while end < n && same_pattern(i, end) {
                end += 1;
            }
            let (rows, m) = (end - i, row(i).len());
            if rows >= MIN_BAND && m > 0 {
                let offsets = row(i)
                    .iter()
                    .map(|&(j, _)| j as isize - i as isize)
                    .collect();
                let mut values = vec![0.0; m * rows];
                for r in 0..rows {
                    for (k, &(_, v)) in row(i + r).iter().enumerate() {
                        values[k * rows + r] = v;
                    }
                }
                out.runs.push(Run::Band {
                    first: i,
                    rows,
                    offsets,
                    values,
                });
            } else if m > 0 {
                let from = out.scattered.len();
                for k in i..end {
                    out.scattered.extend(row(k).iter().map(|&(j, v)| (k, j, v)));
                }
                let to = out.scattered.len();
                match out.runs.last_mut() {
                    Some(Run::Scattered { to: last, .. }) if *last == from => *last = to,
                    _ => out.runs.push(Run::Scattered { from, to }),
                }
            }
            i = end;
        }
        out
    }

    /// The nonzero entries of a dense matrix given row by row, `cols` to a row.
    pub(crate) fn from_dense(rows: usize, cols: usize, data: &[f64]) -> Rows {
        Rows::new(
            rows,
            (0..rows).flat_map(move |i| {
                (0..cols).filter_map(move |j| {
                    let v = data[i * cols + j];
                    (v != 0.0).then_some((i, j, v))
                })
            }),
        )
    }

    /// out_i ← out_i + a_i1·x_1 + a_i2·x_2 + … for each row i, summed in a register from out_i
    /// in the entries' order (the same additions as `out_i += a_ij x_j` entry by entry).
    ///
    /// # Panics
    /// When `out` has fewer rows than the matrix, or `x` lacks a column an entry refers to.
    #[inline]
    pub(crate) fn add_product(&self, x: &[f64], out: &mut [f64]) {
        self.product::<false>(x, out);
    }

    /// out_i ← out_i + (a_i1·x_1 + a_i2·x_2 + …) for each row i with entries: the row's sum
    /// first, in the entries' order, then added (as `out_i += dot(a_i, x)`).
    ///
    /// # Panics
    /// As [`Rows::add_product`].
    #[inline]
    pub(crate) fn add_row_sums(&self, x: &[f64], out: &mut [f64]) {
        self.product::<true>(x, out);
    }

    #[inline(always)]
    fn product<const SEPARATE: bool>(&self, x: &[f64], out: &mut [f64]) {
        for run in &self.runs {
            match run {
                &Run::Scattered { from, to } => {
                    scattered::<SEPARATE>(&self.scattered[from..to], x, out);
                }
                Run::Band {
                    first,
                    rows,
                    offsets,
                    values,
                } => {
                    let out = &mut out[*first..*first + *rows];
                    match offsets.len() {
                        1 => band::<1, SEPARATE>(offsets, values, x, *first, out),
                        2 => band::<2, SEPARATE>(offsets, values, x, *first, out),
                        3 => band::<3, SEPARATE>(offsets, values, x, *first, out),
                        4 => band::<4, SEPARATE>(offsets, values, x, *first, out),
                        5 => band::<5, SEPARATE>(offsets, values, x, *first, out),
                        _ => {
                            for (r, o) in out.iter_mut().enumerate() {
                                let mut acc = if SEPARATE { -0.0 } else { *o };
                                for (k, &off) in offsets.iter().enumerate() {
                                    let j = (first + r).wrapping_add_signed(off);
                                    acc += values[k * rows + r] * x[j];
                                }
                                *o = if SEPARATE { *o + acc } else { acc };
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Scattered entries in row order: one register sum per row, from out_i (or, SEPARATE, from −0
/// and then added to out_i; −0 + p is p, so the sum starts with the row's first product).
#[inline(always)]
fn scattered<const SEPARATE: bool>(entries: &[(usize, usize, f64)], x: &[f64], out: &mut [f64]) {
    let mut it = entries.iter();
    let Some(&(mut row, j, a)) = it.next() else {
        return;
    };
    let start = |o: &[f64], i: usize| if SEPARATE { -0.0 } else { o[i] };
    let mut acc = start(out, row);
    acc += a * x[j];
    for &(i, j, a) in it {
        if i != row {
            out[row] = if SEPARATE { out[row] + acc } else { acc };
            row = i;
            acc = start(out, row);
        }
        acc += a * x[j];
    }
    out[row] = if SEPARATE { out[row] + acc } else { acc };
}

/// A band of M offsets: out[r] += Σ_k v_k[r]·x[first + r + o_k], k in order, with every slice
/// cut to the band's length first (no bounds check inside the loop).
#[inline(always)]
fn band<const M: usize, const SEPARATE: bool>(
    offsets: &[isize],
    values: &[f64],
    x: &[f64],
    first: usize,
    out: &mut [f64],
) {
    let rows = out.len();
    let xs: [&[f64]; M] = std::array::from_fn(|k| {
        let from = first.wrapping_add_signed(offsets[k]);
        &x[from..from + rows]
    });
    let vs: [&[f64]; M] = std::array::from_fn(|k| &values[k * rows..(k + 1) * rows]);
    for r in 0..rows {
        let mut acc = if SEPARATE { -0.0 } else { out[r] };
        for k in 0..M {
            acc += vs[k][r] * xs[k][r];
        }
        out[r] = if SEPARATE { out[r] + acc } else { acc };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The entry-by-entry updates the products must reproduce bit for bit.
    fn reference(n: usize, entries: &[(usize, usize, f64)], x: &[f64], out: &mut [f64]) {
        for &(i, j, a) in entries {
            out[i] += a * x[j];
        }
        assert_eq!(out.len(), n);
    }

    /// out_i += (Σ_j a_ij x_j from −0), the row sums `add_row_sums` must reproduce.
    fn reference_sums(n: usize, entries: &[(usize, usize, f64)], x: &[f64], out: &mut [f64]) {
        let mut sums = vec![-0.0; n];
        reference(n, entries, x, &mut sums);
        for (i, o) in out.iter_mut().enumerate() {
            if entries.iter().any(|e| e.0 == i) {
                *o += sums[i];
            }
        }
    }

    fn check(n: usize, cols: usize, entries: &[(usize, usize, f64)]) -> Rows {
        let rows = Rows::new(n, entries.iter().copied());
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut random = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..20 {
            let x: Vec<f64> = (0..cols).map(|_| random() * 1e3).collect();
            let start: Vec<f64> = (0..n).map(|_| random()).collect();
            let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            let (mut a, mut b) = (start.clone(), start.clone());
            rows.add_product(&x, &mut a);
            reference(n, entries, &x, &mut b);
            assert_eq!(bits(&a), bits(&b));
            let (mut a, mut b) = (start.clone(), start);
            rows.add_row_sums(&x, &mut a);
            reference_sums(n, entries, &x, &mut b);
            assert_eq!(bits(&a), bits(&b));
        }
        rows
    }

    #[test]
    fn a_tridiagonal_matrix_is_one_band_between_two_scattered_rows() {
        let n: usize = 50;
        let mut entries = Vec::new();
        for i in 0..n {
            for j in [i.wrapping_sub(1), i, i + 1] {
                if j < n {
                    entries.push((i, j, 1.0 + 0.01 * (i * n + j) as f64));
                }
            }
        }
        let rows = check(n, n, &entries);
        assert!(matches!(
            rows.runs[..],
            [
                Run::Scattered { from: 0, to: 2 },
                Run::Band {
                    first: 1,
                    rows: 48,
                    ..
                },
                Run::Scattered { from: 2, to: 4 }
            ]
        ));
    }

    #[test]
    fn bands_keep_each_rows_order_and_any_width() {
        // K then C over [q, q'] (entries out of column order within a row), a wide band of 7
        // offsets, empty rows, and rows without a pattern.
        let n = 40;
        let mut entries = Vec::new();
        for i in 0..n {
            match i {
                0..=9 => {
                    entries.push((i, n + i, 2.0 + i as f64));
                    entries.push((i, i, -1.5));
                }
                10..=19 => {}
                20..=31 => {
                    for d in 0..7 {
                        entries.push((i, i + d - 3, 0.1 * d as f64 + i as f64));
                    }
                }
                _ => entries.push((i, (i * 7) % n, 3.0)),
            }
        }
        check(n, 2 * n, &entries);
    }
}
