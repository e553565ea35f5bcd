//! The last search (fill): once the curve is traced, each grid value
//! still without a sane point is tried once more — from the sane point
//! found just below it, a seeded curve's sane neighbour, else the static
//! guess — and the missed values below a sane point found are mended from
//! it; a sane point found is a path of its own.

use super::fresh::{Attempt, Fresh};
use super::mend::{Anchor, Slot};
use super::tracer::Phase;
use super::{SweepPoint, Tracer};
use crate::solver::{NewtonOutcome, Vector};
use std::collections::VecDeque;

/// The last search of a curve, for the values it has no sane point at
/// (failed, or only a point of another, non-physical, branch: issue 8, a
/// sweep must not miss a sane point that a cold solve finds). Ascending,
/// each value is solved from the sane point the search found at the value
/// below it, else from the static guess (fine grid, then coarse) unless
/// the curve tried that already; a sane point found is emitted as a point
/// of its own path (so a value can have two points, as past a fold).
pub(super) struct Fill {
    pub(super) values: VecDeque<f64>,
    pub(super) current: Option<Fresh>,
    /// The last sane point found: its value, unknowns and path.
    pub(super) last: Option<(f64, Vector, u32)>,
    /// The values passed since without a sane point (ascending), tried
    /// again from a sane point found above them (`mending`).
    pub(super) missed: Vec<f64>,
    /// A sane point found after missed values, held while they are tried
    /// from it, nearest first, each from the one found above it; the
    /// points found (descending) and the unknowns of the last.
    pub(super) mending: Option<(SweepPoint, Vec<SweepPoint>, Anchor)>,
}

impl Tracer {
    /// The curve is traced: the search for sane points at the values
    /// without one ([`Fill`]), unless the work budget is spent.
    pub(super) fn begin_fill(&mut self) -> Phase {
        if self.cx.ws.exhausted() {
            return Phase::Done;
        }
        let values: VecDeque<f64> = self
            .cx
            .frame
            .grid
            .iter()
            .copied()
            .filter(|g| !self.lg.sane_given.contains(g))
            .collect();
        if values.is_empty() {
            return Phase::Done;
        }
        Phase::Fill(Box::new(Fill {
            values,
            current: None,
            last: None,
            missed: vec![],
            mending: None,
        }))
    }

    /// One run of the search for sane points ([`Fill`]). Values it has
    /// nothing to try at are passed without a run.
    pub(super) fn fill_step(&mut self, mut fl: Box<Fill>) -> Phase {
        if let Some((found, mended, from)) = fl.mending.take() {
            return self.fill_mend(fl, found, mended, from);
        }
        let current = match fl.current.take() {
            Some(f) => f,
            None => match self.fill_next(&mut fl) {
                Some(f) => f,
                None => return Phase::Done,
            },
        };
        let v = current.lambda;
        match self.fresh_step(current) {
            Err(f) => fl.current = Some(*f),
            Ok(out) => self.fill_settled(&mut fl, v, out),
        }
        Phase::Fill(fl)
    }

    /// The next value with something to try, and its attempt; the values
    /// passed on the way are missed. `None` past the last value.
    fn fill_next(&self, fl: &mut Fill) -> Option<Fresh> {
        loop {
            let v = fl.values.pop_front()?;
            if let Some(f) = self.fill_attempt(fl, v) {
                return Some(f);
            }
        }
    }

    /// What the last search tries at `v`: from the sane point found below
    /// it or a seeded curve's sane neighbour, else from the static guess
    /// unless the curve tried that, else the deeper guess next to a sane
    /// point; `None` (the value missed) if nothing is left to try.
    fn fill_attempt(&self, fl: &mut Fill, v: f64) -> Option<Fresh> {
        let below = self.cx.frame.next_grid(v, -1.0);
        let above = self.cx.frame.next_grid(v, 1.0);
        let tried = self.lg.static_tried.contains(&v)
            || (self.lg.coarse_tried.contains(&v) && !self.lg.next_to_sane(&self.cx.frame, v));
        let last = fl.last.filter(|(g, _, _)| Some(*g) == below);
        // Next to a sane point (an edge of a gap): one more start.
        let deeper = last.is_some() || self.lg.next_to_sane(&self.cx.frame, v);
        // A seeded curve also starts from a sane grid neighbour it
        // solved before (a traced curve did so while tracing).
        let near = [below, above]
            .into_iter()
            .flatten()
            .find_map(|g| self.lg.sane_points.iter().find(|(h, _, _)| *h == g))
            .map(|(g, u, slope)| (*g, u + slope * (v - g), 0));
        // At an end of the grid next to a sane point, a seeded
        // curve's last try is a cold solve's fall-backs, as a
        // traced curve's restart there ([`Fresh::edge`]).
        let edge = self.cx.seeded && near.is_some() && (below.is_none() || above.is_none());
        match last.or(near) {
            Some((_, u, _)) => Some(Fresh {
                skip_static: tried,
                deeper,
                edge,
                ..Fresh::new(v, Attempt::FromLast(u))
            }),
            // Inside a gap the static try is the coarse grid's
            // only (see `Attempt::Static`).
            None if !tried => Some(Fresh {
                deeper,
                ..Fresh::new(v, Attempt::Static)
            }),
            None if deeper => Some(Fresh::new(v, Attempt::Deeper)),
            None => {
                fl.last = None;
                fl.missed.push(v);
                None
            }
        }
    }

    /// The value `v` settled with `out`: a sane point emitted on the path
    /// of the one found below it (or a new one), or held while the missed
    /// values below it are mended; else the value is missed (a seeded
    /// curve's flagged point shown where it has no point).
    fn fill_settled(&mut self, fl: &mut Fill, v: f64, out: NewtonOutcome) {
        let u = out.u;
        let anchor = Anchor::of(v, &out);
        let reported = self.lg.reported;
        let mut p = self.solution_at(v, out);
        if !super::is_sane(&p.solution) {
            if p.solution.converged() && !self.lg.reached.contains(&v) {
                // A seeded curve's value without a point: its
                // non-physical one is shown (flagged), as a traced
                // curve shows it.
                self.lg.path += 1;
                p.path = self.lg.path;
                self.emit(p);
            } else {
                // Nothing found: its work goes with the next point.
                let why = p.solution.report.termination.clone();
                self.lg.unreached.push((v, self.lg.fresh_runs, why));
                self.lg.reported = reported;
            }
            fl.last = None;
            fl.missed.push(v);
            return;
        }
        let below = self.cx.frame.next_grid(v, -1.0);
        p.path = match fl.last {
            Some((g, _, path)) if Some(g) == below => path,
            _ => {
                self.lg.path += 1;
                self.lg.path
            }
        };
        fl.last = Some((v, u, p.path));
        if fl.missed.last().copied() == below && below.is_some() {
            fl.mending = Some((p, vec![], anchor));
        } else {
            fl.missed.clear();
            self.emit(p);
        }
    }

    /// One run: the nearest missed value below `found` (or below the last
    /// point mended) mended from the sane point above it; once one fails
    /// or none is left, the points found are emitted in grid order.
    pub(super) fn fill_mend(
        &mut self,
        mut fl: Box<Fill>,
        found: SweepPoint,
        mut mended: Vec<SweepPoint>,
        from: Anchor,
    ) -> Phase {
        let lowest = mended.last().map_or(found.given, |m| m.given);
        let next = fl
            .missed
            .pop()
            .filter(|&w| self.cx.frame.next_grid(lowest, -1.0) == Some(w));
        if let Some(w) = next {
            let slot = Slot::Missed {
                lambda: w,
                path: found.path,
                found: &mut mended,
            };
            if let Some(anchor) = self.mend(slot, &from) {
                fl.mending = Some((found, mended, anchor));
                return Phase::Fill(fl);
            }
        }
        fl.missed.clear();
        for m in mended.into_iter().rev() {
            self.emit(m);
        }
        self.emit(found);
        Phase::Fill(fl)
    }
}
