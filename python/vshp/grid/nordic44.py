"""The 50 Hz hydro-dominated system: ANDES's Nordic 44-bus case (`nordic44/N44_BC.raw`
+ `.dyr`, 1000 MVA base) with the unit at TRONDHEIM (bus 6500, Norway NO3) in place
of one of the four HYGOV hydro units there (docs/grid-study-50hz.md, "The system").

What it takes to run the stock case in ANDES 2.0.0, each for a reason found in it:

1. One generator per bus: ANDES's power flow cannot have two PV (or Slack)
   generators on one bus, and the case has 80 machines on 18 buses. The parallel
   machines of a bus (identical data) become one equivalent with the ratings and
   dispatch summed, written as a merged raw/dyr pair.
2. Line bases: ANDES's PSS/E reader leaves lines at Sn = 100 MVA while their data are
   on the 1000 MVA base (x 10 times too large): every line's Sn is set to 1000 MVA.
   This is why the stock case's power flow diverged.
3. The line-end shunts of four branches, which the reader drops, as Shunt devices.
4. 50 Hz: machines and lines come in at 60 Hz.
5. Exciters: IEEET2 (not supported) as IEEET1 with the same data; SCRX, which ANDES
   maps to SEXS without its data, gets its data.
6. Damping: the case's PSS (STAB2A) is not supported; without one, a 0.40 Hz
   inter-area mode driven by the hydro governors is unstable (a trip ends in collapse
   at ~50 s). A generic speed-input IEEEST on every machine damps it (least damped
   mode 0.39 Hz, 5.3 %).
7. HYGOV's integrator: ANDES 2.0.0 computes r*T_r but never uses it (the gate
   integrator has gain 1/s in the system base); the system's own hydro units get
   PSS/E's time constant r*T_r, read by ANDES at TDS.init.
8. The unit: a new bus behind a 100 MVA step-up transformer to TRONDHEIM; the host
   equivalent keeps 3 of its 4 units and the bus total (805 MW - the unit's dispatch).
   Its converter takes the data of ANDES's IEEE 14-bus solar case with two changes:
   REGCA1's Lvpnt1 1.0 -> 0.8 (at 1.0 the active current is cut below 1.0 pu voltage,
   and the bus sags to 0.95 pu in the trip) and Iolim 0 -> -1.5 (ANDES's default; at 0
   the converter cannot absorb the reactive power the bus needs at low dispatch).
"""

from __future__ import annotations

import os
import pathlib
import re
import warnings

import numpy as np

from .grid import ROOT_TARGET, Event, Machine

F_N = 50.0
S_BASE = 1000.0
S_H = 100.0
HOST_BUS = 6500           # TRONDHEIM: 4 x 201.25 MW HYGOV units (GENSAL, 1100 MVA)
HOST_UNITS, HOST_UNIT_MW = 4, 201.25
UNIT_BUS = 6510
UNIT_PV = "PV_unit"
UNIT_GENROU = "GENROU_unit"
TRIP_BUS = 7100           # OULU (Finland): 3 x 450 MW hydro
IEEET2_BUSES = (3000, 7000)
# The line-end shunts (GI, BI, GJ, BJ, system base) of the raw's branches.
LINE_SHUNTS = [(5101, 5501, 0.0223, -0.9744, -0.0216, 0.9744),
               (5102, 6001, 0.0002, 0.0001, 0.0002, -0.0001),
               (5401, 6001, -0.0002, -0.0005, 0.0002, 0.0005),
               (5500, 5603, 0.0003, 0.0013, -0.0003, -0.0013)]
# Speed input, washout 1 s, two lead-lags 0.35/0.05 s, gain 20, output +-0.05: chosen
# by an eigenvalue scan (gain 5-30, lead 0.1-1.5 s, lag 0.02-0.1 s, washout 1-10 s).
PSS = dict(MODE=1, A1=0.01, A2=1e-4, A3=0, A4=0, A5=0, A6=0, T1=0.35, T2=0.05,
           T3=0.35, T4=0.05, T5=1.0, T6=1.0, KS=20.0, LSMAX=0.05, LSMIN=-0.05,
           VCU=0, VCL=0)
IEEET1 = dict(TR=0.02, KA=729.0, TA=0.04, VRMAX=5.32, VRMIN=-4.05, KE=1.0, TE=0.44,
              KF=0.0667, TF=2.0, E1=6.5, SE1=0.054, E2=8.0, SE2=0.202)
REGCA1 = dict(Tg=0.1, Rrpwr=999, Brkpt=0.8, Zerox=0.5, Lvplsw=1.0, Lvpl1=1,
              Volim=1.2, Lvpnt1=0.8, Lvpnt0=0.4, Iolim=-1.5, Tfltr=0.1, Khv=0.7,
              Iqrmax=999, Iqrmin=-999, Accel=0)
REECA1 = dict(PFFLAG=0, VFLAG=0, QFLAG=0, PFLAG=0, PQFLAG=0, Vdip=0.8, Vup=1.1,
              Trv=0.02, dbd1=-0.02, dbd2=0.02, Kqv=20, Iqh1=999, Iql1=-999,
              Vref0=1.0, Iqfrz=0, Thld=-2, Thld2=1, Tp=0.02, QMax=999, QMin=-999,
              VMAX=999, VMIN=-999, Kqp=1, Kqi=0.1, Kvp=1, Kvi=0.1, Vref1=1.0,
              Tiq=0.02, dPmax=999, dPmin=-999, PMAX=999, PMIN=-999, Tpord=0.02,
              Vq1=0.2, Vq2=0.4, Vq3=0.8, Vq4=1, Vp1=0.2, Vp2=0.4, Vp3=0.8, Vp4=1)
# The unit machine's per-unit data: the host's (GENSAL read as GENROU).
GEN_KEYS = ("ra", "xl", "xd1", "S10", "S12", "xd", "xq", "xd2", "xq1", "xq2",
            "Td10", "Td20", "Tq10", "Tq20")
EXC_KEYS = ("TATB", "TB", "K", "TE", "EMIN", "EMAX")


def _records(text):
    """The dyr's records (each ends with '/')."""
    recs, cur = [], []
    for line in text.splitlines():
        if line.strip():
            cur.append(line)
            if "/" in line:
                recs.append("\n".join(cur))
                cur = []
    return recs


def merged_case(andes) -> tuple[str, str]:
    """The case with one machine per bus (raw: PG, QG summed, QT, QB, MBASE, PT, PB
    summed over the bus's machines, the host's over the units it keeps; dyr: machine
    '1''s records, per unit so the same for the equivalent), written once."""
    out = ROOT_TARGET / "nordic44"
    raw_out, dyr_out = out / "N44_merged.raw", out / "N44_merged.dyr"
    if raw_out.is_file() and dyr_out.is_file():
        return str(raw_out), str(dyr_out)
    out.mkdir(parents=True, exist_ok=True)
    raw = pathlib.Path(andes.get_case("nordic44/N44_BC.raw")).read_text().splitlines()
    i0 = next(i for i, line in enumerate(raw) if "BEGIN GENERATOR DATA" in line) + 1
    i1 = next(i for i, line in enumerate(raw) if "END OF GENERATOR DATA" in line)
    groups: dict[int, list] = {}
    for line in raw[i0:i1]:
        f = [x.strip() for x in line.split(",")]
        groups.setdefault(int(f[0]), []).append(f)
    merged = []
    for bus, rows in groups.items():
        f = list(rows[0])
        n = len(rows) - 1 if bus == HOST_BUS else len(rows)
        for k in (2, 3):
            f[k] = f"{sum(float(r[k]) for r in rows):.4f}"
        for k in (4, 5, 8, 16, 17):
            f[k] = f"{float(rows[0][k]) * n:.4f}"
        f[1] = "'1 '"
        merged.append("  " + ",".join(f))
    dyr = pathlib.Path(andes.get_case("nordic44/N44_BC.dyr")).read_text()
    keep = []
    for rec in _records(dyr):
        m = re.match(r"\s*(\d+)\s+'(\w+)'\s+(\S+)", rec)
        if m.group(3).strip("'") == "1" and m.group(2) not in ("STAB2A", "IEEET2"):
            keep.append(rec)
    # Written under temporary names and renamed: parallel runs may race here.
    for path, text in ((raw_out, "\n".join(raw[:i0] + merged + raw[i1:]) + "\n"),
                       (dyr_out, "\n".join(keep) + "\n")):
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(text)
        tmp.replace(path)
    return str(raw_out), str(dyr_out)


def scrx_data(andes) -> dict:
    """{bus: SEXS parameters} from the dyr's SCRX records."""
    out = {}
    for rec in _records(pathlib.Path(andes.get_case("nordic44/N44_BC.dyr")).read_text()):
        tok = rec.replace("/", " ").split()
        if tok[1].strip("'") == "SCRX" and tok[2].strip("'") == "1":
            out[int(tok[0])] = dict(zip(EXC_KEYS, map(float, tok[3:9])))
    return out


def _genrou_at(ss, bus):
    return ss.GENROU.idx.v[list(ss.GENROU.bus.v).index(bus)]


def _exciter_of(ss, syn):
    for mdl in (ss.SEXS, ss.IEEET1):
        if syn in mdl.syn.v:
            return mdl.idx.v[list(mdl.syn.v).index(syn)]
    raise KeyError(syn)


class _HygovIntegrator:
    """The time constant of HYGOV's gate integrator (state `gtpos`), per device, read
    by ANDES at TDS.init: PSS/E's r*T_r for the system's own units; S_base/S_n for the
    unit's, whose gate ANDES holds in the system base: 1/s on its own base, as ANDES
    gives it in the IEEE 14-bus case (whose base is the unit's rating)."""

    def __init__(self, hygov, unit_gov):
        self.hygov, self.unit_gov = hygov, unit_gov

    @property
    def v(self):
        h = self.hygov
        rt = np.asarray(h.r.v, dtype=float) * np.asarray(h.Tr.v, dtype=float)
        return np.array([S_BASE / S_H if i == self.unit_gov else rt[k]
                         for k, i in enumerate(h.idx.v)])


class Nordic44:
    name = "nordic44"
    f_n = F_N
    s_base = S_BASE
    unit_bus = UNIT_BUS
    unit_genrou = UNIT_GENROU
    unit_pv = UNIT_PV
    # A pumping unit's 90 MW is 0.2 % of this system's load: the host and the slack
    # take it, as for any dispatch.
    pump_balance = False
    label = "Nordic 44-bus (50 Hz)"
    # OULU's equivalent, 1350 MW, the largest loss whose nadir (49.65 Hz with no
    # support) is below FFR's 49.7 Hz activation; GENROU_13 in the merged case.
    EVENTS = {"trip": Event("trip", gen="GENROU_13")}
    trip_mw = 1350.1

    def load(self, andes, machine: bool):
        raw, dyr = merged_case(andes)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ss = andes.load(raw, addfile=dyr, setup=False, no_output=True,
                            default_config=True)
        self._scrx = scrx_data(andes)
        return ss

    def prepare(self, ss, unit):
        for par, val in ((ss.Line.Sn, S_BASE), (ss.Line.fn, F_N), (ss.GENROU.fn, F_N)):
            par.v[:] = [val] * len(par.v)
        gbus = dict(zip(ss.GENROU.idx.v, ss.GENROU.bus.v))
        for k, syn in enumerate(ss.SEXS.syn.v):
            for name, val in self._scrx.get(gbus[syn], {}).items():
                getattr(ss.SEXS, name).v[k] = val
        for b1, b2, gi, bi, gj, bj in LINE_SHUNTS:
            for bus, g, b in ((b1, gi, bi), (b2, gj, bj)):
                ss.add("Shunt", dict(bus=bus, Sn=S_BASE, Vn=ss.Bus.get("Vn", bus), g=g, b=b,
                                     fn=F_N))
        for bus in IEEET2_BUSES:
            ss.add("IEEET1", dict(syn=_genrou_at(ss, bus), **IEEET1))
        for bus in sorted(set(gbus.values())):
            # Its own frequency meter at 50 Hz (IEEEST would add one at 60 Hz).
            bf = ss.add("BusFreq", dict(bus=bus, fn=F_N))
            ss.add("IEEEST", dict(avr=_exciter_of(ss, _genrou_at(ss, bus)), busf=bf, **PSS))
        vn = ss.Bus.get("Vn", HOST_BUS)
        ss.add("Bus", dict(idx=UNIT_BUS, name="VSHP_UNIT", Vn=vn, v0=1.0,
                           a0=ss.Bus.get("a0", HOST_BUS), area=ss.Bus.get("area", HOST_BUS),
                           zone=ss.Bus.get("zone", HOST_BUS)))
        ss.add("Line", dict(idx="Line_unit", bus1=HOST_BUS, bus2=UNIT_BUS, Sn=S_H, Vn1=vn,
                            Vn2=vn, r=0.003, x=0.12, b=0.0, trans=1, tap=1.0, fn=F_N))
        machine = isinstance(unit, Machine)
        ss.add("PV", dict(idx=UNIT_PV, name=UNIT_PV, bus=UNIT_BUS, Sn=S_H, Vn=vn, p0=0.0,
                          q0=0.0, v0=1.0, pmax=S_H / S_BASE, pmin=0.0,
                          qmax=0.6 * S_H / S_BASE, qmin=-0.6 * S_H / S_BASE, ra=0.0,
                          xs=0.23 if machine else 0.12))
        host = _genrou_at(ss, HOST_BUS)
        if machine:
            kg = list(ss.GENROU.idx.v).index(host)
            ss.add("GENROU", dict(idx=UNIT_GENROU, bus=UNIT_BUS, gen=UNIT_PV, Sn=S_H, Vn=vn,
                                  fn=F_N, M=unit.M, D=0.0,
                                  **{k: getattr(ss.GENROU, k).v[kg] for k in GEN_KEYS}))
            ke = list(ss.SEXS.syn.v).index(host)
            ss.add("SEXS", dict(idx="EXC_unit", syn=UNIT_GENROU,
                                **{k: getattr(ss.SEXS, k).v[ke] for k in EXC_KEYS}))
        else:
            ss.add("REGCA1", dict(idx="REGCA1_unit", bus=UNIT_BUS, gen=UNIT_PV, Sn=S_H,
                                  **REGCA1))
            # Its current limits as grid.Grid sets them for every system.
            ss.add("REECA1", dict(idx="REECA1_unit", reg="REGCA1_unit", **REECA1))

    def after_setup(self, ss):
        from .grid import UNIT_GOV

        ss.HYGOV.gtpos.t_const = _HygovIntegrator(ss.HYGOV, UNIT_GOV)

    def dispatch(self, ss, p0):
        ss.PV.set("p0", UNIT_PV, p0 * S_H / S_BASE, attr="v")
        host = next(i for i, b in zip(ss.PV.idx.v, ss.PV.bus.v) if b == HOST_BUS)
        ss.PV.set("p0", host, (HOST_UNITS * HOST_UNIT_MW - p0 * S_H) / S_BASE, attr="v")
