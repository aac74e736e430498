#!/usr/bin/env python3
"""Convergence study of the full guide vane closure (docs/model.md §4.5, D9).

Scenario S2 (docs/model.md §11: P_g 0.9 -> 0.3 at t = 5 s, omega_ref = 1,
300 s; the governor closes the guide vanes at the rate limit, then the servo
takes them to about 2e-7 of full opening) for Euler and IEEE, each on the
travelling wave and the rigid penstock, through the FMU (Co-Simulation,
10 ms communication step):

- the threshold `opening_qs` going to zero (tolerance 1e-10): each run's
  largest distance over the run in omega, P_m, g, h from the run at the
  smallest threshold, the limit (the distances shrink like the threshold
  squared, so the smallest one is converged far below the other rows);
- the FMU with every default (tolerance 1e-6, adaptive solver) and with RK4
  (its threshold raised to rk4_step/T, §7.3) against that limit, with the
  wall time of each run (and, with --baseline, an other FMU's default run).

IEEE on the travelling wave has an algebraic flow and no threshold: its
rows show the tolerance's part instead.

    vshp closure-convergence [--fmu F] [--out results] [--baseline F]

writes results/closure_convergence.json and prints the markdown tables of
docs/model.md §4.5.
"""

import argparse
import json
import pathlib
import time

import numpy as np

from .. import fmu_path
from ..reference import PENSTOCKS, RK4, TURBINES, simulate

NAMES = ["omega", "P_m", "g", "h"]
THRESHOLDS = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6]
T_END, DT, T_STEP = 300.0, 0.01, 5.0
CASES = [("euler", "travelling_wave"), ("euler", "rigid"), ("ieee", "travelling_wave"),
         ("ieee", "rigid")]


def s2(fmu, turbine, penstock, tolerance=1e-6, t_end=T_END, **params):
    """S2 with the given parameters; returns (dict name -> array, wall time)."""
    params = dict(turbine_model=TURBINES[turbine], penstock_model=PENSTOCKS[penstock], **params)
    t0 = time.perf_counter()
    _, y = simulate(fmu, NAMES, t_end, DT, params=params, inputs=dict(P_g=0.9),
                    events={round(T_STEP / DT): dict(P_g=0.3)}, tolerance=tolerance)
    return y, time.perf_counter() - t0


def distance(a, b):
    return {n: float(np.max(np.abs(a[n] - b[n]))) for n in NAMES}


def study(fmu, turbine, penstock, t_end=T_END, thresholds=THRESHOLDS, baseline=None):
    """Rows of the study for one case (see the module docstring); `baseline`
    an other FMU (an earlier build, say) whose default run is compared with
    this FMU's limit too."""
    uses_threshold = not (turbine == "ieee" and penstock != "rigid")
    runs = {}
    for a in thresholds if uses_threshold else [None]:
        extra = {} if a is None else dict(opening_qs=a)
        runs[a] = s2(fmu, turbine, penstock, tolerance=1e-10, t_end=t_end, **extra)
    limit = runs[min(runs, key=lambda a: a or 0.0)][0]
    rows = [dict(run=f"opening_qs = {a:g}, tol 1e-10" if a else "tol 1e-10 (reference)",
                 seconds=s, **distance(y, limit)) for a, (y, s) in runs.items()]
    y, s = s2(fmu, turbine, penstock, t_end=t_end)
    rows.append(dict(run="default (tol 1e-6)", seconds=s, **distance(y, limit)))
    y, s = s2(fmu, turbine, penstock, t_end=t_end, solver=RK4)
    rows.append(dict(run="RK4, rk4_step 5 ms", seconds=s, **distance(y, limit)))
    if baseline:
        y, s = s2(baseline, turbine, penstock, t_end=t_end)
        rows.append(dict(run="baseline FMU, default", seconds=s, **distance(y, limit)))
    return rows


def table(case, rows):
    lines = [f"{case[0]} / {case[1]}:", "",
             "| run | omega | P_m | g | h | s |", "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['run']} | " + " | ".join(f"{r[n]:.1e}" for n in NAMES)
                     + f" | {r['seconds']:.1f} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp closure-convergence", description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=None, help="default: vshp.fmu_path(\"VSHP\")")
    ap.add_argument("--out", default="results")
    ap.add_argument("--baseline", help="an other FMU whose default run is compared too")
    args = ap.parse_args(argv)
    args.fmu = args.fmu or str(fmu_path("VSHP"))
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    result = {}
    for case in CASES:
        rows = study(args.fmu, *case, baseline=args.baseline)
        result["/".join(case)] = rows
        print(table(case, rows), "\n", flush=True)
    (out / "closure_convergence.json").write_text(json.dumps(result, indent=1))
    print(f"-> {out / 'closure_convergence.json'}")


if __name__ == "__main__":
    main()
