"""Internal steps an FMU takes in scenario S2 (P_g 0.9 -> 0.3 at 5 s, 300 s,
10 ms communication steps, defaults), counted from outside, so that any
build of this FMU can be compared (docs/performance.md): the travelling
wave's history in the saved FMU state holds WAVE_SAMPLES_PER_STEP = 4
samples per internal step (src/plant/system/wave_history.rs), so the samples newer than
the previous communication point, over 4, are the steps taken since. (A
sample is added at the load step and samples closer than 1e-4*T_e are
skipped: the count is exact to those few.)

    vshp bench-steps target/fmu/VSHP.fmu [other.fmu ...]
"""
import argparse
import shutil
import struct

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

SAMPLES_PER_STEP = 4
DT, STOP, STEP_AT = 0.01, 300.0, 5.0


def s2_steps(fmu):
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = extract(fmu)
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="steps")
    try:
        s.instantiate()
        s.setupExperiment(tolerance=1e-6, startTime=0.0, stopTime=STOP)
        s.enterInitializationMode()
        s.setReal([vr["P_g"]], [0.9])
        s.exitInitializationMode()
        # The model's part of the state starts with its values in table
        # order: the five structural integers and max_step, as f64.
        first = [float(x) for x in s.getInteger([0, 1, 2, 3, 4])] + list(s.getReal([vr["max_step"]]))
        pattern = b"".join(struct.pack("<d", x) for x in first)
        n_values = len(md.modelVariables)

        def samples_after(t_prev):
            state = s.getFMUstate()
            b = bytes(s.serializeFMUstate(state))
            s.freeFMUstate(state)
            # values, tolerance, start time, interface flag, plant flag, t,
            # h_next, then the states (count, values) and the wave history
            # (count, then (t, W+, W-) per sample).
            i = b.find(pattern) + 8 * (n_values + 2) + 8 * 4
            i += 8 + 8 * struct.unpack_from("<Q", b, i)[0]
            k = struct.unpack_from("<Q", b, i)[0]
            times = np.frombuffer(b, dtype="<f8", count=3 * k, offset=i + 8)[0::3]
            return int((times > t_prev).sum())

        samples, t = 0, 0.0
        for k in range(round(STOP / DT)):
            if abs(k * DT - STEP_AT) < 1e-9:
                s.setReal([vr["P_g"]], [0.3])
            s.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
            samples += samples_after(t)
            t = (k + 1) * DT
        s.terminate()
    finally:
        s.freeInstance()
        shutil.rmtree(unzipdir, ignore_errors=True)
    return round(samples / SAMPLES_PER_STEP)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp bench-steps", description=__doc__.splitlines()[0])
    ap.add_argument("fmus", nargs="+")
    for f in ap.parse_args(argv).fmus:
        print(f"{f}: {s2_steps(f)} internal steps in S2")


if __name__ == "__main__":
    main()
