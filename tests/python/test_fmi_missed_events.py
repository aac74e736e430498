"""A Model Exchange host that ignores state events is told so: a plain
forward-Euler host on fmi2GetDerivatives, driven through the FMU's C
functions, that never enters Event Mode at a sign change of an event
indicator is warned exactly once through its logger; the same host handling
the events (indicators checked after each completed step, Event Mode,
fmi2NewDiscreteStates, back to continuous time) is not, nor are FMPy's
CVode and Euler hosts, nor is the ignoring host on a run where no indicator
changes sign. The same host through the FMI 3.0 archive is warned in FMI
3.0's names."""

import ctypes
import re

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Model

import vshp

RIGID = 1
WARNING = 1
DT = 0.01
Real = ctypes.c_double


@pytest.fixture
def euler(model_description, vr):
    return lambda m, steps, handle_events: run_euler(m, model_description, vr, steps,
                                                    handle_events)


def run_euler(m, md, vr, steps, handle_events, stop=40.0):
    """Forward Euler from P_g = 0.5, `steps` of P_g as (time, value) set as
    the host reaches them; the largest omega and the number of sign changes."""
    nx, nz = md.numberOfContinuousStates, md.numberOfEventIndicators
    m.start(values={vr["P_g"]: 0.5}, integers={vr["penstock_model"]: RIGID})
    x, dx, z = (Real * nx)(), (Real * nx)(), (Real * nz)()

    def signs():
        m.getEventIndicators(z, nz)
        return [v > 0 for v in z]

    before, changes, omega_max = signs(), 0, 0.0
    for n in range(1, round(stop / DT) + 1):
        t = n * DT
        for t_step, p in steps:
            if abs(t - t_step) < DT / 2:
                m.setReal([vr["P_g"]], [p])
        m.getContinuousStates(x, nx)
        m.getDerivatives(dx, nx)
        m.setTime(t)
        m.setContinuousStates((Real * nx)(*(a + DT * b for a, b in zip(x, dx))), nx)
        m.completedIntegratorStep()
        now = signs()
        if now != before:
            changes += 1
            if handle_events:
                m.enterEventMode()
                while m.newDiscreteStates()[0]:
                    pass
                m.enterContinuousTimeMode()
                now = signs()
        before = now
        omega_max = max(omega_max, m.getReal([vr["omega"]])[0])
    return omega_max, changes


def warnings(m):
    return [text for status, _, text in m.messages if status == WARNING]


class FMU3ModelAsHost(FMU3Model):
    """FMI 3.0 Model Exchange under the names run_euler calls (those of
    vshp.fmu.FMU2ModelLogged), keeping its log messages."""

    def instantiate(self):
        self.messages = []
        super().instantiate(logMessage=lambda _env, status, cat, msg: self.messages.append(
            (status, cat, msg.decode())))

    def start(self, values=None, integers=None):
        self.enterInitializationMode(startTime=0.0)
        if values:
            self.setFloat64(list(values), list(values.values()))
        if integers:
            self.setInt32(list(integers), list(integers.values()))
        self.exitInitializationMode()
        while self.updateDiscreteStates()[0]:
            pass
        self.enterContinuousTimeMode()

    def getDerivatives(self, dx, nx):
        return self.getContinuousStateDerivatives(dx, nx)

    def newDiscreteStates(self):
        return self.updateDiscreteStates()

    def setReal(self, vrs, values):
        return self.setFloat64(vrs, values)

    def getReal(self, vrs):
        return self.getFloat64(vrs)


# The load beyond what the plant delivers, then back: the opening reference
# runs into g_max and the anti-windup must hold the integrator, or it winds up
# and the opening closes late (omega peaks 0.1 pu higher, measured).
OVERLOAD = [(5.0, 1.0), (15.0, 0.5)]


def test_a_host_that_ignores_state_events_is_warned_once(make_model, euler):
    m = make_model()
    omega_ignored, changes = euler(m, OVERLOAD, handle_events=False)
    assert changes >= 2
    [w] = warnings(m)
    assert re.match(r"fmi2CompletedIntegratorStep: event indicator z\[[0-8]\] ", w), w
    for words in ("changed sign between t = ", "without fmi2EnterEventMode: this host does "
                  "not handle state events", "results can be wrong", "Co-Simulation"):
        assert words in w, f"{words!r} not in {w!r}"
    assert "kink" in w or "anti-windup" in w, "the governor's switch is named"

    handled = make_model("handled")
    omega_handled, changes = euler(handled, OVERLOAD, handle_events=True)
    assert changes >= 2
    assert warnings(handled) == []
    assert omega_ignored - omega_handled > 0.05, "ignoring the events gets it wrong"


@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_fmpy_handles_the_events_and_is_not_warned(fmu_path, solver):
    """FMPy's hosts locate the sign changes (CVode's root finding) or enter
    Event Mode at the step where one shows (its Euler), completing the step
    first: neither is warned."""
    rows, p_before = [(0.0, 0.5)], 0.5
    for t, p in OVERLOAD:
        rows += [(t, p_before), (t, p)]
        p_before = p
    rows.append((40.0, p_before))
    inputs = np.array([(t, p, 1.0, 1.0) for t, p in rows],
                      dtype=[("time", float), ("P_g", float), ("omega_ref", float),
                             ("omega_shaft", float)])
    messages = []
    simulate_fmu(fmu_path, fmi_type="ModelExchange", solver=solver, stop_time=40.0,
                 input=inputs, start_values={"penstock_model": RIGID}, output=["omega"],
                 output_interval=DT, step_size=DT,
                 logger=lambda _env, _name, status, _cat, text: messages.append((status, text)))
    assert [m for m in messages if m[0] == WARNING] == []


def test_no_warning_when_no_indicator_changes_sign(make_model, euler):
    m = make_model()
    assert euler(m, [(5.0, 0.55)], handle_events=False)[1] == 0
    assert warnings(m) == []


def test_an_fmi3_host_that_ignores_state_events_is_warned_in_fmi3_names(euler, tmp_path):
    path = str(vshp.fmu_path("VSHP").parent / "fmi3" / "VSHP.fmu")
    md = read_model_description(path)
    m = FMU3ModelAsHost(guid=md.instantiationToken,
                        unzipDirectory=extract(path, unzipdir=str(tmp_path)),
                        modelIdentifier=md.modelExchange.modelIdentifier, instanceName="vshp3-me")
    m.instantiate()
    try:
        _, changes = euler(m, OVERLOAD, handle_events=False)
        assert changes >= 2
        [w] = warnings(m)
        assert re.match(r"fmi3CompletedIntegratorStep: event indicator event_indicator_[1-9] ", w), w
        for words in ("without fmi3EnterEventMode: this host does not handle state events",
                      "call fmi3EnterEventMode and fmi3UpdateDiscreteStates there"):
            assert words in w, f"{words!r} not in {w!r}"
        assert "fmi2" not in w
    finally:
        m.freeInstance()
