//! SymPy's mechanics as an outside reference for the derived equations of motion.
//!
//! `tests/data/sympy_lagrange.json` is written by `scripts/oracle/sympy_lagrange.py`: for the
//! cart-pendulum, the double pendulum and the quarter-car, built independently with
//! `sympy.physics.mechanics.LagrangesMethod`, it holds 100 random states each with SymPy's mass
//! matrix M(q) and forcing f(q, q', t) (convention M q'' = f), evaluated with 30 digits.
//!
//! sulky's residual is r = M q'' − f, so at every state M must equal sulky's `∂r/∂q''` (from
//! [`Assembled::m`](sulky_mech::Assembled)) and f must equal −r at q'' = 0. Inputs stay symbolic
//! leaves `u`, `u'`, `u''` in sulky's residuals; their values come from the model's own input
//! expression: `Ast::eval` for u, and `Pool::dt` of the lowered expression for u' and u''.
//!
//! Both comparisons are to 1e-12 relative, with an absolute floor of 1e-12 times the largest
//! magnitude in the same matrix or vector (entries that cross zero, like m·l·cos θ near θ = π/2).

use std::collections::HashMap;
use std::path::Path;

use sulky_expr::{Leaf, Pool, Scope};
use sulky_mech::{Equations, derive};
use sulky_model::Model;
use sulky_units::SiUnits;

const DATA: &str = include_str!("../data/sympy_lagrange.json");
/// The planar trees (bodies, joints, springs and dampers between points in the plane), from
/// `scripts/oracle/sympy_planar.py` with `RigidBody` and turned reference frames.
const PLANAR: &str = include_str!("../data/sympy_planar.json");
const TOLERANCE: f64 = 1e-12;

// A minimal JSON reader: the golden file is plain JSON (objects, arrays, strings without
// escapes, numbers), and this test needs no serde.

#[derive(Debug)]
enum Json {
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(Vec<(String, Json)>),
}

impl Json {
    fn get(&self, key: &str) -> &Json {
        match self {
            Json::Obj(fields) => fields
                .iter()
                .find(|(k, _)| k == key)
                .map(|(_, v)| v)
                .unwrap_or_else(|| panic!("no key `{key}`")),
            other => panic!("`{key}` looked up in {other:?}"),
        }
    }

    fn arr(&self) -> &[Json] {
        match self {
            Json::Arr(items) => items,
            other => panic!("expected an array, found {other:?}"),
        }
    }

    fn num(&self) -> f64 {
        match self {
            Json::Num(v) => *v,
            other => panic!("expected a number, found {other:?}"),
        }
    }

    fn str(&self) -> &str {
        match self {
            Json::Str(s) => s,
            other => panic!("expected a string, found {other:?}"),
        }
    }

    fn nums(&self) -> Vec<f64> {
        self.arr().iter().map(Json::num).collect()
    }

    fn strs(&self) -> Vec<String> {
        self.arr().iter().map(|s| s.str().to_string()).collect()
    }
}

struct Reader<'a> {
    text: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn skip(&mut self) {
        while self.at < self.text.len() && self.text[self.at].is_ascii_whitespace() {
            self.at += 1;
        }
    }

    fn expect(&mut self, c: u8) {
        self.skip();
        assert_eq!(
            self.text.get(self.at),
            Some(&c),
            "expected `{}` at byte {}",
            c as char,
            self.at
        );
        self.at += 1;
    }

    /// Reads a list of items up to `close`; `item` reads one.
    fn list(&mut self, close: u8, mut item: impl FnMut(&mut Self)) {
        self.skip();
        if self.text.get(self.at) == Some(&close) {
            self.at += 1;
            return;
        }
        loop {
            item(self);
            self.skip();
            match self.text.get(self.at) {
                Some(b',') => self.at += 1,
                Some(&c) if c == close => {
                    self.at += 1;
                    return;
                }
                other => panic!("unexpected {other:?} at byte {}", self.at),
            }
        }
    }

    fn string(&mut self) -> String {
        self.expect(b'"');
        let start = self.at;
        while self.text[self.at] != b'"' {
            assert_ne!(
                self.text[self.at], b'\\',
                "escapes are not used in the file"
            );
            self.at += 1;
        }
        self.at += 1;
        String::from_utf8(self.text[start..self.at - 1].to_vec()).expect("UTF-8")
    }

    fn value(&mut self) -> Json {
        self.skip();
        match self.text[self.at] {
            b'{' => {
                self.at += 1;
                let mut fields = Vec::new();
                self.list(b'}', |r| {
                    let key = r.string();
                    r.expect(b':');
                    let v = r.value();
                    fields.push((key, v));
                });
                Json::Obj(fields)
            }
            b'[' => {
                self.at += 1;
                let mut items = Vec::new();
                self.list(b']', |r| items.push(r.value()));
                Json::Arr(items)
            }
            b'"' => Json::Str(self.string()),
            _ => {
                let start = self.at;
                while self.at < self.text.len()
                    && matches!(
                        self.text[self.at],
                        b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E'
                    )
                {
                    self.at += 1;
                }
                let s = std::str::from_utf8(&self.text[start..self.at]).expect("ASCII");
                Json::Num(
                    s.parse()
                        .unwrap_or_else(|_| panic!("bad number `{s}` at byte {start}")),
                )
            }
        }
    }
}

fn parse_json(text: &str) -> Json {
    let mut r = Reader {
        text: text.as_bytes(),
        at: 0,
    };
    let v = r.value();
    r.skip();
    assert_eq!(r.at, text.len(), "trailing text after the JSON document");
    v
}

fn load(name: &str) -> (Model, Equations) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(name);
    let model = sulky_model::load_file(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    let eq = derive(&model).unwrap_or_else(|d| panic!("{}", model.source.render(&d)));
    (model, eq)
}

/// An input's expression with its first and second time derivatives, lowered into a pool of
/// its own (parameters are constants there, coordinates and inputs vary).
struct InputRates {
    name: String,
    ast: sulky_expr::Ast,
    pool: Pool,
    rates: [sulky_expr::Expr; 2],
}

impl InputRates {
    fn new(model: &Model, index: usize) -> Self {
        let input = &model.inputs[index];
        let varies = |name: &str| {
            model.coordinates.iter().any(|c| c.name == name)
                || model.inputs.iter().any(|i| i.name == name)
        };
        let no_index = |_: &str| None;
        let scope = Scope {
            units: &SiUnits,
            index: &no_index,
            time_varying: &varies,
        };
        let mut pool = Pool::new();
        let expr = input
            .expression()
            .expect("the golden models' inputs are formulas");
        let u = pool
            .lower(&expr.ast, &scope)
            .unwrap_or_else(|d| panic!("input `{}`: {d:?}", input.name));
        let u1 = pool.dt(u, &varies);
        let u2 = pool.dt(u1, &varies);
        InputRates {
            name: input.name.clone(),
            ast: expr.ast.clone(),
            pool,
            rates: [u1, u2],
        }
    }

    /// u, u', u'' at time t.
    fn at(&self, model: &Model, t: f64) -> [f64; 3] {
        let by_name = |n: &str| {
            if n == "t" {
                Some(t)
            } else {
                model.parameter(n).map(|p| p.value)
            }
        };
        let u = self
            .ast
            .eval(&by_name, &SiUnits)
            .unwrap_or_else(|d| panic!("input `{}` at t = {t}: {d:?}", self.name));
        let by_leaf = |leaf: Leaf| match leaf {
            Leaf::Time => Some(t),
            Leaf::Sym(n, 0) => model.parameter(self.pool.name_str(n)).map(|p| p.value),
            Leaf::Sym(..) => None,
        };
        let [u1, u2] = self.rates.map(|e| {
            self.pool
                .eval(e, &by_leaf)
                .unwrap_or_else(|err| panic!("rate of input `{}`: {err}", self.name))
        });
        [u, u1, u2]
    }

    /// The symbolic rates against central differences of the value (no SymPy model here
    /// has u' or u'' in its equations, so this checks that part of the plumbing).
    fn check_rates(&self, model: &Model, t: f64) {
        let h = 1e-4;
        let [_, u1, u2] = self.at(model, t);
        let [up, up1, _] = self.at(model, t + h);
        let [um, um1, _] = self.at(model, t - h);
        let scale = 1.0 + u1.abs().max(u2.abs());
        assert!(
            ((up - um) / (2.0 * h) - u1).abs() < 1e-6 * scale,
            "{}' at t = {t}: symbolic {u1}, difference {}",
            self.name,
            (up - um) / (2.0 * h)
        );
        assert!(
            ((up1 - um1) / (2.0 * h) - u2).abs() < 1e-6 * scale,
            "{}'' at t = {t}: symbolic {u2}, difference {}",
            self.name,
            (up1 - um1) / (2.0 * h)
        );
    }
}

/// `|got − want| ≤ tol · max(|want|, scale)`.
fn close(got: f64, want: f64, scale: f64) -> bool {
    (got - want).abs() <= TOLERANCE * want.abs().max(scale)
}

/// Largest relative error seen (against the same floor), for the report.
fn relative(got: f64, want: f64, scale: f64) -> f64 {
    let floor = want.abs().max(scale);
    if floor == 0.0 {
        (got - want).abs()
    } else {
        (got - want).abs() / floor
    }
}

#[test]
fn equations_agree_with_sympy_mechanics() {
    agree_with(DATA, 3);
}

#[test]
fn planar_trees_agree_with_sympy_mechanics() {
    agree_with(PLANAR, 4);
}

/// Every state of each of the `count` systems of a golden file: sulky's M and f against
/// SymPy's.
fn agree_with(data: &str, count: usize) {
    let doc = parse_json(data);
    let systems = doc.get("systems").arr();
    assert_eq!(systems.len(), count);
    let mut failures = Vec::new();
    let mut report = Vec::new();
    let mut checked = 0;
    for system in systems {
        let name = system.get("name").str();
        let (model, mut eq) = load(system.get("model").str());
        let coordinates = system.get("coordinates").strs();
        assert_eq!(eq.coordinates, coordinates, "{name}: coordinate order");
        let inputs = system.get("inputs").strs();
        assert_eq!(eq.inputs, inputs, "{name}: inputs");
        let n = coordinates.len();
        let a = eq.assemble();
        let q_leaves: [Vec<Leaf>; 3] = [0, 1, 2].map(|o| eq.coordinate_leaves(o));
        let u_leaves: [Vec<Leaf>; 3] = [0, 1, 2].map(|o| eq.input_leaves(o));
        let rates: Vec<InputRates> = (0..model.inputs.len())
            .map(|i| InputRates::new(&model, i))
            .collect();
        let (mut worst_m, mut worst_f) = (0.0f64, 0.0f64);
        for state in system.get("states").arr() {
            let t = state.get("t").num();
            let (q, qd) = (state.get("q").nums(), state.get("qd").nums());
            let want_m: Vec<Vec<f64>> = state.get("M").arr().iter().map(Json::nums).collect();
            let want_f = state.get("f").nums();
            let mut known: HashMap<Leaf, f64> = HashMap::new();
            known.insert(Leaf::Time, t);
            for j in 0..n {
                known.insert(q_leaves[0][j], q[j]);
                known.insert(q_leaves[1][j], qd[j]);
                known.insert(q_leaves[2][j], 0.0);
            }
            for (j, r) in rates.iter().enumerate() {
                r.check_rates(&model, t);
                for (order, v) in r.at(&model, t).into_iter().enumerate() {
                    known.insert(u_leaves[order][j], v);
                }
            }
            let lookup = |leaf: Leaf| {
                known.get(&leaf).copied().or(match leaf {
                    Leaf::Sym(s, 0) => eq.parameter(eq.pool.name_str(s)),
                    _ => None,
                })
            };
            let eval = |e| {
                eq.pool
                    .eval(e, &lookup)
                    .unwrap_or_else(|err| panic!("{name} at t = {t}: {err}"))
            };
            let mut got_m = vec![vec![0.0; n]; n];
            for (i, row) in a.m.rows.iter().enumerate() {
                for &(j, e) in row {
                    got_m[i][j] = eval(e);
                }
            }
            let got_f: Vec<f64> = eq.residuals.iter().map(|&r| -eval(r)).collect();
            let scale_m = want_m.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
            let scale_f = want_f.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for i in 0..n {
                for j in 0..n {
                    let (g, w) = (got_m[i][j], want_m[i][j]);
                    worst_m = worst_m.max(relative(g, w, scale_m));
                    if !close(g, w, scale_m) {
                        failures.push(format!(
                            "{name} q = {q:?}: M[{i}][{j}] sulky {g:e}, SymPy {w:e} ({})",
                            eq.dense_text(&a.m)[i][j]
                        ));
                    }
                }
                let (g, w) = (got_f[i], want_f[i]);
                worst_f = worst_f.max(relative(g, w, scale_f));
                if !close(g, w, scale_f) {
                    failures.push(format!(
                        "{name} t = {t}, q = {q:?}, q' = {qd:?}: f[{i}] sulky {g:e}, SymPy {w:e}, \
                         from {}",
                        eq.residual_text(i)
                    ));
                }
            }
            // A linear model also has its forcing split off: F − C q' − K q must be f too.
            if a.linear {
                for (i, &want) in want_f.iter().enumerate() {
                    let mut f = eval(a.forcing[i]);
                    for &(j, c) in &a.c.rows[i] {
                        f -= eval(c) * qd[j];
                    }
                    for &(j, k) in &a.k.rows[i] {
                        f -= eval(k) * q[j];
                    }
                    if !close(f, want, scale_f) {
                        failures.push(format!(
                            "{name} t = {t}: F − C q' − K q row {i} = {f:e}, SymPy f = {want:e}"
                        ));
                    }
                }
            }
            checked += 1;
        }
        report.push(format!(
            "{name}: largest relative error M {worst_m:.1e}, f {worst_f:.1e}"
        ));
    }
    println!("{}", report.join("\n"));
    assert_eq!(checked, 100 * count, "states checked");
    assert!(
        failures.is_empty(),
        "{} disagreements with SymPy (first 20):\n{}",
        failures.len(),
        failures[..failures.len().min(20)].join("\n")
    );
}
