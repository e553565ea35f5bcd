//! The progress of the long commands (`fit`, `sweep`, `limit-speed`) shows
//! on a terminal only: with stderr piped, as here, stderr is what it was
//! before the bar (empty on success) and stdout is the library's result.
//! (The terminal path and Ctrl-C need a pty: see src/cli/progress.rs.)

use std::process::{Command, Output};

use trackturn::preset::{DEFAULT_PRESET, RawOperation, load_builtin};
use trackturn::{SweepSpec, SweepVariable, output};

fn trackturn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trackturn"))
        .args(args)
        .output()
        .expect("run trackturn")
}

/// Exit code 0, and not a byte of progress on stderr: no bar, spinner,
/// carriage return or escape sequence, nothing at all.
fn assert_quiet(o: &Output, what: &str) -> String {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{what}: {err}");
    for text in [
        "evaluation",
        "fitting",
        "sweeping",
        "limit speed",
        "━",
        "█",
        "░",
        "\r",
        "\x1b",
    ] {
        assert!(!err.contains(text), "{what}: stderr has {text:?}: {err:?}");
    }
    assert_eq!(err, "", "{what}");
    String::from_utf8(o.stdout.clone()).expect("stdout is UTF-8")
}

#[test]
fn a_piped_fit_prints_no_progress_and_its_record() {
    let data = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/bulldozer_measurements.csv"
    );
    let o = trackturn(&[
        "fit",
        "--data",
        data,
        "--free",
        "soil.k1,soil.shear_lat.friction",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&assert_quiet(&o, "fit")).unwrap();
    assert_eq!(v["converged"], true);
    assert!(v["iterations"].as_u64().unwrap() > 1);
    let k1 = v["parameters"]["soil.k1"]["value"].as_f64().unwrap();
    // The library's fit of the same case and data.
    let raw = trackturn::preset::load_builtin_raw("model_bulldozer").unwrap();
    let text = std::fs::read_to_string(data).unwrap();
    let measured = trackturn::measured::parse_csv(&text).unwrap();
    let want = trackturn::fit::fit(&raw, &measured, &["soil.k1", "soil.shear_lat.friction"])
        .unwrap()
        .parameters[0]
        .value;
    assert!(
        (k1 / want - 1.0).abs() < 1e-12,
        "k1 {k1}, the library's {want}"
    );
}

/// The CSV of the library's un-observed sweep of the CLI's case (the
/// default preset, anchored at the middle swept value).
fn library_sweep_csv(values: Vec<f64>, steering_ratios: Vec<f64>) -> String {
    let mut params = load_builtin(DEFAULT_PRESET).unwrap().params;
    // The CLI's operating point: through the file form and back, at the
    // first K.
    let mut raw = RawOperation::from(&params.operation);
    raw.steering_ratio = steering_ratios[0];
    params.operation = raw.validate(params.vehicle.weight_n).unwrap();
    SweepVariable::OuterSlip.apply(&mut params.operation, values[values.len() / 2]);
    let spec = SweepSpec {
        variable: SweepVariable::OuterSlip,
        values,
        steering_ratios,
    };
    let mut s = output::csv_header();
    s.push('\n');
    for c in trackturn::sweep(&params, &spec) {
        for p in &c.points {
            s += &output::csv_row(c.steering_ratio, p.given, &p.solution);
            s.push('\n');
        }
    }
    s
}

#[test]
fn a_piped_sweep_prints_no_progress_and_the_librarys_curves() {
    // Several curves on a fine grid: longer than the bar's delay here. The
    // values as a list, so that the library gets the same numbers.
    let words: Vec<String> = (1..=90)
        .map(|k| format!("{:.2}", k as f64 * 0.01))
        .collect();
    let values: Vec<f64> = words.iter().map(|w| w.parse().unwrap()).collect();
    let ks = [1.2, 1.6, 2.0, 2.4, 2.8, 3.2];
    let o = trackturn(&[
        "sweep",
        "--outer-slip",
        &words.join(","),
        "--steering-ratio",
        "1.2,1.6,2,2.4,2.8,3.2",
    ]);
    let csv = assert_quiet(&o, "sweep");
    assert!(csv.lines().count() > values.len() * ks.len(), "{csv}");
    let lib = library_sweep_csv(values, ks.to_vec());
    let (a, b): (Vec<&str>, Vec<&str>) = (csv.lines().collect(), lib.lines().collect());
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x, y);
    }
}

#[test]
fn a_piped_speed_sweep_prints_no_progress() {
    let o = trackturn(&[
        "sweep",
        "--outer-slip",
        "0.2",
        "--speed",
        "0:200:10",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&assert_quiet(&o, "speed sweep")).unwrap();
    let points = v[0]["points"].as_array().unwrap();
    assert!(points.len() >= 21, "{} points", points.len());
}

#[test]
fn a_piped_limit_search_prints_no_progress_and_the_librarys_limit() {
    let o = trackturn(&["limit-speed", "--format", "json"]);
    let text = assert_quiet(&o, "limit-speed");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let params = load_builtin(DEFAULT_PRESET).unwrap().params;
    let lim = trackturn::limit_speed(&params);
    assert_eq!(v["reason"], lim.reason.code());
    assert_eq!(v["reason"], "skid");
    // As printed (serde_json's parser is not exact to the last bit).
    let speed = output::json::num(lim.limit_speed_cm_s.unwrap());
    let line = format!("\"limit_speed_cm_s\": {speed},");
    assert!(text.contains(&line), "{line} not in {text}");
}
