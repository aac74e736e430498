"""The frequency-reserve checker and the capacity search on synthetic traces whose
verdicts are known by construction (no FMU, no grid)."""


import numpy as np
import pytest


from vshp.grid import reserves

T = np.arange(0.0, 60.0001, 0.01)
C = 0.2


def _ffr_trace(rise=0.5, hold=5.5, rate=0.2, second_dip=49.65):
    """f falls from 50 Hz at 2 s to 49.6 Hz at 4 s (crossing 49.7 Hz at 3.5 s),
    recovers to 49.9 Hz at 15 s, dips to `second_dip` at 25 s and settles at 49.9 Hz;
    the unit's power rises from the crossing to C in `rise` s, is held `hold` s and
    ramps down at `rate`*C/s."""
    f = np.interp(T, [0, 2, 4, 15, 25, 40, 60], [50, 50, 49.6, 49.9, second_dip, 49.9, 49.9])
    t_full = 3.5 + rise
    dp = np.interp(T, [0, 3.5, t_full, t_full + hold, t_full + hold + 1 / rate, 60],
                   [0, 0, C, C, 0, 0])
    return f, dp


def test_ffr_passes_a_trace_that_meets_every_criterion():
    f, dp = _ffr_trace()
    r = reserves.check_ffr(T, f, dp, C, f)
    assert r["pass"], r
    assert r["t_crossing_s"] == pytest.approx(3.5, abs=1e-9)
    # 99 % of C (the test's tolerance) 0.495 s after the crossing.
    assert r["activation_s"] == pytest.approx(0.495, abs=1e-6)
    assert r["hold_s"] == pytest.approx(5.5 + 0.005 + 0.05, abs=1e-6)
    assert r["first_nadir_hz"] == pytest.approx(49.6)
    assert r["second_dip_hz"] == pytest.approx(49.65)
    assert r["deactivation_max_per_s"] == pytest.approx(0.2, rel=1e-6)


@pytest.mark.parametrize("kwargs, failed", [
    (dict(rise=1.5), "activation"),                # full 1.5 s after the crossing
    (dict(hold=4.0), "hold"),                      # held 4 s
    (dict(rate=0.5), "deactivation"),              # 50 %/s
    (dict(second_dip=49.55), "no_deeper_second_dip"),
])
def test_ffr_fails_each_criterion_alone(kwargs, failed):
    f, dp = _ffr_trace(**kwargs)
    r = reserves.check_ffr(T, f, dp, C, f)
    assert not r["pass"]
    assert [k for k, ok in r["criteria"].items() if not ok] == [failed]


def test_ffr_is_not_triggered_above_its_level():
    f = np.interp(T, [0, 2, 4, 60], [50, 50, 49.75, 49.9])
    r = reserves.check_ffr(T, f, np.zeros_like(T), C, f)
    assert not r["pass"] and not r["criteria"]["triggered"]


@pytest.mark.parametrize("tau, half, full", [(6.0, True, True), (7.0, True, False),
                                            (8.0, False, False)])
def test_fcrd_step_response_of_a_first_order_unit(tau, half, full):
    # 1 - exp(-5/tau) >= 0.5*0.99 needs tau <= 7.32 s; 1 - exp(-30/tau) >= 0.99 needs
    # tau <= 6.51 s.
    dp = C * (1.0 - np.exp(-np.clip(T - 1.0, 0.0, None) / tau))
    r = reserves.check_fcrd(T, dp, C, 1.0)
    assert r["criteria"]["half_in_time"] is half
    assert r["criteria"]["full_in_time"] is full
    assert r["pass"] is (half and full)


def test_fcrd_fails_a_response_that_is_not_held():
    dp = np.interp(T, [0, 1, 3, 40, 50, 60], [0, 0, C, C, 0.5 * C, 0.5 * C])
    r = reserves.check_fcrd(T, dp, C, 1.0)
    assert r["criteria"]["full_in_time"] and not r["criteria"]["held"] and not r["pass"]


@pytest.mark.parametrize("limit", [0.0137, 0.237, 0.49])
def test_capacity_search_brackets_the_limit(limit):
    calls = []

    def trial(c):
        calls.append(c)
        return c <= limit, {"c": c}

    r = reserves.search_capacity(trial)
    assert r["pass_at_capacity"] is True and r["fail_above"] is True
    assert limit / reserves.FAIL_ABOVE < r["capacity_pu"] <= limit
    assert len(calls) == len(set(calls)) < 20


def test_capacity_search_reports_both_ends():
    assert reserves.search_capacity(lambda c: (True, {}))["bounded"] is False
    r = reserves.search_capacity(lambda c: (False, {"why": "x"}))
    assert r["capacity_pu"] == 0.0 and r["failing"] == {"why": "x"}


@pytest.mark.parametrize("guess", [0.05, 0.236, 0.3, 0.5, 0.01])
def test_capacity_search_from_a_guess_ends_on_the_same_bracket(guess):
    calls = []

    def trial(c):
        calls.append(c)
        return c <= 0.237, {}

    r = reserves.search_capacity(trial, guess=guess)
    assert r["pass_at_capacity"] is True and r["fail_above"] is True
    assert 0.237 / reserves.FAIL_ABOVE < r["capacity_pu"] <= 0.237
    # A guess within 5 % below the limit needs its own trial and the one above only.
    if 0.237 / reserves.FAIL_ABOVE < guess <= 0.237:
        assert calls == [guess, guess * reserves.FAIL_ABOVE]


# --- Pumping: the reserve up is absorbing less (vshp.grid.pumping) -------------------

def test_pump_low_limit_is_named_only_when_reached():
    """Pumping at 0.9 pu with P_pump_min 0.7: a command up by 0.2 reaches the limit,
    by 0.1 does not; the gate at g_pump (= g_max) and a speed below the guard are not
    limits in pump mode."""
    t = np.arange(0.0, 10.0, 0.02)
    for up, named in ((0.2, True), (0.1, False)):
        trace = {"t": t, "dp": np.where(t > 1.0, up, 0.0), "g": np.ones_like(t),
                 "omega": np.full_like(t, 0.85)}
        limits = reserves.active_limits(trace, up, -0.9, 1.0, pump=(0.7, 1.1))
        assert limits == (["the converter's floor, P_pump_min·(1 + pump_margin)"] if named
                          else [])


def _pump_row(energy, p_max, p_min, p0=-0.9):
    return {"key": "k", "case": "droop", "system": "ieee14", "p0": p0,
            "energy_10s_pu_s": energy, "P_inj_max": p_max, "P_inj_min": p_min}


@pytest.mark.parametrize("row, sign, within", [
    (_pump_row(0.5, -0.8, -0.9), True, True),       # absorbs less, down to 0.8 pu
    (_pump_row(-0.5, -0.9, -1.0), False, True),     # absorbs more: the wrong sign
    (_pump_row(0.5, -0.8, -0.95), False, True),     # once above its dispatch by 5 %
    (_pump_row(0.5, -0.6, -0.9), True, False),      # below P_pump_min 0.7
])
def test_pump_response_criteria(row, sign, within):
    from vshp.grid import conclusions

    v = conclusions.pump_response(row, 0.7, 1.1)
    assert v["right_sign"] is sign and v["within_limits"] is within
    assert v["absorbed_min"] == -row["P_inj_max"]


def test_pump_reserve_verdicts_compare_per_T_a():
    from vshp.grid import conclusions

    def row(unit, mode, T_a, mw, p0):
        return {"product": "FFR", "unit": unit, "operating_mode": mode, "T_a": T_a,
                "capacity_mw": mw, "p0": p0, "P_floor": 0.7 if mode == 2 else None,
                "pass_at_capacity": True if mw else None, "fail_above": True}

    rows = [row("vshp", 2, 6.0, 15.0, -0.9), row("vshp", 1, 6.0, 10.0, 0.9),
            row("vshp", 2, 10.0, 18.0, -0.9), row("vshp", 1, 10.0, 20.0, 0.9),
            row("pump_fixed", 2, 6.0, 16.0, -0.9)]
    v = conclusions.pump_reserve_verdicts(rows)["FFR"]
    assert v["pump_more"] == 1 and v["cases"] == 2
    assert v["pump_spread_mw"] == pytest.approx(3.0) and v["gen_spread_mw"] == pytest.approx(10.0)
    # The fixed-speed pump's 16 MW: below the pump's 18 MW at T_a 10 s only.
    assert v["more_than_fixed"] == 1 and v["bracketed"]
    assert [x["over_fixed_mw"] for x in v["per_T_a"]] == pytest.approx([-1.0, 2.0])
    # 20 MW of headroom (0.9 - 0.7 pu): 15 MW is 75 % of it.
    assert v["per_T_a"][0]["headroom_share"] == pytest.approx(0.75)
    assert all(x["within_headroom"] for x in v["per_T_a"])


def test_the_pumping_rows_and_the_main_studys_replace_only_their_own(tmp_path):
    """summary.json holds both studies: each writes its rows over its own only."""
    import json

    from vshp.grid import study

    def rows(study_name, keys):
        return [{"key": k, "system": "ieee14", **({"study": study_name} if study_name else {})}
                for k in keys]

    study.update_summary(tmp_path, rows(None, ["a", "b"]))
    study.update_summary(tmp_path, rows("pumping", ["p"]))
    study.update_summary(tmp_path, rows(None, ["c"]))
    study.update_summary(tmp_path, rows("pumping", ["q"]))
    assert sorted(r["key"] for r in json.loads((tmp_path / "summary.json").read_text())) == \
        ["c", "q"]
