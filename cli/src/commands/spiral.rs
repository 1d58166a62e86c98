//! `cablestab spiral`: the paper's spiral as a pose CSV (the input of `batch`).

use std::path::PathBuf;

use cablestab::trajectory::sample_times;

use crate::config::SpiralArgs;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    spiral: SpiralArgs,
    /// Output CSV (columns t,x,y,z,vx,vy,vz,ax,ay,az).
    #[arg(long)]
    output: PathBuf,
}

pub fn run(args: Args) -> Result<(), String> {
    let spiral = args.spiral.spiral();
    spiral.validate().map_err(|e| e.to_string())?;
    let times = sample_times(args.spiral.duration, args.spiral.samples).map_err(|e| e.to_string())?;
    let mut writer = csv::Writer::from_path(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    writer.write_record(super::pose_header()).map_err(|e| e.to_string())?;
    for t in times {
        writer
            .write_record(super::pose_row(t, &spiral.pose(t)))
            .map_err(|e| e.to_string())?;
    }
    writer.flush().map_err(|e| e.to_string())?;
    out!(
        "{} poses of the paper's spiral written to {}",
        args.spiral.samples,
        args.output.display()
    );
    Ok(())
}
