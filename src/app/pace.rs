//! How often the app draws while only its workers work (the curves on
//! threads or Web Workers, the slow path on its thread), and a spinner that
//! keeps to it: `egui::Spinner` asks for a frame at once, every frame, so
//! while the curves' spinner turned the app drew as fast as it could
//! (60 frames a second natively) while only its workers worked.
//!
//! (A wait that grew with what a frame costs, up to 400 ms where drawing is
//! slow, was tried in headless Chromium's software GL: the Web Workers'
//! curves were no faster, the page then drew 7 frames in 2 s, so drawing
//! was not what they waited for, and the curves were seen up to 400 ms
//! late: the three at the page's start after 1055 ms instead of 370–550.)

use egui::{Pos2, Rect, Sense, Shape, Stroke, emath::lerp, vec2};
use std::time::Duration;

/// The wait between looks at the workers: 25 a second show the curves grow.
pub const WAITING_REPAINT: Duration = Duration::from_millis(40);

/// egui's spinner (`egui::Spinner`), redrawn after [`WAITING_REPAINT`]
/// rather than at once: a turning arc of the text's height.
pub fn waiting_spinner_ui(ui: &mut egui::Ui) -> egui::Response {
    let size = ui.style().spacing.interact_size.y;
    let (rect, response) = ui.allocate_exact_size(vec2(size, size), Sense::hover());
    response.widget_info(|| egui::WidgetInfo::new(egui::accesskit::Role::ProgressIndicator));
    if ui.is_rect_visible(rect) {
        ui.ctx().request_repaint_after(WAITING_REPAINT);
        paint_arc(ui, rect);
    }
    response
}

/// egui's spinner arc (`egui::Spinner::paint_at`) at the input's time.
fn paint_arc(ui: &egui::Ui, rect: Rect) {
    let color = ui.visuals().strong_text_color();
    let radius = (rect.height().min(rect.width()) * 0.5) - 2.0;
    let n_points = (radius.round() as u32).clamp(8, 128);
    let time = ui.input(|i| i.time);
    let start = time * std::f64::consts::TAU;
    let end = start + 240f64.to_radians() * time.sin();
    let points: Vec<Pos2> = (0..n_points)
        .map(|i| {
            let angle = lerp(start..=end, f64::from(i) / f64::from(n_points));
            let (sin, cos) = angle.sin_cos();
            rect.center() + radius * vec2(cos as f32, sin as f32)
        })
        .collect();
    ui.painter()
        .add(Shape::line(points, Stroke::new(3.0, color)));
}
