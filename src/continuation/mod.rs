//! Curves over outer slip, drawbar pull or the outer track's speed for
//! several steering ratios, by pseudo-arclength continuation (Keller) in
//! the swept quantity λ (MODEL.md §10, §8a).
//!
//! - [`step`]: the algorithm of one continuation step, pure: the curve's
//!   frame (scales, grid, bounds), the tangent, the step plan (a natural
//!   step to the next grid value, or pseudo-arclength step sizes) and the
//!   arclength corrector.
//! - [`tracer`]: [`Tracer`], a short executor that drives it: the curve's
//!   context (`curve`: model, workspace, frame, options, step control), a
//!   ledger (`ledger`: points, failures, the work of each point) and a
//!   phase; a [`crate::machine::Machine`] of one solver run a step that
//!   yields the curve's points in traced order. Each stage is a file that
//!   owns its state and its step: `start` (the start search), `trace`
//!   (down, the values below, up), `restart`, `fill` (the last search),
//!   `seeded` (the re-trace from a near curve's points); `fresh` is the
//!   ladder of fresh starts of one value, `stepper` the predictor-corrector
//!   step and the grid values it crossed, `mend` the no-false-gap retry of
//!   a value next to a sane point that all of them call. [`sweep`] runs one
//!   tracer per K to the end.
//! - [`Fallback`]: the continuation fall-back of a single solve (the
//!   driver's and the app's): trace the curve of the same K to the
//!   requested value.
//!
//! Points are emitted at the requested grid values of λ, in the order the
//! curve passes them: where the curve folds (λ turns back), the grid values
//! it passes again are emitted again, so a fold shows as a fold. Grid
//! values that no traced branch reaches are emitted as failed points, never
//! as numbers.

mod curve;
mod fill;
mod fresh;
mod ledger;
mod mend;
mod restart;
mod seeded;
mod start;
pub mod step;
mod stepper;
mod trace;
pub mod tracer;

pub use tracer::Tracer;

use crate::machine::{self, Machine, Step};
use crate::params::{Mode, Operation, Params};
use crate::solution::Solution;

/// The swept (given) quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SweepVariable {
    /// Sweep `i_o`; `T4` is solved at each point.
    OuterSlip,
    /// Sweep `T4` (N); `i_o` is solved at each point.
    DrawbarPull,
    /// Sweep the outer track's speed `V_to` (cm/s, MODEL.md §8a) with the
    /// given quantity (outer slip or drawbar pull) held at the base
    /// parameters' value; the model's λ is the speed
    /// ([`crate::model::Swept::Speed`]).
    Speed,
}

impl SweepVariable {
    /// Set the swept quantity of `op` to `value`: the given quantity, or
    /// the outer track's speed, cm/s.
    pub fn apply(self, op: &mut Operation, value: f64) {
        match self {
            SweepVariable::OuterSlip => op.mode = Mode::OuterSlip(value),
            SweepVariable::DrawbarPull => op.mode = Mode::DrawbarPull(value),
            SweepVariable::Speed => op.outer_track_speed_cm_s = value,
        }
    }

    /// The base parameters' value of the swept quantity, if it is the one
    /// swept (outer slip or drawbar pull as the given quantity, or the
    /// speed).
    pub fn value_in(self, op: &Operation) -> Option<f64> {
        match (self, op.mode) {
            (SweepVariable::OuterSlip, Mode::OuterSlip(v))
            | (SweepVariable::DrawbarPull, Mode::DrawbarPull(v)) => Some(v),
            (SweepVariable::Speed, _) => Some(op.outer_track_speed_cm_s),
            _ => None,
        }
    }
}

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub variable: SweepVariable,
    /// Grid of the swept quantity (sorted ascending by the tracer).
    pub values: Vec<f64>,
    /// One curve per steering ratio.
    pub steering_ratios: Vec<f64>,
}

/// One point of a curve, in the order the continuation traced it (serde:
/// the browser's curve workers send points to the page).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepPoint {
    /// The value of the swept quantity at this point.
    pub given: f64,
    pub solution: Solution,
    /// Which traced path the point lies on: 0 for the path through the
    /// starting point, one more after each restart past a gap or past the
    /// end of the grid. Consecutive converged points of the same path are
    /// neighbours on the curve (a plot joins them); a change of path is a
    /// jump (a plot breaks the line there).
    pub path: u32,
}

/// One curve (one steering ratio).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepCurve {
    pub steering_ratio: f64,
    pub points: Vec<SweepPoint>,
}

/// Where a running sweep is ([`sweep_observed`]): for a progress display.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepProgress {
    /// Curves traced to their end, of [`SweepProgress::curves`].
    pub curves_done: usize,
    /// Curves of the sweep (its steering ratios).
    pub curves: usize,
    /// Points yielded so far by the curve the report is about: the curve
    /// under way (the `curves_done`-th, from 0), or, in the report at a
    /// curve's end, the curve just ended (all its points).
    pub points: usize,
}

/// Run a whole sweep (all steering ratios), one [`Tracer`] per K.
pub fn sweep(base: &Params, spec: &SweepSpec) -> Vec<SweepCurve> {
    sweep_observed(base, spec, &mut |_| {})
}

/// [`sweep`], telling `observe` the [`SweepProgress`] after each point of
/// a curve and at each curve's end (so points + curves reports in all).
/// The reports change nothing: the curves are those of [`sweep`].
pub fn sweep_observed(
    base: &Params,
    spec: &SweepSpec,
    observe: &mut dyn FnMut(SweepProgress),
) -> Vec<SweepCurve> {
    let curves = spec.steering_ratios.len();
    spec.steering_ratios
        .iter()
        .enumerate()
        .map(|(done, &k)| {
            let mut tr = Tracer::new(base, k, spec.variable, &spec.values);
            let mut points = vec![];
            let mut tell = |points: usize, curves_done: usize| {
                observe(SweepProgress {
                    curves_done,
                    curves,
                    points,
                })
            };
            machine::run_to_end(&mut tr, |p| {
                points.push(p);
                tell(points.len(), done);
            });
            tell(points.len(), done + 1);
            SweepCurve {
                steering_ratio: k,
                points,
            }
        })
        .collect()
}

/// The paper's outer-slip range as a grid: 0.02, 0.04, …, 0.90 (45 values).
pub fn slip_grid() -> Vec<f64> {
    (1..=45).map(|k| k as f64 * 0.02).collect()
}

/// A fixed workload for comparing environments (native vs browser): the
/// model bulldozer's K = 1.6 curve over [`slip_grid`] (45 points).
/// Returns the number of points (so the work cannot be optimised away).
pub fn reference_curve_points() -> usize {
    let base = crate::preset::load_builtin(crate::preset::DEFAULT_PRESET)
        .expect("the default preset is valid")
        .params;
    let mut tracer = Tracer::new(&base, 1.6, SweepVariable::OuterSlip, &slip_grid());
    let mut n = 0;
    machine::run_to_end(&mut tracer, |_| n += 1);
    n
}

/// Whether a solution converged to a point that passes the §10 sanity check.
pub fn is_sane(s: &Solution) -> bool {
    s.converged_point().is_some_and(|p| p.warnings.is_empty())
}

/// The continuation fall-back of a single solve (MODEL.md §10:
/// "continuation from a good point"): the curve of the parameters' K,
/// traced by a [`Tracer`] over a grid through the requested value λ, until
/// it passes λ at a sane point: a [`Machine`], one step of its tracer a
/// step, inside the driver's [`crate::driver::Solve`]. One rule for both: a point matches λ within 1e-12
/// relative; the first sane match ends the search; failing that, the first
/// converged match is the result.
pub struct Fallback {
    lambda: f64,
    tracer: Tracer,
    best: Option<Solution>,
    finished: bool,
}

impl Fallback {
    /// The fall-back for `params`: outer slip on [`slip_grid`] plus λ, or
    /// drawbar pull in tenths of λ from 0.
    pub fn new(params: &Params) -> Fallback {
        let (variable, lambda, mut grid) = match params.operation.mode {
            Mode::OuterSlip(io) => (SweepVariable::OuterSlip, io, slip_grid()),
            Mode::DrawbarPull(t4) => (
                SweepVariable::DrawbarPull,
                t4,
                (0..=10).map(|k| t4 * k as f64 / 10.0).collect(),
            ),
        };
        grid.push(lambda);
        let tracer = Tracer::new(params, params.operation.steering_ratio, variable, &grid);
        Fallback {
            lambda,
            tracer,
            best: None,
            finished: false,
        }
    }

    /// Limit the search's work (see [`Tracer::with_budget`]).
    pub fn with_budget(mut self, nodes: u64) -> Fallback {
        self.tracer = self.tracer.with_budget(nodes);
        self
    }

    /// The requested value λ.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// The tracer's workspace: the search's work so far.
    pub fn workspace(&self) -> &crate::model::Workspace {
        self.tracer.workspace()
    }

    /// The search's result: the sane match, else the first converged
    /// match, else `None` (the curve never passes λ).
    fn found(&mut self) -> Option<Solution> {
        self.finished = true;
        self.best.take()
    }
}

impl Machine for Fallback {
    type Item = std::convert::Infallible;
    /// The sane match, else the first converged match, else `None` (the
    /// curve never passes λ).
    type Output = Option<Solution>;

    /// One step of the tracer (one solver run at most).
    fn step(&mut self) -> Step<std::convert::Infallible, Option<Solution>> {
        if self.finished {
            return Step::Done(None);
        }
        match machine::step(&mut self.tracer) {
            Step::Yield(p) => {
                let hit = (p.given - self.lambda).abs() <= 1e-12 * (1.0 + self.lambda.abs());
                if hit && p.solution.converged() {
                    let sane = is_sane(&p.solution);
                    if sane || self.best.is_none() {
                        self.best = Some(p.solution);
                    }
                    if sane {
                        return Step::Done(self.found());
                    }
                }
                Step::Pending
            }
            Step::Pending => Step::Pending,
            Step::Done(()) => Step::Done(self.found()),
        }
    }

    fn runs(&self) -> u64 {
        self.tracer.workspace().solves
    }
}
