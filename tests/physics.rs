//! The paper's findings (MODEL.md §11, F1–F6) on the model bulldozer, the
//! closed forms at system level, and the solver's numerical properties,
//! all through the public API.
//!
//! The figure set (K = 1.6, 2.2, 3.2 × i_o = 0.02…0.90, n = 100, full
//! closure) is swept once and shared. Findings are checked on the points
//! that converged and passed the physical-sanity check; the shape of each
//! curve is printed (`cargo test -- --nocapture`) for the record.

use std::sync::OnceLock;
use trackturn::preset::load_builtin;
use trackturn::{Closure, Mode, OperatingPoint, Params, SweepCurve, SweepSpec, SweepVariable};

fn bulldozer() -> Params {
    load_builtin("model_bulldozer")
        .expect("built-in preset")
        .params
}

fn slips() -> Vec<f64> {
    (1..=45)
        .map(|k| (k as f64 * 0.02 * 1e6).round() / 1e6)
        .collect()
}

const KS: [f64; 3] = [1.6, 2.2, 3.2];

fn figure_set() -> &'static Vec<SweepCurve> {
    static SET: OnceLock<Vec<SweepCurve>> = OnceLock::new();
    SET.get_or_init(|| {
        let spec = SweepSpec { variable: SweepVariable::OuterSlip, values: slips(), steering_ratios: KS.to_vec() };
        let curves = trackturn::sweep(&bulldozer(), &spec);
        for c in &curves {
            println!("K = {}", c.steering_ratio);
            for p in &c.points {
                match &p.solution.point {
                    Some(pt) => println!(
                        "  i_o {:.2}  T4 {:7.2} N  i_i {:7.4}  R {:7.2} cm  M {:8.2} N·cm  S_o {:.3}/{:.3}  S_i {:.3}/{:.3}{}",
                        p.given,
                        pt.drawbar_pull_n,
                        pt.inner_slip,
                        pt.turning_radius_cm,
                        pt.turning_moment_ncm,
                        pt.outer.sinkage_front_cm,
                        pt.outer.sinkage_rear_cm,
                        pt.inner.sinkage_front_cm,
                        pt.inner.sinkage_rear_cm,
                        if pt.warnings.is_empty() { String::new() } else { format!("  [{}]", pt.warnings.join("; ")) }
                    ),
                    None => println!("  i_o {:.2}  failed: {}", p.given, p.solution.report.termination),
                }
            }
        }
        curves
    })
}

/// Sane converged points of curve K, sorted by i_o (the first one at each i_o).
fn sane(k: f64) -> Vec<(f64, OperatingPoint)> {
    let c = figure_set().iter().find(|c| c.steering_ratio == k).unwrap();
    let mut v: Vec<(f64, OperatingPoint)> = vec![];
    for p in &c.points {
        if let Some(pt) = &p.solution.point
            && pt.warnings.is_empty()
            && !v.iter().any(|(g, _)| *g == p.given)
        {
            v.push((p.given, pt.clone()));
        }
    }
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

fn at(k: f64, io: f64) -> Option<OperatingPoint> {
    sane(k)
        .into_iter()
        .find(|(g, _)| (*g - io).abs() < 1e-9)
        .map(|(_, p)| p)
}

#[test]
fn every_point_of_the_figure_set_is_emitted_and_converged_ones_are_tight() {
    for c in figure_set() {
        // Every grid value appears at least once (a failure is a point too).
        for g in slips() {
            assert!(
                c.points.iter().any(|p| (p.given - g).abs() < 1e-9),
                "K={} misses i_o={g}",
                c.steering_ratio
            );
        }
        for p in &c.points {
            let r = &p.solution.report;
            if p.solution.converged() {
                assert!(
                    r.residual_norm <= 1e-8,
                    "K={} i_o={} residual {}",
                    c.steering_ratio,
                    p.given,
                    r.residual_norm
                );
                let pt = p.solution.point.as_ref().unwrap();
                assert!((pt.outer_slip - p.given).abs() < 1e-12);
            } else {
                assert!(
                    p.solution.point.is_none(),
                    "a failed point carries no numbers"
                );
            }
        }
        // Most of each curve is solved on the physical branch.
        let n_sane = sane(c.steering_ratio).len();
        assert!(
            n_sane >= 25,
            "K={}: only {n_sane} sane points",
            c.steering_ratio
        );
    }
}

#[test]
fn f1_inner_track_sinks_less_at_k16() {
    let pts = sane(1.6);
    assert!(pts.len() >= 40);
    for (io, pt) in &pts {
        let outer = pt.outer.sinkage_front_cm + pt.outer.sinkage_rear_cm;
        let inner = pt.inner.sinkage_front_cm + pt.inner.sinkage_rear_cm;
        assert!(inner < outer, "i_o={io}: inner {inner} ≥ outer {outer}");
    }
    // Reported, not asserted, for the larger steering ratios (MODEL.md F1 note).
    for k in [2.2, 3.2] {
        let pts = sane(k);
        let holds = pts
            .iter()
            .filter(|(_, p)| {
                p.inner.sinkage_front_cm + p.inner.sinkage_rear_cm
                    < p.outer.sinkage_front_cm + p.outer.sinkage_rear_cm
            })
            .count();
        println!("F1 at K={k}: holds at {holds} of {} sane points", pts.len());
    }
}

#[test]
fn f2_drawbar_pull_rises_toward_a_maximum_and_falls_with_k() {
    for k in KS {
        let pts = sane(k);
        let upper: Vec<_> = pts.iter().filter(|(io, _)| *io >= 0.1).collect();
        for w in upper.windows(2) {
            assert!(
                w[1].1.drawbar_pull_n > w[0].1.drawbar_pull_n,
                "K={k}: T4 falls from i_o={} to {}",
                w[0].0,
                w[1].0
            );
        }
        // Toward a maximum: the slope over the top of the range is a fraction
        // of the slope at moderate slip.
        let slope = |a: f64, b: f64| {
            let (pa, pb) = (at(k, a).unwrap(), at(k, b).unwrap());
            (pb.drawbar_pull_n - pa.drawbar_pull_n) / (b - a)
        };
        let (s_mid, s_top) = (slope(0.6, 0.7), slope(0.8, 0.9));
        assert!(
            s_top < 0.6 * s_mid,
            "K={k}: slope {s_top} at the top vs {s_mid} mid"
        );
    }
    let mut compared = 0;
    for io in slips() {
        if let (Some(a), Some(b), Some(c)) = (at(1.6, io), at(2.2, io), at(3.2, io)) {
            assert!(
                a.drawbar_pull_n > b.drawbar_pull_n && b.drawbar_pull_n > c.drawbar_pull_n,
                "i_o={io}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 15, "only {compared} common points");
}

#[test]
fn f3_inner_slip_rises_almost_linearly() {
    for k in KS {
        let pts: Vec<_> = sane(k).into_iter().filter(|(io, _)| *io >= 0.1).collect();
        for w in pts.windows(2) {
            assert!(
                w[1].1.inner_slip > w[0].1.inner_slip,
                "K={k}: i_i falls at i_o={}",
                w[1].0
            );
        }
        let n = pts.len() as f64;
        let (mx, my) = (
            pts.iter().map(|p| p.0).sum::<f64>() / n,
            pts.iter().map(|p| p.1.inner_slip).sum::<f64>() / n,
        );
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1.inner_slip - my)).sum();
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let syy: f64 = pts.iter().map(|p| (p.1.inner_slip - my).powi(2)).sum();
        let r2 = sxy * sxy / (sxx * syy);
        println!("F3 K={k}: slope di_i/di_o = {:.3}, R² = {r2:.4}", sxy / sxx);
        assert!(r2 > 0.97, "K={k}: R² = {r2}");
    }
}

#[test]
fn f4_radius_larger_for_smaller_steering_ratio() {
    let mut compared = 0;
    for io in slips() {
        if let (Some(a), Some(b), Some(c)) = (at(1.6, io), at(2.2, io), at(3.2, io)) {
            assert!(
                a.turning_radius_cm > b.turning_radius_cm
                    && b.turning_radius_cm > c.turning_radius_cm,
                "i_o={io}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 15);
    // The shape of R(i_o), reported (MODEL.md F4: report, do not tune).
    for k in KS {
        let pts = sane(k);
        let (imin, pmin) = pts
            .iter()
            .min_by(|a, b| a.1.turning_radius_cm.total_cmp(&b.1.turning_radius_cm))
            .unwrap();
        println!(
            "F4 K={k}: R from {:.2} cm (i_o={:.2}) to {:.2} cm (i_o={:.2}); minimum {:.2} cm at i_o={imin:.2}",
            pts[0].1.turning_radius_cm,
            pts[0].0,
            pts.last().unwrap().1.turning_radius_cm,
            pts.last().unwrap().0,
            pmin.turning_radius_cm
        );
    }
}

#[test]
fn f5_turning_moment_falls_over_the_upper_half() {
    for k in KS {
        let pts: Vec<_> = sane(k).into_iter().filter(|(io, _)| *io >= 0.46).collect();
        assert!(pts.len() >= 15, "K={k}");
        for w in pts.windows(2) {
            assert!(
                w[1].1.turning_moment_ncm < w[0].1.turning_moment_ncm,
                "K={k}: M rises at i_o={}",
                w[1].0
            );
        }
    }
}

#[test]
fn f6_contact_pressure_peaks_under_the_road_rollers() {
    let p = bulldozer(); // K = 1.6, i_o = 0.2
    assert_eq!(p.operation.mode, Mode::OuterSlip(0.2));
    let s = trackturn::solve_with(
        &p,
        &trackturn::SolveOptions {
            profiles: true,
            ..Default::default()
        },
    );
    let pt = s.point.expect("converged");
    for t in [&pt.outer, &pt.inner] {
        let pr = t.profile.as_ref().unwrap();
        for &xr in &p.vehicle.road_roller_x_cm {
            let m = pr
                .x_cm
                .iter()
                .position(|x| (x - xr).abs() < 1e-9)
                .expect("roller is a node");
            let pm = pr.pressure_n_per_cm2[m];
            // The roller node is the largest pressure within ±2 cm of it ...
            for (x, q) in pr.x_cm.iter().zip(&pr.pressure_n_per_cm2) {
                if (x - xr).abs() <= 2.0 {
                    assert!(*q <= pm + 1e-12, "roller at {xr}: p({x}) = {q} > {pm}");
                }
            }
            // ... and well above the span's mean between supports.
            let mid: Vec<f64> = pr
                .x_cm
                .iter()
                .zip(&pr.pressure_n_per_cm2)
                .filter(|(x, _)| (*x - (xr + 3.0)).abs() < 1.0)
                .map(|(_, q)| *q)
                .collect();
            let mean_mid = mid.iter().sum::<f64>() / mid.len() as f64;
            assert!(
                pm > 1.5 * mean_mid,
                "roller {xr}: {pm} vs mid-span {mean_mid}"
            );
        }
    }
}

#[test]
fn mode_round_trip() {
    for (k, io) in [(1.6, 0.3), (2.2, 0.6)] {
        let mut p = bulldozer();
        p.operation.steering_ratio = k;
        p.operation.mode = Mode::OuterSlip(io);
        let a = trackturn::solve(&p).point.expect("converged");
        p.operation.mode = Mode::DrawbarPull(a.drawbar_pull_n);
        let b = trackturn::solve(&p).point.expect("converged");
        assert!(
            (b.outer_slip - io).abs() < 1e-6,
            "K={k}: {io} -> {} N -> {}",
            a.drawbar_pull_n,
            b.outer_slip
        );
    }
}

#[test]
fn grid_refinement_200_vs_400() {
    let solve_n = |n: usize| {
        let mut p = bulldozer();
        p.operation.sections = n;
        trackturn::solve(&p).point.expect("converged")
    };
    let (a, b) = (solve_n(200), solve_n(400));
    let rel = |x: f64, y: f64| ((x - y) / y).abs();
    assert!(
        rel(a.drawbar_pull_n, b.drawbar_pull_n) < 0.005,
        "T4 {} vs {}",
        a.drawbar_pull_n,
        b.drawbar_pull_n
    );
    assert!(rel(a.turning_radius_cm, b.turning_radius_cm) < 0.005);
    assert!(rel(a.inner_slip, b.inner_slip) < 0.005);
}

#[test]
fn full_closure_tends_to_straight_running() {
    let mut p = bulldozer();
    p.operation.steering_ratio = 1.0;
    let straight = trackturn::solve(&p)
        .point
        .expect("straight running converges");
    assert!(straight.turning_radius_cm.is_infinite());
    assert_eq!(straight.inner_slip, straight.outer_slip);
    assert_eq!(straight.roll_rad, 0.0);
    let mut last_gap = f64::INFINITY;
    for k in [1.01, 1.001, 1.0001] {
        p.operation.steering_ratio = k;
        let t = trackturn::solve(&p).point.expect("converges near K = 1");
        let gap = (t.drawbar_pull_n - straight.drawbar_pull_n).abs()
            + (t.outer.sinkage_rear_cm - straight.outer.sinkage_rear_cm).abs()
            + (t.inner_slip - straight.inner_slip).abs()
            + t.roll_rad.abs();
        assert!(gap < last_gap, "K={k}: gap {gap} did not shrink");
        last_gap = gap;
    }
    assert!(last_gap < 0.05, "{last_gap}");
}

/// One track evaluated on its own, from fresh guesses.
fn march_alone(
    ctx: &trackturn::model::track::TrackContext,
    st: &trackturn::model::track::TrackState<f64>,
) -> trackturn::model::track::TrackForces<f64> {
    use trackturn::model::track::{SLOPES, SinkageGuesses, SpanRoots, evaluate_track};
    let mut defl = vec![0.0; ctx.grid.spans.len()];
    let mut slopes = vec![[0.0; SLOPES]; ctx.grid.spans.len()];
    evaluate_track(
        ctx,
        st,
        &mut defl,
        SpanRoots {
            warm: None,
            slopes: &mut slopes,
        },
        &mut SinkageGuesses::new(ctx.grid.len()),
        &mut 0,
        None,
    )
}

#[test]
fn closed_form_c3_turning_moment_of_a_uniformly_loaded_track() {
    use trackturn::model::track::{TrackContext, TrackState};
    let mut p = bulldozer();
    // Uniform pressure: no slip sinkage, no deflection, no bulldozing; full
    // lateral mobilisation (large a_T); no longitudinal slip.
    p.soil.slip_sinkage_long.c0 = 0.0;
    p.soil.slip_sinkage_lat.c0 = 0.0;
    p.soil.shear_lat.modulus_per_cm = 1e6;
    p.soil.unit_weight_n_per_cm3 = 0.0;
    p.vehicle.max_track_deflection_cm = 0.0;
    // Fine grid: node 0 has zero displacement (no mobilisation), an O(D/n) error.
    let ctx = TrackContext::new(&p.vehicle, &p.soil, 4000);
    for offset in [0.0, 2.0, -5.0] {
        let st = TrackState {
            front_cm: 1.5,
            rear_cm: 1.5,
            slip: 0.0,
            slip_pow_c2l: 0.0,
            omega_per_cm: 0.01,
            pole_x_cm: offset,
        };
        let f = march_alone(&ctx, &st);
        let d = p.vehicle.contact_length_cm;
        let want = p.soil.shear_lat.friction * f.normal_n * d / 4.0
            * (1.0 + 4.0 * offset * offset / (d * d));
        assert!(
            (f.moment_ncm - want).abs() < 5e-4 * want,
            "s={offset}: {} vs {want}",
            f.moment_ncm
        );
        let p_uniform = p.soil.k1 * 1.5f64.powf(p.soil.n1);
        assert!((f.normal_n - p_uniform * p.vehicle.track_width_cm * d).abs() < 1e-9 * f.normal_n);
    }
}

#[test]
fn closed_form_c2_thrust_of_a_uniformly_loaded_track() {
    use trackturn::model::soil::uniform_thrust_n;
    use trackturn::model::track::{TrackContext, TrackState};
    let mut p = bulldozer();
    p.soil.slip_sinkage_long.c0 = 0.0;
    p.soil.slip_sinkage_lat.c0 = 0.0;
    p.vehicle.max_track_deflection_cm = 0.0;
    p.soil.shear_long.cohesion_n_per_cm2 = 0.05;
    let ctx = TrackContext::new(&p.vehicle, &p.soil, 400);
    for slip in [0.05f64, 0.2, 0.6] {
        let st = TrackState {
            front_cm: 1.5,
            rear_cm: 1.5,
            slip,
            slip_pow_c2l: slip.powf(p.soil.slip_sinkage_long.c2),
            omega_per_cm: 0.0,
            pole_x_cm: 0.0,
        };
        let f = march_alone(&ctx, &st);
        let want = uniform_thrust_n(
            &p.soil.shear_long,
            p.vehicle.track_width_cm,
            p.vehicle.contact_length_cm,
            f.normal_n,
            slip,
        );
        assert!(
            (f.thrust_n - want).abs() < 1e-4 * want,
            "i={slip}: {} vs {want}",
            f.thrust_n
        );
        assert!(f.lateral_n.abs() < 1e-12 && f.moment_ncm.abs() < 1e-12);
    }
}

#[test]
fn every_builtin_preset_converges_at_its_own_operating_point() {
    for id in trackturn::preset::builtin_ids() {
        let p = load_builtin(id).unwrap();
        let s = trackturn::solve(&p.params);
        assert!(s.converged(), "{id}: {}", s.report.termination);
        let pt = s.point.unwrap();
        assert!(pt.warnings.is_empty(), "{id}: {:?}", pt.warnings);
        assert!(s.report.residual_norm <= 1e-8);
        let w = p.params.vehicle.weight_n;
        assert!(
            (pt.outer.normal_force_n + pt.inner.normal_force_n - w).abs() < 0.05 * w,
            "{id}: load"
        );
    }
}

#[test]
fn paper_closure_is_reported_not_hidden() {
    // MODEL.md §8: the paper closure is ill-conditioned. Whatever happens,
    // the result is a report: converged with the pole at the mean
    // eccentricity and a pitch residual, or a reason.
    for (k, io) in [(1.6, 0.2), (2.2, 0.3), (3.2, 0.5)] {
        let mut p = bulldozer();
        p.operation.closure = Closure::Paper;
        p.operation.steering_ratio = k;
        p.operation.mode = Mode::OuterSlip(io);
        let s = trackturn::solve(&p);
        match &s.point {
            Some(pt) => {
                let d = p.vehicle.contact_length_cm;
                let mean_e = 0.5 * (pt.outer.eccentricity + pt.inner.eccentricity);
                assert!((pt.pole_x_cm + d * mean_e).abs() < 1e-6, "6a holds");
                assert!(s.report.pitch_residual_ncm.is_finite());
                println!(
                    "paper closure K={k} i_o={io}: converged, pitch residual {:.1} N·cm, warnings {:?}",
                    s.report.pitch_residual_ncm, pt.warnings
                );
            }
            None => {
                assert!(!s.report.converged());
                println!("paper closure K={k} i_o={io}: {}", s.report.termination);
            }
        }
    }
}

#[test]
fn k32_curve_is_followed_round_its_fold() {
    // MODEL.md §10: at K = 3.2 the solution curve folds where the roll
    // changes branch. The continuation must pass some i_o twice, on two
    // different solutions (small and large roll), in traced order.
    let c = figure_set()
        .iter()
        .find(|c| c.steering_ratio == 3.2)
        .unwrap();
    let mut twice = 0;
    for g in slips() {
        let rolls: Vec<f64> = c
            .points
            .iter()
            .filter(|p| (p.given - g).abs() < 1e-9)
            .filter_map(|p| p.solution.point.as_ref().map(|pt| pt.roll_rad.to_degrees()))
            .collect();
        if rolls.len() >= 2 {
            let spread = rolls.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                - rolls.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(
                spread > 1.0,
                "i_o={g}: two points on one branch? rolls {rolls:?}"
            );
            twice += 1;
        }
    }
    assert!(twice >= 1, "no fold traced at K = 3.2");
    println!("K = 3.2: {twice} outer-slip values passed twice (fold)");
}

#[test]
fn warm_re_solve_matches_a_cold_solve() {
    let p = bulldozer();
    let base = trackturn::solve(&p).point.expect("converged");
    for (dk, dio) in [(0.01, 0.0), (-0.05, 0.01), (0.3, 0.05)] {
        let mut q = p.clone();
        q.operation.steering_ratio += dk;
        q.operation.mode = Mode::OuterSlip(0.2 + dio);
        let warm = trackturn::solve_warm(&q, &base, &trackturn::SolveOptions::default());
        let cold = trackturn::solve(&q);
        let (w, c) = (
            warm.point.expect("warm converged"),
            cold.point.expect("cold converged"),
        );
        assert!(
            warm.report.iterations <= cold.report.iterations,
            "warm {} vs cold {}",
            warm.report.iterations,
            cold.report.iterations
        );
        assert!(
            (w.drawbar_pull_n - c.drawbar_pull_n).abs() < 1e-6 * c.drawbar_pull_n.abs().max(1.0)
        );
        assert!((w.turning_radius_cm - c.turning_radius_cm).abs() < 1e-6 * c.turning_radius_cm);
    }
}

#[test]
fn every_preset_sweep_reports_every_value() {
    let values: Vec<f64> = (0..9).map(|k| 0.05 + 0.1 * k as f64).collect();
    for id in trackturn::preset::builtin_ids() {
        let p = load_builtin(id).unwrap().params;
        let spec = SweepSpec {
            variable: SweepVariable::OuterSlip,
            values: values.clone(),
            steering_ratios: vec![p.operation.steering_ratio],
        };
        let curves = trackturn::sweep(&p, &spec);
        let c = &curves[0];
        for g in &values {
            assert!(
                c.points.iter().any(|q| (q.given - g).abs() < 1e-9),
                "{id}: i_o = {g} missing"
            );
        }
        for q in &c.points {
            assert_eq!(q.solution.converged(), q.solution.point.is_some(), "{id}");
        }
        let ok = c.points.iter().filter(|q| q.solution.converged()).count();
        assert!(ok >= 3, "{id}: only {ok} points converged");
    }
}

#[test]
fn residuals_do_not_depend_on_the_history_of_evaluations() {
    // A point 0.02 cm from a solution where a span has two deflection roots
    // a few µm apart (found in review): the residual must be a function of
    // the unknowns alone, whatever was evaluated before (with warm-started
    // span roots the two workspaces gave residuals 1.5e-3 apart).
    use trackturn::model::{Model, w_from_slip};
    use trackturn::solver::{Vector, residuals, unknowns_from};
    let p = bulldozer();
    let model = Model::new(&p);
    let pt = trackturn::solve(&p).point.unwrap();
    let u0 = unknowns_from(&model, &pt);
    let _ = w_from_slip(0.1, 0.6);
    for ds in [0.020464, 0.020468, -0.01] {
        let u = u0 + Vector::from_column_slice(&[ds, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let mut fresh = model.workspace();
        let (f_fresh, _) = residuals(&model, &u, 0.2, &mut fresh).unwrap();
        let mut warmed = model.workspace();
        for k in 0..5 {
            let v = u0
                + Vector::from_column_slice(&[
                    ds * k as f64 / 5.0,
                    0.001 * k as f64,
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                ]);
            let _ = residuals(&model, &v, 0.2, &mut warmed);
        }
        let (f_warm, _) = residuals(&model, &u, 0.2, &mut warmed).unwrap();
        // Equal up to rounding (node solves start from different guesses and
        // stop at 1e-15); a root switch would show as ~1e-3.
        let diff = (f_fresh - f_warm).amax();
        assert!(diff < 1e-12, "offset {ds}: residuals differ by {diff:e}");
    }
}

#[test]
fn residuals_are_smooth_next_to_a_solution() {
    // Near a node where the unloading curve is singular (z → s_e, dp/dz →
    // ∞) the node solve converges only linearly; it used to stop after a
    // step of 1e-9 cm with an error that depended on where it started, so
    // the residual jumped by ~1e-9 between points 1e-7 apart (K 1.6,
    // i_o 0.3: a solve took 106 Newton iterations once the span roots
    // were looser) and was off by 1.6e-6 at K 3.2, i_o 0.88, where Newton
    // "converged" to a point that is not a root. Next to a solution the
    // residual must follow its linearisation to second order (with room
    // for rounding and for the large curvature next to a nearly singular
    // node: 1.4e-11 at K 3.2, i_o 0.88, 3e-7 away; the old node solve was
    // off by 8.1e-10 at K 1.6, i_o 0.3, 1e-7 away, and 5.3e-10 at 0.88).
    use trackturn::model::Model;
    use trackturn::solver::{Vector, linearise, unknowns_from};
    for (k, io) in [(1.6, 0.3), (3.2, 0.88), (2.2, 0.3), (1.6, 0.7)] {
        let mut p = bulldozer();
        p.operation.steering_ratio = k;
        p.operation.mode = Mode::OuterSlip(io);
        let model = Model::new(&p);
        let sol = trackturn::solve(&p);
        let u = unknowns_from(&model, sol.point.as_ref().expect("converges"));
        let mut ws = model.workspace();
        let l0 = linearise(&model, &u, io, &mut ws).unwrap();
        assert!(l0.f.amax() < 1e-10, "K {k} i_o {io}: {:e}", l0.f.amax());
        for j in 1..=20 {
            let s = j as f64 * 1e-7;
            let du = Vector::from_column_slice(&[s, -s, 0.0, 0.1 * s, 0.0, 0.0]);
            let f = linearise(&model, &(u + du), io, &mut ws).unwrap().f;
            let dev = (f - l0.f - l0.jac * du).amax();
            assert!(
                dev < 5e-11 + 10.0 * s * s,
                "K {k} i_o {io}, step {s:e}: off its linearisation by {dev:e}"
            );
        }
    }
}

#[test]
fn the_curve_of_the_current_k_passes_through_the_current_solve() {
    // Where the model has several roots (the tractor on clay has two
    // branches at i_o = 0.14), the curve of the preset's own K must be the
    // one through the preset's own solve, as a GUI marks it on the curve.
    for id in ["model_bulldozer", "rubber_track_tractor_clay"] {
        let p = load_builtin(id).unwrap().params;
        let Mode::OuterSlip(io) = p.operation.mode else {
            panic!("{id}: outer-slip preset")
        };
        let values: Vec<f64> = (-3..=3).map(|k| io + 0.02 * k as f64).collect();
        let spec = SweepSpec {
            variable: SweepVariable::OuterSlip,
            values,
            steering_ratios: vec![p.operation.steering_ratio],
        };
        let c = &trackturn::sweep(&p, &spec)[0];
        let on_curve = c
            .points
            .iter()
            .find(|q| (q.given - io).abs() < 1e-12)
            .and_then(|q| q.solution.point.clone())
            .expect("solved");
        let solved = trackturn::solve(&p).point.expect("converged");
        assert!(
            (on_curve.drawbar_pull_n - solved.drawbar_pull_n).abs()
                < 1e-6 * solved.drawbar_pull_n.abs().max(1.0),
            "{id}"
        );
        assert!(
            (on_curve.inner_slip - solved.inner_slip).abs() < 1e-9,
            "{id}"
        );
    }
}

#[test]
fn continuation_reaches_points_a_cold_newton_misses() {
    // The tractor on clay at K = 1.3, i_o = 0.1: Newton and the K homotopy
    // fail from the static guess; tracing the curve gets there.
    let mut p = load_builtin("rubber_track_tractor_clay").unwrap().params;
    p.operation.mode = Mode::OuterSlip(0.1);
    let no_trace = trackturn::SolveOptions {
        continuation: false,
        ..Default::default()
    };
    let cold = trackturn::solve_with(&p, &no_trace);
    assert!(
        !cold.converged(),
        "the cold path alone now converges: pick another case"
    );
    let traced = trackturn::solve(&p);
    let pt = traced.point.expect("continuation converges");
    assert!(pt.warnings.is_empty(), "{:?}", pt.warnings);
    assert!(traced.report.residual_norm <= 1e-8);
    assert!((pt.outer_slip - 0.1).abs() < 1e-12);
}

#[test]
fn no_left_turn_is_reported_as_such() {
    // M113 at K = 1.6 and 60 % outer slip: the inner track would have to
    // slip as much, the turn opens up (R → ∞) and no steady left turn exists.
    let mut p = load_builtin("m113_dry_sand").unwrap().params;
    p.operation.steering_ratio = 1.6;
    p.operation.mode = Mode::OuterSlip(0.6);
    let s = trackturn::solve(&p);
    assert!(s.point.is_none());
    let why = s.report.termination.to_string();
    assert_eq!(s.report.termination.code(), "outside_domain", "{why}");
    assert!(why.contains("straight-running limit"), "{why}");
}

#[test]
fn a_cold_solve_finds_the_physical_root_not_the_rolled_over_one() {
    // Issue 8's example: the bulldozer with W = 406.36 N, k2 = 10.281 at
    // K = 2.8215, i_o = 0.70977 "converged" to a root with pitch 47.8° and
    // the front of both tracks above the soil; an independent solver finds
    // the physical root, R ≈ 42.6 cm. Newton from the static guess stops at
    // the kinematic limit there; from the guess with doubled sinkages it
    // reaches the physical root (solver::ColdSolve, step 2).
    let mut p = load_builtin("model_bulldozer").unwrap().params;
    p.vehicle.weight_n = 406.36;
    p.soil.k2 = 10.281;
    p.operation.steering_ratio = 2.8215;
    p.operation.mode = Mode::OuterSlip(0.70977);
    let s = trackturn::solve(&p);
    let pt = s.point.expect("converges");
    assert!(pt.warnings.is_empty(), "{:?}", pt.warnings);
    assert!(
        (pt.turning_radius_cm - 42.6).abs() < 0.1,
        "R = {}",
        pt.turning_radius_cm
    );
    assert!(pt.pitch_rad.to_degrees().abs() < 10.0);
}
