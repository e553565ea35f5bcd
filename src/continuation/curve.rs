//! The curve's context: what every stage of a [`super::Tracer`] solves
//! with (the model, the curve's workspace with its work and first guesses,
//! the frame, the solver options, the coarse model, the step control) and
//! the solver runs the stages share: a natural Newton run (the corrector
//! at a fixed λ) and a Newton run from a neighbour on a workspace of its
//! own.

use super::SweepPoint;
use super::SweepVariable;
use super::step::{Frame, Frontier, OnCurve};
use super::stepper::StepControl;
use crate::model::{LAMBDA, Model, Workspace};
use crate::params::Params;
use crate::solver::{self, NewtonOutcome, SolveOptions, Vector};

/// Solver options of a restart past a gap.
pub(super) const RESTART: SolveOptions = SolveOptions {
    profiles: false,
    tolerance: 1e-10,
    max_iterations: 20,
    continuation: false,
    stall_window: STALL_WINDOW,
    min_step: solver::TRY_MIN_STEP,
    warm_spans: true,
};

/// Newton iterations of a try from a converged neighbour
/// ([`Curve::neighbour_newton`]): more than a restart's 20, as a warm
/// solve's. The model bulldozer's K = 1.6 at i_o = 0.02 at 3.2 cm/s (the
/// inner slip crosses 0 there, where slip sinkage has an infinite slope)
/// converges from i_o = 0.04 in 24 iterations, still cutting the residual
/// at 20; a try that stops making progress still ends at the stall window.
pub(super) const NEIGHBOUR_ITERATIONS: usize = 30;

/// A try of the curve (a step, a restart, a start) that has not cut its
/// residual by 1 % in this many Newton iterations is given up
/// ([`SolveOptions::stall_window`]); the next start or a smaller step
/// follows. The no-false-gap test checks with full-length runs that
/// nothing reachable is lost.
pub(super) const STALL_WINDOW: usize = 5;

/// Sections of the coarse grid on which a value is tried from the static
/// guess again when the try on the curve's grid found no plausible point
/// (its Newton converges from where the fine grid's does not: a point's
/// basin is not the same on both grids). Measured on 80 curves (four
/// presets, K = 1.3…5, four grids): 183 more sane points (2,325 → 2,508;
/// the M113's curves at K = 1.3…3.2 had stretches of 10–17 values missing
/// that a cold `solve` reaches), none lost, for 7 % more time; values
/// without a sane point where a cold `solve` finds one 198 → 94 (with the
/// chain of mends of `Phase::Mend`). Tried first instead of the fine
/// grid's try: 22 % faster, but lost K = 3.2's 0.02–0.06, which only the
/// fine grid's try reaches.
pub(super) const COARSE_SECTIONS: usize = 25;

/// The context of one curve: fixed after [`Curve::new`] but for the
/// workspace (its work and first guesses) and the step control.
pub(super) struct Curve {
    pub(super) model: Model,
    pub(super) ws: Workspace,
    /// The natural steps' and correctors' options.
    pub(super) opts: SolveOptions,
    pub(super) frame: Frame,
    /// The same model on [`COARSE_SECTIONS`] sections, where the curve's
    /// are more than twice as many (`Attempt::Coarse`). Its evaluations
    /// count as evaluations; `work_nodes` counts their true work.
    pub(super) coarse: Option<Model>,
    /// Started from a seed ([`super::Tracer::with_seed`]).
    pub(super) seeded: bool,
    /// The arclength step and its counters.
    pub(super) control: StepControl,
}

impl Curve {
    /// The context of the curve of steering ratio `k` over `values` of
    /// `variable`, other parameters from `base`, and the start's anchor:
    /// the base operating point's value, if it belongs to this curve.
    pub(super) fn new(
        base: &Params,
        k: f64,
        variable: SweepVariable,
        values: &[f64],
    ) -> (Curve, Option<f64>) {
        let mut grid: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        grid.sort_by(f64::total_cmp);
        grid.dedup();
        // The base operating point anchors the start of its own curve, so the
        // curve of the current K passes through the current solve.
        let anchor = variable
            .value_in(&base.operation)
            .filter(|_| k == base.operation.steering_ratio);
        let mut p = base.clone();
        p.operation.steering_ratio = k;
        variable.apply(&mut p.operation, grid.first().copied().unwrap_or(0.0));
        let model = match variable {
            SweepVariable::Speed => Model::over_speed(&p),
            SweepVariable::OuterSlip | SweepVariable::DrawbarPull => Model::new(&p),
        };
        let mut ws = model.workspace();
        // A safety net, not a target: 4 solves' work plus one per 5 values.
        ws.budget = (4 + grid.len() as u64 / 5) * model.solve_budget();
        let frame = Frame::new(&model, grid);
        let coarse = (p.operation.sections > 2 * COARSE_SECTIONS).then(|| {
            let mut c = p.clone();
            c.operation.sections = COARSE_SECTIONS;
            model.with_params(&c)
        });
        let curve = Curve {
            coarse,
            seeded: false,
            model,
            ws,
            opts: SolveOptions {
                max_iterations: 25,
                stall_window: STALL_WINDOW,
                ..SolveOptions::default()
            },
            frame,
            control: StepControl::new(),
        };
        (curve, anchor)
    }

    /// Natural-parameter Newton at fixed λ from a guess.
    pub(super) fn natural(&mut self, guess: Vector, lambda: f64) -> NewtonOutcome {
        solver::newton(&self.model, guess, lambda, &mut self.ws, &self.opts)
    }

    /// Whether a Newton outcome is a converged point that passes the quick
    /// physical-sanity test of its unknowns ([`solver::plausible`]).
    pub(super) fn sane_outcome(&self, out: &NewtonOutcome) -> bool {
        out.converged() && solver::plausible(&self.model, &out.u)
    }

    /// A point of the curve with its tangent oriented toward `target`.
    pub(super) fn frontier_toward(&self, at: OnCurve, target: f64) -> Option<Frontier> {
        let t = self.frame.tangent(&at, None)?;
        let t = if (target - at.lambda) * t[LAMBDA] < 0.0 {
            -t
        } else {
            t
        };
        Some((at, t))
    }

    /// Newton from a converged neighbour's unknowns on a workspace of its
    /// own (as a warm solve of that value would be), its work charged to
    /// the curve's: the curve's first guesses stay as they were.
    pub(super) fn neighbour_newton(&mut self, guess: Vector, lambda: f64) -> NewtonOutcome {
        self.neighbour_newton_to(guess, lambda, RESTART.min_step)
    }

    /// [`Curve::neighbour_newton`] with the line search's floor: a try
    /// from a sane neighbour with the curve's slope is a natural step's,
    /// down to 1e-6 of the step (with the restarts' 1e-3 the M113's K = 1.6
    /// stretch 0.66–0.70 on the 0.01 grid was lost at its steep end, test
    /// `a_branch_reached_by_a_restart_is_mended_below_it`).
    pub(super) fn neighbour_newton_to(
        &mut self,
        guess: Vector,
        lambda: f64,
        min_step: f64,
    ) -> NewtonOutcome {
        let mut ws = solver::sub_workspace(&self.model, &self.ws);
        let opts = SolveOptions {
            min_step,
            max_iterations: NEIGHBOUR_ITERATIONS,
            ..RESTART
        };
        let out = solver::newton(&self.model, guess, lambda, &mut ws, &opts);
        solver::charge_since(&mut self.ws, &ws, &mut (0, 0, 0));
        out
    }

    /// The unknowns of the converged sane point at grid value `g` among
    /// `points`, if any.
    pub(super) fn sane_at(&self, points: &[SweepPoint], g: Option<f64>) -> Option<Vector> {
        let g = g?;
        points
            .iter()
            .rev()
            .filter(|p| p.given == g)
            .find_map(|p| {
                p.solution
                    .converged_point()
                    .filter(|q| q.warnings.is_empty())
            })
            .map(|pt| solver::unknowns_from(&self.model, pt))
    }
}
