//! The paper's study (docs/SPEC.md section 5) against facts that do not depend on tuning.

use cablestab::study::{paper_study, StudyParameters, FACTOR_NAMES};
use cablestab::{tension_distribution, CableModel, Robot};

#[test]
fn study_is_consistent_with_single_pose_solves() {
    let robot = Robot::default();
    let parameters = StudyParameters {
        samples: 101,
        ..StudyParameters::default()
    };
    let study = paper_study(&robot, &parameters).unwrap();
    assert_eq!(study.times.len(), 101);
    assert_eq!(study.times[100], 10.0);
    // z from 10 m down to 0 m in one turn.
    assert!((study.positions[0][2] - 10.0).abs() < 1e-12 && study.positions[100][2].abs() < 1e-12);
    // Each sample's tensions equal a cold single-pose solve: warm starts and the
    // trajectory fast path (no lambda interval) change nothing.
    for k in 0..study.times.len() {
        let pose = parameters.spiral.pose(study.times[k]);
        for (m, model) in CableModel::ALL.into_iter().enumerate() {
            let cold = tension_distribution(&robot, model, &pose, None).unwrap();
            for (a, b) in cold.tensions().iter().zip(study.tensions[m].series[k]) {
                assert!((a - b).abs() <= 1e-9 * a, "{model:?} t={}: {a} vs {b}", study.times[k]);
            }
        }
    }
    // f(v) < 1 along the spiral, so the velocity cases are lower.
    for k in 0..101 {
        assert!(study.omega[1][k] < study.omega[0][k] && study.omega[3][k] < study.omega[2][k]);
        let eps = (study.omega[0][k] - study.omega[3][k]) / study.omega[3][k];
        assert!((study.epsilon[k] - eps).abs() < 1e-15);
    }
    assert_eq!(
        study.epsilon_min,
        study.epsilon.iter().copied().fold(f64::INFINITY, f64::min)
    );
    // The catenary carries its own weight: its tensions exceed the straight ones.
    assert!(study.tensions[1].max > study.tensions[0].max);
    assert!(study.tensions[1].min > study.tensions[0].min);
    for table in &study.sensitivity {
        assert_eq!(table.factors, FACTOR_NAMES);
        let mut ranks = table.ranks.clone();
        ranks.sort();
        assert_eq!(ranks, (1..=8).collect::<Vec<_>>());
        assert!(table.degrees.iter().all(|d| *d > 0.0 && *d <= 1.0));
    }
}
