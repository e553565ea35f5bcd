//! The rounds of a fit: the optimiser run on the rows' problem from a
//! start, the rows compared at its best values, and a new round where the
//! comparison puts them on better roots (see the module doc of
//! [`crate::fit`]); the fit at the optimum with its statistics.

use levenberg_marquardt::{LevenbergMarquardt, MinimizationReport, TerminationReason};
use nalgebra_lm::DVector;

use super::bounds::Free;
use super::problem::{Entry, Evaluation, Problem};
use super::{Estimate, Fit, FitError, Progress, QuantityFit, stats, stop};
use crate::measured::curves::CurveRows;
use crate::measured::{self, Comparison, Measurements};
use crate::output::Output;
use crate::preset::{Preset, RawPreset};
use crate::solution::OperatingPoint;

fn termination_words(t: &TerminationReason) -> String {
    match t {
        TerminationReason::Converged { ftol, xtol } => match (ftol, xtol) {
            (true, _) => "converged: the sum of squares no longer falls".to_string(),
            (_, true) => "converged: the parameters no longer move".to_string(),
            _ => "converged".to_string(),
        },
        TerminationReason::Orthogonal => {
            "converged: the residuals are orthogonal to the Jacobian (a minimum)".to_string()
        }
        TerminationReason::ResidualsZero => {
            "converged: the model meets every measurement".to_string()
        }
        TerminationReason::LostPatience => "stopped: the evaluation limit was reached".to_string(),
        TerminationReason::User(s) => format!("stopped: {s}"),
        TerminationReason::Numerical(s) => format!(
            "stopped: the model could not be evaluated ({s}); the last values that solved are kept"
        ),
        other => format!("stopped: {other:?}"),
    }
}

/// The optimiser's first trust region, as a multiple of the scaled
/// parameter vector (MINPACK's `factor`; its default is 100, and it
/// suggests 0.1 to 100). A long first step lands on the plateau of stiff
/// soils (k1 large, where the sinkage and so the residuals hardly depend on
/// k1) and stops in a false minimum there. Measured on the shipped data
/// set, fitting k1, mr_L and mr_T from 11 random starts within 0.55–1.5
/// times the true constants: 9 reached the noise floor with 0.1, 6 with 1
/// and with 100.
const STEP_BOUND: f64 = 0.1;

/// The comparison's roots at the best values count as the fit's where
/// its sum of squares is within this (in the misfit's unit) of the fit's:
/// rows next to a switch of the model can sit on a neighbouring root in
/// the comparison (steps of 0.1–0.6 in the sum of squares of 200 rows,
/// see [`DECREMENT_TOLERANCE`]), and a new round of the optimiser from
/// them cannot move the estimates by more than about half a standard
/// error; a larger difference starts one. Where the run measured a larger
/// noise floor ([`stop::Stopping::noise`], the largest jump of a probe),
/// twice that is the tolerance (the comparison's rows differ from the
/// fit's by a few such jumps; measured on 1,000 model-made rows: probes
/// off by 0.81, the comparison by 1.38), up to [`ROOTS_CAP`].
const ROOTS_TOLERANCE: f64 = 0.5;

/// The most the comparison's sum of squares may differ from the fit's at
/// the same values for its roots to count as the fit's: two units (about
/// 1.4 standard errors of a move).
const ROOTS_CAP: f64 = 2.0;

/// Rounds of the optimiser at most (see [`fit_observed`]): a new round only
/// where the compared rows sit on other roots than the fit's.
const MAX_ROUNDS: usize = 3;

/// What every round of a fit shares: the case, the data and its curves,
/// the free parameters and the entries used.
pub(super) struct Setup<'a> {
    pub(super) base: &'a RawPreset,
    pub(super) data: &'a Measurements,
    pub(super) curves: &'a [CurveRows],
    pub(super) vars: &'a [Free],
    pub(super) entries: &'a [Entry],
    pub(super) all_sigma: bool,
}

impl<'a> Setup<'a> {
    /// The problem of a round from `theta` with the rows at `start_points`
    /// (solved there already), after `evaluations` of the rounds before.
    fn problem<'o>(
        &self,
        theta: &DVector<f64>,
        start_points: Vec<Option<OperatingPoint>>,
        evaluations: usize,
        observe: &'o mut dyn FnMut(Progress),
    ) -> Problem<'a, 'o> {
        Problem {
            base: self.base,
            data: self.data,
            curves: self.curves,
            free: self.vars,
            entries: self.entries,
            theta: theta.clone(),
            evaluation: None,
            best: None,
            previous_best: None,
            start_points,
            evaluations,
            stopping: stop::Stopping::new(!self.all_sigma),
            halted: false,
            observe,
        }
    }

    /// How much lower the compared roots' sum of squares must be than the
    /// fit's `ssr` (of `m` entries) for a new round ([`ROOTS_TOLERANCE`]),
    /// the round having measured the noise floor `noise`.
    fn roots_tolerance(&self, ssr: f64, m: usize, noise: Option<f64>) -> f64 {
        let n = self.vars.len();
        let unit = if self.all_sigma || m <= n {
            1.0
        } else {
            ssr / (m - n) as f64
        };
        (ROOTS_TOLERANCE * unit)
            .max(2.0 * noise.unwrap_or(0.0))
            .min(ROOTS_CAP * unit)
    }
}

/// One round of the optimiser from `theta` on `problem`: its problem and
/// report after, and the best values that solved with their evaluation
/// and sum of squares.
#[allow(clippy::type_complexity)]
fn run_round<'a, 'o>(
    mut problem: Problem<'a, 'o>,
    theta: &DVector<f64>,
) -> Result<
    (
        Problem<'a, 'o>,
        MinimizationReport<f64>,
        (DVector<f64>, std::rc::Rc<Evaluation>, f64),
    ),
    FitError,
> {
    problem.begin(theta);
    if problem.evaluation.is_none() {
        return Err(FitError::Start(
            "some measured row has no steady turn at the starting values".into(),
        ));
    }
    let (problem, report) = LevenbergMarquardt::new()
        .with_stepbound(STEP_BOUND)
        .with_patience(30)
        .minimize(problem);
    let best = problem
        .best
        .clone()
        .ok_or_else(|| FitError::Start("the fit ended where the model does not solve".into()))?;
    Ok((problem, report, best))
}

/// Where the optimiser's rounds ended: the last round's problem and
/// report, the best values θ, their evaluation, and the comparison at
/// them (`None` where the fitted preset does not validate).
pub(super) struct Optimum<'a, 'o> {
    problem: Problem<'a, 'o>,
    report: MinimizationReport<f64>,
    theta: DVector<f64>,
    eval: Evaluation,
    comparison: Option<Comparison>,
}

/// Rounds of the optimiser from `theta0`, the rows starting at
/// `start_points`: after each, the rows are solved at the best values as
/// `measured::compare` solves them (along their curves), which is what the
/// app and `compare` show for these constants. Where rows sit there on
/// other roots of the model than the fit followed them to, and the sum of
/// squares on those is lower by more than the tolerance
/// ([`ROOTS_TOLERANCE`]), the fit goes on from them; where it is higher
/// (the fit's rows found better roots of the same values) the estimates
/// stand. The last round's values are the answer, and the misfit and the
/// standard errors are those of the compared roots, which the app shows.
pub(super) fn optimise<'a, 'o>(
    setup: &Setup<'a>,
    start_points: Vec<Option<OperatingPoint>>,
    theta0: DVector<f64>,
    observe: &'o mut dyn FnMut(Progress),
) -> Result<Optimum<'a, 'o>, FitError> {
    let mut start_points = start_points;
    let mut theta_start = theta0;
    let mut evaluations = 0;
    let mut observe = observe;
    let mut round = 0;
    loop {
        round += 1;
        let problem = setup.problem(&theta_start, start_points, evaluations, observe);
        let (problem, report, (theta, best, ssr)) = run_round(problem, &theta_start)?;
        let comparison = Preset::try_from(best.raw.clone())
            .ok()
            .map(|p| measured::compare(&p.params, setup.data));
        let compared = comparison.as_ref().and_then(|c| {
            problem.evaluation_at(best.raw.clone(), best.values.clone(), c.points.clone())
        });
        let Some(compared) = compared else {
            let eval = (*best).clone();
            return Ok(Optimum {
                problem,
                report,
                theta,
                eval,
                comparison,
            });
        };
        let m = compared.residuals.len();
        let tolerance = setup.roots_tolerance(ssr, m, problem.stopping.noise());
        // Roots on which the sum of squares is lower at these values by
        // more than the tolerance: the optimiser goes on from them.
        let better_roots = ssr - compared.ssr() > tolerance;
        if !better_roots || round == MAX_ROUNDS {
            let eval = compared;
            return Ok(Optimum {
                problem,
                report,
                theta,
                eval,
                comparison,
            });
        }
        start_points = compared.points.clone();
        theta_start = theta;
        evaluations = problem.evaluations;
        observe = problem.observe;
    }
}

/// The fit at the optimum (module doc): the estimates with their standard
/// errors and correlations, χ²/ν over the `points` entries used, and the
/// agreement per quantity before and after.
pub(super) fn fit_at_optimum(
    optimum: Optimum<'_, '_>,
    vars: &[Free],
    points: usize,
    left_out: Vec<Output>,
    all_sigma: bool,
    before: &Comparison,
    data: &Measurements,
) -> Result<Fit, FitError> {
    let Optimum {
        problem,
        report,
        theta,
        eval,
        comparison,
    } = optimum;
    let stopped = problem.stopping.converged.get();
    let reason = match stopped {
        Some(why) => why.words().to_string(),
        None => termination_words(&report.termination),
    };
    let values: Vec<f64> = vars
        .iter()
        .zip(theta.iter())
        .map(|(f, &t)| f.value(t).0)
        .collect();
    // The evaluation's preset is `base` at these values.
    let preset = eval.raw.clone();
    let jacobian = problem
        .jacobian_of(&eval)
        .ok_or_else(|| FitError::Start("the sensitivities at the fitted values failed".into()))?;
    let (std_errors, correlation, unidentified) =
        stats::uncertainty(&jacobian.jacobian, &eval.residuals, vars, all_sigma);
    let dof = points.saturating_sub(vars.len());
    let reduced_chi2 = if dof > 0 {
        eval.ssr() / dof as f64
    } else {
        f64::NAN
    };
    // The agreement after: the last round's comparison (the same solves).
    let after = match comparison {
        Some(c) => c,
        None => {
            let after_params = Preset::try_from(preset.clone())
                .map_err(|e| FitError::Start(e.to_string()))?
                .params;
            measured::compare(&after_params, data)
        }
    };
    Ok(Fit {
        converged: stopped.is_some() || report.termination.was_successful(),
        reason,
        iterations: problem.evaluations,
        parameters: vars
            .iter()
            .zip(&values)
            .zip(&std_errors)
            .map(|((f, &value), &std_error)| Estimate {
                name: f.name.clone(),
                initial: f.initial,
                value,
                std_error,
            })
            .collect(),
        correlation,
        quantities: quantity_fits(data, &left_out, before, &after),
        points,
        left_out,
        unidentified,
        reduced_chi2,
        all_sigma,
        starts: 1,
        preset,
    })
}

/// The agreement before and after per measured quantity the fit used.
fn quantity_fits(
    data: &Measurements,
    left_out: &[Output],
    before: &Comparison,
    after: &Comparison,
) -> Vec<QuantityFit> {
    data.quantities
        .iter()
        .enumerate()
        .filter(|(_, q)| !left_out.contains(q))
        .map(|(i, q)| QuantityFit {
            output: *q,
            before: before.agreement[i],
            after: after.agreement[i],
        })
        .collect()
}
