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

use cablestab::pose_columns::POSE_COLUMNS;
use cablestab::record::{Inputs, COLUMNS, COLUMN_COUNT};
use cablestab::robot_fields::{robot_field, same};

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
    ($( $ident:ident = $vr:literal => $make:expr; )*) => {
        /// Value references of the parameters and inputs, named as in the table.
        pub mod vr_inputs {
            $( #[doc = concat!("`", stringify!($make), "`")] pub const $ident: u32 = $vr; )*
        }
        /// Time, parameters and inputs, in value-reference order.
        const INPUTS: &[Variable] = &[
            $( Variable { vr: $vr, group: input_group($vr), ..$make }, )*
        ];
    };
}

const M: Option<&str> = Some("m");
const NONE: Option<&str> = None;
/// The paper's spiral at t = 0 (docs/SPEC.md section 5): P = (28.5, 20, 10) m,
/// v = (0, R w, 0), a = (-R w^2, 0, a_z).
const SPIRAL_SPEED: f64 = 10.0 * 0.2 * std::f64::consts::PI;
const SPIRAL_CENTRIPETAL: f64 = -10.0 * 0.2 * std::f64::consts::PI * 0.2 * std::f64::consts::PI;

/// The unit of a table's unit string: none for a pure number (`"1"`).
const fn unit(unit: &'static str) -> Option<&'static str> {
    if same(unit, "1") {
        NONE
    } else {
        Some(unit)
    }
}

/// A fixed parameter of the unit's own (value reference and group set by the table).
const fn parameter(
    name: &'static str,
    kind: Kind,
    unit: Option<&'static str>,
    start: f64,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr: 0,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        kind,
        unit,
        start: Some(start),
        description,
        depends: depends::NONE,
        group: 0,
        derivative_of: None,
    }
}

/// The parameter of a robot field ([`cablestab::robot_fields::ROBOT_FIELDS`]): its name, unit, description
/// and the paper's value as the start.
const fn robot(field: &str) -> Variable {
    let row = robot_field(field);
    parameter(row.parameter, Kind::Real, unit(row.unit), row.default, row.description)
}

/// [`robot`], described for this unit.
const fn robot_described(field: &str, description: &'static str) -> Variable {
    Variable {
        description,
        ..robot(field)
    }
}

/// The input of a pose column ([`POSE_COLUMNS`]), starting at `start`.
const fn pose(name: &str, start: f64) -> Variable {
    let mut i = 0;
    while !same(POSE_COLUMNS[i].name, name) {
        i += 1;
    }
    let column = &POSE_COLUMNS[i];
    Variable {
        causality: Causality::Input,
        variability: Variability::Continuous,
        ..parameter(column.name, Kind::Real, unit(column.unit), start, column.description)
    }
}

const TIME: Variable = Variable {
    name: "time",
    vr: 0,
    causality: Causality::Independent,
    variability: Variability::Continuous,
    kind: Kind::Real,
    unit: Some("s"),
    start: None,
    description: "Simulation time",
    depends: depends::NONE,
    group: 0,
    derivative_of: None,
};

variables! {
    TIME = 0 => TIME;

    B1_X = 1 => robot("robot.pulleys[0].x");
    B1_Y = 2 => robot("robot.pulleys[0].y");
    B1_Z = 3 => robot("robot.pulleys[0].z");
    B2_X = 4 => robot("robot.pulleys[1].x");
    B2_Y = 5 => robot("robot.pulleys[1].y");
    B2_Z = 6 => robot("robot.pulleys[1].z");
    B3_X = 7 => robot("robot.pulleys[2].x");
    B3_Y = 8 => robot("robot.pulleys[2].y");
    B3_Z = 9 => robot("robot.pulleys[2].z");
    B4_X = 10 => robot("robot.pulleys[3].x");
    B4_Y = 11 => robot("robot.pulleys[3].y");
    B4_Z = 12 => robot("robot.pulleys[3].z");
    RHO = 13 => robot("robot.cable_density");
    MASS = 14 => robot("robot.end_effector_mass");
    T_MIN = 15 => robot("robot.tension_min");
    T_MAX = 16 => robot("robot.tension_max");
    R_MAX = 17 => robot("robot.sag_ratio_max");
    GRAVITY = 18 => robot("robot.gravity");
    V_MAX = 19 => robot("robot.speed_max");
    P1 = 20 => robot("robot.weights.p1");
    P2 = 21 => robot("robot.weights.p2");
    Q1 = 22 => robot("robot.weights.q1");
    Q2 = 23 => robot("robot.weights.q2");
    Z_M = 24 => robot("robot.midline_top");
    CABLE_MODEL = 25 => parameter("cable_model", Kind::Integer, NONE, 2.0, "Cable model: 1 straight, 2 catenary");
    VELOCITY_INFLUENCE = 26 => parameter("velocity_influence", Kind::Boolean, NONE, 1.0, "Apply the velocity function: Omega_d = Omega_s f(v) (false: Omega_d = Omega_s)");
    TRAJECTORY_SOURCE = 27 => parameter("trajectory_source", Kind::Integer, NONE, 1.0, "Pose source: 0 the inputs, 1 the built-in spiral of the paper");
    SPIRAL_RADIUS = 28 => parameter("spiral_R", Kind::Real, M, 10.0, "Spiral radius R");
    SPIRAL_OMEGA = 29 => parameter("spiral_omega", Kind::Real, Some("rad/s"), 0.2 * std::f64::consts::PI, "Spiral angular speed w");
    SPIRAL_XC = 30 => parameter("spiral_xc", Kind::Real, M, 18.5, "Spiral centre, x");
    SPIRAL_YC = 31 => parameter("spiral_yc", Kind::Real, M, 20.0, "Spiral centre, y");
    SPIRAL_Z0 = 32 => parameter("spiral_z0", Kind::Real, M, 10.0, "Spiral start height");
    SPIRAL_V0 = 33 => parameter("spiral_v0", Kind::Real, Some("m/s"), 0.0, "Spiral initial vertical speed v0");
    SPIRAL_A = 34 => parameter("spiral_a", Kind::Real, Some("m/s2"), -0.2, "Spiral vertical acceleration a");

    X = 35 => pose("x", 28.5);
    Y = 36 => pose("y", 20.0);
    Z = 37 => pose("z", 10.0);
    VX = 38 => pose("vx", 0.0);
    VY = 39 => pose("vy", SPIRAL_SPEED);
    VZ = 40 => pose("vz", 0.0);
    AX = 41 => pose("ax", SPIRAL_CENTRIPETAL);
    AY = 42 => pose("ay", 0.0);
    AZ = 43 => pose("az", -0.2);
    FX = 44 => pose("fex", 0.0);
    FY = 45 => pose("fey", 0.0);
    FZ = 46 => pose("fez", 0.0);

    // After the inputs so that the value references of the older variables stay.
    CABLE_STIFFNESS = 47 => robot_described("robot.cable_stiffness", "Axial stiffness EA of the cables; 0 = inextensible (docs/SPEC.md section 12); to drive the plant CableRobotPlant with L0_1..4, set the plant's EA here (its default is 1e6 N)");
    OMEGA_MIN = 48 => robot("robot.omega_min");
    SPEED_LIMIT_OUTPUTS = 49 => parameter("speed_limit_outputs", Kind::Boolean, NONE, 0.0, "Compute the speed limit outputs at every evaluation (false: they stay 0 and cost nothing; docs/SPEC.md section 14.2)");
}

/// Value reference of the first output: the outputs are the core's pose record
/// ([`cablestab::record::COLUMNS`], in its order), then `pose_x`, `pose_y`, `pose_z`,
/// then the speed limit's three.
pub const FIRST_OUTPUT: u32 = vr_inputs::SPEED_LIMIT_OUTPUTS + 1;
/// Value reference of `pose_x` (after the record).
const FIRST_POSE: u32 = FIRST_OUTPUT + COLUMN_COUNT as u32;
/// Value reference of `speed_limit` (after the pose outputs).
const FIRST_SPEED_LIMIT: u32 = FIRST_POSE + 3;
/// The speed limit along the pose's own path (docs/SPEC.md section 14.2), computed when
/// `speed_limit_outputs` is true: [`cablestab::speed_limit::COLUMNS`].
const SPEED_LIMIT_OUTPUTS: [Variable; 3] = [
    speed_limit_output(0, Some("m/s")),
    speed_limit_output(1, NONE),
    speed_limit_output(2, NONE),
];

const fn speed_limit_output(i: usize, unit: Option<&'static str>) -> Variable {
    let (name, _, description) = cablestab::speed_limit::COLUMNS[i];
    Variable {
        name,
        vr: FIRST_SPEED_LIMIT + i as u32,
        causality: Causality::Output,
        variability: Variability::Continuous,
        kind: Kind::Real,
        unit,
        start: None,
        description,
        depends: depends::ALL,
        group: 0,
        derivative_of: None,
    }
}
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
    Variable {
        name: column.name,
        vr: FIRST_OUTPUT + i as u32,
        causality: Causality::Output,
        variability: Variability::Continuous,
        kind: Kind::Real,
        unit: unit(column.unit),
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
    let mut s = 0;
    while s < SPEED_LIMIT_OUTPUTS.len() {
        all[i + k + p + s] = SPEED_LIMIT_OUTPUTS[s];
        s += 1;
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

/// Value references, named as in the table.
pub mod vr {
    pub use super::vr_inputs::*;
    use super::{output, FIRST_POSE, FIRST_SPEED_LIMIT};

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
    /// The speed limit v* (its binding code and cable follow).
    pub const SPEED_LIMIT: u32 = FIRST_SPEED_LIMIT;
}

/// Number of variables (and size of an instance's value array).
pub const COUNT: usize = INPUTS.len() + COLUMN_COUNT + POSE_OUTPUTS.len() + SPEED_LIMIT_OUTPUTS.len();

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
    fn the_robot_and_the_pose_are_the_cores_tables() {
        use cablestab::pose_columns::POSE_COLUMNS;
        use cablestab::robot_fields::{by_parameter, ROBOT_FIELDS};
        let robot: Vec<&str> = VARIABLES
            .iter()
            .filter(|v| by_parameter(v.name).is_some())
            .map(|v| v.name)
            .collect();
        let table: Vec<&str> = ROBOT_FIELDS.iter().map(|r| r.parameter).collect();
        assert_eq!(robot, table);
        for (column, v) in POSE_COLUMNS.iter().zip(&VARIABLES[vr::X as usize..=vr::FZ as usize]) {
            assert_eq!((v.name, v.causality), (column.name, Causality::Input));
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
