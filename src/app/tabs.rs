//! The central area's views as one table: per [`Tab`], its name and which
//! plots it shows in which order ([`Layout`]). The same table is drawn wide
//! (rows of a grid that fills the area, [`plots_ui`]) or narrow (one plot
//! under the other, each as wide as the screen, [`column_ui`]).
//!
//! A new view is a new row of [`TABS`] (and a [`Plot`] kind if it draws
//! something new); nothing else lists the tabs.

use super::Tab;
use super::plots::speed::{
    self, SPEED_GIVEN, SPEED_LATERAL, SPEED_LOAD, SPEED_POLE, SPEED_RADIUS, SPEED_ROLL,
    SpeedQuantity,
};
use super::plots::{
    self, DRAWBAR_PULL, INNER_SLIP, MOMENT, PlotData, ProfileKind, Quantity, RADIUS,
    SINK_INNER_FRONT, SINK_INNER_REAR, SINK_OUTER_FRONT, SINK_OUTER_REAR,
};
use egui::{RichText, Vec2};

/// What the two series of a sinkage plot are.
const SINKAGE_KEY: &str = "Sinkage plots: line = front idler, dots = rear sprocket.";

/// One plot of a tab.
#[derive(Clone, Copy)]
pub enum Plot {
    /// A curve against outer slip ([`plots::curve_plot_ui`]), with a second
    /// quantity drawn with markers if given (the sprocket's sinkage).
    Curve(&'static Quantity, Option<&'static Quantity>),
    /// The side view of the outer (`true`) or the inner track.
    SideView(bool),
    /// The top view.
    TopView,
    /// A profile along the tracks.
    Profile(ProfileKind),
    /// A quantity against the outer track's speed ([`speed::speed_plot_ui`]).
    Speed(&'static SpeedQuantity),
}

/// A place in a row of the wide layout.
#[derive(Clone, Copy)]
pub enum Slot {
    /// One plot, `span` cells wide.
    One(Plot, u8),
    /// Plots one above the other in one cell, each an equal share of its
    /// height; in the narrow layout each half as high as a plot there if
    /// `halves`, else as high as one.
    Stack(&'static [Plot], bool),
}

/// How high a row of the wide layout is.
#[derive(Clone, Copy)]
pub enum Height {
    /// The area's height shared by this many rows.
    Share(f32),
    /// What is left of the area's height.
    Rest,
}

/// A line of a tab's layout.
#[derive(Clone, Copy)]
pub enum Row {
    /// Plots side by side (wide), each cell one of `cols` of the width.
    Plots {
        cols: f32,
        height: Height,
        slots: &'static [Slot],
    },
    /// The profiles' legend (outer and inner track, rollers, pins).
    ProfileLegend,
    /// The limit speed of the case in words (the speed view).
    SpeedLimit,
}

/// What a tab shows above and in its plots.
#[derive(Clone, Copy)]
pub struct Layout {
    /// The curves' legend strip above the plots.
    pub legend: bool,
    /// The line that says what a sinkage plot's two series are.
    pub sinkage_key: bool,
    pub rows: &'static [Row],
}

/// A tab: its name in the toolbar and its plots (`None`: the
/// *Sensitivity* view, drawn by [`plots::sensitivity`]).
pub struct TabEntry {
    pub tab: Tab,
    pub name: &'static str,
    pub layout: Option<Layout>,
}

const fn curve(q: &'static Quantity) -> Slot {
    Slot::One(Plot::Curve(q, None), 1)
}

const fn speed_plot(q: &'static SpeedQuantity) -> Slot {
    Slot::One(Plot::Speed(q), 1)
}

/// The side views of both tracks.
const SIDES: [Plot; 2] = [Plot::SideView(true), Plot::SideView(false)];

/// Every tab, in the toolbar's order.
pub const TABS: [TabEntry; 6] = [
    TabEntry {
        tab: Tab::Overview,
        name: "Overview",
        layout: Some(Layout {
            legend: true,
            sinkage_key: false,
            rows: &[
                Row::Plots {
                    cols: 3.0,
                    height: Height::Share(2.0),
                    slots: &[curve(&DRAWBAR_PULL), curve(&RADIUS), curve(&MOMENT)],
                },
                Row::Plots {
                    cols: 3.0,
                    height: Height::Share(2.0),
                    slots: &[
                        curve(&INNER_SLIP),
                        Slot::Stack(&SIDES, true),
                        Slot::One(Plot::TopView, 1),
                    ],
                },
            ],
        }),
    },
    TabEntry {
        tab: Tab::Curves,
        name: "Curves vs slip",
        layout: Some(Layout {
            legend: true,
            sinkage_key: true,
            rows: &[
                Row::Plots {
                    cols: 3.0,
                    height: Height::Share(2.0),
                    slots: &[curve(&DRAWBAR_PULL), curve(&INNER_SLIP), curve(&RADIUS)],
                },
                Row::Plots {
                    cols: 3.0,
                    height: Height::Share(2.0),
                    slots: &[
                        curve(&MOMENT),
                        Slot::One(Plot::Curve(&SINK_OUTER_FRONT, Some(&SINK_OUTER_REAR)), 1),
                        Slot::One(Plot::Curve(&SINK_INNER_FRONT, Some(&SINK_INNER_REAR)), 1),
                    ],
                },
            ],
        }),
    },
    TabEntry {
        tab: Tab::Speed,
        name: "Curves vs speed",
        layout: Some(Layout {
            legend: false,
            sinkage_key: false,
            rows: &[
                Row::SpeedLimit,
                Row::Plots {
                    cols: 3.0,
                    height: Height::Share(2.0),
                    slots: &[
                        speed_plot(&SPEED_RADIUS),
                        speed_plot(&SPEED_POLE),
                        speed_plot(&SPEED_GIVEN),
                    ],
                },
                Row::Plots {
                    cols: 3.0,
                    height: Height::Rest,
                    slots: &[
                        speed_plot(&SPEED_LOAD),
                        speed_plot(&SPEED_ROLL),
                        speed_plot(&SPEED_LATERAL),
                    ],
                },
            ],
        }),
    },
    TabEntry {
        tab: Tab::Tracks,
        name: "Tracks: sinkage, pressure, shear",
        layout: Some(Layout {
            legend: false,
            sinkage_key: false,
            rows: &[
                Row::Plots {
                    cols: 2.0,
                    height: Height::Share(2.0),
                    slots: &[
                        Slot::One(Plot::SideView(true), 1),
                        Slot::One(Plot::SideView(false), 1),
                    ],
                },
                Row::ProfileLegend,
                // What is left under the side views and the legend.
                Row::Plots {
                    cols: 3.0,
                    height: Height::Rest,
                    slots: &[
                        Slot::One(Plot::Profile(ProfileKind::Pressure), 1),
                        Slot::One(Plot::Profile(ProfileKind::ShearX), 1),
                        Slot::One(Plot::Profile(ProfileKind::ShearY), 1),
                    ],
                },
            ],
        }),
    },
    TabEntry {
        tab: Tab::TopView,
        name: "Top view",
        layout: Some(Layout {
            legend: true,
            sinkage_key: false,
            rows: &[Row::Plots {
                cols: 3.0,
                height: Height::Share(1.0),
                slots: &[
                    Slot::One(Plot::TopView, 2),
                    Slot::Stack(
                        &[Plot::Curve(&RADIUS, None), Plot::Curve(&MOMENT, None)],
                        false,
                    ),
                ],
            }],
        }),
    },
    TabEntry {
        tab: Tab::Sensitivity,
        name: "Sensitivity",
        layout: None,
    },
];

/// The table's entry of `tab`.
pub fn entry(tab: Tab) -> &'static TabEntry {
    // Every tab has its row (a test checks it); the first is the fallback.
    TABS.iter().find(|e| e.tab == tab).unwrap_or(&TABS[0])
}

/// Draw one plot at `size`.
fn plot_ui(ui: &mut egui::Ui, plot: Plot, data: &PlotData, size: Vec2) {
    match plot {
        Plot::Curve(q, second) => plots::curve_plot_ui(ui, q, second, data, size),
        Plot::SideView(outer) => plots::side_view_ui(ui, outer, data, size),
        Plot::TopView => plots::top_view_ui(ui, data, size),
        Plot::Profile(kind) => plots::profile_plot_ui(ui, kind, data, size),
        Plot::Speed(q) => speed::speed_plot_ui(ui, q, data, size),
    }
}

/// The legend strip and the sinkage key above a tab's plots.
fn above_ui(ui: &mut egui::Ui, layout: &Layout, data: &PlotData) {
    if layout.legend {
        plots::legend_strip_ui(ui, data);
    }
    if layout.sinkage_key {
        // Above the plots, so a projector's 720 lines never cut it off.
        ui.label(RichText::new(SINKAGE_KEY).small());
    }
}

/// The wide layout: the rows of `layout` filling the area, each cell its
/// row's share of the width and of the height.
pub fn plots_ui(ui: &mut egui::Ui, layout: &Layout, data: &PlotData) {
    above_ui(ui, layout, data);
    let avail = ui.available_size();
    let gap = ui.spacing().item_spacing;
    let cell = |cols: f32, rows: f32| {
        Vec2::new(
            ((avail.x - gap.x * (cols - 1.0)) / cols).max(120.0),
            ((avail.y - gap.y * (rows - 1.0)) / rows).max(100.0),
        )
    };
    for row in layout.rows {
        match *row {
            Row::ProfileLegend => plots::profile_legend_ui(ui),
            Row::SpeedLimit => speed::limit_line_ui(ui, data),
            Row::Plots {
                cols,
                height,
                slots,
            } => {
                let c = match height {
                    Height::Share(rows) => cell(cols, rows),
                    Height::Rest => Vec2::new(cell(cols, 1.0).x, ui.available_height().max(100.0)),
                };
                ui.horizontal(|ui| {
                    for slot in slots {
                        slot_ui(ui, slot, data, c, gap);
                    }
                });
            }
        }
    }
}

/// One slot of a wide row, its cell `c`.
fn slot_ui(ui: &mut egui::Ui, slot: &Slot, data: &PlotData, c: Vec2, gap: Vec2) {
    match *slot {
        Slot::One(plot, 1) => plot_ui(ui, plot, data, c),
        Slot::One(plot, span) => {
            let n = f32::from(span);
            plot_ui(ui, plot, data, Vec2::new(n * c.x + (n - 1.0) * gap.x, c.y));
        }
        Slot::Stack(stack, _) => {
            ui.vertical(|ui| {
                let n = stack.len() as f32;
                let part = Vec2::new(c.x, (c.y - gap.y * (n - 1.0)) / n);
                for &plot in stack {
                    plot_ui(ui, plot, data, part);
                }
            });
        }
    }
}

/// The narrow layout: the plots of `layout` one under the other, in the
/// table's order, each as wide as the column.
pub fn column_ui(ui: &mut egui::Ui, layout: &Layout, data: &PlotData) {
    above_ui(ui, layout, data);
    let w = ui.available_width();
    let c = Vec2::new(w, (0.75 * w).clamp(160.0, 420.0));
    let half = Vec2::new(w, 0.5 * c.y);
    for row in layout.rows {
        match *row {
            Row::ProfileLegend => plots::profile_legend_ui(ui),
            Row::SpeedLimit => speed::limit_line_ui(ui, data),
            Row::Plots { slots, .. } => {
                for slot in slots {
                    match *slot {
                        Slot::One(plot, _) => plot_ui(ui, plot, data, c),
                        Slot::Stack(stack, halves) => {
                            for &plot in stack {
                                plot_ui(ui, plot, data, if halves { half } else { c });
                            }
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_tab_has_one_entry() {
        for tab in [
            Tab::Overview,
            Tab::Curves,
            Tab::Tracks,
            Tab::TopView,
            Tab::Sensitivity,
        ] {
            assert_eq!(TABS.iter().filter(|e| e.tab == tab).count(), 1);
            assert_eq!(entry(tab).tab, tab);
        }
    }
}
