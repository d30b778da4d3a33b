//! PNG plots of recorded variables against time (plotters, bitmap backend; the font comes from
//! the `dejavu` crate, so no system font library is needed).

use crate::observer::MemoryObserver;
use crate::output::Output;
use crate::Error;
use plotters::prelude::*;
use std::path::Path;

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

/// One panel per column of `record`, stacked, sharing the time axis.
pub fn write_png(path: &Path, record: &MemoryObserver, title: &str) -> Result<(), Error> {
    register_font();
    let fail = |message: String| Error::Plot { path: path.to_path_buf(), message };
    if record.time.len() < 2 || record.columns.is_empty() {
        return Err(fail("nothing to plot".into()));
    }
    let panels = record.columns.len();
    let (mut output, partial) = beside(path)?;
    let root = BitMapBackend::new(&partial, (900, 120 + 220 * panels as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(|e| fail(e.to_string()))?;
    let (t0, t1) = (record.time[0], *record.time.last().unwrap_or(&1.0));
    for (i, area) in root.split_evenly((panels, 1)).iter().enumerate() {
        let series: Vec<(f64, f64)> = record.time.iter().zip(record.rows()).map(|(t, r)| (*t, r[i])).collect();
        let (lo, hi) = series.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, y)| (lo.min(*y), hi.max(*y)));
        let pad = ((hi - lo) * 0.05).max(1e-12);
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(70)
            .caption(&record.columns[i], ("sans-serif", 16))
            .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
            .map_err(|e| fail(e.to_string()))?;
        chart.configure_mesh().x_desc("time [s]").draw().map_err(|e| fail(e.to_string()))?;
        chart.draw_series(LineSeries::new(series, &BLUE)).map_err(|e| fail(e.to_string()))?;
    }
    root.present().map_err(|e| fail(e.to_string()))?;
    output.commit()
}

/// One panel of one signal as several runs give it (the harness's and another tool's), each
/// series `(label, time, values)` in its own colour, with a legend.
pub fn write_comparison(path: &Path, title: &str, series: &[(&str, &[f64], &[f64])]) -> Result<(), Error> {
    register_font();
    let fail = |message: String| Error::Plot { path: path.to_path_buf(), message };
    let points = |(_, t, y): &(&str, &[f64], &[f64])| {
        t.iter().zip(y.iter()).filter(|(_, y)| y.is_finite()).map(|(t, y)| (*t, *y)).collect::<Vec<_>>()
    };
    let all: Vec<Vec<(f64, f64)>> = series.iter().map(points).collect();
    let flat = || all.iter().flatten();
    let (t0, t1) = flat().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (t, _)| (a.min(*t), b.max(*t)));
    let (lo, hi) = flat().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, y)| (a.min(*y), b.max(*y)));
    if !(t1 > t0) || !(hi >= lo) {
        return Err(fail("nothing to plot".into()));
    }
    let pad = ((hi - lo) * 0.05).max(1e-12);
    let (mut output, partial) = beside(path)?;
    let root = BitMapBackend::new(&partial, (900, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(70)
        .caption(title, ("sans-serif", 18))
        .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
        .map_err(|e| fail(e.to_string()))?;
    chart.configure_mesh().x_desc("time [s]").draw().map_err(|e| fail(e.to_string()))?;
    for (i, ((label, _, _), line)) in series.iter().zip(all).enumerate() {
        let colour = Palette99::pick(i).to_rgba();
        chart
            .draw_series(LineSeries::new(line, colour))
            .map_err(|e| fail(e.to_string()))?
            .label(*label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
    }
    chart.configure_series_labels().background_style(WHITE).border_style(BLACK).draw().map_err(|e| fail(e.to_string()))?;
    root.present().map_err(|e| fail(e.to_string()))?;
    output.commit()
}

/// A plot is drawn into a new file beside `path`, renamed when complete (crate::output); the
/// new file keeps the extension, by which the encoder picks the format.
fn beside(path: &Path) -> Result<(Output, std::path::PathBuf), Error> {
    let extension = path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_else(|| "png".into());
    let output = Output::create_as(path, Default::default(), &format!(".partial.{extension}"))?;
    let partial = output.in_progress().to_path_buf();
    Ok((output, partial))
}
