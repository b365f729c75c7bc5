"""libcosimpy (libcosim, the OSP co-simulation engine) loads Gearbox.fmu and runs it; the sun-shaft
torque follows the closed forms of the physics."""

import numpy as np
import pytest

from closed_forms import TwoMass

libcosimpy = pytest.importorskip("libcosimpy")
from libcosimpy.CosimEnums import CosimVariableType  # noqa: E402
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimManipulator import CosimManipulator  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402

NS = 1_000_000_000
STEP_NS = 1_000_000  # 1 ms
Q1 = 768.7e3
Q2 = 7957.7


def setup(fmu_path, vr, model, q1, q2, preload=False):
    ex = CosimExecution.from_step_size(step_size=STEP_NS)
    slave = CosimLocalSlave(fmu_path=str(fmu_path), instance_name="gearbox")
    idx = ex.add_local_slave(local_slave=slave)
    assert idx >= 0, "libcosim could not add Gearbox.fmu"
    names = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    assert names["M"] == vr["M"] and names["Q1"] == vr["Q1"]
    assert ex.integer_initial_value(idx, vr["model"], model)
    assert ex.boolean_initial_value(idx, vr["preload"], preload)
    assert ex.real_initial_value(idx, vr["Q1"], q1)
    assert ex.real_initial_value(idx, vr["Q2"], q2)
    manip = CosimManipulator.create_override()
    assert ex.add_manipulator(manipulator=manip)
    last = CosimObserver.create_last_value()
    assert ex.add_observer(observer=last)
    series = CosimObserver.create_time_series()
    assert ex.add_observer(observer=series)
    series.start_time_series(idx, value_reference=vr["M"], variable_type=CosimVariableType.REAL)
    # keep the C objects alive as long as the execution
    return ex, idx, manip, last, series, slave


def samples(series, idx, vr, n):
    t, steps, m = series.time_series_real_samples(idx, value_reference=vr["M"], from_step=1, sample_count=n)
    return np.array(t) / NS, np.array(m)


def test_two_mass_step_and_release(fmu_path, vr, start_values):
    """Step load (initial values) from rest: M = M_ss (1 − cos ωt); the override manipulator
    releases Q1 to 0 at t1 and M follows the superposition with F(Q1 = 0) from t1 on."""
    tm = TwoMass(start_values)
    ex, idx, manip, last, series, _keep = setup(fmu_path, vr, 1, Q1, Q2)
    n1 = 300
    assert ex.step(n1)
    m_now = last.last_real_values(idx, [vr["M"]])[0]
    ref = tm.step_response(Q1, Q2, [n1 * 1e-3])
    assert m_now == pytest.approx(ref["M"][0], rel=1e-9, abs=1e-9 * abs(ref["M_ss"]))
    assert manip.slave_real_values(idx, [vr["Q1"]], [0.0])
    assert ex.step(300)
    t, m = samples(series, idx, vr, 600)
    assert len(t) >= 590
    t1 = n1 * 1e-3
    w = tm.omega
    F_a = tm.forcing(Q1, Q2)
    F_b = tm.forcing(0.0, Q2)
    e = np.where(
        t <= t1 + 1e-12,
        F_a / w**2 * (1 - np.cos(w * t)),
        F_a / w**2 * (1 - np.cos(w * t)) + (F_b - F_a) / w**2 * (1 - np.cos(w * (t - t1))),
    )
    M_ref = tm.k_s * e
    scale = abs(tm.k_s * F_a / w**2)
    err = np.max(np.abs(m - M_ref)) / scale
    assert err < 1e-9, f"M deviates by {err:.3e} of M_ss under libcosim"
    before = t <= t1
    assert np.max(np.abs(m[before])) <= 2 * scale * (1 + 1e-9)


def test_full_model_balanced_load_with_preload(fmu_path, vr, start_values):
    """Full model, preload, Q1 = N Q2: M stays at Q1/i_p (mean and every sample)."""
    tm = TwoMass(start_values)
    ex, idx, manip, last, series, _keep = setup(fmu_path, vr, 2, Q1, Q1 / tm.N, preload=True)
    assert ex.simulate_until(target_time=2 * NS)
    t, m = samples(series, idx, vr, 2000)
    assert len(m) > 1000
    assert np.mean(m) == pytest.approx(Q1 / tm.i_p, rel=1e-9)
    np.testing.assert_allclose(m, Q1 / tm.i_p, rtol=1e-8)


def test_full_model_step_from_rest_oscillates_about_static_torque(fmu_path, vr, start_values):
    """Full model, balanced load from rest, undamped: M oscillates about Q1/i_p."""
    tm = TwoMass(start_values)
    ex, idx, manip, last, series, _keep = setup(fmu_path, vr, 2, Q1, Q1 / tm.N)
    assert ex.simulate_until(target_time=3 * NS)
    t, m = samples(series, idx, vr, 3000)
    assert np.mean(m) == pytest.approx(Q1 / tm.i_p, rel=0.05)
    assert np.min(m) < Q1 / tm.i_p < np.max(m)
