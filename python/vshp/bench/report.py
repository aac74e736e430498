"""Side by side, in one run (docs/performance.md): scipy solve_ivp vs the FMU through the
Rust host, FMPy vs the Rust host, the FLOP count of one RHS evaluation vs its
measured cost, with the targets. Reads target/criterion (cargo bench --bench
plant) and target/bench/rust_host.json (cargo bench --bench fmu_host), runs
vshp.bench.scipy_ref and vshp.bench.fmpy_host itself, prints the report
and writes it as Markdown.

    vshp bench --fmu target/fmu/VSHP.fmu --out target/bench/report.md
"""
import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np

from .. import fmu_path, work_dir
from . import fmpy_host as bench_fmpy
from . import scipy_ref as bench_scipy
from . import steps as bench_steps

TARGET = work_dir()

# FLOPs of one RHS evaluation, Euler + travelling wave + governor, counted in
# src/plant (system.rs evaluate, with dx): + - * / sqrt each 1; abs, min,
# max, clamp and compares 0. See docs/performance.md for the breakdown.
FLOPS = {
    # d 6, prefix 5, weights 12, suffix 6, sums 24; the weights'
    # denominators are cached per sample (DelayLine::push), not per read.
    "delayed W+/W- (quintic Lagrange on 6 nodes, 2 values)": 53,
    "inputs_at (ramped inputs)": 7,
    "kappa, q, centrifugal head": 5,
    "upper end: inflow_from_wave + junction head": 16,
    "lower end: hh, W-, h, W+": 9,
    "orifice flow rate dq_t/dt, h_t": 9,
    "Euler power P_m, eta_h": 20,
    "shaft domega/dt": 3,
    "governor": 8,
    "tunnel and surge tank": 7,
}
DIVS_SQRTS = 10 + 2
CLOCK_GHZ = 2.6  # BogoMIPS/2 of this machine's Xeon (no turbo information in a VM)


def criterion(group, bench):
    p = TARGET / "criterion" / group / bench.replace("/", "_") / "new/estimates.json"
    if not p.exists():
        return None
    return json.loads(p.read_text())["median"]["point_estimate"]


def verdict(ok):
    return "MET" if ok else "MISSED"


def baseline(out, rust, fmu, base):
    """S2 (Euler + travelling wave, defaults, 10 ms communication steps)
    with this FMU and a baseline: internal steps, and the time through the
    dlopen Rust host (median of alternating runs, cargo bench --bench fmu_host)."""
    b = rust.get("baseline")
    if b is None or Path(b["fmu"]).resolve() != Path(base).resolve():
        sys.exit(f"target/bench/rust_host.json has no timing of {base}: run "
                 f"VSHP_BASELINE_FMU={base} cargo bench --bench fmu_host (make bench BASELINE={base})")
    steps = {k: bench_steps.s2_steps(f) for k, f in (("now", fmu), ("before", base))}
    wall = {"now": b["current_s2_wall_s"], "before": b["s2_wall_s"]}
    out(f"\n## S2 before and after: baseline {base} vs {fmu}")
    out("Euler + travelling wave, defaults, 300 s in 10 ms communication steps, through the dlopen Rust host.")
    out("| | internal steps | S2 time | per simulated second |")
    out("|---|---|---|---|")
    for k, name in (("before", "baseline"), ("now", "this FMU")):
        out(f"| {name} | {steps[k]} | {wall[k] * 1e3:.1f} ms | {wall[k] / 300.0 * 1e3:.3f} ms |")
    out(f"| ratio baseline / this | {steps['before'] / steps['now']:.2f}x | {wall['before'] / wall['now']:.2f}x | "
        f"{wall['before'] / wall['now']:.2f}x |")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="vshp bench", description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=None, help="default: vshp.fmu_path(\"VSHP\")")
    ap.add_argument("--out", default=str(TARGET / "bench/report.md"))
    ap.add_argument("--baseline", help="an earlier VSHP.fmu: S2 steps and time side by side "
                    "(its time comes from `VSHP_BASELINE_FMU=... cargo bench --bench fmu_host`)")
    a = ap.parse_args(argv)
    a.fmu = a.fmu or str(fmu_path("VSHP"))
    rust = json.loads((TARGET / "bench/rust_host.json").read_text())
    dostep = {(d["config"], d["host"]): d for d in rust["dostep"]}
    ew = dostep[("euler/wave/adaptive", "dlopen")]
    lines = []
    out = lines.append
    out(f"load average at report time: {os.getloadavg()[0]:.2f} (2 cores)")

    if a.baseline:
        baseline(out, rust, a.fmu, a.baseline)

    # scipy vs Rust
    sp = bench_scipy.run_s2()
    rust_wall = ew["s2_wall_s"]
    ratio = sp["wall_s"] / rust_wall
    out("\n## scipy solve_ivp (RK45, rtol = atol = 1e-6, max_step 5 ms) vs the FMU through the Rust host, S2 Euler + travelling wave")
    out(f"- scipy: {sp['wall_s']:.2f} s wall, {sp['steps']} steps, {sp['nfev']} RHS calls "
        f"({sp['wall_s'] / sp['nfev'] * 1e6:.1f} us per call incl. the solver)")
    out(f"- FMU via Rust host (dlopen, 30000 fmi2DoStep of 10 ms + GetReal): {rust_wall * 1e3:.1f} ms")
    out(f"- ratio: **{ratio:.0f}x** faster")
    out(f"- agreement: final omega scipy {sp['final'][0]:.10f}, g {sp['final'][2]:.8f}")

    # FMPy vs Rust host
    w_sim, res = bench_fmpy.simulate(a.fmu)
    w_loop, o, bare = bench_fmpy.slave_loop(a.fmu)
    n = bench_fmpy.STEPS
    rust_step = ew["step_get_us"]
    out("\n## The host's share: FMPy vs the thin Rust host, same FMU binary, S2 Euler + travelling wave")
    out("| host | S2 wall | per step | host share |")
    out("|---|---|---|---|")
    out(f"| Rust host (dlopen), DoStep + GetReal | {rust_wall * 1e3:.1f} ms | {rust_step:.2f} us | (baseline) |")
    out(f"| FMPy FMU2Slave loop, doStep + getReal | {w_loop * 1e3:.0f} ms | {w_loop / n * 1e6:.2f} us | "
        f"{(1 - rust_wall / w_loop) * 100:.0f} % |")
    out(f"| FMPy simulate_fmu (input table, recording) | {w_sim * 1e3:.0f} ms | {w_sim / n * 1e6:.2f} us | "
        f"{(1 - rust_wall / w_sim) * 100:.0f} % |")
    out(f"- FMPy bare doStep (transient 0..65 s): {bare * 1e6:.2f} us vs Rust host fmi2DoStep "
        f"{ew['dostep_transient_mean_us']:.2f} us (5..65 s)")
    out(f"- FMPy simulate_fmu final P_m {res['P_m'][-1]:.7f}, loop final {o}")

    # FLOP count
    rhs_ns = criterion("rhs", "euler/wave")
    total = sum(FLOPS.values())
    out("\n## Arithmetic limit of one RHS evaluation (Euler + travelling wave + governor)")
    for k, v in FLOPS.items():
        out(f"- {k}: {v}")
    out(f"- total {total} FLOPs, of which {DIVS_SQRTS} divisions/square roots")
    limit_ns = total / 2 / CLOCK_GHZ  # 2 scalar FP operations per cycle
    if rhs_ns:
        out(f"- measured: {rhs_ns:.1f} ns per RHS = {rhs_ns * CLOCK_GHZ:.0f} cycles at {CLOCK_GHZ} GHz = "
            f"{total / rhs_ns:.2f} GFLOP/s; limit at 2 FLOP/cycle {limit_ns:.1f} ns -> "
            f"**{rhs_ns / limit_ns:.1f}x** from the arithmetic limit")

    # Targets
    rk4 = criterion("rk4_step", "euler/wave")
    sc = {(s["instances"], s["threads"]): s for s in rust["scaling"]}
    big = sc.get((1000, 2)) or sc.get((1000, 1))
    out("\n## Targets")
    out("| target | measured | verdict |")
    out("|---|---|---|")
    if rk4:
        out(f"| internal RK4 step, Euler + travelling wave + governor <= 300 ns | {rk4:.0f} ns | {verdict(rk4 <= 300)} |")
    out(f"| fmi2DoStep(10 ms) during S2 <= 2 us through a Rust host | {ew['dostep_transient_mean_us']:.2f} us mean "
        f"(p50 {ew['dostep_p50_us']:.2f}, p99 {ew['dostep_p99_us']:.2f}) 5..65 s; "
        f"{ew['step_get_us']:.2f} us over 300 s | {verdict(ew['dostep_transient_mean_us'] <= 2.0)} |")
    out(f"| >= 1000x faster than scipy | {ratio:.0f}x | {verdict(ratio >= 1000)} |")
    if big:
        out(f"| 1000 plants x 300 s of S2 faster than real time (2 cores) | {big['wall_s']:.1f} s for 300 s "
            f"({big['realtime_factor']:.1f}x real time, {big['threads']} threads) | {verdict(big['wall_s'] < 300)} |")
    text = "\n".join(lines)
    print(text)
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(text + "\n")
    print(f"\nwritten {a.out}")


if __name__ == "__main__":
    main()
