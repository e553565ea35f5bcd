//! What a solve returns: the solver report and, when it converged, the
//! operating point with per-track resultants and optional per-node profiles
//! (MODEL.md §10, "Outputs").
//!
//! A point that did not converge carries no numbers (`point` is `None`), so
//! nothing downstream can plot or print a stale or non-finite value as if it
//! were a result.

use crate::params::Closure;
use serde::{Deserialize, Serialize};

/// Why the solver stopped (after argmin's termination reasons).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Termination {
    /// Scaled residual max-norm below tolerance.
    Converged,
    /// The iteration limit was reached before convergence.
    IterationLimit,
    /// The line search could not reduce ½Σf² any further (a local minimum of
    /// the merit function that is not a root, or a non-smooth point).
    StepTooSmall,
    /// The Jacobian was singular to working precision.
    SingularJacobian,
    /// The requested point lies outside the model's domain (MODEL.md K3 and
    /// §2); the message says which condition failed.
    OutsideDomain(String),
    /// A residual or unknown became non-finite.
    NonFinite,
    /// The solve used up its work budget (node solves of the march, so the
    /// same on every machine) before reaching a point; `evaluations` is the
    /// number of residual evaluations it made.
    WorkBudget { evaluations: u64 },
    /// A sweep value no traced branch reached and that no fresh start
    /// solved either (`starts` Newton runs: from the neighbouring points of
    /// the curve, from the static guess, at a grid end the K homotopy);
    /// `last` is how the last one ended. Where a curve has a gap (no
    /// physical solution over a range of values) its values say this.
    NotReached { starts: u32, last: Box<Termination> },
    /// Newton stopped making progress: the residuals did not fall by 1 %
    /// in `iterations` iterations (a try of a sweep, which then tries
    /// another start; see `SolveOptions::stall_window`).
    Stalled { iterations: usize },
}

impl Termination {
    /// Short machine-friendly name: `converged`, `iteration_limit`, …
    pub fn code(&self) -> &'static str {
        match self {
            Termination::Converged => "converged",
            Termination::IterationLimit => "iteration_limit",
            Termination::StepTooSmall => "step_too_small",
            Termination::SingularJacobian => "singular_jacobian",
            Termination::OutsideDomain(_) => "outside_domain",
            Termination::NonFinite => "non_finite",
            Termination::WorkBudget { .. } => "work_budget",
            Termination::NotReached { .. } => "not_reached",
            Termination::Stalled { .. } => "stalled",
        }
    }
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Termination::Converged => f.write_str("converged"),
            Termination::IterationLimit => f.write_str("iteration limit reached"),
            Termination::StepTooSmall => f.write_str("line search step too small"),
            Termination::SingularJacobian => f.write_str("singular Jacobian"),
            Termination::OutsideDomain(why) => write!(f, "outside the model's domain: {why}"),
            Termination::NonFinite => f.write_str("non-finite value"),
            Termination::WorkBudget { evaluations } => write!(
                f,
                "gave up after {evaluations} residual evaluations (the work limit of one solve)"
            ),
            Termination::Stalled { iterations } => write!(
                f,
                "Newton made no progress (the residuals fell by less than 1 % in {iterations} iterations)"
            ),
            Termination::NotReached { starts, last } => write!(
                f,
                "no solution found here: the curve does not reach this value and Newton from \
                 {starts} fresh starts (the curve's neighbouring points, the static guess) did \
                 not converge (the last: {last})"
            ),
        }
    }
}

impl Termination {
    /// What happened, in words a student reads (no solver terms): the core
    /// of a failure's sentence ([`failure_words`] adds the case and what to
    /// try). The solver's own account is [`SolveReport::detail`].
    pub fn plain(&self) -> String {
        match self {
            Termination::Converged => "a steady turn was found".to_string(),
            Termination::OutsideDomain(why) => {
                format!("these inputs are outside what the model covers ({why})")
            }
            Termination::WorkBudget { .. } => {
                "no steady turn was found within the work one solve may take".to_string()
            }
            _ => "no steady turn was found".to_string(),
        }
    }
}

/// A failed solve at steering ratio `k` and the given value (`given`, in
/// words: "20 % outer slip", "a drawbar pull of 92 N") as a sentence a
/// student reads, with what to try.
pub fn failure_words(k: f64, given: &str, termination: &Termination) -> String {
    let k = format!("{k:.3}");
    let k = k.trim_end_matches('0').trim_end_matches('.');
    match termination {
        Termination::Converged => format!("A steady turn at K = {k} and {given}."),
        Termination::OutsideDomain(_) => format!(
            "At K = {k} and {given}, {}: change the input it names.",
            termination.plain()
        ),
        _ => format!(
            "No steady turn found at K = {k} and {given} on this soil. Try a smaller steering \
             ratio K, another slip or pull, or a firmer soil: the vehicle may not be able to \
             turn here at all."
        ),
    }
}

/// The given value of `mode` in words: "20 % outer slip" or "a drawbar pull
/// of 92.0 N" (the pull as `pull` formats it from N).
pub fn given_words(mode: crate::params::Mode, pull: impl Fn(f64) -> String) -> String {
    match mode {
        crate::params::Mode::OuterSlip(i) => {
            let pct = format!("{:.1}", 100.0 * i);
            format!(
                "{} % outer slip",
                pct.trim_end_matches('0').trim_end_matches('.')
            )
        }
        crate::params::Mode::DrawbarPull(t) => format!("a drawbar pull of {}", pull(t)),
    }
}

/// The solver's account of one solve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolveReport {
    pub termination: Termination,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Max-norm of the six scaled residuals at the last iterate (NaN if none
    /// could be evaluated).
    pub residual_norm: f64,
    /// The six scaled residuals at the last iterate (eqs. 1–5 and the
    /// closure), for the classroom's "numbers" view.
    pub residuals: [f64; 6],
    /// Pitch-moment residual, eq. 6b, N·cm (nonzero under the `paper` closure).
    pub pitch_residual_ncm: f64,
    /// Residual evaluations spent; for a sweep point, those its curve spent
    /// since the curve's previous point (so a curve's points add up to its
    /// work, but for the tries of its last search for sane points that
    /// found none after its last point: `Tracer::unreported`).
    pub evaluations: u64,
    /// Node solves of the pressure march spent (for a sweep point, as
    /// `evaluations`): what the work budget of a solve bounds
    /// (`model::SOLVE_WORK_NODES`).
    pub work_nodes: u64,
}

impl SolveReport {
    pub fn converged(&self) -> bool {
        self.termination == Termination::Converged
    }

    /// The solver's own account, for JSON (`detail`) and hovers: "line
    /// search step too small after 32 iterations (scaled residual norm
    /// 2.85e-2)".
    pub fn detail(&self) -> String {
        format!(
            "{} after {} iterations (scaled residual norm {:.3e})",
            self.termination, self.iterations, self.residual_norm
        )
    }
}

/// Per-node profiles along one track, front (x = +D/2) to rear.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Profile {
    pub x_cm: Vec<f64>,
    /// Total sinkage `S(x)` of the track bottom (G3/G4).
    pub sinkage_cm: Vec<f64>,
    pub pressure_n_per_cm2: Vec<f64>,
    /// Accumulated slip sinkage `S_sl` (P2).
    pub slip_sinkage_cm: Vec<f64>,
    /// Resultant shear displacement `|j|` (J1).
    pub shear_displacement_cm: Vec<f64>,
    pub shear_x_n_per_cm2: Vec<f64>,
    pub shear_y_n_per_cm2: Vec<f64>,
}

/// Resultants of one track (MODEL.md R1–R4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackResult {
    pub slip: f64,
    pub sinkage_front_cm: f64,
    pub sinkage_rear_cm: f64,
    /// `P`, N.
    pub normal_force_n: f64,
    /// `T3`, N.
    pub thrust_n: f64,
    /// `T2`, N.
    pub compaction_resistance_n: f64,
    /// `F`, N, positive toward the turning centre.
    pub lateral_force_n: f64,
    /// `e`, fraction of D, positive rearward.
    pub eccentricity: f64,
    /// Span deflections `δ_j`, cm, front to rear (G4).
    pub span_deflection_cm: Vec<f64>,
    pub profile: Option<Profile>,
}

/// A converged operating point (MODEL.md §10, "Outputs").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OperatingPoint {
    pub outer_slip: f64,
    pub inner_slip: f64,
    pub drawbar_pull_n: f64,
    /// Centreline turning radius `R`, cm; infinite for straight running.
    pub turning_radius_cm: f64,
    /// `x_p`, cm.
    pub pole_x_cm: f64,
    /// `M`, N·cm.
    pub turning_moment_ncm: f64,
    /// `θt`, rad, nose-up positive.
    pub pitch_rad: f64,
    /// `θlat`, rad, outer track lower positive.
    pub roll_rad: f64,
    /// `ω/V_to`, yaw rate per unit theoretical outer-track speed, 1/cm.
    pub yaw_rate_per_cm: f64,
    /// `V_to`, theoretical speed of the outer track, cm/s (MODEL.md §8a).
    pub outer_track_speed_cm_s: f64,
    /// `ω = Ω_o·V_to`, yaw rate, rad/s (S1).
    pub yaw_rate_rad_s: f64,
    /// `(F_cx, F_cy)`, the centrifugal force at the centre of gravity, N,
    /// body axes (S3).
    pub centrifugal_n: [f64; 2],
    pub outer: TrackResult,
    pub inner: TrackResult,
    /// Physical-sanity findings (MODEL.md §10); empty when the point is sane.
    pub warnings: Vec<String>,
}

/// The result of one solve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    pub closure: Closure,
    pub steering_ratio: f64,
    pub traction_angle_rad: f64,
    pub report: SolveReport,
    /// `Some` only when the solve converged.
    pub point: Option<OperatingPoint>,
}

impl Solution {
    pub fn converged(&self) -> bool {
        self.report.converged() && self.point.is_some()
    }

    /// The operating point if the solve converged (never a point of a
    /// failed solve).
    pub fn converged_point(&self) -> Option<&OperatingPoint> {
        self.point.as_ref().filter(|_| self.converged())
    }
}

impl OperatingPoint {
    /// `|F_c|`, the centrifugal force, N (MODEL.md S5).
    pub fn centrifugal_force_n(&self) -> f64 {
        self.centrifugal_n[0].hypot(self.centrifugal_n[1])
    }

    /// `ω²·R / g`, the lateral acceleration of the centreline at the pole,
    /// in g (MODEL.md S5); 0 running straight (ω = 0, R = ∞).
    pub fn lateral_acceleration_g(&self) -> f64 {
        if self.yaw_rate_rad_s == 0.0 {
            0.0
        } else {
            self.yaw_rate_rad_s.powi(2) * self.turning_radius_cm / crate::model::GRAVITY_CM_S2
        }
    }

    /// `P_o − P_i`, the load the turn moves onto the outer track, N
    /// (MODEL.md S5).
    pub fn load_transfer_n(&self) -> f64 {
        self.outer.normal_force_n - self.inner.normal_force_n
    }

    /// `ω·R`, the forward speed of the vehicle's centre along its path,
    /// cm/s (its velocity about O is `ω·(R, −x_p)` in body axes, K6).
    pub fn vehicle_speed_cm_s(&self) -> f64 {
        if self.yaw_rate_rad_s == 0.0 {
            (1.0 - self.outer_slip) * self.outer_track_speed_cm_s
        } else {
            self.yaw_rate_rad_s * self.turning_radius_cm
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Mode;

    #[test]
    fn a_failure_is_said_with_its_case_and_what_to_try() {
        let given = given_words(Mode::OuterSlip(0.2), |_| unreachable!());
        assert_eq!(given, "20 % outer slip");
        let pull = given_words(Mode::DrawbarPull(92.0), |t| format!("{t} N"));
        assert_eq!(pull, "a drawbar pull of 92 N");
        let w = failure_words(1.6, &given, &Termination::StepTooSmall);
        assert!(
            w.starts_with("No steady turn found at K = 1.6 and 20 % outer slip on this soil. Try"),
            "{w}"
        );
        let out = failure_words(
            2.25,
            &given,
            &Termination::OutsideDomain("the pole is off the track".into()),
        );
        assert_eq!(
            out,
            "At K = 2.25 and 20 % outer slip, these inputs are outside what the model covers (the pole is off the track): change the input it names."
        );
        // No solver words in the plain sentence.
        for t in [
            Termination::IterationLimit,
            Termination::NonFinite,
            Termination::SingularJacobian,
        ] {
            let w = failure_words(1.6, &given, &t);
            assert!(
                !w.contains("Newton") && !w.contains("Jacobian") && !w.contains("iteration"),
                "{w}"
            );
        }
    }
}
