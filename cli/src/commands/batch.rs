//! `cablestab batch`: a CSV of poses in, a CSV of results out.
//!
//! Rows are warm-started from the previous row. The file is cut into chunks that run
//! in parallel, each chunk warm-started within itself: the catenary optimum is unique,
//! so chunking changes results only at round-off level.

use std::path::PathBuf;

use cablestab::stability::TrajectoryWarmStart;
use std::io::Write;

use cablestab::{PoseInput, PoseReport, StabilityContext};
use rayon::prelude::*;

use crate::config::RobotArgs;

/// Input columns; the external force columns are optional.
const REQUIRED: [&str; 10] = ["t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"];
const OPTIONAL: [&str; 3] = ["fex", "fey", "fez"];
/// Output columns after the input columns.
const RESULT_COLUMNS: [&str; 30] = [
    "feasible",
    "T1",
    "T2",
    "T3",
    "T4",
    "TB1",
    "TB2",
    "TB3",
    "TB4",
    "H1",
    "H2",
    "H3",
    "H4",
    "L1",
    "L2",
    "L3",
    "L4",
    "sag1",
    "sag2",
    "sag3",
    "sag4",
    "omega_s",
    "f_v",
    "omega_d",
    "R_Th",
    "R_sh",
    "R_Tv",
    "R_sv",
    "residual",
    "iterations",
];
const CHUNK: usize = 2048;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Input CSV with columns t,x,y,z,vx,vy,vz,ax,ay,az and optionally fex,fey,fez.
    #[arg(long)]
    input: PathBuf,
    /// Output CSV.
    #[arg(long)]
    output: PathBuf,
    /// Print a JSON summary instead of a table.
    #[arg(long)]
    json: bool,
}

struct Row {
    time: f64,
    pose: PoseInput,
}

/// The rows of the input file, and whether it has the external force columns.
fn read_rows(path: &PathBuf) -> Result<(Vec<Row>, bool), String> {
    let name = path.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| format!("{name}: {e}"))?;
    let headers = reader.headers().map_err(|e| format!("{name}: {e}"))?.clone();
    let index = |column: &str| headers.iter().position(|h| h == column);
    let mut required = [0usize; 10];
    for (slot, column) in required.iter_mut().zip(REQUIRED) {
        *slot =
            index(column).ok_or_else(|| format!("{name}: missing column {column:?} (need {})", REQUIRED.join(",")))?;
    }
    let optional: Vec<Option<usize>> = OPTIONAL.iter().map(|c| index(c)).collect();
    let has_force = optional.iter().all(Option::is_some);
    if !has_force && optional.iter().any(Option::is_some) {
        return Err(format!("{name}: give all of fex,fey,fez or none"));
    }
    let mut rows = Vec::new();
    for (number, record) in reader.records().enumerate() {
        let line = number + 2;
        let record = record.map_err(|e| format!("{name}: line {line}: {e}"))?;
        let field = |column: usize, label: &str| -> Result<f64, String> {
            let text = record.get(column).unwrap_or("");
            let value: f64 = text
                .parse()
                .map_err(|_| format!("{name}: line {line}, column {label}: {text:?} is not a number"))?;
            if value.is_finite() {
                Ok(value)
            } else {
                Err(format!(
                    "{name}: line {line}, column {label}: must be finite, got {text}"
                ))
            }
        };
        let v: Vec<f64> = required
            .iter()
            .zip(REQUIRED)
            .map(|(&c, l)| field(c, l))
            .collect::<Result<_, _>>()?;
        let force = match has_force {
            true => [
                field(optional[0].unwrap_or(0), "fex")?,
                field(optional[1].unwrap_or(0), "fey")?,
                field(optional[2].unwrap_or(0), "fez")?,
            ],
            false => [0.0; 3],
        };
        rows.push(Row {
            time: v[0],
            pose: PoseInput {
                position: [v[1], v[2], v[3]],
                velocity: [v[4], v[5], v[6]],
                acceleration: [v[7], v[8], v[9]],
                external_force: force,
            },
        });
    }
    if rows.is_empty() {
        return Err(format!("{name}: no data rows"));
    }
    Ok((rows, has_force))
}

/// Appends `,value` in the shortest round-trip form (ryu): reading it back loses nothing.
fn push_number(line: &mut String, value: f64) {
    line.push(',');
    line.push_str(ryu::Buffer::new().format(value));
}

/// One output line: the input columns, then [`RESULT_COLUMNS`], zeros where the pose is
/// infeasible (`feasible` = 0 says so).
fn output_line(row: &Row, report: &PoseReport, has_force: bool, line: &mut String) {
    let p = &row.pose;
    line.push_str(ryu::Buffer::new().format(row.time));
    for &value in p.position.iter().chain(&p.velocity).chain(&p.acceleration) {
        push_number(line, value);
    }
    if has_force {
        for value in p.external_force {
            push_number(line, value);
        }
    }
    let s = &report.stability;
    match &report.distribution {
        Some(d) => {
            line.push_str(if s.flags.infeasible { ",0" } else { ",1" });
            for pick in [
                |c: &cablestab::CableState| c.tension_effector,
                |c: &cablestab::CableState| c.tension_pulley,
                |c: &cablestab::CableState| c.horizontal_force,
                |c: &cablestab::CableState| c.length,
                |c: &cablestab::CableState| c.sag,
            ] {
                for cable in &d.cables {
                    push_number(line, pick(cable));
                }
            }
        }
        None => line.push_str(&",0".repeat(21)),
    }
    let f = &s.factors;
    for value in [
        s.omega_s,
        s.velocity_factor,
        s.omega_d,
        f.tension_horizontal,
        f.position_horizontal,
        f.tension_vertical,
        f.position_vertical,
    ] {
        push_number(line, value);
    }
    match &report.distribution {
        Some(d) => {
            push_number(line, d.residual);
            line.push_str(&format!(",{}", d.iterations));
        }
        None => line.push_str(",0,0"),
    }
    line.push('\n');
}

pub fn run(args: Args) -> Result<(), String> {
    let context = StabilityContext::new(args.robot.robot()?, args.robot.model).map_err(|e| e.to_string())?;
    let (rows, has_force) = read_rows(&args.input)?;
    // Solve and format in parallel chunks; each chunk is one string of CSV lines.
    let chunks: Vec<(String, usize)> = rows
        .par_chunks(CHUNK)
        .enumerate()
        .map(|(chunk, rows)| {
            let mut warm = TrajectoryWarmStart::default();
            let mut text = String::with_capacity(rows.len() * 512);
            let mut infeasible = 0;
            for (i, row) in rows.iter().enumerate() {
                let report = context
                    .evaluate_along(&row.pose, &mut warm)
                    .map_err(|e| format!("{}: line {}: {e}", args.input.display(), chunk * CHUNK + i + 2))?;
                infeasible += usize::from(!report.feasible() || report.stability.flags.infeasible);
                output_line(row, &report, has_force, &mut text);
            }
            Ok((text, infeasible))
        })
        .collect::<Result<Vec<_>, String>>()?;

    let mut header: Vec<&str> = REQUIRED.to_vec();
    if has_force {
        header.extend(OPTIONAL);
    }
    header.extend(RESULT_COLUMNS);
    let failed = |e: std::io::Error| format!("{}: {e}", args.output.display());
    let file = std::fs::File::create(&args.output).map_err(failed)?;
    let mut out = std::io::BufWriter::new(file);
    writeln!(out, "{}", header.join(",")).map_err(failed)?;
    let mut infeasible = 0;
    for (text, count) in &chunks {
        out.write_all(text.as_bytes()).map_err(failed)?;
        infeasible += count;
    }
    out.flush().map_err(failed)?;
    if args.json {
        out!(
            "{}",
            serde_json::json!({"rows": rows.len(), "infeasible": infeasible, "output": args.output, "model": context.model(), "midline_top": context.midline_top()})
        );
    } else {
        out!(
            "{} poses ({} cables), {} infeasible, written to {}",
            rows.len(),
            context.model().name(),
            infeasible,
            args.output.display()
        );
    }
    Ok(())
}
