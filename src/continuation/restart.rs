//! The restart: a new path at the grid values above the highest reached
//! (after a gap, past a fold, or when no start was found), each solved
//! afresh in turn until one converges; the trace goes on from it, after
//! the failed values just before it are mended from it.

use super::fresh::{Attempt, ColdRun, Fresh};
use super::ledger::mark_not_reached;
use super::mend::{Anchor, Held};
use super::step::OnCurve;
use super::tracer::Phase;
use super::{SweepPoint, Tracer};
use crate::solver::{NewtonOutcome, Vector};

/// A restart in progress: grid value `idx` solved afresh, then tracing on
/// from it.
pub(super) struct Restart {
    pub(super) idx: usize,
    /// The value's fresh attempt, once begun.
    pub(super) attempt: Option<Fresh>,
    /// The failed points of the values just before (ascending), emitted
    /// once this one is settled (and mended from it first, if it is sane:
    /// `Phase::Mend`).
    pub(super) held: Vec<SweepPoint>,
}

impl Tracer {
    /// Start (or restart after a gap) a new path at the next grid value
    /// above the highest λ reached; the values are then tried in turn
    /// until one converges.
    pub(super) fn begin_restart(&mut self) -> Phase {
        self.lg.path += 1;
        let idx = if self.lg.highest.is_finite() {
            let eps = 1e-12 * (1.0 + self.lg.highest.abs());
            self.cx
                .frame
                .grid
                .iter()
                .position(|&g| g > self.lg.highest + eps)
                .unwrap_or(self.cx.frame.grid.len())
        } else {
            0
        };
        Phase::Restart(Restart {
            idx,
            attempt: None,
            held: vec![],
        })
    }

    /// One run of a restart at grid value `idx` (Newton from the last good
    /// point, then from the static guess; a cold solve if there is none
    /// yet); once it is done the value is emitted, and tracing goes on from
    /// it if it converged, else the next value is tried. Past the grid, the
    /// curve is done.
    pub(super) fn restart_step(&mut self, r: Restart) -> Phase {
        let Restart { idx, attempt, held } = r;
        let attempt = match attempt {
            Some(a) => a,
            None if idx >= self.cx.frame.grid.len() => {
                for h in held {
                    self.emit(h);
                }
                return self.begin_fill();
            }
            None => self.restart_attempt(idx),
        };
        let lambda = attempt.lambda;
        let known = match (&attempt.stage, attempt.runs_before) {
            (Attempt::Cold(_), None) => self.lg.take_cold_failed(idx),
            _ => None,
        };
        match known.map_or_else(|| self.fresh_step(attempt), Ok) {
            Ok(out) => self.restart_settled(idx, held, lambda, out),
            Err(next) => Phase::Restart(Restart {
                idx,
                attempt: Some(*next),
                held,
            }),
        }
    }

    /// The fresh attempt at grid value `idx`: from the frontier (see
    /// [`Tracer::restart_start`]), a cold solve if there is none; a sane
    /// point just below is its neighbour.
    fn restart_attempt(&mut self, idx: usize) -> Fresh {
        let lambda = self.cx.frame.grid[idx];
        let below = self.cx.frame.next_grid(lambda, -1.0);
        let neighbour = self
            .lg
            .last_sane
            .as_ref()
            .filter(|(g, _)| Some(*g) == below)
            .map(|(_, u)| *u);
        Fresh {
            edge: neighbour.is_some() && self.cx.frame.is_end(lambda),
            neighbour,
            ..Fresh::new(
                lambda,
                match &self.lg.frontier {
                    Some((pt, _)) => self.restart_start(lambda, pt.u, pt.lambda),
                    None => Attempt::Cold(Box::new(ColdRun::fresh(
                        lambda,
                        &self.cx.ws,
                        &self.cx.model,
                        self.lg.homotopy_allowed(),
                    ))),
                },
            )
        }
    }

    /// The restart's value settled with `out`: emitted with the held ones
    /// and traced on from, mended from first, or held while the next value
    /// is tried.
    fn restart_settled(
        &mut self,
        idx: usize,
        mut held: Vec<SweepPoint>,
        lambda: f64,
        out: NewtonOutcome,
    ) -> Phase {
        let on = OnCurve::of(&out, lambda);
        let anchor = Anchor::of(lambda, &out);
        let mut point = self.solution_at(lambda, out);
        mark_not_reached(&mut point, self.lg.fresh_runs);
        let next = on.and_then(|pt| self.cx.frame.tangent(&pt, None).map(|t| (pt, t)));
        match next {
            Some(next) if !held.is_empty() && super::is_sane(&point.solution) => {
                Phase::Mend(Box::new(Held {
                    held,
                    mended: vec![],
                    from: anchor,
                    next: (point, next),
                }))
            }
            Some(next) => {
                for h in held {
                    self.emit(h);
                }
                self.emit(point);
                self.lg.frontier = Some(next);
                Phase::Up(None)
            }
            None => {
                if point.solution.converged() {
                    for h in held.drain(..) {
                        self.emit(h);
                    }
                    self.emit(point);
                } else {
                    held.push(point);
                }
                Phase::Restart(Restart {
                    idx: idx + 1,
                    attempt: None,
                    held,
                })
            }
        }
    }

    /// The first try at grid value `g` of a restart, given the frontier `u`
    /// at λ = `at`: Newton from it when it is next to `g`; from across a
    /// gap the static guess (measured on 80 curves: the same points and 2
    /// more, 1 % less work). (Below the downward trace the trace's end
    /// stays the first start at every value: from it the K = 2.2 curve
    /// reaches 0.02 and 0.04 across the failed 0.06, the static guess
    /// does not.)
    pub(super) fn restart_start(&self, g: f64, u: Vector, at: f64) -> Attempt {
        if self.cx.frame.adjacent(g, at) {
            Attempt::FromLast(u)
        } else {
            Attempt::Static
        }
    }
}
