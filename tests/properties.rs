//! Property tests over random valid parameters (proptest): a solve never
//! panics, and a result marked converged holds only finite numbers.

use proptest::prelude::*;
use trackturn::preset::load_builtin;
use trackturn::{Closure, Mode};

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn converged_results_are_finite(
        k in 1.0f64..4.0,
        io in 0.02f64..0.9,
        weight in 0.6f64..1.6,
        k1 in 0.6f64..1.6,
        n1 in 0.8f64..3.0,
        mr in 0.3f64..1.0,
        c0 in 0.0f64..0.6,
        defl in 0.0f64..1.5,
        paper in any::<bool>(),
        pull in any::<bool>(),
        t4 in -50.0f64..250.0,
    ) {
        let mut p = load_builtin("model_bulldozer").unwrap().params;
        p.operation.steering_ratio = k;
        p.operation.mode = if pull { Mode::DrawbarPull(t4) } else { Mode::OuterSlip(io) };
        p.operation.closure = if paper { Closure::Paper } else { Closure::Full };
        p.vehicle.weight_n *= weight;
        p.vehicle.max_track_deflection_cm = defl;
        p.soil.k1 *= k1;
        p.soil.n1 = n1;
        p.soil.shear_long.friction = mr;
        p.soil.slip_sinkage_long.c0 = c0;
        p.operation.sections = 40;
        let s = trackturn::solve(&p);
        if s.converged() {
            let pt = s.point.as_ref().unwrap();
            let all = [
                pt.outer_slip, pt.inner_slip, pt.drawbar_pull_n, pt.pole_x_cm, pt.turning_moment_ncm,
                pt.pitch_rad, pt.roll_rad, pt.yaw_rate_per_cm, s.report.residual_norm, s.report.pitch_residual_ncm,
                pt.outer.normal_force_n, pt.inner.normal_force_n, pt.outer.thrust_n, pt.inner.thrust_n,
                pt.outer.lateral_force_n, pt.inner.lateral_force_n, pt.outer.eccentricity, pt.inner.eccentricity,
                pt.outer.sinkage_front_cm, pt.inner.sinkage_rear_cm, pt.outer.compaction_resistance_n,
            ];
            prop_assert!(all.iter().all(|v| v.is_finite()), "{:?}", all);
            prop_assert!(k == 1.0 || pt.turning_radius_cm.is_finite());
            prop_assert!(s.report.residual_norm <= 1e-8);
        } else {
            prop_assert!(s.point.is_none());
        }
    }
}
