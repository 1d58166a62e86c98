//! Exact sensitivity of the tension distribution to the pose (docs/SPEC.md section 3).
//!
//! The min-variance distribution `H*` solves a square system of four equations in the
//! four horizontal forces: equilibrium (three equations,
//! `sum_i H_i [u_i; tan(gamma_P,i)] = F`) and optimality on the one-parameter family
//! of equilibrium solutions, `psi = sum_i (T_P,i - mean T_P) dT_P,i/dH_i t_i = 0`,
//! where `t` is the null vector of the equilibrium Jacobian `J = [u_i; dV_P,i/dH_i]`
//! (its signed 3x3 minors): the gradient of the variance is orthogonal to the family.
//! When a bound is active at the optimum (`T_P,j = T_min`, `T_B,j = T_max` or
//! `d_j / l_j = r_max`), that bound replaces the optimality equation.
//!
//! The implicit-function theorem on `R(H, p) = 0`, with `p` the position, the
//! acceleration and the external force, gives `dH/dp = -(dR/dH)^-1 dR/dp`, one 4x4
//! solve; both Jacobians are exact (forward-mode dual numbers through the cable
//! formulas, nested once for the `d/dH` inside `psi`). The tensions then follow by
//! the chain rule, `dT/dp = dT/dH dH/dp + dT/dp|_H`, again exactly.
//!
//! At an active bound the result is the derivative of the active branch: it is the
//! one-sided derivative in every direction that keeps the bound active (all
//! directions, when the unconstrained optimum lies strictly beyond the bound). The
//! velocity does not enter the tensions (a point mass): their derivative in it is 0.

use nalgebra::{Matrix4, SMatrix, Vector4};
use num_dual::{Dual, Dual64, DualNum};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::cable::CableModel;
use crate::pose::PoseInput;
use crate::robot::Robot;
use crate::tension::{Constraint, TensionDistribution};

/// The pose quantities the tensions depend on, in the column order of a
/// [`TensionSensitivity`]: position x, y, z (m), acceleration x, y, z (m/s^2),
/// external force x, y, z (N).
pub const PARAMETERS: [&str; 9] = crate::pose_columns::names_without(crate::pose_columns::Inputs::VELOCITY);

/// A 4x9 Jacobian: one row per cable, one column per entry of [`PARAMETERS`].
pub type Jacobian = [[f64; 9]; 4];

/// The exact derivatives of a solved distribution with respect to the pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TensionSensitivity {
    /// `dT_P,i / dp_k`, tensions at the end-effector (N per unit of `p_k`).
    pub tension_effector: Jacobian,
    /// `dT_B,i / dp_k`, tensions at the pulleys.
    pub tension_pulley: Jacobian,
    /// `dH_i / dp_k`, horizontal forces.
    pub horizontal_force: Jacobian,
    /// The active bound that replaced optimality, if any (the derivative is then
    /// that of the active branch).
    pub active: Option<Constraint>,
}

/// Why no sensitivity could be formed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SensitivityError {
    /// The Jacobian of the optimality system is singular at this distribution (the
    /// optimum is not isolated, or two bounds are active at once).
    #[error("the tension distribution is not a regular point of its optimality system: {0}")]
    Singular(&'static str),
}

/// Relative closeness below which a bound counts as active.
const ACTIVE: f64 = 1e-9;

/// The exact Jacobian of `distribution` (the solution of `pose` for `robot` and
/// `model`) with respect to [`PARAMETERS`]; see the module documentation.
pub fn tension_sensitivity(
    robot: &Robot,
    model: CableModel,
    pose: &PoseInput,
    distribution: &TensionDistribution,
) -> Result<TensionSensitivity, SensitivityError> {
    let system = System {
        robot,
        model,
        pose,
        h: distribution.horizontal_forces(),
        active: active_bound(robot, model, distribution),
    };
    // dR/dH and dR/dp, column by column with one dual direction each.
    let mut dr_dh = Matrix4::zeros();
    for j in 0..4 {
        dr_dh.set_column(j, &system.residual_direction(unit4(j), [0.0; 9]));
    }
    let mut dr_dp = SMatrix::<f64, 4, 9>::zeros();
    for k in 0..9 {
        dr_dp.set_column(k, &system.residual_direction([0.0; 4], unit9(k)));
    }
    let lu = dr_dh.lu();
    let dh_dp = lu
        .solve(&(-dr_dp))
        .filter(|m| m.iter().all(|v| v.is_finite()))
        .ok_or(SensitivityError::Singular("dR/dH has no inverse"))?;
    let mut sensitivity = TensionSensitivity {
        tension_effector: [[0.0; 9]; 4],
        tension_pulley: [[0.0; 9]; 4],
        horizontal_force: [[0.0; 9]; 4],
        active: system.active,
    };
    for k in 0..9 {
        let dh: [f64; 4] = std::array::from_fn(|i| dh_dp[(i, k)]);
        let h = system.dual_forces(dh);
        let spans = system.dual_spans(unit9(k));
        for i in 0..4 {
            let ends = cable_ends(model, &spans[i], system.weight(), h[i]);
            sensitivity.tension_effector[i][k] = ends.tension_effector.eps;
            sensitivity.tension_pulley[i][k] = ends.tension_pulley.eps;
            sensitivity.horizontal_force[i][k] = dh[i];
        }
    }
    Ok(sensitivity)
}

fn unit4(j: usize) -> [f64; 4] {
    std::array::from_fn(|i| if i == j { 1.0 } else { 0.0 })
}

fn unit9(k: usize) -> [f64; 9] {
    std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 })
}

/// The bound active at the optimum, if any (the first one found).
fn active_bound(robot: &Robot, model: CableModel, distribution: &TensionDistribution) -> Option<Constraint> {
    let spec = robot.spec();
    let near = |value: f64, bound: f64| (value - bound).abs() <= ACTIVE * bound.abs().max(1.0);
    distribution.cables.iter().enumerate().find_map(|(cable, c)| {
        if near(c.tension_effector, spec.tension_min) {
            Some(Constraint::TensionMin { cable })
        } else if near(c.tension_pulley, spec.tension_max) {
            Some(Constraint::TensionMax { cable })
        } else if model == CableModel::Catenary && near(c.sag_ratio, spec.sag_ratio_max) {
            Some(Constraint::SagRatio { cable })
        } else {
            None
        }
    })
}

/// One cable's geometry as dual numbers: horizontal span, vertical span, direction.
#[derive(Clone, Copy)]
struct Span<D> {
    horizontal: D,
    vertical: D,
    direction: [D; 2],
}

/// The end forces of one cable.
struct Ends<D> {
    tension_effector: D,
    vertical_effector: D,
    tension_pulley: D,
}

/// `T_P`, `V_P` and `T_B` of docs/SPEC.md section 2 as functions of the span and of H, generic
/// so that every derivative is exact. Straight: `T = H sqrt(l^2 + c^2) / l` at both
/// ends, `V_P = H c / l`. Catenary: with `b = w l / (2H)`, `s = (c/l) b / sinh b`,
/// `T_P = H cosh(asinh s - b)`, `V_P = H sinh(asinh s - b)`, `T_B = H cosh(asinh s + b)`
/// (the formulas of [`crate::cable::CableState::catenary`], checked against it below).
fn cable_ends<D: DualNum<Primitive = f64> + Copy>(model: CableModel, span: &Span<D>, weight: f64, h: D) -> Ends<D> {
    let slope = span.vertical / span.horizontal;
    match model {
        CableModel::Straight => {
            let tension = h * (slope * slope + 1.0).sqrt();
            Ends {
                tension_effector: tension,
                vertical_effector: h * slope,
                tension_pulley: tension,
            }
        }
        CableModel::Catenary => {
            let b = span.horizontal * (0.5 * weight) / h;
            let asinh_s = (slope * b / b.sinh()).asinh();
            Ends {
                tension_effector: h * (asinh_s - b).cosh(),
                vertical_effector: h * (asinh_s - b).sinh(),
                tension_pulley: h * (asinh_s + b).cosh(),
            }
        }
    }
}

/// The catenary sag ratio `d / l`, `d = (H/w)[cosh alpha - sqrt(1 + k^2) - k(alpha - asinh k)]`,
/// `alpha = b + asinh s` (docs/SPEC.md section 2). Used only where the sag bound is active,
/// `d / l = r_max` (a sagging cable), where this direct form keeps its digits.
fn sag_ratio<D: DualNum<Primitive = f64> + Copy>(span: &Span<D>, weight: f64, h: D) -> D {
    let k = span.vertical / span.horizontal;
    let b = span.horizontal * (0.5 * weight) / h;
    let alpha = b + (k * b / b.sinh()).asinh();
    let bracket = alpha.cosh() - (k * k + 1.0).sqrt() - k * (alpha - k.asinh());
    h / weight * bracket / span.horizontal
}

/// The square system `R(H, p) = 0` at one distribution.
struct System<'a> {
    robot: &'a Robot,
    model: CableModel,
    pose: &'a PoseInput,
    h: [f64; 4],
    active: Option<Constraint>,
}

impl System<'_> {
    fn weight(&self) -> f64 {
        self.robot.cable_weight_per_length()
    }

    /// The horizontal forces as duals with derivative `dh`.
    fn dual_forces(&self, dh: [f64; 4]) -> [Dual64; 4] {
        std::array::from_fn(|i| Dual::new(self.h[i], dh[i]))
    }

    /// The spans with the position moving along the first three entries of `dp`.
    fn dual_spans(&self, dp: [f64; 9]) -> [Span<Dual64>; 4] {
        let position: [Dual64; 3] = std::array::from_fn(|a| Dual::new(self.pose.position[a], dp[a]));
        self.robot.spec().pulleys.map(|b| {
            let dx = -position[0] + b[0];
            let dy = -position[1] + b[1];
            let horizontal = (dx * dx + dy * dy).sqrt();
            Span {
                horizontal,
                vertical: -position[2] + b[2],
                direction: [dx / horizontal, dy / horizontal],
            }
        })
    }

    /// `dR` along `(dh, dp)`: the directional derivative of the residual.
    fn residual_direction(&self, dh: [f64; 4], dp: [f64; 9]) -> Vector4<f64> {
        let h = self.dual_forces(dh);
        let spans = self.dual_spans(dp);
        let spec = self.robot.spec();
        let mass = spec.end_effector_mass;
        // F = m_p (a + g e_z) - f_e (docs/SPEC.md section 3).
        let force: [Dual64; 3] = std::array::from_fn(|a| {
            let gravity = if a == 2 { spec.gravity } else { 0.0 };
            Dual::new(self.pose.acceleration[a] + gravity, dp[3 + a]) * mass
                - Dual::new(self.pose.external_force[a], dp[6 + a])
        });
        let weight = self.weight();
        let ends: [Ends<Dual64>; 4] = std::array::from_fn(|i| cable_ends(self.model, &spans[i], weight, h[i]));
        let mut r = [Dual64::from(0.0); 4];
        for i in 0..4 {
            r[0] += h[i] * spans[i].direction[0];
            r[1] += h[i] * spans[i].direction[1];
            r[2] += ends[i].vertical_effector;
        }
        for a in 0..3 {
            r[a] -= force[a];
        }
        r[3] = match self.active {
            Some(Constraint::TensionMin { cable }) => ends[cable].tension_effector - spec.tension_min,
            Some(Constraint::TensionMax { cable }) => ends[cable].tension_pulley - spec.tension_max,
            Some(Constraint::SagRatio { cable }) => sag_ratio(&spans[cable], weight, h[cable]) - spec.sag_ratio_max,
            Some(Constraint::Equilibrium) | None => self.optimality(&spans, &h),
        };
        Vector4::from(r.map(|d| d.eps))
    }

    /// `psi = sum_i (T_i - mean T) dT_i/dH_i t_i`, `t` the signed minors of
    /// `J = [u_i; dV_i/dH_i]`: zero where the variance is stationary on the family.
    fn optimality(&self, spans: &[Span<Dual64>; 4], h: &[Dual64; 4]) -> Dual64 {
        let weight = self.weight();
        // (T_i, dT_i/dH_i, dV_i/dH_i), the inner derivative in H_i nested in the outer
        // direction.
        let cable: [(Dual64, Dual64, Dual64); 4] = std::array::from_fn(|i| {
            let s = &spans[i];
            let lift = |d: Dual64| Dual::new(d, Dual64::from(0.0));
            let span = Span {
                horizontal: lift(s.horizontal),
                vertical: lift(s.vertical),
                direction: s.direction.map(lift),
            };
            let hi = Dual::new(h[i], Dual64::from(1.0));
            let ends = cable_ends(self.model, &span, weight, hi);
            (
                ends.tension_effector.re,
                ends.tension_effector.eps,
                ends.vertical_effector.eps,
            )
        });
        let mean = (cable[0].0 + cable[1].0 + cable[2].0 + cable[3].0) * 0.25;
        let column = |i: usize| [spans[i].direction[0], spans[i].direction[1], cable[i].2];
        let minor = |skip: usize| {
            let c: Vec<[Dual64; 3]> = (0..4).filter(|&i| i != skip).map(column).collect();
            c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) - c[1][0] * (c[0][1] * c[2][2] - c[0][2] * c[2][1])
                + c[2][0] * (c[0][1] * c[1][2] - c[0][2] * c[1][1])
        };
        let mut psi = Dual64::from(0.0);
        for (i, sign) in [1.0, -1.0, 1.0, -1.0].into_iter().enumerate() {
            psi += (cable[i].0 - mean) * cable[i].1 * minor(i) * sign;
        }
        psi
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cable::{CableSpan, CableState};
    use crate::robot::RobotSpec;
    use crate::tension::tension_distribution;

    fn paper_pose() -> PoseInput {
        let w = 0.2 * std::f64::consts::PI;
        PoseInput {
            position: [28.5, 20.0, 10.0],
            velocity: [0.0, 10.0 * w, 0.0],
            acceleration: [-10.0 * w * w, 0.0, -0.2],
            external_force: [3.0, -2.0, 5.0],
        }
    }

    fn perturbed(pose: &PoseInput, k: usize, step: f64) -> PoseInput {
        let mut p = *pose;
        match k {
            0..=2 => p.position[k] += step,
            3..=5 => p.acceleration[k - 3] += step,
            _ => p.external_force[k - 6] += step,
        }
        p
    }

    /// Central differences of the solver itself, each column with a step scaled to
    /// its parameter; compared entry by entry to relative 1e-6 of the column's scale.
    fn check_against_differences(robot: &Robot, model: CableModel, pose: &PoseInput) -> TensionSensitivity {
        let solved = tension_distribution(robot, model, pose, None).unwrap();
        let exact = tension_sensitivity(robot, model, pose, &solved).unwrap();
        for k in 0..9 {
            let step = [1e-4, 1e-4, 1e-4, 1e-5, 1e-5, 1e-5, 1e-3, 1e-3, 1e-3][k];
            let warm = solved.horizontal_forces();
            let plus = tension_distribution(robot, model, &perturbed(pose, k, step), Some(&warm)).unwrap();
            let minus = tension_distribution(robot, model, &perturbed(pose, k, -step), Some(&warm)).unwrap();
            for (name, of, jacobian) in [
                (
                    "T",
                    (|d: &TensionDistribution, i: usize| d.cables[i].tension_effector) as fn(&_, _) -> f64,
                    &exact.tension_effector,
                ),
                ("TB", |d, i| d.cables[i].tension_pulley, &exact.tension_pulley),
                ("H", |d, i| d.cables[i].horizontal_force, &exact.horizontal_force),
            ] {
                let scale = jacobian.iter().map(|row| row[k].abs()).fold(1e-3, f64::max);
                for (i, row) in jacobian.iter().enumerate() {
                    let difference = (of(&plus, i) - of(&minus, i)) / (2.0 * step);
                    let error = (difference - row[k]).abs() / scale;
                    assert!(
                        error < 1e-6,
                        "{model:?} d{name}{}/d{}: exact {} differences {difference} (error {error:e})",
                        i + 1,
                        PARAMETERS[k],
                        row[k]
                    );
                }
            }
        }
        exact
    }

    #[test]
    fn interior_optimum_matches_central_differences() {
        let robot = Robot::new(RobotSpec::default()).unwrap();
        for model in CableModel::ALL {
            let exact = check_against_differences(&robot, model, &paper_pose());
            assert_eq!(exact.active, None);
        }
    }

    #[test]
    fn active_lower_bound_is_the_derivative_of_the_active_branch() {
        // T_min a little above the interior optimum's smallest tension (cable 3: about
        // 270 N straight, 447 N catenary): that bound is active and stays so for small
        // perturbations in every direction.
        for (model, tension_min) in [(CableModel::Straight, 300.0), (CableModel::Catenary, 460.0)] {
            let robot = Robot::new(RobotSpec {
                tension_min,
                ..RobotSpec::default()
            })
            .unwrap();
            let exact = check_against_differences(&robot, model, &paper_pose());
            let Some(Constraint::TensionMin { cable }) = exact.active else {
                panic!("{model:?}: expected an active T_min, got {:?}", exact.active)
            };
            // The pinned tension does not move.
            assert!(
                exact.tension_effector[cable].iter().all(|d| d.abs() < 1e-9),
                "{:?}",
                exact.tension_effector[cable]
            );
        }
    }

    #[test]
    fn generic_ends_agree_with_the_cable_formulas() {
        let span = CableSpan::between([28.5, 20.0, 10.0], [100.0, 90.0, 23.0], 1e-9, 2).unwrap();
        let dual = Span {
            horizontal: span.horizontal,
            vertical: span.vertical,
            direction: span.direction,
        };
        for model in CableModel::ALL {
            for h in [50.0, 400.0, 5000.0] {
                let reference = CableState::of_model(model, &span, 0.188 * 9.8, h);
                let ends = cable_ends(model, &dual, 0.188 * 9.8, h);
                for (a, b) in [
                    (ends.tension_effector, reference.tension_effector),
                    (ends.vertical_effector, reference.vertical_force_effector),
                    (ends.tension_pulley, reference.tension_pulley),
                ] {
                    assert!(
                        (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                        "{model:?} H = {h}: {a} vs {b}"
                    );
                }
                if model == CableModel::Catenary && h < 100.0 {
                    let ratio = sag_ratio(&dual, 0.188 * 9.8, h);
                    assert!(
                        (ratio - reference.sag_ratio).abs() < 1e-10,
                        "{ratio} vs {}",
                        reference.sag_ratio
                    );
                }
            }
        }
    }
}

/// A pose report with the exact tension Jacobian of its distribution (`None` when P is
/// infeasible or the Jacobian cannot be formed): what `cablestab pose --json` and
/// Python's `pose(detail=True)` return, so both give the same data.
#[derive(Debug, Clone, Serialize)]
pub struct DetailedReport<'a> {
    /// The report.
    #[serde(flatten)]
    pub report: &'a crate::evaluation::PoseReport,
    /// dT_P, dT_B and dH with respect to x, y, z, ax, ay, az, fex, fey, fez.
    pub sensitivity: Option<TensionSensitivity>,
}

impl<'a> DetailedReport<'a> {
    /// The report of `pose` with the Jacobian of its distribution.
    pub fn new(robot: &Robot, model: CableModel, pose: &PoseInput, report: &'a crate::evaluation::PoseReport) -> Self {
        let sensitivity = report
            .distribution
            .as_ref()
            .and_then(|d| tension_sensitivity(robot, model, pose, d).ok());
        DetailedReport { report, sensitivity }
    }
}
