fn main() {
    for id in trackturn::preset::builtin_ids() {
        let p = trackturn::preset::load_builtin(id).unwrap();
        let t = std::time::Instant::now();
        let s = trackturn::solve(&p.params);
        print!(
            "{id}: {} it {} in {:?}",
            s.report.termination,
            s.report.iterations,
            t.elapsed()
        );
        if let Some(pt) = &s.point {
            print!(
                " T4 {:.1} ii {:.3} R {:.1} xp {:.2} roll {:.3} pitch {:.3} Sfo {:.2} Sro {:.2} Sfi {:.2} Sri {:.2} warn {:?}",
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
                pt.warnings
            );
        }
        println!();
    }
}
