//! Timing report for the shadow module (not a test of speed: it asserts only correctness).
//! Run: `cargo test --release -p fingertrack-core --test shadow_timing -- --ignored --nocapture`

use fingertrack_core::shadow::{
    edge_shadows, exit_refs, extended_shadow_polygon, normal_exits, normal_exits_with, ExitMethod,
};
use fingertrack_core::{Polygon, PolygonOptions};
use std::time::Instant;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

fn merged(c: &[[f64; 2]]) -> Polygon {
    Polygon::with_options(
        c,
        PolygonOptions {
            merge_collinear: true,
        },
    )
    .unwrap()
}

/// Valtr's random convex polygon, integer coordinates below 2^40.
fn valtr(seed: u64, n: usize) -> Polygon {
    let mut rng = Rng(seed);
    let range = 1i64 << 40;
    let chain = |rng: &mut Rng| -> Vec<i64> {
        let mut xs: Vec<i64> = (0..n).map(|_| (rng.next() % range as u64) as i64).collect();
        xs.sort_unstable();
        let (lo, hi) = (xs[0], xs[n - 1]);
        let (mut a, mut b) = (lo, lo);
        let mut out = Vec::with_capacity(n);
        for &x in &xs[1..n - 1] {
            if rng.next() & 1 == 0 {
                out.push(x - a);
                a = x;
            } else {
                out.push(b - x);
                b = x;
            }
        }
        out.push(hi - a);
        out.push(b - hi);
        out
    };
    let xs = chain(&mut rng);
    let mut ys = chain(&mut rng);
    for k in (1..ys.len()).rev() {
        let j = (rng.next() % (k as u64 + 1)) as usize;
        ys.swap(k, j);
    }
    let mut vecs: Vec<(i64, i64)> = xs.into_iter().zip(ys).filter(|v| *v != (0, 0)).collect();
    vecs.sort_unstable_by(|a, b| {
        (a.1 as f64)
            .atan2(a.0 as f64)
            .total_cmp(&(b.1 as f64).atan2(b.0 as f64))
    });
    let (mut x, mut y) = (0i64, 0i64);
    let pts: Vec<[f64; 2]> = vecs
        .iter()
        .map(|&(dx, dy)| {
            x += dx;
            y += dy;
            [x as f64, y as f64]
        })
        .collect();
    merged(&pts)
}

fn arc_over_long_edge(m: usize) -> Polygon {
    let mut pts = vec![[-1.0, 0.0], [1.0, 0.0]];
    let c = -3.0;
    let r = (1.0f64 + c * c).sqrt();
    let a0 = (-c / r).acos();
    for k in 1..m {
        let a = a0 - 2.0 * a0 * (k as f64) / (m as f64);
        pts.push([r * a.sin(), c + r * a.cos()]);
    }
    merged(&pts)
}

fn pizza_slice(k: usize, m: usize) -> Polygon {
    let half = std::f64::consts::PI / 6.0;
    let c = 1.0 / half.sin();
    let mut pts = Vec::new();
    for j in 0..=k {
        let a = -half + 2.0 * half * (j as f64) / (k as f64);
        pts.push([1000.0 * a.cos(), 1000.0 * a.sin()]);
    }
    let (t0, t1) = (
        std::f64::consts::FRAC_PI_2 + half,
        3.0 * std::f64::consts::FRAC_PI_2 - half,
    );
    for j in 0..=m {
        let a = t0 + (t1 - t0) * (j as f64) / (m as f64);
        pts.push([c + a.cos(), a.sin()]);
    }
    merged(&pts)
}

/// A star with random radii in [0.3, 1]: thousands of long thin spikes (a "hedgehog"), the
/// bad case of a bounding-box tree (every box near a point overlaps it).
fn hedgehog(seed: u64, n: usize) -> Polygon {
    let mut rng = Rng(seed);
    let pts: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
            let r = 0.3 + 0.7 * ((rng.next() >> 11) as f64 / (1u64 << 53) as f64);
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    merged(&pts)
}

/// A smooth non-convex star: five concave lobes, short edges, a little noise at the edge
/// scale.
fn star(seed: u64, n: usize) -> Polygon {
    let mut rng = Rng(seed);
    let pts: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
            let u = (rng.next() >> 11) as f64 / (1u64 << 53) as f64;
            let r = 1.0 + 0.3 * (5.0 * a).sin() + 3.0 * u / n as f64;
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    merged(&pts)
}

/// CPU seconds of this process (utime + stime from /proc/self/stat, 10 ms ticks).
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let rest = s.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |k: usize| f.get(k).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn best_of<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..reps {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64());
        out = Some(r);
    }
    (best, out.unwrap())
}

fn report(name: &str, p: &Polygon) {
    let n = p.n();
    let (t_sweep, e) = best_of(5, || normal_exits(p));
    let (t_bs, e2) = best_of(3, || {
        normal_exits_with(p, ExitMethod::BinarySearch).unwrap()
    });
    assert_eq!(e, e2);
    let (t_sh, s) = best_of(3, || edge_shadows(p));
    let outline: usize = s.iter().map(|s| s.vertices.len()).sum();
    drop(s);
    let (t_x, x) = best_of(3, || extended_shadow_polygon(p));
    assert!(x.vertices.len() <= 3 * n);
    println!(
        "{name:<28} n={n:>8}  exits sweep {:>8.2} ms  binary search {:>8.2} ms  \
         edge_shadows {:>8.2} ms (outline vertices {outline})  extended {:>8.2} ms ({} vertices)",
        1e3 * t_sweep,
        1e3 * t_bs,
        1e3 * t_sh,
        1e3 * t_x,
        x.vertices.len()
    );
}

#[test]
#[ignore]
fn timing_convex() {
    println!("threads: {}", rayon::current_num_threads());
    for &n in &[1_000usize, 10_000, 100_000, 1_000_000] {
        report("random convex (Valtr)", &valtr(42, n));
    }
}

/// CPU time per call (run with RAYON_NUM_THREADS=1 for single-core figures).
#[test]
#[ignore]
fn cpu_convex_1e6() {
    let p = valtr(42, 1_000_000);
    let reps = 20;
    let cpu = |name: &str, f: &mut dyn FnMut() -> usize| {
        let (c0, t0) = (cpu_seconds(), Instant::now());
        let mut k = 0;
        for _ in 0..reps {
            k += f();
        }
        println!(
            "{name:<24} cpu {:>7.1} ms  wall {:>7.1} ms per call ({k})",
            1e3 * (cpu_seconds() - c0) / reps as f64,
            1e3 * t0.elapsed().as_secs_f64() / reps as f64
        );
    };
    println!("n = {}, threads {}", p.n(), rayon::current_num_threads());
    cpu("exit_refs (sweep)", &mut || exit_refs(&p).len());
    cpu("normal_exits (sweep)", &mut || normal_exits(&p).len());
    cpu("normal_exits (bsearch)", &mut || {
        normal_exits_with(&p, ExitMethod::BinarySearch)
            .unwrap()
            .len()
    });
    cpu("edge_shadows", &mut || edge_shadows(&p).len());
    cpu("extended_shadow_polygon", &mut || {
        extended_shadow_polygon(&p).vertices.len()
    });
}

#[test]
#[ignore]
fn timing_families() {
    report("arc over a long edge", &arc_over_long_edge(1_000_000));
    report("pizza slice (100 crust)", &pizza_slice(100, 1_000_000));
}

#[test]
#[ignore]
fn timing_nonconvex() {
    for &(name, n) in &[
        ("star", 10_000usize),
        ("star", 100_000),
        ("star", 1_000_000),
        ("hedgehog", 10_000),
    ] {
        let p = if name == "star" {
            star(7, n)
        } else {
            hedgehog(7, n)
        };
        assert!(!p.is_convex());
        let (t, e) = best_of(3, || normal_exits(&p));
        let (ts, s) = best_of(1, || edge_shadows(&p));
        let outline: usize = s.iter().map(|s| s.vertices.len()).sum();
        println!(
            "{name:<10} (non-convex) n={n:>8}  exits bvh {:>8.2} ms  edge_shadows {:>8.2} ms \
             (outline vertices {outline}) [{} exits]",
            1e3 * t,
            1e3 * ts,
            e.len()
        );
    }
}

/// Mean CPU time (seconds, all threads, from the 10 ms ticks of `/proc/self/stat`) of runs
/// repeated for at least `min_total` CPU seconds: unlike wall time, it does not count the time
/// other processes of a loaded machine hold the cores.
fn mean_cpu<T>(min_total: f64, mut f: impl FnMut() -> T) -> f64 {
    let c0 = cpu_seconds();
    let mut runs = 0usize;
    loop {
        std::hint::black_box(f());
        runs += 1;
        let used = cpu_seconds() - c0;
        if used >= min_total {
            return used / runs as f64;
        }
    }
}

/// One read pass over the coordinates (the SPEC 12 baseline): the sum of all 2n values.
fn read_pass(v: &[[f64; 2]]) -> f64 {
    v.iter().map(|c| c[0] + c[1]).sum()
}

/// SPEC 12 report: `Polygon::new`, `strict_pairs` and `analyze` as ratios to one read pass
/// over the coordinates, measured in the same run (best of several), and the growth exponent
/// between consecutive sizes. `FINGERTRACK_TIMING_MAX_N` sets the top size (default 10^6),
/// `FINGERTRACK_TIMING_FAMILIES` the families (default `random,arc,pizza`).
/// Run with `RAYON_NUM_THREADS=1` for single-core figures.
#[test]
#[ignore]
fn timing_analyze() {
    use fingertrack_core::analysis::{analyze, AnalysisOptions};
    use fingertrack_core::pairing::strict_pairs;
    use fingertrack_core::random;
    let top: usize = std::env::var("FINGERTRACK_TIMING_MAX_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    println!("threads: {}", rayon::current_num_threads());
    let families =
        std::env::var("FINGERTRACK_TIMING_FAMILIES").unwrap_or_else(|_| "random,arc,pizza".into());
    for family in families.split(',') {
        let mut prev: Option<(usize, f64)> = None;
        let mut n = 1_000usize;
        while n <= top {
            let v = match family {
                "random" => random::random_convex_polygon(n, 12),
                "arc" => random::arc_over_long_edge(n),
                _ => random::pizza_slice(n),
            }
            .unwrap();
            let reps = (3_000_000 / n).clamp(3, 200);
            let (t_read, s) = best_of(reps, || read_pass(std::hint::black_box(&v)));
            std::hint::black_box(s);
            let (t_new, p) = best_of(reps, || Polygon::new(std::hint::black_box(&v)).unwrap());
            let (t_pairs, k) = best_of(reps, || strict_pairs(&p).unwrap().len());
            let opts = AnalysisOptions::default();
            let (t_an, a) = best_of(reps, || analyze(&p, &opts).unwrap());
            let total = t_new + t_an;
            // CPU time ratios (a loaded machine preempts the long runs more than the short
            // read pass; CPU time does not count the waits)
            let c_read = mean_cpu(0.3, || read_pass(std::hint::black_box(&v)));
            let c_an = mean_cpu(0.5, || analyze(&p, &opts).unwrap());
            let c_new = mean_cpu(0.3, || Polygon::new(std::hint::black_box(&v)).unwrap());
            let growth = prev
                .map(|(m, t)| format!("{:.3}", (total / t).ln() / (n as f64 / m as f64).ln()))
                .unwrap_or_else(|| "-".into());
            println!(
                "{family:<7} n={n:>8} read {:>8.3} ms | new {:>6.1}x  strict_pairs {:>6.1}x \
                 ({k} pairs)  analyze {:>6.1}x ({})  new+analyze {:>6.1}x  growth {growth} | cpu: \
                 read {:>8.3} ms, new {:>6.1}x, analyze {:>6.1}x",
                1e3 * t_read,
                t_new / t_read,
                t_pairs / t_read,
                t_an / t_read,
                a.reason.code(),
                total / t_read,
                1e3 * c_read,
                c_new / c_read,
                c_an / c_read,
            );
            prev = Some((n, total));
            n *= 10;
        }
    }
}

/// One `Polygon::new` + `analyze` of a random convex polygon, for instruction-count profiles:
/// `FINGERTRACK_PROFILE_N=100000 valgrind --tool=callgrind <test binary> profile_analyze
/// --ignored` (family from `FINGERTRACK_PROFILE_FAMILY`: random, arc or pizza).
#[test]
#[ignore]
fn profile_analyze() {
    use fingertrack_core::analysis::{analyze, AnalysisOptions};
    use fingertrack_core::random;
    let n: usize = std::env::var("FINGERTRACK_PROFILE_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    let family = std::env::var("FINGERTRACK_PROFILE_FAMILY").unwrap_or_else(|_| "random".into());
    let v = match family.as_str() {
        "arc" => random::arc_over_long_edge(n),
        "pizza" => random::pizza_slice(n),
        _ => random::random_convex_polygon(n, 12),
    }
    .unwrap();
    let p = Polygon::new(&v).unwrap();
    let a = analyze(&p, &AnalysisOptions::default()).unwrap();
    println!("{family} n={n}: {} ({} pairs)", a.reason.code(), a.n_pairs);
}

/// `analyze` of one random convex polygon repeated `FINGERTRACK_REPS` times (default 20;
/// size `FINGERTRACK_PROFILE_N`, default 10^6), printing the best wall time next to the best
/// read pass over the coordinates: with `perf stat -e task-clock,page-faults` around runs
/// of 0 and k repetitions, the CPU time per analysis on a loaded machine.
#[test]
#[ignore]
fn repeat_analyze() {
    use fingertrack_core::analysis::{analyze, AnalysisOptions};
    let n: usize = std::env::var("FINGERTRACK_PROFILE_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let reps: usize = std::env::var("FINGERTRACK_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let v = fingertrack_core::random::random_convex_polygon(n, 12).unwrap();
    let p = Polygon::new(&v).unwrap();
    let opts = AnalysisOptions::default();
    let (mut best, mut best_read) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..reps {
        let t = Instant::now();
        std::hint::black_box(analyze(&p, &opts).unwrap());
        best = best.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        std::hint::black_box(read_pass(std::hint::black_box(&v)));
        best_read = best_read.min(t.elapsed().as_secs_f64());
    }
    println!(
        "n={n} reps={reps}: analyze best {:.3} ms, read pass best {:.3} ms, ratio {:.1}",
        1e3 * best,
        1e3 * best_read,
        best / best_read
    );
}
