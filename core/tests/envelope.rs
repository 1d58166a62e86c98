//! Properties every envelope of the family of equilibria must have (the trace of
//! `examples/envelope`, docs/SPEC.md 8.7): the min-variance distribution is one of
//! the family's feasible points, so its largest tension lies between the least and
//! the greatest largest tension of the traced family and its smallest tension below
//! the family's best; loosening r_max or T_max never shrinks the feasible interval
//! nor the envelope; the trace and the solver agree on which poses are feasible.

#[path = "../examples/envelope/trace.rs"]
mod trace;

use cablestab::tension::EquilibriumFamily;
use cablestab::trajectory::Spiral;
use cablestab::{tension_distribution, CableModel, PoseInput, Robot, SolveError, TensionDistribution};
use trace::{trace, Curve, Trace};

/// The times sampled along the paper's spiral, s: the start, near the envelope's
/// largest tension (0.55 s), and spread to the end.
const TIMES: [f64; 6] = [0.0, 0.55, 2.5, 5.0, 7.5, 10.0];
const RELATIVE: f64 = 1e-9;

struct Family {
    family: EquilibriumFamily,
    bounds: [f64; 3],
}

impl Curve for Family {
    fn at(&self, lambda: f64, start: &[f64; 4]) -> Result<TensionDistribution, SolveError> {
        self.family.at(lambda, start)
    }
    fn bounds(&self) -> [f64; 3] {
        self.bounds
    }
}

fn robot(sag_ratio_max: f64, tension_max: f64) -> Robot {
    let mut spec = Robot::default().spec().clone();
    spec.sag_ratio_max = sag_ratio_max;
    spec.tension_max = tension_max;
    Robot::new(spec).unwrap()
}

fn family(robot: &Robot, pose: &PoseInput) -> Family {
    let s = robot.spec();
    Family {
        family: EquilibriumFamily::new(robot, CableModel::Catenary, pose).unwrap(),
        bounds: [s.tension_min, s.tension_max, s.sag_ratio_max],
    }
}

/// The trace from the straight optimum's lambda (a start that owes nothing to the
/// catenary solver), with its curve.
fn traced(robot: &Robot, pose: &PoseInput) -> (Trace, Family) {
    let curve = family(robot, pose);
    let straight = tension_distribution(robot, CableModel::Straight, pose, None).unwrap();
    let start = curve.at(straight.lambda, &straight.horizontal_forces()).unwrap();
    (trace(&curve, &start).unwrap(), curve)
}

fn largest(d: &TensionDistribution) -> f64 {
    d.tensions().iter().fold(0.0_f64, |m, t| m.max(*t))
}

#[test]
fn the_min_variance_solution_lies_inside_the_envelope() {
    let robot = Robot::default();
    for t in TIMES {
        let pose = Spiral::default().pose(t);
        let (trace, curve) = traced(&robot, &pose);
        assert_eq!(trace.arcs, 1, "t = {t}: one feasible arc");
        assert!(trace.worst_residual <= cablestab::tension::RESIDUAL_TOLERANCE);
        for point in &trace.feasible {
            assert!(
                curve.family.keeps_bounds(point),
                "t = {t}: a traced point breaks a bound"
            );
        }
        let optimum = tension_distribution(&robot, CableModel::Catenary, &pose, None).unwrap();
        let own = largest(&optimum);
        let least = trace.feasible.iter().map(largest).fold(f64::INFINITY, f64::min);
        let ([envelope, _], _) = trace.largest().unwrap();
        assert!(least <= own * (1.0 + RELATIVE), "t = {t}: {least} > {own}");
        assert!(own <= envelope * (1.0 + RELATIVE), "t = {t}: {own} > {envelope}");
        let (first, last) = (&trace.feasible[0], trace.feasible.last().unwrap());
        let slack = RELATIVE * optimum.lambda.abs().max(1.0);
        assert!(optimum.lambda >= first.lambda - slack && optimum.lambda <= last.lambda + slack);
        let (best, _) = trace.best_smallest(&curve).unwrap().unwrap();
        let smallest = optimum.tensions()[optimum.weakest_cable()];
        assert!(smallest <= best * (1.0 + RELATIVE), "t = {t}: {smallest} > {best}");
        // The envelope is wider than the one point: the family has room here.
        assert!(envelope > own && best > smallest, "t = {t}: a degenerate envelope");
    }
}

/// The feasible interval, the largest tension and the best smallest tension of a
/// trace; `None` when infeasible.
fn envelope(robot: &Robot, pose: &PoseInput) -> Option<([f64; 2], f64, f64)> {
    let (trace, curve) = traced(robot, pose);
    let (first, last) = (trace.feasible.first()?, trace.feasible.last()?);
    let ([t_p, _], _) = trace.largest()?;
    let (best, _) = trace.best_smallest(&curve).unwrap()?;
    Some(([first.lambda, last.lambda], t_p, best))
}

#[test]
fn loosening_a_bound_never_shrinks_the_envelope() {
    // Each pair: a tighter robot and a looser one (r_max, then T_max loosened).
    let pairs = [
        ((0.05, 10_000.0), (0.1, 10_000.0)),
        ((0.1, 10_000.0), (0.2, 10_000.0)),
        ((0.1, 1_400.0), (0.1, 10_000.0)),
        ((0.1, 10_000.0), (0.1, 20_000.0)),
    ];
    let mut grew = 0;
    for ((r_tight, t_tight), (r_loose, t_loose)) in pairs {
        let (tight, loose) = (robot(r_tight, t_tight), robot(r_loose, t_loose));
        for t in TIMES {
            let pose = Spiral::default().pose(t);
            let Some((inner, largest_tight, best_tight)) = envelope(&tight, &pose) else {
                continue;
            };
            let (outer, largest_loose, best_loose) =
                envelope(&loose, &pose).unwrap_or_else(|| panic!("t = {t}: loosening lost the pose"));
            let slack = RELATIVE * inner[0].abs().max(inner[1].abs()).max(1.0);
            assert!(
                outer[0] <= inner[0] + slack && outer[1] >= inner[1] - slack,
                "t = {t}: {outer:?} vs {inner:?}"
            );
            assert!(largest_loose >= largest_tight * (1.0 - RELATIVE), "t = {t}");
            assert!(best_loose >= best_tight * (1.0 - RELATIVE), "t = {t}");
            grew += usize::from(largest_loose > largest_tight * (1.0 + 1e-6));
        }
    }
    // The bounds chosen bind somewhere: the property is not met by equality alone.
    assert!(grew > 0);
}

#[test]
fn the_trace_and_the_solver_agree_on_feasibility() {
    // From roomy to infeasible sag limits, at every sampled time.
    for sag_ratio_max in [0.2, 0.1, 0.05, 0.03, 0.02, 0.01] {
        let robot = robot(sag_ratio_max, 10_000.0);
        for t in TIMES {
            let pose = Spiral::default().pose(t);
            let (trace, _) = traced(&robot, &pose);
            match tension_distribution(&robot, CableModel::Catenary, &pose, None) {
                Ok(_) => assert!(!trace.feasible.is_empty(), "r_max {sag_ratio_max}, t = {t}"),
                Err(SolveError::Infeasible(_)) => {
                    assert!(trace.feasible.is_empty(), "r_max {sag_ratio_max}, t = {t}");
                    assert!(trace.stops.iter().all(|s| !s.is_empty()));
                }
                Err(e) => panic!("r_max {sag_ratio_max}, t = {t}: {e}"),
            }
        }
    }
    // A cable ten times too heavy: the feasible interval shrinks to nothing near
    // t = 2.225 s (about 7 N of lambda wide at 2.2225 s, much less than one step).
    let mut spec = Robot::default().spec().clone();
    spec.cable_density *= spec.gravity;
    let heavy = Robot::new(spec).unwrap();
    for t in [2.0, 2.22, 2.2225, 2.224, 2.2245, 2.226, 2.23, 3.0] {
        let pose = Spiral::default().pose(t);
        let (trace, _) = traced(&heavy, &pose);
        let solved = tension_distribution(&heavy, CableModel::Catenary, &pose, None);
        assert_eq!(
            !trace.feasible.is_empty(),
            solved.is_ok(),
            "heavy cable, t = {t}: {solved:?}"
        );
    }
}
