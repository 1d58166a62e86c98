//! The plan benchmark's loop without criterion, for profilers (callgrind counts
//! instructions, which the load of a shared machine does not change):
//! `profile_plan [repeats]` plans the bench's path (1000 grid points along the paper's
//! spiral, catenary cables, a_max 5 m/s^2, v_max 9 m/s, omega_min 0.01) `repeats`
//! times. Run once with 0 repeats and subtract the set-up. It prints the duration,
//! the evaluations and the largest speed, and the grid's x and u in full, so that two
//! builds' plans can be compared bit for bit (`diff`).
use cablestab::plan::{plan, Path, PlanLimits, PlanOptions};
use cablestab::trajectory::Spiral;
use cablestab::{CableModel, PoseEvaluator, Robot};

fn main() {
    let repeats: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let context = PoseEvaluator::new(Robot::default(), CableModel::Catenary).unwrap();
    let path = Path::spiral(Spiral::default(), 10.0).unwrap();
    let limits = PlanLimits {
        v_max: 9.0,
        omega_min: 0.01,
        ..PlanLimits::new(&context, 5.0)
    };
    let options = PlanOptions {
        points: 1000,
        ..PlanOptions::default()
    };
    for _ in 0..repeats {
        let made = plan(&context, &path, &limits, &options).unwrap();
        println!(
            "duration {:?} s, {} evaluations, {} rounds of shrinking",
            made.duration, made.evaluations, made.repairs
        );
        if std::env::var_os("PROFILE_PLAN_GRID").is_some() {
            for sample in &made.grid {
                println!("{:?} {:?} {:?}", sample.x, sample.u, sample.binding);
            }
        }
    }
}
