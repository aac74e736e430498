"""The single-process co-simulation master: ANDES (vshp_grid.grid) and the unit's
two FMUs (vshp_grid.unit), exchanging every `dt` = 20 ms (docs/grid-study.md).

One communication step t_k -> t_k+1:

1. the unit reads the frequency at bus 8 at t_k and steps (converter, then VSHP);
2. the converter's P_e at t_k+1 goes into REECA1's Pref0, and ANDES steps. Its
   trapezoidal rule then sees the command move from P_e(t_k) to P_e(t_k+1) over the
   step, the same line along which VSHP draws P_g.

A stall (VSHP's fmi2Discard) ends the whole run at the last time both sides reached;
the result says so (`stalled`, `t_stop`, the FMU's message).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .grid import F_N, Disturbance, Grid
from .unit import CONVERTER_OUTPUTS, PLANT_OUTPUTS, Unit, UnitConfig

DT = 0.02
T_END = 60.0
P0 = 0.6
TURBINE_MODELS = {1: "Euler", 2: "IEEE", 3: "Hygov", 4: "Linearised"}

# G1: the unit's frequency support against a 30 MW load step at bus 9.
G1 = Disturbance(30.0, 2.0)
# G2: a 100 MW power deficit at bus 9 (what losing 100 MW of generation does to the
# frequency) met with a 1 % droop: the droop asks for more than P_max = 1.1, and the
# quasi-steady frequency deviation keeps it there.
G2 = Disturbance(100.0, 2.0)
K_F_OVERLOAD = 100.0
# Virtual inertia: the inertia constant the unit's rotor really has (T_a/2 = 10 s),
# on a frequency filtered over 0.2 s: the bus frequency swings for ~0.1 s after the
# step (the voltage angle jumps), and its derivative through the default 20 ms
# filter first pushes the power the wrong way.
H_V, T_F_INERTIA = 10.0, 0.2

CASES = {
    "none": (G1, {"K_f": 0.0, "H_v": 0.0}),
    "droop": (G1, {"K_f": 20.0, "H_v": 0.0}),
    "droop_inertia": (G1, {"K_f": 20.0, "H_v": H_V, "T_f": T_F_INERTIA}),
    "overload_unguarded": (G2, {"K_f": K_F_OVERLOAD, "H_v": 0.0, "omega_trip": 0.0}),
    "overload_guarded": (G2, {"K_f": K_F_OVERLOAD, "H_v": 0.0, "omega_trip": 0.8,
                              "omega_guard": 0.9}),
}
GRID_COLUMNS = ["f_coi", "f_bus8", "P_inj"]
COLUMNS = ["t", *GRID_COLUMNS, *CONVERTER_OUTPUTS, *PLANT_OUTPUTS]


@dataclass
class Result:
    turbine_model: int
    case: str
    data: dict                 # column -> np.ndarray, one row per communication point
    t_event: float | None
    T_a: float                 # the unit's mechanical starting time (s)
    stalled: bool = False
    t_stop: float | None = None
    stop_message: str = ""
    timing: dict = field(default_factory=dict)

    def metrics(self) -> dict:
        return metrics(self)


class Recorder:
    """Rows of COLUMNS, one per communication point."""

    def __init__(self):
        self.rows = []

    def add(self, t, grid_sample, unit_outputs):
        self.rows.append([t, *grid_sample, *(unit_outputs[k] for k in
                                             CONVERTER_OUTPUTS + PLANT_OUTPUTS)])

    def columns(self) -> dict:
        a = np.array(self.rows, dtype=float)
        return {c: a[:, i] for i, c in enumerate(COLUMNS)}


def case_setup(case: str, turbine_model: int, **overrides):
    """(Disturbance, UnitConfig) of a named case."""
    if case not in CASES:
        raise ValueError(f"unknown case {case!r}; one of {list(CASES)}")
    disturbance, converter = CASES[case]
    cfg = UnitConfig(turbine_model=turbine_model, p0=P0, converter=dict(converter))
    cfg.converter.update(overrides.pop("converter", {}))
    for k, v in overrides.items():
        setattr(cfg, k, v)
    return disturbance, cfg


def run(turbine_model: int, case: str, t_end=T_END, dt=DT, disturbance="case",
        **overrides) -> Result:
    """One run of the study. `disturbance`: "case" (the case's), None (undisturbed)
    or a Disturbance."""
    dist, cfg = case_setup(case, turbine_model, **overrides)
    if disturbance != "case":
        dist = disturbance
    t0 = time.perf_counter()
    grid = Grid(cfg.p0, dist, dt)
    rec = Recorder()
    with Unit(cfg, f0=grid.unit_frequency()) as unit:
        t_setup = time.perf_counter() - t0
        if abs(grid.p0 - cfg.p0) > 1e-12:
            raise RuntimeError(f"ANDES starts the converter at {grid.p0}, not {cfg.p0}")
        rec.add(0.0, grid.sample(), unit.outputs())
        t_unit = t_grid = 0.0
        n = round(t_end / dt)
        for k in range(n):
            t = k * dt
            a = time.perf_counter()
            ok = unit.step(t, dt, grid.unit_frequency())
            b = time.perf_counter()
            t_unit += b - a
            if not ok:
                break
            grid.set_unit_power(unit.power_command())
            grid.step((k + 1) * dt)
            t_grid += time.perf_counter() - b
            rec.add((k + 1) * dt, grid.sample(), unit.outputs())
        stop, T_a = unit.stop, unit.T_a
    return make_result(turbine_model, case, rec, dist, stop, T_a,
                       {"setup_s": t_setup, "grid_s": t_grid, "unit_s": t_unit,
                        "total_s": time.perf_counter() - t0})


def make_result(turbine_model, case, rec: Recorder, dist, stop, T_a, timing) -> Result:
    steps = max(len(rec.rows) - 1, 1)
    timing = dict(timing, steps=len(rec.rows) - 1)
    for side in ("grid", "unit"):
        if f"{side}_s" in timing:
            timing[f"{side}_ms_per_step"] = 1e3 * timing[f"{side}_s"] / steps
    return Result(turbine_model, case, rec.columns(), None if dist is None else dist.t, T_a,
                  stalled=stop is not None, t_stop=stop.t_last if stop else None,
                  stop_message=stop.message if stop else "", timing=timing)


def rocof(t, f, t_event, window=0.5):
    """The steepest mean slope of `f` over `window` seconds from `t_event` on
    (units of f per second; negative for a falling frequency)."""
    if t_event is None:
        return 0.0
    dt = t[1] - t[0]
    w = max(1, round(window / dt))
    k0 = int(np.searchsorted(t, t_event - 1e-9))
    if k0 + w >= len(t):
        return 0.0
    slopes = (f[k0 + w:] - f[k0:-w]) / (t[k0 + w:] - t[k0:-w])
    return float(slopes[np.argmax(np.abs(slopes))])


def end_slope(t, y, span=5.0):
    """Mean slope of `y` over the last `span` seconds (is the unit still slowing down?)."""
    k = int(np.searchsorted(t, t[-1] - span - 1e-9))
    return float((y[-1] - y[k]) / (t[-1] - t[k])) if t[-1] > t[k] else 0.0


def metrics(r: Result) -> dict:
    d = r.data
    return {
        "turbine_model": r.turbine_model,
        "turbine": TURBINE_MODELS[r.turbine_model],
        "case": r.case,
        "nadir_hz": float(d["f_coi"].min() * F_N),
        "t_nadir_s": float(d["t"][np.argmin(d["f_coi"])]),
        "rocof_hz_s": rocof(d["t"], d["f_coi"] * F_N, r.t_event),
        "f_end_hz": float(d["f_coi"][-1] * F_N),
        "omega_min": float(d["omega"].min()),
        "omega_end_slope": end_slope(d["t"], d["omega"]),
        "P_g_max": float(d["P_g"].max()),
        "stalled": bool(r.stalled),
        "t_stop_s": r.t_stop,
        "t_end_s": float(d["t"][-1]),
    }
