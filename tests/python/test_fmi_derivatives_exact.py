"""fmi2GetDirectionalDerivative against finite differences, entry by entry:
every output w.r.t. every input in Co-Simulation (the direct feedthrough:
an input set by fmi2SetReal, the outputs read at once, no fmi2DoStep), and
every output and state derivative w.r.t. every input and continuous state
in Model Exchange, at several operating points and structures. The
derivatives are documented as exact (dual numbers; the implicit function
theorem for omega_best, the envelope theorem for P_avail), so the bound is
1e-6 relative to a Richardson-extrapolated central difference."""

import ctypes

import numpy as np
import pytest

TURBINES = [1, 2, 3, 4]  # Euler, IEEE, Hygov, Linearised
POWERS = [0.5, 0.7, 0.9]
RIGID = 1
INPUTS = ["P_g", "omega_ref", "omega_shaft"]

# Relative bound on |exact - FD|.
RTOL = 1e-6
# Step of the central differences, relative to max(1, |x|): the
# extrapolation's error is O(h^4) (far below 1e-12 relative here), its
# rounding a few eps*|y|/h (~1e-11*|y|).
STEP = 1e-4
# Absolute floor, in units of max(1, |y|), for entries that are zero (an
# output that does not depend on that input): the difference quotient of
# those is rounding alone, ~1e-11*|y| (above), and every derivative that is
# not zero is of order 1e-3 or more in per unit; 1e-9 sits between, so a
# missing or spurious dependence still fails.
FLOOR = 1e-9


def richardson(f, x, h):
    """f'(x) from central differences with steps h and h/2: O(h^4)."""
    d = lambda s: (np.asarray(f(x + s)) - np.asarray(f(x - s))) / (2 * s)
    return (4 * d(h / 2) - d(h)) / 3


def column(exact, at, x0, scale):
    """The difference of the unknowns (`at(value)`, the known set to value)
    about x0 and the floor of its entries. The step is STEP*max(1, |x0|)
    over the column's largest gain in units of `scale`: a lumped-tanh state
    moves the head by hundreds of times itself (Z_0*b^2), and a step that
    moves the unknowns far would leave the range where O(h^4) holds. The
    rounding of the quotient grows as the step shrinks, and so does the floor."""
    gain = max(1.0, np.max(np.abs(exact) / scale))
    fd = richardson(at, x0, STEP * max(1.0, abs(x0)) / gain)
    return fd, FLOOR * scale * gain


def assert_close(exact, fd, floor, what):
    bad = np.abs(np.asarray(exact) - fd) > RTOL * np.abs(fd) + floor
    assert not bad.any(), [(w, e, f) for w, e, f, b in zip(what, exact, fd, bad) if b]


def outputs_of(model_description):
    return [v.name for v in model_description.modelVariables if v.causality == "output"]


def cs_instance(make_slave, vr, turbine, shaft, speed_reference, P_g):
    s = make_slave()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setInteger([vr["turbine_model"], vr["shaft_model"], vr["speed_reference"]],
                 [turbine, shaft, speed_reference])
    s.setReal([vr["P_g"]], [P_g])
    s.exitInitializationMode()
    return s


# omega_best is the maximiser of a flat maximum (docs/model.md §12): the
# golden-section search locates it to about sqrt(eps) in speed, measured
# here as the jitter about a straight line over P_g +- 1e-6 (~2e-8), far
# above the rounding the other outputs carry. Its difference takes a wider
# step and one more extrapolation (O(h^6)); its quotient then carries up to
# about 8*jitter/h (the extrapolation's weights), so the bound adds
# 10*jitter/h: 5e-6 at most, over ten times below the old difference's
# error (8e-5 at P_g = 0.5 to 6e-4 at 0.9).
BEST_STEP = 0.04


def best_fd(fmu, vr, P_g):
    """(d omega_best/dP_g by Richardson's extrapolation, its noise bound, the
    old central difference with step 1e-5: the search is unchanged, so this
    is what the FMU gave before)."""
    refs = [vr["omega_best"]]

    def w(p):
        fmu.setReal([vr["P_g"]], [p])
        return fmu.getReal(refs)[0]

    offsets = np.arange(-10, 11) * 1e-7
    near = np.array([w(P_g + e) for e in offsets])
    jitter = np.max(np.abs(near - np.polyval(np.polyfit(offsets, near, 1), offsets)))
    r1 = lambda h: richardson(w, P_g, h)
    fd = (16 * r1(BEST_STEP / 2) - r1(BEST_STEP)) / 15
    old = (w(P_g + 1e-5) - w(P_g - 1e-5)) / 2e-5
    fmu.setReal([vr["P_g"]], [P_g])
    return fd, 10 * jitter / BEST_STEP, old


def check_inputs(fmu, vr, names, y, scale, P_g, old_fails):
    """Every entry of d(names)/d(inputs); `y` reads the unknowns' values.
    With `old_fails`, the old central difference of omega_best must fail."""
    refs = [vr[n] for n in names]
    best = names.index("omega_best")
    for u in INPUTS:
        exact = fmu.getDirectionalDerivative(refs, [vr[u]], [1.0])
        u0 = fmu.getReal([vr[u]])[0]

        def at(value):
            fmu.setReal([vr[u]], [value])
            return y()

        fd, bound = column(exact, at, u0, scale)
        fmu.setReal([vr[u]], [u0])
        if u == "P_g":
            fd[best], bound[best], old = best_fd(fmu, vr, P_g)
            if old_fails:
                # The old central difference of the search (0.4 % off at
                # P_g = 0.9) fails this bound: the test can tell.
                assert abs(old - fd[best]) > RTOL * abs(fd[best]) + bound[best], (old, fd[best])
        assert_close(exact, fd, bound, [f"d{n}/d{u}" for n in names])


@pytest.mark.parametrize("P_g", POWERS)
@pytest.mark.parametrize("speed_reference", [1, 2])
@pytest.mark.parametrize("shaft", [1, 2], ids=["internal", "external"])
@pytest.mark.parametrize("turbine", TURBINES)
def test_co_simulation_outputs(make_slave, vr, model_description, turbine, shaft,
                               speed_reference, P_g):
    s = cs_instance(make_slave, vr, turbine, shaft, speed_reference, P_g)
    names = outputs_of(model_description)
    y = lambda: s.getReal([vr[n] for n in names])
    scale = np.maximum(1.0, np.abs(y()))
    check_inputs(s, vr, names, y, scale, P_g, old_fails=turbine == 1)


@pytest.mark.parametrize("penstock", [None, RIGID], ids=["default", "rigid"])
@pytest.mark.parametrize("P_g", POWERS)
@pytest.mark.parametrize("shaft", [1, 2], ids=["internal", "external"])
@pytest.mark.parametrize("turbine", TURBINES)
def test_model_exchange_outputs_and_derivatives(make_model, vr, model_description, turbine,
                                                shaft, P_g, penstock):
    integers = {vr["turbine_model"]: turbine, vr["shaft_model"]: shaft}
    if penstock is not None:
        integers[vr["penstock_model"]] = penstock
    check_model_exchange(make_model(), vr, model_description, integers, P_g,
                         old_fails=turbine == 1)


def check_model_exchange(m, vr, model_description, integers, P_g, old_fails):
    """Every output and derivative w.r.t. every input and state, near the
    equilibrium at P_g of the structure `integers`."""
    m.start(values={vr["P_g"]: P_g}, integers=integers)
    nx = model_description.numberOfContinuousStates
    outputs = outputs_of(model_description)
    names = outputs + [d.variable.name for d in model_description.derivatives]
    states = [d.variable.derivative.name for d in model_description.derivatives]
    refs = [vr[n] for n in names]

    def y():
        dx = (ctypes.c_double * nx)()
        m.getDerivatives(dx, nx)
        return list(m.getReal([vr[n] for n in outputs])) + list(dx)

    # In equilibrium q_hr = q: the throttle's f_p0*s*|s| (s = q_hr - q) has
    # a jump of curvature there, where a central difference is O(h), not
    # O(h^4) (s*|s| is odd). The derivatives are exact at any state, so
    # the headrace flow is moved off it by ten steps.
    x0 = (ctypes.c_double * nx)()
    m.getContinuousStates(x0, nx)
    x0 = list(x0)
    x0[states.index("q_hr")] += 10 * STEP
    m.setContinuousStates((ctypes.c_double * nx)(*x0), nx)
    scale = np.maximum(1.0, np.abs(y()))
    check_inputs(m, vr, names, y, scale, P_g, old_fails=old_fails)
    for k, state in enumerate(states):
        exact = m.getDirectionalDerivative(refs, [vr[state]], [1.0])

        def at(value):
            x = list(x0)
            x[k] = value
            m.setContinuousStates((ctypes.c_double * nx)(*x), nx)
            return y()

        fd, floor = column(exact, at, x0[k], scale)
        at(x0[k])
        assert_close(exact, fd, floor, [f"d{n}/d{state}" for n in names])


# Pump mode (docs/model.md §16): the same dual-number path through the pump's
# characteristic; absorbing 0.8 and 0.95 pu, inside the zone.
PUMP_POWERS = [-0.8, -0.95]


@pytest.mark.parametrize("P_g", PUMP_POWERS)
@pytest.mark.parametrize("shaft", [1, 2], ids=["internal", "external"])
def test_co_simulation_outputs_pumping(make_slave, vr, model_description, shaft, P_g):
    s = make_slave()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setInteger([vr["operating_mode"], vr["shaft_model"]], [2, shaft])
    s.setReal([vr["P_g"]], [P_g])
    s.exitInitializationMode()
    names = outputs_of(model_description)
    y = lambda: s.getReal([vr[n] for n in names])
    scale = np.maximum(1.0, np.abs(y()))
    check_inputs(s, vr, names, y, scale, P_g, old_fails=False)


@pytest.mark.parametrize("penstock", [None, RIGID], ids=["default", "rigid"])
@pytest.mark.parametrize("P_g", PUMP_POWERS)
@pytest.mark.parametrize("shaft", [1, 2], ids=["internal", "external"])
def test_model_exchange_outputs_and_derivatives_pumping(make_model, vr, model_description,
                                                        shaft, P_g, penstock):
    integers = {vr["operating_mode"]: 2, vr["shaft_model"]: shaft}
    if penstock is not None:
        integers[vr["penstock_model"]] = penstock
    check_model_exchange(make_model(), vr, model_description, integers, P_g, old_fails=False)
