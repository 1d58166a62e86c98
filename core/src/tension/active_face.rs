//! The trajectory fast path when the optimum sits on one bound (docs/SPEC.md
//! section 10.3).
//!
//! Along a trajectory the sag limit (or a tension bound) of one cable is often
//! active for many samples in a row. Then the KKT point from the warm start breaks
//! exactly that bound, and the optimum is the arc end on its face `H_j = bound`:
//! on the face the horizontal equations put the other three forces on a line
//! (`FaceLine`) and the vertical equation is one scalar root, found by Newton from
//! the warm start. That end is accepted only with a certificate of local
//! optimality: every other bound kept, every cable on its taut branch, and the KKT
//! multiplier of the active bound of the sign of a minimum, i.e. the variance does
//! not fall along the curve into the box, `grad f . t >= 0` with the curve tangent
//! `t` (`J t = 0`) oriented into the box. Anything else takes the full face search.
//!
//! The browser module (wasm32) leaves this path out for its size budget (300 KiB):
//! there such samples take the full search, which finds the same arc end.

use nalgebra::Vector4;

use super::constraint::Limits;
use super::faces::FaceLine;
use super::Problem;
use crate::cable::{catenary_sag, CableState};
use crate::elastic::catenary_end_forces;

const MAX_ITERATIONS: u32 = 30;

/// Whether the solver takes this path: not in the browser module (wasm32), whose
/// size budget it exceeds; there the same samples take the full search.
pub(crate) const ENABLED: bool = !cfg!(target_arch = "wasm32");

/// Which bounds a point of the curve breaks, to a relative `tolerance`.
pub(crate) enum BoundCheck {
    /// Every cable keeps its bounds and is on its taut branch.
    Kept,
    /// Exactly one face of the box is crossed: `cable`'s upper bound (`T_max`)
    /// or its lower one (`T_min`, the sag limit or the taut branch).
    One { cable: usize, upper: bool },
    /// Faces of several cables, or both faces of one.
    Several,
}

impl BoundCheck {
    /// The check of `cables` (whose `dT_P/dH` are `tension_slopes`) against `limits`.
    pub fn of(limits: &Limits, cables: &[CableState; 4], tension_slopes: &[f64; 4], tolerance: f64) -> Self {
        let mut check = BoundCheck::Kept;
        for (cable, state) in cables.iter().enumerate() {
            let lower = tension_slopes[cable] < 0.0
                || state.tension_effector < limits.tension_min * (1.0 - tolerance)
                || state.sag_ratio > limits.sag_ratio_max * (1.0 + tolerance);
            let upper = state.tension_pulley > limits.tension_max * (1.0 + tolerance);
            check = match (lower, upper, check) {
                (false, false, check) => check,
                (true, true, _) | (_, _, BoundCheck::One { .. } | BoundCheck::Several) => BoundCheck::Several,
                (_, upper, BoundCheck::Kept) => BoundCheck::One { cable, upper },
            };
        }
        check
    }
}

/// The cable whose sag ratio at `h` lies within 1 % of r_max (the nearest such):
/// where the previous sample's optimum sat on that cable's sag limit, the solver
/// tries its face first. Only a guess of where to look (the parabolic ratio
/// `w l sqrt(1 + k^2) / (8H)` screens the cables before the exact sag); the answer
/// is certified either way.
pub(crate) fn sag_limited_cable(problem: &Problem, h: &Vector4<f64>) -> Option<usize> {
    let (weight, limit) = (problem.material.weight, problem.sag_ratio_max);
    let mut nearest: Option<(f64, usize)> = None;
    for (i, span) in problem.spans.iter().enumerate() {
        let k = span.chord_slope();
        let parabolic = weight * span.horizontal * (1.0 + k * k).sqrt() / (8.0 * h[i]);
        if (parabolic / limit - 1.0).abs() > 0.1 {
            continue;
        }
        let gap = (catenary_sag(span, weight, h[i]) / span.horizontal / limit - 1.0).abs();
        if gap <= 1e-2 && nearest.is_none_or(|(g, _)| gap < g) {
            nearest = Some((gap, i));
        }
    }
    nearest.map(|(_, i)| i)
}

/// The arc end on the face where `cable` sits at its upper (or lower) bound, by
/// Newton on the face's vertical equation from the point of the face line nearest
/// to `start`, when it is certified a local minimum (module documentation).
/// Returns H and the Newton iterations; `None` sends the pose to the full search.
pub(crate) fn active_face_optimum(
    problem: &Problem,
    limits: &Limits,
    cable: usize,
    upper: bool,
    start: &Vector4<f64>,
    step_tolerance: f64,
) -> Option<(Vector4<f64>, u32)> {
    let range = limits.catenary_range(cable, &problem.spans[cable]).ok()?.ok()?;
    let bound = if upper { range.upper } else { range.lower };
    let line = FaceLine::new(problem, cable, bound)?;
    let (h, iterations) = face_root(problem, &line, line.nearest(start), step_tolerance)?;
    is_local_minimum(problem, &line, &h, upper).then_some((h, iterations))
}

/// Newton on `G(s) = sum_k V_P,k(p_k + s m_k) + V_P,j(bound) - F_z`, each step kept
/// short of `H <= 0`; `None` when it leaves the region or does not converge.
fn face_root(problem: &Problem, line: &FaceLine, start: f64, step_tolerance: f64) -> Option<(Vector4<f64>, u32)> {
    let pinned = catenary_end_forces(&problem.material, &problem.spans[line.cable], line.value, line.cable).1[0]
        - problem.force[2];
    let mut s = start;
    for iteration in 1..=MAX_ITERATIONS {
        let h = line.forces(s);
        if !h.iter().all(|x| *x > 0.0) {
            return None;
        }
        let (mut value, mut slope) = (pinned, 0.0);
        for (k, &j) in line.others.iter().enumerate() {
            let vertical = catenary_end_forces(&problem.material, &problem.spans[j], h[j], j).1;
            value += vertical[0];
            slope += vertical[1] * line.direction[k];
        }
        let mut step = -value / slope;
        if !step.is_finite() {
            return None;
        }
        // Keep every free force above a tenth of its value.
        for (k, &j) in line.others.iter().enumerate() {
            let change = step * line.direction[k];
            if change < -0.9 * h[j] {
                step *= -0.9 * h[j] / change;
            }
        }
        s += step;
        if (step * line.direction.amax()).abs() <= step_tolerance * h.amax() {
            return Some((line.forces(s), iteration));
        }
    }
    None
}

/// True when at `h` every cable is on its taut branch and the variance does not
/// fall along the curve into the box through the face of `cable`: the KKT
/// multiplier of that bound has the sign of a minimum.
fn is_local_minimum(problem: &Problem, line: &FaceLine, h: &Vector4<f64>, upper: bool) -> bool {
    let cable = line.cable;
    let ends: [_; 4] = std::array::from_fn(|i| catenary_end_forces(&problem.material, &problem.spans[i], h[i], i));
    if !ends.iter().all(|(tension, _)| tension[1] >= 0.0) {
        return false;
    }
    // The tangent t (J t = 0) from two solutions of the horizontal equations, the
    // chord null vector n and the face line's direction e (0 for the pinned cable):
    // t = (v' . e) n - (v' . n) e keeps the vertical row v' = dV_P/dH too.
    let mut e = Vector4::zeros();
    for (k, &j) in line.others.iter().enumerate() {
        e[j] = line.direction[k];
    }
    let slopes = Vector4::from_fn(|i, _| ends[i].1[1]);
    let mut tangent = problem.null * slopes.dot(&e) - e * slopes.dot(&problem.null);
    let size = tangent.norm();
    if !(size > 0.0 && size.is_finite()) {
        return false;
    }
    tangent /= size;
    // Into the box: H_j grows from a lower face, falls from an upper one. A curve
    // (nearly) tangent to the face gives no sign to trust.
    let inward = if upper { -tangent[cable] } else { tangent[cable] };
    if inward.abs() <= 1e-9 {
        return false;
    }
    if inward < 0.0 {
        tangent = -tangent;
    }
    let mean = ends.iter().map(|(t, _)| t[0]).sum::<f64>() / 4.0;
    let slope: f64 = (0..4)
        .map(|i| 0.5 * (ends[i].0[0] - mean) * ends[i].0[1] * tangent[i])
        .sum();
    slope >= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::Spiral;
    use crate::{tension_distribution, CableModel, Robot};

    fn limits(problem: &Problem) -> Limits {
        Limits {
            material: problem.material,
            tension_min: problem.tension_min,
            tension_max: problem.tension_max,
            sag_ratio_max: problem.sag_ratio_max,
        }
    }

    /// On the paper's spiral, wherever the full search puts the optimum on one
    /// cable's sag limit, the active face from the previous sample's optimum finds
    /// that optimum, and no other face of the box is certified.
    #[test]
    fn the_active_face_gives_the_full_search_optimum_and_no_other_face_does() {
        let robot = Robot::default();
        let spiral = Spiral::default();
        let mut previous = None;
        let mut checked = 0;
        for k in 0..200 {
            let pose = spiral.pose(k as f64 * 0.05);
            let full = tension_distribution(&robot, CableModel::Catenary, &pose, None).unwrap();
            let problem = Problem::new(&robot, &pose).unwrap();
            let limits = limits(&problem);
            let active = full
                .cables
                .iter()
                .position(|c| (c.sag_ratio / problem.sag_ratio_max - 1.0).abs() <= 1e-9);
            if let (Some(active), Some(start)) = (active, previous) {
                for cable in 0..4 {
                    for upper in [false, true] {
                        let found = active_face_optimum(&problem, &limits, cable, upper, &start, 1e-9);
                        if (cable, upper) == (active, false) {
                            let (h, _) = found.expect("the active face is certified");
                            for (a, b) in h.iter().zip(full.horizontal_forces()) {
                                assert!((a - b).abs() <= 1e-9 * b, "sample {k}: {a} vs {b}");
                            }
                            checked += 1;
                        } else {
                            assert!(found.is_none(), "sample {k}: face {cable} upper={upper} certified");
                        }
                    }
                }
            }
            previous = Some(Vector4::from(full.horizontal_forces()));
        }
        assert!(checked > 50, "only {checked} samples with an active sag limit");
    }

    #[test]
    fn bound_check_names_the_one_broken_face() {
        let span = crate::cable::CableSpan {
            horizontal: 50.0,
            vertical: 10.0,
            direction: [1.0, 0.0],
        };
        let cable = |h: f64| CableState::catenary(&span, 1.8, h);
        let limits = Limits {
            material: crate::elastic::CableMaterial {
                weight: 1.8,
                stiffness: None,
            },
            tension_min: 10.0,
            tension_max: 1000.0,
            sag_ratio_max: 0.1,
        };
        let taut = [1.0; 4];
        let good = [cable(300.0); 4];
        assert!(matches!(BoundCheck::of(&limits, &good, &taut, 1e-9), BoundCheck::Kept));
        let mut sagging = good;
        sagging[2] = cable(50.0);
        assert!(matches!(
            BoundCheck::of(&limits, &sagging, &taut, 1e-9),
            BoundCheck::One { cable: 2, upper: false }
        ));
        let mut pulling = good;
        pulling[1] = cable(5000.0);
        assert!(matches!(
            BoundCheck::of(&limits, &pulling, &taut, 1e-9),
            BoundCheck::One { cable: 1, upper: true }
        ));
        let mut slack = [1.0; 4];
        slack[3] = -1.0;
        assert!(matches!(
            BoundCheck::of(&limits, &good, &slack, 1e-9),
            BoundCheck::One { cable: 3, upper: false }
        ));
        pulling[2] = cable(50.0);
        assert!(matches!(
            BoundCheck::of(&limits, &pulling, &taut, 1e-9),
            BoundCheck::Several
        ));
    }
}
