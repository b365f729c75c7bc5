"""Misuse: each bad value, call or sequence gets the documented status (fmi2Error) and a logger
message naming the function, the variable and the reason, and ends the run as FMI 2.0 says
(section 2.1.3: the instance is in state Error). Restored to an FMU state taken before the bad
call, the instance goes on exactly as if the call had not been made."""

import math

import numpy as np
import pytest

from gearbox_importer import FMI2_ERROR, FMI2_OK, OUTPUTS, Slave, call_status

H = 1e-3


def errors(slave, since=0):
    return [m for (st, cat, m) in slave.messages[since:] if st == FMI2_ERROR]


def assert_error_logged(slave, since, *words):
    msgs = errors(slave, since)
    assert msgs, f"no fmi2Error message logged (log: {slave.messages[since:]})"
    text = " | ".join(msgs)
    for w in words:
        assert w in text, f"{w!r} not in the logged message(s): {text}"


def reference_outputs(slave_factory, steps, **init):
    s = slave_factory(instance_name="reference")
    s.init(**init)
    for k in range(steps):
        s.fmu.doStep(k * H, H)
    return s.outputs()


def test_do_step_before_initialization(slave_factory):
    s = slave_factory()
    fresh = s.fmu.getFMUstate()
    n = len(s.messages)
    assert call_status(s.fmu.doStep, 0.0, H) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2DoStep", "Instantiated")
    # restored, the instance is usable again
    s.resume(fresh)
    s.init(model=1)
    s.fmu.doStep(0.0, H)


def test_do_step_in_initialization_mode(slave_factory):
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    saved = s.fmu.getFMUstate()
    n = len(s.messages)
    assert call_status(s.fmu.doStep, 0.0, H) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2DoStep")
    s.resume(saved)
    s.fmu.exitInitializationMode()
    s.fmu.doStep(0.0, H)


def test_wrong_guid_at_instantiate(model_description, unzipped):
    holder = {}
    with pytest.raises(Exception, match="Failed to instantiate"):
        holder["s"] = Slave(model_description, unzipped, guid="{00000000-0000-0000-0000-000000000000}")
    # the logger is called before fmi2Instantiate returns NULL: capture it through a subclass
    messages = []

    class Capturing(Slave):
        def _log(self, env, name, status, category, message):
            messages.append((int(status), (message or b"").decode()))

    with pytest.raises(Exception, match="Failed to instantiate"):
        Capturing(model_description, unzipped, guid="{wrong}")
    text = " | ".join(m for _, m in messages)
    assert "fmi2Instantiate" in text and "GUID" in text.upper(), text
    assert "{wrong}" in text, f"the rejected GUID is not named: {text}"


def test_unknown_fmu_type_is_rejected(model_description, unzipped):
    """fmi2Instantiate with an fmuType that is neither fmi2ModelExchange (0) nor
    fmi2CoSimulation (1) returns NULL and says why (Model Exchange itself is accepted: see
    test_model_exchange.py)."""
    s = Slave(model_description, unzipped)
    try:
        c = s.fmu.fmi2Instantiate(
            b"bad-type",
            7,
            model_description.guid.encode(),
            b"file:///tmp",
            s._callbacks and __import__("ctypes").byref(s._callbacks),
            0,
            0,
        )
        assert not c
        assert any("fmi2Instantiate" in m for _, _, m in s.messages)
    finally:
        s.free()


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_input_is_rejected_and_previous_value_kept(slave_factory, vr, bad):
    q1, q2 = 768.7e3, 7957.7
    ref = reference_outputs(slave_factory, 20, model=2, Q1=q1, Q2=q2)
    s = slave_factory()
    s.init(model=2, Q1=q1, Q2=q2)
    for k in range(10):
        s.fmu.doStep(k * H, H)
    saved = s.fmu.getFMUstate()
    n = len(s.messages)
    assert call_status(s.fmu.setReal, [vr["Q1"]], [bad]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2SetReal", "Q1")
    assert s.real("Q1") == q1  # readable in state Error
    s.resume(saved)
    for k in range(10, 20):
        s.fmu.doStep(k * H, H)
    assert s.outputs() == ref


def test_non_finite_input_derivative_is_rejected(slave_factory, vr):
    s = slave_factory()
    s.init(model=1)
    saved = s.fmu.getFMUstate()
    n = len(s.messages)
    assert call_status(s.fmu.setRealInputDerivatives, [vr["Q2"]], [1], [math.nan]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2SetRealInputDerivatives", "Q2")
    s.resume(saved)
    n = len(s.messages)
    assert call_status(s.fmu.setRealInputDerivatives, [vr["Q1"]], [2], [1.0]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2SetRealInputDerivatives", "Q1", "order")
    s.resume(saved)
    n = len(s.messages)
    assert call_status(s.fmu.setRealInputDerivatives, [vr["M"]], [1], [1.0]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2SetRealInputDerivatives", "M")


def test_batch_set_with_one_bad_value_changes_nothing(slave_factory, vr):
    s = slave_factory()
    s.init(model=1, Q1=1.0, Q2=2.0)
    n = len(s.messages)
    assert call_status(s.fmu.setReal, [vr["Q1"], vr["Q2"]], [5.0, math.nan]) == FMI2_ERROR
    assert_error_logged(s, n, "Q2")
    assert s.real("Q1", "Q2") == [1.0, 2.0]


@pytest.mark.parametrize("value", [-1.0, 0.0])
def test_non_positive_inertia_is_rejected(slave_factory, vr, value):
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    saved = s.fmu.getFMUstate()
    n = len(s.messages)
    assert call_status(s.fmu.setReal, [vr["J_rotor"]], [value]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2SetReal", "J_rotor")
    assert s.real("J_rotor") == 2.95e6
    s.resume(saved)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()


@pytest.mark.parametrize(
    "name,value",
    [
        ("k_s", -1.0),
        ("k_s", 0.0),
        ("m_planet", -1.0),
        ("beta", -1e-3),
        ("J_gen", 0.0),
        ("D1", 0.05),
    ],
)
def test_bad_real_parameter_is_rejected(slave_factory, vr, name, value):
    s = slave_factory()
    n = len(s.messages)
    if name == "D1":
        s.set(k_s_from_geometry=True)
    status = call_status(s.fmu.setReal, [vr[name]], [value])
    if status == FMI2_OK and name == "D1":
        # cross-parameter bound (D1 > D) may be checked when initialization ends instead
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        n = len(s.messages)
        assert call_status(s.fmu.exitInitializationMode) == FMI2_ERROR
        assert_error_logged(s, n, "D1")
        return
    assert status == FMI2_ERROR
    assert_error_logged(s, n, name)


@pytest.mark.parametrize(
    "name,value",
    [("model", 3), ("model", 0), ("solver", 7), ("n_planets", 0), ("z_sun", 0)],
)
def test_bad_integer_parameter_is_rejected(slave_factory, vr, name, value):
    s = slave_factory()
    n = len(s.messages)
    assert call_status(s.fmu.setInteger, [vr[name]], [value]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2SetInteger", name)


def test_cross_parameter_bound_checked_at_exit_initialization(slave_factory, vr):
    """z_ring must exceed z_planet: z_planet = 200 alone is accepted (its bound involves another
    parameter), and exiting initialization then fails naming the variables; restored to the
    state in initialization mode, the instance goes on once the value is fixed."""
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.set(z_planet=200)
    s.fmu.enterInitializationMode()
    saved = s.fmu.getFMUstate()
    n = len(s.messages)
    assert call_status(s.fmu.exitInitializationMode) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2ExitInitializationMode", "z_ring", "z_planet")
    s.resume(saved)
    s.set(z_planet=43)
    s.fmu.exitInitializationMode()
    s.fmu.doStep(0.0, H)


@pytest.mark.parametrize(
    "first,second",
    [
        (("z_planet", "Integer", 30), ("z_ring", "Integer", 40)),
        (("D", "Real", 0.02), ("D1", "Real", 0.05)),
    ],
    ids=["z_planet-then-z_ring", "D-then-D1"],
)
def test_cross_parameter_bound_uses_values_already_set(slave_factory, vr, first, second):
    s = slave_factory()
    s.set(k_s_from_geometry=True)
    for name, kind, value in (first, second):
        setter = s.fmu.setInteger if kind == "Integer" else s.fmu.setReal
        assert call_status(setter, [vr[name]], [value]) == FMI2_OK, s.messages[-1:]
    s.init(model=1)
    s.fmu.doStep(0.0, H)


def test_unknown_value_reference(slave_factory):
    s = slave_factory()
    s.init()
    saved = s.fmu.getFMUstate()
    for fn, args in [
        (s.fmu.getReal, ([99999],)),
        (s.fmu.setReal, ([99999], [1.0])),
        (s.fmu.getInteger, ([99999],)),
        (s.fmu.getBoolean, ([99999],)),
    ]:
        n = len(s.messages)
        assert call_status(fn, *args) == FMI2_ERROR
        assert_error_logged(s, n, "99999")
        s.resume(saved)


def test_wrong_type_for_value_reference(slave_factory, vr):
    s = slave_factory()
    s.init()
    n = len(s.messages)
    assert call_status(s.fmu.getInteger, [vr["M"]]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2GetInteger", "M")


@pytest.mark.parametrize("name", OUTPUTS + ["f[2]", "i_p"])
def test_setting_an_output_or_calculated_parameter(slave_factory, vr, name):
    s = slave_factory()
    s.init()
    n = len(s.messages)
    assert call_status(s.fmu.setReal, [vr[name]], [1.0]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2SetReal", name)


@pytest.mark.parametrize(
    "name,kind,value",
    [
        ("k_s", "Real", 2e9),
        ("J_rotor", "Real", 1e6),
        ("model", "Integer", 1),
        ("preload", "Boolean", True),
    ],
)
def test_setting_a_fixed_parameter_after_initialization(slave_factory, vr, name, kind, value):
    ref = reference_outputs(slave_factory, 10)
    s = slave_factory()
    s.init()
    for k in range(5):
        s.fmu.doStep(k * H, H)
    saved = s.fmu.getFMUstate()
    n = len(s.messages)
    setter = {
        "Real": s.fmu.setReal,
        "Integer": s.fmu.setInteger,
        "Boolean": s.fmu.setBoolean,
    }[kind]
    assert call_status(setter, [vr[name]], [value]) == FMI2_ERROR
    assert_error_logged(s, n, name)
    s.resume(saved)
    for k in range(5, 10):
        s.fmu.doStep(k * H, H)
    assert s.outputs() == ref


@pytest.mark.parametrize(
    "t,h",
    [(0.5, H), (-H, H), (5 * H, 0.0), (5 * H, -H), (5 * H, math.nan), (math.nan, H)],
)
def test_do_step_with_wrong_communication_point_or_step(slave_factory, t, h):
    ref = reference_outputs(slave_factory, 10, Q1=768.7e3)
    s = slave_factory()
    s.init(Q1=768.7e3)
    for k in range(5):
        s.fmu.doStep(k * H, H)
    saved = s.fmu.getFMUstate()
    n = len(s.messages)
    assert call_status(s.fmu.doStep, t, h) == FMI2_ERROR
    word = "communicationStepSize" if (t == 5 * H) else "currentCommunicationPoint"
    assert_error_logged(s, n, "fmi2DoStep", word)
    s.resume(saved)
    for k in range(5, 10):
        s.fmu.doStep(k * H, H)
    assert s.outputs() == ref


def test_do_step_after_terminate(slave_factory):
    s = slave_factory()
    s.init()
    s.fmu.doStep(0.0, H)
    s.fmu.terminate()
    n = len(s.messages)
    assert call_status(s.fmu.doStep, H, H) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2DoStep", "Terminated")


def test_step_past_stop_time(slave_factory):
    s = slave_factory()
    s.init(stop_time=2 * H)
    s.fmu.doStep(0.0, H)
    s.fmu.doStep(H, H)
    n = len(s.messages)
    assert call_status(s.fmu.doStep, 2 * H, H) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2DoStep", "stopTime")


def test_calculated_parameter_not_readable_before_initialization(slave_factory, vr):
    s = slave_factory()
    n = len(s.messages)
    assert call_status(s.fmu.getReal, [vr["f[2]"]]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2GetReal", "f[2]")


def test_unsupported_output_derivative_order(slave_factory, vr):
    s = slave_factory()
    s.init()
    s.fmu.doStep(0.0, H)
    n = len(s.messages)
    assert call_status(s.fmu.getRealOutputDerivatives, [vr["M"]], [2]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2GetRealOutputDerivatives", "M")
    n = len(s.messages)
    assert call_status(s.fmu.getRealOutputDerivatives, [vr["Q1"]], [1]) == FMI2_ERROR
    assert_error_logged(s, n, "fmi2GetRealOutputDerivatives", "Q1")


def test_directional_derivative_wrt_a_state_is_refused_in_cs(slave_factory, vr):
    """In Co-Simulation, FMI 2.0 section 4.2.1 gives partials of outputs w.r.t. inputs only
    (the full set is in test_directional_derivatives.py)."""
    s = slave_factory()
    s.init()
    n = len(s.messages)
    assert call_status(s.fmu.getDirectionalDerivative, [vr["M"]], [vr["x[2]"]], [1.0]) == FMI2_ERROR
    assert errors(s, n)


def test_corrupt_serialized_state_is_rejected(slave_factory):
    s = slave_factory()
    s.init()
    s.fmu.doStep(0.0, H)
    st = s.fmu.getFMUstate()
    blob = bytearray(s.fmu.serializeFMUstate(st))
    before = s.outputs()
    for bad in [
        bytes(blob[: len(blob) // 2]),
        bytes(blob[:-1]) + bytes([blob[-1] ^ 1]),
        b"",
        b"garbage" * 10,
    ]:
        if not bad:
            continue
        mid = bytearray(bad)
        if len(mid) > 40:
            mid[40] ^= 0xFF
        n = len(s.messages)
        assert call_status(s.fmu.deSerializeFMUstate, bytes(mid)) == FMI2_ERROR
        assert errors(s, n), "no message for a corrupt FMU state"
    assert s.outputs() == before
    # state Error after the first refusal (deserializing stays allowed there); the state taken
    # before brings the run back
    s.resume(st)
    s.fmu.doStep(H, H)


def test_set_debug_logging_unknown_category(slave_factory):
    s = slave_factory()
    n = len(s.messages)
    assert call_status(s.fmu.setDebugLogging, True, ["noSuchCategory"]) == FMI2_ERROR
    assert_error_logged(s, n, "noSuchCategory")


def test_log_categories_are_declared(model_description):
    cats = list(model_description.logCategories or [])
    names = [getattr(c, "name", c) for c in cats]
    assert names, "no LogCategories in modelDescription.xml"
