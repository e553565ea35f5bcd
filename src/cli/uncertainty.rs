//! `--uncertainty FILE.json` of `solve` and `sweep`: the covariance of
//! some inputs from the record of `trackturn fit` or `trackturn soil-fit`
//! (`trackturn::uncertainty`), and each main output's ±1σ at a solved
//! point: a `sigma` object in JSON, `sigma_<column>` columns in CSV.

use anyhow::{Context, Result, anyhow};
use serde_json::{Map, Value};

use trackturn::model::Given;
use trackturn::output::json::num;
use trackturn::preset::RawPreset;
use trackturn::sensitivity::main_outputs;
use trackturn::uncertainty::{Covariance, output_sigmas};
use trackturn::{Mode, Solution};

/// The covariance of the record in `path`: a fit's (it has `parameters`)
/// or a soil fit's, carried into `case`'s soil for its track width.
pub(crate) fn load(path: &str, case: &RawPreset) -> Result<Covariance> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the uncertainty file `{path}`"))?;
    let v: Value = serde_json::from_str(&text)
        .map_err(|e| anyhow!("{path}: not the JSON of `trackturn fit` or `soil-fit` ({e})"))?;
    let cov = if v.get("parameters").is_some() {
        Covariance::from_fit_json(&v)
    } else {
        Covariance::from_soil_fit_json(&v, &case.soil, case.vehicle.track_width_cm)
    };
    let cov = cov.map_err(|e| anyhow!("{path}: {e}"))?;
    for note in &cov.notes {
        eprintln!("trackturn: {path}: {note}");
    }
    Ok(cov)
}

/// The main outputs' CSV columns for a given quantity of `mode`.
fn columns(mode: Mode) -> Vec<String> {
    let (given, _) = Given::of(mode);
    main_outputs(given)
        .iter()
        .map(|o| o.csv_column().unwrap_or_else(|| o.json_path()))
        .collect()
}

/// ±1σ of each main output at the converged point of `sol` (the case
/// `raw` at that point); `None` where it did not converge.
fn sigmas(raw: &RawPreset, sol: &Solution, cov: &Covariance) -> Option<Vec<(String, f64)>> {
    let pt = sol.converged_point()?;
    let s = output_sigmas(raw, pt, cov).ok()?;
    Some(columns(raw.operation.mode).into_iter().zip(s).collect())
}

/// The `sigma` object of a JSON record (null where the point did not
/// converge).
pub(crate) fn sigma_json(raw: &RawPreset, sol: &Solution, cov: &Covariance) -> Value {
    match sigmas(raw, sol, cov) {
        Some(s) => Value::Object(
            s.into_iter()
                .map(|(k, x)| (k, num(x)))
                .collect::<Map<_, _>>(),
        ),
        None => Value::Null,
    }
}

/// The CSV header cells `,sigma_<column>` for a sweep of `mode`'s kind.
pub(crate) fn sigma_header(mode: Mode) -> String {
    columns(mode)
        .iter()
        .map(|c| format!(",sigma_{c}"))
        .collect()
}

/// A CSV row's `sigma_` cells (empty where the point did not converge).
pub(crate) fn sigma_cells(raw: &RawPreset, sol: &Solution, cov: &Covariance) -> String {
    match sigmas(raw, sol, cov) {
        Some(s) => s
            .iter()
            .map(|(_, x)| format!(",{}", trackturn::output::csv::cell(*x)))
            .collect(),
        None => ",".repeat(columns(raw.operation.mode).len()),
    }
}

/// The ±1σ lines of the text table.
pub(crate) fn sigma_text(raw: &RawPreset, sol: &Solution, cov: &Covariance, path: &str) -> String {
    let Some(s) = sigmas(raw, sol, cov) else {
        return String::new();
    };
    let mut out = format!(
        "\nuncertainty      ±1σ from {path} ({})\n",
        cov.inputs.join(", ")
    );
    for (c, x) in s {
        out += &format!("  {c:<30} {x:.4e}\n");
    }
    out
}
