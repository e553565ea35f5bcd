//! The interactive app (feature `gui`): eframe + egui + egui_plot.
//!
//! [`TrackturnApp`] is the eframe shell: the inputs, the view, messages,
//! undo/redo, files and the layout. Each frame it
//! 1. takes file-dialog and screenshot results,
//! 2. draws the inputs panel, which edits the raw preset ([`inputs`]),
//! 3. hands the inputs to its [`Session`] ([`session`], no egui in it),
//!    which validates them and, if the parameters changed, re-solves the
//!    operating point in the same frame with one Newton run (warm started;
//!    the slow path, [`compute::rescue`] — cold solve, K homotopy, continuation search —
//!    over the next frames or on its own thread if that gives no sane
//!    point) and asks the curve set for the curves of the new inputs,
//! 4. lets the session advance the rescue and then the curves that are
//!    still being traced within a time budget, or collect what the worker
//!    threads sent, and asks for another frame if any is left,
//! 5. draws the menus ([`menu`]), the numbers panel ([`numbers`]) and the
//!    plots ([`plots`]) from that state.
//!
//! Nothing is recomputed when nothing changed. The same code runs natively
//! and in the browser: no blocking calls in the UI path (file dialogs are
//! futures, [`files`]), the per-frame budget uses `web_time::Instant`, and
//! the worker threads ([`worker`], [`TrackturnApp::with_worker_threads`])
//! are native only; the browser polls the same work within frames.

pub mod bands;
pub mod compute;
pub mod curve_set;
pub mod data;
pub mod data_window;
pub mod fields;
pub mod files;
pub mod fit_job;
pub mod inputs;
pub mod menu;
pub mod numbers;
pub mod pace;
pub mod page;
pub mod plots;
pub mod session;
pub mod soil_window;
pub mod speed;
pub mod status;
pub use status::Perf;
pub mod tabs;
pub mod tracers;
pub mod uncertainty_window;
#[cfg(target_arch = "wasm32")]
pub mod web_workers;
pub mod windows;
#[cfg(not(target_arch = "wasm32"))]
pub mod worker;

use crate::experiments::{self, Experiment, Focus};
use crate::params::Mode;
use crate::preset::{self, RawPreset};
use crate::units::{UnitChoice, UnitSystem};
use compute::{OperatingState, Pin};
use data_window::DataWindow;
use egui::util::undoer::{Settings as UndoSettings, Undoer};
use egui::{Key, KeyboardShortcut, Modifiers, RichText};
use files::{FileEvent, Files};
use inputs::{Inputs, PanelState, Request};
use serde::{Deserialize, Serialize};
pub use session::{
    CURVE_BUDGET_FRACTION, CURVE_BUDGET_MS, MAX_CURVE_BUDGET_MS, MAX_PINS, Session,
    curve_budget_ms, validate,
};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use web_time::Instant;

/// The central area's views.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Tab {
    /// The main curves, the side view and the top view at once (projector).
    Overview,
    /// All of the paper's figures against outer slip.
    Curves,
    /// Side views, contact pressure and shear stresses along the tracks.
    Tracks,
    /// The turn against the outer track's speed, with its limit speed.
    Speed,
    /// The top view, large.
    TopView,
    /// A tornado chart of the elasticities of one output in every input
    /// ([`plots::sensitivity`]).
    Sensitivity,
}

/// View settings (persisted).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct View {
    pub tab: Tab,
    /// Vertical exaggeration of the side views (1 = to scale).
    pub exaggeration: f64,
    pub show_numbers: bool,
    /// *View → Presentation*: everything larger for a projector, text and
    /// lines alike ([`PRESENTATION_ZOOM`]).
    #[serde(default)]
    pub presentation: bool,
    /// The *Sensitivity* view's output, by its JSON path
    /// ([`crate::output::Output::json_path`]; the turning radius if it is
    /// not an output of the given quantity).
    #[serde(default = "default_sensitivity_output")]
    pub sensitivity_output: String,
    /// The *Sensitivity* view shows every input, not only the largest.
    #[serde(default)]
    pub sensitivity_all: bool,
    /// *View → Units*: the display units, following the vehicle by
    /// default ([`crate::units`]); the inputs stay in file units.
    #[serde(default)]
    pub units: UnitChoice,
    /// *View → Uncertainty bands*: off, ±1σ or ±2σ on the curves, where
    /// σ are chosen ([`bands`]).
    #[serde(default)]
    pub bands: bands::BandLevel,
}

fn default_sensitivity_output() -> String {
    plots::sensitivity::DEFAULT_OUTPUT.to_string()
}

impl Default for View {
    fn default() -> Self {
        View {
            tab: Tab::Overview,
            exaggeration: 1.0,
            show_numbers: true,
            presentation: false,
            sensitivity_output: default_sensitivity_output(),
            sensitivity_all: false,
            units: UnitChoice::default(),
            bands: bands::BandLevel::Off,
        }
    }
}

/// Below this width (points) the app is one column: a phone or a small
/// tablet in the browser.
pub const NARROW_WIDTH: f32 = 800.0;

/// The zoom of *View → Presentation*: text, lines and markers 1.4 times
/// their size. Switching it on hides the numbers panel, so that a
/// 1280×720 projector still shows the overview's six plots.
pub const PRESENTATION_ZOOM: f32 = 1.4;

/// What is saved between sessions (eframe persistence).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Persisted {
    pub inputs: Inputs,
    pub view: View,
}

/// A message for the user (file results, load errors).
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub text: String,
    pub error: bool,
}

/// A case to open the app on (`trackturn gui --preset … --soil …`): the
/// raw preset, where it came from, and the library soil it was given.
#[derive(Debug, Clone)]
pub struct StartCase {
    pub raw: RawPreset,
    /// The preset's id or file, shown as the inputs' source.
    pub source: String,
    /// The library soil's id, if the case's soil is one.
    pub library_soil: Option<String>,
}

/// The app.
pub struct TrackturnApp {
    pub inputs: Inputs,
    panel: PanelState,
    /// Undo and redo of the inputs (Edit menu, Ctrl/Cmd+Z,
    /// Ctrl/Cmd+Shift+Z): a step is recorded once the inputs have settled
    /// (no pointer button down, no text being typed), so a whole slider
    /// drag is one step.
    history: Undoer<Inputs>,
    /// Inputs → validate → solve → rescue → curves → pins ([`Session`]).
    session: Session,
    files: Files,
    shots: (
        Sender<Arc<egui::ColorImage>>,
        Receiver<Arc<egui::ColorImage>>,
    ),
    pub message: Option<Message>,
    pub view: View,
    pub perf: Perf,
    /// The inputs came from the last session.
    restored: bool,
    /// The presentation setting the zoom was last set for (the user's own
    /// zoom, Ctrl +/−, is left alone otherwise).
    zoom_for: Option<bool>,
    /// Why the page's share link could not be opened (web).
    pub share_error: Option<String>,
    /// The page the app runs in, if any (the browser build,
    /// [`TrackturnApp::with_page`]), and what was last mirrored to it.
    page: Option<page::PageSync>,
    /// The guided experiment open (*Experiments* menu), shown above the plots.
    experiment: Option<&'static Experiment>,
    /// The *Data and fit* window: the measurements, the free parameters and
    /// the fit ([`DataWindow`]).
    data_window: DataWindow,
    /// *Soil from tests* ([`soil_window`]).
    soil_window: soil_window::SoilWindow,
    /// The σ of the curves' points ([`bands`]) and their window.
    bands: bands::Bands,
    uncertainty_window: uncertainty_window::UncertaintyWindow,
}

fn default_inputs() -> Inputs {
    let raw = preset::load_builtin(preset::DEFAULT_PRESET)
        .expect("the default preset is valid")
        .to_raw();
    Inputs::of_preset(raw, preset::DEFAULT_PRESET.to_string())
}

impl Default for TrackturnApp {
    fn default() -> Self {
        Self::with_inputs(default_inputs(), View::default())
    }
}

impl TrackturnApp {
    /// Trace the curves on `threads` worker threads and run the slow path
    /// of the operating point on its own thread ([`Session::with_worker_threads`],
    /// native only): frames then carry no curve work at all. The native
    /// window uses it; tests and the browser poll within a frame budget.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn with_worker_threads(mut self, threads: usize) -> Self {
        self.session = std::mem::take(&mut self.session).with_worker_threads(threads);
        self
    }

    /// Trace the curves on `tracers` ([`Session::with_curve_tracers`]: the
    /// browser's Web Workers).
    pub fn with_curve_tracers(mut self, tracers: Box<dyn tracers::Tracers>) -> Self {
        self.session = std::mem::take(&mut self.session).with_curve_tracers(tracers);
        self
    }

    /// The app with the last session's state from `storage`, if any and
    /// still valid, else the default preset.
    pub fn new(storage: Option<&dyn eframe::Storage>) -> Self {
        let persisted: Option<Persisted> =
            storage.and_then(|s| eframe::get_value(s, eframe::APP_KEY));
        match persisted {
            Some(p) if validate(&p.inputs.raw).is_ok() => {
                let mut app = Self::with_inputs(p.inputs, p.view);
                app.restored = true;
                app
            }
            Some(_) => TrackturnApp {
                message: Some(Message {
                    text: "The last session's inputs are no longer valid; the default preset is loaded."
                        .into(),
                    error: true,
                }),
                ..Self::default()
            },
            None => Self::default(),
        }
    }

    /// The app for a page opened with a URL `fragment` (a share link): the
    /// link's case if it decodes, else the default preset with the reason;
    /// without a fragment, as [`TrackturnApp::new`].
    pub fn new_with_link(storage: Option<&dyn eframe::Storage>, fragment: Option<&str>) -> Self {
        let Some(fragment) = fragment.filter(|f| !f.trim_start_matches('#').is_empty()) else {
            return Self::new(storage);
        };
        let view = storage
            .and_then(|s| eframe::get_value::<Persisted>(s, eframe::APP_KEY))
            .map(|p| p.view)
            .unwrap_or_default();
        match crate::share::decode(fragment) {
            Ok(p) => {
                let raw = p.to_raw();
                let inputs = Inputs::of_preset(raw, "shared link".to_string());
                Self::with_inputs(inputs, view)
            }
            Err(e) => {
                let mut app = Self::with_inputs(default_inputs(), view);
                app.error(format!(
                    "This link could not be opened: {e}. The default preset is loaded."
                ));
                app.share_error = Some(e.to_string());
                app
            }
        }
    }

    /// The app on `case` (from `trackturn gui --preset …`), with the last
    /// session's view from `storage`.
    pub fn new_with_case(storage: Option<&dyn eframe::Storage>, case: StartCase) -> Self {
        let view = storage
            .and_then(|s| eframe::get_value::<Persisted>(s, eframe::APP_KEY))
            .map(|p| p.view)
            .unwrap_or_default();
        let mut inputs = Inputs::of_preset(case.raw, case.source);
        inputs.library_soil = case.library_soil;
        Self::with_inputs(inputs, view)
    }

    /// The URL fragment of the current inputs (a share link), if valid.
    pub fn share_fragment(&self) -> Option<String> {
        self.session.share_fragment()
    }

    fn with_inputs(inputs: Inputs, view: View) -> Self {
        let mut app = TrackturnApp {
            inputs,
            panel: PanelState::default(),
            history: Undoer::with_settings(UndoSettings {
                max_undos: 200,
                // A change is a step as soon as the inputs settle
                // ([`TrackturnApp::record_history`] feeds only then).
                stable_time: 0.0,
                auto_save_interval: f32::INFINITY,
            }),
            session: Session::new(),
            files: Files::default(),
            shots: channel(),
            message: None,
            view,
            perf: Perf::default(),
            restored: false,
            zoom_for: None,
            share_error: None,
            page: None,
            experiment: None,
            data_window: DataWindow::default(),
            soil_window: Default::default(),
            bands: Default::default(),
            uncertainty_window: Default::default(),
        };
        app.refresh();
        app
    }

    /// What is saved between sessions.
    pub fn persisted(&self) -> Persisted {
        Persisted {
            inputs: self.inputs.clone(),
            view: self.view.clone(),
        }
    }

    /// The result shown now.
    pub fn operating_state(&self) -> Option<&OperatingState> {
        self.session.operating_state()
    }

    /// The validation error of the current inputs, if any.
    pub fn input_error(&self) -> Option<&str> {
        self.session.input_error()
    }

    pub fn pins(&self) -> &[Pin] {
        self.session.pins()
    }

    /// Curves wanted now and how many are still being computed.
    pub fn curve_progress(&self) -> (usize, usize) {
        self.session.curve_progress()
    }

    /// The sensitivities of the point shown, once the *Sensitivity* view
    /// computed them for its inputs and point ([`Session::sensitivities`]).
    pub fn sensitivities(&self) -> Option<&session::SensitivityState> {
        self.session.sensitivities()
    }

    /// How many times the sensitivities were computed.
    pub fn sensitivity_runs(&self) -> usize {
        self.session.sensitivity_runs()
    }

    /// Validate the inputs and solve what changed ([`Session::refresh`]).
    fn refresh(&mut self) {
        self.session
            .refresh(&self.inputs.raw, &self.inputs.curve_ks);
    }

    /// Advance the search and the curves within the frame's budget.
    fn work_curves(&mut self, dt_ms: f64) {
        self.perf.curve_points_last_frame = self.session.work(dt_ms);
        self.perf.last_curve_set_ms = self.session.last_curve_set_ms();
    }

    /// Load a built-in preset (replaces every input).
    pub fn load_builtin(&mut self, id: &str) {
        match preset::load_builtin(id) {
            Ok(p) => {
                self.set_preset(p.to_raw(), id.to_string());
                self.message = None;
            }
            Err(e) => self.error(format!("Could not load preset {id}: {e}")),
        }
    }

    fn set_preset(&mut self, raw: RawPreset, source: String) {
        self.inputs.reference = raw.clone();
        self.inputs.raw = raw;
        self.inputs.source = source;
        self.inputs.library_soil = None;
        self.session.forget_warm_start();
        self.restored = false;
    }

    /// Open a guided experiment: its starting case becomes the loaded preset
    /// (one step to undo), its view is shown, and its card above the plots
    /// says what to change and what to watch.
    pub fn open_experiment(&mut self, id: &str) {
        let Some(e) = experiments::find(id) else {
            self.error(format!("There is no experiment {id}."));
            return;
        };
        match e.case.raw_preset() {
            Ok(raw) => {
                self.set_preset(raw, format!("experiment: {}", e.id));
                self.inputs.library_soil = e.case.soil.map(str::to_string);
                self.inputs.curve_ks = inputs::DEFAULT_CURVE_KS.to_vec();
                self.panel.ks_text = None;
                self.view.tab = match e.focus {
                    Focus::Curves => Tab::Curves,
                    Focus::Tracks => Tab::Tracks,
                    Focus::Speed => Tab::Speed,
                };
                self.experiment = Some(e);
                self.message = None;
            }
            Err(err) => self.error(format!("Could not open the experiment: {err}")),
        }
    }

    /// The guided experiment open, if any.
    pub fn experiment(&self) -> Option<&'static Experiment> {
        self.experiment
    }

    /// The open experiment's card: the question, what to change, what to
    /// watch, and where the model departs from the paper.
    /// The open experiment's card: its title (and Close), then what to try,
    /// what to watch and where this model departs from the paper. In
    /// presentation mode the card is one line that opens on a click (the
    /// plots get the room).
    fn experiment_ui(&mut self, ui: &mut egui::Ui) {
        let Some(e) = self.experiment else { return };
        let mut close = false;
        egui::Frame::group(ui.style()).show(ui, |ui| {
            let id = ui.make_persistent_id(("experiment card", e.id, self.view.presentation));
            let mut state = egui::collapsing_header::CollapsingState::load_with_default_open(
                ui.ctx(),
                id,
                !self.view.presentation,
            );
            let header = ui.horizontal(|ui| {
                state.show_toggle_button(ui, egui::collapsing_header::paint_default_icon);
                // The title opens and closes the card too (a click from
                // the back of a room need not find the arrow).
                let title =
                    egui::Label::new(RichText::new(format!("Experiment: {}", e.title)).strong())
                        .sense(egui::Sense::click());
                if ui.add(title).on_hover_text(e.finding).clicked() {
                    state.toggle(ui);
                }
                if ui.small_button("Close").clicked() {
                    close = true;
                }
            });
            state.show_body_indented(&header.response, ui, |ui| {
                ui.label(format!("Try: {}", e.change));
                ui.label(format!("Watch: {}", e.watch));
                if let Some(d) = e.departs {
                    ui.label(RichText::new(format!("This model and the paper: {d}")).italics());
                }
            });
        });
        if close {
            self.experiment = None;
        }
    }

    /// Put a library vehicle under the case ([`Inputs::pick_vehicle`]).
    pub fn pick_vehicle(&mut self, id: &str) {
        match self.inputs.pick_vehicle(id) {
            Ok(()) => self.session.forget_warm_start(),
            Err(e) => self.error(format!("Could not load vehicle {id}: {e}")),
        }
    }

    /// Put the vehicle on a library soil ([`Inputs::pick_soil`]).
    pub fn pick_soil(&mut self, id: &str) {
        match self.inputs.pick_soil(id) {
            Ok(()) => self.session.forget_warm_start(),
            Err(e) => self.error(format!("Could not load soil {id}: {e}")),
        }
    }

    /// The inputs being edited.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Open a preset from RON text (what a file dialog returns). An invalid
    /// preset shows its error and leaves every input as it was.
    pub fn open_preset_text(&mut self, name: &str, text: &str) {
        match preset::parse_preset(text) {
            Ok(p) => {
                self.set_preset(p.to_raw(), name.to_string());
                self.info(format!("Opened {name}: {}", p.name));
            }
            Err(e) => self.error(format!(
                "Could not open {name}: {e}. The inputs are unchanged."
            )),
        }
    }

    fn error(&mut self, text: String) {
        self.message = Some(Message { text, error: true });
    }

    fn info(&mut self, text: String) {
        self.message = Some(Message { text, error: false });
    }

    /// Pin the current result (operating point, profiles and curves).
    pub fn pin(&mut self) {
        if let Err(e) = self.session.pin() {
            self.error(e);
        }
    }

    pub fn clear_pins(&mut self) {
        self.session.clear_pins();
    }

    /// Back to the inputs before the last change (its whole drag).
    pub fn undo(&mut self) {
        if let Some(prev) = self.history.undo(&self.inputs).cloned() {
            self.apply_history(prev);
        }
    }

    /// Forward again to the inputs an undo left.
    pub fn redo(&mut self) {
        if let Some(next) = self.history.redo(&self.inputs).cloned() {
            self.apply_history(next);
        }
    }

    pub fn can_undo(&self) -> bool {
        self.history.has_undo(&self.inputs)
    }

    pub fn can_redo(&self) -> bool {
        self.history.has_redo(&self.inputs)
    }

    fn apply_history(&mut self, inputs: Inputs) {
        if inputs.curve_ks != self.inputs.curve_ks {
            self.panel.ks_text = None;
        }
        self.inputs = inputs;
        self.restored = false;
    }

    /// Every input back to the loaded preset's, the steering ratios of the
    /// curves to the paper's three: one step to undo.
    pub fn reset_all(&mut self) {
        self.inputs.raw = self.inputs.reference.clone();
        self.inputs.library_soil = None;
        self.inputs.curve_ks = inputs::DEFAULT_CURVE_KS.to_vec();
        self.panel.ks_text = None;
    }

    /// Set the zoom when *Presentation* is switched (or restored on).
    fn apply_presentation(&mut self, ctx: &egui::Context) {
        let on = self.view.presentation;
        if self.zoom_for != Some(on) {
            if self.zoom_for.is_some() || on {
                ctx.set_zoom_factor(if on { PRESENTATION_ZOOM } else { 1.0 });
            }
            if on {
                // Room for the plots: the numbers panel off (View menu
                // brings it back), the inputs folded to a strip.
                self.view.show_numbers = false;
            }
            self.panel.folded = on;
            self.zoom_for = Some(on);
        }
    }

    /// Record the inputs as an undo step once they have settled: no
    /// pointer button held (a slider drag in progress) and no text field
    /// being typed in. Two settled frames with the same inputs make the step.
    fn record_history(&mut self, ctx: &egui::Context) {
        let settled = !ctx.input(|i| i.pointer.any_down()) && !ctx.egui_wants_keyboard_input();
        if settled {
            let now = ctx.input(|i| i.time);
            self.history.feed_state(now, &self.inputs);
        }
    }

    /// Ctrl/Cmd+Shift+Z (or Ctrl+Y) redoes, Ctrl/Cmd+Z undoes, unless a
    /// text field has the keyboard (its own undo then).
    fn undo_shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let redo = KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
        let redo_y = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
        let undo = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
        if ctx.input_mut(|i| i.consume_shortcut(&redo) || i.consume_shortcut(&redo_y)) {
            self.redo();
        } else if ctx.input_mut(|i| i.consume_shortcut(&undo)) {
            self.undo();
        }
    }

    fn handle(&mut self, request: Request) {
        match request {
            Request::LoadBuiltin(id) => self.load_builtin(id),
            Request::Reset => {
                self.inputs.raw = self.inputs.reference.clone();
                self.inputs.library_soil = None;
            }
            Request::PickVehicle(id) => self.pick_vehicle(id),
            Request::PickSoil(id) => self.pick_soil(id),
            Request::SwitchMode(to_slip) => {
                let pt = self.session.converged_point();
                let op = &mut self.inputs.raw.operation;
                op.mode = if to_slip {
                    Mode::OuterSlip(pt.map_or(0.2, |p| (p.outer_slip * 1e4).round() / 1e4))
                } else {
                    Mode::DrawbarPull(pt.map_or(0.0, |p| (p.drawbar_pull_n * 10.0).round() / 10.0))
                };
            }
        }
    }

    fn poll_io(&mut self, ctx: &egui::Context) {
        for event in self.files.poll() {
            match event {
                FileEvent::Opened { name, text } => self.open_preset_text(&name, &text),
                FileEvent::OpenedMeasurements { name, text } => {
                    self.import_measurements_text(&name, &text)
                }
                FileEvent::OpenedPlateTests { name, text } => {
                    self.load_plate_tests_text(&name, &text)
                }
                FileEvent::OpenedShearTests { name, text } => {
                    self.load_shear_tests_text(&name, &text)
                }
                FileEvent::Saved { name } => self.info(format!("Saved {name}")),
                FileEvent::Failed(e) => self.error(e),
                FileEvent::Cancelled => {}
            }
        }
        let shots: Vec<_> = self.shots.1.try_iter().collect();
        for image in shots {
            match files::png_bytes(&image) {
                Ok(bytes) => self
                    .files
                    .save("trackturn.png", ("PNG image", "png"), bytes),
                Err(e) => self.error(e),
            }
        }
        if self.files.open_dialogs > 0 {
            // Poll again soon for the dialog's answer.
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
    }

    /// The display units now: the View menu's choice, for the vehicle of
    /// the inputs where it follows the vehicle.
    pub fn units(&self) -> UnitSystem {
        self.view.units.system(self.inputs.raw.vehicle.weight_n)
    }

    /// The inputs panel (left, or collapsible on top when narrow).
    fn inputs_panel_ui(&mut self, ui: &mut egui::Ui) {
        if self.restored {
            ui.horizontal_wrapped(|ui| {
                ui.label(RichText::new("Restored from your last session.").italics());
                if ui.small_button("Load the default preset").clicked() {
                    self.load_builtin(preset::DEFAULT_PRESET);
                }
            });
        }
        let error = self.input_error().map(str::to_string);
        let units = self.units();
        let request = inputs::inputs_ui(
            ui,
            &mut self.inputs,
            &mut self.panel,
            error.as_deref(),
            units,
        );
        if let Some(r) = request {
            self.handle(r);
        }
    }

    /// The tab's plots one under the other, each as wide as the screen (the
    /// narrow layout), then the numbers.
    fn plots_column_ui(&self, ui: &mut egui::Ui) {
        if self.session.operating_state().is_none() {
            return;
        }
        if let Some(layout) = &tabs::entry(self.view.tab).layout {
            self.with_plot_data(true, |data| tabs::column_ui(ui, layout, data));
        }
        if self.view.show_numbers {
            egui::CollapsingHeader::new("Numbers")
                .default_open(false)
                .show(ui, |ui| {
                    numbers::numbers_ui(
                        ui,
                        self.session.operating_state(),
                        self.session.speed().limit(),
                        self.units(),
                    )
                });
        }
    }

    /// Call `draw` with what the plots need, if there is a result to show;
    /// `scrolls_column`: the narrow layout ([`plots::PlotData::scrolls_column`]).
    fn with_plot_data(&self, scrolls_column: bool, draw: impl FnOnce(&plots::PlotData)) {
        let Some(op) = self.session.operating_state() else {
            return;
        };
        let set = self.session.curve_set();
        let (curves, ghosts) = (set.curves(), set.ghosts());
        let data = plots::PlotData {
            scrolls_column,
            ..self.plot_data(op, &curves, &ghosts)
        };
        draw(&data);
    }

    fn plot_data<'a>(
        &'a self,
        op: &'a OperatingState,
        curves: &'a [&'a compute::Curve],
        ghosts: &'a [&'a compute::Curve],
    ) -> plots::PlotData<'a> {
        plots::PlotData {
            curves,
            ghosts,
            current_ghost: self.session.curve_set().ghost().is_some(),
            set_ks: &self.inputs.curve_ks,
            current_k: op.params.operation.steering_ratio,
            point: op.solution.converged_point(),
            params: &op.params,
            pins: self.session.pins(),
            exaggeration: self.view.exaggeration,
            scrolls_column: false,
            measured: self.data_window.measurements(),
            units: self.units(),
            speed: Some(self.session.speed()),
            bands: Some(&self.bands),
            band_level: self.view.bands,
            one_row_legend: self.view.presentation,
        }
    }

    /// The tab's plots filling the central area (the wide layout).
    fn plots_ui(&self, ui: &mut egui::Ui) {
        if let Some(layout) = &tabs::entry(self.view.tab).layout {
            self.with_plot_data(false, |data| tabs::plots_ui(ui, layout, data));
        }
    }

    /// The *Sensitivity* view, with its choices (output, show all) in the
    /// persisted view; the numbers below it in the one-column layout.
    fn sensitivity_ui(&mut self, ui: &mut egui::Ui, narrow: bool, height: f32) {
        let units = self.units();
        plots::sensitivity::sensitivity_ui(
            ui,
            &mut self.view.sensitivity_output,
            &mut self.view.sensitivity_all,
            self.session.operating_state(),
            self.session.sensitivities(),
            height,
            units,
        );
        if narrow && self.view.show_numbers {
            egui::CollapsingHeader::new("Numbers")
                .default_open(false)
                .show(ui, |ui| {
                    numbers::numbers_ui(
                        ui,
                        self.session.operating_state(),
                        self.session.speed().limit(),
                        self.units(),
                    )
                });
        }
    }

    /// The whole UI inside `ui` (what [`eframe::App::ui`] calls; tests
    /// drive it on a bare context).
    pub fn ui_root(&mut self, ui: &mut egui::Ui) {
        let t0 = Instant::now();
        let ctx = ui.ctx().clone();
        self.poll_io(&ctx);
        self.apply_presentation(&ctx);
        self.undo_shortcuts(&ctx);
        egui::Panel::top("menu").show(ui, |ui| self.menu_ui(ui));
        // Below NARROW_WIDTH (a phone, a small tablet): one column, the
        // inputs collapsible above the plots, no numbers panel beside them.
        // A projector's zoom keeps the wide layout on a 1024-pixel screen
        // (the plots side by side): the threshold is in screen pixels there.
        let threshold = if self.view.presentation {
            NARROW_WIDTH / PRESENTATION_ZOOM
        } else {
            NARROW_WIDTH
        };
        let narrow = ui.available_width() < threshold;
        self.inputs_side_ui(ui, narrow);
        self.record_history(&ctx);
        // Same frame: solve what the panel changed, then advance the curves.
        let t_solver = Instant::now();
        self.refresh();
        let dt_ms = f64::from(ctx.input(|i| i.stable_dt)) * 1e3;
        self.work_curves(dt_ms);
        // Only while the view is shown, and only if the point or the
        // inputs changed (cached by both).
        if self.view.tab == Tab::Sensitivity {
            self.session.update_sensitivities();
        }
        let solver_ms = t_solver.elapsed().as_secs_f64() * 1e3;
        // The comparison with measurements (over frames) and the fit's result.
        let params = self.session.operating_state().map(|o| &o.params);
        self.data_window.update(&ctx, params);
        self.work_bands(&ctx);
        if self.view.show_numbers && !narrow {
            egui::Panel::right("numbers")
                .resizable(true)
                .default_size(270.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| {
                        numbers::numbers_ui(
                            ui,
                            self.session.operating_state(),
                            self.session.speed().limit(),
                            self.units(),
                        );
                        self.perf_ui(ui);
                    });
                });
        }
        egui::CentralPanel::default().show(ui, |ui| self.central_ui(ui, narrow));
        self.data_window_ui(&ctx);
        self.soil_window_ui(&ctx);
        self.uncertainty_window_ui(&ctx);
        if self.session.works_in_frame() {
            ctx.request_repaint();
        } else if self.session.busy() {
            ctx.request_repaint_after(pace::WAITING_REPAINT);
        }
        self.sync_page(&ctx);
        self.perf
            .record(t0.elapsed().as_secs_f64() * 1e3, solver_ms);
    }

    /// The inputs panel: on the left, or (`narrow`) collapsible on top.
    fn inputs_side_ui(&mut self, ui: &mut egui::Ui, narrow: bool) {
        if narrow {
            let height = 0.6 * ui.available_height();
            egui::Panel::top("inputs_narrow").show(ui, |ui| {
                egui::CollapsingHeader::new("Inputs")
                    .default_open(false)
                    .show(ui, |ui| {
                        // min_scrolled_height: the panel's height of the
                        // frame before (collapsed, tiny) would otherwise
                        // hold the scroll area at egui's 64 points.
                        egui::ScrollArea::vertical()
                            .max_height(height)
                            .min_scrolled_height(height)
                            .show(ui, |ui| self.inputs_panel_ui(ui));
                    });
            });
        } else if self.view.presentation && self.panel.folded {
            // A projector: the plots get the whole width; *Inputs* in the
            // menu bar unfolds the inputs (a drawer).
        } else {
            egui::Panel::left("inputs")
                .resizable(true)
                .default_size(300.0)
                .show(ui, |ui| self.inputs_panel_ui(ui));
        }
    }

    /// The central area: status, toolbar, the experiment's card and the
    /// tab's view, wide or (`narrow`) in one scrolled column.
    fn central_ui(&mut self, ui: &mut egui::Ui, narrow: bool) {
        self.status_ui(ui);
        self.toolbar_ui(ui);
        self.experiment_ui(ui);
        ui.separator();
        if self.view.tab == Tab::Sensitivity {
            let height = if narrow {
                f32::INFINITY
            } else {
                ui.available_height()
            };
            egui::ScrollArea::vertical().show(ui, |ui| self.sensitivity_ui(ui, narrow, height));
        } else if narrow {
            egui::ScrollArea::vertical().show(ui, |ui| self.plots_column_ui(ui));
        } else {
            self.plots_ui(ui);
        }
    }

    /// Mirror the state to the page the app runs in ([`TrackturnApp::with_page`]),
    /// each time the state changed: the share link into the URL, and the
    /// solver's result into `data-` attributes.
    pub fn with_page(mut self, page: Box<dyn page::Page>) -> Self {
        self.page = Some(page::PageSync::new(page));
        self
    }

    /// The page's address with the current case, if the app runs in a page.
    pub fn page_href(&self) -> Option<String> {
        self.page.as_ref().and_then(|p| p.href())
    }
}

impl eframe::App for TrackturnApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.ui_root(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.persisted());
    }

    /// Window state is egui's; parameters are ours ([`Persisted`]).
    fn persist_egui_memory(&self) -> bool {
        true
    }
}

/// Open the native window, on `case` (a raw preset and its name, from
/// `trackturn gui --preset …`) or else the last session's. The environment variables
/// `TRACKTURN_MEASUREMENTS=path.csv`, `TRACKTURN_PLATE_TESTS=path.csv` and
/// `TRACKTURN_SHEAR_TESTS=path.csv` read those files at start, as *File →
/// Import measurements…* and the buttons of *Soil from tests* would (for
/// scripted runs and screenshots, where no file dialog can be clicked).
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(case: Option<StartCase>) -> eframe::Result {
    type Loader = fn(&mut TrackturnApp, &str, &str);
    let preloads: [(&str, Loader); 3] = [
        (
            "TRACKTURN_MEASUREMENTS",
            TrackturnApp::import_measurements_text,
        ),
        ("TRACKTURN_PLATE_TESTS", TrackturnApp::load_plate_tests_text),
        ("TRACKTURN_SHEAR_TESTS", TrackturnApp::load_shear_tests_text),
    ];
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("trackturn: steady turning of a tracked vehicle on soft soil")
            .with_inner_size([1280.0, 720.0])
            .with_min_inner_size([800.0, 500.0]),
        ..Default::default()
    };
    eframe::run_native(
        "trackturn",
        options,
        Box::new(move |cc| {
            // One worker per core: the curves of the set are traced side by
            // side while the window's thread only draws.
            let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
            let app = match case {
                Some(case) => TrackturnApp::new_with_case(cc.storage, case),
                None => TrackturnApp::new(cc.storage),
            };
            let mut app = app.with_worker_threads(cores.min(4));
            for (var, load) in preloads {
                let Some(path) = std::env::var_os(var).map(std::path::PathBuf::from) else {
                    continue;
                };
                let name = path.display().to_string();
                match std::fs::read_to_string(&path) {
                    Ok(text) => load(&mut app, &name, &text),
                    Err(e) => app.error(format!("Could not read {name}: {e}")),
                }
            }
            Ok(Box::new(app))
        }),
    )
}
