"""Generator.fmu as the unit's converter (docs/model.md §13), alone through
FMPy, against numbers worked out here from the control law: droop share,
virtual inertia on a frequency ramp, the speed guard's formula, the
capability bound and its boost, the fast frequency reserve, pump mode within
the pump's zone, refusals; and the speed guard's floor with VSHP.fmu turning
the shaft."""

import math

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from vshp.fmu import FMU2SlaveLogged

from vshp.coupling import common as cc

DT = 0.02
ERROR = 3


class Converter(cc.Plant):
    """cc.Plant on Generator.fmu, keeping the log messages."""

    def close(self):
        # After a refusal the instance is in the Error state: fmi2Terminate is not allowed.
        self.fmu.freeInstance()


@pytest.fixture(scope="module")
def unzipped(tmp_path_factory):
    return extract(str(cc.GENERATOR), unzipdir=str(tmp_path_factory.mktemp("gen")))


@pytest.fixture
def converter(unzipped):
    made = []

    def make(start=None, tolerance=1e-10):
        c = Converter(cc.GENERATOR, "converter", start, unzipped, tolerance,
                      slave=FMU2SlaveLogged, logging_on=True)
        made.append(c)
        return c

    yield make
    for c in made:
        c.close()


def run(c, seconds):
    for _ in range(round(seconds / DT)):
        c.step(DT)


def test_validates_with_the_seven_inputs():
    assert validate_fmu(str(cc.GENERATOR)) == []
    md = read_model_description(str(cc.GENERATOR))
    inputs = sorted(v.name for v in md.modelVariables if v.causality == "input")
    assert inputs == ["P_avail", "P_pump_max", "P_pump_min", "P_ref", "P_turbine", "f_grid",
                      "omega"]
    assert md.coSimulation.modelIdentifier == "Generator"
    assert md.coSimulation.canInterpolateInputs


@pytest.mark.parametrize("f, dz, share", [
    (0.995, 0.0, 20 * 0.005),      # under-frequency: more power
    (1.004, 0.0, -20 * 0.004),     # over-frequency: less
    (0.995, 0.002, 20 * 0.003),    # the band's width is taken off
    (0.999, 0.002, 0.0),           # inside the band: nothing
])
def test_droop_steady_share_is_k_f_times_the_deviation(converter, f, dz, share):
    c = converter({"P_ref": 0.5, "dz": dz})
    assert c.get("P_g") == [0.5]
    c.set("f_grid", f)
    run(c, 3.0)
    P_g, P_e, P_droop = c.get("P_g", "P_e", "P_droop")
    assert P_droop == pytest.approx(share, abs=1e-14)
    assert P_g == pytest.approx(0.5 + share, abs=1e-9)
    assert P_e == P_g


@pytest.mark.parametrize("H_v, rate", [(4.0, -0.005), (2.5, 0.01)])
def test_virtual_inertia_is_minus_2_h_v_df_dt_on_a_ramp(converter, H_v, rate):
    c = converter({"P_ref": 0.5, "K_f": 0.0, "H_v": H_v})
    c.set_rate("f_grid", rate)
    run(c, 2.0)
    expected = -2.0 * H_v * rate
    P_inertia, P_g, f_grid = c.get("P_inertia", "P_g", "f_grid")
    assert f_grid == pytest.approx(1.0 + 2.0 * rate, abs=1e-12)
    assert P_inertia == pytest.approx(expected, rel=1e-9)
    assert P_g == pytest.approx(0.5 + expected, abs=1e-8)


@pytest.mark.parametrize("P_turbine", [0.0, 0.6, 1.5, -0.2])
@pytest.mark.parametrize("omega", [0.95, 0.9, 0.88, 0.85, 0.81, 0.8, 0.7])
def test_speed_guard_follows_its_formula(converter, omega, P_turbine):
    """From P_max at omega_guard down to the floor clamp(P_turbine, 0, P_max)."""
    c = converter({"P_ref": 1.0, "omega": 1.0, "P_turbine": P_turbine})
    c.set("omega", omega)
    run(c, 3.0)
    floor = min(max(P_turbine, 0.0), 1.1)
    guard = floor + (1.1 - floor) * min(max((omega - 0.8) / (0.9 - 0.8), 0.0), 1.0)
    P_lim, P_g = c.get("P_lim", "P_g")
    assert P_lim == pytest.approx(guard, abs=1e-12)
    assert P_g == pytest.approx(min(1.0, guard), abs=1e-9)


def test_guard_off_with_omega_trip_zero(converter):
    c = converter({"P_ref": 1.0, "omega_trip": 0.0, "omega": 0.5})
    run(c, 1.0)
    assert c.get("P_g", "P_lim") == [1.0, 1.1]


def test_power_limits_hold_against_a_large_droop(converter):
    c = converter({"P_ref": 0.9, "P_min": 0.2})
    c.set("f_grid", 0.98)   # +0.4 asked, P_max = 1.1 allowed
    run(c, 3.0)
    assert c.get("P_star", "P_g") == pytest.approx([1.3, 1.1], abs=1e-9)
    c.set("f_grid", 1.05)   # -1.0 asked, P_min = 0.2 allowed
    run(c, 3.0)
    assert c.get("P_g") == pytest.approx([0.2], abs=1e-9)


def refused(c, call, *words):
    """fmi2Error, a message naming the variable, value and range, nothing changed."""
    before = c.get("P_g", "P_lim", "omega_trip", "K_f", "P_min", "f_grid")
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == ERROR
    message = c.fmu.last_message()
    for w in words:
        assert w in message, f"{w!r} not in {message!r}"
    assert c.get("P_g", "P_lim", "omega_trip", "K_f", "P_min", "f_grid") == before


@pytest.mark.parametrize("name, value, words", [
    ("omega_trip", 0.95, ["omega_trip = 0.95", "omega_guard = 0.9"]),  # not below the guard
    ("omega_guard", 0.75, ["omega_trip = 0.8", "omega_guard = 0.75"]),
    ("P_min", 2.0, ["P_min = 2", "P_max = 1.1"]),
    ("K_f", -1.0, ["K_f", "-1"]),
    ("K_f", float("nan"), ["K_f", "NaN"]),
    ("f_grid", 2.0, ["f_grid", "2", "1.5"]),
    ("T_f", 0.0, ["T_f", "0"]),
    ("P_rate", 0.0, ["P_rate", "0"]),
    ("t_boost", 601.0, ["t_boost", "601", "600"]),
    ("P_rate_back", 0.0, ["P_rate_back", "0", "100"]),
    ("P_avail", float("inf"), ["P_avail", "inf"]),
    ("P_turbine", float("nan"), ["P_turbine", "NaN", "-10", "10"]),
])
def test_bad_values_between_steps_are_refused_and_change_nothing(converter, name, value, words):
    c = converter({"P_ref": 0.7})
    run(c, 0.2)
    refused(c, lambda: c.set(name, value), *words)


def test_state_restore_continues_bit_for_bit(converter):
    c = converter({"P_ref": 0.5, "H_v": 3.0})
    c.set("f_grid", 0.99)
    run(c, 0.1)
    state = c.fmu.serializeFMUstate(c.fmu.getFMUstate())
    t0 = c.t
    run(c, 0.3)
    first = c.get("P_g", "f_m", "P_inertia")
    c.fmu.setFMUstate(c.fmu.deSerializeFMUstate(state))
    c.t = t0
    run(c, 0.3)
    assert c.get("P_g", "f_m", "P_inertia") == first


def _settable():
    md = read_model_description(str(cc.GENERATOR))
    return [v for v in md.modelVariables
            if v.causality == "input" or (v.causality == "parameter" and v.variability == "tunable")]


def _bad_values(v):
    bad = [("NaN", float("nan")), ("inf", float("inf")), ("-inf", float("-inf"))]
    if v.min is not None:
        bad.append(("below min", float(v.min) - 1e-3 * (1 + abs(float(v.min)))))
    if v.max is not None:
        bad.append(("above max", float(v.max) + 1e-3 * (1 + abs(float(v.max)))))
    return bad


MATRIX = [(v.name, label, x) for v in _settable() for label, x in _bad_values(v)]


@pytest.mark.parametrize("name, label, value", MATRIX, ids=[f"{n}-{l}" for n, l, _ in MATRIX])
def test_bad_input_matrix_between_steps(converter, name, label, value):
    """Every input and tunable parameter, every kind of bad value: refused with
    the name in the message, every output unchanged, no NaN anywhere after."""
    c = converter({"P_ref": 0.6, "H_v": 2.0})
    c.set("f_grid", 0.997)
    run(c, 0.1)
    outputs = [v.name for v in c.md.modelVariables if v.causality == "output"]
    before = c.get(*outputs)
    refused(c, lambda: c.set(name, value), name)
    assert c.get(*outputs) == before


# The capability bound (docs/model.md §13, "Capability").

def outputs(c):
    return [v.name for v in c.md.modelVariables if v.causality == "output"]


def recorded(c, events, seconds):
    """Every output at every communication point from 0 to `seconds`;
    `events`: (time, "set" | "rate", input, value), applied before the step
    from that time."""
    names = outputs(c)
    rows = [c.get(*names)]
    for k in range(round(seconds / DT)):
        for t, kind, name, value in events:
            if round(t / DT) == k:
                (c.set if kind == "set" else c.set_rate)(name, value)
        c.step(DT)
        rows.append(c.get(*names))
    return np.array(rows)


def frequency_event(c):
    """A dip at 0.5 %/s to 0.98 with the speed falling into the guard and
    back: every output at every communication point."""
    return recorded(c, [(1.0, "rate", "f_grid", -0.005), (5.0, "rate", "f_grid", 0.0),
                        (2.0, "rate", "omega", -0.03), (7.0, "rate", "omega", 0.0),
                        (10.0, "rate", "omega", 0.03), (15.0, "rate", "omega", 0.0)], 20.0)


def test_a_large_p_avail_is_unconnected_bit_for_bit(converter):
    """Droop, inertia and the guard all act; P_avail = 1e3 (the default) and
    1e9 give the same bits in every output, and nothing is bounded."""
    start = {"P_ref": 0.7, "H_v": 4.0}
    default = frequency_event(converter(start))
    huge = frequency_event(converter({**start, "P_avail": 1e9}))
    assert default.view(np.uint64).tolist() == huge.view(np.uint64).tolist()
    c = converter(start)
    names = outputs(c)
    col = {n: default[:, names.index(n)] for n in names}
    assert col["P_droop"].max() == pytest.approx(0.4, abs=1e-12)
    assert col["P_inertia"].max() == pytest.approx(0.04, rel=1e-6)
    assert col["P_lim"].min() == pytest.approx(1.1 * 0.5, abs=1e-12)   # the guard at omega 0.85
    at_9s = round(9.0 / DT)   # the guard holds P_g at 0.55 against P* = 1.1
    assert (col["P_g"][at_9s], col["P_star"][at_9s]) == pytest.approx((0.55, 1.1), abs=1e-9)
    assert list(col["boost_remaining"]) == [10.0] * len(default)


P_REF, P_AVAIL, F_DIP, T_DIP = 0.7, 0.8, 0.99, 1.0   # 0.7 + 20*0.01 = 0.9: 0.1 above


def lag_closed_form(tau, base, high, hold, slope, low, T_p=0.1, P_rate=1.0):
    """P_g, at `base` until tau = 0, behind a target that steps there to
    `high` (more than P_rate*T_p above `base`), is held `hold`, then falls at
    `slope` to `low`: rate-limited at P_rate until the lag's slope falls to
    it, then the lag towards `high`; from the hold's end the lag behind the
    ramp, then behind `low`."""
    t_r = (high - base - P_rate * T_p) / P_rate    # rate limit until (high - P_g)/T_p = P_rate
    if tau <= 0:
        return base
    if tau <= t_r:
        return base + P_rate * tau
    if tau <= hold:
        return high - P_rate * T_p * math.exp(-(tau - t_r) / T_p)
    at_end = high - P_rate * T_p * math.exp(-(hold - t_r) / T_p)
    s = tau - hold
    t_ramp = (high - low) / slope

    def ramp(s):
        # Lag behind high - slope*s from at_end (dP_g/dt stays below P_rate).
        return (high - slope * s + slope * T_p * (1 - math.exp(-s / T_p))
                + (at_end - high) * math.exp(-s / T_p))
    if s <= t_ramp:
        return ramp(s)
    return low + (ramp(t_ramp) - low) * math.exp(-(s - t_ramp) / T_p)


def boost_closed_form(t):
    """P_g after the frequency step at T_DIP: the droop's 0.9 held for
    t_boost = 10 s, then ramped back at 0.2 pu/s to the bound 0.8."""
    return lag_closed_form(t - T_DIP, P_REF, P_REF + 20 * (1 - F_DIP), 10.0, 0.2, P_AVAIL)


def test_droop_above_p_avail_is_held_for_t_boost_then_ramped_back(converter):
    c = converter({"P_ref": P_REF, "P_avail": P_AVAIL})
    assert c.get("P_g", "P_sust", "boost_remaining") == [P_REF, P_REF, 10.0]
    run(c, T_DIP)
    c.set("f_grid", F_DIP)
    worst = 0.0
    while c.t < 13.0 - 1e-9:
        c.step(DT)
        P_g, P_sust, left = c.get("P_g", "P_sust", "boost_remaining")
        tau = c.t - T_DIP
        worst = max(worst, abs(P_g - boost_closed_form(c.t)))
        assert left == pytest.approx(max(10.0 - tau, 0.0), abs=1e-9)
        assert P_sust == pytest.approx(0.8 + min(0.1, max(0.1 - 0.2 * (tau - 10.0), 0.0)),
                                       abs=1e-12)
    assert worst < 1e-9


def test_boost_trajectory_agrees_with_scipy(converter):
    """The same event integrated by scipy from the control law (the target
    0.9 in the hold, then the ramp back to 0.8), piece by piece between the
    kinks at 11 s and 11.5 s, at a tolerance far below the check."""
    from scipy.integrate import solve_ivp

    def target(t):
        return 0.8 + min(0.1, max(0.1 - 0.2 * (t - T_DIP - 10.0), 0.0))

    def rhs(t, y):
        return [min(max((target(t) - y[0]) / 0.1, -1.0), 1.0)]

    times = T_DIP + DT * np.arange(1, 651)          # 1.02 .. 14.0
    y, ref = [P_REF], np.empty_like(times)
    for a, b in [(T_DIP, 11.0), (11.0, 11.5), (11.5, 14.0)]:
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-12, atol=1e-13,
                        dense_output=True, max_step=0.01)
        inside = (times > a + 1e-9) & (times <= b + 1e-9)
        ref[inside] = sol.sol(np.minimum(times[inside], b))[0]
        y = sol.y[:, -1]
    c = converter({"P_ref": P_REF, "P_avail": P_AVAIL})
    run(c, T_DIP)
    c.set("f_grid", F_DIP)
    got = []
    for _ in times:
        c.step(DT)
        got.append(c.get("P_g")[0])
    assert np.max(np.abs(np.array(got) - ref)) < 1e-9


def test_inertia_passes_above_p_avail(converter):
    """Starting above the bound is dispatch: P_g starts at P_avail, with no
    boost; a frequency ramp's inertia share still comes on top."""
    c = converter({"P_ref": 0.7, "P_avail": 0.75, "f_grid": 0.99, "H_v": 4.0})
    assert c.get("P_g", "P_sust", "boost_remaining") == [0.75, 0.75, 0.0]
    c.set_rate("f_grid", -0.005)
    run(c, 2.0)
    P_g, P_sust, P_inertia = c.get("P_g", "P_sust", "P_inertia")
    assert P_sust == 0.75
    assert P_inertia == pytest.approx(0.04, rel=1e-9)
    assert P_g == pytest.approx(0.79, abs=1e-8)


def chopped(c, dt):
    """A frequency ramp (set at 0.7 s, ended at 5.6 s: on every grid used)
    taking P_ref + droop across the bound at 4.355 s; the hold ends at
    14.355 s and the ramp back at 14.4795 s, on no grid of 7, 10 or 20 ms.
    P_g, P_sust, boost_remaining every 0.14 s."""
    plan = {round(0.7 / dt): -0.001, round(5.6 / dt): 0.0}
    every = round(0.14 / dt)
    rows = []
    for k in range(round(16.1 / dt)):
        if k in plan:
            c.set_rate("f_grid", plan[k])
        c.step(dt)
        if (k + 1) % every == 0:
            rows.append(c.get("P_g", "P_sust", "boost_remaining"))
    return np.array(rows)


@pytest.mark.parametrize("dt", [0.01, 0.007])
def test_boost_does_not_depend_on_the_communication_steps(converter, dt):
    start = {"P_ref": 0.7, "P_avail": 0.7731, "H_v": 2.0}
    reference = chopped(converter(start), 0.02)
    other = chopped(converter(start), dt)
    # The run crosses every phase: armed, hold, ramp back, at the bound.
    left = reference[:, 2]
    assert left[0] == 10.0 and 0 < left[40] < 10 and left[-1] == 0.0
    assert reference[-1, 1] == pytest.approx(0.798 - 0.0249, abs=1e-12)
    assert np.max(np.abs(other - reference)) < 1e-9


def test_state_restore_in_the_hold_continues_bit_for_bit_across_its_end(converter):
    c = converter({"P_ref": P_REF, "P_avail": P_AVAIL, "t_boost": 1.0})
    c.set("f_grid", F_DIP)
    run(c, 0.5)
    state = c.fmu.serializeFMUstate(c.fmu.getFMUstate())
    t0 = c.t
    names = ("P_g", "P_sust", "boost_remaining")
    run(c, 0.8)
    first = c.get(*names)
    assert first[2] == 0.0 and first[1] == pytest.approx(0.84, abs=1e-12)   # ramping back
    c.fmu.setFMUstate(c.fmu.deSerializeFMUstate(state))
    c.t = t0
    assert c.get("boost_remaining") == pytest.approx([0.5], abs=1e-12)
    run(c, 0.8)
    assert c.get(*names) == first


# The speed guard's floor (docs/model.md §13, "Speed guard"): the converter on
# VSHP.fmu's internal shaft (T_a = 20 s), Jacobi-coupled every 20 ms as in
# vshp.coupling.common.fmu_pair, through a grid frequency step of -0.5 Hz of 60 at
# 1 s: the droop (K_f = 100) asks 0.9 + 0.83 and P_max = 1.1 passes, more than
# the turbine gives, so the shaft slows into the guard (0.9 / 0.8).

F_STEP, T_STEP, T_END = 1.0 - 0.5 / 60.0, 1.0, 120.0
GUARD = {"K_f": 100.0, "P_ref": 0.9, "omega_guard": 0.9, "omega_trip": 0.8, "P_max": 1.1}


def guard_on_the_shaft(connected):
    """(omega, P_m, P_g) every step; `connected`: VSHP's P_m (with its output
    derivative) to P_turbine at every communication point."""
    plant = cc.Plant(cc.FMU, "vshp", {"shaft_model": 1, "P_g": 0.9}, tolerance=1e-8)
    omega, P_m = plant.get("omega", "P_m")
    gen = cc.Plant(cc.GENERATOR, "converter",
                   {**GUARD, "omega": omega, **({"P_turbine": P_m} if connected else {})},
                   tolerance=1e-8)
    try:
        P_g, = gen.get("P_g")
        rows = [(omega, P_m, P_g)]
        for k in range(round(T_END / DT)):
            if k == round(T_STEP / DT):
                gen.set("f_grid", F_STEP)
            gen.set("omega", omega)
            if connected:
                gen.set("P_turbine", P_m)
                gen.set_rate("P_turbine", plant.rate("P_m")[0])
            plant.set("P_g", P_g)
            plant.step(DT)
            gen.step(DT)
            omega, P_m = plant.get("omega", "P_m")
            P_g, = gen.get("P_g")
            rows.append((omega, P_m, P_g))
    finally:
        plant.close()
        gen.close()
    return np.array(rows).T


def test_guard_with_the_turbine_power_stops_the_shaft_at_omega_trip():
    """Connected, the guard's floor is the turbine's power: the speed falls
    towards omega_trip and does not pass it (0.80067 at 120 s), and once the
    guard acts (omega < omega_guard) P_g stays above P_m less 1e-3 (seen:
    always above, by 4.9e-4 at the least, at the end: the excess
    (P_max - P_m)*s tends to 0 with s). Both could fail if P_m fell faster
    than P_g follows it (the lag T_p = 0.1 s, 1 pu/s, the 20 ms Jacobi delay
    on P_turbine): P_g above P_m at omega_trip would slow the shaft below it,
    and a P_g that lags a rising P_m sits below it by more than the margin.
    Unconnected, the old guard: the speed settles where P_max*s = P_m
    (0.894 at P_m 1.038, to 6e-10 at 120 s), the unit never reaching omega_trip, after P_g
    dipped 0.011 below P_m while the speed fell into the band."""
    omega, P_m, P_g = guard_on_the_shaft(connected=True)
    guarded = omega < 0.9
    excess = np.min(P_g[guarded] - P_m[guarded])
    seen = f"omega min {omega.min()}, end {omega[-1]}, min(P_g - P_m) guarded {excess}"
    assert guarded[-1] and 0.8 < omega[-1] < 0.802, seen
    assert omega.min() > 0.8, seen
    assert excess > -1e-3, seen
    omega, P_m, P_g = guard_on_the_shaft(connected=False)
    seen = (f"omega min {omega.min()}, end {omega[-1]}, P_m end {P_m[-1]}, "
            f"min(P_g - P_m) {np.min(P_g - P_m)}")
    assert omega.min() > 0.88, seen
    assert omega[-1] == pytest.approx(0.8 + 0.1 * P_m[-1] / 1.1, abs=1e-6), seen
    assert np.min(P_g - P_m) < -0.005, seen


# The fast frequency reserve (docs/model.md §13, "Fast frequency reserve"): 0.2
# pu with the droop off, held 4.99 s and ramped back at 20 % of it per second,
# so that a trigger on the 20 ms grid has the hold's end and the ramp's end
# inside steps.

FFR = {"P_ref": 0.5, "K_f": 0.0, "P_ffr": 0.2, "t_ffr_hold": 4.99, "t_ffr_rearm": 20.0}
HOLD, RAMP = 4.99, 0.2 * 0.2       # s, pu/s


def ffr_share(t, t_trigger):
    """P_ffr_out: 0 up to the trigger (a point there is read before the input
    that triggers it is set), 0.2 for HOLD after it, then down at RAMP to 0."""
    tau = t - t_trigger
    return 0.0 if tau <= 0 else min(0.2, max(0.2 - RAMP * (tau - HOLD), 0.0))


def test_ffr_steps_holds_and_ramps_back_and_p_e_follows_the_lag(converter):
    """f_grid stepped to 0.99 at 1 s: P_ffr_out is 0.2 from there to 5.99 s,
    then 0.2 - 0.04*(t - 5.99) down to 0 at 10.99 s (both inside steps), and
    P_e is the rate-limited lag behind P_ref + P_ffr_out."""
    c = converter(FFR)
    run(c, 1.0)
    c.set("f_grid", 0.99)
    worst = 0.0
    while c.t < 13.0 - 1e-9:
        c.step(DT)
        out, P_star, P_sust, P_e = c.get("P_ffr_out", "P_star", "P_sust", "P_e")
        assert out == pytest.approx(ffr_share(c.t, 1.0), abs=1e-15), c.t
        assert (P_star, P_sust) == pytest.approx((0.5 + out, 0.5), abs=1e-15), c.t
        worst = max(worst, abs(P_e - lag_closed_form(c.t - 1.0, 0.5, 0.7, HOLD, RAMP, 0.5)))
    assert worst < 1e-9


def test_ffr_triggers_at_the_interpolated_crossing_of_a_ramp(converter):
    """f_grid from 1 at -0.7 %/s from 0.7 s (to 2.8 s: on the 7 ms and the 20
    ms grid) reaches 0.994 at 0.7 + 6/7 s, inside a step: the ramp back's
    values put the trigger there to 1e-11 s, on 7 ms and 20 ms steps alike;
    P_g follows the lag's closed form to 2e-8 (seen: 1.3e-8; the end of the
    rate limit, 0.1 s after the step, is a kink left to the step-size
    control, as after any step of the set-point)."""
    t_cross = 0.7 + 0.006 / 0.007

    def chopped(dt):
        c = converter(FFR)
        plan, every, rows = {round(0.7 / dt): -0.007, round(2.8 / dt): 0.0}, round(0.14 / dt), []
        for k in range(round(13.02 / dt)):
            if k in plan:
                c.set_rate("f_grid", plan[k])
            c.step(dt)
            if (k + 1) % every == 0:
                rows.append([c.t, *c.get("P_ffr_out", "P_g")])
        return np.array(rows)

    for dt in (DT, 0.007):
        t, out, P_g = chopped(dt).T
        assert np.max(np.abs(out - [ffr_share(x, t_cross) for x in t])) < 1e-15
        ramping = (out > 0) & (out < 0.2)
        assert ramping.sum() > 30
        t_trigger = t[ramping] - HOLD - (0.2 - out[ramping]) / RAMP
        assert np.max(np.abs(t_trigger - t_cross)) < 1e-11
        closed = [lag_closed_form(x - t_cross, 0.5, 0.7, HOLD, RAMP, 0.5) for x in t]
        assert np.max(np.abs(P_g - closed)) < 2e-8


def test_ffr_does_not_trigger_above_f_ffr_and_does_at_it(converter):
    """A ramp that stops 1e-4 above the level, then a step to 1e-5 above it:
    every output the same bits as with the reserve off; a step to the level
    itself triggers it."""
    events = [(1.0, "rate", "f_grid", -0.005), (2.18, "rate", "f_grid", 0.0),
              (4.0, "set", "f_grid", 0.99401)]
    c = converter({**FFR, "H_v": 3.0})
    names, on = outputs(c), recorded(c, events, 10.0)
    off = recorded(converter({**FFR, "H_v": 3.0, "P_ffr": 0.0}), events, 10.0)
    assert on[:, names.index("f_m")].min() < 0.99402
    assert on.view(np.uint64).tolist() == off.view(np.uint64).tolist()
    at = recorded(converter(FFR), [(1.0, "set", "f_grid", 0.994)], 2.0)
    assert at[round(1.0 / DT) + 1, names.index("P_ffr_out")] == 0.2


def test_ffr_is_not_re_triggered_before_t_ffr_rearm(converter):
    """Triggered at 1 s, back to 0 at 10.99 s; a second dip at 20 s gets
    nothing until the reserve is armed again at 30.99 s (inside a step),
    where the frequency still below the level triggers it."""
    events = [(1.0, "set", "f_grid", 0.99), (12.0, "set", "f_grid", 1.0),
              (20.0, "set", "f_grid", 0.99)]
    c = converter(FFR)
    out = recorded(c, events, 40.0)[:, outputs(c).index("P_ffr_out")]
    t = DT * np.arange(len(out))
    closed = [ffr_share(x, 1.0) + ffr_share(x, 30.99) for x in t]
    assert np.max(np.abs(out - closed)) < 1e-12
    assert out[(t > 11.0) & (t < 30.99)].max() == 0.0
    assert out[(t > 31.0) & (t < 35.98)].min() == 0.2


@pytest.mark.parametrize("start, P_g", [
    ({"P_avail": 0.5}, 0.7),                   # above P_avail: inertial support
    ({"P_avail": 0.5, "P_max": 0.65}, 0.65),   # but within the rating
    ({"omega": 0.85}, 0.55),                   # and the speed guard, 1.1*0.5
])
def test_ffr_passes_above_p_avail_but_not_the_limits(converter, start, P_g):
    c = converter({**FFR, **start})
    c.set("f_grid", 0.99)
    run(c, 3.0)
    assert c.get("P_star", "P_sust") == pytest.approx([0.7, 0.5], abs=1e-15)
    assert c.get("P_g") == pytest.approx([P_g], abs=1e-9)


def test_state_restore_in_the_ffr_hold_continues_bit_for_bit(converter):
    """Saved in the hold, the restored instance gives the same bits across the
    hold's end, the ramp back and its end."""
    c = converter(FFR)
    c.set("f_grid", 0.99)
    run(c, 3.0)
    state = c.fmu.serializeFMUstate(c.fmu.getFMUstate())
    t0 = c.t
    names = outputs(c)
    rows = []
    for _ in range(round(9.0 / DT)):
        c.step(DT)
        rows.append(c.get(*names))
    assert rows[-1][names.index("P_ffr_out")] == 0.0
    c.fmu.setFMUstate(c.fmu.deSerializeFMUstate(state))
    c.t = t0
    assert c.get("P_ffr_out") == [0.2]
    for row in rows:
        c.step(DT)
        assert c.get(*names) == row


@pytest.mark.parametrize("name, value, words", [
    ("P_ffr", 1.2, ["P_ffr = 1.2", "[0, 1.1]"]),
    ("P_ffr", -0.1, ["P_ffr = -0.1", "[0, 1.1]"]),
    ("f_ffr", 0.85, ["f_ffr = 0.85", "[0.9, 1]"]),
    ("f_ffr", 1.01, ["f_ffr = 1.01", "[0.9, 1]"]),
    ("t_ffr_hold", -1.0, ["t_ffr_hold = -1", "[0, 600]"]),
    ("ffr_ramp", 0.0, ["ffr_ramp = 0", "[0.000001, 100]"]),
    ("t_ffr_rearm", -5.0, ["t_ffr_rearm = -5", "[0, 1000000]"]),
    ("t_ffr_rearm", float("nan"), ["t_ffr_rearm = NaN", "not a finite number"]),
])
def test_bad_ffr_parameters_are_refused_and_change_nothing(unzipped, converter, name, value,
                                                          words):
    """In initialisation mode: fmi2Error naming the variable, value and range,
    the value kept; between steps the fixed parameters cannot be set at all."""
    md = read_model_description(str(cc.GENERATOR))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2SlaveLogged(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="Generator",
                        instanceName="ffr")
    s.instantiate(loggingOn=True)
    try:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        before = s.getReal([vr[name]])
        with pytest.raises(FMICallException) as e:
            s.setReal([vr[name]], [value])
        assert e.value.status == ERROR
        for w in words:
            assert w in s.last_message(), f"{w!r} not in {s.last_message()!r}"
        assert s.getReal([vr[name]]) == before
    finally:
        s.freeInstance()
    c = converter(FFR)
    run(c, 0.1)
    refused(c, lambda: c.set(name, 0.5), f"{name} (parameter, fixed) cannot be set")


# Pump mode (docs/model.md §13, "Pump mode"): a negative P_ref, the absorbed
# power -P_g within [P_pump_min, min(P_max, P_pump_max)].

# VSHP's zone at h_0 = 1 with its defaults (docs/model.md §16: 0.69-1.31 pu), the
# speed low and the turbine's outputs as VSHP gives them in pump mode (P_avail 0,
# P_m < 0), and a generating floor P_min that would bind: none of them may act.
PUMPING = {"P_ref": -0.9, "P_pump_min": 0.69, "P_pump_max": 1.31, "omega": 0.5,
           "P_avail": 0.0, "P_turbine": -0.9, "P_min": 0.3}


PUMP_MARGIN = 0.02  # the table's default pump_margin, a fraction of the limits


def pump_steady(f, P_ref=-0.9, K_f=20.0, P_max=1.1, P_pump_min=0.69, P_pump_max=1.31):
    """The steady P_g worked out from the control law: P_ref + K_f*(1 - f)
    clamped to [-min(P_max, P_pump_max*(1 - m)), -P_pump_min*(1 + m)], m the margin."""
    m = PUMP_MARGIN
    return max(min(P_ref + K_f * (1.0 - f), -P_pump_min * (1 + m)),
               -min(P_max, P_pump_max * (1 - m)))


@pytest.mark.parametrize("f, limits", [
    (0.995, {}),                      # -0.8: a drop lowers the absorbed power
    (1.004, {}),                      # -0.98: a rise raises it
    (0.98, {}),                       # -0.5 asked: held at -P_pump_min
    (1.02, {}),                       # -1.3 asked: held at the rating P_max
    (1.02, {"P_pump_max": 1.0}),      # held at -P_pump_max
    (0.97, {"P_pump_min": 0.4}),      # -0.3 asked: held at the other floor
])
def test_pump_mode_frequency_step_settles_at_k_f_df_within_the_zone(converter, f, limits):
    c = converter({**PUMPING, **limits})
    assert c.get("P_g") == [-0.9]
    c.set("f_grid", f)
    run(c, 3.0)
    P_g, P_e, P_droop, P_lim = c.get("P_g", "P_e", "P_droop", "P_lim")
    assert P_droop == pytest.approx(20 * (1 - f), abs=1e-13)
    expected = pump_steady(f, **{k: v for k, v in limits.items()})
    assert P_g == pytest.approx(expected, abs=1e-9)
    assert P_e == P_g
    assert P_lim == -(limits.get("P_pump_min", 0.69) * (1 + PUMP_MARGIN))


def test_pump_mode_unconnected_limits_bind_nothing_but_the_direction(converter):
    """With P_pump_min and P_pump_max left at 0 and 1e3, the droop's -0.4 and
    +0.4 pass in full (the rating 1.1 then binds), and a droop larger than the
    set-point stops the pump at 0 absorbed power; it never generates."""
    c = converter({"P_ref": -0.5})
    for f, expected in [(1.01, -0.7), (0.99, -0.3), (1.04, -1.1), (0.97, 0.0)]:
        c.set("f_grid", f)
        run(c, 3.0)
        assert c.get("P_g") == pytest.approx([expected], abs=1e-9), f


def test_pump_mode_virtual_inertia_lowers_the_absorbed_power_on_a_drop(converter):
    c = converter({**PUMPING, "K_f": 0.0, "H_v": 4.0})
    c.set_rate("f_grid", -0.005)
    run(c, 2.0)
    # -2 * 4 * (-0.005) = +0.04: 0.86 absorbed instead of 0.9.
    assert c.get("P_inertia") == pytest.approx([0.04], rel=1e-9)
    assert c.get("P_g") == pytest.approx([-0.86], abs=1e-8)


def test_pump_mode_ramp_limit_and_lag_on_a_set_point_step(converter):
    """-0.7 to -1.0 at 1 s: -1 pu/s (P_rate) to -0.9, then the lag's exponential
    (the zone's floor lowered so that -0.7 lies inside it with the margin)."""
    c = converter({**PUMPING, "P_ref": -0.7, "P_pump_min": 0.6})
    run(c, 1.0)
    c.set("P_ref", -1.0)
    for t, expected in [(1.1, -0.8), (1.2, -0.9), (1.5, -1.0 + 0.1 * math.exp(-3.0))]:
        run(c, t - c.t)
        assert c.get("P_g") == pytest.approx([expected], abs=1e-9), t


def test_generating_mode_ignores_the_pump_inputs_bit_for_bit(converter):
    """The frequency event of the capability tests, with the pump's zone
    connected (and far from its defaults): every output the same bits."""
    start = {"P_ref": 0.7, "H_v": 4.0}
    default = frequency_event(converter(start))
    zone = frequency_event(converter({**start, "P_pump_min": 0.9, "P_pump_max": 0.95}))
    assert default.view(np.uint64).tolist() == zone.view(np.uint64).tolist()

