//! Criterion benchmarks of the plant's numerics, without FMI:
//! one right-hand-side evaluation, one internal RK4 step and one adaptive
//! (Dormand-Prince 5(4)) step for every turbine model x penstock, each taken
//! mid-transient in scenario S2, and the same versus the lumped tanh order.
//!
//! An "internal step" is what the integrator does per accepted step inside
//! fmi2DoStep: its stages, the FSAL/dense-output evaluation and the plant's
//! `accept` (speed-band check and, for the travelling wave, four history
//! samples). It is measured over 1 s of S2 (200 steps at 5 ms) and divided
//! by the number of accepted steps, so the one extra RHS evaluation at the
//! start of each `advance` call is amortised to 0.5 %.
//!
//! Run: `cargo bench --bench plant` (or `make bench`).

mod common;

use std::hint::black_box;
use std::time::{Duration, Instant};

use common::*;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use numerics::dopri5::Dopri5;
use numerics::rk4::Rk4;
use numerics::{Integrator, OdeSystem, Outcome};
use vshp::plant::{PenstockModel, Simulator, SolverChoice, TurbineModel};

/// Mid-transient instant of S2 at which the step benchmarks start.
const T_BENCH: f64 = 8.0;
/// Span integrated per timed `advance` call.
const SPAN: f64 = 1.0;

/// Time per accepted internal step: `advance` over SPAN from the same
/// mid-transient state, repeated until `iters` steps were taken.
fn per_step<I: Integrator>(base: &Simulator, make: impl Fn(usize) -> I, iters: u64) -> Duration {
    let (mut done, mut total) = (0u64, Duration::ZERO);
    while done < iters {
        let mut sys = Counted::new(base.ode.clone());
        let mut x = base.states().to_vec();
        let mut ig = make(x.len());
        let t0 = base.time();
        let start = Instant::now();
        let outcome = ig.advance(&mut sys, t0, black_box(&mut x), t0 + SPAN);
        total += start.elapsed();
        assert_eq!(outcome, Outcome::Reached);
        black_box(&x);
        done += sys.steps;
    }
    total.mul_f64(iters as f64 / done as f64)
}

fn rk4(n: usize) -> Rk4 {
    Rk4::new(n, MAX_STEP)
}

fn dopri(n: usize) -> Dopri5 {
    Dopri5::new(n, TOL, TOL, MAX_STEP)
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1000))
        .sample_size(30)
}

fn models(c: &mut Criterion) {
    for (turbine, tname) in TURBINES {
        for (penstock, pname) in PENSTOCKS {
            let id = format!("{tname}/{pname}");
            let adaptive = structure(turbine, penstock, SolverChoice::Adaptive { tol: TOL });
            let base = s2_at(adaptive, T_BENCH);
            let (t, x) = (base.time(), base.states().to_vec());
            let mut dx = vec![0.0; x.len()];
            c.benchmark_group("rhs")
                .bench_function(BenchmarkId::from_parameter(&id), |b| {
                    b.iter(|| {
                        base.ode
                            .rhs(black_box(t), black_box(&x), black_box(&mut dx))
                    })
                });
            let rk4_base = s2_at(structure(turbine, penstock, SolverChoice::Rk4), T_BENCH);
            c.benchmark_group("rk4_step")
                .bench_function(BenchmarkId::from_parameter(&id), |b| {
                    b.iter_custom(|iters| per_step(&rk4_base, rk4, iters))
                });
            c.benchmark_group("adaptive_step")
                .bench_function(BenchmarkId::from_parameter(&id), |b| {
                    b.iter_custom(|iters| per_step(&base, dopri, iters))
                });
        }
    }
}

fn tanh_order(c: &mut Criterion) {
    for turbine in [TurbineModel::Euler, TurbineModel::Ieee] {
        let tname = if turbine == TurbineModel::Euler {
            "euler"
        } else {
            "ieee"
        };
        for n in 1..=vshp::plant::TANH_ORDER_MAX {
            let penstock = PenstockModel::LumpedTanh(n);
            let id = format!("{tname}/{n}");
            let base = s2_at(
                structure(turbine, penstock, SolverChoice::Adaptive { tol: TOL }),
                T_BENCH,
            );
            let (t, x) = (base.time(), base.states().to_vec());
            let mut dx = vec![0.0; x.len()];
            c.benchmark_group("tanh_rhs")
                .bench_function(BenchmarkId::from_parameter(&id), |b| {
                    b.iter(|| {
                        base.ode
                            .rhs(black_box(t), black_box(&x), black_box(&mut dx))
                    })
                });
            c.benchmark_group("tanh_adaptive_step")
                .bench_function(BenchmarkId::from_parameter(&id), |b| {
                    b.iter_custom(|iters| per_step(&base, dopri, iters))
                });
        }
    }
}

criterion_group! {
    name = benches;
    config = config();
    targets = models, tanh_order
}
criterion_main!(benches);
