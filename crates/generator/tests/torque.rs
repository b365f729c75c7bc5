//! Generator torque laws and lag; every expected value is derived here from first principles.

use std::f64::consts::PI;

use generator::torque::{eq8_torque, lag_step, Generator, GeneratorParameters, Mode};

/// 1800 rpm in rad/s.
fn omega_rated() -> f64 {
    1800.0 / 60.0 * 2.0 * PI
}

#[test]
fn eq8_with_the_exact_constant_is_power_over_speed() {
    // P = T ω  ⇒  T = 1.5e6 W / (1800 · 2π/60 rad/s).
    let t = 1.5e6 / omega_rated();
    assert!((t - 7957.747).abs() < 1e-3);
    assert!((eq8_torque(1500.0, 1800.0) - t).abs() < 1e-9);
    let p = GeneratorParameters::default();
    assert_eq!(p.mode, Mode::RatedTorque);
    assert!((p.rated_torque() - t).abs() < 1e-9);
    for w in [0.0, 50.0, 188.0, 250.0] {
        assert_eq!(p.law(w), p.rated_torque(), "mode 1 is constant");
    }
}

#[test]
fn variable_speed_law_is_continuous_at_rated_speed() {
    let p = GeneratorParameters {
        mode: Mode::VariableSpeed,
        ..Default::default()
    };
    let wr = omega_rated();
    let t = 1.5e6 / wr;
    assert!((p.k_opt * wr * wr - t).abs() < 1e-9);
    let below = p.law(wr * (1.0 - 1e-9));
    let above = p.law(wr * (1.0 + 1e-9));
    assert!((below - t).abs() < 1e-4 && (above - t).abs() < 1e-4);
    // Quadratic below, constant power above.
    assert!((p.law(0.5 * wr) - 0.25 * t).abs() < 1e-9);
    assert!((p.law(1.1 * wr) * 1.1 * wr - 1.5e6).abs() < 1e-6);
    // Zero at and below a cut-in speed.
    let c = GeneratorParameters {
        omega_min: 50.0,
        ..p
    };
    assert_eq!(c.law(49.9), 0.0);
    assert!(c.law(50.0) > 0.0);
}

#[test]
fn cap_limits_the_variable_speed_law() {
    let p = GeneratorParameters {
        mode: Mode::VariableSpeed,
        q2_max: 5000.0,
        ..Default::default()
    };
    assert_eq!(p.law(omega_rated()), 5000.0);
    assert!((GeneratorParameters::default().q2_max - 1.2 * 1.5e6 / omega_rated()).abs() < 1e-9);
    // A large k_opt reaches the default cap below rated speed.
    let k = GeneratorParameters {
        mode: Mode::VariableSpeed,
        k_opt: 1.0,
        ..Default::default()
    };
    assert!((k.law(150.0) - k.q2_max).abs() < 1e-9);
}

#[test]
fn lag_matches_the_closed_form_exponential() {
    let params = GeneratorParameters {
        tau: 0.05,
        ..Default::default()
    };
    let target = params.rated_torque();
    let mut g = Generator::with_state(params, 0.0, 0.0).unwrap();
    let h = 1e-3;
    for k in 1..=200 {
        g.step(150.0, h);
        let t = k as f64 * h;
        // q(t) = T (1 − e^{−t/τ}) from q(0) = 0.
        let exact = target * (1.0 - (-t / 0.05).exp());
        assert!((g.torque(150.0) - exact).abs() < 1e-9 * target, "t = {t}");
    }
    // Independent of step size for a held law value.
    let one = lag_step(0.0, target, 0.05, 0.2);
    let mut many = 0.0;
    for _ in 0..1000 {
        many = lag_step(many, target, 0.05, 2e-4);
    }
    assert!((one - many).abs() < 1e-9 * target);
    assert_eq!(lag_step(3.0, 7.0, 0.0, 1.0), 7.0);
}

#[test]
fn power_is_torque_times_speed() {
    for mode in [Mode::RatedTorque, Mode::VariableSpeed] {
        for eff in [1.0, 0.95] {
            let p = GeneratorParameters {
                mode,
                efficiency: eff,
                ..Default::default()
            };
            let g = Generator::new(p, 100.0).unwrap();
            for w in [0.0, 120.0, omega_rated(), 200.0] {
                assert!(
                    (g.power(w) - eff * g.torque(w) * w).abs() < 1e-9 * (1.0 + g.power(w).abs())
                );
            }
        }
    }
    let rated = Generator::new(GeneratorParameters::default(), omega_rated()).unwrap();
    assert!((rated.power(omega_rated()) - 1.5e6).abs() < 1e-6);
}

#[test]
fn invalid_parameters_are_named() {
    let e = GeneratorParameters {
        tau: -1.0,
        ..Default::default()
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.name, "tau");
    let e = GeneratorParameters {
        n_rated: 0.0,
        ..Default::default()
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.name, "n_rated");
    assert!(Mode::from_code(4)
        .unwrap_err()
        .to_string()
        .contains("mode = 4"));
}

#[test]
fn torque_demand_mode_follows_the_demand_through_the_lag() {
    let params = GeneratorParameters {
        mode: Mode::TorqueDemand,
        tau: 0.1,
        ..Default::default()
    };
    // starts in equilibrium with the demand, whatever the speed
    let mut g = Generator::with_demand(params, 123.0, 5000.0).unwrap();
    assert_eq!(g.torque(123.0), 5000.0);
    g.set_demand(7000.0);
    let h = 0.01;
    for k in 1..=50 {
        g.step(150.0, h);
        let t = k as f64 * h;
        // q(t) = 7000 + (5000 - 7000) e^{-t/tau}, independent of the speed
        let exact = 7000.0 - 2000.0 * (-t / 0.1_f64).exp();
        assert!((g.torque(150.0) - exact).abs() < 1e-9 * 7000.0, "t = {t}");
    }
    // without lag the torque is the demand itself; the speed law plays no part
    let direct =
        Generator::with_demand(GeneratorParameters { tau: 0.0, ..params }, 1.0, 6543.0).unwrap();
    assert_eq!(direct.torque(1.0), 6543.0);
    assert_eq!(direct.torque(500.0), 6543.0);
    assert!(Mode::from_code(3).is_ok() && Mode::from_code(4).is_err());
}
