//! `fit`: model constants fitted to a measurement CSV (`trackturn::fit`),
//! as a table or JSON; `--write-preset` saves the fitted preset.

use std::process::ExitCode;

use anyhow::{Context, Result, anyhow};
use serde_json::{Map, Value, json};

use trackturn::fit::{self, Fit};
use trackturn::inputs;
use trackturn::measured;
use trackturn::preset::{self, Preset, RawPreset};
use trackturn::units::{self, Shown, UnitSystem};

use super::case::common_case;
use super::emit;
use super::progress::{Done, Progress};
use crate::{FitArgs, SolveFormat};
use trackturn::output::json::num;

fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Null, num)
}

/// The fit as the JSON record of the command.
fn fit_json(f: &Fit) -> Value {
    let mut parameters = Map::new();
    for e in &f.parameters {
        parameters.insert(
            e.name.clone(),
            json!({"value": num(e.value), "std_error": num(e.std_error), "initial": num(e.initial)}),
        );
    }
    let mut rmsd = Map::new();
    let mut r2 = Map::new();
    let mut mre = Map::new();
    for q in &f.quantities {
        let key = q
            .output
            .csv_column()
            .unwrap_or_else(|| q.output.json_path());
        rmsd.insert(
            key.clone(),
            json!({"before": num(q.before.rmsd), "after": num(q.after.rmsd)}),
        );
        r2.insert(
            key.clone(),
            json!({"before": opt(q.before.r2), "after": opt(q.after.r2)}),
        );
        mre.insert(
            key,
            json!({"before": opt(q.before.mean_relative_error), "after": opt(q.after.mean_relative_error)}),
        );
    }
    json!({
        "converged": f.converged,
        "reason": f.reason,
        "iterations": f.iterations,
        "parameters": parameters,
        "correlation": f.correlation.iter().map(|r| r.iter().map(|&c| num(c)).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "rmsd": rmsd,
        "r2": r2,
        "mean_relative_error": mre,
        "points": f.points,
        "unidentified": f.unidentified,
        "reduced_chi2": num(f.reduced_chi2),
        "poor_fit": f.poor(),
        "starts": f.starts,
        "left_out": f.left_out.iter().filter_map(|o| o.csv_column()).collect::<Vec<_>>(),
    })
}

/// A number with four significant figures, or "-".
fn g(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4e}")
    } else {
        "-".into()
    }
}

fn og(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.4}"))
}

/// How the input at `path` is shown in `units` (file units where the path
/// is not an input).
fn input_unit(path: &str, units: UnitSystem) -> Shown {
    let unit = inputs::find(path).map_or("", |(i, _)| i.unit);
    units::of_input(unit, units)
}

/// A name with its unit in brackets, or the name alone.
fn with_unit(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} ({unit})")
    }
}

/// The fit as a table, its numbers in `units`.
fn fit_text(f: &Fit, units: UnitSystem) -> String {
    let mut s = format!(
        "fit              {} after {} evaluations, {} measured entries, misfit χ²/ν {}\n",
        f.reason,
        f.iterations,
        f.points,
        g(f.reduced_chi2)
    );
    if let Some(w) = f.poor_words() {
        s += &format!("warning          {w}\n");
    }
    s += "\n";
    s += &format!(
        "{:<36} {:>12} {:>12} {:>12}\n",
        "parameter", "initial", "fitted", "std error"
    );
    for e in &f.parameters {
        let u = input_unit(&e.name, units);
        s += &format!(
            "{:<36} {:>12} {:>12} {:>12}\n",
            with_unit(&e.name, u.symbol),
            g(u.value(e.initial)),
            g(u.value(e.value)),
            g(u.value(e.std_error))
        );
    }
    if f.parameters.len() > 1 {
        s += "\ncorrelation\n";
        for (e, row) in f.parameters.iter().zip(&f.correlation) {
            let cells: Vec<String> = row
                .iter()
                .map(|c| {
                    if c.is_finite() {
                        format!("{c:7.3}")
                    } else {
                        "      -".into()
                    }
                })
                .collect();
            s += &format!("{:<36} {}\n", e.name, cells.join(" "));
        }
    }
    s += &format!(
        "\n{:<28} {:>12} {:>12} {:>8} {:>8}\n",
        "quantity", "RMSD before", "RMSD after", "R² bef.", "R² aft."
    );
    for q in &f.quantities {
        let unit = trackturn::output::text::unit_text(q.output.quantity.unit, units);
        let u = units::of_output(q.output.quantity.unit, units);
        s += &format!(
            "{:<28} {:>12} {:>12} {:>8} {:>8}\n",
            format!("{} ({unit})", q.output.csv_column().unwrap_or_default()),
            g(u.value(q.before.rmsd)),
            g(u.value(q.after.rmsd)),
            og(q.before.r2),
            og(q.after.r2)
        );
    }
    if !f.unidentified.is_empty() {
        s += &format!(
            "\nnot identified by these data (no standard error): {}\n",
            f.unidentified.join(", ")
        );
    }
    if !f.left_out.is_empty() {
        let names: Vec<String> = f.left_out.iter().filter_map(|o| o.csv_column()).collect();
        s += &format!(
            "left out (the fit uses the main outputs only): {}\n",
            names.join(", ")
        );
    }
    s
}

/// [`fit::fit`], with its progress on stderr (a terminal only); the bar is
/// cleared when it returns.
fn fit_with_progress(
    base: &RawPreset,
    data: &measured::Measurements,
    free: &[&str],
) -> Result<Fit, fit::FitError> {
    let progress = Progress::start(Done::Fit(fit::Progress {
        evaluations: 0,
        best_ssr: f64::NAN,
        rows_solved: 0,
        rows: data.rows.len(),
    }));
    fit::fit_observed(base, data, free, &mut |p| {
        progress.update(|d| *d = Done::Fit(p))
    })
}

/// Fit the `--free` parameters of the case to `--data`; exit code 1 if the
/// optimiser did not converge (the result is still printed).
pub(crate) fn cmd_fit(args: &FitArgs) -> Result<ExitCode> {
    let base = common_case(&args.common)?;
    let text = std::fs::read_to_string(&args.data)
        .with_context(|| format!("cannot read the data file `{}`", args.data))?;
    let data = measured::parse_csv(&text).map_err(|e| anyhow!("{}: {e}", args.data))?;
    data.check_conditions(&base.to_raw())
        .map_err(|e| anyhow!("{}: {e}", args.data))?;
    let free: Vec<&str> = args.free.iter().map(|s| s.trim()).collect();
    let f = fit_with_progress(&base.to_raw(), &data, &free).map_err(|e| anyhow!("{e}"))?;
    match args.format {
        SolveFormat::Json => emit(&format!(
            "{}\n",
            serde_json::to_string_pretty(&fit_json(&f))?
        ))?,
        SolveFormat::Text => {
            let units = args
                .units
                .unwrap_or_else(|| UnitSystem::for_vehicle(base.params.vehicle.weight_n));
            emit(&fit_text(&f, units))?
        }
    }
    if let Some(out) = &args.write_preset {
        let mut raw = f.preset.clone();
        raw.description = format!(
            "{} Fitted to {} ({}).",
            raw.description,
            args.data,
            free.join(", ")
        );
        let p = Preset::try_from(raw).map_err(|e| anyhow!("{e}"))?;
        std::fs::write(out, preset::to_ron_string(&p))
            .with_context(|| format!("cannot write `{out}`"))?;
    }
    Ok(if f.converged {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
