//! What the app says about itself: the status line (the solver's result in
//! words, the curves' progress), the numbers panel's timings ([`Perf`]),
//! and what it mirrors to the page (the URL fragment and the `data-`
//! attributes of `<body>`, [`super::page`]).

use super::{TrackturnApp, numbers, pace, page, plots};
use egui::{Color32, RichText};
use std::collections::VecDeque;

/// Frame and compute timings, shown in the numbers panel.
#[derive(Debug, Default)]
pub struct Perf {
    /// Our work per frame (inputs, solve, curves, layout), ms, last 30 frames
    /// (the browser test reads them right after a drag of about that many).
    pub frame_ms: VecDeque<f64>,
    /// Of it, the solver's (operating point, continuation search, curves), ms.
    pub solver_ms: VecDeque<f64>,
    pub curve_points_last_frame: usize,
    /// How long the last complete curve set took to appear, ms.
    pub last_curve_set_ms: Option<f64>,
    /// Frames drawn so far.
    pub frames: u64,
}

/// Frames kept by [`Perf`].
const PERF_FRAMES: usize = 30;

impl Perf {
    pub(super) fn record(&mut self, frame_ms: f64, solver_ms: f64) {
        self.frames += 1;
        for (q, v) in [
            (&mut self.frame_ms, frame_ms),
            (&mut self.solver_ms, solver_ms),
        ] {
            if q.len() == PERF_FRAMES {
                q.pop_front();
            }
            q.push_back(v);
        }
    }
    /// Mean and worst of our work per frame, ms.
    fn mean_max(&self) -> (f64, f64) {
        mean_max(&self.frame_ms)
    }
    /// Mean and worst of the solver's part, ms.
    fn solver_mean_max(&self) -> (f64, f64) {
        mean_max(&self.solver_ms)
    }
}

fn mean_max(q: &VecDeque<f64>) -> (f64, f64) {
    let n = q.len().max(1) as f64;
    let sum: f64 = q.iter().sum();
    let max = q.iter().copied().fold(0.0, f64::max);
    (sum / n, max)
}

impl TrackturnApp {
    /// One line: solver status, the turning radius, curve progress.
    pub(super) fn status_ui(&self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            match self.session.operating_state() {
                None => {
                    ui.label("not solved");
                }
                Some(op) => {
                    let sol = &op.solution;
                    let color = if sol.converged() {
                        Color32::from_rgb(40, 150, 60)
                    } else {
                        ui.visuals().error_fg_color
                    };
                    ui.colored_label(color, numbers::status_text(op, self.units()))
                        .on_hover_text(numbers::status_detail(op));
                    if self.session.searching() {
                        ui.spinner();
                        ui.label("searching along the curve for a sane solution…");
                    }
                    if let Some(pt) = sol.converged_point() {
                        ui.separator();
                        let units = self.units();
                        ui.label(
                            RichText::new(format!(
                                "Turning radius R = {}",
                                plots::fmt_radius(pt.turning_radius_cm, units)
                            ))
                            .strong(),
                        );
                        ui.label(format!(
                            "i_o = {:.3}, i_i = {:.3}, T4 = {}",
                            pt.outer_slip,
                            pt.inner_slip,
                            crate::units::output_text(
                                crate::output::Unit::Newton,
                                pt.drawbar_pull_n,
                                1,
                                units
                            )
                        ));
                    }
                }
            }
            ui.separator();
            let (n, pending) = self.curve_progress();
            if pending > 0 {
                pace::waiting_spinner_ui(ui);
                ui.label(format!("curves: {} of {n} done, computing…", n - pending));
            } else {
                ui.label(format!("curves: {n} of {n} done"));
            }
        });
        if let Some(m) = &self.message {
            let color = if m.error {
                ui.visuals().error_fg_color
            } else {
                ui.visuals().text_color()
            };
            ui.colored_label(color, &m.text);
        }
    }

    pub(super) fn perf_ui(&self, ui: &mut egui::Ui) {
        egui::CollapsingHeader::new("Performance")
            .default_open(false)
            .show(ui, |ui| {
                let (mean, max) = self.perf.mean_max();
                ui.label(format!(
                    "frame work: mean {mean:.1} ms, max {max:.1} ms (last {} frames)",
                    self.perf.frame_ms.len()
                ));
                let (smean, smax) = self.perf.solver_mean_max();
                ui.label(format!(
                    "of it the solver: mean {smean:.1} ms, max {smax:.1} ms{}",
                    match self.session.curve_set().workers() {
                        Some((kind, n)) => format!(" (curves on {n} {kind})"),
                        None => String::new(),
                    }
                ));
                ui.label(format!(
                    "curve points last frame: {}",
                    self.perf.curve_points_last_frame
                ));
                if let Some(ms) = self.perf.last_curve_set_ms {
                    ui.label(format!("last full curve set: {:.0} ms", ms));
                }
            });
    }

    /// Mirror the state to the page, if any: the share link in the URL, and
    /// `data-` attributes on `<body>` with the solver's result.
    pub(super) fn sync_page(&mut self, ctx: &egui::Context) {
        if self.page.is_none() {
            return;
        }
        let fragment = self.share_fragment();
        let mut attrs = self.page_attributes();
        attrs.push(("data-widgets", page::marks_text(ctx)));
        if let Some(page) = self.page.as_mut() {
            if let Some(f) = fragment {
                page.fragment(f);
            }
            page.attributes(attrs);
        }
    }

    /// The `data-` attributes the page shows: the solver's status and result,
    /// curve progress, a share link's error, frame timings.
    fn page_attributes(&self) -> Vec<(&'static str, String)> {
        let mut attrs = vec![];
        if let Some(op) = self.session.operating_state() {
            let sol = &op.solution;
            attrs.push((
                "data-solver-status",
                sol.report.termination.code().to_string(),
            ));
            // The status line's words (a failure in plain words).
            attrs.push(("data-status-words", numbers::status_text(op, self.units())));
            attrs.push((
                "data-steering-ratio",
                format!("{}", op.params.operation.steering_ratio),
            ));
            let r = sol
                .converged_point()
                .map(|p| format!("{:.4}", p.turning_radius_cm))
                .unwrap_or_default();
            attrs.push(("data-turning-radius-cm", r));
        }
        attrs.extend(self.data_window.page_attributes());
        attrs.extend(self.window_page_attributes());
        let (n, pending) = self.curve_progress();
        attrs.push(("data-curves-done", format!("{}", n - pending)));
        attrs.push(("data-curves-wanted", format!("{n}")));
        // How many workers trace the curves (0: within the frames).
        let workers = self.session.curve_set().workers().map_or(0, |w| w.1);
        attrs.push(("data-curve-workers", format!("{workers}")));
        // The last complete figure set's time, from its request (ms).
        let set_ms = self
            .perf
            .last_curve_set_ms
            .map_or(String::new(), |ms| format!("{ms:.0}"));
        attrs.push(("data-curve-set-ms", set_ms));
        attrs.push(("data-frames", self.perf.frames.to_string()));
        attrs.push((
            "data-share-error",
            self.share_error.clone().unwrap_or_default(),
        ));
        // Our work per frame and the solver's part of it, last frames (the
        // browser test's figure; the GPU's drawing is not in it).
        let (fm, fw) = self.perf.mean_max();
        let (sm, sw) = self.perf.solver_mean_max();
        attrs.push(("data-frame-ms-mean", format!("{fm:.1}")));
        attrs.push(("data-frame-ms-worst", format!("{fw:.1}")));
        attrs.push(("data-solver-ms-mean", format!("{sm:.1}")));
        attrs.push(("data-solver-ms-worst", format!("{sw:.1}")));
        attrs
    }
}
