//! The robot's numbers, one table (docs/SPEC.md section 1).
//!
//! [`ROBOT_FIELDS`] is the one table of what a robot is made of: where each number sits
//! (`robot.cable_density`, `robot.pulleys[1].z`, `robot.weights.p1`: the field names of
//! the core's errors), the FMU parameter that carries it (`rho`, `B2_z`, `p1`), its unit,
//! its description, its value in the paper's robot ([`RobotSpec::PAPER`]) and how to
//! read and set it on a [`RobotSpec`]. Both FMUs' robot parameters (their start values
//! included), the names of the units' error messages and the page's robot form are
//! derived from it, as the outputs are from [`crate::record::COLUMNS`].
//!
//! Every row is one number. The two optional fields read 0 for absent, as the FMUs
//! encode them: `midline_top` (computed) and `cable_stiffness` (inextensible);
//! [`RobotField::absent`] says what absence means.

use std::fmt;

use crate::robot::RobotSpec;

/// One number of a robot.
#[derive(Clone, Copy)]
pub struct RobotField {
    /// Where it sits, as the core's errors name it (`robot.pulleys[0].x`).
    pub field: &'static str,
    /// The FMU parameter (`B1_x`), the same in both units.
    pub parameter: &'static str,
    /// SI unit as modelDescription.xml writes it (`m/s2`); `"1"` for a pure number.
    pub unit: &'static str,
    /// One line for people.
    pub description: &'static str,
    /// Its name in a form (`Minimum tension`).
    pub label: &'static str,
    /// Its symbol in plain text, `_` before a subscript (`T_min`, `rho`, `EA`).
    pub symbol: &'static str,
    /// Its value in [`RobotSpec::PAPER`] (0 when absent there).
    pub default: f64,
    /// For an optional field, what it means when absent (0): `computed`, `inextensible`.
    pub absent: Option<&'static str>,
}

/// How to read and set the number of a row: kept apart from [`ROBOT_FIELDS`] (in the
/// same order, made by the same rows), so that a door that only shows the table (the
/// page) keeps none of the accessors.
struct Access {
    get: fn(&RobotSpec) -> f64,
    set: fn(&mut RobotSpec, f64),
}

impl RobotField {
    fn access(&self) -> &'static Access {
        let i = ROBOT_FIELDS.iter().position(|r| r.field == self.field);
        &ACCESS[i.expect("every row is in the table")]
    }

    /// Its value in a spec (0 when absent).
    pub fn get(&self, spec: &RobotSpec) -> f64 {
        (self.access().get)(spec)
    }

    /// Sets it in a spec (0 makes an optional field absent).
    pub fn set(&self, spec: &mut RobotSpec, value: f64) {
        (self.access().set)(spec, value)
    }
}

impl fmt::Debug for RobotField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("RobotField")
            .field("field", &self.field)
            .field("parameter", &self.parameter)
            .finish()
    }
}

/// An optional number as the units encode it: 0 for absent.
const fn or_zero(value: Option<f64>) -> f64 {
    match value {
        Some(v) => v,
        None => 0.0,
    }
}

/// 0 is absent; anything else (NaN and negatives included) goes to the core's checks.
fn nonzero(value: f64) -> Option<f64> {
    (value != 0.0).then_some(value)
}

/// Builds [`ROBOT_FIELDS`] and [`ACCESS`] from the same rows: `pulley` rows become
/// three fields (x, y, z) of pulley `i`, `plain` rows read `spec.place`, `optional`
/// rows `spec.place` as 0 for absent.
macro_rules! fields {
    (@rows [$($done:tt)*] [$($access:tt)*]) => { ([$($done)*], [$($access)*]) };
    (@rows [$($done:tt)*] [$($access:tt)*] pulley $i:literal, $n:literal; $($rest:tt)*) => {
        fields!(@rows [$($done)*
            fields!(@pulley $i, $n, 0, "x"),
            fields!(@pulley $i, $n, 1, "y"),
            fields!(@pulley $i, $n, 2, "z"),
        ] [$($access)*
            Access { get: |s| s.pulleys[$i][0], set: |s, v| s.pulleys[$i][0] = v },
            Access { get: |s| s.pulleys[$i][1], set: |s, v| s.pulleys[$i][1] = v },
            Access { get: |s| s.pulleys[$i][2], set: |s, v| s.pulleys[$i][2] = v },
        ] $($rest)*)
    };
    (@rows [$($done:tt)*] [$($access:tt)*] plain $field:literal, $parameter:literal, $unit:literal, $label:literal, $symbol:literal, $desc:literal, $($place:ident).+; $($rest:tt)*) => {
        fields!(@rows [$($done)*
            RobotField { field: $field, parameter: $parameter, unit: $unit, description: $desc, label: $label, symbol: $symbol,
                default: RobotSpec::PAPER.$($place).+, absent: None },
        ] [$($access)*
            Access { get: |s| s.$($place).+, set: |s, v| s.$($place).+ = v },
        ] $($rest)*)
    };
    (@rows [$($done:tt)*] [$($access:tt)*] optional $field:literal, $parameter:literal, $unit:literal, $label:literal, $symbol:literal, $absent:literal, $desc:literal, $place:ident; $($rest:tt)*) => {
        fields!(@rows [$($done)*
            RobotField { field: $field, parameter: $parameter, unit: $unit, description: $desc, label: $label, symbol: $symbol,
                default: or_zero(RobotSpec::PAPER.$place), absent: Some($absent) },
        ] [$($access)*
            Access { get: |s| or_zero(s.$place), set: |s, v| s.$place = nonzero(v) },
        ] $($rest)*)
    };
    (@pulley $i:literal, $n:literal, $axis:literal, $name:literal) => {
        RobotField {
            field: concat!("robot.pulleys[", $i, "].", $name),
            parameter: concat!("B", $n, "_", $name),
            unit: "m",
            description: concat!("Pulley exit point B", $n, ", ", $name),
            label: concat!("Pulley B", $n, " ", $name),
            symbol: concat!("B", $n, "_", $name),
            default: RobotSpec::PAPER.pulleys[$i][$axis],
            absent: None,
        }
    };
}

/// The robot's numbers, in the order of the FMUs' parameters.
pub const ROBOT_FIELDS: &[RobotField] = &TABLE.0;

/// The accessors of [`ROBOT_FIELDS`], row by row.
static ACCESS: [Access; ROBOT_FIELDS.len()] = TABLE.1;

const TABLE: ([RobotField; 26], [Access; 26]) = fields! { @rows [] []
    pulley 0, "1";
    pulley 1, "2";
    pulley 2, "3";
    pulley 3, "4";
    plain "robot.cable_density", "rho", "kg/m", "Cable density", "rho", "Cable linear density", cable_density;
    plain "robot.end_effector_mass", "m_p", "kg", "End-effector mass", "m_p", "End-effector mass", end_effector_mass;
    plain "robot.tension_min", "T_min", "N", "Minimum tension", "T_min", "Lower tension bound (at the end-effector)", tension_min;
    plain "robot.tension_max", "T_max", "N", "Maximum tension", "T_max", "Upper tension bound (at both ends)", tension_max;
    plain "robot.sag_ratio_max", "r_max", "1", "Largest sag-to-span ratio", "r_max", "Sag-to-span limit (catenary only)", sag_ratio_max;
    plain "robot.gravity", "g", "m/s2", "Gravity", "g", "Gravitational acceleration", gravity;
    plain "robot.speed_max", "v_max", "m/s", "Maximum speed", "v_max", "Maximum extreme speed of the velocity function f(v)", speed_max;
    plain "robot.weights.p1", "p1", "1", "Weight p1", "p_1", "Weight of R_Th in the stability index", weights.p1;
    plain "robot.weights.p2", "p2", "1", "Weight p2", "p_2", "Weight of R_sh in the stability index", weights.p2;
    plain "robot.weights.q1", "q1", "1", "Weight q1", "q_1", "Weight of R_Tv in the stability index", weights.q1;
    plain "robot.weights.q2", "q2", "1", "Weight q2", "q_2", "Weight of R_sv in the stability index", weights.q2;
    optional "robot.midline_top", "z_M", "m", "Midline top", "z_M", "computed",
        "Top of the vertical midline; 0 = computed (highest statically feasible midline point)", midline_top;
    optional "robot.cable_stiffness", "cable_stiffness", "N", "Cable stiffness", "EA", "inextensible",
        "Axial stiffness EA of the cables; 0 = inextensible (docs/SPEC.md section 12)", cable_stiffness;
    plain "robot.omega_min", "omega_min", "1", "Least dynamic index", "omega_min",
        "Least Omega_d accepted, in [0, 1): the margin is Omega_d - omega_min (docs/SPEC.md section 14.1)", omega_min;
};

/// The row of `field` (`robot.gravity`); a compile-time error in a `const` when missing.
pub const fn robot_field(field: &str) -> &'static RobotField {
    let mut i = 0;
    while i < ROBOT_FIELDS.len() {
        if same(ROBOT_FIELDS[i].field, field) {
            return &ROBOT_FIELDS[i];
        }
        i += 1;
    }
    panic!("no such robot field")
}

/// Byte equality of two strings, usable in a `const`.
pub const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The FMU parameter(s) behind a field of the core's errors: the field's own
/// (`robot.cable_density` -> `rho`), or those of every number under it
/// (`robot.pulleys[1]` -> `B2_x, B2_y, B2_z`, `robot.weights` -> `p1, p2, q1, q2`);
/// `None` for a field that is not the robot's.
pub fn robot_parameter(field: &str) -> Option<String> {
    let under = |row: &&RobotField| {
        row.field
            .strip_prefix(field)
            .is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']))
    };
    let names: Vec<&str> = ROBOT_FIELDS.iter().filter(under).map(|r| r.parameter).collect();
    (!names.is_empty()).then(|| names.join(", "))
}

/// The row whose FMU parameter is `name` (`rho`).
pub fn by_parameter(name: &str) -> Option<&'static RobotField> {
    ROBOT_FIELDS.iter().find(|r| r.parameter == name)
}

/// The spec of a unit's parameters `(name, value)`: [`RobotSpec::PAPER`] with every
/// robot parameter among them set; the unit's other parameters are skipped.
pub fn spec_of_parameters<'a>(parameters: impl IntoIterator<Item = (&'a str, f64)>) -> RobotSpec {
    spec_of(
        parameters
            .into_iter()
            .filter_map(|(name, value)| Some((by_parameter(name)?, value))),
    )
}

/// The spec a unit's parameters give: [`RobotSpec::PAPER`] with each `(row, value)` set.
pub fn spec_of<'a>(values: impl IntoIterator<Item = (&'a RobotField, f64)>) -> RobotSpec {
    let mut spec = RobotSpec::PAPER;
    for (row, value) in values {
        row.set(&mut spec, value);
    }
    spec
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Robot;

    // Every field set to a value of its own, an EA among them (refused without `elastic`).
    #[cfg(feature = "elastic")]
    #[test]
    fn every_number_of_the_paper_robot_once_and_back() {
        let paper = RobotSpec::default();
        for (i, row) in ROBOT_FIELDS.iter().enumerate() {
            assert_eq!(row.get(&paper).to_bits(), row.default.to_bits(), "{}", row.field);
            assert_eq!(robot_field(row.field).parameter, row.parameter);
            assert_eq!(
                ROBOT_FIELDS.iter().position(|r| r.field == row.field),
                Some(i),
                "duplicate {}",
                row.field
            );
            assert_eq!(
                ROBOT_FIELDS.iter().position(|r| r.parameter == row.parameter),
                Some(i),
                "duplicate {}",
                row.parameter
            );
        }
        // Setting every row to its value in another spec gives that spec, so no
        // number of a spec is missing from the table.
        let other = Robot::new(RobotSpec {
            pulleys: [
                [1.0, 2.0, 30.0],
                [101.0, 3.0, 31.0],
                [99.0, 91.0, 32.0],
                [-1.0, 89.0, 33.0],
            ],
            cable_density: 0.2,
            end_effector_mass: 51.0,
            tension_min: 11.0,
            tension_max: 9000.0,
            sag_ratio_max: 0.2,
            gravity: 9.81,
            speed_max: 9.0,
            weights: crate::StabilityWeights {
                p1: 0.1,
                p2: 0.2,
                q1: 0.3,
                q2: 0.4,
            },
            midline_top: Some(12.0),
            cable_stiffness: Some(2e6),
            omega_min: 0.05,
        })
        .unwrap();
        let copied = spec_of(ROBOT_FIELDS.iter().map(|r| (r, r.get(other.spec()))));
        assert_eq!(&copied, other.spec());
        assert_eq!(spec_of([]), paper);
        let named = spec_of_parameters([("B3_y", 91.0), ("cable_model", 1.0), ("z_M", 12.0)]);
        assert_eq!((named.pulleys[2][1], named.midline_top), (91.0, Some(12.0)));
        assert_eq!(
            RobotSpec {
                pulleys: paper.pulleys,
                midline_top: None,
                ..named
            },
            paper
        );
    }

    #[test]
    fn zero_is_absent_for_the_optional_fields_only() {
        let at = |field| robot_field(field);
        let spec = spec_of([(at("robot.midline_top"), 0.0), (at("robot.cable_stiffness"), 0.0)]);
        assert_eq!((spec.midline_top, spec.cable_stiffness), (None, None));
        let spec = spec_of([
            (at("robot.midline_top"), -1e-300),
            (at("robot.cable_stiffness"), f64::NAN),
        ]);
        assert_eq!(spec.midline_top, Some(-1e-300));
        assert!(spec.cable_stiffness.unwrap().is_nan());
        assert_eq!(spec_of([(at("robot.omega_min"), 0.0)]).omega_min, 0.0);
        let optional: Vec<_> = ROBOT_FIELDS.iter().filter_map(|r| r.absent).collect();
        assert_eq!(optional, ["computed", "inextensible"]);
    }

    #[test]
    fn error_fields_name_the_parameters_under_them() {
        let name = |field| robot_parameter(field);
        assert_eq!(name("robot.cable_density").as_deref(), Some("rho"));
        assert_eq!(name("robot.pulleys[1].z").as_deref(), Some("B2_z"));
        assert_eq!(name("robot.pulleys[1]").as_deref(), Some("B2_x, B2_y, B2_z"));
        assert_eq!(name("robot.weights").as_deref(), Some("p1, p2, q1, q2"));
        assert_eq!(name("robot.weights.q2").as_deref(), Some("q2"));
        assert_eq!(name("robot.pulleys").unwrap().split(", ").count(), 12);
        assert_eq!(name("robot.tension"), None);
        assert_eq!(name("pose.position.x"), None);
        // Every field of every validation error of the robot has a parameter.
        let bad = |change: fn(&mut RobotSpec)| {
            let mut spec = RobotSpec::default();
            change(&mut spec);
            Robot::new(spec).unwrap_err().field().to_string()
        };
        for field in [
            bad(|s| s.pulleys[2][1] = f64::NAN),
            bad(|s| s.pulleys[3] = s.pulleys[0]),
            bad(|s| s.weights.p1 = -1.0),
            bad(|s| {
                s.weights = crate::StabilityWeights {
                    p1: 0.0,
                    p2: 0.0,
                    q1: 0.5,
                    q2: 0.5,
                }
            }),
            bad(|s| s.tension_min = 1e300),
            bad(|s| s.midline_top = Some(f64::INFINITY)),
            bad(|s| s.omega_min = 1.0),
        ] {
            assert!(robot_parameter(&field).is_some(), "{field}");
        }
    }
}
