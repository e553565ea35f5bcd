//! The seeded re-trace ([`Tracer::with_seed`]): each point of the curve
//! before a small change solved again by Newton from its unknowns (moved
//! as its predecessor's moved), a value where that fails reached by a
//! continuation step from a neighbour solved; then the last search.

use super::curve::Curve;
use super::step::{Frontier, OnCurve};
use super::stepper::{StepPoll, Stepper};
use super::tracer::Phase;
use super::{SweepPoint, Tracer};
use crate::model::LAMBDA;
use crate::solver::{self, NewtonOutcome, Vector};
use std::collections::VecDeque;

/// The points of a seed ([`Tracer::with_seed`]) still to solve again, in
/// the seed's order, where the last one went, and the continuation steps
/// toward the values where Newton from the seed failed.
pub(super) struct Seeded {
    /// (value, unknowns, the seed's path, whether the seed's point is
    /// sane), in the seed's traced order.
    pub(super) points: VecDeque<SeedPoint>,
    /// The last point solved; `None` after a value that failed.
    pub(super) last: Option<SeededLast>,
    /// Values Newton from the seed failed at, not reached since.
    pub(super) failed: Vec<f64>,
    /// Continuation steps still to make toward a failed value.
    pub(super) retries: Vec<Retry>,
    /// The step in progress, with what it is for.
    pub(super) stepping: Option<(Retry, Box<Stepper>)>,
}

impl Seeded {
    /// The re-trace of `seed` on curve `cx`: its converged points on the
    /// curve's grid, in the seed's order (`None` if there are none).
    pub(super) fn of(cx: &Curve, seed: &[SweepPoint]) -> Option<Seeded> {
        let points: VecDeque<SeedPoint> = seed
            .iter()
            .filter(|p| cx.frame.grid.contains(&p.given))
            .filter_map(|p| {
                let pt = p.solution.converged_point()?;
                Some(SeedPoint {
                    given: p.given,
                    u: solver::unknowns_from(&cx.model, pt),
                    path: p.path,
                    sane: pt.warnings.is_empty(),
                    shift: true,
                })
            })
            .collect();
        (!points.is_empty()).then(|| Seeded {
            points,
            last: None,
            failed: vec![],
            retries: vec![],
            stepping: None,
        })
    }
}

/// A point of a seed still to solve again.
pub(super) struct SeedPoint {
    pub(super) given: f64,
    pub(super) u: Vector,
    /// The seed's path.
    pub(super) path: u32,
    /// Whether the seed's point is sane.
    pub(super) sane: bool,
    /// Whether its first guess may be moved as its predecessor's moved.
    pub(super) shift: bool,
}

/// A seeded curve's continuation step toward a value Newton from the seed
/// failed at.
pub(super) struct Retry {
    pub(super) target: f64,
    /// The point stepped from, its tangent toward `target`.
    pub(super) from: Box<Frontier>,
    pub(super) path: u32,
    /// For a step forward along the seed's order: the seed path and the
    /// last shift, so the seed's next point goes on from the point reached.
    pub(super) resume: Option<(u32, Vector)>,
}

/// The last point a seeded curve solved: the seed's path and its own, the
/// point on the curve, and how far its unknowns moved from the seed's.
pub(super) struct SeededLast {
    pub(super) seed_path: u32,
    pub(super) path: u32,
    pub(super) at: OnCurve,
    pub(super) shift: Vector,
}

impl Tracer {
    /// One run of a seeded curve: a continuation step in progress, else
    /// one toward a value that failed, else the next point of the seed
    /// solved again.
    pub(super) fn seeded_step(&mut self, mut sd: Box<Seeded>) -> Phase {
        if let Some((retry, stepper)) = sd.stepping.take() {
            let r = self.step_run(*stepper);
            return self.seeded_moved(sd, retry, r);
        }
        if let Some(retry) = sd.retries.pop() {
            let r = self.begin_step((*retry.from).clone());
            return self.seeded_moved(sd, retry, r);
        }
        let Some(sp) = sd.points.pop_front() else {
            return self.begin_fill();
        };
        let (v, u, seed_path) = (sp.given, sp.u, sp.path);
        // Newton from the seed's unknowns moved as the point before it on
        // the same path moved (a change of parameters shifts neighbours
        // alike).
        let last = sd
            .last
            .take()
            .filter(|l| l.seed_path == seed_path && self.cx.frame.adjacent(v, l.at.lambda));
        let guess = match &last {
            Some(l) if sp.shift => u + l.shift,
            _ => u,
        };
        let out = self.cx.natural(guess, v);
        if guess != u && sp.sane && !self.cx.sane_outcome(&out) {
            // The shift led off the seed's sane branch (a neighbour moved
            // along another): again, at the next run, from the seed's own
            // unknowns (this run's work goes with the next point).
            sd.points.push_front(SeedPoint { shift: false, ..sp });
            sd.last = last;
            return Phase::Seeded(sd);
        }
        match OnCurve::of(&out, v) {
            None => self.seeded_failed(&mut sd, &sp, last, &out),
            Some(at) => self.seeded_solved(&mut sd, &sp, last, at, out),
        }
        Phase::Seeded(sd)
    }

    /// Newton from the seed failed at `sp`: the value is stepped to from
    /// the point solved before it, as the curve's continuation would.
    fn seeded_failed(
        &mut self,
        sd: &mut Seeded,
        sp: &SeedPoint,
        last: Option<SeededLast>,
        out: &NewtonOutcome,
    ) {
        let v = sp.given;
        self.lg.unreached.push((v, 1, out.termination.clone()));
        sd.failed.push(v);
        // From the point before it, as the curve's continuation would.
        if let Some(l) = last
            && let Some(from) = self.cx.frontier_toward(l.at, v)
        {
            sd.retries.push(Retry {
                target: v,
                from: Box::new(from),
                path: l.path,
                resume: Some((sp.path, l.shift)),
            });
        }
    }

    /// Newton from the seed reached `at`: its point emitted (on the path
    /// of the point before it, else a new one), its slope kept for the
    /// last search, and the failed values next to it stepped to from it.
    fn seeded_solved(
        &mut self,
        sd: &mut Seeded,
        sp: &SeedPoint,
        last: Option<SeededLast>,
        at: OnCurve,
        out: NewtonOutcome,
    ) {
        let (v, u, seed_path) = (sp.given, sp.u, sp.path);
        let path = match &last {
            Some(l) => l.path,
            None => {
                self.lg.path += 1;
                self.lg.path
            }
        };
        let shift = out.u - u;
        let mut p = self.solution_at(v, out);
        p.path = path;
        self.emit(p);
        // The curve's slope there, for the last search's first guess at a
        // neighbour.
        let slope = at
            .lin
            .jac
            .lu()
            .solve(&(-at.lin.dlambda))
            .filter(|d| d.iter().all(|x| x.is_finite()));
        if let (Some(last), Some(d)) = (self.lg.sane_points.last_mut().filter(|s| s.0 == v), slope)
        {
            last.2 = d;
        }
        // A value that failed next to it is reached by continuation from it.
        for g in [
            self.cx.frame.next_grid(v, -1.0),
            self.cx.frame.next_grid(v, 1.0),
        ]
        .into_iter()
        .flatten()
        .filter(|g| sd.failed.contains(g))
        {
            if let Some(from) = self.cx.frontier_toward(at.clone(), g) {
                sd.retries.push(Retry {
                    target: g,
                    from: Box::new(from),
                    path,
                    resume: None,
                });
            }
        }
        sd.last = Some(SeededLast {
            seed_path,
            path,
            at,
            shift,
        });
    }

    /// What a seeded curve's continuation step toward its target gave: its
    /// points (on the retry's path); where it reached the target, the next
    /// value beyond, if that failed too, is stepped to from there, and a
    /// forward step lets the seed's next point go on from it.
    pub(super) fn seeded_moved(&mut self, mut sd: Box<Seeded>, retry: Retry, r: StepPoll) -> Phase {
        match r {
            StepPoll::Pending(s) => sd.stepping = Some((retry, s)),
            StepPoll::Moved(points, next) => {
                let target = retry.target;
                let reached = points
                    .iter()
                    .any(|p| p.given == target && p.solution.converged());
                for mut p in points {
                    p.path = retry.path;
                    self.emit(p);
                }
                if reached {
                    sd.failed.retain(|g| *g != target);
                    if let Some((seed_path, shift)) = retry.resume {
                        sd.last = Some(SeededLast {
                            seed_path,
                            path: retry.path,
                            at: next.0.clone(),
                            shift,
                        });
                    }
                    let beyond = self
                        .cx
                        .frame
                        .next_grid(target, next.1[LAMBDA].signum())
                        .filter(|g| sd.failed.contains(g));
                    if let Some(g) = beyond {
                        sd.retries.push(Retry {
                            target: g,
                            from: next,
                            path: retry.path,
                            resume: None,
                        });
                    }
                }
            }
            StepPoll::Exit | StepPoll::Lost => {}
        }
        Phase::Seeded(sd)
    }
}
