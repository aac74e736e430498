"""Checks of the study against what the master does not compute itself: the unit's
energy balance, the undisturbed starts, ANDES run on its own, the coupling step,
the droop's steady share against the conventional unit, and the mapping of the
conventional unit's governor (docs/grid-study.md, Checks)."""

from __future__ import annotations

import numpy as np

from . import baseline, master
from .grid import andes_alone

# What the checks must meet (docs/grid-study.md states them with the results).
BOUNDS = {"drift_pu": 1e-6, "andes_alone_pu": 2e-4, "energy_relative": 1e-4,
          "coupling_nadir_hz": 1e-3, "coupling_rocof_relative": 0.02,
          "droop_vs_b0_hz": 3e-3}


def energy_balance(r) -> dict:
    """The shaft's energy balance d/dt(T_a*omega^2/2) = P_m - P_g, integrated: the
    change of kinetic energy against the trapezoidal integral of turbine power minus
    the power drawn (the injection at bus 8, which VSHP draws on a line between the
    communication points), both in pu*s. P_m is sampled, so the residual carries the
    trapezoidal error of P_m."""
    d = r.data
    ok = np.isfinite(d["omega"])
    t, w = d["t"][ok], d["omega"][ok]
    kinetic = 0.5 * r.spec.T_a * (w ** 2 - w[0] ** 2)
    net = d["P_m"][ok] - d["P_inj"][ok]
    work = np.concatenate([[0.0], np.cumsum(0.5 * (net[1:] + net[:-1]) * np.diff(t))])
    residual = kinetic - work
    scale = float(np.abs(kinetic).max())
    return {"max_residual_pu_s": float(np.abs(residual).max()),
            "max_kinetic_change_pu_s": scale,
            "relative": float(np.abs(residual).max() / scale) if scale > 0 else 0.0}


def drift(r) -> dict:
    """Largest deviation from the start of an undisturbed run, per quantity (pu)."""
    d = r.data
    keys = ["f_coi", "f_bus8", "P_inj", "omega", "P_m", "g"]
    keys += ["P_g", "P_e"] if r.spec.unit == "vshp" else []
    return {k: float(np.abs(d[k] - d[k][0]).max()) for k in keys}


def andes_alone_difference(r, tstep=None) -> float:
    """Largest |f_coi difference| (pu) between a run and ANDES alone (its own time step,
    one uninterrupted run), interpolated to the run's communication points."""
    t, f = andes_alone(float(r.data["t"][-1]), r.spec.p0, r.spec.event_obj(), tstep=tstep,
                       system=r.spec.grid_system())
    return float(np.abs(np.interp(r.data["t"], t, f) - r.data["f_coi"]).max())


def coupling(a, b) -> dict:
    """The same run at two coupling steps: nadir and RoCoF differences."""
    ma, mb = a.metrics(), b.metrics()
    return {"keys": [a.spec.key(), b.spec.key()],
            "nadir_difference_hz": abs(ma["nadir_hz"] - mb["nadir_hz"]),
            "rocof_relative": abs(ma["rocof_hz_s"] - mb["rocof_hz_s"]) / abs(mb["rocof_hz_s"])}


def steady_droop(r) -> dict:
    """The unit's steady power-frequency characteristic at the end of a run: K =
    -ΔP_inj/Δf (pu/pu, 20 = 5 % droop), and for a plant its opening's share."""
    d = r.data
    df = d["f_bus8"][-1] - 1.0
    dp = d["P_inj"][-1] - d["P_inj"][0]
    out = {"key": r.spec.key(), "f_end_hz": float(d["f_coi"][-1] * r.spec.grid_system().f_n),
           "K_pu": float(-dp / df) if df != 0 else None,
           "dP_pu": float(dp), "dg_pu": float(d["g"][-1] - d["g"][0])}
    if out["dg_pu"] != 0:
        out["dP_dg"] = float((d["P_m"][-1] - d["P_m"][0]) / out["dg_pu"])
    return out


def hygov_against_andes(r) -> dict:
    """The scipy HYGOV of vshp.grid.baseline driven by the speed ANDES's machine had
    in a B0 run, against the mechanical power ANDES's HYGOV gave."""
    d = r.data
    t = d["t"]
    par = baseline.hygov_parameters(r.spec.p0)
    omega = lambda tt: np.interp(tt, t, d["omega"])  # noqa: E731
    p = baseline.hygov_response(par, r.spec.p0, t, omega)
    return {"key": r.spec.key(), "max_difference_pu": float(np.abs(p - d["P_m"]).max()),
            "swing_pu": float(np.abs(d["P_m"] - d["P_m"][0]).max())}


def _core(results, unit, event, **kw):
    for r in results.values():
        s = r.spec
        if (s.unit == unit and s.event == event and s.T_a == master.T_A and s.p0 == master.P0
                and all(getattr(s, k) == v for k, v in kw.items())):
            return r
    return None


def all_checks(results, aux, h_eff, none_load_key) -> dict:
    c = {"bounds": BOUNDS}
    c["drift"] = {r.spec.unit: drift(r) for r in aux.values() if r.spec.event is None}
    none = aux[none_load_key]
    c["andes_alone"] = {"key": none_load_key,
                        "default_step": andes_alone_difference(none),
                        "same_step": andes_alone_difference(none, tstep=master.DT)}
    c["energy"] = {k: energy_balance(r) for k, r in results.items()
                   if r.spec.unit == "vshp" and not r.stalled}
    pairs = {}
    for r in aux.values():
        if r.spec.event == "trip":
            pairs.setdefault(r.spec.unit, {})[r.spec.dt] = r
    c["coupling"] = {u: coupling(p[0.01], p[0.02]) for u, p in pairs.items()}
    f_n = next(iter(results.values())).spec.grid_system().f_n if results else None
    droop = _core(results, "vshp", "trip", turbine_model=1, support="droop")
    b0 = _core(results, "B0", "trip")
    b1 = _core(results, "B1", "trip")
    if droop and b0:
        c["droop_vs_b0"] = {"vshp": steady_droop(droop), "B0": steady_droop(b0),
                            "difference_hz": abs(droop.data["f_coi"][-1]
                                                 - b0.data["f_coi"][-1]) * f_n}
    if b1 and b0:
        c["b1_vs_b0"] = {"B1": steady_droop(b1), "B0": steady_droop(b0),
                         "difference_hz": abs(b1.data["f_coi"][-1] - b0.data["f_coi"][-1]) * f_n}
    if b0 and b0.spec.key() in h_eff:
        c["h_eff_of_b0"] = {"H_eff_s": h_eff[b0.spec.key()][0], "H_s": b0.spec.T_a / 2}
    beyond = [r for r in results.values() if r.spec.support == "overload_beyond"]
    if beyond:
        r = beyond[0]
        c["stall"] = {"key": r.spec.key(), "stalled": r.stalled, "t_stop_s": r.t_stop,
                      "grid_t_end_s": float(r.data["t"][-1]),
                      "grid_finite": bool(np.all(np.isfinite(r.data["f_coi"]))),
                      "P_inj_after_stop_max": (float(np.abs(r.data["P_inj"][
                          r.data["t"] > r.t_stop + 0.5]).max()) if r.stalled else None)}
    return c
