//! Where the curves' tracers run when not within the frame: the
//! [`Tracers`] a [`super::curve_set::CurveSet`] hands its curves to.
//! Natively, threads ([`Threads`], over [`super::worker::Worker`]); in the
//! browser, Web Workers (`super::web_workers`, each with its own copy of
//! the module: a page has no threads, and a worker shares no memory).
//!
//! A curve crosses to a worker as a [`TraceRequest`] (what
//! [`TraceRequest::tracer`] builds the tracer from) and comes back as its
//! points, in RON ([`encode_points`]): RON keeps NaN and the infinities, and
//! Rust's float formatting reads back to the same bits, so a curve traced
//! in a worker is the one traced in the frame, point for point (tested).

use crate::continuation::{SweepPoint, SweepVariable, Tracer};
use crate::machine;
use crate::params::Params;
use crate::solution::OperatingPoint;

/// Everything a curve's tracer is made from: the parameters, its K, the
/// swept quantity and values, the operating point it starts from (the
/// current K's curve) and the near curve's points it is re-traced from.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TraceRequest {
    pub params: Params,
    pub steering_ratio: f64,
    pub variable: SweepVariable,
    pub values: Vec<f64>,
    pub hint: Option<OperatingPoint>,
    pub seed: Option<Vec<SweepPoint>>,
}

impl TraceRequest {
    /// The tracer of this curve ([`Tracer::new`], [`Tracer::with_hint`],
    /// [`Tracer::with_seed`]).
    pub fn tracer(&self) -> Tracer {
        let mut tracer = Tracer::new(
            &self.params,
            self.steering_ratio,
            self.variable,
            &self.values,
        );
        if let Some(pt) = &self.hint {
            tracer = tracer.with_hint(pt);
        }
        if let Some(seed) = &self.seed {
            tracer = tracer.with_seed(seed);
        }
        tracer
    }

    pub fn encode(&self) -> String {
        ron::to_string(self).unwrap_or_default()
    }

    pub fn decode(text: &str) -> Result<TraceRequest, String> {
        ron::from_str(text).map_err(|e| format!("a malformed curve request ({e})"))
    }
}

/// Points as a worker sends them.
pub fn encode_points(points: &[SweepPoint]) -> String {
    ron::to_string(points).unwrap_or_default()
}

pub fn decode_points(text: &str) -> Result<Vec<SweepPoint>, String> {
    ron::from_str(text).map_err(|e| format!("the curve's points could not be read ({e})"))
}

/// A curve's tracer stepped in slices (a browser worker's job: between
/// slices the worker takes its messages, a stop among them).
pub struct SlicedTrace {
    tracer: Tracer,
    done: bool,
}

impl SlicedTrace {
    pub fn new(request: &TraceRequest) -> SlicedTrace {
        SlicedTrace {
            tracer: request.tracer(),
            done: false,
        }
    }

    /// Step until `out_of_time()` (at least one step, unless done); the
    /// points that came.
    pub fn run_for(&mut self, out_of_time: &mut dyn FnMut() -> bool) -> Vec<SweepPoint> {
        let mut points = vec![];
        if !self.done {
            let end = machine::run_within(&mut self.tracer, |p| points.push(p), out_of_time);
            self.done = end.is_some();
        }
        points
    }

    pub fn done(&self) -> bool {
        self.done
    }
}

/// What tracers running elsewhere report.
#[derive(Debug)]
pub enum TracerReport {
    /// A point of the curve `id`, in traced order.
    Point(u64, Box<SweepPoint>),
    /// The curve `id` is finished.
    Done(u64),
    /// The workers cannot go on (a browser worker failed to load or
    /// stopped): the curves go back to the frame.
    Failed(String),
}

/// Tracers running apart from the frame, by priority: the same contract
/// as [`super::worker::Worker`].
pub trait Tracers {
    /// Queue the curve `id` (it runs once `id` is wanted).
    fn submit(&mut self, id: u64, request: &TraceRequest);
    /// The ids wanted now, most wanted first; others are dropped.
    fn want(&mut self, ids: &[u64]);
    /// What came since the last call.
    fn drain(&mut self) -> Vec<TracerReport>;
    /// How many curves are traced side by side.
    fn count(&self) -> usize;
    /// For the status line: "worker threads", "Web Workers".
    fn kind(&self) -> &'static str;
}

/// Native threads tracing the curves.
#[cfg(not(target_arch = "wasm32"))]
pub struct Threads {
    worker: super::worker::Worker<Tracer>,
    threads: usize,
}

#[cfg(not(target_arch = "wasm32"))]
impl Threads {
    pub fn new(threads: usize) -> Threads {
        Threads {
            worker: super::worker::Worker::new(threads),
            threads: threads.max(1),
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Tracers for Threads {
    fn submit(&mut self, id: u64, request: &TraceRequest) {
        self.worker.submit(id, request.tracer());
    }

    fn want(&mut self, ids: &[u64]) {
        self.worker.want(ids);
    }

    fn drain(&mut self) -> Vec<TracerReport> {
        use super::worker::Report;
        self.worker
            .drain()
            .into_iter()
            .map(|r| match r {
                Report::Item(id, p) => TracerReport::Point(id, Box::new(p)),
                Report::Done(id, ()) => TracerReport::Done(id),
            })
            .collect()
    }

    fn count(&self) -> usize {
        self.threads
    }

    fn kind(&self) -> &'static str {
        "worker threads"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuation::slip_grid;

    fn request(hint: bool) -> TraceRequest {
        let params = crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params;
        let hint = hint.then(|| {
            crate::app::compute::solve_operating_point(&params, None)
                .point
                .unwrap()
        });
        TraceRequest {
            params,
            steering_ratio: 1.6,
            variable: SweepVariable::OuterSlip,
            values: slip_grid(),
            hint,
            seed: None,
        }
    }

    /// A curve traced from its request after a trip through RON, in slices
    /// of one step, its points sent through RON, is the curve traced in the
    /// frame: the same points, to the bit (what a browser worker does).
    #[test]
    fn a_curve_traced_across_the_boundary_is_the_same_curve() {
        let direct = {
            let mut t = request(true).tracer();
            let mut v = vec![];
            machine::run_to_end(&mut t, |p| v.push(p));
            v
        };
        assert!(direct.len() >= 45);
        let sent = TraceRequest::decode(&request(true).encode()).unwrap();
        assert_eq!(sent, request(true));
        let mut job = SlicedTrace::new(&sent);
        let mut got = vec![];
        let mut slices = 0;
        while !job.done() {
            let text = encode_points(&job.run_for(&mut || true));
            got.extend(decode_points(&text).unwrap());
            slices += 1;
        }
        assert!(slices > direct.len(), "one solver step a slice");
        assert_eq!(encode_points(&got), encode_points(&direct));
        assert_eq!(got.len(), direct.len());
        // Re-traced from the curve's own points (a seed) across the
        // boundary too.
        let seeded = TraceRequest {
            seed: Some(decode_points(&encode_points(&direct)).unwrap()),
            ..request(false)
        };
        let mut a = seeded.tracer();
        let mut b = TraceRequest::decode(&seeded.encode()).unwrap().tracer();
        let (mut pa, mut pb) = (vec![], vec![]);
        machine::run_to_end(&mut a, |p| pa.push(p));
        machine::run_to_end(&mut b, |p| pb.push(p));
        assert_eq!(encode_points(&pa), encode_points(&pb));
    }

    #[test]
    fn a_malformed_request_is_an_error_not_a_panic() {
        let e = TraceRequest::decode("(params: 3)").unwrap_err();
        assert!(e.contains("malformed curve request"), "{e}");
        assert!(decode_points("[(given: x)]").is_err());
    }
}
