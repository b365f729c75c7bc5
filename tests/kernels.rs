//! The AVX2 kernel gives the same bits as the portable one: same sums in the same order, no
//! fused multiply-add. Runs both on the same runs (both models, damping, ramps, a new step size
//! every step, huge rotor angles) and compares every state entry bit for bit.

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
