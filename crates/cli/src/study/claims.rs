//! Deciding a claim: each `[[claim.test]]` rule over the paired seeds gives
//! a verdict with the numbers behind it; the claim is `reproduced` when every
//! test is, `opposite` when a test finds the other direction and none
//! agrees, `not resolved` when a test cannot be decided (a unit it reads
//! has failed runs, or a per cent of a zero mean), else `not reproduced`.

use serde::Serialize;

use super::file::{Expect, TestSpec};
use crate::compare::{Paired, mean_ci, paired};

/// A verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// What the paper says holds, with 95 % confidence.
    Reproduced,
    /// It cannot be said with 95 % confidence (or the data fail it).
    NotReproduced,
    /// The opposite holds, with 95 % confidence.
    Opposite,
    /// The data cannot decide it: a run it rests on failed, or its rule
    /// is undefined on them (a per cent of a zero mean).
    NotResolved,
}

impl Verdict {
    /// As the report writes it.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::NotReproduced => "not reproduced",
            Verdict::Opposite => "opposite",
            Verdict::NotResolved => "not resolved",
        }
    }

    /// The verdict of a claim from its tests'.
    pub fn of_all(tests: &[Verdict]) -> Verdict {
        if tests.is_empty() || tests.contains(&Verdict::NotResolved) {
            Verdict::NotResolved
        } else if !tests.is_empty() && tests.iter().all(|v| *v == Verdict::Reproduced) {
            Verdict::Reproduced
        } else if tests.contains(&Verdict::Opposite) && !tests.contains(&Verdict::Reproduced) {
            Verdict::Opposite
        } else {
            Verdict::NotReproduced
        }
    }
}

/// The outcome of one test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// The verdict.
    pub verdict: Verdict,
    /// What was found, in words and numbers.
    pub finding: String,
    /// How close the verdict came to changing: the distance of the deciding
    /// interval bound from the decision boundary, in half-widths of the
    /// interval (small: a verdict that hinges on small differences).
    pub margin: f64,
    /// The paired statistics behind it (per comparison made).
    pub statistics: Vec<Comparison>,
}

/// One paired comparison of a test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// What is compared: `B metric vs A metric`.
    pub what: String,
    /// The statistics.
    #[serde(flatten)]
    pub paired: Paired,
}

/// Per seed, a unit's metric (None where the run failed).
pub type Values = Vec<Option<f64>>;

/// Where the tests read their data: a unit's metric over the seeds, in seed order.
pub trait Data {
    /// The values of `metric` for `unit`.
    fn values(&self, unit: &str, metric: &str) -> Values;
    /// The unit ids of a sweep with their values, in order.
    fn sweep(&self, sweep: &str) -> Vec<(String, f64)>;
}

/// A unit's `metric` at every seed, or why no test can rest on it: a
/// failed run would leave the pairing to the runs that happened to succeed
/// (failures are not random: they come with the conditions), and a value
/// that is not a number decides nothing.
fn complete(data: &dyn Data, unit: &str, metric: &str) -> Result<Vec<f64>, String> {
    let values = data.values(unit, metric);
    let failed = values.iter().filter(|v| v.is_none()).count();
    if failed > 0 {
        return Err(format!(
            "{unit}: {failed} of its {} runs failed, so no verdict rests on it",
            values.len()
        ));
    }
    let values: Vec<f64> = values.into_iter().flatten().collect();
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(format!("{metric} of {unit} is {v} in a run")),
        None => Ok(values),
    }
}

/// A value of metric `metric` for the report: angles in urad, fractions as
/// they are, with four significant digits.
pub fn show(metric: &str, v: f64) -> String {
    if metric.ends_with("_rad") {
        format!("{} urad", significant(v * 1e6))
    } else {
        significant(v)
    }
}

fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{v:.digits$}")
}

fn pct(v: f64) -> String {
    format!("{v:+.1} %")
}

/// The paired comparison of `metric_b` of `b` against `metric` of `a`.
fn compare(
    what: String,
    data: &dyn Data,
    (a, metric): (&str, &str),
    (b, metric_b): (&str, &str),
) -> Result<Comparison, String> {
    let (x, y) = (complete(data, a, metric)?, complete(data, b, metric_b)?);
    let paired =
        paired(&x, &y).ok_or_else(|| format!("{what}: fewer than two seeds, so no interval"))?;
    if paired.mean_a == 0.0 {
        return Err(format!(
            "{what}: the mean of {a} is 0, so a change in per cent of it is undefined"
        ));
    }
    Ok(Comparison { what, paired })
}

/// B - A and its interval in per cent of |A's mean|, so that the direction
/// reads the same for negative metrics (the LTE's mean).
fn relative(p: &Paired) -> (f64, [f64; 2]) {
    let scale = 100.0 / p.mean_a.abs();
    (p.diff * scale, p.ci95.map(|x| x * scale))
}

fn describe(c: &Comparison, metric: &str) -> String {
    let p = &c.paired;
    let (diff, ci) = relative(p);
    format!(
        "{}: {} +- {} against {} +- {} (n = {}), B - A {} [{}, {}]",
        c.what,
        show(metric, p.mean_b),
        show(metric, p.std_b),
        show(metric, p.mean_a),
        show(metric, p.std_a),
        p.n,
        pct(diff),
        pct(ci[0]),
        pct(ci[1])
    )
}

/// The interval's distance from a boundary in half-widths.
fn margin(bound: f64, boundary: f64, ci: [f64; 2]) -> f64 {
    let half = 0.5 * (ci[1] - ci[0]);
    if half > 0.0 {
        (bound - boundary).abs() / half
    } else {
        f64::INFINITY
    }
}

/// Decides `test` on `data`; an error when the data cannot decide it (a
/// failed run, a per cent of a zero mean), which the report shows as `not
/// resolved`.
pub fn decide(test: &TestSpec, data: &dyn Data) -> Result<Outcome, String> {
    match test {
        TestSpec::Paired {
            a,
            b,
            metric,
            metric_b,
            expect,
            margin_pct,
        } => {
            let mb = metric_b.as_deref().unwrap_or(metric);
            let what = if mb == metric {
                format!("{metric} of {b} vs {a}")
            } else {
                format!("{mb} of {b} vs {metric} of {a}")
            };
            let c = compare(what, data, (a, metric), (b, mb))?;
            let (_, [lo, hi]) = relative(&c.paired);
            let m = *margin_pct;
            let (verdict, boundary, bound) = match expect {
                Expect::Higher if lo > m => (Verdict::Reproduced, m, lo),
                Expect::Higher if hi < 0.0 => (Verdict::Opposite, 0.0, hi),
                Expect::Higher => (Verdict::NotReproduced, m, lo),
                Expect::Lower if hi < -m => (Verdict::Reproduced, -m, hi),
                Expect::Lower if lo > 0.0 => (Verdict::Opposite, 0.0, lo),
                Expect::Lower => (Verdict::NotReproduced, -m, hi),
                Expect::Same if -m < lo && hi < m => {
                    (Verdict::Reproduced, m, lo.abs().max(hi.abs()))
                }
                Expect::Same => (Verdict::NotReproduced, m, lo.abs().max(hi.abs())),
            };
            let rule = match expect {
                Expect::Higher => format!("expected B higher by more than {m} %"),
                Expect::Lower => format!("expected B lower by more than {m} %"),
                Expect::Same => format!("expected within +-{m} %"),
            };
            Ok(Outcome {
                verdict,
                finding: format!("{} ({rule})", describe(&c, metric)),
                margin: margin(bound, boundary, [lo, hi]),
                statistics: vec![c],
            })
        }
        TestSpec::Ratio {
            a,
            b,
            metric,
            at_least,
        } => {
            let c = compare(
                format!("{metric} of {b} vs {a}"),
                data,
                (a, metric),
                (b, metric),
            )?;
            let (x, y) = (complete(data, a, metric)?, complete(data, b, metric)?);
            let logs: Vec<f64> = x
                .iter()
                .zip(&y)
                .filter(|(p, q)| **p > 0.0 && **q > 0.0)
                .map(|(p, q)| (q / p).ln())
                .collect();
            let n = logs.len();
            if n < 2 {
                return Err(format!(
                    "{metric} of {b} / {a}: fewer than two seeds with positive values"
                ));
            }
            let (mean, _, half) = mean_ci(&logs).expect("two values at least (checked)");
            let ci = [(mean - half).exp(), (mean + half).exp()];
            let ratio = mean.exp();
            let (verdict, boundary, bound) = if ci[0] >= *at_least {
                (Verdict::Reproduced, at_least.ln(), mean - half)
            } else if ci[1] <= 1.0 {
                (Verdict::Opposite, 0.0, mean + half)
            } else {
                (Verdict::NotReproduced, at_least.ln(), mean - half)
            };
            Ok(Outcome {
                verdict,
                finding: format!(
                    "{metric} of {b} / {a}: geometric mean ratio {} [{}, {}] over {n} seeds ({} against {}; claimed at least {at_least})",
                    significant(ratio),
                    significant(ci[0]),
                    significant(ci[1]),
                    show(metric, c.paired.mean_b),
                    show(metric, c.paired.mean_a),
                ),
                margin: margin(bound, boundary, [mean - half, mean + half]),
                statistics: vec![c],
            })
        }
        TestSpec::Argmin { sweep, metric, at } => {
            let points = data.sweep(sweep);
            let means: Vec<(String, f64, f64)> = points
                .iter()
                .map(|(unit, value)| {
                    let v = complete(data, unit, metric)?;
                    Ok((unit.clone(), *value, v.iter().sum::<f64>() / v.len() as f64))
                })
                .collect::<Result<_, String>>()?;
            let (best_unit, best, best_mean) = means
                .iter()
                .min_by(|x, y| x.2.total_cmp(&y.2))
                .cloned()
                .ok_or_else(|| format!("sweep {sweep}: no successful run"))?;
            let claimed = points
                .iter()
                .find(|(_, v)| v == at)
                .map(|(u, _)| u.clone())
                .ok_or_else(|| format!("sweep {sweep}: no value {at}"))?;
            let list = means
                .iter()
                .map(|(_, v, m)| format!("{v}: {}", show(metric, *m)))
                .collect::<Vec<_>>()
                .join(", ");
            if best == *at {
                // The claimed value against each other one: how sure is the minimum?
                let mut rivals = Vec::new();
                for (unit, _) in points.iter().filter(|(_, v)| v != at) {
                    let c = compare(
                        format!("{metric} of {unit} vs {claimed}"),
                        data,
                        (&claimed, metric),
                        (unit, metric),
                    )?;
                    rivals.push((unit.clone(), c));
                }
                let closest = rivals
                    .iter()
                    .min_by(|x, y| x.1.paired.ci95[0].total_cmp(&y.1.paired.ci95[0]));
                let (margin_, note) = match closest {
                    Some((unit, c)) => (
                        margin(c.paired.ci95[0], 0.0, c.paired.ci95),
                        format!(
                            "; the nearest rival {unit} is {} [{}, {}] above it",
                            pct(c.paired.diff_pct),
                            pct(c.paired.ci95_pct[0]),
                            pct(c.paired.ci95_pct[1])
                        ),
                    ),
                    None => (f64::INFINITY, String::new()),
                };
                Ok(Outcome {
                    verdict: Verdict::Reproduced,
                    finding: format!("{metric} is lowest at {sweep} = {at} (means: {list}){note}"),
                    margin: margin_,
                    statistics: rivals.into_iter().map(|(_, c)| c).collect(),
                })
            } else {
                let c = compare(
                    format!("{metric} of {claimed} vs {best_unit}"),
                    data,
                    (&best_unit, metric),
                    (&claimed, metric),
                )?;
                let finding = format!(
                    "{metric} is lowest at {sweep} = {best} ({}), not {at}: there it is {} [{}, {}] higher (means: {list})",
                    show(metric, best_mean),
                    pct(c.paired.diff_pct),
                    pct(c.paired.ci95_pct[0]),
                    pct(c.paired.ci95_pct[1]),
                );
                Ok(Outcome {
                    verdict: Verdict::NotReproduced,
                    finding,
                    margin: margin(c.paired.ci95[0], 0.0, c.paired.ci95),
                    statistics: vec![c],
                })
            }
        }
        TestSpec::LargestReduction {
            a,
            b,
            metrics,
            expected,
        } => {
            let statistics = metrics
                .iter()
                .map(|m| compare(format!("{m} of {b} vs {a}"), data, (a, m), (b, m)))
                .collect::<Result<Vec<_>, _>>()?;
            let (most, c) = metrics
                .iter()
                .zip(&statistics)
                .min_by(|x, y| x.1.paired.diff_pct.total_cmp(&y.1.paired.diff_pct))
                .expect("metrics is not empty (checked)");
            let list = metrics
                .iter()
                .zip(&statistics)
                .map(|(m, c)| format!("{m} {}", pct(c.paired.diff_pct)))
                .collect::<Vec<_>>()
                .join(", ");
            let expected_change = metrics
                .iter()
                .zip(&statistics)
                .find(|(m, _)| *m == expected)
                .map(|(_, c)| c.paired.diff_pct)
                .ok_or_else(|| format!("expected {expected:?} is not in metrics"))?;
            let verdict = if most == expected {
                Verdict::Reproduced
            } else {
                Verdict::NotReproduced
            };
            Ok(Outcome {
                verdict,
                finding: format!(
                    "B - A per metric: {list}; the largest reduction is {most} ({}), {expected} {}",
                    pct(c.paired.diff_pct),
                    pct(expected_change)
                ),
                margin: (expected_change - c.paired.diff_pct).abs(),
                statistics,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    struct Table(BTreeMap<(String, String), Values>, Vec<(String, f64)>);

    impl Data for Table {
        fn values(&self, unit: &str, metric: &str) -> Values {
            self.0
                .get(&(unit.to_string(), metric.to_string()))
                .cloned()
                .unwrap_or_default()
        }
        fn sweep(&self, _: &str) -> Vec<(String, f64)> {
            self.1.clone()
        }
    }

    fn table(entries: &[(&str, &[f64])]) -> Table {
        Table(
            entries
                .iter()
                .map(|(u, v)| {
                    (
                        (u.to_string(), "lte_pp_rad".to_string()),
                        v.iter().map(|x| Some(*x)).collect(),
                    )
                })
                .collect(),
            vec![
                ("s[1]".into(), 1.0),
                ("s[2]".into(), 2.0),
                ("s[3]".into(), 3.0),
            ],
        )
    }

    fn paired_test(expect: Expect, margin_pct: f64) -> TestSpec {
        TestSpec::Paired {
            a: "a".into(),
            b: "b".into(),
            metric: "lte_pp_rad".into(),
            metric_b: None,
            expect,
            margin_pct,
        }
    }

    #[test]
    fn paired_verdicts_follow_the_interval() {
        // b = 2 a + small noise: clearly higher, never lower, not the same.
        let a = [1.0, 1.1, 0.9, 1.05, 0.95];
        let b = [2.0, 2.3, 1.8, 2.1, 1.9];
        let data = table(&[("a", &a), ("b", &b)]);
        let v = |e, m| decide(&paired_test(e, m), &data).unwrap().verdict;
        assert_eq!(v(Expect::Higher, 0.0), Verdict::Reproduced);
        assert_eq!(v(Expect::Higher, 50.0), Verdict::Reproduced);
        // +100 % is not more than +150 %: the margin decides.
        assert_eq!(v(Expect::Higher, 150.0), Verdict::NotReproduced);
        assert_eq!(v(Expect::Lower, 0.0), Verdict::Opposite);
        assert_eq!(v(Expect::Same, 10.0), Verdict::NotReproduced);
        // Equal pairs up to noise that averages out: the same within 5 %.
        let c = [1.01, 1.09, 0.91, 1.04, 0.96];
        let same = table(&[("a", &a), ("b", &c)]);
        assert_eq!(
            decide(&paired_test(Expect::Same, 5.0), &same)
                .unwrap()
                .verdict,
            Verdict::Reproduced
        );
        assert_eq!(
            decide(&paired_test(Expect::Higher, 0.0), &same)
                .unwrap()
                .verdict,
            Verdict::NotReproduced
        );
    }

    #[test]
    fn ratio_and_argmin_and_claims() {
        let a = [1.0, 2.0, 4.0];
        let b = [20.0, 41.0, 79.0];
        let data = table(&[("a", &a), ("b", &b)]);
        let ratio = |at_least| TestSpec::Ratio {
            a: "a".into(),
            b: "b".into(),
            metric: "lte_pp_rad".into(),
            at_least,
        };
        assert_eq!(
            decide(&ratio(10.0), &data).unwrap().verdict,
            Verdict::Reproduced
        );
        assert_eq!(
            decide(&ratio(30.0), &data).unwrap().verdict,
            Verdict::NotReproduced
        );
        let flipped = table(&[("a", &b), ("b", &a)]);
        assert_eq!(
            decide(&ratio(10.0), &flipped).unwrap().verdict,
            Verdict::Opposite
        );
        // A minimum at 2, clearly: reproduced at 2, not at 3.
        let sweep = table(&[
            ("s[1]", &[3.0, 3.1, 2.9]),
            ("s[2]", &[1.0, 1.2, 0.9]),
            ("s[3]", &[2.0, 2.2, 1.9]),
        ]);
        let argmin = |at| TestSpec::Argmin {
            sweep: "s".into(),
            metric: "lte_pp_rad".into(),
            at,
        };
        assert_eq!(
            decide(&argmin(2.0), &sweep).unwrap().verdict,
            Verdict::Reproduced
        );
        let miss = decide(&argmin(3.0), &sweep).unwrap();
        assert_eq!(miss.verdict, Verdict::NotReproduced);
        assert!(miss.finding.contains("lowest at s = 2"), "{}", miss.finding);
        use Verdict::*;
        assert_eq!(Verdict::of_all(&[Reproduced, Reproduced]), Reproduced);
        assert_eq!(Verdict::of_all(&[Reproduced, Opposite]), NotReproduced);
        assert_eq!(Verdict::of_all(&[NotReproduced, Opposite]), Opposite);
        assert_eq!(Verdict::of_all(&[]), NotResolved);
        assert_eq!(Verdict::of_all(&[Reproduced, NotResolved]), NotResolved);
        assert_eq!(Verdict::of_all(&[Opposite, NotResolved]), NotResolved);
    }

    /// A failed run, a NaN or a zero mean leaves a test undecided (the
    /// report's "not resolved"), never decided on what is left.
    #[test]
    fn failed_runs_and_zero_means_decide_nothing() {
        let mut data = table(&[("a", &[1.0, 2.0, 3.0]), ("b", &[2.0, 3.0, 4.0])]);
        let higher = paired_test(Expect::Higher, 0.0);
        assert_eq!(decide(&higher, &data).unwrap().verdict, Verdict::Reproduced);
        let key = ("b".to_string(), "lte_pp_rad".to_string());
        data.0.insert(key.clone(), vec![Some(2.0), None, Some(4.0)]);
        let e = decide(&higher, &data).unwrap_err();
        assert!(e.contains("b: 1 of its 3 runs failed"), "{e}");
        data.0
            .insert(key, vec![Some(2.0), Some(f64::NAN), Some(4.0)]);
        let e = decide(&higher, &data).unwrap_err();
        assert!(e.contains("is NaN"), "{e}");
        // B - A in per cent of a zero mean: undefined, in every rule using it.
        let zero = table(&[("a", &[0.0, 0.0, 0.0]), ("b", &[2.0, 3.0, 4.0])]);
        let largest = TestSpec::LargestReduction {
            a: "a".into(),
            b: "b".into(),
            metrics: vec!["lte_pp_rad".into()],
            expected: "lte_pp_rad".into(),
        };
        for test in [&higher, &largest] {
            let e = decide(test, &zero).unwrap_err();
            assert!(e.contains("the mean of a is 0"), "{e}");
        }
    }
}
