//! The kinds of FMU variables a model's table is made of (name, value reference,
//! causality, variability, type, unit, start, description, dependencies).
//!
//! A model declares its variables once, as a `&'static [Variable]` whose value
//! references are the indices; the description writer ([`crate::description`]) and the
//! instance ([`crate::instance`]) read everything from it.

/// How a variable is set or computed (FMI `causality`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Simulation time.
    Independent,
    /// Set before initialisation, fixed afterwards.
    Parameter,
    /// Set by the importer at any time.
    Input,
    /// Computed by the unit.
    Output,
    /// Computed by the unit and readable, but not a signal to connect (the FMI 3.0 event
    /// indicators: the standard keeps them out of the initial unknowns, which list every
    /// output).
    Local,
}

impl Causality {
    /// The attribute value in modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Independent => "independent",
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// When a variable may change (FMI `variability`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialisation (every parameter: the model is built from the
    /// parameters once, at the end of initialisation).
    Fixed,
    /// Changes continuously in time.
    Continuous,
}

impl Variability {
    /// The attribute value in modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Continuous => "continuous",
        }
    }
}

/// The FMI type of a variable. Every value is kept as `f64` inside an instance;
/// integers and booleans are exact in it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// FMI 2 `Real`, FMI 3 `Float64`.
    Real,
    /// FMI 2 `Integer`, FMI 3 `Int32`.
    Integer,
    /// FMI 2 `Boolean`, FMI 3 `Boolean`.
    Boolean,
}

impl Kind {
    /// Element name in FMI 2 (`<Real .../>` inside `<ScalarVariable>`).
    pub fn fmi2_name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
        }
    }

    /// Element name in FMI 3 (`<Float64 .../>`).
    pub fn fmi3_name(self) -> &'static str {
        match self {
            Kind::Real => "Float64",
            Kind::Integer => "Int32",
            Kind::Boolean => "Boolean",
        }
    }
}

/// Which inputs an output depends on: a bit set over groups of inputs. Each input
/// names its group ([`Variable::group`]); an output depends on the inputs whose group
/// is in its set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Depends(pub u64);

impl Depends {
    /// No dependency (not an output).
    pub const NONE: Depends = Depends(0);

    /// Whether input `variable` (an input of the table) is in the set.
    pub fn contains(self, variable: &Variable) -> bool {
        self.0 & variable.group != 0
    }
}

/// One FMU variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// Variable name (flat naming convention).
    pub name: &'static str,
    /// Value reference (equal to the index in the model's table).
    pub vr: u32,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Type.
    pub kind: Kind,
    /// SI unit, declared in the UnitDefinitions; `None` for dimensionless values.
    pub unit: Option<&'static str>,
    /// Start value (parameters and inputs); `None` for time and outputs.
    pub start: Option<f64>,
    /// One-line description.
    pub description: &'static str,
    /// The inputs an output depends on (besides time and the continuous states).
    pub depends: Depends,
    /// The dependency group of an input (a bit of [`Depends`]); 0 for the others.
    pub group: u64,
    /// The value reference of the continuous state this variable is the time
    /// derivative of (FMI `derivative`), if any.
    pub derivative_of: Option<u32>,
}

/// The variable of `variables` with value reference `vr`, if any.
pub fn by_vr(variables: &'static [Variable], vr: u32) -> Option<&'static Variable> {
    variables.get(vr as usize)
}

/// The variable of `variables` called `name`, if any.
pub fn by_name(variables: &'static [Variable], name: &str) -> Option<&'static Variable> {
    variables.iter().find(|v| v.name == name)
}

/// Start values of all variables (0 for time and outputs), indexed by value reference.
pub fn start_values(variables: &[Variable]) -> Vec<f64> {
    variables.iter().map(|v| v.start.unwrap_or(0.0)).collect()
}

/// The bits of every parameter value, in value-reference order (to tell whether a
/// model was built from the parameters in `values`: a parameter set to the same value
/// keeps it).
pub fn parameter_bits(variables: &[Variable], values: &[f64]) -> Vec<u64> {
    variables
        .iter()
        .zip(values)
        .filter(|(v, _)| v.causality == Causality::Parameter)
        .map(|(_, value)| value.to_bits())
        .collect()
}

/// Checks the rules every table keeps: value references are indices, names are
/// unique, parameters and inputs have start values, only outputs have dependencies,
/// a derivative names a real variable. The message names the first offender.
pub fn check_table(variables: &[Variable]) -> Result<(), String> {
    for (i, v) in variables.iter().enumerate() {
        if v.vr as usize != i {
            return Err(format!("{}: value reference {} at index {i}", v.name, v.vr));
        }
        if variables[..i].iter().any(|w| w.name == v.name) {
            return Err(format!("duplicate name {}", v.name));
        }
        let needs_start = matches!(v.causality, Causality::Parameter | Causality::Input);
        if v.start.is_some() != needs_start {
            return Err(format!("{}: a start value exactly for parameters and inputs", v.name));
        }
        if v.causality != Causality::Output && v.depends != Depends::NONE {
            return Err(format!("{}: only outputs have dependencies", v.name));
        }
        if let Some(state) = v.derivative_of {
            if !variables.get(state as usize).is_some_and(|s| s.kind == Kind::Real) {
                return Err(format!("{}: derivative of {state}, not a real variable", v.name));
            }
        }
    }
    Ok(())
}
