"""CLI: `vshp paper [--fmu F] paper|linearise ...` (also `python -m vshp.paper ...`)."""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys

from .. import fmu as F
from . import plots as PL
from . import report as R
from . import scenarios as S
from . import sweeps as SW
from .linear import write_json, write_modes_csv, write_rows_csv
from .linearise import ModelExchangeUnavailable, finite_difference_linearise, linearise


def run_paper(fmu_path, out, figs, doc, eigen=True):
    out, figs = pathlib.Path(out), pathlib.Path(figs)
    out.mkdir(parents=True, exist_ok=True)
    figs.mkdir(parents=True, exist_ok=True)
    md, _ = F.unpacked(fmu_path)
    s = {"fmu": str(fmu_path), "guid": md.guid, "has_me": md.modelExchange is not None}
    defaults = {v.name: float(v.start) for v in md.modelVariables if v.start is not None
                and v.type == "Real"}
    s.update(T_e=defaults["T_e"], g_rate=defaults["g_rate"])
    Tw, Tw2, Cs = defaults["T_w"], defaults["T_w2"], defaults["C_s"]
    s["f_tank_closed"] = 1 / (2 * math.pi * math.sqrt(Tw2 * Cs))
    s["f_tank_open"] = 1 / (2 * math.pi * math.sqrt(Cs * Tw2 * Tw / (Tw2 + Tw)))

    s["step_metrics"], s["ringdown"] = {}, {}
    for sid in ("S1", "S2", "S3"):
        runs = S.step_response(fmu_path, sid)
        S.write_step_csv(runs, out / f"{sid}.csv")
        PL.step_figure(runs, S.scenario_setup(sid)["title"], figs / f"{sid}.png")
        s["step_metrics"][sid] = {m: S.step_metrics(r) for m, r in runs.items()}
        if sid == "S2":
            PL.zoom_h_figure(runs, figs / "S2_h_zoom.png")
        if sid == "S3":
            s["ringdown"] = {m: S.ringdown(r.time, r.values["omega"], 5.0)
                             for m, r in runs.items()}
        print(f"{sid}: done", file=sys.stderr)

    s["efficiency"] = S.efficiency_curves(fmu_path)
    write_rows_csv(out / "F1_efficiency.csv", s["efficiency"])
    PL.efficiency_figure(s["efficiency"], figs / "F1_efficiency.png")
    s["torque_speed"] = {g: S.torque_speed(fmu_path, g_max=g, models=["euler"])
                         for g in (1.0, 0.6)}
    write_rows_csv(out / "claim8_torque_speed.csv",
                   [r for rows in s["torque_speed"].values() for r in rows])
    s["stall"] = S.stall_demo(fmu_path)
    for label, run in s["stall"].items():
        write_rows_csv(out / f"claim8_stall_{label.replace('=', '')}.csv",
                       [dict(time=t, **{k: v[i] for k, v in run.values.items()})
                        for i, t in enumerate(run.time)])
    PL.torque_speed_figure({f"$g_{{max}}$ = {g:g}": rows for g, rows in s["torque_speed"].items()},
                           s["stall"], figs / "claim8_torque_speed_stall.png")
    print("F1, claim 8: done", file=sys.stderr)

    if eigen:
        s["eigen"] = SW.run_all(fmu_path, out)
        if s["eigen"]["status"] == "done":
            PL.eigen_map(s["eigen"]["E1"], "P_star", "power set-point P* (pu)",
                         "E1: eigenvalues vs. power set-point P* (ω* = 1 pu; lumped tanh "
                         "penstock, order 1)", figs / "E1_eig_P.png")
            PL.eigen_map(s["eigen"]["E2"], "omega_star", "speed set-point ω* (pu)",
                         "E2: eigenvalues vs. speed set-point ω* (P* = 0.6 pu; lumped tanh "
                         "penstock, order 1)", figs / "E2_eig_omega.png")
            for m, res in s["eigen"]["E3"].items():
                PL.participation_figure(res, f"E3: participation factors, "
                                        f"{F.TURBINE_LABEL[m]}, P* = 0.6 pu, ω* = 1 pu",
                                        figs / f"E3_pf_{m}.png")
        print(f"E1-E3: {s['eigen']['status']}", file=sys.stderr)
    else:
        s["eigen"] = {"status": "pending", "reason": "eigen analysis skipped (--no-eigen)"}
    R.write(doc, s)
    print(f"report: {doc}", file=sys.stderr)
    return s


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp paper", description=__doc__)
    ap.add_argument("--fmu", default=None, help="default: VSHP.fmu as vshp.fmu_path finds it")
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("paper", help="S1-S3, F1, claim 8, E1-E3 and docs/paper-reproduction.md")
    p.add_argument("--out", default="results/paper")
    p.add_argument("--figures", default="docs/figures")
    p.add_argument("--doc", default="docs/paper-reproduction.md")
    p.add_argument("--no-eigen", action="store_true")
    q = sub.add_parser("linearise", help="A, B, C, D and modes at one operating point")
    q.add_argument("--turbine", default="euler", choices=F.MODELS)
    q.add_argument("--penstock", default="lumped_tanh", choices=["rigid", "lumped_tanh"])
    q.add_argument("--tanh-order", type=int, default=1)
    q.add_argument("--P", type=float, default=0.6)
    q.add_argument("--omega", type=float, default=1.0)
    q.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="any FMU parameter")
    q.add_argument("--fd", action="store_true", help="central finite differences (cross-check)")
    q.add_argument("--out", default="results/linearise")
    a = ap.parse_args(argv)
    a.fmu = a.fmu or str(F.locate_fmu("VSHP"))
    if a.cmd == "paper":
        run_paper(a.fmu, a.out, a.figures, a.doc, eigen=not a.no_eigen)
        return 0
    params = {"turbine_model": F.TURBINES[a.turbine], "penstock_model": F.PENSTOCKS[a.penstock],
              "tanh_order": a.tanh_order}
    for kv in a.set:
        k, v = kv.split("=", 1)
        params[k] = float(v)
    fn = finite_difference_linearise if a.fd else linearise
    try:
        lm = fn(a.fmu, params, (a.P, a.omega))
    except ModelExchangeUnavailable as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    res = lm.modal()
    extra = {"params": params, "operating_point": {"P_g": a.P, "omega_ref": a.omega},
             "method": lm.method, "A": lm.A.tolist(), "B": lm.B.tolist(), "C": lm.C.tolist(),
             "D": lm.D.tolist(), "inputs": lm.input_names, "outputs": lm.output_names}
    write_json(res, out / "linearisation.json", extra)
    write_modes_csv(res, out / "modes.csv")
    for i, lam in enumerate(res.eigenvalues):
        print(f"λ{i + 1:2d} = {lam.real:+.5f} {lam.imag:+.5f}j  f = {res.frequency_hz[i]:.4f} Hz"
              f"  ζ = {res.damping[i]:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
