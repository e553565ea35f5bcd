//! The curve set: one [`Tracer`] per steering ratio (the current K first,
//! then the set's), cached by the parameters each curve depends on, re-traced
//! from a near curve's points, and stepped within the frame's budget
//! ([`machine::run_within`]) or on workers ([`super::tracers`]: native
//! threads, the browser's Web Workers). Nothing here touches egui.

use crate::continuation::{SweepPoint, SweepVariable, Tracer, slip_grid};
use crate::machine;
use crate::params::{Mode, Params};
use crate::solution::OperatingPoint;
use crate::solver::{Unphysical, unphysical};

use super::tracers::{TraceRequest, TracerReport, Tracers};

/// One curve of the set: a steering ratio and its points in traced order.
#[derive(Debug, Clone, Default)]
pub struct Curve {
    pub steering_ratio: f64,
    pub points: Vec<SweepPoint>,
    /// The tracer has finished.
    pub done: bool,
}

impl Curve {
    /// Converged points as polylines: one per stretch of the traced path
    /// without a gap (a failed value or a restart), each with what makes
    /// its points non-physical, if anything (MODEL.md §10 check: the first
    /// finding's [`Unphysical::reason`], for a contact length `D`). A
    /// stretch of such points, e.g. a rolled-over branch beyond a fold, is
    /// its own polyline, split where the reason changes, and shares its end
    /// point with its neighbour so the path stays joined.
    pub fn segments(
        &self,
        contact_length_cm: f64,
        f: impl Fn(&OperatingPoint) -> f64,
    ) -> Vec<(Option<&'static str>, Vec<[f64; 2]>)> {
        self.segments_by(contact_length_cm, |_, pt| pt.outer_slip, f)
    }

    /// [`Curve::segments`] with the abscissa `x` of a point (its swept
    /// value and its operating point): the speed of a curve against speed.
    pub fn segments_by(
        &self,
        contact_length_cm: f64,
        x: impl Fn(f64, &OperatingPoint) -> f64,
        f: impl Fn(&OperatingPoint) -> f64,
    ) -> Vec<(Option<&'static str>, Vec<[f64; 2]>)> {
        self.segments_indexed(contact_length_cm, x, |_, pt| f(pt))
    }

    /// [`Curve::segments_by`] with the ordinate of a point from its index
    /// in `points` too (an uncertainty band's edge, [`super::bands`]).
    pub fn segments_indexed(
        &self,
        contact_length_cm: f64,
        x: impl Fn(f64, &OperatingPoint) -> f64,
        f: impl Fn(usize, &OperatingPoint) -> f64,
    ) -> Vec<(Option<&'static str>, Vec<[f64; 2]>)> {
        let mut out: Vec<(Option<&'static str>, Vec<[f64; 2]>)> = vec![];
        let mut current: Vec<[f64; 2]> = vec![];
        let mut current_sane: Option<&'static str> = None;
        let mut last_path = None;
        for (i, p) in self.points.iter().enumerate() {
            let point = p.solution.converged_point();
            let joined = last_path == Some(p.path);
            match point {
                Some(pt) => {
                    let y = f(i, pt);
                    let xy = [x(p.given, pt), y];
                    let sane = (!pt.warnings.is_empty()).then(|| {
                        unphysical(contact_length_cm, pt)
                            .first()
                            .map_or("not physical", Unphysical::reason)
                    });
                    if !joined && !current.is_empty() {
                        out.push((current_sane, std::mem::take(&mut current)));
                    } else if joined && sane != current_sane && !current.is_empty() {
                        let last = *current.last().expect("not empty");
                        out.push((current_sane, std::mem::take(&mut current)));
                        current.push(last);
                    }
                    current_sane = sane;
                    if y.is_finite() {
                        current.push(xy);
                    }
                    last_path = Some(p.path);
                }
                None => {
                    if !current.is_empty() {
                        out.push((current_sane, std::mem::take(&mut current)));
                    }
                    last_path = None;
                }
            }
        }
        if !current.is_empty() {
            out.push((current_sane, current));
        }
        out
    }
}

/// Largest relative change of K or of any editable number for which a
/// curve is re-traced from another ([`CurveSet::seed_for`]); a larger
/// change (another preset) traces it afresh.
const SEED_CHANGE: f64 = 0.25;

/// Whether `b` differs from `a` only in editable numbers ([`super::fields`])
/// and each by at most [`SEED_CHANGE`] relative (K and the operating point
/// aside).
fn near(a: &Params, b: &Params) -> bool {
    let raw = |p: &Params| {
        let mut q = p.clone();
        q.operation.mode = Mode::OuterSlip(0.0);
        crate::preset::Preset {
            name: String::new(),
            description: String::new(),
            params: q,
        }
        .to_raw()
    };
    let (mut ra, mut rb) = (raw(a), raw(b));
    for table in super::fields::all_tables() {
        for f in table {
            let (x, y) = (*(f.get)(&mut ra), *(f.get)(&mut rb));
            let scale = x.abs().max(y.abs());
            if scale > 0.0 && (x - y).abs() > SEED_CHANGE * scale {
                return false;
            }
            *(f.get)(&mut ra) = y;
        }
    }
    ra.operation.steering_ratio = rb.operation.steering_ratio;
    ra == rb
}

/// Whether two points at the same value of nearby parameters lie on the
/// same branch of their curves: turning radius and drawbar pull within
/// 10 % (of the larger; for the pull at least of the tracks' normal load).
fn same_branch(a: &OperatingPoint, b: &OperatingPoint) -> bool {
    let close = |x: f64, y: f64, floor: f64| (x - y).abs() <= 0.1 * x.abs().max(y.abs()).max(floor);
    let load = a.outer.normal_force_n.abs() + a.inner.normal_force_n.abs();
    close(a.turning_radius_cm, b.turning_radius_cm, 0.0)
        && close(a.drawbar_pull_n, b.drawbar_pull_n, load)
}

/// The cache key of a curve: everything it depends on (the parameters with
/// the operating value removed, and its own K).
fn curve_key(params: &Params, k: f64) -> String {
    let mut p = params.clone();
    p.operation.steering_ratio = k;
    p.operation.mode = Mode::OuterSlip(0.0);
    format!("{p:?}")
}

struct Entry {
    key: String,
    /// The parameters of the curve (its K and the operating value aside).
    params: Params,
    /// The id of the curve's tracer on the workers.
    id: u64,
    /// What the curve's tracer was made from, while the workers trace it
    /// (if they fail, the frame traces it again from this).
    request: Option<TraceRequest>,
    curve: Curve,
    /// The tracer, until the curve is finished (its points go to `curve`
    /// as they come).
    tracer: Option<Tracer>,
    /// Last time (request counter) the entry was wanted.
    used: u64,
}

/// The curves for a set of steering ratios plus the current K, computed a
/// few points at a time and kept in a small cache (dragging a slider back
/// reuses finished curves).
///
/// (A coarse-then-fine scheme was tried and measured: tracing a 12-point
/// grid costs about as much as the 45-point one, because the continuation's
/// step length, not the grid, sets the work; it doubled the time to the
/// full set, so curves are traced once.)
pub struct CurveSet {
    entries: Vec<Entry>,
    /// Keys wanted now, in priority order (the current K first).
    wanted: Vec<String>,
    tick: u64,
    /// The last finished curve of the current-K slot, shown faded while
    /// the slot's new curve is traced (a K being dragged).
    previous_current: Option<Curve>,
    /// The last finished curve of each K of the set, shown faded while
    /// that K's new curve is traced (a soil or vehicle number being dragged).
    previous_set: Vec<Curve>,
    /// The newest request made while the curves of the one before were
    /// still being traced for nearby parameters (a drag): it starts when
    /// they are done, seeded from them ([`CurveSet::request`]).
    deferred: Option<Deferred>,
    /// Sets of wanted curves completed ([`CurveSet::completed_sets`]).
    completed_sets: usize,
    /// Optionally, the workers that trace the curves (native threads or
    /// the browser's Web Workers; then [`CurveSet::work`] only collects
    /// their points).
    worker: Option<Box<dyn Tracers>>,
    next_id: u64,
}

/// A request waiting for the curves being traced ([`CurveSet::deferred`]).
struct Deferred {
    params: Params,
    current_k: f64,
    set_ks: Vec<f64>,
    hint: Option<OperatingPoint>,
}

/// Finished curves kept beyond those wanted now.
const CACHE_EXTRA: usize = 24;

impl Default for CurveSet {
    fn default() -> Self {
        Self::new()
    }
}

impl CurveSet {
    pub fn new() -> CurveSet {
        CurveSet {
            entries: vec![],
            wanted: vec![],
            tick: 0,
            previous_current: None,
            previous_set: vec![],
            deferred: None,
            completed_sets: 0,
            worker: None,
            next_id: 0,
        }
    }

    /// A curve set whose tracers run on `threads` worker threads (native
    /// only): no frame waits for a solver run, and the curves of the set
    /// are traced side by side.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn threaded(threads: usize) -> CurveSet {
        CurveSet::on(Box::new(super::tracers::Threads::new(threads)))
    }

    /// A curve set whose tracers run on `tracers` (threads, Web Workers).
    pub fn on(tracers: Box<dyn Tracers>) -> CurveSet {
        CurveSet {
            worker: Some(tracers),
            ..CurveSet::new()
        }
    }

    /// Whether the tracers run apart from the frame.
    pub fn is_threaded(&self) -> bool {
        self.worker.is_some()
    }

    /// Where the tracers run and how many side by side, if not in the
    /// frame: ("Web Workers", 2).
    pub fn workers(&self) -> Option<(&'static str, usize)> {
        self.worker.as_ref().map(|w| (w.kind(), w.count()))
    }

    /// Hand a new curve to the workers (`None` back, the request kept for a
    /// fall-back) or make its tracer here.
    fn place(&mut self, id: u64, request: TraceRequest) -> (Option<Tracer>, Option<TraceRequest>) {
        match &mut self.worker {
            Some(w) => {
                w.submit(id, &request);
                (None, Some(request))
            }
            None => (Some(request.tracer()), None),
        }
    }

    /// Ask for the curves of `params` at `current_k` (first) and each of
    /// `set_ks`. Curves already computed or in progress are kept; tracers
    /// of curves no longer wanted are dropped (their partial points too).
    /// `hint`, the converged operating point of `params`, starts the current
    /// K's curve without cold solves.
    ///
    /// While the curves of the request before are still being traced for
    /// parameters near these ([`near`]: a slider being dragged), a request
    /// that needs new curves waits for them instead ([`Deferred`]; a newer
    /// one replaces it): so during a drag each set of curves is finished
    /// and drawn as it comes, then the newest value's is traced from it,
    /// rather than every frame's value dropping the last frame's before it
    /// ends (issue 24: curves that follow the hand).
    pub fn request(
        &mut self,
        params: &Params,
        current_k: f64,
        set_ks: &[f64],
        hint: Option<&OperatingPoint>,
    ) {
        if self.waits_for_traced(params, current_k, set_ks) {
            self.deferred = Some(Deferred {
                params: params.clone(),
                current_k,
                set_ks: set_ks.to_vec(),
                hint: hint.cloned(),
            });
            return;
        }
        self.deferred = None;
        self.request_now(params, current_k, set_ks, hint);
    }

    /// The curve keys of a request: the current K first, then the set's.
    fn keys_of(params: &Params, current_k: f64, set_ks: &[f64]) -> Vec<(f64, String)> {
        let mut ks = vec![current_k];
        for &k in set_ks {
            if !ks.iter().any(|&q| (q - k).abs() < 1e-9) {
                ks.push(k);
            }
        }
        ks.into_iter().map(|k| (k, curve_key(params, k))).collect()
    }

    /// Whether a request should wait ([`CurveSet::request`]): some wanted
    /// curve is still being traced, every one being traced is for
    /// parameters near `params`, and the request needs a curve not cached.
    fn waits_for_traced(&self, params: &Params, current_k: f64, set_ks: &[f64]) -> bool {
        let tracing: Vec<&Entry> = self
            .wanted
            .iter()
            .filter_map(|k| self.entries.iter().find(|e| &e.key == k))
            .filter(|e| !e.curve.done)
            .collect();
        let cached = |key: &String| self.entries.iter().any(|e| &e.key == key);
        !tracing.is_empty()
            && tracing.iter().all(|e| near(&e.params, params))
            && !Self::keys_of(params, current_k, set_ks)
                .iter()
                .all(|(_, key)| cached(key))
    }

    /// Start the deferred request once the curves it waited for are done.
    fn start_deferred(&mut self) {
        if self.pending() > 0 {
            return;
        }
        if let Some(d) = self.deferred.take() {
            self.request_now(&d.params, d.current_k, &d.set_ks, d.hint.as_ref());
        }
    }

    /// [`CurveSet::request`] at once.
    fn request_now(
        &mut self,
        params: &Params,
        current_k: f64,
        set_ks: &[f64],
        hint: Option<&OperatingPoint>,
    ) {
        self.keep_ghosts();
        self.tick += 1;
        self.wanted.clear();
        for (k, key) in Self::keys_of(params, current_k, set_ks) {
            match self.entries.iter_mut().find(|e| e.key == key) {
                Some(e) => e.used = self.tick,
                None => self.begin_curve(params, k, key.clone(), hint),
            }
            self.wanted.push(key);
        }
        self.evict();
        self.want_on_workers();
    }

    /// Remember the finished curves being replaced (a slot keeps its last
    /// finished curve through a drag, whose curves never finish).
    fn keep_ghosts(&mut self) {
        if let Some(c) = self.current().filter(|c| c.done) {
            self.previous_current = Some(c.clone());
        }
        let finished: Vec<Curve> = self
            .curves()
            .into_iter()
            .skip(1)
            .filter(|c| c.done)
            .cloned()
            .collect();
        for c in finished {
            self.previous_set
                .retain(|g| g.steering_ratio != c.steering_ratio);
            self.previous_set.push(c);
        }
    }

    /// A new entry for the curve of `k` (under `key`): its tracer, started
    /// from `hint` on the current K's curve and re-traced from a near
    /// curve's points where there is one ([`CurveSet::seed_for`]).
    fn begin_curve(&mut self, params: &Params, k: f64, key: String, hint: Option<&OperatingPoint>) {
        let request = TraceRequest {
            params: params.clone(),
            steering_ratio: k,
            variable: SweepVariable::OuterSlip,
            values: slip_grid(),
            hint: hint
                .filter(|_| k == params.operation.steering_ratio)
                .cloned(),
            seed: self.seed_for(params, k),
        };
        self.next_id += 1;
        let id = self.next_id;
        let (tracer, request) = self.place(id, request);
        self.entries.push(Entry {
            key,
            params: params.clone(),
            id,
            request,
            curve: Curve {
                steering_ratio: k,
                points: vec![],
                done: false,
            },
            tracer,
            used: self.tick,
        });
    }

    /// Drop the unfinished curves not wanted; keep finished ones up to
    /// [`CACHE_EXTRA`], least recently wanted first out.
    fn evict(&mut self) {
        let tick = self.tick;
        self.entries.retain(|e| e.used == tick || e.curve.done);
        let mut extra: Vec<(u64, String)> = self
            .entries
            .iter()
            .filter(|e| e.used != tick)
            .map(|e| (e.used, e.key.clone()))
            .collect();
        if extra.len() > CACHE_EXTRA {
            extra.sort();
            let drop: Vec<String> = extra[..extra.len() - CACHE_EXTRA]
                .iter()
                .map(|(_, k)| k.clone())
                .collect();
            self.entries.retain(|e| !drop.contains(&e.key));
        }
    }

    /// Tell the worker threads, if any, which curves are wanted, the
    /// current K first.
    fn want_on_workers(&mut self) {
        let ids: Vec<u64> = self
            .wanted
            .iter()
            .filter_map(|k| self.entries.iter().find(|e| &e.key == k))
            .filter(|e| !e.curve.done)
            .map(|e| e.id)
            .collect();
        if let Some(w) = &mut self.worker {
            w.want(&ids);
        }
    }

    /// The points a new curve of `k` for `params` is re-traced from
    /// ([`Tracer::with_seed`]), if a curve is near (see [`near`]): a
    /// finished curve whose K is within [`SEED_CHANGE`] of `k` (the
    /// nearest K first, then the one last wanted), its points replaced by
    /// those of the unfinished curve of the same K being replaced where
    /// that has one of the same branch (a drag replaces its curves every
    /// frame, before they finish: their points so far are the nearest).
    /// So a dragged number or K re-traces its curves in a few Newton
    /// iterations a point. The seed keeps the finished curve's order and
    /// paths, so the new curve's lines join as that curve's did.
    fn seed_for(&self, params: &Params, k: f64) -> Option<Vec<SweepPoint>> {
        let done = self
            .entries
            .iter()
            .filter(|e| e.curve.done && (e.curve.steering_ratio - k).abs() <= SEED_CHANGE * k)
            .filter(|e| near(&e.params, params))
            .min_by(|a, b| {
                let d = |e: &Entry| (e.curve.steering_ratio - k).abs();
                d(a).total_cmp(&d(b)).then(b.used.cmp(&a.used))
            })?;
        let partial: Vec<&SweepPoint> = self
            .entries
            .iter()
            .filter(|e| !e.curve.done && e.curve.steering_ratio == k)
            .filter(|e| near(&e.params, params))
            .max_by_key(|e| e.used)
            .map_or(vec![], |e| e.curve.points.iter().collect());
        let seed = done
            .curve
            .points
            .iter()
            .map(|p| {
                let newer = p.solution.converged_point().and_then(|a| {
                    partial.iter().find(|q| {
                        q.given == p.given
                            && q.solution
                                .converged_point()
                                .is_some_and(|b| same_branch(a, b))
                    })
                });
                match newer {
                    Some(q) => SweepPoint {
                        path: p.path,
                        ..(*q).clone()
                    },
                    None => p.clone(),
                }
            })
            .collect();
        Some(seed)
    }

    /// Take the points the workers sent; the number taken. If the workers
    /// failed, the frame traces the unfinished curves again from their
    /// requests ([`CurveSet::fall_back`]).
    fn collect(&mut self) -> usize {
        let Some(w) = &mut self.worker else { return 0 };
        let mut n = 0;
        for report in w.drain() {
            let (id, point) = match report {
                TracerReport::Point(id, p) => (id, Some(p)),
                TracerReport::Done(id) => (id, None),
                TracerReport::Failed(_) => {
                    self.fall_back();
                    return n;
                }
            };
            let Some(e) = self.entries.iter_mut().find(|e| e.id == id) else {
                continue;
            };
            match point {
                Some(p) => {
                    e.curve.points.push(*p);
                    n += 1;
                }
                None => {
                    e.curve.done = true;
                    e.request = None;
                }
            }
        }
        n
    }

    /// Leave the workers: each unfinished curve is traced in the frame
    /// from the start (its request), as if there had been none.
    fn fall_back(&mut self) {
        self.worker = None;
        for e in self.entries.iter_mut().filter(|e| !e.curve.done) {
            if let Some(request) = e.request.take() {
                e.tracer = Some(request.tracer());
                e.curve.points.clear();
            }
        }
    }

    /// Advance the wanted curves, the current K first, one solver step at
    /// a time ([`machine::step`]) until `out_of_time()` says stop (at least
    /// one step is taken if any curve is pending). Returns the number of
    /// points computed.
    ///
    /// With worker threads ([`CurveSet::threaded`]) it only collects the
    /// points they sent (no solver work on the caller's thread).
    pub fn work(&mut self, out_of_time: &mut dyn FnMut() -> bool) -> usize {
        let before = self.pending();
        let n = self.work_traced(out_of_time);
        if before > 0 && self.pending() == 0 {
            self.completed_sets += 1;
        }
        self.start_deferred();
        n
    }

    /// How many times the wanted curves were all complete again after
    /// being traced (the complete updates a drag shows).
    pub fn completed_sets(&self) -> usize {
        self.completed_sets
    }

    /// [`CurveSet::work`] on the wanted curves, the deferred request aside.
    fn work_traced(&mut self, out_of_time: &mut dyn FnMut() -> bool) -> usize {
        if self.worker.is_some() {
            return self.collect();
        }
        let mut n = 0;
        let mut first = true;
        for key in self.wanted.clone() {
            let Some(e) = self.entries.iter_mut().find(|e| e.key == key) else {
                continue;
            };
            let Some(tracer) = e.tracer.as_mut() else {
                continue;
            };
            if !first && out_of_time() {
                return n;
            }
            first = false;
            let points = &mut e.curve.points;
            let push = |p| {
                points.push(p);
                n += 1;
            };
            if machine::run_within(tracer, push, out_of_time).is_none() {
                return n;
            }
            e.tracer = None;
            e.curve.done = true;
        }
        n
    }

    fn current(&self) -> Option<&Curve> {
        let key = self.wanted.first()?;
        self.entries
            .iter()
            .find(|e| &e.key == key)
            .map(|e| &e.curve)
    }

    /// The wanted curves, in request order (the current K first).
    pub fn curves(&self) -> Vec<&Curve> {
        self.wanted
            .iter()
            .filter_map(|k| self.entries.iter().find(|e| &e.key == k))
            .map(|e| &e.curve)
            .collect()
    }

    /// The previous current-K curve, while the new one is being traced (a
    /// slider being dragged): drawn faded so the plot does not flicker empty.
    pub fn ghost(&self) -> Option<&Curve> {
        let current = self.current()?;
        if current.done {
            return None;
        }
        self.previous_current
            .as_ref()
            .filter(|g| !g.points.is_empty())
    }

    /// Every slot's previous curve while its new one is traced: the
    /// current K's ([`CurveSet::ghost`]) first, then those of the set's Ks
    /// whose curves are not finished. A plot draws them faded, so no curve
    /// vanishes while the inputs are dragged.
    pub fn ghosts(&self) -> Vec<&Curve> {
        let mut out: Vec<&Curve> = self.ghost().into_iter().collect();
        for c in self.curves().into_iter().skip(1).filter(|c| !c.done) {
            if let Some(g) = self
                .previous_set
                .iter()
                .find(|g| g.steering_ratio == c.steering_ratio && !g.points.is_empty())
            {
                out.push(g);
            }
        }
        out
    }

    /// Wanted curves still being computed.
    pub fn pending(&self) -> usize {
        self.curves().iter().filter(|c| !c.done).count()
    }

    /// Whether a request waits for the curves being traced (a drag's
    /// newest value: the curves shown are of a value before it).
    pub fn has_deferred(&self) -> bool {
        self.deferred.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::compute::solve_operating_point;
    use crate::preset::load_builtin;

    fn base() -> Params {
        load_builtin("model_bulldozer").unwrap().params
    }

    #[test]
    fn curves_are_cached_by_what_they_depend_on() {
        let p = base();
        let mut set = CurveSet::new();
        set.request(&p, 1.6, &[1.6, 2.2], None);
        assert_eq!(set.curves().len(), 2, "K = 1.6 is not traced twice");
        while set.pending() > 0 {
            set.work(&mut || false);
        }
        let first: Vec<usize> = set.curves().iter().map(|c| c.points.len()).collect();
        assert!(first.iter().all(|&n| n >= 45), "{first:?}");
        // A new operating slip changes no curve: nothing to recompute.
        let mut q = p.clone();
        q.operation.mode = Mode::OuterSlip(0.5);
        set.request(&q, 1.6, &[1.6, 2.2], None);
        assert_eq!(set.pending(), 0);
        assert_eq!(set.work(&mut || false), 0);
        // A new K adds one curve; the set's curves stay.
        q.operation.steering_ratio = 1.9;
        set.request(&q, 1.9, &[1.6, 2.2], None);
        assert_eq!(set.pending(), 1);
        assert_eq!(set.curves()[0].steering_ratio, 1.9);
        // A soil change invalidates all of them; made while the new K's
        // curve is traced (a drag), it waits for that curve, then starts.
        q.soil.k1 *= 1.1;
        set.request(&q, 1.9, &[1.6, 2.2], None);
        assert!(set.has_deferred());
        assert_eq!(set.pending(), 1);
        while set.has_deferred() {
            set.work(&mut || false);
        }
        assert_eq!(set.pending(), 3);
        // A change beyond a drag's (another soil altogether) does not wait.
        q.soil.k1 *= 3.0;
        set.request(&q, 1.9, &[1.6, 2.2], None);
        assert!(!set.has_deferred());
        assert_eq!(set.pending(), 3);
    }

    /// Issue 24, curves that follow the hand: while a drag's curves are
    /// traced, each new value waits (the newest replacing the one before)
    /// and the curves being traced are kept, so every set finishes; then
    /// the newest value's set is traced from them and gives the curves a
    /// fresh trace of that value gives.
    #[test]
    fn a_drag_finishes_each_set_and_ends_on_the_newest_value() {
        let p = base();
        let ks = [1.6, 2.2, 3.2];
        let mut set = CurveSet::new();
        set.request(&p, 1.6, &ks, None);
        let mut steps = 0;
        set.work(&mut || {
            steps += 1;
            steps > 20
        });
        assert!(set.pending() > 0, "not finished yet");
        let tracing: Vec<usize> = set.curves().iter().map(|c| c.points.len()).collect();
        let mut q = p.clone();
        for f in [1.01, 1.02, 1.03] {
            q.soil.k1 = p.soil.k1 * f;
            set.request(&q, 1.6, &ks, None);
            assert!(set.has_deferred());
        }
        let kept: Vec<usize> = set.curves().iter().map(|c| c.points.len()).collect();
        assert_eq!(kept, tracing, "the curves being traced are kept");
        let mut sets = 0;
        while set.pending() > 0 || set.has_deferred() {
            let before = set.pending();
            set.work(&mut || false);
            sets += usize::from(before > 0 && (set.pending() == 0 || set.has_deferred()));
        }
        assert!(sets >= 1);
        // The last set is the newest value's (k1 × 1.03), as traced afresh.
        let mut fresh = CurveSet::new();
        fresh.request(&q, 1.6, &ks, None);
        while fresh.pending() > 0 {
            fresh.work(&mut || false);
        }
        for (a, b) in set.curves().iter().zip(fresh.curves()) {
            let radius = |c: &Curve, g: f64| {
                c.points
                    .iter()
                    .find(|x| (x.given - g).abs() < 1e-12)
                    .and_then(|x| x.solution.converged_point())
                    .map(|x| x.turning_radius_cm)
            };
            let mut compared = 0;
            for g in slip_grid() {
                match (radius(a, g), radius(b, g)) {
                    (Some(ra), Some(rb)) => {
                        let k = a.steering_ratio;
                        assert!((ra - rb).abs() <= 1e-6 * rb, "K {k} i_o {g}: {ra} vs {rb}");
                        compared += 1;
                    }
                    (ra, rb) => assert_eq!(ra.is_some(), rb.is_some(), "i_o {g}"),
                }
            }
            assert!(compared >= 20, "{compared}");
        }
    }

    #[test]
    fn the_previous_current_curve_is_a_ghost_while_the_new_one_is_traced() {
        let mut set = CurveSet::new();
        set.request(&base(), 1.6, &[2.2], None);
        assert!(set.ghost().is_none(), "nothing before the first curve");
        while set.pending() > 0 {
            set.work(&mut || false);
        }
        let mut q = base();
        q.operation.steering_ratio = 1.7;
        set.request(&q, 1.7, &[2.2], None);
        let ghost = set.ghost().expect("previous current curve");
        assert_eq!(ghost.steering_ratio, 1.6);
        assert!(ghost.done && ghost.points.len() >= 45);
        set.work(&mut || true);
        assert!(set.ghost().is_some(), "still tracing K = 1.7");
        while set.pending() > 0 {
            set.work(&mut || false);
        }
        assert!(set.ghost().is_none());
    }

    #[test]
    fn every_curve_keeps_its_previous_version_while_a_soil_number_changes() {
        let mut set = CurveSet::new();
        let p = base();
        set.request(&p, 1.6, &[1.6, 2.2, 3.2], None);
        while set.pending() > 0 {
            set.work(&mut || false);
        }
        assert!(set.ghosts().is_empty(), "all curves are current");
        // A drag of k1 over two frames: nothing finishes in between.
        let mut q = p.clone();
        for step in 1..=2 {
            q.soil.k1 = p.soil.k1 * (1.0 + 0.01 * step as f64);
            set.request(&q, 1.6, &[1.6, 2.2, 3.2], None);
            set.work(&mut || true);
            let ks: Vec<f64> = set.ghosts().iter().map(|g| g.steering_ratio).collect();
            assert_eq!(ks, vec![1.6, 2.2, 3.2], "frame {step}");
            assert!(set.ghosts().iter().all(|g| g.done && g.points.len() >= 45));
        }
        while set.pending() > 0 {
            set.work(&mut || false);
        }
        assert!(set.ghosts().is_empty(), "the new curves replace them");
    }

    /// Solver steps (polls) until every wanted curve is done.
    fn steps_to_finish(set: &mut CurveSet) -> usize {
        let mut steps = 0;
        while set.pending() > 0 {
            let mut first = true;
            set.work(&mut || !std::mem::take(&mut first));
            steps += 1;
        }
        steps
    }

    /// After a small change of a soil number or of K, the curves are
    /// re-traced from the finished curves before it (`Tracer::with_seed`)
    /// for much less work than afresh (measured: about half, k1 +1 % and
    /// K 1.6 → 1.65), and reach the same values with sane points; another
    /// preset is not near, so its curves are traced afresh.
    #[test]
    fn a_small_change_re_traces_the_curves_from_the_previous_ones() {
        let p = base();
        let ks = [1.6, 2.2, 3.2];
        let mut set = CurveSet::new();
        set.request(&p, 1.6, &ks, None);
        steps_to_finish(&mut set);
        let mut q = p.clone();
        q.soil.k1 *= 1.01;
        set.request(&q, 1.6, &ks, None);
        let seeded = steps_to_finish(&mut set);
        let mut fresh_set = CurveSet::new();
        fresh_set.request(&q, 1.6, &ks, None);
        let fresh = steps_to_finish(&mut fresh_set);
        // Residual evaluations of the wanted curves (the first `n`).
        let work = |set: &CurveSet, n: usize| -> u64 {
            set.curves()
                .iter()
                .take(n)
                .flat_map(|c| &c.points)
                .map(|sp| sp.solution.report.evaluations)
                .sum()
        };
        let (e_seeded, e_fresh) = (work(&set, ks.len()), work(&fresh_set, ks.len()));
        println!(
            "k1 +1 %: {seeded} steps, {e_seeded} evaluations re-traced; {fresh} steps, {e_fresh} afresh"
        );
        assert!(10 * e_seeded < 7 * e_fresh, "{e_seeded} vs {e_fresh}");
        let sane_values = |set: &CurveSet| -> Vec<Vec<u64>> {
            set.curves()
                .iter()
                .map(|c| {
                    let mut v: Vec<u64> = c
                        .points
                        .iter()
                        .filter(|sp| crate::continuation::is_sane(&sp.solution))
                        .map(|sp| (sp.given * 1e6).round() as u64)
                        .collect();
                    v.sort();
                    v.dedup();
                    v
                })
                .collect()
        };
        assert_eq!(sane_values(&set), sane_values(&fresh_set));
        // A dragged K: its curve is re-traced from the nearest K's.
        let mut r = q.clone();
        r.operation.steering_ratio = 1.65;
        set.request(&r, 1.65, &ks, None);
        steps_to_finish(&mut set);
        let mut fresh_k = CurveSet::new();
        fresh_k.request(&r, 1.65, &[], None);
        steps_to_finish(&mut fresh_k);
        let (e_k, e_fresh_k) = (work(&set, 1), work(&fresh_k, 1));
        println!("K 1.6 -> 1.65: {e_k} evaluations re-traced, {e_fresh_k} afresh");
        assert!(10 * e_k < 7 * e_fresh_k, "{e_k} vs {e_fresh_k}");
        // Another preset is no small change.
        let other = load_builtin("m113_dry_sand").unwrap().params;
        assert!(near(&q, &p) && near(&r, &q));
        assert!(!near(&other, &q));
    }

    #[test]
    fn worker_threads_trace_the_same_curves() {
        let p = base();
        let ks = [1.6, 2.2, 3.2];
        let mut polled = CurveSet::new();
        polled.request(&p, 1.6, &ks, None);
        while polled.pending() > 0 {
            polled.work(&mut || false);
        }
        let mut threaded = CurveSet::threaded(2);
        assert!(threaded.is_threaded());
        // A request superseded before it finishes by one far from it (not
        // a drag): its tracers are dropped.
        let mut q = p.clone();
        q.soil.k1 *= 2.0;
        threaded.request(&q, 1.6, &ks, None);
        threaded.request(&p, 1.6, &ks, None);
        let start = std::time::Instant::now();
        while threaded.pending() > 0 {
            threaded.work(&mut || panic!("no frame budget is used"));
            assert!(start.elapsed().as_secs() < 60, "workers finish");
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        let a: Vec<_> = polled.curves().iter().map(|c| c.points.clone()).collect();
        let b: Vec<_> = threaded.curves().iter().map(|c| c.points.clone()).collect();
        assert_eq!(a.len(), 3);
        assert_eq!(a, b, "the same points in the same order");
    }

    /// Workers that trace a few points, then fail (a browser worker whose
    /// module stopped): the ids wanted, the points sent, then `Failed`.
    struct Failing {
        jobs: Vec<(u64, Tracer)>,
        wanted: Vec<u64>,
        drains: usize,
    }

    impl Tracers for Failing {
        fn submit(&mut self, id: u64, request: &TraceRequest) {
            self.jobs.push((id, request.tracer()));
        }
        fn want(&mut self, ids: &[u64]) {
            self.wanted = ids.to_vec();
        }
        fn drain(&mut self) -> Vec<TracerReport> {
            self.drains += 1;
            if self.drains > 60 {
                return vec![TracerReport::Failed("the worker stopped".into())];
            }
            let mut out = vec![];
            for (id, t) in self
                .jobs
                .iter_mut()
                .filter(|(id, _)| self.wanted.contains(id))
            {
                if let machine::Step::Yield(p) = machine::step(t) {
                    out.push(TracerReport::Point(*id, Box::new(p)));
                }
            }
            out
        }
        fn count(&self) -> usize {
            1
        }
        fn kind(&self) -> &'static str {
            "test workers"
        }
    }

    /// Where the workers fail midway, the frame traces the curves again
    /// from their requests: the same curves as if there had been none, the
    /// partial points from the workers dropped (no point twice).
    #[test]
    fn curves_fall_back_to_the_frame_when_the_workers_fail() {
        let p = base();
        let ks = [1.6, 2.2];
        let mut polled = CurveSet::new();
        polled.request(&p, 1.6, &ks, None);
        while polled.pending() > 0 {
            polled.work(&mut || false);
        }
        let failing = Failing {
            jobs: vec![],
            wanted: vec![],
            drains: 0,
        };
        let mut set = CurveSet::on(Box::new(failing));
        assert_eq!(set.workers(), Some(("test workers", 1)));
        set.request(&p, 1.6, &ks, None);
        let (mut frames, mut from_workers) = (0, 0);
        while set.pending() > 0 {
            set.work(&mut || false);
            if set.workers().is_some() {
                from_workers = set.curves().iter().map(|c| c.points.len()).sum();
            }
            frames += 1;
            assert!(frames < 10_000);
        }
        assert!(from_workers > 0, "some points came from the workers");
        assert_eq!(set.workers(), None, "the workers are left");
        let a: Vec<_> = polled.curves().iter().map(|c| c.points.clone()).collect();
        let b: Vec<_> = set.curves().iter().map(|c| c.points.clone()).collect();
        assert_eq!(a, b);
    }

    #[test]
    fn work_stops_when_out_of_time_but_always_progresses() {
        let mut set = CurveSet::new();
        set.request(&base(), 1.6, &[], None);
        let mut calls = 0;
        let mut total = 0;
        let mut frames = 0;
        while set.pending() > 0 {
            total += set.work(&mut || {
                calls += 1;
                true
            });
            frames += 1;
        }
        // One solver step per call when out of time: more calls than points.
        assert_eq!(calls, frames - 1, "asked once per frame but the last");
        assert!(
            total >= 45 && frames > total,
            "{total} points in {frames} frames"
        );
    }

    #[test]
    fn segments_break_at_failures_and_path_changes() {
        let p = base();
        let sol = solve_operating_point(&p, None);
        assert!(sol.converged());
        let ok = |given: f64, path: u32| SweepPoint {
            given,
            solution: sol.clone(),
            path,
        };
        let mut failed = ok(0.3, 0);
        failed.solution.point = None;
        let curve = Curve {
            steering_ratio: 1.6,
            points: vec![ok(0.1, 0), ok(0.2, 0), failed, ok(0.4, 0), ok(0.5, 1)],
            done: true,
        };
        let d = p.vehicle.contact_length_cm;
        let segs = curve.segments(d, |pt| pt.drawbar_pull_n);
        let lens: Vec<usize> = segs.iter().map(|(_, s)| s.len()).collect();
        assert_eq!(lens, vec![2, 1, 1]);
        assert!(segs.iter().all(|(flag, _)| flag.is_none()));
        // A rolled point splits the path but keeps it joined, and says why.
        let mut flagged = ok(0.3, 0);
        if let Some(pt) = flagged.solution.point.as_mut() {
            pt.roll_rad = 6f64.to_radians();
            pt.warnings = crate::solver::sanity_warnings(&crate::model::Model::new(&p), pt);
            assert_eq!(
                pt.warnings,
                ["rolled 6.0°, more than a steady turn allows (±3°)"]
            );
        }
        let curve = Curve {
            steering_ratio: 1.6,
            points: vec![ok(0.1, 0), ok(0.2, 0), flagged, ok(0.4, 0)],
            done: true,
        };
        let segs = curve.segments(d, |pt| pt.drawbar_pull_n);
        let shape: Vec<(Option<&str>, usize)> = segs.iter().map(|(s, v)| (*s, v.len())).collect();
        let rolled = Some("rolled over");
        assert_eq!(shape, vec![(None, 2), (rolled, 2), (None, 2)]);
    }
}
