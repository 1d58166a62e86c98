//! SVG figures with plotters: line charts, grouped bars and a heat map.

use std::path::Path;

use plotters::prelude::*;

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// One named line.
pub struct Series<'a> {
    pub name: &'a str,
    pub points: Vec<(f64, f64)>,
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo == hi {
        (lo - 1.0, hi + 1.0)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

fn failed(path: &Path, e: impl std::fmt::Display) -> String {
    format!("{}: plotting failed: {e}", path.display())
}

/// A line chart of `series` against a common x axis.
pub fn line_chart(path: &Path, title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Result<(), String> {
    let root = SVGBackend::new(path, (900, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| failed(path, e))?;
    let (x0, x1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (y0, y1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| failed(path, e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(|e| failed(path, e))?;
    for (i, s) in series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(s.points.iter().copied(), color.stroke_width(2)))
            .map_err(|e| failed(path, e))?
            .label(s.name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| failed(path, e))?;
    root.present().map_err(|e| failed(path, e))
}

/// Grouped bars: one group per category, one bar per named value set.
pub fn bar_chart(path: &Path, title: &str, categories: &[String], groups: &[(&str, Vec<f64>)]) -> Result<(), String> {
    let root = SVGBackend::new(path, (900, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| failed(path, e))?;
    let n = categories.len() as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..n, 0.0..1.05)
        .map_err(|e| failed(path, e))?;
    let labels = categories.to_vec();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(categories.len() * 2 + 1)
        .x_label_formatter(&move |x| {
            let i = x.floor() as usize;
            if (x - x.floor() - 0.5).abs() < 0.01 && i < labels.len() {
                labels[i].clone()
            } else {
                String::new()
            }
        })
        .y_desc("grey relational degree")
        .draw()
        .map_err(|e| failed(path, e))?;
    let width = 0.8 / groups.len() as f64;
    for (g, (name, values)) in groups.iter().enumerate() {
        let color = PALETTE[g % PALETTE.len()];
        chart
            .draw_series(values.iter().enumerate().map(|(i, &v)| {
                let left = i as f64 + 0.1 + g as f64 * width;
                Rectangle::new([(left, 0.0), (left + width, v)], color.filled())
            }))
            .map_err(|e| failed(path, e))?
            .label(*name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], color.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| failed(path, e))?;
    root.present().map_err(|e| failed(path, e))
}

/// A heat map of `values` (row-major, `ny` rows of `nx`), `None` drawn grey.
pub fn heat_map(
    path: &Path,
    title: &str,
    x_range: [f64; 2],
    y_range: [f64; 2],
    nx: usize,
    values: &[Option<f64>],
) -> Result<(), String> {
    let ny = values.len() / nx;
    let root = SVGBackend::new(path, (900, 760)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| failed(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x_range[0]..x_range[1], y_range[0]..y_range[1])
        .map_err(|e| failed(path, e))?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()
        .map_err(|e| failed(path, e))?;
    let (lo, hi) = values
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let dx = (x_range[1] - x_range[0]) / (nx - 1).max(1) as f64;
    let dy = (y_range[1] - y_range[0]) / (ny - 1).max(1) as f64;
    chart
        .draw_series(values.iter().enumerate().map(|(k, v)| {
            let (i, j) = (k % nx, k / nx);
            let x = x_range[0] + i as f64 * dx;
            let y = y_range[0] + j as f64 * dy;
            let color = match v {
                Some(v) if hi > lo => ViridisRGB::get_color_normalized(*v, lo, hi),
                Some(_) => ViridisRGB::get_color(0.5),
                None => RGBColor(200, 200, 200),
            };
            Rectangle::new(
                [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                color.filled(),
            )
        }))
        .map_err(|e| failed(path, e))?;
    root.present().map_err(|e| failed(path, e))
}
