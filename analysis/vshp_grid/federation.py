"""The grid study as a HELICS federation: ANDES as the grid federate, the unit (the
converter FMU and VSHP.fmu) as a unit federate, a broker, each its own process on
127.0.0.1 (docs/grid-study.md, HELICS).

Keys: the grid publishes `grid/f_bus8` (pu); the unit publishes `unit0/P_e` (its
power command, pu of S_h) and `unit0/stopped` (1 once it stalled).

Timing reproduces the single-process master (vshp_grid.master) call for call. Both
federates are uninterruptible with a period of dt/2:

- the unit, granted t_k, reads f(t_k), steps, and publishes P_e(t_k+1);
- the grid, granted t_k + dt/2, reads that P_e, steps ANDES to t_k+1, and publishes
  f(t_k+1), which the unit reads when it is granted t_k+1.

f(0) is published in initializing mode. So each side sees exactly the values the
master hands it, whichever process runs first.

    PYTHONPATH=analysis python -m vshp_grid.federation compare --turbine-model 1 --case droop
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import shutil
import sys
import tempfile
import time

from . import master
from .grid import Grid
from .unit import CONVERTER_OUTPUTS, PLANT_OUTPUTS, Stop, Unit

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import helics_common as hc  # noqa: E402
import helics_run  # noqa: E402

KEY_F = "grid/f_bus8"


def _keys(i):
    return f"unit{i}/P_e", f"unit{i}/stopped"


def _setup(args):
    return master.case_setup(args.case, args.turbine_model, **json.loads(args.overrides))


def grid_federate(args):
    import helics as h

    clock = hc.Clock()
    dist, cfg = _setup(args)
    dt, n = args.dt, round(args.t_end / args.dt)
    grid = Grid(cfg.p0, dist, dt)
    fed = hc.make_federate("grid", args, dt / 2)
    try:
        pub_f = h.helicsFederateRegisterGlobalPublication(fed, KEY_F,
                                                          h.HELICS_DATA_TYPE_DOUBLE, "pu")
        key_p, key_stop = _keys(0)
        sub_p = h.helicsFederateRegisterSubscription(fed, key_p, "pu")
        sub_stop = h.helicsFederateRegisterSubscription(fed, key_stop, "")
        h.helicsFederateEnterInitializingMode(fed)
        h.helicsPublicationPublishDouble(pub_f, grid.unit_frequency())
        h.helicsFederateEnterExecutingMode(fed)
        clock.mark("executing")
        rows = [[0.0, *grid.sample()]]
        for k in range(n):
            t = k * dt
            hc.request(fed, t + dt / 2, "grid")
            if h.helicsInputIsUpdated(sub_stop) and h.helicsInputGetDouble(sub_stop) > 0:
                break
            if not h.helicsInputIsUpdated(sub_p):
                raise RuntimeError(f"grid: no new P_e at t = {t}")
            grid.set_unit_power(h.helicsInputGetDouble(sub_p))
            grid.step((k + 1) * dt)
            rows.append([(k + 1) * dt, *grid.sample()])
            h.helicsPublicationPublishDouble(pub_f, grid.unit_frequency())
        clock.mark("done")
    finally:
        hc.close_federate(fed)
    hc.write_result(args.out, {"rows": rows, "clock": clock.marks})


def unit_federate(args):
    import helics as h

    clock = hc.Clock()
    _, cfg = _setup(args)
    dt, n = args.dt, round(args.t_end / args.dt)
    fed = hc.make_federate("unit0", args, dt / 2)
    unit = None
    try:
        sub_f = h.helicsFederateRegisterSubscription(fed, KEY_F, "pu")
        key_p, key_stop = _keys(0)
        pub_p = h.helicsFederateRegisterGlobalPublication(fed, key_p,
                                                          h.HELICS_DATA_TYPE_DOUBLE, "pu")
        pub_stop = h.helicsFederateRegisterGlobalPublication(fed, key_stop,
                                                             h.HELICS_DATA_TYPE_DOUBLE, "")
        h.helicsFederateEnterExecutingMode(fed)
        clock.mark("executing")
        if not h.helicsInputIsUpdated(sub_f):
            raise RuntimeError("unit0: no f_grid at t = 0")
        f_grid = h.helicsInputGetDouble(sub_f)
        unit = Unit(cfg, f0=f_grid)
        names = CONVERTER_OUTPUTS + PLANT_OUTPUTS
        rows = [[0.0, *(unit.outputs()[c] for c in names)]]
        for k in range(n):
            t = k * dt
            if k > 0:
                hc.request(fed, t, "unit0")
                if not h.helicsInputIsUpdated(sub_f):
                    raise RuntimeError(f"unit0: no new f_grid at t = {t}")
                f_grid = h.helicsInputGetDouble(sub_f)
            if not unit.step(t, dt, f_grid):
                h.helicsPublicationPublishDouble(pub_stop, 1.0)
                break
            h.helicsPublicationPublishDouble(pub_p, unit.power_command())
            rows.append([(k + 1) * dt, *(unit.outputs()[c] for c in names)])
        clock.mark("done")
        stop = unit.stop
    finally:
        if unit is not None:
            unit.close()
        hc.close_federate(fed)
    hc.write_result(args.out, {"rows": rows, "clock": clock.marks, "T_a": unit.T_a,
                               "stop": None if stop is None else vars(stop)})


def run(turbine_model, case, t_end=master.T_END, dt=master.DT, timeout=600.0, pids=None,
        **overrides):
    """One federation run (broker, grid, unit); the master's Result, merged from the
    federates' rows. `overrides` as for master.run (JSON-able). Every process started
    is stopped by its pid."""
    work = pathlib.Path(tempfile.mkdtemp(prefix="grid_helics_"))
    try:
        port = hc.free_port(span=12)
        net_timeout = max(20.0, timeout / 2)
        common = ["--broker-port", str(port), "--dt", repr(dt), "--t-end", repr(t_end),
                  "--timeout", repr(net_timeout), "--turbine-model", str(turbine_model),
                  "--case", case, "--overrides", json.dumps(overrides)]
        env_py = [sys.executable, "-m", "vshp_grid.federation"]
        cmds = [("broker", helics_run.broker_command(2, port, net_timeout, timeout)),
                ("grid", [*env_py, "grid", *common, "--out", str(work / "grid.json")]),
                ("unit", [*env_py, "unit", *common, "--out", str(work / "unit.json")])]
        paths = [str(ROOT / "analysis"), *os.environ.get("PYTHONPATH", "").split(os.pathsep)]
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in paths if p))
        t_launch, t_exit, procs = helics_run.run_processes(cmds, work, timeout, pids, env=env)
        g = json.loads((work / "grid.json").read_text())
        u = json.loads((work / "unit.json").read_text())
    finally:
        shutil.rmtree(work, ignore_errors=True)
    rec = master.Recorder()
    for a, b in zip(g["rows"], u["rows"]):
        if abs(a[0] - b[0]) > 1e-12:
            raise RuntimeError(f"the federates' rows do not line up: t = {a[0]} vs {b[0]}")
        rec.rows.append([*a, *b[1:]])
    if len(g["rows"]) != len(u["rows"]):
        raise RuntimeError(f"{len(g['rows'])} grid rows, {len(u['rows'])} unit rows")
    dist, _ = master.case_setup(case, turbine_model, **overrides)
    stop = Stop(**u["stop"]) if u["stop"] else None
    executing = max(g["clock"]["executing"], u["clock"]["executing"])
    done = max(g["clock"]["done"], u["clock"]["done"])
    return master.make_result(turbine_model, case, rec, dist, stop, u["T_a"],
                              {"startup_s": executing - t_launch, "loop_s": done - executing,
                               "total_s": t_exit - t_launch,
                               "returncodes": [p.returncode for p in procs],
                               "pids": [p.pid for p in procs]})


def max_difference(a: master.Result, b: master.Result) -> float:
    """Largest |difference| over every recorded column; the times must match."""
    if len(a.data["t"]) != len(b.data["t"]):
        raise ValueError(f"{len(a.data['t'])} rows vs {len(b.data['t'])}")
    return max(float(abs(a.data[c] - b.data[c]).max()) for c in master.COLUMNS)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    roles = p.add_subparsers(dest="role")
    sub = {"grid": roles.add_parser("grid", help="the grid federate (the runner starts it)"),
           "unit": roles.add_parser("unit", help="the unit federate (the runner starts it)"),
           "compare": roles.add_parser("compare", help="default: the whole federation, "
                                       "compared with the single-process master")}
    for role, q in sub.items():
        q.add_argument("--turbine-model", type=int, default=1)
        q.add_argument("--case", default="droop", choices=list(master.CASES))
        if role == "compare":
            q.add_argument("--t-end", type=float, default=master.T_END)
        else:
            hc.add_common_args(q)
            q.add_argument("--overrides", default="{}",
                           help="JSON of master.case_setup's overrides, e.g. "
                                '\'{"converter": {"K_f": 50}}\'')
    args = p.parse_args(argv or sys.argv[1:] or ["compare"])
    if args.role in ("grid", "unit"):
        (grid_federate if args.role == "grid" else unit_federate)(args)
        return
    t0 = time.perf_counter()
    fed = run(args.turbine_model, args.case, args.t_end)
    t1 = time.perf_counter()
    ref = master.run(args.turbine_model, args.case, args.t_end)
    print(json.dumps({"max_difference": max_difference(fed, ref), "federation": fed.timing,
                      "federation_wall_s": t1 - t0, "master": ref.timing}, indent=1))


if __name__ == "__main__":
    main()
