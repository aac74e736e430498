"""HELICS federate of one hydro plant: VSHP.fmu (internal shaft) through FMPy's
FMU2Slave. Publishes `plant<i>/omega` and `plant<i>/P_m`, subscribes to `gen<i>/P_g`.
Scenario S1 set-up as vshp.coupling.common `fmu_pair` (PAIR_VSHP).
Timing: vshp.coupling.helics_common.

    python -m vshp.coupling.helics_hydro --broker-port 23404 --index 0 --out plant0.json
"""

import time

_T0 = time.time()

import argparse  # noqa: E402

from .. import fmu_path  # noqa: E402
from . import helics_common as hc  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    hc.add_common_args(p)
    p.add_argument("--index", type=int, default=0, help="plant number i (keys plant<i>/...)")
    p.add_argument("--fmu", default=None, help="default: vshp.fmu_path(\"VSHP\")")
    args = p.parse_args(argv)
    args.fmu = args.fmu or str(fmu_path("VSHP"))

    import helics as h
    from . import common as cc

    clock = hc.Clock()
    clock.marks["process_start"] = _T0
    i, dt = args.index, args.dt
    n_steps = round(args.t_end / dt)

    # tolerance=None: as fmu_pair (no tolerance defined in setupExperiment).
    plant = cc.Plant(args.fmu, f"vshp{i}", cc.PAIR_VSHP, tolerance=None)
    fed = None
    try:
        clock.mark("fmu_ready")
        fed = hc.make_federate(f"hydro{i}", args, dt / 2)
        pub_omega = h.helicsFederateRegisterGlobalPublication(
            fed, f"plant{i}/omega", h.HELICS_DATA_TYPE_DOUBLE, "pu")
        pub_pm = h.helicsFederateRegisterGlobalPublication(
            fed, f"plant{i}/P_m", h.HELICS_DATA_TYPE_DOUBLE, "pu")
        sub_pg = h.helicsFederateRegisterSubscription(fed, f"gen{i}/P_g", "pu")

        h.helicsFederateEnterInitializingMode(fed)
        clock.mark("initializing")
        omega, P_m = plant.get("omega", "P_m")
        h.helicsPublicationPublishDouble(pub_omega, omega)
        h.helicsPublicationPublishDouble(pub_pm, P_m)
        h.helicsFederateEnterExecutingMode(fed)
        clock.mark("executing")

        rows = [(0.0, omega, P_m, None)]
        for k in range(n_steps):
            t = k * dt
            if k > 0:
                hc.request(fed, t, f"hydro{i}")
            if not h.helicsInputIsUpdated(sub_pg):
                raise RuntimeError(f"hydro{i}: no new P_g at t = {t}")
            P_g = h.helicsInputGetDouble(sub_pg)
            rows[-1] = (*rows[-1][:3], P_g)  # the input held over this step
            plant.set("P_g", P_g)
            plant.step(dt)
            omega, P_m = plant.get("omega", "P_m")
            rows.append(((k + 1) * dt, omega, P_m, None))
            hc.request(fed, t + dt / 2, f"hydro{i}")
            h.helicsPublicationPublishDouble(pub_omega, omega)
            h.helicsPublicationPublishDouble(pub_pm, P_m)
        clock.mark("done")
    finally:
        if fed is not None:
            hc.close_federate(fed)
        plant.close()
    clock.mark("closed")
    hc.write_result(args.out, {"federate": f"hydro{i}", "dt": dt, "steps": n_steps,
                               "columns": ["t", "omega", "P_m", "P_g_in"],
                               "rows": rows, "clock": clock.marks})


if __name__ == "__main__":
    main()
