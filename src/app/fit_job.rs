//! A fit running apart from the UI, so that no frame waits for it: natively
//! on a thread of its own, in the browser in a Web Worker (`worker.js`,
//! which loads the same module and calls [`crate::web::fit_in_worker`]: a
//! page has no threads, and the optimiser of [`crate::fit`] runs to its end
//! in one call). Either way the job reports [`Progress`] after each model
//! evaluation and then the [`Fit`]; dropping a running job cancels it (the
//! worker is terminated; a native thread finishes and its answer is
//! dropped).
//!
//! The request and the answer cross the worker boundary as RON
//! ([`FitRequest`], [`encode_answer`]): RON keeps the infinite standard
//! error of an unidentified parameter and NaN correlations, which JSON
//! would not.

use crate::fit::{self, Fit, Progress};
use crate::measured::Measurements;
use crate::preset::RawPreset;
use std::sync::Arc;
use web_time::Instant;

/// What a fit is asked: the inputs to start from, the data, the free
/// parameters (dotted preset paths).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FitRequest {
    pub base: RawPreset,
    pub data: Measurements,
    pub free: Vec<String>,
}

impl FitRequest {
    /// Run the fit, telling `observe` its progress; a row whose conditions
    /// do not suit the case (`Measurements::check_conditions`) is an
    /// error naming its line.
    pub fn run(&self, observe: &mut dyn FnMut(Progress)) -> Result<Fit, String> {
        let free: Vec<&str> = self.free.iter().map(String::as_str).collect();
        self.data
            .check_conditions(&self.base)
            .map_err(|e| e.to_string())?;
        fit::fit_observed(&self.base, &self.data, &free, observe).map_err(|e| e.to_string())
    }

    pub fn encode(&self) -> String {
        ron::to_string(self).unwrap_or_default()
    }

    pub fn decode(text: &str) -> Result<FitRequest, String> {
        ron::from_str(text).map_err(|e| format!("a malformed fit request ({e})"))
    }
}

/// A fit's answer as the worker sends it.
pub fn encode_answer(answer: &Result<Fit, String>) -> String {
    ron::to_string(answer).unwrap_or_else(|e| {
        ron::to_string(&Err::<Fit, String>(format!(
            "the fit's answer could not be sent ({e})"
        )))
        .unwrap_or_default()
    })
}

pub fn decode_answer(text: &str) -> Result<Fit, String> {
    ron::from_str::<Result<Fit, String>>(text)
        .unwrap_or_else(|e| Err(format!("the fit's answer could not be read ({e})")))
}

/// What a running fit sends back.
#[derive(Debug)]
pub enum FitMessage {
    Progress(Progress),
    Done(Box<Result<Fit, String>>),
}

/// A fit in progress or done.
#[derive(Default)]
pub enum FitJob {
    #[default]
    Idle,
    Running(Box<Running>),
    Done(Box<FitDone>),
}

/// A fit running.
pub struct Running {
    started: Instant,
    /// The inputs it started from.
    base: RawPreset,
    /// The last progress reported.
    pub progress: Option<Progress>,
    #[cfg(not(target_arch = "wasm32"))]
    rx: std::sync::mpsc::Receiver<FitMessage>,
    #[cfg(target_arch = "wasm32")]
    worker: browser::FitWorker,
}

/// A fit's outcome.
pub struct FitDone {
    pub base: RawPreset,
    pub result: Result<Fit, String>,
    pub seconds: f64,
}

impl FitJob {
    /// Start fitting `free` of `base` to `data`.
    pub fn start(base: RawPreset, data: Arc<Measurements>, free: Vec<&'static str>) -> FitJob {
        let request = FitRequest {
            base: base.clone(),
            data: (*data).clone(),
            free: free.iter().map(|s| s.to_string()).collect(),
        };
        let started = Instant::now();
        #[cfg(not(target_arch = "wasm32"))]
        {
            let (tx, rx) = std::sync::mpsc::channel();
            std::thread::spawn(move || {
                let progress = tx.clone();
                let result = request.run(&mut |p| {
                    let _ = progress.send(FitMessage::Progress(p));
                });
                let _ = tx.send(FitMessage::Done(Box::new(result)));
            });
            FitJob::Running(Box::new(Running {
                started,
                base,
                progress: None,
                rx,
            }))
        }
        #[cfg(target_arch = "wasm32")]
        match browser::FitWorker::start(&request.encode()) {
            Ok(worker) => FitJob::Running(Box::new(Running {
                started,
                base,
                progress: None,
                worker,
            })),
            Err(e) => FitJob::Done(Box::new(FitDone {
                base,
                result: Err(e),
                seconds: 0.0,
            })),
        }
    }

    pub fn running(&self) -> bool {
        matches!(self, FitJob::Running(_))
    }

    /// Seconds since the running fit started, and its last progress.
    pub fn status(&self) -> Option<(f64, Option<Progress>)> {
        match self {
            FitJob::Running(r) => Some((r.started.elapsed().as_secs_f64(), r.progress)),
            _ => None,
        }
    }

    /// Take what the fit sent: its progress, and its result once it came.
    /// Never waits.
    pub fn poll(&mut self) {
        let FitJob::Running(r) = self else { return };
        let mut result = None;
        for message in r.take_messages() {
            match message {
                FitMessage::Progress(p) => r.progress = Some(p),
                FitMessage::Done(d) => result = Some(*d),
            }
        }
        let Some(result) = result else { return };
        let done = FitDone {
            base: r.base.clone(),
            result,
            seconds: r.started.elapsed().as_secs_f64(),
        };
        *self = FitJob::Done(Box::new(done));
    }
}

impl Running {
    /// Everything the thread sent; a thread gone without its answer is
    /// answered with an error (one loop, so that no message arriving
    /// meanwhile is dropped).
    #[cfg(not(target_arch = "wasm32"))]
    fn take_messages(&mut self) -> Vec<FitMessage> {
        use std::sync::mpsc::TryRecvError;
        let mut out = Vec::new();
        loop {
            match self.rx.try_recv() {
                Ok(m) => out.push(m),
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => {
                    if !out.iter().any(|m| matches!(m, FitMessage::Done(_))) {
                        out.push(FitMessage::Done(Box::new(Err(
                            "the fit stopped unexpectedly".into(),
                        ))));
                    }
                    break;
                }
            }
        }
        out
    }

    #[cfg(target_arch = "wasm32")]
    fn take_messages(&mut self) -> Vec<FitMessage> {
        self.worker.take_messages()
    }
}

/// The page's half of the browser's fit: a module Web Worker running
/// `worker.js` (the curves' script, [`super::web_workers`]), its messages
/// collected for [`FitJob::poll`]. A worker whose fit ended is kept for the
/// next fit (its module is loaded once); a cancelled one is terminated.
#[cfg(target_arch = "wasm32")]
mod browser {
    use super::super::web_workers::{field, message, start_worker};
    use super::{FitMessage, decode_answer};
    use crate::fit::Progress;
    use std::cell::{Cell, RefCell};
    use std::rc::Rc;
    use wasm_bindgen::JsCast;
    use wasm_bindgen::prelude::*;

    thread_local! {
        /// The worker of the last fit that ended, for the next one.
        static SPARE: RefCell<Option<web_sys::Worker>> = const { RefCell::new(None) };
    }

    pub struct FitWorker {
        worker: web_sys::Worker,
        /// The fit's answer came: the worker is idle.
        finished: Rc<Cell<bool>>,
        inbox: Rc<RefCell<Vec<FitMessage>>>,
        _on_message: Closure<dyn FnMut(web_sys::MessageEvent)>,
        _on_error: Closure<dyn FnMut(web_sys::ErrorEvent)>,
    }

    fn number(obj: &JsValue, key: &str) -> Option<f64> {
        field(obj, key).as_f64()
    }

    impl FitWorker {
        pub fn start(request: &str) -> Result<FitWorker, String> {
            let worker = match SPARE.with(|s| s.borrow_mut().take()) {
                Some(w) => w,
                None => start_worker()?,
            };
            let inbox = Rc::new(RefCell::new(Vec::new()));
            let finished = Rc::new(Cell::new(false));
            let messages = Rc::clone(&inbox);
            let answered = Rc::clone(&finished);
            let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(
                move |e: web_sys::MessageEvent| {
                    let data = e.data();
                    let result = field(&data, "result").as_string();
                    let message = match result {
                        Some(text) => {
                            answered.set(true);
                            FitMessage::Done(Box::new(decode_answer(&text)))
                        }
                        None => FitMessage::Progress(Progress {
                            evaluations: number(&data, "evaluations").unwrap_or(0.0) as usize,
                            best_ssr: number(&data, "best_ssr").unwrap_or(f64::NAN),
                            rows_solved: number(&data, "rows_solved").unwrap_or(0.0) as usize,
                            rows: number(&data, "rows").unwrap_or(0.0) as usize,
                        }),
                    };
                    messages.borrow_mut().push(message);
                },
            );
            let errors = Rc::clone(&inbox);
            let on_error =
                Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(move |e: web_sys::ErrorEvent| {
                    errors
                        .borrow_mut()
                        .push(FitMessage::Done(Box::new(Err(format!(
                            "the fit's worker failed: {}",
                            e.message()
                        )))));
                });
            worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
            worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
            let message = message(&[
                ("kind", "fit".into()),
                ("request", JsValue::from_str(request)),
            ]);
            worker
                .post_message(&message)
                .map_err(|e| format!("the fit could not be sent to its worker ({e:?})"))?;
            Ok(FitWorker {
                worker,
                finished,
                inbox,
                _on_message: on_message,
                _on_error: on_error,
            })
        }

        pub fn take_messages(&mut self) -> Vec<FitMessage> {
            std::mem::take(&mut *self.inbox.borrow_mut())
        }
    }

    /// A job dropped while running (Cancel, new data, a new fit) ends its
    /// worker; one whose fit ended leaves it for the next fit.
    impl Drop for FitWorker {
        fn drop(&mut self) {
            if self.finished.get() {
                self.worker.set_onmessage(None);
                self.worker.set_onerror(None);
                let spare = self.worker.clone();
                SPARE.with(|s| {
                    if let Some(old) = s.borrow_mut().replace(spare) {
                        old.terminate();
                    }
                });
            } else {
                self.worker.terminate();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The request and the answer survive their trip through RON, the
    /// infinite standard error and NaN correlation of an unidentified
    /// parameter included (what the browser's worker sends).
    #[test]
    fn a_fit_crosses_the_worker_boundary_whole() {
        let base = crate::preset::load_builtin_raw("model_bulldozer").unwrap();
        let csv = "steering_ratio,outer_slip,turning_radius_cm,inner_slip\n\
                   1.6,0.2,68.0,0.1\n1.6,0.4,72.0,0.3\n2.2,0.3,41.0,0.25\n";
        let request = FitRequest {
            base,
            data: crate::measured::parse_csv(csv).unwrap(),
            free: vec!["soil.k1".into(), "vehicle.idler_radius_cm".into()],
        };
        let back = FitRequest::decode(&request.encode()).unwrap();
        assert_eq!(back.data, request.data);
        assert_eq!(back.free, request.free);
        let mut seen = Vec::new();
        let answer = back.run(&mut |p| seen.push(p));
        let fit = answer.as_ref().unwrap();
        assert!(fit.parameters[1].std_error.is_infinite());
        assert_eq!(
            seen.len(),
            fit.iterations,
            "one progress report per evaluation"
        );
        assert!(
            seen.windows(2)
                .all(|w| w[1].best_ssr <= w[0].best_ssr || w[0].best_ssr.is_nan())
        );
        let again = decode_answer(&encode_answer(&answer)).unwrap();
        assert_eq!(again.parameters, fit.parameters);
        assert_eq!(again.quantities, fit.quantities);
        assert_eq!(again.iterations, fit.iterations);
        assert_eq!(again.unidentified, fit.unidentified);
        assert!(again.correlation[1][0].is_nan() && fit.correlation[1][0].is_nan());
        assert_eq!(again.preset, fit.preset);
        let failed: Result<Fit, String> = Err("no steady turn".into());
        assert_eq!(
            decode_answer(&encode_answer(&failed)).unwrap_err(),
            "no steady turn"
        );
    }
}
