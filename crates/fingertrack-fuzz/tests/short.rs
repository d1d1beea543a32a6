//! The short mode of the fuzz targets (issue 6), on the stable toolchain, as part of
//! `cargo test --workspace`: each target body runs over its committed seed corpus
//! (`fuzz/corpus/<target>/`) and over inputs from a seeded SplitMix64 generator
//! (a default number per target: 3000 for `polygon`, 2000 for `grip`, 700 for `pairing`,
//! 500 for `cycle`, whose exact arithmetic on mixed-scale inputs such as `1e292` next to
//! `4` costs up to a second each; `FINGERTRACK_FUZZ_CASES=N` sets N for every target; a
//! long libFuzzer run is in `docs/reliability.md`). A body panics on any outcome other than a result with finite
//! outputs and its invariants, or a typed error.

use std::fs;
use std::path::PathBuf;

/// SplitMix64 (Steele, Lea, Flood 2014): a small seeded generator, the same on every
/// platform.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn bytes(&mut self) -> Vec<u8> {
        let len = (self.next() % 120) as usize;
        (0..len).map(|_| self.next() as u8).collect()
    }
}

fn cases(default: usize) -> usize {
    std::env::var("FINGERTRACK_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut out: Vec<(PathBuf, Vec<u8>)> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("seed corpus {} missing: {e}", dir.display()))
        .map(|f| f.expect("corpus entry").path())
        .filter(|p| p.is_file())
        .map(|p| {
            let data = fs::read(&p).expect("corpus file");
            (p, data)
        })
        .collect();
    out.sort();
    out
}

fn run(target: &str, body: fn(&[u8]), seed: u64, default_cases: usize) {
    let seeds = corpus(target);
    assert!(!seeds.is_empty(), "empty seed corpus for {target}");
    for (path, data) in &seeds {
        let r = std::panic::catch_unwind(|| body(data));
        assert!(
            r.is_ok(),
            "{target} failed on corpus file {}",
            path.display()
        );
    }
    let mut rng = SplitMix(seed);
    for case in 0..cases(default_cases) {
        let data = rng.bytes();
        let r = std::panic::catch_unwind(|| body(&data));
        assert!(
            r.is_ok(),
            "{target} failed on generated case {case}: {data:?}"
        );
    }
    // mutations of the seeds (a byte flipped or appended), as libFuzzer starts
    for (_, data) in &seeds {
        for _ in 0..8 {
            let mut d = data.clone();
            let r = rng.next();
            if d.is_empty() || r & 1 == 0 {
                d.push((r >> 8) as u8);
            } else {
                let k = (r >> 16) as usize % d.len();
                d[k] ^= (r >> 32) as u8 | 1;
            }
            let ok = std::panic::catch_unwind(|| body(&d)).is_ok();
            assert!(ok, "{target} failed on a seed mutation: {d:?}");
        }
    }
}

#[test]
fn short_polygon() {
    run("polygon", fingertrack_fuzz::polygon, 1, 3000);
}

#[test]
fn short_pairing() {
    run("pairing", fingertrack_fuzz::pairing, 2, 700);
}

#[test]
fn short_cycle() {
    run("cycle", fingertrack_fuzz::cycle, 3, 500);
}

#[test]
fn short_grip() {
    run("grip", fingertrack_fuzz::grip, 4, 2000);
}
