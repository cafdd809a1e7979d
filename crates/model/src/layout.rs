//! Where each quantity sits in the drive's state vector: named offsets, so the
//! equations read `y[Q[1]] - y[Q[2]]` rather than `y[2] - y[3]`, and a change of
//! layout is one edit here.
//!
//! The 29 states: the motor angle `theta0` (absolute), the five relative
//! angles `q1..q5` (gear 1-4 and the load, each less the rigid-body rotation
//! `theta0 / r_i`), the bearing translations of gears 1-4 across the line of
//! action (`x`) and along it (`y`), then the rates of those 14 positions in the
//! same order, then the speed servo's integral state.

/// Number of states.
pub const STATES: usize = 29;
/// Number of positions (and of their rates).
pub const POSITIONS: usize = 14;
/// The motor angle theta0 (rad).
pub const THETA0: usize = 0;
/// The relative angles q1..q5 of gears 1-4 and the load (rad).
pub const Q: [usize; 5] = [1, 2, 3, 4, 5];
/// The bearing translations of gears 1-4 across the line of action (m).
pub const ACROSS: [usize; 4] = [6, 7, 8, 9];
/// The bearing translations of gears 1-4 along the line of action (m).
pub const ALONG: [usize; 4] = [10, 11, 12, 13];
/// Index of the first rate: the rate of position `i` is at `RATES + i`.
pub const RATES: usize = POSITIONS;
/// The speed servo's integral of the speed error (rad).
pub const SERVO: usize = 2 * POSITIONS;

/// The index of the rate of position `i`.
#[inline]
pub const fn rate(i: usize) -> usize {
    RATES + i
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_offsets_cover_every_state_once() {
        let mut seen = [0u8; STATES];
        let positions = [THETA0].into_iter().chain(Q).chain(ACROSS).chain(ALONG);
        for p in positions {
            seen[p] += 1;
            seen[rate(p)] += 1;
        }
        seen[SERVO] += 1;
        assert_eq!(seen, [1; STATES]);
    }
}
