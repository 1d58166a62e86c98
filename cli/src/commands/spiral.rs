//! `cablestab spiral`: the paper's spiral as a pose CSV (the input of `batch`).

use std::path::PathBuf;

use cablestab::trajectory::{sample_times, Spiral};

#[derive(clap::Args)]
pub struct Args {
    /// Vertical acceleration a, m/s^2.
    #[arg(long, default_value_t = -0.2, allow_negative_numbers = true)]
    accel: f64,
    /// Duration, s.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    duration: f64,
    /// Samples including both ends.
    #[arg(long, default_value_t = 1001)]
    samples: usize,
    /// Output CSV (columns t,x,y,z,vx,vy,vz,ax,ay,az).
    #[arg(long)]
    output: PathBuf,
}

pub fn run(args: Args) -> Result<(), String> {
    let spiral = Spiral {
        acceleration: args.accel,
        ..Spiral::default()
    };
    spiral.validate().map_err(|e| e.to_string())?;
    let times = sample_times(args.duration, args.samples).map_err(|e| e.to_string())?;
    let mut writer = csv::Writer::from_path(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    writer
        .write_record(["t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"])
        .map_err(|e| e.to_string())?;
    for t in times {
        let p = spiral.pose(t);
        let row: Vec<String> = std::iter::once(t)
            .chain(p.position)
            .chain(p.velocity)
            .chain(p.acceleration)
            .map(|v| v.to_string())
            .collect();
        writer.write_record(&row).map_err(|e| e.to_string())?;
    }
    writer.flush().map_err(|e| e.to_string())?;
    out!(
        "{} poses of the paper's spiral written to {}",
        args.samples,
        args.output.display()
    );
    Ok(())
}
