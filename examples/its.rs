use trackturn::*;
fn main() {
    for id in preset::builtin_ids() {
        let base = preset::load_builtin(id).unwrap().params;
        for k in [1.0, 1.3, 1.6, 2.2] {
            for io in [0.1, 0.2, 0.4, 0.6] {
                let mut p = base.clone();
                p.operation.steering_ratio = k;
                p.operation.mode = Mode::OuterSlip(io);
                let s = solve(&p);
                if !s.converged() {
                    // does a sweep find it?
                    let spec = SweepSpec {
                        variable: SweepVariable::OuterSlip,
                        values: (1..=45).map(|j| j as f64 * 0.02).collect(),
                        steering_ratios: vec![k],
                    };
                    let c = &sweep(&p, &spec)[0];
                    let found = c
                        .points
                        .iter()
                        .find(|q| (q.given - io).abs() < 1e-9 && q.solution.converged())
                        .map(|q| q.solution.point.as_ref().unwrap().warnings.len());
                    println!(
                        "{id} K={k} io={io}: {} | sweep: {:?}",
                        s.report.termination, found
                    );
                }
            }
        }
    }
}
