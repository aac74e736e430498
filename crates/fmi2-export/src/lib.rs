//! An FMI 2.0 export layer: a Rust model implements [`model::FmuModel`] and
//! writes its interface as a table of [`vardef::VarDef`]; [`export_fmi2!`]
//! then exports the standard's C functions of Co-Simulation and Model
//! Exchange for it, and the layer does every check the standard defines
//! (state machine, value references, types, causality and variability,
//! NaN/Inf, declared ranges), so the model only computes. [`export_fmi3!`]
//! exports FMI 3.0 Co-Simulation and Model Exchange for the same model:
//! `fmi3` is a thin ABI over the same instance, tagged with its `version`
//! (messages, FMI 3.0's state table, its variables beyond the table).
//!
//! Independent of the FMI version (shared by `fmi2` and `fmi3`):
//! `vardef` (the table, also read by build scripts), `build_shared` (log
//! categories, checksum, GUID), `codec` (bytes of FMU states), `logging`, `structure` (the
//! ModelStructure computed from a model).
//! FMI 2.0 proper: `state_machine` (the standard's call tables, and FMI
//! 3.0's differences), `model`
//! (the trait), `instance` (the checks, in safe Rust), `fmu_state` (what an
//! FMU state holds and its serialized frame) and `fmi2` (the C types and
//! entry points, the only `unsafe` code).
#![deny(unsafe_code, unsafe_op_in_unsafe_fn)]

#[forbid(unsafe_code)]
pub mod build_shared;
#[forbid(unsafe_code)]
pub mod codec;
#[allow(unsafe_code)]
pub mod fmi2;
#[allow(unsafe_code)]
pub mod fmi3;
#[forbid(unsafe_code)]
mod fmu_state;
#[forbid(unsafe_code)]
mod instance;
#[forbid(unsafe_code)]
mod logging;
#[forbid(unsafe_code)]
pub mod model;
#[forbid(unsafe_code)]
pub mod state_machine;
#[forbid(unsafe_code)]
pub mod structure;
#[forbid(unsafe_code)]
pub mod vardef;
#[forbid(unsafe_code)]
mod version;
