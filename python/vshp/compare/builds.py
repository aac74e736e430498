"""What vshp.compare.plant (VSHP) and vshp.compare.converter
(Generator) share: one Co-Simulation run of an FMU build recording outputs, and the
outputs two builds have in common."""

import argparse

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def builds_from_command_line(prog, description, argv=None):
    """The OLD and NEW FMU paths of the command line, as `builds` returns them."""
    ap = argparse.ArgumentParser(prog=prog, description=description)
    ap.add_argument("old")
    ap.add_argument("new")
    a = ap.parse_args(argv)
    return builds((a.old, a.new))


def builds(paths):
    """(model descriptions, unzip directories, sorted common output names)."""
    mds = [read_model_description(p) for p in paths]
    dirs = [extract(p) for p in paths]
    outs = [{v.name for v in md.modelVariables if v.causality == "output"} for md in mds]
    return mds, dirs, sorted(set.intersection(*outs))


def simulate(unzipdir, md, names, dt, t_end, ints=None, reals=None, events=(),
             tolerance=None):
    """`names` at every communication point. `ints`/`reals` are set in
    initialization mode; `events` are (step index, "set" | "rate", variable, value):
    fmi2SetReal or an input derivative, before that step."""
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="cmp")
    s.instantiate()
    s.setupExperiment(tolerance=tolerance, startTime=0.0)
    s.enterInitializationMode()
    if ints:
        s.setInteger([vr[k] for k in ints], list(ints.values()))
    if reals:
        s.setReal([vr[k] for k in reals], list(reals.values()))
    s.exitInitializationMode()
    vrs = [vr[n] for n in names]
    rows = [s.getReal(vrs)]
    for k in range(round(t_end / dt)):
        for k_event, kind, name, value in events:
            if k_event == k:
                if kind == "set":
                    s.setReal([vr[name]], [value])
                else:
                    s.setRealInputDerivatives([vr[name]], [1], [value])
        s.doStep(k * dt, dt)
        rows.append(s.getReal(vrs))
    s.terminate()
    s.freeInstance()
    return np.array(rows)
