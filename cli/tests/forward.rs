//! `cablestab forward` as a user runs it: the table, JSON, slack cables, one-line errors.

mod common;
use common::cablestab;

fn json(args: &[&str]) -> serde_json::Value {
    let out = cablestab(args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Winch lengths of pose (30, 40, 15) with EA = 1e6 N, from the core's inverse.
const LENGTHS: &str = "50.546875336409116,80.97187496565661,86.36839549876419,58.76790648022787";

#[test]
fn elastic_lengths_give_their_pose_back() {
    let solution = json(&["forward", "--lengths", LENGTHS, "--cable-stiffness", "1e6", "--json"]);
    let p = solution["position"].as_array().unwrap();
    for (got, want) in p.iter().zip([30.0, 40.0, 15.0]) {
        assert!((got.as_f64().unwrap() - want).abs() < 1e-8, "{p:?}");
    }
    assert_eq!(solution["stable"], true);
    let f = solution["stiffness"]["frequencies"].as_array().unwrap();
    assert!(f[0].as_f64().unwrap() > 0.0 && f[0].as_f64().unwrap() < f[2].as_f64().unwrap());
    for cable in solution["cables"].as_array().unwrap() {
        assert_eq!(cable["taut"], true);
        assert!(cable["stretch"].as_f64().unwrap() > 0.05);
    }
}

#[test]
fn the_table_names_slack_cables_and_the_frequency() {
    let out = cablestab(&[
        "forward",
        "--lengths",
        "50.641,81.070,86.466,58.866",
        "--model",
        "straight",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(text.matches("slack").count(), 1, "{text}");
    assert!(text.contains("rigid"), "{text}");
    let out = cablestab(&["forward", "--lengths", LENGTHS, "--cable-stiffness", "1e6"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("f_min = 0.59"), "{text}");
}

#[test]
fn a_load_moves_the_pose() {
    let rest = json(&["forward", "--lengths", LENGTHS, "--cable-stiffness", "1e6", "--json"]);
    let pushed = json(&[
        "forward",
        "--lengths",
        LENGTHS,
        "--cable-stiffness",
        "1e6",
        "--fex",
        "50",
        "--json",
    ]);
    let x = |v: &serde_json::Value| v["position"][0].as_f64().unwrap();
    assert!(x(&pushed) > x(&rest) + 1e-3);
}

#[test]
fn bad_input_is_one_line() {
    for (args, needle) in [
        (vec!["forward", "--lengths", "50,1"], "expected 4"),
        (vec!["forward", "--lengths", "50,-1,3,4"], "forward.lengths[1]"),
        (vec!["forward", "--lengths", "10,10,10,10"], "no static equilibrium"),
        (vec!["forward", "--lengths", LENGTHS, "--guess", "1,2"], "--guess"),
        (
            vec!["forward", "--lengths", LENGTHS, "--cable-stiffness", "-5"],
            "robot.cable_stiffness",
        ),
    ] {
        let out = cablestab(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

#[test]
fn the_winch_lengths_of_pose_give_the_pose_back_through_forward() {
    for (model, ea) in [("catenary", Some("1e6")), ("catenary", None), ("straight", Some("1e5"))] {
        let mut args = vec![
            "pose", "--x", "30", "--y", "40", "--z", "15", "--model", model, "--json",
        ];
        if let Some(ea) = ea {
            args.extend(["--cable-stiffness", ea]);
        }
        let report = json(&args);
        let real = &report["real_cables"];
        let lengths: Vec<f64> = real["unstrained_lengths"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l.as_f64().unwrap())
            .collect();
        for (i, stretch) in real["stretches"].as_array().unwrap().iter().enumerate() {
            assert_eq!(
                stretch.as_f64().unwrap() > 0.0,
                ea.is_some(),
                "{model} {ea:?} cable {i}"
            );
        }
        assert!(real["lowest_frequency"].as_f64().unwrap() > 0.0, "{model} {ea:?}");
        let joined = lengths.iter().map(|l| format!("{l:?}")).collect::<Vec<_>>().join(",");
        let mut args = vec!["forward", "--lengths", &joined, "--model", model, "--json"];
        if let Some(ea) = ea {
            args.extend(["--cable-stiffness", ea]);
        }
        let solution = json(&args);
        let p = solution["position"].as_array().unwrap();
        for (got, want) in p.iter().zip([30.0, 40.0, 15.0]) {
            assert!((got.as_f64().unwrap() - want).abs() < 1e-8, "{model} {ea:?}: {p:?}");
        }
    }
    // The elastic catenary's lengths are the ones the table above starts from.
    let report = json(&[
        "pose",
        "--x",
        "30",
        "--y",
        "40",
        "--z",
        "15",
        "--cable-stiffness",
        "1e6",
        "--json",
    ]);
    let lengths = report["real_cables"]["unstrained_lengths"].as_array().unwrap();
    for (got, want) in lengths.iter().zip(LENGTHS.split(',')) {
        // To the round-off of the distribution's solve, which may take another path.
        let (got, want) = (got.as_f64().unwrap(), want.parse::<f64>().unwrap());
        assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
    }
}
