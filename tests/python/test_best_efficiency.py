"""The reservoir head h_0 (docs/model.md §12a) and the speed of best
efficiency (§12), through FMPy, against numbers found here: steady states
from scipy on the steady equations of §3-§4, the best speed by brute force
over the FMU's own equilibria, the settled end of a run."""

import math

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from scipy.optimize import brentq, fsolve

from vshp.fmu import FMU2ModelLogged, FMU2SlaveLogged
from vshp.reference import DEFAULTS, FMU_PATH, OUTPUTS, PENSTOCKS, TURBINES, Plant, eta_R

P = DEFAULTS
r, m = P["Q_Rt"] / P["Q_R"], P["H_R"] / P["H_Rt"]
_UNPACKED = {}


def in_initialisation(cls=FMU2SlaveLogged, name="t"):
    """A logging VSHP instance (`cls`: slave or ME model) in Initialization
    Mode, and the value references by name; one unpacked copy per session."""
    if not _UNPACKED:
        md = read_model_description(str(FMU_PATH))
        _UNPACKED.update(md=md, dir=extract(str(FMU_PATH)),
                         vr={v.name: v.valueReference for v in md.modelVariables})
    s = cls(guid=_UNPACKED["md"].guid, unzipDirectory=_UNPACKED["dir"],
            modelIdentifier="VSHP", instanceName=name)
    s.instantiate(loggingOn=True)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    return s, _UNPACKED["vr"]
F = P["f_p1"] + P["f_p2"]


def euler_steady(P_g, omega, h_0):
    """(g, q_t) of the Euler steady state delivering P_g at omega: the
    momentum equation at rest and the power, solved by scipy."""
    a1R, psi, xi, sigma = P["alpha_1R"], P["psi"], P["xi"], P["sigma"]

    def eqs(z):
        g, q_t = z
        kappa = g / r
        a1 = math.asin(min(kappa * math.sin(a1R), 1.0))
        m_s = xi * (q_t / kappa) * (math.cos(a1) + math.tan(a1R) * math.sin(a1))
        q = r * q_t
        head = m * (h_0 - F * q * q) - q_t * q_t / kappa ** 2 - sigma * (omega ** 2 - 1)
        power = q_t * (m_s - psi * omega) * omega / eta_R() - P_g
        return [head, power]

    g, q_t = fsolve(eqs, [0.6, 0.6], xtol=1e-12)
    assert np.abs(eqs([g, q_t])).max() < 1e-12
    return g, q_t


def euler_eta_h(P_g, omega, h_0):
    """eta_h = (m_s - psi*omega)*omega/h_t of that steady state."""
    g, q_t = euler_steady(P_g, omega, h_0)
    q = r * q_t
    h_t = m * (h_0 - F * q * q)
    return P_g * eta_R() / (q_t * h_t)


@pytest.mark.parametrize("h_0", [0.8, 1.2])
@pytest.mark.parametrize("penstock", ["rigid", "travelling_wave"])
def test_euler_steady_state_at_another_head(h_0, penstock):
    g, q_t = euler_steady(0.5, 1.0, h_0)
    q = r * q_t
    with Plant(FMU_PATH, dict(h_0=h_0, penstock_model=PENSTOCKS[penstock]),
               dict(P_g=0.5, omega_ref=1.0)) as p:
        got = dict(zip(OUTPUTS, p.get(OUTPUTS)))
    expect = dict(g=g, q_t=q_t, q=q, x_st=h_0 - P["f_p2"] * q * q, h_j=h_0 - P["f_p2"] * q * q,
                  h=h_0 - F * q * q, P_m=0.5,
                  eta_total=0.5 * eta_R() * r / (m * q * h_0))
    for k, v in expect.items():
        assert got[k] == pytest.approx(v, rel=1e-9, abs=1e-12), k


@pytest.mark.parametrize("h_0", [0.8, 1.2])
def test_ieee_and_hygov_steady_states_at_another_head(h_0):
    A_t, q_nl = P["A_t"], P["q_nl"]
    # IEEE on the waterway: q = g*sqrt(h), h = h_0 - F*q^2, P_m = A_t*h*(q - q_nl) at omega = 1.
    def ieee(g):
        q = g * math.sqrt(h_0 / (1 + F * g * g))
        return q, h_0 - F * q * q

    g = brentq(lambda g: A_t * ieee(g)[1] * (ieee(g)[0] - q_nl) - 0.5, 0.05, 1.0, xtol=1e-15)
    with Plant(FMU_PATH, dict(h_0=h_0, turbine_model=TURBINES["ieee"]), dict(P_g=0.5)) as p:
        assert p.get(["g", "q", "h"]) == pytest.approx([g, *ieee(g)], rel=1e-9)
    # Hygov: h = h_0 at rest, q = g*sqrt(h_0).
    g = (0.5 / (A_t * h_0) + q_nl) / math.sqrt(h_0)
    with Plant(FMU_PATH, dict(h_0=h_0, turbine_model=TURBINES["hygov"]), dict(P_g=0.5)) as p:
        got = p.get(["g", "q", "h", "h_j", "eta_total"])
    q = g * math.sqrt(h_0)
    assert got == pytest.approx([g, q, h_0, h_0, 0.5 * eta_R() * r / (m * q * h_0)], rel=1e-9)


@pytest.mark.parametrize("turbine", ["euler", "ieee", "hygov"])
def test_flat_200_s_at_head_0_8(turbine):
    with Plant(FMU_PATH, dict(h_0=0.8, turbine_model=TURBINES[turbine]), dict(P_g=0.6)) as p:
        _, Y = p.run(OUTPUTS, 200.0, 0.5)
    drift = np.abs(Y - Y[0]).max(axis=0)
    for k, d, y0 in zip(OUTPUTS, drift, Y[0]):
        assert d <= 1e-9 * (1 + abs(y0)), f"{k} drifted by {d:.3e}"


def test_linearised_ignores_the_head_with_a_warning():
    s, vr = in_initialisation()
    s.setInteger([vr["turbine_model"]], [TURBINES["linearised"]])
    s.setReal([vr["h_0"]], [0.8])
    s.exitInitializationMode()
    assert any(status == 1 and "h_0 = 0.8 was set but has no effect" in m
               for status, _, m in s.messages)
    names = ["g", "P_m", "eta_total", "h_j"]
    got = s.getReal([vr[n] for n in names])
    s.terminate()
    s.freeInstance()
    with Plant(FMU_PATH, dict(turbine_model=TURBINES["linearised"])) as p:
        assert got == list(p.get(names))


def _step_h0(dt, t_end=400.0):
    """Euler, travelling wave: h_0 1.0 -> 0.9 at t = 5 s, P_g = 0.6."""
    names = ["omega", "g", "q", "h", "x_st", "P_m"]
    with Plant(FMU_PATH, dict(), dict(P_g=0.6), tolerance=1e-9) as p:
        t, Y = p.run(names, t_end, dt, events={round(5.0 / dt): dict(h_0=0.9)})
    return t, dict(zip(names, Y.T))


def test_head_step_settles_at_the_new_equilibrium_independent_of_chopping():
    t, s = _step_h0(0.01)
    g, q_t = euler_steady(0.6, 1.0, 0.9)
    assert s["q"][-1] == pytest.approx(r * q_t, abs=1e-6)
    assert s["g"][-1] == pytest.approx(g, abs=1e-6)
    assert s["omega"][-1] == pytest.approx(1.0, abs=1e-6)
    # The head fell at once at the tunnel's end, not at the turbine: a real transient.
    assert s["x_st"][520:].min() < s["x_st"][-1] - 1e-3
    # The step is an event of the wave history: a coarser communication grid
    # gives the same trajectory to the solver's tolerance.
    t5, s5 = _step_h0(0.05)
    k = np.arange(0, len(t), 5)
    for n in s:
        assert np.abs(s[n][k] - s5[n]).max() < 1e-6, n


@pytest.mark.parametrize("name, value", [("h_0", 0.4), ("h_0", 1.6), ("h_0", float("nan")),
                                         ("omega_ref_rate", 0.0)])
def test_out_of_range_values_are_refused(name, value):
    s, vr = in_initialisation()
    s.exitInitializationMode()
    s.doStep(0.0, 0.01)
    before = s.getReal([vr["h_0"], vr["omega_ref_rate"], vr["q"]])
    with pytest.raises(FMICallException):
        s.setReal([vr[name]], [value])
    assert name in s.last_message() and "range" in s.last_message()
    assert s.getReal([vr["h_0"], vr["omega_ref_rate"], vr["q"]]) == before
    s.freeInstance()


def test_empty_search_range_is_refused_at_initialisation():
    s, vr = in_initialisation()
    s.setReal([vr["omega_best_min"], vr["omega_best_max"]], [1.1, 1.0])
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    assert "omega_best_min = 1.1 must be below omega_best_max = 1" in s.last_message()
    s.freeInstance()


# --- The speed of best efficiency -------------------------------------------

def fmu_eta_h(P_g, omega, h_0):
    """eta_h of the FMU's own equilibrium start at (P_g, omega_ref = omega);
    -inf where the FMU finds no equilibrium (P_g beyond reach at omega)."""
    s, vr = in_initialisation(name="eq")
    try:
        s.setInteger([vr["penstock_model"]], [PENSTOCKS["rigid"]])
        s.setReal([vr["h_0"], vr["P_g"], vr["omega_ref"]], [h_0, P_g, omega])
        s.exitInitializationMode()
        return s.getReal([vr["eta_h"]])[0]
    except FMICallException:
        return -math.inf
    finally:
        s.freeInstance()


def brute_force_best(P_g, h_0):
    """argmax of eta_h over the FMU's equilibria: a 0.01 grid, a 5e-4 grid
    around its best, and the vertex of the parabola through the best five."""
    coarse = np.arange(0.80, 1.2001, 0.01)
    w0 = coarse[np.argmax([fmu_eta_h(P_g, w, h_0) for w in coarse])]
    fine = w0 + np.arange(-20, 21) * 5e-4
    eta = np.array([fmu_eta_h(P_g, w, h_0) for w in fine])
    k = int(np.clip(np.argmax(eta), 2, len(fine) - 3))
    a, b, _ = np.polyfit(fine[k - 2:k + 3] - fine[k], eta[k - 2:k + 3], 2)
    return fine[k] - b / (2 * a)


@pytest.mark.parametrize("h_0", [0.8, 1.0, 1.1])
@pytest.mark.parametrize("P_g", [0.3, 0.6, 0.75])
def test_omega_best_agrees_with_a_brute_force_search(P_g, h_0):
    with Plant(FMU_PATH, dict(h_0=h_0), dict(P_g=P_g)) as p:
        omega_best = p.get(["omega_best"])[0]
    assert abs(omega_best - brute_force_best(P_g, h_0)) < 1e-4


def test_best_efficiency_start_is_an_efficiency_maximum():
    params = dict(speed_reference=2, h_0=0.8)
    with Plant(FMU_PATH, params, dict(P_g=0.5)) as p:
        omega, eta_h, omega_best, omega_set = p.get(["omega", "eta_h", "omega_best", "omega_set"])
        _, Y = p.run(OUTPUTS, 100.0, 1.0)
    assert omega == omega_best == omega_set
    assert np.abs(Y - Y[0]).max() < 1e-9
    for dw in (-0.02, 0.02):
        assert fmu_eta_h(0.5, omega + dw, 0.8) < eta_h
    # At 80 % head the best speed is well below nominal (docs/model.md §12a).
    assert 0.9 < omega < 0.96


def test_power_step_ends_at_the_new_best_speed_through_the_rate_limit():
    names = ["omega", "omega_set", "omega_best", "P_m", "eta_h"]
    dt = 0.1
    # The governor mode (about 0.02 Hz) takes some 1000 s to settle to 1e-7.
    with Plant(FMU_PATH, dict(speed_reference=2, h_0=0.8), dict(P_g=0.5), tolerance=1e-9) as p:
        t, Y = p.run(names, 1500.0, dt, events={round(5.0 / dt): dict(P_g=0.65)})
    s = dict(zip(names, Y.T))
    target = brute_force_best(0.65, 0.8)
    assert abs(s["omega_best"][-1] - target) < 1e-4
    assert s["omega_set"][-1] == s["omega_best"][-1]
    assert abs(s["omega"][-1] - s["omega_best"][-1]) < 1e-6
    assert s["P_m"][-1] == pytest.approx(0.65, abs=1e-6)
    # The reference moves at 0.01 pu/s, never faster, and arrives when the gap says.
    rate = np.diff(s["omega_set"]) / dt
    assert np.abs(rate).max() <= 0.01 * (1 + 1e-9)
    gap = abs(s["omega_best"][-1] - s["omega_set"][0])
    arrived = t[np.argmax(s["omega_set"] == s["omega_set"][-1])]
    assert arrived == pytest.approx(5.0 + gap / 0.01, abs=dt)


@pytest.mark.parametrize("speed_reference", [1, 2])
@pytest.mark.parametrize("penstock", list(PENSTOCKS))
def test_state_restore_continues_bit_for_bit(speed_reference, penstock):
    params = dict(speed_reference=speed_reference, h_0=0.8, penstock_model=PENSTOCKS[penstock])
    with Plant(FMU_PATH, params, dict(P_g=0.5)) as p:
        p.set(dict(P_g=0.7))
        p.run(["omega"], 1.0, 0.1)          # with speed_reference = 2 the reference ramps now
        state = p.slave.serializeFMUstate(p.slave.getFMUstate())
        _, first = p.run(["omega", "omega_set", "g"], 3.0, 0.1)
        p.slave.setFMUstate(p.slave.deSerializeFMUstate(state))
        p.t = 1.0
        _, again = p.run(["omega", "omega_set", "g"], 3.0, 0.1)
    assert np.array_equal(first, again)


def test_model_exchange_refuses_the_best_efficiency_reference():
    me, vr = in_initialisation(FMU2ModelLogged)
    me.setInteger([vr["speed_reference"], vr["penstock_model"]], [2, PENSTOCKS["rigid"]])
    with pytest.raises(FMICallException):
        me.exitInitializationMode()
    assert "speed_reference = 1" in me.last_message()
    me.freeInstance()
