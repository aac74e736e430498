"""Scenarios S1-S3 of docs/model.md §11 through the FMU: finite throughout,
and ending in the equilibrium of the final inputs."""

import numpy as np
import pytest

from vshp.reference import OUTPUTS, PENSTOCKS, TURBINES, Plant

# id: (inputs at initialisation, change at t = 5 s, turbines)
SCENARIOS = {
    "S1": (dict(P_g=0.5, omega_ref=1.0), dict(P_g=0.9), ["euler"]),
    "S2": (dict(P_g=0.9, omega_ref=1.0), dict(P_g=0.3), list(TURBINES)),
    "S3": (dict(P_g=0.6, omega_ref=1.0), dict(omega_ref=0.95), list(TURBINES)),
}
CASES = [(sc, t, p) for sc, (_, _, ts) in SCENARIOS.items() for t in ts
         for p in ("travelling_wave", "lumped_tanh")]
COMPARED = ["omega", "P_m", "g", "q", "h", "h_j", "q_hr", "x_st"]
DT, T_STEP, T_SCENARIO, T_SETTLED = 0.01, 5.0, 300.0, 1200.0


@pytest.mark.parametrize("scenario, turbine, penstock", CASES, ids=[f"{s}-{t}-{p}" for s, t, p in CASES])
def test_scenario(fmu_path, scenario, turbine, penstock):
    """300 s at 10 ms as specified, then on at 1 s steps to 1200 s: the
    Euler governor mode at P* = 0.9 (~0.02 Hz) decays with a time constant
    of ~86 s (measured: |omega - 1| is 2.5e-3 at 300 s in S1, 1e-7 at 1200 s),
    so 1e-5 at 1200 s bounds what is left of the transient with margin,
    while any error in the equilibrium or a steady drift would exceed it.
    The end state is compared with a fresh instance started in equilibrium
    at the final inputs."""
    start, change, _ = SCENARIOS[scenario]
    final = {**start, **change}
    params = dict(turbine_model=TURBINES[turbine], penstock_model=PENSTOCKS[penstock])
    with Plant(fmu_path, params, start) as p:
        _, fine = p.run(OUTPUTS, T_SCENARIO, DT, events={round(T_STEP / DT): change})
        _, coarse = p.run(OUTPUTS, T_SETTLED, 1.0)
        end = dict(zip(OUTPUTS, coarse[-1]))
    assert np.isfinite(fine).all() and np.isfinite(coarse).all()
    assert np.ptp(fine[:, OUTPUTS.index("omega")]) > 1e-3, "the transient must be visible"
    with Plant(fmu_path, params, final) as eq:
        target = dict(zip(COMPARED, eq.get(COMPARED)))
    assert abs(target["P_m"] - final["P_g"]) < 1e-9 and abs(target["omega"] - final["omega_ref"]) < 1e-12
    for k in COMPARED:
        assert abs(end[k] - target[k]) < 1e-5, f"{k} = {end[k]} at {T_SETTLED} s, equilibrium {target[k]}"
