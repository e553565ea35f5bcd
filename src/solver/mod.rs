//! Newton–Raphson with a backtracking line search on ½Σf² of the scaled
//! residuals (MODEL.md §10, after Numerical Recipes' `newt`), with the exact
//! Jacobian from forward-mode dual numbers ([`crate::model::Jet`]).
//!
//! - this file: the options of a solve and one linearisation
//!   ([`linearise`]: residuals and exact Jacobian in one pass);
//! - `newton`: [`newton`], the building block (one solver run);
//! - `cold`: [`ColdSolve`], the fall-backs of a cold start, one Newton run
//!   per step, and the homotopy in K ([`KHomotopy`]);
//! - `finish`: [`finish`] turns an outcome into a [`crate::Solution`], with
//!   the physical-sanity check ([`Unphysical`]).
//!
//! The public entry points (`solve`, `solve_warm`) are in [`crate::driver`].

use crate::dual::Dual;
use crate::model::{Detail, Jet, LAMBDA, Model, N_UNKNOWNS, Workspace};
use nalgebra::{SMatrix, SVector};

/// Options of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// Fill the per-node profiles of each track.
    pub profiles: bool,
    /// Convergence tolerance on the max-norm of the scaled residuals.
    pub tolerance: f64,
    /// Newton iteration limit.
    pub max_iterations: usize,
    /// When Newton and the K homotopy fail, trace the solution curve to the
    /// point (see [`crate::driver`]); this can cost as much as a sweep, so
    /// an interactive caller may turn it off and show the failure instead.
    pub continuation: bool,
    /// Give up ([`Termination::Stalled`]) when the residuals' 2-norm is
    /// still above [`STALL_RATIO`] times its value this many iterations
    /// earlier; 0 never gives up early. For the many tries of a sweep,
    /// where a failing run is common and another start follows; a single
    /// solve keeps its full iteration limit.
    pub stall_window: usize,
    /// The line search gives up ([`Termination::StepTooSmall`]) below this
    /// fraction of the Newton step. A sweep's tries use
    /// [`TRY_MIN_STEP`] for their restarts: converging runs almost never
    /// accept a step below 1e-3 (33 of 9,036 accepted steps, measured on 60
    /// curves), failing runs do so in a quarter of their iterations, each
    /// after several backtracking evaluations. (The curve's natural steps
    /// keep 1e-6: at a kink of the residual, e.g. K = 1.6, i_o = 0.6, a
    /// converging run crosses it with a step of 1e-5.)
    pub min_step: f64,
    /// Find each evaluation's span roots (MODEL.md G4) by Newton from
    /// those of the evaluation before, confirming a converged point on the
    /// bracketed roots (see [`newton`]): the same points for fewer marches
    /// of the span. Off: every evaluation brackets every root.
    pub warm_spans: bool,
}

/// [`SolveOptions::min_step`] of a single solve.
pub const MIN_STEP: f64 = 1e-6;

/// [`SolveOptions::min_step`] of a sweep's many tries.
pub const TRY_MIN_STEP: f64 = 1e-3;

/// See [`SolveOptions::stall_window`]: a run whose residual 2-norm has not
/// fallen by 1 % in that many iterations is taken as lost. The 2-norm,
/// not the max-norm, because the line search makes ½Σf² fall at every
/// step while the max-norm may rise for a while in a run that converges
/// (K = 2.2, i_o = 0.04 went 7.3e-3 → 9.5e-3 → converged). Measured on the
/// tracer's Newton runs of 80 curves (four presets, K = 1.3…5, four grids)
/// without this test: 91 % of their Newton work was in runs that failed;
/// 6 of 4,071 converging runs were this flat over 5 iterations (their
/// points were reached another way: with the test the 80 curves lose no
/// point), and the test saves a quarter of the Newton work.
pub const STALL_RATIO: f64 = 0.99;

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            profiles: false,
            tolerance: 1e-10,
            max_iterations: 60,
            continuation: true,
            stall_window: 0,
            min_step: MIN_STEP,
            warm_spans: true,
        }
    }
}

pub type Vector = SVector<f64, N_UNKNOWNS>;
pub type Matrix = SMatrix<f64, N_UNKNOWNS, N_UNKNOWNS>;

/// Residuals with their Jacobian at one point.
#[derive(Debug, Clone)]
pub struct Linearised {
    pub f: Vector,
    /// `∂f/∂u`.
    pub jac: Matrix,
    /// `∂f/∂λ`.
    pub dlambda: Vector,
    pub pitch_residual_ncm: f64,
    /// What the same evaluation gives beyond the residuals (no profiles),
    /// so a converged point's outputs need no evaluation of their own
    /// ([`finish`]).
    pub detail: Box<Detail>,
    /// Whether its span roots were found from the evaluation before
    /// ([`Workspace::warm_spans`]) rather than bracketed: such an
    /// evaluation is confirmed before a point stands on it ([`confirm`]).
    pub warm_roots: bool,
}

/// Evaluate residuals and Jacobian in one dual-number pass.
pub fn linearise(
    model: &Model,
    u: &Vector,
    lambda: f64,
    ws: &mut Workspace,
) -> Result<Linearised, String> {
    let uj: [Jet; N_UNKNOWNS] = std::array::from_fn(|k| Dual::var(u[k], k));
    let mut detail = Box::<Detail>::default();
    let warm_roots = ws.warm_spans && ws.span_base.valid;
    let ev = model.residuals(&uj, Dual::var(lambda, LAMBDA), ws, Some(&mut detail))?;
    let mut f = Vector::zeros();
    let mut jac = Matrix::zeros();
    let mut dl = Vector::zeros();
    for (r, res) in ev.residuals.iter().enumerate() {
        f[r] = res.re;
        for c in 0..N_UNKNOWNS {
            jac[(r, c)] = res.eps[c];
        }
        dl[r] = res.eps[LAMBDA];
    }
    Ok(Linearised {
        f,
        jac,
        dlambda: dl,
        pitch_residual_ncm: ev.pitch_residual_ncm.re,
        detail,
        warm_roots,
    })
}

/// Residuals only (real arithmetic).
pub fn residuals(
    model: &Model,
    u: &Vector,
    lambda: f64,
    ws: &mut Workspace,
) -> Result<(Vector, f64), String> {
    let ua: [f64; N_UNKNOWNS] = std::array::from_fn(|k| u[k]);
    let ev = model.residuals(&ua, lambda, ws, None)?;
    Ok((
        Vector::from_column_slice(&ev.residuals),
        ev.pitch_residual_ncm,
    ))
}

/// Largest allowed change of each unknown in one Newton step.
pub fn step_caps(model: &Model) -> Vector {
    let d = model.params.vehicle.contact_length_cm;
    Vector::from_column_slice(&[0.25 * d, 0.25 * d, 0.2, 1.0, 0.5, 0.5 * d])
}

mod cold;
mod finish;
mod newton;

pub use cold::*;
pub use finish::*;
pub use newton::*;

#[cfg(test)]
mod tests {
    use super::*;

    /// The model bulldozer at K = 1.6, i_o = 0.2: its model, a workspace
    /// that has solved it, and the root.
    fn bulldozer_root() -> (Model, Workspace, Vector) {
        let p = crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params;
        let model = Model::new(&p);
        let mut ws = model.workspace();
        let out = solve_cold(&model, 0.2, &mut ws, &SolveOptions::default());
        assert!(out.converged());
        (model, ws, out.u)
    }

    /// `confirm` re-evaluates on the bracketed span roots exactly when the
    /// evaluation was made with warm roots and meets the test, and leaves
    /// warm roots off after it.
    #[test]
    fn confirm_re_evaluates_a_warm_converged_point_on_bracketed_roots() {
        let (model, mut ws, u) = bulldozer_root();
        // A point next to the root, so that its warm roots start close.
        let near = u * (1.0 + 1e-6);
        ws.warm_spans = true;
        let warm = linearise(&model, &near, 0.2, &mut ws).unwrap();
        let before = ws.evaluations;
        let kept = confirm(&model, &near, 0.2, &mut ws, warm.clone(), |_| false).unwrap();
        assert_eq!(ws.evaluations, before, "not done: no evaluation");
        assert!(ws.warm_spans);
        assert_eq!(kept.f, warm.f);
        let confirmed = confirm(&model, &near, 0.2, &mut ws, warm.clone(), |_| true).unwrap();
        assert_eq!(
            ws.evaluations,
            before + 1,
            "done on warm roots: one evaluation"
        );
        assert!(!ws.warm_spans, "bracketed from here on");
        let exact = linearise(&model, &near, 0.2, &mut model.workspace()).unwrap();
        // The same to the node solves' tolerance (their first guesses differ).
        let d = (confirmed.f - exact.f).amax();
        assert!(d < 1e-14, "the bracketed evaluation: {d:e}");
        let again = confirm(&model, &near, 0.2, &mut ws, confirmed.clone(), |_| true).unwrap();
        assert_eq!(ws.evaluations, before + 1, "already bracketed: none");
        assert_eq!(again.f, confirmed.f);
    }

    /// A Newton run whose iterate is within `CONFIRM_AHEAD` makes its next
    /// evaluation on bracketed roots, and that one confirms the point: from
    /// next to a root, two evaluations (the start on warm roots, the step's
    /// on bracketed ones), not three.
    #[test]
    fn a_step_from_near_the_root_is_its_own_confirmation() {
        let (model, mut ws, u) = bulldozer_root();
        let near = u * (1.0 + 1e-8);
        let before = ws.evaluations;
        let run = newton(&model, near, 0.2, &mut ws, &SolveOptions::default());
        assert!(run.converged());
        assert_eq!(ws.evaluations - before, 2);
        assert!(
            !run.last.unwrap().warm_roots,
            "the point stands on bracketed roots"
        );
        let (f, _) = residuals(&model, &near, 0.2, &mut model.workspace()).unwrap();
        let start_norm = f.amax();
        assert!(
            start_norm > 1e-10 && start_norm < CONFIRM_AHEAD,
            "{start_norm:e}"
        );
        assert!(!ws.warm_spans, "warm roots end with the run");
    }

    /// The sanity check's findings are in plain words with units: a point
    /// of the model bulldozer moved off the physical branch by hand.
    #[test]
    fn unphysical_points_say_what_is_wrong() {
        let p = crate::preset::load_builtin("model_bulldozer")
            .unwrap()
            .params;
        let model = Model::new(&p);
        let sol = crate::solve(&p);
        let mut pt = sol.point.unwrap();
        assert!(unphysical(p.vehicle.contact_length_cm, &pt).is_empty());
        pt.pole_x_cm = -31.0;
        pt.outer.sinkage_front_cm = -0.31;
        pt.inner.normal_force_n = 0.0;
        pt.pitch_rad = 12f64.to_radians();
        let w = sanity_warnings(&model, &pt);
        assert_eq!(
            w,
            [
                "turning centre outside the track: the pole x_p = -31.00 cm lies beyond the ends of the contact (±16.50 cm)",
                "front of the outer track 0.310 cm above the soil",
                "the inner track carries no load",
                "pitched 12.0°, more than a steady turn allows (±10°)",
            ]
        );
        let reasons: Vec<&str> = unphysical(p.vehicle.contact_length_cm, &pt)
            .iter()
            .map(Unphysical::reason)
            .collect();
        assert_eq!(reasons[1], "a track above the soil");
    }
}
