//! What a user sees when a command is put together wrongly:
//! clap's help, tips and usage lines for usage mistakes, one line for a bad value, and
//! readable one-line errors for robot and CSV files.

mod common;
use common::cablestab;

use std::path::{Path, PathBuf};
use std::process::Output;

fn stderr_of(args: &[&str]) -> String {
    let out = cablestab(args);
    assert!(!out.status.success(), "{args:?} should fail");
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// The one stderr line of a failed command.
fn one_line_error(args: &[&str]) -> String {
    let stderr = stderr_of(args);
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "{args:?}: not one line:\n{stderr}"
    );
    stderr
}

fn scratch_file(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("usage");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

const POSE: [&str; 7] = ["pose", "--x", "50", "--y", "45", "--z", "10"];

fn pose_with_config(path: &Path) -> Output {
    let mut args = POSE.to_vec();
    args.extend(["--config", path.to_str().unwrap()]);
    cablestab(&args)
}

#[test]
fn no_arguments_lists_the_commands() {
    let out = cablestab(&[]);
    assert_eq!(out.status.code(), Some(2));
    let help = String::from_utf8(out.stderr).unwrap();
    for command in ["pose", "batch", "study", "gra", "cable", "map", "spiral"] {
        assert!(help.contains(&format!("\n  {command} ")), "{command} missing:\n{help}");
    }
}

#[test]
fn a_wrong_flag_keeps_the_tip_and_the_usage_line() {
    let stderr = stderr_of(&["gra", "--input", "x.csv", "--normalis", "mean"]);
    assert!(stderr.contains("unexpected argument '--normalis'"), "{stderr}");
    assert!(
        stderr.contains("tip: a similar argument exists: '--normalise'"),
        "{stderr}"
    );
    assert!(stderr.contains("Usage: cablestab gra"), "{stderr}");
    let missing = stderr_of(&["pose", "--x", "1", "--y", "0"]);
    assert!(
        missing.contains("--z <Z>") && missing.contains("Usage: cablestab pose"),
        "{missing}"
    );
}

#[test]
fn a_bad_value_is_one_line_listing_the_choices() {
    let stderr = one_line_error(&["pose", "--x", "1", "--y", "1", "--z", "1", "--model", "rope"]);
    assert!(stderr.starts_with("cablestab: error: invalid value 'rope'"), "{stderr}");
    assert!(stderr.contains("straight, catenary"), "{stderr}");
}

#[test]
fn help_lists_models_and_describes_gra_options() {
    let pose = String::from_utf8(cablestab(&["pose", "--help"]).stdout).unwrap();
    assert!(pose.contains("[possible values: straight, catenary]"), "{pose}");
    let gra = String::from_utf8(cablestab(&["gra", "--help"]).stdout).unwrap();
    for needle in [
        "--normalise",
        "dimensionless",
        "--extremes",
        "per-sequence:",
        "alias: --normalize",
    ] {
        assert!(gra.contains(needle), "gra --help lacks {needle:?}:\n{gra}");
    }
}

#[test]
fn output_is_the_name_everywhere_and_out_an_alias() {
    for command in ["study", "map"] {
        let help = String::from_utf8(cablestab(&[command, "--help"]).stdout).unwrap();
        assert!(help.contains("--output <DIR>"), "{command}: {help}");
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("usage-map");
    let _ = std::fs::remove_dir_all(&dir);
    let dir_text = dir.to_str().unwrap();
    let small = ["map", "--z", "10", "--nx", "3", "--ny", "3", "--model", "straight"];
    for flag in ["--output", "--out"] {
        let mut args = small.to_vec();
        args.extend([flag, dir_text]);
        let out = cablestab(&args);
        assert!(out.status.success(), "{flag}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(dir.join("map.csv").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
    let path = scratch_file("normalize.csv", b"reference,a\n1,2\n2,3\n4,4\n");
    let spelled = |flag: &str| cablestab(&["gra", "--input", path.to_str().unwrap(), flag, "mean"]).stdout;
    assert_eq!(spelled("--normalise"), spelled("--normalize"));
}

#[test]
fn toml_and_json_errors_are_one_line_with_line_and_column() {
    let toml = scratch_file("bad.toml", b"cable_density = 0.188\nend_effector_mass = \"heavy\"\n");
    let stderr = String::from_utf8(pose_with_config(&toml).stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("bad.toml: line 2, column 21: "), "{stderr}");
    assert!(
        !stderr.contains('|') && !stderr.contains('^'),
        "caret diagram: {stderr}"
    );
    let json = scratch_file("bad.json", b"{\n  \"cable_density\": 0.188,,\n}");
    let stderr = String::from_utf8(pose_with_config(&json).stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("bad.json: line 2, column 26: "), "{stderr}");
    assert!(!stderr.contains("at line"), "position said twice: {stderr}");
}

#[test]
fn a_json_file_with_a_byte_order_mark_is_read() {
    let plain = scratch_file("plain.json", b"{\"end_effector_mass\": 60.0}");
    let bom = scratch_file("bom.json", b"\xEF\xBB\xBF{\"end_effector_mass\": 60.0}");
    let (plain, bom) = (pose_with_config(&plain), pose_with_config(&bom));
    assert!(bom.status.success(), "{}", String::from_utf8_lossy(&bom.stderr));
    assert_eq!(plain.stdout, bom.stdout);
    assert_ne!(bom.stdout, cablestab(&POSE).stdout, "the file was not used");
}

#[test]
fn an_unknown_config_extension_is_an_error() {
    let yaml = scratch_file("robot.yaml", b"end_effector_mass = 60.0\n");
    let mut args = POSE.to_vec();
    args.extend(["--config", yaml.to_str().unwrap()]);
    let stderr = one_line_error(&args);
    assert!(
        stderr.contains("robot.yaml: --config takes a .toml or .json file, got .yaml"),
        "{stderr}"
    );
}

#[test]
fn a_gra_csv_without_a_header_is_explained() {
    let csv = scratch_file("no-header.csv", b"1,1,3\n2,2,2\n3,4,1\n");
    let stderr = one_line_error(&["gra", "--input", csv.to_str().unwrap()]);
    assert!(
        stderr.contains("line 1 (1,1,3) holds numbers, not column names"),
        "{stderr}"
    );
}
