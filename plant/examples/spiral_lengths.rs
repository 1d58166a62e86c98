//! The feed-forward of the paper's spiral as an fmpy input table
//! ([`cablestab_plant_fmu::feedforward`]).
//!
//! `cargo run --release -p cablestab-plant-fmu --example spiral_lengths -- STEP STOP`
//! prints `time,L0_1,L0_2,L0_3,L0_4,x_ref,y_ref,z_ref,vx_ref,vy_ref,vz_ref` every
//! STEP s from 0 to STOP s (default 0.01 and 10).

use cablestab_plant_fmu::feedforward::spiral_lengths;

fn main() -> Result<(), String> {
    let mut args = std::env::args()
        .skip(1)
        .map(|a| a.parse::<f64>().map_err(|e| format!("{a}: {e}")));
    let step = args.next().transpose()?.unwrap_or(0.01);
    let stop = args.next().transpose()?.unwrap_or(10.0);
    println!("time,L0_1,L0_2,L0_3,L0_4,x_ref,y_ref,z_ref,vx_ref,vy_ref,vz_ref");
    for s in spiral_lengths(step, stop)? {
        let row: Vec<String> = [s.time]
            .iter()
            .chain(&s.lengths)
            .chain(&s.position)
            .chain(&s.velocity)
            .map(|v| v.to_string())
            .collect();
        println!("{}", row.join(","));
    }
    Ok(())
}
