"""Run the HELICS federation on 127.0.0.1: a broker (helics_broker), N hydro federates
(vshp.coupling.helics_hydro, VSHP.fmu) and the generator federate(s)
(vshp.coupling.helics_generator, Generator.fmu), each a process started with subprocess
and stopped by its pid at the end, on failure too. See docs/coupling.md, HELICS.

    vshp helics                       # S1, 60 s at 10 ms, 1 plant, vs fmu_pair
    vshp helics --plants 4 --generators each --dt 0.05
    vshp helics --bench 1,4,16 --dt 0.05 --t-end 60   # the scaling table
"""

import argparse
import importlib.util
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

from . import helics_common as hc


def _helics_broker():
    """The helics_broker binary itself. The venv's bin/helics_broker is a Python
    wrapper that runs it as a child process, which stopping the wrapper's pid
    would leave running: start the binary directly so that its pid is the broker."""
    spec = importlib.util.find_spec("helics")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("the helics package is missing: pip install helics")
    package = pathlib.Path(list(spec.submodule_search_locations)[0])
    exe = package / "install" / "bin" / "helics_broker"
    if not exe.is_file():
        raise RuntimeError(f"{exe} is missing")
    return str(exe)


def _stop(procs, grace=5.0):
    """Stop every process we started, by its pid: terminate, then kill; always wait."""
    for proc in procs:
        if proc.poll() is None:
            proc.terminate()
    deadline = time.monotonic() + grace
    for proc in procs:
        try:
            proc.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def run_processes(cmds, work, timeout, pids=None, cleanup=None):
    """Start every (name, argv) of `cmds` in `work` (log in work/<name>.log) and wait
    until all have exited 0. A process that fails, or a run longer than `timeout`,
    raises RuntimeError with the logs' tails; `cleanup` (if given) runs then. Every
    process started is stopped by its pid before this returns or raises. `pids` gets
    each pid as it is started.
    Returns (launch time, exit time, the Popen objects)."""
    procs, logs = [], []
    t_launch = time.time()
    try:
        for name, cmd in cmds:
            log = open(work / f"{name}.log", "wb")
            logs.append(log)
            procs.append(subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT,
                                          stdin=subprocess.DEVNULL, cwd=str(work)))
            if pids is not None:
                pids.append(procs[-1].pid)
        # Bounded wait: the federates end after their steps, the broker once every
        # federate has disconnected. A failing process ends the run at once.
        deadline = time.monotonic() + timeout
        while True:
            codes = [proc.poll() for proc in procs]
            for (name, _), rc in zip(cmds, codes):
                if rc not in (None, 0):
                    raise RuntimeError(f"{name} exited with {rc}:\n" + _tail(work / f"{name}.log"))
            if all(rc == 0 for rc in codes):
                break
            if time.monotonic() > deadline:
                raise RuntimeError(f"federation did not finish in {timeout} s:\n" + "\n".join(
                    f"--- {n} (rc {rc})\n{_tail(work / f'{n}.log')}"
                    for (n, _), rc in zip(cmds, codes)))
            time.sleep(0.02)
        t_exit = time.time()
    except BaseException:
        _stop(procs)
        if cleanup is not None:
            cleanup()
        raise
    finally:
        _stop(procs)  # stops nothing twice: a process that has ended is only waited for
        for log in logs:
            log.close()
    return t_launch, t_exit, procs


def broker_command(n_feds, port, net_timeout, timeout):
    """helics_broker for `n_feds` federates on 127.0.0.1:`port`."""
    return [_helics_broker(), f"--coretype={hc.CORE_TYPE}", f"-f{n_feds}",
            f"--local_interface={hc.LOOPBACK}", f"--port={port}",
            "--loglevel=error", f"--timeout={net_timeout:g}s",
            f"--maxcosimduration={timeout:g}s"]


def run(plants=1, dt=0.01, t_end=60.0, generators="shared", timeout=120.0, workdir=None,
        keep=False, fixed_ports=False, hydro_args=(), pids=None):
    """One federation run. `generators`: "shared" (one generator federate serving all
    plants) or "each" (one generator federate per plant). `fixed_ports`: give every
    federate its receive port (--local-port) instead of letting the broker assign it.
    `hydro_args`: extra arguments of every hydro federate. `pids`: a list that gets
    the pid of every process as it is started (for checks after a failure). Returns a dict with the
    trajectories ("hydro", "generator": lists of the federates' JSON results), the
    pids started, and timings (s): start-up (launch to all federates executing),
    loop (all executing to the last federate done), per_step, total.
    Raises RuntimeError if a process fails or the run exceeds `timeout`; every
    process started is stopped by its pid before run() returns or raises."""
    own_dir = workdir is None
    work = pathlib.Path(workdir or tempfile.mkdtemp(prefix="helics_run_"))
    work.mkdir(parents=True, exist_ok=True)
    n_gen = 1 if generators == "shared" else plants
    n_feds = plants + n_gen
    port = hc.free_port(span=10 + 2 * n_feds)
    net_timeout = max(20.0, timeout / 2)
    py = sys.executable
    common = ["--broker-port", str(port), "--dt", repr(dt), "--t-end", repr(t_end),
              "--timeout", repr(net_timeout)]
    local_ports = iter(range(port + 10 + n_feds, port + 10 + 2 * n_feds))

    def own_port():
        return ["--local-port", str(next(local_ports))] if fixed_ports else []

    cmds = [("broker", broker_command(n_feds, port, net_timeout, timeout))]
    for i in range(plants):
        cmds.append((f"hydro{i}", [py, "-m", "vshp.coupling.helics_hydro", *common, *own_port(),
                                   "--index", str(i), "--out", str(work / f"hydro{i}.json"),
                                   *hydro_args]))
    for j in range(n_gen):
        first, count = (0, plants) if generators == "shared" else (j, 1)
        cmds.append((f"gen{j}", [py, "-m", "vshp.coupling.helics_generator", *common,
                                 *own_port(), "--first", str(first), "--count", str(count),
                                 "--out", str(work / f"gen{j}.json")]))

    cleanup = (lambda: shutil.rmtree(work, ignore_errors=True)) if own_dir and not keep else None
    t_launch, t_exit, procs = run_processes(cmds, work, timeout, pids, cleanup)

    hydro = [json.loads((work / f"hydro{i}.json").read_text()) for i in range(plants)]
    gen = [json.loads((work / f"gen{j}.json").read_text()) for j in range(n_gen)]
    clocks = [r["clock"] for r in hydro + gen]
    executing = max(c["executing"] for c in clocks)
    done = max(c["done"] for c in clocks)
    steps = round(t_end / dt)
    result = {
        "plants": plants, "generators": generators, "dt": dt, "t_end": t_end,
        "steps": steps, "port": port, "pids": [p.pid for p in procs],
        "returncodes": [p.returncode for p in procs],
        "hydro": hydro, "generator": gen,
        "timing": {"startup": executing - t_launch, "loop": done - executing,
                   "per_step": (done - executing) / steps, "total": t_exit - t_launch},
    }
    if own_dir and not keep:
        shutil.rmtree(work, ignore_errors=True)
    return result


def _tail(path, n=30):
    try:
        return "\n".join(pathlib.Path(path).read_text(errors="replace").splitlines()[-n:])
    except OSError:
        return "(no log)"


def trajectories(result):
    """Per plant i: rows (t, omega, P_m, P_g) in the layout of vshp.coupling.common.fmu_pair."""
    p_g = {}
    for g in result["generator"]:
        for i, rows in zip(g["plants"], g["rows"]):
            p_g[i] = [r[1] for r in rows]
    out = []
    for i, hyd in enumerate(result["hydro"]):
        out.append([(r[0], r[1], r[2], pg) for r, pg in zip(hyd["rows"], p_g[i])])
    return out


def max_difference(rows, reference):
    """Largest |difference| of omega, P_m, P_g at equal rows; checks the times match."""
    assert len(rows) == len(reference), (len(rows), len(reference))
    err = [0.0, 0.0, 0.0]
    for a, b in zip(rows, reference):
        assert abs(a[0] - b[0]) < 1e-9, (a[0], b[0])
        for c in range(3):
            err[c] = max(err[c], abs(a[c + 1] - b[c + 1]))
    return tuple(err)


def main(argv=None):
    p = argparse.ArgumentParser(prog="vshp helics", description=__doc__.splitlines()[0])
    p.add_argument("--plants", type=int, default=1)
    p.add_argument("--generators", choices=["shared", "each"], default="shared")
    p.add_argument("--dt", type=float, default=0.01)
    p.add_argument("--t-end", type=float, default=60.0)
    p.add_argument("--timeout", type=float, default=300.0)
    p.add_argument("--bench", help="comma-separated plant counts: print the scaling table")
    args = p.parse_args(argv)

    from . import common as cc

    ref = cc.fmu_pair(args.dt, args.t_end)
    counts = [int(n) for n in args.bench.split(",")] if args.bench else [args.plants]
    if args.bench:
        print("| plants | generator federates | processes | start-up (s) "
              "| wall per step (ms) | per plant-step (ms) | max diff vs fmu_pair |")
        print("|---|---|---|---|---|---|---|")
    for n in counts:
        r = run(n, args.dt, args.t_end, args.generators, timeout=args.timeout)
        diff = max(max(max_difference(rows, ref)) for rows in trajectories(r))
        tm = r["timing"]
        n_gen = len(r["generator"])
        if args.bench:
            print(f"| {n} | {n_gen} | {n + n_gen + 1} | {tm['startup']:.2f} "
                  f"| {1e3 * tm['per_step']:.3f} | {1e3 * tm['per_step'] / n:.3f} "
                  f"| {diff:.1e} |", flush=True)
        else:
            print(json.dumps({"plants": n, "generator_federates": n_gen,
                              "steps": r["steps"], "timing": tm,
                              "max_diff_vs_fmu_pair": diff}, indent=1))


if __name__ == "__main__":
    main()
