//! The committed modelDescription/modelDescription.xml is what build.rs
//! generates from the interface table, and the library serves its GUID.

use fmi2_export::model::FmuModel;

fn generated() -> String {
    std::fs::read_to_string(env!("VSHP_MODEL_DESCRIPTION"))
        .expect("build.rs wrote modelDescription.xml")
}

#[test]
fn committed_copy_is_current() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/modelDescription.xml"
    );
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        committed == generated(),
        "modelDescription/modelDescription.xml is stale: run `make model-description` and commit it"
    );
}

#[test]
fn library_serves_the_guid_of_the_xml() {
    let guid = format!("guid=\"{}\"", vshp::Model::GUID);
    assert!(
        generated().contains(&guid),
        "{guid} not in the generated XML"
    );
}

/// build.rs cannot see the model's trait constants: the XML's claims must
/// match them (Model Exchange, directional derivatives, event indicators).
#[test]
fn xml_claims_what_the_model_offers() {
    let xml = generated();
    assert_eq!(
        xml.contains("<ModelExchange "),
        <vshp::Model as FmuModel>::MODEL_EXCHANGE,
        "<ModelExchange> in the XML vs Hydro::MODEL_EXCHANGE"
    );
    let dd = <vshp::Model as FmuModel>::DIRECTIONAL_DERIVATIVES;
    let claims = xml
        .matches(r#"providesDirectionalDerivative="true""#)
        .count();
    let interfaces = xml.matches("modelIdentifier=").count();
    assert_eq!(
        claims,
        if dd { interfaces } else { 0 },
        "providesDirectionalDerivative vs Hydro::DIRECTIONAL_DERIVATIVES (build.rs const)"
    );
    let ni = <vshp::Model as FmuModel>::EVENT_INDICATORS;
    assert!(
        xml.contains(&format!(r#"numberOfEventIndicators="{ni}""#)),
        "numberOfEventIndicators vs Hydro::EVENT_INDICATORS"
    );
}
