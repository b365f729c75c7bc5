//! Figures of the BEM rotor: µs per rotor evaluation and residual evaluations per element,
//! cold (a first evaluation: [`Rotor::loads`]) and warm (a step of a co-simulation:
//! [`Rotor::loads_warm`] along an input trajectory sampled every 10 ms, with the pitch moving
//! ±0.5° as above rated and held as below rated at fine pitch).
//! Run with `cargo bench -p rotor --bench bem` (`BEM_TOLERANCE=1e-8` to try another
//! `bem_tolerance`, `BEM_BENCH_SCALE=100` for fewer repetitions and `BEM_BENCH_ELEMENTS=40` for
//! one span size, e.g. under callgrind).
//! Prints figures; asserts nothing on time.
//! Wall clock and on-CPU time are both printed: on a shared machine the first counts the time
//! other processes hold the core, the second does not (it still feels their cache traffic).

use std::hint::black_box;
use std::time::Instant;

use fmi_layer::Model;
use rotor::aero::{Inflow, Rotor, RotorParameters, WarmStart};
use rotor::fmu::table::Var;
use rotor::fmu::RotorFmu;

/// Time this thread has spent on a CPU, in ns (`/proc/thread-self/schedstat`, Linux): unlike
/// the wall clock it does not count the time other processes hold the cores.
fn cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Repetitions scaled down by `BEM_BENCH_SCALE` (e.g. 100 under callgrind).
fn scaled(reps: u32) -> u32 {
    let scale = std::env::var("BEM_BENCH_SCALE")
        .ok()
        .and_then(|s| s.parse::<u32>().ok())
        .unwrap_or(1)
        .max(1);
    (reps / scale).max(1)
}

/// Best of 7 runs of `reps` calls: `(wall clock, on-CPU time)` in µs per call.
fn best_us(reps: u32, mut f: impl FnMut()) -> (f64, f64) {
    let reps = scaled(reps);
    f();
    let (mut wall, mut cpu) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..7 {
        let c0 = cpu_ns();
        let start = Instant::now();
        for _ in 0..reps {
            f();
        }
        wall = wall.min(start.elapsed().as_secs_f64() * 1e6 / f64::from(reps));
        if let (Some(c0), Some(c1)) = (c0, cpu_ns()) {
            cpu = cpu.min((c1 - c0) as f64 * 1e-3 / f64::from(reps));
        }
    }
    (wall, cpu)
}

/// A co-simulation-like input trajectory about `(v, ω, pitch)`, step `k` of h = 10 ms: wind
/// with slow, medium and fast parts (±2.15 m/s, up to 0.039 m/s per step), rotor speed ±1 %
/// and pitch ±0.5° slowly.
fn trajectory(v: f64, omega: f64, pitch: f64, k: u32) -> Inflow {
    use std::f64::consts::TAU;
    let t = 0.01 * f64::from(k);
    Inflow {
        v: v + 1.5 * (TAU * 0.05 * t).sin()
            + 0.5 * (TAU * 0.5 * t).sin()
            + 0.15 * (TAU * 2.0 * t).sin(),
        omega: omega * (1.0 + 0.01 * (TAU * 0.1 * t).sin()),
        pitch: pitch + 0.5_f64.to_radians() * (TAU * 0.1 * t).sin(),
    }
}

fn main() {
    let points = [
        ("below rated  v = 8, w = 1.36, pitch 0  ", 8.0, 1.36, 0.0),
        ("rated        v = 11.5, w = 1.95, pitch 0", 11.5, 1.95, 0.0),
        ("above rated  v = 18, w = 1.95, pitch 15", 18.0, 1.95, 15.0),
        ("high pitch   v = 4, w = 2.3, pitch 15   ", 4.0, 2.3, 15.0),
    ];
    // `BEM_BENCH_ELEMENTS=40` to run one span size only (e.g. under callgrind).
    let only: Option<i32> = std::env::var("BEM_BENCH_ELEMENTS")
        .ok()
        .and_then(|s| s.parse().ok());
    for n in [40, 100]
        .into_iter()
        .filter(|n| only.is_none_or(|o| o == *n))
    {
        let params = RotorParameters {
            n_elements: n,
            bem_tolerance: std::env::var("BEM_TOLERANCE")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(RotorParameters::default().bem_tolerance),
            ..Default::default()
        };
        let rotor = Rotor::new(params).expect("valid parameters");
        println!("Rotor, {n} elements, best of 7 runs");
        for (name, v, omega, pitch_deg) in points {
            let pitch = f64::to_radians(pitch_deg);
            let inflow = Inflow { v, omega, pitch };
            let l = rotor.loads(&inflow).expect("valid inflow");
            let (wall, cpu) = best_us(20_000, || {
                black_box(rotor.loads(black_box(&inflow)).expect("valid inflow"));
            });
            println!(
                "  {name} cold: {wall:6.2} µs wall, {cpu:6.2} µs on CPU per evaluation, {:5.2} residual evaluations/element (max {}), converged {}",
                f64::from(l.iterations_total) / f64::from(n),
                l.iterations_max,
                l.converged
            );
            // Warm: consecutive steps of the trajectory, each started from the last; with the
            // pitch moving (above rated) and held (below rated at fine pitch).
            for held in [false, true] {
                let mut warm = WarmStart::new();
                let mut k = 0u32;
                let (mut evals, mut steps, mut max, mut converged) = (0u64, 0u64, 0, true);
                let (wall, cpu) = best_us(20_000, || {
                    k = k.wrapping_add(1);
                    let mut i = trajectory(v, omega, pitch, k);
                    if held {
                        i.pitch = pitch;
                    }
                    let l = rotor
                        .loads_warm(black_box(&i), &mut warm)
                        .expect("valid inflow");
                    evals += u64::from(l.iterations_total);
                    steps += 1;
                    max = max.max(l.iterations_max);
                    converged &= l.converged;
                    black_box(l);
                });
                let label = if held {
                    "warm, pitch held "
                } else {
                    "warm, pitch moving"
                };
                println!(
                    "  {name} {label}: {wall:6.2} µs wall, {cpu:6.2} µs on CPU per evaluation, {:5.2} residual evaluations/element (max {max}), converged {converged}",
                    evals as f64 / steps as f64 / f64::from(n),
                );
            }
        }
    }

    if only.is_some() {
        return;
    }
    let params = RotorParameters::default();
    let inflow = Inflow {
        v: 11.5,
        omega: 1.95,
        pitch: 0.0,
    };
    let (wall, cpu) = best_us(20_000, || {
        black_box(params.loads(black_box(&inflow)).expect("valid"));
    });
    println!(
        "RotorParameters::loads (lays out the 40 elements each call): {wall:6.2} µs wall, {cpu:6.2} µs on CPU"
    );

    // One co-simulation step of Rotor.fmu through the Model trait: set the three inputs, step,
    // read Q1 (one rotor solve, lazily at the read, warm-started), then read P_aero and thrust
    // (cached).
    let mut m = RotorFmu::new();
    m.initialize(0.0).expect("initialize");
    let mut t = 0.0;
    let mut k = 0u32;
    let (wall, cpu) = best_us(20_000, || {
        k = k.wrapping_add(1);
        let i = trajectory(11.5, 1.95, 0.0, k);
        m.set_real(Var::V as u32, i.v).expect("v");
        m.set_real(Var::Omega as u32, i.omega).expect("omega");
        m.set_real(Var::Pitch as u32, i.pitch).expect("pitch");
        m.do_step(t, 0.01).expect("step");
        t += 0.01;
        black_box(m.get_real(Var::Q1 as u32).expect("Q1"));
        black_box(m.get_real(Var::PAero as u32).expect("P_aero"));
        black_box(m.get_real(Var::Thrust as u32).expect("thrust"));
    });
    println!(
        "RotorFmu step (3 set_real, do_step, 3 get_real) near rated, warm start: {wall:6.2} µs wall, {cpu:6.2} µs on CPU"
    );
}
