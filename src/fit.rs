//! Fitting model constants to measured data: a bounded Levenberg–Marquardt
//! least-squares fit of the weighted residuals `(y_model − y_measured)/σ`
//! over every measured entry ([`crate::measured`]), with the Jacobian from
//! the sensitivities at each measured point ([`crate::sensitivity`]: the
//! implicit function theorem at the solved point).
//!
//! - **Optimiser**: the `levenberg-marquardt` crate (MINPACK's algorithm).
//! - **Bounds**: each free parameter keeps to its allowed range
//!   ([`crate::limits::of_path`]) through a change of variable the
//!   optimiser works in, MINUIT's `x = a + (b − a)(sin θ + 1)/2`, taken in
//!   `ln x` for a positive range of three decades or more (k1, k2, the
//!   shear moduli, weights): a multiplicative scale, as for the app's
//!   logarithmic sliders. A parameter without a range of its own (a road
//!   roller position, the operation) is free, and the preset validator
//!   rejects a value outside its rules (the evaluation then fails).
//! - **Which entries**: those of the sensitivities' main outputs
//!   ([`crate::sensitivity::main_outputs`]); other measured columns are
//!   left out and listed ([`Fit::left_out`]).
//! - **Uncertainty**: at the optimum, with `J` the Jacobian of the weighted
//!   residuals in the parameters themselves, the covariance is
//!   `(JᵀJ)⁻¹` when every entry has its σ, else `(JᵀJ)⁻¹·SSR/(m − n)` (the
//!   scatter of the residuals stands for the unknown σ). Standard errors
//!   are the square roots of its diagonal; a parameter the data cannot
//!   identify (a singular or near-singular `JᵀJ`) has an infinite one and
//!   is named in [`Fit::unidentified`].
//!
//! - **Which root**: the model can have more than one steady turn at the
//!   same constants (stiff soils, high slips). Each trial solves a row by
//!   Newton from its point in the best evaluation so far (cold only where
//!   that fails), so a rejected trial cannot move rows onto other roots.
//!   After the optimiser stops, the rows are solved at the best values as
//!   [`measured::compare`] solves them, which is what the app shows; where
//!   that gives other roots, the optimiser goes on from those (at most
//!   three rounds). The misfit and the standard errors are those
//!   of the compared roots.
//! - **Goodness of fit**: χ²/ν at the optimum, and [`Fit::poor`] where it
//!   is far above 1 with every σ given (a false minimum: the method is
//!   local).
//!
//! Pure: no I/O, no threads, no clock; the work is bounded by the
//! optimiser's evaluation limit (per round).

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};
use nalgebra_lm::{DMatrix, DVector, Dyn, Owned};

use crate::driver;
use crate::limits::{self, Limit};
use crate::measured::{self, Agreement, Measurements};
use crate::model::Given;
use crate::output::Output;
use crate::preset::{Preset, RawPreset};
use crate::sensitivity::{self, set_parameter};
use crate::solution::OperatingPoint;
use crate::solver::SolveOptions;

/// Why a fit could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    #[error(
        "`{0}` is not a numeric input of the preset (see `trackturn sensitivity` for the names)"
    )]
    UnknownParameter(String),
    #[error("`{0}` is the given quantity of the data's rows; it cannot be fitted")]
    GivenParameter(String),
    #[error("no parameter to fit: name at least one")]
    NoParameter,
    #[error("the data have no entry of an output the fit can use (it uses: {0})")]
    NoEntries(String),
    #[error("{0} measured entries cannot fix {1} parameters")]
    TooFewEntries(usize, usize),
    #[error("the model does not solve at the starting values: {0}")]
    Start(String),
}

/// One free parameter and its change of variable.
#[derive(Debug, Clone, PartialEq)]
struct Free {
    name: String,
    initial: f64,
    /// The range the variable keeps to, in `ln x` where `log`.
    range: Option<(f64, f64)>,
    log: bool,
}

impl Free {
    fn new(name: &str, initial: f64) -> Free {
        let limit: Option<Limit> = limits::of_path(name);
        let log = limit.is_some_and(|l| l.lo > 0.0 && l.hi / l.lo >= 1e3) && initial > 0.0;
        let range = limit.map(|l| {
            if log {
                (l.lo.ln(), l.hi.ln())
            } else {
                (l.lo, l.hi)
            }
        });
        Free {
            name: name.to_string(),
            initial,
            range,
            log,
        }
    }

    /// The optimiser's variable θ of a value.
    fn theta(&self, x: f64) -> f64 {
        let s = if self.log { x.ln() } else { x };
        match self.range {
            Some((a, b)) => (2.0 * (s - a) / (b - a) - 1.0).clamp(-1.0, 1.0).asin(),
            None => s,
        }
    }

    /// The value of θ, and dx/dθ.
    fn value(&self, theta: f64) -> (f64, f64) {
        let (s, ds) = match self.range {
            Some((a, b)) => (
                a + (b - a) * (theta.sin() + 1.0) / 2.0,
                (b - a) / 2.0 * theta.cos(),
            ),
            None => (theta, 1.0),
        };
        if self.log {
            let x = s.exp();
            (x, x * ds)
        } else {
            (s, ds)
        }
    }
}

/// One measured entry the fit uses: a row, an output, its value and σ.
#[derive(Debug, Clone, Copy)]
struct Entry {
    row: usize,
    /// Index into the data's quantities.
    quantity: usize,
    /// Index into the main outputs (the sensitivities' rows).
    output: usize,
    value: f64,
    sigma: f64,
}

/// Residuals at one set of parameter values, and their Jacobian (in the
/// parameters themselves, weighted) when the optimiser asks for it: a
/// rejected trial never needs one, and the sensitivities of every row are
/// most of an evaluation's cost.
#[derive(Clone)]
struct Evaluation {
    residuals: Vec<f64>,
    raw: RawPreset,
    points: Vec<Option<OperatingPoint>>,
    /// `∂r/∂x`, entries × parameters, row-major; `None` inside if a row's
    /// sensitivities failed.
    jacobian: std::cell::OnceCell<Option<Vec<f64>>>,
}

impl Evaluation {
    /// The weighted sum of squares.
    fn ssr(&self) -> f64 {
        self.residuals.iter().map(|r| r * r).sum()
    }
}

struct Problem<'a, 'o> {
    base: &'a RawPreset,
    data: &'a Measurements,
    free: &'a [Free],
    entries: &'a [Entry],
    theta: DVector<f64>,
    evaluation: Option<Evaluation>,
    /// The best values that solved so far, their evaluation and its sum of
    /// squares: a trial where some row has no steady turn is answered with
    /// the best residuals made ten times larger, so the optimiser rejects
    /// it and shrinks its step instead of stopping.
    best: Option<(DVector<f64>, Evaluation, f64)>,
    /// The starting comparison's points: each row's incumbent until a
    /// first evaluation solves (then the best evaluation's points are).
    start_points: Vec<Option<OperatingPoint>>,
    evaluations: usize,
    /// Told after each evaluation ([`fit_observed`]).
    observe: &'o mut dyn FnMut(Progress),
}

/// `base` with the free parameters at `values`.
fn preset_at(base: &RawPreset, free: &[Free], values: &[f64]) -> Result<RawPreset, String> {
    let mut raw = base.clone();
    for (f, &v) in free.iter().zip(values) {
        raw = set_parameter(&raw, &f.name, v)?;
    }
    Ok(raw)
}

/// Solve every row at `raw`, each by Newton from its point in `near` (the
/// best evaluation so far, or the starting comparison), with no cold
/// fall-back: the model can have more than one steady turn at the same
/// constants (a stiff soil, a high slip), and a row solved cold, or warm
/// from a rejected trial, can land on another of them, which makes the sum
/// of squares jump between branches at the same values and strands the
/// optimiser there. A trial too far for Newton is answered as failed, and
/// the optimiser shortens its step. `None` at the first row with no steady
/// turn near its incumbent.
fn solve_rows(
    raw: &RawPreset,
    data: &Measurements,
    near: &[Option<OperatingPoint>],
) -> Option<Vec<Option<OperatingPoint>>> {
    let params = Preset::try_from(raw.clone()).ok()?.params;
    let cold = SolveOptions {
        continuation: false,
        ..Default::default()
    };
    let mut points = Vec::with_capacity(data.rows.len());
    for (i, row) in data.rows.iter().enumerate() {
        let p = measured::row_params(&params, data.given, row);
        let sol = match near.get(i).and_then(Option::as_ref) {
            Some(pt) => match driver::solve_near(&p, pt, &Default::default()) {
                Some(s) => s,
                None => driver::solve_with(&p, &cold),
            },
            None => driver::solve_with(&p, &cold),
        };
        points.push(Some(sol.converged_point()?.clone()));
    }
    Some(points)
}

impl Problem<'_, '_> {
    fn evaluate(&self, theta: &DVector<f64>) -> Option<Evaluation> {
        let values: Vec<f64> = self
            .free
            .iter()
            .zip(theta.iter())
            .map(|(f, &t)| f.value(t).0)
            .collect();
        let raw = preset_at(self.base, self.free, &values).ok()?;
        let near = match &self.best {
            Some((_, b, _)) => &b.points,
            None => &self.start_points,
        };
        let points = solve_rows(&raw, self.data, near)?;
        self.evaluation_at(raw, points)
    }

    /// The evaluation of `raw` whose rows are at `points` (`None` if a row
    /// has no point or a residual is not finite).
    fn evaluation_at(
        &self,
        raw: RawPreset,
        points: Vec<Option<OperatingPoint>>,
    ) -> Option<Evaluation> {
        let residuals: Vec<f64> = self
            .entries
            .iter()
            .map(|e| {
                let pt = points[e.row].as_ref()?;
                let model = self.data.quantities[e.quantity].value(pt);
                Some((model - e.value) / e.sigma)
            })
            .collect::<Option<_>>()?;
        if residuals.iter().any(|r| !r.is_finite()) {
            return None;
        }
        Some(Evaluation {
            residuals,
            raw,
            points,
            jacobian: std::cell::OnceCell::new(),
        })
    }

    /// `∂r/∂x` of an evaluation: the sensitivities of each row used, in the
    /// free parameters only.
    fn jacobian_of<'e>(&self, e: &'e Evaluation) -> Option<&'e Vec<f64>> {
        e.jacobian
            .get_or_init(|| {
                let n = self.free.len();
                let names: Vec<&str> = self.free.iter().map(|f| f.name.as_str()).collect();
                let mut jacobian = vec![0.0; self.entries.len() * n];
                let mut sens: Vec<Option<sensitivity::Sensitivities>> =
                    vec![None; self.data.rows.len()];
                for (k, entry) in self.entries.iter().enumerate() {
                    let pt = e.points[entry.row].as_ref()?;
                    if sens[entry.row].is_none() {
                        let rp =
                            measured::row_raw(&e.raw, self.data.given, &self.data.rows[entry.row]);
                        sens[entry.row] = Some(
                            sensitivity::sensitivities_of(&rp, pt, |p| names.contains(&p)).ok()?,
                        );
                    }
                    let s = sens[entry.row].as_ref()?;
                    for (j, f) in self.free.iter().enumerate() {
                        let ps = s.parameters.iter().find(|p| p.parameter.name == f.name)?;
                        let d = ps.derivatives[entry.output];
                        jacobian[k * n + j] = if d.is_finite() { d / entry.sigma } else { 0.0 };
                    }
                }
                Some(jacobian)
            })
            .as_ref()
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, '_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, theta: &DVector<f64>) {
        self.theta = theta.clone();
        self.evaluations += 1;
        self.evaluation = self.evaluate(theta);
        if let Some(e) = &self.evaluation {
            let ssr = e.ssr();
            if self.best.as_ref().is_none_or(|(_, _, b)| ssr < *b) {
                self.best = Some((theta.clone(), e.clone(), ssr));
            }
        }
        (self.observe)(Progress {
            evaluations: self.evaluations,
            best_ssr: self.best.as_ref().map_or(f64::NAN, |b| b.2),
        });
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        match (&self.evaluation, &self.best) {
            (Some(e), _) => Some(DVector::from_vec(e.residuals.clone())),
            (None, Some((_, b, _))) => Some(DVector::from_vec(
                b.residuals.iter().map(|r| 10.0 * r + 1.0).collect(),
            )),
            (None, None) => None,
        }
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let e = self
            .evaluation
            .as_ref()
            .or(self.best.as_ref().map(|(_, b, _)| b))?;
        let jacobian = self.jacobian_of(e)?;
        let n = self.free.len();
        // ∂r/∂θ = ∂r/∂x · dx/dθ.
        let dx: Vec<f64> = self
            .free
            .iter()
            .zip(self.theta.iter())
            .map(|(f, &t)| f.value(t).1)
            .collect();
        Some(DMatrix::from_fn(self.entries.len(), n, |i, j| {
            jacobian[i * n + j] * dx[j]
        }))
    }
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Estimate {
    pub name: String,
    pub initial: f64,
    pub value: f64,
    /// Infinite where the data cannot identify it.
    pub std_error: f64,
}

/// Agreement with the data before and after the fit, per quantity.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct QuantityFit {
    pub output: Output,
    pub before: Agreement,
    pub after: Agreement,
}

/// The result of a fit (serde: the browser's fit worker sends it back to
/// the page as RON, which keeps infinite and NaN values).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Fit {
    /// Whether the optimiser stopped on a convergence criterion.
    pub converged: bool,
    /// Why it stopped, in words.
    pub reason: String,
    /// Model evaluations (each: every row solved, and its sensitivities).
    pub iterations: usize,
    pub parameters: Vec<Estimate>,
    /// Correlation matrix of the estimates (NaN where not identified).
    pub correlation: Vec<Vec<f64>>,
    pub quantities: Vec<QuantityFit>,
    /// Measured entries used.
    pub points: usize,
    /// Measured columns the fit left out (not among the main outputs).
    pub left_out: Vec<Output>,
    /// Parameters the data cannot identify.
    pub unidentified: Vec<String>,
    /// The misfit per degree of freedom, χ²/ν = SSR/(m − n) at the
    /// optimum (NaN with no degree of freedom). With every σ given, about 1
    /// for a model that matches the data to their noise.
    pub reduced_chi2: f64,
    /// Every entry used has its σ (else σ = 1 and χ²/ν is the residuals'
    /// variance in their units).
    pub all_sigma: bool,
    /// Starts tried (1, or more where the given one did not reach the
    /// data: [`fit_observed`]).
    pub starts: usize,
    /// The preset with the fitted values.
    pub preset: RawPreset,
}

impl Fit {
    /// With every σ given, the fit ended far from the data: χ²/ν more than
    /// [`POOR_FIT_SIGMAS`] standard deviations above 1. A false minimum
    /// (start elsewhere, or free other parameters) or a model that cannot
    /// match these data.
    pub fn poor(&self) -> bool {
        let dof = self.points.saturating_sub(self.parameters.len());
        self.all_sigma
            && dof > 0
            && self.reduced_chi2 > 1.0 + POOR_FIT_SIGMAS * (2.0 / dof as f64).sqrt()
    }

    /// The fit reached the data: converged, and not [`Fit::poor`].
    pub fn reached(&self) -> bool {
        self.converged && !self.poor()
    }

    /// The warning a poor fit gets, in words.
    pub fn poor_words(&self) -> Option<String> {
        self.poor().then(|| {
            format!(
                "the fit ends far from the measurements: misfit χ²/ν = {:.3} where about 1 is expected for the σ given. \
                 It may have stopped in a false minimum (start from other values) or the model cannot match these data with these parameters free.",
                self.reduced_chi2
            )
        })
    }
}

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

/// Rounds of the optimiser at most (see [`fit_observed`]): a new round only
/// where the compared rows sit on other roots than the fit's.
const MAX_ROUNDS: usize = 3;

/// A fit whose misfit per degree of freedom exceeds 1 by more than this
/// many of its standard deviations √(2/ν) has not reached the data (the
/// χ² of ν degrees of freedom has mean ν and variance 2ν).
const POOR_FIT_SIGMAS: f64 = 5.0;

/// What a running fit reports after each evaluation of the model
/// ([`fit_observed`]): for a progress display.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Progress {
    /// Model evaluations so far (each: every row solved).
    pub evaluations: usize,
    /// The smallest weighted sum of squares Σ((y_model − y_measured)/σ)²
    /// so far (NaN before a first evaluation solved).
    pub best_ssr: f64,
}

/// Fit the parameters named `free` (dotted preset paths) of `base` to
/// `data`, starting from their values in `base`.
pub fn fit(base: &RawPreset, data: &Measurements, free: &[&str]) -> Result<Fit, FitError> {
    fit_observed(base, data, free, &mut |_| {})
}

/// [`fit`], telling `observe` the [`Progress`] after each evaluation (at
/// most the optimiser's evaluation limit of them, per start).
///
/// **Other starts.** Where the fit from `base` does not reach the data
/// (not converged, or [`Fit::poor`]), it is tried again from up to
/// [`OTHER_STARTS`] other starts around the given one (each free value
/// ×1.5 or ÷1.5 in a fixed pattern: all up, all down, alternating both
/// ways; kept within its range), and the fit with the smallest misfit is
/// the answer, with the initial values and the agreement before of the
/// given start and [`Fit::starts`] saying how many were tried. A standard
/// multistart for a local method on a sum of squares with false minima;
/// a fit that reaches the data the first time costs nothing more.
pub fn fit_observed(
    base: &RawPreset,
    data: &Measurements,
    free: &[&str],
    observe: &mut dyn FnMut(Progress),
) -> Result<Fit, FitError> {
    let mut offset = 0;
    let mut best_ssr = f64::NAN;
    // The evaluations over all starts, and the smallest sum of squares of
    // any (`f64::min` takes the number where one side is NaN).
    let mut tell = |offset: usize, p: Progress| {
        best_ssr = best_ssr.min(p.best_ssr);
        observe(Progress {
            evaluations: offset + p.evaluations,
            best_ssr,
        });
    };
    let first = fit_once(base, data, free, &mut |p| tell(0, p))?;
    offset += first.iterations;
    let mut best = first.clone();
    let mut starts = 1;
    for pattern in 0..OTHER_STARTS {
        if best.reached() {
            break;
        }
        let Some(start) = other_start(base, &first, pattern) else {
            continue;
        };
        starts += 1;
        let run = fit_once(&start, data, free, &mut |p| tell(offset, p));
        if let Ok(f) = run {
            offset += f.iterations;
            if f.reduced_chi2 < best.reduced_chi2 || (f.reached() && !best.reached()) {
                best = f;
            }
        }
    }
    best.iterations = offset;
    best.starts = starts;
    for (e, e0) in best.parameters.iter_mut().zip(&first.parameters) {
        e.initial = e0.initial;
    }
    for (q, q0) in best.quantities.iter_mut().zip(&first.quantities) {
        q.before = q0.before;
    }
    if starts > 1 {
        best.reason = format!(
            "{} (best of {starts} starts: the given one did not reach the data)",
            best.reason
        );
    }
    Ok(best)
}

/// Other starts tried at most where the first does not reach the data
/// ([`fit_observed`]).
pub const OTHER_STARTS: usize = 4;

/// The `pattern`-th other start around the given one of `first`: each
/// free value ×1.5 or ÷1.5 (all up, all down, then alternating), within
/// its range; a value of 0 moves by a quarter of its range instead.
/// `None` where no start results (every value pinned at its bound).
fn other_start(base: &RawPreset, first: &Fit, pattern: usize) -> Option<RawPreset> {
    let mut raw = base.clone();
    let mut moved = false;
    for (j, e) in first.parameters.iter().enumerate() {
        let up = match pattern {
            0 => true,
            1 => false,
            2 => j % 2 == 0,
            _ => j % 2 == 1,
        };
        let limit = limits::of_path(&e.name);
        let x0 = e.initial;
        let x = if x0 != 0.0 {
            if up { x0 * 1.5 } else { x0 / 1.5 }
        } else {
            let span = limit.map_or(1.0, |l| 0.25 * (l.hi - l.lo));
            if up { span } else { -span }
        };
        let x = limit.map_or(x, |l| x.clamp(l.lo, l.hi));
        moved |= x != x0;
        raw = set_parameter(&raw, &e.name, x).ok()?;
    }
    moved.then_some(raw)
}

/// One start of [`fit_observed`].
fn fit_once(
    base: &RawPreset,
    data: &Measurements,
    free: &[&str],
    observe: &mut dyn FnMut(Progress),
) -> Result<Fit, FitError> {
    if free.is_empty() {
        return Err(FitError::NoParameter);
    }
    let known = sensitivity::parameters(base);
    let mut vars = Vec::new();
    for name in free {
        let p = known
            .iter()
            .find(|p| p.name == *name)
            .ok_or_else(|| FitError::UnknownParameter(name.to_string()))?;
        if p.is_given() {
            return Err(FitError::GivenParameter(name.to_string()));
        }
        vars.push(Free::new(name, p.value));
    }
    let given = match data.given {
        measured::GivenKind::OuterSlip => Given::OuterSlip,
        measured::GivenKind::DrawbarPull => Given::DrawbarPull,
    };
    let outputs = sensitivity::main_outputs(given).to_vec();
    let mut entries = Vec::new();
    let mut left_out = Vec::new();
    for (q, out) in data.quantities.iter().enumerate() {
        match outputs.iter().position(|o| o == out) {
            Some(o) => {
                for (r, row) in data.rows.iter().enumerate() {
                    if let Some(m) = row.values[q] {
                        entries.push(Entry {
                            row: r,
                            quantity: q,
                            output: o,
                            value: m.value,
                            sigma: m.sigma.unwrap_or(1.0),
                        });
                    }
                }
            }
            None => left_out.push(*out),
        }
    }
    if entries.is_empty() {
        let names: Vec<String> = outputs.iter().filter_map(|o| o.csv_column()).collect();
        return Err(FitError::NoEntries(names.join(", ")));
    }
    if entries.len() < vars.len() {
        return Err(FitError::TooFewEntries(entries.len(), vars.len()));
    }
    let all_sigma = entries
        .iter()
        .all(|e| data.rows[e.row].values[e.quantity].is_some_and(|m| m.sigma.is_some()));
    let theta0 = DVector::from_iterator(vars.len(), vars.iter().map(|f| f.theta(f.initial)));
    let before_params = Preset::try_from(base.clone())
        .map_err(|e| FitError::Start(e.to_string()))?
        .params;
    let before = measured::compare(&before_params, data);

    // Rounds of the optimiser: after each, the rows are solved at the best
    // values as `measured::compare` solves them (cold at a row's first K,
    // then warm along the file), which is what the app and `compare` show
    // for these constants. Where some row sits on another of the model's
    // roots than the fit followed it to, the fit goes on from there, on
    // those roots; the last round's values are the answer, and the
    // standard errors are those of the compared roots.
    let mut start_points = before.points.clone();
    let mut theta_start = theta0.clone();
    let mut evaluations = 0;
    let mut observe = observe;
    let mut round = 0;
    let (problem, report, theta, eval, comparison) = loop {
        round += 1;
        let mut problem = Problem {
            base,
            data,
            free: &vars,
            entries: &entries,
            theta: theta_start.clone(),
            evaluation: None,
            best: None,
            start_points,
            evaluations,
            observe,
        };
        problem.set_params(&theta_start);
        if problem.evaluation.is_none() {
            return Err(FitError::Start(
                "some measured row has no steady turn at the starting values".into(),
            ));
        }
        let (problem, report) = LevenbergMarquardt::new()
            .with_stepbound(STEP_BOUND)
            .with_patience(30)
            .minimize(problem);
        // The best values that solved.
        let Some((theta, best, ssr)) = problem.best.clone() else {
            return Err(FitError::Start(
                "the fit ended where the model does not solve".into(),
            ));
        };
        let comparison = Preset::try_from(best.raw.clone())
            .ok()
            .map(|p| measured::compare(&p.params, data));
        let compared = comparison
            .as_ref()
            .and_then(|c| problem.evaluation_at(best.raw.clone(), c.points.clone()));
        let Some(compared) = compared else {
            break (problem, report, theta, best, comparison);
        };
        let same_roots = (compared.ssr() - ssr).abs() <= 1e-9 * (1.0 + ssr);
        if same_roots || round == MAX_ROUNDS {
            break (problem, report, theta, compared, comparison);
        }
        start_points = compared.points.clone();
        theta_start = theta;
        evaluations = problem.evaluations;
        observe = problem.observe;
    };
    let reason = termination_words(&report.termination);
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
        uncertainty(jacobian, &eval.residuals, &vars, all_sigma);
    let dof = entries.len().saturating_sub(vars.len());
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
    let quantities = data
        .quantities
        .iter()
        .enumerate()
        .filter(|(_, q)| !left_out.contains(q))
        .map(|(i, q)| QuantityFit {
            output: *q,
            before: before.agreement[i],
            after: after.agreement[i],
        })
        .collect();
    Ok(Fit {
        converged: report.termination.was_successful(),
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
        quantities,
        points: entries.len(),
        left_out,
        unidentified,
        reduced_chi2,
        all_sigma,
        starts: 1,
        preset,
    })
}

/// Standard errors, correlation matrix and the unidentified parameters at
/// the optimum (module doc).
fn uncertainty(
    jacobian: &[f64],
    residuals: &[f64],
    vars: &[Free],
    all_sigma: bool,
) -> (Vec<f64>, Vec<Vec<f64>>, Vec<String>) {
    let n = vars.len();
    let m = residuals.len();
    let j = nalgebra::DMatrix::from_row_slice(m, n, jacobian);
    let jtj = j.transpose() * &j;
    let ssr: f64 = residuals.iter().map(|r| r * r).sum();
    let scale = if all_sigma || m <= n {
        1.0
    } else {
        ssr / (m - n) as f64
    };
    // A parameter is unidentified where JᵀJ has (numerically) no rank in
    // its direction: its SVD's small singular values.
    let svd = jtj.clone().svd(true, true);
    let smax = svd.singular_values.max();
    let tiny = smax * 1e-12;
    let mut unidentified = Vec::new();
    let (Some(u), Some(vt)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
        return (
            vec![f64::INFINITY; n],
            vec![vec![f64::NAN; n]; n],
            vars.iter().map(|v| v.name.clone()).collect(),
        );
    };
    let mut cov = nalgebra::DMatrix::<f64>::zeros(n, n);
    for (k, &s) in svd.singular_values.iter().enumerate() {
        if s > tiny {
            cov += (vt.row(k).transpose() * u.column(k).transpose()) / s;
        } else {
            for (i, v) in vars.iter().enumerate() {
                if vt[(k, i)].abs() > 1e-3 && !unidentified.contains(&v.name) {
                    unidentified.push(v.name.clone());
                }
            }
        }
    }
    cov *= scale;
    let std: Vec<f64> = (0..n)
        .map(|i| {
            if unidentified.contains(&vars[i].name) {
                f64::INFINITY
            } else {
                cov[(i, i)].max(0.0).sqrt()
            }
        })
        .collect();
    let corr = (0..n)
        .map(|a| {
            (0..n)
                .map(|b| {
                    if std[a].is_finite() && std[b].is_finite() && std[a] > 0.0 && std[b] > 0.0 {
                        cov[(a, b)] / (std[a] * std[b])
                    } else {
                        f64::NAN
                    }
                })
                .collect()
        })
        .collect();
    (std, corr, unidentified)
}
