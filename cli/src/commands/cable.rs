//! `cablestab cable`: the single-cable calculator (docs/SPEC.md section 7).

use cablestab::single_cable::{solve_cable, CableGiven};

use crate::config::to_json;

#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("given").required(true).args(["horizontal_force", "length"])))]
pub struct Args {
    /// Horizontal span l, m.
    #[arg(long, allow_negative_numbers = true)]
    span: f64,
    /// Rise c of the upper end over the lower end, m.
    #[arg(long, allow_negative_numbers = true)]
    rise: f64,
    /// Weight per metre w, N/m.
    #[arg(long, allow_negative_numbers = true)]
    weight: f64,
    /// Horizontal force H, N.
    #[arg(long, allow_negative_numbers = true)]
    horizontal_force: Option<f64>,
    /// Cable length L, m (H is solved for).
    #[arg(long, allow_negative_numbers = true)]
    length: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let given = match (args.horizontal_force, args.length) {
        (Some(h), _) => CableGiven::HorizontalForce(h),
        (None, Some(l)) => CableGiven::Length(l),
        (None, None) => return Err("give --horizontal-force or --length".into()),
    };
    let cable = solve_cable(args.span, args.rise, args.weight, given).map_err(|e| e.to_string())?;
    if args.json {
        out!("{}", to_json(&cable)?);
    } else {
        out!("horizontal force H   {:.6} N", cable.horizontal_force);
        out!("length L             {:.6} m", cable.length);
        out!(
            "sag d                {:.6} m (sag/span {:.6})",
            cable.sag,
            cable.sag_ratio
        );
        out!(
            "tension low end T_P  {:.6} N, slope {:.6}",
            cable.tension_effector,
            cable.slope_effector
        );
        out!(
            "tension high end T_B {:.6} N, slope {:.6}",
            cable.tension_pulley,
            cable.slope_pulley
        );
    }
    Ok(())
}
