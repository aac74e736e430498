"""The whole grid study (docs/grid-study.md): the core set, the one-factor sweeps,
the overloads, the effective inertia, the unit's capability, the baselines' mapping,
the checks and the HELICS variant; results/grid/summary.json and checks.json.

`full=False` runs the representative subset CI runs (every unit and event once,
shortened), with the same checks."""

from __future__ import annotations

import json
import pathlib
import sys
import time
from dataclasses import asdict

import numpy as np

from . import baseline, batch, capability, checks, inertia, master
from .master import Spec
from .unit import VSHP_FMU



def t_end_for(event: str, T_a: float) -> float:
    """Long enough to settle: the grid's governors within ~30 s, the unit's own speed
    recovery (its governor mode, slower as T_a grows) within ~15 T_a; a fault's
    aftermath within 30 s."""
    return 30.0 if event == "fault" else max(120.0, 15.0 * T_a)


SWEEP_T_A = (10.0, 20.0)
SWEEP_P0 = (0.3, 0.9)
# The overloads: the Euler unit at P0 0.9 under the trip, asked for a 1 % droop.
OVERLOAD = dict(turbine_model=1, event="trip", p0=0.9)
HELICS_SPEC = Spec("vshp", 1, "droop_inertia", "trip", t_end=30.0)


def core_specs() -> list[Spec]:
    specs = []
    for ev in master.EVENTS:
        te = t_end_for(ev, master.T_A)
        for m in master.TURBINE_MODELS:
            for sup in master.SUPPORTS:
                specs.append(Spec("vshp", m, sup, ev, t_end=te))
        specs += [Spec("B0", event=ev, t_end=te), Spec("B1", 1, event=ev, t_end=te)]
    return specs


def sweep_specs() -> list[Spec]:
    """One factor at a time around the core (trip): T_a for every turbine model and
    both baselines, P0 for Euler and both baselines; support droop + inertia."""
    specs = []
    for T_a in SWEEP_T_A:
        t_end = t_end_for("trip", T_a)
        specs += [Spec("vshp", m, "droop_inertia", "trip", T_a=T_a, t_end=t_end)
                  for m in master.TURBINE_MODELS]
        specs += [Spec("B0", event="trip", T_a=T_a, t_end=t_end),
                  Spec("B1", 1, event="trip", T_a=T_a, t_end=t_end)]
    t_end = t_end_for("trip", master.T_A)
    for p0 in SWEEP_P0:
        specs += [Spec("vshp", 1, "droop_inertia", "trip", p0=p0, t_end=t_end),
                  Spec("B0", event="trip", p0=p0, t_end=t_end),
                  Spec("B1", 1, event="trip", p0=p0, t_end=t_end)]
    return specs


def overload_specs(t_end=t_end_for("trip", master.T_A)) -> list[Spec]:
    return [Spec("vshp", support=s, t_end=t_end, **OVERLOAD) for s in master.OVERLOADS]


def subset_specs() -> list[Spec]:
    """CI's subset: each unit and event once, the turbine models once each, both
    overloads; shortened to where the metric checked has happened."""
    short = {"trip": 40.0, "load": 30.0, "fault": 10.0}
    specs = [Spec("vshp", m, "droop_inertia", "trip", t_end=short["trip"])
             for m in master.TURBINE_MODELS]
    specs += [Spec("vshp", 1, "droop", ev, t_end=short[ev]) for ev in ("load", "fault")]
    specs += [Spec("vshp", 1, "none", "trip", t_end=short["trip"])]
    for ev in master.EVENTS:
        specs += [Spec("B0", event=ev, t_end=short[ev]), Spec("B1", 1, event=ev,
                                                               t_end=short[ev])]
    specs += overload_specs(t_end=60.0)
    return specs


def _h_eff(r_row):
    """(key, H_eff, bound) for a trip run's RoCoF."""
    key, rocof, p0 = r_row
    h, bound = inertia.effective_inertia(rocof, p0, "trip")
    return key, h, bound


def save_runs(directory, results):
    """Trajectories (CSV) and how each run ended (JSON), so that a study can resume."""
    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    for k, r in results.items():
        np.savetxt(directory / f"{k}.csv", np.column_stack([r.data[c] for c in master.COLUMNS]),
                   delimiter=",", header=",".join(master.COLUMNS), comments="", fmt="%.17g")
        (directory / f"{k}.json").write_text(json.dumps(
            {"spec": asdict(r.spec), "stalled": r.stalled, "t_stop": r.t_stop,
             "stop_message": r.stop_message, "timing": r.timing}))


def _spec_tuples(s: dict) -> None:
    """A Spec's (name, value) pairs back from JSON's lists."""
    for name in ("plant", "conv"):
        s[name] = tuple(tuple(p) for p in s.get(name, ()))


def load_runs(directory) -> dict:
    results = {}
    for meta in sorted(pathlib.Path(directory).glob("*.json")):
        m = json.loads(meta.read_text())
        s = m["spec"]
        _spec_tuples(s)
        a = np.loadtxt(meta.with_suffix(".csv"), delimiter=",", skiprows=1, ndmin=2)
        r = master.Result(Spec(**s), {n: a[:, i] for i, n in enumerate(master.COLUMNS)},
                          stalled=m["stalled"], t_stop=m["t_stop"],
                          stop_message=m["stop_message"], timing=m["timing"])
        results[r.spec.key()] = r
    return results


def run_study(full=True, jobs=None, helics=True, log=sys.stderr, runs_dir=None, resume=False):
    """Every run; returns (results {key: Result}, H_eff, checks dict, capability dict).
    The runs' trajectories are saved in `runs_dir` as soon as they are done; with
    `resume` they are read back from there instead of run again."""
    t0 = time.perf_counter()
    if full:
        specs = core_specs() + sweep_specs() + overload_specs()
    else:
        specs = subset_specs()
    # The checks' own runs: undisturbed starts, the coupling step halved.
    undisturbed = [Spec(u, 1, "droop_inertia", None, t_end=60.0) for u in master.UNITS]
    coupling = [Spec(u, 1, "droop_inertia", "trip", t_end=30.0, dt=dt)
                for u in ("vshp", "B1") for dt in (0.01, 0.02)]
    none_load = Spec("vshp", 1, "none", "load", t_end=60.0)
    extra = undisturbed + coupling + [none_load]
    specs = list(dict.fromkeys(specs))
    if resume:
        results, aux = load_runs(pathlib.Path(runs_dir) / "study"), load_runs(
            pathlib.Path(runs_dir) / "checks")
        runs = list(results.values()) + list(aux.values())
    else:
        runs = batch.run_many(specs + extra, jobs)
        results = {s.key(): r for s, r in zip(specs, runs)}
        aux = {s.key(): r for s, r in zip(extra, runs[len(specs):])}
        if runs_dir is not None:
            save_runs(pathlib.Path(runs_dir) / "study", results)
            save_runs(pathlib.Path(runs_dir) / "checks", aux)
    print(f"grid study: {len(runs)} runs in {time.perf_counter() - t0:.0f} s", file=log)

    # Effective inertia of every trip run at the core dispatch (and of the baselines,
    # where the answer is known: their machine's own H).
    trips = [(k, r.metrics()["rocof_hz_s"], r.spec.p0) for k, r in results.items()
             if r.spec.event == "trip" and not r.stalled and r.spec.support != "overload_beyond"]
    h_eff = {k: (h, b) for k, h, b in batch.map_jobs(_h_eff, trips, jobs)}
    t1 = time.perf_counter()
    cap = capability.study(jobs) if full else {}
    t_cap = time.perf_counter() - t1

    c = checks.all_checks(results, aux, h_eff, none_load.key())
    c["baseline_fit"] = baseline.fit_report(VSHP_FMU)
    hb0 = next((r for r in results.values() if r.spec.unit == "B0" and r.spec.event == "trip"
                and r.spec.T_a == master.T_A and r.spec.p0 == master.P0), None)
    if hb0 is not None:
        c["hygov_scipy_vs_andes"] = checks.hygov_against_andes(hb0)
    if helics:
        from . import federation

        ref = aux.get(HELICS_SPEC.key()) or master.run(HELICS_SPEC)
        fed = federation.run(HELICS_SPEC)
        c["helics"] = {"key": HELICS_SPEC.key(),
                       "max_difference": federation.max_difference(fed, ref),
                       "timing": {k: v for k, v in fed.timing.items() if k.endswith("_s")}}
    c["timing"] = {"runs": len(runs), "run_s": {k: r.timing.get("total_s") for k, r in
                                                results.items()},
                   "capability_s": t_cap, "wall_s": time.perf_counter() - t0,
                   "full": full}
    return results, h_eff, c, cap


def summary(results, h_eff) -> list[dict]:
    rows = []
    for k, r in results.items():
        row = r.metrics()
        h = h_eff.get(k)
        row["H_eff_s"] = None if h is None else h[0]
        row["H_eff_bound"] = None if h is None else h[1]
        row["H_v_s"] = (master.converter_setup(r.spec.support, r.spec.T_a)[0].get("H_v")
                        if r.spec.unit == "vshp" else None)
        if r.spec.unit == "vshp" and not r.stalled:
            e = checks.energy_balance(r)
            row["energy_residual_pu_s"] = e["max_residual_pu_s"]
            row["energy_residual_relative"] = e["relative"]
        if r.stalled:
            row["stop_message"] = r.stop_message
        rows.append(row)
    return rows


def write_summary(out, results, h_eff):
    rows = summary(results, h_eff)
    update_summary(out, rows)
    return rows


def update_summary(out, rows):
    """summary.json holds every system's runs and every study's (a row's `study`, by
    default the main one; the pumping study's rows say `pumping`): `rows` replace
    those of their systems in their study."""
    path = pathlib.Path(out) / "summary.json"
    systems = {(r["system"], r.get("study", "main")) for r in rows}
    old = json.loads(path.read_text()) if path.is_file() else []
    kept = [r for r in old if (r.get("system", "ieee14"), r.get("study", "main")) not in systems]
    path.write_text(json.dumps(kept + rows, indent=1))


def write(out, results, h_eff, c, cap):
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob("*.csv"):
        old.unlink()
    write_summary(out, results, h_eff)
    (out / "checks.json").write_text(json.dumps(c, indent=1))
    (out / "capability.json").write_text(json.dumps(cap, indent=1))
    (out / "specs.json").write_text(json.dumps({k: asdict(r.spec) for k, r in results.items()},
                                               indent=1))
    for k, r in results.items():
        np.savetxt(out / f"{k}.csv", np.column_stack([r.data[c_] for c_ in master.COLUMNS]),
                   delimiter=",", header=",".join(master.COLUMNS), comments="", fmt="%.10g")


def load(out):
    """(results, h_eff, checks, capability) back from a study's directory."""
    out = pathlib.Path(out)
    c = json.loads((out / "checks.json").read_text())
    cap = json.loads((out / "capability.json").read_text())
    specs = json.loads((out / "specs.json").read_text())
    results, h_eff = {}, {}
    for row in json.loads((out / "summary.json").read_text()):
        k = row["key"]
        if k not in specs:
            continue          # another system's run (its own directory)
        s = specs[k]
        _spec_tuples(s)
        a = np.loadtxt(out / f"{k}.csv", delimiter=",", skiprows=1, ndmin=2)
        results[k] = master.Result(Spec(**s), {n: a[:, i] for i, n in
                                               enumerate(master.COLUMNS)},
                                   stalled=row["stalled"], t_stop=row["t_stop_s"],
                                   stop_message=row.get("stop_message", ""))
        if row.get("H_eff_s") is not None:
            h_eff[k] = (row["H_eff_s"], row["H_eff_bound"])
    return results, h_eff, c, cap
