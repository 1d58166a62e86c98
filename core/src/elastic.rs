//! Irvine's elastic catenary, one cable at a time (docs/SPEC.md section 12).
//!
//! A cable of unstrained length `L0`, weight `w` per unstrained metre and axial
//! stiffness `EA` runs from the end-effector P to its pulley B. `H` is its horizontal
//! force (constant along it) and `V_P` the vertical force it exerts on P, so the
//! vertical force at unstrained arc length `s` from P is `V(s) = V_P + w s` and
//! `V_B = V_P + w L0`. With `a = V_P / H`, `b = V_B / H` Irvine's closed forms are
//!
//! - `l = H L0 / EA + (H / w) (asinh b - asinh a)`,
//! - `c = L0 (V_P + V_B) / (2 EA) + (T_B - T_P) / w`,
//! - `L = L0 + (H^2 / (2 w EA)) [b sqrt(1+b^2) - a sqrt(1+a^2) + asinh b - asinh a]`,
//!
//! `T_P = sqrt(H^2 + V_P^2)`, `T_B = sqrt(H^2 + V_B^2)`. An inextensible cable is
//! `1 / EA = 0` (the *compliance* below). The `1 / w` terms are written as divided
//! differences over `[a, b]` (`b - a = w L0 / H`), so light cables and the straight
//! limit `w -> 0`, `L = L0 (1 + T / EA)`, lose no digits. Every formula is generic over
//! [`num_dual::DualNum`], so Newton and the stiffness get exact derivatives.

use nalgebra::{Matrix2, Vector2};
use num_dual::{Dual2_64, Dual64, DualNum};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::cable::{catenary_end_derivatives, CableSpan, CableState};
use crate::error::InputError;

/// Newton iterations allowed for one cable.
const MAX_ITERATIONS: u32 = 60;
/// Relative step at which the per-cable Newton stops, the step applied: convergence is
/// quadratic, so the error left after a step of 1e-9 is of order 1e-18.
const STEP_TOLERANCE: f64 = 1e-9;
/// Relative step below which the per-cable Newton takes full steps without a line search.
const LOCAL_STEP: f64 = 0.05;
/// Relative span residual at which the per-cable Newton stops (a few ulps).
const RESIDUAL_ROUND_OFF: f64 = 4.0 * f64::EPSILON;

/// The material of a cable: weight per unstrained metre and axial compliance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CableMaterial {
    /// Weight per unstrained metre `w = rho g`, N/m (0 for the massless cable).
    pub weight: f64,
    /// Axial stiffness EA, N; `None` for an inextensible cable.
    pub stiffness: Option<f64>,
}

/// Whether this build has elastic cables in the tension distribution (the `elastic`
/// feature); a robot with EA is refused without it.
pub const AVAILABLE: bool = cfg!(feature = "elastic");

/// Refuses `robot.cable_stiffness` in a build without the `elastic` feature.
pub(crate) fn check_available() -> Result<(), InputError> {
    if AVAILABLE {
        Ok(())
    } else {
        Err(InputError::invalid(
            "robot.cable_stiffness",
            "elastic cables are not in this build of cablestab (feature \"elastic\")",
        ))
    }
}

impl CableMaterial {
    /// Axial stiffness as the tension distribution sees it: `None` (inextensible) in
    /// a build without elastic cables, whose robots cannot have EA.
    pub(crate) fn elastic_stiffness(&self) -> Option<f64> {
        self.stiffness.filter(|_| AVAILABLE)
    }

    /// `1 / EA`, 0 for an inextensible cable.
    pub fn compliance(&self) -> f64 {
        self.stiffness.map_or(0.0, f64::recip)
    }
}

/// Failure of a per-cable solve.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ElasticError {
    /// The geometry itself is unusable (for example P directly under a pulley).
    #[error(transparent)]
    Input(#[from] InputError),
    /// An inextensible cable shorter than the chord cannot reach its pulley.
    #[error(
        "cable {cable}: unstrained length {length} m is shorter than the chord {chord} m and the cable cannot stretch"
    )]
    TooShort {
        /// The cable, numbered from 1.
        cable: usize,
        /// Its unstrained length, m.
        length: f64,
        /// The chord |B - P|, m.
        chord: f64,
    },
    /// Newton did not converge.
    #[error("cable {cable}: the elastic catenary did not converge in {iterations} Newton iterations")]
    NotConverged {
        /// The cable, numbered from 1.
        cable: usize,
        /// Iterations spent.
        iterations: u32,
    },
    /// The Jacobian of Irvine's two equations in `(V_P, L0)` is singular at the
    /// solution, so the derivatives by H of the implicit function theorem do not exist.
    #[error("cable {cable}: the elastic catenary's Jacobian is singular at H = {horizontal_force} N, so its derivatives by H are undefined")]
    SingularJacobian {
        /// The cable, numbered from 1.
        cable: usize,
        /// The horizontal force H, N.
        horizontal_force: f64,
    },
}

/// The spans and stretched length of Irvine's elastic catenary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrvineSpans<D> {
    /// Horizontal span `l`, m.
    pub horizontal: D,
    /// Vertical span `c = z_B - z_P`, m.
    pub vertical: D,
    /// Stretch `L - L0`, m (computed directly, not as a difference).
    pub stretch: D,
}

/// Irvine's closed forms (module documentation): the spans and stretched length of a
/// cable with horizontal force `h > 0`, vertical force on P `v` and unstrained length
/// `l0`.
pub fn irvine_spans<D: DualNum<Primitive = f64> + Copy>(material: &CableMaterial, h: D, v: D, l0: D) -> IrvineSpans<D> {
    let compliance = material.compliance();
    let a = v / h;
    let delta = l0 * material.weight / h;
    let d = divided_differences(a, delta);
    let sum = a * 2.0 + delta;
    IrvineSpans {
        horizontal: l0 * (h * compliance + d.asinh),
        vertical: l0 * (h * sum * (0.5 * compliance) + d.root),
        stretch: l0 * h * (d.area + d.asinh) * (0.5 * compliance),
    }
}

/// The complementary energy of a cable of fixed unstrained length (docs/SPEC.md
/// section 13.3), `Phi(H, V_P) = int_0^L0 T^2 / (2 EA) ds + int_0^L0 T ds`, whose
/// gradient is Irvine's spans: `dPhi/dH = l`, `dPhi/dV_P = c` (so the flexibility is
/// its Hessian). In closed form, without cancellation,
/// `Phi = L0 (H^2 + (V_P^2 + V_P V_B + V_B^2) / 3) / (2 EA) + L0 H (S + A) / 2`,
/// `S` and `A` the divided differences of `t sqrt(1+t^2)` and `asinh t` over `[a, b]`.
pub fn complementary_energy<D: DualNum<Primitive = f64> + Copy>(material: &CableMaterial, h: D, v: D, l0: D) -> D {
    let a = v / h;
    let delta = l0 * material.weight / h;
    let d = divided_differences(a, delta);
    let vb = v + l0 * material.weight;
    let strain = l0 * (h * h + (v * v + v * vb + vb * vb) * (1.0 / 3.0)) * (0.5 * material.compliance());
    strain + l0 * h * (d.area + d.asinh) * 0.5
}

/// Divided differences over `[a, a + delta]` of `asinh t`, `sqrt(1 + t^2)` and
/// `t sqrt(1 + t^2)`, each written without cancellation for small `delta`.
struct DividedDifferences<D> {
    asinh: D,
    root: D,
    area: D,
}

fn divided_differences<D: DualNum<Primitive = f64> + Copy>(a: D, delta: D) -> DividedDifferences<D> {
    let root_a = (a * a + 1.0).sqrt();
    if delta.re() == 0.0 {
        // The derivatives at a: the straight cable.
        return DividedDifferences {
            asinh: root_a.recip(),
            root: a / root_a,
            area: (a * a * 2.0 + 1.0) / root_a,
        };
    }
    let b = a + delta;
    let root_b = (b * b + 1.0).sqrt();
    let sum = a + b;
    // asinh b - asinh a = asinh(x), x = b sqrt(1+a^2) - a sqrt(1+b^2); for a, b of one
    // sign x = delta (a + b) / (b sqrt(1+a^2) + a sqrt(1+b^2)), otherwise no cancellation.
    let (slope, area) = if a.re() * b.re() > 0.0 {
        (
            sum / (b * root_a + a * root_b),
            sum * (a * a + b * b + 1.0) / (b * root_b + a * root_a),
        )
    } else {
        ((b * root_a - a * root_b) / delta, (b * root_b - a * root_a) / delta)
    };
    DividedDifferences {
        asinh: slope * asinh_over_x(slope * delta),
        root: sum / (root_a + root_b),
        area,
    }
}

/// `asinh(x) / x`, by its series near 0.
fn asinh_over_x<D: DualNum<Primitive = f64> + Copy>(x: D) -> D {
    if x.re().abs() < 1e-4 {
        let x2 = x * x;
        x2 * x2 * (3.0 / 40.0) - x2 * (1.0 / 6.0) + 1.0
    } else {
        x.asinh() / x
    }
}

/// Sag of the elastic catenary: the largest vertical gap between cable and chord,
/// reached where the slope `V / H` equals the chord slope `k = c / l`. With
/// `Delta = asinh k - asinh a`:
/// `d = (H / w)[sqrt(1+k^2) 2 sinh^2(Delta/2) - k (sinh Delta - Delta)] + H^2 (k - a)^2 / (2 w EA)`
/// (the first term is the inextensible sag of docs/SPEC.md section 2 written from P).
pub fn elastic_sag<D: DualNum<Primitive = f64> + Copy>(material: &CableMaterial, chord_slope: f64, h: D, v: D) -> D {
    if material.weight == 0.0 {
        return D::from(0.0);
    }
    let k = chord_slope;
    let a = v / h;
    let root_k = (1.0 + k * k).sqrt();
    let root_a = (a * a + 1.0).sqrt();
    let x = if a.re() * k > 0.0 {
        (a * (-1.0) + k) * (a + k) / (a * root_k + root_a * k)
    } else {
        root_a * k - a * root_k
    };
    let angle = x.asinh();
    let sinh_excess = if angle.re().abs() < 1e-2 {
        let d2 = angle * angle;
        angle * d2 * (1.0 / 6.0) + angle * d2 * d2 * (1.0 / 120.0) + angle * d2 * d2 * d2 * (1.0 / 5040.0)
    } else {
        angle.sinh() - angle
    };
    let half = (angle * 0.5).sinh();
    let rise = a * (-1.0) + k;
    (h * (half * half * (2.0 * root_k) - sinh_excess * k) + h * h * rise * rise * (0.5 * material.compliance()))
        * (1.0 / material.weight)
}

/// One cable in equilibrium between P and B: its forces, lengths and sag.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ElasticState {
    /// Horizontal force H, N.
    pub horizontal_force: f64,
    /// Vertical force on P, `V_P`, N.
    pub vertical_force_effector: f64,
    /// Unstrained length L0, m: what the winch pays out.
    pub unstrained_length: f64,
    /// Stretch `L - L0`, m.
    pub stretch: f64,
}

impl ElasticState {
    /// `V_B = V_P + w L0`, N.
    pub fn vertical_force_pulley(&self, material: &CableMaterial) -> f64 {
        self.vertical_force_effector + material.weight * self.unstrained_length
    }

    /// Stretched length `L = L0 + (L - L0)`, m.
    pub fn stretched_length(&self) -> f64 {
        self.unstrained_length + self.stretch
    }

    /// The full cable state of docs/SPEC.md section 3 (tensions, slopes, stretched length, sag).
    pub fn cable_state(&self, material: &CableMaterial, span: &CableSpan) -> CableState {
        let h = self.horizontal_force;
        let v = self.vertical_force_effector;
        let vb = self.vertical_force_pulley(material);
        let sag = elastic_sag(material, span.chord_slope(), h, v);
        CableState {
            horizontal_force: h,
            tension_effector: (h * h + v * v).sqrt(),
            tension_pulley: (h * h + vb * vb).sqrt(),
            vertical_force_effector: v,
            slope_effector: v / h,
            slope_pulley: vb / h,
            chord_slope: span.chord_slope(),
            length: self.stretched_length(),
            sag,
            sag_ratio: sag / span.horizontal,
        }
    }
}

/// Irvine's spans `(l, c)` at `x = (H, V_P, L0)` with their Jacobian in the two
/// variables picked by `unknowns` (0 = H, 1 = V_P, 2 = L0).
pub(crate) fn spans_and_jacobian(
    material: &CableMaterial,
    x: [f64; 3],
    unknowns: [usize; 2],
) -> (Vector2<f64>, Matrix2<f64>) {
    // One forward-mode pass per unknown (two cheap passes beat one vector dual).
    let pass = |unknown: usize| {
        let seed = |k: usize| {
            let d = Dual64::from_re(x[k]);
            if k == unknown {
                d.derivative()
            } else {
                d
            }
        };
        irvine_spans(material, seed(0), seed(1), seed(2))
    };
    let (first, second) = (pass(unknowns[0]), pass(unknowns[1]));
    (
        Vector2::new(first.horizontal.re, first.vertical.re),
        Matrix2::new(
            first.horizontal.eps,
            second.horizontal.eps,
            first.vertical.eps,
            second.vertical.eps,
        ),
    )
}

/// Newton on the two unknowns of `x` picked by `unknowns`, keeping `x[positive] > 0`
/// (step fraction to the boundary) and halving steps that do not reduce the residual.
/// Returns the solution, iterations and the last Jacobian, or `None` when it does not
/// converge.
fn newton(
    material: &CableMaterial,
    span: &CableSpan,
    mut x: [f64; 3],
    unknowns: [usize; 2],
    positive: usize,
) -> Option<([f64; 3], u32, Matrix2<f64>)> {
    let target = Vector2::new(span.horizontal, span.vertical);
    let misfit = |x: &[f64; 3]| {
        let s = irvine_spans(material, x[0], x[1], x[2]);
        (Vector2::new(s.horizontal, s.vertical) - target).norm()
    };
    for iteration in 1..=MAX_ITERATIONS {
        let (spans, jacobian) = spans_and_jacobian(material, x, unknowns);
        let r = spans - target;
        let step = jacobian.lu().solve(&(-r))?;
        if !step.iter().all(|s| s.is_finite()) {
            return None;
        }
        let p = unknowns.iter().position(|&u| u == positive);
        let mut fraction = match p {
            Some(j) if step[j] < -0.9 * x[positive] => -0.9 * x[positive] / step[j],
            _ => 1.0,
        };
        let scale = [x[0].abs() + x[1].abs(), x[0].abs() + x[1].abs(), x[2].abs()];
        // A residual at round-off level cannot be reduced further; a stiff cable's
        // forces are then known only as well as EA times that residual.
        let round_off = r.norm() <= RESIDUAL_ROUND_OFF * (span.horizontal + span.vertical.abs());
        if fraction == 1.0 && (round_off || (0..2).all(|j| step[j].abs() <= STEP_TOLERANCE * scale[unknowns[j]])) {
            // Converged: the last step is far below round-off of the residual's decrease.
            for j in 0..2 {
                x[unknowns[j]] += step[j];
            }
            return Some((x, iteration, jacobian));
        }
        // Small steps are in Newton's quadratic regime: no line search needed.
        if fraction == 1.0 && (0..2).all(|j| step[j].abs() <= LOCAL_STEP * scale[unknowns[j]]) {
            for j in 0..2 {
                x[unknowns[j]] += step[j];
            }
            continue;
        }
        let before = r.norm();
        let mut trial = x;
        for _ in 0..40 {
            trial = x;
            for j in 0..2 {
                trial[unknowns[j]] += fraction * step[j];
            }
            // Accept any decrease; near the root the full step always decreases.
            if misfit(&trial) < before || before == 0.0 {
                break;
            }
            fraction *= 0.5;
        }
        x = trial;
    }
    None
}

/// The inverse direction (winch lengths, docs/SPEC.md section 12.2): for the horizontal
/// force `h` of the tension distribution and the span, the unstrained length `L0` and
/// `V_P` from Irvine's two equations, by Newton from the inextensible catenary.
/// `cable` (0-based) names the cable in errors.
pub fn solve_for_force(
    material: &CableMaterial,
    span: &CableSpan,
    h: f64,
    cable: usize,
) -> Result<ElasticState, ElasticError> {
    if material.weight == 0.0 {
        // Straight elastic cable: T = H |B - P| / l, L = L0 (1 + T / EA).
        let tension = h * span.chord_length() / span.horizontal;
        let stretched = span.chord_length();
        return Ok(ElasticState {
            horizontal_force: h,
            vertical_force_effector: h * span.chord_slope(),
            unstrained_length: stretched / (1.0 + tension * material.compliance()),
            stretch: stretched * tension * material.compliance() / (1.0 + tension * material.compliance()),
        });
    }
    let rigid = CableState::catenary(span, material.weight, h);
    if material.stiffness.is_none() {
        // Inextensible: L0 is the arc length, already in closed form.
        return Ok(ElasticState {
            horizontal_force: h,
            vertical_force_effector: rigid.vertical_force_effector,
            unstrained_length: rigid.length,
            stretch: 0.0,
        });
    }
    let (x, _) = solve_elastic_for_force(material, span, h, cable)?;
    Ok(state_of(material, x))
}

/// [`solve_for_force`] for a cable with weight and EA: `(H, V_P, L0)` and the Jacobian
/// `d(l, c)/d(V_P, L0)` there.
fn solve_elastic_for_force(
    material: &CableMaterial,
    span: &CableSpan,
    h: f64,
    cable: usize,
) -> Result<([f64; 3], Matrix2<f64>), ElasticError> {
    let ([tension, _, _], [vertical, _, _]) = catenary_end_derivatives(span, material.weight, h);
    // The inextensible catenary: T_B = T_P + w c and L = (V_B - V_P) / w (docs/SPEC.md 2), the
    // length from the full formula when the difference would lose the digits.
    let tension_pulley = tension + material.weight * span.vertical;
    let length = if material.weight * span.chord_length() > 1e-6 * h {
        ((tension_pulley * tension_pulley - h * h)
            .sqrt()
            .copysign(tension_pulley)
            - vertical)
            / material.weight
    } else {
        CableState::catenary(span, material.weight, h).length
    };
    let mean_tension = 0.5 * (tension + tension_pulley);
    let start = [h, vertical, length / (1.0 + mean_tension * material.compliance())];
    let (x, _, jacobian) = newton(material, span, start, [1, 2], 2).ok_or(ElasticError::NotConverged {
        cable: cable + 1,
        iterations: MAX_ITERATIONS,
    })?;
    Ok((x, jacobian))
}

fn state_of(material: &CableMaterial, x: [f64; 3]) -> ElasticState {
    let spans = irvine_spans(material, x[0], x[1], x[2]);
    ElasticState {
        horizontal_force: x[0],
        vertical_force_effector: x[1],
        unstrained_length: x[2],
        stretch: spans.stretch,
    }
}

/// The forward direction (docs/SPEC.md section 12.3): for an unstrained length `l0`
/// and the span, `H` and `V_P` from Irvine's two equations, by Newton from `guess`
/// (`(H, V_P)` of a nearby solve) or from the Peyrot-Goulois estimate
/// `lambda = sqrt(3 ((L0^2 - c^2) / l^2 - 1))`, `H = w l / (2 lambda)`,
/// `V_P = (w / 2)(c coth(lambda) - L0)`. The cable must have weight.
pub fn solve_for_length(
    material: &CableMaterial,
    span: &CableSpan,
    l0: f64,
    guess: Option<[f64; 2]>,
    cable: usize,
) -> Result<(ElasticState, u32), ElasticError> {
    solve_for_length_with_jacobian(material, span, l0, guess, cable).map(|(state, iterations, _)| (state, iterations))
}

/// [`solve_for_length`] with its last Newton Jacobian `d(l, c)/d(H, V_P)`, taken at the
/// iterate before the final (relative) step of at most 1e-9: the [`flexibility`] at the
/// solution to that accuracy, without two more dual passes.
pub fn solve_for_length_with_jacobian(
    material: &CableMaterial,
    span: &CableSpan,
    l0: f64,
    guess: Option<[f64; 2]>,
    cable: usize,
) -> Result<(ElasticState, u32, Matrix2<f64>), ElasticError> {
    let chord = span.chord_length();
    if material.stiffness.is_none() && l0 <= chord {
        return Err(ElasticError::TooShort {
            cable: cable + 1,
            length: l0,
            chord,
        });
    }
    let start = match guess {
        Some([h, v]) if h > 0.0 && h.is_finite() && v.is_finite() => [h, v, l0],
        _ => length_guess(material, span, l0),
    };
    let (x, iterations, jacobian) = newton(material, span, start, [0, 1], 0).ok_or(ElasticError::NotConverged {
        cable: cable + 1,
        iterations: MAX_ITERATIONS,
    })?;
    Ok((state_of(material, x), iterations, jacobian))
}

/// A start for [`solve_for_length`]: the Peyrot-Goulois estimate for a sagging cable,
/// the straight elastic cable `T = EA (|B - P| - L0) / L0` when that one is stretched,
/// whichever fits Irvine's equations better.
pub(crate) fn length_guess(material: &CableMaterial, span: &CableSpan, l0: f64) -> [f64; 3] {
    let (l, c, w) = (span.horizontal, span.vertical, material.weight);
    let ratio = (l0 * l0 - c * c) / (l * l) - 1.0;
    let lambda = if ratio > 1e-4 { (3.0 * ratio).sqrt() } else { 0.02 };
    let sagging = [0.5 * w * l / lambda, 0.5 * w * (c / lambda.tanh() - l0), l0];
    let chord = span.chord_length();
    let Some(ea) = material.stiffness.filter(|_| chord > l0) else {
        return sagging;
    };
    let tension = ea * (chord - l0) / l0;
    let straight = [tension * l / chord, tension * c / chord - 0.5 * w * l0, l0];
    let misfit = |x: &[f64; 3]| {
        let s = irvine_spans(material, x[0], x[1], x[2]);
        (s.horizontal - l).hypot(s.vertical - c)
    };
    if misfit(&straight) < misfit(&sagging) {
        straight
    } else {
        sagging
    }
}

/// The in-plane flexibility of a cable with its unstrained length fixed, the symmetric
/// `F = d(l, c) / d(H, V_P)` (Irvine's flexibility matrix), exact by dual numbers.
pub fn flexibility(material: &CableMaterial, state: &ElasticState) -> Matrix2<f64> {
    let x = [
        state.horizontal_force,
        state.vertical_force_effector,
        state.unstrained_length,
    ];
    spans_and_jacobian(material, x, [0, 1]).1
}

/// The in-plane stiffness of a cable with its unstrained length fixed, the symmetric
/// `G = F^-1 = d(H, V_P) / d(l, c)` (docs/SPEC.md section 12.4): for an inextensible
/// catenary in closed form ([`inextensible_in_plane_stiffness`]), otherwise the inverse
/// of the [`flexibility`] (NaN where that is singular).
pub fn in_plane_stiffness(material: &CableMaterial, state: &ElasticState) -> Matrix2<f64> {
    if material.stiffness.is_none() {
        if let Some(g) = inextensible_in_plane_stiffness(material.weight, state) {
            return g;
        }
    }
    flexibility(material, state)
        .try_inverse()
        .unwrap_or_else(|| Matrix2::repeat(f64::NAN))
}

/// [`in_plane_stiffness`] of an inextensible catenary of weight `w` per metre
/// (docs/SPEC.md section 12.4). With `A = asinh a`, `B = asinh b` (`a = V_P / H`,
/// `b = a + w L0 / H`), `u = (B - A) / 2`, `M = (A + B) / 2` and
/// `e(u) = u cosh u - sinh u`, the flexibility's determinant is
/// `4 sinh u e(u) / (w^2 cosh A cosh B)`, so that
/// `G_HH = w cosh u / (2 e)`, `G_HV = w (a + b)(b - a) / (4 (sqrt(1+a^2) + sqrt(1+b^2)) sinh u e)`,
/// `G_VV = w cosh u / (2 sinh u) + w u sinh^2 M / (2 sinh u e)`: sums of terms of one
/// sign, where the inverse of the dual-number flexibility loses the digits of its
/// determinant (of order `(b - a)^4`) on a light or taut cable. `None` when the cable
/// has no weight or the result is not finite (the caller then inverts `F`).
pub fn inextensible_in_plane_stiffness(weight: f64, state: &ElasticState) -> Option<Matrix2<f64>> {
    let h = state.horizontal_force;
    let a = state.vertical_force_effector / h;
    let delta = weight * state.unstrained_length / h;
    let b = a + delta;
    let (root_a, root_b) = ((1.0 + a * a).sqrt(), (1.0 + b * b).sqrt());
    let sum = a + b;
    // sinh(B - A) = b sqrt(1+a^2) - a sqrt(1+b^2) and sinh(A + B) = a sqrt(1+b^2) +
    // b sqrt(1+a^2): whichever cancels (by the signs of a, b) is written as the quotient
    // (b^2 - a^2) / (the other one).
    let (x, s) = if a * b > 0.0 {
        (delta * sum / (b * root_a + a * root_b), a * root_b + b * root_a)
    } else {
        let x = b * root_a - a * root_b;
        (x, sum * delta / x)
    };
    // 2u = asinh x = ln(1 + x + x^2 / (1 + cosh 2u)) for x > 0 (no cancellation; and
    // without the hypot of f64::asinh); cosh u and sinh u from sinh 2u = x.
    let cosh_2u = (1.0 + x * x).sqrt();
    let u = 0.5 * (x + x * x / (1.0 + cosh_2u)).ln_1p();
    let cosh_u = (0.5 * (1.0 + cosh_2u)).sqrt();
    let sinh_u = 0.5 * x / cosh_u;
    let excess = u_cosh_u_minus_sinh_u(u, cosh_u, sinh_u);
    // sinh^2 M = sinh^2(2M) / (2 (1 + cosh 2M)).
    let sinh_mid_squared = s * s / (2.0 * (1.0 + (1.0 + s * s).sqrt()));
    let scale = weight / (2.0 * sinh_u * excess);
    let g_hh = 0.5 * weight * cosh_u / excess;
    let g_hv = 0.5 * scale * sum * delta / (root_a + root_b);
    let g_vv = 0.5 * weight * cosh_u / sinh_u + scale * u * sinh_mid_squared;
    let g = Matrix2::new(g_hh, g_hv, g_hv, g_vv);
    (delta > 0.0 && g.iter().all(|v| v.is_finite())).then_some(g)
}

/// `u cosh u - sinh u` for `u >= 0` given its hyperbolic functions: by its series
/// `sum_k 2k u^(2k+1) / (2k+1)!` (positive terms, truncated below 1e-20 relative)
/// under 1, where the difference would lose digits, directly above.
fn u_cosh_u_minus_sinh_u(u: f64, cosh_u: f64, sinh_u: f64) -> f64 {
    if u >= 1.0 {
        return u * cosh_u - sinh_u;
    }
    const DENOMINATORS: [f64; 10] = [
        3.0,
        30.0,
        840.0,
        45_360.0,
        3_991_680.0,
        518_918_400.0,
        93_405_312_000.0,
        22_230_464_256_000.0,
        6_758_061_133_824_000.0,
        2_554_547_108_585_472_000.0,
    ];
    let t = u * u;
    let series = DENOMINATORS.iter().rev().fold(0.0, |acc, d| acc * t + 1.0 / d);
    u * t * series
}

/// An elastic catenary over a fixed span as a function of its horizontal force H, each
/// quantity as `[value, d/dH, d^2/dH^2]`: what the tension
/// distribution's Newton and its bounds need (docs/SPEC.md section 12.1); the sag on
/// demand ([`ForceCurve::sag`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ForceCurve {
    /// `T_P(H)`.
    pub tension_effector: [f64; 3],
    /// `V_P(H)`.
    pub vertical: [f64; 3],
    /// `T_B(H)`.
    pub tension_pulley: [f64; 3],
}

impl ForceCurve {
    /// The sag `d(H)` and `d'(H)` of the cable at `h` (docs/SPEC.md section 12.1).
    pub fn sag(&self, material: &CableMaterial, span: &CableSpan, h: f64) -> [f64; 2] {
        let sag = elastic_sag(
            material,
            span.chord_slope(),
            Dual2_64::from_re(h).derivative(),
            Dual2_64::new(self.vertical[0], self.vertical[1], 0.0),
        );
        [sag.re, sag.v1]
    }
}

/// [`ForceCurve`] of an elastic cable. `V_P(H)` and `L0(H)` are defined implicitly by
/// Irvine's two equations; after the real solve their first and second derivatives
/// follow exactly from the implicit function theorem, with one first-order dual pass
/// in H and one second-order pass along the curve's tangent.
pub(crate) fn force_curve(
    material: &CableMaterial,
    span: &CableSpan,
    h: f64,
    cable: usize,
) -> Result<ForceCurve, ElasticError> {
    let ([_, v, l0], jacobian) = solve_elastic_for_force(material, span, h, cable)?;
    let inverse = jacobian.try_inverse().ok_or(ElasticError::SingularJacobian {
        cable: cable + 1,
        horizontal_force: h,
    })?;
    // Implicit function theorem for x = (V_P, L0) on G(H, x) = spans - span = 0:
    // x' = -J^-1 G_H, then x'' = -J^-1 g''(0) with g(t) = G(H + t, x + t x').
    let by_h = irvine_spans(
        material,
        Dual64::from_re(h).derivative(),
        Dual64::from_re(v),
        Dual64::from_re(l0),
    );
    let slope = -inverse * Vector2::new(by_h.horizontal.eps, by_h.vertical.eps);
    let line = |base: f64, rate: f64| Dual2_64::new(base, rate, 0.0);
    let along = irvine_spans(material, line(h, 1.0), line(v, slope[0]), line(l0, slope[1]));
    let curvature = -inverse * Vector2::new(along.horizontal.v2, along.vertical.v2);
    let hd = Dual2_64::from_re(h).derivative();
    let v = Dual2_64::new(v, slope[0], curvature[0]);
    let l0 = Dual2_64::new(l0, slope[1], curvature[1]);
    let tension = (hd * hd + v * v).sqrt();
    let vb = v + l0 * material.weight;
    let pulley = (hd * hd + vb * vb).sqrt();
    let triple = |d: Dual2_64| [d.re, d.v1, d.v2];
    Ok(ForceCurve {
        tension_effector: triple(tension),
        vertical: triple(v),
        tension_pulley: triple(pulley),
    })
}

/// `T_P(H)`, `V_P(H)` with H-derivatives for either kind of catenary: Irvine's when
/// the material has EA, else the inextensible closed forms of docs/SPEC.md section 2
/// (`catenary_end_derivatives`). A failed elastic solve gives NaN, which every
/// Newton of the tension distribution rejects as a failed step. `cable` is 0-based.
pub(crate) fn catenary_end_forces(
    material: &CableMaterial,
    span: &CableSpan,
    h: f64,
    cable: usize,
) -> ([f64; 3], [f64; 3]) {
    match material.elastic_stiffness() {
        None => catenary_end_derivatives(span, material.weight, h),
        Some(_) => match force_curve(material, span, h, cable) {
            Ok(curve) => (curve.tension_effector, curve.vertical),
            Err(_) => ([f64::NAN; 3], [f64::NAN; 3]),
        },
    }
}

/// The cable state of either kind of catenary at horizontal force `h`.
pub(crate) fn catenary_state(material: &CableMaterial, span: &CableSpan, h: f64) -> CableState {
    match material.elastic_stiffness() {
        None => CableState::catenary(span, material.weight, h),
        Some(_) => match solve_for_force(material, span, h, 0) {
            Ok(state) => state.cable_state(material, span),
            Err(_) => CableState {
                tension_effector: f64::NAN,
                ..CableState::catenary(span, material.weight, h)
            },
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn divided_differences_match_the_plain_formulas() {
        for (a, delta) in [(-0.7, 0.3), (0.2, 0.5), (-0.1, 0.4), (-2.0, 0.1), (1.5, 2.0)] {
            let b: f64 = a + delta;
            let d = divided_differences(a, delta);
            let exact_asinh = (b.asinh() - a.asinh()) / delta;
            let root = |t: f64| (1.0 + t * t).sqrt();
            let exact_root = (root(b) - root(a)) / delta;
            let exact_area = (b * root(b) - a * root(a)) / delta;
            assert!((d.asinh - exact_asinh).abs() < 1e-13, "asinh {a} {delta}");
            assert!((d.root - exact_root).abs() < 1e-13, "root {a} {delta}");
            assert!((d.area - exact_area).abs() < 1e-12, "area {a} {delta}");
        }
    }

    fn inextensible(h: f64, a: f64, l0: f64) -> ElasticState {
        ElasticState {
            horizontal_force: h,
            vertical_force_effector: a * h,
            unstrained_length: l0,
            stretch: 0.0,
        }
    }

    #[test]
    fn the_closed_form_in_plane_stiffness_inverts_the_flexibility() {
        let material = CableMaterial {
            weight: 1.8424,
            stiffness: None,
        };
        for delta in [0.05, 0.3, 1.0, 2.5, 10.0] {
            for a in [-7.0, -1.3, -0.3, -0.5 * delta, -0.2 * delta, 0.0, 0.2, 1.0, 4.0] {
                let (h, l0) = (300.0, 300.0 * delta / material.weight);
                let state = inextensible(h, a, l0);
                let g = inextensible_in_plane_stiffness(material.weight, &state).unwrap();
                let inverse = flexibility(&material, &state).try_inverse().unwrap();
                // The inverse of the dual-number F loses up to ~1e-10 of its digits here
                // (a = -7, delta = 0.05; the reference values below are the arbiter).
                let error = (g - inverse).norm() / g.norm();
                assert!(error < 1e-8, "a {a} delta {delta}: {error:e}");
                assert_eq!(g, in_plane_stiffness(&material, &state));
            }
        }
    }

    // The reference values keep the 20 digits mpmath printed.
    #[allow(clippy::excessive_precision)]
    #[test]
    fn the_closed_form_in_plane_stiffness_matches_60_digit_values() {
        // (w, H, a, L0) and (G_HH, G_HV, G_VV), the latter from l(H, V) and c(H, V) of
        // docs/SPEC.md 12.1 differentiated and inverted at 60 digits with mpmath.
        let cases: [([f64; 4], [f64; 3]); 6] = [
            (
                [1.8424, 300.0, -7.0, 300.0 * 0.05 / 1.8424],
                [61878406.708688170896, -431596453.80789880561, 3010360261.8261514135],
            ),
            (
                [1.8424, 300.0, 0.2, 300.0 / 1.8424],
                [43.202343613882766481, 25.704919845952074429, 18.514531976692913565],
            ),
            (
                [1.8424, 300.0, -1.3, 300.0 * 2.5 / 1.8424],
                [3.4567644201987327303, -0.067489194810801007201, 1.1817037078123990523],
            ),
            (
                [1.8424, 300.0, -0.06, 300.0 * 0.3 / 1.8424],
                [845.24533324275770372, 74.410993639581813876, 12.833123431073618865],
            ),
            (
                [1.8424, 300.0, 4.0, 300.0 * 10.0 / 1.8424],
                [13.412038445215811349, 84.101338408479487286, 594.81181872953183063],
            ),
            // Taut and light: the dual-number inverse is 3e-3 off here.
            (
                [1e-4, 1e3, -0.5e-6, 10.0],
                [1200000000000269.885, 0.0, 100.0000000000125],
            ),
        ];
        for ([w, h, a, l0], expected) in cases {
            let g = inextensible_in_plane_stiffness(w, &inextensible(h, a, l0)).unwrap();
            for (value, exact) in [g[(0, 0)], g[(0, 1)], g[(1, 1)]].iter().zip(expected) {
                assert!(
                    (value - exact).abs() <= 1e-14 * exact.abs(),
                    "a {a}: {value} against {exact}"
                );
            }
        }
    }

    #[test]
    fn the_closed_form_in_plane_stiffness_keeps_its_digits_on_a_taut_light_cable() {
        // A level chord (a = -delta / 2): G_HV = 0, and to O(delta^2) the classical
        // G_HH = 12 H^3 / (w^2 L0^3) and G_VV = H / L0; the determinant of F is of order
        // delta^4, which the inverse of F loses to cancellation.
        let (weight, h, l0) = (1e-4, 1e3, 10.0);
        let delta = weight * l0 / h;
        let state = inextensible(h, -0.5 * delta, l0);
        let g = inextensible_in_plane_stiffness(weight, &state).unwrap();
        let along = 12.0 * h.powi(3) / (weight * weight * l0.powi(3));
        assert!((g[(0, 0)] / along - 1.0).abs() < 1e-10, "{:e}", g[(0, 0)] / along - 1.0);
        assert!((g[(1, 1)] * l0 / h - 1.0).abs() < 1e-10);
        assert!(g[(0, 1)].abs() < 1e-12 * g[(1, 1)], "{}", g[(0, 1)]);
        // No weight: no closed form (the inverse of F is singular).
        assert_eq!(inextensible_in_plane_stiffness(0.0, &state), None);
    }

    #[test]
    fn u_cosh_u_minus_sinh_u_is_continuous_where_the_series_ends() {
        for u in [1.0 - 1e-12, 1.0, 0.5, 1e-3] {
            let direct = u * u.cosh() - u.sinh();
            let value = u_cosh_u_minus_sinh_u(u, u.cosh(), u.sinh());
            // The direct difference loses about u^-2 ulps.
            assert!((value - direct).abs() <= 8.0 * f64::EPSILON * u.cosh() * u, "{u}");
        }
        let tiny = u_cosh_u_minus_sinh_u(1e-8, 1.0, 1e-8);
        assert!((tiny - 1e-24 / 3.0).abs() <= f64::EPSILON * tiny);
    }

    #[test]
    fn complementary_energy_has_the_spans_for_gradient() {
        for (weight, stiffness) in [(1.8424, Some(2e5)), (1.8424, None), (1e-9, Some(1e6)), (0.0, Some(1e6))] {
            let material = CableMaterial { weight, stiffness };
            for (h, v, l0) in [(800.0, 150.0, 101.0), (60.0, -30.0, 25.0), (300.0, 900.0, 21.0)] {
                let by = |k: usize| {
                    let seed = |j: usize, x: f64| {
                        if j == k {
                            Dual64::from_re(x).derivative()
                        } else {
                            Dual64::from_re(x)
                        }
                    };
                    complementary_energy(&material, seed(0, h), seed(1, v), Dual64::from_re(l0)).eps
                };
                let spans = irvine_spans(&material, h, v, l0);
                assert!(
                    (by(0) - spans.horizontal).abs() < 1e-12 * spans.horizontal,
                    "dPhi/dH {weight} {h}"
                );
                assert!(
                    (by(1) - spans.vertical).abs() < 1e-12 * spans.horizontal,
                    "dPhi/dV {weight} {h}"
                );
            }
        }
    }

    #[test]
    fn force_curve_derivatives_match_finite_differences() {
        let material = CableMaterial {
            weight: 1.8424,
            stiffness: Some(2e5),
        };
        for (l, c, h) in [(100.0, 13.0, 800.0), (20.0, -4.0, 60.0), (5.0, 20.0, 300.0)] {
            let span = CableSpan {
                horizontal: l,
                vertical: c,
                direction: [1.0, 0.0],
            };
            let at = |h: f64| force_curve(&material, &span, h, 0).unwrap();
            let (centre, step) = (at(h), 1e-4 * h);
            let (up, down) = (at(h + step), at(h - step));
            for (name, get) in [
                (
                    "T_P",
                    (|f: &ForceCurve| f.tension_effector) as fn(&ForceCurve) -> [f64; 3],
                ),
                ("V_P", |f: &ForceCurve| f.vertical),
                ("T_B", |f: &ForceCurve| f.tension_pulley),
            ] {
                let first = (get(&up)[0] - get(&down)[0]) / (2.0 * step);
                let second = (get(&up)[1] - get(&down)[1]) / (2.0 * step);
                let scale = get(&centre)[1].abs().max(1.0);
                assert!((get(&centre)[1] - first).abs() < 1e-6 * scale, "{name}' at l={l}");
                let scale = get(&centre)[2].abs().max(1e-3 / h);
                assert!((get(&centre)[2] - second).abs() < 1e-5 * scale, "{name}'' at l={l}");
            }
            let sag = |f: &ForceCurve, h: f64| f.sag(&material, &span, h);
            let sag_slope = (sag(&up, h + step)[0] - sag(&down, h - step)[0]) / (2.0 * step);
            assert!((sag(&centre, h)[1] - sag_slope).abs() < 1e-6 * sag_slope.abs());
            let state = solve_for_force(&material, &span, h, 0).unwrap();
            let f = flexibility(&material, &state);
            assert!(
                (f[(0, 1)] - f[(1, 0)]).abs() < 1e-12 * f.norm(),
                "flexibility not symmetric"
            );
        }
    }

    #[cfg(not(feature = "elastic"))]
    #[test]
    fn without_the_feature_a_robot_with_ea_is_refused() {
        let spec = crate::robot::RobotSpec {
            cable_stiffness: Some(1e6),
            ..crate::robot::RobotSpec::default()
        };
        let error = crate::robot::Robot::new(spec).unwrap_err();
        assert_eq!(error.field(), "robot.cable_stiffness");
        assert!(error.to_string().contains("not in this build"), "{error}");
    }
}
