//! [`Tracer`]: follows one curve (one K) over a grid of λ as a short
//! executor over a ledger and stages: each [`Tracer::step`]
//! ([`crate::machine::Machine`]) does at most one solver run — one Newton
//! run (a natural step, a value crossed by an arclength step, a restart, a
//! start trial) or one arclength corrector run — in the current `Phase`,
//! so a GUI can spread a curve over frames, and [`Tracer::next_point`]
//! (the blocking sweep) gives the same points in the same order.
//!
//! The state is grouped in three: the curve's context (`curve`: model,
//! workspace, frame, options, step control), its `ledger` (points,
//! failures, work attribution) and the phase, which holds the state of
//! the stage at work. Each stage is a file of its own:
//!
//! - `start`: the start search, a sane point nearest the base operating
//!   point (for the curve of the base K, so that curve passes through the
//!   current solve) or else nearest the middle of the grid;
//! - `trace`: the downward trace from it (queued reversed), the values
//!   below where it ended, then the upward trace;
//! - `restart`: a new path above the highest value reached, where the
//!   curve is lost or leaves the grid range;
//! - `fill`: last, each value still without a sane point tried once
//!   more, a sane point found added as a path of its own;
//! - `seeded`: the seeded re-trace ([`Tracer::with_seed`]);
//! - `mend`: the no-false-gap mend, used by all of them;
//! - `fresh`: the fresh-value ladder (one value solved afresh);
//! - `stepper`: the step control (one predictor-corrector step and the
//!   grid values it crosses).
//!
//! No false gaps (issue 8): a value is reported failed only after Newton
//! from its converged sane grid neighbours failed too — tried when the
//! value is solved afresh, when a crossed value fails, and once more from
//! the neighbour solved after it (a chain of them after a restart) — and
//! from the static guess on the curve's grid and on a coarse one (inside a
//! gap, where no grid neighbour has a sane point yet, on the coarse one
//! only: the last search tries the curve's grid there if one of its
//! neighbours has a sane point by then; on 80 curves the same sane points for 30 % fewer node
//! solves), and, at an end of the grid, the K homotopy of a cold solve. These retries run
//! on workspaces of their own or restore the curve's first guesses, so the
//! curve's other points are computed exactly as without them.
//!
//! A seeded curve ([`Tracer::with_seed`], the app's way after a small
//! change of a number or of K) skips the start search and the trace: each
//! point of the curve before the change is solved again by Newton from its
//! unknowns (moved as its predecessor's moved), a value where that fails
//! is reached by a continuation step from a neighbour solved, and then the
//! last search runs as for a traced curve — from the sane neighbours the
//! seed gave (with the curve's slope), a value inside a gap from the
//! static guess on the coarse grid only, one at a grid end with a whole
//! cold solve. On 40 curves (four presets and K = 1.3…5 after k1 +2 %
//! and +5 %) it takes half the evaluations of tracing afresh (one curve
//! took more), lacks 4 sane points the fresh traces have (an island of
//! sane points between flagged stretches) and has 20 they lack. A grid
//! value without a point at the end is reported failed
//! (`report_unreached`).

use super::curve::Curve;
use super::fill::Fill;
use super::ledger::Ledger;
use super::mend::Held;
use super::restart::Restart;
use super::seeded::Seeded;
use super::start::StartSearch;
use super::stepper::Stepper;
use super::trace::DownTrace;
use super::{SweepPoint, SweepVariable};
use crate::machine::{self, Machine, Step};
use crate::model::Workspace;
use crate::params::Params;
use crate::solver::{self, Vector};

/// Where the tracer is. Each variant holds what its next solver run needs.
pub(super) enum Phase {
    /// Nothing done yet: where to start tracing (the base operating
    /// point's value, if it belongs to this curve) and the unknowns of a
    /// nearby converged point to start from ([`Tracer::with_hint`]).
    Begin {
        anchor: Option<f64>,
        hint: Option<Vector>,
    },
    /// Searching for a sane starting point.
    Start(Box<StartSearch>),
    /// Tracing down from the start, then trying the values below.
    Down(Box<DownTrace>),
    /// Tracing up from the frontier; a step in progress, if any.
    Up(Option<Box<Stepper>>),
    /// Solving a grid value afresh (after a gap, past a fold, or when no
    /// start was found), then tracing on from it (see [`Restart`]).
    Restart(Restart),
    /// The failed restart values before a sane point tried again from it
    /// (see [`Held`]).
    Mend(Box<Held>),
    /// The curve traced: each grid value still without a sane point is
    /// tried once more for one (see [`Fill`]).
    Fill(Box<Fill>),
    /// A seeded curve ([`Tracer::with_seed`]): each point of the seed
    /// solved again, one per run; then [`Phase::Fill`].
    Seeded(Box<Seeded>),
    Done,
}

/// Follows one solution curve `F(u, λ) = 0` over a grid of λ values.
pub struct Tracer {
    /// The curve's context: model, workspace, frame, options.
    pub(super) cx: Curve,
    /// Its points, failures and work attribution.
    pub(super) lg: Ledger,
    pub(super) phase: Phase,
}

impl Tracer {
    /// A tracer for steering ratio `k` over `values` of `variable`, other
    /// parameters from `base`.
    pub fn new(base: &Params, k: f64, variable: SweepVariable, values: &[f64]) -> Tracer {
        let (cx, anchor) = Curve::new(base, k, variable, values);
        Tracer {
            cx,
            lg: Ledger::new(),
            phase: Phase::Begin { anchor, hint: None },
        }
    }

    /// Limit the work of this curve to `nodes` node solves of the march
    /// (default: [`crate::model::Model::solve_budget`] × (4 + values/5));
    /// values the curve has not reached when it is spent are reported
    /// failed with [`crate::solution::Termination::WorkBudget`].
    pub fn with_budget(mut self, nodes: u64) -> Tracer {
        self.cx.ws.budget = nodes;
        self
    }

    /// Start the search for the first point from `pt`, a converged point of
    /// nearby parameters (the GUI's current operating point): Newton from
    /// it usually replaces the cold solves. The curve is the same.
    pub fn with_hint(mut self, pt: &crate::solution::OperatingPoint) -> Tracer {
        if let Phase::Begin { hint, .. } = &mut self.phase {
            *hint = Some(solver::unknowns_from(&self.cx.model, pt));
        }
        self
    }

    /// Trace the curve again after a small change of the parameters, from
    /// `seed`, the points of the same curve (same K, same grid) before the
    /// change, as the app has them while a slider moves: each converged
    /// point of the seed is solved again by Newton from its unknowns (in
    /// the seed's order, on the seed's paths; a value that fails so is
    /// tried from the point solved just before it, if that is its grid
    /// neighbour), and then the last search (`fill`) tries every value
    /// still without a sane point, as for a curve traced from scratch, so
    /// a seeded curve has no gap where a fresh start finds a sane point.
    /// About three evaluations a point where tracing takes six to forty.
    /// The start search and the trace are left out, so a seeded curve can
    /// lack a non-physical branch that the traced curve has.
    pub fn with_seed(mut self, seed: &[SweepPoint]) -> Tracer {
        if let Some(sd) = Seeded::of(&self.cx, seed) {
            self.cx.seeded = true;
            self.phase = Phase::Seeded(Box::new(sd));
        }
        self
    }

    /// Work not in any point's report (evaluations, node solves): the tries
    /// of the last search for sane points (`fill`) after the last point
    /// it found.
    pub fn unreported(&self) -> (u64, u64) {
        (
            self.cx.ws.evaluations - self.lg.reported.0,
            self.cx.ws.work_nodes - self.lg.reported.1,
        )
    }

    /// The curve's workspace: its evaluations, solver runs and work so far.
    pub fn workspace(&self) -> &Workspace {
        &self.cx.ws
    }

    /// The steering ratio of this curve.
    pub fn steering_ratio(&self) -> f64 {
        self.cx.model.params.operation.steering_ratio
    }

    /// The next point of the curve, or `None` when the curve is finished
    /// (checked steps, [`machine::step`], until a point or the end).
    pub fn next_point(&mut self) -> Option<SweepPoint> {
        loop {
            match machine::step(self) {
                Step::Yield(p) => return Some(p),
                Step::Pending => {}
                Step::Done(()) => return None,
            }
        }
    }

    fn done(&self) -> bool {
        matches!(self.phase, Phase::Done)
    }

    /// One solver run at most, in the current phase.
    fn advance(&mut self) {
        self.phase = match std::mem::replace(&mut self.phase, Phase::Done) {
            Phase::Begin { anchor, hint } => self.begin(anchor, hint),
            Phase::Start(s) => self.start_step(s),
            Phase::Down(d) => self.down_step(d),
            Phase::Up(stepper) => self.up_step(stepper),
            Phase::Restart(r) => self.restart_step(r),
            Phase::Mend(h) => self.mend_step(h),
            Phase::Fill(fl) => self.fill_step(fl),
            Phase::Seeded(sd) => self.seeded_step(sd),
            Phase::Done => Phase::Done,
        };
        if self.done() {
            self.report_unreached();
        }
    }
}

/// The curve as a resumable computation: each step makes at most one
/// solver run and yields the next point when one is ready.
impl Machine for Tracer {
    type Item = SweepPoint;
    type Output = ();

    fn step(&mut self) -> Step<SweepPoint, ()> {
        if self.lg.queue.is_empty() && !self.done() {
            self.advance();
        }
        match self.lg.queue.pop_front() {
            Some(p) => Step::Yield(p),
            None if self.done() => Step::Done(()),
            None => Step::Pending,
        }
    }

    fn runs(&self) -> u64 {
        self.cx.ws.solves
    }
}
