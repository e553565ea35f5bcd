//! The numbers panel: the solver's status and every output of the
//! operating point (MODEL.md §10) with units, per-track resultants, and
//! the six equilibrium residuals, for the classroom.

use super::compute::OperatingState;
use super::plots::fmt_radius;
use crate::solution::{Solution, TrackResult};
use egui::{Color32, RichText};

/// One line of the solver status, e.g. "converged in 4 iterations, |f| = 3e-12".
pub fn status_text(sol: &Solution) -> String {
    let r = &sol.report;
    if sol.converged() {
        format!(
            "converged in {} iterations, max |f| = {:.1e}",
            r.iterations, r.residual_norm
        )
    } else {
        format!(
            "NOT CONVERGED: {} (after {} iterations, max |f| = {:.1e})",
            r.termination, r.iterations, r.residual_norm
        )
    }
}

fn row(ui: &mut egui::Ui, name: &str, tip: &str, value: String, unit: &str) {
    ui.label(name).on_hover_text(tip);
    ui.label(RichText::new(value).monospace());
    ui.label(unit);
    ui.end_row();
}

fn track_rows(ui: &mut egui::Ui, t: &TrackResult) {
    row(
        ui,
        "slip",
        "i_k (MODEL.md K2)",
        format!("{:.4}", t.slip),
        "",
    );
    row(
        ui,
        "sinkage at idler",
        "S(x_f), front (G3)",
        format!("{:.3}", t.sinkage_front_cm),
        "cm",
    );
    row(
        ui,
        "sinkage at sprocket",
        "S(x_r), rear (G3)",
        format!("{:.3}", t.sinkage_rear_cm),
        "cm",
    );
    row(
        ui,
        "normal force P",
        "P = B∫p dx (R1)",
        format!("{:.1}", t.normal_force_n),
        "N",
    );
    row(
        ui,
        "thrust T3",
        "T3 = B∫τx dx (R1)",
        format!("{:.1}", t.thrust_n),
        "N",
    );
    row(
        ui,
        "compaction res. T2",
        "T2 (R3)",
        format!("{:.1}", t.compaction_resistance_n),
        "N",
    );
    row(
        ui,
        "lateral force F",
        "F, toward O (R1, R4)",
        format!("{:.1}", t.lateral_force_n),
        "N",
    );
    row(
        ui,
        "eccentricity e",
        "e, fraction of D, rearward + (R2)",
        format!("{:.4}", t.eccentricity),
        "",
    );
}

/// The panel. `state` is the result for the current (or last valid)
/// inputs; `None` before the first solve.
pub fn numbers_ui(ui: &mut egui::Ui, state: Option<&OperatingState>) {
    ui.heading("Operating point");
    let Some(state) = state else {
        ui.label("not solved yet");
        return;
    };
    let sol = &state.solution;
    let good = sol.converged();
    let color = if good {
        Color32::from_rgb(40, 150, 60)
    } else {
        ui.visuals().error_fg_color
    };
    ui.colored_label(color, status_text(sol));
    ui.label(format!("solve time {:.1} ms", state.solve_ms));
    let Some(pt) = sol.converged_point() else {
        ui.label(
            "No operating point for these inputs: no number is shown rather than a stale one.",
        );
        residuals(ui, sol);
        return;
    };
    for w in &pt.warnings {
        ui.colored_label(Color32::from_rgb(200, 120, 0), format!("⚠ {w}"));
    }
    egui::Grid::new("numbers")
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            row(
                ui,
                "outer slip i_o",
                "i_o (K2)",
                format!("{:.4}", pt.outer_slip),
                "",
            );
            row(
                ui,
                "inner slip i_i",
                "i_i (K2)",
                format!("{:.4}", pt.inner_slip),
                "",
            );
            row(
                ui,
                "drawbar pull T4",
                "T4 (§1, eq. 1)",
                format!("{:.2}", pt.drawbar_pull_n),
                "N",
            );
            row(
                ui,
                "turning radius R",
                "R, centreline (K3)",
                fmt_radius(pt.turning_radius_cm),
                "",
            );
            row(
                ui,
                "pole x_p",
                "x_p, O = (x_p, R) (§1)",
                format!("{:.3}", pt.pole_x_cm),
                "cm",
            );
            row(
                ui,
                "turning moment M",
                "M about the pole (R2)",
                format!("{:.1}", pt.turning_moment_ncm),
                "N·cm",
            );
            row(
                ui,
                "pitch θt",
                "θt, nose-up + (§1)",
                format!("{:.3}", pt.pitch_rad.to_degrees()),
                "°",
            );
            row(
                ui,
                "roll θlat",
                "θlat, outer track lower + (§1)",
                format!("{:.3}", pt.roll_rad.to_degrees()),
                "°",
            );
            row(
                ui,
                "yaw rate ω/V_to",
                "ω per unit outer theoretical speed (K3)",
                format!("{:.5}", pt.yaw_rate_per_cm),
                "1/cm",
            );
        });
    egui::CollapsingHeader::new("Outer track")
        .default_open(true)
        .show(ui, |ui| {
            egui::Grid::new("outer")
                .num_columns(3)
                .striped(true)
                .show(ui, |ui| track_rows(ui, &pt.outer));
        });
    egui::CollapsingHeader::new("Inner track")
        .default_open(true)
        .show(ui, |ui| {
            egui::Grid::new("inner")
                .num_columns(3)
                .striped(true)
                .show(ui, |ui| track_rows(ui, &pt.inner));
        });
    residuals(ui, sol);
}

fn residuals(ui: &mut egui::Ui, sol: &Solution) {
    egui::CollapsingHeader::new("Equilibrium residuals")
        .default_open(true)
        .show(ui, |ui| {
            const NAMES: [(&str, &str); 6] = [
                (
                    "eq. 1 longitudinal force",
                    "MODEL.md §8 eq. 1, divided by W",
                ),
                ("eq. 2 vertical force", "MODEL.md §8 eq. 2, divided by W"),
                ("eq. 3 lateral force", "MODEL.md §8 eq. 3, divided by W"),
                ("eq. 4 roll moment", "MODEL.md §8 eq. 4, divided by W·D"),
                ("eq. 5 yaw moment", "MODEL.md §8 eq. 5, divided by W·D"),
                (
                    "eq. 6 closure",
                    "MODEL.md §8 eq. 6b / W·D (full) or 6a / D (paper); §9 equations at K = 1",
                ),
            ];
            egui::Grid::new("residuals")
                .num_columns(2)
                .striped(true)
                .show(ui, |ui| {
                    for ((name, tip), f) in NAMES.iter().zip(sol.report.residuals) {
                        ui.label(*name).on_hover_text(*tip);
                        ui.label(RichText::new(format!("{f:+.2e}")).monospace());
                        ui.end_row();
                    }
                    ui.label("pitch moment (6b)").on_hover_text(
                        "Rigid-body pitch balance residual, N·cm (nonzero under the paper closure)",
                    );
                    ui.label(
                        RichText::new(format!("{:+.3e} N·cm", sol.report.pitch_residual_ncm))
                            .monospace(),
                    );
                    ui.end_row();
                });
        });
}
