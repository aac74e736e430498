"""The 50 Hz system's part of the grid study (vshp.grid.study50): its rows of
results/grid/summary.json (`system` = nordic44), results/grid/reserves.json, the
figures and docs/grid-study-50hz.md. Every number and conclusion on the page comes
from the results passed in; the conclusions from stated criteria
(vshp.grid.conclusions and the functions here)."""

from __future__ import annotations

import json
import pathlib

import numpy as np

from ..paper.plots import figure, save, style_axes
from . import conclusions, efficiency, master, reserves, study, study50
from .conclusions import NADIR_TOL_HZ, OMEGA_TOL, T_GUARD_TOL_S
from .nordic44 import Nordic44
from .report import (LABEL, MODEL_STYLE, SUPPORT_LABEL, UNIT_LABEL, UNIT_STYLE, _legend,
                     _metrics_table, _model_diff_table, _unit_label, f)

F_N = Nordic44.f_n


def summary_rows(data) -> list[dict]:
    return study.summary(data["results"], {})


def reserve_rows(data) -> list[dict]:
    """reserves.json: per system, unit and turbine model, product and T_a (and speed
    case): capacity_mw, pass_at_capacity, fail_above, limited_by."""
    keep = ("system", "product", "unit", "turbine", "T_a", "p0", "speed_reference", "h_0",
            "capacity_mw", "pass_at_capacity", "fail_above", "limited_by", "trials",
            "rig_capacity_mw", "at_capacity")
    return [{k: r.get(k) for k in keep} for r in data["reserves"]]


# --- Selections ----------------------------------------------------------------------

def _is_core(s, **kw) -> bool:
    return (not s.conv and s.event == "trip" and s.dt == master.DT
            and all(getattr(s, k) == v for k, v in kw.items()))


def core(data, unit, turbine_model=1, support="droop_inertia", plant=()):
    for r in data["results"].values():
        s = r.spec
        if _is_core(s, unit=unit, plant=plant) and (unit == "B0" or s.turbine_model ==
                                                     turbine_model) \
                and (unit != "vshp" or s.support == support):
            return r
    return None


def _reserve(rows, product, unit, turbine="Euler", T_a=master.T_A, sr=1, h_0=1.0):
    return next((r for r in rows if r["product"] == product and r["unit"] == unit
                 and (unit == "B0" or r["turbine"] == turbine) and r["T_a"] == T_a
                 and r["speed_reference"] == sr and r["h_0"] == h_0), None)


# --- Figures -------------------------------------------------------------------------

def trip_figure(data, path):
    """B0, B1 and VSHP (Euler) with each support after the trip."""
    runs = [("B0", core(data, "B0")), ("B1", core(data, "B1"))]
    runs += [(s, core(data, "vshp", 1, s)) for s in master.SUPPORTS]
    runs = [(k, r) for k, r in runs if r is not None]
    fig, axes = figure(3, 1, sharex=True, figsize=(10, 9))
    for k, r in runs:
        d, st = r.data, UNIT_STYLE[k]
        axes[0].plot(d["t"], d["f_coi"] * F_N, label=UNIT_LABEL[k], **st)
        axes[1].plot(d["t"], d["P_inj"], **st)
        axes[2].plot(d["t"], d["omega"], **st)
    for ax, lab in zip(axes, ["COI frequency (Hz)", "power injected by the unit (pu)",
                              "unit speed ω (pu)"]):
        style_axes(ax, ylabel=lab)
    axes[2].axhline(master.OMEGA_GUARD, color="0.6", lw=0.8, ls=":")
    style_axes(axes[2], xlabel="time (s)")
    _legend(fig, 3, fontsize=9)
    fig.suptitle(f"Nordic 44: trip of {Nordic44.trip_mw:.0f} MW; the unit (Euler) against the "
                 f"fixed-speed units, T_a = {master.T_A:g} s, P0 = {master.P0}", fontsize=10)
    save(fig, path)


def reserves_figure(rows, path):
    """The delivered power at each model's capacity: FFR (in the grid) and FCR-D (on
    the rig), T_a = 6 s, against the conventional unit."""
    fig, axes = figure(1, 2, figsize=(12, 4.5))
    for ax, product in zip(axes, reserves.PRODUCTS):
        for m, name in LABEL.items():
            r = _reserve(rows, product, "vshp", name)
            if r and r["trace"] and r["capacity_mw"] > 0:
                ax.plot(r["trace"]["t"], np.asarray(r["trace"]["dp"]) * reserves.S_H_MW,
                        label=f"VSHP {name}: {r['capacity_mw']:.1f} MW", **MODEL_STYLE[m])
        b0 = _reserve(rows, product, "B0")
        if b0 and b0["trace"] and b0["capacity_mw"] > 0:
            ax.plot(b0["trace"]["t"], np.asarray(b0["trace"]["dp"]) * reserves.S_H_MW,
                    label=f"B0: {b0['capacity_mw']:.1f} MW", **UNIT_STYLE["B0"])
        style_axes(ax, xlabel="time (s)", ylabel="delivered power (MW)",
                   title=f"{product} at each unit's capacity, T_a = {master.T_A:g} s")
        ax.legend(fontsize=8, frameon=False)
    save(fig, path)


def efficiency_figure(eff, rows, path):
    """What best efficiency gains (percentage points of eta_total over the dispatch)
    and what it costs (kinetic energy above the guard)."""
    fig, axes = figure(1, 2, figsize=(12, 4.5))
    for h, st in zip(eff["heads"], ("-", "--")):
        axes[0].plot(h["p0"], h["gain_pp"], ls=st, color="C0", label=f"h_0 = {h['h_0']:g}")
        axes[1].plot(h["p0"], h["kinetic_fixed_pu_s"], ls=st, color="k",
                     label=f"ω = 1, h_0 = {h['h_0']:g}")
        axes[1].plot(h["p0"], h["kinetic_best_pu_s"], ls=st, color="C0",
                     label=f"best efficiency, h_0 = {h['h_0']:g}")
    style_axes(axes[0], xlabel="dispatch P0 (pu)", ylabel="η_total gained (percentage points)",
               title="efficiency gained at the speed of best efficiency")
    style_axes(axes[1], xlabel="dispatch P0 (pu)", ylabel="kinetic energy above guard (pu·s)",
               title=f"support lost: T_a/2 (ω² - {master.OMEGA_GUARD}²), T_a = {eff['T_a']:g} s")
    for ax in axes:
        ax.legend(fontsize=8, frameon=False)
    save(fig, path)


def sweep_figure(table, b0_row, path):
    """Nadir and RoCoF over K_f x H_v (Euler), the conventional unit's value as a
    contour, and the turbine models' spread of the nadir per cell."""
    k_f, h_v = sorted({r["K_f"] for r in table}), sorted({r["H_v"] for r in table})
    grid_rows = [r for r in table if r["T_f"] == master.T_F_INERTIA]

    def cell(m, key):
        z = np.full((len(h_v), len(k_f)), np.nan)
        for r in grid_rows:
            if m is None or r["turbine_model"] == m:
                z[h_v.index(r["H_v"]), k_f.index(r["K_f"])] = r[key]
        return z

    spread = np.nanmax([cell(m, "nadir_hz") for m in LABEL], axis=0) - \
        np.nanmin([cell(m, "nadir_hz") for m in LABEL], axis=0)
    fig, axes = figure(1, 3, figsize=(15, 4.5))
    panels = [(cell(1, "nadir_hz"), "nadir (Hz), Euler", b0_row["nadir_hz"] if b0_row else None),
              (cell(1, "rocof_hz_s"), "RoCoF (Hz/s), Euler",
               b0_row["rocof_hz_s"] if b0_row else None),
              (1e3 * spread, "nadir spread over the models (mHz)", None)]
    for ax, (z, title, ref) in zip(axes, panels):
        im = ax.pcolormesh(k_f, h_v, z, shading="nearest", cmap="viridis")
        fig.colorbar(im, ax=ax)
        for i, hv in enumerate(h_v):
            for j, kf in enumerate(k_f):
                ax.text(kf, hv, f"{z[i, j]:.3f}" if ref is not None or "spread" not in title
                        else f"{z[i, j]:.1f}", ha="center", va="center", fontsize=7, color="w")
        if ref is not None and np.nanmin(z) < ref < np.nanmax(z):
            ax.contour(k_f, h_v, z, levels=[ref], colors="r", linewidths=1.5)
        style_axes(ax, xlabel="K_f (pu/pu)", ylabel="H_v (s)",
                   title=title + (f"; red: B0 ({ref:.3f})" if ref is not None else ""))
    save(fig, path)


# --- Conclusions ---------------------------------------------------------------------

def comparison_lines(rows) -> list[str]:
    """VSHP (Euler, each support) against B0 and B1 in the trip, metric by metric."""
    def core_row(**kw):
        return next((r for r in rows if r["event"] == "trip" and r["T_a"] == master.T_A
                     and r["p0"] == master.P0 and r["converter"] is None and r["h_0"] == 1.0
                     and all(r.get(k) == v for k, v in kw.items())), None)

    out = []
    for sup in master.SUPPORTS:
        v = core_row(unit="vshp", turbine_model=1, case=sup, speed_reference=1)
        for name in ("B0", "B1"):
            base = core_row(unit=name)
            if v is None or base is None:
                continue
            cmp = conclusions.compare(v, base)
            better = [c["metric"] for c in cmp if c["verdict"] == "better"]
            worse = [c["metric"] for c in cmp if c["verdict"] == "worse"]
            diffs = "; ".join(f"{c['metric']} {c['difference']:+.2f} {c['unit']}" for c in cmp)
            out.append(f"VSHP ({SUPPORT_LABEL[sup]}) against {name}: better in "
                       f"{', '.join(better) or 'none'}; worse in {', '.join(worse) or 'none'} "
                       f"(VSHP minus {name}: {diffs})")
    return out


def reserve_verdicts(rows) -> dict:
    """Per product and T_a: each unit's capacity, the best unit, and the simpler
    models' capacity against Euler's (over- or understated, by how much)."""
    out = {}
    for product in reserves.PRODUCTS:
        for T_a in reserves.T_AS:
            sel = [r for r in rows if r["product"] == product and r["T_a"] == T_a
                   and r["speed_reference"] == 1 and r["h_0"] == 1.0]
            if not sel:
                continue
            cap = {("B0" if r["unit"] == "B0" else r["turbine"]): r["capacity_mw"] for r in sel}
            euler = cap.get("Euler")
            out[f"{product} T_a={T_a:g}"] = {
                "capacity_mw": cap, "best": max(cap, key=cap.get),
                "dip_share": {("B0" if r["unit"] == "B0" else r["turbine"]): fcrd_dip(r)
                              for r in sel} if product == "FCR-D" else {},
                "euler_over_b0": (None if not cap.get("B0") or euler is None
                                  else euler / cap["B0"]),
                "model_minus_euler_mw": {k: v - euler for k, v in cap.items()
                                         if k not in ("B0", "Euler") and euler is not None},
                "all_monotone": all(r["pass_at_capacity"] in (True, None)
                                    and r["fail_above"] in (True, None) for r in sel)}
    return out


def fcrd_dip(row):
    """The least delivered power between the 5 s and 30 s points of the FCR-D test
    at the capacity, as a share of it: what the product's two points do not see."""
    tr = row.get("trace")
    if not tr or not row["capacity_mw"]:
        return None
    t, dp = np.asarray(tr["t"]), np.asarray(tr["dp"])
    w = (t >= reserves.T_STEP + reserves.FCRD.t_half_s) & \
        (t <= reserves.T_STEP + reserves.FCRD.t_full_s)
    return float(dp[w].min() * reserves.S_H_MW / row["capacity_mw"])


def overstated(verdicts) -> tuple[int, int]:
    """(cases where a simpler model offers more than Euler, cases compared)."""
    diffs = [x for v in verdicts.values() for x in v["model_minus_euler_mw"].values()]
    return sum(1 for x in diffs if x > 0), len(diffs)


def speed_reference_lines(data, rows, res_rows) -> list[str]:
    """Best efficiency (speed_reference = 2) against the fixed reference at both heads:
    the efficiency gained over the day, the kinetic energy, the reserves and the trip."""
    out = []
    eff = {h["h_0"]: h for h in data["efficiency"]["heads"]}
    for h_0 in efficiency.HEADS:
        e = eff[h_0]
        k_fixed = float(np.mean(e["kinetic_fixed_pu_s"]))
        k_best = float(np.mean(e["kinetic_best_pu_s"]))
        caps = []
        for product in reserves.PRODUCTS:
            a = _reserve(res_rows, product, "vshp", sr=1, h_0=h_0)
            b = _reserve(res_rows, product, "vshp", sr=2, h_0=h_0)
            if a and b:
                caps.append(f"{product} {a['capacity_mw']:.1f} -> {b['capacity_mw']:.1f} MW")
        r1 = core(data, "vshp", 1, "droop_inertia", master.speed_plant(1, h_0))
        r2 = core(data, "vshp", 1, "droop_inertia", master.speed_plant(2, h_0))
        trip = ""
        if r1 and r2:
            m1, m2 = r1.metrics(), r2.metrics()
            trip = (f"; in the trip (droop + inertia) nadir {m2['nadir_hz'] - m1['nadir_hz']:+.4f} Hz, "
                    f"ω min {m1['omega_min']:.3f} -> {m2['omega_min']:.3f}"
                    f"{', stalled' if m2['stalled'] else ''}")
        change = 100 * (k_best / k_fixed - 1)
        caps = f"; capacity at the fixed reference -> at best efficiency: {', '.join(caps)}" \
            if caps else ""
        out.append(f"h_0 = {h_0:g}: η_total {e['day_mean_gain_pp']:+.3f} percentage points over "
                   f"the day ({100 * e['day_water_saved']:.2f} % less water for the same energy); "
                   f"kinetic energy above the guard {k_fixed:.2f} -> {k_best:.2f} pu·s on average "
                   f"over the dispatch ({abs(change):.0f} % {'more' if change > 0 else 'less'})"
                   f"{caps}{trip}")
    return out


def sweep_verdicts(table, b0_row) -> dict:
    """Where the Euler unit's nadir beats the conventional unit's, and the largest
    spread of the models' nadirs in any cell against the 5 mHz criterion."""
    euler = [r for r in table if r["turbine_model"] == 1 and r["T_f"] == master.T_F_INERTIA]
    beats = [(r["K_f"], r["H_v"]) for r in euler if b0_row and r["nadir_hz"] > b0_row["nadir_hz"]]
    cells = {}
    for r in table:
        cells.setdefault((r["K_f"], r["H_v"], r["T_f"]), []).append(r["nadir_hz"])
    spread = {k: max(v) - min(v) for k, v in cells.items() if len(v) == len(LABEL)}
    worst = max(spread, key=spread.get) if spread else None
    return {"beats_b0_nadir": beats, "cells": len(euler),
            "max_spread_mhz": None if worst is None else 1e3 * spread[worst],
            "max_spread_cell": worst,
            "spread_within_tolerance": worst is not None and spread[worst] <= NADIR_TOL_HZ}


# --- The page ------------------------------------------------------------------------

def _reserve_table(rows) -> str:
    t = ("| product | T_a (s) | unit | speed reference | h_0 | capacity (MW) | passes at it "
         "| fails 5 % above | limited by | trials |\n|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        name = "B0 (HYGOV)" if r["unit"] == "B0" else f"VSHP {r['turbine']}"
        t += (f"| {r['product']} | {r['T_a']:g} | {name} | {r['speed_reference']} | {r['h_0']:g} "
              f"| {r['capacity_mw']:.1f} | {_yes(r['pass_at_capacity'])} | "
              f"{'–' if r['fail_above'] is None else _yes(r['fail_above'])} | "
              f"{r['limited_by']} | {r['trials']} |\n")
    return t


def _yes(x):
    return "–" if x is None else ("yes" if x else "no")


def write_doc(path, data, rows, res_rows, fig_dir):
    path = pathlib.Path(path)
    rel = pathlib.Path(fig_dir).resolve().relative_to(path.parent.resolve())
    c, timing = data["checks"], data["timing"]
    sysinfo = c["systems"]
    n44 = sysinfo["nordic44"]
    b = c["bounds"]
    full = timing["full"]
    none = core(data, "vshp", 1, "none")
    t = "# The unit in a 50 Hz hydro-dominated system: Nordic 44\n\n"
    t += ("Generated by `make grid` (`vshp grid study50`) from the run it reports: "
          "every number here comes from that run, every conclusion from a criterion in "
          "`python/vshp/grid` (`conclusions.py`, `reserves.py`, `report50.py`). The "
          "IEEE 14-bus study is in [grid-study.md](grid-study.md).\n\n")
    if not full:
        t += "**This is CI's representative subset, not the committed study.**\n\n"
    t += "## The system\n\n"
    t += (f"ANDES's Nordic 44-bus case at {n44['f_nominal_hz']:g} Hz: "
          f"{n44['generation_mw']:.0f} MW dispatched on {n44['machines']} machine "
          f"equivalents (kinetic energy {n44['kinetic_mws'] / 1e3:.1f} GW·s); the unit "
          f"(100 MW, at {master.P0} pu) is {100 * n44['unit_share']:.2f} % of generation "
          f"(in the IEEE 14-bus case: {100 * sysinfo['ieee14']['unit_share']:.1f} %). It sits at "
          f"TRONDHEIM (bus 6500, Norway) in place of one of the four HYGOV units there, behind "
          f"its own step-up transformer; the host keeps the bus's dispatch. The power flow "
          f"converges in {n44['power_flow_iterations']} iterations. What it took to run the "
          "stock case in ANDES (each change for a reason found in the case: the line bases "
          "the reader gets wrong, one machine per bus, the dropped line shunts, 50 Hz, the "
          "unsupported exciters and stabilisers, HYGOV's integrator) is listed with its "
          "evidence in `python/vshp/grid/nordic44.py`.\n\n")
    if none is not None:
        m = none.metrics()
        t += (f"The event: the trip of OULU's hydro equivalent ({Nordic44.trip_mw:.0f} MW) at "
              f"t = 2 s; with no support from the unit the nadir is {m['nadir_hz']:.3f} Hz at "
              f"{m['t_nadir_s']:.1f} s, below FFR's 49.7 Hz activation.\n\n")
    t += "## Checks\n\n"
    drift = max(max(v.values()) for v in c["drift"].values())
    t += (f"- Undisturbed, {c['drift_t_end_s']:.0f} s, each unit: largest deviation "
          f"{drift:.2e} pu (bound {b['drift_pu']:g}): "
          f"{'met' if drift < b['drift_pu'] else 'NOT met'}.\n")
    aa = c["andes_alone"]["same_step"]
    t += (f"- Support off against ANDES alone (same step): {aa:.2e} pu (bound "
          f"{b['andes_alone_pu']:g}): {'met' if aa <= b['andes_alone_pu'] else 'NOT met'}.\n")
    cp = c["coupling"]
    t += (f"- Coupling at 10 and 20 ms: nadir differs by {1e3 * cp['nadir_difference_hz']:.2e} "
          f"mHz (bound {1e3 * b['coupling_nadir_hz']:g} mHz): "
          f"{'met' if cp['nadir_difference_hz'] <= b['coupling_nadir_hz'] else 'NOT met'}.\n\n")

    t += "## The unit against the conventional units (trip)\n\n"
    t += f"![trip]({rel}/trip_units.png)\n\n"
    sel = [r for r in rows if r["event"] == "trip" and r["converter"] is None
           and r["h_0"] == 1.0 and r["speed_reference"] in (1, None)]
    t += _metrics_table(sel, _unit_label) + "\n"
    t += "".join(f"- {line}.\n" for line in comparison_lines(rows)) + "\n"
    enough = conclusions.simple_model_enough([r for r in rows if r["converter"] is None])
    diffs = [d for d in conclusions.model_differences([r for r in rows if r["converter"] is None])]
    t += (f"Criterion for \"a simple turbine model is enough for the grid\": in every run within "
          f"capability, nadir within {1e3 * NADIR_TOL_HZ:g} mHz, ω min within {OMEGA_TOL} and "
          f"time to the guard within {T_GUARD_TOL_S:g} s of Euler's.\n\n")
    for name, v in enough.items():
        t += (f"- {name}: {'enough' if v['enough'] else 'not enough'} in this system "
              f"({v['runs']} runs; fails in {len(v['failing'])}"
              f"{': ' + ', '.join(x['key'] + ' (' + ', '.join(x['fails']) + ')' for x in v['failing']) if v['failing'] else ''}).\n")
    t += "\n" + _model_diff_table(diffs, {(s, "trip") for s in master.SUPPORTS}) + "\n"

    t += "## Frequency reserves\n\n"
    t += ("The products as the Nordic system operators define them, tested as pass/fail by "
          "`reserves.py` with a 1 % measuring tolerance:\n\n"
          "- **FFR**: activation when the frequency at the unit falls to 49.7 Hz, full "
          "capacity within 1.3 s, held at least 5 s, deactivation at most 20 % of the capacity "
          "per second, no second dip deeper than the first. Tested in the grid, in the trip; "
          "the delivered power is the injection minus the same run's without FFR. The "
          "variable speed unit uses the converter's FFR mode (a triggered step, held "
          f"{master.FFR_HOLD_S:g} s from the trigger, ramped back at 20 %/s); the conventional "
          "unit a relay stepping its HYGOV's load reference by the capacity.\n"
          "- **FCR-D up**: after a frequency step from 50 to 49.5 Hz, 50 % of the capacity "
          "within 5 s, 100 % within 30 s, held to the end of the 90 s test, and (the "
          "variable speed unit) its speed back above the guard by then: a unit holding the "
          "reserve only on its speed guard is on its protection. Tested on a rig (the "
          "frequency imposed, as in prequalification): the converter's droop from 49.9 Hz "
          "(dead band 0.1 Hz) to the capacity at 49.5 Hz; the conventional unit's HYGOV "
          "(scipy on ANDES's equations) with its droop set for the capacity at 49.5 Hz.\n\n"
          "The capacity is searched from 1 to 50 MW until a pass and a fail are at most 5 % "
          "apart; FFR's grid search starts from the same search on the rig (the unit under "
          "the frequency the support-off trip gave its bus). 'Limited by' names the criteria "
          "the unit fails 5 % above its capacity and the limits active in that run. The "
          "head and the surge tank are reported by every run but have no limit in the model "
          "(no bottom or top level), so they never limit a capacity here.\n\n")
    t += f"![reserves]({rel}/reserves.png)\n\n"
    t += _reserve_table(res_rows) + "\n"
    verdicts = reserve_verdicts(res_rows)
    for k, v in verdicts.items():
        caps = ", ".join(f"{n} {x:.1f} MW" for n, x in v["capacity_mw"].items())
        ratio = ("" if v["euler_over_b0"] is None else
                 f"; Euler offers {v['euler_over_b0']:.1f} times B0's")
        model = ", ".join(f"{n} {x:+.1f} MW" for n, x in v["model_minus_euler_mw"].items())
        model = f"; the simpler models against Euler: {model}" if model else ""
        dip = ", ".join(f"{n} {100 * x:.0f} %" for n, x in v["dip_share"].items()
                        if x is not None)
        dip = (f"; the least power delivered between the 5 s and 30 s points, as a share of "
               f"the capacity: {dip}" if dip else "")
        t += (f"- {k}: {caps}; the most: {v['best']}{ratio}{model}{dip}; every search "
              f"brackets its capacity (a pass at it, a fail 5 % above): "
              f"{'yes' if v['all_monotone'] else 'NO'}.\n")
    n_over, n_all = overstated(verdicts)
    if n_all:
        t += (f"\nA simpler turbine model offers more capacity than the Euler model in {n_over} "
              f"of {n_all} cases: {'every' if n_over == n_all else 'not every'} simpler model "
              f"overstates what the unit can sell. FCR-D's criteria are read at their two "
              "points (5 s, 30 s) and from 30 s on; where the variable speed unit's delivered "
              "power falls between them (its speed guard cutting the power until the turbine "
              "catches up), the shares above say by how much. The conventional unit's FCR-D "
              "rig does not depend on T_a (the frequency is imposed).\n")
    t += "\n## Best efficiency against support\n\n"
    t += ("The Euler unit at the speed of best efficiency (`speed_reference = 2`) against "
          "the fixed reference, at full and 80 % head, over a day's dispatch (hourly, from "
          f"{efficiency.P_LOW} pu at 03:00 to {efficiency.P_HIGH[1.0]} pu at 15:00; at 80 % "
          f"head to {efficiency.P_HIGH[0.8]} pu, the most it can give): the efficiency gained "
          "and the kinetic energy above the speed guard (the FFR's and the inertia's "
          "store) lost, with the reserve capacities at T_a = 6 s and the trip.\n\n")
    t += f"![efficiency]({rel}/efficiency.png)\n\n"
    t += "".join(f"- {line}.\n" for line in speed_reference_lines(data, rows, res_rows)) + "\n"
    table = study50.sweep_table(data["results"])
    b0_row = next((r for r in rows if r["unit"] == "B0" and r["event"] == "trip"), None)
    if table:
        sv = sweep_verdicts(table, b0_row)
        t += "## Sweeps: K_f x H_v and T_f\n\n"
        t += (f"Trip, 30 s, every turbine model; K_f over {sorted({r['K_f'] for r in table})}, "
              f"H_v over {sorted({r['H_v'] for r in table})} s (filter "
              f"{master.T_F_INERTIA} s), and T_f over {sorted({r['T_f'] for r in table})} s "
              "at K_f 20, H_v 3 s.\n\n")
        t += f"![sweep]({rel}/sweep.png)\n\n"
        t += (f"- The Euler unit's nadir is above B0's in {len(sv['beats_b0_nadir'])} of "
              f"{sv['cells']} cells"
              f"{' (' + '; '.join(f'K_f {k:g}, H_v {h:g} s' for k, h in sv['beats_b0_nadir']) + ')' if sv['beats_b0_nadir'] else ''}.\n")
        if sv["max_spread_cell"] is not None:
            k, h, tf = sv["max_spread_cell"]
            t += (f"- The largest spread of the four models' nadirs in any cell: "
                  f"{sv['max_spread_mhz']:.2f} mHz (K_f {k:g}, H_v {h:g} s, T_f {tf:g} s): "
                  f"{'within' if sv['spread_within_tolerance'] else 'beyond'} the "
                  f"{1e3 * NADIR_TOL_HZ:g} mHz criterion.\n")
        t += "\n"
        t += ("| model | K_f | H_v (s) | T_f (s) | nadir (Hz) | RoCoF (Hz/s) | ω min |\n"
              "|---|---|---|---|---|---|---|\n")
        for r in sorted(table, key=lambda r: (r["T_f"], r["K_f"], r["H_v"], r["turbine_model"])):
            t += (f"| {LABEL[r['turbine_model']]} | {r['K_f']:g} | {r['H_v']:g} | {r['T_f']:g} | "
                  f"{r['nadir_hz']:.4f} | {r['rocof_hz_s']:.4f} | {f(r['omega_min'], 4)} |\n")
        t += "\n"
    t += comparison_section(data, rows)
    t += "## Run time\n\n"
    t += (f"{timing['runs']} grid runs in {timing['runs_s'] / 60:.1f} min and "
          f"{timing['reserve_trials']} reserve trials in {timing['reserves_s'] / 60:.1f} min; "
          f"{timing['wall_s'] / 60:.1f} min of wall time in all"
          f"{' (the full study)' if full else ' (CI subset)'}.\n")
    path.write_text(t)


def comparison_section(data, rows) -> str:
    """The two systems side by side: the unit's share, and what its support does to the
    nadir (droop + inertia against support off, Euler, trip)."""
    sysinfo = data["checks"]["systems"]
    t = "## The two systems compared\n\n| | IEEE 14-bus | Nordic 44 |\n|---|---|---|\n"
    t += (f"| nominal frequency | {sysinfo['ieee14']['f_nominal_hz']:g} Hz | "
          f"{sysinfo['nordic44']['f_nominal_hz']:g} Hz |\n")
    t += (f"| generation | {sysinfo['ieee14']['generation_mw']:.0f} MW | "
          f"{sysinfo['nordic44']['generation_mw']:.0f} MW |\n")
    t += (f"| the unit's share | {100 * sysinfo['ieee14']['unit_share']:.1f} % | "
          f"{100 * sysinfo['nordic44']['unit_share']:.2f} % |\n")
    gains = {}
    for system in master.SYSTEMS:
        def pick(case, system=system):
            return next((r for r in _all_rows(data, rows) if r["system"] == system
                         and r["unit"] == "vshp" and r["turbine_model"] == 1
                         and r["case"] == case and r["event"] == "trip"
                         and r["T_a"] == master.T_A and r["p0"] == master.P0
                         and r.get("converter") is None and r.get("h_0", 1.0) == 1.0), None)
        a, b = pick("droop_inertia"), pick("none")
        gains[system] = None if a is None or b is None else 1e3 * (a["nadir_hz"] - b["nadir_hz"])
    t += ("| nadir raised by the unit's droop + inertia (Euler, trip) | "
          + " | ".join("–" if gains[s] is None else f"{gains[s]:+.1f} mHz"
                       for s in master.SYSTEMS) + " |\n\n")
    if all(g is not None for g in gains.values()):
        share = {s: sysinfo[s]["unit_share"] for s in master.SYSTEMS}
        per = {s: gains[s] / (100 * share[s]) for s in master.SYSTEMS}
        more = max(per, key=per.get)
        t += ("Per percent of generation the unit's support raises the nadir by "
              + " and ".join(f"{per[s]:.1f} mHz ({s})" for s in master.SYSTEMS)
              + f": more in {more}; in absolute terms "
              + " against ".join(f"{gains[s]:+.1f} mHz ({s})" for s in master.SYSTEMS)
              + ", the unit being "
              + " and ".join(f"{100 * share[s]:.2f} % of {s}'s generation"
                             for s in master.SYSTEMS) + ".\n\n")
    return t


def _all_rows(data, rows):
    """These rows and the IEEE 14-bus study's (results/grid/summary.json)."""
    return rows + data.get("ieee14_rows", [])


def write_all(data, out, doc, figures):
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = summary_rows(data)
    study.update_summary(out, rows)
    summary = json.loads((out / "summary.json").read_text())
    data = dict(data, ieee14_rows=[r for r in summary if r.get("system", "ieee14") == "ieee14"
                                   and r.get("study", "main") == "main"])
    res_rows = reserve_rows(data)
    # The pumping study's rows (vshp.grid.pumping) stay.
    path = out / "reserves.json"
    pumping = [r for r in json.loads(path.read_text()) if r.get("study") == "pumping"] \
        if path.is_file() else []
    path.write_text(json.dumps(
        [{k: v for k, v in r.items() if k != "at_capacity"} | {"at_capacity": r["at_capacity"]}
         for r in res_rows] + pumping, indent=1, default=study50.json_default))
    full_rows = [dict(r, trace=x.get("trace")) for r, x in zip(res_rows, data["reserves"])]
    fig = pathlib.Path(figures)
    fig.mkdir(parents=True, exist_ok=True)
    trip_figure(data, fig / "trip_units.png")
    reserves_figure(full_rows, fig / "reserves.png")
    efficiency_figure(data["efficiency"], res_rows, fig / "efficiency.png")
    table = study50.sweep_table(data["results"])
    if table:
        b0 = next((r for r in rows if r["unit"] == "B0" and r["event"] == "trip"), None)
        sweep_figure(table, b0, fig / "sweep.png")
    write_doc(doc, data, rows, full_rows, fig)
    from . import report_pump

    report_pump.refresh(out, doc, study50.SYSTEM)
