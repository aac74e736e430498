"""Energy bookkeeping of Euler + rigid penstock over a transient, in the plant
hydraulic base rho*g*Q_R*H_R (derivation in vshp.reference.euler_rigid_energy)."""

import numpy as np
import pytest

from vshp.reference import DEFAULTS, PENSTOCKS, TURBINES, euler_rigid_energy, simpson, simulate

NAMES = ["q_hr", "q_in", "q", "q_t", "kappa", "omega", "P_m", "x_st"]


# With the defaults the tiny tank (C_s = 0.099) carries so little flow that the
# throttle's loss is ~1e-11 of the throughput, below what the test resolves;
# a large tank behind a strong throttle makes it ~3e-6, so its sign (D3) and
# cube are checked too.
CASES = {"defaults": {}, "big_throttled_tank": dict(f_p0=10.0, C_s=1.0)}


@pytest.mark.parametrize("extra", CASES.values(), ids=CASES.keys())
def test_energy_balance_euler_rigid(fmu_path, extra):
    """int_0^T (reservoir - losses - generator) dt = E(T) - E(0).

    At tolerance 1e-10 with 1 ms steps the states are good to ~1e-10, so
    the balance holds to ~1e-10 of the throughput; Simpson's error on 1 ms
    samples of these smooth signals is far below that (the trapezoidal rule
    would leave ~1e-11 relative). Bound: 1e-9 of the throughput, while the
    loss integrals are ~1e-2 (tunnel, penstock), ~0.16 (turbine) and, in the
    throttled case, ~3e-6 (throttle) of it: a wrong sign or factor fails."""
    dt, stop = 1e-3, 60.0
    params = dict(turbine_model=TURBINES["euler"], penstock_model=PENSTOCKS["rigid"], **extra)
    _, s = simulate(fmu_path, NAMES, stop, dt, params=params, inputs=dict(P_g=0.6, omega_ref=1.0),
                    events={0: dict(P_g=0.7)}, tolerance=1e-10)
    assert s["kappa"].min() > 0.01, "the quasi-static floor must stay inactive"
    s["P_g"] = 0.7
    power_in, losses, generator, stored = euler_rigid_energy({**DEFAULTS, **extra}, s)
    throughput = simpson(power_in, dt)
    residual = simpson(power_in - losses - generator, dt) - (stored[-1] - stored[0])
    assert stored[-1] - stored[0] > 1e-3 * throughput, "the transient must move stored energy"
    assert abs(residual) < 1e-9 * throughput, (
        f"energy residual {residual:.3e} (throughput {throughput:.3f}, "
        f"losses {simpson(losses, dt):.4e}, stored change {stored[-1] - stored[0]:.4e})")
