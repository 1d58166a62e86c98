//! The model: FMU parameter values in, core calls, FMU output values out.
//!
//! This is the only place that talks to the core. [`compute`] evaluates one pose and
//! writes every output; the FMI layers ([`crate::fmi2`], [`crate::fmi3`]) only move
//! values and manage the call sequence.

use cablestab::robot_fields::{self, robot_parameter};
use cablestab::trajectory::{Spiral, TrajectoryWarmStart};
use cablestab::{pose_columns, CableModel, InputError, PoseEvaluator, PoseInput, Robot};

use cablestab::record::{self, COLUMN_COUNT};
use cablestab::speed_limit::{Motion, SpeedLimit};

use crate::variables::{vr, Causality, COUNT, FIRST_OUTPUT, VARIABLES};

/// Where the pose comes from (parameter `trajectory_source`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PoseSource {
    /// The inputs x..fz.
    Inputs,
    /// The paper's spiral evaluated at the simulation time.
    Spiral(Spiral),
}

/// Everything the parameters fix: the solved robot (z_M cached) and the options.
#[derive(Debug, Clone)]
pub struct Setup {
    /// Robot, cable model and z_M, and whether Omega_d includes the velocity function
    /// (`velocity_influence`: [`PoseEvaluator::without_velocity_influence`]).
    pub context: PoseEvaluator,
    /// Whether the speed limit outputs are computed.
    pub speed_limit: bool,
    /// Pose source.
    pub source: PoseSource,
    /// The parameter values this setup was built from (to tell when to rebuild).
    pub parameters: Vec<f64>,
}

/// A parameter problem, naming the FMU variable.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError(pub String);

/// The FMU variable(s) behind a field name of the core's errors, so that a message
/// names what the user of the FMU can change: a robot field's parameters, a pose
/// field's inputs (`pose.velocity` -> `vx, vy, vz`).
pub fn fmu_name(field: &str) -> String {
    if let Some(names) = robot_parameter(field).or_else(|| pose_columns::columns_under(field)) {
        return names;
    }
    if field.starts_with("spiral") {
        "spiral_*".into()
    } else {
        "parameters".into()
    }
}

/// One line for the log: the FMU variable(s), then the core's message.
pub fn describe(error: &InputError) -> String {
    format!("{}: {error}", fmu_name(error.field()))
}

/// The parameter values: the range `B1_x..spiral_a`, then `cable_stiffness`,
/// `omega_min` and `speed_limit_outputs` (added after the inputs).
fn parameter_values(values: &[f64; COUNT]) -> impl Iterator<Item = &f64> {
    values[vr::B1_X as usize..=vr::SPIRAL_A as usize]
        .iter()
        .chain(&values[vr::CABLE_STIFFNESS as usize..=vr::SPEED_LIMIT_OUTPUTS as usize])
}

impl Setup {
    /// Builds the robot from the parameter values: validates them (through the core)
    /// and computes z_M when `z_M = 0`.
    pub fn new(values: &[f64; COUNT]) -> Result<Setup, ParameterError> {
        let v = |r: u32| values[r as usize];
        let spec = robot_fields::spec_of_parameters(
            VARIABLES
                .iter()
                .filter(|p| p.causality == Causality::Parameter)
                .map(|p| (p.name, v(p.vr))),
        );
        let model = match v(vr::CABLE_MODEL) as i32 {
            1 => CableModel::Straight,
            2 => CableModel::Catenary,
            other => {
                return Err(ParameterError(format!(
                    "cable_model: must be 1 (straight) or 2 (catenary), got {other}"
                )))
            }
        };
        let source = match v(vr::TRAJECTORY_SOURCE) as i32 {
            0 => PoseSource::Inputs,
            1 => {
                let spiral = Spiral {
                    radius: v(vr::SPIRAL_RADIUS),
                    angular_speed: v(vr::SPIRAL_OMEGA),
                    centre: [v(vr::SPIRAL_XC), v(vr::SPIRAL_YC)],
                    start_height: v(vr::SPIRAL_Z0),
                    start_speed: v(vr::SPIRAL_V0),
                    acceleration: v(vr::SPIRAL_A),
                };
                spiral.validate().map_err(|e| ParameterError(describe(&e)))?;
                PoseSource::Spiral(spiral)
            }
            other => {
                return Err(ParameterError(format!(
                    "trajectory_source: must be 0 (inputs) or 1 (built-in spiral), got {other}"
                )))
            }
        };
        let robot = Robot::new(spec).map_err(|e| ParameterError(describe(&e)))?;
        let context = PoseEvaluator::new(robot, model).map_err(|e| ParameterError(describe(&e)))?;
        let context = if v(vr::VELOCITY_INFLUENCE) != 0.0 {
            context
        } else {
            context.without_velocity_influence()
        };
        Ok(Setup {
            context,
            speed_limit: v(vr::SPEED_LIMIT_OUTPUTS) != 0.0,
            source,
            parameters: parameter_values(values).copied().collect(),
        })
    }

    /// Whether this setup was built from the parameter values in `values`.
    pub fn matches(&self, values: &[f64; COUNT]) -> bool {
        // Bitwise comparison: a parameter set to the same value keeps the setup.
        // Runs on every evaluation, so it must not allocate.
        // The number of parameters is fixed, so zip compares them all.
        self.parameters
            .iter()
            .zip(parameter_values(values))
            .all(|(a, b)| a.to_bits() == b.to_bits())
    }

    /// The pose at `time`: the inputs, or the spiral.
    pub fn pose(&self, values: &[f64; COUNT], time: f64) -> PoseInput {
        match self.source {
            PoseSource::Spiral(spiral) => spiral.pose(time),
            // The inputs x..fez are the pose columns, in their order.
            PoseSource::Inputs => pose_columns::pose_of(&values[vr::X as usize..=vr::FZ as usize]),
        }
    }
}

/// What one evaluation found besides the outputs.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A feasible pose.
    Feasible,
    /// No stability index (`stable` = 0: P or its midline point Q has no distribution
    /// within the bounds), with the reason naming the binding constraints.
    Infeasible(Option<String>),
}

/// Sets every output to zero (an infeasible or failed pose: never NaN).
pub fn zero_outputs(values: &mut [f64; COUNT]) {
    values[FIRST_OUTPUT as usize..].fill(0.0);
}

/// Evaluates the pose at `time` and writes all outputs into `values`: the core's pose
/// record (docs/SPEC.md section 11), then the pose used.
///
/// `warm` carries the horizontal forces at P and Q from the previous evaluation (as
/// the CLI's trajectory evaluation does), so consecutive steps need few Newton
/// iterations. A pose without a defined index is not an error: the record has its
/// zeros and the outcome gives the reason. An `Err` is a pose the core cannot work
/// with at all (for example directly under a pulley); the outputs are then zero too.
pub fn compute(
    setup: &Setup,
    values: &mut [f64; COUNT],
    time: f64,
    warm: &mut TrajectoryWarmStart,
) -> Result<Outcome, InputError> {
    let pose = setup.pose(values, time);
    zero_outputs(values);
    values[vr::POSE_X as usize] = pose.position[0];
    values[vr::POSE_Y as usize] = pose.position[1];
    values[vr::POSE_Z as usize] = pose.position[2];
    let report = setup.context.evaluate_along(&pose, warm)?;
    let first = FIRST_OUTPUT as usize;
    values[first..first + COLUMN_COUNT].copy_from_slice(&record::values(Ok(&report)));
    if setup.speed_limit {
        let limit = speed_limit_values(&setup.context, &pose);
        let at = vr::SPEED_LIMIT as usize;
        values[at..at + 3].copy_from_slice(&limit);
    }
    if report.stable() {
        return Ok(Outcome::Feasible);
    }
    let speed_max = setup.context.robot().spec().speed_max;
    Ok(Outcome::Infeasible(
        record::reason(Ok(&report), speed_max).map(|r| r.to_string()),
    ))
}

/// The speed limit along the pose's own path (docs/SPEC.md section 14.2): v*, the
/// binding code and cable; zeros (code 0, "not computed") for a pose at rest, which has
/// no direction, or when the limit cannot be found.
pub fn speed_limit_values(context: &PoseEvaluator, pose: &PoseInput) -> [f64; 3] {
    Motion::of_pose(pose)
        .ok()
        .and_then(|motion| SpeedLimit::at(context, pose.position, &motion).ok())
        .map_or([0.0; 3], |limit| limit.values())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::start_values;

    #[test]
    fn straight_start_pose_matches_the_spec() {
        let mut values = start_values();
        values[vr::CABLE_MODEL as usize] = 1.0;
        values[vr::TRAJECTORY_SOURCE as usize] = 0.0;
        let setup = Setup::new(&values).unwrap();
        let mut warm = TrajectoryWarmStart::default();
        assert_eq!(compute(&setup, &mut values, 0.0, &mut warm), Ok(Outcome::Feasible));
        // docs/SPEC.md section 9, straight cables at the spiral's t = 0.
        let expected = [849.2521, 442.2346, 270.6154, 423.5681];
        for (i, t) in expected.iter().enumerate() {
            let got = values[(vr::T1 + i as u32) as usize];
            assert!((got - t).abs() < 1e-3, "T{} = {got}", i + 1);
        }
        assert_eq!(values[vr::FEASIBLE as usize], 1.0);
    }

    #[test]
    fn spiral_mode_equals_inputs_mode_at_start() {
        let mut a = start_values();
        let setup_a = Setup::new(&a).unwrap();
        let mut b = start_values();
        b[vr::TRAJECTORY_SOURCE as usize] = 0.0;
        let setup_b = Setup::new(&b).unwrap();
        compute(&setup_a, &mut a, 0.0, &mut TrajectoryWarmStart::default()).unwrap();
        compute(&setup_b, &mut b, 0.0, &mut TrajectoryWarmStart::default()).unwrap();
        for r in vr::T1..=vr::POSE_Z {
            let (x, y) = (a[r as usize], b[r as usize]);
            assert!((x - y).abs() <= 1e-9 * x.abs().max(1.0), "vr {r}: {x} vs {y}");
        }
    }

    fn inputs_mode(speed_limit: bool, omega_min: f64) -> ([f64; COUNT], Setup) {
        let mut values = start_values();
        values[vr::TRAJECTORY_SOURCE as usize] = 0.0;
        values[vr::SPEED_LIMIT_OUTPUTS as usize] = f64::from(u8::from(speed_limit));
        values[vr::OMEGA_MIN as usize] = omega_min;
        let setup = Setup::new(&values).unwrap();
        (values, setup)
    }

    #[test]
    fn the_speed_limit_outputs_are_computed_only_when_asked() {
        let at = vr::SPEED_LIMIT as usize;
        let (mut off, setup) = inputs_mode(false, 0.02);
        compute(&setup, &mut off, 0.0, &mut TrajectoryWarmStart::default()).unwrap();
        assert_eq!(off[at..at + 3], [0.0; 3]);
        let (mut on, setup) = inputs_mode(true, 0.02);
        compute(&setup, &mut on, 0.0, &mut TrajectoryWarmStart::default()).unwrap();
        // The spiral's start pose along its own path: the core's limit, bit for bit.
        let pose = setup.pose(&on, 0.0);
        let motion = Motion::of_pose(&pose).unwrap();
        let want = SpeedLimit::at(&setup.context, pose.position, &motion).unwrap();
        assert_eq!(on[at..at + 3], want.values());
        assert!(want.speed > 0.0 && want.speed < 10.0, "{want:?}");
        // The record is the same either way.
        assert_eq!(off[FIRST_OUTPUT as usize..at], on[FIRST_OUTPUT as usize..at]);
    }

    #[test]
    fn the_margin_follows_omega_min_and_the_velocity_influence() {
        let output = |name: &str| (FIRST_OUTPUT as usize) + record::index_of(name).unwrap();
        let (mut values, setup) = inputs_mode(false, 0.02);
        compute(&setup, &mut values, 0.0, &mut TrajectoryWarmStart::default()).unwrap();
        let margin = values[output("margin")];
        assert_eq!(margin, values[vr::OMEGA_D as usize] - 0.02);
        assert_eq!(values[output("within_margin")], f64::from(u8::from(margin >= 0.0)));
        let (mut still, _) = inputs_mode(false, 0.02);
        still[vr::VELOCITY_INFLUENCE as usize] = 0.0;
        let setup = Setup::new(&still).unwrap();
        compute(&setup, &mut still, 0.0, &mut TrajectoryWarmStart::default()).unwrap();
        assert_eq!(still[vr::OMEGA_D as usize], still[vr::OMEGA_S as usize]);
        assert_eq!(still[output("margin")], still[vr::OMEGA_S as usize] - 0.02);
        // Faster than v_max: with the velocity influence every output agrees that the
        // index ignores the speed (no clamped f(v), no flag, no reason of the speed).
        let mut fast = still;
        fast[vr::VX as usize] = 3.0 * setup.context.robot().spec().speed_max;
        let outcome = compute(&setup, &mut fast, 0.0, &mut TrajectoryWarmStart::default()).unwrap();
        assert_eq!(outcome, Outcome::Feasible);
        assert_eq!(fast[output("f_v")], 1.0);
        assert_eq!(fast[output("speed_exceeded")], 0.0);
        assert_eq!(fast[vr::OMEGA_D as usize], fast[vr::OMEGA_S as usize]);
        assert_eq!(
            fast[output("within_margin")],
            f64::from(u8::from(fast[output("margin")] >= 0.0))
        );
        let report = setup.context.evaluate(&setup.pose(&fast, 0.0), None).unwrap();
        assert_eq!(
            record::reason(Ok(&report), setup.context.robot().spec().speed_max),
            None
        );
        // With it, the same pose is clamped, flagged and explained.
        let (mut clamped, applied) = inputs_mode(false, 0.02);
        clamped[vr::VX as usize] = fast[vr::VX as usize];
        compute(&applied, &mut clamped, 0.0, &mut TrajectoryWarmStart::default()).unwrap();
        assert_eq!([clamped[output("f_v")], clamped[output("speed_exceeded")]], [0.0, 1.0]);
        for bad in [-0.5, 1.0, f64::NAN] {
            let mut values = start_values();
            values[vr::OMEGA_MIN as usize] = bad;
            let error = Setup::new(&values).unwrap_err();
            assert!(error.0.starts_with("omega_min: "), "{bad}: {}", error.0);
        }
    }

    #[test]
    fn bad_parameter_names_the_variable() {
        let mut values = start_values();
        values[vr::T_MIN as usize] = -1.0;
        let error = Setup::new(&values).unwrap_err();
        assert!(error.0.starts_with("T_min"), "{}", error.0);
    }

    #[test]
    fn a_bad_cable_stiffness_names_the_parameter() {
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let mut values = start_values();
            values[vr::CABLE_STIFFNESS as usize] = bad;
            let error = Setup::new(&values).unwrap_err();
            assert!(error.0.starts_with("cable_stiffness: "), "{bad}: {}", error.0);
        }
    }

    #[test]
    fn elastic_cables_stretch_and_a_new_stiffness_rebuilds_the_setup() {
        let output = |name: &str| (FIRST_OUTPUT as usize) + record::index_of(name).unwrap();
        let mut rigid = start_values();
        let setup = Setup::new(&rigid).unwrap();
        compute(&setup, &mut rigid, 0.0, &mut TrajectoryWarmStart::default()).unwrap();
        let mut elastic = start_values();
        elastic[vr::CABLE_STIFFNESS as usize] = 1e6;
        assert!(!setup.matches(&elastic));
        let elastic_setup = Setup::new(&elastic).unwrap();
        assert!(elastic_setup.matches(&elastic));
        compute(&elastic_setup, &mut elastic, 0.0, &mut TrajectoryWarmStart::default()).unwrap();
        for n in 1..=4 {
            let stretch = format!("stretch{n}");
            assert_eq!(rigid[output(&stretch)], 0.0);
            assert!(elastic[output(&stretch)] > 0.0, "{stretch}");
            let l0 = format!("L0_{n}");
            assert!(elastic[output(&l0)] < rigid[output(&l0)], "{l0}");
        }
        assert!(elastic[output("f_min")] > 0.0);
        assert!(elastic[output("f_min")] < rigid[output("f_min")]);
    }
}
