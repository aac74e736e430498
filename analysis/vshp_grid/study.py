"""The whole grid study: every turbine model in every case, the checks, the HELICS
variant; results/grid/summary.json and the numbers docs/grid-study.md reports."""

from __future__ import annotations

import json
import pathlib
import sys
import time

import numpy as np

from . import batch, checks, master

G1_CASES = ["none", "droop", "droop_inertia"]
G2_CASES = ["overload_unguarded", "overload_guarded"]
HELICS_RUN = (1, "droop_inertia")


def run_study(t_end=master.T_END, jobs=None, helics=True, log=sys.stderr):
    """Every run; returns (results {(model, case): Result}, checks dict)."""
    t0 = time.perf_counter()
    keys = [(m, c) for c in G1_CASES + G2_CASES for m in master.TURBINE_MODELS]
    specs = [((m, c), {"t_end": t_end}) for m, c in keys]
    # The undisturbed start, with every control of the converter active.
    specs += [((m, "droop_inertia"), {"t_end": t_end, "disturbance": None})
              for m in master.TURBINE_MODELS]
    runs = batch.run_many(specs, jobs)
    results = dict(zip(keys, runs[:len(keys)]))
    undisturbed = dict(zip(master.TURBINE_MODELS, runs[len(keys):]))
    print(f"grid study: {len(runs)} runs in {time.perf_counter() - t0:.0f} s", file=log)

    c = {"drift": {m: checks.drift(r) for m, r in undisturbed.items()},
         "energy": {f"{m}/{case}": checks.energy_balance(r) for (m, case), r in results.items()}}
    none = results[(1, "none")]
    c["andes_alone"] = {"default_step": checks.andes_alone_difference(none),
                        "same_step": checks.andes_alone_difference(none, tstep=master.DT)}
    c["none_spread"] = max(float(np.abs(results[(m, "none")].data["f_coi"]
                                        - none.data["f_coi"]).max())
                           for m in master.TURBINE_MODELS)
    if helics:
        from . import federation

        fed = federation.run(*HELICS_RUN, t_end=t_end)
        c["helics"] = {"turbine_model": HELICS_RUN[0], "case": HELICS_RUN[1],
                       "max_difference": federation.max_difference(fed, results[HELICS_RUN]),
                       "timing": {k: v for k, v in fed.timing.items() if k.endswith("_s")}}
    c["timing"] = {f"{m}/{case}": r.timing for (m, case), r in results.items()}
    c["wall_s"] = time.perf_counter() - t0
    return results, c


def summary(results) -> list[dict]:
    rows = []
    for (m, case), r in results.items():
        row = r.metrics()
        row["T_a"] = r.T_a
        row["energy_residual_pu_s"] = checks.energy_balance(r)["max_residual_pu_s"]
        if r.stalled:
            row["stop_message"] = r.stop_message
        rows.append(row)
    return rows


def csv_name(m, case):
    return f"{case}_{master.TURBINE_MODELS[m].lower()}.csv"


def load(out):
    """(results, checks) back from a study's directory, for `report`: trajectories from
    the CSVs, stall and energy figures from summary.json."""
    out = pathlib.Path(out)
    c = json.loads((out / "checks.json").read_text())
    results = {}
    for row in json.loads((out / "summary.json").read_text()):
        m, case = row["turbine_model"], row["case"]
        a = np.loadtxt(out / csv_name(m, case), delimiter=",", skiprows=1, ndmin=2)
        dist, _ = master.case_setup(case, m)
        results[(m, case)] = master.Result(
            m, case, {k: a[:, i] for i, k in enumerate(master.COLUMNS)}, dist.t,
            T_a=row["T_a"], stalled=row["stalled"], t_stop=row["t_stop_s"],
            stop_message=row.get("stop_message", ""))
    return results, c


def write(out, results, c):
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "summary.json").write_text(json.dumps(summary(results), indent=1))
    (out / "checks.json").write_text(json.dumps(c, indent=1))
    for (m, case), r in results.items():
        cols = master.COLUMNS
        np.savetxt(out / csv_name(m, case),
                   np.column_stack([r.data[k] for k in cols]), delimiter=",",
                   header=",".join(cols), comments="", fmt="%.10g")
