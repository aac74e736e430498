"""Travelling-wave penstock against water-hammer theory (docs/model.md §3):
frictionless line, tank so large (C_s = 1e6, the table's maximum) that the
junction is a constant-head boundary."""

import numpy as np
import pytest

from vshp.reference import PENSTOCKS, TURBINES, delayed, simulate

LOSSLESS = dict(penstock_model=PENSTOCKS["travelling_wave"], C_s=1e6, f_p0=0.0, f_p1=0.0, f_p2=0.0)


def test_joukowsky_square_wave_after_sudden_closure(fmu_path):
    """Vanes shut in ~2 ms << T_e: h jumps by Z_0*q0 and then alternates
    1 +/- Z_0*q0 with period 4*T_e (closed end reflects +1, junction -1)."""
    T_e = 0.126
    t_c, dt, stop = 0.1, 1e-3, 0.1 + 10 * 2 * T_e
    params = dict(LOSSLESS, turbine_model=TURBINES["ieee"], T_w=T_e, T_e=T_e,  # Z_0 = 1
                  g_rate=100.0, T_G=1e-4, omega_min=0.0)  # fastest servo, no stall stop
    t, s = simulate(fmu_path, ["h", "q", "g", "h_j"], stop, dt, params=params,
                    inputs=dict(P_g=0.1, omega_ref=1.0),
                    events={round(t_c / dt): dict(omega_ref=0.5)}, tolerance=1e-9)
    Z_0, q0 = 1.0, s["q"][0]
    assert 0.1 < q0 < 0.3 and abs(s["h"][0] - 1.0) < 1e-12
    assert s["g"][t > t_c + 0.005].max() < 1e-6, "closure must be complete within 5 ms"
    # The tank still takes the tunnel's flow: h_j rises by <= q0*t/C_s. Along
    # the reflections h(t) = 2 h_j(t - T_e) - h(t - 2 T_e) (q = 0), so each
    # plateau is off by at most 2 max|h_j - 1| (4e-7 here) plus solver error.
    drift = 2.0 * np.abs(s["h_j"] - 1.0).max()
    for k in range(10):
        a, b = t_c + 2 * k * T_e, t_c + 2 * (k + 1) * T_e
        plateau = (t > a + 0.01) & (t < b - 0.01)
        expect = 1.0 + (-1) ** k * Z_0 * q0
        err = np.abs(s["h"][plateau] - expect).max()
        assert err < drift + 1e-8, f"plateau {k}: |h - {expect:.6f}| = {err:.3e}"


@pytest.mark.parametrize("turbine", ["euler", "ieee"])
@pytest.mark.parametrize("T_e, rel", [(0.126, 1e-12), (0.1234, 1e-6)], ids=["on_grid", "off_grid"])
def test_constant_head_line_relation(fmu_path, turbine, T_e, rel):
    """h/q = -Z_0 tanh(s T_e) with a constant-head junction is, in time,
    (h(t) - h_j) + (h(t - 2T_e) - h_j) = -Z_0 (q(t) - q(t - 2T_e)), with h_j
    taken at t - T_e (exact for the lossless line; the tank's slow rise is
    kept in instead of assuming h_j = 1).

    On the grid (2 T_e a multiple of the 1 ms output) only rounding is
    left, which scales with the waves themselves (|h| + Z_0|q| ~ 6 here, and
    it accumulates over the ~100 round trips of the run), not with the
    transient; off the grid both the FMU's history and the check interpolate
    cubically on ~1 ms nodes, O(dt^4 h'''') ~ 1e-9 of the terms, and the
    kinks that the step puts at t_step + 2k T_e are masked (+/- 3 ms)."""
    dt, t_step, T_w = 1e-3, 0.1, 1.211
    params = dict(LOSSLESS, turbine_model=TURBINES[turbine], T_w=T_w, T_e=T_e)
    # omega_ref 1 -> 0.99: g moves at <= 0.036 pu/s, below the rate limit.
    t, s = simulate(fmu_path, ["h", "q", "g", "h_j"], 30.0, dt, params=params,
                    inputs=dict(P_g=0.6, omega_ref=1.0),
                    events={round(t_step / dt): dict(omega_ref=0.99)}, tolerance=1e-9)
    assert np.abs(np.diff(s["g"])).max() / dt < 0.05, "rate limit must stay inactive"
    Z_0 = T_w / T_e
    h_j = delayed(t, s["h_j"], T_e)
    lhs = (s["h"] - h_j) + (delayed(t, s["h"], 2 * T_e) - h_j)
    rhs = -Z_0 * (s["q"] - delayed(t, s["q"], 2 * T_e))
    kinks = t_step + 2 * T_e * np.arange(int(30.0 / (2 * T_e)) + 2)
    near = np.abs(t[:, None] - kinks[None, :]).min(axis=1) < 0.003
    ok = (t > 2 * T_e + 0.003) & ~near
    scale = np.abs(rhs[ok]).max()
    assert scale > 0.01, "the transient must be visible"
    res = np.abs(lhs - rhs)[ok].max()
    waves = (np.abs(s["h"]) + Z_0 * np.abs(s["q"])).max()
    bound = rel * (waves if T_e == 0.126 else scale)
    assert res < bound, f"residual {res:.3e} vs terms {scale:.3e}, waves {waves:.3e}"
