//! The protocol of resumable work (`trackturn::machine`): every machine
//! of the core makes at most one solver run a step, counted by the
//! workspace every run goes through (`Workspace::solves`, helper
//! workspaces charged to it), and driving it step by step gives what the
//! blocking call gives. The cold solve's paper-closure start and its
//! homotopy in K are reached here on purpose (every preset uses the full
//! closure, and most cold solves end at their first run).

use trackturn::continuation::{Fallback, SweepVariable, Tracer, is_sane, slip_grid};
use trackturn::driver::{Policy, Solve};
use trackturn::machine::{Machine, Step};
use trackturn::model::Model;
use trackturn::preset::load_builtin;
use trackturn::solver::{self, ColdSolve, KHomotopy, SolveOptions, Solving};
use trackturn::{Closure, Mode, Params};

/// What stepping a machine to its end gave: its outcome, its items, the
/// runs of every step.
struct Stepped<M: Machine> {
    output: M::Output,
    items: Vec<M::Item>,
    runs: Vec<u64>,
}

impl<M: Machine> Stepped<M> {
    fn steps(&self) -> usize {
        self.runs.len()
    }
    fn most_runs(&self) -> u64 {
        self.runs.iter().copied().max().unwrap_or(0)
    }
    /// Print the counts (`--nocapture` shows them).
    fn report(&self, what: &str) {
        report(what, &self.runs);
    }
}

/// Print a machine's steps, runs and most runs of one step.
fn report(what: &str, runs: &[u64]) {
    let total: u64 = runs.iter().sum();
    let most = runs.iter().copied().max().unwrap_or(0);
    println!(
        "{what}: {} steps, {total} solver runs, at most {most} a step",
        runs.len()
    );
}

/// Step `m` to its end by hand (not through `machine::step`, whose debug
/// check would stop at the first step of two runs), counting each step's
/// runs.
fn drive<M: Machine>(mut m: M) -> Stepped<M> {
    let (mut items, mut runs) = (vec![], vec![]);
    loop {
        let before = m.runs();
        let s = m.step();
        runs.push(m.runs() - before);
        match s {
            Step::Pending => {}
            Step::Yield(y) => items.push(y),
            Step::Done(output) => {
                return Stepped {
                    output,
                    items,
                    runs,
                };
            }
        }
        assert!(runs.len() < 100_000, "the machine ends");
    }
}

fn bulldozer() -> Params {
    load_builtin("model_bulldozer").unwrap().params
}

fn at(p: &Params, k: f64, io: f64) -> Params {
    let mut q = p.clone();
    q.operation.steering_ratio = k;
    q.operation.mode = Mode::OuterSlip(io);
    q
}

/// The cold solve of `p` stepped on a workspace with one solve's budget:
/// the runs of each step, and the outcome.
fn cold_stepped(p: &Params) -> (Vec<u64>, solver::NewtonOutcome) {
    let model = Model::new(p);
    let mut ws = model.workspace();
    ws.budget = model.solve_budget();
    let opts = SolveOptions::default();
    let s = drive(Solving::new(
        ColdSolve::new(slip(p)),
        &model,
        &mut ws,
        &opts,
    ));
    (s.runs, s.output)
}

fn slip(p: &Params) -> f64 {
    match p.operation.mode {
        Mode::OuterSlip(io) => io,
        Mode::DrawbarPull(_) => unreachable!("cases at an outer slip"),
    }
}

/// The first of `cases` whose cold solve makes more than `runs` runs, with
/// its runs per step and outcome.
fn first_longer_than(
    cases: &[Params],
    runs: u64,
) -> Option<(Params, Vec<u64>, solver::NewtonOutcome)> {
    cases.iter().find_map(|c| {
        let (r, out) = cold_stepped(c);
        (r.iter().sum::<u64>() > runs).then(|| (c.clone(), r, out))
    })
}

fn grid_of(p: &Params) -> Vec<Params> {
    let mut cases = vec![];
    for k in [1.6, 2.2, 3.2, 5.0] {
        for io in [0.05, 0.1, 0.2, 0.4, 0.6, 0.8, 0.9] {
            cases.push(at(p, k, io));
        }
    }
    cases
}

/// The paper closure's start (the full closure's cold solve of the same
/// point, nested) is stepped one run at a time: a cold solve that gets
/// there makes more than the two runs of steps 1 and 2, never two in one
/// step, and gives what `solve_cold` gives.
#[test]
fn the_paper_closures_start_is_stepped_one_run_at_a_time() {
    let mut p = bulldozer();
    p.operation.closure = Closure::Paper;
    let (case, runs, stepped) =
        first_longer_than(&grid_of(&p), 2).expect("a paper-closure case past step 2");
    report("cold solve, paper closure's start", &runs);
    assert_eq!(runs.iter().max(), Some(&1), "runs per step {runs:?}");
    // `solve_cold` is the same machine run by the executor.
    let model = Model::new(&case);
    let mut ws = model.workspace();
    ws.budget = model.solve_budget();
    let out = solver::solve_cold(&model, slip(&case), &mut ws, &SolveOptions::default());
    assert_eq!(out.u, stepped.u);
    assert_eq!(ws.solves, runs.iter().sum::<u64>());
}

/// The homotopy in K, inside a cold solve and alone, makes one Newton run
/// a step.
#[test]
fn the_k_homotopy_is_stepped_one_run_at_a_time() {
    // At rest: at 250 cm/s the homotopy alone does not reach
    // K = 2.2, i_o = 0.3 (the ramp in speed is the cold solve's way there).
    let mut p = load_builtin("rubber_track_tractor_clay").unwrap().params;
    p.operation.outer_track_speed_cm_s = 0.0;
    let (_, runs, _) =
        first_longer_than(&grid_of(&p), 2).expect("a cold solve that reaches the homotopy");
    report("cold solve through the K homotopy", &runs);
    assert_eq!(runs.iter().max(), Some(&1), "runs per step {runs:?}");
    let q = at(&p, 2.2, 0.3);
    let model = Model::new(&q);
    let mut ws = model.workspace();
    let opts = SolveOptions::default();
    let h = KHomotopy::new(&model, 0.3, &ws);
    let s = drive(Solving::new(h, &model, &mut ws, &opts));
    s.report("K homotopy alone, K 1 -> 2.2");
    assert_eq!(s.most_runs(), 1, "runs per step {:?}", s.runs);
    assert!(s.steps() > 2, "K from 1 to 2.2 in steps: {:?}", s.runs);
    let out = s.output.expect("the homotopy reaches K = 2.2");
    assert!(out.converged());
}

/// The cold solve at a speed, through its ramp in speed from rest (the
/// tractor at i_o = 0.15 and 250 cm/s, where Newton from the static guess
/// fails): one run a step, all its runs counted, a sane point at the end.
#[test]
fn the_ramp_in_speed_is_stepped_one_run_at_a_time() {
    let p = load_builtin("rubber_track_tractor_clay").unwrap().params;
    let mut q = at(&p, 1.3, 0.15);
    q.operation.outer_track_speed_cm_s = 250.0;
    let model = Model::new(&q);
    let mut ws = model.workspace();
    let opts = SolveOptions::default();
    let s = drive(Solving::new(ColdSolve::new(0.15), &model, &mut ws, &opts));
    s.report("cold solve through the ramp in speed");
    assert_eq!(s.most_runs(), 1, "runs per step {:?}", s.runs);
    // Two starts at speed, one at rest (it converges), four ramp steps, the final run.
    assert_eq!(s.steps(), 2 + 1 + 4 + 1, "{:?}", s.runs);
    let (out, runs) = (s.output, s.runs);
    assert!(out.converged() && solver::plausible(&model, &out.u));
    assert_eq!(ws.solves, runs.iter().sum::<u64>());
}

/// A curve's tracer: one run a step, its points those of `next_point`.
#[test]
fn the_tracer_is_stepped_one_run_at_a_time() {
    let p = bulldozer();
    for k in [1.6, 3.2] {
        let s = drive(Tracer::new(&p, k, SweepVariable::OuterSlip, &slip_grid()));
        s.report(&format!("tracer, bulldozer K {k}"));
        assert_eq!(s.most_runs(), 1, "K {k}");
        let mut t = Tracer::new(&p, k, SweepVariable::OuterSlip, &slip_grid());
        let mut points = vec![];
        while let Some(q) = t.next_point() {
            points.push(q);
        }
        assert_eq!(s.items, points, "K {k}");
    }
}

/// The single solve's continuation fall-back: one run a step, and the same
/// sane point as the driver's solve.
#[test]
fn the_fallback_is_stepped_one_run_at_a_time_and_finds_the_driver_point() {
    let p = at(&bulldozer(), 2.2, 0.3);
    let s = drive(Fallback::new(&p));
    s.report("fallback, bulldozer K 2.2 i_o 0.3");
    assert_eq!(s.most_runs(), 1);
    assert!(
        s.steps() > 3,
        "the search takes several steps: {}",
        s.steps()
    );
    let found = s.output.expect("the curve passes i_o = 0.3");
    assert!(is_sane(&found));
    let direct = trackturn::solve(&p);
    let (a, b) = (found.point.unwrap(), direct.point.unwrap());
    assert!((a.turning_radius_cm - b.turning_radius_cm).abs() <= 1e-6 * b.turning_radius_cm);
}

/// The whole solve (`driver::Solve`: cold solve, continuation search,
/// profiles), cold, warm and under the app's policy: one run a step, and
/// what `solve_with` / `solve_warm` give.
#[test]
fn the_whole_solve_is_stepped_one_run_at_a_time() {
    // The tractor on clay at K = 1.3, i_o = 0.1: the cold solve fails, the
    // continuation search finds it.
    let mut p = load_builtin("rubber_track_tractor_clay").unwrap().params;
    p.operation.mode = Mode::OuterSlip(0.1);
    let opts = SolveOptions {
        profiles: true,
        ..SolveOptions::default()
    };
    let s = drive(Solve::new(&p, &opts));
    s.report("driver::Solve, tractor on clay K 1.3 i_o 0.1");
    assert_eq!(s.most_runs(), 1, "runs per step {:?}", s.runs);
    assert!(s.steps() > 5, "the search ran: {} steps", s.steps());
    assert_eq!(s.output, trackturn::solve_with(&p, &opts));
    assert!(is_sane(&s.output) && s.output.point.as_ref().unwrap().outer.profile.is_some());
    let display = drive(Solve::new(&p, &opts).with_policy(Policy::Display));
    display.report("driver::Solve, Policy::Display, same case");
    assert_eq!(display.most_runs(), 1);
    let (a, b) = (
        display.output.point.unwrap(),
        s.output.point.clone().unwrap(),
    );
    assert!((a.turning_radius_cm - b.turning_radius_cm).abs() <= 1e-6 * b.turning_radius_cm);
    // Warm from a point nearby: one run, the warm solve's answer.
    let near = at(&p, 1.3, 0.11);
    let prev = s.output.point.as_ref().unwrap();
    let w = drive(Solve::warm(&near, prev, &opts));
    w.report("driver::Solve::warm, i_o 0.1 -> 0.11");
    assert_eq!(w.most_runs(), 1);
    assert_eq!(w.output, trackturn::solve_warm(&near, prev, &opts));
}

/// The model's agreement with measured rows (`measured::Comparing`): one
/// run a step; each row's point that of a sweep over its curve's values
/// (the rows along their curves), and within 1e-6 of the row-by-row rule
/// it replaced (warm from the row before on the same K, cold where that
/// fails or there is none): the same roots but at one row.
#[test]
fn the_comparison_with_measurements_is_stepped_one_run_at_a_time() {
    use trackturn::continuation::{self, SweepSpec};
    use trackturn::measured::{self, Comparing, curves};
    let text = include_str!("data/bulldozer_measurements.csv");
    let data = measured::parse_csv(text).unwrap();
    let p = bulldozer();
    let s = drive(Comparing::new(p.clone(), &data));
    s.report("measured::Comparing, 30 rows");
    assert_eq!(s.most_runs(), 1, "runs per step {:?}", s.runs);
    assert!(s.steps() >= data.rows.len());
    let groups = curves::curves_of(&data);
    assert_eq!(groups.len(), 2, "two steering ratios");
    for curve in &groups {
        let spec = SweepSpec {
            variable: curves::CurveRows::variable(data.given),
            values: curve.values.clone(),
            steering_ratios: vec![curve.steering_ratio],
        };
        let swept = continuation::sweep(&curve.params(&p), &spec);
        let at = curves::points_at_values(&curve.values, &swept[0].points);
        for &(r, v) in &curve.rows {
            assert_eq!(s.output.points[r], at[v], "line {}", data.rows[r].line);
        }
    }
    let mut previous: Option<(f64, trackturn::OperatingPoint)> = None;
    let mut other_roots = Vec::new();
    for (row, got) in data.rows.iter().zip(&s.output.points) {
        let q = measured::row_params(&p, data.given, row);
        let warm = previous
            .as_ref()
            .filter(|(k, _)| *k == row.steering_ratio)
            .map(|(_, pt)| trackturn::solve_warm(&q, pt, &SolveOptions::default()))
            .filter(|s| s.converged());
        let sol = warm.unwrap_or_else(|| trackturn::solve(&q));
        let want = sol.converged_point().cloned().unwrap();
        previous = Some((row.steering_ratio, want.clone()));
        let got = got.as_ref().unwrap();
        let pairs = [
            (got.turning_radius_cm, want.turning_radius_cm),
            (got.inner_slip, want.inner_slip),
            (got.drawbar_pull_n, want.drawbar_pull_n),
            (got.pitch_rad, want.pitch_rad),
            (got.outer.sinkage_rear_cm, want.outer.sinkage_rear_cm),
        ];
        let same = pairs
            .iter()
            .all(|(a, b)| (a - b).abs() <= 1e-6 * b.abs().max(1e-3));
        if !same {
            eprintln!("line {}: {pairs:?}", row.line);
            other_roots.push(row.line);
        }
    }
    // The one exception, K 2.2 at i_o 0.25: the model has two steady turns
    // there, 0.017 cm apart in R and 1.2 N in T4; the sweep's is the one
    // the file's data were made on (its comment), the row-by-row rule's
    // cold solve lands on the other.
    assert_eq!(other_roots, [23], "rows on another root");
}

/// A curve over speed (the tracer with λ = V_to): one run a step, beyond
/// the limit speed too, where its cold solves ramp in speed.
#[test]
fn the_speed_tracer_is_stepped_one_run_at_a_time() {
    let p = at(&bulldozer(), 1.6, 0.2);
    let speeds: Vec<f64> = (0..=8).map(|k| k as f64 * 20.0).collect();
    let s = drive(Tracer::new(&p, 1.6, SweepVariable::Speed, &speeds));
    s.report("speed tracer, bulldozer K 1.6 i_o 0.2");
    assert_eq!(s.most_runs(), 1);
    assert!(
        s.items
            .iter()
            .any(|q| q.given == 100.0 && is_sane(&q.solution))
    );
}

/// The limit speed's search (its start solves, the continuation in speed
/// and the bisection): one run a step, and what `limit_speed` gives.
#[test]
fn the_limit_search_is_stepped_one_run_at_a_time() {
    use trackturn::limit::{LimitSearch, limit_speed};
    for (k, io, v) in [(1.6, 0.2, 3.2), (1.6, 0.2, 1000.0)] {
        let mut p = at(&bulldozer(), k, io);
        p.operation.outer_track_speed_cm_s = v;
        let s = drive(LimitSearch::new(&p));
        s.report(&format!(
            "limit speed, bulldozer K {k} i_o {io} from {v} cm/s"
        ));
        assert_eq!(s.most_runs(), 1);
        assert!(s.steps() > 10, "{} steps", s.steps());
        assert_eq!(s.output, limit_speed(&p));
        assert!(s.output.reason.located());
    }
}
