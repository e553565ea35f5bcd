//! Fitting (`trackturn::fit`): constants recovered from data the CLI made
//! at known values, with and without noise, from a start 20–50 % off; a
//! parameter the data cannot identify is reported as such.

use trackturn::fit;
use trackturn::measured;
use trackturn::preset::{self, Preset, RawPreset};
use trackturn::sensitivity::set_parameter;

/// `trackturn sweep` of `raw` (written to a file) as CSV text.
fn sweep_csv(raw: &RawPreset, tag: &str) -> String {
    let file = std::env::temp_dir().join(format!("trackturn_fit_{tag}_{}.ron", std::process::id()));
    let p = Preset::try_from(raw.clone()).unwrap();
    std::fs::write(&file, preset::to_ron_string(&p)).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_trackturn"))
        .args(["sweep", "--preset", file.to_str().unwrap()])
        .args(["--steering-ratio", "1.6,2.2", "--outer-slip", "0.1:0.5:0.1"])
        .output()
        .unwrap();
    std::fs::remove_file(&file).ok();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The model bulldozer at rest (the quasi-static model these claims were
/// worked out on; at 3.2 cm/s (the paper's speed) the start [1.5, 0.8, 1.2]
/// reaches the data without another start, and the claim below about it
/// would need rewording, not the fit).
fn truth() -> RawPreset {
    let mut raw = preset::load_builtin_raw("model_bulldozer").unwrap();
    raw.operation.outer_track_speed_cm_s = 0.0;
    raw
}

/// Keep only some columns of a CSV (by name), adding noise and σ columns.
fn measured_subset(csv: &str, keep: &[(&str, f64)], noise: bool) -> String {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let mut out = String::from("steering_ratio,outer_slip");
    for (name, _) in keep {
        out += &format!(",{name}");
        if noise {
            out += &format!(",sigma_{name}");
        }
    }
    out.push('\n');
    // A fixed pseudo-random sequence (LCG) of ±1-σ-ish deviations.
    let mut state: u64 = 12345;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        if cells[col("converged")] != "true" {
            continue;
        }
        out += &format!(
            "{},{}",
            cells[col("steering_ratio")],
            cells[col("outer_slip")]
        );
        for (name, sigma) in keep {
            let v: f64 = cells[col(name)].parse().unwrap();
            if noise {
                out += &format!(",{},{sigma}", v + sigma * next());
            } else {
                out += &format!(",{v}");
            }
        }
        out.push('\n');
    }
    out
}

const KEEP: [(&str, f64); 3] = [
    ("turning_radius_cm", 0.5),
    ("inner_slip", 0.004),
    ("drawbar_pull_n", 2.0),
];

/// Exact data: the fit from 30 % and 25 % off finds the constants again.
#[test]
fn exact_data_give_the_constants_back() {
    let t = truth();
    let data =
        measured::parse_csv(&measured_subset(&sweep_csv(&t, "exact"), &KEEP, false)).unwrap();
    let start = set_parameter(&t, "soil.k1", 0.278 * 1.3).unwrap();
    let start = set_parameter(&start, "soil.shear_lat.friction", 0.438 * 0.75).unwrap();
    let f = fit::fit(&start, &data, &["soil.k1", "soil.shear_lat.friction"]).unwrap();
    assert!(f.converged, "{}", f.reason);
    assert_eq!(f.points, data.rows.len() * 3);
    for (e, want) in f.parameters.iter().zip([0.278, 0.438]) {
        assert!(
            (e.value - want).abs() < 1e-5 * want,
            "{}: {} vs {want}",
            e.name,
            e.value
        );
        assert!(e.std_error < 1e-4 * want, "{}: σ {}", e.name, e.std_error);
    }
    for q in &f.quantities {
        assert!(q.after.rmsd < 1e-5 * (1.0 + q.before.rmsd), "{:?}", q.after);
        assert!(q.before.rmsd > 10.0 * q.after.rmsd);
    }
    assert!(f.unidentified.is_empty());
    assert_eq!(f.correlation.len(), 2);
    assert!((f.correlation[0][0] - 1.0).abs() < 1e-9);
}

/// Noisy data with their σ: three constants from 20–50 % off, from each
/// of four starts (k1 50 % high or low, mr_L and mr_T 20 % the other way
/// or the same). A local method can stop in a false minimum of this
/// rugged sum of squares, so the claim is: each fit either brings the
/// constants back within three standard errors, with honest (finite, not
/// zero) standard errors and a misfit χ²/ν near 1, or says it did not
/// reach the data (not converged, or flagged poor): never a confident
/// wrong number. Three of the four reach the data, each with its first
/// start (before issue 22, from [1.5, 0.8, 1.2] the first run stopped
/// toward the plateau of stiff soil and another start reached it; the
/// rows along their curves and the statistical stopping rules keep the
/// first run going); at [0.5, 0.8, 1.2] some row has no steady turn, which
/// is refused.
#[test]
fn noisy_data_give_the_constants_within_their_standard_errors() {
    let t = truth();
    let data = measured::parse_csv(&measured_subset(&sweep_csv(&t, "noisy"), &KEEP, true)).unwrap();
    let truths = [
        ("soil.k1", 0.278),
        ("soil.shear_long.friction", 0.738),
        ("soil.shear_lat.friction", 0.438),
    ];
    let names: Vec<&str> = truths.iter().map(|t| t.0).collect();
    let starts = [
        [1.5, 0.8, 1.2],
        [0.5, 1.2, 0.8],
        [1.5, 1.2, 0.8],
        [0.5, 0.8, 1.2],
    ];
    let mut reached = 0;
    for factors in starts {
        let mut start = t.clone();
        for ((name, v), factor) in truths.iter().zip(factors) {
            start = set_parameter(&start, name, v * factor).unwrap();
        }
        let f = match fit::fit(&start, &data, &names) {
            Ok(f) => f,
            // A start where some row has no steady turn is refused, in words.
            Err(e) => {
                assert!(e.to_string().contains("steady turn"), "{factors:?}: {e}");
                continue;
            }
        };
        for row in &f.correlation {
            for c in row {
                assert!(c.abs() <= 1.0 + 1e-9);
            }
        }
        println!(
            "start {factors:?}: {}, χ²/ν {:.3}, poor {}, {:?}",
            f.reason,
            f.reduced_chi2,
            f.poor(),
            f.parameters.iter().map(|e| e.value).collect::<Vec<_>>()
        );
        // The misfit reported is that of the model as `measured::compare`
        // (and the app) solves it at the fitted values: no row on another
        // of the model's roots than the one shown (where compare solves
        // every row; a poor fit may end where it does not).
        let params = trackturn::preset::Preset::try_from(f.preset.clone())
            .unwrap()
            .params;
        let compared = measured::compare(&params, &data);
        let mut ssr = 0.0;
        for (q, out) in data.quantities.iter().enumerate() {
            for (row, pt) in data.rows.iter().zip(&compared.points) {
                if let (Some(m), Some(pt)) = (row.values[q], pt) {
                    let r = (out.value(pt) - m.value) / m.sigma.unwrap();
                    ssr += r * r;
                }
            }
        }
        let chi2 = ssr / (f.points - f.parameters.len()) as f64;
        assert!(
            compared.failed_lines.is_empty() || f.poor() || !f.converged,
            "{factors:?}: a fit that reached the data where compare has no steady turn"
        );
        assert!(
            !compared.failed_lines.is_empty() || (chi2 - f.reduced_chi2).abs() < 1e-9 * chi2,
            "{factors:?}: compared χ²/ν {chi2} vs the fit's {}",
            f.reduced_chi2
        );
        if !f.converged || f.poor() {
            continue;
        }
        reached += 1;
        assert_eq!(f.starts, 1, "{factors:?}: {}", f.reason);
        assert_eq!(f.parameters[0].initial, truths[0].1 * factors[0]);
        assert!(f.reduced_chi2 < 2.0, "{factors:?}: χ²/ν {}", f.reduced_chi2);
        for (e, (name, want)) in f.parameters.iter().zip(truths) {
            assert_eq!(e.name, name);
            assert!(
                e.std_error.is_finite() && e.std_error > 0.0 && e.std_error < 0.2 * want,
                "{factors:?} {name}: σ {}",
                e.std_error
            );
            assert!(
                (e.value - want).abs() < 3.0 * e.std_error,
                "{factors:?} {name}: {} ± {} vs {want}",
                e.value,
                e.std_error
            );
        }
    }
    assert_eq!(reached, 3, "starts that reached the data");
}

/// A fit that cannot reach the data says so: every turning radius 15 cm
/// (30 σ) above the model's, with only mr_T free, leaves χ²/ν far above 1,
/// and the fit is flagged poor; the same data unshifted are not.
#[test]
fn a_fit_that_cannot_reach_the_data_is_flagged() {
    let t = truth();
    let csv = measured_subset(&sweep_csv(&t, "exact"), &KEEP, true);
    let good = measured::parse_csv(&csv).unwrap();
    let mut shifted = good.clone();
    let r = shifted
        .quantities
        .iter()
        .position(|q| q.json_path() == "turning_radius_cm")
        .unwrap();
    for row in &mut shifted.rows {
        if let Some(m) = row.values[r].as_mut() {
            m.value += 15.0;
        }
    }
    let free = ["soil.shear_lat.friction"];
    let ok = fit::fit(&t, &good, &free).unwrap();
    assert!(!ok.poor(), "χ²/ν {}", ok.reduced_chi2);
    let bad = fit::fit(&t, &shifted, &free).unwrap();
    assert!(bad.all_sigma);
    assert!(bad.poor(), "χ²/ν {}", bad.reduced_chi2);
    // It tried the other starts, and says so.
    assert_eq!(bad.starts, 1 + fit::OTHER_STARTS);
    assert!(bad.reason.contains("best of 5 starts"), "{}", bad.reason);
    assert_eq!(ok.starts, 1);
    assert!(
        bad.poor_words()
            .unwrap()
            .contains("far from the measurements")
    );
}

/// A parameter the data cannot see (the idler radius only draws the
/// vehicle) is named unidentified with an infinite standard error, not a
/// confident number; the others still fit.
#[test]
fn an_unidentifiable_parameter_is_reported() {
    let t = truth();
    let data = measured::parse_csv(&measured_subset(&sweep_csv(&t, "unid"), &KEEP, false)).unwrap();
    let start = set_parameter(&t, "soil.k1", 0.278 * 1.2).unwrap();
    let f = fit::fit(&start, &data, &["soil.k1", "vehicle.idler_radius_cm"]).unwrap();
    assert_eq!(f.unidentified, ["vehicle.idler_radius_cm"]);
    assert!(f.parameters[1].std_error.is_infinite());
    assert!((f.parameters[0].value - 0.278).abs() < 1e-4);
}

#[test]
fn bad_requests_say_why() {
    let t = truth();
    let data =
        measured::parse_csv("steering_ratio,outer_slip,turning_radius_cm\n1.6,0.2,60\n").unwrap();
    let e = fit::fit(&t, &data, &["soil.k9"]).unwrap_err().to_string();
    assert!(e.contains("soil.k9"), "{e}");
    let e = fit::fit(&t, &data, &[]).unwrap_err().to_string();
    assert!(e.contains("no parameter"), "{e}");
    let e = fit::fit(&t, &data, &["soil.k1", "soil.n1"])
        .unwrap_err()
        .to_string();
    assert!(e.contains("1 measured entries cannot fix 2"), "{e}");
    let e = fit::fit(&t, &data, &["operation.mode.OuterSlip"])
        .unwrap_err()
        .to_string();
    assert!(e.contains("given"), "{e}");
}

/// `trackturn fit` prints the JSON of the issue (converged, reason,
/// iterations, parameters with value/std_error/initial, correlation,
/// rmsd and r2 before/after, points) and writes the fitted preset.
#[test]
fn the_fit_command_prints_its_record_and_writes_the_preset() {
    let out_file =
        std::env::temp_dir().join(format!("trackturn_fitted_{}.ron", std::process::id()));
    let data = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/bulldozer_measurements.csv"
    );
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_trackturn"))
        .args([
            "fit",
            "--data",
            data,
            "--free",
            "soil.shear_lat.friction",
            "--format",
            "json",
        ])
        .args(["--write-preset", out_file.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["converged"], true);
    assert!(v["iterations"].as_u64().unwrap() > 0);
    assert_eq!(v["points"], 90);
    let p = &v["parameters"]["soil.shear_lat.friction"];
    let (value, se) = (
        p["value"].as_f64().unwrap(),
        p["std_error"].as_f64().unwrap(),
    );
    assert_eq!(p["initial"].as_f64(), Some(0.438));
    assert!(
        (value - 0.438).abs() < 3.0 * se && se < 0.01,
        "{value} ± {se}"
    );
    assert!((v["correlation"][0][0].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert_eq!(v["poor_fit"], false);
    assert!(v["reduced_chi2"].as_f64().unwrap() < 2.0);
    for q in ["turning_radius_cm", "inner_slip", "drawbar_pull_n"] {
        assert!(
            v["rmsd"][q]["before"].is_number() && v["rmsd"][q]["after"].is_number(),
            "{q}"
        );
        assert!(v["r2"][q]["after"].as_f64().unwrap() > 0.99, "{q}");
    }
    let written = preset::parse_preset(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    std::fs::remove_file(&out_file).ok();
    assert!((written.params.soil.shear_lat.friction - value).abs() < 1e-9);
    // A bad data file names its line and column and changes nothing.
    let bad = std::env::temp_dir().join(format!("trackturn_bad_{}.csv", std::process::id()));
    std::fs::write(
        &bad,
        "steering_ratio,outer_slip,turning_radius_cm\n1.6,0.2,x\n",
    )
    .unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_trackturn"))
        .args(["fit", "--data", bad.to_str().unwrap(), "--free", "soil.k1"])
        .output()
        .unwrap();
    std::fs::remove_file(&bad).ok();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("line 2, column 3"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
