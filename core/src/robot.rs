//! The robot description (docs/SPEC.md section 1).

use serde::de::{self, value::MapAccessDeserializer, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};

use crate::cable::CableModel;
use crate::elastic::CableMaterial;
use crate::error::{finite, finite3, positive, InputError};

/// Largest accepted coordinate of a pulley or of the end-effector, m
/// (docs/SPEC.md section 10.4): past it 1 mm is below a few ulps of the position
/// and the bisection for z_M could not tell heights apart.
pub const MAX_COORDINATE: f64 = 1e12;
/// Largest accepted force, N: T_max, the end-effector weight m_p g, the load
/// m_p |a| + |f_e| and the weight of a cable as long as the frame (section 10.4).
/// Squares of forces (the variance) stay far from overflow.
pub const MAX_FORCE: f64 = 1e15;
/// Largest accepted sag-to-span limit r_max (section 10.4).
pub const MAX_SAG_RATIO: f64 = 1e3;
/// Smallest accepted cable weight per metre `rho g`, N/m (section 10.4): lighter
/// cables overflow `H / w`; use the straight model for a massless cable.
pub const MIN_CABLE_WEIGHT: f64 = 1e-100;
/// Largest accepted weight of the stability index (p1, p2, q1, q2; section 10.4).
pub const MAX_INDEX_WEIGHT: f64 = 1e6;
/// Largest accepted `T_max / T_min` (section 10.4): the tension factors are ratios
/// of tensions between these bounds.
pub const MAX_TENSION_RATIO: f64 = 1e30;
/// Smallest accepted end-effector mass m_p, kg (section 10.4): the natural
/// frequencies `sqrt(lambda / m_p)` stay finite.
pub const MIN_MASS: f64 = 1e-100;
/// Largest accepted axial stiffness EA, N (section 10.4). The smallest is the larger
/// of T_max and the weight of a cable as long as the frame, `rho g size`: a cable at
/// T_max, or under its own weight, stretches by at most its own length (strain <= 1).
pub const MAX_CABLE_STIFFNESS: f64 = MAX_FORCE;

/// Weights of the stability index, docs/SPEC.md section 4:
/// `Omega_s = (p1 R_Th + p2 R_sh)(q1 R_Tv + q2 R_sv)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
pub struct StabilityWeights {
    /// Weight of the horizontal tension factor R_Th.
    pub p1: f64,
    /// Weight of the horizontal position factor R_sh.
    pub p2: f64,
    /// Weight of the vertical tension factor R_Tv.
    pub q1: f64,
    /// Weight of the vertical position factor R_sv.
    pub q2: f64,
}

/// Serde for a struct derived with `remote = "Self"`: serialises as derived and
/// deserialises only from a map, so that a sequence (`[]`, `[1, 2]`) is refused
/// instead of filling fields by position.
macro_rules! named_fields_only {
    ($type:ident, $expecting:literal) => {
        impl Serialize for $type {
            fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                $type::serialize(self, serializer)
            }
        }

        impl<'de> Deserialize<'de> for $type {
            fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
                struct NamedFields;
                impl<'de> Visitor<'de> for NamedFields {
                    type Value = $type;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        f.write_str($expecting)
                    }
                    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<$type, A::Error> {
                        $type::deserialize(MapAccessDeserializer::new(map))
                    }
                }
                deserializer.deserialize_map(NamedFields)
            }
        }
    };
}

named_fields_only!(RobotSpec, "a robot: a table/object with named fields");
named_fields_only!(StabilityWeights, "weights: a table/object with fields p1, p2, q1, q2");

/// Exactly four pulleys of exactly three coordinates each.
fn four_points<'de, D: Deserializer<'de>>(deserializer: D) -> Result<[[f64; 3]; 4], D::Error> {
    struct Points;
    impl<'de> Visitor<'de> for Points {
        type Value = [[f64; 3]; 4];
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("robot.pulleys: exactly 4 points [x, y, z]")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
            let mut points = [[0.0; 3]; 4];
            let mut count = 0;
            while let Some(point) = seq.next_element::<Vec<f64>>()? {
                if point.len() != 3 {
                    return Err(de::Error::custom(format!(
                        "robot.pulleys[{count}]: must have exactly 3 coordinates [x, y, z], got {}",
                        point.len()
                    )));
                }
                if count < 4 {
                    points[count] = [point[0], point[1], point[2]];
                }
                count += 1;
            }
            if count != 4 {
                return Err(de::Error::custom(format!(
                    "robot.pulleys: must be exactly 4 points, got {count}"
                )));
            }
            Ok(points)
        }
    }
    deserializer.deserialize_seq(Points)
}

impl StabilityWeights {
    /// The weights of docs/SPEC.md section 1: 0.5 each.
    pub const PAPER: StabilityWeights = StabilityWeights {
        p1: 0.5,
        p2: 0.5,
        q1: 0.5,
        q2: 0.5,
    };
}

impl Default for StabilityWeights {
    fn default() -> Self {
        StabilityWeights::PAPER
    }
}

/// A 4-1 cable robot: four pulleys, cable and end-effector data, limits and the
/// weights of the stability index (docs/SPEC.md section 1). All SI units.
///
/// Built only through [`Robot::new`] or deserialisation, both of which validate, so a
/// `Robot` in hand is always usable. Missing fields in JSON/TOML take the paper's
/// values; unknown fields are an error (a typo must not pass silently).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RobotSpec", into = "RobotSpec")]
pub struct Robot {
    spec: RobotSpec,
}

/// The plain, unvalidated fields of a [`Robot`]; [`Robot::new`] checks them.
///
/// Deserialises only from a table/object with named fields (a JSON array is refused)
/// and `pulleys` only from exactly four points of exactly three numbers (TOML would
/// otherwise drop extras silently).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", default, deny_unknown_fields)]
pub struct RobotSpec {
    /// Pulley exit points B_1..B_4 in the base frame (z up), m.
    #[serde(deserialize_with = "four_points")]
    pub pulleys: [[f64; 3]; 4],
    /// Cable linear density rho, kg/m.
    pub cable_density: f64,
    /// End-effector mass m_p, kg.
    pub end_effector_mass: f64,
    /// Lower tension bound T_min, N (applies at the end-effector end).
    pub tension_min: f64,
    /// Upper tension bound T_max, N (applies at both ends).
    pub tension_max: f64,
    /// Sag-to-span limit r_max (catenary model only).
    pub sag_ratio_max: f64,
    /// Gravitational acceleration g, m/s^2.
    pub gravity: f64,
    /// Maximum extreme speed v_max of the velocity function f(v), m/s.
    pub speed_max: f64,
    /// Weights p1, p2, q1, q2 of the stability index.
    pub weights: StabilityWeights,
    /// Height z_M of the top of the vertical midline, m; `None` means computed
    /// (docs/SPEC.md section 4: highest midline point with a feasible static distribution).
    pub midline_top: Option<f64>,
    /// Axial stiffness EA of each cable, N; `None` means inextensible (docs/SPEC.md section 12).
    pub cable_stiffness: Option<f64>,
    /// The least dynamic index Omega_d the user accepts, in [0, 1) (docs/SPEC.md
    /// section 14.1); the default 0 accepts every stable pose below v_max.
    pub omega_min: f64,
}

impl RobotSpec {
    /// The paper's camera robot (docs/SPEC.md section 1, paper Table 1): the default
    /// of every door, a constant so that the FMUs' start values are read off it.
    pub const PAPER: RobotSpec = RobotSpec {
        pulleys: [
            [0.0, 0.0, 23.0],
            [100.0, 0.0, 23.0],
            [100.0, 90.0, 23.0],
            [0.0, 90.0, 23.0],
        ],
        cable_density: 0.188,
        end_effector_mass: 50.0,
        tension_min: 10.0,
        tension_max: 10_000.0,
        sag_ratio_max: 0.10,
        gravity: 9.8,
        speed_max: 10.0,
        weights: StabilityWeights::PAPER,
        midline_top: None,
        cable_stiffness: None,
        omega_min: 0.0,
    };
}

impl Default for RobotSpec {
    /// [`RobotSpec::PAPER`].
    fn default() -> Self {
        RobotSpec::PAPER
    }
}

impl Default for Robot {
    fn default() -> Self {
        Robot::new(RobotSpec::default()).expect("the paper's robot is valid")
    }
}

impl TryFrom<RobotSpec> for Robot {
    type Error = InputError;
    fn try_from(spec: RobotSpec) -> Result<Self, InputError> {
        Robot::new(spec)
    }
}

impl From<Robot> for RobotSpec {
    fn from(robot: Robot) -> Self {
        robot.spec
    }
}

impl Robot {
    /// Validates `spec`: finite numbers, positive mass, density, gravity, bounds and
    /// speed, `0 < T_min < T_max`, `0 < r_max`, `0 <= omega_min < 1`, non-negative weights with
    /// `p1 + p2 > 0` and `q1 + q2 > 0`, and four pulleys whose horizontal positions
    /// are distinct and not collinear (otherwise the structure matrix is rank-deficient
    /// everywhere).
    pub fn new(spec: RobotSpec) -> Result<Self, InputError> {
        for (i, pulley) in spec.pulleys.iter().enumerate() {
            let field = format!("robot.pulleys[{i}]");
            finite3(&field, *pulley)?;
            within_coordinates(&field, *pulley)?;
        }
        positive("robot.cable_density", spec.cable_density)?;
        positive("robot.end_effector_mass", spec.end_effector_mass)?;
        at_least("robot.end_effector_mass", spec.end_effector_mass, MIN_MASS, "kg")?;
        positive("robot.tension_min", spec.tension_min)?;
        positive("robot.tension_max", spec.tension_max)?;
        at_most("robot.tension_max", spec.tension_max, MAX_FORCE, "N")?;
        if spec.tension_min >= spec.tension_max {
            return Err(InputError::invalid(
                "robot.tension_min",
                format!(
                    "must be below tension_max ({} N), got {} N",
                    spec.tension_max, spec.tension_min
                ),
            ));
        }
        at_most(
            "robot.tension_min",
            spec.tension_max / spec.tension_min,
            MAX_TENSION_RATIO,
            "as the ratio T_max / T_min",
        )?;
        positive("robot.sag_ratio_max", spec.sag_ratio_max)?;
        at_most("robot.sag_ratio_max", spec.sag_ratio_max, MAX_SAG_RATIO, "")?;
        positive("robot.gravity", spec.gravity)?;
        positive("robot.speed_max", spec.speed_max)?;
        at_most(
            "robot.end_effector_mass",
            spec.end_effector_mass * spec.gravity,
            MAX_FORCE,
            "N of weight m_p g",
        )?;
        let cable_weight = spec.cable_density * spec.gravity;
        if cable_weight < MIN_CABLE_WEIGHT {
            return Err(InputError::invalid(
                "robot.cable_density",
                format!(
                    "the cable weight rho g = {cable_weight:e} N/m is below {MIN_CABLE_WEIGHT:e} N/m; \
                     use the straight model for a massless cable"
                ),
            ));
        }
        let w = spec.weights;
        for (name, value) in [("p1", w.p1), ("p2", w.p2), ("q1", w.q1), ("q2", w.q2)] {
            let field = format!("robot.weights.{name}");
            finite(&field, value)?;
            if value < 0.0 {
                return Err(InputError::invalid(field, format!("must not be negative, got {value}")));
            }
            at_most(&field, value, MAX_INDEX_WEIGHT, "")?;
        }
        if w.p1 + w.p2 <= 0.0 || w.q1 + w.q2 <= 0.0 {
            return Err(InputError::invalid(
                "robot.weights",
                "p1 + p2 and q1 + q2 must both be positive",
            ));
        }
        if let Some(z) = spec.midline_top {
            finite("robot.midline_top", z)?;
            at_most("robot.midline_top", z.abs(), MAX_COORDINATE, "m in magnitude")?;
        }
        if let Some(ea) = spec.cable_stiffness {
            positive("robot.cable_stiffness", ea)?;
            at_most("robot.cable_stiffness", ea, MAX_CABLE_STIFFNESS, "N")?;
            if ea < spec.tension_max {
                return Err(InputError::invalid(
                    "robot.cable_stiffness",
                    format!(
                        "must be at least tension_max ({:e} N): a cable at T_max would stretch by more \
                         than its length, got {ea:e} N (docs/SPEC.md section 10.4)",
                        spec.tension_max
                    ),
                ));
            }
            crate::elastic::check_available()?;
        }
        check_margin(spec.omega_min)?;
        check_pulley_layout(&spec.pulleys)?;
        let size = horizontal_size(&spec.pulleys);
        at_most(
            "robot.cable_density",
            cable_weight * size,
            MAX_FORCE,
            "N of cable weight over the frame's size",
        )?;
        if let Some(ea) = spec.cable_stiffness {
            if ea < cable_weight * size {
                return Err(InputError::invalid(
                    "robot.cable_stiffness",
                    format!(
                        "must be at least the weight of a cable as long as the frame (rho g size = {:e} N): \
                         under its own weight a cable would stretch by more than its length, got {ea:e} N \
                         (docs/SPEC.md section 10.4)",
                        cable_weight * size
                    ),
                ));
            }
        }
        Ok(Robot { spec })
    }

    /// The validated fields.
    pub fn spec(&self) -> &RobotSpec {
        &self.spec
    }

    /// Pulley exit point B_i (i = 0..3).
    pub fn pulley(&self, i: usize) -> [f64; 3] {
        self.spec.pulleys[i]
    }

    /// Weight per metre of cable, `w = rho g` (docs/SPEC.md section 2), N/m.
    pub fn cable_weight_per_length(&self) -> f64 {
        self.spec.cable_density * self.spec.gravity
    }

    /// The material of this robot's cables for `model` (docs/SPEC.md sections 2 and
    /// 12.1): weight per metre `w = rho g` ([`Self::cable_weight_per_length`]), 0 for the
    /// massless straight model, and the axial stiffness EA.
    pub fn cable_material(&self, model: CableModel) -> CableMaterial {
        CableMaterial {
            weight: match model {
                CableModel::Straight => 0.0,
                CableModel::Catenary => self.cable_weight_per_length(),
            },
            stiffness: self.spec.cable_stiffness,
        }
    }

    /// Centroid (x_c, y_c) of the pulleys' horizontal positions: the vertical midline
    /// of docs/SPEC.md section 4.
    pub fn midline(&self) -> [f64; 2] {
        let p = &self.spec.pulleys;
        [
            p.iter().map(|b| b[0]).sum::<f64>() / 4.0,
            p.iter().map(|b| b[1]).sum::<f64>() / 4.0,
        ]
    }

    /// Whether the cables can hold the end-effector up at height `z` at all: only
    /// below the lowest pulley (docs/SPEC.md section 3; at or above it a cable would have
    /// to push).
    pub fn below_lowest_pulley(&self, z: f64) -> bool {
        z < self.lowest_pulley_height()
    }

    /// Lowest pulley height: above it the cables cannot hold the end-effector up.
    pub fn lowest_pulley_height(&self) -> f64 {
        self.spec.pulleys.iter().map(|b| b[2]).fold(f64::INFINITY, f64::min)
    }

    /// Horizontal bounding box of the pulleys, `([x_min, y_min], [x_max, y_max])`.
    pub fn horizontal_extent(&self) -> ([f64; 2], [f64; 2]) {
        let p = &self.spec.pulleys;
        let fold = |axis: usize, f: fn(f64, f64) -> f64, start: f64| p.iter().map(|b| b[axis]).fold(start, f);
        (
            [fold(0, f64::min, f64::INFINITY), fold(1, f64::min, f64::INFINITY)],
            [
                fold(0, f64::max, f64::NEG_INFINITY),
                fold(1, f64::max, f64::NEG_INFINITY),
            ],
        )
    }

    /// A length scale of the frame (largest horizontal pulley distance), m; used to
    /// make geometric tolerances relative.
    pub fn size(&self) -> f64 {
        horizontal_size(&self.spec.pulleys)
    }
}

fn horizontal_size(pulleys: &[[f64; 3]; 4]) -> f64 {
    let extent = |axis: usize| {
        let values = pulleys.iter().map(|b| b[axis]);
        values.clone().fold(f64::NEG_INFINITY, f64::max) - values.fold(f64::INFINITY, f64::min)
    };
    extent(0).max(extent(1))
}

/// Refuses `value > limit`, saying the limit (`unit` may be empty).
pub(crate) fn at_most(field: &str, value: f64, limit: f64, unit: &str) -> Result<(), InputError> {
    if value <= limit {
        return Ok(());
    }
    let space = if unit.is_empty() { "" } else { " " };
    Err(InputError::invalid(
        field,
        format!("must be at most {limit:e}{space}{unit}, got {value:e} (docs/SPEC.md section 10.4)"),
    ))
}

/// Refuses `value < limit`, saying the limit.
fn at_least(field: &str, value: f64, limit: f64, unit: &str) -> Result<(), InputError> {
    if value >= limit {
        return Ok(());
    }
    Err(InputError::invalid(
        field,
        format!("must be at least {limit:e} {unit}, got {value:e} {unit} (docs/SPEC.md section 10.4)"),
    ))
}

/// [`at_most`] for the component `axis` of the vector `field`; the name
/// `field.axis` is only built for the error (this runs for every pose).
pub(crate) fn at_most_axis(field: &str, axis: &str, value: f64, limit: f64, unit: &str) -> Result<(), InputError> {
    if value <= limit {
        return Ok(());
    }
    at_most(&format!("{field}.{axis}"), value, limit, unit)
}

/// Refuses a point with a coordinate beyond [`MAX_COORDINATE`].
pub(crate) fn within_coordinates(field: &str, point: [f64; 3]) -> Result<(), InputError> {
    for (axis, value) in ["x", "y", "z"].iter().zip(point) {
        at_most_axis(field, axis, value.abs(), MAX_COORDINATE, "m in magnitude")?;
    }
    Ok(())
}

/// Refuses a margin `omega_min` outside [0, 1) (docs/SPEC.md section 14.1).
fn check_margin(omega_min: f64) -> Result<(), InputError> {
    finite("robot.omega_min", omega_min)?;
    if (0.0..1.0).contains(&omega_min) {
        return Ok(());
    }
    Err(InputError::invalid(
        "robot.omega_min",
        format!("must be in [0, 1) (the least Omega_d accepted), got {omega_min}"),
    ))
}

/// Rejects coincident pulleys and pulleys whose horizontal positions lie on one line.
fn check_pulley_layout(pulleys: &[[f64; 3]; 4]) -> Result<(), InputError> {
    let scale = pulleys
        .iter()
        .flat_map(|a| pulleys.iter().map(move |b| (a[0] - b[0]).hypot(a[1] - b[1])))
        .fold(0.0, f64::max);
    if scale <= 0.0 {
        return Err(InputError::invalid("robot.pulleys", "all four pulleys coincide"));
    }
    for i in 0..4 {
        for j in i + 1..4 {
            let d = (pulleys[i][0] - pulleys[j][0]).hypot(pulleys[i][1] - pulleys[j][1]);
            if d <= 1e-9 * scale {
                return Err(InputError::invalid(
                    format!("robot.pulleys[{j}]"),
                    format!("horizontally coincides with robot.pulleys[{i}]"),
                ));
            }
        }
    }
    // Twice the largest triangle area among the pulleys: zero means all collinear.
    let mut largest_area = 0.0_f64;
    for i in 0..4 {
        for j in 0..4 {
            for k in 0..4 {
                let (a, b, c) = (pulleys[i], pulleys[j], pulleys[k]);
                let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
                largest_area = largest_area.max(cross.abs());
            }
        }
    }
    if largest_area <= 1e-9 * scale * scale {
        return Err(InputError::invalid(
            "robot.pulleys",
            "the pulleys are collinear in plan view: the structure matrix is rank-deficient",
        ));
    }
    Ok(())
}
