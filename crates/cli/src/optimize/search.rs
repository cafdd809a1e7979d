//! The search: a bounded, mixed discrete-continuous minimisation of an
//! expensive objective within an evaluation budget.
//!
//! The discrete variables are enumerated (every combination of their
//! values); over the continuous ones argmin's Nelder-Mead runs for each
//! combination with an equal share of the budget. Bounds are kept by the
//! change of variable `x = lo + (hi - lo) (1 + sin z) / 2`: the simplex moves
//! freely in `z`, every point it proposes is inside the box, and the box's
//! edges are reachable. A point proposed twice is evaluated once: with
//! common random numbers the objective of a candidate is a deterministic
//! function of it, so the second evaluation would return the same number.

use std::cell::RefCell;
use std::collections::BTreeMap;

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;

/// What one variable may take.
#[derive(Debug, Clone, PartialEq)]
pub enum Domain {
    /// Any value in `[lo, hi]`.
    Continuous {
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
    /// One of these (number for ordering and figures, text for the edit).
    Discrete(Vec<(f64, String)>),
}

/// A variable: a scenario key and its domain.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The scenario key.
    pub key: String,
    /// Its domain.
    pub domain: Domain,
}

/// One candidate: a value per variable, as the edit writes it.
pub type Point = Vec<String>;

/// Nelder-Mead runs per combination at most (the first and its restarts).
const RESTARTS: usize = 6;

/// Bases of the Halton sequence, one per continuous variable (cycled).
const PRIMES: [usize; 8] = [2, 3, 5, 7, 11, 13, 17, 19];

/// The `k`-th element of the van der Corput sequence in `base` (0 at k = 0,
/// then 1/2, 1/4, 3/4, ... in base 2): evenly spread points of [0, 1).
/// The centre of the box is the first sample, so it is shifted by a half.
fn halton(k: usize, base: usize) -> f64 {
    let (mut k, mut f, mut r) = (k, 1.0, 0.0);
    while k > 0 {
        f /= base as f64;
        r += f * (k % base) as f64;
        k /= base;
    }
    (r + 0.5).fract()
}

/// The shortest text that reads back as `v` (the edit and the history's key).
pub fn text(v: f64) -> String {
    format!("{v:?}")
}

/// The continuous value at simplex coordinate `z`.
fn bounded(z: f64, lo: f64, hi: f64) -> f64 {
    (lo + (hi - lo) * 0.5 * (1.0 + z.sin())).clamp(lo, hi)
}

/// The objective of one combination, seen by the simplex in `z`.
type Cost<'b> = &'b mut dyn FnMut(&Point) -> Result<Option<f64>, String>;

struct Objective<'a, 'b> {
    continuous: Vec<(usize, f64, f64)>,
    fixed: Point,
    cost: &'a RefCell<Cost<'b>>,
    failure: &'a RefCell<Option<String>>,
    /// The best simplex coordinate seen and its cost (where a restart centres).
    best: RefCell<Option<(Vec<f64>, f64)>>,
    /// The whole budget is spent.
    exhausted: RefCell<bool>,
}

impl Objective<'_, '_> {
    fn point(&self, z: &[f64]) -> Point {
        let mut point = self.fixed.clone();
        for ((i, lo, hi), z) in self.continuous.iter().zip(z) {
            point[*i] = text(bounded(*z, *lo, *hi));
        }
        point
    }
}

impl CostFunction for Objective<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, z: &Self::Param) -> Result<f64, Error> {
        let point = self.point(z);
        match (self.cost.borrow_mut())(&point) {
            Ok(Some(v)) => {
                let mut best = self.best.borrow_mut();
                if best.as_ref().is_none_or(|(_, b)| v < *b) {
                    *best = Some((z.clone(), v));
                }
                Ok(v)
            }
            // The budget is spent: stop this simplex.
            Ok(None) => {
                *self.exhausted.borrow_mut() = true;
                Err(Error::msg("budget spent"))
            }
            Err(e) => {
                *self.failure.borrow_mut() = Some(e.clone());
                Err(Error::msg(e))
            }
        }
    }
}

/// How many combinations the discrete variables' values make (None beyond
/// `usize`), counted without building them.
pub fn combinations(variables: &[Variable]) -> Option<usize> {
    variables.iter().try_fold(1usize, |n, v| match &v.domain {
        Domain::Discrete(values) => n.checked_mul(values.len()),
        Domain::Continuous { .. } => Some(n),
    })
}

/// Minimises over `variables` within `budget` distinct evaluations of
/// `cost`, which returns the objective of a point, `Ok(None)` once the
/// budget is spent (the caller counts), or an error that stops the search.
/// The evaluations themselves are the caller's record (its history); this
/// returns only how the search ended.
pub fn minimize(
    variables: &[Variable],
    budget: usize,
    cost: &mut dyn FnMut(&Point) -> Result<Option<f64>, String>,
) -> Result<(), String> {
    let discrete: Vec<(usize, &Vec<(f64, String)>)> = variables
        .iter()
        .enumerate()
        .filter_map(|(i, v)| match &v.domain {
            Domain::Discrete(values) => Some((i, values)),
            Domain::Continuous { .. } => None,
        })
        .collect();
    let continuous: Vec<(usize, f64, f64)> = variables
        .iter()
        .enumerate()
        .filter_map(|(i, v)| match v.domain {
            Domain::Continuous { lo, hi } => Some((i, lo, hi)),
            Domain::Discrete(_) => None,
        })
        .collect();
    // Every combination of the discrete values, the first variable slowest.
    let mut combinations: Vec<Point> = vec![vec![String::new(); variables.len()]];
    for (i, values) in &discrete {
        combinations = combinations
            .into_iter()
            .flat_map(|c| {
                values.iter().map(move |(_, t)| {
                    let mut c = c.clone();
                    c[*i] = t.clone();
                    c
                })
            })
            .collect();
    }
    let share = (budget / combinations.len()).max(1);
    let cell = RefCell::new(cost);
    let failure = RefCell::new(None);
    for fixed in combinations {
        if continuous.is_empty() {
            let point = fixed.clone();
            match (cell.borrow_mut())(&point) {
                Ok(_) => continue,
                Err(e) => return Err(e),
            }
        }
        // First a space-filling sample of the box (a Halton sequence, a
        // quarter of the share): Nelder-Mead is a local method and the
        // drive's objectives have narrow valleys (a sine load helps only at
        // the input's frequency and the right phase). Then a simplex around
        // the best point, each vertex a sixth of the box away along one
        // axis; when it has converged with budget left, a smaller one around
        // the best point so far (restarts keep Nelder-Mead from stalling on
        // a degenerate simplex).
        let n = continuous.len();
        let objective = Objective {
            continuous: continuous.clone(),
            fixed,
            cost: &cell,
            failure: &failure,
            best: RefCell::new(None),
            exhausted: RefCell::new(false),
        };
        let spent = RefCell::new(0usize);
        let limited = Limited {
            inner: &objective,
            spent: &spent,
            share,
        };
        let samples = if share >= 4 * (n + 2) { share / 4 } else { 1 };
        for k in 0..samples {
            // The centre first (k = 0), then Halton points.
            let z: Vec<f64> = (0..n)
                .map(|d| (2.0 * halton(k, PRIMES[d % PRIMES.len()]) - 1.0).asin())
                .collect();
            let _ = limited.cost(&z);
            if limited.stopped() {
                break;
            }
        }
        if let Some(e) = failure.borrow_mut().take() {
            return Err(e);
        }
        let mut centre = objective
            .best
            .borrow()
            .as_ref()
            .map_or(vec![0.0; n], |(z, _)| z.clone());
        let mut step = 0.5;
        for _ in 0..RESTARTS {
            let before = *spent.borrow();
            let mut simplex = vec![centre.clone()];
            for k in 0..n {
                let mut v = centre.clone();
                v[k] += step;
                simplex.push(v);
            }
            let limited = Limited {
                inner: &objective,
                spent: &spent,
                share,
            };
            if limited.stopped() {
                break;
            }
            let solver = NelderMead::new(simplex)
                .with_sd_tolerance(0.0)
                .map_err(|e| e.to_string())?;
            let _ = Executor::new(limited, solver)
                .configure(|state| state.max_iters(share as u64))
                .run();
            if limited.stopped() || *spent.borrow() == before {
                break;
            }
            if let Some((z, _)) = objective.best.borrow().as_ref() {
                centre = z.clone();
            }
            step *= 0.5;
        }
        if let Some(e) = failure.borrow_mut().take() {
            return Err(e);
        }
    }
    Ok(())
}

/// An objective that refuses more than `share` calls (this combination's
/// part of the budget).
#[derive(Clone, Copy)]
struct Limited<'a, 'b, 'c> {
    inner: &'a Objective<'b, 'c>,
    spent: &'a RefCell<usize>,
    share: usize,
}

impl CostFunction for Limited<'_, '_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    /// Never an error: argmin's Nelder-Mead unwraps the costs of its first
    /// simplex, so a spent share or budget, an interruption or a failed run
    /// gives an infinite cost (which no comparison prefers) and the search
    /// reads why it ended from [`Limited::stopped`].
    fn cost(&self, z: &Self::Param) -> Result<f64, Error> {
        let mut spent = self.spent.borrow_mut();
        if *spent >= self.share {
            return Ok(f64::INFINITY);
        }
        *spent += 1;
        drop(spent);
        Ok(self.inner.cost(z).unwrap_or(f64::INFINITY))
    }
}

impl Limited<'_, '_, '_> {
    /// The share or the budget is spent, or an evaluation failed.
    fn stopped(&self) -> bool {
        *self.spent.borrow() >= self.share
            || *self.inner.exhausted.borrow()
            || self.inner.failure.borrow().is_some()
    }
}

/// A cache in front of an objective: each distinct point is evaluated once,
/// and at most `budget` points are. Returns the records in order.
pub struct Budgeted<F> {
    /// The objective of a new point.
    pub evaluate: F,
    /// Distinct points allowed.
    pub budget: usize,
    /// Points evaluated, in order, with their objective.
    pub record: Vec<(Point, f64)>,
    index: BTreeMap<Point, f64>,
}

impl<F: FnMut(&Point) -> Result<f64, String>> Budgeted<F> {
    /// Wraps `evaluate`.
    pub fn new(evaluate: F, budget: usize) -> Self {
        Self {
            evaluate,
            budget,
            record: Vec::new(),
            index: BTreeMap::new(),
        }
    }

    /// The objective of `point`: cached, new, or `None` past the budget.
    pub fn call(&mut self, point: &Point) -> Result<Option<f64>, String> {
        if let Some(v) = self.index.get(point) {
            return Ok(Some(*v));
        }
        if self.record.len() >= self.budget {
            return Ok(None);
        }
        let v = (self.evaluate)(point)?;
        self.index.insert(point.clone(), v);
        self.record.push((point.clone(), v));
        Ok(Some(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(
        variables: &[Variable],
        budget: usize,
        f: impl Fn(&[f64]) -> f64,
    ) -> (Point, f64, usize) {
        let mut b = Budgeted::new(
            |p: &Point| {
                Ok(f(&p
                    .iter()
                    .map(|t| t.parse::<f64>().unwrap())
                    .collect::<Vec<_>>()))
            },
            budget,
        );
        minimize(variables, budget, &mut |p| b.call(p)).unwrap();
        let (p, v) = b
            .record
            .iter()
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap()
            .clone();
        (p, v, b.record.len())
    }

    fn box_(lo: f64, hi: f64, key: &str) -> Variable {
        Variable {
            key: key.into(),
            domain: Domain::Continuous { lo, hi },
        }
    }

    #[test]
    fn finds_a_shifted_quadratic_inside_its_bounds() {
        let vars = [box_(-5.0, 5.0, "x"), box_(0.0, 10.0, "y")];
        let (p, v, used) = run(&vars, 200, |x| {
            (x[0] - 1.3).powi(2) + 3.0 * (x[1] - 7.2).powi(2)
        });
        assert!(used <= 200);
        let x: Vec<f64> = p.iter().map(|t| t.parse().unwrap()).collect();
        assert!(
            (x[0] - 1.3).abs() < 1e-3 && (x[1] - 7.2).abs() < 1e-3,
            "{x:?} {v}"
        );
        // A minimum on the boundary is reached (the sine map touches it).
        let (p, _, _) = run(&[box_(0.0, 1.0, "x")], 100, |x| (x[0] + 2.0).powi(2));
        assert!(p[0].parse::<f64>().unwrap() < 1e-6, "{p:?}");
    }

    #[test]
    fn the_space_filling_start_finds_a_narrow_well_away_from_the_centre() {
        // A broad well at the centre, where Nelder-Mead alone would settle,
        // and a narrow, deeper one near the edge.
        let f = |x: &[f64]| {
            -0.5 * (-(x[0] - 0.5).powi(2) / 0.1).exp()
                - 2.0 * (-(x[0] - 0.9).powi(2) / 0.0018).exp()
        };
        let (p, v, _) = run(&[box_(0.0, 1.0, "x")], 60, f);
        let x: f64 = p[0].parse().unwrap();
        assert!((x - 0.9).abs() < 1e-3, "{x} {v}");
        assert_eq!(halton(0, 2), 0.5);
        assert_eq!(halton(1, 2), 0.0);
        assert_eq!(halton(2, 2), 0.75);
        assert!((halton(1, 3) - (1.0 / 3.0 + 0.5)).abs() < 1e-15);
    }

    #[test]
    fn follows_the_rosenbrock_valley() {
        let vars = [box_(-2.0, 2.0, "x"), box_(-1.0, 3.0, "y")];
        let (p, v, used) = run(&vars, 600, |x| {
            (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
        });
        let x: Vec<f64> = p.iter().map(|t| t.parse().unwrap()).collect();
        assert!(used <= 600);
        assert!(
            (x[0] - 1.0).abs() < 1e-2 && (x[1] - 1.0).abs() < 2e-2,
            "{x:?} {v}"
        );
    }

    #[test]
    fn mixes_discrete_and_continuous_variables() {
        // The best grade is 5 only with its own optimum of x: the search must
        // look at every grade.
        let vars = [
            Variable {
                key: "grade".into(),
                domain: Domain::Discrete(
                    [4.0, 5.0, 6.0]
                        .iter()
                        .map(|g| (*g, format!("{g}")))
                        .collect(),
                ),
            },
            box_(0.0, 1.0, "x"),
        ];
        let (p, v, used) = run(&vars, 240, |x| {
            let offset = [2.0, 0.5, 1.0][(x[0] - 4.0) as usize];
            offset + (x[1] - 0.1 * x[0]).powi(2)
        });
        assert!(used <= 240);
        assert_eq!(p[0], "5");
        assert!((p[1].parse::<f64>().unwrap() - 0.5).abs() < 1e-3, "{p:?}");
        assert!((v - 0.5).abs() < 1e-6);
        // Discrete only: every combination once.
        let (_, _, used) = run(&vars[..1], 10, |x| x[0]);
        assert_eq!(used, 3);
    }

    #[test]
    fn a_budget_below_the_first_simplex_or_a_stop_inside_it_ends_the_search_cleanly() {
        // Three continuous keys: the first simplex has four vertices. A
        // budget of 3 per combination (and a stop at the third call) ends
        // inside it, where argmin would unwrap an error cost.
        let vars = [
            box_(0.0, 1.0, "x"),
            box_(0.0, 1.0, "y"),
            box_(0.0, 1.0, "z"),
            Variable {
                key: "g".into(),
                domain: Domain::Discrete(vec![(5.0, "5".into()), (6.0, "6".into())]),
            },
        ];
        let mut b = Budgeted::new(|_: &Point| Ok(1.0), 6);
        minimize(&vars, 6, &mut |p| b.call(p)).unwrap();
        assert!(b.record.len() <= 6);
        for g in ["5", "6"] {
            assert!(
                b.record.iter().any(|(p, _)| p[3] == g),
                "grade {g} not tried"
            );
        }
        let mut calls = 0;
        let stopped = minimize(&vars, 40, &mut |_| {
            calls += 1;
            if calls == 3 {
                Err("interrupted".to_string())
            } else {
                Ok(Some(1.0))
            }
        });
        assert_eq!(stopped, Err("interrupted".to_string()));
        assert_eq!(calls, 3);
    }

    #[test]
    fn a_point_seen_again_is_not_evaluated_again() {
        let mut calls = 0;
        let mut b = Budgeted::new(
            |_: &Point| {
                calls += 1;
                Ok(1.0)
            },
            2,
        );
        let p = vec!["0.5".to_string()];
        assert_eq!(b.call(&p), Ok(Some(1.0)));
        assert_eq!(b.call(&p), Ok(Some(1.0)));
        assert_eq!(b.call(&vec!["0.6".into()]), Ok(Some(1.0)));
        assert_eq!(b.call(&vec!["0.7".into()]), Ok(None), "past the budget");
        drop(b);
        assert_eq!(calls, 2);
    }
}
