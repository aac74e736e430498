"""Scenario S2 (docs/model.md §11) for Euler + travelling wave, written the
way a researcher would first write it: a Python right-hand side of the same
equations (docs/model.md §3-§6, the FMU's decisions D1-D8) integrated by
scipy's solve_ivp (RK45, rtol = atol = 1e-6, max_step = 5 ms like the FMU).

The penstock delay W+-(t - T_e) comes from a history that the right-hand
side records at every call (arrays + np.interp, linear): calls are
monotone in time within a step, and after a rejected step the samples
beyond the new trial time are dropped. The load step at t = 5 s splits the
run into two solve_ivp calls (the history carries over).

    vshp bench-scipy          # prints wall time and the final state
"""
import argparse
import math
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

# Parameters of docs/model.md §2 (defaults).
Q_R, H_R, Q_Rt, H_Rt = 170.0, 425.0, 153.0, 425.0
T_w, T_e, f_p1, f_p0, C_s, T_w2, f_p2 = 1.211, 0.126, 0.049, 0.036, 0.099, 4.34, 0.020
psi, xi, alpha_1R, sigma, T_wt, T_a = 0.376, 0.906, 0.738, 0.369, 1.211, 20.0
k_p, k_i, k_d, T_G, g_rate, g_min, g_max = 1.80, 0.172, 0.696, 0.5, 0.05, 0.0, 1.0
r, m = Q_Rt / Q_R, H_R / H_Rt
eta_R = xi / math.cos(alpha_1R) - psi
Z_0 = T_w / T_e
sin_a1R, tan_a1R = math.sin(alpha_1R), math.tan(alpha_1R)
A_QS = 1e-3  # opening_qs: the flow's time constant bounded below it (D9)
TOL, MAX_STEP = 1e-6, 0.005


class History:
    """(t, W+, W-) samples recorded by the right-hand side."""

    def __init__(self, n=4_000_000):
        self.t = np.empty(n)
        self.wp = np.empty(n)
        self.wm = np.empty(n)
        self.n = 0

    def reset(self, t0, wp, wm):
        self.t[0], self.wp[0], self.wm[0] = t0, wp, wm
        self.n = 1

    def record(self, t, wp, wm):
        n = self.n
        if t <= self.t[n - 1]:
            n = int(np.searchsorted(self.t[:n], t))  # drop a rejected trial
            n = max(n, 1)
        self.t[n], self.wp[n], self.wm[n] = t, wp, wm
        self.n = n + 1

    def at(self, t):
        lo = max(0, self.n - 4096)
        ts = self.t[lo:self.n]
        return (float(np.interp(t, ts, self.wp[lo:self.n])),
                float(np.interp(t, ts, self.wm[lo:self.n])))


def euler_power(q_t, kappa, omega):
    s1 = min(kappa * sin_a1R, 1.0)
    cos_a1 = math.sqrt(1.0 - s1 * s1)
    m_s = xi * (q_t * kappa / max(kappa * kappa, A_QS ** 4)) * (cos_a1 + tan_a1R * s1)
    return q_t * (m_s - psi * omega) * omega / eta_R


def make_rhs(hist, P_g):
    def rhs(t, y):
        omega, x_i, g_state, q_hr, x_st, q_t = y
        g = max(g_state, 0.0)
        kappa = g / r
        wp_d, wm_d = hist.at(t - T_e)
        q = r * q_t
        # upper end: h_j - Z_0*q_in = W-(t - T_e) with the throttle
        K = wm_d + Z_0 * q_hr - x_st
        s = 2.0 * K / (Z_0 + math.sqrt(Z_0 * Z_0 + 4.0 * f_p0 * abs(K)))
        q_in = q_hr - s
        h_j = x_st + f_p0 * s * abs(s)
        # lower end
        hh = wp_d - Z_0 * q
        h = hh - f_p1 * q * abs(q)
        hist.record(t, h_j + Z_0 * q_in, hh - Z_0 * q)
        # Euler turbine
        cent = sigma * (omega * omega - 1.0)
        a2 = kappa * kappa
        phi = max(a2, A_QS * max(kappa, min(abs(q_t), A_QS)), 5e-324)
        dq_t = (a2 * (m * h - cent) - q_t * abs(q_t)) / (T_wt * phi)
        P_m = euler_power(q_t, kappa, omega)
        domega = (P_m - P_g) / (T_a * max(omega, 1e-6))
        # governor
        e = 1.0 - omega
        u = k_p * e + x_i - k_d * domega
        g_ref = min(max(u, g_min), g_max)
        windup = (u >= g_max and e > 0) or (u <= g_min and e < 0)
        dx_i = 0.0 if windup else k_i * e
        dg = min(max((g_ref - g_state) / T_G, -g_rate), g_rate)
        dq_hr = (1.0 - h_j - f_p2 * q_hr * abs(q_hr)) / T_w2
        dx_st = (q_hr - q_in) / C_s
        return [domega, dx_i, dg, dq_hr, dx_st, dq_t]
    return rhs


def equilibrium(P):
    F = f_p1 + f_p2

    def steady(g):
        kappa = g / r
        q_t = kappa * math.sqrt(m / (1.0 + kappa * kappa * m * F * r * r))
        return q_t, euler_power(q_t, kappa, 1.0)

    g0 = brentq(lambda g: steady(g)[1] - P, 1e-6, g_max, xtol=1e-15)
    q_t = steady(g0)[0]
    q = r * q_t
    x_st = 1.0 - f_p2 * q * q
    y0 = np.array([1.0, g0, g0, q, x_st, q_t])
    return y0, x_st + Z_0 * q, x_st - Z_0 * q


def run_s2(t_end=300.0):
    """Wall time (s), final state, RHS calls and steps of S2."""
    hist = History()
    start = time.perf_counter()
    y0, wp, wm = equilibrium(0.9)
    hist.reset(0.0, wp, wm)
    kw = dict(method="RK45", rtol=TOL, atol=TOL, max_step=MAX_STEP)
    a = solve_ivp(make_rhs(hist, 0.9), (0.0, 5.0), y0, **kw)
    b = solve_ivp(make_rhs(hist, 0.3), (5.0, t_end), a.y[:, -1], **kw)
    wall = time.perf_counter() - start
    ts = np.concatenate([a.t, b.t[1:]])
    ys = np.concatenate([a.y, b.y[:, 1:]], axis=1)
    return {
        "wall_s": wall,
        "nfev": int(a.nfev + b.nfev),
        "steps": int(len(ts) - 1),
        "t": ts,
        "omega": ys[0],
        "g": ys[2],
        "final": ys[:, -1].tolist(),
    }


def main(argv=None):
    argparse.ArgumentParser(prog="vshp bench-scipy", description=__doc__.splitlines()[0]).parse_args(argv)
    r_ = run_s2()
    print(f"scipy solve_ivp RK45 S2: {r_['wall_s']:.2f} s wall, {r_['steps']} steps, {r_['nfev']} RHS calls")
    print("final [omega, x_i, g, q_hr, x_st, q_t] =", r_["final"])


if __name__ == "__main__":
    main()
