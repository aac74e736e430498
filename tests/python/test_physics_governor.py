"""Linearised turbine + internal shaft + PID governor against scipy on the
ODEs of docs/model.md §4-§6 (T_d = 0: w' is domega/dt of the shaft)."""

import numpy as np
import pytest

from vshp.reference import DEFAULTS, TURBINES, linearised_plant, simulate

P0, W0 = 0.6, 1.0
# The FMU runs at 1e-9 and the reference at 1e-11: 1e-6 leaves room for the
# FMU's global error (measured ~5e-8 on P_m, ~1e-9 on omega).
BOUND = 1e-6


@pytest.mark.parametrize("step", [dict(P_g=0.62), dict(omega_ref=0.99)], ids=["P_g", "omega_ref"])
def test_linearised_governor_matches_scipy(fmu_path, step):
    names = ["omega", "g", "P_m", "g_ref"]
    t, fmu = simulate(fmu_path, names, 100.0, 0.1, params=dict(turbine_model=TURBINES["linearised"]),
                      inputs=dict(P_g=P0, omega_ref=W0), events={0: step}, tolerance=1e-9)
    u = {"P_g": P0, "omega_ref": W0, **step}
    ref = linearised_plant(DEFAULTS, P0, W0, u["P_g"], u["omega_ref"], t)
    # The reference has no limits: it is valid only if they never act.
    assert DEFAULTS["g_min"] < ref["g_ref"].min() and ref["g_ref"].max() < DEFAULTS["g_max"]
    assert DEFAULTS["g_min"] < ref["g"].min() and ref["g"].max() < DEFAULTS["g_max"]
    assert np.abs(ref["dg_dt"]).max() < DEFAULTS["g_rate"]
    assert np.ptp(ref["omega"]) > 1e-3, "the transient must be visible"
    for k in ("omega", "g", "P_m"):
        err = np.abs(fmu[k] - ref[k]).max()
        assert err < BOUND, f"{k}: max |FMU - scipy| = {err:.3e}"
    # g_ref at t = 0 is reported before the input change: compare after it.
    err = np.abs(fmu["g_ref"][1:] - ref["g_ref"][1:]).max()
    assert err < BOUND, f"g_ref: max |FMU - scipy| = {err:.3e}"
