//! The fresh-value ladder: one grid value solved afresh, one solver run
//! per step, each stage of the [`Attempt`] ladder tried when the one
//! before found no (plausible) point: Newton from the last good point,
//! from a converged neighbour, from the static guess (the curve's grid,
//! then the coarse one, then a polish), from the deeper guess, and the
//! cold solve's fall-backs (K homotopy).

use super::Tracer;
use super::curve::RESTART;
use crate::model::{Model, Workspace};
use crate::solution::Termination;
use crate::solver::{self, NewtonOutcome, SolveOptions, Vector};

/// One grid value solved afresh, one solver run per poll.
pub(super) struct Fresh {
    pub(super) lambda: f64,
    pub(super) stage: Attempt,
    /// The unknowns of a converged sane neighbour on the grid, tried after
    /// the last good point (issue 8: a value a warm solve from a converged
    /// neighbour reaches is not reported failed).
    pub(super) neighbour: Option<Vector>,
    /// An end of the grid next to a sane neighbour: the cold solve's
    /// fall-backs (K homotopy) are its last try too, since no value beyond
    /// it can lead the curve there. (Tried at every value next to a sane
    /// neighbour, it cost the figure set 40 % more work and reached no more
    /// values: inside the range the neighbours reach what it reaches.)
    pub(super) edge: bool,
    /// The curve's solver runs when the first stage began.
    pub(super) runs_before: Option<u64>,
    /// The curve tried this value from the static guess already: after
    /// the last good point, no more tries.
    pub(super) skip_static: bool,
    /// After the tries from the static guess, one from the deeper guess
    /// ([`Attempt::Deeper`]).
    pub(super) deeper: bool,
}

impl Fresh {
    pub(super) fn new(lambda: f64, stage: Attempt) -> Fresh {
        Fresh {
            lambda,
            stage,
            neighbour: None,
            edge: false,
            runs_before: None,
            skip_static: false,
            deeper: false,
        }
    }

    /// The same value at its next stage.
    pub(super) fn then(self, stage: Attempt) -> Fresh {
        Fresh { stage, ..self }
    }
}

/// The stages of solving a value afresh (see [`Tracer::fresh_step`]).
pub(super) enum Attempt {
    /// Newton from the last good point (restart options).
    FromLast(Vector),
    /// Newton from a converged neighbour (restart options), on a workspace
    /// of its own ([`super::curve::Curve::neighbour_newton`]).
    FromNeighbour(Vector),
    /// Newton from the static guess (restart options).
    Static,
    /// Where that found no plausible point (its outcome kept), Newton from
    /// the static guess on the coarse grid ([`super::curve::Curve::coarse`]).
    Coarse(Box<NewtonOutcome>),
    /// Newton from the coarse grid's solution (restart options); the
    /// static try's outcome is kept unless this one is plausible.
    Polish(Vector, Box<NewtonOutcome>),
    /// Newton from the static guess with the sinkages doubled (the cold
    /// solve's second start), for a value of the last search next to a
    /// sane point.
    Deeper,
    /// A cold solve ([`solver::ColdSolve`]), one Newton run per poll.
    Cold(Box<ColdRun>),
    /// Newton from the static guess on the coarse grid alone (then, if
    /// it converges, [`Attempt::Polish`]): a seeded curve's value inside a
    /// gap, away from any sane point ([`Tracer::with_seed`]).
    CoarseOnly,
}

/// A cold solve in progress, with its own workspace if it has one (its
/// work charged to the curve's after every run).
pub(super) struct ColdRun {
    pub(super) cold: solver::ColdSolve,
    pub(super) cws: Option<Workspace>,
    /// Work of `cws` already charged (evaluations, node solves, runs).
    pub(super) charged: (u64, u64, u64),
}

impl ColdRun {
    /// A cold solve on a workspace of its own.
    pub(super) fn fresh(lambda: f64, curve: &Workspace, model: &Model, homotopy: bool) -> ColdRun {
        let cold = solver::ColdSolve::new(lambda);
        ColdRun {
            cold: if homotopy {
                cold
            } else {
                cold.without_homotopy()
            },
            cws: Some(solver::sub_workspace(model, curve)),
            charged: (0, 0, 0),
        }
    }
}

/// A fresh value's run: `Ok` with the outcome when done, else the value at
/// its next stage.
pub(super) type Tried = Result<NewtonOutcome, Box<Fresh>>;

impl Tracer {
    /// One run of solving a value afresh: `Ok` with the outcome when done,
    /// else the attempt's next stage. Newton from the last good point is
    /// followed, if it fails, by Newton from the static guess (the full
    /// cold start, with the K homotopy, is kept for the first point of a
    /// curve: restarts past a gap are many).
    pub(super) fn fresh_step(&mut self, mut f: Fresh) -> Tried {
        let runs_before = *f.runs_before.get_or_insert(self.cx.ws.solves);
        let r = self.fresh_stage(f);
        if r.is_ok() {
            self.lg.fresh_runs = u32::try_from(self.cx.ws.solves - runs_before).unwrap_or(u32::MAX);
        }
        r
    }

    /// The run of the value's current stage.
    fn fresh_stage(&mut self, mut f: Fresh) -> Tried {
        let stage = std::mem::replace(&mut f.stage, Attempt::Static);
        match stage {
            Attempt::FromLast(guess) => self.try_last(f, guess),
            Attempt::FromNeighbour(guess) => self.try_neighbour(f, guess),
            Attempt::Static => self.try_static(f),
            Attempt::Coarse(fine) => self.coarse_after_fine(f, fine),
            Attempt::CoarseOnly => self.coarse_only(f),
            Attempt::Polish(guess, fine) => self.polish(f, guess, fine),
            Attempt::Deeper => self.try_deeper(f),
            Attempt::Cold(run) => self.cold_run(f, run),
        }
    }

    /// [`Attempt::FromLast`]: Newton from the last good point.
    fn try_last(&mut self, mut f: Fresh, guess: Vector) -> Tried {
        let lambda = f.lambda;
        // A seeded curve's last search goes on from its points as
        // a natural step of the curve would (its options).
        let opts = if self.cx.seeded {
            self.cx.opts
        } else {
            RESTART
        };
        let out = solver::newton(&self.cx.model, guess, lambda, &mut self.cx.ws, &opts);
        if out.converged() {
            return Ok(out);
        }
        if f.skip_static && f.neighbour.is_none() {
            if f.deeper {
                f.deeper = false;
                return Err(Box::new(f.then(Attempt::Deeper)));
            }
            return Ok(out);
        }
        let next = match f.neighbour.take() {
            Some(n) if n != guess => Attempt::FromNeighbour(n),
            _ => Attempt::Static,
        };
        Err(Box::new(f.then(next)))
    }

    /// [`Attempt::FromNeighbour`]: Newton from a converged neighbour.
    fn try_neighbour(&mut self, f: Fresh, guess: Vector) -> Tried {
        let out = self.cx.neighbour_newton(guess, f.lambda);
        if out.converged() {
            Ok(out)
        } else {
            Err(Box::new(f.then(Attempt::Static)))
        }
    }

    /// [`Attempt::Static`]: Newton from the static guess (inside a gap on
    /// the coarse grid only).
    fn try_static(&mut self, f: Fresh) -> Tried {
        let lambda = f.lambda;
        if self.cx.coarse.is_some()
            && !f.edge
            && !f.deeper
            && !self.lg.next_to_sane(&self.cx.frame, lambda)
        {
            // Inside a gap (no sane grid neighbour emitted yet):
            // the coarse grid's try only; the last search tries
            // the fine grid here if a neighbour is sane by then.
            self.lg.coarse_tried.push(lambda);
            return Err(Box::new(f.then(Attempt::CoarseOnly)));
        }
        self.lg.static_tried.push(lambda);
        let guess = solver::initial_guess(&self.cx.model, lambda);
        let out = solver::newton(&self.cx.model, guess, lambda, &mut self.cx.ws, &RESTART);
        if self.cx.coarse.is_some()
            && !(out.converged() && solver::plausible(&self.cx.model, &out.u))
        {
            return Err(Box::new(f.then(Attempt::Coarse(Box::new(out)))));
        }
        self.after_static(f, out)
    }

    /// Newton from the static guess on the coarse grid, on a workspace of
    /// its own, its work charged to the curve's (`None` without a coarse
    /// grid).
    fn coarse_newton(&mut self, lambda: f64) -> Option<NewtonOutcome> {
        let coarse = self.cx.coarse.as_ref()?;
        let guess = solver::initial_guess(coarse, lambda);
        let mut cws = solver::sub_workspace(coarse, &self.cx.ws);
        let out = solver::newton(coarse, guess, lambda, &mut cws, &RESTART);
        solver::charge_since(&mut self.cx.ws, &cws, &mut (0, 0, 0));
        Some(out)
    }

    /// [`Attempt::Coarse`]: the coarse grid's try after the fine grid's
    /// found no plausible point.
    fn coarse_after_fine(&mut self, f: Fresh, fine: Box<NewtonOutcome>) -> Tried {
        let Some(out) = self.coarse_newton(f.lambda) else {
            return self.after_static(f, *fine);
        };
        if out.converged() {
            return Err(Box::new(f.then(Attempt::Polish(out.u, fine))));
        }
        self.after_static(f, *fine)
    }

    /// [`Attempt::CoarseOnly`]: the coarse grid's try alone (inside a gap).
    fn coarse_only(&mut self, f: Fresh) -> Tried {
        let Some(out) = self.coarse_newton(f.lambda) else {
            return Err(Box::new(f.then(Attempt::Static)));
        };
        // What is reported if the curve's grid finds nothing (the
        // coarse grid's residuals; its unknowns are no point of
        // this model): no solution reached, with how the coarse
        // run ended (a kinematic limit its Newton ran into says
        // nothing about this value).
        let nothing = NewtonOutcome {
            termination: Termination::NotReached {
                starts: 1,
                last: Box::new(if out.converged() {
                    Termination::StepTooSmall
                } else {
                    out.termination.clone()
                }),
            },
            ..out.clone()
        };
        if out.converged() {
            return Err(Box::new(f.then(Attempt::Polish(out.u, Box::new(nothing)))));
        }
        self.after_static(f, nothing)
    }

    /// [`Attempt::Polish`]: Newton on the curve's grid from the coarse
    /// grid's solution; `fine` is kept unless this one is plausible.
    fn polish(&mut self, f: Fresh, guess: Vector, fine: Box<NewtonOutcome>) -> Tried {
        let out = solver::newton(&self.cx.model, guess, f.lambda, &mut self.cx.ws, &RESTART);
        if out.converged() && solver::plausible(&self.cx.model, &out.u) {
            self.after_static(f, out)
        } else {
            self.after_static(f, *fine)
        }
    }

    /// [`Attempt::Deeper`]: Newton from the deeper guess.
    fn try_deeper(&mut self, mut f: Fresh) -> Tried {
        let guess = solver::deeper_guess(&self.cx.model, f.lambda);
        let out = solver::newton(&self.cx.model, guess, f.lambda, &mut self.cx.ws, &RESTART);
        f.deeper = false;
        self.after_static(f, out)
    }

    /// [`Attempt::Cold`]: one run of a cold solve.
    fn cold_run(&mut self, f: Fresh, mut run: Box<ColdRun>) -> Tried {
        // A cold solve of the start search or a restart runs on a
        // workspace of its own, as `trackturn solve` makes it: what
        // earlier trials left in the curve's first guesses must not
        // steer it (issue 8: a start search that found only the
        // rolled-over branch where a cold solve finds the physical
        // one).
        // A try like the restarts' (on 80 curves: the same points
        // with 6 % less work than with the natural steps' 1e-6).
        let opts = SolveOptions {
            min_step: solver::TRY_MIN_STEP,
            ..self.cx.opts
        };
        let done = match run.cws.as_mut() {
            Some(cws) => {
                cws.budget = self.cx.ws.remaining() + cws.work_nodes;
                let done = run.cold.step(&self.cx.model, cws, &opts);
                solver::charge_since(&mut self.cx.ws, cws, &mut run.charged);
                done
            }
            None => run.cold.step(&self.cx.model, &mut self.cx.ws, &opts),
        };
        let Some(out) = done else {
            return Err(Box::new(f.then(Attempt::Cold(run))));
        };
        if !(out.converged() && solver::plausible(&self.cx.model, &out.u)) {
            self.lg.failed_colds += 1;
        }
        if let Some(cws) = run.cws {
            // Its first guesses are those of the point the
            // curve may go on from.
            self.cx.ws.guesses_outer = cws.guesses_outer;
            self.cx.ws.guesses_inner = cws.guesses_inner;
        }
        Ok(out)
    }

    /// The end of a try from the static guess: at an end of the grid next
    /// to a sane neighbour, a try that found no plausible point goes on
    /// with the cold solve's fall-backs.
    pub(super) fn after_static(&mut self, mut f: Fresh, out: NewtonOutcome) -> Tried {
        let sane = out.converged() && solver::plausible(&self.cx.model, &out.u);
        if !sane && f.deeper {
            f.deeper = false;
            return Err(Box::new(f.then(Attempt::Deeper)));
        }
        if !sane && f.edge {
            f.edge = false;
            let lambda = f.lambda;
            // A seeded curve has made no cold solve: a whole one, as the
            // start search of a traced curve makes it.
            let run = if self.cx.seeded {
                ColdRun::fresh(
                    lambda,
                    &self.cx.ws,
                    &self.cx.model,
                    self.lg.homotopy_allowed(),
                )
            } else {
                ColdRun {
                    cold: solver::ColdSolve::after(lambda, out),
                    cws: None,
                    charged: (0, 0, 0),
                }
            };
            return Err(Box::new(f.then(Attempt::Cold(Box::new(run)))));
        }
        Ok(out)
    }
}
