//! The two cable models of docs/SPEC.md section 2, one cable at a time.
//!
//! A cable runs from the end-effector P to its pulley exit point B. Its geometry is
//! the horizontal span `l`, the vertical span `c = z_B - z_P` and the horizontal unit
//! vector from P towards B. The catenary functions are generic over
//! [`num_dual::DualNum`] so that the tension solver gets exact first and second
//! derivatives with respect to the horizontal force H from the same formulas.

use num_dual::DualNum;
use serde::{Deserialize, Serialize};

use crate::error::InputError;

/// Which cable model to use (the paper's `s`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CableModel {
    /// s = 1: massless straight cable.
    Straight,
    /// s = 2: inextensible catenary under its own weight.
    Catenary,
}

impl CableModel {
    /// Both models, straight first (the paper's order s = 1, 2).
    pub const ALL: [CableModel; 2] = [CableModel::Straight, CableModel::Catenary];

    /// `"straight"` or `"catenary"`.
    pub fn name(self) -> &'static str {
        match self {
            CableModel::Straight => "straight",
            CableModel::Catenary => "catenary",
        }
    }
}

impl std::str::FromStr for CableModel {
    type Err = InputError;
    fn from_str(text: &str) -> Result<Self, InputError> {
        match text {
            "straight" | "1" => Ok(CableModel::Straight),
            "catenary" | "2" => Ok(CableModel::Catenary),
            other => Err(InputError::invalid(
                "model",
                format!("expected \"straight\" or \"catenary\", got {other:?}"),
            )),
        }
    }
}

/// Where a cable runs: from the end-effector P to the pulley B (docs/SPEC.md section 2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CableSpan {
    /// Horizontal span `l = |(B - P)_xy|`, m (positive).
    pub horizontal: f64,
    /// Vertical span `c = z_B - z_P`, m (positive when the pulley is above P).
    pub vertical: f64,
    /// Horizontal unit vector from P towards B.
    pub direction: [f64; 2],
}

impl CableSpan {
    /// The span from `position` to `pulley`. `min_horizontal` is the smallest
    /// horizontal span accepted: a cable exactly above or below P has no horizontal
    /// direction and is rejected.
    pub fn between(
        position: [f64; 3],
        pulley: [f64; 3],
        min_horizontal: f64,
        cable: usize,
    ) -> Result<Self, InputError> {
        let dx = pulley[0] - position[0];
        let dy = pulley[1] - position[1];
        // Plain sqrt: metre-scale spans cannot overflow, and libm's hypot is slow.
        let horizontal = (dx * dx + dy * dy).sqrt();
        if horizontal.is_nan() || horizontal <= min_horizontal {
            return Err(InputError::invalid(
                "pose.position",
                format!(
                    "the end-effector is directly under pulley {} (horizontal span {horizontal:.3e} m): \
                     the cable has no horizontal direction",
                    cable + 1
                ),
            ));
        }
        Ok(CableSpan {
            horizontal,
            vertical: pulley[2] - position[2],
            direction: [dx / horizontal, dy / horizontal],
        })
    }

    /// Chord slope `c / l`.
    pub fn chord_slope(&self) -> f64 {
        self.vertical / self.horizontal
    }

    /// Chord length `sqrt(l^2 + c^2)`.
    pub fn chord_length(&self) -> f64 {
        (self.horizontal * self.horizontal + self.vertical * self.vertical).sqrt()
    }
}

/// Everything one cable reports (docs/SPEC.md section 3): forces, slopes, length and sag.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CableState {
    /// Horizontal force H, N.
    pub horizontal_force: f64,
    /// Tension at the end-effector end T_P, N.
    pub tension_effector: f64,
    /// Tension at the pulley end T_B, N.
    pub tension_pulley: f64,
    /// Vertical force the cable exerts on P, `V_P = H tan(gamma_P)`, N.
    pub vertical_force_effector: f64,
    /// Slope at P, `tan(gamma_P)` (negative when the cable arrives from below).
    pub slope_effector: f64,
    /// Slope at the pulley, `tan(gamma_B)`.
    pub slope_pulley: f64,
    /// Chord slope `c / l`.
    pub chord_slope: f64,
    /// Cable length L, m.
    pub length: f64,
    /// Sag d: largest vertical gap between cable and chord, m.
    pub sag: f64,
    /// Sag-to-span ratio `d / l`.
    pub sag_ratio: f64,
}

impl CableState {
    /// The massless straight cable pulling with horizontal force `horizontal_force`:
    /// `T = H |B - P| / l`, slope `c / l`, length `|B - P|`, sag 0.
    pub fn straight(span: &CableSpan, horizontal_force: f64) -> Self {
        let chord_slope = span.chord_slope();
        let length = span.chord_length();
        let tension = horizontal_force * length / span.horizontal;
        CableState {
            horizontal_force,
            tension_effector: tension,
            tension_pulley: tension,
            vertical_force_effector: horizontal_force * chord_slope,
            slope_effector: chord_slope,
            slope_pulley: chord_slope,
            chord_slope,
            length,
            sag: 0.0,
            sag_ratio: 0.0,
        }
    }

    /// The catenary with weight per metre `weight` and horizontal force `H > 0`
    /// (docs/SPEC.md section 2): with `beta = w l / (2H)`,
    /// `alpha = beta + asinh(beta (c/l) / sinh beta)`:
    /// `tan(gamma_B) = sinh alpha`, `tan(gamma_P) = sinh(alpha - 2 beta)`,
    /// `T_P = H cosh(alpha - 2 beta)`, `T_B = H cosh alpha`,
    /// `L = sqrt(c^2 + (2H/w)^2 sinh^2 beta)`,
    /// `d = (H/w)[cosh alpha - sqrt(1 + c^2/l^2) - (c/l)(alpha - asinh(c/l))]`.
    pub fn catenary(span: &CableSpan, weight: f64, horizontal_force: f64) -> Self {
        catenary_state_and_tension_slope(span, weight, horizontal_force).0
    }

    /// True when every number of the state is finite.
    pub fn is_finite(&self) -> bool {
        [
            self.horizontal_force,
            self.tension_effector,
            self.tension_pulley,
            self.vertical_force_effector,
            self.slope_effector,
            self.slope_pulley,
            self.chord_slope,
            self.length,
            self.sag,
            self.sag_ratio,
        ]
        .iter()
        .all(|x| x.is_finite())
    }

    /// The state of a cable of either model.
    pub fn of_model(model: CableModel, span: &CableSpan, weight: f64, horizontal_force: f64) -> Self {
        match model {
            CableModel::Straight => CableState::straight(span, horizontal_force),
            CableModel::Catenary => CableState::catenary(span, weight, horizontal_force),
        }
    }
}

/// [`CableState::catenary`] with `dT_P/dH = cosh phi + H sinh phi dphi/dH` (the
/// taut-branch test of docs/SPEC.md section 10.3), from the same hyperbolic functions.
pub(crate) fn catenary_state_and_tension_slope(
    span: &CableSpan,
    weight: f64,
    horizontal_force: f64,
) -> (CableState, f64) {
    let h = horizontal_force;
    // One expm1 for sinh b and cosh b; alpha and phi by the addition theorem
    // (`sinh_cosh_ends`), the sag from the same sinh b.
    let beta = 0.5 * weight * span.horizontal / h;
    let (sinh_beta, cosh_beta) = sinh_cosh(beta);
    let s = span.chord_slope() * beta / sinh_beta;
    let root = (1.0 + s * s).sqrt();
    let [(sinh_alpha, cosh_alpha), (sinh_phi, cosh_phi)] = sinh_cosh_ends(s, root, beta, sinh_beta, cosh_beta);
    let sag = sag_given_beta(span, weight, h, beta, sinh_beta);
    let (_, phi_b) = phi_slope(span.chord_slope(), beta, sinh_beta, cosh_beta, root);
    let tension_slope = cosh_phi - sinh_phi * beta * phi_b;
    let state = CableState {
        horizontal_force: h,
        tension_effector: h * cosh_phi,
        tension_pulley: h * cosh_alpha,
        vertical_force_effector: h * sinh_phi,
        slope_effector: sinh_phi,
        slope_pulley: sinh_alpha,
        chord_slope: span.chord_slope(),
        length: {
            let projected = 2.0 * h / weight * sinh_beta;
            (span.vertical * span.vertical + projected * projected).sqrt()
        },
        sag,
        sag_ratio: sag / span.horizontal,
    };
    (state, tension_slope)
}

/// `beta = w l / (2H)` and `alpha = beta + asinh(beta (c/l) / sinh beta)` of docs/SPEC.md
/// section 2, with `sinh beta`.
fn catenary_angles(span: &CableSpan, weight: f64, h: f64) -> (f64, f64, f64) {
    let beta = 0.5 * weight * span.horizontal / h;
    let (sinh_beta, _) = sinh_cosh(beta);
    (beta, beta + asinh(beta / sinh_beta * span.chord_slope()), sinh_beta)
}

/// `(sinh x, cosh x)` from one `expm1`, accurate for small and large x alike:
/// with `e = expm1(x)`, `sinh x = e (1 + 1/(1+e)) / 2`, `cosh x = 1 + e^2 / (2(1+e))`.
fn sinh_cosh(x: f64) -> (f64, f64) {
    let e = x.abs().exp_m1();
    let sinh = 0.5 * e * (1.0 + 1.0 / (1.0 + e));
    (sinh.copysign(x), 1.0 + 0.5 * e * e / (1.0 + e))
}

/// `asinh x = sign(x) log1p(|x| + x^2 / (1 + sqrt(1 + x^2)))`, without the `hypot`
/// that the standard library's version spends most of its time in.
fn asinh(x: f64) -> f64 {
    let a = x.abs();
    (a + a * a / (1.0 + (1.0 + a * a).sqrt())).ln_1p().copysign(x)
}

/// The ends of one catenary: what a Newton step of the solver evaluates per cable,
/// and the unit of the speed benchmarks ("the floor", BENCHMARKS.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CatenaryEnds {
    /// Slope at P, `tan(gamma_P) = sinh(phi)`.
    pub slope_effector: f64,
    /// Tension at P, `T_P = H cosh(phi)`, N.
    pub tension_effector: f64,
    /// Tension at the pulley, `T_B = T_P + w c`, N.
    pub tension_pulley: f64,
    /// Cable length `L = sqrt(c^2 + (2H/w)^2 sinh^2 b)`, m.
    pub length: f64,
}

/// [`CatenaryEnds`] of the catenary with weight per metre `weight` and horizontal
/// force `h > 0` (docs/SPEC.md section 2): with `b = w l / (2H)` and
/// `phi = asinh(k b / sinh b) - b` (`k = c/l`, `phi = alpha - 2 beta`), one `expm1`
/// for `sinh b`, one `log1p` for the asinh and one `expm1` for `sinh phi, cosh phi`;
/// `T_B - T_P = w c` holds for every catenary.
pub fn catenary_ends(span: &CableSpan, weight: f64, h: f64) -> CatenaryEnds {
    let b = 0.5 * weight * span.horizontal / h;
    let (sinh_b, _) = sinh_cosh(b);
    let (sinh_phi, cosh_phi) = sinh_cosh(asinh(span.chord_slope() * b / sinh_b) - b);
    let tension_effector = h * cosh_phi;
    let projected = 2.0 * h / weight * sinh_b;
    CatenaryEnds {
        slope_effector: sinh_phi,
        tension_effector,
        tension_pulley: tension_effector + weight * span.vertical,
        length: (span.vertical * span.vertical + projected * projected).sqrt(),
    }
}

/// `V_P = H sinh(phi)`, `phi = asinh(k b / sinh b) - b`, `b = w l / (2H)`: the
/// vertical force of a catenary on P alone, for the face search of the solver.
pub(crate) fn catenary_vertical_force(span: &CableSpan, weight: f64, h: f64) -> f64 {
    let b = 0.5 * weight * span.horizontal / h;
    let (sinh_b, cosh_b) = sinh_cosh(b);
    let s = span.chord_slope() * b / sinh_b;
    let (sinh_phi, _) = sinh_cosh_phi(s, (1.0 + s * s).sqrt(), b, sinh_b, cosh_b);
    h * sinh_phi
}

/// Largest `sqrt(1+s^2) cosh b + |s| sinh b` for which [`sinh_cosh_phi`] uses the
/// addition theorem: the cancellation then costs at most 4 bits of `cosh phi >= 1`
/// (and of `sinh phi` against that scale).
const ADDITION_SCALE: f64 = 16.0;

/// `(sinh phi, cosh phi)` for `phi = asinh(s) - b`, given `root = sqrt(1 + s^2)`,
/// `sinh b` and `cosh b`: by the addition theorem `sinh phi = s cosh b - root sinh b`,
/// `cosh phi = root cosh b - s sinh b`, which saves the `log1p` of the asinh and the
/// `expm1` of the sinh (taut cables, `b` and `s` of order 1); through phi itself
/// where the two terms are large enough to cancel (deep sags).
fn sinh_cosh_phi(s: f64, root: f64, b: f64, sinh_b: f64, cosh_b: f64) -> (f64, f64) {
    if root * cosh_b + s.abs() * sinh_b <= ADDITION_SCALE {
        (s * cosh_b - root * sinh_b, root * cosh_b - s * sinh_b)
    } else {
        sinh_cosh(asinh(s) - b)
    }
}

/// `[(sinh alpha, cosh alpha), (sinh phi, cosh phi)]` for `alpha = asinh(s) + b` and
/// `phi = asinh(s) - b`: both by the addition theorem under the same bound as
/// [`sinh_cosh_phi`] (which also bounds the cancellation of `s cosh b + root sinh b`
/// for `s < 0`), else through asinh.
fn sinh_cosh_ends(s: f64, root: f64, b: f64, sinh_b: f64, cosh_b: f64) -> [(f64, f64); 2] {
    if root * cosh_b + s.abs() * sinh_b <= ADDITION_SCALE {
        [
            (s * cosh_b + root * sinh_b, root * cosh_b + s * sinh_b),
            (s * cosh_b - root * sinh_b, root * cosh_b - s * sinh_b),
        ]
    } else {
        let a = asinh(s);
        [sinh_cosh(a + b), sinh_cosh(a - b)]
    }
}

/// `ds/db` and `dphi/db` for `s = k b / sinh b`, `phi = asinh(s) - b` (`root = sqrt(1+s^2)`):
/// `ds/db = k (sinh b - b cosh b) / sinh^2 b`, `dphi/db = (ds/db) / root - 1`; with
/// `db/dH = -b/H`, `dphi/dH = -(b/H) dphi/db`.
fn phi_slope(k: f64, b: f64, sinh_b: f64, cosh_b: f64, root: f64) -> (f64, f64) {
    let s_b = k * (sinh_b - b * cosh_b) / (sinh_b * sinh_b);
    (s_b, s_b / root - 1.0)
}

/// `T_P` and `V_P` of a catenary with their first and second derivatives in H, as
/// `[value, d/dH, d^2/dH^2]`: the formulas of [`CableState::catenary`] with the chain
/// rule written out, about three times cheaper than dual numbers (the Newton
/// solvers evaluate it four times per iteration). With `b = w l / (2H)`,
/// `s = k b / sinh b` and `phi = asinh(s) - b`: `T_P = H cosh phi`, `V_P = H sinh phi`.
pub(crate) fn catenary_end_derivatives(span: &CableSpan, weight: f64, h: f64) -> ([f64; 3], [f64; 3]) {
    let k = span.chord_slope();
    let b = 0.5 * weight * span.horizontal / h;
    let (sinh_b, cosh_b) = sinh_cosh(b);
    let s = k * b / sinh_b;
    let root = (1.0 + s * s).sqrt();
    let (s_b, phi_b) = phi_slope(k, b, sinh_b, cosh_b, root);
    let lag = sinh_b - b * cosh_b;
    let s_bb = k * (-b * sinh_b * sinh_b - 2.0 * cosh_b * lag) / (sinh_b * sinh_b * sinh_b);
    let phi_bb = s_bb / root - s * s_b * s_b / (root * root * root);
    let (b_h, b_hh) = (-b / h, 2.0 * b / (h * h));
    let phi_h = phi_b * b_h;
    let phi_hh = phi_bb * b_h * b_h + phi_b * b_hh;
    let (sinh_phi, cosh_phi) = sinh_cosh_phi(s, root, b, sinh_b, cosh_b);
    let tension = [
        h * cosh_phi,
        cosh_phi + h * sinh_phi * phi_h,
        2.0 * sinh_phi * phi_h + h * cosh_phi * phi_h * phi_h + h * sinh_phi * phi_hh,
    ];
    let vertical = [
        h * sinh_phi,
        sinh_phi + h * cosh_phi * phi_h,
        2.0 * cosh_phi * phi_h + h * sinh_phi * phi_h * phi_h + h * cosh_phi * phi_hh,
    ];
    (tension, vertical)
}

/// Catenary sag `d(H)` of docs/SPEC.md section 2, generic so that its derivative in H is exact.
///
/// The formula `d = (H/w)[cosh alpha - sqrt(1 + k^2) - k(alpha - asinh k)]` (k = c/l)
/// loses every digit to cancellation for light or taut cables (H/w huge, bracket tiny).
/// With `delta = alpha - asinh k` the bracket is rewritten exactly as
/// `sqrt(1 + k^2) 2 sinh^2(delta/2) + k (sinh delta - delta)`, and delta itself as
/// `beta + asinh(x) - asinh(k)`, `x = k beta / sinh beta`, through
/// `asinh x - asinh k = asinh((x^2 - k^2) / (x sqrt(1+k^2) + k sqrt(1+x^2)))`, with
/// `beta / sinh beta - 1` and `sinh delta - delta` from their series when small.
pub(crate) fn catenary_sag<D: DualNum<Primitive = f64> + Copy>(span: &CableSpan, weight: f64, h: D) -> D {
    let beta = h.recip() * (0.5 * weight * span.horizontal);
    sag_given_beta(span, weight, h, beta, beta.sinh())
}

/// [`catenary_sag`] given `beta = w l / (2H)` and `sinh beta`, which the cable state
/// has already computed.
fn sag_given_beta<D: DualNum<Primitive = f64> + Copy>(span: &CableSpan, weight: f64, h: D, beta: D, sinh_beta: D) -> D {
    let k = span.chord_slope();
    let secant = (1.0 + k * k).sqrt();
    // m = beta / sinh(beta) - 1
    let m = if beta.re().abs() < 1e-2 {
        let b2 = beta * beta;
        b2 * (-1.0 / 6.0) + b2 * b2 * (7.0 / 360.0) - b2 * b2 * b2 * (31.0 / 15120.0)
    } else {
        beta / sinh_beta - 1.0
    };
    let x = (m + 1.0) * k;
    let asinh_difference = if k == 0.0 {
        D::from(0.0)
    } else {
        dual_asinh(m * (m + 2.0) * (k * k) / (x * secant + (x * x + 1.0).sqrt() * k))
    };
    let delta = beta + asinh_difference;
    let half = (delta * 0.5).sinh();
    // sinh(delta) - delta, with sinh(delta) = 2 sinh(delta/2) cosh(delta/2)
    let sinh_excess = if delta.re().abs() < 1e-2 {
        let d2 = delta * delta;
        delta * d2 * (1.0 / 6.0) + delta * d2 * d2 * (1.0 / 120.0) + delta * d2 * d2 * d2 * (1.0 / 5040.0)
    } else {
        half * (half * half + 1.0).sqrt() * 2.0 - delta
    };
    h * (1.0 / weight) * (half * half * (2.0 * secant) + sinh_excess * k)
}

/// [`asinh`] for dual numbers too: `sign(x) log1p(|x| + x^2 / (1 + sqrt(1 + x^2)))`,
/// without the `hypot` of the standard library's version.
fn dual_asinh<D: DualNum<Primitive = f64> + Copy>(x: D) -> D {
    let negative = x.re() < 0.0;
    let a = if negative { -x } else { x };
    let value = (a + a * a / ((a * a + 1.0).sqrt() + 1.0)).ln_1p();
    if negative {
        -value
    } else {
        value
    }
}

/// Points of the catenary profile from P (`s = 0`) to B (`s = l`), as
/// `(horizontal distance from P, height above P)`:
/// `z(s) = (H/w)[cosh(w s / H + alpha - 2 beta) - cosh(alpha - 2 beta)]`.
pub fn catenary_profile(span: &CableSpan, weight: f64, horizontal_force: f64, points: usize) -> Vec<[f64; 2]> {
    let (beta, alpha, _) = catenary_angles(span, weight, horizontal_force);
    let start = alpha - 2.0 * beta;
    let scale = horizontal_force / weight;
    let last = points.max(2) - 1;
    (0..=last)
        .map(|i| {
            let s = span.horizontal * i as f64 / last as f64;
            [s, scale * ((s / scale + start).cosh() - start.cosh())]
        })
        .collect()
}

/// The tension along a cable at the stations of [`catenary_profile`] (`points`
/// evenly spaced horizontal distances from P to B), N: on the catenary
/// `T(s) = H cosh(w s / H + alpha - 2 beta)` (docs/SPEC.md section 2: `T_P` at `s = 0`,
/// `T_B` at `s = l`); on a straight cable the constant `T = H |B - P| / l`.
pub fn tension_profile(
    model: CableModel,
    span: &CableSpan,
    weight: f64,
    horizontal_force: f64,
    points: usize,
) -> Vec<f64> {
    let last = points.max(2) - 1;
    match model {
        CableModel::Straight => vec![CableState::straight(span, horizontal_force).tension_effector; last + 1],
        CableModel::Catenary => {
            let (beta, alpha, _) = catenary_angles(span, weight, horizontal_force);
            let start = alpha - 2.0 * beta;
            let scale = horizontal_force / weight;
            (0..=last)
                .map(|i| {
                    let s = span.horizontal * i as f64 / last as f64;
                    horizontal_force * sinh_cosh(s / scale + start).1
                })
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Dual2_64, DualNum};

    #[test]
    fn the_tension_profile_runs_from_t_p_to_t_b_and_is_h_sqrt_one_plus_slope_squared() {
        let span = CableSpan {
            horizontal: 80.0,
            vertical: 13.0,
            direction: [1.0, 0.0],
        };
        let (w, h) = (0.188 * 9.8, 900.0);
        let state = CableState::catenary(&span, w, h);
        let t = tension_profile(CableModel::Catenary, &span, w, h, 41);
        assert_eq!(t.len(), 41);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b;
        assert!(
            close(t[0], state.tension_effector) && close(t[40], state.tension_pulley),
            "{t:?}"
        );
        // Independently: the slope of the profile z(s) at each station, T = H sqrt(1 + z'^2).
        let profile = catenary_profile(&span, w, h, 41);
        for k in 1..40 {
            let slope = (profile[k + 1][1] - profile[k - 1][1]) / (profile[k + 1][0] - profile[k - 1][0]);
            let want = h * (1.0 + slope * slope).sqrt();
            assert!((t[k] - want).abs() <= 1e-5 * want, "station {k}: {} vs {want}", t[k]);
        }
        let straight = tension_profile(CableModel::Straight, &span, w, h, 3);
        assert_eq!(straight, vec![CableState::straight(&span, h).tension_effector; 3]);
    }

    #[test]
    fn fast_hyperbolic_functions_match_the_standard_library() {
        for x in [
            -30.0, -2.5, -0.7, -1e-3, -1e-9, 0.0, 1e-12, 1e-6, 0.01, 0.3, 1.0, 4.0, 25.0,
        ] {
            let (sinh, cosh) = sinh_cosh(x);
            assert!(
                (sinh - f64::sinh(x)).abs() <= 4.0 * f64::EPSILON * f64::sinh(x).abs(),
                "sinh {x}"
            );
            assert!(
                (cosh - f64::cosh(x)).abs() <= 4.0 * f64::EPSILON * f64::cosh(x),
                "cosh {x}"
            );
            assert!(
                (asinh(x) - f64::asinh(x)).abs() <= 4.0 * f64::EPSILON * f64::asinh(x).abs(),
                "asinh {x}"
            );
            assert!(
                (dual_asinh(x) - f64::asinh(x)).abs() <= 4.0 * f64::EPSILON * f64::asinh(x).abs(),
                "dual asinh {x}"
            );
            let dual = dual_asinh(num_dual::Dual64::from_re(x).derivative());
            let slope = 1.0 / f64::sqrt(1.0 + x * x);
            assert!((dual.eps - slope).abs() <= 4.0 * f64::EPSILON * slope, "asinh' {x}");
        }
    }

    #[test]
    fn addition_theorem_equals_the_hyperbolic_functions_of_phi() {
        for s in [-30.0, -3.0, -0.4, -1e-9, 0.0, 1e-7, 0.2, 1.0, 2.5, 15.0] {
            for b in [1e-12, 1e-6, 1e-3, 0.05, 0.3, 1.0, 2.0, 5.0, 40.0] {
                let (sinh_b, cosh_b) = sinh_cosh(b);
                let root = f64::sqrt(1.0 + s * s);
                let (sinh_phi, cosh_phi) = sinh_cosh_phi(s, root, b, sinh_b, cosh_b);
                let phi = f64::asinh(s) - b;
                // Against the scale cosh(phi) of the tension, as the solver uses them.
                let scale = f64::cosh(phi);
                assert!(
                    (sinh_phi - f64::sinh(phi)).abs() <= 1e-14 * scale,
                    "sinh at s={s} b={b}"
                );
                assert!((cosh_phi - scale).abs() <= 1e-14 * scale, "cosh at s={s} b={b}");
                // Both ends as the cable state computes them.
                let [(sinh_alpha, cosh_alpha), ends_phi] = sinh_cosh_ends(s, root, b, sinh_b, cosh_b);
                assert_eq!(ends_phi, (sinh_phi, cosh_phi));
                let alpha = f64::asinh(s) + b;
                let scale = f64::cosh(alpha);
                assert!(
                    (sinh_alpha - f64::sinh(alpha)).abs() <= 1e-14 * scale,
                    "sinh alpha at s={s} b={b}"
                );
                assert!((cosh_alpha - scale).abs() <= 1e-14 * scale, "cosh alpha at s={s} b={b}");
            }
        }
    }

    #[test]
    fn catenary_ends_equal_the_cable_state() {
        for (l, c, w, h) in [
            (100.0, 13.0, 1.8424, 800.0),
            (20.0, -4.0, 1.8, 30.0),
            (5.0, 20.0, 0.5, 100.0),
        ] {
            let span = CableSpan {
                horizontal: l,
                vertical: c,
                direction: [1.0, 0.0],
            };
            let ends = catenary_ends(&span, w, h);
            let (state, tension_slope) = catenary_state_and_tension_slope(&span, w, h);
            let slope = catenary_end_derivatives(&span, w, h).0[1];
            assert!(
                (tension_slope - slope).abs() <= 1e-12 * slope.abs().max(1.0),
                "dT/dH at h={h}"
            );
            let pairs = [
                (ends.slope_effector, state.slope_effector),
                (ends.tension_effector, state.tension_effector),
                (ends.tension_pulley, state.tension_pulley),
                (ends.length, state.length),
            ];
            for (a, b) in pairs {
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                    "{a} vs {b} at l={l} c={c} h={h}"
                );
            }
        }
    }

    #[test]
    fn hand_derivatives_equal_the_dual_numbers() {
        for (l, c, w, h) in [
            (100.0, 13.0, 1.8424, 800.0),
            (20.0, -4.0, 1.8, 30.0),
            (130.0, 23.0, 1.8424, 9000.0),
            (5.0, 20.0, 0.5, 100.0),
        ] {
            let span = CableSpan {
                horizontal: l,
                vertical: c,
                direction: [1.0, 0.0],
            };
            let (tension, vertical) = catenary_end_derivatives(&span, w, h);
            // The same formulas in dual numbers give exact derivatives.
            let hd = Dual2_64::from_re(h).derivative();
            let beta = hd.recip() * (0.5 * w * l);
            let phi = (beta / beta.sinh() * (c / l)).asinh() - beta;
            let pairs = [(tension, hd * phi.cosh()), (vertical, hd * phi.sinh())];
            for (hand, exact) in pairs {
                for (a, b) in hand.iter().zip([exact.re, exact.v1, exact.v2]) {
                    assert!(
                        (a - b).abs() <= 1e-9 * b.abs().max(1e-6),
                        "{a} vs {b} at l={l} c={c} h={h}"
                    );
                }
            }
        }
    }
}
