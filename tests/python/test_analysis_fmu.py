"""The paper-reproduction pipeline of python/vshp/paper against the
packaged FMU (Co-Simulation now; the Model Exchange checks run once the FMU
offers ME, and are skipped until then)."""

import math

import numpy as np
import pytest


from vshp import fmu as F
from vshp.paper import report as R
from vshp.paper import scenarios as S
from vshp.paper import sweeps as SW
from vshp.paper.linear import modal_analysis
from vshp.paper.linearise import (
    LinearModel,
    ModelExchangeUnavailable,
    finite_difference_linearise,
    linearise,
)


@pytest.fixture(scope="module")
def fmu(fmu_path):
    return fmu_path


def has_me(path):
    md, _ = F.unpacked(str(path))
    return md.modelExchange is not None and md.modelExchange.providesDirectionalDerivative


@pytest.mark.parametrize("turbine,penstock,order,n", [
    ("euler", "lumped_tanh", 1, 10), ("euler", "rigid", 1, 6), ("euler", "lumped_tanh", 3, 14),
    ("ieee", "lumped_tanh", 1, 9), ("ieee", "rigid", 1, 6), ("hygov", "lumped_tanh", 1, 4),
    ("linearised", "rigid", 1, 4)])
def test_state_layout_counts(turbine, penstock, order, n):
    p = {"turbine_model": F.TURBINES[turbine], "penstock_model": F.PENSTOCKS[penstock],
         "tanh_order": order}
    layout = F.state_layout(p)
    assert len(layout) == 7 + 18
    assert sum(u for _, _, u in layout) == n


def test_linearise_refuses_without_model_exchange(fmu):
    if has_me(fmu):
        pytest.skip("the FMU has Model Exchange: the exact-Jacobian tests below apply")
    with pytest.raises(ModelExchangeUnavailable, match="no Model Exchange"):
        linearise(fmu, {"turbine_model": 1, "penstock_model": 3}, (0.6, 1.0))
    with pytest.raises(NotImplementedError):
        finite_difference_linearise(fmu, {"turbine_model": 1, "penstock_model": 3}, (0.6, 1.0))


ME_CASES = [("euler", "lumped_tanh", 10), ("ieee", "lumped_tanh", 9), ("euler", "rigid", 6),
            ("ieee", "rigid", 6), ("hygov", "lumped_tanh", 4), ("linearised", "lumped_tanh", 4)]


@pytest.mark.parametrize("turbine,penstock,n", ME_CASES)
def test_exact_jacobian_eigenvalues_match_central_differences(fmu, turbine, penstock, n):
    if not has_me(fmu):
        pytest.skip("Model Exchange with directional derivatives is not in the FMU yet")
    p = {"turbine_model": F.TURBINES[turbine], "penstock_model": F.PENSTOCKS[penstock]}
    rng = np.random.default_rng(hash((turbine, penstock)) % 2**32)
    for P, w in [(0.6, 1.0)] + [(rng.uniform(0.3, 0.8), rng.uniform(0.9, 1.1)) for _ in range(3)]:
        exact = linearise(fmu, p, (P, w))
        fd = finite_difference_linearise(fmu, p, (P, w))
        assert exact.A.shape == (n, n) and exact.state_names == fd.state_names
        le = np.sort_complex(np.linalg.eigvals(exact.A))
        lf = np.sort_complex(np.linalg.eigvals(fd.A))
        assert np.allclose(le, lf, rtol=1e-6, atol=1e-6 * np.abs(le).max())
        assert np.allclose(exact.B, fd.B, rtol=1e-5, atol=1e-7)


@pytest.mark.parametrize("turbine,count", [("euler", 4), ("ieee", 3)])
def test_four_water_hammer_modes_on_the_tanh_states(fmu, turbine, count):
    """Order 1 has four tanh states. With Euler (flow a state) they give two
    oscillatory pairs whose participation sits on the tanh states, as the
    paper says. With IEEE the flow is algebraic, q = g*sqrt(h): the valve is
    a resistance across the line that overdamps one pair into a real mode
    (about -134 1/s) and a part that joins the surge mode (tanh share about
    0.4), so only three modes are dominated by the tanh states: a finding
    against the paper's four (docs/paper-reproduction.md, claim 6)."""
    if not has_me(fmu):
        pytest.skip("Model Exchange with directional derivatives is not in the FMU yet")
    lm = linearise(fmu, SW.sweep_params(turbine, 1), (0.6, 1.0))
    rows = SW.mode_rows(turbine, 0.6, 1.0, lm.modal())
    assert len(SW.water_hammer_modes(rows)) == count


def test_efficiency_points_and_infeasible_message(fmu):
    for m in F.MODELS:
        ss = F.steady_state(fmu, S.params_for(m), 0.6, 1.0, ["P_m", "eta_h", "eta_total", "omega"])
        assert abs(ss["P_m"] - 0.6) < 1e-9 and abs(ss["omega"] - 1.0) < 1e-12
        assert 0.3 < ss["eta_total"] <= ss["eta_h"] + 1e-12 < 1.0
    with pytest.raises(F.InitialisationError, match="cannot be reached"):
        F.steady_state(fmu, S.params_for("ieee"), 1.5, 1.0, ["g"])
    rows = S.efficiency_curves(fmu, speeds=[0.9, 1.0], powers=[0.5, 1.5])
    bad = [r for r in rows if not r["feasible"]]
    assert {r["model"] for r in bad} == set(F.MODELS) and all(r["message"] for r in bad)


def test_step_responses_end_in_the_final_equilibrium(fmu):
    runs = S.step_response(fmu, "S3")
    assert set(runs) == set(F.MODELS)
    for m, run in runs.items():
        assert not run.discarded
        for k in ("omega", "P_m", "g", "h", "q"):
            assert math.isclose(run.values[k][-1], run.final_equilibrium[k], abs_tol=1e-3), (m, k)


def test_stall_at_low_speed_is_a_discard(fmu):
    runs = S.stall_demo(fmu, stop=60.0)
    low, nominal = runs["omega_ref=0.8"], runs["omega_ref=1"]
    assert low.discarded and low.last_time > 5.0
    assert any("stall" in m for m in low.messages)
    assert not nominal.discarded and nominal.values["omega"][-1] > 0.9


def _fake_linearise(model_states):
    """A stand-in for `linearise` with a known A (plumbing test only)."""
    def fn(fmu_path, params, op):
        model = F.model_key(params["turbine_model"])
        P, w = op
        names = model_states[model]
        n = len(names)
        A = np.zeros((n, n))
        z = 0.1 + 0.2 * (1 - P)  # damping falls with P
        wn = 2 * math.pi * 0.02
        A[0:2, 0:2] = [[0, 1], [-wn ** 2, -2 * z * wn]]
        for k in range(2, n):
            A[k, k] = -1.0 - k
        return LinearModel(A, np.zeros((n, 2)), np.zeros((1, n)), np.zeros((1, 2)), names,
                           ["P_g", "omega_ref"], ["omega"], np.zeros(n), np.zeros(2),
                           np.zeros(1), "fake", params, {"P_g": P, "omega_ref": w})
    return fn


def test_sweep_pipeline_and_report_with_a_stand_in_linearisation(fmu, tmp_path):
    states = {"euler": ["omega", "x_i", "g", "q_hr", "x_st", "q_t"],
              "ieee": ["omega", "x_i", "g", "q_hr", "x_st"],
              "hygov": ["omega", "x_i", "g", "q"], "linearised": ["omega", "x_i", "g", "x_lin"]}
    out = SW.run_all(fmu, tmp_path, linearise_fn=_fake_linearise(states))
    assert out["status"] == "done"
    assert (tmp_path / "E1_modes.csv").is_file() and (tmp_path / "E3_participation_ieee.csv").is_file()
    text, _ = R.claims_eigen(out)
    assert all(R.PENDING not in t for t in text.values())
    assert "0.0" in text[1] and "**holds**" in text[2]
    pending, _ = R.claims_eigen({"status": "pending", "reason": "no ME"})
    assert all(R.PENDING in t for t in pending.values())
    assert modal_analysis(np.diag([-1.0, -2.0])).eigenvalues[0] == -1.0
