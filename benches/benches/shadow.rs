//! Shadows and the extended shadow polygon (SPEC 4; Defs 3.1, 3.2), on seeded random convex
//! polygons and on the two adversarial families (arc over a long edge, pizza slice), with the
//! read-pass baseline of `fingertrack_benches::read_pass` in the same run.
//!
//! - `exit_refs`: the 2n normal exits, combinatorial part only (default method: the galloping
//!   sweep), the linear-ish path, up to `FINGERTRACK_BENCH_MAX_N` (10^7 by hand);
//! - `normal_exits_sweep` / `normal_exits_binary_search`: the exits with coordinates, by each
//!   convex method (SPEC 4: the sweep must stay O(n log n) on the adversarial families);
//! - `extended_shadow_polygon`: up to 10^6 (it keeps five vectors of up to 3n entries);
//! - `edge_shadows`: every shadow outline, up to 10^6 (10^4 on the pizza slice, whose long
//!   edges' shadows each hold the whole tip: the output itself is quadratic there).
//!
//! `cargo bench -p fingertrack-benches --bench shadow` (add `-- --quick` for a fast run).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use fingertrack_benches::{read_pass, sampling, sizes, Family};
use fingertrack_core::shadow::{
    edge_shadows, exit_refs, extended_shadow_polygon, normal_exits_with, ExitMethod,
};
use std::hint::black_box;

/// Largest n of the benches that keep per-edge vectors.
const VECTOR_MAX: usize = 1_000_000;
/// Largest n of `edge_shadows` on the pizza slice (quadratic output).
const PIZZA_OUTLINES_MAX: usize = 10_000;

fn bench_family(c: &mut Criterion, f: Family) {
    let mut group = c.benchmark_group(format!("shadow/{}", f.name()));
    for n in sizes(usize::MAX) {
        let p = f.polygon(n);
        let (samples, time) = sampling(n);
        group.throughput(Throughput::Elements(n as u64));
        group.sample_size(samples);
        group.measurement_time(time);
        group.bench_with_input(BenchmarkId::new("read_pass", n), &p, |b, p| {
            b.iter(|| black_box(read_pass(p)))
        });
        group.bench_with_input(BenchmarkId::new("exit_refs", n), &p, |b, p| {
            b.iter(|| black_box(exit_refs(p).len()))
        });
        if n > VECTOR_MAX {
            continue;
        }
        for (name, method) in [
            ("normal_exits_sweep", ExitMethod::Sweep),
            ("normal_exits_binary_search", ExitMethod::BinarySearch),
        ] {
            group.bench_with_input(BenchmarkId::new(name, n), &p, |b, p| {
                b.iter(|| black_box(normal_exits_with(p, method).expect("convex").len()))
            });
        }
        group.bench_with_input(
            BenchmarkId::new("extended_shadow_polygon", n),
            &p,
            |b, p| b.iter(|| black_box(extended_shadow_polygon(p).vertices.len())),
        );
        if f != Family::Pizza || n <= PIZZA_OUTLINES_MAX {
            group.bench_with_input(BenchmarkId::new("edge_shadows", n), &p, |b, p| {
                b.iter(|| black_box(edge_shadows(p).len()))
            });
        }
    }
    group.finish();
}

fn shadow(c: &mut Criterion) {
    for f in Family::ALL {
        bench_family(c, f);
    }
}

criterion_group!(benches, shadow);
criterion_main!(benches);
