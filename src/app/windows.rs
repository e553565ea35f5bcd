//! The app's windows beside the main layout, as methods of
//! [`TrackturnApp`]: *Data and fit* ([`super::data_window`]), *Soil from
//! tests* ([`super::soil_window`]) and *Uncertainty bands*
//! ([`super::uncertainty_window`], [`super::bands`]): what each asks for,
//! and what the app does about it (files, the inputs, messages).

use super::bands::{BandLevel, BandSource, SourceKind};
use super::data_window::DataRequest;
use super::soil_window::SoilRequest;
use super::uncertainty_window::{BandRequest, Offers};
use super::{Message, TrackturnApp};
use crate::uncertainty::Covariance;

impl TrackturnApp {
    /// Import measurements from CSV text (what the file dialog or an upload
    /// returns). A bad file shows its line and column and changes nothing.
    pub fn import_measurements_text(&mut self, name: &str, text: &str) {
        match crate::measured::parse_csv(text) {
            Ok(m) => {
                let quantities: Vec<String> = m.quantities.iter().map(|q| q.symbol()).collect();
                self.info(format!(
                    "Imported {name}: {} rows measuring {}.",
                    m.rows.len(),
                    quantities.join(", ")
                ));
                self.data_window.import(name, m);
            }
            Err(e) => self.error(format!(
                "Could not import {name}: {e}. Nothing was changed."
            )),
        }
    }

    /// Forget the measurements (and any fit of them).
    pub fn clear_measurements(&mut self) {
        if self.data_window.clear() {
            self.info("Measurements cleared.".to_string());
        }
    }

    /// The measurements imported, if any.
    pub fn measurements(&self) -> Option<&crate::measured::Measurements> {
        self.data_window.measurements()
    }

    /// The model's agreement with the measurements, once computed for the
    /// parameters shown (only while the *Data and fit* window is open).
    pub fn comparison(&self) -> Option<&crate::measured::Comparison> {
        let params = &self.session.operating_state()?.params;
        self.data_window.comparison(params)
    }

    /// Open or close the *Data and fit* window.
    pub fn show_data_window(&mut self, open: bool) {
        self.data_window.set_open(open);
    }

    /// Free or fix a parameter of the fit (a field path).
    pub fn set_free(&mut self, path: &'static str, free: bool) {
        self.data_window.set_free(path, free);
    }

    /// Start a fit of the free parameters from the current inputs.
    pub fn start_fit(&mut self) {
        if let Err(e) = self.data_window.start_fit(&self.inputs.raw) {
            self.error(e);
        }
    }

    /// Whether a fit is running.
    pub fn fit_running(&self) -> bool {
        self.data_window.fit_running()
    }

    /// The last fit's result, if done.
    pub fn fit_result(&self) -> Option<&Result<crate::fit::Fit, String>> {
        self.data_window.fit_result()
    }

    /// Put the fit's estimates into the inputs (one undo step: the history
    /// records it once the inputs settle).
    pub fn apply_fit(&mut self) {
        if self.data_window.apply_to(&mut self.inputs.raw) {
            self.restored = false;
            self.message = Some(Message {
                text: "The fitted values are now the inputs (Edit menu: Undo takes them back)."
                    .into(),
                error: false,
            });
        }
    }

    /// The *Data and fit* window, and what it asked for.
    pub(super) fn data_window_ui(&mut self, ctx: &egui::Context) {
        let units = self.units();
        let params = self.session.operating_state().map(|o| &o.params);
        match self.data_window.ui(ctx, &self.inputs.raw, params, units) {
            Some(DataRequest::Import) => self.files.open_measurements(),
            Some(DataRequest::Apply) => self.apply_fit(),
            Some(DataRequest::Bands) => self.bands_from_fit(),
            Some(DataRequest::Error(e)) => self.error(e),
            None => {}
        }
    }

    /// Open an example ([`Example`]): its files read as if uploaded.
    pub fn open_example(&mut self, example: Example) {
        match example {
            Example::BulldozerMeasurements => {
                // The measurements are of the model bulldozer: its case.
                self.load_builtin(crate::preset::DEFAULT_PRESET);
                self.import_measurements_text("bulldozer_measurements.csv", EXAMPLE_MEASUREMENTS);
                if self.message.as_ref().is_some_and(|m| !m.error) {
                    self.info("The example measurements of the model bulldozer are open in Data and fit, with its preset (Edit menu: Undo brings your case back). Tick inputs and Fit.".into());
                }
            }
            Example::SandSoilTests => {
                self.load_plate_tests_text("lete_sand_plates.csv", EXAMPLE_PLATES);
                self.load_shear_tests_text("lete_sand_shear.csv", EXAMPLE_SHEAR);
            }
        }
    }

    /// Read and fit plate tests from CSV text (what the file dialog or an
    /// upload returns); a bad file names its line and column and changes
    /// nothing.
    pub fn load_plate_tests_text(&mut self, name: &str, text: &str) {
        match self.soil_window.load_plates(name, text) {
            Ok(words) => self.info(words),
            Err(e) => self.error(e),
        }
    }

    /// Read and fit shear tests from CSV text (as the plates).
    pub fn load_shear_tests_text(&mut self, name: &str, text: &str) {
        match self.soil_window.load_shear(name, text) {
            Ok(words) => self.info(words),
            Err(e) => self.error(e),
        }
    }

    /// Open or close *Soil from tests*.
    pub fn show_soil_window(&mut self, open: bool) {
        self.soil_window.set_open(open);
    }

    /// *Soil from tests*: its readings and fits.
    pub fn soil_window(&self) -> &super::soil_window::SoilWindow {
        &self.soil_window
    }

    /// The soil the tests give into the inputs: one undo step (the history
    /// records it once the inputs settle).
    pub fn apply_tested_soil(&mut self) {
        let Some(tested) = self.soil_window.tested_soil(&self.inputs.raw) else {
            return;
        };
        self.inputs.raw.soil = tested.soil;
        self.inputs.library_soil = None;
        self.restored = false;
        self.info(
            "The soil from your tests is now the inputs' soil (Edit menu: Undo takes it back)."
                .into(),
        );
    }

    /// The bands from the soil tests' standard errors (once their soil
    /// is applied).
    pub fn bands_from_soil_tests(&mut self) {
        let Some(source) = self.soil_window.band_source(&self.inputs.raw) else {
            self.error("Apply the soil from your tests first (Soil from tests): their standard errors belong to that soil.".into());
            return;
        };
        self.show_bands(Some(source));
    }

    /// The bands from the last turning fit's standard errors.
    pub fn bands_from_fit(&mut self) {
        let source = match self.data_window.fit_result() {
            Some(Ok(fit)) => {
                let covariance = Covariance::from_fit(fit);
                (!covariance.inputs.is_empty()).then(|| BandSource {
                    kind: SourceKind::Fit {
                        inputs: covariance.inputs.clone(),
                    },
                    covariance,
                })
            }
            _ => None,
        };
        self.show_bands(source);
    }

    /// Draw the bands of `source` (±1σ if they were off), or say why not.
    fn show_bands(&mut self, source: Option<BandSource>) {
        let Some(source) = source else {
            self.error("There are no standard errors to draw bands from.".into());
            return;
        };
        let words = source.words();
        self.bands.set_source(Some(source));
        if self.view.bands == BandLevel::Off {
            self.view.bands = BandLevel::One;
        }
        self.info(format!(
            "The curves show {} bands from {words} (View menu: Uncertainty bands…).",
            self.view.bands.label()
        ));
    }

    /// How many complete sets of curves have appeared (the GUI bench's
    /// updates during a drag).
    pub fn curve_sets_completed(&self) -> usize {
        self.session.curve_set().completed_sets()
    }

    /// The curves of the set now (what the bands are drawn on).
    pub fn curves(&self) -> Vec<&super::compute::Curve> {
        self.session.curves()
    }

    /// The bands' state (σ at the curve points so far).
    pub fn bands(&self) -> &super::bands::Bands {
        &self.bands
    }

    /// The bands' state, to type σ per input.
    pub fn bands_mut(&mut self) -> &mut super::bands::Bands {
        &mut self.bands
    }

    /// Open or close *Uncertainty bands*.
    pub fn show_uncertainty_window(&mut self, open: bool) {
        self.uncertainty_window.set_open(open);
    }

    /// The σ at the curves' points not computed yet, within
    /// [`BANDS_BUDGET_MS`] (only with the bands on); another frame if some
    /// are left.
    pub(super) fn work_bands(&mut self, ctx: &egui::Context) {
        if self.view.bands == BandLevel::Off || self.bands.source().is_none() {
            return;
        }
        let Some(raw) = self.session.shown_raw() else {
            return;
        };
        let start = web_time::Instant::now();
        let curves = self.session.curves();
        let mut out_of_time = || start.elapsed().as_secs_f64() * 1e3 > BANDS_BUDGET_MS;
        if self.bands.work(raw, &curves, &mut out_of_time) {
            ctx.request_repaint();
        }
    }

    /// The *Soil from tests* window, and what it asked for.
    pub(super) fn soil_window_ui(&mut self, ctx: &egui::Context) {
        match self.soil_window.ui(ctx, &self.inputs.raw) {
            Some(SoilRequest::OpenPlates) => self.files.open_plate_tests(),
            Some(SoilRequest::OpenShear) => self.files.open_shear_tests(),
            Some(SoilRequest::Apply) => self.apply_tested_soil(),
            Some(SoilRequest::Bands) => {
                // To see the curves the bands are on.
                self.soil_window.set_open(false);
                self.bands_from_soil_tests();
            }
            None => {}
        }
    }

    /// The *Uncertainty bands* window, and what it asked for.
    pub(super) fn uncertainty_window_ui(&mut self, ctx: &egui::Context) {
        let offers = Offers {
            soil_tests: self.soil_window.applied(&self.inputs.raw),
            fit: matches!(self.data_window.fit_result(), Some(Ok(_))),
        };
        let progress = self.bands.progress(&self.session.curves());
        let request = self.uncertainty_window.ui(
            ctx,
            &mut self.view.bands,
            &mut self.bands,
            &self.inputs.raw,
            offers,
            progress,
        );
        match request {
            Some(BandRequest::UseSoilTests) => self.bands_from_soil_tests(),
            Some(BandRequest::UseFit) => self.bands_from_fit(),
            None => {}
        }
    }

    /// The page's `data-` attributes of the soil tests and the bands.
    pub(super) fn window_page_attributes(&self) -> Vec<(&'static str, String)> {
        let mut attrs = self.soil_window.page_attributes(&self.inputs.raw);
        let (done, all) = self.bands.progress(&self.session.curves());
        let on = self.view.bands != BandLevel::Off && self.bands.source().is_some();
        attrs.push((
            "data-bands",
            if on { self.view.bands.label() } else { "" }.to_string(),
        ));
        attrs.push(("data-bands-done", done.to_string()));
        attrs.push(("data-bands-points", all.to_string()));
        attrs
    }
}

/// The examples of *File → Open an example*, so the windows can be tried
/// with no file of one's own: the files the tests and the README use
/// (synthetic, their comments say how they were made).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Example {
    /// Measurements of the model bulldozer (*Data and fit*).
    BulldozerMeasurements,
    /// Plate and shear tests of a sand (*Soil from tests*).
    SandSoilTests,
}

impl Example {
    pub const ALL: [Example; 2] = [Example::BulldozerMeasurements, Example::SandSoilTests];

    /// The page's name of its menu item (`data-widgets`).
    pub fn mark(self) -> &'static str {
        match self {
            Example::BulldozerMeasurements => "example-measurements",
            Example::SandSoilTests => "example-soil-tests",
        }
    }

    /// The menu's words and its hover.
    pub fn words(self) -> (&'static str, &'static str) {
        match self {
            Example::BulldozerMeasurements => (
                "Measurements of the model bulldozer",
                "30 measured turns (T4, R and i_i with their σ) of the paper's model bulldozer, made by the model with noise: compare them with the model and fit its constants in Data and fit (loads the model bulldozer's preset; Undo brings your case back)",
            ),
            Example::SandSoilTests => (
                "Plate and shear tests of a sand",
                "Plate-sinkage tests (3 plate sizes) and shear tests (3 normal stresses) of a dry sand, made from Wong's constants for LETE sand with noise: fit the soil in Soil from tests",
            ),
        }
    }
}

const EXAMPLE_MEASUREMENTS: &str = include_str!("../../tests/data/bulldozer_measurements.csv");
const EXAMPLE_PLATES: &str = include_str!("../../tests/data/lete_sand_plates.csv");
const EXAMPLE_SHEAR: &str = include_str!("../../tests/data/lete_sand_shear.csv");

/// The time a frame gives the bands' σ, ms (one point costs about 1 ms
/// natively on the figure set; the curves' own budget is apart).
pub const BANDS_BUDGET_MS: f64 = 6.0;
