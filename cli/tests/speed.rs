//! The safe speed through the CLI (docs/SPEC.md section 14): `pose --direction`,
//! `batch --speed-limit` and `map` at a velocity, against each other and the core.

mod common;
use cablestab::speed_limit::{Motion, SpeedLimit};
use cablestab::{CableModel, PoseEvaluator, Robot, RobotSpec};
use common::{cablestab, fails_with, scratch};

fn json_of(args: &[&str]) -> serde_json::Value {
    let out = cablestab(args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn pose_direction_gives_the_cores_speed_limit() {
    let value = json_of(&[
        "pose",
        "--x",
        "30",
        "--y",
        "40",
        "--z",
        "12",
        "--direction",
        "1,0,0",
        "--curvature",
        "0,2,0",
        "--omega-min",
        "0.01",
        "--json",
    ]);
    let robot = Robot::new(RobotSpec {
        omega_min: 0.01,
        ..RobotSpec::default()
    })
    .unwrap();
    let context = PoseEvaluator::new(robot, CableModel::Catenary).unwrap();
    let motion = Motion {
        curvature: [0.0, 2.0, 0.0],
        ..Motion::along([1.0, 0.0, 0.0])
    };
    let want = SpeedLimit::at(&context, [30.0, 40.0, 12.0], &motion).unwrap();
    let got: SpeedLimit = serde_json::from_value(value["speed_limit"].clone()).unwrap();
    assert_eq!(got, want);
    assert!(want.speed > 0.0 && want.speed < 10.0);
    // The table's line names the binding constraint.
    let out = cablestab(&[
        "pose",
        "--x",
        "30",
        "--y",
        "40",
        "--z",
        "12",
        "--direction",
        "1,0,0",
        "--curvature",
        "0,2,0",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("speed limit ") && text.contains("on cable"), "{text}");
}

#[test]
fn batch_speed_limit_equals_pose_direction_row_by_row() {
    let dir = scratch("speed-batch");
    let input = dir.join("poses.csv");
    // A spiral pose, a straight pass, a pose at rest (no direction), an infeasible one.
    std::fs::write(
        &input,
        "t,x,y,z,vx,vy,vz,ax,ay,az\n0,28.5,20,10,0,6.25,0,-3.9,0,-0.2\n1,40,30,10,2,2,0,0,0,0\n2,40,30,10,0,0,0,0,0,0\n3,50,45,22.99,1,0,0,0,0,0\n",
    )
    .unwrap();
    let output = dir.join("out.csv");
    let args = [
        "batch",
        "--input",
        input.to_str().unwrap(),
        "--output",
        output.to_str().unwrap(),
        "--speed-limit",
        "--omega-min",
        "0.02",
    ];
    let out = cablestab(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut reader = csv::Reader::from_path(&output).unwrap();
    let header = reader.headers().unwrap().clone();
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(at("speed_limit") + 3, at("reason"));
    assert_eq!(at("margin"), at("omega_d") + 1);
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let number = |row: &csv::StringRecord, name: &str| row[at(name)].parse::<f64>().unwrap();
    // Row by row: the pose door along the row's own path gives the same limit.
    let paths = [
        ("28.5", "20", "10", [0.0, 6.25, 0.0], [-3.9, 0.0, -0.2]),
        ("40", "30", "10", [2.0, 2.0, 0.0], [0.0; 3]),
    ];
    for (row, (x, y, z, v, a)) in rows.iter().zip(paths) {
        let pose = cablestab::PoseInput {
            velocity: v,
            acceleration: a,
            ..Default::default()
        };
        let motion = Motion::of_pose(&pose).unwrap();
        let list = |w: [f64; 3]| w.map(|c| c.to_string()).join(",");
        let value = json_of(&[
            "pose",
            "--x",
            x,
            "--y",
            y,
            "--z",
            z,
            "--direction",
            &list(motion.direction),
            "--accel-along",
            &motion.acceleration.to_string(),
            "--curvature",
            &list(motion.curvature),
            "--omega-min",
            "0.02",
            "--json",
        ]);
        let limit: SpeedLimit = serde_json::from_value(value["speed_limit"].clone()).unwrap();
        // The direction passes through text and is normalised again: equal to round-off.
        let got = number(row, "speed_limit");
        assert!(
            (got - limit.speed).abs() <= 1e-12 * limit.speed,
            "{x},{y},{z}: {got} vs {}",
            limit.speed
        );
        assert_eq!(number(row, "speed_limit_binding"), f64::from(limit.binding.code()));
        // The margin column is Omega_d - omega_min.
        assert!((number(row, "margin") - (number(row, "omega_d") - 0.02)).abs() < 1e-15);
    }
    // The straight pass: the margin binds at v_max sqrt(1 - omega_min / Omega_s).
    let straight = &rows[1];
    let closed = 10.0 * (1.0 - 0.02 / number(straight, "omega_s")).sqrt();
    assert!((number(straight, "speed_limit") - closed).abs() < 1e-9 * closed);
    assert_eq!(number(straight, "speed_limit_binding"), 2.0);
    // At rest: no direction, zeros and the reason says why.
    assert_eq!(number(&rows[2], "speed_limit"), 0.0);
    assert_eq!(number(&rows[2], "speed_limit_binding"), 0.0);
    assert!(
        rows[2][at("reason")].contains("speed limit not computed"),
        "{:?}",
        &rows[2]
    );
    // Infeasible at rest: v* = 0 with the binding bound.
    assert_eq!(number(&rows[3], "speed_limit"), 0.0);
    assert!(number(&rows[3], "speed_limit_binding") >= 3.0);
    assert_eq!(number(&rows[3], "within_margin"), 0.0);
}

#[test]
fn maps_at_a_speed_count_the_cells_within_the_margin() {
    let summary = |extra: &[&str]| {
        let mut args = vec!["map", "--z", "10", "--nx", "11", "--ny", "9", "--json"];
        args.extend(extra);
        let map = json_of(&args);
        let cells = map["cells"].as_array().unwrap().clone();
        let count = |key: &str| cells.iter().filter(|c| c[key] == serde_json::Value::Bool(true)).count();
        (count("feasible"), count("stable"), count("within_margin"), cells)
    };
    let (feasible, stable, within, _) = summary(&[]);
    assert!(stable > 20 && stable <= feasible);
    assert_eq!(within, stable, "no margin: every stable cell at rest is within it");
    let (_, stable_fast, within_fast, cells) = summary(&["--vx", "6", "--omega-min", "0.03"]);
    assert_eq!(stable_fast, stable, "the velocity does not change the load");
    assert!(within_fast < stable, "{within_fast} of {stable}");
    for c in &cells {
        let (omega_s, omega_d) = (c["omega_s"].as_f64().unwrap(), c["omega_d"].as_f64().unwrap());
        assert!((omega_d - omega_s * (1.0 - 0.36)).abs() <= 1e-12, "{c}");
        assert_eq!(
            c["within_margin"].as_bool().unwrap(),
            c["stable"].as_bool().unwrap() && omega_d >= 0.03
        );
    }
    // --speed with --direction is the same velocity as its components.
    let (_, _, within_along, _) = summary(&["--speed", "6", "--direction", "2,0,0", "--omega-min", "0.03"]);
    assert_eq!(within_along, within_fast);
    // The speed limit of each cell is the core's along the direction.
    let (_, _, _, cells) = summary(&[
        "--quantity",
        "speed_limit",
        "--direction",
        "0,1,0",
        "--omega-min",
        "0.03",
    ]);
    let robot = Robot::new(RobotSpec {
        omega_min: 0.03,
        ..RobotSpec::default()
    })
    .unwrap();
    let context = PoseEvaluator::new(robot, CableModel::Catenary).unwrap();
    for c in cells.iter().filter(|c| c["stable"].as_bool().unwrap()) {
        let p = [c["x"].as_f64().unwrap(), c["y"].as_f64().unwrap(), 10.0];
        let want = SpeedLimit::at(&context, p, &Motion::along([0.0, 1.0, 0.0]))
            .unwrap()
            .speed;
        let got = c["speed_limit"].as_f64().unwrap();
        assert!((got - want).abs() <= 1e-9 * want, "{p:?}: {got} vs {want}");
    }
}

#[test]
fn bad_speed_inputs_name_the_flag() {
    let pose = ["pose", "--x", "30", "--y", "40", "--z", "12"];
    fn with<'a>(pose: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
        [pose, extra].concat()
    }
    fails_with(&with(&pose, &["--direction", "0,0,0"]), "--direction: direction");
    fails_with(&with(&pose, &["--direction", "nan,0,0"]), "--direction: direction.x");
    fails_with(&with(&pose, &["--direction", "1,0"]), "--direction: expected ux,uy,uz");
    fails_with(
        &with(&pose, &["--direction", "1,0,0", "--curvature", "0,inf,0"]),
        "--curvature: curvature.y",
    );
    fails_with(
        &with(&pose, &["--direction", "1,0,0", "--accel-along", "nan"]),
        "--accel-along",
    );
    for bad in ["-0.1", "1", "nan"] {
        fails_with(&with(&pose, &["--omega-min", bad]), "--omega-min: robot.omega_min");
    }
    fails_with(
        &["map", "--z", "10", "--quantity", "speed_limit"],
        "--quantity speed_limit",
    );
    fails_with(
        &["map", "--z", "10", "--speed", "-3", "--direction", "1,0,0"],
        "--speed",
    );
    let dir = scratch("speed-bad");
    let robot = dir.join("robot.toml");
    std::fs::write(&robot, "omega_min = 1.5\n").unwrap();
    fails_with(
        &[&pose[..], &["--config", robot.to_str().unwrap()]].concat(),
        "omega_min",
    );
}
