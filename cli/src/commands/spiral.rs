//! `cablestab spiral`: the paper's spiral as a pose CSV (the input of `batch`).

use std::io::Write;
use std::path::PathBuf;

use cablestab::pose_columns;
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
    let failed = |e: std::io::Error| format!("{}: {e}", args.output.display());
    let mut writer = std::io::BufWriter::new(std::fs::File::create(&args.output).map_err(failed)?);
    writer
        .write_all(pose_columns::motion_header().as_bytes())
        .map_err(failed)?;
    for t in times {
        let line = pose_columns::motion_line(t, &spiral.pose(t));
        writer.write_all(line.as_bytes()).map_err(failed)?;
    }
    writer.flush().map_err(failed)?;
    out!(
        "{} poses of the paper's spiral written to {}",
        args.spiral.samples,
        args.output.display()
    );
    Ok(())
}
