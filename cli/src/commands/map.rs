//! `cablestab map`: feasibility and a quantity (Omega_s, f_min, the largest tension,
//! Omega_d, the margin or the speed limit) over an x-y grid, at rest or at a velocity.

use std::path::PathBuf;

use cablestab::workspace::{workspace_map_moving, MapMotion, MapQuantity, WorkspaceGrid};
use cablestab::PoseEvaluator;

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
    /// the winches locked (Hz), the largest cable tension (N), the dynamic index
    /// Omega_d = Omega_s f(v) at the velocity, the margin Omega_d - omega_min, or the speed
    /// limit v* along the direction (m/s).
    #[arg(long, default_value = "omega_s", value_parser = quantity_parser())]
    quantity: MapQuantity,
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        help = "Velocity of every cell, x, m/s"
    )]
    vx: f64,
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        help = "Velocity of every cell, y, m/s"
    )]
    vy: f64,
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        help = "Velocity of every cell, z, m/s"
    )]
    vz: f64,
    /// Speed of every cell along --direction, m/s (instead of --vx --vy --vz).
    #[arg(long, allow_negative_numbers = true, requires = "direction", conflicts_with_all = ["vx", "vy", "vz"])]
    speed: Option<f64>,
    /// Direction of motion ux,uy,uz of --speed and of the speed limit (default: the
    /// velocity's).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_name = "UX,UY,UZ")]
    direction: Option<Vec<f64>>,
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
        MapQuantity::OmegaD => "Omega_d",
        MapQuantity::Margin => "margin",
        MapQuantity::SpeedLimit => "speed limit",
    }
}

/// The velocity of the cells and the direction of the speed limit (asked only for the
/// quantity `speed_limit`).
fn motion(args: &Args) -> Result<MapMotion, String> {
    let direction = match &args.direction {
        Some(d) => Some(super::three("--direction", "ux,uy,uz", d)?),
        None => None,
    };
    let mut motion = match (args.speed, direction) {
        (Some(speed), Some(direction)) => MapMotion::with_speed(speed, direction).map_err(|e| match e.field() {
            "speed" => format!("--speed: {e}"),
            _ => format!("--direction: {e}"),
        })?,
        _ => MapMotion {
            velocity: [args.vx, args.vy, args.vz],
            speed_limit_direction: direction,
        },
    };
    if args.quantity != MapQuantity::SpeedLimit {
        motion.speed_limit_direction = None;
    } else if motion.speed_limit_direction.is_none() {
        if motion.velocity == [0.0; 3] {
            return Err("--quantity speed_limit: needs a direction of motion: give --direction or a velocity".into());
        }
        motion.speed_limit_direction = Some(motion.velocity);
    }
    Ok(motion)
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
    let motion = motion(&args)?;
    let grid = WorkspaceGrid::over_frame(&robot, args.z, args.nx, args.ny);
    let context = PoseEvaluator::new(robot, args.robot.model).map_err(|e| e.to_string())?;
    let map = workspace_map_moving(&context, &grid, &motion).map_err(|e| match e.field() {
        f if f.starts_with("pose.velocity") => format!("--vx, --vy, --vz: {e}"),
        f if f.starts_with("direction") => format!("--direction: {e}"),
        _ => e.to_string(),
    })?;
    let stable: Vec<f64> = map.cells.iter().filter(|c| c.stable).map(|c| quantity.of(c)).collect();
    let count = |f: fn(&cablestab::workspace::WorkspaceCell) -> bool| map.cells.iter().filter(|c| f(c)).count();
    let unit = match quantity.unit() {
        "1" => String::new(),
        unit => format!(" {unit}"),
    };
    if let Some(dir) = &args.out {
        let mut csv = format!("x,y,feasible,stable,within_margin,{}\n", quantity.name());
        for c in &map.cells {
            csv += &format!(
                "{},{},{},{},{},{}\n",
                c.x,
                c.y,
                u8::from(c.feasible),
                u8::from(c.stable),
                u8::from(c.within_margin),
                quantity.of(c)
            );
        }
        write_file(dir, "map.csv", &csv)?;
        let values: Vec<Option<f64>> = map.cells.iter().map(|c| c.stable.then_some(quantity.of(c))).collect();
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
        let (lo, hi) = stable.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        let speed = cablestab::PoseInput {
            velocity: motion.velocity,
            ..Default::default()
        }
        .speed();
        let moving = if speed > 0.0 {
            format!(", |v| = {speed:.4} m/s")
        } else {
            String::new()
        };
        let percent = |n: usize| 100.0 * n as f64 / map.cells.len() as f64;
        let (feasible, within) = (count(|c| c.feasible), count(|c| c.within_margin));
        out!(
            "{} x {} cells at z = {} m{moving} ({} cables): {} feasible ({:.1} %), {} stable, {} within the margin ({:.1} %)",
            grid.nx,
            grid.ny,
            args.z,
            context.model().name(),
            feasible,
            percent(feasible),
            stable.len(),
            within,
            percent(within)
        );
        if !stable.is_empty() {
            out!("{} from {lo:.6} to {hi:.6}{unit}", label(quantity));
        }
        if let Some(dir) = &args.out {
            out!("wrote {0}/map.csv and {0}/map.svg", dir.display());
        }
    }
    Ok(())
}
