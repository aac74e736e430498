//! An FMI 2.0 export layer: a Rust model implements [`model::FmuModel`] and
//! writes its interface as a table of [`vardef::VarDef`]; [`export_fmi2!`]
//! then exports the standard's C functions of Co-Simulation and Model
//! Exchange for it, and the layer does every check the standard defines
//! (state machine, value references, types, causality and variability,
//! NaN/Inf, declared ranges), so the model only computes.
//!
//! Independent of the FMI version (what an FMI 3.0 layer would share):
//! `vardef` (the table, also read by build scripts), `build_shared` (log
//! categories, checksum, GUID), `codec` (bytes of FMU states), `logging`.
//! FMI 2.0 proper: `state_machine` (the standard's call tables), `model`
//! (the trait), `instance` (the checks, in safe Rust), `fmu_state` (what an
//! FMU state holds and its serialized frame) and `fmi2` (the C types and
//! entry points, the only `unsafe` code).
#![deny(unsafe_op_in_unsafe_fn)]

pub mod build_shared;
pub mod codec;
pub mod fmi2;
mod fmu_state;
mod instance;
mod logging;
pub mod model;
pub mod state_machine;
pub mod vardef;
