//! The full verdict (SPEC 6 "Verdict", SPEC 12): `analyze`, that is shadows, strict pairing
//! graph, step graph and proof or search, on seeded random convex polygons and on the
//! adversarial families, with the read-pass baseline (`fingertrack_benches::read_pass`) in
//! the same run, so that SPEC 12's "at most 20x one read pass at 10^6" and the growth exponent
//! from 10^3 to 10^7 can be read off one report.
//!
//! - `read_pass`: the baseline over the validated polygon's vertices;
//! - `polygon_new`: validation (`Polygon::new`: exact convexity and simplicity) of the raw
//!   coordinates;
//! - `analyze`: the verdict of a validated polygon;
//! - `polygon_new_and_analyze`: both, as a caller with raw coordinates pays;
//! - `small/analyze/1000_random_octagons`: the batch workload (random convex octagons), one
//!   thread, validation included: SPEC 12 asks for 10^6 polygons/s on one core.
//!
//! Sizes 10^3 .. `FINGERTRACK_BENCH_MAX_N` (default 10^6; 10^7 by hand):
//! `FINGERTRACK_BENCH_MAX_N=10000000 cargo bench -p fingertrack-benches --bench analyze`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use fingertrack_benches::{random_octagons, read_pass, read_pass_coords, sampling, sizes, Family};
use fingertrack_core::analysis::{analyze, AnalysisOptions};
use fingertrack_core::Polygon;
use std::hint::black_box;

fn bench_family(c: &mut Criterion, f: Family) {
    let mut group = c.benchmark_group(format!("analyze/{}", f.name()));
    let opts = AnalysisOptions::default();
    for n in sizes(usize::MAX) {
        let coords = f.coords(n);
        let p = Polygon::new(&coords).expect("valid polygon");
        let (samples, time) = sampling(n);
        group.throughput(Throughput::Elements(n as u64));
        group.sample_size(samples);
        group.measurement_time(time);
        group.bench_with_input(BenchmarkId::new("read_pass", n), &p, |b, p| {
            b.iter(|| black_box(read_pass(p)))
        });
        group.bench_with_input(BenchmarkId::new("read_pass_coords", n), &coords, |b, c| {
            b.iter(|| black_box(read_pass_coords(c)))
        });
        group.bench_with_input(BenchmarkId::new("polygon_new", n), &coords, |b, c| {
            b.iter(|| black_box(Polygon::new(c).expect("valid").n()))
        });
        group.bench_with_input(BenchmarkId::new("analyze", n), &p, |b, p| {
            b.iter(|| black_box(analyze(p, &opts).expect("analysis").verdict))
        });
        group.bench_with_input(
            BenchmarkId::new("polygon_new_and_analyze", n),
            &coords,
            |b, c| {
                b.iter(|| {
                    let p = Polygon::new(c).expect("valid");
                    black_box(analyze(&p, &opts).expect("analysis").verdict)
                })
            },
        );
    }
    group.finish();
}

fn small(c: &mut Criterion) {
    let mut group = c.benchmark_group("analyze/small");
    let opts = AnalysisOptions::default();
    let rings = random_octagons(1000);
    group.throughput(Throughput::Elements(rings.len() as u64));
    group.bench_function("read_pass_coords/1000_random_octagons", |b| {
        b.iter(|| black_box(rings.iter().map(|r| read_pass_coords(r)).sum::<f64>()))
    });
    group.bench_function("analyze/1000_random_octagons", |b| {
        b.iter(|| {
            let mut rotatable = 0usize;
            for r in &rings {
                let p = Polygon::new(r).expect("octagon");
                let a = analyze(&p, &opts).expect("analysis");
                rotatable += usize::from(a.cycle.is_some());
            }
            black_box(rotatable)
        })
    });
    let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    group.throughput(Throughput::Elements(1));
    group.bench_function("analyze/square", |b| {
        b.iter(|| {
            let p = Polygon::new(black_box(&square)).expect("square");
            black_box(analyze(&p, &opts).expect("analysis").verdict)
        })
    });
    group.finish();
}

fn analyze_benches(c: &mut Criterion) {
    for f in Family::ALL {
        bench_family(c, f);
    }
    small(c);
}

criterion_group!(benches, analyze_benches);
criterion_main!(benches);
