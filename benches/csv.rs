//! Writing numbers as data: `sulky::expr::write_shortest` (zmij's digits laid out as the
//! standard library lays them out) against the standard library's two formattings
//! (`{v:e}` and `{v}`, the shorter kept), and a sweep's CSV rows end to end
//! (`sulky_study::Results::csv_rows`), reported as throughput.
//!
//! `cargo bench --bench csv`; figures in docs/performance.md §12.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sulky::study::{Grid, Results, Shard};

/// Values as a sweep writes them: amplitudes, swept stiffnesses and dampings, small and large.
fn values() -> Vec<f64> {
    (0..1000)
        .map(|i| {
            let x = f64::from(i);
            match i % 4 {
                0 => 0.002_882_878_514_096_624 * (1.0 + x * 1e-3),
                1 => 10.0 + x * 4.987_468_671_679_198,
                2 => x * 0.015_280_345_765_107_835,
                _ => (x + 0.5) * 1.234_567e-7,
            }
        })
        .collect()
}

fn standard(out: &mut String, v: f64) {
    let (exp, plain) = (format!("{v:e}"), format!("{v}"));
    out.push_str(if exp.len() < plain.len() {
        &exp
    } else {
        &plain
    });
}

fn bench(c: &mut Criterion) {
    let values = values();
    let mut group = c.benchmark_group("shortest");
    group.throughput(Throughput::Elements(values.len() as u64));
    let mut out = String::with_capacity(32 * values.len());
    group.bench_function("write_shortest", |b| {
        b.iter(|| {
            out.clear();
            for &v in &values {
                let _ = sulky::expr::write_shortest(&mut out, black_box(v));
                out.push(',');
            }
            black_box(out.len())
        })
    });
    group.bench_function("std {:e} and {}", |b| {
        b.iter(|| {
            out.clear();
            for &v in &values {
                standard(&mut out, black_box(v));
                out.push(',');
            }
            black_box(out.len())
        })
    });
    group.finish();

    // 100,000 rows of two swept values and one metric, as the thesis grid's.
    let rows = 100_000;
    let grid = Grid {
        names: vec!["k".into(), "c".into()],
        values: (0..2 * rows).map(|i| values[i % values.len()]).collect(),
    };
    let results = Results {
        shard: Shard::ALL,
        width: 1,
        values: (0..rows).map(|i| values[(i * 7) % values.len()]).collect(),
        errors: Vec::new(),
    };
    let bytes = results.csv_rows(&grid, 0..rows).len();
    let mut group = c.benchmark_group("csv_rows");
    group.throughput(Throughput::Bytes(bytes as u64));
    group.bench_function("sweep rows", |b| {
        b.iter(|| black_box(results.csv_rows(&grid, 0..rows).len()))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .measurement_time(std::time::Duration::from_secs(2))
        .sample_size(30);
    targets = bench
}
criterion_main!(benches);
