"""Best-efficiency operation against support (docs/grid-study.md): what running at the
speed of best efficiency (VSHP's `speed_reference = 2`) gains in efficiency over a
day's dispatch, and what it costs in kinetic energy above the speed guard, from
VSHP.fmu's own steady states (Euler turbine: the only model with an efficiency
maximum inside the speed range; the others would run at the range's bound)."""

from __future__ import annotations

import numpy as np

from ..fmu import steady_state
from . import master
from .unit import VSHP_FMU

HEADS = (1.0, 0.8)
# A day's dispatch: hourly, lowest at 03:00, highest at 15:00, between P_LOW and the
# head's P_HIGH (pu). At 80 % head the unit cannot give 0.9 pu at any speed (its
# largest steady power at nominal speed is 0.77 pu): its day tops out at 0.75 pu.
P_LOW = 0.3
P_HIGH = {1.0: 0.9, 0.8: 0.75}
HOURS = np.arange(24)


def day_dispatch(h_0) -> np.ndarray:
    mid, amp = 0.5 * (P_HIGH[h_0] + P_LOW), 0.5 * (P_HIGH[h_0] - P_LOW)
    return mid - amp * np.cos(2 * np.pi * (HOURS - 3) / 24)


def kinetic_above_guard(omega, T_a):
    """The shaft's kinetic energy above the speed guard (pu·s of the rating):
    T_a/2 (omega^2 - omega_guard^2)."""
    return 0.5 * T_a * (omega ** 2 - master.OMEGA_GUARD ** 2)


def operating_point(p0, h_0, speed_reference, turbine_model=1) -> dict:
    names = ["omega", "eta_total", "eta_h", "P_avail", "g"]
    s = steady_state(VSHP_FMU, {"turbine_model": turbine_model, "h_0": h_0,
                                "speed_reference": speed_reference}, p0, 1.0, names)
    return {k: float(v) for k, v in s.items()}


def study(T_a=master.T_A) -> dict:
    """Per head: the operating points at both speed references over the day's
    dispatch, the efficiency gained (percentage points, and the water saved for the
    same energy) and the kinetic energy above the guard at both speeds."""
    out = {"T_a": T_a, "heads": []}
    for h_0 in HEADS:
        p = day_dispatch(h_0)
        grid = np.unique(np.round(np.linspace(P_LOW, P_HIGH[h_0], 13), 6))
        fixed = [operating_point(x, h_0, 1) for x in grid]
        best = [operating_point(x, h_0, 2) for x in grid]
        eta_f = np.interp(p, grid, [o["eta_total"] for o in fixed])
        eta_b = np.interp(p, grid, [o["eta_total"] for o in best])
        # The same energy with less water: the flow needed goes as P/eta.
        water_saved = 1.0 - float(np.sum(p / eta_b) / np.sum(p / eta_f))
        out["heads"].append({
            "h_0": h_0, "dispatch": p.tolist(), "p0": grid.tolist(),
            "fixed": fixed, "best": best,
            "gain_pp": [100 * (b["eta_total"] - f["eta_total"]) for f, b in zip(fixed, best)],
            "kinetic_fixed_pu_s": [kinetic_above_guard(f["omega"], T_a) for f in fixed],
            "kinetic_best_pu_s": [kinetic_above_guard(b["omega"], T_a) for b in best],
            "day_mean_gain_pp": float(100 * np.sum(p * (eta_b - eta_f)) / np.sum(p)),
            "day_water_saved": water_saved,
        })
    return out
