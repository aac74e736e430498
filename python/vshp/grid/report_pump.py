"""The "Pumping" sections of docs/grid-study.md (IEEE 14-bus) and
docs/grid-study-50hz.md (Nordic 44), from the pumping study's results
(vshp.grid.pumping); every conclusion from a criterion in vshp.grid.conclusions
computed on the same numbers. A section replaces the page's earlier one, or goes in
before `BEFORE[system]`, so that the rest of the page (the main study's) stays as
its own run wrote it."""

from __future__ import annotations

import pathlib
import re

from .. import reference_pump
from . import conclusions, master, pumping
from .report import METRIC_NAME, _metrics_table, f
from .reserves import C_MAX, CONVERTER_P_MAX, FAIL_ABOVE, FFR, FCRD, S_H_MW

HEADING = "## Pumping"
BEFORE = {pumping.IEEE14: "## Set-up", pumping.N44: "## Run time"}
CASE = {"none": "support off", "droop": "droop", "ffr": "FFR"}
TRIP_CASES = (f"support off, droop and FFR ({pumping.FFR_TRIP * S_H_MW:g} MW in both modes, "
              f"the converter's FFR mode at its default trigger level), the unit pumping and "
              f"generating, and the fixed-speed pump")


def label(r) -> str:
    if r["unit"] == master.FIXED_PUMP:
        return "fixed-speed pump"
    mode = "pumping" if r["operating_mode"] == master.PUMPING else "generating"
    ffr = f" {r['ffr_capacity_pu'] * S_H_MW:g} MW" if r.get("ffr_capacity_pu") else ""
    return f"VSHP {r['turbine']} {mode} {abs(r['p0']):g}, {CASE[r['case']]}{ffr}"


def _find(rows, unit="vshp", mode=None, case=None):
    return next((r for r in rows if r["unit"] == unit
                 and (mode is None or r["operating_mode"] == mode)
                 and (case is None or r["case"] == case)), None)


def _yes(x):
    return "–" if x is None else ("yes" if x else "no")


def comparison_line(a, b) -> str:
    """conclusions.compare of two rows, as the main pages word it."""
    cmp = conclusions.compare(a, b)
    better = [METRIC_NAME[c["metric"]] for c in cmp if c["verdict"] == "better"]
    worse = [METRIC_NAME[c["metric"]] for c in cmp if c["verdict"] == "worse"]
    parts = "; ".join(f"{METRIC_NAME[c['metric']]} {c['difference']:+.2f} {c['unit']}"
                      for c in cmp)
    return (f"- {label(a)} against {label(b)}: better in {len(better)} of {len(cmp)} "
            f"metrics{' (' + ', '.join(better) + ')' if better else ''}, worse in "
            f"{len(worse)}{' (' + ', '.join(worse) + ')' if worse else ''}; the first "
            f"minus the second: {parts}.\n")


def response_lines(rows) -> str:
    """conclusions.pump_response of each pumping run with support."""
    t = ""
    for r in rows:
        if r["unit"] != "vshp" or r["operating_mode"] != master.PUMPING or r["case"] == "none":
            continue
        v = conclusions.pump_response(r, r.get("P_pump_min"), r.get("P_pump_max"))
        within = v.get("within_limits")
        t += (f"- {label(r)}: absorbed power between {v['absorbed_min']:.3f} and "
              f"{v['absorbed_max']:.3f} pu, {v['energy_10s_pu_s']:+.2f} pu·s delivered "
              f"(absorbed less) over the 10 s after the trip. Right sign (absorbs less when "
              f"the frequency falls, never more than its dispatch): "
              f"{_yes(v['right_sign'])}. Within P_pump_min {f(r.get('P_pump_min'))} and "
              f"P_pump_max {f(r.get('P_pump_max'))} pu: {_yes(within)}.\n")
    return t


def trip_part(rows) -> str:
    t = _metrics_table(rows, label) + "\n"
    t += response_lines(rows)
    pairs = [(_find(rows, mode=2, case=c), _find(rows, mode=1, case=c))
             for c in ("none", "droop", "ffr")]
    fixed = _find(rows, unit=master.FIXED_PUMP)
    pairs += [(_find(rows, mode=2, case=c), fixed) for c in ("droop", "ffr")]
    for a, b in pairs:
        if a is not None and b is not None:
            t += comparison_line(a, b)
    for case in ("droop", "ffr"):
        a, b = _find(rows, mode=2, case=case), _find(rows, mode=1, case=case)
        if a is not None and b is not None and b["t_guard_s"] is not None:
            t += (f"- {label(b)} reaches its speed guard (ω {master.OMEGA_GUARD:g}) "
                  f"{b['t_guard_s']:.1f} s after the trip (ω min {b['omega_min']:.4f}), which "
                  f"cuts its power; {label(a)} has no guard to reach (off in pump mode): its "
                  f"speed falls to {a['omega_min']:.4f}, stalled: {_yes(a['stalled'])}.\n")
    off = _find(rows, mode=1, case="none")
    if off is not None:
        what = ("the loads" if off["system"] == pumping.IEEE14 else
                f"the other machines' dispatch, {2 * abs(off['p0']) * S_H_MW:.0f} MW apart")
        t += (f"\nThe support-off pair is the two set-ups' own difference ({what}; and "
              f"generating, the converter's injection in the trip's voltage dip, down to "
              f"{off['P_inj_min']:.3f} pu from {off['p0']:g}); the supports' differences are "
              f"read against it.\n")
    return t + "\n"


def setup_text(system, limits) -> str:
    lo, hi = limits[min(limits)]
    m = pumping.pump_margin()
    # A pump on the grid's frequency at the dispatch (the pump's own steady speed
    # there): d ln P/d ln f is the characteristic's local exponent.
    w_sync = master.pump_sync_speed(master.P_PUMP)
    exponent = reference_pump.local_exponent(w_sync)
    sag = exponent * -master.P_PUMP * 0.01 * S_H_MW
    t = (f"The unit pumps at {-master.P_PUMP:g} pu absorbed (VSHP `operating_mode` 2, "
         f"P_g = P_ref = {master.P_PUMP:g}): its converter keeps the absorbed power within "
         f"VSHP's P_pump_min {lo:.3f} and P_pump_max {hi:.3f} pu (the zone's speed limits "
         f"at h_0 = 1), the fraction `pump_margin` = {m:g} inside them (between "
         f"{lo * (1 + m):.3f} and {min(hi * (1 - m), CONVERTER_P_MAX):.3f} pu), and droop, virtual inertia and FFR act with the generating "
         f"formula, so that a frequency fall lowers the absorbed power. ANDES 2.0.0's "
         f"converter model (REECA1) cannot absorb active power (its active-current floor is "
         f"a constant 0), so the pumping unit's grid side is a constant-power load at the "
         f"unit's bus drawing the converter's command, beside the converter at zero power "
         f"holding the bus voltage. The fixed-speed pump is the same machine pumping on "
         f"a synchronous motor (VSHP in pump mode, its shaft at the GENROU's speed times "
         f"its synchronous speed {w_sync:.4f}, where it absorbs {-master.P_PUMP:g} pu at "
         f"rated frequency and h_0 = 1; the GENROU's M = T_a), coupled as B1 is: its "
         f"power follows the frequency by the rotor's inertia and by the characteristic "
         f"(local exponent {exponent:.2f} at this dispatch, [model.md](model.md) §16: "
         f"{sag:.1f} MW less per 1 % of frequency once the water has followed). Nothing "
         f"in it is set: that response is its self-regulation, the same in every run, "
         f"and beyond it the only way for it to give power back is to trip.")
    if system == pumping.IEEE14:
        t += (" In this system the unit pumping 0.9 pu is 1.8 pu more load than the unit "
              "generating 0.9 pu, which its 100 MVA slack machine cannot carry: every "
              "other load is scaled down by 1.8 pu (P and Q alike), so that the machines "
              "have the dispatch they have with the unit generating 0.9 pu. The trip and "
              "the machines are the same in both modes.")
    return t + "\n\n"


def ieee14_section(data) -> str:
    rows = [r for r in pumping.summary_rows(data) if r["system"] == pumping.IEEE14]
    t = f"{HEADING} (trip, T_a = {master.T_A:g} s, 0.9 pu)\n\n"
    t += setup_text(pumping.IEEE14, _limits(data))
    t += f"The trip of the main study's events; {TRIP_CASES}:\n\n"
    t += trip_part(rows)
    t += _timing(data)
    return t


def _limits(data) -> dict:
    return {float(k): tuple(v) for k, v in data["limits"].items()}


def _timing(data) -> str:
    tm = data["timing"]
    back = tm.get("resumed", {})
    again = (f", of which {back['runs']} runs and {back['searches']} searches were read back "
             f"from an earlier call" if back.get("runs") or back.get("searches") else "")
    return (f"Generated by `vshp grid pump` ({'the full set' if tm['full'] else 'CI subset'}: "
            f"{tm['runs']} grid runs and {tm['reserve_trials']} reserve trials, "
            f"{tm['wall_s'] / 60:.1f} min{again}); data "
            f"in `results/grid/summary.json` (rows with `study` = pumping and their "
            f"`operating_mode`) and `results/grid/reserves.json`.\n\n")


def reserve_table(rows) -> str:
    t = ("| product | T_a (s) | unit | dispatch (pu) | capacity (MW) | headroom to "
         "the floor (MW) | ω min, end at it | passes at it | fails 5 % above | limited by "
         "| trials |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        if r["unit"] == master.FIXED_PUMP:
            name = "fixed-speed pump"
        else:
            mode = "pumping" if r["operating_mode"] == master.PUMPING else "generating"
            name = f"VSHP {r['turbine']} {mode}"
        head = ("–" if r.get("P_floor") is None else
                f"{(-r['p0'] - r['P_floor']) * S_H_MW:.1f}")
        t += (f"| {r['product']} | {r['T_a']:g} | {name} | {r['p0']:+g} | {r['capacity_mw']:.1f} | "
              f"{head} | {f(r.get('omega_min_at_capacity'), 4)}, "
              f"{f(r.get('omega_end_at_capacity'), 4)} | {_yes(r['pass_at_capacity'])} | "
              f"{_yes(r['fail_above'])} | "
              f"{r['limited_by']} | {r['trials']} |\n")
    return t


def reserve_lines(rows) -> str:
    t = ""
    for product, v in conclusions.pump_reserve_verdicts(rows).items():
        per = "; ".join(
            f"T_a {x['T_a']:g} s: pumping {x['pump_mw']:.1f} MW against generating "
            f"{x['gen_mw']:.1f} MW ({x['difference_mw']:+.1f} MW), "
            f"{100 * x['headroom_share']:.0f} % of its {x['headroom_mw']:.1f} MW headroom to "
            f"the converter's floor"
            + ("" if x["omega_min"] is None else f", its speed down to {x['omega_min']:.4f}")
            for x in v["per_T_a"])
        t += (f"- {product}: {per}. Pumping offers more than generating in {v['pump_more']} "
              f"of {v['cases']} T_a; over T_a 6-20 s the pumping unit's capacity spans "
              f"{f(v['pump_spread_mw'], 1)} MW, the generating unit's "
              f"{f(v['gen_spread_mw'], 1)} MW; the fixed-speed pump's by the same "
              f"test: {', '.join(f'{c:.1f}' for c in v['fixed_mw']) or '–'} "
              f"MW, less than the pumping unit's in {v['more_than_fixed']} of {v['cases']} "
              f"T_a; within the headroom in every T_a: "
              f"{_yes(all(x['within_headroom'] for x in v['per_T_a']))}; every search "
              f"brackets its capacity: {_yes(v['bracketed'])}.\n")
    return t


def n44_section(data) -> str:
    rows = [r for r in pumping.summary_rows(data) if r["system"] == pumping.N44]
    res = pumping.reserve_rows(data)
    t = f"{HEADING} (0.9 pu)\n\n"
    t += setup_text(pumping.N44, _limits(data))
    if rows:
        t += f"The trip (T_a = {master.T_A:g} s); {TRIP_CASES}:\n\n" + trip_part(rows)
    t += (f"Reserves while pumping, tested as above (FFR in the grid from "
          f"{FFR.f_activation_hz:g} Hz, FCR-D up on the rig with the step to "
          f"{FCRD.f_step_hz:g} Hz), the capacity searched up to {C_MAX * S_H_MW:g} MW until "
          f"a pass and a fail are at most {100 * (FAIL_ABOVE - 1):g} % apart. Pumping, the "
          f"reserve up is absorbing less; its headroom is the dispatch minus the converter's "
          f"floor P_pump_min·(1 + pump_margin). The "
          f"speed guard is off and the FCR-D criterion on it with it (the zone's speed limits "
          f"stop the run instead: a stall fails the test); the shaft's kinetic energy flows to "
          f"the water as the speed falls, so the grid sees the command, not the shaft. The "
          f"fixed-speed pump by the same tests: FFR's delivered power is the run with FFR "
          f"minus the run without, for it the same run, so zero; FCR-D's is the response of "
          f"its mechanical power to the step imposed on its shaft (as the conventional "
          f"unit's), which is its self-regulation.\n\n")
    t += reserve_table(res) + "\n" + reserve_lines(res) + "\n"
    t += _timing(data)
    return t


def replace_section(doc, text, before) -> None:
    """`text` in place of the page's pumping section, or before the heading
    `before` (at the end when the page has neither)."""
    path = pathlib.Path(doc)
    page = path.read_text() if path.is_file() else ""
    old = re.search(rf"^{re.escape(HEADING)}.*?(?=^## |\Z)", page, flags=re.M | re.S)
    if old:
        page = page[:old.start()] + text + page[old.end():]
    elif before in page:
        k = page.index(before)
        page = page[:k] + text + page[k:]
    else:
        page = page.rstrip("\n") + "\n\n" + text
    path.write_text(page)


def write_docs(data, doc14, doc50) -> None:
    replace_section(doc14, ieee14_section(data), BEFORE[pumping.IEEE14])
    if any(r["system"] == pumping.N44 for r in data["reserves"]):
        replace_section(doc50, n44_section(data), BEFORE[pumping.N44])


def refresh(out, doc, system) -> None:
    """After the main study rewrote `doc`: its pumping section again from the saved
    pumping study under `out`, if there is one."""
    d = pathlib.Path(out) / pumping.STUDY
    if not (d / "timing.json").is_file():
        return
    data = pumping.load(d)
    text = ieee14_section(data) if system == pumping.IEEE14 else n44_section(data)
    replace_section(doc, text, BEFORE[system])
