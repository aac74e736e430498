//! Generator.fmu from its interface table (generator/variables): this FMU's
//! metadata; `fmu-pack` writes modelDescription.xml, the GUID and the
//! documentation page, builds the binary and packages target/fmu/Generator.fmu.
//!
//! The binary is built by the nested `cargo rustc --crate-type cdylib
//! --features fmu-exports` of this crate alone in its own target directory,
//! so that no build of the workspace ever links a library with the
//! generator's fmi2* symbols next to VSHP's.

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
    description: "Converter of a variable speed unit: droop with dead band, virtual inertia, \
fast frequency reserve (a triggered step, held, ramped back), power and ramp limits, a speed \
guard down to the turbine's power P_turbine and the turbine's capability P_avail (a timed boost \
above it); pump mode for a negative P_ref, within the pump's zone [P_pump_min, P_pump_max] of \
absorbed power; P_g follows the set-point through a first-order lag; per unit on the plant's bases",
    generation_tool: concat!("vshp-generator ", env!("CARGO_PKG_VERSION"), " build.rs"),
    units: &[base_unit("1", 0), base_unit("s", 1), base_unit("1/s", -1)],
    variables: generator_variables::VARIABLES,
    can_interpolate_inputs: true,
    max_output_derivative_order: 0,
    directional_derivatives: false,
    event_indicators: 0,
    default_experiment: &[
        ("startTime", "0.0"),
        ("stopTime", "60.0"),
        ("stepSize", "0.01"),
    ],
    structure: &generator_variables::MODEL_STRUCTURE,
};

const PAGE: Page = Page {
    heading: "Generator: the converter of a variable speed unit",
    body: "<p>For coupling with VSHP.fmu (internal shaft: VSHP owns the inertia) and a grid \
model: connect <code>P_g</code> to VSHP's input <code>P_g</code>, VSHP's output <code>omega</code> \
to <code>omega</code>, VSHP's output <code>P_avail</code> to <code>P_avail</code> (unconnected, \
its default 1e3 bounds nothing), VSHP's output <code>P_m</code> to <code>P_turbine</code> \
(unconnected, its default 0 lets the guard take the power down to zero), the grid frequency (pu) to <code>f_grid</code>; <code>P_e</code> \
goes to the grid. <code>P_ref</code> plus droop is held at or below <code>max(P_avail, P_min)</code>, \
except for a boost: when it exceeds that bound, the excess passes for <code>t_boost</code>, \
then the excess allowed (<code>cap</code>) falls at <code>P_rate_back</code> to zero; a new boost \
is granted once it has stayed at or below the bound for <code>t_boost</code>. With \
<code>P_ffr</code> &gt; 0 (default 0: off), the fast frequency reserve: the moment \
<code>f_grid</code> (the raw input, as a relay sees it) falls to <code>f_ffr</code> or below, \
<code>P_ffr_out</code> steps to <code>P_ffr</code>, is held <code>t_ffr_hold</code>, then falls \
at <code>ffr_ramp*P_ffr</code> per second to zero, and can trigger again \
<code>t_ffr_rearm</code> after that; like the virtual inertia it is not bounded by \
<code>P_avail</code>, the limits below apply. Between \
<code>omega_guard</code> and <code>omega_trip</code> the speed guard takes the upper limit from \
<code>P_max</code> down to the turbine's power <code>P_floor</code>, not to zero: at \
<code>omega_trip</code> the converter stops drawing on the shaft's kinetic energy, the shaft stops \
decelerating from its side, and the unit keeps its base power. The guard wins over \
<code>P_min</code> (below <code>omega_trip</code> it draws <code>P_floor</code> even if \
<code>P_min</code> is higher); <code>omega_trip = 0</code> turns it off. \
<b>Pump mode</b> when <code>P_ref</code> &lt; 0 (the set-point's sign decides; the absorbed power \
is <code>-P_g</code>): connect VSHP's outputs <code>P_pump_min</code> and <code>P_pump_max</code> \
to the inputs of the same names (unconnected, 0 and 1e3 bind nothing). <code>P*</code> is the same \
sum, so a frequency drop lowers the absorbed power (droop, virtual inertia and FFR are upward \
reserve); it is limited to <code>[-min(P_max, P_pump_max), -P_pump_min]</code> (the rating wins over \
the zone's floor), then the same lag and ramp limit. The speed guard, <code>P_avail</code> with its \
boost and <code>P_min</code> are generating-only and off in pump mode. All inputs accept \
input derivatives. It can get, set and serialize its state.</p>\n\
<pre>\nT_f * df_m/dt = f_grid - f_m\n\
P_sust = min(P_ref + K_f*dz(1 - f_grid), max(P_avail, P_min) + cap)\n\
P* = P_sust - 2*H_v*df_m/dt + P_ffr_out\n\
P_floor = clamp(P_turbine, 0, P_max)\n\
P_lim = min(P_max, P_floor + (P_max - P_floor)*clamp((omega - omega_trip)/(omega_guard - omega_trip), 0, 1))\n\
T_p * dP_g/dt = min(max(P*, P_min), P_lim) - P_g,   |dP_g/dt| &lt;= P_rate\n\
pump mode (P_ref &lt; 0): P_sust = P_ref + K_f*dz(1 - f_grid),  P_lim = -P_pump_min\n\
T_p * dP_g/dt = max(min(P*, P_lim), -min(P_max, P_pump_max)) - P_g,   |dP_g/dt| &lt;= P_rate\n</pre>\n\
<p>Reference results (FMI-LS-REF): <a href=\"fmi-ls-ref.txt\">fmi-ls-ref.txt</a>.</p>",
};

fn main() {
    for path in [
        "src",
        "variables",
        "build.rs",
        "Cargo.toml",
        "../crates",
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
