//! The ends of the feasible arcs of the catenary solution curve, found by bracketing
//! (docs/SPEC.md sections 3 and 10.3).
//!
//! Each cable's bounds are a range of its own H (`ForceRange`), so the feasible set
//! is the solution curve inside the box `lower_i <= H_i <= upper_i`. An arc of the
//! curve inside the box ends on a face `H_i = bound`. On such a face the two
//! horizontal equations are linear in the other three forces, which therefore lie on
//! a line `H_J(s) = p + s m`, clipped to the box as an interval of s; the vertical
//! equation is one scalar function `G(s)` on that interval. Its roots, bracketed by
//! sampling and refined by regula falsi, are every end of every feasible arc that the
//! sampling resolves. No root on any face (and no feasible KKT point) means the
//! curve does not enter the box: the pose is infeasible. Looser bounds give a larger
//! box whose faces the same arcs reach, so feasibility is monotone in every bound.

use nalgebra::{Matrix2, Vector2, Vector3, Vector4};

use super::constraint::{Constraint, ForceRange};
use super::Problem;
use crate::cable::catenary_vertical_force;
use crate::elastic::catenary_end_forces;

/// Samples of G per face: two roots closer than 1/32 of a face's interval are missed.
const SAMPLES: usize = 32;
/// Steps of the bracketed root search on one face.
const ROOT_STEPS: usize = 100;

/// What the faces say about the curve and the box.
pub(crate) struct Faces {
    /// Every bracketed point (horizontal forces) where the curve meets a face
    /// inside the box.
    pub points: Vec<Vector4<f64>>,
    /// The constraints of the faces where `|G|` came closest to zero, for the
    /// message when there are no points; empty when no face meets the horizontal
    /// equations inside the box at all.
    pub nearest: Vec<Constraint>,
}

/// One face: the line of a face, clipped to the box as `s` in `interval`.
struct Face {
    line: FaceLine,
    constraint: Constraint,
    interval: [f64; 2],
}

/// The line of a face: cable `cable` pinned at `value`, the horizontal equations
/// solved for the other three as `H_J(s) = particular + s direction`.
pub(crate) struct FaceLine {
    pub cable: usize,
    pub value: f64,
    pub others: [usize; 3],
    pub particular: Vector3<f64>,
    pub direction: Vector3<f64>,
}

impl FaceLine {
    /// `None` when the other three horizontal directions do not span the plane.
    pub fn new(problem: &Problem, cable: usize, value: f64) -> Option<FaceLine> {
        let others: [usize; 3] = match cable {
            0 => [1, 2, 3],
            1 => [0, 2, 3],
            2 => [0, 1, 3],
            _ => [0, 1, 2],
        };
        let u = |i: usize| problem.spans[i].direction;
        let row_x = Vector3::from_fn(|k, _| u(others[k])[0]);
        let row_y = Vector3::from_fn(|k, _| u(others[k])[1]);
        let rhs = Vector2::new(
            problem.force[0] - value * u(cable)[0],
            problem.force[1] - value * u(cable)[1],
        );
        // Minimum-norm solution of the 2x3 system and its null direction.
        let gram = Matrix2::new(
            row_x.dot(&row_x),
            row_x.dot(&row_y),
            row_y.dot(&row_x),
            row_y.dot(&row_y),
        );
        let coefficients = gram.lu().solve(&rhs)?;
        let particular = row_x * coefficients[0] + row_y * coefficients[1];
        let direction = row_x.cross(&row_y);
        if direction.norm() <= 1e-12 || !particular.iter().all(|x| x.is_finite()) {
            return None;
        }
        Some(FaceLine {
            cable,
            value,
            others,
            particular,
            direction,
        })
    }

    /// The four horizontal forces at `s`.
    pub fn forces(&self, s: f64) -> Vector4<f64> {
        let mut h = Vector4::zeros();
        h[self.cable] = self.value;
        for (k, &j) in self.others.iter().enumerate() {
            h[j] = self.particular[k] + s * self.direction[k];
        }
        h
    }

    /// The s of the point of the line nearest to `h` (in the three free forces).
    pub fn nearest(&self, h: &Vector4<f64>) -> f64 {
        let offset = Vector3::from_fn(|k, _| h[self.others[k]]) - self.particular;
        offset.dot(&self.direction) / self.direction.norm_squared()
    }

    /// The vertical equation on the face, `sum_i V_P,i(H_i) - F_z`, with the pinned
    /// cable's part `pinned = V_P(bound) - F_z` computed once.
    pub fn vertical(&self, problem: &Problem, pinned: f64, s: f64) -> f64 {
        self.others
            .iter()
            .enumerate()
            .map(|(k, &j)| {
                let h = self.particular[k] + s * self.direction[k];
                vertical_force(problem, j, h)
            })
            .sum::<f64>()
            + pinned
    }
}

impl Face {
    fn new(problem: &Problem, ranges: &[ForceRange; 4], cable: usize, upper: bool) -> Option<Face> {
        let range = &ranges[cable];
        let (value, constraint) = if upper {
            (range.upper, range.upper_constraint)
        } else {
            (range.lower, range.lower_constraint)
        };
        let line = FaceLine::new(problem, cable, value)?;
        let mut interval = [f64::NEG_INFINITY, f64::INFINITY];
        for (k, &j) in line.others.iter().enumerate() {
            let (p, m) = (line.particular[k], line.direction[k]);
            let [a, b] = [ranges[j].lower, ranges[j].upper];
            if m == 0.0 {
                if p < a || p > b {
                    return None;
                }
                continue;
            }
            let (s1, s2) = ((a - p) / m, (b - p) / m);
            interval[0] = interval[0].max(s1.min(s2));
            interval[1] = interval[1].min(s1.max(s2));
        }
        (interval[0] <= interval[1]).then_some(Face {
            line,
            constraint,
            interval,
        })
    }
}

/// The curve's points on every face of the box.
pub(crate) fn face_points(problem: &Problem, ranges: &[ForceRange; 4]) -> Faces {
    let mut points = Vec::new();
    let mut nearest: Vec<(f64, Constraint)> = Vec::new();
    for cable in 0..4 {
        for upper in [false, true] {
            let Some(face) = Face::new(problem, ranges, cable, upper) else {
                continue;
            };
            let [lo, hi] = face.interval;
            let pinned = vertical_force(problem, cable, face.line.value) - problem.force[2];
            let at = |k: usize| lo + (hi - lo) * k as f64 / SAMPLES as f64;
            let mut previous = (at(0), face.line.vertical(problem, pinned, at(0)));
            let mut closest = previous.1.abs();
            for k in 0..=SAMPLES {
                let s = at(k);
                let g = if k == 0 {
                    previous.1
                } else {
                    face.line.vertical(problem, pinned, s)
                };
                closest = closest.min(g.abs());
                if g == 0.0 {
                    points.push(face.line.forces(s));
                } else if k > 0 && previous.1 != 0.0 && (g > 0.0) != (previous.1 > 0.0) {
                    let tolerance = 1e-15 * (lo.abs() + hi.abs()) + f64::MIN_POSITIVE;
                    let root = bracketed_root(
                        |s| face.line.vertical(problem, pinned, s),
                        previous.0,
                        s,
                        previous.1,
                        g,
                        tolerance,
                    );
                    points.push(face.line.forces(root));
                }
                previous = (s, g);
                if hi == lo {
                    break;
                }
            }
            nearest.push((closest, face.constraint));
        }
    }
    // The two nearest faces, by two passes rather than a sort (the browser module
    // is size-limited and a sort is large code).
    let mut binding = Vec::with_capacity(2);
    for _ in 0..2 {
        let Some(k) = (0..nearest.len()).min_by(|&a, &b| nearest[a].0.total_cmp(&nearest[b].0)) else {
            break;
        };
        binding.push(nearest.swap_remove(k).1);
    }
    Faces {
        points,
        nearest: binding,
    }
}

/// A root of `f` between `a` and `b`, where `f(a) = fa` and `f(b) = fb` differ in
/// sign, by regula falsi with the Illinois modification (the bracket always holds
/// the root, and it shrinks superlinearly), to `tolerance` in s.
fn bracketed_root(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, mut fa: f64, mut fb: f64, tolerance: f64) -> f64 {
    let mut side = 0;
    for _ in 0..ROOT_STEPS {
        let x = b - fb * (b - a) / (fb - fa);
        let x = if x > a.min(b) && x < a.max(b) { x } else { 0.5 * (a + b) };
        let fx = f(x);
        if fx == 0.0 || (b - a).abs() <= tolerance {
            return x;
        }
        if (fx > 0.0) == (fb > 0.0) {
            // x replaces b; a stays: halve its value after two stays in a row.
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = b;
            fa = fb;
            b = x;
            fb = fx;
            side = 1;
        }
    }
    // Every step keeps the root bracketed; the cap is far beyond what the
    // superlinear convergence needs, and the midpoint of a bracket narrower than
    // any float step of H is exact to the residual check of section 10.2.
    0.5 * (a + b)
}

/// The vertical force of cable `j` at P for horizontal force `h`: the inextensible
/// closed form, or Irvine's elastic catenary when the robot gives EA.
fn vertical_force(problem: &Problem, j: usize, h: f64) -> f64 {
    match problem.material.elastic_stiffness() {
        None => catenary_vertical_force(&problem.spans[j], problem.material.weight, h),
        Some(_) => catenary_end_forces(&problem.material, &problem.spans[j], h, j).1[0],
    }
}
