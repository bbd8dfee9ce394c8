//! The cases of a sweep: the ranges expanded in order, each later range evaluated with the
//! values chosen before it, case by case (row-major: the last range varies fastest).

use sulky_expr::UnitResolver;

use crate::range::{Range, RangeError};

/// The most cases a sweep may have.
pub const MAX_CASES: usize = 50_000_000;

/// Every case of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// The swept names, in order.
    pub names: Vec<String>,
    /// The values of case k are `values[k * names.len()..(k + 1) * names.len()]`.
    pub values: Vec<f64>,
}

impl Grid {
    /// Expands `ranges`; `parameters` gives the model's parameter values.
    pub fn expand(
        ranges: &[Range],
        parameters: &dyn Fn(&str) -> Option<f64>,
        units: &dyn UnitResolver,
    ) -> Result<Grid, RangeError> {
        let names: Vec<String> = ranges.iter().map(|r| r.name.clone()).collect();
        for (i, r) in ranges.iter().enumerate() {
            if names[..i].contains(&r.name) {
                return Err(RangeError {
                    text: r.text.clone(),
                    message: format!("`{}` is swept twice", r.name),
                });
            }
            if parameters(&r.name).is_none() {
                return Err(RangeError {
                    text: r.text.clone(),
                    message: format!("`{}` is not a parameter of the model", r.name),
                });
            }
        }
        // Counted before anything is made: refusing a sweep too large to run must not cost
        // the memory of its cases.
        let total = Grid::count(ranges, parameters, units)?;
        let mut values = Vec::with_capacity(total * ranges.len());
        let mut visited = 0usize;
        Grid::runs(
            ranges,
            parameters,
            units,
            &mut |earlier: &[f64], last: &[f64]| {
                // The count above bounds the cases; this keeps `walk`'s limit should it not.
                visited = visited.saturating_add(last.len());
                if visited > MAX_CASES {
                    return Err(too_many_cases(first_text(ranges)));
                }
                for &v in last {
                    // A case is a few numbers: pushed, where `extend_from_slice` calls `memcpy`.
                    for &x in earlier {
                        values.push(x);
                    }
                    values.push(v);
                }
                Ok(())
            },
        )?;
        Ok(Grid { names, values })
    }

    /// Visits the cases of `ranges` in order, as [`Grid::expand`] lists them, without storing
    /// them: `visit` receives each case's values (memory is one range's values per swept
    /// name, whatever the number of cases). Stops at the first error, `visit`'s or a range's;
    /// more than [`MAX_CASES`] cases is an error.
    pub fn walk<E, F>(
        ranges: &[Range],
        parameters: &dyn Fn(&str) -> Option<f64>,
        units: &dyn UnitResolver,
        visit: &mut F,
    ) -> Result<(), E>
    where
        E: From<RangeError>,
        F: FnMut(&[f64]) -> Result<(), E> + ?Sized,
    {
        let mut visited = 0usize;
        let mut case: Vec<f64> = Vec::with_capacity(ranges.len());
        Grid::runs(
            ranges,
            parameters,
            units,
            &mut |earlier: &[f64], last: &[f64]| {
                case.clear();
                case.extend_from_slice(earlier);
                let mut one = |case: &[f64]| {
                    if visited >= MAX_CASES {
                        return Err(E::from(too_many_cases(first_text(ranges))));
                    }
                    visited += 1;
                    visit(case)
                };
                let at = case.len();
                case.push(0.0);
                for &v in last {
                    case[at] = v;
                    one(&case)?;
                }
                Ok(())
            },
        )
    }

    /// The number of cases `ranges` give, at most [`MAX_CASES`] (more is an error), without
    /// making them: ranges that read no earlier swept value multiply; a range that does is
    /// counted for each combination of the earlier values it reads.
    pub fn count(
        ranges: &[Range],
        parameters: &dyn Fn(&str) -> Option<f64>,
        units: &dyn UnitResolver,
    ) -> Result<usize, RangeError> {
        let too_many = |r: &Range| too_many_cases(&r.text);
        let Some(last) = ranges.len().checked_sub(1) else {
            return Ok(0);
        };
        // The ranges from the first one that depends on an earlier swept value onwards are
        // counted by walking the combinations before it; those before it just multiply.
        let names: Vec<String> = ranges.iter().map(|r| r.name.clone()).collect();
        let first_dependent = (1..ranges.len())
            .find(|&i| ranges[i].reads_any(&names[..i]))
            .unwrap_or(ranges.len());
        let mut independent: usize = 1;
        for r in &ranges[..first_dependent] {
            independent = independent
                .checked_mul(r.count(parameters, units)?)
                .filter(|&n| n <= MAX_CASES)
                .ok_or_else(|| too_many(r))?;
        }
        if first_dependent == ranges.len() {
            return Ok(independent);
        }
        // Walk the values of ranges[..first_dependent] (each at most MAX_CASES long) and count
        // the rest recursively for each.
        let mut chosen: Vec<f64> = Vec::with_capacity(ranges.len());
        let mut total = 0usize;
        Grid::count_from(
            ranges,
            &names,
            0,
            last,
            parameters,
            units,
            &mut chosen,
            &mut total,
        )?;
        Ok(total)
    }

    #[allow(clippy::too_many_arguments, reason = "the walk's state")]
    fn count_from(
        ranges: &[Range],
        names: &[String],
        depth: usize,
        last: usize,
        parameters: &dyn Fn(&str) -> Option<f64>,
        units: &dyn UnitResolver,
        chosen: &mut Vec<f64>,
        total: &mut usize,
    ) -> Result<(), RangeError> {
        let lookup = |n: &str| {
            names[..depth]
                .iter()
                .position(|s| s == n)
                .map(|i| chosen[i])
                .or_else(|| parameters(n))
        };
        let range = &ranges[depth];
        if depth == last {
            *total = total
                .checked_add(range.count(&lookup, units)?)
                .filter(|&n| n <= MAX_CASES)
                .ok_or_else(|| too_many_cases(&ranges[0].text))?;
            return Ok(());
        }
        if range.count(&lookup, units)? > MAX_CASES {
            return Err(too_many_cases(&range.text));
        }
        for v in range.values(&lookup, units)? {
            chosen.push(v);
            Grid::count_from(
                ranges,
                names,
                depth + 1,
                last,
                parameters,
                units,
                chosen,
                total,
            )?;
            chosen.pop();
        }
        Ok(())
    }

    /// The cases of `ranges` in order, a run at a time: `visit` receives the values of every
    /// range but the last, and all the last range's values for them (the cases of a run
    /// differ only in the last value). With no range there is no case, as [`Grid::count`]
    /// and [`Grid::expand`] have it.
    /// Generic in the visitor, so that [`Grid::expand`]'s loop over a run is inlined.
    fn runs<E, F>(
        ranges: &[Range],
        parameters: &dyn Fn(&str) -> Option<f64>,
        units: &dyn UnitResolver,
        visit: &mut F,
    ) -> Result<(), E>
    where
        E: From<RangeError>,
        F: FnMut(&[f64], &[f64]) -> Result<(), E> + ?Sized,
    {
        let names: Vec<String> = ranges.iter().map(|r| r.name.clone()).collect();
        let mut chosen = Vec::with_capacity(ranges.len());
        Grid::runs_from(ranges, &names, parameters, units, &mut chosen, visit)
    }

    /// [`Grid::runs`] from the values `chosen` so far.
    fn runs_from<E, F>(
        ranges: &[Range],
        names: &[String],
        parameters: &dyn Fn(&str) -> Option<f64>,
        units: &dyn UnitResolver,
        chosen: &mut Vec<f64>,
        visit: &mut F,
    ) -> Result<(), E>
    where
        E: From<RangeError>,
        F: FnMut(&[f64], &[f64]) -> Result<(), E> + ?Sized,
    {
        let depth = chosen.len();
        let Some(range) = ranges.get(depth) else {
            return Ok(()); // no range at all
        };
        let lookup = |n: &str| {
            names[..depth]
                .iter()
                .position(|s| s == n)
                .map(|i| chosen[i])
                .or_else(|| parameters(n))
        };
        let values = range.values(&lookup, units)?;
        if depth + 1 == ranges.len() {
            return visit(chosen, &values);
        }
        for v in values {
            chosen.push(v);
            Grid::runs_from(ranges, names, parameters, units, chosen, visit)?;
            chosen.pop();
        }
        Ok(())
    }

    /// The number of cases.
    pub fn len(&self) -> usize {
        self.values.len().checked_div(self.names.len()).unwrap_or(0)
    }

    /// Whether there is no case.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values of case k.
    pub fn case(&self, k: usize) -> &[f64] {
        let d = self.names.len();
        &self.values[k * d..(k + 1) * d]
    }
}

/// The text of the first range, which a sweep's size errors point at.
fn first_text(ranges: &[Range]) -> &str {
    ranges.first().map_or("", |r| r.text.as_str())
}

/// The error of a sweep beyond [`MAX_CASES`] cases, at the range `text`.
fn too_many_cases(text: &str) -> RangeError {
    RangeError {
        text: text.to_string(),
        message: format!(
            "the sweep has more than {MAX_CASES} cases; split it or use coarser ranges"
        ),
    }
}

/// A shard that cannot be read, or found in the environment of a job array.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Not `i/n` with 0 ≤ i < n.
    #[error("`{0}`: write i/n with 0 <= i < n, such as 3/16")]
    Malformed(String),
    /// Neither a Slurm array task nor a Kubernetes indexed Job.
    #[error("neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set")]
    NoTaskIndex,
    /// A task index without the number of tasks.
    #[error("the number of shards is not given and SLURM_ARRAY_TASK_COUNT is not set")]
    NoTaskCount,
}

/// Which cases a shard runs: `i/n` runs every case k with k mod n = i.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard, from 0.
    pub index: usize,
    /// How many shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Reads `i/n` (0 ≤ i < n).
    pub fn parse(text: &str) -> Result<Shard, ShardError> {
        let bad = || ShardError::Malformed(text.to_string());
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// The shard of this task of a job array: the task index of a Slurm job array (SLURM_ARRAY_TASK_ID, with
    /// SLURM_ARRAY_TASK_COUNT) or a Kubernetes indexed Job (JOB_COMPLETION_INDEX, with the
    /// count given).
    pub fn from_environment(
        get: &dyn Fn(&str) -> Option<String>,
        count: Option<usize>,
    ) -> Result<Shard, ShardError> {
        let index = get("SLURM_ARRAY_TASK_ID")
            .or_else(|| get("JOB_COMPLETION_INDEX"))
            .ok_or(ShardError::NoTaskIndex)?;
        let count = match count {
            Some(c) => c,
            None => get("SLURM_ARRAY_TASK_COUNT")
                .and_then(|c| c.trim().parse().ok())
                .ok_or(ShardError::NoTaskCount)?,
        };
        Shard::parse(&format!("{}/{count}", index.trim()))
    }

    /// How many of the cases 0..total this shard runs.
    pub fn cases_of(self, total: usize) -> usize {
        total.saturating_sub(self.index).div_ceil(self.count)
    }

    /// Whether case k is in this shard.
    pub fn contains(self, k: usize) -> bool {
        k % self.count == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sulky_expr::NoUnits;

    #[test]
    fn dependent_ranges_expand_case_by_case() {
        let ranges = [
            Range::parse("k=[1, 4]").unwrap(),
            Range::parse("c=linspace(0, sqrt(k), k + 1)").unwrap(),
        ];
        let params = |n: &str| matches!(n, "k" | "c").then_some(0.0);
        let g = Grid::expand(&ranges, &params, &NoUnits).unwrap();
        assert_eq!(g.len(), 2 + 5);
        assert_eq!(g.case(1), &[1.0, 1.0]);
        assert_eq!(g.case(6), &[4.0, 2.0]);
    }

    #[test]
    fn counting_agrees_with_expanding_and_refuses_oversized_sweeps_without_expanding() {
        let params = |n: &str| matches!(n, "k" | "c" | "m").then_some(2.0);
        for texts in [
            vec!["k=linspace(1, 3, 7)", "c=range(0, 1, 0.25)"],
            vec!["k=[1, 4, 9]", "c=linspace(0, sqrt(k*m), k + 1)"],
            vec!["m=[1, 2]", "k=logspace(0, 1, 3)", "c=range(0, k, 1)"],
        ] {
            let ranges: Vec<Range> = texts.iter().map(|t| Range::parse(t).unwrap()).collect();
            let counted = Grid::count(&ranges, &params, &NoUnits).unwrap();
            let grid = Grid::expand(&ranges, &params, &NoUnits).unwrap();
            assert_eq!(counted, grid.len(), "{texts:?}");
        }
        // 10^8 independent cases and 10^8 dependent ones: refused by counting (a grid of that
        // size would take gigabytes before its own limit were reached).
        for texts in [
            ["k=linspace(0, 1, 10000)", "c=linspace(0, 1, 10000)"],
            ["k=linspace(1, 2, 10000)", "c=linspace(0, k, 10000)"],
        ] {
            let ranges: Vec<Range> = texts.iter().map(|t| Range::parse(t).unwrap()).collect();
            let e = Grid::count(&ranges, &params, &NoUnits).unwrap_err();
            assert!(e.message.contains("more than"), "{e}");
            assert!(Grid::expand(&ranges, &params, &NoUnits).is_err());
        }
    }

    #[test]
    fn walking_visits_the_expanded_cases_in_order_and_stops_at_the_visitor_s_error() {
        let ranges = [
            Range::parse("k=[1, 4]").unwrap(),
            Range::parse("c=linspace(0, sqrt(k), k + 1)").unwrap(),
        ];
        let params = |n: &str| matches!(n, "k" | "c").then_some(0.0);
        // Case by case, written out: k = 1 gives c = 0, 1; k = 4 gives c = 0, 0.5, ..., 2.
        let mut seen: Vec<Vec<f64>> = Vec::new();
        Grid::walk(&ranges, &params, &NoUnits, &mut |case| {
            seen.push(case.to_vec());
            Ok::<(), RangeError>(())
        })
        .unwrap();
        let written: Vec<Vec<f64>> = [(1.0, 0.0), (1.0, 1.0)]
            .into_iter()
            .chain((0..5).map(|i| (4.0, f64::from(i) * 0.5)))
            .map(|(k, c)| vec![k, c])
            .collect();
        assert_eq!(seen, written);
        let mut visits = 0;
        let stopped = Grid::walk(&ranges, &params, &NoUnits, &mut |_| {
            visits += 1;
            if visits == 3 {
                Err(RangeError {
                    text: "stop".into(),
                    message: "stopped".into(),
                })
            } else {
                Ok(())
            }
        });
        assert_eq!(
            (visits, stopped.unwrap_err().message.as_str()),
            (3, "stopped")
        );
    }

    #[test]
    fn expanding_stores_the_cases_walking_visits_for_any_number_of_ranges() {
        // Three ranges, the middle one reading the first; one; and none (no case).
        let ranges = [
            Range::parse("a=[1, 2]").unwrap(),
            Range::parse("b=linspace(0, a, 2*a + 1)").unwrap(),
            Range::parse("c=[10, 20, 30]").unwrap(),
        ];
        let params = |n: &str| matches!(n, "a" | "b" | "c").then_some(0.0);
        for ranges in [&ranges[..], &ranges[..1], &[]] {
            let grid = Grid::expand(ranges, &params, &NoUnits).unwrap();
            let mut walked = Vec::new();
            let mut cases = 0;
            Grid::walk(ranges, &params, &NoUnits, &mut |case| {
                walked.extend_from_slice(case);
                cases += 1;
                Ok::<(), RangeError>(())
            })
            .unwrap();
            assert_eq!(grid.values, walked);
            assert_eq!(cases, Grid::count(ranges, &params, &NoUnits).unwrap());
            if ranges.len() == 3 {
                // a = 1: b = 0, 0.5, 1; a = 2: b = 0, 0.5, ..., 2; each with c = 10, 20, 30.
                assert_eq!(cases, (3 + 5) * 3);
                assert_eq!(grid.case(4), &[1.0, 0.5, 20.0]);
                assert_eq!(grid.case(23), &[2.0, 2.0, 30.0]);
            }
        }
    }

    #[test]
    fn sweeping_a_non_parameter_is_an_error() {
        let ranges = [Range::parse("q=[1]").unwrap()];
        let e = Grid::expand(&ranges, &|_| None, &NoUnits).unwrap_err();
        assert!(e.to_string().contains("not a parameter"));
    }

    #[test]
    fn shards_partition_the_cases() {
        let s = Shard::parse("2/5").unwrap();
        assert!(s.contains(7) && !s.contains(8));
        for total in 0..12 {
            let counted = (0..total).filter(|&k| s.contains(k)).count();
            assert_eq!(s.cases_of(total), counted, "{total} cases");
        }
        assert!(Shard::parse("5/5").is_err() && Shard::parse("x").is_err());
        let env = |k: &str| match k {
            "SLURM_ARRAY_TASK_ID" => Some("3".to_string()),
            "SLURM_ARRAY_TASK_COUNT" => Some("8".to_string()),
            _ => None,
        };
        assert_eq!(
            Shard::from_environment(&env, None).unwrap(),
            Shard { index: 3, count: 8 }
        );
        let k8s = |k: &str| (k == "JOB_COMPLETION_INDEX").then(|| "1".to_string());
        assert_eq!(
            Shard::from_environment(&k8s, Some(4)).unwrap(),
            Shard { index: 1, count: 4 }
        );
        let err = Shard::from_environment(&k8s, None).unwrap_err().to_string();
        assert!(
            err.contains("SLURM_ARRAY_TASK_COUNT") && !err.contains("--"),
            "{err}"
        );
        let err = Shard::parse("5/5").unwrap_err().to_string();
        assert_eq!(err, "`5/5`: write i/n with 0 <= i < n, such as 3/16");
    }

    #[test]
    fn shard_errors_say_what_is_missing() {
        let e = Shard::parse("3/x").unwrap_err();
        assert!(matches!(&e, ShardError::Malformed(text) if text == "3/x"));
        assert_eq!(
            e.to_string(),
            "`3/x`: write i/n with 0 <= i < n, such as 3/16"
        );
        let e = Shard::from_environment(&|_| None, Some(4)).unwrap_err();
        assert!(matches!(e, ShardError::NoTaskIndex));
        let slurm = |k: &str| (k == "SLURM_ARRAY_TASK_ID").then(|| "1".to_string());
        let e = Shard::from_environment(&slurm, None).unwrap_err();
        assert!(matches!(e, ShardError::NoTaskCount));
        // An index past the count given is malformed like a written one.
        let e = Shard::from_environment(&slurm, Some(1)).unwrap_err();
        assert!(
            matches!(&e, ShardError::Malformed(text) if text == "1/1"),
            "{e:?}"
        );
    }
}
