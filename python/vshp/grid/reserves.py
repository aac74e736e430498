"""The frequency-reserve products a unit in a 50 Hz system is sold for, as pass/fail
tests computed from trajectories (docs/grid-study.md, "Frequency reserves"), and the
search for the largest capacity each unit can offer.

- FFR (fast frequency reserve): activated when the frequency falls to 49.7 Hz, the
  full capacity delivered within 1.3 s of that crossing, held for at least 5 s, then
  deactivated at no more than 20 % of the capacity per second, and no second
  frequency dip deeper than the first. Tested in the 50 Hz system, under a generator
  trip that takes the frequency below 49.7 Hz with no support.
- FCR-D up (frequency containment reserve for disturbances): after a frequency step
  from 50 to 49.5 Hz, 50 % of the capacity within 5 s and 100 % within 30 s, and held
  to the end of the test. Tested as the product's prequalification does, with the
  frequency imposed on the unit's controls (the unit on an infinite bus).

The delivered power is the injection minus what the unit injects without the
reserve in the same event. Pumping, the reserve up is absorbing less: the same
delivered power, the injection rising from its negative dispatch, bounded by the
pump's low limit P_pump_min (the zone's low speed limit); the shaft's kinetic energy
then flows to the water, not to the grid. Power and rates are read with a measuring
tolerance of 1 %: "full" is at least 99 % of the capacity, a deactivation at most
1 % faster than its limit.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from . import baseline, master

TOLERANCE = 0.01
REACHED = 1.0 - TOLERANCE
# The deactivation rate is measured as the steepest fall over this window (s).
RATE_WINDOW_S = 1.0


@dataclass(frozen=True)
class FFRProduct:
    f_activation_hz: float = 49.7
    t_activation_s: float = 1.3
    t_hold_s: float = 5.0
    deactivation_per_s: float = 0.2   # of the capacity


@dataclass(frozen=True)
class FCRDProduct:
    f_start_hz: float = 50.0
    f_step_hz: float = 49.5
    f_band_hz: float = 49.9           # where the activation starts (linear to 49.5)
    t_half_s: float = 5.0
    t_full_s: float = 30.0


FFR = FFRProduct()
FCRD = FCRDProduct()


def _crossing_down(t, y, level):
    """The first time `y` falls to `level` (linear between samples), or None."""
    below = np.nonzero(y <= level)[0]
    if len(below) == 0:
        return None
    k = int(below[0])
    if k == 0:
        return float(t[0])
    y0, y1 = y[k - 1], y[k]
    return float(t[k - 1] + (t[k] - t[k - 1]) * (y0 - level) / (y0 - y1))


def _crossing_up(t, y, level, t_from):
    """The first time at or after `t_from` that `y` rises to `level`, or None."""
    k0 = int(np.searchsorted(t, t_from - 1e-12))
    above = np.nonzero(y[k0:] >= level)[0]
    if len(above) == 0:
        return None
    k = k0 + int(above[0])
    if k == 0 or k == k0 and t[k] <= t_from:
        return float(max(t[k], t_from))
    y0, y1 = y[k - 1], y[k]
    return float(t[k - 1] + (t[k] - t[k - 1]) * (level - y0) / (y1 - y0))


def check_ffr(t, f_trigger_hz, dp, capacity, f_system_hz, product: FFRProduct = FFR) -> dict:
    """FFR's criteria on one run: `f_trigger_hz` the frequency the unit measures, `dp`
    the delivered power (pu), `f_system_hz` the system frequency for the dips (None on
    the rig, where the unit does not act on the frequency: no dip criterion)."""
    t, dp = np.asarray(t, float), np.asarray(dp, float)
    full = REACHED * capacity
    t_cross = _crossing_down(t, np.asarray(f_trigger_hz, float), product.f_activation_hz)
    first, later = ((None, None), None) if f_system_hz is None else \
        master.dips(t, np.asarray(f_system_hz, float))
    row = {"capacity_pu": capacity, "t_crossing_s": t_cross, "first_nadir_hz": first[0],
           "second_dip_hz": None if later is None else later[0],
           "activation_s": None, "hold_s": None, "deactivation_max_per_s": None}
    crit = {"triggered": t_cross is not None}
    if t_cross is not None:
        t_full = _crossing_up(t, dp, full, t_cross)
        if t_full is not None:
            row["activation_s"] = t_full - t_cross
            k = int(np.searchsorted(t, t_full - 1e-12))
            drop = np.nonzero(dp[k:] < full)[0]
            t_end_hold = float(t[k + drop[0]]) if len(drop) else float(t[-1])
            row["hold_s"] = t_end_hold - t_full
            row["deactivation_max_per_s"] = _steepest_fall(t, dp, t_end_hold) / capacity
    crit["activation"] = row["activation_s"] is not None and \
        row["activation_s"] <= product.t_activation_s
    crit["hold"] = row["hold_s"] is not None and row["hold_s"] >= product.t_hold_s
    crit["deactivation"] = row["deactivation_max_per_s"] is not None and \
        row["deactivation_max_per_s"] <= product.deactivation_per_s * (1 + TOLERANCE)
    if f_system_hz is not None:
        crit["no_deeper_second_dip"] = later is None or later[0] >= first[0]
    return {**row, "criteria": crit, "pass": all(crit.values())}


def _steepest_fall(t, y, t_from, window=RATE_WINDOW_S):
    """The largest mean rate of fall of `y` over `window` s from `t_from` on (>= 0)."""
    k0 = int(np.searchsorted(t, t_from - 1e-12))
    ts, ys = t[k0:], y[k0:]
    if len(ts) < 2:
        return 0.0
    later = np.interp(ts + window, ts, ys)
    ok = ts + window <= ts[-1] + 1e-12
    if not ok.any():
        return max(0.0, float((ys[0] - ys[-1]) / (ts[-1] - ts[0])))
    return max(0.0, float(np.max((ys[ok] - later[ok]) / window)))


def check_fcrd(t, dp, capacity, t_step, product: FCRDProduct = FCRD, omega=None) -> dict:
    """FCR-D up's criteria on a step response: `dp` the delivered power (pu) after
    the frequency step at `t_step`. With the unit's speed `omega` (variable speed), one
    more: the speed is back above the guard at the end, since a unit that holds the
    reserve only by running on its speed guard is on its protection."""
    t, dp = np.asarray(t, float), np.asarray(dp, float)
    a_half = float(np.interp(t_step + product.t_half_s, t, dp))
    a_full = float(np.interp(t_step + product.t_full_s, t, dp))
    k = int(np.searchsorted(t, t_step + product.t_full_s - 1e-12))
    held = float(dp[k:].min()) if k < len(dp) else a_full
    crit = {"half_in_time": a_half >= 0.5 * REACHED * capacity,
            "full_in_time": a_full >= REACHED * capacity,
            "held": held >= REACHED * capacity,
            "test_complete": t[-1] >= t_step + product.t_full_s - 1e-9}
    if omega is not None:
        crit["speed_recovered"] = bool(omega[-1] >= master.OMEGA_GUARD)
    return {"capacity_pu": capacity, "at_half_pu": a_half, "at_full_pu": a_full,
            "held_min_pu": held, "criteria": crit, "pass": all(crit.values())}


# The capacity search: from C_MIN to C_MAX (pu), narrowed until the step from a pass
# to a fail is at most 5 %.
C_MIN = 0.01
C_MAX = 0.5
FAIL_ABOVE = 1.05


def search_capacity(trial, c_min=C_MIN, c_max=C_MAX, ratio=FAIL_ABOVE, guess=None) -> dict:
    """The largest capacity that passes. `trial(c)` returns (passed, details); the
    search assumes that a unit that fails at c fails above it too, and the result
    records the trials that show it at the end (`pass_at_capacity`, and `fail_above`:
    a fail at `ratio` times it, or at the bottom when nothing passes), so that the
    assumption is checked where it matters. `guess`
    (from a cheaper model of the test) is tried first, with its neighbour."""
    trials = {}
    known = {"lo": None, "hi": None}

    def run(c):
        if c not in trials:
            trials[c] = trial(c)
            if trials[c][0]:
                known["lo"] = c if known["lo"] is None else max(known["lo"], c)
            else:
                known["hi"] = c if known["hi"] is None else min(known["hi"], c)
        return trials[c]

    if guess is not None:
        guess = min(max(guess, c_min), c_max)
        if run(guess)[0]:
            if guess < c_max:
                run(min(guess * ratio, c_max))
        elif guess > c_min:
            run(max(guess / ratio, c_min))
    if known["hi"] is None and run(c_max)[0]:
        return {"capacity_pu": c_max, "pass_at_capacity": True, "fail_above": None,
                "bounded": False, "trials": trials}
    if known["lo"] is None and not run(c_min)[0]:
        return {"capacity_pu": 0.0, "pass_at_capacity": None, "fail_above": True,
                "bounded": True, "failing": run(c_min)[1], "trials": trials}
    while known["hi"] > known["lo"] * ratio:
        run(float(np.sqrt(known["lo"] * known["hi"])))
    lo = known["lo"]
    above = run(lo * ratio)
    return {"capacity_pu": lo, "pass_at_capacity": run(lo)[0], "fail_above": not above[0],
            "bounded": True, "failing": above[1], "trials": trials}


# The FCR-D test: the frequency imposed on the unit's controls steps at T_STEP and
# is held for FCRD_TEST_S, long enough for the unit's own speed to recover.
T_STEP = 1.0
FCRD_TEST_S = 90.0
F_N50 = 50.0


def fcrd_converter(capacity) -> dict:
    """The converter's droop for FCR-D up: zero down to 49.9 Hz (the dead band), the
    capacity at 49.5 Hz."""
    band = (F_N50 - FCRD.f_band_hz) / F_N50
    return {"K_f": capacity / ((FCRD.f_band_hz - FCRD.f_step_hz) / F_N50), "dz": band,
            "H_v": 0.0}


def rig_vshp(turbine_model, T_a, converter, frequency, t_end, p0=master.P0, plant=(),
             dt=master.DT) -> tuple[dict, object]:
    """The variable speed unit on an infinite bus: converter and VSHP.fmu, the grid's
    frequency imposed (`frequency(t)` in pu, held over each communication step), the
    injection the command. Returns (trace, the unit's Stop or None)."""
    from .unit import Unit, UnitConfig

    cfg = UnitConfig(turbine_model=turbine_model, p0=p0, converter=converter,
                     plant={"T_a": T_a, **master.governor_gains(T_a), **dict(plant)})
    names = ["omega", "g", "P_avail", "h", "x_st"]
    with Unit(cfg) as unit:
        rows = [[0.0, 0.0, *map(float, unit.plant.get(names)),
                 float(unit.converter.get(["P_sust"])[0])]]
        for k in range(round(t_end / dt)):
            t = k * dt
            if not unit.step_converter(t, dt, frequency(t)):
                break
            p = unit.power_command()
            if not unit.step_plant(t, dt, p):
                break
            rows.append([t + dt, p - p0, *map(float, unit.plant.get(names)),
                         float(unit.converter.get(["P_sust"])[0])])
        stop = unit.stop
    return dict(zip(["t", "dp", *names, "P_sust"], np.array(rows, dtype=float).T)), stop


def _stop_fields(stop) -> dict:
    return {"stalled": stop is not None, "stop_message": "" if stop is None else stop.message}


def fcrd_vshp(turbine_model, T_a, capacity, p0=master.P0, plant=(), dt=master.DT) -> dict:
    """The variable speed unit's FCR-D step test on the rig (rig_vshp)."""
    f_step = FCRD.f_step_hz / F_N50

    def frequency(t):
        return 1.0 if t < T_STEP - 1e-9 else f_step

    trace, stop = rig_vshp(turbine_model, T_a, fcrd_converter(capacity), frequency,
                           T_STEP + FCRD_TEST_S, p0, plant, dt)
    # The speed guard's criterion is a generating unit's: pumping, the guard is off
    # and the zone's low speed limit stops the run instead (a stall fails the test).
    guarded = dict(plant).get("operating_mode", 1) != master.PUMPING
    verdict = check_fcrd(trace["t"], trace["dp"], capacity, T_STEP,
                         omega=trace["omega"] if guarded else None)
    return {"trace": trace, **_stop_fields(stop), **verdict}


def fcrd_fixed_pump(capacity, p0=master.P_PUMP, dt=master.DT) -> dict:
    """The fixed-speed pump's FCR-D step test: the frequency step imposed on its
    shaft (master's fixed-speed pump: VSHP pumping, external shaft at the synchronous
    speed times the frequency); the delivered power is its mechanical power's change,
    as B0's (the rotor's kinetic energy is not counted). Nothing sets it: the same
    response whatever the capacity, its self-regulation."""
    t, dp = _fixed_pump_step(p0, dt)
    trace = {"t": t, "dp": dp}
    return {"trace": trace, "stalled": False, **check_fcrd(t, dp, capacity, T_STEP)}


@functools.lru_cache(maxsize=None)
def _fixed_pump_step(p0, dt):
    from ..fmu import CoSimulation
    from .unit import UnitConfig

    spec = master.Spec(master.FIXED_PUMP, p0=p0)
    w_sync = master.pump_sync_speed(p0)
    f_step = FCRD.f_step_hz / F_N50
    n = round((T_STEP + FCRD_TEST_S) / dt)
    with CoSimulation(UnitConfig().vshp_fmu, master.pump_plant_fixed(spec),
                      {"P_g": p0, "omega_shaft": w_sync}, tolerance=UnitConfig().tolerance,
                      name="fixed_pump_rig") as plant:
        run = plant.run(["P_m"], n * dt, dt, events={T_STEP: {"omega_shaft": w_sync * f_step}})
    if run.discarded:
        raise RuntimeError(f"the fixed-speed pump's FCR-D step stopped: {run.messages}")
    return run.time, run.values["P_m"] - p0


def fcrd_b0(capacity, p0=master.P0, dt=0.01) -> dict:
    """The conventional unit's FCR-D step test: its HYGOV (scipy on ANDES's equations,
    baseline.hygov_response) with the imposed speed, its permanent droop set so that
    the gate's steady power gain A_t gives the capacity at 49.5 Hz."""
    par = baseline.hygov_parameters(p0)
    d_omega = FCRD.f_step_hz / F_N50 - 1.0
    par["R"] = -d_omega * par["At"] / capacity
    t = np.arange(0.0, T_STEP + FCRD_TEST_S + 1e-9, dt)
    # The step as the shortest ramp the integrator resolves (one sample).
    omega = baseline.speed_step(T_STEP, d_omega, ramp=dt)
    p_m, g = baseline.hygov_response(par, p0, t, omega, gate=True)
    trace = {"t": t, "dp": p_m - p0, "g": g}
    return {"trace": trace, "stalled": False, **check_fcrd(t, trace["dp"], capacity, T_STEP)}


# VSHP's gate limits (docs/model.md §2), the same in the mapped HYGOV.
G_MAX = baseline.PLANT["g_max"]
G_RATE = baseline.PLANT["g_rate"]


def active_limits(trace, capacity, p0, t_demand=T_STEP, pump=None) -> list[str]:
    """What bound the unit in a test: its speed guard, its gate's limit or rate, the
    capability bound P_avail on the sustained power, the converter's rating; pumping
    (`pump` = the converter's floor and ceiling of absorbed power, the pump's zone
    with its margin), the floor: the absorbed power down to within 1 % of it."""
    t, out = trace["t"], []
    if pump is not None:
        # The guide vanes stand at g_pump and the guard is off: only the zone binds.
        if len(t) and -(p0 + np.nanmax(trace["dp"])) <= pump[0] * (1 + TOLERANCE):
            out.append("the converter's floor, P_pump_min·(1 + pump_margin)")
        return out
    if "omega" in trace and np.nanmin(trace["omega"]) < master.OMEGA_GUARD:
        out.append("speed guard")
    g = trace["g"]
    if np.nanmax(g) >= G_MAX - 1e-6:
        out.append("gate limit")
    if len(t) > 1 and np.nanmax(np.abs(np.diff(g) / np.diff(t))) >= 0.99 * G_RATE:
        out.append("gate rate")
    # The sustained demand is p0 + capacity from a second after the step on.
    late = t >= t_demand + 1.0
    if "P_sust" in trace and late.any() and \
            np.nanmin(trace["P_sust"][late]) < p0 + capacity - 1e-9:
        out.append("capability bound (P_avail)")
    if p0 + capacity > CONVERTER_P_MAX:
        out.append("converter rating")
    return out


CONVERTER_P_MAX = 1.1


def stop_reason(message) -> str:
    """What stopped the unit, from VSHP's discard message: the quantity, its value and
    the bound, without the step's preamble and the explanation after them."""
    return message.split(": ", 2)[-1].split(" (")[0]


def limited_by(result) -> str:
    """The failed criteria of a failing test, and what was active in it."""
    failed = [k for k, ok in result["criteria"].items() if not ok]
    if result.get("stalled"):
        failed.append(f"stall: {stop_reason(msg)}" if (msg := result.get("stop_message"))
                      else "stall")
    active = ", ".join(result["limits"]) or "no limit active: the response is too slow"
    return f"{', '.join(failed)} ({active})"


# The FFR test: the 50 Hz system's trip, long enough for the hold, the ramp back and
# the second dip.
FFR_T_END = 40.0


@functools.lru_cache(maxsize=None)
def _reference_run(spec: master.Spec) -> master.Result:
    return master.run(spec)


def ffr_specs(unit, turbine_model, T_a, capacity, system, p0=master.P0, plant=()):
    """(the run with FFR, the same run without it): the delivered power is the
    difference of their injections, so that what the event itself does to the
    injection (the voltage dip at the terminal) is not counted as reserve."""
    common = dict(turbine_model=turbine_model, event="trip", T_a=T_a, p0=p0,
                  t_end=FFR_T_END, plant=tuple(plant), system=system)
    if unit == "vshp":
        return (master.Spec("vshp", support="ffr", ffr=capacity, **common),
                master.Spec("vshp", support="none", **common))
    if unit == master.FIXED_PUMP:
        common.update(turbine_model=1, plant=())
    return master.Spec(unit, ffr=capacity, **common), master.Spec(unit, **common)


def ffr_grid(unit, turbine_model, T_a, capacity, system, p0=master.P0, plant=()) -> dict:
    spec, ref_spec = ffr_specs(unit, turbine_model, T_a, capacity, system, p0, plant)
    if unit == master.FIXED_PUMP:
        return ffr_fixed_pump(ref_spec, capacity)
    r, ref = master.run(spec), _reference_run(ref_spec)
    d, f_n = r.data, spec.grid_system().f_n
    dp = d["P_inj"] - ref.data["P_inj"]
    verdict = check_ffr(d["t"], d["f_bus8"] * f_n, dp, capacity, d["f_coi"] * f_n)
    if r.stalled:
        verdict["pass"] = False
    trace = {"t": d["t"], "dp": dp, "omega": d["omega"], "g": d["g"], "h": d["h"],
             "x_st": d["x_st"], "f_coi_hz": d["f_coi"] * f_n}
    return {"trace": trace, "stalled": r.stalled, "stop_message": r.stop_message, **verdict}


def ffr_fixed_pump(spec, capacity) -> dict:
    """The fixed-speed pump's FFR in the grid: it has no reserve mode, so the run with
    FFR and the run without are the same run, and the delivered power, their
    difference as for every unit, is zero; the trace keeps the run's own injection
    change (its inertia and self-regulation) beside it."""
    r = _reference_run(spec)
    d, f_n = r.data, spec.grid_system().f_n
    dp = np.zeros_like(d["P_inj"])    # the run with FFR is the run without
    verdict = check_ffr(d["t"], d["f_bus8"] * f_n, dp, capacity, d["f_coi"] * f_n)
    trace = {"t": d["t"], "dp": dp, "natural_dp": d["P_inj"] - d["P_inj"][0],
             "f_coi_hz": d["f_coi"] * f_n}
    return {"trace": trace, "stalled": False, **verdict}


PRODUCTS = ("FFR", "FCR-D")
T_AS = (6.0, 10.0)
# Best-efficiency operation's cost in reserve: the Euler unit at T_a = 6 s, both speed
# references, at full and at 80 % head.
SPEED_CASES = ((1, 1.0), (2, 1.0), (1, 0.8), (2, 0.8))


def _summary(result) -> dict:
    return {k: v for k, v in result.items() if k != "trace"}


def _thin(trace, every=5) -> dict:
    """Part of a trace for a figure: every `every`-th sample of time, power, speed."""
    return {k: np.asarray(trace[k])[::every].tolist() for k in ("t", "dp", "omega")
            if k in trace}


def ffr_rig(unit, turbine_model, T_a, capacity, system, p0=master.P0, plant=()) -> dict:
    """FFR on the rig: the unit alone under the frequency its bus had in the same trip
    without the reserve (the unit's own effect on a large system's frequency is
    small; the grid runs judge it). The cheap model of the test the capacity search
    starts from."""
    _, ref_spec = ffr_specs(unit, turbine_model, T_a, capacity, system, p0, plant)
    ref = _reference_run(ref_spec)
    f_n = ref_spec.grid_system().f_n
    t_ref, f_ref = ref.data["t"], ref.data["f_bus8"]

    def frequency(t):
        return float(np.interp(t, t_ref, f_ref))

    if unit == "vshp":
        conv = master.converter_setup("ffr", T_a, capacity)[0]
        trace, stop = rig_vshp(turbine_model, T_a, conv, frequency, FFR_T_END, p0, plant)
        stalled = stop is not None
    else:
        trace, stalled = ffr_b0_rig(capacity, p0, t_ref, f_ref), False
    verdict = check_ffr(trace["t"], np.interp(trace["t"], t_ref, f_ref) * f_n, trace["dp"],
                        capacity, None)
    return {"trace": trace, "stalled": stalled, **verdict,
            "pass": verdict["pass"] and not stalled}


def ffr_b0_rig(capacity, p0, t_ref, f_ref) -> dict:
    """The conventional unit's FFR on the rig: its HYGOV (scipy) with the imposed
    speed and the relay's schedule on its load reference."""
    par = baseline.hygov_parameters(p0)
    relay = master.FFRRelay(capacity)
    t = t_ref[t_ref <= FFR_T_END + 1e-9]
    aux = np.array([relay(tt, f) for tt, f in zip(t, f_ref)]) * par["R"] / par["At"]
    p_m, g = baseline.hygov_response(par, p0, t, lambda tt: np.interp(tt, t_ref, f_ref),
                                     gate=True, aux=lambda tt: np.interp(tt, t, aux))
    return {"t": t, "dp": p_m - p0, "g": g, "omega": np.interp(t, t_ref, f_ref)}


def trial_fn(product, unit, turbine_model, T_a, system, plant=(), rig=False, p0=master.P0,
             pump=None):
    """c -> (passed, summary) of one product test at capacity c (FFR: in the grid, or
    with `rig` on the rig), the unit dispatched at `p0`; `pump` the pumping unit's
    converter's bounds of absorbed power (_converter_floor)."""
    def trial(c):
        if product == "FCR-D":
            r = (fcrd_vshp(turbine_model, T_a, c, p0=p0, plant=plant) if unit == "vshp" else
                 fcrd_fixed_pump(c, p0) if unit == master.FIXED_PUMP else fcrd_b0(c))
            t_demand = T_STEP
        else:
            r = (ffr_rig if rig else ffr_grid)(unit, turbine_model, T_a, c, system, p0=p0,
                                               plant=plant)
            t_demand = r["t_crossing_s"] or 0.0
        r["limits"] = (["no controller: its power follows the frequency by the pump's "
                        "characteristic alone"]
                       if unit == master.FIXED_PUMP else
                       active_limits(r["trace"], c, p0, t_demand, pump))
        return r["pass"], {**_summary(r), "trace": _thin(r["trace"])}
    return trial


def search_row(args) -> dict:
    """The capacity search of one (system, product, unit, model, T_a, speed case[, p0,
    operating_mode]): the dispatch defaults to the study's P0, generating."""
    system, product, unit, turbine_model, T_a, speed_reference, h_0 = args[:7]
    p0, mode = (tuple(args[7:]) + (master.P0, 1)[len(args[7:]):])[:2]
    plant = master.speed_plant(speed_reference, h_0)
    pump = floor = None
    if mode == master.PUMPING and unit == "vshp":
        plant += master.PUMP_PLANT
        pump = pump_limits(T_a, p0, plant)
        floor = _converter_floor(pump)
    guess = None
    if product == "FFR" and unit != master.FIXED_PUMP:
        # The rig's capacity first; the grid search then starts there.
        rig = search_capacity(trial_fn(product, unit, turbine_model, T_a, system, plant, True,
                                       p0, floor))
        guess = rig["capacity_pu"]
    res = search_capacity(trial_fn(product, unit, turbine_model, T_a, system, plant,
                                   p0=p0, pump=floor), guess=guess)
    if not res["bounded"]:
        limit = f"not reached: the unit passes at the search's top, {C_MAX:g} pu"
    else:
        limit = limited_by(res["failing"])
    at = res["trials"].get(res["capacity_pu"])
    trace = None if at is None else at[1].pop("trace")
    if res.get("failing"):
        res["failing"] = _summary(res["failing"])
    return {"trace": trace, "system": system, "product": product, "unit": unit,
            "turbine": (master.TURBINE_MODELS[turbine_model] if unit == "vshp" else
                        "HYGOV" if unit == "B0" else None),
            "T_a": T_a, "p0": p0, "operating_mode": mode,
            "P_pump_min": None if pump is None else pump[0],
            "P_pump_max": None if pump is None else pump[1],
            "speed_reference": speed_reference, "h_0": h_0,
            "capacity_mw": res["capacity_pu"] * S_H_MW,
            "pass_at_capacity": res["pass_at_capacity"], "fail_above": res["fail_above"],
            "limited_by": limit, "trials": len(res["trials"]),
            "rig_capacity_mw": None if guess is None else guess * S_H_MW,
            "at_capacity": None if at is None else at[1], "failing": res.get("failing")}


S_H_MW = 100.0


def _converter_floor(pump) -> tuple[float, float]:
    """The converter's bounds of absorbed power from the pump's zone (P_pump_min,
    P_pump_max): the fraction `pump_margin` inside it, and its rating."""
    from .pumping import pump_margin

    m = pump_margin()
    return pump[0] * (1 + m), min(pump[1] * (1 - m), CONVERTER_P_MAX)


def pump_limits(T_a, p0, plant) -> tuple[float, float]:
    """The pumping unit's (P_pump_min, P_pump_max): VSHP's outputs at its start."""
    from ..fmu import CoSimulation
    from .unit import UnitConfig

    cfg = UnitConfig()
    with CoSimulation(cfg.vshp_fmu, {"T_a": T_a, **dict(plant)}, {"P_g": p0},
                      tolerance=cfg.tolerance, name="vshp_limits") as fmu:
        lo, hi = map(float, fmu.get(["P_pump_min", "P_pump_max"]))
    return lo, hi


def search_cases(system) -> list[tuple]:
    cases = []
    for product in PRODUCTS:
        for T_a in T_AS:
            cases += [(system, product, "vshp", m, T_a, 1, 1.0) for m in master.TURBINE_MODELS]
            cases.append((system, product, "B0", 1, T_a, 1, 1.0))
        cases += [(system, product, "vshp", 1, T_AS[0], sr, h) for sr, h in SPEED_CASES
                  if (sr, h) != (1, 1.0)]
    return cases


def study(system, jobs=None, cases=None) -> list[dict]:
    from .batch import map_jobs

    return map_jobs(search_row, cases or search_cases(system), jobs)
