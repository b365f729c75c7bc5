//! Cost of one DISCON call through the bridge: ROSCO's `libdiscon.so` with the committed
//! `controller/DISCON.IN`, rated state with a small speed oscillation, 0.01 s time step.
//!
//! ```sh
//! cargo run --release -p controller --example discon_cost -- [path/to/libdiscon.so]
//! ```
//! Without an argument the project venv's `rosco/lib/libdiscon.so` is used. Prints the time per
//! call (best of five runs of 20 000 calls) and the time to load a private image and make the
//! first call.

use std::path::{Path, PathBuf};
use std::time::Instant;

use controller::bridge::{Controller, ControllerConfig};
use controller::swap::Measurements;

fn venv_rosco(root: &Path) -> Option<PathBuf> {
    std::fs::read_dir(root.join(".venv/lib"))
        .ok()?
        .flatten()
        .map(|e| e.path().join("site-packages/rosco/lib/libdiscon.so"))
        .find(|p| p.is_file())
}

fn main() -> Result<(), String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let library = match std::env::args().nth(1) {
        Some(p) => PathBuf::from(p),
        None => venv_rosco(&root).ok_or("no libdiscon.so: run ./scripts/venv.sh or pass a path")?,
    };
    let config = ControllerConfig {
        library,
        infile: root.join("controller/DISCON.IN"),
        dt: 0.01,
    };
    let state = |k: usize| {
        let w = 188.5 * (1.0 + 0.03 * (k as f64 * 0.01).sin());
        Measurements {
            gen_speed: w,
            rotor_speed: w / 96.5948,
            gen_torque: 7957.7,
            power: 7957.7 * w,
            pitch: 0.1,
            wind_speed: 15.0,
        }
    };
    let n = 20_000;
    let mut best = f64::INFINITY;
    let mut load = f64::INFINITY;
    for _ in 0..5 {
        let t0 = Instant::now();
        let mut c = Controller::start(&config, 0.0, &state(0))?;
        load = load.min(t0.elapsed().as_secs_f64());
        let t1 = Instant::now();
        for k in 1..=n {
            c.call(k as f64 * 0.01, &state(k))?;
        }
        best = best.min(t1.elapsed().as_secs_f64() / n as f64);
    }
    println!(
        "DISCON call: {:.2} us (best of 5 x {n} calls); load of a private image + first call: {:.1} ms",
        best * 1e6,
        load * 1e3
    );
    Ok(())
}
