//! Pump mode on the whole plant (docs/model.md §16): equilibrium, the
//! zone's refusals and stops, and the speed's settling against the
//! linearisation. The characteristic alone is checked in `pump.rs`.

use super::super::pump::OperatingMode;
use super::super::system::{FLOW, OMEGA};
use super::*;
use crate::numerics::stability::jacobian;

fn pumping(penstock: PenstockModel, shaft: ShaftModel) -> Structure {
    Structure {
        mode: OperatingMode::Pumping,
        penstock,
        shaft,
        max_step: 0.005,
        ..Structure::default()
    }
}

const PENSTOCKS: [PenstockModel; 4] = [
    PenstockModel::Rigid,
    PenstockModel::TravellingWave,
    PenstockModel::LumpedTanh(1),
    PenstockModel::LumpedTanh(8),
];

fn absorbing(P_p: f64, omega_shaft: f64) -> Inputs {
    Inputs {
        P_g: -P_p,
        omega_ref: 1.0,
        omega_shaft,
    }
}

#[test]
fn equilibrium_absorbs_the_power_asked() {
    // At the equilibrium every derivative is zero, the shaft power is the
    // converter's, and the flow is the closed form's at that speed:
    // q_p = sqrt((h_so*omega^2 - h_0)/(c_p + f_p1 + f_p2)).
    let p = Parameters::default();
    let pu = p.pump;
    let F = p.f_p1 + p.f_p2;
    for penstock in PENSTOCKS {
        for P_p in [0.7, 0.952, 1.1] {
            let sim = Simulator::new(
                p.clone(),
                pumping(penstock, ShaftModel::Internal),
                absorbing(P_p, 1.0),
                0.0,
            )
            .unwrap();
            let mut dx = vec![0.0; sim.ode.dim()];
            sim.ode.rhs(0.0, sim.states(), &mut dx);
            let worst = dx.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            assert!(worst < 1e-12, "{penstock:?} {P_p}: {dx:?}");
            let o = sim.outputs();
            assert!((o.P_m + P_p).abs() < 1e-12, "{penstock:?}: P_m = {}", o.P_m);
            let q_p = ((pu.h_so * o.omega * o.omega - p.h_0) / (pu.c_p + F)).sqrt();
            assert!((o.q + q_p).abs() < 1e-12 && (sim.states()[FLOW] - q_p).abs() < 1e-12);
            assert!((o.q_hr - o.q).abs() < 1e-15 && (o.q_in - o.q).abs() < 1e-15);
            assert!(o.g == pu.g_pump && o.g_ref == pu.g_pump);
        }
    }
    // The design point: P_p = 0.952 at omega = 1 (to the spec's 3 digits).
    let sim = Simulator::new(
        p,
        pumping(PenstockModel::Rigid, ShaftModel::Internal),
        absorbing(0.952, 1.0),
        0.0,
    )
    .unwrap();
    assert!((sim.outputs().omega - 1.0).abs() < 5e-4);
}

#[test]
fn infeasible_pumping_power_is_refused_with_the_range() {
    let p = Parameters::default();
    let s = pumping(PenstockModel::Rigid, ShaftModel::Internal);
    for (P_g, why) in [
        (-0.5, "too little"),
        (-1.2, "over the rating"),
        (0.3, "generating"),
    ] {
        let e = Simulator::new(p.clone(), s, absorbing(-P_g, 1.0), 0.0).unwrap_err();
        assert!(
            e.contains(&format!("P_g = {P_g}"))
                && e.contains("[P_pump_min, P_pump_max] = [0.69")
                && e.contains("1.1]")
                && e.contains("h_0 = 1"),
            "{why}: {e}"
        );
    }
    // With the external shaft the speed is the generator's: outside the zone
    // (below the speed of phi_lo, 0.933 at h_0 = 1) it is refused.
    let s = pumping(PenstockModel::Rigid, ShaftModel::External);
    let e = Simulator::new(p.clone(), s, absorbing(0.9, 0.9), 0.0).unwrap_err();
    assert!(
        e.contains("omega_shaft = 0.9") && e.contains("outside its zone"),
        "{e}"
    );
    // A zone that no speed reaches is refused as a parameter error.
    let mut bad = p;
    bad.pump.h_so = 0.1;
    let e = Simulator::new(bad, s, absorbing(0.9, 1.0), 0.0).unwrap_err();
    assert!(
        e.contains("h_so = 0.1") && e.contains("too low for the zone"),
        "{e}"
    );
}

#[test]
fn leaving_the_zone_ends_the_step() {
    let p = Parameters::default();
    let s = pumping(PenstockModel::TravellingWave, ShaftModel::Internal);
    // Too little power: the speed falls until phi/phi_b passes phi_lo.
    let mut sim = Simulator::new(p.clone(), s, absorbing(0.9, 1.0), 0.0).unwrap();
    sim.set_inputs(absorbing(0.6, 1.0));
    let e = run_until_stop(&mut sim, 60.0).expect("below the zone");
    assert!(e.message.contains("below phi_lo = 0.75"), "{}", e.message);
    assert_eq!(sim.time(), e.t);
    // Too much: the speed rises until phi/phi_b passes phi_hi... unless the
    // rating stops it first, which it does at once for 1.3 pu.
    let mut sim = Simulator::new(p.clone(), s, absorbing(0.9, 1.0), 0.0).unwrap();
    sim.set_inputs(absorbing(1.3, 1.0));
    let e = run_until_stop(&mut sim, 60.0).expect("over the rating");
    assert!(
        e.message.contains("P_g = -1.3") && e.message.contains("P_pump_rated = 1.1"),
        "{}",
        e.message
    );
    // Above the zone with a larger rating: cavitation.
    let mut p2 = p.clone();
    p2.pump.P_rated = 2.0;
    let mut sim = Simulator::new(p2, s, absorbing(0.9, 1.0), 0.0).unwrap();
    sim.set_inputs(absorbing(1.5, 1.0));
    let e = run_until_stop(&mut sim, 60.0).expect("above the zone");
    assert!(e.message.contains("above phi_hi = 1.2"), "{}", e.message);
    // The external shaft driven below the zero-flow speed sqrt(h_0/h_so) =
    // 0.864, with a zone wide enough not to stop the run first: the flow
    // runs down to zero and the run stops there.
    let mut wide = p;
    wide.pump.phi_lo = 0.0;
    wide.pump.phi_hi = 2.0;
    let s = pumping(PenstockModel::Rigid, ShaftModel::External);
    let mut sim = Simulator::new(wide, s, absorbing(0.9, 1.0), 0.0).unwrap();
    sim.set_inputs(absorbing(0.9, 0.8));
    let e = run_until_stop(&mut sim, 60.0).expect("flow reversal");
    assert!(
        e.message.contains("flow reversal through the pump"),
        "{}",
        e.message
    );
    assert!(sim.states()[FLOW] > 0.0, "state kept at the last good time");
}

#[test]
fn a_small_power_step_follows_the_linearisation() {
    // A step of the absorbed power by 0.2 % on the rigid penstock: the
    // trajectory is the linear system's, y' = J*y from the old equilibrium's
    // offset to the new one, J the Jacobian at the new equilibrium
    // (integrated here by RK4 at 1 ms, independent of the plant's solver).
    // The speed settles with the slow eigenvalue pair, the shaft coupled
    // to the waterway's water columns and surge tank (about -0.14 +- 0.11i
    // 1/s; the shaft alone would give -(dP_p/domega)/(T_a*omega) = -0.198).
    let p = Parameters::default();
    let s = pumping(PenstockModel::Rigid, ShaftModel::Internal);
    let (P0, P1) = (0.952, 0.954);
    let end = Simulator::new(p.clone(), s, absorbing(P1, 1.0), 0.0).unwrap();
    let mut sim = Simulator::new(p, s, absorbing(P0, 1.0), 0.0).unwrap();
    let jac = jacobian(&end.ode, 0.0, end.states());
    let slow = jac
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.re < -1e-9)
        .fold(f64::NEG_INFINITY, |m, l| m.max(l.re));
    assert!((-0.16..-0.12).contains(&slow), "{slow}");
    let n = end.states().len();
    let mut y: Vec<f64> = (0..n).map(|i| sim.states()[i] - end.states()[i]).collect();
    sim.set_inputs(absorbing(P1, 1.0));
    let f = |y: &[f64]| -> Vec<f64> {
        (0..n)
            .map(|i| (0..n).map(|j| jac[(i, j)] * y[j]).sum())
            .collect()
    };
    let (dt, mut worst, mut largest) = (1e-3, 0.0f64, 0.0f64);
    for k in 1..=60_000 {
        let k1 = f(&y);
        let y2: Vec<f64> = (0..n).map(|i| y[i] + 0.5 * dt * k1[i]).collect();
        let k2 = f(&y2);
        let y3: Vec<f64> = (0..n).map(|i| y[i] + 0.5 * dt * k2[i]).collect();
        let k3 = f(&y3);
        let y4: Vec<f64> = (0..n).map(|i| y[i] + dt * k3[i]).collect();
        let k4 = f(&y4);
        for i in 0..n {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if k % 500 == 0 {
            sim.step_to(k as f64 * dt).unwrap();
            let dev = sim.states()[OMEGA] - end.states()[OMEGA];
            largest = largest.max(dev.abs());
            worst = worst.max((dev - y[OMEGA]).abs());
        }
    }
    assert!(largest > 1e-4, "the step moved the speed by {largest}");
    assert!(
        worst < 0.01 * largest,
        "off the linearisation by {worst} of {largest}"
    );
}
