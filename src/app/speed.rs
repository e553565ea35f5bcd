//! The turn against speed (MODEL.md §8a), for the *Curves vs speed* view
//! and the numbers panel: the limit speed of the current case
//! ([`LimitSearch`]) and then the case's curve over the outer track's speed
//! from rest to a little past the limit ([`Tracer`] over
//! [`SweepVariable::Speed`]), both stepped within the frame's budget
//! ([`machine::run_within`]). No egui here: the session owns it, the
//! plots read it.
//!
//! The curve belongs to the case without its speed: dragging the speed
//! moves the operating point along it and re-traces nothing; any other
//! input starts both again.

use super::compute::Curve;
use crate::continuation::{SweepVariable, Tracer};
use crate::limit::{LimitSearch, LimitSpeed};
use crate::machine;
use crate::params::Params;

/// Speeds of the curve (rest included).
pub const CURVE_POINTS: usize = 40;

/// The curve's top, past a located limit speed: this much faster.
const PAST_LIMIT: f64 = 1.15;

/// The top of the speed slider for a vehicle of `weight`, N, cm/s (also
/// the curve's top where no limit is found below it): lab models (the
/// paper's 582 N bulldozer) and real vehicles differ in speed by a factor
/// of 100.
pub fn slider_top_cm_s(weight: f64) -> f64 {
    if weight < 10_000.0 {
        250.0
    } else {
        40.0 / crate::units::KM_H_PER_CM_S
    }
}

/// The case's turn against speed: its limit and its curve.
#[derive(Default)]
pub struct SpeedCurve {
    /// The case (its speed set to 0) that the curve and limit belong to.
    key: Option<Params>,
    limit_search: Option<LimitSearch>,
    limit: Option<LimitSpeed>,
    tracer: Option<Tracer>,
    /// The curve (its points' `given` is the speed, cm/s).
    curve: Curve,
    /// The speeds traced, cm/s.
    grid: Vec<f64>,
}

/// The case without its speed (what the curve depends on).
fn key_of(params: &Params) -> Params {
    let mut p = params.clone();
    p.operation.outer_track_speed_cm_s = 0.0;
    p
}

impl SpeedCurve {
    /// Ask for the turn of `params`: kept if only the speed changed, else
    /// started again (the limit first).
    pub fn request(&mut self, params: &Params) {
        let key = key_of(params);
        if self.key.as_ref() == Some(&key) {
            return;
        }
        *self = SpeedCurve {
            // From rest: a search started past the limit spends its start
            // solve's fall-backs there (241 runs instead of 14).
            limit_search: Some(LimitSearch::new(&key)),
            key: Some(key),
            ..SpeedCurve::default()
        };
    }

    /// Advance the limit search, then the curve, until `out_of_time`;
    /// returns the points that came in.
    pub fn work(&mut self, out_of_time: &mut dyn FnMut() -> bool) -> usize {
        if let Some(search) = self.limit_search.as_mut() {
            let Some(limit) = machine::run_within(search, |_| {}, out_of_time) else {
                return 0;
            };
            self.limit_search = None;
            self.start_curve(&limit);
            self.limit = Some(limit);
            if out_of_time() {
                return 0;
            }
        }
        let Some(tracer) = self.tracer.as_mut() else {
            return 0;
        };
        let before = self.curve.points.len();
        let points = &mut self.curve.points;
        if machine::run_within(tracer, |p| points.push(p), out_of_time).is_some() {
            self.tracer = None;
            self.curve.done = true;
        }
        self.curve.points.len() - before
    }

    /// The tracer over [`CURVE_POINTS`] speeds from rest to a little past
    /// the limit (or to the slider's top where none was found below it).
    fn start_curve(&mut self, limit: &LimitSpeed) {
        let Some(base) = self.key.as_ref() else {
            return;
        };
        let top = match limit.limit_speed_cm_s {
            Some(v) if limit.reason.located() => PAST_LIMIT * v,
            _ => slider_top_cm_s(base.vehicle.weight_n),
        };
        self.grid = (0..CURVE_POINTS)
            .map(|i| top * i as f64 / (CURVE_POINTS - 1) as f64)
            .collect();
        let k = base.operation.steering_ratio;
        self.curve.steering_ratio = k;
        self.tracer = Some(Tracer::new(base, k, SweepVariable::Speed, &self.grid));
    }

    /// The limit speed, once found.
    pub fn limit(&self) -> Option<&LimitSpeed> {
        self.limit.as_ref()
    }

    /// The curve so far, in traced order (its points' `given` is the
    /// speed, cm/s).
    pub fn curve(&self) -> &Curve {
        &self.curve
    }

    /// The curve's points so far.
    pub fn points(&self) -> &[crate::continuation::SweepPoint] {
        &self.curve.points
    }

    /// The speeds of the curve, cm/s (empty until the limit is found).
    pub fn grid(&self) -> &[f64] {
        &self.grid
    }

    /// Whether the limit or the curve is still being worked out.
    pub fn pending(&self) -> bool {
        self.limit_search.is_some() || self.tracer.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset::load_builtin;

    fn run(c: &mut SpeedCurve) {
        while c.pending() {
            c.work(&mut || true);
        }
    }

    /// The limit, then the curve from rest past it; the speed alone keeps
    /// both, another input starts again.
    #[test]
    fn the_curve_runs_past_the_limit_and_is_kept_while_only_the_speed_moves() {
        let mut p = load_builtin("model_bulldozer").unwrap().params;
        let mut c = SpeedCurve::default();
        c.request(&p);
        assert!(c.pending() && c.limit().is_none());
        run(&mut c);
        let limit = c.limit().unwrap().limit_speed_cm_s.unwrap();
        assert!(c.limit().unwrap().reason.located());
        assert_eq!(c.grid().len(), CURVE_POINTS);
        assert_eq!(c.grid()[0], 0.0);
        assert!((c.grid()[CURVE_POINTS - 1] - PAST_LIMIT * limit).abs() < 1e-9);
        let sane_below = c
            .points()
            .iter()
            .filter(|q| q.given < limit && crate::continuation::is_sane(&q.solution))
            .count();
        assert!(
            sane_below >= CURVE_POINTS * 3 / 4,
            "{sane_below} sane points below the limit"
        );
        assert!(
            c.points()
                .iter()
                .filter(|q| q.given > limit + 0.5)
                .all(|q| !crate::continuation::is_sane(&q.solution)),
            "no sane point past the limit"
        );
        let n = c.points().len();
        p.operation.outer_track_speed_cm_s = 50.0;
        c.request(&p);
        assert!(
            !c.pending() && c.points().len() == n,
            "the speed alone keeps the curve"
        );
        p.operation.steering_ratio = 2.2;
        c.request(&p);
        assert!(c.pending() && c.points().is_empty(), "K starts again");
    }
}
