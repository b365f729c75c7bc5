//! Fuzz target: see `run_params` in `fuzz/common/harness.rs` (shared with tests/robustness.rs).
#![no_main]

#[path = "../common/harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::run_params(data));
