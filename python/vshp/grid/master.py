"""The single-process co-simulation master: ANDES (vshp.grid.grid) and the unit at
bus 8, exchanging every `dt` = 20 ms (docs/grid-study.md). Three units, each rated
100 MW and dispatched at `p0`:

- `vshp`: the variable speed unit, converter FMU + VSHP.fmu (vshp.grid.unit). One
  communication step t_k -> t_k+1: the converter steps with f(t_k); its P_e(t_k+1)
  goes into REECA1's Pref0 and ANDES steps; VSHP then steps drawing the power ANDES
  reports injected, on its line from t_k to t_k+1.
- `B0`: the conventional fixed-speed unit of ANDES's own library, GENROU + HYGOV
  (vshp.grid.baseline's mapping of the plant).
- `B1`: the same plant at fixed speed: VSHP.fmu with the external shaft and a
  permanent droop, under the GENROU at bus 8. ANDES steps with the mechanical power
  VSHP gave, extrapolated to the middle of the step; VSHP then steps on the line of
  the machine's speed from t_k to t_k+1.
- `pump_fixed`: a fixed-speed pump at bus 8: the same machine pumping (VSHP.fmu in
  pump mode with the external shaft) on a synchronous motor, the GENROU at bus 8,
  turning at its synchronous speed `pump_sync_speed` (where it absorbs the dispatch
  at rated frequency) times the machine's speed, as B1 couples them. Its power
  follows the frequency by the pump's characteristic and the rotor's inertia alone:
  uncontrolled, nothing sets it.

The variable speed unit also pumps (VSHP's `operating_mode` 2, `p0` < 0: the
absorbed power); its grid side is then a load (vshp.grid.grid.PumpLoad).

A stall (VSHP's fmi2Discard) ends the unit, not the grid: from the last time both
sides reached, the unit's power is zero (the unit trips) and the grid runs on.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..fmu import CoSimulation, step_or_discard
from . import baseline
from .grid import IEEE14, Converter, Event, Grid, Machine, PumpLoad
from .unit import CONVERTER_OUTPUTS, PLANT_OUTPUTS, Stop, Unit, UnitConfig

DT = 0.02
T_END = 120.0
P0 = 0.6
T_A = 6.0
TURBINE_MODELS = {1: "Euler", 2: "IEEE", 3: "Hygov", 4: "Linearised"}
UNITS = ("vshp", "B0", "B1")
FIXED_PUMP = "pump_fixed"
# Pumping: VSHP's operating_mode, and the study's absorbed power (pu, as the injection).
PUMPING = 2
PUMP_PLANT = (("operating_mode", PUMPING),)
P_PUMP = -0.9

EVENTS = {
    # A 40 MW unit (GENROU_2, H = 6.5 s) leaves: the largest single loss the system
    # rides through above its protection limit with no support from the unit.
    "trip": Event("trip", gen="GENROU_2"),
    "load": Event("load", amount_mw=30.0),
    "fault": Event("fault", bus=7, duration=0.15),
}
# The unit's speed guard and the protection limit the trip is sized against.
OMEGA_GUARD = 0.9
F_PROTECTION_HZ = 59.3

# The converter's support, per case. Virtual inertia is the inertia constant the rotor
# really has (H_v = T_a/2), on a frequency filtered over 0.2 s: the bus frequency
# swings for ~0.1 s after an event (the voltage angle jumps), and its derivative
# through the default 20 ms filter first pushes the power the wrong way.
T_F_INERTIA = 0.2
K_F_OVERLOAD = 100.0


def converter_setup(support: str, T_a: float, ffr: float = 0.0) -> tuple[dict, bool]:
    """(converter parameters, P_avail connected) of a support case; `ffr` is the
    capacity of the FFR case (pu)."""
    if support == "ffr":
        return {"K_f": 0.0, "H_v": 0.0, "P_ffr": ffr, "t_ffr_hold": FFR_HOLD_S}, True
    if support == "none":
        return {"K_f": 0.0, "H_v": 0.0}, True
    if support == "droop":
        return {"K_f": 20.0, "H_v": 0.0}, True
    if support == "droop_inertia":
        return {"K_f": 20.0, "H_v": T_a / 2, "T_f": T_F_INERTIA}, True
    # A 1 % droop asks for more than the turbine has: within the declared capability
    # (P_avail bounds the sustained part, the guard on) and beyond it (neither).
    if support == "overload_capability":
        return {"K_f": K_F_OVERLOAD, "H_v": 0.0}, True
    if support == "overload_beyond":
        return {"K_f": K_F_OVERLOAD, "H_v": 0.0, "omega_trip": 0.0}, False
    raise ValueError(f"unknown support {support!r}")


SUPPORTS = ("none", "droop", "droop_inertia")
# The FFR's hold from its trigger: the product's 5 s at full power plus up to 1 s of
# activation.
FFR_HOLD_S = 6.0


SYSTEMS = ("ieee14", "nordic44")


def system_class(name: str):
    """The power system of the study called `name`."""
    if name == "ieee14":
        return IEEE14
    if name == "nordic44":
        from .nordic44 import Nordic44

        return Nordic44
    raise ValueError(f"unknown system {name!r}")


def system_events(system: str) -> dict:
    return EVENTS if system == "ieee14" else system_class(system).EVENTS
OVERLOADS = ("overload_capability", "overload_beyond")


@dataclass(frozen=True)
class Spec:
    """One run. `turbine_model` is VSHP's (vshp and B1); `support` the converter's
    case (vshp only)."""

    unit: str = "vshp"
    turbine_model: int = 1
    support: str = "droop"
    event: str | None = "trip"
    T_a: float = T_A
    p0: float = P0
    t_end: float = T_END
    dt: float = DT
    plant: tuple = ()          # further VSHP parameters, as (name, value) pairs
    system: str = "ieee14"
    conv: tuple = ()           # converter parameters over the support case's
    ffr: float = 0.0           # FFR capacity (pu): the converter's, or B0's relay

    def key(self) -> str:
        unit = (f"vshp-{TURBINE_MODELS[self.turbine_model].lower()}-{self.support}"
                if self.unit == "vshp" else
                f"B1-{TURBINE_MODELS[self.turbine_model].lower()}" if self.unit == "B1"
                else self.unit)
        extra = "".join(f"-{k}{v:g}" for k, v in self.plant + self.conv)
        extra += f"-ffr{self.ffr:.6g}" if self.ffr else ""
        prefix = "" if self.system == "ieee14" else f"{self.system}-"
        return (f"{prefix}{unit}-{self.event or 'undisturbed'}-Ta{self.T_a:g}-P{self.p0:g}"
                f"-dt{1e3 * self.dt:g}ms-{self.t_end:g}s{extra}")

    def event_obj(self) -> Event | None:
        return None if self.event is None else system_events(self.system)[self.event]

    def grid_system(self):
        return system_class(self.system)()

    def grid(self, unit) -> Grid:
        return Grid(unit, self.p0, self.event_obj(), self.dt, self.grid_system())

    @property
    def operating_mode(self) -> int:
        """1 generating, 2 pumping (VSHP's parameter; the fixed-speed pump pumps)."""
        if self.unit == FIXED_PUMP:
            return PUMPING
        return int(dict(self.plant).get("operating_mode", 1)) if self.unit != "B0" else 1


GRID_COLUMNS = ["f_coi", "f_bus8", "P_inj"]
COLUMNS = ["t", *GRID_COLUMNS, *CONVERTER_OUTPUTS, *PLANT_OUTPUTS]


@dataclass
class Result:
    spec: Spec
    data: dict                 # column -> np.ndarray, one row per communication point
    stalled: bool = False
    t_stop: float | None = None
    stop_message: str = ""
    timing: dict = field(default_factory=dict)

    @property
    def t_event(self):
        ev = self.spec.event_obj()
        return None if ev is None else ev.t

    def metrics(self) -> dict:
        return metrics(self)


class Recorder:
    """Rows of COLUMNS, one per communication point; a quantity the unit does not
    have (or no longer has, after a stall) is NaN."""

    def __init__(self):
        self.rows = []

    def add(self, t, grid_sample, unit_outputs: dict):
        self.rows.append([t, *grid_sample, *(unit_outputs.get(k, np.nan) for k in
                                             CONVERTER_OUTPUTS + PLANT_OUTPUTS)])

    def columns(self) -> dict:
        a = np.array(self.rows, dtype=float)
        return {c: a[:, i] for i, c in enumerate(COLUMNS)}


# The governor's gains (docs/model.md §2) are tuned for the paper's T_a = 20 s. The
# variable speed unit's governor holds its own rotor's speed, so its loop gain goes as
# 1/T_a: the gains scale with T_a/20 to keep that tuning's stability margins
# (unscaled, the loop is unstable at T_a = 6 s: capability.gain_scaling shows it).
GAINS = {"k_p": 1.80, "k_i": 0.172, "k_d": 0.696}
T_A_TUNED = 20.0


def governor_gains(T_a: float) -> dict:
    return {k: v * T_a / T_A_TUNED for k, v in GAINS.items()}


def speed_plant(speed_reference, h_0) -> tuple:
    """VSHP's parameters (Spec.plant) of a speed reference and head; none for the
    defaults, so that those runs keep their keys."""
    return (() if (speed_reference, h_0) == (1, 1.0) else
            (("speed_reference", speed_reference), ("h_0", h_0)))


def unit_config(spec: Spec) -> UnitConfig:
    conv, capability = converter_setup(spec.support, spec.T_a, spec.ffr)
    conv.update(spec.conv)
    plant = {"T_a": spec.T_a, **governor_gains(spec.T_a), **dict(spec.plant)}
    return UnitConfig(turbine_model=spec.turbine_model, p0=spec.p0, converter=conv,
                      plant=plant, capability=capability)


def run(spec: Spec) -> Result:
    t0 = time.perf_counter()
    runner = {"vshp": _run_vshp, "B0": _run_b0, "B1": _run_b1,
              FIXED_PUMP: _run_fixed_pump}[spec.unit]
    rec, stop, timing = runner(spec)
    timing = dict(timing, total_s=time.perf_counter() - t0, steps=len(rec.rows) - 1)
    return Result(spec, rec.columns(), stalled=stop is not None,
                  t_stop=None if stop is None else stop.t_last,
                  stop_message="" if stop is None else stop.message, timing=timing)


def _grid_only(grid: Grid, rec: Recorder, k0: int, n: int, dt: float, outputs=dict):
    for k in range(k0, n):
        grid.step((k + 1) * dt)
        rec.add((k + 1) * dt, grid.sample(), outputs())


def _run_vshp(spec: Spec):
    cfg = unit_config(spec)
    dt, n = spec.dt, round(spec.t_end / spec.dt)
    grid = spec.grid(PumpLoad() if spec.operating_mode == PUMPING else Converter())
    rec = Recorder()
    t_unit = t_grid = 0.0
    with Unit(cfg, f0=grid.unit_frequency()) as unit:
        if abs(grid.p0 - spec.p0) > 1e-12:
            raise RuntimeError(f"ANDES starts the converter at {grid.p0}, not {spec.p0}")
        rec.add(0.0, grid.sample(), unit.outputs())
        k = 0
        while k < n:
            t = k * dt
            a = time.perf_counter()
            if not unit.step_converter(t, dt, grid.unit_frequency()):
                break
            grid.set_unit_power(unit.power_command())
            b = time.perf_counter()
            grid.step(t + dt)
            c = time.perf_counter()
            ok = unit.step_plant(t, dt, grid.unit_power())
            t_unit += time.perf_counter() - c + b - a
            t_grid += c - b
            k += 1
            if not ok:
                rec.add(t + dt, grid.sample(), {})
                break
            rec.add(t + dt, grid.sample(), unit.outputs())
        stop = unit.stop
    if stop is not None:
        # The unit trips: its power is zero from here on, the grid runs to the end.
        grid.set_unit_power(0.0)
        _grid_only(grid, rec, k, n, dt)
    return rec, stop, {"grid_s": t_grid, "unit_s": t_unit}


def _run_b0(spec: Spec):
    dt, n = spec.dt, round(spec.t_end / spec.dt)
    par = baseline.hygov_parameters(spec.p0)
    grid = spec.grid(Machine(spec.T_a, "hygov", par))
    rec = Recorder()
    rec.add(0.0, grid.sample(), grid.hygov_outputs())
    a = time.perf_counter()
    if spec.ffr:
        # FFR from a conventional unit: a relay at the bus steps its load reference
        # (HYGOV's paux, on the gate: R/A_t per pu of power) by the capacity.
        relay = FFRRelay(spec.ffr)
        for k in range(n):
            grid.set_governor_aux(par["R"] / par["At"] * relay(k * dt, grid.unit_frequency()))
            grid.step((k + 1) * dt)
            rec.add((k + 1) * dt, grid.sample(), grid.hygov_outputs())
    else:
        _grid_only(grid, rec, 0, n, dt, grid.hygov_outputs)
    return rec, None, {"grid_s": time.perf_counter() - a}


class FFRRelay:
    """The FFR schedule (the converter's, docs/model.md §13) sampled at communication
    points: triggered at the first point where the frequency is at or below the
    activation level, the capacity held, then ramped back."""

    def __init__(self, capacity, f_level=0.994, hold=FFR_HOLD_S, ramp=0.2):
        self.capacity, self.level, self.hold, self.ramp = capacity, f_level, hold, ramp
        self.t_on = None

    def __call__(self, t, f_pu) -> float:
        if self.t_on is None and f_pu <= self.level:
            self.t_on = t
        if self.t_on is None:
            return 0.0
        late = t - self.t_on - self.hold
        return self.capacity * float(np.clip(1.0 - self.ramp * late, 0.0, 1.0))


def b1_plant(spec: Spec) -> dict:
    """VSHP at fixed speed: external shaft, permanent droop, the D term off (a
    derivative of the grid machine's speed needs a filter; without one the PID is the
    PI + droop a conventional governor has). Its gains are the paper's: its loop closes
    through the whole system's inertia, not its own rotor's."""
    return {"turbine_model": spec.turbine_model, "shaft_model": 2,
            "R_p": baseline.R_P_B1, "T_d": 0.0, **dict(spec.plant)}


def pump_plant_fixed(spec: Spec) -> dict:
    """VSHP as the fixed-speed pump: pump mode on the external shaft."""
    return {"shaft_model": 2, **dict(PUMP_PLANT), **dict(spec.plant)}


def pump_sync_speed(p0: float) -> float:
    """The fixed-speed pump's synchronous speed (pu of VSHP's rated speed): where it
    absorbs -p0 at rated frequency and h_0 = 1, as a pump is chosen for its duty."""
    from ..reference_pump import equilibrium_speed

    return equilibrium_speed(-p0)


def _run_b1(spec: Spec):
    return _run_on_machine(spec, b1_plant(spec), 1.0, "VSHP (B1)")


def _run_fixed_pump(spec: Spec):
    if spec.p0 >= 0:
        raise ValueError(f"a pump absorbs power: p0 = {spec.p0} must be negative")
    return _run_on_machine(spec, pump_plant_fixed(spec), pump_sync_speed(spec.p0),
                           "VSHP (fixed-speed pump)")


def _run_on_machine(spec: Spec, params: dict, w_sync: float, name: str):
    """VSHP under the GENROU at bus 8, its shaft at `w_sync` times the machine's
    speed."""
    dt, n = spec.dt, round(spec.t_end / spec.dt)
    grid = spec.grid(Machine(spec.T_a, "paux"))
    rec = Recorder()
    names = [k for k in PLANT_OUTPUTS]
    t_unit = t_grid = 0.0
    stop = None
    with CoSimulation(UnitConfig().vshp_fmu, params,
                      {"P_g": spec.p0, "omega_shaft": w_sync * grid.machine_speed()},
                      tolerance=UnitConfig().tolerance, name="vshp_machine") as plant:
        vr_w, vr_pm = plant.vr(["omega_shaft"]), plant.vr(["P_m"])

        def outputs():
            return dict(zip(names, map(float, plant.get(names))))

        if abs(grid.p0 - spec.p0) > 1e-9 or abs(outputs()["P_m"] - spec.p0) > 1e-9:
            raise RuntimeError(f"{name} does not start at its dispatch {spec.p0}")
        rec.add(0.0, grid.sample(), outputs())
        w0 = grid.machine_speed()
        k = 0
        while k < n:
            t = k * dt
            a = time.perf_counter()
            p_m = plant.fmu.getReal(vr_pm)[0]
            dp_m = plant.fmu.getRealOutputDerivatives(vr_pm, [1])[0]
            grid.set_mechanical_power(p_m + 0.5 * dt * dp_m)
            b = time.perf_counter()
            grid.step(t + dt)
            c = time.perf_counter()
            w1 = grid.machine_speed()
            plant.fmu.setReal(vr_w, [w_sync * w0])
            plant.fmu.setRealInputDerivatives(vr_w, [1], [w_sync * (w1 - w0) / dt])
            last = step_or_discard(plant.fmu, t, dt, name)
            if last is not None:
                stop = Stop("VSHP", last, plant.fmu.log_text())
                k += 1
                break
            w0 = w1
            t_unit += time.perf_counter() - c + b - a
            t_grid += c - b
            k += 1
            rec.add(t + dt, grid.sample(), outputs())
    if stop is not None:
        grid.set_mechanical_power(0.0)
        rec.add(k * dt, grid.sample(), {})
        _grid_only(grid, rec, k, n, dt)
    return rec, stop, {"grid_s": t_grid, "unit_s": t_unit}


def rocof(t, f, t_event, window=0.5):
    """The steepest mean slope of `f` over `window` seconds from `t_event` on
    (units of f per second; negative for a falling frequency)."""
    if t_event is None:
        return 0.0
    dt = t[1] - t[0]
    w = max(1, round(window / dt))
    k0 = int(np.searchsorted(t, t_event - 1e-9))
    if k0 + w >= len(t):
        return 0.0
    slopes = (f[k0 + w:] - f[k0:-w]) / (t[k0 + w:] - t[k0:-w])
    return float(slopes[np.argmax(np.abs(slopes))])


def end_slope(t, y, span=5.0):
    """Mean slope of `y` over the last `span` seconds (is the unit still slowing down?)."""
    ok = np.isfinite(y)
    t, y = t[ok], y[ok]
    if len(t) < 2:
        return 0.0
    k = int(np.searchsorted(t, t[-1] - span - 1e-9))
    return float((y[-1] - y[k]) / (t[-1] - t[k])) if t[-1] > t[k] else 0.0


# A dip counts when the frequency has recovered by this much from the nadir before
# falling again by this much (Hz): the second dip of an over-eager support.
DIP_PROMINENCE_HZ = 0.005
SETTLING_BAND_HZ = 0.010


def dips(t, f_hz, k0=0, prominence=DIP_PROMINENCE_HZ):
    """From sample `k0` on: the first dip's minimum and the deepest later dip (or None),
    each (f, t). The first dip ends when the frequency has recovered from its minimum
    by `prominence`; a later dip is a fall by as much from the highest point since."""
    n = len(f_hz)
    k_min = k0
    k = k0 + 1
    while k < n and f_hz[k] < f_hz[k_min] + prominence:
        if f_hz[k] < f_hz[k_min]:
            k_min = k
        k += 1
    first = (float(f_hz[k_min]), float(t[k_min]))
    k_peak = k
    for j in range(k, n):
        if f_hz[j] > f_hz[k_peak]:
            k_peak = j
        elif f_hz[j] <= f_hz[k_peak] - prominence:
            m = j + int(np.argmin(f_hz[j:]))
            return first, (float(f_hz[m]), float(t[m]))
    return first, None


def settling_time(t, f_hz, t_event, band=SETTLING_BAND_HZ):
    """Time from the event after which f stays within `band` of its final value."""
    if t_event is None:
        return 0.0
    out = np.abs(f_hz - f_hz[-1]) > band
    if not out.any():
        return 0.0
    return float(max(t[np.nonzero(out)[0][-1]] - t_event, 0.0))


def _at(t, y, t_at):
    k = int(np.searchsorted(t, t_at - 1e-9))
    return float(y[min(k, len(y) - 1)])


def delivered_energy(t, p, t_event, span):
    """∫(P - P before the event) dt over `span` s from the event (pu·s of S_h)."""
    k0 = int(np.searchsorted(t, t_event - 1e-9))
    k1 = int(np.searchsorted(t, t_event + span - 1e-9))
    seg, ts = p[k0:k1 + 1] - p[k0], t[k0:k1 + 1]
    return float(np.sum(0.5 * (seg[1:] + seg[:-1]) * np.diff(ts)))


def _nan_or(x):
    return None if x is None or not np.isfinite(x) else float(x)


def metrics(r: Result) -> dict:
    d, s = r.data, r.spec
    f_n = s.grid_system().f_n
    t, f_hz = d["t"], d["f_coi"] * f_n
    te = r.t_event
    k_n = int(np.argmin(f_hz))
    dip = dips(t, f_hz, k_n)[1]
    omega = d["omega"]
    below = np.nonzero(omega < OMEGA_GUARD)[0]
    plant = dict(s.plant)
    row = {
        "key": s.key(),
        "system": s.system,
        "f_nominal_hz": f_n,
        "unit": s.unit,
        "turbine_model": s.turbine_model if s.unit in ("vshp", "B1") else None,
        "turbine": {"B0": "HYGOV", FIXED_PUMP: None}.get(s.unit,
                                                         TURBINE_MODELS[s.turbine_model]),
        "operating_mode": s.operating_mode,
        "case": s.support if s.unit == "vshp" else s.unit,
        "event": s.event,
        "T_a": s.T_a,
        "p0": s.p0,
        "dt": s.dt,
        "speed_reference": (int(plant.get("speed_reference", 1)) if s.unit in ("vshp", "B1")
                            else None),
        "h_0": float(plant.get("h_0", 1.0)),
        "converter": dict(s.conv) or None,
        "ffr_capacity_pu": s.ffr or None,
        "nadir_hz": float(f_hz[k_n]),
        "t_nadir_s": float(t[k_n]),
        "rocof_hz_s": rocof(t, f_hz, te),
        "f_30s_hz": _at(t, f_hz, (te or 0.0) + 30.0),
        "f_end_hz": float(f_hz[-1]),
        "settling_s": settling_time(t, f_hz, te),
        "second_dip_hz": None if dip is None else dip[0],
        "t_second_dip_s": None if dip is None else dip[1],
        "energy_10s_pu_s": delivered_energy(t, d["P_inj"], te or 0.0, 10.0),
        "energy_30s_pu_s": delivered_energy(t, d["P_inj"], te or 0.0, 30.0),
        "omega_min": _nan_or(np.nanmin(omega)) if np.isfinite(omega).any() else None,
        "t_guard_s": None if len(below) == 0 else float(t[below[0]] - (te or 0.0)),
        "omega_end_slope": end_slope(t, omega),
        "P_g_max": _nan_or(np.nanmax(d["P_g"])) if s.unit == "vshp" else None,
        "P_g_min": _nan_or(np.nanmin(d["P_g"])) if s.unit == "vshp" else None,
        "P_inj_max": float(d["P_inj"].max()),
        "P_inj_min": float(d["P_inj"].min()),
        "stalled": bool(r.stalled),
        "t_stop_s": r.t_stop,
        "t_end_s": float(t[-1]),
    }
    for q in ("h", "x_st"):
        y = d[q]
        ok = np.isfinite(y)
        row[f"{q}_min"] = float(y[ok].min()) if ok.any() else None
        row[f"{q}_max"] = float(y[ok].max()) if ok.any() else None
    return row

