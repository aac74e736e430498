"""Equilibrium start (docs/model.md §7): the Euler rated point by hand,
and flat starts that must not move."""

import math

import numpy as np
import pytest

from vshp.reference import DEFAULTS, OUTPUTS, PENSTOCKS, TURBINES, Plant, eta_R, outputs_of, simulate


@pytest.mark.parametrize("penstock", ["rigid", "travelling_wave"])
def test_euler_rated_point(fmu_path, penstock):
    """Without waterway friction the rated point is h = 1, so P_g = 1 at
    omega = 1 needs kappa = 1 and gives q_t = h_t = P_m = 1, eta_h = eta_R
    (docs/model.md §4.1: m_s = xi/cos(alpha_1R) there). The equilibrium is solved to
    rounding, hence 1e-9."""
    params = dict(turbine_model=TURBINES["euler"], penstock_model=PENSTOCKS[penstock], f_p1=0.0, f_p2=0.0)
    with Plant(fmu_path, params, dict(P_g=1.0, omega_ref=1.0)) as p:
        got = dict(zip(OUTPUTS, p.get(OUTPUTS)))
        eR = p.get(["eta_R"])[0]
    p_ = DEFAULTS
    assert abs(eR - eta_R()) < 1e-12
    r = p_["Q_Rt"] / p_["Q_R"]
    expect = dict(q_t=1.0, h_t=1.0, kappa=1.0, P_m=1.0, omega=1.0, eta_h=eta_R(), q=r, h=1.0,
                  g=r, T_m=1.0, P_m_MW=eta_R() * p_["rho"] * p_["g_grav"] * p_["Q_Rt"] * p_["H_Rt"] * 1e-6)
    for k, v in expect.items():
        assert math.isclose(got[k], v, rel_tol=1e-9, abs_tol=1e-9), f"{k} = {got[k]!r}, expected {v!r}"


CONFIGS = [(t, p, n) for t in TURBINES for (p, n) in
           [("rigid", 1), ("travelling_wave", 1), ("lumped_tanh", 1), ("lumped_tanh", 3)]]


@pytest.mark.parametrize("turbine, penstock, n", CONFIGS, ids=[f"{t}-{p}{n}" for t, p, n in CONFIGS])
def test_flat_start(fmu_path, turbine, penstock, n):
    """600 s at constant inputs from the equilibrium start: every output
    stays within 1e-9*(1 + |y0|) (absolute for outputs near 0)."""
    assert sorted(outputs_of(fmu_path)) == sorted(OUTPUTS)
    params = dict(turbine_model=TURBINES[turbine], penstock_model=PENSTOCKS[penstock], tanh_order=n)
    _, s = simulate(fmu_path, OUTPUTS, 600.0, 1.0, params=params, inputs=dict(P_g=0.6, omega_ref=1.0))
    for k in OUTPUTS:
        drift = np.abs(s[k] - s[k][0]).max()
        assert drift <= 1e-9 * (1.0 + abs(s[k][0])), f"{k} drifted by {drift:.3e} from {s[k][0]}"
