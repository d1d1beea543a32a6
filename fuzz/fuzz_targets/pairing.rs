//! libFuzzer target `pairing`: the body is `fingertrack_fuzz::pairing` (allowed outcomes checked there).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| fingertrack_fuzz::pairing(data));
