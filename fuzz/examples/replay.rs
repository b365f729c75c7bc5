//! Replays fuzz inputs natively (no sanitizer, no coverage instrumentation) through the decoders
//! of the fuzz targets, to measure what an execution costs:
//!
//! ```sh
//! cd fuzz && cargo build --release --example replay
//! target/release/examples/replay params ../fuzz/seeds/params            # time per input
//! valgrind --tool=callgrind target/release/examples/replay params seeds/params
//! ```
//!
//! Arguments: a target name (`calls`, `deserialize`, `params`, `fmi3_calls`,
//! `fmi3_state_blobs`), then files or directories of inputs. `REPLAY_REPEAT=n` runs the whole
//! set n times (default 1); `REPLAY_REPEAT=0` reads the inputs and runs none (the baseline to
//! subtract under callgrind).

#[path = "../common/harness.rs"]
mod harness;

#[path = "../common/fmi3.rs"]
mod fmi3;

use std::path::Path;
use std::time::Instant;

fn inputs(paths: &[String]) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for p in paths {
        let p = Path::new(p);
        if p.is_dir() {
            let mut files: Vec<_> = std::fs::read_dir(p)
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.is_file())
                .collect();
            files.sort();
            for f in files {
                out.push(std::fs::read(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display())));
            }
        } else {
            out.push(std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())));
        }
    }
    out
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((target, paths)) = args.split_first() else {
        eprintln!("usage: replay TARGET FILE_OR_DIR...");
        std::process::exit(2);
    };
    let run: fn(&[u8]) = match target.as_str() {
        "calls" => harness::run_calls,
        "deserialize" => harness::run_deserialize,
        "params" => harness::run_params,
        "fmi3_calls" => fmi3::run_calls3,
        "fmi3_state_blobs" => fmi3::run_state_blobs3,
        other => {
            eprintln!("unknown target {other:?}");
            std::process::exit(2);
        }
    };
    let repeat: usize = std::env::var("REPLAY_REPEAT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let data = inputs(paths);
    let t0 = Instant::now();
    for _ in 0..repeat {
        for d in &data {
            run(d);
        }
    }
    let dt = t0.elapsed().as_secs_f64();
    let n = data.len() * repeat;
    println!(
        "{target}: {n} executions of {} inputs in {dt:.3} s: {:.1} us each, {:.0} exec/s",
        data.len(),
        if n > 0 { dt / n as f64 * 1e6 } else { 0.0 },
        if dt > 0.0 { n as f64 / dt } else { 0.0 }
    );
}
