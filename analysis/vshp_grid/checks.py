"""Checks of a run against things the master does not compute itself: the unit's
energy balance, the undisturbed start, and ANDES run on its own."""

from __future__ import annotations

import numpy as np

from . import master
from .grid import andes_alone


def energy_balance(r) -> dict:
    """The shaft's energy balance d/dt(T_a*omega^2/2) = P_m - P_g, integrated: the
    change of kinetic energy against the trapezoidal integral of turbine power minus
    converter power, both in pu*s (pu of the unit's rating times seconds).

    P_g is exact on the trapezoid (VSHP draws it on a line between the communication
    points); P_m is sampled, so the residual carries the trapezoidal error of P_m."""
    d = r.data
    t, w = d["t"], d["omega"]
    kinetic = 0.5 * r.T_a * (w ** 2 - w[0] ** 2)
    net = d["P_m"] - d["P_g"]
    work = np.concatenate([[0.0], np.cumsum(0.5 * (net[1:] + net[:-1]) * np.diff(t))])
    residual = kinetic - work
    scale = float(np.abs(kinetic).max())
    return {"max_residual_pu_s": float(np.abs(residual).max()),
            "max_kinetic_change_pu_s": scale,
            "relative": float(np.abs(residual).max() / scale) if scale > 0 else 0.0}


def drift(r) -> dict:
    """Largest deviation from the start of an undisturbed run, per quantity (pu)."""
    d = r.data
    return {k: float(np.abs(d[k] - d[k][0]).max())
            for k in ("f_coi", "f_bus8", "P_inj", "P_g", "P_e", "omega", "P_m", "g")}


def andes_alone_difference(r, tstep=None) -> float:
    """Largest |f_coi difference| (pu) between a run and ANDES alone (its own time step,
    one uninterrupted run), interpolated to the run's communication points."""
    dist, cfg = master.case_setup(r.case, r.turbine_model)
    t, f = andes_alone(float(r.data["t"][-1]), cfg.p0, dist, tstep=tstep)
    return float(np.abs(np.interp(r.data["t"], t, f) - r.data["f_coi"]).max())
