//! Every guided experiment (`trackturn::experiments`) starts from a case
//! that solves, and what it tells the student to watch is what the model
//! does: each claim of its text is checked here.

use trackturn::experiments::{self, Experiment};
use trackturn::preset::Preset;
use trackturn::{Mode, OperatingPoint, Params, solve};

fn params(e: &Experiment) -> Params {
    Preset::try_from(e.case.raw_preset().unwrap())
        .unwrap()
        .params
}

fn point(p: &Params, k: f64, io: f64) -> OperatingPoint {
    let mut p = p.clone();
    p.operation.steering_ratio = k;
    p.operation.mode = Mode::OuterSlip(io);
    let sol = solve(&p);
    let pt = sol
        .converged_point()
        .unwrap_or_else(|| panic!("K {k}, i_o {io}: {:?}", sol.report.termination))
        .clone();
    let wrong = trackturn::solver::unphysical(p.vehicle.contact_length_cm, &pt);
    assert!(wrong.is_empty(), "K {k}, i_o {io}: {wrong:?}");
    pt
}

fn experiment(id: &str) -> &'static Experiment {
    experiments::find(id).unwrap_or_else(|| panic!("no experiment {id}"))
}

#[test]
fn every_experiment_starts_from_a_case_that_solves() {
    assert!(experiments::all().len() >= 5);
    for e in experiments::all() {
        let p = params(e);
        let pt = point(&p, e.case.steering_ratio, e.case.outer_slip);
        assert!(pt.turning_radius_cm.is_finite(), "{}", e.id);
        assert!(!e.change.is_empty() && !e.watch.is_empty(), "{}", e.id);
        assert!(e.title.ends_with('?'), "{}", e.title);
    }
    let mut ids: Vec<_> = experiments::all().iter().map(|e| e.id).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), experiments::all().len());
}

const SLIPS: [f64; 6] = [0.1, 0.2, 0.35, 0.5, 0.65, 0.8];

/// F1: inner shallower at K = 1.6, deeper at K = 3.2, and shallower again
/// at 3.2 without lateral slip sinkage.
#[test]
fn sinkage_experiment() {
    let p = params(experiment("sinkage"));
    for io in SLIPS {
        let pt = point(&p, 1.6, io);
        assert!(
            pt.inner.sinkage_rear_cm < pt.outer.sinkage_rear_cm,
            "1.6/{io}"
        );
        assert!(
            pt.inner.sinkage_front_cm < pt.outer.sinkage_front_cm,
            "1.6/{io}"
        );
    }
    for io in [0.5, 0.65, 0.8] {
        let pt = point(&p, 3.2, io);
        assert!(
            pt.inner.sinkage_rear_cm > pt.outer.sinkage_rear_cm,
            "3.2/{io}"
        );
    }
    let mut no_lat = p.clone();
    no_lat.soil.slip_sinkage_lat.c0 = 0.0;
    let pt = point(&no_lat, 3.2, 0.5);
    assert!(pt.inner.sinkage_rear_cm < pt.outer.sinkage_rear_cm);
}

/// F2: T4 rises with slip toward ≈ 290 N, and is largest for the smallest K.
#[test]
fn drawbar_pull_experiment() {
    let p = params(experiment("drawbar_pull"));
    let t4: Vec<f64> = SLIPS
        .iter()
        .map(|&io| point(&p, 1.6, io).drawbar_pull_n)
        .collect();
    assert!(t4.windows(2).all(|w| w[1] > w[0]), "{t4:?}");
    let gains: Vec<f64> = t4.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(
        gains.last().unwrap() < &(gains[1] / 3.0),
        "no levelling: {gains:?}"
    );
    assert!((260.0..320.0).contains(t4.last().unwrap()), "{t4:?}");
    let at = |k| point(&p, k, 0.5).drawbar_pull_n;
    assert!(at(1.6) > at(2.2) && at(2.2) > at(3.2));
}

/// F3: i_i on a straight line in i_o above 0.2, slope ≈ 1.07, below i_o.
#[test]
fn inner_slip_experiment() {
    let p = params(experiment("inner_slip"));
    let pts: Vec<(f64, f64)> = SLIPS[1..]
        .iter()
        .map(|&io| (io, point(&p, 1.6, io).inner_slip))
        .collect();
    let (x0, y0) = pts[0];
    let (x1, y1) = *pts.last().unwrap();
    let slope = (y1 - y0) / (x1 - x0);
    assert!((1.0..1.15).contains(&slope), "slope {slope}");
    for &(x, y) in &pts {
        assert!(y < x, "i_i {y} at i_o {x}");
        let line = y0 + slope * (x - x0);
        assert!((y - line).abs() < 0.03, "{y} off the line {line} at {x}");
    }
}

/// F4: R larger for smaller K at equal slip; rising with slip (no minimum).
#[test]
fn turning_radius_experiment() {
    let p = params(experiment("turning_radius"));
    let r = |k, io| point(&p, k, io).turning_radius_cm;
    for io in [0.5, 0.65, 0.8] {
        assert!(r(1.6, io) > r(2.2, io) && r(2.2, io) > r(3.2, io), "{io}");
    }
    let rs: Vec<f64> = [0.05, 0.1, 0.2, 0.35, 0.5, 0.65, 0.8]
        .iter()
        .map(|&io| r(1.6, io))
        .collect();
    assert!(rs.windows(2).all(|w| w[1] > w[0]), "{rs:?}");
}

/// F5: M falls from i_o 0.2 on (≈ 290 → 30 N·cm), rises below 0.2.
#[test]
fn turning_moment_experiment() {
    let p = params(experiment("turning_moment"));
    let m: Vec<f64> = SLIPS[1..]
        .iter()
        .map(|&io| point(&p, 1.6, io).turning_moment_ncm)
        .collect();
    assert!(m.windows(2).all(|w| w[1] < w[0]), "{m:?}");
    assert!(
        (250.0..330.0).contains(&m[0]) && (10.0..50.0).contains(m.last().unwrap()),
        "{m:?}"
    );
    assert!(point(&p, 1.6, 0.05).turning_moment_ncm < m[0]);
}

/// Interior local maxima of the outer track's pressure profile, by x.
fn pressure_peaks(p: &Params) -> Vec<f64> {
    let mut p = p.clone();
    p.operation.mode = Mode::OuterSlip(0.2);
    let sol = trackturn::driver::solve_with(
        &p,
        &trackturn::SolveOptions {
            profiles: true,
            ..Default::default()
        },
    );
    let pt = sol.converged_point().unwrap();
    let prof = pt.outer.profile.as_ref().unwrap();
    let (x, q) = (&prof.x_cm, &prof.pressure_n_per_cm2);
    (1..x.len() - 1)
        .filter(|&i| q[i] > q[i - 1] && q[i] >= q[i + 1])
        .map(|i| x[i])
        .collect()
}

/// F6: the pressure peaks under the three road rollers; with δmax = 0 the
/// track cannot sag, and the pressure rises smoothly toward the rear.
#[test]
fn pressure_experiment() {
    let p = params(experiment("pressure"));
    let peaks = pressure_peaks(&p);
    let rollers = &p.vehicle.road_roller_x_cm;
    assert_eq!(peaks.len(), rollers.len(), "{peaks:?}");
    for (peak, roller) in peaks.iter().zip(rollers) {
        assert!(
            (peak - roller).abs() < 0.6,
            "peak {peak} vs roller {roller}"
        );
    }
    let mut stiff = p.clone();
    stiff.vehicle.max_track_deflection_cm = 0.0;
    let smooth = pressure_peaks(&stiff);
    assert!(smooth.len() <= 1, "{smooth:?}");
    for x in smooth {
        assert!(x < 0.0, "the one maximum toward the rear: {x}");
        assert!(
            rollers.iter().all(|r| (x - r).abs() > 2.0),
            "{x} at a roller"
        );
    }
}

/// Soil: the crawler sinks deeper and pulls less on dry sand than on LETE
/// sand; it turns on the clayey soil at 55 % too.
#[test]
fn soil_experiment() {
    let e = experiment("soil");
    let on = |soil| {
        let mut case = e.case;
        case.soil = Some(soil);
        let p = Preset::try_from(case.raw_preset().unwrap()).unwrap().params;
        point(&p, e.case.steering_ratio, e.case.outer_slip)
    };
    let (dry, lete) = (on("dry_sand"), on("lete_sand"));
    assert!(dry.outer.sinkage_rear_cm > 3.0 * lete.outer.sinkage_rear_cm);
    assert!(dry.drawbar_pull_n < lete.drawbar_pull_n);
    on("clayey_soil_55");
}

/// Traction angle: toward the centre R grows (≈ 66 → 91 cm) and T4 falls;
/// away from it R shrinks and the inner slip grows.
#[test]
fn traction_angle_experiment() {
    let e = experiment("traction_angle");
    let at = |deg: f64| {
        let mut p = params(e);
        p.operation.traction_angle_rad = deg.to_radians();
        point(&p, 1.6, 0.2)
    };
    let (minus, zero, plus) = (at(-20.0), at(0.0), at(20.0));
    assert!((60.0..72.0).contains(&zero.turning_radius_cm));
    assert!((85.0..97.0).contains(&plus.turning_radius_cm));
    assert!(plus.drawbar_pull_n < zero.drawbar_pull_n);
    assert!(minus.turning_radius_cm < 0.5 * zero.turning_radius_cm);
    assert!(minus.inner_slip > 3.0 * zero.inner_slip);
}

/// "How fast can it turn?": the M113 at K = 1.8, i_o = 0.2 from rest to
/// 18 km/h: the pole moves forward and the outer track takes the load,
/// steadily; sane up to 17 km/h, the pole past the front from 18 km/h.
#[test]
fn speed_experiment() {
    let e = experiment("speed");
    let base = params(e);
    assert_eq!(base.operation.outer_track_speed_cm_s, 0.0, "starts at rest");
    let at = |kmh: f64| {
        let mut p = base.clone();
        p.operation.outer_track_speed_cm_s = kmh / 0.036;
        p
    };
    let mut last: Option<OperatingPoint> = None;
    for kmh in [0.0, 3.0, 6.0, 9.0, 12.0, 15.0, 17.0] {
        let p = at(kmh);
        let pt = point(&p, 1.8, 0.2);
        if let Some(prev) = &last {
            assert!(
                pt.pole_x_cm > prev.pole_x_cm,
                "{kmh} km/h: the pole moves forward"
            );
            assert!(
                pt.load_transfer_n() > prev.load_transfer_n(),
                "{kmh} km/h: load outward"
            );
        }
        // F1 at every speed: the outer track deeper.
        assert!(pt.outer.sinkage_rear_cm > pt.inner.sinkage_rear_cm, "{kmh}");
        last = Some(pt);
    }
    let rest = point(&at(0.0), 1.8, 0.2);
    let fast = last.unwrap();
    assert!(
        (rest.pole_x_cm + 18.0).abs() < 1.0,
        "x_p at rest {}",
        rest.pole_x_cm
    );
    assert!(
        (fast.pole_x_cm - 100.0).abs() < 10.0,
        "x_p at 17 km/h {}",
        fast.pole_x_cm
    );
    assert!(
        (rest.load_transfer_n() - 900.0).abs() < 100.0,
        "{}",
        rest.load_transfer_n()
    );
    assert!(
        (fast.load_transfer_n() - 23_000.0).abs() < 1_000.0,
        "{}",
        fast.load_transfer_n()
    );
    // "A little above 17 km/h … skids sideways": at 18 km/h the pole has
    // passed the front of the contact.
    let p = at(18.0);
    let sol = solve(&p);
    let pt = sol.converged_point().expect("a converged point");
    let half = 0.5 * p.vehicle.contact_length_cm;
    assert!(pt.pole_x_cm > half, "x_p {} within ±{half}", pt.pole_x_cm);
}
