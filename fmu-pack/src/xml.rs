//! modelDescription.xml from an FMU's interface table (quick-xml).

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use crate::shared::{guid_of, LOG_CATEGORIES};
use crate::vardef::{Causality, Initial, Kind, VarDef, Variability};
use crate::Fmu;

type Xml = Writer<Vec<u8>>;

/// The XML text and its GUID, which is a hash of the text with a placeholder
/// in the GUID's place: any change of the interface changes the GUID.
pub fn model_description(fmu: &Fmu) -> (String, String) {
    let placeholder = format!("@{}_GUID@", fmu.env_prefix());
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_model_description(&mut w, fmu, &placeholder);
    let text = String::from_utf8(w.into_inner()).expect("UTF-8") + "\n";
    let guid = guid_of(&text);
    (text.replace(&placeholder, &guid), guid)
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
fn index(fmu: &Fmu, name: &str) -> usize {
    fmu.variables
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("build.rs names `{name}`, which the interface table lacks"))
        + 1
}

/// The 1-based indices of `names`, ascending (as the standard requires of
/// `dependencies`).
fn indices(fmu: &Fmu, names: &[&str]) -> String {
    let mut i: Vec<usize> = names.iter().map(|n| index(fmu, n)).collect();
    i.sort_unstable();
    i.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")
}

/// Is `v` a continuous state (the state of a derivative variable)?
fn is_state(fmu: &Fmu, v: &VarDef) -> bool {
    fmu.variables
        .iter()
        .any(|d| d.derivative_of == Some(v.name))
}

pub(crate) fn causality(v: &VarDef) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

pub(crate) fn variability(v: &VarDef) -> &'static str {
    match v.variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
    }
}

pub(crate) fn kind(v: &VarDef) -> &'static str {
    match v.kind {
        Kind::Real => "Real",
        Kind::Integer => "Integer",
    }
}

fn initial(v: &VarDef) -> Option<&'static str> {
    v.initial.map(|i| match i {
        Initial::Exact => "exact",
        Initial::Calculated => "calculated",
    })
}

/// A number as the XML (and the documentation) show it.
pub(crate) fn number(v: &VarDef, x: f64) -> String {
    match v.kind {
        Kind::Integer => format!("{}", x as i64),
        Kind::Real => format!("{x:?}"),
    }
}

/// The outputs with their 1-based indices, in table order.
pub(crate) fn outputs<'a>(fmu: &'a Fmu) -> impl Iterator<Item = (usize, &'a VarDef)> + 'a {
    fmu.variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
}

fn write_model_description(w: &mut Xml, fmu: &Fmu, placeholder: &str) {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect("write to Vec");
    let id = fmu.model_identifier;
    let indicators = fmu.event_indicators.to_string();
    start(
        w,
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0"),
            ("modelName", id),
            ("guid", placeholder),
            ("description", fmu.description),
            ("generationTool", fmu.generation_tool),
            ("variableNamingConvention", "flat"),
            ("numberOfEventIndicators", &indicators),
        ],
    );
    let directional = if fmu.directional_derivatives {
        "true"
    } else {
        "false"
    };
    if fmu.model_exchange() {
        empty(
            w,
            "ModelExchange",
            &[
                ("modelIdentifier", id),
                ("canNotUseMemoryManagementFunctions", "true"),
                ("canGetAndSetFMUstate", "true"),
                ("canSerializeFMUstate", "true"),
                ("providesDirectionalDerivative", directional),
            ],
        );
    }
    let order = fmu.max_output_derivative_order.to_string();
    empty(
        w,
        "CoSimulation",
        &[
            ("modelIdentifier", id),
            ("canHandleVariableCommunicationStepSize", "true"),
            (
                "canInterpolateInputs",
                if fmu.can_interpolate_inputs {
                    "true"
                } else {
                    "false"
                },
            ),
            ("maxOutputDerivativeOrder", &order),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", directional),
        ],
    );

    start(w, "UnitDefinitions", &[]);
    for u in fmu.units {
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

    empty(w, "DefaultExperiment", fmu.default_experiment);

    start(w, "ModelVariables", &[]);
    for (i, v) in fmu.variables.iter().enumerate() {
        assert_eq!(
            v.vr as usize, i,
            "{}: value reference must equal the table position",
            v.name
        );
        write_variable(w, fmu, v);
    }
    end(w, "ModelVariables");

    start(w, "ModelStructure", &[]);
    let knowns = fmu.output_dependencies.map(|deps| {
        let mut knowns: Vec<usize> = deps.iter().map(|n| index(fmu, n)).collect();
        knowns.extend(
            fmu.variables
                .iter()
                .enumerate()
                .filter(|(_, v)| is_state(fmu, v))
                .map(|(i, _)| i + 1),
        );
        knowns.sort_unstable();
        knowns
            .iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(" ")
    });
    start(w, "Outputs", &[]);
    for (i, _) in outputs(fmu) {
        let i = i.to_string();
        let mut attrs = vec![("index", i.as_str())];
        if let Some(k) = &knowns {
            attrs.push(("dependencies", k));
        }
        empty(w, "Unknown", &attrs);
    }
    end(w, "Outputs");
    if fmu.model_exchange() {
        // Without `dependencies`: each may depend on every state and input.
        start(w, "Derivatives", &[]);
        for (i, _) in fmu
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.derivative_of.is_some())
        {
            empty(w, "Unknown", &[("index", &(i + 1).to_string())]);
        }
        end(w, "Derivatives");
    }
    start(w, "InitialUnknowns", &[]);
    for (i, v) in fmu.variables.iter().enumerate() {
        let idx = (i + 1).to_string();
        let calculated = v.initial == Some(Initial::Calculated);
        match v.causality {
            // Outputs, states and derivatives computed at initialisation.
            Causality::Output | Causality::Local
                if calculated
                    && (v.causality == Causality::Output
                        || v.derivative_of.is_some()
                        || is_state(fmu, v)) =>
            {
                empty(w, "Unknown", &[("index", &idx)]);
            }
            Causality::CalculatedParameter => {
                let deps = fmu
                    .calculated_dependencies
                    .iter()
                    .find(|(n, _)| *n == v.name)
                    .unwrap_or_else(|| panic!("build.rs lacks the dependencies of {}", v.name));
                empty(
                    w,
                    "Unknown",
                    &[("index", &idx), ("dependencies", &indices(fmu, deps.1))],
                );
            }
            _ => {}
        }
    }
    end(w, "InitialUnknowns");
    end(w, "ModelStructure");
    end(w, "fmiModelDescription");
}

fn write_variable(w: &mut Xml, fmu: &Fmu, v: &VarDef) {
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

    let (min, max, start_value) = (
        v.min.map(|x| number(v, x)),
        v.max.map(|x| number(v, x)),
        v.start.map(|x| number(v, x)),
    );
    let mut attrs: Vec<(&str, &str)> = Vec::new();
    let derivative = v.derivative_of.map(|state| index(fmu, state).to_string());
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
    empty(w, kind(v), &attrs);
    end(w, "ScalarVariable");
}
