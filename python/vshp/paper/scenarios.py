"""Scenarios S1-S3 (step responses) and F1 (efficiency curves) of docs/model.md
§11 through the FMU's Co-Simulation interface, and the stall demo of
claim 8."""

from __future__ import annotations

import math
import re

import numpy as np

from .. import fmu as F
from .linear import write_rows_csv

STEP_OUTPUTS = ["omega", "P_m", "g", "h", "q", "T_m", "h_j", "x_st", "q_hr", "eta_h",
                "eta_total", "g_ref"]
STEP_PENSTOCK = "travelling_wave"  # the FMU's default; the paper's non-linear model


def scenario_setup(sid: str) -> dict:
    """Initial inputs, the step and which models (docs/model.md §11)."""
    if sid == "S1":
        return dict(models=["euler"], inputs={"P_g": 0.5, "omega_ref": 1.0},
                    step={"P_g": 0.9}, t_step=5.0, stop=300.0,
                    title="S1: power step P_g 0.5 → 0.9 pu at t = 5 s, ω_ref = 1 pu")
    if sid == "S2":
        return dict(models=F.MODELS, inputs={"P_g": 0.9, "omega_ref": 1.0},
                    step={"P_g": 0.3}, t_step=5.0, stop=300.0,
                    title="S2: power step P_g 0.9 → 0.3 pu at t = 5 s, ω_ref = 1 pu")
    if sid == "S3":
        return dict(models=F.MODELS, inputs={"P_g": 0.6, "omega_ref": 1.0},
                    step={"omega_ref": 0.95}, t_step=5.0, stop=300.0,
                    title="S3: speed step ω_ref 1.00 → 0.95 pu at t = 5 s, P_g = 0.6 pu")
    raise ValueError(sid)


def params_for(model: str, penstock: str = STEP_PENSTOCK, extra=None) -> dict:
    return {"turbine_model": F.TURBINES[model], "penstock_model": F.PENSTOCKS[penstock],
            **(extra or {})}


def step_response(fmu_path, sid, dt=0.02, outputs=STEP_OUTPUTS, penstock=STEP_PENSTOCK,
                  stop=None):
    """{model: Run} for scenario sid; each run also carries the equilibrium
    the initialisation computes for the final inputs (run.final_equilibrium)."""
    st = scenario_setup(sid)
    stop = stop or st["stop"]
    runs = {}
    for model in st["models"]:
        p = params_for(model, penstock)
        with F.CoSimulation(fmu_path, p, st["inputs"]) as cs:
            run = cs.run(outputs, stop, dt, {st["t_step"]: st["step"]})
        final_inputs = {**st["inputs"], **st["step"]}
        run.final_equilibrium = F.steady_state(fmu_path, p, final_inputs["P_g"],
                                               final_inputs["omega_ref"], outputs)
        runs[model] = run
    return runs


def write_step_csv(runs, path):
    """One wide CSV: time, then <model>.<output> columns (same time grid)."""
    models = list(runs)
    n = min(len(runs[m].time) for m in models)
    cols = {"time": runs[models[0]].time[:n]}
    for m in models:
        for k, v in runs[m].values.items():
            cols[f"{m}.{k}"] = v[:n]
    keys = list(cols)
    with open(path, "w") as f:
        f.write(",".join(keys) + "\n")
        for i in range(n):
            f.write(",".join(f"{cols[k][i]:.9g}" for k in keys) + "\n")


def step_metrics(run, t_step=5.0) -> dict:
    """Numbers the report quotes: extremes after the step, end values and
    their distance to the final equilibrium, dominant oscillation of h."""
    t, v = run.time, run.values
    after = t >= t_step
    m = {}
    for k in ("omega", "P_m", "g", "h", "q"):
        m[f"{k}_min"] = float(v[k][after].min())
        m[f"{k}_max"] = float(v[k][after].max())
        m[f"{k}_end"] = float(v[k][-1])
        if getattr(run, "final_equilibrium", None):
            m[f"{k}_eq"] = float(run.final_equilibrium[k])
    g_closed = np.flatnonzero(after & (v["g"] < 1e-3))
    m["t_vanes_closed"] = float(t[g_closed[0]]) if len(g_closed) else float("nan")
    t_h = m["t_vanes_closed"] if len(g_closed) else t_step + 1.0
    m["h_osc_hz"] = dominant_frequency(t, v["h"], t_h, t_h + 40.0)
    m["h_osc_window"] = [float(t_h), float(t_h + 40.0)]
    m["omega_osc_hz"] = dominant_frequency(t, v["omega"], t_step, t[-1])
    m["omega_min_time"] = float(t[after][np.argmin(v["omega"][after])])
    return m


def dominant_frequency(t, y, t0, t1, fmin=0.005) -> float:
    """Frequency (Hz) of the largest FFT peak of y on [t0, t1] after removing
    a quadratic trend; NaN when the signal is flat."""
    sel = (t >= t0) & (t <= t1)
    tt, yy = t[sel], y[sel]
    if len(tt) < 16 or np.ptp(yy) < 1e-9:
        return float("nan")
    yy = yy - np.polyval(np.polyfit(tt - tt[0], yy, 2), tt - tt[0])
    n = 8 * len(yy)
    spec = np.abs(np.fft.rfft(yy * np.hanning(len(yy)), n))
    freq = np.fft.rfftfreq(n, tt[1] - tt[0])
    ok = freq >= fmin
    return float(freq[ok][np.argmax(spec[ok])])


# --- F1: efficiency curves -------------------------------------------------------

EFF_OUTPUTS = ["eta_h", "eta_total", "g", "q", "h", "P_m", "T_m", "kappa"]


def efficiency_curves(fmu_path, penstock=STEP_PENSTOCK, speeds=None, powers=None,
                      P_fixed=0.6, omega_fixed=1.0):
    """Rows (dict) of the equilibrium at each point: sweep 'speed' (omega_ref
    0.8-1.2 at P_g = P_fixed) and sweep 'power' (P_g 0.1-1.0 at omega = 1).
    Infeasible points are kept with feasible = False and the FMU's message."""
    speeds = np.round(np.arange(0.80, 1.2001, 0.01), 4) if speeds is None else speeds
    powers = np.round(np.arange(0.10, 1.0001, 0.025), 4) if powers is None else powers
    rows = []
    for model in F.MODELS:
        p = params_for(model, penstock)
        pts = [("speed", P_fixed, w) for w in speeds] + [("power", P, omega_fixed) for P in powers]
        for sweep, P, w in pts:
            row = {"model": model, "sweep": sweep, "P_g": float(P), "omega_ref": float(w)}
            try:
                row.update(F.steady_state(fmu_path, p, P, w, EFF_OUTPUTS), feasible=True,
                           message="")
            except F.InitialisationError as e:
                row.update({k: float("nan") for k in EFF_OUTPUTS}, feasible=False,
                           message=str(e))
            rows.append(row)
    return rows


def torque_speed(fmu_path, penstock=STEP_PENSTOCK, speeds=None, g_max=1.0, models=F.MODELS):
    """Claim 8: for each model and speed, the largest power with an
    equilibrium with the guide vanes at most g_max (the steady power at the
    fixed opening g_max when P(g) is monotone) and the torque P/omega."""
    speeds = np.round(np.arange(0.5, 1.2001, 0.05), 4) if speeds is None else speeds
    rows = []
    for model in models:
        p = params_for(model, penstock, {"g_max": g_max})
        for w in speeds:
            P = F.max_power(fmu_path, p, float(w))
            rows.append({"model": model, "g_max": g_max, "omega_ref": float(w), "P_max": P,
                         "T_max": P / float(w)})
    return rows


def infeasible_message(fmu_path, model, P_g, omega_ref, penstock=STEP_PENSTOCK) -> str:
    try:
        F.steady_state(fmu_path, params_for(model, penstock), P_g, omega_ref, ["g"])
        return ""
    except F.InitialisationError as e:
        return str(e)


def stall_demo(fmu_path, omega_ref=0.8, P0=0.5, P1=0.9, dt=0.02, stop=120.0,
               penstock=STEP_PENSTOCK):
    """Claim 8 with the FMU: Euler at low speed, then a power step beyond what
    the turbine delivers at that speed; the speed falls, so does the power,
    until omega < omega_min and fmi2DoStep returns fmi2Discard. The same
    step at omega_ref = 1 for contrast. Returns {label: Run}."""
    p = params_for("euler", penstock)
    out = {}
    for w in (omega_ref, 1.0):
        with F.CoSimulation(fmu_path, p, {"P_g": P0, "omega_ref": w}) as cs:
            run = cs.run(["omega", "P_m", "T_m", "g", "h", "q"], stop, dt, {5.0: {"P_g": P1}})
        run.P0, run.P1, run.omega_ref = P0, P1, w
        out[f"omega_ref={w:g}"] = run
    return out


def parse_reachable(message: str):
    """The largest power reachable from an infeasibility message, if given."""
    m = re.findall(r"[-+]?\d*\.\d+(?:[eE][-+]?\d+)?", message)
    return [float(x) for x in m]


def write_csv(rows, path):
    write_rows_csv(path, rows)


def ringdown(t, y, t0, y_end=None, min_amp=1e-5):
    """Frequency (Hz) and damping ratio of the slowest oscillation of y after
    t0 from its successive extrema about the final value (period = twice the
    mean spacing of extrema, log decrement of the first two half-cycles).
    A time-domain estimate on a non-linear response, not an eigenvalue."""
    sel = t >= t0
    tt, yy = t[sel], y[sel] - (y[-1] if y_end is None else y_end)
    d = np.diff(yy)
    ext = [i + 1 for i in range(len(d) - 1) if d[i] * d[i + 1] < 0 and abs(yy[i + 1]) > min_amp]
    if len(ext) < 3:
        return {"frequency_hz": float("nan"), "damping": float("nan"), "extrema": len(ext)}
    te = tt[ext]
    half = float(np.mean(np.diff(te[:4])))
    a = np.abs(yy[ext])
    delta = 2.0 * math.log(a[0] / a[1]) if a[1] > 0 else float("inf")
    zeta = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    return {"frequency_hz": 1.0 / (2.0 * half), "damping": zeta, "extrema": len(ext),
            "first_extrema_s": [float(x) for x in te[:4]]}
