//! Whole-plant checks without FMI: equilibrium, flat start, transients.
#![allow(non_snake_case)]

use super::system::{self, G};
use super::*;
use crate::numerics::OdeSystem;

const TURBINES: [TurbineModel; 4] = [
    TurbineModel::Euler,
    TurbineModel::Ieee,
    TurbineModel::Hygov,
    TurbineModel::Linearised,
];

/// Every model and penstock with both integrators. RK4 runs at 2 ms: at 5 ms
/// the fastest lumped tanh mode of order 8 with the IEEE turbine (|lambda|
/// about 590 1/s) lies outside RK4's stability region.
fn structures() -> Vec<Structure> {
    let mut out = Vec::new();
    for turbine in TURBINES {
        for penstock in [
            PenstockModel::Rigid,
            PenstockModel::TravellingWave,
            PenstockModel::LumpedTanh(1),
            PenstockModel::LumpedTanh(8),
        ] {
            for solver in [SolverChoice::Adaptive { tol: 1e-8 }, SolverChoice::Rk4] {
                out.push(Structure {
                    turbine,
                    penstock,
                    solver,
                    max_step: 0.005,
                    rk4_step: 0.002,
                    ..Structure::default()
                });
            }
        }
    }
    out
}

fn start(s: Structure, P_g: f64, omega_ref: f64) -> Simulator {
    let inputs = Inputs {
        P_g,
        omega_ref,
        omega_shaft: omega_ref,
    };
    Simulator::new(Parameters::default(), s, inputs, 0.0)
        .unwrap_or_else(|e| panic!("{s:?} at P_g = {P_g}, omega_ref = {omega_ref}: {e}"))
}

#[test]
fn equilibrium_has_zero_derivatives_everywhere() {
    for s in structures() {
        for &(P_g, w) in &[
            (0.3, 1.0),
            (0.6, 1.0),
            (0.9, 1.0),
            (0.6, 0.8),
            (0.5, 1.2),
            (0.05, 1.0),
        ] {
            let sim = start(s, P_g, w);
            let mut dx = vec![0.0; sim.ode.dim()];
            sim.ode.rhs(0.0, sim.states(), &mut dx);
            let worst = dx.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            assert!(
                worst < 1e-12,
                "{s:?} P_g {P_g} w {w}: max |dx/dt| = {worst} ({dx:?})"
            );
            let o = sim.outputs();
            assert!(
                (o.P_m - P_g).abs() < 1e-12,
                "{s:?}: P_m = {} for P_g = {P_g}",
                o.P_m
            );
            assert!((o.omega - w).abs() < 1e-15);
        }
    }
}

#[test]
fn infeasible_power_names_the_limit() {
    let s = Structure::default();
    let inputs = Inputs {
        P_g: 1.5,
        omega_ref: 0.8,
        omega_shaft: 0.8,
    };
    let e = Simulator::new(Parameters::default(), s, inputs, 0.0).unwrap_err();
    assert!(
        e.contains("P_g = 1.5") && e.contains("omega = 0.8") && e.contains("largest steady power"),
        "{e}"
    );
}

#[test]
fn flat_start_stays_flat() {
    for s in structures() {
        let mut sim = start(s, 0.6, 1.0);
        let o0 = sim.outputs();
        for k in 1..=600 {
            sim.step_to(k as f64).unwrap();
        }
        let o1 = sim.outputs();
        for (name, a, b) in [
            ("omega", o0.omega, o1.omega),
            ("P_m", o0.P_m, o1.P_m),
            ("q", o0.q, o1.q),
            ("h", o0.h, o1.h),
            ("g", o0.g, o1.g),
            ("x_st", o0.x_st, o1.x_st),
        ] {
            assert!(
                (a - b).abs() <= 1e-9 * a.abs().max(1e-3),
                "{s:?}: {name} moved {a} -> {b}"
            );
        }
    }
}

#[test]
fn paper_steps_run_for_every_model() {
    for s in structures() {
        // S2: P_g 0.9 -> 0.3 and S3: omega_ref 1 -> 0.95 at P_g 0.6.
        for (P0, P1, w0, w1) in [
            (0.9, 0.3, 1.0, 1.0),
            (0.6, 0.6, 1.0, 0.95),
            (0.5, 0.9, 1.0, 1.0),
        ] {
            let mut sim = start(s, P0, w0);
            sim.step_to(5.0).unwrap();
            sim.set_inputs(Inputs {
                P_g: P1,
                omega_ref: w1,
                omega_shaft: w1,
            });
            let mut t = 5.0;
            // Governor modes near 0.02 Hz settle slowly: judge at 600 s.
            while t < 600.0 {
                t += 0.5;
                sim.step_to(t)
                    .unwrap_or_else(|e| panic!("{s:?} {P0}->{P1}: {e:?}"));
                let o = sim.outputs();
                assert!(
                    o.omega.is_finite() && o.P_m.is_finite() && o.h.is_finite(),
                    "{s:?} at {t}"
                );
            }
            let o = sim.outputs();
            assert!(
                (o.P_m - P1).abs() < 1e-3,
                "{s:?}: P_m {} after 600 s, wanted {P1}",
                o.P_m
            );
            assert!(
                (o.omega - w1).abs() < 2e-3,
                "{s:?}: omega {} after 600 s",
                o.omega
            );
        }
    }
}

#[test]
fn full_closure_at_the_rate_limit() {
    for s in structures() {
        // Load rejection to zero drives the vanes shut at g_rate; then a
        // large load drives them fully open.
        let mut sim = start(s, 0.8, 1.0);
        let mut min_g = f64::INFINITY;
        sim.set_inputs(Inputs {
            P_g: -0.05,
            omega_ref: 1.0,
            omega_shaft: 1.0,
        });
        let mut t = 0.0;
        while t < 60.0 {
            t += 0.1;
            if let Err(e) = sim.step_to(t) {
                panic!("{s:?}: closure failed: {e:?}");
            }
            let o = sim.outputs();
            assert!(o.q.is_finite() && o.h.is_finite() && o.P_m.is_finite());
            min_g = min_g.min(sim.states()[G]);
        }
        assert!(
            min_g < 1e-6,
            "{s:?}: vanes did not close fully (min g {min_g})"
        );
        let o = sim.outputs();
        assert!(o.q.abs() < 1e-3, "{s:?}: flow {} with closed vanes", o.q);
    }
}

#[test]
fn full_opening_at_the_rate_limit() {
    for s in structures() {
        // A load just above what the plant gives pulls g to g_max as the
        // speed sags.
        let mut sim = start(s, 0.9, 1.0);
        let P_max = super::equilibrium::steady_point(&sim.ode, 1.0, 1.0).P_m;
        sim.set_inputs(Inputs {
            P_g: P_max + 0.01,
            omega_ref: 1.0,
            omega_shaft: 1.0,
        });
        let mut max_g = 0.0f64;
        let mut t = 0.0;
        while t < 90.0 {
            t += 0.1;
            if sim.step_to(t).is_err() {
                break; // a stall ends the run cleanly; what matters is no NaN
            }
            max_g = max_g.max(sim.states()[G]);
            assert!(sim.outputs().P_m.is_finite());
        }
        assert!(
            max_g > 0.999,
            "{s:?}: vanes did not open fully (max g {max_g})"
        );
    }
}

/// Runs until the plant stops or `t_end`, in 0.1 s steps.
fn run_until_stop(sim: &mut Simulator, t_end: f64) -> Option<StepError> {
    let mut t = sim.time();
    while t < t_end {
        t += 0.1;
        if let Err(e) = sim.step_to(t) {
            return Some(e);
        }
    }
    None
}

#[test]
fn runaway_stall_and_reverse_flow_end_the_step() {
    let euler = Structure::default();
    // Runaway: full load rejection with a narrow speed band.
    let mut p = Parameters {
        omega_max: 1.1,
        ..Parameters::default()
    };
    let inputs = Inputs {
        P_g: 0.9,
        ..Inputs::default()
    };
    let mut sim = Simulator::new(p.clone(), euler, inputs, 0.0).unwrap();
    sim.set_inputs(Inputs { P_g: 0.0, ..inputs });
    let e = run_until_stop(&mut sim, 60.0).expect("overspeed beyond 1.1");
    assert!(
        e.message.contains("runaway") && e.message.contains("omega_max = 1.1"),
        "{}",
        e.message
    );
    assert_eq!(sim.time(), e.t);
    assert!(
        sim.outputs().omega <= 1.1 && sim.outputs().omega > 1.05,
        "state kept at the last good time"
    );

    // Stall: more power drawn than the turbine can give; Euler power falls
    // with speed, so the speed runs down.
    p.omega_max = 2.0;
    let mut sim = Simulator::new(p.clone(), euler, inputs, 0.0).unwrap();
    sim.set_inputs(Inputs { P_g: 1.4, ..inputs });
    let e = run_until_stop(&mut sim, 300.0).expect("stall");
    assert!(
        e.message.contains("stall") && e.message.contains("omega_min = 0.2"),
        "{}",
        e.message
    );
    assert!(sim.outputs().omega >= 0.2);

    // Reverse flow: governor off, the generator motors the runner up until
    // the centrifugal head sigma*(omega^2 - 1) exceeds the available head.
    p.governor.k_p = 0.0;
    p.governor.k_i = 0.0;
    p.governor.k_d = 0.0;
    p.omega_max = 3.0;
    let mut sim = Simulator::new(p, euler, inputs, 0.0).unwrap();
    sim.set_inputs(Inputs {
        P_g: -1.0,
        ..inputs
    });
    let e = run_until_stop(&mut sim, 300.0).expect("reverse flow");
    assert!(e.message.contains("reverse flow"), "{}", e.message);
    assert!(sim.outputs().q_t >= system::Q_T_REVERSE && sim.outputs().omega < 3.0);
}

#[test]
fn rk4_refuses_a_step_it_cannot_keep_stable() {
    // IEEE on lumped tanh of order 8: the fastest mode needs about 4.5 ms.
    let s = Structure {
        turbine: TurbineModel::Ieee,
        penstock: PenstockModel::LumpedTanh(8),
        solver: SolverChoice::Rk4,
        rk4_step: 0.005,
        ..Structure::default()
    };
    let e = Simulator::new(Parameters::default(), s, Inputs::default(), 0.0).unwrap_err();
    assert!(
        e.contains("rk4_step = 0.005") && e.contains("adaptive"),
        "{e}"
    );
    let ok = Structure {
        rk4_step: 0.004,
        ..s
    };
    assert!(Simulator::new(Parameters::default(), ok, Inputs::default(), 0.0).is_ok());
}

#[test]
fn the_work_budget_counts_the_steps_the_solver_takes() {
    // RK4 at 0.1 ms over a 20 s communication step takes 2e5 steps; the
    // budget planned from max_step (10 ms: 2,000 steps, at least 1e5) would
    // stop it, the one planned from rk4_step lets it through.
    let s = Structure {
        turbine: TurbineModel::Euler,
        penstock: PenstockModel::Rigid,
        solver: SolverChoice::Rk4,
        rk4_step: 1e-4,
        ..Structure::default()
    };
    let mut sim = start(s, 0.6, 1.0);
    sim.step_to(20.0)
        .unwrap_or_else(|e| panic!("{}", e.message));
    assert!((sim.time() - 20.0).abs() < 1e-9);
}

#[test]
fn tangent_matches_central_differences() {
    // Exact directional derivatives (dual numbers) against central
    // differences of the right-hand side, at perturbed operating points of
    // every model on the penstocks with a finite state, without and with
    // the permanent droop (its loop through g_ref solved in the Jacobian too).
    let mut seed = 12345u64;
    let mut rand = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for turbine in TURBINES {
        for penstock in [
            PenstockModel::Rigid,
            PenstockModel::LumpedTanh(1),
            PenstockModel::LumpedTanh(3),
        ] {
            let s = Structure {
                turbine,
                penstock,
                ..Structure::default()
            };
            for &(P_g, w, R_p) in &[
                (0.3, 1.0, 0.0),
                (0.6, 0.9, 0.0),
                (0.8, 1.1, 0.0),
                (0.6, 1.0, 0.05),
            ] {
                let mut sim = start(s, P_g, w);
                sim.ode.p.governor.R_p = R_p;
                let n = sim.ode.dim();
                // Move off the equilibrium so that every term is exercised.
                let mut x = sim.states().to_vec();
                for v in x.iter_mut() {
                    *v += 0.01 * rand();
                }
                sim.set_states(&x);
                for _ in 0..4 {
                    let mut dx = [0.0; system::NX_MAX];
                    for v in dx[..n].iter_mut() {
                        *v = rand();
                    }
                    let du = Inputs {
                        P_g: rand(),
                        omega_ref: rand(),
                        omega_shaft: rand(),
                    };
                    let (_, f) = sim.tangent(&dx, du);
                    let eps = 1e-6;
                    let shifted = |sign: f64| {
                        let xs: Vec<f64> = (0..n).map(|i| x[i] + sign * eps * dx[i]).collect();
                        let u = sim.ode.inputs;
                        let us = Inputs {
                            P_g: u.P_g + sign * eps * du.P_g,
                            omega_ref: u.omega_ref + sign * eps * du.omega_ref,
                            omega_shaft: u.omega_shaft + sign * eps * du.omega_shaft,
                        };
                        let mut d = vec![0.0; n];
                        sim.ode.evaluate_with(sim.time(), &xs, us, Some(&mut d));
                        d
                    };
                    let (fp, fm) = (shifted(1.0), shifted(-1.0));
                    for i in 0..n {
                        let fd = (fp[i] - fm[i]) / (2.0 * eps);
                        let scale = fd.abs().max(f[i].du.abs()).max(1e-3);
                        assert!(
                            (fd - f[i].du).abs() <= 1e-6 * scale,
                            "{s:?} at P_g {P_g}, omega {w}, R_p {R_p}: d(dx_{i}) exact {} vs central {fd}",
                            f[i].du
                        );
                    }
                }
            }
        }
    }
}

mod pump;
