//! Figures 1-2 of the report: the nominal arm and, for each lock set, the workspace the rest of
//! the arm reaches (the annulus of [`crate::arm::workspace`], its hole white), as one PNG
//! (plotters, bitmap backend, the `dejavu` font: no system library).

use crate::arm;
use crate::problem::{Design, Problem};
use plotters::prelude::*;
use std::path::Path;

fn circle(centre: (f64, f64), r: f64) -> Vec<(f64, f64)> {
    (0..=180)
        .map(|k| {
            let a = k as f64 / 180.0 * 2.0 * std::f64::consts::PI;
            (centre.0 + r * a.cos(), centre.1 + r * a.sin())
        })
        .collect()
}

/// Draw `design` of `problem` into `path`: panel 0 the healthy arm and its reach, then one panel
/// per lock set.
pub fn draw(path: &Path, problem: &Problem, design: &Design, title: &str) -> Result<(), String> {
    static FONT: std::sync::Once = std::sync::Once::new();
    FONT.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
    let sets = problem.lock_sets();
    let panels = sets.len() + 1;
    let columns = panels.min(4);
    let rows = panels.div_ceil(columns);
    let size = 360u32;
    let root = BitMapBackend::new(path, (size * columns as u32, size * rows as u32 + 40)).into_drawing_area();
    let e = |err: &dyn std::fmt::Display| format!("{}: {err}", path.display());
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(|x| e(&x))?;
    let reach = problem.total_length * 1.05;
    let points: Vec<(f64, f64)> = arm::joints(&design.theta, &design.lengths).iter().map(|p| (p[0], p[1])).collect();
    for (k, area) in root.split_evenly((rows, columns)).iter().enumerate().take(panels) {
        let caption = if k == 0 {
            "nominal".to_string()
        } else {
            format!(
                "joint{} {} locked",
                if sets[k - 1].len() > 1 { "s" } else { "" },
                sets[k - 1].iter().map(|j| (j + 1).to_string()).collect::<Vec<_>>().join(", ")
            )
        };
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .caption(caption, ("sans-serif", 15))
            .x_label_area_size(22)
            .y_label_area_size(30)
            .build_cartesian_2d(-reach..reach, -reach..reach)
            .map_err(|x| e(&x))?;
        chart.configure_mesh().x_labels(5).y_labels(5).draw().map_err(|x| e(&x))?;
        let (centre, inner, outer) = if k == 0 {
            ((0.0, 0.0), 0.0, problem.total_length)
        } else {
            let w = arm::workspace(&design.theta, &design.lengths, &sets[k - 1]);
            ((w.centre[0], w.centre[1]), w.inner, w.outer)
        };
        let reachable = RGBColor(170, 200, 240);
        chart.draw_series(std::iter::once(Polygon::new(circle(centre, outer), reachable.filled()))).map_err(|x| e(&x))?;
        if inner > 0.0 {
            chart.draw_series(std::iter::once(Polygon::new(circle(centre, inner), WHITE.filled()))).map_err(|x| e(&x))?;
            chart.draw_series(LineSeries::new(circle(centre, inner), RED.stroke_width(1))).map_err(|x| e(&x))?;
        }
        chart.draw_series(LineSeries::new(points.clone(), BLACK.stroke_width(3))).map_err(|x| e(&x))?;
        for (j, p) in points.iter().enumerate() {
            let locked = k > 0 && sets[k - 1].contains(&j);
            let style = if locked { RED.filled() } else { BLACK.filled() };
            chart.draw_series(std::iter::once(Circle::new(*p, if locked { 6 } else { 4 }, style))).map_err(|x| e(&x))?;
        }
        let target = (problem.target[0], problem.target[1]);
        chart.draw_series(std::iter::once(Cross::new(target, 6, GREEN.stroke_width(2)))).map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))
}
