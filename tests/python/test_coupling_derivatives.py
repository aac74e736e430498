"""fmi2GetRealOutputDerivatives and fmi2SetRealInputDerivatives through
FMPy's low-level API (docs/coupling.md)."""


import pytest
from fmpy.fmi1 import FMICallException


from vshp.coupling import common as cc

OUTPUTS = ["omega", "speed_rpm", "P_m", "P_m_MW", "T_m", "q", "Q", "h", "H", "h_j",
           "x_st", "q_hr", "q_in", "q_t", "h_t", "g", "g_ref", "kappa", "eta_h", "eta_total",
           "P_avail"]


def s1_slave(make_slave, vr, shaft_model=1, tolerance=1e-11):
    s = make_slave()
    s.setupExperiment(tolerance=tolerance, startTime=0.0)
    s.enterInitializationMode()
    s.setInteger([vr["turbine_model"], vr["penstock_model"], vr["shaft_model"]],
                 [1, 2, shaft_model])
    s.setReal([vr["T_d"], vr["P_g"]], [cc.T_D, cc.P_G0])
    s.exitInitializationMode()
    return s


def richardson(s, names, vr, h):
    """Second-order forward difference from steps h and 2h (FMU state restored)."""
    refs = [vr[n] for n in names]
    t = 0.0 if not hasattr(s, "t") else s.t
    y0 = s.getReal(refs)
    state = s.getFMUstate()
    s.doStep(t, h)
    y1 = s.getReal(refs)
    s.setFMUstate(state)
    s.doStep(t, 2 * h)
    y2 = s.getReal(refs)
    s.setFMUstate(state)
    s.freeFMUstate(state)
    return [(4 * (a - c) - (b - c)) / (2 * h) for a, b, c in zip(y1, y2, y0)]


def advance(s, vr, t_end, dt=0.01):
    t = 0.0
    while t < t_end - 1e-9:
        s.setReal([vr["P_g"]], [cc.p_g(t)])
        s.doStep(t, dt)
        t += dt
    s.t = t
    return t


@pytest.mark.parametrize("when", [2.0, 5.5, 8.0])
def test_output_derivatives_match_finite_differences(make_slave, vr, when):
    s = s1_slave(make_slave, vr)
    advance(s, vr, when)
    exact = s.getRealOutputDerivatives([vr[n] for n in OUTPUTS], [1] * len(OUTPUTS))
    fd = richardson(s, OUTPUTS, vr, 1e-4)
    for name, d, f in zip(OUTPUTS, exact, fd):
        scale = max(abs(f), 1e-4 * max(1.0, abs(s.getReal([vr[name]])[0])))
        assert abs(d - f) <= 1e-4 * scale + 1e-9, (name, d, f)
    if when > cc.T_STEP:
        # After the step the transient is under way: the check is not vacuous.
        assert abs(exact[OUTPUTS.index("omega")]) > 1e-4


def test_output_derivatives_external_shaft_follow_the_input_ramp(make_slave, vr):
    s = s1_slave(make_slave, vr, shaft_model=2)
    s.setReal([vr["omega_shaft"]], [0.99])
    s.setRealInputDerivatives([vr["omega_shaft"]], [1], [0.01])
    s.doStep(0.0, 0.5)
    s.t = 0.5
    d_omega, d_rpm, d_pm = s.getRealOutputDerivatives(
        [vr["omega"], vr["speed_rpm"], vr["P_m"]], [1, 1, 1])
    assert d_omega == pytest.approx(0.01, rel=1e-6)
    assert d_rpm == pytest.approx(0.01 * 750.0, rel=1e-6)
    # The input follows u + du/dt*(t - t_c) and GetReal reports it.
    assert s.getReal([vr["omega_shaft"], vr["omega"]]) == pytest.approx([0.995, 0.995], abs=1e-12)
    fd = richardson(s, ["P_m"], vr, 1e-4)[0]
    assert d_pm == pytest.approx(fd, rel=2e-3, abs=1e-9)


def test_input_ramp_equals_a_finely_sampled_input(make_slave, vr):
    """One step with a ramping P_g = 0.5 + 0.2*t against 1 ms steps of the
    same ramp held piecewise, and against one step with P_g held."""
    def run(substeps, derivative):
        s = s1_slave(make_slave, vr, tolerance=1e-10)
        h = 1.0 / substeps
        for k in range(substeps):
            s.setReal([vr["P_g"]], [0.5 + 0.2 * (k + 0.5 * (not derivative)) * h])
            if derivative:
                s.setRealInputDerivatives([vr["P_g"]], [1], [0.2])
            s.doStep(k * h, h)
        return s.getReal([vr["omega"], vr["g"]])

    ramp = run(1, True)
    fine = run(1000, False)  # midpoint samples: second order in h
    held = run(1, False)
    assert ramp == pytest.approx(fine, abs=1e-8)
    assert abs(held[0] - fine[0]) > 100 * abs(ramp[0] - fine[0])


def test_set_real_resets_the_input_derivative(make_slave, vr):
    s = s1_slave(make_slave, vr, shaft_model=2)
    s.setRealInputDerivatives([vr["omega_shaft"]], [1], [0.02])
    s.doStep(0.0, 0.5)
    assert s.getReal([vr["omega_shaft"]])[0] == pytest.approx(1.01, abs=1e-12)
    # The ramp goes on over further steps until the next fmi2SetReal ...
    s.doStep(0.5, 0.5)
    assert s.getReal([vr["omega_shaft"]])[0] == pytest.approx(1.02, abs=1e-12)
    # ... which starts a held input.
    s.setReal([vr["omega_shaft"]], [1.0])
    s.doStep(1.0, 0.5)
    assert s.getReal([vr["omega_shaft"], vr["omega"]]) == pytest.approx([1.0, 1.0], abs=1e-12)
    d, = s.getRealOutputDerivatives([vr["omega"]], [1])
    assert d == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("order, text", [(2, "first order only"), (0, "start at 1")])
def test_input_derivative_orders_other_than_one_are_refused(make_slave, vr, order, text):
    s = s1_slave(make_slave, vr)
    with pytest.raises(FMICallException):
        s.setRealInputDerivatives([vr["P_g"]], [order], [0.1])
    assert text in s.last_message()


@pytest.mark.parametrize("name", ["omega", "T_a"])
def test_input_derivative_of_a_non_input_is_refused(make_slave, vr, name):
    s = s1_slave(make_slave, vr)
    with pytest.raises(FMICallException):
        s.setRealInputDerivatives([vr[name]], [1], [0.1])
    assert "not a continuous input" in s.last_message()


@pytest.mark.parametrize("name, order, text", [("omega", 2, "orders 1 to 1"),
                                               ("P_g", 1, "not an output")])
def test_output_derivative_refusals(make_slave, vr, name, order, text):
    s = s1_slave(make_slave, vr)
    with pytest.raises(FMICallException):
        s.getRealOutputDerivatives([vr[name]], [order])
    assert text in s.last_message()


def test_capability_flags(model_description):
    cs = model_description.coSimulation
    assert cs.canInterpolateInputs is True
    assert cs.maxOutputDerivativeOrder == 1
