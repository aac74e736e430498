"""The study in the 50 Hz hydro-dominated system (docs/grid-study-50hz.md): the unit
against the conventional units under the trip, the frequency-reserve products, best
efficiency operation, the K_f x H_v and T_f sweeps, and the system's own checks.

`full=False` is CI's representative subset: every kind of run once, shortened."""

from __future__ import annotations

import time

import numpy as np

from . import batch, checks, efficiency, master, reserves
from .master import Spec

SYSTEM = "nordic44"
# The system's frequency has settled within ~60 s of the trip; the unit's own speed
# recovers within ~15 T_a.
T_END = 90.0
T_SWEEP = 30.0
SWEEP_K_F = (0.0, 20.0, 40.0)
SWEEP_H_V = (0.0, 3.0, 6.0)
SWEEP_T_F = (0.02, 0.05, 0.5)
# Best efficiency in the trip: the Euler unit, both speed references at both heads.
SPEED_CASES = reserves.SPEED_CASES


def _spec(unit="vshp", turbine_model=1, support="droop_inertia", event="trip", **kw):
    return Spec(unit, turbine_model, support, event, system=SYSTEM, **kw)


def core_specs(t_end=T_END) -> list[Spec]:
    specs = [_spec("vshp", m, sup, t_end=t_end)
             for m in master.TURBINE_MODELS for sup in master.SUPPORTS]
    specs += [_spec("B0", t_end=t_end), _spec("B1", 1, t_end=t_end)]
    specs += [_spec("vshp", 1, "droop_inertia", t_end=t_end, plant=master.speed_plant(sr, h))
              for sr, h in SPEED_CASES if (sr, h) != (1, 1.0)]
    return specs


def sweep_specs(t_end=T_SWEEP, k_f=SWEEP_K_F, h_v=SWEEP_H_V, t_f=SWEEP_T_F,
                models=tuple(master.TURBINE_MODELS)) -> list[Spec]:
    """K_f x H_v (virtual inertia on the 0.2 s filter) and T_f (at K_f 20, H_v 3 s),
    every turbine model."""
    specs = [_spec("vshp", m, "droop_inertia", t_end=t_end, conv=(("K_f", k), ("H_v", h)))
             for m in models for k in k_f for h in h_v]
    # (T_f = 0.2 s is the K_f 20, H_v 3 s cell of the first sweep.)
    specs += [_spec("vshp", m, "droop_inertia", t_end=t_end, conv=(("T_f", tf),))
              for m in models for tf in t_f if tf != master.T_F_INERTIA]
    return specs


def check_specs(t_flat=300.0) -> tuple[list[Spec], Spec]:
    """The checks' runs: 300 s undisturbed for each unit; the trip at 10 and 20 ms;
    support off under the trip (against ANDES alone)."""
    undisturbed = [_spec(u, 1, "none", None, t_end=t_flat) for u in master.UNITS]
    coupling = [_spec("vshp", 1, "droop_inertia", t_end=30.0, dt=dt) for dt in (0.01, 0.02)]
    none = _spec("vshp", 1, "none", t_end=60.0)
    return undisturbed + coupling + [none], none


def sweep_table(results) -> list[dict]:
    rows = []
    for r in results.values():
        s = r.spec
        if s.t_end != T_SWEEP or not s.conv or s.event != "trip":
            continue
        m = r.metrics()
        conv = dict(s.conv)
        rows.append({"turbine_model": s.turbine_model, "K_f": conv.get("K_f", 20.0),
                     "H_v": conv.get("H_v", s.T_a / 2), "T_f": conv.get("T_f", master.T_F_INERTIA),
                     "nadir_hz": m["nadir_hz"], "rocof_hz_s": m["rocof_hz_s"],
                     "omega_min": m["omega_min"], "stalled": m["stalled"]})
    return rows


def run(full=True, jobs=None) -> dict:
    """Every run of the 50 Hz study; returns {results, aux, reserves, efficiency,
    checks, timing}."""
    t0 = time.perf_counter()
    if full:
        specs = core_specs() + sweep_specs()
        extra, none = check_specs()
        cases = reserves.search_cases(SYSTEM)
    else:
        specs = [_spec("vshp", 1, "droop_inertia", t_end=40.0), _spec("B0", t_end=40.0),
                 _spec("B1", 1, t_end=40.0)]
        specs += sweep_specs(k_f=(20.0,), h_v=(0.0, 3.0), t_f=(0.05,), models=(1,))
        extra, none = check_specs(t_flat=60.0)
        cases = [c for c in reserves.search_cases(SYSTEM)
                 if c[2:5] in (("vshp", 1, 6.0), ("B0", 1, 6.0)) and c[5:] == (1, 1.0)]
    specs = list(dict.fromkeys(specs))
    runs = batch.run_many(specs + extra, jobs)
    results = {s.key(): r for s, r in zip(specs, runs)}
    aux = {s.key(): r for s, r in zip(extra, runs[len(specs):])}
    t_runs = time.perf_counter() - t0
    res = reserves.study(SYSTEM, jobs, cases)
    t_res = time.perf_counter() - t0 - t_runs
    c = system_checks(aux, none)
    c["systems"] = {name: system_info(name) for name in master.SYSTEMS}
    return {"results": results, "aux": aux, "reserves": res,
            "efficiency": efficiency.study(), "checks": c,
            "timing": {"runs": len(runs), "runs_s": t_runs, "reserves_s": t_res,
                       "reserve_trials": sum(r["trials"] for r in res),
                       "wall_s": time.perf_counter() - t0, "full": full}}


def system_info(name, p0=master.P0) -> dict:
    """The system's size against the unit's: generation dispatched, the unit's share,
    the machines' inertia, the power flow's iterations."""
    from .grid import S_H, Converter, Grid

    system = master.system_class(name)()
    grid = Grid(Converter(), p0, None, master.DT, system)
    ss = grid.ss
    # The machines' and converters' electrical power at the start of the dynamics.
    pe = np.concatenate([ss.dae.y[ss.GENROU.Pe.a], ss.dae.y[ss.REGCA1.Pe.a]])
    gen_mw = float(np.sum(pe)) * system.s_base
    return {"name": name, "label": system.label, "f_nominal_hz": system.f_n,
            "generation_mw": gen_mw, "unit_share": p0 * S_H / gen_mw,
            "machines": int(ss.GENROU.n), "kinetic_mws": float(np.sum(grid.M)) / 2 * system.s_base,
            "power_flow_iterations": int(ss.PFlow.niter)}


def system_checks(aux, none: Spec) -> dict:
    """The 50 Hz system's checks: flat when undisturbed, support off against ANDES
    alone, the nadir at two coupling steps."""
    c = {"bounds": checks.BOUNDS}
    c["drift"] = {r.spec.unit: checks.drift(r) for r in aux.values() if r.spec.event is None}
    c["drift_t_end_s"] = max(float(r.data["t"][-1]) for r in aux.values()
                             if r.spec.event is None)
    r_none = aux[none.key()]
    c["andes_alone"] = {"key": none.key(),
                        "same_step": checks.andes_alone_difference(r_none, tstep=master.DT)}
    pair = {r.spec.dt: r for r in aux.values() if r.spec.event == "trip"
            and r.spec.support == "droop_inertia"}
    c["coupling"] = checks.coupling(pair[0.01], pair[0.02])
    c["finite"] = bool(all(np.all(np.isfinite(r.data["f_coi"])) for r in aux.values()))
    return c


def save(out, study) -> None:
    """Trajectories and how each run ended (study.save_runs), the reserves, the
    efficiency, the checks and the timing, under `out` (results/grid/nordic44)."""
    import json
    import pathlib

    from .study import save_runs

    out = pathlib.Path(out)
    save_runs(out / "runs", study["results"])
    save_runs(out / "checks", study["aux"])
    for name in ("reserves", "efficiency", "checks", "timing"):
        (out / f"{name}.json").write_text(json.dumps(study[name], indent=1, default=json_default))


def json_default(x):
    """JSON for numpy scalars and arrays."""
    return x.tolist() if hasattr(x, "tolist") else str(x)


def load(out) -> dict:
    import json
    import pathlib

    from .study import load_runs

    out = pathlib.Path(out)
    d = {name: json.loads((out / f"{name}.json").read_text())
         for name in ("reserves", "efficiency", "checks", "timing")}
    d["results"], d["aux"] = load_runs(out / "runs"), load_runs(out / "checks")
    return d
