"""HELICS federate of the generators: one Generator.fmu instance (FMPy FMU2Slave) per
plant it serves. For plant i it publishes `gen<i>/P_g` and subscribes to
`plant<i>/omega`. Set-up as python/vshp/coupling/common.py `fmu_pair` (PAIR_GENERATOR:
P* 0.5 -> 0.9 at 5 s, T_p = 0.1 s). Timing: vshp.coupling.helics_common.

    python -m vshp.coupling.helics_generator --broker-port 23404 --first 0 --count 1 --out gen.json
"""

import time

_T0 = time.time()

import argparse  # noqa: E402

from .. import fmu_path  # noqa: E402
from . import helics_common as hc  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    hc.add_common_args(p)
    p.add_argument("--first", type=int, default=0, help="first plant served")
    p.add_argument("--count", type=int, default=1, help="number of plants served")
    p.add_argument("--name", default=None, help="federate name (default gen<first>)")
    p.add_argument("--fmu", default=None, help="default: vshp.fmu_path(\"Generator\")")
    args = p.parse_args(argv)
    args.fmu = args.fmu or str(fmu_path("Generator"))

    import helics as h
    from . import common as cc

    clock = hc.Clock()
    clock.marks["process_start"] = _T0
    dt = args.dt
    n_steps = round(args.t_end / dt)
    plants = list(range(args.first, args.first + args.count))
    name = args.name or f"gen{args.first}"

    gens, fed = [], None
    try:
        for i in plants:
            gens.append(cc.Plant(args.fmu, f"generator{i}", cc.PAIR_GENERATOR, tolerance=None))
        clock.mark("fmu_ready")
        fed = hc.make_federate(name, args, dt / 2)
        pubs = [h.helicsFederateRegisterGlobalPublication(
            fed, f"gen{i}/P_g", h.HELICS_DATA_TYPE_DOUBLE, "pu") for i in plants]
        subs = [h.helicsFederateRegisterSubscription(fed, f"plant{i}/omega", "pu")
                for i in plants]

        h.helicsFederateEnterInitializingMode(fed)
        clock.mark("initializing")
        P_g = [g.get("P_g")[0] for g in gens]
        for pub, v in zip(pubs, P_g):
            h.helicsPublicationPublishDouble(pub, v)
        h.helicsFederateEnterExecutingMode(fed)
        clock.mark("executing")

        rows = [[(0.0, v, None)] for v in P_g]
        for k in range(n_steps):
            t = k * dt
            if k > 0:
                hc.request(fed, t, name)
            for j, (g, sub) in enumerate(zip(gens, subs)):
                if not h.helicsInputIsUpdated(sub):
                    raise RuntimeError(f"{name}: no new omega of plant {plants[j]} at t = {t}")
                omega = h.helicsInputGetDouble(sub)
                rows[j][-1] = (*rows[j][-1][:2], omega)
                g.set("omega", omega)
                g.step(dt)
                rows[j].append(((k + 1) * dt, g.get("P_g")[0], None))
            hc.request(fed, t + dt / 2, name)
            for pub, r in zip(pubs, rows):
                h.helicsPublicationPublishDouble(pub, r[-1][1])
        clock.mark("done")
    finally:
        if fed is not None:
            hc.close_federate(fed)
        for g in gens:
            g.close()
    clock.mark("closed")
    hc.write_result(args.out, {"federate": name, "dt": dt, "steps": n_steps,
                               "plants": plants, "columns": ["t", "P_g", "omega_in"],
                               "rows": rows, "clock": clock.marks})


if __name__ == "__main__":
    main()
