"""The hydropower unit as the grid sees it: the converter FMU (Generator.fmu,
docs/model.md §13) and the plant VSHP.fmu (internal shaft), both through FMPy's
FMU2Slave. One communication step t_k -> t_k+1 has two halves, around the grid's
step:

1. `step_converter`: the converter steps with the grid frequency at t_k held, the
   turbine speed at t_k with its slope (VSHP's output derivative,
   fmi2SetRealInputDerivatives) and, when connected, VSHP's `P_avail` and `P_m` at
   t_k (the capability bound and the speed guard's floor) and, where VSHP has them,
   its `P_pump_min` and `P_pump_max` (the pump's zone, in pump mode); its
   `P_e` at t_k+1 is the power command the grid model is given for the step;
2. `step_plant`: VSHP steps with `P_g` on the line from the power the grid model
   reported injected at t_k to the one at t_k+1 (the slope as input derivative): the
   shaft carries what the grid really took, current limit and all, not the command.

A step that VSHP (or the converter) refuses with fmi2Discard ends the unit's run:
`stop` is set, the last successful time kept, nothing is stepped again.
"""

from __future__ import annotations

import pathlib
from dataclasses import dataclass, field

from .. import fmu_path
from ..fmu import FMI2_DISCARD, CoSimulation, step_or_discard

# Where vshp.fmu_path finds them; `missing_fmus` names those not there.
VSHP_FMU = fmu_path("VSHP", check=False)
CONVERTER_FMU = fmu_path("Generator", check=False)

# What the master records from each FMU after every step.
CONVERTER_OUTPUTS = ["P_g", "P_e", "P_star", "P_lim"]
PLANT_OUTPUTS = ["omega", "P_m", "g", "q", "h", "x_st", "P_avail"]


@dataclass
class Stop:
    """Why and when the unit's run ended early."""

    fmu: str
    t_last: float
    message: str


@dataclass
class UnitConfig:
    turbine_model: int = 1
    p0: float = 0.6
    omega_ref: float = 1.0
    converter: dict = field(default_factory=dict)   # K_f, H_v, omega_trip, ...
    plant: dict = field(default_factory=dict)       # further VSHP parameters
    # VSHP's P_avail into the converter's capability-aware limit, and its P_m into the
    # speed guard's floor (docs/model.md §13): the guard then brings the power down to
    # what the turbine gives, not to zero.
    capability: bool = True
    tolerance: float = 1e-8
    vshp_fmu: pathlib.Path = VSHP_FMU
    converter_fmu: pathlib.Path = CONVERTER_FMU


class Unit:
    """Both FMUs, initialised at the grid's start point: VSHP in equilibrium at
    P_g = p0, omega = omega_ref; the converter in its steady state at f_grid = f0,
    P_ref = p0 (its P_g must then be p0, checked)."""

    def __init__(self, cfg: UnitConfig, f0=1.0):
        self.cfg = cfg
        self.plant = CoSimulation(cfg.vshp_fmu, {"turbine_model": cfg.turbine_model, **cfg.plant},
                                  {"P_g": cfg.p0, "omega_ref": cfg.omega_ref},
                                  tolerance=cfg.tolerance, name="vshp")
        try:
            omega0 = float(self.plant.get(["omega"])[0])
            self.converter = CoSimulation(cfg.converter_fmu, dict(cfg.converter),
                                          {"f_grid": f0, "P_ref": cfg.p0, "omega": omega0},
                                          tolerance=cfg.tolerance, name="converter")
        except BaseException:
            self.plant.close()
            raise
        self.T_a = float(self.plant.get(["T_a"])[0])
        self.t = 0.0
        self.stop: Stop | None = None
        # The power VSHP draws: the injection at the last communication point.
        self.P_g = float(self.converter.get(["P_g"])[0])
        if abs(self.P_g - cfg.p0) > 1e-12:
            self.close()
            raise RuntimeError(f"the converter starts at P_g = {self.P_g}, not at the grid's "
                               f"{cfg.p0}: its steady state does not match the power flow")
        self._vr_omega = self.plant.vr(["omega"])
        self._vr_pg = self.plant.vr(["P_g"])
        self._vr_conv_omega = self.converter.vr(["omega"])
        # The pump's zone, from a VSHP.fmu that has it (builds before pump mode do not).
        self._pump_zone = [n for n in ("P_pump_min", "P_pump_max")
                           if n in self.plant.vars and n in self.converter.vars]

    def outputs(self) -> dict:
        """The recorded outputs now (after the last successful step)."""
        out = dict(zip(CONVERTER_OUTPUTS, self.converter.get(CONVERTER_OUTPUTS)))
        out.update(zip(PLANT_OUTPUTS, self.plant.get(PLANT_OUTPUTS)))
        return {k: float(v) for k, v in out.items()}

    def power_command(self) -> float:
        """P_e now: the power the converter delivers to the grid."""
        return float(self.converter.get(["P_e"])[0])

    def _do_step(self, side: CoSimulation, name: str, t: float, dt: float) -> bool:
        last = step_or_discard(side.fmu, t, dt, name)
        if last is not None:
            self.stop = Stop(name, last, self._discard_messages())
        return last is None

    def _discard_messages(self) -> str:
        """The fmi2Discard messages of both instances. FMPy's logger proxy is one
        global pointer, so every instance's messages land in the logger registered
        last: look in both lists."""
        found = [m for side in (self.plant, self.converter)
                 for status, _, m in side.fmu.messages if status == FMI2_DISCARD]
        return " | ".join(found)

    def step_converter(self, t: float, dt: float, f_grid: float) -> bool:
        """The converter t -> t + dt with the grid frequency `f_grid` (pu) held. False
        (and `stop` set) when it discarded the step."""
        if self.stop is not None:
            raise RuntimeError("the unit has stopped; it cannot be stepped")
        omega = self.plant.fmu.getReal(self._vr_omega)[0]
        d_omega = self.plant.fmu.getRealOutputDerivatives(self._vr_omega, [1])[0]
        conv = self.converter
        inputs = {"f_grid": f_grid, "omega": omega}
        if self.cfg.capability:
            p_avail, p_m = self.plant.get(["P_avail", "P_m"])
            inputs.update(P_avail=float(p_avail), P_turbine=float(p_m))
            if self._pump_zone:
                inputs.update(zip(self._pump_zone, map(float, self.plant.get(self._pump_zone))))
        conv.set(inputs)
        conv.fmu.setRealInputDerivatives(self._vr_conv_omega, [1], [d_omega])
        return self._do_step(conv, "converter", t, dt)

    def step_plant(self, t: float, dt: float, p_inj: float) -> bool:
        """VSHP t -> t + dt drawing the injected power on its line from the last value
        to `p_inj` (pu, at t + dt). False (and `stop` set) at a discard."""
        if self.stop is not None:
            raise RuntimeError("the unit has stopped; it cannot be stepped")
        self.plant.fmu.setReal(self._vr_pg, [self.P_g])
        self.plant.fmu.setRealInputDerivatives(self._vr_pg, [1], [(p_inj - self.P_g) / dt])
        if not self._do_step(self.plant, "VSHP", t, dt):
            return False
        self.P_g = p_inj
        self.t = t + dt
        return True

    def close(self):
        for side in ("converter", "plant"):
            fmu = getattr(self, side, None)
            if fmu is not None:
                fmu.close()
                setattr(self, side, None)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def missing_fmus() -> list[pathlib.Path]:
    """The FMUs the unit needs that are missing (in a source checkout: `cargo build --release`)."""
    return [p for p in (VSHP_FMU, CONVERTER_FMU) if not p.is_file()]
