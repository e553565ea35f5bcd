//! The trace: from the start down to the low end of the grid (the
//! points queued reversed, so the curve is emitted from low λ upward),
//! the values below where it ended solved afresh nearest first (a failed
//! one mended from the value solved below it), then up from the start,
//! restarting where the curve is lost or leaves the grid range.

use super::fresh::{Attempt, Fresh};
use super::ledger::mark_not_reached;
use super::mend::{Anchor, Slot};
use super::step::{Frontier, OnCurve, Vec7};
use super::stepper::{StepPoll, Stepper};
use super::tracer::Phase;
use super::{SweepPoint, Tracer};
use crate::model::LAMBDA;
use crate::solution::Termination;
use crate::solver::{NewtonOutcome, Vector};

/// Continuation steps allowed to one curve.
const MAX_STEPS: usize = 2000;

/// The downward trace from the start.
pub(super) struct DownTrace {
    pub(super) first: SweepPoint,
    /// The start and its upward tangent (where the upward trace begins).
    pub(super) start: Frontier,
    pub(super) state: Frontier,
    pub(super) stepper: Option<Box<Stepper>>,
    pub(super) points: Vec<SweepPoint>,
    pub(super) lowest: f64,
    /// Once the trace ends: the values below the lowest reached.
    pub(super) below: Option<Below>,
}

/// The grid values below the downward trace's end, tried afresh one run
/// per poll, nearest first.
pub(super) struct Below {
    /// Values still to try, ascending (popped from the end).
    pub(super) values: Vec<f64>,
    /// Guess for the next: the last converged point.
    pub(super) guess: Vector,
    pub(super) current: Option<Fresh>,
    /// A failed value above the last one solved (nearer the trace), to be
    /// tried again from it: its index in the trace's points and the point
    /// it is tried from.
    pub(super) mend: Option<(usize, Anchor)>,
}

impl Tracer {
    /// Set up the downward trace from the chosen start.
    pub(super) fn begin_down(&mut self, idx: usize, out: NewtonOutcome) -> Phase {
        let lambda = self.cx.frame.grid[idx];
        let Some(pt0) = OnCurve::of(&out, lambda) else {
            return Phase::Done;
        };
        let mut down_dir = Vec7::zeros();
        down_dir[LAMBDA] = -1.0;
        let (Some(t_down), Some(t_up)) = (
            self.cx.frame.tangent(&pt0, Some(&down_dir)),
            self.cx.frame.tangent(&pt0, None),
        ) else {
            return Phase::Done;
        };
        let first = self.solution_at(lambda, out);
        Phase::Down(Box::new(DownTrace {
            first,
            start: (pt0.clone(), t_up),
            state: (pt0, t_down),
            stepper: None,
            points: vec![],
            lowest: lambda,
            below: None,
        }))
    }

    /// One run of the downward trace, or, once it has ended, of one of the
    /// values below the lowest reached; after the last, the downward part
    /// is queued reversed, so the emitted order is one traced path from low
    /// λ upward, and the upward trace begins at the start.
    pub(super) fn down_step(&mut self, mut d: Box<DownTrace>) -> Phase {
        if let Some(below) = d.below.take() {
            return self.below_step(d, below);
        }
        let stepped = match d.stepper.take() {
            Some(s) => self.step_run(*s),
            None => {
                self.cx.control.steps += 1;
                if self.cx.control.steps > MAX_STEPS {
                    StepPoll::Lost
                } else {
                    self.begin_step(d.state.clone())
                }
            }
        };
        match stepped {
            StepPoll::Pending(s) => d.stepper = Some(s),
            StepPoll::Moved(points, next) => {
                for p in points {
                    d.lowest = d.lowest.min(p.given);
                    d.points.push(p);
                }
                d.state = *next;
            }
            StepPoll::Exit | StepPoll::Lost => {
                d.below = Some(Below {
                    values: self.cx.frame.beyond(d.lowest, -1.0),
                    guess: d.state.0.u,
                    current: None,
                    mend: None,
                });
            }
        }
        Phase::Down(d)
    }

    /// One run at the values below the downward trace's end: a mend in
    /// progress, else the next value afresh; after the last, the downward
    /// part is queued and the upward trace begins.
    pub(super) fn below_step(&mut self, mut d: Box<DownTrace>, mut below: Below) -> Phase {
        if let Some((i, from)) = below.mend.take() {
            // A value that failed from the guess above it, tried again from
            // the converged value below it (issue 8: a warm solve from a
            // converged neighbour must not be reachable where a sweep fails).
            if let Some(a) = self.mend(Slot::Failed(&mut d.points[i]), &from) {
                below.mend = self.failed_above(&d, i).map(|j| (j, a));
            }
            d.below = Some(below);
            return Phase::Down(d);
        }
        let current = match below.current.take() {
            Some(f) => f,
            None => match below.values.pop() {
                Some(g) => {
                    let neighbour = self.cx.sane_at(&d.points, self.cx.frame.next_grid(g, 1.0));
                    Fresh {
                        edge: neighbour.is_some() && self.cx.frame.is_end(g),
                        neighbour,
                        ..Fresh::new(g, Attempt::FromLast(below.guess))
                    }
                }
                None => {
                    let DownTrace {
                        first,
                        start,
                        points,
                        ..
                    } = *d;
                    for p in points.into_iter().rev() {
                        if super::is_sane(&p.solution) {
                            self.lg.sane_given.push(p.given);
                        }
                        if !self.lg.reached.contains(&p.given) {
                            self.lg.reached.push(p.given);
                        }
                        self.lg.queue.push_back(p);
                    }
                    self.emit(first);
                    self.lg.frontier = Some(start);
                    return Phase::Up(None);
                }
            },
        };
        let lambda = current.lambda;
        match self.fresh_step(current) {
            Err(f) => below.current = Some(*f),
            Ok(out) => {
                let u = out.u;
                let anchor = Anchor::of(lambda, &out);
                let converged = out.converged();
                if converged {
                    below.guess = u;
                }
                let mut p = self.solution_at(lambda, out);
                mark_not_reached(&mut p, self.lg.fresh_runs);
                let sane = super::is_sane(&p.solution);
                d.points.push(p);
                if converged && sane {
                    below.mend = self
                        .failed_above(&d, d.points.len() - 1)
                        .map(|j| (j, anchor));
                }
            }
        }
        d.below = Some(below);
        Phase::Down(d)
    }

    /// The failed point of the downward part just above point `i` (the grid
    /// value next above it, tried before it), if there is one.
    pub(super) fn failed_above(&self, d: &DownTrace, i: usize) -> Option<usize> {
        let j = i.checked_sub(1)?;
        let above = self.cx.frame.next_grid(d.points[i].given, 1.0)?;
        let p = &d.points[j];
        (p.given == above && !p.solution.converged()).then_some(j)
    }

    /// One run of the upward trace; a new step begins at the frontier.
    pub(super) fn up_step(&mut self, stepper: Option<Box<Stepper>>) -> Phase {
        let stepped = match stepper {
            Some(s) => self.step_run(*s),
            None => {
                let Some(frontier) = self.lg.frontier.clone() else {
                    return self.begin_restart();
                };
                self.cx.control.steps += 1;
                if self.cx.control.steps > MAX_STEPS || self.cx.ws.exhausted() {
                    self.give_up_above();
                    return Phase::Done;
                }
                self.begin_step(frontier)
            }
        };
        match stepped {
            StepPoll::Pending(s) => Phase::Up(Some(s)),
            StepPoll::Moved(points, next) => {
                for p in points {
                    self.emit(p);
                }
                self.lg.frontier = Some(*next);
                Phase::Up(None)
            }
            // The curve leaves the grid range; values above the highest one
            // reached (beyond a fold) are tried afresh.
            StepPoll::Exit => self.begin_restart(),
            // The continuation could not reach the next value: restart there
            // (Newton from this last good point, then from the static guess),
            // so a value is reported failed only when those fail too, with
            // their reason (issue 8: values that a plain solve reaches were
            // reported "line search step too small" after 0 iterations).
            StepPoll::Lost => self.begin_restart(),
        }
    }

    /// Out of steps or work: the values not reached are reported, not dropped.
    pub(super) fn give_up_above(&mut self) {
        let why = if self.cx.ws.exhausted() {
            Termination::WorkBudget {
                evaluations: self.cx.ws.evaluations,
            }
        } else {
            Termination::IterationLimit
        };
        for g in self.cx.frame.beyond(self.lg.highest, 1.0) {
            let p = self.failed(g, why.clone());
            self.emit(p);
        }
    }
}
