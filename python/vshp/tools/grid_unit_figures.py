"""Figures and table of the unit as it runs in a grid (docs/model.md §12, §12a, §13):

- the efficiency gained by the speed of best efficiency over fixed speed
  (omega = 1) across reservoir heads and powers, from the FMU's own
  equilibrium starts (speed_reference = 2 against speed_reference = 1),
  as a figure and a Markdown table with the MW of water power saved at the
  plant's rating;
- a frequency event at the converter alone (Generator.fmu, scripted f_grid
  dip and, in one run, a speed dip) showing droop, virtual inertia and the
  speed guard.

    vshp grid-unit-figures --figures docs/figures --out results/grid_unit
"""

import argparse
import math
import pathlib

import numpy as np

from ..coupling import common as cc
from ..paper.plots import figure, legend_right, save, style_axes

HEADS = [0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1]
POWERS = [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
NAMES = ["omega", "eta_h", "eta_total", "P_m_MW", "q"]


def equilibrium(fmu, h_0, P_g, best):
    """(omega, eta_h, eta_total, P_m_MW, q) at the equilibrium start, or None
    where P_g is beyond reach."""
    start = {"h_0": h_0, "P_g": P_g, "speed_reference": 2 if best else 1, "omega_ref": 1.0}
    try:
        plant = cc.Plant(fmu, "eq", start, tolerance=1e-8)
    except Exception:  # FMPy raises on the refused initialisation
        return None
    try:
        return dict(zip(NAMES, plant.get(*NAMES)))
    finally:
        plant.close()


def efficiency_table(fmu):
    rows = []
    for h_0 in HEADS:
        for P_g in POWERS:
            best, fixed = equilibrium(fmu, h_0, P_g, True), equilibrium(fmu, h_0, P_g, False)
            if best is None:
                continue
            row = dict(h_0=h_0, P=P_g, omega_best=best["omega"], eta_h_best=best["eta_h"],
                       eta_total_best=best["eta_total"], P_MW=best["P_m_MW"])
            if fixed is not None:
                row.update(eta_h_fixed=fixed["eta_h"], eta_total_fixed=fixed["eta_total"])
                # The same mechanical power from less water: the gross water power
                # P_m/eta_total saved.
                row["MW_saved"] = best["P_m_MW"] * (1 / fixed["eta_total"] - 1 / best["eta_total"])
            rows.append(row)
    return rows


def markdown(rows):
    out = ["| h_0 | P (pu) | P (MW) | omega_best | eta_h best (%) | eta_h at omega = 1 (%) | "
           "gain eta_h (points) | gain eta_total (points) | water power saved (MW) |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "eta_h_fixed" in r:
            tail = (f"{100 * r['eta_h_fixed']:.3f} | {100 * (r['eta_h_best'] - r['eta_h_fixed']):.3f} | "
                    f"{100 * (r['eta_total_best'] - r['eta_total_fixed']):.3f} | {r['MW_saved']:.2f} |")
        else:
            tail = "beyond reach | - | - | - |"
        out.append(f"| {r['h_0']:.2f} | {r['P']:.1f} | {r['P_MW']:.0f} | {r['omega_best']:.4f} | "
                   f"{100 * r['eta_h_best']:.3f} | " + tail)
    return "\n".join(out)


def efficiency_figure(rows, path):
    fig, (a1, a2) = figure(1, 2, figsize=(12, 4.4))
    for h_0 in HEADS:
        rs = [r for r in rows if r["h_0"] == h_0]
        a1.plot([r["P"] for r in rs], [r["omega_best"] for r in rs], "o-",
                label=f"$h_0$ = {h_0:g} pu")
        rs = [r for r in rs if "eta_h_fixed" in r]
        a2.plot([r["P"] for r in rs], [100 * (r["eta_h_best"] - r["eta_h_fixed"]) for r in rs],
                "o-")
    style_axes(a1, r"power P (pu of $P_R$)", r"speed of best efficiency $\omega_{best}$ (pu)",
               "Speed of best efficiency", grid_alpha=0.3)
    style_axes(a2, r"power P (pu of $P_R$)",
               r"$\eta_h$ gain over $\omega$ = 1 pu (percentage points)",
               "Efficiency gained over fixed speed", grid_alpha=0.3)
    # Both panels share the colours, so one legend beside them covers no curve.
    legend_right(a2, handles=a1.get_lines(), fontsize=8, title="reservoir head")
    save(fig, path, dpi=120)


# --- The converter alone ------------------------------------------------------

DT, T_END = 0.01, 20.0
CONVERTER_OUT = ["P_g", "P_star", "P_droop", "P_inertia", "P_lim", "f_m", "f_grid"]


def f_grid(t):
    """0.5 % dip at 0.5 %/s from t = 1 s, back at 0.25 %/s from t = 8 s:
    (value, slope)."""
    if t < 1.0:
        return 1.0, 0.0
    if t < 2.0:
        return 1.0 - 0.005 * (t - 1.0), -0.005
    if t < 8.0:
        return 0.995, 0.0
    if t < 10.0:
        return 0.995 + 0.0025 * (t - 8.0), 0.0025
    return 1.0, 0.0


def omega_dip(t):
    """The turbine slowing to 0.84 between 3 s and 6 s and back by 9 s."""
    if 3.0 <= t < 6.0:
        return 1.0 - 0.16 * (t - 3.0) / 3.0
    if 6.0 <= t < 9.0:
        return 0.84 + 0.16 * (t - 6.0) / 3.0
    return 1.0


def converter_run(start, speed=None):
    c = cc.Plant(cc.GENERATOR, "conv", {"P_ref": 0.7, **start}, tolerance=1e-9)
    rows = []
    try:
        for k in range(round(T_END / DT) + 1):
            t = k * DT
            f, df = f_grid(t)
            c.set("f_grid", f)
            c.set_rate("f_grid", df)
            if speed is not None:
                c.set("omega", speed(t))
            rows.append([t, *c.get(*CONVERTER_OUT)])
            c.step(DT)
    finally:
        c.close()
    return np.array(rows)


def converter_figure(path):
    runs = {
        "droop (K_f = 20)": converter_run({}),
        "droop + inertia (H_v = 5 s)": converter_run({"H_v": 5.0}),
        "droop + inertia, speed dip to 0.84": converter_run({"H_v": 5.0}, omega_dip),
    }
    fig, axes = figure(3, 1, figsize=(10, 9), sharex=True)
    r = runs["droop + inertia (H_v = 5 s)"]
    axes[0].plot(r[:, 0], r[:, 7], label="f_grid")
    axes[0].plot(r[:, 0], r[:, 6], "--", label="f_m (filtered, T_f = 0.02 s)")
    for name, r in runs.items():
        axes[1].plot(r[:, 0], r[:, 1], label=f"P_g: {name}")
    r = runs["droop + inertia, speed dip to 0.84"]
    axes[2].plot(r[:, 0], r[:, 3], label="P_droop")
    axes[2].plot(r[:, 0], r[:, 4], label="P_inertia")
    axes[2].plot(r[:, 0], r[:, 2], label="P* (before limits)")
    axes[2].plot(r[:, 0], r[:, 5], label="P_lim (speed guard)")
    axes[2].plot(r[:, 0], r[:, 1], "k", label="P_g")
    for a, ylabel in zip(axes, ["frequency (pu)", "power P_g (pu)", "power (pu)"]):
        style_axes(a, ylabel=ylabel, grid_alpha=0.3)
        legend_right(a, fontsize=8)
    axes[2].set_xlabel("time (s)")
    axes[0].set_title("Converter alone: 0.5 % frequency dip (P_ref = 0.7 pu)")
    save(fig, path, dpi=120)
    return runs


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp grid-unit-figures", description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=str(cc.FMU))
    ap.add_argument("--figures", default="docs/figures")
    ap.add_argument("--out", default="results/grid_unit")
    a = ap.parse_args(argv)
    figures, out = pathlib.Path(a.figures), pathlib.Path(a.out)
    figures.mkdir(parents=True, exist_ok=True)
    out.mkdir(parents=True, exist_ok=True)
    rows = efficiency_table(a.fmu)
    efficiency_figure(rows, figures / "best_efficiency.png")
    table = markdown(rows)
    (out / "best_efficiency.md").write_text(table + "\n")
    print(table)
    runs = converter_figure(figures / "converter_frequency_event.png")
    for name, r in runs.items():
        print(f"{name}: P_g max {r[:, 1].max():.4f}, min {r[:, 1].min():.4f}, "
              f"P_inertia max {r[:, 4].max():.4f}, P_lim min {r[:, 5].min():.4f}")


if __name__ == "__main__":
    main()
