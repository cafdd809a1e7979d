//! Progress bars for runs longer than about a second: simulated time for one
//! run, cases done for sweeps and Monte Carlo, with an ETA. Drawn only on a
//! terminal (stderr) and never with `--quiet`, so logs and pipes stay clean.

use std::io::IsTerminal;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long a run goes before its bar appears.
const DELAY: Duration = Duration::from_secs(1);

/// A bar that stays hidden for its first second.
pub struct Progress {
    bar: ProgressBar,
    started: Instant,
    shown: OnceLock<()>,
    enabled: bool,
}

impl Progress {
    fn new(length: u64, template: &str, quiet: bool) -> Self {
        let bar = ProgressBar::with_draw_target(Some(length), ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template(template) {
            bar.set_style(style);
        }
        Self {
            bar,
            started: Instant::now(),
            shown: OnceLock::new(),
            enabled: !quiet && std::io::stderr().is_terminal(),
        }
    }

    /// A bar over simulated time up to `t_end` seconds (shown in ms).
    pub fn time(t_end: f64, quiet: bool) -> Self {
        Self::new(
            (t_end * 1e3).round().max(1.0) as u64,
            "{elapsed_precise} [{bar:40}] {pos}/{len} ms simulated, ETA {eta}",
            quiet,
        )
    }

    /// A bar over `cases` cases.
    pub fn cases(cases: usize, quiet: bool) -> Self {
        Self::new(
            cases as u64,
            "{elapsed_precise} [{bar:40}] {pos}/{len} cases, ETA {eta}",
            quiet,
        )
    }

    fn show_when_due(&self) {
        if self.enabled && self.shown.get().is_none() && self.started.elapsed() >= DELAY {
            self.shown.get_or_init(|| {
                self.bar.set_draw_target(ProgressDrawTarget::stderr());
            });
        }
    }

    /// Simulated time `t` (s) reached.
    pub fn at(&self, t: f64) {
        self.bar.set_position((t * 1e3).round() as u64);
        self.show_when_due();
    }

    /// One more case done.
    pub fn case_done(&self) {
        self.bar.inc(1);
        self.show_when_due();
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
