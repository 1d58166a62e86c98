//! Grey relational analysis on small examples computed by hand (docs/SPEC.md section 6).

use cablestab::gra::{decision_matrix, sequences, Criterion, Extremes, GraError, GraOptions, Normalisation};

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} vs {b}");
}

// reference [1,2,3]; A = [1,2,4], B = [3,2,1]. Min-max: ref' = [0, 1/2, 1],
// A' = [0, 1/3, 1], B' = [1, 1/2, 0]; Delta_A = [0, 1/6, 0], Delta_B = [1, 0, 1];
// global Delta_min = 0, Delta_max = 1.
fn example() -> (Vec<f64>, Vec<Vec<f64>>) {
    (vec![1.0, 2.0, 3.0], vec![vec![1.0, 2.0, 4.0], vec![3.0, 2.0, 1.0]])
}

#[test]
fn sequence_mode_global_extremes() {
    let (reference, comparisons) = example();
    let result = sequences(&reference, &comparisons, &GraOptions::default()).unwrap();
    // xi_A = [1, 0.5/(1/6 + 0.5), 1] = [1, 0.75, 1]; xi_B = [1/3, 1, 1/3].
    close(result.degrees[0], 2.75 / 3.0);
    close(result.degrees[1], 5.0 / 9.0);
    assert_eq!(result.ranks, vec![1, 2]);
}

#[test]
fn sequence_mode_per_sequence_extremes_and_zeta() {
    let (reference, comparisons) = example();
    let options = GraOptions {
        extremes: Extremes::PerSequence,
        ..GraOptions::default()
    };
    let result = sequences(&reference, &comparisons, &options).unwrap();
    // A alone: Delta_max = 1/6, xi = [1, (1/12)/(1/6 + 1/12), 1] = [1, 1/3, 1].
    close(result.degrees[0], 7.0 / 9.0);
    close(result.degrees[1], 5.0 / 9.0);
    // zeta = 0.6, global: xi_A(2) = 0.6/(1/6 + 0.6) = 18/23.
    let options = GraOptions {
        zeta: 0.6,
        ..GraOptions::default()
    };
    let result = sequences(&reference, &comparisons, &options).unwrap();
    close(result.degrees[0], (2.0 + 18.0 / 23.0) / 3.0);
}

#[test]
fn sequence_mode_weights_and_other_normalisations() {
    let (reference, comparisons) = example();
    let options = GraOptions {
        weights: Some(vec![0.0, 1.0, 0.0]),
        ..GraOptions::default()
    };
    let result = sequences(&reference, &comparisons, &options).unwrap();
    close(result.degrees[0], 0.75);
    close(result.degrees[1], 1.0);
    // Initial value: ref' = [1,2,3], A' = [1,2,4], B' = [1, 2/3, 1/3];
    // Delta_A = [0,0,1], Delta_B = [0, 4/3, 8/3]; Delta_max = 8/3, zeta Delta_max = 4/3.
    let options = GraOptions {
        normalisation: Normalisation::Initial,
        ..GraOptions::default()
    };
    let result = sequences(&reference, &comparisons, &options).unwrap();
    let z = 4.0 / 3.0;
    close(result.degrees[0], (1.0 + 1.0 + z / (1.0 + z)) / 3.0);
    close(
        result.degrees[1],
        (1.0 + z / (4.0 / 3.0 + z) + z / (8.0 / 3.0 + z)) / 3.0,
    );
}

#[test]
fn decision_matrix_mode() {
    // Criterion 1 larger-the-better: [0, 1/2, 1]; criterion 2 smaller-the-better
    // (20 - x)/15: [2/3, 1, 0]. Ideal [1, 1]; Delta = [1, 1/3], [1/2, 0], [0, 1].
    let alternatives = vec![vec![1.0, 10.0], vec![2.0, 5.0], vec![3.0, 20.0]];
    let criteria = [Criterion::LargerBetter, Criterion::SmallerBetter];
    let result = decision_matrix(&alternatives, &criteria, &GraOptions::default()).unwrap();
    close(result.degrees[0], (1.0 / 3.0 + 0.6) / 2.0);
    close(result.degrees[1], 0.75);
    close(result.degrees[2], (1.0 + 1.0 / 3.0) / 2.0);
    assert_eq!(result.ranks, vec![3, 1, 2]);
    let weighted = GraOptions {
        weights: Some(vec![3.0, 1.0]),
        ..GraOptions::default()
    };
    let result = decision_matrix(&alternatives, &criteria, &weighted).unwrap();
    close(result.degrees[2], (3.0 + 1.0 / 3.0) / 4.0);
}

#[test]
fn bad_sequences_are_errors_naming_the_sequence() {
    let options = GraOptions::default();
    let err = sequences(&[1.0, 2.0, 3.0], &[vec![5.0, 5.0, 5.0]], &options).unwrap_err();
    assert_eq!(
        err,
        GraError::Constant {
            sequence: "comparison 1".into()
        }
    );
    assert!(err.to_string().contains("comparison 1"));
    assert!(matches!(
        sequences(&[], &[vec![]], &options),
        Err(GraError::Empty { .. })
    ));
    assert!(matches!(
        sequences(&[1.0, 2.0], &[], &options),
        Err(GraError::Empty { .. })
    ));
    assert!(matches!(
        sequences(&[1.0, f64::NAN], &[vec![1.0, 2.0]], &options),
        Err(GraError::NotFinite { .. })
    ));
    assert!(matches!(
        sequences(&[1.0, 2.0], &[vec![1.0]], &options),
        Err(GraError::LengthMismatch { .. })
    ));
    let zero = GraOptions {
        zeta: 0.0,
        ..GraOptions::default()
    };
    assert_eq!(
        sequences(&[1.0, 2.0], &[vec![1.0, 3.0]], &zero),
        Err(GraError::Zeta(0.0))
    );
    let initial = GraOptions {
        normalisation: Normalisation::Initial,
        ..GraOptions::default()
    };
    assert!(matches!(
        sequences(&[0.0, 2.0], &[vec![1.0, 3.0]], &initial),
        Err(GraError::ZeroDivisor { .. })
    ));
    let negative = GraOptions {
        weights: Some(vec![1.0, -1.0]),
        ..GraOptions::default()
    };
    assert!(matches!(
        sequences(&[1.0, 2.0], &[vec![1.0, 3.0]], &negative),
        Err(GraError::Weights(_))
    ));
}
