//! Profiling drivers of the verdict (ignored: run them by hand, e.g. under
//! `valgrind --tool=callgrind`, with `FT_PROFILE=octagons|large`); they check nothing but
//! that the verdicts are produced.

use fingertrack_core::analysis::{analyze, AnalysisOptions};
use fingertrack_core::random::{arc_over_long_edge, pizza_slice, random_convex_polygon};
use fingertrack_core::Polygon;
use std::time::Instant;

fn count() -> usize {
    std::env::var("FT_PROFILE_COUNT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000)
}

#[test]
#[ignore]
fn profile_octagons() {
    let m = count();
    let rings: Vec<Vec<[f64; 2]>> = (0..m as u64)
        .map(|k| random_convex_polygon(8, k).unwrap())
        .collect();
    let opts = AnalysisOptions::default();
    let t = Instant::now();
    let mut tally = [0usize; 3];
    for r in &rings {
        let p = Polygon::new(r).unwrap();
        let a = analyze(&p, &opts).unwrap();
        tally[a.verdict.code() as usize] += 1;
    }
    let s = t.elapsed().as_secs_f64();
    eprintln!(
        "{m} octagons: {:.3} us each, {:.0}/s, verdicts {tally:?}",
        s / m as f64 * 1e6,
        m as f64 / s
    );
}

#[test]
#[ignore]
fn profile_large() {
    let n = count();
    for (name, v) in [
        ("random", random_convex_polygon(n, 1).unwrap()),
        ("arc", arc_over_long_edge(n).unwrap()),
        ("pizza", pizza_slice(n).unwrap()),
    ] {
        let t = Instant::now();
        let p = Polygon::new(&v).unwrap();
        let t1 = t.elapsed().as_secs_f64();
        let pairs = fingertrack_core::pairing::strict_pairs(&p).unwrap();
        let t2 = t.elapsed().as_secs_f64();
        let a = analyze(&p, &AnalysisOptions::default()).unwrap();
        let t3 = t.elapsed().as_secs_f64();
        eprintln!(
            "{name} n={n}: polygon {t1:.3}s, pairing {:.3}s ({} pairs), analyze {:.3}s ({} {:?})",
            t2 - t1,
            pairs.len(),
            t3 - t2,
            a.verdict,
            a.reason
        );
    }
}

#[test]
#[ignore]
fn profile_triangle() {
    let m = count();
    let p = Polygon::new(&[[0.0, 0.0], [6.0, 0.0], [2.0, 5.0]]).unwrap();
    let opts = AnalysisOptions::default();
    let t = Instant::now();
    let mut rotatable = 0;
    for _ in 0..m {
        rotatable += usize::from(analyze(&p, &opts).unwrap().cycle.is_some());
    }
    let s = t.elapsed().as_secs_f64();
    eprintln!(
        "{m} triangles: {:.3} us each ({rotatable} rotatable)",
        s / m as f64 * 1e6
    );
}
