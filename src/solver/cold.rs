//! A cold start: the static guess, its fall-backs (doubled sinkages, the
//! paper closure from the full one, the homotopy in K), and the helper
//! workspaces they run on (MODEL.md §9, §10).

use super::*;
use crate::machine::{Machine, Step};
use crate::model::{Model, Workspace, kinematics, soil, w_from_slip};
use crate::params::{Closure, Mode};
use crate::solution::OperatingPoint;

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

/// Count the work of a [`sub_workspace`] against its parent: its
/// evaluations, node solves and solver runs.
pub fn charge(parent: &mut Workspace, sub: &Workspace) {
    charge_since(parent, sub, &mut (0, 0, 0));
}

/// Initial guess from the static sinkage (C4) and the kinematics at a
/// turning radius 1.3 × the zero-slip one (C1).
pub fn initial_guess(model: &Model, lambda: f64) -> Vector {
    let p = &model.params;
    let (v, soil, op) = (&p.vehicle, &p.soil, &p.operation);
    let d = v.contact_length_cm;
    let s0 = soil::uniform_static_sinkage_cm(soil, v.weight_n, v.track_width_cm, d);
    // λ is the given slip, or the speed with the slip held (`given_at`).
    let io = match op.mode {
        Mode::OuterSlip(_) => model.given_at(lambda),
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
    let mut cold = Solving::new(ColdSolve::new(lambda), model, ws, opts);
    crate::machine::run_to_end(&mut cold, |_| {})
}

/// A solver algorithm that advances one solver run per step on a model,
/// a workspace and options it is given (argmin's `Solver::next_iter` on
/// its problem and state): [`ColdSolve`], [`KHomotopy`]. A caller with a
/// context of its own (the tracer's curve) steps it there; [`Solving`]
/// makes it a [`Machine`].
pub trait Algorithm {
    /// The outcome.
    type Output;
    /// One solver run at most; `Some` with the outcome once it has ended.
    fn next_run(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        opts: &SolveOptions,
    ) -> Option<Self::Output>;
}

/// An [`Algorithm`] as a [`Machine`] on a model, workspace and options it
/// borrows: the workspace counts its runs ([`Workspace::solves`]).
pub struct Solving<'a, A: Algorithm> {
    alg: A,
    model: &'a Model,
    ws: &'a mut Workspace,
    opts: &'a SolveOptions,
}

impl<'a, A: Algorithm> Solving<'a, A> {
    pub fn new(alg: A, model: &'a Model, ws: &'a mut Workspace, opts: &'a SolveOptions) -> Self {
        Solving {
            alg,
            model,
            ws,
            opts,
        }
    }
}

impl<A: Algorithm> Machine for Solving<'_, A> {
    type Item = std::convert::Infallible;
    type Output = A::Output;

    fn step(&mut self) -> Step<Self::Item, A::Output> {
        match self.alg.next_run(self.model, self.ws, self.opts) {
            Some(o) => Step::Done(o),
            None => Step::Pending,
        }
    }

    fn runs(&self) -> u64 {
        self.ws.solves
    }
}

impl Algorithm for ColdSolve {
    type Output = NewtonOutcome;
    fn next_run(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        opts: &SolveOptions,
    ) -> Option<NewtonOutcome> {
        self.step(model, ws, opts)
    }
}

impl Algorithm for KHomotopy {
    /// The outcome at the model's K, or `None` if the homotopy failed on
    /// the way.
    type Output = Option<NewtonOutcome>;
    fn next_run(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        opts: &SolveOptions,
    ) -> Option<Option<NewtonOutcome>> {
        self.step(model, ws, opts)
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
///    the full-closure solution of the same point (that cold solve stepped
///    one run at a time on its own workspace, then one run); otherwise the
///    homotopy in K from straight running ([`KHomotopy`], one Newton run a
///    step); at a speed (MODEL.md §8a), first the ramp in speed
///    ([`SpeedRamp`]): steps 1 and 2 of the same point at rest, then
///    Newton in steps of speed up to it (at speed the static guess lies
///    farther from the root: the tractor's i_o = 0.15 converges from it at
///    rest and up to 30 cm/s, not from 40 cm/s on).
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
    /// Step 3 of the paper closure: the cold solve of the same point under
    /// the full closure, stepped one run at a time on its own workspace.
    PaperStart(Box<PaperStart>),
    /// Then Newton under the paper closure from its solution.
    PaperFinal(Vector),
    /// Step 3 at a speed: the ramp in speed from rest.
    Speed(Box<SpeedRamp>),
    /// Then Newton at the caller's λ from the ramp's point.
    SpeedFinal(Vector),
    Homotopy(Box<KHomotopy>),
}

/// Speed steps of the ramp ([`SpeedRamp`]), equal in `V²` (the
/// centrifugal force's measure).
const SPEED_STEPS: usize = 4;

/// The ramp in speed of a cold solve at `V_to > 0` (step 3 of
/// [`ColdSolve`]): the first two starts of the cold solve of the same
/// point at rest (its own model and workspace, stepped one run at a time
/// and charged to the caller's), then one Newton run at each of
/// [`SPEED_STEPS`] speeds up to `V_to`, on the model with λ the speed; the
/// caller's final run is at its own λ.
pub struct SpeedRamp {
    rest: Model,
    ramp: Model,
    ws: Workspace,
    cold: ColdSolve,
    charged: (u64, u64, u64),
    speed_cm_s: f64,
    /// The ramp's last point and its step (0 while the rest solve runs).
    at: Option<(Vector, usize)>,
}

impl SpeedRamp {
    fn new(model: &Model, lambda: f64, parent: &Workspace) -> SpeedRamp {
        let p = model.params_at(lambda);
        let mut still = p.clone();
        still.operation.outer_track_speed_cm_s = 0.0;
        let rest = Model::new(&still);
        let (_, given) = crate::model::Given::of(p.operation.mode);
        SpeedRamp {
            ws: sub_workspace(&rest, parent),
            rest,
            ramp: Model::over_speed(&p),
            // Without the homotopy in K: the caller's own follows at speed
            // if the ramp fails (a nested one would spend its work twice).
            cold: ColdSolve::new(given).without_homotopy(),
            charged: (0, 0, 0),
            speed_cm_s: p.operation.outer_track_speed_cm_s,
            at: None,
        }
    }

    /// One run: `Some(Some(u))` with the unknowns at full speed, `Some(None)`
    /// where the ramp failed.
    fn step(&mut self, parent: &mut Workspace, opts: &SolveOptions) -> Option<Option<Vector>> {
        let out = match self.at.take() {
            None => {
                let out = self.cold.step(&self.rest, &mut self.ws, opts);
                charge_since(parent, &self.ws, &mut self.charged);
                let out = out?;
                (out.converged() && plausible(&self.rest, &out.u)).then_some((out.u, 0))
            }
            Some((u, k)) => {
                let v = self.speed_cm_s * ((k + 1) as f64 / SPEED_STEPS as f64).sqrt();
                let out = newton(&self.ramp, u, v, &mut self.ws, opts);
                charge_since(parent, &self.ws, &mut self.charged);
                out.converged().then_some((out.u, k + 1))
            }
        };
        match out {
            None => Some(None),
            Some((u, k)) if k == SPEED_STEPS => Some(Some(u)),
            Some(next) => {
                self.at = Some(next);
                None
            }
        }
    }
}

/// The full-closure cold solve that starts the paper closure's (step 3 of
/// [`ColdSolve`]), with its model and workspace; its work is charged to the
/// caller's after every step.
struct PaperStart {
    full: Model,
    ws: Workspace,
    cold: ColdSolve,
    /// Work of `ws` already charged (evaluations, node solves, runs).
    charged: (u64, u64, u64),
}

impl PaperStart {
    fn new(model: &Model, lambda: f64, parent: &Workspace) -> PaperStart {
        let mut p = model.params.clone();
        p.operation.closure = Closure::Full;
        // λ keeps its meaning (the given quantity or the speed).
        let full = model.with_params(&p);
        let ws = sub_workspace(&full, parent);
        PaperStart {
            full,
            ws,
            cold: ColdSolve::new(lambda),
            charged: (0, 0, 0),
        }
    }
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

    /// The same cold solve without the homotopy in K (steps 1 and 2, the
    /// paper closure's start, and at a speed the ramp in speed): for a
    /// caller that has seen the homotopy fail at neighbouring values of the
    /// same curve. The ramp stays: a curve's cold starts at speed need it
    /// (the tractor at K 1.3 and 250 cm/s, whose first cold start fails,
    /// starts its curve over i_o 0.09–0.21 by the ramp of a later one).
    /// Without a homotopy nor a ramp's rest solve to fall back on, a gap
    /// costs 2 runs at rest and at most 2 + 2 + 4 + 1 at speed.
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
                    ColdStage::PaperStart(Box::new(PaperStart::new(model, lambda, ws)))
                } else if model.speed_at(lambda) != 0.0 {
                    ColdStage::Speed(Box::new(SpeedRamp::new(model, lambda, ws)))
                } else if !self.homotopy {
                    return Some(self.fallback.take().expect("a first run"));
                } else {
                    ColdStage::Homotopy(Box::new(KHomotopy::new(model, lambda, ws)))
                };
                None
            }
            ColdStage::PaperStart(start) => {
                let f = start.cold.step(&start.full, &mut start.ws, opts);
                charge_since(ws, &start.ws, &mut start.charged);
                match f {
                    None => None,
                    Some(f) if f.converged() => {
                        self.stage = ColdStage::PaperFinal(f.u);
                        None
                    }
                    Some(_) => Some(self.fallback.take().expect("a first run")),
                }
            }
            ColdStage::PaperFinal(u) => {
                let first = self.fallback.take().expect("a first run");
                let out = newton(model, *u, lambda, ws, opts);
                if out.converged() || !first.converged() {
                    return Some(out);
                }
                Some(first)
            }
            ColdStage::Speed(ramp) => match ramp.step(ws, opts)? {
                Some(u) => {
                    self.stage = ColdStage::SpeedFinal(u);
                    None
                }
                None => self.after_speed(model, lambda, ws),
            },
            ColdStage::SpeedFinal(u) => {
                let out = newton(model, *u, lambda, ws, opts);
                if sane(&out) {
                    return Some(out);
                }
                self.after_speed(model, lambda, ws)
            }
            ColdStage::Homotopy(h) => match h.step(model, ws, opts)? {
                Some(o) if o.converged() => Some(o),
                _ => Some(self.fallback.take().expect("a first run")),
            },
        }
    }
}

impl ColdSolve {
    /// After a ramp in speed that found nothing sane: the homotopy in K
    /// next where allowed (`None`: not done), else the fallback outcome.
    fn after_speed(&mut self, model: &Model, lambda: f64, ws: &Workspace) -> Option<NewtonOutcome> {
        if self.homotopy {
            self.stage = ColdStage::Homotopy(Box::new(KHomotopy::new(model, lambda, ws)));
            None
        } else {
            Some(self.fallback.take().expect("a first run"))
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
        // λ keeps its meaning (the given quantity or the speed).
        model.with_params(&p)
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
