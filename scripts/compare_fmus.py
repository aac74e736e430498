"""Bit-for-bit comparison of two builds of VSHP.fmu at their common interface:
every turbine and penstock model, a P_g step and an omega_ref step with the
internal shaft and an omega_shaft step with the external one, every common output at every communication point, the default values of every
other variable. Prints the largest difference; exits 1 if any is not 0.

    .venv/bin/python scripts/compare_fmus.py OLD.fmu NEW.fmu
"""

import argparse
import sys

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

DT, T_END = 0.01, 60.0


def run(path, unzipdir, md, names, turbine, penstock, event):
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="cmp")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    shaft = 2 if event[0] == "omega_shaft" else 1
    s.setInteger([vr["turbine_model"], vr["penstock_model"], vr["shaft_model"]],
                 [turbine, penstock, shaft])
    s.exitInitializationMode()
    vrs = [vr[n] for n in names]
    rows = [s.getReal(vrs)]
    for k in range(round(T_END / DT)):
        if k == 500:
            s.setReal([vr[event[0]]], [event[1]])
        s.doStep(k * DT, DT)
        rows.append(s.getReal(vrs))
    s.terminate()
    s.freeInstance()
    return np.array(rows)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("old")
    ap.add_argument("new")
    a = ap.parse_args()
    mds = [read_model_description(p) for p in (a.old, a.new)]
    dirs = [extract(p) for p in (a.old, a.new)]
    outs = [{v.name for v in md.modelVariables if v.causality == "output"} for md in mds]
    names = sorted(outs[0] & outs[1])
    starts = [{v.name: v.start for v in md.modelVariables} for md in mds]
    changed = [n for n in starts[0] if n in starts[1] and starts[0][n] != starts[1][n]]
    worst = 0.0
    for turbine in (1, 2, 3, 4):
        for penstock in (1, 2, 3):
            for event in (("P_g", 0.9), ("omega_ref", 0.95), ("omega_shaft", 0.99)):
                y = [run(p, d, md, names, turbine, penstock, event)
                     for p, d, md in zip((a.old, a.new), dirs, mds)]
                diff = np.abs(y[0] - y[1]).max()
                worst = max(worst, diff)
                print(f"turbine {turbine} penstock {penstock} {event[0]} step: "
                      f"max |difference| = {diff:.3g} over {len(names)} outputs x {len(y[0])} points")
    print(f"start values that differ: {changed or 'none'}")
    print(f"largest difference: {worst}")
    sys.exit(0 if worst == 0.0 and not changed else 1)


if __name__ == "__main__":
    main()
