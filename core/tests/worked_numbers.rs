//! docs/SPEC.md section 9: the worked numbers for self-checks, and the solver's
//! tensions at the spiral's start against a derivation of their own.
//!
//! The derivation uses nothing of the crate: the paper's robot from docs/SPEC.md
//! section 1 as literals, the catenary of section 2 written out, and the optimum of
//! section 3 found another way than the solver's Newton on the KKT system. Straight:
//! the least-norm solution of the three equilibrium equations plus the multiple of
//! the null vector that minimises the variance (closed form). Catenary: the solution
//! curve parametrised by H_1, with H_3, H_4 from the two horizontal equations and H_2
//! by bisection on the vertical one (the taut root, every sag ratio within r_max),
//! and the variance minimised over H_1 by a grid, then bisection on its central
//! difference.

use cablestab::{tension_distribution, CableModel, CableSpan, CableState, PoseInput, Robot};

fn close(actual: f64, expected: f64, decimals: i32) {
    let tolerance = 0.5 * 10f64.powi(-decimals);
    assert!(
        (actual - expected).abs() <= tolerance,
        "{actual} differs from {expected} by more than {tolerance}"
    );
}

#[test]
fn one_catenary_matches_the_spec() {
    let span = CableSpan {
        horizontal: 100.0,
        vertical: 13.0,
        direction: [1.0, 0.0],
    };
    let cable = CableState::catenary(&span, 0.188 * 9.8, 800.0);
    close(cable.slope_effector, 0.014203, 6);
    close(cable.slope_pulley, 0.246946, 6);
    close(cable.length, 101.060757, 6);
    close(cable.tension_effector, 800.080682, 6);
    close(cable.tension_pulley, 824.031882, 6);
    close(cable.sag, 2.906094, 6);
}

/// The paper's robot (docs/SPEC.md section 1) and the spiral's start (section 9).
const PULLEYS: [[f64; 3]; 4] = [
    [0.0, 0.0, 23.0],
    [100.0, 0.0, 23.0],
    [100.0, 90.0, 23.0],
    [0.0, 90.0, 23.0],
];
const POSITION: [f64; 3] = [28.5, 20.0, 10.0];
const ACCELERATION: [f64; 3] = [-3.947842, 0.0, -0.2];
const MASS: f64 = 50.0;
const GRAVITY: f64 = 9.8;
const WEIGHT: f64 = 0.188 * 9.8;
const SAG_RATIO_MAX: f64 = 0.1;

fn spiral_start() -> PoseInput {
    PoseInput {
        position: POSITION,
        acceleration: ACCELERATION,
        ..PoseInput::default()
    }
}

/// The load the cables hold, `m_p (a + g e_z)`.
fn load() -> [f64; 3] {
    [
        MASS * ACCELERATION[0],
        MASS * ACCELERATION[1],
        MASS * (ACCELERATION[2] + GRAVITY),
    ]
}

/// Cable i's horizontal span l, vertical span c and horizontal unit vector towards B_i.
fn span(i: usize) -> (f64, f64, [f64; 2]) {
    let (dx, dy) = (PULLEYS[i][0] - POSITION[0], PULLEYS[i][1] - POSITION[1]);
    let l = dx.hypot(dy);
    (l, PULLEYS[i][2] - POSITION[2], [dx / l, dy / l])
}

fn det3(m: [[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// Straight cables: `J T = F` with `J`'s columns the unit vectors P -> B_i; the
/// solutions are `T0 + lambda n` (`T0` the least-norm one by Cramer on `J J^T`, `n`
/// the null vector by cofactors), and the variance is least at
/// `lambda = -<T0 - mean T0, n - mean n> / |n - mean n|^2`.
fn straight_optimum() -> [f64; 4] {
    let columns: Vec<[f64; 3]> = (0..4)
        .map(|i| {
            let d = [0, 1, 2].map(|k| PULLEYS[i][k] - POSITION[k]);
            let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            d.map(|x| x / norm)
        })
        .collect();
    let f = load();
    let jjt: [[f64; 3]; 3] =
        std::array::from_fn(|r| std::array::from_fn(|c| (0..4).map(|i| columns[i][r] * columns[i][c]).sum()));
    let d = det3(jjt);
    let y: [f64; 3] = std::array::from_fn(|k| {
        let mut m = jjt;
        for (r, row) in m.iter_mut().enumerate() {
            row[k] = f[r];
        }
        det3(m) / d
    });
    let t0: [f64; 4] = std::array::from_fn(|i| (0..3).map(|r| columns[i][r] * y[r]).sum());
    let n: [f64; 4] = std::array::from_fn(|i| {
        let minor: Vec<[f64; 3]> = (0..4).filter(|&j| j != i).map(|j| columns[j]).collect();
        let m = std::array::from_fn(|r| std::array::from_fn(|c| minor[c][r]));
        if i % 2 == 0 {
            det3(m)
        } else {
            -det3(m)
        }
    });
    let centred = |v: [f64; 4]| {
        let mean = v.iter().sum::<f64>() / 4.0;
        v.map(|x| x - mean)
    };
    let (a, b) = (centred(t0), centred(n));
    let lambda = -(0..4).map(|i| a[i] * b[i]).sum::<f64>() / b.iter().map(|x| x * x).sum::<f64>();
    std::array::from_fn(|i| t0[i] + lambda * n[i])
}

/// `(T_P, V_P, sag ratio)` of an inextensible catenary (docs/SPEC.md section 2), `None`
/// where the hyperbolic functions overflow.
fn catenary(l: f64, c: f64, h: f64) -> Option<(f64, f64, f64)> {
    let beta = WEIGHT * l / (2.0 * h);
    let alpha = beta + (beta * (c / l) / beta.sinh()).asinh();
    let sag = (h / WEIGHT) * (alpha.cosh() - (1.0 + c * c / (l * l)).sqrt() - (c / l) * (alpha - (c / l).asinh()));
    let out = (
        h * (alpha - 2.0 * beta).cosh(),
        h * (alpha - 2.0 * beta).sinh(),
        sag / l,
    );
    (out.0.is_finite() && out.1.is_finite() && out.2.is_finite()).then_some(out)
}

/// The horizontal forces with `H_1 = h1`, `H_2 = h2` and `H_3`, `H_4` from the two
/// horizontal equilibrium equations.
fn horizontal_forces(h1: f64, h2: f64) -> [f64; 4] {
    let [(_, _, u1), (_, _, u2), (_, _, u3), (_, _, u4)] = [0, 1, 2, 3].map(span);
    let f = load();
    let (rx, ry) = (f[0] - h1 * u1[0] - h2 * u2[0], f[1] - h1 * u1[1] - h2 * u2[1]);
    let d = u3[0] * u4[1] - u4[0] * u3[1];
    [h1, h2, (rx * u4[1] - u4[0] * ry) / d, (u3[0] * ry - rx * u3[1]) / d]
}

/// The vertical equilibrium's residual at `horizontal_forces(h1, h2)`, `None` where a
/// force is not positive or a catenary overflows.
fn vertical_residual(h1: f64, h2: f64) -> Option<f64> {
    let h = horizontal_forces(h1, h2);
    let mut sum = 0.0;
    for (i, &hi) in h.iter().enumerate() {
        if hi <= 0.0 {
            return None;
        }
        let (l, c, _) = span(i);
        sum += catenary(l, c, hi)?.1;
    }
    Some(sum - load()[2])
}

/// A sign change of `f` in `[a, b]` by bisection, to the last bit.
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let positive_at_a = f(a) > 0.0;
    assert_ne!(positive_at_a, f(b) > 0.0, "no sign change in [{a}, {b}]");
    loop {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            return m;
        }
        if (f(m) > 0.0) == positive_at_a {
            a = m;
        } else {
            b = m;
        }
    }
}

/// The point of the catenary solution curve at `H_1 = h1` where every sag ratio is
/// within r_max (the taut root in H_2, found on a 5 N grid to 5000 N, then bisected);
/// `None` where there is none. Two such roots would fail the test.
fn taut_point(h1: f64) -> Option<[f64; 4]> {
    let mut found = Vec::new();
    let mut previous: Option<(f64, f64)> = None;
    for k in 1..=1000 {
        let h2 = 5.0 * k as f64;
        let residual = vertical_residual(h1, h2);
        if let (Some((h2_before, r_before)), Some(r)) = (previous, residual) {
            if (r > 0.0) != (r_before > 0.0) {
                let root = bisect(|x| vertical_residual(h1, x).unwrap_or(f64::NAN), h2_before, h2);
                let h = horizontal_forces(h1, root);
                let taut = (0..4).all(|i| {
                    let (l, c, _) = span(i);
                    catenary(l, c, h[i]).is_some_and(|(_, _, ratio)| ratio <= SAG_RATIO_MAX)
                });
                if taut {
                    found.push(h);
                }
            }
        }
        previous = residual.map(|r| (h2, r));
    }
    assert!(found.len() <= 1, "two taut equilibria at H_1 = {h1}: {found:?}");
    found.pop()
}

fn tensions_at(h: [f64; 4]) -> [f64; 4] {
    std::array::from_fn(|i| {
        let (l, c, _) = span(i);
        catenary(l, c, h[i]).expect("a taut point").0
    })
}

fn variance(t: [f64; 4]) -> f64 {
    let mean = t.iter().sum::<f64>() / 4.0;
    t.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 4.0
}

/// The least-variance point of the catenary solution curve (no bound is active there:
/// every T_P is well inside [T_min, T_max] and every sag ratio below r_max).
fn catenary_optimum() -> ([f64; 4], [f64; 4]) {
    let variance_at = |h1: f64| taut_point(h1).map(|h| variance(tensions_at(h)));
    let grid = (10..=500).map(|k| 10.0 * k as f64);
    let (best, _) = grid
        .filter_map(|h1| variance_at(h1).map(|v| (h1, v)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("the curve has taut points");
    let slope = |h1: f64| variance_at(h1 + 1e-3).expect("taut") - variance_at(h1 - 1e-3).expect("taut");
    let h1 = bisect(slope, best - 10.0, best + 10.0);
    let h = taut_point(h1).expect("taut");
    (h, tensions_at(h))
}

#[test]
fn straight_cables_at_the_spiral_start_match_the_spec_and_the_derivation() {
    let solved = tension_distribution(&Robot::default(), CableModel::Straight, &spiral_start(), None).unwrap();
    let derived = straight_optimum();
    let spec = [849.2521, 442.2346, 270.6154, 423.5681];
    for i in 0..4 {
        let t = solved.tensions()[i];
        assert!(
            (t - derived[i]).abs() <= 1e-9 * derived[i],
            "cable {}: {t} vs {}",
            i + 1,
            derived[i]
        );
        // The spec's numbers are for the exact acceleration -4 pi^2 / 10, which it
        // rounds to 6 decimals; 2e-3 N covers that.
        assert!(
            (derived[i] - spec[i]).abs() < 2e-3,
            "cable {}: {} vs {}",
            i + 1,
            derived[i],
            spec[i]
        );
    }
}

#[test]
fn catenary_cables_at_the_spiral_start_match_the_spec_and_the_derivation() {
    let solved = tension_distribution(&Robot::default(), CableModel::Catenary, &spiral_start(), None).unwrap();
    let (h, t) = catenary_optimum();
    let spec_t = [1278.8812, 740.1618, 446.9865, 628.8768];
    let spec_h = [1208.9029, 737.7249, 445.6230, 627.7499];
    for i in 0..4 {
        let cable = &solved.cables[i];
        // the derivation's optimum is a bisection on a central difference: about 1e-8 N
        assert!(
            (cable.tension_effector - t[i]).abs() <= 1e-6,
            "cable {}: T_P {} vs {}",
            i + 1,
            cable.tension_effector,
            t[i]
        );
        assert!(
            (cable.horizontal_force - h[i]).abs() <= 1e-6,
            "cable {}: H {} vs {}",
            i + 1,
            cable.horizontal_force,
            h[i]
        );
        close(t[i], spec_t[i], 4);
        close(h[i], spec_h[i], 4);
    }
}
