//! The plan's three tables as text, the same in every door that writes them
//! (`cablestab plan --output`, the page's downloads): `plan.csv`, the poses in
//! `cablestab batch`'s input format; `profile.csv`, each grid point's speed beside its
//! limit curve and the binding of the interval that starts there (docs/SPEC.md
//! section 15.5); `winches.csv`, the unstrained cable lengths of section 12 as an fmpy
//! input table. Every number is in Rust's shortest round-trip form, so a reader gets
//! the same bits back.

use super::{Plan, WinchError};
use crate::evaluation::PoseEvaluator;
use crate::pose_columns::{self, number_line};

/// `plan.csv`: [`Plan::poses`] with `per_interval` poses per grid interval.
pub fn poses_csv(plan: &Plan, per_interval: usize) -> String {
    let mut text = pose_columns::motion_header();
    for (t, pose) in plan.poses(per_interval) {
        text += &pose_columns::motion_line(t, &pose);
    }
    text
}

/// `profile.csv`: per grid point `s,t,x,y,z,speed,speed_limit,phase,limit`.
pub fn profile_csv(plan: &Plan) -> String {
    let mut text = String::from("s,t,x,y,z,speed,speed_limit,phase,limit\n");
    for g in &plan.grid {
        let numbers = number_line([
            g.s,
            g.t,
            g.position[0],
            g.position[1],
            g.position[2],
            g.speed,
            g.speed_limit,
        ]);
        text += &format!("{},{},{}\n", numbers.trim_end(), g.binding.phase, g.binding.limit);
    }
    text
}

/// `winches.csv`: `time,L0_1,L0_2,L0_3,L0_4` ([`Plan::winch_lengths`]).
pub fn winches_csv(plan: &Plan, context: &PoseEvaluator, per_interval: usize) -> Result<String, WinchError> {
    let mut text = String::from("time,L0_1,L0_2,L0_3,L0_4\n");
    for (t, lengths) in plan.winch_lengths(context, per_interval)? {
        text += &number_line(std::iter::once(t).chain(lengths));
    }
    Ok(text)
}
