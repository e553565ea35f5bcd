//! Measured data and fitting in the app (issue 10, items 2 and 3): the
//! imported measurements ([`Data`]), the model's agreement with them
//! computed over frames ([`measured::Comparing`], one solver run a step, within a frame
//! budget), the fit of chosen inputs ([`FitJob`]: natively on a thread of
//! its own, in the browser in a Web Worker; the UI never waits) and the
//! *Data and fit* window that shows all of it.
//!
//! The measurements are not inputs: they are not undone, not saved with the
//! session, and *File → Clear measurements* removes them. Applying a fit
//! puts its estimates into the inputs, one undo step like any other change.

use super::fields::{self, Field};
use super::fit_job::{FitDone, FitJob};
use super::{Message, TrackturnApp};
use crate::fit::{self, Fit};
use crate::machine;
use crate::measured::{
    self, Agreement, Comparing, Comparison, GivenKind, Measured, Measurements, Row,
};
use crate::output::{self, Output, Unit};
use crate::params::Params;
use egui::RichText;
use std::sync::Arc;
use web_time::Instant;

/// How long a frame may spend on the comparison's solves, ms (a row is one
/// solve, 0.3–2 ms; 30 rows take a few frames).
pub const COMPARE_BUDGET_MS: f64 = 6.0;

/// Imported measurements and the model's agreement with them.
pub struct Data {
    /// The file's name.
    pub name: String,
    pub measurements: Arc<Measurements>,
    /// The comparison for these parameters, once computed.
    comparison: Option<(Params, Comparison)>,
    /// The comparison being computed, row by row.
    comparing: Option<Comparing<Arc<Measurements>>>,
}

impl Data {
    pub fn new(name: String, measurements: Measurements) -> Data {
        Data {
            name,
            measurements: Arc::new(measurements),
            comparison: None,
            comparing: None,
        }
    }

    /// The comparison with the model of `params`, if computed for them.
    pub fn comparison_for(&self, params: &Params) -> Option<&Comparison> {
        self.comparison
            .as_ref()
            .filter(|(p, _)| p == params)
            .map(|(_, c)| c)
    }

    /// Compute the comparison for `params` if it is not computed yet, one
    /// solver run at a time until `budget_ms` is spent (at least one). Returns whether
    /// work is left for another frame.
    pub fn work(&mut self, params: &Params, budget_ms: f64) -> bool {
        if self.comparison_for(params).is_some() {
            self.comparing = None;
            return false;
        }
        if self.comparing.as_ref().is_none_or(|c| &c.params != params) {
            let data = Arc::clone(&self.measurements);
            self.comparing = Some(Comparing::new(params.clone(), data));
        }
        let Some(job) = self.comparing.as_mut() else {
            return false;
        };
        let start = Instant::now();
        let mut out_of_time = || start.elapsed().as_secs_f64() * 1e3 > budget_ms;
        let Some(comparison) = machine::run_within(job, |_| {}, &mut out_of_time) else {
            return true;
        };
        self.comparing = None;
        self.comparison = Some((params.clone(), comparison));
        false
    }
}

/// Where a row sits on the curve plots (against outer slip): its outer
/// slip, given or measured; `None` if neither (a drawbar-pull row without a
/// measured slip is not drawn).
pub fn row_slip(data: &Measurements, row: &Row) -> Option<f64> {
    match data.given {
        GivenKind::OuterSlip => Some(row.given),
        GivenKind::DrawbarPull => {
            let slip = Output::of(&output::OUTER_SLIP);
            let i = data.quantities.iter().position(|o| *o == slip)?;
            row.values.get(i).copied().flatten().map(|m| m.value)
        }
    }
}

/// A row's value of `out`, measured (or given: the drawbar pull of a file
/// that gives it), in the output's unit.
pub fn row_value(data: &Measurements, row: &Row, out: &Output) -> Option<Measured> {
    if data.given == GivenKind::DrawbarPull && *out == Output::of(&output::DRAWBAR_PULL) {
        return Some(Measured {
            value: row.given,
            sigma: None,
        });
    }
    let i = data.quantities.iter().position(|o| o == out)?;
    row.values.get(i).copied().flatten()
}

/// A number with its unit, four significant digits: "1.234 cm", "0.01234".
pub fn fmt_value(x: f64, unit: &str) -> String {
    let s = fmt_sig(x);
    if unit.is_empty() {
        s
    } else {
        format!("{s} {unit}")
    }
}

/// Four significant digits (plain notation between 10⁻³ and 10⁵).
pub fn fmt_sig(x: f64) -> String {
    if !x.is_finite() {
        return "–".to_string();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        return format!("{x:.3e}");
    }
    let digits = if a == 0.0 {
        3
    } else {
        (3 - a.log10().floor() as i32).clamp(0, 6) as usize
    };
    format!("{x:.digits$}")
}

/// An output's unit as written ("" for a pure number).
pub fn unit_of(out: &Output) -> &'static str {
    match out.quantity.unit {
        Unit::One => "",
        u => u.symbol(),
    }
}

/// The numeric inputs a fit may free: the field table's soil and vehicle
/// rows, without those that only draw (no output depends on them).
pub fn free_candidates() -> (Vec<&'static Field>, Vec<&'static Field>) {
    let useful = |f: &&'static Field| !f.meaning.contains("drawing only");
    let soil = [
        fields::SOIL_SINKAGE,
        fields::SOIL_SHEAR,
        fields::SOIL_SLIP_SINKAGE,
        fields::SOIL_BULLDOZING,
    ]
    .into_iter()
    .flatten()
    .filter(useful)
    .collect();
    let vehicle = fields::VEHICLE.iter().filter(useful).collect();
    (soil, vehicle)
}

/// The field of a dotted preset path.
pub fn field_of(path: &str) -> Option<&'static Field> {
    fields::all_tables()
        .into_iter()
        .flatten()
        .find(|f| f.path == path)
}

/// The fit panel's state: the free parameters chosen and the job.
#[derive(Default)]
pub struct FitPanel {
    /// The *Data and fit* window is open.
    pub open: bool,
    /// The free parameters, by path, in the field table's order.
    pub free: Vec<&'static str>,
    pub job: FitJob,
}

impl TrackturnApp {
    /// Import measurements from CSV text (what the file dialog or an upload
    /// returns). A bad file shows its line and column and changes nothing.
    pub fn import_measurements_text(&mut self, name: &str, text: &str) {
        match measured::parse_csv(text) {
            Ok(m) => {
                let quantities: Vec<String> = m.quantities.iter().map(|q| q.symbol()).collect();
                self.info(format!(
                    "Imported {name}: {} rows measuring {}.",
                    m.rows.len(),
                    quantities.join(", ")
                ));
                self.data = Some(Data::new(name.to_string(), m));
                self.fit.job = FitJob::Idle;
                self.fit.open = true;
            }
            Err(e) => self.error(format!(
                "Could not import {name}: {e}. Nothing was changed."
            )),
        }
    }

    /// Forget the measurements (and any fit of them).
    pub fn clear_measurements(&mut self) {
        if self.data.take().is_some() {
            self.info("Measurements cleared.".to_string());
        }
        self.fit.job = FitJob::Idle;
    }

    /// The measurements imported, if any.
    pub fn measurements(&self) -> Option<&Measurements> {
        self.data.as_ref().map(|d| d.measurements.as_ref())
    }

    /// The model's agreement with the measurements, once computed for the
    /// parameters shown (only while the *Data and fit* window is open).
    pub fn comparison(&self) -> Option<&Comparison> {
        let params = &self.session.operating_state()?.params;
        self.data.as_ref()?.comparison_for(params)
    }

    /// Open or close the *Data and fit* window.
    pub fn show_data_window(&mut self, open: bool) {
        self.fit.open = open;
    }

    /// Free or fix a parameter of the fit (a field path).
    pub fn set_free(&mut self, path: &'static str, free: bool) {
        self.fit.free.retain(|p| *p != path);
        if free {
            self.fit.free.push(path);
        }
    }

    /// Start a fit of the free parameters from the current inputs.
    pub fn start_fit(&mut self) {
        let Some(data) = self.data.as_ref() else {
            self.error("Import measurements first (File menu: Import measurements…).".into());
            return;
        };
        if self.fit.free.is_empty() {
            self.error("Choose at least one parameter to fit.".into());
            return;
        }
        self.fit.job = FitJob::start(
            self.inputs.raw.clone(),
            Arc::clone(&data.measurements),
            self.fit.free.clone(),
        );
    }

    /// Whether a fit is running.
    pub fn fit_running(&self) -> bool {
        self.fit.job.running()
    }

    /// The last fit's result, if done.
    pub fn fit_result(&self) -> Option<&Result<Fit, String>> {
        match &self.fit.job {
            FitJob::Done(d) => Some(&d.result),
            _ => None,
        }
    }

    /// Put the fit's estimates into the inputs (one undo step: the history
    /// records it once the inputs settle).
    pub fn apply_fit(&mut self) {
        let FitJob::Done(done) = &self.fit.job else {
            return;
        };
        let Ok(fit) = &done.result else { return };
        for e in &fit.parameters {
            if let Some(f) = field_of(&e.name)
                && e.value.is_finite()
            {
                *(f.get)(&mut self.inputs.raw) = e.value;
            }
        }
        self.restored = false;
        self.message = Some(Message {
            text: "The fitted values are now the inputs (Edit menu: Undo takes them back).".into(),
            error: false,
        });
    }

    /// The page's `data-` attributes of the measurements and the fit: rows
    /// imported, the fit's state (`idle`, `running`, `done`, `failed`), its
    /// evaluations so far and, once done, "path=value" of each estimate.
    pub(super) fn fit_attributes(&self) -> Vec<(&'static str, String)> {
        let rows = self.data.as_ref().map_or(0, |d| d.measurements.rows.len());
        let (state, evaluations, values) = match &self.fit.job {
            FitJob::Idle => ("idle", 0, String::new()),
            FitJob::Running(r) => (
                "running",
                r.progress.map_or(0, |p| p.evaluations),
                String::new(),
            ),
            FitJob::Done(d) => match &d.result {
                Ok(f) => (
                    "done",
                    f.iterations,
                    f.parameters
                        .iter()
                        .map(|e| format!("{}={}", e.name, e.value))
                        .collect::<Vec<_>>()
                        .join(";"),
                ),
                Err(_) => ("failed", 0, String::new()),
            },
        };
        vec![
            ("data-measurement-rows", rows.to_string()),
            ("data-fit", state.to_string()),
            ("data-fit-evaluations", evaluations.to_string()),
            ("data-fit-values", values),
        ]
    }

    /// Each frame: advance the comparison (only while the window is open and
    /// the inputs are settled) and take the fit's result.
    pub(super) fn work_data(&mut self, ctx: &egui::Context) {
        self.fit.job.poll();
        if self.fit.job.running() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        let settled = !ctx.input(|i| i.pointer.any_down());
        if !self.fit.open || !settled {
            return;
        }
        let Some(params) = self.session.operating_state().map(|o| o.params.clone()) else {
            return;
        };
        if let Some(data) = self.data.as_mut()
            && data.work(&params, COMPARE_BUDGET_MS)
        {
            ctx.request_repaint();
        }
    }

    /// The *Data and fit* window: the agreement table, the free
    /// parameters, Fit, progress, results and Apply.
    pub(super) fn data_window_ui(&mut self, ctx: &egui::Context) {
        if !self.fit.open {
            return;
        }
        let mut open = true;
        // Over the numbers panel at first (the right), clear of the inputs
        // and the first plots; on a phone the width of the screen. Before
        // a fit's results it is as tall as its content (no empty
        // half-window over the plots); with them, as tall as the screen
        // allows (the results without scrolling at 1280x720). egui keeps a
        // window's size, so the two are two windows (ids), the second
        // opening where the first was.
        let screen = ctx.content_rect();
        let width = (screen.width() - 30.0).clamp(200.0, 420.0);
        let tall = (screen.height() - 90.0).max(200.0);
        let results = matches!(self.fit.job, FitJob::Done(_));
        let id = |results: bool| egui::Id::unique(("data and fit window", results));
        let pos = ctx.memory(|m| m.area_rect(id(!results))).map_or(
            egui::pos2(screen.right() - width - 20.0, screen.top() + 60.0),
            |r| r.min,
        );
        let window = egui::Window::new("Data and fit")
            .id(id(results))
            .open(&mut open)
            .default_pos(pos)
            .default_width(width)
            .max_width(width)
            .max_height(tall)
            .vscroll(true);
        let window = if results {
            window.default_height(tall)
        } else {
            window.resizable([true, false])
        };
        window.show(ctx, |ui| self.data_contents_ui(ui));
        if !open {
            self.fit.open = false;
        }
    }

    fn data_contents_ui(&mut self, ui: &mut egui::Ui) {
        let Some(data) = self.data.as_ref() else {
            ui.label("No measurements yet. Import a CSV of measured values: one row per test, the columns of trackturn's sweep CSV (steering_ratio, outer_slip or drawbar_pull_n, and what you measured, e.g. turning_radius_cm, with sigma_turning_radius_cm for its uncertainty).");
            if ui.button("Import measurements…").clicked() {
                self.files.open_measurements();
            }
            return;
        };
        let m = &data.measurements;
        ui.label(format!(
            "{}: {} rows, given {}.",
            data.name,
            m.rows.len(),
            match m.given {
                GivenKind::OuterSlip => "outer slip i_o",
                GivenKind::DrawbarPull => "drawbar pull T4 (N)",
            }
        ));
        let params = self.session.operating_state().map(|o| &o.params);
        let comparison = params.and_then(|p| data.comparison_for(p));
        egui::CollapsingHeader::new("Agreement with the model")
            .default_open(true)
            .show(ui, |ui| match comparison {
                None => {
                    ui.horizontal(|ui| {
                        ui.spinner();
                        ui.label("computing… (the model is solved at every measured row)");
                    });
                }
                Some(c) => agreement_ui(ui, m, &c.agreement, c.failed_lines.as_slice()),
            });
        egui::CollapsingHeader::new("Fit")
            .default_open(true)
            .show(ui, |ui| self.fit_ui(ui));
    }

    fn fit_ui(&mut self, ui: &mut egui::Ui) {
        ui.label(RichText::new("Tick the inputs the fit may change; it looks for the values that bring the model closest to the measurements (weighted by σ), each kept within its input's range.").small());
        let (soil, vehicle) = free_candidates();
        for (title, list, open) in [("Soil", soil, true), ("Vehicle", vehicle, false)] {
            egui::CollapsingHeader::new(format!("{title} parameters"))
                .default_open(open)
                .show(ui, |ui| {
                    ui.horizontal_wrapped(|ui| {
                        for f in list {
                            let mut on = self.fit.free.contains(&f.path);
                            if super::page::mark(f.path, ui.checkbox(&mut on, f.label))
                                .on_hover_text(format!("{} ({})", f.meaning, f.path))
                                .changed()
                            {
                                self.set_free(f.path, on);
                            }
                        }
                    });
                });
        }
        let running = self.fit.job.running();
        ui.horizontal(|ui| {
            let can = !running && !self.fit.free.is_empty();
            if super::page::mark("fit", ui.add_enabled(can, egui::Button::new("Fit")))
                .on_hover_text(
                    "Fit the ticked inputs to the measurements, starting from their current values",
                )
                .clicked()
            {
                self.start_fit();
            }
            ui.label(format!("{} free", self.fit.free.len()));
        });
        if let Some((seconds, progress)) = self.fit.job.status() {
            let mut cancel = false;
            ui.horizontal_wrapped(|ui| {
                ui.spinner();
                ui.label(fit_progress_text(seconds, progress));
                cancel = ui
                    .button("Cancel")
                    .on_hover_text("Stop the fit; the inputs stay as they are")
                    .clicked();
            });
            if cancel {
                self.fit.job = FitJob::Idle;
            }
        }
        let mut apply = false;
        if let FitJob::Done(done) = &self.fit.job {
            match &done.result {
                Err(e) => {
                    ui.colored_label(ui.visuals().error_fg_color, format!("The fit failed: {e}"));
                }
                Ok(fit) => {
                    // Applied: the inputs hold every estimate now (an undo
                    // or an edit offers Apply again).
                    let mut now = self.inputs.raw.clone();
                    let applied = fit
                        .parameters
                        .iter()
                        .all(|e| field_of(&e.name).is_none_or(|f| *(f.get)(&mut now) == e.value));
                    apply = fit_result_ui(ui, fit, done, applied);
                }
            }
        }
        if apply {
            self.apply_fit();
        }
    }
}

/// "fitting… 12 model evaluations, misfit χ² 95.3 (1.4 s)": what a running
/// fit has done (χ², the best weighted sum of squares so far).
pub fn fit_progress_text(seconds: f64, progress: Option<fit::Progress>) -> String {
    match progress {
        Some(p) if p.best_ssr.is_finite() => format!(
            "fitting… {} model evaluations, misfit χ² {} ({seconds:.1} s)",
            p.evaluations,
            fmt_sig(p.best_ssr)
        ),
        Some(p) => format!(
            "fitting… {} model evaluations ({seconds:.1} s)",
            p.evaluations
        ),
        None => format!("fitting… solving the model at every measured row ({seconds:.1} s)"),
    }
}

/// The agreement per quantity: n, RMSD with its unit, R², mean relative error.
fn agreement_ui(ui: &mut egui::Ui, m: &Measurements, a: &[Agreement], failed: &[usize]) {
    egui::Grid::new("agreement")
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            for h in ["quantity", "n", "RMSD", "R²", "mean rel. error"] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            for (q, ag) in m.quantities.iter().zip(a) {
                ui.label(q.label_with_side())
                    .on_hover_text(q.quantity.meaning);
                ui.label(format!("{}", ag.n));
                ui.label(fmt_value(ag.rmsd, unit_of(q)))
                    .on_hover_text("root-mean-square deviation of the model from the measurements");
                ui.label(ag.r2.map_or("–".into(), |r| format!("{r:.3}")))
                    .on_hover_text("coefficient of determination: 1 = the model explains all the spread of the measurements, 0 = no better than their mean");
                ui.label(
                    ag.mean_relative_error
                        .map_or("–".into(), |e| format!("{:.1} %", 100.0 * e)),
                )
                .on_hover_text("the mean of |model - measured| / |measured|: large where the measured values are near zero");
                ui.end_row();
            }
        });
    if !failed.is_empty() {
        let lines: Vec<String> = failed.iter().map(|l| l.to_string()).collect();
        ui.colored_label(
            ui.visuals().warn_fg_color,
            format!(
                "No steady turn of the model at line(s) {}: left out.",
                lines.join(", ")
            ),
        );
    }
}

/// The fit's results; whether *Apply* was clicked.
fn fit_result_ui(ui: &mut egui::Ui, fit: &Fit, done: &FitDone, applied: bool) -> bool {
    let color = if fit.converged {
        ui.visuals().text_color()
    } else {
        ui.visuals().warn_fg_color
    };
    ui.colored_label(
        color,
        format!(
            "{} ({} model evaluations, {} measured values, {:.1} s)",
            fit.reason, fit.iterations, fit.points, done.seconds
        ),
    );
    if let Some(w) = fit.poor_words() {
        ui.colored_label(ui.visuals().warn_fg_color, capitalised(&w));
    }
    let name = |path: &str| field_of(path).map_or(path.to_string(), |f| f.label.to_string());
    let unit = |path: &str| field_of(path).map_or("", |f| f.unit.trim());
    egui::Grid::new("fit estimates")
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            // The unit once, in its own column (with it in every cell the
            // table ran past the window for k1's N/cm^(2+n1)).
            for h in ["parameter", "initial", "fitted", "± std error", "unit"] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            for e in &fit.parameters {
                ui.label(name(&e.name)).on_hover_text(&e.name);
                ui.label(fmt_value(e.initial, ""));
                ui.label(fmt_value(e.value, ""));
                if e.std_error.is_finite() {
                    ui.label(format!("± {}", fmt_value(e.std_error, "")));
                } else {
                    ui.label("not identified").on_hover_text(
                        "The measurements do not pin this value down: changing it (together with the others) leaves the fit as good.",
                    );
                }
                ui.label(unit(&e.name));
                ui.end_row();
            }
        });
    if fit.parameters.len() > 1 {
        ui.label(
            RichText::new(
                "Correlation of the estimates (±1: the data fix only a combination of the two)",
            )
            .small(),
        );
        egui::Grid::new("fit correlation")
            .striped(true)
            .show(ui, |ui| {
                ui.label("");
                for e in &fit.parameters {
                    ui.label(name(&e.name));
                }
                ui.end_row();
                for (a, row) in fit.parameters.iter().zip(&fit.correlation) {
                    ui.label(name(&a.name));
                    for c in row {
                        ui.label(if c.is_finite() {
                            format!("{c:.2}")
                        } else {
                            "–".into()
                        });
                    }
                    ui.end_row();
                }
            });
    }
    egui::Grid::new("fit agreement")
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            for h in [
                "quantity",
                "RMSD before",
                "RMSD after",
                "R² before",
                "R² after",
            ] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            let r2 = |a: &Agreement| a.r2.map_or("–".into(), |r| format!("{r:.3}"));
            for q in &fit.quantities {
                let u = unit_of(&q.output);
                ui.label(q.output.label_with_side());
                ui.label(fmt_value(q.before.rmsd, u));
                ui.label(fmt_value(q.after.rmsd, u));
                ui.label(r2(&q.before));
                ui.label(r2(&q.after));
                ui.end_row();
            }
        });
    if !fit.left_out.is_empty() {
        let cols: Vec<String> = fit.left_out.iter().map(|o| o.symbol()).collect();
        ui.label(format!(
            "Not used by the fit (not among its outputs): {}",
            cols.join(", ")
        ));
    }
    if applied {
        ui.label(
            "Applied: the fitted values are the inputs now (Edit menu: Undo takes them back).",
        );
        false
    } else {
        ui.button("Apply")
            .on_hover_text("Put the fitted values into the inputs (one step to undo)")
            .clicked()
    }
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
}

/// An output's name with its track: "turning radius R", "sinkage at the
/// front S_f,o (outer track)".
trait LabelWithSide {
    fn label_with_side(&self) -> String;
}

impl LabelWithSide for Output {
    fn label_with_side(&self) -> String {
        match self.side {
            None => format!("{} {}", self.quantity.name, self.symbol()),
            Some(s) => format!(
                "{} {} ({} track)",
                self.quantity.name,
                self.symbol(),
                s.name()
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(fmt_sig(1.23456), "1.235");
        assert_eq!(fmt_sig(0.0123456), "0.01235");
        assert_eq!(fmt_sig(123.456), "123.5");
        assert_eq!(fmt_value(0.5, "cm"), "0.5000 cm");
        assert_eq!(fmt_sig(f64::INFINITY), "–");
    }

    /// Rows given by drawbar pull sit at their measured outer slip on the
    /// plots (their T4 the given one); without a measured slip they are not
    /// drawn.
    #[test]
    fn drawbar_pull_rows_sit_at_their_measured_slip() {
        let text = "steering_ratio,given,drawbar_pull_n,outer_slip,turning_radius_cm,sigma_turning_radius_cm\n1.6,100,100,0.25,60,0.5\n1.6,120,120,,61,0.5\n";
        let m = measured::parse_csv(text).unwrap();
        assert_eq!(m.given, GivenKind::DrawbarPull);
        assert_eq!(row_slip(&m, &m.rows[0]), Some(0.25));
        assert_eq!(row_slip(&m, &m.rows[1]), None);
        let t4 = Output::of(&output::DRAWBAR_PULL);
        let r = Output::of(&output::TURNING_RADIUS);
        assert_eq!(row_value(&m, &m.rows[0], &t4).map(|v| v.value), Some(100.0));
        let radius = row_value(&m, &m.rows[1], &r).unwrap();
        assert_eq!((radius.value, radius.sigma), (61.0, Some(0.5)));
        let sink = Output::track(&output::SINKAGE_FRONT, output::Side::Outer);
        assert!(row_value(&m, &m.rows[0], &sink).is_none());
    }

    #[test]
    fn the_comparison_over_frames_equals_measured_compare() {
        let text = include_str!("../../tests/data/bulldozer_measurements.csv");
        let m = measured::parse_csv(text).unwrap();
        let p = crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params;
        let mut d = Data::new("x".into(), m.clone());
        while d.work(&p, 0.0) {}
        let direct = measured::compare(&p, &m);
        let got = d.comparison_for(&p).unwrap();
        assert_eq!(got.agreement, direct.agreement);
        assert_eq!(got.failed_lines, direct.failed_lines);
    }
}
