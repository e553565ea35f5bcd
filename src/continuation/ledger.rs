//! The curve's ledger: the points made and queued, what was reached and
//! what failed, the sane points the later stages go on from, and the work
//! attribution (each point reports the work since the point before it).

use super::step::{Frame, Frontier};
use super::{SweepPoint, Tracer};
use crate::solution::Termination;
use crate::solver::{self, NewtonOutcome, Vector};
use std::collections::VecDeque;

/// Failed cold solves of a curve after which its cold solves leave out the
/// homotopy in K ([`solver::ColdSolve::without_homotopy`]). Measured on 80
/// curves (four presets, K = 1.3…5, four grids): cold solves where no curve
/// was found yet (the start search, restarts without a frontier) were 55 %
/// of the work, a failed cold solve's homotopy three quarters of its work,
/// and it reached no point there that the curve did not reach otherwise.
/// After the first failure: the same 2,325 sane points with 31 % less work
/// (after the second: 29 %; with none at all also the same points, but the
/// first cold solve of a curve keeps what a cold `solve` has).
pub(super) const FULL_COLDS: u32 = 1;

/// What one curve has made and tried so far.
pub(super) struct Ledger {
    /// Emitted points waiting to be returned.
    pub(super) queue: VecDeque<SweepPoint>,
    /// The last good point of the current path and its tangent.
    pub(super) frontier: Option<Frontier>,
    /// Highest λ emitted so far (restarts begin above it).
    pub(super) highest: f64,
    /// Current traced path ([`SweepPoint::path`]).
    pub(super) path: u32,
    /// The last sane point emitted: its value and unknowns.
    pub(super) last_sane: Option<(f64, Vector)>,
    /// Solver runs of the last value solved afresh ([`Tracer::fresh_step`]).
    pub(super) fresh_runs: u32,
    /// Cold solves of the start search that failed (grid index, outcome,
    /// solver runs): a restart with no frontier, which would run the same
    /// cold solve again, takes its outcome instead.
    pub(super) cold_failed: Vec<(usize, NewtonOutcome, u32)>,
    /// Cold solves of this curve that found no plausible point.
    pub(super) failed_colds: u32,
    /// Grid values tried from the static guess, and those emitted with a
    /// sane point (for the last search, [`super::fill`]).
    pub(super) static_tried: Vec<f64>,
    /// Grid values tried from the static guess on the coarse grid alone.
    pub(super) coarse_tried: Vec<f64>,
    pub(super) sane_given: Vec<f64>,
    /// Grid values with a point emitted, and those a seeded curve's runs
    /// failed at (value, runs, how the last ended): a value left without
    /// a point when the curve is done is reported failed with it.
    pub(super) reached: Vec<f64>,
    pub(super) unreached: Vec<(f64, u32, Termination)>,
    /// A seeded curve's sane points emitted: (value, unknowns, their slope
    /// du/dλ where known, else zero), for the last search's neighbour tries.
    pub(super) sane_points: Vec<(f64, Vector, Vector)>,
    /// Evaluations and node solves of the workspace when the last point
    /// was made (a point reports the work since).
    pub(super) reported: (u64, u64),
}

impl Ledger {
    /// An empty ledger.
    pub(super) fn new() -> Ledger {
        Ledger {
            static_tried: vec![],
            coarse_tried: vec![],
            sane_given: vec![],
            reached: vec![],
            unreached: vec![],
            sane_points: vec![],
            queue: Default::default(),
            frontier: None,
            highest: f64::NEG_INFINITY,
            path: 0,
            last_sane: None,
            fresh_runs: 0,
            cold_failed: vec![],
            failed_colds: 0,
            reported: (0, 0),
        }
    }

    /// Whether a grid neighbour of `lambda` has a sane point.
    pub(super) fn next_to_sane(&self, frame: &Frame, lambda: f64) -> bool {
        [frame.next_grid(lambda, -1.0), frame.next_grid(lambda, 1.0)]
            .into_iter()
            .flatten()
            .any(|g| self.sane_given.contains(&g))
    }

    /// Whether a new cold solve of this curve tries the homotopy in K: not
    /// once [`FULL_COLDS`] cold solves have failed.
    pub(super) fn homotopy_allowed(&self) -> bool {
        self.failed_colds < FULL_COLDS
    }

    /// The outcome of the start search's failed cold solve at grid index
    /// `idx`, if it made one (the same solve, on a workspace of its own, so
    /// the same result): its runs become the value's fresh runs.
    pub(super) fn take_cold_failed(&mut self, idx: usize) -> Option<NewtonOutcome> {
        let k = self.cold_failed.iter().position(|(i, _, _)| *i == idx)?;
        let (_, out, runs) = self.cold_failed.swap_remove(k);
        self.fresh_runs = runs;
        Some(out)
    }
}

/// Say why a value solved afresh (or retried) failed: no branch reached
/// it and `runs` fresh starts did not converge. A failure that already
/// says why (outside the model's domain, out of work) is kept as it is.
pub(super) fn mark_not_reached(p: &mut SweepPoint, runs: u32) {
    let t = &mut p.solution.report.termination;
    if let Termination::NotReached { starts, .. } = t {
        *starts = runs;
        return;
    }
    if matches!(
        t,
        Termination::IterationLimit
            | Termination::StepTooSmall
            | Termination::SingularJacobian
            | Termination::NonFinite
            | Termination::Stalled { .. }
    ) {
        *t = Termination::NotReached {
            starts: runs,
            last: Box::new(t.clone()),
        };
    }
}

impl Tracer {
    /// The point of outcome `out` at `lambda` on the current path, with
    /// the work since the point before it.
    pub(super) fn solution_at(&mut self, lambda: f64, out: NewtonOutcome) -> SweepPoint {
        let mut solution =
            solver::finish(&self.cx.model, lambda, out, &mut self.cx.ws, &self.cx.opts);
        // A point's work is what the curve spent since its previous point,
        // so the points of a curve add up to the curve's work.
        let (evaluations, nodes) = self.lg.reported;
        self.lg.reported = (self.cx.ws.evaluations, self.cx.ws.work_nodes);
        solution.report.evaluations = self.cx.ws.evaluations - evaluations;
        solution.report.work_nodes = self.cx.ws.work_nodes - nodes;
        SweepPoint {
            given: lambda,
            solution,
            path: self.lg.path,
        }
    }

    /// A value the curve did not reach: a point with the reason and no numbers.
    pub(super) fn failed(&mut self, lambda: f64, why: Termination) -> SweepPoint {
        let out = NewtonOutcome {
            u: Vector::zeros(),
            termination: why,
            iterations: 0,
            last: None,
        };
        self.solution_at(lambda, out)
    }

    /// Queue a point and remember the highest λ reached.
    pub(super) fn emit(&mut self, point: SweepPoint) {
        self.lg.highest = self.lg.highest.max(point.given);
        if !self.lg.reached.contains(&point.given) {
            self.lg.reached.push(point.given);
        }
        if let Some(pt) = point
            .solution
            .converged_point()
            .filter(|p| p.warnings.is_empty())
        {
            let u = solver::unknowns_from(&self.cx.model, pt);
            self.lg.last_sane = Some((point.given, u));
            if self.cx.seeded {
                self.lg.sane_points.push((point.given, u, Vector::zeros()));
            }
            self.lg.sane_given.push(point.given);
        }
        self.lg.queue.push_back(point);
    }

    /// Once the curve is done: a failed point for each grid value that has
    /// none (only a seeded curve can leave one: a value where its seed had
    /// no point, or that its runs and the last search did not solve).
    pub(super) fn report_unreached(&mut self) {
        let values: Vec<f64> = self
            .cx
            .frame
            .grid
            .iter()
            .copied()
            .filter(|g| !self.lg.reached.contains(g))
            .collect();
        for v in values {
            let why = if self.cx.ws.exhausted() {
                Termination::WorkBudget {
                    evaluations: self.cx.ws.evaluations,
                }
            } else {
                let (runs, last) = self
                    .lg
                    .unreached
                    .iter()
                    .rev()
                    .find(|(g, _, _)| *g == v)
                    .map_or((0, Termination::StepTooSmall), |(_, r, t)| (*r, t.clone()));
                Termination::NotReached {
                    starts: runs,
                    last: Box::new(last),
                }
            };
            self.lg.path += 1;
            let p = self.failed(v, why);
            self.emit(p);
        }
    }
}
