//! Speed as the swept quantity (issue 21, MODEL.md §8a): the curve of a
//! turn over the outer track's speed `V_to` at one K with the outer slip
//! (or drawbar pull) held, traced by the same continuation as the slip
//! curves. It must be continuous and equal single solves at its speeds.

use trackturn::continuation::{SweepPoint, Tracer, is_sane};
use trackturn::machine;
use trackturn::preset::load_builtin;
use trackturn::{Mode, OperatingPoint, Params, SweepVariable};

fn case(k: f64, mode: Mode) -> Params {
    let mut p = load_builtin("model_bulldozer").unwrap().params;
    p.operation.steering_ratio = k;
    p.operation.mode = mode;
    p.operation.outer_track_speed_cm_s = 0.0;
    p
}

fn trace(p: &Params, speeds: &[f64]) -> Vec<SweepPoint> {
    let mut tr = Tracer::new(p, p.operation.steering_ratio, SweepVariable::Speed, speeds);
    machine::collect(&mut tr).0
}

/// Every output of the table agrees to 1e-6 (relative, 1e-6 absolute floor).
fn assert_same(a: &OperatingPoint, b: &OperatingPoint, what: &str) {
    for o in trackturn::output::outputs() {
        let (x, y) = (o.value(a), o.value(b));
        if !x.is_finite() && !y.is_finite() {
            continue;
        }
        let tol = 1e-6 * x.abs().max(y.abs()).max(1.0);
        assert!((x - y).abs() <= tol, "{what}: {} {x} vs {y}", o.label());
    }
}

/// The sane points of a speed curve, one per speed (the first traced).
fn sane_by_speed(points: &[SweepPoint]) -> Vec<&SweepPoint> {
    let mut out: Vec<&SweepPoint> = vec![];
    for p in points.iter().filter(|p| is_sane(&p.solution)) {
        if !out.iter().any(|q| q.given == p.given) {
            out.push(p);
        }
    }
    out.sort_by(|a, b| a.given.total_cmp(&b.given));
    out
}

#[test]
fn a_speed_sweep_is_continuous_and_equals_single_solves() {
    let p = case(1.6, Mode::OuterSlip(0.2));
    let speeds: Vec<f64> = (0..=14).map(|k| k as f64 * 10.0).collect();
    let points = trace(&p, &speeds);
    let sane = sane_by_speed(&points);
    // A sane point at every speed up to the limit speed, none beyond it.
    let limit = trackturn::limit_speed(&p).limit_speed_cm_s.unwrap();
    let below: Vec<f64> = speeds.iter().copied().filter(|v| *v <= limit).collect();
    let found: Vec<f64> = sane.iter().map(|q| q.given).collect();
    assert_eq!(found, below, "sane speeds (limit {limit} cm/s)");
    assert!(below.len() >= 10 && below.len() < speeds.len());
    for q in &sane {
        let pt = q.solution.converged_point().unwrap();
        assert_eq!(
            pt.outer_track_speed_cm_s, q.given,
            "the given column is the speed"
        );
        assert_eq!(pt.outer_slip, 0.2, "the slip is held");
        let mut single = p.clone();
        single.operation.outer_track_speed_cm_s = q.given;
        let s = trackturn::solve(&single);
        assert!(is_sane(&s), "single solve at {} cm/s", q.given);
        assert_same(
            pt,
            s.converged_point().unwrap(),
            &format!("V_to = {}", q.given),
        );
    }
    // Continuous: neighbouring sane points close (10 cm/s apart).
    for w in sane.windows(2) {
        let (a, b) = (
            w[0].solution.converged_point().unwrap(),
            w[1].solution.converged_point().unwrap(),
        );
        let dr = (b.turning_radius_cm - a.turning_radius_cm).abs() / a.turning_radius_cm;
        let dx = (b.pole_x_cm - a.pole_x_cm).abs();
        let dt = (b.drawbar_pull_n - a.drawbar_pull_n).abs();
        println!(
            "V {:>5.1} → {:>5.1}: R {:.2} cm x_p {:.2} cm T4 {:.2} N (ΔR {:.3}, Δx_p {:.2}, ΔT4 {:.2})",
            w[0].given, w[1].given, b.turning_radius_cm, b.pole_x_cm, b.drawbar_pull_n, dr, dx, dt
        );
        assert!(
            dr < 0.1,
            "R jumps by {dr} between {} and {}",
            w[0].given,
            w[1].given
        );
        assert!(
            dx < 0.25 * p.vehicle.contact_length_cm,
            "x_p jumps by {dx} cm between {} and {}",
            w[0].given,
            w[1].given
        );
        // No jump to another branch: the single solve half-way lies between.
        let mut mid = p.clone();
        mid.operation.outer_track_speed_cm_s = 0.5 * (w[0].given + w[1].given);
        let m = trackturn::solve(&mid);
        let xm = m.converged_point().unwrap().pole_x_cm;
        assert!(
            (xm - a.pole_x_cm) * (b.pole_x_cm - xm) > 0.0,
            "x_p half-way {xm} not between {} and {}",
            a.pole_x_cm,
            b.pole_x_cm
        );
        assert!(dt < 0.05 * p.vehicle.weight_n, "T4 jumps by {dt} N");
        assert!((b.roll_rad - a.roll_rad).abs() < 0.5_f64.to_radians());
    }
    // The pole moves forward with speed (§8a), monotonically here.
    let xs: Vec<f64> = sane
        .iter()
        .map(|q| q.solution.converged_point().unwrap().pole_x_cm)
        .collect();
    assert!(
        xs.windows(2).all(|w| w[1] > w[0]),
        "x_p rises with speed: {xs:?}"
    );
}

#[test]
fn the_rest_point_of_a_speed_sweep_is_the_quasi_static_solve() {
    let p = case(1.6, Mode::OuterSlip(0.2));
    let points = trace(&p, &[0.0, 20.0, 40.0]);
    let at_rest = points
        .iter()
        .find(|q| q.given == 0.0 && is_sane(&q.solution));
    let s = trackturn::solve(&p);
    assert_same(
        at_rest
            .expect("a sane point at rest")
            .solution
            .converged_point()
            .unwrap(),
        s.converged_point().unwrap(),
        "V_to = 0",
    );
}

#[test]
fn a_speed_sweep_at_a_held_drawbar_pull_holds_it() {
    let p = case(1.6, Mode::DrawbarPull(98.1));
    let speeds = [0.0, 25.0, 50.0, 75.0, 100.0];
    let sane = trace(&p, &speeds);
    let sane = sane_by_speed(&sane);
    assert_eq!(sane.len(), speeds.len());
    for q in &sane {
        let pt = q.solution.converged_point().unwrap();
        assert!(
            (pt.drawbar_pull_n - 98.1).abs() < 1e-9,
            "T4 held: {}",
            pt.drawbar_pull_n
        );
        let mut single = p.clone();
        single.operation.outer_track_speed_cm_s = q.given;
        let s = trackturn::solve(&single);
        assert_same(
            pt,
            s.converged_point().unwrap(),
            &format!("T4 held, V_to = {}", q.given),
        );
    }
    // At speed the outer track takes load (§8a): the transfer grows.
    let lt: Vec<f64> = sane
        .iter()
        .map(|q| q.solution.converged_point().unwrap().load_transfer_n())
        .collect();
    assert!(
        lt.windows(2).all(|w| w[1] > w[0]),
        "load transfer grows: {lt:?}"
    );
}
