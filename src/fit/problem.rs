//! The rows' evaluation: the weighted residuals of every measured entry
//! at one set of parameter values (each row solved near its incumbent),
//! their Jacobian from the sensitivities, and the least-squares problem
//! the optimiser works on (see the module doc of [`crate::fit`]).

use std::rc::Rc;

use levenberg_marquardt::LeastSquaresProblem;
use nalgebra_lm::{DMatrix, DVector, Dyn, Owned};

use super::Progress;
use super::bounds::Free;
use super::stop::{Stopping, Trial};
use crate::driver;
use crate::measured::curves::CurveRows;
use crate::measured::{self, Measurements};
use crate::model::{Model, N_UNKNOWNS};
use crate::params::Params;
use crate::preset::{Preset, RawPreset};
use crate::sensitivity::{self, Differences, set_parameter};
use crate::solution::OperatingPoint;
use crate::solver::{self, SolveOptions};

/// One measured entry the fit uses: a row, an output, its value and σ.
#[derive(Debug, Clone, Copy)]
pub(super) struct Entry {
    pub(super) row: usize,
    /// Index into the data's quantities.
    pub(super) quantity: usize,
    /// Index into the main outputs (the sensitivities' rows).
    pub(super) output: usize,
    pub(super) value: f64,
    pub(super) sigma: f64,
}

/// Residuals at one set of parameter values, and their Jacobian (in the
/// parameters themselves, weighted) when the optimiser asks for it: a
/// rejected trial never needs one, and the sensitivities of every row are
/// most of an evaluation's cost.
#[derive(Clone)]
pub(super) struct Evaluation {
    pub(super) residuals: Vec<f64>,
    pub(super) raw: RawPreset,
    /// The free parameters' values of `raw`.
    pub(super) values: Vec<f64>,
    pub(super) points: Vec<Option<OperatingPoint>>,
    /// The Jacobian and the unknowns' slopes; `None` inside if a row's
    /// sensitivities failed.
    jacobian: std::cell::OnceCell<Option<Slopes>>,
}

/// The derivatives of an evaluation in the free parameters `x`.
#[derive(Clone)]
pub(super) struct Slopes {
    /// `∂r/∂x`, entries × parameters, row-major.
    pub(super) jacobian: Vec<f64>,
    /// Per row, `∂u/∂x` per parameter: the first-order predictor of the
    /// row's unknowns at other values ([`solve_rows`]).
    unknowns: Vec<Vec<[f64; N_UNKNOWNS]>>,
}

impl Evaluation {
    /// The weighted sum of squares.
    pub(super) fn ssr(&self) -> f64 {
        self.residuals.iter().map(|r| r * r).sum()
    }
}

/// The least-squares problem the optimiser sees: the weighted residuals
/// of every entry as functions of the optimiser's variables θ.
pub(super) struct Problem<'a, 'o> {
    pub(super) base: &'a RawPreset,
    pub(super) data: &'a Measurements,
    /// The rows along their curves ([`measured::curves`]).
    pub(super) curves: &'a [CurveRows],
    pub(super) free: &'a [Free],
    pub(super) entries: &'a [Entry],
    pub(super) theta: DVector<f64>,
    /// The last trial's evaluation (shared with `best` where it is the
    /// best, so the Jacobian the optimiser asks for there is the best's,
    /// and the next trial's predictor has it).
    pub(super) evaluation: Option<Rc<Evaluation>>,
    /// The best values that solved so far, their evaluation and its sum of
    /// squares: a trial where some row has no steady turn is answered with
    /// the best residuals made ten times larger, so the optimiser rejects
    /// it and shrinks its step instead of stopping.
    pub(super) best: Option<(DVector<f64>, Rc<Evaluation>, f64)>,
    /// The best evaluation before `best` (its slopes check the forward
    /// differences of the next Jacobian).
    pub(super) previous_best: Option<Rc<Evaluation>>,
    /// The starting comparison's points: each row's incumbent until a
    /// first evaluation solves (then the best evaluation's points are).
    pub(super) start_points: Vec<Option<OperatingPoint>>,
    pub(super) evaluations: usize,
    /// The statistical stopping rules ([`super::stop`]); once one has
    /// ended the run, the optimiser is told no more residuals.
    pub(super) stopping: Stopping,
    pub(super) halted: bool,
    /// Told after each evaluation, and as its rows are solved
    /// ([`super::fit_observed`]).
    pub(super) observe: &'o mut dyn FnMut(Progress),
}

/// `base` with the free parameters at `values`.
fn preset_at(base: &RawPreset, free: &[Free], values: &[f64]) -> Result<RawPreset, String> {
    let mut raw = base.clone();
    for (f, &v) in free.iter().zip(values) {
        raw = set_parameter(&raw, &f.name, v)?;
    }
    Ok(raw)
}

/// The solves of a fit's rows: no profiles (a fit needs the outputs only).
fn row_options() -> SolveOptions {
    SolveOptions {
        profiles: false,
        ..Default::default()
    }
}

/// Where the rows of a trial start: the incumbent evaluation's points at
/// its values, and where known their unknowns' slopes in the values.
pub(super) struct Incumbent<'e> {
    pub(super) points: &'e [Option<OperatingPoint>],
    pub(super) values: Option<&'e [f64]>,
    pub(super) slopes: Option<&'e Slopes>,
}

/// Row `r` at `params` (its conditions applied) from the incumbent, by
/// Newton runs first, a cold start last: from the first-order predictor
/// `u + ∂u/∂x·Δx` where the slopes are known, else (or where that fails)
/// from the incumbent point itself, else from `neighbour`, the row before
/// on the same curve already solved at these values. The model can have
/// more than one steady turn at the same constants (a stiff soil, a high
/// slip), and a row solved cold, or warm from a rejected trial, can land
/// on another of them, which makes the sum of squares jump between
/// branches at the same values and strands the optimiser there. Where
/// none of these converges (a row next to a switch of the model, where
/// Newton stalls: with a thousand rows some row is next to one at almost
/// any values), the row gets the whole search of a single solve
/// ([`driver::solve_warm`] from the neighbour: warm, cold, then along its
/// curve), so one row does not fail the trial; only a row that search
/// cannot solve does, and the optimiser shortens its step. Cold only for
/// a row with no incumbent (the start).
fn solve_row(
    params: &Params,
    r: usize,
    values: &[f64],
    near: &Incumbent<'_>,
    neighbour: Option<&OperatingPoint>,
) -> Option<OperatingPoint> {
    let opts = row_options();
    let Some(pt) = near.points.get(r).and_then(Option::as_ref) else {
        return driver::solve_with(
            params,
            &SolveOptions {
                continuation: false,
                ..opts
            },
        )
        .converged_point()
        .cloned();
    };
    let predicted = match (near.values, near.slopes) {
        (Some(x0), Some(s)) if !s.unknowns[r].is_empty() => {
            let model = Model::new(params);
            let mut u = solver::unknowns_from(&model, pt);
            for (j, du) in s.unknowns[r].iter().enumerate() {
                for k in 0..N_UNKNOWNS {
                    u[k] += du[k] * (values[j] - x0[j]);
                }
            }
            u.iter().all(|v| v.is_finite()).then_some(u)
        }
        _ => None,
    };
    let from_guess = predicted.and_then(|u| driver::solve_from(params, u, &opts));
    let sol = from_guess
        .or_else(|| driver::solve_near(params, pt, &opts))
        .or_else(|| neighbour.and_then(|n| driver::solve_near(params, n, &opts)))
        .unwrap_or_else(|| driver::solve_warm(params, neighbour.unwrap_or(pt), &opts));
    sol.converged_point().cloned()
}

/// Whether the slopes `a` agree with `b` within
/// [`sensitivity::ROBUST_AGREEMENT`] of their sum, per unknown (a floor of
/// 1e-9 for slopes that are zero on both sides).
fn agrees(a: &[[f64; N_UNKNOWNS]], b: &[[f64; N_UNKNOWNS]]) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        x.iter().zip(y).all(|(p, q)| {
            (p - q).abs() <= sensitivity::ROBUST_AGREEMENT * (p.abs() + q.abs()) + 1e-9
        })
    })
}

/// Rows solved between two progress reports of an evaluation.
const REPORT_EVERY: usize = 100;

impl Problem<'_, '_> {
    /// Every row solved at the values of `theta`, curve by curve in the
    /// order of the given value ([`solve_row`]); `None` where some row does
    /// not solve.
    fn evaluate(&mut self, theta: &DVector<f64>) -> Option<Evaluation> {
        let values: Vec<f64> = self
            .free
            .iter()
            .zip(theta.iter())
            .map(|(f, &t)| f.value(t).0)
            .collect();
        let raw = preset_at(self.base, self.free, &values).ok()?;
        let params = Preset::try_from(raw.clone()).ok()?.params;
        let points = self.solve_rows(&params, &values)?;
        self.evaluation_at(raw, values, points)
    }

    /// The rows at `params` (the free parameters at `values`), near the
    /// best evaluation so far, or the start's points before one.
    fn solve_rows(
        &mut self,
        params: &Params,
        values: &[f64],
    ) -> Option<Vec<Option<OperatingPoint>>> {
        let best = self.best.as_ref().map(|(_, b, _)| b);
        let near = match best {
            Some(b) => Incumbent {
                points: &b.points,
                values: Some(&b.values),
                slopes: b.jacobian.get().and_then(Option::as_ref),
            },
            None => Incumbent {
                points: &self.start_points,
                values: None,
                slopes: None,
            },
        };
        let rows = self.data.rows.len();
        let mut points: Vec<Option<OperatingPoint>> = vec![None; rows];
        let mut solved: usize = 0;
        for curve in self.curves {
            let mut before: Option<OperatingPoint> = None;
            for &(r, _) in &curve.rows {
                let p = measured::row_params(params, self.data.given, &self.data.rows[r]);
                let pt = solve_row(&p, r, values, &near, before.as_ref())?;
                before = Some(pt.clone());
                points[r] = Some(pt);
                solved += 1;
                if solved.is_multiple_of(REPORT_EVERY) && solved < rows {
                    (self.observe)(Progress {
                        evaluations: self.evaluations,
                        best_ssr: self.best.as_ref().map_or(f64::NAN, |b| b.2),
                        rows_solved: solved,
                        rows,
                    });
                }
            }
        }
        Some(points)
    }

    /// The evaluation of `raw` (the free parameters at `values`) whose rows
    /// are at `points` (`None` if a row has no point or a residual is not
    /// finite).
    pub(super) fn evaluation_at(
        &self,
        raw: RawPreset,
        values: Vec<f64>,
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
            values,
            points,
            jacobian: std::cell::OnceCell::new(),
        })
    }

    /// `∂r/∂x` of an evaluation, and the unknowns' slopes: the
    /// sensitivities of each row, in the free parameters only, with the
    /// robust differences ([`Differences::Robust`]).
    pub(super) fn jacobian_of<'e>(&self, e: &'e Evaluation) -> Option<&'e Slopes> {
        e.jacobian.get_or_init(|| self.slopes_of(e)).as_ref()
    }

    fn slopes_of(&self, e: &Evaluation) -> Option<Slopes> {
        let n = self.free.len();
        let before = self.previous_slopes();
        let mut jacobian = vec![0.0; self.entries.len() * n];
        let mut sens: Vec<Option<sensitivity::Sensitivities>> = vec![None; self.data.rows.len()];
        for (k, entry) in self.entries.iter().enumerate() {
            if sens[entry.row].is_none() {
                let pt = e.points[entry.row].as_ref()?;
                let reference = before.map(|b| b.unknowns[entry.row].as_slice());
                sens[entry.row] = Some(self.row_slopes(e, entry.row, pt, reference)?);
            }
            let s = sens[entry.row].as_ref()?;
            for (j, f) in self.free.iter().enumerate() {
                let ps = s.parameters.iter().find(|p| p.parameter.name == f.name)?;
                let d = ps.derivatives[entry.output];
                jacobian[k * n + j] = if d.is_finite() { d / entry.sigma } else { 0.0 };
            }
        }
        let unknowns = sens
            .iter()
            .map(|s| s.as_ref().map_or_else(Vec::new, |s| self.unknowns_of(s)))
            .collect();
        Some(Slopes { jacobian, unknowns })
    }

    /// The slopes of the evaluation before the best, where known: the
    /// reference a row's forward differences are checked against.
    fn previous_slopes(&self) -> Option<&Slopes> {
        self.previous_best.as_ref()?.jacobian.get()?.as_ref()
    }

    /// The free parameters' `∂u/∂x` of a row's sensitivities.
    fn unknowns_of(&self, s: &sensitivity::Sensitivities) -> Vec<[f64; N_UNKNOWNS]> {
        self.free
            .iter()
            .filter_map(|f| s.parameters.iter().find(|p| p.parameter.name == f.name))
            .map(|p| p.unknowns)
            .collect()
    }

    /// The sensitivities of row `r` at `pt` in the free parameters: forward
    /// differences where they agree with the row's slopes at the values
    /// before (`reference`, within [`sensitivity::ROBUST_AGREEMENT`] per
    /// unknown), else, and where there is no reference (the first
    /// Jacobian), the robust central ones ([`Differences::Robust`]): a
    /// switch of the model within a forward step (a span root's branch)
    /// shows as slopes far from the row's own a step before, at one more
    /// evaluation an input for that row only.
    fn row_slopes(
        &self,
        e: &Evaluation,
        r: usize,
        pt: &OperatingPoint,
        reference: Option<&[[f64; N_UNKNOWNS]]>,
    ) -> Option<sensitivity::Sensitivities> {
        let names: Vec<&str> = self.free.iter().map(|f| f.name.as_str()).collect();
        let rp = measured::row_raw(&e.raw, self.data.given, &self.data.rows[r]);
        let with = |how| sensitivity::sensitivities_with(&rp, pt, |p| names.contains(&p), how).ok();
        if let Some(reference) = reference.filter(|s| s.len() == names.len()) {
            let forward = with(Differences::Forward)?;
            if agrees(&self.unknowns_of(&forward), reference) {
                return Some(forward);
            }
        }
        with(Differences::Robust)
    }

    /// The first evaluation of a round, at `theta`: the rows at the start
    /// points, which were solved at these values already (the comparison
    /// before the fit, or after the round before), counted as an
    /// evaluation but not solved again; solved where they give none.
    pub(super) fn begin(&mut self, theta: &DVector<f64>) {
        let values = self.values_of(theta);
        let start = preset_at(self.base, self.free, &values)
            .ok()
            .and_then(|raw| self.evaluation_at(raw, values, self.start_points.clone()));
        let Some(e) = start else {
            self.set_params(theta);
            return;
        };
        self.theta = theta.clone();
        self.evaluations += 1;
        let e = Rc::new(e);
        let ssr = e.ssr();
        self.best = Some((theta.clone(), Rc::clone(&e), ssr));
        self.evaluation = Some(e);
        let rows = self.data.rows.len();
        (self.observe)(Progress {
            evaluations: self.evaluations,
            best_ssr: ssr,
            rows_solved: rows,
            rows,
        });
    }

    /// The free parameters' values at θ.
    fn values_of(&self, theta: &DVector<f64>) -> Vec<f64> {
        self.free
            .iter()
            .zip(theta.iter())
            .map(|(f, &t)| f.value(t).0)
            .collect()
    }

    /// The best evaluation's linearised step to `values`: `J·Δx` per entry
    /// (`J` its weighted Jacobian), with the best's residuals; `None`
    /// before the best has a Jacobian.
    fn linear_step(&self, values: &[f64]) -> Option<(Vec<f64>, &[f64])> {
        let (_, best, _) = self.best.as_ref()?;
        let j = &best.jacobian.get()?.as_ref()?.jacobian;
        let dx: Vec<f64> = values
            .iter()
            .zip(&best.values)
            .map(|(a, b)| a - b)
            .collect();
        let jdx = j
            .chunks(self.free.len())
            .map(|row| row.iter().zip(&dx).map(|(a, b)| a * b).sum())
            .collect();
        Some((jdx, &best.residuals))
    }

    /// The length `‖J·Δx‖` of the step from the best values to `values`,
    /// in standard errors, and the sum of squares the best's linearisation
    /// predicts there, `‖r + J·Δx‖²`; `None` before the best has a
    /// Jacobian.
    fn step_and_prediction(&self, values: &[f64]) -> Option<(f64, f64)> {
        let (jdx, r) = self.linear_step(values)?;
        let step = jdx.iter().map(|d| d * d).sum::<f64>().sqrt();
        let predicted = jdx.iter().zip(r).map(|(d, r)| (r + d).powi(2)).sum();
        Some((step, predicted))
    }

    /// The Jacobian of the weighted residuals in θ at an evaluation.
    fn jacobian_theta(&self, e: &Evaluation) -> Option<DMatrix<f64>> {
        let jacobian = &self.jacobian_of(e)?.jacobian;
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

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, '_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, theta: &DVector<f64>) {
        self.theta = theta.clone();
        let trial_values = self.values_of(theta);
        let linear = self.step_and_prediction(&trial_values);
        let (step, predicted) = (linear.map(|l| l.0), linear.map(|l| l.1));
        let best_before = self.best.as_ref().map(|b| b.2);
        // The optimiser can try the same values twice in a row (a step it
        // computes again after a rejection): the rows are not solved again.
        let again = self
            .evaluation
            .as_ref()
            .filter(|e| e.values == trial_values);
        self.evaluation = match again {
            Some(e) => Some(Rc::clone(e)),
            None => {
                self.evaluations += 1;
                self.evaluate(theta).map(Rc::new)
            }
        };
        if let Some(best_ssr) = best_before {
            let trial = Trial {
                step,
                ssr: self.evaluation.as_ref().map(|e| e.ssr()),
                predicted,
            };
            let (m, n) = (self.entries.len(), self.free.len());
            self.halted |= self.stopping.at_trial(trial, best_ssr, m, n);
        }
        if let Some(e) = &self.evaluation {
            let ssr = e.ssr();
            if self.best.as_ref().is_none_or(|(_, _, b)| ssr < *b) {
                let old = self.best.replace((theta.clone(), Rc::clone(e), ssr));
                self.previous_best = old.map(|(_, b, _)| b);
            }
        }
        let rows = self.data.rows.len();
        (self.observe)(Progress {
            evaluations: self.evaluations,
            best_ssr: self.best.as_ref().map_or(f64::NAN, |b| b.2),
            rows_solved: rows,
            rows,
        });
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        if self.halted {
            return None;
        }
        match (&self.evaluation, &self.best) {
            (Some(e), _) => Some(DVector::from_vec(e.residuals.clone())),
            (None, Some((_, b, _))) => Some(DVector::from_vec(
                b.residuals.iter().map(|r| 10.0 * r + 1.0).collect(),
            )),
            (None, None) => None,
        }
    }

    /// The Jacobian at the current values; `None` (the optimiser stops)
    /// where the Gauss–Newton decrement there is below the tolerance: the
    /// fit has converged ([`super::decrement_tolerance`]).
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let e = self
            .evaluation
            .as_ref()
            .or(self.best.as_ref().map(|(_, b, _)| b))?;
        let j = self.jacobian_theta(e)?;
        if self.stopping.at_jacobian(&j, &e.residuals, self.free.len()) {
            return None;
        }
        Some(j)
    }
}
