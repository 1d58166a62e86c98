//! `forward`, `--cable-stiffness`, `gra` and robot files at their edges through the
//! command line: one line naming the field, or an answer free of NaN and inf; never a
//! panic (exit 101).

mod common;
use common::{cablestab, fails_with, scratch};

/// Runs `args`: exit 0 with no NaN or inf in the output, or exit 1 with one line.
fn honest(args: &[&str]) {
    let out = cablestab(args);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    match out.status.code() {
        Some(0) => {
            let bad = stdout
                .split(|c: char| !c.is_ascii_alphanumeric())
                .any(|word| ["nan", "inf", "infinity"].contains(&word.to_lowercase().as_str()));
            assert!(!bad, "{args:?}:\n{stdout}");
        }
        Some(1) => assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}:\n{stderr}"),
        other => panic!("{args:?}: exit {other:?}\n{stderr}"),
    }
}

#[test]
fn each_reproducer_is_refused_naming_the_field() {
    let forward = ["forward", "--model", "straight", "--lengths"];
    let lengths = "37.169,75.4789,101.6113,76.8421";
    fails_with(&[&forward[..], &["148,114,1e-320,150"]].concat(), "forward.lengths[2]");
    fails_with(
        &[&forward[..], &[lengths, "--fez=-1e308"]].concat(),
        "forward.external_force.z",
    );
    fails_with(
        &[&forward[..], &[lengths, "--fez=1e300"]].concat(),
        "forward.external_force.z",
    );
    for ea in ["1e6", "1e15"] {
        fails_with(
            &[&forward[..], &["100,1e-9,90,134.5", "--cable-stiffness", ea]].concat(),
            "forward.lengths[1]",
        );
    }
    let pose = ["pose", "--x", "30", "--y", "40", "--z", "15"];
    for model in ["straight", "catenary"] {
        for ea in ["5e-324", "1e-9", "1e300"] {
            fails_with(
                &[&pose[..], &["--model", model, "--cable-stiffness", ea]].concat(),
                "robot.cable_stiffness",
            );
        }
    }
}

#[test]
fn a_field_check_in_a_json_robot_file_has_no_made_up_position() {
    let dir = scratch("door-edges-json");
    let path = dir.join("light.json");
    std::fs::write(&path, r#"{"end_effector_mass": 5e-324}"#).unwrap();
    let out = cablestab(&[
        "pose",
        "--x",
        "30",
        "--y",
        "40",
        "--z",
        "15",
        "--config",
        path.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("robot.end_effector_mass"), "{stderr}");
    assert!(!stderr.contains("line 0"), "{stderr}");
}

#[test]
fn grey_relational_analysis_prints_no_nan() {
    let dir = scratch("door-edges-gra");
    let path = dir.join("g.csv");
    std::fs::write(&path, "reference,a\n-2.270145196909146,1.734222857943589\n5e-324,0\n").unwrap();
    let input = path.to_str().unwrap();
    for args in [
        vec!["gra", "--input", input, "--normalise", "mean"],
        vec!["gra", "--input", input, "--zeta", "5e-324"],
        vec!["gra", "--input", input, "--zeta", "5e-324", "--json"],
    ] {
        let out = cablestab(&args);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        honest(&args);
    }
}

/// A bounded generated suite: every length and load edge through `forward`, both
/// models, with and without EA.
#[test]
fn forward_at_the_edges_is_honest() {
    let edges = ["5e-324", "1e-300", "1e-7", "40", "1e12", "1e13", "1e300"];
    let base = [37.169, 75.4789, 101.6113, 76.8421];
    for (k, edge) in edges.iter().enumerate() {
        let i = k % 4;
        let lengths: Vec<String> = (0..4)
            .map(|j| if j == i { edge.to_string() } else { base[j].to_string() })
            .collect();
        let lengths = lengths.join(",");
        for fez in ["--fez=0", "--fez=-1e15", "--fez=1e14", "--fez=5e-324"] {
            for (model, ea) in [
                ("straight", None),
                ("straight", Some("1e6")),
                ("catenary", None),
                ("catenary", Some("1e6")),
            ] {
                let mut args = vec!["forward", "--model", model, "--lengths", &lengths, fez];
                if let Some(ea) = ea {
                    args.extend(["--cable-stiffness", ea]);
                }
                honest(&args);
            }
        }
    }
}

/// A bounded generated suite over `--cable-stiffness`: every EA edge, both models,
/// poses inside, at the edge of and outside the workspace, table and JSON.
#[test]
fn cable_stiffness_at_the_edges_is_honest() {
    let stiffness = [
        "-1", "0", "5e-324", "1e-9", "9999", "1e4", "1e6", "1e15", "1.1e15", "1e300", "inf", "nan",
    ];
    let positions = [
        ("30", "40", "15"),
        ("0.001", "0.001", "22.9"),
        ("50", "45", "-1e6"),
        ("150", "45", "10"),
    ];
    for ea in stiffness {
        for (x, y, z) in positions {
            for model in ["straight", "catenary"] {
                let ea = format!("--cable-stiffness={ea}");
                let pose = ["pose", "--x", x, "--y", y, "--z", z, "--model", model, &ea];
                honest(&pose);
                honest(&[&pose[..], &["--json"]].concat());
            }
        }
    }
}
