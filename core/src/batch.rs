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
use crate::record::{self, Reason, COLUMN_COUNT};
use crate::trajectory::TrajectoryWarmStart;

/// Poses of one warm-started run, the same in every door that evaluates many poses
/// (`cablestab batch`, Python's `evaluate`), so that they give the same bits. A cold
/// start costs about two warm rows, so longer chunks gain nothing measurable.
pub const CHUNK: usize = 1024;

/// What a run gives for one pose: its record ([`record::values`]), which cells hold
/// a quantity that exists ([`record::defined`]) and why it has zeros or a clamped
/// f(v) ([`record::reason`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Row<'a> {
    /// The record, in the order of [`record::COLUMNS`].
    pub values: [f64; COLUMN_COUNT],
    /// Per column, whether its quantity exists (CSV doors leave the others empty).
    pub defined: [bool; COLUMN_COUNT],
    /// Why the record has zeros or a clamped f(v); `None`: nothing.
    pub reason: Option<Reason<'a>>,
}

/// Evaluates the poses of `items` in order, each warm-started from the pose before,
/// and hands `row(i, row)` the [`Row`] of item `i`, or `None` for an item without a
/// pose (`pose` gives `None`: a door's row that could not be read; the warm start
/// carries over it). Stops at the first error `row` returns and returns it.
pub fn run_warm_each<T, E>(
    context: &PoseEvaluator,
    items: &[T],
    pose: impl Fn(&T) -> Option<&PoseInput>,
    mut row: impl FnMut(usize, Option<Row<'_>>) -> Result<(), E>,
) -> Result<(), E> {
    let speed_max = context.robot().spec().speed_max;
    evaluate_warm_each(context, items, pose, |i, evaluation| {
        row(
            i,
            evaluation.map(|evaluation| Row {
                values: record::values(evaluation),
                defined: record::defined(evaluation.ok()),
                reason: record::reason(evaluation, speed_max),
            }),
        )
    })
}

/// Evaluates `poses` in order, each warm-started from the one before (the warm start
/// of [`run_warm`]), and hands `each(i, evaluation)` the report of pose `i` or why it
/// could not be evaluated: for a door that reads more off one solve than the record.
pub fn evaluate_warm(
    context: &PoseEvaluator,
    poses: &[PoseInput],
    mut each: impl FnMut(usize, Result<&PoseReport, &InputError>),
) {
    let done: Result<(), std::convert::Infallible> = evaluate_warm_each(
        context,
        poses,
        |p: &PoseInput| Some(p),
        |i, evaluation| {
            if let Some(evaluation) = evaluation {
                each(i, evaluation);
            }
            Ok(())
        },
    );
    let Ok(()) = done;
}

/// The one warm-started loop of [`run_warm_each`] and [`evaluate_warm`]: the report of
/// each item's pose, `None` for an item without one (the warm start carries over it).
fn evaluate_warm_each<T, E>(
    context: &PoseEvaluator,
    items: &[T],
    pose: impl Fn(&T) -> Option<&PoseInput>,
    mut each: impl FnMut(usize, Option<Result<&PoseReport, &InputError>>) -> Result<(), E>,
) -> Result<(), E> {
    let mut warm = TrajectoryWarmStart::default();
    for (i, item) in items.iter().enumerate() {
        match pose(item) {
            None => each(i, None)?,
            Some(pose) => each(i, Some(context.evaluate_along(pose, &mut warm).as_ref()))?,
        }
    }
    Ok(())
}

/// Evaluates `poses` in order, each warm-started from the one before, and hands
/// `row(i, values, reason)` the record of pose `i` ([`record::values`]) and its reason
/// ([`record::reason`]) as text, `None` when nothing is zeroed or clamped.
pub fn run_warm(
    context: &PoseEvaluator,
    poses: &[PoseInput],
    mut row: impl FnMut(usize, [f64; COLUMN_COUNT], Option<String>),
) {
    let done: Result<(), std::convert::Infallible> = run_warm_each(
        context,
        poses,
        |p: &PoseInput| Some(p),
        |i, r| {
            // Every item is a pose, so every row is there.
            if let Some(r) = r {
                row(i, r.values, r.reason.map(|why| why.to_string()));
            }
            Ok(())
        },
    );
    let Ok(()) = done;
}

/// `run(chunk)` for each chunk of [`CHUNK`] items, in parallel (with the `parallel`
/// feature, on rayon's current pool); the results in the order of the chunks. A door
/// that streams many poses runs each block of its input through here, each chunk a
/// [`run_warm_each`], and gets the bits of [`records`].
pub fn map_chunks<T: Sync, R: Send>(items: &[T], run: impl Fn(&[T]) -> R + Sync + Send) -> Vec<R> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        items.par_chunks(CHUNK).map(run).collect()
    }
    #[cfg(not(feature = "parallel"))]
    items.chunks(CHUNK).map(run).collect()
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

    #[test]
    fn items_without_a_pose_are_skipped_by_the_warm_start_and_an_error_stops_the_run() {
        let context = PoseEvaluator::new(Robot::default(), CableModel::Catenary).unwrap();
        let spiral = Spiral::default();
        let poses: Vec<PoseInput> = (0..40).map(|k| spiral.pose(k as f64 * 0.05)).collect();
        let mut plain = Vec::new();
        run_warm(&context, &poses, |_, values, why| plain.push((values, why)));
        // The same poses with a gap after each: the gaps give `None` and the
        // poses the bits of the run without gaps.
        let items: Vec<Option<PoseInput>> = poses.iter().flat_map(|&p| [Some(p), None]).collect();
        let mut got = Vec::new();
        let done: Result<(), ()> = run_warm_each(&context, &items, Option::as_ref, |i, row| {
            assert_eq!(row.is_none(), items[i].is_none());
            if let Some(row) = row {
                assert_eq!(
                    row.defined,
                    record::defined(context.evaluate(&poses[i / 2], None).ok().as_ref())
                );
                got.push((row.values, row.reason.map(|r| r.to_string())));
            }
            Ok(())
        });
        assert_eq!(done, Ok(()));
        assert_eq!(got.len(), plain.len());
        for ((a, why_a), (b, why_b)) in got.iter().zip(&plain) {
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
            assert_eq!(why_a, why_b);
        }
        let mut seen = 0;
        let stopped = run_warm_each(
            &context,
            &poses,
            |p: &PoseInput| Some(p),
            |i, _| {
                seen += 1;
                if i == 2 {
                    Err(i)
                } else {
                    Ok(())
                }
            },
        );
        assert_eq!((stopped, seen), (Err(2), 3));
    }

    #[test]
    fn chunks_are_mapped_in_order() {
        let items: Vec<usize> = (0..3 * CHUNK + 7).collect();
        let firsts = map_chunks(&items, |chunk| (chunk[0], chunk.len()));
        assert_eq!(firsts, [(0, CHUNK), (CHUNK, CHUNK), (2 * CHUNK, CHUNK), (3 * CHUNK, 7)]);
        assert!(map_chunks(&[] as &[usize], |c| c.len()).is_empty());
    }
}
