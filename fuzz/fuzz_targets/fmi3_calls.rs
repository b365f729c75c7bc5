//! Fuzz target: see `run_calls3` in `fuzz/common/fmi3.rs` (replayed by tests/conformance_fmi3.rs).
#![no_main]

#[path = "../common/fmi3.rs"]
mod fmi3;

libfuzzer_sys::fuzz_target!(|data: &[u8]| fmi3::run_calls3(data));
