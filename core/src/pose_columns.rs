//! The pose's numbers, one table (docs/SPEC.md section 1).
//!
//! [`POSE_COLUMNS`] is the one table of what a pose is made of: the column name of
//! every door (`x`, `vy`, `fez`: the CSV header of `cablestab batch`, the page's
//! trajectory file, Python's arrays, the FMU's inputs), where it sits as the core's
//! errors name it (`pose.velocity.y`), its unit, its description, which input of
//! [`Inputs`] it is and how to read and set it on a [`PoseInput`].
//! The order is position, velocity, acceleration, external force; the external force
//! is the optional tail ([`FORCE`]) of the doors that read many poses.

use std::fmt;

use crate::pose::PoseInput;

/// A set of a pose's inputs (a bit set): which group a pose column belongs to, and
/// which inputs a record column depends on (`record::Column::depends`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Inputs(u8);

impl Inputs {
    /// The position P.
    pub const POSITION: Inputs = Inputs(1);
    /// The velocity v.
    pub const VELOCITY: Inputs = Inputs(2);
    /// The acceleration a.
    pub const ACCELERATION: Inputs = Inputs(4);
    /// The external force f_e.
    pub const EXTERNAL_FORCE: Inputs = Inputs(8);
    /// What the tension distribution needs: `F = m_p (a + g e_z) - f_e` at P (not the
    /// velocity: the end-effector is a point mass).
    pub const LOAD: Inputs = Inputs(1 | 4 | 8);
    /// Every input.
    pub const ALL: Inputs = Inputs(15);

    /// Whether every input of `other` is in this set.
    pub const fn contains(self, other: Inputs) -> bool {
        self.0 & other.0 == other.0
    }
}

/// One number of a pose.
#[derive(Clone, Copy)]
pub struct PoseColumn {
    /// Column name, the same in every door (`vx`).
    pub name: &'static str,
    /// Where it sits, as the core's errors name it (`pose.velocity.x`).
    pub field: &'static str,
    /// SI unit as modelDescription.xml writes it (`m/s2`).
    pub unit: &'static str,
    /// One line for people.
    pub description: &'static str,
    /// The input of the record's dependencies it belongs to.
    pub input: Inputs,
    /// Its value in a pose.
    pub get: fn(&PoseInput) -> f64,
    /// Sets it in a pose.
    pub set: fn(&mut PoseInput, f64),
}

impl fmt::Debug for PoseColumn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PoseColumn").field("name", &self.name).finish()
    }
}

/// Builds three columns (x, y, z) of one vector of the pose.
macro_rules! vector {
    ($prefix:literal, $vector:ident, $unit:literal, $input:ident, $desc:literal) => {
        [
            vector!(@axis $prefix, $vector, $unit, $input, $desc, 0, "x"),
            vector!(@axis $prefix, $vector, $unit, $input, $desc, 1, "y"),
            vector!(@axis $prefix, $vector, $unit, $input, $desc, 2, "z"),
        ]
    };
    (@axis $prefix:literal, $vector:ident, $unit:literal, $input:ident, $desc:literal, $i:literal, $axis:literal) => {
        PoseColumn {
            name: concat!($prefix, $axis),
            field: concat!("pose.", stringify!($vector), ".", $axis),
            unit: $unit,
            description: concat!($desc, ", ", $axis),
            input: Inputs::$input,
            get: |p| p.$vector[$i],
            set: |p, v| p.$vector[$i] = v,
        }
    };
}

const POSITION: [PoseColumn; 3] = vector!("", position, "m", POSITION, "End-effector position");
const VELOCITY: [PoseColumn; 3] = vector!("v", velocity, "m/s", VELOCITY, "End-effector velocity");
const ACCELERATION: [PoseColumn; 3] = vector!("a", acceleration, "m/s2", ACCELERATION, "End-effector acceleration");
const EXTERNAL_FORCE: [PoseColumn; 3] = vector!(
    "fe",
    external_force,
    "N",
    EXTERNAL_FORCE,
    "External force on the end-effector"
);

/// The pose's numbers: position, velocity, acceleration, external force.
pub const POSE_COLUMNS: [PoseColumn; 12] = {
    let groups = [POSITION, VELOCITY, ACCELERATION, EXTERNAL_FORCE];
    let mut all = [POSITION[0]; 12];
    let mut i = 0;
    while i < 12 {
        all[i] = groups[i / 3][i % 3];
        i += 1;
    }
    all
};

/// The names of [`POSE_COLUMNS`], in order.
pub const NAMES: [&str; 12] = {
    let mut names = [""; 12];
    let mut i = 0;
    while i < 12 {
        names[i] = POSE_COLUMNS[i].name;
        i += 1;
    }
    names
};

/// The columns every pose file has: position, velocity, acceleration.
pub const MOTION: &[PoseColumn] = POSE_COLUMNS.split_at(9).0;
/// The optional tail: the external force (0 when a file has none).
pub const FORCE: &[PoseColumn] = POSE_COLUMNS.split_at(9).1;

/// The names of the columns of `columns`, in order (for messages: `x,y,z`).
pub fn names(columns: &[PoseColumn], separator: &str) -> String {
    columns.iter().map(|c| c.name).collect::<Vec<_>>().join(separator)
}

/// The columns behind a field of the core's errors: the field's own
/// (`pose.velocity.y` -> `vy`) or those under it (`pose.position` -> `x, y, z`);
/// `None` for a field that is not the pose's.
pub fn columns_under(field: &str) -> Option<String> {
    let under = |column: &&PoseColumn| {
        column
            .field
            .strip_prefix(field)
            .is_some_and(|rest| rest.is_empty() || rest.starts_with('.'))
    };
    let names: Vec<&str> = POSE_COLUMNS.iter().filter(under).map(|c| c.name).collect();
    (!names.is_empty()).then(|| names.join(", "))
}

/// The names of the columns whose input is not in `skip`, in order (a const array:
/// `N` must be their number).
pub const fn names_without<const N: usize>(skip: Inputs) -> [&'static str; N] {
    let mut names = [""; N];
    let (mut i, mut k) = (0, 0);
    while i < POSE_COLUMNS.len() {
        if !skip.contains(POSE_COLUMNS[i].input) {
            names[k] = POSE_COLUMNS[i].name;
            k += 1;
        }
        i += 1;
    }
    assert!(k == N, "N is not the number of columns kept");
    names
}

/// The pose of `values`, given in the order of [`POSE_COLUMNS`]: nine (no external
/// force) or twelve numbers; the columns not given are 0.
pub fn pose_of(values: &[f64]) -> PoseInput {
    // The table's layout: four vectors of three (a test checks it against `set`), so
    // a door that only reads poses keeps none of the table's accessors.
    let mut vectors = [[0.0; 3]; 4];
    for (i, &value) in values.iter().take(POSE_COLUMNS.len()).enumerate() {
        vectors[i / 3][i % 3] = value;
    }
    let [position, velocity, acceleration, external_force] = vectors;
    PoseInput {
        position,
        velocity,
        acceleration,
        external_force,
    }
}

/// The twelve numbers of `pose` in the order of [`POSE_COLUMNS`].
pub fn values_of(pose: &PoseInput) -> [f64; 12] {
    std::array::from_fn(|i| (POSE_COLUMNS[i].get)(pose))
}

/// One comma-separated line of numbers, each in Rust's shortest round-trip form.
pub(crate) fn number_line(values: impl IntoIterator<Item = f64>) -> String {
    let cells: Vec<String> = values.into_iter().map(|v| v.to_string()).collect();
    cells.join(",") + "\n"
}

/// The header line of a pose file in `cablestab batch`'s input format, as `spiral`
/// and `plan` write it: `t`, then the [`MOTION`] columns (`t,x,y,z,vx,vy,vz,ax,ay,az`).
pub fn motion_header() -> String {
    let names: Vec<&str> = std::iter::once("t").chain(MOTION.iter().map(|c| c.name)).collect();
    names.join(",") + "\n"
}

/// The line of [`motion_header`]'s columns for `pose` at time `t`, every number in
/// Rust's shortest round-trip form (a reader gets the same bits back).
pub fn motion_line(t: f64, pose: &PoseInput) -> String {
    let values = values_of(pose);
    number_line(std::iter::once(t).chain(values.into_iter().take(MOTION.len())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_columns_in_the_order_of_the_doors() {
        let all: Vec<&str> = POSE_COLUMNS.iter().map(|c| c.name).collect();
        assert_eq!(all, NAMES);
        assert_eq!(
            all,
            ["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "fex", "fey", "fez"]
        );
        assert_eq!(names(FORCE, ","), "fex,fey,fez");
        assert_eq!(MOTION.len(), 9);
        assert_eq!(POSE_COLUMNS[4].field, "pose.velocity.y");
        assert_eq!(columns_under("pose.velocity.y").as_deref(), Some("vy"));
        assert_eq!(columns_under("pose.external_force").as_deref(), Some("fex, fey, fez"));
        assert_eq!(columns_under("pose.velocityx"), None);
        assert_eq!(columns_under("robot.gravity"), None);
        assert_eq!(POSE_COLUMNS[8].unit, "m/s2");
        assert_eq!(POSE_COLUMNS[11].description, "External force on the end-effector, z");
        assert_eq!(
            names_without::<9>(Inputs::VELOCITY),
            ["x", "y", "z", "ax", "ay", "az", "fex", "fey", "fez"]
        );
    }

    #[test]
    fn values_go_where_their_names_say_and_back() {
        let values: Vec<f64> = (0..12)
            .map(|i| [1e-300, -2.5, 1e300, 5e-324][i % 4] * (i + 1) as f64)
            .collect();
        let pose = pose_of(&values);
        let mut set = PoseInput::default();
        for (column, &value) in POSE_COLUMNS.iter().zip(&values) {
            (column.set)(&mut set, value);
        }
        assert_eq!(values_of(&set), values_of(&pose));
        assert_eq!(pose.velocity[1], values[4]);
        assert_eq!(pose.external_force[2], values[11]);
        assert_eq!(
            values_of(&pose).map(f64::to_bits).to_vec(),
            values.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        let nine = pose_of(&values[..9]);
        assert_eq!(nine.external_force, [0.0; 3]);
        assert_eq!(nine.acceleration, pose.acceleration);
        // Each column reads the field its error name gives.
        for column in &POSE_COLUMNS {
            let mut pose = PoseInput::default();
            (column.set)(&mut pose, f64::NAN);
            assert_eq!(pose.validate().unwrap_err().field(), column.field);
        }
    }
}
