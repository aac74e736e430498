"""The grid study's master (analysis/vshp_grid, docs/grid-study.md): ANDES's IEEE
14-bus system with the unit (converter FMU + VSHP.fmu) at bus 8.

Checked against what the master does not compute itself: the undisturbed start
(nothing may move), ANDES run alone (one uninterrupted run with its own time step),
the shaft's energy balance, and the HELICS federation of the same calls. The runs
are shortened where the quantity tested is settled (the G1 nadir falls at t ~ 3.5 s).
"""

import sys

import numpy as np
import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "analysis"))
from vshp_grid import batch, checks, federation, master  # noqa: E402
from vshp_grid.unit import missing_fmus  # noqa: E402

MODELS = list(master.TURBINE_MODELS)
T_NADIR = 10.0  # s, the G1 runs compared for their nadir


@pytest.fixture(scope="module")
def runs(fmu_path):
    missing = missing_fmus()
    if missing:
        pytest.fail(f"missing {missing}: run `cargo build --release`")
    specs = {
        "undisturbed": ((1, "droop_inertia"), {"disturbance": None}),
        "none_60": ((1, "none"), {}),
        "unguarded": ((1, "overload_unguarded"), {}),
        "guarded": ((1, "overload_guarded"), {}),
    }
    for m in MODELS:
        for case in ("none", "droop", "droop_inertia"):
            specs[(m, case)] = ((m, case), {"t_end": T_NADIR})
    return dict(zip(specs, batch.run_many(specs.values())))


def test_undisturbed_start_does_not_drift(runs):
    r = runs["undisturbed"]
    assert r.data["t"][-1] == pytest.approx(60.0) and not r.stalled
    drift = checks.drift(r)
    assert max(drift.values()) < 1e-6, drift
    # The start is the power flow's: the unit at 0.6 pu, the grid at 60 Hz.
    assert r.data["P_inj"][0] == pytest.approx(0.6, abs=1e-9)
    assert r.data["P_g"][0] == pytest.approx(0.6, abs=1e-12)
    assert r.data["f_coi"][0] == pytest.approx(1.0, abs=1e-12)


def test_support_off_equals_andes_alone(runs):
    r = runs["none_60"]
    assert r.data["t"][-1] == pytest.approx(60.0)
    diff = checks.andes_alone_difference(r)
    assert diff <= 2e-4, diff
    # Not a trivial run: the load step pulls the frequency down by ~0.3 Hz.
    assert r.metrics()["nadir_hz"] < 59.75


def test_support_raises_the_nadir_for_every_turbine_model(runs):
    for m in MODELS:
        none, droop, inertia = (runs[(m, c)].metrics()["nadir_hz"]
                                for c in ("none", "droop", "droop_inertia"))
        assert droop > none + 0.01, (m, none, droop)
        assert inertia > droop + 0.005, (m, droop, inertia)
        # Without support the unit holds its power: the grid cannot tell the models apart.
        assert np.array_equal(runs[(m, "none")].data["f_coi"], runs[(1, "none")].data["f_coi"])


def test_the_units_energy_balance_closes(runs):
    for key in ("guarded", (1, "droop_inertia"), (2, "droop"), (3, "droop"), (4, "droop")):
        e = checks.energy_balance(runs[key])
        # The kinetic energy really moves (pu*s) ...
        assert e["max_kinetic_change_pu_s"] > 0.05, (key, e)
        # ... and turbine power minus converter power accounts for it.
        assert e["relative"] < 1e-4, (key, e)


def test_unguarded_overload_stalls_and_the_master_stops_cleanly(runs):
    r = runs["unguarded"]
    assert r.stalled
    assert 5.0 < r.t_stop < 60.0
    assert "stall" in r.stop_message and "omega" in r.stop_message
    # The run ends at the last communication point before the stall, nothing after it.
    t = r.data["t"]
    assert t[-1] <= r.t_stop < t[-1] + master.DT + 1e-9
    assert np.all(np.isfinite(np.column_stack(list(r.data.values()))))
    assert r.metrics()["stalled"] is True


def test_guarded_overload_rides_through(runs):
    r = runs["guarded"]
    assert not r.stalled and r.data["t"][-1] == pytest.approx(60.0)
    m = r.metrics()
    # The guard held the speed above its trip point, at the price of the power asked.
    assert m["omega_min"] > 0.8
    assert m["P_g_max"] == pytest.approx(1.1, abs=1e-6)
    assert r.data["P_g"][-1] < 1.1 - 0.01


def test_helics_federation_equals_the_master(fmu_path):
    pids = []
    fed = federation.run(1, "droop_inertia", t_end=4.0, timeout=300.0, pids=pids)
    ref = master.run(1, "droop_inertia", t_end=4.0)
    assert len(fed.data["t"]) == 201
    assert federation.max_difference(fed, ref) <= 1e-9
    assert fed.timing["returncodes"] == [0, 0, 0]
    # Something happened in those 4 s: the step at 2 s moved the unit's power.
    assert fed.data["P_g"].max() > 0.62


def test_helics_federation_stops_cleanly_at_a_stall(fmu_path):
    """The unit federate's fmi2Discard ends both federates at the master's step. A stall
    speed of 0.97 (VSHP's omega_min) brings it forward to t ~ 3.4 s."""
    overrides = {"plant": {"omega_min": 0.97}}
    fed = federation.run(1, "overload_unguarded", t_end=10.0, timeout=300.0, **overrides)
    ref = master.run(1, "overload_unguarded", t_end=10.0, **overrides)
    assert fed.stalled and ref.stalled and fed.t_stop == ref.t_stop < 10.0
    assert "omega_min = 0.97" in fed.stop_message
    assert federation.max_difference(fed, ref) <= 1e-9
    assert fed.timing["returncodes"] == [0, 0, 0]


def test_rocof_is_the_steepest_half_second_slope():
    t = np.arange(0, 5.0001, 0.02)
    f = np.where(t < 2, 60.0, 60.0 - 0.4 * (t - 2))
    f = np.where(t > 3, 59.6, f)
    assert master.rocof(t, f, 2.0) == pytest.approx(-0.4, abs=1e-12)
    assert master.rocof(t, f, None) == 0.0
