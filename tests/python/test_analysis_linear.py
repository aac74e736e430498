"""The linear-analysis core of python/vshp/paper on matrices with known
answers (pure numpy, no FMU)."""

import json
import math

import numpy as np
import pytest


from vshp.paper import linear as L


def msd(m=2.0, c=0.8, k=50.0):
    return np.array([[0.0, 1.0], [-k / m, -c / m]])


def test_mass_spring_damper_frequency_and_damping():
    m, c, k = 2.0, 0.8, 50.0
    r = L.modal_analysis(msd(m, c, k), ["x", "v"])
    wn = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    fd = wn * math.sqrt(1 - zeta ** 2) / (2 * math.pi)
    assert np.allclose(r.frequency_hz, fd, rtol=1e-12)
    assert np.allclose(r.damping, zeta, rtol=1e-12)
    assert r.eigenvalues[0].imag > 0 and np.isclose(r.eigenvalues[0], r.eigenvalues[1].conj())


def test_left_right_eigenvectors_and_sum_rule():
    rng = np.random.default_rng(4)
    A = rng.normal(size=(7, 7))
    r = L.modal_analysis(A)
    assert np.allclose(r.left @ r.right, np.eye(7), atol=1e-10)
    assert np.allclose(A @ r.right, r.right * r.eigenvalues, atol=1e-10)
    assert np.allclose(r.left @ A, r.eigenvalues[:, None] * r.left, atol=1e-10)
    # Each mode's (complex) participations sum to 1, and so do each state's.
    assert np.allclose(r.participation.sum(axis=0), 1.0, atol=1e-10)
    assert np.allclose(r.participation.sum(axis=1), 1.0, atol=1e-10)
    pn = r.normalised_participation("sum")
    assert np.allclose(pn.sum(axis=0), 1.0)
    assert np.allclose(r.normalised_participation("max").max(axis=0), 1.0)


def test_block_diagonal_participation_is_exact():
    # An oscillator (x, v), a first-order lag (y) and a triangular 2x2 block
    # (a, b) with eigenvalues -3 and -5: participations stay in their block.
    # For the triangular block [[-3, 1], [0, -5]]: mode -3 is state a only,
    # mode -5 has p_a = -1/2 ... computed in closed form below.
    A = np.zeros((5, 5))
    A[:2, :2] = msd()
    A[2, 2] = -0.5
    A[3:, 3:] = [[-3.0, 1.0], [0.0, -5.0]]
    names = ["x", "v", "y", "a", "b"]
    r = L.modal_analysis(A, names)
    P = r.participation
    lam = r.eigenvalues
    i_y = int(np.argmin(abs(lam + 0.5)))
    i_3 = int(np.argmin(abs(lam + 3.0)))
    i_5 = int(np.argmin(abs(lam + 5.0)))
    osc = [i for i in range(5) if abs(lam[i].imag) > 0]
    e = np.zeros(5)
    e[2] = 1
    assert np.allclose(P[:, i_y], e)
    # Triangular block: right eigvecs (1,0) for -3 and (1,-2)/.. for -5, left
    # eigvecs (1, 1/2) for -3 and (0, 1)*... -> p(-3) = (1, 0), p(-5) = (0, 1).
    assert np.allclose(P[:, i_3], [0, 0, 0, 1, 0], atol=1e-12)
    assert np.allclose(P[:, i_5], [0, 0, 0, 0, 1], atol=1e-12)
    for i in osc:
        assert np.allclose(P[2:, i], 0, atol=1e-12)
        # Oscillator with A = [[0,1],[-k/m,-c/m]]: p_x = p_v = 1/2 +- j*... and
        # |p_x| = |p_v| by symmetry of the companion form.
        assert np.isclose(abs(P[0, i]), abs(P[1, i]))
        assert np.isclose((P[0, i] + P[1, i]).real, 1.0)
    rows = L.classify_modes(r, groups={"osc": ["x", "v"], "lag": ["y"], "tri": ["a", "b"]})
    assert sorted(row["group"] for row in rows) == ["lag", "osc", "osc", "tri", "tri"]


def test_symmetric_matrix_participation_is_squared_eigenvector():
    rng = np.random.default_rng(1)
    M = rng.normal(size=(5, 5))
    A = -(M @ M.T) - np.eye(5)
    r = L.modal_analysis(A)
    assert np.allclose(r.participation.imag, 0, atol=1e-12)
    assert np.allclose(r.participation, r.right ** 2, atol=1e-10)


def test_real_poles_damping_and_zero():
    assert np.allclose(L.damping_ratio([-2.0, 3.0]), [1.0, -1.0])
    assert math.isnan(L.damping_ratio([0.0])[0])


def test_defective_matrix_refused():
    with pytest.raises(ValueError, match="defective"):
        L.modal_analysis([[-1.0, 1.0], [0.0, -1.0]])


def test_reduce_drops_held_constant_states():
    A = np.array([[-1.0, 0.0, 2.0], [0.0, 0.0, 0.0], [1.0, 0.0, -3.0]])
    B = np.array([[1.0], [0.0], [2.0]])
    C = np.array([[1.0, 5.0, 0.0]])
    Ar, names, Br, Cr = L.reduce(A, ["a", "dead", "c"], [True, False, True], B, C)
    assert names == ["a", "c"]
    assert np.array_equal(Ar, [[-1.0, 2.0], [1.0, -3.0]])
    assert np.array_equal(Br, [[1.0], [2.0]]) and np.array_equal(Cr, [[1.0, 0.0]])


def test_find_modes_and_groups_with_plant_state_names():
    # Governor-like slow pair on (omega, x_i), a surge pair on (q_hr, x_st),
    # a real pole on g, four tanh states as two fast pairs.
    blocks = [(["omega", "x_i"], msd(1.0, 0.05, 0.02)), (["q_hr", "x_st"], msd(1.0, 0.2, 9.0)),
              (["g"], np.array([[-2.0]])),
              (["x_pd_1", "x_pd_2"], msd(1.0, 4.0, 600.0)),
              (["x_pd_3", "x_pd_4"], msd(1.0, 6.0, 2000.0))]
    n = sum(len(b[0]) for b in blocks)
    A, names, i = np.zeros((n, n)), [], 0
    for nm, blk in blocks:
        A[i:i + len(nm), i:i + len(nm)] = blk
        names += nm
        i += len(nm)
    r = L.modal_analysis(A, names)
    gov = L.find_modes(r, "governor", oscillatory=True, fmax=0.1, min_share=0.5)
    assert len(gov) == 1 and np.isclose(gov[0]["frequency_hz"],
                                        math.sqrt(0.02 - 0.025 ** 2) / (2 * math.pi))
    surge = L.find_modes(r, "waterway", oscillatory=True, min_share=0.5)
    assert len(surge) == 1 and 0.4 < surge[0]["frequency_hz"] < 0.5
    wh = [row for row in L.classify_modes(r) if row["group"] == "water_hammer"]
    assert len(wh) == 4
    real = L.find_modes(r, "governor", oscillatory=False, min_share=0.5)
    assert len(real) == 1 and real[0]["dominant_state"] == "g"


def test_writers(tmp_path):
    r = L.modal_analysis(msd(), ["x", "v"])
    L.write_json(r, tmp_path / "m.json", {"note": "msd"})
    d = json.loads((tmp_path / "m.json").read_text())
    assert d["note"] == "msd" and d["state_names"] == ["x", "v"] and len(d["modes"]) == 2
    L.write_modes_csv(r, tmp_path / "m.csv", {"model": "msd"})
    L.write_participation_csv(r, tmp_path / "p.csv")
    assert (tmp_path / "m.csv").read_text().startswith("model,mode,")
    assert len((tmp_path / "p.csv").read_text().splitlines()) == 3
