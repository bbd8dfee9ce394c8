//! Running a sweep: the cases of a shard evaluated in parallel (rayon), results in case order
//! whatever the thread count, a summary of each metric's extremes, CSV rows, and the manifest
//! that lets shards be merged.

use rayon::prelude::*;

use crate::error::CaseError;
use crate::evaluate::Evaluator;
use crate::grid::{Grid, Shard};

/// Cases handed to one evaluator at a time.
const CHUNK: usize = 512;

/// The results of a shard's cases, column by column: the r-th case of the shard is grid case
/// `shard.index + r * shard.count`, its metrics are `values[r * width..(r + 1) * width]`, and
/// the cases that failed are listed apart with the reason (their values are NaN), as the CSV
/// writes it (so that cases read back from a file, and those evaluated, are alike).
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

/// The most shard rows one block holds. A sweep is evaluated, and written, block by block, so
/// its rows reach the file in order as it goes and an interrupted sweep loses at most the block
/// in flight; blocks are sized to take about [`BLOCK_SECONDS`] (whole chunks, one chunk per
/// thread at first), which changes nothing in the results.
pub const BLOCK: usize = 64 * CHUNK;

/// The work one block aims at, in seconds.
pub const BLOCK_SECONDS: f64 = 0.5;

/// The results of a run of consecutive shard rows, handed to [`run_blocks`]'s sink.
#[derive(Clone, Debug, PartialEq)]
pub struct Block<'a> {
    /// The shard row of its first case.
    pub first: usize,
    /// Metrics per case.
    pub width: usize,
    /// Its cases' metric values, case after case.
    pub values: &'a [f64],
    /// (shard row, why) of each case that failed, in order.
    pub errors: &'a [(usize, CaseError)],
}

/// The worker threads of a sweep could not start.
#[derive(Debug, thiserror::Error)]
#[error("cannot start {jobs} threads: {source}")]
pub struct ThreadsError {
    /// The threads asked for (0: one per core).
    pub jobs: usize,
    /// Why.
    #[source]
    pub source: rayon::ThreadPoolBuildError,
}

/// Why [`run_blocks`] stopped: the threads did not start, or the sink failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError<E> {
    /// The worker threads could not start.
    #[error("{0}")]
    Threads(#[from] ThreadsError),
    /// The sink's error.
    #[error("{0}")]
    Sink(E),
}

/// A thread's evaluator, taken from a shared stock and put back when the thread is done with
/// it, so that each block does not clone the evaluator afresh for every thread.
struct Lease<'a> {
    evaluator: Option<Evaluator>,
    stock: &'a std::sync::Mutex<Vec<Evaluator>>,
}

impl Drop for Lease<'_> {
    fn drop(&mut self) {
        if let (Some(e), Ok(mut stock)) = (self.evaluator.take(), self.stock.lock()) {
            stock.push(e);
        }
    }
}

/// Evaluates the cases of `shard` from shard row `from` on, on `jobs` threads (0: one per
/// core), in blocks of [`BLOCK`] rows, handing each block to `sink` in case order (a sink's
/// error stops the run). `progress` is told how many of the shard's cases are done.
pub fn run_blocks<E>(
    grid: &Grid,
    shard: Shard,
    evaluator: &Evaluator,
    jobs: usize,
    from: usize,
    progress: &(dyn Fn(usize) + Sync),
    sink: &mut dyn FnMut(Block<'_>) -> Result<(), E>,
) -> Result<(), RunError<E>> {
    let count = shard.cases_of(grid.len());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|source| ThreadsError { jobs, source })?;
    let width = evaluator.width();
    let d = grid.names.len();
    let done = std::sync::atomic::AtomicUsize::new(from);
    let stock = std::sync::Mutex::new(Vec::<Evaluator>::new());
    let mut values = Vec::new();
    let mut first = from;
    let mut size = CHUNK * pool.current_num_threads();
    while first < count {
        let cases = size.min(count - first);
        let started = std::time::Instant::now();
        values.clear();
        values.resize(cases * width, 0.0);
        // Each chunk of cases is evaluated straight into its rows, its failures kept apart and
        // concatenated in order; the progress counter is touched once per chunk.
        let errors: Vec<Vec<(usize, CaseError)>> = pool.install(|| {
            values
                .par_chunks_mut(CHUNK * width.max(1))
                .enumerate()
                .map_init(
                    || Lease {
                        evaluator: Some(
                            stock
                                .lock()
                                .ok()
                                .and_then(|mut s| s.pop())
                                .unwrap_or_else(|| evaluator.clone()),
                        ),
                        stock: &stock,
                    },
                    |lease, (chunk, rows)| {
                        let start = first + chunk * CHUNK;
                        let n = rows.len() / width.max(1);
                        let mut gathered = Vec::new();
                        let inputs: &[f64] = if shard.count == 1 {
                            &grid.values[start * d..(start + n) * d]
                        } else {
                            for r in start..start + n {
                                gathered
                                    .extend_from_slice(grid.case(shard.index + r * shard.count));
                            }
                            &gathered
                        };
                        let mut errors = Vec::new();
                        if let Some(ev) = lease.evaluator.as_mut() {
                            ev.evaluate_into(inputs, rows, &mut errors);
                        }
                        for e in &mut errors {
                            e.0 += start;
                        }
                        let reached = done.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
                        progress(reached + n);
                        errors
                    },
                )
                .collect()
        });
        let errors: Vec<(usize, CaseError)> = errors.into_iter().flatten().collect();
        sink(Block {
            first,
            width,
            values: &values,
            errors: &errors,
        })
        .map_err(RunError::Sink)?;
        first += cases;
        let rate = cases as f64 / started.elapsed().as_secs_f64().max(1e-6);
        size = ((rate * BLOCK_SECONDS / CHUNK as f64) as usize).clamp(1, BLOCK / CHUNK) * CHUNK;
    }
    Ok(())
}

/// Evaluates every case of `shard` on `jobs` threads (0: one per core); `progress` is told how
/// many cases are done (called from the worker threads).
pub fn run(
    grid: &Grid,
    shard: Shard,
    evaluator: &Evaluator,
    jobs: usize,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Results, ThreadsError> {
    let mut results = Results {
        shard,
        width: evaluator.width(),
        values: Vec::with_capacity(shard.cases_of(grid.len()) * evaluator.width()),
        errors: Vec::new(),
    };
    let run = run_blocks(grid, shard, evaluator, jobs, 0, progress, &mut |block| {
        results.extend(&block);
        Ok::<(), std::convert::Infallible>(())
    });
    match run {
        Ok(()) => Ok(results),
        Err(RunError::Threads(e)) => Err(e),
        Err(RunError::Sink(never)) => match never {},
    }
}

impl Results {
    /// Appends a block (which must start at the next row), its failures as their messages.
    pub fn extend(&mut self, block: &Block<'_>) {
        debug_assert_eq!(block.first, self.len());
        self.values.extend_from_slice(block.values);
        self.errors
            .extend(block.errors.iter().map(|(r, e)| (*r, e.to_string())));
    }

    /// The CSV lines of rows `rows` (shard rows), without the header.
    pub fn csv_rows(&self, grid: &Grid, rows: std::ops::Range<usize>) -> String {
        let mut s = String::with_capacity(rows.len() * 16 * (1 + grid.names.len() + self.width));
        let first_error = self.errors.partition_point(|e| e.0 < rows.start);
        let mut failures = self.errors[first_error..].iter().peekable();
        for r in rows {
            let failed = failures.next_if(|(k, _)| *k == r).map(|(_, e)| e.as_str());
            let index = self.index(r);
            let row = match failed {
                Some(e) => Err(e),
                None => Ok(&self.values[r * self.width..(r + 1) * self.width]),
            };
            crate::table::write_row(&mut s, index, grid.case(index), self.width, row);
        }
        s
    }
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
    // A metric at a time down its column, passing over the failed rows (`errors` is in row
    // order): a tight loop, where row by row through `Results::iter` cost more per row than
    // writing it.
    for (m, e) in all.iter_mut().enumerate().take(results.width) {
        let mut failures = results.errors.iter().map(|&(r, _)| r).peekable();
        for r in 0..results.len() {
            if failures.next_if_eq(&r).is_some() {
                continue;
            }
            let x = results.values[r * results.width + m];
            if e.min.is_none_or(|(low, _)| x < low) {
                e.min = Some((x, results.index(r)));
            }
            if e.max.is_none_or(|(high, _)| x > high) {
                e.max = Some((x, results.index(r)));
            }
        }
    }
    all
}

/// The CSV: `index`, the swept names, the metrics, `error`; one row per case, in case order
/// (the format of [`crate::table`]).
pub fn csv(grid: &Grid, metrics: &[String], results: &Results) -> String {
    let mut s = crate::table::header(&grid.names, metrics);
    s.push('\n');
    s.push_str(&results.csv_rows(grid, 0..results.len()));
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

    #[test]
    fn failed_cases_carry_their_typed_reason_until_the_results_record_its_text() {
        let src = "sulky: 1\nunits: none\nparameters: {m: 1, k: 4, c: 0, zeta: 1}\ncoordinates: {x: {initial: 0}}\ninputs: {y: sin(2*t)}\ncomponents:\n  - {type: mass, name: body, coordinate: x, value: m}\n  - {type: spring, name: spring, between: [x, y], stiffness: k}\n  - {type: damper, name: shock, between: [x, y], coefficient: c}\n";
        let model = sulky_model::load_str(src, "sdof.yaml", &[]).unwrap();
        let mut eqs = sulky_mech::derive(&model).unwrap();
        let names = vec!["k".to_string()];
        let metrics = [crate::Metric::parse("amplitude(x)").unwrap()];
        let settings = sulky_ode::Settings::default();
        let mut ev = Evaluator::new(&model, &mut eqs, &names, &metrics, settings, 0.0).unwrap();
        // k = 4 with m = 1 and no damping resonates at ω = 2 rad/s.
        let e = ev.evaluate(&[4.0]).unwrap_err();
        assert!(
            matches!(e, CaseError::Singular { omega } if omega.to_bits() == 2f64.to_bits()),
            "{e:?}"
        );
        assert!(
            e.to_string()
                .starts_with("amplitude(...): K − ω²M + iωC is singular at ω = 2 rad/s"),
            "{e}"
        );
        let grid = Grid::expand(
            &[crate::Range::parse("k=[1, 4, 9]").unwrap()],
            &|_| Some(0.0),
            &sulky_expr::NoUnits,
        )
        .unwrap();
        let mut seen = Vec::new();
        let stopped = run_blocks(&grid, Shard::ALL, &ev, 1, 0, &|_| {}, &mut |block| {
            seen.extend(block.errors.iter().cloned());
            Err("disk full")
        });
        assert!(matches!(stopped, Err(RunError::Sink("disk full"))));
        assert_eq!(seen.len(), 1);
        assert!(
            matches!(seen[0], (1, CaseError::Singular { .. })),
            "{seen:?}"
        );
        let results = run(&grid, Shard::ALL, &ev, 1, &|_| {}).unwrap();
        assert_eq!(results.errors, vec![(1, seen[0].1.to_string())]);
    }
}
