"""VSHP.fmu + Generator.fmu as an SSP system simulated by FMPy.

Builds target/ssp/VSHP_Generator.ssp (vshp.work_dir()) from the
SystemStructure.ssd next to this module and the two FMUs (vshp.fmu_path), and runs S1 (P* 0.5 -> 0.9 at 5 s) with every parameter given
through a ParameterSet named `component.variable`.

Usage: vshp ssp [--stop-time 60] [--step 0.01]
"""

import argparse
import pathlib
import zipfile

from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet

from .. import fmu_path, work_dir

SSD = pathlib.Path(__file__).resolve().parent / "SystemStructure.ssd"
SSP = work_dir() / "ssp" / "VSHP_Generator.ssp"

# S1 on the plant side; the load step comes from the generator's set-point.
PARAMETERS = {
    "vshp.turbine_model": 1,     # Euler
    "vshp.penstock_model": 2,    # travelling wave
    "vshp.shaft_model": 1,       # internal: the inertia is in VSHP
    "vshp.T_d": 0.05,
    "vshp.P_g": 0.5,             # operating point for the equilibrium start
    "generator.P_ref": 0.5,
    "generator.P_step": 0.4,
    "generator.t_step": 5.0,
    "generator.T_p": 0.1,
    "generator.omega_trip": 0.0,  # speed guard off: S1's plain load step
    "generator.P_rate": 1e6,      # ramp limit off
}


def build_ssp(path=SSP):
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(SSD, "SystemStructure.ssd")
        for fmu in ("VSHP", "Generator"):
            z.write(fmu_path(fmu), f"resources/{fmu}.fmu")
    return path


def run(stop_time=60.0, step=0.01, parameters=None):
    ssp = build_ssp()
    values = dict(PARAMETERS, **(parameters or {}))
    pset = ParameterSet(parameters=[Parameter(name=k, value=v) for k, v in values.items()])
    return simulate_ssp(str(ssp), stop_time=stop_time, step_size=step, parameter_set=pset)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp ssp", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stop-time", type=float, default=60.0)
    ap.add_argument("--step", type=float, default=0.01)
    args = ap.parse_args(argv)
    r = run(args.stop_time, args.step)
    for row in r[:: max(1, round(5.0 / args.step))]:
        print(f"t = {row['time']:6.2f} s  omega = {row['vshp.omega']:.5f}  "
              f"P_m = {row['vshp.P_m']:.4f}  P_g = {row['generator.P_g']:.4f}")


if __name__ == "__main__":
    main()
