//! Fillet-foundation flexibility of a gear body.
//!
//! A loaded tooth does not sit on a rigid base: the rim under it deforms too.
//! Sainsot, Velex & Duverger (2004) fitted finite-element results of a tooth on an
//! elastic ring to
//!
//! `1/k_f = cos^2(a1) / (E b) [L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2(a1))]`
//!
//! with `u_f` the distance along the tooth centreline from the root circle to where
//! the line of action crosses it, `S_f` the root-circle arc the tooth stands on,
//! and L*, M*, P*, Q* polynomials in `h_fi = r_f / r_int` (root over body inner
//! radius) and the root half-angle `theta_f`.
//!
//! Two fits of that form can be chosen ([`FoundationFit`]): Sainsot's own, and
//! one made to this project's plane-strain finite elements of rack-generated
//! teeth (`tests/fe/foundation.py`, `docs/fe/foundation-fit.json`) over deeper
//! bodies and finer teeth. The second adds in closed form what dominates a deep
//! body, the in-plane twist of the annulus between `r_int` and `r_f` under the
//! load's torque, `(1/r_int^2 - 1/r_f^2) T / (4 pi G b)` seen at the torque's
//! arm; its polynomials, in `1/h_fi` and `ln(1/theta_f)`, hold only the rest,
//! which levels off as the body deepens and grows with the logarithm of the
//! body's scale over the root's, as the compliance of a plane under a load does.
//! The second is the default: the finite elements of the paper's own pairs
//! (docs/model.md, "Checked against finite elements") find Sainsot's term 48 %
//! soft on the first pinion and 35 % short on the 360-tooth wheel, both outside
//! its range, and the FE fit within 2 % of all four rims.
//!
//! A fit is only meaningful inside the domain it was made on: its arguments are
//! held to its own range of `h_fi` and `theta_f`; outside, the argument is
//! clamped (the twist too takes the clamped `h_fi`), `S_f` still uses the true
//! angle, and the clamp is reported. A gear with no bore and no rim is a massive body and takes the top
//! of the fit's `h_fi` range.

use serde::{Deserialize, Serialize};

/// `(A, B, C, D, E, F)` of `X* = A t^2 + B g^2 + C g t + D t + E g + F`, `g` a
/// function of `h_fi` and `t` one of `theta_f` ([`Form`]).
type Coefficients = [f64; 6];

/// How a fit's polynomials make the compliance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Form {
    /// Sainsot's: `g = h_fi`, `t = 1/theta_f`, the polynomials are L*, M*, P*, Q*.
    Sainsot,
    /// The twist of the annulus in closed form plus a rest whose polynomials, in
    /// `g = 1/h_fi` and `t = ln(1/theta_f)`, are L*, M*, P* and S* = P* Q* (the
    /// normal force's term).
    Twist,
}

/// One fit: its form, its polynomials and the domain they hold on.
struct FitTable {
    form: Form,
    /// L*, M*, P* and Q* or S* ([`Form`]).
    polynomials: [Coefficients; 4],
    /// Range of `h_fi` the polynomial arguments are held to.
    h_fi: (f64, f64),
    /// Range of `theta_f` (rad) the polynomial arguments are held to.
    theta_f: (f64, f64),
}

/// Sainsot, Velex & Duverger (2004), fitted for `h_fi` in [1.4, 7] and
/// `theta_f >= 0.012` rad.
const SAINSOT_2004: FitTable = FitTable {
    form: Form::Sainsot,
    polynomials: [
        [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
        [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
        [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
        [
            -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
        ],
    ],
    h_fi: (1.4, 7.0),
    theta_f: (0.012, f64::INFINITY),
};

/// Fitted to the plane-strain finite elements of `tests/fe/foundation.py`
/// (`docs/fe/foundation-fit.json`): unshifted 20 degree standard-rack teeth,
/// z 18 to 360, `h_fi` 1.25 to 12, nu 0.3: the rest of `E b delta_f / F`, E
/// Young's modulus, once the twist is taken out.
const FINITE_ELEMENT: FitTable = FitTable {
    form: Form::Twist,
    polynomials: FE_POLYNOMIALS,
    h_fi: (1.25, 12.0),
    theta_f: (0.0083, 0.168),
};

/// L*, M*, P*, S* of the finite-element fit: `forms.twist.coefficients` of
/// docs/fe/foundation-fit.json, as `tests/fe/foundation.py` prints them.
const FE_POLYNOMIALS: [Coefficients; 4] = [
    [
        -0.0283914309294367,
        -1.8146485564822123,
        0.7216910505124426,
        -0.2653992236602375,
        -1.305935169255051,
        8.690692962715726,
    ],
    [
        -0.033418275669478414,
        -1.039694100758057,
        0.32190505153693694,
        0.08346142157728875,
        -0.31084451661429274,
        0.11137167647590712,
    ],
    [
        0.01091664494785232,
        -1.4304053246754531,
        -0.038105211965955406,
        0.5202104400708668,
        -0.397772721934284,
        1.4544361128387786,
    ],
    [
        0.02220127069530234,
        -0.5694127430737471,
        -0.06932493463952527,
        0.42912392921912784,
        -0.8715725870330703,
        0.8325758778021175,
    ],
];

/// Which coefficients the foundation term takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum FoundationFit {
    /// Sainsot, Velex & Duverger (2004): `h_fi` in [1.4, 7], `theta_f >= 0.012`.
    #[serde(rename = "sainsot")]
    Sainsot2004,
    /// This project's plane-strain finite elements: `h_fi` in [1.25, 12], z 18 to 360.
    /// The default: it covers both of the paper's wheels, which Sainsot's fit
    /// does not, and brings the PEM mean within 16 % of the FE for both pairs.
    #[default]
    #[serde(rename = "fe")]
    FiniteElement,
}

impl FoundationFit {
    fn table(self) -> &'static FitTable {
        match self {
            Self::Sainsot2004 => &SAINSOT_2004,
            Self::FiniteElement => &FINITE_ELEMENT,
        }
    }

    /// Range of `h_fi` the polynomial arguments are held to.
    pub fn h_fi_range(self) -> (f64, f64) {
        self.table().h_fi
    }

    /// Range of `theta_f` (rad) the polynomial arguments are held to.
    pub fn theta_f_range(self) -> (f64, f64) {
        self.table().theta_f
    }
}

impl Form {
    /// One of the fit's polynomials at `h_fi` and `theta_f` (rad), in this
    /// form's arguments.
    fn polynomial(self, c: &Coefficients, h_fi: f64, theta: f64) -> f64 {
        match self {
            // As published, in h_fi and theta_f themselves, so that its values
            // stay those of the earlier releases to the last bit.
            Self::Sainsot => {
                c[0] / (theta * theta)
                    + c[1] * h_fi * h_fi
                    + c[2] * h_fi / theta
                    + c[3] / theta
                    + c[4] * h_fi
                    + c[5]
            }
            Self::Twist => {
                let (g, t) = (1.0 / h_fi, (1.0 / theta).ln());
                c[0] * t * t + c[1] * g * g + c[2] * g * t + c[3] * t + c[4] * g + c[5]
            }
        }
    }
}

/// `value` held to `range`, a clamp noted in `clamped` under `name`.
fn held(name: &str, value: f64, range: (f64, f64), clamped: &mut Vec<String>) -> f64 {
    let at = value.clamp(range.0, range.1);
    if at != value {
        let fitted = if range.1.is_finite() {
            format!("[{}, {}]", range.0, range.1)
        } else {
            format!("from {}", range.0)
        };
        clamped.push(format!(
            "{name} = {value:.4} outside the fitted range {fitted}; polynomials evaluated at {at}"
        ));
    }
    at
}

/// The foundation model of one gear, with its coefficients evaluated once.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Foundation {
    /// Root radius r_f (m).
    #[serde(rename = "root_radius_m")]
    pub root_radius: f64,
    /// Root half-angle theta_f (rad), true value.
    #[serde(rename = "theta_f_rad")]
    pub theta_f: f64,
    /// h_fi used in the polynomials (after clamping).
    pub h_fi: f64,
    /// The fit.
    pub fit: FoundationFit,
    /// L*, M*, P*, Q*.
    pub coefficients: [f64; 4],
    /// `1/r_int^2 - 1/r_f^2` of the annulus whose twist the fit adds (1/m^2; 0:
    /// none), at the `h_fi` above.
    #[serde(rename = "twist_per_m2")]
    pub twist: f64,
    /// What was clamped, if anything.
    pub clamped: Vec<String>,
}

impl Foundation {
    /// The foundation of a gear with root radius `root_radius`, root half-angle
    /// `theta_f` and body inner radius `inner_radius` (`None`: a massive body),
    /// by the coefficients of `fit`.
    pub fn new(
        root_radius: f64,
        theta_f: f64,
        inner_radius: Option<f64>,
        fit: FoundationFit,
    ) -> Self {
        let table = fit.table();
        let mut clamped = Vec::new();
        let h_raw = match inner_radius {
            Some(r) if r > 0.0 => root_radius / r,
            _ => table.h_fi.1,
        };
        let h_fi = held("h_fi = r_f / r_int", h_raw, table.h_fi, &mut clamped);
        let theta = held("theta_f (rad)", theta_f, table.theta_f, &mut clamped);
        let mut coefficients = table
            .polynomials
            .map(|c| table.form.polynomial(&c, h_fi, theta));
        let twist = match table.form {
            Form::Sainsot => 0.0,
            Form::Twist => {
                coefficients[3] /= coefficients[2];
                (h_fi * h_fi - 1.0) / (root_radius * root_radius)
            }
        };
        Self {
            root_radius,
            theta_f,
            h_fi,
            fit,
            coefficients,
            twist,
            clamped,
        }
    }

    /// Foundation compliance (m/N) for a contact whose line of action makes the
    /// angle `alpha1` with the normal to the tooth centreline and crosses the
    /// centreline at `crossing` from the gear centre, on a tooth of face width
    /// `face_width`, modulus `modulus` and shear modulus `shear_modulus` (the
    /// twist's; its torque arm is `crossing cos(alpha1)`).
    pub fn compliance(
        &self,
        alpha1: f64,
        crossing: f64,
        modulus: f64,
        shear_modulus: f64,
        face_width: f64,
    ) -> f64 {
        let [l, m, p, q] = self.coefficients;
        let ratio = (crossing - self.root_radius) / (2.0 * self.root_radius * self.theta_f);
        let (tan, cos) = (alpha1.tan(), alpha1.cos());
        let arm = crossing * cos;
        cos * cos / (modulus * face_width)
            * (l * ratio * ratio + m * ratio + p * (1.0 + q * tan * tan))
            + arm * arm * self.twist / (4.0 * std::f64::consts::PI * shear_modulus * face_width)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_inside_the_domain_match_published_magnitudes() {
        // At h_fi = 2 and theta_f = 0.0335 (a 90-tooth wheel) every X* lies in the
        // ranges that the fit's own outputs span (L* 6.82-6.94, M* 1.08-3.29,
        // P* 2.56-13.47, Q* 0.141-0.62).
        let f = Foundation::new(2.0, 0.0335, Some(1.0), FoundationFit::Sainsot2004);
        let [l, m, p, q] = f.coefficients;
        assert!((6.82..=6.94).contains(&l), "L* {l}");
        assert!((1.08..=3.29).contains(&m), "M* {m}");
        assert!((2.56..=13.47).contains(&p), "P* {p}");
        assert!((0.141..=0.62).contains(&q), "Q* {q}");
        assert!(f.clamped.is_empty());
    }

    #[test]
    fn out_of_domain_arguments_are_clamped_and_reported() {
        let f = Foundation::new(2.0, 0.005, Some(0.1), FoundationFit::Sainsot2004);
        assert_eq!(f.h_fi, 7.0);
        assert_eq!(f.clamped.len(), 2);
        assert_eq!(
            f.coefficients,
            Foundation::new(2.0, 0.012, None, FoundationFit::Sainsot2004).coefficients
        );
        // A massive body (no bore) is the top of the range, without a report.
        assert!(
            Foundation::new(2.0, 0.1, None, FoundationFit::Sainsot2004)
                .clamped
                .is_empty()
        );
    }

    #[test]
    fn sainsots_coefficients_are_unchanged() {
        // The values of the published polynomials, evaluated independently.
        for (h, theta, expected) in [
            (
                2.0,
                0.0335,
                [
                    6.929_691_253_820_45,
                    1.087_047_226_553_798,
                    3.381_949_485_408_777,
                    0.586_338_286_567_164,
                ],
            ),
            (
                5.47,
                0.1,
                [
                    6.922_475_884_26,
                    2.142_192_72,
                    8.539_834_236,
                    0.206_849_560_01,
                ],
            ),
        ] {
            let f = Foundation::new(1.0, theta, Some(1.0 / h), FoundationFit::Sainsot2004);
            for (got, want) in f.coefficients.iter().zip(expected) {
                assert!((got / want - 1.0).abs() < 1e-12, "{got} against {want}");
            }
        }
    }

    /// The FE fit's relative error of `E b delta_f / F` over the committed grid
    /// (docs/fe/foundation-fit.json), as measured when it was fitted: RMS and
    /// largest. A new fit measures them again; they are never widened to pass.
    const FE_FIT_RMS: f64 = 0.00722;
    const FE_FIT_MAX: f64 = 0.0369;

    #[test]
    fn the_fe_fit_reproduces_the_finite_element_grid() {
        let fit: serde_json::Value = serde_json::from_str(include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../docs/fe/foundation-fit.json"
        )))
        .unwrap();
        let number = |v: &serde_json::Value| v.as_f64().unwrap();
        let shear = 1.0 / (2.0 * (1.0 + number(&fit["poisson_ratio"])));
        let (mut sum, mut count, mut worst) = (0.0, 0, 0.0_f64);
        for entry in fit["grid"].as_array().unwrap() {
            let (h, theta) = (number(&entry["h_fi"]), number(&entry["theta_f_rad"]));
            // Unit root radius, modulus and width: the compliance is E b delta_f / F.
            let f = Foundation::new(1.0, theta, Some(1.0 / h), FoundationFit::FiniteElement);
            assert!(f.clamped.is_empty(), "{h} {theta}: {:?}", f.clamped);
            for case in entry["cases"].as_array().unwrap() {
                let crossing = 1.0 + 2.0 * theta * number(&case["u_over_s"]);
                let c = f.compliance(number(&case["a1_rad"]), crossing, 1.0, shear, 1.0);
                let error = c / number(&case["fe"]) - 1.0;
                sum += error * error;
                count += 1;
                worst = worst.max(error.abs());
            }
        }
        let rms = (sum / f64::from(count)).sqrt();
        assert!(rms <= FE_FIT_RMS, "RMS {rms}");
        assert!(worst <= FE_FIT_MAX, "largest {worst}");
    }

    #[test]
    fn the_fe_fit_reports_a_clamp_outside_its_own_range() {
        let fit = FoundationFit::FiniteElement;
        let (lo, hi) = fit.h_fi_range();
        let (theta_lo, theta_hi) = fit.theta_f_range();
        // h_fi = 10 is outside Sainsot's range, inside this one's.
        assert!(
            Foundation::new(1.0, 0.05, Some(0.1), fit)
                .clamped
                .is_empty()
        );
        let deep = Foundation::new(1.0, 0.05, Some(1.0 / (2.0 * hi)), fit);
        assert_eq!(deep.h_fi, hi);
        assert_eq!(deep.clamped.len(), 1);
        assert!(deep.clamped[0].starts_with("h_fi"), "{:?}", deep.clamped);
        let thin = Foundation::new(1.0, 0.05, Some(1.0 / (0.9 * lo)), fit);
        assert_eq!(thin.h_fi, lo);
        for theta in [0.5 * theta_lo, 2.0 * theta_hi] {
            let f = Foundation::new(1.0, theta, Some(0.5), fit);
            assert_eq!(f.clamped.len(), 1);
            assert!(f.clamped[0].starts_with("theta_f"), "{:?}", f.clamped);
            let at = theta.clamp(theta_lo, theta_hi);
            assert_eq!(
                f.coefficients,
                Foundation::new(1.0, at, Some(0.5), fit).coefficients
            );
        }
        // A massive body takes the top of the range, without a report.
        let massive = Foundation::new(1.0, 0.05, None, fit);
        assert_eq!(massive.h_fi, hi);
        assert!(massive.clamped.is_empty());
    }

    #[test]
    fn compliance_scales_inversely_with_modulus_and_width() {
        for fit in [FoundationFit::Sainsot2004, FoundationFit::FiniteElement] {
            let f = Foundation::new(1e-3, 0.1, Some(0.5e-3), fit);
            let c1 = f.compliance(0.3, 1.2e-3, 200e9, 80e9, 5e-3);
            let c2 = f.compliance(0.3, 1.2e-3, 400e9, 160e9, 10e-3);
            assert!((c1 / c2 - 4.0).abs() < 1e-12);
        }
    }
}
