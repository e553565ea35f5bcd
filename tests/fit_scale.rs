//! Fits at a lab's scale (issue 22): model-made data of one and three
//! steering ratios, 200 and 2,000 rows, fitted from the true constants and
//! from 30 % off; the rows solved along their curves whatever their order
//! in the file; the progress of an evaluation.

use trackturn::fit::{self, Fit, Progress, synthetic};
use trackturn::measured::{self, Measurements};
use trackturn::preset::{Preset, RawPreset, load_builtin_raw};
use trackturn::sensitivity::set_parameter;

const FREE: [&str; 3] = synthetic::REFERENCE_FREE;

fn bulldozer() -> RawPreset {
    load_builtin_raw("model_bulldozer").unwrap()
}

/// Model-made rows of the bulldozer at its constants.
fn data(steering_ratios: &[f64], rows: usize, seed: u64) -> Measurements {
    let params = Preset::try_from(bulldozer()).unwrap().params;
    let spec = synthetic::Synthetic {
        steering_ratios: steering_ratios.to_vec(),
        rows,
        slips: (0.1, 0.6),
        seed,
    };
    synthetic::model_made(&params, &spec)
}

/// The true value of a free parameter.
fn truth(name: &str) -> f64 {
    let raw = bulldozer();
    trackturn::sensitivity::parameters(&raw)
        .into_iter()
        .find(|p| p.name == name)
        .unwrap()
        .value
}

/// The fit reached the data with its first start, and each estimate is
/// within `k` standard errors of the constant that made the data.
fn assert_at_truth(f: &Fit, k: f64, what: &str) {
    assert!(
        f.reached(),
        "{what}: {} (χ²/ν {})",
        f.reason,
        f.reduced_chi2
    );
    assert_eq!(f.starts, 1, "{what}: other starts were tried");
    for e in &f.parameters {
        let t = truth(&e.name);
        assert!(
            e.std_error.is_finite() && (e.value - t).abs() <= k * e.std_error,
            "{what}: {} = {} ± {}, made with {t}",
            e.name,
            e.value,
            e.std_error
        );
    }
}

/// From the true constants a fit ends there in at most ten evaluations
/// with no other start, for one and three steering ratios, 200 and 2,000
/// rows.
#[test]
fn from_the_true_constants_the_fit_stays_there() {
    for (ks, rows) in [
        (vec![1.6], 200),
        (vec![1.6, 2.2, 3.2], 200),
        (vec![1.6], 2000),
        (vec![1.6, 2.2, 3.2], 2000),
    ] {
        let d = data(&ks, rows, 3);
        assert!(d.rows.len() >= rows * 3 / 4, "{} rows made", d.rows.len());
        let f = fit::fit(&bulldozer(), &d, &FREE).unwrap();
        let what = format!("K {ks:?}, {} rows", d.rows.len());
        assert!(f.iterations <= 10, "{what}: {} evaluations", f.iterations);
        assert_at_truth(&f, 3.0, &what);
    }
}

/// Started 30 % off the true constants (k1 and mr_T low, mr_L high), the
/// fit reaches the data with its first start.
#[test]
fn started_thirty_percent_off_the_fit_reaches_the_data() {
    let d = data(&[1.6, 2.2], 200, 5);
    let mut start = bulldozer();
    for (name, factor) in [
        ("soil.k1", 0.7),
        ("soil.shear_long.friction", 1.3),
        ("soil.shear_lat.friction", 0.7),
    ] {
        start = set_parameter(&start, name, truth(name) * factor).unwrap();
    }
    let f = fit::fit(&start, &d, &FREE).unwrap();
    assert!(f.reached(), "{} (χ²/ν {})", f.reason, f.reduced_chi2);
    assert_eq!(f.starts, 1);
    for e in &f.parameters {
        assert!(
            (e.value - truth(&e.name)).abs() < (e.initial - truth(&e.name)).abs(),
            "{} moved away from the truth: {} from {}",
            e.name,
            e.value,
            e.initial
        );
    }
}

/// The comparison solves the rows along their curves: the same points
/// whatever the rows' order in the file.
#[test]
fn the_rows_order_does_not_change_the_comparison() {
    let sorted = data(&[1.6, 2.2], 120, 9);
    let mut shuffled = sorted.clone();
    // A fixed permutation that mixes the two curves and reverses runs.
    let n = shuffled.rows.len();
    let order: Vec<usize> = (0..n).map(|i| (i * 37 + 11) % n).collect();
    assert!(!n.is_multiple_of(37));
    shuffled.rows = order.iter().map(|&i| sorted.rows[i].clone()).collect();
    let params = Preset::try_from(bulldozer()).unwrap().params;
    let a = measured::compare(&params, &sorted);
    let b = measured::compare(&params, &shuffled);
    for (k, &i) in order.iter().enumerate() {
        assert_eq!(b.points[k], a.points[i], "row {i}");
    }
    assert!(a.failed_lines.is_empty());
    for (x, y) in a.agreement.iter().zip(&b.agreement) {
        assert!((x.rmsd - y.rmsd).abs() <= 1e-12 * x.rmsd);
    }
}

/// A file written from model-made rows reads back to the same rows.
#[test]
fn model_made_rows_round_trip_through_a_csv() {
    let d = data(&[1.6], 40, 2);
    let back = measured::parse_csv(&synthetic::to_csv(&d)).unwrap();
    assert_eq!(back.rows.len(), d.rows.len());
    assert_eq!(back.quantities, d.quantities);
    for (a, b) in back.rows.iter().zip(&d.rows) {
        assert_eq!((a.steering_ratio, a.given), (b.steering_ratio, b.given));
        assert_eq!(a.values, b.values);
    }
}

/// An evaluation of many rows reports its rows as they are solved, and the
/// evaluations count up.
#[test]
fn a_long_evaluation_reports_its_rows() {
    let d = data(&[1.6], 600, 4);
    let mut seen: Vec<Progress> = Vec::new();
    fit::fit_observed(&bulldozer(), &d, &FREE, &mut |p| seen.push(p)).unwrap();
    let rows = d.rows.len();
    assert!(seen.iter().all(|p| p.rows == rows));
    let partial: Vec<&Progress> = seen.iter().filter(|p| p.rows_solved < rows).collect();
    assert!(!partial.is_empty(), "no report within an evaluation");
    assert!(
        partial
            .iter()
            .all(|p| p.rows_solved > 0 && p.rows_solved.is_multiple_of(100))
    );
    for w in seen.windows(2) {
        assert!(w[1].evaluations >= w[0].evaluations);
        if w[1].evaluations == w[0].evaluations && w[0].rows_solved < rows {
            assert!(w[1].rows_solved > w[0].rows_solved);
        }
    }
}
