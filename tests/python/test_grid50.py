"""The 50 Hz hydro-dominated system (python/vshp/grid/nordic44.py,
docs/grid-study-50hz.md) and the frequency-reserve tests run in it: the system's
start is a steady state, the coupling changes nothing ANDES alone would not do and
does not depend on its step, the conventional unit's start and droop follow the
mapping's closed form, and each capacity search brackets its capacity (a pass at
it, a fail 5 % above, both run again here)."""


import numpy as np
import pytest


from vshp.grid import baseline, checks, master, pumping, reserves
from vshp.grid.grid import Converter, Grid, Machine
from vshp.grid.master import Spec
from vshp.grid.nordic44 import TRIP_BUS, Nordic44
from vshp.grid.unit import missing_fmus

N44 = "nordic44"


@pytest.fixture(scope="module", autouse=True)
def fmus(fmu_path):
    missing = missing_fmus()
    if missing:
        pytest.fail(f"missing {missing}: run `cargo build --release`")


def test_one_machine_per_bus_and_the_trip_is_oulu():
    grid = Grid(Converter(), 0.6, None, system=Nordic44())
    ss = grid.ss
    buses = list(ss.GENROU.bus.v)
    assert len(buses) == len(set(buses)) == 18
    assert ss.GENROU.bus.v[list(ss.GENROU.idx.v).index(Nordic44.EVENTS["trip"].gen)] == TRIP_BUS
    assert ss.PFlow.converged and abs(grid.unit_power() - 0.6) < 1e-6


def test_undisturbed_300_s_is_flat():
    r = master.run(Spec("vshp", 1, "none", None, t_end=300.0, system=N44))
    drift = checks.drift(r)
    assert max(drift.values()) < checks.BOUNDS["drift_pu"], drift


def test_support_off_equals_andes_alone():
    r = master.run(Spec("vshp", 1, "none", "trip", t_end=12.0, system=N44))
    assert checks.andes_alone_difference(r, tstep=master.DT) <= checks.BOUNDS["andes_alone_pu"]


def test_nadir_does_not_depend_on_the_coupling_step():
    a, b = (master.run(Spec("vshp", 1, "droop_inertia", "trip", t_end=12.0, dt=dt, system=N44))
            for dt in (0.01, 0.02))
    assert checks.coupling(a, b)["nadir_difference_hz"] <= checks.BOUNDS["coupling_nadir_hz"]


def test_conventional_unit_starts_at_the_mappings_opening():
    """ANDES's HYGOV holds gate and flow in the 1000 MVA system base; the unit's
    opening read back in its own base is the mapping's closed form p0/A_t + q_nl."""
    par = baseline.hygov_parameters(0.6)
    grid = Grid(Machine(6.0, "hygov", par), 0.6, None, system=Nordic44())
    out = grid.hygov_outputs()
    assert out["g"] == pytest.approx(baseline.opening(0.6), abs=1e-9)
    assert out["P_m"] == pytest.approx(0.6, abs=1e-9)


def test_fcrd_b0_steady_share_is_its_droop():
    """The rig's HYGOV at the end of the FCR-D test: the gate moved by the speed step
    over R, the power by A_t times that plus the damping term (closed form)."""
    c = 0.05
    r = reserves.fcrd_b0(c)
    par = baseline.hygov_parameters(0.6)
    d_omega = 49.5 / 50 - 1
    dg = -d_omega / (-d_omega * par["At"] / c)
    g1 = baseline.opening(0.6) + dg
    expected = par["At"] * dg - par["Dt"] * d_omega * g1
    assert r["trace"]["dp"][-1] == pytest.approx(expected, rel=1e-3)


@pytest.mark.parametrize("unit, model", [("vshp", 1), ("B0", 1)])
def test_fcrd_search_brackets_its_capacity(unit, model):
    row = reserves.search_row((N44, "FCR-D", unit, model, 6.0, 1, 1.0))
    c = row["capacity_mw"] / reserves.S_H_MW
    assert 0 < c < reserves.C_MAX
    run = (lambda x: reserves.fcrd_vshp(model, 6.0, x)) if unit == "vshp" else reserves.fcrd_b0
    assert run(c)["pass"] and not run(c * reserves.FAIL_ABOVE)["pass"]


def test_ffr_search_in_the_grid_brackets_its_capacity():
    row = reserves.search_row((N44, "FFR", "vshp", 1, 6.0, 1, 1.0))
    c = row["capacity_mw"] / reserves.S_H_MW
    assert row["pass_at_capacity"] is True and row["fail_above"] is True
    at = reserves.ffr_grid("vshp", 1, 6.0, c, N44)
    assert at["pass"] and at["criteria"]["triggered"]
    # Activation measured against the converter's own lag: within 1.3 s, not at once.
    assert 0.1 < at["activation_s"] <= 1.3
    assert not reserves.ffr_grid("vshp", 1, 6.0, c * reserves.FAIL_ABOVE, N44)["pass"]


# --- Pumping (vshp.grid.pumping): the reserve up is absorbing less -------------------

PUMP = dict(p0=master.P_PUMP, plant=master.PUMP_PLANT)


def test_pumping_fcrd_search_brackets_its_capacity_within_the_headroom():
    """The pumping unit's FCR-D: a pass at its capacity and a fail 5 % above, run again
    here; the capacity no more than its headroom down to the converter's floor
    P_pump_min*(1 + pump_margin), within the tests' 1 % tolerance; at the end of the
    test the droop's closed form (the capacity exactly, at 49.5 Hz), i.e. the unit
    absorbs less by the capacity, and its speed has fallen."""
    row = reserves.search_row((N44, "FCR-D", "vshp", 1, 6.0, 1, 1.0, master.P_PUMP,
                               master.PUMPING))
    assert row["operating_mode"] == master.PUMPING
    c = row["capacity_mw"] / reserves.S_H_MW
    floor = row["P_pump_min"] * (1 + pumping.pump_margin())
    assert 0 < c <= (-master.P_PUMP - floor) / reserves.REACHED
    at = reserves.fcrd_vshp(1, 6.0, c, **PUMP)
    assert at["pass"] and not reserves.fcrd_vshp(1, 6.0, c * reserves.FAIL_ABOVE, **PUMP)["pass"]
    tr = at["trace"]
    assert tr["dp"][-1] == pytest.approx(c, abs=1e-6)
    assert -(master.P_PUMP + tr["dp"]).min() <= -master.P_PUMP + 1e-9
    assert tr["omega"][-1] < tr["omega"][0] - 1e-3


def test_pumping_ffr_in_the_grid_absorbs_less_for_the_hold():
    c = 0.1
    r = reserves.ffr_grid("vshp", 1, 6.0, c, N44, **PUMP)
    assert not r["stalled"], r["stop_message"]
    assert r["criteria"]["triggered"] and r["pass"], r["criteria"]
    # Held at the capacity: the absorbed power 0.9 - c pu for at least 5 s.
    assert r["hold_s"] >= 5.0
    t, dp = r["trace"]["t"], r["trace"]["dp"]
    during = (t > r["t_crossing_s"] + 1.3) & (t < r["t_crossing_s"] + 5.0)
    assert np.abs(dp[during] - c).max() < 0.01 * c


def test_fixed_speed_pump_fcrd_is_its_self_regulation():
    """The step to 49.5 Hz on the fixed-speed pump's shaft: nothing before it; at the
    end (90 s, the water settled) its mechanical power has fallen by the closed form's
    P_p(w_sync) - P_p(0.99 w_sync) (vshp.reference_pump), and the search's capacity
    is at most that, a pass at it and a fail 5 % above."""
    from vshp import reference_pump as rp

    r = reserves.fcrd_fixed_pump(reserves.C_MIN)
    t, dp = r["trace"]["t"], r["trace"]["dp"]
    assert np.abs(dp[t < reserves.T_STEP]).max() < 1e-12
    w = master.pump_sync_speed(master.P_PUMP)
    expected = -master.P_PUMP - rp.steady_power(w * reserves.FCRD.f_step_hz / 50.0, 1.0)
    assert expected > 0.03
    assert dp[-1] == pytest.approx(expected, rel=1e-4)
    res = reserves.search_capacity(lambda c: (reserves.fcrd_fixed_pump(c)["pass"], None))
    assert res["pass_at_capacity"] and res["fail_above"] is True
    assert 0.0 < res["capacity_pu"] <= expected * (1 + 1e-9)


def test_fixed_speed_pump_offers_no_ffr_in_the_grid():
    """It has no FFR mode: the run with FFR and the run without are the same run, the
    delivered power their difference, zero, and the search ends at zero; its own
    injection rises in that run (inertia and self-regulation) as the frequency
    falls through 49.7 Hz."""
    row = reserves.search_row((N44, "FFR", master.FIXED_PUMP, 1, 6.0, 1, 1.0, master.P_PUMP,
                               master.PUMPING))
    assert row["capacity_mw"] == 0.0 and row["fail_above"] is True
    r = reserves.ffr_grid(master.FIXED_PUMP, 1, 6.0, reserves.C_MIN, N44, master.P_PUMP)
    assert r["criteria"]["triggered"] and not r["pass"]
    assert np.all(r["trace"]["dp"] == 0.0)
    assert r["trace"]["natural_dp"].max() > 0.01
