//! The menu bar (File, Edit, Presets, Experiments, View) and the toolbar above the
//! plots (tabs, pins, the page's share link): what they offer and what a click does,
//! as methods of [`TrackturnApp`].

use super::{TrackturnApp, files, page, tabs};
use crate::preset::{self, Preset};
use crate::units::{UnitChoice, UnitSystem};
use egui::{Key, KeyboardShortcut, Modifiers, RichText};

impl TrackturnApp {
    /// Offer the inputs as a RON preset file (an error if they are invalid).
    fn save_preset(&mut self) {
        match Preset::try_from(self.inputs.raw.clone()) {
            Ok(p) => {
                let name = format!("{}.ron", self.inputs.source.trim_end_matches(".ron"));
                self.files.save(
                    &name,
                    ("trackturn preset (RON)", "ron"),
                    preset::to_ron_string(&p).into_bytes(),
                );
            }
            Err(e) => self.error(format!("Cannot save invalid inputs: {e}")),
        }
    }

    /// The menu bar: File, Edit, Presets, Experiments, View.
    pub(super) fn menu_ui(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| self.file_menu_ui(ui));
            ui.menu_button("Edit", |ui| self.edit_menu_ui(ui));
            ui.menu_button("Presets", |ui| {
                for id in preset::builtin_ids() {
                    if ui.button(id).clicked() {
                        self.load_builtin(id);
                        ui.close();
                    }
                }
            });
            ui.menu_button("Experiments", |ui| {
                for e in crate::experiments::all() {
                    if ui.button(e.title).on_hover_text(e.change).clicked() {
                        self.open_experiment(e.id);
                        ui.close();
                    }
                }
            });
            ui.menu_button("View", |ui| self.view_menu_ui(ui));
            if self.view.presentation {
                // The inputs are a drawer in presentation mode.
                let mut open = !self.panel.folded;
                ui.toggle_value(&mut open, "Inputs")
                    .on_hover_text("Show or fold the inputs (presentation mode folds them so the plots get the room)");
                self.panel.folded = !open;
            }
            ui.separator();
            ui.label(RichText::new("trackturn").strong())
                .on_hover_text("Steady turning of a rigid-suspension tracked vehicle on soft soil (Thai & Muro 1999; MODEL.md)");
        });
    }

    /// *File*: presets, measurements, exports, the screenshot.
    fn file_menu_ui(&mut self, ui: &mut egui::Ui) {
        if ui.button("Open preset…").clicked() {
            self.files.open_preset();
            ui.close();
        }
        if ui.button("Save preset…").clicked() {
            self.save_preset();
            ui.close();
        }
        ui.separator();
        self.data_menu_ui(ui);
        ui.separator();
        if page::mark("export-curves", ui.button("Export curves (CSV)…")).clicked() {
            let csv = files::curves_csv(&self.session.curves());
            self.files.save(
                "trackturn_curves.csv",
                ("CSV table", "csv"),
                csv.into_bytes(),
            );
            ui.close();
        }
        let profiles = self
            .session
            .operating_state()
            .filter(|o| o.solution.converged());
        if ui
            .add_enabled(
                profiles.is_some(),
                egui::Button::new("Export profiles (CSV)…"),
            )
            .clicked()
        {
            if let Some(o) = profiles {
                let csv = files::profiles_csv(&o.solution);
                self.files.save(
                    "trackturn_profiles.csv",
                    ("CSV table", "csv"),
                    csv.into_bytes(),
                );
            }
            ui.close();
        }
        if page::mark("save-screenshot", ui.button("Save screenshot (PNG)…")).clicked() {
            let tx = self.shots.0.clone();
            let ctx = ui.ctx().clone();
            ui.ctx().request_screenshot(move |image| {
                let _ = tx.send(image);
                ctx.request_repaint();
            });
            ui.close();
        }
        ui.separator();
        // Last: with this submenu above Save screenshot, the browser test's
        // click on Save screenshot gave no download three times out of
        // three (measured; below it, as before, the second try downloads).
        self.examples_menu_ui(ui);
    }

    /// *File*'s data: measurements (import, clear) and the soil tests.
    fn data_menu_ui(&mut self, ui: &mut egui::Ui) {
        if page::mark("import-measurements", ui.button("Import measurements…"))
            .on_hover_text("A CSV of measured values (the columns of trackturn's sweep CSV): drawn on the curves, compared with the model, and fitted in the Data and fit window")
            .clicked()
        {
            self.files.open_measurements();
            ui.close();
        }
        if ui
            .add_enabled(
                self.measurements().is_some(),
                egui::Button::new("Clear measurements"),
            )
            .clicked()
        {
            self.clear_measurements();
            ui.close();
        }
        if page::mark("soil-from-tests", ui.button("Soil from tests…"))
            .on_hover_text("Fit the soil's constants to your lab's plate-sinkage and shear tests (CSV files), and make them the inputs' soil")
            .clicked()
        {
            self.show_soil_window(true);
            ui.close();
        }
    }

    /// *File → Open an example*: each example of [`super::windows::Example`].
    fn examples_menu_ui(&mut self, ui: &mut egui::Ui) {
        let menu = ui.menu_button("Open an example", |ui| {
            for e in super::windows::Example::ALL {
                let (name, tip) = e.words();
                if page::mark(e.mark(), ui.button(name))
                    .on_hover_text(tip)
                    .clicked()
                {
                    self.open_example(e);
                    ui.close();
                }
            }
        });
        page::mark("open-an-example", menu.response);
    }

    /// *Edit*: undo, redo, reset all.
    fn edit_menu_ui(&mut self, ui: &mut egui::Ui) {
        let (undo, redo) = (self.can_undo(), self.can_redo());
        let keys = |m: Modifiers| ui.ctx().format_shortcut(&KeyboardShortcut::new(m, Key::Z));
        let (undo_keys, redo_keys) = (
            keys(Modifiers::COMMAND),
            keys(Modifiers::COMMAND | Modifiers::SHIFT),
        );
        if ui
            .add_enabled(undo, egui::Button::new("Undo").shortcut_text(undo_keys))
            .on_hover_text(
                "Back to the inputs before the last change (a whole slider drag is one change)",
            )
            .clicked()
        {
            self.undo();
            ui.close();
        }
        if ui
            .add_enabled(redo, egui::Button::new("Redo").shortcut_text(redo_keys))
            .clicked()
        {
            self.redo();
            ui.close();
        }
        ui.separator();
        if ui
            .button("Reset all")
            .on_hover_text("Every input back to the loaded preset's values, the curves to K = 1.6, 2.2, 3.2 (undo brings your case back)")
            .clicked()
        {
            self.reset_all();
            ui.close();
        }
    }

    /// *View*: the numbers panel, presentation, the units, the side views'
    /// scale, the theme.
    fn view_menu_ui(&mut self, ui: &mut egui::Ui) {
        ui.checkbox(&mut self.view.show_numbers, "Numbers panel");
        units_menu_ui(ui, &mut self.view.units);
        self.bands_menu_ui(ui);
        ui.checkbox(&mut self.view.presentation, "Presentation (projector)")
            .on_hover_text("Larger text, thicker lines and markers, for a class on a projector");
        ui.horizontal(|ui| {
            ui.label("Side view vertical scale ×");
            ui.add(
                egui::DragValue::new(&mut self.view.exaggeration)
                    .range(1.0..=20.0)
                    .speed(0.1),
            );
        });
        ui.separator();
        // Light or dark, in words (egui's own buttons are emoji a
        // font may lack).
        ui.horizontal(|ui| {
            ui.label("Theme:");
            let now = ui.ctx().options(|o| o.theme_preference);
            for (pref, name) in [
                (egui::ThemePreference::Dark, "dark"),
                (egui::ThemePreference::Light, "light"),
                (egui::ThemePreference::System, "as the system"),
            ] {
                if ui.radio(now == pref, name).clicked() {
                    ui.ctx().set_theme(pref);
                }
            }
        });
    }

    /// *View → Uncertainty bands*: off, ±1σ, ±2σ, and the window that
    /// chooses their σ.
    fn bands_menu_ui(&mut self, ui: &mut egui::Ui) {
        use super::bands::BandLevel;
        ui.horizontal(|ui| {
            ui.label("Uncertainty bands:");
            for level in [BandLevel::Off, BandLevel::One, BandLevel::Two] {
                let name = if level == BandLevel::Off { "off" } else { level.label() };
                ui.radio_value(&mut self.view.bands, level, name);
            }
        })
        .response
        .on_hover_text("Shaded bands on the curves from the uncertainty of some inputs (their σ: Uncertainty bands…)");
        if page::mark("uncertainty-bands", ui.button("Uncertainty bands…")).clicked() {
            self.show_uncertainty_window(true);
            ui.close();
        }
        ui.separator();
    }

    /// The tabs, pins and (in the browser) the share link, above the plots.
    pub(super) fn toolbar_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            for t in &tabs::TABS {
                ui.selectable_value(&mut self.view.tab, t.tab, t.name);
            }
            ui.separator();
            if ui
                .button("Pin")
                .on_hover_text("Keep the current result as a reference, drawn dashed")
                .clicked()
            {
                self.pin();
            }
            if ui
                .add_enabled(!self.pins().is_empty(), egui::Button::new("Clear pins"))
                .clicked()
            {
                self.clear_pins();
            }
            if !self.pins().is_empty() {
                ui.label(format!("{} pinned", self.pins().len()));
            }
            ui.separator();
            let mut open = self.data_window.is_open();
            if ui
                .toggle_value(&mut open, "Data and fit")
                .on_hover_text(
                    "Measured data: the model's agreement with it, and fitting inputs to it",
                )
                .changed()
            {
                self.show_data_window(open);
            }
            // In a page (the browser build): its address is the case.
            if self.page.is_some() {
                ui.separator();
                if ui
                    .button("Copy link")
                    .on_hover_text(
                        "Copy a link that opens this case (the parameters are in the address)",
                    )
                    .clicked()
                    && let Some(href) = self.page_href()
                {
                    ui.ctx().copy_text(href);
                    self.info("Link copied: it opens this case.".into());
                }
            }
        });
    }
}

/// The units of every number shown (*View → Units*): follow the vehicle
/// (the paper's below 10 kN, SI above), or one system always. Files,
/// JSON and CSV keep the paper's units.
fn units_menu_ui(ui: &mut egui::Ui, choice: &mut UnitChoice) {
    ui.separator();
    ui.label("Units:");
    {
        let options = [
            (
                UnitChoice::FollowVehicle,
                "Follow the vehicle",
                "The paper's units for a laboratory model under 10 kN, SI for a real vehicle",
            ),
            (
                UnitChoice::Fixed(UnitSystem::Paper),
                "Paper's (N, cm)",
                "N, cm, N·cm, N/cm², cm/s: the units of the paper and of the preset files",
            ),
            (
                UnitChoice::Fixed(UnitSystem::Si),
                "SI (kN, m)",
                "kN, m, kN·m, kPa, km/h; the soil moduli k1, k2, c0 stay in the paper's units",
            ),
        ];
        for (value, name, tip) in options {
            ui.radio_value(choice, value, name).on_hover_text(tip);
        }
    }
    ui.separator();
}
