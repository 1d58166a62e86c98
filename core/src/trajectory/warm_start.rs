//! Warm starts along a trajectory (docs/SPEC.md section 10.5): the horizontal forces of
//! the last samples carried to the next, the start predicted from them, and the
//! evaluation of one sample of a trajectory from that start.

use crate::error::InputError;
use crate::evaluation::{PoseEvaluator, PoseReport};
use crate::pose::PoseInput;
use crate::tension::TensionDistribution;

/// Warm starts carried from one trajectory sample to the next: the horizontal forces
/// at P and at Q, and those of the last three samples, from which the next sample's
/// start is predicted (docs/SPEC.md section 10.5).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TrajectoryWarmStart {
    /// Horizontal forces at the previous P (the last feasible one).
    pub effector: Option<[f64; 4]>,
    /// Horizontal forces at the previous Q (the last feasible one).
    pub midline: Option<[f64; 4]>,
    /// Horizontal forces at P of the last three samples evaluated, the latest first;
    /// `None` for a sample whose P was infeasible, and before the trajectory began.
    pub effector_recent: [Option<[f64; 4]>; 3],
    /// The same at Q.
    pub midline_recent: [Option<[f64; 4]>; 3],
}

impl TrajectoryWarmStart {
    /// The start of the next P (docs/SPEC.md section 10.5): [`predicted_start`] of the
    /// recent forces at P.
    pub fn effector_start(&self) -> Option<[f64; 4]> {
        predicted_start(self.effector, &self.effector_recent)
    }

    /// The start of the next Q: [`predicted_start`] of the recent forces at Q.
    pub fn midline_start(&self) -> Option<[f64; 4]> {
        predicted_start(self.midline, &self.midline_recent)
    }

    /// Records the outcome of a sample at P (docs/SPEC.md section 10.5): its forces,
    /// `None` when infeasible or failed, which breaks the history the start is
    /// extrapolated from (the last feasible forces stay the warm start).
    pub fn record_effector(&mut self, solved: Option<[f64; 4]>) {
        record(&mut self.effector, &mut self.effector_recent, solved);
    }

    /// Forgets the samples the next start would be extrapolated from, keeping the last
    /// feasible forces as the start: for evaluations not equally spaced in time (an
    /// integrator's stages), where an extrapolation assumes they are.
    pub fn forget_history(&mut self) {
        self.effector_recent = [None; 3];
        self.midline_recent = [None; 3];
    }

    /// Records the outcome of a sample at Q, as [`Self::record_effector`] at P.
    pub fn record_midline(&mut self, solved: Option<[f64; 4]>) {
        record(&mut self.midline, &mut self.midline_recent, solved);
    }
}

fn record(last: &mut Option<[f64; 4]>, recent: &mut [Option<[f64; 4]>; 3], solved: Option<[f64; 4]>) {
    *recent = [solved, recent[0], recent[1]];
    if solved.is_some() {
        *last = solved;
    }
}

/// The Newton start for the next sample of a trajectory from the horizontal forces of
/// its last three samples `recent` (latest first) and the last feasible ones `last`
/// (docs/SPEC.md section 10.5): the quadratic extrapolation `3 H_k - 3 H_k-1 + H_k-2`
/// when the three samples were feasible in a row, else the linear `2 H_k - H_k-1` when
/// the last two were, else `last`; an extrapolation that moves any force out of
/// `(H_k / 2, 2 H_k)` is not trusted and the next lower order is tried. The start only
/// decides where Newton begins (it stops at the same tolerance); samples equally spaced
/// in time make the extrapolation exact to second order.
pub fn predicted_start(last: Option<[f64; 4]>, recent: &[Option<[f64; 4]>; 3]) -> Option<[f64; 4]> {
    let plausible = |h: [f64; 4], latest: &[f64; 4]| (0..4).all(|i| h[i] > 0.5 * latest[i] && h[i] < 2.0 * latest[i]);
    // The recent forces describe `last` only if it is the latest sample's (a caller may
    // have set `last` itself).
    let [Some(latest), before, earliest] = recent else {
        return last;
    };
    if last != Some(*latest) {
        return last;
    }
    let Some(before) = before else { return last };
    if let Some(earliest) = earliest {
        let quadratic = std::array::from_fn(|i| 3.0 * (latest[i] - before[i]) + earliest[i]);
        if plausible(quadratic, latest) {
            return Some(quadratic);
        }
    }
    let linear = std::array::from_fn(|i| 2.0 * latest[i] - before[i]);
    Some(if plausible(linear, latest) { linear } else { *latest })
}

/// The evaluation of a trajectory's samples, one after the other.
impl PoseEvaluator {
    /// Evaluates one sample of a trajectory, starting P and Q from the forces predicted
    /// by the previous samples ([`TrajectoryWarmStart::effector_start`]) and updating
    /// `warm` for the next.
    pub fn evaluate_along(&self, pose: &PoseInput, warm: &mut TrajectoryWarmStart) -> Result<PoseReport, InputError> {
        // A sample that fails is recorded as infeasible: the next start then does not
        // extrapolate across it.
        let midline = pose
            .validate()
            .and_then(|()| self.midline_at(pose.position[2], warm.midline_start().as_ref()));
        let q = midline.as_ref().ok().and_then(|q| q.as_ref().ok());
        warm.record_midline(q.map(TensionDistribution::horizontal_forces));
        let report = midline.and_then(|q| self.evaluate_given_midline(pose, warm.effector_start().as_ref(), &q));
        let p = report.as_ref().ok().and_then(|r| r.distribution.as_ref());
        warm.record_effector(p.map(TensionDistribution::horizontal_forces));
        report
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cable::CableModel;
    use crate::robot::Robot;
    use crate::trajectory::Spiral;

    #[test]
    fn the_start_extrapolates_only_a_consecutive_plausible_history() {
        let h = |k: f64| [100.0 + k, 200.0 + 2.0 * k * k, 300.0, 400.0 - k];
        let recent = [Some(h(2.0)), Some(h(1.0)), Some(h(0.0))];
        // Quadratic: exact on a quadratic history.
        assert_eq!(predicted_start(Some(h(2.0)), &recent), Some(h(3.0)));
        // Two in a row: linear.
        let linear = predicted_start(Some(h(2.0)), &[recent[0], recent[1], None]).unwrap();
        assert_eq!(linear, [103.0, 214.0, 300.0, 397.0]);
        // A broken history or a start set by the caller: the last forces.
        assert_eq!(
            predicted_start(Some(h(2.0)), &[recent[0], None, recent[2]]),
            Some(h(2.0))
        );
        assert_eq!(predicted_start(Some(h(5.0)), &recent), Some(h(5.0)));
        assert_eq!(predicted_start(None, &[None; 3]), None);
        // An extrapolation past half or twice the last forces is not trusted.
        // 3 (100 - 10) + 1 > 200: linear, 190.
        let jump = [Some([100.0; 4]), Some([10.0; 4]), Some([1.0; 4])];
        assert_eq!(predicted_start(Some([100.0; 4]), &jump), Some([190.0; 4]));
        // -30 and 40 both below 50: the last forces.
        let fall = [Some([100.0; 4]), Some([160.0; 4]), Some([150.0; 4])];
        assert_eq!(predicted_start(Some([100.0; 4]), &fall), Some([100.0; 4]));
        let steep = [Some([100.0; 4]), Some([60.0; 4]), Some([10.0; 4])];
        assert_eq!(predicted_start(Some([100.0; 4]), &steep), Some([130.0; 4]));
    }

    #[test]
    fn a_failed_sample_breaks_the_history_but_keeps_the_warm_start() {
        let mut warm = TrajectoryWarmStart::default();
        warm.record_effector(Some([1.0; 4]));
        warm.record_effector(Some([2.0; 4]));
        assert_eq!(warm.effector_start(), Some([3.0; 4]));
        warm.record_effector(None);
        assert_eq!(warm.effector, Some([2.0; 4]));
        assert_eq!(warm.effector_start(), Some([2.0; 4]));
        warm.record_effector(Some([4.0; 4]));
        assert_eq!(warm.effector_start(), Some([4.0; 4]));
    }

    #[test]
    fn predicted_starts_reach_the_same_distributions_in_fewer_iterations() {
        let context = PoseEvaluator::new(Robot::default(), CableModel::Catenary).unwrap();
        let spiral = Spiral::default();
        let (mut predicted, mut last_only) = (TrajectoryWarmStart::default(), TrajectoryWarmStart::default());
        let (mut iterations, mut iterations_last_only) = (0, 0);
        for k in 0..400 {
            let pose = spiral.pose(k as f64 * 0.01);
            let a = context.evaluate_along(&pose, &mut predicted).unwrap();
            // The start of before the predictor: the last solution alone.
            last_only.forget_history();
            let b = context.evaluate_along(&pose, &mut last_only).unwrap();
            let (a, b) = (a.distribution.unwrap(), b.distribution.unwrap());
            for (x, y) in a.tensions().iter().zip(b.tensions()) {
                assert!((x - y).abs() <= 1e-9 * y, "sample {k}: {x} against {y}");
            }
            assert!(a.residual <= crate::tension::RESIDUAL_TOLERANCE);
            iterations += a.iterations;
            iterations_last_only += b.iterations;
        }
        assert!(
            iterations * 4 < iterations_last_only * 3,
            "{iterations} against {iterations_last_only}"
        );
    }
}
