//! The rows' evaluation: the weighted residuals of every measured entry
//! at one set of parameter values (each row solved near its incumbent),
//! their Jacobian from the sensitivities, and the least-squares problem
//! the optimiser works on (see the module doc of [`crate::fit`]).

use levenberg_marquardt::LeastSquaresProblem;
use nalgebra_lm::{DMatrix, DVector, Dyn, Owned};

use super::Progress;
use super::bounds::Free;
use crate::driver;
use crate::measured::{self, Measurements};
use crate::preset::{Preset, RawPreset};
use crate::sensitivity::{self, set_parameter};
use crate::solution::OperatingPoint;
use crate::solver::SolveOptions;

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
    pub(super) points: Vec<Option<OperatingPoint>>,
    /// `∂r/∂x`, entries × parameters, row-major; `None` inside if a row's
    /// sensitivities failed.
    jacobian: std::cell::OnceCell<Option<Vec<f64>>>,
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
    pub(super) free: &'a [Free],
    pub(super) entries: &'a [Entry],
    pub(super) theta: DVector<f64>,
    pub(super) evaluation: Option<Evaluation>,
    /// The best values that solved so far, their evaluation and its sum of
    /// squares: a trial where some row has no steady turn is answered with
    /// the best residuals made ten times larger, so the optimiser rejects
    /// it and shrinks its step instead of stopping.
    pub(super) best: Option<(DVector<f64>, Evaluation, f64)>,
    /// The starting comparison's points: each row's incumbent until a
    /// first evaluation solves (then the best evaluation's points are).
    pub(super) start_points: Vec<Option<OperatingPoint>>,
    pub(super) evaluations: usize,
    /// Told after each evaluation ([`super::fit_observed`]).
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
    /// Every row solved at the values of `theta`, near the best evaluation
    /// so far ([`solve_rows`]); `None` where some row does not solve.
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
    pub(super) fn evaluation_at(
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
    pub(super) fn jacobian_of<'e>(&self, e: &'e Evaluation) -> Option<&'e Vec<f64>> {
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
            rows_solved: self.data.rows.len(),
            rows: self.data.rows.len(),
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
