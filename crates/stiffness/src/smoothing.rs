//! Entry and exit smoothing of a slot's stiffness.
//!
//! A tooth pair does not carry its full stiffness the instant it reaches the
//! start of the path of contact: it engages gradually through tip-corner contact.
//! The weight `w(s)` rises as a C1 smoothstep `3a^2 - 2a^3` over a roll length
//! `ramp` after `s_A` and falls over `ramp` before `s_E`. It also makes the mesh
//! force continuous in the mesh position. With `ramp = 0` the weight is a step:
//! at light load a tooth entering with a smaller gap than the loaded one then
//! pushes the pinion back out of the slot, the slot switches off and on again, and
//! the motion chatters (a Zeno solution no integrator steps through).

use serde::Serialize;

/// The weight function of one pair's path of contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Smoothing {
    start: f64,
    end: f64,
    /// Ramp length lambda (m of roll length).
    pub ramp: f64,
}

impl Smoothing {
    /// Ramps of length `ramp` at both ends of `[start, end]`.
    pub fn new(start: f64, end: f64, ramp: f64) -> Self {
        Self { start, end, ramp }
    }

    /// `w(s)`: 0 outside the path, 1 in its interior, smoothstep on the ramps.
    #[inline]
    pub fn weight(&self, s: f64) -> f64 {
        if s < self.start || s > self.end {
            return 0.0;
        }
        let (entered, left) = (s - self.start, self.end - s);
        // Off the ramps (and for a zero ramp) the weight is 1 without the two
        // divisions: a quotient x / ramp is at least 1 exactly when x >= ramp,
        // so this is the value the capped smoothstep gives there, bit for bit
        // (a NaN position comes here too and gets the 1 the cap gave it).
        if !(entered < self.ramp || left < self.ramp) {
            return 1.0;
        }
        // On a ramp one quotient is below 1, so their minimum is too.
        let a = (entered / self.ramp).min(left / self.ramp);
        a * a * (3.0 - 2.0 * a)
    }

    /// The positions where `w` has a kink (ramp ends), in order, inside the path.
    pub fn breakpoints(&self) -> [f64; 4] {
        [
            self.start,
            self.start + self.ramp,
            self.end - self.ramp,
            self.end,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::integrate;

    #[test]
    fn weight_is_c1_and_integrates_to_the_path_minus_one_ramp() {
        let w = Smoothing::new(1.0, 3.0, 0.1);
        assert_eq!(w.weight(0.999), 0.0);
        assert_eq!(w.weight(1.0), 0.0);
        assert_eq!(w.weight(2.0), 1.0);
        assert!((w.weight(1.05) - 0.5).abs() < 1e-15);
        // Slope continuity at the ramp end: the one-sided slope vanishes there
        // (mid-ramp it is 1.5 / ramp = 15).
        let h = 1e-8;
        let slope = (w.weight(1.1) - w.weight(1.1 - h)) / h;
        assert!(slope.abs() < 1e-5);
        // Each ramp integrates to ramp / 2, so the total is (end - start) - ramp.
        let [a, b, c, d] = w.breakpoints();
        let total = integrate(|s| w.weight(s), a, b) + (c - b) + integrate(|s| w.weight(s), c, d);
        assert!((total - 1.9).abs() < 1e-13);
    }

    #[test]
    fn weight_is_the_smoothstep_of_the_nearer_end_bit_for_bit() {
        // The closed form without the shortcut off the ramps.
        let w = Smoothing::new(1.0, 3.0, 0.1);
        let direct = |s: f64| {
            let a = ((s - 1.0) / 0.1).min((3.0 - s) / 0.1).min(1.0);
            a * a * (3.0 - 2.0 * a)
        };
        let ends = [1.0, 1.1, 2.9, 3.0];
        let near_ends = ends.iter().flat_map(|&e: &f64| {
            [-2.0, -1.0, 0.0, 1.0, 2.0]
                .map(|ulps| f64::from_bits((e.to_bits() as i64 + ulps as i64) as u64))
        });
        let spread = (0..=4000).map(|i| 1.0 + 2.0 * f64::from(i) / 4000.0);
        let inside = near_ends.chain(spread).filter(|s| (1.0..=3.0).contains(s));
        for s in inside.chain([f64::NAN]) {
            assert_eq!(w.weight(s).to_bits(), direct(s).to_bits(), "at {s}");
        }
    }

    #[test]
    fn zero_ramp_is_a_step() {
        let w = Smoothing::new(1.0, 3.0, 0.0);
        assert_eq!(w.weight(1.0), 1.0);
        assert_eq!(w.weight(3.0), 1.0);
        assert_eq!(w.weight(3.0001), 0.0);
    }
}
