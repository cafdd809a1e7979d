//! Geometry and manufacturing errors of involute spur gear pairs.
//!
//! This is the bottom layer of spurdyn. It knows nothing about dynamics: it turns
//! a pair's design data (teeth, module, pressure angle, profile shift, face width)
//! into the quantities every upper layer needs, maps a pinion rotation onto the
//! tooth pairs in contact, and describes what a real gear gets wrong (profile and
//! index errors) as deterministic functions of a seed.
//!
//! All quantities are SI (m, kg, rad) unless a name says otherwise (`_mm`, `_um`):
//! only the ISO 1328 calculator, whose standard is written in mm and µm, works in
//! those units.

pub mod backlash;
pub mod body;
pub mod involute;
pub mod iso1328;
pub mod manufacturing;
pub mod material;
pub mod mesh_map;
pub mod pair;

pub use backlash::Thinning;
pub use body::{BodyShape, GearBody};
pub use manufacturing::{
    GearErrors, GearPhases, Harmonic, IndexError, PairErrors, ProfileError, seeded_phases,
};
pub use material::Material;
pub use mesh_map::{ActiveSlots, MeshMap, MeshPosition, Slot};
pub use pair::{GearGeometry, GeometryError, PairDesign, PairGeometry};
