//! The thesis grid's peak |θ| over 10 s by fixed-step RK4 at h = 1 ms, written by hand for
//! this one problem: the rotation of the disk model alone (two states),
//!
//! ```text
//! I θ'' + c R² θ' + k R² θ = c R x1' + k R x1,   x1 = −X sin(w t),   θ(0) = θ'(0) = 0,
//! ```
//!
//! eight cases side by side in arrays of fixed length (the compiler's vector lanes: AVX-512
//! with `-C target-cpu=native`), the forcing tabulated once at every half step, the cases
//! split over the threads. Prints one JSON line: the case count, the wall time of the
//! computation, and the peaks of the cases whose indices are given on standard input (one per
//! line), for the comparison against sulky and the closed form.
//!
//! Usage: rk4-kernel NK NC THREADS < indices

use std::io::Read;
use std::time::Instant;

const I: f64 = 2.966;
const M: f64 = 52.5;
const R: f64 = 14.0 / 12.0;
const X: f64 = 0.409;
const W: f64 = 23.72;
const H: f64 = 1e-3;
const STEPS: usize = 10_000;
const LANES: usize = 8;

/// The case k of the grid: k from linspace(10, 2000, nk), c from linspace(0, 2√(k m), nc).
fn case(index: usize, nk: usize, nc: usize) -> (f64, f64) {
    let (i, j) = (index / nc, index % nc);
    let k = 10.0 + (2000.0 - 10.0) * i as f64 / (nk - 1) as f64;
    let frac = j as f64 / (nc - 1) as f64;
    (k, frac * 2.0 * (k * M).sqrt())
}

/// Peak |θ| of up to LANES cases at once.
fn peaks(ks: &[f64; LANES], cs: &[f64; LANES], x1: &[f64], v1: &[f64]) -> [f64; LANES] {
    let mut a = [0.0; LANES];
    let mut b = [0.0; LANES];
    let mut fk = [0.0; LANES];
    let mut fc = [0.0; LANES];
    for l in 0..LANES {
        a[l] = ks[l] * R * R / I;
        b[l] = cs[l] * R * R / I;
        fk[l] = ks[l] * R / I;
        fc[l] = cs[l] * R / I;
    }
    let (mut q, mut v, mut peak) = ([0.0; LANES], [0.0; LANES], [0.0f64; LANES]);
    for n in 0..STEPS {
        // The forcing at the step's start, middle and end: the same for every lane.
        let (xs, vs) = (&x1[2 * n..2 * n + 3], &v1[2 * n..2 * n + 3]);
        let (xa, xb, xc, va, vb, vc) = (xs[0], xs[1], xs[2], vs[0], vs[1], vs[2]);
        for l in 0..LANES {
            let accel = |q: f64, v: f64, x: f64, xd: f64| fk[l] * x + fc[l] * xd - b[l] * v - a[l] * q;
            let (q0, v0) = (q[l], v[l]);
            let (kq1, kv1) = (v0, accel(q0, v0, xa, va));
            let (q2, v2) = (q0 + 0.5 * H * kq1, v0 + 0.5 * H * kv1);
            let (kq2, kv2) = (v2, accel(q2, v2, xb, vb));
            let (q3, v3) = (q0 + 0.5 * H * kq2, v0 + 0.5 * H * kv2);
            let (kq3, kv3) = (v3, accel(q3, v3, xb, vb));
            let (q4, v4) = (q0 + H * kq3, v0 + H * kv3);
            let (kq4, kv4) = (v4, accel(q4, v4, xc, vc));
            q[l] = q0 + H / 6.0 * (kq1 + 2.0 * kq2 + 2.0 * kq3 + kq4);
            v[l] = v0 + H / 6.0 * (kv1 + 2.0 * kv2 + 2.0 * kv3 + kv4);
            let m = q[l].abs();
            peak[l] = if m > peak[l] { m } else { peak[l] };
        }
    }
    peak
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("NK NC THREADS"))
        .collect();
    let [nk, nc, threads] = args[..] else {
        panic!("usage: rk4-kernel NK NC THREADS < indices");
    };
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).expect("indices");
    let wanted: Vec<usize> = text.split_whitespace().map(|s| s.parse().expect("an index")).collect();
    let total = nk * nc;
    let started = Instant::now();
    // x1 and x1' at every half step.
    let (x1, v1): (Vec<f64>, Vec<f64>) = (0..=2 * STEPS)
        .map(|s| {
            let t = s as f64 * H / 2.0;
            (-X * (W * t).sin(), -X * W * (W * t).cos())
        })
        .unzip();
    let groups = total.div_ceil(LANES);
    let per_thread = groups.div_ceil(threads);
    let mut out = vec![0.0; groups * LANES];
    std::thread::scope(|scope| {
        for (t, chunk) in out.chunks_mut(per_thread * LANES).enumerate() {
            let (x1, v1) = (&x1, &v1);
            scope.spawn(move || {
                for (g, lanes) in chunk.chunks_mut(LANES).enumerate() {
                    let first = (t * per_thread + g) * LANES;
                    let (mut ks, mut cs) = ([0.0; LANES], [0.0; LANES]);
                    for l in 0..LANES {
                        (ks[l], cs[l]) = case((first + l).min(total - 1), nk, nc);
                    }
                    lanes.copy_from_slice(&peaks(&ks, &cs, x1, v1));
                }
            });
        }
    });
    let seconds = started.elapsed().as_secs_f64();
    let picked: Vec<String> = wanted.iter().map(|&i| format!("{:e}", out[i])).collect();
    println!(
        "{{\"cases\": {total}, \"time_s\": {seconds}, \"threads\": {threads}, \"peaks\": [{}]}}",
        picked.join(", ")
    );
}
