//! The one table of FMU variables.
//!
//! Every variable of the unit is declared once, in [`VARIABLES`]: its name, value
//! reference, causality, variability, type, unit, start value, description and (for
//! outputs) the inputs it depends on. The parameters and inputs are written here; the
//! outputs are the core's pose record ([`cablestab::record::COLUMNS`]), so the FMU
//! emits exactly the columns of `cablestab batch`. The same table gives the value-reference
//! constants in [`vr`] that the code uses, the `modelDescription.xml` of FMI 2.0 and
//! FMI 3.0 ([`cablestab_fmi::description`]) and the variable list of
//! `documentation/index.html`, so the description can never drift from the code.
//!
//! Value references are the table indices (checked by a unit test), which lets an
//! instance keep all values in one flat array indexed by value reference.

use cablestab::record::{Inputs, COLUMNS, COLUMN_COUNT};

pub use cablestab_fmi::variables::{Causality, Depends, Kind, Variability, Variable};

/// The dependency groups of the inputs ([`Depends`] bits). Time is a dependency of
/// every output because the built-in spiral makes the pose a function of time.
pub mod depends {
    use super::Depends;

    /// No dependency (not an output).
    pub const NONE: Depends = Depends::NONE;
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
}

/// The dependency group of input `vr` (0 for every other variable).
const fn input_group(vr: u32) -> u64 {
    match vr {
        vr_inputs::X => depends::X.0,
        vr_inputs::Y => depends::Y.0,
        vr_inputs::Z => depends::Z.0,
        vr_inputs::VX..=vr_inputs::VZ => depends::VELOCITY.0,
        vr_inputs::AX..=vr_inputs::AZ => depends::ACCELERATION.0,
        vr_inputs::FX..=vr_inputs::FZ => depends::FORCE.0,
        _ => 0,
    }
}

macro_rules! variables {
    ($( $ident:ident = $vr:literal, $name:literal, $caus:ident, $var:ident, $kind:ident,
        $unit:expr, $start:expr, $deps:ident, $desc:literal; )*) => {
        /// Value references of the parameters and inputs, named as in the table.
        pub mod vr_inputs {
            $( #[doc = $desc] pub const $ident: u32 = $vr; )*
        }
        /// Time, parameters and inputs, in value-reference order.
        const INPUTS: &[Variable] = &[
            $( Variable {
                name: $name,
                vr: $vr,
                causality: Causality::$caus,
                variability: Variability::$var,
                kind: Kind::$kind,
                unit: $unit,
                start: $start,
                description: $desc,
                depends: depends::$deps,
                group: input_group($vr),
                derivative_of: None,
            }, )*
        ];
    };
}

const M: Option<&str> = Some("m");
const N: Option<&str> = Some("N");
const NONE: Option<&str> = None;
/// The paper's spiral at t = 0 (docs/SPEC.md section 5): P = (28.5, 20, 10) m,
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

    // After the inputs so that the value references of the older variables stay.
    CABLE_STIFFNESS = 47, "cable_stiffness", Parameter, Fixed, Real, N, Some(0.0), NONE, "Axial stiffness EA of the cables; 0 = inextensible (docs/SPEC.md section 12); to drive the plant CableRobotPlant with L0_1..4, set the plant's EA here (its default is 1e6 N)";

}

/// Value reference of the first output: the outputs are the core's pose record
/// ([`cablestab::record::COLUMNS`], in its order), then `pose_x`, `pose_y`, `pose_z`.
pub const FIRST_OUTPUT: u32 = vr_inputs::CABLE_STIFFNESS + 1;
/// Value reference of `pose_x` (after the record).
const FIRST_POSE: u32 = FIRST_OUTPUT + COLUMN_COUNT as u32;
/// The FMU's own outputs after the record: the pose actually used.
const POSE_OUTPUTS: [Variable; 3] = [
    pose_output(
        "pose_x",
        0,
        depends::X,
        "Position used, x (the input or the built-in spiral)",
    ),
    pose_output("pose_y", 1, depends::Y, "Position used, y"),
    pose_output("pose_z", 2, depends::Z, "Position used, z"),
];

const fn pose_output(name: &'static str, axis: u32, depends: Depends, description: &'static str) -> Variable {
    Variable {
        name,
        vr: FIRST_POSE + axis,
        causality: Causality::Output,
        variability: Variability::Continuous,
        kind: Kind::Real,
        unit: M,
        start: None,
        description,
        depends,
        group: 0,
        derivative_of: None,
    }
}

/// The FMU dependency set of a record column.
const fn depends_of(inputs: Inputs) -> Depends {
    let mut bits = 0;
    if inputs.contains(Inputs::POSITION) {
        bits |= depends::POSITION.0;
    }
    if inputs.contains(Inputs::VELOCITY) {
        bits |= depends::VELOCITY.0;
    }
    if inputs.contains(Inputs::ACCELERATION) {
        bits |= depends::ACCELERATION.0;
    }
    if inputs.contains(Inputs::EXTERNAL_FORCE) {
        bits |= depends::FORCE.0;
    }
    Depends(bits)
}

/// The output variable of record column `i`. Every output is a `Real`, flags and
/// counts too: a Model Exchange discrete output may change only at events, and these
/// change with the continuous inputs.
const fn record_output(i: usize) -> Variable {
    let column = &COLUMNS[i];
    let unit = if column.unit.len() == 1 && column.unit.as_bytes()[0] == b'1' {
        NONE
    } else {
        Some(column.unit)
    };
    Variable {
        name: column.name,
        vr: FIRST_OUTPUT + i as u32,
        causality: Causality::Output,
        variability: Variability::Continuous,
        kind: Kind::Real,
        unit,
        start: None,
        description: column.description,
        depends: depends_of(column.depends),
        group: 0,
        derivative_of: None,
    }
}

/// Parameters and inputs, then the record, then the pose outputs.
const fn all_variables() -> [Variable; COUNT] {
    let mut all = [INPUTS[0]; COUNT];
    let mut i = 0;
    while i < INPUTS.len() {
        all[i] = INPUTS[i];
        i += 1;
    }
    let mut k = 0;
    while k < COLUMN_COUNT {
        all[i + k] = record_output(k);
        k += 1;
    }
    let mut p = 0;
    while p < POSE_OUTPUTS.len() {
        all[i + k + p] = POSE_OUTPUTS[p];
        p += 1;
    }
    all
}

/// All variables, in value-reference order.
pub const VARIABLES: &[Variable] = &all_variables();

/// The value reference of record column `name` (a compile-time error when missing).
const fn output(name: &str) -> u32 {
    let mut i = 0;
    while i < COLUMN_COUNT {
        if same(COLUMNS[i].name, name) {
            return FIRST_OUTPUT + i as u32;
        }
        i += 1;
    }
    panic!("no such record column")
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Value references, named as in the table.
pub mod vr {
    pub use super::vr_inputs::*;
    use super::{output, FIRST_POSE};

    /// First cable tension at the end-effector (T2..T4 follow).
    pub const T1: u32 = output("T1");
    /// Whether P is feasible.
    pub const FEASIBLE: u32 = output("feasible");
    /// Whether the index is defined.
    pub const STABLE: u32 = output("stable");
    /// Static stability index.
    pub const OMEGA_S: u32 = output("omega_s");
    /// Velocity function.
    pub const F_V: u32 = output("f_v");
    /// Dynamic stability index.
    pub const OMEGA_D: u32 = output("omega_d");
    /// Position used, x.
    pub const POSE_X: u32 = FIRST_POSE;
    /// Position used, y.
    pub const POSE_Y: u32 = FIRST_POSE + 1;
    /// Position used, z.
    pub const POSE_Z: u32 = FIRST_POSE + 2;
}

/// Number of variables (and size of an instance's value array).
pub const COUNT: usize = INPUTS.len() + COLUMN_COUNT + POSE_OUTPUTS.len();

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
    fn the_table_keeps_the_layer_rules() {
        assert_eq!(cablestab_fmi::variables::check_table(VARIABLES), Ok(()));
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
