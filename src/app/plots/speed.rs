//! The turn against speed (MODEL.md §8a): one plot per quantity, the
//! case's curve over the outer track's speed from rest to a little past the
//! limit speed, the operating point marked and the limit drawn as a
//! vertical line. Speeds in km/h (SI) or cm/s (the paper's units), values
//! in the display units.

use super::{CURRENT, PlotData, base_plot, title_ui};
use crate::app::speed::SpeedCurve;
use crate::output::{self, Output, Unit};
use crate::params::Mode;
use crate::solution::OperatingPoint;
use crate::units::{self, Shown};
use egui::{Color32, Vec2};
use egui_plot::{Line, LineStyle, MarkerShape, Points, VLine};

/// The curve's colour (one case: the current K's).
const COLOR: Color32 = CURRENT;
/// The limit speed's line.
const LIMIT: Color32 = Color32::from_rgb(90, 90, 90);

/// A plot against speed: its id, title, help and the output it draws.
pub struct SpeedQuantity {
    pub id: &'static str,
    pub title: &'static str,
    pub help: &'static str,
    /// The output; `None`: the one solved for (T4 given i_o, i_o given T4).
    pub output: Option<Output>,
}

impl SpeedQuantity {
    /// The output drawn for the case `mode`.
    fn output(&self, mode: Mode) -> Output {
        self.output.unwrap_or(match mode {
            Mode::OuterSlip(_) => Output::of(&output::DRAWBAR_PULL),
            Mode::DrawbarPull(_) => Output::of(&output::OUTER_SLIP),
        })
    }
}

pub const SPEED_RADIUS: SpeedQuantity = SpeedQuantity {
    id: "v_r",
    title: "Turning radius R",
    help: "What it shows: the radius of the turn at each speed of the outer track, the steering ratio K and the given slip or pull held.\n\nBehind it: at speed the centrifugal force (W/g)·ω² pushes outward at the centre of gravity; the soil under the tracks must hold it, so the tracks slip sideways more and the turn changes.\n\nTry: drag the speed slider and follow the red diamond; past the dashed line no steady turn is left.\n\nMODEL.md: §8a S1–S4, K3",
    output: Some(Output::of(&output::TURNING_RADIUS)),
};
pub const SPEED_POLE: SpeedQuantity = SpeedQuantity {
    id: "v_xp",
    title: "Turning centre x_p",
    help: "What it shows: where the turning centre lies along the vehicle, forward of the middle of the track positive; the grey lines are the front and rear ends of the track on the ground.\n\nBehind it: the centrifugal force moves the turning centre forward. When it reaches the front of the track, the whole track slides outward: the vehicle skids sideways (Wong's high-speed turning). That is the limit speed here.\n\nMODEL.md: §8a, eq. 5, §10 sanity check",
    output: Some(Output::of(&output::POLE_X)),
};
pub const SPEED_GIVEN: SpeedQuantity = SpeedQuantity {
    id: "v_q",
    title: "Drawbar pull T4 (outer slip i_o if T4 is given)",
    help: "What it shows: the quantity solved for at each speed: the drawbar pull T4 where the outer slip is given, the outer slip where the pull is given.\n\nBehind it: the forces along the vehicle, eq. 1, now with the centrifugal force's forward part.\n\nMODEL.md: §8a S4, eq. 1",
    output: None,
};
pub const SPEED_LOAD: SpeedQuantity = SpeedQuantity {
    id: "v_dp",
    title: "Load transfer P_o − P_i",
    help: "What it shows: how much more load the outer track carries than the inner one.\n\nBehind it: the roll moment, eq. 4: the centrifugal force acts at the height of the centre of gravity and tips the vehicle outward, so the outer track takes the load — the paper's finding that the inner track carries and sinks less, turned round at speed.\n\nMODEL.md: §8a S4, S5, eq. 4",
    output: Some(Output::of(&output::LOAD_TRANSFER)),
};
pub const SPEED_ROLL: SpeedQuantity = SpeedQuantity {
    id: "v_roll",
    title: "Roll θlat",
    help: "What it shows: the roll of the vehicle, positive with the outer track lower.\n\nBehind it: the outer track, carrying more load, sinks deeper.\n\nMODEL.md: §1, G2, §8a",
    output: Some(Output::of(&output::ROLL)),
};
pub const SPEED_LATERAL: SpeedQuantity = SpeedQuantity {
    id: "v_ay",
    title: "Lateral acceleration a_y",
    help: "What it shows: the sideways acceleration of the turn, ω²·R, in units of g.\n\nBehind it: ω is the turning rate; at a given radius it grows with the square of the speed.\n\nMODEL.md: §8a S5",
    output: Some(Output::of(&output::LATERAL_ACCELERATION)),
};

/// How a speed (cm/s) is shown.
fn speed_shown(data: &PlotData) -> Shown {
    units::of_output(Unit::CmPerS, data.units)
}

/// A speed in the display units, as text ("17.4 km/h").
fn speed_text(data: &PlotData, v_cm_s: f64) -> String {
    speed_shown(data).text(v_cm_s, 1)
}

/// The line above the speed plots: the limit speed of the case and why
/// the turn ends there, or that it is being worked out.
pub fn limit_line_ui(ui: &mut egui::Ui, data: &PlotData) {
    let Some(speed) = data.speed else { return };
    let text = match speed.limit() {
        None => "Finding the limit speed…".to_string(),
        Some(l) => match l.limit_speed_cm_s {
            Some(v) if l.reason.located() => format!(
                "Limit speed {} ({}): {}. Dashed line on the plots.",
                speed_text(data, v),
                alternative_speed(data, v),
                l.reason.short()
            ),
            _ => capitalised(l.reason.short()),
        },
    };
    let tip = speed.limit().map_or(String::new(), |l| l.message())
        + "\n\nThe largest speed of the outer track with a steady turn at this steering ratio and slip (or pull). MODEL.md §8a";
    ui.label(egui::RichText::new(text).strong())
        .on_hover_text(tip);
}

/// A speed in the other unit (cm/s in SI, km/h in the paper's units), so
/// both read it.
fn alternative_speed(data: &PlotData, v_cm_s: f64) -> String {
    let other = match data.units {
        units::UnitSystem::Si => units::UnitSystem::Paper,
        units::UnitSystem::Paper => units::UnitSystem::Si,
    };
    units::of_output(Unit::CmPerS, other).text(v_cm_s, 1)
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or(String::new(), |f| {
        f.to_uppercase().collect::<String>() + c.as_str()
    })
}

/// One quantity against speed: the curve (its physical stretches solid,
/// the others faded and named by what is wrong), the operating point, the
/// limit speed; the turning centre's plot with the ends of the track.
pub fn speed_plot_ui(ui: &mut egui::Ui, q: &SpeedQuantity, data: &PlotData, size: Vec2) {
    let Some(speed) = data.speed else { return };
    let o = q.output(data.params.operation.mode);
    ui.vertical(|ui| {
        // The quantity solved for names itself: T4 or i_o.
        let title = match q.output {
            Some(_) => q.title.to_string(),
            None => format!("{} {}", capitalised(o.quantity.name), o.quantity.symbol),
        };
        title_ui(ui, &title, q.help, size.x);
        let size = Vec2::new(size.x, (size.y - 20.0).max(60.0));
        let vs = speed_shown(data);
        let x_axis = format!("V_to ({})", vs.symbol);
        base_plot(data, q.id, size, x_axis, units::axis(&o, data.units))
            .link_axis(egui::Id::unique("trackturn speed plots"), [true, false])
            .link_cursor(egui::Id::unique("trackturn speed cursor"), [true, false])
            .include_x(0.0)
            .show(ui, |plot| {
                curve_ui(plot, data, speed, &o);
                if q.id == SPEED_POLE.id {
                    track_ends_ui(plot, data);
                }
                limit_ui(plot, data, speed);
                if let Some(pt) = data.point {
                    point_ui(plot, data, pt, &o);
                }
            });
    });
}

/// The curve against speed, in display units.
fn curve_ui(plot: &mut egui_plot::PlotUi<'_>, data: &PlotData, speed: &SpeedCurve, o: &Output) {
    let d = data.params.vehicle.contact_length_cm;
    let vs = speed_shown(data);
    let segs = speed.curve().segments_by(
        d,
        |v, _| vs.value(v),
        |pt| units::output_value(o, pt, data.units),
    );
    for (flag, seg) in segs {
        match flag {
            None => plot.line(Line::new("the steady turn", seg).color(COLOR).width(2.2)),
            Some(why) => plot.line(
                Line::new(format!("not a steady turn: {why}"), seg)
                    .color(COLOR.gamma_multiply(0.35))
                    .width(1.0),
            ),
        }
    }
}

/// The ends of the track on the ground, `±D/2` (the turning centre's plot).
fn track_ends_ui(plot: &mut egui_plot::PlotUi<'_>, data: &PlotData) {
    let half = 0.5 * data.params.vehicle.contact_length_cm;
    let ys = units::of_output(Unit::Cm, data.units);
    for (name, y) in [("front of the track", half), ("rear of the track", -half)] {
        plot.hline(
            egui_plot::HLine::new(name, ys.value(y))
                .color(LIMIT)
                .style(LineStyle::dotted_dense())
                .width(1.0),
        );
    }
}

/// The limit speed, a dashed vertical line named with its reason.
fn limit_ui(plot: &mut egui_plot::PlotUi<'_>, data: &PlotData, speed: &SpeedCurve) {
    let Some(limit) = speed.limit() else { return };
    let Some(v) = limit.limit_speed_cm_s.filter(|_| limit.reason.located()) else {
        return;
    };
    let name = format!(
        "limit speed {}: {}",
        speed_text(data, v),
        limit.reason.short()
    );
    plot.vline(
        VLine::new(name, speed_shown(data).value(v))
            .color(LIMIT)
            .style(LineStyle::dashed_loose())
            .width(1.5),
    );
}

/// The operating point at its speed.
fn point_ui(plot: &mut egui_plot::PlotUi<'_>, data: &PlotData, pt: &OperatingPoint, o: &Output) {
    let x = speed_shown(data).value(pt.outer_track_speed_cm_s);
    plot.points(
        Points::new(
            "operating point",
            vec![[x, units::output_value(o, pt, data.units)]],
        )
        .shape(MarkerShape::Diamond)
        .radius(7.0)
        .color(CURRENT),
    );
}
