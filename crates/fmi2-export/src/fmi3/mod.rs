//! The FMI 3.0 C ABI (Co-Simulation; `model_exchange` for a model that
//! offers it), a thin layer over the same instance
//! as `fmi2`: `fmi3Instantiate*` create the same `Instance` with the version
//! tag `Fmi3` (which changes how messages name functions and states, applies
//! FMI 3.0's state table and serves `time` and the event indicators),
//! and most entry points convert FMI 3.0's arguments (C99 `bool`, the
//! `nValues` of array-capable getters, the out-arguments of fmi3DoStep) and
//! call `fmi2`'s generic entry point of the same meaning, so every check
//! and the one state-machine check (`fmi2::entry::with`) are shared.
//! Types without variables here (Float32, Int8, ..., Binary, Clock) and the
//! features this FMU does not offer (Scheduled Execution, Event Mode in
//! Co-Simulation, clocks, Configuration Mode, adjoint derivatives, variable
//! dependencies) are refused with fmi3Error and a log (`unsupported`).
//!
//! Safety contract of every entry point: as in `fmi2` (the host follows the
//! FMI 3.0 standard, passes an `fmi3Instance` from `fmi3InstantiateCoSimulation`
//! or `fmi3InstantiateModelExchange` not yet freed, FMU states of this FMU, arrays of the given lengths, and
//! does not call one instance from two threads at once).
#![allow(non_snake_case, non_upper_case_globals, clippy::missing_safety_doc)]

mod common;
mod export;
mod model_exchange;
mod types;
mod unsupported;

pub use common::*;
pub use model_exchange::*;
pub use types::*;
pub use unsupported::*;
