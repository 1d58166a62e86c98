//! The one table of the plant's variables (docs/fmu.md, "Closed-loop co-simulation").
//!
//! Parameters (the robot, the damping, the start), inputs (the winches' unstrained
//! lengths and the external force), the six continuous states (position and
//! velocity, outputs too), and the outputs of [`cablestab::plant::PlantEvaluation`].
//! Value references are the indices (checked by a unit test); [`vr`] names them.

use cablestab::pose_columns::FORCE;
use cablestab::robot_fields::{robot_field, same};
use cablestab_fmi::variables::{Causality, Depends, Kind, Variability, Variable};

/// The dependency groups of the inputs.
pub mod depends {
    use super::Depends;

    /// No input (the states only).
    pub const NONE: Depends = Depends::NONE;
    /// The unstrained lengths L0_1..L0_4.
    pub const LENGTHS: Depends = Depends(1);
    /// The external force.
    pub const FORCE: Depends = Depends(2);
    /// Every input.
    pub const INPUTS: Depends = Depends(3);
}

const M: Option<&str> = Some("m");
const N: Option<&str> = Some("N");
const NONE: Option<&str> = None;

/// The winch lengths of the paper's start pose P = (28.5, 20, 10) m at rest, with the
/// default robot and EA = 1e6 N (catenary cables, min-variance tensions): with
/// `start_at_rest = 1` the plant starts at rest at that pose. A unit test checks them
/// against the core's winch lengths.
pub const START_LENGTHS: [f64; 4] = [
    37.122573590996865,
    75.38772002061509,
    101.38344884002997,
    76.81641158335513,
];

macro_rules! variables {
    ($( $ident:ident = $vr:literal => $make:expr; )*) => {
        /// Value references, named as in the table.
        pub mod vr {
            $( #[doc = concat!("`", stringify!($make), "`")] pub const $ident: u32 = $vr; )*
        }
        /// Every variable, in value-reference order.
        pub const VARIABLES: &[Variable] = &[
            $( Variable { vr: $vr, ..$make }, )*
        ];
    };
}

/// One variable of the plant's own (the value reference is set by the table).
#[allow(clippy::too_many_arguments)]
const fn var(
    name: &'static str,
    causality: Causality,
    unit: Option<&'static str>,
    start: Option<f64>,
    depends: Depends,
    group: Depends,
    derivative_of: Option<u32>,
    description: &'static str,
) -> Variable {
    let variability = match causality {
        Causality::Parameter => Variability::Fixed,
        _ => Variability::Continuous,
    };
    Variable {
        name,
        vr: 0,
        causality,
        variability,
        kind: Kind::Real,
        unit,
        start,
        description,
        depends,
        group: group.0,
        derivative_of,
    }
}

/// A real parameter of the plant's own.
const fn parameter(name: &'static str, unit: Option<&'static str>, start: f64, description: &'static str) -> Variable {
    var(
        name,
        Causality::Parameter,
        unit,
        Some(start),
        NONE_DEPENDS,
        NONE_DEPENDS,
        None,
        description,
    )
}

/// [`parameter`] of another FMI type (an integer or a boolean).
const fn typed(kind: Kind, variable: Variable) -> Variable {
    Variable { kind, ..variable }
}

/// An output (a state when `derivative_of` is none and it has no dependency).
const fn output(
    name: &'static str,
    unit: Option<&'static str>,
    depends: Depends,
    derivative_of: Option<u32>,
    description: &'static str,
) -> Variable {
    var(
        name,
        Causality::Output,
        unit,
        None,
        depends,
        NONE_DEPENDS,
        derivative_of,
        description,
    )
}

/// An input of dependency group `group`.
const fn input(
    name: &'static str,
    unit: Option<&'static str>,
    start: f64,
    group: Depends,
    description: &'static str,
) -> Variable {
    var(
        name,
        Causality::Input,
        unit,
        Some(start),
        NONE_DEPENDS,
        group,
        None,
        description,
    )
}

/// The parameter of a robot field ([`cablestab::robot_fields::ROBOT_FIELDS`]): its
/// name, unit, description and the paper's value as the start.
const fn robot(field: &str) -> Variable {
    let row = robot_field(field);
    let unit = if same(row.unit, "1") { NONE } else { Some(row.unit) };
    parameter(row.parameter, unit, row.default, row.description)
}

/// [`robot`], described as the plant uses it.
const fn robot_described(field: &str, description: &'static str) -> Variable {
    Variable {
        description,
        ..robot(field)
    }
}

/// The plant's external force input of a pose column ([`cablestab::pose_columns::POSE_COLUMNS`]), 0 at the start.
const fn force(i: usize) -> Variable {
    let column = &FORCE[i];
    input(column.name, N, 0.0, depends::FORCE, column.description)
}

const NONE_DEPENDS: Depends = depends::NONE;

/// The plant's EA at the start, N: the plant's cables stretch, so unlike the
/// calculator's default (inextensible) it needs one.
pub const START_CABLE_STIFFNESS: f64 = 1e6;

variables! {
    TIME = 0 => var("time", Causality::Independent, Some("s"), None, NONE_DEPENDS, NONE_DEPENDS, None, "Simulation time");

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
    T_MIN = 15 => robot_described("robot.tension_min", "Lower tension bound: a catenary cable below it counts as slack");
    T_MAX = 16 => robot_described("robot.tension_max", "Upper tension bound (stability index)");
    R_MAX = 17 => robot_described("robot.sag_ratio_max", "Sag-to-span limit (stability index, catenary only)");
    GRAVITY = 18 => robot("robot.gravity");
    V_MAX = 19 => robot("robot.speed_max");
    P1 = 20 => robot("robot.weights.p1");
    P2 = 21 => robot("robot.weights.p2");
    Q1 = 22 => robot("robot.weights.q1");
    Q2 = 23 => robot("robot.weights.q2");
    Z_M = 24 => robot_described("robot.midline_top", "Top of the vertical midline; 0 = computed");
    CABLE_MODEL = 25 => typed(Kind::Integer, parameter("cable_model", NONE, 2.0, "Cable model: 1 straight elastic (can go slack), 2 elastic catenary"));
    CABLE_STIFFNESS = 26 => Variable { start: Some(START_CABLE_STIFFNESS), ..robot_described("robot.cable_stiffness", "Axial stiffness EA of the cables; lengths L0_i from the calculator need its cable_stiffness set to the same EA (its default 0 means inextensible)") };
    DAMPING = 27 => parameter("damping", Some("N.s/m"), 1.0, "Viscous damping on the end-effector");
    AXIAL_DAMPING = 28 => parameter("axial_damping_ratio", NONE, 0.0, "Axial damping ratio zeta of the cables (dashpot 2 zeta sqrt(k m_p) along each chord)");
    START_AT_REST = 29 => typed(Kind::Boolean, parameter("start_at_rest", NONE, 1.0, "Start at the rest pose of the start lengths (forward statics); false: at x0, y0, z0 with vx0, vy0, vz0 (set them to a moving trajectory's start state)"));
    X0 = 30 => parameter("x0", M, 28.5, "Start position, x (start_at_rest = false; the guess of the rest pose otherwise)");
    Y0 = 31 => parameter("y0", M, 20.0, "Start position, y");
    Z0 = 32 => parameter("z0", M, 10.0, "Start position, z");
    VX0 = 33 => parameter("vx0", Some("m/s"), 0.0, "Start velocity, x (start_at_rest = false)");
    VY0 = 34 => parameter("vy0", Some("m/s"), 0.0, "Start velocity, y");
    VZ0 = 35 => parameter("vz0", Some("m/s"), 0.0, "Start velocity, z");
    TOLERANCE = 36 => parameter("tolerance", M, 1e-9, "Co-Simulation: error bound of each internal substep in position (velocity: times the axial frequency bound)");

    L0_1 = 37 => input("L0_1", M, START_LENGTHS[0], depends::LENGTHS, "Unstrained length of cable 1 (winch 1)");
    L0_2 = 38 => input("L0_2", M, START_LENGTHS[1], depends::LENGTHS, "Unstrained length of cable 2 (winch 2)");
    L0_3 = 39 => input("L0_3", M, START_LENGTHS[2], depends::LENGTHS, "Unstrained length of cable 3 (winch 3)");
    L0_4 = 40 => input("L0_4", M, START_LENGTHS[3], depends::LENGTHS, "Unstrained length of cable 4 (winch 4)");
    FX = 41 => force(0);
    FY = 42 => force(1);
    FZ = 43 => force(2);

    X = 44 => output("x", M, depends::NONE, None, "End-effector position, x (continuous state)");
    Y = 45 => output("y", M, depends::NONE, None, "End-effector position, y (continuous state)");
    Z = 46 => output("z", M, depends::NONE, None, "End-effector position, z (continuous state)");
    VX = 47 => output("vx", Some("m/s"), depends::NONE, Some(44), "End-effector velocity, x (continuous state, der(x))");
    VY = 48 => output("vy", Some("m/s"), depends::NONE, Some(45), "End-effector velocity, y (continuous state, der(y))");
    VZ = 49 => output("vz", Some("m/s"), depends::NONE, Some(46), "End-effector velocity, z (continuous state, der(z))");
    AX = 50 => output("ax", Some("m/s2"), depends::INPUTS, Some(47), "End-effector acceleration, x (der(vx))");
    AY = 51 => output("ay", Some("m/s2"), depends::INPUTS, Some(48), "End-effector acceleration, y (der(vy))");
    AZ = 52 => output("az", Some("m/s2"), depends::INPUTS, Some(49), "End-effector acceleration, z (der(vz))");
    T1 = 53 => output("T1", N, depends::LENGTHS, None, "Tension of cable 1 at the end-effector (quasi-static, without the dashpot)");
    T2 = 54 => output("T2", N, depends::LENGTHS, None, "Tension of cable 2 at the end-effector");
    T3 = 55 => output("T3", N, depends::LENGTHS, None, "Tension of cable 3 at the end-effector");
    T4 = 56 => output("T4", N, depends::LENGTHS, None, "Tension of cable 4 at the end-effector");
    TB1 = 57 => output("TB1", N, depends::LENGTHS, None, "Tension of cable 1 at its pulley");
    TB2 = 58 => output("TB2", N, depends::LENGTHS, None, "Tension of cable 2 at its pulley");
    TB3 = 59 => output("TB3", N, depends::LENGTHS, None, "Tension of cable 3 at its pulley");
    TB4 = 60 => output("TB4", N, depends::LENGTHS, None, "Tension of cable 4 at its pulley");
    SAG1 = 61 => output("sag1", M, depends::LENGTHS, None, "Sag of cable 1 (0 for straight cables)");
    SAG2 = 62 => output("sag2", M, depends::LENGTHS, None, "Sag of cable 2");
    SAG3 = 63 => output("sag3", M, depends::LENGTHS, None, "Sag of cable 3");
    SAG4 = 64 => output("sag4", M, depends::LENGTHS, None, "Sag of cable 4");
    SLACK1 = 65 => output("slack1", NONE, depends::INPUTS, None, "1 when cable 1 is slack (straight: pulls nothing; catenary: T1 < T_min), else 0; changes at events only");
    SLACK2 = 66 => output("slack2", NONE, depends::INPUTS, None, "1 when cable 2 is slack, else 0");
    SLACK3 = 67 => output("slack3", NONE, depends::INPUTS, None, "1 when cable 3 is slack, else 0");
    SLACK4 = 68 => output("slack4", NONE, depends::INPUTS, None, "1 when cable 4 is slack, else 0");
    OMEGA_D = 69 => output("omega_d", NONE, depends::INPUTS, None, "Dynamic stability index of the current state with its acceleration (0 when not defined)");
    STABLE = 70 => output("stable", NONE, depends::INPUTS, None, "1 when omega_d is defined (P and its midline point have feasible distributions), else 0");
    F_MIN = 71 => output("f_min", Some("Hz"), depends::LENGTHS, None, "Lowest natural frequency with the winches locked (0 when the stiffness is not positive definite)");
    ENERGY = 72 => output("energy", Some("J"), depends::LENGTHS, None, "Mechanical energy: kinetic + gravity + the cables' strain energy and weight (conserved without damping)");
    INDICATOR1 = 73 => var("event_indicator1", Causality::Local, NONE, None, NONE_DEPENDS, NONE_DEPENDS, None, "Event indicator of cable 1: its sign changes when the cable goes slack or taut (docs/SPEC.md 13.2)");
    INDICATOR2 = 74 => var("event_indicator2", Causality::Local, NONE, None, NONE_DEPENDS, NONE_DEPENDS, None, "Event indicator of cable 2");
    INDICATOR3 = 75 => var("event_indicator3", Causality::Local, NONE, None, NONE_DEPENDS, NONE_DEPENDS, None, "Event indicator of cable 3");
    INDICATOR4 = 76 => var("event_indicator4", Causality::Local, NONE, None, NONE_DEPENDS, NONE_DEPENDS, None, "Event indicator of cable 4");
}

/// The continuous states: position, then velocity.
pub const STATES: [u32; 6] = [vr::X, vr::Y, vr::Z, vr::VX, vr::VY, vr::VZ];
/// Their derivatives: velocity, then acceleration.
pub const DERIVATIVES: [u32; 6] = [vr::VX, vr::VY, vr::VZ, vr::AX, vr::AY, vr::AZ];
/// The event indicators, one per cable.
pub const EVENT_INDICATORS: [u32; 4] = [vr::INDICATOR1, vr::INDICATOR2, vr::INDICATOR3, vr::INDICATOR4];

#[cfg(test)]
mod tests {
    use super::*;

    use cablestab::real_cables::real_cables;
    use cablestab::{solve_tensions, CableModel, PoseInput, Robot, RobotSpec, SolveOptions};

    #[test]
    fn the_start_lengths_are_the_winch_lengths_of_the_start_pose() {
        let start = |r: u32| VARIABLES[r as usize].start.unwrap();
        let robot = Robot::new(RobotSpec {
            cable_stiffness: Some(start(vr::CABLE_STIFFNESS)),
            ..RobotSpec::default()
        })
        .unwrap();
        let pose = PoseInput {
            position: [start(vr::X0), start(vr::Y0), start(vr::Z0)],
            velocity: [0.0; 3],
            acceleration: [0.0; 3],
            external_force: [0.0; 3],
        };
        let options = SolveOptions { lambda_interval: false };
        let distribution = solve_tensions(&robot, CableModel::Catenary, &pose, None, options).unwrap();
        let lengths = real_cables(&robot, pose.position, &distribution).unwrap();
        for (i, (&table, core)) in START_LENGTHS.iter().zip(lengths.unstrained_lengths).enumerate() {
            assert!(
                (table - core).abs() <= 1e-9,
                "L0_{}: table {table}, core {core:?}",
                i + 1
            );
        }
    }

    #[test]
    fn every_robot_field_but_omega_min_is_a_parameter() {
        use cablestab::robot_fields::{by_parameter, ROBOT_FIELDS};
        let robot: Vec<&str> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Parameter && by_parameter(v.name).is_some())
            .map(|v| v.name)
            .collect();
        let table: Vec<&str> = ROBOT_FIELDS
            .iter()
            .map(|r| r.parameter)
            .filter(|&p| p != "omega_min")
            .collect();
        assert_eq!(robot, table);
    }

    #[test]
    fn the_table_keeps_the_layer_rules() {
        assert_eq!(cablestab_fmi::variables::check_table(VARIABLES), Ok(()));
        for (state, derivative) in STATES.iter().zip(DERIVATIVES) {
            assert_eq!(VARIABLES[derivative as usize].derivative_of, Some(*state));
        }
    }
}
