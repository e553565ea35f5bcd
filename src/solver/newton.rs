//! Damped Newton at fixed λ with a backtracking line search (MODEL.md §10).

use super::*;
use crate::model::{Model, Workspace};
use crate::solution::Termination;

/// Result of a Newton run.
#[derive(Debug, Clone)]
pub struct NewtonOutcome {
    pub u: Vector,
    pub termination: Termination,
    pub iterations: usize,
    /// Linearisation at the last accepted iterate (if any could be evaluated).
    pub last: Option<Linearised>,
}

impl NewtonOutcome {
    pub fn converged(&self) -> bool {
        self.termination == Termination::Converged
    }
    pub fn residual_norm(&self) -> f64 {
        self.last.as_ref().map_or(f64::NAN, |l| l.f.amax())
    }
}

/// Damped Newton at fixed λ from `u0` (MODEL.md §10).
///
/// With [`SolveOptions::warm_spans`] its evaluations find the span roots
/// (MODEL.md G4) from those of the evaluation before ([`Workspace::
/// warm_spans`]); a point that converges so is confirmed by an evaluation
/// on the bracketed roots, and the run converges only where that one is
/// below the tolerance (else it goes on with bracketed roots).
pub fn newton(
    model: &Model,
    u0: Vector,
    lambda: f64,
    ws: &mut Workspace,
    opts: &SolveOptions,
) -> NewtonOutcome {
    ws.warm_spans = opts.warm_spans;
    let out = newton_run(model, u0, lambda, ws, opts);
    ws.warm_spans = false;
    out
}

/// Where an evaluation made with warm span roots
/// ([`Linearised::warm_roots`]) meets `done`, the same point evaluated on
/// the bracketed span roots (and warm roots off from here on in `ws`): the
/// evaluation a converged point stands on.
pub fn confirm(
    model: &Model,
    u: &Vector,
    lambda: f64,
    ws: &mut Workspace,
    lin: Linearised,
    done: impl Fn(&Linearised) -> bool,
) -> Result<Linearised, String> {
    if !lin.warm_roots || !done(&lin) {
        return Ok(lin);
    }
    ws.warm_spans = false;
    linearise(model, u, lambda, ws)
}

/// A Newton iterate whose scaled residual is below this takes its next
/// evaluation on bracketed span roots: by quadratic convergence the step
/// from it is expected to reach the tolerance, so that evaluation also
/// confirms the point ([`confirm`]) and no extra one is needed.
pub const CONFIRM_AHEAD: f64 = 1e-6;

/// [`linearise`] at the next iterate of a run whose last evaluation had
/// the scaled residual `last_norm`: on bracketed span roots from below
/// [`CONFIRM_AHEAD`], else as the run's [`Workspace::warm_spans`] says
/// (which it leaves as it was).
pub fn linearise_next(
    model: &Model,
    u: &Vector,
    lambda: f64,
    ws: &mut Workspace,
    last_norm: f64,
) -> Result<Linearised, String> {
    let warm = ws.warm_spans;
    ws.warm_spans = warm && last_norm > CONFIRM_AHEAD;
    let lin = linearise(model, u, lambda, ws);
    ws.warm_spans = warm;
    lin
}

fn newton_run(
    model: &Model,
    u0: Vector,
    lambda: f64,
    ws: &mut Workspace,
    opts: &SolveOptions,
) -> NewtonOutcome {
    ws.solves += 1;
    let caps = step_caps(model);
    let mut u = u0;
    let mut last_domain: Option<String> = None;
    if ws.exhausted() {
        return out_of_work(u, 0, None, ws);
    }
    let mut lin = match linearise(model, &u, lambda, ws) {
        Ok(l) => l,
        Err(why) => return stopped(u, Termination::OutsideDomain(why), 0, None),
    };
    // Residual 2-norms of the iterations, kept only for the stall test.
    let mut norms = Vec::new();
    for it in 0..=opts.max_iterations {
        lin = match check_iterate(model, &u, lambda, ws, opts, lin, it, &mut norms) {
            Ok(l) => l,
            Err(out) => return *out,
        };
        if it == opts.max_iterations {
            break;
        }
        let Some(du) = newton_direction(&lin, &caps) else {
            return stopped(u, Termination::SingularJacobian, it, Some(lin));
        };
        match line_search(model, &u, &du, lambda, ws, opts, &lin) {
            Search::Accepted(nu, nl, hit_domain) => {
                u = nu;
                lin = *nl;
                last_domain = hit_domain;
            }
            Search::Failed(termination) => return stopped(u, termination, it + 1, Some(lin)),
            Search::OutOfWork => return out_of_work(u, it + 1, Some(lin), ws),
        }
    }
    let termination = match last_domain {
        Some(why) => Termination::OutsideDomain(format!(
            "{why} (the Newton steps kept running into this limit)"
        )),
        None => Termination::IterationLimit,
    };
    stopped(u, termination, opts.max_iterations, Some(lin))
}

/// A Newton run's outcome.
fn stopped(
    u: Vector,
    termination: Termination,
    iterations: usize,
    last: Option<Linearised>,
) -> NewtonOutcome {
    NewtonOutcome {
        u,
        termination,
        iterations,
        last,
    }
}

/// The tests of iterate `u` (iteration `it`, linearisation `lin`) before a
/// step from it: confirmed on bracketed span roots where it meets the
/// tolerance ([`confirm`]); converged, non-finite, or stalled
/// ([`SolveOptions::stall_window`], its 2-norm pushed on `norms`) ends the
/// run (`Err`); else the linearisation to step from.
#[allow(clippy::too_many_arguments)]
fn check_iterate(
    model: &Model,
    u: &Vector,
    lambda: f64,
    ws: &mut Workspace,
    opts: &SolveOptions,
    lin: Linearised,
    it: usize,
    norms: &mut Vec<f64>,
) -> Result<Linearised, Box<NewtonOutcome>> {
    let u = *u;
    let converged =
        |l: &Linearised| l.f.iter().all(|v| v.is_finite()) && l.f.amax() <= opts.tolerance;
    if lin.warm_roots && converged(&lin) && ws.exhausted() {
        return Err(Box::new(out_of_work(u, it, Some(lin), ws)));
    }
    let lin = match confirm(model, &u, lambda, ws, lin, converged) {
        Ok(l) => l,
        Err(why) => {
            let out = stopped(u, Termination::OutsideDomain(why), it, None);
            return Err(Box::new(out));
        }
    };
    if !lin.f.iter().all(|v| v.is_finite()) {
        return Err(Box::new(stopped(u, Termination::NonFinite, it, Some(lin))));
    }
    if lin.f.amax() <= opts.tolerance {
        return Err(Box::new(stopped(u, Termination::Converged, it, Some(lin))));
    }
    let w = opts.stall_window;
    if w > 0 {
        let norm = lin.f.norm();
        if it >= w && norm > STALL_RATIO * norms[it - w] {
            let stall = Termination::Stalled { iterations: w };
            return Err(Box::new(stopped(u, stall, it, Some(lin))));
        }
        norms.push(norm);
    }
    Ok(lin)
}

/// The Newton step `J du = −f` from `lin`, scaled down so that no unknown
/// moves more than its cap ([`step_caps`]); `None` where the Jacobian is
/// singular to working precision.
fn newton_direction(lin: &Linearised, caps: &Vector) -> Option<Vector> {
    let mut du = lin.jac.lu().solve(&(-lin.f))?;
    if !du.iter().all(|v| v.is_finite()) {
        return None;
    }
    let over = du.component_div(caps).amax();
    if over > 1.0 {
        du /= over;
    }
    Some(du)
}

/// How a line search ended.
enum Search {
    /// The accepted iterate, its linearisation, and the domain limit a
    /// longer trial ran into, if any.
    Accepted(Vector, Box<Linearised>, Option<String>),
    /// No acceptable step above [`SolveOptions::min_step`].
    Failed(Termination),
    /// The work budget ran out.
    OutOfWork,
}

/// Backtracking line search on ½Σf² along `du` from `u` (MODEL.md §10;
/// along a Newton direction the directional derivative is −Σf²), with a
/// quadratic model of the merit for each shorter trial.
fn line_search(
    model: &Model,
    u: &Vector,
    du: &Vector,
    lambda: f64,
    ws: &mut Workspace,
    opts: &SolveOptions,
    lin: &Linearised,
) -> Search {
    let f0 = 0.5 * lin.f.norm_squared();
    let mut t = 1.0;
    let mut hit_domain: Option<String> = None;
    loop {
        if ws.exhausted() {
            return Search::OutOfWork;
        }
        let trial = u + du * t;
        match linearise_next(model, &trial, lambda, ws, lin.f.amax()) {
            Err(why) => {
                hit_domain = Some(why);
                t *= 0.25;
            }
            Ok(l) if l.f.iter().all(|v| v.is_finite()) => {
                let f1 = 0.5 * l.f.norm_squared();
                if f1 <= f0 * (1.0 - 2e-4 * t) {
                    return Search::Accepted(trial, Box::new(l), hit_domain);
                }
                // Quadratic model of the merit along the step.
                let tq = t * t * f0 / (f1 - f0 + 2.0 * t * f0);
                t = if tq.is_finite() {
                    tq.clamp(0.1 * t, 0.5 * t)
                } else {
                    0.5 * t
                };
            }
            _ => t *= 0.25,
        }
        if t < opts.min_step {
            break;
        }
    }
    // A line search that ends against the kinematic limit (K3) means the
    // solution lies beyond it: say so.
    Search::Failed(match hit_domain {
        Some(why) => {
            Termination::OutsideDomain(format!("{why} (the Newton step was stopped at this limit)"))
        }
        None => Termination::StepTooSmall,
    })
}

/// The outcome of a Newton run stopped by the work budget.
fn out_of_work(
    u: Vector,
    iterations: usize,
    last: Option<Linearised>,
    ws: &Workspace,
) -> NewtonOutcome {
    NewtonOutcome {
        u,
        termination: Termination::WorkBudget {
            evaluations: ws.evaluations,
        },
        iterations,
        last,
    }
}
