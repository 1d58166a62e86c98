//! The trajectory fast path against the full search (docs/SPEC.md section 10.3):
//! `trajectory_vs_full_search [trajectories] [predicted]`. Trajectory 0 is the paper's spiral
//! with the default robot; the others are random spirals (radius, centre, speeds)
//! of the paper's robot with a random sag limit r_max in [0.03, 0.53]. Every sample
//! is solved as trajectories solve it (warm from the previous sample, no lambda
//! interval) and by the full search (cold, with the interval); the counts of samples
//! where the tensions differ by more than 1e-9 relative are printed. With `predicted`
//! each start is `TrajectoryWarmStart::effector_start` of the samples before (the
//! extrapolation of docs/SPEC.md 10.5) instead of the previous sample's forces.
use cablestab::trajectory::Spiral;
use cablestab::trajectory::TrajectoryWarmStart;
use cablestab::{solve_tensions, tension_distribution, CableModel, Robot, SolveOptions, TensionDistribution};

/// A fixed linear congruential sequence in [0, 1): the same robots and spirals every run.
struct Sequence(u64);

impl Sequence {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn variance(d: &TensionDistribution) -> f64 {
    let t = d.tensions();
    let mean = t.iter().sum::<f64>() / 4.0;
    t.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / 4.0
}

fn main() {
    let trajectories: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(50);
    let predicted = std::env::args().nth(2).is_some_and(|a| a == "predicted");
    let mut random = Sequence(12345);
    let fast = SolveOptions { lambda_interval: false };
    let (mut samples, mut differ, mut trajectories_differing) = (0, 0, 0);
    let (mut over_tenth, mut worst_tension, mut worst_variance) = (0, 0.0_f64, 0.0_f64);
    let mut disagree_on_feasibility = 0;
    for t in 0..trajectories {
        let mut spec = Robot::default().spec().clone();
        let spiral = if t == 0 {
            Spiral::default()
        } else {
            spec.sag_ratio_max = 0.03 + random.next() * 0.5;
            Spiral {
                radius: 3.0 + random.next() * 30.0,
                angular_speed: random.next() * 2.0,
                centre: [20.0 + random.next() * 60.0, 20.0 + random.next() * 50.0],
                start_height: random.next() * 20.0,
                start_speed: random.next() - 0.5,
                acceleration: (random.next() - 0.5) * 2.0,
            }
        };
        let robot = Robot::new(spec).expect("a valid robot");
        let mut warm: Option<[f64; 4]> = None;
        let mut history = TrajectoryWarmStart::default();
        let before = differ;
        for k in 0..1001 {
            let pose = spiral.pose(k as f64 * 0.01);
            let start = if predicted { history.effector_start() } else { warm };
            let along = solve_tensions(&robot, CableModel::Catenary, &pose, start.as_ref(), fast);
            let full = tension_distribution(&robot, CableModel::Catenary, &pose, None);
            samples += 1;
            match (&along, &full) {
                (Ok(a), Ok(b)) => {
                    let difference = a
                        .tensions()
                        .iter()
                        .zip(b.tensions())
                        .map(|(x, y)| (x - y).abs() / y)
                        .fold(0.0, f64::max);
                    if difference > 1e-9 {
                        differ += 1;
                        over_tenth += usize::from(difference > 0.1);
                        worst_tension = worst_tension.max(difference);
                        worst_variance = worst_variance.max(variance(a) / variance(b) - 1.0);
                    }
                }
                (Ok(_), Err(_)) | (Err(_), Ok(_)) => disagree_on_feasibility += 1,
                _ => {}
            }
            warm = along.ok().map(|d| d.horizontal_forces());
            history.record_effector(warm);
            // As the plain warm start: cold after an infeasible sample.
            history.effector = warm;
        }
        trajectories_differing += usize::from(differ > before);
    }
    println!(
        "{trajectories} trajectories, {samples} samples: {differ} differ in {trajectories_differing} trajectories \
         ({over_tenth} by more than 10 % in a tension; largest tension difference {worst_tension:.3e}, \
         largest variance excess {worst_variance:.3e}); feasibility differs at {disagree_on_feasibility}"
    );
}
