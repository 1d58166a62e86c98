//! `cablestab batch` streams: every row comes out, in order, with its record or its
//! reason; `--strict` stops at the first bad row; the input is never overwritten.

mod common;
use common::scratch;

use std::path::Path;
use std::process::{Command, Output};

use cablestab::record::index_of;

fn batch(input: &Path, output: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cablestab"))
        .args([
            "batch",
            "--input",
            input.to_str().unwrap(),
            "--output",
            output.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .expect("the binary runs")
}

/// The output rows as fields, parsed by a real CSV reader (the reason is quoted).
fn rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader.headers().unwrap().iter().map(String::from).collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn bad_rows_are_kept_with_their_reason_in_input_order() {
    let dir = scratch("batch-reasons");
    let input = dir.join("poses.csv");
    std::fs::write(
        &input,
        "t,x,y,z,vx,vy,vz,ax,ay,az\n\
         0,28.5,20,10,0,6.28,0,-3.9,0,-0.2\n\
         1,0,0,10,0,0,0,0,0,0\n\
         2,28.5,abc,10,0,0,0,0,0,0\n\
         3,50,45,22.2,0,0,0,0,0,-9\n\
         4,28.5,20,10,0,12,0,0,0,0\n",
    )
    .unwrap();
    let output = dir.join("out.csv");
    let out = batch(&input, &output, &[]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("5 poses") && stdout.contains("1 unstable") && stdout.contains("2 not evaluated"),
        "{stdout}"
    );
    let (header, rows) = rows(&output);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (t, feasible, stable, speed, t1, omega) = (
        column("t"),
        column("feasible"),
        column("stable"),
        column("speed_exceeded"),
        column("T1"),
        column("omega_d"),
    );
    let reason = column("reason");
    assert_eq!(reason, header.len() - 1);
    assert_eq!(
        rows.iter().map(|r| r[t].as_str()).collect::<Vec<_>>(),
        ["0.0", "1.0", "2", "3.0", "4.0"]
    );
    assert_eq!(rows[0][reason], "");
    assert!(
        rows[1][reason].contains("directly under pulley 1"),
        "{}",
        rows[1][reason]
    );
    // A quantity that does not exist is an empty cell, not a 0 that reads as slack.
    assert_eq!((rows[1][feasible].as_str(), rows[1][t1].as_str()), ("0", ""));
    assert_eq!(rows[2][t1], "", "an unread row has its flags only");
    assert_eq!(rows[2][feasible], "0");
    assert_eq!(rows[2][2], "abc", "an unread row echoes its fields");
    assert!(rows[2][reason].contains("line 4, column y"), "{}", rows[2][reason]);
    // P feasible, Q not: the tensions are kept, the index is zero, the reason says why.
    assert_eq!((rows[3][feasible].as_str(), rows[3][stable].as_str()), ("1", "0"));
    assert!(rows[3][t1].parse::<f64>().unwrap() > 1000.0);
    assert_eq!(rows[3][omega], "");
    assert!(rows[3][reason].contains("midline point Q"), "{}", rows[3][reason]);
    assert_eq!(rows[4][speed], "1");
    assert!(rows[4][reason].contains("v_max"), "{}", rows[4][reason]);
    assert_eq!(header[column("az") + 1..reason].len(), cablestab::record::COLUMN_COUNT);
}

#[test]
fn strict_stops_at_the_first_bad_row_and_the_input_is_never_the_output() {
    let dir = scratch("batch-strict");
    let input = dir.join("poses.csv");
    std::fs::write(
        &input,
        "t,x,y,z,vx,vy,vz,ax,ay,az\n0,30,40,10,0,0,0,0,0,0\n1,0,0,10,0,0,0,0,0,0\n",
    )
    .unwrap();
    let output = dir.join("out.csv");
    let out = batch(&input, &output, &["--strict"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("line 3") && stderr.contains("under pulley 1"),
        "{stderr}"
    );
    assert!(!output.exists());
    let before = std::fs::read_to_string(&input).unwrap();
    let same = dir.join(".").join("poses.csv");
    let out = batch(&input, &same, &[]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("is the input file"));
    assert_eq!(
        std::fs::read_to_string(&input).unwrap(),
        before,
        "the input is untouched"
    );
}

#[test]
fn many_blocks_come_out_whole_and_in_order() {
    let dir = scratch("batch-blocks");
    let input = dir.join("poses.csv");
    let n = 40_000; // more than two blocks of 16 384 rows
    let mut text = String::from("t,x,y,z,vx,vy,vz,ax,ay,az\n");
    for k in 0..n {
        let x = 20.0 + 60.0 * (k as f64 / n as f64);
        text += &format!("{k},{x},40,10,0,0,0,0,0,0\n");
    }
    std::fs::write(&input, text).unwrap();
    let output = dir.join("out.csv");
    let out = batch(&input, &output, &["--model", "straight"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (header, rows) = rows(&output);
    assert_eq!(rows.len(), n);
    let feasible = header.iter().position(|h| h == "feasible").unwrap();
    assert_eq!(feasible, 10 + index_of("feasible").unwrap());
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0].parse::<f64>().unwrap(), k as f64);
        assert_eq!(row[feasible], "1", "row {k}");
    }
}
