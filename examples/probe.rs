use trackturn::params::*;
fn table1(k: f64, io: f64) -> Params {
    Params {
        vehicle: Vehicle {
            weight_n: 582.0, contact_length_cm: 33.0, track_width_cm: 10.0, track_gauge_cm: 23.0,
            cg_height_cm: 15.0, cg_offset_cm: 0.0, hitch_height_cm: 15.0, hitch_distance_cm: 26.0,
            road_roller_x_cm: vec![6.0, 0.0, -6.0], max_track_deflection_cm: 1.0, track_tension_n: 98.1,
            idler_radius_cm: 5.4, sprocket_radius_cm: 5.4, road_roller_radius_cm: 1.9,
        },
        soil: Soil {
            k1: 0.278, n1: 2.66, k2: 3.69, n2: 0.515,
            shear_long: ShearSet { cohesion_n_per_cm2: 0.0, friction: 0.738, modulus_per_cm: 0.141 },
            shear_lat: ShearSet { cohesion_n_per_cm2: 0.0, friction: 0.438, modulus_per_cm: 0.094 },
            slip_sinkage_long: SlipSinkageSet { c0: 0.386, c1: 0.573, c2: 0.601 },
            slip_sinkage_lat: SlipSinkageSet { c0: 0.149, c1: 0.750, c2: 0.975 },
            unit_weight_n_per_cm3: 0.015, cohesion_n_per_cm2: 0.0, friction_angle_rad: 35f64.to_radians(),
        },
        operation: Operation { steering_ratio: k, traction_angle_rad: 0.0, mode: Mode::OuterSlip(io), closure: Closure::Full, sections: 100 },
    }
}
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let (k, io) = (args.first().copied().unwrap_or(1.6), args.get(1).copied().unwrap_or(0.2));
    let p = table1(k, io);
    if std::env::var("BENCH").is_ok() { bench_evals(&p); }
    if std::env::var("SWEEP").is_ok() { sweep_table(&p); return; }
    let t = std::time::Instant::now();
    let s = trackturn::solve(&p);
    println!("{:?} in {:?}", s.report, t.elapsed());
    if let Some(pt) = &s.point {
        println!("T4 {:.3} io {:.4} ii {:.4} R {:.2} xp {:.3} M {:.2} pitch {:.3}deg roll {:.3}deg", pt.drawbar_pull_n, pt.outer_slip, pt.inner_slip, pt.turning_radius_cm, pt.pole_x_cm, pt.turning_moment_ncm, pt.pitch_rad.to_degrees(), pt.roll_rad.to_degrees());
        for t in [&pt.outer, &pt.inner] {
            println!("  Sf {:.3} Sr {:.3} P {:.2} T3 {:.2} T2 {:.2} F {:.2} e {:.4} defl {:?}", t.sinkage_front_cm, t.sinkage_rear_cm, t.normal_force_n, t.thrust_n, t.compaction_resistance_n, t.lateral_force_n, t.eccentricity, t.span_deflection_cm);
        }
        println!("  warnings {:?}", pt.warnings);
    }
}
#[allow(dead_code)]
pub fn bench_evals(p: &Params) {
    use trackturn::model::*;
    let m = Model::new(p);
    let mut ws = m.workspace();
    let s = trackturn::solve(p);
    let pt = s.point.unwrap();
    let u = trackturn::solver::Vector::from_column_slice(&[pt.inner.sinkage_front_cm, pt.inner.sinkage_rear_cm, pt.roll_rad, pt.drawbar_pull_n / 582.0, w_from_slip(pt.inner_slip, 0.601), pt.pole_x_cm]);
    let t = std::time::Instant::now();
    for _ in 0..200 { let _ = trackturn::solver::residuals(&m, &u, 0.2, &mut ws); }
    println!("f64 eval {:?}", t.elapsed() / 200);
    let t = std::time::Instant::now();
    for _ in 0..200 { let _ = trackturn::solver::linearise(&m, &u, 0.2, &mut ws); }
    println!("dual eval {:?}", t.elapsed() / 200);
}
#[allow(dead_code)]
pub fn sweep_table(p: &Params) {
    let values: Vec<f64> = (1..=45).map(|k| 0.02 * k as f64).collect();
    for k in [1.6, 2.2, 3.2] {
        let t = std::time::Instant::now();
        let mut tr = trackturn::sweep::Tracer::new(p, k, trackturn::SweepVariable::OuterSlip, &values);
        let mut rows = vec![];
        while let Some(pt) = tr.next_point() { rows.push(pt); }
        println!("K={k}: {} points in {:?}", rows.len(), t.elapsed());
        for r in &rows {
            match &r.solution.point {
                Some(pt) => println!("  io {:.2} T4 {:8.2} ii {:7.4} R {:8.2} M {:8.2} xp {:6.2} roll {:6.3} Sfo {:.3} Sro {:.3} Sfi {:.3} Sri {:.3} it {} {}", r.given, pt.drawbar_pull_n, pt.inner_slip, pt.turning_radius_cm, pt.turning_moment_ncm, pt.pole_x_cm, pt.roll_rad.to_degrees(), pt.outer.sinkage_front_cm, pt.outer.sinkage_rear_cm, pt.inner.sinkage_front_cm, pt.inner.sinkage_rear_cm, r.solution.report.iterations, pt.warnings.join(";")),
                None => println!("  io {:.2} FAILED {}", r.given, r.solution.report.termination),
            }
        }
    }
}
