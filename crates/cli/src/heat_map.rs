//! Heat maps for two-parameter sweeps: one cell per grid case, coloured by the
//! metric on a perceptually ordered scale, with a colour bar. Failed cases
//! stay blank.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::{Format, font, format_of};

/// A grid of values to draw.
pub struct HeatMap<'a> {
    /// Title above the map.
    pub title: &'a str,
    /// Label and tick texts of the columns (first parameter).
    pub x_label: &'a str,
    /// Column tick texts.
    pub x_values: &'a [String],
    /// Label of the rows (second parameter).
    pub y_label: &'a str,
    /// Row tick texts.
    pub y_values: &'a [String],
    /// `z[i][j]` for column i, row j (None: no value).
    pub z: &'a [Vec<Option<f64>>],
    /// What the colour means, with unit.
    pub z_label: &'a str,
}

/// Stops of the colour scale (viridis, sampled), dark = low.
const SCALE: [(u8, u8, u8); 5] = [
    (68, 1, 84),
    (59, 82, 139),
    (33, 145, 140),
    (94, 201, 98),
    (253, 231, 37),
];

/// The colour of `t` in [0, 1] by linear interpolation between the stops.
pub fn color(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (SCALE.len() - 1) as f64;
    let i = (x.floor() as usize).min(SCALE.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (SCALE[i], SCALE[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn draw<DB: DrawingBackend>(area: DrawingArea<DB, Shift>, map: &HeatMap) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    area.fill(&WHITE).map_err(e)?;
    let (main, bar) = area.split_horizontally(860);
    let values: Vec<f64> = map.z.iter().flatten().flatten().copied().collect();
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let span = if hi > lo { hi - lo } else { 1.0 };
    let (nx, ny) = (map.x_values.len(), map.y_values.len());
    let mut chart = ChartBuilder::on(&main)
        .caption(map.title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        // A segmented range 0..n has n + 1 segments: one per cell from 0..n-1.
        .build_cartesian_2d(
            (0..nx as i32 - 1).into_segmented(),
            (0..ny as i32 - 1).into_segmented(),
        )
        .map_err(e)?;
    let label = |values: &[String], v: &SegmentValue<i32>| match v {
        SegmentValue::CenterOf(i) => values.get(*i as usize).cloned().unwrap_or_default(),
        _ => String::new(),
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(map.x_label)
        .y_desc(map.y_label)
        .x_labels(nx + 1)
        .y_labels(ny + 1)
        .x_label_formatter(&|v| label(map.x_values, v))
        .y_label_formatter(&|v| label(map.y_values, v))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    let cells = map.z.iter().enumerate().flat_map(|(i, column)| {
        column.iter().enumerate().filter_map(move |(j, v)| {
            v.map(|v| {
                let (x, y) = (i as i32, j as i32);
                Rectangle::new(
                    [
                        (SegmentValue::Exact(x), SegmentValue::Exact(y)),
                        (SegmentValue::Exact(x + 1), SegmentValue::Exact(y + 1)),
                    ],
                    color((v - lo) / span).filled(),
                )
            })
        })
    });
    chart.draw_series(cells).map_err(e)?;
    // Colour bar: 50 bands from low to high, labelled at the ends and middle.
    let mut scale = ChartBuilder::on(&bar)
        .margin_top(60)
        .margin_bottom(65)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, lo..lo + span)
        .map_err(e)?;
    scale
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(map.z_label)
        .y_labels(5)
        .y_label_formatter(&|v| format!("{v:.4e}"))
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(e)?;
    scale
        .draw_series((0..50).map(|k| {
            let (a, b) = (k as f64 / 50.0, (k + 1) as f64 / 50.0);
            Rectangle::new(
                [(0.0, lo + a * span), (1.0, lo + b * span)],
                color((a + b) / 2.0).filled(),
            )
        }))
        .map_err(e)?;
    area.present().map_err(e)
}

/// Writes `map` to `path` (`.png` or `.svg`); `option` names the option in errors.
pub fn write_heat_map(path: &Path, map: &HeatMap, option: &str) -> Result<(), String> {
    font()?;
    let size = (1000, 650);
    let format = format_of(path, option)?;
    crate::atomic::through(path, |temporary| {
        match format {
            Format::Png => draw(BitMapBackend::new(temporary, size).into_drawing_area(), map),
            Format::Svg => draw(SVGBackend::new(temporary, size).into_drawing_area(), map),
        }
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colour_scale_runs_from_the_first_stop_to_the_last() {
        assert_eq!(color(0.0), RGBColor(68, 1, 84));
        assert_eq!(color(1.0), RGBColor(253, 231, 37));
        assert_eq!(color(0.5), RGBColor(33, 145, 140));
        assert_eq!(color(f64::NAN), color(0.0));
        assert_eq!(color(7.0), color(1.0));
    }
}
