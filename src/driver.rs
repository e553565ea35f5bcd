//! The public ways to solve one operating point: a cold [`solve`], and
//! [`solve_warm`] from a nearby previous point (a slider step). Both fall
//! back, when Newton and the K homotopy of [`solver::ColdSolve`] fail, to
//! tracing the solution curve of the same K from a physically sane point
//! toward the requested value (MODEL.md §10: "continuation from a good
//! point"), which reaches points a cold Newton cannot.
//!
//! All of it is one algorithm, [`Solve`], a [`Machine`] of one solver run
//! per step: [`solve_with`] runs it to the end; the app steps it over
//! frames or on a worker thread (its policy [`Policy::Display`]).
//!
//! This module sits above [`solver`] and [`crate::continuation`] so that neither depends
//! on the other's caller.

use crate::continuation::{Fallback, is_sane};
use crate::machine::{self, Machine, Step};
use crate::model::{Given, Model, Workspace};
use crate::params::Params;
use crate::solution::{OperatingPoint, Solution};
use crate::solver::{self, NewtonOutcome, SolveOptions, Vector};

/// Solve the operating point of `params` from a cold start.
pub fn solve(params: &Params) -> Solution {
    solve_with(params, &SolveOptions::default())
}

/// Solve with options (see the module docs for the fall-backs): a
/// [`Solve`] run to its end.
///
/// The whole solve, fall-backs included, is bounded by the work budget of
/// [`Model::solve_budget`] node solves of the march; a solve that cannot finish
/// within it fails with [`crate::Termination::WorkBudget`].
pub fn solve_with(params: &Params, opts: &SolveOptions) -> Solution {
    machine::run_to_end(&mut Solve::new(params, opts), |_| {})
}

/// Re-solve after a small change of the parameters (a slider step): Newton
/// warm started from `previous`, the converged point of the old parameters;
/// the cold path if that fails or lands on a point that fails the sanity
/// check.
pub fn solve_warm(params: &Params, previous: &OperatingPoint, opts: &SolveOptions) -> Solution {
    machine::run_to_end(&mut Solve::warm(params, previous, opts), |_| {})
}

/// A fixed workload for comparing environments (native and browser, one
/// thread): the figure set of `params` as the app traces it after a change
/// far from the last case (no near curve to re-trace from): the operating
/// point ([`solve`]), then the curve of its K from it and the curve of each
/// other K of `set`. Returns the number of points (so the work cannot be
/// optimised away).
pub fn figure_set_points(params: &Params, set: &[f64]) -> usize {
    use crate::continuation::{SweepVariable, Tracer, slip_grid};
    let op = solve(params);
    let current = params.operation.steering_ratio;
    let mut ks = vec![current];
    ks.extend(set.iter().filter(|&&k| (k - current).abs() >= 1e-9));
    let mut points = 0;
    for &k in &ks {
        let mut tracer = Tracer::new(params, k, SweepVariable::OuterSlip, &slip_grid());
        if let Some(pt) = op.point.as_ref().filter(|_| k == current) {
            tracer = tracer.with_hint(pt);
        }
        machine::run_to_end(&mut tracer, |_| points += 1);
    }
    points
}

/// Newton from `previous` only, with no cold fall-back: the point on the
/// same branch as `previous` for parameters near its own, or `None` if
/// Newton does not converge there. No sanity test: a branch that leaves
/// the sane region (a pitch past 10°, say) is still that branch. For
/// callers that must not jump to another root (a fit's trial values: a row
/// solved cold may land on another of the model's roots, which makes the
/// sum of squares jump; a step too long is better shortened).
pub fn solve_near(
    params: &Params,
    previous: &OperatingPoint,
    opts: &SolveOptions,
) -> Option<Solution> {
    let mut near = Start::new(params);
    let out = near.newton_from(previous, opts);
    out.converged().then(|| near.finish(out, opts))
}

/// [`solve_near`] from the unknowns `guess` (a predictor's, from a point
/// of nearby parameters), with no fall-back.
pub fn solve_from(params: &Params, guess: Vector, opts: &SolveOptions) -> Option<Solution> {
    let mut near = Start::new(params);
    let out = solver::newton(&near.model, guess, near.lambda, &mut near.ws, opts);
    out.converged().then(|| near.finish(out, opts))
}

/// A model, its λ and a workspace with one solve's budget.
struct Start {
    model: Model,
    lambda: f64,
    ws: Workspace,
}

impl Start {
    fn new(params: &Params) -> Start {
        let model = Model::new(params);
        let (_, lambda) = Given::of(params.operation.mode);
        let mut ws = model.workspace();
        ws.budget = model.solve_budget();
        Start { model, lambda, ws }
    }

    /// One Newton run from `previous`'s unknowns.
    fn newton_from(&mut self, previous: &OperatingPoint, opts: &SolveOptions) -> NewtonOutcome {
        let guess = solver::unknowns_from(&self.model, previous);
        solver::newton(&self.model, guess, self.lambda, &mut self.ws, opts)
    }

    fn finish(&mut self, out: NewtonOutcome, opts: &SolveOptions) -> Solution {
        solver::finish(&self.model, self.lambda, out, &mut self.ws, opts)
    }
}

/// What a [`Solve`] takes for a point good enough to stop at, and how much
/// work its search along the curve may make.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Policy {
    /// A single solve's (the CLI, the library): a cold outcome that
    /// converged to plausible unknowns ([`solver::plausible`]) ends it; the
    /// search along the curve gets what is left of the one solve's budget.
    Single,
    /// The app's operating point, after the frame's Newton run found no
    /// sane point: only a point that passes the whole sanity check
    /// ([`is_sane`], the load check included) ends it; the search gets a
    /// curve's budget ([`crate::continuation::Tracer`]'s own).
    Display,
}

/// One operating point solved one solver run per step: a warm Newton run
/// from a previous point ([`Solve::warm`]), the cold solve
/// ([`solver::ColdSolve`]: the static guess, doubled sinkages, the paper
/// closure's start or the K homotopy), then, where that gives no point
/// good enough ([`Policy`]) and [`SolveOptions::continuation`] allows, the
/// continuation search [`Fallback`] and, if profiles are wanted, a Newton
/// run at the point it found. The traced point is the answer if it is sane
/// or the cold solve did not converge; else the cold solve's.
pub struct Solve {
    params: Params,
    opts: SolveOptions,
    policy: Policy,
    start: Start,
    /// Solver runs of workspaces no longer in use (a warm run's).
    runs_before: u64,
    stage: Stage,
}

enum Stage {
    /// Newton from a previous point's unknowns.
    Warm(Box<OperatingPoint>),
    Cold(Box<solver::ColdSolve>),
    Search {
        fallback: Box<Fallback>,
        cold: Cold,
    },
    /// A Newton run at the traced point for its profiles.
    Profiles {
        traced: Box<Solution>,
        cold: Cold,
    },
    Spent,
}

/// The cold solve's result, kept while the search runs: its outcome (the
/// single solve finishes it at the end, so its report counts all the
/// work) or, under [`Policy::Display`], its solution (finished to test it).
enum Cold {
    Outcome(Box<NewtonOutcome>),
    Finished(Box<Solution>),
}

impl Cold {
    fn converged(&self) -> bool {
        match self {
            Cold::Outcome(o) => o.converged(),
            Cold::Finished(s) => s.converged(),
        }
    }
}

impl Solve {
    /// A cold solve of `params` (the [`Policy::Single`] one).
    pub fn new(params: &Params, opts: &SolveOptions) -> Solve {
        let start = Start::new(params);
        let cold = solver::ColdSolve::new(start.lambda);
        Solve {
            params: params.clone(),
            opts: *opts,
            policy: Policy::Single,
            start,
            runs_before: 0,
            stage: Stage::Cold(Box::new(cold)),
        }
    }

    /// A solve that starts with Newton from `previous` (see [`solve_warm`]).
    pub fn warm(params: &Params, previous: &OperatingPoint, opts: &SolveOptions) -> Solve {
        let mut s = Solve::new(params, opts);
        s.stage = Stage::Warm(Box::new(previous.clone()));
        s
    }

    /// The same solve under another [`Policy`].
    pub fn with_policy(mut self, policy: Policy) -> Solve {
        self.policy = policy;
        self
    }

    /// The parameters being solved.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Newton from the previous point; its result if that converged to
    /// plausible unknowns, else the cold solve on a new workspace.
    fn warm_step(&mut self, previous: &OperatingPoint) -> Step<std::convert::Infallible, Solution> {
        let out = self.start.newton_from(previous, &self.opts);
        if out.converged() && solver::plausible(&self.start.model, &out.u) {
            return Step::Done(self.start.finish(out, &self.opts));
        }
        self.runs_before += self.start.ws.solves;
        self.start = Start::new(&self.params);
        self.stage = Stage::Cold(Box::new(solver::ColdSolve::new(self.start.lambda)));
        Step::Pending
    }

    /// The cold solve's outcome: the answer if good enough, else the search.
    fn after_cold(&mut self, out: NewtonOutcome) -> Step<std::convert::Infallible, Solution> {
        let cold = match self.policy {
            Policy::Single => {
                if out.converged() && solver::plausible(&self.start.model, &out.u) {
                    return Step::Done(self.start.finish(out, &self.opts));
                }
                Cold::Outcome(Box::new(out))
            }
            Policy::Display => {
                let sol = self.start.finish(out, &self.opts);
                if is_sane(&sol) {
                    return Step::Done(sol);
                }
                Cold::Finished(Box::new(sol))
            }
        };
        if !self.opts.continuation {
            return Step::Done(self.answer(cold, None));
        }
        let fallback = Fallback::new(&self.params);
        let fallback = match self.policy {
            Policy::Single => fallback.with_budget(self.start.ws.remaining()),
            Policy::Display => fallback,
        };
        self.stage = Stage::Search {
            fallback: Box::new(fallback),
            cold,
        };
        Step::Pending
    }

    /// The search ended with `found` (its work charged to the solve's).
    fn after_search(
        &mut self,
        found: Option<Solution>,
        cold: Cold,
    ) -> Step<std::convert::Infallible, Solution> {
        match found {
            Some(traced) if self.opts.profiles && traced.point.is_some() => {
                self.stage = Stage::Profiles {
                    traced: Box::new(traced),
                    cold,
                };
                Step::Pending
            }
            Some(traced) if traced.point.is_some() => Step::Done(self.answer(cold, Some(traced))),
            _ => Step::Done(self.answer(cold, None)),
        }
    }

    /// Profiles from a Newton run at the traced point, on a workspace of
    /// its own (its work is not the solve's: the traced point is).
    fn profiles(&mut self, traced: &Solution) -> Solution {
        let pt = traced.point.as_ref().expect("a traced point has a point");
        let mut at = Start::new(&self.params);
        at.ws.budget = u64::MAX;
        let out = at.newton_from(pt, &self.opts);
        self.runs_before += at.ws.solves;
        at.finish(out, &self.opts)
    }

    /// The traced point if sane or the cold solve did not converge (with
    /// the solve's whole work in its report), else the cold solve's result.
    fn answer(&mut self, cold: Cold, traced: Option<Solution>) -> Solution {
        if let Some(mut traced) = traced
            && (is_sane(&traced) || !cold.converged())
        {
            traced.report.evaluations = self.start.ws.evaluations;
            traced.report.work_nodes = self.start.ws.work_nodes;
            return traced;
        }
        match cold {
            Cold::Outcome(out) => self.start.finish(*out, &self.opts),
            Cold::Finished(sol) => *sol,
        }
    }
}

impl Machine for Solve {
    type Item = std::convert::Infallible;
    type Output = Solution;

    fn step(&mut self) -> Step<std::convert::Infallible, Solution> {
        match std::mem::replace(&mut self.stage, Stage::Spent) {
            Stage::Warm(previous) => self.warm_step(&previous),
            Stage::Cold(mut cold) => {
                let s = &mut self.start;
                match cold.step(&s.model, &mut s.ws, &self.opts) {
                    Some(out) => self.after_cold(out),
                    None => {
                        self.stage = Stage::Cold(cold);
                        Step::Pending
                    }
                }
            }
            Stage::Search { mut fallback, cold } => match machine::step(fallback.as_mut()) {
                Step::Done(found) => {
                    solver::charge(&mut self.start.ws, fallback.workspace());
                    self.after_search(found, cold)
                }
                _ => {
                    self.stage = Stage::Search { fallback, cold };
                    Step::Pending
                }
            },
            Stage::Profiles { traced, cold } => {
                let full = self.profiles(&traced);
                Step::Done(self.answer(cold, Some(full)))
            }
            Stage::Spent => panic!("a spent Solve was stepped"),
        }
    }

    fn runs(&self) -> u64 {
        let searching = match &self.stage {
            Stage::Search { fallback, .. } => fallback.runs(),
            _ => 0,
        };
        self.runs_before + self.start.ws.solves + searching
    }
}
