//! From the pinion's rotation to the tooth pairs in contact.
//!
//! The mesh position follows the pinion's actual angle, not time, so the map is
//! right when the speed varies, stops or reverses. One mesh cycle is one base
//! pitch of LOA travel, i.e. `2 pi / z_p` of pinion rotation. A cycle count `N`
//! and a fraction `xi` in `[0, 1)` are kept apart so that the fraction stays
//! accurate after millions of cycles: the angle is reduced by whole revolutions
//! with a two-part 2 pi before anything is divided by the pitch.
//!
//! The back flanks have a map of their own from the same angle. A pinion tooth
//! whose drive flank is at roll position `s` on the drive line of action has
//! its back flank at `C - s` on the back line (`PairGeometry::back_roll_constant`),
//! so the back side is the drive side run backwards: its position is
//! `u' / pb = (C - 2 s_A) / pb - u / pb`, back slot j sits at `s_A + (xi' + j) pb`
//! and holds pinion tooth `(j - N') mod z_p`, meeting the wheel tooth that is the
//! drive partner of the pinion tooth after it, `(j - N' + 1 + n0) mod z_w`.

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use crate::backlash::Thinning;
use crate::pair::PairGeometry;

/// At most this many slots can be active at once (contact ratio <= 3).
pub const MAX_SLOTS: usize = 4;

/// Low part of 2 pi: `TAU + TAU_LO` is 2 pi to about 32 significant digits.
const TAU_LO: f64 = 2.449_293_598_294_706_4e-16;

/// `floor(x)` for |x| < 2^53 without a libm call (the baseline x86-64 target
/// has no rounding instruction, and this runs in the model's inner loop).
#[inline]
fn floor(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t > x { t - 1.0 } else { t }
}

/// `x mod m` in `[0, m)`: by a 32-bit division where `x` fits one (every
/// cycle count of a run shorter than 4e9 mesh cycles), a 64-bit one
/// otherwise; the 64-bit division costs several times more, on a path
/// the right-hand side takes four times per mesh.
#[inline]
fn modulo(x: i64, m: u32) -> u32 {
    match u32::try_from(x) {
        Ok(small) => small % m,
        Err(_) => x.rem_euclid(i64::from(m)) as u32,
    }
}

/// Where a pair is in its mesh cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MeshPosition {
    /// Whole mesh cycles (base pitches) since the zero position, `floor(u / pb)`.
    pub cycle: i64,
    /// Fraction of the current cycle, `u / pb - cycle`, in `[0, 1)`.
    pub fraction: f64,
}

/// One active tooth pair ("slot").
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Slot {
    /// Slot number k: 0 is the pair that entered contact last.
    pub index: u32,
    /// LOA position of the contact, `s_A + (xi + k) pb` (m); the pinion's roll
    /// length there is `position`, the wheel's `L - position`.
    pub position: f64,
    /// Pinion tooth in contact, `(N - k) mod z_p`.
    pub pinion_tooth: u32,
    /// Wheel tooth in contact, `(N - k + n0) mod z_w`.
    pub wheel_tooth: u32,
}

/// The slots in contact at one mesh position; a fixed-capacity list, so the
/// dynamic model's right-hand side never allocates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActiveSlots {
    len: usize,
    slots: [Slot; MAX_SLOTS],
}

impl ActiveSlots {
    /// The active slots, slot 0 first.
    pub fn as_slice(&self) -> &[Slot] {
        &self.slots[..self.len]
    }
}

impl std::ops::Deref for ActiveSlots {
    type Target = [Slot];
    fn deref(&self) -> &[Slot] {
        self.as_slice()
    }
}

/// The mesh-position map of one pair, with its initial phase and tooth offset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeshMap {
    teeth_pinion: u32,
    teeth_wheel: u32,
    #[serde(rename = "base_pitch_m")]
    base_pitch: f64,
    #[serde(rename = "contact_start_m")]
    contact_start: f64,
    #[serde(rename = "contact_end_m")]
    contact_end: f64,
    /// Initial mesh phase u0 in cycles (u0 / pb).
    phase_cycles: f64,
    /// Initial wheel tooth offset n0.
    wheel_offset: u32,
    /// The back side's phase in cycles, `(C - 2 s_A) / pb - u0 / pb`.
    back_phase_cycles: f64,
    /// The back flanks' roll constant C (m).
    #[serde(rename = "back_roll_constant_m")]
    back_roll_constant: f64,
}

impl MeshMap {
    /// The map of `pair` with initial mesh phase `u0` (m of LOA travel), wheel
    /// tooth offset `n0` (taken modulo the wheel's tooth count) and the teeth
    /// thinned by `thinning` for the backlash (it places the back flanks).
    pub fn new(pair: &PairGeometry, u0: f64, n0: u32, thinning: &Thinning) -> Self {
        let back_roll_constant = pair.back_roll_constant(thinning.pinion);
        let phase_cycles = u0 / pair.base_pitch;
        Self {
            teeth_pinion: pair.pinion.teeth,
            teeth_wheel: pair.wheel.teeth,
            base_pitch: pair.base_pitch,
            contact_start: pair.contact_start,
            contact_end: pair.contact_end,
            phase_cycles,
            wheel_offset: n0 % pair.wheel.teeth,
            back_phase_cycles: (back_roll_constant - 2.0 * pair.contact_start) / pair.base_pitch
                - phase_cycles,
            back_roll_constant,
        }
    }

    /// The back flanks' roll constant C (m): back roll position = C - drive
    /// roll position, tooth by tooth.
    pub fn back_roll_constant(&self) -> f64 {
        self.back_roll_constant
    }

    /// Where each gear's teeth are against its angle: tooth `n` of the pinion
    /// is in mesh near pinion angle `2 pi n / z_p - offset[0]`, tooth `n` of the
    /// wheel near wheel angle `2 pi n / z_w - offset[1]` (within the few
    /// teeth the contact spans). A law that should keep its phase to a gear's
    /// index error whatever `u0` and `n0` are adds the gear's offset.
    pub fn tooth_angle_offsets(&self) -> [f64; 2] {
        [
            TAU * self.phase_cycles / f64::from(self.teeth_pinion),
            TAU * (self.phase_cycles + f64::from(self.wheel_offset)) / f64::from(self.teeth_wheel),
        ]
    }

    /// Mesh position at pinion angle `theta` (rad, positive in the direction of
    /// power flow; any sign, any magnitude).
    pub fn position(&self, theta: f64) -> MeshPosition {
        self.position_offset(theta, 0.0)
    }

    /// Mesh position at pinion angle `reference + offset`, without forming the
    /// sum: a model that integrates small deflections about a large rigid-body
    /// rotation passes the two parts and keeps the deflection's digits.
    pub fn position_offset(&self, reference: f64, offset: f64) -> MeshPosition {
        let (revolutions, within) = self.reduce(reference, offset);
        self.cycles_at(revolutions, within, 1.0, self.phase_cycles)
    }

    /// The back side's position at pinion angle `reference + offset` (the
    /// two parts kept apart as in [`MeshMap::position_offset`]): it runs
    /// backwards, a cycle per base pitch of pinion rotation.
    pub fn back_position_offset(&self, reference: f64, offset: f64) -> MeshPosition {
        let (revolutions, within) = self.reduce(reference, offset);
        self.cycles_at(revolutions, within, -1.0, self.back_phase_cycles)
    }

    /// Both sides' positions, `(drive, back)`, from one reduction of the angle.
    #[inline]
    pub fn positions_offset(&self, reference: f64, offset: f64) -> (MeshPosition, MeshPosition) {
        let (revolutions, within) = self.reduce(reference, offset);
        (
            self.cycles_at(revolutions, within, 1.0, self.phase_cycles),
            self.cycles_at(revolutions, within, -1.0, self.back_phase_cycles),
        )
    }

    /// Whole revolutions near `reference` and the angle within them,
    /// `reference - revolutions 2 pi + offset`, with 2 pi carried to ~32
    /// digits.
    #[inline]
    fn reduce(&self, reference: f64, offset: f64) -> (f64, f64) {
        // Any whole number of revolutions near the angle will do; floor(x + 1/2)
        // by truncation avoids a libm call in this hot path.
        let revolutions = floor(reference / TAU + 0.5);
        // The fma forms the large product and difference with a single rounding.
        let remainder = (-revolutions).mul_add(TAU_LO, (-revolutions).mul_add(TAU, reference));
        (revolutions, remainder + offset)
    }

    /// Cycle and fraction of `sense (revolutions 2 pi + within) z / 2 pi +
    /// phase`, `sense` +1 (drive side) or -1 (back side).
    #[inline]
    fn cycles_at(&self, revolutions: f64, within: f64, sense: f64, phase: f64) -> MeshPosition {
        let z = f64::from(self.teeth_pinion);
        let cycles_in_revolution = sense * within * z / TAU + phase;
        let whole = floor(cycles_in_revolution);
        let mut fraction = cycles_in_revolution - whole;
        let turns = sense as i64 * revolutions as i64;
        let mut cycle = turns * i64::from(self.teeth_pinion) + whole as i64;
        // `x - floor(x)` can round up to exactly 1 for tiny negative x.
        if fraction >= 1.0 {
            fraction = 0.0;
            cycle += 1;
        }
        MeshPosition { cycle, fraction }
    }

    /// The slots in contact at `pos`: slot k sits at `s_A + (xi + k) pb` and is
    /// active while that is at most `s_E`.
    pub fn slots(&self, pos: MeshPosition) -> ActiveSlots {
        self.active(pos, self.teeth(pos))
    }

    /// The back slots in contact at back position `pos` (of
    /// [`MeshMap::back_position_offset`]): back slot j sits at `s_A + (xi' + j)
    /// pb` on the back line, active while that is at most `s_E`.
    pub fn back_slots(&self, pos: MeshPosition) -> ActiveSlots {
        self.active(pos, self.back_teeth(pos))
    }

    /// The slots on the path of contact at `pos` holding `teeth`.
    fn active(&self, pos: MeshPosition, teeth: [(u32, u32); MAX_SLOTS]) -> ActiveSlots {
        let mut out = ActiveSlots::default();
        for (k, (pinion, wheel)) in teeth.into_iter().enumerate() {
            let s = self.contact_start + (pos.fraction + k as f64) * self.base_pitch;
            if s > self.contact_end {
                break;
            }
            out.slots[k] = Slot {
                index: k as u32,
                position: s,
                pinion_tooth: pinion,
                wheel_tooth: wheel,
            };
            out.len = k + 1;
        }
        out
    }

    /// The pinion and wheel tooth of every slot k < `MAX_SLOTS` at `pos`,
    /// active or not: `((N - k) mod z_p, (N - k + n0) mod z_w)`.
    #[inline]
    pub fn teeth(&self, pos: MeshPosition) -> [(u32, u32); MAX_SLOTS] {
        // Tooth numbers of slot 0, then one fewer per slot with wrap-around (two
        // integer divisions per call instead of two per slot).
        let mut pinion = modulo(pos.cycle, self.teeth_pinion);
        let mut wheel = modulo(pos.cycle + i64::from(self.wheel_offset), self.teeth_wheel);
        let mut out = [(0, 0); MAX_SLOTS];
        for slot in &mut out {
            *slot = (pinion, wheel);
            pinion = if pinion == 0 {
                self.teeth_pinion - 1
            } else {
                pinion - 1
            };
            wheel = if wheel == 0 {
                self.teeth_wheel - 1
            } else {
                wheel - 1
            };
        }
        out
    }

    /// The pinion and wheel tooth of every back slot j < `MAX_SLOTS` at back
    /// position `pos`, active or not: `((j - N') mod z_p, (j - N' + 1 + n0) mod
    /// z_w)`, one more per slot.
    #[inline]
    pub fn back_teeth(&self, pos: MeshPosition) -> [(u32, u32); MAX_SLOTS] {
        let mut pinion = modulo(-pos.cycle, self.teeth_pinion);
        let mut wheel = modulo(
            1 - pos.cycle + i64::from(self.wheel_offset),
            self.teeth_wheel,
        );
        let mut out = [(0, 0); MAX_SLOTS];
        for slot in &mut out {
            *slot = (pinion, wheel);
            pinion = if pinion + 1 == self.teeth_pinion {
                0
            } else {
                pinion + 1
            };
            wheel = if wheel + 1 == self.teeth_wheel {
                0
            } else {
                wheel + 1
            };
        }
        out
    }
}
