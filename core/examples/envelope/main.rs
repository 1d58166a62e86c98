//! The envelope of every feasible tension distribution along the paper's spiral
//! (docs/SPEC.md 8.7): `cargo run --release -p cablestab --example envelope [samples]`.
//!
//! At each of `samples` times (default 1001 over 0..10 s) the one-parameter family
//! of equilibria of the 4 catenaries (`tension::family`) is traced along lambda and its
//! feasible part found (`trace`: every T in [T_min, T_max], every sag ratio at most
//! r_max, the ends bracketed and bisected). Printed, for the paper's robot:
//! the largest tension of any feasible distribution (at P and at the pulley), the
//! largest smallest tension over the family minimised over the trajectory; the same
//! with the cable weight counted twice (Eq. 5 read literally, docs/SPEC.md 8.4:
//! `sum_i V_P,i = F_z + w sum_i L_i`); and with the cable weight 0.188 g^2 N/m, where
//! the spiral stops being feasible. Every traced point's equilibrium residual is
//! checked (the worst is printed), and the core's min-variance solution at each
//! sample is checked to lie inside the traced interval.

mod trace;

use cablestab::pose::cable_spans;
use cablestab::tension::EquilibriumFamily;
use cablestab::trajectory::{sample_times, Spiral};
use cablestab::{tension_distribution, CableModel, PoseInput, Robot, SolveError, TensionDistribution};
use trace::{trace, Curve, Trace, TraceError, Violation};

/// The family as the core solves it: the cable weight counted once (docs/SPEC.md 3).
struct Once {
    family: EquilibriumFamily,
    bounds: [f64; 3],
}

impl Curve for Once {
    fn at(&self, lambda: f64, start: &[f64; 4]) -> Result<TensionDistribution, SolveError> {
        self.family.at(lambda, start)
    }
    fn bounds(&self) -> [f64; 3] {
        self.bounds
    }
}

/// Eq. 5 read literally: the cables' weight `w sum L_i` added to the load the slopes
/// at P must carry. For each lambda, the fixed point `Delta = w sum L_i(H)` of the
/// family under the load `F + Delta e_z`, iterated until Delta changes by at most
/// 1e-13 of itself (L moves by millimetres when H moves, so it converges in a few
/// iterations); the residual reported is of the literal equations.
struct Twice {
    robot: Robot,
    pose: PoseInput,
    bounds: [f64; 3],
}

impl Curve for Twice {
    fn at(&self, lambda: f64, start: &[f64; 4]) -> Result<TensionDistribution, SolveError> {
        let weight = self.robot.cable_weight_per_length();
        let spans = cable_spans(&self.robot, self.pose.position)?;
        let mut extra = weight * spans.iter().map(|s| s.chord_length()).sum::<f64>();
        let mut start = *start;
        for _ in 0..50 {
            let pose = PoseInput {
                external_force: [0.0, 0.0, -extra],
                ..self.pose
            };
            let mut d = EquilibriumFamily::new(&self.robot, CableModel::Catenary, &pose)?.at(lambda, &start)?;
            let next = weight * d.cables.iter().map(|c| c.length).sum::<f64>();
            if (next - extra).abs() <= 1e-13 * next {
                let force = self.pose.required_force(&self.robot);
                let net = (0..4).fold([0.0; 3], |n, i| {
                    let c = &d.cables[i];
                    [
                        n[0] + c.horizontal_force * spans[i].direction[0],
                        n[1] + c.horizontal_force * spans[i].direction[1],
                        n[2] + c.vertical_force_effector,
                    ]
                });
                let off = [net[0] - force[0], net[1] - force[1], net[2] - force[2] - next];
                let scale = (force[0].powi(2) + force[1].powi(2) + force[2].powi(2)).sqrt();
                d.residual = (off[0].powi(2) + off[1].powi(2) + off[2].powi(2)).sqrt() / scale;
                return Ok(d);
            }
            extra = next;
            start = d.horizontal_forces();
        }
        Err(SolveError::NotConverged {
            method: "cable weight in the load (fixed point)",
            iterations: 50,
            residual: f64::INFINITY,
        })
    }
    fn bounds(&self) -> [f64; 3] {
        self.bounds
    }
}

#[derive(Clone, Copy)]
enum Reading {
    Once,
    Twice,
}

fn bounds_of(robot: &Robot) -> [f64; 3] {
    let s = robot.spec();
    [s.tension_min, s.tension_max, s.sag_ratio_max]
}

fn curve(robot: &Robot, reading: Reading, pose: &PoseInput) -> Box<dyn Curve> {
    let bounds = bounds_of(robot);
    match reading {
        Reading::Once => Box::new(Once {
            family: EquilibriumFamily::new(robot, CableModel::Catenary, pose).expect("a valid pose"),
            bounds,
        }),
        Reading::Twice => Box::new(Twice {
            robot: robot.clone(),
            pose: *pose,
            bounds,
        }),
    }
}

impl Curve for Box<dyn Curve> {
    fn at(&self, lambda: f64, start: &[f64; 4]) -> Result<TensionDistribution, SolveError> {
        (**self).at(lambda, start)
    }
    fn bounds(&self) -> [f64; 3] {
        (**self).bounds()
    }
}

/// The trace at one pose, started from `seed` (a point of a nearby pose's curve)
/// or else from the straight optimum.
fn trace_pose(
    robot: &Robot,
    reading: Reading,
    pose: &PoseInput,
    seed: Option<&TensionDistribution>,
) -> Result<Trace, TraceError> {
    let curve = curve(robot, reading, pose);
    let start = seed
        .and_then(|s| curve.at(s.lambda, &s.horizontal_forces()).ok())
        .or_else(|| {
            let s = tension_distribution(robot, CableModel::Straight, pose, None).ok()?;
            curve.at(s.lambda, &s.horizontal_forces()).ok()
        })
        .ok_or(TraceError::Stalled(SolveError::NotConverged {
            method: "first point of the family (from the nearby pose and the straight optimum)",
            iterations: 0,
            residual: f64::INFINITY,
        }))?;
    trace(&curve, &start)
}

#[derive(Default)]
struct Summary {
    largest: Option<(f64, f64, f64)>,
    bound_smallest: Option<(f64, f64)>,
    worst_residual: f64,
    infeasible: Vec<f64>,
    /// The bounds that stop the trace at the first infeasible sample.
    stops: Vec<Violation>,
    arcs_over_one: usize,
    core_outside: usize,
    /// The last feasible sample before the first infeasible one, with its middle point.
    before_infeasible: Option<(f64, TensionDistribution)>,
    /// Whether a feasible sample follows an infeasible one.
    feasible_again: bool,
}

fn walk_spiral(robot: &Robot, reading: Reading, times: &[f64]) -> Summary {
    let spiral = Spiral::default();
    let mut summary = Summary::default();
    let mut seed: Option<TensionDistribution> = None;
    let mut previous = 0.0;
    for &t in times {
        let pose = spiral.pose(t);
        let trace = match trace_pose(robot, reading, &pose, seed.as_ref()) {
            Ok(trace) => trace,
            Err(e) => panic!("t = {t} s: the trace failed: {e}"),
        };
        summary.worst_residual = summary.worst_residual.max(trace.worst_residual);
        assert!(
            trace.worst_residual <= cablestab::tension::RESIDUAL_TOLERANCE,
            "t = {t}: residual"
        );
        if trace.feasible.is_empty() {
            if let Reading::Once = reading {
                summary.core_outside += usize::from(!core_inside(robot, &pose, &trace));
            }
            if summary.infeasible.is_empty() {
                summary.before_infeasible = seed.clone().map(|s| (previous, s));
                for v in trace.stops.iter().flatten() {
                    if !summary.stops.contains(v) {
                        summary.stops.push(*v);
                    }
                }
            }
            summary.infeasible.push(t);
            continue;
        }
        summary.arcs_over_one += usize::from(trace.arcs > 1);
        let ([t_p, t_b], _) = trace.largest().expect("feasible points");
        if summary.largest.is_none_or(|(_, b, _)| t_b > b) {
            summary.largest = Some((t_p, t_b, t));
        }
        let curve = curve(robot, reading, &pose);
        let (smallest, _) = trace
            .best_smallest(&curve)
            .unwrap_or_else(|e| panic!("t = {t} s: {e}"))
            .expect("feasible points");
        if summary.bound_smallest.is_none_or(|(s, _)| smallest < s) {
            summary.bound_smallest = Some((smallest, t));
        }
        if let Reading::Once = reading {
            summary.core_outside += usize::from(!core_inside(robot, &pose, &trace));
        }
        summary.feasible_again |= !summary.infeasible.is_empty();
        seed = Some(trace.feasible[trace.feasible.len() / 2].clone());
        previous = t;
    }
    summary
}

/// True when the core's min-variance distribution lies in the traced interval
/// and keeps within its extremes, or both find the pose infeasible.
fn core_inside(robot: &Robot, pose: &PoseInput, trace: &Trace) -> bool {
    let optimum = match tension_distribution(robot, CableModel::Catenary, pose, None) {
        Ok(optimum) => optimum,
        Err(SolveError::Infeasible(_)) => return trace.feasible.is_empty(),
        Err(_) => return false,
    };
    if trace.feasible.is_empty() {
        return false;
    }
    let (first, last) = (&trace.feasible[0], &trace.feasible[trace.feasible.len() - 1]);
    let slack = 1e-9 * first.horizontal_forces().iter().fold(0.0_f64, |m, h| m.max(*h));
    let ([_, t_b], _) = trace.largest().expect("feasible points");
    let largest = optimum.cables.iter().fold(0.0_f64, |m, c| m.max(c.tension_pulley));
    optimum.lambda >= first.lambda - slack && optimum.lambda <= last.lambda + slack && largest <= t_b * (1.0 + 1e-9)
}

/// The time in `(before, after)` where the trace stops finding feasible points,
/// bisected to 1e-9 s from the last feasible sample's point.
fn feasibility_end(robot: &Robot, reading: Reading, before: f64, after: f64, seed: TensionDistribution) -> f64 {
    let spiral = Spiral::default();
    let (mut good, mut bad, mut seed) = (before, after, seed);
    while bad - good > 1e-9 {
        let t = 0.5 * (good + bad);
        let trace = trace_pose(robot, reading, &spiral.pose(t), Some(&seed)).expect("a trace");
        if trace.feasible.is_empty() {
            bad = t;
        } else {
            good = t;
            seed = trace.feasible[trace.feasible.len() / 2].clone();
        }
    }
    good
}

fn report(name: &str, robot: &Robot, reading: Reading, times: &[f64]) {
    let s = walk_spiral(robot, reading, times);
    println!("{name}:");
    if let Some((t_p, t_b, t)) = s.largest {
        println!(
            "  largest tension of any feasible distribution: {t_b:.1} N at the pulley ({t_p:.1} N at P), t = {t:.2} s"
        );
    }
    if let Some((smallest, t)) = s.bound_smallest {
        println!("  bound on the smallest tension (max over the family, min over t): {smallest:.1} N, t = {t:.2} s");
    }
    println!(
        "  feasible samples: {} of {}; samples with more than one feasible arc: {}",
        times.len() - s.infeasible.len(),
        times.len(),
        s.arcs_over_one
    );
    if let Reading::Once = reading {
        println!(
            "  samples where the min-variance solution is outside the traced interval (or only one is feasible): {}",
            s.core_outside
        );
    }
    if let (Some(&first), Some((last, seed))) = (s.infeasible.first(), s.before_infeasible.clone()) {
        let later_feasible = s.feasible_again;
        let end = feasibility_end(robot, reading, last, first, seed);
        let mut binding: Vec<String> = s
            .stops
            .iter()
            .map(|v| format!("{} on cable {}", v.what, v.cable + 1))
            .collect();
        binding.sort();
        println!(
            "  infeasible from t = {end:.4} s on{} (binding at the first infeasible sample: {})",
            if later_feasible {
                ", with feasible samples later"
            } else {
                ""
            },
            binding.join(", ")
        );
    }
    println!(
        "  worst equilibrium residual of a traced point: {:.1e}",
        s.worst_residual
    );
}

fn main() {
    let samples: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1001);
    let times = sample_times(10.0, samples).expect("at least 2 samples");
    let paper = Robot::default();
    println!(
        "the paper's spiral, {samples} samples over 0..10 s, r_max = {}",
        paper.spec().sag_ratio_max
    );
    report(
        "cable weight counted once (docs/SPEC.md 3)",
        &paper,
        Reading::Once,
        &times,
    );
    report(
        "cable weight counted twice (Eq. 5 read literally, docs/SPEC.md 8.4)",
        &paper,
        Reading::Twice,
        &times,
    );
    let mut heavy = paper.spec().clone();
    heavy.cable_density *= heavy.gravity;
    let heavy = Robot::new(heavy).expect("a valid robot");
    report(
        "cable weight 0.188 g^2 N/m, counted once",
        &heavy,
        Reading::Once,
        &times,
    );
}
