//! Differential corpus of the verdict (ignored: run by hand). `FT_DIFF_OUT=<file>` writes,
//! one line per polygon of a fixed corpus (random octagons, random convex and star-shaped
//! n = 3..40, lattice polygons with ties, one-ulp perturbations, rescaled copies, random
//! triangles, the polygons of `tests/fixtures`), everything `analyze` and `search_cycles`
//! decide: verdict, reason, the strict pairs, node and arc counts, and every cycle's full
//! certificate (`Debug`, so f64 values round-trip exactly), then a tab and the search cost.
//! Comparing two such files (the part before the tab) byte for byte checks that a change of
//! the implementation left every output as it was.
//!
//! ```text
//! FT_DIFF_OUT=/tmp/diff_ref.txt cargo test -p fingertrack-core --release \
//!     --test cycle_differential -- --ignored --nocapture
//! ```

use fingertrack_core::analysis::{analyze, AnalysisOptions};
use fingertrack_core::cycle::{search_cycles, SearchOptions};
use fingertrack_core::random::{random_convex_polygon, SplitMix64};
use fingertrack_core::Polygon;
use std::fmt::Write as _;

fn collect_vertices(v: &serde_json::Value, out: &mut Vec<Vec<[f64; 2]>>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                if k == "vertices" {
                    if let Some(a) = x.as_array() {
                        let ring: Option<Vec<[f64; 2]>> = a
                            .iter()
                            .map(|p| {
                                let q = p.as_array()?;
                                Some([q.first()?.as_f64()?, q.get(1)?.as_f64()?])
                            })
                            .collect();
                        if let Some(r) = ring {
                            out.push(r);
                            continue;
                        }
                    }
                }
                collect_vertices(x, out);
            }
        }
        serde_json::Value::Array(a) => a.iter().for_each(|x| collect_vertices(x, out)),
        _ => {}
    }
}

fn hull(pts: Vec<(i64, i64)>) -> Vec<(i64, i64)> {
    fingertrack_core::random::lattice_hull(&pts)
}

fn unit(rng: &mut SplitMix64) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// The corpus (rings; invalid ones are skipped by the caller).
fn corpus() -> Vec<Vec<[f64; 2]>> {
    let mut out: Vec<Vec<[f64; 2]>> = Vec::new();
    for s in 0..20_000u64 {
        out.push(random_convex_polygon(8, s).unwrap());
    }
    for n in 3..=40usize {
        for s in 0..150u64 {
            out.push(random_convex_polygon(n, 1_000_000 + 1000 * n as u64 + s).unwrap());
        }
    }
    let mut rng = SplitMix64::new(7);
    // lattice hulls and star-shaped lattice rings (ties: parallel edges, right angles)
    for _ in 0..4000 {
        let g = 3 + rng.below(8) as i64;
        let k = 3 + rng.below(14) as usize;
        let pts: Vec<(i64, i64)> = (0..k)
            .map(|_| (rng.below(g as u64) as i64, rng.below(g as u64) as i64))
            .collect();
        let ring = if rng.coin() {
            hull(pts)
        } else {
            let c = (g - 1, g - 1);
            let mut q: Vec<(i64, i64)> = pts.iter().map(|&(x, y)| (2 * x, 2 * y)).collect();
            q.retain(|&v| v != c);
            q.sort_by(|&a, &b| {
                let (a, b) = ((a.0 - c.0, a.1 - c.1), (b.0 - c.0, b.1 - c.1));
                let half = |v: (i64, i64)| v.1 < 0 || (v.1 == 0 && v.0 < 0);
                half(a).cmp(&half(b)).then((b.0 * a.1 - a.0 * b.1).cmp(&0))
            });
            q.dedup();
            q
        };
        let v: Vec<[f64; 2]> = ring.iter().map(|&(x, y)| [x as f64, y as f64]).collect();
        // the ring, a one-ulp perturbation of one coordinate, and a far-scaled copy
        let mut w = v.clone();
        if !w.is_empty() {
            let i = rng.below(w.len() as u64) as usize;
            let c = rng.below(2) as usize;
            w[i][c] = if rng.coin() {
                w[i][c].next_up()
            } else {
                w[i][c].next_down()
            };
        }
        let s = 2f64.powi(-540);
        let z: Vec<[f64; 2]> = v.iter().map(|p| [p[0] * s, p[1] * s]).collect();
        out.push(v);
        out.push(w);
        out.push(z);
    }
    // random star-shaped rings (non-convex), n = 4..24
    for _ in 0..3000 {
        let n = 4 + rng.below(21) as usize;
        let mut ang: Vec<f64> = (0..n)
            .map(|_| unit(&mut rng) * std::f64::consts::TAU)
            .collect();
        ang.sort_by(f64::total_cmp);
        let v: Vec<[f64; 2]> = ang
            .iter()
            .map(|&a| {
                let r = 0.4 + unit(&mut rng);
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        out.push(v);
    }
    // random triangles (about a quarter acute: rotatable)
    for _ in 0..3000 {
        let v: Vec<[f64; 2]> = (0..3)
            .map(|_| [unit(&mut rng) * 10.0, unit(&mut rng) * 10.0])
            .collect();
        out.push(v);
    }
    // near-regular polygons (ties up to rounding)
    for n in 3..=24usize {
        for k in 0..20 {
            let v: Vec<[f64; 2]> = (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / n as f64 + k as f64 * 1e-3;
                    [a.cos(), a.sin()]
                })
                .collect();
            out.push(v);
        }
    }
    for f in ["cycles_long.json", "test_vectors.json"] {
        let path = format!("{}/../../tests/fixtures/{f}", env!("CARGO_MANIFEST_DIR"));
        if let Ok(text) = std::fs::read_to_string(&path) {
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            collect_vertices(&v, &mut out);
        }
    }
    out
}

#[test]
#[ignore]
fn differential_corpus() {
    let Ok(path) = std::env::var("FT_DIFF_OUT") else {
        eprintln!("set FT_DIFF_OUT=<file>");
        return;
    };
    let rings = corpus();
    let opts = AnalysisOptions::default();
    let mut text = String::new();
    let t = std::time::Instant::now();
    for (k, r) in rings.iter().enumerate() {
        let _ = write!(text, "{k} ");
        let p = match Polygon::new(r) {
            Ok(p) => p,
            Err(e) => {
                let _ = writeln!(text, "invalid {}", e.code());
                continue;
            }
        };
        match analyze(&p, &opts) {
            Ok(a) => {
                let _ = write!(
                    text,
                    "{} {} pairs={} nodes={} arcs={} cycle={:?}",
                    a.verdict,
                    a.reason.code(),
                    a.n_pairs,
                    a.n_nodes,
                    a.n_arcs,
                    a.cycle
                );
            }
            Err(e) => {
                let _ = write!(text, "error {e}");
            }
        }
        let pairs = fingertrack_core::pairing::strict_pairs(&p).unwrap();
        let _ = write!(text, " strict={pairs:?}");
        // every cycle of the search (not just the first), its proof and completeness
        let s = search_cycles(&p, &SearchOptions::default()).unwrap();
        let _ = write!(
            text,
            " proof={:?} budget_exhausted={} exact_incomplete={} cycles={:?}",
            s.proof, s.budget_exhausted, s.exact_incomplete, s.cycles
        );
        let _ = writeln!(text, "\t{:?}", s.stats);
    }
    eprintln!("{} rings in {:.2}s", rings.len(), t.elapsed().as_secs_f64());
    std::fs::write(&path, text).unwrap();
}
