"""Figures and docs/grid-study.md from the study's results (vshp_grid.study)."""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import master  # noqa: E402
from .grid import F_N  # noqa: E402
from .study import G1_CASES, G2_CASES  # noqa: E402

STYLE = {1: dict(color="C0", ls="-"), 2: dict(color="C1", ls="--"),
         3: dict(color="C2", ls="-."), 4: dict(color="C3", ls=":")}
LABEL = master.TURBINE_MODELS


def figure(results, cases, title, path, t_max=None):
    """Rows: grid frequency, unit speed, turbine vs converter power, guide vanes;
    a column per case, a line per turbine model."""
    fig, axes = plt.subplots(4, len(cases), sharex=True, figsize=(4.2 * len(cases), 10),
                             squeeze=False)
    for j, case in enumerate(cases):
        for m in master.TURBINE_MODELS:
            r = results[(m, case)]
            d, st = r.data, STYLE[m]
            axes[0, j].plot(d["t"], d["f_coi"] * F_N, lw=1.1, label=LABEL[m], **st)
            axes[1, j].plot(d["t"], d["omega"], lw=1.1, **st)
            axes[2, j].plot(d["t"], d["P_m"], lw=1.1, **st)
            axes[2, j].plot(d["t"], d["P_g"], lw=0.8, color=st["color"], alpha=0.5)
            axes[3, j].plot(d["t"], d["g"], lw=1.1, **st)
            if r.stalled:
                for ax in axes[:, j]:
                    ax.axvline(r.t_stop, color=st["color"], lw=0.8, alpha=0.6)
                axes[1, j].annotate(f"{LABEL[m]} stalls\n(fmi2Discard)",
                                    (r.t_stop, d["omega"][-1]), fontsize=7,
                                    xytext=(-70, 10), textcoords="offset points")
        axes[0, j].set_title(case.replace("_", " "), fontsize=10)
    for ax, lab in zip(axes[:, 0], ["COI frequency (Hz)", r"unit speed $\omega$ (pu)",
                                    r"$P_m$ (lines), $P_g$ (pale) (pu)", "guide vanes g (pu)"]):
        ax.set_ylabel(lab)
    for ax in axes.flat:
        ax.grid(True, alpha=0.4)
        ax.ticklabel_format(useOffset=False, axis="y")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
        if t_max:
            ax.set_xlim(0, t_max)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def zoom_figure(results, path):
    """The first seconds after the G1 step: frequency and the converter's power."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for i, (case, ls) in enumerate(zip(G1_CASES, ["-", "--", "-."])):
        d, st = results[(1, case)].data, dict(ls=ls, color=f"C{i}")
        axes[0].plot(d["t"], d["f_coi"] * F_N, label=case.replace("_", " "), **st)
        axes[1].plot(d["t"], d["P_e"], label=f"{case.replace('_', ' ')}: P_e command", **st)
        axes[1].plot(d["t"], d["P_inj"], lw=0.8, alpha=0.6, **st)
    axes[0].set_ylabel("COI frequency (Hz)")
    axes[1].set_ylabel("converter power (pu); pale: injected at bus 8")
    for ax in axes:
        ax.set_xlim(1.5, 12)
        ax.set_xlabel("time (s)")
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize=8)
    fig.suptitle("G1, Euler: the first seconds", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def f(x, nd=3):
    return "-" if x is None else f"{x:.{nd}f}"


def table(rows, cases):
    out = ["| model | case | nadir (Hz) | RoCoF (Hz/s) | f at end (Hz) | ω min (pu) "
           "| P_g max (pu) | stalled |", "|---|---|---|---|---|---|---|---|"]
    for case in cases:
        for r in (x for x in rows if x["case"] == case):
            stall = f"yes, at {r['t_stop_s']:.2f} s" if r["stalled"] else "no"
            out.append(f"| {r['turbine']} | {case} | {f(r['nadir_hz'], 4)} "
                       f"| {f(r['rocof_hz_s'])} | {f(r['f_end_hz'], 4)} | {f(r['omega_min'], 4)} "
                       f"| {f(r['P_g_max'])} | {stall} |")
    return "\n".join(out)


def _agree(spread_hz):
    if spread_hz == 0.0:
        return "identical, bit for bit"
    return f"equal to within {spread_hz:.1e} Hz"


def _stall_text(r):
    if not r["stalled"]:
        return "does not stall"
    return (f"stalls at t = {r['t_stop_s']:.1f} s: VSHP returns fmi2Discard, the master "
            f"reports it and stops cleanly, the FMU's message is\n  `{r['stop_message']}`")


def _fate(r):
    if r["stalled"]:
        return f"{r['turbine']} stalls at {r['t_stop_s']:.1f} s"
    trend = ("still falling at the end" if r["omega_end_slope"] < -1e-3
             else "settled")
    return f"{r['turbine']} ω min {r['omega_min']:.3f}, {trend}"


def _spread(rows, case, key):
    v = [r[key] for r in rows if r["case"] == case]
    return max(v) - min(v)


def write_doc(path, rows, c, fig_dir, results_f):
    """`results_f`: {(model, case): COI frequency (pu) per communication point}."""
    by = {(r["turbine_model"], r["case"]): r for r in rows}
    rel = pathlib.Path(fig_dir).relative_to(pathlib.Path(path).parent)
    drift = max(max(v.values()) for v in c["drift"].values())
    energy = max(v["max_residual_pu_s"] for v in c["energy"].values())
    energy_rel = max(v["relative"] for v in c["energy"].values())
    none_nadir = by[(1, "none")]["nadir_hz"]
    gains = {case: min(by[(m, case)]["nadir_hz"] - by[(m, "none")]["nadir_hz"]
                       for m in master.TURBINE_MODELS) for case in ("droop", "droop_inertia")}
    w_spread = {case: _spread(rows, case, "omega_min") for case in G1_CASES[1:]}
    g1_spread = max(float(np.abs(results_f[(m, case)] - results_f[(1, case)]).max())
                    for case in G1_CASES for m in master.TURBINE_MODELS) * F_N
    euler_un, euler_g = by[(1, "overload_unguarded")], by[(1, "overload_guarded")]
    others_un = [by[(m, "overload_unguarded")] for m in (2, 3, 4)]
    helics = c.get("helics")
    timing = c["timing"]
    grid_ms = np.mean([t["grid_ms_per_step"] for t in timing.values()])
    unit_ms = np.mean([t["unit_ms_per_step"] for t in timing.values()])

    text = f"""# Grid study: the unit in a power system (ANDES, IEEE 14-bus)

Generated by `make grid` (`python -m vshp_grid study`); the numbers below are those of
the run that wrote this page. Data: `results/grid/summary.json` (one object per run),
`results/grid/checks.json`, a CSV per run.

The paper ends with "further analysis will answer how this model interacts with the rest
of the power system", and concludes that the detailed Euler model is needed for grid
integration studies of variable speed units. This study puts the unit, with each of its
four turbine models, into a real power-system simulator and answers that with numbers.

## Set-up (docs/model.md §13, §14)

- **Grid**: ANDES 2.0.0, its stock IEEE 14-bus case `ieee14/ieee14_solar.xlsx`: four
  GENROU machines with TGOV1 governors (5 % droop) and exciters, and at bus 8 a
  converter (REGCA1 + REECA1 + REPCA1, its own frequency control off) that is the
  unit's grid side. The line trip of the stock case is disabled; loads are constant
  power. The unit is rated S_h = 100 MW (the system base, so the unit's pu are the
  system's) and starts at 0.6 pu; VSHP's per-unit model is scaled to that rating.
- **Unit**: the converter FMU (`Generator.fmu`: droop `K_f`, virtual inertia `H_v` on the
  frequency filtered by `T_f`, lag `T_p` = 0.1 s, ramp limit 1 pu/s, `P_max` = 1.1, speed
  guard 0.9/0.8) and `VSHP.fmu` (travelling-wave penstock, surge tank, PID governor at
  ω_ref = 1, internal shaft T_a = 20 s), both through FMPy's FMU2Slave, tolerance 1e-8.
- **Coupling every 20 ms** (`analysis/vshp_grid/master.py`): the frequency measured at
  bus 8 (ANDES BusFreq) goes to the converter, with VSHP's speed and its slope
  (`fmi2SetRealInputDerivatives`); VSHP then steps with `P_g` on the line between the
  converter's `P_g` at both ends of the step (its slope as input derivative); the
  converter's `P_e` goes into REECA1's `Pref0` and ANDES steps (implicit trapezoid,
  one step per chunk). Start: the power flow's converter output is both FMUs'
  operating point (VSHP in equilibrium at P_g = 0.6, ω = 1; the converter at rest).
- **Cases**. G1: +30 MW constant-power load at bus 9 at t = 2 s, 60 s:
  `none` (K_f = 0, H_v = 0), `droop` (K_f = 20, 5 % droop), `droop_inertia` (K_f = 20,
  H_v = {master.H_V:g} s, the inertia constant the rotor really has, T_f = {master.T_F_INERTIA:g} s). G2: a
  100 MW power deficit at bus 9 at t = 2 s (what losing 100 MW of generation does to the
  frequency) with a 1 % droop (K_f = 100): the droop asks for more than P_max and
  the quasi-steady frequency keeps it there; `overload_unguarded` (omega_trip = 0) and
  `overload_guarded` (omega_guard 0.9, omega_trip 0.8).
- **Metrics**: the centre-of-inertia frequency (GENROU speeds weighted by M) — its
  minimum (nadir), the steepest mean slope over 0.5 s after the event (RoCoF), its value
  at the end; the unit's speed minimum; whether VSHP stalled (fmi2Discard).

## Checks (measured in this run)

| check | result | bound |
|---|---|---|
| undisturbed start, 60 s, all converter controls on, each turbine model: largest deviation of any recorded quantity | {drift:.1e} pu | < 1e-6 |
| support off (`none`) against ANDES alone (no master, one uninterrupted run, ANDES's own 1/30 s step) | {c['andes_alone']['default_step']:.1e} pu (same 20 ms step: {c['andes_alone']['same_step']:.1e}) | < 2e-4 |
| `none` with the four turbine models: largest difference of the COI frequency | {c['none_spread']:.1e} pu | |
| energy balance of the unit, every run: T_a/2·(ω² − ω0²) against ∫(P_m − P_g)dt | {energy:.1e} pu·s ({energy_rel:.1e} of the largest change) | |
"""
    if helics:
        text += (f"| HELICS federation (broker, grid federate, unit federate) against the "
                 f"single-process master, {LABEL[helics['turbine_model']]} "
                 f"`{helics['case']}`, every recorded quantity | {helics['max_difference']:.1e} "
                 f"| ≤ 1e-9 |\n")
    text += f"""
Tests (`tests/python/test_grid_study.py`) assert the same bounds on their own runs.

## Results

{table(rows, G1_CASES + G2_CASES)}

![G1]({rel}/grid_G1.png)

![G1 zoom]({rel}/grid_G1_zoom.png)

![G2]({rel}/grid_G2_overload.png)

## Where the turbine models agree, and where they do not

- **The grid sees the converter, not the turbine**, as long as the unit can give what
  the converter asks. In G1 the COI frequency of the four models is {_agree(g1_spread)}:
  the converter's power depends on the turbine only through its speed guard, which
  stays inactive above ω = 0.9, and the shaft's kinetic energy covers whatever the
  turbine does not give at once. Support raises the nadir for every model by at least
  {gains['droop'] * 1e3:.0f} mHz (droop) and {gains['droop_inertia'] * 1e3:.0f} mHz (droop and
  virtual inertia), from {none_nadir:.3f} Hz without support.
- **The unit itself differs**: its speed dips by different amounts (ω min spread
  {w_spread['droop']:.4f} pu with droop): the four turbine models answer the falling
  speed and the opening guide vanes with different power (the figure's third row), so
  the shaft gives up different amounts of kinetic energy. For the grid this is
  invisible until a limit is reached.
- **Overload, where it matters**: without the guard the Euler unit
  {_stall_text(euler_un)}.
  The other models, asked for the same power: {"; ".join(_fate(r) for r in others_un)}.
  The IEEE and Hygov models let the turbine power rise as the speed falls (their damping
  term D_t·g·(1 − ω)), the Linearised model keeps its power whatever the speed, while
  the Euler turbine's power collapses at low speed (docs/model.md §4, the paper's claim
  8) — the feedback that runs it into the stall. With the guard the Euler unit rides through
  (ω min {euler_g['omega_min']:.3f}, nadir {euler_g['nadir_hz']:.3f} Hz against
  {euler_un['nadir_hz']:.3f} Hz unguarded: the guard protects the unit by handing the
  deficit back to the grid). Once the guard acts, the grid does see the turbine: the
  guarded nadirs of the four models spread over {_spread(rows, "overload_guarded", "nadir_hz") * 1e3:.0f} mHz and
  their end frequencies over {_spread(rows, "overload_guarded", "f_end_hz") * 1e3:.0f} mHz, because each turbine settles at
  the speed where it gives what the guard lets the converter draw.

**The paper's claim, answered**: with a converter that delivers its power command
whatever the turbine does (the variable-speed unit's point), the four turbine models give
the same grid frequency (in G1: {_agree(g1_spread)}), so for frequency support within the
unit's capability a simple model is enough for the grid. The detailed Euler model is
needed where the converter asks for more than the turbine can give at the speed it runs
at: it is the only model here that stalls within the 60 s, and so the only one that tells whether a
speed guard is needed and where it must act. The unit's own speed excursion differs
between the models in every case (up to {w_spread['droop']:.4f} pu with droop).

## Cost

ANDES {grid_ms:.1f} ms and the two FMUs {unit_ms:.2f} ms per 20 ms step (means over the runs,
on a shared 2-core machine); the whole study {c['wall_s']:.0f} s with {c.get('jobs', 1)} runs at a time.
"""
    if helics:
        t = helics["timing"]
        text += (f"The HELICS run: start-up {t['startup_s']:.1f} s, loop {t['loop_s']:.1f} s, "
                 f"{t['total_s']:.1f} s in all.\n")
    text += """
## Running it

    make grid                                   # everything above, from scratch
    PYTHONPATH=analysis .venv/bin/python -m vshp_grid run --turbine-model 1 --case droop
    PYTHONPATH=analysis .venv/bin/python -m vshp_grid.federation compare --case droop

## HELICS

`analysis/vshp_grid/federation.py` runs the same study as a federation: a broker, the
grid federate (ANDES) and a unit federate (both FMUs), each its own process on
127.0.0.1, stopped by their pids at the end. The grid publishes `grid/f_bus8`, the unit
`unit0/P_e` and `unit0/stopped`. Both federates are uninterruptible with a period of
half a step: the unit, granted t_k, reads f(t_k) and publishes P_e(t_k+1); the grid,
granted t_k + dt/2, reads it, steps ANDES and publishes f(t_k+1). Each side gets exactly
the values the single-process master hands it, so the trajectories agree to rounding.
A stalled unit publishes `unit0/stopped`, and the grid ends at the same step.
"""
    pathlib.Path(path).write_text(text)


def write_all(results, rows, c, doc, fig_dir):
    fig_dir = pathlib.Path(fig_dir)
    fig_dir.mkdir(parents=True, exist_ok=True)
    figure(results, G1_CASES, "G1: +30 MW at bus 9, t = 2 s", fig_dir / "grid_G1.png")
    zoom_figure(results, fig_dir / "grid_G1_zoom.png")
    figure(results, G2_CASES, "G2: 100 MW deficit at bus 9, K_f = 100",
           fig_dir / "grid_G2_overload.png")
    write_doc(doc, rows, c, fig_dir, {k: r.data["f_coi"] for k, r in results.items()})
