//! Tests of `trackturn::preset`: built-in presets load and validate, the
//! model bulldozer is the paper's Table 1, malformed RON is a `Parse` error at
//! the right line and column, every out-of-range value is an `Invalid` error
//! naming its field path and value, and presets round-trip through RON.
//!
//! The error cases are tables (in the style of ripgrep's tests): each row
//! edits the model bulldozer's source by one textual replacement and states
//! the error it must give.

use std::collections::BTreeSet;

use trackturn::params::{
    Closure, Mode, Operation, Params, ShearSet, SlipSinkageSet, Soil, Vehicle,
};
use trackturn::preset::{
    BuiltinPreset, DEFAULT_PRESET, Preset, PresetError, RawPreset, builtin, builtin_ids,
    load_builtin, parse_preset, to_ron_string,
};

/// The model bulldozer's RON source.
fn model_source() -> &'static str {
    builtin()
        .iter()
        .find(|b| b.id == "model_bulldozer")
        .expect("model_bulldozer is built in")
        .source
}

/// The model bulldozer's source with `from` (which must occur exactly once)
/// replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    let src = model_source();
    assert_eq!(
        src.matches(from).count(),
        1,
        "`{from}` must occur exactly once in model_bulldozer.ron"
    );
    src.replacen(from, to, 1)
}

/// 1-based (line, column) of the first occurrence of `needle` in `text`.
fn position_of(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).expect("needle present");
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap().chars().count() + 1;
    (line, column)
}

/// Table 1 of Thai & Muro (1999), as in MODEL.md §2, with the bulldozing
/// choice γ = 0.015, c = 0, φ = 35° and the operating point K = 1.6, α = 0,
/// i_o = 0.2, full closure, 100 sections.
fn table1() -> Params {
    Params {
        vehicle: Vehicle {
            weight_n: 582.0,
            contact_length_cm: 33.0,
            track_width_cm: 10.0,
            track_gauge_cm: 23.0,
            cg_height_cm: 15.0,
            cg_offset_cm: 0.0,
            hitch_height_cm: 15.0,
            hitch_distance_cm: 26.0,
            road_roller_x_cm: vec![6.0, 0.0, -6.0],
            max_track_deflection_cm: 1.0,
            track_tension_n: 98.1,
            idler_radius_cm: 5.4,
            sprocket_radius_cm: 5.4,
            road_roller_radius_cm: 1.9,
        },
        soil: Soil {
            k1: 0.278,
            n1: 2.66,
            k2: 3.69,
            n2: 0.515,
            shear_long: ShearSet {
                cohesion_n_per_cm2: 0.0,
                friction: 0.738,
                modulus_per_cm: 0.141,
            },
            shear_lat: ShearSet {
                cohesion_n_per_cm2: 0.0,
                friction: 0.438,
                modulus_per_cm: 0.094,
            },
            slip_sinkage_long: SlipSinkageSet {
                c0: 0.386,
                c1: 0.573,
                c2: 0.601,
            },
            slip_sinkage_lat: SlipSinkageSet {
                c0: 0.149,
                c1: 0.750,
                c2: 0.975,
            },
            unit_weight_n_per_cm3: 0.015,
            cohesion_n_per_cm2: 0.0,
            friction_angle_rad: 35.0_f64.to_radians(),
        },
        operation: Operation {
            steering_ratio: 1.6,
            traction_angle_rad: 0.0,
            mode: Mode::OuterSlip(0.2),
            closure: Closure::Full,
            sections: 100,
            // The paper's model ran at 3.2 cm/s (MODEL.md §8a).
            outer_track_speed_cm_s: 3.2,
        },
    }
}

/// Asserts two JSON trees are equal, numbers within a relative 1e-12.
fn assert_close_json(a: &serde_json::Value, b: &serde_json::Value, path: &str) {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let tol = 1e-12 * x.abs().max(y.abs()).max(1.0);
            assert!((x - y).abs() <= tol, "{path}: {x} != {y}");
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: lengths differ");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                assert_close_json(u, v, &format!("{path}[{i}]"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            let kx: BTreeSet<_> = x.keys().collect();
            let ky: BTreeSet<_> = y.keys().collect();
            assert_eq!(kx, ky, "{path}: keys differ");
            for (k, u) in x {
                assert_close_json(u, &y[k], &format!("{path}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

fn assert_params_close(a: &Params, b: &Params) {
    let a = serde_json::to_value(a).unwrap();
    let b = serde_json::to_value(b).unwrap();
    assert_close_json(&a, &b, "params");
}

// ---------------------------------------------------------------------------
// Built-in presets
// ---------------------------------------------------------------------------

#[test]
fn every_builtin_loads_and_validates() {
    assert!(
        builtin().len() >= 4,
        "the model bulldozer and three real presets"
    );
    for b in builtin() {
        let p = b
            .load()
            .unwrap_or_else(|e| panic!("built-in preset `{}`: {e}", b.id));
        assert!(!p.name.is_empty(), "{}: empty name", b.id);
        assert!(!p.description.is_empty(), "{}: empty description", b.id);
        assert_eq!(load_builtin(b.id).unwrap(), p, "{}", b.id);
        assert!(
            b.source.trim_start().starts_with("//"),
            "{}: must start with a // comment header",
            b.id
        );
    }
}

#[test]
fn builtin_ids_are_the_preset_file_stems() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
    let on_disk: BTreeSet<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .map(|p| p.file_stem().unwrap().to_str().unwrap().to_string())
        .collect();
    let built_in: BTreeSet<String> = builtin_ids().map(str::to_string).collect();
    assert_eq!(
        on_disk, built_in,
        "every presets/*.ron is built in, and only those"
    );
    assert_eq!(builtin_ids().count(), built_in.len(), "ids are unique");
    for b in builtin() {
        let text = std::fs::read_to_string(dir.join(format!("{}.ron", b.id))).unwrap();
        assert_eq!(text, b.source, "{}: embedded source is the file", b.id);
    }
}

#[test]
fn default_preset_is_the_first_builtin() {
    assert_eq!(builtin_ids().next(), Some(DEFAULT_PRESET));
    assert!(load_builtin(DEFAULT_PRESET).is_ok());
}

#[test]
fn builtin_static_sinkage_is_a_few_cm() {
    // MODEL.md C4: (W/(2·B·D·k1))^(1/n1). Physically sensible presets sink
    // millimetres to centimetres, not metres.
    for b in builtin() {
        let p = b.load().unwrap().params;
        let (v, s) = (&p.vehicle, &p.soil);
        let sinkage =
            (v.weight_n / (2.0 * v.track_width_cm * v.contact_length_cm * s.k1)).powf(1.0 / s.n1);
        assert!(
            (0.1..10.0).contains(&sinkage),
            "{}: static sinkage {sinkage} cm",
            b.id
        );
        let k = p.operation.steering_ratio;
        assert!((1.0..=3.5).contains(&k), "{}: K = {k}", b.id);
    }
}

#[test]
fn model_bulldozer_is_table_1_field_by_field() {
    let p = load_builtin("model_bulldozer").unwrap();
    let want = table1();
    let (v, w) = (&p.params.vehicle, &want.vehicle);
    assert_eq!(v.weight_n, w.weight_n, "W");
    assert_eq!(v.contact_length_cm, w.contact_length_cm, "D");
    assert_eq!(v.track_width_cm, w.track_width_cm, "B");
    assert_eq!(v.track_gauge_cm, w.track_gauge_cm, "C");
    assert_eq!(v.cg_height_cm, w.cg_height_cm, "Hg");
    assert_eq!(v.cg_offset_cm, w.cg_offset_cm, "x_g");
    assert_eq!(v.hitch_height_cm, w.hitch_height_cm, "Hdp");
    assert_eq!(v.hitch_distance_cm, w.hitch_distance_cm, "Ldp");
    assert_eq!(v.road_roller_x_cm, w.road_roller_x_cm, "X");
    assert_eq!(v.max_track_deflection_cm, w.max_track_deflection_cm, "δmax");
    assert_eq!(v.track_tension_n, w.track_tension_n, "H0");
    assert_eq!(v.idler_radius_cm, w.idler_radius_cm, "idler radius");
    assert_eq!(
        v.sprocket_radius_cm, w.sprocket_radius_cm,
        "sprocket radius"
    );
    assert_eq!(
        v.road_roller_radius_cm, w.road_roller_radius_cm,
        "roller radius"
    );
    let (s, t) = (&p.params.soil, &want.soil);
    assert_eq!(
        (s.k1, s.n1, s.k2, s.n2),
        (t.k1, t.n1, t.k2, t.n2),
        "k1 n1 k2 n2"
    );
    assert_eq!(s.shear_long, t.shear_long, "mcL mrL aL");
    assert_eq!(s.shear_lat, t.shear_lat, "mcT mrT aT");
    assert_eq!(s.slip_sinkage_long, t.slip_sinkage_long, "c0L c1L c2L");
    assert_eq!(s.slip_sinkage_lat, t.slip_sinkage_lat, "c0T c1T c2T");
    assert_eq!(s.unit_weight_n_per_cm3, t.unit_weight_n_per_cm3, "γ");
    assert_eq!(s.cohesion_n_per_cm2, t.cohesion_n_per_cm2, "c");
    assert_eq!(s.friction_angle_rad, t.friction_angle_rad, "φ");
    assert_eq!(p.params.operation, want.operation, "operation");
    // And the whole thing, so that no field is forgotten above.
    assert_eq!(p.params, want);
}

#[test]
fn unknown_builtin_id_lists_the_known_ids() {
    let e = load_builtin("t-34_mud").unwrap_err();
    match &e {
        PresetError::UnknownBuiltin { id, known } => {
            assert_eq!(id, "t-34_mud");
            assert_eq!(
                known.clone(),
                builtin_ids().map(str::to_string).collect::<Vec<_>>()
            );
        }
        other => panic!("expected UnknownBuiltin, got {other:?}"),
    }
    let msg = e.to_string();
    assert!(msg.contains("t-34_mud"), "{msg}");
    for id in builtin_ids() {
        assert!(msg.contains(id), "{msg} lists {id}");
    }
}

// ---------------------------------------------------------------------------
// Defaults
// ---------------------------------------------------------------------------

#[test]
fn optional_fields_take_their_defaults() {
    let src = model_source()
        .replacen("        cg_offset_cm: 0.0,", "", 1)
        .replacen("        closure: Full,", "", 1)
        .replacen("        sections: 100,", "", 1);
    assert!(!src.contains("cg_offset_cm") && !src.contains("closure:"));
    let p = parse_preset(&src).unwrap();
    assert_eq!(p.params, table1());
}

#[test]
fn paper_closure_and_drawbar_pull_mode_parse() {
    let src = edited("closure: Full", "closure: Paper").replacen(
        "OuterSlip(0.2)",
        "DrawbarPull(-98.1)",
        1,
    );
    let op = parse_preset(&src).unwrap().params.operation;
    assert_eq!(op.closure, Closure::Paper);
    assert_eq!(op.mode, Mode::DrawbarPull(-98.1));
    // Integers are accepted where a float is expected.
    let src = edited("OuterSlip(0.2)", "DrawbarPull(0)");
    let op = parse_preset(&src).unwrap().params.operation;
    assert_eq!(op.mode, Mode::DrawbarPull(0.0));
}

#[test]
fn angles_are_degrees_in_the_file_and_radians_in_params() {
    let src = edited("traction_angle_deg: 0.0", "traction_angle_deg: -30.0");
    let p = parse_preset(&src).unwrap().params;
    assert!((p.operation.traction_angle_rad + std::f64::consts::PI / 6.0).abs() < 1e-15);
    assert!((p.soil.friction_angle_rad - 35.0_f64.to_radians()).abs() < 1e-15);
}

// ---------------------------------------------------------------------------
// Parse errors
// ---------------------------------------------------------------------------

/// One malformed-RON case: the edit, the text at which ron must report the
/// error (its position is computed in the edited source), and a fragment of
/// the message.
struct ParseCase {
    what: &'static str,
    from: &'static str,
    to: &'static str,
    at: &'static str,
    message: &'static str,
}

const PARSE_CASES: &[ParseCase] = &[
    ParseCase {
        what: "unknown field in soil",
        from: "friction_angle_deg: 35.0,",
        to: "friction_angle_deg: 35.0, bogus: 1.0,",
        at: "bogus",
        message: "bogus",
    },
    ParseCase {
        what: "unknown field in vehicle",
        from: "        weight_n: 582.0,",
        to: "        weight_kg: 59.3,",
        at: "weight_kg",
        message: "weight_kg",
    },
    ParseCase {
        what: "unknown top-level field",
        from: "    operation: (",
        to: "    owner: \"me\",\n    operation: (",
        at: "owner",
        message: "owner",
    },
    ParseCase {
        what: "missing comma",
        from: "weight_n: 582.0,",
        to: "weight_n: 582.0",
        at: "contact_length_cm",
        message: "comma",
    },
    ParseCase {
        what: "string where a number is expected",
        from: "weight_n: 582.0,",
        to: "weight_n: \"heavy\",",
        // ron reports a type error at the position right after the colon.
        at: " \"heavy\"",
        message: "float",
    },
    ParseCase {
        what: "unknown mode variant",
        from: "OuterSlip(0.2)",
        to: "OuterSlp(0.2)",
        at: "OuterSlp",
        message: "OuterSlp",
    },
    ParseCase {
        what: "unknown closure",
        from: "closure: Full",
        to: "closure: Exact",
        at: "Exact",
        message: "Exact",
    },
    ParseCase {
        what: "negative sections",
        from: "sections: 100",
        to: "sections: -1",
        // ron reports an out-of-bounds integer after its sign.
        at: "1,                 // MODEL.md §2 default",
        message: "",
    },
    ParseCase {
        what: "missing field (reported at the closing parenthesis)",
        from: "        track_tension_n: 98.1,         // H0, Table 1\n",
        to: "",
        at: "),\n    soil",
        message: "track_tension_n",
    },
];

#[test]
fn malformed_ron_gives_parse_errors_at_the_right_place() {
    for case in PARSE_CASES {
        let src = edited(case.from, case.to);
        let (want_line, want_col) = position_of(&src, case.at);
        match parse_preset(&src) {
            Err(PresetError::Parse {
                line,
                column,
                message,
            }) => {
                assert_eq!(
                    (line, column),
                    (want_line, want_col),
                    "{}: reported at the wrong place ({message})",
                    case.what
                );
                assert!(
                    message.contains(case.message),
                    "{}: message `{message}` lacks `{}`",
                    case.what,
                    case.message
                );
                let shown = parse_preset(&src).unwrap_err().to_string();
                assert!(
                    shown.contains(&format!("line {line}, column {column}")),
                    "{}: {shown}",
                    case.what
                );
            }
            other => panic!("{}: expected a parse error, got {other:?}", case.what),
        }
    }
}

#[test]
fn parse_errors_in_small_texts() {
    let cases: &[(&str, usize, usize)] = &[
        ("", 1, 1),
        // Type errors are reported right after the colon, before any space.
        ("(\n  name: 3,\n)", 2, 8),
        ("(\n  name:    3,\n)", 2, 8),
        ("(\n  name: \"x\",\n  descriptio: \"y\",\n)", 3, 3),
    ];
    for &(text, line, column) in cases {
        match parse_preset(text) {
            Err(PresetError::Parse {
                line: l, column: c, ..
            }) => assert_eq!((l, c), (line, column), "{text:?}"),
            other => panic!("{text:?}: expected a parse error, got {other:?}"),
        }
    }
}

// ---------------------------------------------------------------------------
// Out-of-range values
// ---------------------------------------------------------------------------

/// One invalid-value case: the edit, the field path that must be named, the
/// value as it must be reported (`"NaN"` for NaN) and a fragment of the rule.
struct InvalidCase {
    from: &'static str,
    to: &'static str,
    field: &'static str,
    value: &'static str,
    allowed: &'static str,
}

const fn case(
    from: &'static str,
    to: &'static str,
    field: &'static str,
    value: &'static str,
    allowed: &'static str,
) -> InvalidCase {
    InvalidCase {
        from,
        to,
        field,
        value,
        allowed,
    }
}

#[rustfmt::skip]
const INVALID_CASES: &[InvalidCase] = &[
    // Vehicle.
    case("weight_n: 582.0", "weight_n: -5", "vehicle.weight_n", "-5", "must be in ["),
    case("weight_n: 582.0", "weight_n: 0.0", "vehicle.weight_n", "0", "must be in ["),
    case("weight_n: 582.0", "weight_n: NaN", "vehicle.weight_n", "NaN", "finite"),
    case("weight_n: 582.0", "weight_n: inf", "vehicle.weight_n", "inf", "finite"),
    case("contact_length_cm: 33.0", "contact_length_cm: 0.0", "vehicle.contact_length_cm", "0", "must be in ["),
    case("track_width_cm: 10.0", "track_width_cm: -10.0", "vehicle.track_width_cm", "-10", "must be in ["),
    case("track_gauge_cm: 23.0", "track_gauge_cm: 8.0", "vehicle.track_gauge_cm", "8", "overlap"),
    case("track_gauge_cm: 23.0", "track_gauge_cm: 10.0", "vehicle.track_gauge_cm", "10", "track_width_cm"),
    case("cg_height_cm: 15.0", "cg_height_cm: -1.0", "vehicle.cg_height_cm", "-1", "must be in ["),
    case("cg_offset_cm: 0.0", "cg_offset_cm: 16.5", "vehicle.cg_offset_cm", "16.5", "D/2"),
    case("cg_offset_cm: 0.0", "cg_offset_cm: -20.0", "vehicle.cg_offset_cm", "-20", "D/2"),
    case("hitch_height_cm: 15.0", "hitch_height_cm: -2.0", "vehicle.hitch_height_cm", "-2", "must be in ["),
    case("hitch_distance_cm: 26.0", "hitch_distance_cm: -26.0", "vehicle.hitch_distance_cm", "-26", "must be in ["),
    case("[6.0, 0.0, -6.0]", "[6.0, 0.0, -17.0]", "vehicle.road_roller_x_cm[2]", "-17", "inside the contact"),
    case("[6.0, 0.0, -6.0]", "[16.5, 0.0, -6.0]", "vehicle.road_roller_x_cm[0]", "16.5", "inside the contact"),
    case("[6.0, 0.0, -6.0]", "[6.0, 6.0, -6.0]", "vehicle.road_roller_x_cm[1]", "6", "decreasing"),
    case("[6.0, 0.0, -6.0]", "[0.0, 6.0, -6.0]", "vehicle.road_roller_x_cm[1]", "6", "decreasing"),
    case("[6.0, 0.0, -6.0]", "[6.0, NaN, -6.0]", "vehicle.road_roller_x_cm[1]", "NaN", "finite"),
    case("max_track_deflection_cm: 1.0", "max_track_deflection_cm: -0.5", "vehicle.max_track_deflection_cm", "-0.5", "must be in ["),
    case("track_tension_n: 98.1", "track_tension_n: 0.0", "vehicle.track_tension_n", "0", "must be in ["),
    case("idler_radius_cm: 5.4", "idler_radius_cm: 0.0", "vehicle.idler_radius_cm", "0", "must be in ["),
    case("sprocket_radius_cm: 5.4", "sprocket_radius_cm: -5.4", "vehicle.sprocket_radius_cm", "-5.4", "must be in ["),
    case("road_roller_radius_cm: 1.9", "road_roller_radius_cm: 0.0", "vehicle.road_roller_radius_cm", "0", "must be in ["),
    // Soil.
    case("k1: 0.278", "k1: 0.0", "soil.k1", "0", "must be in ["),
    case("k1: 0.278", "k1: inf", "soil.k1", "inf", "finite"),
    case("k1: 0.278", "k1: 1e5", "soil.k1", "100000", "[0.0001, 10000] N/cm^(2+n1)"),
    case("c1: 0.573", "c1: 1e10", "soil.slip_sinkage_long.c1", "10000000000", "[0, 3]"),
    case("contact_length_cm: 33.0", "contact_length_cm: 1e6", "vehicle.contact_length_cm", "1000000", "[1, 2000] cm"),
    case("n1: 2.66", "n1: 0.0", "soil.n1", "0", "must be in ["),
    case("n1: 2.66", "n1: -1.0", "soil.n1", "-1", "must be in ["),
    case("k2: 3.69", "k2: -3.69", "soil.k2", "-3.69", "must be in ["),
    case("n2: 0.515", "n2: 0.0", "soil.n2", "0", "must be in ["),
    case("cohesion_n_per_cm2: 0.0, friction: 0.738", "cohesion_n_per_cm2: -0.1, friction: 0.738", "soil.shear_long.cohesion_n_per_cm2", "-0.1", "must be in ["),
    case("friction: 0.738", "friction: -0.738", "soil.shear_long.friction", "-0.738", "must be in ["),
    case("modulus_per_cm: 0.141", "modulus_per_cm: 0.0", "soil.shear_long.modulus_per_cm", "0", "must be in ["),
    case("friction: 0.438", "friction: NaN", "soil.shear_lat.friction", "NaN", "finite"),
    case("modulus_per_cm: 0.094", "modulus_per_cm: -0.094", "soil.shear_lat.modulus_per_cm", "-0.094", "must be in ["),
    case("c0: 0.386", "c0: -0.386", "soil.slip_sinkage_long.c0", "-0.386", "must be in ["),
    case("c1: 0.573", "c1: -1.0", "soil.slip_sinkage_long.c1", "-1", "must be in ["),
    case("c2: 0.601", "c2: 1.5", "soil.slip_sinkage_long.c2", "1.5", "[0.01, 1]"),
    case("c2: 0.601", "c2: 0.0", "soil.slip_sinkage_long.c2", "0", "[0.01, 1]"),
    case("c2: 0.975", "c2: 1.01", "soil.slip_sinkage_lat.c2", "1.01", "[0.01, 1]"),
    case("unit_weight_n_per_cm3: 0.015", "unit_weight_n_per_cm3: -0.015", "soil.unit_weight_n_per_cm3", "-0.015", "must be in ["),
    case("unit_weight_n_per_cm3: 0.015,\n        cohesion_n_per_cm2: 0.0", "unit_weight_n_per_cm3: 0.015,\n        cohesion_n_per_cm2: -1.0", "soil.cohesion_n_per_cm2", "-1", "must be in ["),
    case("friction_angle_deg: 35.0", "friction_angle_deg: 90.0", "soil.friction_angle_deg", "90", "[0, 60] °"),
    case("friction_angle_deg: 35.0", "friction_angle_deg: -1.0", "soil.friction_angle_deg", "-1", "[0, 60] °"),
    case("friction_angle_deg: 35.0", "friction_angle_deg: NaN", "soil.friction_angle_deg", "NaN", "finite"),
    // Operation.
    case("steering_ratio: 1.6", "steering_ratio: 0.5", "operation.steering_ratio", "0.5", "steering ratio K must be ≥ 1"),
    case("steering_ratio: 1.6", "steering_ratio: 25.0", "operation.steering_ratio", "25", "steering ratio K must be ≤ 20"),
    case("steering_ratio: 1.6", "steering_ratio: NaN", "operation.steering_ratio", "NaN", "finite"),
    case("traction_angle_deg: 0.0", "traction_angle_deg: 90.0", "operation.traction_angle_deg", "90", "|α| < 90°"),
    case("traction_angle_deg: 0.0", "traction_angle_deg: -95.0", "operation.traction_angle_deg", "-95", "|α| < 90°"),
    case("OuterSlip(0.2)", "OuterSlip(1.0)", "operation.mode.OuterSlip", "1", "(−1, 1)"),
    case("OuterSlip(0.2)", "OuterSlip(-1.0)", "operation.mode.OuterSlip", "-1", "(−1, 1)"),
    case("OuterSlip(0.2)", "OuterSlip(NaN)", "operation.mode.OuterSlip", "NaN", "finite"),
    case("OuterSlip(0.2)", "DrawbarPull(6000.0)", "operation.mode.DrawbarPull", "6000", "10·W = 5820 N"),
    case("OuterSlip(0.2)", "DrawbarPull(-6000.0)", "operation.mode.DrawbarPull", "-6000", "10·W"),
    case("OuterSlip(0.2)", "DrawbarPull(inf)", "operation.mode.DrawbarPull", "inf", "finite"),
    case("sections: 100", "sections: 0", "operation.sections", "0", "[10, 4000]"),
    case("sections: 100", "sections: 9", "operation.sections", "9", "[10, 4000]"),
    case("sections: 100", "sections: 4001", "operation.sections", "4001", "[10, 4000]"),
];

#[test]
fn out_of_range_values_name_the_field_and_the_value() {
    for c in INVALID_CASES {
        let src = edited(c.from, c.to);
        let err = parse_preset(&src).unwrap_err();
        match &err {
            PresetError::Invalid {
                field,
                value,
                allowed,
            } => {
                assert_eq!(field, c.field, "`{}`", c.to);
                assert_eq!(value.to_string(), c.value, "`{}`", c.to);
                assert!(
                    allowed.contains(c.allowed),
                    "`{}`: allowed `{allowed}` lacks `{}`",
                    c.to,
                    c.allowed
                );
            }
            other => panic!("`{}`: expected Invalid, got {other:?}", c.to),
        }
        let shown = err.to_string();
        assert!(
            shown.starts_with(&format!("{} = {} is out of range: ", c.field, c.value)),
            "`{}`: {shown}",
            c.to
        );
    }
}

#[test]
fn invalid_message_reads_well() {
    let err = parse_preset(&edited("weight_n: 582.0", "weight_n: -5")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "vehicle.weight_n = -5 is out of range: must be in [1, 10000000] N"
    );
    // A huge value is shown in scientific notation, not with 309 digits.
    let err = parse_preset(&edited("c1: 0.573", "c1: 1e308")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "soil.slip_sinkage_long.c1 = 1e308 is out of range: must be in [0, 3]"
    );
    let err = parse_preset(&edited("steering_ratio: 1.6", "steering_ratio: 0.9")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "operation.steering_ratio = 0.9 is out of range: steering ratio K must be ≥ 1"
    );
}

#[test]
fn boundary_values_that_are_allowed() {
    let ok: &[(&str, &str)] = &[
        ("steering_ratio: 1.6", "steering_ratio: 1.0"),
        ("steering_ratio: 1.6", "steering_ratio: 20.0"),
        ("sections: 100", "sections: 10"),
        ("sections: 100", "sections: 4000"),
        ("c2: 0.601", "c2: 1.0"),
        ("friction_angle_deg: 35.0", "friction_angle_deg: 0.0"),
        (
            "max_track_deflection_cm: 1.0",
            "max_track_deflection_cm: 0.0",
        ),
        ("[6.0, 0.0, -6.0]", "[]"),
        ("[6.0, 0.0, -6.0]", "[16.4, -16.4]"),
        ("OuterSlip(0.2)", "OuterSlip(-0.99)"),
        ("OuterSlip(0.2)", "DrawbarPull(5820.0)"),
        ("OuterSlip(0.2)", "DrawbarPull(-5820.0)"),
        ("cg_offset_cm: 0.0", "cg_offset_cm: -16.4"),
    ];
    for &(from, to) in ok {
        let src = edited(from, to);
        if let Err(e) = parse_preset(&src) {
            panic!("`{to}` must be accepted: {e}");
        }
    }
}

// ---------------------------------------------------------------------------
// Round trip
// ---------------------------------------------------------------------------

#[test]
fn every_builtin_round_trips_through_ron() {
    for b in builtin() {
        let p = b.load().unwrap();
        let text = to_ron_string(&p);
        assert!(text.starts_with("//"), "{}: header comment", b.id);
        let q = parse_preset(&text).unwrap_or_else(|e| panic!("{}: {e}\n{text}", b.id));
        assert_eq!(q.name, p.name, "{}", b.id);
        assert_eq!(q.description, p.description, "{}", b.id);
        assert_params_close(&q.params, &p.params);
        // A second trip changes nothing but the angles' last bits.
        let r = parse_preset(&to_ron_string(&q)).unwrap();
        assert_params_close(&r.params, &p.params);
    }
}

#[test]
fn round_trip_of_unusual_values() {
    let mut p: Preset = load_builtin("model_bulldozer").unwrap();
    p.name = "quotes \" and \\ backslash\nand a new line".to_string();
    p.description = "apostrophe's, ünïcödé, α = 12.5°".to_string();
    p.params.operation.traction_angle_rad = 12.5_f64.to_radians();
    p.params.operation.mode = Mode::DrawbarPull(-147.15);
    p.params.operation.closure = Closure::Paper;
    p.params.operation.sections = 400;
    p.params.vehicle.cg_offset_cm = -1.0 / 3.0;
    p.params.vehicle.road_roller_x_cm = vec![];
    p.params.soil.k1 = 0.1 + 0.2; // not a short decimal
    let text = to_ron_string(&p);
    let q: Preset = text.parse().unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(q.name, p.name);
    assert_eq!(q.description, p.description);
    assert_params_close(&q.params, &p.params);
    // Non-angle numbers survive exactly.
    assert_eq!(q.params.vehicle, p.params.vehicle);
    assert_eq!(q.params.soil.k1, p.params.soil.k1);
}

#[test]
fn raw_conversion_keeps_degrees_in_the_file() {
    let p = load_builtin("model_bulldozer").unwrap();
    let raw = RawPreset::from(&p);
    assert!((raw.soil.friction_angle_deg - 35.0).abs() < 1e-12);
    assert_eq!(raw.operation.traction_angle_deg, 0.0);
    assert_eq!(raw, p.to_raw());
    let back = Preset::try_from(raw).unwrap();
    assert_params_close(&back.params, &p.params);
}

#[test]
fn builtin_preset_type_is_plain_data() {
    let b: BuiltinPreset = builtin()[0];
    assert_eq!(b.id, DEFAULT_PRESET);
    assert!(b.source.contains("weight_n"));
}

/// Today's ranges (issue 8), literally: the table of inputs keeps them.
#[test]
fn the_table_keeps_the_ranges_of_issue_8() {
    use trackturn::limits::{self, Limit};
    let want: &[(&str, Limit, (f64, f64))] = &[
        ("soil.k1", limits::K1, (1e-4, 1e4)),
        ("soil.n1", limits::N1, (0.05, 5.0)),
        ("soil.k2", limits::K2, (1e-4, 1e5)),
        ("soil.n2", limits::N2, (0.05, 5.0)),
        (
            "soil.shear_lat.cohesion_n_per_cm2",
            limits::SHEAR_COHESION,
            (0.0, 100.0),
        ),
        (
            "soil.shear_lat.friction",
            limits::SHEAR_FRICTION,
            (0.0, 3.0),
        ),
        (
            "soil.shear_lat.modulus_per_cm",
            limits::SHEAR_MODULUS,
            (1e-3, 100.0),
        ),
        ("soil.slip_sinkage_lat.c0", limits::SLIP_C0, (0.0, 10.0)),
        ("soil.slip_sinkage_lat.c1", limits::SLIP_C1, (0.0, 3.0)),
        ("soil.slip_sinkage_lat.c2", limits::SLIP_C2, (0.01, 1.0)),
        (
            "soil.unit_weight_n_per_cm3",
            limits::UNIT_WEIGHT,
            (0.0, 0.1),
        ),
        ("soil.cohesion_n_per_cm2", limits::COHESION, (0.0, 100.0)),
        (
            "soil.friction_angle_deg",
            limits::FRICTION_ANGLE_DEG,
            (0.0, 60.0),
        ),
        ("vehicle.weight_n", limits::WEIGHT, (1.0, 1e7)),
        (
            "vehicle.contact_length_cm",
            limits::CONTACT_LENGTH,
            (1.0, 2000.0),
        ),
        ("vehicle.track_width_cm", limits::TRACK_WIDTH, (0.5, 500.0)),
        ("vehicle.track_gauge_cm", limits::TRACK_GAUGE, (1.0, 2000.0)),
        ("vehicle.cg_height_cm", limits::CG_HEIGHT, (0.0, 1000.0)),
        ("vehicle.cg_offset_cm", limits::CG_OFFSET, (-1000.0, 1000.0)),
        (
            "vehicle.hitch_height_cm",
            limits::HITCH_HEIGHT,
            (0.0, 1000.0),
        ),
        (
            "vehicle.hitch_distance_cm",
            limits::HITCH_DISTANCE,
            (0.0, 2000.0),
        ),
        (
            "vehicle.max_track_deflection_cm",
            limits::MAX_DEFLECTION,
            (0.0, 50.0),
        ),
        (
            "vehicle.track_tension_n",
            limits::TRACK_TENSION,
            (1e-3, 1e7),
        ),
        (
            "vehicle.idler_radius_cm",
            limits::IDLER_RADIUS,
            (0.1, 200.0),
        ),
        (
            "vehicle.sprocket_radius_cm",
            limits::SPROCKET_RADIUS,
            (0.1, 200.0),
        ),
        (
            "vehicle.road_roller_radius_cm",
            limits::ROLLER_RADIUS,
            (0.1, 100.0),
        ),
    ];
    for &(path, constant, (lo, hi)) in want {
        assert_eq!((constant.lo, constant.hi), (lo, hi), "{path}");
        assert_eq!(limits::of_path(path), Some(constant), "{path}");
    }
    // The longitudinal sets share the lateral ranges.
    for side in ["shear_long", "slip_sinkage_long"] {
        for leaf in [
            "cohesion_n_per_cm2",
            "friction",
            "modulus_per_cm",
            "c0",
            "c1",
            "c2",
        ] {
            let long = limits::of_path(&format!("soil.{side}.{leaf}"));
            let lat = limits::of_path(&format!("soil.{}.{leaf}", side.replace("long", "lat")));
            assert_eq!(long, lat, "{side}.{leaf}");
        }
    }
    // Bounded by the validator's rules, not a range of their own.
    for path in [
        "vehicle.road_roller_x_cm[0]",
        "operation.steering_ratio",
        "operation.traction_angle_deg",
        "operation.mode.OuterSlip",
        "operation.mode.DrawbarPull",
        "operation.sections",
        "soil.k9",
    ] {
        assert_eq!(limits::of_path(path), None, "{path}");
    }
    let ranged = trackturn::inputs::INPUTS
        .iter()
        .filter(|i| i.range.is_some());
    // The outer track's speed (issue 21): up to 108 km/h.
    let speed = limits::of_path("operation.outer_track_speed_cm_s").map(|l| (l.lo, l.hi));
    assert_eq!(speed, Some((0.0, 3000.0)));
    assert_eq!(ranged.count(), want.len() + 7);
}

/// Every row's range is the validator's: a value just outside it is the
/// error that names the row's path and its range, its ends are not
/// (another rule may still refuse them, e.g. |x_g| < D/2); `limits::of_path`
/// gives the same range.
#[test]
fn every_row_range_is_the_validators() {
    use trackturn::inputs::INPUTS;
    let raw = trackturn::preset::load_builtin("model_bulldozer")
        .unwrap()
        .to_raw();
    for input in INPUTS {
        let Some(limit) = input.range else { continue };
        assert_eq!(trackturn::limits::of_path(input.path), Some(limit));
        for (index, _) in input.values(&raw).collect::<Vec<_>>() {
            let name = input.name(index);
            let at = |v: f64| {
                let r = trackturn::sensitivity::set_parameter(&raw, &name, v).unwrap();
                Preset::try_from(r).err()
            };
            let outside = [
                limit.lo - 1e-3 * (1.0 + limit.lo.abs()),
                limit.hi * (1.0 + 1e-3) + 1e-3,
            ];
            for v in outside {
                match at(v) {
                    Some(PresetError::Invalid { field, allowed, .. }) => {
                        assert_eq!(field, name);
                        assert!(allowed.starts_with("must be in ["), "{name}: {allowed}");
                        assert!(allowed.contains(&format!("[{}, {}]", limit.lo, limit.hi)));
                    }
                    other => panic!("{name} = {v}: {other:?}"),
                }
            }
            for v in [limit.lo, limit.hi] {
                if let Some(PresetError::Invalid { field, allowed, .. }) = at(v) {
                    assert!(
                        field != name || !allowed.starts_with("must be in ["),
                        "{name} = {v}"
                    );
                }
            }
        }
    }
}
