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

The delivered power is the injection minus the injection before the event. "Full"
means within REACHED of the capacity: the measuring tolerance of the test.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import baseline, master

REACHED = 0.99
# The deactivation rate is measured as the steepest fall over this window (s).
RATE_WINDOW_S = 1.0
# A rate exactly at the limit passes: the relative rounding of the measured slope.
RATE_RESOLUTION = 1e-9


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
    the delivered power (pu), `f_system_hz` the system frequency for the dips."""
    t, dp = np.asarray(t, float), np.asarray(dp, float)
    full = REACHED * capacity
    t_cross = _crossing_down(t, np.asarray(f_trigger_hz, float), product.f_activation_hz)
    first, later = master.dips(t, np.asarray(f_system_hz, float))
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
        row["deactivation_max_per_s"] <= product.deactivation_per_s * (1 + RATE_RESOLUTION)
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


def check_fcrd(t, dp, capacity, t_step, product: FCRDProduct = FCRD) -> dict:
    """FCR-D up's criteria on a step response: `dp` the delivered power (pu) after
    the frequency step at `t_step`."""
    t, dp = np.asarray(t, float), np.asarray(dp, float)
    a_half = float(np.interp(t_step + product.t_half_s, t, dp))
    a_full = float(np.interp(t_step + product.t_full_s, t, dp))
    k = int(np.searchsorted(t, t_step + product.t_full_s - 1e-12))
    held = float(dp[k:].min()) if k < len(dp) else a_full
    crit = {"half_in_time": a_half >= 0.5 * REACHED * capacity,
            "full_in_time": a_full >= REACHED * capacity,
            "held": held >= REACHED * capacity,
            "test_complete": t[-1] >= t_step + product.t_full_s - 1e-9}
    return {"capacity_pu": capacity, "at_half_pu": a_half, "at_full_pu": a_full,
            "held_min_pu": held, "criteria": crit, "pass": all(crit.values())}


# The capacity search: from C_MIN to C_MAX (pu), narrowed until the step from a pass
# to a fail is at most 5 %.
C_MIN = 0.01
C_MAX = 0.5
FAIL_ABOVE = 1.05


def search_capacity(trial, c_min=C_MIN, c_max=C_MAX, ratio=FAIL_ABOVE) -> dict:
    """The largest capacity that passes. `trial(c)` returns (passed, details); the
    search assumes that a unit that fails at c fails above it too, and the result
    records the trials that show it at the end (a pass at the capacity, a fail at
    `ratio` times it), so that the assumption is checked where it matters."""
    trials = {}

    def run(c):
        if c not in trials:
            trials[c] = trial(c)
        return trials[c]

    if run(c_max)[0]:
        return {"capacity_pu": c_max, "pass_at_capacity": True, "fail_above": None,
                "bounded": False, "trials": trials}
    if not run(c_min)[0]:
        return {"capacity_pu": 0.0, "pass_at_capacity": None, "fail_above": False,
                "bounded": True, "failing": run(c_min)[1], "trials": trials}
    lo, hi = c_min, c_max
    while hi > lo * ratio:
        mid = float(np.sqrt(lo * hi))
        if run(mid)[0]:
            lo = mid
        else:
            hi = mid
    above = run(lo * ratio)
    return {"capacity_pu": lo, "pass_at_capacity": run(lo)[0], "fail_above": above[0],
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


def fcrd_vshp(turbine_model, T_a, capacity, p0=master.P0, plant=(), dt=master.DT) -> dict:
    """The variable speed unit's FCR-D step test: converter and VSHP.fmu, the grid an
    infinite bus at the imposed frequency (injection = command). Returns the
    trajectory and its verdict."""
    from .unit import Unit, UnitConfig

    cfg = UnitConfig(turbine_model=turbine_model, p0=p0, converter=fcrd_converter(capacity),
                     plant={"T_a": T_a, **master.governor_gains(T_a), **dict(plant)})
    f_step = FCRD.f_step_hz / F_N50
    n = round((T_STEP + FCRD_TEST_S) / dt)
    names = ["omega", "g", "P_avail", "h", "x_st"]
    with Unit(cfg) as unit:
        rows = [[0.0, 0.0, *map(float, unit.plant.get(names)),
                 float(unit.converter.get(["P_sust"])[0])]]
        for k in range(n):
            t = k * dt
            f = 1.0 if t < T_STEP - 1e-9 else f_step
            if not unit.step_converter(t, dt, f):
                break
            p = unit.power_command()
            if not unit.step_plant(t, dt, p):
                break
            rows.append([t + dt, p - p0, *map(float, unit.plant.get(names)),
                         float(unit.converter.get(["P_sust"])[0])])
        stop = unit.stop
    trace = dict(zip(["t", "dp", *names, "P_sust"], np.array(rows, dtype=float).T))
    verdict = check_fcrd(trace["t"], trace["dp"], capacity, T_STEP)
    return {"trace": trace, "stalled": stop is not None, **verdict}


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


def active_limits(trace, capacity, p0, t_demand=T_STEP) -> list[str]:
    """What bound the unit in a test: its speed guard, its gate's limit or rate, the
    capability bound P_avail on the sustained power, the converter's rating."""
    t, out = trace["t"], []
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


def limited_by(result) -> str:
    """The failed criteria of a failing test, and what was active in it."""
    failed = [k for k, ok in result["criteria"].items() if not ok]
    if result.get("stalled"):
        failed.append("stall")
    return f"{', '.join(failed)} ({', '.join(result['limits']) or 'no limit active'})"
