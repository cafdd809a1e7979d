//! Manufacturing errors of a gear: profile error (PE) and index error (IE).
//!
//! Sign convention: a positive error is material missing from the flank, i.e. a
//! gap along the line of action that the mesh must close before it carries load.
//!
//! A profile error belongs to one flank: each tooth's drive flank and back flank
//! have their own (same tolerances, their own phase). An index error moves the
//! whole tooth: it opens the gap at the drive flank by as much as it closes the
//! one at the back flank.
//!
//! The random parts of a gear set are phases only. They come from a ChaCha8
//! stream keyed by the scenario seed and the gear's number, with separate streams
//! for the drive-flank profile, the index error and the back-flank profile, so a
//! gear's phases do not change when another gear gets more harmonics, the back
//! flanks leave the drive flanks' phases as they were, and the same seed gives the same bits on
//! every platform (ChaCha's output is defined bytewise; the conversion to
//! `[0, 2 pi)` below uses only an exact shift and one multiplication).

use std::f64::consts::TAU;

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::mesh_map::Slot;
use crate::pair::{GearGeometry, GeometryError, check};

/// Profile error of one flank of every tooth of a gear over its active profile
/// `[s0, sf]` (own roll length): a linear slope centred on the active profile
/// plus a sinusoidal form deviation, `e(s) = fHa (t - 1/2) + (ffa / 2) sin(2 pi
/// fr t + phi)`, `t = (s - s0) / (sf - s0)`. Centred because ISO 1328's fHa is
/// the slope of the mean profile: the tooth's position and thickness are the
/// index error's and the backlash's, and a slope anchored at s0 would thin
/// every tooth by fHa / 2 a flank.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProfileError {
    /// Slope deviation fHa (m): the error grows by this much from s0 to sf,
    /// from `-fHa / 2` to `fHa / 2`.
    #[serde(rename = "slope_m")]
    pub slope: f64,
    /// Form deviation ffa (m), peak to peak of the sine.
    #[serde(rename = "form_m")]
    pub form: f64,
    /// Form undulations over the active profile, fr.
    pub cycles: f64,
    /// Phase of the form sine, phi (rad).
    #[serde(rename = "phase_rad")]
    pub phase: f64,
}

impl ProfileError {
    /// No profile error.
    pub const NONE: Self = Self {
        slope: 0.0,
        form: 0.0,
        cycles: 1.0,
        phase: 0.0,
    };
}

/// One harmonic of the index (cumulative pitch) error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Amplitude A_h (m).
    #[serde(rename = "amplitude_m")]
    pub amplitude: f64,
    /// Phase phi_h (rad).
    #[serde(rename = "phase_rad")]
    pub phase: f64,
}

/// Index error of tooth n of a z-tooth gear, `sum_h A_h sin(h n 2 pi / z + phi_h)`:
/// harmonic h = 1 is the once-per-revolution eccentricity-like error.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct IndexError {
    /// Harmonics h = 1, 2, ... in order.
    pub harmonics: Vec<Harmonic>,
}

impl IndexError {
    /// The error of tooth `tooth` of a gear with `teeth` teeth (m).
    pub fn at(&self, tooth: u32, teeth: u32) -> f64 {
        let angle = TAU * f64::from(tooth % teeth) / f64::from(teeth);
        self.harmonics
            .iter()
            .zip(1u32..)
            .map(|(h, order)| h.amplitude * (f64::from(order) * angle + h.phase).sin())
            .sum()
    }
}

/// Phases drawn for one gear.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearPhases {
    /// Profile form phase of the drive flanks (rad).
    #[serde(rename = "profile_rad")]
    pub profile: f64,
    /// Profile form phase of the back flanks (rad).
    #[serde(rename = "back_profile_rad")]
    pub back_profile: f64,
    /// Index error phases, one per harmonic (rad).
    #[serde(rename = "index_rad")]
    pub index: Vec<f64>,
}

/// A uniform phase in `[0, 2 pi)` from the top 53 bits of a 64-bit draw.
fn phase(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64) * TAU
}

/// The stream of gear `g`'s back-flank profile phase is this plus `g`: far
/// from the drive-flank and index streams (`2 g`, `2 g + 1`), which the back
/// flanks came after and must not move.
pub const BACK_PROFILE_STREAM: u64 = 1 << 32;

/// The phases of gear number `gear` (1-based in a drive) for scenario seed `seed`:
/// the drive-flank profile phase from stream `2 gear`, the index phases from
/// stream `2 gear + 1`, harmonic by harmonic, the back-flank profile phase
/// from stream `BACK_PROFILE_STREAM + gear`.
pub fn seeded_phases(seed: u64, gear: u32, index_harmonics: usize) -> GearPhases {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(2 * u64::from(gear));
    let profile = phase(&mut rng);
    rng.set_stream(2 * u64::from(gear) + 1);
    rng.set_word_pos(0);
    let index = (0..index_harmonics).map(|_| phase(&mut rng)).collect();
    rng.set_stream(BACK_PROFILE_STREAM + u64::from(gear));
    rng.set_word_pos(0);
    let back_profile = phase(&mut rng);
    GearPhases {
        profile,
        back_profile,
        index,
    }
}

/// All errors of one gear, bound to its active profile and tooth count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearErrors {
    /// Profile error of every tooth's drive flank.
    pub profile: ProfileError,
    /// Profile error of every tooth's back flank.
    pub back_profile: ProfileError,
    /// Index error.
    pub index: IndexError,
    /// Start of the active profile s0 (own roll length, m).
    #[serde(rename = "active_start_m")]
    pub active_start: f64,
    /// End of the active profile sf (own roll length, m).
    #[serde(rename = "active_end_m")]
    pub active_end: f64,
    /// The index error of each tooth, precomputed (m); derived, so not serialized.
    #[serde(skip)]
    pub index_by_tooth: Vec<f64>,
}

impl GearErrors {
    /// Binds the drive flanks' `profile`, the back flanks' `back_profile` and
    /// `index` to `gear`'s active profile and teeth, checking that every
    /// amplitude and phase is finite and no amplitude negative.
    pub fn new(
        gear: &GearGeometry,
        profile: ProfileError,
        back_profile: ProfileError,
        index: IndexError,
    ) -> Result<Self, GeometryError> {
        for (p, names) in [
            (
                &profile,
                [
                    "profile_slope",
                    "profile_form",
                    "profile_cycles",
                    "profile_phase",
                ],
            ),
            (
                &back_profile,
                [
                    "back_profile_slope",
                    "back_profile_form",
                    "back_profile_cycles",
                    "back_profile_phase",
                ],
            ),
        ] {
            check(names[0], p.slope, true, "finite")?;
            check(names[1], p.form, p.form >= 0.0, ">= 0 m")?;
            check(names[2], p.cycles, p.cycles >= 0.0, ">= 0")?;
            check(names[3], p.phase, true, "finite")?;
        }
        for h in &index.harmonics {
            check("index_amplitude", h.amplitude, h.amplitude >= 0.0, ">= 0 m")?;
            check("index_phase", h.phase, true, "finite")?;
        }
        let index_by_tooth = (0..gear.teeth).map(|n| index.at(n, gear.teeth)).collect();
        Ok(Self {
            profile,
            back_profile,
            index,
            active_start: gear.active_start,
            active_end: gear.active_end,
            index_by_tooth,
        })
    }

    /// A gear without errors.
    pub fn perfect(gear: &GearGeometry) -> Self {
        Self::new(
            gear,
            ProfileError::NONE,
            ProfileError::NONE,
            IndexError::default(),
        )
        .expect("zero errors are valid")
    }

    /// Drive-flank profile error at own roll length `roll` (m).
    pub fn profile_at(&self, roll: f64) -> f64 {
        self.flank_at(&self.profile, roll)
    }

    /// Back-flank profile error at own roll length `roll` on the back line (m).
    pub fn back_profile_at(&self, roll: f64) -> f64 {
        self.flank_at(&self.back_profile, roll)
    }

    /// `p` at own roll length `roll`: the centred slope and the form sine.
    fn flank_at(&self, p: &ProfileError, roll: f64) -> f64 {
        let t = (roll - self.active_start) / (self.active_end - self.active_start);
        p.slope * (t - 0.5) + 0.5 * p.form * (TAU * p.cycles * t + p.phase).sin()
    }

    /// Index error of tooth `tooth` (m).
    pub fn index_at(&self, tooth: u32) -> f64 {
        self.index_by_tooth[tooth as usize % self.index_by_tooth.len()]
    }
}

/// The errors of both gears of a pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairErrors {
    /// Pinion errors.
    pub pinion: GearErrors,
    /// Wheel errors.
    pub wheel: GearErrors,
    /// LOA length L of the pair (m): the wheel's roll length is `L - s`.
    #[serde(rename = "loa_length_m")]
    pub loa_length: f64,
}

impl PairErrors {
    /// The composite error of a drive slot (m, positive = gap):
    /// `e_PE,p(s) + e_PE,w(L - s) + e_IE,p(n_p) + e_IE,w(n_w)`.
    pub fn slot_error(&self, slot: &Slot) -> f64 {
        self.pinion.profile_at(slot.position)
            + self.wheel.profile_at(self.loa_length - slot.position)
            + self.pinion.index_at(slot.pinion_tooth)
            + self.wheel.index_at(slot.wheel_tooth)
    }

    /// The composite error of a back slot (m, positive = gap at the back
    /// flanks): `e_PE',p(s') + e_PE',w(L - s') - e_IE,p(n_p) - e_IE,w(n'_w)`;
    /// a tooth that lags by its index error closes its back gap by as much.
    pub fn back_slot_error(&self, slot: &Slot) -> f64 {
        self.pinion.back_profile_at(slot.position)
            + self.wheel.back_profile_at(self.loa_length - slot.position)
            - self.pinion.index_at(slot.pinion_tooth)
            - self.wheel.index_at(slot.wheel_tooth)
    }
}
