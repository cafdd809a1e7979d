//! The output channels: every quantity a run reports, declared once.
//!
//! A [`Sample`] is one output row; a [`Channel`] says how one of its
//! quantities is named, in which unit, what it means and how it is read from
//! the sample. The CLI's `timeseries.csv` (header and rows), the axis labels
//! of `spurdyn plot` and the drive FMU's outputs (names, units, descriptions
//! and the values written at each communication point) all come from
//! [`CHANNELS`], so a quantity added, renamed or re-described here changes
//! everywhere at once, and the tests below check the table against the
//! sample itself.
//!
//! Channel names carry their unit as a suffix (`lte_rad`, `k1_n_per_m`), the
//! convention of every CSV spurdyn writes; [`split_unit`] reads it back for
//! columns that are not channels (the rows of a sweep).

use crate::metrics::ARCSEC_PER_RAD;
use crate::simulation::Sample;

/// How a channel's value is read from a [`Sample`], typed as FMI types it:
/// quantities are Real, the contact states Integer (so that a CSV prints
/// them as `1`, `0`, `-1`, not as floats).
#[derive(Debug, Clone, Copy)]
pub enum Reading {
    /// A real quantity.
    Real(fn(&Sample) -> f64),
    /// An integer state.
    Integer(fn(&Sample) -> i32),
}

/// How a channel appears among the drive FMU's outputs. The FMU has names
/// of its own (`motor_angle`, not `theta0_rad`: FMI carries the unit in an
/// attribute, and hosts show these names to their users).
#[derive(Debug, Clone, Copy)]
pub struct FmuOutput {
    /// The variable's name.
    pub name: &'static str,
    /// The FMI unit name (one of the FMI layer's standard units, `N.m`
    /// style); `None` for a dimensionless Integer.
    pub unit: Option<&'static str>,
    /// The unit a host shows by default (`arcsec`, `um`), if not `unit`.
    pub display_unit: Option<&'static str>,
    /// The `description` attribute of modelDescription.xml.
    pub description: &'static str,
}

/// One output quantity.
#[derive(Debug, Clone, Copy)]
pub struct Channel {
    /// The name with its unit suffix, as the CSV column is headed.
    pub name: &'static str,
    /// The SI unit as written in axis labels (`N m`, `rad/s`); `None` for the
    /// dimensionless contact states.
    pub unit: Option<&'static str>,
    /// What it is, in a few words: the axis label without the unit.
    pub label: &'static str,
    /// How it is read from a sample.
    pub value: Reading,
    /// Whether and how the drive FMU outputs it.
    pub fmu: Option<FmuOutput>,
    /// Whether it is a column of `timeseries.csv`.
    pub csv: bool,
}

impl Channel {
    /// A real quantity, a column of `timeseries.csv`, not an FMU output.
    pub const fn real(
        name: &'static str,
        unit: &'static str,
        label: &'static str,
        value: fn(&Sample) -> f64,
    ) -> Self {
        Self {
            name,
            unit: Some(unit),
            label,
            value: Reading::Real(value),
            fmu: None,
            csv: true,
        }
    }

    /// A dimensionless integer state, a column of `timeseries.csv`, not an
    /// FMU output.
    pub const fn integer(
        name: &'static str,
        label: &'static str,
        value: fn(&Sample) -> i32,
    ) -> Self {
        Self {
            name,
            unit: None,
            label,
            value: Reading::Integer(value),
            fmu: None,
            csv: true,
        }
    }

    /// Also an FMU output called `name`, in the channel's unit (the FMU
    /// outputs no torques, the one unit FMI spells otherwise: `N.m`).
    pub const fn output(mut self, name: &'static str, description: &'static str) -> Self {
        self.fmu = Some(FmuOutput {
            name,
            unit: self.unit,
            display_unit: None,
            description,
        });
        self
    }

    /// Shown by FMU hosts in `display_unit` (call after [`Self::output`]).
    pub const fn display_unit(mut self, display_unit: &'static str) -> Self {
        match &mut self.fmu {
            Some(fmu) => fmu.display_unit = Some(display_unit),
            None => panic!("a display unit is for an FMU output"),
        }
        self
    }

    /// Not a column of `timeseries.csv` (a quantity derived for the FMU).
    pub const fn fmu_only(mut self) -> Self {
        self.csv = false;
        self
    }
}

/// Time (not an FMU output: the host keeps the time).
pub const T: Channel = Channel::real("t_s", "s", "time t", |s| s.t_s);
/// Motor (input shaft) angle theta0.
pub const THETA0: Channel =
    Channel::real("theta0_rad", "rad", "motor angle theta0", |s| s.theta0_rad)
        .output("motor_angle", "Motor (input shaft) angle theta0");
/// Load angle theta5.
pub const THETA5: Channel =
    Channel::real("theta5_rad", "rad", "load angle theta5", |s| s.theta5_rad)
        .output("load_angle", "Load angle theta5");
/// Motor speed.
pub const OMEGA0: Channel = Channel::real("omega0_rad_s", "rad/s", "motor speed omega0", |s| {
    s.omega0_rad_s
})
.output("motor_speed", "Motor speed");
/// Load speed.
pub const OMEGA5: Channel = Channel::real("omega5_rad_s", "rad/s", "load speed omega5", |s| {
    s.omega5_rad_s
})
.output("load_speed", "Load speed");
/// Load transmission error theta5 - theta0 / i, in rad; FMU hosts show it in
/// arcsec, the unit specifications give it in.
pub const LTE: Channel = Channel::real("lte_rad", "rad", "LTE theta5 - theta0/i", |s| s.lte_rad)
    .output("lte", "Load transmission error theta5 - theta0 / 100")
    .display_unit("arcsec");
/// The LTE in arc seconds, for FMU hosts that ignore display units (the CSV
/// has it in rad only).
pub const LTE_ARCSEC: Channel =
    Channel::real("lte_arcsec", "arcsec", "LTE theta5 - theta0/i", |s| {
        s.lte_rad * ARCSEC_PER_RAD
    })
    .output("lte_arcsec", "Load transmission error in arc seconds")
    .fmu_only();
/// Transmission error of pair 1 along its line of action.
pub const TE1: Channel = Channel::real("te1_m", "m", "TE of pair 1", |s| s.te1_m)
    .output(
        "te1",
        "Transmission error of pair 1, rb1 theta1 - rb2 theta2",
    )
    .display_unit("um");
/// Transmission error of pair 2.
pub const TE2: Channel = Channel::real("te2_m", "m", "TE of pair 2", |s| s.te2_m)
    .output(
        "te2",
        "Transmission error of pair 2, rb3 theta3 - rb4 theta4",
    )
    .display_unit("um");
/// Mesh force of pair 1.
pub const F1: Channel = Channel::real("f1_n", "N", "mesh force of pair 1", |s| s.f1_n).output(
    "mesh_force1",
    "Net mesh force of pair 1 on the wheel's rotation, drive plus back flanks (> 0 drive)",
);
/// Mesh force of pair 2.
pub const F2: Channel = Channel::real("f2_n", "N", "mesh force of pair 2", |s| s.f2_n)
    .output("mesh_force2", "Mesh force of pair 2");
/// Mesh stiffness of pair 1.
pub const K1: Channel = Channel::real("k1_n_per_m", "N/m", "mesh stiffness of pair 1", |s| {
    s.k1_n_per_m
})
.output(
    "mesh_stiffness1",
    "Mesh stiffness of pair 1 at its current position",
);
/// Mesh stiffness of pair 2.
pub const K2: Channel = Channel::real("k2_n_per_m", "N/m", "mesh stiffness of pair 2", |s| {
    s.k2_n_per_m
})
.output("mesh_stiffness2", "Mesh stiffness of pair 2");
/// Stiffness-weighted composite error of pair 1 (not an FMU output).
pub const E1: Channel = Channel::real("e1_m", "m", "composite error of pair 1", |s| s.e1_m);
/// Composite error of pair 2.
pub const E2: Channel = Channel::real("e2_m", "m", "composite error of pair 2", |s| s.e2_m);
/// Contact state of pair 1.
pub const CONTACT1: Channel = Channel::integer(
    "contact1",
    "contact of pair 1 (1 drive, 0 open, -1 back, 2 both)",
    |s| i32::from(s.contact1),
)
.output(
    "contact1",
    "Contact of pair 1: 1 drive flank, 0 separated, -1 back flank, 2 both flanks (tooth pairs on either side)",
);
/// Contact state of pair 2.
pub const CONTACT2: Channel = Channel::integer(
    "contact2",
    "contact of pair 2 (1 drive, 0 open, -1 back, 2 both)",
    |s| i32::from(s.contact2),
)
.output(
    "contact2",
    "Contact of pair 2: 1 drive flank, 0 separated, -1 back flank, 2 both flanks (tooth pairs on either side)",
);
/// Motor torque (not an FMU output).
pub const M0: Channel = Channel::real("m0_nm", "N m", "motor torque", |s| s.m0_nm);
/// Load torque.
pub const M5: Channel = Channel::real("m5_nm", "N m", "load torque", |s| s.m5_nm);

/// Internal force of pair 1 while it binds (not an FMU output).
pub const BINDING1: Channel = Channel::real(
    "binding1_n",
    "N",
    "internal force of pair 1 while it binds",
    |s| s.binding1_n,
);
/// Internal force of pair 2 while it binds.
pub const BINDING2: Channel = Channel::real(
    "binding2_n",
    "N",
    "internal force of pair 2 while it binds",
    |s| s.binding2_n,
);
/// Interference of pair 1's two contacts while it binds.
pub const INTERFERENCE1: Channel = Channel::real(
    "interference1_m",
    "m",
    "interference of pair 1 while it binds",
    |s| s.interference1_m,
);
/// Interference of pair 2's two contacts while it binds.
pub const INTERFERENCE2: Channel = Channel::real(
    "interference2_m",
    "m",
    "interference of pair 2 while it binds",
    |s| s.interference2_m,
);

/// Every channel, in the column order of `timeseries.csv` (the FMU's value
/// references follow its own declaration order).
pub static CHANNELS: &[Channel] = &[
    T,
    THETA0,
    THETA5,
    OMEGA0,
    OMEGA5,
    LTE,
    LTE_ARCSEC,
    TE1,
    TE2,
    F1,
    F2,
    K1,
    K2,
    E1,
    E2,
    CONTACT1,
    CONTACT2,
    M0,
    M5,
    BINDING1,
    BINDING2,
    INTERFERENCE1,
    INTERFERENCE2,
];

/// The channel called `name`.
pub fn by_name(name: &str) -> Option<&'static Channel> {
    CHANNELS.iter().find(|c| c.name == name)
}

/// The channel the FMU outputs as `name`.
pub fn by_fmu_name(name: &str) -> Option<&'static Channel> {
    CHANNELS
        .iter()
        .find(|c| c.fmu.is_some_and(|f| f.name == name))
}

/// The columns of `timeseries.csv`, in order.
pub fn csv_columns() -> impl Iterator<Item = &'static Channel> {
    CHANNELS.iter().filter(|c| c.csv)
}

/// The header line of `timeseries.csv` (without the line break).
pub fn csv_header() -> String {
    csv_columns().map(|c| c.name).collect::<Vec<_>>().join(",")
}

/// Column name suffixes and their units, the longer of two overlapping
/// suffixes first (`_n_per_m` before `_m`, `_rad_s` before `_s`).
pub static UNIT_SUFFIXES: &[(&str, &str)] = &[
    ("_n_s_per_m", "N s/m"),
    ("_n_per_m", "N/m"),
    ("_rad_s", "rad/s"),
    ("_arcsec", "arcsec"),
    ("_rad", "rad"),
    ("_kg_m2", "kg m^2"),
    ("_nm", "N m"),
    ("_per_s", "1/s"),
    ("_hz", "Hz"),
    ("_mm", "mm"),
    ("_um", "um"),
    ("_kg", "kg"),
    ("_m", "m"),
    ("_n", "N"),
    ("_s", "s"),
];

/// A column's name without its unit suffix, and the unit ([`UNIT_SUFFIXES`]);
/// the whole name and `None` if it has no unit suffix.
pub fn split_unit(name: &str) -> (&str, Option<&'static str>) {
    UNIT_SUFFIXES
        .iter()
        .find_map(|(suffix, unit)| {
            name.strip_suffix(suffix)
                .filter(|stem| !stem.is_empty())
                .map(|stem| (stem, Some(*unit)))
        })
        .unwrap_or((name, None))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample whose fields all differ: field k (in declaration order) is k.
    fn numbered() -> Sample {
        Sample {
            t_s: 1.0,
            theta0_rad: 2.0,
            theta5_rad: 3.0,
            omega0_rad_s: 4.0,
            omega5_rad_s: 5.0,
            lte_rad: 6.0,
            te1_m: 7.0,
            te2_m: 8.0,
            f1_n: 9.0,
            f2_n: 10.0,
            k1_n_per_m: 11.0,
            k2_n_per_m: 12.0,
            e1_m: 13.0,
            e2_m: 14.0,
            contact1: 15,
            contact2: 16,
            m0_nm: 17.0,
            m5_nm: 18.0,
            binding1_n: 19.0,
            binding2_n: 20.0,
            interference1_m: 21.0,
            interference2_m: 22.0,
            counted: None,
        }
    }

    fn read(c: &Channel, s: &Sample) -> f64 {
        match c.value {
            Reading::Real(f) => f(s),
            Reading::Integer(f) => f64::from(f(s)),
        }
    }

    #[test]
    fn names_are_unique_in_the_table_and_among_fmu_outputs() {
        for (i, c) in CHANNELS.iter().enumerate() {
            assert!(CHANNELS[..i].iter().all(|o| o.name != c.name), "{}", c.name);
            if let Some(f) = c.fmu {
                assert!(
                    CHANNELS[..i]
                        .iter()
                        .all(|o| o.fmu.is_none_or(|g| g.name != f.name)),
                    "{}",
                    f.name
                );
            }
        }
    }

    #[test]
    fn every_name_ends_in_its_unit() {
        for c in CHANNELS {
            assert_eq!(split_unit(c.name).1, c.unit, "{}", c.name);
        }
    }

    #[test]
    fn the_csv_columns_are_the_sample_fields_each_read_once() {
        // Sample serialises its fields under their names: each column must
        // be the field of its name, and every field must be a column.
        let s = numbered();
        let serde_json::Value::Object(fields) = serde_json::to_value(s).unwrap() else {
            panic!("a Sample serialises as an object")
        };
        assert_eq!(fields.len(), csv_columns().count());
        for (name, value) in &fields {
            let c = by_name(name).unwrap_or_else(|| panic!("field {name} is no channel"));
            assert!(c.csv, "{name}");
            assert_eq!(read(c, &s), value.as_f64().unwrap(), "{name}");
        }
        // Columns in the fields' declaration order, each value once.
        let values: Vec<f64> = csv_columns().map(|c| read(c, &s)).collect();
        assert_eq!(values, (1..=22).map(f64::from).collect::<Vec<_>>());
    }

    #[test]
    fn the_only_channel_besides_the_fields_is_the_lte_in_arcsec() {
        let s = numbered();
        let derived: Vec<_> = CHANNELS.iter().filter(|c| !c.csv).collect();
        assert_eq!(derived.len(), 1);
        assert_eq!(derived[0].name, "lte_arcsec");
        assert_eq!(read(derived[0], &s), 6.0 * 648_000.0 / std::f64::consts::PI);
    }

    #[test]
    fn the_csv_header_is_the_column_names() {
        // As timeseries.csv has been headed, with the binding columns of the
        // two-sided mesh last.
        assert_eq!(
            csv_header(),
            "t_s,theta0_rad,theta5_rad,omega0_rad_s,omega5_rad_s,lte_rad,te1_m,te2_m,f1_n,f2_n,k1_n_per_m,k2_n_per_m,e1_m,e2_m,contact1,contact2,m0_nm,m5_nm,binding1_n,binding2_n,interference1_m,interference2_m"
        );
        let names: Vec<_> = csv_columns().map(|c| c.name).collect();
        assert_eq!(csv_header(), names.join(","));
    }

    #[test]
    fn lookups_find_channels_by_either_name() {
        assert_eq!(by_name("lte_rad").map(|c| c.name), Some("lte_rad"));
        assert_eq!(by_fmu_name("lte").map(|c| c.name), Some("lte_rad"));
        assert_eq!(
            by_fmu_name("motor_angle").map(|c| c.name),
            Some("theta0_rad")
        );
        assert!(by_name("lte").is_none() && by_fmu_name("t_s").is_none());
    }

    #[test]
    fn suffixes_give_the_unit_and_the_stem() {
        assert_eq!(split_unit("damping_n_s_per_m"), ("damping", Some("N s/m")));
        assert_eq!(split_unit("omega0_rad_s"), ("omega0", Some("rad/s")));
        assert_eq!(split_unit("lte_pp_arcsec"), ("lte_pp", Some("arcsec")));
        assert_eq!(
            split_unit("pair1_contact_changes_per_s"),
            ("pair1_contact_changes", Some("1/s"))
        );
        assert_eq!(split_unit("slot0"), ("slot0", None));
        assert_eq!(split_unit("_m"), ("_m", None));
    }
}
