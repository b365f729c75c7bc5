"""Inputs: ramps through fmi2SetRealInputDerivatives (first-order hold, solved exactly) against the
closed form of the two-mass model, exact output derivatives, and direct feed-through after
fmi2SetReal."""

import numpy as np
import pytest

from closed_forms import TwoMass

R = 768.7e3  # ramp rate of Q1 [N.m/s]: rated torque after 1 s


@pytest.mark.parametrize("h", [1e-3, 1e-2, 0.1])
@pytest.mark.parametrize("mode", ["set-each-step", "set-once"])
def test_ramp_matches_first_order_hold_closed_form(slave_factory, start_values, vr, h, mode):
    """Q1 = r t, Q2 = 0 from rest: M = k_s (f1/ω²)(t − sin ωt/ω), f1 = i_p r/J_A, at any h;
    fmi2GetRealOutputDerivatives(M, 1) = k_s (f1/ω²)(1 − cos ωt)."""
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.set(model=1)
    if mode == "set-once":
        s.fmu.setRealInputDerivatives([vr["Q1"]], [1], [R])
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    n = int(round(2.0 / h))
    t = np.arange(1, n + 1) * h
    M, dM, Q1 = [], [], []
    for k in range(n):
        tk = k * h
        if mode == "set-each-step":
            s.fmu.setReal([vr["Q1"]], [R * tk])
            s.fmu.setRealInputDerivatives([vr["Q1"]], [1], [R])
        s.fmu.doStep(tk, h)
        M.append(s.real("M"))
        dM.append(s.fmu.getRealOutputDerivatives([vr["M"]], [1])[0])
        Q1.append(s.real("Q1"))
    M_ref, dM_ref = TwoMass(start_values).ramp_response(R, t)
    e = np.max(np.abs(np.array(M) - M_ref)) / np.max(np.abs(M_ref))
    assert e < 1e-9, f"M deviates by {e:.3e} of its range (h = {h})"
    ed = np.max(np.abs(np.array(dM) - dM_ref)) / np.max(np.abs(dM_ref))
    assert ed < 1e-9, f"dM/dt deviates by {ed:.3e} of its range (h = {h})"
    # the input itself ramps: after the step it is r (t + h)
    np.testing.assert_allclose(Q1, R * t, rtol=1e-12)


def test_ramp_independent_of_step_size(slave_factory, vr):
    """First-order hold is exact: one step of 0.1 s equals 100 steps of 1 ms to round-off."""
    out = {}
    for h in [1e-3, 0.1]:
        s = slave_factory()
        s.fmu.setupExperiment(startTime=0.0)
        s.set(model=2, Q1=1e5, Q2=500.0)
        s.fmu.setRealInputDerivatives([vr["Q1"], vr["Q2"]], [1, 1], [R, R / 100])
        s.fmu.enterInitializationMode()
        s.fmu.exitInitializationMode()
        n = int(round(0.5 / h))
        for k in range(n):
            s.fmu.doStep(k * h, h)
        out[h] = np.array(list(s.outputs().values()))
    scale = np.abs(out[0.1]) + 1e-300
    np.testing.assert_allclose(out[1e-3], out[0.1], rtol=1e-6, atol=0)
    assert np.all(scale > 0)


def test_set_real_resets_the_derivative(slave_factory, start_values, vr):
    """README: fmi2SetReal of an input resets its derivative to 0 (zero-order hold from then)."""
    s = slave_factory()
    s.init(model=1)
    s.fmu.setRealInputDerivatives([vr["Q1"]], [1], [R])
    s.fmu.setReal([vr["Q1"]], [1000.0])
    for k in range(10):
        s.fmu.doStep(k * 1e-3, 1e-3)
    assert s.real("Q1") == 1000.0
    ref = TwoMass(start_values).step_response(1000.0, 0.0, [0.01])
    assert s.real("M") == pytest.approx(ref["M"][0], rel=1e-9)


def test_output_derivatives_of_step_response(slave_factory, start_values, vr):
    """Zero-order hold: dM/dt = k_s (F/ω) sin ωt, dδ/dt = −i_2 i_3 (dM/dt)/k_s,
    dω_rotor/dt = (Q1 − i_p M)/J_A."""
    tm = TwoMass(start_values)
    q1, q2 = 768.7e3, 7957.7
    s = slave_factory()
    s.init(model=1, Q1=q1, Q2=q2)
    h = 1e-3
    F = tm.forcing(q1, q2)
    names = ["M", "delta", "omega_rotor"]
    for k in range(200):
        s.fmu.doStep(k * h, h)
        t = (k + 1) * h
        d = s.fmu.getRealOutputDerivatives([vr[n] for n in names], [1, 1, 1])
        dM = tm.k_s * F / tm.omega * np.sin(tm.omega * t)
        M = tm.k_s * F / tm.omega**2 * (1 - np.cos(tm.omega * t))
        scale = tm.k_s * F / tm.omega
        assert abs(d[0] - dM) < 1e-9 * scale
        assert abs(d[1] + tm.i_2 * tm.i_3 * dM / tm.k_s) < 1e-9 * tm.i_2 * tm.i_3 * scale / tm.k_s
        assert d[2] == pytest.approx((q1 - tm.i_p * M) / tm.J_A, rel=1e-8, abs=1e-9 * q1 / tm.J_A)


def test_direct_feedthrough_after_set_real(slave_factory, start_values, vr):
    """After fmi2SetReal of an input, alpha_sun, delta_sync and delta_vib reflect it at once;
    delta, M and the speeds (functions of the state only) do not change."""
    tm = TwoMass(start_values)
    s = slave_factory()
    s.init(model=1, Q1=768.7e3, Q2=7957.7)
    for k in range(37):
        s.fmu.doStep(k * 1e-3, 1e-3)
    before = s.outputs()
    q1, q2 = 2e5, -3000.0
    s.fmu.setReal([vr["Q1"], vr["Q2"]], [q1, q2])
    after = s.outputs()
    for name in ["delta", "M", "omega_rotor", "omega_gen"]:
        assert after[name] == before[name], name
    F = tm.forcing(q1, q2)
    assert after["delta_sync"] == pytest.approx(-tm.i_2 * tm.i_3 * F / tm.omega**2, rel=1e-12)
    assert after["delta_vib"] == after["delta"] - after["delta_sync"]
    assert after["alpha_sun"] == pytest.approx(tm.i_p * (q1 - tm.i_p * after["M"]) / tm.J_A, rel=1e-9)
    assert after["alpha_sun"] != before["alpha_sun"]


def test_outputs_in_initialization_mode_reflect_inputs(slave_factory, start_values, vr):
    """Outputs read in initialization mode describe the start under the inputs set so far
    (with preload: the static deflection)."""
    tm = TwoMass(start_values)
    q1 = 768.7e3
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.set(model=1, preload=True, Q1=q1, Q2=q1 / tm.N)
    s.fmu.enterInitializationMode()
    assert s.real("M") == pytest.approx(q1 / tm.i_p, rel=1e-12)
    s.fmu.exitInitializationMode()
    assert s.real("M") == pytest.approx(q1 / tm.i_p, rel=1e-12)
