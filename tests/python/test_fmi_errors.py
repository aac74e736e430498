"""Every refusal: fmi2Error (or NULL from fmi2Instantiate), a log message that
names the function and the cause, and nothing changed."""

import ctypes
import math

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2CoSimulation, fmi2ModelExchange

ERROR = 3


def refused(s, call, *words):
    """`call` fails with fmi2Error and the last log message contains `words`."""
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == ERROR
    message = s.last_message()
    for w in words:
        assert w in message, f"{w!r} not in {message!r}"
    assert s.messages[-1][:2] == (ERROR, "logStatusError")
    return message


@pytest.fixture
def stepping(make_slave):
    s = make_slave()
    s.start()
    return s


def raw_instantiate(s, kind, guid):
    return s.fmi2Instantiate(b"raw", kind, guid.encode(), b"file:///nowhere",
                             ctypes.byref(s.log_callbacks), 0, 0)


def test_wrong_guid_is_refused(make_slave, model_description):
    s = make_slave(instantiate=False)
    assert raw_instantiate(s, fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}") is None
    assert "fmuGUID" in s.last_message() and model_description.guid in s.last_message()
    s.freeLibrary()


def test_unknown_fmu_type_is_refused(make_slave, model_description):
    s = make_slave(instantiate=False)
    assert raw_instantiate(s, 7, model_description.guid) is None
    message = s.last_message()
    assert "fmuType = 7" in message and "fmi2CoSimulation" in message
    assert "fmi2ModelExchange" in message
    s.freeLibrary()


def test_model_exchange_is_accepted(make_slave, model_description):
    s = make_slave(instantiate=False)
    c = raw_instantiate(s, fmi2ModelExchange, model_description.guid)
    assert c is not None
    s.fmi2FreeInstance(c)
    s.freeLibrary()


def test_null_callbacks_are_refused(make_slave, model_description):
    s = make_slave(instantiate=False)
    assert s.fmi2Instantiate(b"raw", fmi2CoSimulation, model_description.guid.encode(),
                             b"", None, 0, 0) is None
    s.freeLibrary()


def test_version_and_platform(make_slave):
    s = make_slave()
    assert s.getVersion() == "2.0"
    assert s.getTypesPlatform() == "default"


def test_do_step_before_initialisation(make_slave):
    s = make_slave()
    refused(s, lambda: s.doStep(0.0, 0.01), "fmi2DoStep", "Instantiated")


def test_exit_initialisation_without_enter(make_slave):
    s = make_slave()
    refused(s, s.exitInitializationMode, "fmi2ExitInitializationMode", "Instantiated")


def test_get_before_initialisation(make_slave, vr):
    s = make_slave()
    refused(s, lambda: s.getReal([vr["omega"]]), "fmi2GetReal", "Instantiated")


def test_setup_experiment_twice(make_slave):
    s = make_slave()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    refused(s, lambda: s.setupExperiment(startTime=0.0), "fmi2SetupExperiment", "InitializationMode")


def test_fixed_parameter_in_step_complete(stepping, vr):
    refused(stepping, lambda: stepping.setReal([vr["T_w"]], [2.0]),
            "fmi2SetReal", "T_w", "fixed", "StepComplete", "2")


def test_structural_parameter_in_step_complete(stepping, vr):
    refused(stepping, lambda: stepping.setInteger([vr["turbine_model"]], [2]),
            "fmi2SetInteger", "turbine_model", "StepComplete")


def test_tunable_parameter_in_step_complete_is_accepted(stepping, vr):
    stepping.setReal([vr["k_p"]], [2.0])
    assert stepping.getReal([vr["k_p"]]) == [2.0]
    stepping.doStep(0.0, 0.01)


def test_set_output(stepping, vr):
    refused(stepping, lambda: stepping.setReal([vr["omega"]], [1.0]), "fmi2SetReal", "omega", "output")


def test_set_calculated_parameter(make_slave, vr):
    s = make_slave()
    refused(s, lambda: s.setReal([vr["Z_0"]], [1.0]), "fmi2SetReal", "Z_0", "calculated parameter")


def test_set_local(stepping, vr):
    refused(stepping, lambda: stepping.setReal([vr["x_i"]], [0.0]), "fmi2SetReal", "x_i", "local")


def test_unknown_value_reference(stepping):
    refused(stepping, lambda: stepping.getReal([99999]), "fmi2GetReal", "99999")


def test_integer_variable_through_get_real(stepping, vr):
    refused(stepping, lambda: stepping.getReal([vr["turbine_model"]]),
            "fmi2GetReal", "turbine_model", "Integer")


@pytest.mark.parametrize("getter", ["getBoolean", "getString"])
def test_no_boolean_or_string_variables(stepping, getter):
    kind = getter.removeprefix("get")
    refused(stepping, lambda: getattr(stepping, getter)([0]), "value reference 0 is turbine_model",
            f"no {kind} variables")


def test_set_boolean_refused(stepping):
    refused(stepping, lambda: stepping.setBoolean([0], [True]), "fmi2SetBoolean", "no Boolean")


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_input(stepping, vr, value):
    refused(stepping, lambda: stepping.setReal([vr["P_g"]], [value]),
            "fmi2SetReal", "P_g", "not a finite number")


def test_input_out_of_range(stepping, vr):
    refused(stepping, lambda: stepping.setReal([vr["P_g"]], [5.0]), "fmi2SetReal", "P_g = 5", "[-2, 2]")


def test_parameter_out_of_range_before_init(make_slave, vr):
    s = make_slave()
    refused(s, lambda: s.setInteger([vr["turbine_model"]], [7]), "turbine_model = 7", "[1, 4]")


def test_array_set_with_one_bad_element_changes_nothing(stepping, vr):
    names = ["P_g", "omega_ref"]
    before = stepping.getReal([vr[n] for n in names])
    refused(stepping, lambda: stepping.setReal([vr[n] for n in names], [0.7, 99.0]),
            "omega_ref = 99")
    assert stepping.getReal([vr[n] for n in names]) == before


def test_error_state_allows_only_reset_and_getters(stepping, vr):
    refused(stepping, lambda: stepping.setReal([vr["P_g"]], [5.0]))
    refused(stepping, lambda: stepping.doStep(0.0, 0.01), "fmi2DoStep", "Error")
    stepping.getReal([vr["omega"]])
    stepping.reset()
    stepping.start()
    stepping.doStep(0.0, 0.01)


def test_do_step_at_wrong_communication_point(stepping):
    stepping.doStep(0.0, 0.1)
    stepping.doStep(0.10000000000000003, 0.1)  # FMPy's arithmetic: tolerated
    refused(stepping, lambda: stepping.doStep(0.5, 0.1), "fmi2DoStep", "0.5", "0.2")


@pytest.mark.parametrize("h", [0.0, -0.01, math.nan])
def test_non_positive_step_size(stepping, h):
    refused(stepping, lambda: stepping.doStep(0.0, h), "fmi2DoStep", "communicationStepSize")


def test_step_past_stop_time(make_slave):
    s = make_slave()
    s.start(stop_time=0.05)
    s.doStep(0.0, 0.05)
    refused(s, lambda: s.doStep(0.05, 0.01), "fmi2DoStep", "stopTime")


def test_step_to_stop_time_within_tolerance(make_slave):
    s = make_slave()
    s.start(stop_time=0.3)
    t = 0.0
    for _ in range(3):
        s.doStep(t, 0.1)
        t += 0.1  # 0.30000000000000004 > 0.3: within tolerance
    assert t > 0.3


def test_stop_time_before_start_time(make_slave):
    s = make_slave()
    refused(s, lambda: s.setupExperiment(startTime=1.0, stopTime=0.5), "stopTime")


def test_cancel_step(stepping):
    refused(stepping, lambda: stepping.fmi2CancelStep(stepping.component), "fmi2CancelStep")


def test_directional_derivative_refuses_a_parameter(stepping, vr):
    # Supported (providesDirectionalDerivative); the knowns must be inputs or states.
    assert len(stepping.getDirectionalDerivative([vr["omega"]], [vr["P_g"]], [1.0])) == 1
    refused(stepping, lambda: stepping.getDirectionalDerivative([vr["omega"]], [vr["T_w"]], [1.0]),
            "fmi2GetDirectionalDerivative", "T_w", "knowns must be")


def test_unknown_log_category(stepping):
    stepping.setDebugLogging(True, ["logEvents", "logStatusError"])
    refused(stepping, lambda: stepping.setDebugLogging(True, ["logNothing"]), "logNothing")


def test_status_inquiries(stepping):
    stepping.doStep(0.0, 0.25)
    assert stepping.getRealStatus(2) == 0.25  # fmi2LastSuccessfulTime
    assert stepping.getBooleanStatus(3) is False or stepping.getBooleanStatus(3) == 0
    refused(stepping, lambda: stepping.getStringStatus(1), "fmi2GetStringStatus")


def test_terminate_then_step(stepping):
    stepping.terminate()
    refused(stepping, lambda: stepping.doStep(0.0, 0.01), "fmi2DoStep", "Terminated")


def test_null_arrays_are_refused(stepping):
    refused(stepping, lambda: stepping.fmi2GetReal(stepping.component, None, 1, None), "null pointer")


@pytest.mark.parametrize("value, shown", [(-0.01, "R_p = -0.01"), (0.2000001, "R_p = 0.2000001"),
                                          (math.nan, "R_p = NaN"), (math.inf, "R_p = inf")])
def test_droop_outside_its_range_is_refused_and_changes_nothing(make_slave, vr, value, shown):
    """R_p is fixed, range [0, 0.2]: a bad value in initialisation is refused
    with the variable, value and range named, and the earlier value kept."""
    s = make_slave()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([vr["R_p"]], [0.04])
    message = refused(s, lambda: s.setReal([vr["R_p"]], [value]), "fmi2SetReal")
    assert "R_p" in message and "[0, 0.2]" in message, message
    assert shown.split(" = ")[1].lower() in message.lower(), message
    assert s.getReal([vr["R_p"]]) == [0.04]


def test_droop_is_fixed_while_stepping(stepping, vr):
    refused(stepping, lambda: stepping.setReal([vr["R_p"]], [0.05]),
            "fmi2SetReal", "R_p", "fixed", "StepComplete")
    assert stepping.getReal([vr["R_p"]]) == [0.0]
