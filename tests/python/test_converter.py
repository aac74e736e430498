"""Generator.fmu as the unit's converter (docs/model.md §13), alone through
FMPy, against numbers worked out here from the control law: droop share,
virtual inertia on a frequency ramp, the speed guard's formula, refusals."""

import sys

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from conftest import ROOT, FMU2SlaveLogged

sys.path.insert(0, str(ROOT / "scripts"))
import coupling_common as cc  # noqa: E402

DT = 0.02
ERROR = 3


class Converter(cc.Plant):
    """cc.Plant on Generator.fmu, keeping the log messages."""

    def close(self):
        # After a refusal the instance is in the Error state: fmi2Terminate is not allowed.
        self.fmu.freeInstance()


@pytest.fixture(scope="module")
def unzipped(tmp_path_factory):
    return extract(str(cc.GENERATOR), unzipdir=str(tmp_path_factory.mktemp("gen")))


@pytest.fixture
def converter(unzipped):
    made = []

    def make(start=None, tolerance=1e-10):
        c = Converter(cc.GENERATOR, "converter", start, unzipped, tolerance,
                      slave=FMU2SlaveLogged, logging_on=True)
        made.append(c)
        return c

    yield make
    for c in made:
        c.close()


def run(c, seconds):
    for _ in range(round(seconds / DT)):
        c.step(DT)


def test_validates_with_the_three_inputs():
    assert validate_fmu(str(cc.GENERATOR)) == []
    md = read_model_description(str(cc.GENERATOR))
    inputs = sorted(v.name for v in md.modelVariables if v.causality == "input")
    assert inputs == ["P_ref", "f_grid", "omega"]
    assert md.coSimulation.modelIdentifier == "Generator"
    assert md.coSimulation.canInterpolateInputs


@pytest.mark.parametrize("f, dz, share", [
    (0.995, 0.0, 20 * 0.005),      # under-frequency: more power
    (1.004, 0.0, -20 * 0.004),     # over-frequency: less
    (0.995, 0.002, 20 * 0.003),    # the band's width is taken off
    (0.999, 0.002, 0.0),           # inside the band: nothing
])
def test_droop_steady_share_is_k_f_times_the_deviation(converter, f, dz, share):
    c = converter({"P_ref": 0.5, "dz": dz})
    assert c.get("P_g") == [0.5]
    c.set("f_grid", f)
    run(c, 3.0)
    P_g, P_e, P_droop = c.get("P_g", "P_e", "P_droop")
    assert P_droop == pytest.approx(share, abs=1e-14)
    assert P_g == pytest.approx(0.5 + share, abs=1e-9)
    assert P_e == P_g


@pytest.mark.parametrize("H_v, rate", [(4.0, -0.005), (2.5, 0.01)])
def test_virtual_inertia_is_minus_2_h_v_df_dt_on_a_ramp(converter, H_v, rate):
    c = converter({"P_ref": 0.5, "K_f": 0.0, "H_v": H_v})
    c.set_rate("f_grid", rate)
    run(c, 2.0)
    expected = -2.0 * H_v * rate
    P_inertia, P_g, f_grid = c.get("P_inertia", "P_g", "f_grid")
    assert f_grid == pytest.approx(1.0 + 2.0 * rate, abs=1e-12)
    assert P_inertia == pytest.approx(expected, rel=1e-9)
    assert P_g == pytest.approx(0.5 + expected, abs=1e-8)


@pytest.mark.parametrize("omega", [0.95, 0.9, 0.88, 0.85, 0.81, 0.8, 0.7])
def test_speed_guard_follows_its_formula(converter, omega):
    c = converter({"P_ref": 1.0, "omega": 1.0})
    c.set("omega", omega)
    run(c, 3.0)
    guard = 1.1 * min(max((omega - 0.8) / (0.9 - 0.8), 0.0), 1.0)
    P_lim, P_g = c.get("P_lim", "P_g")
    assert P_lim == pytest.approx(guard, abs=1e-12)
    assert P_g == pytest.approx(min(1.0, guard), abs=1e-9)


def test_guard_off_with_omega_trip_zero(converter):
    c = converter({"P_ref": 1.0, "omega_trip": 0.0, "omega": 0.5})
    run(c, 1.0)
    assert c.get("P_g", "P_lim") == [1.0, 1.1]


def test_power_limits_hold_against_a_large_droop(converter):
    c = converter({"P_ref": 0.9, "P_min": 0.2})
    c.set("f_grid", 0.98)   # +0.4 asked, P_max = 1.1 allowed
    run(c, 3.0)
    assert c.get("P_star", "P_g") == pytest.approx([1.3, 1.1], abs=1e-9)
    c.set("f_grid", 1.05)   # -1.0 asked, P_min = 0.2 allowed
    run(c, 3.0)
    assert c.get("P_g") == pytest.approx([0.2], abs=1e-9)


def refused(c, call, *words):
    """fmi2Error, a message naming the variable, value and range, nothing changed."""
    before = c.get("P_g", "P_lim", "omega_trip", "K_f", "P_min", "f_grid")
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == ERROR
    message = c.fmu.last_message()
    for w in words:
        assert w in message, f"{w!r} not in {message!r}"
    assert c.get("P_g", "P_lim", "omega_trip", "K_f", "P_min", "f_grid") == before


@pytest.mark.parametrize("name, value, words", [
    ("omega_trip", 0.95, ["omega_trip = 0.95", "omega_guard = 0.9"]),  # not below the guard
    ("omega_guard", 0.75, ["omega_trip = 0.8", "omega_guard = 0.75"]),
    ("P_min", 2.0, ["P_min = 2", "P_max = 1.1"]),
    ("K_f", -1.0, ["K_f", "-1"]),
    ("K_f", float("nan"), ["K_f", "NaN"]),
    ("f_grid", 2.0, ["f_grid", "2", "1.5"]),
    ("T_f", 0.0, ["T_f", "0"]),
    ("P_rate", 0.0, ["P_rate", "0"]),
])
def test_bad_values_between_steps_are_refused_and_change_nothing(converter, name, value, words):
    c = converter({"P_ref": 0.7})
    run(c, 0.2)
    refused(c, lambda: c.set(name, value), *words)


def test_state_restore_continues_bit_for_bit(converter):
    c = converter({"P_ref": 0.5, "H_v": 3.0})
    c.set("f_grid", 0.99)
    run(c, 0.1)
    state = c.fmu.serializeFMUstate(c.fmu.getFMUstate())
    t0 = c.t
    run(c, 0.3)
    first = c.get("P_g", "f_m", "P_inertia")
    c.fmu.setFMUstate(c.fmu.deSerializeFMUstate(state))
    c.t = t0
    run(c, 0.3)
    assert c.get("P_g", "f_m", "P_inertia") == first


def _settable():
    md = read_model_description(str(cc.GENERATOR))
    return [v for v in md.modelVariables
            if v.causality == "input" or (v.causality == "parameter" and v.variability == "tunable")]


def _bad_values(v):
    bad = [("NaN", float("nan")), ("inf", float("inf")), ("-inf", float("-inf"))]
    if v.min is not None:
        bad.append(("below min", float(v.min) - 1e-3 * (1 + abs(float(v.min)))))
    if v.max is not None:
        bad.append(("above max", float(v.max) + 1e-3 * (1 + abs(float(v.max)))))
    return bad


MATRIX = [(v.name, label, x) for v in _settable() for label, x in _bad_values(v)]


@pytest.mark.parametrize("name, label, value", MATRIX, ids=[f"{n}-{l}" for n, l, _ in MATRIX])
def test_bad_input_matrix_between_steps(converter, name, label, value):
    """Every input and tunable parameter, every kind of bad value: refused with
    the name in the message, every output unchanged, no NaN anywhere after."""
    c = converter({"P_ref": 0.6, "H_v": 2.0})
    c.set("f_grid", 0.997)
    run(c, 0.1)
    outputs = [v.name for v in c.md.modelVariables if v.causality == "output"]
    before = c.get(*outputs)
    refused(c, lambda: c.set(name, value), name)
    assert c.get(*outputs) == before
