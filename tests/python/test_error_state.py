"""An error ends the run, as both standards say, and a restored FMU state resumes it; driven
through fmpy (FMI 2.0 and FMI 3.0) and libcosimpy.

- FMI 2.0, section 2.1.3: after ``fmi2Error`` "the simulation cannot be continued with this FMU
  instance"; the importer may restore an FMU state taken before (``fmi2SetFMUstate``) or call
  ``fmi2Reset`` or ``fmi2FreeInstance``. The Co-Simulation state machine (section 4.2.4) is then
  in state Error, where ``fmi2DoStep``, the setters and ``fmi2Terminate`` are not allowed, and the
  getters are (for debugging).
- FMI 3.0, section 2.3.1: "if any function called in super state FMU State Settable returns
  fmi3Error, the FMU enters state Terminated", where ``fmi3DoStep`` and ``fmi3Terminate`` are not
  allowed. A value outside its min/max is ``fmi3Discard`` (section 2.2.3): nothing changes and the
  run goes on.
"""

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from conftest import REPO_ROOT
from gearbox_importer import FMI2_ERROR, call_status

H = 1e-3
Q1, Q2 = 768.7e3, 7957.7
OUTPUTS = [
    "delta",
    "delta_sync",
    "delta_vib",
    "M",
    "alpha_sun",
    "omega_rotor",
    "omega_gen",
]


def test_fmpy_fmi2_an_error_ends_the_run_and_a_restored_state_resumes_it(slave_factory, vr):
    ref = slave_factory(instance_name="reference")
    ref.init(Q1=Q1, Q2=Q2)
    for k in range(20):
        ref.fmu.doStep(k * H, H)
    s = slave_factory()
    s.init(Q1=Q1, Q2=Q2)
    for k in range(10):
        s.fmu.doStep(k * H, H)
    saved = s.fmu.getFMUstate()
    assert call_status(s.fmu.doStep, 0.5, H) == FMI2_ERROR, "a step at the wrong time"
    # the run has ended: the right step, a setter and fmi2Terminate are refused, and say why
    n = len(s.messages)
    assert call_status(s.fmu.doStep, 10 * H, H) == FMI2_ERROR
    assert call_status(s.fmu.setReal, [vr["Q1"]], [Q1]) == FMI2_ERROR
    assert call_status(s.fmu.terminate) == FMI2_ERROR
    refusals = [m for (st, _, m) in s.messages[n:] if st == FMI2_ERROR]
    assert len(refusals) == 3 and all("called in state Error" in m for m in refusals), refusals
    # the values stay readable, those of the last communication point
    assert all(math.isfinite(v) for v in s.outputs().values())
    # restored, the run goes on exactly as the one without the error
    s.fmu.setFMUstate(saved)
    s.fmu.freeFMUstate(saved)
    for k in range(10, 20):
        s.fmu.doStep(k * H, H)
    assert s.outputs() == ref.outputs()
    # fmi2Reset leaves the error state too
    assert call_status(s.fmu.doStep, 0.5, H) == FMI2_ERROR
    s.fmu.reset()
    s.init(Q1=Q1, Q2=Q2)
    s.fmu.doStep(0.0, H)


def _fmi3_slave(tmp_path):
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Slave

    path = REPO_ROOT / "target" / "fmu" / "fmi3" / "Gearbox.fmu"
    if not path.is_file():
        pytest.fail(
            f"{path} is missing: build it with `cargo run --release -p fmu-build`",
            pytrace=False,
        )
    md = read_model_description(str(path))
    d = extract(str(path), str(tmp_path / "fmi3"))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU3Slave(
        guid=md.guid,
        unzipDirectory=d,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="gearbox3",
    )
    fmu.instantiate()
    fmu.enterInitializationMode(startTime=0.0)
    fmu.setFloat64([vr["Q1"], vr["Q2"]], [Q1, Q2])
    fmu.exitInitializationMode()
    return fmu, vr


def test_fmpy_fmi3_an_error_terminates_a_discard_does_not(tmp_path):
    fmu, vr = _fmi3_slave(tmp_path)
    out = [vr[n] for n in OUTPUTS]
    try:
        for k in range(10):
            fmu.doStep(k * H, H)
        saved = fmu.getFMUState()
        # a value beyond its max (|Q1| <= 1e12 N.m): fmi3Discard, nothing changed, the run goes on
        with pytest.raises(FMICallException) as e:
            fmu.setFloat64([vr["Q1"]], [2e12])
        assert e.value.status == 2, "fmi3Discard"
        assert fmu.getFloat64([vr["Q1"]]) == [Q1]
        fmu.doStep(10 * H, H)
        after_discard = fmu.getFloat64(out)
        # NaN: fmi3Error, and the instance is Terminated: fmi3DoStep and fmi3Terminate refused
        with pytest.raises(FMICallException) as e:
            fmu.setFloat64([vr["Q1"]], [math.nan])
        assert e.value.status == 3, "fmi3Error"
        for call in (lambda: fmu.doStep(11 * H, H), fmu.terminate):
            with pytest.raises(FMICallException) as e:
                call()
            assert e.value.status == 3
        assert fmu.getFloat64(out) == after_discard, "values readable, unchanged"
        # restored to the state taken before, the run goes on and repeats itself bit for bit
        fmu.setFMUState(saved)
        fmu.doStep(10 * H, H)
        assert fmu.getFloat64(out) == after_discard
        fmu.freeFMUState(saved)
        fmu.terminate()
    finally:
        fmu.freeInstance()


def test_libcosim_stops_the_run_at_an_error(fmu_path, vr, capfd):
    """libcosim (libcosimpy) sets an overridden input before each step; Q1 = NaN is refused
    with fmi2Error and the step fails. The next step, with Q1 released, fails too, and the FMU's
    own message (libcosim logs it to the console) says why: the instance is in state Error."""
    libcosimpy = pytest.importorskip("libcosimpy")
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    assert libcosimpy
    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_step_size(step_size=1_000_000)
    slave = CosimLocalSlave(fmu_path=str(fmu_path), instance_name="gearbox")
    idx = ex.add_local_slave(local_slave=slave)
    assert ex.real_initial_value(idx, vr["Q1"], Q1)
    assert ex.real_initial_value(idx, vr["Q2"], Q2)
    manip = CosimManipulator.create_override()
    assert ex.add_manipulator(manipulator=manip)
    last = CosimObserver.create_last_value()
    assert ex.add_observer(observer=last)
    assert ex.step(10)
    m_before = last.last_real_values(idx, [vr["M"]])[0]
    assert np.isfinite(m_before)
    assert manip.slave_real_values(idx, [vr["Q1"]], [math.nan])
    capfd.readouterr()
    assert not ex.step(1), "the step with a refused input fails"
    assert "fmi2SetReal: Q1 = NaN is not finite" in "".join(capfd.readouterr())
    assert manip.reset_variables(idx, CosimVariableType.REAL, [vr["Q1"]])
    assert not ex.step(1), "no later step either"
    later = "".join(capfd.readouterr())
    assert "fmi2SetReal: illegal call sequence: called in state Error" in later, later
    assert last.last_real_values(idx, [vr["M"]])[0] == m_before
