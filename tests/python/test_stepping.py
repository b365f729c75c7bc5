"""Variable communication steps, non-zero start time, status queries, FMU states across instances,
and consistency of the output derivatives with ramped inputs."""

import numpy as np
import pytest
from fmpy.fmi2 import fmi2LastSuccessfulTime

from closed_forms import TwoMass
from gearbox_importer import FMI2_ERROR, call_status

Q1, Q2 = 768.7e3, 7957.7


def test_variable_step_sizes_match_closed_form(slave_factory, start_values):
    """Five step sizes in turn (more than the four cached discretisations): M still follows
    M_ss (1 − cos ωt) at every communication point."""
    tm = TwoMass(start_values)
    s = slave_factory()
    s.init(model=1, Q1=Q1, Q2=Q2)
    hs = [1e-3, 2.5e-3, 4e-3, 7e-3, 1.1e-2]
    t = 0.0
    ts, ms = [], []
    for k in range(300):
        h = hs[k % len(hs)] if k % 11 else hs[(k // 11) % len(hs)]
        s.fmu.doStep(t, h)
        t += h
        ts.append(t)
        ms.append(s.real("M"))
    ref = tm.step_response(Q1, Q2, ts)
    err = np.max(np.abs(np.array(ms) - ref["M"])) / abs(ref["M_ss"])
    assert err < 1e-9, f"M deviates by {err:.3e} of M_ss with variable steps"


def test_nonzero_start_time(slave_factory, start_values):
    """The dynamics do not depend on the start time; doStep must start at startTime."""
    tm = TwoMass(start_values)
    s = slave_factory()
    t0 = 1234.5
    s.init(start_time=t0, model=1, Q1=Q1, Q2=Q2)
    saved = s.fmu.getFMUstate()
    n = len(s.messages)
    assert call_status(s.fmu.doStep, 0.0, 1e-3) == FMI2_ERROR
    assert any("currentCommunicationPoint" in m for _, _, m in s.messages[n:])
    s.resume(saved)  # the error ended the run (FMI 2.0 section 2.1.3); the restore resumes it
    t = t0
    for k in range(100):
        s.fmu.doStep(t0 + k * 1e-3, 1e-3)  # communication points as t0 + n h
        t = t0 + (k + 1) * 1e-3
    ref = tm.step_response(Q1, Q2, [0.1])
    assert s.real("M") == pytest.approx(ref["M"][0], rel=1e-9)
    assert s.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(t, abs=1e-9)


def test_fmu_state_of_another_instance_is_rejected(slave_factory):
    a = slave_factory(instance_name="a")
    b = slave_factory(instance_name="b")
    a.init()
    b.init()
    st = a.fmu.getFMUstate()
    own = b.fmu.getFMUstate()
    n = len(b.messages)
    assert call_status(b.fmu.setFMUstate, st) == FMI2_ERROR
    assert any(st_ == FMI2_ERROR for st_, _, _ in b.messages[n:])
    b.resume(own)  # the error ended the run (FMI 2.0 section 2.1.3); its own state resumes it
    b.fmu.doStep(0.0, 1e-3)


def test_output_derivatives_with_ramped_inputs(slave_factory, start_values, vr):
    """Two-mass with both inputs ramping: dδ_sync/dt = −i_2 i_3 (i_p Q1'/J_A + i_2 i_3 Q2'/J_B)/ω²
    (δ_sync follows the inputs quasi-statically), and dδ_vib/dt = dδ/dt − dδ_sync/dt."""
    tm = TwoMass(start_values)
    r1, r2 = 5e5, 3e3
    s = slave_factory()
    s.init(model=1, Q1=Q1, Q2=Q2)
    for k in range(50):
        s.fmu.setRealInputDerivatives([vr["Q1"], vr["Q2"]], [1, 1], [r1, r2])
        s.fmu.doStep(k * 1e-3, 1e-3)
    names = ["delta", "delta_sync", "delta_vib"]
    d = s.fmu.getRealOutputDerivatives([vr[n] for n in names], [1, 1, 1])
    g = tm.i_2 * tm.i_3
    expected_sync = -g * tm.forcing(r1, r2) / tm.omega**2
    assert d[1] == pytest.approx(expected_sync, rel=1e-9)
    assert d[2] == pytest.approx(d[0] - d[1], rel=1e-9, abs=1e-12 * abs(d[0]))


def test_step_size_independence_piecewise_constant_full_model(slave_factory):
    """Exact discretisation: for held inputs, 1 step of 50 ms = 50 steps of 1 ms (round-off)."""
    res = []
    for h, n in [(5e-2, 1), (1e-3, 50)]:
        s = slave_factory()
        s.init(model=2, Q1=Q1, Q2=Q2, omega_rotor_start=1.9)
        for k in range(n):
            s.fmu.doStep(k * h, h)
        res.append(np.array(list(s.outputs().values())))
    np.testing.assert_allclose(res[0], res[1], rtol=1e-7)


def test_preload_uses_inputs_set_in_initialization_mode(slave_factory, start_values):
    tm = TwoMass(start_values)
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.set(model=2, preload=True)
    s.fmu.enterInitializationMode()
    s.set(Q1=Q1, Q2=Q1 / tm.N)
    s.fmu.exitInitializationMode()
    assert s.real("M") == pytest.approx(Q1 / tm.i_p, rel=1e-12)
    for k in range(100):
        s.fmu.doStep(k * 1e-3, 1e-3)
    assert s.real("M") == pytest.approx(Q1 / tm.i_p, rel=1e-9)


@pytest.mark.parametrize("model", [1, 2])
def test_omega_rotor_start_spins_every_shaft_rigidly(slave_factory, start_values, model):
    """No load, omega_rotor_start = w: every shaft at its rigid speed, ω_gen = N w, no deflection,
    and it stays so (free rigid rotation)."""
    tm = TwoMass(start_values)
    w = 1.885  # 18 rpm
    s = slave_factory()
    s.init(model=model, omega_rotor_start=w)
    for k in range(500):
        s.fmu.doStep(k * 1e-3, 1e-3)
    y = s.outputs()
    assert y["omega_rotor"] == pytest.approx(w, rel=1e-12)
    assert y["omega_gen"] == pytest.approx(tm.N * w, rel=1e-12)
    assert abs(y["M"]) < 1e-6
    assert abs(y["delta"]) < 1e-15
