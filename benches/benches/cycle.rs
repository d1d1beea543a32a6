//! Cycle search (SPEC 6; Defs 3.5, 3.6, Theorem 3.7): the step graph and the search for
//! robust cycles with its proofs, on seeded random convex polygons and on the adversarial
//! families, with the read-pass baseline in the same run; and on small parts where cycles
//! exist (the TV4 hexagon, a rotatable triangle, random octagons) to measure the search
//! itself rather than the pairing in front of it.
//!
//! - `search_cycles`: strict pairs, step graph, proofs or the bounded search (max_length 9),
//!   up to `FINGERTRACK_BENCH_MAX_N` (10^7 by hand);
//! - `step_graph`: the public step graph (nodes and arcs with their ranges), up to 10^6.
//!
//! `cargo bench -p fingertrack-benches --bench cycle` (add `-- --quick` for a fast run).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use fingertrack_benches::{random_octagons, read_pass, sampling, sizes, Family};
use fingertrack_core::cycle::{search_cycles, step_graph, SearchOptions};
use fingertrack_core::Polygon;
use std::hint::black_box;

/// Largest n of the public step graph (it keeps per-node vectors).
const STEP_GRAPH_MAX: usize = 1_000_000;

fn bench_family(c: &mut Criterion, f: Family) {
    let mut group = c.benchmark_group(format!("cycle/{}", f.name()));
    let opts = SearchOptions::default();
    for n in sizes(usize::MAX) {
        let p = f.polygon(n);
        let (samples, time) = sampling(n);
        group.throughput(Throughput::Elements(n as u64));
        group.sample_size(samples);
        group.measurement_time(time);
        group.bench_with_input(BenchmarkId::new("read_pass", n), &p, |b, p| {
            b.iter(|| black_box(read_pass(p)))
        });
        group.bench_with_input(BenchmarkId::new("search_cycles", n), &p, |b, p| {
            b.iter(|| black_box(search_cycles(p, &opts).expect("search").cycles.len()))
        });
        if n <= STEP_GRAPH_MAX {
            group.bench_with_input(BenchmarkId::new("step_graph", n), &p, |b, p| {
                b.iter(|| black_box(step_graph(p).expect("step graph").nodes.len()))
            });
        }
    }
    group.finish();
}

fn small_parts(c: &mut Criterion) {
    let mut group = c.benchmark_group("cycle/small");
    let opts = SearchOptions::default();
    let tv4 = Polygon::new(&[
        [12.0, 0.0],
        [102.0, 0.0],
        [108.0, 15.0],
        [48.0, 90.0],
        [36.0, 90.0],
        [4.0, 10.0],
    ])
    .expect("TV4");
    let triangle = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).expect("triangle");
    for (name, p) in [("tv4_hexagon", &tv4), ("acute_triangle", &triangle)] {
        group.bench_function(BenchmarkId::new("search_cycles", name), |b| {
            b.iter(|| black_box(search_cycles(p, &opts).expect("search").cycles.len()))
        });
    }
    let octagons: Vec<Polygon> = random_octagons(1000)
        .iter()
        .map(|r| Polygon::new(r).expect("octagon"))
        .collect();
    group.throughput(Throughput::Elements(octagons.len() as u64));
    group.bench_function("search_cycles/1000_random_octagons", |b| {
        b.iter(|| {
            let mut found = 0usize;
            for p in &octagons {
                found += search_cycles(p, &opts).expect("search").cycles.len();
            }
            black_box(found)
        })
    });
    group.finish();
}

fn cycle(c: &mut Criterion) {
    for f in Family::ALL {
        bench_family(c, f);
    }
    small_parts(c);
}

criterion_group!(benches, cycle);
criterion_main!(benches);
