//! The limit speed of a turn (issue 21, MODEL.md §8a): the largest outer
//! track speed with a sane steady turn at the case's K and slip, against a
//! fine scan of single solves, and the four presets' limits.

use trackturn::continuation::is_sane;
use trackturn::limit::{LimitReason, TOLERANCE_CM_S, limit_speed};
use trackturn::preset::{builtin, load_builtin};
use trackturn::{Mode, Params};

fn bulldozer(k: f64, io: f64) -> Params {
    let mut p = load_builtin("model_bulldozer").unwrap().params;
    p.operation.steering_ratio = k;
    p.operation.mode = Mode::OuterSlip(io);
    p
}

fn sane_at(p: &Params, v: f64) -> bool {
    let mut q = p.clone();
    q.operation.outer_track_speed_cm_s = v;
    is_sane(&trackturn::solve(&q))
}

#[test]
fn the_model_bulldozers_limit_speed_matches_a_fine_scan_of_single_solves() {
    let p = bulldozer(1.6, 0.2);
    let lim = limit_speed(&p);
    println!("{lim:?}\n{}", lim.message());
    let v = lim.limit_speed_cm_s.expect("a limit");
    assert!(lim.reason.located(), "{:?}", lim.reason);
    // §8a: no physical turn left at about 150–200 cm/s.
    assert!((100.0..250.0).contains(&v), "limit {v} cm/s");
    let beyond = lim.beyond_cm_s.expect("a speed beyond");
    assert!(beyond > v && beyond - v <= TOLERANCE_CM_S + 1e-12);
    // The operating point at the limit is sane and at the limit speed.
    let at = lim.point.as_ref().expect("the point at the limit");
    assert!(is_sane(at));
    assert_eq!(at.converged_point().unwrap().outer_track_speed_cm_s, v);
    // A scan of single solves in 0.5 cm/s steps around it.
    let step = 0.5;
    let start = (v / step).floor() * step - 5.0;
    let scan: Vec<(f64, bool)> = (0..=20)
        .map(|i| start + i as f64 * step)
        .map(|s| (s, sane_at(&p, s)))
        .collect();
    println!("scan: {scan:?}");
    let first_insane = scan.iter().find(|(_, ok)| !ok).expect("an insane speed").0;
    let last_sane = scan
        .iter()
        .filter(|(s, ok)| *ok && *s < first_insane)
        .map(|(s, _)| *s)
        .next_back()
        .expect("a sane speed below it");
    assert_eq!(
        first_insane - last_sane,
        step,
        "the scan's bracket is one step"
    );
    assert!(
        v >= last_sane - TOLERANCE_CM_S && v <= first_insane + TOLERANCE_CM_S,
        "limit {v} outside the scan's bracket [{last_sane}, {first_insane}]"
    );
}

#[test]
fn the_limit_speeds_of_the_four_presets() {
    for b in builtin() {
        let p = load_builtin(b.id).unwrap().params;
        let lim = limit_speed(&p);
        let v = lim.limit_speed_cm_s;
        println!(
            "{}: K {} {:?} at {} cm/s: limit {:?} cm/s ({:?} km/h), {} — {}",
            b.id,
            p.operation.steering_ratio,
            p.operation.mode,
            p.operation.outer_track_speed_cm_s,
            v,
            v.map(|v| v * 0.036),
            lim.reason.code(),
            lim.message()
        );
        let v = v.expect("each preset's turn is sane at its own speed");
        // Each preset runs below its turn's limit (issue 21, item 1).
        assert!(
            v >= p.operation.outer_track_speed_cm_s,
            "{}: limit {v} below the preset's speed",
            b.id
        );
        assert!(is_sane(lim.point.as_ref().unwrap()));
        if lim.reason.located() {
            let beyond = lim.beyond_cm_s.unwrap();
            assert!(
                beyond - v <= TOLERANCE_CM_S + 1e-12,
                "{}: bracket {v}..{beyond}",
                b.id
            );
            assert!(
                !sane_at(&p, beyond) || !sane_at(&p, beyond + 0.5),
                "{}",
                b.id
            );
        }
    }
}

#[test]
fn the_messages_say_the_speed_and_the_reason_in_words() {
    let lim = limit_speed(&bulldozer(1.6, 0.2));
    let m = lim.message();
    let v = lim.limit_speed_cm_s.unwrap();
    assert!(m.contains(&format!("{v:.1} cm/s")), "{m}");
    assert!(m.contains("km/h"), "{m}");
    assert!(!m.contains("x_p") && !m.contains('§'), "plain words: {m}");
    let skid = LimitReason::Skid {
        half_length_cm: 16.5,
    };
    assert_eq!(skid.code(), "skid");
    assert!(skid.located() && !LimitReason::NoSaneAtRest.located());
}

#[test]
fn a_limit_search_from_an_insane_speed_starts_at_rest() {
    // The same turn asked for far beyond its limit: the search starts at
    // rest and finds the same limit.
    let p = bulldozer(1.6, 0.2);
    let mut fast = p.clone();
    fast.operation.outer_track_speed_cm_s = 1000.0;
    let (a, b) = (limit_speed(&p), limit_speed(&fast));
    let (va, vb) = (a.limit_speed_cm_s.unwrap(), b.limit_speed_cm_s.unwrap());
    assert!((va - vb).abs() <= 2.0 * TOLERANCE_CM_S, "{va} vs {vb}");
    assert_eq!(a.reason.code(), b.reason.code());
}

/// The M113 (K 1.8, i_o 0.2) from rest: Newton from the last sane point
/// stops at 459.9 cm/s, where the curve grows steep; a whole solve of the
/// speed past it finds the sane turn, and the search goes on to the same
/// limit as from the preset's 300 cm/s, where the pole reaches the front.
#[test]
fn a_steep_stretch_is_not_taken_for_a_fold() {
    let p = load_builtin("m113_dry_sand").unwrap().params;
    let mut rest = p.clone();
    rest.operation.outer_track_speed_cm_s = 0.0;
    let (a, b) = (limit_speed(&rest), limit_speed(&p));
    let (va, vb) = (a.limit_speed_cm_s.unwrap(), b.limit_speed_cm_s.unwrap());
    assert!(
        matches!(a.reason, LimitReason::Skid { .. }),
        "{:?}",
        a.reason
    );
    assert!(
        matches!(b.reason, LimitReason::Skid { .. }),
        "{:?}",
        b.reason
    );
    assert!((va - vb).abs() <= 2.0 * TOLERANCE_CM_S, "{va} vs {vb}");
    assert!(sane_at(&rest, 470.0), "a sane turn past 459.9 cm/s");
}
