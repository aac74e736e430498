"""Writes the hand-made seeds of the fuzz corpora (fuzz/corpus/<target>/seed-*).

deserialize_state: real serialized FMU states of every turbine and penstock
model and of pump mode, before initialisation and after stepping, through FMPy; the first byte
(5) tells the target to put in the build's GUID and recompute the checksum.
call_sequence and values: byte programs that reach stepping quickly.
Run (in a source checkout): vshp fuzz-seeds target/fmu/VSHP.fmu
"""

import argparse

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from .. import SOURCE_ROOT, fmu_path

CORPUS = SOURCE_ROOT / "fuzz" / "corpus" if SOURCE_ROOT is not None else None


def write(target, name, data):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / f"seed-{name}").write_bytes(bytes(data))


def swap_first_waves(data, n_vars):
    """The state with its first two wave-history samples swapped (times no
    longer increasing): a fuzzing find (docs/robustness.md), kept as a regression seed."""
    u32 = lambda i: int.from_bytes(data[i:i + 4], "little")
    u64 = lambda i: int.from_bytes(data[i:i + 8], "little")
    model = 16 + u32(12) + 1 + 8 + 1 + 8 + 8
    i = model + 8 * (n_vars + 2) + 8 * 3
    i += 8 + 8 * u64(i)
    a, b = i + 8, i + 8 + 24
    d = bytearray(data)
    d[a:a + 24], d[b:b + 24] = data[b:b + 24], data[a:a + 24]
    return bytes(d)


def states(fmu):
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(fmu)
    # Every turbine model generating (P_g 0.7, then 0.4), and pump mode
    # (operating_mode 2, which ignores the turbine model; P_g -0.9, then -0.85).
    runs = [(1, turbine, f"t{turbine}", (0.7, 0.4)) for turbine in (1, 2, 3, 4)]
    runs.append((2, 1, "pump-", (-0.9, -0.85)))
    for mode, turbine, name, (P_start, P_next) in runs:
        for penstock in (1, 2, 3):
            s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                          modelIdentifier=md.coSimulation.modelIdentifier, instanceName="seed")
            s.instantiate()
            s.setInteger([vr["operating_mode"], vr["turbine_model"], vr["penstock_model"],
                          vr["tanh_order"]], [mode, turbine, penstock, 2])
            st = s.getFMUstate()
            write("deserialize_state", f"{name}p{penstock}-setup", b"\x05" + s.serializeFMUstate(st))
            s.freeFMUstate(st)
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            s.setReal([vr["P_g"]], [P_start])
            s.exitInitializationMode()
            t = 0.0
            for _ in range(10):
                s.doStep(t, 0.05)
                t += 0.05
            s.setReal([vr["P_g"]], [P_next])
            s.doStep(t, 0.05)
            st = s.getFMUstate()
            data = s.serializeFMUstate(st)
            write("deserialize_state", f"{name}p{penstock}-step", b"\x05" + data)
            if penstock == 2:
                write("deserialize_state", f"{name}p2-regress-unsorted-waves",
                      b"\x05" + swap_first_waves(data, len(md.modelVariables)))
            s.freeFMUstate(st)
            s.terminate()
            s.freeInstance()
    # The best-efficiency reference mid-ramp at a lower head (docs/model.md §12).
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="seed")
    s.instantiate()
    s.setInteger([vr["speed_reference"]], [2])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([vr["P_g"], vr["h_0"]], [0.5, 0.8])
    s.exitInitializationMode()
    s.setReal([vr["P_g"]], [0.7])
    s.doStep(0.0, 0.5)
    st = s.getFMUstate()
    write("deserialize_state", "best-efficiency-ramp", b"\x05" + s.serializeFMUstate(st))
    s.freeFMUstate(st)
    s.terminate()
    s.freeInstance()


def programs():
    # call_sequence: op byte % 32, then the instance index byte, n byte, args.
    # 31 = set up + initialise; 13 = DoStep (index, n, time choice, h choice, flag).
    happy = [31, 0, 0] + [13, 0, 0, 1, 9, 1] * 8
    write("call_sequence", "happy", happy)
    write("call_sequence", "state", happy + [15, 0, 0, 0, 1] + [13, 0, 0, 1, 9, 1] * 3
          + [18, 0, 0, 1, 0, 1, 3, 1] + [20, 0, 0, 4, 0, 1] + [16, 0, 0, 1, 0])
    write("call_sequence", "setget", [31, 0, 0, 9, 0, 2, 44, 9, 44, 9, 7, 0, 4, 46, 47, 48, 49, 1, 1])
    write("call_sequence", "two", [0, 11, 1] + happy + [31, 1, 0] + [13, 1, 0, 1, 9, 1] * 4)
    # values: logging flag, tolerance choice, number of settings, (var, kind, value)...
    write("values", "default", [0, 0, 0] + [0, 1, 3] * 20)
    write("values", "p_g", [0, 0, 1, 44, 12, 200, 230] + [0, 1, 3] * 20)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp fuzz-seeds", description=__doc__.splitlines()[0])
    ap.add_argument("fmu", nargs="?", help="default: vshp.fmu_path(\"VSHP\")")
    a = ap.parse_args(argv)
    if SOURCE_ROOT is None:
        ap.error("the corpora are a source checkout's fuzz/corpus/: run it there")
    states(a.fmu or str(fmu_path("VSHP")))
    programs()
    for d in sorted(CORPUS.iterdir()):
        print(d.name, len(list(d.iterdir())), "files", sum(f.stat().st_size for f in d.iterdir()), "bytes")


if __name__ == "__main__":
    main()
