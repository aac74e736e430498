//! Generates modelDescription.xml, its GUID and documentation/index.html from
//! the interface table (src/model/variables.rs), and packages target/fmu/VSHP.fmu.
//!
//! Packaging needs the cdylib, which is only built after this script: so the
//! script runs a nested `cargo build --lib` into its own target directory (the
//! outer one is locked by the running cargo) and zips the result. The nested
//! build runs this script again with VSHP_NESTED_BUILD set, which only
//! generates the XML and the GUID; identical sources give the identical GUID.

use std::env;
use std::fmt::Write as _;
use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

#[allow(dead_code)] // Only part of the shared file is needed here.
#[path = "src/fmi2/build_shared.rs"]
mod build_shared;
#[allow(dead_code)]
#[path = "src/fmi2/vardef.rs"]
mod vardef;
#[allow(dead_code)] // `Var` and TANH_ORDER_MAX are for the runtime.
#[path = "src/model/variables.rs"]
mod variables;

use build_shared::{guid_of, LOG_CATEGORIES};
use vardef::{Causality, Initial, Kind, VarDef, Variability};
use variables::{EVENT_INDICATORS, UNITS, VARIABLES};

const MODEL_IDENTIFIER: &str = "VSHP";
const GUID_PLACEHOLDER: &str = "@VSHP_GUID@";
const DESCRIPTION: &str =
    "Variable speed hydropower plant: waterway (headrace tunnel, surge tank, \
penstock), turbine (Euler, IEEE, Hygov or linearised), PID governor with guide vane servo, and \
optionally the shaft; for coupling with generator and converter models";

/// Inputs that every output may depend on directly at a communication point
/// (an over-approximation, which the standard allows). With Model Exchange
/// the outputs also depend on every continuous state.
const OUTPUT_DEPENDENCIES: &[&str] = &["P_g", "omega_ref", "omega_shaft"];

/// `Hydro::DIRECTIONAL_DERIVATIVES` (src/model/mod.rs), which this script
/// cannot see: tests/model_description.rs checks that the two agree, as it
/// does for Model Exchange, which is offered when the table declares state
/// derivatives (`VarDef::derivative_of`).
const DIRECTIONAL_DERIVATIVES: bool = true;

/// Model Exchange is offered: the table has continuous states.
fn model_exchange() -> bool {
    VARIABLES.iter().any(|v| v.derivative_of.is_some())
}

/// Is `v` a continuous state (the state of a derivative variable)?
fn is_state(v: &VarDef) -> bool {
    VARIABLES.iter().any(|d| d.derivative_of == Some(v.name))
}

/// The parameters each calculated parameter is computed from.
const CALCULATED_DEPENDENCIES: &[(&str, &[&str])] = &[
    ("Z_0", &["T_w", "T_e"]),
    ("eta_R", &["xi", "alpha_1R", "psi"]),
    (
        "P_R",
        &["xi", "alpha_1R", "psi", "rho", "g_grav", "Q_Rt", "H_Rt"],
    ),
];

type Xml = Writer<Vec<u8>>;

fn main() {
    for path in ["src", "build.rs", "Cargo.toml", "Cargo.lock"] {
        println!("cargo:rerun-if-changed={path}");
    }
    println!("cargo:rerun-if-env-changed=VSHP_NESTED_BUILD");
    let out_dir = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));

    let (xml, guid) = model_description();
    let xml_path = out_dir.join("modelDescription.xml");
    fs::write(&xml_path, &xml).expect("write modelDescription.xml");
    println!("cargo:rustc-env=VSHP_GUID={guid}");
    println!(
        "cargo:rustc-env=VSHP_MODEL_DESCRIPTION={}",
        xml_path.display()
    );

    // Without the exports (a crate using only the FMI layer) there is no FMU.
    if env::var_os("VSHP_NESTED_BUILD").is_none()
        && env::var_os("CARGO_FEATURE_FMU_EXPORTS").is_some()
    {
        let html = documentation(&guid);
        let fmu = package(&out_dir, &xml, &html);
        println!("cargo:rustc-env=VSHP_FMU_PATH={}", fmu.display());
    }
}

// ---------------------------------------------------------------------------
// modelDescription.xml

/// The XML text and its GUID, which is a hash of the text with a placeholder
/// in the GUID's place: any change of the interface changes the GUID.
fn model_description() -> (String, String) {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_model_description(&mut w);
    let text = String::from_utf8(w.into_inner()).expect("UTF-8") + "\n";
    let guid = guid_of(&text);
    (text.replace(GUID_PLACEHOLDER, &guid), guid)
}

fn empty(w: &mut Xml, name: &str, attrs: &[(&str, &str)]) {
    let e = BytesStart::new(name).with_attributes(attrs.iter().copied());
    w.write_event(Event::Empty(e)).expect("write to Vec");
}

fn start(w: &mut Xml, name: &str, attrs: &[(&str, &str)]) {
    let e = BytesStart::new(name).with_attributes(attrs.iter().copied());
    w.write_event(Event::Start(e)).expect("write to Vec");
}

fn end(w: &mut Xml, name: &str) {
    w.write_event(Event::End(BytesEnd::new(name)))
        .expect("write to Vec");
}

/// 1-based position in ModelVariables of the variable called `name`.
fn index(name: &str) -> usize {
    VARIABLES
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("build.rs names `{name}`, which the interface table lacks"))
        + 1
}

/// The 1-based indices of `names`, ascending (as the standard requires of
/// `dependencies`).
fn indices(names: &[&str]) -> String {
    let mut i: Vec<usize> = names.iter().map(|n| index(n)).collect();
    i.sort_unstable();
    i.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")
}

fn causality(v: &VarDef) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability(v: &VarDef) -> &'static str {
    match v.variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
    }
}

fn initial(v: &VarDef) -> Option<&'static str> {
    v.initial.map(|i| match i {
        Initial::Exact => "exact",
        Initial::Calculated => "calculated",
    })
}

/// A number as the XML (and the documentation) show it.
fn number(v: &VarDef, x: f64) -> String {
    match v.kind {
        Kind::Integer => format!("{}", x as i64),
        Kind::Real => format!("{x:?}"),
    }
}

fn write_model_description(w: &mut Xml) {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect("write to Vec");
    let tool = format!("vshp {} build.rs", env!("CARGO_PKG_VERSION"));
    start(
        w,
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0"),
            ("modelName", MODEL_IDENTIFIER),
            ("guid", GUID_PLACEHOLDER),
            ("description", DESCRIPTION),
            ("generationTool", &tool),
            ("variableNamingConvention", "flat"),
            ("numberOfEventIndicators", &EVENT_INDICATORS.to_string()),
        ],
    );
    let directional = if DIRECTIONAL_DERIVATIVES {
        "true"
    } else {
        "false"
    };
    if model_exchange() {
        empty(
            w,
            "ModelExchange",
            &[
                ("modelIdentifier", MODEL_IDENTIFIER),
                ("canNotUseMemoryManagementFunctions", "true"),
                ("canGetAndSetFMUstate", "true"),
                ("canSerializeFMUstate", "true"),
                ("providesDirectionalDerivative", directional),
            ],
        );
    }
    empty(
        w,
        "CoSimulation",
        &[
            ("modelIdentifier", MODEL_IDENTIFIER),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "true"),
            ("maxOutputDerivativeOrder", "1"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", directional),
        ],
    );

    start(w, "UnitDefinitions", &[]);
    for u in UNITS {
        start(w, "Unit", &[("name", u.name)]);
        let mut base: Vec<(&str, String)> = [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)]
            .into_iter()
            .filter(|&(_, e)| e != 0)
            .map(|(n, e)| (n, e.to_string()))
            .collect();
        if u.factor != 1.0 {
            base.push(("factor", format!("{:?}", u.factor)));
        }
        let base: Vec<(&str, &str)> = base.iter().map(|(n, v)| (*n, v.as_str())).collect();
        empty(w, "BaseUnit", &base);
        if let Some((name, factor, offset)) = u.display {
            let (f, o) = (format!("{factor:?}"), format!("{offset:?}"));
            empty(
                w,
                "DisplayUnit",
                &[("name", name), ("factor", &f), ("offset", &o)],
            );
        }
        end(w, "Unit");
    }
    end(w, "UnitDefinitions");

    start(w, "LogCategories", &[]);
    for (name, description) in LOG_CATEGORIES {
        empty(
            w,
            "Category",
            &[("name", name), ("description", description)],
        );
    }
    end(w, "LogCategories");

    empty(
        w,
        "DefaultExperiment",
        &[
            ("startTime", "0.0"),
            ("stopTime", "300.0"),
            ("tolerance", "1e-6"),
            ("stepSize", "0.01"),
        ],
    );

    start(w, "ModelVariables", &[]);
    for (i, v) in VARIABLES.iter().enumerate() {
        assert_eq!(
            v.vr as usize, i,
            "{}: value reference must equal the table position",
            v.name
        );
        write_variable(w, v);
    }
    end(w, "ModelVariables");

    start(w, "ModelStructure", &[]);
    let mut knowns: Vec<usize> = OUTPUT_DEPENDENCIES.iter().map(|n| index(n)).collect();
    knowns.extend(
        VARIABLES
            .iter()
            .enumerate()
            .filter(|(_, v)| is_state(v))
            .map(|(i, _)| i + 1),
    );
    knowns.sort_unstable();
    let knowns = knowns
        .iter()
        .map(usize::to_string)
        .collect::<Vec<_>>()
        .join(" ");
    start(w, "Outputs", &[]);
    for (i, _) in outputs() {
        empty(
            w,
            "Unknown",
            &[("index", &i.to_string()), ("dependencies", &knowns)],
        );
    }
    end(w, "Outputs");
    if model_exchange() {
        // Without `dependencies`: each may depend on every state and input.
        start(w, "Derivatives", &[]);
        for (i, _) in VARIABLES
            .iter()
            .enumerate()
            .filter(|(_, v)| v.derivative_of.is_some())
        {
            empty(w, "Unknown", &[("index", &(i + 1).to_string())]);
        }
        end(w, "Derivatives");
    }
    start(w, "InitialUnknowns", &[]);
    for (i, v) in VARIABLES.iter().enumerate() {
        let idx = (i + 1).to_string();
        let calculated = v.initial == Some(Initial::Calculated);
        match v.causality {
            // Outputs, states and derivatives computed at initialisation.
            Causality::Output | Causality::Local
                if calculated
                    && (v.causality == Causality::Output
                        || v.derivative_of.is_some()
                        || is_state(v)) =>
            {
                empty(w, "Unknown", &[("index", &idx)]);
            }
            Causality::CalculatedParameter => {
                let deps = CALCULATED_DEPENDENCIES
                    .iter()
                    .find(|(n, _)| *n == v.name)
                    .unwrap_or_else(|| panic!("build.rs lacks the dependencies of {}", v.name));
                empty(
                    w,
                    "Unknown",
                    &[("index", &idx), ("dependencies", &indices(deps.1))],
                );
            }
            _ => {}
        }
    }
    end(w, "InitialUnknowns");
    end(w, "ModelStructure");
    end(w, "fmiModelDescription");
}

/// The outputs with their 1-based indices, in table order.
fn outputs() -> impl Iterator<Item = (usize, &'static VarDef)> {
    VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
}

fn write_variable(w: &mut Xml, v: &VarDef) {
    let vr = v.vr.to_string();
    let mut attrs = vec![
        ("name", v.name),
        ("valueReference", vr.as_str()),
        ("description", v.description),
        ("causality", causality(v)),
    ];
    // Continuous is the default; Integers cannot be continuous.
    if v.variability != Variability::Continuous {
        attrs.push(("variability", variability(v)));
    }
    if let Some(i) = initial(v) {
        attrs.push(("initial", i));
    }
    start(w, "ScalarVariable", &attrs);

    let (tag, min, max, start_value) = (
        match v.kind {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
        },
        v.min.map(|x| number(v, x)),
        v.max.map(|x| number(v, x)),
        v.start.map(|x| number(v, x)),
    );
    let mut attrs: Vec<(&str, &str)> = Vec::new();
    let derivative = v.derivative_of.map(|state| index(state).to_string());
    if let Some(d) = &derivative {
        attrs.push(("derivative", d));
    }
    if let Some(u) = v.unit {
        attrs.push(("unit", u));
    }
    if let Some(d) = v.display_unit {
        attrs.push(("displayUnit", d));
    }
    for (name, value) in [("min", &min), ("max", &max), ("start", &start_value)] {
        if let Some(value) = value {
            attrs.push((name, value));
        }
    }
    empty(w, tag, &attrs);
    end(w, "ScalarVariable");
}

// ---------------------------------------------------------------------------
// documentation/index.html

fn esc(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// The variables table of the documentation (also pasted into README.md).
fn variables_table() -> String {
    let mut t = String::from(
        "<table>\n<tr><th>name</th><th>causality</th><th>variability</th><th>type</th>\
         <th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>\n",
    );
    for v in VARIABLES {
        let opt = |x: Option<f64>| x.map(|x| number(v, x)).unwrap_or_default();
        let kind = match v.kind {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
        };
        writeln!(
            t,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(v.name),
            causality(v),
            variability(v),
            kind,
            esc(v.unit.unwrap_or("")),
            opt(v.start),
            opt(v.min),
            opt(v.max),
            esc(v.description)
        )
        .expect("write to String");
    }
    t + "</table>\n"
}

fn documentation(guid: &str) -> String {
    let outputs: Vec<&str> = outputs().map(|(_, v)| v.name).collect();
    let (interfaces, me) = if model_exchange() {
        let n = VARIABLES
            .iter()
            .filter(|v| v.derivative_of.is_some())
            .count();
        (
            "Co-Simulation and Model Exchange",
            format!(
                "\n<p>Model Exchange (same model identifier) exposes {n} continuous states, \
                 the states of the <code>der_*</code> variables, in ascending value-reference \
                 order; the travelling-wave penstock (a delay) runs there as the lumped tanh of \
                 the highest order (logged at fmi2ExitInitializationMode). No event indicators; \
                 all nominals are 1.0.{}</p>",
                if DIRECTIONAL_DERIVATIVES {
                    " fmi2GetDirectionalDerivative gives exact partial derivatives of \
                     derivatives and outputs with respect to states and inputs."
                } else {
                    ""
                }
            ),
        )
    } else {
        ("Co-Simulation", String::new())
    };
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>VSHP: variable speed hydropower plant (FMI 2.0 {interfaces})</title>
<style>
body {{ font-family: sans-serif; max-width: 72em; margin: 2em auto; line-height: 1.4; }}
table {{ border-collapse: collapse; font-size: 90%; }}
td, th {{ border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }}
th {{ background: #eee; }}
pre {{ background: #f4f4f4; padding: 0.5em; }}
</style>
</head>
<body>
<h1>VSHP: variable speed hydropower plant</h1>
<p>{description}.</p>
<p>FMI 2.0 {interfaces}, model identifier <code>{id}</code>, GUID <code>{guid}</code>.
The FMU integrates internally (adaptive Dormand-Prince 5(4) or fixed-step RK4, chosen by
the parameter <code>solver</code>) and accepts any communication step size. It can get, set
and serialize its state. Per-unit quantities are on the bases <code>Q_R</code>,
<code>H_R</code>, <code>n_R</code> and the rated power <code>P_R</code>.</p>{me}
<h2>Use with FMPy</h2>
<pre>
from fmpy import simulate_fmu
import numpy as np
inputs = np.array([(0.0, 0.5, 1.0, 1.0), (5.0, 0.9, 1.0, 1.0)],
                  dtype=[('time', float), ('P_g', float), ('omega_ref', float), ('omega_shaft', float)])
result = simulate_fmu('VSHP.fmu', stop_time=300, output_interval=0.01, input=inputs,
                      start_values={{'turbine_model': 1, 'penstock_model': 2}},
                      output=['omega', 'P_m', 'g', 'h', 'q'])
</pre>
<p>From the shell: <code>fmpy info VSHP.fmu</code>, <code>fmpy simulate VSHP.fmu --stop-time 60 --show-plot</code>.</p>
<h2>Inputs and outputs</h2>
<p>Inputs: <code>P_g</code>, <code>omega_ref</code>, <code>omega_shaft</code> (used only with
<code>shaft_model</code> = 2). Outputs: {outputs}.</p>
<h2>Logging</h2>
<p>Messages of calls that return fmi2Warning or worse are always passed to the logger;
informational messages (<code>logEvents</code>) only with debug logging on.</p>
<h2>All variables</h2>
{table}</body>
</html>
"#,
        description = esc(DESCRIPTION),
        id = MODEL_IDENTIFIER,
        outputs = outputs
            .iter()
            .map(|n| format!("<code>{n}</code>"))
            .collect::<Vec<_>>()
            .join(", "),
        table = variables_table(),
    )
}

// ---------------------------------------------------------------------------
// Packaging

/// The target directory of the outer build: CARGO_TARGET_DIR if set, else
/// the ancestor of OUT_DIR (<target>/[<triple>/]<profile>/build/<pkg>/out).
fn target_dir(out_dir: &Path) -> PathBuf {
    if let Some(dir) = env::var_os("CARGO_TARGET_DIR") {
        let dir = PathBuf::from(dir);
        return if dir.is_absolute() {
            dir
        } else {
            manifest_dir().join(dir)
        };
    }
    let profile_dir = out_dir
        .ancestors()
        .nth(3)
        .expect("OUT_DIR has the usual depth");
    let parent = profile_dir.parent().expect("OUT_DIR has the usual depth");
    let target = env::var("TARGET").expect("cargo sets TARGET");
    if parent.file_name().is_some_and(|n| n == target.as_str()) {
        parent
            .parent()
            .expect("OUT_DIR has the usual depth")
            .to_path_buf()
    } else {
        parent.to_path_buf()
    }
}

fn manifest_dir() -> PathBuf {
    PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"))
}

/// Features of the outer build, by their names in Cargo.toml (cargo only
/// tells upper-cased names with `-` turned into `_`).
fn enabled_features() -> Vec<String> {
    let manifest = fs::read_to_string(manifest_dir().join("Cargo.toml")).expect("read Cargo.toml");
    let mut in_features = false;
    let mut names = Vec::new();
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            in_features = line == "[features]";
        } else if let Some((name, _)) = line.split_once('=').filter(|_| in_features) {
            let name = name.trim().trim_matches('"');
            let var = format!("CARGO_FEATURE_{}", name.to_uppercase().replace('-', "_"));
            if name != "default" && env::var_os(var).is_some() {
                names.push(name.to_string());
            }
        }
    }
    names
}

/// Runs the nested `cargo build --lib` and returns the path of the cdylib.
fn build_cdylib(target_dir: &Path) -> PathBuf {
    let nested_dir = target_dir.join("fmu-build");
    let release = env::var("PROFILE").as_deref() == Ok("release");
    let target = env::var("TARGET").expect("cargo sets TARGET");
    let cross = env::var("HOST").ok().as_deref() != Some(target.as_str());

    let mut cmd = Command::new(env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    cmd.arg("build")
        .arg("--lib")
        .arg("--offline")
        .arg("--quiet");
    cmd.arg("--manifest-path")
        .arg(manifest_dir().join("Cargo.toml"))
        .args(["--package", "vshp"]);
    cmd.arg("--no-default-features");
    let features = enabled_features();
    if env::var_os("CARGO_FEATURE_DEFAULT").is_some() {
        cmd.arg("--features").arg("default");
    }
    if !features.is_empty() {
        cmd.arg("--features").arg(features.join(","));
    }
    if release {
        cmd.arg("--release");
    }
    if cross {
        cmd.arg("--target").arg(&target);
    }
    // What cargo sets for this build script would leak into the nested build.
    for (key, _) in env::vars_os() {
        let key = key.to_string_lossy();
        if (key.starts_with("CARGO_") && key != "CARGO_HOME")
            || [
                "RUSTC_WORKSPACE_WRAPPER",
                "OUT_DIR",
                "TARGET",
                "HOST",
                "PROFILE",
                "OPT_LEVEL",
            ]
            .contains(&key.as_ref())
            || ["DEBUG", "NUM_JOBS", "RUSTDOC", "RUSTC_LINKER"].contains(&key.as_ref())
        {
            cmd.env_remove(key.as_ref());
        }
    }
    cmd.env("CARGO_TARGET_DIR", &nested_dir)
        .env("VSHP_NESTED_BUILD", "1");

    let output = cmd.output().expect("run the nested cargo build");
    if !output.status.success() {
        panic!(
            "nested `cargo build --lib` for the FMU binary failed ({}):\n{}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let mut dir = nested_dir;
    if cross {
        dir.push(&target);
    }
    dir.push(if release { "release" } else { "debug" });
    let os = env::var("CARGO_CFG_TARGET_OS").expect("cargo sets CARGO_CFG_TARGET_OS");
    dir.join(format!("{}vshp{}", dll_prefix(&os), dll_suffix(&os)))
}

fn dll_prefix(os: &str) -> &'static str {
    if os == "windows" {
        ""
    } else {
        "lib"
    }
}

fn dll_suffix(os: &str) -> &'static str {
    match os {
        "windows" => ".dll",
        "macos" | "ios" => ".dylib",
        _ => ".so",
    }
}

/// FMI 2.0 platform folder of the target.
fn platform_folder(os: &str) -> String {
    let bits = env::var("CARGO_CFG_TARGET_POINTER_WIDTH").expect("cargo sets the pointer width");
    let name = match os {
        "windows" => "win",
        "macos" => "darwin",
        _ => "linux",
    };
    format!("{name}{bits}")
}

/// Builds the cdylib and zips the FMU; returns its path.
fn package(out_dir: &Path, xml: &str, html: &str) -> PathBuf {
    let target_dir = target_dir(out_dir);
    let so = build_cdylib(&target_dir);
    let os = env::var("CARGO_CFG_TARGET_OS").expect("cargo sets CARGO_CFG_TARGET_OS");
    let binary = fs::read(&so).unwrap_or_else(|e| panic!("read {}: {e}", so.display()));

    let mut fmu_dir = target_dir.join("fmu");
    if env::var("PROFILE").as_deref() != Ok("release") {
        fmu_dir.push("debug");
    }
    fs::create_dir_all(&fmu_dir).expect("create the FMU directory");
    let fmu = fmu_dir.join(format!("{MODEL_IDENTIFIER}.fmu"));
    let tmp = fmu.with_extension(format!("fmu.{}.tmp", std::process::id()));

    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (
            format!(
                "binaries/{}/{MODEL_IDENTIFIER}{}",
                platform_folder(&os),
                dll_suffix(&os)
            ),
            &binary,
        ),
        ("documentation/index.html".into(), html.as_bytes()),
    ];
    let file = fs::File::create(&tmp).expect("create the FMU file");
    let mut zip = zip::ZipWriter::new(file);
    // A fixed time stamp: the same inputs give the same archive.
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::DEFAULT)
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        zip.start_file(name, options).expect("zip: start file");
        zip.write_all(bytes).expect("zip: write");
    }
    zip.finish().expect("zip: finish");
    // Atomic replacement: a test never sees a half-written FMU.
    fs::rename(&tmp, &fmu).expect("move the FMU into place");
    fmu
}
