//! `modelDescription.xml` (FMI 2.0 and 3.0) and `documentation/index.html`, generated
//! from the variable table.
//!
//! The GUID (FMI 2) / instantiation token (FMI 3) is a hash of the description
//! generated with an empty token, so any change to the variables gives a new token and
//! an FMU whose binary and description disagree is refused at instantiation.

use std::fmt::Write as _;

use crate::variables::{Causality, Kind, Variability, Variable, VARIABLES};

/// The model identifier: the binary's file name and the prefix-free FMU name.
pub const MODEL_IDENTIFIER: &str = "CableRobot";

/// Which standard a description is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

/// The log categories the unit declares, with their descriptions. Messages of the
/// status categories are always sent to the importer's callback when it has one;
/// `logEvents` and `logCalls` only when logging is on and the category is enabled.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Entering and leaving infeasible poses, (re)building the robot",
    ),
    ("logStatusWarning", "Warnings, such as an infeasible pose"),
    ("logStatusDiscard", "Steps that cannot be computed and may be retried"),
    ("logStatusError", "Errors: illegal calls, bad values"),
    (
        "logStatusFatal",
        "Internal failures; the instance cannot be used any more",
    ),
    ("logCalls", "Every FMI call (verbose)"),
];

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

const DESCRIPTION: &str = "Cable tensions and dynamic stability index of a 4-1 cable robot \
(point-mass end-effector on four catenary or straight cables)";

/// The instantiation token of `version`'s description: a 128-bit FNV-1a hash of the
/// description generated with an empty token, written as a braced UUID.
pub fn token(version: FmiVersion) -> String {
    let text = render(version, "");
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
pub fn model_description(version: FmiVersion) -> String {
    render(version, &token(version))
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

/// Variables an output depends on, as FMI 2 indices (1-based) or FMI 3 value
/// references. Time comes first: every output follows the built-in spiral.
fn dependencies(output: &Variable, version: FmiVersion) -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| {
            v.causality == Causality::Independent || (v.causality == Causality::Input && output.depends.contains(v))
        })
        .map(|v| match version {
            FmiVersion::Fmi2 => v.vr + 1,
            FmiVersion::Fmi3 => v.vr,
        })
        .collect()
}

fn join(numbers: &[u32]) -> String {
    numbers.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
}

fn render(version: FmiVersion, token: &str) -> String {
    let mut x = String::new();
    let id = MODEL_IDENTIFIER;
    let tool = concat!("cablestab-fmu ", env!("CARGO_PKG_VERSION"));
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    match version {
        FmiVersion::Fmi2 => {
            let _ = writeln!(
                x,
                "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{id}\" guid=\"{token}\" \
                 description=\"{DESCRIPTION}\" generationTool=\"{tool}\" \
                 variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">"
            );
            let _ = writeln!(
                x,
                "  <ModelExchange modelIdentifier=\"{id}\" completedIntegratorStepNotNeeded=\"true\" \
                 canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" \
                 canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"true\"/>"
            );
            let _ = writeln!(
                x,
                "  <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" \
                 canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" \
                 canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"true\"/>"
            );
        }
        FmiVersion::Fmi3 => {
            let _ = writeln!(
                x,
                "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{id}\" instantiationToken=\"{token}\" \
                 description=\"{DESCRIPTION}\" generationTool=\"{tool}\" variableNamingConvention=\"flat\">"
            );
            let _ = writeln!(
                x,
                "  <ModelExchange modelIdentifier=\"{id}\" needsCompletedIntegratorStep=\"false\" \
                 canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" \
                 providesDirectionalDerivatives=\"true\" providesAdjointDerivatives=\"true\"/>"
            );
            let _ = writeln!(
                x,
                "  <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" \
                 canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" hasEventMode=\"false\" \
                 providesDirectionalDerivatives=\"true\" providesAdjointDerivatives=\"true\"/>"
            );
        }
    }
    x.push_str("  <UnitDefinitions>\n");
    for t in UNIT_TYPES {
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
    for t in UNIT_TYPES {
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
    for (name, description) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            xml_escape(description)
        );
    }
    x.push_str("  </LogCategories>\n");
    x.push_str("  <DefaultExperiment startTime=\"0.0\" stopTime=\"10.0\" stepSize=\"0.01\"/>\n");
    x.push_str("  <ModelVariables>\n");
    for v in VARIABLES {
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
        match version {
            FmiVersion::Fmi2 => {
                let _ = writeln!(
                    x,
                    "    <!-- index {} -->\n    <ScalarVariable {common}>\n      <{}{unit}{start}/>\n    </ScalarVariable>",
                    v.vr + 1,
                    v.kind.fmi2_name()
                );
            }
            FmiVersion::Fmi3 => {
                // Integer and Boolean parameters are fixed too; FMI 3 wants
                // "discrete" for non-real variables that are not parameters (none here).
                let _ = writeln!(x, "    <{} {common}{unit}{start}/>", v.kind.fmi3_name());
            }
        }
    }
    x.push_str("  </ModelVariables>\n");
    x.push_str("  <ModelStructure>\n");
    let outputs: Vec<&Variable> = VARIABLES.iter().filter(|v| v.causality == Causality::Output).collect();
    match version {
        FmiVersion::Fmi2 => {
            x.push_str("    <Outputs>\n");
            for v in &outputs {
                let _ = writeln!(
                    x,
                    "      <Unknown index=\"{}\" dependencies=\"{}\"/>",
                    v.vr + 1,
                    join(&dependencies(v, version))
                );
            }
            x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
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
                    join(&dependencies(v, version))
                );
            }
            for v in &outputs {
                let _ = writeln!(x, "    <InitialUnknown valueReference=\"{}\"/>", v.vr);
            }
        }
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// `documentation/index.html`: what the unit does and every variable.
pub fn documentation(version: FmiVersion) -> String {
    let standard = match version {
        FmiVersion::Fmi2 => "FMI 2.0",
        FmiVersion::Fmi3 => "FMI 3.0",
    };
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{MODEL_IDENTIFIER}</title>\n\
         <style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}table{{border-collapse:collapse}}\
         td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style></head>\n<body>\n\
         <h1>{MODEL_IDENTIFIER} ({standard}, Co-Simulation and Model Exchange)</h1>\n\
         <p>{DESCRIPTION}. Each evaluation solves the exact min-variance tension distribution and the \
         stability index of the cablestab core. No continuous states: the outputs are algebraic functions \
         of the pose (and of time when <code>trajectory_source = 1</code>, the paper's spiral, so a bare \
         simulation over the default 0..10 s reproduces the paper's study).</p>\n\
         <p>An infeasible pose gives <code>feasible = 0</code> and zero tension and stability outputs, \
         with one warning each time the robot enters infeasibility. A NaN or infinite value is refused \
         with an error naming the variable.</p>\n<table>\n<tr><th>vr</th><th>name</th><th>causality</th>\
         <th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n"
    );
    for v in VARIABLES {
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
    fn tokens_differ_per_version_and_are_stable() {
        assert_ne!(token(FmiVersion::Fmi2), token(FmiVersion::Fmi3));
        assert_eq!(token(FmiVersion::Fmi2), token(FmiVersion::Fmi2));
        assert!(model_description(FmiVersion::Fmi2).contains(&token(FmiVersion::Fmi2)));
    }

    #[test]
    fn units_through_declared_types_and_one_for_dimensionless() {
        for version in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            let xml = model_description(version);
            // No unit attribute on a variable: only type definitions carry units.
            let variables = &xml[xml.find("<ModelVariables>").unwrap()..];
            assert!(!variables.contains(" unit="), "{version:?}");
            assert!(xml.contains("<Unit name=\"1\">"));
            let omega = variables
                .lines()
                .skip_while(|l| !l.contains("\"omega_s\""))
                .take(3)
                .collect::<String>();
            assert!(omega.contains("declaredType=\"Dimensionless\""), "{omega}");
        }
        assert_eq!(
            model_description(FmiVersion::Fmi2)
                .matches("canNotUseMemoryManagementFunctions=\"true\"")
                .count(),
            2
        );
    }

    #[test]
    fn every_output_depends_on_time() {
        let xml = model_description(FmiVersion::Fmi3);
        assert_eq!(xml.matches("<Output ").count(), xml.matches("dependencies=\"0").count());
    }
}
