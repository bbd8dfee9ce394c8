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
        let mut grid = Grid {
            names,
            values: Vec::new(),
        };
        let mut chosen = Vec::with_capacity(ranges.len());
        grid.fill(ranges, parameters, units, &mut chosen)?;
        Ok(grid)
    }

    fn fill(
        &mut self,
        ranges: &[Range],
        parameters: &dyn Fn(&str) -> Option<f64>,
        units: &dyn UnitResolver,
        chosen: &mut Vec<f64>,
    ) -> Result<(), RangeError> {
        let depth = chosen.len();
        if depth == ranges.len() {
            if self.len() >= MAX_CASES {
                return Err(RangeError {
                    text: ranges[0].text.clone(),
                    message: format!(
                        "the sweep has more than {MAX_CASES} cases; split it or use coarser ranges"
                    ),
                });
            }
            self.values.extend_from_slice(chosen);
            return Ok(());
        }
        let names = &self.names;
        let lookup = |n: &str| {
            names[..depth]
                .iter()
                .position(|s| s == n)
                .map(|i| chosen[i])
                .or_else(|| parameters(n))
        };
        let values = ranges[depth].values(&lookup, units)?;
        for v in values {
            chosen.push(v);
            self.fill(ranges, parameters, units, chosen)?;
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
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {text}: write i/n with 0 <= i < n, such as 3/16");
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

    /// `--shard auto`: the task index of a Slurm job array (SLURM_ARRAY_TASK_ID, with
    /// SLURM_ARRAY_TASK_COUNT) or a Kubernetes indexed Job (JOB_COMPLETION_INDEX, with the
    /// count given).
    pub fn from_environment(
        get: &dyn Fn(&str) -> Option<String>,
        count: Option<usize>,
    ) -> Result<Shard, String> {
        let index = get("SLURM_ARRAY_TASK_ID")
            .or_else(|| get("JOB_COMPLETION_INDEX"))
            .ok_or("--shard auto: neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set")?;
        let count = match count {
            Some(c) => c,
            None => get("SLURM_ARRAY_TASK_COUNT")
                .and_then(|c| c.trim().parse().ok())
                .ok_or("--shard auto: give the number of shards with --shards N (SLURM_ARRAY_TASK_COUNT is not set)")?,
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
        assert!(Shard::from_environment(&k8s, None).is_err());
    }
}
