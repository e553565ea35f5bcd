//! Measured data in the app (issue 10, items 2 and 3): the imported
//! measurements ([`Data`]), the model's agreement with them computed over
//! frames ([`Comparing`], one solver run a step, within a frame
//! budget), where a row sits on the plots, number formats, and the inputs a
//! fit may free. The *Data and fit* window that shows it and runs the fit
//! is [`super::data_window`].
//!
//! The measurements are not inputs: they are not undone, not saved with the
//! session, and *File → Clear measurements* removes them. Applying a fit
//! puts its estimates into the inputs, one undo step like any other change.

use super::fields::{self, Field};
use crate::machine;
use crate::measured::{Comparing, Comparison, GivenKind, Measured, Measurements, Row};
use crate::output::{self, Output, Unit};
use crate::params::Params;
use std::sync::Arc;
use web_time::Instant;

/// How long a frame may spend on the comparison's solves, ms (a row is one
/// solve, 0.3–2 ms; 30 rows take a few frames).
pub const COMPARE_BUDGET_MS: f64 = 6.0;

/// Imported measurements and the model's agreement with them.
pub struct Data {
    /// The file's name.
    pub name: String,
    pub measurements: Arc<Measurements>,
    /// The comparison for these parameters, once computed.
    comparison: Option<(Params, Comparison)>,
    /// The comparison being computed, curve by curve.
    comparing: Option<Comparing<Arc<Measurements>>>,
}

impl Data {
    pub fn new(name: String, measurements: Measurements) -> Data {
        Data {
            name,
            measurements: Arc::new(measurements),
            comparison: None,
            comparing: None,
        }
    }

    /// The comparison with the model of `params`, if computed for them.
    pub fn comparison_for(&self, params: &Params) -> Option<&Comparison> {
        self.comparison
            .as_ref()
            .filter(|(p, _)| p == params)
            .map(|(_, c)| c)
    }

    /// Compute the comparison for `params` if it is not computed yet, one
    /// solver run at a time until `budget_ms` is spent (at least one). Returns whether
    /// work is left for another frame.
    pub fn work(&mut self, params: &Params, budget_ms: f64) -> bool {
        if self.comparison_for(params).is_some() {
            self.comparing = None;
            return false;
        }
        if self.comparing.as_ref().is_none_or(|c| &c.params != params) {
            let data = Arc::clone(&self.measurements);
            self.comparing = Some(Comparing::new(params.clone(), data));
        }
        let Some(job) = self.comparing.as_mut() else {
            return false;
        };
        let start = Instant::now();
        let mut out_of_time = || start.elapsed().as_secs_f64() * 1e3 > budget_ms;
        let Some(comparison) = machine::run_within(job, |_| {}, &mut out_of_time) else {
            return true;
        };
        self.comparing = None;
        self.comparison = Some((params.clone(), comparison));
        false
    }
}

/// Where a row sits on the curve plots (against outer slip): its outer
/// slip, given or measured; `None` if neither (a drawbar-pull row without a
/// measured slip is not drawn).
pub fn row_slip(data: &Measurements, row: &Row) -> Option<f64> {
    match data.given {
        GivenKind::OuterSlip => Some(row.given),
        GivenKind::DrawbarPull => {
            let slip = Output::of(&output::OUTER_SLIP);
            let i = data.quantities.iter().position(|o| *o == slip)?;
            row.values.get(i).copied().flatten().map(|m| m.value)
        }
    }
}

/// A row's value of `out`, measured (or given: the drawbar pull of a file
/// that gives it), in the output's unit.
pub fn row_value(data: &Measurements, row: &Row, out: &Output) -> Option<Measured> {
    if data.given == GivenKind::DrawbarPull && *out == Output::of(&output::DRAWBAR_PULL) {
        return Some(Measured {
            value: row.given,
            sigma: None,
        });
    }
    let i = data.quantities.iter().position(|o| o == out)?;
    row.values.get(i).copied().flatten()
}

/// A number with its unit, four significant digits: "1.234 cm", "0.01234".
pub fn fmt_value(x: f64, unit: &str) -> String {
    let s = fmt_sig(x);
    if unit.is_empty() {
        s
    } else {
        format!("{s} {unit}")
    }
}

/// Four significant digits (plain notation between 10⁻³ and 10⁵).
pub fn fmt_sig(x: f64) -> String {
    if !x.is_finite() {
        return "–".to_string();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        return format!("{x:.3e}");
    }
    let digits = if a == 0.0 {
        3
    } else {
        (3 - a.log10().floor() as i32).clamp(0, 6) as usize
    };
    format!("{x:.digits$}")
}

/// An output's unit as written ("" for a pure number).
pub fn unit_of(out: &Output) -> &'static str {
    match out.quantity.unit {
        Unit::One => "",
        u => u.symbol(),
    }
}

/// The numeric inputs a fit may free: the field table's soil and vehicle
/// rows, without those that only draw (no output depends on them).
pub fn free_candidates() -> (Vec<&'static Field>, Vec<&'static Field>) {
    let useful = |f: &&'static Field| !f.meaning.contains("drawing only");
    let soil = [
        fields::SOIL_SINKAGE,
        fields::SOIL_SHEAR,
        fields::SOIL_SLIP_SINKAGE,
        fields::SOIL_BULLDOZING,
    ]
    .into_iter()
    .flatten()
    .filter(useful)
    .collect();
    let vehicle = fields::VEHICLE.iter().filter(useful).collect();
    (soil, vehicle)
}

/// The field of a dotted preset path.
pub fn field_of(path: &str) -> Option<&'static Field> {
    fields::all_tables()
        .into_iter()
        .flatten()
        .find(|f| f.path == path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measured;

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(fmt_sig(1.23456), "1.235");
        assert_eq!(fmt_sig(0.0123456), "0.01235");
        assert_eq!(fmt_sig(123.456), "123.5");
        assert_eq!(fmt_value(0.5, "cm"), "0.5000 cm");
        assert_eq!(fmt_sig(f64::INFINITY), "–");
    }

    /// Rows given by drawbar pull sit at their measured outer slip on the
    /// plots (their T4 the given one); without a measured slip they are not
    /// drawn.
    #[test]
    fn drawbar_pull_rows_sit_at_their_measured_slip() {
        let text = "steering_ratio,given,drawbar_pull_n,outer_slip,turning_radius_cm,sigma_turning_radius_cm\n1.6,100,100,0.25,60,0.5\n1.6,120,120,,61,0.5\n";
        let m = measured::parse_csv(text).unwrap();
        assert_eq!(m.given, GivenKind::DrawbarPull);
        assert_eq!(row_slip(&m, &m.rows[0]), Some(0.25));
        assert_eq!(row_slip(&m, &m.rows[1]), None);
        let t4 = Output::of(&output::DRAWBAR_PULL);
        let r = Output::of(&output::TURNING_RADIUS);
        assert_eq!(row_value(&m, &m.rows[0], &t4).map(|v| v.value), Some(100.0));
        let radius = row_value(&m, &m.rows[1], &r).unwrap();
        assert_eq!((radius.value, radius.sigma), (61.0, Some(0.5)));
        let sink = Output::track(&output::SINKAGE_FRONT, output::Side::Outer);
        assert!(row_value(&m, &m.rows[0], &sink).is_none());
    }

    #[test]
    fn the_comparison_over_frames_equals_measured_compare() {
        let text = include_str!("../../tests/data/bulldozer_measurements.csv");
        let m = measured::parse_csv(text).unwrap();
        let p = crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params;
        let mut d = Data::new("x".into(), m.clone());
        while d.work(&p, 0.0) {}
        let direct = measured::compare(&p, &m);
        let got = d.comparison_for(&p).unwrap();
        assert_eq!(got.agreement, direct.agreement);
        assert_eq!(got.failed_lines, direct.failed_lines);
    }
}
