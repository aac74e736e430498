"""The power system around the unit: ANDES's IEEE 14-bus case with the unit at
bus 8 (docs/grid-study.md), stepped in chunks of one communication step.

The unit at bus 8 is one of two kinds of grid device, each rated S_h = 100 MW (the
system base, so unit pu = system pu) and dispatched at `p0`:

- a converter (`Converter`): the stock case `ieee14/ieee14_solar.xlsx`, whose
  generator at bus 8 is a REGCA1 + REECA1 + REPCA1 converter. Between chunks the
  master writes the unit's power command into REECA1's `Pref0`; REECA1's current
  limit `Imax` is set to a realistic value, so that a fault is a fault. REPCA1's own
  frequency control is off in the stock data, so all support comes from the unit.
- a synchronous machine (`Machine`): the stock case `ieee14/ieee14_full.xlsx`, the
  same system with its GENROU at bus 8, the machine's inertia set to the unit's, and
  its governor either ANDES's HYGOV (the conventional unit, B0) or a pass-through of
  a mechanical power given from outside through `paux0` (the plant at fixed speed,
  B1, and the probe machine of the effective-inertia search);
- a pumping unit's grid side (`PumpLoad`): the converter case with its converter at
  zero power and a constant-power load at the same bus drawing what the unit absorbs.
  ANDES 2.0.0's REECA1 cannot absorb active power (its active-current floor `Ipmin`
  is a constant 0, recomputed at every initialisation), so the absorbed power goes
  through a load: the master writes the unit's command into the load's `Ppf` between
  chunks; the converter at zero power still holds the bus voltage.
"""

from __future__ import annotations

import logging
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import work_dir

# Generated files (the merged Nordic 44 case).
ROOT_TARGET = work_dir()
CONVERTER_CASE = "ieee14/ieee14_solar.xlsx"
MACHINE_CASE = "ieee14/ieee14_full.xlsx"
F_N = 60.0          # Hz
S_BASE = 100.0      # MVA, ANDES's system base
S_H = 100.0         # MW, the unit's rating
UNIT_BUS = 8
UNIT_PV = 5         # the static generator of bus 8
UNIT_GENROU = "GENROU_5"
UNIT_TGOV = "TGOV1_5"
UNIT_GOV = "GOV_unit"
SLACK_TGOV = "TGOV1_1"
UNIT_BUSFREQ = "BusFreq_unit"
LOAD_BUS9 = "PQ_6"
# A converter's current limit (pu of its rating): grid codes ask for 1.0-1.2 pu.
I_MAX = 1.2
# The lag of the pass-through governor (s): about one communication step, so that
# ANDES's trapezoidal rule sees a smooth input instead of a step every chunk.
T_PAUX = 0.02


@dataclass(frozen=True)
class Event:
    """The disturbance, at time `t`:

    - `load`: a step of constant-power load `amount_mw` at the load `load`;
    - `trip`: the synchronous generator `gen` is disconnected (its power, inertia and
      governor leave with it);
    - `fault`: a bolted three-phase fault at bus `bus`, cleared after `duration` s.
    """

    kind: str
    t: float = 2.0
    amount_mw: float = 30.0
    load: str = LOAD_BUS9
    gen: str = "GENROU_4"
    bus: int = 7
    duration: float = 0.15

    def add_to(self, ss, s_base=S_BASE):
        if self.kind == "load":
            ss.add("Alter", dict(model="PQ", dev=self.load, src="Ppf", attr="v",
                                 method="+", amount=self.amount_mw / s_base, t=self.t))
        elif self.kind == "trip":
            ss.add("Toggle", dict(model="GENROU", dev=self.gen, t=self.t))
        elif self.kind == "fault":
            ss.add("Fault", dict(bus=self.bus, tf=self.t, tc=self.t + self.duration,
                                 xf=1e-4, rf=0.0))
        else:
            raise ValueError(f"unknown event kind {self.kind!r}")

    def label(self) -> str:
        return {"load": f"+{self.amount_mw:g} MW load at bus 9",
                "trip": f"trip of {self.gen}",
                "fault": f"3-phase fault at bus {self.bus}, cleared after "
                         f"{1e3 * self.duration:.0f} ms"}[self.kind]


@dataclass(frozen=True)
class Converter:
    """The converter at bus 8 (the variable speed unit's grid side)."""

    i_max: float = I_MAX


@dataclass(frozen=True)
class PumpLoad(Converter):
    """A pumping unit at the unit bus: a constant-power load of the absorbed power
    (`p0` < 0 is the injection), beside its converter held at zero."""


PUMP_LOAD = "PQ_pump"


@dataclass(frozen=True)
class Machine:
    """A GENROU at bus 8 with inertia `M` = 2H = T_a (s). `governor`: "hygov" (ANDES's
    HYGOV with the parameters `hygov`) or "paux" (mechanical power from outside)."""

    M: float
    governor: str
    hygov: dict = field(default_factory=dict)


def _andes():
    import andes

    andes.config_logger(stream_level=logging.WARNING)
    return andes


def _load(andes, case):
    with warnings.catch_warnings():
        # ANDES's spreadsheet reader calls pandas in ways pandas 3 deprecates.
        warnings.simplefilter("ignore", FutureWarning)
        warnings.simplefilter("ignore", DeprecationWarning)
        return andes.load(andes.get_case(case), setup=False, no_output=True,
                          default_config=True)


class IEEE14:
    """ANDES's IEEE 14-bus case (60 Hz, 100 MVA base) with the unit at bus 8."""

    name = "ieee14"
    f_n = F_N
    s_base = S_BASE
    unit_bus = UNIT_BUS
    unit_genrou = UNIT_GENROU
    unit_pv = UNIT_PV
    label = "IEEE 14-bus (60 Hz)"
    # The unit pumping at |p0| is 26 % of this system's load more than generating
    # at |p0|; its 100 MVA slack machine cannot carry it. The system's other loads
    # go down by as much (Grid), so that its machines have the dispatch of the unit
    # generating at |p0|: the two modes are compared on the same machines.
    pump_balance = True

    def load(self, andes, machine: bool):
        return _load(andes, MACHINE_CASE if machine else CONVERTER_CASE)

    def prepare(self, ss, unit):
        """Changes to the stock case before setup."""
        if isinstance(unit, Machine):
            # The bus-8 machine's stock TGOV1 off (out of service its states start at
            # 0: a lower limit above 0 would make its initialisation inconsistent).
            ss.TGOV1.set("u", UNIT_TGOV, 0, attr="v")
            ss.TGOV1.set("VMIN", UNIT_TGOV, 0.0, attr="v")
        # The slack machine's governor has a minimum of 0.3 pu; the slack gives up what
        # the unit is dispatched above the stock case, which at P0 = 0.9 is below it.
        # Its minimum at 0 keeps every dispatch's start consistent.
        ss.TGOV1.set("VMIN", SLACK_TGOV, 0.0, attr="v")

    def after_setup(self, ss):
        # The stock converter case trips a line at 1 s and recloses it at 1.1 s.
        for k, dev in enumerate(ss.Toggle.dev.v):
            if dev == "Line_1":
                ss.Toggle.u.v[k] = 0

    def dispatch(self, ss, p0):
        ss.PV.set("p0", UNIT_PV, p0 * S_H / S_BASE, attr="v")
        ss.PV.set("pmax", UNIT_PV, max(2.0, ss.PV.get("pmax", UNIT_PV)), attr="v")


def _balance_loads(ss, p_less):
    """Every PQ load scaled (P and Q alike) so that their active power falls by
    `p_less` (system base)."""
    total = float(np.sum(ss.PQ.p0.v))
    scale = 1.0 - p_less / total
    if scale <= 0:
        raise ValueError(f"the loads ({total} pu) cannot fall by {p_less} pu")
    for name in ("p0", "q0"):
        par = getattr(ss.PQ, name)
        par.v[:] = np.asarray(par.v, dtype=float) * scale


class Grid:
    """One ANDES system (`system`, default the IEEE 14-bus case) with the unit `unit`
    (Converter or Machine), power flow solved, ready to step from t = 0. `p0` is the
    unit's dispatch (pu of S_h); `event` (or None) is scheduled as an ANDES event, so
    it falls on a step boundary."""

    def __init__(self, unit, p0=0.6, event: Event | None = None, dt=0.02, system=None):
        andes = _andes()
        self.unit = unit
        self.system = system = system or IEEE14()
        self.f_n, self._pu = system.f_n, S_H / system.s_base
        machine = isinstance(unit, Machine)
        pump = isinstance(unit, PumpLoad)
        if pump and event is not None and event.kind == "fault":
            # A fault's loads are constant current (below): the load would not hold
            # the power the master writes.
            raise ValueError("a pumping unit's load is constant power: no fault event")
        ss = system.load(andes, machine)
        system.prepare(ss, unit)
        if p0 < 0 and system.pump_balance:
            # A pumping unit (a converter's load, or a motor) as 2|p0| more load.
            _balance_loads(ss, -2.0 * p0 * self._pu)
        if pump:
            ss.add("PQ", dict(idx=PUMP_LOAD, bus=system.unit_bus, p0=-p0 * self._pu, q0=0.0,
                              Vn=ss.Bus.get("Vn", system.unit_bus)))
            # The converter at zero power must absorb the reactive power its bus
            # needs: its reactive-current floor Iolim at ANDES's default, -1.5 (the
            # stock IEEE 14-bus data's 0 clamps it at the start).
            k = list(ss.REGCA1.bus.v).index(system.unit_bus)
            ss.REGCA1.set("Iolim", ss.REGCA1.idx.v[k], -1.5, attr="v")
        ss.add("BusFreq", dict(idx=UNIT_BUSFREQ, bus=system.unit_bus, Tf=0.02, Tw=0.02,
                               fn=system.f_n))
        if machine:
            self._add_governor(ss, unit, system.unit_genrou)
        if event is not None:
            event.add_to(ss, system.s_base)
        # Before setup: ANDES derives its constant services (the converter's
        # current-limit curves) from the parameters there.
        if machine:
            ss.GENROU.set("M", system.unit_genrou, unit.M, attr="v")
        else:
            # The voltage-dependent current limits flat at the same value (the stock
            # tables reach 10 pu).
            reec = ss.REECA1.idx.v[0]
            for name in ("Imax", "Iq1", "Iq2", "Iq3", "Iq4", "Ip1", "Ip2", "Ip3", "Ip4"):
                ss.REECA1.set(name, reec, unit.i_max, attr="v")
        ss.setup()
        system.after_setup(ss)
        # Constant-power loads, so that a load step is a power step (ANDES's default
        # converts PQ loads to constant impedance for the dynamics); constant current
        # for a fault, since a constant power has no solution near zero voltage.
        ss.PQ.config.p2p, ss.PQ.config.p2i, ss.PQ.config.p2z = (
            (0.0, 1.0, 0.0) if event is not None and event.kind == "fault" else (1.0, 0.0, 0.0))
        system.dispatch(ss, p0)
        if pump:
            # The host's share as for any dispatch; the converter itself at zero.
            ss.PV.set("p0", system.unit_pv, 0.0, attr="v")
        if not ss.PFlow.run():
            raise RuntimeError("ANDES power flow did not converge")
        cfg = ss.TDS.config
        cfg.no_tqdm, cfg.save_every = 1, 0
        # ANDES's angle-separation check also counts a tripped machine's angle.
        cfg.criteria = 0
        # A step a hair longer than the chunk: every chunk is one ANDES step, clipped
        # to the chunk's end, with no rounding micro-step after it.
        cfg.tstep = 1.001 * dt
        self.ss, self.dt, self.t = ss, dt, 0.0
        cfg.tf = 0.0
        ss.TDS.init()
        # Addresses of the dynamic-only variables exist from TDS.init on.
        self._f_addr = ss.BusFreq.f.a[list(ss.BusFreq.idx.v).index(UNIT_BUSFREQ)]
        self._omega_addr = np.array(ss.GENROU.omega.a)
        # The machines' M on the system base (ANDES converts it at setup).
        self.M = np.array(ss.GENROU.M.v, dtype=float)
        self._load = None
        if machine:
            k = list(ss.GENROU.idx.v).index(system.unit_genrou)
            self._pe_addr = ss.GENROU.Pe.a[k]
            self._unit_omega_addr = ss.GENROU.omega.a[k]
            gov = ss.HYGOV if unit.governor == "hygov" else ss.TGOV1N
            self._gov, self._gov_k = gov, list(gov.idx.v).index(UNIT_GOV)
            self.p0 = float(ss.dae.y[self._pe_addr]) / self._pu
        else:
            k = list(ss.REGCA1.bus.v).index(system.unit_bus)
            self._pe_addr = ss.REGCA1.Pe.a[k]
            self._gen = ss.REGCA1.idx.v[k]
            if pump:
                self._load = list(ss.PQ.idx.v).index(PUMP_LOAD)
            self.p0 = self.unit_power_command()

    @staticmethod
    def _add_governor(ss, unit: Machine, syn):
        """The unit machine's governor. (ANDES's HYGOV holds gate, flow and power in
        the system base: hygov_outputs converts them back.)"""
        if unit.governor == "hygov":
            ss.add("HYGOV", dict(idx=UNIT_GOV, syn=syn, **unit.hygov))
        elif unit.governor == "paux":
            # Droop gain 1e-6 (R = 1e6): the output is pref + paux through one short
            # lag, the lead-lag a unit gain (T2 = T3), limits out of the way.
            ss.add("TGOV1N", dict(idx=UNIT_GOV, syn=syn, R=1e6, T1=T_PAUX,
                                  T2=1.0, T3=1.0, VMAX=10.0, VMIN=-10.0, Dt=0.0))
        else:
            raise ValueError(f"unknown governor {unit.governor!r}")

    def step(self, t_next):
        """Advance to `t_next` (one chunk)."""
        ss = self.ss
        ss.TDS.config.tf = t_next
        ss.TDS.run(no_summary=True)
        if ss.TDS.busted or abs(ss.dae.t - t_next) > 1e-9:
            raise RuntimeError(f"ANDES stopped at t = {float(ss.dae.t)} instead of {t_next}")
        self.t = t_next

    def set_unit_power(self, p):
        """The converter's power command (pu of S_h), into REECA1's Pref0; a pumping
        unit's (negative) into its load's Ppf."""
        if self._load is None:
            self.ss.RenGen.set_pref(self.ss, self._gen, p * self._pu)
        else:
            self.ss.PQ.Ppf.v[self._load] = -p * self._pu

    def unit_power_command(self):
        if self._load is not None:
            return -float(self.ss.PQ.Ppf.v[self._load]) / self._pu
        return float(self.ss.RenGen.get_pref(self.ss, self._gen)) / self._pu

    def set_mechanical_power(self, p):
        """The bus-8 machine's mechanical power (pu of S_h) through its pass-through
        governor: `paux0` is what it adds to the dispatch."""
        self.set_governor_aux((p - self.p0) * self._pu)

    def set_governor_aux(self, paux):
        """The unit machine's governor's auxiliary input `paux0` (its own units)."""
        self._gov.paux0.v[self._gov_k] = paux

    def unit_frequency(self):
        """Frequency measured at the unit's bus (pu), what the converter sees."""
        return float(self.ss.dae.y[self._f_addr])

    def unit_power(self):
        """Active power the unit injects at its bus (pu of S_h); a pumping unit's
        load draws its Ppf (constant power), the converter beside it ~0."""
        p = float(self.ss.dae.y[self._pe_addr])
        if self._load is not None:
            p -= float(self.ss.PQ.Ppf.v[self._load])
        return p / self._pu

    def machine_speed(self):
        """The bus-8 machine's speed (pu)."""
        return float(self.ss.dae.x[self._unit_omega_addr])

    def _var(self, var):
        v = self.ss.dae.x if var.v_code == "x" else self.ss.dae.y
        return float(v[var.a[self._gov_k]])

    def hygov_outputs(self) -> dict:
        """The conventional unit's speed, mechanical power, gate, flow and head (pu of
        its own rating), named as VSHP's outputs."""
        gov = self._gov
        return {"omega": self.machine_speed(), "P_m": self._var(gov.pout) / self._pu,
                "g": self._var(gov.LAG_y) / self._pu, "q": self._var(gov.q_y) / self._pu,
                "h": self._var(gov.h)}

    def coi_frequency(self):
        """Centre-of-inertia frequency (pu): the speeds of the machines in service
        weighted by their M on the system base (a tripped machine leaves the sum)."""
        w = self.M * np.asarray(self.ss.GENROU.u.v, dtype=float)
        return float(w @ np.asarray(self.ss.dae.x[self._omega_addr]) / w.sum())

    def sample(self):
        """(f_coi, f_bus8, P_inj at bus 8) now."""
        return self.coi_frequency(), self.unit_frequency(), self.unit_power()


def andes_alone(t_end=60.0, p0=0.6, event: Event | None = None, tstep=None, system=None):
    """The converter grid without any master: one uninterrupted ANDES run with its own
    time step (default 1/30 s), the converter holding its power-flow set-point.
    Returns (t, f_coi) at every ANDES step."""
    grid = Grid(Converter(), p0, event, system=system)
    ss = grid.ss
    ss.TDS.config.tstep = tstep or 1.0 / 30.0
    ss.TDS.config.save_every = 1
    ss.TDS.config.tf = t_end
    ss.TDS.run(no_summary=True)
    if abs(ss.dae.t - t_end) > 1e-9:
        raise RuntimeError(f"ANDES stopped at t = {float(ss.dae.t)}")
    t = np.asarray(ss.dae.ts.t, dtype=float)
    w = np.asarray(ss.dae.ts.x, dtype=float)[:, grid._omega_addr]
    # As Grid.coi_frequency: a tripped machine leaves the sum at the trip.
    after = grid.M * np.asarray(ss.GENROU.u.v, dtype=float)
    f_all, f_after = w @ grid.M / grid.M.sum(), w @ after / after.sum()
    if event is None or event.kind != "trip":
        return t, f_all
    return t, np.where(t < event.t, f_all, f_after)
