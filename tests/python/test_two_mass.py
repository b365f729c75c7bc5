"""simulate_fmu against the closed form of the undamped two-mass model under a load step:
M(t) = M_ss (1 − cos ωt), ω² = k_s (i_p²/J_A + 1/J_B), M_ss = k_s F/ω²,
F = i_p Q1/J_A + i_2 i_3 Q2/J_B; δ = −i_2 i_3 M/k_s, δ_sync = −i_2 i_3 F/ω²."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from closed_forms import TwoMass

Q1 = 768.7e3  # rated rotor torque [N.m]
Q2 = 7957.7  # rated generator torque [N.m]


def run_step(fmu_path, q1, q2, stop_time=1.0, dt=1e-3, extra=None):
    inputs = np.array([(0.0, q1, q2)], dtype=[("time", "f8"), ("Q1", "f8"), ("Q2", "f8")])
    start = {"model": 1}
    start.update(extra or {})
    return simulate_fmu(
        str(fmu_path),
        stop_time=stop_time,
        output_interval=dt,
        input=inputs,
        start_values=start,
        output=["M", "delta", "delta_sync", "delta_vib", "alpha_sun", "omega_rotor", "omega_gen"],
    )


@pytest.mark.parametrize("q1,q2", [(Q1, Q2), (Q1, 0.0), (0.0, Q2), (Q1, -Q2)])
def test_step_load_matches_two_mass_closed_form(fmu_path, start_values, q1, q2):
    res = run_step(fmu_path, q1, q2)
    t = res["time"]
    ref = TwoMass(start_values).step_response(q1, q2, t)
    M_ss = ref["M_ss"]
    assert abs(M_ss) > 0
    # M to 1e-9 relative to M_ss
    err = np.max(np.abs(res["M"] - ref["M"])) / abs(M_ss)
    assert err < 1e-9, f"M deviates by {err:.3e} of M_ss"
    # the peak of 1 − cos is 2 M_ss and is reached within the run (ω ≈ 2π·45 Hz)
    assert np.max(np.abs(res["M"])) == pytest.approx(2 * abs(M_ss), rel=1e-4)
    # δ = −i_2 i_3 M/k_s and δ_sync = −i_2 i_3 F/ω², δ_vib = δ − δ_sync
    d_scale = abs(ref["delta_sync"][0])
    for name in ["delta", "delta_sync", "delta_vib"]:
        e = np.max(np.abs(res[name] - ref[name])) / d_scale
        assert e < 1e-9, f"{name} deviates by {e:.3e} of |delta_sync|"
    # the same relation between the FMU's own outputs
    tm = TwoMass(start_values)
    np.testing.assert_allclose(
        res["delta"], -tm.i_2 * tm.i_3 * res["M"] / tm.k_s, rtol=0, atol=1e-9 * d_scale
    )
    np.testing.assert_array_equal(res["delta_vib"], res["delta"] - res["delta_sync"])


def test_step_load_speeds_and_sun_acceleration(fmu_path, start_values):
    res = run_step(fmu_path, Q1, Q2)
    t = res["time"]
    ref = TwoMass(start_values).step_response(Q1, Q2, t)
    for name in ["omega_rotor", "omega_gen", "alpha_sun"]:
        scale = np.max(np.abs(ref[name]))
        e = np.max(np.abs(res[name] - ref[name])) / scale
        assert e < 1e-9, f"{name} deviates by {e:.3e} of its range"


def test_balanced_load_with_preload_holds_static_torque(fmu_path, start_values):
    """With preload and Q1 = N Q2 the chain starts in equilibrium: M = Q1/i_p throughout,
    δ_sync = −i_2 i_3 M/k_s, δ_vib = 0."""
    tm = TwoMass(start_values)
    q2 = Q1 / tm.N
    res = run_step(fmu_path, Q1, q2, extra={"preload": True})
    M_static = Q1 / tm.i_p
    np.testing.assert_allclose(res["M"], M_static, rtol=1e-9)
    np.testing.assert_allclose(res["delta_sync"], -tm.i_2 * tm.i_3 * M_static / tm.k_s, rtol=1e-9)
    assert np.max(np.abs(res["delta_vib"])) < 1e-9 * abs(res["delta_sync"][0])


def test_full_model_balanced_preload_mean_torque(fmu_path, start_values):
    """Full model, balanced rated load with preload: M = Q1/i_p (the planetary stage's ratio)."""
    tm = TwoMass(start_values)
    res = run_step(fmu_path, Q1, Q1 / tm.N, stop_time=2.0, extra={"model": 2, "preload": True})
    np.testing.assert_allclose(res["M"], Q1 / tm.i_p, rtol=1e-8)


def test_full_model_step_mean_torque(fmu_path, start_values):
    """Full model, balanced rated load from rest, no preload, undamped: M oscillates about Q1/i_p.
    The mean over many periods of the slowest elastic mode approaches Q1/i_p."""
    tm = TwoMass(start_values)
    res = run_step(fmu_path, Q1, Q1 / tm.N, stop_time=6.1, extra={"model": 2})
    M_mean = Q1 / tm.i_p
    m = res["M"]
    assert np.mean(m) == pytest.approx(M_mean, rel=0.03)
    assert np.max(m) > M_mean and np.min(m) < M_mean
