"""The program that scripts/valgrind_fmpy.sh runs (`python -m vshp.tools.valgrind_fmpy FMU`) under valgrind memcheck:
FMPy drives the release VSHP.so through a short simulation (5 s with
simulate_fmu) and through the low-level API: stepping with input changes,
FMU states (get, set, serialize, deserialize, free), refused calls (their log
messages go through FMPy's variadic logger proxy), a Discard, reset,
terminate and free."""

import sys

from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

fmu = sys.argv[1]
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
outs = [v.valueReference for v in md.modelVariables if v.causality == "output"]

result = simulate_fmu(fmu, stop_time=5.0, output_interval=0.01, start_values={"P_g": 0.7})
print("simulate_fmu:", len(result), "rows")

unzip = extract(fmu)
calls = 0


def refused(f, *args):
    global calls
    calls += 1
    try:
        f(*args)
    except FMICallException:
        return
    raise SystemExit(f"{f.__name__}{args} was not refused")


for turbine in (1, 2, 3, 4):
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=f"vg{turbine}")
    s.instantiate(loggingOn=True)
    s.setDebugLogging(True, ["logAll"])
    s.setInteger([vr["turbine_model"], vr["penstock_model"]], [turbine, 1 + turbine % 3])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([vr["P_g"]], [0.6])
    s.exitInitializationMode()
    t = 0.0
    for k in range(100):
        if k == 20:
            s.setReal([vr["P_g"]], [0.8])
        s.doStep(t, 0.01)
        t += 0.01
        s.getReal(outs)
    state = s.getFMUstate()
    data = s.serializeFMUstate(state)
    again = s.deSerializeFMUstate(data)
    s.setFMUstate(again)
    s.freeFMUstate(again)
    refused(s.setReal, [vr["P_g"]], [float("nan")])
    refused(s.deSerializeFMUstate, data[:-3])
    s.setFMUstate(state)
    refused(s.getReal, [99999])
    s.setFMUstate(state)
    s.freeFMUstate(state)
    if turbine == 1:
        # A stall: P_g far above what the turbine gives; a Discard.
        s.setReal([vr["P_g"]], [1.9])
        try:
            for _ in range(60):
                s.doStep(t, 1.0)
                t += 1.0
        except FMICallException as e:
            print("Discard:", e.status, s.getBooleanStatus(3), s.getRealStatus(2))
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.1)
    s.terminate()
    s.freeInstance()
print("low-level API: 4 instances, refused calls:", calls)
