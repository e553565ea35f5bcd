fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let mut p = trackturn::preset::load_builtin(&a[0]).unwrap().params;
    p.operation.steering_ratio = a[1].parse().unwrap();
    if let Some(io) = a.get(2) {
        p.operation.mode = trackturn::Mode::OuterSlip(io.parse().unwrap());
    }
    let s = trackturn::solve_with(
        &p,
        &trackturn::SolveOptions {
            profiles: true,
            ..Default::default()
        },
    );
    println!("{} it {}", s.report.termination, s.report.iterations);
    if let Some(pt) = &s.point {
        println!(
            "T4 {:.1} ii {:.3} R {:.1} xp {:.2} roll {:.3} pitch {:.3} Sfo {:.3} Sro {:.3} Sfi {:.3} Sri {:.3} P {:.0} {:.0} T2 {:.0}",
            pt.drawbar_pull_n,
            pt.inner_slip,
            pt.turning_radius_cm,
            pt.pole_x_cm,
            pt.roll_rad.to_degrees(),
            pt.pitch_rad.to_degrees(),
            pt.outer.sinkage_front_cm,
            pt.outer.sinkage_rear_cm,
            pt.inner.sinkage_front_cm,
            pt.inner.sinkage_rear_cm,
            pt.outer.normal_force_n,
            pt.inner.normal_force_n,
            pt.outer.compaction_resistance_n
        );
        let pr = pt.outer.profile.as_ref().unwrap();
        for m in (0..pr.x_cm.len()).step_by(pr.x_cm.len() / 25) {
            println!(
                "  x {:7.2} S {:7.3} p {:7.3} ssl {:6.3} tx {:6.3} ty {:6.3}",
                pr.x_cm[m],
                pr.sinkage_cm[m],
                pr.pressure_n_per_cm2[m],
                pr.slip_sinkage_cm[m],
                pr.shear_x_n_per_cm2[m],
                pr.shear_y_n_per_cm2[m]
            );
        }
    }
}
