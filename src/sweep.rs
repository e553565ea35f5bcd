//! Sweeps over outer slip or drawbar pull for several steering ratios, by
//! pseudo-arclength continuation (Keller) in the swept quantity λ
//! (MODEL.md §10).
//!
//! A [`Tracer`] follows one curve (one K) and yields one [`SweepPoint`] per
//! call of [`Tracer::next_point`], so a GUI can spread a sweep over frames.
//! Points are emitted at the requested grid values of λ, in the order the
//! curve passes them: where the curve folds (λ turns back), the grid values
//! it passes again are emitted again, so a fold shows as a fold. Between
//! grid values the tracer steps along the curve: as a natural-parameter
//! step (predictor along the tangent, corrector at fixed λ) while the curve
//! advances in λ, and as a pseudo-arclength step (corrector on the plane
//! normal to the tangent) where it turns. Grid values that no traced branch
//! reaches are emitted as failed points, never as numbers.

use crate::model::{Given, LAMBDA, Model, N_UNKNOWNS, Workspace};
use crate::params::{Mode, Params};
use crate::solution::{Solution, Termination};
use crate::solver::{self, Linearised, NewtonOutcome, SolveOptions, Vector};
use nalgebra::{SMatrix, SVector};

/// The swept (given) quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepVariable {
    /// Sweep `i_o`; `T4` is solved at each point.
    OuterSlip,
    /// Sweep `T4` (N); `i_o` is solved at each point.
    DrawbarPull,
}

impl SweepVariable {
    pub fn mode(self, value: f64) -> Mode {
        match self {
            SweepVariable::OuterSlip => Mode::OuterSlip(value),
            SweepVariable::DrawbarPull => Mode::DrawbarPull(value),
        }
    }
}

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub variable: SweepVariable,
    /// Grid of the swept quantity (sorted ascending by the tracer).
    pub values: Vec<f64>,
    /// One curve per steering ratio.
    pub steering_ratios: Vec<f64>,
}

/// One point of a curve, in the order the continuation traced it.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// The value of the swept quantity at this point.
    pub given: f64,
    pub solution: Solution,
    /// Which traced path the point lies on: 0 for the path through the
    /// starting point, one more after each restart past a gap or past the
    /// end of the grid. Consecutive converged points of the same path are
    /// neighbours on the curve (a plot joins them); a change of path is a
    /// jump (a plot breaks the line there).
    pub path: u32,
}

/// One curve (one steering ratio).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepCurve {
    pub steering_ratio: f64,
    pub points: Vec<SweepPoint>,
}

/// Run a whole sweep (all steering ratios), one [`Tracer`] per K.
pub fn sweep(base: &Params, spec: &SweepSpec) -> Vec<SweepCurve> {
    spec.steering_ratios
        .iter()
        .map(|&k| {
            let mut tr = Tracer::new(base, k, spec.variable, &spec.values);
            let mut points = vec![];
            while let Some(p) = tr.next_point() {
                points.push(p);
            }
            SweepCurve {
                steering_ratio: k,
                points,
            }
        })
        .collect()
}

/// The paper's outer-slip range as a grid: 0.02, 0.04, …, 0.90 (45 values).
pub fn slip_grid() -> Vec<f64> {
    (1..=45).map(|k| k as f64 * 0.02).collect()
}

/// A fixed workload for comparing environments (native vs browser): the
/// model bulldozer's K = 1.6 curve over [`slip_grid`] (45 points).
/// Returns the number of points (so the work cannot be optimised away).
pub fn reference_curve_points() -> usize {
    let base = crate::preset::load_builtin(crate::preset::DEFAULT_PRESET)
        .expect("the default preset is valid")
        .params;
    let mut tracer = Tracer::new(&base, 1.6, SweepVariable::OuterSlip, &slip_grid());
    let mut n = 0;
    while tracer.next_point().is_some() {
        n += 1;
    }
    n
}

type Vec7 = SVector<f64, 7>;
type Mat7 = SMatrix<f64, 7, 7>;

/// Outcome of one continuation step.
enum Step {
    Moved(Vec<SweepPoint>, Box<(OnCurve, Vec7)>),
    Exit,
    Lost,
}

/// A point on the curve with its linearisation.
#[derive(Debug, Clone)]
struct OnCurve {
    u: Vector,
    lambda: f64,
    lin: Linearised,
}

/// Follows one solution curve `F(u, λ) = 0` over a grid of λ values.
pub struct Tracer {
    model: Model,
    ws: Workspace,
    opts: SolveOptions,
    /// Sorted grid of λ.
    grid: Vec<f64>,
    /// Scale of each of (u, λ) for the arclength norm.
    scale: Vec7,
    /// Emitted points waiting to be returned.
    queue: std::collections::VecDeque<SweepPoint>,
    state: Option<(OnCurve, Vec7)>,
    /// Where to start tracing (the base operating point's value, if it
    /// belongs to this curve).
    anchor: Option<f64>,
    /// Highest λ emitted so far (restarts begin above it).
    highest: f64,
    started: bool,
    /// Arclength step (scaled units).
    h: f64,
    /// Consecutive arclength steps shorter than 0.02 (scaled).
    tiny_steps: usize,
    steps: usize,
    /// Current traced path ([`SweepPoint::path`]).
    path: u32,
    /// Unknowns of a nearby converged point to start from.
    hint: Option<Vector>,
    /// Start search in progress.
    init: Option<InitSearch>,
    /// Downward trace in progress.
    down: Option<Box<DownTrace>>,
    /// Restart in progress: the next grid index to try.
    restart: Option<usize>,
    done: bool,
    /// Evaluations and node solves of the workspace when the last point
    /// was made (a point reports the work since).
    reported: (u64, u64),
}

/// What [`Tracer::poll`] returns.
#[derive(Debug)]
pub enum Poll {
    /// The next point (boxed: a point is large, the other variants empty).
    Ready(Box<SweepPoint>),
    /// A step was taken; no point is ready yet.
    Pending,
    /// The curve is finished.
    Done,
}

/// State of the search for a starting point.
struct InitSearch {
    /// Grid indices to try, nearest the anchor first.
    order: Vec<usize>,
    next: usize,
    hint_tried: bool,
    fallback: Option<(usize, NewtonOutcome)>,
}

/// State of the downward trace from the starting point.
struct DownTrace {
    first: SweepPoint,
    /// The start and its upward tangent (where the upward trace begins).
    start: (OnCurve, Vec7),
    state: (OnCurve, Vec7),
    points: Vec<SweepPoint>,
    lowest: f64,
    /// Once the trace ends: the grid values below the lowest reached, still
    /// to be tried (nearest first, popped from the end), and the guess
    /// for the next (the last converged point).
    below: Option<(Vec<f64>, Vector)>,
}

const MAX_STEPS: usize = 2000;

/// Solver options of a restart past a gap.
const RESTART: SolveOptions = SolveOptions {
    profiles: false,
    tolerance: 1e-10,
    max_iterations: 20,
    continuation: false,
};

impl Tracer {
    /// A tracer for steering ratio `k` over `values` of `variable`, other
    /// parameters from `base`.
    pub fn new(base: &Params, k: f64, variable: SweepVariable, values: &[f64]) -> Tracer {
        let mut grid: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        grid.sort_by(f64::total_cmp);
        grid.dedup();
        // The base operating point anchors the start of its own curve, so the
        // curve of the current K passes through the current solve.
        let anchor = match (variable, base.operation.mode) {
            (SweepVariable::OuterSlip, Mode::OuterSlip(v))
            | (SweepVariable::DrawbarPull, Mode::DrawbarPull(v))
                if k == base.operation.steering_ratio =>
            {
                Some(v)
            }
            _ => None,
        };
        let mut p = base.clone();
        p.operation.steering_ratio = k;
        p.operation.mode = variable.mode(grid.first().copied().unwrap_or(0.0));
        let model = Model::new(&p);
        let d = p.vehicle.contact_length_cm;
        let span = match (grid.first(), grid.last()) {
            (Some(a), Some(b)) if b > a => b - a,
            _ => 1.0,
        };
        let scale =
            Vec7::from_column_slice(&[d / 20.0, d / 20.0, 0.01, 0.1, 0.1, d / 20.0, span / 10.0]);
        let mut ws = model.workspace();
        // A safety net, not a target: 4 solves' work plus one per 5 values.
        ws.budget = (4 + grid.len() as u64 / 5) * model.solve_budget();
        Tracer {
            model,
            ws,
            opts: SolveOptions {
                max_iterations: 25,
                ..SolveOptions::default()
            },
            grid,
            scale,
            queue: Default::default(),
            state: None,
            anchor,
            highest: f64::NEG_INFINITY,
            started: false,
            h: 0.5,
            tiny_steps: 0,
            steps: 0,
            path: 0,
            hint: None,
            init: None,
            down: None,
            restart: None,
            done: false,
            reported: (0, 0),
        }
    }

    /// Limit the work of this curve to `nodes` node solves of the march
    /// (default: [`Model::solve_budget`] × (4 + values/5)); values the curve has
    /// not reached when it is spent are reported failed with
    /// [`Termination::WorkBudget`].
    pub fn with_budget(mut self, nodes: u64) -> Tracer {
        self.ws.budget = nodes;
        self
    }

    /// The curve's workspace: its evaluations and work so far.
    pub fn workspace(&self) -> &Workspace {
        &self.ws
    }

    /// The steering ratio of this curve.
    pub fn steering_ratio(&self) -> f64 {
        self.model.params.operation.steering_ratio
    }

    fn solution_at(&mut self, lambda: f64, out: NewtonOutcome) -> SweepPoint {
        let mut solution = solver::finish(&self.model, lambda, out, &mut self.ws, &self.opts);
        // A point's work is what the curve spent since its previous point,
        // so the points of a curve add up to the curve's work.
        let (evaluations, nodes) = self.reported;
        self.reported = (self.ws.evaluations, self.ws.work_nodes);
        solution.report.evaluations = self.ws.evaluations - evaluations;
        solution.report.work_nodes = self.ws.work_nodes - nodes;
        SweepPoint {
            given: lambda,
            solution,
            path: self.path,
        }
    }

    /// A value the curve did not reach: a point with the reason and no numbers.
    fn failed(&mut self, lambda: f64, why: Termination) -> SweepPoint {
        let out = NewtonOutcome {
            u: Vector::zeros(),
            termination: why,
            iterations: 0,
            last: None,
        };
        self.solution_at(lambda, out)
    }

    /// Unit tangent of the curve at `pt` (scaled space), oriented along
    /// `prev` (or toward increasing λ).
    fn tangent(&self, pt: &OnCurve, prev: Option<&Vec7>) -> Option<Vec7> {
        let mut a = Mat7::zeros();
        for r in 0..N_UNKNOWNS {
            for c in 0..N_UNKNOWNS {
                a[(r, c)] = pt.lin.jac[(r, c)] * self.scale[c];
            }
            a[(r, LAMBDA)] = pt.lin.dlambda[r] * self.scale[LAMBDA];
        }
        let last_row = match prev {
            Some(t) => *t,
            None => {
                let mut e = Vec7::zeros();
                e[LAMBDA] = 1.0;
                e
            }
        };
        for c in 0..7 {
            a[(6, c)] = last_row[c];
        }
        let mut rhs = Vec7::zeros();
        rhs[6] = 1.0;
        let t = a.lu().solve(&rhs)?;
        let n = t.norm();
        if !n.is_finite() || n == 0.0 {
            return None;
        }
        Some(t / n)
    }

    fn unscale(&self, y: &Vec7) -> (Vector, f64) {
        let u = Vector::from_fn(|k, _| y[k] * self.scale[k]);
        (u, y[LAMBDA] * self.scale[LAMBDA])
    }

    fn scaled(&self, u: &Vector, lambda: f64) -> Vec7 {
        let mut y = Vec7::zeros();
        for k in 0..N_UNKNOWNS {
            y[k] = u[k] / self.scale[k];
        }
        y[LAMBDA] = lambda / self.scale[LAMBDA];
        y
    }

    /// Whether unknowns are within the region where a curve is followed:
    /// |x_p| ≤ 2D, sinkages within [−D/2, D], |roll| ≤ 0.5 rad, |T4| ≤ 10 W
    /// (or |w_o| ≤ 1.2), |w_i| ≤ 1.2.
    fn in_bounds(&self, u: &Vector) -> bool {
        let d = self.model.params.vehicle.contact_length_cm;
        let c = self.model.params.vehicle.track_gauge_cm;
        let so = u[2].sin() * c;
        let sink_ok = [u[0], u[1], u[0] + so, u[1] + so]
            .iter()
            .all(|s| *s >= -0.5 * d && *s <= d);
        let q_lim = match self.model.given {
            Given::OuterSlip => 10.0,
            Given::DrawbarPull => 1.2,
        };
        sink_ok
            && u[5].abs() <= 2.0 * d
            && u[2].abs() <= 0.5
            && u[3].abs() <= q_lim
            && u[4].abs() <= 1.2
    }

    /// Newton on the augmented system `F(u, λ) = 0`, `t·(y − y_pred) = 0`.
    fn arclength_corrector(&mut self, y_pred: Vec7, t: &Vec7) -> Option<OnCurve> {
        let mut y = y_pred;
        for _ in 0..12 {
            if self.ws.exhausted() {
                return None;
            }
            let (u, lambda) = self.unscale(&y);
            let lin = solver::linearise(&self.model, &u, lambda, &mut self.ws).ok()?;
            let g = t.dot(&(y - y_pred));
            if lin.f.amax() <= self.opts.tolerance && g.abs() <= 1e-10 {
                return Some(OnCurve { u, lambda, lin });
            }
            let mut a = Mat7::zeros();
            let mut rhs = Vec7::zeros();
            for r in 0..N_UNKNOWNS {
                for c in 0..N_UNKNOWNS {
                    a[(r, c)] = lin.jac[(r, c)] * self.scale[c];
                }
                a[(r, LAMBDA)] = lin.dlambda[r] * self.scale[LAMBDA];
                rhs[r] = -lin.f[r];
            }
            for c in 0..7 {
                a[(6, c)] = t[c];
            }
            rhs[6] = -g;
            let dy = a.lu().solve(&rhs)?;
            if !dy.iter().all(|v| v.is_finite()) || dy.norm() > 2.0 * self.h.max(0.05) {
                return None;
            }
            y += dy;
        }
        None
    }

    /// A restart without the K homotopy of [`solver::solve_cold`]: Newton
    /// from the static initial guess only (restarts past a gap are many;
    /// the full cold start is kept for the first point of a curve).
    fn quick_cold(&mut self, lambda: f64) -> NewtonOutcome {
        let guess = solver::initial_guess(&self.model, lambda);
        solver::newton(&self.model, guess, lambda, &mut self.ws, &RESTART)
    }

    /// Newton from the last good point of the curve, as a restart (smaller
    /// iteration budget: restarts are tried at every value of a gap).
    fn restart_from(&mut self, guess: Vector, lambda: f64) -> NewtonOutcome {
        solver::newton(&self.model, guess, lambda, &mut self.ws, &RESTART)
    }

    /// A restart at `lambda`: Newton from `guess` (the last good point),
    /// then, if that fails, from the static guess.
    fn restart_at(&mut self, guess: Vector, lambda: f64) -> NewtonOutcome {
        let o = self.restart_from(guess, lambda);
        if o.converged() {
            o
        } else {
            self.quick_cold(lambda)
        }
    }

    /// Natural-parameter Newton at fixed λ from a guess.
    fn natural(&mut self, guess: Vector, lambda: f64) -> NewtonOutcome {
        solver::newton(&self.model, guess, lambda, &mut self.ws, &self.opts)
    }

    fn on_curve(out: &NewtonOutcome, lambda: f64) -> Option<OnCurve> {
        if out.converged() {
            Some(OnCurve {
                u: out.u,
                lambda,
                lin: out.last.clone()?,
            })
        } else {
            None
        }
    }

    /// Queue a point and remember the highest λ reached.
    fn emit(&mut self, point: SweepPoint) {
        self.highest = self.highest.max(point.given);
        self.queue.push_back(point);
    }

    /// Start (or restart after a gap) a new path at the next grid value
    /// above the highest λ reached: the values are then tried one per
    /// [`Tracer::advance`] ([`Tracer::restart_step`]) until one converges.
    fn begin_restart(&mut self) {
        self.path += 1;
        let idx = if self.highest.is_finite() {
            let eps = 1e-12 * (1.0 + self.highest.abs());
            self.grid
                .iter()
                .position(|&g| g > self.highest + eps)
                .unwrap_or(self.grid.len())
        } else {
            0
        };
        self.restart = Some(idx);
    }

    /// Try grid value `idx` of a restart (Newton from the last good point,
    /// then from the static guess; a cold solve if there is none yet) and
    /// emit it; tracing goes on from it if it converged, else the next
    /// value is tried at the next advance. Past the grid, the curve is done.
    fn restart_step(&mut self, idx: usize) {
        if idx >= self.grid.len() {
            self.done = true;
            self.state = None;
            return;
        }
        let lambda = self.grid[idx];
        let out = match &self.state {
            // After a gap, first try from the last good point.
            Some((pt, _)) => {
                let guess = pt.u;
                self.restart_at(guess, lambda)
            }
            None => solver::solve_cold(&self.model, lambda, &mut self.ws, &self.opts),
        };
        let on = Self::on_curve(&out, lambda);
        let point = self.solution_at(lambda, out);
        self.emit(point);
        match on.and_then(|pt| self.tangent(&pt, None).map(|t| (pt, t))) {
            Some(next) => self.state = Some(next),
            None => self.restart = Some(idx + 1),
        }
    }

    /// Begin the search for a physically plausible starting point: grid
    /// values nearest the anchor (the base operating point), or the middle
    /// of the range, first (MODEL.md §10: "continuation from a good point").
    /// The search, the downward trace from the start and the upward trace
    /// then proceed one solver step per [`Tracer::advance`], so a caller
    /// that polls ([`Tracer::poll`]) is never blocked for long.
    fn begin(&mut self) {
        let n = self.grid.len();
        if n == 0 {
            self.done = true;
            return;
        }
        let mid = match self.anchor {
            Some(a) if a >= self.grid[0] && a <= self.grid[n - 1] => a,
            _ => 0.5 * (self.grid[0] + self.grid[n - 1]),
        };
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| {
            (self.grid[a] - mid)
                .abs()
                .total_cmp(&(self.grid[b] - mid).abs())
        });
        order.truncate(8);
        self.init = Some(InitSearch {
            order,
            next: 0,
            hint_tried: self.hint.is_none(),
            fallback: None,
        });
    }

    /// One trial of the start search: Newton from the hint (a converged
    /// point of nearby parameters) at the grid value nearest the anchor,
    /// then cold solves in order.
    fn init_step(&mut self, mut s: InitSearch) {
        let idx = s.order[0];
        if !s.hint_tried {
            s.hint_tried = true;
            let lambda = self.grid[idx];
            let guess = self.hint.take().expect("hint present");
            let out = self.natural(guess, lambda);
            if out.converged() && solver::plausible(&self.model, &out.u) {
                self.begin_down(idx, out);
            } else {
                self.init = Some(s);
            }
            return;
        }
        if s.next < s.order.len() {
            let idx = s.order[s.next];
            s.next += 1;
            let lambda = self.grid[idx];
            let out = solver::solve_cold(&self.model, lambda, &mut self.ws, &self.opts);
            if out.converged() && solver::plausible(&self.model, &out.u) {
                self.begin_down(idx, out);
                return;
            }
            if out.converged() && s.fallback.is_none() {
                s.fallback = Some((idx, out));
            }
            self.init = Some(s);
            return;
        }
        match s.fallback {
            Some((idx, out)) => self.begin_down(idx, out),
            None => {
                // Nothing converged near the middle: try every value in order.
                self.highest = f64::NEG_INFINITY;
                self.begin_restart();
            }
        }
    }

    /// Set up the downward trace from the chosen start.
    fn begin_down(&mut self, idx: usize, out: NewtonOutcome) {
        let lambda = self.grid[idx];
        let Some(pt0) = Self::on_curve(&out, lambda) else {
            self.done = true;
            return;
        };
        let mut down_dir = Vec7::zeros();
        down_dir[LAMBDA] = -1.0;
        let (Some(t_down), Some(t_up)) = (
            self.tangent(&pt0, Some(&down_dir)),
            self.tangent(&pt0, None),
        ) else {
            self.done = true;
            return;
        };
        let first = self.solution_at(lambda, out);
        self.down = Some(Box::new(DownTrace {
            first,
            start: (pt0.clone(), t_up),
            state: (pt0, t_down),
            points: vec![],
            lowest: lambda,
            below: None,
        }));
    }

    /// One step of the downward trace, or, once it has ended, one of the
    /// values below the lowest reached, tried afresh; after the last, the
    /// downward part is queued reversed, so the emitted order is one traced
    /// path from low λ upward.
    fn down_step(&mut self, mut d: Box<DownTrace>) {
        match d.below.take() {
            None => self.down_trace_step(&mut d),
            Some((mut below, guess)) => match below.pop() {
                Some(g) => {
                    let o = self.restart_at(guess, g);
                    let guess = if o.converged() { o.u } else { guess };
                    let p = self.solution_at(g, o);
                    d.points.push(p);
                    d.below = Some((below, guess));
                }
                None => {
                    let DownTrace {
                        first,
                        start,
                        points,
                        ..
                    } = *d;
                    for p in points.into_iter().rev() {
                        self.queue.push_back(p);
                    }
                    self.emit(first);
                    self.state = Some(start);
                    return;
                }
            },
        }
        self.down = Some(d);
    }

    /// A continuation step of the downward trace; where it cannot go on,
    /// the values below the lowest reached are listed for [`Self::down_step`].
    fn down_trace_step(&mut self, d: &mut DownTrace) {
        self.steps += 1;
        if self.steps <= MAX_STEPS
            && let Step::Moved(points, next) = self.step(&d.state.0, &d.state.1)
        {
            for p in points {
                d.lowest = d.lowest.min(p.given);
                d.points.push(p);
            }
            d.state = *next;
            return;
        }
        let eps = 1e-12 * (1.0 + d.lowest.abs());
        let below: Vec<f64> = self
            .grid
            .iter()
            .copied()
            .filter(|&g| g < d.lowest - eps)
            .collect();
        d.below = Some((below, d.state.0.u));
    }

    /// The next grid value strictly beyond `lambda` in the direction of `dir`.
    fn next_grid(&self, lambda: f64, dir: f64) -> Option<f64> {
        let eps = 1e-12 * (1.0 + lambda.abs());
        if dir > 0.0 {
            self.grid.iter().copied().find(|&g| g > lambda + eps)
        } else {
            self.grid.iter().rev().copied().find(|&g| g < lambda - eps)
        }
    }

    /// One continuation step from `pt` along `t`: the grid points passed
    /// and the new state, or why not.
    fn step(&mut self, pt: &OnCurve, t: &Vec7) -> Step {
        if !self.in_bounds(&pt.u) {
            // The curve runs off to where the model means nothing (e.g. the
            // pole or the pull growing without bound at a fixed λ): give it up.
            return self
                .next_grid(pt.lambda, t[LAMBDA])
                .map_or(Step::Exit, |_| Step::Lost);
        }
        let dir = t[LAMBDA].signum();
        let eps = 1e-12 * (1.0 + pt.lambda.abs());
        let target = self.next_grid(pt.lambda, dir);
        let Some(target) = target else {
            return Step::Exit;
        };
        let y = self.scaled(&pt.u, pt.lambda);
        let dl_scaled = (target - pt.lambda) / self.scale[LAMBDA];
        if t[LAMBDA].abs() >= 0.2 && dl_scaled.abs() / t[LAMBDA].abs() <= 2.0 * self.h.max(0.25) {
            // Natural step to the grid value.
            let guess = self.unscale(&(y + t * (dl_scaled / t[LAMBDA]))).0;
            let out = self.natural(guess, target);
            if let Some(next) = Self::on_curve(&out, target) {
                // Accept only if it stays on this branch (tangents agree).
                if let Some(tn) = self.tangent(&next, Some(t)).filter(|tn| tn.dot(t) > 0.5) {
                    let point = self.solution_at(target, out);
                    self.h = (self.h * 1.3).min(2.0);
                    return Step::Moved(vec![point], Box::new((next, tn)));
                }
            }
        }
        // Pseudo-arclength step.
        // Step sizes: shorter ones first, and longer ones too, since the
        // residual is only piecewise smooth (lift-off, unloading, capped span
        // deflections; MODEL.md §10) and a step that fails just before a
        // kink may succeed when it lands beyond it.
        let h0 = self
            .h
            .min((dl_scaled.abs() / t[LAMBDA].abs().max(1e-3)).max(0.02));
        let mut sizes = vec![
            h0,
            0.5 * h0,
            (2.0 * h0).min(2.0),
            0.25 * h0,
            (4.0 * h0).min(2.0),
        ];
        let mut small = 0.125 * h0;
        while small >= 1e-3 {
            sizes.push(small);
            small *= 0.5;
        }
        for h in sizes {
            let next = self.arclength_corrector(y + t * h, t);
            if let Some((next, tn)) = next.and_then(|n| {
                self.tangent(&n, Some(t))
                    .filter(|tn| tn.dot(t) > 0.3)
                    .map(|tn| (n, tn))
            }) {
                // The grid values crossed between pt and next.
                let (a, b) = (pt.lambda, next.lambda);
                let crossed: Vec<f64> = if b > a {
                    self.grid
                        .iter()
                        .copied()
                        .filter(|&g| g > a + eps && g <= b + eps)
                        .collect()
                } else {
                    self.grid
                        .iter()
                        .rev()
                        .copied()
                        .filter(|&g| g < a - eps && g >= b - eps)
                        .collect()
                };
                let mut points = vec![];
                for g in crossed {
                    let s = (g - a) / (b - a);
                    let guess = pt.u + (next.u - pt.u) * s;
                    let out = self.natural(guess, g);
                    points.push(self.solution_at(g, out));
                }
                self.h = (h * 1.5).min(2.0);
                // A curve that only creeps on (many tiny steps in a row, at a
                // kink it cannot pass) is given up rather than crawled.
                self.tiny_steps = if h < 0.02 { self.tiny_steps + 1 } else { 0 };
                if self.tiny_steps > 6 {
                    self.tiny_steps = 0;
                    return Step::Lost;
                }
                return Step::Moved(points, Box::new((next, tn)));
            }
        }
        Step::Lost
    }

    /// Advance by one solver step (a start trial, a continuation step or
    /// a restart); it may or may not queue points.
    fn advance(&mut self) {
        if !self.started {
            self.started = true;
            self.begin();
            return;
        }
        if let Some(s) = self.init.take() {
            self.init_step(s);
            return;
        }
        if let Some(d) = self.down.take() {
            self.down_step(d);
            return;
        }
        if let Some(idx) = self.restart.take() {
            self.restart_step(idx);
            return;
        }
        let Some((pt, t)) = self.state.clone() else {
            self.begin_restart();
            return;
        };
        self.steps += 1;
        if self.steps > MAX_STEPS || self.ws.exhausted() {
            // Out of steps: the values not reached are reported, not dropped.
            let eps = 1e-12 * (1.0 + self.highest.abs());
            let rest: Vec<f64> = self
                .grid
                .iter()
                .copied()
                .filter(|&g| g > self.highest + eps)
                .collect();
            let why = if self.ws.exhausted() {
                Termination::WorkBudget {
                    evaluations: self.ws.evaluations,
                }
            } else {
                Termination::IterationLimit
            };
            for g in rest {
                let p = self.failed(g, why.clone());
                self.emit(p);
            }
            self.done = true;
            return;
        }
        match self.step(&pt, &t) {
            Step::Moved(points, next) => {
                for p in points {
                    self.emit(p);
                }
                self.state = Some(*next);
            }
            // The curve leaves the grid range; values above the highest one
            // reached (beyond a fold) are tried afresh.
            Step::Exit => self.begin_restart(),
            // The continuation could not reach the next value: restart there
            // (Newton from this last good point, then from the static guess),
            // so a value is reported failed only when those fail too, with
            // their reason (issue 8: values that a plain solve reaches were
            // reported "line search step too small" after 0 iterations).
            Step::Lost => self.begin_restart(),
        }
    }

    /// Advance by at most one solver step and return a point if one is
    /// ready: what a GUI calls until its frame budget is spent. The points
    /// and their order are those of [`Tracer::next_point`].
    pub fn poll(&mut self) -> Poll {
        if self.queue.is_empty() && !self.done {
            self.advance();
        }
        match self.queue.pop_front() {
            Some(p) => Poll::Ready(Box::new(p)),
            None if self.done => Poll::Done,
            None => Poll::Pending,
        }
    }

    /// Start the search for the first point from `pt`, a converged point of
    /// nearby parameters (the GUI's current operating point): Newton from
    /// it usually replaces the cold solves. The curve is the same.
    pub fn with_hint(mut self, pt: &crate::solution::OperatingPoint) -> Tracer {
        self.hint = Some(solver::unknowns_from(&self.model, pt));
        self
    }

    /// The next point of the curve, or `None` when the curve is finished.
    pub fn next_point(&mut self) -> Option<SweepPoint> {
        while self.queue.is_empty() && !self.done {
            self.advance();
        }
        self.queue.pop_front()
    }
}
