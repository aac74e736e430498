"""The conventional fixed-speed unit B0: ANDES's HYGOV with parameters mapped from
the plant (docs/grid-study.md, "The baselines"), and the check of that mapping
against VSHP.fmu at fixed speed.

Mapping (VSHP's Hygov turbine and governor -> HYGOV):

- turbine: T_w, A_t, q_nl and D_t are the same equations' constants (HYGOV's
  turbine is VSHP's Hygov model: T_w dq/dt = 1 - h, h = (q/g)^2,
  P = A_t h (q - q_nl) - D_t g (omega - 1));
- servo: T_g = T_G, VELM = g_rate, GMAX/GMIN = g_max/g_min;
- governor: HYGOV's PI on the filtered error is c = e_f/r + ∫e_f dt (ANDES 2.0.0
  integrates with unit gain: it computes r*T_r but never uses it), so r = 1/k_p
  keeps the proportional gain, and the integral gain is 1/s against VSHP's
  k_i = 0.172/s: the one gain the library model cannot take. T_r = k_p/k_i is still
  written (what PSS/E's HYGOV would use). The filter T_f = 0.05 s (ANDES's default;
  VSHP has none). VSHP's derivative gain has no place in HYGOV;
- permanent droop: HYGOV's R acts on the gate, as VSHP's R_p does on the opening. So
  that the conventional unit gives the same steady MW per Hz as the converter's 5 %
  droop (K_f = 20), R = A_t/(K_f - D_t g_0) at the dispatch's opening g_0.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

# VSHP's defaults (docs/model.md §2) that the mapping uses.
PLANT = dict(T_w=1.211, A_t=1.075, q_nl=0.07, D_t=0.5, k_p=1.80, k_i=0.172, T_G=0.5,
             g_rate=0.05, g_min=0.0, g_max=1.0)
K_F = 20.0          # the converter's droop gain (pu/pu): 5 %
T_F = 0.05          # HYGOV's speed filter (s)
R_P_B1 = 0.05       # B1's permanent droop on the opening


def opening(p0, p=PLANT):
    """The Hygov turbine's steady opening at power p0, omega = 1, h = 1."""
    return p0 / p["A_t"] + p["q_nl"]


def hygov_parameters(p0, r=None, p=PLANT) -> dict:
    """HYGOV's parameters for the dispatch p0 (see the module's mapping)."""
    g0 = opening(p0, p)
    r = 1.0 / p["k_p"] if r is None else r
    return dict(R=p["A_t"] / (K_F - p["D_t"] * g0), r=r, Tr=p["k_p"] / p["k_i"], Tf=T_F,
                Tg=p["T_G"], VELM=p["g_rate"], GMAX=p["g_max"], GMIN=p["g_min"],
                Tw=p["T_w"], At=p["A_t"], qNL=p["q_nl"], Dt=p["D_t"])


def hygov_response(par: dict, p0, t, omega, k_i=1.0, gate=False, aux=None):
    """HYGOV's mechanical power for the speed trace `omega(t)` (callable), by scipy
    on ANDES 2.0.0's HYGOV equations (andes/models/governor/hygov.py): an
    implementation of its own, to check the mapping without ANDES. `k_i` is the
    integral gain (ANDES's: 1/s); another value shows what that gain alone does.
    With `gate`, (power, gate) are returned; `aux(t)` is HYGOV's auxiliary input
    (added to the reference, in the speed error's units)."""
    g0 = opening(p0)
    pref = par["R"] * g0
    gr = 1.0 / par["r"]

    def rhs(tt, x):
        lg, c, g, q = x
        wd = omega(tt) - 1.0
        dg = c + gr * lg
        pd = -wd + pref + (0.0 if aux is None else aux(tt)) - par["R"] * dg
        d_c = np.clip(k_i * lg, -par["VELM"] - gr * lg, par["VELM"] - gr * lg)
        if (c >= par["GMAX"] and d_c > 0) or (c <= par["GMIN"] and d_c < 0):
            d_c = 0.0
        return [(pd - lg) / par["Tf"], d_c, (dg - g) / par["Tg"],
                (1.0 - (q / g) ** 2) / par["Tw"]]

    sol = solve_ivp(rhs, (t[0], t[-1]), [0.0, g0, g0, g0], t_eval=t, method="Radau",
                    rtol=1e-9, atol=1e-11, max_step=0.05)
    lg, c, g, q = sol.y
    h = (q / g) ** 2
    p_m = par["At"] * h * (q - par["qNL"]) - par["Dt"] * (omega(t) - 1.0) * g
    return (p_m, g) if gate else p_m


def vshp_response(fmu, p0, t, omega, R_p, dt=0.01):
    """VSHP.fmu's Hygov turbine at fixed speed (external shaft, droop R_p, the D term
    off, as B1 runs) driven by the same speed trace: P_m at the times `t`."""
    from ..fmu import CoSimulation

    with CoSimulation(fmu, {"turbine_model": 3, "shaft_model": 2, "R_p": R_p, "T_d": 0.0},
                      {"P_g": p0, "omega_shaft": float(omega(0.0))}, tolerance=1e-10,
                      name="fit") as s:
        vr = s.vr(["omega_shaft"])
        n = round(t[-1] / dt)
        ts, pm = [0.0], [float(s.get(["P_m"])[0])]
        for k in range(n):
            a, b = k * dt, (k + 1) * dt
            s.fmu.setReal(vr, [float(omega(a))])
            s.fmu.setRealInputDerivatives(vr, [1], [float(omega(b) - omega(a)) / dt])
            s.fmu.doStep(a, dt)
            ts.append(b)
            pm.append(float(s.get(["P_m"])[0]))
    return np.interp(t, ts, pm)


def speed_step(t_step=1.0, d_omega=-0.005, ramp=0.1):
    """A speed step (a ramp of `ramp` s, so that both sides see the same input)."""
    def omega(tt):
        return 1.0 + d_omega * np.clip((np.asarray(tt) - t_step) / ramp, 0.0, 1.0)
    return omega


def fit_report(fmu, p0=0.6, t_end=300.0) -> dict:
    """Mapped HYGOV against VSHP.fmu (Hygov turbine, fixed speed, the same droop) for
    a 0.5 % speed drop: the error of the mapping, and the best r a fit finds."""
    from scipy.optimize import minimize_scalar

    t = np.linspace(0.0, t_end, int(t_end / 0.05) + 1)
    omega = speed_step()
    par = hygov_parameters(p0)
    # VSHP's droop on the opening equal to HYGOV's on the gate.
    ref = vshp_response(fmu, p0, t, omega, par["R"])
    mapped = hygov_response(par, p0, t, omega)

    def rms(r):
        return float(np.sqrt(np.mean((hygov_response(hygov_parameters(p0, r), p0, t, omega)
                                      - ref) ** 2)))

    best = minimize_scalar(rms, bounds=(0.05, 5.0), method="bounded",
                           options={"xatol": 1e-4})
    swing = float(np.abs(ref - ref[0]).max())
    # The same equations with VSHP's integral gain: what is left is not the gain.
    with_k_i = hygov_response(par, p0, t, omega, k_i=PLANT["k_i"])
    return {"p0": p0, "d_omega": -0.005, "t_end_s": t_end, "parameters": par,
            "vshp_swing_pu": swing,
            "mapped": {"r": par["r"], "rms_pu": rms(par["r"]),
                       "max_pu": float(np.abs(mapped - ref).max())},
            "fitted": {"r": float(best.x), "rms_pu": float(best.fun)},
            "steady_difference_pu": float(abs(mapped[-1] - ref[-1])),
            "with_vshp_k_i": {"k_i": PLANT["k_i"],
                              "rms_pu": float(np.sqrt(np.mean((with_k_i - ref) ** 2))),
                              "max_pu": float(np.abs(with_k_i - ref).max())},
            "t": t.tolist()[::20], "vshp": ref.tolist()[::20], "hygov": mapped.tolist()[::20]}
