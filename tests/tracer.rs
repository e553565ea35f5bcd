//! The tracer's stepping contract (issue 8, item 4; issue 20): its
//! `Machine::step` gives the points of `next_point`, in the same order,
//! and no step makes more than one
//! solver run — one Newton run or one arclength corrector run, counted by
//! the workspace (`Workspace::solves`, incremented inside `solver::newton`
//! and `continuation::step::corrector`) — and so no more residual
//! evaluations than one run with its line searches.

use trackturn::continuation::{SweepPoint, Tracer, slip_grid};
use trackturn::machine::{Machine, Step};
use trackturn::preset::{builtin, load_builtin};
use trackturn::{Mode, SweepVariable};

/// What driving a tracer by `poll` gave.
struct Polled {
    points: Vec<SweepPoint>,
    /// The most residual evaluations of one poll.
    worst_evaluations: u64,
    /// The most solver runs of one poll.
    worst_solves: u64,
    /// Polls made, and the solver runs of them all.
    polls: u64,
    solves: u64,
    /// Residual evaluations of them all.
    solves_evaluations: u64,
}

/// Drive a tracer by `poll` to the end.
fn polled(mut t: Tracer) -> Polled {
    let mut out = Polled {
        points: vec![],
        worst_evaluations: 0,
        worst_solves: 0,
        polls: 0,
        solves: 0,
        solves_evaluations: 0,
    };
    loop {
        let (evaluations, solves) = (t.workspace().evaluations, t.workspace().solves);
        let r = Machine::step(&mut t);
        out.polls += 1;
        out.worst_evaluations = out
            .worst_evaluations
            .max(t.workspace().evaluations - evaluations);
        out.worst_solves = out.worst_solves.max(t.workspace().solves - solves);
        out.solves = t.workspace().solves;
        out.solves_evaluations = t.workspace().evaluations;
        match r {
            Step::Yield(p) => out.points.push(p),
            Step::Pending => {}
            Step::Done(()) => return out,
        }
    }
}

fn curves() -> Vec<(String, trackturn::Params, f64)> {
    let bulldozer = load_builtin("model_bulldozer").unwrap().params;
    let mut out: Vec<_> = [1.6, 2.2, 3.2]
        .iter()
        .map(|&k| ("model_bulldozer".to_string(), bulldozer.clone(), k))
        .collect();
    for b in builtin() {
        let p = b.load().unwrap().params;
        let k = p.operation.steering_ratio;
        out.push((b.id.to_string(), p, k));
    }
    out
}

#[test]
fn steps_give_the_points_of_next_point() {
    for (id, p, k) in curves() {
        let mut t = Tracer::new(&p, k, SweepVariable::OuterSlip, &slip_grid());
        let mut blocking = vec![];
        while let Some(pt) = t.next_point() {
            blocking.push(pt);
        }
        let by_poll = polled(Tracer::new(&p, k, SweepVariable::OuterSlip, &slip_grid())).points;
        assert_eq!(blocking, by_poll, "{id} K {k}");
        assert!(
            blocking.len() >= slip_grid().len(),
            "{id} K {k}: every value reported"
        );
    }
}

#[test]
fn no_poll_makes_more_than_one_solver_run() {
    for (id, p, k) in curves() {
        let r = polled(Tracer::new(&p, k, SweepVariable::OuterSlip, &slip_grid()));
        println!(
            "{id} K {k}: {} polls, {} solver runs, at most {} run(s) and {} evaluations in one poll",
            r.polls, r.solves, r.worst_solves, r.worst_evaluations
        );
        assert!(
            r.worst_solves <= 1,
            "{id} K {k}: a poll made {} runs",
            r.worst_solves
        );
        // The counter counts: a curve of 45 values takes at least one run a value.
        assert!(
            r.solves >= slip_grid().len() as u64,
            "{id} K {k}: {} runs",
            r.solves
        );
        // One Newton run of up to 25 iterations with its line searches, or
        // one corrector run (the K homotopy of a cold solve is one Newton
        // run per poll too): measured worst 135 (the bulldozer's K = 2.2).
        // Before the restart loops were split (99c0c69), one poll of the
        // K = 3.2 curve made 1,496 evaluations.
        assert!(
            r.worst_evaluations <= 300,
            "{id} K {k}: a poll made {} evaluations",
            r.worst_evaluations
        );
    }
}

/// Issue 8, item 2: where the curve truly has no physical solution (the
/// bulldozer at K = 3.2 below its fold), the values are reported failed
/// with a reason that says so, not with the last Newton run's symptom.
#[test]
fn a_gap_says_that_no_solution_was_found() {
    let p = load_builtin("model_bulldozer").unwrap().params;
    let mut t = Tracer::new(&p, 3.2, SweepVariable::OuterSlip, &slip_grid());
    let mut gap = vec![];
    while let Some(pt) = t.next_point() {
        if (0.1..=0.3).contains(&pt.given) {
            gap.push(pt);
        }
    }
    assert!(gap.len() >= 10);
    for pt in &gap {
        let why = &pt.solution.report.termination;
        assert_eq!(why.code(), "not_reached", "i_o {}: {why}", pt.given);
        assert!(
            why.to_string().starts_with("no solution found here"),
            "{why}"
        );
    }
}

/// A sweep's try gives up on a plateau (issue 8: a gap must be cheap to
/// establish): Newton with `stall_window = w` stops at the first iteration
/// whose residual 2-norm is above `STALL_RATIO` times its value `w`
/// iterations before — not earlier, and with less work than the full run.
#[test]
fn a_stalled_try_stops_at_the_first_flat_stretch() {
    use trackturn::model::Model;
    use trackturn::solver::{self, STALL_RATIO, SolveOptions};
    let mut p = load_builtin("model_bulldozer").unwrap().params;
    p.operation.steering_ratio = 3.2;
    let lambda = 0.12; // in the K = 3.2 gap
    p.operation.mode = Mode::OuterSlip(lambda);
    let model = Model::new(&p);
    let guess = solver::initial_guess(&model, lambda);
    let run = |opts: &SolveOptions| {
        let mut ws = model.workspace();
        let out = solver::newton(&model, guess, lambda, &mut ws, opts);
        (out, ws.evaluations)
    };
    let full = SolveOptions {
        max_iterations: 20,
        ..SolveOptions::default()
    };
    // The 2-norm after each iteration of the full run (the run is a
    // function of its start: each prefix is the same run cut short).
    let norms: Vec<f64> = (0..=full.max_iterations)
        .map_while(|k| {
            let (out, _) = run(&SolveOptions {
                max_iterations: k,
                ..full
            });
            (out.iterations == k).then(|| out.last.expect("evaluated").f.norm())
        })
        .collect();
    let w = 5;
    let flat = (w..norms.len())
        .find(|&i| norms[i] > STALL_RATIO * norms[i - w])
        .expect("the run in the gap has a plateau");
    let (stalled, stalled_evals) = run(&SolveOptions {
        stall_window: w,
        ..full
    });
    assert_eq!(
        stalled.termination,
        trackturn::Termination::Stalled { iterations: w }
    );
    assert_eq!(stalled.iterations, flat, "norms {norms:?}");
    let (whole, whole_evals) = run(&full);
    assert!(!whole.converged(), "{:?}", whole.termination);
    assert!(whole.iterations > flat && whole_evals > stalled_evals);
}

/// A cold solve without the homotopy in K (what a curve's cold solves do
/// once one of them has failed, issue 8: a gap must be cheap to establish)
/// makes its first two runs only — the same runs as the full cold solve,
/// with the same outcome when those fail — while the full one goes on to
/// the homotopy's runs.
#[test]
fn a_cold_solve_without_the_homotopy_stops_after_its_two_newton_runs() {
    use trackturn::model::Model;
    use trackturn::solver::{ColdSolve, SolveOptions};
    let mut p = load_builtin("m113_dry_sand").unwrap().params;
    // At rest (at a speed the cheap cold solve keeps its ramp in speed).
    p.operation.outer_track_speed_cm_s = 0.0;
    p.operation.steering_ratio = 5.0;
    let lambda = 0.2; // no sane point at K = 5 here
    p.operation.mode = Mode::OuterSlip(lambda);
    let model = Model::new(&p);
    let opts = SolveOptions {
        max_iterations: 25,
        stall_window: 5,
        ..SolveOptions::default()
    };
    let run = |mut cold: ColdSolve| {
        let mut ws = model.workspace();
        loop {
            if let Some(out) = cold.step(&model, &mut ws, &opts) {
                return (out, ws.solves, ws.evaluations);
            }
        }
    };
    let (full, full_runs, full_evals) = run(ColdSolve::new(lambda));
    let (short, short_runs, short_evals) = run(ColdSolve::new(lambda).without_homotopy());
    assert!(!full.converged() && full_runs > 3, "{full_runs} runs");
    assert_eq!(short_runs, 2);
    assert!(short_evals < full_evals);
    assert_eq!(short.termination, full.termination);
    assert_eq!(short.u, full.u);
}

/// Issue 8, item 2: where the traced branch is not physical (the rubber
/// tractor at K = 1.6 rolls by 4° at low slip on the branch the curve
/// follows down from its start), the last search of the curve finds the
/// sane point a cold solve finds there, as a point of a path of its own;
/// the points and the work left unreported add up to the curve's work.
#[test]
fn the_last_search_finds_sane_points_beside_a_rolled_branch() {
    use trackturn::Mode;
    // At rest: at the preset's 250 cm/s the branch the curve follows down
    // is not the rolled one.
    let mut p = load_builtin("rubber_track_tractor_clay").unwrap().params;
    p.operation.outer_track_speed_cm_s = 0.0;
    let grid: Vec<f64> = (1..=45).map(|i| i as f64 * 0.02).collect();
    let mut t = Tracer::new(&p, 1.6, SweepVariable::OuterSlip, &grid);
    let mut points = vec![];
    while let Some(sp) = t.next_point() {
        points.push(sp);
    }
    let io = 0.1;
    let at: Vec<&SweepPoint> = points
        .iter()
        .filter(|sp| (sp.given - io).abs() < 1e-12)
        .collect();
    let rolled = at
        .iter()
        .find(|sp| sp.solution.converged() && !trackturn::continuation::is_sane(&sp.solution))
        .expect("the traced branch's point");
    let sane = at
        .iter()
        .find(|sp| trackturn::continuation::is_sane(&sp.solution))
        .expect("a sane point too");
    assert_ne!(rolled.path, sane.path);
    let mut q = p.clone();
    q.operation.steering_ratio = 1.6;
    q.operation.mode = Mode::OuterSlip(io);
    let cold = trackturn::solve(&q).point.expect("a cold solve converges");
    let found = sane.solution.point.as_ref().unwrap();
    let rel = (found.turning_radius_cm - cold.turning_radius_cm).abs() / cold.turning_radius_cm;
    assert!(
        rel < 1e-6,
        "R {} vs {}",
        found.turning_radius_cm,
        cold.turning_radius_cm
    );
    let sum: u64 = points.iter().map(|sp| sp.solution.report.evaluations).sum();
    assert_eq!(sum + t.unreported().0, t.workspace().evaluations);
}

/// The points of a tracer run to the end.
fn traced(mut t: Tracer) -> (Vec<SweepPoint>, Tracer) {
    let mut points = vec![];
    while let Some(sp) = t.next_point() {
        points.push(sp);
    }
    (points, t)
}

/// The sane points of a curve: (value, turning radius).
fn sane_radii(points: &[SweepPoint]) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter(|sp| trackturn::continuation::is_sane(&sp.solution))
        .filter_map(|sp| Some((sp.given, sp.solution.point.as_ref()?.turning_radius_cm)))
        .collect()
}

/// A curve re-traced from the curve before a small change of k1 (what the
/// app does while a soil number is dragged) has a sane point wherever the
/// curve traced afresh has one, the same one, every value reported, for
/// much less work (the figure set's three curves: measured 1,530
/// evaluations against 3,110); polled, no poll makes more than one run.
#[test]
fn a_seeded_curve_finds_what_a_fresh_trace_finds_for_less_work() {
    let p = load_builtin("model_bulldozer").unwrap().params;
    let mut q = p.clone();
    q.soil.k1 *= 1.02;
    let (mut e_fresh, mut e_seeded) = (0, 0);
    for k in [1.6, 2.2, 3.2] {
        let (before, _) = traced(Tracer::new(&p, k, SweepVariable::OuterSlip, &slip_grid()));
        let (fresh, tf) = traced(Tracer::new(&q, k, SweepVariable::OuterSlip, &slip_grid()));
        let seeded_tracer =
            Tracer::new(&q, k, SweepVariable::OuterSlip, &slip_grid()).with_seed(&before);
        let r = polled(seeded_tracer);
        assert!(
            r.worst_solves <= 1,
            "K {k}: a poll made {} runs",
            r.worst_solves
        );
        let seeded = r.points;
        let (a, b) = (sane_radii(&fresh), sane_radii(&seeded));
        assert!(a.len() >= 29, "K {k}: {} sane points traced", a.len());
        for (g, radius) in &a {
            assert!(
                b.iter()
                    .any(|(h, s)| h == g && ((s - radius) / radius).abs() < 1e-6),
                "K {k}, i_o {g}: R {radius} traced, seeded {:?}",
                b.iter().filter(|(h, _)| h == g).collect::<Vec<_>>()
            );
        }
        for g in slip_grid() {
            assert!(
                seeded.iter().any(|sp| sp.given == g),
                "K {k}: no point at {g}"
            );
        }
        e_fresh += tf.workspace().evaluations;
        e_seeded += r.solves_evaluations;
    }
    println!("{e_fresh} evaluations traced, {e_seeded} seeded");
    assert!(10 * e_seeded < 7 * e_fresh, "{e_seeded} vs {e_fresh}");
}

/// A seed with only the first ten points of a curve still gives the whole
/// curve: the last search goes on from the sane points the seed gave, so
/// every value is reached from its neighbour.
#[test]
fn a_partial_seed_gives_the_whole_curve() {
    let p = load_builtin("model_bulldozer").unwrap().params;
    let (before, _) = traced(Tracer::new(&p, 1.6, SweepVariable::OuterSlip, &slip_grid()));
    let first: Vec<SweepPoint> = before
        .iter()
        .filter(|sp| sp.given < 0.205)
        .cloned()
        .collect();
    assert_eq!(first.len(), 10);
    let (seeded, t) =
        traced(Tracer::new(&p, 1.6, SweepVariable::OuterSlip, &slip_grid()).with_seed(&first));
    let (mut a, mut b) = (sane_radii(&before), sane_radii(&seeded));
    a.sort_by(|x, y| x.0.total_cmp(&y.0));
    b.sort_by(|x, y| x.0.total_cmp(&y.0));
    assert_eq!(a.len(), slip_grid().len());
    assert_eq!(b.len(), a.len());
    for ((g, r), (h, s)) in a.iter().zip(&b) {
        assert_eq!(g, h);
        assert!(((s - r) / r).abs() < 1e-6, "i_o {g}: R {s} vs {r}");
    }
    let sum: u64 = seeded.iter().map(|sp| sp.solution.report.evaluations).sum();
    assert_eq!(sum + t.unreported().0, t.workspace().evaluations);
}

/// A branch that goes on without reaching the next grid value (here the
/// M113 at K = 3.2 with k1 1 % up, whose downward trace took 1,666
/// arclength steps without crossing a value and spent the whole curve's
/// work at i_o = 0.08, leaving 13 sane points) is given up after a few
/// dozen steps, and the curve goes on from a restart.
#[test]
fn a_trace_that_crosses_no_value_is_given_up() {
    let mut p = load_builtin("m113_dry_sand").unwrap().params;
    p.soil.k1 *= 1.01;
    let (points, t) = traced(Tracer::new(&p, 3.2, SweepVariable::OuterSlip, &slip_grid()));
    let sane = sane_radii(&points).len();
    let evaluations = t.workspace().evaluations;
    println!("{sane} sane points, {evaluations} evaluations");
    assert!(sane >= 30, "{sane} sane points");
    assert!(evaluations < 5_000, "{evaluations} evaluations");
    assert!(
        points.iter().all(|sp| !matches!(
            sp.solution.report.termination,
            trackturn::Termination::WorkBudget { .. }
        )),
        "no value runs out of the curve's work"
    );
}

/// A seeded curve whose moved first guesses lead off the seed's sane
/// branch (the M113 at K = 3.2 after k1 +5 %: the stretch 0.28–0.32 turns
/// flagged from the shifted guesses, sane from the seed's own unknowns)
/// tries those values again at the next run: still one run a poll, the
/// points of `next_point`, and the sane stretch found.
#[test]
fn a_seeded_retry_from_the_seed_itself_is_a_poll_of_its_own() {
    let p = load_builtin("m113_dry_sand").unwrap().params;
    let mut q = p.clone();
    q.soil.k1 *= 1.05;
    let (before, _) = traced(Tracer::new(&p, 3.2, SweepVariable::OuterSlip, &slip_grid()));
    let seeded = || Tracer::new(&q, 3.2, SweepVariable::OuterSlip, &slip_grid()).with_seed(&before);
    let r = polled(seeded());
    assert!(r.worst_solves <= 1, "a poll made {} runs", r.worst_solves);
    let (blocking, _) = traced(seeded());
    assert_eq!(blocking.len(), r.points.len());
    let sane = sane_radii(&r.points);
    for g in [0.28, 0.3, 0.32] {
        assert!(
            sane.iter().any(|(h, _)| (h - g).abs() < 1e-9),
            "no sane point at {g}"
        );
    }
}

/// What driving a tracer by the checked `machine::step` gave: its points,
/// the steps taken and the most solver runs of one step.
fn stepped(mut t: Tracer) -> (Vec<SweepPoint>, u64, u64) {
    use trackturn::machine::{Machine, Step, step};
    let (mut points, mut steps, mut worst) = (vec![], 0, 0);
    loop {
        let before = t.runs();
        let s = step(&mut t);
        steps += 1;
        worst = worst.max(t.runs() - before);
        assert_eq!(t.runs(), t.workspace().solves);
        match s {
            Step::Yield(p) => points.push(p),
            Step::Pending => {}
            Step::Done(()) => break,
        }
    }
    // Stepping a finished tracer gives `Done` again, with no more work.
    let runs = t.runs();
    assert_eq!(step(&mut t), Step::Done(()));
    assert_eq!(t.runs(), runs);
    (points, steps, worst)
}

/// The tracer as a `Machine` (issue 20, item 2): driven by the checked
/// `machine::step` (which fails a debug assertion on a step of more than
/// one run), fresh, seeded and with a hint, on curves with restarts,
/// gaps, a last search and a given-up trace, each step makes at most one
/// solver run, and the points are those of `next_point`.
#[test]
fn the_tracer_as_a_machine_makes_one_run_a_step_and_the_points_of_next_point() {
    let bulldozer = load_builtin("model_bulldozer").unwrap().params;
    let m113 = load_builtin("m113_dry_sand").unwrap().params;
    let rubber = load_builtin("rubber_track_tractor_clay").unwrap().params;
    let mut m113_up = m113.clone();
    m113_up.soil.k1 *= 1.01;
    let mut bulldozer_up = bulldozer.clone();
    bulldozer_up.soil.k1 *= 1.02;
    let grid = slip_grid();
    let fresh = |p: &trackturn::Params, k: f64| Tracer::new(p, k, SweepVariable::OuterSlip, &grid);
    let mut cases: Vec<(String, Box<dyn Fn() -> Tracer>)> = vec![];
    for (id, p, k) in [
        ("model_bulldozer", &bulldozer, 1.6),
        ("model_bulldozer", &bulldozer, 3.2),
        ("m113 k1 +1 %", &m113_up, 3.2),
        ("rubber_track_tractor_clay", &rubber, 1.6),
    ] {
        let p = p.clone();
        let g = grid.clone();
        cases.push((
            format!("fresh {id} K {k}"),
            Box::new(move || Tracer::new(&p, k, SweepVariable::OuterSlip, &g)),
        ));
    }
    for k in [2.2, 3.2] {
        let (before, _) = traced(fresh(&bulldozer, k));
        let (q, g) = (bulldozer_up.clone(), grid.clone());
        cases.push((
            format!("seeded model_bulldozer k1 +2 % K {k}"),
            Box::new(move || Tracer::new(&q, k, SweepVariable::OuterSlip, &g).with_seed(&before)),
        ));
    }
    let mut near = bulldozer_up.clone();
    near.operation.steering_ratio = 1.6;
    near.operation.mode = trackturn::Mode::OuterSlip(0.3);
    let hint = trackturn::solve(&near)
        .point
        .expect("a cold solve converges");
    let (p, g) = (bulldozer.clone(), grid.clone());
    cases.push((
        "hinted model_bulldozer K 1.6".to_string(),
        Box::new(move || Tracer::new(&p, 1.6, SweepVariable::OuterSlip, &g).with_hint(&hint)),
    ));
    for (name, make) in &cases {
        let (points, steps, worst) = stepped(make());
        let (blocking, _) = traced(make());
        println!(
            "{name}: {steps} steps, {} points, at most {worst} run(s) in one step",
            points.len()
        );
        assert!(worst <= 1, "{name}: a step made {worst} runs");
        // Compared as printed: a failed point's numbers are NaN, which is
        // not equal to itself.
        assert_eq!(format!("{points:?}"), format!("{blocking:?}"), "{name}");
        assert!(points.len() >= grid.len(), "{name}: every value reported");
    }
}

#[test]
fn an_observed_sweep_reports_every_point_and_curve_and_returns_the_same_curves() {
    use trackturn::{SweepProgress, SweepSpec, sweep, sweep_observed};
    let base = load_builtin("model_bulldozer").unwrap().params;
    let spec = SweepSpec {
        variable: SweepVariable::OuterSlip,
        values: (1..=9).map(|k| k as f64 * 0.1).collect(),
        steering_ratios: vec![1.6, 3.2],
    };
    let mut reports: Vec<SweepProgress> = vec![];
    let observed = sweep_observed(&base, &spec, &mut |p| reports.push(p));
    assert_eq!(observed, sweep(&base, &spec));
    let points: usize = observed.iter().map(|c| c.points.len()).sum();
    assert!(points >= 2 * spec.values.len(), "{points} points");
    assert_eq!(reports.len(), points + observed.len());
    // The report at each curve's end counts that curve's points; the
    // curves done go up by one there and nowhere else.
    let counts: Vec<(usize, usize)> = reports
        .windows(2)
        .filter(|w| w[1].curves_done != w[0].curves_done)
        .map(|w| (w[1].curves_done, w[1].points))
        .collect();
    let want: Vec<(usize, usize)> = observed
        .iter()
        .enumerate()
        .map(|(i, c)| (i + 1, c.points.len()))
        .collect();
    assert!(reports.iter().all(|p| p.curves == 2));
    assert!(
        reports
            .windows(2)
            .all(|w| w[1].curves_done >= w[0].curves_done)
    );
    assert_eq!(counts, want);
}
