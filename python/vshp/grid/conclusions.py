"""What the study may conclude, decided from its own numbers by stated criteria
(docs/grid-study.md quotes these functions' results, never its own words):

- a simple turbine model is enough for the grid only if, in every run within
  capability, its nadir is within NADIR_TOL_HZ, its speed minimum within OMEGA_TOL
  and its time to the speed guard within T_GUARD_TOL_S of the Euler model's;
- the unit provides its virtual inertia H_v only if its effective inertia is at least
  H_EFF_SHARE * H_v;
- a support whose second dip is deeper than its first is named;
- the comparison with the conventional units says, metric by metric, which unit is
  better and by how much.
"""

from __future__ import annotations

NADIR_TOL_HZ = 0.005
OMEGA_TOL = 0.01
T_GUARD_TOL_S = 1.0
H_EFF_SHARE = 0.8
EULER = 1


def within_capability(row) -> bool:
    return not row["stalled"] and row["case"] not in ("overload_beyond",)


def _match(row, other):
    return all(row.get(k) == other.get(k) for k in
               ("case", "event", "T_a", "p0", "dt", "system", "converter", "h_0",
                "speed_reference", "ffr_capacity_pu"))


def model_differences(rows) -> list[dict]:
    """Each simpler model's run against the Euler run of the same case: the metric
    differences (model minus Euler) and the criteria each fails."""
    vshp = [r for r in rows if r["unit"] == "vshp"]
    euler = [r for r in vshp if r["turbine_model"] == EULER]
    out = []
    for r in vshp:
        if r["turbine_model"] == EULER:
            continue
        ref = next((e for e in euler if _match(r, e)), None)
        if ref is None:
            continue
        d = {"key": r["key"], "turbine": r["turbine"], "case": r["case"],
             "event": r["event"], "T_a": r["T_a"], "p0": r["p0"],
             "within_capability": within_capability(r) and within_capability(ref)}
        for k in ("nadir_hz", "rocof_hz_s", "f_30s_hz", "settling_s", "energy_10s_pu_s",
                  "energy_30s_pu_s", "omega_min", "h_min", "h_max", "x_st_min", "x_st_max"):
            a, b = r.get(k), ref.get(k)
            d[k] = None if a is None or b is None else a - b
        tg, tge = r["t_guard_s"], ref["t_guard_s"]
        d["t_guard_s"] = (None if tg is None and tge is None else
                          float("inf") if (tg is None) != (tge is None) else tg - tge)
        fails = []
        if abs(d["nadir_hz"]) > NADIR_TOL_HZ:
            fails.append("nadir")
        if d["omega_min"] is not None and abs(d["omega_min"]) > OMEGA_TOL:
            fails.append("omega_min")
        if d["t_guard_s"] is not None and abs(d["t_guard_s"]) > T_GUARD_TOL_S:
            fails.append("t_guard")
        d["fails"] = fails
        out.append(d)
    return out


def simple_model_enough(rows) -> dict:
    """Per simpler model: enough (no run within capability fails), and the failing runs."""
    diffs = [d for d in model_differences(rows) if d["within_capability"]]
    verdict = {}
    for d in diffs:
        v = verdict.setdefault(d["turbine"], {"runs": 0, "failing": []})
        v["runs"] += 1
        if d["fails"]:
            v["failing"].append({"key": d["key"], "fails": d["fails"],
                                 "nadir_hz": d["nadir_hz"], "omega_min": d["omega_min"],
                                 "t_guard_s": d["t_guard_s"]})
    for v in verdict.values():
        v["enough"] = v["runs"] > 0 and not v["failing"]
    return verdict


def inertia_verdicts(rows) -> list[dict]:
    """The runs with virtual inertia: H_eff against H_v."""
    out = []
    for r in rows:
        if r["unit"] == "vshp" and r.get("H_v_s") and r.get("H_eff_s") is not None:
            out.append({"key": r["key"], "turbine": r["turbine"], "T_a": r["T_a"],
                        "p0": r["p0"], "H_v_s": r["H_v_s"], "H_eff_s": r["H_eff_s"],
                        "provides_H_v": r["H_eff_s"] >= H_EFF_SHARE * r["H_v_s"]})
    return out


def deeper_second_dips(rows) -> list[dict]:
    return [{"key": r["key"], "nadir_hz": r["nadir_hz"], "second_dip_hz": r["second_dip_hz"]}
            for r in rows if r["second_dip_hz"] is not None
            and r["second_dip_hz"] < r["nadir_hz"]]


# Metric -> (direction that is better for the grid, unit, scale for the text).
BETTER = {"nadir_hz": ("higher", "mHz", 1e3), "rocof_hz_s": ("smaller in size", "mHz/s", 1e3),
          "f_30s_hz": ("higher", "mHz", 1e3), "settling_s": ("shorter", "s", 1.0),
          "energy_10s_pu_s": ("larger", "pu·s", 1.0), "energy_30s_pu_s": ("larger", "pu·s", 1.0)}


def _better(metric, a, b):
    """+1 when a is better than b, -1 when worse, 0 when equal."""
    if metric == "rocof_hz_s":
        a, b = -abs(a), -abs(b)
    elif metric == "settling_s":
        a, b = -a, -b
    return (a > b) - (a < b)


def compare(unit_row, base_row) -> list[dict]:
    """Metric by metric: is `unit_row` better than `base_row`, and by how much."""
    out = []
    for m, (direction, unit, scale) in BETTER.items():
        a, b = unit_row[m], base_row[m]
        out.append({"metric": m, "better_is": direction, "unit": unit, "value": a,
                    "base": b, "difference": (a - b) * scale,
                    "verdict": {1: "better", -1: "worse", 0: "equal"}[_better(m, a, b)]})
    return out


# --- Pumping (docs/grid-study.md and docs/grid-study-50hz.md, "Pumping") -------------
# A pumping unit supports the grid when a frequency fall lowers its absorbed power:
# its injection (negative) rises. Read with the 1 % measuring tolerance of the
# reserve tests, on the power over 10 s after the event and the injection's extremes.
PUMP_TOL = 0.01


def pump_response(row, p_pump_min=None, p_pump_max=None) -> dict:
    """A pumping run's response to a frequency fall: the right sign (it absorbs less
    over the 10 s after the event, and never more than its dispatch), and within its
    limits (the absorbed power, -P_inj, between P_pump_min and P_pump_max)."""
    p0 = row["p0"]
    absorbed_min, absorbed_max = -row["P_inj_max"], -row["P_inj_min"]
    out = {"key": row["key"], "case": row["case"], "system": row["system"],
           "energy_10s_pu_s": row["energy_10s_pu_s"],
           "absorbed_min": absorbed_min, "absorbed_max": absorbed_max,
           "absorbs_less": row["energy_10s_pu_s"] > 0.0,
           "never_more_than_dispatch": absorbed_max <= -p0 * (1 + PUMP_TOL)}
    out["right_sign"] = out["absorbs_less"] and out["never_more_than_dispatch"]
    if p_pump_min is not None:
        out["within_limits"] = (absorbed_min >= p_pump_min * (1 - PUMP_TOL)
                                and absorbed_max <= p_pump_max * (1 + PUMP_TOL))
    return out


def pump_reserve_verdicts(rows) -> dict:
    """Per product and T_a: the pumping unit's capacity against the same unit
    generating and against the fixed-speed pump, and how much of its headroom down to
    its converter's floor `P_floor` (P_pump_min, the absorbed power's low limit, with
    the converter's margin) it sells. Per product: in how many
    T_a the pump offers more than the generating unit, the spread of each over T_a,
    in how many the pump offers more than the fixed-speed pump's self-regulation (its
    capacity by the same test, which nothing in it sets), and whether every search
    brackets its capacity."""
    out = {}
    for product in sorted({r["product"] for r in rows}):
        sel = [r for r in rows if r["product"] == product]
        fixed = [r for r in sel if r["unit"] == "pump_fixed"]
        pump = {r["T_a"]: r for r in sel if r["unit"] == "vshp" and r["operating_mode"] == 2}
        gen = {r["T_a"]: r for r in sel if r["unit"] == "vshp" and r["operating_mode"] == 1}
        per = []
        for T_a in sorted(set(pump) & set(gen)):
            p, g = pump[T_a], gen[T_a]
            head_mw = (-p["p0"] - p["P_floor"]) * 100.0
            per.append({"T_a": T_a, "pump_mw": p["capacity_mw"], "gen_mw": g["capacity_mw"],
                        "difference_mw": p["capacity_mw"] - g["capacity_mw"],
                        "headroom_mw": head_mw,
                        "over_fixed_mw": (p["capacity_mw"] - max(r["capacity_mw"] for r in fixed)
                                          if fixed else None),
                        "omega_min": p.get("omega_min_at_capacity"),
                        "headroom_share": p["capacity_mw"] / head_mw if head_mw > 0 else None,
                        "within_headroom": p["capacity_mw"] <= head_mw * (1 + PUMP_TOL)})
        spread = (lambda d: max(r["capacity_mw"] for r in d.values())
                  - min(r["capacity_mw"] for r in d.values()) if d else None)
        out[product] = {
            "per_T_a": per,
            "pump_more": sum(x["difference_mw"] > 0 for x in per),
            "cases": len(per),
            "pump_spread_mw": spread(pump), "gen_spread_mw": spread(gen),
            "fixed_mw": [r["capacity_mw"] for r in fixed],
            "more_than_fixed": sum(x["over_fixed_mw"] is not None and x["over_fixed_mw"] > 0
                                   for x in per),
            "bracketed": all(r["fail_above"] is True and r["pass_at_capacity"] in (True, None)
                             for r in sel),
        }
    return out
