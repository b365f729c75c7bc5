//! Physics checks of the model core. Every expected value is derived here, independently of the
//! code under test: closed forms of the two-mass model, a determinant search for eq. 25,
//! invariants (K s = 0, energy balance, large-angle invariance).

use gearbox::model::chain::Chain;
use gearbox::model::geometry::{
    hollow_segment_stiffness, stepped_shaft_stiffness, sun_shaft_stiffness, HollowSegment,
};
use gearbox::model::params::SunShaftGeometry;
use gearbox::{Drivetrain, ModelKind, Output, Parameters, SolverKind};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Rated operation: 1.5 MW at 1800 rpm on the generator shaft, eq. 8 with the exact constant.
const RATED_Q2: f64 = 1500.0e3 / (1800.0 * 2.0 * PI / 60.0);

fn two_mass() -> Parameters {
    Parameters {
        model: ModelKind::TwoMass,
        ..Parameters::default()
    }
}

/// Ratios and two-mass inertias straight from model.md's formulas.
struct TwoMassClosedForm {
    i_p: f64,
    i23: f64,
    j_a: f64,
    j_b: f64,
    k_s: f64,
}

impl TwoMassClosedForm {
    fn new(p: &Parameters) -> Self {
        let zr = p.z_ring as f64;
        let i_p = 1.0 + zr / p.z_sun as f64;
        let i23 = (p.z_4 as f64 / p.z_4p as f64) * (p.z_5 as f64 / p.z_5p as f64);
        let a = p.m_planetary * (p.z_sun + p.z_planet) as f64 / 2.0;
        let n = p.n_planets as f64;
        let spin = 1.0 - zr / p.z_planet as f64;
        let j_a = p.j_rotor
            + p.j_carrier
            + n * p.m_planet * a * a
            + n * p.j_planet * spin * spin
            + p.j_sun * i_p * i_p;
        let j_b = p.j_4
            + p.j_int * (p.z_4 as f64 / p.z_4p as f64).powi(2)
            + (p.j_5p + p.j_gen) * i23 * i23;
        Self {
            i_p,
            i23,
            j_a,
            j_b,
            k_s: p.k_s,
        }
    }
    fn omega(&self) -> f64 {
        (self.k_s * (self.i_p * self.i_p / self.j_a + 1.0 / self.j_b)).sqrt()
    }
    /// Forcing of the sun-shaft deflection e = i_p q1 − q2: ë + ω² e = F.
    fn forcing(&self, q1: f64, q2: f64) -> f64 {
        self.i_p * q1 / self.j_a + self.i23 * q2 / self.j_b
    }
}

fn rel_err(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale.abs()
}

#[test]
fn stiffness_annihilates_rigid_shape_and_is_symmetric_psd_with_one_zero_eigenvalue() {
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        let p = Parameters {
            model,
            ..Parameters::default()
        };
        let chain = Chain::from_parameters(&p);
        let k = chain.stiffness_matrix();
        let ks = &k * &chain.shape;
        let scale = k.abs().max() * chain.shape.abs().max();
        assert!(
            ks.abs().max() <= 1e-12 * scale,
            "{model:?}: |K s| = {}",
            ks.abs().max()
        );
        assert_eq!(k, k.transpose(), "{model:?}: K not symmetric");
        // Mass-normalised K: eigenvalues are ω²; exactly one is zero.
        let jm = DMatrix::from_diagonal(&chain.inertia.map(|j| 1.0 / j.sqrt()));
        let eig = (&jm * &k * &jm).symmetric_eigenvalues();
        let max = eig.max();
        let zeros = eig.iter().filter(|&&l| l.abs() <= 1e-10 * max).count();
        assert_eq!(zeros, 1, "{model:?}: eigenvalues {eig}");
        assert!(
            eig.iter().all(|&l| l >= -1e-10 * max),
            "{model:?}: not PSD: {eig}"
        );
    }
}

/// Roots of det(K − ω² J) by a scan and bisection on the original (absolute) matrices.
fn frequencies_by_determinant(chain: &Chain, f_max_hz: f64) -> Vec<f64> {
    let k = chain.stiffness_matrix();
    let j = chain.inertia_matrix();
    let det = |f: f64| {
        let w = 2.0 * PI * f;
        (&k - &j * (w * w)).determinant()
    };
    let mut roots = Vec::new();
    let steps = 200_000;
    let mut f0 = 1e-3;
    let mut d0 = det(f0);
    for i in 1..=steps {
        // logarithmic grid from 1 mHz to f_max
        let f1 = 1e-3 * (f_max_hz / 1e-3f64).powf(i as f64 / steps as f64);
        let d1 = det(f1);
        if d0.signum() != d1.signum() {
            let (mut lo, mut hi, mut dlo) = (f0, f1, d0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                let dm = det(mid);
                if dm.signum() == dlo.signum() {
                    lo = mid;
                    dlo = dm;
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        f0 = f1;
        d0 = d1;
    }
    roots
}

#[test]
fn natural_frequencies_match_an_independent_determinant_search() {
    let p = Parameters::default();
    let sim = Drivetrain::new(p).unwrap();
    let f = sim.natural_frequencies_hz();
    assert_eq!(f.len(), 8);
    assert_eq!(f[0], 0.0, "rigid-body mode first");
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "ascending: {f:?}");
    let roots = frequencies_by_determinant(sim.chain(), 10_000.0);
    assert_eq!(roots.len(), 7, "elastic roots {roots:?}");
    for (a, b) in f[1..].iter().zip(&roots) {
        assert!(
            rel_err(*a, *b, *b) < 1e-7,
            "eq. 25 {a} vs determinant root {b}"
        );
    }
    // The paper's spectral peaks (Fig. 9), which the default parameters are tuned to.
    for (i, expected) in [(1, 8.20), (4, 630.0), (6, 1320.0)] {
        assert!(
            rel_err(f[i], expected, expected) < 1e-3,
            "f[{}] = {} vs {expected}",
            i + 1,
            f[i]
        );
    }
}

#[test]
fn two_mass_frequency_is_the_closed_form() {
    for k_s in [1e5, 1.1e9, 1e11] {
        let p = Parameters { k_s, ..two_mass() };
        let cf = TwoMassClosedForm::new(&p);
        let sim = Drivetrain::new(p).unwrap();
        let f = sim.natural_frequencies_hz();
        assert_eq!(f.len(), 2);
        assert_eq!(f[0], 0.0);
        let expected = cf.omega() / (2.0 * PI);
        assert!(
            rel_err(f[1], expected, expected) < 1e-12,
            "{} vs {expected}",
            f[1]
        );
    }
}

#[test]
fn two_mass_step_load_from_rest_is_one_minus_cosine() {
    let p = two_mass();
    let cf = TwoMassClosedForm::new(&p);
    let (q1, q2) = (768.7e3, RATED_Q2);
    let w = cf.omega();
    let m_ss = cf.k_s * cf.forcing(q1, q2) / (w * w);
    for h in [1e-4f64, 1e-3, 1e-2] {
        let mut sim = Drivetrain::new(p).unwrap();
        sim.set_inputs(q1, q2).unwrap();
        let steps = (1.0 / h).round() as usize;
        let mut worst: f64 = 0.0;
        for i in 1..=steps {
            sim.step(h).unwrap();
            let t = i as f64 * h;
            let expected = m_ss * (1.0 - (w * t).cos());
            worst = worst.max(rel_err(sim.output(Output::M), expected, m_ss));
        }
        assert!(worst < 1e-9, "h = {h}: worst relative error {worst:e}");
    }
}

#[test]
fn two_mass_delta_sync_is_the_closed_form_and_parts_add_up() {
    let p = two_mass();
    let cf = TwoMassClosedForm::new(&p);
    let (q1, q2) = (500e3, 3000.0);
    let mut sim = Drivetrain::new(p).unwrap();
    sim.set_inputs(q1, q2).unwrap();
    let w2 = cf.omega().powi(2);
    let expected = -cf.i23 * cf.forcing(q1, q2) / w2;
    for _ in 0..100 {
        sim.step(1e-3).unwrap();
        let y = sim.outputs();
        assert!(rel_err(y.delta_sync, expected, expected) < 1e-12);
        assert_eq!(y.delta_vib, y.delta - y.delta_sync);
        // δ = i_2 i_3 q2 − N q1 = −i_2 i_3 e and M = k_s e.
        assert!(rel_err(y.delta, -cf.i23 * y.m / cf.k_s, y.m / cf.k_s) < 1e-12);
    }
}

#[test]
fn balanced_rated_load_with_preload_holds_still() {
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        let base = Parameters {
            model,
            preload: true,
            omega_rotor_start: 1800.0 * PI / 30.0 / 96.5948,
            ..Parameters::default()
        };
        let n = Drivetrain::new(base).unwrap().ratios().n;
        let p = Parameters {
            omega_rotor_start: 1800.0 * PI / 30.0 / n,
            ..base
        };
        let q1 = n * RATED_Q2;
        let i_p = 1.0 + p.z_ring as f64 / p.z_sun as f64;
        let mut sim = Drivetrain::with_inputs(p, [q1, RATED_Q2]).unwrap();
        let m_expected = q1 / i_p;
        for _ in 0..2000 {
            sim.step(5e-3).unwrap();
            let y = sim.outputs();
            assert!(
                rel_err(y.m, m_expected, m_expected) < 1e-9,
                "{model:?}: M = {} vs {m_expected}",
                y.m
            );
            assert!(
                y.delta_vib.abs() < 1e-9 * y.delta_sync.abs(),
                "{model:?}: δ_vib = {}",
                y.delta_vib
            );
            assert!(rel_err(y.omega_gen, 1800.0 * PI / 30.0, 188.0) < 1e-12);
        }
        if model == ModelKind::TwoMass {
            let cf = TwoMassClosedForm::new(&p);
            let y = sim.outputs();
            assert!(rel_err(y.delta_sync, -cf.i23 * m_expected / cf.k_s, y.delta_sync) < 1e-9);
        }
    }
}

/// Kinetic plus elastic energy from the chain's own definition: ½ Σ J θ̇² + ½ Σ k (v·θ)², with
/// θ = s θ_rotor + d reconstructed from the state.
fn energy_of(sim: &Drivetrain) -> f64 {
    let chain = sim.chain();
    let n = chain.dof();
    let x = sim.state();
    let mut theta = DVector::zeros(n);
    let mut omega = DVector::zeros(n);
    for i in 0..n {
        theta[i] = if i == 0 { 0.0 } else { x[i] }; // the rigid part does not deflect springs
        omega[i] = chain.shape[i] * x[n] + if i == 0 { 0.0 } else { x[n + i] };
    }
    let kinetic: f64 = (0..n)
        .map(|i| 0.5 * chain.inertia[i] * omega[i] * omega[i])
        .sum();
    let elastic: f64 = chain
        .springs
        .iter()
        .map(|s| 0.5 * s.k * s.v.dot(&theta).powi(2))
        .sum();
    kinetic + elastic
}

#[test]
fn undamped_energy_equals_work_of_the_loads() {
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        let p = Parameters {
            model,
            ..Parameters::default()
        };
        let (q1, q2) = (768.7e3, 0.5 * RATED_Q2);
        let mut sim = Drivetrain::new(p).unwrap();
        sim.set_inputs(q1, q2).unwrap();
        let n = sim.ratios().n;
        for _ in 0..10_000 {
            sim.step(1e-3).unwrap();
        }
        // Constant loads: W = Q1 θ_rotor − Q2 θ_gen with θ_gen = N θ_rotor + δ.
        let theta = sim.theta_rotor();
        let work = q1 * theta - q2 * (n * theta + sim.output(Output::Delta));
        let e = energy_of(&sim);
        assert!(work > 1e6, "the chain must have been driven");
        assert!(
            rel_err(e, work, work) < 1e-9,
            "{model:?}: E = {e}, W = {work}"
        );
    }
}

fn stiffened(stiff: f64) -> Parameters {
    let d = Parameters::default();
    Parameters {
        k_lss: d.k_lss * stiff,
        k_sp: d.k_sp * stiff,
        k_rp: d.k_rp * stiff,
        k_4: d.k_4 * stiff,
        k_5: d.k_5 * stiff,
        k_hss: d.k_hss * stiff,
        ..d
    }
}

#[test]
fn stiff_full_model_approaches_two_mass() {
    // The compliance left beside the sun shaft is O(1/stiff) (k_lss against k_s i_p² dominates:
    // about 2e-5 at stiff = 1e6), so the frequency error must fall a hundredfold per 100× stiffer.
    let mut b = Drivetrain::new(two_mass()).unwrap();
    let f_b = b.natural_frequencies_hz()[1];
    let f_err = |stiff: f64| {
        let f_a = Drivetrain::new(stiffened(stiff))
            .unwrap()
            .natural_frequencies_hz()[1];
        rel_err(f_a, f_b, f_b)
    };
    let (e2, e4, e6) = (f_err(1e2), f_err(1e4), f_err(1e6));
    assert!(
        e6 < 2e-5 && e4 > 50.0 * e6 && e2 > 50.0 * e4,
        "errors {e2:e} {e4:e} {e6:e}"
    );
    let mut a = Drivetrain::new(stiffened(1e6)).unwrap();
    for sim in [&mut a, &mut b] {
        sim.set_inputs(768.7e3, RATED_Q2).unwrap();
    }
    let m_scale = 2.0 * 768.7e3 / 5.8;
    for _ in 0..200 {
        a.step(1e-3).unwrap();
        b.step(1e-3).unwrap();
        let (ya, yb) = (a.outputs(), b.outputs());
        assert!(
            rel_err(ya.m, yb.m, m_scale) < 1e-3,
            "M {} vs {}",
            ya.m,
            yb.m
        );
        assert!(
            rel_err(ya.delta, yb.delta, 2.0 * yb.delta_sync) < 1e-3,
            "δ {} vs {}",
            ya.delta,
            yb.delta
        );
        let w_scale = yb.omega_gen.abs().max(1.0);
        assert!(
            rel_err(ya.omega_gen, yb.omega_gen, w_scale) < 1e-3,
            "ω_gen {} vs {}",
            ya.omega_gen,
            yb.omega_gen
        );
    }
}

#[test]
fn first_order_hold_matches_the_ramp_closed_form() {
    let p = two_mass();
    let cf = TwoMassClosedForm::new(&p);
    let w = cf.omega();
    let rate = 1.0e6; // dQ1/dt [N·m/s]
    let f1 = cf.i_p * rate / cf.j_a; // ë + ω² e = f1 t
    for h in [1e-3f64, 1e-2, 0.1] {
        let mut sim = Drivetrain::new(p).unwrap();
        sim.set_input_slopes(rate, 0.0).unwrap();
        let steps = (1.0 / h).round() as usize;
        for i in 1..=steps {
            sim.step(h).unwrap();
            let t = i as f64 * h;
            let e = f1 / (w * w) * (t - (w * t).sin() / w);
            let expected = cf.k_s * e;
            let scale = cf.k_s * f1 / (w * w) * 1.0;
            assert!(
                rel_err(sim.output(Output::M), expected, scale) < 1e-9,
                "h = {h}, t = {t}"
            );
            assert!(rel_err(sim.inputs()[0], rate * t, rate * t) < 1e-12);
        }
    }
}

#[test]
fn exact_steps_do_not_depend_on_step_size() {
    let p = Parameters::default();
    let run = |h: f64, steps: usize| {
        let mut sim = Drivetrain::new(p).unwrap();
        sim.set_inputs(768.7e3, RATED_Q2).unwrap();
        for _ in 0..steps {
            sim.step(h).unwrap();
        }
        sim.outputs()
    };
    let fine = run(1e-4, 5000);
    let coarse = run(0.05, 10);
    for (a, b) in fine.as_array().iter().zip(coarse.as_array()) {
        assert!((a - b).abs() <= 1e-7 * a.abs().max(1e-6), "{a} vs {b}");
    }
}

#[test]
fn rk4_agrees_with_exact_at_small_steps() {
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        let exact = Parameters {
            model,
            ..Parameters::default()
        };
        let rk4 = Parameters {
            solver: SolverKind::Rk4,
            ..exact
        };
        let mut a = Drivetrain::new(exact).unwrap();
        let mut b = Drivetrain::new(rk4).unwrap();
        for sim in [&mut a, &mut b] {
            sim.set_inputs(768.7e3, RATED_Q2).unwrap();
        }
        let m_scale = 768.7e3 / 5.2;
        for _ in 0..1000 {
            a.step(1e-4).unwrap();
            b.step(1e-4).unwrap();
            assert!(rel_err(a.output(Output::M), b.output(Output::M), m_scale) < 1e-6);
        }
    }
}

#[test]
fn exact_stays_bounded_where_one_rk4_step_would_diverge() {
    let p = Parameters::default();
    let mut sim = Drivetrain::new(p).unwrap();
    let h = 0.1;
    // A single RK4 step on the fastest mode: amplification |1 + z + z²/2 + z³/6 + z⁴/24|, z = iωh.
    let wh = 2.0 * PI * sim.natural_frequencies_hz()[7] * h;
    let re = 1.0 - wh.powi(2) / 2.0 + wh.powi(4) / 24.0;
    let im = wh - wh.powi(3) / 6.0;
    assert!(
        (re * re + im * im).sqrt() > 1e10,
        "one RK4 step per 0.1 s must blow up"
    );
    assert!(
        sim.rk4_substeps(h) as f64 >= wh / 2.83,
        "RK4 sub-steps inside the stability region"
    );
    sim.set_inputs(768.7e3, RATED_Q2).unwrap();
    let m_ss = 768.7e3 / (1.0 + 111.0 / 23.0); // static sun torque of Q1
    for _ in 0..1000 {
        sim.step(h).unwrap();
        // 1 − cos bounds every modal response of a step load by twice its static value.
        assert!(
            sim.output(Output::M).abs() < 3.0 * m_ss,
            "M = {}",
            sim.output(Output::M)
        );
    }
    let mut rk = Drivetrain::new(Parameters {
        solver: SolverKind::Rk4,
        ..p
    })
    .unwrap();
    rk.set_inputs(768.7e3, RATED_Q2).unwrap();
    for _ in 0..20 {
        rk.step(h).unwrap();
        assert!(rk.output(Output::M).abs() < 3.0 * m_ss);
    }
}

#[test]
fn outputs_do_not_depend_on_the_rotor_angle() {
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        let p = Parameters {
            model,
            omega_rotor_start: 1.95,
            ..Parameters::default()
        };
        let mut a = Drivetrain::new(p).unwrap();
        let mut b = Drivetrain::new(p).unwrap();
        b.reset_state(1e6);
        for sim in [&mut a, &mut b] {
            sim.set_inputs(768.7e3, RATED_Q2 * 1.1).unwrap();
        }
        for _ in 0..3000 {
            a.step(1e-3).unwrap();
            b.step(1e-3).unwrap();
        }
        for (x, y) in a.outputs().as_array().iter().zip(b.outputs().as_array()) {
            assert!((x - y).abs() <= 1e-12 * x.abs(), "{model:?}: {x} vs {y}");
        }
        assert!(rel_err(b.theta_rotor() - a.theta_rotor(), 1e6, 1e6) < 1e-12);
    }
}

#[test]
fn output_rate_matches_a_central_difference() {
    let p = Parameters {
        beta: 1e-5,
        ..Parameters::default()
    };
    let mut sim = Drivetrain::new(p).unwrap();
    sim.set_inputs(768.7e3, RATED_Q2).unwrap();
    sim.set_input_slopes(1e5, 0.0).unwrap();
    for _ in 0..37 {
        sim.step(1e-3).unwrap();
    }
    let eps = 1e-7;
    for which in [
        Output::Delta,
        Output::M,
        Output::OmegaRotor,
        Output::OmegaGen,
    ] {
        let mut plus = sim.clone();
        plus.step(eps).unwrap();
        let rate = sim.output_rate(which);
        let fd = (plus.output(which) - sim.output(which)) / eps;
        let scale = rate.abs().max(1e-3);
        assert!(
            (rate - fd).abs() < 1e-3 * scale,
            "{which:?}: {rate} vs {fd}"
        );
    }
}

#[test]
fn shaft_stiffness_eq2_is_eq1_of_two_segments() {
    let g = SunShaftGeometry::default();
    let seg = |outer, length| HollowSegment {
        outer_diameter: outer,
        inner_diameter: g.d,
        length,
    };
    let eq1 = stepped_shaft_stiffness(g.shear_modulus, &[seg(g.d1, g.l1), seg(g.d2, g.l2)]);
    let eq2 = sun_shaft_stiffness(&g);
    assert!(rel_err(eq1, eq2, eq2) < 1e-14);
    // A solid shaft of 0.1 m, 1 m, G = 80 GPa: k = G π d⁴ / 32 = 785 398 N·m/rad.
    let solid = hollow_segment_stiffness(
        80e9,
        &HollowSegment {
            outer_diameter: 0.1,
            inner_diameter: 0.0,
            length: 1.0,
        },
    );
    assert!(rel_err(solid, 80e9 * PI * 1e-4 / 32.0, solid) < 1e-15);
    // The short stub of model.md reaches about 1e9 N·m/rad.
    assert!((0.9e9..1.1e9).contains(&eq2), "{eq2}");
    let p = Parameters {
        sun_shaft_geometry: Some(g),
        ..Parameters::default()
    };
    assert_eq!(
        Drivetrain::new(p).unwrap().chain().sun_shaft_stiffness(),
        eq2
    );
}

#[test]
fn every_invalid_parameter_is_named() {
    let d = Parameters::default();
    let cases: Vec<(Parameters, &str)> = vec![
        (Parameters { j_rotor: -1.0, ..d }, "J_rotor"),
        (
            Parameters {
                j_carrier: 0.0,
                ..d
            },
            "J_carrier",
        ),
        (
            Parameters {
                j_planet: f64::NAN,
                ..d
            },
            "J_planet",
        ),
        (
            Parameters {
                j_sun: f64::INFINITY,
                ..d
            },
            "J_sun",
        ),
        (Parameters { j_4: -2.0, ..d }, "J_4"),
        (Parameters { j_int: 0.0, ..d }, "J_int"),
        (Parameters { j_5p: -0.1, ..d }, "J_5p"),
        (Parameters { j_gen: 0.0, ..d }, "J_gen"),
        (
            Parameters {
                m_planet: -3.0,
                ..d
            },
            "m_planet",
        ),
        (Parameters { k_lss: 0.0, ..d }, "k_lss"),
        (Parameters { k_s: -1.0, ..d }, "k_s"),
        (
            Parameters {
                k_hss: f64::NEG_INFINITY,
                ..d
            },
            "k_hss",
        ),
        (Parameters { k_sp: 0.0, ..d }, "k_sp"),
        (Parameters { k_rp: 0.0, ..d }, "k_rp"),
        (Parameters { k_4: 0.0, ..d }, "k_4"),
        (Parameters { k_5: 0.0, ..d }, "k_5"),
        (
            Parameters {
                m_planetary: 0.0,
                ..d
            },
            "m_planetary",
        ),
        (Parameters { m_4: -0.01, ..d }, "m_4"),
        (Parameters { m_5: 0.0, ..d }, "m_5"),
        (Parameters { z_planet: 0, ..d }, "z_planet"),
        (Parameters { z_sun: 0, ..d }, "z_sun"),
        (Parameters { z_4: 0, ..d }, "z_4"),
        (Parameters { z_4p: -1, ..d }, "z_4p"),
        (Parameters { z_5: 0, ..d }, "z_5"),
        (Parameters { z_5p: 0, ..d }, "z_5p"),
        (Parameters { z_ring: 43, ..d }, "z_ring"),
        (Parameters { n_planets: 0, ..d }, "n_planets"),
        (Parameters { beta: -1e-3, ..d }, "beta"),
        (
            Parameters {
                beta: f64::NAN,
                ..d
            },
            "beta",
        ),
        (
            Parameters {
                omega_rotor_start: f64::NAN,
                ..d
            },
            "omega_rotor_start",
        ),
        (
            Parameters {
                sun_shaft_geometry: Some(SunShaftGeometry {
                    d1: 0.05,
                    ..SunShaftGeometry::default()
                }),
                ..d
            },
            "D1",
        ),
        (
            Parameters {
                sun_shaft_geometry: Some(SunShaftGeometry {
                    l2: 0.0,
                    ..SunShaftGeometry::default()
                }),
                ..d
            },
            "l2",
        ),
    ];
    for (p, name) in cases {
        let err = p.validate().expect_err(name);
        assert_eq!(err.name, name, "{err}");
        assert!(err.to_string().starts_with(name), "{err}");
        assert!(Drivetrain::new(p).is_err());
    }
    assert!(gearbox::ModelKind::from_code(3)
        .unwrap_err()
        .to_string()
        .contains("model"));
    assert!(gearbox::SolverKind::from_code(0)
        .unwrap_err()
        .to_string()
        .contains("solver"));
    let mut sim = Drivetrain::new(d).unwrap();
    assert!(sim
        .set_inputs(f64::NAN, 0.0)
        .unwrap_err()
        .to_string()
        .contains("Q1"));
    assert!(sim
        .set_inputs(0.0, f64::INFINITY)
        .unwrap_err()
        .to_string()
        .contains("Q2"));
    assert!(sim.step(0.0).is_err() && sim.step(f64::NAN).is_err() && sim.step(-1.0).is_err());
    assert_eq!(sim.time(), 0.0);
}

#[test]
fn extreme_parameters_and_steps_are_refused_not_hung() {
    // Valid one by one, but the chain they make is beyond double precision: refused when built.
    let d = Parameters::default();
    for p in [
        Parameters { j_5p: 1e-300, ..d },
        Parameters { k_hss: 1e300, ..d },
        Parameters {
            j_rotor: 1e300,
            j_gen: 1e-300,
            ..d
        },
    ] {
        let err = Drivetrain::new(p).expect_err("an unresolvable chain");
        assert!(!err.to_string().is_empty());
    }
    // Steps longer than the solver takes are refused with the state unchanged.
    for solver in [SolverKind::Exact, SolverKind::Rk4] {
        let mut sim = Drivetrain::new(Parameters { solver, ..d }).unwrap();
        sim.set_inputs(768.7e3, RATED_Q2).unwrap();
        sim.step(1e-3).unwrap();
        let before = sim.state();
        let err = sim.step(1e300).unwrap_err();
        assert!(matches!(err, gearbox::Error::StepTooLong { .. }), "{err}");
        assert_eq!(sim.state(), before);
        assert_eq!(sim.time(), 1e-3);
    }
    // Heavy damping makes the system matrix large: the exact step refuses what it cannot
    // resolve instead of squaring without end, and takes what it can.
    let mut sim = Drivetrain::new(Parameters { beta: 1e10, ..d }).unwrap();
    assert!(matches!(
        sim.step(1e-3),
        Err(gearbox::Error::StepTooLong { .. })
    ));
    let mut sim = Drivetrain::new(Parameters { beta: 1e-2, ..d }).unwrap();
    sim.set_inputs(768.7e3, RATED_Q2).unwrap();
    sim.step(1e-3).unwrap();
    // A ramp that leaves the input range within the step is refused too, and so are inputs
    // beyond it (they could make outputs overflow).
    let mut sim = Drivetrain::new(d).unwrap();
    sim.set_input_slopes(1e12, 0.0).unwrap();
    let err = sim.step(10.0).unwrap_err();
    assert!(matches!(err, gearbox::Error::OutOfRange { .. }), "{err}");
    assert_eq!(sim.inputs(), [0.0, 0.0]);
    assert!(sim.set_inputs(1e13, 0.0).is_err() && sim.set_input_slopes(0.0, -1e13).is_err());
}
