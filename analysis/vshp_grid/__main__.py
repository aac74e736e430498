"""CLI: `PYTHONPATH=analysis python -m vshp_grid study|run` (docs/grid-study.md)."""

from __future__ import annotations

import argparse
import json
import sys

from . import batch, master, report, study
from .unit import missing_fmus


def main(argv=None):
    p = argparse.ArgumentParser(prog="vshp_grid", description=__doc__)
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("study", help="every model x case, checks, HELICS; summary and doc")
    s.add_argument("--out", default="results/grid")
    s.add_argument("--figures", default="docs/figures/grid")
    s.add_argument("--doc", default="docs/grid-study.md")
    s.add_argument("--t-end", type=float, default=master.T_END)
    s.add_argument("--jobs", type=int, default=None, help="runs at a time (default: cores)")
    s.add_argument("--no-helics", action="store_true")
    w = sub.add_parser("report", help="figures and doc again from a study's results")
    w.add_argument("--out", default="results/grid")
    w.add_argument("--figures", default="docs/figures/grid")
    w.add_argument("--doc", default="docs/grid-study.md")
    r = sub.add_parser("run", help="one run; its metrics as JSON")
    r.add_argument("--turbine-model", type=int, default=1, choices=list(master.TURBINE_MODELS))
    r.add_argument("--case", default="droop", choices=list(master.CASES))
    r.add_argument("--t-end", type=float, default=master.T_END)
    args = p.parse_args(argv)

    if args.cmd == "report":
        results, c = study.load(args.out)
        report.write_all(results, study.summary(results), c, args.doc, args.figures)
        return
    missing = missing_fmus()
    if missing:
        sys.exit(f"missing {', '.join(map(str, missing))}: run `cargo build --release`")
    if args.cmd == "run":
        res = master.run(args.turbine_model, args.case, args.t_end)
        print(json.dumps({**res.metrics(), "timing": res.timing}, indent=1))
        return
    results, c = study.run_study(args.t_end, args.jobs, helics=not args.no_helics)
    c["jobs"] = min(args.jobs or batch.default_jobs(), len(results))
    study.write(args.out, results, c)
    report.write_all(results, study.summary(results), c, args.doc, args.figures)
    print(f"grid study: {args.out}/summary.json, {args.doc}", file=sys.stderr)


if __name__ == "__main__":
    main()
