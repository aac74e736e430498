"""Scenario S2 through FMPy (the host's share of the cost): simulate_fmu, and
a hand-written FMU2Slave loop that does what the Rust host does (one
fmi2DoStep of 10 ms and a GetReal of omega, P_m, g per step).

    vshp bench-fmpy --fmu target/fmu/VSHP.fmu
"""
import argparse
import shutil
import time

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from .. import fmu_path

DT, STEPS, STEP_AT = 0.01, 30_000, 500


def s2_input():
    return np.array([(0.0, 0.9), (5.0, 0.9), (5.0, 0.3), (300.0, 0.3)],
                    dtype=[("time", np.float64), ("P_g", np.float64)])


def simulate(fmu):
    start = time.perf_counter()
    res = simulate_fmu(fmu, stop_time=300.0, output_interval=DT, input=s2_input(),
                       start_values={"P_g": 0.9}, output=["omega", "P_m", "g"])
    return time.perf_counter() - start, res


def slave_loop(fmu):
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = extract(fmu)
    try:
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
        s.instantiate()
        s.setupExperiment(tolerance=1e-6, startTime=0.0, stopTime=300.0)
        s.enterInitializationMode()
        s.setReal([vr["P_g"]], [0.9])
        s.exitInitializationMode()
        outs = [vr["omega"], vr["P_m"], vr["g"]]
        t = 0.0
        start = time.perf_counter()
        for k in range(STEPS):
            if k == STEP_AT:
                s.setReal([vr["P_g"]], [0.3])
            s.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
            t = (k + 1) * DT
            o = s.getReal(outs)
        wall = time.perf_counter() - start
        bare_start = time.perf_counter()
        # bare doStep cost: 5000 more steps past 300 s (no stop time issue:
        # a second instance without stop time)
        s.terminate()
        s.freeInstance()
        s2 = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                       modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bare")
        s2.instantiate()
        s2.setupExperiment(tolerance=1e-6, startTime=0.0)
        s2.enterInitializationMode()
        s2.setReal([vr["P_g"]], [0.9])
        s2.exitInitializationMode()
        t = 0.0
        bare_start = time.perf_counter()
        for k in range(6500):
            if k == STEP_AT:
                s2.setReal([vr["P_g"]], [0.3])
            s2.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
            t = (k + 1) * DT
        bare = (time.perf_counter() - bare_start) / 6500
        s2.terminate()
        s2.freeInstance()
        return wall, o, bare
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp bench-fmpy", description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=None, help="default: vshp.fmu_path(\"VSHP\")")
    a = ap.parse_args(argv)
    a.fmu = a.fmu or str(fmu_path("VSHP"))
    w, res = simulate(a.fmu)
    print(f"simulate_fmu S2: {w:.3f} s ({w / STEPS * 1e6:.2f} us/step), final P_m {res['P_m'][-1]:.6f}")
    w, o, bare = slave_loop(a.fmu)
    print(f"FMU2Slave loop S2: {w:.3f} s ({w / STEPS * 1e6:.2f} us/step), bare doStep {bare * 1e6:.2f} us, final {o}")


if __name__ == "__main__":
    main()
