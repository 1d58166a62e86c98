//! `modelDescription.xml` (FMI 2.0 and 3.0) and `documentation/index.html`, generated
//! from a model's [`ModelInfo`] and its variable table.
//!
//! The GUID (FMI 2) / instantiation token (FMI 3) is a hash of the description
//! generated with an empty token, so any change to the variables gives a new token and
//! an FMU whose binary and description disagree is refused at instantiation.

use std::fmt::Write as _;

use crate::instance::LOG_CATEGORIES;
use crate::variables::{Causality, Kind, Variability, Variable};
use crate::ModelInfo;

/// Which standard a description is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

/// A unit of the variables: its name, SI base-unit exponents (kg, m, s, rad), and the
/// type that carries it (`TypeDefinitions`: name and quantity). Variables name the
/// type (`declaredType`), not the unit, as the Modelica Reference-FMUs do.
struct UnitType {
    unit: &'static str,
    base: [i32; 4],
    type_name: &'static str,
    quantity: Option<&'static str>,
}

/// The unit of dimensionless Real variables: "1" (FMI 2.0 section 2.2.2).
const DIMENSIONLESS: &str = "1";

const UNIT_TYPES: &[UnitType] = &[
    UnitType {
        unit: "N",
        base: [1, 1, -2, 0],
        type_name: "Force",
        quantity: Some("Force"),
    },
    UnitType {
        unit: "kg",
        base: [1, 0, 0, 0],
        type_name: "Mass",
        quantity: Some("Mass"),
    },
    UnitType {
        unit: "kg/m",
        base: [1, -1, 0, 0],
        type_name: "LinearDensity",
        quantity: Some("LinearDensity"),
    },
    UnitType {
        unit: "m",
        base: [0, 1, 0, 0],
        type_name: "Length",
        quantity: Some("Length"),
    },
    UnitType {
        unit: "m/s",
        base: [0, 1, -1, 0],
        type_name: "Velocity",
        quantity: Some("Velocity"),
    },
    UnitType {
        unit: "m/s2",
        base: [0, 1, -2, 0],
        type_name: "Acceleration",
        quantity: Some("Acceleration"),
    },
    UnitType {
        unit: "rad/s",
        base: [0, 0, -1, 1],
        type_name: "AngularVelocity",
        quantity: Some("AngularVelocity"),
    },
    UnitType {
        unit: "N.s/m",
        base: [1, 0, -1, 0],
        type_name: "DampingCoefficient",
        quantity: Some("DampingCoefficient"),
    },
    UnitType {
        unit: "J",
        base: [1, 2, -2, 0],
        type_name: "Energy",
        quantity: Some("Energy"),
    },
    UnitType {
        unit: "s",
        base: [0, 0, 1, 0],
        type_name: "Time",
        quantity: Some("Time"),
    },
    UnitType {
        unit: "Hz",
        base: [0, 0, -1, 0],
        type_name: "Frequency",
        quantity: Some("Frequency"),
    },
    UnitType {
        unit: DIMENSIONLESS,
        base: [0, 0, 0, 0],
        type_name: "Dimensionless",
        quantity: None,
    },
];

/// The unit of a variable in the description: its own, "1" for a dimensionless
/// Real, none for Integer and Boolean variables.
pub fn unit_of(v: &Variable) -> Option<&'static str> {
    match (v.kind, v.unit) {
        (Kind::Real, None) => Some(DIMENSIONLESS),
        (Kind::Real, unit) => unit,
        _ => None,
    }
}

/// The ` declaredType="..."` attribute of a variable (empty for a unitless one).
fn declared_type(v: &Variable) -> String {
    let Some(unit) = unit_of(v) else { return String::new() };
    let t = UNIT_TYPES
        .iter()
        .find(|t| t.unit == unit)
        .unwrap_or_else(|| panic!("unit {unit} of {} has no type definition", v.name));
    format!(" declaredType=\"{}\"", t.type_name)
}

/// The instantiation token of `version`'s description: a 128-bit FNV-1a hash of the
/// description generated with an empty token, written as a braced UUID.
pub fn token(info: &ModelInfo, version: FmiVersion) -> String {
    let text = render(info, version, "");
    let bytes = text.as_bytes();
    let mut hash: u128 = 0x6c62272e07bb014262b821756295c58d;
    for &b in bytes {
        hash ^= b as u128;
        hash = hash.wrapping_mul(0x0000000001000000000000000000013B);
    }
    let h = format!("{hash:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// The complete `modelDescription.xml` for `version`.
pub fn model_description(info: &ModelInfo, version: FmiVersion) -> String {
    render(info, version, &token(info, version))
}

/// Formats a start value so that it reads back to the same `f64` (shortest
/// round-trip form, as Rust's `Display` gives).
fn number(value: f64) -> String {
    let text = format!("{value}");
    if text.contains('.') || text.contains('e') || text.contains("inf") || text.contains("NaN") {
        text
    } else {
        format!("{text}.0")
    }
}

fn start_attribute(v: &Variable) -> String {
    match (v.kind, v.start) {
        (_, None) => String::new(),
        (Kind::Real, Some(s)) => format!(" start=\"{}\"", number(s)),
        (Kind::Integer, Some(s)) => format!(" start=\"{}\"", s as i64),
        (Kind::Boolean, Some(s)) => format!(" start=\"{}\"", s != 0.0),
    }
}

/// `initial` is left to the standard's defaults (exact for parameters, calculated
/// for outputs) except where we must say it.
fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The value references output `output` depends on, in value-reference order: time
/// when the model says every output does (a built-in trajectory), the inputs of its
/// dependency set, and every continuous state.
pub fn dependencies(info: &ModelInfo, output: &Variable) -> Vec<u32> {
    info.variables
        .iter()
        .filter(|v| match v.causality {
            Causality::Independent => info.outputs_depend_on_time,
            Causality::Input => output.depends.contains(v),
            _ => info.states.contains(&v.vr),
        })
        .map(|v| v.vr)
        .collect()
}

/// A value reference as the standard numbers variables: FMI 2 indices are 1-based.
fn number_of(vr: u32, version: FmiVersion) -> u32 {
    match version {
        FmiVersion::Fmi2 => vr + 1,
        FmiVersion::Fmi3 => vr,
    }
}

fn join(numbers: &[u32]) -> String {
    numbers.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
}

fn render(info: &ModelInfo, version: FmiVersion, token: &str) -> String {
    let mut x = String::new();
    let id = info.identifier;
    let tool = info.generation_tool;
    let description = xml_escape(info.description);
    let indicators = info.event_indicators.len();
    let derivatives = info.provides_derivatives;
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    match version {
        FmiVersion::Fmi2 => {
            let _ = writeln!(
                x,
                "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{id}\" guid=\"{token}\" \
                 description=\"{description}\" generationTool=\"{tool}\" \
                 variableNamingConvention=\"flat\" numberOfEventIndicators=\"{indicators}\">"
            );
            let _ = writeln!(
                x,
                "  <ModelExchange modelIdentifier=\"{id}\" completedIntegratorStepNotNeeded=\"true\" \
                 canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" \
                 canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"{derivatives}\"/>"
            );
            let _ = writeln!(
                x,
                "  <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" \
                 canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" \
                 canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"{derivatives}\"/>"
            );
        }
        FmiVersion::Fmi3 => {
            let _ = writeln!(
                x,
                "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{id}\" instantiationToken=\"{token}\" \
                 description=\"{description}\" generationTool=\"{tool}\" variableNamingConvention=\"flat\">"
            );
            let _ = writeln!(
                x,
                "  <ModelExchange modelIdentifier=\"{id}\" needsCompletedIntegratorStep=\"false\" \
                 canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" \
                 providesDirectionalDerivatives=\"{derivatives}\" providesAdjointDerivatives=\"{derivatives}\"/>"
            );
            let _ = writeln!(
                x,
                "  <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" \
                 canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" hasEventMode=\"false\" \
                 providesDirectionalDerivatives=\"{derivatives}\" providesAdjointDerivatives=\"{derivatives}\"/>"
            );
        }
    }
    // The units the variables use, in the order of UNIT_TYPES.
    let used: Vec<&UnitType> = UNIT_TYPES
        .iter()
        .filter(|t| info.variables.iter().any(|v| unit_of(v) == Some(t.unit)))
        .collect();
    x.push_str("  <UnitDefinitions>\n");
    for t in &used {
        let mut base = String::new();
        for (symbol, exponent) in ["kg", "m", "s", "rad"].into_iter().zip(t.base) {
            if exponent != 0 {
                let _ = write!(base, " {symbol}=\"{exponent}\"");
            }
        }
        let _ = writeln!(
            x,
            "    <Unit name=\"{}\">\n      <BaseUnit{base}/>\n    </Unit>",
            t.unit
        );
    }
    x.push_str("  </UnitDefinitions>\n");
    x.push_str("  <TypeDefinitions>\n");
    for t in &used {
        let quantity = t.quantity.map(|q| format!(" quantity=\"{q}\"")).unwrap_or_default();
        let (name, unit) = (t.type_name, t.unit);
        let _ = match version {
            FmiVersion::Fmi2 => writeln!(
                x,
                "    <SimpleType name=\"{name}\">\n      <Real{quantity} unit=\"{unit}\"/>\n    </SimpleType>"
            ),
            FmiVersion::Fmi3 => writeln!(x, "    <Float64Type name=\"{name}\"{quantity} unit=\"{unit}\"/>"),
        };
    }
    x.push_str("  </TypeDefinitions>\n");
    x.push_str("  <LogCategories>\n");
    for (name, description) in LOG_CATEGORIES.iter().zip(info.log_descriptions) {
        let _ = writeln!(
            x,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            xml_escape(description)
        );
    }
    x.push_str("  </LogCategories>\n");
    let [start, stop, step] = info.default_experiment.map(number);
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"{start}\" stopTime=\"{stop}\" stepSize=\"{step}\"/>"
    );
    x.push_str("  <ModelVariables>\n");
    for v in info.variables {
        let common = format!(
            "name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
            v.name,
            v.vr,
            xml_escape(v.description),
            v.causality.name(),
            v.variability.name()
        );
        let unit = declared_type(v);
        let start = start_attribute(v);
        let derivative = v
            .derivative_of
            .map(|state| format!(" derivative=\"{}\"", number_of(state, version)))
            .unwrap_or_default();
        match version {
            FmiVersion::Fmi2 => {
                let _ = writeln!(
                    x,
                    "    <!-- index {} -->\n    <ScalarVariable {common}>\n      <{}{unit}{start}{derivative}/>\n    </ScalarVariable>",
                    v.vr + 1,
                    v.kind.fmi2_name()
                );
            }
            FmiVersion::Fmi3 => {
                // Integer and Boolean parameters are fixed too; FMI 3 wants
                // "discrete" for non-real variables that are not parameters (none here).
                let _ = writeln!(x, "    <{} {common}{unit}{start}{derivative}/>", v.kind.fmi3_name());
            }
        }
    }
    x.push_str("  </ModelVariables>\n");
    x.push_str("  <ModelStructure>\n");
    let outputs: Vec<&Variable> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let depends = |v: &Variable| {
        let numbers: Vec<u32> = dependencies(info, v)
            .into_iter()
            .map(|r| number_of(r, version))
            .collect();
        join(&numbers)
    };
    match version {
        FmiVersion::Fmi2 => {
            x.push_str("    <Outputs>\n");
            for v in &outputs {
                let _ = writeln!(
                    x,
                    "      <Unknown index=\"{}\" dependencies=\"{}\"/>",
                    v.vr + 1,
                    depends(v)
                );
            }
            x.push_str("    </Outputs>\n");
            if !info.derivatives.is_empty() {
                // No dependencies attribute: a derivative depends on every state and
                // input, which is what its absence means.
                x.push_str("    <Derivatives>\n");
                for vr in info.derivatives {
                    let _ = writeln!(x, "      <Unknown index=\"{}\"/>", vr + 1);
                }
                x.push_str("    </Derivatives>\n");
            }
            x.push_str("    <InitialUnknowns>\n");
            // No dependencies attribute: during initialisation an output depends on
            // every known (parameters included), which is what its absence means.
            for v in &outputs {
                let _ = writeln!(x, "      <Unknown index=\"{}\"/>", v.vr + 1);
            }
            x.push_str("    </InitialUnknowns>\n");
        }
        FmiVersion::Fmi3 => {
            for v in &outputs {
                let _ = writeln!(
                    x,
                    "    <Output valueReference=\"{}\" dependencies=\"{}\"/>",
                    v.vr,
                    depends(v)
                );
            }
            for vr in info.derivatives {
                let _ = writeln!(x, "    <ContinuousStateDerivative valueReference=\"{vr}\"/>");
            }
            for v in &outputs {
                let _ = writeln!(x, "    <InitialUnknown valueReference=\"{}\"/>", v.vr);
            }
            for vr in info.event_indicators {
                let _ = writeln!(x, "    <EventIndicator valueReference=\"{vr}\"/>");
            }
        }
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// `documentation/index.html`: what the unit does and every variable.
pub fn documentation(info: &ModelInfo, version: FmiVersion) -> String {
    let id = info.identifier;
    let standard = match version {
        FmiVersion::Fmi2 => "FMI 2.0",
        FmiVersion::Fmi3 => "FMI 3.0",
    };
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{id}</title>\n\
         <style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}table{{border-collapse:collapse}}\
         td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style></head>\n<body>\n\
         <h1>{id} ({standard}, Co-Simulation and Model Exchange)</h1>\n{}\n<table>\n\
         <tr><th>vr</th><th>name</th><th>causality</th>\
         <th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n",
        info.documentation
    );
    for v in info.variables {
        let kind = match version {
            FmiVersion::Fmi2 => v.kind.fmi2_name(),
            FmiVersion::Fmi3 => v.kind.fmi3_name(),
        };
        let start = match (v.kind, v.start) {
            (_, None) => String::new(),
            (Kind::Boolean, Some(s)) => (s != 0.0).to_string(),
            (Kind::Integer, Some(s)) => (s as i64).to_string(),
            (Kind::Real, Some(s)) => number(s),
        };
        let variability = match v.variability {
            Variability::Fixed => " (fixed)",
            Variability::Continuous => "",
        };
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td><code>{}</code></td><td>{}{variability}</td><td>{kind}</td><td>{}</td><td>{start}</td><td>{}</td></tr>",
            v.vr,
            v.name,
            v.causality.name(),
            unit_of(v).unwrap_or(""),
            xml_escape(v.description)
        );
    }
    h.push_str("</table>\n</body>\n</html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_unit_and_type_is_declared_once() {
        for (i, t) in UNIT_TYPES.iter().enumerate() {
            let later = &UNIT_TYPES[i + 1..];
            assert!(later.iter().all(|u| u.unit != t.unit), "unit {} twice", t.unit);
            assert!(
                later.iter().all(|u| u.type_name != t.type_name),
                "type {} twice",
                t.type_name
            );
        }
    }
}
