//! `cablestab pose`: one pose.

use cablestab::sensitivity::DetailedReport;
use cablestab::speed_limit::SpeedLimit;
use cablestab::{PoseEvaluator, PoseInput, PoseReport};

use crate::config::{to_json, RobotArgs};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Position x, m.
    #[arg(long, allow_negative_numbers = true)]
    x: f64,
    /// Position y, m.
    #[arg(long, allow_negative_numbers = true)]
    y: f64,
    /// Position z, m.
    #[arg(long, allow_negative_numbers = true)]
    z: f64,
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, help = "Velocity x, m/s")]
    vx: f64,
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, help = "Velocity y, m/s")]
    vy: f64,
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, help = "Velocity z, m/s")]
    vz: f64,
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        help = "Acceleration x, m/s^2"
    )]
    ax: f64,
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        help = "Acceleration y, m/s^2"
    )]
    ay: f64,
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        help = "Acceleration z, m/s^2"
    )]
    az: f64,
    #[command(flatten)]
    external_force: super::ExternalForceArgs,
    #[command(flatten)]
    path: super::PathArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let context = PoseEvaluator::new(args.robot.robot()?, args.robot.model).map_err(|e| e.to_string())?;
    let pose = PoseInput {
        position: [args.x, args.y, args.z],
        velocity: [args.vx, args.vy, args.vz],
        acceleration: [args.ax, args.ay, args.az],
        external_force: args.external_force.vector(),
    };
    let motion = args.path.motion(pose.external_force)?;
    let report = context.evaluate(&pose, None).map_err(|e| e.to_string())?;
    let limit = match &motion {
        Some(motion) => {
            Some(SpeedLimit::at(&context, pose.position, motion).map_err(|e| super::speed_limit_message(&e))?)
        }
        None => None,
    };
    if args.json {
        let detailed = DetailedReport::new(context.robot(), context.model(), &pose, &report);
        let mut value = serde_json::to_value(&detailed).map_err(|e| format!("JSON output: {e}"))?;
        if let (Some(limit), Some(object)) = (&limit, value.as_object_mut()) {
            object.insert(
                "speed_limit".into(),
                serde_json::to_value(limit).map_err(|e| format!("JSON output: {e}"))?,
            );
        }
        out!("{}", to_json(&value)?);
    } else {
        out_raw!("{}", table(&report, &context));
        if let Some(limit) = &limit {
            out!("{}", super::speed_limit_line(limit));
        }
    }
    Ok(())
}

fn table(report: &PoseReport, context: &PoseEvaluator) -> String {
    let midline_top = context.midline_top();
    // Straight inextensible cables hold P rigidly: no stiffness, no f_min (SPEC 12.4).
    let rigid = report.model == cablestab::CableModel::Straight && context.robot().spec().cable_stiffness.is_none();
    let mut out = String::new();
    let p = report.pose.position;
    out += &format!(
        "pose ({}, {}, {}) m, |v| = {:.4} m/s, {} cables, z_M = {midline_top:.3} m\n",
        p[0],
        p[1],
        p[2],
        report.pose.speed(),
        report.model.name()
    );
    match (&report.distribution, &report.infeasibility) {
        (Some(d), _) => {
            out += "cable    T_P [N]     T_B [N]     H [N]     L [m]    sag [m]  sag/span    L0 [m] stretch [mm]\n";
            for (i, c) in d.cables.iter().enumerate() {
                // The winch length and stretch (0 in the record when not computed).
                let (l0, stretch) = report
                    .real_cables
                    .as_ref()
                    .map_or((0.0, 0.0), |r| (r.unstrained_lengths[i], r.stretches[i]));
                out += &format!(
                    "{:>5} {:>10.4} {:>11.4} {:>9.4} {:>9.4} {:>9.4} {:>9.5} {:>9.4} {:>12.3}\n",
                    i + 1,
                    c.tension_effector,
                    c.tension_pulley,
                    c.horizontal_force,
                    c.length,
                    c.sag,
                    c.sag_ratio,
                    l0,
                    stretch * 1e3
                );
            }
            let interval = d
                .lambda_interval
                .map_or_else(String::new, |[lo, hi]| format!(" in [{lo:.4}, {hi:.4}]"));
            out += &format!(
                "residual {:.2e}, lambda {:.4}{interval}, {} iterations\n",
                d.residual, d.lambda, d.iterations
            );
        }
        (None, Some(why)) => out += &format!("{why}\n"),
        (None, None) => {}
    }
    if report.distribution.is_some() {
        out += &match report.real_cables.as_ref().and_then(|r| r.lowest_frequency) {
            Some(f) => format!("f_min {f:.4} Hz (lowest natural frequency, winches locked)\n"),
            None if rigid && report.real_cables.is_some() => {
                "f_min: none (straight inextensible cables hold P rigidly)\n".to_string()
            }
            None => match &report.real_cables_failure {
                Some(why) => format!("winch lengths and f_min not computed: {why}\n"),
                None => "f_min: none (the stiffness is not positive definite: unstable)\n".to_string(),
            },
        };
    }
    let s = &report.stability;
    if !s.flags.stable {
        out += "stability: none (infeasible at P or at its midline point Q): Omega_s = Omega_d = 0\n";
    } else {
        let f = &s.factors;
        out += &format!(
            "R_Th {:.6}  R_sh {:.6}  R_Tv {:.6}  R_sv {:.6}\nOmega_s {:.6}  f(v) {:.6}  Omega_d {:.6}\n",
            f.tension_horizontal,
            f.position_horizontal,
            f.tension_vertical,
            f.position_vertical,
            s.omega_s,
            s.velocity_factor,
            s.omega_d
        );
        out += &format!(
            "margin {:.6} (omega_min {}){}\n",
            s.margin,
            context.robot().spec().omega_min,
            if s.flags.within_margin {
                ""
            } else {
                ", not within the margin"
            }
        );
    }
    if s.flags.speed_exceeded {
        out += "warning: |v| exceeds v_max, f(v) clamped at 0\n";
    }
    if s.flags.index_outside_unit {
        out += "note: the index lies outside [0, 1]\n";
    }
    out
}
