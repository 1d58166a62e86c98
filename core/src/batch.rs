//! Many poses at once: the pose record of every pose (docs/SPEC.md section 11), in
//! parallel chunks, each chunk warm-started along itself.
//!
//! The catenary optimum is unique, so the warm start changes results only at round-off
//! level; fixing the chunk length [`CHUNK`] fixes the chunk boundaries, so a batch gives
//! the same bits however many threads run it. A pose that cannot be evaluated (directly
//! under a pulley, a non-finite number) becomes a row of [`record::UNEVALUATED`] zeros
//! with its reason, as in every door.

use crate::error::InputError;
use crate::evaluation::{PoseEvaluator, PoseReport};
use crate::pose::PoseInput;
use crate::record::{self, COLUMN_COUNT};
use crate::trajectory::TrajectoryWarmStart;

/// Poses of one warm-started run, the same in every door that evaluates many poses
/// (`cablestab batch`, Python's `evaluate`), so that they give the same bits. A cold
/// start costs about two warm rows, so longer chunks gain nothing measurable.
pub const CHUNK: usize = 1024;

/// Evaluates `poses` in order, each warm-started from the one before, and hands
/// `row(i, values, reason)` the record of pose `i` ([`record::values`]) and its reason
/// ([`record::reason`]) as text, `None` when nothing is zeroed or clamped.
pub fn run_warm(
    context: &PoseEvaluator,
    poses: &[PoseInput],
    mut row: impl FnMut(usize, [f64; COLUMN_COUNT], Option<String>),
) {
    let speed_max = context.robot().spec().speed_max;
    evaluate_warm(context, poses, |i, evaluation| {
        let why = record::reason(evaluation, speed_max).map(|r| r.to_string());
        row(i, record::values(evaluation), why);
    });
}

/// Evaluates `poses` in order, each warm-started from the one before (the warm start
/// of [`run_warm`]), and hands `each(i, evaluation)` the report of pose `i` or why it
/// could not be evaluated: for a door that reads more off one solve than the record.
pub fn evaluate_warm(
    context: &PoseEvaluator,
    poses: &[PoseInput],
    mut each: impl FnMut(usize, Result<&PoseReport, &InputError>),
) {
    let mut warm = TrajectoryWarmStart::default();
    for (i, pose) in poses.iter().enumerate() {
        let evaluation = context.evaluate_along(pose, &mut warm);
        each(i, evaluation.as_ref());
    }
}

/// The records of many poses, column by column.
#[derive(Debug, Clone, PartialEq)]
pub struct Records {
    /// One vector per column of [`record::COLUMNS`], in its order, one value per pose.
    pub columns: Vec<Vec<f64>>,
    /// Per pose, why its record has zeros or a clamped f(v) (`None`: nothing).
    pub reasons: Vec<Option<String>>,
}

/// The records of `poses`: chunks of [`CHUNK`] poses run in parallel (with the
/// `parallel` feature, on rayon's current pool), each a [`run_warm`].
pub fn records(context: &PoseEvaluator, poses: &[PoseInput]) -> Records {
    let n = poses.len();
    let mut columns = vec![vec![0.0; n]; COLUMN_COUNT];
    let mut reasons = vec![None; n];
    // Each chunk gets its own slice of every column, so the chunks write in parallel.
    let mut column_chunks: Vec<_> = columns.iter_mut().map(|c| c.chunks_mut(CHUNK)).collect();
    let jobs: Vec<_> = poses
        .chunks(CHUNK)
        .zip(reasons.chunks_mut(CHUNK))
        .map(|(poses, reasons)| {
            let slices: Vec<&mut [f64]> = column_chunks.iter_mut().filter_map(Iterator::next).collect();
            (poses, slices, reasons)
        })
        .collect();
    let run = |(poses, mut slices, reasons): (&[PoseInput], Vec<&mut [f64]>, &mut [Option<String>])| {
        run_warm(context, poses, |i, values, why| {
            for (column, value) in slices.iter_mut().zip(values) {
                column[i] = value;
            }
            reasons[i] = why;
        });
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        jobs.into_par_iter().for_each(run);
    }
    #[cfg(not(feature = "parallel"))]
    jobs.into_iter().for_each(run);
    Records { columns, reasons }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::Spiral;
    use crate::{CableModel, Robot};

    #[test]
    fn chunks_are_warm_runs_in_input_order_and_bad_poses_keep_their_row() {
        let context = PoseEvaluator::new(Robot::default(), CableModel::Catenary).unwrap();
        let spiral = Spiral::default();
        let mut poses: Vec<PoseInput> = (0..CHUNK + 10).map(|k| spiral.pose(k as f64 * 1e-3)).collect();
        poses[3].velocity[1] = f64::NAN;
        let got = records(&context, &poses);
        let mut serial = Vec::new();
        for chunk in poses.chunks(CHUNK) {
            run_warm(&context, chunk, |_, values, why| serial.push((values, why)));
        }
        assert_eq!(got.reasons.len(), poses.len());
        for (i, (values, why)) in serial.iter().enumerate() {
            for (c, column) in got.columns.iter().enumerate() {
                assert_eq!(column[i].to_bits(), values[c].to_bits(), "pose {i}, column {c}");
            }
            assert_eq!(&got.reasons[i], why);
        }
        let feasible = record::index_of("feasible").unwrap();
        assert_eq!(got.columns[feasible][3], 0.0);
        assert!(got.reasons[3].as_deref().unwrap().contains("pose.velocity.y"));
        assert_eq!(got.columns[feasible][4], 1.0);
    }
}
