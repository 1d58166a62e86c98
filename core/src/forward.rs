//! Forward statics, the direct geometrico-static problem (docs/SPEC.md section 12.3):
//! given the four unstrained lengths and the load, where the end-effector rests and
//! what the cables pull.
//!
//! - Catenary cables (elastic or not) always pull: Newton on P for
//!   `sum_i f_i(P) = F`, each `f_i = (H_i u_i, V_P,i)` from Irvine's equations for its
//!   length (warm-started from the previous iterate), the Jacobian `-K(P)` of
//!   [`crate::stiffness`], steps halved until the force misfit falls. If Newton fails, a
//!   continuation from a known pose: the lengths move from those of a solved pose to
//!   the target in steps, each solved by Newton from the last.
//! - Straight elastic cables pull `T = EA (|B - P| - L0) / L0` when stretched and go
//!   slack (T = 0) otherwise; Newton as above on the taut ones.
//! - Straight inextensible cables: P minimises the load's potential `F . P` over the
//!   intersection of the balls `|P - B_i| <= L0_i` (convex), so P is the best feasible
//!   point among the minimisers with one, two or three cables taut.

use nalgebra::{Matrix2, Matrix2x3, Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::cable::{CableModel, CableSpan};
use crate::elastic::{irvine_spans, length_guess, solve_for_length, spans_and_jacobian, CableMaterial, ElasticError};
use crate::error::{finite3, positive, InputError};
use crate::pose::{cable_spans, PoseInput};
use crate::robot::{at_most, at_most_axis, Robot, MAX_COORDINATE, MAX_FORCE};
use crate::stiffness::{straight_chord_stiffness, Stiffness};
use crate::tension::{tension_distribution, RESIDUAL_TOLERANCE};
use crate::winch::cable_states;

const MAX_ITERATIONS: u32 = 100;
/// Position step (relative to the robot size) at which Newton stops.
const STEP_TOLERANCE: f64 = 1e-12;
/// Relative force misfit at which Newton stops (round-off of the cable forces).
const FORCE_ROUND_OFF: f64 = 1e-13;
/// A straight inextensible cable is taut when `|B - P| >= L0 (1 - TAUT)`.
const TAUT: f64 = 1e-9;
/// Shortest accepted length, relative to the robot size (docs/SPEC.md section 10.4):
/// the least horizontal span of a cable (`pose::cable_spans`), below which P cannot be
/// told apart from its pulley.
pub const MIN_LENGTH_RATIO: f64 = 1e-9;

/// What forward statics is given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForwardInput {
    /// Unstrained lengths L0_1..L0_4, m.
    pub lengths: [f64; 4],
    /// External force f_e on the end-effector, N.
    pub external_force: [f64; 3],
    /// Where Newton starts; `None` for below the centre of the pulleys.
    pub guess: Option<[f64; 3]>,
}

/// One cable at the equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForwardCable {
    /// False when the cable is slack (straight cables only): it pulls nothing.
    pub taut: bool,
    /// Horizontal force H, N.
    pub horizontal_force: f64,
    /// Vertical force on P, `V_P`, N.
    pub vertical_force_effector: f64,
    /// Tension at the end-effector T_P, N.
    pub tension_effector: f64,
    /// Tension at the pulley T_B, N.
    pub tension_pulley: f64,
    /// Stretch `L - L0`, m.
    pub stretch: f64,
}

/// The static equilibrium for given lengths.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForwardSolution {
    /// The cable model.
    pub model: CableModel,
    /// The end-effector position P, m.
    pub position: [f64; 3],
    /// The four cables.
    pub cables: [ForwardCable; 4],
    /// The stiffness at P with the winches locked; `None` for straight inextensible
    /// cables, which hold P rigidly.
    pub stiffness: Option<Stiffness>,
    /// False when K is not positive definite: an unstable equilibrium.
    pub stable: bool,
    /// Newton iterations spent (all continuation steps included).
    pub iterations: u32,
    /// True when Newton from the start failed and a continuation found P.
    pub continued: bool,
    /// Relative force misfit `|sum_i f_i - F| / |F|`.
    pub residual: f64,
}

impl ForwardSolution {
    /// The cables that are slack (0-based).
    pub fn slack(&self) -> Vec<usize> {
        (0..4).filter(|&i| !self.cables[i].taut).collect()
    }
}

/// Why forward statics has no answer.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ForwardError {
    /// The input is unusable.
    #[error(transparent)]
    Input(#[from] InputError),
    /// Neither Newton nor the continuation converged.
    #[error("forward statics did not converge ({0})")]
    NotConverged(String),
    /// The lengths admit no equilibrium (for example no cable can hold the load).
    #[error("no static equilibrium: {0}")]
    NoEquilibrium(String),
}

/// The static pose of the end-effector for the unstrained lengths and load of `input`
/// (docs/SPEC.md section 12.3).
pub fn forward_statics(
    robot: &Robot,
    model: CableModel,
    input: &ForwardInput,
) -> Result<ForwardSolution, ForwardError> {
    check_input(robot, input)?;
    let load = Vector3::from(
        PoseInput {
            external_force: input.external_force,
            ..PoseInput::default()
        }
        .required_force(robot),
    );
    if load.norm() == 0.0 {
        return Err(ForwardError::NoEquilibrium(
            "the load is zero: every pose with slack cables is an equilibrium".into(),
        ));
    }
    checked(solve(robot, model, input, load)?)
}

/// Refuses lengths outside `[MIN_LENGTH_RATIO size, MAX_COORDINATE]`, forces beyond
/// [`MAX_FORCE`] and a guess beyond [`MAX_COORDINATE`] (docs/SPEC.md section 10.4).
/// Lengths are numbered from 0, as in every field path.
fn check_input(robot: &Robot, input: &ForwardInput) -> Result<(), InputError> {
    let shortest = MIN_LENGTH_RATIO * robot.size();
    for (i, &l) in input.lengths.iter().enumerate() {
        let field = format!("forward.lengths[{i}]");
        positive(&field, l)?;
        at_most(&field, l, MAX_COORDINATE, "m")?;
        if l < shortest {
            return Err(InputError::invalid(
                field,
                format!(
                    "must be at least {MIN_LENGTH_RATIO:e} of the robot size ({shortest:e} m), got {l:e} m \
                     (docs/SPEC.md section 10.4)"
                ),
            ));
        }
    }
    finite3("forward.external_force", input.external_force)?;
    for (axis, f) in ["x", "y", "z"].iter().zip(input.external_force) {
        at_most_axis("forward.external_force", axis, f.abs(), MAX_FORCE, "N in magnitude")?;
    }
    if let Some(g) = input.guess {
        finite3("forward.guess", g)?;
        for (axis, x) in ["x", "y", "z"].iter().zip(g) {
            at_most_axis("forward.guess", axis, x.abs(), MAX_COORDINATE, "m in magnitude")?;
        }
    }
    Ok(())
}

/// Every returned equilibrium is checked as the inverse's distributions are
/// (docs/SPEC.md section 10.2): finite, and `|sum_i f_i - F| / |F| <= 1e-9`.
fn checked(solution: ForwardSolution) -> Result<ForwardSolution, ForwardError> {
    let c = &solution.cables;
    let finite = solution.position.iter().all(|x| x.is_finite())
        && c.iter().all(|c| {
            [
                c.horizontal_force,
                c.vertical_force_effector,
                c.tension_effector,
                c.tension_pulley,
                c.stretch,
            ]
            .iter()
            .all(|x| x.is_finite())
        })
        && solution.stiffness.as_ref().is_none_or(|k| {
            let frequencies = k.frequencies.unwrap_or_default();
            k.matrix
                .iter()
                .flatten()
                .chain(&k.eigenvalues)
                .chain(&frequencies)
                .all(|x| x.is_finite())
        });
    if finite && solution.residual <= RESIDUAL_TOLERANCE {
        return Ok(solution);
    }
    Err(ForwardError::NotConverged(if finite {
        format!(
            "the equilibrium found misses the load by {:.3e} of it (at most {RESIDUAL_TOLERANCE:e} is accepted)",
            solution.residual
        )
    } else {
        "the equilibrium found holds a number that is not finite".into()
    }))
}

/// Forward statics on input already checked, the load `load` non-zero.
fn solve(
    robot: &Robot,
    model: CableModel,
    input: &ForwardInput,
    load: Vector3<f64>,
) -> Result<ForwardSolution, ForwardError> {
    let material = robot.cable_material(model);
    if model == CableModel::Straight && material.stiffness.is_none() {
        return rigid::solve(robot, &input.lengths, load);
    }
    let problem = Elastic {
        robot,
        model,
        material,
        lengths: input.lengths,
        load,
    };
    let Some(start) = input.guess.or_else(|| problem.start()) else {
        return Err(ForwardError::NoEquilibrium(match problem.material.stiffness {
            None => "no point is within reach of all four cables".into(),
            Some(_) => "no point is within reach of all four cables stretched by up to 128 T_max / EA".into(),
        }));
    };
    match problem.newton(start, None) {
        Ok((state, iterations)) => problem.solution(state, iterations, false),
        Err(first) => problem.continuation(start).map_err(|e| match e {
            ForwardError::NotConverged(why) => ForwardError::NotConverged(format!("{first}; then {why}")),
            other => other,
        }),
    }
}

/// The forward problem with cables that stretch or sag.
struct Elastic<'a> {
    robot: &'a Robot,
    model: CableModel,
    material: CableMaterial,
    lengths: [f64; 4],
    load: Vector3<f64>,
}

/// `(H, V_P)` of each cable; `None` for a slack straight cable.
type CableForces = [Option<Vector2<f64>>; 4];

/// An iterate of Newton: the position and, for catenaries, each cable's `(H, V_P)`,
/// with everything the step needs.
#[derive(Clone)]
struct Iterate {
    position: Vector3<f64>,
    /// `(H, V_P)` of each cable; `None` for a slack straight cable.
    forces: CableForces,
    /// Net cable force minus the load, N.
    misfit: Vector3<f64>,
    /// `K = -dF/dP` with the cable forces following P.
    stiffness: Matrix3<f64>,
    /// Catenaries: Irvine's spans minus the geometric spans, `r_i`, m.
    gaps: [Vector2<f64>; 4],
    /// Catenaries: the inverse flexibilities `F_i^-1`.
    inverse_flexibility: [Matrix2<f64>; 4],
    /// Catenaries: `sum_i E_i F_i^-1 r_i`, N.
    correction: Vector3<f64>,
    /// Horizontal directions `u_i`.
    directions: [[f64; 2]; 4],
}

impl Iterate {
    /// The merit that line searches reduce: relative force misfit plus span gaps.
    fn merit(&self, load: f64, size: f64) -> f64 {
        self.misfit.norm() / load + self.gaps.iter().map(|g| g.norm()).sum::<f64>() / size
    }
}

/// `E_i^T`: the span changes `(dl, dc) = -E_i^T dP` of a cable with direction u.
fn plane(direction: [f64; 2]) -> Matrix2x3<f64> {
    Matrix2x3::new(direction[0], direction[1], 0.0, 0.0, 0.0, 1.0)
}

impl Elastic<'_> {
    /// Where straight inextensible cables of slightly changed lengths would hold P
    /// (see [`rigid`]): for inextensible catenaries, which must sag, shorter by 1e-3,
    /// 5e-4, ... of their length, or not at all, whichever first leaves the four spheres
    /// a common point; for elastic cables stretched by `T_max / EA` times 1, 2, 4, ...
    /// `None` when no point is within reach of all four.
    fn start(&self) -> Option<[f64; 3]> {
        let pulleys = std::array::from_fn(|i| Vector3::from(self.robot.pulley(i)));
        let at = |factor: f64| rigid::lowest_point(&pulleys, &self.lengths.map(|l| l * factor), &self.load);
        match self.material.stiffness {
            None => (0..12)
                .find_map(|k| at(1.0 - 1e-3 / f64::from(1 << k)))
                .or_else(|| at(1.0)),
            Some(ea) => {
                let strain = self.robot.spec().tension_max / ea;
                (0..8).find_map(|k| at(1.0 + strain * f64::from(1 << k)))
            }
        }
        .map(Into::into)
    }

    /// The iterate at `position` with cable forces `forces` (catenaries; ignored for
    /// straight cables, whose forces follow from P).
    fn evaluate(
        &self,
        position: Vector3<f64>,
        lengths: &[f64; 4],
        forces: &CableForces,
    ) -> Result<Iterate, ForwardError> {
        let mut it = Iterate {
            position,
            forces: [None; 4],
            misfit: -self.load,
            stiffness: Matrix3::zeros(),
            gaps: [Vector2::zeros(); 4],
            inverse_flexibility: [Matrix2::zeros(); 4],
            correction: Vector3::zeros(),
            directions: [[1.0, 0.0]; 4],
        };
        match self.model {
            CableModel::Catenary => self.add_catenaries(&mut it, lengths, forces)?,
            CableModel::Straight => self.add_straight_cables(&mut it, lengths),
        }
        Ok(it)
    }

    /// Adds the catenaries at `it.position` with forces `forces`: misfit, stiffness,
    /// span gaps and the Newton correction.
    fn add_catenaries(&self, it: &mut Iterate, lengths: &[f64; 4], forces: &CableForces) -> Result<(), ForwardError> {
        let spans = cable_spans(self.robot, it.position.into())?;
        for (i, span) in spans.iter().enumerate() {
            let e = plane(span.direction);
            let hv = forces[i].ok_or_else(|| ForwardError::NotConverged("a cable has no force".into()))?;
            let (irvine, flexibility) = spans_and_jacobian(&self.material, [hv[0], hv[1], lengths[i]], [0, 1]);
            let inverse = flexibility
                .try_inverse()
                .ok_or_else(|| ForwardError::NotConverged(format!("cable {}: singular flexibility", i + 1)))?;
            let gap = irvine - Vector2::new(span.horizontal, span.vertical);
            it.stiffness += e.transpose() * inverse * e + lateral(span, hv[0]);
            it.correction += e.transpose() * (inverse * gap);
            it.misfit += e.transpose() * hv;
            it.gaps[i] = gap;
            it.inverse_flexibility[i] = inverse;
            it.forces[i] = Some(hv);
            it.directions[i] = span.direction;
        }
        Ok(())
    }

    /// Adds the straight elastic cables at `it.position`: `T = EA (|B - P| - L0) / L0`
    /// when stretched, slack otherwise. From the 3D chords, so that P may be right
    /// below a pulley (hanging from it).
    fn add_straight_cables(&self, it: &mut Iterate, lengths: &[f64; 4]) {
        let ea = self.material.stiffness.unwrap_or(f64::INFINITY);
        for (i, &length) in lengths.iter().enumerate() {
            let chord = Vector3::from(self.robot.pulley(i)) - it.position;
            let distance = chord.norm();
            if distance <= length {
                continue;
            }
            let tension = ea * (distance - length) / length;
            let unit = chord / distance;
            it.misfit += unit * tension;
            it.stiffness += straight_chord_stiffness(&chord, tension, length, ea);
            it.forces[i] = Some(Vector2::new(tension * unit.xy().norm(), tension * unit[2]));
        }
    }

    /// Starting cable forces at `position`: each catenary solved for its length there,
    /// or the estimate of [`length_guess`] when it cannot be (an inextensible cable
    /// shorter than its chord; Newton then moves P).
    fn initial_forces(&self, position: Vector3<f64>, lengths: &[f64; 4]) -> Result<CableForces, ForwardError> {
        let spans = cable_spans(self.robot, position.into())?;
        Ok(std::array::from_fn(|i| {
            let [h, v] = match solve_for_length(&self.material, &spans[i], lengths[i], None, i) {
                Ok((state, _)) => [state.horizontal_force, state.vertical_force_effector],
                Err(_) => {
                    let [h, v, _] = length_guess(&self.material, &spans[i], lengths[i]);
                    [h, v]
                }
            };
            Some(Vector2::new(h, v))
        }))
    }

    /// Newton on P for the target lengths from `start`.
    fn newton(&self, start: [f64; 3], warm: Option<&Iterate>) -> Result<(Iterate, u32), ForwardError> {
        self.newton_for(&self.lengths, Vector3::from(start), warm)
    }

    /// Newton on P and, for catenaries, every `(H_i, V_P,i)` at once: with the span
    /// gaps `r_i` and inverse flexibilities, `dP = K^-1 (R - sum_i E_i F_i^-1 r_i)`,
    /// `d(H, V)_i = F_i^-1 (-r_i - E_i^T dP)` (docs/SPEC.md section 12.3). Steps are
    /// cut to keep H_i > 0 and halved until the merit falls.
    fn newton_for(
        &self,
        lengths: &[f64; 4],
        start: Vector3<f64>,
        warm: Option<&Iterate>,
    ) -> Result<(Iterate, u32), ForwardError> {
        let size = self.robot.size();
        let scale = self.load.norm();
        let forces = match (self.model, warm) {
            (CableModel::Straight, _) => [None; 4],
            (_, Some(w)) => w.forces,
            (_, None) => self.initial_forces(start, lengths)?,
        };
        let mut current = self.evaluate(start, lengths, &forces)?;
        for iteration in 1..=MAX_ITERATIONS {
            let step = current
                .stiffness
                .lu()
                .solve(&(current.misfit - current.correction))
                .filter(|s| s.iter().all(|x| x.is_finite()))
                .ok_or_else(|| {
                    ForwardError::NotConverged(format!(
                        "the stiffness is singular at ({:.6}, {:.6}, {:.6}) m",
                        current.position[0], current.position[1], current.position[2]
                    ))
                })?;
            let force_steps: [Vector2<f64>; 4] = std::array::from_fn(|i| {
                current.inverse_flexibility[i] * (-current.gaps[i] - plane(current.directions[i]) * step)
            });
            let mut fraction = 1.0_f64;
            for (hv, dhv) in current.forces.iter().zip(&force_steps) {
                if let Some(hv) = hv {
                    if dhv[0] < -0.9 * hv[0] {
                        fraction = fraction.min(-0.9 * hv[0] / dhv[0]);
                    }
                }
            }
            let converged = fraction == 1.0
                && step.norm() <= STEP_TOLERANCE * size
                && current
                    .forces
                    .iter()
                    .zip(&force_steps)
                    .all(|(hv, d)| hv.is_none_or(|hv| d.amax() <= STEP_TOLERANCE * (hv[0].abs() + hv[1].abs())));
            let moved = |fraction: f64| {
                let forces = std::array::from_fn(|i| current.forces[i].map(|hv| hv + force_steps[i] * fraction));
                self.evaluate(current.position + step * fraction, lengths, &forces)
            };
            if converged {
                // The step is at round-off: too small to judge by the merit, and the
                // error left after it is far smaller still (quadratic convergence).
                return Ok((moved(1.0)?, iteration));
            }
            let before = current.merit(scale, size);
            let accepted = loop {
                if let Ok(next) = moved(fraction) {
                    if next.merit(scale, size) < before {
                        break Some(next);
                    }
                }
                fraction *= 0.5;
                if fraction < 1e-10 {
                    break None;
                }
            };
            current = accepted.ok_or_else(|| {
                ForwardError::NotConverged(format!(
                    "no step reduces the force misfit {:.3e} N",
                    current.misfit.norm()
                ))
            })?;
            // The misfit cannot fall below the stiffness times the round-off of P.
            let floor = (FORCE_ROUND_OFF * scale).max(4.0 * f64::EPSILON * size * current.stiffness.norm());
            let gaps_floor = 4.0 * f64::EPSILON * size;
            if current.misfit.norm() <= floor && current.gaps.iter().all(|g| g.norm() <= gaps_floor) {
                return Ok((current, iteration));
            }
        }
        Err(ForwardError::NotConverged(format!(
            "Newton on the pose did not converge in {MAX_ITERATIONS} iterations"
        )))
    }

    /// Continuation from a solved pose: the tension distribution at a known pose gives
    /// lengths with a known equilibrium; the lengths then move to the target in steps
    /// (cut when Newton fails), each solved from the last.
    fn continuation(&self, start: [f64; 3]) -> Result<ForwardSolution, ForwardError> {
        let (known, mut lengths_known, forces) = self.known_pose(start)?;
        let mut current = self.evaluate(known, &lengths_known, &forces)?;
        let mut iterations = 0;
        let (mut t, mut dt) = (0.0_f64, 0.25_f64);
        while t < 1.0 {
            let next_t = (t + dt).min(1.0);
            let s = (next_t - t) / (1.0 - t);
            let lengths: [f64; 4] =
                std::array::from_fn(|i| lengths_known[i] + s * (self.lengths[i] - lengths_known[i]));
            match self.newton_for(&lengths, current.position, Some(&current)) {
                Ok((next, spent)) => {
                    iterations += spent;
                    current = next;
                    lengths_known = lengths;
                    t = next_t;
                    dt *= 2.0;
                }
                Err(_) if dt > 1e-4 => dt *= 0.25,
                Err(e) => return Err(e),
            }
        }
        self.solution(current, iterations, true)
    }

    /// A pose with a feasible tension distribution near `start`: its position, winch
    /// lengths and cable forces.
    fn known_pose(&self, start: [f64; 3]) -> Result<(Vector3<f64>, [f64; 4], CableForces), ForwardError> {
        let [xc, yc] = self.robot.midline();
        let top = self.robot.lowest_pulley_height();
        let size = self.robot.size();
        let spec = self.robot.spec();
        let external_force = [
            -self.load[0],
            -self.load[1],
            spec.end_effector_mass * spec.gravity - self.load[2],
        ];
        for position in [start, [xc, yc, top - 0.25 * size], [xc, yc, top - 0.5 * size]] {
            let pose = PoseInput {
                position,
                external_force,
                ..PoseInput::default()
            };
            let Ok(d) = tension_distribution(self.robot, self.model, &pose, None) else {
                continue;
            };
            let Ok(spans) = cable_spans(self.robot, position) else {
                continue;
            };
            if let Ok(states) = cable_states(self.robot, &spans, &d) {
                let forces = states.map(|s| Some(Vector2::new(s.horizontal_force, s.vertical_force_effector)));
                return Ok((Vector3::from(position), states.map(|s| s.unstrained_length), forces));
            }
        }
        Err(ForwardError::NotConverged(
            "no known pose to continue from (no feasible distribution near the start)".into(),
        ))
    }

    /// The result at the converged iterate `state`; refused when a catenary's shape
    /// misses its span by more than [`RESIDUAL_TOLERANCE`] of the robot size.
    fn solution(&self, state: Iterate, iterations: u32, continued: bool) -> Result<ForwardSolution, ForwardError> {
        let size = self.robot.size();
        if let Some(i) =
            (0..4).find(|&i| state.gaps[i].norm().is_nan() || state.gaps[i].norm() > RESIDUAL_TOLERANCE * size)
        {
            return Err(ForwardError::NotConverged(format!(
                "cable {}: its shape misses its span by {:.3e} m",
                i + 1,
                state.gaps[i].norm()
            )));
        }
        let w = self.material.weight;
        let cables = std::array::from_fn(|i| match state.forces[i] {
            Some(hv) => {
                let (h, v) = (hv[0], hv[1]);
                let (vb, stretch) = match self.model {
                    CableModel::Catenary => (
                        v + w * self.lengths[i],
                        irvine_spans(&self.material, h, v, self.lengths[i]).stretch,
                    ),
                    CableModel::Straight => (v, h.hypot(v) * self.material.compliance() * self.lengths[i]),
                };
                ForwardCable {
                    taut: true,
                    horizontal_force: h,
                    vertical_force_effector: v,
                    tension_effector: h.hypot(v),
                    tension_pulley: h.hypot(vb),
                    stretch,
                }
            }
            None => ForwardCable {
                taut: false,
                horizontal_force: 0.0,
                vertical_force_effector: 0.0,
                tension_effector: 0.0,
                tension_pulley: 0.0,
                stretch: 0.0,
            },
        });
        let stiffness = Stiffness::new(state.stiffness, self.robot.spec().end_effector_mass);
        Ok(ForwardSolution {
            model: self.model,
            position: state.position.into(),
            cables,
            stable: stiffness.positive_definite(),
            stiffness: Some(stiffness),
            iterations,
            continued,
            residual: state.misfit.norm() / self.load.norm(),
        })
    }
}

/// The lateral stiffness `(H / l) (I - u u^T)_xy` of a cable.
fn lateral(span: &CableSpan, h: f64) -> Matrix3<f64> {
    let across = Vector3::new(-span.direction[1], span.direction[0], 0.0);
    across * across.transpose() * (h / span.horizontal)
}

mod rigid;

impl From<ElasticError> for ForwardError {
    fn from(error: ElasticError) -> Self {
        ForwardError::NotConverged(error.to_string())
    }
}
