//! `cablestab plan` as a user runs it: the plan's poses re-checked by `batch` on a grid
//! ten times finer, the winch table, and bad input that writes nothing.

mod common;
use common::{cablestab, fails_with, scratch};

/// The values of `column` in a CSV text.
fn column(text: &str, name: &str) -> Vec<f64> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let index = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no {name}"));
    lines
        .map(|l| l.split(',').nth(index).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn batch_finds_every_pose_of_the_plan_safe_on_a_grid_ten_times_finer() {
    let dir = scratch("plan_batch");
    let path = dir.join("path.csv");
    std::fs::write(&path, "x,y,z\n30,30,10\n50,40,12\n70,50,10\n").unwrap();
    let out_dir = dir.join("out");
    let out = cablestab(&[
        "plan",
        "--path",
        path.to_str().unwrap(),
        "--a-max",
        "2",
        "--v-max",
        "8",
        "--omega-min",
        "0.05",
        "--points",
        "100",
        "--per-interval",
        "10",
        "--output",
        out_dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("binding") && stdout.contains("Omega_d >= omega_min"),
        "{stdout}"
    );
    let results = dir.join("results.csv");
    let out = cablestab(&[
        "batch",
        "--input",
        out_dir.join("plan.csv").to_str().unwrap(),
        "--output",
        results.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&results).unwrap();
    let (feasible, stable, omega_d) = (
        column(&text, "feasible"),
        column(&text, "stable"),
        column(&text, "omega_d"),
    );
    assert_eq!(feasible.len(), 99 * 10 + 1);
    for k in 0..feasible.len() {
        assert!(feasible[k] == 1.0 && stable[k] == 1.0, "row {k}");
        assert!(omega_d[k] >= 0.05 - 1e-6, "row {k}: Omega_d {}", omega_d[k]);
    }
    // The winch table: fmpy's input format, one row per pose, times increasing.
    let winches = std::fs::read_to_string(out_dir.join("winches.csv")).unwrap();
    assert!(winches.starts_with("time,L0_1,L0_2,L0_3,L0_4\n"));
    let times = column(&winches, "time");
    assert_eq!(times.len(), feasible.len());
    assert!(times.windows(2).all(|w| w[1] > w[0]));
    assert_eq!(column(&winches, "L0_1"), column(&text, "L0_1"));
    let profile = std::fs::read_to_string(out_dir.join("profile.csv")).unwrap();
    let (speed, limit) = (column(&profile, "speed"), column(&profile, "speed_limit"));
    assert!(speed.iter().zip(&limit).all(|(s, l)| s <= l));
    assert!(std::fs::read_to_string(out_dir.join("plan.svg"))
        .unwrap()
        .contains("<svg"));
}

#[test]
fn bad_input_names_the_field_and_writes_nothing() {
    let dir = scratch("plan_bad");
    let out_dir = dir.join("out");
    let file = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let good = file("good.csv", "x,y,z\n30,30,10\n50,40,12\n");
    let run = |path: &str, extra: &[&str], needle: &str| {
        let mut args = vec!["plan", "--path", path, "--output", out_dir.to_str().unwrap()];
        args.extend_from_slice(extra);
        fails_with(&args, needle);
        assert!(
            !out_dir.exists() || std::fs::read_dir(&out_dir).unwrap().next().is_none(),
            "{args:?} wrote files"
        );
    };
    run(&good, &["--a-max", "0"], "--a-max: must be positive");
    run(&good, &["--a-max", "-1"], "--a-max");
    run(
        &good,
        &["--a-max", "1", "--omega-min", "1"],
        "--omega-min: robot.omega_min: must be in [0, 1)",
    );
    run(&good, &["--a-max", "1", "--omega-min", "-0.1"], "--omega-min");
    run(&good, &["--a-max", "NaN"], "--a-max");
    for bad in ["0", "-1", "NaN", "inf"] {
        run(&good, &["--a-max", "1", "--j-max", bad], "--j-max");
    }
    run(
        &file("one.csv", "x,y,z\n30,30,10\n"),
        &["--a-max", "1"],
        "path: needs at least 2 waypoints",
    );
    run(
        &file("same.csv", "x,y,z\n30,30,10\n30,30,10\n"),
        &["--a-max", "1"],
        "path[2]: repeats",
    );
    run(
        &file("nan.csv", "x,y,z\n30,30,10\n30,NaN,10\n"),
        &["--a-max", "1"],
        "path[2].y",
    );
    run(
        &file("out.csv", "x,y,z\n30,30,10\n130,30,10\n"),
        &["--a-max", "1"],
        "outside the workspace",
    );
    run(
        &file("cols.csv", "x,y\n30,30\n40,30\n"),
        &["--a-max", "1"],
        "missing column \"z\"",
    );
    let top = file("top.csv", "x,y,z\n50,45,10\n50,45,22.5\n");
    run(&top, &["--a-max", "1"], "fails at rest");
}

#[test]
fn a_jerk_bound_holds_on_the_plan_csv_and_batch_finds_every_pose_safe() {
    let dir = scratch("plan_jerk");
    let path = dir.join("path.csv");
    std::fs::write(&path, "x,y,z\n30,30,10\n50,40,12\n70,50,10\n").unwrap();
    let out_dir = dir.join("out");
    let out = cablestab(&[
        "plan",
        "--path",
        path.to_str().unwrap(),
        "--a-max",
        "1",
        "--v-max",
        "4",
        "--j-max",
        "0.5",
        "--points",
        "150",
        "--output",
        out_dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("jerk: largest") && stdout.contains("jerk_max"),
        "{stdout}"
    );
    let plan = std::fs::read_to_string(out_dir.join("plan.csv")).unwrap();
    let t = column(&plan, "t");
    let a: Vec<[f64; 3]> = {
        let (x, y, z) = (column(&plan, "ax"), column(&plan, "ay"), column(&plan, "az"));
        (0..t.len()).map(|k| [x[k], y[k], z[k]]).collect()
    };
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let n = t.len();
    // Starts and ends at rest: the acceleration is zero before and after.
    let mut jerks = vec![norm(a[0]) / (t[1] - t[0]), norm(a[n - 1]) / (t[n - 1] - t[n - 2])];
    for k in 0..n - 1 {
        jerks.push(norm(std::array::from_fn(|i| a[k + 1][i] - a[k][i])) / (t[k + 1] - t[k]));
    }
    let largest = jerks.iter().copied().fold(0.0, f64::max);
    assert!(largest <= 0.5 * (1.0 + 1e-6), "jerk {largest}");
    let results = dir.join("results.csv");
    let out = cablestab(&[
        "batch",
        "--input",
        out_dir.join("plan.csv").to_str().unwrap(),
        "--output",
        results.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&results).unwrap();
    let (feasible, stable) = (column(&text, "feasible"), column(&text, "stable"));
    assert_eq!(feasible.len(), n);
    assert!((0..n).all(|k| feasible[k] == 1.0 && stable[k] == 1.0));
}
