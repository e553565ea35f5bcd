use trackturn::params::*;
fn table1(k: f64, io: f64) -> Params {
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
            friction_angle_rad: 35f64.to_radians(),
        },
        operation: Operation {
            steering_ratio: k,
            traction_angle_rad: 0.0,
            mode: Mode::OuterSlip(io),
            closure: Closure::Full,
            sections: 100,
        },
    }
}
fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (k, io) = (
        args.first().copied().unwrap_or(1.6),
        args.get(1).copied().unwrap_or(0.2),
    );
    let p = table1(k, io);
    if std::env::var("BENCH").is_ok() {
        bench_evals(&p);
    }
    if std::env::var("WS").is_ok() {
        wscheck(&p, io);
        return;
    }
    if std::env::var("JAC").is_ok() {
        jaccheck(&p, io);
        return;
    }
    if let Ok(v) = std::env::var("SCAN") {
        scan(&p, io, v.parse().unwrap());
        return;
    }
    if std::env::var("DESC").is_ok() {
        descend(&p);
        return;
    }
    if std::env::var("SWEEP").is_ok() {
        sweep_table(&p);
        return;
    }
    let t = std::time::Instant::now();
    let s = trackturn::solve(&p);
    println!("{:?} in {:?}", s.report, t.elapsed());
    if let Some(pt) = &s.point {
        println!(
            "T4 {:.3} io {:.4} ii {:.4} R {:.2} xp {:.3} M {:.2} pitch {:.3}deg roll {:.3}deg",
            pt.drawbar_pull_n,
            pt.outer_slip,
            pt.inner_slip,
            pt.turning_radius_cm,
            pt.pole_x_cm,
            pt.turning_moment_ncm,
            pt.pitch_rad.to_degrees(),
            pt.roll_rad.to_degrees()
        );
        for t in [&pt.outer, &pt.inner] {
            println!(
                "  Sf {:.3} Sr {:.3} P {:.2} T3 {:.2} T2 {:.2} F {:.2} e {:.4} defl {:?}",
                t.sinkage_front_cm,
                t.sinkage_rear_cm,
                t.normal_force_n,
                t.thrust_n,
                t.compaction_resistance_n,
                t.lateral_force_n,
                t.eccentricity,
                t.span_deflection_cm
            );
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
    let u = trackturn::solver::Vector::from_column_slice(&[
        pt.inner.sinkage_front_cm,
        pt.inner.sinkage_rear_cm,
        pt.roll_rad,
        pt.drawbar_pull_n / 582.0,
        w_from_slip(pt.inner_slip, 0.601),
        pt.pole_x_cm,
    ]);
    let t = std::time::Instant::now();
    for _ in 0..200 {
        let _ = trackturn::solver::residuals(&m, &u, 0.2, &mut ws);
    }
    println!("f64 eval {:?}", t.elapsed() / 200);
    let t = std::time::Instant::now();
    for _ in 0..200 {
        let _ = trackturn::solver::linearise(&m, &u, 0.2, &mut ws);
    }
    println!("dual eval {:?}", t.elapsed() / 200);
}
#[allow(dead_code)]
pub fn sweep_table(p: &Params) {
    let values: Vec<f64> = (1..=45).map(|k| 0.02 * k as f64).collect();
    for k in [1.6, 2.2, 3.2] {
        let t = std::time::Instant::now();
        let mut tr =
            trackturn::sweep::Tracer::new(p, k, trackturn::SweepVariable::OuterSlip, &values);
        let mut rows = vec![];
        while let Some(pt) = tr.next_point() {
            rows.push(pt);
        }
        println!("K={k}: {} points in {:?}", rows.len(), t.elapsed());
        for r in &rows {
            match &r.solution.point {
                Some(pt) => println!(
                    "  io {:.2} T4 {:8.2} ii {:7.4} R {:8.2} M {:8.2} xp {:6.2} roll {:6.3} Sfo {:.3} Sro {:.3} Sfi {:.3} Sri {:.3} it {} {}",
                    r.given,
                    pt.drawbar_pull_n,
                    pt.inner_slip,
                    pt.turning_radius_cm,
                    pt.turning_moment_ncm,
                    pt.pole_x_cm,
                    pt.roll_rad.to_degrees(),
                    pt.outer.sinkage_front_cm,
                    pt.outer.sinkage_rear_cm,
                    pt.inner.sinkage_front_cm,
                    pt.inner.sinkage_rear_cm,
                    r.solution.report.iterations,
                    pt.warnings.join(";")
                ),
                None => println!(
                    "  io {:.2} FAILED {}",
                    r.given, r.solution.report.termination
                ),
            }
        }
    }
}
#[allow(dead_code)]
pub fn descend(p: &Params) {
    use trackturn::model::*;
    use trackturn::solver::*;
    let m = Model::new(p);
    let mut ws = m.workspace();
    let opts = SolveOptions::default();
    let (_, l0) = Given::of(p.operation.mode);
    let mut out = solve_cold(&m, l0, &mut ws, &opts);
    let mut lam = l0;
    let step: f64 = std::env::var("STEP")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(-0.01);
    while lam > 0.011 && lam < 0.95 && out.converged() {
        let u = out.u;
        println!(
            "io {:.3} T4/W {:.4} ii {:.4} roll {:.3} xp {:.2} Sfi {:.3} Sri {:.3} it {} norm {:.1e}",
            lam,
            u[3],
            u[4].signum() * u[4].abs().powf(1.0 / 0.601),
            u[2].to_degrees(),
            u[5],
            u[0],
            u[1],
            out.iterations,
            out.residual_norm()
        );
        lam += step;
        out = newton(&m, u, lam, &mut ws, &opts);
    }
    println!("{:?} at {lam}", out.termination);
}
#[allow(dead_code)]
pub fn scan(p: &Params, lam_from: f64, lam_to: f64) {
    use trackturn::model::*;
    use trackturn::solver::*;
    let m = Model::new(p);
    let mut ws = m.workspace();
    let opts = SolveOptions::default();
    let out = solve_cold(&m, lam_from, &mut ws, &opts);
    let u0 = out.u;
    let lin = linearise(&m, &u0, lam_to, &mut ws).unwrap();
    let du = lin.jac.lu().solve(&(-lin.f)).unwrap();
    println!("du = {:?}", du.as_slice());
    for k in 0..=40 {
        let s = k as f64 / 40.0;
        let u = u0 + du * s;
        let (f, _) = residuals(&m, &u, lam_to, &mut ws).unwrap();
        let mut det = Detail::empty();
        let ua: [f64; 6] = std::array::from_fn(|i| u[i]);
        m.residuals(&ua, lam_to, &mut ws, Some(&mut det)).unwrap();
        println!(
            "s {:.3} |f| {:.3e} f {:?} do {:?} di {:?}",
            s,
            f.norm(),
            f.iter().map(|x| format!("{:.2e}", x)).collect::<Vec<_>>(),
            det.deflection_outer_cm
                .iter()
                .map(|x| format!("{:.4}", x))
                .collect::<Vec<_>>(),
            det.deflection_inner_cm
                .iter()
                .map(|x| format!("{:.4}", x))
                .collect::<Vec<_>>()
        );
    }
}
#[allow(dead_code)]
pub fn jaccheck(p: &Params, lam: f64) {
    use trackturn::model::*;
    use trackturn::solver::*;
    let m = Model::new(p);
    let mut ws = m.workspace();
    let opts = SolveOptions::default();
    let out = solve_cold(&m, lam, &mut ws, &opts);
    let u0 = out.u + Vector::from_column_slice(&[0.01, -0.01, 0.001, 0.01, 0.01, 0.1]);
    let lin = linearise(&m, &u0, lam, &mut ws).unwrap();
    for c in 0..7 {
        let h = 1e-6;
        let (mut up, mut um) = (u0, u0);
        let (mut lp, mut lm) = (lam, lam);
        if c < 6 {
            up[c] += h;
            um[c] -= h;
        } else {
            lp += h;
            lm -= h;
        }
        let (fp, _) = residuals(&m, &up, lp, &mut ws).unwrap();
        let (fm, _) = residuals(&m, &um, lm, &mut ws).unwrap();
        let fd = (fp - fm) / (2.0 * h);
        let an = if c < 6 {
            lin.jac.column(c).into_owned()
        } else {
            lin.dlambda
        };
        println!(
            "col {c}: fd {:?}\n       ad {:?}",
            fd.iter().map(|x| format!("{:.5e}", x)).collect::<Vec<_>>(),
            an.iter().map(|x| format!("{:.5e}", x)).collect::<Vec<_>>()
        );
    }
}
#[allow(dead_code)]
pub fn wscheck(p: &Params, lam: f64) {
    use trackturn::model::*;
    use trackturn::solver::*;
    let m = Model::new(p);
    let mut ws = m.workspace();
    let opts = SolveOptions::default();
    let out = solve_cold(&m, lam, &mut ws, &opts);
    let lin = linearise(&m, &out.u, lam + 0.01, &mut ws).unwrap();
    let du = lin.jac.lu().solve(&(-lin.f)).unwrap();
    for k in 0..=10 {
        let u = out.u + du * (k as f64 / 10.0);
        let mut a = m.workspace();
        for v in a
            .deflection_outer_cm
            .iter_mut()
            .chain(a.deflection_inner_cm.iter_mut())
        {
            *v = 0.05;
        }
        let mut b = m.workspace();
        let (fa, _) = residuals(&m, &u, lam + 0.01, &mut a).unwrap();
        let (fb, _) = residuals(&m, &u, lam + 0.01, &mut b).unwrap();
        println!(
            "{k}: diff {:.3e}  da {:?} db {:?}",
            (fa - fb).amax(),
            a.deflection_outer_cm,
            b.deflection_outer_cm
        );
    }
}
