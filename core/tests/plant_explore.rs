use cablestab::plant::*;
use cablestab::winch::winch_lengths;
use cablestab::{CableModel, PoseInput, Robot, RobotSpec, StabilityContext};

#[test]
fn explore() {
    let robot = Robot::new(RobotSpec {
        cable_stiffness: Some(1e6),
        ..RobotSpec::default()
    })
    .unwrap();
    for model in CableModel::ALL {
        let ctx = StabilityContext::new(robot.clone(), model).unwrap();
        // reference
        let pose = [30.0, 60.0, 12.0];
        let report = ctx.evaluate(&PoseInput::at_rest(pose), None).unwrap();
        let input = PlantInput {
            unstrained_lengths: winch_lengths(&robot, &report).unwrap().unstrained,
            external_force: [0.0; 3],
        };
        let start = PlantState {
            position: [pose[0] + 0.3, pose[1] - 0.2, pose[2] + 0.1],
            velocity: [0.0, 0.2, -0.1],
        };
        let mut runs = vec![];
        for (dt, tol) in [(1e-3f64, 1e-6f64), (1e-3, 1e-9), (0.1, 1e-6), (0.1, 1e-8), (0.1, 1e-12)] {
            let mut plant = Plant::new(PlantSpec {
                robot: robot.clone(),
                model,
                damping: 5.0,
                axial_damping_ratio: 0.01,
            })
            .unwrap();
            let mut s = start;
            let mut traj = vec![];
            let mut ev = 0;
            let mut subs = 0;
            let n = (2.0 / dt).round() as usize;
            let every = (0.1 / dt).round() as usize;
            for k in 0..n {
                let st = plant.step(&s, &input, dt, tol).unwrap();
                ev += st.events;
                subs += st.substeps;
                s = st.state;
                if (k + 1) % every == 0 {
                    traj.push(s.position);
                }
            }
            runs.push((dt, tol, ev, subs, traj));
        }
        let r = runs.last().unwrap().4.clone();
        for (dt, tol, ev, subs, t) in &runs {
            let worst = t
                .iter()
                .zip(&r)
                .map(|(a, b)| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt())
                .fold(0.0, f64::max);
            println!("{model:?} dt {dt} tol {tol:e}: events {ev} substeps {subs} worst vs ref {worst:e}");
        }
        // energy
        let pose = [40.0, 50.0, 10.0];
        let report = ctx.evaluate(&PoseInput::at_rest(pose), None).unwrap();
        let input = PlantInput {
            unstrained_lengths: winch_lengths(&robot, &report).unwrap().unstrained,
            external_force: [0.0; 3],
        };
        for tol in [1e-6, 1e-8, 1e-10] {
            let mut plant = Plant::new(PlantSpec {
                robot: robot.clone(),
                model,
                damping: 0.0,
                axial_damping_ratio: 0.0,
            })
            .unwrap();
            let rest = plant.rest_state(&input, None).unwrap();
            let floor = plant.energy(&rest, &input).unwrap();
            let mut s = PlantState {
                position: [pose[0] + 0.3, pose[1] - 0.2, pose[2] + 0.1],
                velocity: [0.0, 0.2, -0.1],
            };
            let e0 = plant.energy(&s, &input).unwrap();
            let mut worst: f64 = 0.0;
            let mut ev = 0;
            for _ in 0..100 {
                let st = plant.step(&s, &input, 0.1, tol).unwrap();
                ev += st.events;
                s = st.state;
                worst = worst.max((plant.energy(&s, &input).unwrap() - e0).abs());
            }
            println!("{model:?} energy tol {tol:e}: E0 {e0:.3} J, above rest {:.3} J, worst drift {worst:e} J = {:e} of E0, {:e} of the motion's; events {ev}", e0 - floor, worst / e0, worst / (e0 - floor));
        }
    }
}
