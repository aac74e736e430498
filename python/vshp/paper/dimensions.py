"""The waterway from drawings instead of time constants (docs/model.md §2):
start values for the FMU's per-unit parameters from lengths, areas, wave
speed, diameters and Darcy friction factors.

    T_w = L*Q_R/(g*A*H_R),  T_e = L/a,
    f_p = f_D*L*Q_R^2/(2*g*D*A^2*H_R),  C_s = A_s*H_R/Q_R
"""

from dataclasses import dataclass

G_GRAV = 9.81


@dataclass(frozen=True)
class Pipe:
    """A conduit: length L (m), cross-section A (m2), diameter D (m), Darcy
    friction factor f_D (-), and wave speed a (m/s, the penstock only)."""
    L: float
    A: float
    D: float
    f_D: float
    a: float = float("nan")

    def water_starting_time(self, Q_R, H_R, g=G_GRAV):
        return self.L * Q_R / (g * self.A * H_R)

    def friction(self, Q_R, H_R, g=G_GRAV):
        return self.f_D * self.L * Q_R**2 / (2.0 * g * self.D * self.A**2 * H_R)


def start_values(penstock: Pipe, tunnel: Pipe, surge_tank_area: float,
                 Q_R=170.0, H_R=425.0, g=G_GRAV):
    """Start values for simulate_fmu / setReal: T_w, T_e, f_p1 (penstock),
    T_w2, f_p2 (headrace tunnel), C_s (surge tank of area A_s in m2), plus
    the bases they refer to."""
    for name, x in [("penstock wave speed a", penstock.a), ("Q_R", Q_R), ("H_R", H_R),
                    ("surge tank area", surge_tank_area)]:
        if not x > 0.0:
            raise ValueError(f"{name} = {x} must be positive")
    return {
        "Q_R": Q_R,
        "H_R": H_R,
        "g_grav": g,
        "T_w": penstock.water_starting_time(Q_R, H_R, g),
        "T_e": penstock.L / penstock.a,
        "f_p1": penstock.friction(Q_R, H_R, g),
        "T_w2": tunnel.water_starting_time(Q_R, H_R, g),
        "f_p2": tunnel.friction(Q_R, H_R, g),
        "C_s": surge_tank_area * H_R / Q_R,
    }
