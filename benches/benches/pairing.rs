//! Pairing graphs and the verdict (SPEC 5, SPEC 12): validation (`Polygon::new`), strict pairs,
//! the strict pairing graph by the convex binary-search method and by all pairs, and the whole
//! `analyze`, on seeded random convex polygons and on the two adversarial families (arc over a
//! long edge, pizza slice), with a baseline in the same run: one pass reading every coordinate
//! (the sum of all x and y), so that figures can be read as ratios to it.
//!
//! `cargo bench -p fingertrack-benches --bench pairing` (add `-- --quick` for a fast run).
//! Sizes go from 10^3 to 10^6 (`FINGERTRACK_BENCH_MAX_N` raises or lowers the top); all pairs
//! only up to 10^4.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use fingertrack_core::analysis::{analyze, AnalysisOptions};
use fingertrack_core::pairing::{
    literal_pairs_convex, pairing_graph, strict_pairs, Method, PairingOptions,
};
use fingertrack_core::random::{arc_over_long_edge, pizza_slice, random_convex_polygon};
use fingertrack_core::Polygon;
use std::hint::black_box;
use std::time::Duration;

const ALL_PAIRS_MAX: usize = 10_000;

fn max_n() -> usize {
    std::env::var("FINGERTRACK_BENCH_MAX_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000)
}

fn sizes() -> Vec<usize> {
    let top = max_n();
    let mut out = vec![];
    let mut n = 1_000;
    while n <= top {
        out.push(n);
        n *= 10;
    }
    out
}

fn family(name: &str, n: usize) -> Vec<[f64; 2]> {
    match name {
        "random" => random_convex_polygon(n, 12),
        "arc" => arc_over_long_edge(n),
        _ => pizza_slice(n),
    }
    .expect("benchmark polygon")
}

fn bench_family(c: &mut Criterion, name: &str) {
    let mut group = c.benchmark_group(format!("pairing/{name}"));
    for n in sizes() {
        let v = family(name, n);
        let p = Polygon::new(&v).expect("valid polygon");
        group.throughput(Throughput::Elements(n as u64));
        if n >= 100_000 {
            group.sample_size(10);
            group.measurement_time(Duration::from_secs(3));
        } else {
            group.sample_size(30);
            group.measurement_time(Duration::from_secs(2));
        }
        group.bench_with_input(BenchmarkId::new("read_pass", n), &p, |b, p| {
            b.iter(|| {
                let s: f64 = p.vertices().iter().map(|q| q.x + q.y).sum();
                black_box(s)
            })
        });
        group.bench_with_input(BenchmarkId::new("polygon_new", n), &v, |b, v| {
            b.iter(|| black_box(Polygon::new(black_box(v)).expect("valid").n()))
        });
        let opts = AnalysisOptions::default();
        group.bench_with_input(BenchmarkId::new("analyze", n), &p, |b, p| {
            b.iter(|| black_box(analyze(p, &opts).expect("analysis").n_pairs))
        });
        group.bench_with_input(BenchmarkId::new("strict_pairs", n), &p, |b, p| {
            b.iter(|| black_box(strict_pairs(p).expect("convex").len()))
        });
        group.bench_with_input(BenchmarkId::new("literal_pairs_convex", n), &p, |b, p| {
            b.iter(|| black_box(literal_pairs_convex(p).expect("convex").len()))
        });
        let bs = PairingOptions {
            method: Method::BinarySearch,
            ..Default::default()
        };
        group.bench_with_input(
            BenchmarkId::new("graph_strict_binary_search", n),
            &p,
            |b, p| b.iter(|| black_box(pairing_graph(p, &bs).expect("convex").len())),
        );
        if n <= ALL_PAIRS_MAX {
            let ap = PairingOptions {
                method: Method::AllPairs,
                ..Default::default()
            };
            group.bench_with_input(BenchmarkId::new("graph_strict_all_pairs", n), &p, |b, p| {
                b.iter(|| black_box(pairing_graph(p, &ap).expect("simple").len()))
            });
        }
    }
    group.finish();
}

fn pairing(c: &mut Criterion) {
    for name in ["random", "arc", "pizza"] {
        bench_family(c, name);
    }
}

criterion_group!(benches, pairing);
criterion_main!(benches);
