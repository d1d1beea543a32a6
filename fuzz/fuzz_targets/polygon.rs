//! libFuzzer target `polygon`: the body is `fingertrack_fuzz::polygon` (allowed outcomes checked there).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| fingertrack_fuzz::polygon(data));
