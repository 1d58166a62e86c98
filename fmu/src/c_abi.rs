//! A small C API for embedding the core in C and C++ programs.
//!
//! ```c
//! CablestabRobot *robot = cablestab_robot_new(NULL, CABLESTAB_CATENARY);
//! CablestabPose pose = {{28.5, 20, 10}, {0, 6.283185, 0}, {-3.947842, 0, -0.2}, {0, 0, 0}};
//! CablestabRecord record;
//! if (cablestab_solve(robot, &pose, &record) != 0) puts(cablestab_last_error());
//! double t1 = record.values[cablestab_column_index("T1")];
//! cablestab_robot_free(robot);
//! ```
//!
//! The header `fmu/include/cablestab.h` is generated from this file by cbindgen
//! (`cargo xtask fmu`); `cargo xtask test` fails when it is stale.
//!
//! Errors: functions return null or -1 and leave a message for
//! [`cablestab_last_error`]. Like `errno`, the message is kept per thread, so robots
//! may be used from several threads (one robot per thread at a time).

use std::cell::RefCell;
use std::ffi::{c_char, c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use cablestab::record::{self, COLUMN_COUNT};
use cablestab::speed_limit::{Motion, SpeedLimit};
use cablestab::{CableModel, PoseEvaluator, PoseInput, Robot};

use crate::model::describe;

/// Cable model code for [`cablestab_robot_new`]: massless straight cables.
pub const CABLESTAB_STRAIGHT: c_int = 1;
/// Cable model code for [`cablestab_robot_new`]: catenary cables.
pub const CABLESTAB_CATENARY: c_int = 2;

/// An opaque robot: the validated description, the cable model and z_M.
pub struct CablestabRobot {
    context: PoseEvaluator,
}

/// One pose: position (m), velocity (m/s), acceleration (m/s^2) and external force
/// (N) on the end-effector, base frame with z up.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct CablestabPose {
    /// Position P, m.
    pub position: [f64; 3],
    /// Velocity v, m/s.
    pub velocity: [f64; 3],
    /// Acceleration a, m/s^2.
    pub acceleration: [f64; 3],
    /// External force f_e, N.
    pub external_force: [f64; 3],
}

/// Number of columns of the pose record (docs/SPEC.md section 11); the names are
/// given by [`cablestab_column_name`].
pub const CABLESTAB_RECORD_COLUMNS: usize = 49;
/// Capacity of [`CablestabRecord::reason`], bytes with the terminating NUL.
pub const CABLESTAB_REASON_CAPACITY: usize = 256;
const _: () = assert!(
    CABLESTAB_RECORD_COLUMNS == COLUMN_COUNT,
    "the C record must hold the core's record"
);

/// Everything one pose gives: the core's pose record, the same columns in the same
/// order as `cablestab batch` and the FMU outputs (`feasible`, `stable`,
/// `speed_exceeded`, `index_outside_unit`, `T1`.., see [`cablestab_column_name`] and
/// [`cablestab_column_index`]), and why numbers are zero or f(v) is clamped.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct CablestabRecord {
    /// The record's values; flags are 0 or 1, counts are whole numbers.
    pub values: [f64; CABLESTAB_RECORD_COLUMNS],
    /// NUL-terminated UTF-8 reason ("" when nothing is zeroed or clamped), cut at a
    /// character boundary to fit.
    pub reason: [c_char; CABLESTAB_REASON_CAPACITY],
}

impl CablestabRecord {
    fn new(values: [f64; CABLESTAB_RECORD_COLUMNS], reason: Option<String>) -> Self {
        let mut record = CablestabRecord {
            values,
            reason: [0; CABLESTAB_REASON_CAPACITY],
        };
        let reason = reason.unwrap_or_default();
        let mut end = reason.len().min(CABLESTAB_REASON_CAPACITY - 1);
        while !reason.is_char_boundary(end) {
            end -= 1;
        }
        for (slot, &byte) in record.reason.iter_mut().zip(&reason.as_bytes()[..end]) {
            *slot = byte as c_char;
        }
        record
    }
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_error(message: &str) {
    let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = message);
}

fn guard<T>(fallback: T, body: impl FnOnce() -> Result<T, String>) -> T {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(value)) => value,
        Ok(Err(message)) => {
            set_error(&message);
            fallback
        }
        Err(_) => {
            set_error("internal error (panic caught)");
            fallback
        }
    }
}

/// Creates a robot from a JSON description (the core's `RobotSpec`: missing fields
/// take the paper's values, so `"{}"` or NULL is the paper's robot) and a cable model
/// ([`CABLESTAB_STRAIGHT`] or [`CABLESTAB_CATENARY`]). Computes z_M when the JSON
/// gives none. Returns NULL on error (see [`cablestab_last_error`]).
///
/// # Safety
/// `robot_json` must be NULL or a NUL-terminated UTF-8 string.
#[no_mangle]
pub unsafe extern "C" fn cablestab_robot_new(robot_json: *const c_char, model: c_int) -> *mut CablestabRobot {
    guard(std::ptr::null_mut(), || {
        let json = if robot_json.is_null() {
            "{}".to_string()
        } else {
            // SAFETY: the caller passes a NUL-terminated string.
            unsafe { CStr::from_ptr(robot_json) }
                .to_str()
                .map_err(|_| "robot_json: not valid UTF-8".to_string())?
                .to_string()
        };
        let robot: Robot = serde_json::from_str(&json).map_err(|e| format!("robot_json: {e}"))?;
        let model = match model {
            CABLESTAB_STRAIGHT => CableModel::Straight,
            CABLESTAB_CATENARY => CableModel::Catenary,
            other => return Err(format!("model: must be 1 (straight) or 2 (catenary), got {other}")),
        };
        let context = PoseEvaluator::new(robot, model).map_err(|e| e.to_string())?;
        Ok(Box::into_raw(Box::new(CablestabRobot { context })))
    })
}

/// Solves one pose into `record`: 0 when solved (feasible or not: see its `feasible`
/// and `stable` columns), -1 when the pose cannot be evaluated (bad input; see
/// [`cablestab_last_error`]; `record` then holds zeros and the same message as reason).
///
/// # Safety
/// `robot` must come from [`cablestab_robot_new`]; `pose` and `record` must be valid.
#[no_mangle]
pub unsafe extern "C" fn cablestab_solve(
    robot: *const CablestabRobot,
    pose: *const CablestabPose,
    record: *mut CablestabRecord,
) -> c_int {
    guard(-1, || {
        // SAFETY: the caller passes valid pointers or null.
        let (Some(robot), Some(pose), Some(record)) = (unsafe { robot.as_ref() }, unsafe { pose.as_ref() }, unsafe {
            record.as_mut()
        }) else {
            return Err("robot, pose and record must not be NULL".into());
        };
        let pose = PoseInput {
            position: pose.position,
            velocity: pose.velocity,
            acceleration: pose.acceleration,
            external_force: pose.external_force,
        };
        let evaluation = robot.context.evaluate(&pose, None);
        let speed_max = robot.context.robot().spec().speed_max;
        let reason = record::reason(evaluation.as_ref(), speed_max).map(|r| r.to_string());
        *record = CablestabRecord::new(record::values(evaluation.as_ref()), reason);
        evaluation.map(|_| 0).map_err(|e| describe(&e))
    })
}

/// A path through a pose, for [`cablestab_speed_limit`] (docs/SPEC.md section 14.2).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct CablestabPath {
    /// Position P, m.
    pub position: [f64; 3],
    /// Direction of motion u (any non-zero vector).
    pub direction: [f64; 3],
    /// Tangential acceleration along u, m/s^2.
    pub accel_along: f64,
    /// Curvature vector of the path (towards the centre, 1/radius long), 1/m; zeros for
    /// a straight line.
    pub curvature: [f64; 3],
    /// External force f_e, N.
    pub external_force: [f64; 3],
}

/// The speed limit at a pose (docs/SPEC.md section 14.2).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct CablestabSpeedLimit {
    /// v*, m/s: every speed in [0, v*] is feasible, stable, within the margin and at
    /// most v_max (0 when the pose is not even at rest).
    pub speed: f64,
    /// What binds above v*: 1 v_max, 2 margin, 3 T_min, 4 T_max, 5 sag limit, 6
    /// equilibrium, 7 midline point Q infeasible.
    pub binding: c_int,
    /// The cable of the binding bound, 1..4 (0 when no cable binds).
    pub cable: c_int,
    /// 1 when the pose is admissible at rest.
    pub admissible_at_rest: c_int,
}

/// The speed limit along `path` into `limit`: 0 when found, -1 on bad input or when the
/// solver does not converge (see [`cablestab_last_error`]; `limit` then holds zeros).
///
/// # Safety
/// `robot` must come from [`cablestab_robot_new`]; `path` and `limit` must be valid.
#[no_mangle]
pub unsafe extern "C" fn cablestab_speed_limit(
    robot: *const CablestabRobot,
    path: *const CablestabPath,
    limit: *mut CablestabSpeedLimit,
) -> c_int {
    guard(-1, || {
        // SAFETY: the caller passes valid pointers or null.
        let (Some(robot), Some(path), Some(limit)) = (unsafe { robot.as_ref() }, unsafe { path.as_ref() }, unsafe {
            limit.as_mut()
        }) else {
            return Err("robot, path and limit must not be NULL".into());
        };
        *limit = CablestabSpeedLimit::default();
        let motion = Motion {
            direction: path.direction,
            acceleration: path.accel_along,
            curvature: path.curvature,
            external_force: path.external_force,
        };
        let found = SpeedLimit::at(&robot.context, path.position, &motion).map_err(|e| e.to_string())?;
        let [speed, binding, cable] = found.values();
        *limit = CablestabSpeedLimit {
            speed,
            binding: binding as c_int,
            cable: cable as c_int,
            admissible_at_rest: c_int::from(found.admissible_at_rest),
        };
        Ok(0)
    })
}

/// The path a pose is on, into `path` (docs/SPEC.md section 14.2): its position and
/// external force, the direction of its velocity, the tangential part of its
/// acceleration and the curvature its normal part gives (`a_n / |v|^2`), as
/// `cablestab batch --speed-limit` takes each row. 0 when done, -1 for a pose at rest
/// (no direction) or a bad number (see [`cablestab_last_error`]).
///
/// # Safety
/// `pose` and `path` must be valid.
#[no_mangle]
pub unsafe extern "C" fn cablestab_path_of_pose(pose: *const CablestabPose, path: *mut CablestabPath) -> c_int {
    guard(-1, || {
        // SAFETY: the caller passes valid pointers or null.
        let (Some(pose), Some(path)) = (unsafe { pose.as_ref() }, unsafe { path.as_mut() }) else {
            return Err("pose and path must not be NULL".into());
        };
        let input = PoseInput {
            position: pose.position,
            velocity: pose.velocity,
            acceleration: pose.acceleration,
            external_force: pose.external_force,
        };
        let motion = Motion::of_pose(&input).map_err(|e| e.to_string())?;
        *path = CablestabPath {
            position: pose.position,
            direction: motion.direction,
            accel_along: motion.acceleration,
            curvature: motion.curvature,
            external_force: motion.external_force,
        };
        Ok(0)
    })
}

/// The name of record column `index` (`"feasible"`, `"T1"`, ...), NULL past the end.
#[no_mangle]
pub extern "C" fn cablestab_column_name(index: usize) -> *const c_char {
    COLUMN_TEXTS.get(index).map_or(std::ptr::null(), |t| t.name.as_ptr())
}

/// The SI unit of record column `index` (`"N"`, `"m"`, `"1"` when dimensionless), NULL
/// past the end.
#[no_mangle]
pub extern "C" fn cablestab_column_unit(index: usize) -> *const c_char {
    COLUMN_TEXTS.get(index).map_or(std::ptr::null(), |t| t.unit.as_ptr())
}

/// The index of the record column called `name`, or -1 when there is none.
///
/// # Safety
/// `name` must be NULL or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn cablestab_column_index(name: *const c_char) -> c_int {
    if name.is_null() {
        return -1;
    }
    // SAFETY: the caller passes a NUL-terminated string.
    let name = unsafe { CStr::from_ptr(name) };
    name.to_str().ok().and_then(record::index_of).map_or(-1, |i| i as c_int)
}

/// NUL-terminated copies of the record's names and units, made once.
struct ColumnText {
    name: CString,
    unit: CString,
}

static COLUMN_TEXTS: std::sync::LazyLock<Vec<ColumnText>> = std::sync::LazyLock::new(|| {
    record::COLUMNS
        .iter()
        .map(|c| ColumnText {
            name: CString::new(c.name).unwrap_or_default(),
            unit: CString::new(c.unit).unwrap_or_default(),
        })
        .collect()
});

/// Height z_M of the top of the vertical midline used by `robot`, m (NaN for NULL).
///
/// # Safety
/// `robot` must be NULL or come from [`cablestab_robot_new`].
#[no_mangle]
pub unsafe extern "C" fn cablestab_robot_midline_top(robot: *const CablestabRobot) -> f64 {
    // SAFETY: the caller passes a robot or null.
    unsafe { robot.as_ref() }.map_or(f64::NAN, |r| r.context.midline_top())
}

/// The last error message of this thread ("" when none). Valid until the next
/// failing call on the same thread.
#[no_mangle]
pub extern "C" fn cablestab_last_error() -> *const c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// Frees a robot (NULL is ignored).
///
/// # Safety
/// `robot` must be NULL or come from [`cablestab_robot_new`], freed once.
#[no_mangle]
pub unsafe extern "C" fn cablestab_robot_free(robot: *mut CablestabRobot) {
    if !robot.is_null() {
        // SAFETY: from cablestab_robot_new, freed once.
        let _ = catch_unwind(AssertUnwindSafe(|| drop(unsafe { Box::from_raw(robot) })));
    }
}

/// The library version, e.g. "0.1.0".
#[no_mangle]
pub extern "C" fn cablestab_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr() as *const c_char
}
