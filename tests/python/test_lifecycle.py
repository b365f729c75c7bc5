"""FMU2Slave life cycle: reset, get/set FMU state and serialization replay a run bit for bit."""

import numpy as np
import pytest

from gearbox_importer import OUTPUTS

Q1 = 768.7e3
Q2 = 7957.7
H = 1e-3


def load(k):
    """A varying load schedule, so that replays are not trivially constant."""
    return Q1 * (1.0 + 0.1 * np.sin(0.37 * k)), Q2 * (1.0 + 0.05 * np.cos(0.11 * k))


def run(slave, k0, k1, h=H):
    """Steps k0..k1-1 with the load schedule; returns the outputs after each step as an array."""
    rows = []
    for k in range(k0, k1):
        q1, q2 = load(k)
        slave.fmu.setReal([slave.vr["Q1"], slave.vr["Q2"]], [q1, q2])
        slave.fmu.doStep(k * h, h)
        rows.append(slave.fmu.getReal([slave.vr[n] for n in OUTPUTS]))
    return np.array(rows)


def assert_bitwise(a, b, what):
    assert a.shape == b.shape
    same = a.view(np.uint64) == b.view(np.uint64)
    assert same.all(), f"{what}: {np.count_nonzero(~same)} values differ, first at {np.argwhere(~same)[0]}"


@pytest.fixture(params=[{"model": 2}, {"model": 1}, {"model": 2, "solver": 2, "beta": 1e-5}],
                ids=["full", "two-mass", "full-rk4-damped"])
def config(request):
    return request.param


def test_reset_then_second_run_replays_bit_for_bit(slave_factory, config):
    s = slave_factory()
    s.init(**config)
    first = run(s, 0, 300)
    s.fmu.terminate()
    s.fmu.reset()
    s.init(**config)
    second = run(s, 0, 300)
    assert_bitwise(first, second, "after fmi2Reset")
    assert np.all(np.isfinite(first))


def test_reset_restores_start_values(slave_factory, vr):
    s = slave_factory()
    s.init(model=1, k_s=2e9, Q1=5.0)
    s.fmu.doStep(0.0, H)
    s.fmu.reset()
    assert s.fmu.getInteger([vr["model"]]) == [2]
    assert s.fmu.getReal([vr["k_s"], vr["Q1"]]) == [1.1e9, 0.0]


def test_get_set_fmu_state_replays_bit_for_bit(slave_factory, config):
    s = slave_factory()
    s.init(**config)
    run(s, 0, 200)
    state = s.fmu.getFMUstate()
    first = run(s, 200, 500)
    s.fmu.setFMUstate(state)
    second = run(s, 200, 500)
    assert_bitwise(first, second, "after fmi2SetFMUstate")
    # the same state restores again, after further steps
    s.fmu.setFMUstate(state)
    third = run(s, 200, 500)
    assert_bitwise(first, third, "after a second fmi2SetFMUstate")
    s.fmu.freeFMUstate(state)


def test_serialized_state_replays_in_same_and_fresh_instance(slave_factory, config):
    a = slave_factory(instance_name="a")
    a.init(**config)
    run(a, 0, 150)
    state = a.fmu.getFMUstate()
    blob = a.fmu.serializeFMUstate(state)
    a.fmu.freeFMUstate(state)
    assert len(blob) > 0
    first = run(a, 150, 400)

    # back into the same instance
    restored = a.fmu.deSerializeFMUstate(blob)
    a.fmu.setFMUstate(restored)
    again = run(a, 150, 400)
    assert_bitwise(first, again, "deserialized into the same instance")
    a.fmu.freeFMUstate(restored)

    # into a fresh instance that was only instantiated (parameters come from the blob)
    b = slave_factory(instance_name="b")
    sb = b.fmu.deSerializeFMUstate(blob)
    b.fmu.setFMUstate(sb)
    fresh = run(b, 150, 400)
    assert_bitwise(first, fresh, "deserialized into a fresh instance")
    b.fmu.freeFMUstate(sb)


def test_serialized_state_into_initialized_instance_with_other_parameters(slave_factory):
    """The blob carries the parameters: restoring into an instance running another model
    replays the original run."""
    a = slave_factory(instance_name="a")
    a.init(model=1, k_s=3e8)
    run(a, 0, 50)
    st = a.fmu.getFMUstate()
    blob = a.fmu.serializeFMUstate(st)
    first = run(a, 50, 150)
    b = slave_factory(instance_name="b")
    b.init(model=2)
    run(b, 0, 10)
    sb = b.fmu.deSerializeFMUstate(blob)
    b.fmu.setFMUstate(sb)
    assert b.fmu.getInteger([b.vr["model"]]) == [1]
    assert_bitwise(first, run(b, 50, 150), "restored into an instance of another model")


def test_two_instances_are_independent(slave_factory):
    a = slave_factory(instance_name="a")
    b = slave_factory(instance_name="b")
    a.init(model=2)
    b.init(model=1)
    ra = run(a, 0, 100)
    rb = run(b, 0, 100)
    c = slave_factory(instance_name="c")
    c.init(model=2)
    assert_bitwise(ra, run(c, 0, 100), "instance a vs c (interleaved with b)")
    assert not np.array_equal(ra, rb)


def test_free_instance_without_memory_callbacks(model_description, unzipped):
    """canNotUseMemoryManagementFunctions = true: allocateMemory/freeMemory may be NULL."""
    from gearbox_importer import Slave

    assert model_description.coSimulation.canNotUseMemoryManagementFunctions
    s = Slave(model_description, unzipped, memory_callbacks=False)
    try:
        s.init(model=1)
        st = s.fmu.getFMUstate()
        blob = s.fmu.serializeFMUstate(st)
        s.fmu.freeFMUstate(st)
        assert len(blob) > 0
        run(s, 0, 10)
        s.fmu.terminate()
    finally:
        s.free()
