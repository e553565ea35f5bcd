//! A Newton outcome made a [`Solution`]: the operating point's outputs and
//! the physical-sanity check (MODEL.md §10).

use super::*;
use crate::model::{Detail, Model, N_UNKNOWNS, Workspace, kinematics};
use crate::solution::{OperatingPoint, Solution, SolveReport, Termination, TrackResult};

/// Turn a Newton outcome into a [`Solution`] (with the sanity check).
pub fn finish(
    model: &Model,
    lambda: f64,
    out: NewtonOutcome,
    ws: &mut Workspace,
    opts: &SolveOptions,
) -> Solution {
    let p = &model.params;
    let residual_norm = out.residual_norm();
    let residuals: [f64; N_UNKNOWNS] = out
        .last
        .as_ref()
        .map_or([f64::NAN; N_UNKNOWNS], |l| std::array::from_fn(|k| l.f[k]));
    let pitch = out.last.as_ref().map_or(f64::NAN, |l| l.pitch_residual_ncm);
    let point = if !out.converged() {
        None
    } else if let Some(l) = out.last.as_ref().filter(|_| !opts.profiles) {
        // The converged evaluation's own outputs (the same u and λ).
        point_from_detail(model, &l.detail)
    } else {
        operating_point(model, &out.u, lambda, ws, opts.profiles)
    };
    let termination = if out.converged() && point.is_none() {
        Termination::NonFinite
    } else {
        diagnose(model, lambda, &out)
    };
    // The work counted includes the evaluation that gave the outputs.
    let report = SolveReport {
        termination,
        iterations: out.iterations,
        residual_norm,
        residuals,
        pitch_residual_ncm: pitch,
        evaluations: ws.evaluations,
        work_nodes: ws.work_nodes,
    };
    Solution {
        closure: p.operation.closure,
        steering_ratio: p.operation.steering_ratio,
        traction_angle_rad: p.operation.traction_angle_rad,
        report,
        point,
    }
}

/// The termination of a failed solve, made specific where the last iterate
/// says why: Newton that ends next to the straight-running limit of K3,
/// `K(1−i_o) → 1−i_i` (R → ∞), found no steady left turn there.
fn diagnose(model: &Model, lambda: f64, out: &NewtonOutcome) -> Termination {
    let k = model.params.operation.steering_ratio;
    let stalled = matches!(
        out.termination,
        Termination::IterationLimit | Termination::StepTooSmall
    );
    if !stalled || k <= 1.0 || out.last.is_none() {
        return out.termination.clone();
    }
    let ua: [f64; N_UNKNOWNS] = std::array::from_fn(|i| out.u[i]);
    let d = model.decode(&ua, lambda);
    let a = k * (1.0 - d.outer_slip);
    let b = 1.0 - d.inner_slip;
    if a > 0.0 && (a - b).abs() < 0.01 * a {
        Termination::OutsideDomain(format!(
            "no steady left turn found: Newton ({}) ended next to the straight-running limit \
             K(1−i_o) = {a:.4} ≈ 1−i_i = {b:.4} (R → ∞)",
            out.termination
        ))
    } else {
        out.termination.clone()
    }
}

/// Outputs of a converged point (MODEL.md §10), `None` if any is non-finite.
pub fn operating_point(
    model: &Model,
    u: &Vector,
    lambda: f64,
    ws: &mut Workspace,
    profiles: bool,
) -> Option<OperatingPoint> {
    let ua: [f64; N_UNKNOWNS] = std::array::from_fn(|k| u[k]);
    let mut det = Detail {
        profiles_wanted: profiles,
        ..Detail::default()
    };
    model.residuals(&ua, lambda, ws, Some(&mut det)).ok()?;
    point_from_detail(model, &det)
}

/// The operating point of a converged evaluation's [`Detail`] (with the
/// per-node profiles if it has them), with its sanity warnings; `None` if
/// a reported number is not finite.
pub fn point_from_detail(model: &Model, det: &Detail) -> Option<OperatingPoint> {
    let p = &model.params;
    let v = &p.vehicle;
    let dec = det.decoded;
    let outer = track_result(
        det,
        &det.outer,
        [dec.outer_slip, det.outer_front_cm, det.outer_rear_cm],
        &det.deflection_outer_cm,
        &det.profile_outer,
        v.contact_length_cm,
    );
    let inner = track_result(
        det,
        &det.inner,
        [dec.inner_slip, dec.front_inner_cm, dec.rear_inner_cm],
        &det.deflection_inner_cm,
        &det.profile_inner,
        v.contact_length_cm,
    );
    let k = p.operation.steering_ratio;
    let radius = if model.straight() {
        f64::INFINITY
    } else {
        kinematics::turning_radius_cm(k, v.track_gauge_cm, dec.outer_slip, dec.inner_slip)
    };
    let mut point = OperatingPoint {
        outer_slip: dec.outer_slip,
        inner_slip: dec.inner_slip,
        drawbar_pull_n: dec.drawbar_pull_n,
        turning_radius_cm: radius,
        pole_x_cm: dec.pole_x_cm,
        turning_moment_ncm: det.turning_moment_ncm,
        pitch_rad: det.pitch_rad,
        roll_rad: dec.roll_rad,
        yaw_rate_per_cm: det.omega_outer_per_cm,
        outer_track_speed_cm_s: dec.speed_cm_s,
        yaw_rate_rad_s: det.omega_outer_per_cm * dec.speed_cm_s,
        centrifugal_n: det.centrifugal_n,
        outer,
        inner,
        warnings: vec![],
    };
    if !reported_finite(&point) || (k > 1.0 && !radius.is_finite()) {
        return None;
    }
    point.warnings = sanity_warnings(model, &point);
    Some(point)
}

/// One track's result from its resultants (MODEL.md R1–R4) and
/// `[slip, front sinkage, rear sinkage]`; its eccentricity is the normal
/// load's centre from the first moment, as a fraction of the contact
/// length `d` (0 where unloaded).
fn track_result(
    det: &Detail,
    f: &crate::model::track::TrackForces<f64>,
    [slip, front, rear]: [f64; 3],
    defl: &[f64],
    prof: &crate::solution::Profile,
    d: f64,
) -> TrackResult {
    TrackResult {
        slip,
        sinkage_front_cm: front,
        sinkage_rear_cm: rear,
        normal_force_n: f.normal_n,
        thrust_n: f.thrust_n,
        compaction_resistance_n: f.compaction_n,
        lateral_force_n: f.lateral_n,
        eccentricity: if f.normal_n > 0.0 {
            -f.first_moment_ncm / (d * f.normal_n)
        } else {
            0.0
        },
        span_deflection_cm: defl.to_vec(),
        profile: det.profiles_wanted.then(|| prof.clone()),
    }
}

/// Whether the point's reported scalars are all finite.
fn reported_finite(point: &OperatingPoint) -> bool {
    [
        point.outer_slip,
        point.inner_slip,
        point.drawbar_pull_n,
        point.pole_x_cm,
        point.turning_moment_ncm,
        point.pitch_rad,
        point.roll_rad,
        point.outer.normal_force_n,
        point.inner.normal_force_n,
        point.outer.thrust_n,
        point.inner.thrust_n,
    ]
    .iter()
    .all(|x| x.is_finite())
}

/// The physical-sanity check of MODEL.md §10: pole within the contact,
/// sinkage ≥ 0, roll and pitch of a few degrees, both tracks loaded. A
/// point that fails is reported with these messages, never hidden.
///
/// Choice: "a few degrees" is |roll| ≤ 3° and |pitch| ≤ 10°. On the model
/// bulldozer the physical branch rolls by less than 1.5° everywhere, while
/// the second root of the full closure at high K and low slip rolls by
/// 5–9° with the inner track 2–4 cm deeper than the outer; pitch on the
/// physical branch reaches 8° at 90 % slip (rear sinkage from slip).
pub fn sanity_warnings(model: &Model, pt: &OperatingPoint) -> Vec<String> {
    unphysical(model.params.vehicle.contact_length_cm, pt)
        .iter()
        .map(Unphysical::message)
        .collect()
}

/// What makes a converged point fail the physical-sanity check (MODEL.md
/// §10), one finding each: the words a legend, a hover and the numbers
/// panel show a student.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Unphysical {
    /// The turning pole `x_p` lies beyond the ends of the track contact.
    PoleOutside { pole_x_cm: f64, half_length_cm: f64 },
    /// One end of a track is above the soil surface (negative sinkage).
    AboveSoil {
        inner: bool,
        front: bool,
        height_cm: f64,
    },
    /// A track carries no load.
    NoLoad { inner: bool },
    /// Rolled beyond [`ROLL_LIMIT_DEG`].
    Rolled { roll_deg: f64 },
    /// Pitched beyond [`PITCH_LIMIT_DEG`].
    Pitched { pitch_deg: f64 },
}

fn track_name(inner: bool) -> &'static str {
    if inner { "inner" } else { "outer" }
}

impl Unphysical {
    /// A few words for a legend entry: what is wrong, without numbers.
    pub fn reason(&self) -> &'static str {
        match self {
            Unphysical::PoleOutside { .. } => "turning centre off the track",
            Unphysical::AboveSoil { .. } => "a track above the soil",
            Unphysical::NoLoad { .. } => "a track without load",
            Unphysical::Rolled { .. } => "rolled over",
            Unphysical::Pitched { .. } => "pitched over",
        }
    }

    /// The finding in plain words, with its numbers and units.
    pub fn message(&self) -> String {
        match *self {
            Unphysical::PoleOutside {
                pole_x_cm,
                half_length_cm,
            } => format!(
                "turning centre outside the track: the pole x_p = {pole_x_cm:.2} cm lies beyond the ends of the contact (±{half_length_cm:.2} cm)"
            ),
            Unphysical::AboveSoil {
                inner,
                front,
                height_cm,
            } => format!(
                "{} of the {} track {height_cm:.3} cm above the soil",
                if front { "front" } else { "rear" },
                track_name(inner)
            ),
            Unphysical::NoLoad { inner } => {
                format!("the {} track carries no load", track_name(inner))
            }
            Unphysical::Rolled { roll_deg } => format!(
                "rolled {roll_deg:.1}°, more than a steady turn allows (±{ROLL_LIMIT_DEG}°)"
            ),
            Unphysical::Pitched { pitch_deg } => format!(
                "pitched {pitch_deg:.1}°, more than a steady turn allows (±{PITCH_LIMIT_DEG}°)"
            ),
        }
    }
}

/// The sanity check's findings at `pt` for a contact length `D` (MODEL.md
/// §10: pole within the contact, sinkage ≥ 0, both tracks loaded, |roll|
/// and pitch of a few degrees); empty where the point is physical.
pub fn unphysical(contact_length_cm: f64, pt: &OperatingPoint) -> Vec<Unphysical> {
    let half = 0.5 * contact_length_cm;
    let mut w = vec![];
    if pt.pole_x_cm.abs() > half {
        w.push(Unphysical::PoleOutside {
            pole_x_cm: pt.pole_x_cm,
            half_length_cm: half,
        });
    }
    for (inner, t) in [(false, &pt.outer), (true, &pt.inner)] {
        for (front, s) in [(true, t.sinkage_front_cm), (false, t.sinkage_rear_cm)] {
            if s < 0.0 {
                w.push(Unphysical::AboveSoil {
                    inner,
                    front,
                    height_cm: -s,
                });
            }
        }
        if t.normal_force_n <= 0.0 {
            w.push(Unphysical::NoLoad { inner });
        }
    }
    if pt.roll_rad.abs() > ROLL_LIMIT_DEG.to_radians() {
        w.push(Unphysical::Rolled {
            roll_deg: pt.roll_rad.to_degrees(),
        });
    }
    if pt.pitch_rad.abs() > PITCH_LIMIT_DEG.to_radians() {
        w.push(Unphysical::Pitched {
            pitch_deg: pt.pitch_rad.to_degrees(),
        });
    }
    w
}
