"""Figures and docs/grid-study.md from the study's results (vshp.grid.study). Every
number and every conclusion on the page comes from the results passed in; the
conclusions from vshp.grid.conclusions' criteria."""

from __future__ import annotations

import pathlib

import numpy as np

from ..paper.plots import figure, save, style_axes
from . import baseline, conclusions, master, study
from .conclusions import H_EFF_SHARE, NADIR_TOL_HZ, OMEGA_TOL, T_GUARD_TOL_S
from .grid import F_N, I_MAX

LABEL = master.TURBINE_MODELS
MODEL_STYLE = {1: dict(color="C0", ls="-"), 2: dict(color="C1", ls="--"),
               3: dict(color="C2", ls="-."), 4: dict(color="C3", ls=":")}
UNIT_STYLE = {"B0": dict(color="k", ls="-", lw=1.6), "B1": dict(color="0.45", ls="--", lw=1.6),
              "none": dict(color="C2", ls=":"), "droop": dict(color="C1", ls="-."),
              "droop_inertia": dict(color="C0", ls="-")}
UNIT_LABEL = {"B0": "B0: GENROU + HYGOV", "B1": "B1: VSHP plant at fixed speed",
              "none": "VSHP, support off", "droop": "VSHP, droop",
              "droop_inertia": "VSHP, droop + inertia"}
METRIC_NAME = {"nadir_hz": "nadir", "rocof_hz_s": "RoCoF", "f_30s_hz": "f at 30 s",
               "settling_s": "settling time", "energy_10s_pu_s": "energy over 10 s",
               "energy_30s_pu_s": "energy over 30 s"}
SUPPORT_LABEL = {"none": "support off", "droop": "droop", "droop_inertia": "droop + inertia",
                 "overload_capability": "1 % droop within capability",
                 "overload_beyond": "1 % droop beyond capability"}


def f(x, nd=3):
    return "–" if x is None else f"{x:.{nd}f}"


def _find(rows_or_results, **kw):
    for r in rows_or_results:
        if all(r.get(k) == v for k, v in kw.items()):
            return r
    return None


def _core_row(rows, **kw):
    return _find(rows, T_a=master.T_A, p0=master.P0, dt=master.DT, **kw)


def _core_result(results, unit, event, support=None, turbine_model=1, T_a=master.T_A,
                 p0=master.P0):
    for r in results.values():
        s = r.spec
        if (s.unit == unit and s.event == event and s.T_a == T_a and s.p0 == p0
                and s.dt == master.DT and (unit == "B0" or s.turbine_model == turbine_model)
                and (unit != "vshp" or s.support == support)):
            return r
    return None


# --- Figures -----------------------------------------------------------------------

def _legend(fig, ncol, **kw):
    """One legend under the axes, each label once (the panels repeat them)."""
    seen = {}
    for ax in fig.axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(seen.values(), seen.keys(), loc="outside lower center", ncol=ncol,
               frameon=False, **kw)


def _mark_nadir(ax, r, style):
    d = r.data
    fz = d["f_coi"] * F_N
    k = int(np.argmin(fz))
    ax.plot(d["t"][k], fz[k], "o", ms=5, color=style["color"], zorder=5)
    m = r.metrics()
    if m["second_dip_hz"] is not None:
        ax.plot(m["t_second_dip_s"], m["second_dip_hz"], "v", ms=6, color=style["color"], zorder=5)


def _mark_stall(axes, r, style):
    if not r.stalled:
        return
    for ax in axes:
        ax.axvline(r.t_stop, color=style["color"], lw=1.2, ls=(0, (4, 2)), zorder=6)
    axes[0].annotate(f"stall at {r.t_stop:.1f} s: unit power 0", (r.t_stop, 0.02),
                     xycoords=("data", "axes fraction"), fontsize=8, zorder=7,
                     xytext=(4, 0), textcoords="offset points", color=style["color"])


def units_figure(results, event, path):
    """B0, B1 and VSHP (Euler) with each support after one event: a column for the
    first 30 s and one for the whole run, rows sharing their y-axis."""
    runs = [("B0", _core_result(results, "B0", event)), ("B1", _core_result(results, "B1", event))]
    runs += [(s, _core_result(results, "vshp", event, s)) for s in master.SUPPORTS]
    runs = [(k, r) for k, r in runs if r is not None]
    fig, axes = figure(3, 2, sharey="row", figsize=(12, 9), width_ratios=[1, 1.6])
    te = master.EVENTS[event].t
    for col, (x0, x1) in enumerate([(te - 1, te + 30), (0, max(r.data["t"][-1] for _, r in runs))]):
        for k, r in runs:
            d, st = r.data, UNIT_STYLE[k]
            axes[0, col].plot(d["t"], d["f_coi"] * F_N, label=UNIT_LABEL[k], **st)
            axes[1, col].plot(d["t"], d["P_inj"], **st)
            axes[2, col].plot(d["t"], d["omega"], **st)
            _mark_nadir(axes[0, col], r, st)
        for ax in axes[:, col]:
            ax.set_xlim(x0, x1)
    for row, lab in enumerate(["COI frequency (Hz)", "power injected at bus 8 (pu)",
                               "unit speed ω (pu)"]):
        for col in range(2):
            style_axes(axes[row, col], ylabel=lab if col == 0 else None,
                       xlabel="time (s)" if row == 2 else None)
    axes[0, 0].set_title("the first 30 s", fontsize=10)
    axes[0, 1].set_title("the whole run", fontsize=10)
    _legend(fig, 5, fontsize=9)
    fig.suptitle(f"{master.EVENTS[event].label()}: the variable speed unit (Euler turbine) "
                 f"against the fixed-speed units; T_a = {master.T_A:g} s, P0 = {master.P0} "
                 "(● nadir, ▼ second dip)", fontsize=10)
    save(fig, path)


def models_figure(results, event, path, T_a=master.T_A):
    """The four turbine models with each support: rows sharing their y-axis."""
    fig, axes = figure(4, 3, sharex=True, sharey="row", figsize=(13, 10))
    te = master.EVENTS[event].t
    t_max = te + (60.0 if event != "fault" else 20.0)
    for j, sup in enumerate(master.SUPPORTS):
        for m in master.TURBINE_MODELS:
            r = _core_result(results, "vshp", event, sup, m, T_a=T_a)
            if r is None:
                continue
            d, st = r.data, MODEL_STYLE[m]
            axes[0, j].plot(d["t"], d["f_coi"] * F_N, label=LABEL[m], **st)
            axes[1, j].plot(d["t"], d["omega"], **st)
            axes[2, j].plot(d["t"], d["P_m"], **st)
            axes[3, j].plot(d["t"], d["g"], **st)
            _mark_nadir(axes[0, j], r, st)
            _mark_stall(axes[:, j], r, st)
        axes[0, j].set_title(SUPPORT_LABEL[sup], fontsize=10)
        axes[0, j].set_xlim(te - 1, t_max)
    for i, lab in enumerate(["COI frequency (Hz)", "unit speed ω (pu)",
                             "turbine power P_m (pu)", "guide vane opening g (pu)"]):
        for j in range(3):
            style_axes(axes[i, j], ylabel=lab if j == 0 else None,
                       xlabel="time (s)" if i == 3 else None)
    _legend(fig, 4, fontsize=9)
    fig.suptitle(f"{master.EVENTS[event].label()}: the four turbine models; "
                 f"T_a = {T_a:g} s, P0 = {master.P0}", fontsize=10)
    save(fig, path)


def inertia_figure(results, path):
    """The trip with droop + inertia at each T_a: a column per T_a, rows shared."""
    t_as = sorted({r.spec.T_a for r in results.values()
                   if r.spec.unit == "vshp" and r.spec.event == "trip"})
    fig, axes = figure(2, len(t_as), sharex=True, sharey="row", figsize=(13, 6.5),
                       squeeze=False)
    te = master.EVENTS["trip"].t
    for j, T_a in enumerate(t_as):
        for m in master.TURBINE_MODELS:
            r = _core_result(results, "vshp", "trip", "droop_inertia", m, T_a=T_a)
            if r is None:
                continue
            d, st = r.data, MODEL_STYLE[m]
            axes[0, j].plot(d["t"], d["f_coi"] * F_N, label=LABEL[m], **st)
            axes[1, j].plot(d["t"], d["omega"], **st)
        for k in ("B0", "B1"):
            r = _core_result(results, k, "trip", T_a=T_a)
            if r is not None:
                axes[0, j].plot(r.data["t"], r.data["f_coi"] * F_N,
                                label=UNIT_LABEL[k], **UNIT_STYLE[k])
        axes[0, j].set_title(f"T_a = {T_a:g} s (H = {T_a / 2:g} s)", fontsize=10)
        axes[0, j].set_xlim(te - 1, te + 60)
        style_axes(axes[0, j], ylabel="COI frequency (Hz)" if j == 0 else None)
        style_axes(axes[1, j], ylabel="unit speed ω (pu)" if j == 0 else None,
                   xlabel="time (s)")
    _legend(fig, 6, fontsize=9)
    fig.suptitle("Trip, droop + inertia (H_v = T_a/2): the machine inertia varied", fontsize=10)
    save(fig, path)


def overload_figure(results, path):
    runs = [r for r in results.values() if r.spec.support in master.OVERLOADS]
    if not runs:
        return
    fig, axes = figure(3, 1, sharex=True, figsize=(10, 8))
    for r, color in zip(runs, ("C0", "C3")):
        d, st = r.data, dict(color=color)
        lab = SUPPORT_LABEL[r.spec.support]
        axes[0].plot(d["t"], d["f_coi"] * F_N, label=lab, **st)
        axes[1].plot(d["t"], d["P_inj"], **st)
        axes[2].plot(d["t"], d["omega"], **st)
        _mark_stall(list(axes), r, st)
    axes[2].axhline(master.OMEGA_GUARD, color="0.5", lw=0.8, ls=":")
    axes[2].annotate("speed guard", (0.01, master.OMEGA_GUARD), xycoords=("axes fraction", "data"),
                     fontsize=8, color="0.4", xytext=(0, 3), textcoords="offset points")
    for ax, lab in zip(axes, ["COI frequency (Hz)", "power injected at bus 8 (pu)",
                              "unit speed ω (pu)"]):
        style_axes(ax, ylabel=lab)
    axes[-1].set_xlabel("time (s)")
    s = runs[0].spec
    _legend(fig, 2, fontsize=9)
    fig.suptitle(f"Overload: Euler at P0 = {s.p0}, T_a = {s.T_a:g} s, trip, K_f = "
                 f"{master.K_F_OVERLOAD:g}", fontsize=10)
    save(fig, path)


def capability_figure(cap, path):
    t_as = sorted({r["T_a"] for r in cap["table"]})
    fig, axes = figure(1, len(t_as), sharey=True, figsize=(12, 4.2), squeeze=False)
    axes = axes[0]
    for j, T_a in enumerate(t_as):
        for m in master.TURBINE_MODELS:
            pts = sorted((r["p0"], r["dp_max"]) for r in cap["table"]
                         if r["turbine_model"] == m and r["T_a"] == T_a)
            if pts:
                x, y = zip(*pts)
                axes[j].plot(x, y, marker="o", ms=4, label=LABEL[m], **MODEL_STYLE[m])
        style_axes(axes[j], xlabel="dispatch P0 (pu)",
                   ylabel="largest step held (pu)" if j == 0 else None,
                   title=f"T_a = {T_a:g} s")
    _legend(fig, 4, fontsize=9)
    fig.suptitle(f"The largest step of drawn power the unit holds for {cap['hold_s']:g} s "
                 f"with ω above {cap['omega_guard']}", fontsize=10)
    save(fig, path)


def envelope_figure(cap, path):
    fig, axes = figure(1, 2, figsize=(12, 4.2))
    for m in master.TURBINE_MODELS:
        pts = sorted((r["dp"], r["h_min"], r["h_max"], r["x_st_min"], r["x_st_max"])
                     for r in cap["envelope"] if r["turbine_model"] == m)
        if not pts:
            continue
        dp, hmin, hmax, xmin, xmax = map(np.array, zip(*pts))
        st = MODEL_STYLE[m]
        axes[0].plot(dp, hmin, label=LABEL[m], **st)
        axes[0].plot(dp, hmax, **st)
        if m != 3:  # Hygov has no surge tank
            axes[1].plot(dp, xmin, **st)
            axes[1].plot(dp, xmax, **st)
    style_axes(axes[0], xlabel="step of drawn power (pu)",
               ylabel="head at the turbine h: min and max (pu)")
    style_axes(axes[1], xlabel="step of drawn power (pu)",
               ylabel="surge tank level x_st: min and max (pu)")
    _legend(fig, 4, fontsize=9)
    fig.suptitle(f"Hydraulic envelope of the steps up to each model's capability "
                 f"(T_a = {master.T_A:g} s, P0 = {master.P0}, {cap['hold_s']:g} s)", fontsize=10)
    save(fig, path)


def sweep_figure(rows, path):
    """Nadir and RoCoF over T_a and over P0 (trip): Euler (droop + inertia), B0, B1."""
    fig, axes = figure(2, 2, sharey="row", figsize=(11, 7))
    series = [("vshp", dict(case="droop_inertia", turbine_model=1), UNIT_STYLE["droop_inertia"],
               "VSHP Euler, droop + inertia"),
              ("B0", {}, UNIT_STYLE["B0"], UNIT_LABEL["B0"]),
              ("B1", {}, UNIT_STYLE["B1"], UNIT_LABEL["B1"])]
    for col, (factor, fixed) in enumerate([("T_a", ("p0", master.P0)), ("p0", ("T_a", master.T_A))]):
        for unit, kw, st, lab in series:
            pts = sorted((r[factor], r["nadir_hz"], r["rocof_hz_s"]) for r in rows
                         if r["unit"] == unit and r["event"] == "trip" and r[fixed[0]] == fixed[1]
                         and r["dt"] == master.DT and all(r.get(k) == v for k, v in kw.items()))
            if pts:
                x, nadir, rocof = zip(*pts)
                axes[0, col].plot(x, nadir, marker="o", label=lab, **st)
                axes[1, col].plot(x, rocof, marker="o", **st)
        xl = "machine starting time T_a (s)" if factor == "T_a" else "dispatch P0 (pu)"
        style_axes(axes[0, col], ylabel="nadir (Hz)" if col == 0 else None)
        style_axes(axes[1, col], ylabel="RoCoF (Hz/s)" if col == 0 else None, xlabel=xl)
    _legend(fig, 3, fontsize=9)
    fig.suptitle("Trip: one factor at a time around T_a = 6 s, P0 = 0.6", fontsize=10)
    save(fig, path)


# --- The page --------------------------------------------------------------------

def _metrics_table(rows, label_of):
    head = ("| unit | nadir (Hz) | at t (s) | RoCoF (Hz/s) | f at 30 s (Hz) | settling (s) "
            "| second dip (Hz) | energy 0-10 s (pu·s) | energy 0-30 s (pu·s) | ω min | "
            "to guard (s) | H_eff (s) | stalled |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    body = ""
    for r in rows:
        body += (f"| {label_of(r)} | {f(r['nadir_hz'])} | {f(r['t_nadir_s'], 2)} | "
                 f"{f(r['rocof_hz_s'])} | {f(r['f_30s_hz'])} | {f(r['settling_s'], 1)} | "
                 f"{f(r['second_dip_hz'])} | {f(r['energy_10s_pu_s'], 2)} | "
                 f"{f(r['energy_30s_pu_s'], 2)} | {f(r['omega_min'], 4)} | "
                 f"{f(r['t_guard_s'], 1)} | {_h_eff_cell(r)} | "
                 f"{'yes' if r['stalled'] else 'no'} |\n")
    return head + body


def _h_eff_cell(r):
    h, bound = r.get("H_eff_s"), r.get("H_eff_bound")
    if h is None:
        return "–"
    return {"below": f"≤ {h:.2f}", "above": f"≥ {h:.1f}"}.get(bound, f"{h:.2f}")


def _unit_label(r):
    if r["unit"] == "B0":
        return "B0 (GENROU + HYGOV)"
    if r["unit"] == "B1":
        return f"B1 (VSHP {r['turbine']}, fixed speed)"
    return f"VSHP {r['turbine']}, {SUPPORT_LABEL[r['case']]}"


def _comparison_text(rows):
    """The answer: VSHP (Euler, each support) against B0 and B1 after the trip."""
    b0, b1 = _core_row(rows, unit="B0", event="trip"), _core_row(rows, unit="B1", event="trip")
    text = ""
    for sup in master.SUPPORTS:
        v = _core_row(rows, unit="vshp", event="trip", turbine_model=1, case=sup)
        if v is None:
            continue
        for base, name in ((b0, "B0"), (b1, "B1")):
            if base is None:
                continue
            cmp = conclusions.compare(v, base)
            better = [c for c in cmp if c["verdict"] == "better"]
            worse = [c for c in cmp if c["verdict"] == "worse"]
            parts = [f"{METRIC_NAME[c['metric']]} {c['difference']:+.{2 if c['unit'] == 'pu·s' else 1}f}"
                     f" {c['unit']}" for c in cmp]
            text += (f"- VSHP ({SUPPORT_LABEL[sup]}) against {name}: better in "
                     f"{len(better)} of {len(cmp)} metrics"
                     f"{' (' + ', '.join(METRIC_NAME[c['metric']] for c in better) + ')' if better else ''}"
                     f", worse in {len(worse)}"
                     f"{' (' + ', '.join(METRIC_NAME[c['metric']] for c in worse) + ')' if worse else ''}; "
                     f"VSHP minus {name}: {'; '.join(parts)}.\n")
    return text


def _model_diff_table(diffs, cases):
    head = ("| model | case | event | T_a (s) | Δnadir (mHz) | ΔRoCoF (mHz/s) | Δf 30 s (mHz) "
            "| Δω min | Δt guard (s) | Δenergy 10 s (pu·s) | Δh max | fails |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    body = ""
    for d in diffs:
        if (d["case"], d["event"]) not in cases:
            continue

        def mhz(x):
            return "–" if x is None else f"{1e3 * x:+.1f}"

        tg = d["t_guard_s"]
        body += (f"| {d['turbine']} | {SUPPORT_LABEL[d['case']]} | {d['event']} | {d['T_a']:g} | "
                 f"{mhz(d['nadir_hz'])} | {mhz(d['rocof_hz_s'])} | {mhz(d['f_30s_hz'])} | "
                 f"{'–' if d['omega_min'] is None else format(d['omega_min'], '+.4f')} | "
                 f"{'–' if tg is None else ('only one reaches it' if tg == float('inf') else f'{tg:+.1f}')} | "
                 f"{'–' if d['energy_10s_pu_s'] is None else format(d['energy_10s_pu_s'], '+.3f')} | "
                 f"{'–' if d['h_max'] is None else format(d['h_max'], '+.4f')} | "
                 f"{', '.join(d['fails']) or '–'}{'' if d['within_capability'] else ' (beyond capability)'} |\n")
    return head + body


def write_doc(path, rows, c, cap, fig_dir):
    path = pathlib.Path(path)
    rel = pathlib.Path(fig_dir).resolve().relative_to(path.parent.resolve())
    full = c["timing"]["full"]
    fit = c["baseline_fit"]
    par = fit["parameters"]
    verdict = conclusions.simple_model_enough(rows)
    inert = conclusions.inertia_verdicts(rows)
    dips = conclusions.deeper_second_dips(rows)
    diffs = conclusions.model_differences(rows)
    b = c["bounds"]

    t = "# Grid study: the variable speed unit against fixed-speed units (ANDES, IEEE 14-bus)\n\n"
    t += ("Generated by `make grid` (`vshp grid study`) from the run that wrote it: "
          f"{c['timing']['runs']} grid runs plus the searches, {c['timing']['wall_s'] / 60:.0f} "
          f"minutes of wall time on this machine with {c.get('jobs', '?')} runs at a time"
          f"{'' if full else ' (the representative subset CI runs, not the full study)'}. Data: "
          "`results/grid/summary.json` (one object per run), `checks.json`, `capability.json`, "
          "a CSV per run. Every statement below is computed from those numbers; the "
          "conclusions come from the criteria in `python/vshp/grid/conclusions.py`. The "
          "same unit in a 50 Hz hydro-dominated system (Nordic 44), with the frequency-"
          "reserve products it would be sold for, best efficiency operation and the K_f x "
          "H_v sweeps: [grid-study-50hz.md](grid-study-50hz.md).\n\n")
    t += ("The paper ends with \"further analysis will answer how this model interacts with "
          "the rest of the power system\". A grid planner asks first what the variable speed "
          "unit gives over the fixed-speed unit it would replace, on the same hydraulics, "
          "within what the turbine can really deliver. This page answers that for the IEEE "
          "14-bus system at 60 Hz.\n\n")

    # -- The answer ---------------------------------------------------------------
    t += "## The answer: variable against fixed speed (trip, T_a = 6 s, P0 = 0.6)\n\n"
    core = [r for r in (_core_row(rows, unit="B0", event="trip"),
                        _core_row(rows, unit="B1", event="trip"),
                        *[_core_row(rows, unit="vshp", event="trip", turbine_model=1, case=s)
                          for s in master.SUPPORTS]) if r is not None]
    t += _metrics_table(core, _unit_label) + "\n"
    t += _comparison_text(rows) + "\n"
    if inert:
        t += (f"Virtual inertia: a claim that the unit provides H_v needs H_eff ≥ "
              f"{H_EFF_SHARE} H_v (H_eff: the inertia of a synchronous machine at bus 8 that "
              "gives the same RoCoF, found by bisection).\n\n")
        for v in inert:
            t += (f"- {v['turbine']}, T_a = {v['T_a']:g} s, P0 = {v['p0']}: H_v = "
                  f"{v['H_v_s']:g} s, H_eff = {v['H_eff_s']:.2f} s: "
                  + ("provides H_v.\n" if v["provides_H_v"] else
                     f"does not provide H_v; it provides H_eff = {v['H_eff_s']:.2f} s "
                     f"({v['H_eff_s'] / v['H_v_s']:.0%} of H_v).\n"))
        t += "\n"
    if "h_eff_of_b0" in c:
        h = c["h_eff_of_b0"]
        t += (f"The search checked on B0, whose machine has H = {h['H_s']:g} s: "
              f"H_eff = {h['H_eff_s']:.2f} s.\n\n")
    t += f"![Trip: units compared]({rel}/units_trip.png)\n\n"

    # -- Turbine models --------------------------------------------------------------
    t += "## Do the turbine models differ in the grid?\n\n"
    t += (f"Criterion: a simpler model is enough only if, in every run within capability, "
          f"its nadir is within {1e3 * NADIR_TOL_HZ:g} mHz, its speed minimum within "
          f"{OMEGA_TOL} pu and its time to the speed guard within {T_GUARD_TOL_S:g} s of the "
          "Euler model's.\n\n")
    for model, v in verdict.items():
        if v["enough"]:
            t += f"- **{model}**: meets the criterion in all {v['runs']} runs compared.\n"
        else:
            t += (f"- **{model}**: fails it in {len(v['failing'])} of {v['runs']} runs: "
                  + "; ".join(f"`{x['key']}` ({', '.join(x['fails'])})" for x in v["failing"])
                  + ".\n")
    t += "\n"
    t += "Each model minus Euler, trip with droop + inertia, per T_a:\n\n"
    t += _model_diff_table(sorted((d for d in diffs if d["p0"] == master.P0),
                                  key=lambda d: (d["T_a"], d["turbine"])),
                           {("droop_inertia", "trip")}) + "\n"
    t += "Each model minus Euler, every support and event at T_a = 6 s:\n\n"
    t += _model_diff_table([d for d in diffs if d["T_a"] == master.T_A and d["p0"] == master.P0],
                           {(s, e) for s in master.SUPPORTS for e in master.EVENTS}) + "\n"
    for ev in master.EVENTS:
        t += f"![{ev}: turbine models]({rel}/models_{ev}.png)\n\n"
    t += f"![Machine inertia varied]({rel}/models_T_a.png)\n\n"

    # -- Second dips -------------------------------------------------------------------
    t += "## Second dips\n\n"
    if dips:
        t += ("Runs whose second dip is deeper than the first (no system operator would "
              "accept such a support):\n\n")
        t += "".join(f"- `{x['key']}`: nadir {x['nadir_hz']:.3f} Hz, second dip "
                     f"{x['second_dip_hz']:.3f} Hz\n" for x in dips) + "\n"
    else:
        t += ("No run has a second dip deeper than its first (a dip counts when the frequency "
              f"recovered by {1e3 * master.DIP_PROMINENCE_HZ:g} mHz and fell again by as much).\n\n")

    # -- Events -------------------------------------------------------------------------
    t += "## Every unit under every event (T_a = 6 s, P0 = 0.6)\n\n"
    for ev in master.EVENTS:
        t += f"### {master.EVENTS[ev].label()}\n\n"
        evrows = [r for r in rows if r["event"] == ev and r["T_a"] == master.T_A
                  and r["p0"] == master.P0 and r["dt"] == master.DT
                  and r["case"] not in master.OVERLOADS]
        t += _metrics_table(evrows, _unit_label) + "\n"
        if ev != "trip":
            t += f"![{ev}: units compared]({rel}/units_{ev}.png)\n\n"

    # -- Sweeps ---------------------------------------------------------------------
    sweep = [r for r in rows if r["event"] == "trip" and r["case"] not in master.OVERLOADS
             and (r["T_a"] != master.T_A or r["p0"] != master.P0)]
    if sweep:
        t += "## One factor at a time (trip)\n\n"
        t += _metrics_table(sorted(sweep, key=lambda r: (r["unit"], r["T_a"], r["p0"],
                                                         r["turbine"])),
                            lambda r: f"{_unit_label(r)}, T_a {r['T_a']:g} s, P0 {r['p0']}")
        t += f"\n![Sweeps]({rel}/sweeps.png)\n\n"

    # -- Overload ---------------------------------------------------------------------
    ov = [r for r in rows if r["case"] in master.OVERLOADS]
    if ov:
        t += "## Within and beyond capability\n\n"
        t += (f"The Euler unit at P0 = {ov[0]['p0']} asked for a 1 % droop (K_f = "
              f"{master.K_F_OVERLOAD:g}) after the trip: within capability, VSHP's `P_avail` "
              "bounds the sustained part of the command and the speed guard is on; beyond it, "
              "neither. A stall ends the unit (its power is zero from then on), not the grid "
              "run.\n\n")
        t += _metrics_table(ov, _unit_label) + "\n"
        if "stall" in c:
            s = c["stall"]
            t += (f"Beyond capability: {'stalled at t = ' + format(s['t_stop_s'], '.2f') + ' s' if s['stalled'] else 'did not stall'}; "
                  f"the grid ran to t = {s['grid_t_end_s']:g} s"
                  f"{', its frequency finite throughout' if s['grid_finite'] else ''}.\n\n")
        t += f"![Overload]({rel}/overload.png)\n\n"

    # -- Capability ----------------------------------------------------------------
    if cap.get("table"):
        t += "## What the unit can give\n\n"
        t += (f"From VSHP.fmu alone: the largest step of the power drawn from the shaft that "
              f"the unit holds for {cap['hold_s']:g} s with its speed above "
              f"{cap['omega_guard']} (bisection to 1e-3 pu), per model, T_a and dispatch.\n\n")
        t_as = sorted({r["T_a"] for r in cap["table"]})
        p0s = sorted({r["p0"] for r in cap["table"]})
        t += "| model | T_a (s) | " + " | ".join(f"P0 {p:g}" for p in p0s) + " |\n"
        t += "|---|---|" + "---|" * len(p0s) + "\n"
        for m in master.TURBINE_MODELS:
            for T_a in t_as:
                vals = [_find(cap["table"], turbine_model=m, T_a=T_a, p0=p) for p in p0s]
                t += (f"| {LABEL[m]} | {T_a:g} | " + " | ".join(
                    "–" if v is None else (f"{v['dp_max']:.3f}" if v["bounded"] else
                                           f"> {v['dp_max']:.2f}") for v in vals) + " |\n")
        t += f"\n![Capability]({rel}/capability.png)\n\n![Envelope]({rel}/envelope.png)\n\n"

    # -- Set-up -----------------------------------------------------------------------
    off = _core_row(rows, unit="vshp", event="trip", turbine_model=1, case="none")
    t += "## Set-up\n\n"
    t += ("- **Grid**: ANDES 2.0.0, the stock IEEE 14-bus system (60 Hz): four GENROU machines "
          "with TGOV1 governors (5 % droop) and exciters besides the unit at bus 8. Loads are "
          "constant power (constant current for the fault, where a constant power has no "
          "solution near zero voltage). Every unit is rated 100 MW (the system base) and "
          "dispatched at P0. The centre-of-inertia frequency weights the speeds of the "
          "machines in service by their inertia.\n")
    t += ("- **VSHP**: the converter FMU (`Generator.fmu`) and `VSHP.fmu` (travelling-wave "
          "penstock, surge tank, PID governor at ω_ref = 1, internal shaft with T_a) on "
          "ANDES's converter at bus 8 (REGCA1 + REECA1 + REPCA1, `ieee14_solar.xlsx`), its "
          f"current limit set to {I_MAX} pu (the stock case has 10 pu). VSHP's `P_avail` "
          "feeds the converter's capability-aware limit (t_boost 10 s, ramp back 0.2 pu/s) "
          "and its `P_m` the speed guard's floor (below ω = 0.9 the converter's limit falls "
          "towards the turbine's power, reached at 0.8). Supports: off (K_f = 0), droop "
          "(K_f = 20, 5 %), droop + inertia (K_f = 20, H_v = T_a/2, T_f = 0.2 s).\n")
    gs = cap.get("gain_scaling")
    if gs:
        u, sc = gs["unscaled"], gs["scaled"]
        t += (f"- **Governor gains**: VSHP's k_p, k_i, k_d are the paper's, tuned at T_a = "
              f"{master.T_A_TUNED:g} s, scaled with T_a/{master.T_A_TUNED:g}: the governor "
              "holds its own rotor's speed, so its loop gain goes as 1/T_a. Measured in this "
              f"run at T_a = {gs['T_a']:g} s, P0 = {gs['p0']}, a {gs['dp']} pu step: with the "
              "unscaled gains the speed "
              + (f"oscillates and the unit stalls at t = {u['t_end_s']:.0f} s"
                 if u["stalled"] else f"stays within [{u['omega_min']:.3f}, 1+]")
              + f"; scaled, its minimum is {sc['omega_min']:.4f}"
              + (" and it stalls" if sc["stalled"] else "") + ". B1's governor keeps the "
              "paper's gains: at fixed speed its loop closes through the whole system's "
              "inertia.\n")
    t += ("- **Coupling every 20 ms** (`python/vshp/grid/master.py`): the converter steps "
          "with the frequency at bus 8; its `P_e` goes into REECA1's `Pref0` and ANDES steps; "
          "VSHP then steps drawing the power ANDES reports injected at bus 8 (on its line over "
          "the step, slope through `fmi2SetRealInputDerivatives`), so the shaft carries what "
          "the grid really took, current limit included.\n")
    t += ("- **B0** (conventional): the stock `ieee14_full.xlsx` with its GENROU at bus 8 "
          "(M = T_a), its TGOV1 replaced by ANDES's HYGOV with the plant's parameters "
          "(below).\n")
    t += ("- **B1** (the same plant at fixed speed): the same GENROU driven by VSHP.fmu with "
          f"`shaft_model = 2`, `R_p = {baseline.R_P_B1}` and the D term off; VSHP's `P_m` "
          "(extrapolated to the middle of the step) enters through a pass-through governor's "
          "`paux0` (TGOV1N, R = 1e6, one 20 ms lag), the machine's speed goes back as "
          "`omega_shaft` on its line over the step.\n")
    t += ("- **Events** at t = 2 s: " + "; ".join(e.label() for e in master.EVENTS.values())
          + f". The trip is sized against {master.F_PROTECTION_HZ} Hz (a first "
          "under-frequency load-shedding stage)"
          + (f": with the unit's support off its nadir is {off['nadir_hz']:.3f} Hz"
             + (", above it" if off["nadir_hz"] > master.F_PROTECTION_HZ else ", BELOW it")
             if off else "") + ". Runs: "
          f"{study.t_end_for('trip', master.T_A):g} s after a trip or a load step at "
          f"T_a = {master.T_A:g} s, 15 T_a at larger T_a, "
          f"{study.t_end_for('fault', master.T_A):g} s after a fault.\n")
    t += ("- **Metrics** (`master.metrics`): nadir and its time, RoCoF "
          "(steepest mean slope over 500 ms), f 30 s after the event, settling (last time "
          f"outside ±{1e3 * master.SETTLING_BAND_HZ:g} mHz of the final value), second dip, "
          "energy injected above the pre-event power over 10 s and 30 s, ω min, time to the "
          "speed guard (0.9), the hydraulic envelope, H_eff.\n\n")
    t += "### The conventional unit's parameters (HYGOV from the plant)\n\n"
    t += ("| HYGOV | value | from |\n|---|---|---|\n"
          f"| R | {par['R']:.4f} | A_t/(K_f − D_t g_0): the converter's 5 % in MW per Hz |\n"
          f"| r | {par['r']:.4f} | 1/k_p |\n"
          f"| T_r | {par['Tr']:.2f} s | k_p/k_i (unused by ANDES 2.0.0, whose integral gain is 1/s) |\n"
          f"| T_f | {par['Tf']} s | ANDES's default filter (VSHP has none) |\n"
          f"| T_g, VELM | {par['Tg']} s, {par['VELM']} pu/s | T_G, g_rate |\n"
          f"| GMAX, GMIN | {par['GMAX']}, {par['GMIN']} | g_max, g_min |\n"
          f"| T_w, A_t, q_NL, D_t | {par['Tw']}, {par['At']}, {par['qNL']}, {par['Dt']} | the "
          "same constants of VSHP's Hygov turbine |\n\n")
    ki = fit["with_vshp_k_i"]
    explained = ki["rms_pu"] < 0.1 * fit["mapped"]["rms_pu"]
    t += (f"Check against VSHP.fmu (Hygov turbine, fixed speed, the same droop, a 0.5 % speed "
          f"drop, {fit['t_end_s']:g} s): VSHP's power moves by {fit['vshp_swing_pu']:.4f} pu; "
          f"the mapped HYGOV differs by {fit['mapped']['rms_pu']:.2e} pu rms "
          f"({fit['mapped']['max_pu']:.2e} max, {fit['steady_difference_pu']:.1e} at the end). "
          f"The best r a fit finds is {fit['fitted']['r']:.3f} ({fit['fitted']['rms_pu']:.2e} "
          f"pu rms). The same HYGOV equations with VSHP's integral gain k_i = {ki['k_i']} "
          f"instead of ANDES's 1/s differ by {ki['rms_pu']:.1e} pu rms ({ki['max_pu']:.1e} max)"
          + (": the mapping is right, and what separates B0 from the plant's governor is the "
             "integral gain ANDES's HYGOV cannot take.\n\n" if explained else
             ": the integral gain does not explain the difference alone.\n\n"))
    if "hygov_scipy_vs_andes" in c:
        h = c["hygov_scipy_vs_andes"]
        t += (f"The scipy HYGOV used for the fit, driven by the machine speed of the B0 trip "
              f"run, reproduces ANDES's HYGOV power to {h['max_difference_pu']:.1e} pu "
              f"(swing {h['swing_pu']:.3f} pu).\n\n")

    # -- Checks -------------------------------------------------------------------------
    t += "## Checks (measured in this run; `tests/python/test_grid_study.py` asserts them)\n\n"
    t += "| check | result | bound |\n|---|---|---|\n"
    t += (f"| undisturbed 60 s, each unit: largest deviation of any recorded quantity | "
          f"{max(max(v.values()) for v in c['drift'].values()):.1e} pu | < {b['drift_pu']:g} |\n")
    a = c["andes_alone"]
    t += (f"| VSHP support off against ANDES alone (ANDES's own 1/30 s step; same 20 ms step) | "
          f"{a['default_step']:.1e} pu ({a['same_step']:.1e}) | < {b['andes_alone_pu']:g} |\n")
    e = max((v["relative"] for v in c["energy"].values()), default=0.0)
    t += (f"| shaft energy balance T_a/2·(ω² − ω0²) against ∫(P_m − P_inj)dt, every VSHP run, "
          f"relative to the change | {e:.1e} | < {b['energy_relative']:g} |\n")
    for u, v in c["coupling"].items():
        t += (f"| {u}: trip at 10 ms against 20 ms coupling: nadir, RoCoF | "
              f"{1e3 * v['nadir_difference_hz']:.3f} mHz, {100 * v['rocof_relative']:.2f} % | "
              f"≤ {1e3 * b['coupling_nadir_hz']:g} mHz, ≤ {100 * b['coupling_rocof_relative']:g} % |\n")
    if "droop_vs_b0" in c:
        d = c["droop_vs_b0"]
        t += (f"| quasi-steady frequency (end of run) after the trip: VSHP droop against B0 | "
              f"{1e3 * d['difference_hz']:.2f} mHz | ≤ {1e3 * b['droop_vs_b0_hz']:g} mHz |\n")
    if "helics" in c:
        t += (f"| HELICS federation against the single-process master, `{c['helics']['key']}`, "
              f"every recorded quantity | {c['helics']['max_difference']:.1e} | ≤ 1e-9 |\n")
    t += "\n"
    if "b1_vs_b0" in c:
        d = c["b1_vs_b0"]
        b1, b0 = d["B1"], d["B0"]
        g = baseline.PLANT
        tau = (1 + g["k_p"] * baseline.R_P_B1) / (g["k_i"] * baseline.R_P_B1)
        k_steady = b1["dP_dg"] / baseline.R_P_B1 if b1.get("dP_dg") else None
        t += (f"B1 against B0: the quasi-steady frequencies differ by "
              f"{1e3 * d['difference_hz']:.1f} mHz. At the end of the run B1's power-frequency "
              f"gain is K = {f(b1['K_pu'], 1)} pu/pu against B0's {f(b0['K_pu'], 1)}. B1's "
              f"R_p = {baseline.R_P_B1} acts on the opening, and its plant turns an opening "
              f"change into {f(b1.get('dP_dg'), 2)} pu of power per pu, so its droop, once "
              f"settled, is K = {f(k_steady, 1)}; but with the plant's governor gains the "
              f"droop loop settles with the time constant (1 + k_p R_p)/(k_i R_p) = "
              f"{tau:.0f} s")
        if k_steady and b1["K_pu"] < 0.9 * k_steady:
            t_end = _core_row(rows, unit="B1", event="trip")["t_end_s"]
            b0_settled = b0["K_pu"] and abs(b0["K_pu"] - baseline.K_F) < 0.05 * baseline.K_F
            t += (f", so at {t_end:g} s B1 has given only "
                  f"{b1['K_pu'] / k_steady:.0%} of it"
                  + (f"; B0's HYGOV, integrating with 1/s, has reached its designed "
                     f"K = {baseline.K_F:g} within 5 %" if b0_settled else "") + ".\n\n")
        else:
            t += ".\n\n"
    return t


def write_all(results, rows, c, cap, doc, fig_dir, out=None):
    fig_dir = pathlib.Path(fig_dir)
    fig_dir.mkdir(parents=True, exist_ok=True)
    for old in fig_dir.glob("*.png"):
        old.unlink()
    for ev in master.EVENTS:
        if _core_result(results, "B0", ev) is not None:
            units_figure(results, ev, fig_dir / f"units_{ev}.png")
        models_figure(results, ev, fig_dir / f"models_{ev}.png")
    inertia_figure(results, fig_dir / "models_T_a.png")
    overload_figure(results, fig_dir / "overload.png")
    sweep_figure(rows, fig_dir / "sweeps.png")
    if cap.get("table"):
        capability_figure(cap, fig_dir / "capability.png")
        envelope_figure(cap, fig_dir / "envelope.png")
    pathlib.Path(doc).write_text(write_doc(doc, rows, c, cap, fig_dir))
    if out is not None:
        from . import report_pump

        report_pump.refresh(out, doc, "ieee14")

