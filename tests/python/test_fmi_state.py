"""FMU state get/set/serialize, Reset, and independence of instances:
every repeat of the same simulation is bit-identical."""

import ctypes

import pytest
from fmpy.fmi1 import FMICallException

OUT = ["omega", "P_m", "g", "h", "q"]


@pytest.fixture
def outputs(vr):
    return [vr[n] for n in OUT]


def started(make_slave, vr, name="vshp"):
    s = make_slave(name)
    s.start(inputs={vr["P_g"]: 0.5})
    return s


def test_get_set_state_round_trip(make_slave, vr, outputs):
    s = started(make_slave, vr)
    t, _ = s.run(0.0, 5.0, outputs)
    s.setReal([vr["P_g"]], [0.9])
    t, _ = s.run(t, 5.0, outputs)
    state = s.getFMUstate()
    t2, first = s.run(t, 10.0, outputs)
    s.setFMUstate(state)
    assert s.getRealStatus(2) == pytest.approx(t)  # fmi2LastSuccessfulTime
    t3, again = s.run(t, 10.0, outputs)
    assert again == first and t3 == t2
    s.freeFMUstate(state)


def _continues_in_a_fresh_instance(s, fresh, vr, outputs, P_g):
    """5 s, a step of P_g, 5 s, the state serialized; the next 10 s of `s` and of
    `fresh` restored from those bytes must be the same bits."""
    t, _ = s.run(0.0, 5.0, outputs)
    s.setReal([vr["P_g"]], [P_g])
    t, _ = s.run(t, 5.0, outputs)
    state = s.getFMUstate()
    data = s.serializeFMUstate(state)
    _, first = s.run(t, 10.0, outputs)
    restored = fresh.deSerializeFMUstate(data)
    fresh.setFMUstate(restored)
    _, again = fresh.run(t, 10.0, outputs)
    assert again == first
    s.freeFMUstate(state)
    fresh.freeFMUstate(restored)


def test_serialized_state_into_a_fresh_instance(make_slave, vr, outputs):
    _continues_in_a_fresh_instance(started(make_slave, vr, "a"), make_slave("b"), vr,
                                   outputs, 0.9)


def test_long_steps_continue_bit_for_bit_after_restore(make_slave, vr, outputs):
    """With max_step 0.1 s the tolerance chooses the steps, rejecting some
    for the wave history's error: a state saved mid-transient continues in a
    fresh instance exactly as the original (the history and the step size
    are in the state; nothing the rejected steps left behind is)."""
    runs = []
    for name in ("a", "b"):
        s = make_slave(name)
        s.start(inputs={vr["P_g"]: 0.5, vr["max_step"]: 0.1})
        runs.append(s)
    a, b = runs
    t, _ = a.run(0.0, 5.0, outputs)
    a.setReal([vr["P_g"]], [0.9])
    t, _ = a.run(t, 3.0, outputs)
    state = a.getFMUstate()
    data = a.serializeFMUstate(state)
    a.freeFMUstate(state)
    _, first = a.run(t, 10.0, outputs)
    restored = b.deSerializeFMUstate(data)
    b.setFMUstate(restored)
    b.freeFMUstate(restored)
    _, again = b.run(t, 10.0, outputs)
    assert again == first


def corrupt(data, how):
    data = bytearray(data)
    if how == "garbage":
        return bytes(range(256)) * 4
    if how == "flipped":
        data[len(data) // 2] ^= 0x01
    elif how == "truncated":
        data = data[: len(data) - 9]
    elif how == "version":
        data[8] = 99
    elif how == "empty":
        data = b""
    return bytes(data)


@pytest.mark.parametrize("how", ["garbage", "flipped", "truncated", "version"])
def test_bad_serialized_state_is_refused_and_instance_recovers(make_slave, vr, outputs, how):
    s = started(make_slave, vr)
    t, _ = s.run(0.0, 2.0, outputs)
    good = s.getFMUstate()
    data = s.serializeFMUstate(good)
    before = s.getReal(outputs)
    with pytest.raises(FMICallException) as e:
        s.deSerializeFMUstate(corrupt(data, how))
    assert e.value.status == 3
    assert "fmi2DeSerializeFMUstate" in s.last_message()
    # Nothing changed; after fmi2Error the standard's way back is SetFMUstate.
    assert s.getReal(outputs) == before
    s.setFMUstate(good)
    _, rows = s.run(t, 1.0, outputs)
    assert len(rows) == 100
    s.freeFMUstate(good)


def test_deserialize_with_zero_size_is_refused(make_slave):
    s = make_slave()
    state = ctypes.c_void_p()
    buf = (ctypes.c_char * 1)()
    with pytest.raises(FMICallException):
        s.fmi2DeSerializeFMUstate(s.component, buf, 0, ctypes.byref(state))
    assert "fmi2DeSerializeFMUstate" in s.last_message()


def test_reset_gives_a_bit_identical_second_run(make_slave, vr, outputs):
    s = started(make_slave, vr)
    s.setReal([vr["P_g"]], [0.9])
    _, first = s.run(0.0, 20.0, outputs)
    s.reset()
    s.start(inputs={vr["P_g"]: 0.5})
    s.setReal([vr["P_g"]], [0.9])
    _, second = s.run(0.0, 20.0, outputs)
    assert second == first


def test_reset_restores_start_values(make_slave, vr):
    s = make_slave()
    s.setReal([vr["T_w"]], [2.0])
    s.setInteger([vr["turbine_model"]], [2])
    s.reset()
    s.start()
    assert s.getReal([vr["T_w"]]) == [1.211]
    assert s.getInteger([vr["turbine_model"]]) == [1]


def test_interleaved_instances_equal_sequential_runs(make_slave, vr, outputs):
    def sequential(p_g):
        s = started(make_slave, vr, f"seq{p_g}")
        s.setReal([vr["P_g"]], [p_g])
        return s.run(0.0, 10.0, outputs)[1]

    expected = [sequential(0.9), sequential(0.3)]
    a, b = started(make_slave, vr, "a"), started(make_slave, vr, "b")
    a.setReal([vr["P_g"]], [0.9])
    b.setReal([vr["P_g"]], [0.3])
    rows = [[], []]
    t = 0.0
    for _ in range(1000):
        for s, r in zip((a, b), rows):
            s.doStep(t, 0.01)
            r.append(s.getReal(outputs))
        t += 0.01
    assert rows == expected


def test_droop_load_reference_is_in_the_serialized_state(make_slave, vr, outputs):
    """With R_p > 0 the governor's error reads g_0, the opening of the
    initial equilibrium (0.5 here), which no parameter holds: a fresh
    instance started elsewhere (P_g = 0.6) that restores a state saved after
    a load step continues bit for bit only if g_0 came with the state."""
    def droop_slave(name, P_g):
        s = make_slave(name)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([vr["R_p"], vr["P_g"]], [0.05, P_g])
        s.exitInitializationMode()
        return s

    _continues_in_a_fresh_instance(droop_slave("a", 0.5), droop_slave("b", 0.6), vr,
                                   outputs, 0.7)
