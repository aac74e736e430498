//! modelDescription.xml from an FMU's interface table (quick-xml).

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use crate::shared::{guid_of, LOG_CATEGORIES};
use crate::vardef::{
    roles, Causality, Dependencies, DependencyKind, Initial, Kind, VarDef, Variability,
};
use crate::Fmu;

pub(crate) type Xml = Writer<Vec<u8>>;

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

pub(crate) fn empty(w: &mut Xml, name: &str, attrs: &[(&str, &str)]) {
    let e = BytesStart::new(name).with_attributes(attrs.iter().copied());
    w.write_event(Event::Empty(e)).expect("write to Vec");
}

pub(crate) fn start(w: &mut Xml, name: &str, attrs: &[(&str, &str)]) {
    let e = BytesStart::new(name).with_attributes(attrs.iter().copied());
    w.write_event(Event::Start(e)).expect("write to Vec");
}

pub(crate) fn end(w: &mut Xml, name: &str) {
    w.write_event(Event::End(BytesEnd::new(name)))
        .expect("write to Vec");
}

/// 1-based position in ModelVariables of the variable called `name`.
pub(crate) fn index(fmu: &Fmu, name: &str) -> usize {
    fmu.variables
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| {
            panic!("the ModelStructure names `{name}`, which the interface table lacks")
        })
        + 1
}

/// The variables with their 1-based indices, in table order.
fn indexed<'a>(fmu: &'a Fmu) -> impl Iterator<Item = (usize, &'a VarDef)> + 'a {
    fmu.variables.iter().enumerate().map(|(i, v)| (i + 1, v))
}

/// The knowns of `v` in one list of the ModelStructure (an empty list means
/// "depends on none"). An unknown the table lacks is written without
/// `dependencies`, "depends on every known": true, if vague, so that the
/// build still runs the model's test that regenerates the table (and fails
/// until it is).
pub(crate) fn dependencies_of(
    list: &[Dependencies],
    v: &VarDef,
) -> Option<&'static [(&'static str, DependencyKind)]> {
    let found = list.iter().find(|d| d.unknown == v.name);
    if found.is_none() {
        println!(
            "cargo:warning=the ModelStructure table lacks `{}`: regenerate it (FMU_STRUCTURE_WRITE=1, see its header)",
            v.name
        );
    }
    found.map(|d| d.knowns)
}

/// How a ModelStructure entry names variables: FMI 2.0 `<Unknown index=..>`
/// by 1-based index, FMI 3.0 `<Output valueReference=..>` and its siblings
/// by value reference.
pub(crate) struct Entry<'a> {
    pub(crate) element: &'a str,
    pub(crate) attr: &'a str,
    pub(crate) of: fn(&Fmu, &str) -> usize,
}

/// FMI 2.0's `<Unknown>`.
const UNKNOWN: Entry = Entry {
    element: "Unknown",
    attr: "index",
    of: index,
};

/// One entry of the ModelStructure: its knowns in ascending order, as both
/// standards require; `dependenciesKind` only where some known is not
/// `dependent`, the meaning of its absence.
pub(crate) fn unknown(
    w: &mut Xml,
    fmu: &Fmu,
    e: &Entry,
    i: usize,
    knowns: Option<&[(&str, DependencyKind)]>,
) {
    let idx = i.to_string();
    let Some(knowns) = knowns else {
        return empty(w, e.element, &[(e.attr, &idx)]);
    };
    let mut k: Vec<(usize, DependencyKind)> = knowns
        .iter()
        .map(|(n, kind)| ((e.of)(fmu, n), *kind))
        .collect();
    k.sort_unstable();
    let deps = k
        .iter()
        .map(|(i, _)| i.to_string())
        .collect::<Vec<_>>()
        .join(" ");
    let kinds = k
        .iter()
        .map(|(_, kind)| kind_name(*kind))
        .collect::<Vec<_>>()
        .join(" ");
    let mut attrs = vec![(e.attr, idx.as_str()), ("dependencies", deps.as_str())];
    if k.iter().any(|(_, kind)| *kind != DependencyKind::Dependent) {
        attrs.push(("dependenciesKind", &kinds));
    }
    empty(w, e.element, &attrs);
}

fn kind_name(kind: DependencyKind) -> &'static str {
    match kind {
        DependencyKind::Dependent => "dependent",
        DependencyKind::Tunable => "tunable",
        DependencyKind::Fixed => "fixed",
        DependencyKind::Constant => "constant",
    }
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

pub(crate) fn initial(v: &VarDef) -> Option<&'static str> {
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

/// A variable's attributes, in the order both standards write them: those
/// of the variable (FMI 2.0's `<ScalarVariable>`) and those of its type
/// (FMI 2.0's `<Real>`/`<Integer>`), which FMI 3.0 writes on one element.
pub(crate) struct Attributes {
    pub(crate) variable: Vec<(&'static str, String)>,
    pub(crate) of_type: Vec<(&'static str, String)>,
}

impl Attributes {
    /// `v`'s attributes, `derivative` naming its state as the standard
    /// does (FMI 2.0 by index, FMI 3.0 by value reference); `variability`
    /// also where it is `continuous`, the default (FMI 2.0 leaves it out).
    pub(crate) fn of(v: &VarDef, derivative: Option<usize>, always_variability: bool) -> Self {
        let mut variable = vec![
            ("name", v.name.to_string()),
            ("valueReference", v.vr.to_string()),
            ("description", v.description.to_string()),
            ("causality", causality(v).to_string()),
        ];
        if always_variability || v.variability != Variability::Continuous {
            variable.push(("variability", variability(v).to_string()));
        }
        variable.extend(initial(v).map(|i| ("initial", i.to_string())));
        let mut of_type: Vec<(&'static str, String)> = derivative
            .map(|d| ("derivative", d.to_string()))
            .into_iter()
            .collect();
        of_type.extend(v.unit.map(|u| ("unit", u.to_string())));
        of_type.extend(v.display_unit.map(|d| ("displayUnit", d.to_string())));
        for (name, x) in [("min", v.min), ("max", v.max), ("start", v.start)] {
            of_type.extend(x.map(|x| (name, number(v, x))));
        }
        Attributes { variable, of_type }
    }
}

/// Attribute pairs as quick-xml takes them.
pub(crate) fn pairs<'a>(attrs: &'a [(&'static str, String)]) -> Vec<(&'static str, &'a str)> {
    attrs.iter().map(|(n, v)| (*n, v.as_str())).collect()
}

/// `<ModelVariables>`: the table's variables, each written by `variable`
/// (value reference = table position, as both standards' numbering here
/// assumes), then `more` (FMI 3.0's variables beyond the table).
pub(crate) fn model_variables(
    w: &mut Xml,
    fmu: &Fmu,
    variable: fn(&mut Xml, &Fmu, &VarDef),
    more: impl FnOnce(&mut Xml),
) {
    start(w, "ModelVariables", &[]);
    for (i, v) in fmu.variables.iter().enumerate() {
        assert_eq!(
            v.vr as usize, i,
            "{}: value reference must equal the table position",
            v.name
        );
        variable(w, fmu, v);
    }
    more(w);
    end(w, "ModelVariables");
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

    units_and_categories(w, fmu);

    empty(w, "DefaultExperiment", fmu.default_experiment);

    model_variables(w, fmu, write_variable, |_| ());

    start(w, "ModelStructure", &[]);
    let structure = fmu.structure;
    start(w, "Outputs", &[]);
    for (i, v) in outputs(fmu) {
        unknown(w, fmu, &UNKNOWN, i, dependencies_of(structure.outputs, v));
    }
    end(w, "Outputs");
    if fmu.model_exchange() {
        start(w, "Derivatives", &[]);
        for (i, v) in indexed(fmu).filter(|(_, v)| v.derivative_of.is_some()) {
            unknown(
                w,
                fmu,
                &UNKNOWN,
                i,
                dependencies_of(structure.derivatives, v),
            );
        }
        end(w, "Derivatives");
    }
    start(w, "InitialUnknowns", &[]);
    for (i, v) in indexed(fmu).filter(|(_, v)| roles::is_initial_unknown(fmu.variables, v)) {
        unknown(
            w,
            fmu,
            &UNKNOWN,
            i,
            dependencies_of(structure.initial_unknowns, v),
        );
    }
    end(w, "InitialUnknowns");
    end(w, "ModelStructure");
    end(w, "fmiModelDescription");
}

/// `<UnitDefinitions>` and `<LogCategories>`, the same in FMI 2.0 and 3.0.
pub(crate) fn units_and_categories(w: &mut Xml, fmu: &Fmu) {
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
}

fn write_variable(w: &mut Xml, fmu: &Fmu, v: &VarDef) {
    let derivative = v.derivative_of.map(|state| index(fmu, state));
    let a = Attributes::of(v, derivative, false);
    start(w, "ScalarVariable", &pairs(&a.variable));
    empty(w, kind(v), &pairs(&a.of_type));
    end(w, "ScalarVariable");
}
