//! What the page's views need beyond the pose and study reports: the
//! spiral's poses, the paper's reference tables, a trajectory CSV in the CLI's `batch`
//! input format, and the single-cable calculator checked for results that cannot be
//! computed. Plain Rust on `serde_json::Value`,
//! tested natively like [`crate::api`].

use cablestab::pose_columns::{self, NAMES};
use cablestab::single_cable::CableGiven;
use cablestab::study::{StudyParameters, PAPER_EPSILON_MIN, PAPER_TABLE_3, PAPER_TABLE_4, PAPER_ZETAS};
use cablestab::trajectory::{sample_times, Spiral};
use cablestab::{CableState, PoseInput};
use serde_json::{json, Value};

use crate::api::ApiError;

/// The spiral's pose at time `t` (docs/SPEC.md section 5, Eq. 26).
pub fn spiral_pose(spiral: &Spiral, t: f64) -> Result<PoseInput, ApiError> {
    spiral.validate()?;
    if !t.is_finite() {
        return Err(ApiError {
            message: format!("spiral.t: must be a finite number, got {t}"),
            field: Some("spiral.t".into()),
        });
    }
    let pose = spiral.pose(t);
    pose.validate().map_err(|_| ApiError {
        message: format!("spiral.t: the spiral's pose at t = {t} s is not finite (too far from the start)"),
        field: Some("spiral.t".into()),
    })?;
    Ok(pose)
}

/// `points` positions of the study's spiral from 0 to its duration (for plan views).
pub fn spiral_path(params: &StudyParameters, points: usize) -> Result<Vec<[f64; 3]>, ApiError> {
    params.spiral.validate()?;
    let times = sample_times(params.duration, points.clamp(2, 10_000))?;
    Ok(times.iter().map(|&t| params.spiral.pose(t).position).collect())
}

/// The paper's published values the page shows beside ours (docs/SPEC.md 8.7, 8.8).
pub fn paper_tables() -> Value {
    json!({
        "table3": PAPER_TABLE_3.iter().map(|(model, min, max)| json!({"model": model.name(), "min": min, "max": max})).collect::<Vec<_>>(),
        "table4": PAPER_TABLE_4.iter().map(|(factor, degree, rank)| json!({"factor": factor, "degree": degree, "rank": rank})).collect::<Vec<_>>(),
        "zeta": PAPER_ZETAS[0],
        "zetas": PAPER_ZETAS,
        "epsilon_min": PAPER_EPSILON_MIN,
    })
}

/// Columns of the CLI's `batch` input (`cablestab batch --input`): the time, then the
/// core's pose columns ([`cablestab::pose_columns::POSE_COLUMNS`]), the external force
/// optional.
fn required_names() -> impl Iterator<Item = &'static str> {
    std::iter::once("t").chain(NAMES[..9].iter().copied())
}
/// The most rows a page trajectory may have (as `Calculator::trajectory`).
pub const MAX_ROWS: usize = crate::api::MAX_POSES;

fn csv_error(message: String) -> ApiError {
    ApiError {
        message,
        field: Some("trajectory".into()),
    }
}

/// The separator of a CSV file, read off its header: a comma, or a semicolon (the
/// default of spreadsheets where the decimal mark is a comma) or a tab when the
/// header holds one of them and no comma.
fn separator(header: &str) -> char {
    [';', '\t']
        .into_iter()
        .find(|&c| header.contains(c) && !header.contains(','))
        .unwrap_or(',')
}

/// What a header without the needed columns holds, in a few words.
fn found(headers: &[&str]) -> String {
    let shown: Vec<&str> = headers.iter().take(13).copied().collect();
    let more = if headers.len() > shown.len() { ", ..." } else { "" };
    format!(
        "found {} column{}: {}{more}",
        headers.len(),
        if headers.len() == 1 { "" } else { "s" },
        shown.join(", ")
    )
}

/// Parses a trajectory CSV in the `batch` input format: times and poses. Columns
/// are separated by commas, semicolons or tabs (read off the header); with semicolons or
/// tabs a decimal comma is read as a decimal point. Bad input names its line and
/// column as the CLI does. `number` reads one cell (`None` when it
/// is not a number): `str::parse` natively, JavaScript's `Number` in the browser, which
/// keeps Rust's float parser out of the module (about 10 KB).
pub fn parse_trajectory_csv(
    name: &str,
    text: &str,
    number: impl Fn(&str) -> Option<f64>,
) -> Result<(Vec<f64>, Vec<PoseInput>), ApiError> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| csv_error(format!("{name}: the file is empty")))?;
    let sep = separator(header);
    let headers: Vec<&str> = header.split(sep).map(|h| h.trim().trim_matches('"')).collect();
    let index = |column: &str| headers.iter().position(|h| *h == column);
    let need = || required_names().collect::<Vec<_>>().join(",");
    let required = required_names()
        .map(|column| {
            index(column).ok_or_else(|| {
                csv_error(format!(
                    "{name}: missing column {column:?} (need {}; {})",
                    need(),
                    found(&headers)
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let force_names = &NAMES[9..];
    let optional: Vec<Option<usize>> = force_names.iter().map(|c| index(c)).collect();
    let has_force = optional.iter().all(Option::is_some);
    if !has_force && optional.iter().any(Option::is_some) {
        return Err(csv_error(format!(
            "{name}: give all of {} or none",
            force_names.join(",")
        )));
    }
    // The time and the pose columns, in the order of the core's table.
    let columns: Vec<(usize, &str)> = required
        .iter()
        .copied()
        .zip(required_names())
        .chain(optional.iter().flatten().copied().zip(force_names.iter().copied()))
        .collect();
    let mut times = Vec::new();
    let mut poses = Vec::new();
    for (index, line) in lines {
        if poses.len() == MAX_ROWS {
            return Err(csv_error(format!("{name}: more than {MAX_ROWS} poses")));
        }
        let cells: Vec<String> = line
            .split(sep)
            .map(|c| {
                let c = c.trim().trim_matches('"');
                if sep == ',' {
                    c.to_string()
                } else {
                    c.replace(',', ".")
                }
            })
            .collect();
        let line = index + 1;
        let field = |column: usize, label: &str| -> Result<f64, ApiError> {
            let text = cells.get(column).map_or("", String::as_str);
            let value = number(text).ok_or_else(|| {
                csv_error(format!(
                    "{name}: line {line}, column {label}: \"{text}\" is not a number"
                ))
            })?;
            if value.is_finite() {
                Ok(value)
            } else {
                Err(csv_error(format!(
                    "{name}: line {line}, column {label}: must be finite, got {text}"
                )))
            }
        };
        let v: Vec<f64> = columns
            .iter()
            .map(|&(c, label)| field(c, label))
            .collect::<Result<_, _>>()?;
        times.push(v[0]);
        poses.push(pose_columns::pose_of(&v[1..]));
    }
    if poses.is_empty() {
        return Err(csv_error(format!("{name}: no poses after the header")));
    }
    Ok((times, poses))
}

/// Checks that every number of a single-cable result is finite: a cable whose length
/// or tensions overflow is reported at the value that makes it so, never shown as "-".
pub fn check_cable(
    state: &CableState,
    profile: &[[f64; 2]],
    given: &CableGiven,
    span: f64,
    rise: f64,
) -> Result<(), ApiError> {
    let c = state;
    let named = [
        ("horizontal_force", c.horizontal_force),
        ("tension_effector", c.tension_effector),
        ("tension_pulley", c.tension_pulley),
        ("vertical_force_effector", c.vertical_force_effector),
        ("slope_effector", c.slope_effector),
        ("slope_pulley", c.slope_pulley),
        ("length", c.length),
        ("sag", c.sag),
        ("sag_ratio", c.sag_ratio),
    ];
    let mut bad: Vec<&str> = named.iter().filter(|(_, v)| !v.is_finite()).map(|(k, _)| *k).collect();
    if profile.iter().flatten().any(|v| !v.is_finite()) {
        bad.push("profile");
    }
    if bad.is_empty() {
        return Ok(());
    }
    // The catenary overflows when w l / H is too large: blame the value that is
    // out of the ordinary scale of a cable (a span or rise beyond 1e9 m), else H or L.
    let field = if span > 1e9 {
        "span"
    } else if rise.abs() > 1e9 {
        "rise"
    } else {
        match given {
            CableGiven::HorizontalForce(_) => "horizontal_force",
            CableGiven::Length(_) => "length",
        }
    };
    let why = match field {
        "span" | "rise" => "too large: the cable's length and tensions overflow",
        "length" => "too long for this span: the cable's tensions overflow",
        _ => "too small for this span and weight: the cable's length and tensions overflow",
    };
    Err(ApiError {
        message: format!("{field}: {why} ({} cannot be computed)", bad.join(", ")),
        field: Some(field.into()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spiral_pose_is_the_cores_and_refuses_infinite_time() {
        let spiral = Spiral::default();
        assert_eq!(spiral_pose(&spiral, 2.5).unwrap(), spiral.pose(2.5));
        let error = spiral_pose(&spiral, f64::NEG_INFINITY).unwrap_err();
        assert_eq!(error.field.as_deref(), Some("spiral.t"));
        assert_eq!(
            spiral_pose(&spiral, 1e200).unwrap_err().field.as_deref(),
            Some("spiral.t")
        );
        let bad = Spiral {
            radius: f64::NAN,
            ..Spiral::default()
        };
        assert_eq!(
            spiral_pose(&bad, 1.0).unwrap_err().field.as_deref(),
            Some("spiral.radius")
        );
    }

    #[test]
    fn spiral_path_starts_and_ends_on_the_spiral() {
        let params = StudyParameters::default();
        let path = spiral_path(&params, 121).unwrap();
        assert_eq!(path.len(), 121);
        assert_eq!(path[0], params.spiral.pose(0.0).position);
        assert_eq!(path[120], params.spiral.pose(params.duration).position);
    }

    #[test]
    fn paper_tables_come_from_the_core() {
        let tables = paper_tables();
        assert_eq!(tables["table4"].as_array().unwrap().len(), 8);
        assert_eq!(tables["table4"][1]["factor"], json!("y"));
        assert_eq!(tables["table3"][0]["max"], json!(5100.0));
    }

    fn parse_trajectory_csv_natively(name: &str, text: &str) -> Result<(Vec<f64>, Vec<PoseInput>), ApiError> {
        parse_trajectory_csv(name, text, |t| t.parse().ok())
    }

    #[test]
    fn trajectory_csv_reads_the_batch_format() {
        let text = "t,x,y,z,vx,vy,vz,ax,ay,az\n0,30,40,12,0,0,0,0,0,0\n0.1,31,40,12,1,0,0,0,0,0\n";
        let (times, poses) = parse_trajectory_csv_natively("p.csv", text).unwrap();
        assert_eq!(times, vec![0.0, 0.1]);
        assert_eq!(poses[1].position, [31.0, 40.0, 12.0]);
        assert_eq!(poses[1].velocity, [1.0, 0.0, 0.0]);
        let missing = parse_trajectory_csv_natively("p.csv", "t,x,y\n0,1,2\n").unwrap_err();
        assert!(missing.message.contains("missing column \"z\""), "{}", missing.message);
        let junk = parse_trajectory_csv_natively("p.csv", &text.replace("31", "abc")).unwrap_err();
        assert_eq!(junk.message, "p.csv: line 3, column x: \"abc\" is not a number");
        let forces = "t,x,y,z,vx,vy,vz,ax,ay,az,fex\n0,30,40,12,0,0,0,0,0,0,1\n";
        assert!(parse_trajectory_csv_natively("p.csv", forces)
            .unwrap_err()
            .message
            .contains("fex,fey,fez"));
    }

    #[test]
    fn semicolon_and_tab_files_read_as_the_comma_file_and_an_unknown_one_says_what_it_holds() {
        let comma = "t,x,y,z,vx,vy,vz,ax,ay,az\n0,30.5,40,12,0,0,0,0,0,0\n0.1,31,40,12,1.25,0,0,0,0,-0.5\n";
        let want = parse_trajectory_csv_natively("p.csv", comma).unwrap();
        let semicolon = comma.replace(',', ";").replace('.', ",");
        assert_eq!(parse_trajectory_csv_natively("p.csv", &semicolon).unwrap(), want);
        assert_eq!(
            parse_trajectory_csv_natively("p.csv", &comma.replace(',', "\t")).unwrap(),
            want
        );
        let pipes = comma.replace(',', "|");
        let error = parse_trajectory_csv_natively("p.csv", &pipes).unwrap_err();
        assert!(
            error.message.ends_with("found 1 column: t|x|y|z|vx|vy|vz|ax|ay|az)"),
            "{}",
            error.message
        );
    }

    #[test]
    fn an_overflowing_cable_is_an_error_at_its_field() {
        let weight = 0.188 * 9.8;
        let h = |h| CableGiven::HorizontalForce(h);
        let field = |span, rise, given| {
            crate::api::solve_cable(span, rise, weight, given, 11)
                .unwrap_err()
                .field
        };
        assert_eq!(field(100.0, 13.0, h(0.2)).as_deref(), Some("horizontal_force"));
        assert_eq!(field(1e308, 13.0, h(800.0)).as_deref(), Some("span"));
        assert_eq!(field(100.0, 1e308, h(800.0)).as_deref(), Some("rise"));
        crate::api::solve_cable(100.0, 13.0, weight, h(800.0), 11).unwrap();
    }
}
