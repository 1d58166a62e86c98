//! Translational stiffness of the end-effector with the winches locked, and its natural
//! frequencies (docs/SPEC.md section 12.4).
//!
//! With every unstrained length L0_i fixed, the cables pull P with `F(P)`; the
//! stiffness is `K = -dF/dP`, the sum of the cables' own matrices. A catenary (elastic
//! or not) contributes through its in-plane flexibility `F_i = d(l, c)/d(H, V_P)` and
//! its lateral stiffness `H / l`:
//! `K_i = E_i F_i^-1 E_i^T + (H_i / l_i) (I - u_i u_i^T)_xy`, `E_i = [u_i 0; 0 1]` (3x2).
//! A straight elastic cable contributes the classical
//! `K_i = (EA / L0_i) e_i e_i^T + (T_i / |B_i - P|) (I - e_i e_i^T)`, e_i the unit vector
//! from P to B_i. Natural frequencies of the end-effector (massless cables):
//! `f_k = sqrt(lambda_k / m_p) / (2 pi)`.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::cable::{CableModel, CableSpan};
use crate::elastic::{in_plane_stiffness, CableMaterial, ElasticState};
use crate::pose::cable_spans;
use crate::robot::Robot;
use crate::symmetric3::symmetric_eigen;
use crate::tension::TensionDistribution;
use crate::winch::cable_states;

/// The stiffness of one catenary cable (elastic or not) on P, 3x3, symmetric
/// (docs/SPEC.md section 12.4): `K_i = E G E^T + (H / l)(I - u u^T)_xy` with the
/// in-plane stiffness `G = F^-1` ([`in_plane_stiffness`]), written out entry by entry.
pub fn catenary_cable_stiffness(material: &CableMaterial, span: &CableSpan, state: &ElasticState) -> Matrix3<f64> {
    let [ux, uy] = span.direction;
    let g = in_plane_stiffness(material, state);
    let lateral = state.horizontal_force / span.horizontal;
    let (along, across) = (g[(0, 0)], g[(0, 1)]);
    let xy = (along - lateral) * ux * uy;
    let (xz, yz) = (across * ux, across * uy);
    Matrix3::new(
        along * ux * ux + lateral * uy * uy,
        xy,
        xz,
        xy,
        along * uy * uy + lateral * ux * ux,
        yz,
        xz,
        yz,
        g[(1, 1)],
    )
}

/// The classical stiffness of a straight elastic cable with tension `tension` and
/// unstrained length `unstrained_length`: `EA / L0` along the cable, `T / |B - P|`
/// across it.
pub fn straight_cable_stiffness(span: &CableSpan, tension: f64, unstrained_length: f64, ea: f64) -> Matrix3<f64> {
    let chord = Vector3::new(
        span.direction[0] * span.horizontal,
        span.direction[1] * span.horizontal,
        span.vertical,
    );
    straight_chord_stiffness(&chord, tension, unstrained_length, ea)
}

/// [`straight_cable_stiffness`] for the chord vector `B - P` (defined also when the
/// cable hangs vertically).
pub fn straight_chord_stiffness(chord: &Vector3<f64>, tension: f64, unstrained_length: f64, ea: f64) -> Matrix3<f64> {
    let distance = chord.norm();
    let e = chord / distance;
    let along = e * e.transpose();
    along * (ea / unstrained_length) + (Matrix3::identity() - along) * (tension / distance)
}

/// `(K + K^T) / 2` row by row: the symmetric part the eigen-decomposition sees.
fn symmetrised(matrix: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| std::array::from_fn(|c| 0.5 * (matrix[(r, c)] + matrix[(c, r)])))
}

/// `f = sqrt(lambda / m) / (2 pi)`, Hz.
fn natural_frequency(lambda: f64, mass: f64) -> f64 {
    (lambda / mass).sqrt() / (2.0 * std::f64::consts::PI)
}

/// The stiffness of P and what follows from it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stiffness {
    /// `K = -dF/dP`, N/m, row by row.
    pub matrix: [[f64; 3]; 3],
    /// Eigenvalues of K, ascending, N/m.
    pub eigenvalues: [f64; 3],
    /// Unit eigenvectors, `eigenvectors[k]` belonging to `eigenvalues[k]`.
    pub eigenvectors: [[f64; 3]; 3],
    /// Natural frequencies `sqrt(lambda_k / m_p) / (2 pi)`, Hz, ascending; `None` when K
    /// is not positive definite (the equilibrium is unstable).
    pub frequencies: Option<[f64; 3]>,
}

impl Stiffness {
    /// The eigen-decomposition of `matrix` (symmetrised; the closed form of
    /// docs/SPEC.md section 12.4) and the frequencies of a mass `mass` on it.
    pub fn new(matrix: Matrix3<f64>, mass: f64) -> Self {
        let (eigenvalues, eigenvectors) = symmetric_eigen(&symmetrised(&matrix));
        let positive = eigenvalues[0] > 0.0 && eigenvalues.iter().all(|l| l.is_finite());
        Stiffness {
            matrix: std::array::from_fn(|r| std::array::from_fn(|c| matrix[(r, c)])),
            eigenvalues,
            eigenvectors,
            frequencies: positive.then(|| eigenvalues.map(|lambda| natural_frequency(lambda, mass))),
        }
    }

    /// [`Self::lowest_frequency`] of `matrix` and `mass`.
    pub fn lowest_frequency_of(matrix: Matrix3<f64>, mass: f64) -> Option<f64> {
        Self::new(matrix, mass).lowest_frequency()
    }

    /// True when K is positive definite: the equilibrium is stable.
    pub fn positive_definite(&self) -> bool {
        self.frequencies.is_some()
    }

    /// The lowest natural frequency f_min, Hz (the frequency the end-effector swings at).
    pub fn lowest_frequency(&self) -> Option<f64> {
        self.frequencies.map(|f| f[0])
    }
}

/// The stiffness matrix of P from the four cable states at `position`, for `model`.
/// `None` for straight inextensible cables: with the winches locked they hold P rigidly.
pub fn stiffness_matrix(
    robot: &Robot,
    model: CableModel,
    spans: &[CableSpan; 4],
    states: &[ElasticState; 4],
) -> Option<Matrix3<f64>> {
    let material = robot.cable_material(model);
    let mut k = Matrix3::zeros();
    for (span, state) in spans.iter().zip(states) {
        k += match model {
            CableModel::Catenary => catenary_cable_stiffness(&material, span, state),
            CableModel::Straight => {
                let tension = state.horizontal_force * span.chord_length() / span.horizontal;
                straight_cable_stiffness(span, tension, state.unstrained_length, material.stiffness?)
            }
        };
    }
    Some(k)
}

/// The stiffness at P = `position` of a distribution solved there, winches locked at its
/// winch lengths; `None` for straight inextensible cables (rigid) or when an elastic
/// solve fails.
pub fn pose_stiffness(robot: &Robot, position: [f64; 3], distribution: &TensionDistribution) -> Option<Stiffness> {
    let spans = cable_spans(robot, position).ok()?;
    let states = cable_states(robot, &spans, distribution).ok()?;
    let k = stiffness_matrix(robot, distribution.model, &spans, &states)?;
    Some(Stiffness::new(k, robot.spec().end_effector_mass))
}

/// The natural frequencies of the end-effector at a solved pose, Hz, ascending
/// ([`pose_stiffness`]).
pub fn natural_frequencies(robot: &Robot, position: [f64; 3], distribution: &TensionDistribution) -> Option<[f64; 3]> {
    pose_stiffness(robot, position, distribution)?.frequencies
}
