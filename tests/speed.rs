//! Speed in the model (MODEL.md §8a, check C5): the quasi-static model at
//! `V_to = 0`, the centrifugal force at solved points, each of its terms
//! against a hand-worked case, and the numbers §8a says to expect.

use trackturn::model::{GRAVITY_CM_S2, Model, N_UNKNOWNS};
use trackturn::preset::{builtin, load_builtin};
use trackturn::{OperatingPoint, Params};

fn bulldozer() -> Params {
    load_builtin("model_bulldozer").unwrap().params
}

fn at_speed(mut p: Params, v: f64) -> Params {
    p.operation.outer_track_speed_cm_s = v;
    p
}

fn sane(p: &Params) -> OperatingPoint {
    let s = trackturn::solve(p);
    let pt = s.point.expect("a converged point");
    assert!(pt.warnings.is_empty(), "{:?}", pt.warnings);
    pt
}

/// C5: at `V_to = 0` the residuals are the quasi-static ones to the last
/// bit, whether the speed is a parameter or the swept λ (where the
/// centrifugal terms are evaluated, and are exactly zero).
#[test]
fn at_rest_the_residuals_are_the_quasi_static_ones_bit_for_bit() {
    for b in builtin() {
        let p = at_speed(load_builtin(b.id).unwrap().params, 0.0);
        let pt = sane(&p);
        let still = Model::new(&p);
        let swept = Model::over_speed(&p);
        let u = trackturn::solver::unknowns_from(&still, &pt);
        let u: [f64; N_UNKNOWNS] = std::array::from_fn(|k| u[k]);
        let (_, given) = trackturn::model::Given::of(p.operation.mode);
        let a = still
            .residuals(&u, given, &mut still.workspace(), None)
            .unwrap();
        let b2 = swept
            .residuals(&u, 0.0, &mut swept.workspace(), None)
            .unwrap();
        for k in 0..N_UNKNOWNS {
            assert_eq!(
                a.residuals[k].to_bits(),
                b2.residuals[k].to_bits(),
                "{} eq {k}",
                b.id
            );
        }
        assert_eq!(
            a.pitch_residual_ncm.to_bits(),
            b2.pitch_residual_ncm.to_bits()
        );
        assert_eq!(pt.centrifugal_force_n(), 0.0);
        assert_eq!(pt.lateral_acceleration_g(), 0.0);
    }
}

/// The CG's horizontal position in the body frame (MODEL.md S2).
fn cg(p: &Params, pt: &OperatingPoint) -> (f64, f64) {
    let v = &p.vehicle;
    let x = v.cg_offset_cm * pt.pitch_rad.cos() - v.cg_height_cm * pt.pitch_rad.sin();
    let y = -v.cg_height_cm * pt.roll_rad.sin();
    (x, y)
}

/// C5: at solved points `|F_c| = (W/g)·ω²·|O→CG|`, it points from O
/// through the CG, and `F_cy ≈ −(W/g)·ω²·R`.
#[test]
fn the_centrifugal_force_is_the_mass_times_omega_squared_times_the_arm() {
    for (id, v) in [
        ("model_bulldozer", 50.0),
        ("model_bulldozer", 100.0),
        ("crawler_dozer_sandy_loam", 300.0),
        ("m113_dry_sand", 300.0),
        ("rubber_track_tractor_clay", 250.0),
    ] {
        let p = at_speed(load_builtin(id).unwrap().params, v);
        let pt = sane(&p);
        let w = pt.yaw_rate_rad_s;
        assert!((w - pt.yaw_rate_per_cm * v).abs() <= 1e-12 * w.abs(), "S1");
        let (xg, yg) = cg(&p, &pt);
        let (ax, ay) = (xg - pt.pole_x_cm, yg - pt.turning_radius_cm);
        let m = p.vehicle.weight_n / GRAVITY_CM_S2;
        let want = m * w * w * ax.hypot(ay);
        let got = pt.centrifugal_force_n();
        assert!(
            (got - want).abs() <= 1e-9 * want,
            "{id} {v}: |F_c| {got} vs {want}"
        );
        // Outward (−y) and along O→CG.
        let [fx, fy] = pt.centrifugal_n;
        assert!(fy < 0.0);
        assert!(
            (fx * ay - fy * ax).abs() <= 1e-9 * want * ax.hypot(ay),
            "{id}: not along O→CG"
        );
        let approx = -m * w * w * pt.turning_radius_cm;
        assert!(
            (fy - approx).abs() <= 0.01 * approx.abs(),
            "{id}: F_cy {fy} vs {approx}"
        );
        let a_g = w * w * pt.turning_radius_cm / GRAVITY_CM_S2;
        assert!((pt.lateral_acceleration_g() - a_g).abs() <= 1e-12);
    }
}

/// S4 term by term against a hand-worked case: the same unknowns at rest
/// and at 100 cm/s give residuals that differ by exactly the centrifugal
/// terms, each worked out here from MODEL.md S1–S4 (not from the code).
#[test]
fn each_centrifugal_term_has_the_sign_of_the_hand_worked_case() {
    let p = bulldozer();
    let rest = at_speed(p.clone(), 0.0);
    let pt = sane(&rest);
    let v_to = 100.0;
    let model = Model::over_speed(&rest);
    let u = trackturn::solver::unknowns_from(&model, &pt);
    let u: [f64; N_UNKNOWNS] = std::array::from_fn(|k| u[k]);
    let r0 = model
        .residuals(&u, 0.0, &mut model.workspace(), None)
        .unwrap();
    let r1 = model
        .residuals(&u, v_to, &mut model.workspace(), None)
        .unwrap();
    // By hand: S1 ω = Ω_o·V_to, Ω_o = (1−i_o)/ρ_o, ρ_o = R + C/2.
    let veh = &p.vehicle;
    let (r, xp) = (pt.turning_radius_cm, pt.pole_x_cm);
    let omega = (1.0 - pt.outer_slip) / (r + 0.5 * veh.track_gauge_cm) * v_to;
    let m = veh.weight_n / GRAVITY_CM_S2;
    let (xg, yg) = cg(&p, &pt);
    let (fx, fy) = (m * omega * omega * (xg - xp), m * omega * omega * (yg - r));
    let (tl, tt) = (pt.roll_rad, pt.pitch_rad);
    let wd = veh.weight_n * veh.contact_length_cm;
    let want = [
        fx / veh.weight_n,
        0.0,
        fy / veh.weight_n,
        fy * veh.cg_height_cm * tl.cos() / wd,
        (-(xg - xp) * fy + yg * fx) / wd,
        -fx * (veh.cg_offset_cm * tt.sin() + veh.cg_height_cm * tt.cos()) / wd,
    ];
    // The pole lies behind the CG (x_p < x_G): F_c pulls forward, outward.
    assert!(fx > 0.0 && fy < 0.0, "F_c = ({fx}, {fy})");
    for (k, w) in want.iter().enumerate() {
        let got = r1.residuals[k] - r0.residuals[k];
        let tol = 1e-9 * w.abs().max(1e-9);
        assert!((got - w).abs() <= tol, "eq {}: {got:e} vs {w:e}", k + 1);
    }
    // Signs a student can check: the roll moment (eq. 4) loads the outer
    // track, the yaw moment (eq. 5) is that of an outward force ahead of
    // the pole, the pitch (6b) is nose-down.
    assert!(want[3] < 0.0 && want[4] > 0.0 && want[5] < 0.0, "{want:?}");
}

/// What §8a says to expect (model bulldozer, K = 1.6, i_o = 0.2, n = 100),
/// and its physics: the load moves outward and the pole forward with speed.
#[test]
fn the_bulldozer_turns_as_section_8a_expects() {
    let p = bulldozer();
    let rest = sane(&at_speed(p.clone(), 0.0));
    let v50 = sane(&at_speed(p.clone(), 50.0));
    let v100 = sane(&at_speed(p.clone(), 100.0));
    assert!(
        (rest.pole_x_cm + 3.8).abs() < 0.05,
        "x_p at rest {}",
        rest.pole_x_cm
    );
    assert!(
        (v50.turning_radius_cm - 61.6).abs() < 0.05,
        "R {}",
        v50.turning_radius_cm
    );
    assert!((v50.pole_x_cm + 0.8).abs() < 0.1, "x_p {}", v50.pole_x_cm);
    assert!(
        (v100.pole_x_cm - 11.0).abs() < 0.1,
        "x_p {}",
        v100.pole_x_cm
    );
    assert!(
        (v100.drawbar_pull_n - 38.0).abs() < 0.5,
        "T4 {}",
        v100.drawbar_pull_n
    );
    assert!(rest.load_transfer_n() < v50.load_transfer_n());
    assert!(v50.load_transfer_n() < v100.load_transfer_n());
    // F1 turned round: the outer track sinks more still.
    let sink = |pt: &OperatingPoint| pt.outer.sinkage_rear_cm - pt.inner.sinkage_rear_cm;
    assert!(sink(&rest) < sink(&v100));
    // At 200 cm/s no sane steady turn is left (the pole is off the track).
    let s = trackturn::solve(&at_speed(p, 200.0));
    assert!(s.point.is_none_or(|pt| !pt.warnings.is_empty()));
}
