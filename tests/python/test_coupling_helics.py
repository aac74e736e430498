"""VSHP.fmu as a HELICS federate (docs/coupling.md, HELICS).

A broker and the federates run as separate processes on 127.0.0.1
(vshp.coupling.helics_run). The federation's coupling is Jacobi, as the single-process
coupling vshp.coupling.common `fmu_pair` (each FMU holds the other's output at
the step's start), so its trajectory must be that one: the same FMU calls with the
same inputs, and HELICS carries the doubles unchanged. Stated tolerance 1e-12 pu
(measured: 0, bit for bit). Every process started is stopped by its pid; ps checks
that none is left.
"""

import subprocess
import sys

import helics  # noqa: F401  (requirements-test.txt pins it; fail here if it is missing)
import pytest

from conftest import ROOT

from vshp.coupling import common as cc
from vshp.coupling import helics_run

TOL = 1e-12
# Generous on a loaded 2-core machine; a run takes about 5-10 s.
TIMEOUT = 120.0


def alive(pids):
    """The pids that ps still lists."""
    out = subprocess.run(["ps", "-o", "pid=", "-p", ",".join(map(str, pids))],
                         capture_output=True, text=True)
    return [int(x) for x in out.stdout.split()]


def gauss_seidel_pair(dt, t_end):
    """The other coupling order, for contrast: the generator steps first and the plant
    sees its P_g at the step's end."""
    plant = cc.Plant(cc.FMU, "vshp", cc.PAIR_VSHP, tolerance=None)
    gen = cc.Plant(cc.GENERATOR, "generator", cc.PAIR_GENERATOR, tolerance=None)
    try:
        omega, P_m = plant.get("omega", "P_m")
        rows = [(0.0, omega, P_m, gen.get("P_g")[0])]
        for k in range(round(t_end / dt)):
            gen.set("omega", omega)
            gen.step(dt)
            P_g, = gen.get("P_g")
            plant.set("P_g", P_g)
            plant.step(dt)
            omega, P_m = plant.get("omega", "P_m")
            rows.append(((k + 1) * dt, omega, P_m, P_g))
    finally:
        plant.close()
        gen.close()
    return rows


@pytest.fixture(scope="module")
def s1_run(fmu_path):
    """S1 for 60 s at 10 ms: one hydro federate, one generator federate."""
    return helics_run.run(plants=1, dt=0.01, t_end=60.0, timeout=TIMEOUT)


def test_federation_equals_single_process_coupling(s1_run):
    ref = cc.fmu_pair(0.01, 60.0)
    rows, = helics_run.trajectories(s1_run)
    assert len(rows) == 6001
    e_omega, e_pm, e_pg = helics_run.max_difference(rows, ref)
    assert e_omega <= TOL and e_pm <= TOL and e_pg <= TOL, (e_omega, e_pm, e_pg)
    # Not a trivial trajectory: the 0.4 pu load step pulls the speed down ...
    assert min(r[1] for r in rows) < 0.85
    assert rows[-1][3] == pytest.approx(0.9, abs=1e-9)
    # ... and the coupling order is visible at a far larger scale than TOL.
    gs = gauss_seidel_pair(0.01, 60.0)
    assert helics_run.max_difference(ref, gs)[0] > 1e-5


def test_inputs_held_are_the_other_sides_outputs(s1_run):
    """Each side used, over step k, the other's output at t_k (Jacobi)."""
    hyd, = s1_run["hydro"]
    gen, = s1_run["generator"]
    h_rows, g_rows = hyd["rows"], gen["rows"][0]
    for k in range(len(h_rows) - 1):
        assert h_rows[k][3] == g_rows[k][1]  # P_g in = generator's P_g at t_k
        assert g_rows[k][2] == h_rows[k][1]  # omega in = plant's omega at t_k


def test_processes_are_stopped_and_timings(s1_run):
    assert s1_run["returncodes"] == [0, 0, 0]
    assert alive(s1_run["pids"]) == []
    tm = s1_run["timing"]
    assert 0 < tm["startup"] < TIMEOUT and 0 < tm["per_step"] < 0.05


def test_two_plants_each_with_its_generator_on_fixed_ports(fmu_path):
    """One broker, two hydro and two generator federates, every federate on a port
    given on its command line (--local-port, the set-up of several machines)."""
    r = helics_run.run(plants=2, dt=0.05, t_end=20.0, generators="each",
                       fixed_ports=True, timeout=TIMEOUT)
    ref = cc.fmu_pair(0.05, 20.0)
    for rows in helics_run.trajectories(r):
        assert max(helics_run.max_difference(rows, ref)) <= TOL
    assert r["returncodes"] == [0] * 5
    assert alive(r["pids"]) == []


def test_a_failing_federate_stops_every_process(fmu_path, tmp_path):
    pids = []
    with pytest.raises(RuntimeError, match="hydro0 exited"):
        helics_run.run(plants=1, dt=0.05, t_end=10.0, timeout=TIMEOUT, pids=pids,
                       hydro_args=["--fmu", str(tmp_path / "missing.fmu")])
    assert len(pids) == 3
    assert alive(pids) == []


def test_docs_by_hand_commands(fmu_path, tmp_path):
    """The three commands of docs/coupling.md ("By hand"), each started as its own
    process and stopped by its pid; ports swapped for free ones, 10 s instead of 60."""
    import json
    import shlex
    import time

    from vshp.coupling import helics_common as hc

    doc = (ROOT / "docs" / "coupling.md").read_text()
    block = doc[doc.index("**By hand:"):].split("```sh\n", 1)[1].split("```", 1)[0]
    lines = [ln for ln in block.splitlines() if ln.strip()]
    assert lines[0].startswith('B=$(.venv/bin/python -c "') and lines[-1].startswith("wait")
    code = lines[0].split('-c "', 1)[1].rsplit('")', 1)[0]
    broker = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True).stdout.strip()
    assert broker == helics_run._helics_broker()

    port = hc.free_port(span=12)
    swap = {"23404": str(port), "23510": str(port + 10), "23520": str(port + 11)}
    cmds = []
    for ln in lines[1:-1]:
        argv = shlex.split(ln.rstrip("& ").replace("--t-end 60", "--t-end 10"))
        argv = [broker if a == "$B" else sys.executable if a == ".venv/bin/python" else a
                for a in argv]
        for old, new in swap.items():
            argv = [a.replace(old, new) for a in argv]
        cmds.append(argv)
    assert len(cmds) == 3 and all(str(port) in " ".join(c) for c in cmds)

    procs = []
    try:
        for argv in cmds:
            procs.append(subprocess.Popen(argv, cwd=str(tmp_path), stdin=subprocess.DEVNULL,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        deadline = time.monotonic() + TIMEOUT
        for proc in procs:
            assert proc.wait(timeout=max(1.0, deadline - time.monotonic())) == 0
    finally:
        helics_run._stop(procs)
    assert alive([p.pid for p in procs]) == []

    hyd = json.loads((tmp_path / "hydro0.json").read_text())["rows"]
    gen = json.loads((tmp_path / "gen0.json").read_text())["rows"][0]
    rows = [(h[0], h[1], h[2], g[1]) for h, g in zip(hyd, gen)]
    assert max(helics_run.max_difference(rows, cc.fmu_pair(0.01, 10.0))) <= TOL
