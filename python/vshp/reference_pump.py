"""Pump mode written from docs/model.md §16 (with the waterway of §3) alone:
closed forms of the steady pump and a scipy model of the plant pumping.

Like `vshp.reference`, nothing here reads the Rust sources or calls the FMU,
so a disagreement between the FMU and these functions points at one of the
two, never at a shared mistake. Signs as §16: the waterway's flow `q` is
positive towards the machine, the pump's `q_p = -q` positive upwards.
"""

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.signal import tf2ss

from .reference import DEFAULTS, eta_R

# §16's parameters, the §2 ones (and n_R, the speed base) beside them.
PUMP_DEFAULTS = dict(
    DEFAULTS, n_R=750.0, h_so=1.34, c_p=0.736, phi_b=0.65, eta_pmax=0.92, k_eta=0.8,
    phi_lo=0.75, phi_hi=1.2, P_pump_rated=1.1, g_pump=1.0,
)

# The outputs `pump_plant` computes, in the FMU's names.
PUMP_OUTPUTS = [
    "omega", "speed_rpm", "P_m", "P_m_MW", "T_m", "q", "Q", "h", "H", "h_j", "x_st", "q_hr",
    "q_in", "q_t", "h_t", "g", "g_ref", "eta_h", "eta_total", "omega_best", "omega_set",
    "P_avail", "P_pump_min", "P_pump_max",
]


def power_scale(p=PUMP_DEFAULTS):
    """(Q_R*H_R)/(eta_R*Q_Rt*H_Rt): the plant's hydraulic base over P_R."""
    return p["Q_R"] * p["H_R"] / (eta_R(p) * p["Q_Rt"] * p["H_Rt"])


def efficiency(q_p, omega, p=PUMP_DEFAULTS):
    """eta_p of §16: a parabola in phi/phi_b, phi = q_p/omega."""
    x = q_p / omega / p["phi_b"]
    return p["eta_pmax"] * (1.0 - p["k_eta"] * (x - 1.0) ** 2)


def pump_head(q_p, omega, p=PUMP_DEFAULTS):
    return p["h_so"] * omega ** 2 - p["c_p"] * q_p * abs(q_p)


def absorbed_power(q_p, omega, p=PUMP_DEFAULTS):
    """P_p (pu of P_R) at flow q_p and speed omega."""
    return q_p * pump_head(q_p, omega, p) / efficiency(q_p, omega, p) * power_scale(p)


def losses_coefficient(p=PUMP_DEFAULTS):
    """c_p + f_p1 + f_p2: at rest the pump's head rise h_so*omega^2 - h_0 is
    spent on these three (no tank flow, so no throttle loss)."""
    return p["c_p"] + p["f_p1"] + p["f_p2"]


def zero_flow_speed(h_0=1.0, p=PUMP_DEFAULTS):
    """The speed whose shut-off head h_so*omega^2 just holds h_0."""
    return math.sqrt(h_0 / p["h_so"])


def steady_flow(omega, h_0=1.0, p=PUMP_DEFAULTS):
    """q_p at rest: h_so*omega^2 - c_p*q_p^2 = h_0 + (f_p1 + f_p2)*q_p^2."""
    return math.sqrt((p["h_so"] * omega ** 2 - h_0) / losses_coefficient(p))


def steady_power(omega, h_0=1.0, p=PUMP_DEFAULTS):
    return absorbed_power(steady_flow(omega, h_0, p), omega, p)


def local_exponent(omega, h_0=1.0, p=PUMP_DEFAULTS):
    """d ln P_p / d ln omega of the steady pump, differentiated by hand:
    ln P_p = ln q_p + ln h_pump - ln eta_p + const."""
    C, h_so, phi_b = losses_coefficient(p), p["h_so"], p["phi_b"]
    q = steady_flow(omega, h_0, p)
    dq = h_so * omega / (C * q)
    h_p = pump_head(q, omega, p)
    dh_p = 2.0 * h_so * omega - 2.0 * p["c_p"] * q * dq
    x = q / omega / phi_b
    dx = (dq * omega - q) / omega ** 2 / phi_b
    eta = efficiency(q, omega, p)
    deta = -2.0 * p["eta_pmax"] * p["k_eta"] * (x - 1.0) * dx
    return omega * (dq / q + dh_p / h_p - deta / eta)


def zone_speed(ratio, h_0=1.0, p=PUMP_DEFAULTS):
    """The steady speed at phi/phi_b = ratio: q_p = phi*omega in the steady
    balance gives omega^2*(h_so - C*phi^2) = h_0."""
    phi = ratio * p["phi_b"]
    return math.sqrt(h_0 / (p["h_so"] - losses_coefficient(p) * phi ** 2))


def power_limits(h_0=1.0, p=PUMP_DEFAULTS):
    """(P_pump_min, P_pump_max): the steady absorbed power at the zone's
    speed limits, the upper one capped by the motor rating."""
    lo = steady_power(zone_speed(p["phi_lo"], h_0, p), h_0, p)
    hi = steady_power(zone_speed(p["phi_hi"], h_0, p), h_0, p)
    return lo, min(hi, p["P_pump_rated"])


def best_speed(h_0=1.0, p=PUMP_DEFAULTS):
    """omega_best in pump mode: the steady speed at phi = phi_b."""
    return zone_speed(1.0, h_0, p)


def equilibrium_speed(P, h_0=1.0, p=PUMP_DEFAULTS):
    """The steady speed where P_p(omega, h_0) = P, within the zone (P_p rises
    monotonically there, so brentq between the zone's speed limits)."""
    lo, hi = zone_speed(p["phi_lo"], h_0, p), zone_speed(p["phi_hi"], h_0, p)
    return brentq(lambda w: steady_power(w, h_0, p) - P, lo, hi, xtol=1e-15, rtol=1e-15)


# --- The plant pumping: scipy's DOP853 on §3 + §16 ----------------------------

def _tanh_realisation(n, T_e):
    """(A, B, C) of T_n(s) of §3.2 realised in the scaled time tau = t/T_e
    (p = s*T_e), so dx/dt = (A x + B q)/T_e and y = C x."""
    num, den = np.array([1.0, 0.0]), np.array([1.0])
    for k in range(1, n + 1):
        num = np.polymul(num, [1.0 / (k * math.pi) ** 2, 0.0, 1.0])
    for k in range(1, n + 2):
        den = np.polymul(den, [(2.0 / ((2 * k - 1) * math.pi)) ** 2, 0.0, 1.0])
    A, B, C, D = tf2ss(num, den)
    assert abs(D).max() == 0.0  # strictly proper
    return A, B[:, 0], C[0]


class _Segment:
    """W+ and W- of the travelling wave over one interval of length T_e,
    tabulated at Chebyshev points and read back by barycentric interpolation
    (the solution is smooth inside: the interval ends are where the kinks of
    an input step arrive). 36 points: with 24 the tables' error added up
    to 2e-7 in h over 300 s (2400 round trips), with 36 it is below 3e-8."""

    N = 36

    def __init__(self, t0, t1, wp, wm):
        self.t0, self.t1 = t0, t1
        k = np.arange(self.N + 1)
        self.x = np.cos(np.pi * k / self.N)
        w = (-1.0) ** k
        w[0] *= 0.5
        w[-1] *= 0.5
        self.w = w
        self.wp, self.wm = wp, wm

    def nodes(self):
        return self.t0 + (self.t1 - self.t0) * (1.0 - self.x) / 2.0

    def at(self, t):
        u = 1.0 - 2.0 * (t - self.t0) / (self.t1 - self.t0)
        d = u - self.x
        hit = np.flatnonzero(d == 0.0)
        if hit.size:
            return self.wp[hit[0]], self.wm[hit[0]]
        c = self.w / d
        s = c.sum()
        return (c @ self.wp) / s, (c @ self.wm) / s


class PumpSystem:
    """The right-hand side of §3, §5 and §16 with one penstock model.
    States (omega, q_hr, x_st, q_p) and, for the lumped tanh, its sections;
    the travelling wave's delayed values (W+, W-)(t - T_e) come from the
    caller (`delayed`, a function of t)."""

    def __init__(self, penstock, p=None, shaft="internal", omega_shaft=1.0, tanh_order=1):
        self.penstock, self.p = penstock, dict(PUMP_DEFAULTS, **(p or {}))
        self.internal, self.omega_shaft = shaft == "internal", omega_shaft
        self.Z_0 = self.p["T_w"] / self.p["T_e"]
        if penstock == "lumped_tanh":
            self.A, self.B, self.C = _tanh_realisation(tanh_order, self.p["T_e"])

    def rest(self, P_g, h_0):
        """The state at rest: tunnel and pump flow equal, the tank at rest;
        and the junction head and the flow."""
        p = self.p
        w0 = equilibrium_speed(-P_g, h_0, p) if self.internal else self.omega_shaft
        qp0 = steady_flow(w0, h_0, p)
        hj0 = h_0 + p["f_p2"] * qp0 ** 2
        y0 = [w0, -qp0, hj0, qp0]
        if self.penstock == "lumped_tanh":
            y0 += list(np.linalg.solve(self.A, -self.B * (-qp0)))
        return np.array(y0), hj0, qp0

    def junction(self, q_hr, x_st, wm_del):
        """q_in and h_j from the wave arriving at the junction (§3.2)."""
        Z_0, f0 = self.Z_0, self.p["f_p0"]
        K = wm_del + Z_0 * q_hr - x_st
        s = 2.0 * K / (Z_0 + math.sqrt(Z_0 ** 2 + 4.0 * f0 * abs(K)))
        return q_hr - s, x_st + f0 * s * abs(s)

    def algebra(self, t, y, delayed=None):
        """q_in, h_j, h, dq_p/dt (and W+, W- for the travelling wave)."""
        p, Z_0 = self.p, self.Z_0
        f1, f0, T_w, T_wt = p["f_p1"], p["f_p0"], p["T_w"], p["T_wt"]
        omega, q_hr, x_st, q_p = y[:4]
        h_p = pump_head(q_p, omega, p)
        waves = None
        if self.penstock == "travelling_wave":
            wp_del, wm_del = delayed(t)
            q_in, h_j = self.junction(q_hr, x_st, wm_del)
            hh = wp_del + Z_0 * q_p
            h = hh + f1 * q_p * abs(q_p)
            dq_p = (h_p - h) / T_wt
            waves = (h_j + Z_0 * q_in, hh + Z_0 * q_p)
            return q_in, h_j, h, dq_p, waves
        q_in = -q_p
        q_st = q_hr - q_in
        h_j = x_st + f0 * q_st * abs(q_st)
        if self.penstock == "rigid":
            dq_p = (h_p - h_j - f1 * q_p * abs(q_p)) / (T_wt + T_w)
            h = h_p - T_wt * dq_p
        else:
            h = h_j + f1 * q_p * abs(q_p) - Z_0 * (self.C @ y[4:])
            dq_p = (h_p - h) / T_wt
        return q_in, h_j, h, dq_p, waves

    def rhs(self, t, y, p_e, h_0, delayed=None):
        p = self.p
        omega, q_hr, x_st, q_p = y[:4]
        q_in, h_j, _, dq_p, _ = self.algebra(t, y, delayed)
        P_p = absorbed_power(q_p, omega, p)
        dw = (p_e - P_p) / (p["T_a"] * omega) if self.internal else 0.0
        d = [dw, (h_0 - h_j - p["f_p2"] * q_hr * abs(q_hr)) / p["T_w2"],
             (q_hr - q_in) / p["C_s"], dq_p]
        if self.penstock == "lumped_tanh":
            d += list((self.A @ y[4:] + self.B * (-q_p)) / p["T_e"])
        return d


def linearisation(penstock, P_g=-0.9, h_0=1.0, p=None, tanh_order=1, step=1e-6):
    """d(rhs)/d(state) at rest (rigid or lumped tanh; internal shaft), by
    central differences (error ~step^2), with the state names' first four
    (omega, q_hr, x_st, q_p)."""
    sys = PumpSystem(penstock, p, tanh_order=tanh_order)
    y0, _, _ = sys.rest(P_g, h_0)
    cols = []
    for e in np.eye(len(y0)):
        d = step * max(abs(y0 @ e), 1.0)
        cols.append((np.array(sys.rhs(0.0, y0 + d * e, -P_g, h_0))
                     - np.array(sys.rhs(0.0, y0 - d * e, -P_g, h_0))) / (2 * d))
    return np.array(cols).T


def pump_plant(penstock, t_eval, P_g=(-0.9, -0.9), h_0=(1.0, 1.0), t_step=5.0, p=None,
               shaft="internal", omega_shaft=1.0, tanh_order=1, rtol=1e-10, atol=1e-12):
    """The plant pumping (docs/model.md §3, §5, §16), started at rest at
    (P_g[0], h_0[0]) and stepped to (P_g[1], h_0[1]) at t_step. `penstock`
    is "rigid", "travelling_wave" or "lumped_tanh"; `shaft` "internal" (the
    speed settles where P_p = -P_g) or "external" (speed omega_shaft).
    Returns dict of PUMP_OUTPUTS on t_eval; at t_step itself those that
    depend on h_0 algebraically (eta_total, omega_best, P_pump_min/max) are
    the values before the step, as a host reads them at that communication
    point before it sets the new input."""
    sys = PumpSystem(penstock, p, shaft, omega_shaft, tanh_order)
    p, Z_0, T_e = sys.p, sys.Z_0, sys.p["T_e"]

    def inputs(t):
        k = 0 if t < t_step else 1
        return -P_g[k], h_0[k]

    def rhs(t, y, delayed=None):
        return sys.rhs(t, y, *inputs(t), delayed)

    algebra = sys.algebra
    y0, hj0, qp0 = sys.rest(P_g[0], h_0[0])
    t_end = float(t_eval[-1])
    Y = np.empty((len(y0), len(t_eval)))
    extra = np.empty((3, len(t_eval)))  # q_in, h_j, h
    if penstock == "travelling_wave":
        # Method of steps on intervals of T_e that end at t_step, so the
        # delayed values of each come from the previous one's table.
        k0 = math.ceil(t_step / T_e)
        start = t_step - k0 * T_e
        wp0, wm0 = hj0 - Z_0 * qp0, hj0 + Z_0 * qp0
        ones = np.ones(_Segment.N + 1)
        prev = _Segment(start - T_e, start, wp0 * ones, wm0 * ones)
        y, t0 = np.array(y0), start
        while t0 < t_end:
            t1 = t0 + T_e
            delayed = (lambda seg: lambda t: seg.at(t - T_e))(prev)
            sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", dense_output=True,
                            rtol=rtol, atol=atol, args=(delayed,))
            assert sol.success, sol.message
            seg = _Segment(t0, t1, None, None)
            tn = seg.nodes()
            waves = np.array([algebra(tt, sol.sol(tt), delayed)[4] for tt in tn])
            seg.wp, seg.wm = waves[:, 0], waves[:, 1]
            inside = (t_eval >= t0) & (t_eval <= t1)
            for i in np.flatnonzero(inside):
                yy = sol.sol(t_eval[i])
                Y[:, i] = yy
                extra[:, i] = algebra(t_eval[i], yy, delayed)[:3]
            prev, y, t0 = seg, sol.y[:, -1], t1
    else:
        y = np.array(y0)
        for a, b in ((0.0, min(t_step, t_end)), (t_step, t_end)):
            if b <= a:
                continue
            sol = solve_ivp(rhs, (a, b), y, method="DOP853", dense_output=True,
                            rtol=rtol, atol=atol)
            assert sol.success, sol.message
            inside = (t_eval >= a) & (t_eval <= b)
            Y[:, inside] = sol.sol(t_eval[inside])
            for i in np.flatnonzero(inside):
                extra[:, i] = algebra(t_eval[i], Y[:, i], None)[:3]
            y = sol.y[:, -1]
    return _outputs(p, t_eval, Y, extra, [h_0[0] if t <= t_step else h_0[1] for t in t_eval])


def _outputs(p, t, Y, extra, h0):
    omega, q_hr, x_st, q_p = Y[:4]
    q_in, h_j, h = extra
    h0 = np.asarray(h0)
    P_p = np.array([absorbed_power(a, b, p) for a, b in zip(q_p, omega)])
    P_R = eta_R(p) * p["rho"] * p["g_grav"] * p["Q_Rt"] * p["H_Rt"]
    limits = np.array([power_limits(v, p) for v in h0])
    q = -q_p
    return dict(
        omega=omega, speed_rpm=omega * p["n_R"], P_m=-P_p, P_m_MW=-P_p * P_R / 1e6,
        T_m=-P_p / omega, q=q, Q=q * p["Q_R"], h=h, H=h * p["H_R"], h_j=h_j, x_st=x_st,
        q_hr=q_hr, q_in=q_in, q_t=q * p["Q_R"] / p["Q_Rt"], h_t=h * p["H_R"] / p["H_Rt"],
        g=np.full_like(t, p["g_pump"]), g_ref=np.full_like(t, p["g_pump"]),
        eta_h=efficiency(q_p, omega, p), eta_total=q_p * h0 * power_scale(p) / P_p,
        omega_best=np.array([best_speed(v, p) for v in h0]), omega_set=np.zeros_like(t),
        P_avail=np.zeros_like(t), P_pump_min=limits[:, 0], P_pump_max=limits[:, 1],
    )


def pump_energy(s, p=None):
    """The energy balance of the rigid-penstock plant pumping, in the plant's
    hydraulic base rho*g*Q_R*H_R, from the momentum equations of §3, §5, §16
    multiplied by their flows:

      d/dt(T_w2 q_hr^2/2)        = h_0 q_hr - h_j q_hr - f_p2 |q_hr|^3
      d/dt(C_s x_st^2/2)         = h_j q_st - f_p0 |q_st|^3,   q_st = q_hr - q_in
      d/dt(T_w q^2/2)            = h_j q - f_p1 |q|^3 - h q     (q_in = q = -q_p)
      d/dt(T_wt q_p^2/2)         = q_p h_pump + h q
      d/dt(T_a omega^2/2) / c    = p_e - P_p                    (c = power_scale)

    with q_p h_pump = eta_p P_p / c. The h_j and h q terms cancel in the sum:
    the electrical power absorbed is the rate of change of stored energy plus
    the power lifted into the reservoir (-h_0 q_hr) plus the losses: friction
    in tunnel, throttle and penstock and the machine's (1 - eta_p) P_p / c.
    (The c_p term is part of h_pump, the head the water receives, so it is
    inside the (1 - eta_p) share and must not be counted again.)

    `s` holds output arrays (q_hr, q_in, q, x_st, omega, P_m, eta_h) and
    h_0, P_g. Returns (absorbed, lifted, losses, stored) arrays, powers except
    the stored energy."""
    p = dict(PUMP_DEFAULTS, **(p or {}))
    c = power_scale(p)
    q_st = s["q_hr"] - s["q_in"]
    P_p = -s["P_m"]
    losses = (p["f_p2"] * np.abs(s["q_hr"]) ** 3 + p["f_p0"] * np.abs(q_st) ** 3
              + p["f_p1"] * np.abs(s["q"]) ** 3 + (1.0 - s["eta_h"]) * P_p / c)
    stored = (0.5 * p["T_w2"] * s["q_hr"] ** 2 + 0.5 * p["C_s"] * s["x_st"] ** 2
              + 0.5 * (p["T_w"] + p["T_wt"]) * s["q"] ** 2 + 0.5 * p["T_a"] * s["omega"] ** 2 / c)
    absorbed = -s["P_g"] / c * np.ones_like(s["q_hr"])
    lifted = -s["h_0"] * s["q_hr"]
    return absorbed, lifted, losses, stored
