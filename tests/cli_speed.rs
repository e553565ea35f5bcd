//! End-to-end tests of the speed commands of the `trackturn` binary:
//! `sweep --speed RANGE` (a curve over the outer track's speed) and
//! `limit-speed` (issue 21).

use std::process::{Command, Output};

fn trackturn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trackturn"))
        .args(args)
        .output()
        .expect("run trackturn")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("stdout is UTF-8")
}

/// Exit code 2 and one `trackturn: …` line containing every needle.
fn assert_bad_input(args: &[&str], needles: &[&str]) {
    let o = trackturn(args);
    let err = String::from_utf8(o.stderr.clone()).unwrap();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {err:?} lacks {n:?}");
    }
}

/// The CSV's rows as maps from column to cell.
fn csv_rows(text: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            // No quoted cells in these rows (no warnings at sane points).
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

#[test]
fn a_speed_sweep_gives_one_row_per_speed_with_the_slip_held() {
    let args = [
        "sweep",
        "--speed",
        "0:3.6:1.8km/h",
        "--steering-ratio",
        "1.6",
        "--outer-slip",
        "0.2",
    ];
    let o = trackturn(&args);
    assert_eq!(o.status.code(), Some(0));
    let rows = csv_rows(&stdout(&o));
    let given: Vec<f64> = rows.iter().map(|r| r["given"].parse().unwrap()).collect();
    assert_eq!(given.len(), 3);
    for (g, want) in given.iter().zip([0.0, 50.0, 100.0]) {
        assert!((g - want).abs() < 1e-9, "{given:?}");
    }
    for r in &rows {
        assert_eq!(r["converged"], "true");
        assert_eq!(r["outer_slip"], "0.2");
        assert_eq!(r["outer_track_speed_cm_s"], r["given"]);
        assert_eq!(r["steering_ratio"], "1.6");
    }
    // The 50 cm/s row is the single solve at that speed (MODEL.md §8a:
    // R ≈ 61.6 cm there).
    let solve = trackturn(&[
        "solve",
        "--speed",
        "50",
        "--steering-ratio",
        "1.6",
        "--outer-slip",
        "0.2",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&solve.stdout).unwrap();
    let r_solve = v["turning_radius_cm"].as_f64().unwrap();
    let r_sweep: f64 = rows[1]["turning_radius_cm"].parse().unwrap();
    assert!(
        (r_sweep - r_solve).abs() <= 1e-6 * r_solve,
        "{r_sweep} vs {r_solve}"
    );
    assert!((r_solve - 61.6).abs() < 0.1, "{r_solve}");
}

#[test]
fn a_speed_sweep_in_json_names_the_speed_and_the_held_value() {
    let o = trackturn(&[
        "sweep",
        "--speed",
        "0,40",
        "--drawbar-pull",
        "98.1",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let curve = &v[0];
    assert_eq!(curve["given"], "outer_track_speed_cm_s");
    assert_eq!(curve["held"]["drawbar_pull_n"], 98.1);
    let pts = curve["points"].as_array().unwrap();
    assert_eq!(pts.len(), 2);
    assert_eq!(pts[1]["outer_track_speed_cm_s"], 40.0);
    assert!((pts[1]["drawbar_pull_n"].as_f64().unwrap() - 98.1).abs() < 1e-9);
}

#[test]
fn a_speed_sweep_needs_one_k_and_one_given_value() {
    assert_bad_input(
        &[
            "sweep",
            "--speed",
            "0:100:50",
            "--steering-ratio",
            "1.6,2.2",
            "--outer-slip",
            "0.2",
        ],
        &["--speed", "one --steering-ratio (got 2)"],
    );
    assert_bad_input(
        &[
            "sweep",
            "--speed",
            "0:100:50",
            "--outer-slip",
            "0.1:0.3:0.1",
        ],
        &["one --outer-slip value (got 3)"],
    );
    assert_bad_input(
        &["sweep", "--speed", "0,4000", "--outer-slip", "0.2"],
        &["--speed 4000 is out of range"],
    );
    assert_bad_input(
        &["sweep", "--speed", "100,50", "--outer-slip", "0.2"],
        &["--speed", "strictly increasing"],
    );
    // Elsewhere --speed is one speed.
    assert_bad_input(&["solve", "--speed", "0,50"], &["--speed takes one speed"]);
}

#[test]
fn limit_speed_json_gives_the_speed_the_reason_and_the_point() {
    let o = trackturn(&[
        "limit-speed",
        "--steering-ratio",
        "1.6",
        "--outer-slip",
        "0.2",
        "--format",
        "json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let lim = v["limit_speed_cm_s"].as_f64().unwrap();
    let lib = {
        let mut p = trackturn::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params;
        p.operation.steering_ratio = 1.6;
        p.operation.mode = trackturn::Mode::OuterSlip(0.2);
        trackturn::limit_speed(&p)
    };
    // (JSON numbers parse to within an ulp or so.)
    assert!((lim - lib.limit_speed_cm_s.unwrap()).abs() < 1e-9, "{lim}");
    assert!((v["limit_speed_km_h"].as_f64().unwrap() - lim * 0.036).abs() < 1e-9);
    assert_eq!(v["reason"], lib.reason.code());
    assert_eq!(v["message"], lib.message());
    assert_eq!(v["outer_slip"], 0.2);
    assert!(v["beyond_speed_cm_s"].as_f64().unwrap() - lim <= 0.1 + 1e-12);
    // The point: the record `solve --format json` gives, at the limit.
    let pt = &v["point"];
    assert_eq!(pt["converged"], true);
    assert_eq!(pt["outer_track_speed_cm_s"].as_f64(), Some(lim));
    assert!(pt["warnings"].as_array().unwrap().is_empty());
    let solve = trackturn(&["solve", "--format", "json"]);
    let s: serde_json::Value = serde_json::from_slice(&solve.stdout).unwrap();
    let keys = |x: &serde_json::Value| {
        let mut k: Vec<String> = x.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(pt), keys(&s));
}

#[test]
fn limit_speed_text_says_it_in_cm_s_and_km_h() {
    let o = trackturn(&["limit-speed"]);
    assert_eq!(o.status.code(), Some(0));
    let t = stdout(&o);
    assert!(
        t.contains("limit speed") && t.contains("cm/s") && t.contains("km/h"),
        "{t}"
    );
    assert!(t.contains("reason") && t.contains("skid"), "{t}");
    assert!(
        t.contains("at the limit") && t.contains("turning radius"),
        "{t}"
    );
}

/// The text follows the display units (`--units`, default by the vehicle):
/// the M113's turn at its limit in m and kN, equal to the JSON's file
/// values converted; the paper's model bulldozer in cm and N.
#[test]
fn limit_speed_text_is_in_the_vehicles_units() {
    let si = stdout(&trackturn(&["limit-speed", "--preset", "m113_dry_sand"]));
    let json: serde_json::Value = serde_json::from_str(&stdout(&trackturn(&[
        "limit-speed",
        "--preset",
        "m113_dry_sand",
        "--format",
        "json",
    ])))
    .unwrap();
    let r_m = json["point"]["turning_radius_cm"].as_f64().unwrap() / 100.0;
    assert!(si.contains(&format!("turning radius {r_m:.4} m,")), "{si}");
    assert!(si.contains(" kN,") && !si.contains(" cm,"), "{si}");
    let paper = stdout(&trackturn(&[
        "limit-speed",
        "--preset",
        "m113_dry_sand",
        "--units",
        "paper",
    ]));
    assert!(paper.contains(" cm,") && paper.contains(" N,"), "{paper}");
    let lab = stdout(&trackturn(&["limit-speed", "--preset", "model_bulldozer"]));
    assert!(lab.contains(" cm,") && !lab.contains(" kN"), "{lab}");
}
