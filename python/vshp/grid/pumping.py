"""The unit pumping in the grid study (docs/grid-study.md and docs/grid-study-50hz.md,
"Pumping"): VSHP in pump mode (`operating_mode` 2) absorbing 0.9 pu, under the
generator trip with droop and with FFR, and the largest FFR and FCR-D capacity it
offers per T_a, against the same unit generating at 0.9 pu and a fixed-speed pump
(the same machine pumping 0.9 pu on a synchronous motor, vshp.grid.master).

Pumping, the reserve up is absorbing less. Its bound is the pump's low limit
P_pump_min (the zone's low speed limit), and how fast the speed may fall: the
shaft's kinetic energy goes to the water, not to the grid, and the speed settles in
the slow mode of shaft and water column (decay time 7.5 s at h_0 = 1; docs/model.md
§16.5).

The runs are the smallest set that shows this: one T_a (6 s) in the trips, the three
T_a in the reserve searches (the 50 Hz system, as the existing reserves), and the
generating unit at 0.9 pu beside each. `full=False` is CI's subset: shortened, one
T_a."""

from __future__ import annotations

import json
import pathlib
import time

import numpy as np

from . import batch, master, reserves, study, study50
from .master import FIXED_PUMP, P_PUMP, PUMPING, PUMP_PLANT, Spec

IEEE14 = "ieee14"
N44 = study50.SYSTEM
P_GEN = -P_PUMP              # the same unit generating as much as it pumps
T_END = 60.0                 # the trip: the system's governors have settled
# The FFR case of the trips: one capacity for both modes and both systems, within the
# pump's headroom down to P_pump_min (about 0.2 pu at h_0 = 1); both systems' trips
# fall below FFR's activation level without support.
FFR_TRIP = 0.1
T_AS = (6.0, 10.0, 20.0)
STUDY = "pumping"


def _pump(support, system, t_end=T_END, **kw):
    return Spec("vshp", 1, support, "trip", p0=P_PUMP, plant=PUMP_PLANT, system=system,
                t_end=t_end, **kw)


def _gen(support, system, t_end=T_END, **kw):
    return Spec("vshp", 1, support, "trip", p0=P_GEN, system=system, t_end=t_end, **kw)


def trip_specs(system, t_end=T_END, ffr=FFR_TRIP) -> list[Spec]:
    """The trip with support off, droop and (`ffr` > 0) FFR, pumping and generating,
    and the fixed-speed pump."""
    specs = []
    for make in (_pump, _gen):
        specs += [make("none", system, t_end), make("droop", system, t_end)]
        if ffr:
            specs.append(make("ffr", system, t_end, ffr=ffr))
    specs.append(Spec(FIXED_PUMP, event="trip", p0=P_PUMP, system=system, t_end=t_end))
    return specs


def reserve_cases(T_as=T_AS, products=reserves.PRODUCTS) -> list[tuple]:
    """(search_row's case) per product and T_a: the unit pumping and generating; the
    fixed-speed pump once per product (its FCR-D response, of the mechanical power,
    does not depend on T_a, and it has no FFR)."""
    cases = []
    for product in products:
        for T_a in T_as:
            cases += [(N44, product, "vshp", 1, T_a, 1, 1.0, P_PUMP, PUMPING),
                      (N44, product, "vshp", 1, T_a, 1, 1.0, P_GEN, 1)]
        cases.append((N44, product, FIXED_PUMP, 1, T_as[0], 1, 1.0, P_PUMP, PUMPING))
    return cases


def limits(T_as=T_AS) -> dict:
    """{T_a: (P_pump_min, P_pump_max)} of the pumping unit (VSHP at its start)."""
    return {T_a: reserves.pump_limits(T_a, P_PUMP, PUMP_PLANT) for T_a in T_as}


def pump_margin() -> float:
    """The converter's `pump_margin` (its default, which every run here uses): the
    fraction of the zone's limits it keeps its command inside."""
    from fmpy import read_model_description

    from .unit import CONVERTER_FMU

    md = read_model_description(str(CONVERTER_FMU))
    return float(next(v.start for v in md.modelVariables if v.name == "pump_margin"))


def case_key(case) -> str:
    """A reserve search's name in the saved results (resume)."""
    return "-".join(map(str, case))


def run(full=True, jobs=1, out=None, resume=False, cases=None, specs=None) -> dict:
    """The trips in both systems, the reserve searches in the 50 Hz one. One run at a
    time by default: each ANDES run is CPU heavy. With `out`, each run and search is
    saved under it as soon as it is done; with `resume`, those found there are read
    back instead of run again."""
    t0 = time.perf_counter()
    if full:
        all_specs = trip_specs(IEEE14) + trip_specs(N44)
        all_cases, T_as = reserve_cases(), T_AS
    else:
        all_specs = [_pump("droop", IEEE14, 20.0), _gen("droop", IEEE14, 20.0),
                     Spec(FIXED_PUMP, event="trip", p0=P_PUMP, system=IEEE14, t_end=20.0)]
        all_cases, T_as = reserve_cases((6.0,), ("FCR-D",)), (6.0,)
    specs = all_specs if specs is None else specs
    cases = all_cases if cases is None else cases
    out = None if out is None else pathlib.Path(out)
    done = study.load_runs(out / "runs") if resume and (out / "runs").is_dir() else {}
    todo = [s for s in specs if s.key() not in done]
    resumed = {"runs": len(specs) - len(todo)}
    for chunk in ([todo] if jobs > 1 else [[s] for s in todo]):
        for s, r in zip(chunk, batch.run_many(chunk, jobs)):
            done[s.key()] = r
            if out is not None:
                study.save_runs(out / "runs", {s.key(): r})
    t_runs = time.perf_counter() - t0
    path = None if out is None else out / "reserves.json"
    found = ({case_key(r["case"]): r for r in json.loads(path.read_text())}
             if resume and path is not None and path.is_file() else {})
    resumed["searches"] = sum(case_key(c) in found for c in cases)
    for case in cases:
        if case_key(case) not in found:
            found[case_key(case)] = dict(reserves.search_row(case), case=list(case))
            if path is not None:
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(json.dumps(list(found.values()), indent=1,
                                           default=study50.json_default))
    res = [found[case_key(c)] for c in cases]
    return {"results": {s.key(): done[s.key()] for s in specs}, "reserves": res,
            "limits": limits(T_as),
            "timing": {"runs": len(specs), "runs_s": t_runs,
                       "reserve_trials": sum(r["trials"] for r in res),
                       "reserves_s": time.perf_counter() - t0 - t_runs,
                       "wall_s": time.perf_counter() - t0, "full": full,
                       "resumed": resumed}}


def summary_rows(data) -> list[dict]:
    """The runs' rows of results/grid/summary.json: `study` = pumping, and the
    pumping unit's P_pump_min and P_pump_max."""
    rows = study.summary(data["results"], {})
    lim = {float(k): v for k, v in data["limits"].items()}
    for r in rows:
        r["study"] = STUDY
        if r["unit"] == "vshp" and r["operating_mode"] == PUMPING and r["T_a"] in lim:
            r["P_pump_min"], r["P_pump_max"] = lim[r["T_a"]]
    return rows


def reserve_rows(data) -> list[dict]:
    """The reserves table's rows (results/grid/reserves.json), `study` = pumping."""
    keep = ("system", "product", "unit", "turbine", "T_a", "p0", "operating_mode",
            "P_pump_min", "P_pump_max", "speed_reference", "h_0", "capacity_mw",
            "pass_at_capacity", "fail_above", "limited_by", "trials", "rig_capacity_mw")
    m = pump_margin()
    rows = [{**{k: r.get(k) for k in keep}, **_speed_at_capacity(r), "study": STUDY,
             # The converter's floor of absorbed power: the zone's, the margin inside.
             "P_floor": None if r.get("P_pump_min") is None else r["P_pump_min"] * (1 + m)}
            for r in data["reserves"]]
    for row, r in zip(rows, data["reserves"]):
        if r.get("failing") and r.get("fail_above") is not None:
            # Worded again from the failing trial's own record (as search_row does).
            row["limited_by"] = reserves.limited_by(r["failing"])
    return rows


def _speed_at_capacity(r) -> dict:
    """The unit's speed in its test at the capacity: the least and the last (the
    speed falls as the pump absorbs less, and undershoots where the water lags)."""
    w = np.asarray((r.get("trace") or {}).get("omega", []), dtype=float)
    w = w[np.isfinite(w)]
    return {"omega_min_at_capacity": float(w.min()) if len(w) else None,
            "omega_end_at_capacity": float(w[-1]) if len(w) else None}


def save(out, data) -> None:
    """Under `out` (results/grid/pumping): the runs (study.save_runs), the reserves,
    the limits and the timing."""
    out = pathlib.Path(out)
    study.save_runs(out / "runs", data["results"])
    for name in ("reserves", "limits", "timing"):
        (out / f"{name}.json").write_text(json.dumps(
            {str(k): v for k, v in data[name].items()} if name == "limits" else data[name],
            indent=1, default=study50.json_default))


def load(out) -> dict:
    out = pathlib.Path(out)
    d = {name: json.loads((out / f"{name}.json").read_text())
         for name in ("reserves", "limits", "timing")}
    d["results"] = study.load_runs(out / "runs")
    return d


def write_results(out, data) -> None:
    """The pumping rows into results/grid/summary.json and reserves.json, each
    replacing the rows of an earlier pumping study only."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    study.update_summary(out, summary_rows(data))
    path = out / "reserves.json"
    old = json.loads(path.read_text()) if path.is_file() else []
    kept = [r for r in old if r.get("study") != STUDY]
    path.write_text(json.dumps(kept + reserve_rows(data), indent=1,
                               default=study50.json_default))
