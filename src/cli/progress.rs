//! Progress of the CLI's long jobs on stderr, and their Ctrl-C.
//!
//! A [`Progress`] is the guard of the process's one job under way (`fit`,
//! `sweep`, `limit-speed`): an indicatif bar or spinner that stays hidden
//! for the job's first [`DELAY`], so a quick job draws nothing, and always
//! where stderr is not a terminal, so tests and pipes see the stderr they
//! saw before. Dropping the guard clears the bar. Ctrl-C (one handler for
//! the process, installed with the first job) clears the bar, prints one
//! line saying what the job had done ([`interrupt_line`]) and exits with
//! [`INTERRUPTED`].
//!
//! CLI-only, like `indicatif` and `ctrlc`: the library's core has no
//! terminal, clock or signal; it only reports its progress to a callback
//! (`fit::fit_observed`, `sweep_observed`, a machine's steps).

use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, Once, PoisonError};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use trackturn::units::{KM_H_PER_CM_S, thousands};

/// How long a job runs before its bar shows.
pub(crate) const DELAY: Duration = Duration::from_secs(1);

/// The exit code of an interrupted job (128 + SIGINT, as a shell reports).
pub(crate) const INTERRUPTED: i32 = 130;

/// What a job has done so far: the words of its bar and of its interrupt
/// line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Done {
    /// `fit`: the optimiser's last report.
    Fit(trackturn::fit::Progress),
    /// `sweep`: curves traced to their end of `curves`, points yielded so
    /// far (all curves), and the bar's `position` of `len` (the swept values
    /// × the steering ratios; a curve's points count up to the values).
    Sweep {
        curves_done: usize,
        curves: usize,
        points: usize,
        position: usize,
        len: usize,
    },
    /// `limit-speed`: steps of the search and its last sane speed (cm/s).
    Limit {
        steps: usize,
        last_sane_cm_s: Option<f64>,
    },
    // A soil fit (not written yet) adds its variant here, with its words in
    // `prefix`, `message` and `stopped`, and its bar's length in `bar`.
}

/// A χ² in three figures (1.93e2), or "-" before one is known.
fn chi2(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2e}")
    } else {
        "-".into()
    }
}

/// A speed in cm/s with its km/h.
fn speed(v_cm_s: f64) -> String {
    format!("{v_cm_s:.1} cm/s ({:.2} km/h)", v_cm_s * KM_H_PER_CM_S)
}

impl Done {
    /// The word before the bar.
    fn prefix(&self) -> &'static str {
        match self {
            Done::Fit(_) => "fitting",
            Done::Sweep { .. } => "sweeping",
            Done::Limit { .. } => "limit speed",
        }
    }

    /// The bar's position and length; `None` for a spinner.
    fn bar(&self) -> Option<(u64, u64)> {
        match *self {
            Done::Fit(p) => Some((p.rows_solved as u64, p.rows as u64)),
            Done::Sweep { position, len, .. } => Some((position as u64, len as u64)),
            Done::Limit { .. } => None,
        }
    }

    /// The words after the bar: `evaluation 7 · rows 4,200/10,000 · best
    /// χ² 1.93e2`.
    fn message(&self) -> String {
        match *self {
            Done::Fit(p) => format!(
                "evaluation {} · rows {}/{} · best χ² {}",
                thousands(p.evaluations),
                thousands(p.rows_solved),
                thousands(p.rows),
                chi2(p.best_ssr)
            ),
            Done::Sweep {
                curves_done,
                curves,
                points,
                ..
            } => format!(
                "curves {curves_done}/{curves} · points {}",
                thousands(points)
            ),
            Done::Limit {
                steps,
                last_sane_cm_s,
            } => match last_sane_cm_s {
                Some(v) => format!("step {} · last sane {}", thousands(steps), speed(v)),
                None => format!("step {} · no sane speed yet", thousands(steps)),
            },
        }
    }

    /// What the job had done when it stopped: `the fit stopped after 12
    /// model evaluations`. A fit's report counts the evaluation under way
    /// (the optimiser counts one as it starts it), so one whose rows are
    /// not all solved is not counted as made.
    fn stopped(&self) -> String {
        match *self {
            Done::Fit(p) => fit_stopped(p),
            Done::Sweep {
                curves_done,
                curves,
                points,
                ..
            } => format!(
                "the sweep stopped after {curves_done} of {curves} curves ({} points)",
                thousands(points)
            ),
            Done::Limit {
                steps,
                last_sane_cm_s,
            } => format!(
                "the limit-speed search stopped after {} steps, {}",
                thousands(steps),
                last_sane_cm_s.map_or("no sane speed yet".into(), |v| {
                    format!("last sane speed {}", speed(v))
                })
            ),
        }
    }
}

/// [`Done::stopped`] of a fit.
fn fit_stopped(p: trackturn::fit::Progress) -> String {
    let under_way = p.rows_solved < p.rows && p.evaluations > 0;
    let made = p.evaluations - usize::from(under_way);
    let mut s = format!(
        "the fit stopped after {} model evaluation{}",
        thousands(made),
        if made == 1 { "" } else { "s" }
    );
    if under_way && p.rows_solved > 0 {
        s += &format!(
            ", {} of {} rows into the next",
            thousands(p.rows_solved),
            thousands(p.rows)
        );
    }
    if p.best_ssr.is_finite() {
        s += &format!(" (best χ² {})", chi2(p.best_ssr));
    }
    s
}

/// The one line printed on Ctrl-C.
pub(crate) fn interrupt_line(done: Option<&Done>) -> String {
    match done {
        Some(d) => format!("trackturn: interrupted — {}", d.stopped()),
        None => "trackturn: interrupted".into(),
    }
}

/// The job under way: its bar, what it has done, whether the bar shows.
struct Job {
    id: u64,
    bar: ProgressBar,
    done: Done,
    shown: bool,
}

/// The process's job under way, if any (the Ctrl-C handler reads it).
static JOB: Mutex<Option<Job>> = Mutex::new(None);

/// The job, locked (a panic elsewhere does not lose it).
fn job() -> MutexGuard<'static, Option<Job>> {
    JOB.lock().unwrap_or_else(PoisonError::into_inner)
}

impl Job {
    /// The bar's style: a bar over `{pos}/{len}` or a spinner.
    fn style(&self) -> ProgressStyle {
        let template = match self.done.bar() {
            Some(_) => "{prefix:<9}{msg} · {elapsed_precise} {wide_bar:.cyan/blue}",
            None => "{spinner:.cyan} {prefix} · {msg} · {elapsed_precise}",
        };
        ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar())
    }

    /// Show the bar on stderr, ticking on its own (the clock moves between
    /// reports).
    fn show(&mut self) {
        self.bar.set_style(self.style());
        self.bar.set_prefix(self.done.prefix());
        self.shown = true;
        self.draw();
        self.bar.set_draw_target(ProgressDrawTarget::stderr());
        self.bar.enable_steady_tick(Duration::from_millis(120));
    }

    /// Draw what the job has done (nothing while hidden).
    fn draw(&self) {
        if !self.shown {
            return;
        }
        if let Some((pos, len)) = self.done.bar() {
            self.bar.set_length(len);
            self.bar.set_position(pos);
        }
        self.bar.set_message(self.done.message());
    }

    /// Clear the bar for good.
    fn clear(&self) {
        self.bar.disable_steady_tick();
        self.bar.finish_and_clear();
        self.bar.set_draw_target(ProgressDrawTarget::hidden());
    }
}

/// The guard of the job under way (see the module docs): [`Progress::update`]
/// tells it what was done; dropping it clears the bar.
pub(crate) struct Progress {
    id: u64,
}

impl Progress {
    /// Start the job with what it has done at its start; its bar shows
    /// after [`DELAY`] if stderr is a terminal.
    pub(crate) fn start(done: Done) -> Progress {
        static NEXT: AtomicU64 = AtomicU64::new(0);
        install_interrupt();
        let id = NEXT.fetch_add(1, Ordering::Relaxed);
        *job() = Some(Job {
            id,
            bar: ProgressBar::hidden(),
            done,
            shown: false,
        });
        if std::io::stderr().is_terminal() {
            // Detached: it ends after the delay, and shows nothing if the
            // job has ended by then.
            std::thread::spawn(move || {
                std::thread::sleep(DELAY);
                if let Some(j) = job().as_mut().filter(|j| j.id == id && !j.shown) {
                    j.show();
                }
            });
        }
        Progress { id }
    }

    /// Change what the job has done, and draw it if the bar shows. Safe
    /// from several threads (a sweep's).
    pub(crate) fn update(&self, change: impl FnOnce(&mut Done)) {
        if let Some(j) = job().as_mut().filter(|j| j.id == self.id) {
            change(&mut j.done);
            j.draw();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        let mut j = job();
        if j.as_ref().is_some_and(|j| j.id == self.id)
            && let Some(j) = j.take()
        {
            j.clear();
        }
    }
}

/// Install the Ctrl-C handler, once for the process. Where another handler
/// is in place already (none is), Ctrl-C keeps its default.
fn install_interrupt() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // An error means a handler exists: nothing to do.
        ctrlc::set_handler(interrupted).ok();
    });
}

/// The Ctrl-C handler (its own thread): clear the bar, say what was done,
/// exit. The job stays locked, so no report draws the bar again.
fn interrupted() {
    let j = job();
    if let Some(j) = j.as_ref() {
        j.clear();
    }
    eprintln!("{}", interrupt_line(j.as_ref().map(|j| &j.done)));
    std::process::exit(INTERRUPTED);
}

#[cfg(test)]
mod tests {
    use super::*;
    use trackturn::fit;

    fn fit_at(evaluations: usize, rows_solved: usize, best_ssr: f64) -> Done {
        Done::Fit(fit::Progress {
            evaluations,
            best_ssr,
            rows_solved,
            rows: 10_000,
        })
    }

    #[test]
    fn thousands_are_separated_by_commas() {
        let cases = [(0, "0"), (999, "999"), (1000, "1,000"), (4200, "4,200")];
        for (n, s) in cases {
            assert_eq!(thousands(n), s);
        }
        assert_eq!(thousands(1_234_567), "1,234,567");
        assert_eq!(thousands(100_000), "100,000");
    }

    #[test]
    fn the_fit_line_names_the_evaluation_the_rows_and_the_best_chi2() {
        assert_eq!(
            fit_at(7, 4200, 193.4).message(),
            "evaluation 7 · rows 4,200/10,000 · best χ² 1.93e2"
        );
        assert_eq!(
            fit_at(1, 0, f64::NAN).message(),
            "evaluation 1 · rows 0/10,000 · best χ² -"
        );
        assert_eq!(fit_at(7, 4200, 1.0).bar(), Some((4200, 10_000)));
    }

    #[test]
    fn an_interrupted_fit_counts_the_evaluations_it_made() {
        assert_eq!(
            interrupt_line(Some(&fit_at(12, 10_000, 193.4))),
            "trackturn: interrupted — the fit stopped after 12 model evaluations (best χ² 1.93e2)"
        );
        // The 13th under way is not made.
        assert_eq!(
            interrupt_line(Some(&fit_at(13, 4200, 193.4))),
            "trackturn: interrupted — the fit stopped after 12 model evaluations, \
             4,200 of 10,000 rows into the next (best χ² 1.93e2)"
        );
        assert_eq!(
            interrupt_line(Some(&fit_at(1, 0, f64::NAN))),
            "trackturn: interrupted — the fit stopped after 0 model evaluations"
        );
        assert_eq!(
            interrupt_line(Some(&fit_at(1, 10_000, 5.0))),
            "trackturn: interrupted — the fit stopped after 1 model evaluation (best χ² 5.00e0)"
        );
    }

    #[test]
    fn an_interrupted_sweep_counts_its_curves_and_points() {
        let d = Done::Sweep {
            curves_done: 3,
            curves: 8,
            points: 1412,
            position: 1300,
            len: 3600,
        };
        assert_eq!(
            interrupt_line(Some(&d)),
            "trackturn: interrupted — the sweep stopped after 3 of 8 curves (1,412 points)"
        );
        assert_eq!(d.message(), "curves 3/8 · points 1,412");
        assert_eq!(d.bar(), Some((1300, 3600)));
    }

    #[test]
    fn an_interrupted_limit_search_says_its_last_sane_speed() {
        let at = |last_sane_cm_s| Done::Limit {
            steps: 57,
            last_sane_cm_s,
        };
        assert_eq!(
            interrupt_line(Some(&at(Some(112.5)))),
            "trackturn: interrupted — the limit-speed search stopped after 57 steps, \
             last sane speed 112.5 cm/s (4.05 km/h)"
        );
        assert_eq!(
            interrupt_line(Some(&at(None))),
            "trackturn: interrupted — the limit-speed search stopped after 57 steps, no sane speed yet"
        );
        assert_eq!(at(None).message(), "step 57 · no sane speed yet");
        assert_eq!(at(None).bar(), None);
    }

    #[test]
    fn an_interrupt_between_jobs_says_only_that() {
        assert_eq!(interrupt_line(None), "trackturn: interrupted");
    }
}
