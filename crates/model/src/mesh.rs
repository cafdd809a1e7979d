//! One mesh of the drive: where it is in its cycle, how stiff it is, what error
//! each tooth pair brings, and the force law with backlash.
//!
//! The force law (per pair, the default): every active slot k is its own contact
//! with clearance `c_k = delta - e_k`; a slot presses when `|c_k| > beta`. The spring
//! part is `F_k = sum k_k f(c_k)` with `f(c) = c - beta` on the drive flank and
//! `c + beta` on the back flank; the damping part is `F_d = 2 zeta sqrt(K_c m_e)
//! delta'` over the stiffness `K_c` of the slots in contact. Damping never exceeds
//! the spring part and the contact never pulls, so the force is continuous at
//! contact onset. The weighted formulation replaces the slots by one spring of
//! stiffness `k(u)` and stiffness-weighted error.

use serde::Serialize;
use spurdyn_geometry::mesh_map::MAX_SLOTS;
use spurdyn_geometry::{MeshMap, MeshPosition};
use spurdyn_scenario::DriveGeometry;
use spurdyn_scenario::resolved::{ContactModel, ErrorsShown};
use spurdyn_stiffness::damping::equivalent_mass;
use spurdyn_stiffness::{Companion, MeshStiffness};

/// The mesh force and what went into it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshForce {
    /// Force along the line of action (N): > 0 drive flank, < 0 back flank.
    pub force: f64,
    /// Total mesh stiffness k(u) (N/m).
    pub stiffness: f64,
    /// Stiffness-weighted composite error e(u) (m).
    pub error: f64,
}

/// What the right-hand side's branch depends on: which stretch of the mesh
/// cycle (between ramp ends) and which slots press on which flank. The
/// integrator ends a step wherever this changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize)]
pub struct Branch {
    /// Cycle times the number of breakpoints plus the stretch inside the cycle.
    pub stretch: i64,
    /// Two bits per slot: 0 free, 1 drive, 2 back.
    pub contacts: u8,
}

impl Branch {
    /// The mesh's contact on this branch: 1 drive flank, 0 separated, -1 back
    /// flank, and 2 for tooth pairs pressing on both flanks at once (errors
    /// beyond the backlash), when the net force's sign may change without any
    /// contact changing.
    pub fn contact(&self) -> i8 {
        const DRIVE: u8 = 0b0101_0101;
        let drive = self.contacts & DRIVE != 0;
        let back = self.contacts & (DRIVE << 1) != 0;
        match (drive, back) {
            (false, false) => 0,
            (true, false) => 1,
            (false, true) => -1,
            (true, true) => 2,
        }
    }
}

/// Per-slot stiffness (N/m) and composite error (m) at one mesh position,
/// slot 0 first, and the number of slots on the path of contact.
type SlotValues = ([f64; MAX_SLOTS], [f64; MAX_SLOTS], usize);

/// The spring part of the force law at one point.
struct Spring {
    /// Spring force (N).
    force: f64,
    /// Stiffness of the slots pressing (per pair) or of the mesh when it presses
    /// (weighted), N/m.
    stiffness: f64,
    /// Total mesh stiffness k(u) (N/m).
    total: f64,
    /// Stiffness-weighted error (m).
    error: f64,
}

/// A mesh of the drive, resolved.
#[derive(Debug, Clone, Serialize)]
pub struct MeshModel {
    /// Mesh position map (with u0, n0).
    #[serde(skip)]
    pub map: MeshMap,
    /// Stiffness over the cycle.
    #[serde(skip)]
    pub stiffness: MeshStiffness,
    /// Cycle-mean stiffness (N/m).
    #[serde(rename = "mean_stiffness_n_per_m")]
    pub mean_stiffness: f64,
    /// Pinion + wheel profile error as a function of the LOA position, a
    /// companion of the stiffness table (read with its stencils where the two
    /// grids coincide).
    #[serde(skip)]
    profile: Companion,
    /// Index error by pinion tooth (m).
    #[serde(skip)]
    index_pinion: Vec<f64>,
    /// Index error by wheel tooth (m).
    #[serde(skip)]
    index_wheel: Vec<f64>,
    /// Half the normal backlash, beta (m).
    #[serde(rename = "half_backlash_m")]
    pub beta: f64,
    /// Equivalent mass along the line of action (kg).
    #[serde(rename = "equivalent_mass_kg")]
    pub equivalent_mass: f64,
    /// Mesh damping ratio.
    pub damping_ratio: f64,
    /// Contact formulation.
    pub contact: ContactModel,
    /// Cycle fractions where a slot crosses a ramp end, ascending in [0, 1).
    #[serde(rename = "breakpoint_fractions")]
    pub breakpoints: Vec<f64>,
}

impl MeshModel {
    /// Mesh `index` (0, 1) of the drive with its `stiffness`; `shown` says
    /// which errors of its pinion and wheel it sees, `inertias` are theirs.
    pub fn new(
        geometry: &DriveGeometry,
        index: usize,
        stiffness: MeshStiffness,
        shown: [ErrorsShown; 2],
        inertias: [f64; 2],
        damping_ratio: f64,
        contact: ContactModel,
    ) -> Self {
        let pair = &geometry.pairs[index];
        let [pinion_shown, wheel_shown] = shown;
        let errors = geometry.pair_errors(index);
        let loa = pair.loa_length;
        let (pe_p, pe_w) = (pinion_shown.profile, wheel_shown.profile);
        let profile = stiffness.companion(|s| {
            let p = if pe_p {
                errors.pinion.profile_at(s)
            } else {
                0.0
            };
            let w = if pe_w {
                errors.wheel.profile_at(loa - s)
            } else {
                0.0
            };
            p + w
        });
        let index_table = |enabled: bool, table: &[f64]| {
            if enabled {
                table.to_vec()
            } else {
                vec![0.0; table.len()]
            }
        };
        let ramp = stiffness.ramp();
        let mut breakpoints: Vec<f64> = [
            0.0,
            ramp,
            pair.contact_end - pair.contact_start - ramp,
            pair.contact_end - pair.contact_start,
        ]
        .iter()
        .map(|d| (d / pair.base_pitch).rem_euclid(1.0))
        .collect();
        breakpoints.sort_by(f64::total_cmp);
        breakpoints.dedup();
        Self {
            map: geometry.maps[index],
            mean_stiffness: stiffness.mean(),
            stiffness,
            profile,
            index_pinion: index_table(pinion_shown.index, &errors.pinion.index_by_tooth),
            index_wheel: index_table(wheel_shown.index, &errors.wheel.index_by_tooth),
            beta: geometry.normal_backlash[index] / 2.0,
            equivalent_mass: equivalent_mass(
                inertias[0],
                inertias[1],
                pair.pinion.base_radius,
                pair.wheel.base_radius,
            ),
            damping_ratio,
            contact,
            breakpoints,
        }
    }

    /// Per-slot stiffness and composite error at `pos`, and the slot count.
    /// The stiffness and the profile error come from one lookup (see
    /// `MeshStiffness::at_with`).
    #[inline]
    fn slots(&self, pos: MeshPosition) -> SlotValues {
        let (value, profile) = self.stiffness.at_with(pos.fraction, &self.profile);
        let teeth = self.map.teeth(pos);
        let mut errors = [0.0; MAX_SLOTS];
        for k in 0..value.count {
            let (pinion, wheel) = teeth[k];
            errors[k] =
                profile[k] + self.index_pinion[pinion as usize] + self.index_wheel[wheel as usize];
        }
        (value.slots, errors, value.count)
    }

    /// Clearance function f(c): the spring's compression beyond the backlash.
    #[inline]
    fn compression(&self, c: f64) -> f64 {
        if c > self.beta {
            c - self.beta
        } else if c < -self.beta {
            c + self.beta
        } else {
            0.0
        }
    }

    /// The spring part of the force law on the slots `(k, e, n)` (of
    /// [`MeshModel::slots`]) for approach `delta`.
    #[inline]
    fn spring(&self, (k, e, n): SlotValues, delta: f64) -> Spring {
        let total: f64 = k[..n].iter().sum();
        let error = if total > 0.0 {
            k[..n].iter().zip(&e[..n]).map(|(k, e)| k * e).sum::<f64>() / total
        } else {
            0.0
        };
        let (force, stiffness) = match self.contact {
            ContactModel::PerPair => {
                let (mut force, mut pressing) = (0.0, 0.0);
                for j in 0..n {
                    let f = self.compression(delta - e[j]);
                    if f != 0.0 {
                        force += k[j] * f;
                        pressing += k[j];
                    }
                }
                (force, pressing)
            }
            ContactModel::Weighted => {
                let f = self.compression(delta - error);
                (total * f, if f != 0.0 { total } else { 0.0 })
            }
        };
        Spring {
            force,
            stiffness,
            total,
            error,
        }
    }

    /// Damping coefficient 2 zeta sqrt(K m_e) of a pressing stiffness K.
    #[inline]
    fn damping(&self, stiffness: f64) -> f64 {
        2.0 * self.damping_ratio * (stiffness * self.equivalent_mass).sqrt()
    }

    /// The mesh force at `pos` for approach `delta` (m) and its rate (m/s).
    #[inline]
    pub fn force(&self, pos: MeshPosition, delta: f64, delta_rate: f64) -> MeshForce {
        let spring = self.spring(self.slots(pos), delta);
        let damping = self.damping(spring.stiffness) * delta_rate;
        MeshForce {
            force: combine(spring.force, damping),
            stiffness: spring.total,
            error: spring.error,
        }
    }

    /// The slopes of the force with respect to the approach and its rate,
    /// `(dF/d delta, dF/d delta')`, on the branch at `pos`, `delta`, `delta_rate`
    /// (the variation of stiffness and error with the position is left out: it
    /// is slow beside the contact's own stiffness).
    pub fn force_slopes(&self, pos: MeshPosition, delta: f64, delta_rate: f64) -> (f64, f64) {
        let Spring {
            force: spring,
            stiffness,
            ..
        } = self.spring(self.slots(pos), delta);
        let c = self.damping(stiffness);
        let damping = c * delta_rate;
        // The branches of `combine`: sum, damping capped at the spring part, or
        // no force at all.
        if spring == 0.0 {
            (0.0, 0.0)
        } else if (spring > 0.0 && damping >= spring) || (spring < 0.0 && damping <= spring) {
            (2.0 * stiffness, 0.0)
        } else if (spring + damping) * spring.signum() <= 0.0 {
            (0.0, 0.0)
        } else {
            (stiffness, c)
        }
    }

    /// The branch of the force law at `pos` and `delta`.
    #[inline]
    pub fn branch(&self, pos: MeshPosition, delta: f64) -> Branch {
        let inside = self
            .breakpoints
            .iter()
            .filter(|b| **b <= pos.fraction)
            .count() as i64;
        let stretch = pos.cycle * self.breakpoints.len() as i64 + inside;
        let (k, e, n) = self.slots(pos);
        let mut contacts = 0u8;
        match self.contact {
            ContactModel::PerPair => {
                for j in 0..n {
                    let bits = flank(k[j], self.compression(delta - e[j]));
                    contacts |= bits << (2 * j);
                }
            }
            ContactModel::Weighted => {
                let spring = self.spring((k, e, n), delta);
                contacts = flank(spring.total, spring.force);
            }
        }
        Branch { stretch, contacts }
    }

    /// The approach `delta` at which the spring part equals `force` at `pos`
    /// (static equilibrium, no damping). At zero force: the drive-flank contact
    /// limit (the tooth pair with the smallest gap just touching).
    pub fn static_approach(&self, pos: MeshPosition, force: f64) -> f64 {
        let (k, e, n) = self.slots(pos);
        let (k, e) = (&k[..n], &e[..n]);
        match self.contact {
            ContactModel::Weighted => {
                let total: f64 = k.iter().sum();
                let error = k.iter().zip(e).map(|(k, e)| k * e).sum::<f64>() / total;
                let flank = if force >= 0.0 { self.beta } else { -self.beta };
                error + flank + force / total
            }
            ContactModel::PerPair => {
                // The spring part is piecewise linear and non-decreasing in delta,
                // with kinks at e_j +- beta: bracket `force` between kinks and solve
                // the linear piece.
                let spring = |delta: f64| {
                    k.iter()
                        .zip(e)
                        .map(|(k, e)| k * self.compression(delta - e))
                        .sum::<f64>()
                };
                let loaded: Vec<usize> = (0..n).filter(|&j| k[j] > 0.0).collect();
                if force == 0.0 {
                    return loaded.iter().map(|&j| e[j]).fold(f64::INFINITY, f64::min) + self.beta;
                }
                let mut kinks: Vec<f64> = loaded
                    .iter()
                    .flat_map(|&j| [e[j] - self.beta, e[j] + self.beta])
                    .collect();
                kinks.sort_by(f64::total_cmp);
                let slope_beyond: f64 = loaded.iter().map(|&j| k[j]).sum();
                let (Some(&first), Some(&last)) = (kinks.first(), kinks.last()) else {
                    // No slot carries stiffness, which only a non-finite
                    // position gives: no equilibrium exists, and the answer
                    // is NaN for the caller to refuse rather than a panic.
                    return f64::NAN;
                };
                if force > spring(last) {
                    return last + (force - spring(last)) / slope_beyond;
                }
                if force < spring(first) {
                    return first + (force - spring(first)) / slope_beyond;
                }
                for pair in kinks.windows(2) {
                    let (a, b) = (pair[0], pair[1]);
                    let (fa, fb) = (spring(a), spring(b));
                    if fb > fa && (fa..=fb).contains(&force) {
                        return a + (force - fa) * (b - a) / (fb - fa);
                    }
                }
                last
            }
        }
    }
}

/// Spring and damping parts combined so that damping never exceeds the spring
/// part and the contact never pulls (docs/model.md, "The dynamic model").
#[inline]
fn combine(spring: f64, damping: f64) -> f64 {
    if spring > 0.0 {
        (spring + damping.min(spring)).max(0.0)
    } else if spring < 0.0 {
        (spring + damping.max(spring)).min(0.0)
    } else {
        0.0
    }
}

/// Two-bit flank code of a slot: only slots that carry stiffness count.
#[inline]
fn flank(stiffness: f64, compression: f64) -> u8 {
    if stiffness <= 0.0 || compression == 0.0 {
        0
    } else if compression > 0.0 {
        1
    } else {
        2
    }
}

#[cfg(test)]
mod tests {
    use super::combine;

    #[test]
    fn combined_force_never_pulls_and_damping_is_capped() {
        assert_eq!(combine(1.0, 0.5), 1.5);
        assert_eq!(combine(1.0, 5.0), 2.0);
        assert_eq!(combine(1.0, -5.0), 0.0);
        assert_eq!(combine(-1.0, -5.0), -2.0);
        assert_eq!(combine(-1.0, 5.0), 0.0);
        assert_eq!(combine(0.0, 5.0), 0.0);
    }
}
