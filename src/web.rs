//! The browser entry point (wasm32, feature `gui`): `WebHandle` starts the
//! app on a canvas with `eframe::WebRunner`, with the page as the app's
//! [`Page`] (`BrowserPage`): the app mirrors its state to it, the current
//! parameters into the URL fragment (a shareable link, [`crate::share`]),
//! and the solver's result into `data-` attributes of `<body>` for tests
//! and embedding pages. `web` uses `app`; `app` knows nothing of `web`.

use crate::app::TrackturnApp;
use crate::app::page::Page;
use crate::app::tracers::{SlicedTrace, TraceRequest, encode_points};
use crate::app::web_workers::WebWorkers;
use wasm_bindgen::prelude::*;

/// The curves the figure set traces at most (the current K and the set's):
/// no more workers than that.
const CURVES: usize = 3;

/// The handle `index.html` creates and starts.
#[wasm_bindgen]
pub struct WebHandle {
    runner: eframe::WebRunner,
}

#[wasm_bindgen]
impl WebHandle {
    #[wasm_bindgen(constructor)]
    #[allow(clippy::new_without_default)]
    pub fn new() -> WebHandle {
        WebHandle {
            runner: eframe::WebRunner::new(),
        }
    }

    /// Start the app on `canvas`, with the case of the page's URL fragment
    /// if there is one.
    pub async fn start(&self, canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
        let fragment = location_hash();
        self.runner
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(move |cc| {
                    let app = TrackturnApp::new_with_link(cc.storage, fragment.as_deref())
                        .with_page(Box::new(BrowserPage));
                    // The curves on Web Workers, one a curve up to the
                    // device's cores; where the browser has none, in frames.
                    let app = match WebWorkers::for_device(CURVES) {
                        Ok(workers) => app.with_curve_tracers(Box::new(workers)),
                        Err(_) => app,
                    };
                    Ok(Box::new(app))
                }),
            )
            .await
    }

    pub fn destroy(&self) {
        self.runner.destroy();
    }

    /// Whether the app has panicked (the page then shows the message).
    pub fn has_panicked(&self) -> bool {
        self.runner.has_panicked()
    }

    pub fn panic_message(&self) -> Option<String> {
        self.runner.panic_summary().map(|s| s.message())
    }
}

/// Time, in ms, of one outer-slip curve of the model bulldozer (K = 1.6, 45
/// points): the browser side of the browser/native solver ratio (the
/// native side is `trackturn bench-curve`).
#[wasm_bindgen]
pub fn bench_curve_ms() -> f64 {
    let t = web_time::Instant::now();
    let n = crate::continuation::reference_curve_points();
    assert!(n >= 45);
    t.elapsed().as_secs_f64() * 1e3
}

/// Time, in ms, of the figure set of the case in the share link
/// `fragment` on the calling thread ([`crate::driver::figure_set_points`],
/// K 1.6, 2.2, 3.2 besides the case's); NaN for a bad link. The browser
/// side of `trackturn bench-curve --link`.
#[wasm_bindgen]
pub fn bench_figure_set_ms(fragment: &str) -> f64 {
    let Ok(preset) = crate::share::decode(fragment) else {
        return f64::NAN;
    };
    let t = web_time::Instant::now();
    let n = crate::driver::figure_set_points(&preset.params, &[1.6, 2.2, 3.2]);
    assert!(n > 0);
    t.elapsed().as_secs_f64() * 1e3
}

/// Time the reference fit of `rows` model-made rows in milliseconds
/// (`trackturn::fit::synthetic::reference_fit`; the native side is
/// `trackturn bench-fit --rows N`); NaN where it fails. Called in a Web
/// Worker, as the app's fit runs.
#[wasm_bindgen]
pub fn bench_fit_ms(rows: usize) -> f64 {
    let t = web_time::Instant::now();
    match crate::fit::synthetic::reference_fit(rows) {
        Ok(_) => t.elapsed().as_secs_f64() * 1e3,
        Err(_) => f64::NAN,
    }
}

/// A curve traced in a Web Worker (`worker.js`; the page's half is
/// [`crate::app::web_workers`]): made from a [`TraceRequest`] in RON,
/// stepped a slice at a time.
#[wasm_bindgen]
pub struct TraceJob {
    trace: SlicedTrace,
}

#[wasm_bindgen]
impl TraceJob {
    #[wasm_bindgen(constructor)]
    pub fn new(request: &str) -> Result<TraceJob, JsValue> {
        let request = TraceRequest::decode(request).map_err(|e| JsValue::from_str(&e))?;
        Ok(TraceJob {
            trace: SlicedTrace::new(&request),
        })
    }

    /// Step the tracer for about `ms` milliseconds (at least one step);
    /// the points that came, in RON.
    pub fn run_for(&mut self, ms: f64) -> String {
        let t = web_time::Instant::now();
        let points = self
            .trace
            .run_for(&mut || t.elapsed().as_secs_f64() * 1e3 >= ms);
        encode_points(&points)
    }

    /// Whether the curve is finished.
    pub fn done(&self) -> bool {
        self.trace.done()
    }
}

/// The fit, run in the page's Web Worker (`worker.js`; the page's half
/// is [`crate::app::fit_job`]): `request` is a [`FitRequest`] in RON, the
/// answer a `Result<Fit, String>` in RON; `progress(evaluations,
/// best_ssr, rows_solved, rows)` is called as the evaluations go on.
///
/// [`FitRequest`]: crate::app::fit_job::FitRequest
#[wasm_bindgen]
pub fn fit_in_worker(request: &str, progress: &js_sys::Function) -> String {
    use crate::app::fit_job::{FitRequest, encode_answer};
    let answer = FitRequest::decode(request).and_then(|r| {
        r.run(&mut |p| {
            let args = js_sys::Array::of4(
                &JsValue::from_f64(p.evaluations as f64),
                &JsValue::from_f64(p.best_ssr),
                &JsValue::from_f64(p.rows_solved as f64),
                &JsValue::from_f64(p.rows as f64),
            );
            let _ = progress.apply(&JsValue::NULL, &args);
        })
    });
    encode_answer(&answer)
}

fn location_hash() -> Option<String> {
    let hash = web_sys::window()?.location().hash().ok()?;
    (!hash.is_empty()).then_some(hash)
}

/// The browser page as the app's [`Page`]: the URL fragment by
/// `history.replaceState` (no history entries), `data-` attributes on
/// `<body>`. The app writes only what changed ([`crate::app::page::PageSync`]).
struct BrowserPage;

impl Page for BrowserPage {
    fn write_fragment(&mut self, fragment: &str) {
        if let Some(history) = web_sys::window().and_then(|w| w.history().ok()) {
            let url = format!("#{fragment}");
            let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&url));
        }
    }

    fn write_attributes(&mut self, attributes: &[(&'static str, String)]) {
        if let Some(body) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.body())
        {
            for (name, value) in attributes {
                let _ = body.set_attribute(name, value);
            }
        }
    }

    fn href(&self) -> Option<String> {
        web_sys::window()?.location().href().ok()
    }
}
