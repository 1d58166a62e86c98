//! The solver's edges through the command line: every answer is converged and
//! checked, or refused in one line naming the field.

mod common;
use common::{cablestab, fails_with, scratch};

#[test]
fn a_long_cable_gets_its_true_horizontal_force() {
    let cable = ["cable", "--span", "100", "--rise", "13", "--weight", "1.8"];
    let out = cablestab(&[&cable[..], &["--length", "1e6", "--json"]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let state: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let length = state["length"].as_f64().unwrap();
    assert!((length - 1e6).abs() <= 1e-3, "L = {length}");
    assert!(state["horizontal_force"].as_f64().unwrap() > 0.0);
    fails_with(
        &[&cable[..], &["--horizontal-force", "0.1"]].concat(),
        "horizontal_force",
    );
    fails_with(
        &[
            "cable",
            "--span",
            "100",
            "--rise",
            "13",
            "--weight",
            "1e-310",
            "--horizontal-force",
            "800",
        ],
        "weight",
    );
}

#[test]
fn overflowing_spirals_and_sample_counts_are_refused() {
    let dir = scratch("edges-spiral");
    let csv = dir.join("poses.csv");
    let csv = csv.to_str().unwrap();
    fails_with(&["spiral", "--accel", "1e308", "--output", csv], "spiral.acceleration");
    fails_with(
        &["spiral", "--samples", "18446744073709551615", "--output", csv],
        "samples",
    );
    fails_with(&["spiral", "--samples", "100000000", "--output", csv], "samples");
    fails_with(&["study", "paper", "--samples", "18446744073709551615"], "samples");
}

#[test]
fn robot_files_with_extra_or_missing_entries_are_refused() {
    let dir = scratch("edges-robots");
    let pose = ["pose", "--x", "50", "--y", "45", "--z", "10", "--config"];
    let files = [
        (
            "five.toml",
            "pulleys = [[0, 0, 23], [100, 0, 23], [100, 90, 23], [0, 90, 23], [50, 50, 23]]\n",
            "robot.pulleys",
        ),
        (
            "four.toml",
            "pulleys = [[0, 0, 23, 7], [100, 0, 23], [100, 90, 23], [0, 90, 23]]\n",
            "robot.pulleys[1]",
        ),
        ("array.json", "[]", "robot"),
        ("heavy.toml", "end_effector_mass = 1e308\n", "robot.end_effector_mass"),
        (
            "far.toml",
            "pulleys = [[0, 0, 1e13], [100, 0, 1e13], [100, 90, 1e13], [0, 90, 1e13]]\n",
            "robot.pulleys[1].z",
        ),
    ];
    for (name, text, field) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        fails_with(&[&pose[..], &[path.to_str().unwrap()]].concat(), field);
    }
}

#[test]
fn an_overflowing_load_is_refused() {
    fails_with(
        &["pose", "--x", "50", "--y", "45", "--z", "10", "--az", "1e308"],
        "pose.acceleration.z",
    );
}
