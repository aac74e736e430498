//! Generator.fmu from its interface table (src/variables.rs): this FMU's
//! metadata; `fmu-pack` writes modelDescription.xml, the GUID and the
//! documentation page, builds the binary and packages target/fmu/Generator.fmu.
//!
//! The binary is built by the nested `cargo rustc --crate-type cdylib
//! --features fmu-exports` of this crate alone in its own target directory:
//! there the `vshp` dependency is built without its default `fmu-exports`
//! feature, so the library exports only the generator's fmi2* symbols (in
//! the outer workspace build the features of `vshp` are unified with the
//! root package's, which exports VSHP's).

#[allow(dead_code)]
#[path = "src/variables.rs"]
mod variables;

/// What the table sees as `super::vardef`.
mod vardef {
    pub use fmu_pack::vardef::*;
}

use fmu_pack::vardef::UnitDef;
use fmu_pack::{Binary, Fmu, Page};

const fn base_unit(name: &'static str, s: i32) -> UnitDef {
    UnitDef {
        name,
        kg: 0,
        m: 0,
        s,
        rad: 0,
        factor: 1.0,
        display: None,
    }
}

const FMU: Fmu = Fmu {
    model_identifier: "Generator",
    description: "Converter-fed generator: power follows P* through a first-order lag, \
limited by min(P_max, T_max*omega); per unit on the plant's bases",
    generation_tool: concat!("vshp-generator ", env!("CARGO_PKG_VERSION"), " build.rs"),
    units: &[base_unit("1", 0), base_unit("s", 1)],
    variables: variables::VARIABLES,
    can_interpolate_inputs: false,
    max_output_derivative_order: 0,
    directional_derivatives: false,
    default_experiment: &[
        ("startTime", "0.0"),
        ("stopTime", "60.0"),
        ("stepSize", "0.01"),
    ],
    output_dependencies: None,
    calculated_dependencies: &[],
};

const PAGE: Page = Page {
    heading: "Generator: converter-fed generator",
    body: "<p>For coupling with VSHP.fmu (internal shaft: VSHP owns the inertia): connect \
<code>P_g</code> to VSHP's input <code>P_g</code> and VSHP's output <code>omega</code> to \
<code>omega</code>. Each step solves the first-order lag exactly with the inputs held. It can get, \
set and serialize its state.</p>\n\
<pre>\nT_p * dP_g/dt = min(P*(t), P_lim(omega)) - P_g,   P_lim = min(P_max, T_max*omega)\n\
P*(t) = P_ref + (t >= t_step ? P_step : 0)\n</pre>",
};

fn main() {
    for path in [
        "src",
        "build.rs",
        "Cargo.toml",
        "../src/fmi2",
        "../Cargo.lock",
    ] {
        println!("cargo:rerun-if-changed={path}");
    }
    let binary = Binary {
        lib_name: "generator",
        features: &["fmu-exports"],
        nested_dir: "fmu-build-generator",
    };
    fmu_pack::build_script(&FMU, &PAGE, Some(&binary));
}
