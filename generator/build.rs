//! Writes Generator.fmu's modelDescription.xml and GUID from the interface
//! table (src/variables.rs) and packages target/fmu/Generator.fmu.
//!
//! The binary is a cdylib built by a nested `cargo rustc --crate-type cdylib
//! --features fmu-exports` of this crate alone into its own target directory:
//! there the `vshp` dependency is built without its default `fmu-exports`
//! feature, so the library exports only the generator's fmi2* symbols (in
//! the outer workspace build the features of `vshp` are unified with the
//! root package's, which exports VSHP's). The nested build runs this script
//! again with GENERATOR_NESTED_BUILD set, which only writes the XML and GUID.

use std::env;
use std::fmt::Write as _;
use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

#[allow(dead_code)]
#[path = "../src/fmi2/build_shared.rs"]
mod build_shared;
#[allow(dead_code)]
#[path = "../src/fmi2/vardef.rs"]
mod vardef;
#[allow(dead_code)]
#[path = "src/variables.rs"]
mod variables;

use build_shared::{guid_of, LOG_CATEGORIES};
use vardef::{Causality, Initial, VarDef, Variability};
use variables::VARIABLES;

const MODEL_IDENTIFIER: &str = "Generator";
const PLACEHOLDER: &str = "@GENERATOR_GUID@";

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
    println!("cargo:rerun-if-env-changed=GENERATOR_NESTED_BUILD");
    let out_dir = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let (xml, guid) = model_description();
    fs::write(out_dir.join("modelDescription.xml"), &xml).expect("write the XML");
    println!("cargo:rustc-env=GENERATOR_GUID={guid}");
    if env::var_os("GENERATOR_NESTED_BUILD").is_none() {
        package(&out_dir, &xml);
    }
}

fn model_description() -> (String, String) {
    let mut x = String::new();
    let w = &mut x;
    let tool = format!("vshp-generator {} build.rs", env!("CARGO_PKG_VERSION"));
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{MODEL_IDENTIFIER}" guid="{PLACEHOLDER}" description="Converter of a variable speed unit: droop with dead band, virtual inertia, power and ramp limits and a speed guard; P_g follows the set-point through a first-order lag; per unit on the plant's bases" generationTool="{tool}" variableNamingConvention="flat" numberOfEventIndicators="0">"#
    )
    .unwrap();
    writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    )
    .unwrap();
    writeln!(w, "  <UnitDefinitions>").unwrap();
    writeln!(w, r#"    <Unit name="1"/>"#).unwrap();
    writeln!(w, r#"    <Unit name="s"><BaseUnit s="1"/></Unit>"#).unwrap();
    writeln!(w, r#"    <Unit name="1/s"><BaseUnit s="-1"/></Unit>"#).unwrap();
    writeln!(w, "  </UnitDefinitions>").unwrap();
    writeln!(w, "  <LogCategories>").unwrap();
    for (name, description) in LOG_CATEGORIES {
        writeln!(
            w,
            r#"    <Category name="{name}" description="{description}"/>"#
        )
        .unwrap();
    }
    writeln!(w, "  </LogCategories>").unwrap();
    writeln!(
        w,
        r#"  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.01"/>"#
    )
    .unwrap();
    writeln!(w, "  <ModelVariables>").unwrap();
    for (i, v) in VARIABLES.iter().enumerate() {
        assert_eq!(v.vr as usize, i, "{}: value reference = position", v.name);
        write_variable(w, v);
    }
    writeln!(w, "  </ModelVariables>").unwrap();
    writeln!(w, "  <ModelStructure>").unwrap();
    let outputs: Vec<usize> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    writeln!(w, "    <Outputs>").unwrap();
    for i in &outputs {
        writeln!(w, r#"      <Unknown index="{i}"/>"#).unwrap();
    }
    writeln!(w, "    </Outputs>").unwrap();
    writeln!(w, "    <InitialUnknowns>").unwrap();
    for i in &outputs {
        writeln!(w, r#"      <Unknown index="{i}"/>"#).unwrap();
    }
    writeln!(w, "    </InitialUnknowns>").unwrap();
    writeln!(w, "  </ModelStructure>").unwrap();
    writeln!(w, "</fmiModelDescription>").unwrap();
    let guid = guid_of(&x);
    (x.replace(PLACEHOLDER, &guid), guid)
}

fn write_variable(w: &mut String, v: &VarDef) {
    let causality = match v.causality {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    };
    let mut attrs = format!(
        r#"name="{}" valueReference="{}" description="{}" causality="{causality}""#,
        v.name, v.vr, v.description
    );
    match v.variability {
        Variability::Fixed => attrs.push_str(r#" variability="fixed""#),
        Variability::Tunable => attrs.push_str(r#" variability="tunable""#),
        Variability::Continuous => {}
    }
    match v.initial {
        Some(Initial::Exact) => attrs.push_str(r#" initial="exact""#),
        Some(Initial::Calculated) => attrs.push_str(r#" initial="calculated""#),
        None => {}
    }
    let mut real = String::new();
    if let Some(u) = v.unit {
        write!(real, r#" unit="{u}""#).unwrap();
    }
    for (name, value) in [("min", v.min), ("max", v.max), ("start", v.start)] {
        if let Some(x) = value {
            write!(real, r#" {name}="{x:?}""#).unwrap();
        }
    }
    writeln!(w, "    <ScalarVariable {attrs}>").unwrap();
    writeln!(w, "      <Real{real}/>").unwrap();
    writeln!(w, "    </ScalarVariable>").unwrap();
}

/// The outer target directory: CARGO_TARGET_DIR or OUT_DIR's ancestor
/// (<target>/[<triple>/]<profile>/build/<pkg>/out).
fn target_dir(out_dir: &Path) -> PathBuf {
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("manifest dir"));
    if let Some(dir) = env::var_os("CARGO_TARGET_DIR") {
        let dir = PathBuf::from(dir);
        return if dir.is_absolute() {
            dir
        } else {
            manifest.join("..").join(dir)
        };
    }
    let profile_dir = out_dir.ancestors().nth(3).expect("usual OUT_DIR depth");
    let parent = profile_dir.parent().expect("usual OUT_DIR depth");
    let target = env::var("TARGET").expect("cargo sets TARGET");
    if parent.file_name().is_some_and(|n| n == target.as_str()) {
        parent.parent().expect("usual OUT_DIR depth").to_path_buf()
    } else {
        parent.to_path_buf()
    }
}

fn package(out_dir: &Path, xml: &str) {
    let target_dir = target_dir(out_dir);
    let nested = target_dir.join("fmu-build-generator");
    let release = env::var("PROFILE").as_deref() == Ok("release");
    let os = env::var("CARGO_CFG_TARGET_OS").expect("target os");
    let mut cmd = Command::new(env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    cmd.args([
        "rustc",
        "--lib",
        "--offline",
        "--quiet",
        "--crate-type",
        "cdylib",
    ])
    .args(["--features", "fmu-exports"])
    .arg("--manifest-path")
    .arg(PathBuf::from(env::var("CARGO_MANIFEST_DIR").unwrap()).join("Cargo.toml"));
    if release {
        cmd.arg("--release");
    }
    for (key, _) in env::vars_os() {
        let key = key.to_string_lossy().into_owned();
        if (key.starts_with("CARGO_") && key != "CARGO_HOME")
            || [
                "RUSTC_WORKSPACE_WRAPPER",
                "OUT_DIR",
                "TARGET",
                "HOST",
                "PROFILE",
                "OPT_LEVEL",
                "DEBUG",
                "NUM_JOBS",
                "RUSTDOC",
                "RUSTC_LINKER",
            ]
            .contains(&key.as_str())
        {
            cmd.env_remove(&key);
        }
    }
    cmd.env("CARGO_TARGET_DIR", &nested)
        .env("GENERATOR_NESTED_BUILD", "1");
    let output = cmd.output().expect("run the nested cargo rustc");
    assert!(
        output.status.success(),
        "nested build of the Generator.fmu binary failed:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (prefix, suffix, platform) = match os.as_str() {
        "windows" => ("", ".dll", "win"),
        "macos" => ("lib", ".dylib", "darwin"),
        _ => ("lib", ".so", "linux"),
    };
    let bits = env::var("CARGO_CFG_TARGET_POINTER_WIDTH").expect("pointer width");
    let so = nested
        .join(if release { "release" } else { "debug" })
        .join(format!("{prefix}generator{suffix}"));
    let binary = fs::read(&so).unwrap_or_else(|e| panic!("read {}: {e}", so.display()));
    let mut fmu_dir = target_dir.join("fmu");
    if !release {
        fmu_dir.push("debug");
    }
    fs::create_dir_all(&fmu_dir).expect("create the FMU directory");
    let fmu = fmu_dir.join(format!("{MODEL_IDENTIFIER}.fmu"));
    let tmp = fmu.with_extension(format!("fmu.{}.tmp", std::process::id()));
    let mut zip = zip::ZipWriter::new(fs::File::create(&tmp).expect("create the FMU"));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::DEFAULT)
        .unix_permissions(0o644);
    let entries: [(String, &[u8]); 2] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (
            format!("binaries/{platform}{bits}/{MODEL_IDENTIFIER}{suffix}"),
            &binary,
        ),
    ];
    for (name, bytes) in entries {
        zip.start_file(name, options).expect("zip: start file");
        zip.write_all(bytes).expect("zip: write");
    }
    zip.finish().expect("zip: finish");
    fs::rename(&tmp, &fmu).expect("move the FMU into place");
}
