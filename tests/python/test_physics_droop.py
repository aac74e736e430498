"""Permanent droop R_p (docs/model.md §6) and the available power P_avail
(§7.2), through FMPy, against steady states solved here by scipy on the
steady equations of §3-§4 (vshp.reference.steady_power), not read from the FMU."""

import math

import numpy as np
import pytest
from scipy.optimize import fsolve

from vshp.reference import (DEFAULTS, TURBINES, Plant, largest_steady_power, opening_for,
                         steady_power)

R_P = 0.05
EXTERNAL = 2
# On the external shaft the droop loop settles with the rate
# k_i*R_p/(1 + k_p*R_p) (about 0.008 1/s at the default k_i): a faster
# integrator lets a run of a few hundred seconds come to rest to far below
# the 1e-6 checked. (On the internal shaft k_i = 1 is unstable with the
# default k_p, k_d; the default gains settle there within 500 s.)
K_I = 1.0
# The steady states do not depend on the penstock model; the rigid one comes
# to rest to rounding (the lossless travelling wave keeps a ~1e-7 ripple in
# q and P_m at a fixed opening, independent of the governor).
RIGID = 1


def settled(p, names, stop, dt, events):
    """Runs to `stop`; the last sample, after checking the last 20 s are at rest."""
    t, Y = p.run(names, stop, dt, events)
    tail = Y[t >= stop - 20.0]
    assert np.ptp(tail, axis=0).max() < 1e-8, "not at rest at the end of the run"
    return dict(zip(names, Y[-1])), dict(zip(names, Y[0]))


@pytest.mark.parametrize("turbine", ["euler", "ieee", "hygov"])
def test_fixed_speed_unit_on_the_grid_settles_on_its_droop(fmu_path, turbine):
    """External shaft held at the grid's speed, 1 -> 0.99 at 5 s: the opening
    settles where the droop law puts it, g = g_0 + (omega_ref - omega)/R_p,
    and the power is that of scipy's steady state at that opening and speed."""
    params = dict(turbine_model=TURBINES[turbine], penstock_model=RIGID, shaft_model=EXTERNAL,
                  R_p=R_P, k_i=K_I)
    names = ["omega", "g", "g_ref", "P_m", "P_avail"]
    with Plant(fmu_path, params, dict(P_g=0.5, omega_ref=1.0, omega_shaft=1.0),
               tolerance=1e-9) as p:
        end, start = settled(p, names, 600.0, 0.5, {10: dict(omega_shaft=0.99)})
    g_0 = opening_for(turbine, 0.5, 1.0)
    assert start["g"] == pytest.approx(g_0, abs=1e-9)
    assert end["omega"] == 0.99
    # The droop law, from the FMU's own outputs.
    assert abs(end["omega"] - 1.0 + R_P * (end["g"] - start["g"])) < 1e-6
    assert abs(end["g_ref"] - end["g"]) < 1e-9
    # The opening and power against scipy's steady state.
    g = g_0 + 0.01 / R_P
    assert end["g"] == pytest.approx(g, abs=1e-6)
    assert end["P_m"] == pytest.approx(steady_power(turbine, g, 0.99), abs=1e-6)
    assert end["P_avail"] == pytest.approx(largest_steady_power(turbine, 0.99), abs=1e-6)


@pytest.mark.parametrize("turbine", ["euler", "ieee", "linearised"])
def test_load_step_settles_at_the_droop_speed(fmu_path, turbine):
    """Internal shaft, P_g 0.6 -> 0.7 at 5 s: the speed settles at
    omega_ref - R_p*(g - g_0), with g and omega solved together by scipy
    (P_m(g, omega) = 0.7 and the droop law)."""
    params = dict(turbine_model=TURBINES[turbine], penstock_model=RIGID, R_p=R_P)
    names = ["omega", "g", "P_m"]
    with Plant(fmu_path, params, dict(P_g=0.6, omega_ref=1.0), tolerance=1e-9) as p:
        end, start = settled(p, names, 800.0, 0.5, {10: dict(P_g=0.7)})
    g_0 = opening_for(turbine, 0.6, 1.0)
    assert start["g"] == pytest.approx(g_0, abs=1e-9)

    def eqs(z):
        g, omega = z
        return [steady_power(turbine, g, omega) - 0.7, omega - 1.0 + R_P * (g - g_0)]

    g, omega = fsolve(eqs, [g_0 + 0.1, 0.995], xtol=1e-13)
    assert np.abs(eqs([g, omega])).max() < 1e-12
    assert omega < 1.0 - 1e-3, "the droop must show"
    assert end["omega"] == pytest.approx(omega, abs=1e-6)
    assert end["g"] == pytest.approx(g, abs=1e-6)
    assert end["P_m"] == pytest.approx(0.7, abs=1e-6)


def test_without_droop_the_speed_returns_to_the_reference(fmu_path):
    """The same load step with R_p = 0: the integrator brings omega back to 1
    (the droop term is what moves it in the test above)."""
    params = dict(turbine_model=TURBINES["ieee"], penstock_model=RIGID)
    with Plant(fmu_path, params, dict(P_g=0.6, omega_ref=1.0), tolerance=1e-9) as p:
        end, _ = settled(p, ["omega", "P_m"], 800.0, 0.5, {10: dict(P_g=0.7)})
    assert end["omega"] == pytest.approx(1.0, abs=1e-6)


CASES = [(t, w, h) for t in TURBINES for w in (0.85, 0.95, 1.0, 1.1) for h in (1.0, 0.8)]


@pytest.mark.parametrize("turbine, omega, h_0", CASES,
                         ids=[f"{t}-w{w}-h{h}" for t, w, h in CASES])
def test_available_power_is_the_largest_steady_power(fmu_path, turbine, omega, h_0):
    """External shaft at omega_shaft = omega: P_avail is scipy's maximum of
    the steady power over g in [g_min, g_max] at that speed and head."""
    params = dict(turbine_model=TURBINES[turbine], shaft_model=EXTERNAL, h_0=h_0)
    with Plant(fmu_path, params, dict(P_g=0.5, omega_shaft=omega)) as p:
        got = p.get(["P_avail"])[0]
    want = largest_steady_power(turbine, omega, h_0)
    assert abs(got - want) < 1e-6, f"P_avail = {got}, scipy {want}"
    if turbine == "linearised":
        assert got == DEFAULTS["g_max"]


@pytest.mark.parametrize("turbine", ["euler", "ieee"])
def test_available_power_follows_the_speed_and_the_limit(fmu_path, turbine):
    """P_avail moves with the external shaft's speed during a run, and with
    a lower g_max (the largest power is then reached at the limit)."""
    params = dict(turbine_model=TURBINES[turbine], shaft_model=EXTERNAL)
    with Plant(fmu_path, params, dict(P_g=0.5, omega_shaft=1.0)) as p:
        p.run(["P_avail"], 2.0, 0.5, {2: dict(omega_shaft=0.9)})
        at_09 = p.get(["P_avail"])[0]
        p.set(dict(g_max=0.8))
        p.run(["P_avail"], 3.0, 0.5)
        limited = p.get(["P_avail"])[0]
    assert at_09 == pytest.approx(largest_steady_power(turbine, 0.9), abs=1e-6)
    lower = dict(DEFAULTS, g_max=0.8)
    assert limited == pytest.approx(largest_steady_power(turbine, 0.9, p=lower), abs=1e-6)
    assert limited == pytest.approx(steady_power(turbine, 0.8, 0.9), abs=1e-6)
    assert math.isfinite(limited) and limited < at_09


@pytest.mark.parametrize("turbine, f_p1", [("euler", 0.049), ("euler", 1.0), ("ieee", 1.0)])
def test_available_power_along_a_speed_transient(fmu_path, turbine, f_p1):
    """Internal shaft, a load step that swings the speed: P_avail at every
    sampled speed is scipy's largest steady power there. With f_p1 = 1 the
    power peaks inside the opening range (friction grows with the flow), so
    the maximum itself is searched, not just the limit."""
    params = dict(turbine_model=TURBINES[turbine], f_p1=f_p1)
    lossy = dict(DEFAULTS, f_p1=f_p1)
    with Plant(fmu_path, params, dict(P_g=0.3)) as p:
        _, Y = p.run(["omega", "P_avail"], 40.0, 0.1, {50: dict(P_g=0.36)})
    omega, P_avail = Y[::16].T
    assert np.ptp(omega) > 5e-3, "the speed must move across several nodes"
    for w, got in zip(omega, P_avail):
        want = largest_steady_power(turbine, w, p=lossy)
        assert abs(got - want) < 1e-6, f"omega = {w}: P_avail = {got}, scipy {want}"
    if f_p1 == 1.0:
        g = np.linspace(0.0, 1.0, 201)
        peak = g[np.argmax([steady_power(turbine, x, omega[-1], p=lossy) for x in g])]
        assert 0.05 < peak < 0.95, "the maximum must lie inside the range"


@pytest.mark.parametrize("turbine, f_p1", [("euler", 0.049), ("ieee", 1.0)])
def test_available_power_derivative_in_speed(fmu_path, turbine, f_p1):
    """fmi2GetDirectionalDerivative of P_avail along omega_shaft (external
    shaft) is scipy's central difference of the largest steady power."""
    params = dict(turbine_model=TURBINES[turbine], shaft_model=EXTERNAL, f_p1=f_p1)
    with Plant(fmu_path, params, dict(P_g=0.3, omega_shaft=0.97)) as p:
        [d] = p.slave.getDirectionalDerivative(p.vr(["P_avail"]), p.vr(["omega_shaft"]), [1.0])
    lossy, h = dict(DEFAULTS, f_p1=f_p1), 1e-4
    fd = (largest_steady_power(turbine, 0.97 + h, p=lossy)
          - largest_steady_power(turbine, 0.97 - h, p=lossy)) / (2 * h)
    assert abs(fd) > 0.05, "the power must depend on the speed"
    assert d == pytest.approx(fd, rel=1e-5)


def test_droop_beyond_the_limit_holds_the_integrator(fmu_path):
    """Grid speed 3 % low with R_p = 0.05 asks for 0.6 more opening than
    there is: the vanes stay at g_max, the power is the largest steady power
    there (P_avail), and with e = 0.03 - R_p*(g_max - g_0) > 0 the
    anti-windup keeps u on the limit (sliding: x_i = g_max - k_p*e) instead of
    winding up, so the vanes close at once when the speed comes back."""
    params = dict(turbine_model=TURBINES["ieee"], penstock_model=RIGID, shaft_model=EXTERNAL,
                  R_p=R_P, k_i=K_I)
    names = ["g", "P_m", "P_avail", "x_i"]
    with Plant(fmu_path, params, dict(P_g=0.5, omega_shaft=1.0), tolerance=1e-9) as p:
        t, Y = p.run(names, 400.0, 0.5, {10: dict(omega_shaft=0.97)})
        held = dict(zip(names, Y[-1]))
        t, Y = p.run(names, 800.0, 0.5, {800: dict(omega_shaft=1.0)})
    g_0 = opening_for("ieee", 0.5, 1.0)
    e = 0.03 - R_P * (1.0 - g_0)
    assert e > 0.0
    assert held["g"] == pytest.approx(1.0, abs=1e-12)
    assert held["P_m"] == pytest.approx(held["P_avail"], abs=1e-9)
    assert held["P_m"] == pytest.approx(steady_power("ieee", 1.0, 0.97), abs=1e-6)
    assert held["x_i"] == pytest.approx(1.0 - DEFAULTS["k_p"] * e, abs=1e-9)
    g = Y[:, 0]
    assert g[2] < 1.0 - 0.04, "the vanes must close at the rate limit at once"
    assert g[-1] == pytest.approx(g_0, abs=1e-6)
