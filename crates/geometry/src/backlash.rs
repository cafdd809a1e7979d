//! Where the backlash comes from: the teeth are thinned from their full,
//! rack-generated thickness until the pair's free play along the line of action
//! is the normal backlash asked for.
//!
//! The back flanks need the thinning, not only its sum: a pinion tooth's back
//! flank sits a tooth thickness behind its drive flank, so the thinner the
//! pinion, the later each tooth's back flank meets the back line of action
//! (`PairGeometry::back_roll_constant`). The wheel's share moves only the free
//! play, which the force law holds as `beta`.

use serde::Serialize;

use crate::pair::{GeometryError, PairGeometry, check};

/// How much material each gear of a pair has lost from its full thickness,
/// measured along the line of action (normal thinning; both flanks together,
/// half on each), m. Negative means thicker than the rack cuts it, which a
/// centre distance wider than the backlash needs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Thinning {
    /// Pinion tooth thinning (m).
    #[serde(rename = "pinion_m")]
    pub pinion: f64,
    /// Wheel tooth thinning (m).
    #[serde(rename = "wheel_m")]
    pub wheel: f64,
}

impl Thinning {
    /// Full-thickness teeth.
    pub const NONE: Self = Self {
        pinion: 0.0,
        wheel: 0.0,
    };

    /// The thinning that leaves `pair` a free play of `normal_backlash` (m)
    /// along its line of action at its operating centre distance, the pinion
    /// taking `pinion_share` of it (in `[0, 1]`; 0.5 splits it evenly).
    pub fn for_backlash(
        pair: &PairGeometry,
        normal_backlash: f64,
        pinion_share: f64,
    ) -> Result<Self, GeometryError> {
        check(
            "normal_backlash",
            normal_backlash,
            normal_backlash >= 0.0,
            ">= 0 m",
        )?;
        check(
            "thinning_pinion_share",
            pinion_share,
            (0.0..=1.0).contains(&pinion_share),
            "0 to 1",
        )?;
        let total = normal_backlash - pair.full_thickness_free_play();
        Ok(Self {
            pinion: pinion_share * total,
            wheel: (1.0 - pinion_share) * total,
        })
    }

    /// Both gears' thinning together (m).
    pub fn total(&self) -> f64 {
        self.pinion + self.wheel
    }
}
