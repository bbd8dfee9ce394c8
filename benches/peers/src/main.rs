//! sulky's integrators against two Rust ODE libraries, `ode_solvers` (Dopri5) and `diffsol`
//! (Tsit45 and BDF), on the problems of `crates/ode/benches/solve.rs`, at rtol 1e-6 and
//! atol 1e-9.
//!
//! The peers integrate hand-written right-hand sides (`problems.rs`, checked against sulky's
//! compiled one at random states before anything is timed); sulky integrates its own, the tape
//! compiled from the model (`Mechanical`). Every tool stores its output at every accepted step
//! (its default, or as close to it as its API allows). Each solve is repeated in batches of at
//! least `--min-batch` seconds; the time per solve is the best batch's mean over `--batches`
//! batches (the median is printed too). Every final state is compared with a reference: the
//! closed form where there is one (disk, chain), sulky's exact solution otherwise (eight-dof).
//!
//! Output: one JSON line per (tool, method, problem), and one per reference and per RHS check.
//!
//! ```sh
//! cargo run --release --manifest-path benches/peers/Cargo.toml
//! cargo run --release --manifest-path benches/peers/Cargo.toml -- --only disk-newton --tool sulky --method dopri5 --batches 5 --min-batch 0.3
//! ```

mod peers;
mod problems;

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use sulky_ode::{Options, Output, Stepper, solve};
use sulky_system::{Mechanical, System};

use problems::{Chain, Disk, EightDof, Problem};

/// The tolerances of every adaptive solve.
pub const RTOL: f64 = 1e-6;
pub const ATOL: f64 = 1e-9;

/// What one solve did.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    pub steps: u64,
    pub rejected: u64,
    pub rhs: u64,
    /// Jacobian-vector products (diffsol's BDF), or Jacobian evaluations (sulky).
    pub jac: u64,
    /// LU factorisations.
    pub lu: u64,
    pub last: Vec<f64>,
}

pub struct Config {
    batches: usize,
    min_batch: f64,
    only: Option<String>,
    tool: Option<String>,
    method: Option<String>,
    /// Skip the tight-tolerance cross-checks of the references (for profiling runs).
    no_cross_check: bool,
}

struct Timing {
    best: f64,
    median: f64,
    reps: usize,
}

/// Times `f` (one whole solve): one untimed call, then `batches` batches of `reps` calls, reps
/// chosen so that a batch lasts at least `min_batch` seconds.
fn time(cfg: &Config, mut f: impl FnMut() -> Outcome) -> (Timing, Outcome) {
    let start = Instant::now();
    let out = f();
    let single = start.elapsed().as_secs_f64();
    let reps = ((cfg.min_batch / single.max(1e-9)).ceil() as usize).max(1);
    let mut per: Vec<f64> = (0..cfg.batches)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..reps {
                black_box(f());
            }
            start.elapsed().as_secs_f64() / reps as f64
        })
        .collect();
    per.sort_by(f64::total_cmp);
    let timing = Timing {
        best: per[0],
        median: per[per.len() / 2],
        reps,
    };
    (timing, out)
}

/// max_i |y_i − ref_i| / (atol + rtol·|ref_i|): the error in units of the tolerance asked, and
/// the component where it is largest.
fn tolerance_error(y: &[f64], reference: &[f64]) -> (f64, usize) {
    let mut worst = (0.0, 0);
    for (i, (a, r)) in y.iter().zip(reference).enumerate() {
        let e = (a - r).abs() / (ATOL + RTOL * r.abs());
        if e > worst.0 || e.is_nan() {
            worst = (e, i);
        }
    }
    worst
}

/// A number, or null when it was not computed (NaN).
fn json_number(x: f64) -> String {
    if x.is_nan() {
        "null".into()
    } else {
        format!("{x:e}")
    }
}

fn json_list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:e}")).collect();
    format!("[{}]", items.join(","))
}

/// The state written in the JSON line: all of it for small systems, a sample for the chain.
fn state_field(v: &[f64]) -> String {
    if v.len() <= 16 {
        format!("\"final\":{}", json_list(v))
    } else {
        let n = v.len() / 2;
        let idx = [0, n / 2, n - 1, n, n + n / 2, 2 * n - 1];
        let sample: Vec<f64> = idx.iter().map(|&i| v[i]).collect();
        format!(
            "\"final_indices\":{:?},\"final\":{}",
            idx,
            json_list(&sample)
        )
    }
}

#[allow(clippy::too_many_arguments)]
fn emit(
    cfg: &Config,
    problem: &str,
    tool: &str,
    method: &str,
    reference: &[f64],
    f: impl FnMut() -> Outcome,
) {
    let skip = |filter: &Option<String>, name: &str| filter.as_deref().is_some_and(|f| f != name);
    if skip(&cfg.tool, tool) || skip(&cfg.method, method) {
        return;
    }
    let (t, out) = time(cfg, f);
    let (err, worst) = tolerance_error(&out.last, reference);
    println!(
        "{{\"tool\":\"{tool}\",\"method\":\"{method}\",\"problem\":\"{problem}\",\"time_s\":{:e},\"time_median_s\":{:e},\"reps\":{},\"batches\":{},\"steps\":{},\"rejected\":{},\"rhs\":{},\"jac\":{},\"lu\":{},\"err_tol\":{:e},\"worst_component\":{worst},{}}}",
        t.best,
        t.median,
        t.reps,
        cfg.batches,
        out.steps,
        out.rejected,
        out.rhs,
        out.jac,
        out.lu,
        err,
        state_field(&out.last),
    );
}

fn load(path: &str, overrides: &[(&str, &str)]) -> (Mechanical, sulky_mech::Equations) {
    let file = format!("{}/../../models/{path}", env!("CARGO_MANIFEST_DIR"));
    let overrides: Vec<(String, String)> = overrides
        .iter()
        .map(|&(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let model = sulky_model::load_file(Path::new(&file), &overrides)
        .unwrap_or_else(|e| panic!("{file}: {e:?}"));
    let mut eqs = sulky_mech::derive(&model).unwrap_or_else(|e| panic!("{file}: {e:?}"));
    let mech = Mechanical::new(&mut eqs).unwrap_or_else(|e| panic!("{file}: {e}"));
    (mech, eqs)
}

/// The hand-written right-hand side against sulky's compiled one at random states and times.
fn check_rhs(p: &impl Problem, mech: &mut Mechanical) {
    let n = p.dim();
    assert_eq!(mech.dim(), n, "{}: state dimensions", p.name());
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rand = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    let mut worst: f64 = 0.0;
    for _ in 0..20 {
        let t = 10.0 * (rand() + 1.0);
        let y: Vec<f64> = (0..n).map(|_| 3.0 * rand()).collect();
        p.rhs(t, &y, &mut a);
        mech.rhs(t, &y, &mut b).expect("sulky's right-hand side");
        let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (x, y) in a.iter().zip(&b) {
            worst = worst.max((x - y).abs() / scale);
        }
    }
    println!(
        "{{\"kind\":\"rhs_check\",\"problem\":\"{}\",\"points\":20,\"max_diff_relative_to_max\":{worst:e}}}",
        p.name()
    );
    assert!(
        worst < 1e-12,
        "{}: hand-written and compiled right-hand sides differ by {worst:e}",
        p.name()
    );
}

/// The problem as the Python comparison needs it: parameter values, initial state, end time.
fn problem_line(p: &impl Problem, parameters: &[(&str, f64)]) {
    let params: Vec<String> = parameters
        .iter()
        .map(|(k, v)| format!("\"{k}\":{v:e}"))
        .collect();
    println!(
        "{{\"kind\":\"problem\",\"problem\":\"{}\",\"t_end\":{:e},\"parameters\":{{{}}},\"y0\":{}}}",
        p.name(),
        p.t_end(),
        params.join(","),
        json_list(&p.y0())
    );
}

fn reference_line(problem: &str, source: &str, extra: &str) {
    println!("{{\"kind\":\"reference\",\"problem\":\"{problem}\",\"source\":\"{source}\"{extra}}}");
}

type Make = fn() -> Box<dyn Stepper>;

fn dopri5() -> Box<dyn Stepper> {
    Box::new(sulky_ode::dopri5::Dopri5::new())
}
fn exact() -> Box<dyn Stepper> {
    Box::new(sulky_ode::exact::Exact::new())
}
fn newmark() -> Box<dyn Stepper> {
    Box::new(sulky_ode::newmark::average_acceleration())
}

/// One sulky solve through the lower-level driver, output at every step.
fn sulky(
    mech: &mut Mechanical,
    make: Make,
    y0: &[f64],
    t_end: f64,
    dt: Option<f64>,
    tol: (f64, f64),
) -> Outcome {
    let options = Options {
        t0: 0.0,
        t_end,
        rtol: tol.0,
        atol: tol.1,
        dt,
        output: Output::Steps,
        ..Options::default()
    };
    let sol = solve(make().as_mut(), mech, y0, &options, &mut |_| {}).expect("sulky solves");
    Outcome {
        steps: sol.stats.steps,
        rejected: sol.stats.rejected,
        rhs: sol.stats.rhs_evaluations,
        jac: sol.stats.jacobian_evaluations,
        lu: sol.stats.factorisations,
        last: sol.last().to_vec(),
    }
}

fn main() {
    let mut cfg = Config {
        batches: 5,
        min_batch: 0.3,
        only: None,
        tool: None,
        method: None,
        no_cross_check: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| panic!("{a} needs a value"));
        match a.as_str() {
            "--batches" => cfg.batches = value().parse().expect("--batches N"),
            "--min-batch" => cfg.min_batch = value().parse().expect("--min-batch SECONDS"),
            "--only" => cfg.only = Some(value()),
            "--tool" => cfg.tool = Some(value()),
            "--method" => cfg.method = Some(value()),
            "--no-cross-check" => cfg.no_cross_check = true,
            other => panic!(
                "unknown argument {other}; use --batches N, --min-batch S, --only PROBLEM, --tool TOOL, --method METHOD, --no-cross-check"
            ),
        }
    }
    let wanted = |name: &str| cfg.only.as_deref().is_none_or(|o| o == name);
    let tol = (RTOL, ATOL);

    if wanted("disk-newton") {
        let (mut mech, eqs) = load("thesis/disk-newton.yaml", &[]);
        let v = |n: &str| eqs.parameter(n).unwrap_or_else(|| panic!("parameter {n}"));
        let p = Disk {
            i: v("I"),
            m: v("m"),
            r: v("R"),
            k: v("k"),
            c: v("c"),
            x: v("X"),
            w: v("w"),
        };
        problem_line(&p, &["I", "m", "R", "k", "c", "X", "w"].map(|n| (n, v(n))));
        check_rhs(&p, &mut mech);
        let reference = p.closed_form().expect("undamped disk");
        reference_line(
            p.name(),
            "closed form (c = 0)",
            &format!(",\"final\":{}", json_list(&reference)),
        );
        let y0 = p.y0();
        let name = p.name();
        emit(&cfg, name, "sulky", "dopri5", &reference, || {
            sulky(&mut mech, dopri5, &y0, p.t_end(), None, tol)
        });
        emit(&cfg, name, "sulky", "exact", &reference, || {
            sulky(&mut mech, exact, &y0, p.t_end(), Some(1e-3), tol)
        });
        emit(&cfg, name, "sulky", "newmark", &reference, || {
            sulky(&mut mech, newmark, &y0, p.t_end(), Some(1e-3), tol)
        });
        emit(&cfg, name, "ode_solvers", "dopri5", &reference, || {
            peers::ode_solvers_static::<4, _>(&p)
        });
        peers::diffsol_small(&cfg, &p, &reference);
    }

    if wanted("eight-dof") {
        let (mut mech, eqs) = load("thesis/eight-dof.yaml", &[]);
        let v = |n: &str| eqs.parameter(n).unwrap_or_else(|| panic!("parameter {n}"));
        let p = EightDof {
            aleft: v("Aleft"),
            fleft: v("Fleft"),
            aright: v("Aright"),
            fright: v("Fright"),
            aforce3: v("AForce3"),
            k1: v("k1"),
            c1: v("c1"),
            k2: v("k2"),
            k3: v("k3"),
            c2: v("c2"),
            c3: v("c3"),
            m1: v("m1"),
            m2: v("m2"),
            m3: v("m3"),
            m4: v("m4"),
            g: v("g"),
            alpha: v("alpha"),
        };
        let names = [
            "Aleft", "Fleft", "Aright", "Fright", "AForce3", "k1", "c1", "k2", "k3", "c2", "c3",
            "m1", "m2", "m3", "m4", "g", "alpha",
        ];
        problem_line(&p, &names.map(|n| (n, v(n))));
        check_rhs(&p, &mut mech);
        let y0 = mech.initial_state();
        assert_eq!(y0, p.y0(), "eight-dof: initial states");
        // Reference: sulky's exact solution, checked against the components with a closed form
        // and against dopri5 at a tight tolerance.
        let reference = sulky(&mut mech, exact, &y0, p.t_end(), Some(1e-2), tol).last;
        let closed = p
            .partial_closed_form()
            .iter()
            .map(|&(i, x)| (reference[i] - x).abs() / (ATOL + RTOL * x.abs()))
            .fold(0.0, f64::max);
        let vs_tight = if cfg.no_cross_check {
            f64::NAN
        } else {
            let tight = sulky(&mut mech, dopri5, &y0, p.t_end(), None, (1e-12, 1e-12)).last;
            tolerance_error(&tight, &reference).0
        };
        reference_line(
            p.name(),
            "sulky exact (step 1e-2)",
            &format!(
                ",\"closed_form_components_err_tol\":{closed:e},\"dopri5_rtol_1e-12_err_tol\":{},\"final\":{}",
                json_number(vs_tight),
                json_list(&reference)
            ),
        );
        let name = p.name();
        emit(&cfg, name, "sulky", "dopri5", &reference, || {
            sulky(&mut mech, dopri5, &y0, p.t_end(), None, tol)
        });
        emit(&cfg, name, "sulky", "exact", &reference, || {
            sulky(&mut mech, exact, &y0, p.t_end(), Some(1e-2), tol)
        });
        emit(&cfg, name, "ode_solvers", "dopri5", &reference, || {
            peers::ode_solvers_static::<14, _>(&p)
        });
        peers::diffsol_small(&cfg, &p, &reference);
    }

    if wanted("chain-1000") {
        let (mut mech, eqs) = load("examples/chain-10000.yaml", &[("N", "1000")]);
        let p = Chain {
            n: mech.coordinates().len(),
            m: eqs.parameter("m").expect("m"),
            k: eqs.parameter("k").expect("k"),
        };
        assert_eq!(p.n, 1000);
        problem_line(&p, &[("N", p.n as f64), ("m", p.m), ("k", p.k)]);
        check_rhs(&p, &mut mech);
        let reference = p.closed_form().expect("modal solution");
        let y0 = p.y0();
        let vs_tight = if cfg.no_cross_check {
            f64::NAN
        } else {
            let tight = sulky(&mut mech, dopri5, &y0, p.t_end(), None, (1e-12, 1e-12)).last;
            tolerance_error(&tight, &reference).0
        };
        reference_line(
            p.name(),
            "modal closed form",
            &format!(
                ",\"dopri5_rtol_1e-12_err_tol\":{},\"final\":{}",
                json_number(vs_tight),
                json_list(&reference)
            ),
        );
        let y0 = p.y0();
        let name = p.name();
        emit(&cfg, name, "sulky", "dopri5", &reference, || {
            sulky(&mut mech, dopri5, &y0, p.t_end(), None, tol)
        });
        emit(&cfg, name, "sulky", "newmark", &reference, || {
            sulky(&mut mech, newmark, &y0, p.t_end(), Some(1e-3), tol)
        });
        emit(&cfg, name, "ode_solvers", "dopri5", &reference, || {
            peers::ode_solvers_dynamic(&p)
        });
        peers::diffsol_chain(&cfg, &p, &reference);
    }
}
