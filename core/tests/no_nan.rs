//! Random robots and poses: the core answers with an error or finite numbers, never
//! a panic and never a NaN.

use cablestab::workspace::{workspace_map, WorkspaceGrid};
use cablestab::{CableModel, PoseEvaluator, PoseInput, Robot, RobotSpec};
use proptest::prelude::*;

fn finite_report(report: &cablestab::PoseReport) -> bool {
    let s = &report.stability;
    let f = &s.factors;
    let numbers = [
        s.omega_s,
        s.omega_d,
        s.velocity_factor,
        f.tension_horizontal,
        f.position_horizontal,
        f.tension_vertical,
        f.position_vertical,
    ];
    let cables_ok = report.distribution.as_ref().is_none_or(|d| {
        d.residual.is_finite()
            && d.cables.iter().all(|c| {
                [
                    c.horizontal_force,
                    c.tension_effector,
                    c.tension_pulley,
                    c.length,
                    c.sag,
                    c.sag_ratio,
                    c.slope_effector,
                ]
                .iter()
                .all(|x| x.is_finite())
            })
    });
    numbers.iter().all(|x| x.is_finite()) && cables_ok
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn random_robots_and_poses_give_errors_or_finite_numbers(
        width in 5.0..300.0f64, depth in 5.0..300.0f64, height in 3.0..80.0f64,
        skew in -0.3..0.3f64,
        density in 0.001..3.0f64, mass in 0.1..500.0f64,
        tension_min in 0.1..200.0f64, tension_span in 10.0..50_000.0f64,
        sag in 0.01..0.5f64,
        fx in -0.2..1.2f64, fy in -0.2..1.2f64, fz in -0.5..1.1f64,
        vx in -15.0..15.0f64, ax in -20.0..20.0f64, az in -20.0..20.0f64,
        catenary in any::<bool>(),
    ) {
        let spec = RobotSpec {
            pulleys: [
                [0.0, 0.0, height],
                [width, skew * depth, height * (1.0 + skew)],
                [width, depth, height],
                [skew * width, depth, height * (1.0 - skew)],
            ],
            cable_density: density,
            end_effector_mass: mass,
            tension_min,
            tension_max: tension_min + tension_span,
            sag_ratio_max: sag,
            ..RobotSpec::default()
        };
        let Ok(robot) = Robot::new(spec) else { return Ok(()) };
        let model = if catenary { CableModel::Catenary } else { CableModel::Straight };
        let Ok(context) = PoseEvaluator::new(robot, model) else { return Ok(()) };
        prop_assert!(context.midline_top().is_finite());
        let pose = PoseInput {
            position: [fx * width, fy * depth, fz * height],
            velocity: [vx, 0.0, 0.0],
            acceleration: [ax, 0.0, az],
            external_force: [0.0; 3],
        };
        if let Ok(report) = context.evaluate(&pose, None) {
            prop_assert!(finite_report(&report), "{report:?}");
        }
    }
}

#[test]
fn workspace_map_has_the_right_cells_and_no_nan() {
    let robot = Robot::default();
    let grid = WorkspaceGrid::over_frame(&robot, 10.0, 21, 19);
    let context = PoseEvaluator::new(robot, CableModel::Catenary).unwrap();
    let map = workspace_map(&context, &grid).unwrap();
    assert_eq!(map.cells.len(), 21 * 19);
    assert!(map.cells.iter().all(|c| c.omega_s.is_finite()));
    // The corners sit under pulleys: infeasible, not an error. The centre is feasible.
    assert!(!map.cells[0].feasible);
    assert!(map.cells[9 * 21 + 10].feasible);
    let row = cablestab::workspace::workspace_row(&context, &grid, 9).unwrap();
    assert_eq!(row.as_slice(), &map.cells[9 * 21..10 * 21]);
}
