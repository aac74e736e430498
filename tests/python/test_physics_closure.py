"""A full closure of the guide vanes (docs/model.md §4.5, D9) against
independent solutions: the limit of the threshold `opening_qs` going to zero
(converged runs, tolerance 1e-10), and scipy's Radau on the exact flow
equation (no threshold) driven by the FMU's own opening, speed and junction
head.

S2 (docs/model.md §11: P_g 0.9 -> 0.3 at 5 s) closes the vanes at the rate
limit, then the servo takes them towards zero (to about 2e-7) before they
reopen: the transient where a regularisation of the closed valve shows.
"""

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

from vshp.reference import DEFAULTS, PENSTOCKS, RK4, TURBINES, Plant, eta_R, simulate

NAMES = ["omega", "P_m", "g", "h"]
DT, T_STEP = 0.01, 5.0
# The task's accuracy: what the FMU with every default owes a load rejection.
EXACT = 1e-4
LIMIT = 1e-6  # the smallest threshold: 1e-5 is within 2e-8 of it (h, S2)
CASES = [("euler", "travelling_wave"), ("euler", "rigid"), ("ieee", "travelling_wave"),
         ("ieee", "rigid")]


def s2(fmu_path, turbine, penstock, stop=120.0, tolerance=1e-6, extra=(), P_after=0.3,
       **params):
    """S2 up to `stop` (the closure and the reopening lie before 60 s)."""
    params = dict(turbine_model=TURBINES[turbine], penstock_model=PENSTOCKS[penstock], **params)
    _, y = simulate(fmu_path, NAMES + list(extra), stop, DT, params=params,
                    inputs=dict(P_g=0.9), events={round(T_STEP / DT): dict(P_g=P_after)},
                    tolerance=tolerance)
    return y


def limit(fmu_path, turbine, penstock, **kw):
    """The converged run: smallest threshold, tolerance 1e-10 (IEEE on the
    travelling wave has an algebraic flow and no threshold)."""
    if not (turbine == "ieee" and penstock != "rigid"):
        kw["opening_qs"] = LIMIT
    return s2(fmu_path, turbine, penstock, tolerance=1e-10, **kw)


def distance(a, b):
    return {n: float(np.max(np.abs(a[n] - b[n]))) for n in NAMES}


def assert_exact(run, ref, bound=EXACT):
    assert all(np.all(np.isfinite(run[n])) for n in NAMES)
    d = distance(run, ref)
    assert max(d.values()) < bound, d


@pytest.mark.parametrize("turbine,penstock", CASES)
def test_default_closure_is_exact(fmu_path, turbine, penstock):
    """Every default against the limit (measured: at most 9.3e-6, in h of
    IEEE on the rigid penstock; 4e-3 before the bound on the time constant)."""
    ref = limit(fmu_path, turbine, penstock)
    assert ref["g"].min() < 1e-5, "the vanes must close"
    assert_exact(s2(fmu_path, turbine, penstock), ref)


@pytest.mark.parametrize("turbine,penstock", [("euler", "travelling_wave"), ("ieee", "rigid")])
def test_threshold_converges_quadratically(fmu_path, turbine, penstock):
    """The distance from the limit falls like the threshold squared (the
    flow lags its quasi-static value by the bounded time constant over the
    servo's T_G): measured 5e-4, 4e-6, 2e-7 in h for 1e-2, 1e-3, 1e-4."""
    ref = limit(fmu_path, turbine, penstock)
    d = [distance(s2(fmu_path, turbine, penstock, tolerance=1e-10, opening_qs=a), ref)
         for a in (1e-2, 1e-3, 1e-4)]
    for n in NAMES:
        assert d[0][n] > 20.0 * d[1][n] and d[1][n] > 10.0 * d[2][n], (n, d)


def test_fast_closure(fmu_path):
    """At 10x the rate limit (a deeper load rejection, 0.9 -> 0.2, so that
    the faster governor still closes: to 4e-14) the vanes close in 2 s."""
    kw = dict(g_rate=0.5, P_after=0.2)
    ref = limit(fmu_path, "euler", "travelling_wave", **kw)
    assert ref["g"].min() < 1e-5
    assert_exact(s2(fmu_path, "euler", "travelling_wave", **kw), ref)


def test_closure_below_a_lowered_upper_limit(fmu_path):
    """g_max < 1 (kappa_max = g_max/r): the limit of the opening does not
    enter the threshold, which is an absolute opening."""
    kw = dict(g_max=0.92)
    ref = limit(fmu_path, "euler", "rigid", **kw)
    assert ref["g"].max() <= 0.92 + 1e-12 and ref["g"].min() < 1e-5
    assert_exact(s2(fmu_path, "euler", "rigid", **kw), ref)


@pytest.mark.parametrize("turbine", ["euler", "ieee"])
def test_rk4_closure(fmu_path, turbine):
    """RK4 raises the threshold to rk4_step/T (4.1e-3 for Euler on the
    travelling wave, 5 ms). Measured against the limit: at most 1e-5 in
    omega, P_m and g, and 7.8e-5 (Euler) and 9.7e-5 (IEEE, rigid) in h,
    which is held to 2e-4 (docs/model.md §4.5)."""
    penstock = "travelling_wave" if turbine == "euler" else "rigid"
    ref = limit(fmu_path, turbine, penstock)
    run = s2(fmu_path, turbine, penstock, solver=RK4)
    d = distance(run, ref)
    assert max(d["omega"], d["P_m"], d["g"]) < EXACT and d["h"] < 2e-4, d


@pytest.mark.parametrize("turbine", ["euler", "ieee"])
def test_model_exchange_closure(fmu_path, turbine):
    """CVode through FMPy at its default (the default experiment's relative
    tolerance 1e-6; the absolute one is that times the states' nominals, the
    flow's being opening_qs) runs the closure on the rigid penstock. Measured
    against the limit: at most 1.5e-5 in omega, P_m and g, and 9.8e-5
    (Euler), 1.3e-4 (IEEE) in h, the T_w*dq/dt of a flow of 1e-5; h is held
    to 3e-4. (With every nominal 1: 1.3e-2 in h, 5e-3 in omega for IEEE.)"""
    stop = 120.0
    rows = [(0.0, 0.9), (T_STEP, 0.9), (T_STEP, 0.3), (stop, 0.3)]
    inp = np.array([(t, p, 1.0, 1.0) for t, p in rows],
                   dtype=[("time", float), ("P_g", float), ("omega_ref", float),
                          ("omega_shaft", float)])
    start = {"turbine_model": TURBINES[turbine], "penstock_model": PENSTOCKS["rigid"]}
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="CVode", stop_time=stop,
                      output_interval=DT, input=inp, start_values=start, output=NAMES)
    me = me[np.r_[np.diff(me["time"]) > 1e-9, True]]
    me = me[np.abs(me["time"] / DT - np.round(me["time"] / DT)) < 1e-6]
    ref = limit(fmu_path, turbine, "rigid", stop=stop)
    assert len(me) == len(ref["h"])
    d = distance({n: me[n] for n in NAMES}, ref)
    assert all(np.all(np.isfinite(me[n])) for n in NAMES)
    assert max(d["omega"], d["P_m"], d["g"]) < EXACT and d["h"] < 3e-4, d


def test_euler_flow_against_radau(fmu_path):
    """The exact Euler flow equation on the rigid penstock, without any
    threshold, integrated by scipy's Radau (stiff: its time constant falls
    to about 1e-7 s) from the FMU's opening kappa(t), speed omega(t) and
    junction head h_j(t) (docs/model.md §4.1):

      (T_wt + m*r*T_w)*dq_t/dt = m*(h_j - f_p1*r^2*q_t|q_t|) - q_t|q_t|/kappa^2
                                 - sigma*(omega^2 - 1)

    then h = h_j - f_p1*q|q| - T_w*dq/dt and P_m with the jet velocity
    q_t/kappa, against the FMU's default run over the closure and reopening.
    The driving signals are sampled every 1 ms and interpolated cubically.
    This checks the flow's treatment, not the coupling (h_j is the FMU's)."""
    p = DEFAULTS
    r, m = p["Q_Rt"] / p["Q_R"], p["H_R"] / p["H_Rt"]
    T = p["T_wt"] + m * r * p["T_w"]
    t0, t1, dt = 18.0, 34.0, 1e-3
    names = NAMES + ["kappa", "h_j", "q_t"]
    params = dict(turbine_model=TURBINES["euler"], penstock_model=PENSTOCKS["rigid"])
    with Plant(fmu_path, params, dict(P_g=0.9)) as plant:
        plant.run(names, T_STEP, DT)
        plant.set(dict(P_g=0.3))
        plant.run(names, t0, DT)
        t, Y = plant.run(names, t1, dt)
    fmu = dict(zip(names, Y.T))
    assert fmu["kappa"].min() < 1e-5 and fmu["kappa"][0] > 0.02

    def flow_rate(q_t, kappa, omega, h_j):
        return (m * (h_j - p["f_p1"] * r * r * q_t * np.abs(q_t)) - q_t * np.abs(q_t) / kappa**2
                - p["sigma"] * (omega**2 - 1.0)) / T

    # Cubic splines keep the right-hand side smooth between the samples
    # (linear interpolation would put a kink every 1 ms for Radau to resolve);
    # kappa through its logarithm, which the servo makes nearly linear.
    log_kappa, omega_s, h_j_s = (CubicSpline(t, v) for v in (
        np.log(fmu["kappa"]), fmu["omega"], fmu["h_j"]))

    def drive(tt):
        return np.exp(log_kappa(tt)), omega_s(tt), h_j_s(tt)

    def jac(tt, y):
        kappa = np.exp(log_kappa(tt))
        return [[-2.0 * abs(y[0]) * (m * p["f_p1"] * r * r + 1.0 / kappa**2) / T]]

    sol = solve_ivp(lambda tt, y: [flow_rate(y[0], *drive(tt))], (t0, t1), [fmu["q_t"][0]],
                    method="Radau", jac=jac, t_eval=t, rtol=1e-9, atol=1e-13)
    assert sol.success, sol.message
    q_t = sol.y[0]
    kappa, omega, h_j = fmu["kappa"], fmu["omega"], fmu["h_j"]
    q = r * q_t
    h = h_j - p["f_p1"] * q * np.abs(q) - p["T_w"] * r * flow_rate(q_t, kappa, omega, h_j)
    s1 = np.minimum(kappa * np.sin(p["alpha_1R"]), 1.0)
    m_s = p["xi"] * (q_t / kappa) * (np.sqrt(1.0 - s1**2) + np.tan(p["alpha_1R"]) * s1)
    P_m = q_t * (m_s - p["psi"] * omega) * omega / eta_R(p)
    # The head follows from dq/dt, which amplifies an error in q by about
    # 2/(T*kappa) (the exact equation's relaxation rate): at the smallest
    # openings it measures the reference's dense output, not the FMU, so h
    # is compared where kappa >= 1e-4 (the limit test covers the rest).
    open_ = kappa >= 1e-4
    d = [np.max(np.abs(q_t - fmu["q_t"])), np.max(np.abs(P_m - fmu["P_m"])),
         np.max(np.abs(h - fmu["h"])[open_])]
    # Measured: q_t 8.7e-7 (the flow lagging by the bounded time constant
    # as the vanes start to reopen), P_m 1.3e-6, h 5.9e-6.
    assert d[0] < 3e-6 and d[1] < 1e-5 and d[2] < EXACT, d


@pytest.mark.parametrize("value", [0.0, 1e-7, 0.2])
def test_threshold_outside_its_range_is_refused(make_slave, vr, value):
    """opening_qs outside 1e-6 .. 0.1 (below 1e-6 a closure would take
    millions of steps; 0 is the singular equation): fmi2Error naming the
    variable, the value and the range; the value unchanged."""
    s = make_slave(loggingOn=True)
    s.setupExperiment()
    s.enterInitializationMode()
    with pytest.raises(FMICallException) as e:
        s.setReal([vr["opening_qs"]], [value])
    assert e.value.status == fmi2Error
    message = s.last_message()
    assert "opening_qs" in message and "[0.000001, 0.1]" in message, message
    assert s.getReal([vr["opening_qs"]]) == [1e-3]
