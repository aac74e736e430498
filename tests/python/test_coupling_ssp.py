"""Generator.fmu on its own and with VSHP.fmu as an SSP system run by FMPy
(docs/coupling.md)."""

import pathlib
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT

from vshp.coupling import common as cc
from vshp.coupling import ssp as coupling_ssp

GENERATOR = ROOT / "target" / "fmu" / "Generator.fmu"
T_END, DT = 40.0, 0.01


def test_generator_fmu_validates():
    assert GENERATOR.is_file(), "cargo build --release packages target/fmu/Generator.fmu"
    assert validate_fmu(str(GENERATOR)) == []


def test_generator_lag_and_speed_guard():
    # P* = 0.5 -> 1.4 at 5 s; at omega = 0.85 the guard allows
    # P_max*(0.85 - 0.8)/(0.9 - 0.8) = 0.55, reached by a plain lag (slope <= 0.5 pu/s).
    r = simulate_fmu(str(GENERATOR), stop_time=10.0, output_interval=0.01,
                     relative_tolerance=1e-10, start_values={"P_step": 0.9, "omega": 0.85})
    t, p = r["time"], r["P_g"]
    assert p[t < 5.0] == pytest.approx(0.5, abs=1e-12)
    i = np.searchsorted(t, 5.1 - 1e-9)
    assert p[i] == pytest.approx(0.55 + (0.5 - 0.55) * np.exp(-1.0), rel=1e-9)
    assert p[-1] == pytest.approx(0.55, rel=1e-9)
    assert r["P_lim"][-1] == pytest.approx(0.55, rel=1e-12)
    assert r["P_e"] == pytest.approx(p, abs=0.0)


def test_generator_ramp_limit_then_lag():
    # At full speed the target is P_max = 1.1: the lag's slope (1.1 - P_g)/T_p
    # is cut to P_rate = 1 pu/s until P_g = 1.0 (t = 5.5 s), then the lag runs free.
    r = simulate_fmu(str(GENERATOR), stop_time=8.0, output_interval=0.01,
                     relative_tolerance=1e-10, start_values={"P_step": 0.9})
    t, p = r["time"], r["P_g"]
    ramp = (t > 5.0) & (t <= 5.5)
    assert p[ramp] == pytest.approx(0.5 + (t[ramp] - 5.0), abs=1e-9)
    lag = t > 5.5
    assert p[lag] == pytest.approx(1.1 - 0.1 * np.exp(-(t[lag] - 5.5) / 0.1), abs=1e-8)


@pytest.fixture(scope="module")
def ssp_result():
    return coupling_ssp.run(T_END, DT)


def test_ssp_parameters_take_effect(ssp_result):
    r = ssp_result
    # Operating point from the parameter set (P_g = 0.5, not the FMU's 0.6) ...
    assert r["vshp.P_m"][0] == pytest.approx(0.5, abs=2e-3)
    # ... and the generator's set-point step 0.5 -> 0.9 at 5 s.
    assert r["generator.P_g"][-1] == pytest.approx(0.9, abs=1e-9)
    assert r["vshp.omega"].min() < 0.85


def test_ssp_equals_the_single_process_coupling(ssp_result):
    """FMPy's SSP master is Jacobi with connectors starting at 0: the same
    scheme in Python gives the same trajectory, to rounding."""
    ref = cc.fmu_pair(DT, T_END, zero_start=True)
    # simulate_ssp labels each row with the step's start time and holds the
    # values at its end.
    omega = np.array([row[1] for row in ref[1:]])
    p_g = np.array([row[3] for row in ref[1:]])
    n = min(len(omega), len(ssp_result))
    assert np.abs(ssp_result["vshp.omega"][:n] - omega[:n]).max() < 1e-9
    assert np.abs(ssp_result["generator.P_g"][:n] - p_g[:n]).max() < 1e-9


def test_fmpy_zero_start_is_a_small_transient():
    """How much FMPy's first step with 0 on the inputs changes the run."""
    proper = cc.fmu_pair(DT, T_END, tolerance=1e-6)
    zero = cc.fmu_pair(DT, T_END, zero_start=True, tolerance=1e-6)
    diff = max(abs(a[1] - b[1]) for a, b in zip(proper, zero))
    assert diff < 2e-3


def test_docs_cli_examples():
    """The shell commands of docs/coupling.md."""
    import subprocess
    fmpy = pathlib.Path(sys.executable).with_name("fmpy")
    for fmu in ("VSHP.fmu", "Generator.fmu"):
        out = subprocess.run([str(fmpy), "validate", str(ROOT / "target" / "fmu" / fmu)],
                             capture_output=True, text=True, timeout=60)
        assert out.returncode == 0 and "No problems found" in out.stdout, out.stdout + out.stderr
    out = subprocess.run([sys.executable, "-m", "vshp", "ssp", "--stop-time", "10"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "omega" in out.stdout
