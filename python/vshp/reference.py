"""Helpers for the independent physics checks: a thin driver of the packaged
FMU (FMPy's low-level CS API) and reference models written from docs/model.md.

Nothing here reads the Rust sources: the equations are those of docs/model.md
§3-§8, so a disagreement between the FMU and these references points
at one of the two, never at a shared mistake.
"""

import functools
import math

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

from . import fmu_path

# Where vshp.fmu_path finds VSHP.fmu (the tests' default).
FMU_PATH = fmu_path("VSHP", check=False)

TURBINES = {"euler": 1, "ieee": 2, "hygov": 3, "linearised": 4}
PENSTOCKS = {"rigid": 1, "travelling_wave": 2, "lumped_tanh": 3}
ADAPTIVE, RK4 = 1, 2

# Every Real output of docs/model.md §9 (checked against the FMU in
# `outputs_of`); P_pump_min and P_pump_max are pump mode's (§16), 0 here.
OUTPUTS = [
    "omega", "speed_rpm", "P_m", "P_m_MW", "T_m", "q", "Q", "h", "H", "h_j",
    "x_st", "q_hr", "q_in", "q_t", "h_t", "g", "g_ref", "kappa", "eta_h",
    "eta_total", "omega_best", "omega_set", "P_avail", "P_pump_min", "P_pump_max",
]


@functools.lru_cache(maxsize=None)
def _unpacked(fmu_path):
    """(model description, unzip dir), once per FMU file and session."""
    return read_model_description(fmu_path), extract(fmu_path)


def outputs_of(fmu_path):
    md, _ = _unpacked(str(fmu_path))
    return [v.name for v in md.modelVariables if v.causality == "output"]


class Plant:
    """One FMU instance, started in equilibrium, stepped by the caller.

    `params` maps names of parameters (Real or Integer, by the model
    description's type) to values; `inputs` are the input values at
    ExitInitializationMode, which fix the equilibrium (docs/model.md §7).
    """

    def __init__(self, fmu_path, params=None, inputs=None, tolerance=1e-6, name="physics"):
        md, unzipdir = _unpacked(str(fmu_path))
        self.vars = {v.name: v for v in md.modelVariables}
        self.slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.slave.instantiate()
        self.t = 0.0
        self.slave.setupExperiment(tolerance=tolerance, startTime=0.0)
        self.slave.enterInitializationMode()
        self.set(params or {})
        self.set(inputs or {})
        self.slave.exitInitializationMode()

    def vr(self, names):
        return [self.vars[n].valueReference for n in names]

    def set(self, values):
        reals = {k: v for k, v in values.items() if self.vars[k].type == "Real"}
        ints = {k: v for k, v in values.items() if self.vars[k].type == "Integer"}
        if reals:
            self.slave.setReal(self.vr(reals), [float(v) for v in reals.values()])
        if ints:
            self.slave.setInteger(self.vr(ints), [int(v) for v in ints.values()])

    def get(self, names):
        return np.array(self.slave.getReal(self.vr(names)))

    def run(self, names, stop, dt, events=None):
        """Steps of `dt` up to `stop`; `events` maps step indices to input
        dicts applied before that step (index k: at time k*dt, so the change
        sits exactly on a communication point). Returns (t, Y) including the
        initial sample; the time grid is k*dt, free of accumulated rounding."""
        events = events or {}
        vrs = self.vr(names)
        n = round((stop - self.t) / dt)
        k0 = round(self.t / dt)
        Y = np.empty((n + 1, len(names)))
        Y[0] = self.slave.getReal(vrs)
        get, step = self.slave.getReal, self.slave.doStep
        for i in range(n):
            k = k0 + i
            if k in events:
                self.set(events[k])
            step(k * dt, dt)
            Y[i + 1] = get(vrs)
        self.t = (k0 + n) * dt
        return np.arange(k0, k0 + n + 1) * dt, Y

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def simulate(fmu_path, names, stop, dt, params=None, inputs=None, events=None, tolerance=1e-6):
    """Start in equilibrium, run, free; returns (t, dict name -> array)."""
    with Plant(fmu_path, params, inputs, tolerance) as p:
        t, Y = p.run(names, stop, dt, events)
    return t, dict(zip(names, Y.T))


# --- Reference models written from docs/model.md --------------------------

# docs/model.md §2 defaults (the paper's appendix table).
DEFAULTS = dict(
    T_w=1.211, T_e=0.126, f_p1=0.049, f_p0=0.036, C_s=0.099, T_w2=4.34, f_p2=0.020,
    A_t=1.075, q_nl=0.07, D_t=0.5, psi=0.376, xi=0.906, alpha_1R=0.738, sigma=0.369,
    T_wt=1.211, T_a=20.0, k_p=1.80, k_i=0.172, k_d=0.696, T_G=0.5, g_rate=0.05,
    g_min=0.0, g_max=1.0, Q_R=170.0, H_R=425.0, Q_Rt=153.0, H_Rt=425.0,
    rho=1000.0, g_grav=9.81,
)


def eta_R(p=DEFAULTS):
    """Euler hydraulic efficiency at the rated point (docs/model.md §1)."""
    return p["xi"] / math.cos(p["alpha_1R"]) - p["psi"]


def linearised_plant(p, P_g0, omega_ref0, P_g, omega_ref, t_eval):
    """Linearised turbine (§4.4) + internal shaft (§5) + PID
    governor with T_d = 0 (§6), limits left out: the caller checks
    that they are inactive on the returned trajectory.

    States (omega, x_i, g, x); equilibrium at (P_g0, omega_ref0): P_m = g = x
    = P_g0, x_i = g. Returns dict of omega, g, P_m, g_ref, dg_dt on t_eval.
    """
    T_w, T_a, k_p, k_i, k_d, T_G = (p[k] for k in ("T_w", "T_a", "k_p", "k_i", "k_d", "T_G"))

    def algebra(y):
        omega, x_i, g, x = y
        P_m = 3.0 * x - 2.0 * g
        domega = (P_m - P_g) / (T_a * omega)
        e = omega_ref - omega
        u = k_p * e + x_i - k_d * domega
        return P_m, domega, e, u

    def rhs(_t, y):
        omega, x_i, g, x = y
        _, domega, e, u = algebra(y)
        return [domega, k_i * e, (u - g) / T_G, (g - x) / (T_w / 2.0)]

    y0 = [omega_ref0, P_g0, P_g0, P_g0]
    sol = solve_ivp(rhs, (t_eval[0], t_eval[-1]), y0, method="DOP853", t_eval=t_eval,
                    rtol=1e-11, atol=1e-13)
    assert sol.success, sol.message
    P_m, _, _, u = algebra(sol.y)
    return dict(omega=sol.y[0], g=sol.y[2], P_m=P_m, g_ref=u, dg_dt=(u - sol.y[2]) / T_G)


def delayed(t, y, delay):
    """y(t - delay) on the uniform grid t by local 4-point (cubic) Lagrange
    interpolation: unlike a global spline, an error next to a kink stays
    within two samples of it. NaN where t - delay falls before t[1]."""
    dt = t[1] - t[0]
    u = (t - delay - t[0]) / dt
    i = np.floor(u + 1e-9).astype(int)
    x = u - i
    ok = (i >= 1) & (i + 2 < len(t))
    j = np.clip(i, 1, len(t) - 3)
    w = [-x * (x - 1) * (x - 2) / 6, (x + 1) * (x - 1) * (x - 2) / 2,
         -(x + 1) * x * (x - 2) / 2, (x + 1) * x * (x - 1) / 6]
    out = w[0] * y[j - 1] + w[1] * y[j] + w[2] * y[j + 1] + w[3] * y[j + 2]
    return np.where(ok, out, np.nan)


def simpson(y, dt):
    """Composite Simpson on an even number of equal intervals."""
    n = len(y) - 1
    assert n % 2 == 0 and n >= 2, "Simpson needs an even number of intervals"
    return dt / 3.0 * (y[0] + y[-1] + 4.0 * y[1:-1:2].sum() + 2.0 * y[2:-1:2].sum())


def euler_rigid_energy(p, s):
    """Energy balance of Euler + rigid penstock in the plant hydraulic base
    rho*g*Q_R*H_R, from the momentum equations of docs/model.md §3-§5.

    `s` holds output arrays (q_hr, q_in, q, q_t, kappa, omega, P_m, x_st) and
    P_g. Multiplying each momentum equation by its flow gives

      d/dt(T_w2 q_hr^2/2) = q_hr - h_j q_hr - f_p2 |q_hr|^3          (tunnel)
      d/dt(C_s x_st^2/2)  = x_st q_st = h_j q_st - f_p0 |q_st|^3      (tank)
      d/dt(T_w q^2/2)     = h_j q - f_p1 |q|^3 - h q                  (penstock)
      d/dt(T_wt q_t^2/2)  = h_t q_t - L_t - eta_R P_m                 (turbine, its base)
      d/dt(T_a omega^2/2) = P_m - P_g                                 (rotor, base P_R)

    with q_st = q_hr - q_in, q_in = q, L_t = q_t (q_t|q_t|/kappa^2 +
    sigma (omega^2 - 1)) - eta_R P_m, and h_t q_t (r/m) = h q. Summed in the
    plant base, h_j and h q cancel: the reservoir's power q_hr minus losses
    minus generator power equals the rate of change of stored energy.
    Returns (power_in, losses, generator, stored) arrays.
    """
    r, m = p["Q_Rt"] / p["Q_R"], p["H_R"] / p["H_Rt"]
    eR = eta_R(p)
    c_rot = eR * r / m  # P_R / (rho g Q_R H_R)
    q_st = s["q_hr"] - s["q_in"]
    L_t = s["q_t"] * (s["q_t"] * np.abs(s["q_t"]) / s["kappa"] ** 2
                      + p["sigma"] * (s["omega"] ** 2 - 1.0)) - eR * s["P_m"]
    losses = (p["f_p2"] * np.abs(s["q_hr"]) ** 3 + p["f_p0"] * np.abs(q_st) ** 3
              + p["f_p1"] * np.abs(s["q"]) ** 3 + L_t * r / m)
    stored = (0.5 * p["T_w2"] * s["q_hr"] ** 2 + 0.5 * p["C_s"] * s["x_st"] ** 2
              + 0.5 * p["T_w"] * s["q"] ** 2 + 0.5 * p["T_wt"] * s["q_t"] ** 2 * r / m
              + 0.5 * p["T_a"] * s["omega"] ** 2 * c_rot)
    generator = s["P_g"] * c_rot * np.ones_like(s["q_hr"])
    return s["q_hr"], losses, generator, stored


def linearised_plant_with_limits(p, P_g0, P_g, t_step, t_end, t_eval):
    """The Linearised plant of `linearised_plant` with every limit of §6: g_ref
    clamped to [g_min, g_max], the servo rate limit, and the conditional
    anti-windup rule, whose switches scipy locates as events. Where u rests on
    a limit while only the integrator pushes it outwards, the exact (Filippov)
    solution slides along u = limit; there x_i follows algebraically from
    u = limit, with dv/dt (v = u - x_i) in closed form. omega_ref = 1, T_d = 0.

    Written from docs/model.md §4.4, §5 and §6; nothing is shared with the
    FMU's implementation. Returns dict of omega, g, P_m, x_i on t_eval and the
    list of (time, mode) switches."""
    T_w, T_a, k_p, k_i, k_d, T_G = (p[k] for k in ("T_w", "T_a", "k_p", "k_i", "k_d", "T_G"))
    lo, hi, rate = p["g_min"], p["g_max"], p["g_rate"]

    def parts(t, y, mode):
        """e, w', v, u, g_ref, the three derivatives of (omega, g, x) and dv/dt."""
        omega, x_i, g, x = y
        P_g_t = P_g0 if t < t_step else P_g
        P_m = 3.0 * x - 2.0 * max(g, 0.0)
        w1 = (P_m - P_g_t) / (T_a * omega)
        e = 1.0 - omega
        v = k_p * e - k_d * w1
        u = {"slide_hi": hi, "slide_lo": lo}.get(mode, v + x_i)
        g_ref = min(max(u, lo), hi)
        dg = min(max((g_ref - g) / T_G, -rate), rate)
        dx = (max(g, 0.0) - x) / (T_w / 2.0)
        dw1 = ((3.0 * dx - 2.0 * dg) * T_a * omega - (P_m - P_g_t) * T_a * w1) / (T_a * omega) ** 2
        v_dot = -k_p * w1 - k_d * dw1
        return e, v, u, g_ref, (w1, dg, dx), v_dot

    def rhs(t, y, mode):
        e, _, _, _, (w1, dg, dx), _ = parts(t, y, mode)
        return [w1, k_i * e if mode == "int" else 0.0, dg, dx]

    def guards(t, y, mode):
        e, v, u, g_ref, _, v_dot = parts(t, y, mode)
        g = y[2]
        r = (g_ref - g) / T_G
        common = [r - rate, r + rate]
        if mode == "int":
            return [min(u - hi, e), min(lo - u, -e), u - hi, u - lo] + common
        if mode == "held_hi":
            return [min(u - hi, e)] + common
        if mode == "held_lo":
            return [min(lo - u, -e)] + common
        return [e, v_dot, v_dot + k_i * e] + common

    def classify(t, y):
        e, v, u, _, _, v_dot = parts(t, y, "int")
        if e > 0 and u >= hi - 1e-9:
            if u > hi + 1e-9 or v_dot >= 0:
                return "held_hi"
            return "slide_hi" if v_dot + k_i * e > 0 else "int"
        if e < 0 and u <= lo + 1e-9:
            if u < lo - 1e-9 or v_dot <= 0:
                return "held_lo"
            return "slide_lo" if v_dot + k_i * e < 0 else "int"
        return "int"

    y = np.array([1.0, P_g0, P_g0, P_g0])
    t, mode, switches = 0.0, "int", []
    ts, ys = [], []
    while t < t_end:
        stop = t_step if t < t_step else t_end
        # Each guard ends the mode only when it crosses the way that ends it.
        # (Only the mode-ending guards: DOP853 at 1e-12 steps over the kinks.)
        dirs = {"int": [1, 1], "held_hi": [-1], "held_lo": [-1],
                "slide_hi": [-1, 1, -1], "slide_lo": [1, -1, 1]}[mode]
        events = []
        for k, d in enumerate(dirs):
            ev = (lambda k: lambda tt, yy: guards(tt, yy, mode)[k])(k)
            ev.terminal = True
            ev.direction = d
            events.append(ev)
        sol = solve_ivp(lambda tt, yy: rhs(tt, yy, mode), (t, stop), y, method="DOP853",
                        events=events, dense_output=True, rtol=1e-12, atol=1e-14)
        assert sol.status >= 0, sol.message
        t1 = sol.t[-1]
        ts.append((t, t1))
        ys.append((sol.sol, mode))
        y = sol.y[:, -1].copy()
        if mode.startswith("slide"):
            _, v, _, _, _, _ = parts(t1, y, mode)
            y[1] = (hi if mode == "slide_hi" else lo) - v
        # Just past the switch (the event is located to ~1e-14 s).
        t = t1 + 1e-12 if sol.status == 1 else t1
        if sol.status == 1:
            y = sol.sol(min(t, sol.t[-1])) if t <= sol.t[-1] else y
            if mode.startswith("slide"):
                _, v, _, _, _, _ = parts(t, y, mode)
                y[1] = (hi if mode == "slide_hi" else lo) - v
        new = classify(t, y)
        if sol.status == 1 and new == mode:
            # The event root may lie a hair before the crossing, where the
            # classification still sees the old mode: the guard that fired
            # decides (sliding ends in holding only when v turns outwards).
            k = next(k for k, te in enumerate(sol.t_events) if len(te))
            new = {"slide_hi": ["int", "held_hi", "int"], "slide_lo": ["int", "held_lo", "int"]
                   }.get(mode, ["int"] * 3)[k]
        if new.startswith("slide"):
            _, v, _, _, _, _ = parts(t, y, new)
            y[1] = (hi if new == "slide_hi" else lo) - v
        if new != mode:
            switches.append((t, new))
        mode = new
    out = {k: np.empty(len(t_eval)) for k in ("omega", "g", "P_m", "x_i")}
    for i, te in enumerate(t_eval):
        j = next(j for j, (a, b) in enumerate(ts) if te <= b + 1e-12)
        yy = ys[j][0](min(max(te, ts[j][0]), ts[j][1]))
        m = ys[j][1]
        _, v, _, _, _, _ = parts(te, yy, m)
        x_i = (hi if m == "slide_hi" else lo) - v if m.startswith("slide") else yy[1]
        out["omega"][i], out["g"][i], out["x_i"][i] = yy[0], yy[2], x_i
        out["P_m"][i] = 3.0 * yy[3] - 2.0 * max(yy[2], 0.0)
    return out, switches


def steady_power(turbine, g, omega, h_0=1.0, p=DEFAULTS):
    """P_m of the steady state at opening g and speed omega (§3-§4 at rest:
    no tank flow, so the head at the turbine is h_0 less the tunnel and
    penstock friction; Hygov's own column has none, Linearised has P_m = g).
    The flow is found by brentq on the momentum balance itself."""
    F = p["f_p1"] + p["f_p2"]
    if turbine == "linearised":
        return g
    if turbine in ("ieee", "hygov"):
        if g <= 0.0:
            return 0.0
        if turbine == "hygov":
            q, h = g * math.sqrt(h_0), h_0
        else:
            # q = g*sqrt(h) with h = h_0 - F*q^2.
            q = brentq(lambda q: q - g * math.sqrt(max(h_0 - F * q * q, 0.0)), 0.0,
                       math.sqrt(h_0 / F) if F > 0 else 10.0, xtol=1e-15, rtol=1e-15)
            h = h_0 - F * q * q
        return p["A_t"] * h * (q - p["q_nl"]) - p["D_t"] * g * (omega - 1.0)
    r, m = p["Q_Rt"] / p["Q_R"], p["H_R"] / p["H_Rt"]
    kappa = g / r
    if kappa <= 0.0:
        return 0.0
    a1R = p["alpha_1R"]

    def head(q_t):
        q = r * q_t
        return m * (h_0 - F * q * q) - q_t * q_t / kappa ** 2 - p["sigma"] * (omega ** 2 - 1.0)

    if head(0.0) <= 0.0:
        return 0.0  # the centrifugal head stops the flow
    q_t = brentq(head, 0.0, 10.0, xtol=1e-15, rtol=1e-15)
    a1 = math.asin(kappa * math.sin(a1R))
    m_s = p["xi"] * (q_t / kappa) * (math.cos(a1) + math.tan(a1R) * math.sin(a1))
    return q_t * (m_s - p["psi"] * omega) * omega / eta_R(p)


def largest_steady_power(turbine, omega, h_0=1.0, p=DEFAULTS):
    """max over g in [g_min, g_max] of `steady_power`: a grid of 1001
    openings for the global maximum, polished by scipy's bounded scalar
    minimiser around the best grid point, the ends compared too."""
    lo, hi = p["g_min"], p["g_max"]
    grid = np.linspace(lo, hi, 1001)
    vals = [steady_power(turbine, g, omega, h_0, p) for g in grid]
    k = int(np.argmax(vals))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    res = minimize_scalar(lambda g: -steady_power(turbine, g, omega, h_0, p), bounds=(a, b),
                          method="bounded", options=dict(xatol=1e-12))
    return max(-res.fun, vals[0], vals[-1], vals[k])


def opening_for(turbine, P, omega, h_0=1.0, p=DEFAULTS):
    """The smallest opening whose steady power at omega is P (brentq)."""
    return brentq(lambda g: steady_power(turbine, g, omega, h_0, p) - P, 1e-6, p["g_max"],
                  xtol=1e-15, rtol=1e-15)
