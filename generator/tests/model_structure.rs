//! Generator.fmu's ModelStructure is computed from the model: the FMI
//! layer's probe (`fmi2_export::structure`) over samples of its functions
//! (droop with and without dead band, virtual inertia, the reserve, the
//! capability bound and its boost, the speed guard, pump mode within the
//! pump's zone) must find the committed
//! table (generator/variables/src/structure.rs, which build.rs writes into
//! modelDescription.xml). The model has no directional derivatives, so the
//! probe sees only whether an input changes an output.
//! `FMU_STRUCTURE_WRITE=1 cargo test --release -p vshp-generator --test model_structure`
//! rewrites the table.

use fmi2_export::structure::{check_committed, Sample};
use generator::variables::*;

const TABLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/variables/src/structure.rs");

const DOC: &str = "Generator.fmu's ModelStructure, computed from the model by
generator/tests/model_structure.rs (the FMI layer's probe over samples of
its functions); build.rs writes it into modelDescription.xml. Generated: do
not edit, rewrite it with
`FMU_STRUCTURE_WRITE=1 cargo test --release -p vshp-generator --test model_structure`.";

fn samples() -> Vec<Sample> {
    let cases: &[&[(u32, f64)]] = &[
        &[],
        &[(DZ, 0.002), (H_V, 3.0)],
        &[(P_FFR, 0.1), (F_GRID, 0.995)],
        &[(P_AVAIL, 0.52), (P_REF, 0.5), (T_BOOST, 1.0)],
        &[(OMEGA, 0.88), (P_TURBINE, 0.4)],
        &[(P_STEP, 0.1), (T_STEP, 1.0), (P_MIN, 0.3), (P_MAX, 0.6)],
        // Pump mode: the absorbed power at the zone's top, then at its floor.
        &[(P_REF, -0.9), (P_PUMP_MIN, 0.69), (P_PUMP_MAX, 0.8)],
        &[(P_REF, -0.5), (P_PUMP_MIN, 0.69), (P_PUMP_MAX, 1.31)],
    ];
    cases
        .iter()
        .map(|values| Sample {
            values: values.to_vec(),
            model_exchange: false,
        })
        .collect()
}

#[test]
fn committed_structure_is_the_models() {
    check_committed::<generator::Converter>(
        &samples(),
        &MODEL_STRUCTURE,
        TABLE,
        "MODEL_STRUCTURE",
        DOC,
    );
}
