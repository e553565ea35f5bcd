//! The *Sensitivity* view: a tornado chart of the elasticities
//! `(p/y)·dy/dp` of one output `y` in every input `p` at the operating
//! point ([`crate::sensitivity`]), largest first, bars to the right where
//! the output grows with the input. Drawn with the painter, one row an
//! input (its label, its bar, its number), so each bar is a widget with an
//! accessible label and a hover text (full name, preset path, value,
//! derivative with units, elasticity).
//!
//! Inputs with no elasticity (a value of zero, an input that only draws
//! the vehicle, no derivative here) have no bar; *show all* lists them
//! below the chart with their derivative.

use super::{INNER, OUTER, title_ui};
use crate::app::compute::OperatingState;
use crate::app::fields;
use crate::app::session::SensitivityState;
use crate::output::Output;
use crate::sensitivity::{ParameterSensitivity, Sensitivities};
use crate::units::UnitSystem;
use egui::text::{LayoutJob, TextWrapping};
use egui::{Color32, RichText, Sense, Stroke, Vec2, pos2};

/// The output chosen at first (and where the chosen one is not an output
/// of the given quantity): the turning radius, by its JSON path.
pub const DEFAULT_OUTPUT: &str = "turning_radius_cm";

/// Bars shown unless *show all* is on.
pub const DEFAULT_TOP: usize = 15;

/// The output grows with the input (bar to the right).
pub const GROWS: Color32 = OUTER;
/// The output falls as the input grows (bar to the left).
pub const FALLS: Color32 = INNER;

const HELP: &str = "What it shows: how strongly each input moves the chosen output at this operating point, as an elasticity: the percent change of the output for 1 % more of the input. +0.5: 1 % more of the input gives 0.5 % more of the output; −2: 1 % more of the input gives 2 % less of the output. Bars to the right: the output grows with the input; to the left: it falls. The largest are at the top. Hover a bar for the input's value, the derivative with its units and the elasticity.\n\nHow it is computed: at the solved point the six equilibrium equations hold, so the implicit function theorem gives how the solution moves when one input moves (exact derivatives in the unknowns, small differences in the input; nothing is re-solved). It is local: it tells what a small change does here, not a large one.\n\nNo bar: an input at zero (no cohesion, a centred CG, α = 0) has no elasticity, and the idler, sprocket and roller radii only draw the vehicle; 'show all' lists them with their derivatives.\n\nTry: move K and watch the bars change; choose the inner slip or a sinkage as the output; pick a library soil and see which soil constants matter there.\n\nMODEL.md: §10 (the solved point), K3 (R), P1, T1, T2 (the soil's constants)";

/// What the view says about an input: its label on the chart ("vehicle
/// weight W"), its symbol for a derivative ("W"), its full meaning and,
/// for an input of the field table, its MODEL.md tag.
#[derive(Debug, Clone, PartialEq)]
pub struct InputName {
    pub label: String,
    pub symbol: String,
    pub meaning: String,
    pub tag: Option<&'static str>,
}

/// The name of the input at the dotted preset path `path`
/// ([`crate::sensitivity::Parameter::name`]): from the field table
/// ([`fields::Field::path`]) where it is there, else the operation's
/// numbers and the road rollers by name, else the path itself.
pub fn input_name(path: &str) -> InputName {
    let named = |label: &str, symbol: &str, meaning: &str, tag| InputName {
        label: label.to_string(),
        symbol: symbol.to_string(),
        meaning: meaning.to_string(),
        tag,
    };
    if let Some(f) = fields::all_tables()
        .iter()
        .flat_map(|t| t.iter())
        .find(|f| f.path == path)
    {
        // The meaning up to its first aside: "contact length, idler bottom
        // to sprocket bottom" is "contact length" on the chart.
        let short = f
            .meaning
            .split([',', '(', ';'])
            .next()
            .unwrap_or(f.meaning)
            .trim();
        return InputName {
            label: format!("{short} {}", f.symbol),
            symbol: f.symbol.to_string(),
            meaning: f.meaning.to_string(),
            tag: Some(f.tag),
        };
    }
    // The operating point's rows, by the input table (its label holds the
    // symbol: "steering ratio K").
    if let Some((i, None)) = crate::inputs::find(path).filter(|(i, _)| !i.label.is_empty()) {
        return named(i.label, i.symbol, i.meaning, Some(i.tag));
    }
    if let Some(j) = path
        .strip_prefix("vehicle.road_roller_x_cm[")
        .and_then(|r| r.strip_suffix(']'))
        .and_then(|j| j.parse::<usize>().ok())
    {
        let symbol = format!("X{}", j + 1);
        return InputName {
            label: format!("road roller position {symbol}"),
            meaning: format!(
                "position of road roller {} from mid-contact, forward positive",
                j + 1
            ),
            symbol,
            tag: Some("§2, G4"),
        };
    }
    named(path, path, path, None)
}

/// The name of an output for the chooser: "turning radius R", "sinkage
/// front S_f,o (outer track)".
pub fn output_name(o: &Output) -> String {
    match o.side {
        Some(side) => format!("{} {} ({} track)", o.quantity.name, o.symbol(), side.name()),
        None => o.label(),
    }
}

/// Why an input has no bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoBar {
    /// Its value is zero: no relative change (its derivative is shown).
    AtZero,
    /// It only draws the vehicle, or its derivative is zero.
    NoEffect,
    /// No derivative here (K at straight running; an infinite R).
    Undefined,
}

/// The inputs of output `k`: those with a bar, by |elasticity| largest
/// first (file order among equals), and the rest with why they have none.
pub fn ranked(
    s: &Sensitivities,
    k: usize,
) -> (
    Vec<&ParameterSensitivity>,
    Vec<(&ParameterSensitivity, NoBar)>,
) {
    let mut bars = vec![];
    let mut rest = vec![];
    for p in &s.parameters {
        let (d, e) = (p.derivatives[k], p.elasticities[k]);
        if !d.is_finite() {
            rest.push((p, NoBar::Undefined));
        } else if p.parameter.drawing_only() || d == 0.0 {
            rest.push((p, NoBar::NoEffect));
        } else if e.is_finite() && e != 0.0 {
            bars.push(p);
        } else if p.parameter.value == 0.0 {
            rest.push((p, NoBar::AtZero));
        } else {
            rest.push((p, NoBar::Undefined));
        }
    }
    bars.sort_by(|a, b| b.elasticities[k].abs().total_cmp(&a.elasticities[k].abs()));
    (bars, rest)
}

/// A number with about four significant digits ("0.278", "582", "1.23e-5").
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    if !x.is_finite() {
        return "—".to_string();
    }
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.3e}");
    }
    let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The unit of a derivative: the output's unit per the input's ("cm/N",
/// "1/°", "cm/(N/cm^(2+n1))"), "" where both are dimensionless.
pub fn derivative_unit(output: &str, input: &str) -> String {
    let per = if input.contains(['/', '·', '^']) {
        format!("({input})")
    } else {
        input.to_string()
    };
    match (output.is_empty(), input.is_empty()) {
        (true, true) => String::new(),
        (false, true) => output.to_string(),
        (true, false) => format!("1/{per}"),
        (false, false) => format!("{output}/{per}"),
    }
}

/// Input `p`'s derivative of output `o` (index `k`) in the display units
/// `units`, and its unit: the file derivative × the output's factor / the
/// input's ("m/kN" in SI for "cm/N").
pub fn shown_derivative(
    p: &ParameterSensitivity,
    o: &Output,
    k: usize,
    units: UnitSystem,
) -> (f64, String) {
    let y = crate::units::of_output(o.quantity.unit, units);
    let x = crate::units::of_input(p.parameter.unit, units);
    let d = p.derivatives[k] * y.factor / x.factor;
    (d, derivative_unit(y.symbol, x.symbol))
}

/// A value with its unit ("582 N", "0.2", "35 °").
fn with_unit(x: f64, unit: &str) -> String {
    if unit.is_empty() {
        fmt_num(x)
    } else {
        format!("{} {unit}", fmt_num(x))
    }
}

/// The hover text of an input for output `o` (index `k`): its full name
/// and path, value, derivative with units and elasticity in words.
fn hover_text(p: &ParameterSensitivity, o: &Output, k: usize, units: UnitSystem) -> String {
    let name = input_name(&p.parameter.name);
    let e = p.elasticities[k];
    let (d, unit) = shown_derivative(p, o, k, units);
    let x = crate::units::of_input(p.parameter.unit, units);
    let ys = o.symbol();
    let mut text = format!(
        "{} ({})\nin the preset: {}\nvalue: {}\nd{ys}/d{} = {}{}",
        name.label,
        name.meaning,
        p.parameter.name,
        with_unit(x.value(p.parameter.value), x.symbol),
        name.symbol,
        fmt_num(d),
        if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        },
    );
    if e.is_finite() && e != 0.0 {
        text.push_str(&format!(
            "\nelasticity {e:+.3}: 1 % more {} gives {:.3} % {} {ys}",
            name.symbol,
            e.abs(),
            if e > 0.0 { "more" } else { "less" }
        ));
    } else if p.parameter.drawing_only() {
        text.push_str("\nit only draws the vehicle: no effect on the result");
    } else if p.parameter.value == 0.0 && d.is_finite() {
        text.push_str("\nno elasticity at a value of zero (the derivative above says how it acts)");
    }
    if let Some(tag) = name.tag {
        text.push_str(&format!("\nMODEL.md {tag}"));
    }
    text
}

/// A round end for the chart's axis at or above `m` (1, 2, 2.5, 5 × 10^k).
fn nice_max(m: f64) -> f64 {
    if !(m.is_finite() && m > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(m.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|f| f * p)
        .find(|&v| v >= m * (1.0 - 1e-12))
        .unwrap_or(10.0 * p)
}

/// Text cut with "…" at `width`.
fn truncated(
    ui: &egui::Ui,
    text: &str,
    font: egui::FontId,
    color: Color32,
    width: f32,
) -> std::sync::Arc<egui::Galley> {
    let mut job = LayoutJob::simple_singleline(text.to_string(), font, color);
    job.wrap = TextWrapping::truncate_at_width(width.max(10.0));
    ui.painter().layout_job(job)
}

/// The view: its title and help, the output chooser, the chart (or why
/// there is none) and, with *show all*, the inputs without a bar.
/// `output` is the chosen output's JSON path, `show_all` the toggle;
/// `state` the result shown and `sens` its sensitivities, if computed.
/// The chart's rows are made as low as they may be (down to the text's
/// height) so that the chart fits in `height` (`f32::INFINITY`: rows of
/// the usual height; the one-column layout scrolls).
pub fn sensitivity_ui(
    ui: &mut egui::Ui,
    output: &mut String,
    show_all: &mut bool,
    state: Option<&OperatingState>,
    sens: Option<&SensitivityState>,
    height: f32,
    units: UnitSystem,
) {
    let top = ui.cursor().top();
    let width = ui.available_width();
    let Some((state, sens, s)) = ready_ui(ui, state, sens, width) else {
        return;
    };
    let k = s
        .outputs
        .iter()
        .position(|o| o.json_path() == *output)
        .or_else(|| {
            s.outputs
                .iter()
                .position(|o| o.json_path() == DEFAULT_OUTPUT)
        })
        .unwrap_or(0);
    let o = s.outputs[k];
    let oname = output_name(&o);
    title_ui(
        ui,
        &format!("Sensitivity of the {oname} to each input"),
        HELP,
        width,
    );
    let (bars, rest) = ranked(s, k);
    chooser_ui(ui, s, k, (output, show_all), bars.len(), units);
    let ys = o.symbol();
    ui.label(
        RichText::new(format!(
            "Each bar: the % change of {ys} for 1 % more of that input, at this operating point. Bar to the right (blue): {ys} grows with the input; to the left (orange): it falls."
        ))
        .small(),
    );
    if bars.is_empty() {
        ui.label(no_bars_text(s, k, &oname));
    } else {
        let shown = if *show_all {
            bars.len()
        } else {
            bars.len().min(DEFAULT_TOP)
        };
        // What is left for the chart: its rows and its scale, with the
        // line under it.
        let left = height - (ui.cursor().top() - top) - ui.spacing().item_spacing.y;
        chart_ui(ui, &bars[..shown], (&o, k, units), left);
    }
    if *show_all && !rest.is_empty() {
        rest_ui(ui, &rest, &o, k, units);
    }
    ui.label(
        RichText::new(format!(
            "Computed at K = {}, {} in {:.0} ms.",
            super::fmt_k(state.params.operation.steering_ratio),
            given_text(state, units),
            sens.compute_ms
        ))
        .small()
        .weak(),
    );
}

/// The result shown and its sensitivities, if there are any to chart;
/// else says why not (not solved, not converged, computing, failed).
fn ready_ui<'a>(
    ui: &mut egui::Ui,
    state: Option<&'a OperatingState>,
    sens: Option<&'a SensitivityState>,
    width: f32,
) -> Option<(&'a OperatingState, &'a SensitivityState, &'a Sensitivities)> {
    let Some(state) = state else {
        ui.label("Not solved yet.");
        return None;
    };
    if state.solution.converged_point().is_none() {
        title_ui(ui, "Sensitivity of the outputs to the inputs", HELP, width);
        ui.colored_label(
            ui.visuals().error_fg_color,
            "The operating point did not converge for these inputs, so there is nothing to differentiate: no sensitivities. Change the inputs back toward a case that solves (Edit, Undo), or try another steering ratio or slip.",
        );
        return None;
    }
    let Some(sens) = sens else {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label("computing the sensitivities…");
        });
        return None;
    };
    match &sens.result {
        Ok(s) => Some((state, sens, s)),
        Err(e) => {
            title_ui(ui, "Sensitivity of the outputs to the inputs", HELP, width);
            ui.colored_label(
                ui.visuals().error_fg_color,
                format!("The sensitivities could not be computed at this point: {e}"),
            );
            None
        }
    }
}

/// The output chooser (it sets `output`, a JSON path), the output's value
/// here, *show all* and how many bars are left out.
fn chooser_ui(
    ui: &mut egui::Ui,
    s: &Sensitivities,
    k: usize,
    (output, show_all): (&mut String, &mut bool),
    bars: usize,
    units: UnitSystem,
) {
    let o = s.outputs[k];
    ui.horizontal_wrapped(|ui| {
        let label = ui.label("Output:");
        let mut chosen = k;
        egui::ComboBox::from_id_salt("sensitivity output")
            .selected_text(output_name(&o))
            .show_ui(ui, |ui| {
                for (i, out) in s.outputs.iter().enumerate() {
                    ui.selectable_value(&mut chosen, i, output_name(out));
                }
            })
            .response
            .labelled_by(label.id);
        if chosen != k {
            *output = s.outputs[chosen].json_path();
        }
        let y = crate::units::of_output(o.quantity.unit, units);
        let here = with_unit(y.value(s.values[k]), y.symbol);
        ui.label(format!("here {} = {here}", o.symbol()));
        ui.separator();
        ui.checkbox(show_all, format!("show all {} inputs", s.parameters.len()))
            .on_hover_text("Every input with a bar, then those without one (at zero, drawing only, no derivative here) with their derivatives");
        if !*show_all && bars > DEFAULT_TOP {
            ui.label(
                RichText::new(format!("(the {DEFAULT_TOP} largest of {bars} bars)")).small(),
            );
        }
    });
}

/// Why output `k` (named `oname`) has no bars.
fn no_bars_text(s: &Sensitivities, k: usize, oname: &str) -> String {
    if !s.values[k].is_finite() {
        format!(
            "{oname} is infinite here (straight running), so it has no derivatives: choose another output."
        )
    } else if s.values[k] == 0.0 {
        format!(
            "{oname} is zero here, so a relative change (an elasticity) means nothing; 'show all' lists the derivatives."
        )
    } else {
        "No input changes this output here.".to_string()
    }
}

/// The inputs without a bar, each with why and its derivative.
fn rest_ui(
    ui: &mut egui::Ui,
    rest: &[(&ParameterSensitivity, NoBar)],
    o: &Output,
    k: usize,
    units: UnitSystem,
) {
    let ys = o.symbol();
    ui.label(RichText::new("Inputs without a bar:").strong());
    for (p, why) in rest {
        let name = input_name(&p.parameter.name);
        let (d, unit) = shown_derivative(p, o, k, units);
        let text = match why {
            NoBar::AtZero => format!(
                "{}: 0, so no elasticity; d{ys}/d{} = {}",
                name.label,
                name.symbol,
                with_unit(d, &unit)
            ),
            NoBar::NoEffect if p.parameter.drawing_only() => {
                format!("{}: only draws the vehicle, no effect", name.label)
            }
            NoBar::NoEffect => format!("{}: no effect on {ys} here", name.label),
            NoBar::Undefined => format!("{}: no derivative here", name.label),
        };
        ui.label(RichText::new(text).small())
            .on_hover_text(hover_text(p, o, k, units));
    }
}

/// The given quantity as the status says it: "i_o = 0.2" or "T4 = 150 N".
fn given_text(state: &OperatingState, units: UnitSystem) -> String {
    match state.params.operation.mode {
        crate::params::Mode::OuterSlip(i) => format!("i_o = {}", fmt_num(i)),
        crate::params::Mode::DrawbarPull(t) => {
            let n = crate::units::of_output(crate::output::Unit::Newton, units);
            format!("T4 = {}", with_unit(n.value(t), n.symbol))
        }
    }
}

/// The tornado chart: one row an input, its label left, its bar about
/// the zero line, its elasticity beside the zero line on the bar's other
/// side; a scale under it.
fn chart_ui(
    ui: &mut egui::Ui,
    bars: &[&ParameterSensitivity],
    (o, k, units): (&Output, usize, UnitSystem),
    height: f32,
) {
    // Rows touch (each bar keeps a margin inside its row).
    ui.scope(|ui| {
        ui.spacing_mut().item_spacing.y = 0.0;
        chart_rows(ui, bars, (o, k, units), height);
    });
}

/// Where the chart's parts sit: the label column, the zero line, half the
/// bars' room, the axis' end, the row height; the fonts and colours.
struct Chart {
    width: f32,
    row_h: f32,
    label_w: f32,
    x0: f32,
    chart_w: f32,
    zero: f32,
    half: f32,
    m: f64,
    font: egui::FontId,
    small: egui::FontId,
    ink: Color32,
    weak: Color32,
}

/// The scale's ticks, as fractions of the axis' end.
const TICKS: [f64; 5] = [-1.0, -0.5, 0.0, 0.5, 1.0];

fn chart_rows(
    ui: &mut egui::Ui,
    bars: &[&ParameterSensitivity],
    (o, k, units): (&Output, usize, UnitSystem),
    height: f32,
) {
    let width = ui.available_width();
    let text_h = ui.text_style_height(&egui::TextStyle::Body);
    let small_h = ui.text_style_height(&egui::TextStyle::Small);
    // The rows and the scale (two small lines: its numbers, the line
    // under the chart) in `height`, each row between the text's height
    // and a comfortable one.
    let fit = (height - 2.0 * (small_h + 6.0)) / bars.len().max(1) as f32;
    let label_w = (0.4 * width).clamp(90.0, 300.0);
    let gap = 8.0;
    let chart_w = (width - label_w - gap).max(60.0);
    let x0 = ui.cursor().left() + label_w + gap;
    let chart = Chart {
        width,
        row_h: fit.clamp(text_h + 1.0, text_h + 10.0),
        label_w,
        x0,
        chart_w,
        zero: x0 + 0.5 * chart_w,
        half: 0.5 * chart_w - 2.0,
        m: nice_max(
            bars.iter()
                .map(|p| p.elasticities[k].abs())
                .fold(0.0, f64::max),
        ),
        font: egui::TextStyle::Body.resolve(ui.style()),
        small: egui::TextStyle::Small.resolve(ui.style()),
        ink: ui.visuals().text_color(),
        weak: ui.visuals().weak_text_color(),
    };
    let top = ui.cursor().top();
    for p in bars {
        bar_row_ui(ui, &chart, p, (o, k, units));
    }
    // The zero line, the grid and the scale.
    let bottom = ui.cursor().top();
    let painter = ui.painter();
    for t in TICKS {
        let x = chart.zero + t as f32 * chart.half;
        let stroke = if t == 0.0 {
            Stroke::new(1.5, chart.ink)
        } else {
            Stroke::new(0.5, chart.weak.gamma_multiply(0.6))
        };
        painter.line_segment([pos2(x, top), pos2(x, bottom)], stroke);
    }
    scale_ui(ui, &chart, small_h);
}

/// One input's row: its label, its bar about the zero line, its
/// elasticity on the bar's other side; a widget with a label and a hover.
fn bar_row_ui(
    ui: &mut egui::Ui,
    c: &Chart,
    p: &ParameterSensitivity,
    (o, k, units): (&Output, usize, UnitSystem),
) {
    let e = p.elasticities[k];
    let name = input_name(&p.parameter.name);
    let (rect, response) = ui.allocate_exact_size(Vec2::new(c.width, c.row_h), Sense::hover());
    let painter = ui.painter_at(rect.expand2(Vec2::new(0.0, 1.0)));
    if response.hovered() {
        painter.rect_filled(rect, 2.0, ui.visuals().widgets.hovered.weak_bg_fill);
    }
    let galley = truncated(ui, &name.label, c.font.clone(), c.ink, c.label_w);
    painter.galley(
        pos2(rect.left(), rect.center().y - 0.5 * galley.size().y),
        galley,
        c.ink,
    );
    let len = (e.abs() / c.m) as f32 * c.half;
    let color = if e > 0.0 { GROWS } else { FALLS };
    let (l, r) = if e > 0.0 {
        (c.zero, c.zero + len)
    } else {
        (c.zero - len, c.zero)
    };
    let bar = egui::Rect::from_min_max(
        pos2(l, rect.top() + 3.0),
        pos2(r.max(l + 1.0), rect.bottom() - 3.0),
    );
    painter.rect_filled(bar, 1.0, color);
    // The number on the bar's other side of the zero line.
    let number = painter.layout_no_wrap(format!("{e:+.3}"), c.small.clone(), c.ink);
    let y = rect.center().y - 0.5 * number.size().y;
    let at = if e > 0.0 {
        pos2(c.zero - 4.0 - number.size().x, y)
    } else {
        pos2(c.zero + 4.0, y)
    };
    painter.galley(at, number, c.ink);
    let label = format!("{}: elasticity {e:+.3}", name.label);
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Label, true, &label));
    response.on_hover_text(hover_text(p, o, k, units));
}

/// The scale under the chart: the ticks' values and the axis' name.
fn scale_ui(ui: &mut egui::Ui, c: &Chart, small_h: f32) {
    let (scale, _) = ui.allocate_exact_size(Vec2::new(c.width, small_h + 4.0), Sense::hover());
    for t in TICKS {
        let x = c.zero + t as f32 * c.half;
        let v = t * c.m;
        let text = if v == 0.0 {
            "0".to_string()
        } else {
            format!("{v:+}")
        };
        let g = ui.painter().layout_no_wrap(text, c.small.clone(), c.weak);
        let gx = (x - 0.5 * g.size().x).clamp(c.x0, c.x0 + c.chart_w - g.size().x);
        ui.painter().galley(pos2(gx, scale.top() + 2.0), g, c.weak);
    }
    let g =
        ui.painter()
            .layout_no_wrap("elasticity (% per %)".to_string(), c.small.clone(), c.weak);
    let gx = scale.left() + c.label_w - g.size().x;
    ui.painter()
        .galley(pos2(gx.max(scale.left()), scale.top() + 2.0), g, c.weak);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_have_names_from_the_field_table_and_the_operation() {
        assert_eq!(
            input_name("soil.k1").label,
            "loading pressure–sinkage modulus k1"
        );
        assert_eq!(input_name("vehicle.weight_n").label, "vehicle weight W");
        assert_eq!(
            input_name("vehicle.contact_length_cm").label,
            "contact length D"
        );
        assert_eq!(
            input_name("operation.steering_ratio").label,
            "steering ratio K"
        );
        assert_eq!(
            input_name("vehicle.road_roller_x_cm[1]").label,
            "road roller position X2"
        );
        assert_eq!(input_name("soil.nothing").label, "soil.nothing");
    }

    #[test]
    fn numbers_and_units_read_well() {
        assert_eq!(fmt_num(0.278), "0.278");
        assert_eq!(fmt_num(582.0), "582");
        assert_eq!(fmt_num(-2.24273), "-2.243");
        assert_eq!(fmt_num(1.23e-5), "1.230e-5");
        assert_eq!(derivative_unit("cm", "N"), "cm/N");
        assert_eq!(derivative_unit("cm", ""), "cm");
        assert_eq!(derivative_unit("", "°"), "1/°");
        assert_eq!(derivative_unit("", ""), "");
        assert_eq!(derivative_unit("cm", "N/cm^(2+n1)"), "cm/(N/cm^(2+n1))");
        assert_eq!(nice_max(2.24), 2.5);
        assert_eq!(nice_max(0.64), 1.0);
        assert_eq!(nice_max(0.0), 1.0);
    }
}
