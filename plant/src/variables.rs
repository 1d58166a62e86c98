//! The one table of the plant's variables (docs/fmu.md, "Closed-loop co-simulation").
//!
//! Parameters (the robot, the damping, the start), inputs (the winches' unstrained
//! lengths and the external force), the six continuous states (position and
//! velocity, outputs too), and the outputs of [`cablestab::plant::PlantEvaluation`].
//! Value references are the indices (checked by a unit test); [`vr`] names them.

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
    ($( $ident:ident = $vr:literal, $name:literal, $caus:ident, $var:ident, $kind:ident,
        $unit:expr, $start:expr, $deps:ident, $group:ident, $der:expr, $desc:literal; )*) => {
        /// Value references, named as in the table.
        pub mod vr {
            $( #[doc = $desc] pub const $ident: u32 = $vr; )*
        }
        /// Every variable, in value-reference order.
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
                depends: depends::$deps,
                group: depends::$group.0,
                derivative_of: $der,
            }, )*
        ];
    };
}

variables! {
    TIME = 0, "time", Independent, Continuous, Real, Some("s"), None, NONE, NONE, None, "Simulation time";

    B1_X = 1, "B1_x", Parameter, Fixed, Real, M, Some(0.0), NONE, NONE, None, "Pulley exit point B1, x";
    B1_Y = 2, "B1_y", Parameter, Fixed, Real, M, Some(0.0), NONE, NONE, None, "Pulley exit point B1, y";
    B1_Z = 3, "B1_z", Parameter, Fixed, Real, M, Some(23.0), NONE, NONE, None, "Pulley exit point B1, z";
    B2_X = 4, "B2_x", Parameter, Fixed, Real, M, Some(100.0), NONE, NONE, None, "Pulley exit point B2, x";
    B2_Y = 5, "B2_y", Parameter, Fixed, Real, M, Some(0.0), NONE, NONE, None, "Pulley exit point B2, y";
    B2_Z = 6, "B2_z", Parameter, Fixed, Real, M, Some(23.0), NONE, NONE, None, "Pulley exit point B2, z";
    B3_X = 7, "B3_x", Parameter, Fixed, Real, M, Some(100.0), NONE, NONE, None, "Pulley exit point B3, x";
    B3_Y = 8, "B3_y", Parameter, Fixed, Real, M, Some(90.0), NONE, NONE, None, "Pulley exit point B3, y";
    B3_Z = 9, "B3_z", Parameter, Fixed, Real, M, Some(23.0), NONE, NONE, None, "Pulley exit point B3, z";
    B4_X = 10, "B4_x", Parameter, Fixed, Real, M, Some(0.0), NONE, NONE, None, "Pulley exit point B4, x";
    B4_Y = 11, "B4_y", Parameter, Fixed, Real, M, Some(90.0), NONE, NONE, None, "Pulley exit point B4, y";
    B4_Z = 12, "B4_z", Parameter, Fixed, Real, M, Some(23.0), NONE, NONE, None, "Pulley exit point B4, z";
    RHO = 13, "rho", Parameter, Fixed, Real, Some("kg/m"), Some(0.188), NONE, NONE, None, "Cable linear density";
    MASS = 14, "m_p", Parameter, Fixed, Real, Some("kg"), Some(50.0), NONE, NONE, None, "End-effector mass";
    T_MIN = 15, "T_min", Parameter, Fixed, Real, N, Some(10.0), NONE, NONE, None, "Lower tension bound: a catenary cable below it counts as slack";
    T_MAX = 16, "T_max", Parameter, Fixed, Real, N, Some(10000.0), NONE, NONE, None, "Upper tension bound (stability index)";
    R_MAX = 17, "r_max", Parameter, Fixed, Real, NONE, Some(0.1), NONE, NONE, None, "Sag-to-span limit (stability index, catenary only)";
    GRAVITY = 18, "g", Parameter, Fixed, Real, Some("m/s2"), Some(9.8), NONE, NONE, None, "Gravitational acceleration";
    V_MAX = 19, "v_max", Parameter, Fixed, Real, Some("m/s"), Some(10.0), NONE, NONE, None, "Maximum extreme speed of the velocity function f(v)";
    P1 = 20, "p1", Parameter, Fixed, Real, NONE, Some(0.5), NONE, NONE, None, "Weight of R_Th in the stability index";
    P2 = 21, "p2", Parameter, Fixed, Real, NONE, Some(0.5), NONE, NONE, None, "Weight of R_sh in the stability index";
    Q1 = 22, "q1", Parameter, Fixed, Real, NONE, Some(0.5), NONE, NONE, None, "Weight of R_Tv in the stability index";
    Q2 = 23, "q2", Parameter, Fixed, Real, NONE, Some(0.5), NONE, NONE, None, "Weight of R_sv in the stability index";
    Z_M = 24, "z_M", Parameter, Fixed, Real, M, Some(0.0), NONE, NONE, None, "Top of the vertical midline; 0 = computed";
    CABLE_MODEL = 25, "cable_model", Parameter, Fixed, Integer, NONE, Some(2.0), NONE, NONE, None, "Cable model: 1 straight elastic (can go slack), 2 elastic catenary";
    CABLE_STIFFNESS = 26, "cable_stiffness", Parameter, Fixed, Real, N, Some(1e6), NONE, NONE, None, "Axial stiffness EA of the cables; lengths L0_i from the calculator need its cable_stiffness set to the same EA (its default 0 means inextensible)";
    DAMPING = 27, "damping", Parameter, Fixed, Real, Some("N.s/m"), Some(1.0), NONE, NONE, None, "Viscous damping on the end-effector";
    AXIAL_DAMPING = 28, "axial_damping_ratio", Parameter, Fixed, Real, NONE, Some(0.0), NONE, NONE, None, "Axial damping ratio zeta of the cables (dashpot 2 zeta sqrt(k m_p) along each chord)";
    START_AT_REST = 29, "start_at_rest", Parameter, Fixed, Boolean, NONE, Some(1.0), NONE, NONE, None, "Start at the rest pose of the start lengths (forward statics); false: at x0, y0, z0 with vx0, vy0, vz0 (set them to a moving trajectory's start state)";
    X0 = 30, "x0", Parameter, Fixed, Real, M, Some(28.5), NONE, NONE, None, "Start position, x (start_at_rest = false; the guess of the rest pose otherwise)";
    Y0 = 31, "y0", Parameter, Fixed, Real, M, Some(20.0), NONE, NONE, None, "Start position, y";
    Z0 = 32, "z0", Parameter, Fixed, Real, M, Some(10.0), NONE, NONE, None, "Start position, z";
    VX0 = 33, "vx0", Parameter, Fixed, Real, Some("m/s"), Some(0.0), NONE, NONE, None, "Start velocity, x (start_at_rest = false)";
    VY0 = 34, "vy0", Parameter, Fixed, Real, Some("m/s"), Some(0.0), NONE, NONE, None, "Start velocity, y";
    VZ0 = 35, "vz0", Parameter, Fixed, Real, Some("m/s"), Some(0.0), NONE, NONE, None, "Start velocity, z";
    TOLERANCE = 36, "tolerance", Parameter, Fixed, Real, M, Some(1e-9), NONE, NONE, None, "Co-Simulation: error bound of each internal substep in position (velocity: times the axial frequency bound)";

    L0_1 = 37, "L0_1", Input, Continuous, Real, M, Some(START_LENGTHS[0]), NONE, LENGTHS, None, "Unstrained length of cable 1 (winch 1)";
    L0_2 = 38, "L0_2", Input, Continuous, Real, M, Some(START_LENGTHS[1]), NONE, LENGTHS, None, "Unstrained length of cable 2 (winch 2)";
    L0_3 = 39, "L0_3", Input, Continuous, Real, M, Some(START_LENGTHS[2]), NONE, LENGTHS, None, "Unstrained length of cable 3 (winch 3)";
    L0_4 = 40, "L0_4", Input, Continuous, Real, M, Some(START_LENGTHS[3]), NONE, LENGTHS, None, "Unstrained length of cable 4 (winch 4)";
    FX = 41, "fex", Input, Continuous, Real, N, Some(0.0), NONE, FORCE, None, "External force on the end-effector, x";
    FY = 42, "fey", Input, Continuous, Real, N, Some(0.0), NONE, FORCE, None, "External force on the end-effector, y";
    FZ = 43, "fez", Input, Continuous, Real, N, Some(0.0), NONE, FORCE, None, "External force on the end-effector, z";

    X = 44, "x", Output, Continuous, Real, M, None, NONE, NONE, None, "End-effector position, x (continuous state)";
    Y = 45, "y", Output, Continuous, Real, M, None, NONE, NONE, None, "End-effector position, y (continuous state)";
    Z = 46, "z", Output, Continuous, Real, M, None, NONE, NONE, None, "End-effector position, z (continuous state)";
    VX = 47, "vx", Output, Continuous, Real, Some("m/s"), None, NONE, NONE, Some(44), "End-effector velocity, x (continuous state, der(x))";
    VY = 48, "vy", Output, Continuous, Real, Some("m/s"), None, NONE, NONE, Some(45), "End-effector velocity, y (continuous state, der(y))";
    VZ = 49, "vz", Output, Continuous, Real, Some("m/s"), None, NONE, NONE, Some(46), "End-effector velocity, z (continuous state, der(z))";
    AX = 50, "ax", Output, Continuous, Real, Some("m/s2"), None, INPUTS, NONE, Some(47), "End-effector acceleration, x (der(vx))";
    AY = 51, "ay", Output, Continuous, Real, Some("m/s2"), None, INPUTS, NONE, Some(48), "End-effector acceleration, y (der(vy))";
    AZ = 52, "az", Output, Continuous, Real, Some("m/s2"), None, INPUTS, NONE, Some(49), "End-effector acceleration, z (der(vz))";
    T1 = 53, "T1", Output, Continuous, Real, N, None, LENGTHS, NONE, None, "Tension of cable 1 at the end-effector (quasi-static, without the dashpot)";
    T2 = 54, "T2", Output, Continuous, Real, N, None, LENGTHS, NONE, None, "Tension of cable 2 at the end-effector";
    T3 = 55, "T3", Output, Continuous, Real, N, None, LENGTHS, NONE, None, "Tension of cable 3 at the end-effector";
    T4 = 56, "T4", Output, Continuous, Real, N, None, LENGTHS, NONE, None, "Tension of cable 4 at the end-effector";
    TB1 = 57, "TB1", Output, Continuous, Real, N, None, LENGTHS, NONE, None, "Tension of cable 1 at its pulley";
    TB2 = 58, "TB2", Output, Continuous, Real, N, None, LENGTHS, NONE, None, "Tension of cable 2 at its pulley";
    TB3 = 59, "TB3", Output, Continuous, Real, N, None, LENGTHS, NONE, None, "Tension of cable 3 at its pulley";
    TB4 = 60, "TB4", Output, Continuous, Real, N, None, LENGTHS, NONE, None, "Tension of cable 4 at its pulley";
    SAG1 = 61, "sag1", Output, Continuous, Real, M, None, LENGTHS, NONE, None, "Sag of cable 1 (0 for straight cables)";
    SAG2 = 62, "sag2", Output, Continuous, Real, M, None, LENGTHS, NONE, None, "Sag of cable 2";
    SAG3 = 63, "sag3", Output, Continuous, Real, M, None, LENGTHS, NONE, None, "Sag of cable 3";
    SAG4 = 64, "sag4", Output, Continuous, Real, M, None, LENGTHS, NONE, None, "Sag of cable 4";
    SLACK1 = 65, "slack1", Output, Continuous, Real, NONE, None, INPUTS, NONE, None, "1 when cable 1 is slack (straight: pulls nothing; catenary: T1 < T_min), else 0; changes at events only";
    SLACK2 = 66, "slack2", Output, Continuous, Real, NONE, None, INPUTS, NONE, None, "1 when cable 2 is slack, else 0";
    SLACK3 = 67, "slack3", Output, Continuous, Real, NONE, None, INPUTS, NONE, None, "1 when cable 3 is slack, else 0";
    SLACK4 = 68, "slack4", Output, Continuous, Real, NONE, None, INPUTS, NONE, None, "1 when cable 4 is slack, else 0";
    OMEGA_D = 69, "omega_d", Output, Continuous, Real, NONE, None, INPUTS, NONE, None, "Dynamic stability index of the current state with its acceleration (0 when not defined)";
    STABLE = 70, "stable", Output, Continuous, Real, NONE, None, INPUTS, NONE, None, "1 when omega_d is defined (P and its midline point have feasible distributions), else 0";
    F_MIN = 71, "f_min", Output, Continuous, Real, Some("Hz"), None, LENGTHS, NONE, None, "Lowest natural frequency with the winches locked (0 when the stiffness is not positive definite)";
    ENERGY = 72, "energy", Output, Continuous, Real, Some("J"), None, LENGTHS, NONE, None, "Mechanical energy: kinetic + gravity + the cables' strain energy and weight (conserved without damping)";
    INDICATOR1 = 73, "event_indicator1", Local, Continuous, Real, NONE, None, NONE, NONE, None, "Event indicator of cable 1: its sign changes when the cable goes slack or taut (docs/SPEC.md 13.2)";
    INDICATOR2 = 74, "event_indicator2", Local, Continuous, Real, NONE, None, NONE, NONE, None, "Event indicator of cable 2";
    INDICATOR3 = 75, "event_indicator3", Local, Continuous, Real, NONE, None, NONE, NONE, None, "Event indicator of cable 3";
    INDICATOR4 = 76, "event_indicator4", Local, Continuous, Real, NONE, None, NONE, NONE, None, "Event indicator of cable 4";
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
    fn the_table_keeps_the_layer_rules() {
        assert_eq!(cablestab_fmi::variables::check_table(VARIABLES), Ok(()));
        for (state, derivative) in STATES.iter().zip(DERIVATIVES) {
            assert_eq!(VARIABLES[derivative as usize].derivative_of, Some(*state));
        }
    }
}
