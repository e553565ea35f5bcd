//! `sweep`: curves over outer slip or drawbar pull, one per steering ratio,
//! traced on up to one thread per core.

use std::process::ExitCode;

use anyhow::{Result, bail};

use trackturn::output;
use trackturn::preset::RawOperation;
use trackturn::{Mode, SweepSpec, SweepVariable};

use super::case::{apply_common, load_case, validate_operation};
use super::emit;
use super::values::Values;
use crate::{SweepArgs, SweepFormat};

/// [`trackturn::sweep`] with its curves on up to one thread per core (the
/// library's sweep is single-threaded: its core holds no threads). Each
/// curve is one independent tracer, so the output is the same. Threads take
/// the next curve from the end of the list (the highest K first: those are
/// the slow ones, with folds and gaps).
fn sweep_on_threads(params: &trackturn::Params, spec: &SweepSpec) -> Vec<trackturn::SweepCurve> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let n = spec.steering_ratios.len();
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let taken = AtomicUsize::new(0);
    let mut curves: Vec<(usize, trackturn::SweepCurve)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..cores.min(n))
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = vec![];
                    loop {
                        let t = taken.fetch_add(1, Ordering::Relaxed);
                        if t >= n {
                            return mine;
                        }
                        let i = n - 1 - t;
                        let one = SweepSpec {
                            steering_ratios: vec![spec.steering_ratios[i]],
                            ..spec.clone()
                        };
                        mine.extend(trackturn::sweep(params, &one).into_iter().map(|c| (i, c)));
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    curves.sort_by_key(|(i, _)| *i);
    curves.into_iter().map(|(_, c)| c).collect()
}

/// `trackturn sweep`: the curves over the swept values, one per steering
/// ratio, as CSV or JSON.
pub(crate) fn cmd_sweep(args: &SweepArgs) -> Result<ExitCode> {
    let preset = load_case(&args.common)?;
    let mut params = preset.params.clone();
    let mut base = RawOperation::from(&params.operation);
    apply_common(&mut base, &args.common)?;

    let (variable, values, option) = match (&args.outer_slip, &args.drawbar_pull) {
        (Some(Values(v)), None) => (SweepVariable::OuterSlip, v.clone(), "--outer-slip"),
        (None, Some(Values(v))) => (SweepVariable::DrawbarPull, v.clone(), "--drawbar-pull"),
        _ => unreachable!("clap requires exactly one of --outer-slip, --drawbar-pull"),
    };
    let mode = |x: f64| sweep_mode(variable, x);
    let steering_ratios = match &args.steering_ratio {
        Some(Values(ks)) => ks.clone(),
        None => vec![base.steering_ratio],
    };
    validate_sweep(
        &params,
        &mut base,
        variable,
        &values,
        &steering_ratios,
        option,
    )?;
    params.operation = validate_operation(&params, &base)?;
    // The tracer of the base K starts next to the base operating value
    // (`Tracer::new`'s anchor). A sweep has none of its own: the middle of
    // the swept values, as for the other curves. Not the first swept value
    // (validated above): the low end of a range is where curves are hardest
    // to start (a start search there settled on a rolled-over branch where
    // a solve in mid-range finds the physical one); nor the preset's own
    // value, which may lie in a gap of the curve (the bulldozer's K = 3.2 at
    // i_o = 0.2: eight cold solves in the gap spent the curve's work).
    params.operation.mode = mode(values[values.len() / 2]);

    let spec = SweepSpec {
        variable,
        values,
        steering_ratios,
    };
    let curves = sweep_on_threads(&params, &spec);

    let text = match args.format {
        SweepFormat::Csv => sweep_csv(&curves),
        SweepFormat::Json => sweep_json(&curves, variable)?,
    };
    emit(&text)?;
    Ok(ExitCode::SUCCESS)
}

/// The operating mode of the swept variable at `x`.
fn sweep_mode(variable: SweepVariable, x: f64) -> Mode {
    match variable {
        SweepVariable::OuterSlip => Mode::OuterSlip(x),
        SweepVariable::DrawbarPull => Mode::DrawbarPull(x),
    }
}

/// Every K and every swept value passes the preset's rules (checked on
/// `base` at the first swept value, then at the first K, which `base`
/// keeps), and the swept values (of `option`) are strictly increasing.
fn validate_sweep(
    params: &trackturn::Params,
    base: &mut RawOperation,
    variable: SweepVariable,
    values: &[f64],
    steering_ratios: &[f64],
    option: &str,
) -> Result<()> {
    let mode = |x: f64| sweep_mode(variable, x);
    base.mode = mode(values[0]);
    for &k in steering_ratios {
        validate_operation(
            params,
            &RawOperation {
                steering_ratio: k,
                ..*base
            },
        )?;
    }
    base.steering_ratio = steering_ratios[0];
    for &x in values {
        validate_operation(
            params,
            &RawOperation {
                mode: mode(x),
                ..*base
            },
        )?;
    }
    if let Some(w) = values.windows(2).find(|w| w[1] <= w[0]) {
        bail!(
            "{option}: the swept values must be strictly increasing ({} is followed by {})",
            w[0],
            w[1]
        );
    }
    Ok(())
}

/// The curves as the sweep CSV: the header, then one row per point.
fn sweep_csv(curves: &[trackturn::SweepCurve]) -> String {
    let mut s = output::csv_header();
    s.push('\n');
    for curve in curves {
        for pt in &curve.points {
            s.push_str(&output::csv_row(
                curve.steering_ratio,
                pt.given,
                &pt.solution,
            ));
            s.push('\n');
        }
    }
    s
}

/// The curves as JSON: one record per curve with its points.
fn sweep_json(curves: &[trackturn::SweepCurve], variable: SweepVariable) -> Result<String> {
    let mode = |x: f64| sweep_mode(variable, x);
    let given_name = output::given_key(mode(0.0)).0;
    let v: Vec<serde_json::Value> = curves
        .iter()
        .map(|c| {
            serde_json::json!({
                "steering_ratio": c.steering_ratio,
                "given": given_name,
                "points": c.points.iter()
                    .map(|p| output::solution_json_given(&p.solution, mode(p.given), false))
                    .collect::<Vec<_>>(),
            })
        })
        .collect();
    let mut s = serde_json::to_string_pretty(&v)?;
    s.push('\n');
    Ok(s)
}
