"""The FMI 3.0 archives (target/fmu/fmi3/, the same binary as the FMI 2.0
ones): fmpy validate is clean, S1 and a step of every turbine model give
bitwise the outputs of FMI 2.0 Co-Simulation for the same calls (and Model
Exchange those of FMI 2.0 Model Exchange), FMU states round-trip,
fmi3GetFloat64 serves the start values before initialisation, `time` and
the event indicators, and refused calls return fmi3Error with a log naming
the cause."""

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

import vshp
from vshp.scenario import s1

FMI3_ERROR = 3


def fmi3_path(name):
    path = vshp.fmu_path(name).parent / "fmi3" / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo build --release`")
    return str(path)


@pytest.mark.parametrize("name", ["VSHP", "Generator"])
def test_fmpy_validate_finds_no_problems(name):
    assert validate_fmu(fmi3_path(name)) == []


@pytest.mark.parametrize("name", ["VSHP", "Generator"])
def test_the_archive_is_fmi3_and_carries_the_fmi2_binary(name, tmp_path):
    md3 = read_model_description(fmi3_path(name))
    md2 = read_model_description(str(vshp.fmu_path(name)))
    assert md3.fmiVersion == "3.0"
    assert md3.instantiationToken == md2.guid
    d3 = extract(fmi3_path(name), unzipdir=str(tmp_path / "3"))
    d2 = extract(str(vshp.fmu_path(name)), unzipdir=str(tmp_path / "2"))
    so3 = (tmp_path / "3" / "binaries" / "x86_64-linux" / f"{name}.so").read_bytes()
    so2 = (tmp_path / "2" / "binaries" / "linux64" / f"{name}.so").read_bytes()
    assert d3 and d2 and so3 == so2


def assert_bitwise_equal(r3, r2):
    assert r3.dtype.names == r2.dtype.names
    for n in r2.dtype.names:
        assert r3[n].tobytes() == r2[n].tobytes(), n


def test_s1_is_bitwise_the_fmi2_result():
    r2 = s1(str(vshp.fmu_path("VSHP")))
    r3 = s1(fmi3_path("VSHP"))
    assert len(r2) == 30001
    assert_bitwise_equal(r3, r2)


# P_g 0.6 -> 0.8 at t = 2 s.
STEP = np.array(
    [(0.0, 0.6, 1.0, 1.0), (2.0, 0.6, 1.0, 1.0), (2.0, 0.8, 1.0, 1.0)],
    dtype=[("time", float), ("P_g", float), ("omega_ref", float), ("omega_shaft", float)],
)


@pytest.mark.parametrize("turbine", [1, 2, 3, 4])
def test_each_turbine_models_step_is_bitwise_the_fmi2_result(turbine):
    run = {
        "stop_time": 20.0,
        "output_interval": 0.01,
        "input": STEP,
        "start_values": {"turbine_model": turbine},
        "output": ["omega", "P_m", "g", "h", "q"],
    }
    r2 = simulate_fmu(str(vshp.fmu_path("VSHP")), **run)
    r3 = simulate_fmu(fmi3_path("VSHP"), **run)
    assert np.ptp(r2["P_m"]) > 0.05, "the step moved the plant"
    assert_bitwise_equal(r3, r2)


@pytest.fixture
def slave(tmp_path):
    """An instantiated FMI 3.0 VSHP slave and the messages it logged."""
    path = fmi3_path("VSHP")
    md = read_model_description(path)
    s = FMU3Slave(
        guid=md.instantiationToken,
        unzipDirectory=extract(path, unzipdir=str(tmp_path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="vshp3",
    )
    log = []
    s.instantiate(logMessage=lambda env, status, cat, msg: log.append((status, msg.decode())))
    s.vr = {v.name: v.valueReference for v in md.modelVariables}
    s.log = log
    yield s
    s.freeInstance()


def refused(call, log):
    """Runs `call`, which must return fmi3Error; the message it logged."""
    before = len(log)
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == FMI3_ERROR
    assert len(log) > before, "the refusal was logged"
    return log[-1][1]


def outputs(s, n):
    ys = []
    names = [s.vr[k] for k in ("omega", "P_m", "g", "h", "q")]
    for _ in range(n):
        t = s.t
        s.doStep(t, 0.01)
        s.t = t + 0.01
        ys.append(s.getFloat64(names))
    return np.array(ys)


def test_fmu_state_round_trips_through_get_set_and_serialization(slave):
    s = slave
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    s.t = 0.0
    s.setFloat64([s.vr["P_g"]], [0.8])
    outputs(s, 50)
    state = s.getFMUState()
    t0 = s.t
    bytes_ = s.serializeFMUState(state)
    ahead = outputs(s, 100)
    s.setFMUState(state)
    s.t = t0
    assert outputs(s, 100).tobytes() == ahead.tobytes()
    restored = s.deserializeFMUState(bytes_)
    s.setFMUState(restored)
    s.t = t0
    assert outputs(s, 100).tobytes() == ahead.tobytes()
    s.freeFMUState(state)
    s.freeFMUState(restored)


def test_a_value_out_of_range_is_refused_naming_the_variable(slave):
    s = slave
    vr = s.vr["P_g"]
    message = refused(lambda: s.setFloat64([vr], [float("nan")]), s.log)
    assert message.startswith("fmi3SetFloat64: P_g = NaN refused")
    s.reset()  # a refusal leaves the instance in the Error state
    message = refused(lambda: s.setFloat64([vr], [3.0]), s.log)
    assert message.startswith("fmi3SetFloat64: P_g = 3") and "range [-2, 2]" in message
    start = s.getFloat64([vr])
    s.reset()
    s.enterInitializationMode(startTime=0.0)
    assert s.getFloat64([vr]) == start, "the refused value was not taken"


def test_an_integer_through_float64_is_refused_with_its_setter_named(slave):
    s = slave
    message = refused(lambda: s.setFloat64([s.vr["turbine_model"]], [2.0]), s.log)
    assert "turbine_model" in message and "fmi3SetInt32" in message


def test_a_call_in_the_wrong_state_is_refused_naming_the_state(slave):
    s = slave
    message = refused(lambda: s.doStep(0.0, 0.01), s.log)
    assert message.startswith("fmi3DoStep:") and "Instantiated" in message


def test_types_without_variables_are_refused_naming_the_variable(slave):
    s = slave
    s.enterInitializationMode(startTime=0.0)
    message = refused(lambda: s.getBoolean([s.vr["P_g"]]), s.log)
    assert message.startswith("fmi3GetBoolean:") and "P_g" in message
    assert "no Boolean variables" in message


def test_features_not_offered_are_refused(slave):
    s = slave
    message = refused(lambda: s.enterStepMode(), s.log)
    assert message.startswith("fmi3EnterStepMode:") and "not supported" in message
    s.reset()
    message = refused(lambda: s.enterEventMode(), s.log)
    assert message == (
        "fmi3EnterEventMode: not allowed in state Instantiated: a Model Exchange function, "
        "and this is a Co-Simulation instance"
    )


def test_model_exchange_is_bitwise_the_fmi2_result():
    run = {
        "fmi_type": "ModelExchange",
        "stop_time": 10.0,
        "output_interval": 0.01,
        "input": STEP,
        "output": ["omega", "P_m", "g", "h", "q"],
    }
    r2 = simulate_fmu(str(vshp.fmu_path("VSHP")), **run)
    r3 = simulate_fmu(fmi3_path("VSHP"), **run)
    assert np.ptp(r2["P_m"]) > 0.05, "the plant moved"
    assert_bitwise_equal(r3, r2)


def test_model_exchange_sizes_and_refusals(tmp_path):
    from ctypes import byref, c_size_t

    from fmpy.fmi3 import FMU3Model

    path = fmi3_path("VSHP")
    md = read_model_description(path)
    m = FMU3Model(
        guid=md.instantiationToken,
        unzipDirectory=extract(path, unzipdir=str(tmp_path)),
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName="vshp3me",
    )
    log = []
    m.instantiate(logMessage=lambda env, status, cat, msg: log.append((status, msg.decode())))
    try:
        n = c_size_t()
        m.fmi3GetNumberOfContinuousStates(m.component, byref(n))
        states = [v for v in md.modelVariables if v.derivative is not None]
        assert n.value == len(states) == len(md.derivatives)
        m.fmi3GetNumberOfEventIndicators(m.component, byref(n))
        md2 = read_model_description(str(vshp.fmu_path("VSHP")))
        assert n.value == len(md.eventIndicators) == md2.numberOfEventIndicators > 0
        message = refused(lambda: m.fmi3DoStep(m.component, 0.0, 0.01, True, None, None,
                                               None, None), log)
        assert message == (
            "fmi3DoStep: not allowed in state Instantiated: a Co-Simulation function, "
            "and this is a Model Exchange instance"
        )
    finally:
        m.freeInstance()


def test_generator_offers_no_model_exchange_through_fmi3(tmp_path):
    from fmpy.fmi3 import FMU3Model

    path = fmi3_path("Generator")
    md = read_model_description(path)
    assert md.modelExchange is None
    m = FMU3Model(
        guid=md.instantiationToken,
        unzipDirectory=extract(path, unzipdir=str(tmp_path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="gen3me",
    )
    log = []
    with pytest.raises(Exception, match="Failed to instantiate"):
        m.instantiate(logMessage=lambda env, status, cat, msg: log.append(msg.decode()))
    assert log[-1] == (
        "fmi3InstantiateModelExchange: this FMU offers only Co-Simulation (see its "
        "modelDescription.xml)"
    )


def test_a_wrong_instantiation_token_is_refused(tmp_path):
    path = fmi3_path("VSHP")
    md = read_model_description(path)
    s = FMU3Slave(
        guid="{not-this-fmu}",
        unzipDirectory=extract(path, unzipdir=str(tmp_path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="wrong",
    )
    log = []
    with pytest.raises(Exception, match="Failed to instantiate"):
        s.instantiate(logMessage=lambda env, status, cat, msg: log.append(msg.decode()))
    assert "instantiationToken {not-this-fmu} does not match" in log[-1]


def test_output_derivatives_and_the_jacobian_are_the_fmi2_ones(slave, make_slave, vr):
    """fmi3GetOutputDerivatives and fmi3GetDirectionalDerivative give bitwise
    what their FMI 2.0 counterparts give after the same calls."""
    s3, s2 = slave, make_slave()
    s2.setupExperiment(startTime=0.0)
    s2.enterInitializationMode()
    s3.enterInitializationMode(startTime=0.0)
    for s in (s2, s3):
        s.exitInitializationMode()
    s3.setFloat64([vr["P_g"]], [0.8])
    s2.setReal([vr["P_g"]], [0.8])
    for k in range(20):
        s3.doStep(k * 0.01, 0.01)
        s2.doStep(k * 0.01, 0.01)
    outs = [vr[n] for n in ("omega", "P_m", "g", "h")]
    d3 = s3.getOutputDerivatives(outs, [1] * len(outs))
    d2 = s2.getRealOutputDerivatives(outs, [1] * len(outs))
    assert np.array(d3).tobytes() == np.array(d2).tobytes()
    assert any(d != 0.0 for d in d3), "the plant is moving"
    j3 = s3.getDirectionalDerivative(outs, [vr["P_g"]], [1.0])
    j2 = s2.getDirectionalDerivative(outs, [vr["P_g"]], [1.0])
    assert np.array(j3).tobytes() == np.array(j2).tobytes()


def test_array_lengths_that_disagree_are_refused(slave):
    s = slave
    s.enterInitializationMode(startTime=0.0)
    message = refused(lambda: s.getFloat64([s.vr["P_g"]], nValues=2), s.log)
    assert message == (
        "fmi3GetFloat64: nValues = 2 refused: this FMU's variables are scalars, so it must "
        "equal nValueReferences = 1"
    )


def test_null_out_arguments_of_do_step_are_refused(slave):
    s = slave
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    with pytest.raises(FMICallException) as e:
        s.fmi3DoStep(s.component, 0.0, 0.01, True, None, None, None, None)
    assert e.value.status == FMI3_ERROR
    assert s.log[-1][1] == "fmi3DoStep: argument `eventHandlingNeeded` is a null pointer"


@pytest.mark.parametrize("name", ["VSHP", "Generator"])
def test_the_model_structure_is_the_fmi2_one(name):
    """Outputs, state derivatives and initial unknowns with the same
    dependencies and kinds as the FMI 2.0 description (there by index, here by
    value reference); the variables with the same attributes."""
    md3 = read_model_description(fmi3_path(name))
    md2 = read_model_description(str(vshp.fmu_path(name)))

    def listed(unknowns):
        return {u.variable.name: ([d.name for d in u.dependencies or []], u.dependenciesKind)
                for u in unknowns}

    for part in ("outputs", "derivatives", "initialUnknowns"):
        assert listed(getattr(md3, part)) == listed(getattr(md2, part)), part
    assert len(md3.outputs) > 0
    types = {"Real": "Float64", "Integer": "Int32"}
    by_name = {v.name: v for v in md3.modelVariables}
    for v2 in md2.modelVariables:
        v3 = by_name[v2.name]
        assert v3.type == types[v2.type], v2.name
        for attr in ("valueReference", "causality", "variability", "initial", "start", "min",
                     "max", "unit"):
            assert getattr(v3, attr) == getattr(v2, attr), (v2.name, attr)


def interface_attributes():
    """The attributes FMI 3.0's schema declares for <ModelExchange> and
    <CoSimulation> (fmpy validate does not refuse others)."""
    import os
    import xml.etree.ElementTree as ET

    import fmpy

    xsd = os.path.join(os.path.dirname(fmpy.__file__), "schema", "fmi3", "fmi3InterfaceType.xsd")
    ns = "{http://www.w3.org/2001/XMLSchema}"
    return {a.get("name") for a in ET.parse(xsd).iter(f"{ns}attribute")}


@pytest.mark.parametrize("name", ["VSHP", "Generator"])
def test_the_interface_elements_use_fmi3_attribute_names(name):
    import xml.etree.ElementTree as ET
    import zipfile

    with zipfile.ZipFile(fmi3_path(name)) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    allowed = interface_attributes()
    md2 = read_model_description(str(vshp.fmu_path(name)))
    for element in ("CoSimulation", "ModelExchange"):
        e = root.find(element)
        if e is None:
            assert element == "ModelExchange" and md2.modelExchange is None
            continue
        assert set(e.attrib) <= allowed, set(e.attrib) - allowed
        assert e.get("canGetAndSetFMUState") == e.get("canSerializeFMUState") == "true"
        directional = e.get("providesDirectionalDerivatives") == "true"
        assert directional == md2.coSimulation.providesDirectionalDerivative
    assert root.find("CoSimulation").get("mightReturnEarlyFromDoStep") == "true"


def stalling(slave):
    """Euler at omega_ref = 0.8 and a power step beyond what the turbine gives
    there (vshp.paper.scenarios.stall_demo): the speed falls below omega_min."""
    s = slave
    s.enterInitializationMode(startTime=0.0)
    s.setInt32([s.vr["turbine_model"]], [1])
    s.setFloat64([s.vr["P_g"], s.vr["omega_ref"]], [0.5, 0.8])
    s.exitInitializationMode()
    s.setFloat64([s.vr["P_g"]], [0.9])


def test_a_stall_returns_early_when_allowed(tmp_path):
    path = fmi3_path("VSHP")
    md = read_model_description(path)
    results = {}
    for allowed in (True, False):
        s = FMU3Slave(
            guid=md.instantiationToken,
            unzipDirectory=extract(path, unzipdir=str(tmp_path / str(allowed))),
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="stall",
        )
        log = []
        s.instantiate(earlyReturnAllowed=allowed,
                      logMessage=lambda env, status, cat, msg: log.append((status, msg.decode())))
        s.vr = {v.name: v.valueReference for v in md.modelVariables}
        stalling(s)
        t, h = 0.0, 1.0
        try:
            for _ in range(200):
                event, terminate, early, last = s.doStep(t, h)
                assert not event
                if early or terminate:
                    break
                t += h
            results[allowed] = ("returned", early, terminate, last, t)
        except FMICallException as e:
            results[allowed] = ("status", e.status, t)
        assert any("stall" in m for _, m in log), log[-3:]
        s.freeInstance()
    kind, early, terminate, last, t = results[True]
    assert kind == "returned" and early and terminate and t < last < t + 1.0
    assert results[False] == ("status", 2, t), "fmi3Discard without earlyReturnAllowed"


def model3(tmp_path, name="vshp3me"):
    """An instantiated FMI 3.0 Model Exchange VSHP, its log and its description."""
    from fmpy.fmi3 import FMU3Model

    path = fmi3_path("VSHP")
    md = read_model_description(path)
    m = FMU3Model(
        guid=md.instantiationToken,
        unzipDirectory=extract(path, unzipdir=str(tmp_path)),
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName=name,
    )
    log = []
    m.instantiate(logMessage=lambda env, status, cat, msg: log.append((status, msg.decode())))
    return m, log, md


def test_start_values_can_be_got_before_initialisation(slave):
    """FMI 3.0 (unlike FMI 2.0) lets a host get the start values in
    Instantiated: those of the XML, for every variable that declares one;
    a variable without one is refused, naming it."""
    s = slave
    md = read_model_description(fmi3_path("VSHP"))
    with_start = [v for v in md.modelVariables if v.start is not None]
    assert len(with_start) > 10
    for v in with_start:
        got = (s.getFloat64 if v.type == "Float64" else s.getInt32)([v.valueReference])[0]
        assert got == float(v.start), v.name
    without = next(v for v in md.modelVariables
                   if v.start is None and v.causality == "output")
    message = refused(lambda: s.getFloat64([without.valueReference]), s.log)
    assert message == (
        f"fmi3GetFloat64: {without.name} refused in state Instantiated: before "
        f"fmi3EnterInitializationMode only variables with a start value can be got, and "
        f"{without.name} has none"
    )


def test_time_is_the_communication_point_and_cannot_be_set(slave):
    s = slave
    md = read_model_description(fmi3_path("VSHP"))
    [time] = [v for v in md.modelVariables if v.causality == "independent"]
    assert time.name == "time"
    s.enterInitializationMode(startTime=1.5)
    assert s.getFloat64([time.valueReference]) == [1.5]
    s.exitInitializationMode()
    for k in range(3):
        s.doStep(1.5 + 0.25 * k, 0.25)
    assert s.getFloat64([time.valueReference]) == [2.25]
    message = refused(lambda: s.setFloat64([time.valueReference], [0.0]), s.log)
    assert message.startswith("fmi3SetFloat64: time = 0 refused: time is the independent "
                              "variable")


def test_event_indicators_through_get_float64_are_those_of_get_event_indicators(tmp_path):
    """In Continuous-Time Mode at a time and states the host set, and after
    the plant moved: the variables event_indicator_1 ... give bitwise what
    fmi3GetEventIndicators gives, and `time` the time set."""
    from ctypes import c_double

    m, log, md = model3(tmp_path)
    try:
        names = [u.variable.name for u in md.eventIndicators]
        vrs = [u.variable.valueReference for u in md.eventIndicators]
        assert names == [f"event_indicator_{k + 1}" for k in range(len(names))]
        time = next(v.valueReference for v in md.modelVariables if v.name == "time")
        nx, nz = len(md.derivatives), len(vrs)
        vr = {v.name: v.valueReference for v in md.modelVariables}
        m.enterInitializationMode(startTime=0.0)
        m.setInt32([vr["penstock_model"]], [1])  # rigid: Euler at 0.01 s is stable
        m.exitInitializationMode()
        while m.updateDiscreteStates()[0]:
            pass
        m.enterContinuousTimeMode()
        x, dx, z = (c_double * nx)(), (c_double * nx)(), (c_double * nz)()
        p_g = vr["P_g"]
        m.setFloat64([p_g], [0.9])
        seen = set()
        for k in range(1, 51):
            m.getContinuousStates(x, nx)
            m.getContinuousStateDerivatives(dx, nx)
            m.setTime(0.01 * k)
            m.setContinuousStates((c_double * nx)(*(a + 0.01 * b for a, b in zip(x, dx))), nx)
            m.getEventIndicators(z, nz)
            got = m.getFloat64(vrs + [time])
            assert np.array(got[:-1]).tobytes() == np.array(z[:]).tobytes()
            assert got[-1] == 0.01 * k
            seen.add(tuple(z[:]))
        assert len(seen) > 1, "the indicators moved"
        message = refused(lambda: m.setFloat64([vrs[0]], [1.0]), log)
        assert message.startswith("fmi3SetFloat64: event_indicator_1 = 1 refused: "
                                  "event_indicator_1 is a local variable that the FMU computes")
    finally:
        m.freeInstance()
