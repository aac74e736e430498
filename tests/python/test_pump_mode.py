"""Pump mode (docs/model.md §16) through FMPy: the steady pump against its
closed forms, the speed's settling against the linearisation, transients
against the independent scipy model (vshp.reference_pump), the energy
balance, every refusal and Discard, the FMU state, and the zone's event
indicators in Model Exchange."""

import math
import re
from ctypes import POINTER

import numpy as np
import pytest
from fmpy.fmi2 import fmi2Real
from scipy.integrate import solve_ivp
from scipy.optimize import curve_fit

from vshp import reference_pump as rp
from vshp.fmu import CoSimulation, InitialisationError
from vshp.reference import PENSTOCKS, eta_R, simpson

PUMP = dict(operating_mode=2)
EXTERNAL = dict(PUMP, shaft_model=2)
HEADS = [0.8, 1.0, 1.2]
STEADY = ["omega", "q", "q_hr", "q_in", "x_st", "h", "h_j", "P_m", "T_m", "eta_h", "eta_total"]


def zone_speeds(h_0):
    """Five speeds inside the zone at h_0 (phi/phi_b in [phi_lo, phi_hi], the
    absorbed power at most P_pump_rated), ends excluded."""
    lo, hi = rp.power_limits(h_0)
    ends = [rp.equilibrium_speed(P, h_0) for P in (lo, hi)]
    return np.linspace(*ends, 7)[1:-1]


def pumping_at(fmu_path, omega, h_0, names, penstock="rigid", tolerance=1e-10):
    """Outputs at t = 0 and after 2 s of the steady pump at speed omega
    (external shaft); P_g the closed form's power there."""
    P = rp.steady_power(omega, h_0)
    params = dict(EXTERNAL, penstock_model=PENSTOCKS[penstock], h_0=h_0)
    with CoSimulation(fmu_path, params, dict(P_g=-P, omega_shaft=omega), tolerance) as cs:
        start = dict(zip(names, cs.get(names)))
        run = cs.run(names, 2.0, 0.5)
        assert not run.discarded, run.messages
        return start, {k: v[-1] for k, v in run.values.items()}


def numbers(message):
    return [float(x) for x in re.findall(r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?", message)]


def names_value(message, value, tol):
    """Some number in the message is `value` to `tol` (any formatting)."""
    return any(abs(x - value) <= tol for x in numbers(message))


# --- Closed forms ----------------------------------------------------------------

def test_design_point_of_the_spec(fmu_path):
    """At h_0 = 1, omega = 1: q_p = 0.650, P_p = 0.952, exponent 4.16, the
    zero-flow speed 0.864, the zone at h_0 = 1 [0.933, 1.085] (P_p 0.69-1.31)
    and at h_0 = 0.8 [0.835, 0.970] (docs/model.md §16); the FMU's steady
    pump at omega = 1 on the closed form to 1e-9."""
    q_p, P_p = rp.steady_flow(1.0, 1.0), rp.steady_power(1.0, 1.0)
    assert round(q_p, 3) == 0.650 and round(P_p, 3) == 0.952
    assert round(rp.local_exponent(1.0, 1.0), 2) == 4.16
    assert round(rp.zero_flow_speed(1.0), 3) == 0.864
    assert [round(rp.zone_speed(x, 1.0), 3) for x in (0.75, 1.2)] == [0.933, 1.085]
    assert [round(rp.zone_speed(x, 0.8), 3) for x in (0.75, 1.2)] == [0.835, 0.970]
    edges = [rp.steady_power(rp.zone_speed(x, 1.0), 1.0) for x in (0.75, 1.2)]
    assert [round(P, 2) for P in edges] == [0.69, 1.31]
    for got in pumping_at(fmu_path, 1.0, 1.0, ["q", "P_m"]):
        assert abs(got["q"] + q_p) < 1e-9 and abs(got["P_m"] + P_p) < 1e-9, got


@pytest.mark.parametrize("h_0", HEADS)
def test_steady_pump_against_the_closed_form(fmu_path, h_0):
    """q_p = sqrt((h_so*omega^2 - h_0)/(c_p + f_p1 + f_p2)), P_p, eta_p, the
    heads along the waterway and eta_total at five speeds inside the zone, at
    t = 0 and after 2 s (equilibrium), to 1e-9."""
    p = rp.PUMP_DEFAULTS
    F = p["f_p1"] + p["f_p2"]
    for omega in zone_speeds(h_0):
        q_p = rp.steady_flow(omega, h_0)
        P_p = rp.absorbed_power(q_p, omega)
        want = dict(omega=omega, q=-q_p, q_hr=-q_p, q_in=-q_p, x_st=h_0 + p["f_p2"] * q_p ** 2,
                    h_j=h_0 + p["f_p2"] * q_p ** 2, h=h_0 + F * q_p ** 2, P_m=-P_p,
                    T_m=-P_p / omega, eta_h=rp.efficiency(q_p, omega),
                    eta_total=q_p * h_0 * rp.power_scale() / P_p)
        for when in pumping_at(fmu_path, omega, h_0, STEADY):
            for k, v in want.items():
                assert abs(when[k] - v) < 1e-9, (h_0, omega, k, when[k], v)


def test_zero_flow_speed(fmu_path):
    """q_p^2 is linear in omega^2 (affinity law plus quadratic losses); the
    FMU's steady flows at five speeds extrapolate to zero flow at
    sqrt(h_0/h_so) = 0.8639 (h_0 = 1): below it no flow is possible."""
    omegas = zone_speeds(1.0)
    q = [-pumping_at(fmu_path, w, 1.0, ["q"])[0]["q"] for w in omegas]
    slope, offset = np.polyfit(np.square(omegas), np.square(q), 1)
    residual = np.square(q) - (slope * np.square(omegas) + offset)
    assert np.abs(residual).max() < 1e-9
    omega_0 = math.sqrt(-offset / slope)
    assert abs(omega_0 - math.sqrt(1.0 / 1.34)) < 1e-8, omega_0
    assert round(omega_0, 3) == 0.864


@pytest.mark.parametrize("h_0", HEADS)
def test_power_limits(fmu_path, h_0):
    """P_pump_min/P_pump_max: the steady absorbed power at phi/phi_b = phi_lo
    and phi_hi at the head h_0, the upper one capped at P_pump_rated."""
    lo, hi = rp.power_limits(h_0)
    names = ["P_pump_min", "P_pump_max", "omega_best", "omega_set", "P_avail", "g", "g_ref"]
    with CoSimulation(fmu_path, dict(PUMP, h_0=h_0), dict(P_g=-0.5 * (lo + hi))) as cs:
        got = dict(zip(names, cs.get(names)))
    assert abs(got["P_pump_min"] - lo) < 1e-9 and abs(got["P_pump_max"] - hi) < 1e-9, (got, lo, hi)
    assert abs(got["omega_best"] - rp.best_speed(h_0)) < 1e-9
    assert got["omega_set"] == 0.0 and got["P_avail"] == 0.0
    assert got["g"] == got["g_ref"] == rp.PUMP_DEFAULTS["g_pump"]


def test_power_limits_are_zero_in_generating_mode(fmu_path):
    with CoSimulation(fmu_path, {}, dict(P_g=0.6, omega_ref=1.0)) as cs:
        assert list(cs.get(["P_pump_min", "P_pump_max"])) == [0.0, 0.0]


@pytest.mark.parametrize("h_0", HEADS)
def test_local_exponent(fmu_path, h_0):
    """d ln P_p/d ln omega from central differences of the FMU's steady
    power (relative step 1e-4) against the same differences of the closed
    form (to 1e-7; the FMU's power is good to ~1e-12) and against its
    derivative by hand (to 1e-5, the differences' truncation) at the zone's
    five speeds, and 4.16 at omega = 1, h_0 = 1 (inside [3.5, 4.5],
    far from the 3 of a static head). Over the zone it is a function of
    phi/phi_b alone (affinity): 5.31 at phi_lo falling to 3.68 at phi_hi, so
    it lies within [3.5, 4.5] only from phi/phi_b = 0.904 up; never near 3."""
    points = list(zone_speeds(h_0)) + ([1.0] if h_0 == 1.0 else [])
    d = 1e-4
    for omega in points:
        speeds = [omega * (1 - d), omega * (1 + d)]
        P = [-pumping_at(fmu_path, w, h_0, ["P_m"])[0]["P_m"] for w in speeds]
        P_ref = [rp.steady_power(w, h_0) for w in speeds]
        exponent, ref = ((math.log(b) - math.log(a)) / (math.log1p(d) - math.log1p(-d))
                         for a, b in (P, P_ref))
        assert abs(exponent - ref) < 1e-7, (omega, exponent, ref)
        assert abs(ref - rp.local_exponent(omega, h_0)) < 1e-5, (omega, ref)
        assert 3.5 < exponent < 5.5, (h_0, omega, exponent)
    if h_0 == 1.0:
        assert round(exponent, 2) == 4.16 and 3.5 <= exponent <= 4.5
    edges = [rp.local_exponent(rp.zone_speed(x, h_0), h_0) for x in (0.75, 1.2)]
    assert [round(e, 2) for e in edges] == [5.31, 3.68]


# --- The speed's settling ----------------------------------------------------------

def me_jacobian(make_model, model_description, params, inputs):
    """A = d(der x)/dx of the ME instance at its equilibrium, exact
    (fmi2GetDirectionalDerivative), the state names in order, and the model."""
    m = make_model()
    variables = {v.name: v for v in model_description.modelVariables}
    m.setupExperiment(startTime=0.0)
    m.enterInitializationMode()
    for k, v in {**params, **inputs}.items():
        if variables[k].type == "Integer":
            m.setInteger([variables[k].valueReference], [int(v)])
        else:
            m.setReal([variables[k].valueReference], [float(v)])
    m.exitInitializationMode()
    while m.newDiscreteStates()[0]:
        pass
    m.enterContinuousTimeMode()
    ders = model_description.derivatives
    der_vrs = [d.variable.valueReference for d in ders]
    state_vrs = [d.variable.derivative.valueReference for d in ders]
    A = np.array([m.getDirectionalDerivative(der_vrs, [vr], [1.0]) for vr in state_vrs]).T
    return A, [d.variable.derivative.name for d in ders], m


def speed_eigenvalue(A, names):
    """The eigenvalue the speed state takes part in most (participation
    factor), of a complex pair the one with positive imaginary part."""
    lam, R = np.linalg.eig(A)
    L = np.linalg.inv(R)
    k = names.index("omega") if isinstance(names, list) else names
    share = np.abs(L[:, k] * R[k, :])
    best = lam[int(np.argmax(share))]
    return complex(best.real, abs(best.imag))


def damped_mode(t, dev):
    """(sigma, omega_d) of A*exp(sigma*t)*cos(omega_d*t + phase) fitted to dev
    (least squares from a generic start: sigma -0.2 /s, omega_d 0.1 rad/s)."""
    def model(t, A, sigma, w, phase):
        return A * np.exp(sigma * t) * np.cos(w * t + phase)

    popt, _ = curve_fit(model, t, dev, p0=[dev[0], -0.2, 0.1, 0.0])
    assert np.abs(dev - model(t, *popt)).max() < 1e-3 * np.abs(dev).max()
    return popt[1], abs(popt[2])


@pytest.mark.parametrize("penstock", ["rigid", "lumped_tanh"])
def test_speed_settles_with_the_linearisation(fmu_path, make_model, model_description, penstock):
    """After a small step of the absorbed power (0.9 -> 0.905, internal shaft,
    h_0 = 1) the speed settles as the linearisation's speed mode says. With
    this plant's 6.8 s of water inertia (T_w2 + T_w + T_wt) the flow cannot
    follow the speed at once, and the mode is a complex pair, -0.1332 +-
    0.1067j (decay time 7.5 s, period 59 s), not the quasi-static real 1/5.04 s
    (see the next test): the ME Jacobian's pair against the scipy model's
    linearisation (vshp.reference_pump.linearisation) to 1e-6, and a damped
    cosine fitted to the CS trajectory (after 5 s) against it to 1 %."""
    params = dict(PUMP, penstock_model=PENSTOCKS[penstock])
    A, names, _ = me_jacobian(make_model, model_description, params, dict(P_g=-0.9))
    lam = speed_eigenvalue(A, names)
    ref = speed_eigenvalue(rp.linearisation(penstock, -0.9), 0)
    assert abs(lam - ref) < 1e-6 * abs(ref), (lam, ref)
    assert round(lam.real, 4) == -0.1332 and round(abs(lam.imag), 4) == 0.1067, lam
    with CoSimulation(fmu_path, params, dict(P_g=-0.9), 1e-10) as cs:
        run = cs.run(["omega"], 60.0, 0.05, events={0.0: dict(P_g=-0.905)})
    window = run.time >= 5.0
    sigma, w = damped_mode(run.time[window],
                           run.values["omega"][window] - rp.equilibrium_speed(0.905))
    assert abs(sigma - lam.real) < 0.01 * abs(lam.real), (sigma, lam)
    assert abs(w - abs(lam.imag)) < 0.01 * abs(lam.imag), (w, lam)


def test_quasi_static_time_constant_with_a_short_water_column(fmu_path, make_model,
                                                              model_description):
    """With the water's inertia a hundredth of the plant's (T_w2, T_w, T_wt
    / 100) the flow follows the speed at once and the speed mode is real with
    the quasi-static time constant tau = T_a*omega/(dP_p/domega) (5.04 s at
    p_e = 0.9, about T_a/4; docs/model.md §16.5): the ME eigenvalue within 1 %
    of it, and an exponential fitted to the CS run within 1 % of the eigenvalue."""
    short = dict(T_w2=0.0434, T_w=0.01211, T_wt=0.01211)
    params = dict(PUMP, penstock_model=PENSTOCKS["rigid"], **short)
    A, names, _ = me_jacobian(make_model, model_description, params, dict(P_g=-0.9))
    lam = speed_eigenvalue(A, names)
    assert lam.imag == 0.0 and lam.real < 0, lam
    tau_me = -1.0 / lam.real
    omega = rp.equilibrium_speed(0.9)
    tau_qs = rp.PUMP_DEFAULTS["T_a"] * omega / (rp.local_exponent(omega) * 0.9 / omega)
    assert abs(tau_me - tau_qs) < 0.01 * tau_qs, (tau_me, tau_qs)
    assert abs(tau_qs - rp.PUMP_DEFAULTS["T_a"] / 4) < 0.02 * rp.PUMP_DEFAULTS["T_a"] / 4
    with CoSimulation(fmu_path, params, dict(P_g=-0.9), 1e-10) as cs:
        run = cs.run(["omega"], 40.0, 0.05, events={0.0: dict(P_g=-0.905)})
    window = (run.time >= 5.0) & (run.time <= 30.0)
    dev = np.abs(run.values["omega"][window] - rp.equilibrium_speed(0.905))
    tau_cs = -1.0 / np.polyfit(run.time[window], np.log(dev), 1)[0]
    assert abs(tau_cs - tau_me) < 0.01 * tau_me, (tau_cs, tau_me)


# --- Against the independent scipy model -------------------------------------------

CASES = {
    "power_step": dict(P_g=(-0.9, -1.0), h_0=(1.0, 1.0)),
    "head_step": dict(P_g=(-0.9, -0.9), h_0=(1.0, 1.05)),
}


@pytest.mark.parametrize("penstock", ["rigid", "travelling_wave", "lumped_tanh"])
@pytest.mark.parametrize("case", CASES, ids=CASES.keys())
def test_transient_against_scipy(fmu_path, penstock, case):
    """A step at t = 5 s, 300 s: every output within 1e-6 (the dimensional
    ones relative to their base) of vshp.reference_pump.pump_plant."""
    c = CASES[case]
    t = np.round(np.arange(0.0, 300.0 + 1e-9, 0.1), 10)
    # The wave reference at 1e-12: at 1e-10 its own error grows to 1.2e-6 in h over
    # 300 s (2400 round trips of the wave); at 1e-12 it is within 3e-8 of 1e-13.
    tight = dict(rtol=1e-12, atol=1e-14) if penstock == "travelling_wave" else {}
    ref = rp.pump_plant(penstock, t, P_g=c["P_g"], h_0=c["h_0"], t_step=5.0, **tight)
    params = dict(PUMP, penstock_model=PENSTOCKS[penstock], h_0=c["h_0"][0])
    step = {"P_g": c["P_g"][1]} if case == "power_step" else {"h_0": c["h_0"][1]}
    with CoSimulation(fmu_path, params, dict(P_g=c["P_g"][0]), 1e-10) as cs:
        run = cs.run(rp.PUMP_OUTPUTS, 300.0, 0.1, events={5.0: step})
    assert not run.discarded, run.messages
    p = rp.PUMP_DEFAULTS
    P_R_MW = eta_R(p) * p["rho"] * p["g_grav"] * p["Q_Rt"] * p["H_Rt"] / 1e6
    scale = dict(speed_rpm=p["n_R"], P_m_MW=P_R_MW, Q=p["Q_R"], H=p["H_R"])
    moved = np.ptp(ref["omega"]) > 1e-3 if case == "power_step" else np.ptp(ref["x_st"]) > 1e-2
    assert moved, "the step must move the plant"
    for k in rp.PUMP_OUTPUTS:
        err = np.abs(run.values[k] - ref[k]).max() / scale.get(k, 1.0)
        assert err < 1e-6, (k, err)


# --- Energy ------------------------------------------------------------------------

def test_energy_balance_rigid(fmu_path):
    """int(-P_g dt) = change of the shaft's and the water's stored energy +
    the energy lifted into the reservoir + the losses, over 60 s after a
    power step 0.9 -> 1.0 (derivation in vshp.reference_pump.pump_energy),
    to 1e-6 of the absorbed energy, at tolerance 1e-10 with 10 ms samples."""
    names = ["q_hr", "q_in", "q", "x_st", "omega", "P_m", "eta_h"]
    dt, stop = 0.01, 60.0
    with CoSimulation(fmu_path, dict(PUMP, penstock_model=PENSTOCKS["rigid"]), dict(P_g=-0.9),
                      1e-10) as cs:
        run = cs.run(names, stop, dt, events={0.0: dict(P_g=-1.0)})
    s = dict(run.values, P_g=-1.0, h_0=1.0)
    absorbed, lifted, losses, stored = rp.pump_energy(s)
    total = simpson(absorbed, dt)
    residual = total - simpson(lifted + losses, dt) - (stored[-1] - stored[0])
    assert stored[-1] - stored[0] > 1e-2 * total, "the transient must move stored energy"
    assert abs(residual) < 1e-6 * total, (residual, total)
    # Counting h_pump's c_p term as a loss besides (1 - eta_p) breaks the balance.
    c_p_term = simpson(rp.PUMP_DEFAULTS["c_p"] * np.abs(s["q"]) ** 3, dt)
    assert c_p_term > 0.1 * total


# --- Refusals and Discards ---------------------------------------------------------

@pytest.mark.parametrize("h_0, P", [(1.0, 0.5), (1.0, 1.2), (0.8, 1.0), (1.2, 0.8)],
                         ids=["too_little", "above_rating", "above_zone", "too_little_high_head"])
def test_infeasible_start_is_refused(fmu_path, h_0, P):
    """-P_g outside [P_pump_min, P_pump_max] at ExitInitializationMode:
    fmi2Error, the message names P_g, its value and the feasible range."""
    lo, hi = rp.power_limits(h_0)
    assert not lo <= P <= hi
    with pytest.raises(InitialisationError) as e:
        CoSimulation(fmu_path, dict(PUMP, h_0=h_0), dict(P_g=-P)).close()
    message = str(e.value)
    assert "P_g" in message
    assert names_value(message, -P, 1e-9) or names_value(message, P, 1e-9), message
    assert names_value(message, lo, 1e-3) and names_value(message, hi, 1e-3), message


def discard(fmu_path, h_0, P0, step, stop=120.0, penstock="rigid"):
    params = dict(PUMP, h_0=h_0, penstock_model=PENSTOCKS[penstock])
    with CoSimulation(fmu_path, params, dict(P_g=-P0)) as cs:
        run = cs.run(["omega", "q", "P_m"], stop, 0.1, events={1.0: step})
    assert run.discarded, f"no Discard within {stop} s"
    return run, run.messages[-1]


def test_discard_below_the_zone(fmu_path):
    """0.9 -> 0.6 at h_0 = 1 (below P_pump_min 0.691): the speed falls
    until phi/phi_b passes phi_lo = 0.75."""
    run, message = discard(fmu_path, 1.0, 0.9, dict(P_g=-0.6))
    assert "phi" in message and names_value(message, 0.75, 1e-9), message
    q, omega = run.values["q"][-1], run.values["omega"][-1]
    assert abs(-q / omega / 0.65 - 0.75) < 1e-3, (q, omega)
    assert names_value(message, -q / omega / 0.65, 1e-3), message


def test_discard_above_the_zone(fmu_path):
    """0.7 -> 1.0 at h_0 = 0.8 (above the zone's 0.934, below the rating):
    phi/phi_b passes phi_hi = 1.2."""
    run, message = discard(fmu_path, 0.8, 0.7, dict(P_g=-1.0))
    assert "phi" in message and names_value(message, 1.2, 1e-9), message
    q, omega = run.values["q"][-1], run.values["omega"][-1]
    assert abs(-q / omega / 0.65 - 1.2) < 1e-3, (q, omega)


def test_discard_above_the_rating(fmu_path):
    """-P_g = 1.15 > P_pump_rated = 1.1 at h_0 = 1.2 (the zone reaches 1.72):
    the step is discarded at once, naming P_g, its value and the rating."""
    run, message = discard(fmu_path, 1.2, 1.0, dict(P_g=-1.15))
    assert run.last_time <= 1.0 + 1e-12, run.last_time
    assert "P_g" in message and names_value(message, 1.1, 1e-9), message
    assert names_value(message, 1.15, 1e-9) or names_value(message, -1.15, 1e-9), message


def test_discard_when_the_flow_reverses(fmu_path):
    """With the zone's lower bound at 0 only the flow's own sign stops the
    run: the converter stops absorbing (P_g 0.9 -> 0), the pump coasts down
    until its shut-off head no longer holds h_0 and the flow reverses; the
    message names q_p, its value (<= 0, small) and the bound 0."""
    params = dict(PUMP, h_0=1.0, phi_lo=0.0, penstock_model=PENSTOCKS["rigid"])
    with CoSimulation(fmu_path, params, dict(P_g=-0.9)) as cs:
        run = cs.run(["omega", "q"], 60.0, 0.1, events={1.0: dict(P_g=0.0)})
    assert run.discarded
    message = run.messages[-1]
    assert "q_p" in message and "<= 0" in message, message
    assert any(-1e-2 <= x < 0 for x in numbers(message)), message
    # The plant stays at the last accepted step, just before the reversal.
    assert 0 < -run.values["q"][-1] < 1e-2, run.values["q"][-1]
    assert run.values["omega"][-1] < rp.zero_flow_speed(1.0)


def test_state_restores_bit_identically(fmu_path):
    """A state saved while pumping (after a power step), restored into the
    same and, serialized, into a fresh instance, continues bit for bit."""
    names = ["omega", "P_m", "q", "h", "x_st", "eta_h"]
    params = dict(PUMP, penstock_model=PENSTOCKS["travelling_wave"])
    with CoSimulation(fmu_path, params, dict(P_g=-0.9)) as a, \
            CoSimulation(fmu_path, params, dict(P_g=-0.9)) as b:
        a.run(names, 5.0, 0.1, events={1.0: dict(P_g=-1.0)})
        state = a.fmu.getFMUstate()
        data = a.fmu.serializeFMUstate(state)
        first = a.run(names, 15.0, 0.1)
        a.fmu.setFMUstate(state)
        a.t = 5.0
        again = a.run(names, 15.0, 0.1)
        restored = b.fmu.deSerializeFMUstate(data)
        b.fmu.setFMUstate(restored)
        b.t = 5.0
        fresh = b.run(names, 15.0, 0.1)
        for k in names:
            assert np.array_equal(first.values[k], again.values[k]), k
            assert np.array_equal(first.values[k], fresh.values[k]), k
        assert np.ptp(first.values["omega"]) > 1e-3
        a.fmu.freeFMUstate(state)
        b.fmu.freeFMUstate(restored)


# --- Model Exchange: the zone's event indicators -----------------------------------

def test_event_indicators_cross_where_co_simulation_discards(fmu_path, make_model,
                                                             model_description):
    """Indicators 7, 8, 9 are phi/phi_b - phi_lo, phi_hi - phi/phi_b and q_p;
    after the step 0.9 -> 0.6 the first crosses zero where the CS run
    Discards (within the CS's 10 ms internal step bound), and the ME instance
    asks to terminate there with the same message."""
    params = dict(PUMP, penstock_model=PENSTOCKS["rigid"])
    _, _, m = me_jacobian(make_model, model_description, params, dict(P_g=-0.9))
    nx, nz = model_description.numberOfContinuousStates, model_description.numberOfEventIndicators
    assert nz == 9
    x, dx, z = np.zeros(nx), np.zeros(nx), np.zeros(nz)
    ptr = lambda a: a.ctypes.data_as(POINTER(fmi2Real))  # noqa: E731

    def indicators(t, y):
        m.setTime(t)
        x[:] = y
        m.setContinuousStates(ptr(x), nx)
        m.getEventIndicators(ptr(z), nz)
        return z.copy()

    m.getContinuousStates(ptr(x), nx)
    z0 = indicators(0.0, x.copy())
    omega = rp.equilibrium_speed(0.9)
    phi = rp.steady_flow(omega) / omega / 0.65
    assert np.allclose(z0[6:], [phi - 0.75, 1.2 - phi, rp.steady_flow(omega)], atol=1e-9), z0
    assert np.all(z0[:6] == 1.0), "the governor's indicators are constant 1 in pump mode"
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    m.setReal([vr["P_g"]], [-0.6])

    def rhs(t, y):
        indicators(t, y)
        m.getDerivatives(ptr(dx), nx)
        return dx.copy()

    event = lambda t, y: indicators(t, y)[6]  # noqa: E731
    event.terminal, event.direction = True, -1
    sol = solve_ivp(rhs, (0.0, 120.0), x.copy(), method="LSODA", events=event, rtol=1e-10,
                    atol=1e-12, dense_output=True)
    assert sol.status == 1, "indicator 7 never crossed"
    t_me = sol.t_events[0][0]
    assert np.all(indicators(t_me, sol.y_events[0][0])[7:] > 0)
    # Just past the crossing (as a host's integrator step ends) the FMU asks to
    # terminate, at the step's completion or in the Event Mode that follows.
    assert indicators(t_me + 1e-3, sol.sol(t_me + 1e-3))[6] < 0
    terminate = m.completedIntegratorStep()[1]
    m.enterEventMode()
    terminate = m.newDiscreteStates()[1] or terminate
    assert terminate
    me_message = m.last_message()
    with CoSimulation(fmu_path, params, dict(P_g=-0.9)) as cs:
        run = cs.run(["omega"], 120.0, 0.1, events={0.0: dict(P_g=-0.6)})
    assert run.discarded
    assert abs(run.last_time - t_me) <= 0.01, (run.last_time, t_me)
    assert "phi" in me_message and names_value(me_message, 0.75, 1e-9), me_message
