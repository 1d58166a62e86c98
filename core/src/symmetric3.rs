//! Eigen-decomposition of a symmetric 3x3 matrix without iterations over the matrix
//! (docs/SPEC.md section 12.4: the eigenvalues of the stiffness K and f_min).
//!
//! The matrix is scaled by its largest entry and shifted by its mean eigenvalue,
//! `B = (A / s - q I) / p` with `q = tr(A / s) / 3`, `p^2 = tr((A / s - q I)^2) / 6`, so
//! that B's eigenvalues are the roots of `beta^3 - 3 beta - det B = 0`, all in `[-2, 2]`.
//! The root farthest from the other two (the largest when `det B >= 0`, the smallest
//! otherwise) is separated from them by at least `sqrt(3)`; it is found by Newton from
//! above, its eigenvector from cross products of the rows of `B - beta I`, and the other
//! two from the 2x2 matrix B leaves on the plane orthogonal to it. The trigonometric
//! closed form instead loses half the digits of two clustered eigenvalues (its `acos`
//! near 1), which a symmetric pose of the robot gives.
//!
//! Every eigenvalue comes to within a few ulps of the largest entry (the accuracy of a
//! backward-stable solver such as nalgebra's), and the eigenvectors are orthonormal.
//!
//! Sources: the shifted and scaled matrix B and its characteristic cubic are O. K.
//! Smith's, "Eigenvalues of a symmetric 3 x 3 matrix", Commun. ACM 4 (1961) 168; solving
//! first for the root farthest from the other two, its eigenvector from cross products of
//! rows and the other two in the orthogonal plane, is D. Eberly's "A Robust Eigensolver
//! for 3 x 3 Symmetric Matrices" (Geometric Tools, 2014); eigenvectors from cross products
//! of rows are also discussed by J. Kopp, "Efficient numerical diagonalization of
//! hermitian 3 x 3 matrices", Int. J. Mod. Phys. C 19 (2008) 523-548.

use crate::vec3::{cross, dot};

/// Eigenvalues ascending and unit eigenvectors (`vectors[k]` belongs to `values[k]`) of
/// the symmetric matrix whose upper triangle `a` holds (docs/SPEC.md section 12.4;
/// module documentation). NaN everywhere when an entry is not finite.
pub(crate) fn symmetric_eigen(a: &[[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let upper = [a[0][0], a[0][1], a[0][2], a[1][1], a[1][2], a[2][2]];
    if !upper.iter().all(|x| x.is_finite()) {
        return ([f64::NAN; 3], [[f64::NAN; 3]; 3]);
    }
    let s = upper.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
    let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    if s == 0.0 {
        return ([0.0; 3], identity);
    }
    let [a00, a01, a02, a11, a12, a22] = upper.map(|x| x / s);
    let q = (a00 + a11 + a22) / 3.0;
    let (b00, b11, b22) = (a00 - q, a11 - q, a22 - q);
    let p = ((b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (a01 * a01 + a02 * a02 + a12 * a12)) / 6.0).sqrt();
    if upper[1] == 0.0 && upper[2] == 0.0 && upper[4] == 0.0 {
        // Diagonal (a multiple of the identity among them): exact.
        let mut pairs = [
            (upper[0], identity[0]),
            (upper[3], identity[1]),
            (upper[5], identity[2]),
        ];
        pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
        return (pairs.map(|(value, _)| value), pairs.map(|(_, vector)| vector));
    }
    let b = [
        [b00 / p, a01 / p, a02 / p],
        [a01 / p, b11 / p, a12 / p],
        [a02 / p, a12 / p, b22 / p],
    ];
    let half_det = 0.5 * determinant(&b);
    let isolated = half_det.signum() * largest_root(half_det.abs().min(1.0));
    let v = null_vector(&b, isolated);
    let ([low, high], [w_low, w_high]) = complement_pair(&b, &v);
    let scale = |beta: f64| s * (q + p * beta);
    let mut pairs = if half_det >= 0.0 {
        [(low, w_low), (high, w_high), (isolated, v)]
    } else {
        [(isolated, v), (low, w_low), (high, w_high)]
    };
    // In exact arithmetic already ascending; the sort only guards the order of rounding.
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    (pairs.map(|(beta, _)| scale(beta)), pairs.map(|(_, w)| w))
}

fn determinant(b: &[[f64; 3]; 3]) -> f64 {
    b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[1][2]) - b[0][1] * (b[0][1] * b[2][2] - b[1][2] * b[0][2])
        + b[0][2] * (b[0][1] * b[1][2] - b[1][1] * b[0][2])
}

/// The largest root of `beta^3 - 3 beta - 2 rho` for `rho` in `[0, 1]`, in
/// `[sqrt 3, 2]`, by Newton from above: the cubic is convex there, so the iterates
/// fall monotonically until rounding stops them. The start is the lower of the root's
/// tangents at `rho = 0` and `rho = 1` (the root is concave in rho, so both lie above
/// it): three steps reach the last bits.
fn largest_root(rho: f64) -> f64 {
    const ROOT_3: f64 = 1.732_050_807_568_877_2;
    let mut beta = (ROOT_3 + rho / 3.0).min(2.0 - 2.0 * (1.0 - rho) / 9.0);
    // Quadratic convergence from within 0.01: far fewer steps than allowed.
    for _ in 0..16 {
        let f = beta * (beta * beta - 3.0) - 2.0 * rho;
        let next = beta - f / (3.0 * (beta * beta - 1.0));
        // No NaN here: beta stays above sqrt 3, where the derivative is at least 6.
        if next >= beta {
            break;
        }
        beta = next;
    }
    beta
}

fn unit(x: [f64; 3]) -> [f64; 3] {
    let norm = dot(&x, &x).sqrt();
    x.map(|c| c / norm)
}

/// The unit null vector of `B - beta I` for an eigenvalue `beta` at least `sqrt 3` from
/// the other two: the largest cross product of two rows (the rows span a plane, and
/// the pair that spans it best is the most accurate).
fn null_vector(b: &[[f64; 3]; 3], beta: f64) -> [f64; 3] {
    let row = |i: usize| {
        let mut r = b[i];
        r[i] -= beta;
        r
    };
    let (r0, r1, r2) = (row(0), row(1), row(2));
    let candidates = [cross(&r0, &r1), cross(&r0, &r2), cross(&r1, &r2)];
    let best = candidates
        .iter()
        .max_by(|x, y| dot(x, x).total_cmp(&dot(y, y)))
        .copied()
        .unwrap_or([1.0, 0.0, 0.0]);
    unit(best)
}

/// The two eigenvalues of B on the plane orthogonal to its unit eigenvector `v`,
/// ascending, with their unit eigenvectors: the symmetric 2x2 matrix B leaves on an
/// orthonormal basis (U, V) of the plane, solved in closed form.
fn complement_pair(b: &[[f64; 3]; 3], v: &[f64; 3]) -> ([f64; 2], [[f64; 3]; 2]) {
    // U from the two larger components of v, so that its norm is not small.
    let u = if v[0].abs() > v[1].abs() {
        unit([-v[2], 0.0, v[0]])
    } else {
        unit([0.0, v[2], -v[1]])
    };
    let w = cross(v, &u);
    let times = |x: &[f64; 3]| [dot(&b[0], x), dot(&b[1], x), dot(&b[2], x)];
    let (bu, bw) = (times(&u), times(&w));
    let (m00, m01, m11) = (dot(&u, &bu), dot(&u, &bw), dot(&w, &bw));
    let mean = 0.5 * (m00 + m11);
    let half = 0.5 * (m00 - m11);
    let radius = (half * half + m01 * m01).sqrt();
    // The eigenvector of the larger eigenvalue from the row of M - mu I without
    // cancellation; (1, 0) when M is a multiple of the identity.
    let (c0, c1) = if radius == 0.0 {
        (1.0, 0.0)
    } else if half >= 0.0 {
        (half + radius, m01)
    } else {
        (m01, radius - half)
    };
    let norm = c0.hypot(c1);
    let (c0, c1) = (c0 / norm, c1 / norm);
    let high = unit(std::array::from_fn(|k| c0 * u[k] + c1 * w[k]));
    let low = unit(std::array::from_fn(|k| c0 * w[k] - c1 * u[k]));
    ([mean - radius, mean + radius], [low, high])
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, UnitQuaternion, Vector3};

    /// A deterministic stream of numbers in [-1, 1).
    struct Stream(u64);

    impl Stream {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
        std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
    }

    fn sorted_nalgebra(m: &Matrix3<f64>) -> [f64; 3] {
        let mut values: [f64; 3] = m.symmetric_eigenvalues().into();
        values.sort_by(f64::total_cmp);
        values
    }

    fn largest_entry(m: &Matrix3<f64>) -> f64 {
        m.iter().fold(0.0, |x: f64, y| x.max(y.abs()))
    }

    /// Eigenvalues against nalgebra's and against `expected`, the residual and the
    /// orthonormality, all to `ulps` of the largest entry.
    fn check(m: &Matrix3<f64>, expected: Option<[f64; 3]>, ulps: f64) {
        let (values, vectors) = symmetric_eigen(&rows(m));
        let size = largest_entry(m);
        let tolerance = ulps * f64::EPSILON * size;
        let reference = sorted_nalgebra(m);
        for k in 0..3 {
            assert!(
                (values[k] - reference[k]).abs() <= tolerance,
                "{m} {values:?} {reference:?}"
            );
            if let Some(expected) = expected {
                assert!((values[k] - expected[k]).abs() <= tolerance, "{values:?} {expected:?}");
            }
            let v = Vector3::from(vectors[k]);
            // The largest entry of the residual: its 2-norm would overflow at 1e300.
            assert!((m * v - v * values[k]).amax() <= tolerance, "residual {k} of {m}");
            for (j, other) in vectors.iter().enumerate() {
                let overlap = v.dot(&Vector3::from(*other));
                let delta = if j == k { 1.0 } else { 0.0 };
                assert!((overlap - delta).abs() <= ulps * f64::EPSILON, "orthonormality {k} {j}");
            }
        }
        assert!(values[0] <= values[1] && values[1] <= values[2]);
    }

    fn random_rotation(stream: &mut Stream) -> Matrix3<f64> {
        let axis = Vector3::new(stream.next(), stream.next(), stream.next());
        UnitQuaternion::from_scaled_axis(axis * 3.0)
            .to_rotation_matrix()
            .into_inner()
    }

    #[test]
    fn random_matrices_agree_with_nalgebra() {
        let mut stream = Stream(7);
        for _ in 0..2000 {
            let m = Matrix3::from_fn(|_, _| stream.next());
            check(&(m + m.transpose()), None, 16.0);
        }
    }

    #[test]
    fn clustered_eigenvalues_keep_their_digits() {
        let mut stream = Stream(11);
        let spectra = [
            [1.0, 1.0 + 1e-9, 5.0],
            [1.0, 1.0, 1.0],
            [1.0, 1.0 + 1e-15, 1.0 + 2e-15],
            [-3.0, 2.0, 2.0 + 1e-12],
            [1e-12, 1.0, 1.0 + 1e-13],
            [0.0, 0.0, 1.0],
            [-1.0, 0.0, 1.0],
            [2.0, 2.0 + 1e-7, 2.0 + 2e-7],
        ];
        for spectrum in spectra {
            for _ in 0..200 {
                let q = random_rotation(&mut stream);
                let m = q * Matrix3::from_diagonal(&Vector3::from(spectrum)) * q.transpose();
                let m = (m + m.transpose()) * 0.5;
                check(&m, Some(spectrum), 32.0);
            }
        }
    }

    #[test]
    fn tiny_and_huge_matrices_scale() {
        let mut stream = Stream(13);
        for _ in 0..200 {
            let q = random_rotation(&mut stream);
            let d = Vector3::new(stream.next(), 1.0 + 1e-10 * stream.next(), 1.0);
            let m = q * Matrix3::from_diagonal(&d) * q.transpose();
            let m = (m + m.transpose()) * 0.5;
            let (unit, _) = symmetric_eigen(&rows(&m));
            for scale in [1e-300, 1e300, 2f64.powi(-1000)] {
                let (values, _) = symmetric_eigen(&rows(&(m * scale)));
                for k in 0..3 {
                    let tolerance = 16.0 * f64::EPSILON * largest_entry(&m) * scale;
                    assert!((values[k] - unit[k] * scale).abs() <= tolerance, "{scale:e} {values:?}");
                }
                check(&(m * scale), None, 16.0);
            }
        }
    }

    #[test]
    fn diagonal_zero_and_non_finite_matrices() {
        let diagonal = Matrix3::from_diagonal(&Vector3::new(3.0, -1.0, 2.0));
        let (values, _) = symmetric_eigen(&rows(&diagonal));
        assert_eq!(values, [-1.0, 2.0, 3.0]);
        assert_eq!(symmetric_eigen(&[[0.0; 3]; 3]).0, [0.0; 3]);
        let (values, _) = symmetric_eigen(&rows(&(Matrix3::identity() * 4.0)));
        assert_eq!(values, [4.0; 3]);
        let mut broken = rows(&diagonal);
        broken[1][2] = f64::NAN;
        assert!(symmetric_eigen(&broken).0.iter().all(|v| v.is_nan()));
        broken[1][2] = f64::INFINITY;
        assert!(symmetric_eigen(&broken).0.iter().all(|v| v.is_nan()));
    }
}
