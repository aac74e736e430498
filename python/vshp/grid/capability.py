"""What the unit can give, from VSHP.fmu alone (internal shaft): the largest step
of the power drawn from the shaft that the unit holds for 30 s with its speed above
the guard, per turbine model, T_a and dispatch; and the hydraulic envelope (head at
the turbine, surge tank level) such steps cost."""

from __future__ import annotations

import numpy as np

from ..fmu import CoSimulation
from . import master
from .unit import VSHP_FMU

HOLD_S = 30.0
T_STEP = 1.0
DT = 0.05
DP_MAX = 1.0      # pu, the top of the search (P_g stays within its range)
DP_TOL = 1e-3     # pu


def step_response(turbine_model, T_a, p0, dp, fmu=VSHP_FMU, hold=HOLD_S, gains=None) -> dict:
    """P_g stepped from p0 to p0 + dp at T_STEP and held for `hold` s: whether the unit
    held it above the guard, and its speed and hydraulic extremes. `gains`: the
    governor's (default: the study's, scaled with T_a)."""
    names = ["omega", "h", "x_st", "P_m"]
    params = {"turbine_model": turbine_model, "T_a": T_a,
              **(master.governor_gains(T_a) if gains is None else gains)}
    with CoSimulation(fmu, params, {"P_g": p0, "omega_ref": 1.0}, tolerance=1e-8,
                      name="capability") as s:
        r = s.run(names, T_STEP + hold, DT, events={T_STEP: {"P_g": p0 + dp}})
    v = r.values
    held = (not r.discarded) and float(v["omega"].min()) > master.OMEGA_GUARD
    return {"dp": dp, "held": held, "stalled": r.discarded, "t_end_s": float(r.time[-1]),
            "omega_min": float(v["omega"].min()),
            "h_min": float(v["h"].min()), "h_max": float(v["h"].max()),
            "x_st_min": float(v["x_st"].min()), "x_st_max": float(v["x_st"].max())}


def largest_step(turbine_model, T_a, p0, fmu=VSHP_FMU) -> dict:
    """The largest step held (bisection to DP_TOL); `bounded` False when even DP_MAX
    is held."""
    if step_response(turbine_model, T_a, p0, DP_MAX, fmu)["held"]:
        return {"dp_max": DP_MAX, "bounded": False}
    lo, hi = 0.0, DP_MAX
    while hi - lo > DP_TOL:
        mid = 0.5 * (lo + hi)
        if step_response(turbine_model, T_a, p0, mid, fmu)["held"]:
            lo = mid
        else:
            hi = mid
    return {"dp_max": lo, "bounded": True, "fails_at": hi}


P0S = (0.3, 0.45, 0.6, 0.75, 0.9)
T_AS = (6.0, 10.0, 20.0)


def _one(args):
    m, T_a, p0 = args
    return {"turbine_model": m, "T_a": T_a, "p0": p0, **largest_step(m, T_a, p0)}


def _envelope(args):
    m, dp = args
    return {"turbine_model": m, **step_response(m, master.T_A, master.P0, dp)}


def gain_scaling(T_a=master.T_A, p0=master.P0, dp=0.02, hold=120.0, fmu=VSHP_FMU) -> dict:
    """A small step at T_a with the governor's gains as tuned for T_a = 20 s and as
    scaled with T_a/20: why the study scales them."""
    return {"T_a": T_a, "p0": p0, "dp": dp, "hold_s": hold,
            "unscaled": step_response(1, T_a, p0, dp, fmu, hold, gains=master.GAINS),
            "scaled": step_response(1, T_a, p0, dp, fmu, hold)}


def study(jobs=None) -> dict:
    """The capability table over models x T_a x p0, and the envelope of steps up to
    the capability at T_a = 6 s, p0 = 0.6."""
    from .batch import map_jobs

    cases = [(m, T_a, p0) for m in master.TURBINE_MODELS for T_a in T_AS for p0 in P0S]
    table = map_jobs(_one, cases, jobs)
    env_cases = []
    for row in table:
        if row["T_a"] == master.T_A and row["p0"] == master.P0:
            for dp in np.linspace(0.05, 1.0, 20) * row["dp_max"]:
                env_cases.append((row["turbine_model"], float(dp)))
    return {"hold_s": HOLD_S, "omega_guard": master.OMEGA_GUARD, "table": table,
            "envelope": map_jobs(_envelope, env_cases, jobs), "gain_scaling": gain_scaling()}
