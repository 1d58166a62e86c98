//! The geometric path of a plan (docs/SPEC.md section 15.1): `P(s)` with its first and
//! second derivatives in the path parameter `s`, which need not be arc length.

use serde::{Deserialize, Serialize};

use crate::error::{finite3, InputError};
use crate::pose::norm3;
use crate::robot::{within_coordinates, Robot};
use crate::trajectory::Spiral;

/// Most waypoints of a path (the grid's bound, docs/SPEC.md section 10.5).
pub const MAX_WAYPOINTS: usize = crate::trajectory::MAX_SAMPLES;

/// How a path goes through its waypoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Curve {
    /// Straight segments; the end-effector stops at every corner (a corner has no
    /// bounded curvature).
    Polyline,
    /// The natural cubic spline through the waypoints, parametrised by cumulative
    /// chord length (zero curvature at both ends).
    Spline,
}

impl std::str::FromStr for Curve {
    type Err = InputError;
    fn from_str(text: &str) -> Result<Self, InputError> {
        match text {
            "polyline" => Ok(Curve::Polyline),
            "spline" => Ok(Curve::Spline),
            _ => Err(InputError::invalid(
                "plan.curve",
                format!("must be polyline or spline, got {text:?}"),
            )),
        }
    }
}

/// A point of the path: `P(s)`, `P'(s)`, `P''(s)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Path parameter s.
    pub s: f64,
    /// Position P(s), m.
    pub position: [f64; 3],
    /// Tangent `dP/ds`.
    pub tangent: [f64; 3],
    /// Curvature vector `d^2P/ds^2`.
    pub curvature: [f64; 3],
}

/// A path: waypoints joined by a polyline or a spline, or the paper's spiral.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    shape: Shape,
    /// Parameters where the polyline turns: the end-effector must stop there.
    corners: Vec<f64>,
    length: f64,
}

#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// Knots `s_k` and, per coordinate, the values and second derivatives at the knots
    /// (all zero for a polyline).
    Pieces {
        knots: Vec<f64>,
        values: Vec<[f64; 3]>,
        second: Vec<[f64; 3]>,
    },
    /// The spiral's own time is the parameter.
    Spiral(Spiral),
}

impl Path {
    /// The path through `waypoints` (at least 2, finite, within
    /// [`crate::robot::MAX_COORDINATE`], no point repeating the one before it, each in
    /// the workspace of `robot`: inside the pulleys' footprint and below the lowest
    /// pulley).
    pub fn through(robot: &Robot, waypoints: &[[f64; 3]], curve: Curve) -> Result<Self, InputError> {
        check_waypoints(robot, waypoints)?;
        let mut knots = vec![0.0];
        for pair in waypoints.windows(2) {
            let chord = norm3(sub(pair[1], pair[0]));
            knots.push(knots.last().copied().unwrap_or(0.0) + chord);
        }
        let length = knots.last().copied().unwrap_or(0.0);
        let (second, corners) = match curve {
            Curve::Spline => (natural_spline_second_derivatives(&knots, waypoints), Vec::new()),
            Curve::Polyline => (vec![[0.0; 3]; waypoints.len()], polyline_corners(&knots, waypoints)),
        };
        Ok(Path {
            shape: Shape::Pieces {
                knots,
                values: waypoints.to_vec(),
                second,
            },
            corners,
            length,
        })
    }

    /// The paper's spiral from time 0 to `duration` (parameter: its time, s).
    pub fn spiral(spiral: Spiral, duration: f64) -> Result<Self, InputError> {
        spiral.validate()?;
        crate::error::positive("spiral.duration", duration)?;
        crate::robot::at_most(
            "spiral.duration",
            duration,
            crate::trajectory::MAX_TRAJECTORY_PARAMETER,
            "s",
        )?;
        Ok(Path {
            shape: Shape::Spiral(spiral),
            corners: Vec::new(),
            length: duration,
        })
    }

    /// The parameter range `[0, length]`.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Parameters where the path has a corner (a polyline's interior waypoints where its
    /// direction changes).
    pub fn corners(&self) -> &[f64] {
        &self.corners
    }

    /// `P`, `P'`, `P''` at `s` (clamped to the range). On a polyline, a waypoint belongs
    /// to the segment after it (the last to the one before).
    pub fn at(&self, s: f64) -> PathPoint {
        let s = s.clamp(0.0, self.length);
        match &self.shape {
            Shape::Spiral(spiral) => {
                let pose = spiral.pose(s);
                PathPoint {
                    s,
                    position: pose.position,
                    tangent: pose.velocity,
                    curvature: pose.acceleration,
                }
            }
            Shape::Pieces { knots, values, second } => {
                let k = knots.partition_point(|&knot| knot <= s).clamp(1, knots.len() - 1) - 1;
                cubic_piece(
                    knots[k],
                    knots[k + 1],
                    values[k],
                    values[k + 1],
                    second[k],
                    second[k + 1],
                    s,
                )
            }
        }
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// The cubic of one spline piece on `[a, b]` from its end values `y` and second
/// derivatives `m` (the standard form, e.g. Press et al., Numerical Recipes 3.3):
/// `y = A y0 + B y1 + ((A^3 - A) m0 + (B^3 - B) m1) h^2 / 6`, `A = (b - s)/h`, `B = 1 - A`.
fn cubic_piece(a: f64, b: f64, y0: [f64; 3], y1: [f64; 3], m0: [f64; 3], m1: [f64; 3], s: f64) -> PathPoint {
    let h = b - a;
    let big_a = (b - s) / h;
    let big_b = 1.0 - big_a;
    let point = |c: usize| {
        let value = big_a * y0[c]
            + big_b * y1[c]
            + ((big_a.powi(3) - big_a) * m0[c] + (big_b.powi(3) - big_b) * m1[c]) * h * h / 6.0;
        let slope = (y1[c] - y0[c]) / h - (3.0 * big_a * big_a - 1.0) * h * m0[c] / 6.0
            + (3.0 * big_b * big_b - 1.0) * h * m1[c] / 6.0;
        let curvature = big_a * m0[c] + big_b * m1[c];
        (value, slope, curvature)
    };
    let [x, y, z] = [point(0), point(1), point(2)];
    PathPoint {
        s,
        position: [x.0, y.0, z.0],
        tangent: [x.1, y.1, z.1],
        curvature: [x.2, y.2, z.2],
    }
}

/// Second derivatives of the natural cubic spline (zero at both ends) through
/// `values` at `knots`: the tridiagonal system of Numerical Recipes 3.3 by the Thomas
/// algorithm (diagonally dominant, so no pivoting is needed).
fn natural_spline_second_derivatives(knots: &[f64], values: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let n = knots.len();
    let mut second = vec![[0.0; 3]; n];
    if n < 3 {
        return second;
    }
    // Unknowns m_1..m_{n-2}: h_{k-1} m_{k-1} + 2 (h_{k-1} + h_k) m_k + h_k m_{k+1} = r_k.
    let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
    let mut diagonal = vec![0.0; n];
    let mut rhs = vec![[0.0; 3]; n];
    for k in 1..n - 1 {
        diagonal[k] = 2.0 * (h[k - 1] + h[k]);
        for c in 0..3 {
            rhs[k][c] = 6.0 * ((values[k + 1][c] - values[k][c]) / h[k] - (values[k][c] - values[k - 1][c]) / h[k - 1]);
        }
    }
    for k in 2..n - 1 {
        let factor = h[k - 1] / diagonal[k - 1];
        diagonal[k] -= factor * h[k - 1];
        let previous = rhs[k - 1];
        for (value, before) in rhs[k].iter_mut().zip(previous) {
            *value -= factor * before;
        }
    }
    for k in (1..n - 1).rev() {
        for c in 0..3 {
            let next = if k + 1 < n - 1 { h[k] * second[k + 1][c] } else { 0.0 };
            second[k][c] = (rhs[k][c] - next) / diagonal[k];
        }
    }
    second
}

/// The interior waypoints of a polyline where its direction changes (by more than
/// 1e-9 rad): the end-effector must be at rest there.
fn polyline_corners(knots: &[f64], waypoints: &[[f64; 3]]) -> Vec<f64> {
    let mut corners = Vec::new();
    for k in 1..waypoints.len().saturating_sub(1) {
        let (a, b) = (sub(waypoints[k], waypoints[k - 1]), sub(waypoints[k + 1], waypoints[k]));
        let cross = crate::vec3::cross(&a, &b);
        if norm3(cross) > 1e-9 * norm3(a) * norm3(b) || crate::vec3::dot(&a, &b) < 0.0 {
            corners.push(knots[k]);
        }
    }
    corners
}

/// Checks the waypoints of a path (see [`Path::through`]), naming the first that fails
/// as `path[k]` (1-based, as a file's rows).
fn check_waypoints(robot: &Robot, waypoints: &[[f64; 3]]) -> Result<(), InputError> {
    if waypoints.len() < 2 {
        return Err(InputError::invalid(
            "path",
            format!("needs at least 2 waypoints, got {}", waypoints.len()),
        ));
    }
    if waypoints.len() > MAX_WAYPOINTS {
        return Err(InputError::invalid(
            "path",
            format!(
                "has {} waypoints, at most {MAX_WAYPOINTS} are accepted",
                waypoints.len()
            ),
        ));
    }
    for (k, point) in waypoints.iter().enumerate() {
        let field = format!("path[{}]", k + 1);
        finite3(&field, *point)?;
        within_coordinates(&field, *point)?;
        if k > 0 {
            let chord = norm3(sub(*point, waypoints[k - 1]));
            if chord <= 1e-9 * robot.size() {
                return Err(InputError::invalid(
                    field,
                    format!("repeats waypoint {k} ({point:?}); every waypoint must differ from the one before it"),
                ));
            }
        }
        if let Some(why) = outside_workspace(robot, *point) {
            return Err(InputError::invalid(
                field,
                format!("{point:?} is outside the workspace: {why}"),
            ));
        }
    }
    Ok(())
}

/// Why a point is outside the workspace, if it is: at or above the lowest pulley, or
/// outside the pulleys' footprint in plan view (the convex hull of their horizontal
/// positions), where the cables cannot hold it.
pub fn outside_workspace(robot: &Robot, point: [f64; 3]) -> Option<String> {
    let top = robot.lowest_pulley_height();
    if point[2] >= top {
        return Some(format!("z = {} m is not below the lowest pulley ({top} m)", point[2]));
    }
    let hull = footprint(robot);
    let n = hull.len();
    for k in 0..n {
        let (a, b) = (hull[k], hull[(k + 1) % n]);
        let cross = (b[0] - a[0]) * (point[1] - a[1]) - (b[1] - a[1]) * (point[0] - a[0]);
        if cross < 0.0 {
            return Some("outside the pulleys' footprint in plan view".to_string());
        }
    }
    None
}

/// The convex hull of the pulleys' horizontal positions, counter-clockwise
/// (Andrew's monotone chain on four points).
fn footprint(robot: &Robot) -> Vec<[f64; 2]> {
    let mut points: Vec<[f64; 2]> = (0..4).map(|i| [robot.pulley(i)[0], robot.pulley(i)[1]]).collect();
    points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let turn = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2 && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spline_goes_through_its_waypoints_with_continuous_derivatives() {
        let robot = Robot::default();
        let waypoints = [
            [20.0, 20.0, 10.0],
            [40.0, 30.0, 12.0],
            [60.0, 25.0, 8.0],
            [70.0, 60.0, 10.0],
        ];
        let path = Path::through(&robot, &waypoints, Curve::Spline).unwrap();
        let Shape::Pieces { knots, .. } = &path.shape else {
            unreachable!()
        };
        for (k, &s) in knots.iter().enumerate() {
            let p = path.at(s);
            for (value, expected) in p.position.iter().zip(waypoints[k]) {
                assert!((value - expected).abs() < 1e-12);
            }
            if k > 0 && k + 1 < knots.len() {
                let (before, after) = (path.at(s - 1e-7), path.at(s + 1e-7));
                for c in 0..3 {
                    assert!((before.tangent[c] - after.tangent[c]).abs() < 1e-6);
                    assert!((before.curvature[c] - after.curvature[c]).abs() < 1e-6);
                }
            }
        }
        // Derivatives against differences.
        let (s, h) = (17.0, 1e-5);
        let (a, b, p) = (path.at(s - h), path.at(s + h), path.at(s));
        for c in 0..3 {
            assert!(((b.position[c] - a.position[c]) / (2.0 * h) - p.tangent[c]).abs() < 1e-6);
            assert!(((b.tangent[c] - a.tangent[c]) / (2.0 * h) - p.curvature[c]).abs() < 1e-6);
        }
        // Natural ends.
        assert_eq!(path.at(0.0).curvature, [0.0; 3]);
    }

    #[test]
    fn a_polyline_stops_at_its_corners_only() {
        let robot = Robot::default();
        let straight = [[20.0, 20.0, 10.0], [30.0, 20.0, 10.0], [40.0, 20.0, 10.0]];
        assert!(Path::through(&robot, &straight, Curve::Polyline)
            .unwrap()
            .corners()
            .is_empty());
        let turn = [[20.0, 20.0, 10.0], [30.0, 20.0, 10.0], [30.0, 30.0, 10.0]];
        assert_eq!(
            Path::through(&robot, &turn, Curve::Polyline).unwrap().corners(),
            &[10.0]
        );
    }

    #[test]
    fn bad_waypoints_name_their_row() {
        let robot = Robot::default();
        let field = |points: &[[f64; 3]]| Path::through(&robot, points, Curve::Spline).unwrap_err();
        assert_eq!(field(&[[20.0, 20.0, 10.0]]).field(), "path");
        let e = field(&[[20.0, 20.0, 10.0], [20.0, 20.0, 10.0]]);
        assert_eq!(e.field(), "path[2]");
        assert!(e.to_string().contains("repeats"), "{e}");
        assert_eq!(
            field(&[[20.0, 20.0, 10.0], [20.0, f64::NAN, 10.0]]).field(),
            "path[2].y"
        );
        let e = field(&[[20.0, 20.0, 10.0], [120.0, 20.0, 10.0]]);
        assert!(e.field() == "path[2]" && e.to_string().contains("workspace"), "{e}");
        let e = field(&[[20.0, 20.0, 30.0], [21.0, 20.0, 10.0]]);
        assert!(e.field() == "path[1]" && e.to_string().contains("lowest pulley"), "{e}");
    }
}
