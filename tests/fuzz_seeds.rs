//! Replays the minimised fuzz corpora (`fuzz/seeds/<target>/`, from the campaigns described in
//! `fuzz/README.md`) through the decoders the fuzz targets use: every input must run to the end
//! with every check of `fuzz/common/harness.rs` holding (valid statuses, finite outputs after
//! fmi2OK, rejected calls change nothing, clean logger use).

#[path = "../fuzz/common/harness.rs"]
mod harness;

use std::path::Path;

fn replay(target: &str, run: fn(&[u8])) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/seeds")
        .join(target);
    let mut n = 0;
    for entry in std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .flatten()
    {
        let data = std::fs::read(entry.path()).unwrap();
        run(&data);
        n += 1;
    }
    n
}

#[test]
fn calls_seeds() {
    assert!(replay("calls", harness::run_calls) > 100);
}

#[test]
fn deserialize_seeds() {
    assert!(replay("deserialize", harness::run_deserialize) > 100);
}

#[test]
fn params_seeds() {
    assert!(replay("params", harness::run_params) > 100);
}
