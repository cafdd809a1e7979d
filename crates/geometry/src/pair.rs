//! Involute spur pair geometry (external gears, ISO 53 basic rack proportions).
//!
//! Everything along the line of action (LOA) is a *roll length*: the distance
//! from the pinion's base-circle tangent point T1. The pinion's own roll length at
//! a contact point equals its LOA position `s`; the wheel's is `L - s`. Working in
//! roll lengths keeps the two flanks, the profile errors and the stiffness
//! integrals on one coordinate.

use std::f64::consts::PI;

use serde::Serialize;

use crate::involute::{inv, inv_inverse};

/// Addendum of the basic rack, in modules (ISO 53).
pub const ADDENDUM_COEFFICIENT: f64 = 1.0;
/// Dedendum of the basic rack, in modules (ISO 53).
pub const DEDENDUM_COEFFICIENT: f64 = 1.25;
/// Tip fillet radius of the basic rack, in modules (ISO 53 profile A).
pub const RACK_ROOT_FILLET_RADIUS: f64 = 0.38;
/// Depth, in modules below the rack's reference line, down to which its flank is
/// straight: the 1.25 m tip minus the 0.38 m root fillet's height
/// `0.38 (1 - sin 20 deg) = 0.25`. The involute a rack generates ends where this
/// straight flank ends, which fixes the form circle and the undercut limit.
pub const RACK_STRAIGHT_FLANK_DEPTH: f64 = 1.0;
/// Largest contact ratio the slot map supports (at most four slots at once).
pub const MAX_CONTACT_RATIO: f64 = 3.0;

/// Design data of one external spur pair, SI units. The pinion is the driving gear.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairDesign {
    /// Module m (m).
    #[serde(rename = "module_m")]
    pub module: f64,
    /// Standard pressure angle alpha (rad).
    #[serde(rename = "pressure_angle_rad")]
    pub pressure_angle: f64,
    /// Pinion tooth count.
    pub teeth_pinion: u32,
    /// Wheel tooth count.
    pub teeth_wheel: u32,
    /// Pinion profile shift coefficient x (dimensionless).
    pub profile_shift_pinion: f64,
    /// Wheel profile shift coefficient x (dimensionless).
    pub profile_shift_wheel: f64,
    /// Face width b (m), common to both gears.
    #[serde(rename = "face_width_m")]
    pub face_width: f64,
    /// Operating centre distance (m); `None` means the zero-backlash distance that
    /// the profile shifts imply (the standard distance when both are zero).
    #[serde(rename = "centre_distance_m")]
    pub centre_distance: Option<f64>,
}

/// Why a pair design cannot be turned into a working geometry. Each message names
/// the offending parameter and what would be allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// A parameter is out of its range.
    #[error("{name} = {value} is out of range: {allowed}")]
    OutOfRange {
        /// Parameter name as the caller knows it.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// The centre distance cannot be reached by these gears.
    #[error(
        "centre_distance = {value} m is impossible for this pair: it must be at least {min} m (beyond the sum of base radii and with tip-to-root clearance)"
    )]
    CentreDistance {
        /// The value given (m).
        value: f64,
        /// Smallest workable distance (m).
        min: f64,
    },
    /// The mate's tip reaches below the start of this gear's involute.
    #[error(
        "{gear} interference: the mate's tip meets the flank {depth:.3e} m of roll length below the start of the involute; increase the profile shift or the tooth count"
    )]
    Interference {
        /// "pinion" or "wheel".
        gear: &'static str,
        /// How far below the form circle the contact would start (m of roll length).
        depth: f64,
    },
    /// A tooth comes to a point before its tip circle.
    #[error("{gear} teeth are pointed (tip thickness {thickness:.3e} m); reduce its profile shift")]
    PointedTip {
        /// "pinion" or "wheel".
        gear: &'static str,
        /// Computed tip thickness (m), zero or negative.
        thickness: f64,
    },
    /// Contact ratio out of the supported range.
    #[error(
        "contact ratio {ratio:.4} is outside [1, {MAX_CONTACT_RATIO}]: below 1 the drive is not continuous"
    )]
    ContactRatio {
        /// The computed transverse contact ratio.
        ratio: f64,
    },
}

/// Resolved geometry of one gear of a pair (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GearGeometry {
    /// Tooth count z.
    pub teeth: u32,
    /// Profile shift coefficient x.
    pub profile_shift: f64,
    /// Pitch (reference) radius m z / 2.
    #[serde(rename = "pitch_radius_m")]
    pub pitch_radius: f64,
    /// Base radius r cos(alpha).
    #[serde(rename = "base_radius_m")]
    pub base_radius: f64,
    /// Tip radius r + m (1 + x).
    #[serde(rename = "tip_radius_m")]
    pub tip_radius: f64,
    /// Root radius r - m (1.25 - x).
    #[serde(rename = "root_radius_m")]
    pub root_radius: f64,
    /// True when the root circle lies inside the base circle, so the tooth has a
    /// non-involute segment between them (the stiffness integrals need it).
    pub root_inside_base: bool,
    /// Roll length at which the rack-generated involute starts (form circle);
    /// negative means the generating rack undercuts the tooth.
    #[serde(rename = "form_roll_length_m")]
    pub form_roll_length: f64,
    /// True when generation by the basic rack undercuts the tooth.
    pub undercut: bool,
    /// Half the angular tooth thickness at the base circle,
    /// `pi/(2z) + inv(alpha) + 2 x tan(alpha)/z` (rad).
    #[serde(rename = "half_tooth_angle_base_rad")]
    pub half_tooth_angle_base: f64,
    /// Tooth thickness on the tip circle (m, arc).
    #[serde(rename = "tip_thickness_m")]
    pub tip_thickness: f64,
    /// Own roll length where the active profile starts (lowest contact), s0.
    #[serde(rename = "active_profile_start_m")]
    pub active_start: f64,
    /// Own roll length where the active profile ends (tip contact), sf.
    #[serde(rename = "active_profile_end_m")]
    pub active_end: f64,
}

impl GearGeometry {
    /// Radius of the involute point at own roll length `rho`.
    pub fn radius_at_roll(&self, rho: f64) -> f64 {
        self.base_radius.hypot(rho)
    }
}

/// Resolved geometry of an external spur pair (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairGeometry {
    /// The design this geometry was resolved from.
    pub design: PairDesign,
    /// Driving gear.
    pub pinion: GearGeometry,
    /// Driven gear.
    pub wheel: GearGeometry,
    /// Base pitch pi m cos(alpha).
    #[serde(rename = "base_pitch_m")]
    pub base_pitch: f64,
    /// Operating centre distance a.
    #[serde(rename = "centre_distance_m")]
    pub centre_distance: f64,
    /// Working pressure angle alpha'.
    #[serde(rename = "working_pressure_angle_rad")]
    pub working_pressure_angle: f64,
    /// LOA length T1T2 = a sin(alpha').
    #[serde(rename = "loa_length_m")]
    pub loa_length: f64,
    /// LOA position where contact starts (wheel tip meets pinion root side), s_A.
    #[serde(rename = "contact_start_m")]
    pub contact_start: f64,
    /// LOA position where contact ends (pinion tip), s_E.
    #[serde(rename = "contact_end_m")]
    pub contact_end: f64,
    /// LOA position of the pitch point, rb_p tan(alpha').
    #[serde(rename = "pitch_point_m")]
    pub pitch_point: f64,
    /// Transverse contact ratio (s_E - s_A) / pb.
    pub contact_ratio: f64,
    /// Gear ratio z_wheel / z_pinion.
    pub ratio: f64,
}

/// `Ok` when `value` is finite and `ok`; otherwise the error naming `name`.
pub(crate) fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    allowed: &str,
) -> Result<(), GeometryError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(GeometryError::OutOfRange {
            name,
            value,
            allowed: allowed.to_string(),
        })
    }
}

/// One gear's radii and form circle, before the mate is known.
fn gear_blank(design: &PairDesign, teeth: u32, shift: f64) -> GearGeometry {
    let m = design.module;
    let alpha = design.pressure_angle;
    let z = f64::from(teeth);
    let r = m * z / 2.0;
    let rb = r * alpha.cos();
    let ra = r + m * (ADDENDUM_COEFFICIENT + shift);
    let rf = r - m * (DEDENDUM_COEFFICIENT - shift);
    let form = r * alpha.sin() - (RACK_STRAIGHT_FLANK_DEPTH - shift) * m / alpha.sin();
    let half_base = PI / (2.0 * z) + inv(alpha) + 2.0 * shift * alpha.tan() / z;
    let alpha_tip = (rb / ra).acos();
    GearGeometry {
        teeth,
        profile_shift: shift,
        pitch_radius: r,
        base_radius: rb,
        tip_radius: ra,
        root_radius: rf,
        root_inside_base: rf < rb,
        form_roll_length: form,
        undercut: form < 0.0,
        half_tooth_angle_base: half_base,
        tip_thickness: 2.0 * ra * (half_base - inv(alpha_tip)),
        active_start: f64::NAN,
        active_end: f64::NAN,
    }
}

impl PairGeometry {
    /// Resolves a design, checking that the pair can actually run: valid numbers,
    /// a reachable centre distance, no interference, no pointed teeth, continuous
    /// contact.
    pub fn new(design: &PairDesign) -> Result<Self, GeometryError> {
        check("module", design.module, design.module > 0.0, "> 0 m")?;
        let a_deg = design.pressure_angle.to_degrees();
        check(
            "pressure_angle",
            design.pressure_angle,
            (10.0..=35.0).contains(&a_deg),
            "10 to 35 degrees",
        )?;
        for (name, z) in [
            ("teeth_pinion", design.teeth_pinion),
            ("teeth_wheel", design.teeth_wheel),
        ] {
            check(
                name,
                f64::from(z),
                (5..=10_000).contains(&z),
                "5 to 10000 teeth",
            )?;
        }
        for (name, x) in [
            ("profile_shift_pinion", design.profile_shift_pinion),
            ("profile_shift_wheel", design.profile_shift_wheel),
        ] {
            check(name, x, (-1.0..=1.5).contains(&x), "-1.0 to 1.5")?;
        }
        check(
            "face_width",
            design.face_width,
            design.face_width > 0.0,
            "> 0 m",
        )?;

        let mut pinion = gear_blank(design, design.teeth_pinion, design.profile_shift_pinion);
        let mut wheel = gear_blank(design, design.teeth_wheel, design.profile_shift_wheel);
        for (gear, g) in [("pinion", &pinion), ("wheel", &wheel)] {
            if g.tip_thickness <= 0.0 {
                return Err(GeometryError::PointedTip {
                    gear,
                    thickness: g.tip_thickness,
                });
            }
        }

        let alpha = design.pressure_angle;
        let base_sum = pinion.base_radius + wheel.base_radius;
        let (centre_distance, working) = match design.centre_distance {
            Some(a) => {
                // Closer than the base radii there is no working pressure angle;
                // closer than tip + mate's root the tips dig into the roots. Too
                // far apart shows up below as a contact ratio under 1.
                let min = base_sum
                    .max(pinion.tip_radius + wheel.root_radius)
                    .max(wheel.tip_radius + pinion.root_radius);
                if !a.is_finite() || a < min || a == base_sum {
                    return Err(GeometryError::CentreDistance { value: a, min });
                }
                (a, (base_sum / a).acos())
            }
            None => {
                let z_sum = f64::from(design.teeth_pinion) + f64::from(design.teeth_wheel);
                let shift_sum = design.profile_shift_pinion + design.profile_shift_wheel;
                let inv_w = inv(alpha) + 2.0 * alpha.tan() * shift_sum / z_sum;
                let working = inv_inverse(inv_w).ok_or(GeometryError::OutOfRange {
                    name: "profile_shift_pinion + profile_shift_wheel",
                    value: shift_sum,
                    allowed: "a sum that gives a working pressure angle in (0, 1.5) rad".into(),
                })?;
                (base_sum / working.cos(), working)
            }
        };

        let loa_length = centre_distance * working.sin();
        let contact_start =
            loa_length - (wheel.tip_radius.powi(2) - wheel.base_radius.powi(2)).sqrt();
        let contact_end = (pinion.tip_radius.powi(2) - pinion.base_radius.powi(2)).sqrt();
        pinion.active_start = contact_start;
        pinion.active_end = contact_end;
        wheel.active_start = loa_length - contact_end;
        wheel.active_end = loa_length - contact_start;
        for (gear, g) in [("pinion", &pinion), ("wheel", &wheel)] {
            let lowest_allowed = g.form_roll_length.max(0.0);
            if g.active_start < lowest_allowed {
                return Err(GeometryError::Interference {
                    gear,
                    depth: lowest_allowed - g.active_start,
                });
            }
        }

        let base_pitch = PI * design.module * alpha.cos();
        let contact_ratio = (contact_end - contact_start) / base_pitch;
        if !(1.0..=MAX_CONTACT_RATIO).contains(&contact_ratio) {
            return Err(GeometryError::ContactRatio {
                ratio: contact_ratio,
            });
        }

        Ok(Self {
            design: *design,
            pinion,
            wheel,
            base_pitch,
            centre_distance,
            working_pressure_angle: working,
            loa_length,
            contact_start,
            contact_end,
            pitch_point: pinion.base_radius * working.tan(),
            contact_ratio,
            ratio: f64::from(design.teeth_wheel) / f64::from(design.teeth_pinion),
        })
    }

    /// The pinion's roll length at LOA position `s` (the LOA coordinate itself).
    pub fn pinion_roll(&self, s: f64) -> f64 {
        s
    }

    /// The wheel's roll length at LOA position `s`: `L - s`.
    pub fn wheel_roll(&self, s: f64) -> f64 {
        self.loa_length - s
    }

    /// A gear's full (rack-generated) tooth thickness projected on the line of
    /// action at the operating centre distance: its circular thickness on the
    /// working pitch circle times `cos(alpha')`, which is
    /// `t cos(alpha) + 2 rb (inv(alpha) - inv(alpha'))` with `t = pi m / 2 +
    /// 2 x m tan(alpha)` on the reference circle.
    fn normal_thickness(&self, gear: &GearGeometry) -> f64 {
        let alpha = self.design.pressure_angle;
        let m = self.design.module;
        let reference = PI * m / 2.0 + 2.0 * gear.profile_shift * m * alpha.tan();
        reference * alpha.cos()
            + 2.0 * gear.base_radius * (inv(alpha) - inv(self.working_pressure_angle))
    }

    /// The free play along the line of action of full-thickness teeth at the
    /// operating centre distance (m): a base pitch less both teeth's normal
    /// thickness. Zero at the distance the profile shifts imply; a wider
    /// distance adds `2 da sin(alpha')` to first order.
    pub fn full_thickness_free_play(&self) -> f64 {
        self.base_pitch - self.normal_thickness(&self.pinion) - self.normal_thickness(&self.wheel)
    }

    /// The constant `C` of the back flanks: a pinion tooth whose drive flank
    /// meets the drive line of action at roll position `s` meets the back line
    /// with its back flank at `C - s` (both roll positions fall as the other
    /// rises, at `rb_p` per radian). `C = 2 s_P + t'_p cos(alpha')`, the pitch
    /// point's roll position twice plus the pinion's tooth thickness along the
    /// line, i.e. `t_p cos(alpha) + 2 rb_p (inv(alpha) + alpha')` less the
    /// pinion's normal thinning `pinion_thinning` (m).
    pub fn back_roll_constant(&self, pinion_thinning: f64) -> f64 {
        2.0 * self.pitch_point + self.normal_thickness(&self.pinion) - pinion_thinning
    }
}
