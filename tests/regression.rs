//! Regression against results saved before the solver work of issue 8
//! (`tests/regression/`, written by the release CLI of commit 99c0c69):
//!
//! - `operating_points.jsonl`: `trackturn solve --format json` of every
//!   built-in preset with ten sets of options (own K, K 1.3…5, drawbar
//!   pull, paper closure, traction angle, n = 400);
//! - `figure_set_n100.csv`, `figure_set_n400.csv`: `trackturn sweep
//!   --steering-ratio 1.6,2.2,3.2 --outer-slip 0.02:0.9:0.02` of the model
//!   bulldozer at n = 100 and n = 400.
//!
//! - `operating_points_speed.jsonl`: the same forty solves at a speed
//!   typical of each vehicle (`--speed` in the args: 3.2 cm/s for the
//!   model bulldozer, the paper's; 150, 250 and 300 cm/s for the dozer,
//!   the tractor and the M113), written by the release CLI when speed
//!   entered the model (issue 21, MODEL.md §8a). The files above are the
//!   quasi-static model, checked at `V_to = 0` (C5). The shift from them:
//!   the model bulldozer's R by −2.5e-4 relative at most, its T4 by
//!   −1.2e-3, its pole by +0.015 cm (the paper's 3.2 cm/s is quasi-static,
//!   as §8a says); the real vehicles' R by −0.06 % … −5.8 %, their T4 by
//!   up to +25 % and their pole forward by 0.2–84 cm (the tractor's K 1.6
//!   i_o 0.3 and K 2.2 i_o 0.5 move to the wide turn, R × 4.7 and × 6.5;
//!   the M113's paper-closure point is no longer sane).
//!
//! Every saved point that converged and passed the sanity check (no
//! warnings) must be reproduced to 1e-6 relative (with a floor per
//! quantity for values near zero), and a sweep must reach every such value
//! again: faster code may close gaps, never open new ones.
//!
//! One departure is allowed, and counted (at most four a figure set): a
//! saved sweep point that is not a root of today's equations (its scaled
//! residual, rebuilt from the saved unknowns, above 1e-8) may be replaced
//! by a root within 1e-3 of it. Until the node solve was made exact near
//! singular points (the unloading curve at `z → s_e`, where `dp/dz → ∞`),
//! it stopped after a step of 1e-9 cm there, with an error in `p` that
//! could reach 1e-6 and depended on the first guess. Five saved points,
//! all at kinks of the curves where two roots lie close together (K 2.2
//! i_o 0.48 and 0.74, K 3.2 i_o 0.66 and 0.88 at n = 100; K 3.2 i_o 0.64 at
//! n = 400), have residuals of 1e-7…2.4e-6 under the exact node solve;
//! today's points there differ by less than 1e-3 of each
//! quantity's scale (the turning radius at K 3.2 i_o 0.88 by 1.4e-5).

use serde_json::Value;
use trackturn::preset::load_builtin;
use trackturn::{Closure, Mode, OperatingPoint, Params, SweepSpec, SweepVariable};

const REL: f64 = 1e-6;

/// Quantities compared, with the floor of the relative tolerance (so a
/// value near zero is compared to 1e-6 of a typical magnitude).
fn quantities(pt: &OperatingPoint) -> [(&'static str, f64, f64); 14] {
    [
        ("outer_slip", pt.outer_slip, 0.01),
        ("inner_slip", pt.inner_slip, 0.01),
        ("drawbar_pull_n", pt.drawbar_pull_n, 1.0),
        ("turning_radius_cm", pt.turning_radius_cm, 1.0),
        ("pole_x_cm", pt.pole_x_cm, 0.1),
        ("turning_moment_ncm", pt.turning_moment_ncm, 1.0),
        ("pitch_deg", pt.pitch_rad.to_degrees(), 0.1),
        ("roll_deg", pt.roll_rad.to_degrees(), 0.1),
        ("outer_sinkage_front_cm", pt.outer.sinkage_front_cm, 0.1),
        ("outer_sinkage_rear_cm", pt.outer.sinkage_rear_cm, 0.1),
        ("inner_sinkage_front_cm", pt.inner.sinkage_front_cm, 0.1),
        ("inner_sinkage_rear_cm", pt.inner.sinkage_rear_cm, 0.1),
        ("outer_normal_force_n", pt.outer.normal_force_n, 1.0),
        ("inner_thrust_n", pt.inner.thrust_n, 1.0),
    ]
}

/// Compare `pt` with the saved record `get(name)` to relative tolerance
/// `rel` (with each quantity's floor); the mismatches as text.
fn compare(pt: &OperatingPoint, get: impl Fn(&str) -> Option<f64>, rel: f64) -> Vec<String> {
    quantities(pt)
        .iter()
        .filter_map(|&(name, now, floor)| {
            let then = get(name)?;
            let tol = rel * then.abs().max(floor);
            ((now - then).abs() > tol).then(|| format!("{name}: {now} now, {then} saved"))
        })
        .collect()
}

/// A saved point whose residual max-norm under today's model exceeds this
/// (100 times the solver's tolerance) was not a root of the equations.
const NOT_A_ROOT: f64 = 1e-8;

/// How near a departed point must still be (relative, per quantity).
const NEAR: f64 = 1e-3;

/// The scaled residual max-norm of a saved sweep point under today's
/// model: its six unknowns rebuilt from the saved columns.
fn saved_residual(p: &Params, k: f64, io: f64, get: impl Fn(&str) -> Option<f64>) -> f64 {
    let mut p = p.clone();
    p.operation.steering_ratio = k;
    p.operation.mode = Mode::OuterSlip(io);
    let model = trackturn::model::Model::new(&p);
    let c2l = p.soil.slip_sinkage_long.c2;
    let v = |name: &str| get(name).expect(name);
    let u = trackturn::solver::Vector::from_column_slice(&[
        v("inner_sinkage_front_cm"),
        v("inner_sinkage_rear_cm"),
        v("roll_deg").to_radians(),
        v("drawbar_pull_n") / p.vehicle.weight_n,
        trackturn::model::w_from_slip(v("inner_slip"), c2l),
        v("pole_x_cm"),
    ]);
    let mut ws = model.workspace();
    trackturn::solver::linearise(&model, &u, io, &mut ws).map_or(f64::INFINITY, |l| l.f.amax())
}

/// The CLI options of a saved solve applied to the preset's parameters.
fn with_options(mut p: Params, args: &str) -> Params {
    let words: Vec<&str> = args.split_whitespace().collect();
    // A file written before speed entered the model holds the quasi-static
    // model (MODEL.md C5: V_to = 0); `--speed` in its args says otherwise.
    p.operation.outer_track_speed_cm_s = 0.0;
    for pair in words.chunks(2) {
        let value = pair[1];
        let num = || value.parse::<f64>().expect("a number");
        match pair[0] {
            "--steering-ratio" => p.operation.steering_ratio = num(),
            "--outer-slip" => p.operation.mode = Mode::OuterSlip(num()),
            "--drawbar-pull" => p.operation.mode = Mode::DrawbarPull(num()),
            "--traction-angle-deg" => p.operation.traction_angle_rad = num().to_radians(),
            "--sections" => p.operation.sections = num() as usize,
            "--speed" => p.operation.outer_track_speed_cm_s = num(),
            "--closure" => {
                p.operation.closure = if value == "paper" {
                    Closure::Paper
                } else {
                    Closure::Full
                }
            }
            other => panic!("unknown option {other}"),
        }
    }
    p
}

#[test]
fn saved_operating_points_are_reproduced() {
    check_operating_points(include_str!("regression/operating_points.jsonl"));
}

/// The same forty cases at each preset's own speed (`--speed` in the
/// args), saved when speed entered the model (issue 21).
#[test]
fn saved_operating_points_at_speed_are_reproduced() {
    check_operating_points(include_str!("regression/operating_points_speed.jsonl"));
}

fn check_operating_points(text: &str) {
    let mut checked = 0;
    let mut failures = vec![];
    for line in text.lines() {
        let rec: Value = serde_json::from_str(line).expect("a JSON line");
        let preset = rec["preset"].as_str().unwrap();
        let args = rec["args"].as_str().unwrap();
        let saved = &rec["result"];
        let sane = saved["converged"] == Value::Bool(true)
            && saved["warnings"].as_array().is_some_and(|w| w.is_empty());
        if !sane {
            continue;
        }
        let p = with_options(load_builtin(preset).unwrap().params, args);
        let sol = trackturn::solve(&p);
        let Some(pt) = sol.point.as_ref().filter(|pt| pt.warnings.is_empty()) else {
            failures.push(format!(
                "{preset} {args}: saved sane, now {}",
                sol.report.termination
            ));
            continue;
        };
        let get = |name: &str| {
            let (side, key) = match name.split_once('_') {
                Some((s @ ("outer" | "inner"), rest)) if rest != "slip" => (Some(s), rest),
                _ => (None, name),
            };
            match side {
                Some(s) => saved[s][key].as_f64(),
                None => saved[key].as_f64(),
            }
        };
        for m in compare(pt, get, REL) {
            failures.push(format!("{preset} {args}: {m}"));
        }
        checked += 1;
    }
    assert!(checked >= 35, "only {checked} saved points checked");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// One saved sweep point: K, the given value, and (column, value) pairs.
type SavedPoint = (f64, f64, Vec<(String, f64)>);

/// The saved sweep CSV: its sane points.
fn saved_sweep(text: &str) -> Vec<SavedPoint> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (ck, cg, cc, cw) = (
        col("steering_ratio"),
        col("given"),
        col("converged"),
        col("warnings"),
    );
    lines
        .filter_map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            if cells[cc] != "true" || !cells[cw].is_empty() {
                return None;
            }
            let values = header
                .iter()
                .zip(&cells)
                .filter_map(|(h, c)| Some((h.to_string(), c.parse::<f64>().ok()?)))
                .collect();
            Some((
                cells[ck].parse().unwrap(),
                cells[cg].parse().unwrap(),
                values,
            ))
        })
        .collect()
}

fn check_figure_set(text: &str, sections: usize) {
    let mut p = load_builtin("model_bulldozer").unwrap().params;
    p.operation.sections = sections;
    // Saved before speed entered the model: the quasi-static model (C5).
    p.operation.outer_track_speed_cm_s = 0.0;
    let saved = saved_sweep(text);
    let spec = SweepSpec {
        variable: SweepVariable::OuterSlip,
        values: (1..=45).map(|k| k as f64 * 0.02).collect(),
        steering_ratios: vec![1.6, 2.2, 3.2],
    };
    let curves = trackturn::sweep(&p, &spec);
    let mut failures = vec![];
    let mut departures = vec![];
    for (k, io, values) in &saved {
        let get = |name: &str| values.iter().find(|(h, _)| h == name).map(|(_, v)| *v);
        let curve = curves.iter().find(|c| c.steering_ratio == *k).unwrap();
        // Where a curve folds, a value is passed more than once: the saved
        // point must match one of the sane points now at that value.
        let sane: Vec<&OperatingPoint> = curve
            .points
            .iter()
            .filter(|sp| (sp.given - io).abs() < 1e-9)
            .filter_map(|sp| sp.solution.converged_point())
            .filter(|pt| pt.warnings.is_empty())
            .collect();
        let candidates: Vec<Vec<String>> = sane.iter().map(|pt| compare(pt, get, REL)).collect();
        if candidates.is_empty() {
            failures.push(format!("K {k} i_o {io}: saved sane, now no sane point"));
        } else if !candidates.iter().any(|m| m.is_empty()) {
            let near = sane.iter().any(|pt| compare(pt, get, NEAR).is_empty());
            let residual = saved_residual(&p, *k, *io, get);
            if near && residual > NOT_A_ROOT {
                departures.push(format!("K {k} i_o {io}: saved residual {residual:.1e}"));
            } else {
                failures.push(format!(
                    "K {k} i_o {io} (saved residual {residual:.1e}): {}",
                    candidates[0].join("; ")
                ));
            }
        }
    }
    assert!(saved.len() > 100, "only {} saved points", saved.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    eprintln!("departures: {departures:?}");
    assert!(departures.len() <= 4, "{departures:?}");
}

#[test]
fn saved_figure_set_n100_is_reproduced() {
    check_figure_set(include_str!("regression/figure_set_n100.csv"), 100);
}

#[test]
fn saved_figure_set_n400_is_reproduced() {
    check_figure_set(include_str!("regression/figure_set_n400.csv"), 400);
}

/// Issue 8, item 2: a sweep reports failure only where a cold solve of the
/// same value finds no sane point either. Grids of step 0.05 and 0.04 (the
/// first gave "line search step too small" after 0 iterations at K = 2.2
/// and 3.2, i_o = 0.5, while a cold solve converges there).
#[test]
fn sweep_failures_are_not_reachable_by_a_cold_solve() {
    let base = load_builtin("model_bulldozer").unwrap().params;
    for (start, step, count) in [(0.05, 0.05, 17), (0.03, 0.04, 22)] {
        let spec = SweepSpec {
            variable: SweepVariable::OuterSlip,
            values: (0..count).map(|k| start + step * k as f64).collect(),
            steering_ratios: vec![1.6, 2.2, 3.2],
        };
        for curve in trackturn::sweep(&base, &spec) {
            let k = curve.steering_ratio;
            let reached: Vec<f64> = curve
                .points
                .iter()
                .filter(|sp| sp.solution.converged())
                .map(|sp| sp.given)
                .collect();
            for sp in curve.points.iter().filter(|sp| !sp.solution.converged()) {
                if reached.iter().any(|g| (g - sp.given).abs() < 1e-12) {
                    continue; // passed again after a fold and reached there
                }
                let mut p = base.clone();
                p.operation.steering_ratio = k;
                p.operation.mode = Mode::OuterSlip(sp.given);
                let cold = trackturn::solve(&p);
                let sane = cold
                    .converged_point()
                    .is_some_and(|pt| pt.warnings.is_empty());
                assert!(
                    !sane,
                    "K {k} i_o {}: the sweep says {}, a cold solve finds a sane point",
                    sp.given, sp.solution.report.termination
                );
            }
        }
    }
}

/// Issue 8, item 2: a sweep reports failure only where a warm solve from a
/// converged sane neighbour of the same curve (the grid value next to it),
/// with the cold path as its fall-back, finds no sane point either. Grids
/// of step 0.01 to 0.05 with different start values, K = 1.6, 2.2, 3.2 for
/// the bulldozer and every built-in preset at its own K. Before the
/// neighbour retries, six values failed so (e.g. the bulldozer at K = 2.2,
/// i_o = 0.04 and 0.14 on the 0.01 grid; the M113 at i_o = 0.03, the low
/// end of the 0.04 grid, which only the K homotopy reaches).
#[test]
fn sweep_failures_are_not_reachable_from_a_converged_neighbour() {
    let bulldozer = load_builtin("model_bulldozer").unwrap().params;
    let mut cases: Vec<(String, Params, f64)> = [1.6, 2.2, 3.2]
        .iter()
        .map(|&k| ("model_bulldozer".to_string(), bulldozer.clone(), k))
        .collect();
    for b in trackturn::preset::builtin() {
        let p = b.load().unwrap().params;
        let k = p.operation.steering_ratio;
        cases.push((b.id.to_string(), p, k));
    }
    let grids = [
        (0.02, 0.01, 89),
        (0.02, 0.02, 45),
        (0.03, 0.03, 29),
        (0.03, 0.04, 22),
        (0.05, 0.05, 17),
    ];
    let no_trace = trackturn::SolveOptions {
        continuation: false,
        ..Default::default()
    };
    let mut false_gaps = vec![];
    for (id, p, k) in &cases {
        for &(start, step, count) in &grids {
            let grid: Vec<f64> = (0..count)
                .map(|i| ((start + step * i as f64) * 1e6).round() / 1e6)
                .collect();
            let mut tracer =
                trackturn::continuation::Tracer::new(p, *k, SweepVariable::OuterSlip, &grid);
            let mut points = vec![];
            while let Some(sp) = tracer.next_point() {
                points.push(sp);
            }
            let sane_at = |g: f64| {
                points
                    .iter()
                    .filter(|sp| (sp.given - g).abs() < 1e-12)
                    .filter_map(|sp| sp.solution.converged_point())
                    .find(|pt| pt.warnings.is_empty())
            };
            for (i, &g) in grid.iter().enumerate() {
                if sane_at(g).is_some() {
                    continue;
                }
                let neighbours = [i.checked_sub(1), Some(i + 1)]
                    .into_iter()
                    .flatten()
                    .filter_map(|j| grid.get(j).and_then(|&h| sane_at(h)));
                for nb in neighbours {
                    let mut q = p.clone();
                    q.operation.steering_ratio = *k;
                    q.operation.mode = Mode::OuterSlip(g);
                    let warm = trackturn::solve_warm(&q, nb, &no_trace);
                    if warm
                        .converged_point()
                        .is_some_and(|pt| pt.warnings.is_empty())
                    {
                        false_gaps.push(format!(
                            "{id} K {k}, grid step {step}: i_o {g} failed, a warm solve from i_o {} reaches it",
                            nb.outer_slip
                        ));
                    }
                }
            }
        }
    }
    assert!(false_gaps.is_empty(), "{}", false_gaps.join("\n"));
}

/// A sweep point reports the work its curve spent since the previous
/// point, so a curve's points add up to all the curve's work but for what
/// `Tracer::unreported` says (the last search's tries after the last sane
/// point it found), and a smooth stretch shows a few evaluations a point.
#[test]
fn sweep_points_add_up_to_the_curve_work() {
    let base = load_builtin("model_bulldozer").unwrap().params;
    for k in [1.6, 2.2, 3.2] {
        let grid: Vec<f64> = (1..=45).map(|i| i as f64 * 0.02).collect();
        let mut tracer =
            trackturn::continuation::Tracer::new(&base, k, SweepVariable::OuterSlip, &grid);
        let mut points = vec![];
        while let Some(p) = tracer.next_point() {
            points.push(p);
        }
        let sum: u64 = points.iter().map(|p| p.solution.report.evaluations).sum();
        let (unreported, _) = tracer.unreported();
        assert_eq!(sum + unreported, tracer.workspace().evaluations, "K {k}");
        let mut per_point: Vec<u64> = points
            .iter()
            .map(|p| p.solution.report.evaluations)
            .collect();
        per_point.sort_unstable();
        let median = per_point[per_point.len() / 2];
        assert!((2..=12).contains(&median), "K {k}: median {median}");
    }
}

/// The 80 survey curves (the four built-in presets at K = 1.3, 1.6, 2.2,
/// 3.2, 5 on grids of step 0.02, 0.04, 0.05 and 0.01), each traced and
/// handed to `each` with its preset id, parameters, K, grid index and grid.
fn survey_curves(mut each: impl FnMut(&str, &Params, f64, usize, &[f64], trackturn::SweepCurve)) {
    let grid = |a: f64, b: f64, s: f64| -> Vec<f64> {
        let n = ((b - a) / s + 1e-9).floor() as usize;
        (0..=n)
            .map(|k| ((a + s * k as f64) * 1e6).round() / 1e6)
            .collect()
    };
    let grids = [
        grid(0.02, 0.9, 0.02),
        grid(0.03, 0.87, 0.04),
        grid(0.05, 0.85, 0.05),
        grid(0.02, 0.9, 0.01),
    ];
    // At rest (the surveys' baselines are), or with
    // `TRACKTURN_SURVEY_AT=preset` at each preset's own speed.
    let own_speed = std::env::var("TRACKTURN_SURVEY_AT").is_ok_and(|v| v == "preset");
    for b in trackturn::preset::builtin() {
        let mut p = b.load().unwrap().params;
        if !own_speed {
            p.operation.outer_track_speed_cm_s = 0.0;
        }
        for k in [1.3, 1.6, 2.2, 3.2, 5.0] {
            for (gi, g) in grids.iter().enumerate() {
                let spec = SweepSpec {
                    variable: SweepVariable::OuterSlip,
                    values: g.clone(),
                    steering_ratios: vec![k],
                };
                let curve = trackturn::sweep(&p, &spec).remove(0);
                each(b.id, &p, k, gi, g, curve);
            }
        }
    }
}

/// Issue 8, item 2, surveyed on 80 curves (the four built-in presets at
/// K = 1.3, 1.6, 2.2, 3.2, 5 on grids of step 0.02, 0.04, 0.05 and 0.01):
/// for every value of a curve without a sane point, a cold `solve` of it.
/// Prints each value where the cold solve finds a sane point (a false gap)
/// and the totals; fails if there are more than `TRACKTURN_FALSE_GAPS`
/// (default 8, the count of 2026-12-15, 11:45: the M113 at K = 1.6 at
/// 0.70–0.85 on the 0.05 grid, at K = 3.2 at 0.08, 0.10 on the 0.02 grid
/// and 0.40 on the 0.05 grid; the crawler at K = 3.2, 0.15 on the 0.05
/// grid, which the single solve's fall-back reaches within its budget since
/// its span roots are found from the evaluation before. It was 12 at
/// 2a0d061, with the M113's K = 1.6 at 0.66–0.70 on the 0.01 grid, mended
/// since from the sane point above with the curve's slope). Slow (a cold solve of a value without a solution runs to its
/// work budget): `cargo test --release --test regression -- --ignored
/// --nocapture false_gap_survey`.
#[test]
#[ignore]
fn false_gap_survey() {
    let (mut without, mut false_gaps) = (0, 0);
    survey_curves(|id, p, k, gi, g, curve| {
        for &v in g {
            let at_v = |q: &&trackturn::SweepPoint| (q.given - v).abs() < 1e-12;
            let mut points = curve.points.iter().filter(at_v);
            if points.any(|q| trackturn::continuation::is_sane(&q.solution)) {
                continue;
            }
            without += 1;
            let mut q = p.clone();
            q.operation.steering_ratio = k;
            q.operation.mode = Mode::OuterSlip(v);
            let cold = trackturn::solve(&q);
            if trackturn::continuation::is_sane(&cold) {
                false_gaps += 1;
                let r = cold
                    .point
                    .as_ref()
                    .map_or(f64::NAN, |pt| pt.turning_radius_cm);
                println!("false gap: {id} K {k} grid {gi} i_o {v}: R {r:.3} cm");
            }
        }
    });
    println!("values without a sane point: {without}; a cold solve finds one at {false_gaps}");
    let allowed: usize = std::env::var("TRACKTURN_FALSE_GAPS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(8);
    assert!(false_gaps <= allowed, "{false_gaps} false gaps");
}

/// The span roots found by Newton from those of the evaluation before
/// (`SolveOptions::warm_spans`, the default) give the points that
/// bracketing every root gives, for fewer marches of the spans; a point
/// converged on such roots stands on the bracketed ones (its residual
/// re-evaluated so is within the tolerance). The crawler's K = 2.2 near
/// i_o = 0.6 is where some Newton runs converge on warm roots that this
/// check rejects (a span with two roots), so the runs go on.
#[test]
fn warm_span_roots_give_the_bracketed_points_for_less_work() {
    use trackturn::model::Model;
    use trackturn::solver::{self, SolveOptions};
    let cases = [
        (
            "model_bulldozer",
            1.6,
            vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8],
        ),
        ("model_bulldozer", 3.2, vec![0.3, 0.5, 0.7]),
        (
            "crawler_dozer_sandy_loam",
            2.2,
            (56..=64).map(|k| k as f64 / 100.0).collect(),
        ),
    ];
    let bracketed = SolveOptions {
        warm_spans: false,
        ..SolveOptions::default()
    };
    let (mut work_warm, mut work_bracketed, mut converged) = (0, 0, 0);
    for (preset, k, values) in cases {
        let mut p = load_builtin(preset).unwrap().params;
        p.operation.steering_ratio = k;
        for io in values {
            p.operation.mode = Mode::OuterSlip(io);
            let model = Model::new(&p);
            let (mut ws_w, mut ws_b) = (model.workspace(), model.workspace());
            let w = solver::solve_cold(&model, io, &mut ws_w, &SolveOptions::default());
            let b = solver::solve_cold(&model, io, &mut ws_b, &bracketed);
            work_warm += ws_w.work_nodes;
            work_bracketed += ws_b.work_nodes;
            let case = format!("{preset} K {k} i_o {io}");
            assert_eq!(w.converged(), b.converged(), "{case}");
            if !w.converged() {
                continue;
            }
            converged += 1;
            let (f, _) = solver::residuals(&model, &w.u, io, &mut model.workspace()).unwrap();
            assert!(
                f.amax() <= 1e-10,
                "{case}: bracketed residual {:e}",
                f.amax()
            );
            let du = (w.u - b.u).amax() / b.u.amax();
            assert!(du < 1e-7, "{case}: unknowns differ by {du:e}");
        }
    }
    assert!(converged >= 12, "{converged} converged");
    let ratio = work_warm as f64 / work_bracketed as f64;
    println!("node solves, warm / bracketed span roots: {ratio:.3}");
    assert!(ratio < 0.9, "{ratio}");
}

/// Issue 8, item 2: the M113 at K = 1.6 has a branch at i_o 0.66–0.90
/// that its 0.01 grid reaches by a restart at 0.71 only; the values below
/// it were tried again from 0.71 with the curve's slope there, but with the
/// restarts' line-search floor (1e-3 of the step) Newton stopped at the
/// steep stretch below 0.704 (the sinkages fall 0.13–0.2 cm per 0.01 of
/// slip). A cold `trackturn solve` finds them; the sweep must too, at the
/// same points.
#[test]
fn a_branch_reached_by_a_restart_is_mended_below_it() {
    // At rest, where the branch is (at the preset's 300 cm/s the values
    // 0.66–0.70 have no sane point, for a cold solve either).
    let mut p = load_builtin("m113_dry_sand").unwrap().params;
    p.operation.outer_track_speed_cm_s = 0.0;
    let grid: Vec<f64> = (2..=90).map(|k| k as f64 / 100.0).collect();
    let mut tracer = trackturn::continuation::Tracer::new(&p, 1.6, SweepVariable::OuterSlip, &grid);
    let mut points = vec![];
    while let Some(sp) = tracer.next_point() {
        points.push(sp);
    }
    for io in [0.66, 0.67, 0.68, 0.69, 0.70] {
        let swept = points
            .iter()
            .filter(|sp| (sp.given - io).abs() < 1e-12)
            .filter_map(|sp| sp.solution.converged_point())
            .find(|pt| pt.warnings.is_empty());
        let mut q = p.clone();
        q.operation.steering_ratio = 1.6;
        q.operation.mode = Mode::OuterSlip(io);
        let cold = trackturn::solve(&q);
        let cold = cold.converged_point().filter(|pt| pt.warnings.is_empty());
        let (Some(s), Some(c)) = (swept, cold) else {
            panic!(
                "i_o {io}: swept {}, cold {}",
                swept.is_some(),
                cold.is_some()
            );
        };
        let rel = (s.turning_radius_cm - c.turning_radius_cm).abs() / c.turning_radius_cm;
        assert!(
            rel < 1e-6,
            "i_o {io}: R {} swept, {} cold",
            s.turning_radius_cm,
            c.turning_radius_cm
        );
    }
}

/// The 80-curve survey's every point, written as CSV to the file named by
/// `TRACKTURN_SURVEY_OUT` (the four built-in presets at K = 1.3, 1.6, 2.2,
/// 3.2, 5 on the four grids of [`false_gap_survey`]): curve, traced index,
/// path, given value, termination, sanity, evaluations and work, the
/// sweep CSV's outputs. A refactor of the solving machinery compares two
/// such files (every common value, every sane value kept, the work):
/// `TRACKTURN_SURVEY_OUT=/tmp/s.csv cargo test --release --test regression
/// -- --ignored --nocapture survey_dump`.
#[test]
#[ignore]
fn survey_dump() {
    use std::fmt::Write as _;
    let Ok(out) = std::env::var("TRACKTURN_SURVEY_OUT") else {
        println!("TRACKTURN_SURVEY_OUT not set: nothing written");
        return;
    };
    let mut text = format!(
        "preset,k,grid,index,path,given,termination,sane,evaluations,work_nodes,{}\n",
        trackturn::output::csv::csv_header()
    );
    survey_curves(|id, _, k, gi, _, curve| {
        for (i, q) in curve.points.iter().enumerate() {
            let r = &q.solution.report;
            let _ = writeln!(
                text,
                "{},{k},{gi},{i},{},{:e},{:?},{},{},{},{}",
                id,
                q.path,
                q.given,
                format!("{:?}", r.termination)
                    .split(['(', ' ', '{'])
                    .next()
                    .unwrap_or(""),
                trackturn::continuation::is_sane(&q.solution),
                r.evaluations,
                r.work_nodes,
                trackturn::output::csv::csv_row(k, q.given, &q.solution)
            );
        }
    });
    std::fs::write(&out, text).unwrap();
    println!("written {out}");
}

/// The cold solves of the paper closure (MODEL.md 6a), written as CSV to
/// the file named by `TRACKTURN_PAPER_OUT`: the four built-in presets at
/// K = 1.3…5 and i_o = 0.05…0.9, each `solve`'s termination, work and
/// outputs. Its cold solve's third stage (the full closure's cold solve
/// as a start) is reached here, where no preset goes: a change to the
/// solving machinery compares two such files.
#[test]
#[ignore]
fn paper_closure_dump() {
    use std::fmt::Write as _;
    let Ok(out) = std::env::var("TRACKTURN_PAPER_OUT") else {
        println!("TRACKTURN_PAPER_OUT not set: nothing written");
        return;
    };
    let mut text = format!(
        "preset,termination,evaluations,work_nodes,{}\n",
        trackturn::output::csv::csv_header()
    );
    for b in trackturn::preset::builtin() {
        let mut p = b.load().unwrap().params;
        p.operation.closure = Closure::Paper;
        for k in [1.3, 1.6, 2.2, 3.2, 5.0] {
            for j in 1..=18 {
                let io = j as f64 * 0.05;
                p.operation.steering_ratio = k;
                p.operation.mode = Mode::OuterSlip(io);
                let s = trackturn::solve(&p);
                let r = &s.report;
                let _ = writeln!(
                    text,
                    "{},\"{}\",{},{},{}",
                    b.id,
                    r.termination,
                    r.evaluations,
                    r.work_nodes,
                    trackturn::output::csv::csv_row(k, io, &s)
                );
            }
        }
    }
    std::fs::write(&out, text).unwrap();
    println!("written {out}");
}
