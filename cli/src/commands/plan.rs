//! `cablestab plan`: the fastest safe plan along a path (docs/SPEC.md section 15).
//!
//! Writes, into `--output DIR`: `plan.csv` (the plan's poses in `batch`'s input
//! format), `profile.csv` (each grid point's speed beside its limit curve and the
//! binding of the interval that starts there), `winches.csv` (the winch lengths
//! `time,L0_1..L0_4`, an fmpy input file for the plant) and `plan.svg`. Every file is
//! written beside its name and renamed once all are written, so a failed run leaves
//! none of them.

use std::path::{Path as FsPath, PathBuf};

use cablestab::plan::{files, plan, Curve, Path, Plan, PlanLimits, PlanOptions};
use cablestab::trajectory::Spiral;
use cablestab::PoseEvaluator;

use crate::config::{to_json, RobotArgs};
use crate::plots::{self, Series};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Waypoints: a CSV with columns x,y,z (m).
    #[arg(
        long,
        value_name = "path.csv",
        required_unless_present = "spiral",
        conflicts_with = "spiral"
    )]
    path: Option<PathBuf>,
    /// Plan along the paper's spiral (10 s of docs/SPEC.md section 5) instead of a file.
    #[arg(long)]
    spiral: bool,
    /// How the path goes through its waypoints: a smooth natural cubic spline, or
    /// straight segments with a stop at every corner.
    #[arg(long, default_value = "spline", value_parser = ["spline", "polyline"])]
    curve: String,
    /// Largest acceleration |a|, m/s^2.
    #[arg(long, allow_negative_numbers = true)]
    a_max: f64,
    /// Largest speed |v|, m/s (default: the robot's speed_max).
    #[arg(long, allow_negative_numbers = true)]
    v_max: Option<f64>,
    /// Largest jerk |da/dt| between grid points, m/s^3 (default: not bounded). A pass
    /// after the time-optimal plan slows it where the jerk is above (docs/SPEC.md
    /// section 15.7): within the bound, not time-optimal; the summary gives the
    /// duration without the bound.
    #[arg(long, allow_negative_numbers = true)]
    j_max: Option<f64>,
    /// Speed at the start, m/s.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    start_speed: f64,
    /// Speed at the end, m/s.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    end_speed: f64,
    /// Grid points along the path.
    #[arg(long, default_value_t = 200)]
    points: usize,
    /// Poses per grid interval in plan.csv and winches.csv.
    #[arg(long, default_value_t = 1)]
    per_interval: usize,
    /// Directory for plan.csv, profile.csv, winches.csv and plan.svg.
    #[arg(long = "output", alias = "out", value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print a JSON summary instead of a table.
    #[arg(long)]
    json: bool,
}

/// Reads the waypoints of a CSV with columns x,y,z; messages name the file and line.
fn read_waypoints(file: &FsPath) -> Result<Vec<[f64; 3]>, String> {
    let name = file.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(file)
        .map_err(|e| format!("{name}: {e}"))?;
    let headers = reader.headers().map_err(|e| format!("{name}: {e}"))?.clone();
    let column = |axis: &str| {
        headers
            .iter()
            .position(|h| h == axis)
            .ok_or_else(|| format!("{name}: missing column {axis:?} (need x,y,z)"))
    };
    let columns = [column("x")?, column("y")?, column("z")?];
    let mut points = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let record = record.map_err(|e| format!("{name}: line {line}: {e}"))?;
        let mut point = [0.0; 3];
        for ((slot, &c), axis) in point.iter_mut().zip(&columns).zip(["x", "y", "z"]) {
            let text = record.get(c).unwrap_or("");
            *slot = text
                .parse::<f64>()
                .map_err(|_| format!("{name}: line {line}, column {axis}: {text:?} is not a number"))?;
        }
        points.push(point);
    }
    Ok(points)
}

pub fn run(args: Args) -> Result<(), String> {
    let context = PoseEvaluator::new(args.robot.robot()?, args.robot.model).map_err(|e| e.to_string())?;
    let path = match &args.path {
        Some(file) => {
            let curve: Curve = args.curve.parse().map_err(|e: cablestab::InputError| e.to_string())?;
            let waypoints = read_waypoints(file)?;
            Path::through(context.robot(), &waypoints, curve).map_err(|e| format!("{}: {e}", file.display()))?
        }
        None => Path::spiral(Spiral::default(), 10.0).map_err(|e| e.to_string())?,
    };
    let limits = PlanLimits {
        v_max: args.v_max.unwrap_or(context.robot().spec().speed_max),
        start_speed: args.start_speed,
        end_speed: args.end_speed,
        jerk_max: args.j_max,
        ..PlanLimits::new(&context, args.a_max)
    };
    let options = PlanOptions {
        points: args.points,
        ..PlanOptions::default()
    };
    if !(1..=1000).contains(&args.per_interval) {
        return Err(format!(
            "--per-interval: must be between 1 and 1000, got {}",
            args.per_interval
        ));
    }
    let plan = plan(&context, &path, &limits, &options).map_err(|e| flag_names(&e.to_string()))?;
    if let Some(dir) = &args.out {
        write_outputs(dir, &context, &plan, &limits, args.per_interval)?;
    }
    summarise(&args, &plan);
    Ok(())
}

/// The core's field names (`plan.a_max`) as the command's flags (`--a-max`).
fn flag_names(message: &str) -> String {
    let mut text = message.to_string();
    for field in ["a_max", "v_max", "omega_min", "start_speed", "end_speed", "points"] {
        text = text.replace(&format!("plan.{field}"), &format!("--{}", field.replace('_', "-")));
    }
    text.replace("plan.jerk_max", "--j-max")
}

fn summarise(args: &Args, plan: &Plan) {
    let segments = plan.segments();
    if args.json {
        let summary = serde_json::json!({
            "duration": plan.duration,
            "points": plan.grid.len(),
            "evaluations": plan.evaluations,
            "jerk": plan.jerk,
            "segments": segments,
        });
        out!("{}", to_json(&summary).unwrap_or_default());
        return;
    }
    let top = plan.grid.iter().map(|g| g.speed).fold(0.0, f64::max);
    out!(
        "plan: {:.3} s over {} grid points, top speed {top:.3} m/s",
        plan.duration,
        plan.grid.len()
    );
    if let Some(jerk) = &plan.jerk {
        out!(
            "jerk: largest {:.4} m/s^3 (without the bound {:.4} m/s^3 in {:.3} s)",
            jerk.largest_jerk,
            jerk.unbounded_jerk,
            jerk.unbounded_duration
        );
    }
    out!(
        "{:>10} {:>10} {:>10} {:>10}  binding",
        "t from",
        "t to",
        "s from",
        "s to"
    );
    for segment in &segments {
        out!(
            "{:>10.3} {:>10.3} {:>10.3} {:>10.3}  {}",
            segment.t[0],
            segment.t[1],
            segment.s[0],
            segment.s[1],
            segment.binding
        );
    }
    if let Some(dir) = &args.out {
        out!(
            "wrote {0}/plan.csv, {0}/profile.csv, {0}/winches.csv and {0}/plan.svg",
            dir.display()
        );
    }
}

/// Writes the four outputs beside their names, then renames them all.
fn write_outputs(
    dir: &FsPath,
    context: &PoseEvaluator,
    plan: &Plan,
    limits: &PlanLimits,
    per_interval: usize,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let poses = files::poses_csv(plan, per_interval);
    let profile = files::profile_csv(plan);
    let winches = files::winches_csv(plan, context, per_interval).map_err(|e| e.to_string())?;
    let files = [("plan.csv", poses), ("profile.csv", profile), ("winches.csv", winches)];
    let partial = |name: &str| dir.join(format!("{name}.partial"));
    let result = (|| {
        for (name, text) in &files {
            std::fs::write(partial(name), text).map_err(|e| format!("{}: {e}", partial(name).display()))?;
        }
        plot(&partial("plan.svg"), plan, limits)
    })();
    let names = ["plan.csv", "profile.csv", "winches.csv", "plan.svg"];
    if let Err(e) = result {
        for name in names {
            let _ = std::fs::remove_file(partial(name));
        }
        return Err(e);
    }
    for name in names {
        std::fs::rename(partial(name), dir.join(name)).map_err(|e| format!("{}: {e}", dir.join(name).display()))?;
    }
    Ok(())
}

/// The speed profile beside its limit curve and v_max, against the path parameter.
fn plot(file: &FsPath, plan: &Plan, limits: &PlanLimits) -> Result<(), String> {
    let speed = plan.grid.iter().map(|g| (g.s, g.speed)).collect();
    let limit = plan.grid.iter().map(|g| (g.s, g.speed_limit)).collect();
    let v_max = vec![(0.0, limits.v_max), (plan.path().length(), limits.v_max)];
    plots::line_chart(
        file,
        &format!("speed along the path: {:.3} s", plan.duration),
        "path parameter s",
        "speed [m/s]",
        &[
            Series {
                name: "plan",
                points: speed,
            },
            Series {
                name: "limit curve",
                points: limit,
            },
            Series {
                name: "v_max",
                points: v_max,
            },
        ],
    )
}
