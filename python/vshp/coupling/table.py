"""Coupling error of the external shaft + Python inertia against the
monolithic (internal shaft) run of S1, as the Markdown table of
docs/coupling.md. Usage: vshp coupling-table [--t-end 300]"""

import argparse
import time

from . import common as cc


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp coupling-table", description=__doc__)
    ap.add_argument("--t-end", type=float, default=300.0)
    args = ap.parse_args(argv)
    ref = cc.monolithic(0.01, args.t_end)
    print("| step | derivatives | max abs error omega (pu) | max abs error P_m (pu) | wall time (s) |")
    print("|---|---|---|---|---|")
    for dt in (0.01, 0.05, 0.2):
        for derivatives in (False, True):
            t0 = time.perf_counter()
            rows = cc.coupled(dt, args.t_end, derivatives)
            wall = time.perf_counter() - t0
            e_w, e_p = cc.max_error(rows, ref, 0.01)
            print(f"| {dt * 1000:.0f} ms | {'yes' if derivatives else 'no'} | {e_w:.2e} | {e_p:.2e} | {wall:.2f} |")


if __name__ == "__main__":
    main()
