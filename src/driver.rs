//! The public ways to solve one operating point: a cold [`solve`], and
//! [`solve_warm`] from a nearby previous point (a slider step). Both fall
//! back, when Newton and the K homotopy of [`solver::solve_cold`] fail, to
//! tracing the solution curve of the same K from a physically sane point
//! toward the requested value (MODEL.md §10: "continuation from a good
//! point"), which reaches points a cold Newton cannot.
//!
//! This module sits above [`solver`] and [`crate::continuation`] so that neither depends
//! on the other's caller.

use crate::continuation::{Fallback, is_sane};
use crate::model::{Given, Model, Workspace};
use crate::params::Params;
use crate::solution::{OperatingPoint, Solution};
use crate::solver::{self, NewtonOutcome, SolveOptions};

/// Solve the operating point of `params` from a cold start.
pub fn solve(params: &Params) -> Solution {
    solve_with(params, &SolveOptions::default())
}

/// Solve with options (see the module docs for the fall-backs).
///
/// The whole solve, fall-backs included, is bounded by the work budget of
/// [`Model::solve_budget`] node solves of the march; a solve that cannot finish
/// within it fails with [`crate::Termination::WorkBudget`].
pub fn solve_with(params: &Params, opts: &SolveOptions) -> Solution {
    let model = Model::new(params);
    let (_, lambda) = Given::of(params.operation.mode);
    let mut ws = model.workspace();
    ws.budget = model.solve_budget();
    let out = solver::solve_cold(&model, lambda, &mut ws, opts);
    settle(params, &model, lambda, out, &mut ws, opts)
}

/// Re-solve after a small change of the parameters (a slider step): Newton
/// warm started from `previous`, the converged point of the old parameters;
/// the cold path if that fails or lands on a point that fails the sanity
/// check.
pub fn solve_warm(params: &Params, previous: &OperatingPoint, opts: &SolveOptions) -> Solution {
    let near = Near::newton(params, previous, opts);
    if near.out.converged() && solver::plausible(&near.model, &near.out.u) {
        return near.finish(opts);
    }
    solve_with(params, opts)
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
    let near = Near::newton(params, previous, opts);
    near.out.converged().then(|| near.finish(opts))
}

/// A Newton run at `params` from `previous`'s unknowns, within the solve
/// budget ([`solve_warm`], [`solve_near`]).
struct Near {
    model: Model,
    lambda: f64,
    ws: Workspace,
    out: NewtonOutcome,
}

impl Near {
    fn newton(params: &Params, previous: &OperatingPoint, opts: &SolveOptions) -> Near {
        let model = Model::new(params);
        let (_, lambda) = Given::of(params.operation.mode);
        let mut ws = model.workspace();
        ws.budget = model.solve_budget();
        let guess = solver::unknowns_from(&model, previous);
        let out = solver::newton(&model, guess, lambda, &mut ws, opts);
        Near {
            model,
            lambda,
            ws,
            out,
        }
    }

    fn finish(self, opts: &SolveOptions) -> Solution {
        let Near {
            model,
            lambda,
            mut ws,
            out,
        } = self;
        solver::finish(&model, lambda, out, &mut ws, opts)
    }
}

/// Finish a cold outcome, or replace it by the point that continuation
/// along the curve reaches when the cold outcome failed or is not sane.
fn settle(
    params: &Params,
    model: &Model,
    lambda: f64,
    out: NewtonOutcome,
    ws: &mut Workspace,
    opts: &SolveOptions,
) -> Solution {
    let sane = out.converged() && solver::plausible(model, &out.u);
    if !sane
        && opts.continuation
        && let Some(mut traced) = by_continuation(params, opts, ws)
        && (is_sane(&traced) || !out.converged())
    {
        traced.report.evaluations = ws.evaluations;
        traced.report.work_nodes = ws.work_nodes;
        return traced;
    }
    solver::finish(model, lambda, out, ws, opts)
}

/// The requested point as reached by the continuation [`Fallback`], within
/// what is left of `ws`'s budget (charged to it). `None` if the curve never
/// converges there.
fn by_continuation(params: &Params, opts: &SolveOptions, ws: &mut Workspace) -> Option<Solution> {
    let mut fallback = Fallback::new(params).with_budget(ws.remaining());
    let best = fallback.run();
    solver::charge(ws, fallback.workspace());
    // Profiles, if asked for, from a final solve at the traced point.
    match (best, opts.profiles) {
        (Some(sol), true) => {
            let pt = sol.point.as_ref()?;
            let model = Model::new(params);
            let (_, lambda) = Given::of(params.operation.mode);
            let mut ws = model.workspace();
            let out = solver::newton(
                &model,
                solver::unknowns_from(&model, pt),
                lambda,
                &mut ws,
                opts,
            );
            Some(solver::finish(&model, lambda, out, &mut ws, opts))
        }
        (best, _) => best,
    }
}
