//! Newton–Raphson with a backtracking line search on ½Σf² of the scaled
//! residuals (MODEL.md §10, after Numerical Recipes' `newt`), with the exact
//! Jacobian from forward-mode dual numbers ([`crate::model::Jet`]).
//!
//! [`newton`] is the building block; [`solve_cold`] adds the fall-backs of
//! a cold start and [`finish`] turns an outcome into a [`Solution`]. The
//! public entry points (`solve`, `solve_warm`) are in [`crate::driver`].

use crate::dual::Dual;
use crate::model::{
    Detail, Jet, LAMBDA, Model, N_UNKNOWNS, Workspace, kinematics, soil, w_from_slip,
};
use crate::params::{Closure, Mode};
use crate::solution::{OperatingPoint, Solution, SolveReport, Termination, TrackResult};
use nalgebra::{SMatrix, SVector};

/// Options of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// Fill the per-node profiles of each track.
    pub profiles: bool,
    /// Convergence tolerance on the max-norm of the scaled residuals.
    pub tolerance: f64,
    /// Newton iteration limit.
    pub max_iterations: usize,
    /// When Newton and the K homotopy fail, trace the solution curve to the
    /// point (see [`crate::driver`]); this can cost as much as a sweep, so
    /// an interactive caller may turn it off and show the failure instead.
    pub continuation: bool,
    /// Give up ([`Termination::Stalled`]) when the residuals' 2-norm is
    /// still above [`STALL_RATIO`] times its value this many iterations
    /// earlier; 0 never gives up early. For the many tries of a sweep,
    /// where a failing run is common and another start follows; a single
    /// solve keeps its full iteration limit.
    pub stall_window: usize,
    /// The line search gives up ([`Termination::StepTooSmall`]) below this
    /// fraction of the Newton step. A sweep's tries use
    /// [`TRY_MIN_STEP`] for their restarts: converging runs almost never
    /// accept a step below 1e-3 (33 of 9,036 accepted steps, measured on 60
    /// curves), failing runs do so in a quarter of their iterations, each
    /// after several backtracking evaluations. (The curve's natural steps
    /// keep 1e-6: at a kink of the residual, e.g. K = 1.6, i_o = 0.6, a
    /// converging run crosses it with a step of 1e-5.)
    pub min_step: f64,
    /// Find each evaluation's span roots (MODEL.md G4) by Newton from
    /// those of the evaluation before, confirming a converged point on the
    /// bracketed roots (see [`newton`]): the same points for fewer marches
    /// of the span. Off: every evaluation brackets every root.
    pub warm_spans: bool,
}

/// [`SolveOptions::min_step`] of a single solve.
pub const MIN_STEP: f64 = 1e-6;

/// [`SolveOptions::min_step`] of a sweep's many tries.
pub const TRY_MIN_STEP: f64 = 1e-3;

/// See [`SolveOptions::stall_window`]: a run whose residual 2-norm has not
/// fallen by 1 % in that many iterations is taken as lost. The 2-norm,
/// not the max-norm, because the line search makes ½Σf² fall at every
/// step while the max-norm may rise for a while in a run that converges
/// (K = 2.2, i_o = 0.04 went 7.3e-3 → 9.5e-3 → converged). Measured on the
/// tracer's Newton runs of 80 curves (four presets, K = 1.3…5, four grids)
/// without this test: 91 % of their Newton work was in runs that failed;
/// 6 of 4,071 converging runs were this flat over 5 iterations (their
/// points were reached another way: with the test the 80 curves lose no
/// point), and the test saves a quarter of the Newton work.
pub const STALL_RATIO: f64 = 0.99;

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            profiles: false,
            tolerance: 1e-10,
            max_iterations: 60,
            continuation: true,
            stall_window: 0,
            min_step: MIN_STEP,
            warm_spans: true,
        }
    }
}

pub type Vector = SVector<f64, N_UNKNOWNS>;
pub type Matrix = SMatrix<f64, N_UNKNOWNS, N_UNKNOWNS>;

/// Residuals with their Jacobian at one point.
#[derive(Debug, Clone)]
pub struct Linearised {
    pub f: Vector,
    /// `∂f/∂u`.
    pub jac: Matrix,
    /// `∂f/∂λ`.
    pub dlambda: Vector,
    pub pitch_residual_ncm: f64,
    /// What the same evaluation gives beyond the residuals (no profiles),
    /// so a converged point's outputs need no evaluation of their own
    /// ([`finish`]).
    pub detail: Box<Detail>,
    /// Whether its span roots were found from the evaluation before
    /// ([`Workspace::warm_spans`]) rather than bracketed: such an
    /// evaluation is confirmed before a point stands on it ([`confirm`]).
    pub warm_roots: bool,
}

/// Evaluate residuals and Jacobian in one dual-number pass.
pub fn linearise(
    model: &Model,
    u: &Vector,
    lambda: f64,
    ws: &mut Workspace,
) -> Result<Linearised, String> {
    let uj: [Jet; N_UNKNOWNS] = std::array::from_fn(|k| Dual::var(u[k], k));
    let mut detail = Box::<Detail>::default();
    let warm_roots = ws.warm_spans && ws.span_base.valid;
    let ev = model.residuals(&uj, Dual::var(lambda, LAMBDA), ws, Some(&mut detail))?;
    let mut f = Vector::zeros();
    let mut jac = Matrix::zeros();
    let mut dl = Vector::zeros();
    for (r, res) in ev.residuals.iter().enumerate() {
        f[r] = res.re;
        for c in 0..N_UNKNOWNS {
            jac[(r, c)] = res.eps[c];
        }
        dl[r] = res.eps[LAMBDA];
    }
    Ok(Linearised {
        f,
        jac,
        dlambda: dl,
        pitch_residual_ncm: ev.pitch_residual_ncm.re,
        detail,
        warm_roots,
    })
}

/// Residuals only (real arithmetic).
pub fn residuals(
    model: &Model,
    u: &Vector,
    lambda: f64,
    ws: &mut Workspace,
) -> Result<(Vector, f64), String> {
    let ua: [f64; N_UNKNOWNS] = std::array::from_fn(|k| u[k]);
    let ev = model.residuals(&ua, lambda, ws, None)?;
    Ok((
        Vector::from_column_slice(&ev.residuals),
        ev.pitch_residual_ncm,
    ))
}

/// Largest allowed change of each unknown in one Newton step.
pub fn step_caps(model: &Model) -> Vector {
    let d = model.params.vehicle.contact_length_cm;
    Vector::from_column_slice(&[0.25 * d, 0.25 * d, 0.2, 1.0, 0.5, 0.5 * d])
}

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
        Err(why) => {
            return NewtonOutcome {
                u,
                termination: Termination::OutsideDomain(why),
                iterations: 0,
                last: None,
            };
        }
    };
    // Residual 2-norms of the iterations, kept only for the stall test.
    let mut norms = Vec::new();
    for it in 0..=opts.max_iterations {
        let converged =
            |l: &Linearised| l.f.iter().all(|v| v.is_finite()) && l.f.amax() <= opts.tolerance;
        if lin.warm_roots && converged(&lin) && ws.exhausted() {
            return out_of_work(u, it, Some(lin), ws);
        }
        lin = match confirm(model, &u, lambda, ws, lin, converged) {
            Ok(l) => l,
            Err(why) => {
                return NewtonOutcome {
                    u,
                    termination: Termination::OutsideDomain(why),
                    iterations: it,
                    last: None,
                };
            }
        };
        if !lin.f.iter().all(|v| v.is_finite()) {
            return NewtonOutcome {
                u,
                termination: Termination::NonFinite,
                iterations: it,
                last: Some(lin),
            };
        }
        if lin.f.amax() <= opts.tolerance {
            return NewtonOutcome {
                u,
                termination: Termination::Converged,
                iterations: it,
                last: Some(lin),
            };
        }
        let w = opts.stall_window;
        if w > 0 {
            let norm = lin.f.norm();
            if it >= w && norm > STALL_RATIO * norms[it - w] {
                return NewtonOutcome {
                    u,
                    termination: Termination::Stalled { iterations: w },
                    iterations: it,
                    last: Some(lin),
                };
            }
            norms.push(norm);
        }
        if it == opts.max_iterations {
            break;
        }
        let Some(mut du) = lin.jac.lu().solve(&(-lin.f)) else {
            return NewtonOutcome {
                u,
                termination: Termination::SingularJacobian,
                iterations: it,
                last: Some(lin),
            };
        };
        if !du.iter().all(|v| v.is_finite()) {
            return NewtonOutcome {
                u,
                termination: Termination::SingularJacobian,
                iterations: it,
                last: Some(lin),
            };
        }
        let over = du.component_div(&caps).amax();
        if over > 1.0 {
            du /= over;
        }
        // Backtracking line search on ½Σf²; along a Newton direction the
        // directional derivative is −Σf².
        let f0 = 0.5 * lin.f.norm_squared();
        let mut t = 1.0;
        let mut hit_domain: Option<String> = None;
        let accepted = loop {
            if ws.exhausted() {
                return out_of_work(u, it + 1, Some(lin), ws);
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
                        break Some((trial, l));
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
                break None;
            }
        };
        match accepted {
            Some((nu, nl)) => {
                u = nu;
                lin = nl;
                last_domain = hit_domain;
            }
            None => {
                // A line search that ends against the kinematic limit (K3)
                // means the solution lies beyond it: say so.
                let termination = match hit_domain {
                    Some(why) => Termination::OutsideDomain(format!(
                        "{why} (the Newton step was stopped at this limit)"
                    )),
                    None => Termination::StepTooSmall,
                };
                return NewtonOutcome {
                    u,
                    termination,
                    iterations: it + 1,
                    last: Some(lin),
                };
            }
        }
    }
    let termination = match last_domain {
        Some(why) => Termination::OutsideDomain(format!(
            "{why} (the Newton steps kept running into this limit)"
        )),
        None => Termination::IterationLimit,
    };
    NewtonOutcome {
        u,
        termination,
        iterations: opts.max_iterations,
        last: Some(lin),
    }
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

/// A workspace for a helper model of the same solve (another K, another
/// closure) that may spend what `parent` has left; [`charge`] adds its
/// work back.
pub fn sub_workspace(model: &Model, parent: &Workspace) -> Workspace {
    let mut ws = model.workspace();
    ws.budget = parent.remaining();
    ws
}

/// Count what a [`sub_workspace`] did since `charged` (its evaluations,
/// node solves and solver runs when last charged) against its parent, and
/// update `charged`: for a helper that runs step by step.
pub fn charge_since(parent: &mut Workspace, sub: &Workspace, charged: &mut (u64, u64, u64)) {
    let (e, n, r) = *charged;
    parent.evaluations += sub.evaluations - e;
    parent.work_nodes += sub.work_nodes - n;
    parent.solves += sub.solves - r;
    *charged = (sub.evaluations, sub.work_nodes, sub.solves);
}

/// Count the work of a [`sub_workspace`] against its parent.
pub fn charge(parent: &mut Workspace, sub: &Workspace) {
    parent.evaluations += sub.evaluations;
    parent.work_nodes += sub.work_nodes;
}

/// Initial guess from the static sinkage (C4) and the kinematics at a
/// turning radius 1.3 × the zero-slip one (C1).
pub fn initial_guess(model: &Model, lambda: f64) -> Vector {
    let p = &model.params;
    let (v, soil, op) = (&p.vehicle, &p.soil, &p.operation);
    let d = v.contact_length_cm;
    let s0 = soil::uniform_static_sinkage_cm(soil, v.weight_n, v.track_width_cm, d);
    let io = match op.mode {
        Mode::OuterSlip(_) => lambda,
        Mode::DrawbarPull(_) => 0.15,
    };
    let p0 = v.weight_n / (2.0 * v.track_width_cm * d);
    let sl = &soil.slip_sinkage_long;
    let ssl = sl.c0 * p0.powf(sl.c1) * (io.abs() * d).powf(sl.c2);
    let k = op.steering_ratio;
    let c = v.track_gauge_cm;
    let ii = if k > 1.0 {
        let r = 1.3 * kinematics::zero_slip_radius_cm(k, c);
        1.0 - k * (1.0 - io) * (r - 0.5 * c) / (r + 0.5 * c)
    } else {
        io
    };
    let c2l = sl.c2;
    let q = match op.mode {
        Mode::OuterSlip(_) => 0.0,
        Mode::DrawbarPull(_) => w_from_slip(io, c2l),
    };
    Vector::from_column_slice(&[
        s0 + 0.2 * ssl,
        s0 + 0.9 * ssl,
        0.0,
        q,
        w_from_slip(ii, c2l),
        0.0,
    ])
}

/// [`initial_guess`] with both sinkages doubled: the second start of a
/// cold solve (see [`ColdSolve`], step 2), where the static guess is too
/// shallow (high slip).
pub fn deeper_guess(model: &Model, lambda: f64) -> Vector {
    let mut guess = initial_guess(model, lambda);
    guess[0] *= 2.0;
    guess[1] *= 2.0;
    guess
}

/// The solver's unknowns that reproduce a previous operating point (the
/// inverse of [`Model::decode`]), as a warm start for nearby parameters.
pub fn unknowns_from(model: &Model, pt: &OperatingPoint) -> Vector {
    let p = &model.params;
    let c2l = p.soil.slip_sinkage_long.c2;
    let q = match model.given {
        crate::model::Given::OuterSlip => pt.drawbar_pull_n / p.vehicle.weight_n,
        crate::model::Given::DrawbarPull => w_from_slip(pt.outer_slip, c2l),
    };
    Vector::from_column_slice(&[
        pt.inner.sinkage_front_cm,
        pt.inner.sinkage_rear_cm,
        pt.roll_rad,
        q,
        w_from_slip(pt.inner_slip, c2l),
        pt.pole_x_cm,
    ])
}

/// A cold solve, run to its end (see [`ColdSolve`]).
pub fn solve_cold(
    model: &Model,
    lambda: f64,
    ws: &mut Workspace,
    opts: &SolveOptions,
) -> NewtonOutcome {
    let mut cold = ColdSolve::new(lambda);
    loop {
        if let Some(out) = cold.step(model, ws, opts) {
            return out;
        }
    }
}

/// A cold solve, one Newton run per [`ColdSolve::step`] (so a caller can
/// spread it over frames or polls):
///
/// 1. Newton from [`initial_guess`]; done if that gives a plausible point,
///    or for straight running (K = 1, full closure);
/// 2. Newton from the same guess with the sinkages doubled: the guess
///    takes the static sinkage and a fraction of the slip sinkage, too
///    shallow at high slip (issue 8's example, W = 406.36 N, k2 = 10.281,
///    K = 2.8215, i_o = 0.70977, where the first run stops at the kinematic
///    limit and this one reaches the physical root, R = 42.59 cm, in 8
///    evaluations);
/// 3. for the paper closure (6a, ill-conditioned, MODEL.md §8), Newton from
///    the full-closure solution of the same point (one step); otherwise the
///    homotopy in K from straight running ([`KHomotopy`], one Newton run a
///    step).
///
/// If all fail, the result is the first run's outcome (or the second's, if
/// only that one converged).
pub struct ColdSolve {
    lambda: f64,
    stage: ColdStage,
    /// Whether step 3's homotopy in K is tried (see [`ColdSolve::without_homotopy`]).
    homotopy: bool,
    /// The outcome reported if nothing plausible is found.
    fallback: Option<NewtonOutcome>,
}

enum ColdStage {
    First,
    Deeper,
    Paper,
    Homotopy(Box<KHomotopy>),
}

impl ColdSolve {
    pub fn new(lambda: f64) -> ColdSolve {
        ColdSolve {
            lambda,
            stage: ColdStage::First,
            homotopy: true,
            fallback: None,
        }
    }

    /// The cold solve's fall-backs (steps 2 and 3) after a first run made
    /// elsewhere (a Newton run from the static guess).
    pub fn after(lambda: f64, first: NewtonOutcome) -> ColdSolve {
        ColdSolve {
            lambda,
            stage: ColdStage::Deeper,
            homotopy: true,
            fallback: Some(first),
        }
    }

    /// The same cold solve without the homotopy in K (steps 1 and 2, and
    /// the paper closure's start): for a caller that has seen the homotopy
    /// fail at neighbouring values of the same curve.
    pub fn without_homotopy(mut self) -> ColdSolve {
        self.homotopy = false;
        self
    }

    /// One Newton run; `Some` with the outcome when the cold solve is done.
    pub fn step(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        opts: &SolveOptions,
    ) -> Option<NewtonOutcome> {
        let lambda = self.lambda;
        let sane = |o: &NewtonOutcome| o.converged() && plausible(model, &o.u);
        match &mut self.stage {
            ColdStage::First => {
                let first = newton(model, initial_guess(model, lambda), lambda, ws, opts);
                let op = &model.params.operation;
                let more = op.closure == Closure::Paper || op.steering_ratio > 1.0;
                if sane(&first) || !more {
                    return Some(first);
                }
                self.fallback = Some(first);
                self.stage = ColdStage::Deeper;
                None
            }
            ColdStage::Deeper => {
                let out = newton(model, deeper_guess(model, lambda), lambda, ws, opts);
                if sane(&out) {
                    return Some(out);
                }
                if out.converged() && !self.fallback.as_ref().is_some_and(|f| f.converged()) {
                    self.fallback = Some(out);
                }
                self.stage = if model.params.operation.closure == Closure::Paper {
                    ColdStage::Paper
                } else if !self.homotopy {
                    return Some(self.fallback.take().expect("a first run"));
                } else {
                    ColdStage::Homotopy(Box::new(KHomotopy::new(model, lambda, ws)))
                };
                None
            }
            ColdStage::Paper => {
                let first = self.fallback.take().expect("a first run");
                let mut p = model.params.clone();
                p.operation.closure = Closure::Full;
                let full = Model::new(&p);
                let mut wf = sub_workspace(&full, ws);
                let f = solve_cold(&full, lambda, &mut wf, opts);
                charge(ws, &wf);
                if f.converged() {
                    let out = newton(model, f.u, lambda, ws, opts);
                    if out.converged() || !first.converged() {
                        return Some(out);
                    }
                }
                Some(first)
            }
            ColdStage::Homotopy(h) => match h.step(model, ws, opts)? {
                Some(o) if o.converged() => Some(o),
                _ => Some(self.fallback.take().expect("a first run")),
            },
        }
    }
}

/// Largest roll of a physically sane point, degrees (see [`sanity_warnings`]).
pub const ROLL_LIMIT_DEG: f64 = 3.0;
/// Largest pitch of a physically sane point, degrees.
pub const PITCH_LIMIT_DEG: f64 = 10.0;

/// Quick physical-sanity test of an iterate (MODEL.md §10) from the unknowns
/// alone: the limits of [`sanity_warnings`] (pole within the contact, roll
/// and pitch, no track above the surface at idler or sprocket) except the
/// load check, which needs the forces.
pub fn plausible(model: &Model, u: &Vector) -> bool {
    let v = &model.params.vehicle;
    let d = v.contact_length_cm;
    let so = u[2].sin() * v.track_gauge_cm;
    u[5].abs() <= 0.5 * d
        && u[2].abs() <= ROLL_LIMIT_DEG.to_radians()
        && ((u[1] - u[0]) / d).atan().abs() <= PITCH_LIMIT_DEG.to_radians()
        && [u[0], u[1], u[0] + so, u[1] + so].iter().all(|s| *s >= 0.0)
}

/// The homotopy in K of a cold solve (MODEL.md §9: straight running, K = 1,
/// converges from the static guess), one Newton run per [`KHomotopy::step`]
/// so that a caller can spread it over frames: K = 1 from the static guess,
/// then steps in K toward the model's (secant predictor; the step grows
/// ×1.5 after a plausible point, up to a quarter of the way, and halves
/// after a failure, giving up below 1e-3), then Newton at the model's K on
/// the caller's workspace. The helper models work on a workspace of their
/// own; each step charges its work to the caller's (and one solver run).
pub struct KHomotopy {
    lambda: f64,
    ws_h: Workspace,
    /// Work of `ws_h` already charged to the caller's workspace
    /// (evaluations, node solves, solver runs).
    charged: (u64, u64, u64),
    /// The last plausible point: homotopy parameter s ∈ [0, 1] and unknowns.
    last: Option<(f64, Vector)>,
    /// The one before it (for the secant predictor).
    back: Option<(f64, Vector)>,
    h: f64,
    iterations: usize,
}

impl KHomotopy {
    pub fn new(model: &Model, lambda: f64, parent: &Workspace) -> KHomotopy {
        KHomotopy {
            lambda,
            ws_h: sub_workspace(model, parent),
            charged: (0, 0, 0),
            last: None,
            back: None,
            h: 0.1,
            iterations: 0,
        }
    }

    fn at_k(model: &Model, s: f64) -> Model {
        let k_target = model.params.operation.steering_ratio;
        let mut p = model.params.clone();
        p.operation.steering_ratio = 1.0 + (k_target - 1.0) * s;
        Model::new(&p)
    }

    /// One Newton run; `Some` when the homotopy has ended: the outcome at
    /// the model's K, or `None` if it failed on the way.
    pub fn step(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        opts: &SolveOptions,
    ) -> Option<Option<NewtonOutcome>> {
        let done = self.run(model, ws, opts);
        self.settle(ws);
        done
    }

    /// Charge the helper workspace's new work, and its runs, to `ws`.
    fn settle(&mut self, ws: &mut Workspace) {
        charge_since(ws, &self.ws_h, &mut self.charged);
    }

    fn run(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        opts: &SolveOptions,
    ) -> Option<Option<NewtonOutcome>> {
        let lambda = self.lambda;
        let Some((s_prev, u_prev)) = self.last else {
            let m1 = Self::at_k(model, 0.0);
            let base = newton(
                &m1,
                initial_guess(&m1, lambda),
                lambda,
                &mut self.ws_h,
                opts,
            );
            if !base.converged() {
                return Some(None);
            }
            self.iterations = base.iterations;
            self.last = Some((0.0, base.u));
            return None;
        };
        if s_prev >= 1.0 {
            // Go on from the homotopy's node guesses (work only).
            self.settle(ws);
            ws.guesses_outer = self.ws_h.guesses_outer.clone();
            ws.guesses_inner = self.ws_h.guesses_inner.clone();
            let mut fin = newton(model, u_prev, lambda, ws, opts);
            fin.iterations += self.iterations;
            return Some(Some(fin));
        }
        let s = (s_prev + self.h).min(1.0);
        let mk = Self::at_k(model, s);
        let guess = match self.back {
            Some((sb, ub)) if s_prev > sb => {
                u_prev + (u_prev - ub) * ((s - s_prev) / (s_prev - sb))
            }
            _ => u_prev,
        };
        let out = newton(
            &mk,
            guess,
            lambda,
            &mut self.ws_h,
            &SolveOptions {
                max_iterations: 12,
                ..*opts
            },
        );
        self.iterations += out.iterations;
        if out.converged() && plausible(&mk, &out.u) {
            self.back = self.last;
            self.last = Some((s, out.u));
            self.h = (self.h * 1.5).min(0.25);
        } else {
            self.h *= 0.5;
            // Given up below 1/100 of the way (it was 1/1000): on 80 curves
            // of the four presets the same points with 18 % less work, and
            // the same results of 180 single cold solves.
            if self.h < 1e-2 || self.ws_h.exhausted() {
                return Some(None);
            }
        }
        None
    }
}

/// Turn a Newton outcome into a [`Solution`] (with the sanity check).
pub fn finish(
    model: &Model,
    lambda: f64,
    out: NewtonOutcome,
    ws: &mut Workspace,
    opts: &SolveOptions,
) -> Solution {
    let p = &model.params;
    let residual_norm = out.residual_norm();
    let residuals: [f64; N_UNKNOWNS] = out
        .last
        .as_ref()
        .map_or([f64::NAN; N_UNKNOWNS], |l| std::array::from_fn(|k| l.f[k]));
    let pitch = out.last.as_ref().map_or(f64::NAN, |l| l.pitch_residual_ncm);
    let point = if !out.converged() {
        None
    } else if let Some(l) = out.last.as_ref().filter(|_| !opts.profiles) {
        // The converged evaluation's own outputs (the same u and λ).
        point_from_detail(model, &l.detail)
    } else {
        operating_point(model, &out.u, lambda, ws, opts.profiles)
    };
    let termination = if out.converged() && point.is_none() {
        Termination::NonFinite
    } else {
        diagnose(model, lambda, &out)
    };
    // The work counted includes the evaluation that gave the outputs.
    let report = SolveReport {
        termination,
        iterations: out.iterations,
        residual_norm,
        residuals,
        pitch_residual_ncm: pitch,
        evaluations: ws.evaluations,
        work_nodes: ws.work_nodes,
    };
    Solution {
        closure: p.operation.closure,
        steering_ratio: p.operation.steering_ratio,
        traction_angle_rad: p.operation.traction_angle_rad,
        report,
        point,
    }
}

/// The termination of a failed solve, made specific where the last iterate
/// says why: Newton that ends next to the straight-running limit of K3,
/// `K(1−i_o) → 1−i_i` (R → ∞), found no steady left turn there.
fn diagnose(model: &Model, lambda: f64, out: &NewtonOutcome) -> Termination {
    let k = model.params.operation.steering_ratio;
    let stalled = matches!(
        out.termination,
        Termination::IterationLimit | Termination::StepTooSmall
    );
    if !stalled || k <= 1.0 || out.last.is_none() {
        return out.termination.clone();
    }
    let ua: [f64; N_UNKNOWNS] = std::array::from_fn(|i| out.u[i]);
    let d = model.decode(&ua, lambda);
    let a = k * (1.0 - d.outer_slip);
    let b = 1.0 - d.inner_slip;
    if a > 0.0 && (a - b).abs() < 0.01 * a {
        Termination::OutsideDomain(format!(
            "no steady left turn found: Newton ({}) ended next to the straight-running limit \
             K(1−i_o) = {a:.4} ≈ 1−i_i = {b:.4} (R → ∞)",
            out.termination
        ))
    } else {
        out.termination.clone()
    }
}

/// Outputs of a converged point (MODEL.md §10), `None` if any is non-finite.
pub fn operating_point(
    model: &Model,
    u: &Vector,
    lambda: f64,
    ws: &mut Workspace,
    profiles: bool,
) -> Option<OperatingPoint> {
    let ua: [f64; N_UNKNOWNS] = std::array::from_fn(|k| u[k]);
    let mut det = Detail {
        profiles_wanted: profiles,
        ..Detail::default()
    };
    model.residuals(&ua, lambda, ws, Some(&mut det)).ok()?;
    point_from_detail(model, &det)
}

/// The operating point of a converged evaluation's [`Detail`] (with the
/// per-node profiles if it has them), with its sanity warnings; `None` if
/// a reported number is not finite.
pub fn point_from_detail(model: &Model, det: &Detail) -> Option<OperatingPoint> {
    let profiles = det.profiles_wanted;
    let p = &model.params;
    let v = &p.vehicle;
    let d = v.contact_length_cm;
    let dec = det.decoded;
    let track = |f: &crate::model::track::TrackForces<f64>,
                 slip: f64,
                 front: f64,
                 rear: f64,
                 defl: &[f64],
                 prof: &crate::solution::Profile| TrackResult {
        slip,
        sinkage_front_cm: front,
        sinkage_rear_cm: rear,
        normal_force_n: f.normal_n,
        thrust_n: f.thrust_n,
        compaction_resistance_n: f.compaction_n,
        lateral_force_n: f.lateral_n,
        eccentricity: if f.normal_n > 0.0 {
            -f.first_moment_ncm / (d * f.normal_n)
        } else {
            0.0
        },
        span_deflection_cm: defl.to_vec(),
        profile: profiles.then(|| prof.clone()),
    };
    let outer = track(
        &det.outer,
        dec.outer_slip,
        det.outer_front_cm,
        det.outer_rear_cm,
        &det.deflection_outer_cm,
        &det.profile_outer,
    );
    let inner = track(
        &det.inner,
        dec.inner_slip,
        dec.front_inner_cm,
        dec.rear_inner_cm,
        &det.deflection_inner_cm,
        &det.profile_inner,
    );
    let k = p.operation.steering_ratio;
    let radius = if model.straight() {
        f64::INFINITY
    } else {
        kinematics::turning_radius_cm(k, v.track_gauge_cm, dec.outer_slip, dec.inner_slip)
    };
    let mut point = OperatingPoint {
        outer_slip: dec.outer_slip,
        inner_slip: dec.inner_slip,
        drawbar_pull_n: dec.drawbar_pull_n,
        turning_radius_cm: radius,
        pole_x_cm: dec.pole_x_cm,
        turning_moment_ncm: det.turning_moment_ncm,
        pitch_rad: det.pitch_rad,
        roll_rad: dec.roll_rad,
        yaw_rate_per_cm: det.omega_outer_per_cm,
        outer,
        inner,
        warnings: vec![],
    };
    let scalars = [
        point.outer_slip,
        point.inner_slip,
        point.drawbar_pull_n,
        point.pole_x_cm,
        point.turning_moment_ncm,
        point.pitch_rad,
        point.roll_rad,
        point.outer.normal_force_n,
        point.inner.normal_force_n,
        point.outer.thrust_n,
        point.inner.thrust_n,
    ];
    if !scalars.iter().all(|x| x.is_finite()) || (k > 1.0 && !radius.is_finite()) {
        return None;
    }
    point.warnings = sanity_warnings(model, &point);
    Some(point)
}

/// The physical-sanity check of MODEL.md §10: pole within the contact,
/// sinkage ≥ 0, roll and pitch of a few degrees, both tracks loaded. A
/// point that fails is reported with these messages, never hidden.
///
/// Choice: "a few degrees" is |roll| ≤ 3° and |pitch| ≤ 10°. On the model
/// bulldozer the physical branch rolls by less than 1.5° everywhere, while
/// the second root of the full closure at high K and low slip rolls by
/// 5–9° with the inner track 2–4 cm deeper than the outer; pitch on the
/// physical branch reaches 8° at 90 % slip (rear sinkage from slip).
pub fn sanity_warnings(model: &Model, pt: &OperatingPoint) -> Vec<String> {
    unphysical(model.params.vehicle.contact_length_cm, pt)
        .iter()
        .map(Unphysical::message)
        .collect()
}

/// What makes a converged point fail the physical-sanity check (MODEL.md
/// §10), one finding each: the words a legend, a hover and the numbers
/// panel show a student.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Unphysical {
    /// The turning pole `x_p` lies beyond the ends of the track contact.
    PoleOutside { pole_x_cm: f64, half_length_cm: f64 },
    /// One end of a track is above the soil surface (negative sinkage).
    AboveSoil {
        inner: bool,
        front: bool,
        height_cm: f64,
    },
    /// A track carries no load.
    NoLoad { inner: bool },
    /// Rolled beyond [`ROLL_LIMIT_DEG`].
    Rolled { roll_deg: f64 },
    /// Pitched beyond [`PITCH_LIMIT_DEG`].
    Pitched { pitch_deg: f64 },
}

fn track_name(inner: bool) -> &'static str {
    if inner { "inner" } else { "outer" }
}

impl Unphysical {
    /// A few words for a legend entry: what is wrong, without numbers.
    pub fn reason(&self) -> &'static str {
        match self {
            Unphysical::PoleOutside { .. } => "turning centre off the track",
            Unphysical::AboveSoil { .. } => "a track above the soil",
            Unphysical::NoLoad { .. } => "a track without load",
            Unphysical::Rolled { .. } => "rolled over",
            Unphysical::Pitched { .. } => "pitched over",
        }
    }

    /// The finding in plain words, with its numbers and units.
    pub fn message(&self) -> String {
        match *self {
            Unphysical::PoleOutside {
                pole_x_cm,
                half_length_cm,
            } => format!(
                "turning centre outside the track: the pole x_p = {pole_x_cm:.2} cm lies beyond the ends of the contact (±{half_length_cm:.2} cm)"
            ),
            Unphysical::AboveSoil {
                inner,
                front,
                height_cm,
            } => format!(
                "{} of the {} track {height_cm:.3} cm above the soil",
                if front { "front" } else { "rear" },
                track_name(inner)
            ),
            Unphysical::NoLoad { inner } => {
                format!("the {} track carries no load", track_name(inner))
            }
            Unphysical::Rolled { roll_deg } => format!(
                "rolled {roll_deg:.1}°, more than a steady turn allows (±{ROLL_LIMIT_DEG}°)"
            ),
            Unphysical::Pitched { pitch_deg } => format!(
                "pitched {pitch_deg:.1}°, more than a steady turn allows (±{PITCH_LIMIT_DEG}°)"
            ),
        }
    }
}

/// The sanity check's findings at `pt` for a contact length `D` (MODEL.md
/// §10: pole within the contact, sinkage ≥ 0, both tracks loaded, |roll|
/// and pitch of a few degrees); empty where the point is physical.
pub fn unphysical(contact_length_cm: f64, pt: &OperatingPoint) -> Vec<Unphysical> {
    let half = 0.5 * contact_length_cm;
    let mut w = vec![];
    if pt.pole_x_cm.abs() > half {
        w.push(Unphysical::PoleOutside {
            pole_x_cm: pt.pole_x_cm,
            half_length_cm: half,
        });
    }
    for (inner, t) in [(false, &pt.outer), (true, &pt.inner)] {
        for (front, s) in [(true, t.sinkage_front_cm), (false, t.sinkage_rear_cm)] {
            if s < 0.0 {
                w.push(Unphysical::AboveSoil {
                    inner,
                    front,
                    height_cm: -s,
                });
            }
        }
        if t.normal_force_n <= 0.0 {
            w.push(Unphysical::NoLoad { inner });
        }
    }
    if pt.roll_rad.abs() > ROLL_LIMIT_DEG.to_radians() {
        w.push(Unphysical::Rolled {
            roll_deg: pt.roll_rad.to_degrees(),
        });
    }
    if pt.pitch_rad.abs() > PITCH_LIMIT_DEG.to_radians() {
        w.push(Unphysical::Pitched {
            pitch_deg: pt.pitch_rad.to_degrees(),
        });
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The model bulldozer at K = 1.6, i_o = 0.2: its model, a workspace
    /// that has solved it, and the root.
    fn bulldozer_root() -> (Model, Workspace, Vector) {
        let p = crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params;
        let model = Model::new(&p);
        let mut ws = model.workspace();
        let out = solve_cold(&model, 0.2, &mut ws, &SolveOptions::default());
        assert!(out.converged());
        (model, ws, out.u)
    }

    /// `confirm` re-evaluates on the bracketed span roots exactly when the
    /// evaluation was made with warm roots and meets the test, and leaves
    /// warm roots off after it.
    #[test]
    fn confirm_re_evaluates_a_warm_converged_point_on_bracketed_roots() {
        let (model, mut ws, u) = bulldozer_root();
        // A point next to the root, so that its warm roots start close.
        let near = u * (1.0 + 1e-6);
        ws.warm_spans = true;
        let warm = linearise(&model, &near, 0.2, &mut ws).unwrap();
        let before = ws.evaluations;
        let kept = confirm(&model, &near, 0.2, &mut ws, warm.clone(), |_| false).unwrap();
        assert_eq!(ws.evaluations, before, "not done: no evaluation");
        assert!(ws.warm_spans);
        assert_eq!(kept.f, warm.f);
        let confirmed = confirm(&model, &near, 0.2, &mut ws, warm.clone(), |_| true).unwrap();
        assert_eq!(
            ws.evaluations,
            before + 1,
            "done on warm roots: one evaluation"
        );
        assert!(!ws.warm_spans, "bracketed from here on");
        let exact = linearise(&model, &near, 0.2, &mut model.workspace()).unwrap();
        // The same to the node solves' tolerance (their first guesses differ).
        let d = (confirmed.f - exact.f).amax();
        assert!(d < 1e-14, "the bracketed evaluation: {d:e}");
        let again = confirm(&model, &near, 0.2, &mut ws, confirmed.clone(), |_| true).unwrap();
        assert_eq!(ws.evaluations, before + 1, "already bracketed: none");
        assert_eq!(again.f, confirmed.f);
    }

    /// A Newton run whose iterate is within `CONFIRM_AHEAD` makes its next
    /// evaluation on bracketed roots, and that one confirms the point: from
    /// next to a root, two evaluations (the start on warm roots, the step's
    /// on bracketed ones), not three.
    #[test]
    fn a_step_from_near_the_root_is_its_own_confirmation() {
        let (model, mut ws, u) = bulldozer_root();
        let near = u * (1.0 + 1e-8);
        let before = ws.evaluations;
        let run = newton(&model, near, 0.2, &mut ws, &SolveOptions::default());
        assert!(run.converged());
        assert_eq!(ws.evaluations - before, 2);
        assert!(
            !run.last.unwrap().warm_roots,
            "the point stands on bracketed roots"
        );
        let (f, _) = residuals(&model, &near, 0.2, &mut model.workspace()).unwrap();
        let start_norm = f.amax();
        assert!(
            start_norm > 1e-10 && start_norm < CONFIRM_AHEAD,
            "{start_norm:e}"
        );
        assert!(!ws.warm_spans, "warm roots end with the run");
    }

    /// The sanity check's findings are in plain words with units: a point
    /// of the model bulldozer moved off the physical branch by hand.
    #[test]
    fn unphysical_points_say_what_is_wrong() {
        let p = crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params;
        let model = Model::new(&p);
        let sol = crate::solve(&p);
        let mut pt = sol.point.unwrap();
        assert!(unphysical(p.vehicle.contact_length_cm, &pt).is_empty());
        pt.pole_x_cm = -31.0;
        pt.outer.sinkage_front_cm = -0.31;
        pt.inner.normal_force_n = 0.0;
        pt.pitch_rad = 12f64.to_radians();
        let w = sanity_warnings(&model, &pt);
        assert_eq!(
            w,
            [
                "turning centre outside the track: the pole x_p = -31.00 cm lies beyond the ends of the contact (±16.50 cm)",
                "front of the outer track 0.310 cm above the soil",
                "the inner track carries no load",
                "pitched 12.0°, more than a steady turn allows (±10°)",
            ]
        );
        let reasons: Vec<&str> = unphysical(p.vehicle.contact_length_cm, &pt)
            .iter()
            .map(Unphysical::reason)
            .collect();
        assert_eq!(reasons[1], "a track above the soil");
    }
}
