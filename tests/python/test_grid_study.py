"""The grid study's master (python/vshp/grid, docs/grid-study.md): ANDES's IEEE
14-bus system with the variable speed unit (converter FMU + VSHP.fmu), the
conventional unit B0 (GENROU + HYGOV) or the plant at fixed speed B1 (VSHP.fmu under
a GENROU) at bus 8.

Checked against what the master does not compute itself: the undisturbed start
(nothing may move), ANDES run alone, the shaft's energy balance, the coupling step
halved, the conventional unit's droop, a scipy HYGOV against ANDES's, a machine of
known inertia through the effective-inertia search, and the HELICS federation of
the same calls. The runs are shortened to where the quantity tested has happened.
"""


import numpy as np
import pytest


from vshp.grid import (baseline, batch, capability, checks, conclusions,
                       federation, inertia, master)
from vshp.grid.master import Spec
from vshp.grid.unit import Unit, UnitConfig, missing_fmus

MODELS = list(master.TURBINE_MODELS)


@pytest.fixture(scope="module")
def runs(fmu_path):
    missing = missing_fmus()
    if missing:
        pytest.fail(f"missing {missing}: run `cargo build --release`")
    specs = {
        "undisturbed_vshp": Spec("vshp", 1, "droop_inertia", None, t_end=20.0),
        "undisturbed_B0": Spec("B0", event=None, t_end=20.0),
        "undisturbed_B1": Spec("B1", 1, event=None, t_end=20.0),
        "none_load": Spec("vshp", 1, "none", "load", t_end=20.0),
        "vshp_10ms": Spec("vshp", 1, "droop_inertia", "trip", t_end=8.0, dt=0.01),
        "vshp_20ms": Spec("vshp", 1, "droop_inertia", "trip", t_end=8.0),
        "B1_10ms": Spec("B1", 1, event="trip", t_end=8.0, dt=0.01),
        "B1_20ms": Spec("B1", 1, event="trip", t_end=8.0),
        "droop_trip": Spec("vshp", 1, "droop", "trip", t_end=60.0),
        "B0_trip": Spec("B0", event="trip", t_end=60.0),
        "beyond": Spec("vshp", 1, "overload_beyond", "trip", p0=0.9, t_end=20.0),
        "fault": Spec("vshp", 1, "droop", "fault", t_end=4.0),
    }
    for m in MODELS:
        specs[(m, "droop")] = Spec("vshp", m, "droop", "load", t_end=8.0)
    return dict(zip(specs, batch.run_many(specs.values())))


def test_undisturbed_starts_do_not_drift(runs):
    for unit in master.UNITS:
        r = runs[f"undisturbed_{unit}"]
        assert r.data["t"][-1] == pytest.approx(20.0) and not r.stalled
        drift = checks.drift(r)
        assert max(drift.values()) < checks.BOUNDS["drift_pu"], (unit, drift)
        # The start is the power flow's: the unit at 0.6 pu, the grid at 60 Hz.
        assert r.data["P_inj"][0] == pytest.approx(0.6, abs=1e-9)
        assert r.data["f_coi"][0] == pytest.approx(1.0, abs=1e-12)


def test_support_off_equals_andes_alone(runs):
    r = runs["none_load"]
    diff = checks.andes_alone_difference(r)
    assert diff <= checks.BOUNDS["andes_alone_pu"], diff
    # Not a trivial run: the load step pulls the frequency down by ~0.3 Hz.
    assert r.metrics()["nadir_hz"] < 59.75


def test_coupling_step_halved_moves_nadir_and_rocof_within_bounds(runs):
    for unit in ("vshp", "B1"):
        c = checks.coupling(runs[f"{unit}_10ms"], runs[f"{unit}_20ms"])
        assert c["nadir_difference_hz"] <= checks.BOUNDS["coupling_nadir_hz"], (unit, c)
        assert c["rocof_relative"] <= checks.BOUNDS["coupling_rocof_relative"], (unit, c)
        # The trip is a real event: RoCoF of several hundred mHz/s.
        assert runs[f"{unit}_20ms"].metrics()["rocof_hz_s"] < -0.3


def test_the_units_energy_balance_closes(runs):
    for key in ("vshp_20ms", "droop_trip", *((m, "droop") for m in MODELS)):
        e = checks.energy_balance(runs[key])
        # The kinetic energy really moves (pu*s) ...
        assert e["max_kinetic_change_pu_s"] > 0.01, (key, e)
        # ... and turbine power minus the injected power accounts for it.
        assert e["relative"] < checks.BOUNDS["energy_relative"], (key, e)


def test_the_shaft_carries_what_the_grid_injects(runs):
    """During the fault the converter's current limit cuts the injection; VSHP draws
    the injection, not the command, so its shaft speeds up."""
    d = runs["fault"].data
    during = (d["t"] > 2.05) & (d["t"] < 2.15)
    assert d["P_inj"][during].max() < 0.3
    assert d["P_e"][during].min() > 0.55
    assert d["omega"].max() > 1.0 + 1e-3


def test_droop_and_the_conventional_unit_reach_the_same_quasi_steady_frequency(runs):
    a, b = runs["droop_trip"], runs["B0_trip"]
    diff = abs(a.data["f_coi"][-1] - b.data["f_coi"][-1]) * 60.0
    assert diff <= checks.BOUNDS["droop_vs_b0_hz"], diff
    # Both really took up power after the trip.
    for r in (a, b):
        assert checks.steady_droop(r)["K_pu"] == pytest.approx(20.0, rel=0.1)


def test_scipy_hygov_reproduces_andes_hygov(runs):
    h = checks.hygov_against_andes(runs["B0_trip"])
    assert h["swing_pu"] > 0.05
    assert h["max_difference_pu"] < 1e-3 * h["swing_pu"] * 10, h


def test_hygov_mapping_is_the_plants_governor_but_for_the_integral_gain(fmu_path):
    fit = baseline.fit_report(fmu_path, t_end=120.0)
    assert fit["vshp_swing_pu"] > 0.05
    # ANDES's integral gain (1/s) against VSHP's: a large difference ...
    assert fit["mapped"]["rms_pu"] > 0.1 * fit["vshp_swing_pu"]
    # ... that VSHP's k_i in the same equations takes away.
    assert fit["with_vshp_k_i"]["rms_pu"] < 1e-3 * fit["vshp_swing_pu"] * 10


def test_a_stall_ends_the_unit_not_the_grid(runs):
    r = runs["beyond"]
    assert r.stalled and 5.0 < r.t_stop < 20.0
    assert "stall" in r.stop_message
    d = r.data
    assert d["t"][-1] == pytest.approx(20.0)
    assert np.all(np.isfinite(d["f_coi"]))
    # The power command is zero from the stall on; ANDES's converter follows it with
    # its own lags (~0.1 s), gone 2 s later.
    after = d["t"] > r.t_stop + 2.0
    assert after.any() and np.abs(d["P_inj"][after]).max() < 1e-6
    # The unit's own quantities stop at the stall.
    assert np.all(np.isnan(d["omega"][after]))


def test_effective_inertia_finds_a_machines_own_inertia(runs):
    """B0 is a GENROU of H = T_a/2 = 3 s with a slow governor: in the first 0.5 s the
    bisection must find that machine."""
    rocof = runs["B0_trip"].metrics()["rocof_hz_s"]
    h, bound = inertia.effective_inertia(rocof, 0.6, "trip")
    assert bound == "exact"
    assert h == pytest.approx(master.T_A / 2, rel=0.05)


def test_capability_search_brackets_the_largest_step(fmu_path):
    r = capability.largest_step(1, 20.0, 0.6, fmu_path)
    assert r["bounded"] and 0.05 < r["dp_max"] < 0.6
    assert capability.step_response(1, 20.0, 0.6, r["dp_max"], fmu_path)["held"]
    assert not capability.step_response(1, 20.0, 0.6, r["fails_at"], fmu_path)["held"]


def _unit_alone(p0, converter, capability, df_hz=0.5, t_end=60.0, T_a=20.0):
    """Converter + VSHP without a grid: a frequency dip of `df_hz` at 1 s, the shaft
    drawing the converter's P_g. (omega trace, P_g at the end, P_avail at the end,
    stopped)."""
    cfg = UnitConfig(p0=p0, converter=converter, plant={"T_a": T_a}, capability=capability)
    with Unit(cfg) as unit:
        dt, w = 0.02, []
        for k in range(round(t_end / dt)):
            f = 1.0 - (df_hz / 60.0 if k * dt >= 1.0 else 0.0)
            if not unit.step_converter(k * dt, dt, f):
                break
            if not unit.step_plant(k * dt, dt, float(unit.converter.get(["P_g"])[0])):
                break
            w.append(unit.outputs()["omega"])
        out = unit.outputs()
        return np.array(w), out["P_g"], out["P_avail"], unit.stop is not None


def test_a_step_within_capability_keeps_the_unit_above_the_guard(fmu_path):
    """The droop asks for 90 % of the largest step the unit alone holds above the guard
    (capability search): with P_avail and P_m connected, the speed stays above it."""
    dp = capability.largest_step(1, 20.0, 0.6, fmu_path)["dp_max"]
    k_f = 0.9 * dp / (0.5 / 60.0)
    w, _, _, stopped = _unit_alone(0.6, {"K_f": k_f, "H_v": 0.0}, True)
    assert not stopped and w.min() > master.OMEGA_GUARD, (dp, w.min())
    # The unit really used its margin: the speed came within 0.05 of the guard.
    assert w.min() < master.OMEGA_GUARD + 0.05, w.min()


def test_capability_bound_keeps_an_overloaded_unit_running(fmu_path):
    """A 1 % droop and a 0.5 Hz dip at P0 0.9 ask for far more than the turbine has:
    with VSHP's P_avail and P_m connected, the converter comes back to P_avail after the
    boost and the speed stops above the guard's trip speed (bounded by what the turbine
    gives at the speed it fell to, it holds that speed); unconnected, with the guard
    off, the same command drives the speed down towards the stall."""
    conv = {"K_f": 100.0, "H_v": 0.0}
    w, p_g, p_avail, stopped = _unit_alone(0.9, conv, True)
    assert not stopped and w.min() > 0.8, w.min()
    assert p_g <= p_avail + 1e-6, (p_g, p_avail)
    assert abs(w[-1] - w[-250]) < 1e-3, (w[-250], w[-1])
    w, _, _, _ = _unit_alone(0.9, {**conv, "omega_trip": 0.0}, False)
    assert w.min() < 0.5, w.min()


def test_rocof_is_the_steepest_half_second_slope():
    t = np.arange(0, 5.0001, 0.02)
    f = np.where(t < 2, 60.0, 60.0 - 0.4 * (t - 2))
    f = np.where(t > 3, 59.6, f)
    assert master.rocof(t, f, 2.0) == pytest.approx(-0.4, abs=1e-12)
    assert master.rocof(t, f, None) == 0.0


def test_metrics_on_synthetic_traces():
    t = np.arange(0, 100.0001, 0.02)
    # A dip to 59.5, recovery to 59.8, a second dip to 59.4, settling at 59.7.
    f = np.interp(t, [0, 2, 5, 15, 25, 60, 100], [60, 60, 59.5, 59.8, 59.4, 59.7, 59.7])
    k = int(np.argmin(f))
    assert t[k] == pytest.approx(25.0)
    # The minimum is the second dip; the first, shallower one comes before it.
    k1 = int(np.argmin(np.where(t < 10, f, 99)))
    dip = master.dips(t, f, k1)[1]
    assert dip is not None and dip[0] == pytest.approx(59.4) and dip[1] == pytest.approx(25.0)
    assert master.dips(t, np.minimum.accumulate(f), k1)[1] is None
    # From the start: the first dip is the shallower one, found before the deeper.
    first, later = master.dips(t, f)
    assert first == pytest.approx((59.5, 5.0)) and later == pytest.approx((59.4, 25.0))
    # Within 10 mHz of 59.7 from the time the ramp 59.4 -> 59.7 passes 59.69.
    t_in = 25 + 35 * (0.29 / 0.30)
    assert master.settling_time(t, f, 2.0) == pytest.approx(t_in - 2.0, abs=0.03)
    # A ramp of power 0 -> 1 pu over 10 s: 5 pu*s in 10 s, 25 in 30 s.
    p = np.clip((t - 2.0) / 10.0, 0.0, 1.0)
    assert master.delivered_energy(t, p, 2.0, 10.0) == pytest.approx(5.0, abs=1e-9)
    assert master.delivered_energy(t, p, 2.0, 30.0) == pytest.approx(25.0, abs=1e-9)


def _row(model, **kw):
    row = dict(key=f"m{model}", unit="vshp", turbine_model=model,
               turbine=master.TURBINE_MODELS[model], case="droop", event="trip", T_a=6.0,
               p0=0.6, dt=0.02, nadir_hz=59.5, rocof_hz_s=-0.5, f_30s_hz=59.7, settling_s=30.0,
               energy_10s_pu_s=1.0, energy_30s_pu_s=2.0, omega_min=0.95, t_guard_s=None,
               h_min=0.9, h_max=1.1, x_st_min=0.9, x_st_max=1.0, stalled=False,
               second_dip_hz=None, H_v_s=None, H_eff_s=None)
    row.update(kw)
    return row


def test_the_simple_model_criterion_passes_and_fails_where_it_should():
    ok = [_row(1), _row(2, nadir_hz=59.5 + 0.004), _row(3, omega_min=0.95 - 0.009)]
    v = conclusions.simple_model_enough(ok)
    assert v["IEEE"]["enough"] and v["Hygov"]["enough"]
    bad = [_row(1, t_guard_s=3.0), _row(2, nadir_hz=59.5 + 0.006),
           _row(3, omega_min=0.95 + 0.02, t_guard_s=3.0), _row(4, t_guard_s=4.5)]
    v = conclusions.simple_model_enough(bad)
    assert v["IEEE"]["failing"][0]["fails"] == ["nadir", "t_guard"]  # IEEE never reaches it
    assert v["Hygov"]["failing"][0]["fails"] == ["omega_min"]
    assert v["Linearised"]["failing"][0]["fails"] == ["t_guard"]
    # A stalled run is beyond capability and does not count.
    v = conclusions.simple_model_enough([_row(1), _row(2, nadir_hz=58.0, stalled=True)])
    assert "IEEE" not in v


def test_inertia_and_second_dip_verdicts():
    rows = [_row(1, H_v_s=3.0, H_eff_s=2.41), _row(2, H_v_s=3.0, H_eff_s=2.39),
            _row(3, second_dip_hz=59.45), _row(4, second_dip_hz=59.55)]
    v = {x["turbine"]: x["provides_H_v"] for x in conclusions.inertia_verdicts(rows)}
    assert v == {"Euler": True, "IEEE": False}
    assert [x["key"] for x in conclusions.deeper_second_dips(rows)] == ["m3"]
    cmp = {c["metric"]: c["verdict"] for c in conclusions.compare(
        _row(1, nadir_hz=59.6, rocof_hz_s=-0.6), _row(1))}
    assert cmp["nadir_hz"] == "better" and cmp["rocof_hz_s"] == "worse"
    assert cmp["settling_s"] == "equal"


def test_helics_federation_equals_the_master(fmu_path):
    pids = []
    spec = Spec("vshp", 1, "droop_inertia", "trip", t_end=4.0)
    fed = federation.run(spec, timeout=300.0, pids=pids)
    ref = master.run(spec)
    assert len(fed.data["t"]) == 201
    assert federation.max_difference(fed, ref) <= 1e-9
    assert fed.timing["returncodes"] == [0, 0, 0]
    # Something happened in those 4 s: the trip at 2 s moved the unit's power.
    assert fed.data["P_inj"].max() > 0.62


def test_helics_federation_stops_cleanly_at_a_stall(fmu_path):
    """The unit federate's fmi2Discard ends the unit at the master's step and the grid
    runs on with its power at zero. A stall speed of 0.97 (VSHP's omega_min) brings the
    stall forward."""
    spec = Spec("vshp", 1, "overload_beyond", "trip", p0=0.9, t_end=8.0,
                plant=(("omega_min", 0.97),))
    fed = federation.run(spec, timeout=300.0)
    ref = master.run(spec)
    assert fed.stalled and ref.stalled and fed.t_stop == ref.t_stop < 8.0
    assert "omega_min = 0.97" in fed.stop_message
    assert federation.max_difference(fed, ref) <= 1e-9
    assert fed.timing["returncodes"] == [0, 0, 0]


# --- Pumping (vshp.grid.pumping): VSHP's operating_mode 2 at 0.9 pu absorbed ---------

def test_pumping_runs_on_the_generating_units_machine_dispatch():
    """The IEEE 14-bus loads fall by the 1.8 pu between pumping and generating 0.9 pu,
    so that the machines carry what they carry with the unit generating: the PV
    machines exactly, the slack within the change of the losses (2 MW)."""
    from vshp.grid.grid import PUMP_LOAD, Converter, Grid, PumpLoad

    a, b = Grid(PumpLoad(), master.P_PUMP, None), Grid(Converter(), -master.P_PUMP, None)
    pe_a, pe_b = (np.asarray(g.ss.dae.y[g.ss.GENROU.Pe.a]) for g in (a, b))
    loads = [float(np.sum([p for i, p in zip(g.ss.PQ.idx.v, g.ss.PQ.p0.v) if i != PUMP_LOAD]))
             for g in (a, b)]
    assert loads[0] == pytest.approx(loads[1] - 1.8, abs=1e-12)
    assert a.unit_power() == pytest.approx(master.P_PUMP, abs=1e-9)
    assert np.abs(pe_a[1:] - pe_b[1:]).max() < 1e-9
    assert 0.0 < abs(pe_a[0] - pe_b[0]) < 0.02


@pytest.fixture(scope="module")
def pump_runs(fmu_path):
    from vshp.grid import pumping

    specs = {"pump_droop": pumping._pump("droop", "ieee14", t_end=20.0),
             "fixed": Spec(master.FIXED_PUMP, event="trip", p0=master.P_PUMP, t_end=20.0)}
    return dict(zip(specs, batch.run_many(specs.values(), jobs=1)))


def test_the_fixed_speed_pump_follows_the_frequency_by_its_characteristic(pump_runs):
    """The fixed-speed pump (VSHP pumping on the bus-8 GENROU's shaft): it starts at
    its dispatch; under the trip its rotor gives up kinetic energy and its pump
    absorbs less as the speed falls; at the end, the frequency nearly still, it
    absorbs the steady P_p of the closed form (vshp.reference_pump) at its
    synchronous speed times the machine's, as the speed it reports."""
    from vshp import reference_pump as rp

    r = pump_runs["fixed"]
    d, row = r.data, r.metrics()
    assert not r.stalled and row["operating_mode"] == master.PUMPING
    assert d["P_inj"][0] == pytest.approx(master.P_PUMP, abs=1e-9)
    assert row["nadir_hz"] < 59.8
    # Absorbs less (a positive energy delivered), never more than its dispatch.
    assert row["energy_10s_pu_s"] > 0.1 and d["P_inj"].min() >= master.P_PUMP - 1e-9
    w_sync = master.pump_sync_speed(master.P_PUMP)
    assert w_sync == pytest.approx(rp.equilibrium_speed(-master.P_PUMP), abs=0)
    assert d["omega"][0] == pytest.approx(w_sync, abs=1e-12)
    expected = -rp.steady_power(d["omega"][-1], 1.0)
    assert d["P_m"][-1] == pytest.approx(expected, abs=2e-3)
    assert d["P_inj"][-1] == pytest.approx(expected, abs=2e-3)


def test_pumping_droop_lowers_the_absorbed_power_within_the_pumps_limits(pump_runs):
    """The droop's closed form at the end (the frequency then nearly still): the
    injection is -0.9 + K_f*(1 - f_bus8), i.e. the absorbed power falls as the
    frequency falls, and stays between P_pump_min and P_pump_max."""
    from vshp.grid import pumping

    r = pump_runs["pump_droop"]
    assert not r.stalled, r.stop_message
    d, row = r.data, r.metrics()
    assert row["operating_mode"] == master.PUMPING
    k_f = master.converter_setup("droop", master.T_A)[0]["K_f"]
    expected = master.P_PUMP + k_f * (1.0 - d["f_bus8"][-1])
    assert d["P_inj"][-1] == pytest.approx(expected, abs=2e-3)
    assert d["P_inj"][-1] > master.P_PUMP + 0.02
    lo, hi = pumping.limits((master.T_A,))[master.T_A]
    v = conclusions.pump_response(row, lo, hi)
    assert v["right_sign"] and v["within_limits"], v
    # The unit slows as it absorbs less, and the shaft's energy balance closes.
    assert d["omega"][-1] < d["omega"][0] - 1e-3
    e = checks.energy_balance(r)
    assert e["relative"] < checks.BOUNDS["energy_relative"], e


def test_summary_rows_carry_the_operating_mode(pump_runs):
    from vshp.grid import pumping

    assert Spec("B0").operating_mode == Spec("vshp").operating_mode == 1
    assert Spec("vshp", plant=master.PUMP_PLANT).operating_mode == master.PUMPING
    data = {"results": {r.spec.key(): r for r in pump_runs.values()},
            "limits": pumping.limits((master.T_A,))}
    rows = pumping.summary_rows(data)
    assert {r["operating_mode"] for r in rows} == {master.PUMPING}
    assert all(r["study"] == "pumping" for r in rows)
    pump = next(r for r in rows if r["unit"] == "vshp")
    assert pump["P_pump_min"] < -master.P_PUMP < pump["P_pump_max"]
