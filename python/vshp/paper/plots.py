"""Figures shaped like the paper's (matplotlib, Agg)."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import ScalarFormatter  # noqa: E402

from ..fmu import MODELS, TURBINE_LABEL  # noqa: E402

STYLE = {"euler": dict(color="C0", ls="-"), "ieee": dict(color="C1", ls="--"),
         "hygov": dict(color="C2", ls="-."), "linearised": dict(color="C3", ls=":")}
STEP_PANELS = [("omega", r"speed $\omega$ (pu)"), ("P_m", r"power $P_m$ (pu)"),
               ("g", "opening g (pu)"), ("h", "head h (pu)"), ("q", "flow q (pu)")]
RE_LABEL, IM_LABEL = r"Re $\lambda$ (1/s)", r"Im $\lambda$ (rad/s)"


# --- Helpers shared by every figure (also vshp.tools.grid_unit_figures) ------------

def figure(nrows=1, ncols=1, **kw):
    """Subplots under constrained layout, so titles, labels, colour bars and
    outside legends never overlap and no canvas is left empty."""
    return plt.subplots(nrows, ncols, layout="constrained", **kw)


def plain_ticks(ax, which="xy"):
    """Tick labels as plain numbers: no '+1e-3' offset, no float noise."""
    for axis in [ax.xaxis] * ("x" in which) + [ax.yaxis] * ("y" in which):
        axis.set_major_formatter(ScalarFormatter(useOffset=False))


def style_axes(ax, xlabel=None, ylabel=None, title=None, grid_alpha=0.4):
    plain_ticks(ax)
    ax.grid(True, alpha=grid_alpha)
    ax.set(**{k: v for k, v in (("xlabel", xlabel), ("ylabel", ylabel), ("title", title))
              if v is not None})


def legend_below(fig, ncol, **kw):
    """One legend for the whole figure, outside the axes under them."""
    return fig.legend(loc="outside lower center", ncol=ncol, frameon=False, **kw)


def legend_right(ax, **kw):
    """A legend outside the axes, on its right."""
    return ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), **kw)


def save(fig, path, dpi=110):
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


# --- The paper's figures -------------------------------------------------------

def step_figure(runs, title, path, t_max=None):
    fig, axes = figure(len(STEP_PANELS), 1, sharex=True, figsize=(7.5, 10))
    for model, run in runs.items():
        for ax, (k, _) in zip(axes, STEP_PANELS):
            ax.plot(run.time, run.values[k], lw=1.2, label=TURBINE_LABEL[model], **STYLE[model])
    for ax, (_, lab) in zip(axes, STEP_PANELS):
        style_axes(ax, ylabel=lab)
    fig.suptitle(title, fontsize=10)
    legend_below(fig, len(runs), handles=axes[0].get_lines(), fontsize=8)
    axes[-1].set_xlabel("time (s)")
    if t_max:
        axes[-1].set_xlim(0, t_max)
    save(fig, path)


EFF_SWEEPS = [("speed", "omega_ref", "omega_ref", r"speed $\omega$ (pu), $P$ = 0.6 pu"),
              ("power", "P_m", "P_g", r"power $P_m = P_g$ (pu), $\omega$ = 1 pu")]
EFF_ROWS = [("eta_h", r"$\eta_h$, on the turbine head (–)"),
            ("eta_total", r"$\eta_{total}$, on the gross head (–)")]


def efficiency_figure(rows, path):
    """Curves in two rows; the operating points without an equilibrium in a
    strip of their own under them, one line per model, on the same x axis."""
    fig, axes = figure(3, 2, figsize=(10, 8.5), sharex="col", sharey="row",
                       height_ratios=[1, 1, 0.32])
    for j, (sweep, xkey, bad_xkey, xlab) in enumerate(EFF_SWEEPS):
        for i, (ykey, ylab) in enumerate(EFF_ROWS):
            ax = axes[i, j]
            for m in MODELS:
                r = [x for x in rows if x["model"] == m and x["sweep"] == sweep and x["feasible"]]
                ax.plot([x[xkey] for x in r], [x[ykey] for x in r], marker=".", ms=3,
                        label=TURBINE_LABEL[m], **STYLE[m])
            style_axes(ax, ylabel=ylab if j == 0 else None)
        strip = axes[2, j]
        bad = [x for x in rows if x["sweep"] == sweep and not x["feasible"]]
        for k, m in enumerate(MODELS):
            xs = [x[bad_xkey] for x in bad if x["model"] == m]
            strip.plot(xs, [k] * len(xs), "x", color=STYLE[m]["color"], ms=6)
        if not bad:
            strip.text(0.5, 0.5, "none", transform=strip.transAxes, ha="center", va="center",
                       color="0.4", fontsize=8)
        strip.set_yticks(range(len(MODELS)), [TURBINE_LABEL[m] for m in MODELS], fontsize=7)
        strip.set_ylim(len(MODELS) - 0.5, -0.5)
        plain_ticks(strip, "x")
        strip.xaxis.grid(True, alpha=0.4)
        strip.set_xlabel(xlab)
    axes[2, 0].set_ylabel("infeasible", fontsize=9)
    handles = axes[0, 0].get_lines() + [Line2D([], [], color="0.3", ls="", marker="x",
                                               label="no equilibrium (infeasible)")]
    fig.suptitle("F1: steady-state efficiency from the FMU's equilibrium", fontsize=10)
    legend_below(fig, len(handles), handles=handles, fontsize=8)
    save(fig, path)


def torque_speed_figure(ts_rows, stall_runs, path):
    fig, (ax, ax2) = figure(1, 2, figsize=(11, 4.4))
    for (label, rows), ls in zip(ts_rows.items(), ["-", "--"]):
        w = [r["omega_ref"] for r in rows]
        ax.plot(w, [r["P_max"] for r in rows], "C0" + ls, marker=".", label=f"$P_m$, {label}")
        ax.plot(w, [r["T_max"] for r in rows], "C3" + ls, marker=".", label=f"$T_m$, {label}")
    style_axes(ax, r"speed $\omega$ (pu)", r"largest steady $P_m$ and its $T_m$ (pu)",
               "Euler: largest steady power and its torque vs. speed")
    ax.title.set_fontsize(10)
    ax.legend(fontsize=8)
    for run, c in zip(stall_runs.values(), ["C3", "C0"]):
        case = rf"$\omega_{{ref}}$ = {run.omega_ref:g}"
        end = f"Discard at {run.last_time:.2f} s" if run.discarded else "recovers"
        ax2.plot(run.time, run.values["omega"], c, label=rf"{case}: $\omega$ ({end})")
        ax2.plot(run.time, run.values["P_m"], c, ls="--", lw=0.9, label=f"{case}: $P_m$")
    style_axes(ax2, "time (s)", r"speed $\omega$, power $P_m$ (pu)",
               f"Euler: P_g step {run.P0:.2g} → {run.P1:.2g} pu at t = 5 s")
    ax2.title.set_fontsize(10)
    ax2.legend(fontsize=7, loc="lower right")
    save(fig, path)


EIGEN_ZOOMS = [("all modes", None), ("governor zoom", (-0.6, 0.05, -0.5, 0.5)),
               ("surge / mass oscillation zoom", (-3.0, 0.2, -0.2, 5.0))]


def eigen_map(rows, colour_key, colour_label, title, path, models=MODELS):
    """Rows: models; columns: all modes, governor zoom, surge zoom."""
    fig, axes = figure(len(models), 3, figsize=(12, 2.6 * len(models) + 0.6), squeeze=False)
    vals = [r[colour_key] for r in rows] or [0, 1]
    norm = matplotlib.colors.Normalize(min(vals), max(vals))
    for i, m in enumerate(models):
        r = [x for x in rows if x["model"] == m]
        for j, (zt, lim) in enumerate(EIGEN_ZOOMS):
            ax = axes[i, j]
            sc = ax.scatter([x["real"] for x in r], [x["imag"] for x in r],
                            c=[x[colour_key] for x in r], cmap="viridis", norm=norm, s=12,
                            marker="x")
            ax.axvline(0, color="k", lw=0.5)
            ax.axhline(0, color="k", lw=0.5)
            if lim:
                ax.set_xlim(lim[0], lim[1])
                ax.set_ylim(lim[2], lim[3])
            style_axes(ax, RE_LABEL, IM_LABEL, f"{TURBINE_LABEL[m]}: {zt}", grid_alpha=0.3)
            ax.title.set_fontsize(9)
    cb = fig.colorbar(sc, ax=axes, label=colour_label, shrink=0.5, aspect=30)
    plain_ticks(cb.ax)
    fig.suptitle(title, fontsize=11)
    save(fig, path, dpi=100)


def participation_figure(res, title, path, norm="max"):
    """States x modes (one of each conjugate pair) heat map, like pf_nie/pf_iee."""
    lam = res.eigenvalues
    idx = [i for i in range(len(lam)) if lam[i].imag >= 0]
    pn = res.normalised_participation(norm)[:, idx]
    fig, ax = figure(figsize=(1.6 + 0.75 * len(idx), 1.4 + 0.45 * len(res.state_names)))
    im = ax.imshow(pn, cmap="Blues", vmin=0, vmax=1, aspect="auto")
    labels = []
    for i in idx:
        partner = "-%d" % (i + 2) if lam[i].imag > 0 else ""
        f = abs(lam[i].imag) / (2 * math.pi)
        z = -lam[i].real / abs(lam[i]) if abs(lam[i]) > 0 else float("nan")
        labels.append(f"λ{i + 1}{partner}\n{lam[i].real:.3g}\n{f:.3g} Hz\nζ={z:.2f}")
    ax.set_xticks(range(len(idx)), labels, fontsize=7)
    ax.set_yticks(range(len(res.state_names)), res.state_names, fontsize=8)
    ax.set_xlabel("mode: λ number, Re λ (1/s), frequency (Hz), damping ratio ζ", fontsize=8)
    ax.set_ylabel("state", fontsize=8)
    for a in range(pn.shape[0]):
        for b in range(pn.shape[1]):
            if pn[a, b] >= 0.05:
                ax.text(b, a, f"{pn[a, b]:.2f}", ha="center", va="center", fontsize=6,
                        color="w" if pn[a, b] > 0.6 else "k")
    fig.colorbar(im, ax=ax, label="relative participation |p| / max (–)")
    ax.set_title(title, fontsize=10)
    save(fig, path)


def zoom_h_figure(runs, path, t0=4.0, t1=40.0):
    fig, ax = figure(figsize=(7.5, 3.2))
    for m, run in runs.items():
        sel = (run.time >= t0) & (run.time <= t1)
        ax.plot(run.time[sel], run.values["h"][sel], label=TURBINE_LABEL[m], **STYLE[m])
    style_axes(ax, "time (s)", "head at the turbine h (pu)")
    legend_right(ax, fontsize=8)
    ax.set_title("S2: head at the turbine, first seconds after the step", fontsize=10)
    save(fig, path)
