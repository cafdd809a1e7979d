//! When a pair binds: its errors leave less than no free play between a drive
//! slot and a back slot (`e_k + e'_j < -2 beta`), so both sides press at once
//! and load each other with a force the pair does not transmit. A backlash
//! that is tight for the gears' accuracy does this; a run reports how much of
//! its window each pair bound and says so when it is more than a trace.

use crate::metrics::Metrics;
use crate::params::DriveParams;

/// Share of a run's window above which binding is worth a warning.
pub const WARNING_SHARE: f64 = 0.01;

/// A warning for each pair that bound for more than [`WARNING_SHARE`] of the
/// run's window: how much, how hard, and the normal backlash that would leave
/// free play at every mesh position of this gear set.
pub fn warnings(p: &DriveParams, m: &Metrics) -> Vec<String> {
    let pairs = [
        (
            m.pair1_binding_share,
            m.pair1_max_binding_force_n,
            m.pair1_max_interference_m,
        ),
        (
            m.pair2_binding_share,
            m.pair2_max_binding_force_n,
            m.pair2_max_interference_m,
        ),
    ];
    pairs
        .iter()
        .enumerate()
        .filter(|(_, (share, _, _))| *share > WARNING_SHARE)
        .map(|(i, (share, force, interference))| {
            let pair = &p.geometry.pairs[i];
            let teeth = [pair.pinion.teeth, pair.wheel.teeth];
            let needed = p.meshes[i].unbinding_backlash(teeth);
            format!(
                "pair {n} binds for {:.1} % of the window at pair{n}.normal_backlash_um = {} \
                 (internal force up to {force:.3} N, interference up to {:.3} um); this gear \
                 set's errors leave free play at every mesh position from {:.1} um (rigid, \
                 unloaded)",
                100.0 * share,
                p.geometry.normal_backlash[i] * 1e6,
                interference * 1e6,
                needed * 1e6,
                n = i + 1,
            )
        })
        .collect()
}
