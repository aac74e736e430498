"""Located governor switches (docs/model.md §6, D14) through the FMU: the
Linearised plant with every limit against scipy with event location
(vshp.reference.linearised_plant_with_limits, written from the docs), in
Co-Simulation, across a switch on a communication point, in Model Exchange
through FMPy's CVode with the event indicators, and across a saved state."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from vshp.reference import DEFAULTS, TURBINES, Plant, linearised_plant_with_limits, simulate

NAMES = ["omega", "g", "P_m"]
# The FMU at tolerance 1e-10 and the reference at 1e-12: the anti-windup
# band it replaces moved S1 by 1.0e-4 (g_max = 0.85: 1.8e-7). Measured
# through the FMU: at most 1.3e-8.
BOUND = 1e-7
CASES = {
    # S1: g_ref slides along g_max from 14.67 s to 31.14 s.
    "S1": (dict(), 0.5, 0.9),
    "g_max<1": (dict(g_max=0.85), 0.5, 0.8),
    "S2": (dict(), 0.9, 0.3),
    "S2-10x-rate": (dict(g_rate=0.5), 0.9, 0.3),
}


def reference(changes, P_g0, P_g, t):
    return linearised_plant_with_limits(dict(DEFAULTS, **changes), P_g0, P_g, 1.0, 100.0, t)


@pytest.mark.parametrize("case", CASES)
def test_cs_matches_scipy_with_located_switches(fmu_path, case):
    changes, P_g0, P_g = CASES[case]
    t, fmu = simulate(fmu_path, NAMES, 100.0, 0.1,
                      params=dict(turbine_model=TURBINES["linearised"], **changes),
                      inputs=dict(P_g=P_g0, omega_ref=1.0), events={10: dict(P_g=P_g)},
                      tolerance=1e-10)
    ref, switches = reference(changes, P_g0, P_g, t)
    if case in ("S1", "g_max<1"):
        assert [m for _, m in switches] == ["slide_hi", "int"], "the limit must be reached"
    for k in NAMES:
        err = np.abs(fmu[k] - ref[k]).max()
        assert err < BOUND, f"{k}: max |FMU - scipy| = {err:.3e}"


def test_switch_on_a_communication_point(fmu_path):
    """The step ends exactly at the located start and end of S1's slide: the
    next step must classify the mode at its start."""
    _, switches = reference({}, 0.5, 0.9, np.array([0.0]))
    grid = np.unique(np.r_[np.arange(0.0, 100.01, 0.5), [t for t, _ in switches]])
    ref, _ = reference({}, 0.5, 0.9, grid)
    with Plant(fmu_path, dict(turbine_model=TURBINES["linearised"]),
               dict(P_g=0.5, omega_ref=1.0), 1e-10) as p:
        rows = [p.get(NAMES)]
        for a, b in zip(grid[:-1], grid[1:]):
            if a == 1.0:
                p.set(dict(P_g=0.9))
            p.slave.doStep(a, b - a)
            rows.append(p.get(NAMES))
    rows = np.array(rows)
    for i, k in enumerate(NAMES):
        err = np.abs(rows[:, i] - ref[k]).max()
        assert err < BOUND, f"{k}: max |FMU - scipy| = {err:.3e}"


def step_input(stop, P_g0, P_g):
    rows = [(0.0, P_g0), (1.0, P_g0), (1.0, P_g), (stop, P_g)]
    return np.array([(t, p, 1.0, 1.0) for t, p in rows],
                    dtype=[("time", float), ("P_g", float), ("omega_ref", float),
                           ("omega_shaft", float)])


@pytest.mark.parametrize("case", ["S1", "g_max<1"])
def test_model_exchange_cvode_locates_the_switches(fmu_path, case):
    """ME through CVode with the event indicators: the anti-windup acts as in
    CS. Without indicators (and mode updates) ME lost anti-windup entirely."""
    changes, P_g0, P_g = CASES[case]
    common = dict(stop_time=100.0, output_interval=0.1, input=step_input(100.0, P_g0, P_g),
                  start_values=dict(turbine_model=TURBINES["linearised"], **changes),
                  output=NAMES)
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", relative_tolerance=1e-10, **common)
    me = me[np.r_[np.diff(me["time"]) > 1e-9, True]]
    ref, _ = reference(changes, P_g0, P_g, me["time"])
    for k in NAMES:
        err = np.abs(me[k] - ref[k]).max()
        assert err < ME_BOUND, f"{k}: max |ME - scipy| = {err:.3e}"


# CVode at rtol 1e-10; measured: at most 1.2e-8 (S1 and g_max < 1).
ME_BOUND = 1e-7


@pytest.mark.parametrize("save_at", [10.0, 20.0], ids=["integrating", "sliding"])
def test_saved_state_restores_bit_identically_across_a_switch(fmu_path, save_at):
    """Save before (10 s) or inside (20 s) S1's slide, run past its end,
    restore into a fresh instance from the serialized bytes, run again."""
    params = dict(turbine_model=TURBINES["linearised"])
    with Plant(fmu_path, params, dict(P_g=0.5, omega_ref=1.0), 1e-10) as p:
        p.run(NAMES, save_at, 0.1, events={10: dict(P_g=0.9)})
        blob = p.slave.serializeFMUstate(p.slave.getFMUstate())
        _, first = p.run(NAMES, 40.0, 0.1)
    with Plant(fmu_path, params, dict(P_g=0.9, omega_ref=1.0), 1e-10) as q:
        q.slave.setFMUstate(q.slave.deSerializeFMUstate(blob))
        q.t = save_at
        _, again = q.run(NAMES, 40.0, 0.1)
    assert np.array_equal(first, again)
