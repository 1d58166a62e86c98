//! The two products of 3-vectors as plain arrays, for the closed forms that avoid
//! nalgebra's general routines (the straight pose's adjugate, the 3x3 eigenvectors).

/// `x × y`.
pub(crate) fn cross(x: &[f64; 3], y: &[f64; 3]) -> [f64; 3] {
    [
        x[1] * y[2] - x[2] * y[1],
        x[2] * y[0] - x[0] * y[2],
        x[0] * y[1] - x[1] * y[0],
    ]
}

/// `x · y`.
pub(crate) fn dot(x: &[f64; 3], y: &[f64; 3]) -> f64 {
    x[0] * y[0] + x[1] * y[1] + x[2] * y[2]
}
