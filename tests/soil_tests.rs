//! Reading a lab's plate-sinkage and shear test files (issue 23, item 1):
//! units in the column names, the plate's b and pressure from its size and
//! load, and an error naming the line and the column for each bad input.

use trackturn::measured::DataError;
use trackturn::soil_tests::{PlateShape, read_plates, read_shear};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-12)
}

#[test]
fn a_plate_file_in_mm_and_kpa_reads_in_cm_and_kpa() {
    let text = "# two plates, 5 and 10 cm wide\n\
                test,plate_width_mm,sinkage_mm,pressure_kpa\n\
                small,50,12.5,30\n\
                \n\
                large,100,20,41.5\n";
    let r = read_plates(text).unwrap();
    assert_eq!(r.len(), 2);
    assert_eq!(r[0].line, 3);
    assert_eq!(r[1].line, 5);
    assert_eq!(r[0].test.as_deref(), Some("small"));
    assert_eq!(r[0].shape, PlateShape::Rectangular);
    assert!(
        close(r[0].b_cm, 5.0) && close(r[0].sinkage_cm, 1.25) && close(r[0].pressure_kpa, 30.0)
    );
    assert!(close(r[1].b_cm, 10.0) && close(r[1].sinkage_cm, 2.0));
}

/// A circular plate's b is its radius, and a load on it a pressure over
/// its area: 100 N on a 10 cm plate is 100/(π·25) N/cm² = 12.732 kPa.
#[test]
fn a_load_on_a_circular_plate_is_a_pressure_on_its_area() {
    let r = read_plates("plate_diameter_cm,sinkage_in,load_n\n10,1,100\n").unwrap();
    assert_eq!(r[0].shape, PlateShape::Circular);
    assert!(close(r[0].b_cm, 5.0));
    assert!(close(r[0].sinkage_cm, 2.54));
    assert!(close(
        r[0].pressure_kpa,
        10.0 * 100.0 / (std::f64::consts::PI * 25.0)
    ));
}

/// A rectangular plate's area from its width and length, or a column;
/// US units: 1 lbf on 1 in² is 1 psi = 6.8947573 kPa.
#[test]
fn a_load_on_a_rectangular_plate_takes_its_area_from_its_sides_or_a_column() {
    let sides =
        read_plates("plate_width_in,plate_length_in,sinkage_mil,load_lbf\n1,2,500,2\n").unwrap();
    assert!(close(sides[0].b_cm, 2.54));
    assert!(close(sides[0].sinkage_cm, 1.27));
    assert!((sides[0].pressure_kpa - 6.894_757_3).abs() < 1e-6);
    let area =
        read_plates("plate_width_cm,plate_area_in2,sinkage_cm,load_kn\n5,10,1,0.1\n").unwrap();
    assert!(close(area[0].pressure_kpa, 10.0 * 100.0 / 64.516));
    let psf = read_plates("plate_width_cm,sinkage_cm,pressure_psf\n5,1,1000\n").unwrap();
    assert!((psf[0].pressure_kpa - 47.880_26).abs() < 1e-4);
}

#[test]
fn a_shear_file_reads_in_kpa_and_cm() {
    let text = "test,normal_stress_psi,shear_displacement_in,shear_stress_n_per_cm2\n\
                a,10,0.5,1.5\n";
    let r = read_shear(text).unwrap();
    assert_eq!(r[0].line, 2);
    assert_eq!(r[0].test.as_deref(), Some("a"));
    assert!((r[0].normal_stress_kpa - 68.947_573).abs() < 1e-5);
    assert!(close(r[0].shear_displacement_cm, 1.27));
    assert!(close(r[0].shear_stress_kpa, 15.0));
}

/// The header error's column and the words it must say.
fn header_err(e: DataError, column: usize, words: &str) {
    match e {
        DataError::Header { column: c, message } => {
            assert_eq!(c, column, "{message}");
            assert!(message.contains(words), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

/// The cell error's line and column and the words it must say.
fn cell_err(e: DataError, line: usize, column: usize, words: &str) {
    match e {
        DataError::Cell {
            line: l,
            column: c,
            message,
            ..
        } => {
            assert_eq!((l, c), (line, column), "{message}");
            assert!(message.contains(words), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_headers_name_the_column() {
    let e = |t: &str| read_plates(t).unwrap_err();
    header_err(
        e("plate_width_cm,depth_cm,pressure_kpa\n5,1,1\n"),
        2,
        "not a column of a plate test",
    );
    header_err(
        e("plate_width_cm,sinkage,pressure_kpa\n5,1,1\n"),
        2,
        "_mm, _cm, _m, _in, _mil",
    );
    header_err(
        e("plate_width_cm,sinkage_ft,pressure_kpa\n5,1,1\n"),
        2,
        "unit of sinkage",
    );
    header_err(
        e("plate_width_cm,plate_diameter_cm,sinkage_cm,pressure_kpa\n5,5,1,1\n"),
        2,
        "not both",
    );
    header_err(e("plate_width_cm,sinkage_cm\n5,1\n"), 1, "no pressure");
    header_err(
        e("plate_width_cm,sinkage_cm,load_n\n5,1,1\n"),
        3,
        "needs its area",
    );
    header_err(
        e("plate_width_cm,sinkage_cm,sinkage_mm,pressure_kpa\n5,1,1,1\n"),
        3,
        "given twice",
    );
    header_err(e("sinkage_cm,pressure_kpa\n1,1\n"), 1, "no plate size");
    header_err(
        read_shear("normal_stress_kpa,shear_stress_kpa\n1,1\n").unwrap_err(),
        1,
        "no shear_displacement",
    );
}

#[test]
fn bad_cells_name_the_line_and_the_column() {
    let e = |t: &str| read_plates(t).unwrap_err();
    cell_err(
        e("plate_width_cm,sinkage_cm,pressure_kpa\n5,1,1\n5,-1,2\n"),
        3,
        2,
        "at least 0",
    );
    cell_err(
        e("plate_width_cm,sinkage_cm,pressure_kpa\n0,1,1\n"),
        2,
        1,
        "above 0",
    );
    cell_err(
        e("plate_width_cm,sinkage_cm,pressure_kpa\n5,,1\n"),
        2,
        2,
        "empty",
    );
    cell_err(
        e("plate_width_cm,sinkage_cm,pressure_kpa\n5,x,1\n"),
        2,
        2,
        "not a number",
    );
    cell_err(
        e("plate_width_cm,sinkage_cm,pressure_kpa\n5,1\n"),
        2,
        3,
        "the header has 3",
    );
    cell_err(
        e("plate_width_cm,plate_length_cm,sinkage_cm,load_n\n5,4,1,10\n"),
        2,
        2,
        "smaller side",
    );
    cell_err(
        read_shear("normal_stress_kpa,shear_displacement_cm,shear_stress_kpa\n10,0.5,-2\n")
            .unwrap_err(),
        2,
        3,
        "at least 0",
    );
}

#[test]
fn an_empty_file_or_one_without_readings_is_refused() {
    assert!(matches!(
        read_plates("# nothing\n\n"),
        Err(DataError::File(_))
    ));
    assert!(matches!(
        read_plates("plate_width_cm,sinkage_cm,pressure_kpa\n# no readings\n"),
        Err(DataError::File(_))
    ));
}

// ---- The fits (issue 23, item 2) ----

use trackturn::soil_tests::{
    PlateReading, ShearReading, SoilFitError, Warning, fit_pressure_sinkage, fit_shear,
};

/// A fixed sequence of standard normal deviates (xorshift, Box–Muller).
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// Plate readings of Bekker's `p = (kc/b + kφ)·z^n` (SI, kPa) at plate
/// widths `bs_cm`, sinkages 0.5–5 cm, with noise of σ kPa.
fn plates(kc: f64, kphi: f64, n: f64, bs_cm: &[f64], sigma: f64) -> Vec<PlateReading> {
    let mut noise = Noise(12345);
    let mut out = Vec::new();
    for &b in bs_cm {
        for i in 1..=10 {
            let z_cm = 0.5 * i as f64;
            let p = (kc / (b / 100.0) + kphi) * (z_cm / 100.0).powf(n);
            out.push(PlateReading {
                line: out.len() + 2,
                test: None,
                shape: trackturn::soil_tests::PlateShape::Rectangular,
                b_cm: b,
                sinkage_cm: z_cm,
                pressure_kpa: p + sigma * noise.normal(),
            });
        }
    }
    out
}

/// Shear readings of `τ = (c + σ tan φ)(1 − e^(−j/K))` at normal stresses
/// `stresses`, displacements 0.25–6 cm, with noise of `sigma` kPa.
fn shears(c: f64, phi_deg: f64, k_cm: f64, stresses: &[f64], sigma: f64) -> Vec<ShearReading> {
    let mut noise = Noise(777);
    let mut out = Vec::new();
    for &s in stresses {
        for i in 1..=24 {
            let j = 0.25 * i as f64;
            let t = (c + s * phi_deg.to_radians().tan()) * (1.0 - (-j / k_cm).exp());
            out.push(ShearReading {
                line: out.len() + 2,
                test: None,
                normal_stress_kpa: s,
                shear_displacement_cm: j,
                shear_stress_kpa: t + sigma * noise.normal(),
            });
        }
    }
    out
}

fn within(c: trackturn::soil_tests::Constant, truth: f64, what: &str) {
    assert!(
        c.std_error.is_finite() && (c.value - truth).abs() <= 3.0 * c.std_error,
        "{what} = {} ± {}, made with {truth}",
        c.value,
        c.std_error
    );
}

/// LETE sand (Wong, Table 2.3: n 0.79, kc 102 kN/m^(n+1), kφ 5301
/// kN/m^(n+2)) on plates 5, 10 and 20 cm wide, σ 3 kPa.
#[test]
fn bekker_constants_come_back_from_three_plate_sizes() {
    let r = plates(102.0, 5301.0, 0.79, &[5.0, 10.0, 20.0], 3.0);
    let (f, warnings) = fit_pressure_sinkage(&r).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    within(f.kc, 102.0, "kc");
    within(f.kphi, 5301.0, "kφ");
    within(f.n, 0.79, "n");
    assert_eq!(f.readings, 30);
    assert!((f.rmsd_kpa - 3.0).abs() < 1.0, "rmsd {}", f.rmsd_kpa);
    for a in 0..3 {
        assert!((f.correlation[a][a] - 1.0).abs() < 1e-9);
        for b in 0..3 {
            assert!((f.correlation[a][b] - f.correlation[b][a]).abs() < 1e-9);
            assert!(f.correlation[a][b].abs() <= 1.0 + 1e-9);
        }
    }
    // n and kφ trade off strongly over one range of sinkage.
    assert!(f.correlation[1][2] > 0.9, "{:?}", f.correlation);
}

#[test]
fn one_plate_size_gives_k_for_that_width_and_says_so() {
    let r = plates(102.0, 5301.0, 0.79, &[10.0], 3.0);
    let (f, warnings) = fit_pressure_sinkage(&r).unwrap();
    assert_eq!(warnings, [Warning::OnePlateSize { b_cm: 10.0 }]);
    assert!(warnings[0].words().contains("cannot be told apart"));
    assert_eq!(f.kc.value, 0.0);
    assert!(f.kc.std_error.is_infinite());
    within(f.kphi, 102.0 / 0.1 + 5301.0, "k at 10 cm");
    within(f.n, 0.79, "n");
}

#[test]
fn a_negative_kc_is_reported() {
    let r = plates(-150.0, 8000.0, 0.8, &[5.0, 20.0], 2.0);
    let (f, warnings) = fit_pressure_sinkage(&r).unwrap();
    assert!(f.kc.value < 0.0);
    assert!(warnings.contains(&Warning::NegativeKc), "{warnings:?}");
    within(f.kc, -150.0, "kc");
}

/// Dry sand after Wong (c 1.04 kPa, φ 28°), K 1.2 cm, three normal
/// stresses, σ 0.2 kPa.
#[test]
fn shear_constants_come_back_from_three_normal_stresses() {
    let r = shears(1.04, 28.0, 1.2, &[10.0, 20.0, 40.0], 0.2);
    let (f, warnings) = fit_shear(&r).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    within(f.cohesion_kpa, 1.04, "c");
    within(f.friction_angle_deg, 28.0, "φ");
    within(f.shear_deformation_modulus_cm, 1.2, "K");
    assert_eq!((f.readings, f.readings_used), (72, 72));
}

#[test]
fn a_softening_curve_is_fitted_up_to_its_peak() {
    let mut r = shears(1.04, 28.0, 1.2, &[10.0, 20.0, 40.0], 0.1);
    // The 40 kPa curve falls by 20 % over its last six readings after a
    // peak at j = 4.5 cm.
    let top = r[17 + 48].shear_stress_kpa;
    for (k, x) in r[48 + 18..].iter_mut().enumerate() {
        x.shear_stress_kpa = top * (1.0 - 0.035 * (k + 1) as f64);
    }
    let (f, warnings) = fit_shear(&r).unwrap();
    assert_eq!(
        warnings,
        [Warning::Softening {
            test: "at 40 kPa".into(),
            dropped: 6
        }]
    );
    assert_eq!(f.readings_used, 72 - 6);
    within(f.friction_angle_deg, 28.0, "φ");
}

#[test]
fn one_normal_stress_fits_phi_alone_with_no_cohesion() {
    let r = shears(0.0, 30.0, 1.5, &[20.0], 0.1);
    let (f, warnings) = fit_shear(&r).unwrap();
    assert_eq!(warnings, [Warning::OneNormalStress]);
    assert_eq!(f.cohesion_kpa.value, 0.0);
    assert!(f.cohesion_kpa.std_error.is_infinite());
    within(f.friction_angle_deg, 30.0, "φ");
    within(f.shear_deformation_modulus_cm, 1.5, "K");
}

#[test]
fn too_few_readings_are_refused() {
    let r = plates(102.0, 5301.0, 0.79, &[5.0], 3.0);
    assert_eq!(
        fit_pressure_sinkage(&r[..2]),
        Err(SoilFitError::TooFewPlateReadings(2))
    );
    let s = shears(1.0, 28.0, 1.2, &[10.0], 0.1);
    assert_eq!(
        fit_shear(&s[..2]),
        Err(SoilFitError::TooFewShearReadings(2))
    );
}

// ---- Into the model's soil, and `trackturn soil-fit` (issue 23, item 3) ----

use trackturn::soil_tests::{Origin, soil_from_tests};

/// Hand-worked: k = kc/b + kφ = 102/0.1 + 5301 = 6321 kN/m^(n+2) for a
/// 10 cm track, k1 = 6321·10^(−1−2·0.79) N/cm^(2+n) = 6321·10^(−2.58)
/// = 16.57; c 1.3 kPa = 0.13 N/cm², tan 31.1° = 0.6032, a = 1/1.2 cm.
#[test]
fn the_tests_become_the_models_soil_for_the_track_width() {
    let plates = plates(102.0, 5301.0, 0.79, &[5.0, 10.0, 20.0], 0.0);
    let shear = shears(1.3, 31.1, 1.2, &[10.0, 20.0, 40.0], 0.0);
    let (ps, _) = fit_pressure_sinkage(&plates).unwrap();
    let (sh, _) = fit_shear(&shear).unwrap();
    let current = trackturn::preset::load_builtin_raw("model_bulldozer")
        .unwrap()
        .soil;
    let t = soil_from_tests(&current, 10.0, Some(&ps), Some(&sh));
    assert!(
        (t.soil.k1 - 6321.0 * 10f64.powf(-2.58)).abs() < 1e-6 * t.soil.k1,
        "{}",
        t.soil.k1
    );
    assert!((t.soil.n1 - 0.79).abs() < 1e-9);
    assert!((t.soil.shear_long.cohesion_n_per_cm2 - 0.13).abs() < 1e-9);
    assert!((t.soil.shear_long.friction - 31.1f64.to_radians().tan()).abs() < 1e-9);
    assert!((t.soil.shear_long.modulus_per_cm - 1.0 / 1.2).abs() < 1e-9);
    assert_eq!(t.soil.shear_lat, t.soil.shear_long);
    assert!((t.soil.friction_angle_deg - 31.1).abs() < 1e-7);
    assert_eq!((t.soil.k2, t.soil.n2), (current.k2, current.n2));
    assert_eq!(t.soil.slip_sinkage_long, current.slip_sinkage_long);
    let origin = |p: &str| t.fields.iter().find(|f| f.path == p).unwrap().origin;
    assert_eq!(origin("soil.k1"), Origin::Tests);
    assert_eq!(origin("soil.shear_lat.friction"), Origin::AsLongitudinal);
    assert_eq!(origin("soil.k2"), Origin::Kept);
    let words = t.assumptions().join(" ");
    assert!(
        words.contains("lateral shear set") && words.contains("k2, n2"),
        "{words}"
    );
    // Plates alone keep the shear sets.
    let only = soil_from_tests(&current, 10.0, Some(&ps), None);
    assert_eq!(only.soil.shear_long, current.shear_long);
    assert_eq!(
        only.fields
            .iter()
            .find(|f| f.path == "soil.shear_lat.friction")
            .unwrap()
            .origin,
        Origin::Kept
    );
}

fn soil_fit(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_trackturn"))
        .arg("soil-fit")
        .args(args)
        .output()
        .unwrap()
}

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The example files (synthetic LETE sand, their comments) give back the
/// constants that made them within 3σ, and the soil written is the
/// record's.
#[test]
fn the_soil_fit_command_prints_its_record_and_writes_the_soil() {
    let out = std::env::temp_dir().join(format!("trackturn_soil_{}.ron", std::process::id()));
    let o = soil_fit(&[
        "--plates",
        &data("lete_sand_plates.csv"),
        "--shear",
        &data("lete_sand_shear.csv"),
        "--format",
        "json",
        "--write-soil",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for (section, key, truth) in [
        ("pressure_sinkage", "kc", 102.0),
        ("pressure_sinkage", "kphi", 5301.0),
        ("pressure_sinkage", "n", 0.79),
        ("shear", "cohesion_kpa", 1.3),
        ("shear", "friction_angle_deg", 31.1),
        ("shear", "shear_deformation_modulus_cm", 1.2),
    ] {
        let c = &v[section][key];
        let (x, s) = (
            c["value"].as_f64().unwrap(),
            c["std_error"].as_f64().unwrap(),
        );
        assert!(
            (x - truth).abs() <= 3.0 * s,
            "{key} = {x} ± {s}, made with {truth}"
        );
    }
    assert_eq!(v["pressure_sinkage"]["readings"], 30);
    assert_eq!(v["soil_origin"]["soil.k2"], "kept");
    assert!(
        v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("lateral"))
    );
    let written: trackturn::preset::RawSoil =
        ron::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let _ = std::fs::remove_file(&out);
    assert_eq!(serde_json::to_value(&written).unwrap(), v["soil"]);
}

#[test]
fn a_bad_test_file_or_none_is_refused() {
    let bad = std::env::temp_dir().join(format!("trackturn_bad_plates_{}.csv", std::process::id()));
    std::fs::write(&bad, "plate_width_cm,sinkage_ft,pressure_kpa\n5,1,1\n").unwrap();
    let o = soil_fit(&["--plates", bad.to_str().unwrap()]);
    let _ = std::fs::remove_file(&bad);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("line 1, column 2") && err.contains("unit of sinkage"),
        "{err}"
    );
    let none = soil_fit(&[]);
    assert_eq!(none.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&none.stderr).contains("--plates"));
}
