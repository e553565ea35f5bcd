//! The mend (issue 8, no false gaps): a value next to a sane point that
//! failed is tried once more by Newton from that point (with the curve's
//! slope there, if known), on a workspace of its own: where a warm solve
//! from a converged neighbour reaches a sane point, the curve must too.
//! Written once ([`Tracer::mend`]) and used by every stage: a failed
//! crossed value (from its neighbours' unknowns, flat), the values below
//! the downward trace and the failed values before a restart (each a
//! chain: a value mended is the next one's neighbour, [`Held`] for the
//! restart's), and the last search's missed values. Two ways of keeping
//! what it found ([`Slot`]) differ as the stages did before: both are kept.

use super::curve::RESTART;
use super::step::Frontier;
use super::tracer::Phase;
use super::{SweepPoint, Tracer};
use crate::solver::{self, NewtonOutcome, Vector};

/// A sane point a missed neighbour is tried again from: its value, its
/// unknowns and the curve's slope `du/dλ` there (zero where singular), so
/// the first guess is first order in the step.
#[derive(Debug, Clone)]
pub(super) struct Anchor {
    pub(super) lambda: f64,
    pub(super) u: Vector,
    pub(super) slope: Vector,
}

impl Anchor {
    /// The point of a converged outcome at `lambda`, with its slope.
    pub(super) fn of(lambda: f64, out: &NewtonOutcome) -> Anchor {
        Anchor {
            lambda,
            u: out.u,
            slope: out.last.as_ref().map_or_else(Vector::zeros, curve_slope),
        }
    }
    /// A point without a slope: the guess is its unknowns wherever.
    pub(super) fn flat(u: Vector) -> Anchor {
        Anchor {
            lambda: 0.0,
            u,
            slope: Vector::zeros(),
        }
    }
    /// The first guess at `at`: first order in the step.
    pub(super) fn guess(&self, at: f64) -> Vector {
        self.u + self.slope * (at - self.lambda)
    }
    /// The line search's floor of a try from here: a natural step's with a
    /// slope, a restart's without.
    pub(super) fn min_step(&self) -> f64 {
        if self.slope.iter().any(|&x| x != 0.0) {
            solver::MIN_STEP
        } else {
            RESTART.min_step
        }
    }
}

/// The curve's slope `du/dλ = −F_u⁻¹ F_λ` at a linearisation (zero where
/// the Jacobian is singular).
pub(super) fn curve_slope(lin: &solver::Linearised) -> Vector {
    lin.jac
        .lu()
        .solve(&(-lin.dlambda))
        .filter(|d| d.iter().all(|x| x.is_finite()))
        .unwrap_or_else(Vector::zeros)
}

/// Where a mend's point goes: the two behaviours the stages had, kept
/// apart so that every result stays as it was.
pub(super) enum Slot<'a> {
    /// A failed point already made (a crossed value, a value below the
    /// downward trace, a failed value before a restart): the point is made
    /// aside ([`Tracer::aside`], the curve's first guesses and deflections
    /// restored); a sane point takes the slot's place (its path kept), and
    /// either way the try's work is added to the slot's.
    Failed(&'a mut SweepPoint),
    /// A value of the last search without a point: the point is made on
    /// the curve's workspace as it is; a sane one is pushed to `found` on
    /// `path`, else it is dropped and its work goes with the next point.
    Missed {
        lambda: f64,
        path: u32,
        found: &'a mut Vec<SweepPoint>,
    },
}

impl Slot<'_> {
    /// The value tried.
    fn lambda(&self) -> f64 {
        match self {
            Slot::Failed(p) => p.given,
            Slot::Missed { lambda, .. } => *lambda,
        }
    }
}

/// The failed values before a restart's sane point, mended from it, nearest
/// first, each from the sane point found above it, until one fails; then
/// all are emitted in grid order and tracing goes on from `next`.
pub(super) struct Held {
    /// Failed values still to try (ascending, popped from the end).
    pub(super) held: Vec<SweepPoint>,
    /// Those tried (descending).
    pub(super) mended: Vec<SweepPoint>,
    /// The sane point the next is tried from (with the curve's slope).
    pub(super) from: Anchor,
    /// The restart's sane point and its frontier.
    pub(super) next: (SweepPoint, Frontier),
}

impl Tracer {
    /// One run: the value of `slot` tried again from `from` (Newton on a
    /// workspace of its own, the curve's first guesses untouched), the
    /// point kept as `slot` says. The anchor of the sane point found, if
    /// one was.
    pub(super) fn mend(&mut self, slot: Slot<'_>, from: &Anchor) -> Option<Anchor> {
        let lambda = slot.lambda();
        let out = self
            .cx
            .neighbour_newton_to(from.guess(lambda), lambda, from.min_step());
        if !out.converged() {
            return None;
        }
        let anchor = Anchor::of(lambda, &out);
        match slot {
            Slot::Failed(slot) => self.mend_into(slot, lambda, out).then_some(anchor),
            Slot::Missed { path, found, .. } => {
                let reported = self.lg.reported;
                let mut p = self.solution_at(lambda, out);
                if super::is_sane(&p.solution) {
                    p.path = path;
                    found.push(p);
                    return Some(anchor);
                }
                self.lg.reported = reported;
                None
            }
        }
    }

    /// [`Slot::Failed`]: the point of `out` made aside; a sane one takes
    /// the slot's place (its path kept); the try's work is added to the
    /// slot's, so the curve's points still add up to its work. Whether it
    /// is sane.
    fn mend_into(&mut self, slot: &mut SweepPoint, lambda: f64, out: NewtonOutcome) -> bool {
        let mended = self.aside(|t| t.solution_at(lambda, out));
        let sane = super::is_sane(&mended.solution);
        let work = |p: &SweepPoint| (p.solution.report.evaluations, p.solution.report.work_nodes);
        let (e, n) = if sane {
            let old = std::mem::replace(slot, mended);
            slot.path = old.path;
            work(&old)
        } else {
            work(&mended)
        };
        slot.solution.report.evaluations += e;
        slot.solution.report.work_nodes += n;
        sane
    }

    /// One run of [`Held`]: the nearest held failed value mended from the
    /// sane point above it. Once one fails, or none is left, all are
    /// emitted in grid order and tracing goes on from the restart's point.
    pub(super) fn mend_step(&mut self, h: Box<Held>) -> Phase {
        let Held {
            mut held,
            mut mended,
            from,
            next,
        } = *h;
        let (point, frontier) = next;
        if let Some(mut p) = held.pop() {
            let found = self.mend(Slot::Failed(&mut p), &from);
            p.path = point.path;
            mended.push(p);
            if let Some(a) = found.filter(|_| !held.is_empty()) {
                return Phase::Mend(Box::new(Held {
                    held,
                    mended,
                    from: a,
                    next: (point, frontier),
                }));
            }
        }
        for h in held {
            self.emit(h);
        }
        for m in mended.into_iter().rev() {
            self.emit(m);
        }
        self.emit(point);
        self.lg.frontier = Some(frontier);
        Phase::Up(None)
    }

    /// Run `f` (a second try at a failed value) without changing the
    /// node solves' first guesses and the span deflections the curve goes on
    /// from: its work is counted, but the rest of the curve is computed
    /// exactly as if it had not run.
    pub(super) fn aside<R>(&mut self, f: impl FnOnce(&mut Self) -> R) -> R {
        let guesses = (
            self.cx.ws.guesses_outer.clone(),
            self.cx.ws.guesses_inner.clone(),
        );
        let deflections = (
            self.cx.ws.deflection_outer_cm.clone(),
            self.cx.ws.deflection_inner_cm.clone(),
        );
        let r = f(self);
        (self.cx.ws.guesses_outer, self.cx.ws.guesses_inner) = guesses;
        (
            self.cx.ws.deflection_outer_cm,
            self.cx.ws.deflection_inner_cm,
        ) = deflections;
        r
    }
}
