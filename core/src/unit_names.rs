//! The names the FMUs (the calculator and the plant) give the robot's fields, so that
//! an [`InputError`](crate::InputError) about a field names the parameter the user of
//! a unit can change.

/// The FMU parameter(s) behind a robot field of the core's errors
/// (`robot.cable_density` -> `rho`); `None` for a field that is not the robot's. Both
/// units name the robot's parameters alike.
pub fn robot_parameter(field: &str) -> Option<&'static str> {
    Some(match field {
        "robot.cable_density" => "rho",
        "robot.end_effector_mass" => "m_p",
        "robot.tension_min" => "T_min",
        "robot.tension_max" => "T_max",
        "robot.sag_ratio_max" => "r_max",
        "robot.gravity" => "g",
        "robot.speed_max" => "v_max",
        "robot.midline_top" => "z_M",
        "robot.cable_stiffness" => "cable_stiffness",
        f if f.starts_with("robot.weights") => "p1, p2, q1, q2",
        f if f.starts_with("robot.pulleys") => "B1_x .. B4_z",
        _ => return None,
    })
}
