//! One mesh of the drive: where it is in its cycle, how stiff it is, what error
//! each tooth pair brings, and the force law with backlash, on both sides.
//!
//! A pair meshes on two sides. The drive flanks touch along the drive line of
//! action n, the back flanks (after a torque reversal, or when the errors leave
//! no free play) along the back line n', the mirror of n about the line of
//! centres. Each side has its own approach (`delta` along n, `delta'` along n'),
//! its own slots (the back map of [`MeshMap`]) and its own errors: the drive
//! slots' `e_k` (drive-flank profile errors plus index errors), the back slots'
//! `e'_j` (back-flank profile errors minus index errors).
//!
//! The force law (per pair, the default): drive slot k presses when `c_k = delta
//! - e_k > beta`, back slot j when `c'_j = delta' + e'_j < -beta`. Per side, the
//! spring part is the sum of `k (c - beta)` (drive, >= 0) or `k (c' + beta)`
//! (back, <= 0) over its slots in contact, the damping part `2 zeta sqrt(K_c m_e)`
//! times that side's approach rate over the stiffness `K_c` of its slots in
//! contact. Damping never exceeds the spring part and the contact never pulls,
//! so the force is continuous at contact onset. The weighted formulation
//! replaces each side's slots by one spring of stiffness `k(u)` and
//! stiffness-weighted error. The back side is the drive side's law applied to
//! `-delta'` and `e'`, its force negated: one law, written once.

use serde::Serialize;
use spurdyn_geometry::mesh_map::MAX_SLOTS;
use spurdyn_geometry::{MeshMap, MeshPosition};
use spurdyn_scenario::DriveGeometry;
use spurdyn_scenario::resolved::{ContactModel, ErrorsShown};
use spurdyn_stiffness::damping::equivalent_mass;
use spurdyn_stiffness::{Companion, MeshStiffness};

/// A quantity of each side of a mesh.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize)]
pub struct Sides<T> {
    /// The drive flanks (the pinion's leading faces), along n.
    pub drive: T,
    /// The back flanks, along n'.
    pub back: T,
}

/// The mesh force and what went into it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshForce {
    /// Net force on the wheel's rotation, `F + F'` (N): > 0 drive flank,
    /// < 0 back flank.
    pub force: f64,
    /// Each side's force (N): the drive force `F >= 0` along n, the back
    /// force `F' <= 0` along n'.
    pub sides: Sides<f64>,
    /// While both sides press at once (the pair binds): the overlap the two
    /// contacts take up elastically, the deepest drive slot's compression
    /// plus the deepest back slot's (m); 0 otherwise.
    pub interference: f64,
}

impl MeshForce {
    /// The internal force of a binding pair, `min(F, -F')` (N): what the two
    /// sides press against each other beyond what the pair transmits; 0
    /// unless both sides carry.
    pub fn binding_force(&self) -> f64 {
        self.sides.drive.min(-self.sides.back).max(0.0)
    }
}

/// What the right-hand side's branch depends on: which stretch of the mesh
/// cycle (between ramp ends) each side is on and which slots press. The
/// integrator ends a step wherever this changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize)]
pub struct Branch {
    /// Drive side: cycle times the number of breakpoints plus the stretch
    /// inside the cycle.
    pub stretch: i64,
    /// The same of the back side, on its own (backwards-running) cycle, while
    /// a back slot presses; [`Branch::FREE`] otherwise. A back slot crossing a
    /// ramp end moves no force while none presses, so it ends no step: a drive
    /// that never touches its back flanks is stepped as if it had none.
    pub back_stretch: i64,
    /// One bit per slot in contact: drive slots in bits 0-3, back slots in
    /// bits 4-7.
    pub contacts: u8,
}

/// The bits of [`Branch::contacts`] that hold the drive slots.
const DRIVE_BITS: u8 = 0x0F;

impl Branch {
    /// The back stretch of a branch on which no back slot presses.
    pub const FREE: i64 = i64::MIN;

    /// The mesh's contact on this branch: 1 drive flank, 0 separated, -1 back
    /// flank, and 2 for slots of both sides pressing at once (the pair
    /// binds), when the net force's sign may change without any contact
    /// changing.
    pub fn contact(&self) -> i8 {
        let drive = self.contacts & DRIVE_BITS != 0;
        let back = self.contacts & !DRIVE_BITS != 0;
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

/// The spring part of one side's law at one point, in the drive side's
/// sense (compression and force >= 0).
#[derive(Clone, Copy)]
struct Spring {
    /// Spring force (N), >= 0.
    force: f64,
    /// Stiffness of the slots pressing (per pair) or of the mesh when it presses
    /// (weighted), N/m.
    stiffness: f64,
    /// Total mesh stiffness k(u) (N/m).
    total: f64,
    /// Stiffness-weighted error (m).
    error: f64,
    /// The deepest compression beyond the backlash (m), 0 when none presses.
    deepest: f64,
    /// One bit per slot pressing.
    pressing: u8,
    /// Elastic energy stored, `sum k c^2 / 2` (J).
    energy: f64,
}

/// A mesh of the drive, resolved.
#[derive(Debug, Clone, Serialize)]
pub struct MeshModel {
    /// Mesh position maps of both sides (with u0, n0 and the back flanks'
    /// roll constant).
    pub map: MeshMap,
    /// Stiffness over the cycle (the same tooth-pair stiffness on both sides:
    /// the teeth are symmetric).
    #[serde(skip)]
    pub stiffness: MeshStiffness,
    /// Cycle-mean stiffness (N/m).
    #[serde(rename = "mean_stiffness_n_per_m")]
    pub mean_stiffness: f64,
    /// Pinion + wheel drive-flank profile error as a function of the LOA
    /// position, a companion of the stiffness table (read with its stencils
    /// where the two grids coincide).
    #[serde(skip)]
    profile: Companion,
    /// The same of the back flanks, along the back line.
    #[serde(skip)]
    back_profile: Companion,
    /// Floors under `profile` and `back_profile` at each slot, by bin of the
    /// side's cycle fraction ([`FLOOR_BINS`] bins): with the teeth's index
    /// errors they bound every slot's error from below, so a side whose
    /// approach cannot reach it is known to be free without reading the
    /// tables (the drive side is free while the pair is in its backlash or on
    /// its back flanks, the back side most of the rest). Exact: a free side
    /// is free either way.
    #[serde(skip)]
    floors: Sides<Vec<[f64; MAX_SLOTS]>>,
    /// Start and end of the path of contact and the base pitch (m).
    #[serde(skip)]
    path: [f64; 3],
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
    /// Cycle fractions where a slot crosses a ramp end, ascending in [0, 1)
    /// (on either side's own cycle).
    #[serde(rename = "breakpoint_fractions")]
    pub breakpoints: Vec<f64>,
    /// The back line of action in the gear's (x, y) frame, `n' = (sin 2 alpha',
    /// cos 2 alpha')`; the drive line is y.
    #[serde(rename = "back_line_xy")]
    pub back_line: [f64; 2],
}

impl Spring {
    /// A side with no slot pressing, its tables not read (its total and
    /// weighted error, which only the drive side reports, left at 0).
    const FREE: Self = Self {
        force: 0.0,
        stiffness: 0.0,
        total: 0.0,
        error: 0.0,
        deepest: 0.0,
        pressing: 0,
        energy: 0.0,
    };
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
        let shown_or_zero = |shown: bool, value: f64| if shown { value } else { 0.0 };
        let profile = stiffness.companion(|s| {
            shown_or_zero(pe_p, errors.pinion.profile_at(s))
                + shown_or_zero(pe_w, errors.wheel.profile_at(loa - s))
        });
        let back_profile = stiffness.companion(|s| {
            shown_or_zero(pe_p, errors.pinion.back_profile_at(s))
                + shown_or_zero(pe_w, errors.wheel.back_profile_at(loa - s))
        });
        let path = [pair.contact_start, pair.contact_end, pair.base_pitch];
        let floors = Sides {
            drive: floor_under(&profile, path),
            back: floor_under(&back_profile, path),
        };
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
        let twice_working = 2.0 * pair.working_pressure_angle;
        Self {
            map: geometry.maps[index],
            mean_stiffness: stiffness.mean(),
            stiffness,
            profile,
            back_profile,
            floors,
            path,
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
            back_line: [twice_working.sin(), twice_working.cos()],
        }
    }

    /// The pair's force vector on its wheel, `G = F n + F' n'`, (x, y) in
    /// the gear's frame, from each side's force `force` (N); the pinion takes
    /// `-G`.
    #[inline]
    pub fn force_vector(&self, force: Sides<f64>) -> [f64; 2] {
        let [nx, ny] = self.back_line;
        [nx * force.back, force.drive + ny * force.back]
    }

    /// Both sides' positions at pinion angle `reference + offset` (the parts
    /// kept apart, see [`MeshMap::position_offset`]).
    #[inline]
    pub fn positions(&self, reference: f64, offset: f64) -> Sides<MeshPosition> {
        let (drive, back) = self.map.positions_offset(reference, offset);
        Sides { drive, back }
    }

    /// Per-slot stiffness and composite error of the drive slots at `pos`,
    /// and the slot count.
    #[inline]
    fn drive_slots(&self, pos: MeshPosition) -> SlotValues {
        self.side_slots(pos, &self.profile, &self.map.teeth(pos), 1.0)
    }

    /// The same of the back slots at back position `pos`: back-flank profile
    /// errors, index errors with the opposite sign.
    #[inline]
    fn back_slots(&self, pos: MeshPosition) -> SlotValues {
        self.side_slots(pos, &self.back_profile, &self.map.back_teeth(pos), -1.0)
    }

    /// One side's slots at its position `pos` holding `teeth`: the stiffness
    /// and the side's profile error from one lookup (see
    /// `MeshStiffness::at_with`), the teeth's index errors added with
    /// `index_sign` (+1 drive, -1 back: a lagging tooth opens its drive gap
    /// and closes its back one).
    #[inline]
    fn side_slots(
        &self,
        pos: MeshPosition,
        profile: &Companion,
        teeth: &[(u32, u32); MAX_SLOTS],
        index_sign: f64,
    ) -> SlotValues {
        let (value, profile) = self.stiffness.at_with(pos.fraction, profile);
        let mut errors = [0.0; MAX_SLOTS];
        for k in 0..value.count {
            let (pinion, wheel) = teeth[k];
            errors[k] = profile[k]
                + index_sign * self.index_pinion[pinion as usize]
                + index_sign * self.index_wheel[wheel as usize];
        }
        (value.slots, errors, value.count)
    }

    /// The spring part of one side on the slots `(k, e, n)` for approach
    /// `approach`, in the drive side's sense: a slot presses when `approach -
    /// e > beta` (the back side passes `-delta'` and its `e'`).
    #[inline]
    fn spring(&self, (k, e, n): SlotValues, approach: f64) -> Spring {
        let total: f64 = k[..n].iter().sum();
        let error = if total > 0.0 {
            k[..n].iter().zip(&e[..n]).map(|(k, e)| k * e).sum::<f64>() / total
        } else {
            0.0
        };
        let mut spring = Spring {
            total,
            error,
            ..Spring::FREE
        };
        match self.contact {
            ContactModel::PerPair => {
                for j in 0..n {
                    let compression = approach - e[j] - self.beta;
                    if compression > 0.0 && k[j] > 0.0 {
                        spring.force += k[j] * compression;
                        spring.stiffness += k[j];
                        spring.deepest = spring.deepest.max(compression);
                        spring.pressing |= 1 << j;
                        spring.energy += 0.5 * k[j] * compression * compression;
                    }
                }
            }
            ContactModel::Weighted => {
                let compression = approach - error - self.beta;
                if compression > 0.0 && total > 0.0 {
                    spring.force = total * compression;
                    spring.stiffness = total;
                    spring.deepest = compression;
                    spring.pressing = 1;
                    spring.energy = 0.5 * total * compression * compression;
                }
            }
        }
        spring
    }

    /// Both sides' springs at `pos` for approaches `delta`, each in the drive
    /// side's sense. A side's tables are read only where one of its slots may
    /// press (see `floors`).
    #[inline]
    fn springs(&self, pos: Sides<MeshPosition>, delta: Sides<f64>) -> Sides<Spring> {
        let teeth = self.map.teeth(pos.drive);
        let drive = if self.may_press(&self.floors.drive, pos.drive, &teeth, 1.0, delta.drive) {
            self.spring(self.drive_slots(pos.drive), delta.drive)
        } else {
            Spring::FREE
        };
        let teeth = self.map.back_teeth(pos.back);
        let back = if self.may_press(&self.floors.back, pos.back, &teeth, -1.0, -delta.back) {
            self.spring(self.back_slots(pos.back), -delta.back)
        } else {
            Spring::FREE
        };
        Sides { drive, back }
    }

    /// Whether any slot of a side at its position `pos` holding `teeth` may
    /// press at approach `approach` (in the drive side's sense): its error's
    /// floor (the profile floor of its bin plus the teeth's index errors
    /// times `index_sign`, +1 on the drive side, -1 on the back side) leaves
    /// it less than the half backlash of clearance.
    #[inline]
    fn may_press(
        &self,
        floors: &[[f64; MAX_SLOTS]],
        pos: MeshPosition,
        teeth: &[(u32, u32); MAX_SLOTS],
        index_sign: f64,
        approach: f64,
    ) -> bool {
        let [start, end, pitch] = self.path;
        let bin = ((pos.fraction * FLOOR_BINS as f64) as usize).min(FLOOR_BINS - 1);
        let floor = &floors[bin];
        for (j, &(pinion, wheel)) in teeth.iter().enumerate() {
            if start + (pos.fraction + j as f64) * pitch > end {
                break;
            }
            let index = self.index_pinion[pinion as usize] + self.index_wheel[wheel as usize];
            if approach - (floor[j] + index_sign * index) - self.beta > 0.0 {
                return true;
            }
        }
        false
    }

    /// The drive side's total mesh stiffness k(u) (N/m) and stiffness-weighted
    /// composite error e(u) (m) at drive position `pos`: what a sample
    /// reports of the mesh, read apart from the force (which leaves a free
    /// side's tables unread).
    pub fn drive_values(&self, pos: MeshPosition) -> (f64, f64) {
        let spring = self.spring(self.drive_slots(pos), f64::NEG_INFINITY);
        (spring.total, spring.error)
    }

    /// Damping coefficient 2 zeta sqrt(K m_e) of a pressing stiffness K.
    #[inline]
    fn damping(&self, stiffness: f64) -> f64 {
        2.0 * self.damping_ratio * (stiffness * self.equivalent_mass).sqrt()
    }

    /// The mesh force at `pos` for approaches `delta` (m) and their rates (m/s).
    #[inline]
    pub fn force(
        &self,
        pos: Sides<MeshPosition>,
        delta: Sides<f64>,
        delta_rate: Sides<f64>,
    ) -> MeshForce {
        self.force_of(self.springs(pos, delta), delta_rate)
    }

    /// The mesh force and the branch at the same point, from one evaluation
    /// of the springs (an integrator needs both at a step's end).
    #[inline]
    pub fn force_and_branch(
        &self,
        pos: Sides<MeshPosition>,
        delta: Sides<f64>,
        delta_rate: Sides<f64>,
    ) -> (MeshForce, Branch) {
        let springs = self.springs(pos, delta);
        (
            self.force_of(springs, delta_rate),
            self.branch_of(pos, springs),
        )
    }

    /// The force of the sides' springs with their damping at `delta_rate`.
    #[inline]
    fn force_of(&self, springs: Sides<Spring>, delta_rate: Sides<f64>) -> MeshForce {
        let Sides { drive, back } = springs;
        let drive_force = combine(
            drive.force,
            self.damping(drive.stiffness) * delta_rate.drive,
        );
        let back_force = -combine(back.force, self.damping(back.stiffness) * -delta_rate.back);
        let binding = drive.force > 0.0 && back.force > 0.0;
        MeshForce {
            force: drive_force + back_force,
            sides: Sides {
                drive: drive_force,
                back: back_force,
            },
            interference: if binding {
                drive.deepest + back.deepest
            } else {
                0.0
            },
        }
    }

    /// The slopes of each side's force with respect to its own approach and
    /// its rate, `(dF/d delta, dF/d delta')`, on the branch at `pos`, `delta`,
    /// `delta_rate` (the variation of stiffness and error with the position is
    /// left out: it is slow beside the contact's own stiffness).
    pub fn force_slopes(
        &self,
        pos: Sides<MeshPosition>,
        delta: Sides<f64>,
        delta_rate: Sides<f64>,
    ) -> Sides<(f64, f64)> {
        let springs = self.springs(pos, delta);
        // The back side's law is the drive side's in -delta': F'(delta') =
        // -F(-delta'), so its slopes are the drive law's at the mirrored point.
        Sides {
            drive: self.slopes(&springs.drive, delta_rate.drive),
            back: self.slopes(&springs.back, -delta_rate.back),
        }
    }

    /// The slopes of [`combine`] on `spring` with approach rate `rate`: sum,
    /// damping capped at the spring part, or no force at all.
    fn slopes(&self, spring: &Spring, rate: f64) -> (f64, f64) {
        let c = self.damping(spring.stiffness);
        let damping = c * rate;
        if spring.force == 0.0 {
            (0.0, 0.0)
        } else if damping >= spring.force {
            (2.0 * spring.stiffness, 0.0)
        } else if spring.force + damping <= 0.0 {
            (0.0, 0.0)
        } else {
            (spring.stiffness, c)
        }
    }

    /// The branch of the force law at `pos` and `delta`.
    #[inline]
    pub fn branch(&self, pos: Sides<MeshPosition>, delta: Sides<f64>) -> Branch {
        self.branch_of(pos, self.springs(pos, delta))
    }

    /// The branch at `pos` with the sides' springs there.
    #[inline]
    fn branch_of(&self, pos: Sides<MeshPosition>, springs: Sides<Spring>) -> Branch {
        let stretch = |p: MeshPosition| {
            let inside = self
                .breakpoints
                .iter()
                .filter(|b| **b <= p.fraction)
                .count() as i64;
            p.cycle * self.breakpoints.len() as i64 + inside
        };
        Branch {
            stretch: stretch(pos.drive),
            back_stretch: if springs.back.pressing == 0 {
                Branch::FREE
            } else {
                stretch(pos.back)
            },
            contacts: springs.drive.pressing | springs.back.pressing << 4,
        }
    }

    /// The approach at which one side's spring part (in the drive side's
    /// sense) equals `force >= 0` on the slots `(k, e, n)`, no damping; at
    /// zero force, the contact limit (the slot with the smallest gap just
    /// touching). NaN when no slot carries stiffness (only a non-finite
    /// position gives that), for the caller to refuse rather than a panic.
    fn pressing_approach(&self, (k, e, n): SlotValues, force: f64) -> f64 {
        let (k, e) = (&k[..n], &e[..n]);
        match self.contact {
            ContactModel::Weighted => {
                let total: f64 = k.iter().sum();
                let error = k.iter().zip(e).map(|(k, e)| k * e).sum::<f64>() / total;
                error + self.beta + force / total
            }
            ContactModel::PerPair => {
                // The spring part is piecewise linear and non-decreasing, with
                // kinks where a slot starts to press, at e_j + beta: walk the
                // kinks upwards until the force is reached.
                let mut kinks: Vec<(f64, f64)> = (0..n)
                    .filter(|&j| k[j] > 0.0)
                    .map(|j| (e[j] + self.beta, k[j]))
                    .collect();
                kinks.sort_by(|a, b| a.0.total_cmp(&b.0));
                let Some(&(first, _)) = kinks.first() else {
                    return f64::NAN;
                };
                let (mut at, mut spring, mut slope) = (first, 0.0, 0.0);
                for &(kink, stiffness) in &kinks {
                    let reached = spring + slope * (kink - at);
                    if slope > 0.0 && reached >= force {
                        break;
                    }
                    (at, spring) = (kink, reached);
                    slope += stiffness;
                }
                at + (force - spring) / slope
            }
        }
    }

    /// The drive side's approach at which its spring part carries `force >= 0`
    /// at drive position `pos` (static equilibrium, no damping).
    pub fn static_drive_approach(&self, pos: MeshPosition, force: f64) -> f64 {
        self.pressing_approach(self.drive_slots(pos), force)
    }

    /// The back side's approach `delta'` at which its spring part carries
    /// `force <= 0` at back position `pos`.
    pub fn static_back_approach(&self, pos: MeshPosition, force: f64) -> f64 {
        -self.pressing_approach(self.back_slots(pos), -force)
    }

    /// The normal backlash at which this pair's errors leave free play at
    /// every mesh position (m), 0 when any backlash does: the largest
    /// `-(min_k e_k + min_j e'_j)` over the slots carrying stiffness, the
    /// drive and the back slots that would touch first, swept over a hunting
    /// period (every pinion tooth against every wheel tooth) at 64 points a
    /// mesh cycle. Rigid bodies, no load: the geometry of the errors alone.
    pub fn unbinding_backlash(&self, teeth: [u32; 2]) -> f64 {
        const PER_CYCLE: u64 = 64;
        let hunting = u64::from(teeth[0] / gcd(teeth[0], teeth[1]) * teeth[1]);
        let pitch = std::f64::consts::TAU / f64::from(teeth[0]);
        let smallest = |(k, e, n): SlotValues| {
            (0..n)
                .filter(|&j| k[j] > 0.0)
                .map(|j| e[j])
                .fold(f64::INFINITY, f64::min)
        };
        let mut worst = 0.0f64;
        for i in 0..hunting * PER_CYCLE {
            let theta = pitch * i as f64 / PER_CYCLE as f64;
            let pos = self.positions(theta, 0.0);
            let play = smallest(self.drive_slots(pos.drive)) + smallest(self.back_slots(pos.back));
            if play.is_finite() {
                worst = worst.max(-play);
            }
        }
        worst
    }

    /// Each side's spring part, pressing stiffness and elastic energy
    /// (static, no damping) at `pos` for approaches `delta`: `(F, K, V)` with
    /// `F' <= 0` on the back side.
    pub fn static_springs(
        &self,
        pos: Sides<MeshPosition>,
        delta: Sides<f64>,
    ) -> Sides<(f64, f64, f64)> {
        let Sides { drive, back } = self.springs(pos, delta);
        Sides {
            drive: (drive.force, drive.stiffness, drive.energy),
            back: (-back.force, back.stiffness, back.energy),
        }
    }
}

/// Bins of the cycle fraction the back profile's floor is kept in.
const FLOOR_BINS: usize = 256;

/// The floor under `companion` at each slot over each of [`FLOOR_BINS`] bins
/// of the cycle fraction: its least value at 33 points of the bin where the
/// slot is on the path of contact, less 1 nm. The interpolated table is
/// smooth at this scale (between neighbouring points a profile error's
/// curvature moves it by picometres), so the floor is a bound with three
/// orders of margin; the slot's index errors are added exactly where it is
/// read.
fn floor_under(companion: &Companion, [start, end, pitch]: [f64; 3]) -> Vec<[f64; MAX_SLOTS]> {
    const POINTS: usize = 33;
    const MARGIN: f64 = 1e-9;
    (0..FLOOR_BINS)
        .map(|bin| {
            std::array::from_fn(|j| {
                (0..POINTS)
                    .map(|i| (bin as f64 + i as f64 / (POINTS - 1) as f64) / FLOOR_BINS as f64)
                    .map(|fraction| start + (fraction + j as f64) * pitch)
                    .filter(|&s| s <= end)
                    .map(|s| companion.at(s))
                    .fold(f64::INFINITY, f64::min)
                    - MARGIN
            })
        })
        .collect()
}

/// Greatest common divisor.
fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 { a } else { gcd(b, a % b) }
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
