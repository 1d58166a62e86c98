//! The paper's study (docs/SPEC.md section 5): the spiral under both cable models, with and
//! without the velocity function, the difference index eps, the tension table and
//! the grey relational sensitivity of Omega_d,22 to position, tensions and speed.

use serde::{Deserialize, Serialize};

use crate::cable::CableModel;
use crate::error::InputError;
use crate::evaluation::{PoseEvaluator, PoseReport};
use crate::gra::{self, GraOptions};
use crate::robot::Robot;
use crate::trajectory::{evaluate_trajectory, sample_times, Spiral};

/// The paper's Table 3: catenary and straight ranges, in the paper's (swapped)
/// column order corrected (docs/SPEC.md section 8.7): `(model, min, max)`.
pub const PAPER_TABLE_3: [(CableModel, f64, f64); 2] = [
    (CableModel::Catenary, 565.0, 5100.0),
    (CableModel::Straight, 125.0, 1000.0),
];

/// The paper's Table 4 (zeta = 0.5): `(factor, degree, rank)`.
pub const PAPER_TABLE_4: [(&str, f64, usize); 8] = [
    ("x", 0.6520, 7),
    ("y", 0.5491, 8),
    ("z", 0.7774, 6),
    ("T1", 0.8992, 4),
    ("T2", 0.9361, 1),
    ("T3", 0.9205, 3),
    ("T4", 0.9339, 2),
    ("v", 0.8051, 5),
];

/// The paper reports a minimum stability difference of 87 % (section 6).
pub const PAPER_EPSILON_MIN: f64 = 0.87;

/// The distinguishing coefficients of the paper's Figure 7.
pub const PAPER_ZETAS: [f64; 2] = [0.5, 0.6];

/// Names of the eight influencing factors, in the order of docs/SPEC.md section 5.
pub const FACTOR_NAMES: [&str; 8] = ["x", "y", "z", "T1", "T2", "T3", "T4", "v"];

/// Parameters of the study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StudyParameters {
    /// The trajectory.
    pub spiral: Spiral,
    /// Duration, s (the paper gives none; default 10 s, one turn).
    pub duration: f64,
    /// Number of samples including both ends.
    pub samples: usize,
}

impl Default for StudyParameters {
    fn default() -> Self {
        StudyParameters {
            spiral: Spiral::default(),
            duration: 10.0,
            samples: 1001,
        }
    }
}

/// Tensions of one cable model along the trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelTensions {
    /// The model.
    pub model: CableModel,
    /// `T_P` of the four cables at each sample, N.
    pub series: Vec<[f64; 4]>,
    /// Largest of the four tensions over the trajectory, N.
    pub max: f64,
    /// Smallest of the four tensions over the trajectory, N.
    pub min: f64,
}

/// Grey relational degrees for one zeta (the paper's Table 4 / Figure 7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensitivityTable {
    /// Distinguishing coefficient.
    pub zeta: f64,
    /// Factor names ([`FACTOR_NAMES`]).
    pub factors: Vec<String>,
    /// Degrees, one per factor.
    pub degrees: Vec<f64>,
    /// Ranks, 1 = most influential.
    pub ranks: Vec<usize>,
}

/// The results of the study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PaperStudy {
    /// The parameters used.
    pub parameters: StudyParameters,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// Positions, m.
    pub positions: Vec<[f64; 3]>,
    /// Speeds |v|, m/s.
    pub speeds: Vec<f64>,
    /// `[Omega_d,11, Omega_d,12, Omega_d,21, Omega_d,22]`: s = 1 straight / 2
    /// catenary, t = 1 without / 2 with the velocity function.
    pub omega: [Vec<f64>; 4],
    /// `eps(t) = (Omega_d,11 - Omega_d,22) / Omega_d,22`.
    pub epsilon: Vec<f64>,
    /// Minimum of eps.
    pub epsilon_min: f64,
    /// Tensions for `[straight, catenary]`.
    pub tensions: [ModelTensions; 2],
    /// Sensitivity for zeta 0.5 and 0.6.
    pub sensitivity: Vec<SensitivityTable>,
    /// z_M for `[straight, catenary]`, m.
    pub midline_top: [f64; 2],
}

fn infeasible_sample(model: CableModel, time: f64, report: &PoseReport) -> InputError {
    let why = report
        .infeasibility
        .as_ref()
        .map_or_else(|| "its midline point Q is infeasible".to_string(), |i| i.to_string());
    InputError::invalid(
        "study",
        format!(
            "the {} model is infeasible at t = {time:.4} s ({why}); the study needs every sample feasible",
            model.name()
        ),
    )
}

/// Runs the study of docs/SPEC.md section 5 for `robot`.
pub fn paper_study(robot: &Robot, parameters: &StudyParameters) -> Result<PaperStudy, InputError> {
    parameters.spiral.validate()?;
    let times = sample_times(parameters.duration, parameters.samples)?;
    let poses: Vec<_> = times.iter().map(|&t| parameters.spiral.pose(t)).collect();

    let mut omega: [Vec<f64>; 4] = Default::default();
    let mut tensions = Vec::with_capacity(2);
    let mut midline_top = [0.0; 2];
    for (m, model) in CableModel::ALL.into_iter().enumerate() {
        let context = PoseEvaluator::new(robot.clone(), model)?;
        midline_top[m] = context.midline_top();
        let reports = evaluate_trajectory(&context, &poses)?;
        let mut series = Vec::with_capacity(reports.len());
        for (report, &time) in reports.iter().zip(&times) {
            match &report.distribution {
                Some(d) if report.stable() => series.push(d.tensions()),
                _ => return Err(infeasible_sample(model, time, report)),
            }
            omega[2 * m].push(report.stability.omega_s);
            omega[2 * m + 1].push(report.stability.omega_d);
        }
        let all = series.iter().flatten().copied();
        let max = all.clone().fold(f64::NEG_INFINITY, f64::max);
        let min = all.fold(f64::INFINITY, f64::min);
        tensions.push(ModelTensions {
            model,
            series,
            max,
            min,
        });
    }
    let mut epsilon = Vec::with_capacity(times.len());
    for (k, (&straight, &catenary)) in omega[0].iter().zip(&omega[3]).enumerate() {
        if catenary <= 0.0 {
            return Err(InputError::invalid(
                "study",
                format!(
                    "Omega_d,22 is {catenary} at t = {:.4} s: eps is undefined there (is |v| >= v_max?)",
                    times[k]
                ),
            ));
        }
        epsilon.push((straight - catenary) / catenary);
    }
    let epsilon_min = epsilon.iter().copied().fold(f64::INFINITY, f64::min);
    let speeds: Vec<f64> = poses.iter().map(|p| p.speed()).collect();
    let catenary = &tensions[1].series;
    let mut comparisons: Vec<Vec<f64>> = (0..3)
        .map(|axis| poses.iter().map(|p| p.position[axis]).collect())
        .collect();
    comparisons.extend((0..4).map(|cable| catenary.iter().map(|t| t[cable]).collect()));
    comparisons.push(speeds.clone());
    let mut sensitivity = Vec::new();
    for zeta in PAPER_ZETAS {
        let options = GraOptions {
            zeta,
            ..GraOptions::default()
        };
        let result = gra::sequences(&omega[3], &comparisons, &options)
            .map_err(|e| InputError::invalid("study.sensitivity", e.to_string()))?;
        sensitivity.push(SensitivityTable {
            zeta,
            factors: FACTOR_NAMES.iter().map(|s| s.to_string()).collect(),
            degrees: result.degrees,
            ranks: result.ranks,
        });
    }
    let [straight_tensions, catenary_tensions]: [ModelTensions; 2] = tensions.try_into().expect("two models");
    Ok(PaperStudy {
        parameters: *parameters,
        times,
        positions: poses.iter().map(|p| p.position).collect(),
        speeds,
        omega,
        epsilon,
        epsilon_min,
        tensions: [straight_tensions, catenary_tensions],
        sensitivity,
        midline_top,
    })
}
