use trackturn::*;
fn main() {
    let base = preset::load_builtin("model_bulldozer").unwrap().params;
    for n in [100, 200, 400, 800] {
        let mut p = base.clone();
        p.operation.sections = n;
        let s = solve(&p);
        let pt = s.point.unwrap();
        println!(
            "n {n}: T4 {:.4} R {:.4} ii {:.5} M {:.3} it {}",
            pt.drawbar_pull_n,
            pt.turning_radius_cm,
            pt.inner_slip,
            pt.turning_moment_ncm,
            s.report.iterations
        );
    }
    for k in [1.0, 1.0001, 1.001, 1.01] {
        let mut p = base.clone();
        p.operation.steering_ratio = k;
        let s = solve(&p);
        match s.point {
            Some(pt) => println!(
                "K {k}: T4 {:.4} Sfo {:.4} Sro {:.4} Sfi {:.4} ii {:.5} xp {:.3} roll {:.5}",
                pt.drawbar_pull_n,
                pt.outer.sinkage_front_cm,
                pt.outer.sinkage_rear_cm,
                pt.inner.sinkage_front_cm,
                pt.inner_slip,
                pt.pole_x_cm,
                pt.roll_rad.to_degrees()
            ),
            None => println!("K {k}: {}", s.report.termination),
        }
    }
    for (k, io) in [(1.6, 0.2), (1.6, 0.5), (2.2, 0.3), (3.2, 0.5)] {
        let mut p = base.clone();
        p.operation.steering_ratio = k;
        p.operation.mode = Mode::OuterSlip(io);
        p.operation.closure = Closure::Paper;
        let s = solve(&p);
        match s.point {
            Some(pt) => println!(
                "paper K {k} io {io}: T4 {:.3} ii {:.4} R {:.2} xp {:.3} pitchres {:.2} warn {:?}",
                pt.drawbar_pull_n,
                pt.inner_slip,
                pt.turning_radius_cm,
                pt.pole_x_cm,
                s.report.pitch_residual_ncm,
                pt.warnings
            ),
            None => println!("paper K {k} io {io}: {}", s.report.termination),
        }
    }
    let mut p = base.clone();
    p.operation.mode = Mode::OuterSlip(0.3);
    let s = solve(&p);
    let t4 = s.point.unwrap().drawbar_pull_n;
    p.operation.mode = Mode::DrawbarPull(t4);
    let s2 = solve(&p);
    println!(
        "round trip: T4 {t4} -> {} io {:?}",
        s2.report.termination,
        s2.point.map(|p| p.outer_slip)
    );
}
