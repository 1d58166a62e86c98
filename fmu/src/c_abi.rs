//! A small C API for embedding the core in C and C++ programs.
//!
//! ```c
//! CablestabRobot *robot = cablestab_robot_new(NULL, CABLESTAB_CATENARY);
//! CablestabPose pose = {{28.5, 20, 10}, {0, 6.283185, 0}, {-3.947842, 0, -0.2}, {0, 0, 0}};
//! CablestabResult result;
//! if (cablestab_solve(robot, &pose, &result) != 0) puts(cablestab_last_error());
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

use cablestab::{CableModel, PoseInput, Robot, StabilityContext};

use crate::model::describe;

/// Cable model code for [`cablestab_robot_new`]: massless straight cables.
pub const CABLESTAB_STRAIGHT: c_int = 1;
/// Cable model code for [`cablestab_robot_new`]: catenary cables.
pub const CABLESTAB_CATENARY: c_int = 2;

/// An opaque robot: the validated description, the cable model and z_M.
pub struct CablestabRobot {
    context: StabilityContext,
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

/// Everything one pose gives. When `feasible` is 0, every number is 0.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct CablestabResult {
    /// 1 when a tension distribution within the bounds exists, else 0.
    pub feasible: c_int,
    /// Cable with the smallest tension at P, 1..4 (0 when infeasible).
    pub weakest_cable: c_int,
    /// Newton iterations of the tension distribution at P.
    pub iterations: u32,
    /// Tensions at the end-effector T_P, N.
    pub tension: [f64; 4],
    /// Tensions at the pulleys T_B, N.
    pub tension_pulley: [f64; 4],
    /// Horizontal forces H, N.
    pub horizontal_force: [f64; 4],
    /// Cable lengths L, m.
    pub length: [f64; 4],
    /// Sags d, m.
    pub sag: [f64; 4],
    /// Sag-to-span ratios d / l.
    pub sag_ratio: [f64; 4],
    /// Static index Omega_s.
    pub omega_s: f64,
    /// Velocity function f(v).
    pub velocity_factor: f64,
    /// Dynamic index Omega_d = Omega_s f(v).
    pub omega_d: f64,
    /// Horizontal tension factor R_Th.
    pub r_th: f64,
    /// Horizontal position factor R_sh.
    pub r_sh: f64,
    /// Vertical tension factor R_Tv.
    pub r_tv: f64,
    /// Vertical position factor R_sv.
    pub r_sv: f64,
    /// Relative equilibrium residual.
    pub residual: f64,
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
        let context = StabilityContext::new(robot, model).map_err(|e| e.to_string())?;
        Ok(Box::into_raw(Box::new(CablestabRobot { context })))
    })
}

/// Solves one pose into `result`: 0 when solved (feasible or not: see
/// `result->feasible`), -1 on error (bad input; see [`cablestab_last_error`]).
///
/// # Safety
/// `robot` must come from [`cablestab_robot_new`]; `pose` and `result` must be valid.
#[no_mangle]
pub unsafe extern "C" fn cablestab_solve(
    robot: *const CablestabRobot,
    pose: *const CablestabPose,
    result: *mut CablestabResult,
) -> c_int {
    guard(-1, || {
        // SAFETY: the caller passes valid pointers or null.
        let (Some(robot), Some(pose), Some(result)) = (unsafe { robot.as_ref() }, unsafe { pose.as_ref() }, unsafe {
            result.as_mut()
        }) else {
            return Err("robot, pose and result must not be NULL".into());
        };
        *result = CablestabResult::default();
        let pose = PoseInput {
            position: pose.position,
            velocity: pose.velocity,
            acceleration: pose.acceleration,
            external_force: pose.external_force,
        };
        let report = robot.context.evaluate(&pose, None).map_err(|e| describe(&e))?;
        let s = &report.stability;
        if let (Some(d), false) = (&report.distribution, s.flags.infeasible) {
            let c = &d.cables;
            *result = CablestabResult {
                feasible: 1,
                weakest_cable: s.weakest_cable.map_or(0, |i| i as c_int + 1),
                iterations: d.iterations,
                tension: c.map(|c| c.tension_effector),
                tension_pulley: c.map(|c| c.tension_pulley),
                horizontal_force: c.map(|c| c.horizontal_force),
                length: c.map(|c| c.length),
                sag: c.map(|c| c.sag),
                sag_ratio: c.map(|c| c.sag_ratio),
                omega_s: s.omega_s,
                velocity_factor: s.velocity_factor,
                omega_d: s.omega_d,
                r_th: s.factors.tension_horizontal,
                r_sh: s.factors.position_horizontal,
                r_tv: s.factors.tension_vertical,
                r_sv: s.factors.position_vertical,
                residual: d.residual,
            };
        }
        Ok(0)
    })
}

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
