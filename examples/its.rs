use trackturn::model::*;
use trackturn::solver::*;
fn main() {
    for (id, k, io) in [
        ("m113_dry_sand", 1.6, 0.6),
        ("crawler_dozer_sandy_loam", 1.3, 0.6),
        ("m113_dry_sand", 1.3, 0.4),
    ] {
        let mut p = trackturn::preset::load_builtin(id).unwrap().params;
        p.operation.steering_ratio = k;
        p.operation.mode = trackturn::Mode::OuterSlip(io);
        let m = Model::new(&p);
        let mut ws = m.workspace();
        let o = solve_cold(&m, io, &mut ws, &SolveOptions::default());
        let ua: [f64; 6] = std::array::from_fn(|i| o.u[i]);
        let d = m.decode(&ua, io);
        let a = k * (1.0 - d.outer_slip);
        let b = 1.0 - d.inner_slip;
        println!(
            "{id} K={k} io={io}: {} |f| {:.2e} a {a:.4} b {b:.4} (a-b)/a {:.4} xp {:.2} roll {:.3}",
            o.termination,
            o.residual_norm(),
            (a - b) / a,
            d.pole_x_cm,
            d.roll_rad.to_degrees()
        );
    }
}
