//! `fmu-merge OUT.fmu IN.fmu...`: one multi-platform FMU from one-platform
//! FMUs of the same model (`make dist`).
#![forbid(unsafe_code)]

use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((output, inputs)) = args.split_first().filter(|(_, i)| !i.is_empty()) else {
        eprintln!("usage: fmu-merge OUT.fmu IN.fmu...");
        return ExitCode::FAILURE;
    };
    let inputs: Vec<&Path> = inputs.iter().map(Path::new).collect();
    match fmu_pack::merge(&inputs, Path::new(output)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-merge: {e}");
            ExitCode::FAILURE
        }
    }
}
