"""The pump's steady map (docs/model.md §16): absorbed power, flow and
efficiency against speed at reservoir heads 0.8, 1.0 and 1.2 pu, from the
FMU's own steady states (operating_mode = 2, external shaft at each speed).
The FMU starts only inside the operating zone (phi/phi_b in [phi_lo, phi_hi],
absorbed power at most P_pump_rated), so the curves beyond it are the closed
form of docs/model.md §16.3 (vshp.reference_pump), drawn thin and dotted.

    vshp pump-map --figures docs/figures
"""

import argparse
import pathlib

import numpy as np

from .. import fmu_path
from .. import reference_pump as rp
from ..fmu import CoSimulation, InitialisationError
from ..paper.plots import figure, legend_below, save, style_axes

HEADS = [0.8, 1.0, 1.2]
NAMES = ["P_m", "q", "eta_h", "P_pump_min", "P_pump_max", "omega_best"]
SPEEDS = np.round(np.arange(0.76, 1.2201, 0.002), 6)


def steady(fmu, h_0, omega):
    """(P_p, q_p, eta_p, P_pump_min, P_pump_max, omega_best) of the steady pump at
    omega, or None where the FMU refuses the start (outside the zone)."""
    params = dict(operating_mode=2, shaft_model=2, h_0=h_0)
    # The external shaft fixes the speed; P_g only has to lie in the feasible range.
    for P_g in (-0.9, -0.6, -1.05):
        try:
            cs = CoSimulation(fmu, params, dict(P_g=P_g, omega_shaft=omega), tolerance=1e-10)
        except InitialisationError:
            continue
        with cs:
            P_m, q, eta, lo, hi, best = cs.get(NAMES)
        return -P_m, -q, eta, lo, hi, best
    return None


def pump_map(fmu):
    """{h_0: array rows (omega, P_p, q_p, eta_p, P_pump_min, P_pump_max, omega_best)}."""
    rows = {}
    for h_0 in HEADS:
        got = [(w, *s) for w in SPEEDS if (s := steady(fmu, h_0, w)) is not None]
        rows[h_0] = np.array(got)
    return rows


def pump_map_figure(rows, path):
    p = rp.PUMP_DEFAULTS
    fig, axes = figure(3, 1, figsize=(7.5, 8.5), sharex=True)
    for (h_0, r), colour in zip(rows.items(), ["tab:blue", "tab:green", "tab:red"]):
        omega, P, q, eta = r[:, 0], r[:, 1], r[:, 2], r[:, 3]
        w = SPEEDS[SPEEDS > rp.zero_flow_speed(h_0, p) + 1e-3]
        closed = np.array([(rp.steady_power(x, h_0, p), rp.steady_flow(x, h_0, p),
                            rp.efficiency(rp.steady_flow(x, h_0, p), x, p)) for x in w])
        for k, (ax, y) in enumerate(zip(axes, (P, q, eta))):
            ax.plot(w, closed[:, k], color=colour, lw=0.8, ls=":")
            ax.plot(omega, y, color=colour, lw=2.2, label=f"h_0 = {h_0}" if k == 0 else None)
            ax.plot(omega[[0, -1]], y[[0, -1]], "o", color=colour, ms=5)
        best = r[0, 6]
        axes[0].plot(best, rp.steady_power(best, h_0, p), "*", color=colour, ms=10)
    axes[0].axhline(p["P_pump_rated"], color="k", ls="--", lw=1.0,
                    label="motor rating P_pump_rated")
    axes[1].plot(SPEEDS, p["phi_b"] * SPEEDS, color="0.6", lw=0.8,
                 label="best-efficiency flow phi_b*omega")
    style_axes(axes[0], ylabel="absorbed power P_p (pu)",
               title="Pump mode: steady states of VSHP.fmu (external shaft)")
    style_axes(axes[1], ylabel="pump flow q_p (pu)")
    style_axes(axes[2], xlabel="speed omega (pu)", ylabel="efficiency eta_p")
    axes[0].set_ylim(0.0, 1.8)
    axes[2].set_ylim(0.8, 0.93)
    axes[0].text(0.01, 0.97, "thick: the FMU inside the zone; dots: its limits (phi_lo, phi_hi "
                 "or the rating);\nstars: omega_best; dotted: closed form outside the zone",
                 transform=axes[0].transAxes, va="top", fontsize=8)
    legend_below(fig, ncol=5, fontsize=8)
    save(fig, path, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp pump-map", description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=str(fmu_path("VSHP", check=False)))
    ap.add_argument("--figures", default="docs/figures")
    a = ap.parse_args(argv)
    figures = pathlib.Path(a.figures)
    figures.mkdir(parents=True, exist_ok=True)
    rows = pump_map(a.fmu)
    pump_map_figure(rows, figures / "pump_map.png")
    for h_0, r in rows.items():
        print(f"h_0 = {h_0}: {len(r)} steady states, omega {r[0, 0]:.3f}..{r[-1, 0]:.3f}, "
              f"P_pump_min {r[0, 4]:.4f}, P_pump_max {r[0, 5]:.4f}")


if __name__ == "__main__":
    main()
