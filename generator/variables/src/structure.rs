//! Generator.fmu's ModelStructure, computed from the model by
//! generator/tests/model_structure.rs (the FMI layer's probe over samples of
//! its functions); build.rs writes it into modelDescription.xml. Generated: do
//! not edit, rewrite it with
//! `FMU_STRUCTURE_WRITE=1 cargo test --release -p vshp-generator --test model_structure`.

use fmi2_export::vardef::DependencyKind::*;
use fmi2_export::vardef::{Dependencies, ModelStructure};

pub const MODEL_STRUCTURE: ModelStructure = ModelStructure {
    outputs: &[
        Dependencies { unknown: "P_g", knowns: &[] },
        Dependencies { unknown: "P_e", knowns: &[] },
        Dependencies { unknown: "P_star", knowns: &[("f_grid", Dependent), ("P_ref", Dependent), ("P_avail", Dependent)] },
        Dependencies { unknown: "P_droop", knowns: &[("f_grid", Dependent)] },
        Dependencies { unknown: "P_inertia", knowns: &[("f_grid", Dependent)] },
        Dependencies { unknown: "P_lim", knowns: &[("omega", Dependent), ("P_turbine", Dependent), ("P_pump_min", Dependent)] },
        Dependencies { unknown: "f_m", knowns: &[] },
        Dependencies { unknown: "T_g", knowns: &[("omega", Dependent)] },
        Dependencies { unknown: "P_sust", knowns: &[("f_grid", Dependent), ("P_ref", Dependent), ("P_avail", Dependent)] },
        Dependencies { unknown: "boost_remaining", knowns: &[] },
        Dependencies { unknown: "P_ffr_out", knowns: &[] },
    ],
    derivatives: &[
    ],
    initial_unknowns: &[
        Dependencies { unknown: "P_g", knowns: &[("K_f", Dependent), ("dz", Dependent), ("f_grid", Dependent), ("P_ref", Dependent), ("P_pump_min", Dependent), ("P_pump_max", Dependent), ("pump_margin", Dependent)] },
        Dependencies { unknown: "P_e", knowns: &[("K_f", Dependent), ("dz", Dependent), ("f_grid", Dependent), ("P_ref", Dependent), ("P_pump_min", Dependent), ("P_pump_max", Dependent), ("pump_margin", Dependent)] },
        Dependencies { unknown: "P_star", knowns: &[("K_f", Dependent), ("dz", Dependent), ("f_grid", Dependent), ("P_ref", Dependent)] },
        Dependencies { unknown: "P_droop", knowns: &[("K_f", Dependent), ("dz", Dependent), ("f_grid", Dependent)] },
        Dependencies { unknown: "P_inertia", knowns: &[] },
        Dependencies { unknown: "P_lim", knowns: &[("P_max", Dependent), ("omega_guard", Dependent), ("omega_trip", Dependent), ("omega", Dependent), ("P_turbine", Dependent), ("P_pump_min", Dependent), ("pump_margin", Dependent)] },
        Dependencies { unknown: "f_m", knowns: &[("f_grid", Dependent)] },
        Dependencies { unknown: "T_g", knowns: &[("K_f", Dependent), ("dz", Dependent), ("f_grid", Dependent), ("P_ref", Dependent), ("omega", Dependent), ("P_pump_min", Dependent), ("P_pump_max", Dependent), ("pump_margin", Dependent)] },
        Dependencies { unknown: "P_sust", knowns: &[("K_f", Dependent), ("dz", Dependent), ("f_grid", Dependent), ("P_ref", Dependent)] },
        Dependencies { unknown: "boost_remaining", knowns: &[("t_boost", Dependent)] },
        Dependencies { unknown: "P_ffr_out", knowns: &[] },
    ],
};
