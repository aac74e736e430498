"""Robustness through FMPy's own high-level host (docs/robustness.md): a Discard in the
middle of simulate_fmu ends the run cleanly with finite outputs up to the
last successful time; refused start values are reported, not crashed on.
The bad-input matrix, fault scenarios, soak and threads are in
tests/robustness.rs (through the C ABI)."""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException


def test_stall_inside_simulate_fmu_ends_with_finite_outputs(fmu_path, capfd):
    # P_g far above what the turbine gives from t = 1 s: omega falls to
    # omega_min and the FMU discards; FMPy stops at the last successful time.
    inputs = np.array([(0.0, 0.6), (1.0, 0.6), (1.0, 1.9), (100.0, 1.9)],
                      dtype=[("time", np.float64), ("P_g", np.float64)])
    # FMPy's own logger (prints): passing `logger=` to simulate_fmu makes the
    # next simulate_fmu in the process crash inside FMPy's logger proxy.
    result = simulate_fmu(fmu_path, stop_time=100.0, output_interval=0.05, input=inputs,
                          output=["omega", "P_m", "h", "q", "g"])
    t_end = result["time"][-1]
    assert 1.0 < t_end < 100.0, f"no Discard: run ended at {t_end}"
    for name in ("omega", "P_m", "h", "q", "g"):
        assert all(math.isfinite(x) for x in result[name]), name
    assert result["omega"][-1] < 0.3
    text = capfd.readouterr().out
    assert "stall" in text and "omega_min" in text, text[-500:]


@pytest.mark.parametrize("name,value", [("T_w", math.nan), ("T_w", -1.0), ("turbine_model", 9),
                                        ("P_g", math.inf)])
def test_bad_start_value_is_refused_by_simulate_fmu(fmu_path, name, value):
    with pytest.raises(FMICallException) as e:
        simulate_fmu(fmu_path, stop_time=1.0, output_interval=0.1, start_values={name: value})
    assert e.value.status == 3
