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
use spurdyn_model::metrics::{ARCSEC_PER_RAD, Metrics};
use spurdyn_model::signal::{SignalError, amplitude_spectrum};
use spurdyn_model::{DriveParams, Sample};

use crate::plot::{
    Band, Curve, Decimator, Figure, Panel, SIZE, Scale, Series, VerticalLine, pale, write_figure,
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

/// Columns of time the curves of a run's figures are reduced to while the
/// run goes ([`Decimator`]: at most four points each): four times the widest
/// plot, so the drawn lines are the same as with every sample, and a run's
/// figures hold at most 16 000 points a curve however long it is.
const TRACE_COLUMNS: usize = 4000;

/// The time curves of a run's figures (LTE in rad before and from the
/// analysis window; force, stiffness and contact state of both pairs),
/// gathered sample by sample and bounded by [`TRACE_COLUMNS`].
#[derive(Debug, Clone)]
pub struct Traces {
    window_start: f64,
    /// The LTE before the window, and the window's first sample so the
    /// curve is unbroken.
    settling: Decimator,
    /// The LTE from the window's start.
    lte: Decimator,
    /// f1, f2, k1, k2, contact1, contact2.
    mesh: [Decimator; 6],
}

impl Traces {
    /// The traces of a run of `p` (from 0 to `p.t_end`, analysed from
    /// `p.settle`).
    pub fn new(p: &DriveParams) -> Self {
        let whole = Decimator::new(&(0.0..p.t_end), TRACE_COLUMNS);
        Self {
            window_start: p.settle,
            settling: Decimator::new(&(0.0..p.settle), TRACE_COLUMNS),
            lte: whole.clone(),
            mesh: std::array::from_fn(|_| whole.clone()),
        }
    }

    /// Takes the next sample.
    pub fn push(&mut self, s: &Sample) {
        let lte = (s.t_s, s.lte_rad);
        if s.t_s < self.window_start {
            self.settling.push(lte);
        } else {
            if self.lte.pushed() == 0 {
                self.settling.push(lte);
            }
            self.lte.push(lte);
        }
        let values = [
            s.f1_n,
            s.f2_n,
            s.k1_n_per_m / 1e6,
            s.k2_n_per_m / 1e6,
            f64::from(s.contact1),
            f64::from(s.contact2),
        ];
        for (trace, v) in self.mesh.iter_mut().zip(values) {
            trace.push((s.t_s, v));
        }
    }
}

/// Writes `dir/lte.png`, `dir/spectrum.png` and `dir/mesh.png` drawn as
/// `options` say, from a run's `traces` and its window's LTE (rad).
pub fn write_run_figures(
    dir: &Path,
    p: &DriveParams,
    traces: &Traces,
    window_lte: &[f64],
    metrics: &Metrics,
    options: &FigureOptions,
) -> Result<(), String> {
    let spectrum = spectrum_figure(window_lte, metrics, p.output_rate, options)?;
    for (name, figure) in [
        ("lte.png", lte_figure(traces, metrics, options.angle_unit)),
        ("spectrum.png", spectrum),
        ("mesh.png", mesh_figure(traces, metrics)),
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

/// The points of `trace` with their values times `k`.
fn scaled(trace: &Decimator, k: f64) -> Vec<(f64, f64)> {
    trace
        .points()
        .into_iter()
        .map(|(t, v)| (t, v * k))
        .collect()
}

/// LTE against time: the settling part grey, the analysed part in colour over
/// the shaded window, p-p and RMS in the title.
pub fn lte_figure(traces: &Traces, metrics: &Metrics, unit: AngleUnit) -> Figure {
    let k = unit.per_rad();
    let mut curves = Vec::new();
    // Only a window's first sample in the grey part: nothing settled.
    if traces.settling.pushed() > u64::from(traces.lte.pushed() > 0) {
        curves.push(
            Curve::new(
                Series {
                    label: "settling (not analysed)".into(),
                    points: scaled(&traces.settling, k),
                },
                0,
            )
            .colored(SETTLING_GREY.to_rgba()),
        );
    }
    curves.push(Curve::new(
        Series {
            label: "LTE".into(),
            points: scaled(&traces.lte, k),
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
    window_lte: &[f64],
    metrics: &Metrics,
    rate_hz: f64,
    options: &FigureOptions,
) -> Result<Figure, String> {
    let unit = options.angle_unit;
    let [start, end] = metrics.window_s;
    let lte: Vec<f64> = window_lte.iter().map(|v| v * unit.per_rad()).collect();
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
fn pair_curves(traces: &[Decimator]) -> Vec<Curve> {
    ["pair 1 (gears 1-2)", "pair 2 (gears 3-4)"]
        .into_iter()
        .zip(traces)
        .enumerate()
        .map(|(i, (label, trace))| {
            Curve::new(
                Series {
                    label: label.into(),
                    points: trace.points(),
                },
                i,
            )
        })
        .collect()
}

/// Mesh force, mesh stiffness and contact state of both pairs, stacked on one
/// time axis. In the contact panel pair 1 is drawn wide and pale under pair 2,
/// so both stay visible where they agree.
pub fn mesh_figure(traces: &Traces, metrics: &Metrics) -> Figure {
    let time = |x_label: &str, y_label: &str, curves, labelled| Panel {
        x_label: x_label.into(),
        y_label: y_label.into(),
        curves,
        bands: vec![window_band(metrics, labelled)],
        ..Panel::default()
    };
    let forces = pair_curves(&traces.mesh[0..2]);
    let stiffness = pair_curves(&traces.mesh[2..4]);
    let mut contact = pair_curves(&traces.mesh[4..6]);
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
        let dir =
            std::env::temp_dir().join(format!("spurdyn-figures-options-{}", std::process::id()));
        let options = FigureOptions {
            angle_unit: AngleUnit::Rad,
            spectrum_scale: Scale::Linear,
        };
        let output = crate::run::Output {
            dir: &dir,
            scenario: "paper-baseline",
            figures: options,
            write: crate::run::Write::All,
        };
        let mode = crate::run::Mode::Static;
        let run = crate::run::execute(&p, mode, Some(&output), &|_| {}).expect("static TE");
        for name in ["lte.png", "spectrum.png", "mesh.png"] {
            let bytes = std::fs::read(dir.join(name)).unwrap();
            assert_eq!(&bytes[..4], b"\x89PNG", "{name}");
        }
        let mut traces = Traces::new(&p);
        let mut lte = Vec::new();
        crate::run::produce(&p, mode, &|_| {}, &mut |s| {
            traces.push(s);
            if s.t_s >= p.settle {
                lte.push(s.lte_rad);
            }
            Ok(())
        })
        .expect("static TE");
        let spectrum = spectrum_figure(&lte, &run.metrics, p.output_rate, &options).unwrap();
        let lte = lte_figure(&traces, &run.metrics, AngleUnit::Rad);
        assert!(
            lte.title.contains("rad") && !lte.title.contains("arcsec"),
            "{}",
            lte.title
        );
        assert_eq!(lte.panels[0].y_label, "LTE (rad)");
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

    #[test]
    fn traces_of_a_long_run_are_bounded_and_keep_every_extreme() {
        // 1000 s at 1 kHz: 10^6 samples, one LTE spike and one separation
        // of pair 1 a single sample long, both of which must be drawn.
        let p =
            crate::run::resolve("paper-baseline", &[], Some(1000.0)).expect("the preset resolves");
        let mut traces = Traces::new(&p);
        let n = 1_000_000;
        for k in 0..=n {
            let t = k as f64 / 1000.0;
            traces.push(&Sample {
                t_s: t,
                theta0_rad: t,
                theta5_rad: 0.0,
                omega0_rad_s: 0.0,
                omega5_rad_s: 0.0,
                lte_rad: if k == 654_321 {
                    1.0
                } else {
                    (t * 7.0).sin() * 1e-4
                },
                te1_m: 0.0,
                te2_m: 0.0,
                f1_n: t,
                f2_n: -t,
                k1_n_per_m: 2e8,
                k2_n_per_m: 3e8,
                e1_m: 0.0,
                e2_m: 0.0,
                contact1: if k == 123_457 { 0 } else { 1 },
                contact2: 1,
                m0_nm: 0.0,
                m5_nm: 0.0,
                binding1_n: 0.0,
                binding2_n: 0.0,
                interference1_m: 0.0,
                interference2_m: 0.0,
                counted: None,
            });
        }
        let lte = traces.lte.points();
        let settling = traces.settling.points();
        let mesh: Vec<Vec<(f64, f64)>> = traces.mesh.iter().map(Decimator::points).collect();
        for points in mesh.iter().chain([&lte, &settling]) {
            assert!(points.len() <= 4 * TRACE_COLUMNS, "{}", points.len());
        }
        assert_eq!(traces.lte.pushed(), 999_001);
        assert!(lte.contains(&(654.321, 1.0)));
        assert_eq!(lte.first().map(|p| p.0), Some(1.0));
        assert_eq!(lte.last().map(|p| p.0), Some(1000.0));
        // The grey part ends on the window's first sample.
        assert_eq!(settling.last(), lte.first());
        assert!(settling.iter().rev().skip(1).all(|p| p.0 < 1.0));
        assert!(mesh[4].contains(&(123.457, 0.0)));
        assert_eq!(mesh[0].last(), Some(&(1000.0, 1000.0)));
        assert_eq!(mesh[2][0], (0.0, 200.0));
    }
}
