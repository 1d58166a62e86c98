//! The CLI as a new user would run it: outputs, files and one-line errors.

mod common;
use common::{cablestab, fails_with, scratch};

#[test]
fn pose_json_matches_the_spec_worked_numbers() {
    let out = cablestab(&[
        "pose",
        "--x",
        "28.5",
        "--y",
        "20",
        "--z",
        "10",
        "--ax",
        "-3.947842",
        "--az",
        "-0.2",
        "--model",
        "straight",
        "--json",
    ]);
    assert!(out.status.success());
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let t1 = report["distribution"]["cables"][0]["tension_effector"]
        .as_f64()
        .unwrap();
    assert!((t1 - 849.2521).abs() < 2e-3, "{t1}");
    assert!(report["stability"]["omega_d"].as_f64().unwrap() > 0.0);
}

#[test]
fn batch_keeps_every_row_and_marks_infeasible_ones() {
    let dir = scratch("batch");
    let input = dir.join("poses.csv");
    std::fs::write(&input, "t,x,y,z,vx,vy,vz,ax,ay,az\n0,28.5,20,10,0,6.28,0,-3.9,0,-0.2\n1,130,45,10,0,0,0,0,0,0\n2,50,45,12,0,0,0,0,0,0\n").unwrap();
    let output = dir.join("out.csv");
    let out = cablestab(&[
        "batch",
        "--input",
        input.to_str().unwrap(),
        "--output",
        output.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&output).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4);
    let header = cablestab::record::COLUMNS
        .iter()
        .map(|c| c.name)
        .collect::<Vec<_>>()
        .join(",");
    assert_eq!(lines[0], format!("t,x,y,z,vx,vy,vz,ax,ay,az,{header},reason"));
    let feasible_column = 10;
    let feasible: Vec<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').nth(feasible_column).unwrap())
        .collect();
    assert_eq!(feasible, ["1", "0", "1"]);
    let numbers_are_finite = text.split([',', '\n']).all(|f| f != "NaN" && f != "inf" && f != "-inf");
    assert!(numbers_are_finite, "{text}");
}

#[test]
fn study_writes_tables_csvs_and_figures() {
    let dir = scratch("study");
    let out = cablestab(&["study", "paper", "--samples", "201", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("Table 3") && stdout.contains("Table 4") && stdout.contains("min eps"));
    for file in [
        "stability.csv",
        "tensions.csv",
        "gra.csv",
        "fig4a.svg",
        "fig5b.svg",
        "fig6b.svg",
        "fig7.svg",
    ] {
        let path = dir.join(file);
        assert!(
            std::fs::metadata(&path).map(|m| m.len() > 100).unwrap_or(false),
            "{file} missing"
        );
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("stability.csv"))
            .unwrap()
            .lines()
            .count(),
        202
    );
}

#[test]
fn gra_cable_and_map_commands_work() {
    let dir = scratch("gra");
    let input = dir.join("seq.csv");
    std::fs::write(&input, "reference,a,b\n1,1,3\n2,2,2\n3,4,1\n").unwrap();
    let out = cablestab(&["gra", "--input", input.to_str().unwrap(), "--json"]);
    assert!(out.status.success());
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((value["items"][0]["degree"].as_f64().unwrap() - 2.75 / 3.0).abs() < 1e-12);
    let out = cablestab(&[
        "cable",
        "--span",
        "100",
        "--rise",
        "13",
        "--weight",
        "1.8424",
        "--horizontal-force",
        "800",
        "--json",
    ]);
    let cable: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((cable["sag"].as_f64().unwrap() - 2.906094).abs() < 1e-6);
    let map_dir = scratch("map");
    let out = cablestab(&[
        "map",
        "--z",
        "10",
        "--nx",
        "11",
        "--ny",
        "9",
        "--out",
        map_dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert_eq!(
        std::fs::read_to_string(map_dir.join("map.csv"))
            .unwrap()
            .lines()
            .count(),
        1 + 11 * 9
    );
}

#[test]
fn map_shows_the_quantity_asked_for_in_its_csv() {
    let column = |quantity: &str, extra: &[&str]| -> (String, Vec<(bool, f64)>) {
        let dir = scratch(&format!("map-{quantity}"));
        let mut args = vec![
            "map",
            "--z",
            "10",
            "--nx",
            "11",
            "--ny",
            "9",
            "--quantity",
            quantity,
            "--out",
        ];
        args.push(dir.to_str().unwrap());
        args.extend(extra);
        let out = cablestab(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = std::fs::read_to_string(dir.join("map.csv")).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().to_string();
        let cells = lines
            .map(|l| {
                let v: Vec<&str> = l.split(',').collect();
                (v[3] == "1", v[5].parse::<f64>().unwrap())
            })
            .collect();
        (header, cells)
    };
    let (header, omega) = column("omega_s", &[]);
    assert_eq!(header, "x,y,feasible,stable,within_margin,omega_s");
    let (header, f_min) = column("f_min", &[]);
    assert_eq!(header, "x,y,feasible,stable,within_margin,f_min");
    let (_, tension) = column("max_tension", &[]);
    assert_eq!(omega.len(), 99);
    for ((o, f), t) in omega.iter().zip(&f_min).zip(&tension) {
        // The same cells are stable whatever is shown; each value is 0 exactly where not.
        assert!(o.0 == f.0 && f.0 == t.0);
        assert_eq!(f.1 > 0.0, f.0);
        assert_eq!(t.1 >= 10.0 && t.1 <= 10_000.0, t.0, "{t:?}");
    }
    // Elastic straight cables swing; softer ones swing slower.
    let (_, stiff) = column("f_min", &["--model", "straight", "--cable-stiffness", "1e7"]);
    let (_, soft) = column("f_min", &["--model", "straight", "--cable-stiffness", "1e5"]);
    for (s, t) in soft.iter().zip(&stiff) {
        assert_eq!(s.0, t.0);
        assert!(!s.0 || (s.1 > 0.0 && s.1 < t.1), "{s:?} {t:?}");
    }
    fails_with(
        &["map", "--z", "10", "--quantity", "f_min", "--model", "straight"],
        "--quantity f_min",
    );
    fails_with(&["map", "--z", "10", "--quantity", "omega"], "--quantity");
}

#[test]
fn bad_input_gives_one_line_naming_the_field() {
    fails_with(&["pose", "--x", "nan", "--y", "0", "--z", "10"], "pose.position.x");
    fails_with(
        &["pose", "--x", "0", "--y", "0", "--z", "10"],
        "directly under pulley 1",
    );
    fails_with(
        &["pose", "--x", "1", "--y", "1", "--z", "1", "--model", "rope"],
        "straight",
    );
    fails_with(
        &["cable", "--span", "-1", "--rise", "0", "--weight", "1", "--length", "3"],
        "span",
    );
    fails_with(
        &["cable", "--span", "10", "--rise", "0", "--weight", "1", "--length", "9"],
        "length",
    );
    let dir = scratch("bad");
    let pose_with_config = |name: &str, text: &str, needle: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let path = path.to_str().unwrap();
        fails_with(
            &["pose", "--x", "50", "--y", "45", "--z", "10", "--config", path],
            needle,
        );
    };
    pose_with_config("robot.toml", "tension_min = 20000.0\n", "robot.tension_min");
    pose_with_config("robot.json", "{\"cable_density\": 0.188,,}", "line 1");
    let csv = dir.join("poses.csv");
    std::fs::write(
        &csv,
        "t,x,y,z,vx,vy,vz,ax,ay,az\n0,28.5,20,10,0,0,0,0,0,0\n1,28.5,abc,10,0,0,0,0,0,0\n",
    )
    .unwrap();
    let out_csv = dir.join("out.csv");
    fails_with(
        &[
            "batch",
            "--input",
            csv.to_str().unwrap(),
            "--output",
            out_csv.to_str().unwrap(),
            "--strict",
        ],
        "line 3, column y",
    );
    assert!(!out_csv.exists(), "a strict run that fails leaves no output");
    let constant = dir.join("constant.csv");
    std::fs::write(&constant, "r,a\n1,5\n2,5\n3,5\n").unwrap();
    fails_with(
        &["gra", "--input", constant.to_str().unwrap()],
        "comparison 1 is constant",
    );
}
