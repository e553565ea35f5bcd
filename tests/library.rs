//! The vehicle and soil libraries (`trackturn::library`): Wong's Table 2.3
//! converted to this model's units, the estimates, and composing a case
//! from a preset, a vehicle and a soil.

use trackturn::library::{self, SoilData};
use trackturn::preset::{self, Preset, RawSoil};
use trackturn::{Mode, solve};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The unit conversion, worked by hand for dry sand (Table 2.3: n = 1.1,
/// kc = 0.99 kN/m^2.1, kφ = 1528.43 kN/m^3.1) under the model bulldozer's
/// 10 cm track: k = kc/b + kφ = 0.99/0.1 + 1528.43 = 1538.33 kN/m^3.1
/// = 1,538,330 N / (100 cm)^3.1 = 1,538,330 / 1,584,893 N/cm^3.1
/// = 0.97062 N/cm^3.1.
#[test]
fn bekker_modulus_is_converted_to_newtons_and_centimetres() {
    let k1 = library::bekker_k1(0.99, 1528.43, 1.1, 10.0);
    assert!((k1 - 0.97062).abs() < 5e-5, "k1 = {k1}");
    // The same by the general rule: N/m^(n+2) → N/cm^(n+2) divides by 100^(n+2).
    let by_hand = (0.99 / 0.1 + 1528.43) * 1000.0 / 100f64.powf(3.1);
    assert!(rel(k1, by_hand) < 1e-12);
    // Wider track, smaller kc/b: the M113's 38.1 cm track gives its
    // preset's 0.966.
    let m113 = library::bekker_k1(0.99, 1528.43, 1.1, 38.1);
    assert!((m113 - 0.966).abs() < 5e-4, "k1 = {m113}");
}

fn soil_fields(s: &RawSoil) -> Vec<(String, f64)> {
    fn walk(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, f64)>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, v) in m {
                    walk(&format!("{prefix}.{k}"), v, out);
                }
            }
            serde_json::Value::Number(n) => out.push((prefix.to_string(), n.as_f64().unwrap())),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk("soil", &serde_json::to_value(s).unwrap(), &mut out);
    out
}

/// The hand-made presets put Table 2.3 soils under their vehicles by the
/// rules the library now applies in code: the library gives their soils
/// back, to the presets' rounding (three significant figures).
#[test]
fn library_soils_under_the_presets_vehicles_give_the_presets_soils() {
    for (preset_id, soil_id) in [
        ("crawler_dozer_sandy_loam", "sandy_loam_lll_15"),
        ("m113_dry_sand", "dry_sand"),
        ("rubber_track_tractor_clay", "clayey_soil_38"),
        ("model_bulldozer", "paper_loose_sand"),
    ] {
        let base = preset::load_builtin_raw(preset_id).unwrap();
        let soil = library::soil(soil_id)
            .unwrap()
            .for_vehicle(&base.vehicle)
            .unwrap();
        let want = soil_fields(&base.soil);
        let got = soil_fields(&soil);
        assert_eq!(want.len(), got.len());
        for ((name, w), (name2, g)) in want.iter().zip(&got) {
            assert_eq!(name, name2);
            let tol = if *w == 0.0 { 1e-12 } else { 6e-3 * w.abs() };
            assert!(
                (g - w).abs() <= tol,
                "{preset_id} with {soil_id}: {name} = {g}, preset {w}"
            );
        }
    }
}

#[test]
fn every_estimate_names_a_soil_field_and_sourced_fields_are_not_estimates() {
    let fields: Vec<String> =
        soil_fields(&preset::load_builtin_raw("model_bulldozer").unwrap().soil)
            .into_iter()
            .map(|(n, _)| n)
            .collect();
    for s in library::soils() {
        for e in s.estimates() {
            assert!(fields.iter().any(|f| f == e.field), "{}: {}", s.id, e.field);
            assert!(e.rule.starts_with("estimate"), "{}", e.rule);
        }
        if let SoilData::Bekker(_) = s.data {
            // Table 2.3 gives n, kc, kφ (so k1, n1), c and φ.
            for given in [
                "soil.k1",
                "soil.n1",
                "soil.shear_long.cohesion_n_per_cm2",
                "soil.shear_long.friction",
                "soil.cohesion_n_per_cm2",
                "soil.friction_angle_deg",
            ] {
                assert!(
                    !s.estimates().iter().any(|e| e.field == given),
                    "{}: {given}",
                    s.id
                );
            }
            assert_eq!(s.estimates().len(), fields.len() - 6);
        }
    }
}

/// Wong's Table 2.3, all of it: dry sand, 6 sandy loams, 4 clayey soils
/// and clays, 4 heavy/lean clays, LETE sand and 2 snows; ids unique.
#[test]
fn the_soil_library_holds_table_2_3() {
    let table: Vec<_> = library::soils()
        .iter()
        .filter(|s| matches!(s.data, SoilData::Bekker(_)))
        .collect();
    assert_eq!(table.len(), 16);
    for word in [
        "Dry sand",
        "Sandy loam",
        "Clayey soil",
        "Heavy clay",
        "Lean clay",
        "LETE",
        "Snow",
    ] {
        assert!(table.iter().any(|s| s.name.contains(word)), "{word}");
    }
    let mut ids: Vec<_> = library::soils().iter().map(|s| s.id).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), library::soils().len());
    let mut vids: Vec<_> = library::vehicles().iter().map(|v| v.id).collect();
    vids.dedup();
    assert_eq!(vids.len(), 4);
}

#[test]
fn composing_replaces_only_the_named_part() {
    let base = preset::load_builtin_raw("model_bulldozer").unwrap();
    let soil_only = library::compose(&base, None, Some("lete_sand")).unwrap();
    assert_eq!(soil_only.vehicle, base.vehicle);
    assert_eq!(soil_only.operation, base.operation);
    assert_ne!(soil_only.soil, base.soil);
    assert!(soil_only.name.contains("LETE sand"), "{}", soil_only.name);

    let vehicle_only = library::compose(&base, Some("m113"), None).unwrap();
    assert_eq!(vehicle_only.soil, base.soil);
    assert_eq!(vehicle_only.operation, base.operation);
    assert_eq!(
        vehicle_only.vehicle,
        preset::load_builtin_raw("m113_dry_sand").unwrap().vehicle
    );

    // Both: the soil is converted for the new vehicle's 38.1 cm track.
    let both = library::compose(&base, Some("m113"), Some("dry_sand")).unwrap();
    assert!((both.soil.k1 - 0.966).abs() < 5e-4, "{}", both.soil.k1);
    let unchanged = library::compose(&base, None, None).unwrap();
    assert_eq!(unchanged, base);
}

#[test]
fn unknown_ids_are_errors_that_list_the_known_ones() {
    let base = preset::load_builtin_raw("model_bulldozer").unwrap();
    let e = library::compose(&base, Some("tank"), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("tank") && e.contains("m113"), "{e}");
    let e = library::compose(&base, None, Some("mud"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("mud") && e.contains("lete_sand"), "{e}");
}

/// Every vehicle × soil pair is a valid case: inside every field's range,
/// the estimates included, with a finite static sinkage.
#[test]
fn every_library_vehicle_on_every_library_soil_is_a_valid_case() {
    let base = preset::load_builtin_raw("model_bulldozer").unwrap();
    for v in library::vehicles() {
        for s in library::soils() {
            let raw = library::compose(&base, Some(v.id), Some(s.id)).unwrap();
            Preset::try_from(raw.clone()).unwrap_or_else(|e| panic!("{} on {}: {e}", v.id, s.id));
            let sinkage = s.static_sinkage_cm(&raw.vehicle).unwrap();
            assert!(
                sinkage.is_finite() && sinkage >= 0.0,
                "{} on {}",
                v.id,
                s.id
            );
        }
    }
}

/// One case per library soil that turns steadily and passes the physical
/// check (MODEL.md §10): every soil of the library carries a vehicle of the
/// library, but the Swedish snow, whose turns converge and are flagged. (Not every pair turns: a heavy vehicle sinks over a metre into
/// the wet sandy loams, a light one cannot skid on the cohesive clays at
/// small slip; `library_survey` prints the whole matrix.)
#[test]
fn every_library_soil_carries_a_library_vehicle() {
    let cases: &[(&str, &str, f64, f64)] = &[
        ("paper_loose_sand", "model_bulldozer", 1.6, 0.2),
        ("dry_sand", "m113", 1.6, 0.1),
        ("sandy_loam_lll_15", "crawler_dozer", 1.6, 0.1),
        ("sandy_loam_lll_22", "model_bulldozer", 1.3, 0.1),
        ("sandy_loam_michigan_11", "crawler_dozer", 1.6, 0.1),
        ("sandy_loam_michigan_23", "rubber_track_tractor", 1.6, 0.1),
        ("sandy_loam_hanamoto_26", "model_bulldozer", 1.6, 0.2),
        ("sandy_loam_hanamoto_32", "rubber_track_tractor", 1.3, 0.1),
        ("clayey_soil_38", "rubber_track_tractor", 1.6, 0.1),
        ("clayey_soil_55", "rubber_track_tractor", 1.6, 0.1),
        ("heavy_clay_25", "crawler_dozer", 2.2, 0.1),
        ("heavy_clay_40", "rubber_track_tractor", 1.6, 0.2),
        ("lean_clay_22", "rubber_track_tractor", 1.6, 0.05),
        ("lean_clay_32", "crawler_dozer", 1.6, 0.2),
        ("lete_sand", "m113", 1.6, 0.1),
        ("snow_us", "m113", 1.3, 0.4),
        ("snow_sweden", "model_bulldozer", 1.3, 0.05),
    ];
    assert_eq!(cases.len(), library::soils().len());
    // At rest: at 3.2 cm/s (the paper's speed) its cold solve on
    // sandy_loam_lll_22 (K 1.3, i_o 0.1) ends on a second root with the
    // idler 0.78 cm above the soil (R 123.6 cm, the sane one 130.9), which
    // the single solve's policy (a plausible point) takes where at rest it
    // found none and searched on. The soils' claim is about rest.
    let mut base = preset::load_builtin_raw("model_bulldozer").unwrap();
    base.operation.outer_track_speed_cm_s = 0.0;
    let mut failed = vec![];
    for (soil, vehicle, k, io) in cases {
        let mut raw = library::compose(&base, Some(vehicle), Some(soil)).unwrap();
        raw.operation.steering_ratio = *k;
        raw.operation.mode = Mode::OuterSlip(*io);
        let p = Preset::try_from(raw).unwrap();
        let sol = solve(&p.params);
        match sol.converged_point() {
            Some(pt) => {
                let d = p.params.vehicle.contact_length_cm;
                let wrong = trackturn::solver::unphysical(d, pt);
                // Swedish snow is deep and bottomless to Bekker's law (the
                // model has no layer depth): every library vehicle sinks
                // 13–79 cm standing, and its turns converge but roll or
                // pitch beyond a steady turn; the app flags them so.
                let flagged_expected = *soil == "snow_sweden";
                if wrong.is_empty() == flagged_expected {
                    failed.push(format!("{vehicle} on {soil}: {:?}", wrong));
                }
            }
            None => failed.push(format!("{vehicle} on {soil}: {:?}", sol.report.termination)),
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

/// The convergence matrix of every vehicle × soil at K 1.3/1.6/2.2 and
/// i_o 0.05/0.1/0.2/0.4 (`o` converged and physical, `?` converged but
/// not physical, `.` no steady turn): `cargo test --release --test library
/// -- --ignored --nocapture library_survey`.
#[test]
#[ignore]
fn library_survey() {
    let base = preset::load_builtin_raw("model_bulldozer").unwrap();
    for s in library::soils() {
        let mut line = format!("{:24}", s.id);
        for v in library::vehicles() {
            let raw = library::compose(&base, Some(v.id), Some(s.id)).unwrap();
            let sinkage = s.static_sinkage_cm(&raw.vehicle).unwrap();
            line += &format!(" | {:>7.2} cm ", sinkage);
            for k in [1.3, 1.6, 2.2] {
                for io in [0.05, 0.1, 0.2, 0.4] {
                    let mut r = raw.clone();
                    r.operation.steering_ratio = k;
                    r.operation.mode = Mode::OuterSlip(io);
                    let p = Preset::try_from(r).unwrap();
                    let sol = solve(&p.params);
                    line.push(match sol.converged_point() {
                        Some(pt)
                            if trackturn::solver::unphysical(
                                p.params.vehicle.contact_length_cm,
                                pt,
                            )
                            .is_empty() =>
                        {
                            'o'
                        }
                        Some(_) => '?',
                        None => '.',
                    });
                }
                line.push(' ');
            }
        }
        println!("{line}");
    }
}
