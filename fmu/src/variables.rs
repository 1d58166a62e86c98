//! The one table of FMU variables.
//!
//! Every variable of the unit is declared once, in [`VARIABLES`]: its name, value
//! reference, causality, variability, type, unit, start value, description and (for
//! outputs) the inputs it depends on. The same table gives the value-reference
//! constants in [`vr`] that the code uses, the `modelDescription.xml` of FMI 2.0 and
//! FMI 3.0 ([`crate::description`]) and the variable list of
//! `documentation/index.html`, so the description can never drift from the code.
//!
//! Value references are the table indices (checked by a unit test), which lets an
//! instance keep all values in one flat array indexed by value reference.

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
}

impl Causality {
    /// The attribute value in modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Independent => "independent",
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// When a variable may change (FMI `variability`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialisation (all parameters: changing the robot means a new
    /// midline top z_M, computed once).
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

/// Which inputs an output depends on: a bit set over [`Variable`] groups. Time is a
/// dependency of every output because the built-in spiral makes the pose a function
/// of time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Depends(pub u8);

impl Depends {
    /// No dependency (not an output).
    pub const NONE: Depends = Depends(0);
    /// Input x (and time).
    pub const X: Depends = Depends(1);
    /// Input y (and time).
    pub const Y: Depends = Depends(2);
    /// Input z (and time).
    pub const Z: Depends = Depends(4);
    /// The whole position.
    pub const POSITION: Depends = Depends(7);
    /// The velocity.
    pub const VELOCITY: Depends = Depends(8);
    /// The acceleration.
    pub const ACCELERATION: Depends = Depends(16);
    /// The external force.
    pub const FORCE: Depends = Depends(32);
    /// What the tension distribution needs: position, acceleration and force (not the
    /// velocity: the end-effector is a point mass).
    pub const LOAD: Depends = Depends(7 | 16 | 32);
    /// Every input.
    pub const ALL: Depends = Depends(63);

    /// Whether input `variable` (an input of the table) is in the set.
    pub fn contains(self, variable: &Variable) -> bool {
        let bit = match variable.vr {
            vr::X => 1,
            vr::Y => 2,
            vr::Z => 4,
            vr::VX | vr::VY | vr::VZ => 8,
            vr::AX | vr::AY | vr::AZ => 16,
            vr::FX | vr::FY | vr::FZ => 32,
            _ => 0,
        };
        self.0 & bit != 0
    }
}

/// One FMU variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// Variable name (flat naming convention).
    pub name: &'static str,
    /// Value reference (equal to the index in [`VARIABLES`]).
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
    /// The inputs an output depends on (besides time).
    pub depends: Depends,
}

macro_rules! variables {
    ($( $ident:ident = $vr:literal, $name:literal, $caus:ident, $var:ident, $kind:ident,
        $unit:expr, $start:expr, $deps:ident, $desc:literal; )*) => {
        /// Value references, named as in the table.
        pub mod vr {
            $( #[doc = $desc] pub const $ident: u32 = $vr; )*
        }
        /// All variables, in value-reference order.
        pub const VARIABLES: &[Variable] = &[
            $( Variable {
                name: $name,
                vr: $vr,
                causality: Causality::$caus,
                variability: Variability::$var,
                kind: Kind::$kind,
                unit: $unit,
                start: $start,
                description: $desc,
                depends: Depends::$deps,
            }, )*
        ];
    };
}

const M: Option<&str> = Some("m");
const N: Option<&str> = Some("N");
const NONE: Option<&str> = None;
/// The paper's spiral at t = 0 (SPEC section 5): P = (28.5, 20, 10) m,
/// v = (0, R w, 0), a = (-R w^2, 0, a_z).
const SPIRAL_SPEED: f64 = 10.0 * 0.2 * std::f64::consts::PI;
const SPIRAL_CENTRIPETAL: f64 = -10.0 * 0.2 * std::f64::consts::PI * 0.2 * std::f64::consts::PI;

variables! {
    TIME = 0, "time", Independent, Continuous, Real, Some("s"), None, NONE, "Simulation time";

    B1_X = 1, "B1_x", Parameter, Fixed, Real, M, Some(0.0), NONE, "Pulley exit point B1, x";
    B1_Y = 2, "B1_y", Parameter, Fixed, Real, M, Some(0.0), NONE, "Pulley exit point B1, y";
    B1_Z = 3, "B1_z", Parameter, Fixed, Real, M, Some(23.0), NONE, "Pulley exit point B1, z";
    B2_X = 4, "B2_x", Parameter, Fixed, Real, M, Some(100.0), NONE, "Pulley exit point B2, x";
    B2_Y = 5, "B2_y", Parameter, Fixed, Real, M, Some(0.0), NONE, "Pulley exit point B2, y";
    B2_Z = 6, "B2_z", Parameter, Fixed, Real, M, Some(23.0), NONE, "Pulley exit point B2, z";
    B3_X = 7, "B3_x", Parameter, Fixed, Real, M, Some(100.0), NONE, "Pulley exit point B3, x";
    B3_Y = 8, "B3_y", Parameter, Fixed, Real, M, Some(90.0), NONE, "Pulley exit point B3, y";
    B3_Z = 9, "B3_z", Parameter, Fixed, Real, M, Some(23.0), NONE, "Pulley exit point B3, z";
    B4_X = 10, "B4_x", Parameter, Fixed, Real, M, Some(0.0), NONE, "Pulley exit point B4, x";
    B4_Y = 11, "B4_y", Parameter, Fixed, Real, M, Some(90.0), NONE, "Pulley exit point B4, y";
    B4_Z = 12, "B4_z", Parameter, Fixed, Real, M, Some(23.0), NONE, "Pulley exit point B4, z";
    RHO = 13, "rho", Parameter, Fixed, Real, Some("kg/m"), Some(0.188), NONE, "Cable linear density";
    MASS = 14, "m_p", Parameter, Fixed, Real, Some("kg"), Some(50.0), NONE, "End-effector mass";
    T_MIN = 15, "T_min", Parameter, Fixed, Real, N, Some(10.0), NONE, "Lower tension bound (at the end-effector)";
    T_MAX = 16, "T_max", Parameter, Fixed, Real, N, Some(10000.0), NONE, "Upper tension bound (at both ends)";
    R_MAX = 17, "r_max", Parameter, Fixed, Real, NONE, Some(0.1), NONE, "Sag-to-span limit (catenary only)";
    GRAVITY = 18, "g", Parameter, Fixed, Real, Some("m/s2"), Some(9.8), NONE, "Gravitational acceleration";
    V_MAX = 19, "v_max", Parameter, Fixed, Real, Some("m/s"), Some(10.0), NONE, "Maximum extreme speed of the velocity function f(v)";
    P1 = 20, "p1", Parameter, Fixed, Real, NONE, Some(0.5), NONE, "Weight of R_Th in the stability index";
    P2 = 21, "p2", Parameter, Fixed, Real, NONE, Some(0.5), NONE, "Weight of R_sh in the stability index";
    Q1 = 22, "q1", Parameter, Fixed, Real, NONE, Some(0.5), NONE, "Weight of R_Tv in the stability index";
    Q2 = 23, "q2", Parameter, Fixed, Real, NONE, Some(0.5), NONE, "Weight of R_sv in the stability index";
    Z_M = 24, "z_M", Parameter, Fixed, Real, M, Some(0.0), NONE, "Top of the vertical midline; 0 = computed (highest statically feasible midline point)";
    CABLE_MODEL = 25, "cable_model", Parameter, Fixed, Integer, NONE, Some(2.0), NONE, "Cable model: 1 straight, 2 catenary";
    VELOCITY_INFLUENCE = 26, "velocity_influence", Parameter, Fixed, Boolean, NONE, Some(1.0), NONE, "Apply the velocity function: Omega_d = Omega_s f(v) (false: Omega_d = Omega_s)";
    TRAJECTORY_SOURCE = 27, "trajectory_source", Parameter, Fixed, Integer, NONE, Some(1.0), NONE, "Pose source: 0 the inputs, 1 the built-in spiral of the paper";
    SPIRAL_RADIUS = 28, "spiral_R", Parameter, Fixed, Real, M, Some(10.0), NONE, "Spiral radius R";
    SPIRAL_OMEGA = 29, "spiral_omega", Parameter, Fixed, Real, Some("rad/s"), Some(0.2 * std::f64::consts::PI), NONE, "Spiral angular speed w";
    SPIRAL_XC = 30, "spiral_xc", Parameter, Fixed, Real, M, Some(18.5), NONE, "Spiral centre, x";
    SPIRAL_YC = 31, "spiral_yc", Parameter, Fixed, Real, M, Some(20.0), NONE, "Spiral centre, y";
    SPIRAL_Z0 = 32, "spiral_z0", Parameter, Fixed, Real, M, Some(10.0), NONE, "Spiral start height";
    SPIRAL_V0 = 33, "spiral_v0", Parameter, Fixed, Real, Some("m/s"), Some(0.0), NONE, "Spiral initial vertical speed v0";
    SPIRAL_A = 34, "spiral_a", Parameter, Fixed, Real, Some("m/s2"), Some(-0.2), NONE, "Spiral vertical acceleration a";

    X = 35, "x", Input, Continuous, Real, M, Some(28.5), NONE, "End-effector position, x";
    Y = 36, "y", Input, Continuous, Real, M, Some(20.0), NONE, "End-effector position, y";
    Z = 37, "z", Input, Continuous, Real, M, Some(10.0), NONE, "End-effector position, z";
    VX = 38, "vx", Input, Continuous, Real, Some("m/s"), Some(0.0), NONE, "End-effector velocity, x";
    VY = 39, "vy", Input, Continuous, Real, Some("m/s"), Some(SPIRAL_SPEED), NONE, "End-effector velocity, y";
    VZ = 40, "vz", Input, Continuous, Real, Some("m/s"), Some(0.0), NONE, "End-effector velocity, z";
    AX = 41, "ax", Input, Continuous, Real, Some("m/s2"), Some(SPIRAL_CENTRIPETAL), NONE, "End-effector acceleration, x";
    AY = 42, "ay", Input, Continuous, Real, Some("m/s2"), Some(0.0), NONE, "End-effector acceleration, y";
    AZ = 43, "az", Input, Continuous, Real, Some("m/s2"), Some(-0.2), NONE, "End-effector acceleration, z";
    FX = 44, "fex", Input, Continuous, Real, N, Some(0.0), NONE, "External force on the end-effector, x";
    FY = 45, "fey", Input, Continuous, Real, N, Some(0.0), NONE, "External force on the end-effector, y";
    FZ = 46, "fez", Input, Continuous, Real, N, Some(0.0), NONE, "External force on the end-effector, z";

    T1 = 47, "T1", Output, Continuous, Real, N, None, LOAD, "Tension of cable 1 at the end-effector";
    T2 = 48, "T2", Output, Continuous, Real, N, None, LOAD, "Tension of cable 2 at the end-effector";
    T3 = 49, "T3", Output, Continuous, Real, N, None, LOAD, "Tension of cable 3 at the end-effector";
    T4 = 50, "T4", Output, Continuous, Real, N, None, LOAD, "Tension of cable 4 at the end-effector";
    TB1 = 51, "TB1", Output, Continuous, Real, N, None, LOAD, "Tension of cable 1 at the pulley";
    TB2 = 52, "TB2", Output, Continuous, Real, N, None, LOAD, "Tension of cable 2 at the pulley";
    TB3 = 53, "TB3", Output, Continuous, Real, N, None, LOAD, "Tension of cable 3 at the pulley";
    TB4 = 54, "TB4", Output, Continuous, Real, N, None, LOAD, "Tension of cable 4 at the pulley";
    H1 = 55, "H1", Output, Continuous, Real, N, None, LOAD, "Horizontal force of cable 1";
    H2 = 56, "H2", Output, Continuous, Real, N, None, LOAD, "Horizontal force of cable 2";
    H3 = 57, "H3", Output, Continuous, Real, N, None, LOAD, "Horizontal force of cable 3";
    H4 = 58, "H4", Output, Continuous, Real, N, None, LOAD, "Horizontal force of cable 4";
    L1 = 59, "L1", Output, Continuous, Real, M, None, LOAD, "Length of cable 1";
    L2 = 60, "L2", Output, Continuous, Real, M, None, LOAD, "Length of cable 2";
    L3 = 61, "L3", Output, Continuous, Real, M, None, LOAD, "Length of cable 3";
    L4 = 62, "L4", Output, Continuous, Real, M, None, LOAD, "Length of cable 4";
    SAG1 = 63, "sag1", Output, Continuous, Real, M, None, LOAD, "Sag of cable 1 (largest vertical gap to the chord)";
    SAG2 = 64, "sag2", Output, Continuous, Real, M, None, LOAD, "Sag of cable 2";
    SAG3 = 65, "sag3", Output, Continuous, Real, M, None, LOAD, "Sag of cable 3";
    SAG4 = 66, "sag4", Output, Continuous, Real, M, None, LOAD, "Sag of cable 4";
    SAG_RATIO1 = 67, "sag_ratio1", Output, Continuous, Real, NONE, None, LOAD, "Sag-to-span ratio of cable 1";
    SAG_RATIO2 = 68, "sag_ratio2", Output, Continuous, Real, NONE, None, LOAD, "Sag-to-span ratio of cable 2";
    SAG_RATIO3 = 69, "sag_ratio3", Output, Continuous, Real, NONE, None, LOAD, "Sag-to-span ratio of cable 3";
    SAG_RATIO4 = 70, "sag_ratio4", Output, Continuous, Real, NONE, None, LOAD, "Sag-to-span ratio of cable 4";
    OMEGA_S = 71, "omega_s", Output, Continuous, Real, NONE, None, LOAD, "Static stability index Omega_s";
    F_V = 72, "f_v", Output, Continuous, Real, NONE, None, VELOCITY, "Velocity function f(v) = 1 - |v|^2/v_max^2 (1 when the velocity influence is off)";
    OMEGA_D = 73, "omega_d", Output, Continuous, Real, NONE, None, ALL, "Dynamic stability index Omega_d = Omega_s f(v)";
    R_TH = 74, "R_Th", Output, Continuous, Real, NONE, None, LOAD, "Horizontal tension factor T_P,min / T_Q,min";
    R_SH = 75, "R_sh", Output, Continuous, Real, NONE, None, LOAD, "Horizontal position factor tan(gamma_P) / tan(gamma_Q)";
    R_TV = 76, "R_Tv", Output, Continuous, Real, NONE, None, LOAD, "Vertical tension factor T_Q,min / T_M,min";
    R_SV = 77, "R_sv", Output, Continuous, Real, NONE, None, LOAD, "Vertical position factor tan(gamma_M) / tan(gamma_Q)";
    WEAKEST_CABLE = 78, "weakest_cable", Output, Continuous, Real, NONE, None, LOAD, "Cable with the smallest tension at P, 1..4 (0 when infeasible)";
    FEASIBLE = 79, "feasible", Output, Continuous, Real, NONE, None, LOAD, "1 when a tension distribution within the bounds exists, else 0";
    RESIDUAL = 80, "residual", Output, Continuous, Real, NONE, None, LOAD, "Relative equilibrium residual of the distribution";
    POSE_X = 81, "pose_x", Output, Continuous, Real, M, None, X, "Position used, x (the input or the built-in spiral)";
    POSE_Y = 82, "pose_y", Output, Continuous, Real, M, None, Y, "Position used, y";
    POSE_Z = 83, "pose_z", Output, Continuous, Real, M, None, Z, "Position used, z";
}

/// Number of variables (and size of an instance's value array).
pub const COUNT: usize = VARIABLES.len();

/// The variable with value reference `vr`, if any.
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    VARIABLES.get(vr as usize)
}

/// The variable called `name`, if any.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// Start values of all variables (0 for time and outputs), indexed by value reference.
pub fn start_values() -> [f64; COUNT] {
    std::array::from_fn(|i| VARIABLES[i].start.unwrap_or(0.0))
}

/// The output value references of the four cables of one kind, e.g. `cables(vr::T1)`.
pub fn cables(first: u32) -> [u32; 4] {
    [first, first + 1, first + 2, first + 3]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_indices_and_names_unique() {
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.vr as usize, i, "{}", v.name);
            assert_eq!(by_name(v.name).map(|w| w.vr), Some(v.vr), "duplicate name {}", v.name);
        }
    }

    #[test]
    fn start_values_where_the_standard_wants_them() {
        for v in VARIABLES {
            let needs_start = matches!(v.causality, Causality::Parameter | Causality::Input);
            assert_eq!(v.start.is_some(), needs_start, "{}", v.name);
            assert_eq!(
                v.causality == Causality::Output,
                v.depends != Depends::NONE,
                "{}",
                v.name
            );
        }
    }
}
