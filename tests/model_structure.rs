//! VSHP.fmu's ModelStructure is computed from the model: this test runs the
//! probe of the FMI layer (`fmi2_export::structure`) over every structural
//! choice, both interfaces and both sides of the governor's limits, and
//! requires the committed table (crates/vshp-variables/src/structure.rs,
//! which build.rs writes into modelDescription.xml) to be what it finds.
//! `FMU_STRUCTURE_WRITE=1 cargo test --release --test model_structure`
//! rewrites the table.

use fmi2_export::structure::{check_committed, Sample};
use vshp::model::variables::{Var, MODEL_STRUCTURE};

const TABLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/crates/vshp-variables/src/structure.rs"
);

const DOC: &str = "VSHP.fmu's ModelStructure, computed from the model by tests/model_structure.rs
(the FMI layer's probe over samples of every structural choice); build.rs
writes it into modelDescription.xml. Generated: do not edit, rewrite it with
`FMU_STRUCTURE_WRITE=1 cargo test --release --test model_structure`.";

fn samples() -> Vec<Sample> {
    let mut out = Vec::new();
    for turbine in 1..=4 {
        for (penstock, order) in [(1, 1), (2, 1), (3, 2), (3, 8)] {
            for shaft in 1..=2 {
                for me in [false, true] {
                    // Best efficiency runs in Co-Simulation only; droop and the
                    // filtered derivative each alone and together.
                    for (speed_reference, droop, filter) in [
                        (1, 0.0, 0.0),
                        (1, 0.05, 0.0),
                        (1, 0.0, 0.05),
                        (if me { 1 } else { 2 }, 0.05, 0.05),
                    ] {
                        let values = [
                            (Var::turbine_model, f64::from(turbine)),
                            (Var::penstock_model, f64::from(penstock)),
                            (Var::tanh_order, f64::from(order)),
                            (Var::shaft_model, f64::from(shaft)),
                            (Var::speed_reference, f64::from(speed_reference)),
                            (Var::R_p, droop),
                            (Var::T_d, filter),
                            (Var::P_g, if droop > 0.0 { 0.9 } else { 0.5 }),
                        ];
                        out.push(Sample {
                            values: values.iter().map(|(v, x)| (*v as u32, *x)).collect(),
                            model_exchange: me,
                        });
                    }
                }
            }
        }
    }
    // Pump mode: every penstock and shaft, both interfaces (the turbine
    // model and the governor's settings do not enter it), at a head where
    // the motor's rating bounds the zone (1.0) and one where it does not.
    for (penstock, order) in [(1, 1), (2, 1), (3, 2)] {
        for shaft in 1..=2 {
            for me in [false, true] {
                for (h_0, p_g, omega) in [(1.0, -0.9, 1.0), (0.8, -0.7, 0.9)] {
                    let values = [
                        (Var::operating_mode, 2.0),
                        (Var::penstock_model, f64::from(penstock)),
                        (Var::tanh_order, f64::from(order)),
                        (Var::shaft_model, f64::from(shaft)),
                        (Var::h_0, h_0),
                        (Var::P_g, p_g),
                        (Var::omega_shaft, omega),
                    ];
                    out.push(Sample {
                        values: values.iter().map(|(v, x)| (*v as u32, *x)).collect(),
                        model_exchange: me,
                    });
                }
            }
        }
    }
    out
}

#[test]
fn committed_structure_is_the_models() {
    check_committed::<vshp::Model>(&samples(), &MODEL_STRUCTURE, TABLE, "MODEL_STRUCTURE", DOC);
}
