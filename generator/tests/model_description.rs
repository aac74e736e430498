//! The committed modelDescription/Generator.xml is what build.rs generates
//! from the interface table, and the library serves its GUID.

use std::fs;

use fmi2_export::model::FmuModel;

fn generated() -> String {
    fs::read_to_string(env!("GENERATOR_MODEL_DESCRIPTION")).expect("build.rs wrote the XML")
}

#[test]
fn committed_copy_is_current() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/Generator.xml"
    );
    let committed = fs::read_to_string(path).unwrap_or_default();
    assert!(
        committed == generated(),
        "modelDescription/Generator.xml is stale: run `make model-description` and commit it"
    );
}

#[test]
fn library_serves_the_guid_of_the_xml() {
    let guid = format!("guid=\"{}\"", generator::Converter::GUID);
    assert!(
        generated().contains(&guid),
        "{guid} not in the generated XML"
    );
}
