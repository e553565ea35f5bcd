//! The app's session, without egui: the inputs' way to a result. Each
//! frame [`Session::refresh`] validates the raw preset (only if it
//! changed), re-solves the operating point if the parameters changed (one
//! Newton run in the frame, [`compute::solve_in_frame`]; the slow path,
//! [`compute::rescue`], over the next frames or on its own thread) and asks
//! the curve set for the curves of the new inputs; [`Session::work`]
//! advances the rescue and then the curves within the frame's budget.
//! Pins keep a result as a reference. Nothing runs when nothing changed.

use super::compute::{self, Curve, CurveSet, OperatingState, Pin};
use super::plots::fmt_k;
use super::speed::SpeedCurve;
use crate::driver::Solve;
use crate::machine;
use crate::params::Params;
use crate::preset::{Preset, RawPreset};
use crate::sensitivity::{self, Sensitivities};
use crate::solution::{OperatingPoint, Solution};
use web_time::Instant;

/// Time per frame the curve tracers may use, ms (a 60 Hz frame is 16.7 ms;
/// the operating-point solve and the drawing need the rest).
pub const CURVE_BUDGET_MS: f64 = 6.0;
/// Where frames are slow to draw (software WebGL, a weak GPU), the tracers
/// may use this fraction of the measured frame interval instead, up to
/// [`MAX_CURVE_BUDGET_MS`]: the curves then appear in a similar number of
/// frames, and the share of each frame left to input and drawing is kept.
pub const CURVE_BUDGET_FRACTION: f64 = 0.4;
pub const MAX_CURVE_BUDGET_MS: f64 = 40.0;

/// The curve budget for a frame interval of `dt_ms`.
pub fn curve_budget_ms(dt_ms: f64) -> f64 {
    (CURVE_BUDGET_FRACTION * dt_ms).clamp(CURVE_BUDGET_MS, MAX_CURVE_BUDGET_MS)
}

/// Most pins kept at once.
pub const MAX_PINS: usize = 4;

/// A raw preset validated by the preset's rules (the message on error).
pub fn validate(raw: &RawPreset) -> Result<Params, String> {
    Preset::try_from(raw.clone())
        .map(|p| p.params)
        .map_err(|e| e.to_string())
}

/// Inputs → validate → solve → rescue → curves → pins.
pub struct Session {
    /// The raw preset last validated, and the outcome.
    validated: Option<(RawPreset, Result<Params, String>)>,
    /// The result for the current inputs (or, if they are invalid, for the
    /// last valid ones).
    op: Option<OperatingState>,
    /// Last converged point (warm start of the next solve).
    warm: Option<OperatingPoint>,
    /// Continuation search for a sane operating point, when the fast solve
    /// gave none (spread over frames, before the curves).
    rescue: Option<Solve>,
    /// Natively ([`Session::with_worker_threads`]): the thread of the
    /// operating point's slow path, the id of the request it works on and
    /// its parameters while it is pending.
    #[cfg(not(target_arch = "wasm32"))]
    slow: Option<(super::worker::Worker<Solve>, u64, Option<Params>)>,
    curves: CurveSet,
    curves_for: Option<(Params, Vec<f64>)>,
    /// The turn against speed: its limit and its curve (after the curves).
    speed: SpeedCurve,
    pins: Vec<Pin>,
    pin_counter: usize,
    /// When the current curve computation started.
    curves_started: Option<Instant>,
    /// How long the last complete curve set took to appear, ms.
    last_curve_set_ms: Option<f64>,
    /// The raw preset of the result shown: the last one that validated
    /// (the operating state's parameters are its).
    shown_raw: Option<RawPreset>,
    /// The sensitivities of the point shown, if asked for
    /// ([`Session::update_sensitivities`]), with the inputs and the point
    /// they are for.
    sensitivity: Option<SensitivityState>,
    /// How many times the sensitivities were computed (tests: only when
    /// asked for and something changed).
    sensitivity_runs: usize,
}

/// The sensitivities of one operating point ([`crate::sensitivity`]): the
/// inputs and the point they were computed for (the cache's key), the
/// result or why there is none, and how long it took.
#[derive(Clone)]
pub struct SensitivityState {
    pub raw: RawPreset,
    pub point: OperatingPoint,
    pub result: Result<Sensitivities, String>,
    pub compute_ms: f64,
}

impl Default for Session {
    fn default() -> Self {
        Session::new()
    }
}

impl Session {
    /// A session that polls its work within frames (the browser, tests).
    pub fn new() -> Session {
        Session {
            validated: None,
            op: None,
            warm: None,
            rescue: None,
            #[cfg(not(target_arch = "wasm32"))]
            slow: None,
            curves: CurveSet::new(),
            curves_for: None,
            speed: SpeedCurve::default(),
            pins: vec![],
            pin_counter: 0,
            curves_started: None,
            last_curve_set_ms: None,
            shown_raw: None,
            sensitivity: None,
            sensitivity_runs: 0,
        }
    }

    /// Trace the curves on `threads` worker threads ([`super::tracers::Threads`])
    /// and run the operating point's slow path on a thread of its own
    /// (native only): frames then carry no curve work at all. Forgets the
    /// result, so the next [`Session::refresh`] solves again.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn with_worker_threads(self, threads: usize) -> Self {
        let mut s = self.with_curve_tracers(Box::new(super::tracers::Threads::new(threads)));
        s.slow = Some((super::worker::Worker::new(1), 0, None));
        s
    }

    /// Trace the curves on `tracers` (the browser's Web Workers; natively
    /// [`Session::with_worker_threads`] also moves the slow path). Forgets
    /// the result, so the next [`Session::refresh`] solves again.
    pub fn with_curve_tracers(mut self, tracers: Box<dyn super::tracers::Tracers>) -> Self {
        self.curves = CurveSet::on(tracers);
        self.curves_for = None;
        self.op = None;
        self
    }

    /// The raw preset of the result shown (the last inputs that validated).
    pub fn shown_raw(&self) -> Option<&RawPreset> {
        self.shown_raw.as_ref()
    }

    /// The result shown now.
    pub fn operating_state(&self) -> Option<&OperatingState> {
        self.op.as_ref()
    }

    /// The converged operating point shown now, if any.
    pub fn converged_point(&self) -> Option<&OperatingPoint> {
        self.op.as_ref().and_then(|o| o.solution.converged_point())
    }

    /// The validation error of the current inputs, if any.
    pub fn input_error(&self) -> Option<&str> {
        match &self.validated {
            Some((_, Err(e))) => Some(e),
            _ => None,
        }
    }

    /// The URL fragment of the current inputs (a share link), if valid.
    pub fn share_fragment(&self) -> Option<String> {
        match &self.validated {
            Some((raw, Ok(_))) => Some(crate::share::encode(raw)),
            _ => None,
        }
    }

    pub fn pins(&self) -> &[Pin] {
        &self.pins
    }

    /// The curve set (its curves, ghosts, progress).
    pub fn curve_set(&self) -> &CurveSet {
        &self.curves
    }

    /// The turn against speed (the limit speed and the curve).
    pub fn speed(&self) -> &SpeedCurve {
        &self.speed
    }

    /// The curves wanted now.
    pub fn curves(&self) -> Vec<&Curve> {
        self.curves.curves()
    }

    /// Curves wanted now and how many are still being computed.
    pub fn curve_progress(&self) -> (usize, usize) {
        (self.curves.curves().len(), self.curves.pending())
    }

    /// How long the last complete curve set took to appear, ms.
    pub fn last_curve_set_ms(&self) -> Option<f64> {
        self.last_curve_set_ms
    }

    /// Whether anything is left to compute (another frame is wanted).
    pub fn busy(&self) -> bool {
        self.curves.pending() > 0 || self.speed.pending() || self.searching()
    }

    /// Whether the next frame has work of its own: curves traced within
    /// the frames, the rescue, or the turn against speed (after the
    /// curves). Work on workers alone needs only a look now and then
    /// ([`super::pace::WAITING_REPAINT`]).
    pub fn works_in_frame(&self) -> bool {
        let pending = self.curves.pending() > 0;
        (pending && !self.curves.is_threaded())
            || self.rescue.is_some()
            || (!pending && self.speed.pending())
    }

    /// Whether a search for a sane operating point is running (over frames
    /// or on the slow-path thread).
    pub fn searching(&self) -> bool {
        #[cfg(not(target_arch = "wasm32"))]
        if self.slow.as_ref().is_some_and(|(_, _, p)| p.is_some()) {
            return true;
        }
        self.rescue.is_some()
    }

    /// Forget the warm start (a new preset: the last point is no guide).
    pub fn forget_warm_start(&mut self) {
        self.warm = None;
    }

    /// Validate `raw`; re-solve and re-request curves (for the steering
    /// ratios `curve_ks`) only if the parameters or the curve set changed.
    pub fn refresh(&mut self, raw: &RawPreset, curve_ks: &[f64]) {
        if self.validated.as_ref().is_none_or(|(r, _)| r != raw) {
            let outcome = validate(raw);
            if outcome.is_ok() {
                self.shown_raw = Some(raw.clone());
            }
            self.validated = Some((raw.clone(), outcome));
        }
        let Some((_, Ok(params))) = &self.validated else {
            return;
        };
        let params = params.clone();
        if self.op.as_ref().is_none_or(|o| o.params != params) {
            self.solve(params.clone());
        }
        let want = (params, curve_ks.to_vec());
        if self.curves_for.as_ref() != Some(&want) {
            let hint = self
                .op
                .as_ref()
                .filter(|o| compute::is_sane(&o.solution))
                .and_then(|o| o.solution.point.as_ref());
            self.curves
                .request(&want.0, want.0.operation.steering_ratio, &want.1, hint);
            if self.curves.pending() > 0 && self.curves_started.is_none() {
                self.curves_started = Some(Instant::now());
            }
            self.curves_for = Some(want);
        }
        if let Some(op) = &self.op {
            self.speed.request(&op.params);
        }
    }

    /// Solve `params` now and make it the result shown.
    fn solve(&mut self, params: Params) {
        let t = Instant::now();
        let solution = self.solve_now(&params);
        let solve_ms = t.elapsed().as_secs_f64() * 1e3;
        if let Some(pt) = solution.converged_point() {
            self.warm = Some(pt.clone());
        }
        self.op = Some(OperatingState {
            params,
            solution,
            solve_ms,
        });
    }

    /// Solve the operating point of a changed input within the frame: one
    /// Newton run here ([`compute::solve_in_frame`]); the slow path
    /// ([`compute::rescue`]) natively with worker threads on its thread,
    /// else over the next frames.
    fn solve_now(&mut self, params: &Params) -> Solution {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some((worker, id, pending)) = self.slow.as_mut() {
            let solution = compute::solve_in_frame(params, self.warm.as_ref());
            if compute::is_sane(&solution) {
                worker.want(&[]);
                *pending = None;
            } else {
                // The latest request only: an older one is dropped.
                *id += 1;
                worker.submit(*id, compute::rescue(params));
                worker.want(&[*id]);
                *pending = Some(params.clone());
            }
            self.rescue = None;
            return solution;
        }
        let solution = compute::solve_in_frame(params, self.warm.as_ref());
        // No sane point from one Newton run: the cold solve's fall-backs and
        // the search along the curve, one solver run at a time over frames.
        self.rescue = (!compute::is_sane(&solution)).then(|| compute::rescue(params));
        solution
    }

    /// Take the slow path's answer, if it came, for the inputs still shown.
    #[cfg(not(target_arch = "wasm32"))]
    fn collect_slow(&mut self) {
        let Some((worker, id, pending)) = self.slow.as_mut() else {
            return;
        };
        for report in worker.drain() {
            let super::worker::Report::Done(got, found) = report;
            if got != *id || pending.is_none() {
                continue;
            }
            let found = compute::rescued(found);
            let params = pending.take();
            if let (Some(solution), Some(op)) = (found, self.op.as_mut())
                && Some(&op.params) == params.as_ref()
            {
                if let Some(pt) = solution.converged_point() {
                    self.warm = Some(pt.clone());
                }
                op.solution = solution;
            }
        }
    }

    /// Advance the continuation search (if any), then the curves, within
    /// the frame budget ([`curve_budget_ms`] of the frame interval `dt_ms`).
    /// Returns the number of curve points that came in.
    pub fn work(&mut self, dt_ms: f64) -> usize {
        #[cfg(not(target_arch = "wasm32"))]
        self.collect_slow();
        let start = Instant::now();
        let budget = curve_budget_ms(dt_ms);
        let mut out_of_time = || start.elapsed().as_secs_f64() * 1e3 > budget;
        self.work_rescue(start, &mut out_of_time);
        if self.rescue.is_some() {
            return 0;
        }
        let points = self.curves.work(&mut out_of_time);
        if self.curves.pending() == 0
            && let Some(t) = self.curves_started.take()
        {
            self.last_curve_set_ms = Some(t.elapsed().as_secs_f64() * 1e3);
        }
        // The turn against speed after the curves, in the frame (its
        // points are not the curves' and not in the count). Not beside the
        // curves' workers: it took the frame's budget (frames of 18 ms
        // natively during a drag, 40 ms in the browser) and a core from the
        // workers while the figure set, what a change is looked at for, was
        // still being traced.
        if self.curves.pending() == 0 && !out_of_time() {
            self.speed.work(&mut out_of_time);
        }
        points
    }

    /// Advance the rescue; its answer replaces the result if the inputs are
    /// still those it was started for.
    fn work_rescue(&mut self, start: Instant, out_of_time: &mut dyn FnMut() -> bool) {
        let Some(rescue) = self.rescue.as_mut() else {
            return;
        };
        let Some(found) = machine::run_within(rescue, |_| {}, out_of_time) else {
            return;
        };
        let found = compute::rescued(found);
        let params = rescue.params().clone();
        self.rescue = None;
        if let Some(solution) = found
            && let Some(op) = self.op.as_mut().filter(|o| o.params == params)
        {
            self.warm = solution.point.clone();
            op.solution = solution;
            op.solve_ms += start.elapsed().as_secs_f64() * 1e3;
        }
    }

    /// Pin the current result (operating point, profiles and curves); why
    /// not, if there is nothing to pin.
    pub fn pin(&mut self) -> Result<(), String> {
        let Some((op, pt)) = self
            .op
            .as_ref()
            .and_then(|o| o.solution.converged_point().map(|p| (o, p)))
        else {
            return Err("Nothing to pin: the operating point has not converged.".into());
        };
        if self.input_error().is_some() {
            return Err("Nothing to pin: the inputs are invalid.".into());
        }
        let label = format!(
            "pin {}: K {}, i_o {:.3}",
            self.pin_counter + 1,
            fmt_k(op.params.operation.steering_ratio),
            pt.outer_slip
        );
        let pin = Pin {
            label,
            params: op.params.clone(),
            solution: op.solution.clone(),
            curves: self.curves.curves().into_iter().cloned().collect(),
        };
        self.pin_counter += 1;
        if self.pins.len() == MAX_PINS {
            self.pins.remove(0);
        }
        self.pins.push(pin);
        Ok(())
    }

    pub fn clear_pins(&mut self) {
        self.pins.clear();
    }

    /// Compute the sensitivities of the point shown if they are not those
    /// of its inputs and point already (the *Sensitivity* view calls this
    /// each frame it is shown; nothing runs when nothing changed). No
    /// converged point: nothing to compute (the view says so).
    pub fn update_sensitivities(&mut self) {
        let (Some(raw), Some(point)) = (self.shown_raw.as_ref(), self.converged_point()) else {
            return;
        };
        if self
            .sensitivity
            .as_ref()
            .is_some_and(|s| &s.raw == raw && &s.point == point)
        {
            return;
        }
        let (raw, point) = (raw.clone(), point.clone());
        let t = Instant::now();
        let result = sensitivity::sensitivities(&raw, &point);
        self.sensitivity = Some(SensitivityState {
            raw,
            point,
            result,
            compute_ms: t.elapsed().as_secs_f64() * 1e3,
        });
        self.sensitivity_runs += 1;
    }

    /// The sensitivities of the point shown now, if computed for its inputs
    /// and point ([`Session::update_sensitivities`]); never those of an
    /// earlier point.
    pub fn sensitivities(&self) -> Option<&SensitivityState> {
        let (raw, point) = (self.shown_raw.as_ref()?, self.converged_point()?);
        self.sensitivity
            .as_ref()
            .filter(|s| &s.raw == raw && &s.point == point)
    }

    /// How many times the sensitivities were computed.
    pub fn sensitivity_runs(&self) -> usize {
        self.sensitivity_runs
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_budget_follows_slow_frames_within_bounds() {
        assert_eq!(curve_budget_ms(10.0), CURVE_BUDGET_MS);
        assert!((curve_budget_ms(16.7) - 6.68).abs() < 1e-9);
        assert_eq!(curve_budget_ms(0.0), CURVE_BUDGET_MS);
        assert!((curve_budget_ms(50.0) - 20.0).abs() < 1e-12);
        assert_eq!(curve_budget_ms(1000.0), MAX_CURVE_BUDGET_MS);
    }

    fn raw() -> RawPreset {
        crate::preset::load_builtin(crate::preset::DEFAULT_PRESET)
            .unwrap()
            .to_raw()
    }

    /// Without egui: the inputs solve, the curves trace, a pin keeps them,
    /// and an invalid input keeps the last valid result.
    #[test]
    fn a_session_solves_traces_and_pins_without_a_context() {
        let mut s = Session::new();
        assert!(s.pin().is_err());
        let mut raw = raw();
        s.refresh(&raw, &[1.6]);
        assert!(s.converged_point().is_some());
        assert_eq!(s.curve_progress(), (1, 1));
        while s.busy() {
            s.work(1000.0);
        }
        assert_eq!(s.curve_progress(), (1, 0));
        assert!(s.last_curve_set_ms().is_some());
        s.pin().unwrap();
        assert_eq!(s.pins().len(), 1);
        assert!(s.pins()[0].label.starts_with("pin 1: K 1.6"));
        let before = s.operating_state().unwrap().params.clone();
        raw.vehicle.weight_n = -1.0;
        s.refresh(&raw, &[1.6]);
        assert!(s.input_error().is_some());
        assert!(s.share_fragment().is_none());
        assert_eq!(s.operating_state().unwrap().params, before);
        assert!(s.pin().is_err());
        s.clear_pins();
        assert!(s.pins().is_empty());
    }

    /// With the curves on workers, the frame leaves the turn against speed
    /// until the figure set is complete (it took the frame's budget and a
    /// core from the workers), and only looks in on the workers meanwhile.
    #[test]
    fn the_turn_against_speed_waits_for_the_curves_on_workers() {
        let mut s = Session::new().with_worker_threads(2);
        s.refresh(&raw(), &[1.6, 2.2, 3.2]);
        let mut looks = 0;
        while s.curve_progress().1 > 0 {
            assert!(
                !s.works_in_frame() || s.searching(),
                "only the workers work"
            );
            s.work(16.0);
            if s.curve_progress().1 > 0 {
                assert!(
                    s.speed().limit().is_none(),
                    "no speed work beside the curves"
                );
            }
            looks += 1;
            assert!(looks < 100_000);
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        assert!(
            s.works_in_frame(),
            "then the turn against speed, in the frames"
        );
        while s.busy() {
            s.work(16.0);
        }
        assert!(s.speed().limit().is_some());
    }
}
