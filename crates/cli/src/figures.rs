//! The figures every run writes beside its files, the pictures a gear
//! engineer reads first:
//!
//! - `lte.png`: LTE against time, the analysis window shaded and the settling
//!   part before it drawn in grey (it is excluded from every metric);
//! - `spectrum.png`: the LTE amplitude spectrum over the analysis window with
//!   the drive's characteristic frequencies marked, so each peak can be put
//!   down to a shaft or a mesh at a glance;
//! - `mesh.png`: mesh forces, mesh stiffness and contact state of both pairs,
//!   where separation and back-flank contact show up.
//!
//! Angles are shown in arcsec by default (the unit TE specifications use);
//! [`FigureOptions`] switches to rad and to a linear spectrum axis.

use std::collections::BTreeMap;
use std::path::Path;

use clap::ValueEnum;
use plotters::style::{Color, RGBAColor, RGBColor};
use spurdyn_model::metrics::{ARCSEC_PER_RAD, Metrics, window};
use spurdyn_model::signal::{SignalError, amplitude_spectrum};
use spurdyn_model::{DriveParams, Sample};

use crate::plot::{
    Band, Curve, Figure, Panel, SIZE, Scale, Series, VerticalLine, pale, write_figure,
};

/// The unit angles (LTE) are displayed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum AngleUnit {
    /// Arcseconds, the unit of TE specifications and of the paper.
    #[default]
    Arcsec,
    /// Radians, the unit of `timeseries.csv`.
    Rad,
}

impl AngleUnit {
    /// Display units per radian.
    pub fn per_rad(self) -> f64 {
        match self {
            Self::Arcsec => ARCSEC_PER_RAD,
            Self::Rad => 1.0,
        }
    }

    /// The unit's symbol in axis labels.
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Arcsec => "arcsec",
            Self::Rad => "rad",
        }
    }
}

/// How the run figures are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FigureOptions {
    /// Unit of the LTE axes and of the spectrum amplitude.
    pub angle_unit: AngleUnit,
    /// Amplitude axis of the spectrum. Log by default: mesh harmonics are
    /// orders of magnitude below the shaft-rate peaks and vanish on a linear
    /// axis.
    pub spectrum_scale: Scale,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            angle_unit: AngleUnit::Arcsec,
            spectrum_scale: Scale::Log,
        }
    }
}

/// The mesh figure is three panels high.
const MESH_SIZE: (u32, u32) = (1000, 900);
/// The lowest amplitude a log spectrum shows, relative to its highest: 120 dB
/// keeps the third mesh harmonics of the paper drive in view without drawing
/// the numerical noise floor.
const LOG_SPECTRUM_DEPTH: f64 = 1e-6;
/// How far the spectrum reaches beyond the highest characteristic frequency.
const SPECTRUM_MARGIN: f64 = 1.1;
const SETTLING_GREY: RGBColor = RGBColor(150, 150, 150);
const WINDOW_TINT: RGBAColor = RGBAColor(31, 119, 180, 0.08);

/// Writes `dir/lte.png`, `dir/spectrum.png` and `dir/mesh.png` drawn as
/// `options` say.
pub fn write_run_figures(
    dir: &Path,
    p: &DriveParams,
    samples: &[Sample],
    metrics: &Metrics,
    options: &FigureOptions,
) -> Result<(), String> {
    let spectrum = spectrum_figure(samples, metrics, p.output_rate, options)?;
    for (name, figure) in [
        ("lte.png", lte_figure(samples, metrics, options.angle_unit)),
        ("spectrum.png", spectrum),
        ("mesh.png", mesh_figure(samples, metrics)),
    ] {
        write_figure(&dir.join(name), &figure, "--out")?;
    }
    Ok(())
}

/// The analysis window as a shaded band, with or without a legend entry.
fn window_band(metrics: &Metrics, labelled: bool) -> Band {
    let [start, end] = metrics.window_s;
    Band {
        range: start..end,
        label: if labelled {
            format!("analysis window {start}-{end} s")
        } else {
            String::new()
        },
        color: WINDOW_TINT,
    }
}

/// `value` of each sample against time.
fn against_time(samples: &[Sample], value: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    samples.iter().map(|s| (s.t_s, value(s))).collect()
}

/// LTE against time: the settling part grey, the analysed part in colour over
/// the shaded window, p-p and RMS in the title.
pub fn lte_figure(samples: &[Sample], metrics: &Metrics, unit: AngleUnit) -> Figure {
    let k = unit.per_rad();
    let start = samples.partition_point(|s| s.t_s < metrics.window_s[0]);
    // The grey part runs into the first analysed sample so the curve is unbroken.
    let settling = &samples[..(start + 1).min(samples.len())];
    let mut curves = Vec::new();
    if start > 0 {
        curves.push(
            Curve::new(
                Series {
                    label: "settling (not analysed)".into(),
                    points: against_time(settling, |s| s.lte_rad * k),
                },
                0,
            )
            .colored(SETTLING_GREY.to_rgba()),
        );
    }
    curves.push(Curve::new(
        Series {
            label: "LTE".into(),
            points: against_time(&samples[start..], |s| s.lte_rad * k),
        },
        0,
    ));
    let u = unit.symbol();
    Figure {
        title: format!(
            "LTE theta5 - theta0/i: p-p {} {u}, RMS {} {u} over {}-{} s",
            significant(metrics.lte_pp_rad * k),
            significant(metrics.lte_rms_rad * k),
            metrics.window_s[0],
            metrics.window_s[1]
        ),
        size: SIZE,
        panels: vec![Panel {
            x_label: "time t (s)".into(),
            y_label: format!("LTE ({u})"),
            curves,
            bands: vec![window_band(metrics, true)],
            ..Panel::default()
        }],
    }
}

/// Four significant digits, scientific for very small or large values.
fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if !(1e-2..1e5).contains(&v.abs()) {
        return format!("{v:.3e}");
    }
    let decimals = (3.0 - v.abs().log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// A characteristic frequency marked on the spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Its name in `summary.json` (f_in, 2f_mesh1, ...).
    pub name: String,
    /// Frequency (Hz).
    pub frequency_hz: f64,
}

/// The characteristic `frequencies` worth marking on a spectrum plotted up to
/// `f_max_hz` with bin spacing `resolution_hz`, lowest first: those within
/// the range and at least two bins above zero (below that the window cannot
/// resolve them: the metrics list them in `unresolved_frequencies`).
pub fn markers(
    frequencies: &BTreeMap<String, f64>,
    f_max_hz: f64,
    resolution_hz: f64,
) -> Vec<Marker> {
    let mut out: Vec<Marker> = frequencies
        .iter()
        .filter(|(_, f)| f.is_finite() && **f >= 2.0 * resolution_hz && **f <= f_max_hz)
        .map(|(name, f)| Marker {
            name: name.clone(),
            frequency_hz: *f,
        })
        .collect();
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    out
}

/// The upper end of the plotted spectrum: a little above the highest
/// characteristic frequency (the third harmonic of the faster mesh), or the
/// Nyquist frequency if that is lower or there is no positive frequency (a
/// drive at rest).
pub fn spectrum_limit_hz(frequencies: &BTreeMap<String, f64>, nyquist_hz: f64) -> f64 {
    let highest = frequencies
        .values()
        .copied()
        .filter(|f| f.is_finite() && *f > 0.0)
        .fold(0.0, f64::max);
    if highest > 0.0 {
        (SPECTRUM_MARGIN * highest).min(nyquist_hz)
    } else {
        nyquist_hz
    }
}

/// The plotted part of an amplitude spectrum: the bins above DC up to the
/// plot's upper end.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumPoints {
    /// (frequency (Hz), amplitude in the signal's unit), lowest first.
    pub points: Vec<(f64, f64)>,
    /// Bin spacing (Hz).
    pub resolution_hz: f64,
}

/// The single-sided amplitude spectrum of `values` (uniform at `rate_hz`) up
/// to `f_max_hz`. The DC bin is left out: the spectrum is detrended, it
/// carries nothing.
pub fn spectrum_points(
    values: &[f64],
    rate_hz: f64,
    f_max_hz: f64,
) -> Result<SpectrumPoints, SignalError> {
    let spectrum = amplitude_spectrum(values, rate_hz)?;
    let points = spectrum
        .frequencies_hz
        .iter()
        .copied()
        .zip(spectrum.amplitudes.iter().copied())
        .skip(1)
        .take_while(|(f, _)| *f <= f_max_hz)
        .collect();
    Ok(SpectrumPoints {
        points,
        resolution_hz: spectrum.resolution_hz,
    })
}

/// A spectrum panel: `curves` from 0 to `f_max_hz` on a `scale` amplitude
/// axis (a log axis reaches [`LOG_SPECTRUM_DEPTH`] below the highest peak of
/// all curves), with [`markers`] at the `frequencies` that bins of
/// `resolution_hz` resolve.
pub fn spectrum_panel(
    curves: Vec<Curve>,
    y_label: String,
    scale: Scale,
    f_max_hz: f64,
    frequencies: &BTreeMap<String, f64>,
    resolution_hz: f64,
) -> Panel {
    let amplitudes = || {
        curves
            .iter()
            .flat_map(|c| c.series.points.iter().map(|p| p.1))
    };
    let peak = amplitudes().fold(0.0, f64::max);
    let y_range = match scale {
        _ if peak <= 0.0 => None,
        Scale::Log => {
            let floor = amplitudes()
                .filter(|a| *a > 0.0)
                .fold(f64::INFINITY, f64::min)
                .max(peak * LOG_SPECTRUM_DEPTH);
            Some(floor / 1.5..peak * 1.5)
        }
        Scale::Linear => Some(0.0..peak * 1.05),
    };
    let lines = markers(frequencies, f_max_hz, resolution_hz)
        .into_iter()
        .map(|m| VerticalLine {
            x: m.frequency_hz,
            label: m.name,
        })
        .collect();
    Panel {
        x_label: "frequency (Hz)".into(),
        y_label,
        y_scale: scale,
        x_range: Some(0.0..f_max_hz),
        y_range,
        curves,
        lines,
        ..Panel::default()
    }
}

/// Single-sided amplitude spectrum of the LTE over the analysis window, up to
/// [`spectrum_limit_hz`], with [`markers`] at the characteristic frequencies.
pub fn spectrum_figure(
    samples: &[Sample],
    metrics: &Metrics,
    rate_hz: f64,
    options: &FigureOptions,
) -> Result<Figure, String> {
    let unit = options.angle_unit;
    let [start, end] = metrics.window_s;
    let lte: Vec<f64> = window(samples, start, end)
        .iter()
        .map(|s| s.lte_rad * unit.per_rad())
        .collect();
    let f_max = spectrum_limit_hz(&metrics.characteristic_frequencies_hz, rate_hz / 2.0);
    let spectrum = spectrum_points(&lte, rate_hz, f_max)
        .map_err(|e| format!("spectrum.png: the LTE spectrum: {e}"))?;
    let curve = Curve::new(
        Series {
            label: String::new(),
            points: spectrum.points,
        },
        0,
    );
    Ok(Figure {
        title: format!(
            "LTE amplitude spectrum over {start}-{end} s (Hann window, resolution {} Hz)",
            significant(spectrum.resolution_hz)
        ),
        size: SIZE,
        panels: vec![spectrum_panel(
            vec![curve],
            format!("LTE amplitude ({})", unit.symbol()),
            options.spectrum_scale,
            f_max,
            &metrics.characteristic_frequencies_hz,
            spectrum.resolution_hz,
        )],
    })
}

/// Pair 1 and pair 2 curves of one quantity.
fn pair_curves(samples: &[Sample], values: [fn(&Sample) -> f64; 2]) -> Vec<Curve> {
    ["pair 1 (gears 1-2)", "pair 2 (gears 3-4)"]
        .into_iter()
        .zip(values)
        .enumerate()
        .map(|(i, (label, value))| {
            Curve::new(
                Series {
                    label: label.into(),
                    points: against_time(samples, value),
                },
                i,
            )
        })
        .collect()
}

/// Mesh force, mesh stiffness and contact state of both pairs, stacked on one
/// time axis. In the contact panel pair 1 is drawn wide and pale under pair 2,
/// so both stay visible where they agree.
pub fn mesh_figure(samples: &[Sample], metrics: &Metrics) -> Figure {
    let time = |x_label: &str, y_label: &str, curves, labelled| Panel {
        x_label: x_label.into(),
        y_label: y_label.into(),
        curves,
        bands: vec![window_band(metrics, labelled)],
        ..Panel::default()
    };
    let forces = pair_curves(samples, [|s| s.f1_n, |s| s.f2_n]);
    let stiffness = pair_curves(samples, [|s| s.k1_n_per_m / 1e6, |s| s.k2_n_per_m / 1e6]);
    let mut contact = pair_curves(
        samples,
        [|s| f64::from(s.contact1), |s| f64::from(s.contact2)],
    );
    contact = contact.into_iter().map(Curve::steps).collect();
    contact[0] = contact[0]
        .clone()
        .width(5)
        .colored(pale(contact[0].color, 0.6));
    // Tooth pairs on both flanks at once are state 2 (`Branch::contact`).
    let mut contact_panel = time("time t (s)", "contact state", contact, false);
    contact_panel.y_range = Some(-1.4..2.4);
    contact_panel.y_ticks = vec![
        (-1.0, "back -1".into()),
        (0.0, "open 0".into()),
        (1.0, "drive 1".into()),
        (2.0, "both 2".into()),
    ];
    Figure {
        title: "Mesh force, mesh stiffness and contact state of both pairs".into(),
        size: MESH_SIZE,
        panels: vec![
            time("", "mesh force (N)", forces, true),
            time("", "mesh stiffness (N/um)", stiffness, false),
            contact_panel,
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spurdyn_model::params::CharacteristicFrequencies;

    fn paper_frequencies() -> BTreeMap<String, f64> {
        let p = crate::run::resolve("paper-baseline", &[], None).expect("the preset resolves");
        p.characteristic_frequencies_hz
            .named()
            .into_iter()
            .collect()
    }

    fn names(m: &[Marker]) -> Vec<&str> {
        m.iter().map(|m| m.name.as_str()).collect()
    }

    #[test]
    fn the_paper_geometry_gives_the_expected_frequencies() {
        let f = paper_frequencies();
        let close = |name: &str, hz: f64| {
            assert!(
                (f[name] - hz).abs() < 1e-12,
                "{name}: {} Hz, expected {hz}",
                f[name]
            );
        };
        close("f_in", 1.0);
        close("f_mid", 18.0 / 90.0);
        close("2f_mid", 0.4);
        close("f_out", 0.2 * 18.0 / 360.0);
        close("f_mesh1", 18.0);
        close("2f_mesh1", 36.0);
        close("3f_mesh1", 54.0);
        close("f_mesh2", 3.6);
        close("2f_mesh2", 7.2);
        close("3f_mesh2", 10.8);
        assert_eq!(f.len(), 10);
    }

    #[test]
    fn markers_land_on_the_characteristic_frequencies() {
        let f = paper_frequencies();
        // A 9 s window at 1 kHz: 0.111 Hz bins, so f_out (0.01 Hz) and f_mid
        // (0.2 Hz, under two bins) are left out; everything up to 3 f_mesh1 is in.
        let f_max = spectrum_limit_hz(&f, 500.0);
        assert!((f_max - 1.1 * 54.0).abs() < 1e-9);
        let m = markers(&f, f_max, 1.0 / 9.0);
        assert_eq!(
            names(&m),
            [
                "2f_mid", "f_in", "f_mesh2", "2f_mesh2", "3f_mesh2", "f_mesh1", "2f_mesh1",
                "3f_mesh1"
            ]
        );
        for marker in &m {
            assert_eq!(marker.frequency_hz, f[&marker.name]);
        }
    }

    #[test]
    fn markers_outside_the_range_or_under_two_bins_are_left_out() {
        let f = paper_frequencies();
        // A 1 s window (1 Hz bins) plotted to 20 Hz.
        let m = markers(&f, 20.0, 1.0);
        assert_eq!(names(&m), ["f_mesh2", "2f_mesh2", "3f_mesh2", "f_mesh1"]);
        // f_mesh2 = 3.6 Hz is kept with bins up to 1.8 Hz wide, not wider.
        assert_eq!(names(&markers(&f, 20.0, 1.79))[0], "f_mesh2");
        assert_eq!(names(&markers(&f, 20.0, 1.81))[0], "2f_mesh2");
        assert!(markers(&f, 20.0, 10.0).is_empty());
    }

    #[test]
    fn the_spectrum_stops_at_nyquist_or_above_the_highest_frequency() {
        let f: BTreeMap<String, f64> = CharacteristicFrequencies::new(2.0, [18, 90, 18, 360])
            .named()
            .into_iter()
            .collect();
        assert!((spectrum_limit_hz(&f, 500.0) - 1.1 * 108.0).abs() < 1e-9);
        assert_eq!(spectrum_limit_hz(&f, 50.0), 50.0);
        let at_rest: BTreeMap<String, f64> = CharacteristicFrequencies::new(0.0, [18, 90, 18, 360])
            .named()
            .into_iter()
            .collect();
        assert_eq!(spectrum_limit_hz(&at_rest, 500.0), 500.0);
    }

    #[test]
    fn the_options_draw_rad_and_a_linear_spectrum() {
        let p = crate::run::resolve("paper-baseline", &[], Some(1.5)).expect("the preset resolves");
        let run = crate::run::execute(&p, crate::run::Mode::Static, &|_| {}).expect("static TE");
        let dir =
            std::env::temp_dir().join(format!("spurdyn-figures-options-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let options = FigureOptions {
            angle_unit: AngleUnit::Rad,
            spectrum_scale: Scale::Linear,
        };
        write_run_figures(&dir, &p, &run.samples, &run.metrics, &options).unwrap();
        for name in ["lte.png", "spectrum.png", "mesh.png"] {
            let bytes = std::fs::read(dir.join(name)).unwrap();
            assert_eq!(&bytes[..4], b"\x89PNG", "{name}");
        }
        let lte = lte_figure(&run.samples, &run.metrics, AngleUnit::Rad);
        assert!(
            lte.title.contains("rad") && !lte.title.contains("arcsec"),
            "{}",
            lte.title
        );
        assert_eq!(lte.panels[0].y_label, "LTE (rad)");
        let spectrum =
            spectrum_figure(&run.samples, &run.metrics, p.output_rate, &options).unwrap();
        assert_eq!(spectrum.panels[0].y_scale, Scale::Linear);
        assert_eq!(
            spectrum.panels[0].y_range.as_ref().map(|r| r.start),
            Some(0.0)
        );
    }

    #[test]
    fn titles_show_four_significant_digits() {
        assert_eq!(significant(202.7437), "202.7");
        assert_eq!(significant(49.6519), "49.65");
        assert_eq!(significant(0.111_098), "0.1111");
        assert_eq!(significant(9.8293e-4), "9.829e-4");
    }

    #[test]
    fn angle_units_convert_from_rad() {
        assert_eq!(AngleUnit::default(), AngleUnit::Arcsec);
        assert!((AngleUnit::Arcsec.per_rad() - 206_264.806).abs() < 1e-3);
        assert_eq!(AngleUnit::Rad.per_rad(), 1.0);
        assert_eq!(FigureOptions::default().spectrum_scale, Scale::Log);
    }
}
