//! `sweep`: curves over outer slip or drawbar pull, one per steering ratio,
//! or over the outer track's speed at one K, traced on up to one thread
//! per core.

use std::process::ExitCode;

use anyhow::{Result, bail};

use trackturn::output;
use trackturn::preset::{RawOperation, RawPreset};
use trackturn::{Mode, SweepSpec, SweepVariable};

use super::case::{apply_common, apply_common_but_speed, load_case, validate_operation};
use super::progress::{Done, Progress};
use super::values::Values;
use super::{emit, uncertainty};
use crate::{SweepArgs, SweepFormat};

/// [`trackturn::sweep`] with its curves on up to one thread per core (the
/// library's sweep is single-threaded: its core holds no threads). Each
/// curve is one independent tracer, so the output is the same. Threads take
/// the next curve from the end of the list (the highest K first: those are
/// the slow ones, with folds and gaps).
///
/// Each point and curve moves `progress` (a `Done::Sweep`).
fn sweep_on_threads(
    params: &trackturn::Params,
    spec: &SweepSpec,
    progress: &Progress,
) -> Vec<trackturn::SweepCurve> {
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
                        mine.extend(
                            one_curve(params, spec, i, progress)
                                .into_iter()
                                .map(|c| (i, c)),
                        );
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

/// The curve of `spec`'s `i`-th steering ratio, telling `progress` of each
/// point (the bar counts a curve's points up to the swept values, however
/// many it passes again at folds) and of its end.
fn one_curve(
    params: &trackturn::Params,
    spec: &SweepSpec,
    i: usize,
    progress: &Progress,
) -> Vec<trackturn::SweepCurve> {
    let one = SweepSpec {
        steering_ratios: vec![spec.steering_ratios[i]],
        ..spec.clone()
    };
    let values = spec.values.len();
    let mut counted = 0;
    trackturn::sweep_observed(params, &one, &mut |p| {
        let end = p.curves_done == 1;
        let now = if end { values } else { p.points.min(values) };
        let step = now.saturating_sub(counted);
        counted = now;
        progress.update(|d| {
            if let Done::Sweep {
                curves_done,
                points,
                position,
                ..
            } = d
            {
                *position += step;
                if end {
                    *curves_done += 1;
                } else {
                    *points += 1;
                }
            }
        })
    })
}

/// `trackturn sweep`: the curves over the swept values, one per steering
/// ratio, as CSV or JSON; with a range of `--speed`, one curve over the
/// speed at one K and one given value.
pub(crate) fn cmd_sweep(args: &SweepArgs) -> Result<ExitCode> {
    let preset = load_case(&args.common)?;
    let mut params = preset.params.clone();
    let mut base = RawOperation::from(&params.operation);

    let (given, values, option) = match (&args.outer_slip, &args.drawbar_pull) {
        (Some(Values(v)), None) => (SweepVariable::OuterSlip, v.clone(), "--outer-slip"),
        (None, Some(Values(v))) => (SweepVariable::DrawbarPull, v.clone(), "--drawbar-pull"),
        _ => unreachable!("clap requires exactly one of --outer-slip, --drawbar-pull"),
    };
    let steering_ratios = match &args.steering_ratio {
        Some(Values(ks)) => ks.clone(),
        None => vec![base.steering_ratio],
    };
    let speeds = args.common.speed.as_ref().map(|v| v.0.as_slice());
    let (variable, values) = match speeds {
        Some(speeds) if speeds.len() > 1 => {
            apply_common_but_speed(&mut base, &args.common);
            validate_speed_sweep(
                &params,
                &mut base,
                given,
                &values,
                &steering_ratios,
                option,
                speeds,
            )?;
            (SweepVariable::Speed, speeds.to_vec())
        }
        _ => {
            apply_common(&mut base, &args.common)?;
            validate_sweep(&params, &mut base, given, &values, &steering_ratios, option)?;
            (given, values)
        }
    };
    params.operation = validate_operation(&params, &base)?;
    // The tracer of the base K starts next to the base operating value
    // (`Tracer::new`'s anchor). A sweep has none of its own: the middle of
    // the swept values, as for the other curves. Not the first swept value
    // (validated above): the low end of a range is where curves are hardest
    // to start (a start search there settled on a rolled-over branch where
    // a solve in mid-range finds the physical one); nor the preset's own
    // value, which may lie in a gap of the curve (the bulldozer's K = 3.2 at
    // i_o = 0.2: eight cold solves in the gap spent the curve's work). A
    // speed sweep starts at its lowest speed (`base` keeps it): the turn
    // nearest the quasi-static one, while the middle of a range up to the
    // limit speed and beyond may have no steady turn at all.
    if variable != SweepVariable::Speed {
        variable.apply(&mut params.operation, values[values.len() / 2]);
    }
    let held = params.operation.mode;

    let spec = SweepSpec {
        variable,
        values,
        steering_ratios,
    };
    let progress = Progress::start(Done::Sweep {
        curves_done: 0,
        curves: spec.steering_ratios.len(),
        points: 0,
        position: 0,
        len: spec.values.len() * spec.steering_ratios.len(),
    });
    let curves = sweep_on_threads(&params, &spec, &progress);
    drop(progress);

    let mut raw = preset.to_raw();
    raw.operation = RawOperation::from(&params.operation);
    emit(&sweep_text(args, raw, &curves, variable, held)?)?;
    Ok(ExitCode::SUCCESS)
}

/// The sweep's output in the format asked, with `--uncertainty`'s σ from
/// the case `raw` at the sweep's base operation.
fn sweep_text(
    args: &SweepArgs,
    raw: RawPreset,
    curves: &[trackturn::SweepCurve],
    variable: SweepVariable,
    held: Mode,
) -> Result<String> {
    let cov = match &args.uncertainty {
        Some(path) => Some(uncertainty::load(path, &raw)?),
        None => None,
    };
    let sigmas = cov.as_ref().map(|cov| Sigmas { raw, cov, variable });
    Ok(match args.format {
        SweepFormat::Csv => sweep_csv(curves, sigmas.as_ref()),
        SweepFormat::Json => sweep_json(curves, variable, held, sigmas.as_ref())?,
    })
}

/// The operating mode of the given variable (outer slip or drawbar pull) at `x`.
fn sweep_mode(variable: SweepVariable, x: f64) -> Mode {
    match variable {
        SweepVariable::DrawbarPull => Mode::DrawbarPull(x),
        SweepVariable::OuterSlip | SweepVariable::Speed => Mode::OuterSlip(x),
    }
}

/// A speed sweep's case: exactly one K and one value of the given quantity
/// (of `option`), each speed passing the preset's rules (on `base`, which
/// keeps the K, the given value and the first speed), the speeds strictly
/// increasing.
fn validate_speed_sweep(
    params: &trackturn::Params,
    base: &mut RawOperation,
    given: SweepVariable,
    values: &[f64],
    steering_ratios: &[f64],
    option: &str,
    speeds: &[f64],
) -> Result<()> {
    let (&[k], &[x]) = (steering_ratios, values) else {
        bail!(
            "--speed with several speeds sweeps the speed: it needs one --steering-ratio \
             (got {}) and one {option} value (got {})",
            steering_ratios.len(),
            values.len()
        );
    };
    base.steering_ratio = k;
    base.mode = sweep_mode(given, x);
    for &v in speeds {
        validate_operation(
            params,
            &RawOperation {
                outer_track_speed_cm_s: v,
                ..*base
            },
        )?;
    }
    base.outer_track_speed_cm_s = speeds[0];
    increasing(speeds, "--speed")
}

/// The swept values (of `option`) are strictly increasing.
fn increasing(values: &[f64], option: &str) -> Result<()> {
    if let Some(w) = values.windows(2).find(|w| w[1] <= w[0]) {
        bail!(
            "{option}: the swept values must be strictly increasing ({} is followed by {})",
            w[0],
            w[1]
        );
    }
    Ok(())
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
    increasing(values, option)
}

/// What `--uncertainty` needs at each point: the case (its operation at
/// the sweep's base), the covariance and the swept variable.
struct Sigmas<'a> {
    raw: RawPreset,
    cov: &'a trackturn::uncertainty::Covariance,
    variable: SweepVariable,
}

impl Sigmas<'_> {
    /// The case at a point of the curve of `k` at the swept value `x`.
    fn raw_at(&self, k: f64, x: f64) -> RawPreset {
        let mut r = self.raw.clone();
        r.operation.steering_ratio = k;
        match self.variable {
            SweepVariable::Speed => r.operation.outer_track_speed_cm_s = x,
            v => r.operation.mode = sweep_mode(v, x),
        }
        r
    }
}

/// The curves as the sweep CSV: the header, then one row per point; with
/// `sigmas`, each main output's ±1σ after the row (`sigma_<column>`).
fn sweep_csv(curves: &[trackturn::SweepCurve], sigmas: Option<&Sigmas>) -> String {
    let mut s = output::csv_header();
    if let Some(sg) = sigmas {
        s += &uncertainty::sigma_header(sg.raw.operation.mode);
    }
    s.push('\n');
    for curve in curves {
        for pt in &curve.points {
            s.push_str(&output::csv_row(
                curve.steering_ratio,
                pt.given,
                &pt.solution,
            ));
            if let Some(sg) = sigmas {
                let raw = sg.raw_at(curve.steering_ratio, pt.given);
                s += &uncertainty::sigma_cells(&raw, &pt.solution, sg.cov);
            }
            s.push('\n');
        }
    }
    s
}

/// The curves as JSON: one record per curve with its points. In a speed
/// sweep `given` names the speed and `held` the given quantity's value.
fn sweep_json(
    curves: &[trackturn::SweepCurve],
    variable: SweepVariable,
    held: Mode,
    sigmas: Option<&Sigmas>,
) -> Result<String> {
    let (given_name, held_json) = match variable {
        SweepVariable::Speed => {
            let (key, x) = output::given_key(held);
            (output::OUTER_TRACK_SPEED.key, serde_json::json!({ key: x }))
        }
        _ => (
            output::given_key(sweep_mode(variable, 0.0)).0,
            serde_json::Value::Null,
        ),
    };
    let v: Vec<serde_json::Value> = curves
        .iter()
        .map(|c| {
            let mut curve = serde_json::json!({
                "steering_ratio": c.steering_ratio,
                "given": given_name,
                "points": c.points.iter()
                    .map(|p| {
                        let mut v = point_json(p, variable, held);
                        if let (Some(sg), serde_json::Value::Object(m)) = (sigmas, &mut v) {
                            let raw = sg.raw_at(c.steering_ratio, p.given);
                            m.insert("sigma".into(), uncertainty::sigma_json(&raw, &p.solution, sg.cov));
                        }
                        v
                    })
                    .collect::<Vec<_>>(),
            });
            if !held_json.is_null() {
                curve["held"] = held_json.clone();
            }
            curve
        })
        .collect();
    let mut s = serde_json::to_string_pretty(&v)?;
    s.push('\n');
    Ok(s)
}

/// One point's record, with the swept value (and in a speed sweep the
/// held given value) filled where the point did not converge.
fn point_json(p: &trackturn::SweepPoint, variable: SweepVariable, held: Mode) -> serde_json::Value {
    match variable {
        SweepVariable::Speed => {
            let mut v = output::solution_json_given(&p.solution, held, false);
            if let serde_json::Value::Object(m) = &mut v
                && m.get(output::OUTER_TRACK_SPEED.key)
                    .is_none_or(serde_json::Value::is_null)
            {
                m.insert(
                    output::OUTER_TRACK_SPEED.key.into(),
                    output::json::num(p.given),
                );
            }
            v
        }
        _ => output::solution_json_given(&p.solution, sweep_mode(variable, p.given), false),
    }
}
