//! The spurdyn scenario: what a user writes to describe a drive and a run.
//!
//! A scenario is TOML. Every key carries its unit in its name unless it is SI
//! (`module_mm`, `normal_backlash_um`, `pressure_angle_deg`, `youngs_modulus_gpa`);
//! the conversion to SI happens once, in [`resolve`]. A file starts from a base
//! (`base = "paper-baseline"` unless it says otherwise) and overrides keys of it:
//! tables merge key by key, and a table whose `kind` differs from the base's is
//! replaced whole, so switching a load from constant to sine does not drag the
//! constant load's keys along. Unknown keys are errors, and every error names the
//! key (`gear2.teeth`), for a value out of range the range, and where the key was
//! written: `my.toml:12:`, `preset paper-baseline:` or `--set gear2.teeth=3:`.
//!
//! [`commented_scenario`] writes a preset out with every key's unit and meaning
//! (`spurdyn init`); every key is declared once, with its unit, range and
//! meaning, in the [`schema`].
//!
//! Later layers read the typed [`Scenario`] and extend it with their own sections;
//! the format is meant to grow by adding keys, never by changing their meaning.

mod commented;
pub mod edit;
mod error;
pub mod format;
mod keypath;
mod merge;
mod presets;
mod provenance;
pub mod resolve;
pub mod resolved;
pub mod schema;
mod validate;

pub use commented::commented_scenario;
pub use edit::{Edit, Value};
pub use error::ScenarioError;
pub use format::Scenario;
pub use merge::ROOT_PRESET;
pub use presets::{PRESETS, preset_text};
pub use resolve::{DriveGeometry, PairStiffness, ResolvedGear, StiffnessTerms};
pub use resolved::ResolvedDrive;
