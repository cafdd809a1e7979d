//! Mesh stiffness over the mesh cycle: the sum over the active slots of the
//! smoothed single-pair stiffness, `k(u) = sum_k w(s_k) k_t(s_k)`, with the
//! per-slot values the per-pair contact model needs.
//!
//! Everything expensive happens once, at construction: the potential-energy
//! `k_t(s)` is tabulated over the path of contact and the cycle mean integrated.
//! A lookup is then a handful of multiplications per slot.

use serde::{Deserialize, Serialize};
use spurdyn_geometry::PairGeometry;
use spurdyn_geometry::mesh_map::MAX_SLOTS;

use crate::pem::PemPair;
use crate::quadrature::integrate;
use crate::smoothing::Smoothing;
use crate::table::Table;

/// Which single-pair stiffness the mesh is built from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StiffnessModel {
    /// Potential energy method (tabulated k_t(s)).
    Pem,
    /// ISO 6336-1 method B: each slot in contact carries `c_gamma_alpha b / eps`.
    Iso6336,
    /// A constant total `k` (shared among slots by their weights), for tests.
    Constant,
}

/// The mesh stiffness at one mesh position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshValue {
    /// Total `k(u)` (N/m).
    pub total: f64,
    /// Per-slot stiffness `w(s_k) k_t(s_k)`, slot 0 first (N/m).
    pub slots: [f64; MAX_SLOTS],
    /// Number of slots on the path of contact.
    pub count: usize,
}

/// Single-pair stiffness as a function of the LOA position.
#[derive(Debug, Clone, PartialEq, Serialize)]
enum SinglePair {
    Table(Table),
    Uniform(f64),
}

impl SinglePair {
    #[inline]
    fn at(&self, s: f64) -> f64 {
        match self {
            SinglePair::Table(t) => t.at(s),
            SinglePair::Uniform(k) => *k,
        }
    }
}

/// The mesh stiffness of one pair, ready for O(1) lookup.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshStiffness {
    /// Model it was built from.
    pub model: StiffnessModel,
    contact_start: f64,
    contact_end: f64,
    base_pitch: f64,
    smoothing: Smoothing,
    single: SinglePair,
    mean: f64,
}

/// A function of the LOA position tabulated alongside a mesh stiffness (the
/// dynamic model's profile error), read at every slot by
/// [`MeshStiffness::at_with`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Companion {
    table: Table,
    /// `table` is on the single-pair stiffness table's grid: one stencil
    /// serves both.
    shared: bool,
}

impl Companion {
    /// The value at LOA position `s`.
    pub fn at(&self, s: f64) -> f64 {
        self.table.at(s)
    }

    /// The table it reads.
    pub fn table(&self) -> &Table {
        &self.table
    }
}

/// A slot's stiffness from its weight `w` and single-pair stiffness `k_t`,
/// which is not read where the weight vanishes.
#[inline]
fn weighted(w: f64, k_t: impl FnOnce() -> f64) -> f64 {
    if w == 0.0 { 0.0 } else { w * k_t() }
}

/// Why a mesh stiffness cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StiffnessError {
    /// The ramp does not fit on the path of contact.
    #[error(
        "entry_smoothing = {value} base pitches is out of range: allowed 0 to {max:.4} (half the path of contact)"
    )]
    Smoothing {
        /// The value given, in base pitches.
        value: f64,
        /// The largest that fits.
        max: f64,
    },
    /// A constant stiffness that is not positive.
    #[error("constant mesh stiffness {0} N/m must be positive and finite")]
    Constant(f64),
}

impl MeshStiffness {
    fn build(
        pair: &PairGeometry,
        entry_smoothing: f64,
        model: StiffnessModel,
        single: SinglePair,
    ) -> Result<Self, StiffnessError> {
        let max = pair.contact_ratio / 2.0;
        if !(0.0..=max).contains(&entry_smoothing) {
            return Err(StiffnessError::Smoothing {
                value: entry_smoothing,
                max,
            });
        }
        let smoothing = Smoothing::new(
            pair.contact_start,
            pair.contact_end,
            entry_smoothing * pair.base_pitch,
        );
        let mut mesh = Self {
            model,
            contact_start: pair.contact_start,
            contact_end: pair.contact_end,
            base_pitch: pair.base_pitch,
            smoothing,
            single,
            mean: 0.0,
        };
        // Over one cycle the slots sweep the path of contact exactly once, so the
        // cycle mean of k(u) is the path integral of w k_t over one base pitch.
        // Integrate piecewise between the weight's kinks.
        let [a, b, c, d] = smoothing.breakpoints();
        let f = |s: f64| mesh.slot(s);
        mesh.mean =
            (integrate(f, a, b) + integrate(f, b, c) + integrate(f, c, d)) / pair.base_pitch;
        Ok(mesh)
    }

    /// Potential-energy mesh stiffness of `pair`, with ramps of
    /// `entry_smoothing` base pitches.
    pub fn pem(
        pair: &PairGeometry,
        pem: &PemPair,
        entry_smoothing: f64,
    ) -> Result<Self, StiffnessError> {
        let table = Table::new(|s| pem.stiffness(s), pair.contact_start, pair.contact_end);
        Self::build(
            pair,
            entry_smoothing,
            StiffnessModel::Pem,
            SinglePair::Table(table),
        )
    }

    /// ISO 6336 rectangular-wave mesh stiffness: each slot carries
    /// `mesh_stiffness / eps`, so the cycle mean is `mesh_stiffness` without
    /// smoothing.
    pub fn iso6336(
        pair: &PairGeometry,
        mesh_stiffness: f64,
        entry_smoothing: f64,
    ) -> Result<Self, StiffnessError> {
        let per_slot = mesh_stiffness / pair.contact_ratio;
        Self::build(
            pair,
            entry_smoothing,
            StiffnessModel::Iso6336,
            SinglePair::Uniform(per_slot),
        )
    }

    /// A constant total stiffness `k`, shared among the active slots in
    /// proportion to their weights (the ramps still decide which slot carries it).
    pub fn constant(
        pair: &PairGeometry,
        k: f64,
        entry_smoothing: f64,
    ) -> Result<Self, StiffnessError> {
        if !(k.is_finite() && k > 0.0) {
            return Err(StiffnessError::Constant(k));
        }
        let mut mesh = Self::build(
            pair,
            entry_smoothing,
            StiffnessModel::Constant,
            SinglePair::Uniform(k),
        )?;
        mesh.mean = k;
        Ok(mesh)
    }

    /// The smoothed single-slot stiffness `w(s) k_t(s)` of a slot at LOA position
    /// `s` (for the constant model, the weight times `k`).
    #[inline]
    pub fn slot(&self, s: f64) -> f64 {
        weighted(self.smoothing.weight(s), || self.single.at(s))
    }

    /// The unsmoothed single-pair stiffness `k_t(s)` (N/m).
    pub fn single_pair(&self, s: f64) -> f64 {
        self.single.at(s)
    }

    /// The mesh stiffness at cycle fraction `fraction` in `[0, 1)`.
    #[inline]
    pub fn at(&self, fraction: f64) -> MeshValue {
        self.sum_slots(fraction, |_, s| self.slot(s))
    }

    /// `f` tabulated over the path of contact (refined on its own, as
    /// [`Table::new`] does) as a [`Companion`] of this stiffness. Where it
    /// lands on the single-pair table's grid (the presets' profile errors do,
    /// at 256 intervals), [`MeshStiffness::at_with`] reads both with one
    /// stencil; the values are those of separate lookups either way.
    pub fn companion(&self, f: impl Fn(f64) -> f64) -> Companion {
        let table = Table::new(f, self.contact_start, self.contact_end);
        let shared = matches!(&self.single, SinglePair::Table(t) if t.grid() == table.grid());
        Companion { table, shared }
    }

    /// The mesh stiffness at cycle fraction `fraction` and `companion` at each
    /// slot's position (slot 0 first, zero beyond the count): the same values
    /// as [`MeshStiffness::at`] and [`Companion::at`], with one interpolation
    /// stencil per slot for both when they share a grid.
    #[inline]
    pub fn at_with(&self, fraction: f64, companion: &Companion) -> (MeshValue, [f64; MAX_SLOTS]) {
        let mut values = [0.0; MAX_SLOTS];
        let mesh = self.sum_slots(fraction, |k, s| match &self.single {
            SinglePair::Table(t) if companion.shared => {
                let stencil = t.grid().stencil(s);
                values[k] = companion.table.read(&stencil);
                weighted(self.smoothing.weight(s), || t.read(&stencil))
            }
            _ => {
                values[k] = companion.table.at(s);
                self.slot(s)
            }
        });
        (mesh, values)
    }

    /// The slots' stiffness `slot(k, s)` at `fraction`, summed (and, for the
    /// constant model, scaled to the constant total).
    #[inline]
    fn sum_slots(&self, fraction: f64, mut slot: impl FnMut(usize, f64) -> f64) -> MeshValue {
        let mut out = MeshValue::default();
        for k in 0..MAX_SLOTS {
            let s = self.contact_start + (fraction + k as f64) * self.base_pitch;
            if s > self.contact_end {
                break;
            }
            out.slots[k] = slot(k, s);
            out.total += out.slots[k];
            out.count = k + 1;
        }
        if self.model == StiffnessModel::Constant && out.total > 0.0 {
            let scale = self.mean / out.total;
            out.slots.iter_mut().for_each(|k| *k *= scale);
            out.total = self.mean;
        }
        out
    }

    /// Cycle mean of `k(u)` (N/m).
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// Roll length of the entry/exit ramps (m).
    pub fn ramp(&self) -> f64 {
        self.smoothing.ramp
    }

    /// Grid intervals and worst check error of the PEM table, if there is one.
    pub fn table_resolution(&self) -> Option<(usize, f64)> {
        match &self.single {
            SinglePair::Table(t) => Some((t.intervals(), t.max_relative_error)),
            SinglePair::Uniform(_) => None,
        }
    }
}
