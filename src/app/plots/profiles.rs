//! The contact pressure and the shear stresses along both tracks.

use super::{INNER, OUTER, PlotData, no_point, pin_color, scaled_plot, title_ui};
use crate::solution::Profile;
use crate::units::{Shown, UnitSystem};
use egui::RichText;
use egui::{Color32, Vec2};
use egui_plot::{Line, LineStyle, VLine};

const HELP_PRESSURE: &str = "What it shows: the pressure of the soil on each track along its length (the paper's Fig. 11), road rollers dotted.\n\nBehind it: at each point the track's sinkage decides the pressure, p = k1·s^n1 on fresh soil and a stiffer unloading–reloading curve (k2, n2) where the soil was pressed harder before.\n\nTry: the pressure peaks under the rollers, where the track is held down, and falls between them; compare the outer and inner track.\n\nMODEL.md: P1–P3";
const HELP_SHEAR: &str = "What it shows: the shear stress of the soil on the track along its length, τx along and τy across the track (on the track).\n\nBehind it: τ = (mc + mr·p)·(1 − e^(−a·j)), growing with the slip displacement j, which builds up from the front of the track as it slips and turns.\n\nTry: more slip mobilises more shear toward the rear; compare both tracks.\n\nMODEL.md: T1, J1";

/// Which profile a track plot shows.
#[derive(Clone, Copy)]
pub enum ProfileKind {
    Pressure,
    ShearX,
    ShearY,
}

impl ProfileKind {
    fn title(self) -> &'static str {
        match self {
            ProfileKind::Pressure => "Contact pressure p",
            ProfileKind::ShearX => "Shear along the track τx",
            ProfileKind::ShearY => "Shear across the track τy",
        }
    }
    fn help(self) -> &'static str {
        match self {
            ProfileKind::Pressure => HELP_PRESSURE,
            ProfileKind::ShearX | ProfileKind::ShearY => HELP_SHEAR,
        }
    }
    /// The y axis in `units`: "p (N/cm²)", "τx (kPa)".
    fn axis(self, units: UnitSystem) -> String {
        let symbol = match self {
            ProfileKind::Pressure => "p",
            ProfileKind::ShearX => "τx",
            ProfileKind::ShearY => "τy",
        };
        format!("{symbol} ({})", stress(units).symbol)
    }
    fn id(self) -> &'static str {
        match self {
            ProfileKind::Pressure => "pressure",
            ProfileKind::ShearX => "tau_x",
            ProfileKind::ShearY => "tau_y",
        }
    }
    fn values(self, p: &Profile) -> &[f64] {
        match self {
            ProfileKind::Pressure => &p.pressure_n_per_cm2,
            ProfileKind::ShearX => &p.shear_x_n_per_cm2,
            ProfileKind::ShearY => &p.shear_y_n_per_cm2,
        }
    }
}

/// How a stress (N/cm²) is shown in `units`: N/cm² or kPa.
fn stress(units: UnitSystem) -> Shown {
    crate::units::of_input("N/cm²", units)
}

fn profile_line(p: &Profile, kind: ProfileKind) -> Vec<[f64; 2]> {
    p.x_cm
        .iter()
        .zip(kind.values(p))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, y)| [*x, *y])
        .collect()
}

/// What the lines of the profile plots are, once above their row (a legend
/// inside a plot would cover the pressure peaks at the track's ends).
pub fn profile_legend_ui(ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        ui.label(RichText::new("— outer track").color(OUTER).small());
        ui.label(RichText::new("— inner track").color(INNER).small());
        ui.label(
            RichText::new("dotted: road rollers")
                .color(Color32::from_gray(160))
                .small(),
        );
        ui.label(
            RichText::new("pins dashed (outer) and dotted (inner)")
                .small()
                .weak(),
        );
    });
}

/// A profile of both tracks along x; road roller positions marked.
pub fn profile_plot_ui(ui: &mut egui::Ui, kind: ProfileKind, data: &PlotData, size: Vec2) {
    ui.vertical(|ui| {
        title_ui(ui, kind.title(), kind.help(), size.x);
        let size = Vec2::new(size.x, (size.y - 20.0).max(60.0));
        let half_d = data.params.vehicle.contact_length_cm / 2.0;
        let x_axis = format!("x ({}, forward +)", data.length().symbol);
        let scale = [data.length().factor, stress(data.units).factor];
        scaled_plot(data, kind.id(), size, x_axis, kind.axis(data.units), scale)
            .include_x(-half_d)
            .include_x(half_d)
            .include_y(0.0)
            .show(ui, |plot| {
                for &x in &data.params.vehicle.road_roller_x_cm {
                    plot.vline(
                        VLine::new("road rollers", x)
                            .color(Color32::from_gray(160))
                            .style(LineStyle::dotted_dense()),
                    );
                }
                for (pi, pin) in data.pins.iter().enumerate() {
                    if let Some(pt) = pin.solution.point.as_ref() {
                        for (t, name) in [(&pt.outer, "outer"), (&pt.inner, "inner")] {
                            if let Some(p) = &t.profile {
                                plot.line(
                                    Line::new(
                                        format!("{} {name}", pin.label),
                                        profile_line(p, kind),
                                    )
                                    .color(pin_color(pi))
                                    .style(if name == "outer" {
                                        LineStyle::dashed_loose()
                                    } else {
                                        LineStyle::dotted_loose()
                                    })
                                    .width(1.5),
                                );
                            }
                        }
                    }
                }
                let Some(pt) = data.point else {
                    no_point(plot);
                    return;
                };
                for (t, name, color) in [
                    (&pt.outer, "outer track", OUTER),
                    (&pt.inner, "inner track", INNER),
                ] {
                    if let Some(p) = &t.profile {
                        plot.line(
                            Line::new(name, profile_line(p, kind))
                                .color(color)
                                .width(2.0),
                        );
                    }
                }
            });
    });
}
