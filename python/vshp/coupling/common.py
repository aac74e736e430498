"""Co-simulation of the VSHP FMU with a generator model outside it.

The generator owns the inertia (docs/model.md §5, external shaft):

    T_a * omega * domega/dt = P_m - P_g

integrated exactly for a piecewise-linear P_m through the kinetic energy,
omega^2(t) = omega_k^2 + (2/T_a) * int_{t_k}^{t} (P_m - P_g) dt.

Both sides advance together over each communication step (Jacobi: what each
side sends at t_k is all the other has until t_k + h), the pattern that also
works across processes (HELICS). Without derivatives both hold what they
received; with them the FMU ramps omega_shaft at domega/dt
(fmi2SetRealInputDerivatives) and the generator extrapolates P_m with the
FMU's dP_m/dt (fmi2GetRealOutputDerivatives).

Scenario S1 (docs/model.md §11): Euler turbine, travelling-wave penstock,
P_g 0.5 -> 0.9 at t = 5 s, omega_ref = 1. The reference is the monolithic
run: the same FMU with its internal shaft.
"""

import shutil
import tempfile

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from .. import fmu_path

FMU = fmu_path("VSHP", check=False)
GENERATOR = fmu_path("Generator", check=False)

# S1 and the coupling set-up.
P_G0, P_G1, T_STEP = 0.5, 0.9, 5.0
T_D = 0.05  # derivative filter of the governor, the same in every run
TOLERANCE = 1e-8
S1_START = {"turbine_model": 1, "penstock_model": 2, "T_d": T_D}


def p_g(t):
    """The generator's electrical power (pu): the S1 step."""
    return P_G1 if t >= T_STEP - 1e-9 else P_G0


class Plant:
    """One VSHP instance through FMPy's low-level API."""

    def __init__(self, fmu=FMU, name="vshp", start=None, unzipdir=None, tolerance=TOLERANCE,
                 slave=FMU2Slave, logging_on=False):
        self.md = read_model_description(str(fmu))
        self._tmp = None
        if unzipdir is None:
            self._tmp = tempfile.mkdtemp(prefix="vshp_")
            unzipdir = extract(str(fmu), unzipdir=self._tmp)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.fmu = slave(guid=self.md.guid, unzipDirectory=unzipdir,
                         modelIdentifier=self.md.coSimulation.modelIdentifier,
                         instanceName=name)
        self.fmu.instantiate(loggingOn=logging_on)
        self.fmu.setupExperiment(tolerance=tolerance, startTime=0.0)
        self.fmu.enterInitializationMode()
        for k, v in (start or {}).items():
            self.set(k, v)
        self.fmu.exitInitializationMode()
        self.t = 0.0

    def set(self, name, value):
        if self.types[name] == "Integer":
            self.fmu.setInteger([self.vr[name]], [int(value)])
        else:
            self.fmu.setReal([self.vr[name]], [float(value)])

    def get(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def rate(self, *names):
        return self.fmu.getRealOutputDerivatives([self.vr[n] for n in names], [1] * len(names))

    def set_rate(self, name, value):
        self.fmu.setRealInputDerivatives([self.vr[name]], [1], [float(value)])

    def step(self, h):
        self.fmu.doStep(self.t, h)
        self.t += h

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        if self._tmp:
            shutil.rmtree(self._tmp, ignore_errors=True)


class Inertia:
    """The generator's shaft: T_a*omega*domega/dt = P_m - P_g, exact for
    P_m and P_g linear over the step (energy form)."""

    def __init__(self, T_a, omega0):
        self.T_a, self.omega = T_a, omega0

    def rate(self, P_m, P_g):
        return (P_m - P_g) / (self.T_a * self.omega)

    def step(self, h, P_m, dP_m, P_g):
        energy = P_m * h + 0.5 * dP_m * h * h - P_g * h
        self.omega = (self.omega ** 2 + 2.0 * energy / self.T_a) ** 0.5


def monolithic(dt, t_end, fmu=FMU, unzipdir=None):
    """S1 with the FMU's internal shaft: [(t, omega, P_m)] every dt."""
    plant = Plant(fmu, "mono", {**S1_START, "shaft_model": 1, "P_g": P_G0}, unzipdir)
    rows = [(0.0, *plant.get("omega", "P_m"))]
    try:
        for k in range(round(t_end / dt)):
            plant.set("P_g", p_g(k * dt))
            plant.step(dt)
            rows.append((plant.t, *plant.get("omega", "P_m")))
    finally:
        plant.close()
    return rows


def coupled(dt, t_end, derivatives, fmu=FMU, unzipdir=None):
    """S1 with the inertia in Python: [(t, omega, P_m)] every dt."""
    plant = Plant(fmu, "cpl", {**S1_START, "shaft_model": 2, "P_g": P_G0,
                               "omega_shaft": 1.0}, unzipdir)
    T_a = plant.get("T_a")[0]
    gen = Inertia(T_a, 1.0)
    P_m, = plant.get("P_m")
    dP_m = 0.0
    rows = [(0.0, gen.omega, P_m)]
    try:
        for k in range(round(t_end / dt)):
            t = k * dt
            Pg = p_g(t)
            plant.set("omega_shaft", gen.omega)
            if derivatives:
                plant.set_rate("omega_shaft", gen.rate(P_m, Pg))
            gen.step(dt, P_m, dP_m if derivatives else 0.0, Pg)
            plant.step(dt)
            P_m, = plant.get("P_m")
            if derivatives:
                dP_m, = plant.rate("P_m")
            rows.append((plant.t, gen.omega, P_m))
    finally:
        plant.close()
    return rows


def max_error(rows, reference, ref_dt):
    """Largest |omega| and |P_m| difference at the rows' times."""
    ref = {round(t / ref_dt): (w, p) for t, w, p in reference}
    e_w = e_p = 0.0
    for t, w, p in rows:
        w0, p0 = ref[round(t / ref_dt)]
        e_w, e_p = max(e_w, abs(w - w0)), max(e_p, abs(p - p0))
    return e_w, e_p


# VSHP (internal shaft) + Generator.fmu: the system of vshp/coupling/SystemStructure.ssd.
PAIR_VSHP = {**S1_START, "shaft_model": 1, "P_g": P_G0}
# The converter's speed guard and ramp limit are off, so that the pair runs S1's
# plain load step through the 0.1 s lag (the guard would hold the speed above 0.86).
PAIR_GENERATOR = {"P_ref": P_G0, "P_step": P_G1 - P_G0, "t_step": T_STEP, "T_p": 0.1,
                  "omega_trip": 0.0, "P_rate": 1e6}


def fmu_pair(dt, t_end, zero_start=False, tolerance=None, vshp=FMU, generator=GENERATOR):
    """Jacobi coupling of VSHP.fmu and Generator.fmu in one process: over each
    step each FMU holds the other's output at the step's start. With
    `zero_start` the first step sees 0 on both inputs, as FMPy's
    simulate_ssp does (its connectors start at 0.0). Rows (t, omega, P_m, P_g)."""
    plant = Plant(vshp, "vshp", PAIR_VSHP, tolerance=tolerance)
    gen = Plant(generator, "generator", PAIR_GENERATOR, tolerance=tolerance)
    try:
        omega, P_m = plant.get("omega", "P_m")
        P_g, = gen.get("P_g")
        rows = [(0.0, omega, P_m, P_g)]
        for k in range(round(t_end / dt)):
            u_plant, u_gen = (0.0, 0.0) if (zero_start and k == 0) else (P_g, omega)
            plant.set("P_g", u_plant)
            gen.set("omega", u_gen)
            plant.step(dt)
            gen.step(dt)
            omega, P_m = plant.get("omega", "P_m")
            P_g, = gen.get("P_g")
            rows.append(((k + 1) * dt, omega, P_m, P_g))
    finally:
        plant.close()
        gen.close()
    return rows
