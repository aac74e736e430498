//! The FMU through a thin Rust host (scenario S2 of docs/model.md §11:
//! P_g 0.9 -> 0.3 at t = 5 s, omega_ref = 1, 300 s, 10 ms communication
//! steps): cost of fmi2DoStep, real-time factor, scaling with the number of
//! instances and threads, and with the lumped tanh order.
//!
//! Two hosts: `dlopen` loads binaries/linux64/VSHP.so out of
//! target/fmu/VSHP.fmu (what any FMI importer does); `rlib` calls the same
//! exported C functions (`vshp::exports`) linked into this binary. Results go to stdout and to
//! target/bench/rust_host.json (read by `vshp bench`, python/vshp/bench/report.py).
//!
//! Run: `cargo bench --bench fmu_host` (after `cargo build --release`, which
//! packages the FMU), or `make bench`. VSHP_BENCH_QUICK=1 shortens it.
//! VSHP_BASELINE_FMU=path/to/VSHP.fmu also times S2 (Euler + travelling
//! wave, defaults) with that FMU through the same dlopen host, alternating
//! runs with this one, so that a change is measured in one run.

mod common;

use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

use common::host::{rlib_guid, unpack_fmu, Api, Config, Plant, STEPS, STEP_AT};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

/// Wall time of one whole S2 run (300 s, set/get at every step), s.
fn s2_wall(api: Api, guid: &str, cfg: Config) -> f64 {
    let mut plant = Plant::new(api, guid, cfg);
    let start = Instant::now();
    for k in 0..STEPS {
        plant.step(k);
    }
    let wall = start.elapsed().as_secs_f64();
    let o = plant.outputs();
    assert!(
        (o[1] - 0.3).abs() < 1e-3,
        "{}: P_m = {} at 300 s",
        cfg.name(),
        o[1]
    );
    wall
}

/// Cost of `Instant::now()` twice, to subtract from per-step timings (ns).
fn timer_overhead() -> f64 {
    let n = 100_000;
    let start = Instant::now();
    let mut sink = Duration::ZERO;
    for _ in 0..n {
        let a = Instant::now();
        sink += a.elapsed();
    }
    std::hint::black_box(sink);
    start.elapsed().as_nanos() as f64 / n as f64
}

struct StepStats {
    mean_ns: f64,
    p50_ns: f64,
    p99_ns: f64,
    max_ns: f64,
}

/// Per-call cost of fmi2DoStep (alone) over the transient 5..65 s of S2.
fn dostep_transient(api: Api, guid: &str, cfg: Config, overhead: f64) -> StepStats {
    let (lo, hi) = (STEP_AT, STEP_AT + 6000);
    let mut d = Vec::with_capacity(hi - lo);
    let mut plant = Plant::new(api, guid, cfg);
    for k in 0..hi {
        if k < lo {
            plant.do_step_only(k);
            continue;
        }
        let start = Instant::now();
        let s = plant.do_step_only(k);
        let ns = start.elapsed().as_nanos() as f64;
        assert_eq!(s, 0);
        d.push((ns - overhead).max(0.0));
    }
    let mean_ns = d.iter().sum::<f64>() / d.len() as f64;
    d.sort_by(f64::total_cmp);
    StepStats {
        mean_ns,
        p50_ns: percentile(&d, 0.5),
        p99_ns: percentile(&d, 0.99),
        max_ns: *d.last().unwrap(),
    }
}

/// `n` plants stepping S2 in lockstep on `threads` threads; wall time, s.
fn scaling(api: Api, guid: &str, n: usize, threads: usize) -> f64 {
    let per = |i: usize| n / threads + usize::from(i < n % threads);
    let barrier = std::sync::Barrier::new(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|i| {
                let barrier = &barrier;
                s.spawn(move || {
                    let mut plants: Vec<Plant> = (0..per(i))
                        .map(|_| Plant::new(api, guid, Config::EULER_WAVE))
                        .collect();
                    barrier.wait();
                    let start = Instant::now();
                    for k in 0..STEPS {
                        for p in plants.iter_mut() {
                            p.step(k);
                        }
                    }
                    let wall = start.elapsed();
                    for p in &plants {
                        assert!((p.outputs()[1] - 0.3).abs() < 1e-3);
                    }
                    wall
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap())
            .max()
            .unwrap()
            .as_secs_f64()
    })
}

fn main() {
    let quick = std::env::var_os("VSHP_BENCH_QUICK").is_some();
    let reps = if quick { 1 } else { 5 };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let fmu = root.join("target/fmu/VSHP.fmu");
    let (so, fmu_guid) = unpack_fmu(&fmu, "current");
    let hosts = [
        ("dlopen", Api::dlopen(&so), fmu_guid.clone()),
        ("rlib", Api::rlib(), rlib_guid()),
    ];
    let overhead = timer_overhead();
    let mut json = String::from("{\n");
    println!("fmu_host: S2 (P_g 0.9 -> 0.3 at 5 s, 300 s, 10 ms steps); timer overhead {overhead:.0} ns subtracted");

    // 1. fmi2DoStep and the real-time factor, per model.
    let configs = [
        Config::EULER_WAVE,
        Config {
            turbine: 2,
            ..Config::EULER_WAVE
        },
        Config {
            turbine: 3,
            ..Config::EULER_WAVE
        },
        Config {
            turbine: 4,
            ..Config::EULER_WAVE
        },
        Config {
            penstock: 1,
            ..Config::EULER_WAVE
        },
        Config {
            penstock: 3,
            ..Config::EULER_WAVE
        },
        Config {
            solver: 2,
            ..Config::EULER_WAVE
        },
    ];
    println!(
        "\n{:<28} {:>7} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "model/penstock/solver", "host", "S2 wall", "RTF", "step+get", "DoStep", "p50", "p99"
    );
    json.push_str("  \"dostep\": [\n");
    let mut first = true;
    for cfg in configs {
        for (hname, api, guid) in &hosts {
            let mut walls: Vec<f64> = (0..reps).map(|_| s2_wall(*api, guid, cfg)).collect();
            let wall = median(&mut walls);
            let st = dostep_transient(*api, guid, cfg, overhead);
            println!(
                "{:<28} {:>7} {:>8.1}ms {:>9.0}x {:>8.2}us {:>8.2}us {:>8.2}us {:>8.2}us",
                cfg.name(),
                hname,
                wall * 1e3,
                300.0 / wall,
                wall / STEPS as f64 * 1e6,
                st.mean_ns * 1e-3,
                st.p50_ns * 1e-3,
                st.p99_ns * 1e-3
            );
            let _ = write!(
                json,
                "{}    {{\"config\": \"{}\", \"host\": \"{hname}\", \"s2_wall_s\": {wall:.6}, \"rtf\": {:.1}, \
                 \"step_get_us\": {:.4}, \"dostep_transient_mean_us\": {:.4}, \"dostep_p50_us\": {:.4}, \
                 \"dostep_p99_us\": {:.4}, \"dostep_max_us\": {:.4}}}",
                if first { "" } else { ",\n" },
                cfg.name(),
                300.0 / wall,
                wall / STEPS as f64 * 1e6,
                st.mean_ns * 1e-3,
                st.p50_ns * 1e-3,
                st.p99_ns * 1e-3,
                st.max_ns * 1e-3
            );
            first = false;
        }
    }
    json.push_str("\n  ],\n");

    // 2. Lumped tanh order.
    println!(
        "\n{:<28} {:>10} {:>10} {:>10}",
        "lumped tanh order", "S2 wall", "RTF", "step+get"
    );
    json.push_str("  \"tanh_order\": [\n");
    let mut first = true;
    for turbine in [1, 2] {
        for n in 1..=vshp::plant::TANH_ORDER_MAX as i32 {
            let cfg = Config {
                turbine,
                penstock: 3,
                tanh_order: n,
                solver: 1,
            };
            let (_, api, guid) = &hosts[1];
            let mut walls: Vec<f64> = (0..reps.min(3)).map(|_| s2_wall(*api, guid, cfg)).collect();
            let wall = median(&mut walls);
            println!(
                "{:<28} {:>8.1}ms {:>9.0}x {:>8.2}us",
                cfg.name(),
                wall * 1e3,
                300.0 / wall,
                wall / STEPS as f64 * 1e6
            );
            let _ = write!(
                json,
                "{}    {{\"config\": \"{}\", \"turbine\": {turbine}, \"order\": {n}, \"states\": {}, \"s2_wall_s\": {wall:.6}, \"step_get_us\": {:.4}}}",
                if first { "" } else { ",\n" },
                cfg.name(),
                7 + 2 * n + 2,
                wall / STEPS as f64 * 1e6
            );
            first = false;
        }
    }
    json.push_str("\n  ],\n");

    // 3. Instances x threads.
    println!(
        "\n{:>9} {:>8} {:>10} {:>14} {:>12} {:>10}",
        "instances", "threads", "wall", "plant-steps/s", "ns/plant-step", "x realtime"
    );
    json.push_str("  \"scaling\": [\n");
    let mut first = true;
    let sizes: &[usize] = if quick {
        &[1, 10, 100]
    } else {
        &[1, 10, 100, 1000]
    };
    for &n in sizes {
        for threads in [1, 2] {
            let (_, api, guid) = &hosts[1];
            let r = if n <= 10 { reps } else { 1 };
            let mut walls: Vec<f64> = (0..r).map(|_| scaling(*api, guid, n, threads)).collect();
            let wall = median(&mut walls);
            let plant_steps = (n * STEPS) as f64;
            println!(
                "{n:>9} {threads:>8} {:>9.2}s {:>14.0} {:>12.0} {:>10.1}",
                wall,
                plant_steps / wall,
                wall / plant_steps * 1e9,
                300.0 / wall
            );
            let _ = write!(
                json,
                "{}    {{\"instances\": {n}, \"threads\": {threads}, \"wall_s\": {wall:.4}, \"ns_per_plant_step\": {:.1}, \"realtime_factor\": {:.3}}}",
                if first { "" } else { ",\n" },
                wall / plant_steps * 1e9,
                300.0 / wall
            );
            first = false;
        }
    }
    json.push_str("\n  ],\n");

    // 4. Against a baseline FMU, if given.
    if let Some(base) = std::env::var_os("VSHP_BASELINE_FMU").filter(|b| !b.is_empty()) {
        let (base_so, base_guid) = unpack_fmu(Path::new(&base), "baseline");
        let base_api = Api::dlopen(&base_so);
        let (_, api, guid) = &hosts[0];
        let (mut now, mut before) = (Vec::new(), Vec::new());
        for _ in 0..reps.max(5) {
            now.push(s2_wall(*api, guid, Config::EULER_WAVE));
            before.push(s2_wall(base_api, &base_guid, Config::EULER_WAVE));
        }
        let (now, before) = (median(&mut now), median(&mut before));
        println!(
            "\nS2 euler/wave/adaptive, dlopen: this FMU {:.1} ms, baseline {} {:.1} ms: {:.2}x less time",
            now * 1e3,
            Path::new(&base).display(),
            before * 1e3,
            before / now
        );
        let _ = writeln!(
            json,
            "  \"baseline\": {{\"fmu\": {:?}, \"s2_wall_s\": {before:.6}, \"current_s2_wall_s\": {now:.6}}},",
            Path::new(&base).display().to_string()
        );
        let _ = std::fs::remove_file(&base_so);
    }
    let _ = writeln!(json, "  \"timer_overhead_ns\": {overhead:.1}\n}}");
    let out = root.join("target/bench/rust_host.json");
    std::fs::write(&out, json).expect("write rust_host.json");
    let _ = std::fs::remove_file(&so);
    println!("\nwritten {}", out.display());
}
