//! Grey relational analysis after Deng (docs/SPEC.md section 6).
//!
//! 1. Each sequence is normalised on its own (min-max by default).
//! 2. `Delta_i(k) = |psi_0'(k) - psi_i'(k)|`, with `Delta_min`, `Delta_max` over all
//!    i and k (global) or per sequence.
//! 3. `xi_i(k) = (Delta_min + zeta Delta_max) / (Delta_i(k) + zeta Delta_max)`.
//! 4. `r_i = sum_k w_k xi_i(k) / sum_k w_k`, ranked by degree (rank 1 = strongest).
//!
//! Two uses: sequences (a reference and comparison sequences over samples, the
//! paper's use) and a decision matrix (alternatives x criteria, each criterion
//! larger- or smaller-the-better, compared with the ideal alternative).

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// How each sequence is made dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Normalisation {
    /// `(psi - min) / (max - min)` (the paper's Eq. 23).
    #[default]
    MinMax,
    /// `psi(k) / psi(1)`.
    Initial,
    /// `psi(k) / mean(psi)`.
    Mean,
}

/// Over what `Delta_min` and `Delta_max` are taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Extremes {
    /// Over all comparison sequences and samples (Deng's definition).
    #[default]
    Global,
    /// Over the samples of each comparison sequence separately.
    PerSequence,
}

/// Direction of a decision criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Criterion {
    /// Larger values are better (`max` on the command line).
    LargerBetter,
    /// Smaller values are better (`min` on the command line).
    SmallerBetter,
}

/// Options of an analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GraOptions {
    /// Distinguishing coefficient zeta in (0, 1].
    pub zeta: f64,
    /// Normalisation of each sequence.
    pub normalisation: Normalisation,
    /// Where the extremes of Delta are taken.
    pub extremes: Extremes,
    /// Optional weights: over samples (sequence mode) or criteria (decision mode).
    pub weights: Option<Vec<f64>>,
}

impl Default for GraOptions {
    fn default() -> Self {
        GraOptions {
            zeta: 0.5,
            normalisation: Normalisation::MinMax,
            extremes: Extremes::Global,
            weights: None,
        }
    }
}

/// Degrees and ranks, one per comparison sequence or alternative.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraResult {
    /// Grey relational degrees r_i.
    pub degrees: Vec<f64>,
    /// Rank of each item, 1 = strongest relation (ties share the better rank order
    /// by input position).
    pub ranks: Vec<usize>,
}

/// Why an analysis cannot be made. `sequence` names the culprit, for example
/// `reference`, `comparison 3`, `criterion 2`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GraError {
    /// No samples, no comparison sequences or no alternatives.
    #[error("{what} is empty")]
    Empty {
        /// What is empty.
        what: String,
    },
    /// A sequence whose length differs from the reference's.
    #[error("{sequence} has {got} values, expected {expected}")]
    LengthMismatch {
        /// The sequence at fault.
        sequence: String,
        /// The length needed.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// NaN or infinity in the data.
    #[error("{sequence}: value {index} is not a finite number")]
    NotFinite {
        /// The sequence at fault.
        sequence: String,
        /// 1-based position of the value.
        index: usize,
    },
    /// A constant sequence cannot be min-max normalised.
    #[error("{sequence} is constant: it cannot be min-max normalised")]
    Constant {
        /// The sequence at fault.
        sequence: String,
    },
    /// The divisor of an initial-value or mean normalisation is zero.
    #[error("{sequence}: the normalisation divisor is zero")]
    ZeroDivisor {
        /// The sequence at fault.
        sequence: String,
    },
    /// zeta outside (0, 1].
    #[error("zeta: must lie in (0, 1], got {0}")]
    Zeta(f64),
    /// The normalised values or their differences overflow double precision (for
    /// example an initial-value normalisation dividing by a value near zero).
    #[error("{sequence}: the normalised values cannot be represented in double precision")]
    Unrepresentable {
        /// The sequence at fault.
        sequence: String,
    },
    /// Weights of the wrong length, negative or summing to zero.
    #[error("weights: {0}")]
    Weights(String),
}

fn normalise(
    sequence: &[f64],
    name: &str,
    normalisation: Normalisation,
    criterion: Criterion,
) -> Result<Vec<f64>, GraError> {
    if sequence.is_empty() {
        return Err(GraError::Empty { what: name.to_string() });
    }
    if let Some(index) = sequence.iter().position(|x| !x.is_finite()) {
        return Err(GraError::NotFinite {
            sequence: name.to_string(),
            index: index + 1,
        });
    }
    let larger = criterion == Criterion::LargerBetter;
    let divide = |divisor: f64| -> Result<Vec<f64>, GraError> {
        if divisor == 0.0 || sequence.iter().any(|&x| !larger && x == 0.0) {
            return Err(GraError::ZeroDivisor {
                sequence: name.to_string(),
            });
        }
        Ok(sequence
            .iter()
            .map(|&x| if larger { x / divisor } else { divisor / x })
            .collect())
    };
    match normalisation {
        Normalisation::MinMax => {
            let min = sequence.iter().copied().fold(f64::INFINITY, f64::min);
            let max = sequence.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if max == min {
                return Err(GraError::Constant {
                    sequence: name.to_string(),
                });
            }
            // Halved where the range overflows (data spanning +-1e308); halving is
            // exact there, far from the subnormals.
            let half = if (max - min).is_finite() { 1.0 } else { 0.5 };
            let range = half * max - half * min;
            Ok(sequence
                .iter()
                .map(|&x| {
                    if larger {
                        (half * x - half * min) / range
                    } else {
                        (half * max - half * x) / range
                    }
                })
                .collect())
        }
        Normalisation::Initial => divide(sequence[0]),
        // Each term divided first, so that the sum cannot overflow.
        Normalisation::Mean => divide(sequence.iter().map(|x| x / sequence.len() as f64).sum::<f64>()),
    }
    .and_then(|normalised| {
        // Differences of normalised values are formed next: keep them finite too.
        if normalised.iter().all(|x| x.is_finite() && x.abs() <= 0.25 * f64::MAX) {
            Ok(normalised)
        } else {
            Err(GraError::Unrepresentable {
                sequence: name.to_string(),
            })
        }
    })
}

fn check_weights(weights: Option<&[f64]>, expected: usize, of: &str) -> Result<Vec<f64>, GraError> {
    let Some(weights) = weights else {
        return Ok(vec![1.0; expected]);
    };
    if weights.len() != expected {
        return Err(GraError::Weights(format!(
            "{} given, one per {of} ({expected}) needed",
            weights.len()
        )));
    }
    if weights.iter().any(|w| !w.is_finite() || *w < 0.0) {
        return Err(GraError::Weights("must be finite and non-negative".into()));
    }
    // Scaled by the largest, so that neither huge weights overflow their sum nor
    // subnormal ones lose digits: only their ratios matter.
    let largest = weights.iter().copied().fold(0.0, f64::max);
    if largest <= 0.0 {
        return Err(GraError::Weights("must not all be zero".into()));
    }
    Ok(weights.iter().map(|w| w / largest).collect())
}

/// Steps 2 to 4 on normalised data: each row of `differences` is `Delta_i(k)`.
fn degrees_from_differences(differences: &[Vec<f64>], options: &GraOptions, weights: &[f64]) -> GraResult {
    let extremes = |rows: &[Vec<f64>]| {
        rows.iter()
            .flatten()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &d| {
                (lo.min(d), hi.max(d))
            })
    };
    let global = extremes(differences);
    let total_weight: f64 = weights.iter().sum();
    let degrees: Vec<f64> = differences
        .iter()
        .map(|row| {
            let (delta_min, delta_max) = match options.extremes {
                Extremes::Global => global,
                Extremes::PerSequence => extremes(std::slice::from_ref(row)),
            };
            row.iter()
                .zip(weights)
                .map(|(&delta, &w)| {
                    let coefficient = coefficient(delta, delta_min, delta_max, options.zeta);
                    w * coefficient
                })
                .sum::<f64>()
                / total_weight
        })
        .collect();
    let ranks = ranks(&degrees);
    GraResult { degrees, ranks }
}

/// `xi = (Delta_min + zeta Delta_max) / (Delta + zeta Delta_max)`, in (0, 1]. Where
/// `zeta Delta_max` is below the normal range (a subnormal zeta or differences) it
/// would lose its digits or vanish (0 / 0): the ratios to `Delta_max` are formed
/// first, `(Delta_min / Delta_max + zeta) / (Delta / Delta_max + zeta)`.
fn coefficient(delta: f64, delta_min: f64, delta_max: f64, zeta: f64) -> f64 {
    // Every difference zero: the sequences coincide, a perfect relation.
    if delta_max == 0.0 {
        return 1.0;
    }
    let scaled = zeta * delta_max;
    if scaled >= f64::MIN_POSITIVE {
        (delta_min + scaled) / (delta + scaled)
    } else {
        (delta_min / delta_max + zeta) / (delta / delta_max + zeta)
    }
}

/// Rank of each degree, 1 for the largest.
pub fn ranks(degrees: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..degrees.len()).collect();
    order.sort_by(|&a, &b| degrees[b].total_cmp(&degrees[a]));
    let mut ranks = vec![0; degrees.len()];
    for (rank, &item) in order.iter().enumerate() {
        ranks[item] = rank + 1;
    }
    ranks
}

fn check_zeta(zeta: f64) -> Result<(), GraError> {
    if zeta > 0.0 && zeta <= 1.0 {
        Ok(())
    } else {
        Err(GraError::Zeta(zeta))
    }
}

/// Sequence mode: the degree of each comparison sequence to the reference.
/// Weights, if given, are one per sample.
pub fn sequences(reference: &[f64], comparisons: &[Vec<f64>], options: &GraOptions) -> Result<GraResult, GraError> {
    check_zeta(options.zeta)?;
    if comparisons.is_empty() {
        return Err(GraError::Empty {
            what: "the list of comparison sequences".into(),
        });
    }
    let n = reference.len();
    let reference = normalise(reference, "reference", options.normalisation, Criterion::LargerBetter)?;
    let weights = check_weights(options.weights.as_deref(), n, "sample")?;
    let mut differences = Vec::with_capacity(comparisons.len());
    for (i, comparison) in comparisons.iter().enumerate() {
        let name = format!("comparison {}", i + 1);
        if comparison.len() != n {
            return Err(GraError::LengthMismatch {
                sequence: name,
                expected: n,
                got: comparison.len(),
            });
        }
        let normalised = normalise(comparison, &name, options.normalisation, Criterion::LargerBetter)?;
        differences.push(reference.iter().zip(&normalised).map(|(a, b)| (a - b).abs()).collect());
    }
    Ok(degrees_from_differences(&differences, options, &weights))
}

/// Decision-matrix mode: each row of `alternatives` is one alternative, each column
/// a criterion. Columns are normalised in their direction (smaller-the-better
/// reversed: `(max - x)/(max - min)`, or `x_ref / x` and `mean / x`) and compared
/// with the ideal alternative, the best normalised value of each criterion.
/// Weights, if given, are one per criterion.
pub fn decision_matrix(
    alternatives: &[Vec<f64>],
    criteria: &[Criterion],
    options: &GraOptions,
) -> Result<GraResult, GraError> {
    check_zeta(options.zeta)?;
    if alternatives.is_empty() {
        return Err(GraError::Empty {
            what: "the decision matrix".into(),
        });
    }
    if criteria.is_empty() {
        return Err(GraError::Empty {
            what: "the list of criteria".into(),
        });
    }
    for (i, row) in alternatives.iter().enumerate() {
        if row.len() != criteria.len() {
            return Err(GraError::LengthMismatch {
                sequence: format!("alternative {}", i + 1),
                expected: criteria.len(),
                got: row.len(),
            });
        }
    }
    let weights = check_weights(options.weights.as_deref(), criteria.len(), "criterion")?;
    let mut columns = Vec::with_capacity(criteria.len());
    for (j, &criterion) in criteria.iter().enumerate() {
        let column: Vec<f64> = alternatives.iter().map(|row| row[j]).collect();
        columns.push(normalise(
            &column,
            &format!("criterion {}", j + 1),
            options.normalisation,
            criterion,
        )?);
    }
    let ideal: Vec<f64> = columns
        .iter()
        .map(|c| c.iter().copied().fold(f64::NEG_INFINITY, f64::max))
        .collect();
    let differences: Vec<Vec<f64>> = (0..alternatives.len())
        .map(|i| (0..criteria.len()).map(|j| (ideal[j] - columns[j][i]).abs()).collect())
        .collect();
    Ok(degrees_from_differences(&differences, options, &weights))
}
