"""CLI: `vshp grid study|report|study50|report50|pump|pump-report|run` (also
`python -m vshp.grid`; docs/grid-study.md)."""

from __future__ import annotations

import argparse
import json
import pathlib
import sys

from . import batch, master, report, study
from .unit import missing_fmus


def main(argv=None):
    p = argparse.ArgumentParser(prog="vshp grid", description=__doc__)
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("study", help="every run, checks, HELICS; summary, figures and doc")
    s.add_argument("--out", default="results/grid")
    s.add_argument("--figures", default="docs/figures/grid")
    s.add_argument("--doc", default="docs/grid-study.md")
    s.add_argument("--subset", action="store_true",
                   help="the representative subset CI runs instead of the full study")
    s.add_argument("--jobs", type=int, default=None, help="runs at a time (default: cores)")
    s.add_argument("--no-helics", action="store_true")
    s.add_argument("--resume", action="store_true",
                   help="read the runs back from OUT/runs instead of running them again")
    w = sub.add_parser("report", help="summary, figures and doc again from a study's "
                       "trajectories and checks")
    w.add_argument("--out", default="results/grid")
    w.add_argument("--figures", default="docs/figures/grid")
    w.add_argument("--doc", default="docs/grid-study.md")
    n = sub.add_parser("study50", help="the 50 Hz system's study (Nordic 44): runs, "
                       "reserves, best efficiency, sweeps, checks; summary, figures and doc")
    n.add_argument("--out", default="results/grid")
    n.add_argument("--figures", default="docs/figures/grid/nordic44")
    n.add_argument("--doc", default="docs/grid-study-50hz.md")
    n.add_argument("--subset", action="store_true")
    n.add_argument("--jobs", type=int, default=None)
    n2 = sub.add_parser("report50", help="the 50 Hz system's doc again from its results")
    n2.add_argument("--out", default="results/grid")
    n2.add_argument("--figures", default="docs/figures/grid/nordic44")
    n2.add_argument("--doc", default="docs/grid-study-50hz.md")
    pm = sub.add_parser("pump", help="the unit pumping: trips in both systems, reserves "
                        "in the 50 Hz one, against generating and a fixed-speed pump; rows "
                        "into summary.json and reserves.json, sections into both docs")
    pm.add_argument("--out", default="results/grid")
    pm.add_argument("--doc", default="docs/grid-study.md")
    pm.add_argument("--doc50", default="docs/grid-study-50hz.md")
    pm.add_argument("--subset", action="store_true")
    pm.add_argument("--jobs", type=int, default=1,
                    help="runs at a time (default 1: each ANDES run is CPU heavy)")
    pm.add_argument("--resume", action="store_true",
                    help="read the runs and searches already saved in OUT/pumping back")
    pr = sub.add_parser("pump-report", help="the pumping sections and rows again from "
                        "OUT/pumping")
    pr.add_argument("--out", default="results/grid")
    pr.add_argument("--doc", default="docs/grid-study.md")
    pr.add_argument("--doc50", default="docs/grid-study-50hz.md")
    r = sub.add_parser("run", help="one run; its metrics as JSON")
    r.add_argument("--unit", default="vshp", choices=master.UNITS)
    r.add_argument("--turbine-model", type=int, default=1, choices=list(master.TURBINE_MODELS))
    r.add_argument("--support", default="droop",
                   choices=[*master.SUPPORTS, *master.OVERLOADS])
    r.add_argument("--event", default="trip", choices=list(master.EVENTS))
    r.add_argument("--T-a", type=float, default=master.T_A)
    r.add_argument("--p0", type=float, default=master.P0)
    r.add_argument("--t-end", type=float, default=master.T_END)
    args = p.parse_args(argv)

    if args.cmd == "report50":
        from . import report50, study50

        data = study50.load(pathlib.Path(args.out) / study50.SYSTEM)
        report50.write_all(data, args.out, args.doc, args.figures)
        return
    if args.cmd == "report":
        results, h_eff, c, cap = study.load(args.out)
        rows = study.write_summary(args.out, results, h_eff)
        report.write_all(results, rows, c, cap, args.doc, args.figures, args.out)
        return
    if args.cmd == "pump-report":
        from . import pumping, report_pump

        data = pumping.load(pathlib.Path(args.out) / pumping.STUDY)
        pumping.write_results(args.out, data)
        report_pump.write_docs(data, args.doc, args.doc50)
        return
    missing = missing_fmus()
    if missing:
        sys.exit(f"missing {', '.join(map(str, missing))}: run `cargo build --release`")
    if args.cmd == "study50":
        from . import report50, study50

        data = study50.run(not args.subset, args.jobs)
        study50.save(pathlib.Path(args.out) / study50.SYSTEM, data)
        report50.write_all(data, args.out, args.doc, args.figures)
        print(f"50 Hz study: {args.out}/{study50.SYSTEM}, {args.doc}", file=sys.stderr)
        return
    if args.cmd == "pump":
        from . import pumping, report_pump

        where = pathlib.Path(args.out) / pumping.STUDY
        data = pumping.run(not args.subset, args.jobs, where, args.resume)
        pumping.save(where, data)
        pumping.write_results(args.out, data)
        report_pump.write_docs(data, args.doc, args.doc50)
        print(f"pumping: {args.out}/{pumping.STUDY}, {args.doc}, {args.doc50}", file=sys.stderr)
        return
    if args.cmd == "run":
        res = master.run(master.Spec(args.unit, args.turbine_model, args.support, args.event,
                                     T_a=args.T_a, p0=args.p0, t_end=args.t_end))
        print(json.dumps({**res.metrics(), "timing": res.timing}, indent=1))
        return
    results, h_eff, c, cap = study.run_study(not args.subset, args.jobs,
                                             helics=not args.no_helics,
                                             runs_dir=pathlib.Path(args.out) / "runs",
                                             resume=args.resume)
    c["jobs"] = args.jobs or batch.default_jobs()
    study.write(args.out, results, h_eff, c, cap)
    report.write_all(results, study.summary(results, h_eff), c, cap, args.doc, args.figures,
                     args.out)
    print(f"grid study: {args.out}/summary.json, {args.doc}", file=sys.stderr)


if __name__ == "__main__":
    main()
