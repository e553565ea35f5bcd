//! Fitting model constants to measured data: a bounded Levenberg–Marquardt
//! least-squares fit of the weighted residuals `(y_model − y_measured)/σ`
//! over every measured entry ([`crate::measured`]), with the Jacobian from
//! the sensitivities of the free inputs only at each measured point
//! ([`crate::sensitivity`]: the implicit function theorem at the solved
//! point; forward differences of `F_p` where they agree with the row's
//! slopes a step before, else the robust central ones, see
//! [`crate::sensitivity::Differences`]).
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
//! - **Rows along their curves**: the rows of one steering ratio and
//!   traction angle lie on one solution curve; [`measured::compare`]
//!   traces it at their values (the sweep's machine), so the rows' order
//!   in the file does not matter. Each trial then solves a row by Newton
//!   from the first-order predictor `u + ∂u/∂x·Δx` of its point in the best
//!   evaluation so far (the slopes `∂u/∂x` come with the Jacobian), else
//!   from that point, else from its neighbour on the curve just solved,
//!   else by a whole single solve; a row stays on its branch and its
//!   Newton run is short (see [`problem`]).
//! - **Which root**: the model can have more than one steady turn at the
//!   same constants (stiff soils, high slips), and rows next to a switch
//!   of the model (a span root's branch, a node's lift-off) move between
//!   neighbouring roots as the constants change. After the optimiser
//!   stops, the rows are solved at the best values as
//!   [`measured::compare`] solves them, which is what the app shows; where
//!   that gives roots with a sum of squares lower by more than a tolerance,
//!   the optimiser goes on from those (at most three rounds). The misfit
//!   and the standard errors are those of the compared roots.
//! - **When it has converged**: in units of the standard errors
//!   ([`stop`]): the Gauss–Newton decrement below
//!   [`DECREMENT_TOLERANCE`], or below the noise floor the run measured
//!   (the largest miss of a short step's predicted sum of squares), or the
//!   sum of squares no longer falling, or short steps no longer gaining.
//!   MINPACK's relative tolerances are kept but are rarely what stops it.
//! - **Goodness of fit**: χ²/ν at the optimum, and [`Fit::poor`] where it
//!   is far above 1 with every σ given (a false minimum: the method is
//!   local).
//!
//! Pure: no I/O, no threads, no clock; the work is bounded by the
//! optimiser's evaluation limit (per round).

mod bounds;
mod problem;
mod rounds;
mod stats;
mod stop;
pub mod synthetic;

use nalgebra_lm::DVector;

use crate::limits;
use crate::measured::{self, Agreement, Measurements};
use crate::model::Given;
use crate::output::Output;
use crate::preset::{Preset, RawPreset};
use crate::sensitivity::{self, set_parameter};
use bounds::Free;
use problem::Entry;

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

/// The fit has converged where the Gauss–Newton decrement, the fall of
/// the sum of squares the linearised problem still promises, is below
/// this (times the residuals' variance `SSR/(m − n)` where some σ is not
/// given): with `(JᵀJ)⁻¹` the covariance, the decrement is the squared
/// distance of the remaining step in standard errors, so the estimates
/// are within a tenth of a standard error of the optimum (MINUIT's EDM,
/// half the decrement, stops at 1e-3 by default for the same reason).
/// Set from the model's noise floor (measured, issue 22's note): the
/// smooth noise of a re-solve is ≈ 1e-9 cm in R (2e-9 σ), far below; but
/// rows next to a switch of the model (a span root's branch, G4; a node's
/// lift-off) jump by 0.03–0.1 cm between neighbouring roots as the
/// constants move, which puts steps of 0.1–0.6 into the sum of squares
/// of 200 rows, and at the edge of such a step the smooth part's
/// decrement stays at 0.005–0.06. A tolerance of 1e-4 then never stops
/// (the fit crept 100 evaluations); MINPACK's own relative tolerances
/// (1.5e-8) neither.
pub const DECREMENT_TOLERANCE: f64 = 1e-2;

/// Two accepted steps in a row that lower the weighted sum of squares by
/// less than this (times the residuals' variance where some σ is not
/// given) end the fit as converged: the estimates move by less than
/// √0.002 ≈ 0.05 standard errors a step. Where the rows' jumps between
/// neighbouring roots (see [`DECREMENT_TOLERANCE`]) keep the decrement
/// above its tolerance, the optimiser otherwise creeps toward the edge of
/// a jump by ever smaller steps (measured: 100 evaluations on 202 rows).
pub const NEGLIGIBLE_FALL: f64 = 2e-3;

/// A trial within this many standard errors of the best values
/// (`‖J·Δx‖`) is a tiny step: two in a row that gain less than
/// [`NEGLIGIBLE_FALL`] end the fit (the trust region has shrunk below
/// what the estimates' uncertainty can tell).
pub const TINY_STEP: f64 = 0.1;

/// A trial within this many standard errors of the best values measures
/// the model's noise floor: the linearised model predicts its sum of
/// squares to a small part of a unit, so its error is the rows' jumps
/// between neighbouring roots ([`stop::Stopping::noise`]).
pub const PROBE_STEP: f64 = 0.5;

/// The measured noise floor stops the fit where the decrement is below
/// it, but at most this many units (one standard error): a noise larger
/// than that says the model cannot fix the estimates to better than
/// their standard errors, and the fit goes on to the other rules.
pub const NOISE_CAP: f64 = 1.0;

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
    /// Rows of the data solved in the evaluation under way, of
    /// [`Progress::rows`] (a large data set takes seconds an evaluation).
    pub rows_solved: usize,
    /// Rows of the data.
    pub rows: usize,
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
            ..p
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
    let vars = free_variables(base, free)?;
    let (entries, left_out) = entries_of(data, vars.len())?;
    let all_sigma = entries
        .iter()
        .all(|e| data.rows[e.row].values[e.quantity].is_some_and(|m| m.sigma.is_some()));
    let theta0 = DVector::from_iterator(vars.len(), vars.iter().map(|f| f.theta(f.initial)));
    let before_params = Preset::try_from(base.clone())
        .map_err(|e| FitError::Start(e.to_string()))?
        .params;
    let before = measured::compare(&before_params, data);
    if !before.failed_lines.is_empty() {
        return Err(FitError::Start(no_turn_words(data, &before.failed_lines)));
    }
    let start_points = before.points.clone();
    let curves = measured::curves::curves_of(data);
    let setup = rounds::Setup {
        base,
        data,
        curves: &curves,
        vars: &vars,
        entries: &entries,
        all_sigma,
    };
    let optimum = rounds::optimise(&setup, start_points, theta0, observe)?;
    rounds::fit_at_optimum(
        optimum,
        &vars,
        entries.len(),
        left_out,
        all_sigma,
        &before,
        data,
    )
}

/// "the rows on lines 7, 9 and 12 (K 1.6, outer slip 0.55 to 0.6) have no
/// steady turn at the starting values …": which rows, in words.
fn no_turn_words(data: &Measurements, lines: &[usize]) -> String {
    let rows: Vec<&measured::Row> = data
        .rows
        .iter()
        .filter(|r| lines.contains(&r.line))
        .collect();
    let shown: Vec<String> = lines.iter().take(8).map(|l| l.to_string()).collect();
    let more = if lines.len() > 8 {
        format!(" and {} more", lines.len() - 8)
    } else {
        String::new()
    };
    let span = |f: fn(&measured::Row) -> f64| {
        let lo = rows.iter().map(|r| f(r)).fold(f64::INFINITY, f64::min);
        let hi = rows.iter().map(|r| f(r)).fold(f64::NEG_INFINITY, f64::max);
        if lo == hi {
            format!("{lo}")
        } else {
            format!("{lo} to {hi}")
        }
    };
    let given = match data.given {
        measured::GivenKind::OuterSlip => "outer slip",
        measured::GivenKind::DrawbarPull => "drawbar pull (N)",
    };
    format!(
        "the model has no steady turn at the starting values for the rows on line{} {}{more} (K {}, {given} {}); start from other values, or leave those rows out",
        if lines.len() == 1 { "" } else { "s" },
        shown.join(", "),
        span(|r| r.steering_ratio),
        span(|r| r.given),
    )
}

/// The free parameters named `free`, each at its value in `base` (none,
/// an unknown name or the rows' given quantity is an error).
fn free_variables(base: &RawPreset, free: &[&str]) -> Result<Vec<Free>, FitError> {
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
    Ok(vars)
}

/// The measured entries the fit uses (those of the main outputs), and the
/// measured columns it leaves out; an error with no entry, or fewer than
/// the `parameters` to fit.
fn entries_of(
    data: &Measurements,
    parameters: usize,
) -> Result<(Vec<Entry>, Vec<Output>), FitError> {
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
    if entries.len() < parameters {
        return Err(FitError::TooFewEntries(entries.len(), parameters));
    }
    Ok((entries, left_out))
}
