//! The AVX2 kernel gives the same bits as the portable one: same sums in the same order, no
//! fused multiply-add. Runs both on the same runs (both models, damping, ramps, a new step size
//! every step, huge rotor angles) and compares every state entry bit for bit; the output
//! equation y = C x + D u the same way, against its one-row reference. And the whole
//! communication step that serves those outputs from a kept verdict keeps every check.

use gearbox::solver::kernel::Kernel;
use gearbox::{Drivetrain, ModelKind, Parameters};

#[test]
fn avx2_and_portable_kernels_agree_bit_for_bit() {
    let Some(avx2) = Kernel::avx2() else {
        // Only the portable kernel exists here (no AVX2, or not x86-64): nothing to compare.
        eprintln!("no AVX2 on this processor: only the portable kernel runs");
        assert_eq!(Kernel::detect(), Kernel::PORTABLE);
        return;
    };
    assert_eq!(Kernel::detect(), avx2);
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        for beta in [0.0, 3e-5, 1e-2] {
            let p = Parameters {
                model,
                beta,
                omega_rotor_start: 1.9,
                ..Parameters::default()
            };
            let mut a = Drivetrain::with_inputs(p, [768.7e3, 7957.7]).unwrap();
            a.reset_state(12345.678);
            a.set_input_slopes(-1e5, 20.0).unwrap();
            let mut b = a.clone();
            a.set_kernel(Kernel::PORTABLE);
            b.set_kernel(avx2);
            assert_eq!((a.kernel().name(), b.kernel().name()), ("portable", "avx2"));
            for i in 0..5000 {
                let h = 1e-5 * (1.0 + (i as f64 * 0.754_877_666_2).fract() * 999.0);
                a.step(h).unwrap();
                b.step(h).unwrap();
                let (xa, xb) = (a.state(), b.state());
                assert!(
                    xa.iter()
                        .zip(xb.iter())
                        .all(|(x, y)| x.to_bits() == y.to_bits()),
                    "{model:?}, β = {beta}: kernels differ at step {i}: {xa:?} vs {xb:?}"
                );
            }
            // The two runs did something: the state moved away from the start.
            assert!(a.output(gearbox::Output::M).abs() > 1e3);
        }
    }
}

/// The output equation gives the same bits on both kernels, and each output equals the one-row
/// reference `StateSpace::output` (its row of C and D summed in index order on its own) bit for
/// bit; the array also matches y = C x + D u as nalgebra forms it (another summation order) to
/// rounding. Both models, with damping, ramps and a rotor angle far from 0.
#[test]
fn output_equation_is_the_same_on_every_kernel() {
    let kernels: Vec<Kernel> = std::iter::once(Kernel::PORTABLE)
        .chain(Kernel::avx2())
        .collect();
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        for beta in [0.0, 3e-5] {
            let p = Parameters {
                model,
                beta,
                omega_rotor_start: 1.9,
                ..Parameters::default()
            };
            let mut sim = Drivetrain::with_inputs(p, [768.7e3, 7957.7]).unwrap();
            sim.reset_state(12345.678);
            sim.set_input_slopes(-1e5, 20.0).unwrap();
            let sys = sim.system().clone();
            for i in 0..300 {
                sim.step(1e-4 * (1.0 + (i % 13) as f64)).unwrap();
                let (x, u) = (sim.state(), sim.inputs());
                let reference: Vec<u64> = gearbox::Output::ALL
                    .iter()
                    .map(|&o| sys.output(o, x.as_slice(), &u).to_bits())
                    .collect();
                for &k in &kernels {
                    let y = sys.outputs_on(k, x.as_slice(), &u);
                    let bits: Vec<u64> = y.iter().map(|v| v.to_bits()).collect();
                    assert_eq!(
                        bits,
                        reference,
                        "{model:?}, β = {beta}, {}, step {i}",
                        k.name()
                    );
                }
                // The drive train's kept evaluation is the same too.
                let kept: Vec<u64> = sim.output_values().iter().map(|v| v.to_bits()).collect();
                assert_eq!(
                    kept, reference,
                    "{model:?}, β = {beta}: kept outputs, step {i}"
                );
                // nalgebra's C x + D u (δ_vib as δ − δ_sync), to rounding of each output's scale
                let un = nalgebra::Vector2::new(u[0], u[1]);
                let mut yn = &sys.c * &x + &sys.d * un;
                yn[2] = yn[0] - yn[1];
                for (r, &b) in reference.iter().enumerate() {
                    let scale: f64 = sys
                        .c
                        .row(r)
                        .iter()
                        .zip(x.iter())
                        .map(|(c, x)| (c * x).abs())
                        .sum::<f64>()
                        + sys
                            .d
                            .row(r)
                            .iter()
                            .zip(&u)
                            .map(|(d, u)| (d * u).abs())
                            .sum::<f64>();
                    // an 18-term sum rounds by at most ~18 ulp of its terms' magnitude
                    let tol = 1e-13 * scale + 1e-300;
                    assert!(
                        (f64::from_bits(b) - yn[r]).abs() <= tol,
                        "{model:?}: output {r} {} vs nalgebra {}",
                        f64::from_bits(b),
                        yn[r]
                    );
                }
            }
        }
    }
}

/// An input set after the outputs were read changes the outputs with direct feed-through at
/// once (the kept C x does not depend on the inputs; D u is added at each read): δ_sync is
/// D u, linear in the inputs, so doubling both inputs doubles it exactly up to rounding, and
/// the state-only outputs (δ, M) do not move.
#[test]
fn kept_outputs_follow_new_inputs() {
    let mut sim = Drivetrain::with_inputs(Parameters::default(), [768.7e3, 7957.7]).unwrap();
    sim.step(1e-3).unwrap();
    let before = sim.output_values();
    sim.set_inputs_and_slopes([2.0 * 768.7e3, 2.0 * 7957.7], [0.0, 0.0])
        .unwrap();
    let after = sim.output_values();
    let (delta, sync, m) = (
        gearbox::Output::Delta as usize,
        gearbox::Output::DeltaSync as usize,
        gearbox::Output::M as usize,
    );
    assert_eq!(after[delta].to_bits(), before[delta].to_bits());
    assert_eq!(after[m].to_bits(), before[m].to_bits());
    assert!(before[sync] != 0.0);
    assert!((after[sync] - 2.0 * before[sync]).abs() <= 1e-14 * before[sync].abs());
    // and equal the one-row reference
    for (i, &o) in gearbox::Output::ALL.iter().enumerate() {
        assert_eq!(after[i].to_bits(), sim.output(o).to_bits(), "{o:?}");
    }
}

/// The whole communication step through the layer's instance (the core both ABI fronts call):
/// once a value-reference list was accepted, the same list comes back with new values, and
/// every check on the values still runs (NaN, infinity and values beyond the table's bounds are
/// refused with a message naming the variable, and change nothing); a different list in the same
/// buffer (an unknown value reference) is checked afresh; a parameter list accepted before
/// initialization is refused after it (the state is part of the verdict). The outputs read
/// through the kept verdict equal the drive train's one-row outputs bit for bit.
#[test]
fn kept_verdicts_keep_every_check() {
    use fmi_layer::instance::Instance;
    use gearbox::fmu::GearboxFmu;
    let mut inst = Instance::<GearboxFmu>::new(Box::new(|_, _, _| {}), false);
    let (q, outs) = ([1u32, 2], [10u32, 11, 12, 13, 14, 15, 16]);
    let beta = [102u32];
    inst.set_real(&beta, &[1e-5]).unwrap();
    inst.set_real(&q, &[768.7e3, 7957.7]).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut sim = Drivetrain::with_inputs(
        Parameters {
            beta: 1e-5,
            ..Parameters::default()
        },
        [768.7e3, 7957.7],
    )
    .unwrap();
    let mut y = [0.0; 7];
    let mut t = 0.0;
    for k in 0..50 {
        let u = [768.7e3 + k as f64, 7957.7 - k as f64];
        inst.set_real(&q, &u).unwrap();
        sim.set_inputs(u[0], u[1]).unwrap();
        if k % 10 == 3 {
            // refused values, each with its name, and nothing changes
            for (bad, what) in [
                ([f64::NAN, 1.0], "Q1 = NaN is not finite"),
                ([1.0, f64::INFINITY], "Q2 = inf is not finite"),
                ([2e12, 1.0], "Q1 = 2000000000000 N.m is above its maximum"),
                ([1.0, -2e12], "Q2 = -2000000000000 N.m is below its minimum"),
            ] {
                let e = inst.set_real(&q, &bad).unwrap_err();
                assert!(e.message.contains(what), "{what}: got {}", e.message);
                inst.get_real(&q, &mut y[..2]).unwrap();
                assert_eq!(y[..2], u, "a refused set changed the inputs");
            }
            // the same buffer with an unknown value reference is checked afresh
            let e = inst
                .get_real(&[10, 11, 12, 13, 14, 15, 999], &mut y)
                .unwrap_err();
            assert!(
                e.message.contains("unknown value reference 999"),
                "{}",
                e.message
            );
            let e = inst.set_real(&[1, 999], &[1.0, 2.0]).unwrap_err();
            assert!(
                e.message.contains("unknown value reference 999"),
                "{}",
                e.message
            );
            // a parameter accepted before initialization is refused now
            let e = inst.set_real(&beta, &[2e-5]).unwrap_err();
            assert!(e.message.contains("beta"), "{}", e.message);
        }
        inst.get_real(&outs, &mut y).unwrap();
        for (i, &o) in gearbox::Output::ALL.iter().enumerate() {
            assert_eq!(y[i].to_bits(), sim.output(o).to_bits(), "step {k}: {o:?}");
        }
        inst.do_step(t, 1e-3).unwrap();
        sim.step(1e-3).unwrap();
        t += 1e-3;
        inst.get_real(&outs, &mut y).unwrap();
        for (i, &o) in gearbox::Output::ALL.iter().enumerate() {
            assert_eq!(y[i].to_bits(), sim.output(o).to_bits(), "step {k}: {o:?}");
        }
    }
    assert!(y[3].abs() > 1e3, "the run moved: M = {}", y[3]);
}
