//! Mesh stiffness and damping of spur gear pairs.
//!
//! - [`pem`]: single tooth-pair stiffness `k_t(s)` by the potential energy method
//!   (Hertz, bending, shear and axial energy of both teeth, including the
//!   straight segment between root and base circle where there is one, and the
//!   fillet-foundation flexibility in Sainsot et al.'s form);
//! - [`foundation`]: that term's coefficients, Sainsot's or (the default) a fit
//!   to the project's finite elements;
//! - [`contact`]: the Hertzian term, linear or the load-dependent strip;
//! - [`iso6336`]: ISO 6336-1 method B single and mesh stiffness, the second model
//!   and the sanity reference;
//! - [`mesh`]: the mesh stiffness over the cycle, `k(u) = sum_k w(s_k) k_t(s_k)`,
//!   with the entry/exit smoothing of [`smoothing`], tabulated once and read in
//!   O(1) with per-slot values;
//! - [`damping`]: `c_m = 2 zeta sqrt(k m_e)`.
//!
//! SI units throughout (N/m); ISO figures per unit face width in N/(mm um) where
//! the name says so.

pub mod contact;
pub mod damping;
pub mod foundation;
pub mod iso6336;
pub mod mesh;
pub mod pem;
pub mod quadrature;
pub mod smoothing;
pub mod table;
pub mod tooth;

pub use contact::Hertz;
pub use foundation::FoundationFit;
pub use iso6336::IsoStiffness;
pub use mesh::{Companion, MeshStiffness, MeshValue, StiffnessError, StiffnessModel};
pub use pem::{PairCompliance, PemOptions, PemPair};
pub use tooth::{ConstantSection, ModulusConvention, ToothCompliance, ToothModel};
