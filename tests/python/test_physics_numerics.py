"""Integrator checks through the FMU (docs/model.md §7): RK4's order, the
adaptive tolerance, and independence of the communication step."""

import functools
import time

import numpy as np
import pytest

from vshp.reference import ADAPTIVE, PENSTOCKS, RK4, TURBINES, Plant, simulate

MAIN = ["omega", "g", "P_m", "q", "h"]
EULER_RIGID = dict(turbine_model=TURBINES["euler"], penstock_model=PENSTOCKS["rigid"])
EULER_WAVE = dict(turbine_model=TURBINES["euler"], penstock_model=PENSTOCKS["travelling_wave"])


def max_diff(a, b, names=MAIN):
    return max(np.abs(a[k] - b[k]).max() for k in names)


def test_rk4_fourth_order(fmu_path):
    """P_g 0.6 -> 0.62 (no limiter acts: the ODE is smooth), 40 s, compared
    at 0.2 s (a multiple of every step) to adaptive at 1e-12, whose own error
    (~3e-15 against 1e-13) is far below RK4's smallest (~4e-13)."""
    run = dict(names=MAIN, stop=40.0, dt=0.2, inputs=dict(P_g=0.6, omega_ref=1.0), events={0: dict(P_g=0.62)})
    _, ref = simulate(fmu_path, params=dict(EULER_RIGID, solver=ADAPTIVE, max_step=0.005), tolerance=1e-12, **run)
    steps = [0.04, 0.02, 0.01, 0.005]
    errs = [max_diff(simulate(fmu_path, params=dict(EULER_RIGID, solver=RK4, rk4_step=h), **run)[1], ref)
            for h in steps]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert all(3.5 < p < 4.5 for p in orders), f"errors {errs}, observed orders {orders}"


S1_WAVE = dict(names=MAIN, stop=100.0, dt=0.1, inputs=dict(P_g=0.9, omega_ref=1.0), events={50: dict(P_g=0.5)})


@functools.lru_cache(maxsize=1)
def s1_wave_converged(fmu_path):
    """S1-like (P_g 0.9 -> 0.5 at 5 s; rate limit active, vanes stay off
    g_min), Euler + travelling wave, at max_step 0.5 ms and tolerance 1e-13:
    its own error (~1e-11 against 1 ms at the same tolerance) is far below
    the bounds checked against it."""
    return simulate(fmu_path, params=dict(EULER_WAVE, max_step=5e-4), tolerance=1e-13, **S1_WAVE)[1]


@pytest.mark.parametrize("max_step", [0.005, 0.01, 0.1])
def test_adaptive_tolerance_controls_error(fmu_path, max_step):
    """At tolerances around 1e-10 the travelling wave is within 1e-7 of the
    converged run, whether the steps are capped short or left to the
    tolerance: the wave history's interpolation error is part of the step's
    error estimate, just after a kink too (docs/model.md §15.1). Several
    tolerances, because a single one can pass by the luck of where the steps
    fall."""
    ref = s1_wave_converged(fmu_path)
    for tol in (0.6e-10, 0.8e-10, 1e-10, 1.25e-10, 1.6e-10):
        _, run = simulate(fmu_path, params=dict(EULER_WAVE, max_step=max_step), tolerance=tol, **S1_WAVE)
        diffs = {k: float(np.abs(run[k] - ref[k]).max()) for k in MAIN}
        assert max(diffs.values()) < 1e-7, f"|max_step {max_step}, tol {tol} - converged| per output: {diffs}"


S1_PAPER = dict(names=MAIN, stop=300.0, dt=0.1, inputs=dict(P_g=0.5, omega_ref=1.0), events={50: dict(P_g=0.9)})


@pytest.mark.parametrize("max_step", [0.01, 0.1])
def test_s1_over_300_s_within_1e_7_at_tolerance_1e_10(fmu_path, max_step):
    """The paper's S1 (P_g 0.5 -> 0.9 at 5 s: the vanes reach g_max, the
    anti-windup holds and slides; 300 s, 2400 round trips of the wave) at
    tolerances around 1e-10 is within 1e-7 of the converged run (max_step
    0.5 ms, tolerance 1e-13; 1 ms at 1e-13 agrees with it to 2e-11) in every
    output: the located switches and the wave's history keep to the
    tolerance over the whole run (docs/model.md §15.1)."""
    _, ref = simulate(fmu_path, params=dict(EULER_WAVE, max_step=5e-4), tolerance=1e-13, **S1_PAPER)
    for tol in (0.8e-10, 1e-10, 1.25e-10):
        _, run = simulate(fmu_path, params=dict(EULER_WAVE, max_step=max_step), tolerance=tol, **S1_PAPER)
        diffs = {k: float(np.abs(run[k] - ref[k]).max()) for k in MAIN}
        assert max(diffs.values()) < 1e-7, f"|max_step {max_step}, tol {tol} - converged| per output: {diffs}"


@pytest.mark.parametrize("max_step", [0.02, 0.1])
def test_wave_error_follows_the_tolerance(fmu_path, max_step):
    """Against the converged run, every 100x tighter tolerance (1e-8, 1e-10,
    1e-12) cuts the travelling wave's largest error at least 10x, down to
    below 1e-8: no floor set by the step."""
    ref = s1_wave_converged(fmu_path)
    errs = []
    for tol in (1e-8, 1e-10, 1e-12):
        _, run = simulate(fmu_path, params=dict(EULER_WAVE, max_step=max_step), tolerance=tol, **S1_WAVE)
        errs.append(max_diff(run, ref))
    assert all(a > 10 * b for a, b in zip(errs, errs[1:])) and errs[-1] < 1e-8, f"errors {errs}"


@pytest.mark.parametrize("penstock", ["rigid", "travelling_wave"])
def test_communication_step_independence(fmu_path, penstock):
    """Same inputs (P_g 0.6 -> 0.7 at t = 5 s, a point common to all grids),
    steps of 1 ms, 10 ms, 100 ms and 1 s at tolerance 1e-9: at the common
    1 s points every output agrees within 100*tol*(1 + |y|), the global
    error a tolerance of 1e-9 allows over this 60 s transient."""
    tol = 1e-9
    params = dict(turbine_model=TURBINES["euler"], penstock_model=PENSTOCKS[penstock])
    runs = {}
    for dt in (1e-3, 1e-2, 0.1, 1.0):
        _, s = simulate(fmu_path, MAIN + ["h_j", "x_st", "q_hr"], 60.0, dt, params=params,
                        inputs=dict(P_g=0.6, omega_ref=1.0), events={round(5.0 / dt): dict(P_g=0.7)},
                        tolerance=tol)
        runs[dt] = {k: v[::round(1.0 / dt)] for k, v in s.items()}
    ref = runs[1.0]
    for dt, s in runs.items():
        for k, v in s.items():
            bound = 100 * tol * (1.0 + np.abs(ref[k]))
            worst = (np.abs(v - ref[k]) / bound).max()
            assert worst <= 1.0, f"dt = {dt}: {k} differs by {worst:.2f}x the bound from the 1 s run"


def s2_cpu_seconds(fmu_path, tolerance, budget):
    """CPU time of S2 from 5 s to 40 s (Euler, rigid), and the time reached
    when the budget ran out."""
    with Plant(fmu_path, EULER_RIGID, dict(P_g=0.9, omega_ref=1.0), tolerance=tolerance) as p:
        p.run(["omega"], 5.0, 0.1)
        p.set(dict(P_g=0.3))
        start = time.process_time()
        while p.t < 40.0 - 1e-9 and time.process_time() - start < budget:
            p.run(["omega"], p.t + 0.1, 0.1)
        return time.process_time() - start, p.t


def test_sliding_on_vane_limit_stays_affordable(fmu_path):
    """S2 proper (P_g 0.9 -> 0.3): the vanes close and the PID output u sits
    on g_min while the conditional anti-windup of docs/model.md §6
    switches dx_i/dt between k_i*e and 0 (a sliding mode, t ~ 21-30 s). A
    5th-order adaptive method should pay ~100^(1/5) = 2.5x for 1e-10
    instead of 1e-8; 10x is allowed. (Measured: the cost grows ~10x per
    decade of tolerance, 0.15 s -> 1.4 s -> >4 s CPU for 1e-8, 1e-9, 1e-10:
    the step chatters across the switching surface.)"""
    base, t_base = s2_cpu_seconds(fmu_path, 1e-8, budget=30.0)
    assert t_base >= 40.0 - 1e-9
    budget = 10.0 * max(base, 0.1)
    used, reached = s2_cpu_seconds(fmu_path, 1e-10, budget)
    assert reached >= 40.0 - 1e-9, (
        f"tol 1e-10 reached only t = {reached:.2f} s of 40 s in {used:.2f} s CPU "
        f"(tol 1e-8: the whole run in {base:.2f} s)")
