//! The speed a sun-tracking drive is told to follow: rest, a smooth ramp up,
//! a hold, a smooth ramp down, rest.
//!
//! The ramps are raised cosines, so the commanded acceleration is continuous
//! (zero at both ends of a ramp): a step in acceleration would kick the load's
//! torsional mode and the wing's bending modes at every start and stop.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

/// A start / hold / stop manoeuvre of the motor speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpeedProfile {
    /// Speed held between the ramps (rad/s of the motor).
    pub speed: f64,
    /// Time the ramp up starts (s).
    pub start: f64,
    /// Length of each ramp (s, > 0).
    pub ramp: f64,
    /// Length of the hold between the ramps (s, >= 0).
    pub hold: f64,
}

impl SpeedProfile {
    /// The speed command and its rate at time `t`: (rad/s, rad/s^2).
    pub fn command(&self, t: f64) -> (f64, f64) {
        let up = t - self.start;
        let down = up - self.ramp - self.hold;
        // Fraction s of a ramp and the ramp's sense.
        let (s, sense) = if up <= 0.0 {
            return (0.0, 0.0);
        } else if up < self.ramp {
            (up / self.ramp, 1.0)
        } else if down <= 0.0 {
            return (self.speed, 0.0);
        } else if down < self.ramp {
            (down / self.ramp, -1.0)
        } else {
            return (0.0, 0.0);
        };
        let rise = 0.5 * (1.0 - (PI * s).cos());
        let rate = 0.5 * PI * (PI * s).sin() / self.ramp;
        if sense > 0.0 {
            (self.speed * rise, self.speed * rate)
        } else {
            (self.speed * (1.0 - rise), -self.speed * rate)
        }
    }

    /// When the manoeuvre ends (s).
    pub fn end(&self) -> f64 {
        self.start + 2.0 * self.ramp + self.hold
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PROFILE: SpeedProfile = SpeedProfile {
        speed: 6.0,
        start: 0.2,
        ramp: 1.0,
        hold: 1.5,
    };

    #[test]
    fn the_rate_is_the_derivative_of_the_speed() {
        for k in 1..4000 {
            let t = k as f64 * 1.1e-3;
            let dt = 1e-6;
            let numeric = (PROFILE.command(t + dt).0 - PROFILE.command(t - dt).0) / (2.0 * dt);
            assert!((numeric - PROFILE.command(t).1).abs() < 1e-6, "t = {t}");
        }
    }

    #[test]
    fn speed_and_rate_are_continuous_at_the_ramp_ends() {
        let p = PROFILE;
        for t in [p.start, p.start + p.ramp, p.end() - p.ramp, p.end()] {
            let (a, b) = (p.command(t - 1e-9), p.command(t + 1e-9));
            assert!(
                (a.0 - b.0).abs() < 1e-7 && (a.1 - b.1).abs() < 1e-7,
                "t = {t}"
            );
        }
    }

    #[test]
    fn the_integrated_speed_is_the_travel() {
        // Simpson's rule over the whole manoeuvre (smooth pieces, knots on
        // the grid).
        let (n, h) = (3900, 1e-3);
        let mut sum = 0.0;
        for k in 0..=n {
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            sum += w * PROFILE.command(k as f64 * h).0;
        }
        let angle = sum * h / 3.0;
        // Each raised-cosine ramp averages half the speed.
        let travel = PROFILE.speed * (PROFILE.ramp + PROFILE.hold);
        assert!((angle - travel).abs() < 1e-6 * travel, "{angle}");
    }
}
