//! Running a sweep: the cases of a shard evaluated in parallel (rayon), results in case order
//! whatever the thread count, a summary of each metric's extremes, CSV rows, and the manifest
//! that lets shards be merged.

use rayon::prelude::*;

use crate::evaluate::{Evaluator, Values};
use crate::grid::{Grid, Shard};

/// Cases handed to one evaluator at a time.
const CHUNK: usize = 512;

/// The result of one case.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseResult {
    /// Its index in the whole grid.
    pub index: usize,
    /// The metric values, or why the case failed.
    pub metrics: Result<Values, String>,
}

/// Evaluates every case of `shard` on `jobs` threads (0: one per core); `progress` is told how
/// many cases are done (called from the worker threads).
pub fn run(
    grid: &Grid,
    shard: Shard,
    evaluator: &Evaluator,
    jobs: usize,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<CaseResult>, String> {
    let cases: Vec<usize> = (0..grid.len()).filter(|&k| shard.contains(k)).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| format!("cannot start {jobs} threads: {e}"))?;
    let done = std::sync::atomic::AtomicUsize::new(0);
    // Chunks of cases: an evaluator batches what its path allows within a chunk and writes
    // into the chunk's slots of the result (allocated once, in case order); the progress
    // counter is touched once per chunk.
    // The results are allocated once, in case order, and each chunk's are moved in from a
    // small buffer that stays in cache.
    let mut results: Vec<CaseResult> = cases
        .iter()
        .map(|&index| CaseResult {
            index,
            metrics: Ok(Values::new()),
        })
        .collect();
    pool.install(|| {
        results.par_chunks_mut(CHUNK).for_each_init(
            || (evaluator.clone(), Vec::new(), Vec::new()),
            |(ev, values, slots), out| {
                values.clear();
                values.extend(out.iter().map(|r| grid.case(r.index)));
                slots.clear();
                slots.resize(out.len(), Ok(Values::new()));
                ev.evaluate_into(values, slots);
                for (r, m) in out.iter_mut().zip(slots.drain(..)) {
                    r.metrics = m;
                }
                let d = done.fetch_add(out.len(), std::sync::atomic::Ordering::Relaxed);
                progress(d + out.len());
            },
        );
    });
    Ok(results)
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
pub fn extremes(metrics: &[String], results: &[CaseResult]) -> Vec<Extremes> {
    metrics
        .iter()
        .enumerate()
        .map(|(j, m)| {
            let mut e = Extremes {
                metric: m.clone(),
                min: None,
                max: None,
            };
            for r in results {
                if let Ok(v) = &r.metrics {
                    let x = v[j];
                    if e.min.is_none_or(|(m, _)| x < m) {
                        e.min = Some((x, r.index));
                    }
                    if e.max.is_none_or(|(m, _)| x > m) {
                        e.max = Some((x, r.index));
                    }
                }
            }
            e
        })
        .collect()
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
pub fn csv(grid: &Grid, metrics: &[String], results: &[CaseResult]) -> String {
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
    for r in results {
        let _ = write!(s, "{}", r.index);
        for v in grid.case(r.index) {
            let _ = write!(s, ",{v}");
        }
        match &r.metrics {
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
