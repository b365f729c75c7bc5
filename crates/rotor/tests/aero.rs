//! Physics of the blade-element rotor; every expected value is derived here, not copied.

use std::f64::consts::PI;

use rotor::aero::{
    element_torque, Inflow, RotorParameters, RATED_OMEGA, RATED_TORQUE, RATED_WIND_SPEED,
};

fn rated() -> Inflow {
    Inflow {
        v: RATED_WIND_SPEED,
        omega: RATED_OMEGA,
        pitch: 0.0,
    }
}

/// The gearbox ratio (1 + 111/23)(99/23)(104/27).
fn gearbox_ratio() -> f64 {
    (1.0 + 111.0 / 23.0) * (99.0 / 23.0) * (104.0 / 27.0)
}

#[test]
fn rated_torque_target_is_gearbox_rated_torque() {
    // Q2 = P/omega at 1.5 MW and 1800 rpm, Q1 = N Q2.
    let q2 = 1.5e6 / (1800.0 * 2.0 * PI / 60.0);
    assert!((gearbox_ratio() - 96.5948).abs() < 1e-4);
    assert!((RATED_TORQUE / (gearbox_ratio() * q2) - 1.0).abs() < 1e-4);
}

#[test]
fn rated_point_within_three_percent_with_induction() {
    let p = RotorParameters::default();
    assert!(p.induction);
    let l = p.loads(&rated()).unwrap();
    assert!(l.converged, "BEM must converge at the rated point");
    let rel = l.torque / 770e3 - 1.0;
    assert!(
        rel.abs() < 0.03,
        "Q1 = {} N.m is {:.2} % off 770 kN.m",
        l.torque,
        100.0 * rel
    );
    let rel = l.torque / RATED_TORQUE - 1.0;
    assert!(
        rel.abs() < 0.03,
        "Q1 = {} N.m is {:.2} % off the gearbox rating",
        l.torque,
        100.0 * rel
    );
    // Power coefficient of a plausible modern rotor, below the Betz limit 16/27.
    let cp = l.power / (0.5 * p.rho * PI * p.radius * p.radius * RATED_WIND_SPEED.powi(3));
    assert!(cp > 0.3 && cp < 16.0 / 27.0, "Cp = {cp}");
}

#[test]
fn power_is_torque_times_speed_and_tsr() {
    let p = RotorParameters::default();
    for (v, omega) in [(6.0, 1.0), (11.5, 1.95), (15.0, 2.2)] {
        let l = p
            .loads(&Inflow {
                v,
                omega,
                pitch: 0.05,
            })
            .unwrap();
        assert!((l.power - l.torque * omega).abs() <= 1e-9 * l.power.abs());
        assert!((l.tsr - omega * p.radius / v).abs() < 1e-12);
    }
}

#[test]
fn element_sum_converges_with_the_number_of_elements() {
    let mut p = RotorParameters::default();
    let q = |p: &RotorParameters, n| {
        RotorParameters {
            n_elements: n,
            ..*p
        }
        .loads(&rated())
        .unwrap()
        .torque
    };
    let reference = q(&p, 4000);
    let mut last_err = f64::INFINITY;
    for n in [10, 40, 160, 640] {
        let err = (q(&p, n) - reference).abs();
        assert!(
            err < last_err,
            "error {err} at n = {n} did not decrease from {last_err}"
        );
        last_err = err;
    }
    assert!(last_err / reference < 1e-3);
    // The default resolution is within 0.5 % of the converged sum.
    assert!((q(&p, p.n_elements) / reference - 1.0).abs() < 5e-3);
    // Without induction too.
    p.induction = false;
    let reference = q(&p, 4000);
    assert!((q(&p, 640) / reference - 1.0).abs() < 1e-4);
}

#[test]
fn zero_wind_gives_drag_torque() {
    for induction in [false, true] {
        let p = RotorParameters {
            induction,
            ..Default::default()
        };
        let l = p
            .loads(&Inflow {
                v: 0.0,
                omega: 1.5,
                pitch: 0.0,
            })
            .unwrap();
        assert!(
            l.torque < 0.0,
            "spinning in still air must be braked by drag: {}",
            l.torque
        );
        assert_eq!(l.tsr, 0.0);
        let still = p
            .loads(&Inflow {
                v: 0.0,
                omega: 0.0,
                pitch: 0.0,
            })
            .unwrap();
        assert_eq!(still.torque, 0.0);
        assert_eq!(still.thrust, 0.0);
    }
}

#[test]
fn single_element_without_induction_matches_eq_9_by_hand() {
    let p = RotorParameters {
        n_elements: 1,
        induction: false,
        hub_radius: 30.0,
        ..Default::default()
    };
    let (v, omega, pitch): (f64, f64, f64) = (10.0, 1.8, 0.02);
    // One element: midpoint r = 34.25 m, width 8.5 m.
    let r: f64 = 34.25;
    let dr = 8.5;
    let phi = (v / (omega * r)).atan();
    let w2 = v * v * (1.0 + 1.0 / phi.tan().powi(2));
    let twist = 2.0 / 3.0 * (p.radius / (p.tsr_design * r)).atan() - p.alpha_design;
    let alpha = phi - twist - pitch;
    assert!(alpha.abs() < p.polar.alpha_stall);
    let cl = 2.0 * PI * alpha;
    let cd = p.polar.cd0 + p.polar.k_drag * alpha * alpha;
    let chord = p.chord_scale * (p.chord_root + (p.chord_tip - p.chord_root) * (r - 30.0) / 8.5);
    let dq = 0.5 * p.rho * w2 * chord * (cl * phi.sin() - cd * phi.cos()) * r * dr;
    let expected = 3.0 * dq;
    let got = p.loads(&Inflow { v, omega, pitch }).unwrap().torque;
    assert!((got / expected - 1.0).abs() < 1e-12, "{got} vs {expected}");
    assert!((element_torque(p.rho, w2, chord, cl, cd, phi, r, dr) - dq).abs() < 1e-9 * dq.abs());
}

#[test]
fn bem_converges_over_the_operating_range() {
    let p = RotorParameters::default();
    for v in [4.0, 6.0, 8.0, 10.0, 11.5, 14.0] {
        for omega in [1.0, 1.5, 1.95] {
            let l = p
                .loads(&Inflow {
                    v,
                    omega,
                    pitch: 0.0,
                })
                .unwrap();
            assert!(l.converged, "v = {v}, omega = {omega}: not converged");
            assert!(l.iterations_max > 0 && l.iterations_max < 500);
        }
    }
    for e in p.elements(&rated()).unwrap() {
        assert!(
            e.converged && (0.0..0.5).contains(&e.a),
            "r = {}: a = {}",
            e.r,
            e.a
        );
    }
}

#[test]
fn iteration_cap_is_reported_as_not_converged() {
    let p = RotorParameters {
        bem_max_iterations: 2,
        ..Default::default()
    };
    let l = p.loads(&rated()).unwrap();
    assert!(!l.converged);
    assert_eq!(l.iterations_max, 2);
    assert!(l.torque.is_finite());
}

#[test]
fn induction_lowers_the_torque_at_rated() {
    let with = RotorParameters::default().loads(&rated()).unwrap();
    let without = RotorParameters {
        induction: false,
        ..Default::default()
    }
    .loads(&rated())
    .unwrap();
    assert!(without.torque > with.torque);
    assert_eq!(without.iterations_max, 0);
}

#[test]
fn pitching_to_feather_reduces_torque_at_rated() {
    let p = RotorParameters::default();
    let q0 = p.loads(&rated()).unwrap().torque;
    let q1 = p
        .loads(&Inflow {
            pitch: 0.1,
            ..rated()
        })
        .unwrap()
        .torque;
    assert!(q1 < q0);
}

#[test]
fn invalid_parameters_and_inputs_are_named() {
    let p = RotorParameters {
        hub_radius: 40.0,
        ..Default::default()
    };
    let e = p.loads(&rated()).unwrap_err();
    assert_eq!(e.name, "hub_radius");
    assert!(e.to_string().contains("must be < radius"), "{e}");
    let e = RotorParameters::default()
        .loads(&Inflow { v: -1.0, ..rated() })
        .unwrap_err();
    assert_eq!(e.name, "v");
    let e = RotorParameters::default()
        .loads(&Inflow {
            omega: f64::NAN,
            ..rated()
        })
        .unwrap_err();
    assert_eq!(e.name, "omega");
}

/// Steady operation below rated wind with the variable-speed generator law through the
/// gearbox: the rotor speed where `Q1(ω) = N Q2_law(N ω)`, found by bisection, is a stable
/// equilibrium (`dQ1/dω < N² dQ2/dω_gen`).
#[test]
fn below_rated_equilibrium_with_variable_speed_generator_is_stable() {
    use generator::torque::{GeneratorParameters, Mode};
    let n = gearbox_ratio();
    let rotor = RotorParameters::default();
    let gen = GeneratorParameters {
        mode: Mode::VariableSpeed,
        ..Default::default()
    };
    let v = 8.0;
    let q1 = |w: f64| {
        rotor
            .loads(&Inflow {
                v,
                omega: w,
                pitch: 0.0,
            })
            .unwrap()
            .torque
    };
    let residual = |w: f64| q1(w) - n * gen.law(n * w);
    // Bracket above the low-speed stall region (where a second, unstable crossing exists).
    let (mut lo, mut hi) = (1.0, 1.9);
    assert!(residual(lo) > 0.0 && residual(hi) < 0.0, "no bracket");
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let w = 0.5 * (lo + hi);
    assert!(residual(w).abs() < 1.0, "residual {} N.m", residual(w));
    // Below rated: generator speed below 1800 rpm, power below 1.5 MW.
    assert!(n * w < gen.omega_rated());
    assert!(q1(w) * w < 1.5e6);
    let d = 1e-4;
    let dq1 = (q1(w + d) - q1(w - d)) / (2.0 * d);
    let dq2 = (gen.law(n * (w + d)) - gen.law(n * (w - d))) / (2.0 * n * d);
    assert!((dq2 - gen.law_slope(n * w)).abs() < 1e-6 * dq2.abs());
    assert!(
        dq1 < n * n * dq2,
        "unstable: dQ1/domega = {dq1}, N^2 dQ2/domega_gen = {}",
        n * n * dq2
    );
    // The tip-speed ratio settles near the twist's design value region.
    let tsr = w * rotor.radius / v;
    assert!(tsr > 5.0 && tsr < 10.0, "tsr = {tsr}");
}

/// The classical BEM equations an element solution must satisfy (Hansen, *Aerodynamics of Wind
/// Turbines*, ch. 6, with Prandtl's F): the flow angle from the induced velocities, and the
/// axial and tangential momentum balances, in the momentum region (a ≤ 0.4).
fn assert_momentum_balance(p: &RotorParameters, inflow: &Inflow, e: &rotor::aero::ElementSolution) {
    let b = f64::from(p.blades);
    let sigma = b * p.chord(e.r) / (2.0 * PI * e.r);
    let (s, c) = e.phi.sin_cos();
    let f_tip = 2.0 / PI * (-b * (p.radius - e.r) / (2.0 * e.r * s.abs())).exp().acos();
    let cn = e.cl * c + e.cd * s;
    let ct = e.cl * s - e.cd * c;
    let flow = (inflow.v * (1.0 - e.a)).atan2(inflow.omega * e.r * (1.0 + e.a_prime));
    // φ is within bem_tolerance of the root, where flow = φ; a and a' are taken at φ, so the
    // flow angle they give moves with φ too (at most a few times as fast on this rotor).
    assert!(
        (flow - e.phi).abs() < 4.0 * p.bem_tolerance,
        "r = {}: phi {} vs {}",
        e.r,
        e.phi,
        flow
    );
    assert!(
        e.a <= 0.4,
        "r = {}: a = {} outside the momentum region",
        e.r,
        e.a
    );
    // a / (1 − a) = σ c_n / (4 F sin² φ),   a' / (1 + a') = σ c_t / (4 F sin φ cos φ)
    let axial = sigma * cn / (4.0 * f_tip * s * s);
    assert!(
        (e.a / (1.0 - e.a) - axial).abs() < 1e-6 * (1.0 + axial.abs()),
        "r = {}",
        e.r
    );
    let tangential = sigma * ct / (4.0 * f_tip * s * c);
    assert!(
        (e.a_prime / (1.0 + e.a_prime) - tangential).abs() < 1e-6 * (1.0 + tangential.abs()),
        "r = {}",
        e.r
    );
    let alpha = e.phi - p.twist(e.r) - inflow.pitch;
    assert!((e.alpha - alpha).abs() < 1e-12);
}

#[test]
fn bem_solution_satisfies_the_momentum_equations_at_rated() {
    let p = RotorParameters::default();
    let inflow = rated();
    for e in p.elements(&inflow).unwrap() {
        assert!(e.converged);
        assert_momentum_balance(&p, &inflow, &e);
    }
}

/// High pitch, low wind, high speed: the relaxed fixed-point iteration used to settle on a
/// zero-flow state (a → 1, a' → −1) there and report it as converged. Ning's method finds the
/// real solution: the blade works as a propeller (negative torque and thrust), far from the
/// zero-flow state (a < 0.2, a' > -0.5) and with the momentum balance met at every element.
#[test]
fn former_false_solutions_are_propeller_states_that_satisfy_momentum() {
    let p = RotorParameters::default();
    for (v, omega, pitch_deg) in [(4.0, 2.3, 15.0), (5.0, 1.95, 15.0), (4.0, 1.95, 10.0)] {
        let inflow = Inflow {
            v,
            omega,
            pitch: f64::to_radians(pitch_deg),
        };
        let l = p.loads(&inflow).unwrap();
        assert!(
            l.converged && l.torque < 0.0 && l.thrust < 0.0,
            "{inflow:?}: {l:?}"
        );
        for e in p.elements(&inflow).unwrap() {
            assert!(
                e.a < 0.2 && e.a_prime > -0.5,
                "{inflow:?}, r = {}: a = {}, a' = {}",
                e.r,
                e.a,
                e.a_prime
            );
            assert_momentum_balance(&p, &inflow, &e);
        }
    }
}

#[test]
fn buhl_correction_joins_momentum_theory_and_matches_buhls_thrust_curve() {
    use rotor::aero::axial_induction_momentum;
    for f in [1.0, 0.8, 0.5] {
        // Continuous at kappa = 2/3, where momentum theory gives a = 0.4.
        let below = axial_induction_momentum(2.0 / 3.0, f);
        let above = axial_induction_momentum(2.0 / 3.0 + 1e-9, f);
        assert!((below - 0.4).abs() < 1e-12);
        assert!((above - below).abs() < 1e-6, "F = {f}: {below} vs {above}");
        // Beyond it the local thrust coefficient C_T = 4 F kappa (1 - a)^2 follows Buhl's
        // curve C_T = 8/9 + (4F - 40/9) a + (50/9 - 4F) a^2.
        for kappa in [1.0, 2.0, 5.0, 20.0] {
            let a = axial_induction_momentum(kappa, f);
            let ct = 4.0 * f * kappa * (1.0 - a).powi(2);
            let buhl = 8.0 / 9.0 + (4.0 * f - 40.0 / 9.0) * a + (50.0 / 9.0 - 4.0 * f) * a * a;
            assert!(
                (ct - buhl).abs() < 1e-9,
                "F = {f}, kappa = {kappa}: {ct} vs {buhl}"
            );
            assert!(a > 0.4 && a < 1.0);
        }
    }
}

#[test]
fn hub_loss_factor_and_its_effect() {
    use rotor::aero::{prandtl_hub_loss, prandtl_tip_loss};
    // F = (2/pi) acos(exp(-B (r - R_hub) / (2 R_hub |sin phi|))): 0 at the hub, -> 1 outboard.
    assert_eq!(prandtl_hub_loss(3.0, 1.5, 1.5, 0.5), 0.0);
    assert!(prandtl_hub_loss(3.0, 1.5, 10.0, 0.5) > 0.999_999);
    let x: f64 = 3.0 * (2.0 - 1.5) / (2.0 * 1.5 * 0.3_f64.sin());
    assert!((prandtl_hub_loss(3.0, 1.5, 2.0, 0.3) - 2.0 / PI * (-x).exp().acos()).abs() < 1e-15);
    assert_eq!(prandtl_hub_loss(3.0, 0.0, 2.0, 0.3), 1.0);
    // The tip factor is symmetric in phi (|sin phi|, as Ning writes it).
    assert_eq!(
        prandtl_tip_loss(3.0, 38.5, 30.0, -0.2),
        prandtl_tip_loss(3.0, 38.5, 30.0, 0.2)
    );
    // Hub loss reduces the load of the root elements only.
    let with = RotorParameters {
        hub_loss: true,
        ..Default::default()
    };
    let plain = RotorParameters::default().elements(&rated()).unwrap();
    let hub = with.elements(&rated()).unwrap();
    assert!(hub[0].torque < plain[0].torque);
    let last = plain.len() - 1;
    assert!((hub[last].torque / plain[last].torque - 1.0).abs() < 1e-6);
}

#[test]
fn neighbour_hints_do_not_change_the_solution() {
    // `elements` narrows each bracket with the previous elements' solutions; `solve_element`
    // solves each element alone from Ning's brackets. Both find the same root to bem_tolerance.
    let p = RotorParameters::default();
    for inflow in [
        rated(),
        Inflow {
            v: 18.0,
            omega: 1.95,
            pitch: 0.26,
        },
        Inflow {
            v: 4.0,
            omega: 2.3,
            pitch: 0.26,
        },
    ] {
        for (i, e) in p.elements(&inflow).unwrap().iter().enumerate() {
            let alone = p.solve_element(i as i32, &inflow);
            assert!(
                (alone.phi - e.phi).abs() < 2.0 * p.bem_tolerance,
                "{inflow:?}, {i}"
            );
            assert!((alone.torque - e.torque).abs() < 1e-5 * (1.0 + e.torque.abs()));
        }
    }
}

#[test]
fn residual_evaluations_stay_few_over_the_operating_range() {
    // CCBlade takes 12-20 residual evaluations per element on this rotor.
    let p = RotorParameters::default();
    for v in [4.0, 8.0, 11.5, 18.0, 25.0] {
        for omega in [0.8, 1.95, 2.3] {
            for pitch_deg in [0.0, 10.0, 25.0] {
                let l = p
                    .loads(&Inflow {
                        v,
                        omega,
                        pitch: f64::to_radians(pitch_deg),
                    })
                    .unwrap();
                assert!(l.converged, "v {v}, omega {omega}, pitch {pitch_deg}");
                let mean = f64::from(l.iterations_total) / f64::from(p.n_elements);
                assert!(
                    mean < 12.0 && l.iterations_max <= 40,
                    "v {v}, omega {omega}, pitch {pitch_deg}: {mean}, {}",
                    l.iterations_max
                );
            }
        }
    }
}

/// The operating range of the tests: below rated, rated, above rated, high pitch.
fn operating_grid() -> Vec<Inflow> {
    let mut grid = vec![];
    for v in [4.0, 6.0, 8.0, 11.5, 14.0, 18.0, 25.0] {
        for omega in [0.8, 1.36, 1.95, 2.3] {
            for pitch_deg in [0.0, 5.0, 10.0, 15.0, 25.0] {
                grid.push(Inflow {
                    v,
                    omega,
                    pitch: f64::to_radians(pitch_deg),
                });
            }
        }
    }
    grid
}

/// `Σ_i |∂Q_i/∂φ_i|` (N·m/rad) and `Σ_i |∂T_i/∂φ_i|` (N/rad) at the solution, by central
/// differences of the element loads at a given φ (induction, polar and loss taken there).
fn load_sensitivity(rotor: &rotor::aero::Rotor, inflow: &Inflow) -> (f64, f64) {
    let h = 1e-7;
    let mut s = (0.0, 0.0);
    for (i, e) in rotor.elements(inflow).unwrap().iter().enumerate() {
        let up = rotor.element_at_phi(i, inflow, e.phi + h).unwrap();
        let down = rotor.element_at_phi(i, inflow, e.phi - h).unwrap();
        s.0 += ((up.torque - down.torque) / (2.0 * h)).abs();
        s.1 += ((up.thrust - down.thrust) / (2.0 * h)).abs();
    }
    s
}

#[test]
fn default_bem_tolerance_keeps_the_loads_within_one_percent_of_the_ccblade_criterion() {
    // Issue 10's criterion: Q1 and thrust within 0.5 % of rated torque (and thrust) of
    // CCBlade's. Each element's φ is bracketed to a width below bem_tolerance, so the loads
    // move by at most Σ |∂Q_i/∂φ| · bem_tolerance; that bound must stay below 1 % of the
    // criterion on the whole range, and the actual difference from a solve to 1e-13 rad below it.
    let p = RotorParameters::default();
    let rotor = rotor::aero::Rotor::new(p).unwrap();
    let tight = rotor::aero::Rotor::new(RotorParameters {
        bem_tolerance: 1e-13,
        ..p
    })
    .unwrap();
    let rated_thrust = p.loads(&rated()).unwrap().thrust;
    let (q_budget, t_budget) = (0.01 * 0.005 * RATED_TORQUE, 0.01 * 0.005 * rated_thrust);
    for inflow in operating_grid() {
        let (sq, st) = load_sensitivity(&rotor, &inflow);
        let (bound_q, bound_t) = (sq * p.bem_tolerance, st * p.bem_tolerance);
        assert!(bound_q < q_budget, "{inflow:?}: {bound_q} N.m");
        assert!(bound_t < t_budget, "{inflow:?}: {bound_t} N");
        let (a, b) = (rotor.loads(&inflow).unwrap(), tight.loads(&inflow).unwrap());
        assert!((a.torque - b.torque).abs() <= bound_q + 1e-9 * b.torque.abs());
        assert!((a.thrust - b.thrust).abs() <= bound_t + 1e-9 * b.thrust.abs());
    }
}

/// A co-simulation-like input sequence at h = 10 ms about `(v, ω, pitch)`.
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

#[test]
fn warm_start_finds_the_root_of_nings_bracket_to_the_tolerance_in_fewer_evaluations() {
    // Along a co-simulation-like sequence, every element's φ from the warm start is within
    // bem_tolerance of the root solved to 1e-13 rad from Ning's bracket alone (one root per
    // bracket on this rotor), and the warm start saves residual evaluations.
    let p = RotorParameters::default();
    let rotor = rotor::aero::Rotor::new(p).unwrap();
    let reference = RotorParameters {
        bem_tolerance: 1e-13,
        ..p
    };
    // Pitch moving (above rated) and held (below rated at fine pitch: the bracket ends and the
    // start are then kept from the previous evaluation at the same pitch, 3 evaluations fewer).
    for (v, omega, pitch_deg, held, most) in [
        (8.0, 1.36, 0.0, false, 5.6),
        (11.5, 1.95, 0.0, false, 5.6),
        (18.0, 1.95, 15.0, false, 5.6),
        (4.0, 2.3, 15.0, false, 5.6),
        (8.0, 1.36, 0.0, true, 2.6),
        (4.0, 2.3, 15.0, true, 2.6),
    ] {
        let mut warm = rotor::aero::WarmStart::new();
        let (mut warm_evals, mut cold_evals) = (0, 0);
        for k in 0..200 {
            let mut inflow = trajectory(v, omega, f64::to_radians(pitch_deg), k);
            if held {
                inflow.pitch = f64::to_radians(pitch_deg);
            }
            let elements = rotor.elements_warm(&inflow, &mut warm).unwrap();
            for (i, e) in elements.iter().enumerate() {
                assert!(e.converged);
                let alone = reference.solve_element(i as i32, &inflow);
                assert!(
                    (e.phi - alone.phi).abs() <= p.bem_tolerance,
                    "{inflow:?}, element {i}: {} vs {}",
                    e.phi,
                    alone.phi
                );
                assert_momentum_balance(&p, &inflow, e);
            }
            if k > 0 {
                warm_evals += elements.iter().map(|e| e.iterations).sum::<u32>();
                cold_evals += rotor.loads(&inflow).unwrap().iterations_total;
            }
        }
        // The warm pair closes the bracket in most elements: 5 evaluations (2 bracket ends), 2
        // at a held pitch.
        let per_element = f64::from(warm_evals) / f64::from(199 * p.n_elements);
        assert!(
            per_element < most,
            "{v}, held {held}: {per_element} evaluations per element"
        );
        assert!(warm_evals < cold_evals, "{v}: {warm_evals} vs {cold_evals}");
    }
}

#[test]
fn any_warm_start_gives_the_cold_root() {
    // Garbage warm starts (outside the bracket, NaN, zero or huge slopes, a wrong length) are
    // ignored or only cost evaluations: the root is that of Ning's bracket, to the tolerance.
    let p = RotorParameters::default();
    let rotor = rotor::aero::Rotor::new(p).unwrap();
    let n = p.n_elements as usize;
    let junk: Vec<Vec<Option<(f64, f64)>>> = vec![
        vec![Some((f64::NAN, 1.0)); n],
        vec![Some((0.3, 0.0)); n],
        vec![Some((1.2, 1e300)); n],
        vec![Some((-1.0, 1.0)); n],
        vec![Some((0.05, -1e-300)); n],
        vec![Some((0.7, 1.0)); 3],
        (0..n).map(|i| Some((1e-3 * i as f64, 1e3))).collect(),
    ];
    for inflow in [
        rated(),
        trajectory(18.0, 1.95, 0.26, 7),
        trajectory(4.0, 2.3, 0.26, 3),
    ] {
        let cold = rotor.elements(&inflow).unwrap();
        for values in &junk {
            // With junk residual values at the warm start's roots too (a corrupted FMU state at
            // the same pitch): they are checked against a fresh evaluation before any use.
            let roots: Vec<Vec<Option<[f64; 7]>>> = vec![
                vec![],
                vec![Some([0.5; 7]); values.len()],
                vec![Some([f64::NAN; 7]); values.len()],
                vec![Some([1.0, 0.0, -1e9, 1e9, 0.0, 3.0, -1.0]); values.len()],
            ];
            for r in &roots {
                let mut warm =
                    rotor::aero::WarmStart::from_values(values).with_roots(Some(inflow.pitch), r);
                let warm_elements = rotor.elements_warm(&inflow, &mut warm).unwrap();
                for (a, b) in warm_elements.iter().zip(&cold) {
                    assert!(a.converged);
                    assert!((a.phi - b.phi).abs() < 2.0 * p.bem_tolerance, "{values:?}");
                }
            }
        }
    }
}

#[test]
fn cheaper_forms_equal_the_textbook_ones() {
    use rotor::aero::{
        axial_induction_momentum, momentum_factor, ning_residual, ning_residual_from_kappa,
        prandtl_tip_loss,
    };
    // 1 / (1 − a) without forming a, across momentum theory, Buhl's region and g3 = 0.
    for f in [0.2, 0.5, 0.8, 1.0] {
        for k in 0..400 {
            let kappa = 0.01 * f64::from(k);
            let direct = 1.0 / (1.0 - axial_induction_momentum(kappa, f));
            let m = momentum_factor(kappa, f);
            assert!(
                (m / direct - 1.0).abs() < 1e-9,
                "F {f}, kappa {kappa}: {m} vs {direct}"
            );
            let (s, c) = (0.3f64.sin(), 0.3f64.cos());
            let a = axial_induction_momentum(kappa, f);
            let r1 = ning_residual(0.3, (s, c), kappa, 0.01, a, 5.0);
            let r2 = ning_residual_from_kappa(0.3, (s, c), kappa, 0.01, f, 0.2);
            assert!((r1 - r2).abs() < 1e-9 * (1.0 + r1.abs()), "{r1} vs {r2}");
        }
    }
    // Prandtl's factor with the series of asin on both sides of its switch (y = 2^-7).
    for k in 0..2000 {
        let r = 1.5 + 0.0185 * f64::from(k);
        for phi in [0.02, 0.1, 0.4, 1.2] {
            let x = 3.0 * (38.5 - r) / (2.0 * r * f64::sin(phi));
            let textbook = 2.0 / PI * (-x).exp().acos();
            let f = prandtl_tip_loss(3.0, 38.5, r, phi);
            assert!(
                (f - textbook).abs() < 4.0 * f64::EPSILON,
                "r {r}, phi {phi}: {f} vs {textbook}"
            );
        }
    }
}
