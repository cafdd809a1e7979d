//! Metrics of a run over its analysis window: LTE peak-to-peak, RMS, mean and
//! number of fluctuations, the LTE's amplitudes at the drive's characteristic
//! frequencies, the largest mesh forces and how the meshes spent the window
//! (drive flank, separated, back flank). docs/model.md, "What a run's numbers
//! mean", defines each.

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use serde::Serialize;

use crate::params::{CharacteristicFrequencies, DriveParams};
use crate::signal::{
    SignalError, peak_prominences, peak_to_peak, rms, tone_amplitudes, unresolved,
};
use crate::simulation::{CountedChanges, Sample};

/// Arcseconds per radian.
pub const ARCSEC_PER_RAD: f64 = 180.0 * 3600.0 / std::f64::consts::PI;

/// Prominence an LTE peak must exceed to count in
/// [`Metrics::lte_fluctuations`] (arcsec).
pub const FLUCTUATION_PROMINENCE_ARCSEC: f64 = 2.0;

/// The metrics of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// LTE peak-to-peak over the window (rad).
    pub lte_pp_rad: f64,
    /// The same in arcseconds.
    pub lte_pp_arcsec: f64,
    /// LTE RMS about its mean over the window (rad).
    pub lte_rms_rad: f64,
    /// LTE mean over the window's samples (rad).
    pub lte_mean_rad: f64,
    /// Number of local maxima of the LTE over the window whose topographic
    /// prominence ([`peak_prominences`]) exceeds
    /// [`Metrics::fluctuation_prominence_arcsec`].
    pub lte_fluctuations: u64,
    /// The prominence threshold of [`Metrics::lte_fluctuations`] (arcsec).
    pub fluctuation_prominence_arcsec: f64,
    /// Analysis window [start, end] (s).
    pub window_s: [f64; 2],
    /// Output-shaft revolutions in the window: the motor angle's change over
    /// it divided by 2 pi and the total ratio.
    pub window_output_revolutions: f64,
    /// Characteristic frequencies at the window's mean input speed (Hz), by name.
    pub characteristic_frequencies_hz: BTreeMap<String, f64>,
    /// LTE amplitude at every characteristic frequency, in the order of
    /// [`CharacteristicFrequencies::named`], evaluated exactly at the
    /// frequency ([`tone_amplitudes`]); see `unresolved_frequencies`.
    pub peaks: Vec<PeakRad>,
    /// Names of the characteristic frequencies the window does not separate
    /// ([`unresolved`]: within 2 bins of 0 Hz, of Nyquist or of another
    /// named frequency); their amplitudes mix.
    pub unresolved_frequencies: Vec<String>,
    /// Frequency resolution of the window's spectrum (Hz).
    pub spectrum_resolution_hz: f64,
    /// Largest |mesh force| of each pair over the window (N).
    pub max_abs_mesh_force_n: [f64; 2],
    /// Fraction of the window's samples with pair 1 on its drive flank.
    pub pair1_drive_flank: f64,
    /// Fraction with pair 1 separated (in the backlash).
    pub pair1_separated: f64,
    /// Fraction with pair 1 on its back flank.
    pub pair1_back_flank: f64,
    /// Fraction with pair 1's tooth pairs pressing on both flanks at once
    /// (errors beyond the backlash jam the mesh).
    pub pair1_both_flanks: f64,
    /// Changes of pair 1's contact state per second of window, a new state
    /// counted once it has lasted 20 us (the integrator's settled count,
    /// docs/model.md); for a static TE, which has no integrator, the
    /// changes between samples.
    pub pair1_contact_changes_per_s: f64,
    /// Every change of pair 1's contact state the integrator located, per
    /// second (bounces of microseconds included); static: between samples.
    pub pair1_raw_contact_changes_per_s: f64,
    /// Changes between consecutive output samples, per second (a lower
    /// bound: changes between samples are missed).
    pub pair1_sampled_contact_changes_per_s: f64,
    /// Fraction of the window's samples with pair 2 on its drive flank.
    pub pair2_drive_flank: f64,
    /// Fraction with pair 2 separated.
    pub pair2_separated: f64,
    /// Fraction with pair 2 on its back flank.
    pub pair2_back_flank: f64,
    /// Fraction with pair 2 on both flanks.
    pub pair2_both_flanks: f64,
    /// Changes of pair 2's settled contact state per second of window.
    pub pair2_contact_changes_per_s: f64,
    /// Every located change of pair 2's contact state, per second.
    pub pair2_raw_contact_changes_per_s: f64,
    /// Changes of pair 2's state between output samples, per second.
    pub pair2_sampled_contact_changes_per_s: f64,
    /// Fraction of the window's samples with pair 1 binding: both sides
    /// carrying force at once, pressing against each other.
    pub pair1_binding_share: f64,
    /// Largest interference of pair 1's two contacts at a sample (m).
    pub pair1_max_interference_m: f64,
    /// Largest internal force `min(F, -F')` of pair 1 at a sample (N).
    pub pair1_max_binding_force_n: f64,
    /// Fraction with pair 2 binding.
    pub pair2_binding_share: f64,
    /// Largest interference of pair 2 (m).
    pub pair2_max_interference_m: f64,
    /// Largest internal force of pair 2 (N).
    pub pair2_max_binding_force_n: f64,
}

impl Metrics {
    /// The amplitude at the named characteristic frequency (rad), if named.
    pub fn peak(&self, name: &str) -> Option<f64> {
        self.peaks
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.amplitude_rad)
    }
}

/// A spectrum amplitude at a named frequency, in rad.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeakRad {
    /// Name (f_in, f_mesh1, 2f_mesh1, ...).
    pub name: String,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Amplitude of the LTE there (rad).
    pub amplitude_rad: f64,
}

/// The counts behind [`ContactShares`] of one pair, gathered sample by sample.
#[derive(Debug, Clone, Default)]
struct ContactCounts {
    /// Samples on the drive flank, separated, on the back flank, on both.
    states: [u64; 4],
    /// Sampled changes of the state between consecutive window samples.
    changes: u64,
    /// The state of the previous window sample.
    previous: Option<i8>,
}

impl ContactCounts {
    fn push(&mut self, contact: i8) {
        if let Some(i) = [1, 0, -1, 2].iter().position(|&c| c == contact) {
            self.states[i] += 1;
        }
        if self.previous.is_some_and(|p| p != contact) {
            self.changes += 1;
        }
        self.previous = Some(contact);
    }

    /// The shares over `n` samples lasting `duration` s (no changes per
    /// second for a zero duration).
    fn shares(&self, n: usize, duration: f64) -> ContactShares {
        let n = n as f64;
        let [drive, separated, back, both] = self.states.map(|c| c as f64 / n);
        ContactShares {
            drive_flank: drive,
            separated,
            back_flank: back,
            both_flanks: both,
            changes_per_s: if duration > 0.0 {
                self.changes as f64 / duration
            } else {
                0.0
            },
        }
    }
}

/// How one pair spent a window: fractions of its samples in each contact
/// state and sampled state changes per second.
struct ContactShares {
    drive_flank: f64,
    separated: f64,
    back_flank: f64,
    both_flanks: f64,
    changes_per_s: f64,
}

/// The metrics of a run gathered in one pass over its samples as they are
/// produced, so a run need not keep its time series: counts and extremes are
/// updated per sample, and only the window's LTE is kept (8 B a sample),
/// because its RMS, peak prominences and tone amplitudes need the whole record.
/// [`metrics`] over a slice is this accumulator fed with the slice.
#[derive(Debug, Clone)]
pub struct Accumulator<'a> {
    params: &'a DriveParams,
    window_s: [f64; 2],
    /// The window's LTE (rad), in time order.
    lte: Vec<f64>,
    /// (t, motor angle) of the window's first and last samples.
    first: Option<(f64, f64)>,
    last: Option<(f64, f64)>,
    max_abs_force: [f64; 2],
    contacts: [ContactCounts; 2],
    binding: [Binding; 2],
    /// (t, the integrator's counts) at the window's first and last samples.
    counted: [Option<(f64, CountedChanges)>; 2],
}

/// How one pair bound over a window, gathered sample by sample.
#[derive(Debug, Clone, Copy, Default)]
struct Binding {
    /// Samples with an internal force.
    samples: u64,
    /// Largest interference (m).
    interference: f64,
    /// Largest internal force (N).
    force: f64,
}

impl Binding {
    fn push(&mut self, force: f64, interference: f64) {
        self.samples += u64::from(force > 0.0);
        self.force = self.force.max(force);
        self.interference = self.interference.max(interference);
    }
}

impl<'a> Accumulator<'a> {
    /// An accumulator of the window `[start, end]` (s) of a run of `params`.
    pub fn new(params: &'a DriveParams, start: f64, end: f64) -> Self {
        Self {
            params,
            window_s: [start, end],
            lte: Vec::new(),
            first: None,
            last: None,
            max_abs_force: [0.0; 2],
            contacts: Default::default(),
            binding: Default::default(),
            counted: [None; 2],
        }
    }

    /// Takes the next sample (samples come in time order); those outside
    /// the window are passed over.
    pub fn push(&mut self, s: &Sample) {
        let [start, end] = self.window_s;
        if !(s.t_s >= start && s.t_s <= end) {
            return;
        }
        self.lte.push(s.lte_rad);
        self.first.get_or_insert((s.t_s, s.theta0_rad));
        self.last = Some((s.t_s, s.theta0_rad));
        for (max, f) in self.max_abs_force.iter_mut().zip([s.f1_n, s.f2_n]) {
            *max = max.max(f.abs());
        }
        self.contacts[0].push(s.contact1);
        self.contacts[1].push(s.contact2);
        self.binding[0].push(s.binding1_n, s.interference1_m);
        self.binding[1].push(s.binding2_n, s.interference2_m);
        if let Some(c) = s.counted {
            self.counted[0].get_or_insert((s.t_s, c));
            self.counted[1] = Some((s.t_s, c));
        }
    }

    /// Per pair, the integrator's (settled, raw) changes per second over the
    /// window, if the samples carried its counts.
    fn counted_rates(&self) -> Option<[(f64, f64); 2]> {
        let [(t0, first), (t1, last)] = [self.counted[0]?, self.counted[1]?];
        let per_s = |a: u64, b: u64| {
            if t1 > t0 {
                (b - a) as f64 / (t1 - t0)
            } else {
                0.0
            }
        };
        Some([0, 1].map(|m| {
            (
                per_s(first.settled[m], last.settled[m]),
                per_s(first.raw[m], last.raw[m]),
            )
        }))
    }

    /// The window's LTE so far (rad), e.g. for its spectrum.
    pub fn window_lte(&self) -> &[f64] {
        &self.lte
    }

    /// The metrics of the samples taken, uniform at `rate` Hz.
    pub fn metrics(&self, rate: f64) -> Result<Metrics, SignalError> {
        let lte = &self.lte;
        let params = self.params;
        let [start, end] = self.window_s;
        let pp = peak_to_peak(lte)?;
        let threshold_rad = FLUCTUATION_PROMINENCE_ARCSEC / ARCSEC_PER_RAD;
        let fluctuations = peak_prominences(lte)?
            .into_iter()
            .filter(|p| *p > threshold_rad)
            .count();
        let at = |end: Option<(f64, f64)>| end.unwrap_or((0.0, 0.0));
        let ((t_first, theta_first), (t_last, theta_last)) = (at(self.first), at(self.last));
        let span = theta_last - theta_first;
        let duration = t_last - t_first;
        let f_in = if duration > 0.0 {
            span / duration / TAU
        } else {
            0.0
        };
        let g = &params.geometry.pairs;
        let frequencies = CharacteristicFrequencies::new(
            f_in,
            [
                g[0].pinion.teeth,
                g[0].wheel.teeth,
                g[1].pinion.teeth,
                g[1].wheel.teeth,
            ],
        );
        let named = frequencies.named();
        let named_hz: Vec<f64> = named.iter().map(|(_, f)| *f).collect();
        let amplitudes = tone_amplitudes(lte, rate, &named_hz)?;
        let mixed = unresolved(&named_hz, lte.len(), rate);
        let [pair1, pair2] = [0, 1].map(|i| self.contacts[i].shares(lte.len(), duration));
        let [(settled1, raw1), (settled2, raw2)] = self.counted_rates().unwrap_or([
            (pair1.changes_per_s, pair1.changes_per_s),
            (pair2.changes_per_s, pair2.changes_per_s),
        ]);
        Ok(Metrics {
            lte_pp_rad: pp,
            lte_pp_arcsec: pp * ARCSEC_PER_RAD,
            lte_rms_rad: rms(lte)?,
            lte_mean_rad: lte.iter().sum::<f64>() / lte.len() as f64,
            lte_fluctuations: fluctuations as u64,
            fluctuation_prominence_arcsec: FLUCTUATION_PROMINENCE_ARCSEC,
            window_s: [start, end],
            window_output_revolutions: span / (TAU * params.ratios[2]),
            characteristic_frequencies_hz: named.iter().cloned().collect(),
            unresolved_frequencies: named
                .iter()
                .zip(&mixed)
                .filter(|(_, m)| **m)
                .map(|((name, _), _)| name.clone())
                .collect(),
            peaks: named
                .into_iter()
                .zip(amplitudes)
                .map(|((name, frequency_hz), amplitude_rad)| PeakRad {
                    name,
                    frequency_hz,
                    amplitude_rad,
                })
                .collect(),
            // The bin spacing of the window's FFT spectrum (amplitude_spectrum).
            spectrum_resolution_hz: rate / lte.len() as f64,
            max_abs_mesh_force_n: self.max_abs_force,
            pair1_drive_flank: pair1.drive_flank,
            pair1_separated: pair1.separated,
            pair1_back_flank: pair1.back_flank,
            pair1_both_flanks: pair1.both_flanks,
            pair1_contact_changes_per_s: settled1,
            pair1_raw_contact_changes_per_s: raw1,
            pair1_sampled_contact_changes_per_s: pair1.changes_per_s,
            pair2_drive_flank: pair2.drive_flank,
            pair2_separated: pair2.separated,
            pair2_back_flank: pair2.back_flank,
            pair2_both_flanks: pair2.both_flanks,
            pair2_contact_changes_per_s: settled2,
            pair2_raw_contact_changes_per_s: raw2,
            pair2_sampled_contact_changes_per_s: pair2.changes_per_s,
            pair1_binding_share: self.binding[0].samples as f64 / lte.len() as f64,
            pair1_max_interference_m: self.binding[0].interference,
            pair1_max_binding_force_n: self.binding[0].force,
            pair2_binding_share: self.binding[1].samples as f64 / lte.len() as f64,
            pair2_max_interference_m: self.binding[1].interference,
            pair2_max_binding_force_n: self.binding[1].force,
        })
    }
}

/// Metrics of `samples` (in time order, uniform at `rate` Hz) over
/// `[start, end]`: an [`Accumulator`] fed with them.
pub fn metrics(
    params: &DriveParams,
    samples: &[Sample],
    start: f64,
    end: f64,
    rate: f64,
) -> Result<Metrics, SignalError> {
    let mut accumulator = Accumulator::new(params, start, end);
    for s in samples {
        accumulator.push(s);
    }
    accumulator.metrics(rate)
}

#[cfg(test)]
mod tests {
    use super::*;
    use spurdyn_scenario::Scenario;
    use std::f64::consts::PI;

    fn paper() -> DriveParams {
        DriveParams::new(
            Scenario::preset("paper-baseline")
                .and_then(|s| s.resolve())
                .unwrap(),
        )
    }

    /// Samples at 1 kHz for t = 0 ..= t_end, the motor turning at 1 rev/s
    /// (the preset's speed), with the given LTE and contact states.
    fn samples(
        t_end: f64,
        lte: impl Fn(f64) -> f64,
        contacts: impl Fn(usize) -> (i8, i8),
    ) -> Vec<Sample> {
        let n = (t_end * 1000.0).round() as usize;
        (0..=n)
            .map(|k| {
                let t = k as f64 / 1000.0;
                let (contact1, contact2) = contacts(k);
                Sample {
                    t_s: t,
                    theta0_rad: TAU * t,
                    theta5_rad: 0.0,
                    omega0_rad_s: TAU,
                    omega5_rad_s: 0.0,
                    lte_rad: lte(t),
                    te1_m: 0.0,
                    te2_m: 0.0,
                    f1_n: 0.0,
                    f2_n: 0.0,
                    k1_n_per_m: 0.0,
                    k2_n_per_m: 0.0,
                    e1_m: 0.0,
                    e2_m: 0.0,
                    contact1,
                    contact2,
                    m0_nm: 0.0,
                    m5_nm: 0.0,
                    // A binding pair (both flanks) presses with 1 N per
                    // millisecond of the run, over 1 nm per millisecond.
                    binding1_n: if contact1 == 2 { k as f64 } else { 0.0 },
                    binding2_n: if contact2 == 2 { k as f64 } else { 0.0 },
                    interference1_m: if contact1 == 2 { k as f64 * 1e-9 } else { 0.0 },
                    interference2_m: if contact2 == 2 { k as f64 * 1e-9 } else { 0.0 },
                    counted: None,
                }
            })
            .collect()
    }

    /// Total ratio from the tooth counts, independently of `params.ratios`.
    fn total_ratio(p: &DriveParams) -> f64 {
        let g = &p.geometry.pairs;
        f64::from(g[0].wheel.teeth) / f64::from(g[0].pinion.teeth) * f64::from(g[1].wheel.teeth)
            / f64::from(g[1].pinion.teeth)
    }

    #[test]
    fn mean_contacts_and_window_of_a_short_hand_made_record() {
        let p = paper();
        // 11 samples, t = 0 ..= 10 ms; the LTE a ramp 1e-5 + 2e-6 k.
        let pattern1 = [1, 1, 0, 0, 0, -1, 1, 1, 2, 2, 1];
        let s = samples(
            0.01,
            |t| 1e-5 + 2e-6 * (t * 1000.0).round(),
            |k| (pattern1[k], 1),
        );
        let m = metrics(&p, &s, 0.0, 0.01, 1000.0).unwrap();
        // Mean of 1e-5 + 2e-6 k over k = 0..=10: 1e-5 + 2e-6 * 5.
        assert!((m.lte_mean_rad - 2e-5).abs() < 1e-20, "{}", m.lte_mean_rad);
        // 5 drive, 3 separated, 1 back, 2 both of 11; changes 1-0, 0-(-1),
        // (-1)-1, 1-2, 2-1 in 10 ms.
        assert_eq!(
            [
                m.pair1_drive_flank,
                m.pair1_separated,
                m.pair1_back_flank,
                m.pair1_both_flanks
            ],
            [5.0 / 11.0, 3.0 / 11.0, 1.0 / 11.0, 2.0 / 11.0]
        );
        assert!((m.pair1_contact_changes_per_s - 500.0).abs() < 1e-9);
        // Without an integrator's counts (a static TE) every count is the
        // sampled one.
        assert_eq!(
            m.pair1_raw_contact_changes_per_s,
            m.pair1_contact_changes_per_s
        );
        assert_eq!(
            m.pair1_sampled_contact_changes_per_s,
            m.pair1_contact_changes_per_s
        );
        assert_eq!(
            [
                m.pair2_drive_flank,
                m.pair2_separated,
                m.pair2_back_flank,
                m.pair2_both_flanks
            ],
            [1.0, 0.0, 0.0, 0.0]
        );
        assert_eq!(m.pair2_contact_changes_per_s, 0.0);
        // Pair 1 binds at samples 8 and 9 (internal force k N, interference
        // k nm): 2 of 11, largest at sample 9; pair 2 never.
        assert_eq!(m.pair1_binding_share, 2.0 / 11.0);
        assert_eq!(m.pair1_max_binding_force_n, 9.0);
        assert_eq!(m.pair1_max_interference_m, 9.0 * 1e-9);
        assert_eq!(
            [
                m.pair2_binding_share,
                m.pair2_max_binding_force_n,
                m.pair2_max_interference_m
            ],
            [0.0; 3]
        );
        // A monotonic LTE has no maxima.
        assert_eq!(m.lte_fluctuations, 0);
        assert_eq!(m.fluctuation_prominence_arcsec, 2.0);
        // 10 ms at 1 rev/s through the ratio (100 for the paper's teeth).
        assert_eq!(total_ratio(&p), 100.0);
        assert!((m.window_output_revolutions - 0.01 / 100.0).abs() < 1e-15);
        // Every characteristic frequency is listed; an 11 ms record's two
        // bins are 182 Hz, above all of them: none is resolved.
        assert_eq!(m.peaks.len(), 10);
        assert_eq!(m.unresolved_frequencies.len(), 10);
    }

    /// With an integrator's cumulative counts on the samples, the changes
    /// per second are theirs over the window (its first to its last
    /// sample), the sampled count kept beside them.
    #[test]
    fn integrator_counts_give_the_window_rates() {
        let p = paper();
        let mut s = samples(
            0.02,
            |t| 1e-5 * (t * 300.0).sin(),
            |k| (1 - (k % 2) as i8, 1),
        );
        for (k, x) in s.iter_mut().enumerate() {
            // 7 raw and 3 settled changes of pair 1 a millisecond; pair 2 none.
            let k = k as u64;
            x.counted = Some(CountedChanges {
                raw: [7 * k + 100, 5],
                settled: [3 * k + 10, 5],
            });
        }
        let m = metrics(&p, &s, 0.005, 0.02, 1000.0).unwrap();
        assert!((m.pair1_raw_contact_changes_per_s - 7000.0).abs() < 1e-9);
        assert!((m.pair1_contact_changes_per_s - 3000.0).abs() < 1e-9);
        assert_eq!(m.pair2_contact_changes_per_s, 0.0);
        // The samples alternate between drive flank and separated: every
        // sample step is a change.
        assert!((m.pair1_sampled_contact_changes_per_s - 1000.0).abs() < 1e-9);
    }

    #[test]
    fn fluctuations_count_the_periods_of_a_sine() {
        let p = paper();
        let arcsec = 1.0 / ARCSEC_PER_RAD;
        // A 3 Hz sine from phase 0 over the 9 s window [1, 10]: 27 crests.
        // At 5 arcsec every crest counts (the first one's left base is the
        // window's first sample, 0, so its prominence is A = 5 > 2; the
        // others have 2A). At 1.5 arcsec only the first misses (1.5 < 2 <
        // 3); at 0.9 arcsec none counts (1.8 < 2).
        for (a, count) in [(5.0, 27), (1.5, 26), (0.9, 0)] {
            let s = samples(
                10.0,
                |t| 1e-4 + a * arcsec * (2.0 * PI * 3.0 * (t - 1.0)).sin(),
                |_| (1, 1),
            );
            let m = metrics(&p, &s, 1.0, 10.0, 1000.0).unwrap();
            assert_eq!(m.lte_fluctuations, count, "A = {a} arcsec");
        }
    }

    /// A sum of sines of amplitude `amplitude(j)` at the paper drive's
    /// named frequencies, phases fixed but unrelated, over [0, t_end].
    fn named_sines(p: &DriveParams, t_end: f64, amplitude: fn(usize) -> f64) -> Vec<Sample> {
        let named = p.characteristic_frequencies_hz.named();
        samples(
            t_end,
            |t| {
                named
                    .iter()
                    .enumerate()
                    .map(|(j, (_, f))| {
                        amplitude(j) * (2.0 * PI * f * t + 0.7 * j as f64 + 0.3).sin()
                    })
                    .sum::<f64>()
            },
            |_| (1, 1),
        )
    }

    #[test]
    fn named_amplitudes_of_a_sum_of_sines_over_100_s() {
        // T = 100 s resolves 0.02 Hz: only f_out (0.01 Hz) is within two
        // bins of 0 Hz. The closest pairs otherwise are ~20 bins apart, where
        // the Hann side lobes carry < 1/(pi 20 399) = 4e-5 of a neighbour.
        let p = paper();
        let amplitude = |j: usize| 1e-5 * (1.0 + 0.1 * j as f64);
        let s = named_sines(&p, 100.0, amplitude);
        let m = metrics(&p, &s, 0.0, 100.0, 1000.0).unwrap();
        assert_eq!(m.unresolved_frequencies, ["f_out"]);
        for (j, peak) in m.peaks.iter().enumerate() {
            let (name, f) = &p.characteristic_frequencies_hz.named()[j];
            assert_eq!(&peak.name, name);
            assert!((peak.frequency_hz - f).abs() < 1e-12 * f);
            if name != "f_out" {
                let r = (peak.amplitude_rad - amplitude(j)).abs() / amplitude(j);
                assert!(
                    r < 1e-3,
                    "{name}: {} vs {}",
                    peak.amplitude_rad,
                    amplitude(j)
                );
            }
        }
    }

    #[test]
    fn named_amplitudes_over_the_paper_window_within_the_side_lobe_bound() {
        // The paper's 9 s window (9001 samples): 2 bins = 0.222 Hz, so f_mid
        // (0.2 Hz from 0) and 2f_mid (0.2 Hz from f_mid) and f_out are
        // unresolved. A resolved one reads its amplitude to within what the
        // other tones and all images (-f) put there through the side lobes,
        // sum A_j / (pi d (d^2 - 1)) over their distances d in bins (>= 2),
        // plus 1e-3 of that for the finite-n kernel and the detrend.
        let p = paper();
        let amplitude = |_| 1e-5;
        let s = named_sines(&p, 10.0, amplitude);
        let m = metrics(&p, &s, 1.0, 10.0, 1000.0).unwrap();
        assert_eq!(m.unresolved_frequencies, ["f_mid", "2f_mid", "f_out"]);
        let t = 9001.0 / 1000.0;
        assert!((m.spectrum_resolution_hz - 1.0 / t).abs() < 1e-15);
        let named = p.characteristic_frequencies_hz.named();
        let side_lobe = |d: f64| 1.0 / (PI * d * (d * d - 1.0));
        for (i, peak) in m.peaks.iter().enumerate() {
            if m.unresolved_frequencies.contains(&peak.name) {
                continue;
            }
            let f = named[i].1;
            let bound: f64 = named
                .iter()
                .enumerate()
                .map(|(j, (_, g))| {
                    let image = side_lobe((f + g) * t);
                    let other = if j == i {
                        0.0
                    } else {
                        side_lobe((f - g).abs() * t)
                    };
                    amplitude(j) * (image + other)
                })
                .sum();
            let error = (peak.amplitude_rad - amplitude(i)).abs();
            assert!(
                error <= 1.001 * bound,
                "{}: error {error:e}, bound {bound:e}",
                peak.name
            );
            // The mesh orders are far from everything: 1e-3 holds there.
            if peak.name.contains("mesh") {
                assert!(error < 1e-3 * amplitude(i), "{}", peak.name);
            }
        }
    }

    #[test]
    fn streamed_metrics_of_a_real_run_equal_the_in_memory_ones_bit_for_bit() {
        // Two seconds of the paper drive by the fast integrator, each sample
        // pushed as it is made and dropped, against the same run's samples
        // kept whole and reduced here directly: the window's LTE through the
        // signal functions, the contact shares and binding figures counted.
        // (The pins this test once held were the summary.json of an
        // implementation that kept every sample; that model, one-sided, is
        // gone.)
        let p = std::sync::Arc::new(DriveParams::new(
            Scenario::load(
                "paper-baseline",
                &[spurdyn_scenario::Edit::new("run.t_end_s", 2.0)],
            )
            .and_then(|s| s.resolve())
            .unwrap(),
        ));
        let mut sim = crate::Simulation::new(p.clone(), crate::IntegratorKind::Fast);
        let mut acc = Accumulator::new(&p, p.settle, p.t_end);
        let n = (p.t_end * p.output_rate).round() as u64;
        let mut kept = Vec::new();
        for k in 0..=n {
            sim.advance_to(k as f64 / p.output_rate).unwrap();
            let sample = sim.sample();
            acc.push(&sample);
            if sample.t_s >= p.settle {
                kept.push(sample);
            }
        }
        assert_eq!(acc.window_lte().len(), 1001);
        let m = acc.metrics(p.output_rate).unwrap();
        let lte: Vec<f64> = kept.iter().map(|s| s.lte_rad).collect();
        assert_eq!(m.lte_pp_rad, peak_to_peak(&lte).unwrap());
        assert_eq!(m.lte_rms_rad, rms(&lte).unwrap());
        assert_eq!(m.lte_mean_rad, lte.iter().sum::<f64>() / lte.len() as f64);
        let count = |f: &dyn Fn(&Sample) -> bool| {
            kept.iter().filter(|s| f(s)).count() as f64 / kept.len() as f64
        };
        assert_eq!(m.pair1_drive_flank, count(&|s| s.contact1 == 1));
        assert_eq!(m.pair1_back_flank, count(&|s| s.contact1 == -1));
        assert_eq!(m.pair1_both_flanks, count(&|s| s.contact1 == 2));
        assert_eq!(m.pair2_separated, count(&|s| s.contact2 == 0));
        assert_eq!(m.pair1_binding_share, count(&|s| s.binding1_n > 0.0));
        let largest = |f: &dyn Fn(&Sample) -> f64| kept.iter().map(f).fold(0.0, f64::max);
        assert_eq!(m.pair1_max_binding_force_n, largest(&|s| s.binding1_n));
        assert_eq!(m.pair1_max_interference_m, largest(&|s| s.interference1_m));
        assert_eq!(m.max_abs_mesh_force_n[1], largest(&|s| s.f2_n.abs()));
        let changes = kept
            .windows(2)
            .filter(|w| w[0].contact1 != w[1].contact1)
            .count();
        let duration = kept.last().unwrap().t_s - kept[0].t_s;
        assert_eq!(
            m.pair1_sampled_contact_changes_per_s,
            changes as f64 / duration
        );
        // The integrator's counts over the window, from the first and last
        // window samples' cumulative counts.
        let (first, last) = (
            kept[0].counted.unwrap(),
            kept.last().unwrap().counted.unwrap(),
        );
        assert_eq!(
            m.pair1_contact_changes_per_s,
            (last.settled[0] - first.settled[0]) as f64 / duration
        );
        assert_eq!(
            m.pair1_raw_contact_changes_per_s,
            (last.raw[0] - first.raw[0]) as f64 / duration
        );
        // Debouncing drops bounces; sampling at 1 kHz drops more.
        assert!(m.pair1_raw_contact_changes_per_s >= m.pair1_contact_changes_per_s);
        // The preset binds on pair 1 and rattles: the figures are not trivial.
        assert!(m.pair1_binding_share > 0.0 && m.pair1_contact_changes_per_s > 10.0);
        assert_eq!(
            m.unresolved_frequencies,
            ["f_in", "f_mid", "2f_mid", "f_out"]
        );
    }

    #[test]
    fn samples_outside_the_window_are_passed_over() {
        // The same record through the slice and pushed with samples before
        // and after the window added: the window's metrics do not change.
        let p = paper();
        let s = named_sines(&p, 3.0, |_| 1e-5);
        let inside = metrics(&p, &s[1000..=2000], 1.0, 2.0, 1000.0).unwrap();
        let all = metrics(&p, &s, 1.0, 2.0, 1000.0).unwrap();
        assert_eq!(inside, all);
        assert_eq!(all.window_s, [1.0, 2.0]);
    }
}
