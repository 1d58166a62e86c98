//! One Newton step of the catenary KKT system with the two horizontal equations
//! eliminated (docs/SPEC.md section 3).
//!
//! The horizontal equations `A H = F_xy` (`A = [u_x; u_y]`, constant) are linear, so
//! a Newton step `delta` meets them exactly when `delta = delta_0 + N y`, where
//! `delta_0 = -A^+ g_xy` (`A^+ = A^T (A A^T)^-1`) and the columns of `N` are an
//! orthonormal basis of the null space of `A`. Multiplying the stationarity rows
//! `W delta - J^T nu = -grad f` by `N^T` removes the two horizontal multipliers
//! (`N^T A^T = 0`), which leaves the 3x3 system
//! `[N^T W N, -N^T v'; v'^T N, 0] [y; nu_z] = [-N^T (grad f + W delta_0); -g_z - v'^T delta_0]`
//! (`v' = dV_P/dH`, the vertical row of J). It has the same solution as the 7x7 KKT
//! system, for the cost of a 3x3 one; only `nu_z` enters the Hessian
//! `W = grad^2 f - nu_z grad^2 (sum V_P)`.

use nalgebra::{Matrix2, Matrix3, Vector3, Vector4};

use super::{solve3, Problem};

/// The Hessian of the Lagrangian, `W = grad^2 f - nu_z grad^2 (sum V_P)`: with
/// `f = (1/4) sum (T_i - mean T)^2` it is `(1/2) D (I - 11^T/4) D + diag(d)` with
/// `D = diag(dT_i/dH_i)` and `d_i = (1/2)(T_i - mean T) T_i'' - nu_z V_i''`, applied to
/// a vector without forming the 4x4 matrix.
pub(crate) struct LagrangianHessian {
    /// `dT_i/dH_i`.
    pub tension_slopes: Vector4<f64>,
    /// `d_i`.
    pub diagonal: Vector4<f64>,
}

impl LagrangianHessian {
    /// `W v = (1/2) t' o (x - mean x) + d o v`, `x = t' o v`.
    fn apply(&self, v: &Vector4<f64>) -> Vector4<f64> {
        let (t, d) = (&self.tension_slopes, &self.diagonal);
        let mean = (t[0] * v[0] + t[1] * v[1] + t[2] * v[2] + t[3] * v[3]) / 4.0;
        Vector4::from_fn(|i, _| 0.5 * t[i] * (t[i] * v[i] - mean) + d[i] * v[i])
    }
}

/// The split of the space of H by the horizontal equations: an orthonormal basis
/// `[n, m]` of their null space (n the chord null vector) and the columns of `A^+`.
pub(crate) struct HorizontalSplit {
    basis: [Vector4<f64>; 2],
    pseudo_inverse: [Vector4<f64>; 2],
}

impl HorizontalSplit {
    /// `None` when the horizontal directions do not span the plane (then the chord
    /// matrix is rank-deficient too, which `Problem::new` refuses).
    pub fn new(problem: &Problem) -> Option<Self> {
        let ux = Vector4::from_fn(|i, _| problem.spans[i].direction[0]);
        let uy = Vector4::from_fn(|i, _| problem.spans[i].direction[1]);
        let inverse = Matrix2::new(ux.dot(&ux), ux.dot(&uy), uy.dot(&ux), uy.dot(&uy)).try_inverse()?;
        let pseudo_inverse = [
            ux * inverse[(0, 0)] + uy * inverse[(1, 0)],
            ux * inverse[(0, 1)] + uy * inverse[(1, 1)],
        ];
        // The chord null vector n solves the horizontal rows too; the second basis
        // vector is the largest column of the projector I - A^+ A with n removed.
        let n = problem.null;
        let mut best = (0.0, Vector4::zeros());
        for k in 0..4 {
            let mut v = -(pseudo_inverse[0] * ux[k] + pseudo_inverse[1] * uy[k]);
            v[k] += 1.0;
            v -= n * n.dot(&v);
            let size = v.norm_squared();
            if size > best.0 {
                best = (size, v);
            }
        }
        if !(best.0 > 0.0 && best.0.is_finite()) {
            return None;
        }
        Some(HorizontalSplit {
            basis: [n, best.1 / best.0.sqrt()],
            pseudo_inverse,
        })
    }

    /// Least-squares `nu_z` of `grad f = J^T nu` (the start of the multiplier):
    /// with the horizontal multipliers eliminated, `(N^T v') . (N^T grad f) / |N^T v'|^2`.
    pub fn least_squares_multiplier(&self, gradient: &Vector4<f64>, vertical_slope: &Vector4<f64>) -> f64 {
        let [n0, n1] = &self.basis;
        let a = [n0.dot(vertical_slope), n1.dot(vertical_slope)];
        let c = [n0.dot(gradient), n1.dot(gradient)];
        let size = a[0] * a[0] + a[1] * a[1];
        if size > 0.0 {
            (a[0] * c[0] + a[1] * c[1]) / size
        } else {
            0.0
        }
    }

    /// The Newton step `delta` of H and the new vertical multiplier `nu_z`, from the
    /// Hessian of the Lagrangian `W`, `grad f`, `v' = dV_P/dH` and the equilibrium
    /// residual `g`; `None` when the reduced system is singular.
    pub fn step(
        &self,
        hessian: &LagrangianHessian,
        gradient: &Vector4<f64>,
        vertical_slope: &Vector4<f64>,
        equilibrium: &Vector3<f64>,
    ) -> Option<(Vector4<f64>, f64)> {
        let [n0, n1] = &self.basis;
        let base = -(self.pseudo_inverse[0] * equilibrium[0] + self.pseudo_inverse[1] * equilibrium[1]);
        let (wn0, wn1) = (hessian.apply(n0), hessian.apply(n1));
        let a = [n0.dot(vertical_slope), n1.dot(vertical_slope)];
        let r = gradient + hessian.apply(&base);
        let matrix = Matrix3::new(
            n0.dot(&wn0),
            n0.dot(&wn1),
            -a[0],
            n1.dot(&wn0),
            n1.dot(&wn1),
            -a[1],
            a[0],
            a[1],
            0.0,
        );
        let rhs = Vector3::new(-n0.dot(&r), -n1.dot(&r), -equilibrium[2] - vertical_slope.dot(&base));
        // By the adjugate (Newton tolerates its rounding; a singular system stops
        // the iteration as the LU did).
        let solution = solve3(&matrix, &rhs)?;
        Some((base + n0 * solution[0] + n1 * solution[1], solution[2]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix4;

    #[test]
    fn the_hessian_product_equals_the_matrix_product() {
        let hessian = LagrangianHessian {
            tension_slopes: Vector4::new(1.3, -0.2, 4.0e3, 0.7),
            diagonal: Vector4::new(-2.0, 1e-6, 3.5, 0.0),
        };
        let t = &hessian.tension_slopes;
        let matrix = Matrix4::from_fn(|i, k| {
            let mean_term = if i == k { 0.75 } else { -0.25 };
            0.5 * mean_term * t[i] * t[k] + if i == k { hessian.diagonal[i] } else { 0.0 }
        });
        for v in [Vector4::new(1.0, 2.0, -3.0, 0.5), Vector4::new(-1e3, 0.0, 1e-4, 7.0)] {
            let (a, b) = (hessian.apply(&v), matrix * v);
            assert!((a - b).amax() <= 1e-12 * b.amax(), "{a} vs {b}");
        }
    }
}
