//! `cablestab map`: feasibility and Omega_s over an x-y grid.

use std::path::PathBuf;

use cablestab::workspace::{workspace_map, WorkspaceGrid};
use cablestab::StabilityContext;

use crate::config::{to_json, write_file, RobotArgs};
use crate::plots;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Height of the plane, m.
    #[arg(long, allow_negative_numbers = true)]
    z: f64,
    /// Grid points along x.
    #[arg(long, default_value_t = 101)]
    nx: usize,
    /// Grid points along y.
    #[arg(long, default_value_t = 91)]
    ny: usize,
    /// Directory for map.csv and map.svg.
    #[arg(long = "output", alias = "out", value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print JSON (the whole map) instead of a summary.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let robot = args.robot.robot()?;
    let grid = WorkspaceGrid::over_frame(&robot, args.z, args.nx, args.ny);
    let context = StabilityContext::new(robot, args.robot.model).map_err(|e| e.to_string())?;
    let map = workspace_map(&context, &grid).map_err(|e| e.to_string())?;
    let feasible: Vec<f64> = map.cells.iter().filter(|c| c.feasible).map(|c| c.omega_s).collect();
    if let Some(dir) = &args.out {
        let mut csv = String::from("x,y,feasible,omega_s\n");
        for c in &map.cells {
            csv += &format!("{},{},{},{}\n", c.x, c.y, u8::from(c.feasible), c.omega_s);
        }
        write_file(dir, "map.csv", &csv)?;
        let values: Vec<Option<f64>> = map.cells.iter().map(|c| c.feasible.then_some(c.omega_s)).collect();
        let title = format!(
            "Omega_s at z = {} m ({} cables; grey: infeasible)",
            args.z,
            context.model().name()
        );
        plots::heat_map(
            &dir.join("map.svg"),
            &title,
            grid.x_range,
            grid.y_range,
            grid.nx,
            &values,
        )?;
    }
    if args.json {
        out!("{}", to_json(&map)?);
    } else {
        let (lo, hi) = feasible
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        out!(
            "{} x {} cells at z = {} m ({} cables): {} feasible ({:.1} %)",
            grid.nx,
            grid.ny,
            args.z,
            context.model().name(),
            feasible.len(),
            100.0 * feasible.len() as f64 / map.cells.len() as f64
        );
        if !feasible.is_empty() {
            out!("Omega_s from {lo:.6} to {hi:.6}");
        }
        if let Some(dir) = &args.out {
            out!("wrote {0}/map.csv and {0}/map.svg", dir.display());
        }
    }
    Ok(())
}
