//! `cablestab map`: feasibility and a quantity (Omega_s, f_min or the largest tension)
//! over an x-y grid.

use std::path::PathBuf;

use cablestab::workspace::{workspace_map, MapQuantity, WorkspaceGrid};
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
    /// What the map shows: the static stability index, the lowest natural frequency with
    /// the winches locked (Hz), or the largest cable tension (N).
    #[arg(long, default_value = "omega_s", value_parser = quantity_parser())]
    quantity: MapQuantity,
    /// Directory for map.csv and map.svg.
    #[arg(long = "output", alias = "out", value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print JSON (the whole map) instead of a summary.
    #[arg(long)]
    json: bool,
}

/// The quantities by name; clap lists them in `--help` and in its error.
fn quantity_parser() -> impl clap::builder::TypedValueParser<Value = MapQuantity> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(MapQuantity::ALL.map(MapQuantity::name))
        .try_map(|text| text.parse::<MapQuantity>())
}

/// How a quantity is named in the summary and the figure's title.
fn label(quantity: MapQuantity) -> &'static str {
    match quantity {
        MapQuantity::OmegaS => "Omega_s",
        MapQuantity::FMin => "f_min",
        MapQuantity::MaxTension => "largest tension",
    }
}

pub fn run(args: Args) -> Result<(), String> {
    let robot = args.robot.robot()?;
    let quantity = args.quantity;
    if quantity == MapQuantity::FMin
        && args.robot.model == cablestab::CableModel::Straight
        && robot.spec().cable_stiffness.is_none()
    {
        return Err(
            "--quantity f_min: straight inextensible cables hold the end-effector rigidly \
                    and have no natural frequency; give --cable-stiffness or use --model catenary"
                .into(),
        );
    }
    let grid = WorkspaceGrid::over_frame(&robot, args.z, args.nx, args.ny);
    let context = StabilityContext::new(robot, args.robot.model).map_err(|e| e.to_string())?;
    let map = workspace_map(&context, &grid).map_err(|e| e.to_string())?;
    let feasible: Vec<f64> = map
        .cells
        .iter()
        .filter(|c| c.feasible)
        .map(|c| quantity.of(c))
        .collect();
    let unit = match quantity.unit() {
        "1" => String::new(),
        unit => format!(" {unit}"),
    };
    if let Some(dir) = &args.out {
        let mut csv = format!("x,y,feasible,{}\n", quantity.name());
        for c in &map.cells {
            csv += &format!("{},{},{},{}\n", c.x, c.y, u8::from(c.feasible), quantity.of(c));
        }
        write_file(dir, "map.csv", &csv)?;
        let values: Vec<Option<f64>> = map.cells.iter().map(|c| c.feasible.then_some(quantity.of(c))).collect();
        let title = format!(
            "{}{} at z = {} m ({} cables; grey: infeasible)",
            label(quantity),
            if unit.is_empty() {
                String::new()
            } else {
                format!(" ({})", unit.trim())
            },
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
            out!("{} from {lo:.6} to {hi:.6}{unit}", label(quantity));
        }
        if let Some(dir) = &args.out {
            out!("wrote {0}/map.csv and {0}/map.svg", dir.display());
        }
    }
    Ok(())
}
