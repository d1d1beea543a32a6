//! The inputs of the **open** bugs the fuzzers found (`fuzz/regressions/<target>/`, see
//! `docs/reliability.md`), each through its target body. Ignored until fixed: run with
//! `cargo test -p fingertrack-fuzz --test open_regressions -- --ignored`; when a bug is
//! fixed, move its file into `fuzz/corpus/<target>/` (the short mode then keeps it).

use std::path::PathBuf;

fn run(target: &str, body: fn(&[u8])) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/regressions")
        .join(target);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return;
    };
    let mut failed = Vec::new();
    for f in entries {
        let path = f.expect("regression entry").path();
        let data = std::fs::read(&path).expect("regression file");
        if std::panic::catch_unwind(|| body(&data)).is_err() {
            failed.push(path.display().to_string());
        }
    }
    assert!(failed.is_empty(), "{target}: still failing: {failed:?}");
}

#[test]
#[ignore = "open polygon inputs (none left at the end of session 2)"]
fn open_polygon() {
    run("polygon", fingertrack_fuzz::polygon);
}

#[test]
#[ignore = "open grip inputs (none left at the end of session 2)"]
fn open_grip() {
    run("grip", fingertrack_fuzz::grip);
}
