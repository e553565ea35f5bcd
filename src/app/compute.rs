//! The app's computations, separate from drawing: the operating point
//! (re-solved in the frame an input changes, warm started from the last
//! converged point) and the curve set (one [`Tracer`] per steering ratio,
//! advanced a few points per frame within a time budget, cached by the
//! parameters it depends on).
//!
//! Nothing here touches egui; the budget is a closure the caller gives, so
//! the same code runs in a native window, in the browser and in tests.

pub use crate::continuation::is_sane;
use crate::driver::{Policy, Solve};
use crate::machine;
use crate::params::Params;
use crate::solution::{OperatingPoint, Solution};
use crate::solver::SolveOptions;

/// Solver options of the operating point: profiles for the views; the
/// continuation fall-back only when the fast paths fail.
const FAST: SolveOptions = SolveOptions {
    profiles: true,
    tolerance: 1e-10,
    max_iterations: 60,
    continuation: false,
    stall_window: 0,
    min_step: crate::solver::MIN_STEP,
    warm_spans: true,
};

/// The frame's one Newton run: a slider step converges in 3–5 iterations
/// from the previous point; a run that needs more is left to the slow path
/// (a failing 60-iteration run cost a frame 100 ms, K = 3.4 in the gap).
/// It gives up as early as a sweep's try does (a stall, a line search
/// below 1e-3 of the step): what it leaves goes to the slow path anyway.
const IN_FRAME: SolveOptions = SolveOptions {
    max_iterations: 15,
    stall_window: 5,
    min_step: crate::solver::TRY_MIN_STEP,
    ..FAST
};

/// The operating point in one Newton run (at most 15 iterations), for a
/// frame that must not wait:
/// from `previous` (a slider step) when there is one, else from the static
/// guess. What it cannot solve sanely goes to the slow path, [`rescue`].
pub fn solve_in_frame(params: &Params, previous: Option<&OperatingPoint>) -> Solution {
    let model = crate::model::Model::new(params);
    let (_, lambda) = crate::model::Given::of(params.operation.mode);
    let mut ws = model.workspace();
    ws.budget = model.solve_budget();
    let out = match previous {
        Some(prev) => {
            let guess = crate::solver::unknowns_from(&model, prev);
            crate::solver::newton(&model, guess, lambda, &mut ws, &IN_FRAME)
        }
        None => {
            let guess = crate::solver::initial_guess(&model, lambda);
            crate::solver::newton(&model, guess, lambda, &mut ws, &IN_FRAME)
        }
    };
    crate::solver::finish(&model, lambda, out, &mut ws, &FAST)
}

/// Solver options of the operating point's slow path: [`FAST`]'s, with
/// the continuation search.
const SLOW: SolveOptions = SolveOptions {
    continuation: true,
    ..FAST
};

/// The operating point's slow path, one solver run per step: the core's
/// [`Solve`] (the whole cold solve, then the continuation search along the
/// curve, then a Newton run at the point found for the views' profiles)
/// under [`Policy::Display`] (only a sane point ends it early; the search
/// gets a curve's budget). Stepped over frames in the browser, on its own
/// thread natively ([`super::worker::Worker`]).
pub fn rescue(params: &Params) -> Solve {
    Solve::new(params, &SLOW).with_policy(Policy::Display)
}

/// What the slow path's outcome shows: a converged point (sane, or the
/// best flagged one), else nothing (the frame's result stays).
pub fn rescued(found: Solution) -> Option<Solution> {
    found.converged().then_some(found)
}

/// Solve the operating point to the end, as the app does over frames: the
/// frame's Newton run and, if it gives no sane point, the [`rescue`]
/// (blocking; tests and tools).
pub fn solve_operating_point(params: &Params, previous: Option<&OperatingPoint>) -> Solution {
    let first = solve_in_frame(params, previous);
    if is_sane(&first) {
        return first;
    }
    let found = rescued(machine::run_to_end(&mut rescue(params), |_| {}));
    match found {
        Some(s) if is_sane(&s) || !first.converged() => s,
        _ => first,
    }
}

/// The result shown for the current inputs.
#[derive(Debug, Clone)]
pub struct OperatingState {
    /// The parameters solved.
    pub params: Params,
    pub solution: Solution,
    /// Wall time of the solve, ms.
    pub solve_ms: f64,
}

pub use super::curve_set::{Curve, CurveSet};

/// A result kept for comparison: the parameters, the operating point and a
/// copy of the curves as they were when pinned.
#[derive(Debug, Clone)]
pub struct Pin {
    pub label: String,
    pub params: Params,
    pub solution: Solution,
    pub curves: Vec<Curve>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Mode;
    use crate::preset::load_builtin;

    fn base() -> Params {
        load_builtin("model_bulldozer").unwrap().params
    }

    #[test]
    fn the_slow_path_finds_what_the_blocking_solve_finds() {
        let mut p = base();
        p.operation.steering_ratio = 2.2;
        p.operation.mode = Mode::OuterSlip(0.3);
        let found = rescued(machine::run_to_end(&mut rescue(&p), |_| {}));
        let found = found.expect("a sane point");
        assert!(is_sane(&found));
        let direct = crate::solve(&p).point.unwrap();
        let pt = found.point.as_ref().unwrap();
        assert!((pt.turning_radius_cm - direct.turning_radius_cm).abs() < 1e-6);
    }

    #[test]
    fn the_slow_path_runs_on_its_worker_and_only_the_latest_request_answers() {
        use super::super::worker::{Report, Worker};
        let worker: Worker<Solve> = Worker::new(1);
        // A case the cold solve cannot settle sanely (a long search),
        // replaced by a newer request before it ends.
        let mut q = base();
        q.operation.steering_ratio = 3.2;
        q.operation.mode = Mode::OuterSlip(0.2);
        assert!(!is_sane(&crate::solve_with(&q, &FAST)), "pick another case");
        let mut p = base();
        p.operation.steering_ratio = 2.2;
        worker.submit(1, rescue(&q));
        worker.want(&[1]);
        worker.submit(2, rescue(&p));
        worker.want(&[2]);
        let start = std::time::Instant::now();
        let mut answered = vec![];
        let got = loop {
            for r in worker.drain() {
                let Report::Done(id, _) = r;
                answered.push(id);
            }
            if answered.contains(&2) {
                break answered;
            }
            assert!(start.elapsed().as_secs() < 60);
            std::thread::sleep(std::time::Duration::from_millis(2));
        };
        assert_eq!(got, vec![2], "the replaced request never answers");
    }

    #[test]
    fn rescue_finds_the_same_point_as_the_blocking_driver() {
        // The tractor on clay at K = 1.3, i_o = 0.1: Newton from the static
        // guess and the K homotopy fail, the continuation search finds it
        // (tests/physics.rs), one solver run per frame here.
        let mut p = load_builtin("rubber_track_tractor_clay").unwrap().params;
        p.operation.mode = Mode::OuterSlip(0.1);
        let mut slow = rescue(&p);
        let mut frames = 0;
        let found = loop {
            frames += 1;
            if let Some(found) = machine::run_within(&mut slow, |_| {}, &mut || true) {
                break found;
            }
        };
        assert!(frames > 3, "spread over frames: {frames}");
        let found = rescued(found).expect("sane point on the curve");
        let direct = crate::solve(&p);
        let (a, b) = (found.point.unwrap(), direct.point.unwrap());
        assert!((a.turning_radius_cm - b.turning_radius_cm).abs() < 1e-6);
        assert!(a.outer.profile.is_some());
    }

    #[test]
    fn warm_operating_point_matches_cold() {
        // At rest: at 3.2 cm/s (the paper's speed), K = 1.7 has two roots 0.1 %
        // apart in R (57.81 and 57.87 cm, the outer track's first span
        // deflected 0.726 or 0.730 cm); the cold solve finds the second
        // from 2 cm/s up, the warm one the first (continuous with 0 cm/s).
        let mut p = base();
        p.operation.outer_track_speed_cm_s = 0.0;
        let cold = solve_operating_point(&p, None);
        let mut q = p.clone();
        q.operation.steering_ratio = 1.7;
        let prev = cold.point.as_ref().unwrap();
        let warm = solve_operating_point(&q, Some(prev));
        let cold2 = solve_operating_point(&q, None);
        let (a, b) = (warm.point.unwrap(), cold2.point.unwrap());
        assert!((a.turning_radius_cm - b.turning_radius_cm).abs() < 1e-6);
        assert!(a.outer.profile.is_some(), "profiles for the views");
    }
}
