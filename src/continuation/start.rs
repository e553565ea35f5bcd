//! The start search: a sane point to trace the curve from, at the grid
//! values nearest the anchor (the base operating point) or the middle of
//! the range — Newton from the hint first, then cold solves in order —
//! and, if none converges, a restart at every value in turn.

use super::Tracer;
use super::fresh::{Attempt, ColdRun, Fresh};
use super::tracer::Phase;
use crate::solver::{self, NewtonOutcome, Vector};

/// The search for a physically plausible starting point: grid values
/// nearest the anchor (the base operating point), or the middle of the
/// range, first (MODEL.md §10: "continuation from a good point").
pub(super) struct StartSearch {
    /// Grid indices to try, nearest the anchor first.
    pub(super) order: Vec<usize>,
    pub(super) next: usize,
    /// The unknowns of a nearby converged point, until tried.
    pub(super) hint: Option<Vector>,
    /// A cold solve in progress: its grid index and state.
    pub(super) cold: Option<(usize, Fresh)>,
    /// The first converged (but not plausible) start, used if no plausible
    /// one is found.
    pub(super) fallback: Option<(usize, NewtonOutcome)>,
}

impl Tracer {
    /// The start search's order of grid values (nearest `anchor`, else the
    /// middle of the grid, first), or the end of an empty grid.
    pub(super) fn begin(&mut self, anchor: Option<f64>, hint: Option<Vector>) -> Phase {
        let grid = &self.cx.frame.grid;
        let n = grid.len();
        if n == 0 {
            return Phase::Done;
        }
        let mid = match anchor {
            Some(a) if a >= grid[0] && a <= grid[n - 1] => a,
            _ => 0.5 * (grid[0] + grid[n - 1]),
        };
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| (grid[a] - mid).abs().total_cmp(&(grid[b] - mid).abs()));
        order.truncate(8);
        Phase::Start(Box::new(StartSearch {
            order,
            next: 0,
            hint,
            cold: None,
            fallback: None,
        }))
    }

    /// One run of the start search: Newton from the hint (a converged
    /// point of nearby parameters) at the grid value nearest the anchor,
    /// then cold solves in order (each its first run, then its fall-backs).
    pub(super) fn start_step(&mut self, mut s: Box<StartSearch>) -> Phase {
        if let Some(guess) = s.hint.take() {
            let idx = s.order[0];
            let lambda = self.cx.frame.grid[idx];
            let out = self.cx.natural(guess, lambda);
            if out.converged() && solver::plausible(&self.cx.model, &out.u) {
                return self.begin_down(idx, out);
            }
            return Phase::Start(s);
        }
        let cold = match s.cold.take() {
            Some(c) => Some(c),
            None if s.next < s.order.len() => {
                let idx = s.order[s.next];
                s.next += 1;
                let lambda = self.cx.frame.grid[idx];
                Some((
                    idx,
                    Fresh::new(
                        lambda,
                        Attempt::Cold(Box::new(ColdRun::fresh(
                            lambda,
                            &self.cx.ws,
                            &self.cx.model,
                            self.lg.homotopy_allowed(),
                        ))),
                    ),
                ))
            }
            None => None,
        };
        if let Some((idx, f)) = cold {
            match self.fresh_step(f) {
                Err(f) => s.cold = Some((idx, *f)),
                Ok(out) if out.converged() && solver::plausible(&self.cx.model, &out.u) => {
                    return self.begin_down(idx, out);
                }
                Ok(out) => {
                    if out.converged() && s.fallback.is_none() {
                        s.fallback = Some((idx, out));
                    } else if !out.converged() {
                        self.lg.cold_failed.push((idx, out, self.lg.fresh_runs));
                    }
                }
            }
            return Phase::Start(s);
        }
        match s.fallback {
            Some((idx, out)) => self.begin_down(idx, out),
            None => {
                // Nothing converged near the middle: try every value in order.
                self.lg.highest = f64::NEG_INFINITY;
                self.begin_restart()
            }
        }
    }
}
