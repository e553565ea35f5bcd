//! [`Tracer`]: follows one curve (one K) over a grid of λ as a phase
//! machine (`Phase`) that does at most one solver run per [`Tracer::poll`]
//! — one Newton run (a natural step, a value crossed by an arclength step,
//! a restart, a start trial) or one arclength corrector run — so a GUI can
//! spread a curve over frames, and [`Tracer::next_point`] (the blocking
//! sweep) gives the same points in the same order.
//!
//! The curve starts at a sane point nearest the base operating point (for
//! the curve of the base K, so that curve passes through the current solve)
//! or else nearest the middle of the grid, traces down to the low end
//! (queued reversed), tries the values below where the downward trace
//! ended, and then traces up, restarting above the highest value reached
//! where the curve is lost or leaves the grid range. Last, each value still
//! without a sane point is tried once more (`Phase::Fill`), and a sane
//! point found there is added as a path of its own.
//!
//! No false gaps (issue 8): a value is reported failed only after Newton
//! from its converged sane grid neighbours failed too — tried when the
//! value is solved afresh, when a crossed value fails, and once more from
//! the neighbour solved after it (a chain of them after a restart) — and
//! from the static guess on the curve's grid and on a coarse one (inside a
//! gap, where no grid neighbour has a sane point yet, on the coarse one
//! only: the last search tries the curve's grid there if one of its
//! neighbours has a sane point by then; on 80 curves the same sane points for 30 % fewer node
//! solves), and, at an end of the grid, the K homotopy of a cold solve. These retries run
//! on workspaces of their own or restore the curve's first guesses, so the
//! curve's other points are computed exactly as without them.
//!
//! A seeded curve ([`Tracer::with_seed`], the app's way after a small
//! change of a number or of K) skips the start search and the trace: each
//! point of the curve before the change is solved again by Newton from its
//! unknowns (moved as its predecessor's moved), a value where that fails
//! is reached by a continuation step from a neighbour solved, and then the
//! last search runs as for a traced curve — from the sane neighbours the
//! seed gave (with the curve's slope), a value inside a gap from the
//! static guess on the coarse grid only, one at a grid end with a whole
//! cold solve. On 40 curves (four presets and K = 1.3…5 after k1 +2 %
//! and +5 %) it takes half the evaluations of tracing afresh (one curve
//! took more), lacks 4 sane points the fresh traces have (an island of
//! sane points between flagged stretches) and has 20 they lack. A grid
//! value without a point at the end is reported failed
//! (`report_unreached`).

use super::step::{self, Frame, Frontier, OnCurve, Plan, Vec7};
use super::{SweepPoint, SweepVariable};
use crate::model::{LAMBDA, Model, Workspace};
use crate::params::{Mode, Params};
use crate::solution::Termination;
use crate::solver::{self, NewtonOutcome, SolveOptions, Vector};
use std::collections::VecDeque;

/// Continuation steps allowed to one curve.
const MAX_STEPS: usize = 2000;

/// Accepted arclength steps in a row that cross no grid value, after which
/// the branch is given up ([`StepPoll::Lost`]).
const MAX_IDLE_STEPS: usize = 40;

/// Solver options of a restart past a gap.
const RESTART: SolveOptions = SolveOptions {
    profiles: false,
    tolerance: 1e-10,
    max_iterations: 20,
    continuation: false,
    stall_window: STALL_WINDOW,
    min_step: solver::TRY_MIN_STEP,
    warm_spans: true,
};

/// A try of the curve (a step, a restart, a start) that has not cut its
/// residual by 1 % in this many Newton iterations is given up
/// ([`SolveOptions::stall_window`]); the next start or a smaller step
/// follows. The no-false-gap test checks with full-length runs that
/// nothing reachable is lost.
const STALL_WINDOW: usize = 5;

/// Failed cold solves of a curve after which its cold solves leave out the
/// homotopy in K ([`solver::ColdSolve::without_homotopy`]). Measured on 80
/// curves (four presets, K = 1.3…5, four grids): cold solves where no curve
/// was found yet (the start search, restarts without a frontier) were 55 %
/// of the work, a failed cold solve's homotopy three quarters of its work,
/// and it reached no point there that the curve did not reach otherwise.
/// After the first failure: the same 2,325 sane points with 31 % less work
/// (after the second: 29 %; with none at all also the same points, but the
/// first cold solve of a curve keeps what a cold `solve` has).
const FULL_COLDS: u32 = 1;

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
const COARSE_SECTIONS: usize = 25;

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

/// Where the tracer is. Each variant holds what its next solver run needs.
enum Phase {
    /// Nothing done yet.
    Begin,
    /// Searching for a sane starting point.
    Start(Box<StartSearch>),
    /// Tracing down from the start, then trying the values below.
    Down(Box<DownTrace>),
    /// Tracing up from the frontier; a step in progress, if any.
    Up(Option<Box<Stepper>>),
    /// Solving grid value `idx` afresh (after a gap, past a fold, or when
    /// no start was found), then tracing on from it. `held`: the failed
    /// points of the values just before (ascending), emitted once this one
    /// is settled (and tried again from it first, if it converges:
    /// `Phase::Mend`).
    Restart {
        idx: usize,
        attempt: Option<Fresh>,
        held: Vec<SweepPoint>,
    },
    /// The failed restart values before `next` (a sane point, with its
    /// frontier) tried again, nearest first, each from the sane point
    /// found above it (`from`, with the curve's slope), until one fails; `mended` holds those
    /// tried (descending). Then all are emitted in grid order.
    Mend {
        held: Vec<SweepPoint>,
        mended: Vec<SweepPoint>,
        from: Anchor,
        next: Box<(SweepPoint, Frontier)>,
    },
    /// The curve traced: each grid value still without a sane point is
    /// tried once more for one (see [`Fill`]).
    Fill(Box<Fill>),
    /// A seeded curve ([`Tracer::with_seed`]): each point of the seed
    /// solved again, one per run; then [`Phase::Fill`].
    Seeded(Box<Seeded>),
    Done,
}

/// The points of a seed ([`Tracer::with_seed`]) still to solve again, in
/// the seed's order, where the last one went, and the continuation steps
/// toward the values where Newton from the seed failed.
struct Seeded {
    /// (value, unknowns, the seed's path), in the seed's traced order.
    /// (value, unknowns, the seed's path, whether the seed's point is
    /// sane), in the seed's traced order.
    points: VecDeque<SeedPoint>,
    /// The last point solved; `None` after a value that failed.
    last: Option<SeededLast>,
    /// Values Newton from the seed failed at, not reached since.
    failed: Vec<f64>,
    /// Continuation steps still to make toward a failed value.
    retries: Vec<Retry>,
    /// The step in progress, with what it is for.
    stepping: Option<(Retry, Box<Stepper>)>,
}

/// A point of a seed still to solve again.
struct SeedPoint {
    given: f64,
    u: Vector,
    /// The seed's path.
    path: u32,
    /// Whether the seed's point is sane.
    sane: bool,
    /// Whether its first guess may be moved as its predecessor's moved.
    shift: bool,
}

/// A seeded curve's continuation step toward a value Newton from the seed
/// failed at.
struct Retry {
    target: f64,
    /// The point stepped from, its tangent toward `target`.
    from: Box<Frontier>,
    path: u32,
    /// For a step forward along the seed's order: the seed path and the
    /// last shift, so the seed's next point goes on from the point reached.
    resume: Option<(u32, Vector)>,
}

/// The last point a seeded curve solved: the seed's path and its own, the
/// point on the curve, and how far its unknowns moved from the seed's.
struct SeededLast {
    seed_path: u32,
    path: u32,
    at: OnCurve,
    shift: Vector,
}

/// The last search of a curve, for the values it has no sane point at
/// (failed, or only a point of another, non-physical, branch: issue 8, a
/// sweep must not miss a sane point that a cold solve finds). Ascending,
/// each value is solved from the sane point the search found at the value
/// below it, else from the static guess (fine grid, then coarse) unless
/// the curve tried that already; a sane point found is emitted as a point
/// of its own path (so a value can have two points, as past a fold).
struct Fill {
    values: VecDeque<f64>,
    current: Option<Fresh>,
    /// The last sane point found: its value, unknowns and path.
    last: Option<(f64, Vector, u32)>,
    /// The values passed since without a sane point (ascending), tried
    /// again from a sane point found above them (`mending`).
    missed: Vec<f64>,
    /// A sane point found after missed values, held while they are tried
    /// from it, nearest first, each from the one found above it; the
    /// points found (descending) and the unknowns of the last.
    mending: Option<(SweepPoint, Vec<SweepPoint>, Anchor)>,
}

/// A sane point a missed neighbour is tried again from: its value, its
/// unknowns and the curve's slope `du/dλ` there (zero where singular), so
/// the first guess is first order in the step.
#[derive(Debug, Clone)]
struct Anchor {
    lambda: f64,
    u: Vector,
    slope: Vector,
}

impl Anchor {
    fn of(lambda: f64, out: &NewtonOutcome) -> Anchor {
        Anchor {
            lambda,
            u: out.u,
            slope: out.last.as_ref().map_or_else(Vector::zeros, curve_slope),
        }
    }
    /// A point without a slope: the guess is its unknowns wherever.
    fn flat(u: Vector) -> Anchor {
        Anchor {
            lambda: 0.0,
            u,
            slope: Vector::zeros(),
        }
    }
    fn guess(&self, at: f64) -> Vector {
        self.u + self.slope * (at - self.lambda)
    }
    /// The line search's floor of a try from here: a natural step's with a
    /// slope, a restart's without.
    fn min_step(&self) -> f64 {
        if self.slope.iter().any(|&x| x != 0.0) {
            solver::MIN_STEP
        } else {
            RESTART.min_step
        }
    }
}

/// The curve's slope `du/dλ = −F_u⁻¹ F_λ` at a linearisation (zero where
/// the Jacobian is singular).
fn curve_slope(lin: &solver::Linearised) -> Vector {
    lin.jac
        .lu()
        .solve(&(-lin.dlambda))
        .filter(|d| d.iter().all(|x| x.is_finite()))
        .unwrap_or_else(Vector::zeros)
}

/// The search for a physically plausible starting point: grid values
/// nearest the anchor (the base operating point), or the middle of the
/// range, first (MODEL.md §10: "continuation from a good point").
struct StartSearch {
    /// Grid indices to try, nearest the anchor first.
    order: Vec<usize>,
    next: usize,
    hint_tried: bool,
    /// A cold solve in progress: its grid index and state.
    cold: Option<(usize, Fresh)>,
    /// The first converged (but not plausible) start, used if no plausible
    /// one is found.
    fallback: Option<(usize, NewtonOutcome)>,
}

/// The downward trace from the start.
struct DownTrace {
    first: SweepPoint,
    /// The start and its upward tangent (where the upward trace begins).
    start: Frontier,
    state: Frontier,
    stepper: Option<Box<Stepper>>,
    points: Vec<SweepPoint>,
    lowest: f64,
    /// Once the trace ends: the values below the lowest reached.
    below: Option<Below>,
}

/// The grid values below the downward trace's end, tried afresh one run
/// per poll, nearest first.
struct Below {
    /// Values still to try, ascending (popped from the end).
    values: Vec<f64>,
    /// Guess for the next: the last converged point.
    guess: Vector,
    current: Option<Fresh>,
    /// A failed value above the last one solved (nearer the trace), to be
    /// tried again from it: its index in the trace's points and the point
    /// it is tried from.
    mend: Option<(usize, Anchor)>,
}

/// One grid value solved afresh, one solver run per poll.
struct Fresh {
    lambda: f64,
    stage: Attempt,
    /// The unknowns of a converged sane neighbour on the grid, tried after
    /// the last good point (issue 8: a value a warm solve from a converged
    /// neighbour reaches is not reported failed).
    neighbour: Option<Vector>,
    /// An end of the grid next to a sane neighbour: the cold solve's
    /// fall-backs (K homotopy) are its last try too, since no value beyond
    /// it can lead the curve there. (Tried at every value next to a sane
    /// neighbour, it cost the figure set 40 % more work and reached no more
    /// values: inside the range the neighbours reach what it reaches.)
    edge: bool,
    /// The curve's solver runs when the first stage began.
    runs_before: Option<u64>,
    /// The curve tried this value from the static guess already: after
    /// the last good point, no more tries.
    skip_static: bool,
    /// After the tries from the static guess, one from the deeper guess
    /// ([`Attempt::Deeper`]).
    deeper: bool,
}

impl Fresh {
    fn new(lambda: f64, stage: Attempt) -> Fresh {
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
    fn then(self, stage: Attempt) -> Fresh {
        Fresh { stage, ..self }
    }
}

enum Attempt {
    /// Newton from the last good point (restart options).
    FromLast(Vector),
    /// Newton from a converged neighbour (restart options), on a workspace
    /// of its own ([`Tracer::neighbour_newton`]).
    FromNeighbour(Vector),
    /// Newton from the static guess (restart options).
    Static,
    /// Where that found no plausible point (its outcome kept), Newton from
    /// the static guess on the coarse grid ([`Tracer::coarse`]).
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
struct ColdRun {
    cold: solver::ColdSolve,
    cws: Option<Workspace>,
    /// Work of `cws` already charged (evaluations, node solves, runs).
    charged: (u64, u64, u64),
}

impl ColdRun {
    /// A cold solve on a workspace of its own.
    fn fresh(lambda: f64, curve: &Workspace, model: &Model, homotopy: bool) -> ColdRun {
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

/// One continuation step from a frontier, in progress: the natural step
/// (if planned), then the arclength step sizes, then the grid values the
/// accepted arclength step crossed.
struct Stepper {
    from: Frontier,
    natural: Option<(f64, Vector)>,
    sizes: Vec<f64>,
    next_size: usize,
    crossing: Option<Crossing>,
}

/// The grid values an accepted arclength step crossed, solved one per poll.
struct Crossing {
    next: Frontier,
    /// In the order of travel (popped from the front).
    values: VecDeque<f64>,
    points: Vec<SweepPoint>,
    /// The last value failed from the chord: the converged neighbours'
    /// unknowns still to try it from, one per poll.
    retry: Vec<Vector>,
    /// Runs made at the last value (the chord's and the retries).
    runs: u32,
}

/// What one run of a step gave.
enum StepPoll {
    Pending(Box<Stepper>),
    Moved(Vec<SweepPoint>, Box<Frontier>),
    /// The curve leaves the grid range.
    Exit,
    /// The step could not reach the next value.
    Lost,
}

/// Follows one solution curve `F(u, λ) = 0` over a grid of λ values.
pub struct Tracer {
    model: Model,
    ws: Workspace,
    opts: SolveOptions,
    frame: Frame,
    /// Emitted points waiting to be returned.
    queue: VecDeque<SweepPoint>,
    /// The last good point of the current path and its tangent.
    frontier: Option<Frontier>,
    /// Where to start tracing (the base operating point's value, if it
    /// belongs to this curve).
    anchor: Option<f64>,
    /// Highest λ emitted so far (restarts begin above it).
    highest: f64,
    /// Arclength step (scaled units).
    h: f64,
    /// Consecutive arclength steps shorter than 0.02 (scaled).
    tiny_steps: usize,
    /// Consecutive accepted arclength steps that crossed no grid value.
    idle_steps: usize,
    steps: usize,
    /// Current traced path ([`SweepPoint::path`]).
    path: u32,
    /// Unknowns of a nearby converged point to start from.
    hint: Option<Vector>,
    /// The last sane point emitted: its value and unknowns.
    last_sane: Option<(f64, Vector)>,
    /// Solver runs of the last value solved afresh ([`Tracer::fresh_step`]).
    fresh_runs: u32,
    /// Cold solves of the start search that failed (grid index, outcome,
    /// solver runs): a restart with no frontier, which would run the same
    /// cold solve again, takes its outcome instead.
    cold_failed: Vec<(usize, NewtonOutcome, u32)>,
    /// Cold solves of this curve that found no plausible point.
    failed_colds: u32,
    /// The same model on [`COARSE_SECTIONS`] sections, where the curve's
    /// are more than twice as many (`Attempt::Coarse`). Its evaluations
    /// count as evaluations; `work_nodes` counts their true work.
    coarse: Option<Model>,
    /// Grid values tried from the static guess, and those emitted with a
    /// sane point (for [`Fill`]).
    static_tried: Vec<f64>,
    /// Grid values tried from the static guess on the coarse grid alone.
    coarse_tried: Vec<f64>,
    sane_given: Vec<f64>,
    /// Grid values with a point emitted, and those a seeded curve's runs
    /// failed at (value, runs, how the last ended): a value left without
    /// a point when the curve is done is reported failed with it.
    reached: Vec<f64>,
    unreached: Vec<(f64, u32, Termination)>,
    /// Started from a seed ([`Tracer::with_seed`]); then the sane points
    /// emitted (value, unknowns), for the last search's neighbour tries.
    seeded: bool,
    /// (value, unknowns, their slope du/dλ where known, else zero).
    sane_points: Vec<(f64, Vector, Vector)>,
    phase: Phase,
    /// Evaluations and node solves of the workspace when the last point
    /// was made (a point reports the work since).
    reported: (u64, u64),
}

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
        let mut ws = model.workspace();
        // A safety net, not a target: 4 solves' work plus one per 5 values.
        ws.budget = (4 + grid.len() as u64 / 5) * model.solve_budget();
        let frame = Frame::new(&model, grid);
        let coarse = (p.operation.sections > 2 * COARSE_SECTIONS).then(|| {
            let mut c = p.clone();
            c.operation.sections = COARSE_SECTIONS;
            Model::new(&c)
        });
        Tracer {
            coarse,
            static_tried: vec![],
            coarse_tried: vec![],
            sane_given: vec![],
            reached: vec![],
            unreached: vec![],
            seeded: false,
            sane_points: vec![],
            model,
            ws,
            opts: SolveOptions {
                max_iterations: 25,
                stall_window: STALL_WINDOW,
                ..SolveOptions::default()
            },
            frame,
            queue: Default::default(),
            frontier: None,
            anchor,
            highest: f64::NEG_INFINITY,
            h: 0.5,
            tiny_steps: 0,
            idle_steps: 0,
            steps: 0,
            path: 0,
            hint: None,
            last_sane: None,
            fresh_runs: 0,
            cold_failed: vec![],
            failed_colds: 0,
            phase: Phase::Begin,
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

    /// Start the search for the first point from `pt`, a converged point of
    /// nearby parameters (the GUI's current operating point): Newton from
    /// it usually replaces the cold solves. The curve is the same.
    pub fn with_hint(mut self, pt: &crate::solution::OperatingPoint) -> Tracer {
        self.hint = Some(solver::unknowns_from(&self.model, pt));
        self
    }

    /// Trace the curve again after a small change of the parameters, from
    /// `seed`, the points of the same curve (same K, same grid) before the
    /// change, as the app has them while a slider moves: each converged
    /// point of the seed is solved again by Newton from its unknowns (in
    /// the seed's order, on the seed's paths; a value that fails so is
    /// tried from the point solved just before it, if that is its grid
    /// neighbour), and then the last search ([`Fill`]) tries every value
    /// still without a sane point, as for a curve traced from scratch, so
    /// a seeded curve has no gap where a fresh start finds a sane point.
    /// About three evaluations a point where tracing takes six to forty.
    /// The start search and the trace are left out, so a seeded curve can
    /// lack a non-physical branch that the traced curve has.
    pub fn with_seed(mut self, seed: &[SweepPoint]) -> Tracer {
        let points: VecDeque<SeedPoint> = seed
            .iter()
            .filter(|p| self.frame.grid.contains(&p.given))
            .filter_map(|p| {
                let pt = p.solution.converged_point()?;
                Some(SeedPoint {
                    given: p.given,
                    u: solver::unknowns_from(&self.model, pt),
                    path: p.path,
                    sane: pt.warnings.is_empty(),
                    shift: true,
                })
            })
            .collect();
        if !points.is_empty() {
            self.seeded = true;
            self.phase = Phase::Seeded(Box::new(Seeded {
                points,
                last: None,
                failed: vec![],
                retries: vec![],
                stepping: None,
            }));
        }
        self
    }

    /// Work not in any point's report (evaluations, node solves): the tries
    /// of the last search for sane points ([`Fill`]) after the last point
    /// it found.
    pub fn unreported(&self) -> (u64, u64) {
        (
            self.ws.evaluations - self.reported.0,
            self.ws.work_nodes - self.reported.1,
        )
    }

    /// The curve's workspace: its evaluations, solver runs and work so far.
    pub fn workspace(&self) -> &Workspace {
        &self.ws
    }

    /// The steering ratio of this curve.
    pub fn steering_ratio(&self) -> f64 {
        self.model.params.operation.steering_ratio
    }

    /// Advance by at most one solver run and return a point if one is
    /// ready: what a GUI calls until its frame budget is spent. The points
    /// and their order are those of [`Tracer::next_point`].
    pub fn poll(&mut self) -> Poll {
        if self.queue.is_empty() && !self.done() {
            self.advance();
        }
        match self.queue.pop_front() {
            Some(p) => Poll::Ready(Box::new(p)),
            None if self.done() => Poll::Done,
            None => Poll::Pending,
        }
    }

    /// The next point of the curve, or `None` when the curve is finished.
    pub fn next_point(&mut self) -> Option<SweepPoint> {
        while self.queue.is_empty() && !self.done() {
            self.advance();
        }
        self.queue.pop_front()
    }

    fn done(&self) -> bool {
        matches!(self.phase, Phase::Done)
    }

    /// One solver run at most, in the current phase.
    fn advance(&mut self) {
        self.phase = match std::mem::replace(&mut self.phase, Phase::Done) {
            Phase::Begin => self.begin(),
            Phase::Start(s) => self.start_step(s),
            Phase::Down(d) => self.down_step(d),
            Phase::Up(stepper) => self.up_step(stepper),
            Phase::Restart { idx, attempt, held } => self.restart_step(idx, attempt, held),
            Phase::Mend {
                held,
                mended,
                from,
                next,
            } => self.mend_step(held, mended, from, *next),
            Phase::Fill(fl) => self.fill_step(fl),
            Phase::Seeded(sd) => self.seeded_step(sd),
            Phase::Done => Phase::Done,
        };
        if self.done() {
            self.report_unreached();
        }
    }

    /// Once the curve is done: a failed point for each grid value that has
    /// none (only a seeded curve can leave one: a value where its seed had
    /// no point, or that its runs and the last search did not solve).
    fn report_unreached(&mut self) {
        let values: Vec<f64> = self
            .frame
            .grid
            .iter()
            .copied()
            .filter(|g| !self.reached.contains(g))
            .collect();
        for v in values {
            let why = if self.ws.exhausted() {
                Termination::WorkBudget {
                    evaluations: self.ws.evaluations,
                }
            } else {
                let (runs, last) = self
                    .unreached
                    .iter()
                    .rev()
                    .find(|(g, _, _)| *g == v)
                    .map_or((0, Termination::StepTooSmall), |(_, r, t)| (*r, t.clone()));
                Termination::NotReached {
                    starts: runs,
                    last: Box::new(last),
                }
            };
            self.path += 1;
            let p = self.failed(v, why);
            self.emit(p);
        }
    }

    /// One run of a seeded curve: a continuation step in progress, else
    /// one toward a value that failed, else the next point of the seed
    /// solved again.
    fn seeded_step(&mut self, mut sd: Box<Seeded>) -> Phase {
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
            .filter(|l| l.seed_path == seed_path && self.frame.adjacent(v, l.at.lambda));
        let guess = match &last {
            Some(l) if sp.shift => u + l.shift,
            _ => u,
        };
        let out = self.natural(guess, v);
        if guess != u && sp.sane && !self.sane_outcome(&out) {
            // The shift led off the seed's sane branch (a neighbour moved
            // along another): again, at the next run, from the seed's own
            // unknowns (this run's work goes with the next point).
            sd.points.push_front(SeedPoint { shift: false, ..sp });
            sd.last = last;
            return Phase::Seeded(sd);
        }
        let Some(at) = OnCurve::of(&out, v) else {
            self.unreached.push((v, 1, out.termination.clone()));
            sd.failed.push(v);
            // From the point before it, as the curve's continuation would.
            if let Some(l) = last
                && let Some(from) = self.frontier_toward(l.at, v)
            {
                sd.retries.push(Retry {
                    target: v,
                    from: Box::new(from),
                    path: l.path,
                    resume: Some((seed_path, l.shift)),
                });
            }
            return Phase::Seeded(sd);
        };
        let path = match &last {
            Some(l) => l.path,
            None => {
                self.path += 1;
                self.path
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
        if let (Some(last), Some(d)) = (self.sane_points.last_mut().filter(|s| s.0 == v), slope) {
            last.2 = d;
        }
        // A value that failed next to it is reached by continuation from it.
        for g in [self.frame.next_grid(v, -1.0), self.frame.next_grid(v, 1.0)]
            .into_iter()
            .flatten()
            .filter(|g| sd.failed.contains(g))
        {
            if let Some(from) = self.frontier_toward(at.clone(), g) {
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
        Phase::Seeded(sd)
    }

    /// Whether a Newton outcome is a converged point that passes the quick
    /// physical-sanity test of its unknowns ([`solver::plausible`]).
    fn sane_outcome(&self, out: &NewtonOutcome) -> bool {
        out.converged() && solver::plausible(&self.model, &out.u)
    }

    /// Whether a grid neighbour of `lambda` has a sane point.
    fn next_to_sane(&self, lambda: f64) -> bool {
        [
            self.frame.next_grid(lambda, -1.0),
            self.frame.next_grid(lambda, 1.0),
        ]
        .into_iter()
        .flatten()
        .any(|g| self.sane_given.contains(&g))
    }

    /// A point of the curve with its tangent oriented toward `target`.
    fn frontier_toward(&self, at: OnCurve, target: f64) -> Option<Frontier> {
        let t = self.frame.tangent(&at, None)?;
        let t = if (target - at.lambda) * t[LAMBDA] < 0.0 {
            -t
        } else {
            t
        };
        Some((at, t))
    }

    /// What a seeded curve's continuation step toward its target gave: its
    /// points (on the retry's path); where it reached the target, the next
    /// value beyond, if that failed too, is stepped to from there, and a
    /// forward step lets the seed's next point go on from it.
    fn seeded_moved(&mut self, mut sd: Box<Seeded>, retry: Retry, r: StepPoll) -> Phase {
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

    // --- points ---------------------------------------------------------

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

    /// Queue a point and remember the highest λ reached.
    fn emit(&mut self, point: SweepPoint) {
        self.highest = self.highest.max(point.given);
        if !self.reached.contains(&point.given) {
            self.reached.push(point.given);
        }
        if let Some(pt) = point
            .solution
            .converged_point()
            .filter(|p| p.warnings.is_empty())
        {
            let u = solver::unknowns_from(&self.model, pt);
            self.last_sane = Some((point.given, u));
            if self.seeded {
                self.sane_points.push((point.given, u, Vector::zeros()));
            }
            self.sane_given.push(point.given);
        }
        self.queue.push_back(point);
    }

    /// The unknowns of the converged sane point at grid value `g` among
    /// `points`, if any.
    fn sane_at(&self, points: &[SweepPoint], g: Option<f64>) -> Option<Vector> {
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

    // --- solver runs ----------------------------------------------------

    /// Natural-parameter Newton at fixed λ from a guess.
    fn natural(&mut self, guess: Vector, lambda: f64) -> NewtonOutcome {
        solver::newton(&self.model, guess, lambda, &mut self.ws, &self.opts)
    }

    /// One run of solving a value afresh: `Ok` with the outcome when done,
    /// else the attempt's next stage. Newton from the last good point is
    /// followed, if it fails, by Newton from the static guess (the full
    /// cold start, with the K homotopy, is kept for the first point of a
    /// curve: restarts past a gap are many).
    fn fresh_step(&mut self, mut f: Fresh) -> Result<NewtonOutcome, Box<Fresh>> {
        let runs_before = *f.runs_before.get_or_insert(self.ws.solves);
        let r = self.fresh_stage(f);
        if r.is_ok() {
            self.fresh_runs = u32::try_from(self.ws.solves - runs_before).unwrap_or(u32::MAX);
        }
        r
    }

    /// The first try at grid value `g` of a restart, given the frontier `u`
    /// at λ = `at`: Newton from it when it is next to `g`; from across a
    /// gap the static guess (measured on 80 curves: the same points and 2
    /// more, 1 % less work). (Below the downward trace the trace's end
    /// stays the first start at every value: from it the K = 2.2 curve
    /// reaches 0.02 and 0.04 across the failed 0.06, the static guess
    /// does not.)
    fn restart_start(&self, g: f64, u: Vector, at: f64) -> Attempt {
        if self.frame.adjacent(g, at) {
            Attempt::FromLast(u)
        } else {
            Attempt::Static
        }
    }

    /// Say why a value solved afresh (or retried) failed: no branch reached
    /// it and `runs` fresh starts did not converge. A failure that already
    /// says why (outside the model's domain, out of work) is kept as it is.
    fn mark_not_reached(&self, p: &mut SweepPoint, runs: u32) {
        let t = &mut p.solution.report.termination;
        if let Termination::NotReached { starts, .. } = t {
            *starts = runs;
            return;
        }
        if matches!(
            t,
            Termination::IterationLimit
                | Termination::StepTooSmall
                | Termination::SingularJacobian
                | Termination::NonFinite
                | Termination::Stalled { .. }
        ) {
            *t = Termination::NotReached {
                starts: runs,
                last: Box::new(t.clone()),
            };
        }
    }

    fn fresh_stage(&mut self, mut f: Fresh) -> Result<NewtonOutcome, Box<Fresh>> {
        let lambda = f.lambda;
        let stage = std::mem::replace(&mut f.stage, Attempt::Static);
        match stage {
            Attempt::FromLast(guess) => {
                // A seeded curve's last search goes on from its points as
                // a natural step of the curve would (its options).
                let opts = if self.seeded { self.opts } else { RESTART };
                let out = solver::newton(&self.model, guess, lambda, &mut self.ws, &opts);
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
            Attempt::FromNeighbour(guess) => {
                let out = self.neighbour_newton(guess, lambda);
                if out.converged() {
                    Ok(out)
                } else {
                    Err(Box::new(f.then(Attempt::Static)))
                }
            }
            Attempt::Static => {
                if self.coarse.is_some() && !f.edge && !f.deeper && !self.next_to_sane(lambda) {
                    // Inside a gap (no sane grid neighbour emitted yet):
                    // the coarse grid's try only; the last search tries
                    // the fine grid here if a neighbour is sane by then.
                    self.coarse_tried.push(lambda);
                    return Err(Box::new(f.then(Attempt::CoarseOnly)));
                }
                self.static_tried.push(lambda);
                let guess = solver::initial_guess(&self.model, lambda);
                let out = solver::newton(&self.model, guess, lambda, &mut self.ws, &RESTART);
                if self.coarse.is_some()
                    && !(out.converged() && solver::plausible(&self.model, &out.u))
                {
                    return Err(Box::new(f.then(Attempt::Coarse(Box::new(out)))));
                }
                self.after_static(f, out)
            }
            Attempt::Coarse(fine) => {
                let Some(coarse) = &self.coarse else {
                    return self.after_static(f, *fine);
                };
                let guess = solver::initial_guess(coarse, lambda);
                let mut cws = solver::sub_workspace(coarse, &self.ws);
                let out = solver::newton(coarse, guess, lambda, &mut cws, &RESTART);
                solver::charge_since(&mut self.ws, &cws, &mut (0, 0, 0));
                if out.converged() {
                    return Err(Box::new(f.then(Attempt::Polish(out.u, fine))));
                }
                self.after_static(f, *fine)
            }
            Attempt::CoarseOnly => {
                let Some(coarse) = &self.coarse else {
                    return Err(Box::new(f.then(Attempt::Static)));
                };
                let guess = solver::initial_guess(coarse, lambda);
                let mut cws = solver::sub_workspace(coarse, &self.ws);
                let out = solver::newton(coarse, guess, lambda, &mut cws, &RESTART);
                solver::charge_since(&mut self.ws, &cws, &mut (0, 0, 0));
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
            Attempt::Polish(guess, fine) => {
                let out = solver::newton(&self.model, guess, lambda, &mut self.ws, &RESTART);
                if out.converged() && solver::plausible(&self.model, &out.u) {
                    self.after_static(f, out)
                } else {
                    self.after_static(f, *fine)
                }
            }
            Attempt::Deeper => {
                let guess = solver::deeper_guess(&self.model, lambda);
                let out = solver::newton(&self.model, guess, lambda, &mut self.ws, &RESTART);
                f.deeper = false;
                self.after_static(f, out)
            }
            Attempt::Cold(mut run) => {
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
                    ..self.opts
                };
                let done = match run.cws.as_mut() {
                    Some(cws) => {
                        cws.budget = self.ws.remaining() + cws.work_nodes;
                        let done = run.cold.step(&self.model, cws, &opts);
                        solver::charge_since(&mut self.ws, cws, &mut run.charged);
                        done
                    }
                    None => run.cold.step(&self.model, &mut self.ws, &opts),
                };
                match done {
                    None => Err(Box::new(f.then(Attempt::Cold(run)))),
                    Some(out) => {
                        if !(out.converged() && solver::plausible(&self.model, &out.u)) {
                            self.failed_colds += 1;
                        }
                        if let Some(cws) = run.cws {
                            // Its first guesses are those of the point the
                            // curve may go on from.
                            self.ws.guesses_outer = cws.guesses_outer;
                            self.ws.guesses_inner = cws.guesses_inner;
                        }
                        Ok(out)
                    }
                }
            }
        }
    }

    /// The end of a try from the static guess: at an end of the grid next
    /// to a sane neighbour, a try that found no plausible point goes on
    /// with the cold solve's fall-backs.
    fn after_static(
        &mut self,
        mut f: Fresh,
        out: NewtonOutcome,
    ) -> Result<NewtonOutcome, Box<Fresh>> {
        let sane = out.converged() && solver::plausible(&self.model, &out.u);
        if !sane && f.deeper {
            f.deeper = false;
            return Err(Box::new(f.then(Attempt::Deeper)));
        }
        if !sane && f.edge {
            f.edge = false;
            let lambda = f.lambda;
            // A seeded curve has made no cold solve: a whole one, as the
            // start search of a traced curve makes it.
            let run = if self.seeded {
                ColdRun::fresh(lambda, &self.ws, &self.model, self.homotopy_allowed())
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

    /// Whether a new cold solve of this curve tries the homotopy in K: not
    /// once [`FULL_COLDS`] cold solves have failed.
    fn homotopy_allowed(&self) -> bool {
        self.failed_colds < FULL_COLDS
    }

    /// Newton from a converged neighbour's unknowns on a workspace of its
    /// own (as a warm solve of that value would be), its work charged to
    /// the curve's: the curve's first guesses stay as they were.
    fn neighbour_newton(&mut self, guess: Vector, lambda: f64) -> NewtonOutcome {
        self.neighbour_newton_to(guess, lambda, RESTART.min_step)
    }

    /// [`Tracer::neighbour_newton`] with the line search's floor: a try
    /// from a sane neighbour with the curve's slope is a natural step's,
    /// down to 1e-6 of the step (with the restarts' 1e-3 the M113's K = 1.6
    /// stretch 0.66–0.70 on the 0.01 grid was lost at its steep end, test
    /// `a_branch_reached_by_a_restart_is_mended_below_it`).
    fn neighbour_newton_to(&mut self, guess: Vector, lambda: f64, min_step: f64) -> NewtonOutcome {
        let mut ws = solver::sub_workspace(&self.model, &self.ws);
        let opts = SolveOptions {
            min_step,
            ..RESTART
        };
        let out = solver::newton(&self.model, guess, lambda, &mut ws, &opts);
        solver::charge_since(&mut self.ws, &ws, &mut (0, 0, 0));
        out
    }

    /// Run `f` (a second try at a failed value) without changing the
    /// node solves' first guesses and the span deflections the curve goes on
    /// from: its work is counted, but the rest of the curve is computed
    /// exactly as if it had not run.
    fn aside<R>(&mut self, f: impl FnOnce(&mut Self) -> R) -> R {
        let guesses = (self.ws.guesses_outer.clone(), self.ws.guesses_inner.clone());
        let deflections = (
            self.ws.deflection_outer_cm.clone(),
            self.ws.deflection_inner_cm.clone(),
        );
        let r = f(self);
        (self.ws.guesses_outer, self.ws.guesses_inner) = guesses;
        (self.ws.deflection_outer_cm, self.ws.deflection_inner_cm) = deflections;
        r
    }

    // --- phases ---------------------------------------------------------

    fn begin(&mut self) -> Phase {
        let grid = &self.frame.grid;
        let n = grid.len();
        if n == 0 {
            return Phase::Done;
        }
        let mid = match self.anchor {
            Some(a) if a >= grid[0] && a <= grid[n - 1] => a,
            _ => 0.5 * (grid[0] + grid[n - 1]),
        };
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| (grid[a] - mid).abs().total_cmp(&(grid[b] - mid).abs()));
        order.truncate(8);
        Phase::Start(Box::new(StartSearch {
            order,
            next: 0,
            hint_tried: self.hint.is_none(),
            cold: None,
            fallback: None,
        }))
    }

    /// One run of the start search: Newton from the hint (a converged
    /// point of nearby parameters) at the grid value nearest the anchor,
    /// then cold solves in order (each its first run, then its fall-backs).
    fn start_step(&mut self, mut s: Box<StartSearch>) -> Phase {
        if !s.hint_tried {
            s.hint_tried = true;
            let idx = s.order[0];
            let lambda = self.frame.grid[idx];
            let guess = self.hint.take().expect("hint present");
            let out = self.natural(guess, lambda);
            if out.converged() && solver::plausible(&self.model, &out.u) {
                return self.begin_down(idx, out);
            }
            return Phase::Start(s);
        }
        let cold = match s.cold.take() {
            Some(c) => Some(c),
            None if s.next < s.order.len() => {
                let idx = s.order[s.next];
                s.next += 1;
                let lambda = self.frame.grid[idx];
                Some((
                    idx,
                    Fresh::new(
                        lambda,
                        Attempt::Cold(Box::new(ColdRun::fresh(
                            lambda,
                            &self.ws,
                            &self.model,
                            self.homotopy_allowed(),
                        ))),
                    ),
                ))
            }
            None => None,
        };
        if let Some((idx, f)) = cold {
            match self.fresh_step(f) {
                Err(f) => s.cold = Some((idx, *f)),
                Ok(out) if out.converged() && solver::plausible(&self.model, &out.u) => {
                    return self.begin_down(idx, out);
                }
                Ok(out) => {
                    if out.converged() && s.fallback.is_none() {
                        s.fallback = Some((idx, out));
                    } else if !out.converged() {
                        self.cold_failed.push((idx, out, self.fresh_runs));
                    }
                }
            }
            return Phase::Start(s);
        }
        match s.fallback {
            Some((idx, out)) => self.begin_down(idx, out),
            None => {
                // Nothing converged near the middle: try every value in order.
                self.highest = f64::NEG_INFINITY;
                self.begin_restart()
            }
        }
    }

    /// Set up the downward trace from the chosen start.
    fn begin_down(&mut self, idx: usize, out: NewtonOutcome) -> Phase {
        let lambda = self.frame.grid[idx];
        let Some(pt0) = OnCurve::of(&out, lambda) else {
            return Phase::Done;
        };
        let mut down_dir = Vec7::zeros();
        down_dir[LAMBDA] = -1.0;
        let (Some(t_down), Some(t_up)) = (
            self.frame.tangent(&pt0, Some(&down_dir)),
            self.frame.tangent(&pt0, None),
        ) else {
            return Phase::Done;
        };
        let first = self.solution_at(lambda, out);
        Phase::Down(Box::new(DownTrace {
            first,
            start: (pt0.clone(), t_up),
            state: (pt0, t_down),
            stepper: None,
            points: vec![],
            lowest: lambda,
            below: None,
        }))
    }

    /// One run of the downward trace, or, once it has ended, of one of the
    /// values below the lowest reached; after the last, the downward part
    /// is queued reversed, so the emitted order is one traced path from low
    /// λ upward, and the upward trace begins at the start.
    fn down_step(&mut self, mut d: Box<DownTrace>) -> Phase {
        if let Some(below) = d.below.take() {
            return self.below_step(d, below);
        }
        let stepped = match d.stepper.take() {
            Some(s) => self.step_run(*s),
            None => {
                self.steps += 1;
                if self.steps > MAX_STEPS {
                    StepPoll::Lost
                } else {
                    self.begin_step(d.state.clone())
                }
            }
        };
        match stepped {
            StepPoll::Pending(s) => d.stepper = Some(s),
            StepPoll::Moved(points, next) => {
                for p in points {
                    d.lowest = d.lowest.min(p.given);
                    d.points.push(p);
                }
                d.state = *next;
            }
            StepPoll::Exit | StepPoll::Lost => {
                d.below = Some(Below {
                    values: self.frame.beyond(d.lowest, -1.0),
                    guess: d.state.0.u,
                    current: None,
                    mend: None,
                });
            }
        }
        Phase::Down(d)
    }

    fn below_step(&mut self, mut d: Box<DownTrace>, mut below: Below) -> Phase {
        if let Some((i, from)) = below.mend.take() {
            // A value that failed from the guess above it, tried again from
            // the converged value below it (issue 8: a warm solve from a
            // converged neighbour must not be reachable where a sweep fails).
            if let Some(a) = self.retry_failed(&mut d.points[i], &from) {
                below.mend = self.failed_above(&d, i).map(|j| (j, a));
            }
            d.below = Some(below);
            return Phase::Down(d);
        }
        let current = match below.current.take() {
            Some(f) => f,
            None => match below.values.pop() {
                Some(g) => {
                    let neighbour = self.sane_at(&d.points, self.frame.next_grid(g, 1.0));
                    Fresh {
                        edge: neighbour.is_some() && self.frame.is_end(g),
                        neighbour,
                        ..Fresh::new(g, Attempt::FromLast(below.guess))
                    }
                }
                None => {
                    let DownTrace {
                        first,
                        start,
                        points,
                        ..
                    } = *d;
                    for p in points.into_iter().rev() {
                        if super::is_sane(&p.solution) {
                            self.sane_given.push(p.given);
                        }
                        if !self.reached.contains(&p.given) {
                            self.reached.push(p.given);
                        }
                        self.queue.push_back(p);
                    }
                    self.emit(first);
                    self.frontier = Some(start);
                    return Phase::Up(None);
                }
            },
        };
        let lambda = current.lambda;
        match self.fresh_step(current) {
            Err(f) => below.current = Some(*f),
            Ok(out) => {
                let u = out.u;
                let anchor = Anchor::of(lambda, &out);
                let converged = out.converged();
                if converged {
                    below.guess = u;
                }
                let mut p = self.solution_at(lambda, out);
                self.mark_not_reached(&mut p, self.fresh_runs);
                let sane = super::is_sane(&p.solution);
                d.points.push(p);
                if converged && sane {
                    below.mend = self
                        .failed_above(&d, d.points.len() - 1)
                        .map(|j| (j, anchor));
                }
            }
        }
        d.below = Some(below);
        Phase::Down(d)
    }

    /// The failed point of the downward part just above point `i` (the grid
    /// value next above it, tried before it), if there is one.
    fn failed_above(&self, d: &DownTrace, i: usize) -> Option<usize> {
        let j = i.checked_sub(1)?;
        let above = self.frame.next_grid(d.points[i].given, 1.0)?;
        let p = &d.points[j];
        (p.given == above && !p.solution.converged()).then_some(j)
    }

    /// One run of the upward trace; a new step begins at the frontier.
    fn up_step(&mut self, stepper: Option<Box<Stepper>>) -> Phase {
        let stepped = match stepper {
            Some(s) => self.step_run(*s),
            None => {
                let Some(frontier) = self.frontier.clone() else {
                    return self.begin_restart();
                };
                self.steps += 1;
                if self.steps > MAX_STEPS || self.ws.exhausted() {
                    self.give_up_above();
                    return Phase::Done;
                }
                self.begin_step(frontier)
            }
        };
        match stepped {
            StepPoll::Pending(s) => Phase::Up(Some(s)),
            StepPoll::Moved(points, next) => {
                for p in points {
                    self.emit(p);
                }
                self.frontier = Some(*next);
                Phase::Up(None)
            }
            // The curve leaves the grid range; values above the highest one
            // reached (beyond a fold) are tried afresh.
            StepPoll::Exit => self.begin_restart(),
            // The continuation could not reach the next value: restart there
            // (Newton from this last good point, then from the static guess),
            // so a value is reported failed only when those fail too, with
            // their reason (issue 8: values that a plain solve reaches were
            // reported "line search step too small" after 0 iterations).
            StepPoll::Lost => self.begin_restart(),
        }
    }

    /// Out of steps or work: the values not reached are reported, not dropped.
    fn give_up_above(&mut self) {
        let why = if self.ws.exhausted() {
            Termination::WorkBudget {
                evaluations: self.ws.evaluations,
            }
        } else {
            Termination::IterationLimit
        };
        for g in self.frame.beyond(self.highest, 1.0) {
            let p = self.failed(g, why.clone());
            self.emit(p);
        }
    }

    /// The outcome of the start search's failed cold solve at grid index
    /// `idx`, if it made one (the same solve, on a workspace of its own, so
    /// the same result): its runs become the value's fresh runs.
    fn take_cold_failed(&mut self, idx: usize) -> Option<NewtonOutcome> {
        let k = self.cold_failed.iter().position(|(i, _, _)| *i == idx)?;
        let (_, out, runs) = self.cold_failed.swap_remove(k);
        self.fresh_runs = runs;
        Some(out)
    }

    /// Start (or restart after a gap) a new path at the next grid value
    /// above the highest λ reached; the values are then tried in turn
    /// until one converges.
    fn begin_restart(&mut self) -> Phase {
        self.path += 1;
        let idx = if self.highest.is_finite() {
            let eps = 1e-12 * (1.0 + self.highest.abs());
            self.frame
                .grid
                .iter()
                .position(|&g| g > self.highest + eps)
                .unwrap_or(self.frame.grid.len())
        } else {
            0
        };
        Phase::Restart {
            idx,
            attempt: None,
            held: vec![],
        }
    }

    /// One run of a restart at grid value `idx` (Newton from the last good
    /// point, then from the static guess; a cold solve if there is none
    /// yet); once it is done the value is emitted, and tracing goes on from
    /// it if it converged, else the next value is tried. Past the grid, the
    /// curve is done.
    fn restart_step(
        &mut self,
        idx: usize,
        attempt: Option<Fresh>,
        mut held: Vec<SweepPoint>,
    ) -> Phase {
        let attempt = match attempt {
            Some(a) => a,
            None if idx >= self.frame.grid.len() => {
                for h in held {
                    self.emit(h);
                }
                return self.begin_fill();
            }
            None => {
                let lambda = self.frame.grid[idx];
                let below = self.frame.next_grid(lambda, -1.0);
                let neighbour = self
                    .last_sane
                    .as_ref()
                    .filter(|(g, _)| Some(*g) == below)
                    .map(|(_, u)| *u);
                Fresh {
                    edge: neighbour.is_some() && self.frame.is_end(lambda),
                    neighbour,
                    ..Fresh::new(
                        lambda,
                        match &self.frontier {
                            Some((pt, _)) => self.restart_start(lambda, pt.u, pt.lambda),
                            None => Attempt::Cold(Box::new(ColdRun::fresh(
                                lambda,
                                &self.ws,
                                &self.model,
                                self.homotopy_allowed(),
                            ))),
                        },
                    )
                }
            }
        };
        let lambda = attempt.lambda;
        let known = match (&attempt.stage, attempt.runs_before) {
            (Attempt::Cold(_), None) => self.take_cold_failed(idx),
            _ => None,
        };
        let out = match known.map_or_else(|| self.fresh_step(attempt), Ok) {
            Ok(out) => out,
            Err(next) => {
                return Phase::Restart {
                    idx,
                    attempt: Some(*next),
                    held,
                };
            }
        };
        let on = OnCurve::of(&out, lambda);
        let anchor = Anchor::of(lambda, &out);
        let mut point = self.solution_at(lambda, out);
        self.mark_not_reached(&mut point, self.fresh_runs);
        let next = on.and_then(|pt| self.frame.tangent(&pt, None).map(|t| (pt, t)));
        match next {
            Some(next) if !held.is_empty() && super::is_sane(&point.solution) => Phase::Mend {
                held,
                mended: vec![],
                from: anchor,
                next: Box::new((point, next)),
            },
            Some(next) => {
                for h in held {
                    self.emit(h);
                }
                self.emit(point);
                self.frontier = Some(next);
                Phase::Up(None)
            }
            None => {
                if point.solution.converged() {
                    for h in held.drain(..) {
                        self.emit(h);
                    }
                    self.emit(point);
                } else {
                    held.push(point);
                }
                Phase::Restart {
                    idx: idx + 1,
                    attempt: None,
                    held,
                }
            }
        }
    }

    /// One run: the nearest held failed value tried again from the sane
    /// point above it (issue 8: where a warm solve from a converged
    /// neighbour reaches a sane point, the sweep must too; a chain, since
    /// each value mended is the next one's neighbour). Once one fails, or
    /// none is left, all are emitted in grid order and tracing goes on
    /// from `next`.
    fn mend_step(
        &mut self,
        mut held: Vec<SweepPoint>,
        mut mended: Vec<SweepPoint>,
        from: Anchor,
        next: (SweepPoint, Frontier),
    ) -> Phase {
        let (point, frontier) = next;
        if let Some(mut p) = held.pop() {
            let found = self.retry_failed(&mut p, &from);
            p.path = point.path;
            mended.push(p);
            if let Some(a) = found.filter(|_| !held.is_empty()) {
                return Phase::Mend {
                    held,
                    mended,
                    from: a,
                    next: Box::new((point, frontier)),
                };
            }
        }
        for h in held {
            self.emit(h);
        }
        for m in mended.into_iter().rev() {
            self.emit(m);
        }
        self.emit(point);
        self.frontier = Some(frontier);
        Phase::Up(None)
    }

    /// The curve is traced: the search for sane points at the values
    /// without one ([`Fill`]), unless the work budget is spent.
    fn begin_fill(&mut self) -> Phase {
        if self.ws.exhausted() {
            return Phase::Done;
        }
        let values: VecDeque<f64> = self
            .frame
            .grid
            .iter()
            .copied()
            .filter(|g| !self.sane_given.contains(g))
            .collect();
        if values.is_empty() {
            return Phase::Done;
        }
        Phase::Fill(Box::new(Fill {
            values,
            current: None,
            last: None,
            missed: vec![],
            mending: None,
        }))
    }

    /// One run of the search for sane points ([`Fill`]). Values it has
    /// nothing to try at are passed without a run.
    fn fill_step(&mut self, mut fl: Box<Fill>) -> Phase {
        if let Some((found, mended, from)) = fl.mending.take() {
            return self.fill_mend(fl, found, mended, from);
        }
        let current = match fl.current.take() {
            Some(f) => f,
            None => loop {
                let Some(v) = fl.values.pop_front() else {
                    return Phase::Done;
                };
                let below = self.frame.next_grid(v, -1.0);
                let above = self.frame.next_grid(v, 1.0);
                let tried = self.static_tried.contains(&v)
                    || (self.coarse_tried.contains(&v) && !self.next_to_sane(v));
                let last = fl.last.filter(|(g, _, _)| Some(*g) == below);
                // Next to a sane point (an edge of a gap): one more start.
                let deeper = last.is_some() || self.next_to_sane(v);
                // A seeded curve also starts from a sane grid neighbour it
                // solved before (a traced curve did so while tracing).
                let near = [below, above]
                    .into_iter()
                    .flatten()
                    .find_map(|g| self.sane_points.iter().find(|(h, _, _)| *h == g))
                    .map(|(g, u, slope)| (*g, u + slope * (v - g), 0));
                // At an end of the grid next to a sane point, a seeded
                // curve's last try is a cold solve's fall-backs, as a
                // traced curve's restart there ([`Fresh::edge`]).
                let edge = self.seeded && near.is_some() && (below.is_none() || above.is_none());
                match last.or(near) {
                    Some((_, u, _)) => {
                        break Fresh {
                            skip_static: tried,
                            deeper,
                            edge,
                            ..Fresh::new(v, Attempt::FromLast(u))
                        };
                    }
                    None if !tried => {
                        // Inside a gap the static try is the coarse grid's
                        // only (see `Attempt::Static`).
                        break Fresh {
                            deeper,
                            ..Fresh::new(v, Attempt::Static)
                        };
                    }
                    None if deeper => break Fresh::new(v, Attempt::Deeper),
                    None => {
                        fl.last = None;
                        fl.missed.push(v);
                    }
                }
            },
        };
        let v = current.lambda;
        match self.fresh_step(current) {
            Err(f) => fl.current = Some(*f),
            Ok(out) => {
                let u = out.u;
                let anchor = Anchor::of(v, &out);
                let reported = self.reported;
                let mut p = self.solution_at(v, out);
                if !super::is_sane(&p.solution) {
                    if p.solution.converged() && !self.reached.contains(&v) {
                        // A seeded curve's value without a point: its
                        // non-physical one is shown (flagged), as a traced
                        // curve shows it.
                        self.path += 1;
                        p.path = self.path;
                        self.emit(p);
                    } else {
                        // Nothing found: its work goes with the next point.
                        let why = p.solution.report.termination.clone();
                        self.unreached.push((v, self.fresh_runs, why));
                        self.reported = reported;
                    }
                    fl.last = None;
                    fl.missed.push(v);
                    return Phase::Fill(fl);
                }
                let below = self.frame.next_grid(v, -1.0);
                p.path = match fl.last {
                    Some((g, _, path)) if Some(g) == below => path,
                    _ => {
                        self.path += 1;
                        self.path
                    }
                };
                fl.last = Some((v, u, p.path));
                if fl.missed.last().copied() == below && below.is_some() {
                    fl.mending = Some((p, vec![], anchor));
                } else {
                    fl.missed.clear();
                    self.emit(p);
                }
            }
        }
        Phase::Fill(fl)
    }

    /// One run: the nearest missed value below `found` (or below the last
    /// point mended) from the sane point above it; once one fails or none
    /// is left, the points found are emitted in grid order.
    fn fill_mend(
        &mut self,
        mut fl: Box<Fill>,
        found: SweepPoint,
        mut mended: Vec<SweepPoint>,
        from: Anchor,
    ) -> Phase {
        let lowest = mended.last().map_or(found.given, |m| m.given);
        let next = fl
            .missed
            .pop()
            .filter(|&w| self.frame.next_grid(lowest, -1.0) == Some(w));
        if let Some(w) = next {
            let out = self.neighbour_newton_to(from.guess(w), w, from.min_step());
            if out.converged() {
                let anchor = Anchor::of(w, &out);
                let reported = self.reported;
                let mut p = self.solution_at(w, out);
                if super::is_sane(&p.solution) {
                    p.path = found.path;
                    mended.push(p);
                    fl.mending = Some((found, mended, anchor));
                    return Phase::Fill(fl);
                }
                self.reported = reported;
            }
        }
        fl.missed.clear();
        for m in mended.into_iter().rev() {
            self.emit(m);
        }
        self.emit(found);
        Phase::Fill(fl)
    }

    // --- one continuation step -------------------------------------------

    /// Plan a step from `from` ([`step::plan`]) and make its first run.
    fn begin_step(&mut self, from: Frontier) -> StepPoll {
        match step::plan(&self.frame, &from.0, &from.1, self.h) {
            Plan::Exit => StepPoll::Exit,
            Plan::Lost => StepPoll::Lost,
            Plan::Steps { natural, sizes } => self.step_run(Stepper {
                from,
                natural,
                sizes,
                next_size: 0,
                crossing: None,
            }),
        }
    }

    /// One run of a step: a crossed value, the natural step, or the next
    /// arclength step size.
    fn step_run(&mut self, mut s: Stepper) -> StepPoll {
        if let Some(c) = s.crossing.take() {
            return self.crossing_run(s, c);
        }
        let (pt, t) = (&s.from.0, s.from.1);
        if let Some((target, guess)) = s.natural.take() {
            let out = self.natural(guess, target);
            let next = OnCurve::of(&out, target)
                .and_then(|n| step::continues_natural(&self.frame, &n, &t).map(|tn| (n, tn)));
            if let Some(next) = next {
                let point = self.solution_at(target, out);
                self.h = (self.h * 1.3).min(2.0);
                self.idle_steps = 0;
                return StepPoll::Moved(vec![point], Box::new(next));
            }
            return StepPoll::Pending(Box::new(s));
        }
        let Some(&h) = s.sizes.get(s.next_size) else {
            return StepPoll::Lost;
        };
        s.next_size += 1;
        let y = self.frame.scaled(&pt.u, pt.lambda);
        let next = step::corrector(
            &self.model,
            &mut self.ws,
            &self.opts,
            &self.frame,
            y + t * h,
            &t,
            self.h,
        )
        .and_then(|n| step::continues_arclength(&self.frame, &n, &t).map(|tn| (n, tn)));
        let Some(next) = next else {
            return if s.next_size < s.sizes.len() {
                StepPoll::Pending(Box::new(s))
            } else {
                StepPoll::Lost
            };
        };
        self.h = (h * 1.5).min(2.0);
        // A curve that only creeps on (many tiny steps in a row, at a kink
        // it cannot pass) is given up rather than crawled.
        self.tiny_steps = if h < 0.02 { self.tiny_steps + 1 } else { 0 };
        if self.tiny_steps > 6 {
            self.tiny_steps = 0;
            return StepPoll::Lost;
        }
        let values: VecDeque<f64> = self.frame.crossed(pt.lambda, next.0.lambda).into();
        if values.is_empty() {
            // A curve that goes on and on without reaching the next value
            // (it circles, or creeps along in the unknowns at nearly fixed
            // λ) is given up too: the M113 at K = 3.2 after k1 +1 % took
            // 1,666 steps without crossing one and spent the curve's work.
            self.idle_steps += 1;
            if self.idle_steps > MAX_IDLE_STEPS {
                self.idle_steps = 0;
                return StepPoll::Lost;
            }
            return StepPoll::Moved(vec![], Box::new(next));
        }
        self.idle_steps = 0;
        s.crossing = Some(Crossing {
            next,
            values,
            points: vec![],
            retry: vec![],
            runs: 0,
        });
        StepPoll::Pending(Box::new(s))
    }

    /// Solve one grid value crossed by an accepted arclength step, from the
    /// chord between the step's ends.
    fn crossing_run(&mut self, s: Stepper, mut c: Crossing) -> StepPoll {
        if let Some(guess) = c.retry.pop() {
            c.runs += 1;
            self.retry_crossed(&mut c, guess);
            if c.retry.is_empty()
                && let Some(last) = c.points.last_mut()
                && !last.solution.converged()
            {
                self.mark_not_reached(last, c.runs);
            }
            return self.crossing_next(s, c);
        }
        let Some(g) = c.values.pop_front() else {
            return StepPoll::Moved(c.points, Box::new(c.next));
        };
        let (a, b) = (&s.from.0, &c.next.0);
        let frac = (g - a.lambda) / (b.lambda - a.lambda);
        let guess = a.u + (b.u - a.u) * frac;
        let out = self.natural(guess, g);
        let point = self.solution_at(g, out);
        if !point.solution.converged() {
            // Issue 8: try it again from its converged neighbours (the
            // value crossed before it, the step's ends where they sit on
            // the grid next to it), nearest in travel first.
            let (before, after) = (
                self.frame.next_grid(g, -(b.lambda - a.lambda).signum()),
                self.frame.next_grid(g, (b.lambda - a.lambda).signum()),
            );
            let mut tries = vec![];
            if after == Some(b.lambda) {
                tries.push(b.u);
            }
            if before == Some(a.lambda) {
                tries.push(a.u);
            }
            if let Some(u) = self.sane_at(&c.points, before) {
                tries.push(u);
            }
            c.retry = tries;
        }
        c.runs = 1;
        let mut point = point;
        if c.retry.is_empty() {
            self.mark_not_reached(&mut point, 1);
        }
        c.points.push(point);
        self.crossing_next(s, c)
    }

    /// After a crossed value: the step moves once every value is settled.
    fn crossing_next(&mut self, mut s: Stepper, c: Crossing) -> StepPoll {
        if c.values.is_empty() && c.retry.is_empty() {
            return StepPoll::Moved(c.points, Box::new(c.next));
        }
        s.crossing = Some(c);
        StepPoll::Pending(Box::new(s))
    }

    /// One run: the failed last crossed value from a neighbour's unknowns;
    /// a sane point found replaces it (and ends the retries).
    fn retry_crossed(&mut self, c: &mut Crossing, guess: Vector) {
        if let Some(last) = c.points.last_mut()
            && self.retry_failed(last, &Anchor::flat(guess)).is_some()
        {
            c.retry.clear();
        }
    }

    /// One run: the failed point `slot` tried again from a converged
    /// neighbour's unknowns (on a workspace of its own, the curve's first
    /// guesses untouched). A sane point found takes its place (its path
    /// kept); either way the retry's work is added to the slot's, so the
    /// curve's points still add up to its work. The sane point's unknowns,
    /// if one was found.
    fn retry_failed(&mut self, slot: &mut SweepPoint, from: &Anchor) -> Option<Anchor> {
        let lambda = slot.given;
        let out = self.neighbour_newton_to(from.guess(lambda), lambda, from.min_step());
        if !out.converged() {
            return None;
        }
        let anchor = Anchor::of(lambda, &out);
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
        sane.then_some(anchor)
    }
}
