//! Figures of the model core: ns per step for every way an importer steps (fixed h, four sizes
//! in turn, a new h every step), on both kernels, for the full model (undamped, the default,
//! and damped, β = 2e-5 s) and the two-mass model, beside a bare -O2 C 16 × 16 matrix-vector
//! kernel in the same run, and the time to build a model. Prints figures; asserts nothing
//! about time. `cargo bench --bench model` (all), `cargo bench --bench model -- CASE` (one
//! case, for `valgrind --tool=callgrind`; `MODEL_BENCH_STEPS` sets the steps per round).
//!
//! The C kernel is compiled at run time with the system's `cc -O2` into `target/` and loaded
//! with libloading; without a C compiler its line is skipped.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use gearbox::solver::kernel::Kernel;
use gearbox::{Drivetrain, ExactMethod, ModelKind, Output, Parameters, SolverKind};

const Q1: f64 = 768.7e3;
const Q2: f64 = 7958.0;

/// Best of 5 rounds, ns per step, of `steps` steps with sizes from `h(i)`.
fn ns_per_step(mut sim: Drivetrain, steps: usize, h: impl Fn(usize) -> f64) -> f64 {
    sim.set_inputs(Q1, Q2).expect("finite inputs");
    sim.step(h(0)).expect("warm-up step");
    let rounds = if steps < 100_000 { 1 } else { 5 };
    let mut best = f64::INFINITY;
    for r in 0..rounds {
        let start = Instant::now();
        for i in 0..steps {
            sim.step(black_box(h(r * steps + i))).expect("step");
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / steps as f64);
    }
    black_box(sim.output(Output::M));
    best
}

/// µs to build a simulation and take its first step: `fresh` gives every build its own
/// parameters (β differs by 1e-12 s), so each assembles the model; otherwise the builds reuse
/// the model last assembled on the thread.
fn us_to_build(params: Parameters, h: f64, fresh: bool) -> f64 {
    let reps = 200;
    let mut best = f64::INFINITY;
    for r in 0..5 {
        let start = Instant::now();
        for i in 0..reps {
            let p = if fresh {
                Parameters {
                    beta: params.beta + 1e-12 * (r * reps + i + 1) as f64,
                    ..params
                }
            } else {
                params
            };
            let mut sim = Drivetrain::new(black_box(p)).expect("valid parameters");
            sim.step(h).expect("first step discretises");
            black_box(sim.natural_frequencies_hz());
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e6 / reps as f64);
    }
    best
}

type Matvec = unsafe extern "C" fn(*const f64, *mut f64, std::os::raw::c_long);

/// ns per 16 × 16 matrix-vector product of the bare C kernel, or why it is not there.
fn c_kernel_ns(steps: usize) -> Result<f64, String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let src = root.join("benches/kernel.c");
    let so = root.join("target/bench-kernel-c.so");
    let status = std::process::Command::new("cc")
        .args(["-O2", "-shared", "-fPIC", "-o"])
        .arg(&so)
        .arg(&src)
        .status()
        .map_err(|e| format!("cc: {e}"))?;
    if !status.success() {
        return Err(format!("cc -O2 {} failed", src.display()));
    }
    // SAFETY: the library is the kernel just compiled; the symbol has the declared signature.
    let lib = unsafe { libloading::Library::new(&so) }.map_err(|e| e.to_string())?;
    let f: libloading::Symbol<Matvec> =
        unsafe { lib.get(b"gearbox_bench_matvec16") }.map_err(|e| e.to_string())?;
    // A contraction (spectral radius < 1) so that x stays finite over any number of steps.
    let g: Vec<f64> = (0..256)
        .map(|k| {
            if k % 17 == 0 {
                0.5
            } else {
                0.01 * ((k % 7) as f64 - 3.0)
            }
        })
        .collect();
    let mut x = [1.0f64; 16];
    unsafe { f(g.as_ptr(), x.as_mut_ptr(), (steps / 10) as _) };
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        unsafe { f(g.as_ptr(), x.as_mut_ptr(), steps as _) };
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / steps as f64);
    }
    black_box(x);
    Ok(best)
}

fn sim(params: Parameters, kernel: Kernel, method: ExactMethod) -> Drivetrain {
    let mut s = Drivetrain::new(params).expect("valid parameters");
    s.set_kernel(kernel);
    s.set_exact_method(method).expect("method available");
    s
}

/// A step size that is new every step: 1 ms ± 50 %, quasi-random, never repeating.
fn new_h(i: usize) -> f64 {
    1e-3 * (0.5 + (i as f64 * 0.618_033_988_749_895).fract())
}

const FOUR: [f64; 4] = [1e-3, 2e-3, 5e-4, 1.5e-3];

fn main() {
    let case = std::env::args().nth(1).filter(|a| !a.starts_with('-'));
    let steps: usize = std::env::var("MODEL_BENCH_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let full = Parameters::default();
    let two = Parameters {
        model: ModelKind::TwoMass,
        ..full
    };
    // Damped: the elastic modes under-damped (ζ = 2e-4 … 0.32), the hold terms of the slow ones
    // from their series at h ≈ 1 ms.
    let damped = Parameters { beta: 2e-5, ..full };
    let kernels: Vec<Kernel> = [Some(Kernel::PORTABLE), Kernel::avx2()]
        .into_iter()
        .flatten()
        .collect();
    // A case selects every line whose label contains it, e.g. "fixed" or "new h every step: full, avx2".
    let run = |name: &str| case.as_deref().is_none_or(|c| name.contains(c));

    println!("model core, best of 5 rounds of {steps} steps, ns per step");
    if run("c16: bare C") {
        match c_kernel_ns(steps) {
            Ok(ns) => println!("  {:<44} {ns:8.1}", "c16: bare C -O2 16x16 matrix-vector"),
            Err(e) => println!("  c16: bare C kernel skipped ({e})"),
        }
    }
    for k in &kernels {
        for (model, p) in [("full", full), ("two-mass", two), ("full damped", damped)] {
            let label = |what: &str| format!("{what}: {model}, {}", k.name());
            let modal = |p| sim(p, *k, ExactMethod::Modal);
            let mut fixed = None;
            if run(&label("fixed h = 1 ms")) {
                let ns = ns_per_step(modal(p), steps, |_| 1e-3);
                println!("  {:<44} {ns:8.1}", label("fixed h = 1 ms"));
                fixed = Some(ns);
            }
            if run(&label("four sizes in turn")) {
                let ns = ns_per_step(modal(p), steps, |i| FOUR[i % 4]);
                println!("  {:<44} {ns:8.1}", label("four sizes in turn"));
            }
            if run(&label("new h every step")) {
                let ns = ns_per_step(modal(p), steps, new_h);
                match fixed {
                    Some(f) => println!(
                        "  {:<44} {ns:8.1}  ({:.2}x fixed h)",
                        label("a new h every step"),
                        ns / f
                    ),
                    None => println!("  {:<44} {ns:8.1}", label("a new h every step")),
                }
            }
        }
    }
    let e = |p| sim(p, Kernel::PORTABLE, ExactMethod::MatrixExponential);
    if run("expm fixed h = 1 ms: full") {
        let ns = ns_per_step(e(full), steps, |_| 1e-3);
        println!("  {:<44} {ns:8.1}", "expm fixed h = 1 ms: full");
    }
    if run("expm a new h every step: full") {
        let ns = ns_per_step(e(full), (steps / 1000).max(200), new_h);
        println!("  {:<44} {ns:8.1}", "expm a new h every step: full");
    }
    if run("rk4") {
        let rk4 = Parameters {
            solver: SolverKind::Rk4,
            ..full
        };
        let s = Drivetrain::new(rk4).expect("valid parameters");
        let sub = s.rk4_substeps(1e-3);
        let ns = ns_per_step(s, (steps / 20).max(1000), |_| 1e-3);
        println!(
            "  {:<44} {ns:8.1}",
            format!("rk4: full, h = 1 ms ({sub} sub-steps)")
        );
    }
    if run("build") {
        for (name, p) in [("full", full), ("two-mass", two)] {
            println!(
                "  build {name} + first step (h = 1 ms): {:8.1} us assembling, {:8.2} us reusing the thread's model",
                us_to_build(p, 1e-3, true),
                us_to_build(p, 1e-3, false)
            );
        }
    }
}
