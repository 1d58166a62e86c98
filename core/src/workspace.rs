//! The workspace map: feasibility and Omega_s over an x-y grid at one height.
//!
//! Every cell is a static pose (no velocity, acceleration or external force). The
//! midline point Q is the same for the whole grid, so it is solved once. With the
//! `parallel` feature, rows are computed on all cores (rayon).

use serde::{Deserialize, Serialize};

use crate::error::{finite, positive, InputError};
use crate::pose::PoseInput;
use crate::robot::Robot;
use crate::stability::StabilityContext;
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
    /// A feasible static distribution exists here (and at Q).
    pub feasible: bool,
    /// Omega_s (0 where infeasible).
    pub omega_s: f64,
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
    context: &StabilityContext,
    grid: &WorkspaceGrid,
    row: usize,
    midline: &Result<TensionDistribution, Infeasibility>,
) -> Vec<WorkspaceCell> {
    let y = grid.y(row);
    let mut warm: Option<[f64; 4]> = None;
    (0..grid.nx)
        .map(|i| {
            let x = grid.x(i);
            let pose = PoseInput::at_rest([x, y, grid.height]);
            // A cell directly under a pulley or otherwise degenerate is not usable:
            // it is shown as infeasible rather than failing the whole map.
            match context.evaluate_given_midline(&pose, warm.as_ref(), midline) {
                Ok(report) => {
                    warm = report.distribution.as_ref().map(|d| d.horizontal_forces());
                    let feasible = report.stable();
                    WorkspaceCell {
                        x,
                        y,
                        feasible,
                        omega_s: report.stability.omega_s,
                    }
                }
                Err(_) => WorkspaceCell {
                    x,
                    y,
                    feasible: false,
                    omega_s: 0.0,
                },
            }
        })
        .collect()
}

/// One row of the map (for progress reporting in a worker).
pub fn workspace_row(
    context: &StabilityContext,
    grid: &WorkspaceGrid,
    row: usize,
) -> Result<Vec<WorkspaceCell>, InputError> {
    grid.validate()?;
    if row >= grid.ny {
        return Err(InputError::invalid(
            "row",
            format!("must be below ny = {}, got {row}", grid.ny),
        ));
    }
    let midline = context.midline_at(grid.height, None)?;
    Ok(row_with_midline(context, grid, row, &midline))
}

/// The whole map.
pub fn workspace_map(context: &StabilityContext, grid: &WorkspaceGrid) -> Result<WorkspaceMap, InputError> {
    grid.validate()?;
    let midline = context.midline_at(grid.height, None)?;
    #[cfg(feature = "parallel")]
    let rows: Vec<Vec<WorkspaceCell>> = {
        use rayon::prelude::*;
        (0..grid.ny)
            .into_par_iter()
            .map(|j| row_with_midline(context, grid, j, &midline))
            .collect()
    };
    #[cfg(not(feature = "parallel"))]
    let rows: Vec<Vec<WorkspaceCell>> = (0..grid.ny)
        .map(|j| row_with_midline(context, grid, j, &midline))
        .collect();
    Ok(WorkspaceMap {
        grid: *grid,
        cells: rows.into_iter().flatten().collect(),
    })
}
