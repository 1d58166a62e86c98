//! Forward statics of straight inextensible cables: P minimises the load's potential
//! `F . P` over the intersection of the balls `|P - B_i| <= L0_i`. The problem is
//! convex, so its minimiser is the best feasible point among the minimisers on each
//! face: one cable taut (`P = B_i - L0_i F / |F|`), two (the lowest point of the circle
//! where two spheres meet) or three (the points where three spheres meet).

use nalgebra::{Matrix3, Vector3};

use super::{ForwardCable, ForwardError, ForwardSolution, TAUT};
use crate::cable::CableModel;
use crate::pose::PoseInput;
use crate::robot::Robot;
use crate::tension::tension_distribution;

/// Feasibility slack of a candidate, relative to the cable length.
const INSIDE: f64 = 1e-11;

pub(super) fn solve(robot: &Robot, lengths: &[f64; 4], load: Vector3<f64>) -> Result<ForwardSolution, ForwardError> {
    let pulleys: [Vector3<f64>; 4] = std::array::from_fn(|i| Vector3::from(robot.pulley(i)));
    let position = lowest_point(&pulleys, lengths, &load)
        .ok_or_else(|| ForwardError::NoEquilibrium("the four length spheres have no common point".into()))?;
    let taut: [bool; 4] = std::array::from_fn(|n| (position - pulleys[n]).norm() >= lengths[n] * (1.0 - TAUT));
    let tensions = tensions(robot, &pulleys, &position, &taut, &load)?;
    let mut net = Vector3::zeros();
    // From the 3D chords, not the spans: hanging from one pulley, P is right below it.
    let cables = std::array::from_fn(|n| {
        let chord = pulleys[n] - position;
        let t = tensions[n];
        // A slack cable pulls nothing, even with P at its pulley (a zero chord).
        let unit = if t == 0.0 {
            Vector3::zeros()
        } else {
            chord / chord.norm()
        };
        net += unit * t;
        ForwardCable {
            taut: taut[n],
            horizontal_force: t * unit.xy().norm(),
            vertical_force_effector: t * unit[2],
            tension_effector: t,
            tension_pulley: t,
            stretch: 0.0,
        }
    });
    Ok(ForwardSolution {
        model: CableModel::Straight,
        position: position.into(),
        cables,
        stiffness: None,
        stable: true,
        iterations: 0,
        continued: false,
        residual: (net - load).norm() / load.norm(),
    })
}

/// The minimiser of `F . P` over the intersection of the balls `|P - B_i| <= L_i`, or
/// `None` when they have no common point.
pub(super) fn lowest_point(
    pulleys: &[Vector3<f64>; 4],
    lengths: &[f64; 4],
    load: &Vector3<f64>,
) -> Option<Vector3<f64>> {
    let direction = load / load.norm();
    let mut candidates: Vec<Vector3<f64>> = (0..4).map(|i| pulleys[i] - direction * lengths[i]).collect();
    for i in 0..4 {
        for j in i + 1..4 {
            candidates.extend(lowest_on_circle(pulleys, lengths, [i, j], &direction));
            for k in j + 1..4 {
                candidates.extend(three_spheres(pulleys, lengths, [i, j, k]));
            }
        }
    }
    let inside = |p: &Vector3<f64>| (0..4).all(|n| (p - pulleys[n]).norm() <= lengths[n] * (1.0 + INSIDE));
    candidates
        .into_iter()
        .filter(inside)
        .min_by(|a, b| load.dot(a).total_cmp(&load.dot(b)))
}

/// The lowest point (least `F . P`) of the circle where spheres `pair` meet.
fn lowest_on_circle(
    pulleys: &[Vector3<f64>; 4],
    lengths: &[f64; 4],
    [i, j]: [usize; 2],
    direction: &Vector3<f64>,
) -> Option<Vector3<f64>> {
    let axis = pulleys[j] - pulleys[i];
    let d = axis.norm();
    let n = axis / d;
    let a = (lengths[i].powi(2) - lengths[j].powi(2) + d * d) / (2.0 * d);
    let radius2 = lengths[i].powi(2) - a * a;
    if radius2 < 0.0 {
        return None;
    }
    let across = direction - n * n.dot(direction);
    let norm = across.norm();
    (norm > 1e-12).then(|| pulleys[i] + n * a - across * (radius2.sqrt() / norm))
}

/// The (up to two) points where the spheres `triple` meet.
fn three_spheres(pulleys: &[Vector3<f64>; 4], lengths: &[f64; 4], [i, j, k]: [usize; 3]) -> Vec<Vector3<f64>> {
    let (bi, bj, bk) = (pulleys[i], pulleys[j], pulleys[k]);
    let normal = (bj - bi).cross(&(bk - bi));
    if normal.norm() <= 1e-12 * (bj - bi).norm() * (bk - bi).norm() {
        return Vec::new();
    }
    // Two radical planes 2 (B_n - B_i) . P = L_i^2 - L_n^2 + |B_n|^2 - |B_i|^2 and the
    // plane of the pulleys through B_i give the foot of the line of solutions.
    let rhs = |n: usize| lengths[i].powi(2) - lengths[n].powi(2) + pulleys[n].norm_squared() - bi.norm_squared();
    let matrix = Matrix3::from_rows(&[
        (2.0 * (bj - bi)).transpose(),
        (2.0 * (bk - bi)).transpose(),
        normal.transpose(),
    ]);
    let Some(foot) = matrix.lu().solve(&Vector3::new(rhs(j), rhs(k), normal.dot(&bi))) else {
        return Vec::new();
    };
    let offset = foot - bi;
    let (a, b, c) = (
        normal.norm_squared(),
        2.0 * normal.dot(&offset),
        offset.norm_squared() - lengths[i].powi(2),
    );
    let discriminant = b * b - 4.0 * a * c;
    if discriminant < 0.0 {
        return Vec::new();
    }
    let root = discriminant.sqrt();
    [(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)]
        .into_iter()
        .map(|t| foot + normal * t)
        .collect()
}

/// Tensions of the taut cables balancing `load`: one, two or three taut cables by least
/// squares; four (statically indeterminate) by the core's min-variance distribution.
fn tensions(
    robot: &Robot,
    pulleys: &[Vector3<f64>; 4],
    position: &Vector3<f64>,
    taut: &[bool; 4],
    load: &Vector3<f64>,
) -> Result<[f64; 4], ForwardError> {
    let active: Vec<usize> = (0..4).filter(|&n| taut[n]).collect();
    if active.len() == 4 {
        let pose = PoseInput {
            position: (*position).into(),
            external_force: [
                -load[0],
                -load[1],
                robot.spec().end_effector_mass * robot.spec().gravity - load[2],
            ],
            ..PoseInput::default()
        };
        if let Ok(d) = tension_distribution(robot, CableModel::Straight, &pose, None) {
            return Ok(d.tensions());
        }
    }
    if active.is_empty() {
        return Err(ForwardError::NoEquilibrium(
            "no cable is taut at the lowest point".into(),
        ));
    }
    let units: Vec<Vector3<f64>> = active.iter().map(|&n| (pulleys[n] - position).normalize()).collect();
    let a = nalgebra::DMatrix::from_fn(3, units.len(), |r, c| units[c][r]);
    let solution = a
        .clone()
        .svd(true, true)
        .solve(&nalgebra::DVector::from_column_slice(load.as_slice()), 1e-12)
        .map_err(|e| ForwardError::NoEquilibrium(e.to_string()))?;
    let mut tensions = [0.0; 4];
    for (slot, &n) in active.iter().enumerate() {
        tensions[n] = solution[slot];
    }
    if tensions.iter().any(|&t| t < -1e-9 * load.norm()) {
        return Err(ForwardError::NoEquilibrium(
            "the taut cables would have to push to hold the load".into(),
        ));
    }
    Ok(tensions.map(|t| t.max(0.0)))
}
