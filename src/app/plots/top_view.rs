//! The top view: tracks and hull, the turning centre, the path of the
//! centre, the pole line and the shear on each track as arrows.

use super::{
    CURRENT, INNER, OUTER, PlotData, fmt_radius, no_point, pin_color, scaled_plot, title_ui,
};
use crate::output::Unit;
use crate::solution::OperatingPoint;
use crate::units::UnitSystem;
use egui::{Color32, Vec2};
use egui_plot::{Arrows, Line, LineStyle, MarkerShape, Points, Polygon, Text};

const HELP_TOP: &str = "What it shows: the vehicle from above in its left turn: both tracks and the hull, the turning centre O at (x_p, R), the path of the vehicle's centre, the pole line x = x_p (dashed), and the soil's shear on each track as arrows (opposing the sliding).\n\nBehind it: each track slides about the pole; its speed and slip set where O lies.\n\nTry: raise K to tighten the turn; change the drawbar pull T4 and watch the pole move along the tracks.\n\nMODEL.md: K3–K6";

/// Top view in the body frame, forward up: tracks, the turning centre O
/// at (x_p, R), the radius to the vehicle centre, the pole line, and the
/// shear stress on each track as arrows (it opposes the sliding).
pub fn top_view_ui(ui: &mut egui::Ui, data: &PlotData, size: Vec2) {
    let v = &data.params.vehicle;
    let g = TopGeometry {
        half_d: v.contact_length_cm / 2.0,
        half_c: v.track_gauge_cm / 2.0,
        half_b: v.track_width_cm / 2.0,
    };
    ui.vertical(|ui| {
        title_ui(ui, "Top view (forward up, left turn)", HELP_TOP, size.x);
        ui.small("arrows: shear on track · red: R to O · dashed: pole");
        let size = Vec2::new(size.x, (size.y - 36.0).max(60.0));
        // Plot axes: X = −y (right positive), Y = x (forward).
        let (len, m) = (data.length().symbol, data.length().factor);
        let (x_axis, y_axis) = (
            format!("-y ({len}, right +)"),
            format!("x ({len}, forward +)"),
        );
        scaled_plot(data, "top", size, x_axis, y_axis, [m, m])
            .data_aspect(1.0)
            .show(ui, |plot| {
                vehicle_ui(plot, &g);
                let Some(pt) = data.point else {
                    no_point(plot);
                    return;
                };
                shear_arrows_ui(plot, &g, pt);
                turning_centre_ui(plot, &g, pt, data.units);
                // Pole line x = x_p across the tracks.
                plot.line(
                    Line::new(
                        format!(
                            "pole x_p = {}",
                            crate::units::output_text(Unit::Cm, pt.pole_x_cm, 2, data.units)
                        ),
                        vec![
                            [g.half_c + 2.0 * g.half_b, pt.pole_x_cm],
                            [-(g.half_c + 2.0 * g.half_b), pt.pole_x_cm],
                        ],
                    )
                    .color(Color32::from_rgb(120, 60, 160))
                    .style(LineStyle::dashed_dense()),
                );
                pins_ui(plot, &g, data);
            });
    });
}

/// Half the contact length, gauge and track width, cm.
struct TopGeometry {
    half_d: f64,
    half_c: f64,
    half_b: f64,
}

impl TopGeometry {
    /// Whether a turning radius `r` is too far to draw its centre.
    fn far(&self, r: f64) -> bool {
        !r.is_finite() || r > 30.0 * self.half_d.max(self.half_c)
    }
}

/// Both tracks and the hull.
fn vehicle_ui(plot: &mut egui_plot::PlotUi<'_>, g: &TopGeometry) {
    let (half_d, half_c, half_b) = (g.half_d, g.half_c, g.half_b);
    for (x_c, name, color) in [
        (half_c, "outer track", OUTER),
        (-half_c, "inner track", INNER),
    ] {
        plot.polygon(
            Polygon::new(
                name,
                vec![
                    [x_c - half_b, -half_d],
                    [x_c + half_b, -half_d],
                    [x_c + half_b, half_d],
                    [x_c - half_b, half_d],
                ],
            )
            .fill_color(color.gamma_multiply(0.25))
            .stroke(egui::Stroke::new(1.5, color)),
        );
    }
    let body = half_c - half_b;
    plot.polygon(
        Polygon::new(
            "hull",
            vec![
                [-body, -half_d * 0.8],
                [body, -half_d * 0.8],
                [body, half_d * 0.9],
                [0.0, half_d * 1.05],
                [-body, half_d * 0.9],
            ],
        )
        .fill_color(Color32::from_gray(128).gamma_multiply(0.2))
        .stroke(egui::Stroke::new(1.0, Color32::from_gray(110))),
    );
}

/// Shear arrows: τ in body axes drawn as (−τy, τx), scaled to the largest.
fn shear_arrows_ui(plot: &mut egui_plot::PlotUi<'_>, g: &TopGeometry, pt: &OperatingPoint) {
    let tau_max = [&pt.outer, &pt.inner]
        .iter()
        .filter_map(|t| t.profile.as_ref())
        .flat_map(|p| p.shear_x_n_per_cm2.iter().zip(&p.shear_y_n_per_cm2))
        .map(|(x, y)| x.hypot(*y))
        .filter(|m| m.is_finite())
        .fold(0.0, f64::max);
    if tau_max <= 0.0 {
        return;
    }
    let scale = 0.6 * g.half_d / tau_max;
    for (t, x_c, color) in [(&pt.outer, g.half_c, OUTER), (&pt.inner, -g.half_c, INNER)] {
        let Some(p) = &t.profile else { continue };
        let step = (p.x_cm.len() / 12).max(1);
        let mut origins = vec![];
        let mut tips = vec![];
        for i in (step / 2..p.x_cm.len()).step_by(step) {
            let (tx, ty) = (p.shear_x_n_per_cm2[i], p.shear_y_n_per_cm2[i]);
            if !(tx.is_finite() && ty.is_finite()) {
                continue;
            }
            origins.push([x_c, p.x_cm[i]]);
            tips.push([x_c - ty * scale, p.x_cm[i] + tx * scale]);
        }
        plot.arrows(
            Arrows::new("shear stress on track", origins, tips).color(color.linear_multiply(1.2)),
        );
    }
}

/// The turning centre O = (x_p, R), drawn at (−R, x_p), the radius to the
/// vehicle's centre and the centre's path; far away, a note instead.
fn turning_centre_ui(
    plot: &mut egui_plot::PlotUi<'_>,
    g: &TopGeometry,
    pt: &OperatingPoint,
    units: UnitSystem,
) {
    let r = pt.turning_radius_cm;
    let o = [-r, pt.pole_x_cm];
    if g.far(r) {
        plot.text(Text::new(
            "O",
            [-g.half_c * 2.5, 0.0].into(),
            format!("O far to the left\nR = {}", fmt_radius(r, units)),
        ));
        return;
    }
    plot.points(
        Points::new("turning centre O", vec![o])
            .shape(MarkerShape::Plus)
            .radius(8.0)
            .color(CURRENT),
    );
    plot.text(Text::new(
        "O",
        [o[0], o[1] + 0.06 * r.max(g.half_d)].into(),
        "O",
    ));
    plot.line(
        Line::new(format!("R = {}", fmt_radius(r, units)), vec![o, [0.0, 0.0]])
            .color(CURRENT)
            .width(1.5),
    );
    // The path of the vehicle centre: an arc about O.
    let arc: Vec<[f64; 2]> = (-20..=20)
        .map(|i| {
            let a = i as f64 / 20.0 * 0.6;
            [o[0] + r * a.cos(), o[1] + r * a.sin()]
        })
        .collect();
    plot.line(
        Line::new("path of the centre", arc)
            .color(CURRENT.gamma_multiply(0.6))
            .style(LineStyle::dashed_loose()),
    );
}

/// Each pin's radius to its turning centre, dashed (if near enough).
fn pins_ui(plot: &mut egui_plot::PlotUi<'_>, g: &TopGeometry, data: &PlotData) {
    for (pi, pin) in data.pins.iter().enumerate() {
        if let Some(pp) = pin.solution.point.as_ref() {
            let r = pp.turning_radius_cm;
            if !g.far(r) {
                plot.line(
                    Line::new(
                        format!("{}: R = {}", pin.label, fmt_radius(r, data.units)),
                        vec![[-r, pp.pole_x_cm], [0.0, 0.0]],
                    )
                    .color(pin_color(pi))
                    .style(LineStyle::dashed_loose()),
                );
            }
        }
    }
}
