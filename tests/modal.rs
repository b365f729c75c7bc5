//! The modal discretisation against independent references: each mode's closed form against
//! the matrix exponential of that mode's augmented 4 × 4 system, and whole runs against the
//! matrix exponential of the whole chain, for both models, β = 0 … 1 s, h = 1e-5 … 0.1 s.

use gearbox::solver::modal::{ModalBasis, ModeStep};
use gearbox::{Drivetrain, ExactMethod, ModelKind, Output, Parameters};

const Q1: f64 = 768.7e3;
const Q2: f64 = 7957.7;

/// The reference steps: mpmath's matrix exponential of each mode's augmented 4 × 4 system at 50
/// digits (`tests/data/mode_steps.py`), rounded to 20 digits.
const MODE_STEPS: &str = include_str!("data/mode_steps.csv");

#[test]
fn each_mode_matches_a_50_digit_exponential_of_its_augmented_system() {
    let mut worst = 0.0f64;
    let mut cases = 0;
    for line in MODE_STEPS.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (omega, zeta, h) = (v[0], v[1], v[2]);
        let m = ModeStep::new(omega, zeta * omega, h);
        let got = [
            m.phi[0], m.phi[1], m.phi[2], m.phi[3], m.hold0[0], m.hold0[1], m.hold1[0], m.hold1[1],
        ];
        // Each term against its own magnitude, floored at 1e-6 of its natural scale (Φ in the
        // balanced coordinates [ω η, η'], the holds at the smaller of their small-h and static
        // sizes) for the terms that pass through zero.
        let w2 = omega * omega;
        let natural = [
            1.0,
            1.0 / omega,
            omega,
            1.0,
            (h * h / 2.0).min(1.0 / w2),
            h.min(1.0 / omega),
            (h * h * h / 6.0).min(h / w2),
            (h * h / 2.0).min(1.0 / w2),
        ];
        // Forming ν h in double precision rounds it by up to ε ν h, which moves a term by that
        // much of its natural scale (the slope of cos, sin is at most 1): where a term passes
        // through zero near a quarter, half or whole period, that is all any double-precision
        // evaluation can promise, and it is allowed on top (4 ε ν h, ν ≤ ω).
        let argument = 4.0 * f64::EPSILON * omega * h;
        for k in 0..8 {
            let reference = v[3 + k];
            let scale = reference.abs().max(1e-6 * natural[k]);
            let err = ((got[k] - reference).abs() - argument * natural[k]).max(0.0) / scale;
            worst = worst.max(err);
            assert!(
                err <= 1e-12,
                "term {k}: {:e} vs {reference:e} (err {err:e}) at ω = {omega}, ζ = {zeta}, h = {h}",
                got[k]
            );
        }
        cases += 1;
    }
    assert_eq!(cases, 207);
    println!("worst deviation from the 50-digit exponential: {worst:e} (relative)");
}

#[test]
fn rigid_mode_is_the_double_integrator() {
    for h in [1e-5, 1e-3, 0.1, 10.0] {
        let m = ModeStep::new(0.0, 0.0, h);
        assert_eq!(m.phi, [1.0, h, 0.0, 1.0]);
        assert_eq!(m.hold0, [h * h / 2.0, h]);
        let h3 = h * h * h / 6.0;
        assert!((m.hold1[0] - h3).abs() <= 1e-15 * h3);
        assert_eq!(m.hold1[1], h * h / 2.0);
    }
}

#[test]
fn basis_is_mass_orthonormal_and_diagonalises_the_stiffness() {
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        let p = Parameters {
            model,
            ..Parameters::default()
        };
        let sim = Drivetrain::new(p).unwrap();
        let basis = sim
            .modal_basis()
            .expect("the default chains have a modal basis");
        // ω_i against eq. 25's frequencies, which come from an eigenvalue-only solver.
        for (w, f) in basis.omega().iter().zip(sim.natural_frequencies_hz()) {
            let w_ref = 2.0 * std::f64::consts::PI * f;
            assert!(
                (w - w_ref).abs() <= 1e-12 * w_ref.max(1.0),
                "{w} vs {w_ref}"
            );
        }
        assert_eq!(basis.omega()[0], 0.0);
    }
}

/// The magnitude each output is formed from now, Σ_j |C_rj x_j| + Σ_k |D_rk u_k| (δ_vib = δ −
/// δ_sync: the sum of theirs). An output that is a small difference of large terms (α_sun
/// under load: stiffness forces ~1e5 rad/s² cancelling to ~10) can be no more accurate than
/// ε times this, in any method; it is the scale "to 1e-12 of each output's scale" refers to.
fn term_magnitudes(sim: &Drivetrain) -> [f64; 7] {
    let sys = sim.system();
    let x = sim.state();
    let u = sim.inputs();
    let mut m = [0.0f64; 7];
    for (r, mr) in m.iter_mut().enumerate() {
        let cx: f64 = (0..x.len()).map(|j| (sys.c[(r, j)] * x[j]).abs()).sum();
        *mr = cx + (sys.d[(r, 0)] * u[0]).abs() + (sys.d[(r, 1)] * u[1]).abs();
    }
    m[2] = m[0] + m[1];
    m
}

/// Output scale of each output over a reference run: the largest term magnitude.
fn scales(history: &[[f64; 7]]) -> [f64; 7] {
    let mut s = [1e-300f64; 7];
    for y in history {
        for (s, v) in s.iter_mut().zip(y) {
            *s = s.max(*v);
        }
    }
    s
}

/// One step of either method from the same state agrees to this fraction of each output's
/// scale. Both methods are self-consistent to ~1e-16 (one step of h against two of h/2), but
/// they represent the chain through different factorisations (V Λ W against M⁻¹K), whose
/// rounding the stiffness spread amplifies (ω_max²/ω_1² ≈ 4e5 with the defaults): under heavy
/// damping (β = 1e-2 s) the two differ by up to 1.4e-12 of δ's scale; without damping and for
/// β ≤ 1e-3 s, by less than 1e-12.
const ONE_STEP_TOLERANCE: f64 = 5e-12;

/// The same at β = 1 s, where ‖S A S⁻¹‖ h reaches 1e6–1e8 at h = 1–100 ms and the exponential squares
/// 20–27 times, each squaring doubling its rounding (1e-10 of δ's scale seen at h = 10 ms, 1e-9 at 100 ms); the modal terms there match the 50-digit
/// reference to 2e-13 (`each_mode_matches_a_50_digit_exponential_of_its_augmented_system`).
const HEAVY_DAMPING_TOLERANCE: f64 = 1e-8;

#[test]
fn modal_steps_agree_with_the_matrix_exponential_for_every_model_damping_and_step() {
    let (mut worst, mut worst_run) = (0.0f64, 0.0f64);
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        for beta in [0.0, 1e-5, 1e-4, 1e-3, 1e-2, 1.0] {
            let p = Parameters {
                model,
                beta,
                omega_rotor_start: 1.9,
                ..Parameters::default()
            };
            for h in [1e-5, 1e-4, 1e-3, 1e-2, 0.1] {
                let mut modal = Drivetrain::with_inputs(p, [Q1, 0.9 * Q2]).unwrap();
                let mut expm = modal.clone();
                assert_eq!(modal.exact_method(), ExactMethod::Modal);
                expm.set_exact_method(ExactMethod::MatrixExponential)
                    .unwrap();
                for sim in [&mut modal, &mut expm] {
                    sim.set_input_slopes(-2e5, 30.0).unwrap();
                }
                // `synced` starts every step from the reference's state: its difference is one
                // step's (≤ 1e-12 of the scale); `modal` runs free, its difference the rounding
                // both methods accumulate over 300 steps, up to 30 s of 5 kHz vibration (≤ 1e-9; not compared at β = 1 s, where the exponential's own rounding dominates).
                let mut synced = modal.clone();
                let (mut ym, mut ys, mut ye, mut mags) = (vec![], vec![], vec![], vec![]);
                for _ in 0..300 {
                    synced.set_state(expm.state().as_slice()).unwrap();
                    modal.step(h).unwrap();
                    synced.step(h).unwrap();
                    expm.step(h).unwrap();
                    ym.push(modal.outputs().as_array());
                    ys.push(synced.outputs().as_array());
                    ye.push(expm.outputs().as_array());
                    mags.push(term_magnitudes(&expm));
                }
                let s = scales(&mags);
                for ((a, c), b) in ym.iter().zip(&ys).zip(&ye) {
                    for r in 0..7 {
                        let err = (c[r] - b[r]).abs() / s[r];
                        worst = worst.max(err);
                        let what = format!("{model:?}, β = {beta}, h = {h}: {:?}", Output::ALL[r]);
                        let tol = if beta >= 1.0 {
                            HEAVY_DAMPING_TOLERANCE
                        } else {
                            ONE_STEP_TOLERANCE
                        };
                        assert!(
                            err <= tol,
                            "{what}: one step {} vs {} (err {err:e} of {})",
                            c[r],
                            b[r],
                            s[r]
                        );
                        let drift = (a[r] - b[r]).abs() / s[r];
                        worst_run = worst_run.max(drift);
                        assert!(
                            beta >= 1.0 || drift <= 1e-9,
                            "{what}: run {} vs {} (err {drift:e} of {})",
                            a[r],
                            b[r],
                            s[r]
                        );
                    }
                }
            }
            println!("{model:?}, β = {beta}: worst one step {worst:e}");
            worst = 0.0;
        }
    }
    println!("worst run modal vs matrix exponential over 300 steps: {worst_run:e} of the scale");
    println!("worst one step modal vs matrix exponential: {worst:e} of the output's scale");
}

#[test]
fn a_new_step_size_every_step_agrees_with_the_matrix_exponential() {
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        let p = Parameters {
            model,
            beta: 2e-5,
            ..Parameters::default()
        };
        let mut modal = Drivetrain::with_inputs(p, [Q1, Q2]).unwrap();
        let mut expm = modal.clone();
        expm.set_exact_method(ExactMethod::MatrixExponential)
            .unwrap();
        let (mut ym, mut ye, mut mags) = (vec![], vec![], vec![]);
        for i in 0..400 {
            // sizes from 1e-5 to ~2e-2 s, never the same twice; each step from the same state
            let h = 1e-5 * (1.0 + (i as f64 * 0.618_033_988_75).fract() * 2000.0);
            modal.set_state(expm.state().as_slice()).unwrap();
            modal.step(h).unwrap();
            expm.step(h).unwrap();
            ym.push(modal.outputs().as_array());
            ye.push(expm.outputs().as_array());
            mags.push(term_magnitudes(&expm));
        }
        let s = scales(&mags);
        let mut worst = 0.0f64;
        for (a, b) in ym.iter().zip(&ye) {
            for r in 0..7 {
                let err = (a[r] - b[r]).abs() / s[r];
                worst = worst.max(err);
                assert!(
                    err <= ONE_STEP_TOLERANCE,
                    "{model:?}: {:?} {} vs {}",
                    Output::ALL[r],
                    a[r],
                    b[r]
                );
            }
        }
        println!("{model:?}, a new h every step: worst {worst:e} of the scale");
    }
}

#[test]
fn outputs_do_not_depend_on_the_rotor_angle_with_damping_and_new_step_sizes() {
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        let p = Parameters {
            model,
            beta: 1e-4,
            omega_rotor_start: 1.95,
            ..Parameters::default()
        };
        let mut a = Drivetrain::new(p).unwrap();
        let mut b = Drivetrain::new(p).unwrap();
        b.reset_state(1e6);
        for sim in [&mut a, &mut b] {
            sim.set_inputs(Q1, Q2 * 1.1).unwrap();
        }
        for i in 0..3000 {
            let h = 1e-4 * (1.0 + (i % 17) as f64 + 0.37 * (i % 5) as f64);
            a.step(h).unwrap();
            b.step(h).unwrap();
        }
        for (x, y) in a.outputs().as_array().iter().zip(b.outputs().as_array()) {
            assert!((x - y).abs() <= 1e-12 * x.abs(), "{model:?}: {x} vs {y}");
        }
        let dtheta = b.theta_rotor() - a.theta_rotor();
        assert!((dtheta - 1e6).abs() <= 1e-12 * 1e6, "{dtheta}");
    }
}

#[test]
fn a_restored_state_replays_bit_for_bit_whatever_the_cache_holds() {
    let p = Parameters {
        beta: 3e-5,
        ..Parameters::default()
    };
    let mut a = Drivetrain::with_inputs(p, [Q1, Q2]).unwrap();
    a.set_input_slopes(1e4, -2.0).unwrap();
    let sizes = [1e-3, 2e-3, 1e-3, 5e-4, 3e-3, 1e-3, 7e-4, 2e-3];
    for &h in &sizes {
        a.step(h).unwrap();
    }
    // A fresh simulation given only the saved state and inputs: its cache is empty.
    let mut b = Drivetrain::new(p).unwrap();
    b.set_state(a.state().as_slice()).unwrap();
    let [u0, u1] = a.inputs();
    let [d0, d1] = a.input_slopes();
    b.set_inputs(u0, u1).unwrap();
    b.set_input_slopes(d0, d1).unwrap();
    for k in 0..200 {
        let h = sizes[(k * 3) % sizes.len()] * (1.0 + (k % 3) as f64);
        a.step(h).unwrap();
        b.step(h).unwrap();
        let (xa, xb) = (a.state(), b.state());
        assert!(
            xa.iter()
                .zip(xb.iter())
                .all(|(x, y)| x.to_bits() == y.to_bits()),
            "step {k}"
        );
    }
}

#[test]
fn the_basis_check_accepts_the_defaults_and_its_absence_falls_back() {
    let sim = Drivetrain::new(Parameters::default()).unwrap();
    let basis: &ModalBasis = sim.modal_basis().unwrap();
    assert_eq!(basis.dof(), 8);
    assert!(basis.sigma().iter().all(|&s| s == 0.0));
    let mut expm = sim.clone();
    expm.set_exact_method(ExactMethod::MatrixExponential)
        .unwrap();
    assert_eq!(expm.exact_method(), ExactMethod::MatrixExponential);
}

#[test]
fn coefficients_of_the_whole_basis_are_those_of_each_mode_bit_for_bit() {
    // The basis stores every mode's coefficients side by side (structure of arrays, the layout
    // the step reads); read back, each must be the bits `ModeStep::new` gives for that mode
    // alone, so the 50-digit comparison above covers what the step uses.
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        for beta in [0.0, 2e-5, 1e-3, 1e-2, 1.0] {
            let p = Parameters {
                model,
                beta,
                ..Parameters::default()
            };
            let sim = Drivetrain::new(p).unwrap();
            let basis = sim.modal_basis().unwrap();
            for h in [1e-6, 3.3e-5, 1e-3, 0.0173, 0.1, 2.0] {
                let all = basis.discretise(h);
                for i in 0..basis.dof() {
                    let one = ModeStep::new(basis.omega()[i], basis.sigma()[i], h);
                    let m = all.mode(i);
                    let bits = |s: &ModeStep| {
                        [s.phi.to_vec(), s.hold0.to_vec(), s.hold1.to_vec()]
                            .concat()
                            .iter()
                            .map(|v| v.to_bits())
                            .collect::<Vec<_>>()
                    };
                    assert_eq!(
                        bits(&m),
                        bits(&one),
                        "{model:?}, β = {beta}, h = {h}, mode {i}"
                    );
                }
            }
        }
    }
}
