//! Deciding a claim: each `[[claim.test]]` rule over the paired seeds gives
//! a verdict with the numbers behind it. Every rule has three outcomes its
//! 95 % intervals can reach and a fourth where they reach none: the claim
//! holds (`reproduced`), it fails (`not reproduced`), its contrary holds
//! (`opposite`), or the interval straddles the claim's boundary and the
//! seeds cannot tell (`not resolved`; also when a unit the test reads has
//! failed runs, or its rule is undefined on the data). A point estimate
//! never decides: a sweep's minimum is the claimed value only when every
//! rival is significantly higher, and it is another only when one is
//! significantly lower.
//!
//! A claim is the conjunction of its tests: `reproduced` when every test
//! is; when a test fails or finds the contrary the claim does (`opposite`
//! when a test finds the contrary and none holds, else `not reproduced`);
//! otherwise it is `not resolved`.

use serde::Serialize;

use super::file::{Expect, TestSpec};
use crate::compare::{Paired, mean_ci, paired};

/// A verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// What the paper says holds, with 95 % confidence.
    Reproduced,
    /// What the paper says fails, with 95 % confidence.
    NotReproduced,
    /// The contrary holds, with 95 % confidence.
    Opposite,
    /// The data cannot decide it at 95 %: the interval straddles the
    /// claim's boundary, a run it rests on failed, or its rule is undefined
    /// on them (a per cent of a zero mean).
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

    /// The verdict of a claim (the conjunction of its tests) from its
    /// tests': a test that fails decides it whatever the others' data, one
    /// that cannot be decided leaves it open unless another fails.
    pub fn of_all(tests: &[Verdict]) -> Verdict {
        let has = |v| tests.contains(&v);
        if has(Verdict::Opposite) && !has(Verdict::Reproduced) {
            Verdict::Opposite
        } else if has(Verdict::Opposite) || has(Verdict::NotReproduced) {
            Verdict::NotReproduced
        } else if tests.is_empty() || has(Verdict::NotResolved) {
            Verdict::NotResolved
        } else {
            Verdict::Reproduced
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
    /// A `ratio` rule's decision statistic: the geometric mean of the
    /// per-seed ratios B / A and its 95 % interval (the statistics' ratio
    /// of means is another number).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub geometric_mean_ratio: Option<GeometricRatio>,
}

/// The geometric mean of per-seed ratios over the seeds where both are
/// positive.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeometricRatio {
    /// The geometric mean.
    pub ratio: f64,
    /// Its 95 % interval (Student t on the logarithms).
    pub ci95: [f64; 2],
    /// Seeds it is taken over.
    pub n: usize,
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

/// B - A and its interval in per cent of |A's mean| (so that the direction
/// reads the same for negative metrics, the LTE's mean).
fn relative(p: &Paired) -> (f64, [f64; 2]) {
    (p.diff_pct, p.ci95_pct)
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
/// resolved`. The finding ends with the paper's words the rule reads.
pub fn decide(test: &TestSpec, data: &dyn Data) -> Result<Outcome, String> {
    let mut outcome = rule(test, data)?;
    if let Some(words) = test.words() {
        outcome.finding = format!("{}; the paper: {words}", outcome.finding);
    }
    Ok(outcome)
}

/// The rule of `test` on `data`.
fn rule(test: &TestSpec, data: &dyn Data) -> Result<Outcome, String> {
    match test {
        TestSpec::Paired {
            a,
            b,
            metric,
            metric_b,
            expect,
            margin_pct,
            ..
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
            // (verdict, the deciding bound, the boundary it is measured from);
            // an undecided interval is measured from the nearer boundary.
            let open = |lo: f64, hi: f64, boundary: f64| {
                let bound = if (lo - boundary).abs() < (hi - boundary).abs() {
                    lo
                } else {
                    hi
                };
                (Verdict::NotResolved, boundary, bound)
            };
            let (verdict, boundary, bound) = match expect {
                Expect::Higher if lo > m => (Verdict::Reproduced, m, lo),
                Expect::Higher if hi < 0.0 => (Verdict::Opposite, 0.0, hi),
                Expect::Higher if hi <= m => (Verdict::NotReproduced, m, hi),
                Expect::Higher => open(lo, hi, m),
                Expect::Lower if hi < -m => (Verdict::Reproduced, -m, hi),
                Expect::Lower if lo > 0.0 => (Verdict::Opposite, 0.0, lo),
                Expect::Lower if lo >= -m => (Verdict::NotReproduced, -m, lo),
                Expect::Lower => open(lo, hi, -m),
                Expect::Same if -m < lo && hi < m && m - hi < lo + m => {
                    (Verdict::Reproduced, m, hi)
                }
                Expect::Same if -m < lo && hi < m => (Verdict::Reproduced, -m, lo),
                Expect::Same if lo >= m => (Verdict::NotReproduced, m, lo),
                Expect::Same if hi <= -m => (Verdict::NotReproduced, -m, hi),
                Expect::Same if hi >= m => open(lo, hi, m),
                Expect::Same => open(lo, hi, -m),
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
                geometric_mean_ratio: None,
            })
        }
        TestSpec::Ratio {
            a,
            b,
            metric,
            at_least,
            ..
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
            } else if ci[1] < *at_least {
                (Verdict::NotReproduced, at_least.ln(), mean + half)
            } else {
                // The interval holds the claimed ratio: measured from its
                // nearer end.
                let (lo, hi) = (mean - half, mean + half);
                let target = at_least.ln();
                let bound = if target - lo < hi - target { lo } else { hi };
                (Verdict::NotResolved, target, bound)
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
                geometric_mean_ratio: Some(GeometricRatio { ratio, ci95: ci, n }),
            })
        }
        TestSpec::Argmin {
            sweep, metric, at, ..
        } => argmin(data, sweep, metric, *at),
        TestSpec::LargestReduction {
            a,
            b,
            metrics,
            expected,
            ..
        } => largest_reduction(data, (a, b), metrics, expected),
    }
}

/// Three-way reading of paired intervals against a value: every rival
/// significantly on the claimed side holds the claim, one significantly on
/// the other side fails it, anything else leaves it open. `gaps` are the
/// rivals' intervals of (rival - claimed), in the direction in which a
/// positive interval supports the claim. Returns the verdict and the margin
/// of the interval that decides it.
fn against_rivals(gaps: &[[f64; 2]]) -> (Verdict, f64) {
    let margin_of = |ci: &[f64; 2], bound: f64| margin(bound, 0.0, *ci);
    if let Some(ci) = gaps
        .iter()
        .filter(|ci| ci[1] < 0.0)
        .max_by(|x, y| margin_of(x, x[1]).total_cmp(&margin_of(y, y[1])))
    {
        return (Verdict::NotReproduced, margin_of(ci, ci[1]));
    }
    // The rival nearest to deciding it: the smallest distance of its
    // lower bound from 0 (below 0 it keeps the claim open).
    let nearest = gaps
        .iter()
        .map(|ci| margin_of(ci, ci[0]))
        .fold(f64::INFINITY, f64::min);
    if gaps.iter().all(|ci| ci[0] > 0.0) {
        (Verdict::Reproduced, nearest)
    } else {
        (Verdict::NotResolved, nearest)
    }
}

/// A sweep's metric is lowest at `at`: reproduced when every other value is
/// significantly higher (paired over the seeds), not reproduced when one is
/// significantly lower, not resolved otherwise: a minimum of the means
/// whose rivals are within their intervals of it is no minimum the seeds
/// can vouch for.
fn argmin(data: &dyn Data, sweep: &str, metric: &str, at: f64) -> Result<Outcome, String> {
    let points = data.sweep(sweep);
    let means: Vec<(String, f64, f64)> = points
        .iter()
        .map(|(unit, value)| {
            let v = complete(data, unit, metric)?;
            Ok((unit.clone(), *value, v.iter().sum::<f64>() / v.len() as f64))
        })
        .collect::<Result<_, String>>()?;
    let claimed = points
        .iter()
        .find(|(_, v)| *v == at)
        .map(|(u, _)| u.clone())
        .ok_or_else(|| format!("sweep {sweep}: no value {at}"))?;
    let list = means
        .iter()
        .map(|(_, v, m)| format!("{v}: {}", show(metric, *m)))
        .collect::<Vec<_>>()
        .join(", ");
    let rivals = points
        .iter()
        .filter(|(_, v)| *v != at)
        .map(|(unit, value)| {
            let c = compare(
                format!("{metric} of {unit} vs {claimed}"),
                data,
                (&claimed, metric),
                (unit, metric),
            )?;
            Ok((*value, c))
        })
        .collect::<Result<Vec<_>, String>>()?;
    if rivals.is_empty() {
        return Err(format!("sweep {sweep}: no value besides {at}"));
    }
    let gaps: Vec<[f64; 2]> = rivals.iter().map(|(_, c)| relative(&c.paired).1).collect();
    let (verdict, margin_) = against_rivals(&gaps);
    let gap = |(value, c): &(f64, Comparison)| {
        let (d, [lo, hi]) = relative(&c.paired);
        format!("{sweep} = {value} {} [{}, {}]", pct(d), pct(lo), pct(hi))
    };
    let above = gaps.iter().filter(|ci| ci[0] > 0.0).count();
    let below: Vec<String> = rivals
        .iter()
        .zip(&gaps)
        .filter(|(_, ci)| ci[1] < 0.0)
        .map(|(r, _)| gap(r))
        .collect();
    let nearest = rivals
        .iter()
        .zip(&gaps)
        .min_by(|x, y| x.1[0].total_cmp(&y.1[0]))
        .map(|(r, _)| gap(r))
        .expect("rivals is not empty (checked)");
    let n = rivals.len();
    let finding = match verdict {
        Verdict::Reproduced => format!(
            "{metric} is lowest at {sweep} = {at}: each of the {n} other values is significantly higher, the nearest {nearest} (B - A against {at}; means: {list})"
        ),
        Verdict::NotReproduced => format!(
            "{metric} is significantly lower elsewhere than at {sweep} = {at}: {} (B - A against {at}; means: {list})",
            below.join(", ")
        ),
        _ => format!(
            "{above} of the {n} other values are significantly higher than at {sweep} = {at} and none significantly lower, so no minimum at 95 %; the nearest is {nearest} (B - A against {at}; means: {list})"
        ),
    };
    Ok(Outcome {
        verdict,
        finding,
        margin: margin_,
        statistics: rivals.into_iter().map(|(_, c)| c).collect(),
        geometric_mean_ratio: None,
    })
}

/// Metric `expected` falls most from `a` to `b` of `metrics`: each metric's
/// change per seed in per cent of its mean in A, and the paired interval of
/// the expected metric's change minus each other's. Reproduced when the
/// expected metric falls significantly and significantly more than every
/// other; not reproduced when another falls significantly more, or it rises
/// significantly; not resolved otherwise.
fn largest_reduction(
    data: &dyn Data,
    (a, b): (&str, &str),
    metrics: &[String],
    expected: &str,
) -> Result<Outcome, String> {
    let statistics = metrics
        .iter()
        .map(|m| compare(format!("{m} of {b} vs {a}"), data, (a, m), (b, m)))
        .collect::<Result<Vec<_>, _>>()?;
    // Per seed, each metric's change in per cent of its mean in A.
    let changes = metrics
        .iter()
        .zip(&statistics)
        .map(|(m, c)| {
            let (x, y) = (complete(data, a, m)?, complete(data, b, m)?);
            let scale = 100.0 / c.paired.mean_a.abs();
            Ok(x.iter().zip(&y).map(|(p, q)| (q - p) * scale).collect())
        })
        .collect::<Result<Vec<Vec<f64>>, String>>()?;
    let e = metrics
        .iter()
        .position(|m| m == expected)
        .ok_or_else(|| format!("expected {expected:?} is not in metrics"))?;
    let interval = |v: &[f64]| -> Result<[f64; 2], String> {
        let (mean, _, half) = mean_ci(v).ok_or("no seeds")?;
        if half.is_finite() {
            Ok([mean - half, mean + half])
        } else {
            Err(format!(
                "{expected} of {b} vs {a}: fewer than two seeds, so no interval"
            ))
        }
    };
    // Gaps in the direction that supports the claim: (other - expected).
    let mut gaps = Vec::new();
    let mut named = Vec::new();
    for (i, m) in metrics.iter().enumerate().filter(|(i, _)| *i != e) {
        let d: Vec<f64> = changes[i]
            .iter()
            .zip(&changes[e])
            .map(|(o, x)| o - x)
            .collect();
        let ci = interval(&d)?;
        named.push((m, d.iter().sum::<f64>() / d.len() as f64, ci));
        gaps.push(ci);
    }
    let own = relative(&statistics[e].paired);
    // Its own fall: (0 - change) > 0 supports the claim.
    gaps.push([-own.1[1], -own.1[0]]);
    let (verdict, margin_) = against_rivals(&gaps);
    let list = metrics
        .iter()
        .zip(&statistics)
        .map(|(m, c)| {
            let (d, [lo, hi]) = relative(&c.paired);
            format!("{m} {} [{}, {}]", pct(d), pct(lo), pct(hi))
        })
        .collect::<Vec<_>>()
        .join(", ");
    let beyond = named
        .iter()
        .map(|(m, d, ci)| format!("{m} {} [{}, {}]", pct(*d), pct(ci[0]), pct(ci[1])))
        .collect::<Vec<_>>()
        .join(", ");
    Ok(Outcome {
        verdict,
        finding: format!(
            "B - A per metric: {list}; each other metric's change minus {expected}'s (positive: {expected} fell more): {beyond}"
        ),
        margin: margin_,
        statistics,
        geometric_mean_ratio: None,
    })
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
            words: None,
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
        // ... and whether it is higher the seeds cannot tell: the interval
        // holds 0 (a point estimate of +0.2 % decides nothing).
        let open = |e, m| decide(&paired_test(e, m), &same).unwrap().verdict;
        assert_eq!(open(Expect::Higher, 0.0), Verdict::NotResolved);
        assert_eq!(open(Expect::Lower, 0.0), Verdict::NotResolved);
        // Within 5 % but not within 0.1 %, whose boundary the interval crosses.
        assert_eq!(open(Expect::Same, 0.1), Verdict::NotResolved);
        // Decisively not lower by 5 %: the interval lies above -5 %.
        assert_eq!(open(Expect::Lower, 5.0), Verdict::NotReproduced);
        // Higher by about 100 %: whether by more than 100 % is open.
        let d = decide(&paired_test(Expect::Higher, 100.0), &data).unwrap();
        assert_eq!(d.verdict, Verdict::NotResolved, "{}", d.finding);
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
            words: None,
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
        // Ratios of 20, 20.5 and 19.75: the interval holds 20.
        assert_eq!(
            decide(&ratio(20.0), &data).unwrap().verdict,
            Verdict::NotResolved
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
            words: None,
        };
        assert_eq!(
            decide(&argmin(2.0), &sweep).unwrap().verdict,
            Verdict::Reproduced
        );
        let miss = decide(&argmin(3.0), &sweep).unwrap();
        assert_eq!(miss.verdict, Verdict::NotReproduced);
        assert!(
            miss.finding
                .contains("significantly lower elsewhere than at s = 3: s = 2 -49.2 %"),
            "{}",
            miss.finding
        );
        // The lowest mean at 2, but 1 within the seeds' noise of it: no
        // value the seeds can call the minimum, and 2 is not beaten either.
        let close = table(&[
            ("s[1]", &[1.1, 0.95, 1.2]),
            ("s[2]", &[1.0, 1.0, 1.1]),
            ("s[3]", &[2.0, 2.2, 1.9]),
        ]);
        let open = decide(&argmin(2.0), &close).unwrap();
        assert_eq!(open.verdict, Verdict::NotResolved, "{}", open.finding);
        assert!(
            open.finding.contains("1 of the 2 other values"),
            "{}",
            open.finding
        );
        assert_eq!(
            decide(&argmin(1.0), &close).unwrap().verdict,
            Verdict::NotResolved
        );
        // 3 is significantly above 2 (and 1): not the minimum.
        assert_eq!(
            decide(&argmin(3.0), &close).unwrap().verdict,
            Verdict::NotReproduced
        );
        use Verdict::*;
        assert_eq!(Verdict::of_all(&[Reproduced, Reproduced]), Reproduced);
        assert_eq!(Verdict::of_all(&[Reproduced, Opposite]), NotReproduced);
        assert_eq!(Verdict::of_all(&[NotReproduced, Opposite]), Opposite);
        assert_eq!(Verdict::of_all(&[]), NotResolved);
        assert_eq!(Verdict::of_all(&[Reproduced, NotResolved]), NotResolved);
        // A conjunction with a failing member fails, whatever the others.
        assert_eq!(
            Verdict::of_all(&[NotReproduced, NotResolved]),
            NotReproduced
        );
        assert_eq!(Verdict::of_all(&[Opposite, NotResolved]), Opposite);
    }

    fn two_metrics(a: [&[f64]; 2], b: [&[f64]; 2]) -> Table {
        let mut t = BTreeMap::new();
        for (unit, values) in [("a", a), ("b", b)] {
            for (metric, v) in ["x", "y"].iter().zip(values) {
                t.insert(
                    (unit.to_string(), metric.to_string()),
                    v.iter().map(|x| Some(*x)).collect(),
                );
            }
        }
        Table(t, Vec::new())
    }

    #[test]
    fn the_largest_reduction_is_decided_on_paired_changes() {
        let largest = |expected: &str| TestSpec::LargestReduction {
            a: "a".into(),
            b: "b".into(),
            metrics: vec!["x".into(), "y".into()],
            expected: expected.into(),
            words: None,
        };
        let a: &[f64] = &[1.0, 1.1, 0.9, 1.0];
        // x falls by about half, y by about a tenth.
        let clear = two_metrics([a, a], [&[0.5, 0.56, 0.44, 0.5], &[0.9, 1.0, 0.8, 0.9]]);
        let v = |t: &Table, e: &str| decide(&largest(e), t).unwrap().verdict;
        assert_eq!(v(&clear, "x"), Verdict::Reproduced);
        assert_eq!(v(&clear, "y"), Verdict::NotReproduced);
        // Both fall by about a half: which falls more the seeds cannot tell.
        let tie = two_metrics([a, a], [&[0.5, 0.56, 0.44, 0.5], &[0.52, 0.53, 0.46, 0.49]]);
        assert_eq!(v(&tie, "x"), Verdict::NotResolved);
        assert_eq!(v(&tie, "y"), Verdict::NotResolved);
        // x rises, y rises more: rising is no reduction, however much more
        // the other rises.
        let rise = two_metrics([a, a], [&[1.5, 1.6, 1.4, 1.5], &[2.0, 2.2, 1.8, 2.0]]);
        assert_eq!(v(&rise, "x"), Verdict::NotReproduced);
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
            words: None,
        };
        for test in [&higher, &largest] {
            let e = decide(test, &zero).unwrap_err();
            assert!(e.contains("the mean of a is 0"), "{e}");
        }
    }
}
