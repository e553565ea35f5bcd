//! Flat, machine-readable records of solutions: JSON objects and CSV rows,
//! with the unit in every name (`_n`, `_cm`, `_ncm`, `_deg`, …).
//!
//! Two rules hold for every record:
//!
//! - a point that did not converge carries no numbers: its numeric outputs
//!   are JSON `null` / empty CSV cells, and only the solver's account
//!   (`converged`, `reason`, `iterations`, `residual_norm`), the inputs
//!   (`closure`, `steering_ratio`, `traction_angle_deg`) and, where known, the
//!   given quantity are filled;
//! - a non-finite number is never printed as a number: it becomes `null` /
//!   an empty cell (the turning radius of straight running, K = 1, is
//!   infinite and so is `null`).
//!
//! Angles are converted from the model's radians to degrees here, and only
//! here.

use crate::params::Mode;
use crate::solution::{OperatingPoint, Profile, Solution, TrackResult};
use serde_json::{Map, Value, json};

/// A finite number as JSON, anything else as `null`.
fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// A finite number if the point converged, else `null`.
fn opt_num(x: Option<f64>) -> Value {
    x.map_or(Value::Null, num)
}

fn num_array(xs: &[f64]) -> Value {
    Value::Array(xs.iter().copied().map(num).collect())
}

/// The scalar fields of one track, in output order (without `slip`, which
/// is emitted first in JSON and as the top-level `outer_slip`/`inner_slip`
/// in CSV).
const TRACK_SCALARS: &[&str] = &[
    "sinkage_front_cm",
    "sinkage_rear_cm",
    "normal_force_n",
    "thrust_n",
    "compaction_resistance_n",
    "lateral_force_n",
    "eccentricity",
];

fn track_scalars(t: &TrackResult) -> [f64; 7] {
    [
        t.sinkage_front_cm,
        t.sinkage_rear_cm,
        t.normal_force_n,
        t.thrust_n,
        t.compaction_resistance_n,
        t.lateral_force_n,
        t.eccentricity,
    ]
}

/// The profile arrays of one track, in output order.
const PROFILE_COLUMNS: &[&str] = &[
    "x_cm",
    "sinkage_cm",
    "pressure_n_per_cm2",
    "slip_sinkage_cm",
    "shear_displacement_cm",
    "shear_x_n_per_cm2",
    "shear_y_n_per_cm2",
];

fn profile_arrays(p: &Profile) -> [&[f64]; 7] {
    [
        &p.x_cm,
        &p.sinkage_cm,
        &p.pressure_n_per_cm2,
        &p.slip_sinkage_cm,
        &p.shear_displacement_cm,
        &p.shear_x_n_per_cm2,
        &p.shear_y_n_per_cm2,
    ]
}

fn track_json(t: Option<&TrackResult>, profiles: bool) -> Value {
    let mut m = Map::new();
    m.insert("slip".into(), opt_num(t.map(|t| t.slip)));
    let scalars = t.map(track_scalars);
    for (i, name) in TRACK_SCALARS.iter().enumerate() {
        m.insert((*name).into(), opt_num(scalars.map(|s| s[i])));
    }
    m.insert(
        "span_deflection_cm".into(),
        t.map_or(Value::Null, |t| num_array(&t.span_deflection_cm)),
    );
    if profiles {
        let arrays = t.and_then(|t| t.profile.as_ref()).map(profile_arrays);
        for (i, name) in PROFILE_COLUMNS.iter().enumerate() {
            m.insert(
                (*name).into(),
                arrays.map_or(Value::Null, |a| num_array(a[i])),
            );
        }
    }
    Value::Object(m)
}

/// One solution as a flat JSON object (see the module docs for the keys and
/// the null rules). With `profiles`, each track also carries its per-node
/// arrays (`x_cm`, `sinkage_cm`, …; `null` when the solve did not fill them).
///
/// A [`Solution`] does not record the given quantity, so for a point that
/// did not converge both `outer_slip` and `drawbar_pull_n` are `null`; use
/// [`solution_json_given`] to keep the given one.
pub fn solution_json(sol: &Solution, profiles: bool) -> Value {
    let converged = sol.converged();
    let pt: Option<&OperatingPoint> = sol.converged_point();
    let r = &sol.report;
    let when = |x: f64| if converged { num(x) } else { Value::Null };

    let mut m = Map::new();
    m.insert("converged".into(), Value::Bool(converged));
    m.insert("reason".into(), Value::String(r.termination.to_string()));
    m.insert("iterations".into(), json!(r.iterations));
    m.insert("evaluations".into(), json!(r.evaluations));
    m.insert("residual_norm".into(), num(r.residual_norm));
    m.insert("pitch_residual_ncm".into(), when(r.pitch_residual_ncm));
    m.insert("closure".into(), Value::String(sol.closure.name().into()));
    m.insert("steering_ratio".into(), num(sol.steering_ratio));
    m.insert(
        "traction_angle_deg".into(),
        num(sol.traction_angle_rad.to_degrees()),
    );
    m.insert("outer_slip".into(), opt_num(pt.map(|p| p.outer_slip)));
    m.insert("inner_slip".into(), opt_num(pt.map(|p| p.inner_slip)));
    m.insert(
        "drawbar_pull_n".into(),
        opt_num(pt.map(|p| p.drawbar_pull_n)),
    );
    m.insert(
        "turning_radius_cm".into(),
        opt_num(pt.map(|p| p.turning_radius_cm)),
    );
    m.insert("pole_x_cm".into(), opt_num(pt.map(|p| p.pole_x_cm)));
    m.insert(
        "turning_moment_ncm".into(),
        opt_num(pt.map(|p| p.turning_moment_ncm)),
    );
    m.insert(
        "pitch_deg".into(),
        opt_num(pt.map(|p| p.pitch_rad.to_degrees())),
    );
    m.insert(
        "roll_deg".into(),
        opt_num(pt.map(|p| p.roll_rad.to_degrees())),
    );
    m.insert(
        "yaw_rate_per_cm".into(),
        opt_num(pt.map(|p| p.yaw_rate_per_cm)),
    );
    m.insert(
        "warnings".into(),
        Value::Array(
            pt.map(|p| p.warnings.iter().cloned().map(Value::String).collect())
                .unwrap_or_default(),
        ),
    );
    m.insert(
        "residuals".into(),
        if converged {
            num_array(&r.residuals)
        } else {
            Value::Null
        },
    );
    m.insert("outer".into(), track_json(pt.map(|p| &p.outer), profiles));
    m.insert("inner".into(), track_json(pt.map(|p| &p.inner), profiles));
    Value::Object(m)
}

/// [`solution_json`], with the given quantity (`outer_slip` or
/// `drawbar_pull_n`) set from `given` even when the point did not converge.
pub fn solution_json_given(sol: &Solution, given: Mode, profiles: bool) -> Value {
    let mut v = solution_json(sol, profiles);
    let (key, x) = given_key(given);
    if let Value::Object(m) = &mut v
        && m.get(key).is_none_or(Value::is_null)
    {
        m.insert(key.into(), num(x));
    }
    v
}

/// The output key of the given quantity and its value.
pub fn given_key(given: Mode) -> (&'static str, f64) {
    match given {
        Mode::OuterSlip(i) => ("outer_slip", i),
        Mode::DrawbarPull(t) => ("drawbar_pull_n", t),
    }
}

/// Columns of [`csv_row`], in order. `steering_ratio` is the curve's K and
/// `given` the value of the swept (given) quantity.
pub const CSV_COLUMNS: &[&str] = &[
    "steering_ratio",
    "given",
    "converged",
    "reason",
    "iterations",
    "evaluations",
    "residual_norm",
    "pitch_residual_ncm",
    "closure",
    "traction_angle_deg",
    "outer_slip",
    "inner_slip",
    "drawbar_pull_n",
    "turning_radius_cm",
    "pole_x_cm",
    "turning_moment_ncm",
    "pitch_deg",
    "roll_deg",
    "yaw_rate_per_cm",
    "outer_sinkage_front_cm",
    "outer_sinkage_rear_cm",
    "outer_normal_force_n",
    "outer_thrust_n",
    "outer_compaction_resistance_n",
    "outer_lateral_force_n",
    "outer_eccentricity",
    "inner_sinkage_front_cm",
    "inner_sinkage_rear_cm",
    "inner_normal_force_n",
    "inner_thrust_n",
    "inner_compaction_resistance_n",
    "inner_lateral_force_n",
    "inner_eccentricity",
    "warnings",
];

/// The CSV header line (no trailing newline).
pub fn csv_header() -> String {
    CSV_COLUMNS.join(",")
}

/// A finite number as a CSV cell (shortest round-trip form, with an
/// exponent for very small or large magnitudes), else empty.
fn cell(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() {
        String::new()
    } else if a != 0.0 && !(1e-4..1e15).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn opt_cell(x: Option<f64>) -> String {
    x.map_or_else(String::new, cell)
}

/// Quote a text cell if it contains a comma, quote or line break (RFC 4180).
fn text_cell(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One CSV row (no trailing newline) matching [`CSV_COLUMNS`]. The numbers
/// of a point that did not converge are empty cells; `given` is always
/// filled. Warnings are joined with `"; "`.
pub fn csv_row(curve_k: f64, given: f64, sol: &Solution) -> String {
    let converged = sol.converged();
    let pt = sol.converged_point();
    let r = &sol.report;
    let mut cells: Vec<String> = Vec::with_capacity(CSV_COLUMNS.len());
    cells.push(cell(curve_k));
    cells.push(cell(given));
    cells.push(converged.to_string());
    cells.push(text_cell(&r.termination.to_string()));
    cells.push(r.iterations.to_string());
    cells.push(r.evaluations.to_string());
    cells.push(cell(r.residual_norm));
    cells.push(opt_cell(converged.then_some(r.pitch_residual_ncm)));
    cells.push(sol.closure.name().to_string());
    cells.push(cell(sol.traction_angle_rad.to_degrees()));
    let point_scalars: [fn(&OperatingPoint) -> f64; 9] = [
        |p| p.outer_slip,
        |p| p.inner_slip,
        |p| p.drawbar_pull_n,
        |p| p.turning_radius_cm,
        |p| p.pole_x_cm,
        |p| p.turning_moment_ncm,
        |p| p.pitch_rad.to_degrees(),
        |p| p.roll_rad.to_degrees(),
        |p| p.yaw_rate_per_cm,
    ];
    for f in point_scalars {
        cells.push(opt_cell(pt.map(f)));
    }
    for track in [pt.map(|p| &p.outer), pt.map(|p| &p.inner)] {
        let s = track.map(track_scalars);
        for i in 0..TRACK_SCALARS.len() {
            cells.push(opt_cell(s.map(|s| s[i])));
        }
    }
    cells.push(text_cell(
        &pt.map(|p| p.warnings.join("; ")).unwrap_or_default(),
    ));
    debug_assert_eq!(cells.len(), CSV_COLUMNS.len());
    cells.join(",")
}

/// Per-node profiles of both tracks as CSV, header included, one row per
/// node (`outer` first, then `inner`, each front to rear). Only the header
/// when the solve did not converge or was run without profiles.
pub fn profile_csv(sol: &Solution) -> String {
    let mut out = String::from("track,");
    out.push_str(&PROFILE_COLUMNS.join(","));
    out.push('\n');
    let Some(pt) = sol.converged_point() else {
        return out;
    };
    for (name, track) in [("outer", &pt.outer), ("inner", &pt.inner)] {
        let Some(p) = &track.profile else { continue };
        let arrays = profile_arrays(p);
        let rows = arrays.iter().map(|a| a.len()).min().unwrap_or(0);
        for row in 0..rows {
            out.push_str(name);
            for a in arrays {
                out.push(',');
                out.push_str(&cell(a[row]));
            }
            out.push('\n');
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Closure;
    use crate::solution::{SolveReport, Termination};

    fn track(slip: f64, n: usize) -> TrackResult {
        let x: Vec<f64> = (0..n)
            .map(|k| 16.5 - 33.0 * k as f64 / (n - 1) as f64)
            .collect();
        TrackResult {
            slip,
            sinkage_front_cm: 1.2,
            sinkage_rear_cm: 1.5,
            normal_force_n: 290.0,
            thrust_n: 60.0,
            compaction_resistance_n: 10.0,
            lateral_force_n: -3.0,
            eccentricity: 0.02,
            span_deflection_cm: vec![0.1, 0.2, 0.2, 0.1],
            profile: Some(Profile {
                sinkage_cm: vec![1.3; n],
                pressure_n_per_cm2: vec![0.9; n],
                slip_sinkage_cm: vec![0.1; n],
                shear_displacement_cm: vec![2.0; n],
                shear_x_n_per_cm2: vec![0.3; n],
                shear_y_n_per_cm2: vec![-0.1; n],
                x_cm: x,
            }),
        }
    }

    fn converged(radius: f64) -> Solution {
        Solution {
            closure: Closure::Full,
            steering_ratio: 1.6,
            traction_angle_rad: 0.0,
            report: SolveReport {
                termination: Termination::Converged,
                iterations: 7,
                residual_norm: 1e-11,
                residuals: [1e-12; 6],
                pitch_residual_ncm: 0.0,
                evaluations: 9,
                work_nodes: 1800,
            },
            point: Some(OperatingPoint {
                outer_slip: 0.2,
                inner_slip: -0.05,
                drawbar_pull_n: 120.0,
                turning_radius_cm: radius,
                pole_x_cm: -0.4,
                turning_moment_ncm: 900.0,
                pitch_rad: 0.01,
                roll_rad: -0.005,
                yaw_rate_per_cm: 0.013,
                outer: track(0.2, 5),
                inner: track(-0.05, 5),
                warnings: vec!["pole, outside".into()],
            }),
        }
    }

    fn failed() -> Solution {
        Solution {
            closure: Closure::Paper,
            steering_ratio: 3.2,
            traction_angle_rad: 0.0,
            report: SolveReport {
                termination: Termination::OutsideDomain("R <= C/2, inner track, skids".into()),
                iterations: 3,
                residual_norm: f64::NAN,
                residuals: [0.5; 6],
                pitch_residual_ncm: 12.0,
                evaluations: 4,
                work_nodes: 800,
            },
            point: None,
        }
    }

    const TOP_KEYS: &[&str] = &[
        "converged",
        "reason",
        "iterations",
        "evaluations",
        "residual_norm",
        "pitch_residual_ncm",
        "closure",
        "steering_ratio",
        "traction_angle_deg",
        "outer_slip",
        "inner_slip",
        "drawbar_pull_n",
        "turning_radius_cm",
        "pole_x_cm",
        "turning_moment_ncm",
        "pitch_deg",
        "roll_deg",
        "yaw_rate_per_cm",
        "warnings",
        "residuals",
        "outer",
        "inner",
    ];
    const TRACK_KEYS: &[&str] = &[
        "slip",
        "sinkage_front_cm",
        "sinkage_rear_cm",
        "normal_force_n",
        "thrust_n",
        "compaction_resistance_n",
        "lateral_force_n",
        "eccentricity",
        "span_deflection_cm",
    ];

    fn assert_keys(v: &Value, profiles: bool) {
        for k in TOP_KEYS {
            assert!(v.get(k).is_some(), "missing key {k}");
        }
        for side in ["outer", "inner"] {
            let t = &v[side];
            for k in TRACK_KEYS {
                assert!(t.get(k).is_some(), "missing key {side}.{k}");
            }
            for k in PROFILE_COLUMNS {
                assert_eq!(t.get(k).is_some(), profiles, "{side}.{k}");
            }
        }
    }

    #[test]
    fn converged_json_has_all_keys_and_numbers() {
        let v = solution_json(&converged(49.0), true);
        assert_keys(&v, true);
        assert_eq!(v["converged"], true);
        assert_eq!(v["reason"], "converged");
        assert_eq!(v["closure"], "full");
        assert_eq!(v["iterations"], 7);
        assert_eq!(v["turning_radius_cm"], 49.0);
        assert!((v["pitch_deg"].as_f64().unwrap() - 0.01f64.to_degrees()).abs() < 1e-12);
        assert_eq!(v["residuals"].as_array().unwrap().len(), 6);
        assert_eq!(v["warnings"][0], "pole, outside");
        assert_eq!(v["outer"]["slip"], 0.2);
        assert_eq!(
            v["inner"]["span_deflection_cm"].as_array().unwrap().len(),
            4
        );
        let n = v["outer"]["x_cm"].as_array().unwrap().len();
        for k in PROFILE_COLUMNS {
            assert_eq!(v["inner"][k].as_array().unwrap().len(), n, "{k}");
        }
        let v = solution_json(&converged(49.0), false);
        assert_keys(&v, false);
    }

    #[test]
    fn infinite_radius_is_null() {
        let v = solution_json(&converged(f64::INFINITY), false);
        assert_eq!(v["converged"], true);
        assert!(v["turning_radius_cm"].is_null());
        assert_eq!(v["pole_x_cm"], -0.4);
    }

    #[test]
    fn failed_json_has_nulls_not_numbers() {
        let sol = failed();
        let v = solution_json(&sol, true);
        assert_keys(&v, true);
        assert_eq!(v["converged"], false);
        assert_eq!(v["reason"], sol.report.termination.to_string());
        assert_eq!(v["iterations"], 3);
        assert!(v["residual_norm"].is_null(), "NaN must be null");
        assert_eq!(v["closure"], "paper");
        assert_eq!(v["steering_ratio"], 3.2);
        for k in TOP_KEYS {
            if matches!(
                *k,
                "converged"
                    | "reason"
                    | "iterations"
                    | "evaluations"
                    | "closure"
                    | "steering_ratio"
                    | "traction_angle_deg"
                    | "warnings"
                    | "outer"
                    | "inner"
            ) {
                continue;
            }
            assert!(v[k].is_null(), "{k} should be null, is {}", v[k]);
        }
        for side in ["outer", "inner"] {
            for (k, x) in v[side].as_object().unwrap() {
                assert!(x.is_null(), "{side}.{k} should be null");
            }
        }
        assert_eq!(v["warnings"], json!([]));
    }

    #[test]
    fn given_quantity_survives_a_failed_point() {
        let v = solution_json_given(&failed(), Mode::DrawbarPull(98.1), false);
        assert_eq!(v["drawbar_pull_n"], 98.1);
        assert!(v["outer_slip"].is_null());
        let v = solution_json_given(&failed(), Mode::OuterSlip(0.3), false);
        assert_eq!(v["outer_slip"], 0.3);
        // A converged point keeps its own value.
        let v = solution_json_given(&converged(49.0), Mode::OuterSlip(0.3), false);
        assert_eq!(v["outer_slip"], 0.2);
    }

    /// Split a CSV line, honouring double quotes.
    fn split_csv(line: &str) -> Vec<String> {
        let mut cells = vec![String::new()];
        let mut quoted = false;
        let mut chars = line.chars().peekable();
        while let Some(c) = chars.next() {
            match c {
                '"' if quoted && chars.peek() == Some(&'"') => {
                    chars.next();
                    cells.last_mut().unwrap().push('"');
                }
                '"' => quoted = !quoted,
                ',' if !quoted => cells.push(String::new()),
                c => cells.last_mut().unwrap().push(c),
            }
        }
        cells
    }

    #[test]
    fn csv_rows_match_the_header() {
        let header = csv_header();
        assert_eq!(split_csv(&header).len(), CSV_COLUMNS.len());
        assert!(header.starts_with("steering_ratio,given,"));

        let row = split_csv(&csv_row(1.6, 0.2, &converged(49.0)));
        assert_eq!(row.len(), CSV_COLUMNS.len());
        let col = |name: &str| CSV_COLUMNS.iter().position(|c| *c == name).unwrap();
        assert_eq!(row[col("converged")], "true");
        assert_eq!(row[col("turning_radius_cm")], "49");
        assert_eq!(row[col("outer_thrust_n")], "60");
        assert_eq!(row[col("warnings")], "pole, outside");
        assert_eq!(row[col("residual_norm")], "1e-11");
        assert_eq!(cell(0.0), "0");
        assert_eq!(cell(-1234.5), "-1234.5");

        let sol = failed();
        let line = csv_row(3.2, 0.3, &sol);
        let row = split_csv(&line);
        assert_eq!(row.len(), CSV_COLUMNS.len(), "{line}");
        assert_eq!(row[col("steering_ratio")], "3.2");
        assert_eq!(row[col("given")], "0.3");
        assert_eq!(row[col("converged")], "false");
        assert_eq!(row[col("reason")], sol.report.termination.to_string());
        assert_eq!(row[col("iterations")], "3");
        assert_eq!(row[col("closure")], "paper");
        for name in [
            "residual_norm",
            "outer_slip",
            "drawbar_pull_n",
            "inner_eccentricity",
        ] {
            assert_eq!(row[col(name)], "", "{name}");
        }
        // Every scalar of the JSON record has a CSV column.
        let v = solution_json(&converged(49.0), false);
        for (k, x) in v.as_object().unwrap() {
            if x.is_number() || x.is_boolean() || x.is_string() {
                assert!(CSV_COLUMNS.contains(&k.as_str()), "{k} missing from CSV");
            }
        }
    }

    #[test]
    fn profile_csv_has_one_row_per_node() {
        let csv = profile_csv(&converged(49.0));
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "track,x_cm,sinkage_cm,pressure_n_per_cm2,slip_sinkage_cm,\
             shear_displacement_cm,shear_x_n_per_cm2,shear_y_n_per_cm2"
        );
        assert_eq!(lines.len(), 1 + 2 * 5);
        assert!(lines[1].starts_with("outer,16.5,"));
        assert!(lines[10].starts_with("inner,-16.5,"));
        assert!(lines.iter().all(|l| l.split(',').count() == 8));
        assert_eq!(profile_csv(&failed()).lines().count(), 1);
    }
}
