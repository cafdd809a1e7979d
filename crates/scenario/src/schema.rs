//! The key schema: every scenario key declared once, with its type and unit,
//! its allowed range, what leaving it out means and what it is.
//!
//! Everything users are told about a key comes from here: the range checks of
//! [`Scenario::validate`](crate::Scenario::validate) and their messages,
//! `spurdyn init`'s comments, the page `docs/scenario-keys.md`
//! ([`markdown`]) and the `min`/`max` of FMU parameters that map to a key
//! ([`key`] is `const`, so a variable table can read a range at compile
//! time). A test walks every key of scenarios of every `kind` and fails on a
//! key without an entry, so a key cannot be added to
//! [`format`](crate::format) without being declared here.
//!
//! The order of the entries is the order `spurdyn init` prints the keys in.

use std::fmt;

/// The values a numeric key may take. Every real value must also be finite;
/// checks between keys (`run.settle_s` below `run.t_end_s`) are in `validate.rs`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// Not a number (text, choice, true/false, table), or an integer whose
    /// type bounds it.
    Any,
    /// Any finite number.
    Finite,
    /// Greater than the bound.
    Above(f64),
    /// The bound or greater.
    AtLeast(f64),
    /// From the first bound to the second, both included.
    Closed(f64, f64),
    /// Greater than the first bound, at most the second.
    AboveTo(f64, f64),
    /// From the first bound (included) to the second (excluded).
    HalfOpen(f64, f64),
}

impl Range {
    /// Whether `x` is allowed.
    pub fn admits(self, x: f64) -> bool {
        x.is_finite()
            && match self {
                Range::Any | Range::Finite => true,
                Range::Above(lo) => x > lo,
                Range::AtLeast(lo) => x >= lo,
                Range::Closed(lo, hi) => lo <= x && x <= hi,
                Range::AboveTo(lo, hi) => lo < x && x <= hi,
                Range::HalfOpen(lo, hi) => lo <= x && x < hi,
            }
    }

    /// The lower and upper bounds (included or not), each divided by
    /// `per_si` (the key's units per SI unit: 1e6 for um, 1 for SI keys),
    /// for the `min`/`max` of an FMU variable in SI units.
    pub const fn si_bounds(self, per_si: f64) -> (Option<f64>, Option<f64>) {
        match self {
            Range::Any | Range::Finite => (None, None),
            Range::Above(lo) | Range::AtLeast(lo) => (Some(lo / per_si), None),
            Range::Closed(lo, hi) | Range::AboveTo(lo, hi) | Range::HalfOpen(lo, hi) => {
                (Some(lo / per_si), Some(hi / per_si))
            }
        }
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Range::Any => write!(f, "any value"),
            Range::Finite => write!(f, "a finite number"),
            Range::Above(lo) => write!(f, "> {lo}"),
            Range::AtLeast(lo) => write!(f, ">= {lo}"),
            Range::Closed(lo, hi) => write!(f, "{lo} to {hi}"),
            Range::AboveTo(lo, hi) => write!(f, "> {lo} and <= {hi}"),
            Range::HalfOpen(lo, hi) => write!(f, ">= {lo} and < {hi}"),
        }
    }
}

/// One key or table of the format.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key {
    /// Dotted path. A segment ending in `*` matches every segment it begins:
    /// `gear*` is `gear1` to `gear4`, `*` any name.
    pub path: &'static str,
    /// The `kind`s of the enclosing table the key belongs to; empty: all.
    pub kinds: &'static [&'static str],
    /// The unit where the key's name does not carry it (see [`SUFFIX_UNITS`]):
    /// `dimensionless`, `count`, `name`... `None` for names with a unit suffix
    /// and for tables.
    unit: Option<&'static str>,
    /// What it is; choices are listed here, ranges are in `range`.
    pub meaning: &'static str,
    /// For an optional key or table: what leaving it out means.
    pub absent: Option<&'static str>,
    /// A table (a section), not a value.
    pub table: bool,
    /// The values it may take (each element's, for an array).
    pub range: Range,
}

/// Units the key names carry, by suffix; the more specific suffix first
/// (`speed_rev_s` is rev/s, not s).
pub(crate) const SUFFIX_UNITS: [(&str, &str); 13] = [
    ("_rev_s", "rev/s"),
    ("_kg_m2", "kg m^2"),
    ("_kg_m3", "kg/m^3"),
    ("_n_per_m", "N/m"),
    ("_cycles_per_rad", "cycles/rad"),
    ("_mm", "mm"),
    ("_um", "um"),
    ("_deg", "deg"),
    ("_gpa", "GPa"),
    ("_nm", "N m"),
    ("_kg", "kg"),
    ("_hz", "Hz"),
    ("_s", "s"),
];

/// The unit `key`'s name carries, if it has a unit suffix.
pub(crate) fn suffix_unit(key: &str) -> Option<&'static str> {
    SUFFIX_UNITS
        .iter()
        .find(|(suffix, _)| key.ends_with(suffix))
        .map(|(_, unit)| *unit)
}

impl Key {
    /// A value whose unit its name carries.
    const fn value(path: &'static str, meaning: &'static str) -> Self {
        Self {
            path,
            kinds: &[],
            unit: None,
            meaning,
            absent: None,
            table: false,
            range: Range::Any,
        }
    }

    /// A value whose name carries no unit: `unit` says what it is.
    const fn plain(path: &'static str, unit: &'static str, meaning: &'static str) -> Self {
        Self {
            unit: Some(unit),
            ..Self::value(path, meaning)
        }
    }

    /// A table.
    const fn table(path: &'static str, meaning: &'static str) -> Self {
        Self {
            table: true,
            ..Self::value(path, meaning)
        }
    }

    /// Only in tables of these kinds.
    const fn of(self, kinds: &'static [&'static str]) -> Self {
        Self { kinds, ..self }
    }

    /// Optional; leaving it out means `absent`.
    const fn optional(self, absent: &'static str) -> Self {
        Self {
            absent: Some(absent),
            ..self
        }
    }

    /// Allowed values.
    const fn within(self, range: Range) -> Self {
        Self { range, ..self }
    }

    /// The value's unit: from the name's suffix, else as given (`None` for tables).
    pub fn unit(&self) -> Option<&'static str> {
        self.unit
            .or_else(|| suffix_unit(self.name()))
            .filter(|_| !self.table)
    }

    /// The allowed values in words, with the unit when the name carries one:
    /// `0 to 1000 um`; `None` for keys without a range.
    pub fn allowed(&self) -> Option<String> {
        match self.range {
            Range::Any => None,
            range => Some(match suffix_unit(self.name()) {
                Some(unit) if !matches!(range, Range::Finite) => format!("{range} {unit}"),
                _ => range.to_string(),
            }),
        }
    }

    /// The last segment: the key as written in its table.
    pub fn name(&self) -> &'static str {
        self.path
            .rsplit_once('.')
            .map_or(self.path, |(_, name)| name)
    }

    /// Whether the entry describes `path` in a table of kind `kind`.
    pub fn describes(&self, path: &[&str], kind: Option<&str>) -> bool {
        pattern_matches(self.path, path) && self.of_kind(kind)
    }

    /// The pattern of the table the entry is in (`""` for the root).
    pub fn parent(&self) -> &'static str {
        self.path.rsplit_once('.').map_or("", |(parent, _)| parent)
    }

    /// Whether the entry is a key directly in the table at `table` (of kind `kind`).
    pub fn is_child_of(&self, table: &[&str], kind: Option<&str>) -> bool {
        pattern_matches(self.parent(), table) && self.of_kind(kind)
    }

    fn of_kind(&self, kind: Option<&str>) -> bool {
        self.kinds.is_empty() || kind.is_some_and(|k| self.kinds.contains(&k))
    }
}

fn pattern_matches(pattern: &str, path: &[&str]) -> bool {
    let patterns: Vec<&str> = pattern.split('.').filter(|s| !s.is_empty()).collect();
    patterns.len() == path.len()
        && patterns
            .iter()
            .zip(path)
            .all(|(p, s)| match p.strip_suffix('*') {
                Some(prefix) => s.starts_with(prefix),
                None => p == s,
            })
}

/// The entry describing `path` (`["gear3", "errors", "grade"]`) in a table
/// of kind `kind`.
pub fn find(path: &[&str], kind: Option<&str>) -> Option<&'static Key> {
    doc_for(path, kind).map(|(_, key)| key)
}

/// The entry describing `path` in a table of kind `kind`, with its position.
pub(crate) fn doc_for(path: &[&str], kind: Option<&str>) -> Option<(usize, &'static Key)> {
    KEYS.iter()
        .enumerate()
        .find(|(_, d)| d.describes(path, kind))
}

/// The entry declared with pattern `path` (`"pair*.normal_backlash_um"`),
/// at compile time: a path that is not declared fails the build.
pub const fn key(path: &str) -> &'static Key {
    let mut i = 0;
    while i < KEYS.len() {
        if same(KEYS[i].path, path) {
            return &KEYS[i];
        }
        i += 1;
    }
    panic!("no such key pattern in the schema");
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

const POSITIVE: Range = Range::Above(0.0);
const NON_NEGATIVE: Range = Range::AtLeast(0.0);
const RATIO: Range = Range::Closed(0.0, 1.0);
/// Largest error amplitude and backlash accepted (um): far beyond any real
/// gear, small enough to catch a value typed in nm or mm by mistake.
pub(crate) const MAX_ERROR_UM: f64 = 1000.0;
const ERROR_AMPLITUDE: Range = Range::Closed(0.0, MAX_ERROR_UM);
/// Longest run accepted (s).
pub(crate) const MAX_RUN_S: f64 = 1e6;

const SOLID_OR_RIM: &[&str] = &["solid_disc", "rim_web"];
const EXPLICIT: &[&str] = &["explicit"];
const ISO1328: &[&str] = &["iso1328"];
const SPEED: &[&str] = &["speed_servo", "prescribed_motion"];
const SINE: &[&str] = &["sine"];
const HARMONICS: &[&str] = &["harmonics"];
/// What a sine law's phase is measured from.
const PHASE_REFERENCE: &str = "what the phase is measured from: \"motor\" (the motor angle: the phase at theta0 = 0) | \"gear1.index\" ... \"gear4.index\" (that gear's first index-error harmonic: at phase 0 a law turning once per revolution of the gear is in phase with it, for every error seed)";

/// Every key and table of the format, in the order `spurdyn init` prints them.
pub const KEYS: &[Key] = &[
    Key::plain(
        "base",
        "name",
        "the preset the keys this file leaves out come from",
    )
    .optional("\"paper-baseline\""),
    Key::plain(
        "description",
        "text",
        "one line saying what this scenario is",
    ),
    Key::plain(
        "error_seed",
        "integer",
        "seed of the random error phases: the same seed gives the same gear set everywhere",
    ),
    Key::table(
        "gear1",
        "Gear 1: pinion of pair 1, on the input shaft; it drives gear 2.",
    ),
    Key::table("gear2", "Gear 2: wheel of pair 1, on the mid shaft."),
    Key::table(
        "gear3",
        "Gear 3: pinion of pair 2, on the mid shaft with gear 2; it drives gear 4.",
    ),
    Key::table("gear4", "Gear 4: wheel of pair 2, on the output shaft."),
    Key::plain("gear*.teeth", "count", "tooth count").within(Range::Closed(5.0, 10000.0)),
    Key::plain(
        "gear*.material",
        "name",
        "built-in stainless-steel, ti6al4v or shaft-steel, or the NAME of a [materials.NAME] table",
    ),
    Key::plain(
        "gear*.profile_shift",
        "dimensionless",
        "profile shift coefficient x",
    )
    .within(Range::Closed(-1.0, 1.5)),
    Key::plain(
        "gear*.enable_profile_error",
        "true/false",
        "let the mesh see this gear's profile error (false: a perfect profile)",
    ),
    Key::plain(
        "gear*.enable_index_error",
        "true/false",
        "let the mesh see this gear's index error (false: perfect spacing)",
    ),
    Key::table(
        "gear*.body",
        "Shape of the gear blank, for its mass and inertia: its outer diameter is the pitch diameter, its width the face width.",
    ),
    Key::plain(
        "gear*.body.kind",
        "choice",
        "solid_disc (optionally bored) | rim_web (rim, thinner web, hub) | explicit (measured or CAD mass properties)",
    ),
    Key::value(
        "gear*.body.rim_inner_diameter_mm",
        "inner diameter of the rim",
    )
    .of(&["rim_web"])
    .within(POSITIVE),
    Key::value("gear*.body.hub_diameter_mm", "outer diameter of the hub")
        .of(&["rim_web"])
        .within(POSITIVE),
    Key::value("gear*.body.web_width_mm", "axial width of the web")
        .of(&["rim_web"])
        .within(POSITIVE),
    Key::value("gear*.body.bore_diameter_mm", "bore diameter")
        .of(SOLID_OR_RIM)
        .optional("0, no bore")
        .within(NON_NEGATIVE),
    Key::value("gear*.body.mass_kg", "mass")
        .of(&["explicit"])
        .within(POSITIVE),
    Key::value("gear*.body.inertia_kg_m2", "polar moment of inertia")
        .of(&["explicit"])
        .within(POSITIVE),
    Key::table(
        "gear*.errors",
        "Manufacturing errors. Phases not given are drawn from error_seed; given phases describe a measured gear and override the seed for it.",
    ),
    Key::plain(
        "gear*.errors.kind",
        "choice",
        "explicit (amplitudes written out: the paper's tables, or measurements) | iso1328 (the ISO 1328-1 tolerances of a grade: fHa = fHaT, ffa = ffaT, A_1 = FpT)",
    ),
    Key::plain(
        "gear*.errors.grade",
        "integer",
        "ISO 1328-1 accuracy grade (the 2013 edition has grades 1 to 11, the 1995 edition 0 to 12)",
    )
    .of(ISO1328)
    .within(Range::Closed(0.0, 12.0)),
    Key::plain(
        "gear*.errors.edition",
        "choice",
        "edition of ISO 1328-1: \"2013\" | \"1995\"",
    )
    .of(ISO1328)
    .optional("\"2013\""),
    Key::plain(
        "gear*.errors.extrapolate",
        "true/false",
        "compute outside the standard's scope (flagged in the output)",
    )
    .of(ISO1328)
    .optional("false: out of scope is an error"),
    Key::value(
        "gear*.errors.profile_slope_um",
        "profile slope deviation fHa",
    )
    .of(EXPLICIT)
    .within(Range::Closed(-MAX_ERROR_UM, MAX_ERROR_UM)),
    Key::value(
        "gear*.errors.profile_form_um",
        "profile form deviation ffa, peak to peak",
    )
    .of(EXPLICIT)
    .within(ERROR_AMPLITUDE),
    Key::plain(
        "gear*.errors.profile_cycles",
        "cycles",
        "form undulations over the active profile, fr",
    )
    .optional("1 (iso1328 tables only; explicit ones give it)")
    .within(Range::Closed(0.0, 100.0)),
    Key::value(
        "gear*.errors.index_amplitudes_um",
        "index error harmonics A_1, A_2, ..., at most 64 (the range is each one's)",
    )
    .of(EXPLICIT)
    .within(ERROR_AMPLITUDE),
    Key::value(
        "gear*.errors.profile_phase_deg",
        "phase of the profile form sine",
    )
    .optional("drawn from error_seed")
    .within(Range::Finite),
    Key::value(
        "gear*.errors.index_phases_deg",
        "phases of the index harmonics, one per harmonic (iso1328: one)",
    )
    .optional("drawn from error_seed")
    .within(Range::Finite),
    Key::value(
        "gear*.errors.back_profile_slope_um",
        "back flanks' profile slope deviation fHa (a measured gear's other flank)",
    )
    .of(EXPLICIT)
    .optional("profile_slope_um: the same tolerance on both flanks")
    .within(Range::Closed(-MAX_ERROR_UM, MAX_ERROR_UM)),
    Key::value(
        "gear*.errors.back_profile_form_um",
        "back flanks' profile form deviation ffa, peak to peak",
    )
    .of(EXPLICIT)
    .optional("profile_form_um")
    .within(ERROR_AMPLITUDE),
    Key::value(
        "gear*.errors.back_profile_phase_deg",
        "phase of the back flanks' profile form sine",
    )
    .optional("drawn from error_seed, in a stream of its own")
    .within(Range::Finite),
    Key::table("pair1", "Pair 1: gears 1 and 2."),
    Key::table("pair2", "Pair 2: gears 3 and 4."),
    Key::value("pair*.module_mm", "module m").within(Range::AboveTo(0.0, 100.0)),
    Key::value("pair*.pressure_angle_deg", "standard pressure angle")
        .within(Range::Closed(10.0, 35.0)),
    Key::value("pair*.face_width_mm", "face width b").within(Range::AboveTo(0.0, 2000.0)),
    Key::value(
        "pair*.normal_backlash_um",
        "normal backlash, the full free play along the line of action",
    )
    .within(ERROR_AMPLITUDE),
    Key::plain(
        "pair*.thinning_pinion_share",
        "dimensionless",
        "share of the tooth thinning that makes the backlash taken by the pinion (the wheel takes the rest); it places the pinion's back flanks",
    )
    .optional("0.5")
    .within(Range::Closed(0.0, 1.0)),
    Key::value("pair*.centre_distance_mm", "operating centre distance")
        .optional("the one the profile shifts imply")
        .within(POSITIVE),
    Key::value(
        "pair*.initial_mesh_phase_um",
        "initial mesh phase u0, as travel along the line of action",
    )
    .within(Range::Finite),
    Key::plain(
        "pair*.wheel_tooth_offset",
        "count",
        "initial wheel tooth offset n0",
    ),
    Key::plain(
        "pair*.grade",
        "integer",
        "ISO 1328-1 grade of both gears of the pair: their errors become this grade's tolerances (fHa = fHaT, ffa = ffaT, A_1 = FpT, fr = 1, phases from error_seed), as if each gear's errors were { kind = \"iso1328\", grade = ... }",
    )
    .optional("each gear's own errors")
    .within(Range::Closed(0.0, 12.0)),
    Key::plain(
        "pair*.grade_edition",
        "choice",
        "edition of pair*.grade: \"2013\" | \"1995\"",
    )
    .optional("\"2013\""),
    Key::plain(
        "pair*.grade_extrapolate",
        "true/false",
        "compute pair*.grade's tolerances outside the standard's scope",
    )
    .optional("false: out of scope is an error"),
    Key::plain(
        "pair*.profile_error_scale",
        "dimensionless",
        "factor on both gears' profile error amplitudes (slope and form)",
    )
    .optional("1")
    .within(Range::Closed(0.0, 100.0)),
    Key::plain(
        "pair*.index_error_scale",
        "dimensionless",
        "factor on both gears' index error amplitudes",
    )
    .optional("1")
    .within(Range::Closed(0.0, 100.0)),
    Key::table(
        "materials",
        "User materials, by name: they add to or replace the built-in ones.",
    )
    .optional("only the built-in stainless-steel, ti6al4v and shaft-steel"),
    Key::table(
        "materials.*",
        "One material; gears and shafts name it in their `material` key.",
    ),
    Key::value("materials.*.youngs_modulus_gpa", "Young's modulus E").within(POSITIVE),
    Key::plain(
        "materials.*.poisson_ratio",
        "dimensionless",
        "Poisson's ratio nu",
    )
    .within(Range::HalfOpen(0.0, 0.5)),
    Key::value("materials.*.density_kg_m3", "density").within(POSITIVE),
    Key::value("materials.*.shear_modulus_gpa", "shear modulus")
        .optional("the isotropic E / (2 (1 + nu))")
        .within(POSITIVE),
    Key::table("mesh", "Mesh model choices, shared by both pairs."),
    Key::plain(
        "mesh.stiffness_model",
        "choice",
        "pem (potential energy method) | iso6336 (ISO 6336-1 method B) | constant (at the PEM cycle mean)",
    ),
    Key::plain(
        "mesh.modulus_convention",
        "choice",
        "Young's modulus of the PEM beam and foundation terms: plane_stress (E) | plane_strain (E / (1 - nu^2))",
    ),
    Key::plain(
        "mesh.contact",
        "choice",
        "per_pair (every active slot is its own contact with its own error) | weighted (one mesh spring with the stiffness-weighted error)",
    ),
    Key::plain(
        "mesh.damping_ratio",
        "dimensionless",
        "mesh damping ratio zeta_m",
    )
    .within(RATIO),
    Key::plain(
        "mesh.entry_smoothing",
        "base pitches",
        "length of the entry/exit smoothing ramp",
    )
    .within(Range::Closed(0.0, 0.25)),
    Key::plain(
        "mesh.hertz",
        "choice",
        "Hertzian contact term of the pem model: linear (pi b E* / 2, independent of load, as MODEL.md has it) | strip (the approach of a loaded Hertzian strip between the tooth centrelines, Weber & Banaschek, at the design load of mesh.hertz_torque_nm: softer the lighter the load)",
    )
    .optional("\"linear\""),
    Key::value(
        "mesh.hertz_torque_nm",
        "output torque at which the strip contact is evaluated (each mesh force is it carried back through the gears' base radii)",
    )
    .optional("the magnitude of the load's mean torque (load.torque)")
    .within(POSITIVE),
    Key::plain(
        "mesh.foundation",
        "choice",
        "coefficients of the PEM fillet-foundation term: sainsot (Sainsot et al. 2004, h_fi 1.4 to 7) | fe (fitted to this project's finite elements, h_fi 1.25 to 12, z 18 to 360)",
    )
    .optional("\"fe\""),
    Key::table("motor", "The motor rotor."),
    Key::value("motor.inertia_kg_m2", "rotor inertia J0").within(POSITIVE),
    Key::table("shafts", "The three shafts: solid, round, in torsion."),
    Key::table("shafts.input", "Input shaft: motor to gear 1."),
    Key::table("shafts.mid", "Mid shaft: gear 2 to gear 3."),
    Key::table("shafts.output", "Output shaft: gear 4 to the load."),
    Key::value("shafts.*.diameter_mm", "diameter").within(POSITIVE),
    Key::value("shafts.*.length_mm", "free length in torsion").within(POSITIVE),
    Key::plain(
        "shafts.*.material",
        "name",
        "material (its shear modulus is used), as for the gears",
    ),
    Key::plain("shafts.*.damping_ratio", "dimensionless", "damping ratio").within(RATIO),
    Key::table(
        "bearings",
        "Bearing supports of the four gears, both directions.",
    ),
    Key::value("bearings.stiffness_n_per_m", "radial stiffness").within(POSITIVE),
    Key::plain("bearings.damping_ratio", "dimensionless", "damping ratio").within(RATIO),
    Key::table("drive", "How the motor is driven."),
    Key::plain(
        "drive.kind",
        "choice",
        "speed_servo (PI control of the motor speed) | torque (a given motor torque: a mean and an optional shaping; the run starts in steady state at speed_rev_s) | prescribed_motion (the motor angle follows the speed exactly)",
    ),
    Key::value(
        "drive.speed_rev_s",
        "speed (the servo's reference), input revolutions per second",
    )
    .of(SPEED)
    .within(Range::Closed(-1000.0, 1000.0)),
    Key::value(
        "drive.speed_rev_s",
        "speed the run starts at, every body turning with it in quasi-static equilibrium, input revolutions per second",
    )
    .of(&["torque"])
    .optional("0: the run starts at rest")
    .within(Range::Closed(-1000.0, 1000.0)),
    Key::plain("drive.gain_kp", "N m s/rad", "proportional gain Kp")
        .of(&["speed_servo"])
        .optional("J_red w_c: the inertia reflected to the motor times the 5 Hz servo bandwidth")
        .within(POSITIVE),
    Key::plain("drive.gain_ki", "N m/rad", "integral gain Ki")
        .of(&["speed_servo"])
        .optional("Kp w_c / 4")
        .within(NON_NEGATIVE),
    Key::value("drive.torque_nm", "mean motor torque")
        .of(&["torque"])
        .optional("the torque that holds drive.speed_rev_s against the load's mean: the mean load over the total ratio")
        .within(Range::Finite),
    Key::table(
        "drive.shaping",
        "A motor torque added to the servo's (feedforward) or to the torque drive's mean: the paper's load sine realised by the input torque.",
    )
    .of(&["speed_servo", "torque"])
    .optional("none"),
    Key::plain(
        "drive.shaping.kind",
        "choice",
        "sine (A sin(2 pi f theta0 + phi)) | harmonics (sum of A_k sin(2 pi f_k theta0 + phi_k))",
    ),
    Key::value("drive.shaping.amplitude_nm", "the amplitude A")
        .of(SINE)
        .within(Range::Finite),
    Key::value(
        "drive.shaping.frequency_cycles_per_rad",
        "f, cycles per radian of input angle (1/(2 pi): once per input revolution)",
    )
    .of(SINE)
    .within(NON_NEGATIVE),
    Key::value("drive.shaping.phase_deg", "the phase phi")
        .of(SINE)
        .optional("0")
        .within(Range::Finite),
    Key::value(
        "drive.shaping.amplitudes_nm",
        "the amplitudes A_k, at most 64 (the range is each one's)",
    )
    .of(HARMONICS)
    .within(Range::Finite),
    Key::value(
        "drive.shaping.frequencies_cycles_per_rad",
        "f_k, cycles per radian of input angle, one per amplitude",
    )
    .of(HARMONICS)
    .within(NON_NEGATIVE),
    Key::value("drive.shaping.phases_deg", "the phases phi_k, one per amplitude")
        .of(HARMONICS)
        .optional("all 0")
        .within(Range::Finite),
    Key::plain("drive.shaping.phase_reference", "choice", PHASE_REFERENCE)
        .optional("\"motor\""),
    Key::table("load", "The load (the solar wing)."),
    Key::value("load.inertia_kg_m2", "load inertia J5").within(POSITIVE),
    Key::table("load.torque", "The load's resisting torque M5."),
    Key::plain(
        "load.torque.kind",
        "choice",
        "constant (M5 = F_d) | linear (M5 = 2 F_d theta0 / theta0_end: rises linearly, mean F_d over the run) | sine (M5 = F_d + A sin(2 pi f theta0 + phi)) | sine_in_time (M5 = F_d + A sin(2 pi f t + phi), in time) | external (supplied by a co-simulation host)",
    ),
    Key::value("load.torque.torque_nm", "the torque F_d")
        .of(&["constant"])
        .within(Range::Finite),
    Key::value("load.torque.mean_nm", "the mean torque F_d")
        .of(&["linear", "sine", "sine_in_time"])
        .within(Range::Finite),
    Key::value("load.torque.amplitude_nm", "the amplitude A")
        .of(&["sine", "sine_in_time"])
        .within(Range::Finite),
    Key::value(
        "load.torque.frequency_cycles_per_rad",
        "f, cycles per radian of input angle (1/(2 pi): once per input revolution)",
    )
    .of(SINE)
    .within(NON_NEGATIVE),
    Key::value("load.torque.frequency_hz", "f, cycles per second")
        .of(&["sine_in_time"])
        .within(NON_NEGATIVE),
    Key::value("load.torque.phase_deg", "the phase phi")
        .of(&["sine", "sine_in_time"])
        .optional("0")
        .within(Range::Finite),
    Key::plain("load.torque.phase_reference", "choice", PHASE_REFERENCE)
        .of(SINE)
        .optional("\"motor\""),
    Key::table("run", "Run length and output."),
    Key::value("run.t_end_s", "simulated time").within(Range::AboveTo(0.0, MAX_RUN_S)),
    Key::value(
        "run.settle_s",
        "start-up time excluded from the metrics; less than run.t_end_s",
    )
    .within(NON_NEGATIVE),
    Key::value(
        "run.output_rate_hz",
        "output samples per second of simulated time; at most 1e8 samples in all (run.t_end_s x run.output_rate_hz)",
    )
    .within(Range::AboveTo(0.0, 1e6)),
];

/// The page of keys, `docs/scenario-keys.md`: every key with its unit, range,
/// what leaving it out means and what it is, in the order `spurdyn init`
/// prints them.
pub fn markdown() -> String {
    let cell = |text: &str| text.replace('|', "\\|");
    let mut out = String::from(
        "# Scenario keys\n\n\
         Every key of a scenario file, generated from the key schema \
         (`crates/scenario/src/schema.rs`) by `cargo xtask docs`; a test fails when this \
         page is not current. `gear*` stands for `gear1` to `gear4`, `pair*` for `pair1` \
         and `pair2`, `*` for any name. Keys of a `kind`-tagged table belong to the kinds \
         listed. Values in range can still be refused together (a pair whose teeth \
         interfere): those errors name the keys too.\n\n\
         | key | kinds | unit | allowed | absent means | meaning |\n\
         |---|---|---|---|---|---|\n",
    );
    for key in KEYS {
        let path = if key.table {
            format!("**[{}]**", key.path)
        } else {
            format!("`{}`", key.path)
        };
        let row = [
            path,
            key.kinds.join(", "),
            key.unit().unwrap_or_default().to_string(),
            key.allowed().unwrap_or_default(),
            key.absent.unwrap_or_default().to_string(),
            key.meaning.to_string(),
        ]
        .map(|c| cell(&c));
        out.push_str(&format!("| {} |\n", row.join(" | ")));
    }
    out
}

#[cfg(test)]
mod tests;
