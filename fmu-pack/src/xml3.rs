//! modelDescription.xml of FMI 3.0 (Co-Simulation, and Model Exchange
//! where the FMI 2.0 one offers it) from the same interface
//! table and ModelStructure as FMI 2.0's (`xml`, whose units, log
//! categories, attribute names and ModelStructure entries it shares).
//! Variables are `<Float64>` (the table's Real) and `<Int32>` (its Integer);
//! the ModelStructure names them by value reference. The
//! instantiationToken is the FMI 2.0 GUID, the string the binary checks.

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::shared::{event_indicator_name, INDEPENDENT};
use crate::vardef::{roles, Causality, Kind, VarDef};
use crate::xml::{
    dependencies_of, empty, end, index, model_variables, pairs, start, units_and_categories,
    unknown, Attributes, Entry, Xml,
};
use crate::Fmu;

/// The FMI 3.0 modelDescription.xml, whose instantiationToken is `guid`.
pub fn model_description(fmu: &Fmu, guid: &str) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_model_description(&mut w, fmu, guid);
    String::from_utf8(w.into_inner()).expect("UTF-8") + "\n"
}

/// Value reference of the variable called `name` (its table position).
fn value_reference(fmu: &Fmu, name: &str) -> usize {
    index(fmu, name) - 1
}

/// Value references of the event indicators of Model Exchange (none
/// without it), after the table's and the independent variable's.
fn event_indicators(fmu: &Fmu) -> std::ops::Range<usize> {
    let first = fmu.variables.len() + 1;
    let n = if fmu.model_exchange() {
        fmu.event_indicators
    } else {
        0
    };
    first..first + n
}

fn entry(element: &str) -> Entry<'_> {
    Entry {
        element,
        attr: "valueReference",
        of: value_reference,
    }
}

fn flag(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

fn write_model_description(w: &mut Xml, fmu: &Fmu, guid: &str) {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect("write to Vec");
    let id = fmu.model_identifier;
    start(
        w,
        "fmiModelDescription",
        &[
            ("fmiVersion", "3.0"),
            ("modelName", id),
            ("instantiationToken", guid),
            ("description", fmu.description),
            ("generationTool", fmu.generation_tool),
            ("variableNamingConvention", "flat"),
        ],
    );
    let directional = flag(fmu.directional_derivatives);
    if fmu.model_exchange() {
        empty(
            w,
            "ModelExchange",
            &[
                ("modelIdentifier", id),
                ("canGetAndSetFMUState", "true"),
                ("canSerializeFMUState", "true"),
                ("providesDirectionalDerivatives", directional),
                ("needsCompletedIntegratorStep", "true"),
            ],
        );
    }
    let order = fmu.max_output_derivative_order.to_string();
    empty(
        w,
        "CoSimulation",
        &[
            ("modelIdentifier", id),
            ("canGetAndSetFMUState", "true"),
            ("canSerializeFMUState", "true"),
            ("providesDirectionalDerivatives", directional),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("maxOutputDerivativeOrder", &order),
            ("providesIntermediateUpdate", "false"),
            ("mightReturnEarlyFromDoStep", "true"),
            ("hasEventMode", "false"),
        ],
    );
    units_and_categories(w, fmu);
    empty(w, "DefaultExperiment", fmu.default_experiment);

    // FMI 3.0 requires the independent variable, and makes event indicators
    // variables: their value references follow the table's (the binary
    // serves them through fmi3GetFloat64 alone).
    model_variables(w, fmu, write_variable, |w| {
        let time_vr = fmu.variables.len().to_string();
        empty(
            w,
            "Float64",
            &[
                ("name", INDEPENDENT),
                ("valueReference", &time_vr),
                ("description", "Simulation time"),
                ("causality", "independent"),
                ("variability", "continuous"),
            ],
        );
        for (k, vr) in event_indicators(fmu).enumerate() {
            let (name, vr) = (event_indicator_name(k), vr.to_string());
            let description = format!("Event indicator {} of Model Exchange", k + 1);
            empty(
                w,
                "Float64",
                &[
                    ("name", &name),
                    ("valueReference", &vr),
                    ("description", &description),
                    ("causality", "local"),
                    ("variability", "continuous"),
                ],
            );
        }
    });

    let structure = fmu.structure;
    let vars = fmu.variables;
    let vr = |v: &VarDef| v.vr as usize;
    start(w, "ModelStructure", &[]);
    for v in vars.iter().filter(|v| v.causality == Causality::Output) {
        unknown(
            w,
            fmu,
            &entry("Output"),
            vr(v),
            dependencies_of(structure.outputs, v),
        );
    }
    if fmu.model_exchange() {
        let e = entry("ContinuousStateDerivative");
        for v in vars.iter().filter(|v| v.derivative_of.is_some()) {
            unknown(w, fmu, &e, vr(v), dependencies_of(structure.derivatives, v));
        }
    }
    let e = entry("InitialUnknown");
    for v in vars.iter().filter(|v| roles::is_initial_unknown(vars, v)) {
        unknown(
            w,
            fmu,
            &e,
            vr(v),
            dependencies_of(structure.initial_unknowns, v),
        );
    }
    for vr in event_indicators(fmu) {
        // Without `dependencies`: depends on every known, true if vague.
        empty(w, "EventIndicator", &[("valueReference", &vr.to_string())]);
    }
    end(w, "ModelStructure");
    end(w, "fmiModelDescription");
}

fn write_variable(w: &mut Xml, fmu: &Fmu, v: &VarDef) {
    let derivative = v.derivative_of.map(|state| value_reference(fmu, state));
    let a = Attributes::of(v, derivative, true);
    let element = match v.kind {
        Kind::Real => "Float64",
        Kind::Integer => "Int32",
    };
    let attrs: Vec<_> = a.variable.into_iter().chain(a.of_type).collect();
    empty(w, element, &pairs(&attrs));
}
