"""The travelling wave's error against a converged run (docs/model.md §15.1):
S1-like (Euler + travelling wave, P_g 0.9 -> 0.5 at 5 s, 100 s, 0.1 s
communication steps), largest difference over omega, P_m, g, q and h from
the run at max_step 0.5 ms and tolerance 1e-13 of the reference FMU, per
max_step and tolerance, for each FMU given.

    vshp wave-accuracy --ref target/fmu/VSHP.fmu target/fmu/VSHP.fmu [baseline.fmu]
"""
import argparse

import numpy as np

from ..reference import PENSTOCKS, TURBINES, simulate

NAMES = ["omega", "P_m", "g", "q", "h"]
WAVE = dict(turbine_model=TURBINES["euler"], penstock_model=PENSTOCKS["travelling_wave"])
MAX_STEPS = [0.005, 0.01, 0.02, 0.1]
TOLS = [1e-6, 1e-8, 1e-10, 1e-12]


def run(fmu, max_step, tol):
    return simulate(fmu, NAMES, 100.0, 0.1, params=dict(WAVE, max_step=max_step),
                    inputs=dict(P_g=0.9, omega_ref=1.0), events={50: dict(P_g=0.5)}, tolerance=tol)[1]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp wave-accuracy", description=__doc__.splitlines()[0])
    ap.add_argument("--ref", required=True, help="FMU of the converged run")
    ap.add_argument("fmus", nargs="+")
    a = ap.parse_args(argv)
    ref = run(a.ref, 5e-4, 1e-13)
    for fmu in a.fmus:
        print(f"\n{fmu}\n| max_step | " + " | ".join(f"tol {t:.0e}" for t in TOLS) + " |")
        print("|---" * (len(TOLS) + 1) + "|")
        for ms in MAX_STEPS:
            errs = []
            for tol in TOLS:
                r = run(fmu, ms, tol)
                errs.append(max(float(np.abs(r[k] - ref[k]).max()) for k in NAMES))
            print(f"| {ms * 1e3:g} ms | " + " | ".join(f"{e:.1e}" for e in errs) + " |", flush=True)


if __name__ == "__main__":
    main()
