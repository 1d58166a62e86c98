//! The workspace map: feasibility and a quantity of the pose report over an x-y grid at
//! one height: Omega_s (the paper's), the lowest natural frequency f_min with the winches
//! locked (docs/SPEC.md section 12.4) or the largest cable tension ([`MapQuantity`]).
//!
//! Every cell is a pose without acceleration or external force, at rest or moving with
//! one velocity ([`MapMotion`]; the velocity enters the index through f(v) only), with
//! Omega_d, the margin and, when asked, the speed limit (docs/SPEC.md section 14). The
//! midline point Q is the same for the whole grid, so it is solved once. With the
//! `parallel` feature, rows are computed on all cores (rayon).

use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::binding::BindingConstraint;
use crate::error::{finite, positive, InputError};
use crate::evaluation::PoseEvaluator;
use crate::pose::PoseInput;
use crate::robot::Robot;
use crate::speed_limit::{Motion, SpeedLimit};
use crate::tension::{Infeasibility, TensionDistribution};

/// Most cells of a map (docs/SPEC.md section 10.5), the same as the most samples
/// of a trajectory.
pub const MAX_CELLS: usize = crate::trajectory::MAX_SAMPLES;

/// A regular grid at height `height`, `nx` points over `x_range` and `ny` over
/// `y_range`, both ends included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WorkspaceGrid {
    /// Height z of the plane, m.
    pub height: f64,
    /// Points along x (at least 2).
    pub nx: usize,
    /// Points along y (at least 2).
    pub ny: usize,
    /// `[x_min, x_max]`, m.
    pub x_range: [f64; 2],
    /// `[y_min, y_max]`, m.
    pub y_range: [f64; 2],
}

impl WorkspaceGrid {
    /// The grid over the pulleys' horizontal bounding box.
    pub fn over_frame(robot: &Robot, height: f64, nx: usize, ny: usize) -> Self {
        let (lo, hi) = robot.horizontal_extent();
        WorkspaceGrid {
            height,
            nx,
            ny,
            x_range: [lo[0], hi[0]],
            y_range: [lo[1], hi[1]],
        }
    }

    fn validate(&self) -> Result<(), InputError> {
        finite("grid.height", self.height)?;
        for (name, n) in [("grid.nx", self.nx), ("grid.ny", self.ny)] {
            if !(2..=10_000).contains(&n) {
                return Err(InputError::invalid(
                    name,
                    format!("must be between 2 and 10000, got {n}"),
                ));
            }
        }
        if self.nx * self.ny > MAX_CELLS {
            return Err(InputError::invalid(
                "grid",
                format!(
                    "nx * ny must be at most {MAX_CELLS}, got {} (docs/SPEC.md section 10.5)",
                    self.nx * self.ny
                ),
            ));
        }
        for (name, range) in [("grid.x_range", self.x_range), ("grid.y_range", self.y_range)] {
            finite(name, range[0])?;
            finite(name, range[1])?;
            positive(name, range[1] - range[0]).map_err(|_| InputError::invalid(name, "must be increasing"))?;
        }
        Ok(())
    }

    /// x of column `i`.
    pub fn x(&self, i: usize) -> f64 {
        self.x_range[0] + (self.x_range[1] - self.x_range[0]) * i as f64 / (self.nx - 1) as f64
    }

    /// y of row `j`.
    pub fn y(&self, j: usize) -> f64 {
        self.y_range[0] + (self.y_range[1] - self.y_range[0]) * j as f64 / (self.ny - 1) as f64
    }
}

/// One grid cell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WorkspaceCell {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// P has a distribution within the bounds.
    pub feasible: bool,
    /// The index is defined: P and Q are feasible (the quantities below are 0 otherwise).
    pub stable: bool,
    /// Stable, `|v| <= v_max` and `Omega_d >= omega_min` (docs/SPEC.md section 14.1).
    pub within_margin: bool,
    /// Omega_s (0 where infeasible).
    pub omega_s: f64,
    /// Omega_d at the map's velocity (0 where infeasible).
    pub omega_d: f64,
    /// `Omega_d - omega_min` (0 where infeasible).
    pub margin: f64,
    /// The speed limit v* along the map's direction, m/s (docs/SPEC.md section 14.2;
    /// 0 where not admissible at rest, and when the map was not asked for it).
    pub speed_limit: f64,
    /// Lowest natural frequency f_min with the winches locked, Hz (0 where infeasible,
    /// and where it is not defined: straight inextensible cables hold P rigidly).
    pub f_min: f64,
    /// Largest cable tension `max_i max(T_P,i, T_B,i)`, N (0 where infeasible).
    pub max_tension: f64,
    /// What stops the cell from having an index ([`BindingConstraint::Defined`] where it has one).
    pub binding: BindingConstraint,
}

/// What a workspace map shows (`cablestab map --quantity`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapQuantity {
    /// The static stability index Omega_s (docs/SPEC.md section 4).
    #[default]
    OmegaS,
    /// The lowest natural frequency f_min, Hz (docs/SPEC.md section 12.4).
    FMin,
    /// The largest cable tension, N.
    MaxTension,
    /// The dynamic index Omega_d at the map's velocity (docs/SPEC.md section 4).
    OmegaD,
    /// The margin `Omega_d - omega_min` (docs/SPEC.md section 14.1).
    Margin,
    /// The speed limit v* along the map's direction, m/s (docs/SPEC.md section 14.2).
    SpeedLimit,
}

impl MapMotion {
    /// Every cell moving at `speed` along `direction` (any non-zero vector), the speed
    /// limit along it too.
    pub fn with_speed(speed: f64, direction: [f64; 3]) -> Result<Self, InputError> {
        finite("speed", speed)?;
        if speed < 0.0 {
            return Err(InputError::invalid(
                "speed",
                format!("must not be negative, got {speed}"),
            ));
        }
        let motion = crate::speed_limit::Motion::along(direction);
        let u = motion.unit_direction()?;
        Ok(MapMotion {
            velocity: u.map(|x| speed * x),
            speed_limit_direction: Some(u),
        })
    }
}

/// How the cells of a map move (docs/SPEC.md section 14.3).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MapMotion {
    /// The velocity of every cell, m/s (Omega_d, the margin).
    pub velocity: [f64; 3],
    /// The direction of the speed limit, computed only when given.
    pub speed_limit_direction: Option<[f64; 3]>,
}

impl MapQuantity {
    /// Every quantity, in the order of the CLI's help.
    pub const ALL: [MapQuantity; 6] = [
        MapQuantity::OmegaS,
        MapQuantity::FMin,
        MapQuantity::MaxTension,
        MapQuantity::OmegaD,
        MapQuantity::Margin,
        MapQuantity::SpeedLimit,
    ];

    /// Its name in the doors (`omega_s`, `f_min`, `max_tension`).
    pub fn name(self) -> &'static str {
        match self {
            MapQuantity::OmegaS => "omega_s",
            MapQuantity::FMin => "f_min",
            MapQuantity::MaxTension => "max_tension",
            MapQuantity::OmegaD => "omega_d",
            MapQuantity::Margin => "margin",
            MapQuantity::SpeedLimit => "speed_limit",
        }
    }

    /// Its SI unit, `"1"` for the index.
    pub fn unit(self) -> &'static str {
        match self {
            MapQuantity::OmegaS | MapQuantity::OmegaD | MapQuantity::Margin => "1",
            MapQuantity::FMin => "Hz",
            MapQuantity::MaxTension => "N",
            MapQuantity::SpeedLimit => "m/s",
        }
    }

    /// A cell's value of this quantity (0 where the cell is infeasible).
    pub fn of(self, cell: &WorkspaceCell) -> f64 {
        match self {
            MapQuantity::OmegaS => cell.omega_s,
            MapQuantity::FMin => cell.f_min,
            MapQuantity::MaxTension => cell.max_tension,
            MapQuantity::OmegaD => cell.omega_d,
            MapQuantity::Margin => cell.margin,
            MapQuantity::SpeedLimit => cell.speed_limit,
        }
    }
}

impl FromStr for MapQuantity {
    type Err = InputError;

    fn from_str(text: &str) -> Result<Self, InputError> {
        MapQuantity::ALL.into_iter().find(|q| q.name() == text).ok_or_else(|| {
            InputError::invalid(
                "quantity",
                format!("must be omega_s, f_min, max_tension, omega_d, margin or speed_limit, got {text:?}"),
            )
        })
    }
}

/// The map: `grid.nx * grid.ny` cells, row-major (row j = y index).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorkspaceMap {
    /// The grid.
    pub grid: WorkspaceGrid,
    /// The cells.
    pub cells: Vec<WorkspaceCell>,
}

fn row_with_midline(
    context: &PoseEvaluator,
    grid: &WorkspaceGrid,
    row: usize,
    motion: &MapMotion,
    midline: &Result<TensionDistribution, Infeasibility>,
) -> Result<Vec<WorkspaceCell>, InputError> {
    let y = grid.y(row);
    let mut warm: Option<[f64; 4]> = None;
    (0..grid.nx)
        .map(|i| {
            let x = grid.x(i);
            let pose = PoseInput {
                velocity: motion.velocity,
                ..PoseInput::at_rest([x, y, grid.height])
            };
            // A cell directly under a pulley or otherwise degenerate is not usable:
            // it is shown as infeasible rather than failing the whole map, and the next
            // cell starts cold.
            let Ok(report) = context.evaluate_given_midline(&pose, warm.as_ref(), midline) else {
                warm = None;
                return Ok(WorkspaceCell::unusable(x, y));
            };
            let start = warm;
            warm = report.distribution.as_ref().map(|d| d.horizontal_forces());
            let stable = report.stable();
            let given = |value: Option<f64>| if stable { value.unwrap_or(0.0) } else { 0.0 };
            let speed_limit = match motion.speed_limit_direction {
                Some(direction) if stable => {
                    let limit = SpeedLimit::given_midline(
                        context,
                        pose.position,
                        &Motion::along(direction),
                        start.as_ref(),
                        midline,
                    );
                    match limit {
                        Ok(limit) => limit.speed,
                        Err(crate::speed_limit::SpeedLimitError::Input(e)) => return Err(e),
                        Err(_) => 0.0,
                    }
                }
                _ => 0.0,
            };
            let s = &report.stability;
            Ok(WorkspaceCell {
                x,
                y,
                feasible: report.feasible(),
                stable,
                within_margin: s.flags.within_margin,
                omega_s: s.omega_s,
                omega_d: s.omega_d,
                margin: s.margin,
                speed_limit,
                f_min: given(report.lowest_frequency()),
                max_tension: given(report.largest_tension()),
                binding: BindingConstraint::of(Ok(&report)),
            })
        })
        .collect()
}

impl WorkspaceCell {
    /// A cell that cannot be evaluated (under a pulley): every number 0.
    fn unusable(x: f64, y: f64) -> Self {
        WorkspaceCell {
            x,
            y,
            feasible: false,
            stable: false,
            within_margin: false,
            omega_s: 0.0,
            omega_d: 0.0,
            margin: 0.0,
            speed_limit: 0.0,
            f_min: 0.0,
            max_tension: 0.0,
            binding: BindingConstraint::Unevaluated,
        }
    }
}

/// One row of the map at rest (for progress reporting in a worker).
pub fn workspace_row(
    context: &PoseEvaluator,
    grid: &WorkspaceGrid,
    row: usize,
) -> Result<Vec<WorkspaceCell>, InputError> {
    workspace_row_moving(context, grid, row, &MapMotion::default())
}

/// Row `row` of the map with every cell moving as `motion` says: the cells of that row
/// of [`workspace_map_moving`], each warm-started from its left neighbour.
pub fn workspace_row_moving(
    context: &PoseEvaluator,
    grid: &WorkspaceGrid,
    row: usize,
    motion: &MapMotion,
) -> Result<Vec<WorkspaceCell>, InputError> {
    check(grid, motion)?;
    if row >= grid.ny {
        return Err(InputError::invalid(
            "row",
            format!("must be below ny = {}, got {row}", grid.ny),
        ));
    }
    let midline = context.midline_at(grid.height, None)?;
    row_with_midline(context, grid, row, motion, &midline)
}

/// The grid and the motion, checked before any cell is solved.
fn check(grid: &WorkspaceGrid, motion: &MapMotion) -> Result<(), InputError> {
    grid.validate()?;
    let pose = PoseInput {
        velocity: motion.velocity,
        ..PoseInput::default()
    };
    pose.validate()?;
    if let Some(direction) = motion.speed_limit_direction {
        crate::error::finite3("direction", direction)?;
        if direction == [0.0; 3] {
            return Err(InputError::invalid(
                "direction",
                "must not be zero (a direction of motion)",
            ));
        }
    }
    Ok(())
}

/// The whole map, every cell at rest.
pub fn workspace_map(context: &PoseEvaluator, grid: &WorkspaceGrid) -> Result<WorkspaceMap, InputError> {
    workspace_map_moving(context, grid, &MapMotion::default())
}

/// The whole map with every cell moving as `motion` says (docs/SPEC.md section 14.3).
pub fn workspace_map_moving(
    context: &PoseEvaluator,
    grid: &WorkspaceGrid,
    motion: &MapMotion,
) -> Result<WorkspaceMap, InputError> {
    check(grid, motion)?;
    let midline = context.midline_at(grid.height, None)?;
    #[cfg(feature = "parallel")]
    let rows: Vec<Vec<WorkspaceCell>> = {
        use rayon::prelude::*;
        (0..grid.ny)
            .into_par_iter()
            .map(|j| row_with_midline(context, grid, j, motion, &midline))
            .collect::<Result<_, _>>()?
    };
    #[cfg(not(feature = "parallel"))]
    let rows: Vec<Vec<WorkspaceCell>> = (0..grid.ny)
        .map(|j| row_with_midline(context, grid, j, motion, &midline))
        .collect::<Result<_, _>>()?;
    Ok(WorkspaceMap {
        grid: *grid,
        cells: rows.into_iter().flatten().collect(),
    })
}

/// The most stable cell of `grid` at rest: the stable cell of largest Omega_s
/// (docs/SPEC.md section 4), the first in row-major order among equal ones; `None`
/// when no cell is stable. A reference for one pose's Omega_s at the grid's height.
pub fn most_stable_cell(context: &PoseEvaluator, grid: &WorkspaceGrid) -> Result<Option<WorkspaceCell>, InputError> {
    let map = workspace_map(context, grid)?;
    Ok(map
        .cells
        .into_iter()
        .filter(|c| c.stable)
        .fold(None, |best: Option<WorkspaceCell>, c| match best {
            Some(b) if b.omega_s >= c.omega_s => Some(b),
            _ => Some(c),
        }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{index_of, values};
    use crate::CableModel;

    fn map(model: CableModel) -> (PoseEvaluator, WorkspaceMap) {
        let robot = Robot::default();
        let grid = WorkspaceGrid::over_frame(&robot, 10.0, 11, 10);
        let context = PoseEvaluator::new(robot, model).unwrap();
        let map = workspace_map(&context, &grid).unwrap();
        (context, map)
    }

    #[test]
    fn every_quantity_of_a_cell_is_the_record_of_its_pose() {
        let (context, map) = map(CableModel::Catenary);
        let feasible: Vec<&WorkspaceCell> = map.cells.iter().filter(|c| c.feasible).collect();
        assert!(feasible.len() > 20 && feasible.len() < map.cells.len());
        for cell in &map.cells {
            let report = context.evaluate(&PoseInput::at_rest([cell.x, cell.y, 10.0]), None);
            let Ok(report) = report else {
                assert!(!cell.feasible);
                continue;
            };
            let record = values(Ok(&report));
            let column = |name: &str| record[index_of(name).unwrap()];
            assert_eq!(cell.feasible, column("feasible") == 1.0);
            assert_eq!(cell.stable, column("stable") == 1.0);
            assert_eq!(cell.within_margin, column("within_margin") == 1.0);
            if !cell.stable {
                assert_eq!([cell.omega_s, cell.f_min, cell.max_tension, cell.margin], [0.0; 4]);
                continue;
            }
            // The map's warm start differs from a cold solve: equal to round-off.
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
            assert!(close(cell.f_min, column("f_min")), "{cell:?}");
            let largest = (1..=4)
                .flat_map(|n| [column(&format!("T{n}")), column(&format!("TB{n}"))])
                .fold(0.0, f64::max);
            assert!(close(cell.max_tension, largest), "{cell:?}");
            let spec = context.robot().spec();
            assert!(cell.max_tension >= spec.tension_min && cell.max_tension <= spec.tension_max);
            assert!(cell.f_min > 0.0);
            for q in MapQuantity::ALL {
                assert_eq!(q.name().parse::<MapQuantity>().unwrap(), q);
                // At rest the map computes no speed limit.
                assert_eq!(q.of(cell) > 0.0, q != MapQuantity::SpeedLimit, "{q:?}");
            }
        }
    }

    #[test]
    fn a_row_at_a_velocity_is_that_row_of_the_map() {
        let robot = Robot::default();
        let grid = WorkspaceGrid::over_frame(&robot, 10.0, 11, 10);
        let context = PoseEvaluator::new(robot, CableModel::Catenary).unwrap();
        let motion = MapMotion::with_speed(3.0, [1.0, 1.0, 0.0]).unwrap();
        let map = workspace_map_moving(&context, &grid, &motion).unwrap();
        for row in [0, 4, 9] {
            let cells = workspace_row_moving(&context, &grid, row, &motion).unwrap();
            assert_eq!(cells[..], map.cells[row * grid.nx..(row + 1) * grid.nx]);
        }
        let stable = map.cells.iter().filter(|c| c.stable).count();
        assert!(stable > 0);
        // Faster than v_max: every index 0, no cell within the margin, still stable.
        let fast = MapMotion::with_speed(11.0, [0.0, 1.0, 0.0]).unwrap();
        let cells = workspace_row_moving(&context, &grid, 4, &fast).unwrap();
        assert!(cells.iter().any(|c| c.stable && c.omega_s > 0.0));
        assert!(cells.iter().all(|c| c.omega_d == 0.0 && !c.within_margin));
        assert_eq!(
            workspace_row_moving(&context, &grid, 10, &motion).unwrap_err().field(),
            "row"
        );
        let bad = MapMotion {
            velocity: [f64::NAN, 0.0, 0.0],
            speed_limit_direction: None,
        };
        assert!(workspace_row_moving(&context, &grid, 0, &bad)
            .unwrap_err()
            .field()
            .starts_with("pose.velocity"));
    }

    #[test]
    fn the_most_stable_cell_is_the_largest_omega_s_and_a_finer_grid_never_loses_it() {
        let robot = Robot::default();
        let context = PoseEvaluator::new(robot.clone(), CableModel::Catenary).unwrap();
        let coarse = WorkspaceGrid::over_frame(&robot, 10.0, 11, 10);
        let best = most_stable_cell(&context, &coarse).unwrap().unwrap();
        let map = workspace_map(&context, &coarse).unwrap();
        assert!(best.stable);
        assert!(map.cells.iter().filter(|c| c.stable).all(|c| c.omega_s <= best.omega_s));
        assert!(map.cells.contains(&best));
        // The finer grid holds every node of the coarse one: its best is not lower
        // (equal up to the round-off of other warm starts).
        let fine = WorkspaceGrid::over_frame(&robot, 10.0, 21, 19);
        let finer = most_stable_cell(&context, &fine).unwrap().unwrap();
        assert!(finer.omega_s >= best.omega_s * (1.0 - 1e-12), "{finer:?} vs {best:?}");
        // Above the lowest pulley no cell is stable.
        let high = WorkspaceGrid::over_frame(&robot, 30.0, 5, 5);
        assert_eq!(most_stable_cell(&context, &high).unwrap(), None);
    }

    #[test]
    fn straight_inextensible_cables_have_no_frequency_anywhere() {
        let (_, map) = map(CableModel::Straight);
        assert!(map.cells.iter().any(|c| c.feasible));
        assert!(map.cells.iter().all(|c| c.f_min == 0.0));
        assert!(map.cells.iter().filter(|c| c.feasible).all(|c| c.max_tension > 0.0));
        let error = "omega".parse::<MapQuantity>().unwrap_err();
        assert_eq!(error.field(), "quantity");
    }
}
