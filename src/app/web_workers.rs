//! The browser's curve workers (wasm32 only): [`WebWorkers`], module Web
//! Workers running `worker.js`, each with its own copy of the module, as
//! the page's [`Tracers`]. One curve a worker at a time, the most wanted
//! first, as the native [`super::worker::Worker`] schedules its threads.
//!
//! The page posts `{kind: "trace", id, request}` (a [`TraceRequest`] in
//! RON) and `{kind: "stop", id}`; the worker steps the curve's tracer in
//! slices of a few milliseconds ([`super::tracers::SlicedTrace`], through
//! `crate::web::TraceJob`), posts `{kind: "points", id, points, done}`
//! after each, and takes its messages between slices, so a stop waits at
//! most one slice. A worker that fails (its module does not load, an
//! error escapes) makes the set fall back to the frame
//! ([`TracerReport::Failed`]).

use super::tracers::{TraceRequest, TracerReport, Tracers, decode_points};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// The script every worker runs (the fit's too: `super::fit_job`).
pub const SCRIPT: &str = "./worker.js";

/// Start a module worker of [`SCRIPT`].
pub fn start_worker() -> Result<web_sys::Worker, String> {
    let opts = web_sys::WorkerOptions::new();
    opts.set_type(web_sys::WorkerType::Module);
    web_sys::Worker::new_with_options(SCRIPT, &opts)
        .map_err(|e| format!("the browser could not start a worker ({e:?})"))
}

/// A message to a worker: an object of these fields.
pub fn message(fields: &[(&str, JsValue)]) -> js_sys::Object {
    let message = js_sys::Object::new();
    for (key, value) in fields {
        let _ = js_sys::Reflect::set(&message, &JsValue::from_str(key), value);
    }
    message
}

/// A field of a message's data.
pub fn field(data: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(data, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

/// The pool's state, shared with the workers' message handlers.
struct Pool {
    workers: Vec<web_sys::Worker>,
    /// The curve each worker traces.
    running: Vec<Option<u64>>,
    /// Curves waiting, with their requests in RON.
    waiting: Vec<(u64, String)>,
    /// Ids wanted, most wanted first.
    wanted: Vec<u64>,
    inbox: Vec<TracerReport>,
}

impl Pool {
    /// Give each idle worker the most wanted waiting curve.
    fn schedule(&mut self) {
        for w in 0..self.workers.len() {
            if self.running[w].is_some() {
                continue;
            }
            let rank = |id: u64| self.wanted.iter().position(|&x| x == id);
            let Some((_, i)) = (0..self.waiting.len())
                .filter_map(|i| rank(self.waiting[i].0).map(|r| (r, i)))
                .min()
            else {
                return;
            };
            let (id, request) = self.waiting.swap_remove(i);
            let message = message(&[
                ("kind", "trace".into()),
                ("id", JsValue::from_f64(id as f64)),
                ("request", JsValue::from_str(&request)),
            ]);
            match self.workers[w].post_message(&message) {
                Ok(()) => self.running[w] = Some(id),
                Err(e) => self.inbox.push(TracerReport::Failed(format!(
                    "a curve could not be sent ({e:?})"
                ))),
            }
        }
    }

    fn stop(&mut self, w: usize, id: u64) {
        let stop = message(&[
            ("kind", "stop".into()),
            ("id", JsValue::from_f64(id as f64)),
        ]);
        let _ = self.workers[w].post_message(&stop);
        self.running[w] = None;
    }

    /// A worker's message: points of its curve (ignored if the curve was
    /// stopped meanwhile), and whether the curve is done.
    fn on_message(&mut self, w: usize, data: &JsValue) {
        let Some(id) = field(data, "id").as_f64().map(|x| x as u64) else {
            return;
        };
        if self.running[w] != Some(id) {
            return;
        }
        let text = field(data, "points").as_string().unwrap_or_default();
        match decode_points(&text) {
            Ok(points) => self.inbox.extend(
                points
                    .into_iter()
                    .map(|p| TracerReport::Point(id, Box::new(p))),
            ),
            Err(e) => {
                self.inbox.push(TracerReport::Failed(e));
                return;
            }
        }
        if field(data, "done").is_truthy() {
            self.inbox.push(TracerReport::Done(id));
            self.running[w] = None;
            self.schedule();
        }
    }
}

type OnMessage = Closure<dyn FnMut(web_sys::MessageEvent)>;
type OnError = Closure<dyn FnMut(web_sys::ErrorEvent)>;

/// Module Web Workers tracing the curves.
pub struct WebWorkers {
    pool: Rc<RefCell<Pool>>,
    _handlers: Vec<(OnMessage, OnError)>,
}

impl WebWorkers {
    /// Start `n` workers (at least one); an error if the browser has none.
    pub fn start(n: usize) -> Result<WebWorkers, String> {
        let workers = (0..n.max(1))
            .map(|_| start_worker())
            .collect::<Result<Vec<_>, _>>()?;
        let pool = Rc::new(RefCell::new(Pool {
            running: vec![None; workers.len()],
            workers: workers.clone(),
            waiting: vec![],
            wanted: vec![],
            inbox: vec![],
        }));
        let handlers = workers
            .iter()
            .enumerate()
            .map(|(w, worker)| {
                let p = Rc::clone(&pool);
                let on_message = OnMessage::new(move |e: web_sys::MessageEvent| {
                    p.borrow_mut().on_message(w, &e.data());
                });
                let p = Rc::clone(&pool);
                let on_error = OnError::new(move |e: web_sys::ErrorEvent| {
                    p.borrow_mut().inbox.push(TracerReport::Failed(format!(
                        "a curve worker failed: {}",
                        e.message()
                    )));
                });
                worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
                worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
                (on_message, on_error)
            })
            .collect();
        Ok(WebWorkers {
            pool,
            _handlers: handlers,
        })
    }

    /// As many workers as the device has cores, up to `curves` (one a
    /// curve), leaving none to the page's thread below two cores.
    pub fn for_device(curves: usize) -> Result<WebWorkers, String> {
        let cores = web_sys::window()
            .map(|w| w.navigator().hardware_concurrency())
            .filter(|c| c.is_finite() && *c >= 1.0)
            .map_or(1, |c| c as usize);
        WebWorkers::start(cores.min(curves))
    }
}

impl Tracers for WebWorkers {
    fn submit(&mut self, id: u64, request: &TraceRequest) {
        let mut pool = self.pool.borrow_mut();
        pool.waiting.push((id, request.encode()));
        pool.schedule();
    }

    fn want(&mut self, ids: &[u64]) {
        let mut pool = self.pool.borrow_mut();
        pool.wanted = ids.to_vec();
        pool.waiting.retain(|(id, _)| ids.contains(id));
        for w in 0..pool.workers.len() {
            if let Some(id) = pool.running[w].filter(|id| !ids.contains(id)) {
                pool.stop(w, id);
            }
        }
        pool.schedule();
    }

    fn drain(&mut self) -> Vec<TracerReport> {
        std::mem::take(&mut self.pool.borrow_mut().inbox)
    }

    fn count(&self) -> usize {
        self.pool.borrow().workers.len()
    }

    fn kind(&self) -> &'static str {
        "Web Workers"
    }
}

impl Drop for WebWorkers {
    fn drop(&mut self) {
        for w in &self.pool.borrow().workers {
            w.terminate();
        }
    }
}
