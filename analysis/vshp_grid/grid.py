"""The power system around the unit: ANDES's IEEE 14-bus case with a converter
unit at bus 8 (docs/model.md §14), stepped in chunks of one communication step.

The stock case `ieee14/ieee14_solar.xlsx` has the generator at bus 8 replaced by a
converter (REGCA1 + REECA1 + REPCA1). Here that converter is the grid side of the
hydropower unit: rated S_h = 100 MW (the system base, so unit pu = system pu), its
power-flow set-point is the unit's start point, and between chunks the master writes
the unit's power command into REECA1's `Pref0`. REPCA1's frequency control is off in
the stock data (Fflag = 0), so all frequency support comes from the unit.
"""

from __future__ import annotations

import logging
import warnings
from dataclasses import dataclass

import numpy as np

CASE = "ieee14/ieee14_solar.xlsx"
F_N = 60.0          # Hz
S_BASE = 100.0      # MVA, ANDES's system base
S_H = 100.0         # MW, the unit's rating
UNIT_BUS = 8
UNIT_PV = 5         # the static generator the converter REGCA1_1 stands on
UNIT_BUSFREQ = "BusFreq_unit"
LOAD_BUS9 = "PQ_6"  # the load at bus 9


@dataclass(frozen=True)
class Disturbance:
    """A step of constant-power load `amount_mw` at the load `load` at time `t`."""

    amount_mw: float = 30.0
    t: float = 2.0
    load: str = LOAD_BUS9


def _andes():
    import andes

    andes.config_logger(stream_level=logging.WARNING)
    return andes


class Grid:
    """One ANDES system, power flow solved, ready to step from t = 0.

    `p0` is the unit's initial power (pu of S_h). `disturbance` (or None) is
    scheduled as an ANDES Alter event, so it falls exactly on a step boundary.
    """

    def __init__(self, p0=0.6, disturbance: Disturbance | None = Disturbance(), dt=0.02):
        andes = _andes()
        with warnings.catch_warnings():
            # ANDES's spreadsheet reader calls pandas in ways pandas 3 deprecates.
            warnings.simplefilter("ignore", FutureWarning)
            warnings.simplefilter("ignore", DeprecationWarning)
            ss = andes.load(andes.get_case(CASE), setup=False, no_output=True,
                            default_config=True)
        ss.add("BusFreq", dict(idx=UNIT_BUSFREQ, bus=UNIT_BUS, Tf=0.02, Tw=0.02, fn=F_N))
        if disturbance is not None:
            ss.add("Alter", dict(model="PQ", dev=disturbance.load, src="Ppf", attr="v",
                                 method="+", amount=disturbance.amount_mw / S_BASE,
                                 t=disturbance.t))
        ss.setup()
        # The stock case trips a line at 1 s and recloses it at 1.1 s: not this study.
        ss.Toggle.u.v = [0] * ss.Toggle.n
        # Constant-power loads, so that a load step is a power step (ANDES's default
        # converts PQ loads to constant impedance for the dynamics).
        ss.PQ.config.p2p, ss.PQ.config.p2i, ss.PQ.config.p2z = 1.0, 0.0, 0.0
        ss.PV.set("p0", UNIT_PV, p0 * S_H / S_BASE, attr="v")
        ss.PV.set("pmax", UNIT_PV, max(2.0, ss.PV.get("pmax", UNIT_PV)), attr="v")
        if not ss.PFlow.run():
            raise RuntimeError("ANDES power flow did not converge")
        cfg = ss.TDS.config
        cfg.no_tqdm, cfg.save_every = 1, 0
        # A step a hair longer than the chunk: every chunk is one ANDES step, clipped
        # to the chunk's end, with no rounding micro-step after it.
        cfg.tstep = 1.001 * dt
        self.ss, self.dt, self.t = ss, dt, 0.0
        cfg.tf = 0.0
        ss.TDS.init()
        # Addresses of the dynamic-only variables exist from TDS.init on.
        self._f_addr = ss.BusFreq.f.a[list(ss.BusFreq.idx.v).index(UNIT_BUSFREQ)]
        self._pe_addr = ss.REGCA1.Pe.a[0]
        self._omega_addr = np.array(ss.GENROU.omega.a)
        self.M = np.array(ss.GENROU.M.v, dtype=float)
        self._gen = ss.REGCA1.idx.v[0]
        self.p0 = self.unit_power_command()

    def step(self, t_next):
        """Advance to `t_next` (one chunk)."""
        ss = self.ss
        ss.TDS.config.tf = t_next
        ss.TDS.run(no_summary=True)
        if ss.TDS.busted or abs(ss.dae.t - t_next) > 1e-9:
            raise RuntimeError(f"ANDES stopped at t = {float(ss.dae.t)} instead of {t_next}")
        self.t = t_next

    def set_unit_power(self, p):
        """The unit's power command (pu of S_h); ANDES routes it to REECA1's Pref0."""
        self.ss.RenGen.set_pref(self.ss, self._gen, p * S_H / S_BASE)

    def unit_power_command(self):
        return float(self.ss.RenGen.get_pref(self.ss, self._gen)) * S_BASE / S_H

    def unit_frequency(self):
        """Frequency measured at the unit's bus (pu), what the converter sees."""
        return float(self.ss.dae.y[self._f_addr])

    def unit_power(self):
        """Active power the converter injects at bus 8 (pu of S_h)."""
        return float(self.ss.dae.y[self._pe_addr]) * S_BASE / S_H

    def machine_speeds(self):
        return np.array(self.ss.dae.x[self._omega_addr], dtype=float)

    def coi_frequency(self):
        """Centre-of-inertia frequency (pu): the machine speeds weighted by M."""
        return float(self.M @ self.machine_speeds() / self.M.sum())

    def sample(self):
        """(f_coi, f_bus8, P_e at bus 8) now."""
        return self.coi_frequency(), self.unit_frequency(), self.unit_power()


def andes_alone(t_end=60.0, p0=0.6, disturbance: Disturbance | None = Disturbance(),
                tstep=None):
    """The same grid without any master: one uninterrupted ANDES run with its own
    time step (default 1/30 s), the converter holding its power-flow set-point.
    Returns (t, f_coi) at every ANDES step."""
    grid = Grid(p0, disturbance)
    ss = grid.ss
    ss.TDS.config.tstep = tstep or 1.0 / 30.0
    ss.TDS.config.save_every = 1
    ss.TDS.config.tf = t_end
    ss.TDS.run(no_summary=True)
    if abs(ss.dae.t - t_end) > 1e-9:
        raise RuntimeError(f"ANDES stopped at t = {float(ss.dae.t)}")
    ts = ss.dae.ts
    t = np.asarray(ts.t, dtype=float)
    w = np.asarray(ts.x, dtype=float)[:, grid._omega_addr]
    return t, w @ grid.M / grid.M.sum()
