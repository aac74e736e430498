//! The FMI 2.0 Co-Simulation layer: knows nothing of hydropower.
//!
//! `model` is the trait a model implements, `vardef` the interface table's row
//! type, `state_machine` the standard's states and call tables, `instance`
//! the checks of the standard applied to one instance, `logging` its log,
//! `snapshot` the serialized FMU state, `abi` the exported C functions (the
//! only `unsafe` code).

pub mod abi;
pub mod build_shared;
pub mod instance;
mod logging;
pub mod model;
mod snapshot;
pub mod state_machine;
pub mod vardef;
