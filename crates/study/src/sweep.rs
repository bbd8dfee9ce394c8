//! Running a sweep: the cases of a shard evaluated in parallel (rayon), results in case order
//! whatever the thread count, a summary of each metric's extremes, CSV rows, and the manifest
//! that lets shards be merged.

use rayon::prelude::*;

use crate::evaluate::Evaluator;
use crate::grid::{Grid, Shard};

/// Cases handed to one evaluator at a time.
const CHUNK: usize = 512;

/// The results of a shard's cases, column by column: the r-th case of the shard is grid case
/// `shard.index + r * shard.count`, its metrics are `values[r * width..(r + 1) * width]`, and
/// the cases that failed are listed apart with the reason (their values are NaN).
#[derive(Clone, Debug, PartialEq)]
pub struct Results {
    /// The shard the cases belong to.
    pub shard: Shard,
    /// Metrics per case.
    pub width: usize,
    /// The metric values, case after case.
    pub values: Vec<f64>,
    /// (r, why) for each case r that failed, in order.
    pub errors: Vec<(usize, String)>,
}

impl Results {
    /// The number of cases.
    pub fn len(&self) -> usize {
        self.values.len().checked_div(self.width).unwrap_or(0)
    }

    /// Whether there is no case.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The grid index of the r-th case.
    pub fn index(&self, r: usize) -> usize {
        self.shard.index + r * self.shard.count
    }

    /// Each case in order: its grid index and its metric values or why it failed.
    pub fn iter(&self) -> impl Iterator<Item = (usize, Result<&[f64], &str>)> + '_ {
        let mut failures = self.errors.iter().peekable();
        self.values
            .chunks_exact(self.width)
            .enumerate()
            .map(move |(r, row)| {
                let failed = failures.next_if(|(k, _)| *k == r);
                let result = match failed {
                    Some((_, e)) => Err(e.as_str()),
                    None => Ok(row),
                };
                (self.index(r), result)
            })
    }
}

/// Evaluates every case of `shard` on `jobs` threads (0: one per core); `progress` is told how
/// many cases are done (called from the worker threads).
pub fn run(
    grid: &Grid,
    shard: Shard,
    evaluator: &Evaluator,
    jobs: usize,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Results, String> {
    let count = shard.cases_of(grid.len());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| format!("cannot start {jobs} threads: {e}"))?;
    let width = evaluator.width();
    let d = grid.names.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    // The values are allocated once, in case order; each chunk of cases is evaluated straight
    // into its rows, its failures kept apart and concatenated in order at the end. The
    // progress counter is touched once per chunk.
    let mut values = vec![0.0; count * width];
    let errors: Vec<Vec<(usize, String)>> = pool.install(|| {
        values
            .par_chunks_mut(CHUNK * width.max(1))
            .enumerate()
            .map_init(
                || (evaluator.clone(), Vec::new()),
                |(ev, gathered), (chunk, rows)| {
                    let first = chunk * CHUNK;
                    let cases = rows.len() / width.max(1);
                    let inputs: &[f64] = if shard.count == 1 {
                        &grid.values[first * d..(first + cases) * d]
                    } else {
                        gathered.clear();
                        for r in first..first + cases {
                            gathered.extend_from_slice(grid.case(shard.index + r * shard.count));
                        }
                        gathered
                    };
                    let mut errors = Vec::new();
                    ev.evaluate_into(inputs, rows, &mut errors);
                    for e in &mut errors {
                        e.0 += first;
                    }
                    let n = done.fetch_add(cases, std::sync::atomic::Ordering::Relaxed);
                    progress(n + cases);
                    errors
                },
            )
            .collect()
    });
    Ok(Results {
        shard,
        width,
        values,
        errors: errors.into_iter().flatten().collect(),
    })
}

/// The smallest and largest value of one metric and where they are.
#[derive(Clone, Debug, PartialEq)]
pub struct Extremes {
    /// The metric's text.
    pub metric: String,
    /// (value, case index) of the minimum, when any case succeeded.
    pub min: Option<(f64, usize)>,
    /// (value, case index) of the maximum.
    pub max: Option<(f64, usize)>,
}

/// Each metric's extremes over the successful cases.
pub fn extremes(metrics: &[String], results: &Results) -> Vec<Extremes> {
    let mut all: Vec<Extremes> = metrics
        .iter()
        .map(|m| Extremes {
            metric: m.clone(),
            min: None,
            max: None,
        })
        .collect();
    for (index, row) in results.iter() {
        let Ok(row) = row else { continue };
        for (e, &x) in all.iter_mut().zip(row) {
            if e.min.is_none_or(|(m, _)| x < m) {
                e.min = Some((x, index));
            }
            if e.max.is_none_or(|(m, _)| x > m) {
                e.max = Some((x, index));
            }
        }
    }
    all
}

/// A CSV field, quoted when it holds a comma, quote or newline.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The CSV: `index`, the swept names, the metrics, `error`; one row per case, in case order.
pub fn csv(grid: &Grid, metrics: &[String], results: &Results) -> String {
    let mut s = String::new();
    let header: Vec<String> = std::iter::once("index".to_string())
        .chain(grid.names.iter().cloned())
        .chain(metrics.iter().map(|m| csv_field(m)))
        .chain(std::iter::once("error".to_string()))
        .collect();
    s.push_str(&header.join(","));
    s.push('\n');
    // Formatting straight into the string: no temporary per field.
    use std::fmt::Write as _;
    s.reserve(results.len() * 16 * (1 + grid.names.len() + metrics.len()));
    for (index, row) in results.iter() {
        let _ = write!(s, "{index}");
        for v in grid.case(index) {
            let _ = write!(s, ",{v}");
        }
        match row {
            Ok(vals) => {
                for v in vals {
                    let _ = write!(s, ",{v}");
                }
                s.push(',');
            }
            Err(e) => {
                for _ in metrics {
                    s.push(',');
                }
                s.push(',');
                s.push_str(&csv_field(e));
            }
        }
        s.push('\n');
    }
    s
}

/// FNV-1a, 64 bits: a stable fingerprint of the model text and of the sweep's definition.
pub fn fingerprint(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_pair_each_row_with_its_grid_index_and_failure() {
        let results = Results {
            shard: Shard { index: 1, count: 3 },
            width: 2,
            values: vec![1.0, 2.0, f64::NAN, f64::NAN, 5.0, 6.0],
            errors: vec![(1, "singular".to_string())],
        };
        let rows: Vec<(usize, Result<&[f64], &str>)> = results.iter().collect();
        assert_eq!(
            rows,
            vec![
                (1, Ok(&[1.0, 2.0][..])),
                (4, Err("singular")),
                (7, Ok(&[5.0, 6.0][..]))
            ]
        );
        let e = extremes(&["a".into(), "b".into()], &results);
        assert_eq!((e[0].min, e[0].max), (Some((1.0, 1)), Some((5.0, 7))));
        assert_eq!((e[1].min, e[1].max), (Some((2.0, 1)), Some((6.0, 7))));
    }
}
