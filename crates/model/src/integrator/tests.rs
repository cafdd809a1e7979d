//! Each integrator alone on problems with known answers: a damped linear
//! oscillator (exact solution), an undamped one (energy, and for ROS2 its
//! stability function), a stiff linear system (stability and order) and an
//! impact oscillator in a gap (event times and restitution in closed form).

use super::dopri5::Dopri5;
use super::rosenbrock::{Ros2, SecondOrder, Steps};
use super::{Budget, Dynamics, IntegrationError, Switching};

/// `x'' + 2 zeta omega x' + omega^2 x = 0`, states `[x, v]`.
struct Oscillator {
    omega: f64,
    zeta: f64,
}

/// A system without discontinuities.
struct Smooth;

impl<const N: usize> Switching<N> for Smooth {
    type Branch = ();
    fn branch(&self, _: &[f64; N]) {}
    fn contacts(&self, _: &()) -> [i8; 2] {
        [0; 2]
    }
    fn impact(&self, _: &(), _: &()) -> bool {
        false
    }
}

impl Dynamics<2> for Oscillator {
    type Inputs = ();
    type Switching = Smooth;
    fn switching(&self) -> &Smooth {
        &Smooth
    }
    fn derivative(&self, _: f64, y: &[f64; 2], _: &(), dy: &mut [f64; 2]) {
        dy[0] = y[1];
        dy[1] = -self.omega * self.omega * y[0] - 2.0 * self.zeta * self.omega * y[1];
    }
    fn absolute_tolerances(&self) -> [f64; 2] {
        [1e-10, 1e-10 * self.omega]
    }
}

impl SecondOrder<2, 1, 1> for Oscillator {
    const POSITIONS: [usize; 1] = [0];
    const RATES: [usize; 1] = [1];
    fn jacobian(&self, _: f64, _: &[f64; 2], _: &(), jac: &mut [f64]) {
        jac.copy_from_slice(&[0.0, 1.0, -self.omega.powi(2), -2.0 * self.zeta * self.omega]);
    }
}

impl Oscillator {
    /// The exact state at `t` from `x(0) = 1, v(0) = 0` (underdamped).
    fn exact(&self, t: f64) -> [f64; 2] {
        let (w, z) = (self.omega, self.zeta);
        let wd = w * (1.0 - z * z).sqrt();
        let decay = (-z * w * t).exp();
        let (s, c) = (wd * t).sin_cos();
        let x = decay * (c + z * w / wd * s);
        let v = -decay * w * w / wd * s;
        [x, v]
    }
}

/// Relative error of `y` against the exact oscillator state, in the norm of
/// the energy (displacement and velocity over omega).
fn energy_error(o: &Oscillator, y: &[f64; 2], exact: [f64; 2]) -> f64 {
    ((y[0] - exact[0]).powi(2) + ((y[1] - exact[1]) / o.omega).powi(2)).sqrt()
}

fn fixed(h: f64) -> Steps {
    Steps {
        max: h,
        fine: h,
        ring: 0.0,
    }
}

#[test]
fn dopri5_follows_a_damped_oscillator_to_its_tolerance() {
    let o = Oscillator {
        omega: 2.0 * std::f64::consts::PI,
        zeta: 0.05,
    };
    // The global error follows the tolerances down (a fifth-order method with
    // error per unit step control: about in proportion).
    let error = |scale: f64| {
        let mut i = Dopri5::<2, (), ()>::new(&o, 0.0, [1.0, 0.0], (), scale);
        let mut worst: f64 = 0.0;
        for k in 1..=10 {
            let t = f64::from(k);
            i.advance_to(&o, t, ()).unwrap();
            // Landing exactly on the requested times.
            assert_eq!(i.t, t);
            worst = worst.max(energy_error(&o, &i.y, o.exact(t)));
        }
        worst
    };
    let (loose, tight) = (error(1.0), error(1e-3));
    assert!(loose < 1e-6, "{loose:e}");
    assert!(tight < loose / 100.0, "{tight:e} vs {loose:e}");
}

#[test]
fn ros2_is_second_order_on_a_damped_oscillator() {
    let o = Oscillator {
        omega: 2.0 * std::f64::consts::PI,
        zeta: 0.05,
    };
    let error = |h: f64| {
        let mut i = Ros2::<2, 1, 1, (), ()>::new(&o, 0.0, [1.0, 0.0], (), fixed(h));
        i.advance_to(&o, 2.0, ()).unwrap();
        energy_error(&o, &i.y, o.exact(2.0))
    };
    let errors = [1e-2, 5e-3, 2.5e-3].map(error);
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(
            (order - 2.0).abs() < 0.1,
            "observed order {order}: {errors:?}"
        );
    }
}

/// ROS2's stability function `R(z)` at `z = lambda h` for `y' = lambda y` with
/// the exact Jacobian: `W = 1 - gamma z`, `k1 = z y / W`,
/// `k2 = (z (y + k1) - 2 k1) / W` (in units of `h`), `y+ = y + 3/2 k1 + 1/2 k2`.
fn stability(re: f64, im: f64) -> (f64, f64) {
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: C, b: C| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let gamma = 1.0 + std::f64::consts::FRAC_1_SQRT_2;
    let z = (re, im);
    let w = (1.0 - gamma * re, -gamma * im);
    let k1 = div(z, w);
    let zy = mul(z, (1.0 + k1.0, k1.1));
    let k2 = div((zy.0 - 2.0 * k1.0, zy.1 - 2.0 * k1.1), w);
    (1.0 + 1.5 * k1.0 + 0.5 * k2.0, 1.5 * k1.1 + 0.5 * k2.1)
}

#[test]
fn an_undamped_oscillator_keeps_its_energy_or_loses_it_by_the_stability_function() {
    let o = Oscillator {
        omega: 2.0 * std::f64::consts::PI * 1300.0,
        zeta: 0.0,
    };
    let energy = |y: &[f64; 2]| y[0] * y[0] + (y[1] / o.omega).powi(2);
    // Dormand-Prince drifts in energy by its local errors, in proportion to
    // its tolerances: 5e-5 over 100 periods at scale 1.
    let drift = |scale: f64| {
        let mut d = Dopri5::<2, (), ()>::new(&o, 0.0, [1.0, 0.0], (), scale);
        d.advance_to(&o, 100.0 / 1300.0, ()).unwrap();
        (energy(&d.y) - 1.0).abs()
    };
    let (loose, tight) = (drift(1.0), drift(1e-3));
    assert!(loose < 1e-4, "{loose:e}");
    assert!(tight < loose / 100.0, "{tight:e} vs {loose:e}");
    // ROS2 damps the mode by |R(i omega h)| per step, exactly as its
    // stability function says; at 1e-4 s (the drive's coarse step before
    // issue 29) the 1.3 kHz mode loses most of its energy within a few
    // steps, at 5e-5 s (the drive's now) much less.
    for (h, steps) in [(1e-4, 5), (5e-5, 10), (5e-6, 200), (1e-6, 1000)] {
        let mut r = Ros2::<2, 1, 1, (), ()>::new(&o, 0.0, [1.0, 0.0], (), fixed(h));
        r.advance_to(&o, h * f64::from(steps), ()).unwrap();
        let (re, im) = stability(0.0, o.omega * h);
        let expected = (re * re + im * im).powi(steps);
        let got = energy(&r.y);
        assert!(
            (got / expected - 1.0).abs() < 1e-9,
            "h = {h:e}: energy {got:e}, stability function {expected:e}"
        );
        assert!(got < 1.0, "an L-stable method never gains energy here");
    }
    // At 1e-4 s the ringing is gone after 5 steps (a numerical damping
    // ratio of 0.35, five times the meshes' 0.07: the damping the fine steps
    // exist to avoid, and what halving the coarse step cut); over the same
    // 0.5 ms at 5e-5 s, 32 % of the energy is left (a ratio of 0.14).
    let kept = |h: f64, steps: i32| {
        let (re, im) = stability(0.0, o.omega * h);
        (re * re + im * im).powi(steps)
    };
    assert!(kept(1e-4, 5) < 0.06);
    assert!((0.3..0.35).contains(&kept(5e-5, 10)), "{}", kept(5e-5, 10));
}

/// `y' = A y` with eigenvalues -1 and -1e6: `A = T diag(-1, -1e6) T^-1`,
/// `T = [[1, 1], [0, 1]]`.
struct StiffPair;

const FAST: f64 = -1e6;

impl Dynamics<2> for StiffPair {
    type Inputs = ();
    type Switching = Smooth;
    fn switching(&self) -> &Smooth {
        &Smooth
    }
    fn derivative(&self, _: f64, y: &[f64; 2], _: &(), dy: &mut [f64; 2]) {
        // A = [[-1, FAST + 1], [0, FAST]].
        dy[0] = -y[0] + (FAST + 1.0) * y[1];
        dy[1] = FAST * y[1];
    }
    fn absolute_tolerances(&self) -> [f64; 2] {
        [1e-10; 2]
    }
}

impl SecondOrder<2, 0, 2> for StiffPair {
    const POSITIONS: [usize; 0] = [];
    const RATES: [usize; 2] = [0, 1];
    fn jacobian(&self, _: f64, _: &[f64; 2], _: &(), jac: &mut [f64]) {
        jac.copy_from_slice(&[-1.0, FAST + 1.0, 0.0, FAST]);
    }
}

#[test]
fn ros2_steps_over_a_stiff_mode_stably_and_at_second_order() {
    // y(0) = T [1, 1]: y(t) = [e^-t + e^(FAST t), e^(FAST t)].
    let exact = |t: f64| [(-t).exp() + (FAST * t).exp(), (FAST * t).exp()];
    let error = |h: f64| {
        let mut i = Ros2::<2, 0, 2, (), ()>::new(&StiffPair, 0.0, [2.0, 1.0], (), fixed(h));
        i.advance_to(&StiffPair, 1.0, ()).unwrap();
        let e = exact(1.0);
        assert!(i.y[1].abs() < 1e-12, "the stiff mode is damped: {}", i.y[1]);
        (i.y[0] - e[0]).abs()
    };
    // h |lambda| from 1e4 to 2.5e3: far outside any explicit method's range.
    let errors = [1e-2, 5e-3, 2.5e-3].map(error);
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(
            (order - 2.0).abs() < 0.2,
            "observed order {order}: {errors:?}"
        );
    }
}

/// A mass in a gap of half-width `beta` between two Kelvin-Voigt walls
/// (stiffness `k`, damping `c`, which may pull: the law is linear inside a
/// wall): the backlash of a mesh with the rest of the drive taken away.
/// States `[x, v]`; the branch is the wall pressed (-1, 0, 1).
struct Gap {
    beta: f64,
    omega: f64,
    zeta: f64,
}

impl Gap {
    fn wall(&self, x: f64) -> i8 {
        if x > self.beta {
            1
        } else if x < -self.beta {
            -1
        } else {
            0
        }
    }

    /// Coefficient of restitution of a wall: a linear contact that ends where
    /// it began lasts half a damped period and returns `exp(-zeta pi /
    /// sqrt(1 - zeta^2))` of the speed.
    fn restitution(&self) -> f64 {
        (-self.zeta * std::f64::consts::PI / (1.0 - self.zeta * self.zeta).sqrt()).exp()
    }

    /// Duration of one wall contact.
    fn contact_time(&self) -> f64 {
        std::f64::consts::PI / (self.omega * (1.0 - self.zeta * self.zeta).sqrt())
    }
}

impl Switching<2> for Gap {
    type Branch = i8;
    fn branch(&self, y: &[f64; 2]) -> i8 {
        self.wall(y[0])
    }
    fn contacts(&self, branch: &i8) -> [i8; 2] {
        [*branch, 0]
    }
    fn impact(&self, from: &i8, to: &i8) -> bool {
        from != to
    }
}

impl Dynamics<2> for Gap {
    type Inputs = ();
    type Switching = Gap;
    fn switching(&self) -> &Gap {
        self
    }
    fn derivative(&self, _: f64, y: &[f64; 2], _: &(), dy: &mut [f64; 2]) {
        let wall = self.wall(y[0]);
        dy[0] = y[1];
        dy[1] = if wall == 0 {
            0.0
        } else {
            let x = y[0] - f64::from(wall) * self.beta;
            -self.omega * self.omega * x - 2.0 * self.zeta * self.omega * y[1]
        };
    }
    fn absolute_tolerances(&self) -> [f64; 2] {
        // Of a wall's 0.1 um, 1 mm/s bounce, as the drive's are of its.
        [1e-15, 1e-11]
    }
}

impl SecondOrder<2, 1, 1> for Gap {
    const POSITIONS: [usize; 1] = [0];
    const RATES: [usize; 1] = [1];
    fn jacobian(&self, _: f64, y: &[f64; 2], _: &(), jac: &mut [f64]) {
        let stiff = f64::from(u8::from(self.wall(y[0]) != 0));
        let (w, z) = (self.omega, self.zeta);
        jac.copy_from_slice(&[0.0, 1.0, -stiff * w * w, -stiff * 2.0 * z * w]);
    }
}

/// The 1.3 kHz contact mode of the drive's pair 1 with its damping ratio, in
/// a 10 um gap crossed at 1 mm/s.
const GAP: Gap = Gap {
    beta: 5e-6,
    omega: 2.0 * std::f64::consts::PI * 1300.0,
    zeta: 0.07,
};

/// Runs the gap from its middle at 1 mm/s for `t_end`, sampling the wall
/// every `dt`: (times each contact ended, speed after the last one).
fn bounces<F: FnMut(f64) -> ([f64; 2], i8)>(mut at: F, t_end: f64, dt: f64) -> (Vec<f64>, f64) {
    let (mut ends, mut last, mut t) = (Vec::new(), 0i8, 0.0);
    let mut speed = 0.0;
    while t < t_end {
        t += dt;
        let (y, wall) = at(t);
        if last != 0 && wall == 0 {
            ends.push(t);
            speed = y[1].abs();
        }
        last = wall;
    }
    (ends, speed)
}

#[test]
fn both_integrators_bounce_in_a_gap_with_the_exact_restitution() {
    let g = &GAP;
    let v0 = 1e-3;
    let e = g.restitution();
    // Contact n (from 0) ends at flight + contact sums of the speeds so far.
    let mut expected_ends = Vec::new();
    let (mut t, mut v) = (g.beta / v0, v0);
    for _ in 0..4 {
        t += g.contact_time();
        expected_ends.push(t);
        v *= e;
        t += 2.0 * g.beta / v;
    }
    let t_end = expected_ends[3] + 1e-3 * (2.0 * g.beta / v);
    let dt = 1e-7;

    // The relative tolerance applies to x, whose size is the gap's, not the
    // 0.1 um compression: at scale 1 each bounce's restitution is off by
    // 1e-5, which shifts later contacts by 1e-7 s; at 1e-3 they land within
    // the 0.1 us sampling.
    for (scale, speed_error, time_error) in [(1.0, 1e-4, 1e-6), (1e-3, 1e-7, 1e-9)] {
        let mut d = Dopri5::<2, (), i8>::new(g, 0.0, [0.0, v0], (), scale);
        let (ends, speed) = bounces(
            |t| {
                d.advance_to(g, t, ()).unwrap();
                (d.y, g.wall(d.y[0]))
            },
            t_end,
            dt,
        );
        assert_eq!(ends.len(), 4, "{ends:?}");
        for (got, want) in ends.iter().zip(&expected_ends) {
            // A contact's end is seen at the first sample after it.
            assert!(
                (-time_error..=time_error + dt).contains(&(got - want)),
                "scale {scale}: contact ended at {got}, not {want}"
            );
        }
        let relative = (speed / (v0 * e.powi(4)) - 1.0).abs();
        assert!(relative < speed_error, "scale {scale}: {relative:e}");
        assert_eq!(d.stats().contact_changes[0], 8);
    }

    // ROS2 with fine steps through each contact: the restitution converges
    // at second order in the fine step; each contact holds ~77 / 154 steps.
    let rebound = |fine: f64| {
        let steps = Steps {
            max: 1e-4,
            fine,
            ring: 2.0 * g.contact_time(),
        };
        let mut r = Ros2::<2, 1, 1, (), i8>::new(g, 0.0, [0.0, v0], (), steps);
        r.advance_to(g, g.beta / v0 + 2.0 * g.contact_time(), ())
            .unwrap();
        assert_eq!(r.stats().contact_changes[0], 2);
        r.y[1].abs() / (v0 * e) - 1.0
    };
    // The drive's fine step keeps this 1.3 kHz contact's restitution to 0.2 %,
    // and halving it gains at least the second order.
    let errors = [5e-6, 2.5e-6, 1.25e-6].map(rebound);
    assert!(errors[0].abs() < 2e-3, "{errors:?}");
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).abs().log2();
        assert!(order > 1.9, "observed order {order}: {errors:?}");
    }
    // Coarse steps through the contact (four per contact) lose two thirds of
    // the rebound speed to numerical damping: the case for fine steps.
    let coarse = rebound(1e-4);
    assert!(coarse < -0.6, "{coarse}");
}

#[test]
fn a_budget_allows_its_steps_and_then_names_itself() {
    let mut budget = Budget::new(1.0, 1.0);
    let allowed = Budget::BASE;
    for _ in 0..allowed {
        budget.spend(1.0).unwrap();
    }
    let e = budget.spend(1.0005).unwrap_err();
    assert_eq!(
        e,
        IntegrationError::Budget {
            t: 1.0005,
            steps: allowed,
            per_second: Budget::PER_SECOND
        }
    );
    assert!(
        e.to_string()
            .contains("work budget exhausted at t = 1.0005 s")
    );
    // A second allows its rate on top; a span of any length stays
    // representable.
    assert_eq!(Budget::new(0.0, 1.0).left, Budget::BASE + 5_000_000);
    assert!(Budget::new(0.0, 1e300).spend(0.0).is_ok());
}

/// `x'' + omega^2 x = F cos(Omega t)` from rest: a law in time, whose
/// solution is `F / (omega^2 - Omega^2) (cos Omega t - cos omega t)`.
struct Forced {
    omega: f64,
    forcing: f64,
}

impl Dynamics<2> for Forced {
    type Inputs = ();
    type Switching = Smooth;
    fn switching(&self) -> &Smooth {
        &Smooth
    }
    fn derivative(&self, t: f64, y: &[f64; 2], _: &(), dy: &mut [f64; 2]) {
        dy[0] = y[1];
        dy[1] = -self.omega * self.omega * y[0] + (self.forcing * t).cos();
    }
    fn absolute_tolerances(&self) -> [f64; 2] {
        [1e-10, 1e-10 * self.omega]
    }
}

impl SecondOrder<2, 1, 1> for Forced {
    const POSITIONS: [usize; 1] = [0];
    const RATES: [usize; 1] = [1];
    fn jacobian(&self, _: f64, _: &[f64; 2], _: &(), jac: &mut [f64]) {
        jac.copy_from_slice(&[0.0, 1.0, -self.omega.powi(2), 0.0]);
    }
}

impl Forced {
    fn exact(&self, t: f64) -> f64 {
        let (w, f) = (self.omega, self.forcing);
        ((f * t).cos() - (w * t).cos()) / (w * w - f * f)
    }
}

/// Both integrators follow a law in time to their order: each stage is
/// evaluated at its own time (ROS2's second stage at t + h, Dormand-Prince's
/// at its nodes). Evaluated at the step's start instead, ROS2 would be first
/// order here and Dormand-Prince would miss its tolerance.
#[test]
fn a_law_in_time_is_followed_to_each_integrators_order() {
    let o = Forced {
        omega: 3.0,
        forcing: 7.0,
    };
    let error = |h: f64| {
        let mut i = Ros2::<2, 1, 1, (), ()>::new(&o, 0.0, [0.0, 0.0], (), fixed(h));
        i.advance_to(&o, 2.0, ()).unwrap();
        (i.y[0] - o.exact(2.0)).abs()
    };
    let errors = [4e-3, 2e-3, 1e-3].map(error);
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((order - 2.0).abs() < 0.1, "order {order} from {errors:?}");
    }
    let mut d = Dopri5::<2, (), ()>::new(&o, 0.0, [0.0, 0.0], (), 1e-3);
    for k in 1..=4 {
        let t = 0.5 * f64::from(k);
        d.advance_to(&o, t, ()).unwrap();
        assert!(
            (d.y[0] - o.exact(t)).abs() < 1e-9,
            "t {t}: {}",
            d.y[0] - o.exact(t)
        );
    }
}

/// A contact whose state is a step's given code, settling after `self.0` s.
struct Debounced(f64);

impl Switching<1> for Debounced {
    type Branch = i8;
    fn branch(&self, y: &[f64; 1]) -> i8 {
        y[0] as i8
    }
    fn contacts(&self, b: &i8) -> [i8; 2] {
        [*b, 0]
    }
    fn impact(&self, _: &i8, _: &i8) -> bool {
        false
    }
    fn debounce(&self) -> f64 {
        self.0
    }
}

/// The settled count takes a new state once it has lasted the debounce
/// time, wherever the steps end: a bounce that returns in time is no
/// change, a state that lasts is one change however many steps it spans,
/// and with no debounce time it equals the raw count.
#[test]
fn settled_contact_changes_skip_bounces_shorter_than_the_debounce_time() {
    // (step end, state from then on): 1 from 0 s; 2 at 1 s for 0.5 s (a
    // bounce); 1 again; 2 at 3 s for 2 s, seen at coarse step ends; 3 at
    // 5 s for 1.2 s; back to 2 at 6.2 s; 2 to the end.
    let steps = [
        (0.5, 1),
        (1.0, 2),
        (1.5, 1),
        (2.0, 1),
        (3.0, 2),
        (3.25, 2),
        (3.5, 2),
        (5.0, 3),
        (6.2, 2),
        (9.0, 2),
    ];
    let run = |debounce: f64| {
        let system = Debounced(debounce);
        let mut track = super::Track::new(&system, 0.0, &[1.0]);
        for (t, state) in steps {
            track.accept(&system, t, state);
        }
        track.stats
    };
    let stats = run(1.0);
    assert_eq!(stats.contact_changes[0], 5);
    // 1 -> 2 once 2 has lasted (seen at 5 s, after 2 s), 2 -> 3 (1.2 s),
    // 3 -> 2 (seen at 9 s); the 0.5 s bounce to 2 and back is none.
    assert_eq!(stats.settled_contact_changes[0], 3);
    // A 0.4 s debounce lets the 0.5 s bounce through: every change counts.
    assert_eq!(run(0.4).settled_contact_changes[0], 5);
    assert_eq!(run(0.0).settled_contact_changes, run(0.0).contact_changes);
    // Longer than every state but the last: only the last settles.
    assert_eq!(run(2.5).settled_contact_changes[0], 1);
}
