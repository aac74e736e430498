"""The ModelStructure of both FMUs against their Jacobians, measured here
through FMPy on operating points and parameter sets of its own (not the
samples the table was computed from): every entry that is nonzero, by the
FMU's directional derivative or by a central finite difference, is a
declared dependency; every declared dependency is nonzero somewhere in the
sample; and a dependency declared `constant` or `fixed` has the same factor
at every operating point (of every instance, or of its instance)."""

import ctypes

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

import vshp
from vshp.fmu import FMU2ModelLogged, FMU2SlaveLogged

# A finite difference this large is a dependency: rounding in a central
# difference with step 1e-6 is about 1e-10 of the outputs' size (per unit).
FD_NONZERO = 1e-6
FD_STEP = 1e-6


def declared(md, unknowns):
    """{unknown name: {known name: kind}} of one ModelStructure list; no
    `dependencies` means every input and state."""
    every = [v for v in md.modelVariables if v.causality == "input"]
    every += [d.variable.derivative for d in md.derivatives]
    out = {}
    for u in unknowns:
        deps = every if u.dependencies is None else u.dependencies
        kinds = u.dependenciesKind or ["dependent"] * len(deps)
        out[u.variable.name] = {k.name: kind for k, kind in zip(deps, kinds)}
    return out


class Jacobian:
    """Entries seen over the sample: nonzero or not, and each directional
    derivative's value with the instance it came from."""

    def __init__(self, structure):
        self.structure = structure
        self.nonzero = set()
        self.values = {}

    def add(self, instance, unknown, known, dd, fd):
        if (dd is not None and dd != 0.0) or abs(fd) > FD_NONZERO:
            assert known in self.structure[unknown], (
                f"{unknown} depends on {known} (directional derivative {dd}, finite "
                f"difference {fd}) but the ModelStructure does not declare it")
            self.nonzero.add((unknown, known))
        if dd is not None and known in self.structure[unknown]:
            self.values.setdefault((unknown, known), []).append((instance, dd))

    def check_declared(self):
        never = [(u, k) for u, ks in self.structure.items() for k in ks
                 if (u, k) not in self.nonzero]
        assert not never, f"declared but zero over the whole sample: {never}"
        for (u, k), seen in self.values.items():
            kind = self.structure[u][k]
            if kind == "constant":
                assert len({v for _, v in seen}) == 1, (u, k, seen)
            elif kind == "fixed":
                for i in {i for i, _ in seen}:
                    assert len({v for j, v in seen if j == i}) == 1, (u, k, i, seen)


def s_vr(md, name):
    return next(v.valueReference for v in md.modelVariables if v.name == name)


def read(fmu, refs):
    return np.array(fmu.getReal(refs))


def central(fmu, set_known, x0, refs):
    h = FD_STEP * max(1.0, abs(x0))
    set_known(x0 + h)
    up = read(fmu, refs)
    set_known(x0 - h)
    down = read(fmu, refs)
    set_known(x0)
    return (up - down) / (2 * h)


def slave(md, unzipdir, name, reals=None, integers=None):
    """A Co-Simulation instance initialised with `reals` and `integers` (by name)."""
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2SlaveLogged(guid=md.guid, unzipDirectory=unzipdir,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    if integers:
        s.setInteger([vr[k] for k in integers], list(integers.values()))
    if reals:
        s.setReal([vr[k] for k in reals], list(reals.values()))
    s.exitInitializationMode()
    return s


def feedthrough(s, jac, instance, md, exact):
    """The outputs' entries on every input at the slave's present point."""
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = list(jac.structure)
    urefs = [vr[u] for u in outputs]
    for known in (v.name for v in md.modelVariables if v.causality == "input"):
        x0 = s.getReal([vr[known]])[0]
        dd = s.getDirectionalDerivative(urefs, [vr[known]], [1.0]) if exact else [None] * len(urefs)
        fd = central(s, lambda v: s.setReal([vr[known]], [v]), x0, urefs)
        for unknown, d, f in zip(outputs, dd, fd):
            jac.add(instance, unknown, known, d, f)


# ---------------------------------------------------------------------------
# VSHP.fmu: Model Exchange (outputs and derivatives on states and inputs) and
# Co-Simulation (outputs on inputs, best-efficiency reference included)


@pytest.fixture(scope="module")
def vshp_fmu(tmp_path_factory):
    path = str(vshp.fmu_path("VSHP"))
    md = read_model_description(path)
    return md, extract(path, unzipdir=str(tmp_path_factory.mktemp("vshp")))


def vshp_configs():
    """Every turbine, penstock and shaft, with the derivative filter and the
    droop each off and on (other values than the table's samples); then pump
    mode on every penstock and shaft, absorbing 0.85 pu: (operating_mode,
    turbine, penstock, order, shaft, T_d, R_p, P_g)."""
    for turbine in (1, 2, 3, 4):
        for penstock, order in ((1, 1), (2, 1), (3, 3)):
            for shaft in (1, 2):
                for T_d in (0.0, 0.02):
                    for R_p in (0.0, 0.03):
                        yield 1, turbine, penstock, order, shaft, T_d, R_p, 0.7
    for penstock, order in ((1, 1), (2, 1), (3, 3)):
        for shaft in (1, 2):
            yield 2, 1, penstock, order, shaft, 0.0, 0.0, -0.85


def test_vshp_dependencies_match_the_jacobian(vshp_fmu):
    md, unzipdir = vshp_fmu
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = declared(md, md.outputs)
    derivatives = declared(md, md.derivatives)
    jac = Jacobian({**outputs, **derivatives})
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    states = [d.variable.derivative.name for d in md.derivatives]
    unknowns = list(outputs) + list(derivatives)
    urefs = [vr[u] for u in unknowns]
    nx = len(states)
    rng = np.random.default_rng(7)
    for instance, config in enumerate(vshp_configs()):
        mode, turbine, penstock, order, shaft, T_d, R_p, P_g = config
        m = FMU2ModelLogged(guid=md.guid, unzipDirectory=unzipdir,
                            modelIdentifier="VSHP", instanceName=f"me{instance}")
        m.instantiate()
        try:
            m.start(values={vr["P_g"]: P_g, vr["h_0"]: 0.95, vr["T_w"]: 1.4,
                            vr["T_d"]: T_d, vr["R_p"]: R_p},
                    integers={vr["operating_mode"]: mode, vr["turbine_model"]: turbine,
                              vr["penstock_model"]: penstock, vr["tanh_order"]: order,
                              vr["shaft_model"]: shaft})
            x0 = _states(m, nx)
            for point in range(3):
                x = x0 + 0.01 * (np.abs(x0) + 0.05) * rng.uniform(-1, 1, nx) * (point > 0)
                _set_states(m, x)
                u = {"P_g": P_g + 0.1 * rng.uniform(-1, 1), "omega_ref": 1 + 0.02 * rng.uniform(-1, 1),
                     "omega_shaft": 1 + 0.02 * rng.uniform(-1, 1)}
                m.setReal([vr[k] for k in u], list(u.values()))
                for known in inputs + states:
                    dd = m.getDirectionalDerivative(urefs, [vr[known]], [1.0])
                    if known in u:
                        fd = central(m, lambda v: m.setReal([vr[known]], [v]), u[known], urefs)
                    else:
                        i = states.index(known)

                        def set_state(v, i=i):
                            y = x.copy()
                            y[i] = v
                            _set_states(m, y)
                        fd = central(m, set_state, x[i], urefs)
                    for unknown, d, f in zip(unknowns, dd, fd):
                        jac.add(instance, unknown, known, d, f)
        finally:
            m.freeInstance()
    jac.check_declared()


def _states(m, nx):
    x = (ctypes.c_double * nx)()
    m.getContinuousStates(x, nx)
    return np.array(list(x))


def _set_states(m, x):
    m.setContinuousStates((ctypes.c_double * len(x))(*x), len(x))


def test_vshp_outputs_on_inputs_in_co_simulation(vshp_fmu):
    """The best-efficiency reference (Co-Simulation only): omega_set is the
    rate-limited state, so it does not follow P_g directly; omega_best does."""
    md, unzipdir = vshp_fmu
    jac = Jacobian(declared(md, md.outputs))
    assert jac.structure["omega_set"].keys() <= {"omega_ref"}
    assert "P_g" in jac.structure["omega_best"]
    for instance, shaft in enumerate((1, 2)):
        s = slave(md, unzipdir, f"cs{instance}", reals={"P_g": 0.8},
                  integers={"speed_reference": 2, "shaft_model": shaft})
        try:
            t = 0.0
            for p_g in (0.8, 0.75, 0.85):
                s.setReal([s_vr(md, "P_g")], [p_g])
                s.doStep(t, 1.0)
                t += 1.0
                feedthrough(s, jac, instance, md, exact=True)
        finally:
            s.freeInstance()


# ---------------------------------------------------------------------------
# Generator.fmu: no directional derivatives, so finite differences alone


# The generating cases set P_pump_min (unused there) above its range's end 0,
# its default, where the central difference would step out of the range.
GENERATING = {"P_pump_min": 0.3}

GENERATOR_CASES = [
    GENERATING,
    {**GENERATING, "dz": 0.003, "H_v": 4.0},
    {**GENERATING, "P_avail": 0.45, "P_ref": 0.5, "t_boost": 0.0},
    {**GENERATING, "omega": 0.87, "P_turbine": 0.45},
    {**GENERATING, "P_min": 0.2, "P_max": 0.55, "P_ref": 0.5},
    # Pump mode (P_ref < 0): the absorbed power at the zone's top, then at its floor.
    {"P_ref": -0.9, "P_pump_min": 0.69, "P_pump_max": 0.8},
    {"P_ref": -0.5, "P_pump_min": 0.69, "P_pump_max": 1.31},
]


def test_generator_dependencies_match_finite_differences(tmp_path):
    path = str(vshp.fmu_path("Generator"))
    md = read_model_description(path)
    unzipdir = extract(path, unzipdir=str(tmp_path))
    jac = Jacobian(declared(md, md.outputs))
    rng = np.random.default_rng(11)
    for instance, case in enumerate(GENERATOR_CASES):
        s = slave(md, unzipdir, f"g{instance}", reals=case)
        try:
            t = 0.0
            for _ in range(4):
                s.setReal([s_vr(md, "f_grid")], [1.0 + 0.004 * rng.uniform(-1, 1)])
                s.doStep(t, 0.5)
                t += 0.5
                feedthrough(s, jac, instance, md, exact=False)
        finally:
            s.freeInstance()
    jac.check_declared()


# ---------------------------------------------------------------------------
# InitialUnknowns: what a perturbed input or parameter changes at the end of
# initialisation


def initial_values(md, unzipdir, reals, integers, unknowns):
    """The unknowns after initialisation, None where the FMU refuses to start."""
    try:
        s = slave(md, unzipdir, "init", reals=reals, integers=integers)
    except FMICallException:
        return None
    try:
        return np.array(s.getReal([s_vr(md, u) for u in unknowns]))
    finally:
        s.freeInstance()


# A change below this (relative) is rounding: a solve at initialisation moves
# in its last bits with any parameter (the probe that wrote the table uses
# the same bound).
INITIAL_NOISE = 1e-10


def test_vshp_initial_unknowns_match_perturbations(vshp_fmu):
    """Every change is declared; every declared dependency on an input is
    seen. (Parameters' dependencies include the noise of the searches at
    initialisation, which another perturbation need not reproduce.)"""
    md, unzipdir = vshp_fmu
    structure = declared(md, md.initialUnknowns)
    unknowns = list(structure)
    knowns = [v for v in md.modelVariables
              if v.causality == "input" or (v.causality == "parameter" and v.type == "Real")]
    inputs = {v.name for v in knowns if v.causality == "input"}
    seen = set()
    cases = []
    for turbine in (1, 2, 3, 4):
        for penstock, order in ((1, 1), (3, 2)):
            for shaft in (1, 2):
                for speed_reference in (1, 2):
                    integers = {"turbine_model": turbine, "penstock_model": penstock,
                                "tanh_order": order, "shaft_model": shaft,
                                "speed_reference": speed_reference}
                    # Near P_g = 0.9 the best speed is close to 1: with the
                    # external shaft the governor then starts off equilibrium
                    # but inside its rate limit, so der_g follows P_g.
                    reals = {"P_g": 0.9 if speed_reference == 2 else 0.65,
                             "R_p": 0.02 * (turbine % 2), "T_d": 0.03 * (shaft == 2)}
                    cases.append((integers, reals))
    # Pump mode at two heads: the motor's rating bounds the zone at 1.0, not at 0.85.
    for penstock, order in ((1, 1), (3, 2)):
        for shaft in (1, 2):
            for h_0, P_g, omega in ((1.0, -0.9, 1.0), (0.85, -0.75, 0.95)):
                cases.append(({"operating_mode": 2, "penstock_model": penstock,
                               "tanh_order": order, "shaft_model": shaft},
                              {"P_g": P_g, "h_0": h_0, "omega_shaft": omega}))
    for integers, reals in cases:
        base = initial_values(md, unzipdir, reals, integers, unknowns)
        assert base is not None, (reals, integers)
        for k in knowns:
            x = reals.get(k.name, float(k.start))
            dx = 1e-4 * max(abs(x), 1e-2)
            up = x + dx if k.max is None or x + dx <= float(k.max) else x - dx
            moved = initial_values(md, unzipdir, {**reals, k.name: up}, integers,
                                   unknowns)
            if moved is None:
                continue
            for u, a, b in zip(unknowns, base, moved):
                if abs(a - b) > INITIAL_NOISE * max(abs(a), abs(b), 1e-3):
                    assert k.name in structure[u], (
                        f"{u} at initialisation changes with {k.name} "
                        f"({integers}) but does not declare it")
                    seen.add((u, k.name))
    on_inputs = {(u, k) for u, ks in structure.items() for k in ks if k in inputs}
    assert on_inputs <= seen, sorted(on_inputs - seen)
