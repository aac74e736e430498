"""The grid study as a HELICS federation: ANDES as the grid federate, the unit (the
converter FMU and VSHP.fmu) as a unit federate, a broker, each its own process on
127.0.0.1 (docs/grid-study.md, HELICS). For the variable speed unit (`vshp`).

Keys: the grid publishes `grid/f_bus8` and `grid/P_inj` (pu); the unit publishes
`unit0/P_e` (its power command, pu of S_h) and `unit0/stopped` (1 once it stalled).

Timing reproduces the single-process master (vshp.grid.master) call for call. Both
federates are uninterruptible with a period of dt/2:

- the unit, granted t_k, first steps VSHP t_k-1 -> t_k on the injection's line to
  P_inj(t_k), then reads f(t_k), steps the converter and publishes P_e(t_k+1);
- the grid, granted t_k + dt/2, reads that P_e, steps ANDES to t_k+1, and publishes
  f(t_k+1) and P_inj(t_k+1), which the unit reads when it is granted t_k+1.

f(0) and P_inj(0) are published in initializing mode; at the end the unit is granted
t_n once more for VSHP's last step. So each side sees exactly the values the master
hands it, whichever process runs first. After a stall the grid runs on with the
unit's power at zero, as in the master.

    python -m vshp.grid.federation compare
"""

from __future__ import annotations

import argparse
import json
import pathlib
import shutil
import sys
import tempfile
import time
from dataclasses import asdict

import numpy as np

from ..coupling import helics_common as hc
from ..coupling import helics_run
from . import master
from .grid import Converter, Grid
from .unit import CONVERTER_OUTPUTS, PLANT_OUTPUTS, Stop, Unit

KEY_F, KEY_P_INJ = "grid/f_bus8", "grid/P_inj"
NAMES = CONVERTER_OUTPUTS + PLANT_OUTPUTS


def _keys(i):
    return f"unit{i}/P_e", f"unit{i}/stopped"


def _spec(args) -> master.Spec:
    d = json.loads(args.spec)
    d["plant"] = tuple(tuple(p) for p in d["plant"])
    return master.Spec(**d)


def grid_federate(args):
    import helics as h

    clock = hc.Clock()
    spec = _spec(args)
    dt, n = spec.dt, round(spec.t_end / spec.dt)
    grid = Grid(Converter(), spec.p0, spec.event_obj(), dt)
    fed = hc.make_federate("grid", args, dt / 2)
    try:
        pubs = [h.helicsFederateRegisterGlobalPublication(fed, key, h.HELICS_DATA_TYPE_DOUBLE,
                                                          "pu") for key in (KEY_F, KEY_P_INJ)]
        key_p, key_stop = _keys(0)
        sub_p = h.helicsFederateRegisterSubscription(fed, key_p, "pu")
        sub_stop = h.helicsFederateRegisterSubscription(fed, key_stop, "")

        def publish():
            for pub, v in zip(pubs, (grid.unit_frequency(), grid.unit_power())):
                h.helicsPublicationPublishDouble(pub, v)

        h.helicsFederateEnterInitializingMode(fed)
        publish()
        h.helicsFederateEnterExecutingMode(fed)
        clock.mark("executing")
        rows = [[0.0, *grid.sample()]]
        stopped = False
        for k in range(n):
            t = k * dt
            hc.request(fed, t + dt / 2, "grid")
            if not stopped and h.helicsInputIsUpdated(sub_stop) and \
                    h.helicsInputGetDouble(sub_stop) > 0:
                # The unit tripped: its power is zero from here on, the grid runs on.
                stopped = True
                grid.set_unit_power(0.0)
            if not stopped:
                if not h.helicsInputIsUpdated(sub_p):
                    raise RuntimeError(f"grid: no new P_e at t = {t}")
                grid.set_unit_power(h.helicsInputGetDouble(sub_p))
            grid.step((k + 1) * dt)
            rows.append([(k + 1) * dt, *grid.sample()])
            publish()
        clock.mark("done")
    finally:
        hc.close_federate(fed)
    hc.write_result(args.out, {"rows": rows, "clock": clock.marks})


def unit_federate(args):
    import helics as h

    clock = hc.Clock()
    spec = _spec(args)
    cfg = master.unit_config(spec)
    dt, n = spec.dt, round(spec.t_end / spec.dt)
    fed = hc.make_federate("unit0", args, dt / 2)
    unit = None
    try:
        sub_f = h.helicsFederateRegisterSubscription(fed, KEY_F, "pu")
        sub_p_inj = h.helicsFederateRegisterSubscription(fed, KEY_P_INJ, "pu")
        key_p, key_stop = _keys(0)
        pub_p = h.helicsFederateRegisterGlobalPublication(fed, key_p,
                                                          h.HELICS_DATA_TYPE_DOUBLE, "pu")
        pub_stop = h.helicsFederateRegisterGlobalPublication(fed, key_stop,
                                                             h.HELICS_DATA_TYPE_DOUBLE, "")
        h.helicsFederateEnterExecutingMode(fed)
        clock.mark("executing")

        def read(sub, what, t):
            if not h.helicsInputIsUpdated(sub):
                raise RuntimeError(f"unit0: no new {what} at t = {t}")
            return h.helicsInputGetDouble(sub)

        f_grid = read(sub_f, "f_grid", 0.0)
        read(sub_p_inj, "P_inj", 0.0)
        unit = Unit(cfg, f0=f_grid)
        rows = [[0.0, *(unit.outputs()[c] for c in NAMES)]]

        def plant_step(t):
            """VSHP's half of the step that ends at t, granted t."""
            hc.request(fed, t, "unit0")
            ok = unit.step_plant(t - dt, dt, read(sub_p_inj, "P_inj", t))
            out = unit.outputs() if ok else {}
            rows.append([t, *(out.get(c, float("nan")) for c in NAMES)])
            return ok

        for k in range(n):
            t = k * dt
            if k > 0:
                if not plant_step(t):
                    h.helicsPublicationPublishDouble(pub_stop, 1.0)
                    break
                f_grid = read(sub_f, "f_grid", t)
            if not unit.step_converter(t, dt, f_grid):
                h.helicsPublicationPublishDouble(pub_stop, 1.0)
                break
            h.helicsPublicationPublishDouble(pub_p, unit.power_command())
        else:
            plant_step(n * dt)
        clock.mark("done")
        stop = unit.stop
    finally:
        if unit is not None:
            unit.close()
        hc.close_federate(fed)
    hc.write_result(args.out, {"rows": rows, "clock": clock.marks,
                               "stop": None if stop is None else vars(stop)})


def run(spec: master.Spec, timeout=600.0, pids=None) -> master.Result:
    """One federation run (broker, grid, unit) of a `vshp` Spec; the master's Result,
    merged from the federates' rows. Every process started is stopped by its pid."""
    if spec.unit != "vshp":
        raise ValueError("the federation runs the variable speed unit (unit 'vshp')")
    work = pathlib.Path(tempfile.mkdtemp(prefix="grid_helics_"))
    try:
        port = hc.free_port(span=12)
        net_timeout = max(20.0, timeout / 2)
        common = ["--broker-port", str(port), "--timeout", repr(net_timeout),
                  "--spec", json.dumps(asdict(spec))]
        env_py = [sys.executable, "-m", "vshp.grid.federation"]
        cmds = [("broker", helics_run.broker_command(2, port, net_timeout, timeout)),
                ("grid", [*env_py, "grid", *common, "--out", str(work / "grid.json")]),
                ("unit", [*env_py, "unit", *common, "--out", str(work / "unit.json")])]
        t_launch, t_exit, procs = helics_run.run_processes(cmds, work, timeout, pids)
        g = json.loads((work / "grid.json").read_text())
        u = json.loads((work / "unit.json").read_text())
    finally:
        shutil.rmtree(work, ignore_errors=True)
    rec = master.Recorder()
    if len(u["rows"]) > len(g["rows"]):
        raise RuntimeError(f"{len(g['rows'])} grid rows, {len(u['rows'])} unit rows")
    for i, a in enumerate(g["rows"]):
        b = u["rows"][i] if i < len(u["rows"]) else [a[0]] + [float("nan")] * len(NAMES)
        if abs(a[0] - b[0]) > 1e-12:
            raise RuntimeError(f"the federates' rows do not line up: t = {a[0]} vs {b[0]}")
        rec.rows.append([*a, *b[1:]])
    stop = Stop(**u["stop"]) if u["stop"] else None
    executing = max(g["clock"]["executing"], u["clock"]["executing"])
    done = max(g["clock"]["done"], u["clock"]["done"])
    return master.Result(spec, rec.columns(), stalled=stop is not None,
                         t_stop=None if stop is None else stop.t_last,
                         stop_message="" if stop is None else stop.message,
                         timing={"startup_s": executing - t_launch, "loop_s": done - executing,
                                 "total_s": t_exit - t_launch,
                                 "returncodes": [p.returncode for p in procs],
                                 "pids": [p.pid for p in procs]})


def max_difference(a: master.Result, b: master.Result) -> float:
    """Largest |difference| over every recorded column (NaN, a quantity the unit no
    longer has, must be NaN in both); the times must match."""
    if len(a.data["t"]) != len(b.data["t"]):
        raise ValueError(f"{len(a.data['t'])} rows vs {len(b.data['t'])}")
    worst = 0.0
    for c in master.COLUMNS:
        x, y = a.data[c], b.data[c]
        if not np.array_equal(np.isnan(x), np.isnan(y)):
            return float("inf")
        ok = ~np.isnan(x)
        if ok.any():
            worst = max(worst, float(np.abs(x[ok] - y[ok]).max()))
    return worst


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    roles = p.add_subparsers(dest="role")
    sub = {"grid": roles.add_parser("grid", help="the grid federate (the runner starts it)"),
           "unit": roles.add_parser("unit", help="the unit federate (the runner starts it)"),
           "compare": roles.add_parser("compare", help="default: the whole federation, "
                                       "compared with the single-process master")}
    for role, q in sub.items():
        if role == "compare":
            q.add_argument("--t-end", type=float, default=30.0)
        else:
            hc.add_common_args(q)
            q.add_argument("--spec", required=True, help="JSON of a master.Spec")
    args = p.parse_args(argv or sys.argv[1:] or ["compare"])
    if args.role in ("grid", "unit"):
        (grid_federate if args.role == "grid" else unit_federate)(args)
        return
    spec = master.Spec("vshp", 1, "droop_inertia", "trip", t_end=args.t_end)
    t0 = time.perf_counter()
    fed = run(spec)
    t1 = time.perf_counter()
    ref = master.run(spec)
    print(json.dumps({"max_difference": max_difference(fed, ref), "federation": fed.timing,
                      "federation_wall_s": t1 - t0, "master": ref.timing}, indent=1))


if __name__ == "__main__":
    main()
