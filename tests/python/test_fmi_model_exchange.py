"""FMI 2.0 Model Exchange next to Co-Simulation in the same VSHP.fmu: the
interface declaration, the ME state machine, the argument checks of the ME
functions and of fmi2GetDirectionalDerivative, and CVode through FMPy
agreeing with the FMU's own Co-Simulation integrator."""

import ctypes
import math

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2ModelExchange

from conftest import ROOT
from vshp.fmu import FMU2SlaveLogged

ERROR, WARNING = 3, 1
RIGID, TRAVELLING_WAVE, LUMPED_TANH = 1, 2, 3
TURBINES = {"euler": 1, "ieee": 2}
Real = ctypes.c_double


def refused(m, call, *words):
    """`call` fails with fmi2Error and the last log message contains `words`."""
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == ERROR
    message = m.last_message()
    for w in words:
        assert w in message, f"{w!r} not in {message!r}"
    assert m.messages[-1][:2] == (ERROR, "logStatusError")
    return message


@pytest.fixture(scope="module")
def nx(model_description):
    return model_description.numberOfContinuousStates


@pytest.fixture(scope="module")
def states(model_description):
    """State names in state-vector order (the derivatives' `derivative`)."""
    return [d.variable.derivative.name for d in model_description.derivatives]


@pytest.fixture
def running(make_model, vr):
    """An ME instance in Continuous-Time Mode, rigid penstock, P_g = 0.9."""
    m = make_model()
    m.start(values={vr["P_g"]: 0.9}, integers={vr["penstock_model"]: RIGID})
    return m


def array(n, values=()):
    a = (Real * n)(*values)
    return a


def get_x(m, nx):
    x = array(nx)
    m.getContinuousStates(x, nx)
    return list(x)


def get_dx(m, nx):
    dx = array(nx)
    m.getDerivatives(dx, nx)
    return list(dx)


# ---------------------------------------------------------------------------
# The modelDescription


def test_both_interfaces_share_the_model_identifier(model_description):
    me, cs = model_description.modelExchange, model_description.coSimulation
    assert me is not None and cs is not None
    assert me.modelIdentifier == cs.modelIdentifier == "VSHP"
    assert me.providesDirectionalDerivative and cs.providesDirectionalDerivative
    assert me.canGetAndSetFMUstate and me.canSerializeFMUstate
    assert me.canNotUseMemoryManagementFunctions
    # The governor's switching functions (docs/model.md §6, D14), then the pump's (§16).
    assert model_description.numberOfEventIndicators == 9


def test_every_derivative_is_declared(model_description, states):
    variables = model_description.modelVariables
    derivatives = [v for v in variables if v.derivative is not None]
    assert len(derivatives) == model_description.numberOfContinuousStates == 25
    assert [d.variable for d in model_description.derivatives] == derivatives
    for d in derivatives:
        assert d.name == f"der_{d.derivative.name}"
        assert d.causality == "local" and d.initial == "calculated"
    assert states[:4] == ["omega", "x_st", "q_hr", "g"]
    initial = {u.variable.name for u in model_description.initialUnknowns}
    assert set(states) <= initial and {d.name for d in derivatives} <= initial


def test_generator_fmu_claims_no_model_exchange(tmp_path):
    path = ROOT / "target" / "fmu" / "Generator.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo build --release` first")
    md = read_model_description(str(path))
    assert md.modelExchange is None and md.derivatives == []
    assert not md.coSimulation.providesDirectionalDerivative
    # Its binary exports the ME functions (same layer) but refuses ME instances.
    s = FMU2SlaveLogged(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=str(tmp_path)),
                        modelIdentifier="Generator", instanceName="gen")
    c = s.fmi2Instantiate(b"gen", fmi2ModelExchange, md.guid.encode(), b"file:///nowhere",
                          ctypes.byref(s.log_callbacks), 0, 0)
    assert c is None
    assert "supports only fmi2CoSimulation" in s.last_message()
    s.freeLibrary()


# ---------------------------------------------------------------------------
# Instantiation and the state machine


def test_instantiate_model_exchange(make_model, nx):
    m = make_model()
    nominals = array(nx)
    m.getNominalsOfContinuousStates(nominals, nx)  # allowed when instantiated
    assert list(nominals) == [1.0] * nx


def test_legal_sequence(make_model, vr, nx):
    m = make_model()
    m.setupExperiment(startTime=0.0)
    m.enterInitializationMode()
    m.setInteger([vr["penstock_model"]], [LUMPED_TANH])
    m.setReal([vr["P_g"]], [0.6])
    m.exitInitializationMode()
    assert m.newDiscreteStates() == (False, False, False, False, False, 0.0)
    m.enterContinuousTimeMode()
    m.setTime(0.1)
    x = get_x(m, nx)
    dx = get_dx(m, nx)
    assert all(math.isfinite(v) for v in x + dx)
    # Started in equilibrium: the derivatives vanish.
    assert max(abs(v) for v in dx) < 1e-9, dx
    assert m.completedIntegratorStep() == (False, False)
    m.enterEventMode()
    m.enterEventMode()  # allowed again in Event Mode
    m.setReal([vr["P_g"]], [0.7])
    m.setReal([vr["k_p"]], [2.0])  # tunable: Event Mode only
    assert m.newDiscreteStates()[:4] == (False, False, False, False)
    m.enterContinuousTimeMode()
    assert get_dx(m, nx)[0] != 0.0, "P_g changed: d(omega)/dt must not vanish"
    m.terminate()
    assert get_x(m, nx) == x  # getters stay allowed when terminated


@pytest.mark.parametrize("call, func, state", [
    (lambda m: m.enterEventMode(), "fmi2EnterEventMode", "Instantiated"),
    (lambda m: m.setTime(0.0), "fmi2SetTime", "Instantiated"),
    (lambda m: m.enterContinuousTimeMode(), "fmi2EnterContinuousTimeMode", "Instantiated"),
    (lambda m: m.completedIntegratorStep(), "fmi2CompletedIntegratorStep", "Instantiated"),
    (lambda m: m.newDiscreteStates(), "fmi2NewDiscreteStates", "Instantiated"),
])
def test_me_function_before_initialisation(make_model, call, func, state):
    m = make_model()
    refused(m, lambda: call(m), func, state)


def test_get_derivatives_in_initialisation_mode(make_model, nx):
    m = make_model()
    m.setupExperiment(startTime=0.0)
    m.enterInitializationMode()
    refused(m, lambda: get_dx(m, nx), "fmi2GetDerivatives", "InitializationMode")


def test_event_mode_refusals(make_model, vr, nx):
    m = make_model()
    m.setupExperiment(startTime=0.0)
    m.enterInitializationMode()
    m.setInteger([vr["penstock_model"]], [RIGID])
    m.exitInitializationMode()
    refused(m, lambda: m.setContinuousStates(array(nx), nx), "fmi2SetContinuousStates", "EventMode")


@pytest.mark.parametrize("call, func", [
    (lambda m: m.completedIntegratorStep(), "fmi2CompletedIntegratorStep"),
    (lambda m: m.setContinuousStates(array(25), 25), "fmi2SetContinuousStates"),
])
def test_continuous_time_functions_in_event_mode(running, call, func):
    running.enterEventMode()
    refused(running, lambda: call(running), func, "EventMode")


def test_new_discrete_states_in_continuous_time_mode(running):
    refused(running, running.newDiscreteStates, "fmi2NewDiscreteStates", "ContinuousTimeMode")


def test_exit_initialisation_twice(running):
    refused(running, running.exitInitializationMode, "fmi2ExitInitializationMode",
            "ContinuousTimeMode")


def raw(m, name, argtypes, *args):
    """Calls the FMU's C function `name` directly (FMU2Model has no CS wrappers)."""
    f = getattr(m.dll, name)
    f.argtypes = [ctypes.c_void_p] + argtypes
    f.restype = ctypes.c_int
    return f(m.component, *args)


@pytest.mark.parametrize("name, argtypes, args", [
    ("fmi2DoStep", [Real, Real, ctypes.c_int], (0.0, 0.01, 1)),
    ("fmi2GetRealStatus", [ctypes.c_int, ctypes.POINTER(Real)], (2, ctypes.pointer(Real()))),
    ("fmi2SetRealInputDerivatives",
     [ctypes.POINTER(ctypes.c_uint), ctypes.c_size_t, ctypes.POINTER(ctypes.c_int),
      ctypes.POINTER(Real)],
     ((ctypes.c_uint * 1)(0), 1, (ctypes.c_int * 1)(1), array(1, [0.0]))),
])
def test_co_simulation_function_in_model_exchange(running, name, argtypes, args):
    assert raw(running, name, argtypes, *args) == ERROR
    message = running.last_message()
    for w in (name, "ContinuousTimeMode", "a Co-Simulation function",
              "this is a Model Exchange instance"):
        assert w in message, message


def test_model_exchange_function_in_co_simulation(make_slave):
    s = make_slave()
    s.start()
    status = raw(s, "fmi2GetDerivatives", [ctypes.POINTER(Real), ctypes.c_size_t], array(25), 25)
    assert status == ERROR
    message = s.last_message()
    for w in ("fmi2GetDerivatives", "StepComplete", "a Model Exchange function",
              "this is a Co-Simulation instance"):
        assert w in message, message


def test_status_functions_refused_when_terminated(running):
    running.terminate()
    status = raw(running, "fmi2GetBooleanStatus", [ctypes.c_int, ctypes.POINTER(ctypes.c_int)],
                 3, ctypes.pointer(ctypes.c_int()))
    assert status == ERROR
    assert "fmi2GetBooleanStatus" in running.last_message()
    assert "Terminated" in running.last_message()


def test_fmu_state_of_the_other_interface_is_refused(running, make_slave):
    blob = running.serializeFMUstate(running.getFMUstate())
    s = make_slave()
    state = s.deSerializeFMUstate(blob)
    refused(s, lambda: s.setFMUstate(state), "fmi2SetFMUstate",
            "Model Exchange instance", "Co-Simulation instance")


def test_fmu_state_round_trip(running, nx):
    state = running.getFMUstate()
    x = get_x(running, nx)
    moved = list(x)
    moved[0] += 0.01
    running.setContinuousStates(array(nx, moved), nx)
    assert get_x(running, nx) == moved
    running.setFMUstate(state)
    assert get_x(running, nx) == x
    running.setFMUstate(running.deSerializeFMUstate(running.serializeFMUstate(state)))
    assert get_x(running, nx) == x


# ---------------------------------------------------------------------------
# Setting variables


@pytest.mark.parametrize("name", ["omega", "x_i"])
def test_set_state_variable_is_refused(running, vr, name):
    refused(running, lambda: running.setReal([vr[name]], [1.0]), "fmi2SetReal", name,
            "ContinuousTimeMode", "fmi2SetContinuousStates")


def test_set_input_in_continuous_time_mode(running, vr, nx):
    before = get_dx(running, nx)
    running.setReal([vr["P_g"]], [0.8])
    assert running.getReal([vr["P_g"]]) == [0.8]
    assert get_dx(running, nx)[0] > before[0], "less load: the rotor accelerates"


def test_tunable_parameter_only_in_event_mode(running, vr):
    refused(running, lambda: running.setReal([vr["k_p"]], [2.0]), "fmi2SetReal", "k_p",
            "tunable", "ContinuousTimeMode")


def test_fixed_parameter_in_event_mode(running, vr):
    running.enterEventMode()
    refused(running, lambda: running.setReal([vr["T_w"]], [2.0]), "fmi2SetReal", "T_w", "fixed",
            "EventMode")


def test_set_integer_in_continuous_time_mode(running, vr):
    refused(running, lambda: running.setInteger([vr["solver"]], [2]), "fmi2SetInteger",
            "ContinuousTimeMode")


# ---------------------------------------------------------------------------
# Continuous states: argument checks, round trip, nominals


@pytest.mark.parametrize("penstock, active", [(RIGID, 7), (LUMPED_TANH, 11)],
                         ids=["rigid", "lumped_tanh"])
def test_continuous_states_round_trip(make_model, vr, nx, states, penstock, active):
    """Exact for the states the configuration uses (7 plant states, plus
    2n+2 = 4 tanh states of order 1); the unused ones stay 0, with derivative 0."""
    m = make_model()
    m.start(values={vr["P_g"]: 0.9}, integers={vr["penstock_model"]: penstock})
    x = get_x(m, nx)
    assert len(x) == nx == len(states)
    assert x[active:] == [0.0] * (nx - active)
    moved = [v + 1e-3 * (i + 1) for i, v in enumerate(x)]
    m.setContinuousStates(array(nx, moved), nx)
    assert get_x(m, nx) == moved[:active] + [0.0] * (nx - active)
    assert get_dx(m, nx)[active:] == [0.0] * (nx - active)
    m.setContinuousStates(array(nx, x), nx)
    assert get_x(m, nx) == x


def test_states_match_their_variables(running, nx, states, vr):
    """Each state is readable by fmi2GetReal under its own name."""
    x = get_x(running, nx)
    by_name = running.getReal([vr[n] for n in states])
    for name, a, b in zip(states, x, by_name):
        assert a == pytest.approx(b, rel=1e-12, abs=1e-15), name


def test_nominals(running, nx, states):
    """1 (per unit) except the Euler flow behind the opening, whose nominal is
    the threshold opening_qs (1e-3): hosts scale their absolute tolerance by
    it, and near closure the flow is of the order of the opening
    (docs/model.md §4.5). This used to be 1 for every state; it changed with
    the closure treatment, which needs the flow integrated to its own scale."""
    nominals = array(nx, [0.0] * nx)
    running.getNominalsOfContinuousStates(nominals, nx)
    flow = states.index("x_flow")
    assert list(nominals) == [1e-3 if i == flow else 1.0 for i in range(nx)]


@pytest.mark.parametrize("func", ["fmi2GetContinuousStates", "fmi2GetDerivatives",
                                  "fmi2SetContinuousStates",
                                  "fmi2GetNominalsOfContinuousStates"])
def test_wrong_nx(running, nx, func):
    refused(running, lambda: getattr(running, func)(running.component, array(nx - 1), nx - 1),
            func, f"nx = {nx - 1}", f"{nx} continuous states")


@pytest.mark.parametrize("func", ["fmi2GetContinuousStates", "fmi2GetDerivatives",
                                  "fmi2SetContinuousStates",
                                  "fmi2GetNominalsOfContinuousStates"])
def test_null_state_vector(running, nx, func):
    refused(running, lambda: getattr(running, func)(running.component, None, nx), func, "null")


def test_non_finite_state_is_refused(running, nx, states):
    x = get_x(running, nx)
    x[2] = math.nan
    refused(running, lambda: running.setContinuousStates(array(nx, x), nx),
            "fmi2SetContinuousStates", states[2], "NaN")


def test_event_indicators(running):
    z = array(9)
    running.getEventIndicators(z, 9)
    assert all(math.isfinite(v) for v in z)
    refused(running, lambda: running.fmi2GetEventIndicators(running.component, None, 9),
            "fmi2GetEventIndicators", "null")
    for ni in (0, 1, 10):
        refused(running, lambda: running.getEventIndicators(array(max(ni, 1)), ni),
                "fmi2GetEventIndicators", f"ni = {ni}", "9 event indicators")


def test_set_time_not_finite(running):
    refused(running, lambda: running.setTime(math.inf), "fmi2SetTime", "inf")


# ---------------------------------------------------------------------------
# Travelling wave: the lumped tanh of the highest order stands in for it


def test_travelling_wave_runs_as_the_highest_lumped_tanh(make_model, vr, nx):
    """The default penstock is accepted; all 18 tanh states of order 8 are used."""
    m = make_model(loggingOn=True)
    m.setupExperiment(startTime=0.0)
    m.enterInitializationMode()
    assert m.getInteger([vr["penstock_model"]]) == [TRAVELLING_WAVE]  # the default
    m.setReal([vr["P_g"]], [0.9])
    m.exitInitializationMode()
    logged = " ".join(text for _, _, text in m.messages)
    assert "travelling-wave penstock" in logged and "lumped tanh of order 8" in logged
    while m.newDiscreteStates()[0]:
        pass
    m.enterContinuousTimeMode()
    x = get_x(m, nx)
    assert x[7] != 0.0, "first tanh section loaded by the steady flow"
    # At rest: every derivative vanishes (the stand-in starts in equilibrium).
    assert max(abs(d) for d in get_dx(m, nx)) < 1e-12


def test_travelling_wave_is_fine_in_co_simulation(make_slave):
    s = make_slave()
    s.start()
    s.doStep(0.0, 0.01)


def s1_input(stop):
    """S1: P_g 0.5 -> 0.9 at 5 s."""
    rows = [(0.0, 0.5), (5.0, 0.5), (5.0, 0.9), (stop, 0.9)]
    return np.array([(t, p, 1.0, 1.0) for t, p in rows],
                    dtype=[("time", float), ("P_g", float), ("omega_ref", float),
                           ("omega_shaft", float)])


def test_model_exchange_with_no_start_values_runs_300_s(fmu_path):
    """What the FMU Compliance Checker and the cross-check rules do: ME with
    every default (no start values), FMPy's CVode, the default experiment."""
    r = simulate_fmu(fmu_path, fmi_type="ModelExchange", output=["omega", "g", "h"])
    assert r["time"][-1] == pytest.approx(300.0)
    assert finite_columns(r, ["omega", "g", "h"])
    # P_g holds its start value: the equilibrium holds for the whole run.
    assert np.max(np.abs(r["omega"] - 1.0)) < 1e-9


@pytest.mark.parametrize("turbine", TURBINES)
def test_model_exchange_default_penstock_follows_the_travelling_wave(fmu_path, turbine):
    """S1 with the default penstock, ME (lumped tanh of order 8) against CS
    (the travelling wave itself). Measured: 3e-4 pu in omega, 2e-3 in P_m,
    4e-3 in h (the wave's steep fronts after the step, beyond the stand-in's
    4 Hz band), a model difference; the bounds leave a factor of ~2.5."""
    stop = 300.0
    common = dict(stop_time=stop, output_interval=0.01, input=s1_input(stop),
                  start_values={"turbine_model": TURBINES[turbine]}, relative_tolerance=1e-8,
                  output=["omega", "P_m", "g", "h"])
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", **common)
    cs = simulate_fmu(fmu_path, fmi_type="CoSimulation", **common)
    me = me[np.r_[np.diff(me["time"]) > 1e-9, True]]
    # FMPy also records the governor's state events (D14): keep the grid.
    on_grid = np.abs(me["time"] / 0.01 - np.round(me["time"] / 0.01)) < 1e-6
    me = me[on_grid]
    assert len(me) == len(cs)
    for k, bound in [("omega", 1e-3), ("P_m", 5e-3), ("g", 1e-3), ("h", 1e-2)]:
        err = np.max(np.abs(me[k] - cs[k]))
        assert err < bound, f"{k}: max |ME - CS| = {err:.3g}"


def finite_columns(r, names):
    return all(np.all(np.isfinite(r[n])) for n in names)


# ---------------------------------------------------------------------------
# fmi2GetDirectionalDerivative: the layer's checks (the values are the lead's
# test against finite differences)


def dd(m, unknowns, knowns, seed):
    return m.getDirectionalDerivative(unknowns, knowns, seed)


def test_directional_derivative_accepted(running, vr):
    out = dd(running, [vr["der_omega"], vr["P_m"], vr["omega"]], [vr["omega"], vr["P_g"]], [1.0, 0.0])
    assert all(math.isfinite(v) for v in out)
    assert out[2] == 1.0  # d(omega)/d(omega)


@pytest.mark.parametrize("unknown, kind", [("Q_R", "parameter"), ("P_g", "input"),
                                           ("Z_0", "calculated parameter")])
def test_directional_derivative_bad_unknown(running, vr, unknown, kind):
    refused(running, lambda: dd(running, [vr[unknown]], [vr["omega"]], [1.0]),
            "fmi2GetDirectionalDerivative", "vUnknown_ref", unknown, kind)


@pytest.mark.parametrize("known, kind", [("k_p", "parameter"), ("P_m", "output"),
                                         ("der_omega", "state derivative")])
def test_directional_derivative_bad_known(running, vr, known, kind):
    refused(running, lambda: dd(running, [vr["der_omega"]], [vr[known]], [1.0]),
            "fmi2GetDirectionalDerivative", "vKnown_ref", known, kind)


def test_directional_derivative_unknown_vr(running, vr):
    refused(running, lambda: dd(running, [99999], [vr["omega"]], [1.0]),
            "fmi2GetDirectionalDerivative", "99999")
    refused(running, lambda: dd(running, [vr["turbine_model"]], [vr["omega"]], [1.0]),
            "fmi2GetDirectionalDerivative", "turbine_model", "Integer")


def test_directional_derivative_non_finite_seed(running, vr):
    refused(running, lambda: dd(running, [vr["der_omega"]], [vr["omega"]], [math.nan]),
            "fmi2GetDirectionalDerivative", "dvKnown", "NaN")


def test_directional_derivative_null_pointer(running, vr):
    refused(running, lambda: running.fmi2GetDirectionalDerivative(
        running.component, None, 1, (ctypes.c_uint * 1)(vr["omega"]), 1, array(1, [1.0]),
        array(1)), "fmi2GetDirectionalDerivative", "vUnknown_ref", "null")


def test_directional_derivative_before_initialisation(make_model, vr):
    m = make_model()
    refused(m, lambda: dd(m, [vr["der_omega"]], [vr["omega"]], [1.0]),
            "fmi2GetDirectionalDerivative", "Instantiated")


def test_directional_derivative_in_co_simulation(make_slave, vr):
    s = make_slave()
    s.start(inputs={vr["P_g"]: 0.9})
    out = s.getDirectionalDerivative([vr["P_m"]], [vr["P_g"]], [1.0])
    assert math.isfinite(out[0])
    with pytest.raises(FMICallException):
        s.getDirectionalDerivative([vr["P_m"]], [vr["T_w"]], [1.0])
    assert "vKnown_ref" in s.last_message() and "T_w" in s.last_message()


# ---------------------------------------------------------------------------
# CVode through FMPy against the FMU's own Co-Simulation integrator

COMPARED = ["omega", "P_m", "g", "h", "q"]
STOP, DT = 30.0, 0.01
# Both integrators (CVode; the FMU's adaptive Dormand-Prince) at relative
# tolerance 1e-10. The largest difference measured over these cases is
# 4e-6 pu (h, lumped tanh, Euler turbine, late in the run, where the phase
# error of the water-hammer oscillation has accumulated); it scales with the
# tolerance (1e-4 at 1e-8), so it is integration error, not a model
# difference. The bound leaves a factor of ~10.
RTOL, TOLERANCE = 1e-10, 5e-5


def s2_input():
    """S2: P_g 0.9 -> 0.3 at 5 s."""
    rows = [(0.0, 0.9), (5.0, 0.9), (5.0, 0.3), (STOP, 0.3)]
    return np.array([(t, p, 1.0, 1.0) for t, p in rows],
                    dtype=[("time", float), ("P_g", float), ("omega_ref", float),
                           ("omega_shaft", float)])


@pytest.mark.parametrize("turbine", TURBINES)
@pytest.mark.parametrize("penstock, R_p", [(RIGID, 0.0), (LUMPED_TANH, 0.0), (RIGID, 0.05)],
                         ids=["rigid", "lumped_tanh", "rigid-droop"])
def test_cvode_agrees_with_co_simulation(fmu_path, turbine, penstock, R_p):
    start = {"turbine_model": TURBINES[turbine], "penstock_model": penstock, "R_p": R_p}
    common = dict(stop_time=STOP, output_interval=DT, input=s2_input(), start_values=start,
                  output=COMPARED + ["P_avail"], relative_tolerance=RTOL)
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="CVode", **common)
    cs = simulate_fmu(fmu_path, fmi_type="CoSimulation", **common)
    # ME records the input event at 5 s twice (before and after): keep the after.
    me = me[np.r_[np.diff(me["time"]) > 1e-9, True]]
    # FMPy also records the governor's state events (D14): keep the grid.
    on_grid = np.abs(me["time"] / 0.01 - np.round(me["time"] / 0.01)) < 1e-6
    me = me[on_grid]
    assert len(me) == len(cs) == round(STOP / DT) + 1
    assert np.allclose(me["time"], cs["time"])
    i5 = int(np.searchsorted(cs["time"], 5.0))
    assert np.ptp(cs["omega"][i5:]) > 1e-3, "the transient must be visible"
    assert abs(me["P_m"][i5 - 1] - 0.9) < 1e-6 and abs(me["omega"][i5 - 1] - 1.0) < 1e-9
    for k in COMPARED + ["P_avail"]:
        err = np.max(np.abs(me[k] - cs[k]))
        assert err < TOLERANCE, f"{k}: max |ME - CS| = {err:.3g}"
    if R_p:
        # The droop holds the speed off the reference once the load is down.
        assert abs(cs["omega"][-1] - 1.0) > 0.01


def test_fixed_step_host_converges_to_co_simulation(fmu_path):
    """FMPy's forward Euler (a fixed-step ME host) on S1 with the rigid
    penstock: its error against the FMU's own adaptive CS run falls like the
    step (first order), 2e-4 pu in omega at 10 ms and 2e-5 at 1 ms measured.
    (An elastic penstock's lightly damped water-hammer modes grow under
    forward Euler at any practical step: docs/model.md, D16.)"""
    stop = 60.0
    common = dict(stop_time=stop, input=s1_input(stop), start_values={"penstock_model": RIGID},
                  output=["omega", "P_m", "g", "h"])
    cs = simulate_fmu(fmu_path, fmi_type="CoSimulation", output_interval=0.01,
                      relative_tolerance=1e-10, **common)
    errors = []
    for dt in (0.01, 0.001):
        me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="Euler", step_size=dt,
                          output_interval=dt, **common)
        me = me[np.r_[np.diff(me["time"]) > 1e-9, True]][::round(0.01 / dt)]
        assert len(me) == len(cs) and me["time"][-1] == pytest.approx(stop)
        errors.append(max(np.max(np.abs(me[k] - cs[k])) for k in ["omega", "P_m", "g", "h"]))
    assert errors[0] < 2e-3 and errors[1] < 2e-4, errors
    assert 5 < errors[0] / errors[1] < 20, f"not first order: {errors}"


def test_head_change_in_event_mode_is_a_step_of_the_tunnel_drive(make_model, vr, states):
    """h_0 1 -> 0.9 in Event Mode: the states stay, the tunnel's dq_hr/dt jumps
    by exactly -0.1/T_w2 (docs/model.md §12a), nothing else moves at once."""
    m = make_model()
    m.start(values={vr["P_g"]: 0.6}, integers={vr["penstock_model"]: RIGID})
    nx = len(states)
    x0, dx0 = get_x(m, nx), get_dx(m, nx)
    m.enterEventMode()
    m.setReal([vr["h_0"]], [0.9])
    assert m.newDiscreteStates()[:4] == (False, False, False, False)
    m.enterContinuousTimeMode()
    x1, dx1 = get_x(m, nx), get_dx(m, nx)
    assert x1 == x0
    k = states.index("q_hr")
    assert dx1[k] - dx0[k] == pytest.approx(-0.1 / 4.34, rel=1e-12)
    assert [d for i, d in enumerate(dx1) if i != k] == [d for i, d in enumerate(dx0) if i != k]


def test_cvode_agrees_with_co_simulation_on_the_droop_limit(fmu_path):
    """The fixed-speed unit with droop (external shaft, R_p = 0.05) driven
    beyond g_max by the grid speed 0.97 and back at 120 s: the governor
    slides on the limit with the droop's e (state events of the solved loop)
    in both interfaces. The samples at the two speed steps are left out:
    there one interface reports the output before the step, the other after
    (P_m and P_avail follow omega_shaft at once)."""
    rows = [(0.0, 1.0), (5.0, 1.0), (5.0, 0.97), (120.0, 0.97), (120.0, 1.0), (200.0, 1.0)]
    inp = np.array([(t, 0.5, 1.0, w) for t, w in rows],
                   dtype=[("time", float), ("P_g", float), ("omega_ref", float),
                          ("omega_shaft", float)])
    start = dict(turbine_model=TURBINES["ieee"], penstock_model=RIGID, shaft_model=2,
                 R_p=0.05, k_i=1.0)
    names = ["g", "g_ref", "P_m", "x_i", "P_avail"]
    common = dict(stop_time=200.0, output_interval=DT, input=inp, start_values=start,
                  output=names, relative_tolerance=RTOL)
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="CVode", **common)
    cs = simulate_fmu(fmu_path, fmi_type="CoSimulation", **common)
    me = me[np.r_[np.diff(me["time"]) > 1e-9, True]]
    me = me[np.abs(me["time"] / DT - np.round(me["time"] / DT)) < 1e-6]
    assert len(me) == len(cs) and np.allclose(me["time"], cs["time"])
    keep = np.ones(len(cs), bool)
    keep[[round(5.0 / DT), round(120.0 / DT)]] = False
    assert cs["g"][round(100.0 / DT)] == pytest.approx(1.0, abs=1e-9), "on the limit"
    for k in names:
        err = np.max(np.abs(me[k] - cs[k])[keep])
        assert err < TOLERANCE, f"{k}: max |ME - CS| = {err:.3g}"
