//! Figures of the model core: ns per step and time to build a model. Run with `cargo bench --bench model`.

use std::hint::black_box;
use std::time::Instant;

use gearbox::{Drivetrain, ModelKind, Output, Parameters, SolverKind};

fn ns_per_step(params: Parameters, h: f64, steps: usize) -> f64 {
    let mut sim = Drivetrain::new(params).expect("valid parameters");
    sim.set_inputs(768.7e3, 7958.0).expect("finite inputs");
    sim.step(h).expect("warm-up step");
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        for _ in 0..steps {
            sim.step(black_box(h)).expect("step");
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / steps as f64);
    }
    black_box(sim.output(Output::M));
    best
}

fn us_to_build(params: Parameters, h: f64) -> f64 {
    let reps = 200;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        for _ in 0..reps {
            let mut sim = Drivetrain::new(black_box(params)).expect("valid parameters");
            sim.step(h).expect("first step discretises");
            black_box(sim.natural_frequencies_hz());
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e6 / reps as f64);
    }
    best
}

fn main() {
    let full = Parameters::default();
    let two = Parameters {
        model: ModelKind::TwoMass,
        ..full
    };
    let rk4 = Parameters {
        solver: SolverKind::Rk4,
        ..full
    };
    println!("model core, best of 5 runs");
    println!(
        "  full, exact, h = 1 ms   : {:8.1} ns/step",
        ns_per_step(full, 1e-3, 2_000_000)
    );
    println!(
        "  full, exact, h = 10 ms  : {:8.1} ns/step",
        ns_per_step(full, 1e-2, 2_000_000)
    );
    println!(
        "  two-mass, exact, h = 1 ms: {:8.1} ns/step",
        ns_per_step(two, 1e-3, 2_000_000)
    );
    let sim = Drivetrain::new(rk4).expect("valid parameters");
    println!(
        "  full, RK4, h = 1 ms     : {:8.1} ns/step ({} sub-steps)",
        ns_per_step(rk4, 1e-3, 50_000),
        sim.rk4_substeps(1e-3)
    );
    println!(
        "  build full model + first discretisation (h = 1 ms): {:8.1} us",
        us_to_build(full, 1e-3)
    );
    println!(
        "  build two-mass model + first discretisation      : {:8.1} us",
        us_to_build(two, 1e-3)
    );
}
