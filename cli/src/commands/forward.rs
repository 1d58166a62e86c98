//! `cablestab forward`: forward statics, the pose for given winch lengths
//! (docs/SPEC.md section 12.3).

use cablestab::forward::{forward_statics, ForwardInput, ForwardSolution};
use cablestab::Robot;

use crate::config::{to_json, RobotArgs};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Unstrained cable lengths L0_1..L0_4, m, comma-separated.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, required = true)]
    lengths: Vec<f64>,
    #[command(flatten)]
    external_force: super::ExternalForceArgs,
    /// Where Newton starts, x,y,z in m (default: below the pulleys, where the cables reach).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    guess: Option<Vec<f64>>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let lengths: [f64; 4] = args.lengths.as_slice().try_into().map_err(|_| {
        format!(
            "--lengths: expected 4 comma-separated lengths, got {}",
            args.lengths.len()
        )
    })?;
    let guess = match &args.guess {
        None => None,
        Some(g) => Some(
            <[f64; 3]>::try_from(g.as_slice())
                .map_err(|_| format!("--guess: expected x,y,z, got {} numbers", g.len()))?,
        ),
    };
    let robot = args.robot.robot()?;
    let input = ForwardInput {
        lengths,
        external_force: args.external_force.vector(),
        guess,
    };
    let solution = forward_statics(&robot, args.robot.model, &input).map_err(|e| e.to_string())?;
    if args.json {
        out!("{}", to_json(&solution)?);
    } else {
        out_raw!("{}", table(&solution, &robot));
    }
    Ok(())
}

fn table(solution: &ForwardSolution, robot: &Robot) -> String {
    let p = solution.position;
    let stiffness = match robot.spec().cable_stiffness {
        Some(ea) => format!("EA = {ea} N"),
        None => "inextensible".to_string(),
    };
    let mut out = format!(
        "forward statics, {} cables, {stiffness}\nposition ({:.6}, {:.6}, {:.6}) m, residual {:.2e}, {} iterations{}\n",
        solution.model.name(),
        p[0],
        p[1],
        p[2],
        solution.residual,
        solution.iterations,
        if solution.continued { " (continuation)" } else { "" }
    );
    out += "cable  state    T_P [N]     T_B [N]     H [N]  stretch [m]\n";
    for (i, c) in solution.cables.iter().enumerate() {
        out += &format!(
            "{:>5}  {:<5} {:>10.4} {:>11.4} {:>9.4} {:>12.6}\n",
            i + 1,
            if c.taut { "taut" } else { "slack" },
            c.tension_effector,
            c.tension_pulley,
            c.horizontal_force,
            c.stretch
        );
    }
    out += &match &solution.stiffness {
        None => "stiffness: rigid (straight inextensible cables, winches locked)\n".to_string(),
        Some(k) => match k.frequencies {
            Some(f) => format!(
                "stable, stiffness eigenvalues [{:.4}, {:.4}, {:.4}] N/m, frequencies [{:.4}, {:.4}, {:.4}] Hz, f_min = {:.4} Hz\n",
                k.eigenvalues[0], k.eigenvalues[1], k.eigenvalues[2], f[0], f[1], f[2], f[0]
            ),
            None => format!(
                "UNSTABLE: the stiffness is not positive definite (eigenvalues [{:.4}, {:.4}, {:.4}] N/m)\n",
                k.eigenvalues[0], k.eigenvalues[1], k.eigenvalues[2]
            ),
        },
    };
    out
}
