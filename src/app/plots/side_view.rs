//! Side view of one track, to scale or with a vertical exaggeration.

use super::{PlotData, SOIL, fmt_k, no_point, pin_color, scaled_plot, title_ui};
use crate::params::Params;
use crate::solution::{OperatingPoint, Profile};
use egui::{Color32, Vec2};
use egui_plot::{FilledArea, Line, LineStyle, Text};

const HELP_SIDE: &str = "What it shows: the track from the side, to scale (or stretched vertically, View menu): the soil surface and rut (brown), the bottom of the track, and the slip sinkage (red band).\n\nBehind it: idler, road rollers and sprocket sit on one straight line; between them the soil pushes the tensioned track up into a shallow arc, at most δmax.\n\nTry: raise i_o to see the rear sink; set δmax (Vehicle) to 0 for a straight track.\n\nMODEL.md: G3, G4";

/// Track geometry needed by the side view.
struct SideGeometry {
    half_d: f64,
    rollers: Vec<f64>,
    r_idler: f64,
    r_sprocket: f64,
    r_roller: f64,
}

impl SideGeometry {
    fn of(p: &Params) -> SideGeometry {
        let v = &p.vehicle;
        SideGeometry {
            half_d: v.contact_length_cm / 2.0,
            rollers: v.road_roller_x_cm.clone(),
            r_idler: v.idler_radius_cm,
            r_sprocket: v.sprocket_radius_cm,
            r_roller: v.road_roller_radius_cm,
        }
    }
}

/// Sinkage of `profile` at `x` (linear between nodes).
fn sinkage_at(profile: &Profile, x: f64) -> f64 {
    let xs = &profile.x_cm;
    let s = &profile.sinkage_cm;
    if xs.is_empty() {
        return 0.0;
    }
    // Nodes run front (largest x) to rear.
    for i in 1..xs.len() {
        if x >= xs[i] {
            let t = (x - xs[i]) / (xs[i - 1] - xs[i]).max(1e-12);
            return s[i] + t * (s[i - 1] - s[i]);
        }
    }
    *s.last().unwrap_or(&0.0)
}

fn circle(cx: f64, cz: f64, r: f64, ez: f64) -> Vec<[f64; 2]> {
    (0..=48)
        .map(|i| {
            let a = i as f64 / 48.0 * std::f64::consts::TAU;
            [cx + r * a.cos(), (cz + r * a.sin()) * ez]
        })
        .collect()
}

/// Side view of one track, to scale (or with the vertical exaggeration):
/// the soil surface and rut, the sunk track line, the slip-sinkage band,
/// idler, road rollers and sprocket; pinned profiles dashed.
pub fn side_view_ui(ui: &mut egui::Ui, outer: bool, data: &PlotData, size: Vec2) {
    let name = if outer { "outer" } else { "inner" };
    let ez = data.exaggeration;
    let g = SideGeometry::of(data.params);
    let label = if ez == 1.0 {
        format!("Side view, {name} track (to scale)")
    } else {
        format!("Side view, {name} track (vertical ×{})", fmt_k(ez))
    };
    let track_of = |pt: &'_ OperatingPoint| -> Option<Profile> {
        let t = if outer { &pt.outer } else { &pt.inner };
        t.profile.clone()
    };
    let ink = ui.visuals().text_color();
    ui.vertical(|ui| {
        title_ui(ui, &label, HELP_SIDE, size.x);
        ui.small("track bottom S · red: slip sinkage S_sl · brown: soil");
        let size = Vec2::new(size.x, (size.y - 36.0).max(60.0));
        let id = format!("side_{name}");
        let (len, m) = (data.length().symbol, data.length().factor);
        let (x_axis, z_axis) = (format!("x ({len}, forward +)"), format!("z ({len})"));
        scaled_plot(data, &id, size, x_axis, z_axis, [m, m])
            .data_aspect(1.0)
            .show(ui, |plot| {
                let Some(prof) = data.point.and_then(track_of) else {
                    no_point(plot);
                    return;
                };
                soil_ui(plot, &g, &prof, ez);
                track_ui(plot, &prof, ez, ink);
                gear_ui(plot, &g, &prof, ez);
                for (pi, pin) in data.pins.iter().enumerate() {
                    if let Some(pp) = pin.solution.point.as_ref().and_then(track_of) {
                        let line: Vec<[f64; 2]> = pp
                            .x_cm
                            .iter()
                            .zip(&pp.sinkage_cm)
                            .map(|(x, s)| [*x, -s * ez])
                            .collect();
                        plot.line(
                            Line::new(format!("{} track", pin.label), line)
                                .color(pin_color(pi))
                                .style(LineStyle::dashed_loose())
                                .width(2.0),
                        );
                    }
                }
            });
    });
}

/// The soil: undisturbed ahead, the track's rut under it, the rut left
/// behind (no elastic rebound drawn), filled down to below the deepest
/// sinkage.
fn soil_ui(plot: &mut egui_plot::PlotUi<'_>, g: &SideGeometry, prof: &Profile, ez: f64) {
    let left = -g.half_d - 2.0 * g.r_sprocket;
    let right = g.half_d + 2.0 * g.r_idler;
    let s_rear = prof.sinkage_cm.last().copied().unwrap_or(0.0);
    let s_max = prof.sinkage_cm.iter().copied().fold(0.0, f64::max);
    let depth = -(s_max + 0.15 * (2.0 * g.half_d)) * ez;
    let mut soil: Vec<[f64; 2]> = vec![[right, 0.0], [g.half_d, 0.0]];
    for (x, s) in prof.x_cm.iter().zip(&prof.sinkage_cm) {
        soil.push([*x, -s * ez]);
    }
    soil.push([left, -s_rear * ez]);
    let xs: Vec<f64> = soil.iter().map(|p| p[0]).rev().collect();
    let top: Vec<f64> = soil.iter().map(|p| p[1]).rev().collect();
    let bottom = vec![depth; xs.len()];
    plot.add(FilledArea::new("soil", &xs, &bottom, &top).fill_color(SOIL.gamma_multiply(0.35)));
    plot.line(Line::new("soil surface", soil).color(SOIL).width(1.5));
}

/// The slip sinkage (the band between the static, pressure-only sinkage
/// and the total) and the track's bottom line.
fn track_ui(plot: &mut egui_plot::PlotUi<'_>, prof: &Profile, ez: f64, ink: Color32) {
    let xs: Vec<f64> = prof.x_cm.iter().rev().copied().collect();
    let total: Vec<f64> = prof.sinkage_cm.iter().rev().map(|s| -s * ez).collect();
    let stat: Vec<f64> = prof
        .sinkage_cm
        .iter()
        .zip(&prof.slip_sinkage_cm)
        .rev()
        .map(|(s, sl)| -(s - sl) * ez)
        .collect();
    plot.add(
        FilledArea::new("slip sinkage S_sl", &xs, &total, &stat)
            .fill_color(Color32::from_rgb(230, 80, 40).gamma_multiply(0.7)),
    );
    let track: Vec<[f64; 2]> = prof
        .x_cm
        .iter()
        .zip(&prof.sinkage_cm)
        .map(|(x, s)| [*x, -s * ez])
        .collect();
    plot.line(Line::new("track (sinkage S)", track).color(ink).width(3.0));
}

/// The running gear: idler, road rollers and sprocket on the track, the
/// line over them, and their names.
fn gear_ui(plot: &mut egui_plot::PlotUi<'_>, g: &SideGeometry, prof: &Profile, ez: f64) {
    let s_front = prof.sinkage_cm.first().copied().unwrap_or(0.0);
    let s_rear = prof.sinkage_cm.last().copied().unwrap_or(0.0);
    let gear = Color32::from_gray(90);
    let idler_c = -s_front + g.r_idler;
    let sprocket_c = -s_rear + g.r_sprocket;
    plot.line(
        Line::new(
            "idler, rollers, sprocket",
            circle(g.half_d, idler_c, g.r_idler, ez),
        )
        .color(gear)
        .width(1.5),
    );
    plot.line(
        Line::new(
            "idler, rollers, sprocket",
            circle(-g.half_d, sprocket_c, g.r_sprocket, ez),
        )
        .color(gear)
        .width(1.5),
    );
    for &x in &g.rollers {
        let s = sinkage_at(prof, x);
        plot.line(
            Line::new(
                "idler, rollers, sprocket",
                circle(x, -s + g.r_roller, g.r_roller, ez),
            )
            .color(gear)
            .width(1.2),
        );
    }
    plot.line(
        Line::new(
            "idler, rollers, sprocket",
            vec![
                [g.half_d, (idler_c + g.r_idler) * ez],
                [-g.half_d, (sprocket_c + g.r_sprocket) * ez],
            ],
        )
        .color(gear)
        .width(1.5),
    );
    plot.text(Text::new(
        "labels",
        [g.half_d, (idler_c + g.r_idler) * ez + 1.5].into(),
        "idler",
    ));
    plot.text(Text::new(
        "labels",
        [-g.half_d, (sprocket_c + g.r_sprocket) * ez + 1.5].into(),
        "sprocket",
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sinkage_interpolates_between_nodes_front_to_rear() {
        let p = Profile {
            x_cm: vec![10.0, 0.0, -10.0],
            sinkage_cm: vec![1.0, 2.0, 4.0],
            ..Default::default()
        };
        assert!((sinkage_at(&p, 5.0) - 1.5).abs() < 1e-12);
        assert!((sinkage_at(&p, -5.0) - 3.0).abs() < 1e-12);
        assert!((sinkage_at(&p, 10.0) - 1.0).abs() < 1e-12);
    }
}
